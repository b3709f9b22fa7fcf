"""The point-mass obstacle-avoidance problem of Poveda et al. (ACC 2018), the thesis's [19].

A single integrator follows the gradient flow of a cost, ``x' = -k grad V(x)``:

* APF: ``V = -J + B(z, J)``, one potential, no modes (Eq. 4-1.2 with the
  barrier of Eq. 4-2.2; ``z`` the squared distance to the safety disc);
* HAF: ``V_q = -J + B(d_q, J)`` of Eq. 4-2.1 in mode ``q`` (``V_0 = -J``)
  with the sets of Section 4-2-2 drawn on the exact line M (the axis from the
  source through the obstacle's centre, pointing away from the source), and
  Algorithm 1 switching ``q``.

Line M (the half-line from the obstacle away from the source) is invariant
under the APF's flow, and every start on it converges to the saddle in front
of the obstacle (a topological necessity for a smooth flow on the plane with
a hole); the HAF's modes are asymmetric about M, so no start on M stays on it.
Both are :class:`hybrid.HybridAutomaton` s for :func:`hybrid.simulate`; the
state is ``(x, y)`` (and ``q``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybrid import HybridAutomaton, Mode, validate

from ..fields import QuadraticField, SignalField
from ._apf import ApfParameters, apf_signal_gradient
from ._automaton import haf_automaton
from ._barrier import log_barrier_partials
from ._geometry import cut_clearance
from ._haf import HafParameters, ModeInputs, ratio_costs

__all__ = ["PointMassScenario", "line_m_axis", "pointmass_apf", "pointmass_haf", "pointmass_line_m"]

STATE_NAMES = ("x", "y")


def line_m_axis(source, center) -> float:
    """Direction [rad] of line M: from the obstacle's centre away from the source.

    Parameters
    ----------
    source, center : (float, float)
        The source and the obstacle's centre.

    Returns
    -------
    float

    Examples
    --------
    >>> round(line_m_axis((0.0, 0.0), (3.0, 3.0)), 12)
    0.785398163397

    Raises
    ------
    ValueError
        If the two points coincide (line M has no direction).
    """
    validate.distinct_points(("source", "center"), source, center)
    return float(np.arctan2(center[1] - source[1], center[0] - source[0]))


def _check_obstacle(center, radius, gain):
    return (
        validate.point("center", center),
        validate.positive("radius", radius),
        validate.positive("gain", gain),
    )


def pointmass_apf(
    field: SignalField, center, radius: float, params: ApfParameters, *, gain: float = 1.0
) -> HybridAutomaton:
    """The point mass under the APF: ``x' = gain * grad(J - B)``, one mode ``"apf"``.

    Parameters
    ----------
    field : SignalField
        The signal ``J`` (maximised; its maximiser is the target).
    center : (float, float)
        Obstacle centre.
    radius : float
        Obstacle radius [m], > 0.
    params : ApfParameters
        Safety margin, range and potential (``shape`` must be ``"circle"``).
    gain : float
        ``k`` of the gradient flow, > 0.

    Returns
    -------
    HybridAutomaton
        One mode, no edges; state ``(x, y, q)``.

    Examples
    --------
    >>> from models.fields import QuadraticField
    >>> apf = pointmass_apf(QuadraticField(), (3.0, 3.0), 0.5, ApfParameters())
    >>> apf.mode_names
    ('apf',)
    """
    center, radius, gain = _check_obstacle(center, radius, gain)
    if params.shape != "circle":
        raise ValueError(f"the point-mass APF needs shape='circle', got {params.shape!r}")
    c = np.array(center)

    def flow(x, t):
        J = field.value(x[0], x[1])
        _, gradient = apf_signal_gradient(J, field.gradient(x[0], x[1]), x, c, radius, params)
        return gain * gradient

    return HybridAutomaton([Mode("apf", flow)], state_names=STATE_NAMES)


def pointmass_haf(
    field: SignalField, center, radius: float, params: HafParameters, *, gain: float = 1.0
) -> HybridAutomaton:
    """The point mass under the HAF: ``x' = -gain * grad V_q`` with Algorithm 1 (Poveda et al.).

    ``V_0 = -J``, ``V_q = -J + B(d_q, J)`` for ``q = 1, 2`` (Eq. 4-2.1, 4-2.2),
    the sets drawn about the exact line M (:func:`line_m_axis`), the law of
    :func:`~models.avoidance.haf_automaton`.

    Parameters
    ----------
    field : SignalField
        The signal ``J`` (its maximiser is the target).
    center : (float, float)
        Obstacle centre.
    radius : float
        Obstacle radius [m], > 0.
    params : HafParameters
        ``kappa``, ``mu``, ``lam``, ``rho``, ``h``, ``ratio_costs`` (``phi_*`` unused:
        line M is known).
    gain : float
        ``k`` of the gradient flow, > 0.

    Returns
    -------
    HybridAutomaton
        Modes ``"0"``, ``"1"``, ``"2"``; state ``(x, y, q)``.

    Examples
    --------
    >>> from models.fields import QuadraticField
    >>> p = HafParameters(kappa=3.0, mu=2.0, lam=0.5)
    >>> haf = pointmass_haf(QuadraticField(), (3.0, 3.0), 0.5, p)
    >>> haf.mode_names
    ('0', '1', '2')
    """
    center, radius, gain = _check_obstacle(center, radius, gain)
    c = np.array(center)
    axis = line_m_axis(field.source, center)

    def clearances(x):
        return [cut_clearance(x, c, radius, params.h, axis, params.kappa, q) for q in (1, 2)]

    def flow_in(q):
        def flow(x, t):
            J, grad_J = field.value(x[0], x[1]), field.gradient(x[0], x[1])
            if q == 0:
                return gain * grad_J
            clearance = clearances(x)[q - 1]
            slope, d_J = log_barrier_partials(clearance.z, J, params.rho)
            grad_z = 2.0 * (x - clearance.nearest)
            with np.errstate(invalid="ignore"):  # NaN in the cut: an ODE step is refused
                return gain * (grad_J - slope * grad_z - d_J * grad_J)

        return flow

    def inputs(x, t):
        one, two = clearances(x)
        c1, c2 = ratio_costs(field.value(x[0], x[1]), one.z, two.z, params)
        offset = x - c
        return ModeInputs(float(offset @ offset), one.z, two.z, one.signed, two.signed, c1, c2)

    return haf_automaton([flow_in(q) for q in range(3)], inputs, params, state_names=STATE_NAMES)


@dataclass(frozen=True)
class PointMassScenario:
    """The APF and HAF point masses on one layout, and a start on line M.

    Attributes
    ----------
    apf, haf : HybridAutomaton
        :func:`pointmass_apf` and :func:`pointmass_haf`.
    start : ndarray, shape (2,)
        A point on line M, outside the detection perimeter.
    source, center : (float, float)
        Target and obstacle centre.
    radius : float
        Obstacle radius, finite and > 0.
    """

    apf: HybridAutomaton
    haf: HybridAutomaton
    start: np.ndarray
    source: tuple[float, float]
    center: tuple[float, float]
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", validate.positive("radius", self.radius))

    def initial_states(self, start=None) -> tuple[np.ndarray, np.ndarray]:
        """``(apf_x0, haf_x0)`` for :func:`hybrid.simulate`: the start (default
        :attr:`start`) in mode ``"apf"`` and in mode ``"0"``.

        Parameters
        ----------
        start : array_like, shape (2,), optional
            Another start.
        """
        start = self.start if start is None else np.asarray(start, dtype=float)
        return self.apf.initial_state("apf", start), self.haf.initial_state("0", start)


def pointmass_line_m(
    *,
    field: SignalField | None = None,
    center=(3.0, 3.0),
    radius: float = 0.5,
    apf: ApfParameters | None = None,
    haf: HafParameters | None = None,
    start_distance: float = 3.0 * np.sqrt(2.0),
    gain: float = 1.0,
) -> PointMassScenario:
    """The layout of Section 4-3 for the point mass: the APF and HAF systems and a start on M.

    Defaults: the field of Eq. 3-1.5 (source at the origin), the obstacle of
    radius 0.5 at (3, 3), the start ``start_distance`` beyond the centre on M
    (3 m: the thesis's (6, 6)), the barrier of Fig. 4-13 (``rho = 0.75``,
    ``h = 0.5``), ``kappa = 3``, ``mu - lambda = 1e4``.

    Parameters
    ----------
    field : SignalField, optional
        Default :class:`models.fields.QuadraticField`.
    center : (float, float)
        Obstacle centre.
    radius : float
        Obstacle radius [m].
    apf : ApfParameters, optional
        Default ``ApfParameters()``.
    haf : HafParameters, optional
        Default ``HafParameters(kappa=3, mu=1e4 + 0.5, lam=0.5)``.
    start_distance : float
        Distance of the start from the centre along M [m], > 0.
    gain : float
        Gradient-flow gain, > 0.

    Returns
    -------
    PointMassScenario

    Examples
    --------
    >>> from hybrid import simulate
    >>> s = pointmass_line_m()
    >>> s.start.round(12).tolist()
    [6.0, 6.0]
    >>> apf0, haf0 = s.initial_states()
    >>> arc = simulate(s.haf.system, haf0, (0.0, 10.0), 20)
    >>> bool(np.hypot(*arc.x[-1, :2]) < 0.05)
    True
    """
    field = QuadraticField() if field is None else field
    apf = ApfParameters() if apf is None else apf
    haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5) if haf is None else haf
    center = validate.point("center", center)
    start_distance = validate.positive("start_distance", start_distance)
    axis = line_m_axis(field.source, center)
    start = np.array(center) + start_distance * np.array([np.cos(axis), np.sin(axis)])
    return PointMassScenario(
        apf=pointmass_apf(field, center, radius, apf, gain=gain),
        haf=pointmass_haf(field, center, radius, haf, gain=gain),
        start=start,
        source=field.source,
        center=center,
        radius=float(radius),
    )
