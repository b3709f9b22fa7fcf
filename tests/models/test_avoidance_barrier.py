"""Potentials of Chapter 4: the barrier of Eq. 4-2.2 repels, Eq. 4-1.1a as printed does not."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from models.avoidance import (
    ApfParameters,
    apf_signal,
    apf_signal_gradient,
    cut_clearance,
    haf_signal,
    log_barrier,
    log_barrier_partials,
    printed_potential,
    printed_potential_slope,
)
from models.fields import QuadraticField

RHO = 0.75


def test_barrier_is_the_printed_formula_on_its_range_and_zero_beyond():
    z = np.array([0.1, 0.3, 0.6])
    J = np.array([-17.0, 0.5, 3.0])
    expected = (np.abs(J) + 1) * (z - RHO) ** 2 * np.log(RHO / z)  # Eq. 4-2.2, by hand
    np.testing.assert_allclose(log_barrier(z, J, RHO), expected, rtol=1e-15)
    assert np.all(log_barrier([RHO, 1.0, 10.0], -5.0, RHO) == 0.0)


def test_barrier_blows_up_at_the_boundary_and_decreases_with_the_distance():
    z = np.geomspace(1e-300, RHO, 200)
    b = log_barrier(z, -17.0, RHO)
    assert np.all(np.diff(b) < 0)  # larger the closer
    assert b[0] > 1e3 * float(log_barrier(0.5, -17.0, RHO))
    assert log_barrier(0.0, -17.0, RHO) == np.inf


@settings(max_examples=200, deadline=None)
@given(st.floats(1e-3, 0.74), st.floats(-50.0, 50.0).filter(lambda J: abs(J) > 1e-3))
def test_barrier_partials_match_central_differences(z, J):
    d_z, d_J = log_barrier_partials(z, J, RHO)
    step = 1e-7 * z
    fd_z = (log_barrier(z + step, J, RHO) - log_barrier(z - step, J, RHO)) / (2 * step)
    fd_J = (log_barrier(z, J + 1e-6, RHO) - log_barrier(z, J - 1e-6, RHO)) / 2e-6
    # relative error of a central difference: O(step^2 f''') plus rounding O(eps f / step)
    assert d_z == pytest.approx(fd_z, rel=1e-5, abs=1e-6)
    assert d_J == pytest.approx(fd_J, rel=1e-6, abs=1e-8)
    assert d_z < 0  # repulsive: the cost grows as the distance shrinks


def test_barrier_is_continuously_differentiable_at_rho():
    for side in (-1e-6, 1e-6):
        d_z, d_J = log_barrier_partials(RHO + side, -17.0, RHO)
        assert abs(d_z) < 1e-10 and abs(d_J) < 1e-11
    assert log_barrier(RHO - 1e-6, -17.0, RHO) < 1e-15


def test_printed_potential_vanishes_at_contact_and_jumps_at_rho():
    assert printed_potential(0.0, RHO) == 0.0  # no barrier: nothing at contact
    left = float(printed_potential(RHO - 1e-12, RHO))
    assert left == pytest.approx(RHO**2 * np.log(RHO), rel=1e-9)  # -0.162, then 0 beyond
    assert printed_potential(RHO + 1e-12, RHO) == 0.0
    assert float(printed_potential(np.exp(-0.5), 1.0)) == pytest.approx(-0.5 / np.e, rel=1e-12)
    z = np.linspace(0.05, 0.7, 50)
    fd = (printed_potential(z + 1e-7, RHO) - printed_potential(z - 1e-7, RHO)) / 2e-7
    np.testing.assert_allclose(printed_potential_slope(z, RHO), fd, atol=1e-7)


FIELD = QuadraticField()
CENTER = np.array([3.0, 3.0])


def _numeric_gradient(fn, p, step=1e-6):
    grad = np.zeros(2)
    for k in range(2):
        e = np.zeros(2)
        e[k] = step
        grad[k] = (fn(p + e) - fn(p - e)) / (2 * step)
    return grad


@pytest.mark.parametrize("potential", ["log-barrier", "printed"])
def test_apf_gradient_matches_finite_differences_and_repels(potential, rng):
    params = ApfParameters(potential=potential)
    for _ in range(40):
        direction = rng.uniform(-np.pi, np.pi)
        distance = rng.uniform(1.02, 1.0 + (np.sqrt(RHO) if potential == "log-barrier" else RHO))
        p = CENTER + distance * np.array([np.cos(direction), np.sin(direction)])

        def signal(point):
            return float(apf_signal(FIELD.value(*point), point, CENTER, 0.5, params))

        value, gradient = apf_signal_gradient(
            FIELD.value(*p), FIELD.gradient(*p), p, CENTER, 0.5, params
        )
        assert value == pytest.approx(signal(p), rel=1e-14)
        np.testing.assert_allclose(gradient, _numeric_gradient(signal, p), rtol=1e-5, atol=1e-6)
        # the potential's own part of the gradient points away from the safety disc
        outward = (p - CENTER) / np.linalg.norm(p - CENTER)
        barrier_part = gradient - FIELD.gradient(*p)
        if potential == "log-barrier":
            assert barrier_part @ outward > 0
        else:  # printed: repels only for d > e^{-1/2}; closer in, U rises to 0: it attracts
            d = distance - 1.0
            assert np.sign(barrier_part @ outward) == np.sign(2 * np.log(d) + 1)


@pytest.mark.parametrize("q", [1, 2])
def test_the_mode_signal_is_lower_near_the_cut_and_its_gradient_points_away(q, rng):
    """Eq. 4-2.1 with the maximiser's sign: J - B(d_q, J) falls towards R^2 \\ O_q."""
    axis = np.pi / 4

    def signal(point):
        z = cut_clearance(point, CENTER, 0.5, 0.5, axis, 3.0, q).z
        return float(haf_signal(FIELD.value(*point), z, q, RHO))

    tested = 0
    for p in rng.uniform(0.5, 5.5, size=(400, 2)):
        c = cut_clearance(p, CENTER, 0.5, 0.5, axis, 3.0, q)
        if not 1e-3 < c.z < RHO - 1e-3:
            continue
        tested += 1
        away = (p - c.nearest) / np.linalg.norm(p - c.nearest)
        barrier_gradient = _numeric_gradient(signal, p) - FIELD.gradient(*p)
        assert barrier_gradient @ away > 0
        assert signal(p) < FIELD.value(*p)
    assert tested > 20


def test_mode_zero_signal_is_the_measurement():
    assert haf_signal(-17.0, 0.0, 0, RHO) == -17.0  # no barrier, even at d = 0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rho": 0.0}, r"`rho` must be > 0, got 0\.0"),
        ({"h": -0.5}, r"`h` must be >= 0, got -0\.5"),
        ({"shape": "square"}, r"`shape` must be one of \('circle', 'diamond'\), got 'square'"),
        ({"potential": "U"}, r"`potential` must be one of \('log-barrier', 'printed'\), got 'U'"),
        ({"evaluate_at": "bump"}, r"`evaluate_at` must be one of \('sensor', 'centre', 'lidar'\)"),
    ],
)
def test_bad_apf_parameters_raise_clear_errors(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ApfParameters(**kwargs)


def test_the_diamond_is_the_virtual_box_with_its_corner_towards_the_point():
    params = ApfParameters(shape="diamond")
    p = np.array([5.0, 3.0])  # on the axis through the corner at 3 + sqrt 2
    got = apf_signal(-17.0, p, CENTER, 0.5, params)
    z = (2.0 - np.sqrt(2.0)) ** 2
    assert float(got) == pytest.approx(-17.0 - float(log_barrier(z, -17.0, RHO)), rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(
    arrays(float, st.integers(1, 30), elements=st.floats(0.0, 2.0, allow_subnormal=False)),
    st.floats(-50.0, 50.0),
)
def test_one_number_gives_its_entry_of_the_array_to_the_bit(z, J):
    """A number stays a number (``models._operands``) with the array's bits, ``z = 0``
    (inf), ``z >= rho`` (0) and ``z = inf`` included."""
    z = np.concatenate([z, [0.0, 0.75, np.inf]])
    batch = log_barrier(z, J, 0.75)
    one_by_one = [log_barrier(float(v), J, 0.75) for v in z]
    assert all(isinstance(v, float) for v in one_by_one)
    np.testing.assert_array_equal(batch, one_by_one)
