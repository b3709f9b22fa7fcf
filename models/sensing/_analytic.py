"""The scan-and-extract pipeline in closed form, per circle: no ray casting (Section 4-2-1).

For basin studies of thousands of vehicles at 10 Hz, casting every ray and
grouping every scan costs more than the controller. The extraction only ever
uses the *end points* of a circle's group, and those follow from geometry:

* a circle at distance ``D`` and bearing ``alpha`` (LiDAR frame) with radius
  ``r < D`` is seen over the arc ``alpha +- beta``, ``sin beta = r / D`` (the
  tangent rays); a ray ``delta`` off ``alpha`` meets it at range
  ``D cos delta - sqrt(r**2 - D**2 sin**2 delta)``, which grows from
  ``D - r`` to the tangent length ``sqrt(D**2 - r**2)`` at ``|delta| = beta``;
  rays beyond ``range_max`` are cut at the half-angle ``psi`` where that range
  equals ``range_max`` (law of cosines);
* the first and last rays inside that arc are found by rounding, then checked
  by the exact ray-circle intersection on a few rays around each end (so the
  rounding never decides a grazing ray);
* near a tangent the hit points spread out: from each end the points whose gap
  to the next exceeds the grouping threshold are peeled off, as the grouping
  leaves them as single points (the gaps shrink monotonically inwards);
* the group's first and last points then give the circle of Eq. (4-2.4), the
  same function on the same numbers as the extraction, so noise-free the two
  agree to rounding.

Occlusion: a circle sharing a ray with a circle whose centre is nearer is
reported as not detected (the scan would cut its arc), and the rays
next to the group's ends are checked against all circles for the visibility
rule. Not modelled: a circle nearer than ``range_min`` at its closest point
(the scan loses the middle of the arc; reported as not detected), points of
different circles grouped together (circles closer to each other than the
grouping threshold), and the regression fit or merging (only the end points
are known). Noise, when a generator is given, is drawn for the rays around
each end (the end points and the grouping decisions there, where noise
matters), not for the interior of the arc.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from models._backends import BACKENDS, compiled
from models.sensing._checks import check_circles, check_poses
from models.sensing._extraction import Extraction
from models.sensing._fit import circle_from_segment
from models.sensing._lidar import Lidar, hit_range, sensor_frame

__all__ = ["BACKENDS", "VisibleArcs", "analytic_detections", "visible_arcs"]

#: Rays examined at each end of an arc: the first hit, and the points peeled off
#: before the group starts (a grazing ray's point can be metres from the next one,
#: the one after that is already within a threshold for any realistic scanner).
_WINDOW = 8


def _no_circles(poses, circles) -> np.ndarray | None:
    """The detections of a scene without circles, shape ``(..., 0, 3)``; None if it has some."""
    circles = np.asarray(circles, dtype=float)
    if circles.ndim < 2 or circles.shape[-2] != 0:
        return None
    batch = np.broadcast_shapes(np.shape(poses)[:-1], circles.shape[:-2])
    return np.empty((*batch, 0, 3))


def analytic_detections(
    lidar: Lidar,
    poses,
    circles,
    *,
    extraction: Extraction | None = None,
    rng: np.random.Generator | None = None,
    backend: str = "numpy",
) -> np.ndarray:
    """The circles that scanning and extraction would detect, computed per circle.

    Parameters
    ----------
    lidar : Lidar
        The scanner (rays, range interval, noise, mount).
    poses : array_like, shape (..., 3)
        Robot poses ``(x, y, theta)`` in the world frame.
    circles : array_like, shape (n_circles, 3) or (..., n_circles, 3)
        True circles ``(cx, cy, r)`` in the world frame; none (``n_circles = 0``)
        is an empty scene: no detections.
    extraction : Extraction, optional
        Extraction parameters (default ``Extraction()``); ``segment_fit`` must
        be ``"endpoints"`` and ``merge`` False.
    rng : numpy.random.Generator, optional
        Range noise of the rays around both ends of each circle's arc
        (``2 x 16`` standard normals per circle, drawn for the batch at once);
        none without it.
    backend : {"numpy", "numba"}
        What walks the rays at the ends of each arc: NumPy over the whole
        window (default), or a compiled loop that stops at the group's end
        (needs the extra ``hybridkit[numba]``); the same bits.

    Returns
    -------
    ndarray, shape (..., n_circles, 3)
        Slot ``k`` is circle ``k`` as detected, ``(x, y, r)`` in the robot
        frame, NaN where it is not detected.

    Examples
    --------
    >>> from models.sensing import RPLIDAR_A2
    >>> analytic_detections(RPLIDAR_A2, [6.0, 6.0, 0.0], [[3.0, 3.0, 0.5]]).round(4)
    array([[-3.0165, -3.0165,  0.5112]])
    """
    extraction = Extraction() if extraction is None else extraction
    if backend not in BACKENDS:
        raise ValueError(f"`backend` must be one of {BACKENDS}, got {backend!r}")
    group_end = _compiled_group_end() if backend == "numba" else _group_end
    if extraction.segment_fit != "endpoints" or extraction.merge:
        raise ValueError(
            "the analytic model knows only the end points: extraction.segment_fit must be "
            f"'endpoints' and extraction.merge False, got {extraction.segment_fit!r}, "
            f"{extraction.merge!r}"
        )
    empty = _no_circles(poses, circles)
    if empty is not None:  # an empty scene: nothing to detect
        return empty
    arc = _Arc.of(lidar, poses, circles)
    dx, dy, q, k_lo, k_hi = arc.dx, arc.dy, arc.q, arc.k_lo, arc.k_hi
    candidate = arc.candidate
    proportion = extraction.proportion(lidar)
    threshold = extraction.max_group_distance
    noise = [None, None]
    if rng is not None:  # one draw per ray of both end windows
        draws = rng.standard_normal((*dx.shape, 2, 2 * _WINDOW))
        noise = [lidar.noise_mean + lidar.noise_std * draws[..., e, :] for e in (0, 1)]
    ends = [
        group_end(lidar, dx, dy, q, k_lo - 1, +1, threshold, proportion, noise[0]),
        group_end(lidar, dx, dy, q, k_hi + 1, -1, threshold, proportion, noise[1]),
    ]
    (start, rho_s, has_start), (stop, rho_e, has_stop) = ends
    found = candidate & has_start & has_stop
    found &= stop - start + 1 >= extraction.min_group_points

    found &= ~_hidden(lidar, k_lo, k_hi, arc.distance, candidate)
    if extraction.circles_from_visibles:
        found &= ~_occluded_ends(lidar, dx, dy, q, start, stop, rho_s, rho_e)

    _, cos_a, sin_a = lidar._table
    i_s, i_e = _ray_index(lidar, start), _ray_index(lidar, stop)
    p1 = np.stack((rho_s * cos_a[i_s], rho_s * sin_a[i_s]), axis=-1)
    p2 = np.stack((rho_e * cos_a[i_e], rho_e * sin_a[i_e]), axis=-1)
    with np.errstate(invalid="ignore"):
        detected = extraction.finish(lidar, circle_from_segment(p1, p2))
    return np.where(found[..., None], detected, np.nan)


@dataclass(frozen=True)
class VisibleArcs:
    """Where each circle lies in a scan: see :func:`visible_arcs`.

    Parameters
    ----------
    bearing : ndarray, shape (..., n_circles)
        Direction of the centre in the LiDAR frame [rad].
    half_angle : ndarray, shape (..., n_circles)
        Half-angle of the tangent cone, ``arcsin(r / D)`` [rad] (NaN if the
        LiDAR is inside the circle).
    first_ray, last_ray : ndarray of int, shape (..., n_circles)
        First and last ray, counter-clockwise, that return a point of the
        circle within the range interval (-1 for both if none); across the
        seam of a 360° scan ``first_ray > last_ray``.
    """

    bearing: np.ndarray
    half_angle: np.ndarray
    first_ray: np.ndarray
    last_ray: np.ndarray


def visible_arcs(lidar: Lidar, poses, circles) -> VisibleArcs:
    """Tangent angles and first and last hitting rays of each circle, in closed form.

    The rays come from the tangent angles and the range limits (see the module
    docstring), checked by the exact intersection; other circles are ignored
    (each circle as if alone).

    Parameters
    ----------
    lidar : Lidar
        The scanner.
    poses : array_like, shape (..., 3)
        Robot poses ``(x, y, theta)`` in the world frame.
    circles : array_like, shape (n_circles, 3) or (..., n_circles, 3)
        World-frame circles ``(cx, cy, r)``.

    Returns
    -------
    VisibleArcs

    Examples
    --------
    A circle 26.7° wide each side of the heading, rays a degree apart from -180°:

    >>> from models.sensing import Lidar
    >>> arcs = visible_arcs(Lidar(n_rays=360), [0.0, 0.0, 0.0], [[2.0, 0.0, 0.9]])
    >>> round(float(np.degrees(arcs.half_angle[0])), 2)
    26.74
    >>> int(arcs.first_ray[0]), int(arcs.last_ray[0])
    (154, 206)
    """
    arc = _Arc.of(lidar, poses, circles)
    rays = []
    for k_outer, direction in ((arc.k_lo - 1, +1), (arc.k_hi + 1, -1)):
        k = k_outer[..., None] + direction * np.arange(3)  # the rounding is off by <= 1
        t = _ranges_on(lidar, arc.dx[..., None], arc.dy[..., None], arc.q[..., None], k)
        hit = np.isfinite(t)
        first = np.take_along_axis(k, np.argmax(hit, axis=-1)[..., None], axis=-1)[..., 0]
        ok = arc.candidate & hit.any(axis=-1)
        rays.append((np.where(ok, _ray_index(lidar, first), -1), ok))
    (first, ok_first), (last, ok_last) = rays
    none = ~(ok_first & ok_last)
    return VisibleArcs(arc.bearing, arc.beta, np.where(none, -1, first), np.where(none, -1, last))


@dataclass(frozen=True)
class _Arc:
    """Circles in the LiDAR frame and the rounded ray interval of their in-range arc."""

    dx: np.ndarray
    dy: np.ndarray
    q: np.ndarray
    distance: np.ndarray
    bearing: np.ndarray
    beta: np.ndarray
    candidate: np.ndarray
    k_lo: np.ndarray
    k_hi: np.ndarray

    @classmethod
    def of(cls, lidar: Lidar, poses, circles) -> _Arc:
        poses = check_poses(poses)
        circles = check_circles(circles)
        dx, dy, q = sensor_frame(lidar, poses, circles)
        r = np.broadcast_to(circles[..., 2], dx.shape)
        distance = np.hypot(dx, dy)
        bearing = np.arctan2(dy, dx)
        outside = q > 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            beta = np.where(outside, np.arcsin(np.where(outside, r / distance, 0.0)), np.nan)
            rmax = lidar.range_max
            cos_psi = (distance * distance + rmax * rmax - r * r) / (2.0 * distance * rmax)
        tangent = np.sqrt(np.maximum(q, 0.0))
        half = np.where(tangent <= rmax, beta, np.arccos(np.clip(cos_psi, -1.0, 1.0)))
        near = distance - r
        candidate = outside & (near >= lidar.range_min) & (near <= rmax)
        step, a0 = lidar.angle_increment, lidar.angle_min
        if step > 0.0:
            with np.errstate(invalid="ignore"):
                k_lo = np.ceil((bearing - half - a0) / step)
                k_hi = np.floor((bearing + half - a0) / step)
        else:  # one ray
            k_lo = k_hi = np.zeros_like(bearing)
        if not lidar.full_circle:  # an arc cut by the edge of the field of view starts there
            k_lo, k_hi = np.maximum(k_lo, 0.0), np.minimum(k_hi, lidar.n_rays - 1.0)
        k_lo = np.where(candidate, k_lo, 0.0).astype(np.int64)
        k_hi = np.where(candidate, k_hi, 0.0).astype(np.int64)
        return cls(dx, dy, q, distance, bearing, beta, candidate, k_lo, k_hi)


def _ray_index(lidar: Lidar, k: np.ndarray) -> np.ndarray:
    """Table index of unwrapped ray number ``k`` (wrapped for 360°, clipped otherwise)."""
    if lidar.full_circle:
        return np.mod(k, lidar.n_rays)
    return np.clip(k, 0, lidar.n_rays - 1)


def _ranges_on(lidar: Lidar, dx, dy, q, k: np.ndarray, noise=None) -> np.ndarray:
    """In-range hit ranges of rays ``k`` (broadcast with ``dx`` + trailing axes), exact or
    with ``noise`` added before the range check (as :meth:`Lidar.scan`)."""
    _, cos_a, sin_a = lidar._table
    index = _ray_index(lidar, k)
    t = hit_range(dx, dy, q, cos_a[index], sin_a[index])
    if not lidar.full_circle:
        t = np.where((k >= 0) & (k < lidar.n_rays), t, np.inf)
    if noise is not None:
        t = t + noise
    return lidar.clip(t)


def _group_end(lidar, dx, dy, q, k_outer, direction, threshold, proportion, noise):
    """Unwrapped ray number, range and existence of the first point (``direction=+1``,
    walking up from ``k_outer``) or last point (``-1``) of the circle's group.

    Walking inwards, the first hit is found, then points are peeled off while
    the gap to the next point inwards is at least the grouping threshold. The
    threshold of a pair uses the range of its later point in scan order.
    ``noise`` (shape of the window) is added to the window's ranges.
    """
    k = k_outer[..., None] + direction * np.arange(2 * _WINDOW)
    t = _ranges_on(lidar, dx[..., None], dy[..., None], q[..., None], k, noise)
    _, cos_a, sin_a = lidar._table
    index = _ray_index(lidar, k)
    with np.errstate(invalid="ignore"):  # inf * 0 on a ray along an axis: NaN, not joined
        px, py = t * cos_a[index], t * sin_a[index]
        gap = np.hypot(px[..., 1:] - px[..., :-1], py[..., 1:] - py[..., :-1])
    later = t[..., 1:] if direction > 0 else t[..., :-1]
    joined = (
        np.isfinite(t[..., :-1]) & np.isfinite(t[..., 1:]) & (gap < threshold + later * proportion)
    )
    has = joined.any(axis=-1)
    first = np.argmax(joined, axis=-1)
    ray = np.take_along_axis(k, first[..., None], axis=-1)[..., 0]
    rho = np.take_along_axis(t, first[..., None], axis=-1)[..., 0]
    return ray, np.where(has, rho, np.nan), has


def _compiled_group_end():
    """:func:`_group_end` by the compiled walk of :mod:`models.sensing._compiled`."""
    group_ends = compiled("models.sensing._compiled", "group_ends")

    def group_end(lidar, dx, dy, q, k_outer, direction, threshold, proportion, noise):
        shape, n = dx.shape, dx.size
        window = np.zeros((n, 2 * _WINDOW)) if noise is None else noise.reshape(n, -1)
        _, cos_a, sin_a = lidar._table
        constants = (cos_a, sin_a, lidar.full_circle, lidar.range_min, lidar.range_max)
        out = np.empty(n, dtype=np.int64), np.empty(n), np.empty(n, dtype=bool)
        group_ends(
            *(np.ascontiguousarray(a).reshape(-1) for a in (dx, dy, q, k_outer)),
            direction, np.ascontiguousarray(window), constants, threshold, proportion, out,
        )  # fmt: skip
        return tuple(a.reshape(shape) for a in out)

    return group_end


def _hidden(lidar: Lidar, k_lo, k_hi, distance, candidate):
    """Circles sharing a ray with a circle whose centre is nearer (in range)."""
    a_i, b_i = k_lo[..., :, None], k_hi[..., :, None]
    a_j, b_j = k_lo[..., None, :], k_hi[..., None, :]
    shifts = (-lidar.n_rays, 0, lidar.n_rays) if lidar.full_circle else (0,)
    share = np.zeros(np.broadcast_shapes(a_i.shape, a_j.shape), dtype=bool)
    for shift in shifts:
        share |= np.maximum(a_i, a_j + shift) <= np.minimum(b_i, b_j + shift)
    nearer = distance[..., None, :] < distance[..., :, None]
    blocker = share & nearer & candidate[..., None, :] & candidate[..., :, None]
    return blocker.any(axis=-1)


def _occluded_ends(lidar, dx, dy, q, start, stop, rho_s, rho_e):
    """The visibility rule of the extraction: a nearer return on the ray next to an end."""
    m = dx.shape[-1]
    occluded = np.zeros(start.shape, dtype=bool)
    for k, rho in ((start - 1, rho_s), (stop + 1, rho_e)):
        # every circle's neighbouring ray against every circle: (..., m, m)
        t = _ranges_on(lidar, dx[..., None, :], dy[..., None, :], q[..., None, :], k[..., None])
        t = np.broadcast_to(t, (*k.shape, m)).min(axis=-1)
        occluded |= t < rho
    return occluded
