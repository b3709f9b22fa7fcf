"""``hybridkit run [SCENARIO]``: run a scenario, print its table, write metrics.json and figures."""

from __future__ import annotations

import argparse
from pathlib import Path

from analysis.avoidance import DEFAULT_SENSING, SENSING_MODELS
from analysis.cli._arguments import (
    add_command,
    add_reading_argument,
    check_backend,
    count,
    finite_positive,
    folder,
    seed,
)
from analysis.cli._job import run_job
from analysis.cli._results import result_files
from analysis.formation import FORMATS, check_animation_format
from analysis.scenarios import SCENARIOS, RunOptions, load_reading
from analysis.seeking import ENGINES, MODELS
from hybrid.validate import did_you_mean
from models.backends import BACKEND_CHOICES

__all__ = ["DEFAULT_SCENARIO", "handle", "register"]

#: What ``hybridkit run`` runs without a scenario: the whole system of Fig. 6-1 (a HAF
#: leader and a triangle of followers past the obstacle).
DEFAULT_SCENARIO = "fig6-1"


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "run",
        help="run a scenario",
        description="Run a scenario; print its metrics, write DIR/metrics.json, its figures "
        "and DIR/manifest.json. DIR is replaced as a whole once every file is written, so its "
        "files always come from one run; files hybridkit did not write there are never deleted.",
    )
    parser.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"scenario name (default {DEFAULT_SCENARIO}); see `hybridkit list`",
    )
    parser.add_argument("--runs", type=count, default=None, help="number of runs, >= 1")
    parser.add_argument(
        "--seed",
        type=seed,
        default=None,
        help="seed of the run-to-run variation, >= 0 (default: the scenario's)",
    )
    parser.add_argument(
        "--out",
        type=folder,
        default=None,
        help="output folder (default hybridkit-out/SCENARIO), replaced as a whole",
    )
    parser.add_argument(
        "--t-final",
        type=finite_positive,
        default=None,
        dest="t_final",
        help="horizon of each run in seconds, at least one controller period "
        "(default: the scenario's)",
    )
    parser.add_argument(
        "--model",
        choices=MODELS,
        default=None,
        help="continuous loop of Fig. 3-2 or the 40 Hz ZOH loop of Section 3-2 (default zoh)",
    )
    parser.add_argument(
        "--engine",
        choices=ENGINES,
        default=None,
        help="ZOH model only: lock-step batch (default) or the event-driven solver, run by run",
    )
    parser.add_argument(
        "--sensing",
        choices=SENSING_MODELS,
        default=None,
        help="Chapter 4, ZOH model: how the leader detects the obstacle at the LiDAR's 10 Hz: "
        "the true circle in range, the scan and circle fit in closed form, or every ray cast "
        f"(default {DEFAULT_SENSING})",
    )
    parser.add_argument(
        "--tracking",
        choices=("on", "off"),
        default=None,
        help="Chapter 4, ZOH model with sensing: pass the detections through the "
        "obstacle_detector's Kalman tracker (R = 1, Q = 0.01, 100 Hz; default on, as in the "
        "thesis's pipeline)",
    )
    parser.add_argument(
        "--plant",
        choices=("drive", "kinematic"),
        default=None,
        help="Chapters 3 and 4, ZOH model: the ROSbot drive with bounded accelerations or "
        "the kinematic unicycle of Eq. 3-1.2 (default drive in Chapter 3, kinematic in "
        "Chapter 4)",
    )
    parser.add_argument(
        "--animate",
        nargs="?",
        const="gif",
        default=None,
        choices=FORMATS,
        metavar="{" + ",".join(FORMATS) + "}",
        help="also write an animation of the first run (formation presets: robots, LiDAR hits, "
        "partition lines, regions, mode); GIF unless mp4 is given (needs ffmpeg or the "
        "'video' extra)",
    )
    parser.add_argument(
        "--backend",
        choices=BACKEND_CHOICES,
        default="auto",
        help="the model code: auto (default: the compiled loop where numba is installed and "
        "the scenario has one, Chapter 3's ZOH ensemble), numpy, or numba "
        '(pip install "hybridkit[numba]"); metrics.json records which ran',
    )
    add_reading_argument(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Run ``args.scenario`` with the options given; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``run`` parser; ``command_line`` is the full command.

    Returns
    -------
    int
        0 when the results are written.

    Raises
    ------
    ValueError
        For an unknown scenario or an option it cannot take (before any work).
    """
    if args.scenario not in SCENARIOS:
        raise ValueError(
            f"unknown scenario {args.scenario!r}{did_you_mean(args.scenario, SCENARIOS)}; "
            f"choose from {', '.join(SCENARIOS)}"
        )
    scenario = SCENARIOS[args.scenario]
    if args.animate is not None and not scenario.animates:
        animated = ", ".join(name for name, s in SCENARIOS.items() if s.animates)
        raise ValueError(f"--animate is not available for {args.scenario}; it is for {animated}")
    if args.animate is not None:
        check_animation_format(args.animate)
    check_backend(args.backend, scenario.backends, args.scenario)
    options = RunOptions(
        runs=args.runs,
        seed=args.seed,
        model=args.model,
        engine=args.engine,
        t_final=args.t_final,
        sensing=args.sensing,
        tracking=None if args.tracking is None else args.tracking == "on",
        plant=args.plant,
        animate=args.animate,
        backend=None if args.backend == "auto" else args.backend,  # None: the scenario's auto
        reading=None if args.reading is None else load_reading(args.reading),
    )
    workload = scenario.check(options)
    command = args.command_line

    def work(progress):
        result = scenario.run(options, progress)
        table = result.table
        if result.reading is not None:
            table += f"\nreading profile: {result.reading.name} (metrics.json: reading)"
        return table, result_files(result, command)

    return run_job(
        work,
        workload=workload,
        asked=_size_flags(options),
        out=args.out if args.out is not None else Path("hybridkit-out") / args.scenario,
        command=command,
        label=args.scenario,
        quiet=args.quiet,
    )


def _size_flags(options: RunOptions) -> str:
    """The flags that set a run's size, as typed: ``"--runs 1000000000 --t-final 1"``."""
    given = options.given()
    flags = [f"--runs {given['runs']}"] if "runs" in given else []
    flags += [f"--t-final {given['t_final']:g}"] if "t_final" in given else []
    return " ".join(flags)
