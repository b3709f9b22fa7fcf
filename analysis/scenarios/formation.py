"""The Chapter 5 / Appendix C formation presets as ``hybridkit run`` scenarios (``fig6-1`` ...).

Before a preset runs, the gain checker (:func:`analysis.gains.check`) reads its
followers' gains; its verdict goes into ``metrics.json`` (``summary.gain_conditions``)
and the printed table says which conditions fail. Each run writes the four
panels of Figs. C-7/C-8 (``NAME.png``, the first run; with ``--animate`` also
``NAME.gif``, an animation of it; ``--animate mp4``: ``NAME.mp4``) and one ``runs`` record
per run: the run's outcome, the leader's ``time_to_source``, per robot
outcomes, ``min_inter_robot_distance`` and one record per follower (ISE,
minimum obstacle clearance, leader-lost and leader-mistaken events, time in
each region), and the HAF leader's mode switches, ``perimeter_switches``
(``0 <-> q``) and ``cross_switches`` (``1 <-> 2``).
"""

from __future__ import annotations

from functools import partial

import numpy as np

from analysis.avoidance import mode_switch_split
from analysis.formation import (
    FormationPreset,
    formation_animation,
    formation_figure,
    formation_metrics,
    formation_preset,
    formation_presets,
    formation_table,
    run_formation,
    run_formation_continuous,
    sample_count,
)
from analysis.gains import check as check_gains
from analysis.scenarios._contract import (
    Progress,
    RunOptions,
    Scenario,
    ScenarioResult,
    Workload,
)

__all__ = ["BYTES_PER_SAMPLE", "check", "preset_for", "run", "scenarios"]

#: Memory per sample of one run: the poses of three robots and the two followers'
#: held views (9 + 24 float64), with copies for the metrics and the figure (x4); every
#: run is kept until the last one ends.
BYTES_PER_SAMPLE = 4 * 33 * 8
_PERIOD = 0.025  # the group's controller period (40 Hz, Section 3-2)


def preset_for(name: str, options: RunOptions) -> FormationPreset:
    """Preset ``name`` under the reading profile, with ``--runs``, ``--seed`` and ``--t-final``.

    The profile (``options.profile``, default ``calibrated``) writes the
    followers' readings of Chapter 5 and the leader's of Chapters 3 and 4.

    Examples
    --------
    >>> preset_for("fig6-1", RunOptions(runs=3, seed=1)).runs
    3
    """
    changes = {
        key: value
        for key, value in (
            ("runs", options.runs),
            ("seed", options.seed),
            ("t_final", options.t_final),
        )
        if value is not None
    }
    return options.profile.formation(formation_preset(name)).replace(**changes)


def check(name: str, options: RunOptions) -> Workload:
    """Refuse options a formation preset cannot take; state the run's workload.

    Raises
    ------
    ValueError
        ``--engine simulate``, ``--sensing`` (the followers always ray-cast their LiDARs),
        or ``--t-final`` below one period. (The memory, every run kept, is checked by
        the command line against the machine's.)

    Examples
    --------
    >>> check("fig6-1", RunOptions()).total
    120.0
    >>> check("fig6-1", RunOptions(model="continuous")).total
    240.0

    ``--model continuous`` runs each run at 40 Hz first (its leader's path) and
    then the continuous followers behind that path, twice the simulated time.
    """
    if options.engine not in (None, "ensemble"):
        raise ValueError(
            f"--engine {options.engine} is not available for {name}: the formation presets run "
            "on the ensemble engine (use --engine ensemble)"
        )
    if options.plant is not None:
        raise ValueError(f"--plant chooses Chapter 3's vehicle; {name} takes no --plant")
    if options.sensing is not None or options.tracking is not None:
        raise ValueError(
            f"--sensing and --tracking apply to the leaders of Chapter 4's scenarios; in {name} "
            "the followers "
            "see through their own ray-cast LiDARs and the leader knows the obstacle"
        )
    if options.t_final is not None and options.t_final < _PERIOD:
        raise ValueError(
            f"--t-final must be at least one controller period T = {_PERIOD:g} s, "
            f"got {options.t_final:g}"
        )
    preset = preset_for(name, options)
    samples = sample_count(preset.t_final, _PERIOD) + 1
    models = 2 if options.model == "continuous" else 1
    return Workload(
        total=models * preset.runs * preset.t_final,
        unit="s",
        # every run is kept until the metrics and the figure are made (twice as many with
        # the continuous followers): --runs sizes the memory, not only the time
        memory=models * preset.runs * samples * BYTES_PER_SAMPLE,
        memory_basis=f"{models * preset.runs} run{'s' if models * preset.runs != 1 else ''} "
        f"kept x {samples} samples x {BYTES_PER_SAMPLE} bytes",
    )


def _leader_switches(run) -> dict:
    """The HAF leader's mode switches, ``0 <-> q`` and ``1 <-> 2`` (None without a HAF)."""
    if np.isnan(run.leader_mode).all():
        return {"perimeter_switches": None, "cross_switches": None}
    perimeter, cross = mode_switch_split(np.rint(run.leader_mode).astype(int))
    return {"perimeter_switches": perimeter, "cross_switches": cross}


def _switch_lines(records) -> str:
    """One line per run with the HAF leader's switches (empty without a HAF)."""
    return "".join(
        f"\nrun {r['run']}: leader's mode switches 0<->q {r['perimeter_switches']}, "
        f"1<->2 {r['cross_switches']}"
        for r in records
        if r["perimeter_switches"] is not None
    )


def run(name: str, options: RunOptions, progress: Progress | None = None) -> ScenarioResult:
    """Check the gains, run the preset's runs, compute the metrics, plot the first run.

    With ``--model continuous`` every run is first run at 40 Hz, and its
    leader's path then leads the continuous followers
    (:func:`~analysis.formation.run_formation_continuous`: perfect sensing);
    the metrics and figure are the continuous runs'.

    Returns
    -------
    ScenarioResult
        ``runs`` records per run, ``summary`` with the gain checker's verdict,
        the figure ``NAME.png`` (run 0) and, if asked, its animation ``NAME.gif``.
    """
    preset = preset_for(name, options)
    report = check_gains(preset.gain_parameters())
    runs = [run_formation(preset, i, progress=progress) for i in range(preset.runs)]
    model = options.model or "zoh"
    if model == "continuous":  # the followers in continuous time behind each run's leader
        runs = [run_formation_continuous(preset, r, progress=progress) for r in runs]
    metrics = [formation_metrics(r) for r in runs]
    records = [
        {
            "seed": preset.seed,
            "run": i,
            "initial_pose": list(preset.leader_start),
            "outcome": m.outcome,
            "time_to_source": m.leader_time_to_source,
            "robot_outcomes": list(m.robot_outcomes),
            "leader_min_obstacle_clearance": m.leader_min_obstacle_clearance,
            "min_inter_robot_distance": m.min_inter_robot_distance,
            "collisions": list(m.collisions),
            "end_time": r.end_time,
            "followers": [f.record() for f in m.followers],
            **_leader_switches(r),
        }
        for i, (r, m) in enumerate(zip(runs, metrics, strict=True))
    ]
    summary = {
        "n_runs": len(runs),
        "n_reached": sum(m.robot_outcomes[0] == "reached" for m in metrics),
        "n_collision_free": sum(not m.collisions for m in metrics),
        "min_inter_robot_distance": min(m.min_inter_robot_distance for m in metrics),
        "max_ise": max(f.ise for m in metrics for f in m.followers),
        "gain_conditions": {
            "all_hold": report.all_hold,
            "failing": list(report.failing),
            "degenerate": list(report.degenerate),
            "reading": report.reading,
            "v_L": report.parameters.v_L_source,
            "conditions": report.to_dict(),
        },
    }
    parameters = {**preset.parameters(), "model": model, "engine": "ensemble"}
    figures = {f"{name}.png": formation_figure(runs[0])}
    if options.animate is not None:
        figures[f"{name}.{options.animate}"] = formation_animation(runs[0], fmt=options.animate)
    return ScenarioResult(
        preset=name,
        parameters=parameters,
        runs=records,
        summary=summary,
        table=formation_table(preset, metrics, report) + _switch_lines(records),
        figures=figures,
        reading=options.profile,
    )


def scenarios() -> tuple[Scenario, ...]:
    """One :class:`Scenario` per formation preset, for the registry.

    Examples
    --------
    >>> [s.name for s in scenarios()][-1]
    'fig6-1'
    """
    return tuple(
        Scenario(
            name,
            formation_preset(name).description,
            partial(check, name),
            partial(run, name),
            animates=True,
        )
        for name in formation_presets()
    )
