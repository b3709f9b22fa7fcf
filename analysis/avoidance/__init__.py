"""Chapter 4 and Appendix B: obstacle avoidance by one vehicle, its runs, outcomes and plots.

Run a preset of :func:`models.avoidance.list_avoidance_presets` in the 40 Hz
model (fed the obstacle by a sensing model) or the continuous one, or the
point mass of [19] (:func:`run_avoidance`); classify each run (reached,
crashed, stuck, timeout), with its clearance, safety region and modes
(:func:`avoidance_metrics`, :func:`summary`); print the counts beside the
thesis's (:func:`outcome_table`); draw the paths about the obstacle and
``q`` against ``t`` (:func:`avoidance_figure`).
"""

from analysis.avoidance._outcomes import AvoidanceMetrics as AvoidanceMetrics
from analysis.avoidance._outcomes import avoidance_metrics as avoidance_metrics
from analysis.avoidance._outcomes import failed as failed
from analysis.avoidance._outcomes import mode_switch_split as mode_switch_split
from analysis.avoidance._outcomes import mode_switches as mode_switches
from analysis.avoidance._outcomes import outcome_table as outcome_table
from analysis.avoidance._outcomes import safety_clearance as safety_clearance
from analysis.avoidance._outcomes import summary as summary
from analysis.avoidance._outcomes import time_in_mode as time_in_mode
from analysis.avoidance._plots import MAX_MODE_RUNS as MAX_MODE_RUNS
from analysis.avoidance._plots import avoidance_figure as avoidance_figure
from analysis.avoidance._plots import plot_distances as plot_distances
from analysis.avoidance._plots import plot_modes as plot_modes
from analysis.avoidance._plots import plot_paths as plot_paths
from analysis.avoidance._runs import DEFAULT_SENSING as DEFAULT_SENSING
from analysis.avoidance._runs import DEFAULT_TRACKING as DEFAULT_TRACKING
from analysis.avoidance._runs import MAX_STEP as MAX_STEP
from analysis.avoidance._runs import PLANTS as PLANTS
from analysis.avoidance._runs import SENSING_MODELS as SENSING_MODELS
from analysis.avoidance._runs import AvoidanceRuns as AvoidanceRuns
from analysis.avoidance._runs import resolve_plant as resolve_plant
from analysis.avoidance._runs import resolve_run as resolve_run
from analysis.avoidance._runs import resolve_sensing as resolve_sensing
from analysis.avoidance._runs import resolve_tracking as resolve_tracking
from analysis.avoidance._runs import rosbot_drive as rosbot_drive
from analysis.avoidance._runs import run_avoidance as run_avoidance
from analysis.avoidance._runs import run_context as run_context

__all__ = [
    "DEFAULT_SENSING",
    "DEFAULT_TRACKING",
    "MAX_MODE_RUNS",
    "MAX_STEP",
    "PLANTS",
    "SENSING_MODELS",
    "AvoidanceMetrics",
    "AvoidanceRuns",
    "avoidance_figure",
    "avoidance_metrics",
    "failed",
    "mode_switch_split",
    "mode_switches",
    "outcome_table",
    "plot_distances",
    "plot_modes",
    "plot_paths",
    "resolve_plant",
    "resolve_run",
    "resolve_sensing",
    "resolve_tracking",
    "rosbot_drive",
    "run_avoidance",
    "run_context",
    "safety_clearance",
    "summary",
    "time_in_mode",
]
