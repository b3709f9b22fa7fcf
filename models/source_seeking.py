"""Extremum-seeking source seeking of a unicycle (thesis Chapter 3), batched.

Two sensor designs:

* ``"fixed"`` (Eq. 3-1.3, 3-1.4): the sensor sits at distance ``R`` ahead of the
  centre, ``r_s = r_c + R e^{j theta}``; the dither enters the vehicle through
  ``Omega = alpha omega cos(omega t) + c xi sin(omega t)``.
* ``"oscillating"`` (Eq. 3-1.6 to 3-1.8): the sensor swings on an arm,
  ``r_s = r_c + R e^{j(theta + theta_s)}`` with ``theta_s = alpha sin(omega t)``;
  ``Omega = c xi sin(omega t)``.

Both use ``v = V_c + b xi`` (Eq. 3-1.4b; for the oscillating sensor the thesis's
paper version, Appendix D Eq. 5b) and a high-pass filter ``xi = HPF[J]``.

High-pass filter, continuous (Fig. 3-2): ``H(s) = s/(s + h)``, realised with
one state ``eta`` (the low-pass part)::

    xi = J - eta,    eta' = h xi        (so eta = h/(s+h) J,  xi = s/(s+h) J)

High-pass filter, discrete (Eq. 3-2.1): ``H(z) = (z - 1)/(z - e^{-hT})`` is
exactly the zero-order-hold discretisation of ``s/(s+h)`` (``control.c2d``),
with difference equation ``y(n) = e^{-hT} y(n-1) + x(n) - x(n-1)``.  The thesis
prints ``-e^{-hT} y(n-1)``, which is the difference equation of
``(z-1)/(z+e^{-hT})`` instead: its pole also lies inside the unit circle, but
at ``-e^{-hT}`` (near ``z = -1``), so it is no high-pass filter with cut-off
``h``: a differentiator at low frequency (gain ~ ``|omega| T / 2``) with gain
``2/(1 - e^{-hT})`` (80 for ``h = 1``, ``T = 1/40``) near the Nyquist frequency.
``discrete_filter_sign="c2d"`` (default) uses ``+e^{-hT}``;
``"thesis-printed"`` reproduces the printed sign.

Three implementation details the thesis leaves open are options too (defaults
keep the reading above):

* ``filter_period``: the period ``T_f`` in the pole ``e^{-h T_f}`` (default
  ``T``). A pole computed with the 100 Hz sensor period while the filter runs
  at 40 Hz (``T_f = 0.01``) lowers the cut-off to ``h T_f / T`` and scales the
  low-frequency output ``xi ~ T J'/(1 - e^{-h T_f})`` by ``T/T_f``.
* ``xi_scale``: a gain ``k_xi`` on the filter output before it enters
  Eq. 3-1.4 (``v = V_c + b k_xi xi``, ``Omega = ... + c k_xi xi sin``).
* ``dither_t0``: the time origin of the dither, ``sin(omega (t + t0))`` (and
  the arm angle of Eq. 3-1.7): 0 is the start of the run; a ROS node that uses
  the wall clock has an arbitrary origin.

Sampling the continuous filter exactly under a held ``J`` gives the c2d filter
itself (``eta(k+1) = e^{-hT} eta(k) + (1 - e^{-hT}) J(k)``, ``xi = J - eta``
has transfer function ``(z - 1)/(z - e^{-hT})``), so "the continuous filter"
in the sampled loop is no third form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from hybrid import validate
from hybrid.batch import stack_states

from ._operands import component, operand
from ._trig import cos, cos_sin, sin
from .drive import Drive, drive_rates
from .fields import QuadraticField, SignalField
from .unicycle import (
    ActuatorLag,
    UnicycleLimits,
    lagged_unicycle_rates,
    saturate,
    unicycle_rates,
)

__all__ = [
    "SourceSeekingParameters",
    "closed_loop_state_labels",
    "continuous_closed_loop_rhs",
    "continuous_drive",
    "continuous_hpf",
    "discrete_hpf_coefficients",
    "discrete_hpf_step",
    "es_inputs",
    "filter_pole",
    "initial_filter_state",
    "measure",
    "sensor_angle",
    "sensor_position",
]

SENSORS = ("fixed", "oscillating")
FILTER_SIGNS = ("c2d", "thesis-printed")
#: ROSbot velocity limits, Section 3-2.
ROSBOT_LIMITS = UnicycleLimits()
#: Field of the thesis's simulations, Section 3-3: Eq. 3-1.5 with f* = q_x = q_y = 1, source (0, 0).
THESIS_FIELD = QuadraticField()


@dataclass(frozen=True, kw_only=True)
class SourceSeekingParameters:
    """Tuning parameters of the source-seeking controller (thesis Chapter 3, Appendix A tables).

    Parameters
    ----------
    sensor : {"fixed", "oscillating"}
        Sensor design: Eq. 3-1.3/3-1.4 or Eq. 3-1.6 to 3-1.8.
    omega : float
        Dither frequency [rad/s], > 0.
    h : float
        High-pass filter cut-off [rad/s], > 0 (the thesis tables say "unitless").
    c : float
        Gain on the angular-gradient estimate ``xi sin(omega t)``.
    alpha : float
        Dither amplitude [rad]: of ``theta`` (fixed sensor, through
        ``alpha omega cos(omega t)``) or of ``theta_s`` (oscillating sensor).
    R : float
        Distance of the sensor from the vehicle centre [m], >= 0.
    b : float
        Gain of the derivative-like forward-velocity feedback (Eq. 3-1.4b); may be < 0.
    V_c : float
        Constant forward velocity [m/s].
    T : float
        Sampling period of the discrete controller [s], > 0.  Default 1/40 (40 Hz, Section 3-2).
    limits : UnicycleLimits
        Saturation of the velocity inputs.  Default: ROSbot, 1.0 m/s and 7.33 rad/s.
    field : SignalField
        Signal field.  Default: Eq. 3-1.5 with ``f* = 1``, ``q_x = q_y = 1``, source at origin.
    noise_std : float
        Standard deviation of additive Gaussian measurement noise on ``J``, >= 0.  Default 0.
    dither_t0 : float
        Time origin of the dither [s]: ``sin(omega (t + dither_t0))``.  Default 0.
    xi_scale : float
        Gain on the filter output before the control law, > 0.  Default 1.
    filter_period : float or None
        Period [s] used in the discrete filter's pole ``e^{-h filter_period}``, > 0;
        None (default) uses ``T``.
    discrete_filter_sign : {"c2d", "thesis-printed"}
        Sign of ``e^{-hT} y(n-1)`` in Eq. 3-2.1: ``"c2d"`` (``+``, the ZOH
        discretisation of ``s/(s+h)``) or ``"thesis-printed"`` (``-``).
    actuator_lag : ActuatorLag or None
        Optional first-order lag of the velocities (not in the thesis).  Default None.

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=-0.25, V_c=0.05)
    >>> round(p.filter_pole, 6)
    0.97531
    >>> SourceSeekingParameters(sensor="fixed", omega=0.5, h=-1.0, c=80, alpha=1.8,
    ...                         R=0.1, b=0.5, V_c=0.005)
    Traceback (most recent call last):
    ...
    ValueError: `h` must be > 0, got -1.0
    """

    sensor: Literal["fixed", "oscillating"]
    omega: float
    h: float
    c: float
    alpha: float
    R: float
    b: float
    V_c: float
    T: float = 1.0 / 40.0
    limits: UnicycleLimits = ROSBOT_LIMITS
    field: SignalField = THESIS_FIELD
    noise_std: float = 0.0
    dither_t0: float = 0.0
    xi_scale: float = 1.0
    filter_period: float | None = None
    discrete_filter_sign: Literal["c2d", "thesis-printed"] = "c2d"
    actuator_lag: ActuatorLag | None = None

    def __post_init__(self) -> None:
        if self.sensor not in SENSORS:
            raise ValueError(f"`sensor` must be one of {SENSORS}, got {self.sensor!r}")
        if self.discrete_filter_sign not in FILTER_SIGNS:
            raise ValueError(
                f"`discrete_filter_sign` must be one of {FILTER_SIGNS}, "
                f"got {self.discrete_filter_sign!r}"
            )
        checks = {
            "omega": validate.positive,
            "h": validate.positive,
            "T": validate.positive,
            "R": validate.nonnegative,
            "noise_std": validate.nonnegative,
            "xi_scale": validate.positive,
            "dither_t0": validate.finite,
            "c": validate.finite,
            "alpha": validate.finite,
            "b": validate.finite,
            "V_c": validate.finite,
        }
        for name, check in checks.items():
            object.__setattr__(self, name, check(name, getattr(self, name)))
        if self.filter_period is not None:
            object.__setattr__(
                self, "filter_period", validate.positive("filter_period", self.filter_period)
            )
        if not isinstance(self.limits, UnicycleLimits):
            raise TypeError(f"`limits` must be a UnicycleLimits, got {type(self.limits).__name__}")
        if not isinstance(self.field, SignalField):
            raise TypeError(
                "`field` must have value(x, y), gradient(x, y) and source, "
                f"got {type(self.field).__name__}"
            )
        if self.actuator_lag is not None and not isinstance(self.actuator_lag, ActuatorLag):
            raise TypeError(
                "`actuator_lag` must be an ActuatorLag or None, "
                f"got {type(self.actuator_lag).__name__}"
            )

    @property
    def filter_pole(self) -> float:
        """Coefficient ``p`` of ``y(n-1)`` in Eq. 3-2.1: ``e^{-hT}`` ("c2d") or ``-e^{-hT}``
        (with ``filter_period`` in place of ``T`` when it is set)."""
        return filter_pole(self)


def filter_pole(params):
    """Pole ``p`` of Eq. 3-2.1 from ``params.h``, ``params.T`` (or ``params.filter_period``)
    and ``params.discrete_filter_sign``; ``h`` may be an array (one pole per member).

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.5, V_c=0.005, filter_period=0.01)
    >>> round(float(filter_pole(p)), 6)
    0.99005
    """
    period = params.T if params.filter_period is None else params.filter_period
    if np.ndim(params.h) == 0 and np.ndim(period) == 0:
        pole = math.exp(-params.h * period)  # libm's exp: the bits of the reference loops
    else:
        pole = np.exp(np.multiply(params.h, -period))
    return pole if params.discrete_filter_sign == "c2d" else -pole


def sensor_angle(t, params: SourceSeekingParameters):
    """Sensor arm angle ``theta_s`` relative to the heading.

    ``alpha sin(omega t)`` for the oscillating sensor (Eq. 3-1.7); 0 for the fixed
    sensor (Eq. 3-1.3).

    Parameters
    ----------
    t : float or array_like
        Time [s].
    params : SourceSeekingParameters
        ``params.sensor`` selects the design; ``params.alpha`` [rad] and
        ``params.omega`` [rad/s] set the swing.

    Returns
    -------
    ndarray, shape of ``t``
        ``theta_s`` [rad].
    """
    if params.sensor == "fixed":
        return np.zeros_like(np.asarray(t, dtype=float))
    return params.alpha * sin(params.omega * (operand(t) + params.dither_t0))


def _sensor_xy(pose, t, params):
    pose = np.asarray(pose, dtype=float)
    cos_a, sin_a = cos_sin(component(pose, 2) + sensor_angle(t, params))
    return component(pose, 0) + params.R * cos_a, component(pose, 1) + params.R * sin_a


def sensor_position(pose, t, params: SourceSeekingParameters):
    """Sensor position ``r_s``, Eq. 3-1.3 (fixed) or Eq. 3-1.6/3-1.7 (oscillating).

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        ``(x, y, theta)`` of the vehicle centre.
    t : float or array_like
        Time [s], broadcastable against ``pose[..., 0]``.
    params : SourceSeekingParameters

    Returns
    -------
    ndarray, shape (..., 2)

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.5, V_c=0.005)
    >>> sensor_position([1.0, 2.0, 0.0], 0.0, p).tolist()
    [1.1, 2.0]
    """
    return stack_states(_sensor_xy(pose, t, params))


def measure(pose, t, params: SourceSeekingParameters, rng: np.random.Generator | None = None):
    """Signal strength ``J = f(r_s)`` at the sensor (Section 3-2, virtual sensor).

    Parameters
    ----------
    pose : array_like, shape (..., 3)
    t : float or array_like
    params : SourceSeekingParameters
    rng : numpy.random.Generator, optional
        Source of the measurement noise; required when ``params.noise_std > 0``.

    Returns
    -------
    ndarray, shape (...)
        ``f(r_s) + noise_std * N(0, 1)`` (a float for one pose).
    """
    value = params.field.value(*_sensor_xy(pose, t, params))
    if params.noise_std > 0.0:
        if rng is None:
            raise ValueError(
                f"noise_std is {params.noise_std!r} > 0: pass rng=numpy.random.default_rng(seed)"
            )
        value = value + rng.normal(0.0, params.noise_std, size=np.shape(value))
    return value


def es_inputs(xi, t, params: SourceSeekingParameters):
    """Unsaturated velocity inputs of the extremum-seeking controller.

    Fixed sensor, Eq. 3-1.4: ``Omega = alpha omega cos(omega t) + c xi sin(omega t)``.
    Oscillating sensor, Eq. 3-1.8: ``Omega = c xi sin(omega t)``.
    Both: ``v = V_c + b xi`` (Eq. 3-1.4b).  ``t`` is shifted by ``params.dither_t0``
    and ``xi`` multiplied by ``params.xi_scale`` (both neutral by default).

    Parameters
    ----------
    xi : array_like, shape (...)
        High-pass filtered measurement.
    t : float or array_like
        Time [s] (``k T`` in the sampled controller).
    params : SourceSeekingParameters

    Returns
    -------
    v, omega : ndarray, shape (...)
        Floats for one ``xi`` and one ``t``.
    """
    phase, xi = params.omega * (operand(t) + params.dither_t0), operand(xi)
    if not (isinstance(params.xi_scale, float) and params.xi_scale == 1.0):
        xi = params.xi_scale * xi
    omega = params.c * xi * sin(phase)
    if params.sensor == "fixed":
        omega = omega + params.alpha * params.omega * cos(phase)
    return params.V_c + params.b * xi, omega


def continuous_hpf(J, eta, params: SourceSeekingParameters):
    """Continuous high-pass filter ``s/(s+h)`` of Fig. 3-2 in state form.

    ``xi = J - eta`` and ``eta' = h xi``.

    Parameters
    ----------
    J : array_like, shape (...)
        Measurement ``J(r_s)``.
    eta : array_like, shape (...)
        Filter state (the low-pass part ``h/(s+h) J``).
    params : SourceSeekingParameters
        Only the cut-off ``params.h`` [rad/s] is used.

    Returns
    -------
    xi, eta_dot : ndarray
    """
    xi = operand(J) - operand(eta)
    return xi, params.h * xi


def initial_filter_state(pose, params: SourceSeekingParameters):
    """Filter state at ``t = 0`` with zero output: ``eta(0) = J(r_s(0))``, so ``xi(0) = 0``.

    The discrete counterpart is ``y(0) = 0`` with ``J(-1) := J(0)``.  Both are
    the convention of the reference implementations in the benchmarks (a filter
    that starts at rest); the thesis does not state the initialisation.

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        Initial ``(x, y, theta)`` of the vehicle centre.
    params : SourceSeekingParameters
        Sensor design and field; ``params.noise_std`` is ignored (the initial
        state uses the noiseless measurement).

    Returns
    -------
    ndarray, shape (...)
        ``eta(0)``.
    """
    return measure(pose, 0.0, _noiseless(params))


def _noiseless(params):
    return params if params.noise_std == 0.0 else replace(params, noise_std=0.0)


def discrete_hpf_coefficients(params: SourceSeekingParameters):
    """Numerator and denominator of the discrete filter of Eq. 3-2.1, descending powers of z.

    Returns
    -------
    num, den : ndarray, shape (2,)
        ``[1, -1]`` and ``[1, -p]`` with ``p = params.filter_pole``; for the
        default ``"c2d"`` sign this is ``(z - 1)/(z - e^{-hT})``, equal to
        ``control.c2d(control.tf([1, 0], [1, h]), T, "zoh")``.
    """
    return np.array([1.0, -1.0]), np.array([1.0, -params.filter_pole])


def discrete_hpf_step(y_prev, J, J_prev, params: SourceSeekingParameters, out=None):
    """One step of the difference equation of Eq. 3-2.1: ``y(n) = p y(n-1) + J(n) - J(n-1)``.

    ``p = e^{-hT}`` by default (``"c2d"``), ``-e^{-hT}`` with
    ``discrete_filter_sign="thesis-printed"``.

    Parameters
    ----------
    y_prev, J, J_prev : array_like, shape (...)
    params : SourceSeekingParameters
    out : ndarray, optional
        Where to write ``y(n)``; may be ``y_prev`` (in-place update).

    Returns
    -------
    ndarray

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.5, V_c=0.005)
    >>> round(float(discrete_hpf_step(1.0, 0.0, 0.0, p)), 6)
    0.97531
    """
    y = np.multiply(y_prev, params.filter_pole, out=out)
    y += J
    y -= J_prev
    return y


def closed_loop_state_labels(
    params: SourceSeekingParameters, drive: Drive | None = None
) -> tuple[str, ...]:
    """Names of the components of ``z`` in :func:`continuous_closed_loop_rhs`.

    Parameters
    ----------
    params : SourceSeekingParameters
        Only ``params.actuator_lag`` matters: with a lag the state gains
        ``v_a`` and ``omega_a``.
    drive : Drive or None
        A drive that is not kinematic adds ``v_a`` and ``omega_a`` too.

    Returns
    -------
    tuple of str
        ``("x", "y", "theta", "eta")``, or
        ``("x", "y", "theta", "v_a", "omega_a", "eta")`` with an actuator lag
        or a drive.
    """
    if params.actuator_lag is None and continuous_drive(params, drive) is None:
        return ("x", "y", "theta", "eta")
    return ("x", "y", "theta", "v_a", "omega_a", "eta")


def continuous_drive(params: SourceSeekingParameters, drive: Drive | None) -> Drive | None:
    """The drive the continuous loop integrates: ``drive``, or None when it is kinematic.

    Parameters
    ----------
    params : SourceSeekingParameters
    drive : Drive or None

    Returns
    -------
    Drive or None
        None for no drive or a kinematic one (Eq. 3-1.2: no velocity states).

    Raises
    ------
    ValueError
        With both ``params.actuator_lag`` and a drive (two plants between
        commands and vehicle), or a drive with a ``command_rate`` (a sampled
        system, see :func:`models.drive.drive_rates`).

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="fixed", omega=0.5, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.5, V_c=0.005)
    >>> continuous_drive(p, Drive()) is None
    True
    """
    if drive is None or drive.is_kinematic:
        return None
    if params.actuator_lag is not None:
        raise ValueError("give either params.actuator_lag or a drive, not both")
    if drive.command_rate is not None:
        raise ValueError(
            f"the continuous loop reads commands continuously; a drive with "
            f"command_rate={drive.command_rate:g} Hz runs only in the sampled loop"
        )
    return drive


def continuous_closed_loop_rhs(t, z, params: SourceSeekingParameters, drive: Drive | None = None):
    """Right-hand side of the continuous closed loop of Fig. 3-2 (any sensor), batched.

    ``z = (x, y, theta, eta)``: Eq. 3-1.2 driven by the saturated inputs of
    :func:`es_inputs`, with ``xi = J(r_s) - eta`` and ``eta' = h xi``.  With an
    actuator lag, ``z = (x, y, theta, v_a, omega_a, eta)`` (see
    :func:`models.unicycle.lagged_unicycle_rates`); with a drive that is not
    kinematic the same state, the actual velocities following the saturated
    commands by :func:`models.drive.drive_rates` (the ROSbot drive of the 40 Hz
    loop, its rate limits regularised).

    Parameters
    ----------
    t : float
    z : array_like, shape (..., 4) or (..., 6)
    params : SourceSeekingParameters
        ``noise_std`` must be 0: a noisy right-hand side is not an ODE.
    drive : Drive or None
        The drive between commands and vehicle (:func:`continuous_drive`);
        default None, Eq. 3-1.2.

    Returns
    -------
    ndarray, same shape as ``z``

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.0, V_c=0.1)
    >>> continuous_closed_loop_rhs(0.0, [3.0, 3.0, 0.0, -17.0], p).shape
    (4,)
    >>> z = [3.0, 3.0, 0.0, 0.0, 0.0, -17.0]
    >>> float(continuous_closed_loop_rhs(0.0, z, p, Drive(accel=0.3, angular_accel=3.0))[3])
    0.3
    """
    if params.noise_std > 0.0:
        raise ValueError(
            f"continuous_closed_loop_rhs is deterministic; noise_std must be 0, "
            f"got {params.noise_std!r}"
        )
    drive = continuous_drive(params, drive)
    z = np.asarray(z, dtype=float)
    xi, eta_dot = continuous_hpf(measure(z[..., :3], t, params), component(z, -1), params)
    v, omega = saturate(*es_inputs(xi, t, params), params.limits)
    rates = np.empty(z.shape)
    if drive is not None:
        v_a, omega_a = z[..., 3], z[..., 4]
        rates[..., :3] = unicycle_rates(z[..., :3], v_a, omega_a)
        rates[..., 3], rates[..., 4] = drive_rates(v_a, omega_a, v, omega, drive)
    elif params.actuator_lag is None:
        rates[..., :3] = unicycle_rates(z[..., :3], v, omega)
    else:
        rates[..., :5] = lagged_unicycle_rates(z[..., :5], v, omega, params.actuator_lag)
    rates[..., -1] = eta_dot
    return rates
