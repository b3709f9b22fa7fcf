"""Basin maps coloured by outcome, line M overlaid, and outcome fractions with intervals."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from analysis.studies._models import BasinModel
from analysis.studies._summary import OUTCOMES, outcome_fractions

__all__ = ["OUTCOME_COLOURS", "plot_basin", "plot_fractions"]

#: One colour per outcome class.
OUTCOME_COLOURS = {
    "reached": "#4daf4a",
    "stuck": "#ff7f00",
    "timeout": "#377eb8",
    "crashed": "#e41a1c",
}


def plot_basin(table: pd.DataFrame, model: BasinModel, *, ax, title: str | None = None):
    """The starts of ``table`` coloured by outcome, with source, obstacle and line M.

    Failures are drawn over the reached starts, so a thin failure set stays
    visible; with several headings or repeats per point, every member is a
    marker. Line M (dashed) runs from the obstacle's centre away from the source.

    Parameters
    ----------
    table : pandas.DataFrame
        A study's table (or one sweep point of it).
    model : BasinModel
        Its model (source, obstacle).
    ax : matplotlib.axes.Axes
        Where to draw.
    title : str, optional
        Default the model's name and the member count.

    Returns
    -------
    matplotlib.axes.Axes
    """
    from matplotlib.patches import Circle

    size = max(4.0, min(60.0, 4000.0 / max(len(table), 1)))
    for outcome in OUTCOMES:
        part = table[table["outcome"] == outcome]
        if len(part):
            ax.scatter(
                part["x0"],
                part["y0"],
                s=size,
                c=OUTCOME_COLOURS[outcome],
                label=f"{outcome} ({len(part)})",
                edgecolors="none",
                zorder=3 if outcome != "reached" else 2,
            )
    sx, sy = model.source
    ax.plot(sx, sy, marker="*", color="red", markersize=12, linestyle="none", label="source")
    if model.obstacle is not None:
        (cx, cy), r = model.obstacle.center, model.obstacle.radius
        ax.add_patch(Circle((cx, cy), r, color="0.3", alpha=0.6, zorder=1))
        if model.line_m:
            axis = np.arctan2(cy - sy, cx - sx)
            reach = 1.5 * max(np.hypot(table["x0"] - cx, table["y0"] - cy).max(), 1.0)
            ax.plot(
                [cx, cx + reach * np.cos(axis)],
                [cy, cy + reach * np.sin(axis)],
                "k--",
                linewidth=1,
                label="line M",
                zorder=4,
            )
    x_min, x_max, y_min, y_max = _limits(table, model)
    ax.set_xlim(x_min, x_max)
    ax.set_ylim(y_min, y_max)
    ax.set_aspect("equal")
    ax.set_xlabel("x0 [m]")
    ax.set_ylabel("y0 [m]")
    ax.set_title(title or f"{model.name}: {len(table)} starts")
    ax.legend(loc="best", fontsize="small")
    return ax


def _limits(table, model):
    xs = [*table["x0"], model.source[0]]
    ys = [*table["y0"], model.source[1]]
    if model.obstacle is not None:
        xs.append(model.obstacle.center[0])
        ys.append(model.obstacle.center[1])
    pad = 0.05 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    return min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad


def plot_fractions(tables: Sequence[tuple[str, pd.DataFrame]], *, ax, by: str | None = None):
    """Outcome fractions with 95 % Wilson intervals, one bar group per table (or per ``by``).

    Parameters
    ----------
    tables : sequence of (str, pandas.DataFrame)
        Label and table of each study (e.g. ``[("APF", apf), ("HAF", haf)]``).
    ax : matplotlib.axes.Axes
        Where to draw.
    by : str, optional
        A column (``noise_std``, a swept parameter) whose values split each
        table into groups; default one group per table.

    Returns
    -------
    matplotlib.axes.Axes
    """
    groups = []
    for label, table in tables:
        if by is None:
            groups.append((label, table.assign(_group=0)))
        else:
            for value, part in table.groupby(by, sort=True):
                groups.append((f"{label}\n{by} = {value:g}", part.assign(_group=0)))
    width = 0.8 / len(OUTCOMES)
    for g, (_, table) in enumerate(groups):
        fractions = outcome_fractions(table, by=("_group",))
        for k, row in fractions.iterrows():
            x = g + (k - (len(OUTCOMES) - 1) / 2) * width
            ax.bar(
                x,
                row["fraction"],
                width,
                color=OUTCOME_COLOURS[row["outcome"]],
                label=row["outcome"] if g == 0 else None,
            )
            ax.errorbar(
                x,
                row["fraction"],
                yerr=[
                    [max(row["fraction"] - row["low"], 0.0)],
                    [max(row["high"] - row["fraction"], 0.0)],
                ],
                color="k",
                capsize=3,
                linewidth=1,
            )
    ax.set_xticks(range(len(groups)), [label for label, _ in groups])
    ax.set_ylim(0.0, 1.15)
    ax.set_ylabel("fraction of starts (95 % Wilson interval)")
    ax.legend(loc="upper center", ncol=len(OUTCOMES), fontsize="small")
    return ax
