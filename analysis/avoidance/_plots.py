"""Plots of Chapter 4 and Appendix B: trajectories about the obstacle, and q against t.

:func:`plot_paths` draws, as the thesis's figures do, the runs' paths of the
robot's centre with the source (red star), the start (green star), the
obstacle (blue), the law's safety region (the APF's disc or diamond; the
HAF's virtual box), and for the HAF the detection perimeter ``kappa`` and the
partition lines, drawn for a robot on line M heading at the source (``phi = 0``;
in a run they turn with the filtered ``phi``). A crash is marked with a cross.
:func:`plot_modes` draws the HAF's mode ``q`` against ``t`` (Figs. 4-13b,
4-15b); :func:`plot_distances` the distance to the source for laws without modes.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from analysis.avoidance._outcomes import AvoidanceMetrics, mode_switch_split
from analysis.avoidance._runs import AvoidanceRuns
from analysis.metrics import Outcome, distance_to_source
from models.avoidance import MODE_NAMES, line_m_axis, partition_lines, virtual_box

__all__ = ["MAX_MODE_RUNS", "avoidance_figure", "plot_distances", "plot_modes", "plot_paths"]

#: Runs drawn in :func:`plot_modes` (the thesis shows one; more overlap into a block).
MAX_MODE_RUNS = 3


def _axes(ax):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6, 6), layout="constrained").subplots()


def _safety_patch(runs: AvoidanceRuns):
    from matplotlib.patches import Circle, Polygon

    preset = runs.preset
    c, r = preset.obstacle_center, preset.obstacle_radius
    style = {"fill": False, "edgecolor": "tab:red", "linestyle": "--", "linewidth": 1.2}
    if preset.law == "apf" and preset.apf.shape == "circle":
        return Circle(c, r + preset.apf.h, label="safety region", **style)
    h = preset.apf.h if preset.law == "apf" else preset.haf.h
    corners = virtual_box(c, r, h, line_m_axis(preset.source, c))
    label = "safety region (virtual box)" if preset.law == "apf" else "virtual box"
    return Polygon(corners, closed=True, label=label, **style)


def plot_paths(runs: AvoidanceRuns, metrics: list[AvoidanceMetrics], *, ax: Any = None) -> Any:
    """The runs' paths about the obstacle (module docstring).

    Parameters
    ----------
    runs : AvoidanceRuns
    metrics : list of AvoidanceMetrics
        Of the same runs (for the crash markers).
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    from matplotlib.patches import Circle

    ax = _axes(ax)
    preset = runs.preset
    c, r = preset.obstacle_center, preset.obstacle_radius
    ax.add_patch(Circle(c, r, color="tab:blue", alpha=0.6, label="obstacle"))
    if preset.law != "none":
        ax.add_patch(_safety_patch(runs))
    if preset.law == "haf":
        haf = preset.haf
        ax.add_patch(
            Circle(c, haf.kappa, fill=False, edgecolor="tab:green", linestyle=":", label="kappa")
        )
        corner, plus, minus = partition_lines(c, r, haf.h, line_m_axis(preset.source, c), haf.kappa)
        for end, colour, label in (
            (plus, "m", "line of O1 (phi = 0)"),
            (minus, "tab:orange", "line of O2 (phi = 0)"),
        ):
            ax.plot(*np.c_[corner, end], color=colour, linewidth=1.2, label=label)
    for (_, poses, _), m in zip(runs.runs, metrics, strict=True):
        (line,) = ax.plot(poses[: m.samples, 0], poses[: m.samples, 1], linewidth=0.9)
        if m.outcome is Outcome.CRASHED:
            ax.plot(*poses[m.samples - 1, :2], "x", color=line.get_color(), markersize=8)
    starts = np.array([poses[0, :2] for _, poses, _ in runs.runs])
    ax.plot(starts[:, 0], starts[:, 1], "*", color="tab:green", markersize=10, label="start")
    ax.plot(*preset.source, "*", color="tab:red", markersize=12, label="source")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="upper left", fontsize="small")
    return ax


def plot_modes(runs: AvoidanceRuns, *, ax: Any = None) -> Any:
    """The HAF's mode ``q`` against ``t``, one step line for each of the first
    :data:`MAX_MODE_RUNS` runs (Figs. 4-13b, 4-15b).

    Parameters
    ----------
    runs : AvoidanceRuns
        Runs of a HAF preset.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    ax = _axes(ax)
    shown = runs.runs[:MAX_MODE_RUNS]
    for i, (t, _, q) in enumerate(shown):
        ax.step(t, q, where="post", linewidth=0.9, alpha=0.8, label=f"run {i}")
    ax.set_yticks(range(len(MODE_NAMES)), MODE_NAMES)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("q")
    n = len(runs.runs)
    perimeter, cross = np.mean([mode_switch_split(q) for _, _, q in runs.runs], axis=0)
    ax.set_title(
        "hybrid mode q"
        + (f" (first {len(shown)} of {n} runs)" if n > len(shown) else "")
        + f"\nswitches per run: 0<->q {perimeter:.1f}, 1<->2 {cross:.1f}"
    )
    if len(shown) > 1:
        ax.legend(loc="upper right", fontsize="small")
    return ax


def plot_distances(runs: AvoidanceRuns, *, ax: Any = None) -> Any:
    """Distance of the robot's centre to the source against ``t``, one line per run.

    Parameters
    ----------
    runs : AvoidanceRuns
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    ax = _axes(ax)
    for t, poses, _ in runs.runs:
        ax.plot(t, distance_to_source(poses, runs.preset.source), linewidth=0.9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance to source [m]")
    ax.set_title("distance to the source")
    return ax


def avoidance_figure(runs: AvoidanceRuns, metrics: list[AvoidanceMetrics]) -> Any:
    """The paths beside ``q`` against ``t`` (HAF) or the distance to the source.

    Parameters
    ----------
    runs : AvoidanceRuns
    metrics : list of AvoidanceMetrics
        Of the same runs.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13, 6), dpi=130, layout="constrained")
    left, right = fig.subplots(1, 2, width_ratios=(1, 1.2))
    plot_paths(runs, metrics, ax=left)
    if runs.preset.law == "haf":
        plot_modes(runs, ax=right)
    else:
        plot_distances(runs, ax=right)
    preset = runs.preset
    fig.suptitle(f"{preset.figure} ({preset.name}): {preset.description}\n{runs.context}")
    return fig
