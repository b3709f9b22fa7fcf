"""Hybrid subsystems: hybrid systems with named input and output signals.

A subsystem's flow map, jump map and output map take ``x``, ``(x, u)``,
``(x, u, t)`` or ``(x, u, t, j)`` (detected from the signature, as in HyEQ's
``HybridSubsystem``), where ``x`` is the subsystem's own 1-D state, ``u`` the
concatenation of its inputs in the order they are declared (an empty array
when it has none) and ``j`` its own jump counter. An output map that takes
``u`` makes the subsystem *feedthrough* and must be declared so
(``feedthrough=True``); one of ``x`` alone is not.

A subsystem's flow and jump sets are ordinary hybrid sets
(:class:`~hybrid.Inequalities`, :class:`~hybrid.Indicator`, ...) whose
functions take ``x``, ``(x, u)`` or ``(x, u, t)``: the slots that hold
``(t, j)`` for a :class:`~hybrid.HybridSystem` hold ``(u, t)`` here.

How subsystems are connected is :func:`~hybrid.interconnect`'s
(:mod:`hybrid._composite`).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import KW_ONLY, dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from hybrid._sets import Everywhere, HybridSet, Nowhere, as_set
from hybrid._signature import as_xutj

__all__ = ["EMPTY", "HybridSubsystem"]

#: The ``u`` of a subsystem without inputs (and the ``x`` of one without state).
EMPTY = np.zeros(0)
EMPTY.flags.writeable = False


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
        ``f`` and ``g``, of ``x``, ``(x, u)``, ``(x, u, t)`` or ``(x, u, t, j)``
        with ``j`` the subsystem's own jump counter. ``None`` means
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
        ``h`` of ``x`` (or, with ``feedthrough=True``, of ``(x, u)``,
        ``(x, u, t)`` or ``(x, u, t, j)``). ``None`` means ``y = x`` (the
        outputs' total size must then be the state dimension).
    feedthrough
        Whether ``y`` depends on ``u`` directly; composites order feedthrough
        outputs by their dependencies and reject algebraic loops.
    initial
        Default initial state, used by
        :meth:`CompositeHybridSystem.initial_state`.

    Attributes
    ----------
    f, g, h
        The flow, jump and output maps as functions of ``(x, u, t=0, j=0)``
        whatever of them they take (``None`` where not given).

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
        f, _ = as_xutj(self.flow_map, f"flow_map of subsystem {name!r}")
        g, _ = as_xutj(self.jump_map, f"jump_map of subsystem {name!r}")
        h, h_arity = as_xutj(self.output_map, f"output_map of subsystem {name!r}")
        set_("f", f)
        set_("g", g)
        if h is None and out_names:
            if sum(out_sizes) != len(state_names):
                raise ValueError(
                    f"subsystem {name!r} has no `output_map`, so y = x, but its outputs have "
                    f"{sum(out_sizes)} components and its state {len(state_names)}; give an "
                    "output_map"
                )
            h = lambda x, u, t=0.0, j=0: x  # noqa: E731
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
