"""The reported meaningless parameters, each refused with its message (the property over
every such parameter, found from the signatures, is ``test_meaningless_discovered``)."""

import math

import numpy as np
import pandas as pd
import pytest

from analysis.studies import clearance, line_m_estimate, wilson_interval
from models.avoidance import (
    HafParameters,
    circle_clearance,
    line_m_axis,
    log_barrier,
    partition_lines,
    virtual_box,
)
from models.formation import FollowerParameters, tracking_command

TABLE = pd.DataFrame({"point": 0, "x0": [6.0], "y0": [6.0], "outcome": ["stuck"]})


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
