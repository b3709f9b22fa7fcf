"""Plots of hybrid arcs in the HyEQ Toolbox's style (matplotlib; headless-safe).

Flows are solid lines (drawn through the solver's interpolants where the arc
has them, see :meth:`HybridArc.refine`); each jump is a dashed line from the state before to the
state after it, with an open marker at the pre-jump point and a filled one at
the post-jump point. Every function returns the Axes it drew on.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import Any

import numpy as np

from hybrid._arc import HybridArc

__all__ = ["plot_flows", "plot_hybrid_time_domain", "plot_jumps", "plot_phase"]

_JUMP_STYLE = {"linestyle": "--", "linewidth": 0.8}


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def _component_indices(arc: HybridArc, components: Sequence[int | str] | None) -> list[int]:
    if components is None:
        return list(range(arc.n_states))
    return arc.component_indices(components)


def _draw(ax: Any, arc: HybridArc, h: np.ndarray, v: np.ndarray, label: str, **kw: Any) -> None:
    """Draw flows of ``(h, v)`` solid and jumps dashed, in one colour."""
    cut = arc.jump_indices
    bounds = np.concatenate(([0], cut + 1, [len(arc)]))
    line = None
    for a, b in itertools.pairwise(bounds):
        style = {"color": line.get_color()} if line is not None else {}
        (seg,) = ax.plot(h[a:b], v[a:b], label=label if line is None else None, **style, **kw)
        line = line or seg
    color = line.get_color()
    for i in cut:
        ax.plot(h[i : i + 2], v[i : i + 2], color=color, **_JUMP_STYLE)
        ax.plot(h[i], v[i], "o", mfc="none", color=color, markersize=4)
        ax.plot(h[i + 1], v[i + 1], "o", color=color, markersize=4)


def plot_flows(
    arc: HybridArc, components: Sequence[int | str] | None = None, *, ax: Any = None, **kw: Any
) -> Any:
    """Components of ``x`` versus ``t``, jumps dashed.

    Parameters
    ----------
    arc
        The hybrid arc (drawn through its interpolants if it has them).
    components
        Indices or state names to draw (default: all).
    ax
        Axes to draw on (default: a new figure's).
    **kw
        Passed to matplotlib's ``plot`` for the flows.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from hybrid import HybridSystem, Inequalities, simulate, plot_flows
    >>> ball = HybridSystem(lambda x: np.array([x[1], -9.81]),
    ...                     lambda x: np.array([x[0], -0.8 * x[1]]),
    ...                     Inequalities(lambda x: x[0]), Inequalities(lambda x: -x))
    >>> ax = plot_flows(simulate(ball, [1.0, 0.0], (0, 3), 20), ["x0"])
    """
    ax = _axes(ax)
    arc = arc.refine()
    for k in _component_indices(arc, components):
        _draw(ax, arc, arc.t, arc.x[:, k], arc.state_names[k], **kw)
    ax.set_xlabel("t")
    ax.legend()
    return ax


def plot_jumps(
    arc: HybridArc, components: Sequence[int | str] | None = None, *, ax: Any = None, **kw: Any
) -> Any:
    """Components of ``x`` versus the jump counter ``j``.

    Parameters
    ----------
    arc, components, ax, **kw
        As for :func:`plot_flows`.
    """
    ax = _axes(ax)
    for k in _component_indices(arc, components):
        _draw(ax, arc, arc.j.astype(float), arc.x[:, k], arc.state_names[k], **kw)
    ax.set_xlabel("j")
    ax.legend()
    return ax


def plot_hybrid_time_domain(arc: HybridArc, *, ax: Any = None, **kw: Any) -> Any:
    """The hybrid time domain: ``j`` versus ``t`` (flows horizontal, jumps vertical).

    Parameters
    ----------
    arc, ax, **kw
        As for :func:`plot_flows`.
    """
    ax = _axes(ax)
    _draw(ax, arc, arc.t, arc.j.astype(float), "domain", **kw)
    ax.set_xlabel("t")
    ax.set_ylabel("j")
    return ax


def plot_phase(
    arc: HybridArc, components: tuple[int | str, int | str] = (0, 1), *, ax: Any = None, **kw: Any
) -> Any:
    """A 2-D phase plot of two components, jumps dashed.

    Parameters
    ----------
    arc, ax, **kw
        As for :func:`plot_flows`.
    components
        The two components (indices or names) on the horizontal and vertical axes.
    """
    ax = _axes(ax)
    arc = arc.refine()
    i, k = _component_indices(arc, components)
    _draw(ax, arc, arc.x[:, i], arc.x[:, k], f"{arc.state_names[i]}-{arc.state_names[k]}", **kw)
    ax.set_xlabel(arc.state_names[i])
    ax.set_ylabel(arc.state_names[k])
    return ax
