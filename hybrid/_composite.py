"""The interconnection of hybrid subsystems by named signals (HyEQ's ``CompositeHybridSystem``).

Semantics
---------
The state is ``[x_1, ..., x_N, j_1, ..., j_N]``: the subsystems' states in the
order given, then one jump counter per subsystem (constant during flows).
Inputs are computed from the outputs in the order of the wiring plan
(:mod:`hybrid._wiring`: non-feedthrough outputs first, then feedthrough ones
in dependency order), once per evaluation.

- ``C`` is the intersection: the composite flows only if every subsystem's
  ``(x_i, u_i)`` is in its ``C_i``; its margin is the minimum of theirs.
- ``D`` is the union: the composite jumps if some ``(x_i, u_i)`` is in its
  ``D_i``; its margin is the maximum of theirs.
- The jump map applies, *simultaneously*, the jump of every subsystem whose
  ``(x_i, u_i)`` is in ``D_i`` within the default ``boundary_tol`` of
  :func:`~hybrid.simulate` (``D_i``'s margin ``>= -1e-10``; membership for a
  set without a margin) at that instant, with the inputs evaluated at the
  pre-jump state, and adds one to those subsystems' counters; the other
  subsystems keep their state and counter. The tolerance is the solver's own
  rule for jumping, so a jump set of measure zero (a point ``{x_i = 1}``)
  crossed at the same instant as another subsystem's half-line jumps with it,
  whichever side of its boundary the located state fell. A subsystem that enters its jump
  set *because* another jumped jumps at the next jump of the composite, at
  the same ``t`` (restart rule R3 of :mod:`hybrid._simulate`).
- A map that takes ``j`` gets its own subsystem's counter ``j_i``.
- The composite's own ``j`` counts composite jumps; ``split`` returns arcs
  whose ``j`` is each subsystem's own counter.

The plan (:mod:`hybrid._wiring`) fixes the layout and the wiring; every
evaluation above is code generated from it (:mod:`hybrid._codegen`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from typing import Any

import numpy as np

from hybrid._arc import HybridArc
from hybrid._codegen import SETS, CompiledPlan, compile_plan
from hybrid._reducer import Reduced
from hybrid._sets import HybridSet
from hybrid._signature import SUBSYSTEM_ARGUMENTS, arity
from hybrid._subsystem import EMPTY, HybridSubsystem
from hybrid._system import HybridSystem
from hybrid._wiring import EXTERNAL, WiringPlan, plan_wiring

__all__ = ["CompositeHybridSystem", "interconnect"]


class _CompositeSet(Reduced, HybridSet):
    """The composite's flow set (the subsystems' intersected) or jump set (united), as
    :data:`~hybrid._codegen.SETS` says for ``tag``; evaluated by generated code."""

    def __init__(self, plan: WiringPlan, code: CompiledPlan, tag: str) -> None:
        self._reducer = SETS[tag]
        self._trivial = tag not in code.contains
        if not self._trivial:
            self._contains, self._margin = code.contains[tag], code.margin[tag]
            self._components = code.components[tag]
        self._has_margin = all(getattr(s, tag).has_margin for s in plan.subsystems)
        self._reads = frozenset(("t",)) if _reads_t(plan, tag) else frozenset()

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        if self._trivial:
            return self._reducer.empty_contains
        return bool(self._contains(t, x))

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        if self._trivial:
            return self._reducer.empty_margin
        return self._margin(t, x)

    def components(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> np.ndarray | None:
        """The subsystems' inequality components, concatenated (for the solver's
        crossing search inside a step)."""
        if self._trivial:
            return None
        return self._components(t, x)

    @property
    def has_margin(self) -> bool:
        return self._has_margin

    @property
    def reads(self) -> frozenset[str]:
        """``{"t"}`` where a member set, an output or an external input reads time (the
        composite's own ``j`` is read by nothing: each subsystem reads its counter,
        which is part of the state)."""
        return self._reads


def _reads_t(plan: WiringPlan, tag: str) -> bool:
    """Whether the composite's set ``tag`` depends on ``t``: a member set of ``(x, u,
    t)`` (its third slot, ``"j"`` in a system's terms), an output map of ``(x, u, t)``
    or more, or an external input ``w(t)``."""
    return (
        any(e.function is not None for e in plan.external)
        or any("j" in getattr(s, tag).reads for s in plan.subsystems)
        or any(
            s.output_map is not None and arity(s.output_map, "output_map", SUBSYSTEM_ARGUMENTS) >= 3
            for s in plan.subsystems
        )
    )


def _compile_system(plan: WiringPlan, code: CompiledPlan) -> HybridSystem:
    """The composite as a :class:`~hybrid.HybridSystem` (semantics in the module docstring)."""
    rates_for, jump, nx = code.rates_for, code.jump, plan.n_continuous
    zeros = np.zeros(len(plan.subsystems))

    def flow_map(x, t, j):
        return np.concatenate((rates_for(x[nx:])(t, x), zeros))

    subs = plan.subsystems
    return HybridSystem(
        flow_map=flow_map,
        jump_map=lambda x, t: jump(t, x),
        flow_set=_CompositeSet(plan, code, "flow_set"),
        jump_set=_CompositeSet(plan, code, "jump_set"),
        state_names=tuple(f"{s.name}.{n}" for s in subs for n in s.state_names)
        + tuple(f"{s.name}.j" for s in subs),
        discrete_states=plan.counter_index,
        jump_counters=tuple(c for k, c in zip(code.reads_counter, plan.counter_index) if not k),
        # the counters are fixed while the composite flows
        continuous_flow=lambda x, j: rates_for(x[nx:]),
    )


@dataclass(frozen=True, eq=False)
class CompositeHybridSystem:
    """Subsystems connected by named signals, simulable as one hybrid system.

    Build it with :func:`interconnect` (same arguments) and pass it to
    :func:`~hybrid.simulate` as it is. The semantics (the HyEQ Toolbox's
    ``CompositeHybridSystem``) are in the module docstring of
    :mod:`hybrid._composite`: ``C`` the intersection of the subsystems' flow
    sets, ``D`` the union of their jump sets, simultaneous jumps of every
    subsystem in its own jump set, one jump counter per subsystem.

    Attributes
    ----------
    plan : WiringPlan
        The layout and wiring, one frozen value (:mod:`hybrid._wiring`).
    system : HybridSystem
        The compiled composite (what :func:`~hybrid.simulate` runs); its state
        is ``[x_1, ..., x_N, j_1, ..., j_N]``.
    connections : Mapping
        ``{"sub.input": "sub.output"}`` as resolved (given or matched by name),
        read-only; external inputs are not in it.
    source : str
        The generated code of every evaluation (:mod:`hybrid._codegen`).
    """

    subsystems: Sequence[HybridSubsystem]
    connections: Sequence[tuple[str, str]] | Mapping[str, str] | None = None
    _: KW_ONLY
    inputs: Mapping[str, Any] | None = None
    plan: WiringPlan = field(init=False, repr=False)
    system: HybridSystem = field(init=False, repr=False)
    _code: CompiledPlan = field(init=False, repr=False)

    def __post_init__(self) -> None:
        plan = plan_wiring(self.subsystems, self.connections, self.inputs)
        code = compile_plan(plan)
        object.__setattr__(self, "plan", plan)
        object.__setattr__(self, "_code", code)
        object.__setattr__(self, "subsystems", plan.subsystems)
        object.__setattr__(self, "connections", plan.connections)
        object.__setattr__(self, "system", _compile_system(plan, code))

    def __hybrid_system__(self) -> HybridSystem:
        """The composite as the :class:`~hybrid.HybridSystem` that :func:`~hybrid.simulate` runs."""
        return self.system

    @property
    def source(self) -> str:
        """The generated code of the composite's evaluations."""
        return self._code.source

    @property
    def names(self) -> tuple[str, ...]:
        """The subsystems' names, in state order."""
        return self.plan.names

    def state_slice(self, name: str) -> slice:
        """Where subsystem ``name``'s state sits in the composite state."""
        return self.plan.state_slices[self._index_of(name)]

    def _index_of(self, name: str) -> int:
        if name not in self.names:
            raise ValueError(
                f"unknown subsystem {name!r}; the subsystems are {', '.join(map(repr, self.names))}"
            )
        return self.names.index(name)

    def initial_state(self, states: Mapping[str, Any] | None = None, *, j0: int = 0) -> np.ndarray:
        """The composite initial state ``[x_1, ..., x_N, j_1, ..., j_N]``.

        ``states`` maps subsystem names to initial states; subsystems not in it
        use their ``initial``. Every counter starts at ``j0``. The maps are
        evaluated once at the result (a jump map only if its jump set holds
        there), so a map returning the wrong shape is reported here by name.

        Raises
        ------
        ValueError
            For an unknown subsystem, a missing initial state, or a state or
            map value of the wrong size.
        """
        states = {} if states is None else dict(states)
        for name in states:
            self._index_of(name)
        parts = []
        for s in self.subsystems:
            value = states.get(s.name, s.initial)
            if value is None:
                if s.n_states:
                    raise ValueError(
                        f"no initial state for subsystem {s.name!r}; give it in "
                        f"initial_state({{{s.name!r}: ...}}) or as HybridSubsystem(initial=...)"
                    )
                value = EMPTY
            x0 = np.array(value, dtype=float).reshape(-1)
            if x0.shape != (s.n_states,):
                raise ValueError(
                    f"the initial state of subsystem {s.name!r} has {x0.size} components; its "
                    f"state has {s.n_states}"
                )
            parts.append(x0)
        x = np.concatenate([*parts, np.full(len(self.subsystems), float(j0))])
        self.check(x)
        return x

    def check(self, x: np.ndarray, t: float = 0.0) -> None:
        """Evaluate every output, flow and jump map at ``x`` and check their sizes.

        A jump map is evaluated only where its jump set holds.

        Raises
        ------
        ValueError
            Naming the subsystem and map whose value has the wrong size.
        """
        x = np.asarray(x, dtype=float)
        if x.shape != (self.plan.n_states,):
            raise ValueError(f"`x` must have shape ({self.plan.n_states},), got {x.shape}")
        self._code.check(t, x)

    def split(self, arc: HybridArc) -> dict[str, HybridArc]:
        """Per-subsystem arcs of a composite arc, each with its own jump counter as ``j``.

        Every arc has all the composite's samples (a composite jump in which a
        subsystem did not jump appears in its arc as two equal samples at the
        same ``(t, j)``), and the dense interpolants where it has them.

        Examples
        --------
        See :func:`interconnect`.
        """
        plan = self.plan
        if arc.n_states != plan.n_states:
            raise ValueError(
                f"the arc has {arc.n_states} state components; this composite has {plan.n_states}"
            )
        return {
            s.name: arc.select(
                plan.state_slices[i],
                j=np.rint(arc.x[:, plan.counter_index[i]]).astype(int),
                state_names=s.state_names,
            )
            for i, s in enumerate(self.subsystems)
        }

    def signal(self, arc: HybridArc, name: str) -> np.ndarray:
        """Signal ``'sub.output'`` or ``'sub.input'`` at every sample of ``arc``.

        Returns an array of shape ``(n_points, size)``.
        """
        slots, sources = self.plan.slots, self.plan.sources
        key = name
        if name.startswith(EXTERNAL) or name not in slots:
            key = sources.get(name, "")
            if key not in slots:
                raise ValueError(
                    f"unknown signal {name!r}; the signals are "
                    f"{', '.join(map(repr, self.plan.signal_names()))}"
                )
        sl = slots[key]
        signals: Callable[[float, np.ndarray], np.ndarray] = self._code.signals
        rows = [signals(t, x)[sl] for x, t in zip(arc.x, arc.t)]
        return np.array(rows).reshape(len(arc), sl.stop - sl.start)


def interconnect(
    subsystems: Sequence[HybridSubsystem],
    connections: Sequence[tuple[str, str]] | Mapping[str, str] | None = None,
    *,
    inputs: Mapping[str, Any] | None = None,
) -> CompositeHybridSystem:
    """Connect hybrid subsystems by named signals (python-control's ``interconnect``).

    Parameters
    ----------
    subsystems
        The :class:`HybridSubsystem` s, with distinct names; the composite state
        is their states in this order, then one jump counter per subsystem.
    connections
        Pairs ``("sub.input", "sub.output")`` (destination first, as in
        python-control) or a mapping ``{"sub.input": "sub.output"}``. ``None``
        connects every input to the output of another subsystem with the same
        signal name.
    inputs
        External inputs: ``{"sub.input": value}``, a constant array or a
        function ``w(t)``. Every input must be connected or listed here.

    Returns
    -------
    CompositeHybridSystem
        For :func:`~hybrid.simulate` as it is, with ``.initial_state``,
        ``.split`` and ``.signal``.

    Raises
    ------
    ValueError
        Naming the signal: unknown subsystems or signals, inputs connected twice
        or not at all, dimension mismatches, algebraic loops through
        feedthrough outputs.

    Examples
    --------
    Two bouncing balls, each with its own jump counter:

    >>> import numpy as np
    >>> from hybrid import HybridSubsystem, Inequalities, interconnect, simulate
    >>> def ball(name, e, h0):
    ...     return HybridSubsystem(
    ...         lambda x: np.array([x[1], -9.81]), lambda x: np.array([0.0, -e * x[1]]),
    ...         Inequalities(lambda x: x[0]), Inequalities(lambda x: np.array([-x[0], -x[1]])),
    ...         name=name, states=("h", "v"), initial=[h0, 0.0])
    >>> pair = interconnect([ball("a", 0.8, 1.0), ball("b", 0.5, 2.0)])
    >>> arc = simulate(pair, pair.initial_state(), (0.0, 1.5), 20)
    >>> arcs = pair.split(arc)
    >>> arcs["a"].n_jumps, arcs["b"].n_jumps, arc.n_jumps
    (2, 2, 4)
    >>> np.round(arcs["b"].jump_times, 4).tolist()
    [0.6386, 1.2771]
    """
    return CompositeHybridSystem(subsystems, connections, inputs=inputs)
