"""``hybridkit gains``: check a parameter set against the gain conditions of Appendix C."""

from __future__ import annotations

import argparse
import json

from analysis.cli._arguments import add_command
from analysis.gains import (
    READINGS,
    GainReport,
    admissible_maxima,
    check,
    compare_readings,
    list_presets,
    load_parameters,
    max_leader_speed,
)

__all__ = ["format_report", "handle", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``gains`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "gains",
        help="check gains against the conditions of Appendix C",
        description=(
            "Evaluate every condition of thesis Appendix C (C-1.1 to C-2.1) for a preset "
            f"({', '.join(list_presets())}) or a TOML parameter file: both sides, margin, "
            "verdict, fixes for failing ones, and the admissible gain ranges."
        ),
        epilog="Exit status 1 here means that an applicable condition fails.",
    )
    parser.add_argument("source", metavar="PRESET|FILE", help="preset name or TOML file")
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a parameter, e.g. k_z=0.02, v_F=0.8, psi_range=0.2pi (repeatable)",
    )
    parser.add_argument(
        "--reading",
        choices=READINGS,
        default="derived",
        help="how to read the misprinted formulas (default: derived; see docs/gains.md)",
    )
    parser.add_argument(
        "--json", action="store_true", help="print a JSON object keyed by condition id"
    )
    parser.set_defaults(handler=handle)


def _number(value: float | None) -> str:
    return "-" if value is None else f"{value:.6g}"


def format_report(report: GainReport) -> str:
    """The readable table printed by ``hybridkit gains``.

    Parameters
    ----------
    report : GainReport
        The result of :func:`analysis.gains.check`.

    Returns
    -------
    str
        Every condition's two sides, margin, verdict and fixes, the derived
        quantities and the admissible ranges.
    """
    p = report.parameters
    lines = [
        f"{p.name or 'parameters'}  (reading: {report.reading})",
        f"leader speed bound: {p.v_L_source}",
        "",
        f"{'condition':<8} {'lhs':>12} {'':2} {'rhs':>12} {'margin':>12}  verdict",
    ]
    for r in report.results:
        verdict = {True: "holds", False: "FAILS", None: "degenerate"}[r.holds]
        lines.append(
            f"{r.id:<8} {_number(r.lhs):>12} {r.relation:<2} {_number(r.rhs):>12} "
            f"{_number(r.margin):>12}  {verdict}"
        )
        if r.degenerate:
            lines.append(f"{'':9}{r.degenerate}")
        lines.extend(f"{'':9}fix: {fix}" for fix in r.fixes)
    quantities = report["C-1.1"].quantities
    lines += ["", "  ".join(f"{k} = {v:.6g}" for k, v in quantities.items())]
    lines += ["", "admissible ranges (others fixed):"]
    ranges = [*admissible_maxima(p, reading=report.reading).values()]
    ranges.append(max_leader_speed(p, reading=report.reading))
    lines.extend(f"  {r}" for r in ranges)
    lines += ["", compare_readings(p, reading=report.reading).table()]
    return "\n".join(lines)


def handle(args: argparse.Namespace) -> int:
    """Check the parameter set; print the report; return 0 if every condition holds, else 1.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``gains`` parser.

    Returns
    -------
    int
        0 if every applicable condition holds, 1 otherwise.

    Raises
    ------
    ValueError
        For an unknown preset, an unreadable file or a bad ``--set`` value.
    """
    params = load_parameters(args.source).with_overrides(args.overrides)
    report = check(params, reading=args.reading)
    if args.json:
        print(json.dumps(report.to_dict(), indent=2, allow_nan=False))
    else:
        print(format_report(report))
    return 0 if report.all_hold else 1
