"""Wilson intervals, outcome fractions, and line M on the point masses."""

import math

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st

from analysis.studies import (
    LocalExecutor,
    StudyConfig,
    get_basin_model,
    line_m_estimate,
    outcome_fractions,
    run_study,
    wilson_interval,
)


def test_wilson_interval_matches_hand_evaluated_values():
    # Wilson (1927) / Agresti & Coull (1998): 95 % limits of 0/10, 5/10 and 9/10
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.27753), abs=5e-6)
    assert wilson_interval(5, 10) == pytest.approx((0.23659, 0.76341), abs=5e-6)
    assert wilson_interval(9, 10) == pytest.approx((0.59585, 0.98212), abs=5e-6)


@given(st.integers(1, 500).flatmap(lambda n: st.tuples(st.integers(0, n), st.just(n))))
def test_wilson_interval_holds_the_fraction_and_mirrors(case):
    k, n = case
    low, high = wilson_interval(k, n)
    assert 0.0 <= low <= k / n <= high <= 1.0
    mirror = wilson_interval(n - k, n)
    assert (1 - mirror[1], 1 - mirror[0]) == pytest.approx((low, high), abs=1e-12)


def test_wilson_interval_refuses_impossible_counts():
    with pytest.raises(ValueError, match="successes must be in"):
        wilson_interval(11, 10)


def test_outcome_fractions_count_every_class_per_group():
    table = pd.DataFrame(
        {"point": [0, 0, 1, 1, 1], "outcome": ["reached", "stuck", *["crashed"] * 3]}
    )
    fractions = outcome_fractions(table)
    assert fractions.groupby("point")["fraction"].sum().tolist() == [1.0, 1.0]
    one = fractions[(fractions["point"] == 1) & (fractions["outcome"] == "crashed")].iloc[0]
    assert (one["count"], one["n"], one["low"]) == (3, 3, pytest.approx(0.43850, abs=5e-6))


def test_line_m_coordinates_on_a_rotated_layout():
    # source (1, 1), obstacle (1, 3): M points up from (1, 3); (0, 5) is 1 m to its left
    table = pd.DataFrame({"point": 0, "x0": [1.0, 0.0, 3.0], "y0": [6.0, 5.0, 4.0],
                          "outcome": ["stuck", "stuck", "reached"]})  # fmt: skip
    estimate = line_m_estimate(table, (1.0, 1.0), (1.0, 3.0)).iloc[0]
    assert (estimate["n"], estimate["failures"]) == (3, 2)
    assert estimate["offset"] == pytest.approx(0.5) and estimate["width"] == pytest.approx(1.0)
    assert estimate["angle_error"] == pytest.approx(math.atan2(0.5, 2.5))
    assert estimate["far"] == 1


def test_point_mass_apf_fails_on_line_m_only_and_the_haf_nowhere(tmp_path):
    """Poveda et al.: the APF's failure set is line M (the starts on it stay on it, at the
    saddle); none of the HAF's starts fail. A 3 x 3 grid about (6, 6) has three starts on M."""
    apf = StudyConfig("pointmass-apf", region=(5.0, 7.0, 5.0, 7.0), grid=(3, 3), t_final=10.0,
                      chunk_size=5)  # fmt: skip
    table = run_study(apf, tmp_path / "apf", executor=LocalExecutor(2))
    model = get_basin_model("pointmass-apf")
    on_m = np.isclose(table["x0"], table["y0"])
    assert set(table.loc[on_m, "outcome"]) == {"stuck"}
    assert set(table.loc[~on_m, "outcome"]) == {"reached"}
    estimate = line_m_estimate(table, model.source, model.obstacle.center).iloc[0]
    assert estimate["failures"] == 3 and estimate["far"] == 0
    assert abs(estimate["offset"]) < 1e-12 and estimate["width"] < 1e-12
    assert table.loc[on_m, "final_distance"].tolist() == pytest.approx(
        [3 * math.sqrt(2) + 1.731] * 3, abs=2e-3
    )  # the saddle, on M 1.731 m from the centre
    haf = StudyConfig("pointmass-haf", region=(6.0, 6.0, 5.0, 7.0), grid=(1, 3), t_final=10.0)
    table = run_study(haf, tmp_path / "haf")
    assert set(table["outcome"]) == {"reached"}
    assert (table["mode_switches"] >= 1).all() and (table["min_clearance"] > 0).all()
