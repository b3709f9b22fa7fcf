"""How a flow watches the system's sets: entering the jump set D or leaving the flow set C
(rule R4 of the restart protocol in :mod:`hybrid._simulate`), as the
:class:`~hybrid._locate.Watch` the step search of :mod:`hybrid._locate` tests."""

from __future__ import annotations

from hybrid._locate import Watch
from hybrid._sets import HybridSet, Inequalities

__all__ = ["SetWatch", "watch_kind"]


def watch_kind(s: HybridSet) -> str:
    """How a watch evaluates ``s``: one call for its components and margin (a plain
    ``Inequalities``), its margin, or its membership."""
    return "plain" if type(s) is Inequalities else "margin" if s.has_margin else "bool"


class SetWatch(Watch):
    """A flow entering the set ``s`` (the jump set D; ``leaving`` False) or leaving it
    (the flow set C: its margin drops below ``floor``, 0 or the start's margin for a
    start within boundary_tol), at jump count ``j``. ``kind`` is :func:`watch_kind`'s. An
    entry also counts where a located component crossing ends within ``graze`` of the
    set (its margin ``>= -graze``: a jump set of measure zero, such as ``{x = 0.5}``
    written as two inequalities)."""

    __slots__ = ("floor", "graze", "j", "kind", "leaving", "s")

    def __init__(
        self,
        s: HybridSet,
        j: int,
        kind: str,
        *,
        leaving: bool,
        floor: float = 0.0,
        graze: float = 0.0,
    ):
        self.s, self.j, self.kind, self.leaving, self.floor = s, j, kind, leaving, floor
        self.graze = graze

    def components(self, x, t):
        return self.s.components(x, t, self.j)

    def test(self, x, t):
        if self.kind == "bool":
            inside = self.s.contains(x, t, self.j)
            return bool(inside) != self.leaving, None, None
        c = None
        if self.kind == "plain":  # one evaluation gives membership, value and components
            c = self.s.components(x, t, self.j)
            margin = self.s.margin_of(c, x, t, self.j)
        else:
            margin = self.s.margin(x, t, self.j)
        if self.leaving:
            v = self.floor - margin
            return v > 0.0, v, c
        return margin >= 0.0, margin, c  # x in s <=> margin >= 0

    def grazes(self, x, t):
        if self.leaving or self.kind == "bool":
            return False
        return self.s.margin(x, t, self.j) >= -self.graze
