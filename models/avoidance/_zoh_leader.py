"""The HAF leader at 40 Hz (Sections 3-2, 4-2-2): Algorithm 1 applied at the samples, batched.

At each sample ``t_k = kT`` the controller measures ``J(k)`` at the sensor,
appends the heading offset ``phi(k)`` to the moving average of
``N_T = round(N T_phi / T)`` samples (the window of ``N`` samples at
``phi_rate``, kept in seconds: 1000 samples at 40 Hz for the thesis's 2500 at
100 Hz), updates ``q`` with :func:`~models.avoidance.mode_update` on the same
:class:`~models.avoidance.ModeInputs` as the continuous automaton, feeds the
mode signal ``J - B(d_q, J)`` to the discrete high-pass filter of Eq. 3-2.1
and holds the saturated ``(v, Omega)`` of Eq. 3-1.4/3-1.8 until the next
sample; the unicycle moves along its exact arc.

Controller state ``(y_prev, s_prev, q, phi_sum, phi_1, ..., phi_N)``: the
filter's last output and input (the mode signal), the mode, and the moving
average of the unwrapped ``phi`` as a ring of ``N`` samples with their sum.
Sample ``k`` writes its ``phi`` (unwrapped against the newest, in slot
``(k - 1) mod N``) into slot ``k mod N``, over the oldest, and updates the
sum by the two samples' difference: ``O(1)`` per sample, not ``O(N)``. At
every ``N``-th sample (slot ``N``) the sum is re-summed from the ring, so
rounding cannot drift: each update rounds by at most ``2 eps N max|phi|``
(``eps`` the double's epsilon), so between re-sums the mean ``phi_sum / N``
differs from the ring's mean by at most ``2 N eps max|phi|``, 4.4e-13 rad
per radian of ``|phi|`` for the thesis's ``N = 1000``.
:func:`phi_window_order` gives the slots in time order. With
``phi_filter="first-order"`` the window is one state, ``phi_f``, updated by
the exact step of ``phi_f' = (phi - phi_f) / tau`` over a period.

A state the controller returned itself is updated in place at its next
sample (the ensemble engine hands it back; copying ``N`` states per vehicle
and sample would cost more than the law); any other state (the first one,
a compacted batch, a slice of :func:`hybrid.simulate`'s state) is copied first.
"""

from __future__ import annotations

import weakref

import numpy as np

from hybrid import SampledDataSystem, validate
from hybrid.batch import stack_states

from .._backends import compiled
from ..drive import Drive
from ..sensing import Sensing
from ..source_seeking import (
    SourceSeekingParameters,
    discrete_hpf_step,
    es_inputs,
    measure,
)
from ..unicycle import saturate
from ._geometry import heading_offset
from ._haf import HafParameters
from ._leader import DRIVE_NAMES, check_drive, check_leader, check_perimeter, unicycle_at_samples
from ._mode_signal import BACKENDS, mode_signal_function, sensed_mode_signal
from ._options import barrier_point, check_choice
from ._sensed import SensedObstacle

__all__ = [
    "haf_zoh_controller_state",
    "haf_zoh_leader",
    "phi_window_order",
    "phi_window_samples",
]

#: Controller states before the ``phi`` filter's: ``y_prev``, ``s_prev``, ``q``.
_HEAD = 3


def phi_window_samples(haf: HafParameters, period: float) -> int:
    """Samples of the ``phi`` moving average at the controller's ``period``:
    ``round(phi_window / period)``, at least 1 (the states of the ``phi``
    filter; 1 with ``phi_filter="first-order"``).

    Parameters
    ----------
    haf : HafParameters
        ``phi_samples`` at ``phi_rate``.
    period : float
        Controller period [s], finite and > 0.

    Returns
    -------
    int

    Examples
    --------
    >>> phi_window_samples(HafParameters(kappa=3.0, mu=2.0, lam=0.5), 1 / 40)
    1000
    """
    period = validate.positive("period", period)
    if haf.phi_filter == "first-order":
        return 1
    return max(1, round(haf.phi_window / period))


def phi_window_order(k: int, n_phi: int) -> np.ndarray:
    """The ring's slots in time order, oldest first, as the controller finds them at
    sample ``k`` (before it writes slot ``k mod n_phi``).

    Parameters
    ----------
    k : int
        Sample number, >= 0.
    n_phi : int
        Samples of the window (:func:`phi_window_samples`).

    Returns
    -------
    ndarray of int, shape (n_phi,)
        ``window_oldest_first = ring[..., phi_window_order(k, n_phi)]``.

    Examples
    --------
    >>> phi_window_order(5, 4).tolist()   # slot 1 is overwritten at sample 5
    [1, 2, 3, 0]
    """
    return (k + np.arange(n_phi)) % n_phi


class _OwnState:
    """The states a controller returned: updated in place when handed back (module
    docstring), any other state copied first."""

    def __init__(self) -> None:
        self._returned: weakref.WeakValueDictionary = weakref.WeakValueDictionary()

    def writable(self, xc) -> np.ndarray:
        if self._returned.get(id(xc)) is xc:
            return xc
        memory = np.array(xc, dtype=float)  # keeps the engine's component-major layout
        self._returned[id(memory)] = memory
        return memory


def _phi_filter_step(memory, k, n_phi, step, newest, gain, first_order):
    """Write sample ``k``'s ``phi`` (``newest + step``) into ``memory``; return ``phi_f``."""
    if first_order:
        memory[..., _HEAD] = newest + gain * step
        return memory[..., _HEAD]
    slot = _HEAD + 1 + k % n_phi
    new = newest + step
    total = memory[..., _HEAD] - memory[..., slot] + new
    memory[..., slot] = new
    if k % n_phi == n_phi - 1:  # every N-th sample: the exact sum of the ring
        total = memory[..., _HEAD + 1 : _HEAD + 1 + n_phi].sum(axis=-1)
    memory[..., _HEAD] = total
    return total / n_phi


def _wrap(angle):
    return np.angle(np.exp(1j * angle))


def haf_zoh_leader(
    seeking: SourceSeekingParameters,
    haf: HafParameters,
    center,
    radius: float,
    *,
    rng: np.random.Generator | None = None,
    backend: str = "numpy",
    sensing: Sensing | None = None,
    drive: Drive | None = None,
) -> SampledDataSystem:
    """The 40 Hz HAF leader as a :class:`~hybrid.SampledDataSystem` (module docstring).

    Without ``sensing`` the law acts on the true circle; with it, on the
    latest detection (:mod:`models.avoidance._sensed`): ``z``, ``phi``, the
    sets and the barrier are those of the detected circle, and while nothing
    is detected ``z`` is infinite (mode 0).

    Runs batched in :func:`hybrid.simulate_ensemble` and, one vehicle, in
    :func:`hybrid.simulate` as it is (its hybrid state then carries
    the window of ``phi``: ``phi_window_samples`` components).

    Parameters
    ----------
    seeking : SourceSeekingParameters
        The extremum seeker, its period ``T``, field, limits and measurement
        noise (the noise needs ``rng``).
    haf : HafParameters
        The HAF's parameters.
    center : (float, float)
        The obstacle's centre (the true circle, and what the LiDAR sees).
    radius : float
        Its radius [m], > 0.
    rng : numpy.random.Generator or hybrid.MemberStreams, optional
        Source of the measurement noise and of the LiDAR's range noise.
    backend : {"numpy", "numba"}
        What evaluates the figure, Algorithm 1 and the mode signal at each
        sample: batched NumPy (default), or a compiled loop over the vehicles
        (needs the extra ``hybridkit[numba]``; the same arithmetic, equal to the
        NumPy path within 1e-12 relative: only libm's and NumPy's transcendental
        functions round differently). With ``sensing`` the compiled loop takes
        each vehicle's detected circle (and the analytic scan its own compiled
        backend if ``sensing.backend`` says so).
    sensing : models.sensing.Sensing, optional
        Detect the obstacle at the LiDAR's rate instead of knowing it.
    drive : models.drive.Drive, optional
        The ROSbot's drive between the commands and the unicycle (Chapter 3's
        presets); None (default) is the kinematic unicycle of Eq. 3-1.2.

    Returns
    -------
    SampledDataSystem
        Plant ``(x, y, theta)``, controller ``(y_prev, s_prev, q, phi_sum, phi_1..phi_N)``
        (``(y_prev, s_prev, q, phi_f)`` with the first-order filter)
        (and, with ``sensing``, ``obstacle_x, obstacle_y, obstacle_r`` and, with
        ``sensing.tracking``, the track's nine states; with a ``drive``, its
        velocities ``v_a, Omega_a``), input ``(v, Omega)``. Start the controller
        with :func:`haf_zoh_controller_state`.

    Examples
    --------
    >>> from hybrid import simulate_ensemble
    >>> seeking = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80,
    ...                                   alpha=1.8, R=0.1, b=0.0, V_c=0.1)
    >>> haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)
    >>> leader = haf_zoh_leader(seeking, haf, (3.0, 3.0), 0.5)
    >>> poses = np.array([[6.0, 6.0, -3 * np.pi / 4], [4.4, 4.0, -2.4]])
    >>> xc0 = haf_zoh_controller_state(poses, seeking, haf, (3.0, 3.0))
    >>> run = simulate_ensemble(leader, poses, xc0, n_samples=40)
    >>> run.controller_final[:, 2].tolist()   # q: far, and within kappa
    [0.0, 1.0]
    """
    c, radius = check_leader(seeking, center, radius, continuous=False)
    check_perimeter(haf, radius)
    check_choice("backend", backend, BACKENDS)
    if seeking.noise_std > 0 and rng is None:
        raise ValueError(
            f"noise_std is {seeking.noise_std} > 0: pass rng=numpy.random.default_rng(seed)"
        )
    first_order = haf.phi_filter == "first-order"
    n_phi = phi_window_samples(haf, seeking.T)
    names = ("y_prev", "s_prev", "q", "phi_f")
    if not first_order:
        names = ("y_prev", "s_prev", "q", "phi_sum", *(f"phi_{i}" for i in range(1, n_phi + 1)))
    n_filter = len(names) - _HEAD  # the phi filter's states
    sensed = None
    if sensing is not None:
        sensed = SensedObstacle(sensing, [[*c, radius]], rng, period=seeking.T)
        names += sensed.names
    gain = -np.expm1(-seeking.T / (haf.phi_window / 2.0))  # exact step of the first-order filter
    if sensing is None:
        mode_signal = mode_signal_function(backend, c, radius, haf)
    elif backend == "numba":
        mode_signal = compiled("models.avoidance._haf_compiled", "sensed_mode_signal_function")(haf)
    else:
        mode_signal = sensed_mode_signal
    own = _OwnState()

    def controller(xc, pose, t, k):
        J = measure(pose, t, seeking, rng)
        memory = own.writable(xc)
        center, r, detected = c, radius, True
        if sensed is not None:
            held = memory[..., _HEAD + n_filter :]
            held[...], (center, r, detected) = sensed.update(held, pose, k)
        newest = memory[..., _HEAD if first_order else _HEAD + 1 + (k - 1) % n_phi]
        step = _wrap(heading_offset(pose, center) - newest)  # phi, unwrapped against the newest
        if sensed is not None:
            step = np.where(detected, step, 0.0)  # nothing detected: phi holds
        phi_f = _phi_filter_step(memory, k, n_phi, step, newest, gain, first_order)
        point = barrier_point(pose, t, seeking, haf)
        q_prev = np.rint(memory[..., 2]).astype(int)
        if sensed is None:
            q, signal = mode_signal(pose, point, J, q_prev, phi_f)
        else:
            q, signal = mode_signal(pose, point, J, q_prev, phi_f, center, r, detected, haf)
        y = (
            0.0 * signal
            if k == 0
            else discrete_hpf_step(memory[..., 0], signal, memory[..., 1], seeking)
        )
        v, omega = saturate(*es_inputs(y, t, seeking), seeking.limits)
        memory[..., 0], memory[..., 1], memory[..., 2] = y, signal, q
        return memory, stack_states((v, omega))

    return unicycle_at_samples(controller, seeking.T, names, drive, noise=rng)


def haf_zoh_controller_state(
    poses,
    seeking: SourceSeekingParameters,
    haf: HafParameters,
    center,
    *,
    sensing: Sensing | None = None,
    drive: Drive | None = None,
):
    """Initial controller state of :func:`haf_zoh_leader`: filter at rest, ``q = 0``, the
    window of ``phi`` filled with ``phi(0)`` (of the obstacle at ``center``), with
    ``sensing`` no detection held (zeros: sample 0 scans), and with a ``drive`` the
    drive at rest.

    The first sample (``k = 0``) sets ``y(0) = 0`` and ``s_prev`` to the first
    mode signal, so ``y_prev`` and ``s_prev`` given here are placeholders.

    Parameters
    ----------
    poses : array_like, shape (..., 3)
        Initial ``(x, y, theta)`` of each vehicle.
    seeking : SourceSeekingParameters
        The parameters given to :func:`haf_zoh_leader`.
    haf : HafParameters
        Likewise.
    center : (float, float)
        The obstacle's centre.
    sensing : models.sensing.Sensing, optional
        As given to :func:`haf_zoh_leader`.
    drive : models.drive.Drive, optional
        Likewise.

    Returns
    -------
    ndarray, shape (..., 4 [+ phi_window_samples(haf, seeking.T)] [+ sensing states] [+ 2])
        (the ring and its sum with the moving average; the held detection and track;
        the drive's velocities)
    """
    poses = np.asarray(poses, dtype=float)
    phi = heading_offset(poses, np.asarray(center, dtype=float))
    n_phi = phi_window_samples(haf, seeking.T)
    zero = np.zeros(np.shape(phi))
    window = np.repeat(np.asarray(phi)[..., None], n_phi, axis=-1)
    if haf.phi_filter != "first-order":  # the ring and its exact sum
        window = np.concatenate([window.sum(axis=-1, keepdims=True), window], axis=-1)
    parts = [stack_states((zero, zero, zero)), window]
    if sensing is not None:
        parts.append(np.zeros((*np.shape(phi), len(SensedObstacle(sensing, []).names))))
    if check_drive(drive) is not None:
        parts.append(np.zeros((*np.shape(phi), len(DRIVE_NAMES))))
    return np.concatenate(parts, axis=-1)
