"""Straight-line code for a composite, written from its :class:`~hybrid._wiring.WiringPlan`.

Every evaluation of a composite (its flow map, jump map, flow and jump sets,
the size checks and the signal read-out) starts the same way: read each
subsystem's state ``x_k`` (and, where a map takes it, its counter ``j_k``),
evaluate the outputs ``y_k`` in the plan's order, and form each input ``u_k``
from the slots it reads. :func:`compile_plan` writes that preamble once, as
code, and each evaluation as a function after it, as a hand-composed
right-hand side would be written: each output a local array, each input the
source's array (a slice of it, or a concatenation for several signals), each
user map called with the arguments it takes. There is no other evaluator,
so a change of semantics is a change here or in the plan.

The flow map is the hot path (several calls per solver step); it reads only
the subsystems' states and takes the counters once per flow (they are
constant while the composite flows). The source is registered in
:mod:`linecache`, so tracebacks through it show its lines; it is kept in
:attr:`CompiledPlan.source`.
"""

from __future__ import annotations

import itertools
import linecache
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid._options import BOUNDARY_TOL
from hybrid._reducer import INTERSECTION, UNION, Reducer
from hybrid._signature import SUBSYSTEM_ARGUMENTS, arity
from hybrid._subsystem import EMPTY
from hybrid._wiring import WiringPlan

__all__ = ["SETS", "CompiledPlan", "compile_plan"]

_FILES = itertools.count()
#: The generated code's names of subsystem ``k``'s maps: ``f{k}``, ``g{k}``, ``h{k}``.
_PREFIX = {"flow_map": "f", "jump_map": "g", "output_map": "h"}


#: The composite's sets: the subsystems' flow sets intersected, their jump sets united.
SETS = {"flow_set": INTERSECTION, "jump_set": UNION}


@dataclass(frozen=True, eq=False)
class CompiledPlan:
    """The generated evaluations of a composite (see the module docstring).

    Attributes
    ----------
    rates_for : callable
        ``rates_for(counters)`` returns ``rates(t, x)``, the rates of
        ``[x_1, ..., x_N]`` at those counters (``x`` may be the composite
        state or its first part).
    jump : callable
        ``jump(t, x)``: the composite's jump map.
    contains, margin, components : dict
        ``contains[attribute](t, x)``, ``margin[attribute](t, x)`` and
        ``components[attribute](t, x)`` (the members' inequality components,
        concatenated; ``None`` when none has any) for ``attribute``
        ``"flow_set"`` and ``"jump_set"`` (absent when no subsystem restricts
        the set).
    check : callable
        ``check(t, x)``: every map evaluated, its shape checked.
    signals : callable
        ``signals(t, x)``: the vector of all slots.
    reads_counter : tuple of bool
        For each subsystem, whether its jump map or output map reads its jump
        counter ``j_k``.
    source : str
        The generated code.
    """

    rates_for: Callable[[np.ndarray], Callable[[float, np.ndarray], np.ndarray]]
    jump: Callable[[float, np.ndarray], np.ndarray]
    contains: dict[str, Callable[[float, np.ndarray], bool]]
    margin: dict[str, Callable[[float, np.ndarray], float]]
    components: dict[str, Callable[[float, np.ndarray], np.ndarray | None]]
    check: Callable[[float, np.ndarray], None]
    signals: Callable[[float, np.ndarray], np.ndarray]
    reads_counter: tuple[bool, ...]
    source: str


def _joined(parts: tuple) -> np.ndarray | None:
    """The members' component arrays as one (``None`` where no member has any)."""
    present = [p for p in parts if p is not None]
    return np.concatenate(present) if present else None


def _checked(value: Any, size: int, what: str, tail: str) -> np.ndarray:
    """``value`` as a float array of shape ``(size,)``, or a ValueError naming ``what``."""
    v = np.asarray(value, dtype=float)
    if v.shape != (size,):
        raise ValueError(f"{what} returned shape {v.shape}{tail}")
    return v


class _Writer:
    """The preamble and per-subsystem expressions of one plan."""

    def __init__(self, plan: WiringPlan, ns: dict[str, Any]) -> None:
        self.plan, self.ns = plan, ns
        self.subs = plan.subsystems
        self.messages = itertools.count()
        self.arity: dict[tuple[str, int], int] = {}
        for k, s in enumerate(self.subs):
            for what in ("flow_map", "jump_map", "output_map"):
                fn = getattr(s, what)
                if fn is not None:
                    self.arity[what, k] = arity(fn, what, SUBSYSTEM_ARGUMENTS)
                    ns[f"{_PREFIX[what]}{k}"] = fn
        # slot range -> the local array holding it
        self.region: list[tuple[slice, str]] = []
        for k, s in enumerate(self.subs):
            if s.output_names:
                self.region.append((plan.output_slots(k), f"y{k}"))
        for m, e in enumerate(plan.external):
            self.region.append((e.slots, f"e{m}"))
            ns[f"w{m}" if e.function is not None else f"e{m}"] = (
                e.function if e.function is not None else e.value
            )

    def takes_j(self, k: int, maps: tuple[str, ...]) -> bool:
        return any(self.arity.get((what, k), 0) == 4 for what in maps)

    def _source(self, sl: slice) -> str:
        for r, name in self.region:
            if r.start <= sl.start and sl.stop <= r.stop:
                if (sl.start, sl.stop) == (r.start, r.stop):
                    return name
                return f"{name}[{sl.start - r.start}:{sl.stop - r.start}]"
        raise AssertionError(f"no source for slots {sl}")  # pragma: no cover

    def u(self, k: int) -> str:
        parts = [self._source(sl) for sl in self.plan.input_slots(k)]
        if not parts:
            return "EMPTY"
        return parts[0] if len(parts) == 1 else f"concatenate(({', '.join(parts)},))"

    def x(self, k: int) -> str:
        return f"x{k}" if self.subs[k].n_states else "EMPTY"

    def call(self, what: str, k: int) -> str:
        """The call of a user map written with the arguments it takes (no adapter)."""
        n = self.arity[what, k]
        args = (self.x(k), self.u(k) if n >= 2 else "", "t", f"j{k}")[:n]
        return f"{_PREFIX[what]}{k}({', '.join(args)})"

    def checked(self, expr: str, size: int, what: str, tail: str, check: bool) -> str:
        if not check:
            return f"asarray({expr}, dtype=float)"
        key = f"message{next(self.messages)}"
        self.ns[key] = (what, tail)
        return f"chk({expr}, {size}, *{key})"

    def preamble(self, *, check: bool, counters: str | None = "x", maps=None) -> list[str]:
        """Lines reading the states (and counters), the external inputs and the outputs.

        ``counters`` is the array the counters are read from (``None``: they
        are bound outside); ``maps`` the maps whose ``j`` is needed (all).
        """
        plan, subs = self.plan, self.subs
        maps = maps or ("flow_map", "jump_map", "output_map")
        lines = [
            f"    x{k} = x[{sl.start}:{sl.stop}]"
            for k, (s, sl) in enumerate(zip(subs, plan.state_slices))
            if s.n_states
        ]
        if counters is not None:
            lines += [
                f"    j{k} = int({counters}[{plan.counter_index[k]}] + 0.5)"
                for k in range(len(subs))
                if self.takes_j(k, maps)
            ]
        for m, e in enumerate(plan.external):
            if e.function is not None:
                tail = f"; the input has size {e.slots.stop - e.slots.start}"
                value = self.checked(
                    f"w{m}(t)", e.slots.stop - e.slots.start, f"`inputs`: {e.ref!r}", tail, check
                )
                lines.append(f"    e{m} = {value}")
        for k in plan.order:
            s = subs[k]
            if s.output_map is None:
                lines.append(f"    y{k} = {self.x(k)}")
                continue
            tail = f"; its outputs {s.output_names} have {s.n_outputs} components"
            what = f"the output_map of subsystem {s.name!r}"
            value = self.checked(self.call("output_map", k), s.n_outputs, what, tail, check)
            lines.append(f"    y{k} = {value}")
        return lines

    def state_map(self, what: str, k: int, check: bool) -> str:
        s = self.subs[k]
        expr = self.call(what, k)
        if not check:
            return expr
        tail = f" for a state of dimension {s.n_states}"
        return self.checked(expr, s.n_states, f"the {what} of subsystem {s.name!r}", tail, True)


def _rates(w: _Writer) -> list[str]:
    plan, subs = w.plan, w.subs
    flows = [k for k, s in enumerate(subs) if s.flow_map is not None and s.n_states]
    body = w.preamble(check=False, counters=None, maps=("flow_map", "output_map"))
    body.append(f"    out = zeros({plan.n_continuous})")
    for k in flows:
        sl = plan.state_slices[k]
        body.append(f"    out[{sl.start}:{sl.stop}] = {w.call('flow_map', k)}")
    body.append("    return out")
    bound = [k for k in range(len(subs)) if w.takes_j(k, ("flow_map", "output_map"))]
    if not bound:  # the counters do not matter: one function for every flow
        return ["def rates(t, x):", *body, "", "def rates_for(c):", "    return rates"]
    counters = [f"    j{k} = int(c[{k}] + 0.5)" for k in bound]
    return (
        ["def rates_for(c):", *counters, "    def rates(t, x):"]
        + ["    " + line for line in body]
        + ["    return rates"]
    )


def _jump(w: _Writer, check: bool) -> list[str]:
    """The jump map: every subsystem whose jump set holds within the default
    ``boundary_tol`` of :func:`~hybrid.simulate` (its margin ``>= -GRAZE``; membership
    for a set without a margin) jumps, from the pre-jump inputs. That is the solver's
    own rule for jumping (D's margin, the largest of theirs, within the tolerance), so
    a jump set of measure zero reached a rounding error short jumps beside one that
    holds exactly. Where none is within it (``simulate`` given a larger
    ``boundary_tol``), those of the largest jump-set margin jump. The check
    (``check_jump``, run once on the initial state) calls the jump maps of the
    subsystems in their jump sets only."""
    plan, subs = w.plan, w.subs
    name = "check_jump" if check else "jump"
    jumping = [k for k, s in enumerate(subs) if not s.jump_set.is_nowhere]
    if not jumping:
        return [f"def {name}(t, x):", "    return array(x, dtype=float)"]
    preamble = w.preamble(check=check, maps=("jump_map", "output_map"))
    lines = [f"def {name}(t, x):", *preamble, "    out = array(x, dtype=float)"]
    graded = [] if check else [k for k in jumping if subs[k].jump_set.has_margin]
    if graded:
        for k in graded:
            w.ns[f"Dm{k}"] = subs[k].jump_set.margin
        margins = ", ".join(f"Dm{k}({w.x(k)}, {w.u(k)}, t)" for k in graded)
        lines.append(f"    margins = ({margins},)")
    lines += [] if check else ["    hit = False"]

    def take(k: int, indent: str) -> list[str]:
        s, body = subs[k], []
        if s.jump_map is not None and s.n_states:
            sl = plan.state_slices[k]
            body.append(f"out[{sl.start}:{sl.stop}] = {w.state_map('jump_map', k, check)}")
        body.append(f"out[{plan.counter_index[k]}] += 1.0")
        return [indent + line for line in body]

    for k in jumping:
        hit = [] if check else ["        hit = True"]
        if k in graded:
            condition = f"margins[{graded.index(k)}] >= -GRAZE"
        else:
            w.ns[f"D{k}"] = subs[k].jump_set.contains
            condition = f"D{k}({w.x(k)}, {w.u(k)}, t)"
        lines += [f"    if {condition}:", *hit, *take(k, " " * 8)]
    if graded:
        lines += ["    if not hit:", "        floor = max(margins)"]
        for i, k in enumerate(graded):
            lines += [f"        if margins[{i}] >= floor:", *take(k, " " * 12)]
    return [*lines, "    return out"]


def _sets(w: _Writer, tag: str, reducer: Reducer) -> list[str]:
    """``contains`` and ``margin`` of the composite's set ``tag`` (``"flow_set"`` or
    ``"jump_set"``), the subsystems' combined by ``reducer``; nothing when no subsystem
    restricts it."""
    sets = [getattr(s, tag) for s in w.subs]
    members = [k for k, s in enumerate(sets) if not getattr(s, reducer.trivial)]
    if not members:
        return []
    for k in members:
        w.ns[f"{tag}_in{k}"], w.ns[f"{tag}_m{k}"] = sets[k].contains, sets[k].margin
        w.ns[f"{tag}_c{k}"] = sets[k].components
    args = {k: f"({w.x(k)}, {w.u(k)}, t)" for k in members}
    contains = f" {reducer.join} ".join(f"{tag}_in{k}{args[k]}" for k in members)
    components = "".join(f"{tag}_c{k}{args[k]}, " for k in members)
    margins = ", ".join(f"{tag}_m{k}{args[k]}" for k in members)
    extreme = reducer.extreme.__name__
    margin = f"{extreme}({margins})" if len(members) > 1 else f"float({margins})"
    preamble = w.preamble(check=False, maps=("output_map",))
    return [
        f"def {tag}_contains(t, x):",
        *preamble,
        f"    return {contains}",
        "",
        f"def {tag}_margin(t, x):",
        *preamble,
        f"    return {margin}",
        "",
        f"def {tag}_components(t, x):",
        *preamble,
        f"    return joined(({components}))",
    ]


def _check(w: _Writer) -> list[str]:
    preamble = w.preamble(check=True, maps=("flow_map", "output_map"))
    lines = ["def check_flow(t, x):", *preamble]
    for k, s in enumerate(w.subs):
        if s.flow_map is not None and s.n_states:
            lines.append(f"    {w.state_map('flow_map', k, True)}")
    return [*lines, "    return None"]


def _signals(w: _Writer) -> list[str]:
    preamble = w.preamble(check=False, maps=("output_map",))
    lines = ["def signals(t, x):", *preamble, f"    out = zeros({w.plan.n_slots})"]
    for sl, name in w.region:
        lines.append(f"    out[{sl.start}:{sl.stop}] = {name}")
    return [*lines, "    return out"]


def compile_plan(plan: WiringPlan) -> CompiledPlan:
    """Generate, compile and register the evaluations of ``plan``."""
    ns: dict[str, Any] = {
        "zeros": np.zeros,
        "array": np.array,
        "GRAZE": BOUNDARY_TOL,
        "asarray": np.asarray,
        "concatenate": np.concatenate,
        "EMPTY": EMPTY,
        "chk": _checked,
        "joined": _joined,
    }
    w = _Writer(plan, ns)
    parts = [_rates(w), _jump(w, False), _jump(w, True), _check(w), _signals(w)]
    parts += [_sets(w, tag, reducer) for tag, reducer in SETS.items()]
    source = "\n\n\n".join("\n".join(p) for p in parts if p) + "\n"
    filename = f"<composite {next(_FILES)}: {', '.join(plan.names)}>"
    exec(compile(source, filename, "exec"), ns)
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)

    def check(t: float, x: np.ndarray) -> None:
        ns["check_flow"](t, x)
        ns["check_jump"](t, x)

    compiled = CompiledPlan(
        rates_for=ns["rates_for"],
        jump=ns["jump"],
        contains={a: ns[f"{a}_contains"] for a in SETS if f"{a}_contains" in ns},
        margin={a: ns[f"{a}_margin"] for a in SETS if f"{a}_margin" in ns},
        components={a: ns[f"{a}_components"] for a in SETS if f"{a}_components" in ns},
        check=check,
        signals=ns["signals"],
        reads_counter=tuple(
            w.takes_j(k, ("jump_map", "output_map")) for k in range(len(plan.subsystems))
        ),
        source=source,
    )
    weakref.finalize(compiled, linecache.cache.pop, filename, None)
    return compiled
