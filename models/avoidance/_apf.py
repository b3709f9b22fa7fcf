"""The artificial potential function (APF) of Section 4-1 and Fig. 4-11, batched.

A safety region of ``h_apf`` around the detected circle (a disc of radius
``r + h_apf``, or the diamond virtual box of Fig. B-4), and a repulsion range
``rho_apf``; the potential is added to the measured signal (Eq. 4-1.2).
Extremum seeking maximises, so the signal fed to it is ``J - B`` for the
logarithmic barrier of Eq. 4-2.2 (default: a barrier in the squared distance
``z`` to the safety region, exactly as the HAF's ``d_q``) and ``J + U(d)`` for
the potential of Eq. 4-1.1a as printed (in the distance ``d``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from hybrid import validate

from ._barrier import (
    log_barrier,
    log_barrier_partials,
    printed_potential,
    printed_potential_slope,
)
from ._geometry import Clearance, box_clearance, circle_clearance
from ._options import EVALUATION_POINTS, check_choice

__all__ = ["ApfParameters", "apf_clearance", "apf_signal", "apf_signal_gradient"]

SHAPES = ("circle", "diamond")
POTENTIALS = ("log-barrier", "printed")


@dataclass(frozen=True, kw_only=True)
class ApfParameters:
    """Parameters of the APF of Fig. 4-11 (Fig. 4-12c: ``rho_apf = 0.75``, ``h_apf = 0.5``).

    Parameters
    ----------
    rho : float
        Repulsion range ``rho_apf``, > 0: in m^2 (of the squared distance ``z``)
        for the logarithmic barrier, in m (of the distance) for the printed
        potential. Default 0.75.
    h : float
        Safety margin ``h_apf`` around the detected circle [m], >= 0: the safety
        region is the disc of radius ``r + h`` (or the virtual box of half-side
        ``r + h``). Default 0.5.
    shape : {"circle", "diamond"}
        The safety region: the disc of Fig. 4-11, or the virtual box of
        Fig. B-4 with a corner towards the robot. Default ``"circle"``.
    potential : {"log-barrier", "printed"}
        Eq. 4-2.2 in the squared distance (default), or Eq. 4-1.1a as printed in
        the distance (not a barrier: see :func:`~models.avoidance.printed_potential`).
    evaluate_at : {"sensor", "centre", "lidar"}
        Where the closed loop evaluates the potential: at the signal sensor
        (default), at the robot's centre, or at the ROSbot's LiDAR, 0.02 m ahead
        of the centre (``models.avoidance._options.LIDAR_OFFSET``).
    sensor_fraction : float
        ``beta`` in ``[0, 1]``: with ``evaluate_at="sensor"`` the barrier is
        evaluated at ``r_c + beta (r_s - r_c)``, between the centre and the
        sensor (default 1: the sensor itself; see docs/thesis-mapping.md,
        "Where the barrier is evaluated").

    Examples
    --------
    >>> ApfParameters().rho
    0.75
    >>> ApfParameters(rho=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: `rho` must be > 0, got -1.0
    """

    rho: float = 0.75
    h: float = 0.5
    shape: Literal["circle", "diamond"] = "circle"
    potential: Literal["log-barrier", "printed"] = "log-barrier"
    evaluate_at: Literal["sensor", "centre", "lidar"] = "sensor"
    sensor_fraction: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "rho", validate.positive("rho", self.rho))
        fraction = validate.in_range("sensor_fraction", self.sensor_fraction, 0.0, 1.0)
        object.__setattr__(self, "sensor_fraction", fraction)
        object.__setattr__(self, "h", validate.nonnegative("h", self.h))
        check_choice("shape", self.shape, SHAPES)
        check_choice("potential", self.potential, POTENTIALS)
        check_choice("evaluate_at", self.evaluate_at, EVALUATION_POINTS)


def apf_clearance(point, center, radius, params: ApfParameters, axis=None) -> Clearance:
    """Clearance of ``point`` to the APF's safety region (Fig. 4-11, or Fig. B-4's box).

    Parameters
    ----------
    point : array_like, shape (..., 2)
        Where the potential is evaluated.
    center : array_like, shape (..., 2)
        Detected centre.
    radius : array_like, shape (...)
        Detected radius, >= 0 (0: a point; NaN: no circle, a NaN clearance).
    params : ApfParameters
    axis : array_like, shape (...), optional
        Direction of the diamond's near corner [rad]; default: from the centre
        towards ``point`` (the corner closest to it). Ignored for the circle.

    Returns
    -------
    Clearance

    Examples
    --------
    >>> c = apf_clearance([3.0, 0.0], [0.0, 0.0], 0.5, ApfParameters())
    >>> float(c.z)
    4.0
    """
    if params.shape == "circle":
        radius = np.asarray(radius, dtype=float)
        if (radius < 0.0).any():  # -h would pass as a point once h is added: named here
            validate.nonnegative_everywhere("radius", radius, nan="no circle")
        return circle_clearance(point, center, radius + params.h)
    if axis is None:
        offset = np.asarray(point, dtype=float) - np.asarray(center, dtype=float)
        axis = np.arctan2(offset[..., 1], offset[..., 0])
    return box_clearance(point, center, radius, params.h, axis)


def _potential(J, clearance: Clearance, params: ApfParameters):
    """The potential's value and its partials in ``z`` (squared distance) and ``J``."""
    if params.potential == "log-barrier":
        slope, d_J = log_barrier_partials(clearance.z, J, params.rho)
        return log_barrier(clearance.z, J, params.rho), slope, d_J
    d = np.sqrt(clearance.z)
    # -U (a cost) in the distance d; dd/dz = 1 / (2 d)
    slope = np.divide(
        -printed_potential_slope(d, params.rho), 2.0 * d, out=np.zeros(np.shape(d)), where=d > 0
    )
    return -printed_potential(d, params.rho), slope, np.zeros(np.shape(d))


def floored_apf_signal(J, point, center, radius, params: ApfParameters, axis, z_floor):
    """:func:`apf_signal` with the squared distance floored at ``z_floor`` (closed loops:
    finite where an ODE stage or a sample lands inside the safety region)."""
    clearance = apf_clearance(point, center, radius, params, axis)
    clearance = clearance._replace(z=np.maximum(clearance.z, z_floor))
    cost, _, _ = _potential(J, clearance, params)
    return J - cost


def apf_signal(J, point, center, radius, params: ApfParameters, axis=None):
    """The signal fed to the maximising extremum seeker, Eq. 4-1.2.

    ``J - B(z, J)`` with the barrier of Eq. 4-2.2 (``z`` the squared distance to
    the safety region), or ``J + U(d)`` with the printed Eq. 4-1.1a (``d`` the
    distance).

    Parameters
    ----------
    J : array_like, shape (...)
        The measured signal.
    point, center, radius, params, axis
        As for :func:`apf_clearance`.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    Far from the safety region the signal is the measurement; close to it, less.

    >>> p = ApfParameters()
    >>> float(apf_signal(-17.0, [3.0, 0.0], [0.0, 0.0], 0.5, p))
    -17.0
    >>> float(apf_signal(-17.0, [1.5, 0.0], [0.0, 0.0], 0.5, p)) < -17.0
    True
    """
    cost, _, _ = _potential(J, apf_clearance(point, center, radius, params, axis), params)
    return J - cost


def apf_signal_gradient(J, grad_J, point, center, radius, params: ApfParameters):
    """:func:`apf_signal` and its gradient in ``point`` (the potential evaluated at ``point``).

    Parameters
    ----------
    J : array_like, shape (...)
        Signal at ``point``.
    grad_J : array_like, shape (..., 2)
        Its gradient at ``point``.
    point, center, radius, params
        As for :func:`apf_clearance`; the diamond's axis follows ``point`` and
        is held fixed in the derivative (the corner faces the point).

    Returns
    -------
    signal : ndarray, shape (...)
    gradient : ndarray, shape (..., 2)
        NaN inside the safety region, where the barrier is infinite (an ODE
        solver's trial stage there makes it refuse the step).

    Examples
    --------
    >>> s, g = apf_signal_gradient(-17.0, [-6.0, 0.0], [3.0, 0.0], [0.0, 0.0], 0.5,
    ...                            ApfParameters())
    >>> g.tolist()
    [-6.0, 0.0]
    """
    clearance = apf_clearance(point, center, radius, params)
    cost, slope, d_J = _potential(J, clearance, params)
    grad_J = np.asarray(grad_J, dtype=float)
    grad_z = 2.0 * (np.asarray(point, dtype=float) - clearance.nearest)
    with np.errstate(invalid="ignore"):  # NaN inside the region (z = 0): an ODE step is refused
        gradient = grad_J - slope[..., None] * grad_z - d_J[..., None] * grad_J
    return J - cost, gradient
