"""The 40 Hz leader's sample from ``phi_f`` to ``(q+, J - B(d_q, J))``, by backend.

``"numpy"`` evaluates the batched geometry of :mod:`._geometry` and
:func:`~._haf.mode_update`; ``"numba"`` the compiled per-vehicle loop of
:mod:`._haf_compiled` (the optional extra ``hybridkit[numba]``). Both take
``(pose, point, J, q, phi_f)``: poses ``(..., 3)``, the barrier's point
``(..., 2)`` or None for the centre, and the batch's ``J``, current modes and
filtered heading offsets.
"""

from __future__ import annotations

import numpy as np

from .._backends import BACKENDS, compiled
from .._operands import maximum, where
from ._geometry import _clearances, robot_figure
from ._haf import RATIO_COSTS, HafParameters, ModeInputs, haf_signal, mode_update, ratio_costs
from ._leader import Z_FLOOR

__all__ = ["BACKENDS", "mode_signal_function", "sensed_mode_signal"]


def mode_signal_function(backend: str, center: np.ndarray, radius: float, haf: HafParameters):
    """``(pose, point, J, q, phi_f) -> (q+, signal)`` for the obstacle ``(center, radius)``."""
    if backend == "numba":
        return _compiled(center, radius, haf)

    def mode_signal(pose, point, J, q, phi_f):
        inputs, z_at = _mode_quantities(pose, J, phi_f, center, radius, haf, point)
        return _update_and_signal(q, inputs, z_at, J, haf)

    return mode_signal


def sensed_mode_signal(pose, point, J, q, phi_f, center, radius, detected, haf):
    """The NumPy sample for a detected obstacle: ``center`` ``(..., 2)`` and ``radius``
    ``(...)`` per vehicle, and, where nothing is ``detected``, ``z`` infinite (mode 0)."""
    inputs, z_at = _mode_quantities(pose, J, phi_f, center, radius, haf, point)
    inputs = inputs._replace(z=np.where(detected, inputs.z, np.inf))
    return _update_and_signal(q, inputs, z_at, J, haf)


def _update_and_signal(q, inputs, z_at, J, haf):
    """Algorithm 1's ``q+`` and the mode signal ``J - B(d_q, J)`` (``J`` in mode 0), of
    ``q``'s shape; one vehicle's mode and ``J`` enter as numbers (:func:`_mode_quantities`)."""
    shape, one = np.shape(q), np.size(q) == 1
    q = mode_update(np.asarray(q).item() if one else q, inputs, haf)
    z_q = maximum(where(q == 1, *z_at), Z_FLOOR)
    signal = haf_signal(np.asarray(J).item() if one else J, z_q, q, haf.rho)
    return np.reshape(q, shape), np.reshape(signal, shape)


def _mode_quantities(pose, J, phi_f, c, radius, haf, point):
    """``ModeInputs`` at the centre and ``(z_1, z_2)`` at the barrier's point, batched.

    One figure per vehicle serves the four clearances (both modes at the centre
    and at the point). One vehicle is evaluated in numbers (:mod:`models._operands`:
    the same operations as a batch's, to the bit, without NumPy's per-call cost).
    """
    one = np.size(pose) == 3
    x, y = _components(pose, one)[:2]
    cx, cy = _components(c, one)
    radius, phi_f = (np.asarray(v).item() for v in (radius, phi_f)) if one else (radius, phi_f)
    figure = robot_figure(x, y, cx, cy, radius, haf.h, haf.kappa, phi_f, haf.rotate)
    at_centre = _clearances(x, y, figure)
    z1, z2 = at_centre[0].z, at_centre[1].z
    c1, c2 = ratio_costs(np.asarray(J).item() if one else J, z1, z2, haf)
    dx, dy = x - cx, y - cy
    inputs = ModeInputs(dx * dx + dy * dy, z1, z2, at_centre[0].signed, at_centre[1].signed, c1, c2)
    if point is None:
        return inputs, (z1, z2)
    return inputs, tuple(clearance.z for clearance in _clearances(*_components(point, one), figure))


def _components(a, one: bool):
    """The components of ``a``'s last axis: floats for one vehicle, else arrays."""
    a = np.asarray(a, dtype=float)
    return a.reshape(-1).tolist() if one else [a[..., k] for k in range(a.shape[-1])]


def _compiled(center, radius, haf):
    mode_and_signal = compiled("models.avoidance._haf_compiled", "mode_and_signal")
    constants = (
        float(center[0]), float(center[1]), float(radius), haf.h, haf.kappa, haf.kappa**2,
        haf.rho, haf.ratio, Z_FLOOR, haf.rotate == "lines", RATIO_COSTS.index(haf.ratio_costs),
        haf.entry == "mode-1",
    )  # fmt: skip

    def flat(a):
        return np.ascontiguousarray(a, dtype=float).reshape(-1)

    def mode_signal(pose, point, J, q, phi_f):
        shape = np.shape(J)
        x, y = flat(pose[..., 0]), flat(pose[..., 1])
        px, py = (x, y) if point is None else (flat(point[..., 0]), flat(point[..., 1]))
        q_next, signal = np.empty(x.size, dtype=np.int64), np.empty(x.size)
        q = np.ascontiguousarray(q, dtype=np.int64).reshape(-1)
        mode_and_signal(x, y, px, py, flat(J), q, flat(phi_f), constants, q_next, signal)
        return q_next.reshape(shape), signal.reshape(shape)

    return mode_signal
