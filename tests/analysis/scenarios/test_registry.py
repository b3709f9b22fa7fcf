"""The explicit registry of ``hybridkit run`` scenarios."""

import pytest

from analysis.formation import formation_presets
from analysis.scenarios import SCENARIOS, RunOptions, Scenario, natural_key
from analysis.scenarios._registry import _index
from analysis.scenarios.source_seeking import BYTES_PER_SAMPLE, check
from models.avoidance import list_avoidance_presets
from models.presets import list_presets


def test_every_chapter_3_to_5_preset_and_the_bouncing_ball_are_registered_in_natural_order():
    assert set(SCENARIOS) == {
        *list_presets(),
        *list_avoidance_presets(),
        *formation_presets(),
        "bouncing-ball",
    }
    assert list(SCENARIOS) == sorted(SCENARIOS, key=natural_key)
    assert all(SCENARIOS[name].name == name for name in SCENARIOS)


def test_the_registry_is_read_only():
    with pytest.raises(TypeError):
        SCENARIOS["mine"] = SCENARIOS["fig3-7"]


def test_a_name_listed_twice_is_an_error():
    twice = [SCENARIOS["fig3-7"], SCENARIOS["fig3-7"]]
    with pytest.raises(ValueError, match="scenario 'fig3-7' is listed twice"):
        _index(twice)


@pytest.mark.parametrize(
    ("names", "expected"),
    [
        (["figA-10", "figA-2", "figA-1"], ["figA-1", "figA-2", "figA-10"]),
        (["figA-1", "fig3-8", "fig3-7"], ["fig3-7", "fig3-8", "figA-1"]),
        (["b", "a10", "a9"], ["a9", "a10", "b"]),
    ],
)
def test_natural_key_reads_numbers_as_numbers(names, expected):
    assert sorted(names, key=natural_key) == expected


def test_workload_of_a_preset_counts_runs_samples_and_simulated_seconds():
    # fig3-7: T = 1/40 s; 3 runs of 2 s are 81 samples each and 6 simulated seconds
    workload = check("fig3-7", RunOptions(runs=3, t_final=2.0))
    assert workload.total == 6.0 and workload.unit == "s"
    assert workload.memory == 3 * 81 * BYTES_PER_SAMPLE


def test_a_scenario_is_a_value_with_a_check_and_a_run():
    scenario = SCENARIOS["bouncing-ball"]
    assert isinstance(scenario, Scenario)
    assert scenario.check(RunOptions()).total == 1.0
