"""The wiring plan of a composite: one frozen value that every evaluation reads.

:func:`plan_wiring` checks and resolves an interconnection once and returns
a :class:`WiringPlan`; nothing in it is evaluated. The plan fixes

- the *state layout*: ``[x_1, ..., x_N, j_1, ..., j_N]``, the subsystems'
  states in the order given, then one jump counter per subsystem;
- the *signal slots*: every output ``'sub.y'`` and every external input
  ``'inputs=sub.u'`` owns a range of slots in one notional signal vector
  (outputs in subsystem order, then external inputs in the order given);
- the *sources*: for every input ``'sub.u'``, the key of the slots it reads;
- the *evaluation order*: the subsystems with outputs, non-feedthrough ones
  first, then the feedthrough ones in dependency order; a cycle among
  feedthrough outputs is an algebraic loop, reported as its signals.

:mod:`hybrid._codegen` writes the composite's flow map, jump map, sets,
checks and signal read-out from it, so a change of semantics is made in the
plan or in the generator, once.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from hybrid._subsystem import HybridSubsystem

__all__ = ["EXTERNAL", "ExternalInput", "WiringPlan", "plan_wiring"]

#: Slot-key prefix of external inputs (cannot clash with 'sub.y': names have no '.').
EXTERNAL = "inputs="


@dataclass(frozen=True)
class ExternalInput:
    """An input given in ``inputs=``: a constant ``value`` or a function ``w(t)``."""

    ref: str
    slots: slice
    value: np.ndarray | None
    function: Callable[[float], Any] | None


@dataclass(frozen=True, eq=False)
class WiringPlan:
    """How a composite's subsystems are laid out and connected (see the module docstring).

    Attributes
    ----------
    subsystems : tuple of HybridSubsystem
        In state order.
    state_slices : tuple of slice
        Where each subsystem's state sits in the composite state.
    counter_index : tuple of int
        Where each subsystem's jump counter sits.
    slots : Mapping[str, slice]
        The slots of every output (``'sub.y'``) and external input
        (``'inputs=sub.u'``).
    n_slots : int
        The number of slots.
    sources : Mapping[str, str]
        For every input ``'sub.u'``, the slot key it reads.
    external : tuple of ExternalInput
        The external inputs, in the order given.
    order : tuple of int
        The subsystems whose outputs are evaluated, in evaluation order.
    """

    subsystems: tuple[HybridSubsystem, ...]
    state_slices: tuple[slice, ...]
    counter_index: tuple[int, ...]
    slots: Mapping[str, slice]
    n_slots: int
    sources: Mapping[str, str]
    external: tuple[ExternalInput, ...]
    order: tuple[int, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """The subsystems' names, in state order."""
        return tuple(s.name for s in self.subsystems)

    @property
    def n_continuous(self) -> int:
        """The size of ``[x_1, ..., x_N]``, the part of the state that flows."""
        return self.counter_index[0]

    @property
    def n_states(self) -> int:
        """The size of the composite state, counters included."""
        return self.counter_index[-1] + 1

    @property
    def connections(self) -> Mapping[str, str]:
        """``{"sub.input": "sub.output"}`` without the external inputs."""
        return MappingProxyType(
            {k: v for k, v in self.sources.items() if not v.startswith(EXTERNAL)}
        )

    def input_slots(self, i: int) -> tuple[slice, ...]:
        """The slots subsystem ``i``'s inputs read, in the order of its inputs."""
        s = self.subsystems[i]
        return tuple(self.slots[self.sources[f"{s.name}.{sig}"]] for sig in s.input_names)

    def output_slots(self, i: int) -> slice:
        """The slots of all of subsystem ``i``'s outputs (they are contiguous)."""
        s = self.subsystems[i]
        first, last = (self.slots[f"{s.name}.{n}"] for n in (s.output_names[0], s.output_names[-1]))
        return slice(first.start, last.stop)

    def signal_names(self) -> list[str]:
        """Every signal's name: outputs, external inputs, connected inputs."""
        return [k.removeprefix(EXTERNAL) for k in self.slots] + list(self.connections)


def plan_wiring(
    subsystems: Sequence[HybridSubsystem],
    connections: Sequence[tuple[str, str]] | Mapping[str, str] | None,
    inputs: Mapping[str, Any] | None,
) -> WiringPlan:
    """Check and resolve an interconnection (the arguments of :func:`~hybrid.interconnect`).

    Raises
    ------
    TypeError
        If ``subsystems`` is not a non-empty sequence of :class:`~hybrid.HybridSubsystem`.
    ValueError
        Naming the signal: unknown subsystems or signals, inputs connected twice
        or not at all, dimension mismatches, algebraic loops through
        feedthrough outputs.
    """
    subs = tuple(subsystems)
    if not subs or not all(isinstance(s, HybridSubsystem) for s in subs):
        raise TypeError(
            f"`subsystems` must be a non-empty sequence of HybridSubsystem, got {subs!r}"
        )
    names = [s.name for s in subs]
    repeated = sorted({n for n in names if names.count(n) > 1})
    if repeated:
        raise ValueError(f"subsystem names must be distinct; repeated: {repeated!r}")
    by_name = dict(zip(names, subs))

    state_slices, k = [], 0
    for s in subs:
        state_slices.append(slice(k, k + s.n_states))
        k += s.n_states
    counter_index = tuple(range(k, k + len(subs)))

    slots: dict[str, slice] = {}
    pos = 0
    for s in subs:
        for sig, size in zip(s.output_names, s.output_sizes):
            slots[f"{s.name}.{sig}"] = slice(pos, pos + size)
            pos += size

    sources = _resolve_connections(by_name, connections, inputs)
    external = []
    for ref, value in ({} if inputs is None else dict(inputs)).items():
        sub, sig = _parse_ref(ref, "`inputs`", by_name, "input")
        if ref in sources:
            raise ValueError(
                f"input {ref!r} is both connected (to {sources[ref]!r}) and listed in `inputs`"
            )
        size = by_name[sub].inputs[sig]
        sl = slice(pos, pos + size)
        pos += size
        slots[EXTERNAL + ref] = sl
        sources[ref] = EXTERNAL + ref
        if callable(value):
            external.append(ExternalInput(ref, sl, None, value))
            continue
        v = np.array(value, dtype=float).reshape(-1)
        if v.shape != (size,):
            raise ValueError(
                f"`inputs`: the value of {ref!r} has {v.size} components; the input has {size}"
            )
        v.flags.writeable = False
        external.append(ExternalInput(ref, sl, v, None))
    for s in subs:
        for sig in s.input_names:
            if f"{s.name}.{sig}" not in sources:
                raise ValueError(
                    f"input {sig!r} of subsystem {s.name!r} is not connected; connect it or "
                    f"list it in inputs="
                )
    return WiringPlan(
        subsystems=subs,
        state_slices=tuple(state_slices),
        counter_index=counter_index,
        slots=MappingProxyType(slots),
        n_slots=pos,
        sources=MappingProxyType(sources),
        external=tuple(external),
        order=_evaluation_order(subs, sources),
    )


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


def _resolve_connections(
    by_name: dict[str, HybridSubsystem],
    given: Sequence[tuple[str, str]] | Mapping[str, str] | None,
    inputs: Mapping[str, Any] | None,
) -> dict[str, str]:
    """``{"sub.input": "sub.output"}``, given or matched by signal name."""
    conn: dict[str, str] = {}
    if given is None:
        # match each input to the one output of the same signal name (python-control's
        # implicit interconnection); skipped when the name is an external input
        external = set(inputs or ())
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


def _evaluation_order(
    subs: tuple[HybridSubsystem, ...], sources: dict[str, str]
) -> tuple[int, ...]:
    """Non-feedthrough outputs first, then feedthrough ones in dependency order."""
    index = {s.name: i for i, s in enumerate(subs)}
    with_out = [i for i, s in enumerate(subs) if s.h is not None]
    order = [i for i in with_out if not subs[i].feedthrough]
    pending = [i for i in with_out if subs[i].feedthrough]
    deps = {}
    for i in pending:
        s = subs[i]
        read = (sources[f"{s.name}.{sig}"] for sig in s.input_names)
        deps[i] = {index[src.split(".")[0]] for src in read if not src.startswith(EXTERNAL)}
    done = set(order)
    while pending:
        ready = [i for i in pending if deps[i] <= done]
        if not ready:
            raise ValueError(
                "algebraic loop through feedthrough outputs: "
                + _describe_loop(subs, sources, pending, deps)
                + "; break it with a subsystem whose output does not depend on its input"
            )
        for i in ready:
            order.append(i)
            done.add(i)
            pending.remove(i)
    return tuple(order)


def _describe_loop(subs, sources, pending, deps) -> str:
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
            src = sources[f"{sb.name}.{sig}"]
            if src.split(".")[0] == sa.name:
                parts.append(f"{src} -> {sb.name}.{sig}")
                break
    return ", ".join(parts)
