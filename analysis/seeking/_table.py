"""The Section 3-3 characteristics of a preset beside the thesis's, as printed text."""

from __future__ import annotations

from analysis.metrics import EnsembleMetrics
from analysis.seeking._runs import SeekingRuns
from analysis.seeking._thesis_metrics import thesis_way_metrics
from models.presets import Preset

__all__ = ["SUMMARY_KEYS", "comparison_table"]

#: The four characteristics the thesis tabulates (Section 3-3), in its order.
SUMMARY_KEYS = ("time_to_source", "path_length", "path_consistency", "convergence")
_UNITS = {
    "time_to_source": "s",
    "path_length": "m",
    "path_consistency": "m",
    "convergence": "m",
    "final_distance": "m",
}


def _fmt(value: float | None) -> str:
    return "—" if value is None else f"{value:.3f}"


def comparison_table(preset: Preset, metrics: EnsembleMetrics, runs: SeekingRuns) -> str:
    """The characteristics of Section 3-3 beside the thesis's values, as aligned text.

    Parameters
    ----------
    preset : Preset
        The preset that ran; its ``reported`` values fill the thesis column
        ("—" where the thesis prints no table for it, e.g. ``fig3-8``).
    metrics : EnsembleMetrics
        The metrics of the runs (:func:`analysis.metrics.ensemble_metrics`).
    runs : SeekingRuns
        The runs (model, engine and count are printed in the heading).

    Returns
    -------
    str
        A heading and one row per characteristic: ours, the thesis's, the unit.
    """
    reported = preset.reported
    lines = [
        f"{preset.name} ({preset.figure}): {preset.description}",
        f"model {runs.model}: {runs.plant}",
        f"engine {runs.engine}, {len(runs.runs)} runs of "
        f"{preset.t_final:g} s, {metrics.n_reached} reached 0.1 m",
        "",
        f"{'characteristic':<18} {'hybridkit':>10} {'thesis':>10}  unit",
    ]
    for key in (*SUMMARY_KEYS, "final_distance"):
        ours = getattr(metrics, key)
        theirs = getattr(reported, key, None) if reported is not None else None
        lines.append(f"{key:<18} {_fmt(ours):>10} {_fmt(theirs):>10}  {_UNITS[key]}")
    # the thesis-way reading (analysis.seeking.thesis_way_metrics): the mean trajectory of the runs
    mean = thesis_way_metrics(runs.runs, runs.source)
    for key, ours, theirs in (
        ("mean-path length", mean.mean_path_length, getattr(reported, "path_length", None)),
        ("mean-path consist.", mean.consistency, getattr(reported, "path_consistency", None)),
    ):
        lines.append(f"{key:<18} {_fmt(ours):>10} {_fmt(theirs):>10}  m")
    if reported is None:
        lines.append(f"(the thesis prints no table for {preset.figure})")
    return "\n".join(lines)
