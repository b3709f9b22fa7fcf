"""The two conventions the Appendix C verdicts rest on, side by side: range widths and the leader.

* **Ranges.** Tables 5-1 and C-1 to C-4 print ``psi_range`` and ``z_range``
  without saying whether they are half-widths (``[d - range, d + range]``,
  the bundled presets' reading) or full widths (``[d - range/2, d + range/2]``).
* **Leader.** The conditions need the leader's speed bound ``v_L``. Each table
  is simulated with two leaders (Figs. C-1, C-3, C-5, C-7: a fixed-sensor
  leader; C-2, C-4, C-6, C-8: an oscillating-sensor leader), which Section 4-3
  says are "the same two source seeking controllers as applied in section
  3-4", the configurations of Figs. 3-7 and 3-8 there: the fixed sensor with
  ``V_c = 0.005``, ``b = 0.5``, the oscillating one with ``V_c = 0.1``,
  ``b = 0`` (Section 4-3's table). ``v_L`` follows from each leader's law
  ``v = V_c + b xi`` and its saturation (:class:`LeaderLimits`): 1.0 m/s for
  the fixed-sensor leader (``b != 0`` and no bound on ``xi``; in simulation it
  does reach the 1 m/s limit), 0.1 m/s for the oscillating one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from analysis.gains._check import check
from analysis.gains._conditions import Reading
from analysis.gains._parameters import GainParameters, LeaderLimits

__all__ = ["THESIS_LEADERS", "ReadingVerdicts", "compare_readings", "with_range_reading"]

RangeReading = Literal["half-width", "full-width"]
RANGE_READINGS: tuple[RangeReading, ...] = ("half-width", "full-width")

#: The leaders of Appendix C's figures (Section 4-3: the controllers of Section 3-4).
THESIS_LEADERS = {
    "fixed": LeaderLimits(V_c=0.005, b=0.5, v_max=1.0),
    "oscillating": LeaderLimits(V_c=0.1, b=0.0, v_max=1.0),
}


def with_range_reading(params: GainParameters, reading: RangeReading) -> GainParameters:
    """``params`` with its bounds read as half-widths (unchanged) or as full widths.

    ``params`` holds the half-width reading (``[d - range, d + range]``, as the
    presets are loaded); the full-width reading halves each bound's distance
    from ``z_d`` and ``psi_d``.

    Examples
    --------
    >>> from analysis.gains import load_parameters
    >>> p = with_range_reading(load_parameters("tableC-1"), "full-width")
    >>> round(p.z_min, 3), round(p.z_max, 3)
    (0.914, 1.914)
    """
    if reading not in RANGE_READINGS:
        raise ValueError(f"reading must be one of {RANGE_READINGS}, got {reading!r}")
    if reading == "half-width":
        return params
    return params.replace(
        z_min=params.z_d - (params.z_d - params.z_min) / 2,
        z_max=params.z_d + (params.z_max - params.z_d) / 2,
        psi_min=params.psi_d - (params.psi_d - params.psi_min) / 2,
        psi_max=params.psi_d + (params.psi_max - params.psi_d) / 2,
    )


@dataclass(frozen=True)
class ReadingVerdicts:
    """Verdicts of every condition under each (range reading, leader) pair.

    Attributes
    ----------
    columns : tuple of (str, str, float)
        ``(range reading, leader, v_L)`` per column.
    verdicts : dict
        Condition id -> one verdict per column: True (holds), False (fails),
        None (degenerate).
    all_hold : tuple of bool
        Whether every applicable condition holds, per column.
    """

    columns: tuple[tuple[str, str, float], ...]
    verdicts: dict[str, tuple[bool | None, ...]]
    all_hold: tuple[bool, ...]

    def table(self) -> str:
        """The verdicts as aligned text, one column per reading and leader."""
        heads = [f"{r[:4]}/{leader[:5]} v_L={v:g}" for r, leader, v in self.columns]
        width = max(len(h) for h in heads) + 1
        mark = {True: "holds", False: "FAILS", None: "degen."}
        lines = [
            "range reading x leader (v_L from the leader's law v = V_c + b xi, saturated):",
            f"{'condition':<10}" + "".join(f"{h:>{width}}" for h in heads),
        ]
        for cid, row in self.verdicts.items():
            lines.append(f"{cid:<10}" + "".join(f"{mark[v]:>{width}}" for v in row))
        answers = ("yes" if a else "no" for a in self.all_hold)
        lines.append(f"{'all hold':<10}" + "".join(f"{a:>{width}}" for a in answers))
        return "\n".join(lines)


def compare_readings(params: GainParameters, *, reading: Reading = "derived") -> ReadingVerdicts:
    """Check ``params`` under both range readings and both thesis leaders.

    Parameters
    ----------
    params : GainParameters
        Bounds in the half-width reading (as :func:`load_parameters` gives them).
    reading : str
        How to read the misprinted formulas (see :func:`check`).

    Returns
    -------
    ReadingVerdicts

    Examples
    --------
    >>> from analysis.gains import load_parameters
    >>> v = compare_readings(load_parameters("tableC-1"))
    >>> [c[:2] for c in v.columns][:2]
    [('half-width', 'fixed'), ('half-width', 'oscillating')]
    >>> v.all_hold
    (False, True, False, True)
    """
    columns, reports = [], []
    for range_reading in RANGE_READINGS:
        ranged = with_range_reading(params, range_reading)
        for name, leader in THESIS_LEADERS.items():
            changed = ranged.replace(**{"leader.V_c": leader.V_c, "leader.b": leader.b})
            changed = changed.replace(**{"leader.v_max": leader.v_max})
            columns.append((range_reading, name, changed.v_L))
            reports.append(check(changed, reading=reading))
    ids = [r.id for r in reports[0].results if r.applicable]
    verdicts = {cid: tuple(report[cid].holds for report in reports) for cid in ids}
    return ReadingVerdicts(tuple(columns), verdicts, tuple(r.all_hold for r in reports))
