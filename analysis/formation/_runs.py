"""Runs of a formation preset at 40 Hz: every robot's pose and every follower's held view.

Each run is one :class:`~models.formation.FormationGroup` on the ensemble
engine (:func:`hybrid.simulate_ensemble`, the group's 40 Hz system of
:meth:`~models.formation.FormationGroup.zoh`), each follower on its own
ray-cast LiDAR at 10 Hz. Run ``i`` of a preset with seed ``s`` draws its
range noise from ``numpy.random.default_rng([s, i])``, so a run depends only
on ``(s, i)``. A run stops when two bodies, or a body and the obstacle, touch.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from analysis.formation._presets import FormationPreset
from analysis.seeking import sample_count
from hybrid import simulate_ensemble
from models.formation import VIEW_NAMES, FormationGroup
from models.sensing import Sensing

__all__ = ["FormationRun", "run_formation", "sample_count"]


@dataclass(frozen=True)
class FormationRun:
    """One run of a formation preset.

    Attributes
    ----------
    preset : FormationPreset
        What ran.
    index : int
        The run's index (its noise is ``default_rng([preset.seed, index])``).
    group : FormationGroup
        The group that ran.
    t : ndarray, shape (K,)
        Sample times, up to where the run stopped.
    poses : ndarray, shape (K, 3, 3)
        Poses of the leader and followers 1, 2 at those times.
    view_t : ndarray, shape (S,)
        Times of the held views: the view in force on ``[view_t[k], view_t[k] + T)``.
    views : ndarray, shape (S, n_followers, len(VIEW_NAMES))
        Each follower's held view (:data:`~models.formation.VIEW_NAMES`) after
        each sample's update; ``-1`` for a distance where nothing was seen.
    leader_mode : ndarray, shape (S,)
        The HAF leader's mode ``q`` of Algorithm 1 after each sample's update
        (NaN for a leader without HAF).
    leader_phi : ndarray, shape (S,)
        Its filtered heading offset ``phi`` (the partition lines' turn; NaN
        without HAF).
    end_time : float
        When the run stopped.
    stopped : bool
        Stopped before the horizon (bodies touched).
    """

    preset: FormationPreset
    index: int
    group: FormationGroup
    t: np.ndarray
    poses: np.ndarray
    view_t: np.ndarray
    views: np.ndarray
    leader_mode: np.ndarray
    leader_phi: np.ndarray
    end_time: float
    stopped: bool

    def view(self, name: str) -> np.ndarray:
        """Held view component ``name`` (``"z"``, ``"region"``...), shape ``(S, n_followers)``."""
        return self.views[..., VIEW_NAMES.index(name)]


def run_formation(
    preset: FormationPreset,
    index: int = 0,
    *,
    sensing: Sensing | None = None,
    progress: Callable[[float], None] | None = None,
) -> FormationRun:
    """Run preset ``preset`` once at 40 Hz (Section 5-3: each robot on its own LiDAR).

    Parameters
    ----------
    preset : FormationPreset
        The configuration, horizon and seed.
    index : int
        Run index; its LiDAR noise is ``default_rng([preset.seed, index])``.
    sensing : Sensing, optional
        The followers' sensing (default ray-cast RPLIDAR A2: 400 rays, 10 Hz,
        range noise 0.01 m).
    progress : callable, optional
        Called with simulated seconds done, once per simulated second.

    Returns
    -------
    FormationRun

    Examples
    --------
    >>> from analysis.formation import formation_preset
    >>> run = run_formation(formation_preset("fig6-1").replace(t_final=1.0))
    >>> run.poses.shape, run.views.shape
    ((41, 3, 3), (40, 2, 12))
    """
    sensing = Sensing(model="raycast") if sensing is None else sensing
    group = preset.group()
    xp0, xc0 = preset.initial_state(group)
    system = group.zoh(sensing, rng=np.random.default_rng([preset.seed, index]))
    period = system.period
    n = sample_count(preset.t_final, period)
    n_leader = system.n_controller - len(VIEW_NAMES) * group.shape.n_followers
    every = max(1, round(1.0 / period))
    held, leader, reported = [], [], [0.0]

    def observe(k, t, xp, xc, members):
        if k > 0:  # the state held after the update at sample k - 1
            held.append(xc[0, n_leader:].copy())
            if preset.obstacle:  # the HAF leader's (y_prev, s_prev, q, phi window)
                leader.append((xc[0, 2], xc[0, 3:n_leader].mean()))
        if progress is not None and k > 0 and k % every == 0:
            progress(every * period)
            reported[0] += every * period

    result = simulate_ensemble(system, xp0[None], xc0[None], n_samples=n, observe=observe)
    views = np.array(held).reshape(len(held), group.shape.n_followers, len(VIEW_NAMES))
    mode_phi = np.array(leader).reshape(-1, 2) if leader else np.full((len(held), 2), np.nan)
    end_time = float(result.end_time[0])
    if progress is not None:
        progress(n * period - reported[0])  # the rest, also when the run stopped early
    kept = result.t <= end_time + 0.5 * period  # a stopped run's history ends where it stopped
    t = result.t[kept]
    return FormationRun(
        preset=preset,
        index=index,
        group=group,
        t=t,
        poses=group.robot_poses(result.plant[kept, 0, :], t),
        view_t=result.t[: len(views)],
        views=views,
        leader_mode=mode_phi[:, 0],
        leader_phi=mode_phi[:, 1],
        end_time=end_time,
        stopped=len(t) < len(result.t),
    )
