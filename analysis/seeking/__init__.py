"""Chapter 3: source seeking by one vehicle, its runs, plots and comparisons.

Run a preset in the continuous model of Fig. 3-2 or the 40 Hz ZOH loop of
Section 3-2 (:func:`run_preset`), draw the three plots of Fig. 3-7
(:func:`plot_trajectories`, :func:`plot_distances`,
:func:`plot_mean_trajectory`), print the Section 3-3 characteristics beside
the thesis's (:func:`comparison_table`), and compare the continuous model
with the ZOH at several periods (:func:`compare_discretisation`), and read
the runs the way the thesis apparently did, through their mean trajectory
(:func:`thesis_way_metrics`). The
metrics themselves are :mod:`analysis.metrics`, shared with the later
chapters.
"""

from analysis.seeking._discretisation import DEFAULT_PERIODS as DEFAULT_PERIODS
from analysis.seeking._discretisation import DiscretisationComparison as DiscretisationComparison
from analysis.seeking._discretisation import compare_discretisation as compare_discretisation
from analysis.seeking._plots import MAX_LEGEND_RUNS as MAX_LEGEND_RUNS
from analysis.seeking._plots import plot_distances as plot_distances
from analysis.seeking._plots import plot_mean_trajectory as plot_mean_trajectory
from analysis.seeking._plots import plot_trajectories as plot_trajectories
from analysis.seeking._runs import ENGINES as ENGINES
from analysis.seeking._runs import MAX_SAMPLES as MAX_SAMPLES
from analysis.seeking._runs import MODELS as MODELS
from analysis.seeking._runs import SeekingRuns as SeekingRuns
from analysis.seeking._runs import resolve_engine as resolve_engine
from analysis.seeking._runs import resolve_run_backend as resolve_run_backend
from analysis.seeking._runs import run_preset as run_preset
from analysis.seeking._runs import sample_count as sample_count
from analysis.seeking._runs import states_at_samples as states_at_samples
from analysis.seeking._table import SUMMARY_KEYS as SUMMARY_KEYS
from analysis.seeking._table import comparison_table as comparison_table
from analysis.seeking._thesis_metrics import ThesisWayMetrics as ThesisWayMetrics
from analysis.seeking._thesis_metrics import mean_trajectory as mean_trajectory
from analysis.seeking._thesis_metrics import thesis_way_metrics as thesis_way_metrics

__all__ = [
    "DEFAULT_PERIODS",
    "ENGINES",
    "MAX_LEGEND_RUNS",
    "MAX_SAMPLES",
    "MODELS",
    "SUMMARY_KEYS",
    "DiscretisationComparison",
    "SeekingRuns",
    "ThesisWayMetrics",
    "compare_discretisation",
    "comparison_table",
    "mean_trajectory",
    "plot_distances",
    "plot_mean_trajectory",
    "plot_trajectories",
    "resolve_engine",
    "resolve_run_backend",
    "run_preset",
    "sample_count",
    "states_at_samples",
    "thesis_way_metrics",
]
