"""Geometry of the avoidance laws (thesis Section 4-2-2, Fig. 4-3, 4-7, 4-8, 4-11), batched.

Every function broadcasts over leading batch axes: points and centres are
arrays whose *last* axis is ``(x, y)``, radii and angles are arrays of the
batch shape. A detected obstacle is its world-frame centre ``(cx, cy)`` and
radius ``r`` (Eq. 4-2.3).

The HAF's figure is rigid and is placed by one *axis* angle: the direction
from the obstacle's centre towards the side the robot comes from (the
estimate of line M, beyond the obstacle as seen from the source):

* the **virtual box** is the square of half-side ``r + h`` centred on the
  circle, turned so that one corner ``K = c + sqrt(2) (r + h) u`` lies on the
  axis ``u``: the corner closest to the robot when the axis points at it;
* the two **partition lines** leave ``K`` at ``+pi/4`` and ``-pi/4`` to the
  axis (to the line from ``K`` to the robot) and end on the detection
  perimeter, the circle of radius ``kappa`` about ``c``; each is the
  extension of a box edge through ``K`` (Fig. 4-3: "the edges of the box are
  extended to intersect the detection perimeter");
* the set excluded in mode ``q`` is ``R^2 \\ O_q = box  U  (W_q  n  disc)``,
  where ``W_1`` is the quarter-plane at ``K`` between the ``+pi/4`` line and
  the box edge on the ``+`` side (the side of ``rot(u, +pi/2)``) and ``W_2``
  its mirror image: each cut joins the obstacle to the perimeter on one side
  of line M, so ``O_1 n O_2`` holds line M and both sides' approaches.

``d_q`` of Eq. 4-2.1 is the squared distance to ``R^2 \\ O_q``
(:func:`cut_clearance`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from hybrid import validate

from .._operands import arctan2, clip, component, hypot, maximum, minimum, sqrt, where, wrap
from .._trig import cos, sin

__all__ = [
    "Clearance",
    "box_clearance",
    "circle_clearance",
    "cut_clearance",
    "heading_offset",
    "partition_axis",
    "partition_lines",
    "robot_cut_clearance",
    "virtual_box",
]

_SQRT2 = float(np.sqrt(2.0))
_QUARTER = np.pi / 4.0


class Clearance(NamedTuple):
    """Distance from points to a closed set, with its sign and the nearest point.

    Attributes
    ----------
    z : ndarray
        Squared Euclidean distance to the set (0 inside it): the ``d_q`` of Eq. 4-2.1.
    signed : ndarray
        Signed distance: the distance outside, minus the depth inside (the depth
        below the nearest face; exact outside, a lower bound of the depth
        inside). ``signed > 0`` exactly when the point is outside the set.
    nearest : ndarray, shape (..., 2)
        The point of the set nearest to the point (the point itself inside),
        so that ``grad z = 2 (p - nearest)``.
    """

    z: np.ndarray
    signed: np.ndarray
    nearest: np.ndarray


class _Clear(NamedTuple):
    """A :class:`Clearance` in components: the nearest point as ``(nx, ny)``.

    The private functions below work on components, each a float for one
    vehicle or an array for a batch (:mod:`models._operands`): the same
    operations in the same order either way, so a vehicle's numbers equal its
    entry of a batch to the bit. The public functions take array_like and
    return a :class:`Clearance`.
    """

    z: object
    signed: object
    nx: object
    ny: object

    def public(self) -> Clearance:
        return Clearance(self.z, self.signed, _stack(self.nx, self.ny))


def _xy(a):
    a = np.asarray(a, dtype=float)
    return a[..., 0], a[..., 1]


def _dot(ax, ay, bx, by):
    return ax * bx + ay * by


def _ratio(a, b):
    """``a / b`` where ``b > 0``, else 0 (broadcast; numbers for numbers)."""
    if isinstance(b, float) and isinstance(a, float):
        return a / b if b > 0 else 0.0
    shape = np.broadcast_shapes(np.shape(a), np.shape(b))
    return np.divide(a, b, out=np.zeros(shape), where=np.asarray(b) > 0)


def _stack(x, y):
    return np.stack(np.broadcast_arrays(x, y), axis=-1)


def _pick(mask, a: _Clear, b: _Clear) -> _Clear:
    """Elementwise ``a`` where ``mask`` else ``b``."""
    if mask.__class__ is bool:
        return a if mask else b
    return _Clear(*(np.where(mask, u, v) for u, v in zip(a, b, strict=True)))


def _union(a: _Clear, b: _Clear) -> _Clear:
    """Clearance to the union of two sets: the nearer one (signed: the minimum)."""
    nearer = _pick(a.z <= b.z, a, b)
    return _Clear(nearer.z, minimum(a.signed, b.signed), nearer.nx, nearer.ny)


def circle_clearance(p, center, radius) -> Clearance:
    """Clearance to the closed disc of ``radius`` about ``center`` (the APF's safety
    region of Fig. 4-11 when ``radius = r + h_apf``).

    Parameters
    ----------
    p, center : array_like, shape (..., 2)
        Points and disc centres.
    radius : array_like, shape (...)
        Disc radii, >= 0 (NaN: no circle, a NaN clearance); a negative or infinite
        radius is refused.

    Returns
    -------
    Clearance

    Examples
    --------
    >>> c = circle_clearance([3.0, 0.0], [0.0, 0.0], 1.0)
    >>> float(c.z), float(c.signed), c.nearest.tolist()
    (4.0, 2.0, [1.0, 0.0])
    """
    validate.nonnegative_everywhere("radius", radius, nan="no circle")
    px, py = _xy(p)
    cx, cy = _xy(center)
    dx, dy = px - cx, py - cy
    rho = np.hypot(dx, dy)
    signed = rho - radius
    scale = _ratio(radius, rho)
    outside = signed > 0
    nearest = np.where(outside[..., None], _stack(cx + scale * dx, cy + scale * dy), _stack(px, py))
    distance = np.maximum(signed, 0.0)
    return Clearance(distance * distance, signed, nearest)


def _check_figure(radius, h, kappa=None) -> None:
    """Refuse a negative or infinite radius (NaN: no circle), box clearance ``h`` and, if
    given, a detection perimeter ``kappa`` that is not finite and > 0."""
    validate.nonnegative_everywhere("radius", radius, nan="no circle")
    validate.nonnegative_everywhere("h", h)
    if kappa is not None and not (isinstance(kappa, float) and 0.0 < kappa < np.inf):
        validate.positive("kappa", kappa)


def _frame(axis):
    """Unit axis ``u`` and its left normal ``n = rot(u, pi/2)``."""
    ux, uy = cos(axis), sin(axis)
    return ux, uy, -uy, ux


def virtual_box(center, radius, h, axis):
    """Corners of the virtual box around a detected circle (Section 4-2-2, Fig. 4-7).

    The square of half-side ``radius + h``, a corner on the axis: the corners
    are ``c + a u``, ``c + a n``, ``c - a u``, ``c - a n`` with
    ``a = sqrt(2) (radius + h)``, ``u = (cos axis, sin axis)`` and ``n`` its left
    normal; the first is the corner ``K`` the partition lines start from.

    Parameters
    ----------
    center : array_like, shape (..., 2)
        Detected centre ``(cx, cy)``.
    radius : array_like, shape (...)
        Detected radius ``r``, >= 0 (NaN: no circle, NaN corners).
    h : float
        Clearance between the circle and each face of the box [m], >= 0.
    axis : array_like, shape (...)
        Direction [rad] from the centre towards the near corner.

    Returns
    -------
    ndarray, shape (..., 4, 2)
        The corners, counter-clockwise from ``K``.

    Examples
    --------
    >>> np.round(virtual_box([0.0, 0.0], 0.5, 0.5, 0.0), 12).tolist()
    [[1.414213562373, 0.0], [0.0, 1.414213562373], [-1.414213562373, 0.0], [0.0, -1.414213562373]]
    """
    _check_figure(radius, h)
    cx, cy = _xy(center)
    ux, uy, nx, ny = _frame(np.asarray(axis, dtype=float))
    a = _SQRT2 * (np.asarray(radius, dtype=float) + h)
    walk = ((1.0, ux, uy), (1.0, nx, ny), (-1.0, ux, uy), (-1.0, nx, ny))
    corners = [_stack(cx + s * a * ex, cy + s * a * ey) for s, ex, ey in walk]
    return np.stack(corners, axis=-2)


def _ray_to_circle(kx, ky, dx, dy, cx, cy, kappa):
    """Length ``t >= 0`` along the unit ray ``K + t d`` to the circle ``|. - c| = kappa``
    (``K`` inside the disc; 0 where ``K`` is outside it)."""
    ox, oy = kx - cx, ky - cy
    along = _dot(ox, oy, dx, dy)
    discriminant = along * along - _dot(ox, oy, ox, oy) + kappa * kappa
    return maximum(-along + sqrt(maximum(discriminant, 0.0)), 0.0)


def partition_lines(center, radius, h, axis, kappa, *, box_axis=None):
    """The partition lines of Section 4-2-2: from the near box corner ``K`` at
    ``+pi/4`` and ``-pi/4`` to the axis, to the detection perimeter ``kappa``.

    Parameters
    ----------
    center : array_like, shape (..., 2)
        Detected centre.
    radius : array_like, shape (...)
        Detected radius.
    h : float
        Box clearance [m] (see :func:`virtual_box`).
    axis : array_like, shape (...)
        Axis direction [rad] (see :func:`partition_axis`).
    kappa : float
        Radius of the detection perimeter about the centre [m], > 0.
    box_axis : array_like, shape (...), optional
        Direction of the box's corner ``K`` [rad]; default ``axis`` (the rigid
        figure). With the box's corner towards the robot and ``axis`` turned by
        the filtered ``phi``, only the lines turn (about ``K``); the turn is
        limited to ``(-pi/2, pi/2)`` from ``box_axis``, beyond which a cut would
        not be convex.

    Returns
    -------
    corner, end_plus, end_minus : ndarray, shape (..., 2)
        ``K`` and the lines' ends on the perimeter (``+pi/4`` line first). Where
        ``K`` lies outside the perimeter (``kappa < sqrt(2) (radius + h)``) both
        ends are ``K``: there are no lines.

    Examples
    --------
    Axis along x, box corner at ``(sqrt 2, 0)``, perimeter 3: the lines are
    mirror images in the axis.

    >>> K, e1, e2 = partition_lines([0.0, 0.0], 0.5, 0.5, 0.0, 3.0)
    >>> bool(np.isclose(np.hypot(*e1), 3.0)), bool(np.allclose(e1 * [1, -1], e2))
    (True, True)
    """
    _check_figure(radius, h, kappa)
    figure = _array_figure(center, radius, h, axis, box_axis, kappa)
    kx, ky = figure.kx, figure.ky
    ends = [_stack(w.segments[0].bx, w.segments[0].by) for w in figure.wedges]
    return _stack(kx, ky), ends[0], ends[1]


#: Largest turn of the lines from the box's axis: a cut's aperture stays in (0, pi).
_MAX_TURN = 0.5 * np.pi - 1e-9


class _Wedge(NamedTuple):
    """The cut ``W_q`` of one mode through ``K``: the partition line's unit direction
    ``f``, the box edge's ``b``, the wedge's inward normals to both (``W = {g_f >= 0,
    g_b >= 0}``), and its two boundary segments from ``K`` to the perimeter
    (:class:`_Segment`, the line's first)."""

    fx: object
    fy: object
    bx: object
    by: object
    n_fx: object
    n_fy: object
    n_bx: object
    n_by: object
    segments: tuple


class _Segment(NamedTuple):
    """The segment from ``a`` to ``b``, with ``d = b - a`` and ``length2 = |d|^2``."""

    ax: object
    ay: object
    bx: object
    by: object
    dx: object
    dy: object
    length2: object

    @classmethod
    def between(cls, ax, ay, bx, by) -> _Segment:
        dx, dy = bx - ax, by - ay
        return cls(ax, ay, bx, by, dx, dy, _dot(dx, dy, dx, dy))


class PartitionFigure(NamedTuple):
    """The partition figure of one axis: the box (centre, half-side, its own axes ``e1``
    and ``e2``), the corner ``K``, the two modes' cuts (:class:`_Wedge`, mode 1 first),
    whether ``K`` lies within the perimeter ``kappa``, and ``kappa``. Built once per
    instant; every point and both modes are evaluated on it (:func:`_clearances`)."""

    cx: object
    cy: object
    half: object
    e1: tuple
    e2: tuple
    kx: object
    ky: object
    wedges: tuple
    exists: object
    kappa: float


def _construction(cx, cy, radius, h, axis, box_axis, kappa) -> PartitionFigure:
    """The figure of Section 4-2-2 for the lines' ``axis`` and the box's ``box_axis``
    (components: numbers for one vehicle, arrays for a batch)."""
    box_axis = axis if box_axis is None else box_axis
    ux, uy, nx, ny = _frame(box_axis)
    half = radius + h
    a = _SQRT2 * half
    kx, ky = cx + a * ux, cy + a * uy
    turn = clip(wrap(axis - box_axis), -_MAX_TURN, _MAX_TURN)
    vx, vy, wx, wy = _frame(box_axis + turn)
    wedges = []
    for side in (1.0, -1.0):  # mode 1: the + side
        fx, fy = (vx + side * wx) / _SQRT2, (vy + side * wy) / _SQRT2  # the partition line
        bx, by = (side * nx - ux) / _SQRT2, (side * ny - uy) / _SQRT2  # the box edge
        t_line = _ray_to_circle(kx, ky, fx, fy, cx, cy, kappa)
        t_edge = _ray_to_circle(kx, ky, bx, by, cx, cy, kappa)
        segments = (
            _Segment.between(kx, ky, kx + t_line * fx, ky + t_line * fy),
            _Segment.between(kx, ky, kx + t_edge * bx, ky + t_edge * by),
        )
        wedges.append(
            _Wedge(
                fx, fy, bx, by,
                -side * fy, side * fx,  # the line turned by side pi/2
                side * by, -side * bx,  # the edge turned by -side pi/2
                segments,
            )
        )  # fmt: skip
    # the box's own axes are the axis turned by +pi/4 and +3pi/4
    e1 = ((ux + nx) / _SQRT2, (uy + ny) / _SQRT2)
    e2 = ((nx - ux) / _SQRT2, (ny - uy) / _SQRT2)
    exists = kappa >= hypot(kx - cx, ky - cy)  # K inside the disc; else the box alone
    return PartitionFigure(cx, cy, half, e1, e2, kx, ky, tuple(wedges), exists, kappa)


def _array_figure(center, radius, h, axis, box_axis, kappa) -> PartitionFigure:
    """:func:`_construction` of array_like arguments, as arrays."""
    cx, cy = _xy(center)
    radius, axis = np.asarray(radius, dtype=float), np.asarray(axis, dtype=float)
    box_axis = None if box_axis is None else np.asarray(box_axis, dtype=float)
    return _construction(cx, cy, radius, h, axis, box_axis, kappa)


def box_clearance(p, center, radius, h, axis) -> Clearance:
    """Clearance to the virtual box of :func:`virtual_box` (also the diamond safety
    region of the APF variant, Fig. B-4).

    Parameters
    ----------
    p, center : array_like, shape (..., 2)
    radius : array_like, shape (...)
    h : float
        Box clearance [m].
    axis : array_like, shape (...)
        Direction of the corner ``K`` [rad].

    Returns
    -------
    Clearance

    Examples
    --------
    >>> c = box_clearance([3.0, 0.0], [0.0, 0.0], 0.5, 0.5, 0.0)   # the corner at sqrt(2)
    >>> round(float(np.sqrt(c.z)), 12)
    1.585786437627
    """
    px, py = _xy(p)
    _check_figure(radius, h)
    figure = _array_figure(center, radius, h, axis, None, np.inf)
    return _box_clearance(px, py, figure).public()


def _box_clearance(px, py, figure: PartitionFigure) -> _Clear:
    """:func:`box_clearance` of the figure's box."""
    cx, cy, half = figure.cx, figure.cy, figure.half
    (e1x, e1y), (e2x, e2y) = figure.e1, figure.e2
    ox, oy = px - cx, py - cy
    l1, l2 = _dot(ox, oy, e1x, e1y), _dot(ox, oy, e2x, e2y)
    o1, o2 = abs(l1) - half, abs(l2) - half
    g1, g2 = maximum(o1, 0.0), maximum(o2, 0.0)
    z = g1 * g1 + g2 * g2
    signed = where((o1 > 0) | (o2 > 0), sqrt(z), maximum(o1, o2))
    c1, c2 = clip(l1, -half, half), clip(l2, -half, half)
    return _Clear(z, signed, cx + c1 * e1x + c2 * e2x, cy + c1 * e1y + c2 * e2y)


def _segment(px, py, segment: _Segment) -> _Clear:
    """Clearance to a segment (signed = unsigned distance)."""
    ax, ay, _, _, dx, dy, length2 = segment
    s = clip(_ratio(_dot(px - ax, py - ay, dx, dy), length2), 0.0, 1.0)
    nx, ny = ax + s * dx, ay + s * dy
    ex, ey = px - nx, py - ny
    z = ex * ex + ey * ey
    return _Clear(z, sqrt(z), nx, ny)


class _Point(NamedTuple):
    """What every mode's cut needs of the point ``p``: its distance ``rho`` to the
    centre, ``kappa - rho``, and its radial projection ``r`` onto the perimeter."""

    px: object
    py: object
    rho: object
    g_disc: object
    rx: object
    ry: object


def _sides(qx, qy, figure: PartitionFigure, w: _Wedge):
    """``(g_f, g_b)``: the point's signed distances inside the wedge's two edges."""
    rx, ry = qx - figure.kx, qy - figure.ky
    return _dot(rx, ry, w.n_fx, w.n_fy), _dot(rx, ry, w.n_bx, w.n_by)


def _wedge_clearance(point: _Point, figure: PartitionFigure, w: _Wedge) -> _Clear:
    """Clearance to ``W_q n disc(c, kappa)``: ``W_q`` the convex wedge at ``K`` from the
    partition line to the box edge."""
    px, py, _, g_disc, rx, ry = point
    g_f, g_b = _sides(px, py, figure, w)
    inside = (g_f >= 0) & (g_b >= 0) & (g_disc >= 0) & figure.exists
    nearest = _union(_segment(px, py, w.segments[0]), _segment(px, py, w.segments[1]))
    # the arc: the radial projection of p onto the perimeter, if it lies in W
    arc_f, arc_b = _sides(rx, ry, figure, w)
    on_arc = (arc_f >= 0) & (arc_b >= 0)
    arc_distance = where(on_arc, abs(g_disc), np.inf)
    outside = _union(nearest, _Clear(arc_distance * arc_distance, arc_distance, rx, ry))
    depth = minimum(minimum(g_f, g_b), g_disc)
    z, signed, nx, ny = _pick(inside, _Clear(0.0, -depth, px, py), outside)
    exists = figure.exists
    return _Clear(where(exists, z, np.inf), where(exists, signed, np.inf), nx, ny)


def cut_clearance(p, center, radius, h, axis, kappa, q, *, box_axis=None) -> Clearance:
    """Clearance to ``R^2 \\ O_q``, the set mode ``q`` keeps out of (Eq. 4-2.1, Fig. 4-3).

    ``R^2 \\ O_q`` is the virtual box united with the quarter-plane ``W_q`` between
    partition line ``q`` and the box edge it extends, inside the detection
    perimeter (module docstring). ``Clearance.z`` is the thesis's
    ``d_q(x, y) = |[x, y]|^2_{R^2 \\ O_q}``; ``Clearance.signed > 0`` exactly on ``O_q``.

    Parameters
    ----------
    p, center : array_like, shape (..., 2)
        Evaluation points and detected centres.
    radius : array_like, shape (...)
        Detected radii.
    h : float
        Box clearance [m].
    axis : array_like, shape (...)
        Axis direction [rad].
    kappa : float
        Detection perimeter [m].
    q : {1, 2}
        The mode: 1 excludes the quarter-plane on the ``+`` (left) side of the
        axis, 2 the one on the ``-`` side.
    box_axis : array_like, shape (...), optional
        Direction of the box's corner; default ``axis`` (see :func:`partition_lines`).
        When it differs, ``W_q`` is the wedge between the turned line and the
        box edge, with an aperture of ``pi/2`` plus or minus the turn.

    Returns
    -------
    Clearance

    Examples
    --------
    On the axis the two modes' clearances are equal; off it, the mode whose cut
    is on the other side is the clearer one.

    >>> args = ([0.0, 0.0], 0.5, 0.5, 0.0, 3.0)
    >>> z1, z2 = (float(cut_clearance([2.5, 0.0], *args, q).z) for q in (1, 2))
    >>> bool(np.isclose(z1, z2))
    True
    >>> z1, z2 = (float(cut_clearance([2.5, -0.3], *args, q).z) for q in (1, 2))
    >>> z1 > z2
    True
    """
    if q not in (1, 2):
        raise ValueError(f"`q` must be 1 or 2, got {q!r}")
    _check_figure(radius, h, kappa)
    figure = _array_figure(center, radius, h, axis, box_axis, kappa)
    return _clearances(*_xy(p), figure, (q,))[0].public()


def _clearances(px, py, figure: PartitionFigure, modes=(1, 2)) -> list[_Clear]:
    """Clearances of the point ``(px, py)`` to ``R^2 \\ O_q`` for each mode ``q`` of
    ``modes``: the box's clearance and the point's relation to the perimeter
    (:class:`_Point`) are computed once for all of them."""
    cx, cy, kappa = figure.cx, figure.cy, figure.kappa
    box = _box_clearance(px, py, figure)
    rho = hypot(px - cx, py - cy)
    scale = _ratio(kappa, rho)
    point = _Point(px, py, rho, kappa - rho, cx + scale * (px - cx), cy + scale * (py - cy))
    return [_union(box, _wedge_clearance(point, figure, figure.wedges[q - 1])) for q in modes]


def heading_offset(pose, center):
    """``phi``: the bearing of the obstacle's centre from the robot's heading (Section 4-2-2).

    ``phi = atan2(cy - y, cx - x) - theta``, wrapped to ``(-pi, pi]``; 0 when
    the robot heads straight at the obstacle.

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        ``(x, y, theta)``.
    center : array_like, shape (..., 2)
        Detected centre.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> round(float(heading_offset([0.0, 0.0, 0.0], [1.0, 1.0])), 12)
    0.785398163397
    """
    pose = np.asarray(pose, dtype=float)
    x, y, theta = (component(pose, k) for k in range(3))  # one pose: numbers
    cx, cy = (component(c, k) for c in [np.asarray(center, dtype=float)] for k in range(2))
    return wrap(arctan2(cy - y, cx - x) - theta)


def robot_cut_clearance(point, position, center, radius, h, kappa, phi_filtered, q, rotate):
    """:func:`cut_clearance` of ``point`` for the figure a robot at ``position`` draws:
    the lines along :func:`partition_axis`, the box's corner towards the robot
    (``rotate="lines"``) or along the same axis (``"figure"``).

    Parameters
    ----------
    point : array_like, shape (..., 2)
        Where the clearance is evaluated (the sensor or the centre).
    position : array_like, shape (..., 2)
        The robot's centre.
    center, radius, h, kappa, q
        As for :func:`cut_clearance`.
    phi_filtered : array_like, shape (...)
        The low-passed heading offset [rad].
    rotate : {"lines", "figure"}
        What ``phi_filtered`` turns.

    Returns
    -------
    Clearance

    Examples
    --------
    >>> c = robot_cut_clearance([2.5, 0.0], [2.5, 0.0], [0.0, 0.0], 0.5, 0.5, 3.0, 0.0, 1, "lines")
    >>> round(float(c.z), 12)   # ((2.5 - sqrt 2) / sqrt 2)^2
    0.589466094067
    """
    if q not in (1, 2):
        raise ValueError(f"`q` must be 1 or 2, got {q!r}")
    x, y = _xy(position)
    cx, cy = _xy(center)
    _check_figure(radius, h, kappa)
    radius, phi_filtered = np.asarray(radius, dtype=float), np.asarray(phi_filtered, dtype=float)
    figure = robot_figure(x, y, cx, cy, radius, h, kappa, phi_filtered, rotate)
    return _clearances(*_xy(point), figure, (q,))[0].public()


def robot_figure(x, y, cx, cy, radius, h, kappa, phi_filtered, rotate) -> PartitionFigure:
    """The figure of :func:`robot_cut_clearance` for the robot at ``(x, y)``, in components
    (numbers for one vehicle, arrays for a batch), for :func:`_clearances`."""
    bearing = arctan2(y - cy, x - cx)  # partition_axis, for both axes
    box_axis = bearing - 0.0 if rotate == "lines" else None
    return _construction(cx, cy, radius, h, bearing - phi_filtered, box_axis, kappa)


def partition_axis(position, center, phi_filtered):
    """Axis of the partition figure from the robot's position and the filtered ``phi``.

    The figure is drawn as for a robot heading at the obstacle (Fig. 4-7) and
    turned by the low-passed heading offset ``phi`` (Fig. 4-8): the axis is the
    direction from the centre to the robot minus ``phi_filtered``. With no
    filtering (``phi_filtered = phi``) it is ``theta + pi``, the direction
    opposite the heading: the robot's estimate of line M, on the assumption
    that it heads at the source.

    Parameters
    ----------
    position : array_like, shape (..., 2)
        Robot centre ``(x, y)`` (a pose's first two components).
    center : array_like, shape (..., 2)
        Detected centre.
    phi_filtered : array_like, shape (...)
        Low-passed :func:`heading_offset` [rad].

    Returns
    -------
    ndarray, shape (...)
        The axis [rad].

    Examples
    --------
    >>> round(float(partition_axis([2.0, 0.0], [0.0, 0.0], 0.0)), 12)
    0.0
    """
    px, py = _xy(position)
    cx, cy = _xy(center)
    return np.arctan2(py - cy, px - cx) - phi_filtered
