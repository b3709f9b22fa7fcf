"""HybridArc: domain bookkeeping, selection, interpolation, export."""

import numpy as np
import pytest

from hybrid import HybridArc, TerminationCause, simulate
from tests.hybrid.examples import GRAVITY, ball_jump_times, bouncing_ball, timer


@pytest.fixture
def ball_arc():
    return simulate(bouncing_ball(0.8), [1.0, 0.0], (0.0, 2.0), 10)


def test_jump_bookkeeping(ball_arc):
    idx = ball_arc.jump_indices
    assert np.all(ball_arc.j[idx + 1] == ball_arc.j[idx] + 1)
    assert np.all(ball_arc.t[idx + 1] == ball_arc.t[idx])
    first = ball_jump_times(3)
    np.testing.assert_allclose(ball_arc.jump_times, first, atol=1e-10)
    np.testing.assert_allclose(ball_arc.flow_lengths[:3], np.diff(np.r_[0.0, first]), atol=1e-10)
    assert ball_arc.n_jumps == 3
    assert ball_arc.flow_lengths.shape == (4,)


def test_arrays_are_read_only(ball_arc):
    with pytest.raises(ValueError, match="read-only"):
        ball_arc.x[0, 0] = 5.0


def test_interpolate_matches_the_analytic_parabola(ball_arc):
    t1 = ball_jump_times(1)[0]
    v1 = 0.8 * GRAVITY * t1
    for t in np.linspace(t1 + 0.01, t1 + 0.6, 7):
        s = t - t1
        expected = [v1 * s - 0.5 * GRAVITY * s**2, v1 - GRAVITY * s]
        np.testing.assert_allclose(ball_arc.interpolate(t, j=1), expected, atol=1e-9)
    expected = [1 - 0.5 * GRAVITY * 0.04, -GRAVITY * 0.2]
    np.testing.assert_allclose(ball_arc.interpolate(0.2), expected, atol=1e-9)


def test_interpolate_chooses_the_left_or_right_limit_at_a_jump(ball_arc):
    t1 = ball_arc.jump_times[0]
    left, right = ball_arc.interpolate(t1, j=0), ball_arc.interpolate(t1, j=1)
    assert left[1] < 0 < right[1]
    np.testing.assert_allclose(right[1], -0.8 * left[1], rtol=1e-12)


def test_interpolate_takes_a_vector_of_times_and_of_intervals(ball_arc):
    """The default arc is dense: at 200 times across three bounces the state is the
    analytic one to 1e-9 (a ball that is never below ground)."""
    t1, t2 = ball_jump_times(2)
    times = np.linspace(t1 + 1e-6, t2 - 1e-6, 200)
    s = times - t1
    v1 = 0.8 * GRAVITY * t1
    expected = np.column_stack([v1 * s - 0.5 * GRAVITY * s**2, v1 - GRAVITY * s])
    np.testing.assert_allclose(ball_arc.interpolate(times), expected, atol=1e-9)
    t_jump = ball_arc.jump_times[0]
    both = ball_arc.interpolate([t_jump, t_jump], j=[0, 1])
    np.testing.assert_allclose(both[1, 1], -0.8 * both[0, 1], rtol=1e-12)
    assert ball_arc.interpolate(np.zeros((2, 3))).shape == (2, 3, 2)


def test_interpolate_without_dense_output_is_linear_between_samples():
    arc = simulate(timer(0.1), [0.0], (0.0, 0.35), 10, dense_output=False)
    np.testing.assert_allclose(arc.interpolate(0.25, j=2), [0.05], atol=1e-9)


def test_interpolate_off_the_domain_raises(ball_arc):
    with pytest.raises(ValueError, match="not on the hybrid time domain on flow interval j=0"):
        ball_arc.interpolate(1.5, j=0)


def test_restrict_and_slice(ball_arc):
    part = ball_arc.restrict(j=(1, 2))
    assert set(np.unique(part.j)) == {1, 2}
    early = ball_arc.restrict(t=(0.0, 0.3))
    assert early.t[-1] <= 0.3 and early.n_jumps == 0
    head = ball_arc[:5]
    assert len(head) == 5 and isinstance(head, HybridArc)
    with pytest.raises(ValueError, match="no sample"):
        ball_arc.restrict(t=(10.0, 11.0))


def test_evaluate_energy_is_conserved_on_flows_and_lost_at_jumps(ball_arc):
    energy = ball_arc.evaluate(lambda x: GRAVITY * x[0] + 0.5 * x[1] ** 2)
    on_first_flow = energy[ball_arc.j == 0]
    np.testing.assert_allclose(on_first_flow, GRAVITY, rtol=1e-9)
    i = ball_arc.jump_indices[0]
    assert energy[i + 1] == pytest.approx(0.64 * energy[i], rel=1e-9)


def test_dataframe_has_named_columns(ball_arc):
    frame = ball_arc.to_dataframe()
    assert list(frame.columns) == ["t", "j", "height", "velocity"]
    assert len(frame) == len(ball_arc)
    np.testing.assert_array_equal(frame["height"].to_numpy(), ball_arc.x[:, 0])


def test_termination_cause_message_says_what_to_do():
    assert "Increase `j_span`" in str(TerminationCause.J_REACHED_END_OF_JSPAN)


def test_refine_inserts_interpolated_samples_on_the_parabola(ball_arc):
    fine = ball_arc.refine(points_per_step=8)
    assert len(fine) > len(ball_arc)
    assert fine.n_jumps == ball_arc.n_jumps
    np.testing.assert_allclose(fine.jump_times, ball_arc.jump_times)
    first = fine.j == 0
    np.testing.assert_allclose(fine.x[first, 0], 1 - 0.5 * GRAVITY * fine.t[first] ** 2, atol=1e-9)
