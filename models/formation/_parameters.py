"""The follower's parameters: tracking gains (Eq. 5-2.5), obstacle and collision avoidance."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

from hybrid import validate
from models.formation._tracking import Barrier, LeaderTracking, ObstacleBarrier
from models.unicycle import UnicycleLimits

__all__ = ["FollowerParameters"]

_CHOICES = {
    "safe_front_speed": ("reverse", "forward"),
    "safe_front_turn": ("printed", "away"),
    "saturation": ("symmetric", "upper"),
    "obstacle_distance": ("surface", "centre"),
    "match": ("bearing", "normalised"),
}


@dataclass(frozen=True)
class FollowerParameters:
    """One follower's controller: Eq. (5-2.4)-(5-2.8), Algorithm 2 and Section 5-2-2.

    Defaults are Table 5-1 / C-3 (triangle with obstacle) where the thesis
    gives a value; the values it leaves open are chosen as recorded in
    docs/thesis-mapping.md ("Chapter 5: followers").

    Parameters
    ----------
    z_range, psi_range : float
        Half-widths of the tracking bounds: ``[z_d - z_range, z_d + z_range]``
        and ``[psi_d - psi_range, psi_d + psi_range]`` (the tables' ``z_range``,
        ``psi_range``), > 0.
    beta_z, beta_psi : float
        Barrier parameters of Eq. (5-2.4), > 0.
    k_z, k_psi, delta_z, delta_psi : float
        Tracking gains of Eq. (5-2.5), > 0.
    v_leader : float
        ``(r_c)_L``, the leader's speed bound known to the follower, >= 0.
    k_obs, beta_obs, psi_obs_d : float
        Avoidance gain (5-2.8b), obstacle barrier parameter and critical angle
        (5-2.6); ``psi_obs_d`` in ``(0, pi]``.
    z_obs_safe, z_obs_range : float
        Radii of the regions of Eq. (5-2.7), ``0 < z_obs_safe < z_obs_range`` [m].
    v_avoid : float
        Speed of Eq. (5-2.8a) in the safe regions, > 0 [m/s]; its sign per
        region is ``safe_front_speed``'s.
    theta_dot_sat : float
        ``theta_dot_sat`` of Algorithm 2 (Θ_TF), > 0 [rad/s].
    r_thres : float
        Objects of radius above it are obstacles, the others robots (Section 5-3), > 0 [m].
    z_col_safe, v_col : float
        Inter-vehicle collision avoidance (Section 5-2-2): active when another
        robot's centre is within ``z_col_safe`` [m]; the speed is then bounded by
        ``v_col`` [m/s]; both > 0.
    hysteresis : float
        Width [m] by which the continuous models' regions are left beyond their
        boundaries (0: the regions of Eq. 5-2.7 exactly), >= 0; see
        :func:`region_margins`.
    limits : UnicycleLimits
        The follower's actuator limits (``|v| <= v_max``, ``|omega| <= omega_max``).
    safe_front_speed : {"reverse", "forward"}
        Forward speed in Θ_SF: ``-v_avoid`` (back away, as Appendix D states) or
        ``+v_avoid`` (the same constant as in Θ_SB). Θ_SB always uses ``+v_avoid``.
    safe_front_turn : {"printed", "away"}
        Angular velocity in Θ_SF: Algorithm 2's ``-theta_dot_avoid`` (default;
        backing, it turns to face the obstacle) or ``+theta_dot_avoid`` (it
        turns away from it while backing, as in Θ_TF).
    saturation : {"symmetric", "upper"}
        Θ_TF's ``min{., theta_dot_sat}``: clipped to ``[-sat, sat]``, or the
        printed upper bound only.
    obstacle_distance : {"surface", "centre"}
        ``z_obs`` measured to the obstacle's surface (centre distance minus the
        detected radius) or to its centre.
    match : {"normalised", "bearing"}
        Which robot object is taken for the target: the one nearest
        ``(z_d, psi_d)`` in ``((z - z_d)/z_range)^2 + ((psi - psi_d)/psi_range)^2``,
        or the one nearest ``psi_d`` in bearing alone (Section 5-5's words;
        ambiguous in the snake, where the leader and the follower ahead are
        both near ``psi_d = 0``).

    Examples
    --------
    >>> p = FollowerParameters()
    >>> round(p.tracking(1.414, math.pi / 4).barrier_z.upper, 12)
    2.414
    >>> FollowerParameters(z_obs_safe=2.0)
    Traceback (most recent call last):
    ...
    ValueError: `z_obs_safe` must be < z_obs_range, got z_obs_safe=2.0 >= z_obs_range=1.0
    """

    z_range: float = 1.0
    psi_range: float = math.pi / 4
    beta_z: float = 2.5
    beta_psi: float = 1.35
    k_z: float = 0.01
    k_psi: float = 0.6
    delta_z: float = 0.6
    delta_psi: float = 0.1
    v_leader: float = 0.1
    k_obs: float = 0.6
    beta_obs: float = 0.75
    psi_obs_d: float = math.pi / 2
    z_obs_safe: float = 0.3
    z_obs_range: float = 1.0
    v_avoid: float = 0.1
    theta_dot_sat: float = 7.33
    r_thres: float = 0.3
    z_col_safe: float = 0.6
    v_col: float = 0.05
    hysteresis: float = 0.0
    limits: UnicycleLimits = field(default_factory=UnicycleLimits)
    safe_front_speed: str = "reverse"
    safe_front_turn: str = "printed"
    saturation: str = "symmetric"
    obstacle_distance: str = "surface"
    match: str = "normalised"

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        for name in (
            "z_range",
            "psi_range",
            "beta_z",
            "beta_psi",
            "k_z",
            "k_psi",
            "delta_z",
            "delta_psi",
            "k_obs",
            "beta_obs",
            "psi_obs_d",
            "z_obs_safe",
            "z_obs_range",
            "v_avoid",
            "theta_dot_sat",
            "r_thres",
            "z_col_safe",
            "v_col",
        ):
            set_(self, name, validate.positive(name, getattr(self, name)))
        set_(self, "v_leader", validate.nonnegative("v_leader", self.v_leader))
        set_(self, "hysteresis", validate.nonnegative("hysteresis", self.hysteresis))
        if self.psi_obs_d > math.pi:
            raise ValueError(f"`psi_obs_d` must be in (0, pi], got {self.psi_obs_d!r}")
        if self.psi_range > math.pi:
            raise ValueError(
                f"`psi_range` must be in (0, pi] (a half-width of bearings), got {self.psi_range!r}"
            )
        if self.z_obs_safe >= self.z_obs_range:
            raise ValueError(
                f"`z_obs_safe` must be < z_obs_range, got z_obs_safe={self.z_obs_safe!r} >= "
                f"z_obs_range={self.z_obs_range!r}"
            )
        if not isinstance(self.limits, UnicycleLimits):
            raise TypeError(f"`limits` must be a UnicycleLimits, got {type(self.limits).__name__}")
        for name, allowed in _CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"`{name}` must be one of {allowed}, got {getattr(self, name)!r}")

    def tracking(self, z_d: float, psi_d: float) -> LeaderTracking:
        """The tracking law (5-2.5) for a desired ``(z_d, psi_d)``, bounds from the ranges.

        Parameters
        ----------
        z_d, psi_d : float
            Desired distance (``> z_range``, so that ``z_min > 0``) and bearing.

        Returns
        -------
        LeaderTracking
        """
        return _tracking_law(self, validate.finite("z_d", z_d), validate.finite("psi_d", psi_d))

    @functools.cached_property
    def obstacle_barrier(self) -> ObstacleBarrier:
        """``B_obs`` of Eq. (5-2.6); the collision barrier of Section 5-2-2 is the same."""
        return ObstacleBarrier(critical_angle=self.psi_obs_d, beta=self.beta_obs)


@functools.lru_cache(maxsize=64)
def _tracking_law(p: FollowerParameters, z_d: float, psi_d: float) -> LeaderTracking:
    """The law of :meth:`FollowerParameters.tracking`, built once per ``(params, z_d, psi_d)``."""
    if not z_d > p.z_range:
        raise ValueError(
            f"`z_d` must be > z_range = {p.z_range!r} (z_min = z_d - z_range > 0), got z_d={z_d!r}"
        )
    if not -math.pi <= psi_d - p.psi_range < psi_d + p.psi_range <= math.pi:
        raise ValueError(
            f"the bearing range psi_d -+ psi_range must lie in [-pi, pi] (the gain conditions' "
            f"C-1.1 domain), got psi_d={psi_d!r}, psi_range={p.psi_range!r}"
        )
    return LeaderTracking(
        Barrier(z_d, z_d - p.z_range, z_d + p.z_range, p.beta_z),
        Barrier(psi_d, psi_d - p.psi_range, psi_d + p.psi_range, p.beta_psi),
        k_z=p.k_z,
        k_psi=p.k_psi,
        delta_z=p.delta_z,
        delta_psi=p.delta_psi,
        v_leader=p.v_leader,
    )
