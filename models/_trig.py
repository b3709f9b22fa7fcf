"""Cosine and sine of headings, batched: one range reduction shared by both.

Headings of the seeking robots wind up (|theta| reaches 14 rad within a few
minutes), and libm's ``cos``/``sin`` take a slower path for arguments beyond
about 2.4. :func:`cos_sin` first subtracts the nearest multiple of 2 pi
(Cody--Waite: 2 pi split into a 33-bit head, whose products with integers up to
2**20 are exact, and a 53-bit tail), then evaluates both functions on the
reduced angle in [-pi, pi]. The reduced angle is within half an ulp (plus
3e-20) of the exact ``x - 2 pi n``, so the results agree with ``numpy.cos`` and
``numpy.sin`` of the original angle to within 2 ulp of 1 (4.5e-16).

The reduction is elementwise: an angle's result never depends on the other
entries of the array, so batched and one-by-one evaluation give equal bits
(one angle takes the same operations on a Python float, and ``math``'s
``cos``/``sin`` are the libm functions NumPy calls).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["cos", "cos_sin", "reduce_angle", "sin"]

_TWO_PI_HEAD = float.fromhex("0x1.921fb544p+2")  # 2 pi to 33 significant bits
_TWO_PI_TAIL = float.fromhex("0x1.0b4611a626331p-32")  # the next 53 bits of 2 pi
_INV_TWO_PI = 1.0 / (2.0 * np.pi)
_MAX_TURNS = 2.0**20  # largest n for which n * head is exact


def reduce_angle(angle, out=None):
    """``angle - 2 pi n`` with ``n = rint(angle / 2 pi)``: the same direction, in [-pi, pi].

    Angles of more than 2**20 turns (about 6.6e6 rad), and NaN or inf, are
    returned unchanged (libm reduces those exactly itself).

    Parameters
    ----------
    angle : array_like
        Angles [rad].
    out : ndarray, optional
        Where to write the result (not ``angle`` itself).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(reduce_angle(7.0)), float(reduce_angle(-3.0))
    (0.7168146928204135, -3.0)
    """
    angle = np.asarray(angle, dtype=float)
    n = np.multiply(angle, _INV_TWO_PI, out=np.empty(angle.shape))  # 0-d stays an array
    np.rint(n, out=n)
    out = np.empty(angle.shape) if out is None else out
    if n.max(initial=0.0) <= _MAX_TURNS and n.min(initial=0.0) >= -_MAX_TURNS:
        return _subtract_turns(angle, n, out)
    keep = ~(np.abs(n) <= _MAX_TURNS)  # huge, NaN or inf: left to libm
    n[keep] = 0.0
    reduced = _subtract_turns(angle, n, out)
    np.copyto(reduced, angle, where=keep)
    return reduced


def _subtract_turns(angle, n, out):
    """``angle - n head - n tail``; ``n`` is overwritten."""
    reduced = np.multiply(n, _TWO_PI_HEAD, out=out)
    np.subtract(angle, reduced, out=reduced)  # exact (Sterbenz)
    n *= _TWO_PI_TAIL
    reduced -= n
    return reduced


def cos_sin(angle, out=None):
    """``(cos angle, sin angle)``, evaluated on the reduced angle (:func:`reduce_angle`).

    Parameters
    ----------
    angle : array_like
        Angles [rad].
    out : (ndarray, ndarray), optional
        Where to write the cosine and the sine.

    Returns
    -------
    cos, sin : ndarray or float
        Fresh arrays (floats for one angle), or ``out``.

    Examples
    --------
    >>> c, s = cos_sin([0.0, 100.0])
    >>> bool(np.allclose(c, np.cos([0.0, 100.0]), rtol=0, atol=5e-16))
    True
    """
    one = _one_finite(angle)
    if one is not None:  # NumPy's per-call cost would dwarf the arithmetic
        reduced = _reduce_one(one)
        cos, sin = math.cos(reduced), math.sin(reduced)
        if out is None:
            return cos, sin
        out[0][...], out[1][...] = cos, sin
        return out
    reduced = reduce_angle(angle)
    cos_out, sin_out = (np.empty(reduced.shape), reduced) if out is None else out
    return np.cos(reduced, out=cos_out), np.sin(reduced, out=sin_out)


def sin(angle):
    """``numpy.sin(angle)``; one finite angle is evaluated by ``math.sin``, libm's
    function as NumPy's, without NumPy's per-call cost (a float is returned).

    Examples
    --------
    >>> bool(sin(0.5) == np.sin(0.5)), sin(np.array([0.5, 1.0])).shape
    (True, (2,))
    """
    one = _one_finite(angle)
    return np.sin(angle) if one is None else math.sin(one)


def cos(angle):
    """``numpy.cos(angle)``, with ``math.cos`` for one finite angle (as :func:`sin`)."""
    one = _one_finite(angle)
    return np.cos(angle) if one is None else math.cos(one)


def _one_finite(angle) -> float | None:
    """``angle`` as a float if it is one finite number; None for arrays, inf and NaN
    (NumPy returns NaN for those where ``math`` raises)."""
    if not isinstance(angle, float) and np.ndim(angle) != 0:
        return None
    angle = float(angle)  # a Python float also for NumPy's float64: its arithmetic is faster
    return angle if math.isfinite(angle) else None


def _reduce_one(angle: float) -> float:
    """:func:`reduce_angle` of one float, by the same operations (``round`` is ``rint``)."""
    turns = angle * _INV_TWO_PI
    if not abs(turns) <= 2 * _MAX_TURNS:  # huge, NaN or inf
        return angle
    n = float(round(turns))
    if abs(n) > _MAX_TURNS:
        return angle
    return (angle - n * _TWO_PI_HEAD) - n * _TWO_PI_TAIL
