"""The region automaton, and the group at 40 Hz and in continuous time (Chapter 5)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import fsolve

from hybrid import simulate, simulate_ensemble
from models.formation import (
    SNAKE,
    TRIANGLE,
    FollowerParameters,
    FormationGroup,
    Region,
    exit_width,
    range_bearing,
    region_automaton,
    region_of,
    relative_position,
    straight_line_leader,
)
from models.sensing import Lidar, Sensing
from tests.ulps import nudged

TABLE_C1 = FollowerParameters(psi_range=7 / 36 * math.pi)  # triangle, no obstacle
TABLE_C2 = FollowerParameters(z_range=0.5, psi_range=7 / 36 * math.pi)  # snake
STARTS = {  # followers displaced from their slots behind a leader at (0, 0) facing +x
    "triangle": [[-1.2, -0.8, 0.2], [-0.8, 1.3, -0.2]],
    "snake": [[-1.0, 0.3, 0.1], [-2.6, -0.3, 0.0]],
}
CASES = [(TRIANGLE, TABLE_C1), (SNAKE, TABLE_C2)]


def _obstacle_coordinates(x, obstacle):
    """Surface distance and front coordinate of ``obstacle`` from the pose ``x[3:6]``."""
    px, py, theta = x[3:6]
    dx, dy = obstacle[0] - px, obstacle[1] - py
    return math.hypot(dx, dy) - obstacle[2], math.cos(theta) * dx + math.sin(theta) * dy


def _boundary(source, target, z_obs, x_obs, p):
    """The quantity that is zero on the boundary crossed from ``source`` to ``target``:
    entering on Eq. (5-2.7)'s boundary, leaving outward or across the side ``h`` beyond."""
    h, safe, far = exit_width(p), p.z_obs_safe, p.z_obs_range
    return {
        ("FREE", "TF"): z_obs - far,
        ("FREE", "TB"): z_obs - far,
        ("TF", "FREE"): z_obs - far - h,
        ("TB", "FREE"): z_obs - far - h,
        ("TF", "SF"): z_obs - safe,
        ("TB", "SB"): z_obs - safe,
        ("SF", "TF"): z_obs - safe - h,
        ("SB", "TB"): z_obs - safe - h,
        ("TF", "TB"): x_obs + h,
        ("SF", "SB"): x_obs + h,
        ("TB", "TF"): x_obs - h,
        ("SB", "SF"): x_obs - h,
    }[source, target]


def _check_switches(auto, arc, obstacle, p, *, sides):
    names = auto.mode_names
    q = arc.x[:, -1].round().astype(int)
    for k in arc.jump_indices:
        source, target = names[q[k]], names[q[k + 1]]
        z_obs, x_obs = _obstacle_coordinates(arc.x[k], obstacle)
        assert abs(_boundary(source, target, z_obs, x_obs, p)) < 1e-7, (source, target)
        if sides:  # just before the switch the thesis's region is the source, just after the target
            t, j = arc.t[k], arc.j[k]
            before = arc.interpolate(t - 1e-4, j=j)
            after = arc.interpolate(t + 1e-4, j=j + 1)
            for state, mode in ((before, source), (after, target)):
                z, _ = _obstacle_coordinates(state, obstacle)
                psi = float(range_bearing(relative_position(state[3:6], obstacle[:2]))[1])
                assert Region(int(region_of(z, psi, p))).name == mode


def test_region_automaton_switches_exactly_on_the_boundaries_of_eq_5_2_7():
    # a follower behind a leader on the x axis passes an obstacle on its right:
    # FREE -> TF (z_obs = z_obs_range) -> TB (psi_obs = -pi/2) -> FREE (z_obs_range again)
    p = FollowerParameters()
    obstacle = np.array([1.0, -1.2, 0.5])
    leader = straight_line_leader((0.0, 0.0, 0.0), 0.1)
    auto = region_automaton(p, leader, z_d=1.25, psi_d=0.0, obstacles=[obstacle])
    x0 = auto.initial_state("FREE", [0.0, 0.0, 0.0, -1.25, 0.0, 0.0])
    arc = simulate(auto.system, x0, (0, 40), 20, priority="flow")
    assert auto.mode_sequence(arc) == ("FREE", "TF", "TB", "FREE")
    _check_switches(auto, arc, obstacle, p, sides=True)


def test_region_automaton_enters_and_leaves_the_safe_region_on_its_boundaries():
    # too weak an avoidance gain (Fig. 5-7a): the follower reaches z_obs_safe, backs out
    # of SF at z_obs_safe + hysteresis, and approaches again
    p = FollowerParameters(k_obs=0.05, hysteresis=0.05)
    obstacle = np.array([0.6, -0.05, 0.3])
    leader = straight_line_leader((0.0, 0.0, 0.0), 0.1)
    auto = region_automaton(p, leader, z_d=1.25, psi_d=0.0, obstacles=[obstacle])
    x0 = auto.initial_state("FREE", [0.0, 0.0, 0.0, -1.25, 0.0, 0.0])
    arc = simulate(auto.system, x0, (0, 60), 8, priority="flow")
    assert auto.mode_sequence(arc)[:4] == ("FREE", "TF", "SF", "TF")
    _check_switches(auto, arc, obstacle, p, sides=False)
    # while in SF the follower moves away from the obstacle (it reverses)
    q = arc.x[:, -1].round().astype(int)
    in_sf = np.flatnonzero(q == Region.SF)
    z = [_obstacle_coordinates(x, obstacle)[0] for x in arc.x[in_sf]]
    assert np.all(np.diff(z)[np.diff(in_sf) == 1] >= -1e-9)


def _tracked(group, x, t):
    poses = group.robot_poses(x[: group.n_leader + 6], t)
    out = []
    for i in (1, 2):
        target = poses[group.shape.targets[i - 1]]
        out.append(range_bearing(relative_position(poses[i], target[:2])))
    return np.array(out, dtype=float)


def _equilibrium(p, z_d, psi_d, u):
    """``(z*, psi*)`` behind a target driving straight at ``u``: the steady state of Eq.
    (5-2.3) under (5-2.5) with equal headings: ``k_z B_z' + v_L tanh(v_L B_z'/delta_z) =
    u cos psi`` and ``k_psi B_psi' + (v_L/z) tanh(v_L B_psi'/(z delta_psi)) = -(u/z) sin psi``."""
    law = p.tracking(z_d, psi_d)
    vl = p.v_leader

    def residual(zp):
        z, psi = zp
        gz, gp = law.barrier_z.gradient(z), law.barrier_psi.gradient(psi)
        return [
            p.k_z * gz + vl * np.tanh(vl * gz / p.delta_z) - u * np.cos(psi),
            p.k_psi * gp + vl / z * np.tanh(vl * gp / (z * p.delta_psi)) + u * np.sin(psi) / z,
        ]

    return fsolve(residual, [z_d, psi_d], xtol=1e-13)


@pytest.mark.parametrize(("shape", "p"), CASES, ids=["triangle", "snake"])
def test_followers_of_a_leader_at_rest_converge_to_z_d_psi_d(shape, p):
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), 0.0), shape, p)
    x0 = group.continuous_initial_state(STARTS[shape.name])
    arc = simulate(group.continuous(), x0, (0, 100), 10, priority="flow")
    final = _tracked(group, arc.x[-1], 100.0)
    # within 1e-3 m and 1e-3 rad of (z_d, psi_d) after 100 s
    np.testing.assert_allclose(final[:, 0], shape.z_d, atol=1e-3)
    np.testing.assert_allclose(final[:, 1], shape.bearings, atol=1e-3)


@pytest.mark.parametrize(("shape", "p"), CASES, ids=["triangle", "snake"])
def test_followers_of_a_leader_on_a_straight_line_converge(shape, p):
    # at the leader's full speed bound (0.1 m/s) the law (5-2.5) holds the followers at an
    # offset equilibrium (z*, psi*), z* - z_d within Appendix C's ultimate bound
    speed = p.v_leader
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), speed), shape, p)
    x0 = group.continuous_initial_state(STARTS[shape.name])
    arc = simulate(group.continuous(), x0, (0, 150), 10, priority="flow")
    final = _tracked(group, arc.x[-1], 150.0)
    for i, psi_d in enumerate(shape.bearings):
        z_star, psi_star = _equilibrium(p, shape.z_d, psi_d, speed)
        # within 1e-3 m and 1e-3 rad of (z*, psi*) after 150 s
        assert final[i, 0] == pytest.approx(z_star, abs=1e-3)
        assert final[i, 1] == pytest.approx(psi_star, abs=1e-3)
        kappa = 0.2785
        bound = p.z_range**2 / (2 * p.beta_z) * math.sqrt(kappa * p.delta_z / p.k_z)
        assert 0 < z_star - shape.z_d <= bound


@pytest.mark.parametrize(("shape", "p"), CASES, ids=["triangle", "snake"])
def test_40_hz_group_on_perfect_sensing_agrees_with_the_continuous_model(shape, p):
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), 0.1), shape, p)
    xp0, xc0 = group.zoh_initial_state(STARTS[shape.name])
    run = simulate_ensemble(group.zoh(), xp0[None], xc0[None], n_samples=2400)
    x0 = group.continuous_initial_state(STARTS[shape.name])
    arc = simulate(group.continuous(), x0, (0, 60), 10, priority="flow")
    # 10 Hz scans held for 0.1 s move the 60 s end state by less than 5 mm
    np.testing.assert_allclose(run.plant_final[0], arc.x[-1][:9], atol=5e-3)
    assert str(run.termination_cause[0].name) == "T_REACHED_END_OF_TSPAN"


def test_a_batch_of_groups_is_each_group_alone():
    group = FormationGroup(
        straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE, obstacles=[[3.0, -1.2, 0.5]]
    )
    starts = np.array(
        [STARTS["triangle"], [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0]], [[-2, -1.0, 0.5], [-1, 2, 0]]]
    )
    xp0, xc0 = group.zoh_initial_state(starts)
    system = group.zoh()
    batch = simulate_ensemble(system, xp0, xc0, n_samples=400)
    for b in range(3):
        alone = simulate_ensemble(system, xp0[b : b + 1], xc0[b : b + 1], n_samples=400)
        np.testing.assert_allclose(batch.plant_final[b], alone.plant_final[0], atol=1e-12)
        np.testing.assert_allclose(batch.controller_final[b], alone.controller_final[0], atol=1e-12)


def test_lidar_scans_are_held_between_scans():
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE)
    xp0, xc0 = group.zoh_initial_state(STARTS["triangle"])
    system = group.zoh(Sensing(model="perfect"))  # the A2's 10 Hz: a scan every 4th sample
    xc, xp = xc0, xp0
    held = []
    for k in range(8):
        xc, u = system.controller(xc, xp, 0.025 * k, k)
        xp = system.advance(xp, u, 0.025 * k, 0.025)
        held.append(xc[system.controller_names.index("f1.z")])
    assert held[0] == held[1] == held[2] == held[3] != held[4] == held[7]
    with pytest.raises(ValueError, match="whole number of controller periods"):
        group.zoh(Sensing(lidar=Lidar(rate=7.0), model="perfect"))


def test_the_thesis_start_on_ray_cast_lidar_sees_the_leader_where_it_is():
    # Appendix D: leader at (6, 6), followers at (6, 7.4142) and (7.4142, 6), all facing the
    # source; the obstacle of radius 0.5 at (3, 3). Ray casting and circle extraction
    # (Eq. 4-2.4) find both robots and the obstacle; the extraction's bias is a few cm.
    theta = -3 * math.pi / 4
    group = FormationGroup(
        straight_line_leader((6.0, 6.0, theta), 0.1), TRIANGLE, obstacles=[[3.0, 3.0, 0.5]]
    )
    poses = group.robot_poses([6.0, 6.0, theta, 6.0, 7.4142, theta, 7.4142, 6.0, theta], 0.0)
    for view, psi_d in zip(group.observe(poses, Sensing(model="raycast")), TRIANGLE.bearings):
        assert not bool(view.mistaken)
        assert float(view.z) == pytest.approx(math.sqrt(2), abs=0.05)
        assert float(view.psi) == pytest.approx(psi_d, abs=0.05)
        assert float(view.target_error) < 0.05
        assert float(view.z_col) == pytest.approx(2.0, abs=0.05)
        assert float(view.z_obs) == pytest.approx(math.hypot(3, 4.4142) - 0.5, abs=0.1)
    xp0, xc0 = group.zoh_initial_state(poses[1:, :])
    run = simulate_ensemble(group.zoh(Sensing(model="raycast")), xp0[None], xc0[None], n_samples=40)
    assert str(run.termination_cause[0].name) == "T_REACHED_END_OF_TSPAN"


def test_the_group_stops_when_a_follower_touches_an_obstacle():
    # a leader at rest, a follower parked against an obstacle: alive < 0 at once
    group = FormationGroup(
        straight_line_leader((0.0, 0.0, 0.0), 0.0), TRIANGLE, obstacles=[[-1.2, -1.0, 0.1]]
    )
    xp0, xc0 = group.zoh_initial_state(STARTS["triangle"])
    # the follower's centre 0.2 m from the obstacle's: 0.2 - 0.1 - 0.155 = -0.055
    assert group.contact_clearance(group.robot_poses(xp0, 0.0)) == pytest.approx(-0.055)
    run = simulate_ensemble(group.zoh(), xp0[None], xc0[None], n_samples=10)
    assert run.end_time[0] == 0.0


def test_a_source_seeking_leader_plugs_in_as_a_sampled_data_system():
    # the Chapter 3 oscillating-sensor seeker (Fig. C-2's leader) leads the triangle from
    # the Appendix D start; the ensemble engine and simulate (the hybrid form) agree
    from models.seeker import zoh_controller_state, zoh_seeker
    from models.source_seeking import SourceSeekingParameters

    p = SourceSeekingParameters(
        sensor="oscillating", omega=20, h=1, c=80, alpha=1.8, R=0.1, b=0.0, V_c=0.1
    )
    theta = -3 * math.pi / 4
    start = np.array([6.0, 6.0, theta])
    group = FormationGroup(zoh_seeker(p), TRIANGLE)
    poses = [[6.0, 6 + math.sqrt(2), theta], [6 + math.sqrt(2), 6.0, theta]]
    xp0, xc0 = group.zoh_initial_state(poses, start, zoh_controller_state(start, p))
    system = group.zoh()
    assert system.input_names == ("v", "Omega", "f1.v", "f1.omega", "f2.v", "f2.omega")
    run = simulate_ensemble(system, xp0[None], xc0[None], n_samples=80)
    x0 = np.concatenate([xp0, xc0, np.zeros(system.n_input), [system.period]])
    arc = simulate(system.hybrid_system(), x0, (0, 2.0), 100)
    np.testing.assert_allclose(arc.x[-1][: system.n_plant], run.plant_final[0], atol=1e-9)
    assert np.hypot(*run.plant_final[0, :2]) < np.hypot(6.0, 6.0)  # the leader heads in
    held = dict(zip(system.controller_names, run.controller_final[0], strict=True))
    assert held["f1.mistaken"] == held["f2.mistaken"] == 0.0


def test_lidar_noise_from_member_streams_depends_only_on_the_member():
    from hybrid import MemberStreams

    group = FormationGroup(
        straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE, obstacles=[[3.0, -1.2, 0.5]]
    )
    starts = np.array([STARTS["triangle"], [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0]]] * 2)
    xp0, xc0 = group.zoh_initial_state(starts)
    sensing = Sensing(model="raycast")

    def run(members):
        streams = MemberStreams(2020)
        system = group.zoh(sensing, rng=streams)
        return simulate_ensemble(
            system, xp0[members], xc0[members], n_samples=20, streams=streams
        ).plant_final

    # member i's noise is the i-th stream's, whatever the batch around it
    batch, fewer, alone = run([0, 1, 2, 3]), run([0, 1, 2]), run([0])
    np.testing.assert_array_equal(batch[:3], fewer)
    np.testing.assert_array_equal(batch[0], alone[0])
    assert not np.array_equal(batch[0], batch[2])  # same start, different noise
    noiseless = simulate_ensemble(group.zoh(sensing), xp0[:1], xc0[:1], n_samples=20)
    assert not np.array_equal(noiseless.plant_final[0], alone[0])  # the noise acts


def test_a_run_reports_when_a_follower_takes_the_other_follower_for_the_leader():
    # From this start follower 1 sees follower 2 nearer (z_d, psi_d) than the leader
    # (cost 0.57 against 1.38 in the normalised match) and tracks it: Fig. 5-7b's failure,
    # kept possible and reported sample by sample through the held view.
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE, TABLE_C1)
    xp0, xc0 = group.zoh_initial_state([[-1.5, -0.6, 0.3], [-0.7, 1.4, -0.2]])
    system = group.zoh()
    col = {name: system.controller_names.index(name) for name in ("f1.mistaken", "f2.mistaken")}
    seen = []
    simulate_ensemble(
        system,
        xp0[None],
        xc0[None],
        n_samples=200,
        observe=lambda k, t, xp, xc, members: seen.append(xc[0, list(col.values())]),
    )
    seen = np.array(seen[1:])  # the state held after each sample's controller update
    assert seen[:, 0].all()  # follower 1 tracks follower 2 throughout
    assert not seen[:, 1].any()  # follower 2 tracks the leader


def _parting_followers(x0_ulps=(0, 0), priority="flow"):
    # the followers start 0.45 m apart (both avoiding each other, Section 5-2-2) and part
    # as follower 2 makes for its side; x0_ulps nudges follower 2's start
    group = FormationGroup(straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE, TABLE_C1)
    x2, y2 = (nudged(v, k) for v, k in zip((-1.2, -0.6), x0_ulps))
    x0 = group.continuous_initial_state([[-1.0, -1.0, 0.785], [x2, y2, 0.3]])
    assert x0[-2:].tolist() == [1.0, 1.0]
    return group, simulate(group.continuous(), x0, (0, 60), 10, priority=priority)


@pytest.mark.boundary
@pytest.mark.parametrize("priority", ["flow", "jump"])
def test_collision_flags_drop_just_beyond_z_col_safe(priority):
    # both flags drop where the followers are z_col,safe apart, on the open side of it
    # (models._boundary.OPEN_SIDE beyond), and are not raised again at that instant
    group, arc = _parting_followers(priority=priority)
    assert arc.n_jumps == 2 and arc.x[-1, -2:].tolist() == [0.0, 0.0]
    for k in arc.jump_indices:
        poses = group.robot_poses(arc.x[k][:9], arc.t[k])
        gap = np.linalg.norm(poses[1, :2] - poses[2, :2])
        assert gap == pytest.approx(TABLE_C1.z_col_safe + exit_width(TABLE_C1), abs=1e-9)


@pytest.mark.boundary
@settings(max_examples=6, deadline=None)
@given(ulps=st.tuples(st.integers(-4, 4), st.integers(-4, 4)))
def test_collision_flags_drop_twice_whatever_the_last_bits(ulps):
    # a start a few ulps away gives the same switches: two drops, none raised again
    _, arc = _parting_followers(ulps)
    assert arc.n_jumps == 2 and arc.x[-1, -2:].tolist() == [0.0, 0.0]


def test_with_hysteresis_both_priorities_switch_alike():
    p = FollowerParameters(hysteresis=0.01)
    leader = straight_line_leader((0.0, 0.0, 0.0), 0.1)
    auto = region_automaton(p, leader, z_d=1.25, psi_d=0.0, obstacles=[[1.0, -1.2, 0.5]])
    x0 = auto.initial_state("FREE", [0.0, 0.0, 0.0, -1.25, 0.0, 0.0])
    arcs = [simulate(auto.system, x0, (0, 40), 20, priority=pr) for pr in ("jump", "flow")]
    assert (
        auto.mode_sequence(arcs[0])
        == auto.mode_sequence(arcs[1])
        == (
            "FREE",
            "TF",
            "TB",
            "FREE",
        )
    )
    np.testing.assert_allclose(arcs[0].jump_times, arcs[1].jump_times, atol=1e-9)
