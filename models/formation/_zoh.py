"""The group at the thesis's 40 Hz (Section 5-3): each follower on its own LiDAR scans.

Built by :meth:`FormationGroup.zoh`, which documents the layout.
"""

from __future__ import annotations

import math

import numpy as np

from hybrid import MemberStreams, SampledDataSystem, validate
from models.formation._control import follower_command
from models.formation._regions import region_of
from models.sensing import Sensing
from models.unicycle import unicycle_arc, unicycle_rates

__all__ = ["VIEW_NAMES", "zoh_system"]

#: What each follower's controller holds between scans, per follower (``"f1.z"``, ...):
#: its view and the command ``(v, omega)`` it gives (a function of the view alone, so it
#: is computed once per scan). Distances are -1 where nothing was detected (the state
#: stays finite).
VIEW_NAMES = (
    "z",
    "psi",
    "z_obs",
    "psi_obs",
    "z_col",
    "psi_col",
    "region",
    "found",
    "mistaken",
    "target_error",
    "v_cmd",
    "omega_cmd",
)
NONE = -1.0  #: the held value of a distance where nothing was detected
_V, _OMEGA = VIEW_NAMES.index("v_cmd"), VIEW_NAMES.index("omega_cmd")


def _rows(value, shape):
    """``value`` as float rows of ``shape`` (broadcast only where it is not already; one
    group's row reshaped)."""
    value = np.asarray(value, dtype=float)
    if value.shape == shape:
        return value
    return value.reshape(shape) if value.size == math.prod(shape) else np.broadcast_to(value, shape)


def _none_to_nan(value):
    return np.where(value < 0.0, np.nan, value)


def zoh_system(
    group,
    sensing: Sensing | None,
    *,
    period: float,
    rng: np.random.Generator | MemberStreams | None,
    stop_on_contact: bool,
) -> SampledDataSystem:
    """The :class:`~hybrid.SampledDataSystem` of :meth:`FormationGroup.zoh`."""
    sensing = Sensing(model="perfect") if sensing is None else sensing
    if not isinstance(sensing, Sensing):
        raise TypeError(f"`sensing` must be a Sensing, got {type(sensing).__name__}")
    period = validate.positive("period", period)
    every = 1.0 / (sensing.lidar.rate * period)
    if abs(every - round(every)) > 1e-9 or round(every) < 1:
        raise ValueError(
            f"the LiDAR's period 1/{sensing.lidar.rate:g} s must be a whole number of "
            f"controller periods (period={period!r})"
        )
    every = round(every)
    leader = group.leader
    sampled = isinstance(leader, SampledDataSystem)
    if sampled and not math.isclose(leader.period, period):
        raise ValueError(
            f"the leader's period {leader.period!r} differs from the group's period={period!r}"
        )
    n, m, nv = group.n_leader, group.shape.n_followers, len(VIEW_NAMES)
    ncl = leader.n_controller if sampled else 0
    nul = leader.n_input if sampled else 0

    def split_u(u):
        return u[..., :nul], u[..., nul:].reshape(*u.shape[:-1], m, 2)

    def follower_rates(xp, u):
        poses = xp[..., n:].reshape(*xp.shape[:-1], m, 3)
        uf = split_u(u)[1]
        return unicycle_rates(poses, uf[..., 0], uf[..., 1]).reshape(*xp.shape[:-1], 3 * m)

    def plant_flow(xp, u, t):
        ul = split_u(u)[0]
        lead = leader.plant_flow(xp[..., :n], ul, t) if sampled else leader.rates(xp[..., :n], t)
        return np.concatenate([np.asarray(lead, float), follower_rates(xp, u)], axis=-1)

    if sampled:
        closed_form = leader.plant_solution is not None
    else:
        closed_form = n == 0 or leader.solution is not None
    plant_solution = None
    if closed_form:  # every robot moved exactly; else RK4 sub-steps for all

        def plant_solution(xp, u, t, dt):
            ul, uf = split_u(u)
            poses = xp[..., n:].reshape(*xp.shape[:-1], m, 3)
            moved = unicycle_arc(poses, uf[..., 0], uf[..., 1], dt)
            xl = xp[..., :n]
            lead = leader.plant_solution(xl, ul, t, dt) if sampled else leader.advance(xl, t, dt)
            return np.concatenate([lead, moved.reshape(*xp.shape[:-1], 3 * m)], axis=-1)

    def scan(xp, t):
        views = group.observe(group.robot_poses(xp, t), sensing, rng=rng)
        held = np.zeros((*np.shape(views[0].z), m, nv))  # the commands: filled by commands()
        for i, (v, p) in enumerate(zip(views, group.followers, strict=True)):
            row = (
                v.z,
                v.psi,
                v.z_obs,
                v.psi_obs,
                v.z_col,
                v.psi_col,
                region_of(v.z_obs, v.psi_obs, p),
                v.found,
                v.mistaken,
                v.target_error,
            )
            for k, value in enumerate(row):
                held[..., i, k] = value
        np.nan_to_num(held[..., 1:6:2], copy=False)  # angles of nothing: 0
        np.copyto(held, NONE, where=np.isnan(held))
        return held

    def commands(held):
        """Each follower's ``(v, omega)`` from its held view, stored in its last two slots."""
        for i, p in enumerate(group.followers):
            h = held[..., i, :]
            held[..., i, _V], held[..., i, _OMEGA] = follower_command(
                _none_to_nan(h[..., 0]),
                h[..., 1],
                h[..., 6].astype(int),
                h[..., 3],
                (h[..., 4] >= 0) & (h[..., 4] <= p.z_col_safe),
                h[..., 5],
                group.shape.z_d,
                group.shape.bearings[i],
                p,
            )
        return held

    def controller(xc, xp, t, k):
        batch = xc.shape[:-1]
        held = xc[..., ncl:].reshape(*batch, m, nv)
        if k % every == 0:
            held = commands(scan(xp, t))
        if sampled:  # one group: the leader's one-vehicle path (its numbers as floats)
            one = (0,) if batch == (1,) else (...,)
            xcl, xl = xc[(*one, slice(ncl))], xp[(*one, slice(n))]
            xcl, ul = leader.controller(xcl, leader.measure(xl, t), t, k)
            xcl, ul = _rows(xcl, (*batch, ncl)), _rows(ul, (*batch, nul))
        else:
            xcl, ul = xc[..., :0], xc[..., :0]
        xc_next = np.concatenate([xcl, held.reshape(*batch, m * nv)], axis=-1)
        u_next = np.concatenate([ul, held[..., _V : _OMEGA + 1].reshape(*batch, 2 * m)], axis=-1)
        return xc_next, u_next

    def alive(xp, t):
        return group.contact_clearance(group.robot_poses(xp, t))

    prefixes = [f"f{i}" for i in range(1, m + 1)]
    if sampled:  # the leader's (xp, xc, u, tau) names
        lead_names = leader.state_names
        lead_plant, lead_controller = lead_names[:n], lead_names[n : n + ncl]
        lead_input = lead_names[n + ncl : n + ncl + nul]
    else:
        lead_plant, lead_controller, lead_input = leader.state_names, (), ()
    return SampledDataSystem(
        plant_flow=plant_flow,
        controller=controller,
        period=period,
        n_plant=n + 3 * m,
        n_controller=ncl + nv * m,
        n_input=nul + 2 * m,
        plant_solution=plant_solution,
        alive=alive if stop_on_contact else None,
        plant_names=(*lead_plant, *(f"{f}.{c}" for f in prefixes for c in ("x", "y", "theta"))),
        controller_names=(
            *lead_controller,
            *(f"{f}.{c}" for f in prefixes for c in VIEW_NAMES),
        ),
        input_names=(*lead_input, *(f"{f}.{c}" for f in prefixes for c in ("v", "omega"))),
        noise=rng if rng is not None else getattr(leader, "noise", None),
    )
