"""Requirements: robustness values by hand, and the running form equal to the one-shot one."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from analysis.robustness import Requirement, clear, reach, requirement


def test_clear_is_the_smallest_distance_to_the_disc_minus_the_margin():
    # points 3.0, 1.0 and 2.0 m from the centre of a disc of radius 0.5
    t = np.array([0.0, 1.0, 2.0])
    xp = np.array([[6.0, 3.0], [3.0, 4.0], [1.0, 3.0]])
    assert clear((3.0, 3.0), 0.5, margin=0.2).robustness(t, xp) == pytest.approx(0.3, abs=1e-15)


def test_reach_is_the_arrival_radius_minus_the_final_distance():
    t = np.array([0.0, 5.0])
    xp = np.array([[0.0, 0.0], [0.3, 0.4]])  # ends 0.5 m away: the start inside does not count
    assert reach((0.0, 0.0)).robustness(t, xp) == pytest.approx(-0.4, abs=1e-15)


def test_both_is_the_smaller_of_the_two():
    both = requirement("both", source=(0.0, 0.0), center=(3.0, 3.0), radius=0.5)
    t = np.array([0.0, 5.0])
    xp = np.array([[3.0, 3.6], [0.0, 0.05]])  # 0.1 m of clearance, 0.05 m from the source
    assert both.robustness(t, xp) == pytest.approx(0.05, abs=1e-15)
    assert both.name == "clear & reach"


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({}, "exactly one of `always` and `final`"),
        ({"always": abs, "final": abs}, "exactly one of `always` and `final`"),
    ],
)
def test_a_requirement_needs_one_margin(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Requirement("r", **kwargs)


def test_bad_layouts_name_the_parameter():
    with pytest.raises(ValueError, match=r"`radius` must be > 0 m, got -1"):
        clear((0, 0), -1.0)
    with pytest.raises(ValueError, match=r"`margin` must be >= 0 m, got -0.1"):
        clear((0, 0), 1.0, margin=-0.1)
    with pytest.raises(ValueError, match="unknown requirement 'near'; valid: reach, clear, both"):
        requirement("near", source=(0, 0), center=(3, 3), radius=0.5)


@settings(max_examples=40, deadline=None)
@given(
    arrays(float, (4, 6, 2), elements=st.floats(-5, 5)),
    st.sampled_from(["reach", "clear", "both"]),
)
def test_running_robustness_of_a_batch_equals_each_trajectory_scored_alone(paths, name):
    """The lock-step search scores members sample by sample; the replay scores the arc at
    once: the two must agree on the same points."""
    req = requirement(name, source=(0.0, 0.0), center=(1.0, 1.0), radius=0.5)
    t = np.linspace(0.0, 1.0, paths.shape[1])
    running = req.running(paths.shape[0])
    members = np.arange(paths.shape[0])
    for k in range(paths.shape[1]):
        running.update(t[k], paths[:, k], members)
    alone = [req.robustness(t, path) for path in paths]
    np.testing.assert_allclose(running.values(), alone, rtol=0, atol=1e-15)
