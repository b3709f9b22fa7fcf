"""The continuous HAF leader: plain seeking outside kappa, the mode signal inside, the switches."""

import numpy as np
import pytest

from hybrid import simulate
from models.avoidance import (
    HafParameters,
    cut_clearance,
    haf_leader,
    haf_leader_initial_state,
    log_barrier,
    partition_axis,
)
from models.seeker import continuous_seeker
from models.source_seeking import (
    SourceSeekingParameters,
    initial_filter_state,
    measure,
    sensor_position,
)

SEEKING = SourceSeekingParameters(
    sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)
HAF = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)  # Fig. 4-13: mu - lambda = 1e4
CENTER = (3.0, 3.0)
START = np.array([6.0, 6.0, -3 * np.pi / 4])  # Section 4-3


def test_outside_kappa_the_leader_is_the_plain_seeker_and_it_switches_on_the_perimeter():
    leader = haf_leader(SEEKING, HAF, CENTER, 0.5)
    x0 = haf_leader_initial_state(leader, SEEKING, START, CENTER)
    tol = {"rtol": 1e-8, "atol": 1e-10, "max_step": 0.05}
    arc = simulate(leader.system, x0, (0.0, 14.0), 10, **tol)
    assert leader.mode_sequence(arc)[:2] in (("0", "1"), ("0", "2"))
    k, t_switch = arc.jump_indices[0], arc.jump_times[0]
    assert np.hypot(arc.x[k, 0] - 3.0, arc.x[k, 1] - 3.0) == pytest.approx(3.0, abs=1e-9)
    plain = simulate(
        continuous_seeker(SEEKING),
        [*START, initial_filter_state(START, SEEKING)],
        (0.0, t_switch),
        10,
        **tol,
    )
    # the same ODE solved twice (the leader carries phi_f): agreement at the solver's
    # tolerance, 2e-5 measured at rtol 1e-8 (3e-7 at 1e-10)
    np.testing.assert_allclose(arc.x[k, :4], plain.x[-1], atol=1e-4)


@pytest.mark.parametrize("evaluate_at", ["sensor", "centre"])
def test_in_mode_q_the_filter_is_fed_j_minus_the_barrier(evaluate_at):
    haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, evaluate_at=evaluate_at)
    leader = haf_leader(SEEKING, haf, CENTER, 0.5)
    x = np.array([4.3, 3.9, -2.5, -30.0, 0.1])
    t = 0.37
    pose = x[:3]
    point = sensor_position(pose, t, SEEKING) if evaluate_at == "sensor" else x[:2]
    axis = partition_axis(x[:2], CENTER, x[4])
    J = measure(pose, t, SEEKING)
    for q in (1, 2):
        z = cut_clearance(point, CENTER, 0.5, 0.5, axis, 3.0, q).z
        assert 0 < z < haf.rho  # the barrier is active here
        eta_rate = leader.system.f(np.array([*x, q]), t, 0)[3]
        assert eta_rate == pytest.approx(SEEKING.h * (J - log_barrier(z, J, haf.rho) - x[3]))
    assert leader.system.f(np.array([*x, 0]), t, 0)[3] == pytest.approx(SEEKING.h * (J - x[3]))


def test_phi_is_low_passed_with_half_the_moving_average_window():
    leader = haf_leader(SEEKING, HAF, CENTER, 0.5)
    x = np.array([5.0, 3.0, np.pi, -20.0, 0.0])  # heading straight at the centre: phi = 0
    turned = x.copy()
    turned[2] -= 0.2  # phi = +0.2
    assert leader.system.f(np.array([*x, 0]), 0.0, 0)[4] == 0.0
    rate = leader.system.f(np.array([*turned, 0]), 0.0, 0)[4]
    assert rate == pytest.approx(0.2 / 12.5, rel=1e-12)  # tau = 2500 / 100 Hz / 2


def test_leader_arguments_are_checked():
    with pytest.raises(ValueError, match="noise_std must be 0"):
        haf_leader(
            SourceSeekingParameters(
                sensor="fixed",
                omega=0.5,
                h=2,
                c=80,
                alpha=1.8,
                R=0.1,
                b=0.5,
                V_c=0.005,
                noise_std=0.1,
            ),
            HAF,
            CENTER,
            0.5,
        )
    with pytest.raises(ValueError, match="radius must be > 0"):
        haf_leader(SEEKING, HAF, CENTER, -0.5)
    with pytest.raises(TypeError, match="seeking must be a SourceSeekingParameters"):
        haf_leader({"sensor": "fixed"}, HAF, CENTER, 0.5)


@pytest.mark.slow
def test_the_leader_from_the_thesis_start_passes_the_obstacle():
    leader = haf_leader(SEEKING, HAF, CENTER, 0.5)
    x0 = haf_leader_initial_state(leader, SEEKING, START, CENTER)
    arc = simulate(leader.system, x0, (0.0, 60.0), 1000, max_step=0.05)
    clearance = np.hypot(arc.x[:, 0] - 3.0, arc.x[:, 1] - 3.0)
    assert clearance.min() > 0.5 + 0.235 / 2  # the ROSbot's half length never touches it
    # past the obstacle: on the far side of the line through it normal to M
    assert (arc.x[-1, 0] + arc.x[-1, 1]) / np.sqrt(2) < 3 * np.sqrt(2)
    assert np.any(np.abs(arc.x[:, 0] - arc.x[:, 1]) > 1.0)  # off M
