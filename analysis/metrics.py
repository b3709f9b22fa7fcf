"""Performance metrics of thesis Section 3-3, on sampled trajectories.

Section 3-3 defines, over 10 runs of a configuration: the time to reach the
source within 0.1 m (mean over runs), the path length travelled to that point
(mean), the consistency of the paths (maximum standard deviation of the
trajectories) and the convergence around the source (maximum distance the
vehicle "overshoots" after reaching 0.1 m).  The per-run quantities are
computed here from a run's sample times ``t`` (n,) and positions (n, 2):

* Arrival is located exactly on the sampled polyline: the first segment that
  enters the disc of radius ``radius`` is intersected with the circle and the
  time is interpolated linearly along that segment.
* Convergence is ``max |r(t) - r*|`` over ``t >= t_arrival``; the distance at
  the arrival instant is ``radius``, so convergence >= ``radius``.  (The
  thesis's numbers, 0.113 m to 0.784 m, are all above 0.1 m, consistent with a
  maximum *distance* rather than a distance *beyond* 0.1 m.)
* Path consistency aligns the runs (see :func:`path_consistency`) and takes the
  maximum over the aligned samples of the standard deviation of the position
  across runs, ``sqrt(var_x + var_y)``.

All functions are pure and take numpy arrays; ``positions`` may also be poses
``(n, 3)``, of which the first two columns are used.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = [
    "RADIUS",
    "ROSBOT_FOOTPRINT",
    "EnsembleMetrics",
    "Outcome",
    "RunMetrics",
    "classify_outcome",
    "convergence",
    "distance_to_source",
    "ensemble_metrics",
    "final_distance",
    "first_contact",
    "footprint_clearance",
    "path_consistency",
    "path_length",
    "path_length_to_source",
    "run_metrics",
    "time_to_source",
]

#: Arrival radius of Section 3-3 [m].
RADIUS = 0.1
#: The ROSbot 2.0's footprint [m]: length along its heading, width across it (235 x 200 mm).
ROSBOT_FOOTPRINT = (0.235, 0.200)


class Outcome(enum.Enum):
    """How a run ended.

    ``REACHED``: came within ``radius`` of the source at some time.
    ``TIMEOUT``: did not, but was still making progress at the end of the horizon.
    ``STUCK``: did not, and made no progress toward the source during the final
    window (see :func:`classify_outcome`).
    ``CRASHED``: the robot's footprint touched an obstacle (Chapter 4;
    :func:`first_contact`, :func:`footprint_clearance`).
    """

    REACHED = "reached"
    TIMEOUT = "timeout"
    STUCK = "stuck"
    CRASHED = "crashed"


def _check_run(t, positions):
    t = np.asarray(t, dtype=float)
    positions = np.asarray(positions, dtype=float)
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"`t` must be a non-empty 1-D array, got shape {t.shape}")
    if positions.ndim != 2 or positions.shape[0] != t.size or positions.shape[1] < 2:
        raise ValueError(
            f"`positions` must have shape ({t.size}, 2) to match `t`, got {positions.shape}"
        )
    if np.any(np.diff(t) < 0):
        raise ValueError("`t` must be non-decreasing")
    return t, positions[:, :2]


def distance_to_source(positions, source):
    """Distance of each position to the source, ``|r - r*|``.

    Parameters
    ----------
    positions : array_like, shape (..., 2)
    source : (float, float)

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> distance_to_source([[3.0, 4.0]], (0.0, 0.0)).tolist()
    [5.0]
    """
    positions = np.asarray(positions, dtype=float)
    return np.hypot(positions[..., 0] - source[0], positions[..., 1] - source[1])


@dataclass(frozen=True)
class _Arrival:
    index: int  # first sample at or inside the disc
    fraction: float  # where along segment (index-1, index) the circle is crossed
    time: float
    point: np.ndarray


def _arrival(t, positions, source, radius) -> _Arrival | None:
    """First entry into the disc, located exactly on the polyline of the samples."""
    d = distance_to_source(positions, source)
    inside = np.flatnonzero(d <= radius)
    if inside.size == 0:
        return None
    k = int(inside[0])
    if k == 0:
        return _Arrival(0, 1.0, float(t[0]), positions[0])
    start, step = positions[k - 1] - np.asarray(source), positions[k] - positions[k - 1]
    a = float(step @ step)
    b = 2.0 * float(start @ step)
    c = float(start @ start) - radius * radius  # > 0: sample k-1 is outside
    s = (-b - math.sqrt(max(b * b - 4.0 * a * c, 0.0))) / (2.0 * a)
    s = min(max(s, 0.0), 1.0)
    time = float(t[k - 1] + s * (t[k] - t[k - 1]))
    return _Arrival(k, s, time, positions[k - 1] + s * step)


def _truncated_at_arrival(t, positions, arrival):
    """Samples up to the arrival instant, the arrival point appended."""
    if arrival is None:
        return t, positions
    k = arrival.index
    return (
        np.append(t[:k], arrival.time),
        np.concatenate([positions[:k], arrival.point[None, :]]),
    )


def time_to_source(t, positions, source, *, radius=RADIUS):
    """First time the position is within ``radius`` of the source (Section 3-3), or None.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    positions : array_like, shape (n, 2)
    source : (float, float)
    radius : float
        Arrival radius [m]; 0.1 in the thesis.

    Returns
    -------
    float or None
        Arrival time, exact for the polyline through the samples traversed at
        constant speed between samples; None if the run never arrives.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 11)
    >>> time_to_source(t, np.c_[1.0 - 0.1 * t, 0.0 * t], (0.0, 0.0))
    9.0
    """
    t, positions = _check_run(t, positions)
    arrival = _arrival(t, positions, source, radius)
    return None if arrival is None else arrival.time


def path_length(positions):
    """Length of the polyline through the positions.

    Examples
    --------
    >>> path_length([[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]])
    6.0
    """
    positions = np.asarray(positions, dtype=float)[:, :2]
    return float(np.hypot(*np.diff(positions, axis=0).T).sum())


def path_length_to_source(t, positions, source, *, radius=RADIUS):
    """Distance travelled until first arriving within ``radius`` (Section 3-3), or None.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    positions : array_like, shape (n, 2)
        Positions of the vehicle (or poses ``(n, 3)``; the first two columns are used).
    source : (float, float)
        Source position ``r*``.
    radius : float
        Arrival radius [m]; default :data:`RADIUS` (0.1, the thesis's).

    Returns
    -------
    float or None
        Length [m] of the polyline through the samples up to the arrival point
        (located as in :func:`time_to_source`); None if the run never arrives.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 11)
    >>> round(path_length_to_source(t, np.c_[1.0 - 0.1 * t, 0.0 * t], (0.0, 0.0)), 12)
    0.9
    """
    t, positions = _check_run(t, positions)
    arrival = _arrival(t, positions, source, radius)
    if arrival is None:
        return None
    return path_length(_truncated_at_arrival(t, positions, arrival)[1])


def convergence(t, positions, source, *, radius=RADIUS):
    """Maximum distance to the source after first arriving within ``radius`` (Section 3-3).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    positions : array_like, shape (n, 2)
        Positions of the vehicle (or poses ``(n, 3)``; the first two columns are used).
    source : (float, float)
        Source position ``r*``.
    radius : float
        Arrival radius [m]; default :data:`RADIUS` (0.1, the thesis's).

    Returns
    -------
    float or None
        ``max(radius, max of |r - r*| over samples after arrival)``; None if the
        run never arrives.
    """
    t, positions = _check_run(t, positions)
    arrival = _arrival(t, positions, source, radius)
    if arrival is None:
        return None
    return max(radius, float(distance_to_source(positions[arrival.index :], source).max()))


def final_distance(positions, source):
    """Distance to the source at the last sample.

    Parameters
    ----------
    positions : array_like, shape (n, 2)
        Positions of the vehicle (or poses ``(n, 3)``); only the last row is used.
    source : (float, float)
        Source position ``r*``.

    Returns
    -------
    float
        ``|r(t_n) - r*|`` [m].

    Examples
    --------
    >>> final_distance([[0.0, 0.0], [3.0, 4.0]], (0.0, 0.0))
    5.0
    """
    return float(distance_to_source(np.asarray(positions, dtype=float)[-1], source))


def classify_outcome(
    t, positions, source, *, radius=RADIUS, stuck_window=30.0, stuck_progress=0.05
):
    """Outcome of a run: reached, stuck or timeout.

    A run that never arrives is ``STUCK`` when, during the final
    ``stuck_window`` seconds, its closest approach to the source improved by
    less than ``stuck_progress`` metres on the closest approach before that
    window ("no progress"): e.g. halted, or circling at a fixed distance.
    Otherwise it is ``TIMEOUT``.  Runs shorter than ``stuck_window`` are never
    stuck.

    Parameters
    ----------
    t, positions, source, radius
        As in :func:`time_to_source`.
    stuck_window : float
        Length of the final window [s], > 0.
    stuck_progress : float
        Improvement of the closest approach [m] that counts as progress, >= 0.

    Returns
    -------
    Outcome
    """
    if not stuck_window > 0.0:
        raise ValueError(f"stuck_window must be > 0, got {stuck_window!r}")
    if not stuck_progress >= 0.0:
        raise ValueError(f"stuck_progress must be >= 0, got {stuck_progress!r}")
    t, positions = _check_run(t, positions)
    if _arrival(t, positions, source, radius) is not None:
        return Outcome.REACHED
    d = distance_to_source(positions, source)
    recent = t >= t[-1] - stuck_window
    if recent.all():
        return Outcome.TIMEOUT
    progress = d[~recent].min() - d[recent].min()
    return Outcome.STUCK if progress < stuck_progress else Outcome.TIMEOUT


Alignment = Literal["arc-length", "time-fraction", "time"]


def _aligned_samples(t, positions, alignment, grid):
    if alignment == "arc-length":
        u = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(positions, axis=0).T))])
        total = u[-1]
        u = u / total if total > 0 else np.zeros_like(u)
    elif alignment == "time-fraction":
        span = t[-1] - t[0]
        u = (t - t[0]) / span if span > 0 else np.zeros_like(t)
    else:
        u = t - t[0]
    return np.stack([np.interp(grid, u, positions[:, i]) for i in (0, 1)], axis=-1)


def path_consistency(
    runs: Sequence,
    source,
    *,
    radius=RADIUS,
    alignment: Alignment = "arc-length",
    n_samples: int = 201,
    ddof: int = 0,
):
    """Maximum standard deviation of the runs' trajectories (Section 3-3, "path consistency").

    Each run is cut at its first arrival within ``radius`` (the thesis measures
    "the trajectories ... to reach the source within 0.1 m"); a run that never
    arrives is used whole.  The runs are then aligned by a parameter ``u`` and
    resampled at ``n_samples`` common values of it:

    * ``"arc-length"`` (default): ``u`` is the fraction of the run's path length
      travelled, so samples compare the same stage of each path regardless of
      speed;
    * ``"time-fraction"``: ``u`` is the fraction of the run's duration;
    * ``"time"``: absolute time from the start, over the duration of the
      shortest run.

    At each sample the standard deviation of the position across runs is
    ``sqrt(sum_k |p_k - mean p|^2 / (n_runs - ddof))`` (= ``sqrt(var_x + var_y)``);
    the result is its maximum over the samples.

    Parameters
    ----------
    runs : sequence of (t, positions)
        At least two runs.
    source : (float, float)
    radius : float
    alignment : {"arc-length", "time-fraction", "time"}
    n_samples : int
        Number of aligned samples, >= 2.
    ddof : int
        Delta degrees of freedom of the standard deviation (0: population).

    Returns
    -------
    float
        Path consistency [m].

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 11)
    >>> runs = [(t, np.c_[t, 0 * t + dy]) for dy in (-0.5, 0.5)]
    >>> path_consistency(runs, (5.0, 5.0))
    0.5
    """
    if alignment not in ("arc-length", "time-fraction", "time"):
        raise ValueError(
            f"alignment must be 'arc-length', 'time-fraction' or 'time', got {alignment!r}"
        )
    if len(runs) < 2:
        raise ValueError(f"path consistency needs at least 2 runs, got {len(runs)}")
    if n_samples < 2:
        raise ValueError(f"n_samples must be >= 2, got {n_samples!r}")
    cut = []
    for t, positions in runs:
        t, positions = _check_run(t, positions)
        cut.append(_truncated_at_arrival(t, positions, _arrival(t, positions, source, radius)))
    end = min(t[-1] - t[0] for t, _ in cut) if alignment == "time" else 1.0
    grid = np.linspace(0.0, end, n_samples)
    samples = np.stack([_aligned_samples(t, p, alignment, grid) for t, p in cut])
    deviation = samples - samples.mean(axis=0)
    variance = np.einsum("kij,kij->i", deviation, deviation) / (len(cut) - ddof)
    return float(np.sqrt(variance.max()))


@dataclass(frozen=True)
class RunMetrics:
    """Section 3-3 metrics of one run (None where the run never arrived).

    Attributes
    ----------
    time_to_source : float or None
    path_length : float or None
        Path length to the arrival point.
    convergence : float or None
    final_distance : float
    total_path_length : float
    outcome : Outcome
    """

    time_to_source: float | None
    path_length: float | None
    convergence: float | None
    final_distance: float
    total_path_length: float
    outcome: Outcome


def run_metrics(t, positions, source, *, radius=RADIUS, stuck_window=30.0, stuck_progress=0.05):
    """All per-run metrics of Section 3-3 (see the module docstring).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, non-decreasing.
    positions : array_like, shape (n, 2)
        Positions of the vehicle (or poses ``(n, 3)``; the first two columns are used).
    source : (float, float)
        Source position ``r*``.
    radius : float
        Arrival radius [m]; default :data:`RADIUS` (0.1, the thesis's).
    stuck_window : float
        Final window [s] of :func:`classify_outcome`; default 30.
    stuck_progress : float
        Progress [m] that :func:`classify_outcome` requires in that window;
        default 0.05.

    Returns
    -------
    RunMetrics
        Time to source, path length to source and convergence (None if the
        run never arrives), final distance, total path length and outcome.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 101)
    >>> m = run_metrics(t, np.c_[1.0 - 0.1 * t, 0.0 * t], (0.0, 0.0))
    >>> round(m.time_to_source, 12), round(m.path_length, 12), m.outcome.value
    (9.0, 0.9, 'reached')
    """
    t, positions = _check_run(t, positions)
    return RunMetrics(
        time_to_source=time_to_source(t, positions, source, radius=radius),
        path_length=path_length_to_source(t, positions, source, radius=radius),
        convergence=convergence(t, positions, source, radius=radius),
        final_distance=final_distance(positions, source),
        total_path_length=path_length(positions),
        outcome=classify_outcome(
            t,
            positions,
            source,
            radius=radius,
            stuck_window=stuck_window,
            stuck_progress=stuck_progress,
        ),
    )


@dataclass(frozen=True)
class EnsembleMetrics:
    """Section 3-3 characteristics of a configuration's runs, as the thesis tabulates them.

    Attributes
    ----------
    time_to_source : float or None
        Mean over the runs that arrived (None if none did).
    path_length : float or None
        Mean path length to arrival over the runs that arrived.
    path_consistency : float or None
        :func:`path_consistency` over all runs (None for a single run).
    convergence : float or None
        Maximum (or mean, see ``convergence_aggregate``) of the arrived runs' convergence.
    final_distance : float
        Mean final distance over all runs.
    n_reached : int
    runs : tuple of RunMetrics
    """

    time_to_source: float | None
    path_length: float | None
    path_consistency: float | None
    convergence: float | None
    final_distance: float
    n_reached: int
    runs: tuple[RunMetrics, ...]


def ensemble_metrics(
    runs: Sequence,
    source,
    *,
    radius=RADIUS,
    alignment: Alignment = "arc-length",
    convergence_aggregate: Literal["max", "mean"] = "max",
    stuck_window=30.0,
    stuck_progress=0.05,
):
    """Section 3-3 characteristics over several runs.

    Time to source and path length are means over the runs that arrived ("on
    average", Section 3-3).  Convergence is the per-run maximum distance after
    arrival, aggregated over the arrived runs by ``convergence_aggregate``:
    ``"max"`` (default; the thesis calls it "the maximum distance") or ``"mean"``.

    Parameters
    ----------
    runs : sequence of (t, positions)
    source : (float, float)
    radius, alignment
        See :func:`path_consistency`.
    convergence_aggregate : {"max", "mean"}
    stuck_window, stuck_progress
        See :func:`classify_outcome`.

    Returns
    -------
    EnsembleMetrics
    """
    if convergence_aggregate not in ("max", "mean"):
        raise ValueError(
            f"convergence_aggregate must be 'max' or 'mean', got {convergence_aggregate!r}"
        )
    per_run = tuple(
        run_metrics(
            t,
            p,
            source,
            radius=radius,
            stuck_window=stuck_window,
            stuck_progress=stuck_progress,
        )
        for t, p in runs
    )
    arrived = [m for m in per_run if m.time_to_source is not None]
    aggregate = max if convergence_aggregate == "max" else (lambda xs: sum(xs) / len(xs))
    return EnsembleMetrics(
        time_to_source=float(np.mean([m.time_to_source for m in arrived])) if arrived else None,
        path_length=float(np.mean([m.path_length for m in arrived])) if arrived else None,
        path_consistency=(
            path_consistency(runs, source, radius=radius, alignment=alignment)
            if len(per_run) >= 2
            else None
        ),
        convergence=aggregate([m.convergence for m in arrived]) if arrived else None,
        final_distance=float(np.mean([m.final_distance for m in per_run])),
        n_reached=len(arrived),
        runs=per_run,
    )


def footprint_clearance(poses, center, radius, *, footprint=ROSBOT_FOOTPRINT):
    """Signed distance from the robot's rectangular footprint to a circular obstacle.

    The footprint is the rectangle ``length x width`` centred on the robot's
    centre ``(x, y)``, its length along the heading ``theta`` (the pose's own
    orientation at each sample). The value is the rectangle's exact signed
    distance function at the circle's centre minus the radius: the gap between
    the two shapes where they are apart, negative where they overlap (then a
    measure of the depth). Contact is ``clearance <= 0``.

    Parameters
    ----------
    poses : array_like, shape (..., 3)
        ``(x, y, theta)`` of the robot.
    center : (float, float)
        The obstacle's centre.
    radius : float
        Its radius [m].
    footprint : (float, float)
        ``(length, width)`` [m]; default :data:`ROSBOT_FOOTPRINT`.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    Heading at the obstacle the gap is from the front face (half length
    0.1175 m); side on, from the side face (half width 0.1 m):

    >>> footprint_clearance([[0.0, 0.0, 0.0], [0.0, 0.0, np.pi / 2]], (1.0, 0.0), 0.5).round(4)
    array([0.3825, 0.4   ])
    """
    poses = np.asarray(poses, dtype=float)
    if poses.shape[-1] != 3:
        raise ValueError(f"`poses` must have shape (..., 3) = (x, y, theta), got {poses.shape}")
    length, width = footprint
    if not (length > 0 and width > 0):
        raise ValueError(f"`footprint` must be two lengths > 0, got {footprint!r}")
    dx, dy = center[0] - poses[..., 0], center[1] - poses[..., 1]
    c, s = np.cos(poses[..., 2]), np.sin(poses[..., 2])
    along, across = c * dx + s * dy, -s * dx + c * dy  # the centre in the robot's frame
    qx, qy = np.abs(along) - length / 2.0, np.abs(across) - width / 2.0
    outside = np.hypot(np.maximum(qx, 0.0), np.maximum(qy, 0.0))
    inside = np.minimum(np.maximum(qx, qy), 0.0)
    return outside + inside - radius


def first_contact(clearance) -> int | None:
    """Index of the first sample whose clearance is <= 0 (contact), or None.

    Parameters
    ----------
    clearance : array_like, shape (n,)
        E.g. :func:`footprint_clearance` along a run.

    Examples
    --------
    >>> first_contact([0.3, 0.1, -0.02, 0.4]), first_contact([0.3, 0.2])
    (2, None)
    """
    hits = np.flatnonzero(np.asarray(clearance, dtype=float) <= 0.0)
    return int(hits[0]) if hits.size else None
