"""Figs. 5-8, C-7 and C-8: trajectories, ISE, perceived z and psi with avoidance shaded."""

from __future__ import annotations

import numpy as np

from analysis.formation._metrics import ise_history
from analysis.formation._runs import FormationRun
from models.formation import Region

__all__ = ["formation_figure"]

#: The thesis's colours: leader red, follower 1 green, follower 2 magenta (Section 5-4).
COLOURS = ("tab:red", "tab:green", "m")
_NAMES = ("leader", "follower 1", "follower 2")


def _shade_avoidance(ax, run: FormationRun, follower: int) -> None:
    """Shade, in the follower's colour, where it is in one of Θ_TF..Θ_SB (the thesis's red)."""
    active = np.rint(run.view("region")[:, follower - 1]) != Region.FREE.value
    if not active.any():
        return
    t = run.view_t
    period = t[1] - t[0] if len(t) > 1 else run.group.leader.period
    edges = np.flatnonzero(np.diff(np.r_[0, active.astype(int), 0]))
    for start, stop in zip(edges[::2], edges[1::2], strict=True):
        ax.axvspan(t[start], t[stop - 1] + period, color=COLOURS[follower], alpha=0.15, lw=0)


def formation_figure(run: FormationRun):
    """One run as Figs. C-7/C-8: (a) trajectories, (b) ISE, (c) perceived z, (d) perceived psi.

    Parameters
    ----------
    run : FormationRun

    Returns
    -------
    matplotlib.figure.Figure
        Four panels; in (c) and (d) the intervals in which a follower's
        obstacle avoidance is active (its region is not ``FREE``) are shaded in
        its colour.

    Examples
    --------
    >>> from analysis.formation import formation_preset, run_formation
    >>> fig = formation_figure(run_formation(formation_preset("fig6-1").replace(t_final=1.0)))
    >>> len(fig.axes)
    4
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    preset, group = run.preset, run.group
    fig = Figure(figsize=(13, 10), dpi=110, layout="constrained")
    (traj, ise, z_ax, psi_ax) = fig.subplots(2, 2).ravel()
    for c in group.obstacles:
        traj.add_patch(Circle(c[:2], c[2], color="tab:blue", alpha=0.6, label="obstacle"))
    for r in range(run.poses.shape[1]):
        traj.plot(run.poses[:, r, 0], run.poses[:, r, 1], color=COLOURS[r], label=_NAMES[r])
        traj.plot(*run.poses[0, r, :2], "o", color=COLOURS[r], ms=5)
        traj.add_patch(
            Circle(run.poses[-1, r, :2], group.robot_radius, fill=False, color=COLOURS[r])
        )
    traj.plot(*preset.source, "k*", ms=12, label="source")
    traj.set(xlabel="x [m]", ylabel="y [m]", title="(a) trajectories", aspect="equal")
    traj.legend(loc="lower right")
    shape = group.shape
    for f in range(1, shape.n_followers + 1):
        ise.plot(run.t, ise_history(run, f), color=COLOURS[f], label=_NAMES[f])
        z = run.view("z")[:, f - 1]
        z_ax.plot(run.view_t, np.where(z < 0, np.nan, z), color=COLOURS[f], label=_NAMES[f])
        psi = np.where(run.view("found")[:, f - 1] > 0, run.view("psi")[:, f - 1], np.nan)
        psi_ax.plot(run.view_t, psi, color=COLOURS[f], label=_NAMES[f])
        psi_ax.axhline(shape.bearings[f - 1], color=COLOURS[f], ls="--", lw=0.8)
        for ax in (z_ax, psi_ax):
            _shade_avoidance(ax, run, f)
    z_ax.axhline(shape.z_d, color="k", ls="--", lw=0.8, label="z_d")
    ise.set(xlabel="t [s]", ylabel="ISE (Eq. 5-4.1)", title="(b) integral square error")
    z_ax.set(xlabel="t [s]", ylabel="z [m]", title="(c) distance to the leader (LiDAR)")
    psi_ax.set(xlabel="t [s]", ylabel="psi [rad]", title="(d) bearing of the leader (LiDAR)")
    for ax in (ise, z_ax, psi_ax):
        ax.legend(loc="best")
        ax.grid(alpha=0.3)
    fig.suptitle(f"{preset.figure}: {preset.description} (40 Hz, run {run.index})")
    return fig
