"""Lengths, radii, ranges and rates that mean nothing are refused, naming the parameter;
never a silent number.

Each case names a public function of ``models.avoidance``, ``models.sensing``,
``models.formation`` or ``analysis.studies`` and one of its length, radius, range or
rate arguments, and lists the values that have a documented result (``radius = 0`` is
a point; ``NaN`` radius is "no circle"); every other value of negative, zero, NaN and
infinite must raise a ``ValueError`` whose message names the parameter.
"""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.studies import Obstacle, StudyConfig, clearance, line_m_estimate, wilson_interval
from models.avoidance import (
    ApfParameters,
    HafParameters,
    box_clearance,
    circle_clearance,
    cut_clearance,
    haf_cost,
    line_m_axis,
    log_barrier,
    partition_lines,
    pointmass_apf,
    robot_cut_clearance,
    virtual_box,
)
from models.fields import QuadraticField
from models.formation import FollowerParameters, tracking_command
from models.sensing import Extraction, Lidar

HAF = dict(kappa=3.0, mu=2.0, lam=0.5)
TABLE = pd.DataFrame({"point": 0, "x0": [6.0], "y0": [6.0], "outcome": ["stuck"]})

#: name -> (the parameter, a call with the value, the kinds with a documented result)
CASES = {
    "circle_clearance radius": (
        "radius",
        lambda v: circle_clearance([3, 0], [0, 0], v),
        {"zero", "nan"},
    ),
    "virtual_box radius": ("radius", lambda v: virtual_box([0, 0], v, 0.5, 0.0), {"zero", "nan"}),
    "virtual_box h": ("h", lambda v: virtual_box([0, 0], 0.5, v, 0.0), {"zero"}),
    "partition_lines kappa": ("kappa", lambda v: partition_lines([0, 0], 0.5, 0.5, 0.0, v), set()),
    "partition_lines h": ("h", lambda v: partition_lines([0, 0], 0.5, v, 0.0, 3.0), {"zero"}),
    "box_clearance radius": (
        "radius",
        lambda v: box_clearance([3, 0], [0, 0], v, 0.5, 0.0),
        {"zero", "nan"},
    ),
    "cut_clearance radius": (
        "radius",
        lambda v: cut_clearance([2.5, 0], [0, 0], v, 0.5, 0.0, 3.0, 1),
        {"zero", "nan"},
    ),
    "cut_clearance kappa": (
        "kappa",
        lambda v: cut_clearance([2.5, 0], [0, 0], 0.5, 0.5, 0.0, v, 1),
        set(),
    ),
    "robot_cut_clearance h": (
        "h",
        lambda v: robot_cut_clearance([2.5, 0], [2.6, 0], [0, 0], 0.5, v, 3.0, 0.0, 1, "lines"),
        {"zero"},
    ),
    "log_barrier rho": ("rho", lambda v: log_barrier(0.5, 1.0, v), set()),
    "haf_cost rho": ("rho", lambda v: haf_cost(1.0, 0.5, v), set()),
    "pointmass_apf radius": (
        "radius",
        lambda v: pointmass_apf(QuadraticField(), (3.0, 3.0), v, ApfParameters()),
        set(),
    ),
    "ApfParameters rho": ("rho", lambda v: ApfParameters(rho=v), set()),
    "ApfParameters h": ("h", lambda v: ApfParameters(h=v), {"zero"}),
    "HafParameters kappa": ("kappa", lambda v: HafParameters(**{**HAF, "kappa": v}), set()),
    "HafParameters rho": ("rho", lambda v: HafParameters(**HAF, rho=v), set()),
    "HafParameters phi_rate": ("phi_rate", lambda v: HafParameters(**HAF, phi_rate=v), set()),
    "Lidar range_min": ("range_min", lambda v: Lidar(range_min=v), {"zero"}),
    "Lidar range_max": ("range_max", lambda v: Lidar(range_max=v), set()),
    "Lidar rate": ("rate", lambda v: Lidar(rate=v), set()),
    "Extraction max_group_distance": (
        "max_group_distance",
        lambda v: Extraction(max_group_distance=v),
        {"zero"},
    ),  # zero: grouping by distance_proportion alone
    "FollowerParameters z_range": ("z_range", lambda v: FollowerParameters(z_range=v), set()),
    "FollowerParameters psi_range": ("psi_range", lambda v: FollowerParameters(psi_range=v), set()),
    "FollowerParameters z_col_safe": (
        "z_col_safe",
        lambda v: FollowerParameters(z_col_safe=v),
        set(),
    ),
    "tracking_command z": (
        "z",
        lambda v: tracking_command(v, 0.5, 1.414, math.pi / 4, FollowerParameters()),
        {"nan", "inf"},  # not detected: a zero command (documented)
    ),
    "Obstacle radius": ("radius", lambda v: Obstacle((3.0, 3.0), v), set()),
    "clearance radius": ("radius", lambda v: clearance([4.0, 3.0], (0.0, 3.0), v), {"zero"}),
    "wilson_interval z": ("z", lambda v: wilson_interval(5, 10, z=v), set()),
    "line_m_estimate far": (
        "far",
        lambda v: line_m_estimate(TABLE, (0, 0), (3, 3), far=v),
        {"zero"},
    ),
    "StudyConfig t_final": (
        "t_final",
        lambda v: StudyConfig("fig3-8", region=(0, 1, 0, 1), t_final=v),
        set(),
    ),
}
VALUES = {"negative": -0.5, "zero": 0.0, "nan": math.nan, "inf": math.inf}


def _kind(value: float) -> str:
    if math.isnan(value):
        return "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "negative"
    return "zero" if value == 0 else "negative"


_meaningless = st.one_of(
    st.floats(max_value=-1e-300, allow_nan=False),  # negative, -inf included
    st.sampled_from([0.0, -0.0, math.nan, math.inf]),
)


@settings(max_examples=150, deadline=None)
@given(case=st.sampled_from(sorted(CASES)), value=_meaningless)
def test_a_meaningless_length_radius_range_or_rate_is_refused_by_name(case, value):
    parameter, call, documented = CASES[case]
    if _kind(value) in documented:
        call(value)  # a documented result: it must not raise
        return
    with pytest.raises(ValueError, match=f"`?{parameter}`?"):
        call(value)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: circle_clearance([3, 0], [0, 0], -0.5), r"`radius` must be finite and >= 0"),
        (lambda: virtual_box([0, 0], -1, 0.5, 0), r"`radius` must be finite and >= 0"),
        (lambda: partition_lines([0, 0], 0.5, 0.5, 0.0, 0), r"`kappa` must be > 0, got 0"),
        (lambda: log_barrier(0.5, 1, rho=-1), r"`rho` must be > 0, got -1"),
        (lambda: line_m_axis((3, 3), (3, 3)), r"`source` and `center` must differ"),
        (lambda: FollowerParameters(psi_range=4.0), r"`psi_range` must be in \(0, pi\]"),
        (
            lambda: tracking_command(0, 0.5, 1.414, math.pi / 4, FollowerParameters()),
            r"`z` must be a distance > 0 \(or NaN: not detected\), got 0.0",
        ),
        (
            lambda: tracking_command(-1, 0.5, 1.414, math.pi / 4, FollowerParameters()),
            r"`z` must be a distance > 0 .*got -1.0",
        ),
        (lambda: clearance([4.0, 3.0], (0.0, 3.0), -1), r"`radius` must be >= 0, got -1"),
        (lambda: wilson_interval(5, 10, z=-1), r"`z` must be > 0, got -1"),
        (lambda: wilson_interval(5, 10, z=math.nan), r"`z` must be finite, got nan"),
        (
            lambda: line_m_estimate(TABLE, (3, 3), (3, 3)),
            r"`source` and `center` must differ",
        ),
    ],
)
def test_the_reported_calls_are_refused(call, message):
    """Regression: each returned a number (NaN, 0.0, (0, 0), a low above its high)."""
    with pytest.raises(ValueError, match=message):
        call()


def test_a_bearing_range_beyond_pi_about_psi_d_is_refused_as_the_gains_checker_does():
    params = FollowerParameters(psi_range=3 * math.pi / 4)
    params.tracking(1.414, 0.0)  # [-3pi/4, 3pi/4]: inside [-pi, pi]
    with pytest.raises(ValueError, match=r"psi_d -\+ psi_range must lie in \[-pi, pi\]"):
        params.tracking(1.414, math.pi / 2)


def test_outcome_fractions_refuses_an_unknown_outcome():
    """Regression: an unknown outcome was dropped, the fractions summing to 0.5."""
    from analysis.studies import outcome_fractions

    table = pd.DataFrame({"point": [0, 0], "outcome": ["reached", "exploded"]})
    with pytest.raises(ValueError, match=r"outcome must be one of .*got 'exploded' \(1 rows\)"):
        outcome_fractions(table)


def test_a_haf_perimeter_that_does_not_enclose_the_box_corner_is_refused():
    """Regression: ``haf_zoh_leader`` took kappa = 0.1 about a 0.5 m obstacle."""
    import dataclasses

    from models.avoidance import get_avoidance_preset, haf_leader, haf_zoh_leader

    seeking = dataclasses.replace(get_avoidance_preset("fig4-13").seeking, noise_std=0.0)
    haf = HafParameters(kappa=0.1, mu=2.0, lam=0.5)
    corner = math.sqrt(2) * (0.5 + 0.5)  # sqrt(2) (radius + h), h = 0.5
    for build in (haf_zoh_leader, haf_leader):
        with pytest.raises(ValueError, match=rf"`kappa` must exceed .* = {corner:g} m"):
            build(seeking, haf, (3.0, 3.0), 0.5)
    haf_zoh_leader(seeking, dataclasses.replace(haf, kappa=1.5), (3.0, 3.0), 0.5)


def test_empty_obstacle_arrays_are_an_empty_scene():
    """Regression: raw NumPy errors from the reductions over zero circles or slots."""
    from models.formation import follower_view
    from models.sensing import RPLIDAR_A2, Sensing, analytic_detections, nearest_detection

    none = np.zeros((0, 3))
    assert analytic_detections(RPLIDAR_A2, [6.0, 6.0, 0.0], none).shape == (0, 3)
    assert analytic_detections(RPLIDAR_A2, np.zeros((4, 3)), none).shape == (4, 0, 3)
    sensed = Sensing(lidar=RPLIDAR_A2, model="analytic").detect(np.zeros((2, 3)), none)
    assert sensed.shape == (2, 0, 3)
    assert np.isnan(nearest_detection(np.zeros((2, 0, 3)))).all()
    assert nearest_detection(np.zeros((2, 0, 3))).shape == (2, 3)
    view = follower_view(none, 1.414, math.pi / 4, FollowerParameters())
    assert int(view.slot) == -1 and math.isnan(float(view.z)) and math.isnan(float(view.z_obs))
