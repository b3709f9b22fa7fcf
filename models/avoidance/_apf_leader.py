"""The APF leader (Section 4-1, Fig. 4-11): unicycle + extremum seeking fed ``J + U``, batched.

The extremum seeker of Chapter 3 is fed the APF signal of Eq. 4-1.2 with the
maximiser's sign (:func:`~models.avoidance.apf_signal`), with the potential
evaluated at the sensor or at the centre (``ApfParameters.evaluate_at``) and
the diamond's corner (Fig. B-4) towards the robot's centre. Sensing is
perfect. Continuous (:func:`apf_leader`, Fig. 3-2) and at 40 Hz
(:func:`apf_zoh_leader`, Section 3-2), like the HAF leader without modes.
"""

from __future__ import annotations

import numpy as np

from hybrid import Everywhere, HybridSystem, Nowhere, SampledDataSystem
from hybrid.batch import stack_states

from ..drive import Drive
from ..sensing import Sensing
from ..source_seeking import (
    SourceSeekingParameters,
    discrete_hpf_step,
    es_inputs,
    measure,
)
from ..unicycle import saturate, unicycle_rates
from ._apf import ApfParameters, floored_apf_signal
from ._leader import Z_FLOOR, check_leader, unicycle_at_samples
from ._options import barrier_point
from ._sensed import SensedObstacle

__all__ = ["apf_leader", "apf_zoh_leader"]


def _signal(pose, t, J, c, radius, apf, seeking):
    """The APF signal at the evaluation point, the diamond's corner towards the centre."""
    offset = pose[..., :2] - c
    axis = np.arctan2(offset[..., 1], offset[..., 0])
    point = barrier_point(pose, t, seeking, apf)
    point = pose[..., :2] if point is None else point
    return floored_apf_signal(J, point, c, radius, apf, axis, Z_FLOOR)


def apf_leader(
    seeking: SourceSeekingParameters, apf: ApfParameters, center, radius: float
) -> HybridSystem:
    """The continuous APF leader: Fig. 3-2 with the measurement replaced by Eq. 4-1.2.

    Parameters
    ----------
    seeking : SourceSeekingParameters
        The extremum seeker, field and limits; ``noise_std = 0``.
    apf : ApfParameters
        Safety margin, range, shape, potential and evaluation point.
    center : (float, float)
        The obstacle's centre (perfect sensing).
    radius : float
        Its radius [m], > 0.

    Returns
    -------
    HybridSystem
        Pure flow; state ``(x, y, theta, eta)``; start the filter with
        ``eta(0) = J(r_s(0))`` (:func:`models.source_seeking.initial_filter_state`).

    Examples
    --------
    >>> seeking = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80,
    ...                                   alpha=1.8, R=0.1, b=0.0, V_c=0.1)
    >>> apf_leader(seeking, ApfParameters(), (3.0, 3.0), 0.5).state_names
    ('x', 'y', 'theta', 'eta')
    """
    c, radius = check_leader(seeking, center, radius, continuous=True)

    def flow(x, t):
        pose = x[:3]
        xi = float(_signal(pose, t, measure(pose, t, seeking), c, radius, apf, seeking)) - x[3]
        v, omega = saturate(*es_inputs(xi, t, seeking), seeking.limits)
        rates = np.empty(4)
        rates[:3] = unicycle_rates(pose, v, omega)
        rates[3] = seeking.h * xi
        return rates

    return HybridSystem(
        flow_map=flow,
        jump_map=lambda x: x,
        flow_set=Everywhere(),
        jump_set=Nowhere(),
        state_names=("x", "y", "theta", "eta"),
    )


def apf_zoh_leader(
    seeking: SourceSeekingParameters,
    apf: ApfParameters,
    center,
    radius: float,
    *,
    rng: np.random.Generator | None = None,
    sensing: Sensing | None = None,
    drive: Drive | None = None,
) -> SampledDataSystem:
    """The 40 Hz APF leader: the ZOH loop of Section 3-2 fed the signal of Eq. 4-1.2.

    Without ``sensing`` the potential is that of the true circle; with it, of
    the latest detection (:mod:`models.avoidance._sensed`), and the signal is
    the bare measurement while nothing is detected.

    Parameters
    ----------
    seeking : SourceSeekingParameters
        The extremum seeker, its period, field, limits and measurement noise.
    apf : ApfParameters
        The APF's parameters.
    center : (float, float)
        The obstacle's centre (the true circle, and what the LiDAR sees).
    radius : float
        Its radius [m], > 0.
    rng : numpy.random.Generator or hybrid.MemberStreams, optional
        Source of the measurement noise (needed when ``seeking.noise_std > 0``)
        and of the LiDAR's range noise (none without it).
    sensing : models.sensing.Sensing, optional
        Detect the obstacle at the LiDAR's rate instead of knowing it.
    drive : models.drive.Drive, optional
        The ROSbot's drive between the commands and the unicycle (Chapter 3's
        presets); None (default) is the kinematic unicycle of Eq. 3-1.2.

    Returns
    -------
    SampledDataSystem
        Plant ``(x, y, theta)``, controller ``(y_prev, s_prev)`` (the filter's
        last output and input; start them at 0, sample 0 sets them) followed,
        with ``sensing``, by the held detection ``(obstacle_x, obstacle_y,
        obstacle_r)`` and, with ``sensing.tracking``, its track (start them at
        0, none: sample 0 scans; :mod:`models.avoidance._sensed`), then, with
        a ``drive``, its velocities ``(v_a, Omega_a)`` (start them at 0), input
        ``(v, Omega)``.

    Examples
    --------
    >>> from hybrid import simulate_ensemble
    >>> seeking = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80,
    ...                                   alpha=1.8, R=0.1, b=0.0, V_c=0.1)
    >>> loop = apf_zoh_leader(seeking, ApfParameters(), (3.0, 3.0), 0.5)
    >>> poses = np.array([[6.0, 6.0, -3 * np.pi / 4]])
    >>> run = simulate_ensemble(loop, poses, np.zeros((1, 2)), n_samples=40)
    >>> run.plant_final.shape
    (1, 3)
    """
    c, radius = check_leader(seeking, center, radius, continuous=False)
    if seeking.noise_std > 0 and rng is None:
        raise ValueError(
            f"noise_std is {seeking.noise_std} > 0: pass rng=numpy.random.default_rng(seed)"
        )

    sensed = None
    if sensing is not None:
        sensed = SensedObstacle(sensing, [[*c, radius]], rng, period=seeking.T)
    names = ("y_prev", "s_prev") + (() if sensed is None else sensed.names)

    def controller(xc, pose, t, k):
        J = measure(pose, t, seeking, rng)
        if sensed is None:
            signal, held = _signal(pose, t, J, c, radius, apf, seeking), np.zeros((*np.shape(J), 0))
        else:
            held, (center, r, detected) = sensed.update(xc[..., 2:], pose, k)
            signal = np.where(detected, _signal(pose, t, J, center, r, apf, seeking), J)
        y = 0.0 * signal if k == 0 else discrete_hpf_step(xc[..., 0], signal, xc[..., 1], seeking)
        v, omega = saturate(*es_inputs(y, t, seeking), seeking.limits)
        return np.concatenate([stack_states((y, signal)), held], axis=-1), stack_states((v, omega))

    return unicycle_at_samples(controller, seeking.T, names, drive, noise=rng)
