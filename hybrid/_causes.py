"""Why a flow ended when it did not reach a stop condition (rule R8 of the restart
protocol in :mod:`hybrid._simulate`): a NaN or inf state, a NaN or inf rate that
made the ODE solver give up, or a finite escape time."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from hybrid._termination import TerminationCause

__all__ = ["diagnose_failure", "non_finite_cause"]


def non_finite_cause(x: np.ndarray) -> TerminationCause | None:
    # x.x is finite iff every entry is (or it overflowed: then look at each); one
    # dot product is the cheapest test per step for the small states of one arc
    if math.isfinite(x @ x) or np.all(np.isfinite(x)):
        return None
    if np.any(np.isnan(x)):
        return TerminationCause.STATE_IS_NAN
    return TerminationCause.STATE_IS_INFINITE


def _watched_rerun(rate, t: float, y0: np.ndarray, solver_class, options, max_steps: int = 100):
    """Run the ODE ``y' = rate(t, y)`` from ``(t, y0)`` again with its rate watched; return
    the first non-finite rate as ``(t, y, rate)``, or ``None`` when every rate was finite."""
    seen: list[tuple[float, np.ndarray, np.ndarray]] = []

    def watched(s, y):
        out = np.asarray(rate(s, y), dtype=float)
        if not seen and not np.all(np.isfinite(out)):
            seen.append((float(s), np.array(y, dtype=float), out))
        return out

    with np.errstate(all="ignore"):
        try:
            solver = solver_class(watched, t, y0, math.inf, **options)
            for _ in range(max_steps):
                if seen or solver.step() is not None or solver.status == "failed":
                    break
        except (ValueError, ArithmeticError):  # the solver's own set-up choked on it
            pass
    return seen[0] if seen else None


def diagnose_failure(
    failure: str,
    continuous_rate: Callable[[np.ndarray], Callable],
    flow_map: Callable,
    t: float,
    x: np.ndarray,
    j: int,
    continuous,
    opts,
) -> tuple[TerminationCause, str]:
    """The cause and message of a solver failure in a flow whose last accepted point
    is ``(t, x)``: the failed step is run again with the rate watched."""
    y0 = x if continuous is None else x[continuous]
    bad = _watched_rerun(continuous_rate(x), t, y0, opts.method, opts.solver_options)
    if bad is not None:
        t_bad, y_bad, rate = bad
        cause = non_finite_cause(rate) or TerminationCause.STATE_IS_INFINITE
        return cause, f"the flow map returned {rate} at t={t_bad} (x={y_bad.tolist()})"
    rate = np.asarray(flow_map(x, t, j), dtype=float)
    scale = float(np.max(np.abs(x)) / max(np.max(np.abs(rate)), 1e-300))
    if scale <= 1e3 * np.spacing(max(1.0, abs(t))):
        return TerminationCause.STATE_IS_INFINITE, (
            f"finite escape time: |x| = {np.max(np.abs(x)):.3g} at t={t} grows by itself "
            f"within {scale:.3g}, below the float resolution of t ({failure})"
        )
    return TerminationCause.SOLVER_FAILED, failure
