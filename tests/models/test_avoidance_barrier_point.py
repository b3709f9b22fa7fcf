"""Where the barrier is evaluated: ``r_c + beta (r_s - r_c)``, the LiDAR, the centre."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from models.avoidance import ApfParameters, HafParameters
from models.avoidance._options import LIDAR_OFFSET, barrier_point
from models.source_seeking import SourceSeekingParameters, sensor_position

OSCILLATING = SourceSeekingParameters(
    sensor="oscillating", omega=20.0, h=1.0, c=80.0, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)


@settings(max_examples=100, deadline=None)
@given(
    x=st.floats(-10, 10),
    y=st.floats(-10, 10),
    theta=st.floats(-math.pi, math.pi),
    t=st.floats(0, 100),
    beta=st.floats(0, 1),
)
def test_the_point_lies_on_the_arm_at_beta_of_its_length(x, y, theta, t, beta):
    pose = np.array([x, y, theta])
    params = HafParameters(kappa=3.0, mu=2.0, lam=0.5, sensor_fraction=beta)
    point = barrier_point(pose, t, OSCILLATING, params)
    sensor = sensor_position(pose, t, OSCILLATING)
    assert np.hypot(*(point - pose[:2])) == pytest.approx(beta * 0.1, abs=1e-12)
    assert np.hypot(*(sensor - point)) == pytest.approx((1 - beta) * 0.1, abs=1e-12)


def test_beta_one_is_the_sensor_and_the_centre_is_none():
    pose = np.array([[1.0, 2.0, 0.3], [4.0, 5.0, -2.0]])
    sensor = sensor_position(pose, 1.234, OSCILLATING)
    np.testing.assert_array_equal(barrier_point(pose, 1.234, OSCILLATING, ApfParameters()), sensor)
    assert barrier_point(pose, 1.234, OSCILLATING, ApfParameters(evaluate_at="centre")) is None


def test_the_lidar_is_0_02_m_ahead_along_the_heading_whatever_the_dither():
    # rosbot.xacro: rplidar_joint origin xyz="0.02 0 0.086"
    assert LIDAR_OFFSET == 0.02
    pose = np.array([1.0, 2.0, math.pi / 2])
    for t in (0.0, 0.1, 0.37):
        point = barrier_point(pose, t, OSCILLATING, ApfParameters(evaluate_at="lidar"))
        np.testing.assert_allclose(point, [1.0, 2.02], atol=1e-15)


@pytest.mark.parametrize("beta", [-0.1, 1.5, float("nan")])
def test_a_fraction_outside_0_1_is_refused_naming_it(beta):
    with pytest.raises(ValueError, match="`sensor_fraction` must be"):
        ApfParameters(sensor_fraction=beta)
