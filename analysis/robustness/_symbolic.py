"""The point mass's flows as CasADi expressions, for the gradient search.

The same equations as :func:`models.avoidance.pointmass_apf` and
:func:`~models.avoidance.pointmass_haf`, written a second time in CasADi's
algebra (NumPy's cannot be differentiated): the quadratic field
(Eq. 3-1.5), the barrier of Eq. 4-2.2 and, for the HAF in mode ``q``, the
squared distance ``d_q`` of Eq. 4-2.1 to the virtual box united with the
cut ``W_q`` inside the detection perimeter (Section 4-2-2), the figure drawn
on the exact line M. The anchor points of the figure (the corner ``K`` and
the partition lines' ends) come from :func:`models.avoidance.partition_lines`;
the tests hold every expression to the NumPy one at random points.

Each flow is ``x' = gain * grad S(x + n)``: the law reads the position
``x + n`` (the ``position`` channel), ``S = J - B`` (``S = J`` in the HAF's
mode 0).
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from models.avoidance import ApfParameters, HafParameters, line_m_axis, partition_lines
from models.fields import QuadraticField

__all__ = ["apf_flow", "barrier", "cut_distance", "field_value", "haf_flows"]

#: Squared distances are floored here inside the barrier's logarithm (finite everywhere).
Z_FLOOR = 1e-12


def field_value(field: QuadraticField, p):
    """Eq. 3-1.5: ``J = f* - q_x (x - x*)^2 - q_y (y - y*)^2`` of a CasADi point ``p``."""
    if not isinstance(field, QuadraticField):
        raise ValueError(
            f"the gradient search knows the quadratic field of Eq. 3-1.5, got {field!r}"
        )
    dx, dy = p[0] - field.source[0], p[1] - field.source[1]
    return field.f_star - field.q_x * dx * dx - field.q_y * dy * dy


def barrier(z, J, rho: float):
    """Eq. 4-2.2: ``(|J| + 1)(z - rho)^2 log(rho / z)`` for ``z < rho``, 0 beyond."""
    zf = ca.fmax(z, Z_FLOOR)
    inside = (ca.fabs(J) + 1.0) * (zf - rho) ** 2 * ca.log(rho / zf)
    return ca.if_else(z < rho, inside, 0.0)


def _segment2(p, a, b):
    """Squared distance from ``p`` to the segment ``[a, b]``."""
    d = b - a
    s = ca.fmin(ca.fmax(ca.dot(p - a, d) / float(d @ d), 0.0), 1.0)
    e = p - (a + s * d)
    return ca.dot(e, e)


def _ray_to_circle(origin, direction, center, radius):
    """Distance along the unit ``direction`` from ``origin`` (inside) to the circle."""
    o = origin - center
    b = float(o @ direction)
    return -b + math.sqrt(b * b - float(o @ o) + radius * radius)


def cut_distance(p, center, radius: float, h: float, axis: float, kappa: float, q: int):
    """``d_q``: the squared distance of ``p`` to ``R^2 \\ O_q`` (Eq. 4-2.1), the figure
    fixed (a CasADi expression of :func:`models.avoidance.cut_clearance`'s ``z``)."""
    c = np.asarray(center, dtype=float)
    u = np.array([math.cos(axis), math.sin(axis)])
    n = np.array([-u[1], u[0]])
    half = radius + h
    figure = partition_lines(c, radius, h, axis, kappa)
    corner, end_plus, end_minus = (np.asarray(a) for a in figure)
    if math.hypot(*(corner - c)) > kappa:
        raise ValueError(f"`kappa` {kappa} leaves the box's corner outside the perimeter")
    # the box
    o = p - c
    l1 = ca.dot(o, (u + n) / math.sqrt(2.0))
    l2 = ca.dot(o, (n - u) / math.sqrt(2.0))
    g1, g2 = ca.fmax(ca.fabs(l1) - half, 0.0), ca.fmax(ca.fabs(l2) - half, 0.0)
    box = g1 * g1 + g2 * g2
    # the cut W_q inside the perimeter: between the partition line and the box edge
    side = 1.0 if q == 1 else -1.0
    f = (u + side * n) / math.sqrt(2.0)
    b = (side * n - u) / math.sqrt(2.0)
    line_end = end_plus if q == 1 else end_minus
    edge_end = corner + _ray_to_circle(corner, b, c, kappa) * b
    normal_f = np.array([-side * f[1], side * f[0]])
    normal_b = np.array([side * b[1], -side * b[0]])
    rho = ca.sqrt(ca.dot(o, o))

    def in_wedge(point):
        r = point - corner
        return ca.logic_and(ca.dot(r, normal_f) >= 0, ca.dot(r, normal_b) >= 0)

    radial = c + kappa * o / ca.fmax(rho, 1e-12)
    arc = ca.if_else(in_wedge(radial), (rho - kappa) ** 2, ca.inf)
    edges = ca.fmin(_segment2(p, corner, line_end), _segment2(p, corner, edge_end))
    outside = ca.fmin(edges, arc)
    wedge = ca.if_else(ca.logic_and(in_wedge(p), rho <= kappa), 0.0, outside)
    return ca.fmin(box, wedge)


def _gradient_flow(signal, gain: float):
    """``(x, n) -> gain * grad S(x + n)`` as a CasADi function of two 2-vectors."""
    x, n = ca.SX.sym("x", 2), ca.SX.sym("n", 2)
    p = ca.SX.sym("p", 2)
    grad = ca.gradient(signal(p), p)
    at = ca.Function("grad", [p], [grad])
    return ca.Function("flow", [x, n], [gain * at(x + n)])


def apf_flow(field: QuadraticField, center, radius: float, params: ApfParameters, gain=1.0):
    """The APF point mass (:func:`models.avoidance.pointmass_apf`): ``S = J - B(z, J)``,
    ``z`` the squared distance to the disc of radius ``radius + h``."""
    if params.shape != "circle" or params.potential != "log-barrier":
        raise ValueError("the gradient search knows the circle APF with the log barrier")
    c = np.asarray(center, dtype=float)

    def signal(p):
        J = field_value(field, p)
        gap = ca.fmax(ca.norm_2(p - c) - (radius + params.h), 0.0)
        return J - barrier(gap * gap, J, params.rho)

    return _gradient_flow(signal, gain)


def haf_flows(field: QuadraticField, center, radius: float, params: HafParameters, gain=1.0):
    """The HAF point mass's flows in modes 0, 1, 2 (:func:`models.avoidance.pointmass_haf`):
    ``S_0 = J``, ``S_q = J - B(d_q, J)``, the figure on the exact line M."""
    axis = line_m_axis(field.source, center)

    def mode(q):
        def signal(p):
            J = field_value(field, p)
            if q == 0:
                return J
            d = cut_distance(p, center, radius, params.h, axis, params.kappa, q)
            return J - barrier(d, J, params.rho)

        return signal

    return [_gradient_flow(mode(q), gain) for q in range(3)]
