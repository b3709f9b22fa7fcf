"""The figures of ``hybridkit falsify``: the map of robustness or noise margin per law, line
M overlaid, and each law's worst trajectory with its noise."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from models.avoidance import get_avoidance_preset, line_m_axis

__all__ = ["plot_map", "plot_worst"]


def _layout(ax, name: str) -> None:
    """Obstacle, source and line M (dashed, from the centre away from the source)."""
    from matplotlib.patches import Circle

    preset = get_avoidance_preset(name)
    (cx, cy), r, source = preset.obstacle_center, preset.obstacle_radius, preset.source
    ax.add_patch(Circle((cx, cy), r, color="0.4", zorder=1))
    axis = line_m_axis(source, (cx, cy))
    reach = 6.0
    ax.plot([cx, cx + reach * math.cos(axis)], [cy, cy + reach * math.sin(axis)], "k--",
            lw=1.0, label="line M")  # fmt: skip
    ax.plot(*source, marker="*", color="gold", markeredgecolor="k", ms=12, ls="none",
            label="source")  # fmt: skip
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def plot_map(table: pd.DataFrame, *, margin: bool, figure=None):
    """The value of every start per model (the noise margin, or the robustness at the
    bound): a curve across line M when the starts are one row, else the starts coloured
    in the plane, the laws side by side.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's members (:func:`~analysis.robustness.run_falsification`).
    margin : bool
        Plot ``margin_high`` (else ``robustness``).
    figure : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    column = "margin_high" if margin else "robustness"
    label = "noise margin EPS [m]" if margin else "robustness [m]"
    names = list(dict.fromkeys(table["model"]))
    one_row = table["along"].nunique() == 1
    if one_row:
        figure = figure or plt.figure(figsize=(7.5, 4.5))
        ax = figure.add_subplot()
        for name in names:
            part = table[table["model"] == name].sort_values("across")
            value = part[column].to_numpy(float)
            censored = ~np.isfinite(value)
            shown = np.where(censored, part["bound"].to_numpy(float), value)
            (line,) = ax.plot(part["across"], shown, marker="o", ms=3, label=name)
            if censored.any():
                ax.plot(part["across"][censored], shown[censored], "^", color=line.get_color(),
                        ms=6, label=f"{name}: none found up to the bound")  # fmt: skip
        ax.axvline(0.0, color="k", ls="--", lw=1.0, label="line M")
        if not margin:
            ax.axhline(0.0, color="0.5", lw=0.8)
        ax.set_xlabel(f"across line M [m] ({table['along'].iloc[0]:g} m along it)")
        ax.set_ylabel(label)
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
        ax.grid(alpha=0.3)
        figure.tight_layout()
        return figure
    figure = figure or plt.figure(figsize=(5.0 * len(names), 4.8))
    values = table[column].to_numpy(float)
    finite = values[np.isfinite(values)]
    vmin, vmax = (finite.min(), finite.max()) if finite.size else (0.0, 1.0)
    for i, name in enumerate(names):
        ax = figure.add_subplot(1, len(names), i + 1)
        part = table[table["model"] == name]
        _layout(ax, name)
        shown = ax.scatter(part["x0"], part["y0"], c=part[column], s=18, cmap="viridis",
                           vmin=vmin, vmax=vmax, zorder=3)  # fmt: skip
        ax.set_title(name)
        pad = 0.5
        ax.set_xlim(part["x0"].min() - pad, part["x0"].max() + pad)
        ax.set_ylim(part["y0"].min() - pad, part["y0"].max() + pad)
        ax.legend(fontsize=7, loc="lower right")
    figure.colorbar(shown, ax=figure.axes, label=label)
    return figure


def plot_worst(member: pd.Series, arc, plant: np.ndarray, *, figure=None):
    """One member's certificate: its path among the obstacle, source and line M, and the
    noise against time.

    Parameters
    ----------
    member : pandas.Series
        The member's row.
    arc : hybrid.HybridArc
        Its replayed arc.
    plant : ndarray
        The plant's states along ``arc``.
    figure : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    figure = figure or plt.figure(figsize=(10.0, 4.5))
    path, noise_ax = figure.subplots(1, 2, gridspec_kw={"width_ratios": [1.0, 1.3]})
    _layout(path, member["model"])
    path.plot(plant[:, 0], plant[:, 1], color="C3", lw=1.2, label="worst trajectory")
    path.plot(member["x0"], member["y0"], "o", color="C3", ms=5, label="start")
    path.legend(fontsize=7, loc="upper left")
    path.set_title(
        f"{member['model']}: robustness {member['robustness']:.3g} m at EPS {member['bound']:.3g}",
        fontsize=9,
    )
    noise = np.asarray(member["noise"], dtype=float).reshape(-1, int(member["noise_channels"]))
    period = float(member["noise_period"])
    edges = np.arange(len(noise) + 1) * period
    for c in range(noise.shape[1]):
        noise_ax.stairs(noise[:, c], edges, label=f"n{c + 1}" if noise.shape[1] > 1 else "n")
    bound = float(member["bound"])
    for sign in (-1, 1):
        noise_ax.axhline(sign * bound, color="0.5", ls=":", lw=0.8)
    noise_ax.set_xlabel("t [s]")
    noise_ax.set_ylabel("noise")
    noise_ax.set_xlim(0.0, min(edges[-1], float(arc.t[-1])))
    noise_ax.legend(fontsize=7)
    noise_ax.grid(alpha=0.3)
    figure.tight_layout()
    return figure
