"""The short table ``hybridkit run`` prints for a formation preset."""

from __future__ import annotations

from collections.abc import Sequence

from analysis.formation._metrics import RunMetrics
from analysis.formation._presets import FormationPreset
from analysis.gains import GainReport

__all__ = ["formation_table"]


def _number(value: float | None, digits: int = 3) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def gain_verdict(report: GainReport) -> str:
    """One line: every Appendix C condition holds, or which fail (with their margins)."""
    if report.all_hold:
        return "gain conditions (Appendix C): all hold"
    bad = [
        r.id + (" (degenerate)" if r.holds is None else "")
        for r in report.results
        if r.applicable and not r.holds
    ]
    return "gain conditions (Appendix C): FAIL " + ", ".join(bad) + " (see `hybridkit gains`)"


def formation_table(
    preset: FormationPreset, metrics: Sequence[RunMetrics], report: GainReport
) -> str:
    """Per run: the leader's time to source, each follower's ISE and clearance, collisions.

    Parameters
    ----------
    preset : FormationPreset
    metrics : sequence of RunMetrics
        One per run.
    report : GainReport
        The gain checker's verdict on the preset.

    Returns
    -------
    str
        Aligned text.

    Examples
    --------
    >>> from analysis.formation import formation_metrics, formation_preset, run_formation
    >>> from analysis.gains import check
    >>> p = formation_preset("fig6-1").replace(t_final=1.0)
    >>> text = formation_table(p, [formation_metrics(run_formation(p))], check(p.gain_parameters()))
    >>> print(text.splitlines()[-1])
    run 0: min inter-robot distance 1.414 m; collisions: none
    """
    lines = [
        f"{preset.name}: {preset.description}",
        f"{preset.figure}, {preset.table}; {len(metrics)} run(s), seed {preset.seed}, "
        f"{preset.t_final:g} s at 40 Hz",
        gain_verdict(report),
        "",
        f"{'run':>3}  {'robot':<10}  {'outcome':<8}  {'time to source [s]':>18}  "
        f"{'ISE':>8}  {'min clearance [m]':>17}  {'lost':>4}  {'mistaken':>8}",
    ]
    for i, m in enumerate(metrics):
        lines.append(
            f"{i:>3}  {'leader':<10}  {m.robot_outcomes[0]:<8}  "
            f"{_number(m.leader_time_to_source, 2):>18}  {'':>8}  "
            f"{_number(m.leader_min_obstacle_clearance):>17}  {'':>4}  {'':>8}"
        )
        for f in m.followers:
            lines.append(
                f"{i:>3}  {'follower ' + str(f.follower):<10}  {f.outcome:<8}  {'':>18}  "
                f"{f.ise:>8.2f}  {_number(f.min_obstacle_clearance):>17}  "
                f"{f.leader_lost_events:>4}  {f.leader_mistaken_events:>8}"
            )
    lines.append("")
    for i, m in enumerate(metrics):
        touched = ", ".join(m.collisions) or "none"
        lines.append(
            f"run {i}: min inter-robot distance {m.min_inter_robot_distance:.3f} m; "
            f"collisions: {touched}"
        )
    return "\n".join(lines)
