"""Drive dynamics between the commanded and the actual velocities (not in the thesis), batched.

Eq. 3-1.2 takes the commanded ``(v, Omega)`` as the vehicle's velocities. The
thesis's runs are Gazebo simulations of the Husarion ROSbot, whose drive
plugin follows ``cmd_vel`` with wheel torque and wheel acceleration limits and
(in the ``libgazebo_ros_skid_steer_drive`` model of husarion/rosbot_ros)
updates its wheel commands at 10 Hz. :class:`Drive` models that chain, one
velocity at a time, with state ``w`` (the actual velocity) following the held
command ``c``::

    w' = clip((c - w)/tau, -a, a)

a first-order lag of time constant ``tau`` whose rate is bounded by ``a``:
``tau = 0`` is a pure rate limit (a ramp at ``a`` to the command), ``a = inf``
a pure lag, both at their defaults the kinematic model (``w = c``). Over a
sample interval of length ``T`` the solution is exact and in closed form: a
ramp at ``+-a`` while ``|c - w| > a tau``, then the exponential.
:func:`drive_interval` returns the velocity at the end of the interval and its
mean over the interval; the sampled loop moves the vehicle along the arc of
the mean velocities (exact for the distance travelled on a straight line).

Optionally the drive reads the latest command at its own ``command_rate`` (the
plugin's update rate) instead of at every controller sample.

In continuous time (the loop of Fig. 3-2 with the drive, :func:`drive_rates`)
the same ODE is the flow of the velocities. With ``tau = 0`` it is the
discontinuous ``w' = a sign(c - w)``; :func:`drive_rates` regularises it by
flooring the lag at :data:`REGULARISATION_TAU`, which is ``Drive(tau=tau_reg)``
exactly, so :func:`drive_interval` with that lag is its solution under a held
command, and its distance from the pure rate limit's ramp is at most
``a tau_reg`` in velocity (the ramp then ends within ``tau_reg`` of the exact one).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hybrid import validate

__all__ = ["KINEMATIC", "REGULARISATION_TAU", "Drive", "drive_interval", "drive_rates"]


@dataclass(frozen=True)
class Drive:
    """Lag, acceleration limits and command rate of the ROSbot's drive.

    Parameters
    ----------
    tau : float
        Time constant [s] of the first-order lag of ``v`` (and of ``Omega``
        unless ``tau_omega`` is given), >= 0.  Default 0 (no lag).
    accel : float
        Bound on ``|v'|`` [m/s^2], > 0.  Default ``inf`` (no limit).
    angular_accel : float
        Bound on ``|Omega'|`` [rad/s^2], > 0.  Default ``inf``.
    tau_omega : float or None
        Time constant [s] of the lag of ``Omega``, >= 0; None (default) uses ``tau``.
    command_rate : float or None
        Rate [Hz] at which the drive reads the latest command, > 0; None
        (default) reads it at every controller sample.

    Examples
    --------
    >>> Drive().is_kinematic
    True
    >>> Drive(tau=0.2, command_rate=10.0).tau_omega_value
    0.2
    >>> Drive(accel=0.0)
    Traceback (most recent call last):
    ...
    ValueError: `accel` must be > 0, got 0.0
    """

    tau: float = 0.0
    accel: float = math.inf
    angular_accel: float = math.inf
    tau_omega: float | None = None
    command_rate: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "tau", validate.nonnegative("tau", self.tau))
        for name in ("accel", "angular_accel"):
            value = float(getattr(self, name))
            if not value > 0.0:  # inf allowed, NaN refused
                raise ValueError(f"`{name}` must be > 0, got {value!r}")
            object.__setattr__(self, name, value)
        if self.tau_omega is not None:
            object.__setattr__(self, "tau_omega", validate.nonnegative("tau_omega", self.tau_omega))
        if self.command_rate is not None:
            object.__setattr__(
                self, "command_rate", validate.positive("command_rate", self.command_rate)
            )

    @property
    def tau_omega_value(self) -> float:
        """Time constant of the ``Omega`` lag: ``tau_omega``, or ``tau`` when it is None."""
        return self.tau if self.tau_omega is None else self.tau_omega

    @property
    def is_kinematic(self) -> bool:
        """True when the actual velocities equal the commands at every sample (Eq. 3-1.2)."""
        return (
            self.tau == 0.0
            and self.tau_omega_value == 0.0
            and math.isinf(self.accel)
            and math.isinf(self.angular_accel)
            and self.command_rate is None
        )


#: The kinematic model of Eq. 3-1.2: velocities equal to the commands.
KINEMATIC = Drive()

#: Least lag [s] of the continuous-time drive (:func:`drive_rates`): far below the
#: drive's own time scales (0.025 s per sample, seconds to ramp across the ROSbot's
#: velocity range at 0.3 m/s^2 and 3 rad/s^2), its velocity error is at most
#: ``a tau_reg`` (3e-4 m/s, 3e-3 rad/s), yet stiff only to a rate ``1/tau_reg``.
REGULARISATION_TAU = 1e-3


def _follow(w0, c, tau, a, T):
    """End value and mean of ``w' = clip((c - w)/tau, -a, a)`` over ``[0, T]``, ``w(0) = w0``."""
    w0, c = np.asarray(w0, dtype=float), np.asarray(c, dtype=float)
    tau, a = np.asarray(tau, dtype=float), np.asarray(a, dtype=float)
    error = c - w0
    size = np.abs(error)
    with np.errstate(divide="ignore", invalid="ignore"):
        # ramp at the rate bound while |c - w| > a tau: for |e0|/a - tau seconds
        ramp = np.clip(size / a - tau, 0.0, T)
        w_ramp = w0 + np.sign(error) * np.where(ramp > 0.0, a * ramp, 0.0)
        rest = T - ramp
        lagged = tau > 0.0
        # without a lag the command is reached at the end of the ramp (rest > 0), or not at all
        decay = np.where(lagged, np.exp(-rest / np.where(lagged, tau, 1.0)), rest <= 0.0)
    left = c - w_ramp  # error when the exponential phase starts
    end = c - left * decay
    area = ramp * (w0 + w_ramp) / 2.0 + c * rest - left * tau * (1.0 - decay)
    return end, area / T


def drive_interval(
    v0, omega0, v_cmd, omega_cmd, drive: Drive, T, *, tau=None, accel=None, angular_accel=None
):
    """Actual velocities over one sample interval of the drive of :class:`Drive`.

    Solves ``w' = clip((c - w)/tau, -a, a)`` exactly over ``[t, t + T]`` for
    ``w = v`` (``tau``, ``accel``) and ``w = Omega`` (``tau_omega``,
    ``angular_accel``) under the held commands.

    Parameters
    ----------
    v0, omega0 : array_like
        Actual velocities at the start of the interval.
    v_cmd, omega_cmd : array_like
        Commands held over the interval.
    drive : Drive
    T : float
        Interval length [s], > 0.
    tau, accel, angular_accel : array_like, optional
        Per-member values overriding ``drive.tau`` (both velocities),
        ``drive.accel`` and ``drive.angular_accel`` (for a sweep in one batch).

    Returns
    -------
    (v_end, omega_end), (v_mean, omega_mean) : tuples of ndarray
        The velocities at ``t + T`` and their means over the interval.

    Examples
    --------
    A lag of 0.5 s from rest under a unit step, one 0.5 s interval:
    ``v(T) = 1 - e^{-1}`` and the mean is ``1 - (1 - e^{-1}) tau/T``:

    >>> (v, _), (m, _) = drive_interval(0.0, 0.0, 1.0, 0.0, Drive(tau=0.5), 0.5)
    >>> round(float(v), 6), round(float(m), 6)
    (0.632121, 0.367879)

    A rate limit of 2 m/s^2 from rest to 1 m/s: the ramp ends at 0.5 s.

    >>> (v, _), (m, _) = drive_interval(0.0, 0.0, 1.0, 0.0, Drive(accel=2.0), 1.0)
    >>> float(v), float(m)
    (1.0, 0.75)
    """
    tau_v = drive.tau if tau is None else tau
    tau_w = drive.tau_omega_value if tau is None else tau
    v_end, v_mean = _follow(v0, v_cmd, tau_v, drive.accel if accel is None else accel, T)
    a_w = drive.angular_accel if angular_accel is None else angular_accel
    w_end, w_mean = _follow(omega0, omega_cmd, tau_w, a_w, T)
    return (v_end, w_end), (v_mean, w_mean)


def drive_rates(v, omega, v_cmd, omega_cmd, drive: Drive, *, tau_reg: float = REGULARISATION_TAU):
    """Rates ``(v', Omega')`` of the drive of :class:`Drive` in continuous time, batched.

    ``w' = clip((c - w)/max(tau, tau_reg), -a, a)`` for ``w = v`` (``tau``,
    ``accel``) and ``w = Omega`` (``tau_omega``, ``angular_accel``): the
    drive's own ODE, its lag floored at ``tau_reg`` so that a pure rate limit
    (``tau = 0``, ``w' = a sign(c - w)``, discontinuous at ``w = c``) becomes
    Lipschitz (see the module docstring). Commands are read continuously: a
    drive with a ``command_rate`` is a sampled system and is refused.

    Parameters
    ----------
    v, omega : array_like
        Actual velocities.
    v_cmd, omega_cmd : array_like
        Commands, broadcastable against them.
    drive : Drive
    tau_reg : float
        Least lag [s], > 0; default :data:`REGULARISATION_TAU`.

    Returns
    -------
    v_dot, omega_dot : ndarray

    Raises
    ------
    ValueError
        For a drive with a ``command_rate`` or a ``tau_reg`` that is not > 0.

    Examples
    --------
    Far from the command the rate is the bound; near it, the regularising lag:

    >>> rates = drive_rates(0.0, 0.0, [1.0, 1e-4], 0.0, Drive(accel=0.3, angular_accel=3.0))
    >>> [float(r) for r in rates[0]]
    [0.3, 0.1]
    """
    if drive.command_rate is not None:
        raise ValueError(
            f"a drive reading its commands at command_rate={drive.command_rate:g} Hz is a "
            "sampled system; drive_rates reads them continuously (use command_rate=None)"
        )
    tau_reg = validate.positive("tau_reg", tau_reg)
    tau_v, tau_w = max(drive.tau, tau_reg), max(drive.tau_omega_value, tau_reg)
    v_dot = np.clip((np.subtract(v_cmd, v)) / tau_v, -drive.accel, drive.accel)
    w_dot = np.clip(
        (np.subtract(omega_cmd, omega)) / tau_w, -drive.angular_accel, drive.angular_accel
    )
    return v_dot, w_dot
