"""The HAF leader, continuous and at 40 Hz: plain seeking beyond kappa, the mode signal within."""

import dataclasses

import numpy as np
import pytest

from hybrid import simulate, simulate_ensemble
from models.avoidance import (
    HafParameters,
    haf_leader,
    haf_leader_initial_state,
    haf_zoh_controller_state,
    haf_zoh_leader,
    log_barrier,
    phi_window_samples,
    robot_cut_clearance,
)
from models.seeker import continuous_seeker, zoh_controller_state, zoh_seeker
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
    J = measure(pose, t, SEEKING)
    for q in (1, 2):
        z = robot_cut_clearance(point, x[:2], CENTER, 0.5, 0.5, 3.0, x[4], q, "lines").z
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
    with pytest.raises(ValueError, match="`noise_std` must be 0"):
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
    with pytest.raises(ValueError, match="`radius` must be > 0"):
        haf_leader(SEEKING, HAF, CENTER, -0.5)
    with pytest.raises(TypeError, match="`seeking` must be a SourceSeekingParameters"):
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


# -- the 40 Hz leader --------------------------------------------------------------------
def _zoh_run(poses, n_samples, haf=HAF, **kwargs):
    leader = haf_zoh_leader(SEEKING, haf, CENTER, 0.5)
    xc0 = haf_zoh_controller_state(poses, SEEKING, haf, CENTER)
    modes = []
    run = simulate_ensemble(
        leader,
        poses,
        xc0,
        n_samples=n_samples,
        observe=lambda k, t, xp, xc, members: modes.append(xc[:, 2].copy()),
        **kwargs,
    )
    return leader, run, np.array(modes)


def test_zoh_leader_is_the_zoh_seeker_until_it_enters_the_perimeter():
    poses = np.array([START, [7.0, 4.0, 2.8]])
    n = 400  # 10 s: both still beyond kappa
    _, run, modes = _zoh_run(poses, n)
    assert np.all(modes == 0)
    plain = simulate_ensemble(
        zoh_seeker(SEEKING), poses, zoh_controller_state(poses, SEEKING), n_samples=n
    )
    np.testing.assert_array_equal(run.plant, plain.plant)  # same operations, same bits


def test_zoh_leader_switches_at_the_first_sample_within_kappa():
    _, run, modes = _zoh_run(START[None, :], 640)  # 16 s
    first = np.flatnonzero(modes[:, 0] != 0)[0]  # the sample that switched (state after it)
    # observe sees the controller state *before* sample k: the switch happened at k - 1
    distance = np.hypot(run.plant[:, 0, 0] - 3.0, run.plant[:, 0, 1] - 3.0)
    assert distance[first - 1] <= 3.0 < distance[first - 2]
    assert modes[first, 0] in (1, 2)


def test_zoh_leader_in_the_ensemble_equals_its_hybrid_form_under_simulate():
    leader = haf_zoh_leader(SEEKING, HAF, CENTER, 0.5)
    pose = np.array([4.4, 4.1, -2.4])  # within kappa from the start
    xc0 = haf_zoh_controller_state(pose[None, :], SEEKING, HAF, CENTER)
    n = 80
    run = simulate_ensemble(leader, pose[None, :], xc0, n_samples=n)
    z0 = leader.initial_state(pose, xc0[0])
    arc = simulate(leader, z0, (0.0, n * SEEKING.T - 1e-9), 10**6)
    samples = leader.split(arc.x[arc.jump_indices])
    # the sample instants are located to ~1e-13 s by the event solver
    np.testing.assert_allclose(samples[0], run.plant[: len(samples[0]), 0], atol=1e-8)
    np.testing.assert_array_equal(samples[1][-1, 2], run.controller_final[0, 2])


def test_the_phi_window_keeps_its_length_in_seconds():
    assert phi_window_samples(HAF, 1 / 40) == 1000
    assert phi_window_samples(HAF, 1 / 100) == 2500  # the thesis's N at its 100 Hz


@pytest.mark.slow
def test_zoh_leader_from_the_thesis_start_avoids_the_obstacle_and_reaches_the_source():
    _, run, modes = _zoh_run(START[None, :], 40 * 150, record_every=4)
    clearance = np.hypot(run.plant[:, 0, 0] - 3.0, run.plant[:, 0, 1] - 3.0)
    assert clearance.min() > 0.5 + 0.235 / 2
    assert np.min(np.hypot(run.plant[:, 0, 0], run.plant[:, 0, 1])) < 0.1  # reached (Sec. 3-3)
    assert set(np.unique(modes)) >= {0.0} and np.any(modes > 0)


def test_the_first_order_phi_filter_is_one_state_with_the_moving_average_delay():
    haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5, phi_filter="first-order")
    assert phi_window_samples(haf, SEEKING.T) == 1
    # a robot parked with the obstacle at phi = 0.2: phi_f relaxes as 1 - e^{-t/12.5}
    pose = np.array([[5.0, 3.0, np.pi - 0.2]])
    leader = haf_zoh_leader(dataclasses.replace(SEEKING, V_c=0.0, c=0.0), haf, CENTER, 0.5)
    xc0 = haf_zoh_controller_state(pose, SEEKING, haf, CENTER)
    xc0[:, 3] = 0.0  # start the filter at 0
    run = simulate_ensemble(leader, pose, xc0, n_samples=400)  # 10 s
    # the controller ran at k = 0..399: 400 steps of the exact discretisation
    assert run.controller_final[0, 3] == pytest.approx(
        0.2 * (1 - np.exp(-400 / 40 / 12.5)), rel=1e-9
    )
