"""Plots of hybrid arcs in the HyEQ Toolbox's style (matplotlib; headless-safe).

Flows are solid lines (drawn through the solver's interpolants where the arc
has them, see :meth:`HybridArc.refine`); each jump is a dashed line from the state before to the
state after it, with an open marker at the pre-jump point and a filled one at
the post-jump point. Every function returns the Axes it drew on; without an
``ax``, :func:`plot_flows` and :func:`plot_jumps` draw each component in a subplot
of its own, labelled with its name, as the HyEQ Toolbox does.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from hybrid._arc import HybridArc

if TYPE_CHECKING:  # pragma: no cover
    from hybrid._automaton import HybridAutomaton

__all__ = ["plot_flows", "plot_hybrid_time_domain", "plot_jumps", "plot_modes", "plot_phase"]

_JUMP_STYLE = {"linestyle": "--", "linewidth": 0.8}


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    return plt.figure().add_subplot()


def _subplots(n: int) -> np.ndarray:
    """A new figure with ``n`` stacked subplots sharing the horizontal axis."""
    import matplotlib.pyplot as plt

    _, axes = plt.subplots(n, 1, sharex=True, squeeze=False, figsize=(6.4, 1.2 + 1.6 * n))
    return axes[:, 0]


def _per_component(arc, components, ax, horizontal, xlabel, kw) -> Any:
    """Draw each component against ``horizontal``: all in ``ax`` with a legend, or,
    without ``ax``, one subplot each with the name on its vertical axis."""
    indices = _component_indices(arc, components)
    if ax is not None:
        for k in indices:
            _draw(ax, arc, horizontal, arc.x[:, k], arc.state_names[k], **kw)
        ax.set_xlabel(xlabel)
        ax.legend()
        return ax
    axes = _subplots(len(indices))
    for sub, k in zip(axes, indices):
        _draw(sub, arc, horizontal, arc.x[:, k], arc.state_names[k], **kw)
        sub.set_ylabel(arc.state_names[k])
    axes[-1].set_xlabel(xlabel)
    return axes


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
        Axes to draw all components on, with a legend (default: a new figure with
        one subplot per component).
    **kw
        Passed to matplotlib's ``plot`` for the flows.

    Returns
    -------
    Axes or ndarray of Axes
        ``ax`` when given, else the subplots, one per component.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from hybrid import HybridSystem, Inequalities, simulate, plot_flows
    >>> ball = HybridSystem(lambda x: np.array([x[1], -9.81]),
    ...                     lambda x: np.array([x[0], -0.8 * x[1]]),
    ...                     Inequalities(lambda x: x[0]), Inequalities(lambda x: -x))
    >>> axes = plot_flows(simulate(ball, [1.0, 0.0], (0, 3), 20))
    >>> [a.get_ylabel() for a in axes]
    ['x0', 'x1']
    """
    arc = arc.refine()
    return _per_component(arc, components, ax, arc.t, "t", kw)


def plot_jumps(
    arc: HybridArc, components: Sequence[int | str] | None = None, *, ax: Any = None, **kw: Any
) -> Any:
    """Components of ``x`` versus the jump counter ``j``.

    Parameters
    ----------
    arc, components, ax, **kw
        As for :func:`plot_flows`.

    Returns
    -------
    Axes or ndarray of Axes
        As for :func:`plot_flows`.
    """
    return _per_component(arc, components, ax, arc.j.astype(float), "j", kw)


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


def plot_modes(arc: HybridArc, automaton: HybridAutomaton, *, ax: Any = None, **kw: Any) -> Any:
    """The mode ``q`` versus ``t``, jumps dashed, the modes' names as y tick labels.

    Parameters
    ----------
    arc
        A solution of ``automaton``.
    automaton
        The automaton, for its modes' names.
    ax
        Axes to draw on (default: a new figure's).
    **kw
        Passed to matplotlib's ``plot`` for the flows.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from hybrid import Edge, HybridAutomaton, Inequalities, Mode, plot_modes, simulate
    >>> blink = HybridAutomaton(
    ...     [Mode("on", lambda x: np.ones(1)), Mode("off", lambda x: np.ones(1))],
    ...     [Edge("on", "off", Inequalities(lambda x: x[0] - 1.0), lambda x: np.zeros(1)),
    ...      Edge("off", "on", Inequalities(lambda x: x[0] - 1.0), lambda x: np.zeros(1))])
    >>> arc = simulate(blink, blink.initial_state("on", [0.0]), (0, 3.5), 10)
    >>> [t.get_text() for t in plot_modes(arc, blink).get_yticklabels()]
    ['on', 'off']
    """
    ax = _axes(ax)
    q = automaton.mode_indices(arc).astype(float)
    _draw(ax, arc, arc.t, q, "mode", **kw)
    ax.set_yticks(range(len(automaton.modes)))
    ax.set_yticklabels(automaton.mode_names)
    ax.set_xlabel("t")
    ax.set_ylabel("mode")
    return ax
