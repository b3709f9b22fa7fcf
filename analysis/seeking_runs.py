"""Running a Chapter 3 preset: every run's sampled trajectory, in any model and engine.

``model="zoh"`` is the 40 Hz implementation of Section 3-2, run either by the
lock-step ensemble engine (``engine="ensemble"``, all runs at once) or by the
event-driven solver on its hybrid form (``engine="simulate"``, one run at a
time). ``model="continuous"`` is the scheme of Fig. 3-2 under the ODE solver,
all runs integrated together as one ODE (:func:`hybrid.replicate`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from hybrid import replicate, simulate, simulate_ensemble, split_replicas
from models.presets import Preset
from models.seeker import continuous_seeker, zoh_controller_state, zoh_seeker
from models.source_seeking import initial_filter_state

__all__ = ["MODELS", "SeekingRuns", "run_preset"]

MODELS = ("zoh", "continuous")
ENGINES = ("ensemble", "simulate")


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
    """

    preset: Preset
    model: str
    engine: str
    runs: tuple[tuple[np.ndarray, np.ndarray], ...]

    @property
    def source(self) -> tuple[float, float]:
        return self.preset.params.field.source


def _check(model: str, engine: str | None) -> str:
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


def run_preset(
    preset: Preset,
    *,
    model: str = "zoh",
    engine: str | None = None,
    period: float | None = None,
    max_step: float = math.inf,
    rtol: float = 1e-8,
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
    """
    engine = _check(model, engine)
    params = preset.params if period is None else dataclasses.replace(preset.params, T=period)
    poses = preset.initial_poses()
    n_samples = round(preset.t_final / params.T)
    if model == "continuous":
        # all runs as one ODE: the batched flow map costs per call, not per run
        preset = dataclasses.replace(preset, drive=None)  # Fig. 3-2 is the kinematic loop
        n = len(poses)
        z0 = np.concatenate([np.r_[pose, initial_filter_state(pose, params)] for pose in poses])
        system = replicate(continuous_seeker(params), n)
        arc = simulate(
            system, z0, (0.0, preset.t_final), 0, max_step=max_step, rtol=rtol, atol=rtol / 100
        )
        runs = [(run.t, run.x[:, :3]) for run in split_replicas(arc, n)]
    elif engine == "ensemble":
        loop = zoh_seeker(
            params, drive=preset.drive, rng=preset.noise_rng() if params.noise_std else None
        )
        result = simulate_ensemble(
            loop,
            poses,
            zoh_controller_state(poses, params, drive=preset.drive),
            n_samples=n_samples,
        )
        runs = [result.member_history(i) for i in range(len(poses))]
    else:
        runs = []
        for pose in poses:
            loop = zoh_seeker(
                params, drive=preset.drive, rng=preset.noise_rng() if params.noise_std else None
            )
            z0 = loop.hybrid_initial_state(
                pose, zoh_controller_state(pose, params, drive=preset.drive)
            )
            # the samples themselves; the horizon stops just short of the last one
            arc = simulate(
                loop.hybrid_system(), z0, (0.0, n_samples * params.T - 1e-9), 10 * n_samples
            )
            at_samples = arc.x[arc.jump_indices]
            runs.append((arc.t[arc.jump_indices], loop.split(at_samples)[0]))
    return SeekingRuns(preset, model, engine, tuple(runs))
