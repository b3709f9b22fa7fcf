"""The follower's commands: tracking (5-2.5), Algorithm 2 with (5-2.8), collision avoidance.

All functions broadcast over leading batch axes. A NaN measurement means
"not detected": a follower that sees no target stops tracking (``v = omega =
0``), one that sees no obstacle is in ``FREE``, one that sees no other robot
does no collision avoidance.
"""

from __future__ import annotations

import numpy as np

from models.formation._parameters import FollowerParameters
from models.formation._regions import Region
from models.unicycle import saturate

__all__ = ["avoidance_command", "collision_command", "follower_command", "tracking_command"]

# the regions as plain integers: comparing arrays with enum members costs an attribute look-up
_TF, _SF, _SB = int(Region.TF), int(Region.SF), int(Region.SB)


def _clip(x, bound):
    return np.clip(x, -bound, bound)


def tracking_command(z, psi, z_d: float, psi_d: float, params: FollowerParameters):
    """``((r_c)_track, theta_dot_track)`` of Eq. (5-2.5), the forward command saturated first.

    ``v`` of (5-2.5a) is clipped to ``+-v_max`` before (5-2.5b) uses it, so the
    cancellation of ``v sin(psi)/z`` in (5-2.3b) holds for the applied ``v``.

    Parameters
    ----------
    z, psi : array_like
        Measured distance (> 0) and bearing of the target (NaN or infinite: not
        detected, a zero command; a distance <= 0 is refused).
    z_d, psi_d : float
        Desired distance and bearing.
    params : FollowerParameters
        Gains, ranges and limits.

    Returns
    -------
    v, omega : ndarray
        Zero where the target is not detected.

    Examples
    --------
    >>> import math
    >>> v, w = tracking_command(1.414, math.pi / 4, 1.414, math.pi / 4, FollowerParameters())
    >>> float(v), float(w)
    (0.0, 0.0)
    """
    z = np.asarray(z, dtype=float)
    psi = np.asarray(psi, dtype=float)
    if (z <= 0.0).any():
        bad = float(z[z <= 0.0].flat[0])
        raise ValueError(f"`z` must be a distance > 0 (or NaN: not detected), got {bad!r}")
    seen = np.isfinite(z) & np.isfinite(psi)
    z, psi = np.where(seen, z, z_d), np.where(seen, psi, psi_d)
    law = params.tracking(z_d, psi_d)
    v = _clip(law.forward_velocity(z, psi), params.limits.v_max)
    omega = law.angular_velocity(z, psi, v)
    return np.where(seen, v, 0.0), np.where(seen, omega, 0.0)


def avoidance_command(region, v_track, omega_track, psi_obs, params: FollowerParameters):
    """Algorithm 2: the commands in each region of Eq. (5-2.7), with the laws (5-2.8).

    ``theta_dot_avoid = k_obs dB_obs/dpsi_obs`` (5-2.8b) and:

    ========  =======================  ================================================
    region    forward velocity          angular velocity
    ========  =======================  ================================================
    FREE, TB  ``v_track``               ``omega_track``
    TF        ``v_track``               ``sat(omega_track + theta_dot_avoid)``
    SF        ``-v_avoid`` (reverse)    ``-theta_dot_avoid``
    SB        ``+v_avoid``              ``+theta_dot_avoid``
    ========  =======================  ================================================

    ``sat`` clips to ``[-theta_dot_sat, theta_dot_sat]`` (``saturation="upper"``:
    ``min{., theta_dot_sat}`` as printed); with ``safe_front_speed="forward"``
    SF drives at ``+v_avoid``; with ``safe_front_turn="away"`` SF turns at
    ``+theta_dot_avoid``.

    Parameters
    ----------
    region : array_like of int
        :class:`Region` per point.
    v_track, omega_track : array_like
        The tracking commands (:func:`tracking_command`).
    psi_obs : array_like
        Bearing of the nearest obstacle (ignored in FREE).
    params : FollowerParameters
        ``k_obs``, the barrier, ``v_avoid``, ``theta_dot_sat`` and the choices.

    Returns
    -------
    v, omega : ndarray

    Examples
    --------
    >>> p = FollowerParameters()
    >>> v, w = avoidance_command(Region.SF, 0.3, 0.1, 0.5, p)
    >>> float(v), round(float(w), 6)
    (-0.1, 0.39058)
    """
    region = np.asarray(region)
    psi_obs = np.asarray(psi_obs, dtype=float)
    avoid = params.k_obs * params.obstacle_barrier.gradient(np.where(np.isnan(psi_obs), 0, psi_obs))
    turned = np.asarray(omega_track) + avoid
    if params.saturation == "symmetric":
        turned = _clip(turned, params.theta_dot_sat)
    else:
        turned = np.minimum(turned, params.theta_dot_sat)
    front_speed = -params.v_avoid if params.safe_front_speed == "reverse" else params.v_avoid
    front, back = region == _SF, region == _SB
    v = np.where(front, front_speed, np.where(back, params.v_avoid, v_track))
    omega = np.where(region == _TF, turned, omega_track)
    front_turn = -avoid if params.safe_front_turn == "printed" else avoid
    omega = np.where(front, front_turn, np.where(back, avoid, omega))
    return v, omega


def collision_command(active, v, omega, psi_col, params: FollowerParameters):
    """Inter-vehicle collision avoidance (Section 5-2-2) where ``active``.

    The other robot is treated as an obstacle in front: the speed is bounded
    by ``v_col`` and ``theta_dot_col = k_obs dB_obs/dpsi_col`` is added, with
    the barrier of Eq. (5-2.6), saturated as in Θ_TF.

    Parameters
    ----------
    active : array_like of bool
        Where another robot is within ``z_col_safe`` (and the follower is not
        in a safe region: obstacle avoidance takes precedence).
    v, omega : array_like
        The commands so far.
    psi_col : array_like
        Bearing of the nearest other robot.
    params : FollowerParameters
        ``v_col``, ``k_obs``, the barrier and ``theta_dot_sat``.

    Returns
    -------
    v, omega : ndarray

    Examples
    --------
    >>> v, w = collision_command(True, 0.3, 0.0, 0.5, FollowerParameters())
    >>> float(v), round(float(w), 6)
    (0.05, -0.39058)
    """
    active = np.asarray(active, dtype=bool)
    psi_col = np.asarray(psi_col, dtype=float)
    psi_col = np.where(np.isnan(psi_col), 0.0, psi_col)
    steer = params.k_obs * params.obstacle_barrier.gradient(psi_col)
    turned = _clip(np.asarray(omega) + steer, params.theta_dot_sat)
    return np.where(active, _clip(v, params.v_col), v), np.where(active, turned, omega)


def follower_command(z, psi, region, psi_obs, colliding, psi_col, z_d: float, psi_d: float, params):
    """The follower's applied ``(v, omega)``: tracking, Algorithm 2, collision, saturation.

    Parameters
    ----------
    z, psi : array_like
        Target distance and bearing (NaN: not detected).
    region : array_like of int
        The follower's :class:`Region`.
    psi_obs : array_like
        Bearing of the nearest obstacle.
    colliding : array_like of bool
        Another robot within ``z_col_safe``; acted on outside the safe regions.
    psi_col : array_like
        Bearing of the nearest other robot.
    z_d, psi_d : float
        Desired distance and bearing.
    params : FollowerParameters
        The follower's parameters.

    Returns
    -------
    v, omega : ndarray
        Within the follower's limits.

    Examples
    --------
    >>> import math
    >>> p = FollowerParameters()
    >>> args = (Region.FREE, math.nan, False, math.nan, 1.414, math.pi / 4, p)
    >>> [float(c) for c in follower_command(1.414, math.pi / 4, *args)]
    [0.0, 0.0]
    """
    v, omega = tracking_command(z, psi, z_d, psi_d, params)
    v, omega = avoidance_command(region, v, omega, psi_obs, params)
    region = np.asarray(region)
    tracking = (region != _SF) & (region != _SB)
    v, omega = collision_command(np.asarray(colliding, bool) & tracking, v, omega, psi_col, params)
    return saturate(v, omega, params.limits)
