"""Event-driven simulation of hybrid systems with the HyEQ Toolbox's semantics.

The restart protocol is written down here, once, beside the documentation of
:func:`simulate`'s options; the loop that applies it is :mod:`hybrid._run`, the
set watches :mod:`hybrid._watches`, the stop search :mod:`hybrid._locate`, the
steppers :mod:`hybrid._steppers`, the options :mod:`hybrid._options`, the
failure causes :mod:`hybrid._causes`, the jump cycles :mod:`hybrid._cycles` and
the time stamps :mod:`hybrid._stamps`.

The restart protocol
--------------------
This is the one place it is written down; ``tests/hybrid/test_restart.py``
and ``tests/hybrid/test_boundaries.py`` have cases for each rule.

R1 *Classification.* A point that starts a flow (the initial point or the
   value of a jump) is in C when C's margin is ``>= -boundary_tol`` (plain
   membership for sets without a margin), so a jump value a rounding error
   outside C (a ball at height -2e-16) still flows. Membership of D is exact.
   A point where a flow stopped is classified by what stopped it (R5).
R2 *Decision.* Jump priority: a point in D jumps, else a point in C flows.
   Flow priority: a point in C flows, else a point in D jumps. Random
   priority (HyEQ's third rule): at a point in C ∩ D a fair coin drawn from
   ``rng`` chooses, and a flow chosen there continues under the flow-priority
   rule. Otherwise the solution ends with ``STATE_NOT_IN_C_UNION_D``.
R3 *Jumps* add two samples at the same ``t`` (before, at ``j``; after, at
   ``j + 1``). The value is classified by R1 at once, so an immediate second
   jump is never missed.
R4 *Flows* watch only the stop conditions whose start is off the stop side:
   leaving C, and, under jump (or random) priority, entering D (the start is
   not in D by R2). So the restart instant never re-triggers a jump. A flow
   that starts outside C, within ``boundary_tol``, leaves C when the margin
   drops below its value at the start: at once if it moves outward, else at
   the crossing.
R5 *Location.* Every solver step is searched for the earliest stop as
   :mod:`hybrid._locate` describes (check points, at most ``resolution``
   apart, by default a thousandth of ``t_span`` when a set reads ``t`` and a
   hundredth otherwise, and a sign change of each inequality component, so a
   bounded D that a long step passes through is found; a step longer than the
   resolution inside which a component changed direction is noted in
   ``HybridArc.warnings``), and located to
   ``event_tol`` in the offset from the step's start. A flow that entered D
   ends at the first point in D. A flow that left C has two candidates, the
   last point of C and the first point outside it: the solution jumps from
   the first of them that is in D (the last point of C when C and D share the
   exit boundary, as in ``C = [0, 2], D = [1, 2]``), and otherwise ends with
   ``STATE_NOT_IN_C_UNION_D`` at the point outside C.
   When neither is in D, the first within ``boundary_tol`` of D in D's margin
   is taken, as for a located entry into D, so a jump set of measure zero on
   C's exit boundary (the point ``{0}`` at the end of ``C = [0, 1]``) is not
   missed under flow priority.
R6 *Zeno.* More than ``zeno.max_jumps`` consecutive jumps each preceded by a
   flow no longer than ``zeno.min_flow`` or ten event tolerances (an event
   tolerance being at least four float spacings of ``t``) end the solution
   with ``ZENO_SUSPECTED``.
R7 *Horizons.* The arc is the solution restricted to ``t_span x j_span``: it
   flows until ``t_end`` and jumps while ``j < j_end`` (jumps at ``t_end``
   included); a jump due at ``j_end`` ends it with ``J_REACHED_END_OF_JSPAN``.
   A flow that reaches ``t_end`` is continued on its last step's interpolant
   by one event tolerance (``max(event_tol, 4 ulp(t_end))``): a jump due there
   is taken at ``t_end``, whatever the method's rounding at ``t_end``.
R8 *Causes.* A state that becomes NaN or infinite ends the solution with
   ``STATE_IS_NAN``/``STATE_IS_INFINITE``. When the ODE solver fails, the
   failed step is run again with the flow map watched: a NaN or inf it returns
   gives those causes (with the time and state in ``HybridArc.message``), and
   a state that grows faster than the float grid of ``t`` can resolve (finite
   escape, as ``x' = x^2``) gives ``STATE_IS_INFINITE``; any other failure is
   ``SOLVER_FAILED`` with the solver's message.
R10 *Time stamps.* The solver's steps advance on the float grid of ``t``
   (each step the exact difference of its ends), and a located point is at an
   offset from its step's start; its stamp is the nearest float to the exact
   time, whose rounding error is carried to the next flow (two-sum), so the
   ``k``-th sample of a periodic component is at ``first + k T`` to within one
   ulp at any ``t0``, not ``k`` half-ulps away.
R9 *Jump cycles.* Under jump or flow priority, a jump at an instant (as R6
   counts them: no flow in between that advanced time) whose value is a state
   already visited at that instant (compared bit for bit, leaving
   out the system's ``jump_counters``) ends the solution with
   ``INSTANT_JUMP_CYCLE``, the sets and the state in ``HybridArc.message``: a
   jump map whose values keep landing in D (two closed sets sharing a
   boundary) is a cycle, not a run of legitimate jumps for ``j_span`` or R6 to
   end. A system whose jump map or sets read ``j`` is left to R6.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from scipy.integrate import OdeSolver

from hybrid._arc import HybridArc
from hybrid._options import BOUNDARY_TOL, ZenoGuard, check_options, check_spans
from hybrid._run import Run
from hybrid._simulable import Simulable, as_hybrid_system
from hybrid._system import HybridSystem

__all__ = ["ZenoGuard", "simulate"]


_DEFAULT_ZENO = ZenoGuard()


def simulate(
    system: HybridSystem | Simulable,
    x0: Sequence[float] | np.ndarray,
    t_span: tuple[float, float],
    j_span: int | tuple[int, int],
    *,
    priority: str = "jump",
    method: str | type[OdeSolver] = "RK45",
    rtol: float = 1e-6,
    atol: float = 1e-9,
    max_step: float = math.inf,
    jac: Any = None,
    jac_sparsity: Any = None,
    event_tol: float = 1e-12,
    boundary_tol: float = BOUNDARY_TOL,
    checks: int = 0,
    resolution: float | None = None,
    zeno: ZenoGuard = _DEFAULT_ZENO,
    dense_output: bool = True,
    progress: bool = False,
    rng: np.random.Generator | int | None = None,
) -> HybridArc:
    """Simulate a hybrid system from ``x0`` over ``t_span x j_span``.

    Parameters
    ----------
    system
        The :class:`~hybrid.HybridSystem` ``(C, f, D, g)``, or what stands for one:
        a :class:`~hybrid.HybridAutomaton`, :class:`~hybrid.CompositeHybridSystem`,
        :class:`~hybrid.SampledDataSystem` (any object with ``__hybrid_system__()``).
    x0
        Initial state, 1-D.
    t_span
        ``(t0, t_end)`` with ``t_end >= t0``.
    j_span
        ``j_end``, or ``(j0, j_end)``: the jump counter starts at ``j0`` and no
        jump beyond ``j_end`` is taken.
    priority
        ``"jump"`` (a state in C ∩ D jumps), ``"flow"`` (it flows while it can)
        or ``"random"`` (a fair coin from ``rng`` decides; HyEQ's rule 3).
    method, rtol, atol, max_step
        The scipy ``OdeSolver`` and its settings, used for every flow (unless the
        system has a ``flow_solution``; then only ``max_step`` applies, as the
        length of the steps on which the sets are checked).
    jac
        The flow map's Jacobian for the implicit methods (``"Radau"``, ``"BDF"``,
        ``"LSODA"``): a constant ``(n, n)`` matrix or a function of ``x``,
        ``(x, t)`` or ``(x, t, j)`` returning one; restricted to the continuous
        components when the system has ``discrete_states``.
    jac_sparsity
        The flow map's Jacobian sparsity pattern (an ``(n, n)`` matrix whose
        nonzeros mark the entries that can be nonzero), for ``"Radau"`` and
        ``"BDF"``, which then estimate the Jacobian by grouped finite differences;
        restricted to the continuous components likewise.
    event_tol
        Tolerance, in time, to which jumps and exits from C are located (in the
        offset from the solver step's start, so the state is located as finely
        at ``t = 1.7e9`` as at ``t = 0``). Must be finite and shorter than the
        span.
    boundary_tol
        How far (in the flow set's margin) outside C a jump may land and still
        flow (rule R1 of the restart protocol in this module's docstring).
    checks
        Interior points of every solver step at which the sets are tested, in
        addition to the step's ends, the sign changes of their inequality
        components and the points that keep the tests within ``resolution`` of
        each other (the guarantee is stated in the user guide's page on set
        boundaries, ``docs/semantics.md``). Default 0: the resolution, a time,
        places the tests the same way under every method; points per step cost
        the implicit methods, whose steps are many and short, most of their time.
    resolution
        The time resolution of the search for set entries inside a solver step:
        the sets are also tested at check points no further apart than this, so
        a stay in D (outside C) longer than ``resolution`` is never stepped over,
        however the sets move with ``t`` (rule R5). Default: a thousandth of the
        span when a set reads ``t``, else a hundredth. A step longer than it in
        which a set's component changed direction is noted in
        ``HybridArc.warnings``.
    zeno
        When to end a run of jumps without time advancing (``ZENO_SUSPECTED``).
    dense_output
        Keep the solver's interpolant of every step, for :meth:`HybridArc.interpolate`
        and the plots (``False`` keeps only the solver's steps, which are sparse:
        about two samples per flow for a constant-rate or parabolic flow).
    progress
        Show a progress bar over ``t``.
    rng
        The random generator (or its seed) of ``priority="random"``; default seed 0.

    Returns
    -------
    HybridArc
        The samples, with the reason the solution ended in ``termination_cause``.

    Raises
    ------
    ValueError, TypeError
        For invalid arguments, before any integration; for a map returning an
        array of the wrong shape, or a set returning something that is not a
        membership value (naming ``flow_set`` or ``jump_set``).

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
    system = as_hybrid_system(system)  # the one test of what can be simulated
    settings = check_options(
        priority=priority,
        method=method,
        rtol=rtol,
        atol=atol,
        max_step=max_step,
        jac=jac,
        jac_sparsity=jac_sparsity,
        event_tol=event_tol,
        boundary_tol=boundary_tol,
        checks=checks,
        resolution=resolution,
        zeno=zeno,
        dense_output=dense_output,
        progress=progress,
        rng=rng,
    )
    x0, t0, t_end, j0, j_end = check_spans(x0, t_span, j_span, settings.event_tol)
    names = system.state_names
    if names and len(names) != x0.shape[0]:
        raise ValueError(
            f"`x0` has {x0.shape[0]} components, but the system's state has {len(names)}: "
            f"{', '.join(names)}"
        )
    return Run(system, x0.shape[0], settings).run(x0, t0, t_end, j0, j_end)
