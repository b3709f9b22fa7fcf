"""One solution of :func:`hybrid.simulate`: the loop that flows and jumps, and the
rules of the restart protocol (written down in :mod:`hybrid._simulate`) it applies
at each point."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from hybrid._arc import FlowPiece, HybridArc
from hybrid._causes import diagnose_failure, non_finite_cause
from hybrid._cycles import InstantCycles
from hybrid._layout import as_index
from hybrid._locate import Stop, Watch, first_stop, turning
from hybrid._options import Settings, default_resolution
from hybrid._sets import Inequalities, SetValueError
from hybrid._signature import as_ode_rhs
from hybrid._stamps import advance
from hybrid._steppers import ClosedFormStepper, Held, ODEStepper, jacobian, sparsity
from hybrid._system import HybridSystem
from hybrid._termination import TerminationCause
from hybrid._watches import SetWatch, watch_kind

__all__ = ["Run"]


def _indices(indices: tuple[int, ...], n: int, name: str) -> set[int]:
    """The system's ``discrete_states`` or ``jump_counters`` (``name``) as indices into a
    state of ``n`` components."""
    for i in indices:
        if not -n <= i < n:
            raise ValueError(f"`{name}` of the system names component {i}, but the state has {n}")
    return {i % n for i in indices}


def _at_rest(x: np.ndarray, t: float, j: int, dt: float) -> np.ndarray:
    """The flow of a state with no continuous components: it stays where it is."""
    return x


def _where(t: float, j: int, x: np.ndarray) -> str:
    """A hybrid time and state, for messages."""
    return f"t={float(t)!r}, j={j}, x={np.asarray(x).tolist()}"


def _checked(value: Any, n: int, name: str, t: float, j: int, x: np.ndarray) -> np.ndarray:
    """A map's ``value`` at ``(t, j, x)`` as a state of ``n`` components."""
    out = np.asarray(value, dtype=float)
    if out.shape != (n,):
        raise ValueError(
            f"`{name}` returned shape {out.shape} at {_where(t, j, x)}, for a state of shape "
            f"({n},); it must return a 1-D array with one entry per state component"
        )
    return out


# why a flow ended, besides a TerminationCause
_LEFT_C, _ENTERED_D, _T_END = "left C", "entered D", "t_end"
_DUE_AT_END = "a jump due at t_end"  # R7


class _FlowEnd:
    """Where and why a flow ended: ``(t, x)`` the point handed on (``x`` is ``None`` when
    the flow's last point is already recorded); for a flow that left C, ``(t_in,
    x_in)`` is the last point of C. ``lo`` and ``lo_in`` are the rounding errors of
    ``t`` and ``t_in`` (rule R10)."""

    __slots__ = ("lo", "lo_in", "t", "t_in", "why", "x", "x_in")

    def __init__(self, why, t, x, t_in=None, x_in=None, lo=0.0, lo_in=0.0) -> None:
        self.why, self.t, self.x, self.t_in, self.x_in = why, t, x, t_in, x_in
        self.lo, self.lo_in = lo, lo_in


class Run:
    """The state of one call of :func:`simulate`; owns the recorded samples."""

    def __init__(self, system: HybridSystem, n: int, settings: Settings) -> None:
        self.system, self.n, self.opts = system, n, settings
        self.C, self.D = system.flow_set, system.jump_set
        self.kinds = (watch_kind(self.C), watch_kind(self.D))
        self.ode_rhs = as_ode_rhs(system.flow_map, "flow_map")
        discrete = _indices(system.discrete_states, n, "discrete_states")
        _indices(system.jump_counters, n, "jump_counters")
        # the components the ODE solver integrates (None: all of them)
        self.continuous = as_index([i for i in range(n) if i not in discrete]) if discrete else None
        self.jac = jacobian(settings.jac, n, self.continuous)
        self.sparsity = sparsity(settings.jac_sparsity, n, self.continuous)
        self.ts: list[float] = []
        self.js: list[int] = []
        self.xs: list[np.ndarray] = []
        self.pieces: list[FlowPiece] = []
        self.first_step: float | None = None
        self.message = ""
        self.warnings: list[str] = []
        self.turned: set[str] = set()  # the sets warned about (note_turns)
        self.classified: tuple[Any, dict] = (None, {})  # classify's last point, components

    def record(self, t: float, j: int, x: np.ndarray) -> None:
        self.ts.append(t)
        self.js.append(j)
        self.xs.append(np.array(x, dtype=float))

    def classify(self, x, t, j) -> tuple[bool, bool]:
        """Rule R1 for a point that starts a flow: whether it is in C (within
        ``boundary_tol``) and in D. The components of plain ``Inequalities`` sets,
        computed on the way, are kept for the flow that may start there."""
        C, D = self.C, self.D
        c_components = d_components = None
        if type(C) is Inequalities:
            c_components = C.components(x, t, j)
            in_c = C.margin_of(c_components, x, t, j) >= -self.opts.boundary_tol
        elif C.has_margin:
            in_c = C.margin(x, t, j) >= -self.opts.boundary_tol
        else:
            in_c = C.contains(x, t, j)
        if type(D) is Inequalities:
            d_components = D.components(x, t, j)
            in_d = D.margin_of(d_components, x, t, j) >= 0.0
        else:
            in_d = D.contains(x, t, j)
        self.classified = (x, {_ENTERED_D: d_components, _LEFT_C: c_components})
        return in_c, in_d

    def continuous_rate(self, x, j, held):
        """The flow map of the continuous components, as the solver's ``(t, y) -> y'``,
        during a flow from ``x`` at jump count ``j``."""
        if held is None:
            return self.ode_rhs(j)
        if self.system.continuous_flow is not None:
            return self.system.continuous_flow(x, j)
        f, index = self.system.f, held.index
        return lambda t, y: np.asarray(f(held.state(y), t, j), dtype=float)[index]

    def check_maps(self, x, t, j, in_c) -> None:
        """The flow map returns states of the right shape at the initial point, the flow
        of the discrete components is zero, and ``continuous_flow`` agrees with the flow
        map (to 1e-9 relative). The jump map is not called here: it may draw random
        numbers (a sampled-data controller's noise), and each of its values is checked
        where it is used."""
        n = self.n
        if not in_c:
            return
        rate = _checked(self.system.f(x, t, j), n, "flow_map", t, j, x)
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
            given = _checked(
                self.system.continuous_flow(x, j)(t, y), y.size, "continuous_flow", t, j, x
            )
            if not np.allclose(given, rate[self.continuous], rtol=1e-9, atol=1e-12):
                raise ValueError(
                    f"`continuous_flow` gives {given} at t={t}, but the flow map gives the "
                    f"continuous components {rate[self.continuous]}; they must agree"
                )

    def watches(self, t: float, j: int, x: np.ndarray, flow_only: bool):
        """The stop conditions of a flow from ``(t, j, x)`` (rule R4), each with why it
        stops the flow: entering D first (unless the flow runs under the flow-priority
        rule), then leaving C."""
        watches: list[tuple[str, Watch]] = []
        if not flow_only and not self.D.is_nowhere:
            d = SetWatch(self.D, j, self.kinds[1], leaving=False, graze=self.opts.boundary_tol)
            watches.append((_ENTERED_D, d))
        if not self.C.is_everywhere:
            # a start accepted within boundary_tol outside C leaves C when the margin
            # drops below its starting value, so the start itself is not a stop
            floor = 0.0
            if self.C.has_margin:
                known = self.classified[1].get(_LEFT_C) if self.classified[0] is x else None
                if known is not None:
                    margin = self.C.margin_of(known, x, t, j)
                else:
                    margin = self.C.margin(x, t, j)
                floor = min(0.0, margin)
            watches.append((_LEFT_C, SetWatch(self.C, j, self.kinds[0], leaving=True, floor=floor)))
        return watches

    # -- flows -----------------------------------------------------------------
    def stepper(self, t, j, x, t_end):
        system, opts = self.system, self.opts
        max_step = opts.solver_options["max_step"]
        if system.flow_solution is not None:
            return ClosedFormStepper(system.flow_solution, t, x, j, t_end, max_step)
        if self.continuous is not None and x[self.continuous].size == 0:
            return ClosedFormStepper(_at_rest, t, x, j, t_end, max_step)
        held = self.held(x)
        options = dict(opts.solver_options)
        if self.jac is not None:
            options["jac"] = self.jac(x, j)
        if self.sparsity is not None:
            options["jac_sparsity"] = self.sparsity
        return ODEStepper(
            self.continuous_rate(x, j, held), held, t, x, t_end, opts.method, options,
            self.first_step,
        )  # fmt: skip

    def flow(self, t, j, x, t_end, flow_only, bar, lo=0.0) -> _FlowEnd:
        """Flow from ``(t, j, x)`` until a stop condition or ``t_end`` (rules R4, R5),
        ``lo`` the rounding error of ``t`` (R10).

        Records the samples of the flow except its last point, which the caller
        records once it knows which of a located bracket's ends the solution goes on
        from; a TerminationCause in ``why`` ends the whole solution.
        """
        stepper = self.stepper(t, j, x, t_end)
        pairs = self.watches(t, j, x, flow_only)
        reasons, watches = [why for why, _ in pairs], [w for _, w in pairs]
        opts = self.opts
        known = self.classified[1] if self.classified[0] is x else {}
        components = [
            c if (c := known.get(why)) is not None else w.components(x, t)
            for why, w in zip(reasons, watches)
        ]
        while stepper.t < t_end:
            t_prev, x_prev = stepper.t, stepper.x
            failure = stepper.step()
            if failure is not None:
                return self.failed(failure, stepper, t_prev, x_prev, j)
            t_new, x_new = stepper.t, stepper.x
            cause = non_finite_cause(x_new)
            if cause is not None:
                self.message = (
                    f"the flow reached x={x_new.tolist()} at t={t_new!r} (j={j}) from "
                    f"{_where(t_prev, j, x_prev)}; check the flow map there, or shorten `t_span`"
                )
                return _FlowEnd(cause, t_new, x_new)
            if stepper.step_size:
                self.first_step = stepper.step_size
            stop: Stop | None = None
            if watches or opts.dense_output:
                interpolant, h = stepper.interpolant()
            if watches:
                traces = [] if h > self.resolution and len(self.turned) < len(watches) else None
                stop, components = first_stop(
                    watches, interpolant, t_prev, h, x_prev, x_new, components,
                    self.checks_for(h), opts.event_tol, traces,
                )  # fmt: skip
                if traces and stop is None:
                    self.note_turns(traces, reasons, t_prev, h)
            if stop is None:
                t_last = t_new
            else:  # R10: the stamp of the located point, from the flow's exact start
                t_last, lo_last = advance(t_prev, lo, stepper.effective(stop.b))
            if opts.dense_output:
                piece = _absolute(interpolant.built(), t_prev)
                self.pieces.append(FlowPiece(j, t_prev, t_last, piece))
            if bar is not None:
                bar.update(t_last - t_prev)
            if stop is not None:
                t_in, lo_in = advance(t_prev, lo, stepper.effective(stop.a))
                return _FlowEnd(reasons[stop.index], t_last, stop.xb, t_in, stop.xa, lo_last, lo_in)
            if stepper.t < t_end:
                self.record(t_new, j, x_new)
        end = _FlowEnd(_T_END, stepper.t, stepper.x)
        if watches and stepper.t > t:
            return self.due_at_end(end, reasons, watches, interpolant, h, components, j)
        return end

    def due_at_end(self, end, reasons, watches, interpolant, h, components, j) -> _FlowEnd:
        """Rule R7 for a flow that reached ``t_end`` (``end``) on the last step's
        ``interpolant`` of length ``h``: a jump due within the event tolerance after
        ``t_end`` (a timer a rounding error short of its period at ``t_end = N T``) is
        taken at ``t_end``, so that whether it is does not depend on rounding or on the
        method. The step's interpolant is continued that far, and searched as a step;
        the jump is taken from the state at ``t_end`` (a rounding error short of D), so
        the arc stays in ``t_span`` and the state at its stamp."""
        t_end = end.t
        probe = max(self.opts.event_tol, 4.0 * math.ulp(t_end))
        continued = lambda s: interpolant(h + s)  # noqa: E731
        stop, _ = first_stop(
            watches, continued, t_end, probe, end.x, continued(probe), components, 0, probe
        )
        if stop is None:
            return end
        located = _FlowEnd(reasons[stop.index], t_end, stop.xb, t_end, stop.xa)
        if located.why == _LEFT_C and not self.exit_jump(located, j)[3]:
            return end  # leaving C there without a jump: the arc ends at t_end in C
        return _FlowEnd(_DUE_AT_END, t_end, end.x)

    def checks_for(self, h: float) -> int:
        """Rule R5's interior check points of a step of length ``h``: ``checks``, and
        more where that leaves them further apart than the time resolution: a long
        step of a polynomial flow, which the error control does not shorten, or a
        constant-rate flow past a set that moves with ``t``, cannot fly through a set
        that the flow stays in for longer than that."""
        checks = self.opts.checks
        if h > self.resolution * (checks + 1):
            checks = math.ceil(h / self.resolution) - 1
        return checks

    def note_turns(self, traces, reasons, t_prev: float, h: float) -> None:
        """Rule R5's warning: a step longer than the resolution inside which a component
        of a set changed direction (once per set)."""
        for trace, why in zip(traces, reasons):
            k = turning(trace) if why not in self.turned else None
            if k is None:
                continue
            self.turned.add(why)
            role = "jump_set" if why == _ENTERED_D else "flow_set"
            self.warnings.append(
                f"the solver step from t={float(t_prev)!r} to t={float(t_prev + h)!r} is "
                f"longer than the time resolution ({self.resolution!r}), and component {k} "
                f"of the {role} changed direction inside it: a visit to the set shorter than "
                "the resolution may have been missed there; lower `resolution` (or "
                "`max_step`) to the shortest stay that matters"
            )

    def failed(self, failure, stepper, t_prev, x_prev, j) -> _FlowEnd:
        """The cause of a failed solver step (rule R8)."""
        if isinstance(stepper, ClosedFormStepper):
            cause, self.message = TerminationCause.SOLVER_FAILED, failure
        else:
            rate = lambda x: self.continuous_rate(x, j, self.held(x))  # noqa: E731
            cause, self.message = diagnose_failure(
                failure, rate, self.system.f, t_prev, x_prev, j, self.continuous, self.opts
            )
        return _FlowEnd(cause, t_prev, None)

    def held(self, x: np.ndarray) -> Held | None:
        """The held discrete components of a flow from ``x`` (``None``: there are none)."""
        return None if self.continuous is None else Held(self.continuous, x.copy())

    # -- the solution ------------------------------------------------------------
    def run(self, x0, t0, t_end, j0, j_end) -> HybridArc:
        try:
            # a NaN or inf rate makes the solver reject steps until it fails; R8 reports
            # that as the cause instead of one floating-point warning per rejected step
            with np.errstate(invalid="ignore", over="ignore"):
                return self._run(x0, t0, t_end, j0, j_end)
        except SetValueError as error:
            sets = (("flow_set", self.C), ("jump_set", self.D))
            roles = [role for role, s in sets if s.holds(error.owner)]
            raise error.naming(" and ".join(roles) or "a set of the system") from None

    def _run(self, x0, t0, t_end, j0, j_end) -> HybridArc:
        opts, n = self.opts, self.n
        self.resolution = self.opts.resolution or default_resolution(self.C, self.D, t_end - t0)
        C, D, g = self.C, self.D, self.system.g
        t, j, x = t0, j0, x0
        self.record(t, j, x)
        try:
            in_c, in_d = self.classify(x, t, j)
            self.check_maps(x, t, j, in_c)
        except IndexError as error:  # a map or set indexing past a short x0
            raise ValueError(
                f"`x0` has {n} components, and evaluating the system at it ({_where(t, j, x)}) "
                f"raised IndexError: {error}; give x0 one entry per component of the "
                "system's state"
            ) from error
        instant_jumps, last_flow = 0, math.inf
        lo = 0.0  # R10: the exact time is t + lo
        cycles = InstantCycles(self.system, n, opts.priority)
        bar = _progress_bar(t0, t_end) if opts.progress else None
        try:
            while True:
                jump, flow_only = self.decide(in_c, in_d)
                if jump:
                    if j >= j_end:
                        return self.arc(TerminationCause.J_REACHED_END_OF_JSPAN)
                    instant = self.is_instant(last_flow, t)
                    instant_jumps = instant_jumps + 1 if instant else 1
                    if instant_jumps > opts.zeno.max_jumps:
                        self.message = (
                            f"{instant_jumps - 1} jumps up to {_where(t, j, x)} without a flow "
                            f"longer than zeno.min_flow ({opts.zeno.min_flow!r}) or ten event "
                            "tolerances"
                        )
                        return self.arc(TerminationCause.ZENO_SUSPECTED)
                    before, x = x, _checked(g(x, t, j), n, "jump_map", t, j, x)
                    j += 1
                    self.record(t, j, x)
                    last_flow = 0.0
                    cause = non_finite_cause(x)
                    if cause is not None:
                        self.message = (
                            f"the jump map (`jump_map`) returned {x.tolist()} at "
                            f"{_where(t, j - 1, before)}; check it for 0/0, inf - inf or an "
                            "overflow at that state"
                        )
                        return self.arc(cause)
                    first = cycles.revisit(instant_jumps == 1, j - 1, before, x)
                    if first is not None:  # R9
                        self.message = cycles.message(t, first, j - 1, x, before)
                        return self.arc(TerminationCause.INSTANT_JUMP_CYCLE)
                    in_c, in_d = self.classify(x, t, j)
                    continue
                if not in_c:
                    self.message = (
                        f"at {_where(t, j, x)} the state is neither in the flow set "
                        "(`flow_set`) nor in the jump set (`jump_set`)"
                    )
                    return self.arc(TerminationCause.STATE_NOT_IN_C_UNION_D)
                if t >= t_end:
                    return self.arc(TerminationCause.T_REACHED_END_OF_TSPAN)
                t_start = t
                end = self.flow(t, j, x, t_end, flow_only, bar, lo)
                if isinstance(end.why, TerminationCause):
                    if end.x is not None:
                        self.record(end.t, j, end.x)
                    return self.arc(end.why)
                t, x, lo = end.t, end.x, end.lo
                if end.why == _LEFT_C:
                    # R5: jump from the last point of C or the first point outside it,
                    # else end outside C
                    in_c, (t, x, lo, in_d) = False, self.exit_jump(end, j)
                elif end.why == _ENTERED_D:
                    in_c, in_d = C.contains(x, t, j), True
                elif end.why == _DUE_AT_END:  # R7: the jump is taken, whatever the priority
                    in_c, in_d = False, True
                else:  # t_end
                    in_c, in_d = True, D.contains(x, t, j)
                self.record(t, j, x)
                last_flow = t - t_start
        finally:
            if bar is not None:
                bar.close()

    def exit_jump(self, end: _FlowEnd, j: int):
        """Rule R5 for a flow that left C at ``(end.t, end.x)``, the first point outside,
        with ``(end.t_in, end.x_in)`` the last point of C: ``(t, x, lo, in D)`` of the
        candidate the solution goes on from (``lo`` the rounding error of its ``t``).
        The first candidate in D; else, as for a located entry into D, the first within
        ``boundary_tol`` of D in its margin (a jump set of measure zero on C's exit
        boundary, such as the point ``{0}`` at the end of ``C = [0, 1]``); else the
        point outside C, not in D."""
        D = self.D
        candidates = ((end.t_in, end.x_in, end.lo_in), (end.t, end.x, end.lo))
        for s, y, lo in candidates:
            if D.contains(y, s, j):
                return s, y, lo, True
        if D.has_margin:
            for s, y, lo in candidates:
                if D.margin(y, s, j) >= -self.opts.boundary_tol:
                    return s, y, lo, True
        return end.t, end.x, end.lo, False

    def decide(self, in_c: bool, in_d: bool) -> tuple[bool, bool]:
        """Rule R2: whether to jump, and whether a flow runs under the flow-priority rule."""
        priority = self.opts.priority
        if priority == "jump":
            return in_d, False
        if priority == "flow" or not (in_c and in_d):
            return in_d and not in_c, priority == "flow"
        jump = bool(self.opts.rng.random() < 0.5)
        return jump, not jump

    def is_instant(self, last_flow: float, t: float) -> bool:
        """Rule R6: whether the flow before a jump did not advance time."""
        # the float spacing of t scales the event tolerance at large |t|, so min_flow
        # is absolute: a 1 kHz sampler at a Unix time (t ~ 1.7e9) is not Zeno
        tol = max(self.opts.event_tol, 4.0 * math.ulp(t))
        return last_flow <= max(self.opts.zeno.min_flow, 10.0 * tol)

    def arc(self, cause: TerminationCause) -> HybridArc:
        return HybridArc(
            t=np.array(self.ts),
            j=np.array(self.js),
            x=np.array(self.xs).reshape(len(self.xs), self.n),
            termination_cause=cause,
            message=self.message,
            state_names=self.system.state_names or (),
            pieces=tuple(self.pieces),
            warnings=tuple(self.warnings),
        )


def _absolute(interpolant, t0: float):
    """An interpolant of the offset from ``t0`` as a function of the absolute time."""
    return lambda t: interpolant(t - t0)


def _progress_bar(t0: float, t_end: float):
    from tqdm.auto import tqdm

    return tqdm(total=t_end - t0, unit="s", desc="simulate", leave=False)
