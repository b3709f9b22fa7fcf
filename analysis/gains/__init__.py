"""Gain conditions of the follower's leader-tracking law (thesis Appendix C).

Check which conditions a parameter set satisfies and by how much, find the
admissible gain ranges, map the feasible region, and cross-check by
simulation. See docs/gains.md.
"""

from analysis.gains._check import TUNABLE as TUNABLE
from analysis.gains._check import ConditionResult as ConditionResult
from analysis.gains._check import Fix as Fix
from analysis.gains._check import GainReport as GainReport
from analysis.gains._check import check as check
from analysis.gains._conditions import CONDITION_IDS as CONDITION_IDS
from analysis.gains._conditions import READINGS as READINGS
from analysis.gains._conditions import TANH_KAPPA as TANH_KAPPA
from analysis.gains._conditions import Condition as Condition
from analysis.gains._conditions import ConditionSet as ConditionSet
from analysis.gains._conditions import conditions as conditions
from analysis.gains._crosscheck import TrackingRun as TrackingRun
from analysis.gains._crosscheck import simulate_tracking as simulate_tracking
from analysis.gains._parameters import PARAMETER_NAMES as PARAMETER_NAMES
from analysis.gains._parameters import GainParameters as GainParameters
from analysis.gains._parameters import LeaderLimits as LeaderLimits
from analysis.gains._parameters import allowed_keys as allowed_keys
from analysis.gains._parameters import list_presets as list_presets
from analysis.gains._parameters import load_parameters as load_parameters
from analysis.gains._parameters import parse_value as parse_value
from analysis.gains._ranges import AdmissibleRange as AdmissibleRange
from analysis.gains._ranges import FeasibleRegion as FeasibleRegion
from analysis.gains._ranges import admissible_maxima as admissible_maxima
from analysis.gains._ranges import admissible_range as admissible_range
from analysis.gains._ranges import feasible_region as feasible_region
from analysis.gains._ranges import max_leader_speed as max_leader_speed
from analysis.gains._readings import THESIS_LEADERS as THESIS_LEADERS
from analysis.gains._readings import ReadingVerdicts as ReadingVerdicts
from analysis.gains._readings import compare_readings as compare_readings
from analysis.gains._readings import with_range_reading as with_range_reading

__all__ = [
    "CONDITION_IDS",
    "PARAMETER_NAMES",
    "READINGS",
    "TANH_KAPPA",
    "THESIS_LEADERS",
    "TUNABLE",
    "AdmissibleRange",
    "Condition",
    "ConditionResult",
    "ConditionSet",
    "FeasibleRegion",
    "Fix",
    "GainParameters",
    "GainReport",
    "LeaderLimits",
    "ReadingVerdicts",
    "TrackingRun",
    "admissible_maxima",
    "admissible_range",
    "allowed_keys",
    "check",
    "compare_readings",
    "conditions",
    "feasible_region",
    "list_presets",
    "load_parameters",
    "max_leader_speed",
    "parse_value",
    "simulate_tracking",
    "with_range_reading",
]
