"""The folder of a reproduction and the preset runs in it, each written once and kept.

``--out DIR`` holds one folder per preset, ``DIR/presets/NAME`` (what
``hybridkit run NAME`` writes, or ``gains.json`` for a gain table, with
``job.json``: how it was run), and the report, ``DIR/report``. Each of
these folders is an :class:`analysis.output.OutputFolder`: its files appear
together or not at all. A preset's folder is committed as soon as its run
ends, so a killed reproduction keeps every finished preset, and ``--resume``
runs only the others; the report is committed last. ``DIR`` itself is locked
for the whole command (``PARENT/.DIR.lock``), and refused if it holds
anything but ``presets`` and ``report``.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout

from analysis._untrusted import read_json_object
from analysis.cli._results import encode_json, result_files
from analysis.output import (
    MANIFEST,
    FolderBusyError,
    OutputFolder,
    OutputLocationError,
    check_location,
    signals_deferred,
)
from analysis.scenarios import SCENARIOS, ReadingProfile, RunOptions, Workload

__all__ = [
    "COST",
    "QUICK_OPTIONS",
    "READING_FAMILIES",
    "Job",
    "ReproductionFolder",
    "plan",
    "run_jobs",
]

#: ``--quick``'s options by family: few runs, short horizons (Chapter 3 keeps its 300 s,
#: the time it takes to arrive; a gain table is a computation, not a run).
QUICK_OPTIONS: Mapping[str, Mapping[str, Any]] = {
    "seeking": {"runs": 2},
    "avoidance": {"runs": 2, "t_final": 60.0},
    "formation": {"t_final": 30.0},
    "bouncing-ball": {},
    "gains": {},
}
#: CPU seconds per simulated second of each family's runs, roughly (measured on the
#: shipped presets: a formation run, a leader with its LiDAR one run at a time, ten
#: Chapter 3 runs in one lock-step batch); it orders the jobs on several workers.
COST: Mapping[str, float] = {
    "formation": 0.1,
    "avoidance": 0.05,
    "seeking": 0.003,
    "bouncing-ball": 0.01,
    "gains": 0.0,
}
#: Largest document a claim reads [bytes].
MAX_DOCUMENT = 64 << 20
#: What DIR may hold (with the report folder's lock and staging names, ``.report.*``).
ENTRIES = ("presets", "report")


@dataclass(frozen=True)
class Job:
    """One preset to run (or gain table to check), once for all the claims that read it.

    Parameters
    ----------
    preset : str
    family : str
        ``"gains"`` for a gain table of Appendix C, else the scenario family.
    options : Mapping
        :class:`~analysis.scenarios.RunOptions` fields (``--quick``'s, or none).
    reading : ReadingProfile or None
        The reading profile the preset runs under (``--reading``); None: the
        default profile, and for the families not in :data:`READING_FAMILIES`.
    """

    preset: str
    family: str
    options: Mapping[str, Any]
    reading: ReadingProfile | None = None

    def record(self) -> dict[str, Any]:
        """``job.json``: what the folder holds, and which hybridkit wrote it; a resumed
        reproduction reuses a folder only if it equals the job it needs."""
        from analysis import __version__

        return {
            "preset": self.preset,
            "family": self.family,
            "options": dict(self.options),
            "reading": None if self.reading is None else self.reading.record(),
            "hybridkit": __version__,
        }

    def run_options(self) -> RunOptions:
        """The preset's :class:`~analysis.scenarios.RunOptions`."""
        return RunOptions(**self.options, reading=self.reading)

    def check(self) -> Workload:
        """Refuse options the preset cannot take; its workload (none for a gain table)."""
        if self.family == "gains":
            return Workload(total=0.0, unit="s", memory=0, memory_basis="a gain table")
        return SCENARIOS[self.preset].check(self.run_options())

    def files(
        self, command: Sequence[str], progress: Callable[[float], None] | None
    ) -> dict[str, bytes]:
        """Run the job: its folder's files, ``job.json`` among them."""
        if self.family == "gains":
            from analysis.gains import check, load_parameters

            report = check(load_parameters(self.preset))
            document = {
                "preset": self.preset,
                "reading": report.reading,
                "all_hold": report.all_hold,
                "failing": list(report.failing),
                "degenerate": list(report.degenerate),
                "v_L": report.parameters.v_L_source,
                "conditions": report.to_dict(),
            }
            files = {"gains.json": encode_json(document)}
        else:
            result = SCENARIOS[self.preset].run(self.run_options(), progress)
            files = result_files(result, command)
        return {**files, "job.json": encode_json(self.record())}


#: The families whose presets run under a reading profile: the thesis's Chapters 3-5 (a
#: gain table has Appendix C's readings, HyEQ's bouncing ball none).
READING_FAMILIES = ("seeking", "avoidance", "formation")


def plan(
    presets: Sequence[str],
    families: Mapping[str, str],
    quick: bool,
    reading: ReadingProfile | None = None,
) -> tuple[Job, ...]:
    """One job per preset, in order, with ``--quick``'s options if asked, under ``reading``
    (None: the default profile) where the preset is one of :data:`READING_FAMILIES`.

    Examples
    --------
    >>> plan(["figB-3"], {"figB-3": "avoidance"}, quick=True)[0].options
    {'runs': 2, 't_final': 60.0}
    """
    return tuple(
        Job(
            name,
            families[name],
            dict(QUICK_OPTIONS[families[name]]) if quick else {},
            reading if families[name] in READING_FAMILIES else None,
        )
        for name in dict.fromkeys(presets)
    )


class ReproductionFolder:
    """``DIR``: checked before any work, locked while open (use as a context manager).

    Parameters
    ----------
    path : str or pathlib.Path
        ``--out``.

    Raises
    ------
    OutputLocationError
        If ``DIR`` cannot hold a reproduction (see :func:`analysis.output.check_location`)
        or holds anything but ``presets`` and ``report``.
    """

    def __init__(self, path: str | Path) -> None:
        if os.path.exists(path) and not os.path.isdir(path):
            raise OutputLocationError(f"--out {path} is a file, not a folder")
        self.path = check_location(Path(path) / "report").parent  # the checks, one level down
        self._lock: FileLock | None = None
        self._check()

    def _check(self) -> None:
        if not self.path.exists():
            return
        if not self.path.is_dir():
            raise OutputLocationError(f"--out {self.path} is a file, not a folder")
        foreign = sorted(
            p.name
            for p in self.path.iterdir()
            # the report's own lock, and what an interrupted commit of it leaves
            if p.name not in ENTRIES and not p.name.startswith(".report.")
        )
        if foreign:
            shown = ", ".join(foreign[:5]) + (", ..." if len(foreign) > 5 else "")
            raise OutputLocationError(
                f"--out {self.path} holds files that are not a reproduction ({shown}); "
                "give a new or empty folder"
            )

    def __enter__(self) -> ReproductionFolder:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lock = FileLock(self.path.parent / f".{self.path.name}.lock")
        try:
            lock.acquire(timeout=0)
        except Timeout:
            raise FolderBusyError(
                f"--out {self.path} is being written by another hybridkit run; "
                "wait for it to finish or choose another --out"
            ) from None
        self._lock = lock
        try:
            self._check()  # again, under the lock
            (self.path / "presets").mkdir(parents=True, exist_ok=True)
        except BaseException:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc_info: Any) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def preset(self, name: str) -> Path:
        """The folder of preset ``name``."""
        return self.path / "presets" / name

    def finished(self, job: Job) -> bool:
        """Whether the folder of ``job`` holds that job's complete results (its manifest's
        files, of the sizes and SHA-256 it lists, and a ``job.json`` equal to the job)."""
        folder = self.preset(job.preset)
        try:
            manifest = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
            for name, entry in manifest["files"].items():
                data = (folder / Path(name).name).read_bytes()
                if (
                    len(data) != entry["bytes"]
                    or hashlib.sha256(data).hexdigest() != entry["sha256"]
                ):
                    return False
            return json.loads((folder / "job.json").read_text(encoding="utf-8")) == job.record()
        except (OSError, ValueError, KeyError, TypeError, AttributeError):
            return False

    def document(self, name: str, file: str) -> Mapping[str, Any]:
        """The decoded document ``file`` of preset ``name`` (untrusted: size and JSON checked).

        Raises
        ------
        ValueError
            If it is missing, larger than :data:`MAX_DOCUMENT`, or not a JSON object.
        """
        path = self.preset(name) / file
        return read_json_object(path, MAX_DOCUMENT, str(path))

    def commit(self, job: Job, files: Mapping[str, bytes], command: Sequence[str]) -> None:
        """Write a job's files as its folder, all at once."""
        with OutputFolder(check_location(self.preset(job.preset)), command) as folder:
            folder.commit(files)


_CONTEXT: tuple[ReproductionFolder, Sequence[str]] | None = None  # what forked workers use


def _worker() -> None:
    """In a forked worker: Ctrl-C (sent to the whole group) is the parent's to handle, SIGTERM
    ends the worker at once; both unblocked (the parent forks with them held back)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


def _run_one(job: Job, progress: Callable[[float], None] | None = None) -> tuple[Job, str | None]:
    folder, command = _CONTEXT
    try:
        files = job.files(command, progress)
    except Exception as error:  # a failed preset fails its claims, not the reproduction
        return job, f"{type(error).__name__}: {error}"
    folder.commit(job, files, command)
    return job, None


def run_jobs(
    folder: ReproductionFolder,
    jobs: Sequence[Job],
    *,
    command: Sequence[str],
    workers: int,
    progress: Callable[[float], None] | None,
    workloads: Mapping[str, Workload],
) -> Iterator[tuple[Job, str | None]]:
    """Run ``jobs`` (on ``workers`` forked processes, the longest first, or here in order with
    one); yield each job as it ends, with None or the error that failed it. Each finished
    job's folder is committed before it is yielded.

    Parameters
    ----------
    folder : ReproductionFolder
    jobs : sequence of Job
    command : sequence of str
        The command line, recorded in each folder.
    workers : int
    progress : callable or None
        Called with simulated seconds done (by each run with one worker, at each job's end
        with more).
    workloads : Mapping
        Each job's :class:`~analysis.scenarios.Workload`, by preset.
    """
    global _CONTEXT
    _CONTEXT = (folder, command)
    try:
        if workers == 1 or len(jobs) <= 1:
            for job in jobs:
                yield _run_one(job, progress)
            return
        context = multiprocessing.get_context("fork")
        with signals_deferred():  # a signal while forking would be lost in the fork hooks
            pool = context.Pool(min(workers, len(jobs)), _worker)
        # the longest first, so that the last to finish is a short one
        ordered = sorted(jobs, key=lambda j: -COST[j.family] * workloads[j.preset].total)
        with pool:
            for job, error in pool.imap_unordered(_run_one, ordered):
                if progress is not None:
                    progress(workloads[job.preset].total)
                yield job, error
    finally:
        _CONTEXT = None
