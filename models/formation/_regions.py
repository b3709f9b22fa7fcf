"""The regions Θ_TF, Θ_TB, Θ_SF, Θ_SB around a follower (Eq. 5-2.7) and their boundaries.

A follower's region is a function of the distance ``z_obs`` to the nearest
obstacle and of its front coordinate ``x_obs`` in the follower's frame:
``|psi_obs| <= pi/2`` is ``x_obs >= 0``, which is smooth where ``|psi_obs|``
is not. Outside ``z_obs_range`` (or with no obstacle) the region is ``FREE``.

The continuous models need each region as a closed set ``{m(z_obs, x_obs) >= 0}``
(:func:`region_margins`) and, for each of its boundaries, the region beyond it
(:data:`REGION_CROSSINGS`). Entering a region happens on Eq. (5-2.7)'s
boundary; leaving it outward (``Θ_S -> Θ_T -> FREE``) or across the front/back
line happens ``hysteresis`` beyond it, so a flow that slides along a boundary
does not switch infinitely often (0: the thesis's regions exactly).
"""

from __future__ import annotations

import enum

import numpy as np

from models._boundary import OPEN_SIDE
from models.formation._parameters import FollowerParameters
from models.formation._tracking import range_bearing, relative_position

__all__ = ["REGION_CROSSINGS", "Region", "exit_width", "region_margins", "region_of"]

#: Margin of a region's unused boundary slots: never crossed.
_NEVER = 1.0e3
#: Distance and front coordinate of "no obstacle" in the continuous models.
_FAR = 1.0e6


class Region(enum.IntEnum):
    """The follower's region with respect to the nearest obstacle, Eq. (5-2.7).

    Examples
    --------
    >>> Region.SF.name, int(Region.SF)
    ('SF', 3)
    """

    FREE = 0  #: no obstacle within ``z_obs_range``: leader tracking only
    TF = 1  #: tracking band, obstacle in front (5-2.7a)
    TB = 2  #: tracking band, obstacle behind (5-2.7b)
    SF = 3  #: within ``z_obs_safe``, obstacle in front (5-2.7c)
    SB = 4  #: within ``z_obs_safe``, obstacle behind (5-2.7d)


# the regions as plain integers: an enum member costs an attribute look-up per use
_FREE, _TF, _TB, _SF, _SB = (
    int(r) for r in (Region.FREE, Region.TF, Region.TB, Region.SF, Region.SB)
)


def region_of(z_obs, psi_obs, params: FollowerParameters) -> np.ndarray:
    """The region of Eq. (5-2.7), elementwise.

    Parameters
    ----------
    z_obs, psi_obs : array_like
        Distance and bearing of the nearest obstacle (NaN: none detected).
    params : FollowerParameters
        ``z_obs_safe`` and ``z_obs_range``.

    Returns
    -------
    ndarray of int
        :class:`Region` values.

    Examples
    --------
    >>> p = FollowerParameters(z_obs_safe=0.3, z_obs_range=1.0)
    >>> [Region(r).name for r in region_of([2.0, 0.5, 0.5, 0.2, 0.2], [0, 1.5, 1.6, 0, 3], p)]
    ['FREE', 'TF', 'TB', 'SF', 'SB']
    """
    z = np.asarray(z_obs, dtype=float)
    front = np.abs(np.asarray(psi_obs, dtype=float)) <= np.pi / 2
    band = np.where(front, _TF, _TB)
    safe = np.where(front, _SF, _SB)
    out = np.where(z <= params.z_obs_range, band, _FREE)
    return np.where(z <= params.z_obs_safe, safe, out).astype(int)


def exit_width(params: FollowerParameters) -> float:
    """How far beyond a boundary a region (or the collision flag) is left [m].

    ``params.hysteresis``, or :data:`~models._boundary.OPEN_SIDE` where that is
    smaller (0: the regions of Eq. 5-2.7, their outer sides open).

    Examples
    --------
    >>> exit_width(FollowerParameters()), exit_width(FollowerParameters(hysteresis=0.01))
    (1e-08, 0.01)
    """
    return max(params.hysteresis, OPEN_SIDE)


def region_margins(region, z_obs, x_obs, params: FollowerParameters) -> np.ndarray:
    """Region ``region``'s closed set as ``{m >= 0}``: three margins per point, shape ``(..., 3)``.

    ``FREE``: ``z_obs - z_obs_range``; ``TF``: ``z_obs - z_obs_safe``,
    ``z_obs_range + h - z_obs``, ``x_obs + h``; ``TB``: the same with
    ``h - x_obs``; ``SF``: ``z_obs_safe + h - z_obs``, ``x_obs + h``; ``SB``:
    ``z_obs_safe + h - z_obs``, ``h - x_obs`` (``h`` the :func:`exit_width`). Unused
    slots hold a constant positive margin. Slot ``k`` of region ``r`` is
    crossed into ``REGION_CROSSINGS[r][k]``.

    Parameters
    ----------
    region : int or Region
        The region (one for all points).
    z_obs, x_obs : array_like
        Distance to the nearest obstacle and its front coordinate in the
        follower's frame.
    params : FollowerParameters
        Radii and hysteresis.

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> p = FollowerParameters(z_obs_safe=0.3, z_obs_range=1.0)
    >>> region_margins(Region.TF, 0.5, 0.2, p).round(6).tolist()
    [0.2, 0.5, 0.2]
    """
    z = np.asarray(z_obs, dtype=float)
    x = np.asarray(x_obs, dtype=float)
    h, safe, far = exit_width(params), params.z_obs_safe, params.z_obs_range
    never = np.full(np.broadcast_shapes(z.shape, x.shape), _NEVER)
    region = Region(int(region))
    if region is Region.FREE:
        rows = (z - far, never, never)
    elif region is Region.TF:
        rows = (z - safe, far + h - z, x + h)
    elif region is Region.TB:
        rows = (z - safe, far + h - z, h - x)
    elif region is Region.SF:
        rows = (safe + h - z, x + h, never)
    else:
        rows = (safe + h - z, h - x, never)
    return np.stack(np.broadcast_arrays(*rows), axis=-1)


#: Region entered across each slot of :func:`region_margins`, per region. FREE's one
#: boundary leads to TF or TB by the side of the obstacle: ``None`` there.
REGION_CROSSINGS: dict[Region, tuple[Region | None, ...]] = {
    Region.FREE: (None,),
    Region.TF: (Region.SF, Region.FREE, Region.TB),
    Region.TB: (Region.SB, Region.FREE, Region.TF),
    Region.SF: (Region.TF, Region.SB),
    Region.SB: (Region.TB, Region.SF),
}


def crossed_region(region: Region, slot: int, x_obs: float) -> Region:
    """The region beyond slot ``slot`` of ``region``'s boundary (private helper).

    FREE's boundary leads to TF when the obstacle is in front (``x_obs >= 0``), else TB.
    """
    target = REGION_CROSSINGS[Region(int(region))][slot]
    if target is None:
        return Region.TF if x_obs >= 0.0 else Region.TB
    return target


def true_obstacle(pose, obstacles, params: FollowerParameters):
    """``(z_obs, psi_obs, x_obs)`` of the nearest of the world circles ``obstacles`` (private).

    Perfect sensing for the continuous models; ``z_obs`` per
    ``params.obstacle_distance``; with no obstacles, one far ahead.
    """
    pose = np.asarray(pose, dtype=float)
    if len(obstacles) == 0:
        far = np.full(pose.shape[:-1], _FAR)
        return far, np.zeros(far.shape), far
    rel = relative_position(pose[..., None, :], obstacles[:, :2])
    z_all, psi_all = range_bearing(rel)
    if params.obstacle_distance == "surface":
        z_all = z_all - obstacles[:, 2]
    k = np.argmin(z_all, axis=-1)[..., None]
    pick = lambda a: np.take_along_axis(a, k, -1)[..., 0]  # noqa: E731
    return pick(z_all), pick(psi_all), pick(rel[..., 0])
