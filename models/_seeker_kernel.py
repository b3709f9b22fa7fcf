"""Running Chapter 3's 40 Hz seeker on its compiled kernel (:mod:`._seeker_compiled`).

What the kernel covers, the numbers it takes, its per-sample tables and the
loop over blocks of samples; :func:`models.seeker.simulate_zoh_seeker` picks
this path or the NumPy model. Imports numba only when the kernel runs.
"""

from __future__ import annotations

import inspect
import itertools
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from hybrid import EnsembleResult, MemberStreams, TerminationCause

from ._backends import compiled
from .drive import Drive
from .fields import QuadraticField
from .source_seeking import SourceSeekingParameters

__all__ = ["kernel_refusal", "run_kernel"]

#: Headings the kernel's range reduction keeps exact: ``2**20`` quarter turns.
MAX_HEADING = 2.0**20 * math.pi / 2
#: Samples per kernel call (the progress callback and the noise table follow it).
SAMPLES_PER_CALL = 400
#: Members per block: a block's states stay in the core's cache.
MEMBERS_PER_BLOCK = 512
#: Largest half-turn ``Omega_max T / 2`` for which ``sin(u)/u`` is always its series.
_SERIES_HALF_TURN = 0.0999


def kernel_refusal(
    params: SourceSeekingParameters, drive: Drive | None, plant0: np.ndarray, n_samples: int
) -> str | None:
    """Why the compiled kernel cannot run this loop, or None when it can.

    The kernel runs the quadratic field of Eq. 3-1.5, the kinematic unicycle
    or a :class:`~models.drive.Drive` without a ``command_rate``, the filter of
    either sign, and headings that stay below :data:`MAX_HEADING`.
    """
    if type(params.field) is not QuadraticField:  # a subclass may compute another value
        name = type(params.field).__name__
        return f"the kernel's field is Eq. 3-1.5's QuadraticField, not {name}"
    if params.actuator_lag is not None:
        return "the kernel has no actuator_lag (use a Drive with tau instead)"
    if drive is not None and drive.command_rate is not None:
        return f"the kernel's drive reads every sample, not at command_rate={drive.command_rate}"
    reach = float(np.max(np.abs(plant0[:, 2]), initial=0.0)) + (
        n_samples * params.T * params.limits.omega_max
    )
    if not reach < MAX_HEADING:
        return (
            f"headings could reach {reach:.3g} rad, beyond the kernel's exact range "
            f"reduction ({MAX_HEADING:.3g} rad)"
        )
    return None


def _numbers(params: SourceSeekingParameters, drive: Drive | None, exact: bool):
    """The kernel's ``gains`` and ``drive`` arrays and its ``variant`` (see ``advance``)."""
    field, limits = params.field, params.limits
    gains = np.array(
        [
            params.R,
            params.filter_pole,
            params.c,
            params.b,
            params.V_c,
            params.xi_scale,
            limits.v_min,
            limits.v_max,
            limits.omega_max,
            params.T,
            field.f_star,
            field.q_x,
            field.q_y,
            *field.source,
        ]
    )
    drive_ = Drive() if drive is None else drive
    numbers = np.array([drive_.tau, drive_.tau_omega_value, drive_.accel, drive_.angular_accel])
    lagged = drive_.tau > 0.0 or drive_.tau_omega_value > 0.0
    variant = (
        0 if drive is None else 2 if lagged else 1,
        params.noise_std > 0.0,
        limits.omega_max * 0.5 * params.T <= _SERIES_HALF_TURN,
        bool(exact),
    )
    return gains, numbers, variant


#: The compiled loop of each variant, called without numba's dispatcher (whose
#: resolution of literal arguments costs tens of milliseconds a call).
_ENTRY_POINTS: dict[tuple, object] = {}
_VARIANT = ("drive_mode", "noisy", "series_only", "exact")


def _call(advance, args: tuple, variant: tuple) -> None:
    """``advance(*args)`` for this ``variant`` (the values of :data:`_VARIANT` in ``args``)."""
    entry = _ENTRY_POINTS.get(variant)
    if entry is not None:
        entry(*args)
        return
    advance(*args)  # compiles the variant, or loads it from numba's cache, and runs it
    names = list(inspect.signature(advance.py_func).parameters)
    where = [names.index(name) for name in _VARIANT]
    for signature, result in advance.overloads.items():
        if tuple(getattr(signature[i], "literal_value", None) for i in where) == variant:
            _ENTRY_POINTS[variant] = result.entry_point


def _noise(streams, std: float, n_members: int, n: int) -> np.ndarray:
    """The measurement noise of ``n`` samples, ``(n, B)``: each member's draws, in the
    order the NumPy model makes them (one value per member and sample)."""
    if std == 0.0:
        return np.zeros((0, n_members))
    if isinstance(streams, MemberStreams):
        streams.select(np.arange(n_members))
        return np.ascontiguousarray(streams.normal(0.0, std, size=(n_members, n)).T)
    return np.array([streams.normal(0.0, std, size=n_members) for _ in range(n)])


def _ranges(n_members: int, workers: int) -> list[tuple[int, int]]:
    """Contiguous ranges of members, whole blocks each, one per thread (at most ``workers``)."""
    blocks = -(-n_members // MEMBERS_PER_BLOCK)
    bounds = np.linspace(0, blocks, min(workers, max(blocks, 1)) + 1).round().astype(int)
    edges = [min(n_members, int(b) * MEMBERS_PER_BLOCK) for b in bounds]
    return [(a, b) for a, b in itertools.pairwise(edges) if b > a] or [(0, 0)]


def run_kernel(
    params: SourceSeekingParameters,
    drive: Drive | None,
    plant0: np.ndarray,
    controller0: np.ndarray,
    n_samples: int,
    *,
    record_every: int | None,
    workers: int,
    streams,
    progress,
    exact: bool = False,
) -> EnsembleResult:
    """The loop of :func:`models.seeker.zoh_seeker` on the kernel; checked arguments.
    ``exact``: libm's cosine and sine, as the NumPy model (its bits; no SIMD)."""
    advance = compiled("models._seeker_compiled", "advance")
    dither_table = compiled("models._seeker_compiled", "dither_table")
    B = plant0.shape[0]
    state = np.zeros((7, B))
    state[:3] = plant0.T
    state[3:5] = controller0[:, :2].T
    if drive is not None:
        state[5:7] = controller0[:, 2:4].T
    inputs = np.zeros((2, B))
    every = record_every or 0
    rows = 0 if not every else n_samples // every + 1 + (n_samples % every != 0)
    history = np.zeros((rows, B, 3))
    gains, numbers, variant = _numbers(params, drive, exact)
    ranges = _ranges(B, workers)
    with ThreadPoolExecutor(len(ranges)) as pool:
        for k0 in range(0, n_samples, SAMPLES_PER_CALL):
            n = min(SAMPLES_PER_CALL, n_samples - k0)
            dither = dither_table(
                k0, n, params.T, params.omega, params.dither_t0, params.alpha,
                params.sensor == "oscillating",
            )  # fmt: skip
            shared = (*state, *inputs, k0, n, dither, _noise(streams, params.noise_std, B, n),
                      gains, numbers, *variant, history, every)  # fmt: skip
            calls = [(*shared, a, b, MEMBERS_PER_BLOCK) for a, b in ranges]
            if len(calls) == 1:
                _call(advance, calls[0], variant)
            else:
                list(pool.map(lambda args: _call(advance, args, variant), calls))
            if progress is not None:
                progress(k0 + n)
    if not np.all(np.isfinite(state)):
        raise FloatingPointError("the compiled seeker left finite numbers: a non-finite parameter?")
    if every:
        history[-1] = state[:3].T
    times = np.arange(n_samples + 1) * params.T
    kept = times[::every] if every else times[-1:]
    if every and n_samples % every:
        kept = np.append(kept, times[-1])
    controller = state[3:7] if drive is not None else state[3:5]
    return EnsembleResult(
        t=kept,
        plant=history if every else None,
        plant_final=np.ascontiguousarray(state[:3].T),
        controller_final=np.ascontiguousarray(controller.T),
        input_final=np.ascontiguousarray(inputs.T),
        end_time=np.full(B, n_samples * params.T),
        termination_cause=np.full(B, TerminationCause.T_REACHED_END_OF_TSPAN, dtype=object),
        plant_names=("x", "y", "theta"),
        controller_names=("y_prev", "J_prev", "v_a", "Omega_a")[: controller.shape[0]],
        input_names=("v", "Omega"),
    )
