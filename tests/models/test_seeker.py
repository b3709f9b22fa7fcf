"""Chapter 3 closed loops: ensemble engine vs `simulate`, sensor rate, continuous model."""

import dataclasses

import numpy as np
import pytest

from hybrid import TerminationCause, simulate, simulate_ensemble
from models.drive import Drive
from models.seeker import (
    composed_continuous_seeker,
    continuous_seeker,
    zoh_controller_state,
    zoh_seeker,
)
from models.source_seeking import SourceSeekingParameters, initial_filter_state, measure
from models.unicycle import ActuatorLag, unicycle_arc

OSCILLATING = SourceSeekingParameters(
    sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)
FIXED = SourceSeekingParameters(
    sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8, R=0.1, b=0.5, V_c=0.005
)
POSES = np.array([[3.0, 3.0, -2.356], [-2.0, 4.0, 0.3], [4.0, -1.0, 3.0]])


def _simulate_member(loop, pose, params, seconds, **kwargs):
    system = loop.hybrid_system()
    z0 = loop.initial_state(pose, zoh_controller_state(pose, params))
    arc = simulate(system, z0, (0.0, seconds), 10**6, **kwargs)
    return arc, loop.split(arc.x[arc.jump_indices])[0]  # plant at each sample instant


@pytest.mark.parametrize("params", [OSCILLATING, FIXED], ids=["oscillating", "fixed"])
def test_ensemble_and_simulate_agree_over_the_first_20_seconds(params):
    # a wall at x = 2.9 stops member 0 (which heads from (3, 3) toward the source) early
    loop = dataclasses.replace(zoh_seeker(params), alive=lambda xp, t: xp[..., 0] + 2.9)
    loop = dataclasses.replace(loop, alive=None) if params is FIXED else loop
    n = 800  # 20 s at 40 Hz
    run = simulate_ensemble(loop, POSES, zoh_controller_state(POSES, params), n_samples=n)
    for i, pose in enumerate(POSES):
        arc, samples = _simulate_member(loop, pose, params, n * params.T - 1e-9)
        k = len(samples)
        # tolerance 1e-8 m/rad: the event solver's sample instants carry ~1e-13 s
        np.testing.assert_allclose(samples, run.plant[:k, i], atol=1e-8, rtol=0)
        if run.termination_cause[i] is TerminationCause.STATE_NOT_IN_C_UNION_D:
            assert arc.termination_cause is TerminationCause.STATE_NOT_IN_C_UNION_D
            assert abs(arc.t_final - run.end_time[i]) <= params.T


def test_numerical_flow_agrees_with_the_exact_arc():
    loop = zoh_seeker(OSCILLATING)
    pose = POSES[0]
    _, exact = _simulate_member(loop, pose, OSCILLATING, 5.0)
    system = loop.hybrid_system(closed_form=False)
    z0 = loop.initial_state(pose, zoh_controller_state(pose, OSCILLATING))
    # DOP853: its 7th-order interpolant gives the state at each sample instant to ~1e-13
    # (RK45's 4th-order one, at the same rtol, ~1e-9 per sample, amplified by the loop)
    arc = simulate(system, z0, (0.0, 5.0), 10**6, method="DOP853", rtol=1e-12, atol=1e-14)
    numeric = loop.split(arc.x[arc.jump_indices])[0]
    np.testing.assert_allclose(numeric, exact, atol=1e-9)


def test_sensor_at_the_controller_rate_is_the_same_as_no_sensor_rate():
    a = simulate_ensemble(
        zoh_seeker(FIXED),
        POSES,
        zoh_controller_state(POSES, FIXED),
        n_samples=200,
        record_every=None,
    )
    b = simulate_ensemble(
        zoh_seeker(FIXED, sensor_rate=40.0),
        POSES,
        zoh_controller_state(POSES, FIXED, sensor_rate=40.0),
        n_samples=200,
        record_every=None,
    )
    np.testing.assert_allclose(a.plant_final, b.plant_final, atol=1e-12)


def test_a_100_hz_sensor_measures_at_its_latest_instant():
    loop = zoh_seeker(OSCILLATING, sensor_rate=100.0)
    xc0 = zoh_controller_state(POSES, OSCILLATING, sensor_rate=100.0)
    xc1, u0 = loop.controller(xc0, POSES, 0.0, 0)
    pose1 = unicycle_arc(POSES, u0[:, 0], u0[:, 1], 0.025)
    xc2, _ = loop.controller(xc1, pose1, 0.025, 1)
    # sample 1 at t = 0.025 s uses the sensor instant 0.02 s: pose 0.02 s along the arc
    pose_at_sensor = unicycle_arc(POSES, u0[:, 0], u0[:, 1], 0.02)
    np.testing.assert_allclose(xc2[:, 1], measure(pose_at_sensor, 0.02, OSCILLATING), atol=1e-13)


def test_continuous_seeker_heads_for_the_source():
    pose = np.array([3.0, 3.0, np.arctan2(-3, -3)])
    z0 = np.r_[pose, initial_filter_state(pose, OSCILLATING)]
    arc = simulate(continuous_seeker(OSCILLATING), z0, (0.0, 120.0), 0, max_step=0.01)
    d = np.hypot(arc.x[:, 0], arc.x[:, 1])
    assert d.min() < 0.5 * d[0]
    assert arc.termination_cause is TerminationCause.T_REACHED_END_OF_TSPAN


def test_continuous_seeker_with_a_drive_moves_on_its_velocity_states():
    # state (x, y, theta, v_a, Omega_a, eta): at rest the pose does not move and the
    # velocities ramp at the bounds toward the saturated commands (V_c = 0.1 m/s here)
    drive = Drive(accel=0.3, angular_accel=3.0)
    system = continuous_seeker(OSCILLATING, drive)
    assert system.state_names == ("x", "y", "theta", "v_a", "omega_a", "eta")
    pose = np.array([3.0, 3.0, 0.5])
    z = np.r_[pose, 0.0, 0.0, initial_filter_state(pose, OSCILLATING)]
    np.testing.assert_allclose(system.flow_map(z, 0.0)[:5], [0.0, 0.0, 0.0, 0.3, 0.0], atol=1e-15)
    assert continuous_seeker(OSCILLATING, Drive()).state_names == ("x", "y", "theta", "eta")
    with pytest.raises(ValueError, match="not both"):
        continuous_seeker(dataclasses.replace(OSCILLATING, actuator_lag=ActuatorLag(0.1)), drive)
    with pytest.raises(ValueError, match="command_rate=10 Hz runs only in the sampled loop"):
        continuous_seeker(OSCILLATING, dataclasses.replace(drive, command_rate=10.0))


def test_noisy_sensor_needs_a_generator():
    noisy = dataclasses.replace(OSCILLATING, noise_std=0.01)
    with pytest.raises(ValueError, match=r"noise_std is 0.01 > 0: pass rng"):
        zoh_seeker(noisy)
    with pytest.raises(ValueError, match="`sensor_rate` must be > 0 Hz, got -1"):
        zoh_seeker(OSCILLATING, sensor_rate=-1)


@pytest.mark.parametrize("params", [OSCILLATING, FIXED], ids=["oscillating", "fixed"])
def test_fig_3_2_composed_block_by_block_is_the_fused_loop_to_the_bit(params):
    """The five blocks do the fused flow map's arithmetic in the same order, and the
    solver integrates only their states (not the counters): composition changes no bit."""
    pose = POSES[0]
    eta0 = float(initial_filter_state(pose, params))
    composed = composed_continuous_seeker(params)
    blocks = simulate(
        composed, composed.initial_state({"unicycle": pose, "hpf": [eta0]}), (0, 30), 0
    )
    fused = simulate(continuous_seeker(params), [*pose, eta0], (0, 30), 0)
    np.testing.assert_array_equal(blocks.t, fused.t)
    np.testing.assert_array_equal(blocks.x[:, :4], fused.x)
    np.testing.assert_array_equal(blocks.x[:, 4:], 0.0)  # no subsystem jumped


def test_a_bare_generator_on_several_workers_is_refused_member_streams_agree():
    """Regression: ``zoh_seeker(params, rng=default_rng(7))`` gave results 0.018 m apart on
    1 and 2 workers without a word. Member streams give the same bits on any split."""
    from hybrid import MemberStreams

    noisy = dataclasses.replace(OSCILLATING, noise_std=0.01)
    xc0 = zoh_controller_state(POSES, noisy)
    bare = zoh_seeker(noisy, rng=np.random.default_rng(7))
    with pytest.raises(ValueError, match=r"`workers` = 2 with a model drawing from a numpy"):
        simulate_ensemble(bare, POSES, xc0, n_samples=40, workers=2)
    simulate_ensemble(bare, POSES, xc0, n_samples=40, workers=1)  # one stream: deterministic
    finals = []
    for workers in (1, 2):
        streams = MemberStreams(7)
        loop = zoh_seeker(noisy, rng=streams)
        run = simulate_ensemble(loop, POSES, xc0, n_samples=40, workers=workers, streams=streams)
        finals.append(run.plant_final)
    np.testing.assert_array_equal(finals[0], finals[1])
