"""The Chapter 4 and Appendix B presets as ``hybridkit run`` scenarios (``figB-3``, ``fig4-13``).

Each run classifies every run (reached, crashed, stuck, timeout) with its
clearance, safety region and modes, prints the counts beside the thesis's,
and draws the paths about the obstacle beside ``q`` against ``t`` (or the
distance to the source for a law without modes).
"""

from __future__ import annotations

import dataclasses
from functools import partial

from analysis.avoidance import (
    AvoidanceRuns,
    avoidance_figure,
    avoidance_metrics,
    outcome_table,
    resolve_plant,
    resolve_run,
    resolve_tracking,
    rosbot_drive,
    run_avoidance,
    run_context,
    summary,
)
from analysis.scenarios._contract import Progress, RunOptions, Scenario, ScenarioResult, Workload
from analysis.scenarios.source_seeking import BYTES_PER_SAMPLE
from analysis.seeking import sample_count
from models.avoidance import AvoidancePreset, get_avoidance_preset, list_avoidance_presets

__all__ = ["check", "preset_for", "run", "scenarios", "with_reading"]


def preset_for(name: str, options: RunOptions) -> AvoidancePreset:
    """The preset ``name`` under the reading profile, with ``--runs``, ``--seed``, ``--t-final``.

    The profile (``options.profile``, default ``calibrated``) writes the laws'
    readings of Chapter 4 and the seeker's of Chapter 3.

    Parameters
    ----------
    name : str
        A preset of :func:`models.avoidance.list_avoidance_presets`.
    options : RunOptions
        The user's options; ``None`` fields keep the preset's values.

    Returns
    -------
    AvoidancePreset

    Examples
    --------
    >>> preset_for("figB-3", RunOptions(runs=2, seed=1)).n_runs
    2
    """
    changes = {"n_runs": options.runs, "seed": options.seed, "t_final": options.t_final}
    changes = {k: v for k, v in changes.items() if v is not None}
    return dataclasses.replace(options.profile.avoidance(get_avoidance_preset(name)), **changes)


def with_reading(name: str, options: RunOptions) -> RunOptions:
    """``options`` with the reading profile's sensing, tracking and plant where none is given.

    The profile's ``obstacle_sensing``, ``obstacle_tracking`` and
    ``avoidance_plant`` fill ``--sensing``, ``--tracking`` and ``--plant`` only
    for the runs that use them (a 40 Hz unicycle leader with an avoidance law;
    tracking wherever a sensing model is used).

    Parameters
    ----------
    name : str
        A preset of :func:`models.avoidance.list_avoidance_presets`.
    options : RunOptions
        The user's options and reading profile.

    Returns
    -------
    RunOptions

    Examples
    --------
    >>> with_reading("figB-3", RunOptions()).sensing, with_reading("figB-1", RunOptions()).sensing
    ('analytic', None)
    """
    preset, profile = get_avoidance_preset(name), options.profile
    zoh = preset.plant == "unicycle" and (options.model or "zoh") == "zoh"
    senses = zoh and preset.law != "none"
    changes = {}
    if senses and options.sensing is None:
        changes["sensing"] = profile.obstacle_sensing
    if senses and options.tracking is None:
        changes["tracking"] = profile.obstacle_tracking
    if zoh and options.plant is None:
        changes["plant"] = profile.avoidance_plant
    return dataclasses.replace(options, **changes)


def check(name: str, options: RunOptions) -> Workload:
    """Refuse options preset ``name`` cannot run with; state the run's workload.

    Parameters
    ----------
    name : str
        A preset of :func:`models.avoidance.list_avoidance_presets`.
    options : RunOptions
        The user's options.

    Returns
    -------
    Workload
        Simulated seconds over the runs; memory ``runs x samples x`` the
        Chapter 3 bytes per sample.

    Raises
    ------
    ValueError
        Naming the flag: ``--t-final`` under one controller period (every
        model, as Chapter 3's), a model or engine the preset cannot run (the point mass is
        continuous), ``--runs`` or ``--seed`` for the point mass (one noise-free
        run from its start on line M: more runs would repeat it), or
        ``--sensing`` or ``--tracking`` where the law knows the circle, or
        ``--plant drive`` for a continuous model.

    Examples
    --------
    >>> check("figB-3", RunOptions(runs=2, t_final=10.0)).total
    20.0
    >>> check("figB-1", RunOptions(sensing="raycast"))
    Traceback (most recent call last):
    ...
    ValueError: --sensing feeds the 40 Hz leaders (--model zoh); figB-1 runs a law without ...
    """
    options = with_reading(name, options)
    preset = preset_for(name, options)
    model, engine, sensing = resolve_run(preset, options.model, options.engine, options.sensing)
    tracking = resolve_tracking(sensing, options.tracking)
    plant = resolve_plant(preset, model, options.plant)
    for flag, value in (("--runs", options.runs), ("--seed", options.seed)):
        if model == "pointmass" and value is not None:
            raise ValueError(
                f"{name} is one noise-free run of the point mass from its start on line M; "
                f"it takes no {flag} (got {value}): more runs would repeat it"
            )
    T = preset.seeking.T
    if options.t_final is not None and options.t_final < T:  # every model, as in Chapter 3
        raise ValueError(
            f"--t-final must be at least one controller period T = {T:g} s "
            f"(the metrics need two samples), got {options.t_final:g}"
        )
    samples = sample_count(preset.t_final, T) + 1
    return Workload(
        total=preset.n_runs * preset.t_final,
        unit="s",
        memory=preset.n_runs * samples * BYTES_PER_SAMPLE,
        memory_basis=(
            f"{preset.n_runs} runs x {samples} samples x {BYTES_PER_SAMPLE} bytes; "
            + run_context(model, engine, sensing, tracking, plant)
        ),
    )


def _parameters(runs: AvoidanceRuns) -> dict:
    preset, model, engine, sensing = runs.preset, runs.model, runs.engine, runs.sensing
    seeking = {
        f.name: getattr(preset.seeking, f.name)
        for f in dataclasses.fields(preset.seeking)
        if f.name not in ("limits", "field", "actuator_lag")
    }
    return {
        "figure": preset.figure,
        "law": preset.law,
        "plant": preset.plant,
        "seeking": seeking,
        "field": repr(preset.seeking.field),
        "apf": None if preset.apf is None else dataclasses.asdict(preset.apf),
        "haf": None if preset.haf is None else dataclasses.asdict(preset.haf),
        "obstacle_center": list(preset.obstacle_center),
        "obstacle_radius": preset.obstacle_radius,
        "initial_position": list(preset.initial_position),
        "start_area": preset.start_area,
        "n_runs": preset.n_runs,
        "t_final": preset.t_final,
        "seed": preset.seed,
        "heading_jitter_std": preset.heading_jitter_std,
        "model": model,
        "engine": engine,
        "sensing": sensing,
        "tracking": runs.tracking,
        "drive": dataclasses.asdict(rosbot_drive()) if runs.plant == "drive" else None,
        "footprint": {"length": 0.235, "width": 0.2, "oriented": "length along the heading"},
        "inference": preset.inference,
    }


def run(name: str, options: RunOptions, progress: Progress | None = None) -> ScenarioResult:
    """Run preset ``name``: simulate, classify, plot, and assemble the result.

    Parameters
    ----------
    name : str
        A preset of :func:`models.avoidance.list_avoidance_presets`.
    options : RunOptions
        The user's options (checked by :func:`check`).
    progress : callable, optional
        Called with simulated seconds completed.

    Returns
    -------
    ScenarioResult
        Records per run, the summary, the thesis's report and ``NAME.png``.
    """
    options = with_reading(name, options)
    preset = preset_for(name, options)
    runs = run_avoidance(
        preset,
        model=options.model,
        engine=options.engine,
        sensing=options.sensing,
        tracking=options.tracking,
        plant=options.plant,
        progress=progress,
    )
    metrics = [avoidance_metrics(preset, t, poses, q) for t, poses, q in runs.runs]
    records = [
        {
            "seed": preset.seed,
            "run": i,
            "initial_pose": poses[0].tolist(),
            "outcome": m.outcome.value,
            "crash_time": m.crash_time,
            "min_clearance": m.min_clearance,
            "safety_clearance": m.safety_clearance,
            "entered_safety_region": m.entered_safety_region,
            "mode_switches": m.mode_switches,
            "perimeter_switches": m.perimeter_switches,
            "cross_switches": m.cross_switches,
            "time_in_mode": m.time_in_mode,
            "time_to_source": m.seeking.time_to_source,
            "path_length": m.seeking.path_length,
            "convergence": m.seeking.convergence,
            "final_distance": m.seeking.final_distance,
            "total_path_length": m.seeking.total_path_length,
        }
        for i, ((_, poses, _), m) in enumerate(zip(runs.runs, metrics, strict=True))
    ]
    return ScenarioResult(
        preset=name,
        parameters=_parameters(runs),
        runs=records,
        summary=summary(preset, metrics),
        table=outcome_table(preset, metrics, runs.context),
        thesis=dict(preset.reported),
        figures={f"{name}.png": avoidance_figure(runs, metrics)},
        reading=options.profile,
    )


def scenarios() -> tuple[Scenario, ...]:
    """One :class:`Scenario` per obstacle-avoidance preset, for the registry.

    Examples
    --------
    >>> scenarios()[0].name
    'figB-1'
    """
    return tuple(
        Scenario(
            name,
            get_avoidance_preset(name).description,
            partial(check, name),
            partial(run, name),
        )
        for name in list_avoidance_presets()
    )
