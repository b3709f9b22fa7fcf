"""Time stamps without accumulated rounding (rule R10 of the restart protocol in
:mod:`hybrid._simulate`)."""

from __future__ import annotations

__all__ = ["advance"]


def advance(t: float, lo: float, s: float) -> tuple[float, float]:
    """The time ``t + lo + s`` as the nearest float and its rounding error (rule R10):
    ``t`` a float time, ``lo`` its error from the exact time, ``s`` an offset.
    Knuth's two-sum, twice, so the stamps of a long run of located jumps carry no
    accumulated rounding."""
    c = lo + s
    e1 = (lo - (c - (c - lo))) + (s - (c - lo))
    total = t + c
    e2 = (t - (total - (total - t))) + (c - (total - t))
    rounded = total + (e1 + e2)
    return rounded, (total - rounded) + (e1 + e2)
