"""The formation presets: the thesis's tables, starts and the gain checker's reading of them."""

import math

import pytest

from analysis.formation import formation_preset, formation_presets
from analysis.gains import check, load_parameters

# preset -> the gain checker's own TOML of the table it uses (analysis/presets/gains)
TABLES = {
    "figC-1": "tableC-1",
    "figC-2": "tableC-1",
    "figC-3": "tableC-2",
    "figC-4": "tableC-2",
    "figC-6": "tableC-3",
    "figC-8": "tableC-4",
    "fig5-8": "table5-1",
    "fig6-1": "table5-1",
}


def test_every_figure_of_chapter_5_and_appendix_c_is_a_preset():
    expected = {f"figC-{i}" for i in range(1, 9)} | {"fig5-7a", "fig5-7b", "fig5-8", "fig6-1"}
    assert set(formation_presets()) == expected


@pytest.mark.parametrize("name", sorted(TABLES))
def test_the_followers_gains_are_the_tables(name):
    # the preset's followers, read back as Appendix C's parameters, equal the gain
    # checker's own transcription of the table (its leader differs for fixed sensors)
    ours, table = formation_preset(name).gain_parameters(), load_parameters(TABLES[name])
    skip = {"v_L"} if formation_preset(name).leader == "fixed" else set()
    values = {k: v for k, v in ours.values().items() if k not in skip}
    assert values == {k: v for k, v in table.values().items() if k not in skip}


def test_fixed_sensor_leader_speed_bound_is_its_saturation():
    # b = 0.5 != 0 and no bound on the filtered signal: v_L = v_max = 1 m/s, so C-1.2a fails
    p = formation_preset("figC-1").gain_parameters()
    assert p.v_L == 1.0
    assert "C-1.2a" in check(p).failing


def test_fig6_1_is_the_appendix_d_start_with_the_obstacle():
    p = formation_preset("fig6-1")
    assert p.leader_start == (6.0, 6.0, -0.75 * math.pi)
    assert [s[:2] for s in p.follower_starts] == [(6.0, 7.4142), (7.4142, 6.0)]
    assert p.obstacle == ((3.0, 3.0, 0.5),) and p.shape == "triangle"
    assert p.seeking.sensor == "oscillating" and p.source == (0.0, 0.0)


def test_the_snake_starts_in_its_slots():
    # each follower 1.25 m behind its target along the heading -3pi/4
    starts = formation_preset("figC-4").follower_starts
    ahead = (6.0, 6.0)
    for pose in starts:
        assert math.dist(pose[:2], ahead) == pytest.approx(1.25, abs=1e-4)
        assert math.atan2(ahead[1] - pose[1], ahead[0] - pose[0]) == pytest.approx(pose[2])
        ahead = pose[:2]


def test_k_obs_of_fig5_7_brackets_table_5_1():
    low, good, high = (
        formation_preset(n).followers.k_obs for n in ("fig5-7a", "fig5-8", "fig5-7b")
    )
    assert low < good == 0.6 < high


def test_an_unknown_preset_is_refused_naming_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown formation preset 'figC-9' .*; valid: .*fig6-1"):
        formation_preset("figC-9")
