"""The HAF leader in continuous time: unicycle + extremum seeking of Chapter 3 + Algorithm 1.

Mode ``q`` flows the continuous closed loop of Fig. 3-2 (``models.source_seeking``)
with the measurement replaced by the mode-dependent signal of Eq. 4-2.1 with
the maximiser's sign, ``J(r_s) - B(d_q(p), J(r_s))`` (``J(r_s)`` in mode 0),
which enters the high-pass filter; ``p`` is the sensor ``r_s`` or the centre
(``HafParameters.evaluate_at``). Algorithm 1 reads the robot's centre ``r_i``
(the LiDAR's position): ``z``, membership of ``O_q`` and ``d_q`` there, and the
measured ``J`` in its costs. Sensing is perfect: the true obstacle circle.

State ``(x, y, theta, eta, phi_f, q)``. ``phi_f`` is the low-passed heading
offset ``phi`` that turns the partition figure (Section 4-2-2). The thesis's
moving average of ``N`` samples needs ``N`` states; in continuous time it is
replaced by the first-order low-pass with the same delay at low frequency,
``phi_f' = wrap(phi - phi_f) / tau`` with ``tau = N / (2 phi_rate)`` (12.5 s for
the thesis's 2500 samples at 100 Hz).

Inside the excluded set the barrier is infinite; the flow uses
``max(d_q, Z_FLOOR)`` so that an ODE stage that overshoots the boundary stays
finite (the switch of Algorithm 1 is located on the boundary itself).
"""

from __future__ import annotations

import math

import numpy as np

from hybrid import HybridAutomaton, SampledDataSystem, validate

from ..drive import Drive, drive_interval
from ..source_seeking import SourceSeekingParameters, es_inputs, measure
from ..unicycle import saturate, unicycle_arc, unicycle_rates
from ._automaton import haf_automaton
from ._geometry import heading_offset, robot_cut_clearance
from ._haf import HafParameters, ModeInputs, haf_signal, ratio_costs
from ._options import barrier_point

__all__ = [
    "DRIVE_NAMES",
    "Z_FLOOR",
    "check_drive",
    "haf_leader",
    "haf_leader_initial_state",
    "unicycle_at_samples",
]

#: Smallest ``d_q`` [m^2] the flow's barrier is evaluated at.
Z_FLOOR = 1e-12
STATE_NAMES = ("x", "y", "theta", "eta", "phi_f")


#: Controller states of a leader's drive: its actual velocities (the ROSbot drive of
#: Chapter 3's presets, :mod:`models.drive`; not in the thesis).
DRIVE_NAMES = ("v_a", "Omega_a")


def check_drive(drive) -> Drive | None:
    """``drive``, or None for the kinematic unicycle; refuse what a leader cannot run."""
    if drive is None:
        return None
    if not isinstance(drive, Drive):
        raise TypeError(f"`drive` must be a models.drive.Drive or None, got {drive!r}")
    if drive.command_rate is not None:
        raise ValueError(
            f"`drive.command_rate` must be None for an avoidance leader (the drive reads "
            f"every 40 Hz command), got {drive.command_rate!r}"
        )
    return None if drive.is_kinematic else drive


def unicycle_at_samples(
    controller, period: float, controller_names, drive: Drive | None = None, noise=None
) -> SampledDataSystem:
    """A 40 Hz leader: the unicycle moving along its exact arc under the ``(v, Omega)``
    that ``controller(xc, pose, t, k)`` holds for one ``period``.

    With a ``drive`` (:class:`models.drive.Drive`, as Chapter 3's presets), the
    commands pass it first: two more controller states :data:`DRIVE_NAMES`, the
    drive's velocities (start them at 0, at rest), and the unicycle moves along
    the arc of their means over the period, as :func:`models.seeker.zoh_seeker`
    does. ``noise`` is the generator the controller draws from
    (:attr:`hybrid.SampledDataSystem.noise`).
    """
    drive = check_drive(drive)
    if drive is not None:
        n, command = len(controller_names), controller
        controller_names = (*controller_names, *DRIVE_NAMES)

        def controller(xc, pose, t, k):
            memory, u = command(xc[..., :n], pose, t, k)
            v_a, omega_a = xc[..., n], xc[..., n + 1]
            ends, means = drive_interval(v_a, omega_a, u[..., 0], u[..., 1], drive, period)
            held = np.concatenate([memory, np.stack(ends, axis=-1)], axis=-1)
            return held, np.stack(means, axis=-1)

    return SampledDataSystem(
        plant_flow=lambda pose, u, t: unicycle_rates(pose, u[..., 0], u[..., 1]),
        plant_solution=lambda pose, u, t, dt: unicycle_arc(pose, u[..., 0], u[..., 1], dt),
        controller=controller,
        period=period,
        n_plant=3,
        n_controller=len(controller_names),
        n_input=2,
        plant_names=("x", "y", "theta"),
        controller_names=controller_names,
        input_names=("v", "Omega"),
        noise=noise,
    )


def check_leader(seeking, center, radius, *, continuous: bool):
    """The seeker's type, no actuator lag (and no noise in continuous time); the obstacle."""
    if not isinstance(seeking, SourceSeekingParameters):
        raise TypeError(
            f"`seeking` must be a SourceSeekingParameters, got {type(seeking).__name__}"
        )
    if continuous and seeking.noise_std > 0:
        raise ValueError(
            "a continuous leader is deterministic; `noise_std` must be 0, "
            f"got {seeking.noise_std!r}"
        )
    if seeking.actuator_lag is not None:
        raise ValueError("the avoidance leaders have no actuator lag; use actuator_lag=None")
    return np.array(validate.point("center", center)), validate.positive("radius", radius)


def check_perimeter(haf, radius: float) -> None:
    """Refuse a detection perimeter ``kappa`` that does not enclose the virtual box's
    near corner ``K`` at ``sqrt(2) (radius + h)`` from the centre (Section 4-2-2): within
    it the partition lines, and so the sets O1 and O2 of modes 1 and 2, would not exist."""
    corner = math.sqrt(2.0) * (radius + haf.h)
    if not haf.kappa > corner:
        raise ValueError(
            f"`kappa` must exceed sqrt(2) (radius + h) = {corner:g} m, the distance of the "
            f"virtual box's corner from the obstacle's centre (radius {radius:g}, h {haf.h:g}), "
            f"so that the partition lines exist; got kappa={haf.kappa!r}"
        )


def haf_leader(
    seeking: SourceSeekingParameters, haf: HafParameters, center, radius: float
) -> HybridAutomaton:
    """The HAF leader (Section 4-2, Fig. 4-9) as a hybrid automaton for :func:`hybrid.simulate`.

    Parameters
    ----------
    seeking : SourceSeekingParameters
        The extremum seeker (either sensor), field and limits; ``noise_std = 0``.
    haf : HafParameters
        ``kappa``, ``mu``, ``lam``, ``rho``, ``h``, ``evaluate_at``, ``ratio_costs``
        and the ``phi`` filter (module docstring).
    center : (float, float)
        The obstacle's centre (perfect sensing).
    radius : float
        Its radius [m], > 0.

    Returns
    -------
    HybridAutomaton
        Modes ``"0"``, ``"1"``, ``"2"``; state ``(x, y, theta, eta, phi_f, q)``.
        Start it with :func:`haf_leader_initial_state`. The jump set is bounded
        (the perimeter): give :func:`hybrid.simulate` a ``max_step``.

    Examples
    --------
    >>> from hybrid import simulate
    >>> seeking = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80,
    ...                                   alpha=1.8, R=0.1, b=0.0, V_c=0.1)
    >>> haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)
    >>> leader = haf_leader(seeking, haf, (3.0, 3.0), 0.5)
    >>> x0 = haf_leader_initial_state(leader, seeking, [4.4, 4.4, -3 * np.pi / 4], (3.0, 3.0))
    >>> arc = simulate(leader, x0, (0.0, 0.5), 100)
    >>> leader.mode_sequence(arc)[:2]
    ('0', '2')
    """
    c, radius = check_leader(seeking, center, radius, continuous=True)
    check_perimeter(haf, radius)
    tau = haf.phi_window / 2.0

    def clearance(point, x, q):
        return robot_cut_clearance(point, x[:2], c, radius, haf.h, haf.kappa, x[4], q, haf.rotate)

    def flow_in(q):
        def flow(x, t):
            pose = x[:3]
            J = measure(pose, t, seeking)
            signal = J
            if q:
                point = barrier_point(pose, t, seeking, haf)
                point = x[:2] if point is None else point
                z_q = max(float(clearance(point, x, q).z), Z_FLOOR)
                signal = float(haf_signal(J, z_q, q, haf.rho))
            xi = signal - x[3]
            v, omega = saturate(*es_inputs(xi, t, seeking), seeking.limits)
            rates = np.empty(5)
            rates[:3] = unicycle_rates(pose, v, omega)
            rates[3] = seeking.h * xi
            rates[4] = np.angle(np.exp(1j * (heading_offset(pose, c) - x[4]))) / tau
            return rates

        return flow

    def inputs(x, t):
        one, two = clearance(x[:2], x, 1), clearance(x[:2], x, 2)
        c1, c2 = ratio_costs(measure(x[:3], t, seeking), one.z, two.z, haf)
        offset = x[:2] - c
        return ModeInputs(float(offset @ offset), one.z, two.z, one.signed, two.signed, c1, c2)

    return haf_automaton([flow_in(q) for q in range(3)], inputs, haf, state_names=STATE_NAMES)


def haf_leader_initial_state(
    leader: HybridAutomaton, seeking: SourceSeekingParameters, pose, center
) -> np.ndarray:
    """Start of :func:`haf_leader` in mode 0: the filter at rest (``eta = J(r_s(0))``,
    so ``xi(0) = 0``, as :func:`models.source_seeking.initial_filter_state`) and
    ``phi_f = phi(0)``.

    Parameters
    ----------
    leader : HybridAutomaton
        From :func:`haf_leader`.
    seeking : SourceSeekingParameters
        The parameters given to it.
    pose : array_like, shape (3,)
        Initial ``(x, y, theta)``.
    center : (float, float)
        The obstacle's centre.

    Returns
    -------
    ndarray, shape (6,)
    """
    pose = np.asarray(pose, dtype=float)
    eta = measure(pose, 0.0, seeking)
    phi = heading_offset(pose, np.asarray(center, dtype=float))
    return leader.initial_state("0", [*pose, float(eta), float(phi)])
