"""Floats a few spacings away: the last bits that a CPU's SIMD kernels may round apart."""

import math


def nudged(value: float, ulps: int) -> float:
    """``value`` moved ``ulps`` float spacings (towards +inf for ``ulps > 0``)."""
    direction = math.inf if ulps > 0 else -math.inf
    for _ in range(abs(ulps)):
        value = math.nextafter(value, direction)
    return value
