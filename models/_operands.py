"""Operands of the model equations: one vehicle as numbers, a batch as arrays.

The model functions are written once, with arithmetic operators, for a batch
(arrays with the batch on the leading axes) and for one vehicle. For one
vehicle, NumPy's per-call cost (about 0.3 µs per operation on a 0-d array)
would dwarf the arithmetic; these helpers keep its numbers as floats, so the
same expressions run at Python's speed with the same IEEE operations, and
give the same bits as the vehicle's entry of a batch.
"""

from __future__ import annotations

import numpy as np

__all__ = ["clip", "component", "operand"]


def operand(a):
    """``a`` itself if arithmetic operators apply to it (an array or a float, NumPy's
    scalars included), else ``a`` as a float array (a list, an int)."""
    return a if isinstance(a, (float, np.ndarray)) else np.asarray(a, dtype=float)


def component(x: np.ndarray, k: int):
    """``x[..., k]``: a float for one state (shape ``(n,)``), else a view."""
    return x.item(k) if x.ndim == 1 else x[..., k]


def clip(a, low: float, high: float, out=None):
    """``min(max(a, low), high)`` elementwise, NaN kept (``numpy.clip``'s arithmetic);
    a number stays a number (Python's ``max`` and ``min`` keep a NaN first argument too).
    ``out`` as for NumPy's ufuncs."""
    if out is None and isinstance(a, float):
        return min(max(a, low), high)
    return np.minimum(np.maximum(a, low, out=out), high, out=out)
