"""Outcomes of obstacle-avoidance runs: crash, clearance, safety region, modes; beside the thesis.

Per run (:func:`avoidance_metrics`):

* ``crashed``: the ROSbot's footprint (:data:`analysis.metrics.ROSBOT_FOOTPRINT`,
  235 x 200 mm, its length along the heading of each sample) touches the
  obstacle at a sample (:func:`analysis.metrics.footprint_clearance`); the
  point mass crashes when its point does. The run is cut at the first contact
  (a kinematic model would drive on through the obstacle), and the Section 3-3
  metrics are those of the cut run. Otherwise the outcome is Chapter 3's
  (reached, stuck, timeout; :func:`analysis.metrics.classify_outcome`).
* ``min_clearance``: the smallest footprint clearance [m] (<= 0: contact).
* ``safety_clearance``: the smallest signed distance [m] from the robot's
  centre to the law's safety region (the APF's disc of radius ``r + h_apf``
  or its diamond; the HAF's virtual box, corner towards the robot); < 0 means
  it entered it (``entered_safety_region``, Fig. B-4's count). None without
  avoidance.
* ``mode_switches`` and ``time_in_mode`` [s] of the HAF's ``q``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from analysis.metrics import (
    Outcome,
    RunMetrics,
    first_contact,
    footprint_clearance,
    run_metrics,
)
from models.avoidance import MODE_NAMES, AvoidancePreset, apf_clearance, box_clearance

__all__ = [
    "AvoidanceMetrics",
    "avoidance_metrics",
    "failed",
    "mode_switches",
    "outcome_table",
    "safety_clearance",
    "summary",
    "time_in_mode",
]

#: Final window [s] of the stuck test (Chapter 3's), at most a quarter of the horizon.
STUCK_WINDOW = 30.0


@dataclass(frozen=True)
class AvoidanceMetrics:
    """Outcome and metrics of one run (module docstring).

    Attributes
    ----------
    outcome : Outcome
    crash_time : float or None
        First contact [s].
    min_clearance : float
    safety_clearance : float or None
    mode_switches : int or None
    perimeter_switches, cross_switches : int or None
        ``mode_switches`` split into ``0 <-> q`` and ``1 <-> 2`` changes
        (:func:`mode_switch_split`).
    time_in_mode : dict or None
        Mode name to seconds.
    seeking : RunMetrics
        Section 3-3's metrics of the (cut) run.
    samples : int
        Samples of the cut run (up to and including the first contact).
    """

    outcome: Outcome
    crash_time: float | None
    min_clearance: float
    safety_clearance: float | None
    mode_switches: int | None
    perimeter_switches: int | None
    cross_switches: int | None
    time_in_mode: dict[str, float] | None
    seeking: RunMetrics
    samples: int

    @property
    def entered_safety_region(self) -> bool | None:
        """Whether the centre came inside the safety region (None without one)."""
        return None if self.safety_clearance is None else bool(self.safety_clearance < 0.0)


def safety_clearance(preset: AvoidancePreset, positions) -> np.ndarray | None:
    """Signed distance [m] of each position to the law's safety region (None for no law).

    Parameters
    ----------
    preset : AvoidancePreset
        Its law, parameters and obstacle.
    positions : array_like, shape (..., 2)
        Positions of the robot's centre (or poses; the first two columns are used).

    Returns
    -------
    ndarray, shape (...), or None

    Examples
    --------
    >>> from models.avoidance import get_avoidance_preset
    >>> float(safety_clearance(get_avoidance_preset("figB-3"), [[6.0, 3.0]])[0])
    2.0
    """
    positions = np.asarray(positions, dtype=float)[..., :2]
    c, r = np.asarray(preset.obstacle_center), preset.obstacle_radius
    if preset.law == "apf":
        return apf_clearance(positions, c, r, preset.apf).signed
    if preset.law == "haf":
        offset = positions - c
        axis = np.arctan2(offset[..., 1], offset[..., 0])
        return box_clearance(positions, c, r, preset.haf.h, axis).signed
    return None


def mode_switches(q) -> int:
    """Number of changes of the mode along a run.

    Parameters
    ----------
    q : array_like, shape (n,)
        The mode at each sample.

    Returns
    -------
    int

    Examples
    --------
    >>> mode_switches([0, 0, 1, 2, 2, 1, 0])
    4
    """
    q = np.asarray(q)
    return int(np.count_nonzero(q[1:] != q[:-1]))


def mode_switch_split(q) -> tuple[int, int]:
    """The mode's changes along a run, split: ``(0 <-> q, 1 <-> 2)``.

    A change into or out of mode 0 is Algorithm 1's perimeter test (``sqrt z``
    against ``kappa``); a change between 1 and 2 is its set or ratio test
    (Fig. 4-13b's "rapid switching between q = 1 and q = 2"). The two add up
    to :func:`mode_switches`.

    Parameters
    ----------
    q : array_like, shape (n,)
        The mode at each sample.

    Returns
    -------
    (int, int)

    Examples
    --------
    >>> mode_switch_split([0, 0, 1, 2, 2, 1, 0])
    (2, 2)
    """
    q = np.asarray(q)
    before, after = q[:-1], q[1:]
    changed = before != after
    perimeter = changed & ((before == 0) | (after == 0))
    return int(np.count_nonzero(perimeter)), int(np.count_nonzero(changed & ~perimeter))


def time_in_mode(t, q) -> dict[str, float]:
    """Seconds spent in each mode: interval ``[t_k, t_k+1)`` counts for ``q_k``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times [s].
    q : array_like, shape (n,)
        The mode at each sample.

    Returns
    -------
    dict
        Mode name (:data:`models.avoidance.MODE_NAMES`) to seconds.

    Examples
    --------
    >>> time_in_mode([0.0, 1.0, 1.5, 4.0], [0, 2, 2, 0])
    {'0': 1.0, '1': 0.0, '2': 3.0}
    """
    t, q = np.asarray(t, dtype=float), np.asarray(q)
    dt = np.diff(t)
    return {name: float(dt[q[:-1] == m].sum()) for m, name in enumerate(MODE_NAMES)}


def _clearance(preset: AvoidancePreset, poses) -> np.ndarray:
    if preset.plant == "pointmass":
        offset = poses[:, :2] - np.asarray(preset.obstacle_center)
        return np.hypot(offset[:, 0], offset[:, 1]) - preset.obstacle_radius
    return footprint_clearance(poses, preset.obstacle_center, preset.obstacle_radius)


def avoidance_metrics(preset: AvoidancePreset, t, poses, q=None) -> AvoidanceMetrics:
    """Outcome and metrics of one run of ``preset`` (module docstring).

    Parameters
    ----------
    preset : AvoidancePreset
    t : array_like, shape (n,)
        Sample times [s].
    poses : array_like, shape (n, 3)
        Poses ``(x, y, theta)``.
    q : array_like, shape (n,), optional
        The HAF's mode at each sample.

    Returns
    -------
    AvoidanceMetrics

    Examples
    --------
    Straight at the obstacle at 0.1 m/s: contact when the front face, 0.1175 m
    ahead of the centre, meets the circle of radius 0.5 about (3, 3), at
    ``(3 sqrt 2 - 0.6175) / 0.1 = 36.251 s``, first seen at the sample 36.26 s:

    >>> from models.avoidance import get_avoidance_preset
    >>> t = np.linspace(0.0, 40.0, 4001)
    >>> s = 0.1 * t / np.sqrt(2)
    >>> poses = np.c_[6.0 - s, 6.0 - s, np.full_like(t, -3 * np.pi / 4)]
    >>> m = avoidance_metrics(get_avoidance_preset("figB-1"), t, poses)
    >>> m.outcome.value, round(m.crash_time, 2)
    ('crashed', 36.26)
    """
    t, poses = np.asarray(t, dtype=float), np.asarray(poses, dtype=float)
    clearance = _clearance(preset, poses)
    contact = first_contact(clearance)
    end = len(t) if contact is None else contact + 1
    t, poses, clearance = t[:end], poses[:end], clearance[:end]
    q = None if q is None else np.asarray(q)[:end]
    window = min(STUCK_WINDOW, preset.t_final / 4.0)
    seeking = run_metrics(t, poses, preset.source, stuck_window=window)
    safety = safety_clearance(preset, poses)
    split = (None, None) if q is None else mode_switch_split(q)
    return AvoidanceMetrics(
        outcome=Outcome.CRASHED if contact is not None else seeking.outcome,
        crash_time=None if contact is None else float(t[-1]),
        min_clearance=float(clearance.min()),
        safety_clearance=None if safety is None else float(safety.min()),
        mode_switches=None if q is None else mode_switches(q),
        perimeter_switches=split[0],
        cross_switches=split[1],
        time_in_mode=None if q is None else time_in_mode(t, q),
        seeking=seeking,
        samples=end,
    )


def failed(preset: AvoidancePreset, m: AvoidanceMetrics) -> bool:
    """Whether a run fails in the way the thesis counts for ``preset`` (``reported.failure``):
    ``"crashed"``, ``"crashed or stuck"`` or ``"entered safety region"``.

    Parameters
    ----------
    preset : AvoidancePreset
    m : AvoidanceMetrics
        The run's metrics.

    Returns
    -------
    bool
    """
    failure = preset.reported.get("failure", "crashed")
    if failure == "entered safety region":
        return bool(m.entered_safety_region)
    if failure == "crashed or stuck":
        return m.outcome in (Outcome.CRASHED, Outcome.STUCK)
    return m.outcome is Outcome.CRASHED


def _mean(values) -> float | None:
    values = [v for v in values if v is not None]
    return float(np.mean(values)) if values else None


def summary(preset: AvoidancePreset, metrics: list[AvoidanceMetrics]) -> dict:
    """Counts and aggregates over the runs, for ``metrics.json``'s ``summary``.

    Parameters
    ----------
    preset : AvoidancePreset
        For the thesis's kind of failure.
    metrics : list of AvoidanceMetrics

    Returns
    -------
    dict
        ``n_runs``, ``n_<outcome>`` for each outcome, ``n_entered_safety_region``
        (None without a safety region), ``failure`` and ``n_failed`` (the
        thesis's count), ``min_clearance``, mean and largest ``mode_switches``
        (None without modes) and their split, mean ``perimeter_switches``
        (``0 <-> q``) and ``cross_switches`` (``1 <-> 2``), mean
        ``time_to_source`` over the runs that reached it.
    """
    counts = {f"n_{o.value}": sum(m.outcome is o for m in metrics) for o in Outcome}
    entered = [m.entered_safety_region for m in metrics]
    switches = [m.mode_switches for m in metrics if m.mode_switches is not None]
    crossings = [m.cross_switches for m in metrics if m.cross_switches is not None]
    return {
        "n_runs": len(metrics),
        **counts,
        "n_entered_safety_region": None if entered[0] is None else sum(entered),
        "failure": preset.reported.get("failure", "crashed"),
        "n_failed": sum(failed(preset, m) for m in metrics),
        "min_clearance": min(m.min_clearance for m in metrics),
        "mean_mode_switches": float(np.mean(switches)) if switches else None,
        "max_mode_switches": max(switches) if switches else None,
        "mean_perimeter_switches": _mean(m.perimeter_switches for m in metrics),
        "mean_cross_switches": _mean(m.cross_switches for m in metrics),
        "max_cross_switches": max(crossings) if crossings else None,
        "time_to_source": _mean(m.seeking.time_to_source for m in metrics),
    }


def _cell(value, digits=2) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "-"
    return f"{value:.{digits}f}" if isinstance(value, float) else str(value)


#: Runs listed one per line in the table; beyond, only the counts.
MAX_TABLE_RUNS = 30


def outcome_table(preset: AvoidancePreset, metrics: list[AvoidanceMetrics], context: str) -> str:
    """The runs' outcomes, then the counts beside what the thesis reports.

    Parameters
    ----------
    preset : AvoidancePreset
    metrics : list of AvoidanceMetrics
    context : str
        The model, engine and sensing, for the heading.

    Returns
    -------
    str
    """
    lines = [f"{preset.name} ({preset.figure}): {preset.description}", context, ""]
    header = (
        "run",
        "outcome",
        "clearance [m]",
        "safety [m]",
        "switches 0<->q",
        "1<->2",
        "to source [s]",
    )
    rows = [
        (
            str(i),
            m.outcome.value,
            _cell(m.min_clearance, 3),
            _cell(m.safety_clearance, 3),
            _cell(m.perimeter_switches),
            _cell(m.cross_switches),
            _cell(m.seeking.time_to_source, 1),
        )
        for i, m in enumerate(metrics[:MAX_TABLE_RUNS])
    ]
    widths = [max(len(r[k]) for r in (header, *rows)) for k in range(len(header))]
    for row in (header, *rows):
        lines.append("  ".join(cell.rjust(w) for cell, w in zip(row, widths, strict=True)))
    if len(metrics) > MAX_TABLE_RUNS:
        lines.append(f"... {len(metrics) - MAX_TABLE_RUNS} more runs in metrics.json")
    counts = summary(preset, metrics)
    reported = preset.reported
    thesis = (
        f"{reported['failed']} of {reported['runs']}" if "failed" in reported else "not counted"
    )
    lines += [
        "",
        f"{'':26}{'here':>12}  thesis",
        *(f"{o.value:26}{counts[f'n_{o.value}']:>12}" for o in Outcome),
    ]
    if counts["n_entered_safety_region"] is not None:
        lines.append(f"{'entered safety region':26}{counts['n_entered_safety_region']:>12}")
    here = f"{counts['n_failed']} of {len(metrics)}"
    lines += [
        f"{'failed: ' + counts['failure']:26}{here:>12}  {thesis}",
        f"thesis: {reported.get('statement', '')}",
    ]
    return "\n".join(lines)
