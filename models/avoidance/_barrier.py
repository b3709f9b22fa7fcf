"""The repulsive potentials of Chapter 4: Eq. 4-2.2 (logarithmic barrier) and Eq. 4-1.1a.

Both are written as costs, as the thesis writes them: added to a signal that
is *minimised*. Extremum seeking here maximises (``models.source_seeking``), so
the avoidance laws feed it ``J - B`` (:mod:`models.avoidance._apf`,
:mod:`models.avoidance._haf`).
"""

from __future__ import annotations

import math

import numpy as np

from hybrid import validate

from .._operands import log, operand

__all__ = ["log_barrier", "log_barrier_partials", "printed_potential", "printed_potential_slope"]


def _check_rho(rho) -> None:
    """Refuse a barrier range that is not finite and > 0 (a ValueError naming ``rho``)."""
    if not (isinstance(rho, float) and 0.0 < rho < math.inf):  # the float path: no call
        validate.positive("rho", rho)


def _shape(z, rho):
    """``b(z) = (z - rho)^2 log(rho / z)`` on ``[0, rho]``, 0 beyond; ``b(0) = inf``."""
    z = operand(z)
    if isinstance(z, float):  # one number (models._operands): only its branch
        if not z < rho:
            return 0.0, False
        d = z - rho
        return d * d * (log(rho / z) if z > 0 else math.inf), True
    active = z < rho
    with np.errstate(divide="ignore"):
        ratio = np.log(np.divide(rho, z, out=np.full(z.shape, np.inf), where=z > 0))
    d = z - rho
    return np.where(active, d * d * ratio, 0.0), active


def log_barrier(z, J, rho):
    """The barrier of Eq. 4-2.2: ``B(z, J) = (|J| + 1)(z - rho)^2 log(rho / z)`` on ``[0, rho]``.

    Zero for ``z >= rho`` (continuously differentiable there) and ``+inf`` at
    ``z = 0``; decreasing in ``z``, so added to a minimised cost it repels from
    the set ``z`` measures the squared distance to. The factor ``|J| + 1``
    keeps it dominant over the signal (Section 4-2).

    Parameters
    ----------
    z : array_like
        Squared distance to the excluded set (``d_q`` of Eq. 4-2.1), >= 0. A signal, not
        a parameter, so never refused: at or below 0 the barrier is ``+inf``, and NaN
        (nothing detected) gives 0.
    J : array_like
        The measured signal, broadcastable against ``z``.
    rho : float
        Range of the barrier (in the units of ``z``: m^2), > 0 (else a ValueError).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(log_barrier(0.75, -17.0, 0.75)), float(log_barrier(2.0, -17.0, 0.75))
    (0.0, 0.0)
    >>> round(float(log_barrier(0.25, 1.0, 0.75)), 12)   # 2 * 0.25 * log 3
    0.549306144334
    >>> float(log_barrier(0.0, 0.0, 0.75))
    inf
    """
    _check_rho(rho)
    b, _ = _shape(z, rho)
    return (abs(operand(J)) + 1.0) * b


def log_barrier_partials(z, J, rho):
    """Partial derivatives ``(dB/dz, dB/dJ)`` of :func:`log_barrier`.

    ``dB/dz = (|J| + 1)(2 (z - rho) log(rho / z) - (z - rho)^2 / z)`` (< 0 on
    ``(0, rho)``) and ``dB/dJ = sign(J) (z - rho)^2 log(rho / z)``; both 0 for
    ``z >= rho``.

    Parameters
    ----------
    z, J : array_like
        As for :func:`log_barrier`; ``z > 0`` (NaN: nothing detected, both 0).
    rho : float
        Barrier range, > 0 (else a ValueError).

    Returns
    -------
    dB_dz, dB_dJ : ndarray

    Examples
    --------
    >>> [round(float(d), 12) for d in log_barrier_partials(0.25, 1.0, 0.75)]
    [-4.197224577336, 0.274653072167]
    """
    _check_rho(rho)
    b, active = _shape(z, rho)
    z = np.asarray(z, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = 2.0 * (z - rho) * np.log(rho / z) - (z - rho) ** 2 / z
    slope = np.where(active, slope, 0.0)
    return (np.abs(J) + 1.0) * slope, np.sign(J) * b


def printed_potential(z, rho):
    """Eq. 4-1.1a as printed: ``U(z) = -z^2 log(1/z)`` on ``[0, rho]``, 0 beyond.

    Not a barrier: ``U(0) = 0``, it is negative on ``(0, 1)`` with its minimum
    ``-1/(2e)`` at ``z = e^{-1/2}``, and it jumps at ``z = rho`` unless
    ``rho = 1``. Offered as :class:`~models.avoidance.ApfParameters`'s
    ``potential="printed"``; the default is :func:`log_barrier`.

    Parameters
    ----------
    z : array_like
        Distance to the safety region (``d`` of Eq. 4-1.1b), >= 0; 0 at or below 0 and
        for NaN (nothing detected), as printed (no barrier).
    rho : float
        Repulsion range [m], > 0 (else a ValueError).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(printed_potential(0.0, 0.75)), round(float(printed_potential(0.5, 0.75)), 12)
    (0.0, -0.17328679514)
    """
    _check_rho(rho)
    z = np.asarray(z, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(z > 0, z * z * np.log(z), 0.0)
    return np.where(z <= rho, value, 0.0)


def printed_potential_slope(z, rho):
    """``dU/dz = z (2 log z + 1)`` of :func:`printed_potential` on ``[0, rho]``, 0 beyond.

    Parameters
    ----------
    z : array_like
        Distance, >= 0; 0 at or below 0 and for NaN, as :func:`printed_potential`.
    rho : float
        Repulsion range [m], > 0 (else a ValueError).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(printed_potential_slope(np.exp(-0.5), 0.75))
    0.0
    """
    _check_rho(rho)
    z = np.asarray(z, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(z > 0, z * (2.0 * np.log(z) + 1.0), 0.0)
    return np.where(z <= rho, value, 0.0)
