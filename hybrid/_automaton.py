"""Hybrid automata: named modes with flows and invariants, edges with guards and resets.

Compilation to a :class:`~hybrid.HybridSystem`
----------------------------------------------
The state is ``[x, q]``: the continuous state ``x`` (the same dimension in
every mode) followed by the index ``q`` of the current mode in ``modes``
(a float holding an integer; ``q' = 0``).

- ``f(x, q) = (flow_q(x), 0)``.
- ``C = {(x, q) : x in invariant_q}``; along a flow ``q`` is constant, so the
  margin of ``C`` is the margin of the current mode's invariant.
- ``D = {(x, q) : x in guard_e for some edge e leaving q}``; its margin is
  the maximum of the margins of the guards of the edges leaving ``q``
  (``-inf`` for a mode without edges).
- ``g(x, q) = (reset_e(x), target_e)`` for the *first* edge ``e`` leaving
  ``q``, in the order of ``edges``, whose guard holds within the default
  ``boundary_tol`` of :func:`~hybrid.simulate` (its margin ``>= -1e-10``;
  membership for a guard without a margin): overlapping guards are resolved
  by edge order, and a guard of measure zero (``{x = 1}``), which a located
  jump enters a rounding error short, counts as holding wherever the solver
  jumps for it. This is the solver's own rule (it jumps where D's margin is
  within ``boundary_tol`` of 0), so the edge taken does not depend on which
  side of a shared boundary the located state fell. Where no guard holds
  within it (``simulate`` given a larger ``boundary_tol``), the edge whose
  guard has the largest margin, the first among equal ones.

Invariants and guards are ordinary hybrid sets of ``x`` (functions of ``x``,
``(x, t)`` or ``(x, t, j)``, with ``j`` the automaton's jump count); where
they are :class:`~hybrid.Inequalities` the solver root-finds on them. A set
without a margin (an :class:`~hybrid.Indicator`) counts as ``+1`` inside and
``-1`` outside, so its own crossings are bisected and the rest still
root-found. A mode
whose invariant is left with no guard enabled ends the solution with
``STATE_NOT_IN_C_UNION_D``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import KW_ONLY, dataclass, field
from typing import Any

import numpy as np

from hybrid._arc import HybridArc
from hybrid._options import BOUNDARY_TOL
from hybrid._reducer import INTERSECTION, UNION, Reduced, Reducer
from hybrid._sets import Everywhere, HybridSet, as_set, reads_of
from hybrid._signature import as_ode_rhs, as_xtj
from hybrid._system import HybridSystem

__all__ = ["Edge", "HybridAutomaton", "Mode"]


@dataclass(frozen=True, eq=False)
class Mode:
    """A mode of a :class:`HybridAutomaton`: ``x' = flow_map(x)`` while ``x`` is in ``invariant``.

    Parameters
    ----------
    name
        The mode's name, unique in the automaton.
    flow_map
        Of ``x``, ``(x, t)`` or ``(x, t, j)``.
    invariant
        The mode's flow set (default everywhere).

    Examples
    --------
    >>> import numpy as np
    >>> from hybrid import Inequalities, Mode
    >>> heat = Mode("heat", lambda x: np.array([1.0]), Inequalities(lambda x: 22.0 - x[0]))
    >>> heat.name
    'heat'
    """

    name: str
    flow_map: Callable[..., Any]
    invariant: HybridSet | Callable[..., Any] = field(default_factory=Everywhere)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"a mode's `name` must be a non-empty string, got {self.name!r}")
        as_xtj(self.flow_map, f"flow_map of mode {self.name!r}")
        object.__setattr__(
            self, "invariant", as_set(self.invariant, f"invariant of mode {self.name!r}")
        )


@dataclass(frozen=True, eq=False)
class Edge:
    """A transition ``source -> target`` taken when ``x`` is in ``guard``, with ``x+ = reset(x)``.

    Parameters
    ----------
    source, target
        Mode names.
    guard
        The edge's jump set (any hybrid set of ``x``).
    reset
        Of ``x``, ``(x, t)`` or ``(x, t, j)``; ``None`` keeps ``x``.

    Examples
    --------
    >>> from hybrid import Edge, Inequalities
    >>> Edge("heat", "cool", Inequalities(lambda x: x[0] - 22.0)).target
    'cool'
    """

    source: str
    target: str
    guard: HybridSet | Callable[..., Any]
    reset: Callable[..., Any] | None = None

    def __post_init__(self) -> None:
        where = f"edge {self.source!r} -> {self.target!r}"
        object.__setattr__(self, "guard", as_set(self.guard, f"guard of {where}"))
        if self.reset is not None:
            as_xtj(self.reset, f"reset of {where}")


def _mode_index(q: float, n_modes: int) -> int:
    """The mode index ``q`` stored in the state's last component (rounded to the nearest
    integer); a value outside ``0 .. n_modes - 1`` is refused, not read as Python's
    negative indexing (``q = -1`` running the last mode)."""
    index = math.floor(q + 0.5) if math.isfinite(q) else -1
    if not 0 <= index < n_modes:
        raise ValueError(
            f"the mode component q (the state's last) must be a mode index in "
            f"0..{n_modes - 1}, got {float(q)!r}"
        )
    return index


def _signed_margin(s: HybridSet, x: np.ndarray, t: float, j: int) -> float:
    """``s``'s margin, or ``+1``/``-1`` (in/out) for a set without one.

    The sign is all the solver's membership tests use, and a step function
    makes its root finder bisect; so a margin-less invariant or guard is
    bisected on its own while the other modes' and edges' are still root-found.
    """
    if s.has_margin:
        return s.margin(x, t, j)
    return 1.0 if s.contains(x, t, j) else -1.0


def _holds_within(s: HybridSet, x: np.ndarray, t: float, j: int) -> bool:
    """Whether ``x`` is in ``s`` within the default ``boundary_tol`` of
    :func:`~hybrid.simulate` (in its margin; exactly, for a set without one)."""
    if s.has_margin:
        return s.margin(x, t, j) >= -BOUNDARY_TOL
    return s.contains(x, t, j)


class _ModeSet(Reduced, HybridSet):
    """``{(x, q) : x in the member sets of mode q}``, the members combined by ``reducer``.

    The flow set has one member per mode (its invariant, :data:`INTERSECTION`),
    the jump set the guards of the edges leaving it (:data:`UNION`); ``q`` is
    constant along a flow, so the margin is that of the current mode's members.
    """

    def __init__(self, members: list[list[HybridSet]], reducer: Reducer) -> None:
        self._members, self._reducer = members, reducer
        self._trivial = all(getattr(s, reducer.trivial) for ms in members for s in ms)

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        xc = x[:-1]
        members = self._members[_mode_index(x[-1], len(self._members))]
        return self._reducer.reduce(s.contains(xc, t, j) for s in members)

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        xc, members = x[:-1], self._members[_mode_index(x[-1], len(self._members))]
        if len(members) == 1:
            return _signed_margin(members[0], xc, t, j)
        margins = (_signed_margin(s, xc, t, j) for s in members)
        return self._reducer.extreme(margins, default=self._reducer.empty_margin)

    def components(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> np.ndarray | None:
        """The inequality components of the current mode's members (``q`` is constant
        along a flow, so their number is too), for the solver's crossing search."""
        xc = x[:-1]
        parts = [
            c
            for s in self._members[_mode_index(x[-1], len(self._members))]
            if (c := s.components(xc, t, j)) is not None
        ]
        return np.concatenate(parts) if parts else None

    @property
    def members(self) -> tuple[HybridSet, ...]:
        return tuple(s for ms in self._members for s in ms)

    @property
    def reads(self) -> frozenset[str]:
        return frozenset().union(*(s.reads for s in self.members))


@dataclass(frozen=True, eq=False)
class HybridAutomaton:
    """Modes and edges compiled to a :class:`~hybrid.HybridSystem` with state ``[x, q]``.

    The compilation (sets, margins, the edge-order rule for overlapping guards)
    is described in the module docstring of :mod:`hybrid._automaton`.

    Parameters
    ----------
    modes
        The :class:`Mode` s; ``q`` is the index of a mode in this sequence.
    edges
        The :class:`Edge` s; where several guards leaving a mode hold, the first
        in this sequence is taken.
    initial_mode
        Default mode of :meth:`initial_state` (default the first mode).
    state_names
        Names of the components of ``x`` (``"q"`` is appended).

    Attributes
    ----------
    system : HybridSystem
        The compiled system (what :func:`~hybrid.simulate` runs when given
        the automaton).

    Examples
    --------
    A thermostat between 18 and 22 degrees:

    >>> import numpy as np
    >>> from hybrid import Edge, HybridAutomaton, Inequalities, Mode, simulate
    >>> heat = Mode("heat", lambda x: np.array([2.0]), Inequalities(lambda x: 22.0 - x[0]))
    >>> cool = Mode("cool", lambda x: np.array([-1.0]), Inequalities(lambda x: x[0] - 18.0))
    >>> thermostat = HybridAutomaton(
    ...     modes=[heat, cool],
    ...     edges=[Edge("heat", "cool", Inequalities(lambda x: x[0] - 22.0)),
    ...            Edge("cool", "heat", Inequalities(lambda x: 18.0 - x[0]))],
    ...     state_names=["temperature"])
    >>> arc = simulate(thermostat, thermostat.initial_state("heat", [20.0]), (0, 10), 10)
    >>> thermostat.mode_sequence(arc)
    ('heat', 'cool', 'heat', 'cool')
    >>> np.round(arc.jump_times, 9).tolist()
    [1.0, 5.0, 7.0]
    """

    modes: Sequence[Mode]
    edges: Sequence[Edge] = ()
    _: KW_ONLY
    initial_mode: str | None = None
    state_names: Sequence[str] | None = None
    system: HybridSystem = field(init=False, repr=False)

    def __post_init__(self) -> None:
        modes, edges = tuple(self.modes), tuple(self.edges)
        if not modes or not all(isinstance(m, Mode) for m in modes):
            raise TypeError(f"`modes` must be a non-empty sequence of Mode, got {modes!r}")
        if not all(isinstance(e, Edge) for e in edges):
            raise TypeError(f"`edges` must be a sequence of Edge, got {edges!r}")
        names = [m.name for m in modes]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"mode names must be distinct; repeated: {repeated!r}")
        index = {n: i for i, n in enumerate(names)}
        for k, e in enumerate(edges):
            for end in ("source", "target"):
                if getattr(e, end) not in index:
                    raise ValueError(
                        f"edge {k} ({e.source!r} -> {e.target!r}): {end} {getattr(e, end)!r} is "
                        f"not a mode; the modes are {', '.join(map(repr, names))}"
                    )
        if self.initial_mode is not None and self.initial_mode not in index:
            raise ValueError(
                f"`initial_mode` {self.initial_mode!r} is not a mode; the modes are "
                f"{', '.join(map(repr, names))}"
            )
        object.__setattr__(self, "modes", modes)
        object.__setattr__(self, "edges", edges)
        object.__setattr__(self, "_index", index)

        flows = [as_xtj(m.flow_map, f"flow_map of mode {m.name!r}") for m in modes]
        outgoing: list[list[tuple[HybridSet, Callable[..., Any] | None, float]]] = [
            [] for _ in modes
        ]
        for e in edges:
            reset = None if e.reset is None else as_xtj(e.reset, "reset")
            outgoing[index[e.source]].append((e.guard, reset, float(index[e.target])))
        object.__setattr__(self, "_flows", flows)
        object.__setattr__(self, "_outgoing", outgoing)

        zero, n_modes = np.zeros(1), len(modes)

        def flow_map(x, t, j):
            return np.concatenate((flows[_mode_index(x[-1], n_modes)](x[:-1], t, j), zero))

        ode_rhs = [as_ode_rhs(m.flow_map, f"flow_map of mode {m.name!r}") for m in modes]

        def continuous_flow(x, j):
            # the mode is fixed while the state flows
            return ode_rhs[_mode_index(x[-1], n_modes)](j)

        def jump(x, t, j):
            q = _mode_index(x[-1], n_modes)
            xc = x[:-1]
            edges = outgoing[q]
            # the first edge whose guard holds within boundary_tol (a guard of measure
            # zero, {x = 1}, is entered a rounding error short); past a larger tolerance
            # given to simulate, the edge of the largest margin
            taken = next((e for e in edges if _holds_within(e[0], xc, t, j)), None)
            if taken is None:
                taken = max(edges, key=lambda e: _signed_margin(e[0], xc, t, j))
            _, reset, target = taken
            new = xc if reset is None else reset(xc, t, j)
            return np.concatenate((np.asarray(new, dtype=float).reshape(-1), [target]))

        # the jump map takes j only where a guard or a reset reads it, so that simulate
        # knows when a state revisited at one instant is a jump cycle (rule R9)
        reads_j = any("j" in e.guard.reads for e in edges) or any(
            e.reset is not None and "j" in reads_of(e.reset, "reset") for e in edges
        )
        jump_map = jump if reads_j else (lambda x, t: jump(x, t, 0))
        state_names = None
        if self.state_names is not None:
            object.__setattr__(self, "state_names", tuple(self.state_names))
            state_names = (*self.state_names, "q")
        object.__setattr__(
            self,
            "system",
            HybridSystem(
                flow_map=flow_map,
                jump_map=jump_map,
                flow_set=_ModeSet([[m.invariant] for m in modes], INTERSECTION),
                jump_set=_ModeSet([[g for g, _, _ in out] for out in outgoing], UNION),
                state_names=state_names,
                discrete_states=(-1,),  # q
                continuous_flow=continuous_flow,
            ),
        )

    def __hybrid_system__(self) -> HybridSystem:
        """The compiled system, what :func:`~hybrid.simulate` runs for this automaton."""
        return self.system

    @property
    def mode_names(self) -> tuple[str, ...]:
        """The modes' names; ``q = k`` is ``mode_names[k]``."""
        return tuple(m.name for m in self.modes)

    def initial_state(self, mode: str | None = None, x: Any = ()) -> np.ndarray:
        """The state ``[x, q]`` for starting in ``mode`` (default ``initial_mode``) at ``x``.

        Raises
        ------
        ValueError
            For an unknown mode, or an ``x`` of the wrong size (for ``state_names``
            or for the mode's flow map).
        """
        mode = mode if mode is not None else (self.initial_mode or self.modes[0].name)
        if mode not in self._index:
            raise ValueError(
                f"unknown mode {mode!r}; the modes are {', '.join(map(repr, self.mode_names))}"
            )
        x = np.array(x, dtype=float)
        if x.ndim != 1:
            raise ValueError(f"`x` must be 1-dimensional, got shape {x.shape}")
        if self.state_names is not None and x.shape != (len(self.state_names),):
            raise ValueError(
                f"`x` has {x.size} components; the automaton's state {self.state_names} has "
                f"{len(self.state_names)}"
            )
        q = self._index[mode]
        dx = np.asarray(self._flows[q](x, 0.0, 0), dtype=float)
        if dx.shape != x.shape:
            raise ValueError(
                f"the flow_map of mode {mode!r} returned shape {dx.shape} for x of shape {x.shape}"
            )
        return np.concatenate((x, [float(q)]))

    def mode_indices(self, arc: HybridArc) -> np.ndarray:
        """The mode index ``q`` of each sample of ``arc`` (its last component).

        Parameters
        ----------
        arc
            A solution of this automaton.
        """
        q = np.rint(arc.x[:, -1]).astype(int)
        if len(q) and (q.min() < 0 or q.max() >= len(self.modes)):
            raise ValueError("the arc's last component is not a mode index of this automaton")
        return q

    def modes_of(self, arc: HybridArc) -> np.ndarray:
        """The mode name at every sample of ``arc``, shape ``(n_points,)``."""
        return np.array(self.mode_names, dtype=object)[self.mode_indices(arc)]

    def mode_sequence(self, arc: HybridArc) -> tuple[str, ...]:
        """The mode of each flow interval ``j = j[0], ..., j[-1]`` of ``arc``, in order.

        A self-loop edge (``source == target``) repeats the mode's name.
        """
        q = self.mode_indices(arc)
        starts = np.concatenate(([0], arc.jump_indices + 1)) if len(arc) else np.array([], int)
        return tuple(self.mode_names[q[i]] for i in starts)
