"""Running an obstacle-avoidance preset: every run's trajectory and mode, in any model and engine.

The unicycle presets run as Chapter 3's do (:func:`analysis.seeking.run_preset`):
``model="zoh"``, the 40 Hz leaders of Section 3-2 fed the obstacle by a
sensing model at the LiDAR's 10 Hz, on the lock-step ensemble engine (all runs
at once, default) or, run by run, on the event-driven solver; or
``model="continuous"``, the continuous leaders under :func:`hybrid.simulate`
(the true circle, no sensing model). The point mass of [19] is continuous
only. Noise comes from the preset's per-run streams, so run ``i`` is the same
on either engine and in any batch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis.seeking import resolve_engine, sample_count, states_at_samples
from hybrid import simulate, simulate_ensemble
from models.avoidance import (
    AvoidancePreset,
    apf_leader,
    apf_zoh_leader,
    haf_leader,
    haf_leader_initial_state,
    haf_zoh_controller_state,
    haf_zoh_leader,
    pointmass_apf,
    pointmass_haf,
)
from models.drive import Drive
from models.presets import get_preset, list_presets
from models.seeker import continuous_seeker, zoh_controller_state, zoh_seeker
from models.sensing import RPLIDAR_A2, CircleTracker, Sensing
from models.source_seeking import initial_filter_state

__all__ = [
    "DEFAULT_SENSING",
    "DEFAULT_TRACKING",
    "MAX_STEP",
    "PLANTS",
    "SENSING_MODELS",
    "AvoidanceRuns",
    "resolve_plant",
    "resolve_run",
    "resolve_sensing",
    "resolve_tracking",
    "rosbot_drive",
    "run_avoidance",
]

#: The sensing models a 40 Hz leader can be fed (:class:`models.sensing.Sensing`).
SENSING_MODELS = ("perfect", "analytic", "raycast")
#: The default: the thesis's scan and circle fit (Eq. 4-2.4) in closed form, with the
#: RPLIDAR A2's range noise (docs/thesis-mapping.md, "Chapter 4 scenarios").
DEFAULT_SENSING = "analytic"
#: The detections pass the obstacle_detector's Kalman tracker with the thesis's
#: figures (Section 4-3: R = 1, Q = 0.01, rate variance 0.1, 100 Hz) by default.
DEFAULT_TRACKING = True
#: The vehicles of the 40 Hz leaders: Eq. 3-1.2's kinematic unicycle (default, as the
#: record of docs/thesis-mapping.md was measured) or Chapter 3's calibrated ROSbot drive.
PLANTS = ("kinematic", "drive")
#: Largest ODE step of the continuous automata [s]: their jump sets are bounded (the
#: perimeter), so a longer step could cross a guard unseen.
MAX_STEP = 0.05

#: Called with the simulated time [s] just completed, summed over runs.
Progress = Callable[[float], None]


@dataclass(frozen=True)
class AvoidanceRuns:
    """Trajectories of a preset's runs: ``runs[i] = (t, poses, q)``.

    Parameters
    ----------
    preset : AvoidancePreset
        The preset that ran.
    model : str
        ``"zoh"``, ``"continuous"`` (unicycle) or ``"pointmass"``.
    engine : str
        ``"ensemble"`` or ``"simulate"``.
    sensing : str
        The sensing model of the 40 Hz leaders, ``"true circle"`` or ``"none"``.
    runs : tuple of (t, poses, q)
        Sample times (n,) [s], poses ``(x, y, theta)`` (n, 3) (the point mass's
        ``theta`` is its direction of travel) and the HAF's mode at each sample
        (n,), or None for a law without modes.
    tracking : bool
        Whether the detections passed the Kalman tracker (False without sensing).
    plant : str
        ``"kinematic"`` or ``"drive"`` (the 40 Hz leaders' vehicle; ``"kinematic"``
        for the continuous models and the point mass).
    """

    preset: AvoidancePreset
    model: str
    engine: str
    sensing: str
    runs: tuple[tuple[np.ndarray, np.ndarray, np.ndarray | None], ...]
    tracking: bool = False
    plant: str = "kinematic"

    @property
    def context(self) -> str:
        """How the runs were made, in one line (:func:`run_context`)."""
        return run_context(self.model, self.engine, self.sensing, self.tracking, self.plant)


def run_context(model: str, engine: str, sensing: str, tracking: bool, plant: str) -> str:
    """One line saying how a preset's runs are made, for tables and figure titles.

    Parameters
    ----------
    model, engine, sensing : str
        As :class:`AvoidanceRuns` has them.
    tracking : bool
        Whether the detections pass the Kalman tracker.
    plant : str
        ``"kinematic"`` or ``"drive"``.

    Examples
    --------
    >>> run_context("zoh", "ensemble", "analytic", True, "kinematic")
    'zoh model, ensemble engine, sensing: analytic, tracked'
    """
    context = f"{model} model, {engine} engine, sensing: {sensing}"
    context += ", tracked" if tracking else ""
    return context + (", ROSbot drive" if plant == "drive" else "")


def resolve_sensing(preset: AvoidancePreset, model: str, sensing: str | None) -> str:
    """The sensing model a run uses: ``sensing``, the default, or the true circle.

    Parameters
    ----------
    preset : AvoidancePreset
    model : str
        ``"zoh"`` or ``"continuous"`` (``"pointmass"`` for the point mass).
    sensing : str or None
        One of :data:`SENSING_MODELS`, or None for the default.

    Returns
    -------
    str
        :data:`DEFAULT_SENSING` for a 40 Hz leader, ``"true circle"`` where the
        law knows the obstacle (continuous leaders, the point mass), ``"none"``
        for a law without avoidance.

    Raises
    ------
    ValueError
        Naming ``--sensing``: an unknown model, or one given where no sensing is done.

    Examples
    --------
    >>> from models.avoidance import get_avoidance_preset
    >>> resolve_sensing(get_avoidance_preset("figB-3"), "zoh", None)
    'analytic'
    """
    if sensing is not None and sensing not in SENSING_MODELS:
        raise ValueError(f"--sensing must be one of {SENSING_MODELS}, got {sensing!r}")
    senses = preset.law != "none" and preset.plant == "unicycle" and model == "zoh"
    if not senses:
        if sensing is not None:
            where = "a law without avoidance" if preset.law == "none" else f"the {model} model"
            raise ValueError(
                f"--sensing feeds the 40 Hz leaders (--model zoh); {preset.name} runs "
                f"{where}, which senses nothing or knows the true circle"
            )
        return "none" if preset.law == "none" else "true circle"
    return sensing or DEFAULT_SENSING


def resolve_tracking(sensing: str, tracking: bool | None) -> bool:
    """Whether the detections of a run pass the Kalman tracker.

    Parameters
    ----------
    sensing : str
        The run's sensing (:func:`resolve_sensing`).
    tracking : bool or None
        The user's choice, None for :data:`DEFAULT_TRACKING`.

    Returns
    -------
    bool
        False where nothing is sensed.

    Raises
    ------
    ValueError
        Naming ``--tracking`` where nothing is sensed.

    Examples
    --------
    >>> resolve_tracking("analytic", None), resolve_tracking("perfect", False)
    (True, False)
    >>> resolve_tracking("true circle", True)
    Traceback (most recent call last):
    ...
    ValueError: --tracking filters the detections of a sensing model; this run senses nothing ...
    """
    if sensing in ("none", "true circle"):
        if tracking is not None:
            raise ValueError(
                f"--tracking filters the detections of a sensing model; this run senses "
                f"nothing (sensing: {sensing}), got --tracking {'on' if tracking else 'off'}"
            )
        return False
    return DEFAULT_TRACKING if tracking is None else bool(tracking)


def rosbot_drive() -> Drive:
    """The ROSbot drive of Chapter 3's presets (calibrated against Appendix A).

    Examples
    --------
    >>> d = rosbot_drive()
    >>> d.accel, d.angular_accel
    (0.3, 3.0)
    """
    return get_preset(list_presets()[0]).drive


def resolve_plant(preset: AvoidancePreset, model: str, plant: str | None) -> str:
    """The vehicle of a run: ``plant``, or ``"kinematic"``.

    Parameters
    ----------
    preset : AvoidancePreset
    model : str
        ``"zoh"``, ``"continuous"`` or ``"pointmass"``.
    plant : str or None
        One of :data:`PLANTS`, or None for ``"kinematic"``.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        Naming ``--plant``: an unknown plant, or ``"drive"`` where the model is
        continuous or the point mass.

    Examples
    --------
    >>> from models.avoidance import get_avoidance_preset
    >>> resolve_plant(get_avoidance_preset("figB-3"), "zoh", "drive")
    'drive'
    >>> resolve_plant(get_avoidance_preset("figB-3"), "continuous", "drive")
    Traceback (most recent call last):
    ...
    ValueError: --plant drive is the 40 Hz loop's vehicle (--model zoh); ...
    """
    if plant is not None and plant not in PLANTS:
        raise ValueError(f"--plant must be one of {PLANTS}, got {plant!r}")
    if plant == "drive" and (model != "zoh" or preset.plant != "unicycle"):
        raise ValueError(
            f"--plant drive is the 40 Hz loop's vehicle (--model zoh); {preset.name} runs "
            f"the {model} model"
        )
    return plant or "kinematic"


def _sensing(name: str, tracking: bool) -> Sensing | None:
    if name in ("none", "true circle"):
        return None
    return Sensing(lidar=RPLIDAR_A2, model=name, tracking=CircleTracker() if tracking else None)


def _zoh_loop(preset: AvoidancePreset, sensing: Sensing | None, rng, drive: Drive | None):
    """The 40 Hz loop and its initial controller states, and the mode's index in them."""
    seeking, center, radius = preset.seeking, preset.obstacle_center, preset.obstacle_radius
    poses = preset.initial_poses()
    if preset.law == "none":
        loop = zoh_seeker(seeking, rng=rng, drive=drive)
        return loop, zoh_controller_state(poses, seeking, drive=drive), None
    if preset.law == "apf":
        loop = apf_zoh_leader(
            seeking, preset.apf, center, radius, rng=rng, sensing=sensing, drive=drive
        )
        return loop, np.zeros((len(poses), loop.n_controller)), None
    loop = haf_zoh_leader(
        seeking, preset.haf, center, radius, rng=rng, sensing=sensing, drive=drive
    )
    xc0 = haf_zoh_controller_state(poses, seeking, preset.haf, center, sensing=sensing, drive=drive)
    return loop, xc0, 2


def _streams(preset: AvoidancePreset, sensing: Sensing | None):
    noisy = preset.seeking.noise_std > 0 or (
        sensing is not None and sensing.model != "perfect" and sensing.lidar.noise_std > 0
    )
    return preset.noise_streams() if noisy else None


def _ensemble(preset, sensing, drive, n_samples, report):
    streams = _streams(preset, sensing)
    loop, xc0, q_index = _zoh_loop(preset, sensing, streams, drive)
    modes = np.zeros((n_samples + 1, preset.n_runs))

    def observe(k, t, xp, xc, members):
        if q_index is not None:
            modes[k, members] = xc[:, q_index]
        if k:
            report(len(members) * preset.seeking.T)

    result = simulate_ensemble(
        loop, preset.initial_poses(), xc0, n_samples=n_samples, observe=observe, streams=streams
    )
    runs = []
    for i in range(preset.n_runs):
        t, poses = result.member_history(i)
        runs.append((t, poses, None if q_index is None else _decided(modes[: len(t), i])))
    return tuple(runs)


def _decided(memory: np.ndarray) -> np.ndarray:
    """The mode decided at each sample, from the memory seen before it (shifted by one)."""
    return np.append(memory[1:], memory[-1]).astype(int)


def _simulated(preset, sensing, drive, n_samples, report):
    runs = []
    poses = preset.initial_poses()
    T = preset.seeking.T
    for i, pose in enumerate(poses):
        streams = _streams(preset, sensing)
        streams = streams.select([i]) if streams is not None else None
        loop, xc0, q_index = _zoh_loop(preset, sensing, streams, drive)
        arc = simulate(loop, loop.initial_state(pose, xc0[i]), (0.0, n_samples * T), 10 * n_samples)
        t, states = states_at_samples(arc, n_samples, T)
        plant, memory, _, _ = loop.split(states)
        q = None if q_index is None else _decided(memory[:, q_index])
        runs.append((t, plant, q))
        report(n_samples * T)
    return tuple(runs)


def _continuous(preset, report):
    runs = []
    seeking, center, radius = preset.seeking, preset.obstacle_center, preset.obstacle_radius
    for pose in preset.initial_poses():
        if preset.law == "haf":
            leader = haf_leader(seeking, preset.haf, center, radius)
            x0 = haf_leader_initial_state(leader, seeking, pose, center)
        else:
            leader = (
                continuous_seeker(seeking)
                if preset.law == "none"
                else apf_leader(seeking, preset.apf, center, radius)
            )
            x0 = np.r_[pose, initial_filter_state(pose, seeking)]
        arc = simulate(leader, x0, (0.0, preset.t_final), 10_000, max_step=MAX_STEP)
        q = leader.mode_indices(arc).astype(int) if preset.law == "haf" else None
        runs.append((arc.t, arc.x[:, :3], q))
        report(preset.t_final)
    return tuple(runs)


def _pointmass(preset, report):
    field, center, radius = preset.seeking.field, preset.obstacle_center, preset.obstacle_radius
    runs = []
    for pose in preset.initial_poses():
        if preset.law == "haf":
            automaton = pointmass_haf(field, center, radius, preset.haf)
            x0 = automaton.initial_state("0", pose[:2])
        else:
            automaton = pointmass_apf(field, center, radius, preset.apf)
            x0 = automaton.initial_state("apf", pose[:2])
        arc = simulate(automaton.system, x0, (0.0, preset.t_final), 50, max_step=MAX_STEP)
        step = np.diff(arc.x[:, :2], axis=0, prepend=arc.x[:1, :2])
        heading = np.arctan2(step[:, 1], step[:, 0])
        poses = np.column_stack([arc.x[:, :2], heading])
        q = automaton.mode_indices(arc).astype(int) if preset.law == "haf" else None
        runs.append((arc.t, poses, q))
        report(preset.t_final)
    return tuple(runs)


def run_avoidance(
    preset: AvoidancePreset,
    *,
    model: str | None = None,
    engine: str | None = None,
    sensing: str | None = None,
    tracking: bool | None = None,
    plant: str | None = None,
    progress: Progress | None = None,
) -> AvoidanceRuns:
    """Simulate every run of an obstacle-avoidance preset.

    Parameters
    ----------
    preset : AvoidancePreset
        The scenario (law, plant, parameters, starts, horizon, seed).
    model : {"zoh", "continuous"}, optional
        Unicycle presets: the 40 Hz leaders (default) or the continuous ones.
        The point mass takes no model.
    engine : {"ensemble", "simulate"}, optional
        The 40 Hz model's engine (default ``"ensemble"``); continuous models run
        under ``"simulate"``.
    sensing : {"perfect", "analytic", "raycast"}, optional
        What feeds the 40 Hz leaders the obstacle (default :data:`DEFAULT_SENSING`).
    tracking : bool, optional
        Pass the detections through the Kalman tracker (default
        :data:`DEFAULT_TRACKING`; only with a sensing model).
    plant : {"kinematic", "drive"}, optional
        The 40 Hz loop's vehicle: Eq. 3-1.2's unicycle (default) or the ROSbot
        drive of Chapter 3's presets (:func:`rosbot_drive`).
    progress : callable, optional
        Called with simulated seconds completed, summed over runs.

    Returns
    -------
    AvoidanceRuns
        The 40 Hz runs at their ``n + 1`` samples; the continuous ones at the
        solver's points.

    Examples
    --------
    >>> import dataclasses
    >>> from models.avoidance import get_avoidance_preset
    >>> preset = dataclasses.replace(get_avoidance_preset("figB-5"), n_runs=2, t_final=1.0)
    >>> runs = run_avoidance(preset, sensing="perfect")
    >>> [(len(t), int(q[-1])) for t, _, q in runs.runs]
    [(41, 0), (41, 0)]
    """
    report = progress or (lambda seconds: None)
    model, engine, used = resolve_run(preset, model, engine, sensing)
    tracked = resolve_tracking(used, tracking)
    plant = resolve_plant(preset, model, plant)
    drive = rosbot_drive() if plant == "drive" else None
    if model == "pointmass":
        runs = _pointmass(preset, report)
    elif model == "continuous":
        runs = _continuous(preset, report)
    else:
        n_samples = sample_count(preset.t_final, preset.seeking.T)
        run = _ensemble if engine == "ensemble" else _simulated
        runs = run(preset, _sensing(used, tracked), drive, n_samples, report)
    return AvoidanceRuns(preset, model, engine, used, runs, tracked, plant)


def resolve_run(
    preset: AvoidancePreset, model: str | None, engine: str | None, sensing: str | None
) -> tuple[str, str, str]:
    """The model, engine and sensing a run of ``preset`` uses, or an error naming the flag.

    Parameters
    ----------
    preset : AvoidancePreset
    model, engine, sensing : str or None
        As for :func:`run_avoidance`; None for the defaults.

    Returns
    -------
    (model, engine, sensing) : tuple of str
        ``model`` is ``"pointmass"`` for the point mass.

    Raises
    ------
    ValueError
        For a model or engine the preset cannot run, or ``sensing`` where none is done.

    Examples
    --------
    >>> from models.avoidance import get_avoidance_preset
    >>> resolve_run(get_avoidance_preset("figB-5"), None, None, None)
    ('zoh', 'ensemble', 'analytic')
    >>> resolve_run(get_avoidance_preset("pointmass-haf"), "zoh", None, None)
    Traceback (most recent call last):
    ...
    ValueError: pointmass-haf is the continuous point mass: it takes no --model ...
    """
    if preset.plant == "pointmass":
        if model is not None or engine not in (None, "simulate"):
            raise ValueError(
                f"{preset.name} is the continuous point mass: it takes no --model and "
                f"runs on --engine simulate only, got --model {model} --engine {engine}"
            )
        return "pointmass", "simulate", resolve_sensing(preset, "pointmass", sensing)
    model = model or "zoh"
    if model == "continuous" and engine == "ensemble":
        raise ValueError(
            "--engine ensemble runs sampled-data models only; with --model continuous "
            "use --engine simulate"
        )
    engine = resolve_engine(model, engine)
    return model, engine, resolve_sensing(preset, model, sensing)
