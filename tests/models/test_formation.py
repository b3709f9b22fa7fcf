"""Follower relative coordinates, barriers and tracking law (Eq. 5-2.1 to 5-2.6)."""

import numpy as np
import pytest

from models.formation import (
    Barrier,
    LeaderTracking,
    ObstacleBarrier,
    range_bearing,
    relative_dynamics,
    relative_position,
)


def test_relative_position_and_bearing_of_the_triangle_start():
    # Appendix D set-up: leader at (6, 6), followers at (6, 7.4142) and (7.4142, 6),
    # all heading to the source at the origin (theta = -3pi/4).
    theta = -3 * np.pi / 4
    followers = np.array([[6.0, 6 + np.sqrt(2), theta], [6 + np.sqrt(2), 6.0, theta]])
    rel = relative_position(followers, np.array([6.0, 6.0]))
    np.testing.assert_allclose(rel, [[1.0, 1.0], [1.0, -1.0]], atol=1e-12)
    z, psi = range_bearing(rel)
    np.testing.assert_allclose(z, [np.sqrt(2), np.sqrt(2)], atol=1e-12)
    np.testing.assert_allclose(psi, [np.pi / 4, -np.pi / 4], atol=1e-12)


def test_relative_dynamics_match_differentiated_global_motion():
    rng = np.random.default_rng(5)
    n = 50
    follower = np.column_stack([rng.normal(size=(n, 2)), rng.uniform(-np.pi, np.pi, n)])
    leader = np.column_stack([rng.normal(size=(n, 2)) + 3.0, rng.uniform(-np.pi, np.pi, n)])
    v_f, w_f, v_l, w_l = rng.uniform(0, 1, n), rng.uniform(-2, 2, n), rng.uniform(0, 1, n), 0.3

    def step(h):
        def move(pose, v, w):
            return pose + h * np.column_stack(
                [v * np.cos(pose[:, 2]), v * np.sin(pose[:, 2]), np.broadcast_to(w, v.shape)]
            )

        moved_leader = move(leader, v_l, w_l)[:, :2]
        return range_bearing(relative_position(move(follower, v_f, w_f), moved_leader))

    h = 1e-6
    (z_up, psi_up), (z_down, psi_down) = step(h), step(-h)
    z, psi = range_bearing(relative_position(follower, leader[:, :2]))
    dz, dpsi = relative_dynamics(z, psi, leader[:, 2] - follower[:, 2], v_f, w_f, v_l)
    np.testing.assert_allclose(dz, (z_up - z_down) / (2 * h), atol=1e-7)
    np.testing.assert_allclose(
        dpsi, np.angle(np.exp(1j * (psi_up - psi_down))) / (2 * h), atol=1e-6
    )


def test_barrier_values_and_gradient():
    b = Barrier(desired=1.414, lower=0.414, upper=2.914, beta=2.5)
    assert float(b(2.914)) == pytest.approx(2.5)  # beta at either bound
    assert float(b(0.414)) == pytest.approx(2.5)
    assert float(b(1.414)) == 0.0
    x = np.linspace(0.5, 2.9, 7).reshape(7, 1) * np.ones((1, 3))  # batch shape (7, 3)
    h = 1e-6
    np.testing.assert_allclose(b.gradient(x), (b(x + h) - b(x - h)) / (2 * h), atol=1e-6)
    assert b.gradient(x).shape == (7, 3)
    # G = largest |dB/dx| on the range, attained at the nearer bound (C-1.1).
    assert b.max_gradient == pytest.approx(2 * 2.5 / 1.0)
    assert float(abs(b.gradient(0.414))) == pytest.approx(b.max_gradient)
    with pytest.raises(ValueError, match="lower < desired < upper"):
        Barrier(desired=0.3, lower=0.414, upper=2.0, beta=1.0)
    with pytest.raises(ValueError, match="`beta` must be > 0, got -1"):
        Barrier(desired=1.0, lower=0.5, upper=2.0, beta=-1)


def test_obstacle_barrier():
    b = ObstacleBarrier(critical_angle=np.pi / 2, beta=0.75)
    psi = np.array([-np.pi, -np.pi / 2, -0.3, 0.3, np.pi / 2, 2.0])
    inner = 0.75 * (np.pi / 2 - 0.3) ** 2 / (np.pi / 2) ** 2  # same at -0.3 and 0.3
    np.testing.assert_allclose(b(psi), [0, 0, inner, inner, 0, 0], atol=1e-12)
    assert b.max_gradient == pytest.approx(2 * 0.75 / (np.pi / 2))
    assert float(b.gradient(1e-9)) == pytest.approx(-b.max_gradient, rel=1e-6)


def test_tracking_law_makes_closed_loop_of_eq_5_2_5():
    law = LeaderTracking(
        Barrier(1.414, 0.414, 2.414, 2.5),
        Barrier(0.785, 0.17, 1.39, 1.35),
        k_z=0.01,
        k_psi=0.6,
        delta_z=0.6,
        delta_psi=0.1,
        v_leader=0.1,
    )
    rng = np.random.default_rng(1)
    z, psi = rng.uniform(0.5, 2.3, (4, 5)), rng.uniform(0.2, 1.3, (4, 5))
    offset = rng.uniform(-np.pi, np.pi, (4, 5))
    v, omega = law(z, psi)
    dz, dpsi = relative_dynamics(z, psi, offset, v, omega, 0.1)
    gz, gp = law.barrier_z.gradient(z), law.barrier_psi.gradient(psi)
    alpha = offset - psi
    np.testing.assert_allclose(
        dz, -0.01 * gz - 0.1 * np.tanh(0.1 * gz / 0.6) + 0.1 * np.cos(alpha), atol=1e-12
    )
    np.testing.assert_allclose(
        dpsi,
        -0.6 * gp - 0.1 / z * np.tanh(0.1 * gp / (z * 0.1)) + 0.1 / z * np.sin(alpha),
        atol=1e-12,
    )
    with pytest.raises(ValueError, match="`k_psi` must be > 0, got 0"):
        LeaderTracking(law.barrier_z, law.barrier_psi, 0.01, 0, 0.6, 0.1, 0.1)
