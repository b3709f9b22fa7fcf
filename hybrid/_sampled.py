r"""Sampled-data systems: a continuous plant under a periodic controller with zero-order hold.

.. math::

    \dot x_p = f_p(x_p, u, t) \quad t \in [t_k, t_{k+1}), \qquad
    (x_c, u) \leftarrow \kappa(x_c, h(x_p, t_k), t_k, k) \quad t = t_k = t_0 + kT

The same object runs in two engines: as a :class:`~hybrid.HybridSystem` with
a timer (:meth:`SampledDataSystem.hybrid_system`, for :func:`~hybrid.simulate`)
and batched in lock-step (:func:`~hybrid.simulate_ensemble`). Every map must
broadcast over leading batch axes with the state as the last axis, so one
member (shape ``(n,)``) and a batch (shape ``(B, n)``) run through the same
code.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hybrid import validate
from hybrid._layout import as_index
from hybrid._sets import Everywhere, HybridSet, Inequalities
from hybrid._system import HybridSystem

__all__ = ["SampledDataSystem"]


def _rk4(flow: Callable[..., Any], substeps: int) -> Callable[..., Any]:
    """A classical Runge–Kutta integrator of ``x' = flow(x, u, t)`` with ``u`` held.

    Global error ``O((dt / substeps)^4)``: halving the sub-step divides it by 16.
    """

    def step(x, u, t, dt):
        h = dt / substeps
        for i in range(substeps):
            s = t + i * h
            k1 = flow(x, u, s)
            k2 = flow(x + 0.5 * h * k1, u, s + 0.5 * h)
            k3 = flow(x + 0.5 * h * k2, u, s + 0.5 * h)
            k4 = flow(x + h * k3, u, s + h)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return x

    return step


@dataclass(frozen=True, eq=False)
class SampledDataSystem:
    """A plant flowing under a held input, with a controller updated every ``period``.

    Parameters
    ----------
    plant_flow
        ``f_p(xp, u, t)``: the plant's rate.
    controller
        ``kappa(xc, y, t, k) -> (xc_next, u)``: the update at sample ``k`` (time
        ``t = t0 + k T``) from the measured output ``y``.
    period
        Sample period ``T > 0``.
    n_plant, n_controller, n_input
        Dimensions of ``xp``, ``xc`` and ``u``.
    plant_solution
        Optional closed form ``phi(xp, u, t, dt)`` of the plant's flow under a
        held input. Without it, flows are integrated by classical RK4 with
        ``substeps`` steps per period (global error O((T/substeps)^4)).
    output
        ``h(xp, t)``: what the controller measures (default: the plant state).
    alive
        Optional ``m(xp, t)``: the member keeps running while ``m >= 0`` (a
        continuous margin, e.g. distance to an obstacle minus the robot
        radius); it is part of the flow set of :meth:`hybrid_system`, where
        :func:`~hybrid.simulate` locates its crossing, while
        :func:`~hybrid.simulate_ensemble` tests it at the sample instants only
        and stops a member at the first with ``m < 0`` (up to one period later).
    substeps
        RK4 steps per period when there is no ``plant_solution``.
    n_parameters
        Length of a per-member parameter vector ``p`` (default 0: none). When
        positive, every map takes ``p`` as its last argument (``f_p(xp, u, t,
        p)``, ``kappa(xc, y, t, k, p)``, ...), with shape ``(..., n_parameters)``
        like the states; :meth:`bind` fixes it, and
        :func:`~hybrid.simulate_ensemble` takes one row per member.
    plant_names, controller_names, input_names
        Names for tables and plots.
    noise
        What the model draws its random numbers from, if anything (the ``rng``
        a model was built with): :func:`~hybrid.simulate_ensemble` refuses a
        bare ``numpy.random.Generator`` here with ``workers > 1`` (each worker
        would draw from its own copy, so the numbers would depend on the split).

    Examples
    --------
    An integrator under sampled proportional feedback, ``z(kT) = (1 - g T)^k``:

    >>> import numpy as np
    >>> from hybrid import SampledDataSystem, simulate_ensemble
    >>> loop = SampledDataSystem(
    ...     plant_flow=lambda xp, u, t: u,
    ...     controller=lambda xc, y, t, k: (xc, -2.0 * y),
    ...     period=0.1, n_plant=1, n_controller=0, n_input=1,
    ...     plant_solution=lambda xp, u, t, dt: xp + dt * u)
    >>> run = simulate_ensemble(loop, np.ones((3, 1)), np.zeros((3, 0)), n_samples=10)
    >>> np.allclose(run.plant_final[:, 0], 0.8 ** 10)
    True

    Results open in pandas (and, through it, xarray):

    >>> run.to_dataframe().columns.tolist()
    ['end_time', 'termination_cause', 'xp0', 'input.u0']
    >>> run.history_dataframe().shape  # 11 samples x 3 members, columns t, member, xp0
    (33, 3)
    """

    plant_flow: Callable[..., Any]
    controller: Callable[..., Any]
    period: float
    n_plant: int
    n_controller: int
    n_input: int
    plant_solution: Callable[..., Any] | None = None
    output: Callable[..., Any] | None = None
    alive: Callable[..., Any] | None = None
    substeps: int = 4
    n_parameters: int = 0
    plant_names: Sequence[str] | None = None
    controller_names: Sequence[str] | None = None
    input_names: Sequence[str] | None = None
    noise: Any = None

    def __post_init__(self) -> None:
        validate.positive("period", self.period)
        for name in ("n_plant", "n_controller", "n_input", "n_parameters"):
            validate.count(name, getattr(self, name), minimum=0)
        validate.count("substeps", self.substeps)
        for name in ("plant_flow", "controller"):
            if not callable(getattr(self, name)):
                raise TypeError(f"`{name}` must be callable, got {getattr(self, name)!r}")
        for name, n in (
            ("plant_names", self.n_plant),
            ("controller_names", self.n_controller),
            ("input_names", self.n_input),
        ):
            names = getattr(self, name)
            if names is not None and len(names) != n:
                raise ValueError(f"{name} has {len(names)} names for {n} components")

    def bind(self, parameters: np.ndarray) -> SampledDataSystem:
        """This system with its per-member parameters fixed (shape ``(..., n_parameters)``).

        Raises
        ------
        ValueError
            If the system has no parameters or ``parameters`` has the wrong length.
        """
        p = np.asarray(parameters, dtype=float)
        if self.n_parameters == 0:
            raise ValueError("this system has no parameters (n_parameters = 0) to bind")
        if p.ndim == 0 or p.shape[-1] != self.n_parameters:
            raise ValueError(
                f"parameters must have shape (..., {self.n_parameters}), got {p.shape}"
            )

        def with_p(fn):
            return None if fn is None else (lambda *args: fn(*args, p))

        return dataclasses.replace(
            self,
            plant_flow=with_p(self.plant_flow),
            controller=with_p(self.controller),
            plant_solution=with_p(self.plant_solution),
            output=with_p(self.output),
            alive=with_p(self.alive),
            n_parameters=0,
        )

    # -- pieces shared by both engines ----------------------------------------
    def measure(self, xp: np.ndarray, t: float) -> np.ndarray:
        """The controller's input ``h(xp, t)``."""
        return xp if self.output is None else self.output(xp, t)

    @property
    def advance(self) -> Callable[..., Any]:
        """``(xp, u, t, dt) -> xp(t + dt)``: the closed form, or RK4 sub-steps."""
        if self.plant_solution is not None:
            return self.plant_solution
        return _rk4(self.plant_flow, self.substeps)

    # -- the hybrid-system form ------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:
        """Names of ``(xp, xc, u, tau)``, the state of :meth:`hybrid_system`."""

        def names(given, prefix, n):
            return tuple(given) if given is not None else tuple(f"{prefix}{i}" for i in range(n))

        return (
            names(self.plant_names, "xp", self.n_plant)
            + names(self.controller_names, "xc", self.n_controller)
            + names(self.input_names, "u", self.n_input)
            + ("tau",)
        )

    def split(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(xp, xc, u, tau)`` of a hybrid-form state (or array of them, last axis)."""
        a, b = self.n_plant, self.n_plant + self.n_controller
        c = b + self.n_input
        return z[..., :a], z[..., a:b], z[..., b:c], z[..., c]

    def initial_state(self, xp0: Sequence[float], xc0: Sequence[float]) -> np.ndarray:
        """The hybrid-form state ``(xp, xc, u, tau)`` at ``t0``: the held input zero, the
        timer at ``T``, so sample 0 is taken at once."""
        xp0 = np.asarray(xp0, dtype=float).reshape(self.n_plant)
        xc0 = np.asarray(xc0, dtype=float).reshape(self.n_controller)
        return np.concatenate([xp0, xc0, np.zeros(self.n_input), [self.period]])

    def __hybrid_system__(self) -> HybridSystem:
        """:meth:`hybrid_system` with its defaults: what :func:`~hybrid.simulate` runs."""
        return self.hybrid_system()

    def hybrid_system(
        self, t0: float = 0.0, *, closed_form: bool = True, parameters: np.ndarray | None = None
    ) -> HybridSystem:
        """This system as ``H = (C, f, D, g)`` with state ``(xp, xc, u, tau)``.

        The timer ``tau`` flows at rate 1 in ``C = {tau <= T} (∩ {alive >= 0})``
        and the controller runs in ``D = {tau >= T}`` (∩ alive), where the jump
        sets ``tau+ = tau - T`` (so the samples do not drift). The controller
        receives the jump counter ``j`` as the sample index ``k`` (start with
        ``j0 = 0``) and the nominal instant ``t0 + kT`` as its time, exactly as
        in the ensemble engine; the jump itself is located within the solver's
        event tolerance of that instant. With ``closed_form``
        and a ``plant_solution``, flows use it (agreeing with the ensemble
        engine to rounding); otherwise the solver integrates ``plant_flow``.
        A system with per-member parameters needs ``parameters`` (one member's).
        """
        if parameters is not None or self.n_parameters:
            if parameters is None:
                raise ValueError(
                    f"this system needs `parameters` of length {self.n_parameters}: "
                    "hybrid_system(parameters=p) or bind(p)"
                )
            return self.bind(parameters).hybrid_system(t0, closed_form=closed_form)
        T, split, n_in = self.period, self.split, self.n_input
        names = self.state_names

        n_plant = self.n_plant
        continuous = as_index([*range(n_plant), len(names) - 1])  # the plant and the timer

        def plant_and_timer(xp, u, t):
            rate = np.empty(n_plant + 1)
            rate[:n_plant] = self.plant_flow(xp, u, t)
            rate[n_plant] = 1.0
            return rate

        def flow_map(z, t):
            xp, _, u, _ = split(z)
            rate = np.zeros_like(z)
            rate[continuous] = plant_and_timer(xp, u, t)
            return rate

        def continuous_flow(z, j):
            u = split(z)[2].copy()  # held while the plant flows
            return lambda t, y: plant_and_timer(y[:n_plant], u, t)

        def jump_map(z, t, j):
            xp, xc, _, tau = split(z)
            t_k = t0 + j * T  # the nominal instant; the jump is located within event_tol of it
            xc_next, u = self.controller(xc, self.measure(xp, t_k), t_k, j)
            return np.concatenate(
                [
                    xp,
                    np.asarray(xc_next, float).reshape(-1),
                    np.asarray(u, float).reshape(n_in),
                    [tau - T],
                ]
            )

        flow_solution = None
        if closed_form and self.plant_solution is not None:

            def flow_solution(z, t, j, dt):
                xp, xc, u, tau = split(z)
                return np.concatenate([self.plant_solution(xp, u, t, dt), xc, u, [tau + dt]])

        alive: HybridSet = Everywhere()
        if self.alive is not None:
            alive = Inequalities(lambda z, t: self.alive(split(z)[0], t))
        return HybridSystem(
            flow_map=flow_map,
            jump_map=jump_map,
            flow_set=Inequalities(lambda z: T - z[-1]) & alive,
            jump_set=Inequalities(lambda z: z[-1] - T) & alive,
            state_names=names,
            flow_solution=flow_solution,
            # the controller state and the held input
            discrete_states=range(self.n_plant, self.n_plant + self.n_controller + n_in),
            continuous_flow=continuous_flow,
        )
