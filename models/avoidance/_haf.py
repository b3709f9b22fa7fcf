"""The hybrid adaptive feedback (HAF) of Section 4-2: Eq. 4-2.1 and Algorithm 1, batched.

Signs. The thesis writes the mode-dependent signal for a law that minimises,
``J_q = -J + B(d_q, J)`` (Eq. 4-2.1); the extremum seekers of Chapter 3
maximise, so they are fed ``-J_q = J - B(d_q, J)`` (:func:`haf_signal`).

The ratio test of Algorithm 1, ``J_1 >= (mu - lambda) J_2``, compares two
costs and means something only when both are positive; the printed
``-J + B`` is negative wherever ``J > B`` (near the source of Eq. 3-1.5, where
``J > 0``). With ``ratio_costs="positive"`` (default) the test compares
``P_q = |J| + 1 + B(d_q, J) >= 1``, which equals ``-J + B + 1`` wherever
``J <= 0`` (everywhere within the detection perimeter in the thesis's
scenarios) and needs no knowledge of ``f*``; ``"printed"`` compares ``-J + B``;
``"barrier"`` compares the mode's barrier alone, ``B(d_q, J)``: where both
barriers are zero (both cuts farther than ``sqrt(rho)``) the test
``0 >= (mu - lambda) 0`` holds in either mode, and the law toggles between 1
and 2 at every evaluation (the reading that gives Fig. 4-13b's switching, see
docs/thesis-mapping.md).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np

from hybrid import validate

from .._operands import operand, where
from ._barrier import log_barrier
from ._options import EVALUATION_POINTS, check_choice

__all__ = [
    "HafParameters",
    "ModeInputs",
    "haf_cost",
    "haf_signal",
    "mode_update",
    "ratio_costs",
]

RATIO_COSTS = ("positive", "printed", "barrier")
ROTATIONS = ("lines", "figure")
PHI_FILTERS = ("moving-average", "first-order")
ENTRIES = ("nearer-cut", "mode-1")


@dataclass(frozen=True, kw_only=True)
class HafParameters:
    """Parameters of the HAF (tables of Figs. 4-13, 4-15, B-5, B-6).

    Parameters
    ----------
    kappa : float
        Detection perimeter [m], > 0: modes 1 and 2 are used within ``kappa``
        of the obstacle's centre. Thesis: 3.
    mu : float
        Hysteresis of the ratio test, > 1. Thesis: ``mu - lambda = 1e4``
        (Fig. 4-13) or ``1e5`` (Fig. 4-15).
    lam : float
        The overlap parameter ``lambda``, in ``(0, mu - 1)``.
    rho : float
        Range of the barrier (Eq. 4-2.2) in the squared distance ``d_q`` [m^2],
        > 0. Thesis: 0.75 (Fig. 4-13), 1.25 (Fig. 4-15).
    h : float
        Clearance between the detected circle and the faces of the virtual box
        [m], >= 0. Thesis: 0.5.
    evaluate_at : {"sensor", "centre", "lidar"}
        Where a closed loop evaluates ``d_q`` and the barrier: at the signal
        sensor (default), at the robot's centre, or at the ROSbot's LiDAR,
        0.02 m ahead of the centre.
    sensor_fraction : float
        ``beta`` in ``[0, 1]``: with ``evaluate_at="sensor"`` the barrier is
        evaluated at ``r_c + beta (r_s - r_c)``, between the centre and the
        sensor (default 1: the sensor itself; see docs/thesis-mapping.md,
        "Where the barrier is evaluated").
    ratio_costs : {"positive", "printed", "barrier"}
        The costs the ratio test compares (module docstring): ``|J| + 1 + B``
        (default), ``-J + B`` or ``B`` alone.
    phi_samples : int
        Length ``N`` of the moving average of ``phi`` (Section 4-2-2), >= 1.
        Thesis: 2500.
    phi_rate : float
        Rate [Hz] at which those samples are taken, > 0. Default 100 Hz, the
        rate of the ``/obstacles`` and ``/signal_strength`` topics the HAF node
        consumes (Section 4-3): a window of ``N / phi_rate = 25 s``.
    phi_filter : {"moving-average", "first-order"}
        The low-pass of ``phi`` in the 40 Hz leader: the thesis's moving average
        over the window (default; ``N`` states), or the first-order low-pass
        with the same delay at low frequency, time constant ``phi_window / 2``
        (one state, for large batches). The continuous leader always uses the
        first-order form (a moving average is no ODE).
    rotate : {"lines", "figure"}
        What the filtered ``phi`` turns (Fig. 4-8): the partition lines about the
        box corner, the box keeping its corner towards the robot (default), or
        the whole figure, box included, about the obstacle's centre.
    entry : {"nearer-cut", "mode-1"}
        The mode chosen from ``q = 0`` in ``O_1 n O_2``: Algorithm 1's
        ``q+ = 1 if z_1 > z_2 else 2`` (default: the mode whose cut is farther),
        or always 1, as the paper in the thesis's appendix describes the law
        ("if the state is q = 0, then as initial mode q = 1 is selected").

    Examples
    --------
    >>> p = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)
    >>> p.mu - p.lam, p.phi_window
    (10000.0, 25.0)
    >>> HafParameters(kappa=3.0, mu=0.5, lam=0.1)
    Traceback (most recent call last):
    ...
    ValueError: `mu` must be > 1, got 0.5
    >>> HafParameters(kappa=3.0, mu=2.0, lam=1.5)
    Traceback (most recent call last):
    ...
    ValueError: `lam` must be in (0, mu - 1) = (0, 1.0), got 1.5
    """

    kappa: float
    mu: float
    lam: float
    rho: float = 0.75
    h: float = 0.5
    evaluate_at: Literal["sensor", "centre", "lidar"] = "sensor"
    sensor_fraction: float = 1.0
    ratio_costs: Literal["positive", "printed", "barrier"] = "positive"
    phi_samples: int = 2500
    phi_rate: float = 100.0
    phi_filter: Literal["moving-average", "first-order"] = "moving-average"
    rotate: Literal["lines", "figure"] = "lines"
    entry: Literal["nearer-cut", "mode-1"] = "nearer-cut"

    def __post_init__(self) -> None:
        object.__setattr__(self, "kappa", validate.positive("kappa", self.kappa))
        mu = validate.positive("mu", self.mu)
        if not mu > 1.0:
            raise ValueError(f"`mu` must be > 1, got {self.mu!r}")
        lam = validate.finite("lam", self.lam)
        if not 0.0 < lam < mu - 1.0:
            raise ValueError(f"`lam` must be in (0, mu - 1) = (0, {mu - 1.0!r}), got {self.lam!r}")
        object.__setattr__(self, "mu", mu)
        object.__setattr__(self, "lam", lam)
        object.__setattr__(self, "rho", validate.positive("rho", self.rho))
        object.__setattr__(self, "h", validate.nonnegative("h", self.h))
        check_choice("evaluate_at", self.evaluate_at, EVALUATION_POINTS)
        fraction = validate.in_range("sensor_fraction", self.sensor_fraction, 0.0, 1.0)
        object.__setattr__(self, "sensor_fraction", fraction)
        check_choice("ratio_costs", self.ratio_costs, RATIO_COSTS)
        check_choice("rotate", self.rotate, ROTATIONS)
        check_choice("phi_filter", self.phi_filter, PHI_FILTERS)
        check_choice("entry", self.entry, ENTRIES)
        if not (isinstance(self.phi_samples, (int, np.integer)) and self.phi_samples >= 1):
            raise ValueError(f"`phi_samples` must be an integer >= 1, got {self.phi_samples!r}")
        object.__setattr__(self, "phi_rate", validate.positive("phi_rate", self.phi_rate))

    @property
    def ratio(self) -> float:
        """``mu - lambda``, the factor of the ratio test."""
        return self.mu - self.lam

    @property
    def phi_window(self) -> float:
        """Length [s] of the moving average of ``phi``: ``phi_samples / phi_rate``."""
        return self.phi_samples / self.phi_rate


def haf_cost(J, z_q, rho):
    """The mode-dependent cost of Eq. 4-2.1 as printed (to be minimised): ``-J + B(d_q, J)``.

    Parameters
    ----------
    J : array_like
        Measured signal.
    z_q : array_like
        ``d_q``, squared distance to ``R^2 \\ O_q``.
    rho : float
        Barrier range [m^2].

    Returns
    -------
    ndarray

    Examples
    --------
    >>> float(haf_cost(-17.0, 2.0, 0.75))
    17.0
    """
    return -operand(J) + log_barrier(z_q, J, rho)


def haf_signal(J, z_q, q, rho):
    """The signal fed to the maximising extremum seeker: ``J`` in mode 0, ``-J_q = J - B`` else.

    Parameters
    ----------
    J : array_like, shape (...)
        Measured signal.
    z_q : array_like, shape (...)
        ``d_q`` of the current mode (ignored in mode 0).
    q : array_like, shape (...)
        Mode, 0, 1 or 2.
    rho : float
        Barrier range [m^2].

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> haf_signal(-17.0, 0.25, np.array([0, 1]), 0.75).round(6).tolist()
    [-17.0, -21.943755]
    """
    J = operand(J)
    return where(_mode(q) == 0, J, -haf_cost(J, z_q, rho))


def ratio_costs(J, z1, z2, params: HafParameters):
    """The two costs the ratio test of Algorithm 1 compares (module docstring).

    Parameters
    ----------
    J : array_like
        Measured signal.
    z1, z2 : array_like
        ``d_1`` and ``d_2``.
    params : HafParameters
        ``ratio_costs`` selects ``|J| + 1 + B`` (default), ``-J + B`` or ``B``.

    Returns
    -------
    c1, c2 : ndarray
        ``+inf`` where ``d_q = 0``.

    Examples
    --------
    >>> p = HafParameters(kappa=3.0, mu=2.0, lam=0.5)
    >>> [float(c) for c in ratio_costs(0.5, 2.0, 2.0, p)]
    [1.5, 1.5]
    >>> barrier = HafParameters(kappa=3.0, mu=2.0, lam=0.5, ratio_costs="barrier")
    >>> [float(c) for c in ratio_costs(0.5, 2.0, 2.0, barrier)]
    [0.0, 0.0]
    """
    if params.ratio_costs == "printed":
        return haf_cost(J, z1, params.rho), haf_cost(J, z2, params.rho)
    if params.ratio_costs == "barrier":
        return log_barrier(z1, J, params.rho), log_barrier(z2, J, params.rho)
    base = abs(operand(J)) + 1.0
    return base + log_barrier(z1, J, params.rho), base + log_barrier(z2, J, params.rho)


class ModeInputs(NamedTuple):
    """What Algorithm 1 reads at one instant, for one vehicle or a batch.

    Attributes
    ----------
    z : ndarray
        Squared distance from the robot to the obstacle's centre (the algorithm's ``z``).
    z1, z2 : ndarray
        ``d_1``, ``d_2``: squared distances to ``R^2 \\ O_1`` and ``R^2 \\ O_2``.
    signed1, signed2 : ndarray
        Signed distances to the same sets (``> 0`` on ``O_q``): the continuous
        margins an event-locating solver root-finds on.
    c1, c2 : ndarray
        The costs of the ratio test (:func:`ratio_costs`).
    """

    z: np.ndarray
    z1: np.ndarray
    z2: np.ndarray
    signed1: np.ndarray
    signed2: np.ndarray
    c1: np.ndarray
    c2: np.ndarray


def mode_update(q, inputs: ModeInputs, params: HafParameters):
    """Algorithm 1, the mode update law ``q+`` (thesis Section 4-2, from Poveda et al. 2018).

    ::

        if sqrt(z) <= kappa:
            if r not in O1:        q+ = 2
            elif r not in O2:      q+ = 1
            elif q == 1:           q+ = 2 if J1 >= (mu - lambda) J2 else 1
            elif q == 2:           q+ = 1 if J2 >= (mu - lambda) J1 else 2
            else:                  q+ = 1 if z1 > z2 else 2
        else:                      q+ = 0

    ``r not in O_q`` is ``signed_q <= 0`` (``d_q = 0``); ``J_q`` are the costs
    ``c_q`` of :func:`ratio_costs`. With ``entry="mode-1"`` the last branch is
    ``q+ = 1``.

    Parameters
    ----------
    q : array_like of int, shape (...)
        Current mode, 0, 1 or 2.
    inputs : ModeInputs
        The instant's quantities, broadcastable against ``q``.
    params : HafParameters
        ``kappa`` and ``mu - lambda``.

    Returns
    -------
    ndarray of int, shape (...)

    Examples
    --------
    >>> p = HafParameters(kappa=3.0, mu=2.0, lam=0.5)
    >>> far = ModeInputs(z=16.0, z1=1.0, z2=1.0, signed1=1.0, signed2=1.0, c1=1.0, c2=1.0)
    >>> int(mode_update(1, far, p))
    0
    >>> tie = far._replace(z=4.0)
    >>> int(mode_update(0, tie, p)), int(mode_update(1, tie, p)), int(mode_update(2, tie, p))
    (2, 1, 2)
    >>> int(mode_update(0, tie._replace(z2=2.0), p))   # mode 1's cut is the nearer
    2
    >>> int(mode_update(0, tie._replace(z2=2.0), HafParameters(kappa=3.0, mu=2.0, lam=0.5,
    ...                                                        entry="mode-1")))
    1
    """
    q = _mode(q)
    inside = inputs.z <= params.kappa**2
    out1, out2 = inputs.signed1 <= 0, inputs.signed2 <= 0
    m = params.ratio
    with np.errstate(invalid="ignore"):  # inf >= m inf: False, as in the automaton's guards
        leave1 = inputs.c1 >= m * inputs.c2
        leave2 = inputs.c2 >= m * inputs.c1
    entry = 1 if params.entry == "mode-1" else where(inputs.z1 > inputs.z2, 1, 2)
    ratio_test = where(q == 1, where(leave1, 2, 1), where(q == 2, where(leave2, 1, 2), entry))
    return where(inside, where(out1, 2, where(out2, 1, ratio_test)), 0)  # numpy.select's order


def _mode(q):
    """The mode ``q``: a number stays a number (one vehicle, :mod:`models._operands`)."""
    return q if isinstance(q, (int, float)) else np.asarray(q)
