"""Flow and jump sets: membership tests with, where available, a signed margin.

Every set ``S`` answers ``contains(x, t, j)``. A set built only from
:class:`Inequalities`, :class:`Everywhere` and :class:`Nowhere` (combined with
``&``, ``|``, ``~``) also has a continuous *margin* ``m(x, t, j)`` with
``x in S  <=>  m >= 0``: the minimum of the components for ``Inequalities``,
the minimum of the margins for an intersection, the maximum for a union and
the negative for a complement (taken as the closure of the complement, as
hybrid systems assume closed sets). The solver root-finds on the margin; sets
containing an :class:`Indicator` have none and are located by bisection on
membership instead.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from hybrid._reducer import INTERSECTION, UNION, Reducer
from hybrid._signature import arity, as_xtj

__all__ = [
    "Complement",
    "Everywhere",
    "HybridSet",
    "Indicator",
    "Inequalities",
    "Intersection",
    "Nowhere",
    "SetValueError",
    "Union",
    "as_set",
    "reads_of",
]


class SetValueError(TypeError):
    """A set's function returned something that is not a membership value: an
    :class:`Indicator` a non-bool, an :class:`Inequalities` a bool, a NaN or a
    non-number. The solver re-raises it naming the system's set that holds the
    culprit (``flow_set``, ``jump_set``).

    Parameters
    ----------
    message
        What was returned, where, and what is allowed.
    owner
        The set whose function returned it.
    """

    def __init__(self, message: str, owner: HybridSet) -> None:
        super().__init__(message)
        self.owner = owner

    def naming(self, role: str) -> SetValueError:
        """The same error, its message prefixed with the set's role."""
        return SetValueError(f"`{role}`: {self}", self.owner)


def _describe(fn: Callable[..., Any]) -> str:
    """``fn``'s name and where it is defined, for messages."""
    code = getattr(fn, "__code__", None)
    where = f" at {code.co_filename}:{code.co_firstlineno}" if code is not None else ""
    return f"{getattr(fn, '__qualname__', repr(fn))}{where}"


def _where(x: np.ndarray, t: float, j: int) -> str:
    """Where a set was evaluated, for messages."""
    return f"t={float(t)!r}, j={j}, x={np.asarray(x).tolist()}"


#: What to try for a NaN component.
_NAN_HINT = (
    "an inequality component must not be NaN; check the function for 0/0, inf - inf "
    "or a NaN in the state it was given"
)


def _real_values(values: Any, owner: HybridSet, x: np.ndarray, t: float, j: int) -> np.ndarray:
    """``values`` as a 1-D float array; a bool, a non-number or a NaN is an error."""
    if type(values) is np.ndarray and values.dtype == np.float64 and values.ndim == 1:
        return values  # the common case, at no cost
    if isinstance(values, float):
        if values != values:  # NaN
            raise SetValueError(f"{owner!r} returned nan at {_where(x, t, j)}: {_NAN_HINT}", owner)
        return np.array([values])
    array = np.asarray(values)
    if array.dtype.kind not in "fiu" or array.ndim > 1:
        raise SetValueError(
            f"{owner!r} returned {values!r} of type {type(values).__name__} at "
            f"{_where(x, t, j)}; Inequalities functions return real numbers (a scalar "
            "or a 1-D array), signed distances that are >= 0 on the set; for a boolean "
            "membership test use Indicator(fn)",
            owner,
        )
    return array.reshape(-1).astype(float, copy=False)


_BOTH = frozenset(("t", "j"))
_NONE: frozenset[str] = frozenset()


def reads_of(fn: Callable[..., Any], name: str) -> frozenset[str]:
    """The hybrid-time arguments a function of ``x``, ``(x, t)`` or ``(x, t, j)`` reads."""
    return frozenset(("t", "j")[: arity(fn, name) - 1])


class HybridSet:
    """Base class of flow and jump sets; combine with ``&``, ``|`` and ``~``."""

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        """Return whether ``x`` (at hybrid time ``(t, j)``) lies in the set."""
        raise NotImplementedError

    @property
    def has_margin(self) -> bool:
        """Whether :meth:`margin` is available (no :class:`Indicator` inside)."""
        return True

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        """Signed margin ``m`` with ``x in S <=> m >= 0``; continuous along flows."""
        raise NotImplementedError

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        """The ``(x, t, j)`` functions whose zero crossings change membership."""
        return ()

    def components(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> np.ndarray | None:
        """The values of the :attr:`event_functions` at ``x``, as one 1-D array (``None``
        for a set without them). The solver locates each sign change of a component
        inside a step, so a bounded set that a step enters and leaves is not missed."""
        functions = self.event_functions
        if not functions:
            return None
        if len(functions) == 1:
            return _real_values(functions[0](x, t, j), self, x, t, j)
        return np.concatenate([_real_values(fn(x, t, j), self, x, t, j) for fn in functions])

    @property
    def is_everywhere(self) -> bool:
        return False

    @property
    def is_nowhere(self) -> bool:
        return False

    @property
    def reads(self) -> frozenset[str]:
        """The hybrid-time arguments, of ``"t"`` and ``"j"``, that the set's functions
        read (both, for a subclass that does not say): a set that reads ``t`` can
        change along a flow without the state moving, and :func:`~hybrid.simulate`
        checks it at its time resolution."""
        return _BOTH

    @property
    def members(self) -> tuple[HybridSet, ...]:
        """The sets this one is built from (none for a basic set)."""
        return ()

    def holds(self, other: HybridSet) -> bool:
        """Whether ``other`` is this set or one it is built from, at any depth."""
        return other is self or any(m.holds(other) for m in self.members)

    def __and__(self, other: object) -> HybridSet:
        return Intersection(self, as_set(other, "other"))

    def __rand__(self, other: object) -> HybridSet:
        return Intersection(as_set(other, "other"), self)

    def __or__(self, other: object) -> HybridSet:
        return Union(self, as_set(other, "other"))

    def __ror__(self, other: object) -> HybridSet:
        return Union(as_set(other, "other"), self)

    def __invert__(self) -> HybridSet:
        return Complement(self)


@dataclass(frozen=True, eq=False)
class Inequalities(HybridSet):
    """The set ``{x : fn(x) >= 0 componentwise}``.

    ``fn`` takes ``x``, ``(x, t)`` or ``(x, t, j)`` and returns a scalar or a
    1-D array; its components are the event functions the solver root-finds on.
    They should be signed distances (continuous, changing sign across the
    boundary), never 0/1 values.

    Examples
    --------
    >>> import numpy as np
    >>> above_ground = Inequalities(lambda x: x[0])
    >>> above_ground.contains(np.array([0.5, -1.0])), above_ground.margin(np.array([0.5, 0.0]))
    (True, 0.5)
    """

    fn: Callable[..., Any]
    _fn: Callable[[Any, float, int], Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_fn", as_xtj(self.fn, "fn"))

    def __repr__(self) -> str:
        return f"Inequalities({_describe(self.fn)})"

    @property
    def reads(self) -> frozenset[str]:
        return reads_of(self.fn, "fn")

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return self.margin_of(_real_values(self._fn(x, t, j), self, x, t, j), x, t, j)

    def components(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> np.ndarray:
        return _real_values(self._fn(x, t, j), self, x, t, j)

    def margin_of(self, values: np.ndarray, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        """The margin from the components ``values`` at ``(x, t, j)`` (their minimum)."""
        n = values.shape[0]
        m = float(values[0]) if n == 1 else float(values.min()) if n else math.inf
        if m != m:
            raise SetValueError(
                f"{self!r} returned {values.tolist()} at {_where(x, t, j)}: {_NAN_HINT}", self
            )
        return m

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return self.margin(x, t, j) >= 0.0

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        return (self._fn,)


@dataclass(frozen=True, eq=False)
class Indicator(HybridSet):
    """The set ``{x : fn(x) is True}`` for a boolean membership test.

    It has no margin: the solver locates entry and exit by bisection of the
    flow on membership, to the solver's event tolerance in time.

    Examples
    --------
    >>> import numpy as np
    >>> Indicator(lambda x: x[0] ** 2 + x[1] ** 2 <= 1.0).contains(np.array([0.1, 0.2]))
    True
    """

    fn: Callable[..., Any]
    _fn: Callable[[Any, float, int], Any] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_fn", as_xtj(self.fn, "fn"))

    def __repr__(self) -> str:
        return f"Indicator({_describe(self.fn)})"

    @property
    def reads(self) -> frozenset[str]:
        return reads_of(self.fn, "fn")

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        value = self._fn(x, t, j)
        if value is True or value is False:
            return value
        if isinstance(value, np.bool_) or (
            isinstance(value, np.ndarray) and value.shape == () and value.dtype == bool
        ):
            return bool(value)
        raise SetValueError(
            f"{self!r} returned {value!r} of type {type(value).__name__} at "
            f"{_where(x, t, j)}; an Indicator must return a bool (for a function "
            "that is >= 0 on the set, use Inequalities(fn))",
            self,
        )

    @property
    def has_margin(self) -> bool:
        return False


@dataclass(frozen=True)
class Everywhere(HybridSet):
    """The whole state space (margin ``+inf``)."""

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return True

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return math.inf

    @property
    def is_everywhere(self) -> bool:
        return True

    @property
    def reads(self) -> frozenset[str]:
        return _NONE


@dataclass(frozen=True)
class Nowhere(HybridSet):
    """The empty set (margin ``-inf``)."""

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return False

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return -math.inf

    @property
    def is_nowhere(self) -> bool:
        return True

    @property
    def reads(self) -> frozenset[str]:
        return _NONE


@dataclass(frozen=True, eq=False)
class _Combination(HybridSet):
    """Two sets joined by the lattice operation of its :class:`~hybrid._reducer.Reducer`:
    membership by ``all``/``any`` of the members', margin by ``min``/``max``."""

    a: HybridSet
    b: HybridSet

    RULE: ClassVar[Reducer]

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return self.RULE.reduce(s.contains(x, t, j) for s in (self.a, self.b))

    @property
    def has_margin(self) -> bool:
        return self.a.has_margin and self.b.has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return self.RULE.extreme(self.a.margin(x, t, j), self.b.margin(x, t, j))

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        return self.a.event_functions + self.b.event_functions

    @property
    def members(self) -> tuple[HybridSet, ...]:
        return (self.a, self.b)

    @property
    def reads(self) -> frozenset[str]:
        return self.a.reads | self.b.reads

    @property
    def is_everywhere(self) -> bool:
        return self.RULE.reduce((self.a.is_everywhere, self.b.is_everywhere))

    @property
    def is_nowhere(self) -> bool:
        # the empty set is the identity of a union and absorbs an intersection
        either = any if self.RULE is INTERSECTION else all
        return either((self.a.is_nowhere, self.b.is_nowhere))


@dataclass(frozen=True, eq=False)
class Intersection(_Combination):
    """``a & b``: margin ``min(m_a, m_b)``."""

    RULE: ClassVar[Reducer] = INTERSECTION


@dataclass(frozen=True, eq=False)
class Union(_Combination):
    """``a | b``: margin ``max(m_a, m_b)``."""

    RULE: ClassVar[Reducer] = UNION


@dataclass(frozen=True, eq=False)
class Complement(HybridSet):
    """``~a``: the closure of the complement, margin ``-m_a``.

    For a set without a margin (an :class:`Indicator` inside) membership is the
    plain negation.
    """

    a: HybridSet

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        if self.a.has_margin:
            return self.margin(x, t, j) >= 0.0
        return not self.a.contains(x, t, j)

    @property
    def has_margin(self) -> bool:
        return self.a.has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return -self.a.margin(x, t, j)

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        return self.a.event_functions

    @property
    def members(self) -> tuple[HybridSet, ...]:
        return (self.a,)

    @property
    def reads(self) -> frozenset[str]:
        return self.a.reads

    @property
    def is_everywhere(self) -> bool:
        return self.a.is_nowhere

    @property
    def is_nowhere(self) -> bool:
        return self.a.is_everywhere


def as_set(value: object, name: str) -> HybridSet:
    """Return ``value`` as a :class:`HybridSet`; a plain callable becomes an :class:`Indicator`.

    Raises
    ------
    TypeError
        If ``value`` is neither a set nor callable.
    """
    if isinstance(value, HybridSet):
        return value
    if callable(value):
        return Indicator(value)
    raise TypeError(
        f"`{name}` must be a hybrid set (Inequalities, Indicator, Everywhere, Nowhere or a "
        f"combination) or a callable returning bool, got {value!r} of type {type(value).__name__}"
    )
