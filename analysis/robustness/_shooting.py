"""The gradient search of a continuous loop: direct multiple shooting, IPOPT, replay.

Decision variables: the noise ``n_k`` of each interval (``|n_k| <= EPS``
componentwise) and the state ``X_k`` at each interval's start; constraints
``X_0 = x0`` and ``X_{k+1} = Phi_k(X_k, n_k)``, ``Phi_k`` ``substeps``
classical RK4 steps of the flow of the mode each substep had in the last
replay (for a switched law such as the HAF, the mode sequence is fixed while
IPOPT solves, then the solution is replayed with :func:`hybrid.simulate`, the
new sequence taken, and the two repeated until the sequence is stable or
``iterations`` are done). The objective is the requirement's robustness on
the shooting grid, its minimum over the points smoothed as
``-tau log sum exp(-g / tau)`` (``tau`` = :data:`TEMPERATURE`): IPOPT
maximises the violation. Every answer is a replayed arc and its robustness;
the best replayed one is returned, never the optimiser's own value.

Restarts: the first from no noise (or a ``warm`` result), the second from the
noise that makes the law read its position on line M
(:meth:`~analysis.robustness.PointMassLoop.replay_on_line_m`: Poveda et al.'s
adversary, a start a local search from no noise does not reach), the others
from seeded uniform noise (``numpy.random.SeedSequence(seed)``).
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache

import casadi as ca
import numpy as np

from analysis.robustness._pointmass import PointMassLoop
from analysis.robustness._requirements import Requirement
from analysis.robustness._result import Falsification

__all__ = ["TEMPERATURE", "falsify_shooting"]

#: Smoothing of the minimum over the grid [m].
TEMPERATURE = 0.01
#: IPOPT's options: quiet, and bounded work per solve.
IPOPT = {
    "print_level": 0,
    "max_iter": 100,
    "tol": 1e-8,
    "acceptable_tol": 1e-5,
    "hessian_approximation": "limited-memory",
    "sb": "yes",
}


def _symbolic_margins(requirement: Requirement):
    leaves = requirement.leaves
    missing = [leaf.name for leaf in leaves if leaf.symbolic is None]
    if missing:
        raise ValueError(
            f"the gradient search needs each requirement's margin as a CasADi expression "
            f"(`symbolic=`); {', '.join(missing)} has none"
        )
    return leaves


def _interval(loop: PointMassLoop, requirement: Requirement) -> ca.Function:
    """One noise interval as a CasADi function ``(x, n, w) -> (x_end, g)``: ``substeps``
    RK4 steps of the flow ``sum_q w[q, s] f_q(x, n)`` (``w`` the one-hot mode of each
    substep), and the *always* margins at the substeps' ends."""
    flows = loop.flows()
    S, h = loop.substeps, loop.noise_period / loop.substeps
    x0, n = ca.SX.sym("x", 2), ca.SX.sym("n", 2)
    w = ca.SX.sym("w", len(flows), S)
    always = [leaf for leaf in _symbolic_margins(requirement) if leaf.always is not None]

    def f(x, s):
        return sum(w[q, s] * flow(x, n) for q, flow in enumerate(flows))

    x, values = x0, []
    for s in range(S):
        k1 = f(x, s)
        k2 = f(x + 0.5 * h * k1, s)
        k3 = f(x + 0.5 * h * k2, s)
        k4 = f(x + h * k3, s)
        x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        values += [leaf.symbolic(x) for leaf in always]
    return ca.Function("interval", [x0, n, w], [x, ca.vertcat(*values)])


class _Shooting:
    """The NLP of one loop's layout (its start, modes and bound are the solve's data, so
    one solver serves every start and bound of a margin map)."""

    def __init__(self, loop: PointMassLoop, requirement: Requirement) -> None:
        K, S, M = loop.steps, loop.substeps, loop.n_modes
        self.K, self.S, self.M = K, S, M
        leaves = _symbolic_margins(requirement)
        interval = _interval(loop, requirement).map(K)
        X, N = ca.MX.sym("X", 2, K + 1), ca.MX.sym("N", 2, K)
        start, W = ca.MX.sym("start", 2), ca.MX.sym("W", M, S * K)
        ends, inner = interval(X[:, :K], N, W)
        values = [ca.vec(inner)]
        values += [leaf.symbolic(X[:, 0]) for leaf in leaves if leaf.always is not None]
        values += [leaf.symbolic(X[:, K]) for leaf in leaves if leaf.final is not None]
        v = ca.vertcat(*values)
        low = ca.mmin(v)  # shifted, so that no exponential overflows
        objective = low - TEMPERATURE * ca.log(ca.sum1(ca.exp(-(v - low) / TEMPERATURE)))
        constraints = ca.vertcat(X[:, 0] - start, ca.vec(X[:, 1:] - ends))
        self.solver = ca.nlpsol(
            "falsify", "ipopt",
            {"x": ca.veccat(X, N), "p": ca.veccat(start, W), "f": objective, "g": constraints},
            {"ipopt": IPOPT, "print_time": False, "expand": True},
        )  # fmt: skip

    def solve(self, start, bound: float, modes: np.ndarray, noise0, nodes0) -> np.ndarray:
        """The noise of one solve from ``noise0`` (the states ``nodes0``), modes fixed."""
        K, S, M = self.K, self.S, self.M
        weights = np.zeros((M, S * K))
        weights[modes.reshape(-1), np.arange(S * K)] = 1.0
        lower = np.concatenate([np.full(2 * (K + 1), -np.inf), np.full(2 * K, -bound)])
        upper = np.concatenate([np.full(2 * (K + 1), np.inf), np.full(2 * K, bound)])
        guess = np.concatenate([np.asarray(nodes0).ravel(), np.asarray(noise0).ravel()])
        data = np.concatenate([np.asarray(start, dtype=float), weights.ravel(order="F")])
        solution = self.solver(x0=guess, p=data, lbx=lower, ubx=upper, lbg=0.0, ubg=0.0)
        w = np.asarray(solution["x"]).ravel()
        return np.clip(w[2 * (K + 1) :].reshape(K, 2), -bound, bound)


@cache
def _shooting(layout: PointMassLoop, requirement: Requirement) -> _Shooting:
    return _Shooting(layout, requirement)


def _nodes(loop: PointMassLoop, arc) -> np.ndarray:
    """The replayed state at each interval's start, shape ``(steps + 1, 2)``."""
    times = np.arange(loop.steps + 1) * loop.noise_period
    at = np.clip(np.searchsorted(arc.t, times, side="right") - 1, 0, len(arc.t) - 1)
    return arc.x[at, :2]


def falsify_shooting(
    loop: PointMassLoop,
    requirement: Requirement,
    bound: float,
    *,
    restarts: int = 1,
    iterations: int = 4,
    seed: int = 0,
    warm: Falsification | None = None,
) -> Falsification:
    """The worst noise the gradient search finds for ``loop`` (module docstring).

    Parameters
    ----------
    loop : PointMassLoop
    requirement : Requirement
        With CasADi margins (:class:`Requirement`'s ``symbolic``).
    bound : float
        ``EPS`` >= 0.
    restarts : int
        Initial noises, >= 1 (module docstring).
    iterations : int
        Solve-and-replay rounds per restart, >= 1 (the mode sequence's fixed point).
    seed : int
        Root of the restarts' initial noise.
    warm : Falsification, optional
        The first restart starts from its noise (scaled to ``bound``) and its arc's
        mode sequence instead of from no noise (a bisection's previous step).

    Returns
    -------
    Falsification
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed))
    best, evaluations = None, 0
    for r in range(restarts):
        if r == 0 and warm is not None and warm.bound > 0 and bound > 0:
            noise = np.clip(warm.noise * (bound / warm.bound), -bound, bound)
            arc = warm.arc  # its modes and states start the solve; it is not scored here
        else:
            if r == 1:
                noise, arc = loop.replay_on_line_m(bound)
            else:
                noise = np.zeros((loop.steps, 2))
                if r:
                    noise = rng.uniform(-bound, bound, size=(loop.steps, 2))
                arc = loop.replay(noise)
            evaluations += 1
            candidate = _scored(loop, requirement, noise, arc)
            best = candidate if best is None or candidate[0] < best[0] else best
        if bound == 0.0:
            break  # no noise: one trajectory
        nlp = _shooting(dataclasses.replace(loop, start=(0.0, 0.0)), requirement)
        modes = loop.modes(arc)
        for _ in range(iterations):
            noise = nlp.solve(loop.start, bound, modes, noise, _nodes(loop, arc))
            arc = loop.replay(noise)
            evaluations += 2
            candidate = _scored(loop, requirement, noise, arc)
            best = candidate if best is None or candidate[0] < best[0] else best
            new = loop.modes(arc)
            if np.array_equal(new, modes):
                break
            modes = new
    robustness, noise, arc = best
    return Falsification(
        robustness=robustness,
        noise=noise,
        noise_period=loop.noise_period,
        bound=float(bound),
        arc=arc,
        plant=arc.x[:, :2],
        search_robustness=robustness,
        evaluations=evaluations,
        method="multiple-shooting",
    )


def _scored(loop, requirement, noise, arc):
    plant = arc.x[:, :2]
    value = requirement.robustness(arc.t, plant)
    return (value if math.isfinite(value) else -math.inf), noise, arc
