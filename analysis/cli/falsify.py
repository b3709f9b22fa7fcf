"""``hybridkit falsify PRESET``: the worst bounded noise per start, or the noise margin map.

For each start in Fig. 4-14's band (``--starts N``: N starts across line M,
halfway along the band; ``--starts AxC``: a grid of A along by C across),
the search (:func:`analysis.robustness.falsify`) looks for the noise with
``|n| <= EPS`` that violates the requirement most; ``--margin`` bisects EPS
in ``(0, --bound]`` for the smallest at which a violation is found
(:func:`analysis.robustness.noise_margin`). Every start's row, with the
certificate's noise, is one Parquet file of ``DIR/members`` as it finishes
(``--resume`` continues); at the end ``DIR/summary.json``, ``DIR/map.png``
and ``DIR/worst-MODEL.png`` (the worst start of each law, replayed).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import re
import sys
from pathlib import Path

import numpy as np

from analysis.cli._arguments import add_command, count, finite_positive, folder, seed
from analysis.cli._job import working
from analysis.cli._progress import chunk_bar
from analysis.cli._results import encode_json, png, provenance
from models.backends import BACKEND_CHOICES, resolve_backend

__all__ = ["handle", "register"]

#: Starts across line M unless told.
DEFAULT_STARTS = 41
#: The presets: the shipped models, and the families that run both laws.
PRESETS = ("pointmass", "leaders", "pointmass-apf", "pointmass-haf", "fig4-12", "fig4-13")


def _bound(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"must be a finite noise bound >= 0, got {text!r}")
    return value


def _starts(text: str) -> tuple[int, int]:
    """``N`` (one row across M) or ``AxC`` (along x across)."""
    grid = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", text)
    if grid:
        along, across = int(grid[1]), int(grid[2])
    else:
        along, across = 1, count(text)
    if along < 1 or across < 1:
        raise argparse.ArgumentTypeError(f"must be N or AxC with counts >= 1, got {text!r}")
    return along, across


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``falsify`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    from analysis.robustness import CHANNELS, REQUIREMENTS

    parser = add_command(
        subparsers,
        "falsify",
        help="worst bounded noise per start, and noise margins (APF vs HAF)",
        description="Search, for each start in Fig. 4-14's band, the noise with |n| <= EPS "
        "that violates the requirement most (the point mass: gradient search by multiple "
        "shooting with IPOPT; the 40 Hz leaders: cross-entropy over the noise sequence, "
        "each generation one lock-step batch), replayed by simulate as the certificate. "
        "--margin bisects EPS for the smallest at which a violation is found. Each start's "
        "row goes to DIR/members as a Parquet file at once; --resume continues. At the end: "
        "DIR/summary.json, DIR/map.png, DIR/worst-MODEL.png.",
        epilog="Presets: pointmass (pointmass-apf and pointmass-haf side by side), leaders "
        "(fig4-12 and fig4-13), or one of them.",
    )
    parser.add_argument("preset", metavar="PRESET", choices=PRESETS, help=", ".join(PRESETS))
    parser.add_argument(
        "--bound", type=_bound, required=True, metavar="EPS",
        help="the noise bound |n| <= EPS (with --margin: the largest EPS tried)",
    )  # fmt: skip
    parser.add_argument(
        "--channel", choices=CHANNELS, default=None,
        help="where the noise enters: the measured signal J (leaders, 40 Hz), every LiDAR "
        "range of a scan (leaders, 10 Hz), the position the law reads (point mass, held "
        "0.25 s); default the model's first",
    )  # fmt: skip
    parser.add_argument(
        "--requirement", choices=REQUIREMENTS, default="both",
        help="clear: clearance to the obstacle minus --safety >= 0 throughout; reach: within "
        "--arrival of the source at the horizon; both (default)",
    )  # fmt: skip
    parser.add_argument(
        "--safety", type=_bound, default=0.0, metavar="M",
        help="the safety margin of 'clear' [m] (default 0)",
    )  # fmt: skip
    parser.add_argument(
        "--arrival", type=finite_positive, default=0.1, metavar="R",
        help="the arrival radius of 'reach' [m] (default 0.1, Section 3-3's)",
    )  # fmt: skip
    parser.add_argument(
        "--horizon", type=finite_positive, default=None, metavar="T",
        help="simulated time [s] (default: 10 for the point mass, the preset's for the leaders)",
    )  # fmt: skip
    parser.add_argument(
        "--starts", type=_starts, default=(1, DEFAULT_STARTS), metavar="N|AxC",
        help=f"N starts across line M halfway along the band, or a grid of A along by C "
        f"across (default {DEFAULT_STARTS})",
    )  # fmt: skip
    parser.add_argument(
        "--budget", type=count, default=None, metavar="EVALS",
        help="work per search: candidates (leaders, default 2000), or IPOPT solves split over "
        "the point mass's two starts, at least one each (default 4)",
    )  # fmt: skip
    parser.add_argument(
        "--seed", type=seed, default=0, metavar="S", help="root of every draw (default 0)"
    )
    parser.add_argument(
        "--margin", action="store_true", help="bisect EPS per start: the noise-margin map"
    )
    parser.add_argument(
        "--steps", type=count, default=10, metavar="K", help="bisection steps (default 10)"
    )
    parser.add_argument(
        "--backend", choices=BACKEND_CHOICES, default="auto",
        help="the leaders' law and scan: auto (default: compiled where numba is installed), "
        'numpy, or numba (pip install "hybridkit[numba]"); the study records which ran',
    )  # fmt: skip
    parser.add_argument(
        "--out", type=folder, default=None, metavar="DIR",
        help="the study's folder (default hybridkit-out/PRESET-falsify)",
    )  # fmt: skip
    parser.add_argument(
        "--resume", action="store_true", help="continue the study DIR holds (same options)"
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def _config(args):
    from analysis.robustness._study import FalsifyConfig, model_band

    (a_lo, a_hi), (c_lo, c_hi) = model_band(args.preset)
    n_along, n_across = args.starts
    along = (0.5 * (a_lo + a_hi),) if n_along == 1 else tuple(np.linspace(a_lo, a_hi, n_along))
    across = (0.0,) if n_across == 1 else tuple(np.linspace(c_lo, c_hi, n_across))
    config = FalsifyConfig(
        models=(args.preset,), bound=args.bound, channel=args.channel,
        requirement=args.requirement, horizon=args.horizon, along=along, across=across,
        budget=args.budget, seed=args.seed, margin=args.margin, steps=args.steps,
        backend="numpy", safety=args.safety, arrival=args.arrival,
    )  # fmt: skip
    return dataclasses.replace(config, backend=_backend(args.backend, config.names))


def _backend(asked: str, names) -> str:
    """The backend that runs ``names``: ``asked``, ``auto`` resolved to what they all have
    (the point mass's flows are NumPy's only)."""
    from analysis.studies import get_basin_model

    available = [
        ("numpy",) if name.startswith("pointmass") else get_basin_model(name).backends
        for name in names
    ]
    common = tuple(b for b in ("numpy", "numba") if all(b in a for a in available))
    try:
        backend = resolve_backend(asked, common)
    except ImportError as error:
        raise ValueError(str(error)) from None
    if backend not in common:
        raise ValueError(f"--backend {backend}: {', '.join(names)} run on {', '.join(common)}")
    return backend


def handle(args: argparse.Namespace) -> int:
    """Run (or resume) the study; print its summary; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``falsify`` parser; ``command_line`` is the full command.

    Returns
    -------
    int
        0 when every start is stored and the summary written.

    Raises
    ------
    ValueError
        For a bad option or an unusable ``--out``, before any work.
    """
    from analysis.robustness._study import COLUMNS, run_falsification
    from analysis.studies import StudyFolder

    config = _config(args)
    out = args.out if args.out is not None else Path("hybridkit-out") / f"{args.preset}-falsify"
    folder_ = StudyFolder(out, config, resume=args.resume, columns=COLUMNS)  # refused first
    chunks = len(folder_.pending())
    kept = f"every finished start is kept in {Path(out) / 'members'}: --resume continues"
    with working(kept):
        with chunk_bar(chunks, chunks, label=args.preset, quiet=args.quiet) as progress:
            step = None if progress is None else (lambda n: progress(n, n))
            table = run_falsification(config, out, resume=args.resume, progress=step)
        text, files = _summary(table, config, args.command_line)
    with StudyFolder(out, config, resume=True, columns=COLUMNS) as study:
        notes = study.commit_files(files, args.command_line)
    print(text)
    print()
    print(f"wrote {len(table)} starts to {Path(out) / 'members'}")
    for name in files:
        print(f"wrote {Path(out) / name}")
    for note in notes:
        print(note)
    return 0


def _summary(table, config, command):
    """The printed table, ``summary.json`` and the figures, from the stored rows."""
    from matplotlib.figure import Figure

    from analysis.robustness._plots import plot_map, plot_worst
    from analysis.robustness._study import replay_member

    value = "margin_high" if config.margin else "robustness"
    lines, models = [], {}
    for name in config.names:
        part = table[table["model"] == name]
        worst = part.loc[part["robustness"].idxmin()]
        record = {
            "starts": len(part),
            "violated": int(part["violated"].sum()),
            "robustness_min": float(part["robustness"].min()),
            "worst_member": int(worst["member"]),
            "evaluations": int(part["evaluations"].sum()),
        }
        if config.margin:
            margins = part["margin_high"].to_numpy(float)
            record["margin_min"] = float(np.min(margins))
            record["margin_on_line_m"] = float(
                part.loc[part["across"].abs().idxmin(), "margin_high"]
            )
            record["margins"] = [
                {"along": a, "across": c, "low": lo, "high": hi}
                for a, c, lo, hi in part[
                    ["along", "across", "margin_low", "margin_high"]
                ].itertuples(index=False)
            ]
        models[name] = record
        shown = ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}"
                          for k, v in record.items() if k != "margins")  # fmt: skip
        lines.append(f"{name}: {shown}")
    document = {
        **provenance(command),
        "config": config.to_dict(),
        "value": value,
        "models": models,
    }
    files = {"summary.json": encode_json(document)}
    one_row = table["along"].nunique() == 1
    size = (7.5, 4.5) if one_row else (5.0 * len(models), 4.8)
    files["map.png"] = png(plot_map(table, margin=config.margin, figure=Figure(figsize=size)))
    for name, record in models.items():
        member = table[table["member"] == record["worst_member"]].iloc[0]
        _, arc, plant = replay_member(config, member)
        figure = plot_worst(member, arc, plant, figure=Figure(figsize=(10.0, 4.5)))
        files[f"worst-{name}.png"] = png(figure)
    return "\n".join(lines), files


if __name__ == "__main__":  # pragma: no cover
    sys.exit("run as: hybridkit falsify ...")
