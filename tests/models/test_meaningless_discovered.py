"""Every length, radius, range or rate parameter of the public functions of
``models.avoidance``, ``models.sensing``, ``models.formation`` and ``analysis.studies``,
found by its name in their signatures, refuses a meaningless value by name.

The functions' parameters are read with :func:`inspect.signature`; those named like a
length, radius, range or rate (:data:`LENGTHS`) are each fed negative, zero, NaN and
infinite values in an otherwise valid call (built from :data:`VALID`, one valid value
per parameter name). Each must raise a ``ValueError`` naming the parameter, or give the
documented result listed in :data:`DOCUMENTED`. A public function with such a parameter
that this table cannot call fails the test, naming what is missing.
"""

import dataclasses
import importlib
import inspect
import math
import re

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.studies import get_basin_model
from models.avoidance import ApfParameters, HafParameters, get_avoidance_preset
from models.fields import QuadraticField
from models.formation import FollowerParameters, straight_line_leader

MODULES = ("models.avoidance", "models.sensing", "models.formation", "analysis.studies")
#: Names of the parameters that are lengths, radii, ranges or rates.
LENGTHS = re.compile(
    r"^(radius|r|rho|kappa|h|range.*|.*_range|.*_safe|distance|.*_distance|rate|.*_rate"
    r"|period|T|dt|length|speed|v_.*|t_final|far|z|z_d)$"
)
#: Records of computed values, not parameters: their fields hold what a law found
#: (NaN: nothing detected), and are not checked.
RECORDS = {"Clearance", "ModeInputs", "FollowerView", "LeaderTracking"}

HAF = HafParameters(kappa=3.0, mu=2.0, lam=0.5)
TABLE = pd.DataFrame({"point": 0, "x0": [6.0], "y0": [6.0], "outcome": ["stuck"]})
#: One valid value per parameter name (a callable: built fresh for each call).
VALID = {
    "p": lambda: np.array([5.5, 3.0]),
    "point": lambda: np.array([5.5, 3.0]),
    "position": lambda: np.array([5.6, 3.0]),
    "poses": lambda: np.array([[6.0, 3.0, 0.0]]),
    "center": lambda: (3.0, 3.0),
    "source": lambda: (0.0, 0.0),
    "start": lambda: (0.0, 0.0),
    "radius": lambda: 0.5,
    "h": lambda: 0.5,
    "axis": lambda: 0.0,
    "kappa": lambda: 3.0,
    "q": lambda: 1,
    "J": lambda: 1.0,
    "grad_J": lambda: np.array([0.0, 1.0]),
    "z": lambda: 1.0,
    "z_q": lambda: 1.0,
    "rho": lambda: 0.5,
    "phi_filtered": lambda: 0.0,
    "rotate": lambda: "lines",
    "field": lambda: QuadraticField(),
    "seeking": lambda: dataclasses.replace(get_avoidance_preset("fig4-13").seeking, noise_std=0.0),
    "apf": lambda: ApfParameters(),
    "haf": lambda: HAF,
    "period": lambda: 0.025,
    "speed": lambda: 0.5,
    "psi": lambda: 0.5,
    "heading_offset": lambda: 0.0,
    "v_follower": lambda: 0.5,
    "omega_follower": lambda: 0.0,
    "v_leader": lambda: 0.5,
    "region": lambda: 0,
    "v_track": lambda: 0.5,
    "omega_track": lambda: 0.0,
    "psi_obs": lambda: 0.0,
    "colliding": lambda: False,
    "psi_col": lambda: 0.0,
    "z_d": lambda: 1.414,
    "psi_d": lambda: math.pi / 4,
    "mu": lambda: 2.0,
    "lam": lambda: 0.5,
    "successes": lambda: 5,
    "n": lambda: 10,
    "table": lambda: TABLE,
    "model": lambda: "fig3-8",
    "name": lambda: "shape",
    "bearings": lambda: (0.5,),
    "targets": lambda: (0,),
    "detections": lambda: np.array([[1.0, 1.0, 0.1]]),
    "params": FollowerParameters,
    "target": lambda: straight_line_leader((0.0, 0.0, 0.0), 0.5),
}
#: Records built from a shipped one (``dataclasses.replace``: their checks run again).
FACTORIES = {
    "AvoidancePreset": lambda **changes: dataclasses.replace(
        get_avoidance_preset("fig4-13"), **changes
    ),
    "BasinModel": lambda **changes: dataclasses.replace(get_basin_model("fig3-8"), **changes),
}
#: Values for one function's parameter where the name alone does not decide.
OVERRIDES = {
    ("straight_line_leader", "start"): lambda: (0.0, 0.0, 0.0),
    ("StudyConfig", "region"): lambda: (0.0, 1.0, 0.0, 1.0),
    ("apf_clearance", "params"): ApfParameters,
    ("apf_signal", "params"): ApfParameters,
    ("apf_signal_gradient", "params"): ApfParameters,
    ("pointmass_apf", "params"): ApfParameters,
    ("pointmass_haf", "params"): lambda: HAF,
}
for _name in ("avoidance_command", "follower_command", "tracking_command"):
    OVERRIDES[(_name, "params")] = FollowerParameters
#: (function, parameter) -> the kinds of value with a documented result.
DOCUMENTED = {
    ("circle_clearance", "radius"): {"zero", "nan"},  # a point; NaN: no circle
    ("virtual_box", "radius"): {"zero", "nan"},
    ("virtual_box", "h"): {"zero"},  # the box is the circle's square
    ("partition_lines", "h"): {"zero"},
    ("box_clearance", "radius"): {"zero", "nan"},
    ("box_clearance", "h"): {"zero"},
    ("cut_clearance", "radius"): {"zero", "nan"},
    ("cut_clearance", "h"): {"zero"},
    ("robot_cut_clearance", "h"): {"zero"},
    ("robot_cut_clearance", "radius"): {"zero", "nan"},
    ("ApfParameters", "h"): {"zero"},
    ("HafParameters", "h"): {"zero"},
    ("Lidar", "range_min"): {"zero"},
    ("Extraction", "max_group_distance"): {"zero"},  # by distance_proportion alone
    ("tracking_command", "z"): {"nan", "inf"},  # not detected: a zero command
    ("follower_command", "z"): {"nan", "inf"},
    ("clearance", "radius"): {"zero"},
    ("line_m_estimate", "far"): {"zero"},
    ("partition_lines", "radius"): {"zero", "nan"},  # as virtual_box's
    ("apf_clearance", "radius"): {"zero", "nan"},  # as circle_clearance's
    ("apf_signal", "radius"): {"zero", "nan"},
    ("apf_signal_gradient", "radius"): {"zero", "nan"},
    ("straight_line_leader", "speed"): {"zero"},  # a leader at rest
    ("FollowerParameters", "v_leader"): {"zero"},
}
#: Signals evaluated along a run, not parameters: every value has the map's value (the
#: barrier's distance z: +inf inside the excluded set, 0 beyond rho or where nothing is
#: detected (NaN); the relative dynamics' distance and speeds; the tracking speed that
#: Algorithm 2 passes through), so every kind is a documented result.
SIGNALS = {
    ("log_barrier", "z"),
    ("log_barrier_partials", "z"),
    ("printed_potential", "z"),
    ("printed_potential_slope", "z"),
    ("relative_dynamics", "z"),
    ("relative_dynamics", "v_follower"),
    ("relative_dynamics", "v_leader"),
    ("avoidance_command", "v_track"),
}
for _case in SIGNALS:
    DOCUMENTED[_case] = {"negative", "zero", "nan", "inf"}
VALUES = {"negative": -0.5, "zero": 0.0, "nan": math.nan, "inf": math.inf}


def _public():
    """Every public callable with a length parameter: name to (callable, signature)."""
    found = {}
    for module in MODULES:
        namespace = importlib.import_module(module)
        for name in namespace.__all__:
            obj = getattr(namespace, name)
            exception = isinstance(obj, type) and issubclass(obj, BaseException)
            if name in RECORDS or exception or not callable(obj):
                continue
            signature = inspect.signature(obj)
            if any(LENGTHS.match(p) for p in signature.parameters):
                found[name] = (obj, signature)
    return found


PUBLIC = _public()
CASES = sorted(
    (name, parameter)
    for name, (_, signature) in PUBLIC.items()
    for parameter in signature.parameters
    if LENGTHS.match(parameter)
)


def _required(signature):
    """The parameters a call must give."""
    return [
        p
        for p in signature.parameters.values()
        if p.default is inspect.Parameter.empty and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
    ]


def _call(name, parameter, value):
    """``name`` called validly but for ``parameter``, which is ``value``."""
    obj, signature = PUBLIC[name]
    if name in FACTORIES:
        return FACTORIES[name](**{parameter: value})
    arguments = {
        p.name: OVERRIDES.get((name, p.name), VALID.get(p.name)) for p in _required(signature)
    }
    arguments = {key: build() for key, build in arguments.items()}
    return obj(**{**arguments, parameter: value})


def test_the_discovery_finds_the_known_parameters_and_can_call_every_function():
    assert len(CASES) >= 40
    for known in [("circle_clearance", "radius"), ("Lidar", "rate"), ("clearance", "radius"),
                  ("FollowerParameters", "z_col_safe"), ("StudyConfig", "t_final")]:  # fmt: skip
        assert known in CASES
    missing = sorted(
        f"{name}({p.name})"
        for name, (_, signature) in PUBLIC.items()
        for p in _required(signature)
        if name not in FACTORIES and (name, p.name) not in OVERRIDES and p.name not in VALID
    )
    assert not missing, f"no valid value for {', '.join(missing)}: add it to VALID"
    for name, parameter in CASES:  # the valid calls are valid
        build = OVERRIDES.get((name, parameter), VALID.get(parameter))
        default = PUBLIC[name][1].parameters[parameter].default
        if build is not None or default is not inspect.Parameter.empty:
            _call(name, parameter, build() if build is not None else default)


def _kind(value):
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "negative"
    return "zero" if value == 0 else "negative"


@settings(max_examples=100, deadline=None)
@given(
    case=st.sampled_from(CASES),
    value=st.one_of(
        st.floats(max_value=-1e-300, allow_nan=False),  # negative, -inf included
        st.sampled_from([0.0, -0.0, math.nan, math.inf]),
    ),
)
def test_a_meaningless_length_radius_range_or_rate_is_refused_by_name(case, value):
    _check(case, value)


@pytest.mark.parametrize("case", CASES, ids=[f"{n}-{p}" for n, p in CASES])
@pytest.mark.parametrize("kind", VALUES)
def test_each_parameter_refuses_each_kind_or_gives_its_documented_result(case, kind):
    _check(case, VALUES[kind])


def _check(case, value):
    """A documented result without error, or a ValueError naming the parameter."""
    name, parameter = case
    if _kind(value) in DOCUMENTED.get(case, set()):
        _call(name, parameter, value)
        return
    with pytest.raises(ValueError, match=rf"\b{re.escape(parameter)}\b"):
        _call(name, parameter, value)
