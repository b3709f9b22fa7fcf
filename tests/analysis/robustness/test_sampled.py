"""The sampling search on a linear loop with a known worst case, and its certificates."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from analysis.robustness import ScheduledNoise, falsify
from tests.analysis.robustness.linear import half_plane, loop, worst_case

SAMPLES = 12


def test_the_search_finds_the_analytic_bang_bang_worst_case():
    bound = 0.3
    expected, noise = worst_case(SAMPLES, bound)
    acting = noise != 0  # the last value acts on x2 only through A: not at all at the end
    assert set(np.sign(noise[acting])) == {-1.0, 1.0}  # bang-bang, both signs
    result = falsify(loop(SAMPLES), half_plane(), bound, budget=6000, population=60, seed=3)
    assert result.robustness == pytest.approx(expected, abs=1e-6)
    np.testing.assert_allclose(result.noise[:SAMPLES, 0][acting], noise[acting], atol=1e-12)
    assert result.violated == (expected < 0)


def test_the_certificate_replays_to_its_reported_robustness():
    model, req = loop(SAMPLES), half_plane()
    result = falsify(model, req, 0.3, budget=400, population=40, seed=1)
    again, _, _ = model.replay(req, 0.3, result.noise[:, 0] / 0.3)
    assert again == pytest.approx(result.robustness, abs=1e-9)
    assert result.method == "cross-entropy" and result.evaluations == 400


@settings(max_examples=15, deadline=None)
@given(arrays(float, (3, SAMPLES + 1), elements=st.floats(-1.0, 1.0)))
def test_the_batch_scores_equal_the_replays_under_simulate(schedules):
    """The bug class "the optimiser's value is not the system's": every candidate's
    lock-step score equals its own replay by simulate."""
    model, req = loop(SAMPLES), half_plane()
    scores = model.scores(req, 0.25, schedules)
    replays = [model.replay(req, 0.25, s)[0] for s in schedules]
    np.testing.assert_allclose(scores, replays, rtol=0, atol=1e-9)


def test_the_same_seed_gives_the_same_worst_noise():
    runs = [falsify(loop(6), half_plane(), 0.2, budget=200, population=20, seed=5) for _ in "ab"]
    np.testing.assert_array_equal(runs[0].noise, runs[1].noise)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"bound": -0.1}, r"`bound` must be finite and >= 0, got -0.1"),
        ({"bound": float("nan")}, r"`bound` must be finite and >= 0, got nan"),
        ({"budget": 0}, r"`budget` must be an integer >= 1, got 0"),
        ({"budget": 10, "population": 20}, r"`budget` 10 is less than one generation of 20"),
        ({"seed": -1}, r"`seed` must be an integer >= 0, got -1"),
        ({"restarts": 0}, r"`restarts` must be an integer >= 1, got 0"),
    ],
)
def test_bad_input_is_refused_before_any_work(kwargs, match, monkeypatch):
    model = loop(4)
    monkeypatch.setattr(type(model), "scores", lambda *a, **k: pytest.fail("ran"))
    arguments = {"bound": 0.1, **kwargs}
    with pytest.raises(ValueError, match=match):
        falsify(model, half_plane(), arguments.pop("bound"), **arguments)


def test_an_unknown_model_is_refused():
    with pytest.raises(ValueError, match="`model` must be a SampledLoop or a PointMassLoop"):
        falsify(object(), half_plane(), 0.1)


def test_scheduled_noise_holds_each_value_and_is_bounded():
    noise = ScheduledNoise([[0.5, -1.0, 0.25]], hold=2).select([0])
    drawn = []
    for k in range(6):
        noise.at(k)
        drawn.append(noise.normal(0.0, 0.2))
    np.testing.assert_allclose(drawn, [0.1, 0.1, -0.2, -0.2, 0.05, 0.05])
    with pytest.raises(ValueError, match=r"`values` must lie in \[-1, 1\]"):
        ScheduledNoise([[1.5]])
    with pytest.raises(ValueError, match=r"`hold` must be an integer >= 1, got 0"):
        ScheduledNoise([[0.0]], hold=0)
