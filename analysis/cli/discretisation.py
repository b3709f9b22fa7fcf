"""``hybridkit compare-discretisation PRESET``: continuous vs ZOH at several periods.

For a Chapter 3 preset: the continuous loop against the ZOH loop at each of
``--periods``. For a formation preset (``fig6-1``, ``figC-2`` ...): the 40 Hz
followers on their LiDARs against the continuous followers (perfect sensing)
behind the same leader path, the leader's own 40 Hz run
(:func:`analysis.formation.compare_formation_discretisation`).
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from analysis.cli._arguments import add_command, count, folder, seed
from analysis.cli._arguments import finite_positive as period
from analysis.cli._job import run_job
from analysis.cli._results import SCHEMA_VERSION, encode_json, png, provenance
from analysis.formation import compare_formation_discretisation, formation_presets
from analysis.scenarios import RunOptions
from analysis.scenarios.formation import check as formation_workload
from analysis.scenarios.formation import preset_for as formation_preset_for
from analysis.scenarios.source_seeking import preset_for, workload
from analysis.seeking import DEFAULT_PERIODS, SUMMARY_KEYS, compare_discretisation
from hybrid.validate import did_you_mean
from models.presets import list_presets

__all__ = ["handle", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``compare-discretisation`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "compare-discretisation",
        help="continuous model vs 40 Hz ZOH vs faster sampling",
        description="Run a Chapter 3 preset in the continuous model and the ZOH model at "
        "several periods, or a formation preset's followers at 40 Hz and in continuous time "
        "behind the same leader path; print metrics and drift, write "
        "DIR/discretisation.json, DIR/discretisation.png and DIR/manifest.json, all at once.",
    )
    parser.add_argument("preset", help="a Chapter 3 preset (e.g. fig3-8) or a formation preset")
    parser.add_argument(
        "--periods",
        type=period,
        nargs="+",
        default=None,
        help="Chapter 3 presets: ZOH periods in seconds, each finite, > 0 and at most the "
        "horizon (default 1/40 1/100 1/400)",
    )
    parser.add_argument(
        "--runs", type=count, default=None, help="number of runs (default: the preset's)"
    )
    parser.add_argument(
        "--seed",
        type=seed,
        default=None,
        help="seed of the run-to-run variation, >= 0 (default: the preset's)",
    )
    parser.add_argument(
        "--out",
        type=folder,
        default=None,
        help="output folder (default hybridkit-out/PRESET-disc), replaced as a whole",
    )
    parser.add_argument(
        "--t-final",
        type=period,
        default=None,
        dest="t_final",
        help="formation presets: horizon in seconds (default: the preset's)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    """Compare the discretisations of ``args.preset``; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``compare-discretisation`` parser; ``command_line`` is
        the full command.

    Returns
    -------
    int
        0 when the results are written.

    Raises
    ------
    ValueError
        For an unknown preset or a period longer than the horizon (before any work).
    """
    if args.preset in formation_presets():
        return _handle_formation(args)
    if args.preset not in list_presets():
        raise ValueError(
            f"unknown preset {args.preset!r}"
            f"{did_you_mean(args.preset, (*list_presets(), *formation_presets()))}; "
            "choose a Chapter 3 preset "
            f"({', '.join(list_presets())}) or a formation preset "
            f"({', '.join(formation_presets())})"
        )
    if args.t_final is not None:
        raise ValueError(
            f"--t-final is for the formation presets; {args.preset} runs its own horizon"
        )
    if args.periods is None:
        args.periods = list(DEFAULT_PERIODS)
    preset = preset_for(args.preset, RunOptions(runs=args.runs, seed=args.seed))
    for i, T in enumerate(args.periods):
        if T in args.periods[:i]:
            raise ValueError(f"--periods {T:g} is given twice; each period is compared once")
        if preset.t_final < T:
            raise ValueError(
                f"--periods {T:g} is longer than the horizon of {args.preset} "
                f"({preset.t_final:g} s)"
            )
    periods = tuple(args.periods)
    zoh = workload(preset, "zoh", periods)
    # every model's runs are kept for the comparison: the memory is the sum over the periods
    # and the continuous runs, not the largest of them
    kept = [workload(preset, "zoh", (T,)) for T in periods]
    kept.append(workload(preset, "continuous"))
    cost = dataclasses.replace(
        zoh,
        total=zoh.total + preset.n_runs * preset.t_final,
        memory=sum(w.memory for w in kept),
        memory_basis=f"{len(kept)} models kept: " + ", ".join(w.memory_basis for w in kept),
    )

    def compare(progress):
        comparison = compare_discretisation(preset, periods, progress=progress)
        keys = (*SUMMARY_KEYS, "final_distance", "n_reached")
        parameters = {
            "periods": list(periods),
            "n_runs": preset.n_runs,
            "t_final": preset.t_final,
            "seed": preset.seed,
        }
        models = {
            label: {
                **{k: getattr(comparison.metrics[label], k) for k in keys},
                "max_drift": (
                    float(comparison.drift[label].max()) if label in comparison.drift else None
                ),
            }
            for label in comparison.labels
        }
        return comparison, (7, 4.5), {"parameters": parameters, "models": models}

    asked = f"--runs {preset.n_runs}" if args.runs is not None else ""
    return _run_comparison(args, preset.name, compare, cost, asked)


def _run_comparison(args, name: str, compare, cost, asked: str) -> int:
    """Run ``compare(progress) -> (comparison, figure size, record fields)`` as a job that
    writes ``discretisation.json`` (the fields between the schema version and the
    provenance) and ``discretisation.png`` (``comparison.plot``) to ``--out``."""
    command = args.command_line

    def work(progress):
        comparison, size, fields = compare(progress)
        from matplotlib.figure import Figure

        figure = Figure(figsize=size, dpi=130, layout="constrained")
        comparison.plot(figure.add_subplot())
        record = {
            "schema_version": SCHEMA_VERSION,
            "preset": name,
            **fields,
            "figures": ["discretisation.png"],
            "provenance": provenance(command),
        }
        files = {"discretisation.json": encode_json(record), "discretisation.png": png(figure)}
        return comparison.table(), files

    return run_job(
        work,
        workload=cost,
        asked=asked,
        out=args.out if args.out is not None else Path("hybridkit-out") / f"{args.preset}-disc",
        command=command,
        label=args.preset,
        quiet=args.quiet,
    )


def _handle_formation(args: argparse.Namespace) -> int:
    """``compare-discretisation`` for a formation preset: 40 Hz against continuous followers."""
    if args.periods is not None:
        raise ValueError(
            f"--periods is for Chapter 3 presets; {args.preset} compares its 40 Hz followers "
            "(the group's period, with the leader's own 40 Hz controller) with continuous ones"
        )
    if args.runs is not None:
        raise ValueError(
            f"--runs is for Chapter 3 presets; {args.preset} compares run 0 (use --seed to "
            "choose its LiDAR noise)"
        )
    options = RunOptions(seed=args.seed, model="continuous", t_final=args.t_final)
    preset = formation_preset_for(args.preset, options).replace(runs=1)
    cost = formation_workload(args.preset, options)  # run 0 at 40 Hz, then continuous

    def compare(progress):
        comparison = compare_formation_discretisation(preset, progress=progress)
        parameters = {
            "models": ["zoh (40 Hz, ray-cast LiDAR)", "continuous (perfect sensing)"],
            "hysteresis_continuous": comparison.continuous_hysteresis,
            "t_final": preset.t_final,
            "seed": preset.seed,
        }
        return comparison, (7, 6), {"parameters": parameters, "followers": comparison.record()}

    return _run_comparison(args, preset.name, compare, cost, asked="")
