"""``hybridkit compare-discretisation PRESET``: continuous vs ZOH at several periods."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from analysis.discretisation import DEFAULT_PERIODS, compare_discretisation
from analysis.scenario import RunOptions, jsonable
from analysis.scenario_source_seeking import SUMMARY_KEYS, preset_for


def register(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "compare-discretisation",
        help="continuous model vs 40 Hz ZOH vs faster sampling",
        description="Run a Chapter 3 preset in the continuous model and the ZOH model at "
        "several periods; print metrics and drift, write discretisation.json and a plot.",
    )
    parser.add_argument("preset", help="a Chapter 3 preset, e.g. fig3-8")
    parser.add_argument(
        "--periods",
        type=float,
        nargs="+",
        default=list(DEFAULT_PERIODS),
        help="ZOH periods in seconds (default 1/40 1/100 1/400)",
    )
    parser.add_argument(
        "--runs", type=int, default=None, help="number of runs (default: the preset's)"
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="seed of the run-to-run variation (default: the preset's)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="output directory (default hybridkit-out/PRESET-disc)",
    )
    parser.set_defaults(handler=handle)


def handle(args: argparse.Namespace) -> int:
    out = args.out if args.out is not None else Path("hybridkit-out") / f"{args.preset}-disc"
    preset = preset_for(args.preset, RunOptions(out=out, runs=args.runs, seed=args.seed))
    comparison = compare_discretisation(preset, args.periods)
    print(comparison.table())
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    ax = comparison.plot()
    ax.figure.savefig(out / "discretisation.png", dpi=130)
    plt.close(ax.figure)
    record = {
        "preset": preset.name,
        "models": {
            label: {
                **{
                    k: getattr(comparison.metrics[label], k)
                    for k in (*SUMMARY_KEYS, "final_distance", "n_reached")
                },
                "max_drift": (
                    float(comparison.drift[label].max()) if label in comparison.drift else None
                ),
            }
            for label in comparison.labels
        },
    }
    (out / "discretisation.json").write_text(json.dumps(jsonable(record), indent=2) + "\n")
    print(f"\nwrote {out / 'discretisation.json'}\nwrote {out / 'discretisation.png'}")
    return 0
