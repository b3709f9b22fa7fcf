"""The thesis's claims of Chapters 4 and 5 under the default reading profile (``calibrated``).

Each claim is checked over several seeds with the thesis's count as a band
(docs/thesis-mapping.md, "Reading profiles"); the quick version of each runs in
the default suite on a short horizon where the claim is decided early, the
full one is marked slow. Claims the default profile does not reproduce are
strict expected failures with the reason, so a change that reproduces them
is noticed.
"""

import dataclasses

import pytest

from analysis.avoidance import avoidance_metrics, failed, run_avoidance
from analysis.formation import formation_metrics, run_formation
from analysis.scenarios import SCENARIOS, RunOptions, shipped_reading
from analysis.scenarios.avoidance import preset_for as avoidance_preset
from analysis.scenarios.avoidance import with_reading
from analysis.scenarios.formation import preset_for as formation_preset

CALIBRATED = shipped_reading("calibrated")


def _avoidance(name, reading=CALIBRATED, **options):
    options = with_reading(name, RunOptions(reading=reading, **options))
    preset = avoidance_preset(name, options)
    runs = run_avoidance(preset, sensing=options.sensing, tracking=options.tracking)
    return preset, [avoidance_metrics(preset, t, poses, q) for t, poses, q in runs.runs]


def _formation(name, seed, t_final=None, reading=CALIBRATED):
    preset = formation_preset(name, RunOptions(reading=reading, seed=seed, t_final=t_final))
    return formation_metrics(run_formation(preset))


def _passes_in_formation(m):
    """Both followers past the obstacle, tracking, formation kept (ISE far below a lost one's)."""
    return (
        not m.collisions
        and all(f.outcome in ("reached", "timeout") for f in m.followers)
        and all(f.ise < 80.0 for f in m.followers)
        and all(
            f.min_obstacle_clearance is None or f.min_obstacle_clearance > 0 for f in m.followers
        )
    )


# ----------------------------------------------------------------- Chapter 5 and 6


def test_fig6_1_both_followers_pass_the_obstacle_and_keep_the_formation():
    m = _formation("fig6-1", 2020)
    assert _passes_in_formation(m), m
    assert m.robot_outcomes == ("reached", "reached", "reached")
    assert m.leader_time_to_source == pytest.approx(105.15, abs=0.5)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fig6_1_passes_over_seeds(seed):
    assert _passes_in_formation(_formation("fig6-1", seed))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["fig5-8", "figC-6"])
@pytest.mark.parametrize("seed", [2020, 1])
def test_table_5_1_and_c_3_triangles_pass_behind_the_oscillating_leader(name, seed):
    assert _passes_in_formation(_formation(name, seed))


def test_fig5_7a_a_follower_crashes_with_k_obs_too_low_at_seed_2020():
    m = _formation("fig5-7a", 2020, t_final=80.0)
    assert "crashed" in m.robot_outcomes[1:], m.robot_outcomes


@pytest.mark.slow
def test_fig5_7a_crashes_in_at_least_one_of_three_seeds():
    """The thesis shows one run; here the crash is marginal (body gap -0.001 m at seed 2020)
    and seed-dependent: 1 of seeds 2020, 1, 2 in 80 s (docs/avoidance.md)."""
    crashed = ["crashed" in _formation("fig5-7a", s).robot_outcomes[1:] for s in (2020, 1, 2)]
    assert sum(crashed) >= 1, crashed


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="with z_obs,safe = 0.1 m (what 6-1 needs) k_obs = 3 and 5 turn follower 2 clear of "
    "the obstacle without taking follower 1 for the leader; at 8 and 12 it mistakes once and "
    "then runs into the leader; the thesis prints neither figure's k_obs",
)
def test_fig5_7b_a_follower_takes_the_other_for_the_leader():
    m = _formation("fig5-7b", 2020)
    assert any(f.leader_mistaken_events > 0 for f in m.followers)


# ----------------------------------------------------------------- Chapter 4


def test_fig4_13_switches_rapidly_between_1_and_2_and_fig4_15_does_not():
    _, (haf13,) = _avoidance("fig4-13", t_final=40.0)
    _, (haf15,) = _avoidance("fig4-15", t_final=40.0)
    assert haf13.cross_switches >= 20  # "rapid switching between q = 1 and q = 2" (Fig. 4-13b)
    assert haf15.cross_switches < haf13.cross_switches / 10  # "fewer switches" (Fig. 4-15b)
    assert haf13.min_clearance > 0 and haf15.min_clearance > 0


@pytest.mark.slow
@pytest.mark.parametrize("seed", [2020, 1, 2])
def test_haf_avoids_reaches_and_switches_as_the_figures_say_over_seeds(seed):
    _, (haf13,) = _avoidance("fig4-13", seed=seed)
    _, (haf15,) = _avoidance("fig4-15", seed=seed)
    for m in (haf13, haf15):
        assert m.outcome.value == "reached" and m.min_clearance > 0
    assert haf13.cross_switches >= 20 and haf15.cross_switches < haf13.cross_switches / 10


@pytest.mark.slow
@pytest.mark.parametrize("seed", [2020, 1, 2])
def test_figB_5_no_haf_run_crashes(seed):
    preset, metrics = _avoidance("figB-5", seed=seed, runs=10)
    assert sum(failed(preset, m) for m in metrics) == 0


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="at the sensor (sensor_fraction 1) the APF escapes line M; the readings that trap "
    "it (sensor_fraction 0.2-0.4) lose Fig. 6-1's follower (docs/thesis-mapping.md)",
)
def test_figB_3_apf_is_trapped_on_line_m_about_4_of_10():
    total = 0
    for seed in (2020, 1, 2):
        preset, metrics = _avoidance("figB-3", seed=seed)
        total += sum(failed(preset, m) for m in metrics)
    assert 6 <= total <= 18, total


@pytest.mark.slow
def test_figB_3_under_the_reading_between_centre_and_sensor():
    """The reading that does reproduce B-3: the barrier at r_c + 0.3 (r_s - r_c).

    Measured 3, 5 and 7 of 10 at seeds 2020, 1, 2 (at 0.2: 4, 9, 8): the thesis's 4 of 10
    as a band of 2-6 of 10 on average over the 3 x 10 runs.
    """
    reading = dataclasses.replace(CALIBRATED, name="beta-0.3", sensor_fraction=0.3)
    total = 0
    for seed in (2020, 1, 2):
        preset, metrics = _avoidance("figB-3", reading=reading, seed=seed)
        total += sum(failed(preset, m) for m in metrics)
    assert 6 <= total <= 18, total


# ----------------------------------------------------------------- every preset, printed


PRINTED = shipped_reading("printed")


@pytest.mark.parametrize(
    "name", [n for n in SCENARIOS if n != "bouncing-ball" and not n.startswith("pointmass")]
)
def test_the_printed_profile_runs_every_preset(name):
    options = RunOptions(reading=PRINTED, runs=1, t_final=1.0)
    scenario = SCENARIOS[name]
    scenario.check(options)
    result = scenario.run(options, None)
    assert result.reading == PRINTED
    assert len(result.runs) == 1


def test_fig6_1s_leader_toggles_between_1_and_2_as_fig4_13b_shows():
    result = SCENARIOS["fig6-1"].run(RunOptions(t_final=30.0), None)
    (record,) = result.runs
    assert record["perimeter_switches"] == 1 and record["cross_switches"] >= 20
    assert "1<->2" in result.table and result.reading == CALIBRATED
