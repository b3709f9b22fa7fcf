"""The hybrid system ``H = (C, f, D, g)``."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hybrid._sets import HybridSet, as_set
from hybrid._signature import as_xtj

__all__ = ["HybridSystem"]


@dataclass(frozen=True, eq=False)
class HybridSystem:
    r"""A hybrid system in flow/jump form.

    .. math::

        \dot x = f(x) \quad x \in C, \qquad x^+ = g(x) \quad x \in D

    Parameters
    ----------
    flow_map, jump_map
        ``f`` and ``g``; each takes ``x``, ``(x, t)`` or ``(x, t, j)`` (detected
        from the signature) and returns an array of the state's shape.
    flow_set, jump_set
        ``C`` and ``D``: :class:`~hybrid.Inequalities`, :class:`~hybrid.Indicator`,
        :class:`~hybrid.Everywhere`, :class:`~hybrid.Nowhere`, a combination of
        them with ``&``, ``|``, ``~``, or a callable returning ``bool``.
    state_names
        Optional names of the state components, used in tables and plots.
    flow_solution
        Optional closed form of the flow: ``phi(x, t, j, dt)`` returns the state
        reached from ``x`` after flowing ``dt`` in ``C``. When given, the solver
        uses it instead of numerical integration, and ensemble runs agree with
        :func:`~hybrid.simulate` to rounding.
    discrete_states
        Indices (negative ones count from the end) of the components that do
        not change during flows: jump counters, modes, held inputs, whose flow
        map is zero. :func:`~hybrid.simulate` integrates only the other
        (continuous) components and holds these at their values, so they
        neither cost the solver work nor enter its error norm (a root mean
        square, in which they would count as exact zeros and loosen the
        tolerance on the others by ``sqrt(n / (n - m))`` for ``m`` of ``n``):
        ``rtol`` and ``atol`` mean what they would without them, and a system
        padded with such components takes the steps of the unpadded one.
    jump_counters
        Indices (among ``discrete_states``, or any) of components that only count
        jumps and that no map or set reads. :func:`~hybrid.simulate` leaves them
        out when it compares the states visited at one instant for a jump cycle
        (``INSTANT_JUMP_CYCLE``); a composite declares the counters of the
        subsystems whose jump and output maps do not take ``j``.
    continuous_flow
        Optional ``F = continuous_flow(x, j)``: the right-hand side of the ODE
        the solver integrates during a flow that starts at ``x``, with the
        discrete components held at their values in ``x``. ``F(t, y)`` (scipy's
        ``fun(t, y)`` order) returns ``y'`` for ``y = x[continuous]``, the
        components not in ``discrete_states`` in order. :func:`~hybrid.simulate`
        asks for one ``F`` per flow; without it, it writes ``y`` into a copy of
        ``x`` and evaluates ``flow_map``. Composites, automata and sampled-data
        systems supply it (their counters, mode or held input are fixed while
        they flow).

    Examples
    --------
    The bouncing ball (HyEQ's first example):

    >>> import numpy as np
    >>> from hybrid import HybridSystem, Inequalities, simulate
    >>> ball = HybridSystem(
    ...     flow_map=lambda x: np.array([x[1], -9.81]),
    ...     jump_map=lambda x: np.array([0.0, -0.8 * x[1]]),
    ...     flow_set=Inequalities(lambda x: x[0]),
    ...     jump_set=Inequalities(lambda x: np.array([-x[0], -x[1]])),
    ...     state_names=("height", "velocity"),
    ... )
    >>> arc = simulate(ball, [1.0, 0.0], (0.0, 3.0), 10)
    >>> round(float(arc.jump_times[0]), 6)
    0.451524
    """

    flow_map: Callable[..., Any]
    jump_map: Callable[..., Any]
    flow_set: HybridSet | Callable[..., Any]
    jump_set: HybridSet | Callable[..., Any]
    state_names: Sequence[str] | None = None
    flow_solution: Callable[..., Any] | None = None
    discrete_states: Sequence[int] = ()
    jump_counters: Sequence[int] = ()
    continuous_flow: Callable[[np.ndarray, int], Callable[..., Any]] | None = None
    f: Callable[[Any, float, int], Any] = field(init=False, repr=False)
    g: Callable[[Any, float, int], Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "f", as_xtj(self.flow_map, "flow_map"))
        object.__setattr__(self, "g", as_xtj(self.jump_map, "jump_map"))
        object.__setattr__(self, "flow_set", as_set(self.flow_set, "flow_set"))
        object.__setattr__(self, "jump_set", as_set(self.jump_set, "jump_set"))
        if self.flow_solution is not None and not callable(self.flow_solution):
            raise TypeError(
                f"`flow_solution` must be callable phi(x, t, j, dt), got {self.flow_solution!r}"
            )
        if self.continuous_flow is not None and not callable(self.continuous_flow):
            raise TypeError(
                f"`continuous_flow` must be callable F(x, j), got {self.continuous_flow!r}"
            )
        for name in ("discrete_states", "jump_counters"):
            indices = tuple(getattr(self, name))
            if not all(isinstance(i, (int, np.integer)) for i in indices):
                raise TypeError(f"`{name}` must be integer indices, got {indices!r}")
            object.__setattr__(self, name, tuple(int(i) for i in indices))
        if self.state_names is not None:
            names = tuple(self.state_names)
            if not all(isinstance(n, str) for n in names) or len(set(names)) != len(names):
                raise ValueError(f"`state_names` must be distinct strings, got {names!r}")
            object.__setattr__(self, "state_names", names)

    @property
    def C(self) -> HybridSet:
        """The flow set."""
        return self.flow_set  # type: ignore[return-value]

    @property
    def D(self) -> HybridSet:
        """The jump set."""
        return self.jump_set  # type: ignore[return-value]
