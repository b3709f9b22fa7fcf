"""Algorithm 2 as a hybrid automaton: one follower, its modes the regions of Eq. (5-2.7)."""

from __future__ import annotations

import numpy as np

from hybrid import Edge, HybridAutomaton, Inequalities, Mode
from models.formation._control import follower_command
from models.formation._leaders import LeaderMotion
from models.formation._parameters import FollowerParameters
from models.formation._regions import (
    REGION_CROSSINGS,
    Region,
    region_margins,
    true_obstacle,
)
from models.formation._tracking import range_bearing, relative_position
from models.unicycle import unicycle_rates

__all__ = ["region_automaton"]


def region_automaton(
    params: FollowerParameters,
    target: LeaderMotion,
    *,
    z_d: float,
    psi_d: float,
    obstacles=(),
) -> HybridAutomaton:
    """One follower tracking ``target`` among ``obstacles``: Algorithm 2 with perfect sensing.

    The state is ``x = (target state, x, y, theta)`` (the follower's pose
    last). Mode ``r`` (named ``"FREE"``, ``"TF"``, ``"TB"``, ``"SF"``,
    ``"SB"``, index ``int(Region.r)``) applies :func:`follower_command` with
    region ``r`` (no collision avoidance: there is no other robot) while ``x``
    is in ``r``'s closed set (:func:`region_margins`, as
    :class:`~hybrid.Inequalities`); an edge leads across each boundary to
    :data:`REGION_CROSSINGS`'s region, its guard the crossed margin ``<= 0``.
    Simulate with ``priority="flow"``: the switch is then where the flow
    leaves its region, on Eq. (5-2.7)'s boundary to ``event_tol`` (with
    ``params.hysteresis = 0``). Neighbouring regions share their boundary; the
    region entered holds it and is left :func:`~models.formation.exit_width`
    beyond it, so a switch is never undone at the same instant, under jump
    priority either.

    Parameters
    ----------
    params : FollowerParameters
        The follower's parameters.
    target : LeaderMotion
        The tracked robot's motion.
    z_d, psi_d : float
        Desired distance and bearing.
    obstacles : array_like, shape (n_obstacles, 3)
        World circles ``(cx, cy, r)``; the nearest sets the region.

    Returns
    -------
    HybridAutomaton

    Examples
    --------
    A follower behind a leader driving along the x axis past an obstacle:

    >>> from hybrid import simulate
    >>> from models.formation import straight_line_leader
    >>> leader = straight_line_leader((0.0, 0.0, 0.0), 0.1)
    >>> auto = region_automaton(FollowerParameters(), leader, z_d=1.25, psi_d=0.0,
    ...                         obstacles=[[1.0, -1.2, 0.5]])
    >>> x0 = auto.initial_state("FREE", [0.0, 0.0, 0.0, -1.25, 0.0, 0.0])
    >>> arc = simulate(auto.system, x0, (0, 40), 20, priority="flow")
    >>> auto.mode_sequence(arc)
    ('FREE', 'TF', 'TB', 'FREE')
    """
    if not isinstance(params, FollowerParameters):
        raise TypeError(f"`params` must be FollowerParameters, got {type(params).__name__}")
    if not isinstance(target, LeaderMotion):
        raise TypeError(f"`target` must be a LeaderMotion, got {type(target).__name__}")
    law = params.tracking(z_d, psi_d)  # validates z_d, psi_d
    del law
    obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 3)
    n = target.n_states

    def split(x):
        return x[:n], x[n : n + 3]

    def measure(x, t):
        xl, pose = split(x)
        z, psi = range_bearing(relative_position(pose, target.pose(xl, t)[..., :2]))
        return z, psi, *true_obstacle(pose, obstacles, params)

    def margins(region):
        def fn(x, t):
            _, _, z_obs, _, x_obs = measure(x, t)
            return region_margins(region, z_obs, x_obs, params)

        return fn

    def flow(region):
        def fn(x, t):
            xl, pose = split(x)
            z, psi, _, psi_obs, _ = measure(x, t)
            v, w = follower_command(z, psi, region, psi_obs, False, 0.0, z_d, psi_d, params)
            return np.concatenate([target.rates(xl, t), unicycle_rates(pose, float(v), float(w))])

        return fn

    def crossing(region, slot, side=None):
        def fn(x, t):
            _, _, z_obs, _, x_obs = measure(x, t)
            crossed = -region_margins(region, z_obs, x_obs, params)[slot]
            return np.array([crossed] if side is None else [crossed, side * x_obs])

        return fn

    modes = [Mode(r.name, flow(r), Inequalities(margins(r))) for r in Region]
    edges = [
        Edge("FREE", "TF", Inequalities(crossing(Region.FREE, 0, +1.0))),
        Edge("FREE", "TB", Inequalities(crossing(Region.FREE, 0, -1.0))),
    ]
    for region, targets in REGION_CROSSINGS.items():
        if region is Region.FREE:
            continue
        for slot, into in enumerate(targets):
            edges.append(Edge(region.name, into.name, Inequalities(crossing(region, slot))))
    names = (*target.state_names, "x", "y", "theta")
    return HybridAutomaton(modes, edges, initial_mode="FREE", state_names=names)
