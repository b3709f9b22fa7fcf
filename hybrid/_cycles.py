"""Jumps at one instant that return to a state already visited there (rule R9 of the
restart protocol in :mod:`hybrid._simulate`).

A jump map whose value lies in another jump set at the same instant (two
closed sets sharing a boundary: a flag raised on ``{z >= c}`` and dropped on
``{z <= c}`` at ``z = c``) toggles for ever without time advancing. The
solution is then a Zeno-type cycle, not a long run of legitimate jumps, and
it ends with ``INSTANT_JUMP_CYCLE`` at the first state that repeats. States
are compared exactly (bit for bit, ``-0.0`` as ``0.0``), leaving out the system's
``jump_counters``; a system whose jump map or sets read ``j`` never revisits a
``(x, j)`` and is left to the Zeno rule R6, and so is ``priority="random"``,
where a revisited point of C ∩ D may flow the next time.
"""

from __future__ import annotations

import numpy as np

from hybrid._sets import reads_of
from hybrid._system import HybridSystem

__all__ = ["InstantCycles"]


def _reads_j(system: HybridSystem) -> bool:
    """Whether the jump map or a set of ``system`` reads the jump counter ``j``."""
    return (
        "j" in reads_of(system.jump_map, "jump_map")
        or "j" in system.C.reads
        or "j" in system.D.reads
    )


class InstantCycles:
    """The states visited by the jumps at the current instant, to find a revisit."""

    __slots__ = ("counted", "names", "visited")

    def __init__(self, system: HybridSystem, n: int, priority: str) -> None:
        counters = {i % n for i in system.jump_counters if -n <= i < n}
        self.counted = np.array([i not in counters for i in range(n)])
        self.names = system.state_names or tuple(f"x{i}" for i in range(n))
        # None: cycles are not looked for (the sets or the jump map read j, or random)
        self.visited: dict[bytes, int] | None = (
            None if priority == "random" or _reads_j(system) else {}
        )

    def _key(self, x: np.ndarray) -> bytes:
        return (x[self.counted] + 0.0).tobytes()  # + 0.0: -0.0 is the state 0.0

    def revisit(
        self, new_instant: bool, j: int, before: np.ndarray, after: np.ndarray
    ) -> int | None:
        """Note the jump from ``before`` (at ``j``) to ``after`` (at ``j + 1``), the first
        at a new instant if ``new_instant`` (time advanced since the last jump, in the
        sense of the Zeno rule R6: a flow of a few event tolerances, such as a located
        exit from C a rounding error after its start, does not advance it); return the
        ``j`` at which ``after`` was visited at this instant, or ``None``."""
        visited = self.visited
        if visited is None:
            return None
        if new_instant:
            visited.clear()
            visited[self._key(before)] = j
        key = self._key(after)
        first = visited.get(key)
        if first is None:
            visited[key] = j + 1
        return first

    def message(self, t: float, first: int, j: int, x: np.ndarray, before: np.ndarray) -> str:
        """What happened, where, and what to try."""
        state = ", ".join(f"{n}={v!r}" for n, v in zip(self.names, x.tolist()))
        changed = [n for n, a, b in zip(self.names, before.tolist(), x.tolist()) if a != b]
        moved = f" (the last jump changed {', '.join(changed)})" if changed else ""
        return (
            f"at t={float(t)!r} the jump to j={j + 1} returned to the state first reached "
            f"at j={first} at this instant, [{state}]{moved}: the values of the jump map "
            "(`jump_map`) lie in the jump set (`jump_set`) again, so the jumps would repeat "
            "without time advancing. Make the sets that meet there not share the boundary "
            "the jumps land on: hysteresis (switch on at c + delta, off at c - delta) or "
            "one of the two sets open (a strict inequality, written as a small margin)"
        )
