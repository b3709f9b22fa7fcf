"""Running a Chapter 3 preset: every run's sampled trajectory, in any model and engine.

``model="zoh"`` is the 40 Hz implementation of Section 3-2, run either by the
lock-step ensemble engine (``engine="ensemble"``, all runs at once) or by the
event-driven solver on its hybrid form (``engine="simulate"``, one run at a
time). ``model="continuous"`` is the scheme of Fig. 3-2 under the ODE solver,
all runs integrated together as one ODE (:func:`hybrid.replicate`), on the
preset's plant: with its drive in continuous time
(:func:`models.drive.drive_rates`) or, without one, Eq. 3-1.2.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hybrid import replicate, simulate, split_replicas
from models.backends import BACKEND_CHOICES
from models.drive import REGULARISATION_TAU
from models.presets import Preset
from models.seeker import (
    continuous_seeker,
    seeker_backend,
    simulate_zoh_seeker,
    zoh_controller_state,
    zoh_seeker,
)
from models.source_seeking import continuous_drive, initial_filter_state

__all__ = [
    "ENGINES",
    "MODELS",
    "SeekingRuns",
    "resolve_engine",
    "resolve_run_backend",
    "run_preset",
    "sample_count",
    "states_at_samples",
]

#: The models :func:`run_preset` runs.
MODELS = ("zoh", "continuous")
#: The engines of the ZOH model.
ENGINES = ("ensemble", "simulate")

#: Called with the simulated time [s] just completed, summed over runs.
Progress = Callable[[float], None]


@dataclass(frozen=True)
class SeekingRuns:
    """Trajectories of a preset's runs: ``runs[i] = (t, poses)`` with poses ``(n, 3)``.

    Made by :func:`run_preset`; ``source`` is the source of the preset's field.

    Parameters
    ----------
    preset : Preset
        The preset that was run.
    model : str
        ``"zoh"`` (the 40 Hz loop of Section 3-2) or ``"continuous"`` (Fig. 3-2).
    engine : str
        Engine that ran it, ``"ensemble"`` or ``"simulate"`` (resolved: never None).
    runs : tuple of (t, poses)
        One entry per initial pose: sample times ``t`` (n,) [s] and poses
        ``(x, y, theta)`` (n, 3) of the vehicle centre.
    backend : str
        The model code that ran: ``"numba"`` (the ensemble's compiled loop) or
        ``"numpy"`` (default).
    """

    preset: Preset
    model: str
    engine: str
    runs: tuple[tuple[np.ndarray, np.ndarray], ...]
    backend: str = "numpy"

    @property
    def source(self) -> tuple[float, float]:
        return self.preset.params.field.source

    @property
    def plant(self) -> str:
        """The plant that ran, in words: the preset's (:attr:`models.presets.Preset.model`),
        its drive regularised in the continuous model (:func:`models.drive.drive_rates`).

        Examples
        --------
        >>> import dataclasses
        >>> from models.presets import get_preset
        >>> preset = dataclasses.replace(get_preset("fig3-7"), n_runs=1, t_final=0.05)
        >>> run_preset(preset, model="continuous").plant.split("), ")[1]
        'in continuous time, lag floored at 0.001 s'
        """
        drive = self.preset.drive
        if self.model != "continuous" or drive is None or drive.is_kinematic:
            return self.preset.model
        return f"{self.preset.model}, in continuous time, lag floored at {REGULARISATION_TAU:g} s"


def resolve_engine(model: str, engine: str | None) -> str:
    """The engine that runs ``model``: ``engine``, or the model's default if None.

    Parameters
    ----------
    model : str
        One of :data:`MODELS`.
    engine : str or None
        One of :data:`ENGINES`, or None: ``"ensemble"`` for ``"zoh"``,
        ``"simulate"`` for ``"continuous"``.

    Returns
    -------
    str
        The engine.

    Raises
    ------
    ValueError
        For an unknown model or engine, or the ensemble engine with the
        continuous model (it runs sampled-data systems only).

    Examples
    --------
    >>> resolve_engine("zoh", None), resolve_engine("continuous", None)
    ('ensemble', 'simulate')
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    engine = engine or ("ensemble" if model == "zoh" else "simulate")
    if engine not in ENGINES:
        raise ValueError(f"engine must be one of {ENGINES}, got {engine!r}")
    if model == "continuous" and engine == "ensemble":
        raise ValueError(
            "engine 'ensemble' runs sampled-data models only; use model='zoh' or engine='simulate'"
        )
    return engine


#: Samples a horizon may hold: float64 counts integers exactly up to 2**53.
MAX_SAMPLES = 2**53


def sample_count(t_final: float, period: float) -> int:
    """Controller periods in a horizon: ``round(t_final / period)``, at least 1.

    Every engine records the ``sample_count + 1`` sample instants
    ``0, T, ..., n T`` of Eq. 3-2.1's clock, so their metrics are computed on
    the same grid (a horizon that is not a whole number of periods is rounded
    to the nearest one).

    Parameters
    ----------
    t_final : float
        Horizon [s], > 0.
    period : float
        Controller period ``T`` [s], > 0.

    Returns
    -------
    int
        ``n >= 1``.

    Raises
    ------
    ValueError
        For a horizon or period that is not finite and > 0, or a ratio of
        :data:`MAX_SAMPLES` or more (where ``round`` of an infinite ratio would
        overflow).

    Examples
    --------
    >>> sample_count(20.0, 0.025)
    800
    >>> sample_count(0.01, 0.025)
    1
    >>> sample_count(1e300, 0.025)
    Traceback (most recent call last):
    ...
    ValueError: t_final / period must be below 2**53 samples ...
    """
    if not (t_final > 0 and math.isfinite(t_final)):
        raise ValueError(f"t_final must be a finite number > 0 s, got {t_final!r}")
    if not (period > 0 and math.isfinite(period)):
        raise ValueError(f"period must be a finite number > 0 s, got {period!r}")
    n = t_final / period
    if not n < MAX_SAMPLES:
        raise ValueError(
            f"t_final / period must be below 2**53 samples (the sample instants k T are "
            f"exact float64 counts only that far), got t_final={t_final:g} s over "
            f"period={period:g} s ({n:.3g} samples)"
        )
    return max(1, round(n))


def states_at_samples(arc, n_samples: int, period: float):
    """A sampled-data arc's states at the sample instants ``0, T, ..., n T`` (n + 1 of them).

    The solver takes the sample jumps at ``0 .. n T``, the one at the horizon
    too (rule R7: a jump due at ``t_end`` is taken); sample ``k`` is the state
    before the jump at ``k T`` (an arc that ends at ``n T`` without that jump
    gives its end point). The plant (pose) does not jump, so a pre-jump state
    is the sample's pose; its controller part is the memory before the
    sample's update (as the ensemble engine's ``observe`` sees it).

    Parameters
    ----------
    arc : HybridArc
        A :func:`hybrid.simulate` solution of a sampled-data system run to ``n T``.
    n_samples : int
        ``n``.
    period : float
        ``T`` [s].

    Returns
    -------
    t : ndarray, shape (n + 1,)
    x : ndarray, shape (n + 1, n_state)
        The hybrid-form states (split them with ``SampledDataSystem.split``).
    """
    jumps = arc.jump_indices[arc.t[arc.jump_indices] < (n_samples + 0.5) * period]
    indices = jumps if len(jumps) == n_samples + 1 else np.append(jumps, len(arc.t) - 1)
    return arc.t[indices], arc.x[indices]


def run_preset(
    preset: Preset,
    *,
    model: str = "zoh",
    engine: str | None = None,
    period: float | None = None,
    max_step: float = math.inf,
    rtol: float = 1e-8,
    progress: Progress | None = None,
    backend: str = "auto",
) -> SeekingRuns:
    """Simulate every run of ``preset``.

    Parameters
    ----------
    preset
        The scenario (parameters, initial poses, horizon, seed).
    model
        ``"zoh"`` or ``"continuous"``.
    engine
        ``"ensemble"`` (default for ``"zoh"``) or ``"simulate"``.
    period
        Controller period of the ZOH model (default the preset's ``T`` = 1/40 s).
    max_step
        Largest ODE step of the continuous model [s] (default: RK45 chooses).
    rtol
        Relative tolerance of the continuous model (absolute: ``rtol / 100``).
        The extremum-seeking loop amplifies integration error: at the solver's
        default 1e-6, two exact renderings of the same loop differ by 0.09 m
        after 30 s; at 1e-9 by 3e-6 m.
    progress
        Called with the simulated time [s] just completed, summed over the
        runs (the total is ``n_runs * t_final``): after each run of the
        ``"simulate"`` engine, at each sample of the ensemble, at the end of
        the continuous model's one ODE (which meanwhile shows the solver's
        own bar over ``t``, :func:`hybrid.simulate`'s ``progress``); default
        None: no progress reported and no bar.
    backend
        The ensemble's model code (:func:`models.seeker.simulate_zoh_seeker`):
        ``"auto"`` (default: compiled where numba is installed and the kernel
        covers the preset), ``"numpy"`` or ``"numba"``. The other engines and
        the continuous model run on NumPy; ``"numba"`` with them is refused.

    Returns
    -------
    SeekingRuns
        Every run's trajectory. The ZOH model's runs, in either engine, are
        sampled at the ``n + 1`` instants ``k T`` of :func:`sample_count`.

    Examples
    --------
    >>> import dataclasses
    >>> from models.presets import get_preset
    >>> preset = dataclasses.replace(get_preset("fig3-8"), n_runs=2, t_final=0.5)
    >>> runs = run_preset(preset)
    >>> [len(t) for t, _ in runs.runs]
    [21, 21]
    """
    engine = resolve_engine(model, engine)
    params = preset.params if period is None else dataclasses.replace(preset.params, T=period)
    poses = preset.initial_poses()
    n_samples = sample_count(preset.t_final, params.T)
    report = progress or (lambda seconds: None)
    chosen = resolve_run_backend(preset, model, engine, backend, params=params)
    if model == "continuous":
        # all runs as one ODE: the batched flow map costs per call, not per run
        # the preset's drive in continuous time: the same plant as the sampled loop
        drive = continuous_drive(params, preset.drive)
        at_rest = np.zeros(0 if drive is None else 2)  # v_a, Omega_a: at rest, as the ZOH drive
        n = len(poses)
        z0 = np.concatenate(
            [np.r_[pose, at_rest, initial_filter_state(pose, params)] for pose in poses]
        )
        system = replicate(continuous_seeker(params, drive), n)
        arc = simulate(
            system,
            z0,
            (0.0, preset.t_final),
            0,
            max_step=max_step,
            rtol=rtol,
            atol=rtol / 100,
            dense_output=False,  # the metrics use the solver's own samples
            progress=progress is not None,
        )
        runs = [(run.t, run.x[:, :3]) for run in split_replicas(arc, n)]
        report(n * preset.t_final)
    elif engine == "ensemble":
        done = [0]

        def samples_done(k):
            report(len(poses) * (k - done[0]) * params.T)
            done[0] = k

        streams = preset.noise_streams() if params.noise_std else None
        result = simulate_zoh_seeker(
            params,
            poses,
            zoh_controller_state(poses, params, drive=preset.drive),
            n_samples=n_samples,
            drive=preset.drive,
            backend=chosen,
            streams=streams,
            progress=samples_done if progress else None,
        )
        runs = [result.member_history(i) for i in range(len(poses))]
    else:
        runs = []
        for i, pose in enumerate(poses):
            streams = preset.noise_streams().select([i]) if params.noise_std else None
            loop = zoh_seeker(params, drive=preset.drive, rng=streams)
            z0 = loop.initial_state(pose, zoh_controller_state(pose, params, drive=preset.drive))
            arc = simulate(
                loop, z0, (0.0, n_samples * params.T), 10 * n_samples, dense_output=False
            )
            t, at_samples = states_at_samples(arc, n_samples, params.T)
            runs.append((t, loop.split(at_samples)[0]))
            report(n_samples * params.T)
    return SeekingRuns(preset, model, engine, tuple(runs), chosen)


def resolve_run_backend(
    preset: Preset,
    model: str,
    engine: str,
    backend: str,
    *,
    params=None,
) -> str:
    """The backend :func:`run_preset` runs ``preset`` on (see its ``backend``).

    Parameters
    ----------
    preset : Preset
    model, engine : str
        Resolved (:func:`resolve_engine`).
    backend : {"auto", "numpy", "numba"}
    params : SourceSeekingParameters, optional
        The parameters that run (default the preset's).

    Returns
    -------
    str
        ``"numpy"`` or ``"numba"``.

    Raises
    ------
    ValueError
        For an unknown backend, ``"numba"`` with the continuous model or the
        ``"simulate"`` engine, or on a loop the kernel does not cover.

    Examples
    --------
    >>> from models.presets import get_preset
    >>> resolve_run_backend(get_preset("fig3-7"), "continuous", "simulate", "auto")
    'numpy'
    """
    if backend not in BACKEND_CHOICES:
        raise ValueError(f"backend must be one of {BACKEND_CHOICES}, got {backend!r}")
    if model != "zoh" or engine != "ensemble":
        if backend == "numba":
            raise ValueError(
                "backend 'numba' runs the ZOH model on the ensemble engine; "
                f"got model {model!r} with engine {engine!r}"
            )
        return "numpy"
    params = preset.params if params is None else params
    n_samples = sample_count(preset.t_final, params.T)
    # without the initial poses, which a check must not draw (--runs 1e9 is refused later)
    return seeker_backend(params, drive=preset.drive, n_samples=n_samples, backend=backend)
