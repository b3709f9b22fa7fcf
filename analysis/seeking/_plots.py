"""The thesis's three plots of a source-seeking preset (Fig. 3-7 a-c)."""

from __future__ import annotations

from typing import Any

import numpy as np

from analysis.metrics import RADIUS
from analysis.seeking._runs import SeekingRuns

__all__ = ["MAX_LEGEND_RUNS", "plot_distances", "plot_mean_trajectory", "plot_trajectories"]

#: Up to this many runs the trajectory legend names each; beyond, one "N runs" entry.
MAX_LEGEND_RUNS = 10
_MANY_RUNS = "viridis"  # colour map of more runs than the legend names


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def _source(ax: Any, source: tuple[float, float]) -> None:
    import matplotlib.patches as mpatches

    ax.plot(*source, marker="*", color="red", markersize=12, linestyle="none", label="source")
    ax.add_patch(mpatches.Circle(source, RADIUS, fill=False, color="red", linestyle=":"))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def plot_trajectories(runs: SeekingRuns, *, ax: Any = None) -> Any:
    """(a) All trajectories of the geometric centre in the plane.

    Each run has its own colour; the legend names every run up to
    :data:`MAX_LEGEND_RUNS` of them, and a colour bar numbers them beyond.

    Parameters
    ----------
    runs : SeekingRuns
        The runs of a preset (:func:`analysis.seeking.run_preset`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default None, a new figure's axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    n = len(runs.runs)
    colors = _run_colors(n)
    for i, (_, poses) in enumerate(runs.runs):
        label = f"run {i + 1}" if n <= MAX_LEGEND_RUNS else None
        ax.plot(poses[:, 0], poses[:, 1], linewidth=0.8, color=colors[i], label=label)
    if n > MAX_LEGEND_RUNS:
        import matplotlib as mpl

        scale = mpl.cm.ScalarMappable(mpl.colors.Normalize(1, n), mpl.colormaps[_MANY_RUNS])
        ax.figure.colorbar(scale, ax=ax, label=f"run (of {n})", fraction=0.05, pad=0.02)
    start = runs.runs[0][1][0]
    ax.plot(start[0], start[1], "ko", label="start")
    _source(ax, runs.source)
    ax.set_title("All trajectories")
    ax.legend(loc="best", fontsize="small", ncols=2 if n > 5 and n <= MAX_LEGEND_RUNS else 1)
    return ax


def _run_colors(n: int) -> list:
    """One distinct colour per run: the tab10 cycle up to 10 runs, a colour map beyond."""
    import matplotlib as mpl

    if n <= 10:
        return [mpl.colormaps["tab10"](i) for i in range(n)]
    return [mpl.colormaps[_MANY_RUNS](i / (n - 1)) for i in range(n)]


def plot_distances(runs: SeekingRuns, *, ax: Any = None) -> Any:
    """(b) Distance of the geometric centre to the source versus time, every run.

    Parameters
    ----------
    runs : SeekingRuns
        The runs of a preset (:func:`analysis.seeking.run_preset`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default None, a new figure's axes.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    sx, sy = runs.source
    for (t, poses), color in zip(runs.runs, _run_colors(len(runs.runs))):
        ax.plot(t, np.hypot(poses[:, 0] - sx, poses[:, 1] - sy), linewidth=0.8, color=color)
    ax.axhline(RADIUS, color="red", linestyle=":", label=f"{RADIUS} m")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance to source [m]")
    ax.set_title("Distance to source")
    ax.legend(loc="best", fontsize="small")
    return ax


def plot_mean_trajectory(runs: SeekingRuns, *, ax: Any = None, n_samples: int = 301) -> Any:
    """(c) Mean trajectory over the runs, with a band of one standard deviation.

    Runs are aligned in time on a common grid (the shortest run's span); the
    band is drawn as circles of radius ``sqrt(var_x + var_y)`` along the mean.

    Parameters
    ----------
    runs : SeekingRuns
        The runs of a preset (:func:`analysis.seeking.run_preset`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default None, a new figure's axes.
    n_samples : int
        Number of points of the common time grid from 0 to the shortest run's
        final time; default 301.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    span = min(t[-1] for t, _ in runs.runs)
    grid = np.linspace(0.0, span, n_samples)
    xy = np.array([[np.interp(grid, t, poses[:, k]) for k in (0, 1)] for t, poses in runs.runs])
    mean, std = xy.mean(axis=0), np.sqrt(xy.var(axis=0).sum(axis=0))
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    band = PatchCollection(
        [Circle((mean[0, i], mean[1, i]), std[i]) for i in range(n_samples)],
        facecolor="tab:blue",
        alpha=0.08,
        edgecolor="none",
    )
    ax.add_collection(band)
    ax.plot(mean[0], mean[1], color="tab:blue", label="mean")
    ax.plot([], [], color="tab:blue", alpha=0.3, linewidth=6, label="± 1 std")
    _source(ax, runs.source)
    ax.set_title("Mean trajectory with standard deviation")
    ax.legend(loc="best", fontsize="small")
    return ax
