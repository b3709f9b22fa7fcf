"""Each kind of predicate judged on values worked out by hand, and its band rule by hypothesis
against a second formulation (integer arithmetic, no division)."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from analysis.claims import (
    Compare,
    Count,
    Holds,
    MissingMetric,
    Outcome,
    PresetFailed,
    Ratio,
    Status,
    Value,
    evaluate,
    parse_ledger,
    parse_reference,
)

A = parse_reference("figA-2:summary/time_to_source")
B = parse_reference("figA-4:summary/time_to_source")
N = parse_reference("figB-3:summary/n_failed")
RUNS = parse_reference("figB-3:summary/n_runs")


def test_a_value_within_its_relative_tolerance_is_reproduced_at_the_edge_and_not_beyond():
    value = Value(A, 176.8, tolerance=0.2)  # 141.44 .. 212.16 s
    assert value.judge(lambda r: 212.16).status is Status.REPRODUCED
    assert value.judge(lambda r: 212.2).status is Status.NOT_REPRODUCED
    assert value.judge(lambda r: 141.4).status is Status.NOT_REPRODUCED
    assert Value(A, 0.152, absolute=0.05).judge(lambda r: 0.1).status is Status.NOT_REPRODUCED
    undefined = value.judge(lambda r: None)  # no run arrived
    assert undefined.status is Status.NOT_REPRODUCED and undefined.measured is None


def test_a_count_is_scaled_to_the_runs_made():
    count = Count(N, RUNS, thesis=4, of=10, band=(2, 6))
    assert count.judge({N: 3, RUNS: 10}.get).status is Status.REPRODUCED
    assert count.judge({N: 7, RUNS: 10}.get).status is Status.NOT_REPRODUCED
    assert count.judge({N: 0, RUNS: 2}.get).measured == "0 of 2"  # 0 of 10: below 2
    assert count.judge({N: 0, RUNS: 2}.get).status is Status.NOT_REPRODUCED
    assert count.judge({N: 3, RUNS: 5}.get).status is Status.REPRODUCED  # 6 of 10


def test_a_trend_an_inequality_a_ratio_a_verdict_and_an_outcome():
    faster = Compare(B, "<", A, (168.1, 176.8))
    assert faster.judge({A: 176.8, B: 168.1}.get).status is Status.REPRODUCED
    assert faster.judge({A: 176.8, B: 176.8}.get).status is Status.NOT_REPRODUCED  # strict
    assert faster.judge({A: None, B: 1.0}.get).status is Status.NOT_REPRODUCED
    higher = Ratio(A, B, (1.5, math.inf))
    assert higher.judge({A: 3.0, B: 2.0}.get).status is Status.REPRODUCED
    assert higher.judge({A: 2.9, B: 2.0}.get).status is Status.NOT_REPRODUCED
    assert higher.judge({A: 1.0, B: 0.0}.get).status is Status.NOT_REPRODUCED  # undefined
    holds = Holds(parse_reference("tableC-1:all_hold"), True)
    assert holds.judge(lambda r: True).status is Status.REPRODUCED
    with pytest.raises(TypeError, match="tableC-1:all_hold is 1, not true or false"):
        holds.judge(lambda r: 1)
    crash = Outcome(parse_reference("fig5-7a:runs/0/robot_outcomes"), "crashed")
    assert crash.judge(lambda r: ["reached", "crashed", "lost"]).status is Status.REPRODUCED
    assert crash.judge(lambda r: "reached").status is Status.NOT_REPRODUCED


def test_a_path_walks_keys_and_list_indices_and_names_what_is_missing():
    ise = parse_reference("figC-3:runs/0/followers/1/ise")
    document = {"runs": [{"followers": [{"ise": 1.0}, {"ise": 2.5}]}]}
    assert ise.read(document) == 2.5
    with pytest.raises(MissingMetric, match=r"has 2 items at runs/0/followers, not .*/3"):
        parse_reference("figC-3:runs/0/followers/3/ise").read(document)
    with pytest.raises(MissingMetric, match="figC-3's document has no summary"):
        parse_reference("figC-3:summary/max_ise").read(document)


def _ledger(predicate):
    return parse_ledger(
        {
            "claim": [
                {
                    "id": "B-9.test",
                    "chapter": "B",
                    "where": "here",
                    "quote": "words",
                    "section": "tolerances-and-bands",
                    "predicate": predicate,
                }
            ]
        }
    )


def test_a_failed_preset_fails_its_claims_and_a_missing_run_makes_them_not_checkable():
    claims = _ledger({"kind": "compare", "left": str(A), "relation": "<", "right": str(B)})

    def failed(preset):
        raise PresetFailed("figA-4 failed (RuntimeError: solver)")

    [result] = evaluate(claims, failed)
    assert result.status is Status.NOT_REPRODUCED
    assert result.reason.startswith("figA-4 failed (RuntimeError: solver); see docs/")
    claims = _ledger({"kind": "holds", "flag": "figC-3:runs/1/collisions", "thesis": True})
    [result] = evaluate(claims, lambda preset: {"runs": [{"collisions": []}]})
    assert result.status is Status.NOT_CHECKABLE and "runs/1" in result.reason
    claims = _ledger({"kind": "value", "of": "figC-3:runs/0/outcome", "thesis": 1.0, "absolute": 1})
    [result] = evaluate(claims, lambda preset: {"runs": [{"outcome": "reached"}]})
    assert result.status is Status.NOT_CHECKABLE
    assert result.reason.startswith("figC-3:runs/0/outcome is 'reached', not a number; see ")


@given(
    of=st.integers(1, 40),
    runs=st.integers(1, 40),
    data=st.data(),
)
def test_a_count_is_reproduced_exactly_when_its_scaled_value_is_in_the_band(of, runs, data):
    """Property: ``low <= n * of / runs <= high`` holds exactly when, in integers with the band
    in fifths of a run, ``5 * low * runs <= 5 * n * of <= 5 * high * runs``."""
    n = data.draw(st.integers(0, runs))
    low5 = data.draw(st.integers(0, 5 * of))
    high5 = data.draw(st.integers(low5, 5 * of))
    count = Count(N, RUNS, thesis=0, of=of, band=(low5 / 5, high5 / 5))
    expected = low5 * runs <= 5 * n * of <= high5 * runs
    assert (count.judge({N: n, RUNS: runs}.get).status is Status.REPRODUCED) == expected


@given(
    thesis=st.floats(0.01, 1e4),
    ours=st.floats(0.0, 2e4),
    tolerance=st.sampled_from([0.1, 0.2, 0.25]),
)
def test_a_value_is_reproduced_exactly_when_it_lies_in_the_closed_interval(thesis, ours, tolerance):
    """Property: the relative tolerance is the interval [thesis (1 - tol), thesis (1 + tol)]
    (away from its edges, where rounding may decide)."""
    low, high = thesis * (1 - tolerance), thesis * (1 + tolerance)
    if min(abs(ours - low), abs(ours - high)) < 1e-9 * thesis:
        return
    status = Value(A, thesis, tolerance=tolerance).judge(lambda r: ours).status
    assert (status is Status.REPRODUCED) == (low <= ours <= high)
