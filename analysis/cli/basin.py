"""``hybridkit basin PRESET``: outcomes over a grid or sample of starts, chunked and resumable.

Unlike ``run``, whose folder is replaced as a whole, a study's folder grows:
each finished chunk is one Parquet file of ``DIR/members`` (see
:mod:`analysis.studies._store`), so a killed study continues with
``--resume``. When every chunk is done the command prints the outcome
fractions (and, for a model with an obstacle, the failure set against line
M) and writes ``DIR/summary.json``, ``DIR/basin.png`` and ``DIR/fractions.png``, with
their sizes and SHA-256 in ``DIR/manifest.json``: a file of those names that
hybridkit did not write (a user-edited ``summary.json``) refuses the folder
before any work, and is never replaced.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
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
from analysis.cli._job import WorkFailed, working
from analysis.cli._progress import chunk_bar
from analysis.cli._resources import check_memory
from analysis.cli._results import encode_json, png, provenance
from analysis.scenarios import Workload, load_reading
from analysis.seeking import MAX_SAMPLES
from models.backends import BACKEND_CHOICES, resolve_backend

__all__ = ["balanced_chunk", "handle", "register"]

#: Starts of a grid, or random starts, when neither --grid nor --samples is given.
DEFAULT_GRID = (11, 11)
DEFAULT_SAMPLES = 20
#: The default chunks' largest size, by engine: a lock-step batch's cost per member falls
#: until a few thousand members (per-call overhead), a simulate run's does not.
MAX_CHUNK = {"ensemble": 2500, "simulate": 256}
#: The study's results, written when every chunk is done.
RESULT_FILES = ("summary.json", "basin.png", "fractions.png")
#: Sweep points drawn in basin.png at most.
MAX_PANELS = 6
#: Copies of a member's state the ensemble engine and the tracker hold at once (the
#: states, their compacted and updated copies, the finals, the running metrics).
STATE_COPIES = 8
#: Bytes of one member's row of the study's table (20 columns).
ROW_BYTES = 20 * 8


def _number(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return value


def _noise(text: str) -> float:
    value = _number(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be a noise level >= 0, got {text!r}")
    return value


def _sweep(text: str) -> tuple[str, tuple[float, ...]]:
    name, equals, values = text.partition("=")
    if not equals or not name.strip() or not values.strip():
        raise argparse.ArgumentTypeError(f"must be NAME=V1,V2,..., got {text!r}")
    try:
        return name.strip(), tuple(_number(v) for v in values.split(","))
    except argparse.ArgumentTypeError as error:
        raise argparse.ArgumentTypeError(f"{name.strip()}: {error}") from None


def _workers(text: str) -> int:
    return count(text)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``basin`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "basin",
        help="outcomes over many starts (basins, line M)",
        description="Run a basin model from a grid of starts (--grid, --headings) or from "
        "seeded random starts (--samples), over noise levels (--noise) and parameter values "
        "(--sweep), in chunks. Each finished chunk is written to DIR/members as a Parquet "
        "file at once (a dataset that pandas, pyarrow and Dask read), beside DIR/study.json "
        "(the configuration); --resume continues a killed study with the same results. "
        "When all chunks are done: DIR/summary.json, DIR/basin.png, DIR/fractions.png.",
        epilog="Models: the Chapter 3 presets (fig3-7, ...), fig4-12 (APF), fig4-13 (HAF), "
        "their -centre variants, fig4-14, pointmass-apf, pointmass-haf. Interrupted or "
        "killed, DIR keeps every finished chunk; --resume continues.",
    )
    parser.add_argument(
        "preset", metavar="PRESET", help="a basin model, e.g. fig4-12, pointmass-apf, fig3-8"
    )
    parser.add_argument(
        "--grid",
        type=count,
        nargs=2,
        metavar=("NX", "NY"),
        default=None,
        help=f"a grid of NX x NY starts over the region (default {DEFAULT_GRID[0]} "
        f"{DEFAULT_GRID[1]} unless the model samples)",
    )
    parser.add_argument(
        "--headings",
        type=count,
        default=1,
        metavar="K",
        help="headings per grid point: towards the source, and K-1 more evenly spaced (default 1)",
    )
    parser.add_argument(
        "--samples",
        type=count,
        default=None,
        metavar="N",
        help="N random starts in the region, headings uniform in [-pi, pi) "
        f"(fig4-14's default, {DEFAULT_SAMPLES})",
    )
    parser.add_argument(
        "--region",
        type=_number,
        nargs=4,
        metavar=("XMIN", "XMAX", "YMIN", "YMAX"),
        default=None,
        help="where the starts lie [m], in the model's frame (fig4-14: along and across "
        "line M from the obstacle's centre; the others: x and y) (default: the model's)",
    )
    parser.add_argument(
        "--noise",
        type=_noise,
        nargs="+",
        default=[0.0],
        metavar="SIGMA",
        help="measurement-noise standard deviations, each >= 0 (default 0)",
    )
    parser.add_argument(
        "--repeats", type=count, default=1, metavar="R", help="noise seeds per start (default 1)"
    )
    parser.add_argument(
        "--sweep",
        type=_sweep,
        action="append",
        default=[],
        metavar="NAME=V1,V2",
        help="a model parameter and its values; repeat for a product of sweeps",
    )
    parser.add_argument(
        "--seed",
        type=seed,
        default=2020,
        metavar="S",
        help="seed of the random starts and the noise (default 2020)",
    )
    parser.add_argument(
        "--t-final",
        type=finite_positive,
        default=None,
        dest="t_final",
        metavar="T",
        help="horizon of each member [s] (default: the model's)",
    )
    parser.add_argument(
        "--chunk-size",
        type=count,
        default=None,
        dest="chunk_size",
        metavar="M",
        help=f"members per chunk (default: each sweep point in equal chunks of at most "
        f"{MAX_CHUNK['ensemble']} members on the 40 Hz models, {MAX_CHUNK['simulate']} on the "
        "continuous ones)",
    )
    parser.add_argument(
        "--out",
        type=folder,
        default=None,
        metavar="DIR",
        help="the study's folder (default hybridkit-out/PRESET-basin)",
    )
    parser.add_argument(
        "--resume", action="store_true", help="continue the study DIR holds (same options)"
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDR",
        help='a Dask scheduler, tcp://HOST:PORT, or "local" for a LocalCluster '
        '(needs pip install "hybridkit[dask]"); default local processes',
    )
    parser.add_argument(
        "--workers",
        type=_workers,
        default=1,
        metavar="N",
        help="local processes (or LocalCluster workers), >= 1 (default 1)",
    )
    parser.add_argument(
        "--backend",
        choices=BACKEND_CHOICES,
        default="auto",
        help="the model code: auto (default: the compiled HAF leader of fig4-13, fig4-14 "
        "where numba is installed, NumPy elsewhere), numpy, or numba "
        '(pip install "hybridkit[numba]")',
    )
    parser.add_argument(
        "--sensing",
        choices=SENSING_MODELS,
        default=None,
        help="how the 40 Hz leaders (fig4-12, fig4-13, fig4-14 and variants) detect the "
        "obstacle (the RPLIDAR A2 at 10 Hz with its range noise): the true circle in range, "
        "the scan and circle fit in closed form, or every ray cast and extracted (default "
        f"{DEFAULT_SENSING}, as hybridkit run); stored with the study",
    )
    parser.add_argument(
        "--tracking",
        choices=("on", "off"),
        default=None,
        help="pass the leaders' detections through the obstacle_detector's Kalman tracker "
        "(default on where a leader senses, as hybridkit run); stored with the study",
    )
    add_reading_argument(parser, default="the presets' own parameters")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def _config(args, model):
    from analysis.studies import StudyConfig

    if args.grid is not None and args.samples is not None:
        raise ValueError("give --grid or --samples, not both")
    sampling = model.sampling
    if args.grid is not None:
        sampling = "grid"
    elif args.samples is not None:
        sampling = "random"
    if sampling == "random" and args.headings != 1:
        raise ValueError(
            "--headings applies to a grid; random starts draw their headings in [-pi, pi)"
        )
    if args.region is not None:
        x_min, x_max, y_min, y_max = args.region
        if x_min > x_max or y_min > y_max:
            raise ValueError(f"--region must have XMIN <= XMAX and YMIN <= YMAX, got {args.region}")
    config = StudyConfig(
        model=model.name,
        region=tuple(args.region) if args.region is not None else model.region,
        frame=model.frame,
        sampling=sampling,
        grid=tuple(args.grid) if args.grid is not None else DEFAULT_GRID,
        headings=args.headings,
        samples=args.samples if args.samples is not None else DEFAULT_SAMPLES,
        seed=args.seed,
        noise=tuple(args.noise),
        repeats=args.repeats,
        sweep=tuple(args.sweep),
        t_final=args.t_final if args.t_final is not None else model.t_final,
        chunk_size=args.chunk_size or 1,
        backend=resolve_backend(args.backend, model.backends),
        sensing=args.sensing,
        tracking=None if args.tracking is None else args.tracking == "on",
        reading=None if args.reading is None else load_reading(args.reading),
    )
    if args.chunk_size is not None:
        return config
    return dataclasses.replace(config, chunk_size=balanced_chunk(config, model))


def balanced_chunk(config, model) -> int:
    """The default chunk size: each sweep point's members in the fewest equal chunks of at
    most :data:`MAX_CHUNK` members (so 10,000 members are 4 chunks of 2,500: as many per
    worker on 1, 2 or 4 workers). It depends on the study only, so a resume finds it again.

    Examples
    --------
    >>> from analysis.studies import StudyConfig, get_basin_model
    >>> config = StudyConfig("fig4-14", region=(0, 1, 0, 1), sampling="random", samples=10_000)
    >>> balanced_chunk(config, get_basin_model("fig4-14"))
    2500
    """
    members, largest = config.members_per_point, MAX_CHUNK[model.engine]
    return -(-members // -(-members // largest))


def handle(args: argparse.Namespace) -> int:
    """Run (or resume) the study; print its summary; return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``basin`` parser; ``command_line`` is the full command.

    Returns
    -------
    int
        0 when every chunk is stored and the summary written.

    Raises
    ------
    ValueError
        For an unknown model, a bad configuration, an unusable ``--out`` or
        ``--scheduler`` (before any work or any file is written).
    """
    from analysis.studies import (
        SchedulerError,
        SchedulerLost,
        StudyFolder,
        check_study,
        executor_for,
        get_basin_model,
        run_study,
        with_default_sensing,
    )

    model = get_basin_model(args.preset)
    check_backend(args.backend, model.backends, args.preset)
    config = with_default_sensing(_config(args, model), check_study(_config(args, model)))
    asked, advice = f"--chunk-size {config.chunk_size} --workers {args.workers}", ""
    if model.engine != "ensemble":  # each member's arc grows with the horizon
        asked, advice = f"--t-final {config.t_final:g} {asked}", "a shorter --t-final, "
    check_memory(
        _workload(model, config, args.workers),
        asked,
        advice=f"use {advice}a smaller --chunk-size or fewer --workers",
    )
    out = args.out if args.out is not None else Path("hybridkit-out") / f"{args.preset}-basin"
    # refuse the folder before any work
    folder = StudyFolder(out, config, resume=args.resume, results=RESULT_FILES)
    for index, problem in folder.damaged().items():
        print(
            f"note: {Path(out) / 'members' / folder.part(index).name} is damaged ({problem}); "
            f"chunk {index} runs again",
            file=sys.stderr,
        )
    chunks = len(folder.pending())
    # no more processes than chunks to run (a LocalCluster would start every one asked for)
    executor = executor_for(args.scheduler, max(1, min(args.workers, chunks)))
    members = round(config.n_members * chunks / config.n_chunks)
    kept = f"every finished chunk is kept in {Path(out) / 'members'}: --resume continues"
    with working(kept, bad_input=(SchedulerError,), outside=(SchedulerLost,)):
        with chunk_bar(chunks, members, label=args.preset, quiet=args.quiet) as progress:
            table = run_study(config, out, resume=args.resume, executor=executor, progress=progress)
        text, files = _summary(table, model, config, args.command_line)
    try:
        with StudyFolder(out, config, resume=True) as study:
            notes = study.commit_files(files, args.command_line)
    except FileExistsError as error:  # one appeared during the run
        raise WorkFailed(f"{error}: move them out; {kept}, and writes the results") from None
    print(text)
    print()
    print(f"wrote {len(table)} members to {Path(out) / 'members'}")  # as the user named it
    for name in (*files, "manifest.json"):
        print(f"wrote {Path(out) / name}")
    for note in notes:
        print(f"note: {note}")
    return 0


def _workload(model, config, workers: int) -> Workload:
    """The chunks to run, and the memory of ``workers`` chunks at once plus the table."""
    from analysis.studies import sensing_model

    chunk = min(config.chunk_size, config.members_per_point)
    if model.engine == "ensemble":
        system = model.build({"noise_std": 0.0}, None, config.backend, sensing_model(config))
        width = system.n_plant + system.n_controller + system.n_input
    else:
        # an arc of ~100 points per second; past MAX_SAMPLES points no run could hold it, and
        # round() of the ratio of a horizon near 1e308 would overflow
        width = 3 * round(min(config.t_final / 0.01, MAX_SAMPLES))
    per_member = STATE_COPIES * 8 * width
    memory = min(workers, config.n_chunks) * chunk * per_member + config.n_members * ROW_BYTES
    return Workload(
        total=config.n_chunks,
        unit="chunks",
        memory=memory,
        memory_basis=f"{_plural(min(workers, config.n_chunks), 'chunk')} of "
        f"{_plural(chunk, 'member')} x "
        f"{per_member} bytes at once, and a table of {_plural(config.n_members, 'row')}",
    )


def _plural(n: int, noun: str) -> str:
    return f"{n} {noun}{'s' if n != 1 else ''}"


def _summary(table, model, config, command):
    from matplotlib.figure import Figure

    from analysis.studies import line_m_estimate, outcome_fractions, plot_basin, plot_fractions
    from analysis.studies._summary import OUTCOMES

    by = ["point", "noise_std", *(name for name, _ in config.sweep)]
    fractions = outcome_fractions(table, by=by)
    lines = [f"{model.name}: {len(table)} members, {_plural(config.n_chunks, 'chunk')}"]
    wide = fractions.pivot_table(
        index=by, columns="outcome", values="count", aggfunc="sum", fill_value=0
    )[[o for o in OUTCOMES]]
    lines.append(wide.to_string())
    document = {
        "model": model.name,
        "description": model.description,
        "config": config.to_dict(),
        "members": len(table),
        "fractions": fractions.to_dict(orient="records"),
        "provenance": provenance(command),
    }
    if model.line_m and model.obstacle is not None:
        estimate = line_m_estimate(table, model.source, model.obstacle.center, by=by)
        shown = estimate.round(6).to_string()  # rounding's 1e-16 printed as 0
        lines += ["", "failure set behind the obstacle against line M:", shown]
        document["line_m"] = estimate.to_dict(orient="records")
    points = sorted(table["point"].unique())[:MAX_PANELS]
    basin = Figure(figsize=(5.5 * len(points), 5.2), dpi=110, layout="constrained")
    for ax, point in zip(basin.subplots(1, len(points), squeeze=False)[0], points):
        part = table[table["point"] == point]
        values = config.points[point]
        label = ", ".join(f"{k} {v:g}" for k, v in values.items())
        plot_basin(part, model, ax=ax, title=f"{model.name}: {label}")
    bars = Figure(figsize=(max(5.0, 2.2 * len(config.points)), 4.2), dpi=110, layout="constrained")
    plot_fractions(
        [(model.name, table)], ax=bars.add_subplot(), by="point" if len(config.points) > 1 else None
    )
    files = dict(zip(RESULT_FILES, (encode_json(document), png(basin), png(bars)), strict=True))
    return "\n".join(lines), files
