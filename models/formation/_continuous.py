"""The group in continuous time with perfect sensing: regions and collision flags as jumps.

Built by :meth:`FormationGroup.continuous`, which documents the state and the sets.
"""

from __future__ import annotations

import numpy as np

from hybrid import HybridSystem, Inequalities
from models.formation._control import follower_command
from models.formation._leaders import LeaderMotion
from models.formation._regions import (
    Region,
    crossed_region,
    exit_width,
    region_margins,
    region_of,
    true_obstacle,
)
from models.formation._tracking import range_bearing, relative_position
from models.unicycle import unicycle_rates

__all__ = ["continuous_initial_state", "continuous_system", "true_measurements"]

_FAR = 1.0e6  # distance of "no other robot"


def true_measurements(group, poses, follower: int):
    """Perfect sensing: ``(z, psi, z_obs, psi_obs, x_obs, z_col, psi_col)`` of follower
    ``follower`` (1-based) from the true poses, its target known."""
    p = group.followers[follower - 1]
    pose = poses[..., follower, :]
    target = poses[..., group.shape.targets[follower - 1], :2]
    z, psi = range_bearing(relative_position(pose, target))
    z_obs, psi_obs, x_obs = true_obstacle(pose, group.obstacles, p)
    others = list(group.shape.non_targets(follower))
    if others:
        z_all, psi_all = range_bearing(
            relative_position(pose[..., None, :], poses[..., others, :2])
        )
        k = np.argmin(z_all, axis=-1)[..., None]
        z_col = np.take_along_axis(z_all, k, -1)[..., 0]
        psi_col = np.take_along_axis(psi_all, k, -1)[..., 0]
    else:
        z_col, psi_col = np.full(z.shape, _FAR), np.zeros(z.shape)
    return z, psi, z_obs, psi_obs, x_obs, z_col, psi_col


def continuous_system(group) -> HybridSystem:
    """The :class:`~hybrid.HybridSystem` of :meth:`FormationGroup.continuous`."""
    if not isinstance(group.leader, LeaderMotion):
        raise TypeError(
            "the continuous model needs the leader as a LeaderMotion; a SampledDataSystem "
            "leader runs in zoh()"
        )
    leader, n, m = group.leader, group.n_leader, group.shape.n_followers
    q_at = n + 3 * m
    names = (
        *leader.state_names,
        *(f"f{i}.{c}" for i in range(1, m + 1) for c in ("x", "y", "theta")),
        *(f"f{i}.region" for i in range(1, m + 1)),
        *(f"f{i}.colliding" for i in range(1, m + 1)),
    )

    def modes(x):
        return x[q_at : q_at + m].round().astype(int), x[q_at + m :].round().astype(int)

    def measured(x, t):
        poses = group.robot_poses(x[:q_at], t)
        return poses, [true_measurements(group, poses, i) for i in range(1, m + 1)]

    def margins(x, t):
        regions, colliding = modes(x)
        _, seen = measured(x, t)
        out = []
        for i, (_, _, z_obs, _, x_obs, z_col, _) in enumerate(seen):
            p = group.followers[i]
            out.extend(region_margins(regions[i], z_obs, x_obs, p))
            exit_ = p.z_col_safe + exit_width(p) - z_col
            col = exit_ if colliding[i] else z_col - p.z_col_safe
            out.append(col)
        return np.array(out, dtype=float)

    def flow_map(x, t):
        regions, colliding = modes(x)
        poses, seen = measured(x, t)
        rate = np.zeros_like(x)
        rate[:n] = leader.rates(x[:n], t)
        for i, (z, psi, _, psi_obs, _, _, psi_col) in enumerate(seen):
            v, w = follower_command(
                z,
                psi,
                regions[i],
                psi_obs,
                bool(colliding[i]),
                psi_col,
                group.shape.z_d,
                group.shape.bearings[i],
                group.followers[i],
            )
            rate[n + 3 * i : n + 3 * i + 3] = unicycle_rates(poses[i + 1], float(v), float(w))
        return rate

    def jump_map(x, t):
        regions, colliding = modes(x)
        k = int(np.argmin(margins(x, t)))
        i, slot = divmod(k, 4)
        out = x.copy()
        if slot == 3:
            out[q_at + m + i] = 1.0 - colliding[i]
        else:
            x_obs = measured(x, t)[1][i][4]
            out[q_at + i] = float(crossed_region(Region(regions[i]), slot, float(x_obs)))
        return out

    return HybridSystem(
        flow_map=flow_map,
        jump_map=jump_map,
        flow_set=Inequalities(margins),
        jump_set=Inequalities(lambda x, t: np.array([-np.min(margins(x, t))])),
        state_names=names,
        discrete_states=range(q_at, q_at + 2 * m),
    )


def continuous_initial_state(group, xl, poses, t0: float) -> np.ndarray:
    """The state of :meth:`FormationGroup.continuous_initial_state` from checked parts."""
    if poses.ndim != 2:
        raise ValueError(f"`follower_poses` must have shape (n_followers, 3), got {poses.shape}")
    x = np.concatenate([xl, poses.reshape(-1)])
    all_poses = group.robot_poses(x, t0)
    regions, colliding = [], []
    for i in range(1, group.shape.n_followers + 1):
        p = group.followers[i - 1]
        _, _, z_obs, psi_obs, _, z_col, _ = true_measurements(group, all_poses, i)
        regions.append(float(region_of(z_obs, psi_obs, p)))
        colliding.append(float(z_col <= p.z_col_safe))
    return np.concatenate([x, regions, colliding])
