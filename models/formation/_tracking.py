"""Leader tracking by a follower in relative coordinates (thesis Section 5-2), private.

Conventions (shared with :mod:`analysis.gains`; see docs/thesis-mapping.md):

* index ``i`` is the follower, ``j`` the leader, as in Eq. (5-2.3) and (5-2.5);
* the relative position ``(x~, y~)`` of the leader is expressed in the
  follower's body frame (x~ forward, y~ to the left), Eq. (5-2.1);
* the bearing ``psi`` is the angle of that vector measured counter-clockwise
  from the follower's heading, ``psi = atan2(y~, x~)`` in numpy's argument
  order; this is the only convention under which the dynamics (5-2.3) hold;
* ``heading_offset`` is ``theta_j - theta_i``, leader heading minus follower
  heading.

Every function broadcasts over leading batch axes: scalars, arrays of any
shape, or states of shape ``(..., n)`` as documented per function.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "Barrier",
    "LeaderTracking",
    "ObstacleBarrier",
    "range_bearing",
    "relative_dynamics",
    "relative_position",
]


def relative_position(follower_pose: ArrayLike, leader_position: ArrayLike) -> NDArray:
    """Leader position in the follower's body frame, Eq. (5-2.1).

    Parameters
    ----------
    follower_pose : array_like, shape (..., 3)
        Follower ``(x_i, y_i, theta_i)`` in the global frame.
    leader_position : array_like, shape (..., 2)
        Leader ``(x_j, y_j)`` in the global frame.

    Returns
    -------
    ndarray, shape (..., 2)
        ``(x~, y~)``: the leader ahead of (x~ > 0) and to the left of (y~ > 0)
        the follower.

    Examples
    --------
    >>> relative_position([0.0, 0.0, np.pi / 2], [0.0, 2.0]).round(12)
    array([2., 0.])
    """
    pose = np.asarray(follower_pose, dtype=float)
    leader = np.asarray(leader_position, dtype=float)
    dx = leader[..., 0] - pose[..., 0]
    dy = leader[..., 1] - pose[..., 1]
    cos_t, sin_t = np.cos(pose[..., 2]), np.sin(pose[..., 2])
    return np.stack((cos_t * dx + sin_t * dy, -sin_t * dx + cos_t * dy), axis=-1)


def range_bearing(relative: ArrayLike) -> tuple[NDArray, NDArray]:
    """Distance ``z`` and bearing ``psi`` of the leader, Eq. (5-2.2).

    The thesis prints ``psi = arctan2(x~, y~)``; the bearing that makes
    Eq. (5-2.3) true is measured from the follower's heading, i.e.
    ``np.arctan2(y~, x~)`` (numpy puts the ordinate first).

    Parameters
    ----------
    relative : array_like, shape (..., 2)
        ``(x~, y~)`` from :func:`relative_position`.

    Returns
    -------
    z, psi : ndarray, shape (...)
        Distance (5-2.2a) and bearing in (-pi, pi] (5-2.2b).

    Examples
    --------
    >>> z, psi = range_bearing([1.0, 1.0])
    >>> float(z), float(psi / np.pi)
    (1.4142135623730951, 0.25)
    """
    rel = np.asarray(relative, dtype=float)
    return np.hypot(rel[..., 0], rel[..., 1]), np.arctan2(rel[..., 1], rel[..., 0])


def relative_dynamics(
    z: ArrayLike,
    psi: ArrayLike,
    heading_offset: ArrayLike,
    v_follower: ArrayLike,
    omega_follower: ArrayLike,
    v_leader: ArrayLike,
) -> tuple[NDArray, NDArray]:
    """Rates of distance and bearing, Eq. (5-2.3).

    ``z' = -v_F cos(psi) + v_L cos(theta_j - theta_i - psi)`` (5-2.3a) and
    ``psi' = -omega_F + v_F sin(psi)/z + v_L sin(theta_j - theta_i - psi)/z``
    (5-2.3b), with the follower's applied inputs ``(v_F, omega_F)`` and the
    leader's forward speed ``v_L``.

    Parameters
    ----------
    z, psi : array_like
        Distance and bearing of the leader; at ``z = 0`` (the robots at one
        point) ``psi'`` is undefined: inf or NaN, without a warning.
    heading_offset : array_like
        ``theta_j - theta_i``.
    v_follower, omega_follower : array_like
        Follower forward and angular velocity.
    v_leader : array_like
        Leader forward velocity.

    Returns
    -------
    dz, dpsi : ndarray

    Examples
    --------
    >>> dz, dpsi = relative_dynamics(1.0, 0.0, 0.0, 0.5, 0.0, 0.2)
    >>> float(dz), float(dpsi)
    (-0.3, 0.0)
    """
    z = np.asarray(z, dtype=float)
    psi = np.asarray(psi, dtype=float)
    alpha = np.asarray(heading_offset, dtype=float) - psi
    dz = -v_follower * np.cos(psi) + v_leader * np.cos(alpha)
    with np.errstate(divide="ignore", invalid="ignore"):  # z = 0: documented above
        dpsi = -omega_follower + (v_follower * np.sin(psi) + v_leader * np.sin(alpha)) / z
    return dz, dpsi


@dataclass(frozen=True)
class Barrier:
    """Two-sided quadratic barrier on ``[lower, upper]``, Eq. (5-2.4).

    ``B(x) = beta (x - desired)^2 / (upper - desired)^2`` above ``desired`` and
    ``beta (x - desired)^2 / (desired - lower)^2`` below it. The same formula
    is used outside ``[lower, upper]`` (where the thesis leaves B undefined), so
    a state that has left its bounds keeps a finite, growing barrier.

    Parameters
    ----------
    desired : float
        ``z_d`` or ``psi_d``.
    lower, upper : float
        ``z_min, z_max`` or ``psi_min, psi_max``; ``lower < desired < upper``.
    beta : float
        ``beta_z`` or ``beta_psi`` (> 0).

    Examples
    --------
    >>> b = Barrier(desired=1.0, lower=0.5, upper=2.0, beta=2.5)
    >>> float(b(2.0)), float(b.gradient(2.0)), float(b.max_gradient)
    (2.5, 5.0, 10.0)
    """

    desired: float
    lower: float
    upper: float
    beta: float

    def __post_init__(self) -> None:
        if not self.lower < self.desired < self.upper:
            raise ValueError(
                "Barrier needs lower < desired < upper, got "
                f"lower={self.lower!r}, desired={self.desired!r}, upper={self.upper!r}"
            )
        if not self.beta > 0:
            raise ValueError(f"`beta` must be > 0, got {self.beta!r}")

    def _scale(self, x: NDArray) -> NDArray:
        return np.where(x > self.desired, self.upper - self.desired, self.desired - self.lower)

    def __call__(self, x: ArrayLike) -> NDArray:
        """Barrier value ``B(x)``, Eq. (5-2.4)."""
        x = np.asarray(x, dtype=float)
        return self.beta * ((x - self.desired) / self._scale(x)) ** 2

    def gradient(self, x: ArrayLike) -> NDArray:
        """Derivative ``dB/dx`` (the thesis's ``nabla B``), used in Eq. (5-2.5)."""
        x = np.asarray(x, dtype=float)
        return 2.0 * self.beta * (x - self.desired) / self._scale(x) ** 2

    @property
    def max_gradient(self) -> float:
        """Largest ``|dB/dx|`` on ``[lower, upper]``: ``G_z`` / ``G_psi`` of Eq. (C-1.1)."""
        return 2.0 * self.beta / min(self.upper - self.desired, self.desired - self.lower)


@dataclass(frozen=True)
class ObstacleBarrier:
    """Barrier on the bearing to an obstacle, Eq. (5-2.6).

    ``B_obs(psi) = beta (psi - psi_d)^2 / psi_d^2`` for ``0 < psi <= psi_d`` and
    ``beta (psi + psi_d)^2 / psi_d^2`` for ``-psi_d <= psi <= 0``, with the
    critical angle ``psi_d = psi_obs,d``; zero outside ``[-psi_d, psi_d]``.

    Examples
    --------
    >>> b = ObstacleBarrier(critical_angle=np.pi / 2, beta=0.75)
    >>> float(b(0.0)), round(float(b.gradient(np.pi / 4) * np.pi), 12)
    (0.75, -1.5)
    """

    critical_angle: float
    beta: float

    def __post_init__(self) -> None:
        if not 0 < self.critical_angle <= np.pi:
            raise ValueError(f"`critical_angle` must be in (0, pi], got {self.critical_angle!r}")
        if not self.beta > 0:
            raise ValueError(f"`beta` must be > 0, got {self.beta!r}")

    def _offset(self, psi: NDArray) -> NDArray:
        inside = np.abs(psi) <= self.critical_angle
        shifted = psi - np.where(psi > 0, self.critical_angle, -self.critical_angle)
        return np.where(inside, shifted, 0.0)

    def __call__(self, psi: ArrayLike) -> NDArray:
        """Barrier value ``B_obs(psi_obs)``, Eq. (5-2.6)."""
        psi = np.asarray(psi, dtype=float)
        return self.beta * (self._offset(psi) / self.critical_angle) ** 2

    def gradient(self, psi: ArrayLike) -> NDArray:
        """Derivative ``dB_obs/dpsi_obs``, used in Eq. (5-2.8b)."""
        psi = np.asarray(psi, dtype=float)
        return 2.0 * self.beta * self._offset(psi) / self.critical_angle**2

    @property
    def max_gradient(self) -> float:
        """Largest ``|dB_obs/dpsi_obs|``: ``G_obs = 2 beta_obs / psi_obs,d`` of Eq. (C-2.1)."""
        return 2.0 * self.beta / self.critical_angle


@dataclass(frozen=True)
class LeaderTracking:
    """The follower's leader-tracking law, Eq. (5-2.5).

    ``v = (k_z dB_z + v_L tanh(v_L dB_z / delta_z)) / cos(psi)`` (5-2.5a),
    ``omega = v sin(psi)/z + (v_L/z) tanh(v_L dB_psi / (z delta_psi)) + k_psi dB_psi``
    (5-2.5b), where ``v_L`` is the leader's speed bound known to the follower.
    With these inputs Eq. (5-2.3) becomes ``z' = -k_z dB_z - v_L tanh(.) +
    v_L cos(.)`` and ``psi' = -k_psi dB_psi - (v_L/z) tanh(.) + (v_L/z) sin(.)``.

    Parameters
    ----------
    barrier_z, barrier_psi : Barrier
        ``B_z`` (5-2.4a) and ``B_psi`` (5-2.4b).
    k_z, k_psi, delta_z, delta_psi : float
        Positive gains of Eq. (5-2.5).
    v_leader : float
        ``(r_c)_L``, the leader's maximum forward speed (>= 0).

    Examples
    --------
    >>> law = LeaderTracking(Barrier(1.414, 0.414, 2.414, 2.5), Barrier(0.0, -0.6, 0.6, 1.35),
    ...                      k_z=0.01, k_psi=0.6, delta_z=0.6, delta_psi=0.1, v_leader=0.1)
    >>> v, omega = law(1.414, 0.0)
    >>> float(v), float(omega)
    (0.0, 0.0)
    """

    barrier_z: Barrier
    barrier_psi: Barrier
    k_z: float
    k_psi: float
    delta_z: float
    delta_psi: float
    v_leader: float

    def __post_init__(self) -> None:
        for name in ("k_z", "k_psi", "delta_z", "delta_psi"):
            value = getattr(self, name)
            if not value > 0:
                raise ValueError(f"`{name}` must be > 0, got {value!r}")
        if not self.v_leader >= 0:
            raise ValueError(f"`v_leader` must be >= 0, got {self.v_leader!r}")

    def forward_velocity(self, z: ArrayLike, psi: ArrayLike) -> NDArray:
        """Unsaturated forward velocity command, Eq. (5-2.5a)."""
        grad_z = self.barrier_z.gradient(z)
        v_l = self.v_leader
        push = self.k_z * grad_z + v_l * np.tanh(v_l * grad_z / self.delta_z)
        return push / np.cos(np.asarray(psi, dtype=float))

    def angular_velocity(self, z: ArrayLike, psi: ArrayLike, v: ArrayLike) -> NDArray:
        """Angular velocity command, Eq. (5-2.5b), given the applied forward velocity ``v``.

        Passing the saturated ``v`` keeps the cancellation of ``v sin(psi)/z``
        in Eq. (5-2.3b) exact when the forward command saturates.
        """
        z = np.asarray(z, dtype=float)
        psi = np.asarray(psi, dtype=float)
        grad_psi = self.barrier_psi.gradient(psi)
        v_l = self.v_leader
        feed = v * np.sin(psi) / z + (v_l / z) * np.tanh(v_l * grad_psi / (z * self.delta_psi))
        return feed + self.k_psi * grad_psi

    def __call__(self, z: ArrayLike, psi: ArrayLike) -> tuple[NDArray, NDArray]:
        """Unsaturated ``(v, omega)`` of Eq. (5-2.5)."""
        v = self.forward_velocity(z, psi)
        return v, self.angular_velocity(z, psi, v)
