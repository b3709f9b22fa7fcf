"""The Chapter 3 presets as ``hybridkit run`` scenarios (``fig3-7``, ``fig3-8``, ``figA-1`` ...).

Each run prints the Section 3-3 characteristics beside the thesis's, writes the
three plots of Fig. 3-7 (all trajectories, distance to source, mean
trajectory with standard deviation) and ``metrics.json``.
"""

from __future__ import annotations

import dataclasses
from functools import partial

from analysis.metrics import EnsembleMetrics, ensemble_metrics
from analysis.scenario import RunOptions, Scenario, ScenarioResult, register
from analysis.seeking_plots import plot_distances, plot_mean_trajectory, plot_trajectories
from analysis.seeking_runs import SeekingRuns, run_preset
from analysis.thesis_metrics import thesis_way_metrics
from models.presets import Preset, get_preset, list_presets

__all__ = ["SUMMARY_KEYS", "comparison_table", "preset_for", "run"]

#: The four characteristics the thesis tabulates, in its order.
SUMMARY_KEYS = ("time_to_source", "path_length", "path_consistency", "convergence")
_UNITS = {
    "time_to_source": "s",
    "path_length": "m",
    "path_consistency": "m",
    "convergence": "m",
    "final_distance": "m",
}


def preset_for(name: str, options: RunOptions) -> Preset:
    """The preset ``name`` with the user's ``--runs``, ``--seed`` and ``--t-final``."""
    preset = get_preset(name)
    changes = {}
    if options.t_final is not None:
        changes["t_final"] = options.t_final
    if options.runs is not None:
        changes["n_runs"] = options.runs
    if options.seed is not None:
        changes["seed"] = options.seed
    return dataclasses.replace(preset, **changes)


def _fmt(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"


def comparison_table(preset: Preset, metrics: EnsembleMetrics, runs: SeekingRuns) -> str:
    """The characteristics beside the thesis's values, as aligned text."""
    reported = preset.reported
    lines = [
        f"{preset.name} ({preset.figure}): {preset.description}",
        f"model {runs.model}: {runs.preset.model}",
        f"engine {runs.engine}, {len(runs.runs)} runs of "
        f"{preset.t_final:g} s, {metrics.n_reached} reached 0.1 m",
        "",
        f"{'characteristic':<18} {'hybridkit':>10} {'thesis':>10}  unit",
    ]
    for key in (*SUMMARY_KEYS, "final_distance"):
        ours = getattr(metrics, key)
        theirs = getattr(reported, key, None) if reported is not None else None
        lines.append(f"{key:<18} {_fmt(ours):>10} {_fmt(theirs):>10}  {_UNITS[key]}")
    # the thesis-way reading (analysis.thesis_metrics): the mean trajectory of the runs
    mean = thesis_way_metrics(runs.runs, runs.source)
    for key, ours, theirs in (
        ("mean-path length", mean.mean_path_length, getattr(reported, "path_length", None)),
        ("mean-path consist.", mean.consistency, getattr(reported, "path_consistency", None)),
    ):
        lines.append(f"{key:<18} {_fmt(ours):>10} {_fmt(theirs):>10}  m")
    return "\n".join(lines)


def _figures(runs: SeekingRuns, options: RunOptions) -> list:
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(16, 5), constrained_layout=True)
    plot_trajectories(runs, ax=axes[0])
    plot_distances(runs, ax=axes[1])
    plot_mean_trajectory(runs, ax=axes[2])
    fig.suptitle(f"{runs.preset.figure}: {runs.preset.description} ({runs.model})")
    options.out.mkdir(parents=True, exist_ok=True)
    path = options.out / f"{runs.preset.name}.png"
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return [path]


def run(name: str, options: RunOptions) -> ScenarioResult:
    """Run preset ``name``: simulate, compute the metrics, plot, and assemble the result."""
    preset = preset_for(name, options)
    runs = run_preset(preset, model=options.model or "zoh", engine=options.engine)
    metrics = ensemble_metrics(runs.runs, runs.source)
    poses = preset.initial_poses()
    records = [
        {
            "seed": preset.seed,
            "run": i,
            "initial_pose": poses[i].tolist(),
            "outcome": m.outcome.value,
            "time_to_source": m.time_to_source,
            "path_length": m.path_length,
            "convergence": m.convergence,
            "final_distance": m.final_distance,
            "total_path_length": m.total_path_length,
        }
        for i, m in enumerate(metrics.runs)
    ]
    summary = {key: getattr(metrics, key) for key in (*SUMMARY_KEYS, "final_distance", "n_reached")}
    parameters = {
        **{
            f.name: getattr(preset.params, f.name)
            for f in dataclasses.fields(preset.params)
            if f.name not in ("limits", "field", "actuator_lag")
        },
        "v_max": preset.params.limits.v_max,
        "omega_max": preset.params.limits.omega_max,
        "field": repr(preset.params.field),
        "initial_position": list(preset.initial_position),
        "n_runs": preset.n_runs,
        "t_final": preset.t_final,
        "seed": preset.seed,
        "heading_jitter_std": preset.heading_jitter_std,
        "model": runs.model,
        "plant": runs.preset.model,
        "engine": runs.engine,
        "inferred": list(preset.inferred),
    }
    thesis = dataclasses.asdict(preset.reported) if preset.reported is not None else None
    return ScenarioResult(
        preset=name,
        parameters=parameters,
        runs=records,
        summary=summary,
        table=comparison_table(preset, metrics, runs),
        thesis=thesis,
        figures=_figures(runs, options),
    )


for _name in list_presets():
    register(Scenario(_name, get_preset(_name).description, partial(run, _name)))
