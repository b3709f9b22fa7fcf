"""The lock-step ensemble engine for sampled-data systems.

All members of a batch share the sample instants ``t_k = t0 + kT``, so one
step advances every member with array operations: measure, run the
controller, hold its input and advance the plant over one period (closed form
where the system has one). A member whose state becomes NaN or infinite, or
whose ``alive`` margin is negative at a sample instant, stops there; the batch
is compacted and the others go on.

The engine and :func:`~hybrid.simulate` on
:meth:`SampledDataSystem.hybrid_system` run the same model code; with a
closed-form flow they agree to rounding (the event solver's sample instants
carry its event tolerance, ~1e-13 s).
"""

from __future__ import annotations

import itertools
import math
import multiprocessing
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from hybrid._layout import as_component_major
from hybrid._sampled import SampledDataSystem
from hybrid._streams import MemberStreams
from hybrid._termination import TerminationCause

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = ["EnsembleResult", "simulate_ensemble"]

Observer = Callable[[int, float, np.ndarray, np.ndarray, np.ndarray], None]


@dataclass(frozen=True, eq=False)
class EnsembleResult:
    """What :func:`simulate_ensemble` returns; members along axis 0 (or 1 for histories).

    Attributes
    ----------
    t : ndarray, shape (K,)
        Times of the recorded samples (every ``record_every``-th, and the last).
    plant : ndarray, shape (K, B, n_plant) or None
        Plant states at those times (``None`` with ``record_every=None``);
        a stopped member's row repeats its last state.
    plant_final, controller_final : ndarray, shape (B, n)
        States when each member stopped (or at the end).
    input_final : ndarray, shape (B, n_input)
        The input each member held last.
    end_time : ndarray, shape (B,)
        When each member stopped.
    termination_cause : ndarray of TerminationCause, shape (B,)
        ``T_REACHED_END_OF_TSPAN``, ``STATE_NOT_IN_C_UNION_D`` (``alive < 0``),
        ``STATE_IS_NAN`` or ``STATE_IS_INFINITE``.
    plant_names, controller_names, input_names : tuple of str
        The system's names of the components (``xp0``, ... where it has none).
    """

    t: np.ndarray
    plant: np.ndarray | None
    plant_final: np.ndarray
    controller_final: np.ndarray
    input_final: np.ndarray
    end_time: np.ndarray
    termination_cause: np.ndarray
    plant_names: tuple[str, ...] = ()
    controller_names: tuple[str, ...] = ()
    input_names: tuple[str, ...] = ()

    @property
    def n_members(self) -> int:
        return self.plant_final.shape[0]

    def to_dataframe(self) -> pandas.DataFrame:
        """One row per member, indexed by ``member``: ``end_time``, ``termination_cause``
        (its name), the final plant state (columns named after the plant's
        components), then ``controller.<name>`` and ``input.<name>``.

        Examples
        --------
        See :class:`~hybrid.SampledDataSystem`.
        """
        import pandas

        columns = {
            "end_time": self.end_time,
            "termination_cause": [c.name for c in self.termination_cause],
        }
        for prefix, names, values in (
            ("", self._names("plant"), self.plant_final),
            ("controller.", self._names("controller"), self.controller_final),
            ("input.", self._names("input"), self.input_final),
        ):
            columns.update({prefix + name: values[:, k] for k, name in enumerate(names)})
        frame = pandas.DataFrame(columns)
        frame.index.name = "member"
        return frame

    def history_dataframe(self) -> pandas.DataFrame:
        """The recorded plant states in long form: columns ``t``, ``member`` and the
        plant's components, one row per member and sample up to when it stopped.

        ``frame.set_index(["t", "member"]).to_xarray()`` turns it into an xarray
        Dataset with ``t`` and ``member`` as dimensions (NaN after a member stopped).
        """
        if self.plant is None:
            raise ValueError("no history was recorded; pass record_every to simulate_ensemble")
        import pandas

        n_t, n_members, n_plant = self.plant.shape
        t = np.repeat(self.t, n_members)
        member = np.tile(np.arange(n_members), n_t)
        keep = t <= np.tile(self.end_time, n_t)
        states = self.plant.reshape(-1, n_plant)[keep]
        columns = {"t": t[keep], "member": member[keep]}
        names = self._names("plant")
        columns.update({name: states[:, k] for k, name in enumerate(names)})
        return pandas.DataFrame(columns)

    def _names(self, part: str) -> tuple[str, ...]:
        """The names of the plant, controller or input components (``xp0``, ``xc0``,
        ``u0``, ... for a result built without them, as :class:`SampledDataSystem` does)."""
        given = getattr(self, f"{part}_names")
        n = getattr(self, f"{part}_final").shape[1]
        prefix = {"plant": "xp", "controller": "xc", "input": "u"}[part]
        return given or tuple(f"{prefix}{k}" for k in range(n))

    def member_history(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """``(t, plant)`` of member ``i`` up to when it stopped."""
        if self.plant is None:
            raise ValueError("no history was recorded; pass record_every to simulate_ensemble")
        keep = self.t <= self.end_time[i]
        return self.t[keep], self.plant[keep, i]


def _check(system, plant0, controller0, parameters, n_samples, record_every, workers, t0, streams):
    if not isinstance(system, SampledDataSystem):
        raise TypeError(
            f"`system` must be a SampledDataSystem (its members share the sample instants), "
            f"got {type(system).__name__}; simulate a HybridSystem, HybridAutomaton or "
            "composite with simulate(), one initial state at a time"
        )
    if isinstance(t0, bool) or not isinstance(t0, (int, float, np.integer, np.floating)):
        raise ValueError(f"`t0` must be a finite number, got {t0!r}")
    if not math.isfinite(t0):
        raise ValueError(f"`t0` must be finite, got {t0!r}")
    if streams is not None and not isinstance(streams, MemberStreams):
        raise TypeError(f"`streams` must be a MemberStreams or None, got {streams!r}")
    plant0 = np.array(plant0, dtype=float)
    controller0 = np.array(controller0, dtype=float)
    for name, value, n in (
        ("plant0", plant0, system.n_plant),
        ("controller0", controller0, system.n_controller),
    ):
        if value.ndim != 2 or value.shape[1] != n:
            raise ValueError(f"`{name}` must have shape (B, {n}), got {value.shape}")
    if plant0.shape[0] != controller0.shape[0]:
        raise ValueError(
            f"`plant0` and `controller0` must have the same number of members, "
            f"got {plant0.shape[0]} and {controller0.shape[0]}"
        )
    if system.n_parameters and parameters is None:
        raise ValueError(f"the system needs `parameters` of shape (B, {system.n_parameters})")
    if parameters is not None:
        parameters = np.array(parameters, dtype=float)
        if parameters.shape != (plant0.shape[0], system.n_parameters) or not system.n_parameters:
            raise ValueError(
                f"`parameters` must have shape ({plant0.shape[0]}, {system.n_parameters}) for a "
                f"system with n_parameters={system.n_parameters}, got {parameters.shape}"
            )
    if not np.all(np.isfinite(plant0)) or not np.all(np.isfinite(controller0)):
        raise ValueError("All initial states must be finite.")
    if not (isinstance(n_samples, (int, np.integer)) and n_samples >= 0):
        raise ValueError(f"`n_samples` must be an integer >= 0, got {n_samples!r}")
    if record_every is not None and not (isinstance(record_every, int) and record_every >= 1):
        raise ValueError(f"`record_every` must be None or an integer >= 1, got {record_every!r}")
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"`workers` must be an integer >= 1, got {workers!r}")
    if workers > 1 and isinstance(getattr(system, "noise", None), np.random.Generator):
        raise ValueError(
            f"`workers` = {workers} with a model drawing from a numpy.random.Generator: its "
            "numbers would depend on how the batch is split; build the model with a "
            "hybrid.MemberStreams as its rng and pass it as `streams`, or use workers=1"
        )
    return plant0, controller0, parameters


def _checked_update(xc, u, system, n: int, k: int):
    """The controller's update, refused when its shapes are not one row per member."""
    for name, value, m in (("a state", xc, system.n_controller), ("an input", u, system.n_input)):
        if np.shape(value) != (n, m):
            raise ValueError(
                f"the controller returned {name} of shape {np.shape(value)} at sample {k} "
                f"for {n} members; it must be ({n}, {m}), one row per member"
            )
    return xc, u


def _run_chunk(system, xp, xc, p, t0, n_samples, record_every, observe, offset, streams):
    """Advance one chunk of members; returns its histories and final states."""
    B = xp.shape[0]
    xp, xc = as_component_major(xp), as_component_major(xc)
    generic = system
    if p is not None:  # members' parameters, re-bound whenever the batch is compacted
        p = as_component_major(p)
        system = generic.bind(p)
    T, advance, measure, alive = system.period, system.advance, system.measure, system.alive
    members = np.arange(B)  # original indices of the members still running
    final_p, final_c = xp.copy(), xc.copy()
    final_u = np.zeros((B, system.n_input))
    end_time = np.full(B, t0 + n_samples * T)
    cause = np.full(B, TerminationCause.T_REACHED_END_OF_TSPAN, dtype=object)
    times, history = [], []
    last = xp.copy()  # the plant state of every member, kept for the history

    def stop(mask, k_time, why):
        idx = members[mask]
        final_p[idx], final_c[idx], end_time[idx], cause[idx] = xp[mask], xc[mask], k_time, why
        final_u[idx] = u[mask]

    u = np.zeros((B, system.n_input))
    for k in range(n_samples + 1):
        t = t0 + k * T
        if record_every is not None and (k % record_every == 0 or k == n_samples):
            last[members] = xp
            times.append(t)
            history.append(last.copy())
        if observe is not None:
            observe(k, t, xp, xc, members + offset)
        # one sum is finite iff every entry is (or it overflowed: then check each)
        finite = True if math.isfinite(xp.sum()) else np.isfinite(xp).all(axis=1)
        ok = finite if alive is None else finite & (alive(xp, t) >= 0)
        if ok is not True and not np.all(ok):
            finite = np.broadcast_to(finite, ok.shape)
            nan = np.isnan(xp).any(axis=1)
            stop(~finite & nan, t, TerminationCause.STATE_IS_NAN)
            stop(~finite & ~nan, t, TerminationCause.STATE_IS_INFINITE)
            stop(finite & ~ok, t, TerminationCause.STATE_NOT_IN_C_UNION_D)
            members, xp, xc, u = members[ok], xp[ok], xc[ok], u[ok]
            if members.size == 0:
                break
            if p is not None:
                p = p[ok]
                system = generic.bind(p)
                advance, measure, alive = system.advance, system.measure, system.alive
        if k == n_samples:
            break
        if streams is not None:
            streams.select(members + offset)
        xc, u = system.controller(xc, measure(xp, t), t, k)
        if k == 0:
            xc, u = _checked_update(xc, u, system, members.size, k)
        xp = advance(xp, u, t, T)
    final_p[members], final_c[members], final_u[members] = xp, xc, u
    if record_every is not None:  # a chunk whose members all stopped early: hold them
        for later in range(k + 1, n_samples + 1):
            if later % record_every == 0 or later == n_samples:
                times.append(t0 + later * T)
                history.append(last.copy())
    plant = np.array(history) if record_every is not None else None
    return np.array(times), plant, final_p, final_c, final_u, end_time, cause


_JOB: tuple | None = None  # what forked workers run, set just before the fork


def _run_part(chunk: tuple[int, int], job: tuple | None = None):
    system, plant0, controller0, parameters, t0, n_samples, record_every, observe, streams = (
        job or _JOB
    )
    a, b = chunk
    p = None if parameters is None else parameters[a:b]
    return _run_chunk(
        system, plant0[a:b], controller0[a:b], p, t0, n_samples, record_every, observe, a,
        streams,
    )  # fmt: skip


def _run_chunks(job: tuple, chunks: list[tuple[int, int]]) -> list:
    """Run the chunks: in this process, in forked processes, or in threads."""
    global _JOB
    if len(chunks) <= 1:
        return [_run_part(c, job) for c in chunks]
    observe = job[7]
    if observe is None and "fork" in multiprocessing.get_all_start_methods():
        _JOB = job
        try:
            with multiprocessing.get_context("fork").Pool(len(chunks)) as pool:
                return pool.map(_run_part, chunks)
        finally:
            _JOB = None
    with ThreadPoolExecutor(max_workers=len(chunks)) as pool:
        return list(pool.map(lambda c: _run_part(c, job), chunks))


def simulate_ensemble(
    system: SampledDataSystem,
    plant0: np.ndarray,
    controller0: np.ndarray,
    *,
    n_samples: int,
    t0: float = 0.0,
    record_every: int | None = 1,
    observe: Observer | None = None,
    workers: int = 1,
    parameters: np.ndarray | None = None,
    streams: MemberStreams | None = None,
) -> EnsembleResult:
    """Simulate ``B`` members of a sampled-data system in lock-step for ``n_samples`` periods.

    Parameters
    ----------
    system
        The :class:`~hybrid.SampledDataSystem`.
    plant0, controller0
        Initial states, shapes ``(B, n_plant)`` and ``(B, n_controller)``.
    n_samples
        Number of controller periods; the run covers ``[t0, t0 + n_samples T]``.
    t0
        Time of sample 0.
    record_every
        Keep the plant state every this many samples (and the last); ``None``
        keeps only the final states (for large batches: 10,000 members over
        12,000 samples would be 2.9 GB of history).
    observe
        Optional ``observe(k, t, xp, xc, members)``, called at every sample
        instant before the controller runs, with the states of the running
        members and their indices in the batch: a hook for running metrics.
    parameters
        One parameter vector per member, shape ``(B, n_parameters)``, for a
        system with ``n_parameters > 0`` (a sweep over gains, say).
    workers
        Processes, each advancing a contiguous chunk of the batch (forked, so
        the system's closures need no pickling; where ``fork`` is not
        available, and whenever ``observe`` is given, threads are used
        instead, which scale poorly because most array calls are short).
        Results do not depend on it (random draws included, when they come from
        ``streams``).
    streams
        The :class:`~hybrid.MemberStreams` the model draws its noise from (pass the
        same object to the model as its generator): the engine selects the running
        members before each controller update, so each member's numbers depend only
        on the seed and its index in the batch.

    Returns
    -------
    EnsembleResult

    Examples
    --------
    See :class:`~hybrid.SampledDataSystem`.
    """
    plant0, controller0, parameters = _check(
        system, plant0, controller0, parameters, n_samples, record_every, workers, t0, streams
    )
    t0 = float(t0)
    B = plant0.shape[0]
    bounds = np.linspace(0, B, min(workers, max(B, 1)) + 1).astype(int)
    chunks = [(a, b) for a, b in itertools.pairwise(bounds) if b > a]

    job = (system, plant0, controller0, parameters, t0, n_samples, record_every, observe, streams)
    parts = _run_chunks(job, chunks)
    names = system.state_names
    a, b = system.n_plant, system.n_plant + system.n_controller
    labels = {
        "plant_names": names[:a],
        "controller_names": names[a:b],
        "input_names": names[b : b + system.n_input],
    }
    if not parts:
        empty = np.zeros((0, system.n_plant))
        return EnsembleResult(
            np.zeros(0),
            None,
            empty,
            np.zeros((0, system.n_controller)),
            np.zeros((0, system.n_input)),
            np.zeros(0),
            np.zeros(0, object),
            **labels,
        )
    times = parts[0][0]
    plant = None if record_every is None else np.concatenate([p[1] for p in parts], axis=1)
    return EnsembleResult(
        t=times,
        plant=plant,
        plant_final=np.concatenate([p[2] for p in parts]),
        controller_final=np.concatenate([p[3] for p in parts]),
        input_final=np.concatenate([p[4] for p in parts]),
        end_time=np.concatenate([p[5] for p in parts]),
        termination_cause=np.concatenate([p[6] for p in parts]),
        **labels,
    )
