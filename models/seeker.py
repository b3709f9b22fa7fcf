"""The source-seeking closed loops of Chapter 3 as hybrid systems, from one parameter object.

* :func:`zoh_seeker`: the 40 Hz implementation of Section 3-2 (Fig. 3-4): at
  each sample ``t_k = kT`` the virtual sensor measures ``J(k)``, the discrete
  high-pass filter of Eq. 3-2.1 gives ``y(k)``, the controller computes
  ``(v, Omega)`` (Eq. 3-1.4 or 3-1.8), saturated to the ROSbot's limits, and
  the unicycle (Eq. 3-1.2) moves along the exact arc under the held inputs.
  Optionally the sensor is sampled at its own faster rate (100 Hz in the
  thesis's ROS graph, Fig. 3-5) and the controller uses the latest sample,
  and a :class:`~models.drive.Drive` (lag, acceleration limits, command rate)
  stands between the commands and the unicycle.
* :func:`continuous_seeker`: the continuous scheme of Fig. 3-2, state
  ``(x, y, theta, eta)`` with the high-pass filter in state form.

Both run in :func:`hybrid.simulate`; the ZOH loop also in
:func:`hybrid.simulate_ensemble`, for batches of initial poses, and through
:func:`simulate_zoh_seeker` on the compiled kernel of the whole sampled loop
(the ``numba`` extra), tested sample by sample against the model here.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from hybrid import (
    CompositeHybridSystem,
    EnsembleResult,
    Everywhere,
    HybridSubsystem,
    HybridSystem,
    MemberStreams,
    Nowhere,
    SampledDataSystem,
    interconnect,
    saturation,
    simulate_ensemble,
    validate,
)
from hybrid.batch import component_last, stack_states
from models._backends import resolve_backend
from models._seeker_kernel import kernel_refusal, run_kernel
from models.drive import Drive, drive_interval
from models.source_seeking import (
    SourceSeekingParameters,
    closed_loop_state_labels,
    continuous_closed_loop_rhs,
    continuous_drive,
    discrete_hpf_step,
    es_inputs,
    filter_pole,
    initial_filter_state,
    measure,
)
from models.unicycle import saturate, unicycle_arc, unicycle_rates

__all__ = [
    "FIG_3_2_CONNECTIONS",
    "VARIABLE_PARAMETERS",
    "compose_fig_3_2",
    "composed_continuous_seeker",
    "continuous_seeker",
    "high_pass_subsystem",
    "seeker_backend",
    "simulate_zoh_seeker",
    "zoh_controller_names",
    "zoh_controller_state",
    "zoh_seeker",
]

#: The signals of Fig. 3-2 between the blocks ``unicycle``, ``sensor``, ``hpf``,
#: ``controller`` and ``saturation`` (destination first, as ``interconnect`` takes them).
FIG_3_2_CONNECTIONS = {
    "sensor.pose": "unicycle.pose",
    "hpf.J": "sensor.J",
    "controller.xi": "hpf.xi",
    "saturation.u_raw": "controller.u_raw",
    "unicycle.u": "saturation.u",
}

#: Controller state of the ZOH loop: filter output y(k-1) and measurement J(k-1).
ZOH_CONTROLLER_NAMES = ("y_prev", "J_prev")
_DRIVE_PARAMETERS = ("tau", "accel", "angular_accel")
#: Numbers ``zoh_seeker(..., vary=...)`` can take per member.
VARIABLE_PARAMETERS = (
    "omega",
    "h",
    "c",
    "alpha",
    "R",
    "b",
    "V_c",
    "dither_t0",
    "xi_scale",
    "filter_period",
    *_DRIVE_PARAMETERS,
)


def zoh_seeker(
    params: SourceSeekingParameters,
    *,
    sensor_rate: float | None = None,
    drive: Drive | None = None,
    vary: Sequence[str] = (),
    rng: np.random.Generator | None = None,
) -> SampledDataSystem:
    """The 40 Hz ZOH source seeker of Section 3-2 as a :class:`~hybrid.SampledDataSystem`.

    Parameters
    ----------
    params
        Tuning, sample period ``params.T``, field and limits.
    sensor_rate
        Rate [Hz] of the virtual sensor and position tracker (``None``: measured
        at the controller's instants). With a rate ``f`` (100 Hz in Fig. 3-5),
        the controller at ``t_k`` uses the measurement of the latest sensor
        instant ``s = floor(t_k f) / f``, taken at the pose on the unicycle's
        arc at ``s``; the controller then also keeps the held input.
    drive
        The ROSbot's drive between the commands and the vehicle
        (:class:`models.drive.Drive`; None, the default, is Eq. 3-1.2's
        kinematic model). The drive starts at rest; over each interval the
        vehicle moves along the arc of the drive's mean velocities. With a
        ``drive.command_rate`` the drive reads the latest saturated command at
        its own instants, each rounded up to the next controller sample.
    vary
        Names of numbers that differ between members, taken from the
        per-member parameters of :func:`~hybrid.simulate_ensemble`
        (``parameters=``, one column per name, in this order): any of
        :data:`VARIABLE_PARAMETERS`, i.e. the numbers of
        :class:`~models.source_seeking.SourceSeekingParameters` and the
        drive's ``tau`` (both velocities), ``accel`` and ``angular_accel``
        (which need a ``drive``). ``params`` gives every other value. A whole
        parameter study then runs as one batch.
    rng
        Generator of the measurement noise (needed when ``params.noise_std > 0``).

    Returns
    -------
    SampledDataSystem
        Plant ``(x, y, theta)``, controller ``(y_prev, J_prev)`` (and the held
        input ``(v, Omega)`` with a ``sensor_rate``, the drive's velocities
        ``(v_a, Omega_a)`` with a ``drive``, its latched command
        ``(v_cmd, Omega_cmd)`` with a ``command_rate``), input ``(v, Omega)``.
        Start the controller with :func:`zoh_controller_state`.

    Examples
    --------
    >>> from hybrid import simulate_ensemble
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.0, V_c=0.1)
    >>> poses = np.array([[3.0, 3.0, -2.36], [3.0, -3.0, 2.36]])
    >>> loop = zoh_seeker(p)
    >>> run = simulate_ensemble(loop, poses, zoh_controller_state(poses, p), n_samples=400)
    >>> bool(np.all(np.hypot(*run.plant_final[:, :2].T) < np.hypot(3, 3)))
    True

    Two cut-offs in one batch:

    >>> loop = zoh_seeker(p, vary=("h",))
    >>> run = simulate_ensemble(loop, poses, zoh_controller_state(poses, p), n_samples=400,
    ...                         parameters=np.array([[1.0], [5.0]]))
    >>> run.plant_final.shape
    (2, 3)
    """
    if params.noise_std > 0 and rng is None:
        raise ValueError(
            f"noise_std is {params.noise_std} > 0: pass rng=numpy.random.default_rng(seed)"
        )
    if sensor_rate is not None and not sensor_rate > 0:
        raise ValueError(f"`sensor_rate` must be > 0 Hz, got {sensor_rate!r}")
    if drive is not None and not isinstance(drive, Drive):
        raise TypeError(f"`drive` must be a Drive or None, got {type(drive).__name__}")
    vary = tuple(vary)
    unknown = [name for name in vary if name not in VARIABLE_PARAMETERS]
    if unknown or len(set(vary)) != len(vary):
        raise ValueError(
            f"`vary` must name distinct entries of {VARIABLE_PARAMETERS}, got {vary!r}"
        )
    drive_names = [name for name in vary if name in _DRIVE_PARAMETERS]
    if drive_names and drive is None:
        raise ValueError(f"vary names drive parameters {drive_names} but drive is None")
    limits, T = params.limits, params.T
    names = zoh_controller_names(sensor_rate=sensor_rate, drive=drive)
    slot = {name: i for i, name in enumerate(names)}
    rate = None if drive is None else drive.command_rate

    def sense(xc, pose, t, k, prm):
        """J at the controller's instant, or at the latest sensor instant before it."""
        if sensor_rate is None or k == 0:
            return measure(pose, t, prm, rng)
        s = math.floor(k * T * sensor_rate + 1e-9) / sensor_rate
        # run the arc under the held input back from t to s (exact for dt < 0 too)
        earlier = unicycle_arc(pose, xc[..., slot["v"]], xc[..., slot["Omega"]], s - t)
        return measure(earlier, s, prm, rng)

    def drive_reads(k):
        """Whether a drive instant falls in ``((k-1)T, kT]``."""
        return k == 0 or math.floor(k * T * rate + 1e-9) != math.floor((k - 1) * T * rate + 1e-9)

    def controller(xc, pose, t, k, *p):
        prm = _MemberParameters(params, vary, p[0]) if vary else params
        J = sense(xc, pose, t, k, prm)
        # the new controller state and input, written in place (component-major)
        memory = np.empty((len(names), *np.shape(J)))
        y, memory[1] = memory[0, ...], J  # [0, ...]: a view, 0-d for one member
        if k == 0:
            y[...] = 0.0
        else:
            discrete_hpf_step(xc[..., 0], J, xc[..., 1], prm, out=y)
        u = np.empty((2, *np.shape(J)))
        saturate(*es_inputs(y, t, prm), limits, out=(u[0, ...], u[1, ...]))
        if drive is not None:
            if rate is not None:
                i = slot["v_cmd"]
                if not drive_reads(k):
                    u[0, ...], u[1, ...] = xc[..., i], xc[..., i + 1]
                memory[i : i + 2] = u
            i = slot["v_a"]
            overrides = {name: getattr(prm, name) for name in drive_names}
            ends, means = drive_interval(
                xc[..., i], xc[..., i + 1], u[0, ...], u[1, ...], drive, T, **overrides
            )
            memory[i], memory[i + 1] = ends
            u[0, ...], u[1, ...] = means
        if sensor_rate is not None:
            memory[slot["v"] : slot["v"] + 2] = u
        return component_last(memory), component_last(u)

    return SampledDataSystem(
        plant_flow=lambda pose, u, t, *p: unicycle_rates(pose, u[..., 0], u[..., 1]),
        plant_solution=lambda pose, u, t, dt, *p: unicycle_arc(pose, u[..., 0], u[..., 1], dt),
        controller=controller,
        period=T,
        n_plant=3,
        n_controller=len(names),
        n_input=2,
        n_parameters=len(vary),
        plant_names=("x", "y", "theta"),
        controller_names=names,
        input_names=("v", "Omega"),
        noise=rng,
    )


def seeker_backend(
    params: SourceSeekingParameters,
    *,
    drive: Drive | None = None,
    plant0: np.ndarray | None = None,
    n_samples: int = 0,
    backend: str = "auto",
) -> str:
    """The backend :func:`simulate_zoh_seeker` runs these arguments on.

    Parameters
    ----------
    params, drive, plant0, n_samples
        As in :func:`simulate_zoh_seeker` (``plant0`` None: headings of at most pi
        at the start).
    backend : {"auto", "numpy", "numba"}
        ``"auto"`` is ``"numba"`` when numba is installed and the compiled
        kernel covers the loop (the quadratic field, no ``actuator_lag``, a
        drive without ``command_rate``), else ``"numpy"``.

    Returns
    -------
    str
        ``"numpy"`` or ``"numba"``.

    Raises
    ------
    ValueError
        For an unknown backend, or ``"numba"`` on a loop the kernel does not cover
        (the message says why).

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.0, V_c=0.1)
    >>> seeker_backend(p, backend="numpy")
    'numpy'
    """
    chosen = resolve_backend(backend)
    if chosen == "numpy":
        return chosen
    poses = np.full((1, 3), np.pi) if plant0 is None else np.asarray(plant0, dtype=float)
    refusal = kernel_refusal(params, drive, poses.reshape(-1, 3), n_samples)
    if refusal is None:
        return chosen
    if backend == "numba":
        raise ValueError(f"backend='numba' cannot run this loop: {refusal}")
    return "numpy"


def simulate_zoh_seeker(
    params: SourceSeekingParameters,
    plant0: np.ndarray,
    controller0: np.ndarray,
    *,
    n_samples: int,
    drive: Drive | None = None,
    backend: str = "auto",
    record_every: int | None = 1,
    workers: int = 1,
    streams=None,
    progress: Callable[[int], None] | None = None,
) -> EnsembleResult:
    """Members of :func:`zoh_seeker`'s loop in lock-step, on NumPy or the compiled kernel.

    ``backend="numpy"`` is :func:`hybrid.simulate_ensemble` on
    :func:`zoh_seeker`; ``"numba"`` runs the whole sampled loop of Section 3-2
    (sensor, Eq. 3-2.1's filter, Eq. 3-1.4/3-1.8, saturation, drive, the arc
    of Eq. 3-1.2) compiled, all samples of a block in one call, the members
    across SIMD lanes and blocks of them on ``workers`` threads. The two agree
    to rounding (1e-12 over the loop's first, non-chaotic seconds; tested
    sample by sample).

    Parameters
    ----------
    params
        Tuning, period, field, limits and noise (as :func:`zoh_seeker`).
    plant0, controller0
        Initial poses ``(B, 3)`` and controller states (:func:`zoh_controller_state`).
    n_samples
        Controller periods, from ``t = 0``.
    drive
        The ROSbot's drive, or None for Eq. 3-1.2's kinematic unicycle.
    backend
        ``"auto"`` (default; :func:`seeker_backend`), ``"numpy"`` or ``"numba"``.
    record_every
        Keep the poses every this many samples (and the last); None: none.
    workers
        Processes (NumPy) or threads (numba) sharing the members.
    streams
        The measurement noise's generator (a :class:`~hybrid.MemberStreams`, whose
        draws do not depend on the backend), needed when ``params.noise_std > 0``.
    progress
        Called with the number of samples completed (every sample on NumPy,
        every few hundred on numba).

    Returns
    -------
    EnsembleResult
        As :func:`hybrid.simulate_ensemble` returns it; members never stop early
        (the saturated loop stays finite from finite states).

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.0, V_c=0.1)
    >>> poses = np.array([[3.0, 3.0, -2.36], [3.0, -3.0, 2.36]])
    >>> run = simulate_zoh_seeker(p, poses, zoh_controller_state(poses, p), n_samples=400,
    ...                           backend="numpy", record_every=None)
    >>> bool(np.all(np.hypot(*run.plant_final[:, :2].T) < np.hypot(3, 3)))
    True
    """
    loop = zoh_seeker(params, drive=drive, rng=streams)  # checks params, drive and noise
    validate.count("n_samples", n_samples, minimum=0)
    validate.count("workers", workers)
    # the engine's own checks of the states' shapes and values, and of record_every
    simulate_ensemble(loop, plant0, controller0, n_samples=0, record_every=record_every)
    chosen = seeker_backend(
        params, drive=drive, plant0=plant0, n_samples=n_samples, backend=backend
    )
    if chosen == "numpy":

        def observe(k, t, xp, xc, members):
            if k:
                progress(k)

        return simulate_ensemble(
            loop,
            plant0,
            controller0,
            n_samples=n_samples,
            record_every=record_every,
            workers=workers,
            streams=streams if isinstance(streams, MemberStreams) else None,
            observe=None if progress is None else observe,
        )
    plant0 = np.array(plant0, dtype=float)
    controller0 = np.array(controller0, dtype=float)
    return run_kernel(
        params,
        drive,
        plant0,
        controller0,
        n_samples,
        record_every=record_every,
        workers=workers,
        streams=streams,
        progress=progress,
    )


class _MemberParameters:
    """``params`` with the numbers named in ``names`` replaced by columns of ``p``."""

    def __init__(self, params: SourceSeekingParameters, names: tuple[str, ...], p) -> None:
        self._params = params
        for i, name in enumerate(names):
            setattr(self, name, p[..., i])

    def __getattr__(self, name: str):
        return getattr(self._params, name)

    @property
    def filter_pole(self):
        return filter_pole(self)


def zoh_controller_names(
    *, sensor_rate: float | None = None, drive: Drive | None = None
) -> tuple[str, ...]:
    """Names of the ZOH controller's state for these options (see :func:`zoh_seeker`).

    Parameters
    ----------
    sensor_rate : float or None
        As in :func:`zoh_seeker`: with a rate, the held input ``(v, Omega)`` follows.
    drive : Drive or None
        As in :func:`zoh_seeker`: with a drive, its velocities ``(v_a, Omega_a)``
        follow, and with its ``command_rate`` the latched command ``(v_cmd, Omega_cmd)``.

    Returns
    -------
    tuple of str

    Examples
    --------
    >>> zoh_controller_names(drive=Drive(tau=0.1))
    ('y_prev', 'J_prev', 'v_a', 'Omega_a')
    """
    names = ZOH_CONTROLLER_NAMES
    if sensor_rate is not None:
        names += ("v", "Omega")
    if drive is not None:
        names += ("v_a", "Omega_a")
        if drive.command_rate is not None:
            names += ("v_cmd", "Omega_cmd")
    return names


def zoh_controller_state(
    poses: np.ndarray,
    params: SourceSeekingParameters,
    *,
    sensor_rate: float | None = None,
    drive: Drive | None = None,
) -> np.ndarray:
    """Initial controller state for each pose: ``(y(-1), J(-1)) = (0, J(0))``, then zeros
    for the held input, the drive's velocities (at rest) and its latched command,
    as :func:`zoh_controller_names` lists them.

    With ``J(-1) := J(0)`` the first filter output is ``y(0) = 0`` (the
    filter starts at rest, as in the benchmarks' reference implementations; the
    thesis does not state an initialisation).

    Parameters
    ----------
    poses : ndarray, shape (..., 3)
        Initial ``(x, y, theta)`` of each vehicle (one row per ensemble member).
    params : SourceSeekingParameters
        The parameters given to :func:`zoh_seeker`; ``J(0)`` is measured
        without noise.
    sensor_rate, drive
        As in :func:`zoh_seeker`. Default None.

    Returns
    -------
    ndarray, shape (..., len(zoh_controller_names(...)))
    """
    J0 = initial_filter_state(poses, params)
    zero = np.zeros_like(J0)
    n = len(zoh_controller_names(sensor_rate=sensor_rate, drive=drive))
    return stack_states((zero, J0) + (zero,) * (n - 2))


def continuous_seeker(params: SourceSeekingParameters, drive: Drive | None = None) -> HybridSystem:
    """The continuous closed loop of Fig. 3-2 (pure flow: ``C`` everywhere, ``D`` empty).

    State ``(x, y, theta, eta)`` (with an actuator lag or a drive ``(x, y,
    theta, v_a, Omega_a, eta)``, the velocities starting at rest as in the
    sampled loop); start the filter with
    :func:`models.source_seeking.initial_filter_state` so that ``xi(0) = 0``.

    Parameters
    ----------
    params : SourceSeekingParameters
        Tuning, field and limits; ``params.noise_std`` must be 0 (the flow map
        is :func:`models.source_seeking.continuous_closed_loop_rhs`).
    drive : Drive or None
        The ROSbot drive between commands and vehicle, in continuous time
        (:func:`models.drive.drive_rates`); default None, Eq. 3-1.2.

    Returns
    -------
    HybridSystem

    Raises
    ------
    ValueError
        For a drive the continuous loop cannot run
        (:func:`models.source_seeking.continuous_drive`).
    """
    drive = continuous_drive(params, drive)
    return HybridSystem(
        flow_map=lambda z, t: continuous_closed_loop_rhs(t, z, params, drive),
        jump_map=lambda z: z,
        flow_set=Everywhere(),
        jump_set=Nowhere(),
        state_names=closed_loop_state_labels(params, drive),
    )


def composed_continuous_seeker(params: SourceSeekingParameters) -> CompositeHybridSystem:
    """The continuous loop of Fig. 3-2 composed block by block, as the figure draws it.

    ``unicycle`` (Eq. 3-1.2, output the pose) -> ``sensor`` (Eq. 3-1.3 or
    3-1.6, output ``J``) -> ``hpf`` (``s/(s+h)``: state ``eta``, output
    ``xi = J - eta``) -> ``controller`` (Eq. 3-1.4 or 3-1.8, output the
    commanded ``(v, Omega)``) -> ``saturation`` (the ROSbot's limits) -> back
    to the unicycle. The same trajectories as :func:`continuous_seeker`, whose
    single flow map fuses these blocks.

    Parameters
    ----------
    params : SourceSeekingParameters
        Tuning, field and limits; the ``sensor`` block measures without noise,
        so ``params.noise_std`` must be 0.

    Returns
    -------
    CompositeHybridSystem
        The blocks interconnected by :data:`FIG_3_2_CONNECTIONS`.

    Examples
    --------
    >>> p = SourceSeekingParameters(sensor="oscillating", omega=20, h=1, c=80, alpha=1.8,
    ...                             R=0.1, b=0.0, V_c=0.1)
    >>> loop = composed_continuous_seeker(p)
    >>> [s.name for s in loop.subsystems]
    ['unicycle', 'sensor', 'hpf', 'controller', 'saturation']
    """
    # a composite's signals are 1-D arrays: one vehicle, so its numbers are taken as floats
    return compose_fig_3_2(
        lambda x, u: unicycle_rates(x, u.item(0), u.item(1)),
        lambda x, u, t: np.array([measure(u, t, params)]),
        lambda x, u, t: np.array(es_inputs(u.item(0), t, params)),
        params,
    )


def compose_fig_3_2(
    unicycle_flow: Callable[[np.ndarray, np.ndarray], Any],
    sensor_map: Callable[[np.ndarray, np.ndarray, float], Any],
    controller_map: Callable[[np.ndarray, np.ndarray, float], Any],
    params: SourceSeekingParameters,
) -> CompositeHybridSystem:
    """The five blocks of Fig. 3-2, with the given maps, interconnected by
    :data:`FIG_3_2_CONNECTIONS`: the blocks' names and signals are fixed here,
    what they compute is the caller's.

    Parameters
    ----------
    unicycle_flow
        ``(x, u) -> x'`` of the unicycle, state ``(x, y, theta)``, input ``(v, Omega)``.
    sensor_map
        ``(x, u, t) -> [J]``: the measurement from the pose ``u``.
    controller_map
        ``(x, u, t) -> [v, Omega]``: the commands from the filtered ``u = [xi]``.
    params
        Gives the filter's cut-off ``h`` and the saturation's limits.

    Returns
    -------
    CompositeHybridSystem
    """
    limits = params.limits
    blocks = [
        HybridSubsystem(
            unicycle_flow,
            name="unicycle",
            states=("x", "y", "theta"),
            inputs={"u": 2},
            outputs={"pose": 3},
        ),
        HybridSubsystem(
            name="sensor", inputs={"pose": 3}, outputs="J", feedthrough=True, output_map=sensor_map
        ),
        high_pass_subsystem(params.h),
        HybridSubsystem(
            name="controller",
            inputs="xi",
            outputs={"u_raw": 2},
            feedthrough=True,
            output_map=controller_map,
        ),
        saturation(
            ([limits.v_min, -limits.omega_max], [limits.v_max, limits.omega_max]),
            2,
            input="u_raw",
            output="u",
        ),
    ]
    return interconnect(blocks, FIG_3_2_CONNECTIONS)


def high_pass_subsystem(h: float) -> HybridSubsystem:
    """The high-pass filter ``s/(s+h)`` of Fig. 3-2 as a block: state ``eta``, input
    ``J``, output ``xi = J - eta``, ``eta' = h xi``."""
    gain = np.array([h])  # array times array: NumPy's cheaper path than float times array
    return HybridSubsystem(
        lambda x, u: (u - x) * gain,
        name="hpf",
        states=("eta",),
        inputs="J",
        outputs="xi",
        feedthrough=True,
        output_map=lambda x, u: u - x,
    )
