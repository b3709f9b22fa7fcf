"""Event-driven simulation of hybrid systems with the HyEQ Toolbox's semantics.

The restart protocol
--------------------
This is the one place it is written down; ``tests/hybrid/test_restart.py``
has a case for each rule.

R1 *Classification.* A point that starts a flow (the initial point or the
   value of a jump) is in C when C's margin is ``>= -boundary_tol`` (plain
   membership for sets without a margin), so a jump value a rounding error
   outside C (a ball at height -2e-16) still flows. Membership of D is exact.
   A point where a flow stopped is classified by what stopped it: a flow that
   left C ended outside C; a flow that entered D ended in D.
R2 *Decision.* Jump priority: a point in D jumps, else a point in C flows.
   Flow priority: a point in C flows, else a point in D jumps. Otherwise the
   solution ends with ``STATE_NOT_IN_C_UNION_D``.
R3 *Jumps* add two samples at the same ``t`` (before, at ``j``; after, at
   ``j + 1``). The value is classified by R1 at once, so an immediate second
   jump is never missed.
R4 *Flows* watch only the stop conditions whose start is off the stop side:
   leaving C, and, under jump priority, entering D (the start is not in D by
   R2). So the restart instant never re-triggers a jump. A flow that starts
   outside C, within ``boundary_tol``, leaves C when the margin drops below
   its value at the start: at once if it moves outward, else at the crossing.
R5 *Location.* A stop found at the end of a solver step is located inside the
   step by :func:`hybrid._locate.locate` to ``event_tol`` in time, and the state
   returned is on the stop side of the guard. Two crossings inside one step
   are not seen; ``max_step`` bounds the step.
R6 *Zeno.* More than ``zeno.max_jumps`` consecutive jumps each preceded by a
   flow shorter than ``zeno.min_flow`` (relative to ``max(1, |t|)``) end the
   solution with ``ZENO_SUSPECTED``.
R7 *Horizons.* The arc is the solution restricted to ``t_span x j_span``: it
   flows until ``t_end`` and jumps while ``j < j_end`` (jumps at ``t_end``
   included); a jump due at ``j_end`` ends it with ``J_REACHED_END_OF_JSPAN``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import OdeSolver
from scipy.integrate._ivp.ivp import METHODS
from scipy.integrate._ivp.rk import RkDenseOutput

from hybrid._arc import FlowPiece, HybridArc
from hybrid._layout import as_index
from hybrid._locate import Guard, locate
from hybrid._signature import as_ode_rhs
from hybrid._system import HybridSystem
from hybrid._termination import TerminationCause

__all__ = ["ZenoGuard", "simulate"]


@dataclass(frozen=True)
class ZenoGuard:
    """When to suspect Zeno behaviour (rule R6 of the restart protocol).

    Parameters
    ----------
    max_jumps
        Consecutive jumps without time advancing that are tolerated.
    min_flow
        A flow shorter than ``min_flow * max(1, |t|)`` does not advance time.
    """

    max_jumps: int = 100
    min_flow: float = 1e-12

    def __post_init__(self) -> None:
        if not (isinstance(self.max_jumps, int) and self.max_jumps >= 1):
            raise ValueError(f"`max_jumps` must be an integer >= 1, got {self.max_jumps!r}")
        if not self.min_flow >= 0:
            raise ValueError(f"`min_flow` must be >= 0, got {self.min_flow!r}")


# -- flow steppers -------------------------------------------------------------
class _Held:
    """A flow's state split into the continuous components ``y = x[index]``, which the
    solver integrates, and the discrete ones, held at their values in ``x``."""

    __slots__ = ("index", "x")

    def __init__(self, index: slice | np.ndarray, x: np.ndarray) -> None:
        self.index, self.x = index, x

    def state(self, y: np.ndarray) -> np.ndarray:
        """The full state with continuous part ``y``."""
        x = self.x.copy()
        x[self.index] = y
        return x


class _ODEStepper:
    """One flow interval, its continuous components integrated by a scipy ``OdeSolver``.

    ``rate(t, y)`` is the flow map of the continuous components; ``held`` puts
    them back into the state (``None`` when every component is continuous).
    """

    def __init__(self, rate, held, t, x, t_end, method, rtol, atol, max_step, first_step):
        kwargs = {"rtol": rtol, "atol": atol, "max_step": max_step}
        if first_step is not None:
            kwargs["first_step"] = min(first_step, t_end - t)
        self.held = held
        y0 = x if held is None else x[held.index]
        self.solver = method(rate, t, y0, t_end, **kwargs)
        self._x = (t, x)  # the full state, built once per step

    @property
    def t(self) -> float:
        return self.solver.t

    @property
    def x(self) -> np.ndarray:
        if self.held is None:
            return self.solver.y
        t, x = self._x
        if t != self.solver.t:
            x = self.held.state(self.solver.y)
            self._x = (self.solver.t, x)
        return x

    @property
    def step_size(self) -> float | None:
        return self.solver.step_size

    def step(self) -> str | None:
        """Advance one step; return the solver's message on failure."""
        message = self.solver.step()
        return message if self.solver.status == "failed" else None

    def interpolant(self) -> Callable[[float], np.ndarray]:
        dense = self.solver.dense_output()
        if isinstance(dense, RkDenseOutput) and dense.Q.ndim == 2:
            dense = _ScalarRkInterpolant(dense)
        held = self.held
        return dense if held is None else (lambda t: held.state(dense(t)))


class _ScalarRkInterpolant:
    """scipy's ``RkDenseOutput`` evaluated at one time without its array set-up.

    ``x(t) = y_old + h Q [s, s^2, ..., s^k]`` with ``s = (t - t_old) / h``: the
    same polynomial, several times faster for the scalar times event location
    asks for (it is called a few times per jump).
    """

    __slots__ = ("h", "powers", "q", "t_old", "y_old")

    def __init__(self, dense: RkDenseOutput) -> None:
        self.t_old, self.h, self.y_old = dense.t_old, dense.h, dense.y_old
        self.q = dense.Q
        self.powers = np.empty(dense.Q.shape[1])

    def __call__(self, t: float) -> np.ndarray:
        s = (t - self.t_old) / self.h
        p = self.powers
        p[0] = s
        for k in range(1, p.shape[0]):
            p[k] = p[k - 1] * s
        return self.y_old + self.h * (self.q @ p)


class _ClosedFormStepper:
    """One flow interval advanced by the system's closed-form flow ``phi(x, t, j, dt)``."""

    def __init__(self, phi, t, x, j, t_end, max_step):
        self.phi, self.j, self.t_end, self.max_step = phi, j, t_end, max_step
        self.t, self.x = t, x
        self.t_old, self.x_old = t, x
        self.step_size = None

    def step(self) -> None:
        h = min(self.max_step, self.t_end - self.t)
        self.t_old, self.x_old = self.t, self.x
        self.t = self.t_end if h == self.t_end - self.t else self.t + h
        self.x = np.asarray(self.phi(self.x_old, self.t_old, self.j, self.t - self.t_old), float)
        self.step_size = self.t - self.t_old
        return None

    def interpolant(self) -> Callable[[float], np.ndarray]:
        phi, x0, t0, j = self.phi, self.x_old, self.t_old, self.j
        return lambda s: np.asarray(phi(x0, t0, j, s - t0), dtype=float)


# -- validation ----------------------------------------------------------------
@dataclass(frozen=True)
class _Settings:
    """The validated options of one :func:`simulate` call."""

    method: type[OdeSolver]
    priority: str
    rtol: float
    atol: float
    max_step: float
    event_tol: float
    boundary_tol: float
    zeno: ZenoGuard
    dense_output: bool
    progress: bool


def _check_options(
    priority, method, rtol, atol, max_step, event_tol, boundary_tol, zeno, dense_output, progress
) -> _Settings:
    if priority not in ("jump", "flow"):
        raise ValueError(f"`priority` must be 'jump' or 'flow', got {priority!r}")
    if isinstance(method, str):
        if method not in METHODS:
            raise ValueError(
                f"`method` must be one of {sorted(METHODS)} or an OdeSolver "
                f"subclass, got {method!r}"
            )
        method = METHODS[method]
    elif not (isinstance(method, type) and issubclass(method, OdeSolver)):
        raise ValueError(f"`method` must be a method name or an OdeSolver subclass, got {method!r}")
    for name, value, low in (
        ("rtol", rtol, 0.0),
        ("max_step", max_step, 0.0),
        ("event_tol", event_tol, 0.0),
    ):
        if not value > low:
            raise ValueError(f"`{name}` must be > {low:g}, got {value!r}")
    for name, value in (("atol", atol), ("boundary_tol", boundary_tol)):
        if not value >= 0:
            raise ValueError(f"`{name}` must be >= 0, got {value!r}")
    if not isinstance(zeno, ZenoGuard):
        raise TypeError(f"`zeno` must be a ZenoGuard, got {zeno!r}")
    return _Settings(
        method,
        priority,
        rtol,
        atol,
        max_step,
        event_tol,
        boundary_tol,
        zeno,
        bool(dense_output),
        bool(progress),
    )


def _check_spans(x0, t_span, j_span):
    x0 = np.array(x0, dtype=float)
    if x0.ndim != 1:
        raise ValueError(f"`x0` must be 1-dimensional, got shape {x0.shape}")
    if not np.all(np.isfinite(x0)):
        raise ValueError(f"All components of the initial state `x0` must be finite, got {x0}")
    try:
        t0, t_end = (float(v) for v in t_span)
    except (TypeError, ValueError):
        raise ValueError(f"`t_span` must be a pair (t0, t_end), got {t_span!r}") from None
    if not (math.isfinite(t0) and math.isfinite(t_end) and t_end >= t0):
        raise ValueError(f"`t_span` must be finite with t_end >= t0, got {tuple(t_span)!r}")
    js = (0, j_span) if np.ndim(j_span) == 0 else tuple(j_span)
    if len(js) != 2 or not all(isinstance(v, (int, np.integer)) for v in js):
        raise ValueError(f"`j_span` must be an integer j_end or a pair of integers, got {j_span!r}")
    j0, j_end = int(js[0]), int(js[1])
    if not 0 <= j0 <= j_end:
        raise ValueError(f"`j_span` must satisfy 0 <= j0 <= j_end, got {j_span!r}")
    return x0, t0, t_end, j0, j_end


def _discrete_indices(system: HybridSystem, n: int) -> set[int]:
    """The system's ``discrete_states`` as indices into a state of ``n`` components."""
    for i in system.discrete_states:
        if not -n <= i < n:
            raise ValueError(
                f"`discrete_states` of the system names component {i}, but the state has {n}"
            )
    return {i % n for i in system.discrete_states}


def _at_rest(x: np.ndarray, t: float, j: int, dt: float) -> np.ndarray:
    """The flow of a state with no continuous components: it stays where it is."""
    return x


def _checked(value: Any, n: int, name: str) -> np.ndarray:
    out = np.asarray(value, dtype=float)
    if out.shape != (n,):
        raise ValueError(f"`{name}` returned shape {out.shape} for a state of shape ({n},)")
    return out


def _non_finite_cause(x: np.ndarray) -> TerminationCause | None:
    # x.x is finite iff every entry is (or it overflowed: then look at each); one
    # dot product is the cheapest test per step for the small states of one arc
    if math.isfinite(x @ x) or np.all(np.isfinite(x)):
        return None
    if np.any(np.isnan(x)):
        return TerminationCause.STATE_IS_NAN
    return TerminationCause.STATE_IS_INFINITE


# -- the solver ----------------------------------------------------------------
_LEFT_C, _ENTERED_D, _T_END = "left C", "entered D", "t_end"


class _Run:
    """The state of one call of :func:`simulate`; owns the recorded samples."""

    def __init__(self, system: HybridSystem, n: int, settings: _Settings) -> None:
        self.system, self.n, self.opts = system, n, settings
        self.ode_rhs = as_ode_rhs(system.flow_map, "flow_map")
        discrete = _discrete_indices(system, n)
        # the components the ODE solver integrates (None: all of them)
        self.continuous = as_index([i for i in range(n) if i not in discrete]) if discrete else None
        self.ts: list[float] = []
        self.js: list[int] = []
        self.xs: list[np.ndarray] = []
        self.pieces: list[FlowPiece] = []
        self.first_step: float | None = None
        self.message = ""

    def record(self, t: float, j: int, x: np.ndarray) -> None:
        self.ts.append(t)
        self.js.append(j)
        self.xs.append(np.array(x, dtype=float))

    def starts_in_c(self, x, t, j) -> bool:
        C = self.system.flow_set
        if C.has_margin:
            return C.margin(x, t, j) >= -self.opts.boundary_tol
        return C.contains(x, t, j)

    def continuous_rate(self, x, j, held):
        """The flow map of the continuous components, as the solver's ``(t, y) -> y'``,
        during a flow from ``x`` at jump count ``j``."""
        if held is None:
            return self.ode_rhs(j)
        if self.system.continuous_flow is not None:
            return self.system.continuous_flow(x, j)
        f, index = self.system.f, held.index
        return lambda t, y: np.asarray(f(held.state(y), t, j), dtype=float)[index]

    def check_maps(self, x, t, j, in_c, in_d) -> None:
        """The maps that apply at the initial point return states of the right shape, the
        flow of the discrete components is zero, and ``continuous_flow`` agrees with the
        flow map (to 1e-9 relative)."""
        n = self.n
        if in_d:
            _checked(self.system.g(x, t, j), n, "jump_map")
        if not in_c:
            return
        rate = _checked(self.system.f(x, t, j), n, "flow_map")
        if self.continuous is None:
            return
        discrete = np.ones(n, dtype=bool)
        discrete[self.continuous] = False
        moving = np.flatnonzero(discrete & (rate != 0.0))
        if moving.size:
            k = int(moving[0])
            name = f" ({self.system.state_names[k]!r})" if self.system.state_names else ""
            raise ValueError(
                f"`discrete_states` lists component {k}{name}, but the flow map gives it the "
                f"rate {float(rate[k])!r} at t={t}; components in discrete_states must not change "
                "during flows"
            )
        if self.system.continuous_flow is not None:
            y = x[self.continuous]
            given = _checked(self.system.continuous_flow(x, j)(t, y), y.size, "continuous_flow")
            if not np.allclose(given, rate[self.continuous], rtol=1e-9, atol=1e-12):
                raise ValueError(
                    f"`continuous_flow` gives {given} at t={t}, but the flow map gives the "
                    f"continuous components {rate[self.continuous]}; they must agree"
                )

    def guards(self, t: float, j: int, x: np.ndarray) -> list[tuple[str, Guard]]:
        """The stop conditions of a flow from ``(t, j, x)`` (rule R4)."""
        C, D = self.system.flow_set, self.system.jump_set
        guards = []
        if self.opts.priority == "jump" and not D.is_nowhere:
            value = (lambda x, t: D.margin(x, t, j)) if D.has_margin else None
            guards.append((_ENTERED_D, Guard(lambda x, t: D.contains(x, t, j), value)))
        if C.is_everywhere:
            return guards
        if C.has_margin:
            # a start accepted within boundary_tol outside C leaves C when the margin
            # drops below its starting value, so the start itself is not a stop
            floor = min(0.0, C.margin(x, t, j))
            guards.append(
                (
                    _LEFT_C,
                    Guard(
                        lambda x, t: C.margin(x, t, j) < floor,
                        lambda x, t: floor - C.margin(x, t, j),
                    ),
                )
            )
        else:
            guards.append((_LEFT_C, Guard(lambda x, t: not C.contains(x, t, j))))
        return guards

    def first_stop(self, hits, interpolant, t_prev, t_new) -> tuple[float, np.ndarray, str]:
        """The earliest of the stops seen at the end of a step (rule R5).

        The first is located on ``[t_prev, t_new]``. A further one that holds at
        ``t_first`` but not ``2 event_tol`` before it is simultaneous (within the
        tolerance) and the first is kept; one that held earlier still is
        located on ``[t_prev, t_first]``.
        """
        tol = self.opts.event_tol
        (why, guard), *others = hits
        t_stop, x_stop = locate(guard, interpolant, t_prev, t_new, tol)
        for other_why, other in others:
            if not other.stop(x_stop, t_stop):
                continue
            probe = max(t_prev, t_stop - 2.0 * tol)
            if not other.stop(interpolant(probe), probe):
                continue
            t_other, x_other = locate(other, interpolant, t_prev, probe, tol)
            if t_other < t_stop:
                t_stop, x_stop, why = t_other, x_other, other_why
        return t_stop, x_stop, why

    def flow(self, t, j, x, t_end, bar) -> tuple[float, np.ndarray, str | TerminationCause]:
        """Flow from ``(t, j, x)`` until a stop condition or ``t_end`` (rules R4, R5).

        Returns the end point and why the flow ended: a stop condition, ``t_end``,
        or the cause that ends the whole solution (a failure, a NaN or inf).
        """
        system = self.system
        if system.flow_solution is not None:
            stepper = _ClosedFormStepper(system.flow_solution, t, x, j, t_end, self.opts.max_step)
        elif self.continuous is not None and x[self.continuous].size == 0:
            stepper = _ClosedFormStepper(_at_rest, t, x, j, t_end, self.opts.max_step)
        else:
            held = None if self.continuous is None else _Held(self.continuous, x.copy())
            stepper = _ODEStepper(
                self.continuous_rate(x, j, held),
                held,
                t,
                x,
                t_end,
                self.opts.method,
                self.opts.rtol,
                self.opts.atol,
                self.opts.max_step,
                self.first_step,
            )
        guards = self.guards(t, j, x)
        while stepper.t < t_end:
            t_prev = stepper.t
            failure = stepper.step()
            if failure is not None:
                self.message = failure
                rate = np.asarray(system.f(stepper.x, stepper.t, j), dtype=float)
                cause = _non_finite_cause(rate)  # the solver choked on a NaN/inf rate
                if cause is not None:
                    self.message = f"the flow map returned {rate} at t={stepper.t}"
                    return stepper.t, stepper.x, cause
                return stepper.t, stepper.x, TerminationCause.SOLVER_FAILED
            t_new, x_new = stepper.t, stepper.x
            cause = _non_finite_cause(x_new)
            if cause is not None:
                self.record(t_new, j, x_new)
                return t_new, x_new, cause
            if stepper.step_size:
                self.first_step = stepper.step_size
            hits = [(why, g) for why, g in guards if g.stop(x_new, t_new)]
            interpolant = stepper.interpolant() if hits or self.opts.dense_output else None
            if hits:
                t_new, x_new, why = self.first_stop(hits, interpolant, t_prev, t_new)
            if self.opts.dense_output:
                self.pieces.append(FlowPiece(j, t_prev, t_new, interpolant))
            self.record(t_new, j, x_new)
            if bar is not None:
                bar.update(t_new - t_prev)
            if hits:
                return t_new, x_new, why
        return stepper.t, stepper.x, _T_END

    def run(self, x0, t0, t_end, j0, j_end) -> HybridArc:
        system, n = self.system, self.n
        C, D = system.flow_set, system.jump_set
        t, j, x = t0, j0, x0
        self.record(t, j, x)
        in_c, in_d = self.starts_in_c(x, t, j), D.contains(x, t, j)
        self.check_maps(x, t, j, in_c, in_d)
        instant_jumps, last_flow = 0, math.inf
        bar = _progress_bar(t0, t_end) if self.opts.progress else None
        try:
            while True:
                jump = in_d if self.opts.priority == "jump" else (in_d and not in_c)
                if jump:
                    if j >= j_end:
                        return self.arc(TerminationCause.J_REACHED_END_OF_JSPAN)
                    short = last_flow <= self.opts.zeno.min_flow * max(1.0, abs(t))
                    instant_jumps = instant_jumps + 1 if short else 1
                    if instant_jumps > self.opts.zeno.max_jumps:
                        return self.arc(TerminationCause.ZENO_SUSPECTED)
                    x = _checked(system.g(x, t, j), n, "jump_map")
                    j += 1
                    self.record(t, j, x)
                    last_flow = 0.0
                    cause = _non_finite_cause(x)
                    if cause is not None:
                        return self.arc(cause)
                    in_c, in_d = self.starts_in_c(x, t, j), D.contains(x, t, j)
                    continue
                if not in_c:
                    return self.arc(TerminationCause.STATE_NOT_IN_C_UNION_D)
                if t >= t_end:
                    return self.arc(TerminationCause.T_REACHED_END_OF_TSPAN)
                t_start = t
                t, x, why = self.flow(t, j, x, t_end, bar)
                last_flow = t - t_start
                if isinstance(why, TerminationCause):
                    return self.arc(why)
                if why == _T_END:
                    in_c, in_d = True, D.contains(x, t, j)
                elif why == _LEFT_C:
                    in_c, in_d = False, D.contains(x, t, j)
                else:  # entered D
                    in_c, in_d = C.contains(x, t, j), True
        finally:
            if bar is not None:
                bar.close()

    def arc(self, cause: TerminationCause) -> HybridArc:
        return HybridArc(
            t=np.array(self.ts),
            j=np.array(self.js),
            x=np.array(self.xs).reshape(len(self.xs), self.n),
            termination_cause=cause,
            message=self.message,
            state_names=self.system.state_names or (),
            pieces=tuple(self.pieces),
        )


def _progress_bar(t0: float, t_end: float):
    from tqdm.auto import tqdm

    return tqdm(total=t_end - t0, unit="s", desc="simulate", leave=False)


def simulate(
    system: HybridSystem,
    x0: Sequence[float] | np.ndarray,
    t_span: tuple[float, float],
    j_span: int | tuple[int, int],
    *,
    priority: str = "jump",
    method: str | type[OdeSolver] = "RK45",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    max_step: float = math.inf,
    event_tol: float = 1e-12,
    boundary_tol: float = 1e-10,
    zeno: ZenoGuard = ZenoGuard(),
    dense_output: bool = False,
    progress: bool = False,
) -> HybridArc:
    """Simulate a hybrid system from ``x0`` over ``t_span x j_span``.

    Parameters
    ----------
    system
        The :class:`~hybrid.HybridSystem` ``(C, f, D, g)``.
    x0
        Initial state, 1-D.
    t_span
        ``(t0, t_end)`` with ``t_end >= t0``.
    j_span
        ``j_end``, or ``(j0, j_end)``: the jump counter starts at ``j0`` and no
        jump beyond ``j_end`` is taken.
    priority
        ``"jump"`` (a state in C ∩ D jumps) or ``"flow"`` (it flows while it can).
    method, rtol, atol, max_step
        The scipy ``OdeSolver`` and its settings, used for every flow (unless the
        system has a ``flow_solution``; then only ``max_step`` applies, as the
        length of the steps on which the sets are checked).
    event_tol
        Time tolerance to which jumps and exits from C are located.
    boundary_tol
        How far (in the flow set's margin) outside C a jump may land and still
        flow (rule R1 of the restart protocol in this module's docstring).
    zeno
        When to end a run of jumps without time advancing (``ZENO_SUSPECTED``).
    dense_output
        Keep the solver's interpolant of every step, for
        :meth:`HybridArc.interpolate`.
    progress
        Show a progress bar over ``t``.

    Returns
    -------
    HybridArc
        The samples, with the reason the solution ended in ``termination_cause``.

    Raises
    ------
    ValueError, TypeError
        For invalid arguments, before any integration; for a map returning an
        array of the wrong shape.

    Examples
    --------
    A timer that resets every 0.25 s:

    >>> import numpy as np
    >>> from hybrid import HybridSystem, Inequalities, simulate
    >>> timer = HybridSystem(lambda x: np.ones(1), lambda x: np.zeros(1),
    ...                      Inequalities(lambda x: 0.25 - x[0]),
    ...                      Inequalities(lambda x: x[0] - 0.25))
    >>> arc = simulate(timer, [0.0], (0.0, 1.1), 10)
    >>> np.round(arc.jump_times, 12).tolist(), arc.termination_cause.name
    ([0.25, 0.5, 0.75, 1.0], 'T_REACHED_END_OF_TSPAN')
    """
    from hybrid._simulable import as_hybrid_system  # the one test of what can be simulated

    system = as_hybrid_system(system)
    settings = _check_options(
        priority,
        method,
        rtol,
        atol,
        max_step,
        event_tol,
        boundary_tol,
        zeno,
        dense_output,
        progress,
    )
    x0, t0, t_end, j0, j_end = _check_spans(x0, t_span, j_span)
    return _Run(system, x0.shape[0], settings).run(x0, t0, t_end, j0, j_end)
