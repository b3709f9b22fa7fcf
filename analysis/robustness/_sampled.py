"""The sampling search of a sampled-data loop: generations of noise schedules, each one
batch of the lock-step ensemble engine (:func:`hybrid.simulate_ensemble`).

The search minimises the requirement's robustness over schedules ``u`` in
``[-1, 1]^steps`` (:class:`~analysis.robustness._cross_entropy.CrossEntropy`),
from ``restarts`` seeded starts (``numpy.random.SeedSequence(seed).spawn``),
each with ``budget // restarts`` candidates; the best schedule is replayed
by :func:`hybrid.simulate` and scored on that arc.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis.robustness._cross_entropy import CrossEntropy
from analysis.robustness._requirements import Requirement
from analysis.robustness._result import Falsification
from analysis.robustness._schedule import ScheduledNoise, stepped
from analysis.seeking import sample_count
from hybrid import MemberStreams, SampledDataSystem, simulate, simulate_ensemble

__all__ = ["SampledLoop", "falsify_sampled"]


@dataclass(frozen=True)
class SampledLoop:
    """A sampled-data loop from one start, whose measurement noise the search chooses.

    Parameters
    ----------
    build : callable
        ``build(noise, bound) -> SampledDataSystem``: the loop drawing its noise
        from ``noise`` (a :class:`hybrid.MemberStreams`) with amplitude ``bound``
        (``noise.normal(0, bound)``: ``|noise| <= bound``).
    plant0, controller0 : array_like
        The start's plant and controller states, shapes ``(n_plant,)`` and
        ``(n_controller,)``.
    horizon : float
        Simulated time [s].
    hold : int
        Controller samples each noise value is held (the LiDAR's scan: 4 at 40 Hz).

    Examples
    --------
    An integrator under sampled feedback of its noisy measurement:

    >>> def build(noise, bound):
    ...     def controller(xc, y, t, k):
    ...         return xc, -(y + noise.normal(0.0, bound, size=y.shape))
    ...     return SampledDataSystem(lambda xp, u, t: u, controller, 0.1, 1, 0, 1,
    ...                              plant_solution=lambda xp, u, t, dt: xp + dt * u)
    >>> loop = SampledLoop(build, [1.0], [], horizon=1.0)
    >>> loop.n_samples
    10
    """

    build: Callable[[MemberStreams, float], SampledDataSystem]
    plant0: np.ndarray
    controller0: np.ndarray
    horizon: float
    hold: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "plant0", np.asarray(self.plant0, dtype=float).reshape(-1))
        object.__setattr__(
            self, "controller0", np.asarray(self.controller0, dtype=float).reshape(-1)
        )
        if isinstance(self.hold, bool) or not isinstance(self.hold, int) or self.hold < 1:
            raise ValueError(f"`hold` must be an integer >= 1, got {self.hold!r}")

    @property
    def period(self) -> float:
        """The controller's period [s]."""
        return self.build(ScheduledNoise(np.zeros((1, 1))), 0.0).period

    @property
    def n_samples(self) -> int:
        """Controller periods in the horizon."""
        return sample_count(self.horizon, self.period)

    @property
    def steps(self) -> int:
        """Noise values of a schedule."""
        return math.ceil((self.n_samples + 1) / self.hold)

    def scores(self, requirement: Requirement, bound: float, values: np.ndarray) -> np.ndarray:
        """The robustness of each schedule of ``values`` (shape ``(B, steps)``) at the
        lock-step batch's samples."""
        noise = ScheduledNoise(values, hold=self.hold)
        system = stepped(self.build(noise, bound), noise)
        n = values.shape[0]
        running = requirement.running(n)
        run = simulate_ensemble(
            system,
            np.tile(self.plant0, (n, 1)),
            np.tile(self.controller0, (n, 1)),
            n_samples=self.n_samples,
            record_every=None,
            observe=lambda k, t, xp, xc, members: running.update(t, xp, members),
            streams=noise,
        )
        running.update(run.end_time, run.plant_final, np.arange(n))
        return running.values()

    def replay(self, requirement: Requirement, bound: float, values: np.ndarray):
        """``(robustness, arc, plant)`` of one schedule (shape ``(steps,)``) under
        :func:`hybrid.simulate`."""
        noise = ScheduledNoise(np.asarray(values, dtype=float)[None, :], hold=self.hold)
        system = stepped(self.build(noise, bound), noise)
        noise.select([0])
        x0 = system.initial_state(self.plant0, self.controller0)
        arc = simulate(system, x0, (0.0, self.n_samples * system.period), self.n_samples + 1)
        plant = arc.x[:, : system.n_plant]
        return requirement.robustness(arc.t, plant), arc, plant


def falsify_sampled(
    loop: SampledLoop,
    requirement: Requirement,
    bound: float,
    *,
    budget: int,
    population: int,
    restarts: int,
    seed: int,
    warm: Falsification | None = None,
) -> Falsification:
    """The worst schedule the cross-entropy search finds for ``loop`` (module docstring).

    Parameters
    ----------
    loop : SampledLoop
    requirement : Requirement
    bound : float
        ``EPS`` >= 0.
    budget : int
        Candidates in all, >= ``population * restarts``.
    population : int
        Candidates per generation (one lock-step batch).
    restarts : int
        Independent seeded searches, >= 1.
    seed : int
        Root of every draw.
    warm : Falsification, optional
        The first restart's distribution is centred on its schedule.

    Returns
    -------
    Falsification
    """
    generations = max(1, budget // (population * restarts))
    best, best_value, evaluations = None, math.inf, 0
    for r, child in enumerate(np.random.SeedSequence(seed).spawn(restarts)):
        mean0 = None
        if r == 0 and warm is not None and warm.bound > 0:
            mean0 = np.clip(warm.noise[:, 0] / warm.bound, -1.0, 1.0)
        search = CrossEntropy(loop.steps, population, np.random.default_rng(child), mean0=mean0)
        for _ in range(generations):
            candidates = search.ask()
            search.tell(loop.scores(requirement, bound, candidates))
            evaluations += population
        if search.best_value < best_value:
            best, best_value = search.best, search.best_value
    robustness, arc, plant = loop.replay(requirement, bound, best)
    noise = bound * best[:, None]
    return Falsification(
        robustness=robustness,
        noise=noise,
        noise_period=loop.hold * loop.period,
        bound=float(bound),
        arc=arc,
        plant=plant,
        search_robustness=best_value,
        evaluations=evaluations,
        method="cross-entropy",
    )
