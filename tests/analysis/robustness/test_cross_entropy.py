"""The cross-entropy search: corners of the box found exactly, draws from the seed only."""

import numpy as np
import pytest

from analysis.robustness import CrossEntropy


def _minimise(search, objective, generations):
    for _ in range(generations):
        search.tell(objective(search.ask()))
    return search


def test_a_linear_objective_is_minimised_at_its_corner_exactly(rng):
    weights = rng.normal(size=12)
    search = _minimise(CrossEntropy(12, 60, rng), lambda x: x @ weights, 80)
    np.testing.assert_array_equal(search.best, -np.sign(weights))
    assert search.best_value == pytest.approx(-np.abs(weights).sum(), abs=1e-12)


def test_an_interior_minimum_is_approached():
    target = np.array([0.3, -0.2, 0.0])
    search = CrossEntropy(3, 50, np.random.default_rng(1), sigma_min=0.0)
    _minimise(search, lambda x: ((x - target) ** 2).sum(axis=1), 60)
    np.testing.assert_allclose(search.best, target, atol=1e-3)


def test_the_same_seed_gives_the_same_search():
    runs = [
        _minimise(CrossEntropy(5, 20, np.random.default_rng(7)), lambda x: x.sum(axis=1), 5).best
        for _ in range(2)
    ]
    np.testing.assert_array_equal(*runs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dimension": 0}, r"`dimension` must be an integer >= 1, got 0"),
        ({"population": 1}, r"`population` must be an integer >= 2, got 1"),
        ({"elite": 1.0}, r"`elite` must be in \(0, 1\), got 1.0"),
        ({"smoothing": 0.0}, r"`smoothing` must be in \(0, 1\], got 0.0"),
        ({"sigma0": -1.0}, r"`sigma0` must be > 0, got -1.0"),
        ({"mean0": [2.0, 0.0]}, r"`mean0` must have shape \(2,\) and lie in \[-1, 1\]"),
    ],
)
def test_bad_settings_name_the_parameter(kwargs, match):
    arguments = {"dimension": 2, "population": 10, **kwargs}
    with pytest.raises(ValueError, match=match):
        CrossEntropy(arguments.pop("dimension"), arguments.pop("population"),
                     np.random.default_rng(0), **arguments)  # fmt: skip


def test_tell_needs_a_generation_and_its_scores():
    search = CrossEntropy(2, 4, np.random.default_rng(0))
    with pytest.raises(RuntimeError, match="call ask"):
        search.tell(np.zeros(4))
    search.ask()
    with pytest.raises(ValueError, match=r"`scores` must have shape \(4,\)"):
        search.tell(np.zeros(3))
