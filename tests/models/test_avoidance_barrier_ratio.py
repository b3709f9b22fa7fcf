"""Algorithm 1's ratio test on the barriers alone (``ratio_costs="barrier"``), Fig. 4-13b.

With ``J_q = B(d_q, J)`` (Eq. 4-2.2) the test ``J_1 >= (mu - lambda) J_2`` holds
whenever both barriers are zero (``0 >= 0``), so inside the perimeter and both
sets, beyond ``rho`` of both cuts, the mode toggles 1 <-> 2 at every
evaluation; where the mode's own barrier is on and the other's is zero, only
the mode whose barrier is on leaves.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from models.avoidance import HafParameters, ModeInputs, log_barrier, mode_update, ratio_costs
from models.avoidance._mode_signal import mode_signal_function

BARRIER = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, rho=0.75, ratio_costs="barrier")


def _inputs(d1, d2, J=-17.0, z=4.0):
    c1, c2 = ratio_costs(J, d1, d2, BARRIER)
    return ModeInputs(z=z, z1=d1, z2=d2, signed1=math.sqrt(d1), signed2=math.sqrt(d2), c1=c1, c2=c2)


def test_the_costs_are_the_barriers_of_eq_4_2_2():
    # B(d, J) = (|J| + 1)(d - rho)^2 log(rho / d) for d < rho, evaluated by hand
    J, d = -17.0, 0.25
    expected = 18.0 * (0.25 - 0.75) ** 2 * math.log(0.75 / 0.25)
    c1, c2 = ratio_costs(J, d, 2.0, BARRIER)
    assert float(c1) == pytest.approx(expected, rel=1e-12) and float(c2) == 0.0
    assert float(log_barrier(d, J, 0.75)) == pytest.approx(expected, rel=1e-12)


def test_both_barriers_zero_toggles_between_1_and_2():
    far = _inputs(1.0, 1.0)  # both cuts farther than sqrt(rho) = 0.866 m
    assert int(mode_update(1, far, BARRIER)) == 2
    assert int(mode_update(2, far, BARRIER)) == 1
    assert int(mode_update(0, far, BARRIER)) == 2  # entry: z1 = z2, the printed tie


def test_only_the_mode_whose_barrier_is_on_leaves():
    near1 = _inputs(0.25, 1.0)  # B_1 > 0, B_2 = 0
    assert int(mode_update(1, near1, BARRIER)) == 2  # B_1 >= 1e4 * 0
    assert int(mode_update(2, near1, BARRIER)) == 2  # 0 >= 1e4 B_1 fails
    positive = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, rho=0.75)
    c1, c2 = ratio_costs(-17.0, 1.0, 1.0, positive)
    assert int(mode_update(1, near1._replace(c1=c1, c2=c2), positive)) == 1  # no toggling


@settings(max_examples=200, deadline=None)
@given(
    d1=st.floats(0.75, 50.0),
    d2=st.floats(0.75, 50.0),
    J=st.floats(-100.0, 100.0),
    z=st.floats(0.0, 9.0),
    q=st.sampled_from([1, 2]),
)
def test_inside_kappa_and_beyond_rho_of_both_cuts_the_mode_always_toggles(d1, d2, J, z, q):
    assert int(mode_update(q, _inputs(d1, d2, J, z), BARRIER)) == 3 - q


@settings(max_examples=200, deadline=None)
@given(
    d1=st.floats(1e-6, 50.0),
    d2=st.floats(1e-6, 50.0),
    J=st.floats(-100.0, 100.0),
    q=st.sampled_from([1, 2]),
)
def test_the_mode_is_kept_only_if_its_own_barrier_is_below_the_others_times_mu(d1, d2, J, q):
    inputs = _inputs(d1, d2, J)
    own, other = (inputs.c1, inputs.c2) if q == 1 else (inputs.c2, inputs.c1)
    kept = int(mode_update(q, inputs, BARRIER)) == q
    assert kept == (own < BARRIER.ratio * other)


def test_numpy_and_compiled_kernels_agree_on_the_barrier_costs():
    pytest.importorskip("numba")
    rng = np.random.default_rng(7)
    n = 400
    pose = np.c_[rng.uniform(3.5, 6.0, n), rng.uniform(3.5, 6.0, n), rng.uniform(-np.pi, np.pi, n)]
    J = rng.uniform(-20.0, -1.0, n)
    q = rng.integers(0, 3, n)
    phi = rng.uniform(-0.3, 0.3, n)
    numpy_law = mode_signal_function("numpy", np.array([3.0, 3.0]), 0.5, BARRIER)
    compiled_law = mode_signal_function("numba", np.array([3.0, 3.0]), 0.5, BARRIER)
    q_np, s_np = numpy_law(pose, None, J, q, phi)
    q_nb, s_nb = compiled_law(pose, None, J, q, phi)
    np.testing.assert_array_equal(q_np, q_nb)
    np.testing.assert_allclose(s_np, s_nb, rtol=1e-12, atol=1e-12)
    assert (q_np[q > 0] != q[q > 0]).any()  # the toggling is exercised
