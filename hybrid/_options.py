"""The options of :func:`hybrid.simulate`, validated before any integration."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import OdeSolver

from hybrid import validate
from hybrid._sets import HybridSet
from hybrid._steppers import METHODS

__all__ = [
    "BOUNDARY_TOL",
    "PRIORITIES",
    "Settings",
    "ZenoGuard",
    "check_options",
    "check_spans",
    "default_resolution",
]

PRIORITIES = ("jump", "flow", "random")

#: The default ``boundary_tol`` of :func:`hybrid.simulate`: how far (in a set's margin)
#: a point may be outside C and still flow, or outside D at a located crossing and jump.
BOUNDARY_TOL = 1e-10


@dataclass(frozen=True)
class ZenoGuard:
    """When to suspect Zeno behaviour (rule R6 of the restart protocol).

    Parameters
    ----------
    max_jumps
        Consecutive jumps without time advancing that are tolerated.
    min_flow
        A flow no longer than ``min_flow`` (in the units of ``t``), or than ten
        times the event tolerance (at least four float spacings of ``t``), does
        not advance time.
    """

    max_jumps: int = 100
    min_flow: float = 1e-12

    def __post_init__(self) -> None:
        object.__setattr__(self, "max_jumps", validate.count("max_jumps", self.max_jumps))
        object.__setattr__(self, "min_flow", validate.nonnegative("min_flow", self.min_flow))


@dataclass(frozen=True)
class Settings:
    """The validated options of one :func:`hybrid.simulate` call."""

    method: type[OdeSolver]
    priority: str
    solver_options: dict[str, Any]
    jac: Any
    jac_sparsity: np.ndarray | None
    event_tol: float
    boundary_tol: float
    checks: int
    resolution: float | None
    zeno: ZenoGuard
    dense_output: bool
    progress: bool
    rng: np.random.Generator | None


def _method(method: Any) -> type[OdeSolver]:
    if isinstance(method, str):
        if method not in METHODS:
            raise ValueError(
                f"`method` must be one of {sorted(METHODS)} or an OdeSolver subclass, "
                f"got {method!r}"
            )
        return METHODS[method]
    if isinstance(method, type) and issubclass(method, OdeSolver):
        return method
    raise ValueError(f"`method` must be a method name or an OdeSolver subclass, got {method!r}")


def check_options(
    *,
    priority: str,
    method: Any,
    rtol: Any,
    atol: Any,
    max_step: Any,
    jac: Callable[..., Any] | np.ndarray | None,
    jac_sparsity: Any,
    event_tol: Any,
    boundary_tol: Any,
    checks: Any,
    resolution: Any,
    zeno: Any,
    dense_output: bool,
    progress: bool,
    rng: Any,
) -> Settings:
    """Validate the options of :func:`hybrid.simulate`; raise naming the first bad one."""
    if priority not in PRIORITIES:
        raise ValueError(f"`priority` must be 'jump', 'flow' or 'random', got {priority!r}")
    solver_class = _method(method)
    rtol = validate.positive("rtol", rtol)
    atol = validate.nonnegative("atol", atol)
    # max_step may be unbounded (the default)
    max_step = math.inf if max_step == math.inf else validate.positive("max_step", max_step)
    event_tol = validate.positive("event_tol", event_tol)
    boundary_tol = validate.nonnegative("boundary_tol", boundary_tol)
    if not (isinstance(checks, (int, np.integer)) and not isinstance(checks, bool) and checks >= 0):
        raise ValueError(f"`checks` must be an integer >= 0, got {checks!r}")
    if resolution is not None:
        resolution = validate.positive("resolution", resolution)
    if not isinstance(zeno, ZenoGuard):
        raise TypeError(f"`zeno` must be a ZenoGuard, got {zeno!r}")
    if jac is not None and not callable(jac):
        jac = np.asarray(jac, dtype=float)
        if jac.ndim != 2 or jac.shape[0] != jac.shape[1]:
            raise ValueError(f"`jac` must be callable or a square matrix, got shape {jac.shape}")
    if jac_sparsity is not None:
        if solver_class not in (METHODS["Radau"], METHODS["BDF"]):
            raise ValueError(
                f"`jac_sparsity` is used by the methods 'Radau' and 'BDF' only, got {method!r}"
            )
        jac_sparsity = np.asarray(jac_sparsity) != 0
        if jac_sparsity.ndim != 2 or jac_sparsity.shape[0] != jac_sparsity.shape[1]:
            raise ValueError(
                f"`jac_sparsity` must be a square matrix, got shape {jac_sparsity.shape}"
            )
    if priority == "random":
        if not isinstance(rng, np.random.Generator):  # a seed; None is the default seed 0
            rng = np.random.default_rng(0 if rng is None else rng)
    elif rng is not None:
        raise ValueError(f"`rng` is used only with priority='random', got priority={priority!r}")
    return Settings(
        method=solver_class,
        priority=priority,
        solver_options={"rtol": rtol, "atol": atol, "max_step": max_step},
        jac=jac,
        jac_sparsity=jac_sparsity,
        event_tol=event_tol,
        boundary_tol=boundary_tol,
        checks=int(checks),
        resolution=resolution,
        zeno=zeno,
        dense_output=bool(dense_output),
        progress=bool(progress),
        rng=rng,
    )


def check_spans(x0: Any, t_span: Any, j_span: Any, event_tol: float):
    """``x0`` as a finite 1-D float array and the spans as ``t0, t_end, j0, j_end``."""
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
    if t_end > t0 and event_tol >= t_end - t0:
        raise ValueError(
            f"`event_tol` must be smaller than the length of `t_span` ({t_end - t0!r}), "
            f"got {event_tol!r}"
        )
    js = (0, j_span) if np.ndim(j_span) == 0 else tuple(j_span)
    if len(js) != 2 or not all(
        isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in js
    ):
        raise ValueError(f"`j_span` must be an integer j_end or a pair of integers, got {j_span!r}")
    j0, j_end = int(js[0]), int(js[1])
    if not 0 <= j0 <= j_end:
        raise ValueError(f"`j_span` must satisfy 0 <= j0 <= j_end, got {j_span!r}")
    return x0, t0, t_end, j0, j_end


def default_resolution(C: HybridSet, D: HybridSet, span: float) -> float:
    """Rule R5's time resolution when the user gives none: a thousandth of ``t_span``
    where a set reads ``t`` (it can move while the state does not), else a hundredth
    (a state set is missed only by a stay shorter than that inside one step)."""
    if span <= 0.0:
        return math.inf
    moving = "t" in C.reads or "t" in D.reads
    return span / (1000.0 if moving else 100.0)
