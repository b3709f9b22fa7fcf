"""A study's folder: its configuration, one Parquet file per finished chunk, a lock.

Layout of ``DIR``::

    DIR/study.json                 the configuration and the hybridkit version (first),
                                   then the size and SHA-256 of each committed chunk
    DIR/members/part-00000.parquet one file per finished chunk: a Parquet dataset
    DIR/manifest.json              the size and SHA-256 of the study's results (last)
    DIR/...                        the results: summary and figures (when it completes)

``DIR/members`` is one dataset: ``pandas.read_parquet(DIR / "members")``,
``pyarrow.dataset.dataset(DIR / "members")`` and
``dask.dataframe.read_parquet(DIR / "members")`` open it directly. Each
chunk's file is written to a hidden temporary file beside it, flushed and
renamed (:func:`analysis.output.write_atomic`), so a file named
``part-*.parquet`` is always complete; readers skip the hidden files
(pyarrow ignores names starting with ``.`` or ``_``); then its size and
SHA-256 are recorded in ``study.json`` (rewritten atomically). Killing a run
at any moment loses only the chunks being computed.

No chunk file is trusted on ``resume``: a chunk counts as finished only if
its file is a plain file (not a link), its size and SHA-256 are those
recorded when it was committed, it reads whole (every data page decoded,
not only the footer), and it holds the chunk's rows: its columns and its
member ids. Any other file with a chunk's name (a copy or a link of
another chunk, a truncated or corrupt one, one committed by a killed run
before its record was written) is run again and replaced. Anything else in
``DIR/members`` that a Parquet reader would read (``part-00099.parquet``
beyond the study's chunks, another file, a folder) is refused before any
work, named: ``pandas.read_parquet(DIR / "members")`` would mix it in.

The study's results (the summary, the figures: every file but ``study.json``
and ``members``) are a run folder's files (:mod:`analysis._manifest`): the
folder's ``manifest.json`` records the size and SHA-256 of each when they are
written (:meth:`StudyFolder.commit_files`, one by one, the manifest last), and
a file counts as hybridkit's only if it matches. A file of a result's name that
does not (a user-edited ``summary.json``) is never replaced: the folder is
refused before any work when it names the results it will write
(``results``), and the results are not written when one appears during the
run; files of other names are kept, and named in one line.

The folder is locked for the run (``PARENT/.DIR.lock``, or ``DIR/.hybridkit.lock``
where the parent is not writable, as
:class:`analysis.output.OutputFolder` locks its folders). It is refused
before anything is written when it is a file, not writable, holds anything
but a study, holds another study (the stored configuration or hybridkit
version differs: the message names the differences), or holds this study
without ``resume``.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
from filelock import FileLock

from analysis import __version__
from analysis._manifest import (
    HIDDEN,
    MANIFEST,
    PENDING,
    file_record,
    inventory,
    kept_line,
    plain_status,
    sha256_of,
)
from analysis._untrusted import read_json_object
from analysis.output import (
    FolderBusyError,
    OutputLocationError,
    acquire_lock,
    check_location,
    check_name_lengths,
    manifest_for,
    replace_files,
    write_atomic,
)
from analysis.studies._chunks import RESULT_COLUMNS
from analysis.studies._config import StudyConfig

__all__ = ["CONFIG_FILE", "MEMBERS", "StudyFolder"]

#: The stored configuration.
CONFIG_FILE = "study.json"
#: The dataset of the members, one Parquet file per chunk.
MEMBERS = "members"
#: Layout version of a study folder (3: the chunks' records in ``study.json``; 4: the
#: results' in ``manifest.json``).
FORMAT = 4
#: The study's own entries, vouched for by ``study.json``: not results.
OWN = frozenset({CONFIG_FILE, MEMBERS})
#: Largest ``study.json`` read [bytes].
CONFIG_LIMIT = 64 << 20


def _document(config: StudyConfig, chunks: Mapping[int, tuple[int, str]]) -> dict[str, Any]:
    return {
        "format": FORMAT,
        "hybridkit": __version__,
        "config": config.to_dict(),
        "chunks": {str(i): {"bytes": n, "sha256": d} for i, (n, d) in sorted(chunks.items())},
    }


def _records(stored: Mapping[str, Any]) -> dict[int, tuple[int, str]]:
    """The chunks' records of a stored ``study.json``; malformed ones are left out (their
    chunks are run again)."""
    chunks = stored.get("chunks")
    records = {}
    for key, entry in (chunks if isinstance(chunks, dict) else {}).items():
        record = file_record(entry)
        if isinstance(key, str) and key.isdigit() and record is not None:
            records[int(key)] = record
    return records


def _differences(stored: Mapping[str, Any], wanted: Mapping[str, Any]) -> list[str]:
    differences = []
    for key in sorted(set(stored) | set(wanted)):
        if stored.get(key) != wanted.get(key):
            differences.append(f"{key} {stored.get(key)!r} (asked: {wanted.get(key)!r})")
    return differences


class StudyFolder:
    """The folder of one study, locked while open (use as a context manager).

    Parameters
    ----------
    path : str or pathlib.Path
        The folder (``--out``).
    config : StudyConfig
        The study it holds or will hold.
    resume : bool
        Continue the study the folder holds (it must be this one); default False.
    results : sequence of str, optional
        The names of the results the study will write when it completes
        (:meth:`commit_files`): a file of one of them that hybridkit did not write
        refuses the folder now.
    columns : sequence of str
        The result columns every chunk's file must have (besides ``member``); default
        a basin study's (:data:`~analysis.studies.RESULT_COLUMNS`). Any configuration
        with ``to_dict()``, ``n_chunks``, ``chunk(index) -> (point, first, stop)`` and
        ``chunk_member_ids(index)`` is stored the same way (``hybridkit falsify``'s too).

    Raises
    ------
    analysis.output.OutputLocationError
        (a ``ValueError``) When the folder cannot hold this study (module
        docstring), before anything is written.
    analysis.output.FolderBusyError
        When another run holds the folder.

    Examples
    --------
    >>> import tempfile
    >>> config = StudyConfig("fig3-8", region=(0.0, 1.0, 0.0, 1.0), grid=(1, 1))
    >>> out = Path(tempfile.mkdtemp()) / "study"
    >>> with StudyFolder(out, config) as folder:
    ...     folder.pending()
    [0]
    """

    def __init__(
        self,
        path: str | Path,
        config: StudyConfig,
        *,
        resume: bool = False,
        results: Sequence[str] = (),
        columns: Sequence[str] = RESULT_COLUMNS,
    ) -> None:
        existing = os.path.isdir(path) and str(path).strip()  # False for too long a name
        # links resolved as check_location does, so that one folder has one lock
        self.path = Path(os.path.realpath(path)) if existing else check_location(path)
        if existing:
            check_name_lengths(self.path, self.path.parent, path)
        self.config = config
        self.resume = resume
        self.results = tuple(results)
        self.columns = tuple(columns)
        self._lock: FileLock | None = None
        self._chunks: dict[int, tuple[int, str]] = {}  # committed: size and SHA-256
        self._finished: set[int] | None = None  # verified, once per opening
        self._check()

    @property
    def members_path(self) -> Path:
        return self.path / MEMBERS

    def _check(self) -> None:
        """Refuse a folder that holds anything but this study (or it, without resume)."""
        if not self.path.exists():
            return
        if not os.access(self.path, os.W_OK | os.X_OK):
            raise OutputLocationError(f"--out {self.path} is not writable")
        if not _is_study(self.path):
            entries = sorted(set(os.listdir(self.path)) - HIDDEN)
            if entries:
                shown = ", ".join(entries[:5]) + (", ..." if len(entries) > 5 else "")
                raise OutputLocationError(
                    f"--out {self.path} holds files that are not a basin study ({shown}); "
                    "give a new or empty folder"
                )
            return
        if self.members_path.exists() and not self.members_path.is_dir():
            raise OutputLocationError(
                f"--out {self.path}: its {MEMBERS} is a file, not the folder of the study's "
                "chunks; give another folder"
            )
        try:
            stored = read_json_object(self.path / CONFIG_FILE, CONFIG_LIMIT, CONFIG_FILE)
            if not isinstance(stored.get("config"), dict):
                raise ValueError("not an object with a 'config' object")
        except (OSError, ValueError) as error:
            raise OutputLocationError(
                f"--out {self.path}: its {CONFIG_FILE} cannot be read ({error}); "
                "give another folder"
            ) from None
        wanted = _document(self.config, {})
        differences = _differences(
            {"hybridkit": stored.get("hybridkit"), **stored["config"]},
            {"hybridkit": wanted["hybridkit"], **wanted["config"]},
        )
        if differences:
            raise OutputLocationError(
                f"--out {self.path} holds another study: " + "; ".join(differences)
            )
        self._chunks = _records(stored)
        self._finished = None
        stray = self._stray()
        if stray:
            shown = ", ".join(stray[:5]) + (
                f", and {len(stray) - 5} more" if len(stray) > 5 else ""
            )
            raise OutputLocationError(
                f"--out {self.path}: its {MEMBERS} folder holds files that are not this "
                f"study's chunks ({shown}), which a Parquet reader of {MEMBERS} would mix "
                "in: move them out of it"
            )
        blocking = self._blocking(self.results)
        if blocking:
            raise OutputLocationError(
                f"--out {self.path} holds files hybridkit did not write there "
                f"({', '.join(blocking)}), which completing the study would replace: "
                "move them out of it"
            )
        if not self.resume:
            done = len(self.finished())
            raise OutputLocationError(
                f"--out {self.path} already holds this study ({done} of "
                f"{self.config.n_chunks} chunks done): pass --resume to continue it, "
                "or give another folder"
            )

    def __enter__(self) -> StudyFolder:
        lock = acquire_lock(self.path)
        if lock is None:
            raise FolderBusyError(
                f"--out {self.path} is being written by another hybridkit run; "
                "wait for it to finish or choose another --out"
            )
        self._lock = lock
        try:
            self._check()  # again, under the lock
            # the configuration first: a folder killed before it is empty, so still usable
            self.path.mkdir(exist_ok=True)
            if not (self.path / CONFIG_FILE).exists():
                self._write_records()
            self.members_path.mkdir(exist_ok=True)
            for stale in self.members_path.glob(".part-*.tmp"):  # a killed run's
                if plain_status(stale) is not None:
                    stale.unlink(missing_ok=True)
        except BaseException:
            self._release()
            raise
        return self

    def __exit__(self, *exc_info: Any) -> None:
        self._release()

    def _release(self) -> None:
        if self._lock is not None:
            self._lock.release()
            self._lock = None

    def part(self, index: int) -> Path:
        """The file of chunk ``index``."""
        return self.members_path / f"part-{index:05d}.parquet"

    def _write_records(self) -> None:
        document = json.dumps(_document(self.config, self._chunks), indent=2) + "\n"
        write_atomic(self.path / CONFIG_FILE, document.encode())

    def _stray(self) -> list[str]:
        """Entries of ``members`` a Parquet reader would read that are no chunk's file (a
        chunk's name on a folder included); hidden ones (``.``, ``_``) are skipped."""
        if not self.members_path.is_dir():
            return []
        names = {self.part(i).name for i in range(self.config.n_chunks)}
        return sorted(
            name
            for name in os.listdir(self.members_path)
            if not name.startswith((".", "_"))
            and (name not in names or (self.members_path / name).is_dir())
        )

    def _stored(self) -> dict[int, Path]:
        """The chunk files in the dataset, by chunk index."""
        if not self.members_path.is_dir():
            return {}
        return {
            i: self.part(i) for i in range(self.config.n_chunks) if os.path.lexists(self.part(i))
        }

    def damaged(self) -> dict[int, str]:
        """The chunks whose files are not their committed tables (module docstring), each
        with what is wrong: they are run again, their files replaced."""
        return {
            index: problem
            for index, path in sorted(self._stored().items())
            if (problem := self._problem(index, path)) is not None
        }

    def _problem(self, index: int, path: Path) -> str | None:
        """What is wrong with chunk ``index``'s file, or None (module docstring)."""
        import pyarrow.parquet as pq

        status = plain_status(path)
        if status is None:
            return "a link" if path.is_symlink() else "not a plain file"
        record = self._chunks.get(index)
        if record is None:
            return f"not recorded in {CONFIG_FILE} as committed"
        if status.st_size != record[0] or sha256_of(path) != record[1]:
            return f"not the file committed (its size or SHA-256 is not {CONFIG_FILE}'s)"
        try:
            with open(path, "rb") as file:  # opened here: the path may not be UTF-8
                # every page (a corrupt one fails here); on this thread: Arrow's pool of
                # reader threads can abort the process at exit (apache/arrow#34314)
                table = pq.read_table(file, use_threads=False)
        except (OSError, ValueError) as error:  # pyarrow's ArrowInvalid is a ValueError
            return f"not a readable Parquet file: {error}"
        members = list(self.config.chunk_member_ids(index))
        if table.num_rows != len(members):
            return f"{table.num_rows} rows where the chunk has {len(members)} members"
        names = table.schema.names  # top-level: a list column is one name
        missing = [c for c in ("member", *self.columns) if c not in names]
        if missing:
            return f"no column {missing[0]!r}"
        if table.column("member").to_pylist() != members:
            return "the members of another chunk"
        return None

    def finished(self) -> set[int]:
        """The chunks whose files are in the dataset, whole (not :meth:`damaged`); verified
        once per opening, then kept up to date by :meth:`write`."""
        if self._finished is None:
            stored = self._stored()
            self._finished = {i for i, path in stored.items() if self._problem(i, path) is None}
        return set(self._finished)

    def pending(self) -> list[int]:
        """The chunks still to run, in order."""
        done = self.finished()
        return [i for i in range(self.config.n_chunks) if i not in done]

    def write(self, index: int, table: pd.DataFrame) -> None:
        """Store chunk ``index``'s table, atomically, then its record in ``study.json``."""
        if self._lock is None:
            raise RuntimeError("StudyFolder.write needs the folder's lock: use it in `with`")
        buffer = io.BytesIO()
        table.to_parquet(buffer, index=False)
        data = buffer.getvalue()
        write_atomic(self.part(index), data)
        self._chunks[index] = (len(data), hashlib.sha256(data).hexdigest())
        self._write_records()
        if self._finished is not None:
            self._finished.add(index)

    def _blocking(self, names: Sequence[str]) -> tuple[str, ...]:
        """The files of the results ``names`` (and their manifests) that hybridkit did not
        write, as ``"name (why)"``: writing the results would replace them."""
        if not names:
            return ()
        return inventory(self.path, OWN).kept_of({*names, MANIFEST, PENDING})

    def commit_files(self, files: Mapping[str, bytes], command: Sequence[str] = ()) -> list[str]:
        """Store the study's results beside the dataset (the summary, the figures) with their
        manifest, one by one, the manifest last (:func:`analysis.output.replace_files`),
        replacing only results hybridkit wrote (module docstring).

        Returns
        -------
        list of str
            Notes: one line naming the files kept beside them, if any.

        Raises
        ------
        FileExistsError
            If a file of one of these names (or of the manifests') is not hybridkit's:
            nothing is written, and the message names them.
        """
        if self._lock is None:
            raise RuntimeError("StudyFolder.commit_files needs the folder's lock: use it in `with`")
        if OWN & set(files):
            raise ValueError(f"study results cannot be named {CONFIG_FILE} or {MEMBERS}")
        manifest = manifest_for(files, command)
        blocking = self._blocking(list(files))
        if blocking:
            raise FileExistsError(
                f"{self.path} holds files hybridkit did not write ({', '.join(blocking)}), "
                "which the study's results would replace"
            )
        replace_files(self.path, files, manifest, OWN)
        kept = inventory(self.path, OWN).kept
        return [kept_line(kept, self.path)] if kept else []

    def table(self) -> pd.DataFrame:
        """Every finished member, in member order (the chunks' files, opened here: pyarrow
        takes only UTF-8 paths, and a path from a C locale's command line may not be)."""
        frames = []
        for index in sorted(self.finished()):
            with open(self.part(index), "rb") as file:
                frames.append(pd.read_parquet(file, use_threads=False))
        table = pd.concat(frames, ignore_index=True)
        return table.sort_values("member", kind="stable").reset_index(drop=True)


def _is_study(path: Path) -> bool:
    return path.is_dir() and (path / CONFIG_FILE).is_file()
