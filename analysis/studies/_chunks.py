"""One chunk of a study: its members run, and one row of results each.

Columns of a chunk's table (the members' columns of
:meth:`~analysis.studies.StudyConfig.members`, then):

=====================  =========================================================
``outcome``            ``crashed`` (the clearance reached 0 at a sample),
                       else ``reached`` (within 0.1 m of the source), else
                       ``stuck`` or ``timeout``
                       (:func:`analysis.metrics.classify_outcome`)
``time_to_source``     first arrival within 0.1 m [s], interpolated on the
                       segment between samples as
                       :func:`analysis.metrics.time_to_source`;
                       NaN if never
``min_clearance``      smallest clearance to the obstacle over the samples [m]
                       (:func:`~analysis.studies._clearance.clearance`); NaN
                       for a model without an obstacle
``mode_switches``      changes of the mode ``q`` between samples (between
                       the points of the arc under ``simulate``); NaN for a model
                       without modes
``final_distance``     distance to the source at the end [m]
``x_final``            the final pose (``theta_final`` NaN without a heading)
``y_final``
``theta_final``
``end_time``           when the member stopped [s] (the horizon unless it
                       left the model's domain or became NaN)
``termination_cause``  the engine's cause (a :class:`hybrid.TerminationCause` name)
=====================  =========================================================

The ensemble engine's running quantities are kept by :class:`_Tracker`, its
``observe`` hook: nothing of the trajectories is stored.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd

from analysis.metrics import RADIUS, Outcome, classify_outcome, time_to_source
from analysis.seeking import sample_count
from analysis.studies._clearance import clearance
from analysis.studies._config import StudyConfig
from analysis.studies._models import (
    BasinModel,
    get_basin_model,
    sensing_model,
    with_default_sensing,
)
from hybrid import MemberStreams, simulate, simulate_ensemble

__all__ = ["RESULT_COLUMNS", "run_chunk"]

#: The result columns every chunk has, after the members' columns.
RESULT_COLUMNS = (
    "outcome",
    "time_to_source",
    "min_clearance",
    "mode_switches",
    "final_distance",
    "x_final",
    "y_final",
    "theta_final",
    "end_time",
    "termination_cause",
)
#: Closest-approach improvement [m] that counts as progress in the stuck window.
STUCK_PROGRESS = 0.05


class _OffsetStreams(MemberStreams):
    """The study's noise streams seen from a chunk: the chunk's member ``i`` is stream
    ``offset + i`` (the engine numbers a chunk's members from 0)."""

    def __init__(self, seed: np.random.SeedSequence, offset: int) -> None:
        super().__init__(seed)
        self._offset = offset

    def select(self, members):
        return super().select(np.asarray(members, dtype=int) + self._offset)


class _Tracker:
    """Running metrics of a batch, updated at every sample (the ensemble's ``observe``)."""

    def __init__(self, model: BasinModel, n: int, t_last: float) -> None:
        self.model, self.source = model, np.asarray(model.source, dtype=float)
        self.window_start = t_last - model.stuck_window
        self.short = self.window_start <= 0.0  # every sample in the window: never stuck
        self.previous = np.full((n, 2), np.nan)
        self.t_previous = 0.0
        self.arrival = np.full(n, np.nan)
        self.before = np.full(n, np.inf)  # closest approach before the stuck window
        self.recent = np.full(n, np.inf)  # ... and in it
        self.min_clearance = np.full(n, np.inf if model.obstacle else np.nan)
        self.switches = np.zeros(n) if model.mode_index is not None else np.full(n, np.nan)
        self.q = np.full(n, np.nan)

    def __call__(self, k, t, xp, xc, members) -> None:
        offset = xp[:, :2] - self.source
        d = np.hypot(offset[:, 0], offset[:, 1])
        new = (d <= RADIUS) & np.isnan(self.arrival[members])
        if new.any():
            self.arrival[members[new]] = t if k == 0 else self._crossing(new, xp, members, t)
        closest = self.recent if t >= self.window_start else self.before
        closest[members] = np.minimum(closest[members], d)
        if self.model.obstacle is not None:
            self._clearance(xp, members)
        if self.model.mode_index is not None:
            q = xc[:, self.model.mode_index]
            if k:
                self.switches[members] += q != self.q[members]
            self.q[members] = q
        self.previous[members] = xp[:, :2]
        self.t_previous = t

    def _clearance(self, xp, members) -> None:
        """Lower the smallest clearance where it can drop: the footprint lies within
        ``reach`` (its half diagonal) of the pose, so the clearance is at least the centre's
        distance minus ``radius + reach``; members whose bound is not below their minimum
        are skipped (the same minimum, less work far from the obstacle)."""
        o, footprint = self.model.obstacle, self.model.footprint
        reach = 0.0 if footprint is None else 0.5 * math.hypot(*footprint)
        bound = np.hypot(xp[:, 0] - o.center[0], xp[:, 1] - o.center[1]) - (o.radius + reach)
        near = np.flatnonzero(bound < self.min_clearance[members])
        if near.size:
            gap = clearance(xp[near], o.center, o.radius, footprint)
            index = members[near]
            self.min_clearance[index] = np.minimum(self.min_clearance[index], gap)

    def _crossing(self, new, xp, members, t):
        """Where the segment from the previous sample enters the disc (metrics' rule)."""
        start = self.previous[members[new]] - self.source
        step = xp[new, :2] - self.previous[members[new]]
        a = np.einsum("ij,ij->i", step, step)
        b = 2.0 * np.einsum("ij,ij->i", start, step)
        c = np.einsum("ij,ij->i", start, start) - RADIUS * RADIUS
        s = (-b - np.sqrt(np.maximum(b * b - 4.0 * a * c, 0.0))) / (2.0 * a)
        s = np.clip(s, 0.0, 1.0)
        return self.t_previous + s * (t - self.t_previous)

    def outcomes(self) -> list[str]:
        stuck = ~self.short & (self.before - self.recent < STUCK_PROGRESS)
        outcome = np.where(stuck, Outcome.STUCK.value, Outcome.TIMEOUT.value).astype(object)
        outcome[~np.isnan(self.arrival)] = Outcome.REACHED.value
        outcome[self.min_clearance <= 0.0] = Outcome.CRASHED.value
        return list(outcome)


def _ensemble(model, members, values, streams, config):
    sensing = sensing_model(config)
    system = model.build(values, streams, config.backend, sensing)
    starts = members[["x0", "y0", "theta0"]].to_numpy()
    plant0, controller0 = model.initial(system, starts, values, sensing)
    n_samples = sample_count(config.t_final, system.period)
    tracker = _Tracker(model, len(members), n_samples * system.period)
    result = simulate_ensemble(
        system,
        plant0,
        controller0,
        n_samples=n_samples,
        record_every=None,
        observe=tracker,
        streams=streams,
    )
    final = result.plant_final
    return {
        "outcome": tracker.outcomes(),
        "time_to_source": tracker.arrival,
        "min_clearance": tracker.min_clearance,
        "mode_switches": tracker.switches,
        "x_final": final[:, 0],
        "y_final": final[:, 1],
        "theta_final": final[:, 2] if model.heading else np.full(len(final), np.nan),
        "end_time": result.end_time,
        "termination_cause": [cause.name for cause in result.termination_cause],
    }


def _simulate(model, members, values, config):
    sensing = sensing_model(config)
    system = model.build(values, None, config.backend, sensing)
    starts = members[["x0", "y0", "theta0"]].to_numpy()
    rows = {key: [] for key in RESULT_COLUMNS if key != "final_distance"}
    for x0 in model.initial(system, starts, values, sensing):
        arc = simulate(system, x0, (0.0, config.t_final), model.j_max, max_step=model.max_step)
        t, xy = arc.t, arc.x[:, :2]
        arrival = time_to_source(t, xy, model.source)
        gap = math.nan
        if model.obstacle is not None:
            o = model.obstacle
            poses = arc.x[:, :3] if model.footprint is not None else xy
            gap = float(np.min(clearance(poses, o.center, o.radius, model.footprint)))
        if gap <= 0.0:
            outcome = Outcome.CRASHED.value
        else:
            outcome = classify_outcome(
                t, xy, model.source, stuck_window=model.stuck_window, stuck_progress=STUCK_PROGRESS
            ).value
        switches = math.nan
        if model.mode_index is not None:
            switches = float(np.count_nonzero(np.diff(arc.x[:, model.mode_index]) != 0))
        rows["outcome"].append(outcome)
        rows["time_to_source"].append(math.nan if arrival is None else arrival)
        rows["min_clearance"].append(gap)
        rows["mode_switches"].append(switches)
        rows["x_final"].append(arc.x[-1, 0])
        rows["y_final"].append(arc.x[-1, 1])
        rows["theta_final"].append(arc.x[-1, 2] if model.heading else math.nan)
        rows["end_time"].append(arc.t[-1])
        rows["termination_cause"].append(arc.termination_cause.name)
    return rows


def run_chunk(
    config: StudyConfig, index: int, models: Mapping[str, BasinModel] | None = None
) -> pd.DataFrame:
    """Run chunk ``index`` of ``config``: its members' table with the result columns.

    Parameters
    ----------
    config : StudyConfig
        The study.
    index : int
        The chunk, ``0 <= index < config.n_chunks``.
    models : Mapping[str, BasinModel], optional
        Where ``config.model`` is looked up; default
        :func:`analysis.studies.basin_models`.

    Returns
    -------
    pandas.DataFrame
        One row per member of the chunk, in member order (module docstring).

    Examples
    --------
    >>> c = StudyConfig("fig3-8", region=(1.0, 2.0, 1.0, 1.0), grid=(2, 1), t_final=1.0)
    >>> run_chunk(c, 0)[["x0", "outcome", "mode_switches"]]
        x0  outcome  mode_switches
    0  1.0  timeout            NaN
    1  2.0  timeout            NaN
    """
    model = get_basin_model(config.model, models, config.reading)
    config = with_default_sensing(config, model)
    point, first, _ = config.chunk(index)
    members = config.chunk_members(index, model.source)
    values = config.points[point]
    if model.engine == "ensemble":
        noisy = values["noise_std"] > 0 or model.sensing_noise(config.sensing)
        streams = _OffsetStreams(config.seeds()[1], first) if noisy else None
        columns = _ensemble(model, members, values, streams, config)
    else:
        columns = _simulate(model, members, values, config)
    x, y = np.asarray(columns["x_final"], float), np.asarray(columns["y_final"], float)
    columns["final_distance"] = np.hypot(x - model.source[0], y - model.source[1])
    result = members.assign(**{key: columns[key] for key in RESULT_COLUMNS})
    if not model.heading:
        result["theta0"] = np.nan
    return result
