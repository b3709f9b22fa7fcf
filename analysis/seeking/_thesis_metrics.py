"""Section 3-3 characteristics computed from the *mean trajectory*, as the thesis's figures suggest.

Every Appendix A figure has a panel "(c) Mean trajectory with standard
deviation", and every printed path length (4.08–4.14 m) is below the length
travelled by any path from (3, 3) into the 0.1 m circle (3√2 − 0.1 = 4.143 m).
A length computed on the mean of the runs, whose loops average out, can be
that short; the length of a run cannot. This module computes that reading
beside :mod:`analysis.metrics`:

* the runs are aligned in time (all runs of a preset share their sample
  times) and averaged: ``m(t) = mean_i r_i(t)``;
* *mean-path length*: the length of the polyline ``m(t)`` from the start to
  its first sample inside the ``radius`` disc around the source (the whole
  horizon when the mean never enters it), or (``until="mean-time"``) to the
  mean of the runs' own arrival times, where the mean trajectory can still be
  outside the disc;
* *consistency*: the maximum over the same time span of the standard
  deviation of the runs about ``m(t)``, radial (``sqrt(var_x + var_y)``, as
  :func:`analysis.metrics.path_consistency`) or per axis (the larger of the
  two coordinates' standard deviations, the band a plot of ``m(t) ± s(t)``
  per coordinate shows).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from analysis.metrics import RADIUS, distance_to_source, path_length, time_to_source

__all__ = ["ThesisWayMetrics", "mean_trajectory", "thesis_way_metrics"]

Deviation = Literal["radial", "axis"]
Until = Literal["mean-entry", "mean-time"]


def mean_trajectory(runs: Sequence) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Time-aligned mean of the runs' positions and their spread about it.

    Parameters
    ----------
    runs : sequence of (t, positions)
        At least one run; every run has the same sample times ``t`` (n,) and
        positions (n, 2) or poses (n, 3).

    Returns
    -------
    t : ndarray, shape (n,)
    mean : ndarray, shape (n, 2)
        ``m(t) = mean_i r_i(t)``.
    std : ndarray, shape (n, 2)
        Population standard deviation of each coordinate across the runs.

    Examples
    --------
    >>> t = np.array([0.0, 1.0])
    >>> runs = [(t, np.array([[0.0, 0.0], [1.0, 1.0]])), (t, np.array([[0.0, 0.0], [1.0, -1.0]]))]
    >>> _, m, s = mean_trajectory(runs)
    >>> m.tolist(), s.tolist()
    ([[0.0, 0.0], [1.0, 0.0]], [[0.0, 0.0], [0.0, 1.0]])
    """
    if len(runs) == 0:
        raise ValueError("runs must hold at least one (t, positions) pair, got none")
    t = np.asarray(runs[0][0], dtype=float)
    stack = []
    for i, (ti, positions) in enumerate(runs):
        ti, positions = np.asarray(ti, dtype=float), np.asarray(positions, dtype=float)
        if ti.shape != t.shape or not np.array_equal(ti, t):
            raise ValueError(
                f"runs must share their sample times; run {i} has {ti.size} samples "
                f"differing from run 0's {t.size}"
            )
        if positions.ndim != 2 or positions.shape[0] != t.size or positions.shape[1] < 2:
            raise ValueError(
                f"positions of run {i} must have shape ({t.size}, 2), got {positions.shape}"
            )
        stack.append(positions[:, :2])
    positions = np.stack(stack)
    return t, positions.mean(axis=0), positions.std(axis=0)


@dataclass(frozen=True)
class ThesisWayMetrics:
    """Characteristics of the mean trajectory (see the module docstring).

    Attributes
    ----------
    mean_path_length : float
        Length of the mean trajectory to its first entry into the disc [m]
        (to the horizon when it never enters).
    mean_arrival_time : float or None
        When the mean trajectory enters the disc [s] (first sample inside).
    consistency : float
        Maximum standard deviation about the mean over that span [m].
    """

    mean_path_length: float
    mean_arrival_time: float | None
    consistency: float


def thesis_way_metrics(
    runs: Sequence,
    source,
    *,
    radius: float = RADIUS,
    deviation: Deviation = "radial",
    until: Until = "mean-entry",
) -> ThesisWayMetrics:
    """Mean-path length and consistency of the time-aligned mean trajectory.

    Parameters
    ----------
    runs : sequence of (t, positions)
        As in :func:`mean_trajectory`.
    source : (float, float)
    radius : float
        Arrival radius [m], > 0; default 0.1 (Section 3-3).
    deviation : {"radial", "axis"}
        ``sqrt(var_x + var_y)`` or ``max(std_x, std_y)``.
    until : {"mean-entry", "mean-time"}
        End of the span: the mean trajectory's first sample inside the disc, or
        the last sample at or before the mean of the runs' first arrival times
        (runs that never arrive count with the horizon, the last sample time).

    Returns
    -------
    ThesisWayMetrics

    Examples
    --------
    Two runs from (3, 4) that swerve 0.5 m to either side of the straight line
    to the source: their mean is that line, 5 m long to its first sample
    inside the disc (the source itself here), while each run is longer.

    >>> t = np.arange(3.0)
    >>> left = np.array([[3.0, 4.0], [1.9, 1.7], [0.0, 0.0]])
    >>> right = np.array([[3.0, 4.0], [1.1, 2.3], [0.0, 0.0]])
    >>> m = thesis_way_metrics([(t, left), (t, right)], (0.0, 0.0))
    >>> round(m.mean_path_length, 9), m.mean_arrival_time, round(m.consistency, 9)
    (5.0, 2.0, 0.5)
    """
    if until not in ("mean-entry", "mean-time"):
        raise ValueError(f"until must be 'mean-entry' or 'mean-time', got {until!r}")
    if not radius > 0:
        raise ValueError(f"radius must be > 0, got {radius!r}")
    if deviation not in ("radial", "axis"):
        raise ValueError(f"deviation must be 'radial' or 'axis', got {deviation!r}")
    t, mean, std = mean_trajectory(runs)
    inside = np.flatnonzero(distance_to_source(mean, source) <= radius)
    end = int(inside[0]) + 1 if inside.size else t.size
    if until == "mean-time":
        arrivals = [time_to_source(t, p, source, radius=radius) for _, p in runs]
        mean_time = np.mean([t[-1] if a is None else a for a in arrivals])
        end = max(int(np.searchsorted(t, mean_time, side="right")), 1)
    spread = np.hypot(std[:end, 0], std[:end, 1]) if deviation == "radial" else std[:end].max(1)
    return ThesisWayMetrics(
        mean_path_length=path_length(mean[:end]),
        mean_arrival_time=float(t[inside[0]]) if inside.size else None,
        consistency=float(spread.max()),
    )
