"""Fig. 6-1, the whole system at 40 Hz: no robot touches the obstacle or another robot."""

import pytest

from analysis.formation import formation_metrics, formation_preset, run_formation

ROBOT_RADIUS = 0.155
SEEDS = (1, 2, 3)


def _check_no_contact(preset):
    run = run_formation(preset)
    m = formation_metrics(run)
    assert not run.stopped and run.end_time == pytest.approx(preset.t_final)
    assert m.collisions == ()
    assert m.min_inter_robot_distance > 2 * ROBOT_RADIUS
    clearances = [m.leader_min_obstacle_clearance, *(f.min_obstacle_clearance for f in m.followers)]
    assert min(clearances) > 0.0
    return m


@pytest.mark.parametrize("seed", SEEDS)
def test_fig6_1_first_20_s_no_contact(seed):
    # the first 20 s: the leader enters the HAF's kappa = 3 m disc about the obstacle
    m = _check_no_contact(formation_preset("fig6-1").replace(seed=seed, t_final=20.0))
    assert m.leader_min_obstacle_clearance < 3.0 - 0.5 - ROBOT_RADIUS


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
def test_fig6_1_full_horizon_no_contact_and_the_leader_arrives(seed):
    m = _check_no_contact(formation_preset("fig6-1").replace(seed=seed))
    assert m.leader_time_to_source == pytest.approx(105.15, abs=0.05)  # noise acts on LiDARs only


def test_progress_adds_up_to_the_horizon_also_when_a_run_stops_early():
    # the progress bar's total is runs x t_final (the scenario's workload)
    done = []
    run_formation(formation_preset("fig6-1").replace(t_final=2.5), progress=done.append)
    assert sum(done) == pytest.approx(2.5)
    # a follower started inside the obstacle stops the run at once
    stopped = formation_preset("fig6-1").replace(
        t_final=2.0, follower_starts=((3.0, 3.2, 0.0), (7.4142, 6.0, 0.0))
    )
    done.clear()
    run = run_formation(stopped, progress=done.append)
    assert run.stopped and run.end_time == 0.0 and len(run.t) == 1
    assert sum(done) == pytest.approx(2.0)
