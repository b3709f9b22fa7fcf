"""``hybridkit reproduce``: run what the thesis's claims need, judge each claim, write the report.

The claims are the ledger's (:mod:`analysis.claims`); each preset they read
runs once (``DIR/presets/NAME``, kept as soon as it ends: ``--resume``
continues a killed reproduction), then every claim is judged on the
documents and the report is written (``DIR/report``: ``report.md``,
``report.html``, ``claims.json``). ``--compare A B`` sets two
``claims.json`` side by side.

Options a preset run takes (a reading profile, say) are one field of each
job's :class:`~analysis.scenarios.RunOptions`, passed through to every run.
"""

from __future__ import annotations

import argparse
import hashlib
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from analysis._untrusted import read_json_object
from analysis.cli._arguments import add_command, add_reading_argument, count, folder
from analysis.cli._progress import progress_bar
from analysis.cli._reproduction import ReproductionFolder, plan, run_jobs
from analysis.cli._resources import check_memory
from analysis.cli._results import encode_json, provenance
from analysis.output import OutputFolder, check_location
from analysis.scenarios import Workload, load_reading

__all__ = ["CLAIMS_SCHEMA_PATH", "DEFAULT_OUT", "handle", "read_claims", "register"]

#: The JSON Schema of ``claims.json``.
CLAIMS_SCHEMA_PATH = Path(__file__).with_name("claims.schema.json")
#: Where the reproduction goes without ``--out``.
DEFAULT_OUT = Path("hybridkit-out") / "reproduce"
#: Largest ``claims.json`` ``--compare`` reads [bytes].
MAX_CLAIMS_BYTES = 16 << 20


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``reproduce`` subcommand.

    Parameters
    ----------
    subparsers : argparse._SubParsersAction
        The ``hybridkit`` parser's subcommands.
    """
    parser = add_command(
        subparsers,
        "reproduce",
        help="check the thesis's claims: run the presets, write the report",
        description="Run every preset the thesis's claims need (the ledger "
        "analysis/claims/ledger.toml), each once, into DIR/presets/NAME; judge each claim "
        "(reproduced, not reproduced, not checkable, with a reason); write DIR/report "
        "(report.md, report.html with the figures inline, claims.json) and print "
        "'reproduced N of M claims (K not checkable)'.",
        epilog="Exit status 0 when it ran, whatever the claims say; with --strict, 1 if any "
        "claim is not reproduced. Killed, DIR keeps every finished preset: --resume continues.",
    )
    parser.add_argument(
        "--out",
        type=folder,
        default=None,
        metavar="DIR",
        help=f"output folder (default {DEFAULT_OUT})",
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="the claims marked quick, on few runs and short horizons (under a minute): a first "
        "look, not a verdict",
    )
    parser.add_argument(
        "--only",
        nargs="+",
        default=[],
        metavar="CHAPTER|CLAIM",
        help="only these chapters (3, 4, 5, 6, A, B, C) or claim ids (B-3.trapped)",
    )
    parser.add_argument(
        "--workers",
        type=count,
        default=1,
        metavar="N",
        help="presets run at once, >= 1 (default 1)",
    )
    parser.add_argument(
        "--strict", action="store_true", help="exit 1 if any claim is not reproduced"
    )
    parser.add_argument(
        "--resume", action="store_true", help="keep DIR's finished presets; run the others"
    )
    parser.add_argument(
        "--ledger",
        default=None,
        metavar="FILE",
        help="a ledger of your own (default the shipped one)",
    )
    add_reading_argument(parser)
    parser.add_argument(
        "--compare",
        nargs=2,
        default=None,
        metavar=("A", "B"),
        help="compare two claims.json files: what changed status (runs nothing)",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(handler=handle)


def read_claims(path: str | Path) -> dict[str, Any]:
    """Read a ``claims.json`` (untrusted): its size, its JSON, the shape ``--compare`` needs.

    Parameters
    ----------
    path : str or pathlib.Path

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        Naming the file and what is wrong with it.
    """
    document = read_json_object(Path(path), MAX_CLAIMS_BYTES, f"--compare {path}")
    claims, summary = document.get("claims"), document.get("summary")
    line = summary.get("line") if isinstance(summary, dict) else None
    if (
        not isinstance(claims, list)
        or not isinstance(line, str)
        or not all(
            isinstance(c, dict)
            and isinstance(c.get("id"), str)
            and isinstance(c.get("status"), str)
            for c in claims
        )
    ):
        raise ValueError(
            f"--compare {path}: not a claims.json (it needs summary.line and claims with "
            "id and status; see analysis/cli/claims.schema.json)"
        )
    return document


def _compare(args: argparse.Namespace) -> int:
    from analysis.claims import compare_documents

    given = [f for f in ("quick", "resume", "strict") if getattr(args, f)] + [
        f for f in ("out", "ledger") if getattr(args, f) is not None
    ]
    if given or args.only or args.workers != 1:
        shown = given[0] if given else ("only" if args.only else "workers")
        raise ValueError(f"--compare runs nothing and takes no --{shown}")
    before, after = (read_claims(p) for p in args.compare)
    print(compare_documents(before, after))
    return 0


def _figures(folder: ReproductionFolder, chapters: Mapping[str, list[str]], ran: set[str]):
    """Each chapter's figures: every PNG its presets wrote, in the order of the claims."""
    found: dict[str, list[tuple[str, str, bytes]]] = {}
    for chapter, presets in chapters.items():
        for name in presets:
            if name not in ran:
                continue
            try:
                listed = folder.document(name, "metrics.json").get("figures", [])
            except ValueError:
                continue
            for figure in (f for f in listed if isinstance(f, str) and f.endswith(".png")):
                path = folder.preset(name) / Path(figure).name
                if path.is_file():
                    found.setdefault(chapter, []).append((name, path.name, path.read_bytes()))
    return found


def _report(folder, results, jobs, failed, options, command):
    """``claims.json``, ``report.md`` and ``report.html`` of the judged claims: the record,
    and the files' bytes (the figures of each chapter's presets beside its table)."""
    from analysis.claims import claims_document, html_report, markdown_report

    ran = {j.preset for j in jobs if j.preset not in failed}
    presets = {
        j.preset: {
            "folder": f"presets/{j.preset}",
            "ran": j.preset in ran,
            "error": failed.get(j.preset),
        }
        for j in jobs
    }
    versions = {k: v for k, v in provenance(command).items() if k != "command"}
    record = claims_document(results, options=options, presets=presets, provenance=versions)
    chapters: dict[str, dict[str, None]] = {}
    for result in results:
        chapters.setdefault(result.claim.chapter, {}).update(dict.fromkeys(result.claim.presets))
    figures = _figures(folder, {ch: list(names) for ch, names in chapters.items()}, ran)
    links = {
        ch: [(f"{p}: {n}", f"../presets/{p}/{n}") for p, n, _ in found]
        for ch, found in figures.items()
    }
    files = {
        "claims.json": encode_json(record),
        "report.md": markdown_report(record, links).encode(),
        "report.html": html_report(record, figures).encode(),
    }
    return record, files


def handle(args: argparse.Namespace) -> int:
    """Reproduce the selected claims (or ``--compare`` two reports); return the exit status.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed by the ``reproduce`` parser; ``command_line`` is the full command.

    Returns
    -------
    int
        0 when the report is written (1 with ``--strict`` if a claim is not reproduced).

    Raises
    ------
    ValueError
        For a ledger that does not validate, an ``--only`` that selects nothing,
        options a preset cannot take, or an unusable ``--out`` (before any work).
    """
    if args.compare is not None:
        return _compare(args)
    from analysis.claims import (
        KINDS,
        LEDGER_PATH,
        PresetFailed,
        Status,
        document_name,
        evaluate,
        load_ledger,
        select,
    )

    ledger = Path(args.ledger) if args.ledger is not None else LEDGER_PATH
    claims = select(load_ledger(ledger), args.only, args.quick)
    reading = None if args.reading is None else load_reading(args.reading)
    jobs = plan([p for c in claims for p in c.presets], KINDS, args.quick, reading)
    workloads = {job.preset: job.check() for job in jobs}
    largest = max(workloads.values(), key=lambda w: w.memory)
    at_once = min(args.workers, max(1, len(jobs)))
    check_memory(
        Workload(
            total=sum(w.total for w in workloads.values()),
            unit="s",
            memory=at_once * largest.memory,
            memory_basis=f"{at_once} preset(s) at once, the largest {largest.memory_basis}",
        ),
        f"--workers {args.workers}",
        advice="use fewer --workers",
    )
    command = args.command_line
    out = args.out if args.out is not None else DEFAULT_OUT
    folder = ReproductionFolder(out)  # refused before any work
    started = time.monotonic()
    with folder:
        pending = [j for j in jobs if not (args.resume and folder.finished(j))]
        for job in pending:  # each folder it will replace, before any run
            check_location(folder.preset(job.preset))
        check_location(folder.path / "report")
        failed: dict[str, str] = {}
        total = sum(workloads[j.preset].total for j in pending)
        bar = Workload(total=total, unit="s", memory=0, memory_basis="")
        with progress_bar(bar, label="reproduce", quiet=args.quiet) as progress:
            for job, error in run_jobs(
                folder, pending, command=command, workers=args.workers,
                progress=progress, workloads=workloads,
            ):  # fmt: skip
                if error is not None:
                    failed[job.preset] = error
                    print(f"hybridkit reproduce: {job.preset} failed: {error}")

        def document(name: str) -> Mapping[str, Any]:
            if name in failed:
                raise PresetFailed(f"{name} failed ({failed[name]})")
            try:
                return folder.document(name, document_name(name))
            except ValueError as error:
                raise PresetFailed(str(error)) from None

        results = evaluate(claims, document)
        options = {
            "quick": args.quick,
            "only": list(args.only),
            "ledger": "shipped" if args.ledger is None else ledger.name,
            "ledger_sha256": hashlib.sha256(ledger.read_bytes()).hexdigest(),
            "reading": (reading if reading is not None else load_reading(None)).name,
        }
        record, files = _report(folder, results, jobs, failed, options, command)
        with OutputFolder(check_location(folder.path / "report"), command) as report:
            written = report.commit(files)
    minutes, seconds = divmod(round(time.monotonic() - started), 60)
    print(record["summary"]["line"])
    print(f"ran {len(pending)} of {len(jobs)} presets in {minutes} min {seconds} s")
    for path in written:
        print(f"wrote {path}")
    for note in report.notes:
        print(f"note: {note}")
    not_reproduced = any(r.status is Status.NOT_REPRODUCED for r in results)
    return 1 if args.strict and not_reproduced else 0
