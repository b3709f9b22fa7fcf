"""Hybrid subsystems with inputs and outputs, and their interconnection by named signals.

Conventions
-----------
*Maps.* A subsystem's flow map, jump map and output map take ``x``, ``(x, u)``
or ``(x, u, t)`` (detected from the signature), where ``x`` is the
subsystem's own 1-D state and ``u`` the concatenation of its inputs in the
order they are declared (an empty array when it has none). An output map that
takes ``u`` makes the subsystem *feedthrough* and must be declared so
(``feedthrough=True``); one of ``x`` alone is not.

*Sets.* A subsystem's flow and jump sets are ordinary hybrid sets
(:class:`~hybrid.Inequalities`, :class:`~hybrid.Indicator`, ...) whose
functions take ``x``, ``(x, u)`` or ``(x, u, t)``: the slots that hold
``(t, j)`` for a :class:`~hybrid.HybridSystem` hold ``(u, t)`` here.

*Composite* (the HyEQ Toolbox's ``CompositeHybridSystem`` semantics). The
state is ``[x_1, ..., x_N, j_1, ..., j_N]``: the subsystems' states in the
order given, then one jump counter per subsystem (constant during flows).
Inputs are computed from the outputs in a precomputed order (non-feedthrough
outputs first, then feedthrough ones in dependency order), once per
evaluation.

- ``C`` is the intersection: the composite flows only if every subsystem's
  ``(x_i, u_i)`` is in its ``C_i``; its margin is the minimum of theirs.
- ``D`` is the union: the composite jumps if some ``(x_i, u_i)`` is in its
  ``D_i``; its margin is the maximum of theirs.
- The jump map applies, *simultaneously*, the jump of every subsystem whose
  ``(x_i, u_i)`` is in ``D_i`` at that instant, with the inputs evaluated at
  the pre-jump state, and adds one to those subsystems' counters; the other
  subsystems keep their state and counter. A subsystem that enters its jump
  set *because* another jumped jumps at the next jump of the composite, at
  the same ``t`` (restart rule R3 of :mod:`hybrid._simulate`).
- The composite's own ``j`` counts composite jumps; ``split`` returns arcs
  whose ``j`` is each subsystem's own counter.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from hybrid._arc import HybridArc
from hybrid._layout import as_index
from hybrid._sets import Everywhere, HybridSet, Nowhere, as_set
from hybrid._signature import arity
from hybrid._system import HybridSystem

__all__ = ["CompositeHybridSystem", "HybridSubsystem", "interconnect"]

_EXT = "inputs="  # buffer key prefix of external inputs (cannot clash: names have no '.')
_EMPTY = np.zeros(0)
_EMPTY.flags.writeable = False


def _as_xut(fn: Callable[..., Any] | None, name: str) -> tuple[Callable[..., Any] | None, int]:
    """``fn`` as a function of ``(x, u, t)``, and how many of them it takes."""
    if fn is None:
        return None, 0
    n = arity(fn, name)
    if n == 3:
        return fn, 3
    if n == 2:
        return (lambda x, u, t: fn(x, u)), 2
    return (lambda x, u, t: fn(x)), 1


def _signals(value: object, what: str, owner: str) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """Normalise ``inputs=`` / ``outputs=``: a name, names (size 1 each) or ``{name: size}``."""
    if isinstance(value, str):
        items = [(value, 1)]
    elif isinstance(value, Mapping):
        items = list(value.items())
    elif isinstance(value, Sequence):
        items = [(v, 1) for v in value]
    else:
        raise TypeError(
            f"`{what}` of subsystem {owner!r} must be a name, a sequence of names or a "
            f"mapping name -> size, got {value!r}"
        )
    names, sizes = [], []
    for name, size in items:
        if not isinstance(name, str) or not name or "." in name:
            raise ValueError(
                f"`{what}` of subsystem {owner!r}: signal names must be non-empty strings "
                f"without '.', got {name!r}"
            )
        if not isinstance(size, (int, np.integer)) or size < 1:
            raise ValueError(
                f"`{what}` of subsystem {owner!r}: signal {name!r} must have an integer size "
                f">= 1, got {size!r}"
            )
        names.append(name)
        sizes.append(int(size))
    if len(set(names)) != len(names):
        raise ValueError(f"`{what}` of subsystem {owner!r} has repeated names: {names!r}")
    return tuple(names), tuple(sizes)


@dataclass(frozen=True, eq=False)
class HybridSubsystem:
    r"""A hybrid system with an input ``u`` and an output ``y``.

    .. math::

        \dot x = f(x, u) \quad (x, u) \in C, \qquad
        x^+ = g(x, u) \quad (x, u) \in D, \qquad y = h(x) \text{ or } h(x, u)

    Parameters
    ----------
    flow_map, jump_map
        ``f`` and ``g``, of ``x``, ``(x, u)`` or ``(x, u, t)``. ``None`` means
        ``f = 0`` and ``g = x`` (no dynamics).
    flow_set, jump_set
        Hybrid sets whose functions take ``x``, ``(x, u)`` or ``(x, u, t)``
        (default: flow everywhere, never jump).
    name
        The subsystem's name in the composite (no ``'.'``).
    states
        The state dimension, or the names of the state components.
    inputs, outputs
        Signal names: a name, a sequence of names (each of size 1) or a mapping
        ``{name: size}``. ``u`` is the concatenation of the inputs in this order
        and ``h`` returns the concatenation of the outputs.
    output_map
        ``h`` of ``x`` (or, with ``feedthrough=True``, of ``(x, u)`` or
        ``(x, u, t)``). ``None`` means ``y = x`` (the outputs' total size must
        then be the state dimension).
    feedthrough
        Whether ``y`` depends on ``u`` directly; composites order feedthrough
        outputs by their dependencies and reject algebraic loops.
    initial
        Default initial state, used by
        :meth:`CompositeHybridSystem.initial_state`.

    Examples
    --------
    A continuous plant ``x' = -x + u`` with output ``y = x``:

    >>> import numpy as np
    >>> from hybrid import HybridSubsystem
    >>> plant = HybridSubsystem(lambda x, u: -x + u, name="plant", states=1,
    ...                         inputs="u", outputs="y", initial=[1.0])
    >>> plant.n_states, plant.input_names, plant.output_sizes
    (1, ('u',), (1,))
    """

    flow_map: Callable[..., Any] | None = None
    jump_map: Callable[..., Any] | None = None
    flow_set: HybridSet | Callable[..., Any] = field(default_factory=Everywhere)
    jump_set: HybridSet | Callable[..., Any] = field(default_factory=Nowhere)
    _: KW_ONLY
    name: str = "sys"
    states: int | Sequence[str] = 0
    inputs: str | Sequence[str] | Mapping[str, int] = ()
    outputs: str | Sequence[str] | Mapping[str, int] = ()
    output_map: Callable[..., Any] | None = None
    feedthrough: bool = False
    initial: Sequence[float] | np.ndarray | None = None
    state_names: tuple[str, ...] = field(init=False)
    input_names: tuple[str, ...] = field(init=False)
    input_sizes: tuple[int, ...] = field(init=False)
    output_names: tuple[str, ...] = field(init=False)
    output_sizes: tuple[int, ...] = field(init=False)
    f: Callable[..., Any] | None = field(init=False, repr=False)
    g: Callable[..., Any] | None = field(init=False, repr=False)
    h: Callable[..., Any] | None = field(init=False, repr=False)

    def __post_init__(self) -> None:
        name = self.name
        if not isinstance(name, str) or not name or "." in name:
            raise ValueError(f"`name` must be a non-empty string without '.', got {name!r}")
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        if isinstance(self.states, (int, np.integer)):
            if self.states < 0:
                raise ValueError(f"`states` of subsystem {name!r} must be >= 0, got {self.states}")
            state_names = tuple(f"x{k}" for k in range(int(self.states)))
        else:
            state_names = tuple(self.states)
            if not all(isinstance(s, str) for s in state_names) or len(set(state_names)) != len(
                state_names
            ):
                raise ValueError(
                    f"`states` of subsystem {name!r} must be an integer or distinct names, "
                    f"got {self.states!r}"
                )
        set_("state_names", state_names)
        set_("states", len(state_names))
        in_names, in_sizes = _signals(self.inputs, "inputs", name)
        out_names, out_sizes = _signals(self.outputs, "outputs", name)
        set_("input_names", in_names)
        set_("input_sizes", in_sizes)
        set_("output_names", out_names)
        set_("output_sizes", out_sizes)
        set_("inputs", MappingProxyType(dict(zip(in_names, in_sizes))))
        set_("outputs", MappingProxyType(dict(zip(out_names, out_sizes))))
        f, _ = _as_xut(self.flow_map, f"flow_map of subsystem {name!r}")
        g, _ = _as_xut(self.jump_map, f"jump_map of subsystem {name!r}")
        h, h_arity = _as_xut(self.output_map, f"output_map of subsystem {name!r}")
        set_("f", f)
        set_("g", g)
        if h is None and out_names:
            if sum(out_sizes) != len(state_names):
                raise ValueError(
                    f"subsystem {name!r} has no `output_map`, so y = x, but its outputs have "
                    f"{sum(out_sizes)} components and its state {len(state_names)}; give an "
                    "output_map"
                )
            h = lambda x, u, t: x  # noqa: E731
        if h is not None and not out_names:
            raise ValueError(f"subsystem {name!r} has an `output_map` but no `outputs`")
        if h_arity >= 2 and not self.feedthrough:
            raise ValueError(
                f"the output_map of subsystem {name!r} takes u, so y depends on the input "
                "directly; declare feedthrough=True"
            )
        set_("h", h)
        set_("feedthrough", bool(self.feedthrough))
        set_("flow_set", as_set(self.flow_set, f"flow_set of subsystem {name!r}"))
        set_("jump_set", as_set(self.jump_set, f"jump_set of subsystem {name!r}"))
        if self.initial is not None:
            x0 = np.array(self.initial, dtype=float).reshape(-1)
            if x0.shape != (len(state_names),):
                raise ValueError(
                    f"`initial` of subsystem {name!r} has {x0.size} components for a state of "
                    f"dimension {len(state_names)}"
                )
            x0.flags.writeable = False
            set_("initial", x0)

    @property
    def n_states(self) -> int:
        """Dimension of the state."""
        return len(self.state_names)

    @property
    def n_inputs(self) -> int:
        """Total size of ``u``."""
        return sum(self.input_sizes)

    @property
    def n_outputs(self) -> int:
        """Total size of ``y``."""
        return sum(self.output_sizes)


# -- the composite ----------------------------------------------------------------------
class _CompositeFlowSet(HybridSet):
    """``C = {x : (x_i, u_i) in C_i for every i}``; margin ``min_i m_i``."""

    def __init__(self, composite: CompositeHybridSystem, active: list[int]) -> None:
        self._c = composite
        self._active = [
            (composite._x_slices[i], composite.subsystems[i].flow_set, i) for i in active
        ]
        self._has_margin = all(s.has_margin for _, s, _ in self._active)

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        us = self._c._inputs(x, t)
        return all(s.contains(x[sl], us[i], t) for sl, s, i in self._active)

    @property
    def has_margin(self) -> bool:
        return self._has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        us = self._c._inputs(x, t)
        return min((s.margin(x[sl], us[i], t) for sl, s, i in self._active), default=math.inf)

    @property
    def is_everywhere(self) -> bool:
        return not self._active


class _CompositeJumpSet(HybridSet):
    """``D = {x : (x_i, u_i) in D_i for some i}``; margin ``max_i m_i``."""

    def __init__(self, composite: CompositeHybridSystem, active: list[int]) -> None:
        self._c = composite
        self._active = [
            (composite._x_slices[i], composite.subsystems[i].jump_set, i) for i in active
        ]
        self._has_margin = all(s.has_margin for _, s, _ in self._active)

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        us = self._c._inputs(x, t)
        return any(s.contains(x[sl], us[i], t) for sl, s, i in self._active)

    @property
    def has_margin(self) -> bool:
        return self._has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        us = self._c._inputs(x, t)
        return max((s.margin(x[sl], us[i], t) for sl, s, i in self._active), default=-math.inf)

    @property
    def is_nowhere(self) -> bool:
        return not self._active


def _parse_ref(ref: object, where: str, subs: dict[str, HybridSubsystem], kind: str):
    if not isinstance(ref, str) or ref.count(".") != 1:
        raise ValueError(f"{where}: signals are named 'subsystem.signal', got {ref!r}")
    sub, sig = ref.split(".")
    if sub not in subs:
        raise ValueError(
            f"{where}: unknown subsystem {sub!r} in {ref!r}; the subsystems are "
            f"{', '.join(map(repr, subs))}"
        )
    names = subs[sub].input_names if kind == "input" else subs[sub].output_names
    if sig not in names:
        have = ", ".join(map(repr, names)) or "none"
        raise ValueError(
            f"{where}: subsystem {sub!r} has no {kind} {sig!r} (in {ref!r}); its {kind}s are {have}"
        )
    return sub, sig


@dataclass(frozen=True, eq=False)
class CompositeHybridSystem:
    """Subsystems connected by named signals, simulable as one :class:`~hybrid.HybridSystem`.

    Build it with :func:`interconnect` (same arguments). The semantics (the
    HyEQ Toolbox's ``CompositeHybridSystem``) are in the module docstring of
    :mod:`hybrid._interconnect`: ``C`` the intersection of the subsystems'
    flow sets, ``D`` the union of their jump sets, simultaneous jumps of every
    subsystem in its own jump set, one jump counter per subsystem.

    Attributes
    ----------
    system : HybridSystem
        The composite, for :func:`~hybrid.simulate`; its state is
        ``[x_1, ..., x_N, j_1, ..., j_N]``.
    connections : Mapping
        ``{"sub.input": "sub.output"}`` as resolved (given or matched by name),
        read-only; external inputs are not in it.
    """

    subsystems: Sequence[HybridSubsystem]
    connections: Sequence[tuple[str, str]] | Mapping[str, str] | None = None
    _: KW_ONLY
    inputs: Mapping[str, Any] | None = None
    system: HybridSystem = field(init=False, repr=False)

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        subs = tuple(self.subsystems)
        if not subs or not all(isinstance(s, HybridSubsystem) for s in subs):
            raise TypeError(
                f"`subsystems` must be a non-empty sequence of HybridSubsystem, got {subs!r}"
            )
        names = [s.name for s in subs]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"subsystem names must be distinct; repeated: {repeated!r}")
        by_name = dict(zip(names, subs))
        set_("subsystems", subs)
        index = {n: i for i, n in enumerate(names)}

        # state layout
        slices, k = [], 0
        for s in subs:
            slices.append(slice(k, k + s.n_states))
            k += s.n_states
        self_n_x = k
        set_("_x_slices", slices)
        set_("_counter_index", list(range(self_n_x, self_n_x + len(subs))))
        set_("_n", self_n_x + len(subs))

        # signal buffer: every output, then every exogenous input
        out_slot: dict[str, slice] = {}
        pos = 0
        for s in subs:
            for sig, size in zip(s.output_names, s.output_sizes):
                out_slot[f"{s.name}.{sig}"] = slice(pos, pos + size)
                pos += size

        # connections
        conn = self._resolve_connections(by_name)
        exo = {} if self.inputs is None else dict(self.inputs)
        exo_steps, template_fill = [], []
        for ref, value in exo.items():
            sub, sig = _parse_ref(ref, "`inputs`", by_name, "input")
            if ref in conn:
                raise ValueError(
                    f"input {ref!r} is both connected (to {conn[ref]!r}) and listed in `inputs`"
                )
            size = by_name[sub].inputs[sig]
            sl = slice(pos, pos + size)
            pos += size
            out_slot[_EXT + ref] = sl
            conn[ref] = _EXT + ref
            if callable(value):
                exo_steps.append((sl, value, ref, size))
            else:
                v = np.array(value, dtype=float).reshape(-1)
                if v.shape != (size,):
                    raise ValueError(
                        f"`inputs`: the value of {ref!r} has {v.size} components; the input has "
                        f"{size}"
                    )
                template_fill.append((sl, v))
        for s in subs:
            for sig in s.input_names:
                if f"{s.name}.{sig}" not in conn:
                    raise ValueError(
                        f"input {sig!r} of subsystem {s.name!r} is not connected; connect it or "
                        f"list it in inputs="
                    )
        set_(
            "connections",
            MappingProxyType({k: v for k, v in conn.items() if not v.startswith(_EXT)}),
        )
        set_("_out_slot", out_slot)
        set_("_conn_all", dict(conn))
        template = np.zeros(pos)
        for sl, v in template_fill:
            template[sl] = v
        set_("_template", template)
        set_("_exo_steps", tuple((sl, fn) for sl, fn, _, _ in exo_steps))
        set_("_exo_checks", tuple((fn, ref, size) for _, fn, ref, size in exo_steps))

        # each subsystem's u as one index into the buffer
        in_index = []
        for s in subs:
            idx: list[int] = []
            for sig in s.input_names:
                sl = out_slot[conn[f"{s.name}.{sig}"]]
                idx.extend(range(sl.start, sl.stop))
            in_index.append(as_index(idx) if idx else None)
        set_("_in_index", in_index)

        # evaluation order: non-feedthrough outputs, then feedthrough in dependency order
        order = self._evaluation_order(subs, conn, index)
        plan = []
        for i in order:
            s = subs[i]
            osl = slice(
                out_slot[f"{s.name}.{s.output_names[0]}"].start,
                out_slot[f"{s.name}.{s.output_names[-1]}"].stop,
            )
            plan.append((slices[i], osl, s.h, in_index[i]))
        set_("_plan", tuple(plan))
        set_("_plan_index", tuple(order))

        flows = tuple(
            (slices[i], s.f, in_index[i], i)
            for i, s in enumerate(subs)
            if s.f is not None and s.n_states
        )
        set_("_flows", flows)
        set_(
            "_jumps",
            tuple(
                (slices[i], s.jump_set, s.g, self._counter_index[i], i)
                for i, s in enumerate(subs)
                if not s.jump_set.is_nowhere
            ),
        )
        c_active = [i for i, s in enumerate(subs) if not s.flow_set.is_everywhere]
        d_active = [i for i, s in enumerate(subs) if not s.jump_set.is_nowhere]
        state_names = tuple(f"{s.name}.{n}" for s in subs for n in s.state_names) + tuple(
            f"{s.name}.j" for s in subs
        )
        rates = _compile_rates(self)
        zeros = np.zeros(len(subs))

        def flow_map(x, t, j):
            return np.concatenate((rates(t, x), zeros))

        set_(
            "system",
            HybridSystem(
                flow_map=flow_map,
                jump_map=self._jump_map,
                flow_set=_CompositeFlowSet(self, c_active),
                jump_set=_CompositeJumpSet(self, d_active),
                state_names=state_names,
                discrete_states=tuple(self._counter_index),
                # the subsystems' flows never read the counters
                continuous_flow=lambda x, j: rates,
            ),
        )

    # -- construction helpers ------------------------------------------------------
    def _resolve_connections(self, by_name: dict[str, HybridSubsystem]) -> dict[str, str]:
        conn: dict[str, str] = {}
        given = self.connections
        if given is None:
            # match each input to the one output of the same signal name (python-control's
            # implicit interconnection); skipped when the name is an external input
            external = set(self.inputs or ())
            producers: dict[str, list[str]] = {}
            for s in by_name.values():
                for sig in s.output_names:
                    producers.setdefault(sig, []).append(f"{s.name}.{sig}")
            for s in by_name.values():
                for sig in s.input_names:
                    ref = f"{s.name}.{sig}"
                    if ref in external:
                        continue
                    found = [p for p in producers.get(sig, []) if not p.startswith(f"{s.name}.")]
                    if len(found) > 1:
                        raise ValueError(
                            f"input {ref!r} matches several outputs by name ({', '.join(found)}); "
                            "give `connections` explicitly"
                        )
                    if found:
                        conn[ref] = found[0]
        else:
            pairs = list(given.items()) if isinstance(given, Mapping) else list(given)
            for k, pair in enumerate(pairs):
                if not (isinstance(pair, (tuple, list)) and len(pair) == 2):
                    raise ValueError(
                        f"connection {k} must be a pair ('sub.input', 'sub.output'), got {pair!r}"
                    )
                dest, src = pair
                where = f"connection {k} {tuple(pair)!r}"
                _parse_ref(dest, where, by_name, "input")
                _parse_ref(src, where, by_name, "output")
                if dest in conn:
                    raise ValueError(
                        f"input {dest!r} is connected twice (to {conn[dest]!r} and {src!r})"
                    )
                conn[dest] = src
        for dest, src in conn.items():
            (ds, dg), (ss, sg) = dest.split("."), src.split(".")
            n_in, n_out = by_name[ds].inputs[dg], by_name[ss].outputs[sg]
            if n_in != n_out:
                raise ValueError(
                    f"dimension mismatch connecting {src!r} to {dest!r}: output {src!r} has "
                    f"{n_out} component(s), input {dest!r} has {n_in}"
                )
        return conn

    @staticmethod
    def _evaluation_order(subs, conn, index) -> list[int]:
        with_out = [i for i, s in enumerate(subs) if s.h is not None]
        order = [i for i in with_out if not subs[i].feedthrough]
        pending = [i for i in with_out if subs[i].feedthrough]
        deps, external = {}, _external(conn)
        for i in pending:
            s = subs[i]
            sources = (conn[f"{s.name}.{sig}"] for sig in s.input_names)
            deps[i] = {index[src.split(".")[0]] for src in sources if src not in external}
        done = set(order)
        while pending:
            ready = [i for i in pending if deps[i] <= done]
            if not ready:
                raise ValueError(
                    "algebraic loop through feedthrough outputs: "
                    + _describe_loop(subs, conn, index, pending, deps)
                    + "; break it with a subsystem whose output does not depend on its input"
                )
            for i in ready:
                order.append(i)
                done.add(i)
                pending.remove(i)
        return order

    # -- evaluation (kept lean: no dicts, no signature inspection) ------------------------
    def _buffer(self, x: np.ndarray, t: float) -> np.ndarray:
        """Every signal at ``(x, t)``: outputs in evaluation order, then external inputs."""
        buf = self._template.copy()
        for sl, fn in self._exo_steps:
            buf[sl] = fn(t)
        for xsl, osl, h, idx in self._plan:
            buf[osl] = h(x[xsl], buf[idx] if idx is not None else _EMPTY, t)
        return buf

    def _inputs(self, x: np.ndarray, t: float) -> list[np.ndarray]:
        buf = self._buffer(x, t)
        return [buf[idx] if idx is not None else _EMPTY for idx in self._in_index]

    def _jump_map(self, x: np.ndarray, t: float) -> np.ndarray:
        us = self._inputs(x, t)
        out = np.array(x, dtype=float)
        for xsl, D, g, k, i in self._jumps:
            xi, ui = x[xsl], us[i]
            if D.contains(xi, ui, t):
                if g is not None:
                    out[xsl] = g(xi, ui, t)
                out[k] += 1.0
        return out

    # -- public helpers ---------------------------------------------------------------
    @property
    def names(self) -> tuple[str, ...]:
        """The subsystems' names, in state order."""
        return tuple(s.name for s in self.subsystems)

    def state_slice(self, name: str) -> slice:
        """Where subsystem ``name``'s state sits in the composite state."""
        return self._x_slices[self._index_of(name)]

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
                value = _EMPTY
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

        Raises
        ------
        ValueError
            Naming the subsystem and map whose value has the wrong size.
        """
        x = np.asarray(x, dtype=float)
        for fn, ref, size in self._exo_checks:
            v = np.asarray(fn(t), dtype=float)
            if v.shape != (size,):
                raise ValueError(
                    f"`inputs`: {ref!r} returned shape {v.shape}; the input has size {size}"
                )
        buf = self._template.copy()
        for (xsl, osl, h, idx), i in zip(self._plan, self._plan_index):
            s = self.subsystems[i]
            y = np.asarray(h(x[xsl], buf[idx] if idx is not None else _EMPTY, t), dtype=float)
            if y.shape != (osl.stop - osl.start,):
                raise ValueError(
                    f"the output_map of subsystem {s.name!r} returned shape {y.shape}; its outputs "
                    f"{s.output_names} have {s.n_outputs} components"
                )
            buf[osl] = y
        us = [buf[idx] if idx is not None else _EMPTY for idx in self._in_index]
        for i, s in enumerate(self.subsystems):
            xi = x[self._x_slices[i]]
            in_d = s.jump_set.contains(xi, us[i], t)  # g is checked only where it applies
            for what, fn in (("flow_map", s.f), ("jump_map", s.g if in_d else None)):
                if fn is None:
                    continue
                v = np.asarray(fn(xi, us[i], t), dtype=float)
                if v.shape != (s.n_states,):
                    raise ValueError(
                        f"the {what} of subsystem {s.name!r} returned shape {v.shape} for a state "
                        f"of dimension {s.n_states}"
                    )

    def split(self, arc: HybridArc) -> dict[str, HybridArc]:
        """Per-subsystem arcs of a composite arc, each with its own jump counter as ``j``.

        Every arc has all the composite's samples (a composite jump in which a
        subsystem did not jump appears in its arc as two equal samples at the
        same ``(t, j)``), and the dense interpolants where it has them.

        Examples
        --------
        See :func:`interconnect`.
        """
        if arc.n_states != self._n:
            raise ValueError(
                f"the arc has {arc.n_states} state components; this composite has {self._n}"
            )
        return {
            s.name: arc.select(
                self._x_slices[i],
                j=np.rint(arc.x[:, self._counter_index[i]]).astype(int),
                state_names=s.state_names,
            )
            for i, s in enumerate(self.subsystems)
        }

    def _signal_names(self) -> list[str]:
        return [k.removeprefix(_EXT) for k in self._out_slot] + list(self.connections)

    def signal(self, arc: HybridArc, name: str) -> np.ndarray:
        """Signal ``'sub.output'`` or ``'sub.input'`` at every sample of ``arc``.

        Returns an array of shape ``(n_points, size)``.
        """
        if name not in self._out_slot or name.startswith(_EXT):
            if name in self.connections:
                name = self.connections[name]
            elif _EXT + name in self._out_slot:
                name = _EXT + name
            else:
                raise ValueError(
                    f"unknown signal {name!r}; the signals are "
                    f"{', '.join(map(repr, self._signal_names()))}"
                )
        sl = self._out_slot[name]
        rows = [self._buffer(x, t)[sl] for x, t in zip(arc.x, arc.t)]
        return np.array(rows).reshape(len(arc), sl.stop - sl.start)


def _call(fn_name: str, n_args: int, x: str, u: str) -> str:
    """The call of a user map written with the arguments it takes (no adapter)."""
    return f"{fn_name}({', '.join((x, u, 't')[:n_args])})"


def _compile_rates(c: CompositeHybridSystem) -> Callable[[float, np.ndarray], np.ndarray]:
    """The rates of the subsystems' states ``x_1, ..., x_N`` (the composite's flow map
    without the counters) as straight-line code ``rates(t, x)``, generated once.

    The flow map is the hot path (several calls per solver step), so instead
    of walking the signal buffer it is written out like a hand-composed
    right-hand side: each output is a local array, each input the source's
    array (a slice of it, or a concatenation for several signals), each user
    map called with the arguments it takes. It reads only the subsystems'
    states, so it takes the composite state or just its first part. The
    source is kept in ``c._flow_source``; sets, jumps and ``signal`` use the
    buffer.
    """
    subs, conn = c.subsystems, c._conn_all
    ns: dict[str, Any] = {
        "zeros": np.zeros,
        "asarray": np.asarray,
        "EMPTY": _EMPTY,
        "concatenate": np.concatenate,
    }
    lines = ["def rates(t, x):"]
    region: list[tuple[slice, str]] = []  # buffer slot range -> local array holding it
    for k, s in enumerate(subs):
        if s.output_names:
            first, last = (
                c._out_slot[f"{s.name}.{n}"] for n in (s.output_names[0], s.output_names[-1])
            )
            region.append((slice(first.start, last.stop), f"y{k}"))
    for m, (sl, fn) in enumerate(c._exo_steps):
        ns[f"w{m}"] = fn
        lines.append(f"    e{m} = asarray(w{m}(t), dtype=float)")
        region.append((sl, f"e{m}"))
    called = [sl for sl, _ in c._exo_steps]
    constants = [c._out_slot[key] for key in conn.values() if key.startswith(_EXT)]
    for m, sl in enumerate(sl for sl in constants if sl not in called):
        ns[f"k{m}"] = c._template[sl].copy()  # a constant external input
        region.append((sl, f"k{m}"))

    def source(sl: slice) -> str:
        for r, name in region:
            if r.start <= sl.start and sl.stop <= r.stop:
                if (sl.start, sl.stop) == (r.start, r.stop):
                    return name
                return f"{name}[{sl.start - r.start}:{sl.stop - r.start}]"
        raise AssertionError(f"no source for buffer slots {sl}")  # pragma: no cover

    def inputs(s: HybridSubsystem) -> str:
        parts = [source(c._out_slot[conn[f"{s.name}.{sig}"]]) for sig in s.input_names]
        if not parts:
            return "EMPTY"
        return parts[0] if len(parts) == 1 else f"concatenate(({', '.join(parts)},))"

    def span(k: int) -> str:
        return f"{c._x_slices[k].start}:{c._x_slices[k].stop}"

    def state(k: int) -> str:
        return f"x{k}" if subs[k].n_states else "EMPTY"

    lines += [f"    x{k} = x[{span(k)}]" for k, s in enumerate(subs) if s.n_states]

    for k in c._plan_index:
        s = subs[k]
        if s.output_map is None:
            lines.append(f"    y{k} = {state(k)}")
            continue
        ns[f"h{k}"] = s.output_map
        n = arity(s.output_map, "output_map")
        u = inputs(s) if n >= 2 else "EMPTY"
        lines.append(f"    y{k} = asarray({_call(f'h{k}', n, state(k), u)}, dtype=float)")
    lines.append(f"    out = zeros({c._counter_index[0]})")
    for k, s in enumerate(subs):
        if s.flow_map is None or not s.n_states:
            continue
        ns[f"f{k}"] = s.flow_map
        n = arity(s.flow_map, "flow_map")
        u = inputs(s) if n >= 2 else "EMPTY"
        lines.append(f"    out[{span(k)}] = {_call(f'f{k}', n, state(k), u)}")
    lines.append("    return out")
    source_code = "\n".join(lines)
    exec(compile(source_code, f"<composite flow map of {', '.join(c.names)}>", "exec"), ns)
    object.__setattr__(c, "_flow_source", source_code)
    return ns["rates"]


def _external(conn: dict[str, str]) -> set[str]:
    """The buffer keys of the external inputs."""
    return {v for v in conn.values() if v.startswith(_EXT)}


def _describe_loop(subs, conn, index, pending, deps) -> str:
    """A cycle among the ``pending`` feedthrough subsystems, as signal names."""
    start = pending[0]
    path, seen = [start], {start}
    node = start
    while True:
        nxt = next(d for d in sorted(deps[node]) if d in pending)
        if nxt in seen:
            cycle = [*path[path.index(nxt) :], nxt]
            break
        path.append(nxt)
        seen.add(nxt)
        node = nxt
    # cycle lists consumers then their producer; write it in signal-flow order
    cycle = cycle[::-1]
    parts = []
    for a, b in itertools.pairwise(cycle):
        sa, sb = subs[a], subs[b]
        for sig in sb.input_names:
            src = conn[f"{sb.name}.{sig}"]
            if src.split(".")[0] == sa.name:
                parts.append(f"{src} -> {sb.name}.{sig}")
                break
    return ", ".join(parts)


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
        With ``.system`` for :func:`~hybrid.simulate`, ``.initial_state``,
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
    >>> arc = simulate(pair.system, pair.initial_state(), (0.0, 1.5), 20)
    >>> arcs = pair.split(arc)
    >>> arcs["a"].n_jumps, arcs["b"].n_jumps, arc.n_jumps
    (2, 2, 4)
    >>> np.round(arcs["b"].jump_times, 4).tolist()
    [0.6386, 1.2771]
    """
    return CompositeHybridSystem(subsystems, connections, inputs=inputs)
