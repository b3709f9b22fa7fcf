"""One flow interval advanced step by step, with each step's interpolant in local time.

An interpolant here is a function of the *offset* ``s = t - t_step`` from the
start of the step, not of the absolute time: at large ``|t|`` (a Unix time,
``t ~ 1.7e9``, where consecutive floats are ``2.4e-7`` apart) the state inside
a step is still resolved to the event tolerance, although the time stamp of a
located jump is rounded to the float grid of ``t``.

The one place that reads scipy's solver internals is :func:`_rk_offset_interpolant`:
the Runge-Kutta solvers' stage derivatives ``K`` and dense-output matrix ``P``
(scipy 1.11-1.17; a test checks it against ``dense_output()`` on the installed
scipy). Any other solver, or a scipy without these attributes, uses the public
``dense_output()`` at ``t_step + s``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK23, RK45, OdeSolver, Radau

from hybrid._signature import as_xtj

__all__ = [
    "METHODS",
    "ClosedFormStepper",
    "Held",
    "ODEStepper",
    "OnFirstCall",
    "jacobian",
    "sparsity",
]

#: scipy's public solver classes by the names ``solve_ivp`` accepts.
METHODS: dict[str, type[OdeSolver]] = {
    "RK23": RK23,
    "RK45": RK45,
    "DOP853": DOP853,
    "Radau": Radau,
    "BDF": BDF,
    "LSODA": LSODA,
}

Interpolant = Callable[[float], np.ndarray]


class Held:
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


class _RkOffsetInterpolant:
    """``y(s) = y_old + h Q [u, u^2, ..., u^k]`` with ``u = s / h``: a Runge-Kutta step's
    dense output as a function of the offset ``s`` from the step's start, ``h`` the
    step the solver took (not the rounded difference of its end times)."""

    __slots__ = ("h", "powers", "q", "y_old")

    def __init__(self, y_old: np.ndarray, h: float, q: np.ndarray) -> None:
        self.y_old, self.h, self.q = y_old, h, q
        self.powers = np.empty(q.shape[1])

    def __call__(self, s: float) -> np.ndarray:
        u = s / self.h
        p = self.powers
        p[0] = u
        for k in range(1, p.shape[0]):
            p[k] = p[k - 1] * u
        return self.y_old + self.h * (self.q @ p)


def _rk_offset_interpolant(solver: OdeSolver) -> Interpolant | None:
    """The last step's interpolant in local time from a scipy Runge-Kutta solver's
    internals, or ``None`` where they are not available."""
    try:
        k, p, h, y_old = solver.K, solver.P, solver.h_previous, solver.y_old
    except AttributeError:
        return None
    if not (isinstance(k, np.ndarray) and isinstance(p, np.ndarray) and h):
        return None
    return _RkOffsetInterpolant(y_old, h, k.T.dot(p))


class OnFirstCall:
    """A step's interpolant, built when it is first evaluated or asked for: most steps
    of a flow need none (no check point, no crossing, no stop), and building one is a
    dense-output set-up per step. Valid until the stepper's next step."""

    __slots__ = ("build", "fn")

    def __init__(self, build: Callable[[], Interpolant]) -> None:
        self.build, self.fn = build, None

    def built(self) -> Interpolant:
        """The interpolant itself (built now if it was not)."""
        if self.fn is None:
            self.fn = self.build()
        return self.fn

    def __call__(self, s: float) -> np.ndarray:
        fn = self.fn
        if fn is None:
            fn = self.fn = self.build()
        return fn(s)


class ODEStepper:
    """One flow interval, its continuous components integrated by a scipy ``OdeSolver``.

    ``rate(t, y)`` is the flow map of the continuous components; ``held`` puts
    them back into the state (``None`` when every component is continuous);
    ``options`` are the solver's keyword arguments (``rtol``, ``atol``,
    ``max_step``, ``jac``, ...).
    """

    def __init__(self, rate, held, t, x, t_end, method, options, first_step):
        kwargs = dict(options)
        if first_step is not None:
            kwargs["first_step"] = min(first_step, t_end - t)
        self.held = held
        y0 = x if held is None else x[held.index]
        self.solver = method(rate, t, y0, t_end, **kwargs)
        self.t_step = t  # where the last step started
        self._x = (t, x)  # the full state, built once per step
        self.absolute = False  # whether the last interpolant built is in absolute time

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
        self.t_step = self.solver.t
        message = self.solver.step()
        return message if self.solver.status == "failed" else None

    def interpolant(self) -> tuple[OnFirstCall, float]:
        """The last step's state as a function of the offset from its start, and the
        step's length in that offset (the step the solver took, the exact difference
        of its float ends)."""
        return OnFirstCall(self._dense), self.solver.t - self.t_step

    def effective(self, s: float) -> float:
        """The offset at which the last step's interpolant, once built, evaluates ``s``:
        ``s`` itself in local time, else ``s`` rounded through the absolute time
        ``t_step + s`` (the public ``dense_output()``), which is what a located point's
        state is then at (rule R10)."""
        return (self.t_step + s) - self.t_step if self.absolute else s

    def _dense(self) -> Interpolant:
        dense = _rk_offset_interpolant(self.solver)
        self.absolute = dense is None
        if dense is None:
            absolute, t0 = self.solver.dense_output(), self.t_step
            dense = lambda s: absolute(t0 + s)  # noqa: E731
        held = self.held
        return dense if held is None else (lambda s: held.state(dense(s)))


class ClosedFormStepper:
    """One flow interval advanced by the system's closed-form flow ``phi(x, t, j, dt)``."""

    def __init__(self, phi, t, x, j, t_end, max_step):
        self.phi, self.j, self.t_end, self.max_step = phi, j, t_end, max_step
        self.t, self.x = t, x
        self.t_step, self.x_old = t, x
        self.step_size = None

    def step(self) -> None:
        h = min(self.max_step, self.t_end - self.t)
        self.t_step, self.x_old = self.t, self.x
        self.t = self.t_end if h == self.t_end - self.t else self.t + h
        # the step actually taken on the float grid of t (exact, as a difference of
        # nearby floats), so the state stays at its time stamp (rule R10)
        h = self.t - self.t_step
        self.x = np.asarray(self.phi(self.x_old, self.t_step, self.j, h), float)
        self.step_size = h
        return None

    def effective(self, s: float) -> float:
        """The offset at which the interpolant evaluates ``s``: ``s`` (local time)."""
        return s

    def interpolant(self) -> tuple[OnFirstCall, float]:
        phi, x0, t0, j = self.phi, self.x_old, self.t_step, self.j
        return OnFirstCall(lambda: lambda s: np.asarray(phi(x0, t0, j, s), dtype=float)), (
            self.step_size
        )


def jacobian(jac, n: int, continuous):
    """``jac`` (``None``, an ``(n, n)`` matrix or a function of ``x``, ``(x, t)`` or
    ``(x, t, j)``) as a maker of the solver's ``jac(t, y)`` for a flow from ``x`` at
    jump count ``j``, restricted to the ``continuous`` components (``None``: all)."""
    if jac is None:
        return None
    rows = None if continuous is None else np.arange(n)[continuous]
    if not callable(jac):
        if jac.shape != (n, n):
            raise ValueError(f"`jac` must have shape ({n}, {n}), got {jac.shape}")
        constant = jac if rows is None else jac[np.ix_(rows, rows)]
        return lambda x, j: lambda t, y: constant  # a callable for every method
    fn = as_xtj(jac, "jac")
    if rows is None:
        return lambda x, j: lambda t, y: fn(y, t, j)

    def restricted(x, j):
        held = Held(continuous, x.copy())
        return lambda t, y: np.asarray(fn(held.state(y), t, j), dtype=float)[np.ix_(rows, rows)]

    return restricted


def sparsity(pattern: np.ndarray | None, n: int, continuous) -> np.ndarray | None:
    """The Jacobian sparsity ``pattern`` (``(n, n)`` booleans, or ``None``) restricted to
    the ``continuous`` components (``None``: all)."""
    if pattern is None:
        return None
    if pattern.shape != (n, n):
        raise ValueError(f"`jac_sparsity` must have shape ({n}, {n}), got {pattern.shape}")
    if continuous is None:
        return pattern
    rows = np.arange(n)[continuous]
    return pattern[np.ix_(rows, rows)]
