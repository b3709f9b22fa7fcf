"""Shared fixtures: a seeded random generator and a headless matplotlib backend."""

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")


@pytest.fixture
def rng() -> np.random.Generator:
    """A generator with a fixed seed, so every random test is reproducible."""
    return np.random.default_rng(20201214)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
