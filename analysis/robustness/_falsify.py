"""The entry point: the worst bounded noise for a model and a requirement, and the noise
margin (the smallest bound at which a violation is found)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from analysis.robustness._pointmass import PointMassLoop
from analysis.robustness._requirements import Requirement
from analysis.robustness._result import Falsification
from analysis.robustness._sampled import SampledLoop, falsify_sampled
from analysis.robustness._shooting import falsify_shooting

__all__ = ["Margin", "falsify", "noise_margin"]

#: Candidates per generation of the sampling search unless told.
POPULATION = 200


def _count(name: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ValueError(f"`{name}` must be an integer >= {minimum}, got {value!r}")
    return value


def _bound(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"`{name}` must be a number >= 0, got {value!r}")
    if not (math.isfinite(value) and value >= 0):
        raise ValueError(f"`{name}` must be finite and >= 0, got {value!r}")
    return float(value)


def falsify(
    model: SampledLoop | PointMassLoop,
    requirement: Requirement,
    bound: float,
    *,
    budget: int | None = None,
    seed: int = 0,
    restarts: int | None = None,
    population: int | None = None,
    warm: Falsification | None = None,
) -> Falsification:
    """Search the noise with ``|n| <= bound`` for the one that violates ``requirement`` most.

    A :class:`SampledLoop` (any sampled-data loop the ensemble engine runs, drawing
    its noise from the streams it is given) is searched by the cross-entropy
    method, each generation one lock-step batch
    (:func:`~analysis.robustness._sampled.falsify_sampled`); a
    :class:`PointMassLoop` by direct multiple shooting with IPOPT, the HAF's mode
    sequence iterated to a fixed point (:mod:`analysis.robustness._shooting`).
    Either way the answer is the best noise's trajectory replayed by
    :func:`hybrid.simulate`, and its robustness.

    Parameters
    ----------
    model : SampledLoop or PointMassLoop
        The loop from one start.
    requirement : Requirement
        What must hold (:func:`clear`, :func:`reach`, ``&``, or a user's own).
    bound : float
        ``EPS`` >= 0: every noise value lies in ``[-EPS, EPS]``.
    budget : int, optional
        Trajectories the search may evaluate, >= 1: candidates of the sampling
        search (default 2000; at least ``population * restarts``), IPOPT solves
        of the gradient search (default 2 per restart; split over the restarts, at least
        one each; each solve is replayed).
    seed : int
        Root of every random draw (the candidates, the restarts' initial noise), >= 0.
    restarts : int, optional
        Independent searches, >= 1: default 1 for the sampling search; 2 for the gradient
        search, from no noise and from the noise that reads the position on line M
        (:mod:`analysis.robustness._shooting`).
    population : int, optional
        Candidates per generation of the sampling search (default ``min(200, budget)``).
    warm : Falsification, optional
        An earlier result to start from (its noise scaled to ``bound``): the gradient
        search's first solve starts from its noise and mode sequence, the sampling
        search's first distribution is centred on it (:func:`noise_margin`'s steps).

    Returns
    -------
    Falsification

    Raises
    ------
    ValueError
        For a negative or non-finite ``bound``, a ``budget``, ``restarts`` or
        ``population`` below its minimum, a negative ``seed`` or an unknown
        kind of model, before any work.

    Examples
    --------
    An integrator ``x' = u`` under sampled feedback ``u = -2 (x + n)``, required to
    end at ``x >= 0`` from ``x(0) = 1``: the worst noise is ``n = +EPS`` throughout.

    >>> from hybrid import SampledDataSystem
    >>> from analysis.robustness import Requirement, SampledLoop, falsify
    >>> def build(noise, bound):
    ...     def controller(xc, y, t, k):
    ...         return xc, -2.0 * (y + noise.normal(0.0, bound, size=y.shape))
    ...     return SampledDataSystem(lambda xp, u, t: u, controller, 0.1, 1, 0, 1,
    ...                              plant_solution=lambda xp, u, t, dt: xp + dt * u)
    >>> loop = SampledLoop(build, [1.0], [], horizon=1.0)
    >>> positive = Requirement("x(T) >= 0", final=lambda t, xp: xp[..., 0])
    >>> result = falsify(loop, positive, 0.5, budget=3000, population=100)
    >>> worst = 0.8 ** 10 - 0.5 * (1 - 0.8 ** 10)   # all n_k = +EPS
    >>> abs(result.robustness - worst) < 1e-9, result.violated
    (True, True)
    """
    bound = _bound("bound", bound)
    if restarts is None:
        restarts = 2 if isinstance(model, PointMassLoop) else 1
    restarts = _count("restarts", restarts)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"`seed` must be an integer >= 0, got {seed!r}")
    if warm is not None and not isinstance(warm, Falsification):
        raise ValueError(f"`warm` must be a Falsification, got {warm!r}")
    if not isinstance(requirement, Requirement):
        raise ValueError(f"`requirement` must be a Requirement, got {requirement!r}")
    if isinstance(model, SampledLoop):
        budget = _count("budget", 2000 if budget is None else budget)
        population = _count("population", min(POPULATION, budget) if population is None
                            else population, 2)  # fmt: skip
        if budget < population * restarts:
            raise ValueError(
                f"`budget` {budget} is less than one generation of {population} candidates "
                f"for each of {restarts} restarts"
            )
        return falsify_sampled(
            model, requirement, bound, budget=budget, population=population,
            restarts=restarts, seed=seed, warm=warm,
        )  # fmt: skip
    if isinstance(model, PointMassLoop):
        budget = _count("budget", 2 * restarts if budget is None else budget)
        iterations = max(1, budget // restarts)
        return falsify_shooting(
            model, requirement, bound, restarts=restarts, iterations=iterations, seed=seed,
            warm=warm,
        )  # fmt: skip
    raise ValueError(f"`model` must be a SampledLoop or a PointMassLoop, got {model!r}")


@dataclass(frozen=True)
class Margin:
    """The noise margin of one start, bracketed by bisection.

    Attributes
    ----------
    low : float
        The largest bound tried at which no violation was found (0 if one was found
        without noise).
    high : float
        The smallest bound at which a violation was found (``inf`` if none up to
        ``upper``): the margin.
    certificate : Falsification
        The violation at ``high`` (else the search at ``upper``).
    evaluations : int
        Trajectories evaluated in all.
    """

    low: float
    high: float
    certificate: Falsification
    evaluations: int

    @property
    def margin(self) -> float:
        """``high``: the smallest bound at which a violation was found."""
        return self.high


def noise_margin(
    model: SampledLoop | PointMassLoop,
    requirement: Requirement,
    upper: float,
    *,
    steps: int = 10,
    **search,
) -> Margin:
    """The smallest ``EPS`` at which :func:`falsify` finds a violation, by bisection on
    ``[0, upper]`` (``steps`` halvings after the two ends), each step's search started
    from the last violation found (``warm``).

    A search that finds none proves none; the margin found is an upper bound of the
    true one, and it falls as the search's ``budget`` grows.

    Parameters
    ----------
    model, requirement
        As for :func:`falsify`.
    upper : float
        The largest bound tried, > 0.
    steps : int
        Bisection steps, >= 1.
    **search
        ``budget``, ``seed``, ``restarts``, ``population`` of :func:`falsify`.

    Returns
    -------
    Margin
    """
    upper = _bound("upper", upper)
    if upper == 0:
        raise ValueError("`upper` must be > 0, got 0")
    steps = _count("steps", steps)
    zero = falsify(model, requirement, 0.0, **search)
    evaluations = zero.evaluations
    if zero.violated:
        return Margin(0.0, 0.0, zero, evaluations)
    top = falsify(model, requirement, upper, warm=zero, **search)
    evaluations += top.evaluations
    if not top.violated:
        return Margin(upper, math.inf, top, evaluations)
    low, high, certificate = 0.0, upper, top
    for _ in range(steps):
        middle = 0.5 * (low + high)
        found = falsify(model, requirement, middle, warm=certificate, **search)
        evaluations += found.evaluations
        if found.violated:
            high, certificate = middle, found
        else:
            low = middle
    return Margin(low, high, certificate, evaluations)
