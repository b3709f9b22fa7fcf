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
from typing import Any

import numpy as np

from hybrid._signature import as_xtj

__all__ = [
    "Complement",
    "Everywhere",
    "HybridSet",
    "Indicator",
    "Inequalities",
    "Intersection",
    "Nowhere",
    "Union",
    "as_set",
]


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

    @property
    def is_everywhere(self) -> bool:
        return False

    @property
    def is_nowhere(self) -> bool:
        return False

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

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        values = np.asarray(self._fn(x, t, j))
        return float(values.min()) if values.ndim else float(values)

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

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return bool(self._fn(x, t, j))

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


@dataclass(frozen=True, eq=False)
class Intersection(HybridSet):
    """``a & b``: margin ``min(m_a, m_b)``."""

    a: HybridSet
    b: HybridSet

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return self.a.contains(x, t, j) and self.b.contains(x, t, j)

    @property
    def has_margin(self) -> bool:
        return self.a.has_margin and self.b.has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return min(self.a.margin(x, t, j), self.b.margin(x, t, j))

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        return self.a.event_functions + self.b.event_functions

    @property
    def is_everywhere(self) -> bool:
        return self.a.is_everywhere and self.b.is_everywhere

    @property
    def is_nowhere(self) -> bool:
        return self.a.is_nowhere or self.b.is_nowhere


@dataclass(frozen=True, eq=False)
class Union(HybridSet):
    """``a | b``: margin ``max(m_a, m_b)``."""

    a: HybridSet
    b: HybridSet

    def contains(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> bool:
        return self.a.contains(x, t, j) or self.b.contains(x, t, j)

    @property
    def has_margin(self) -> bool:
        return self.a.has_margin and self.b.has_margin

    def margin(self, x: np.ndarray, t: float = 0.0, j: int = 0) -> float:
        return max(self.a.margin(x, t, j), self.b.margin(x, t, j))

    @property
    def event_functions(self) -> tuple[Callable[[Any, float, int], Any], ...]:
        return self.a.event_functions + self.b.event_functions

    @property
    def is_everywhere(self) -> bool:
        return self.a.is_everywhere or self.b.is_everywhere

    @property
    def is_nowhere(self) -> bool:
        return self.a.is_nowhere and self.b.is_nowhere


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
