"""``hybridkit run [SCENARIO]``: run a scenario, print its table, write metrics.json and plots."""

from __future__ import annotations

import argparse
from pathlib import Path

from analysis import scenario_bouncing_ball, scenario_source_seeking  # noqa: F401 - registration
from analysis.scenario import SCENARIOS, RunOptions, write_metrics

DEFAULT_SCENARIO = "fig3-8"


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "run",
        help="run a scenario",
        description="Run a scenario; print its metrics, write DIR/metrics.json and its figures.",
    )
    parser.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"scenario name (default {DEFAULT_SCENARIO}); see `hybridkit list`",
    )
    parser.add_argument("--runs", type=int, default=None, help="number of runs")
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of the run-to-run variation (default: the scenario's)",
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="output directory (default hybridkit-out/SCENARIO)"
    )
    parser.add_argument(
        "--t-final",
        type=float,
        default=None,
        dest="t_final",
        help="horizon of each run in seconds (default: the scenario's)",
    )
    parser.add_argument(
        "--model",
        choices=("continuous", "zoh"),
        default=None,
        help="continuous loop of Fig. 3-2 or the 40 Hz ZOH loop of Section 3-2 (default zoh)",
    )
    parser.add_argument(
        "--engine",
        choices=("ensemble", "simulate"),
        default=None,
        help="ZOH model only: lock-step batch (default) or the event-driven solver, run by run",
    )
    parser.set_defaults(handler=handle)
    lister = subparsers.add_parser("list", help="list the scenarios")
    lister.set_defaults(handler=handle_list)


def handle(args: argparse.Namespace) -> int:
    if args.scenario not in SCENARIOS:
        raise ValueError(f"unknown scenario {args.scenario!r}; choose from {sorted(SCENARIOS)}")
    out = args.out if args.out is not None else Path("hybridkit-out") / args.scenario
    options = RunOptions(
        out=out,
        runs=args.runs,
        seed=args.seed,
        model=args.model,
        engine=args.engine,
        t_final=args.t_final,
    )
    result = SCENARIOS[args.scenario].run(options)
    print(result.table)
    path = write_metrics(result, out)
    print(f"\nwrote {path}" + "".join(f"\nwrote {f}" for f in result.figures))
    return 0


def handle_list(args: argparse.Namespace) -> int:
    for name in sorted(SCENARIOS):
        print(f"{name:16} {SCENARIOS[name].description}")
    return 0
