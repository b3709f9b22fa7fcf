"""How member sets combine into one: an intersection (``all``, margin ``min``) or a union
(``any``, margin ``max``).

The composite's flow and jump sets (:mod:`hybrid._composite`) and an
automaton's mode sets (:mod:`hybrid._automaton`) are each one class
parameterised by a :class:`Reducer`, not a pair of near-copies.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass

__all__ = ["INTERSECTION", "UNION", "Reduced", "Reducer"]


@dataclass(frozen=True)
class Reducer:
    """The combination rule of a set built from member sets."""

    join: str  # the Python operator of generated code: "and" or "or"
    reduce: Callable[[Iterable[object]], bool]  # all or any
    extreme: Callable[..., float]  # min or max of the members' margins
    empty_margin: float  # the margin with no members: +inf (everywhere) or -inf (nowhere)
    trivial: str  # the member property that leaves the combination unchanged

    @property
    def empty_contains(self) -> bool:
        """Membership when no member restricts the set."""
        return self.empty_margin > 0


INTERSECTION = Reducer("and", all, min, math.inf, "is_everywhere")
UNION = Reducer("or", any, max, -math.inf, "is_nowhere")


class Reduced:
    """Mixin of a set combined by ``_reducer``: when no member restricts it
    (``_trivial``), an intersection is everywhere and a union nowhere."""

    _reducer: Reducer
    _trivial: bool

    @property
    def is_everywhere(self) -> bool:
        return self._trivial and self._reducer is INTERSECTION

    @property
    def is_nowhere(self) -> bool:
        return self._trivial and self._reducer is UNION
