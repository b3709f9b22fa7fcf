"""The Fig. 3-7 plots name or number every run."""

import dataclasses

import matplotlib.pyplot as plt
import pytest

from analysis.seeking import MAX_LEGEND_RUNS, plot_distances, plot_trajectories, run_preset
from models.presets import get_preset


def _runs(n):
    return run_preset(dataclasses.replace(get_preset("fig3-7"), n_runs=n, t_final=1.0))


@pytest.mark.parametrize("n", [1, 3, MAX_LEGEND_RUNS])
def test_trajectory_legend_names_every_run(n):
    ax = plot_trajectories(_runs(n))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == [*(f"run {i}" for i in range(1, n + 1)), "start", "source"]
    colours = {tuple(line.get_color()) for line in ax.get_lines()[:n]}
    assert len(colours) == n  # one colour per run


def test_more_runs_than_the_legend_names_get_a_colour_bar():
    n = MAX_LEGEND_RUNS + 2
    ax = plot_trajectories(_runs(n))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["start", "source"]
    (bar,) = [a for a in ax.figure.axes if a is not ax]
    assert bar.get_ylabel() == f"run (of {n})"


def test_distance_plot_colours_match_the_trajectory_plot():
    runs = _runs(3)
    _, (left, right) = plt.subplots(1, 2)
    plot_trajectories(runs, ax=left)
    plot_distances(runs, ax=right)
    assert [line.get_color() for line in left.get_lines()[:3]] == [
        line.get_color() for line in right.get_lines()[:3]
    ]
