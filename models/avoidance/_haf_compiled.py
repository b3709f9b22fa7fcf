"""Algorithm 1 and Eq. 4-2.1 at one sample, compiled with numba, one vehicle at a time.

The 40 Hz leader's ``backend="numba"``: what :mod:`._zoh_leader` computes
with NumPy from ``phi_f`` to the mode signal, written for scalars and compiled.
Per vehicle the figure of Section 4-2-2 is constructed once (the box's frame,
the corner ``K``, the turned partition lines; :mod:`._geometry`) and
``d_1``, ``d_2`` are evaluated at the centre and at the barrier's point; then
the ratio costs, the mode update ``q+`` and ``J - B(d_q, J)``. The
formulas and their order of operations are those of :mod:`._geometry`,
:mod:`._barrier` and :mod:`._haf` (without the nearest points, which the
leader does not use), so the two backends differ only where libm and NumPy's
own vectorised transcendental functions round differently.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ._haf import RATIO_COSTS

__all__ = ["mode_and_signal", "sensed_mode_and_signal", "sensed_mode_signal_function"]

_SQRT2 = math.sqrt(2.0)
_MAX_TURN = 0.5 * math.pi - 1e-9  # as _geometry._MAX_TURN
_INF = math.inf

jit = numba.njit(cache=True)


@jit
def _wrap(angle):
    """``angle`` in ``(-pi, pi]``: the argument of ``exp(i angle)``."""
    return math.atan2(math.sin(angle), math.cos(angle))


@jit
def _ratio(a, b):
    return a / b if b > 0 else 0.0


@jit
def _ray_to_circle(kx, ky, dx, dy, cx, cy, kappa):
    ox, oy = kx - cx, ky - cy
    along = ox * dx + oy * dy
    discriminant = along * along - (ox * ox + oy * oy) + kappa * kappa
    return max(-along + math.sqrt(max(discriminant, 0.0)), 0.0)


@jit
def _segment(px, py, ax, ay, bx, by):
    """Squared distance to the segment ``[a, b]``."""
    dx, dy = bx - ax, by - ay
    s = min(max(_ratio((px - ax) * dx + (py - ay) * dy, dx * dx + dy * dy), 0.0), 1.0)
    nx, ny = ax + s * dx, ay + s * dy
    return (px - nx) * (px - nx) + (py - ny) * (py - ny)


@jit
def _union(z_a, signed_a, z_b, signed_b):
    return (z_a if z_a <= z_b else z_b), min(signed_a, signed_b)


@jit
def _box(px, py, cx, cy, half, ux, uy, nx, ny):
    """``(z, signed)`` of the virtual box (``_geometry.box_clearance``)."""
    e1x, e1y = (ux + nx) / _SQRT2, (uy + ny) / _SQRT2
    e2x, e2y = (nx - ux) / _SQRT2, (ny - uy) / _SQRT2
    ox, oy = px - cx, py - cy
    o1 = abs(ox * e1x + oy * e1y) - half
    o2 = abs(ox * e2x + oy * e2y) - half
    g1, g2 = max(o1, 0.0), max(o2, 0.0)
    z = g1 * g1 + g2 * g2
    return z, (math.sqrt(z) if (o1 > 0 or o2 > 0) else max(o1, o2))


@jit
def _wedge(px, py, cx, cy, kx, ky, fx, fy, bx, by, kappa, side):
    """``(z, signed)`` of ``W_q n disc(c, kappa)`` (``_geometry._wedge_clearance``)."""
    n_fx, n_fy = -side * fy, side * fx
    n_bx, n_by = side * by, -side * bx
    g_f = (px - kx) * n_fx + (py - ky) * n_fy
    g_b = (px - kx) * n_bx + (py - ky) * n_by
    rho = math.hypot(px - cx, py - cy)
    g_disc = kappa - rho
    if g_f >= 0 and g_b >= 0 and g_disc >= 0:
        return 0.0, -min(min(g_f, g_b), g_disc)
    t_f = _ray_to_circle(kx, ky, fx, fy, cx, cy, kappa)
    t_b = _ray_to_circle(kx, ky, bx, by, cx, cy, kappa)
    z_f = _segment(px, py, kx, ky, kx + t_f * fx, ky + t_f * fy)
    z_b = _segment(px, py, kx, ky, kx + t_b * bx, ky + t_b * by)
    z, signed = _union(z_f, math.sqrt(z_f), z_b, math.sqrt(z_b))
    scale = _ratio(kappa, rho)  # the arc: p projected onto the perimeter, if in W
    rx, ry = cx + scale * (px - cx), cy + scale * (py - cy)
    on_arc = (rx - kx) * n_fx + (ry - ky) * n_fy >= 0 and (rx - kx) * n_bx + (ry - ky) * n_by >= 0
    arc = abs(g_disc) if on_arc else _INF
    return _union(z, signed, arc * arc, arc)


@jit
def _cut(px, py, figure, kappa, q):
    """``(z, signed)`` of ``R^2 \\ O_q`` (``_geometry.cut_clearance``)."""
    cx, cy, half, ux, uy, nx, ny, kx, ky, exists, lines, edges = figure
    z_box, signed_box = _box(px, py, cx, cy, half, ux, uy, nx, ny)
    if not exists:
        return _union(z_box, signed_box, _INF, _INF)
    side = 1.0 if q == 1 else -1.0
    (fx, fy), (bx, by) = lines[q - 1], edges[q - 1]
    z_w, signed_w = _wedge(px, py, cx, cy, kx, ky, fx, fy, bx, by, kappa, side)
    return _union(z_box, signed_box, z_w, signed_w)


@jit
def _figure(cx, cy, radius, h, axis, box_axis, kappa):
    """The box's frame and corner ``K`` and the lines' and edges' directions
    (``_geometry._construction``), and whether ``K`` lies within the perimeter."""
    ux, uy = math.cos(box_axis), math.sin(box_axis)
    nx, ny = -uy, ux
    a = _SQRT2 * (radius + h)
    kx, ky = cx + a * ux, cy + a * uy
    turn = min(max(_wrap(axis - box_axis), -_MAX_TURN), _MAX_TURN)
    vx, vy = math.cos(box_axis + turn), math.sin(box_axis + turn)
    wx, wy = -vy, vx
    lines = (((vx + wx) / _SQRT2, (vy + wy) / _SQRT2), ((vx - wx) / _SQRT2, (vy - wy) / _SQRT2))
    edges = (((nx - ux) / _SQRT2, (ny - uy) / _SQRT2), ((-nx - ux) / _SQRT2, (-ny - uy) / _SQRT2))
    exists = kappa >= math.hypot(kx - cx, ky - cy)
    return cx, cy, radius + h, ux, uy, nx, ny, kx, ky, exists, lines, edges


@jit
def _barrier(z, J, rho):
    """``B(z, J)`` of Eq. 4-2.2 (``_barrier.log_barrier``)."""
    if not z < rho:
        return (abs(J) + 1.0) * 0.0
    ratio = math.log(rho / z) if z > 0 else _INF
    return (abs(J) + 1.0) * ((z - rho) * (z - rho) * ratio)


@jit
def _mode(q, z1, z2, signed1, signed2, c1, c2, ratio, entry_one):
    """Algorithm 1 (``_haf.mode_update``) within the perimeter."""
    if signed1 <= 0:
        return 2
    if signed2 <= 0:
        return 1
    if q == 1:
        return 2 if c1 >= ratio * c2 else 1
    if q == 2:
        return 1 if c2 >= ratio * c1 else 2
    return 1 if entry_one or z1 > z2 else 2


@jit
def _vehicle(x, y, px, py, J, q, phi_f, cx, cy, radius, constants):
    """``(q+, J - B(d_q, J))`` of one vehicle and its obstacle ``(cx, cy, radius)``."""
    h, kappa, kappa2, rho, ratio, z_floor, rotate_lines, costs, entry_one = constants
    ox, oy = x - cx, y - cy
    z = ox * ox + oy * oy
    if not z <= kappa2:  # beyond the perimeter: q+ = 0 whatever the clearances
        return 0, J
    bearing = math.atan2(oy, ox)  # partition_axis with phi = 0
    axis = bearing - phi_f
    figure = _figure(cx, cy, radius, h, axis, bearing if rotate_lines else axis, kappa)
    z1, signed1 = _cut(x, y, figure, kappa, 1)
    z2, signed2 = _cut(x, y, figure, kappa, 2)
    base = -J if costs == 1 else 0.0 if costs == 2 else abs(J) + 1.0  # _haf.RATIO_COSTS
    c1, c2 = base + _barrier(z1, J, rho), base + _barrier(z2, J, rho)
    mode = _mode(q, z1, z2, signed1, signed2, c1, c2, ratio, entry_one)
    z_q = _cut(px, py, figure, kappa, mode)[0]
    return mode, -(-J + _barrier(max(z_q, z_floor), J, rho))


@jit
def mode_and_signal(x, y, px, py, J, q, phi_f, constants, q_out, signal_out):
    """``q+`` and the mode signal of each vehicle, written to ``q_out`` and ``signal_out``.

    Parameters
    ----------
    x, y : ndarray, shape (n,)
        The robots' centres.
    px, py : ndarray, shape (n,)
        Where the barrier is evaluated (the sensor, or the centre again).
    J : ndarray, shape (n,)
        Measured signal.
    q : ndarray of int, shape (n,)
        Current mode.
    phi_f : ndarray, shape (n,)
        Filtered heading offset.
    constants : tuple
        ``(cx, cy, radius, h, kappa, kappa**2, rho, mu - lambda, z_floor,
        rotate_lines, costs, entry_one)``;
        ``costs`` is the index of ``ratio_costs`` in ``RATIO_COSTS``.
    q_out, signal_out : ndarray, shape (n,)
        Outputs.
    """
    cx, cy, radius = constants[0], constants[1], constants[2]
    own = constants[3:]
    for i in range(x.size):
        q_out[i], signal_out[i] = _vehicle(
            x[i], y[i], px[i], py[i], J[i], q[i], phi_f[i], cx, cy, radius, own
        )


@jit
def sensed_mode_and_signal(x, y, px, py, J, q, phi_f, circle, detected, constants, q_out,
                           signal_out):  # fmt: skip
    """:func:`mode_and_signal` for each vehicle's own detected circle.

    Parameters
    ----------
    x, y, px, py, J, q, phi_f : ndarray, shape (n,)
        As :func:`mode_and_signal`.
    circle : (ndarray, ndarray, ndarray), each shape (n,)
        The detected circles' ``cx``, ``cy`` and radius.
    detected : ndarray of bool, shape (n,)
        Where a circle is detected; elsewhere ``z`` is infinite: ``q+ = 0``, the signal ``J``.
    constants : tuple
        ``(h, kappa, kappa**2, rho, mu - lambda, z_floor, rotate_lines, costs, entry_one)``;
        ``costs`` is the index of ``ratio_costs`` in ``RATIO_COSTS``.
    q_out, signal_out : ndarray, shape (n,)
        Outputs.
    """
    cx, cy, radius = circle
    for i in range(x.size):
        if not detected[i]:
            q_out[i], signal_out[i] = 0, J[i]
            continue
        q_out[i], signal_out[i] = _vehicle(
            x[i], y[i], px[i], py[i], J[i], q[i], phi_f[i], cx[i], cy[i], radius[i], constants
        )


def sensed_mode_signal_function(haf):
    """The compiled twin of :func:`models.avoidance._mode_signal.sensed_mode_signal`:
    ``(pose, point, J, q, phi_f, center, radius, detected, haf) -> (q+, signal)``.

    Parameters
    ----------
    haf : HafParameters
        The HAF's parameters (``h``, ``kappa``, ``rho``, the ratio, the options).
    """
    from ._leader import Z_FLOOR

    constants = (
        haf.h, haf.kappa, haf.kappa**2, haf.rho, haf.ratio, Z_FLOOR, haf.rotate == "lines",
        RATIO_COSTS.index(haf.ratio_costs), haf.entry == "mode-1",
    )  # fmt: skip

    def flat(a):
        return np.ascontiguousarray(a, dtype=float).reshape(-1)

    def mode_signal(pose, point, J, q, phi_f, center, radius, detected, _haf):
        shape = np.shape(J)
        x, y = flat(pose[..., 0]), flat(pose[..., 1])
        px, py = (x, y) if point is None else (flat(point[..., 0]), flat(point[..., 1]))
        circle = flat(center[..., 0]), flat(center[..., 1]), flat(np.broadcast_to(radius, shape))
        seen = np.ascontiguousarray(np.broadcast_to(detected, shape)).reshape(-1)
        q_next, signal = np.empty(x.size, dtype=np.int64), np.empty(x.size)
        q = np.ascontiguousarray(q, dtype=np.int64).reshape(-1)
        sensed_mode_and_signal(x, y, px, py, flat(J), q, flat(phi_f), circle, seen, constants,
                               q_next, signal)  # fmt: skip
        return q_next.reshape(shape), signal.reshape(shape)

    return mode_signal
