"""A study's folder: its configuration, one Parquet file per finished chunk, a lock.

Layout of ``DIR``::

    DIR/study.json                 the configuration and the hybridkit version (first)
    DIR/members/part-00000.parquet one file per finished chunk: a Parquet dataset
    DIR/...                        the summary and figures (written when it completes)

``DIR/members`` is one dataset: ``pandas.read_parquet(DIR / "members")``,
``pyarrow.dataset.dataset(DIR / "members")`` and
``dask.dataframe.read_parquet(DIR / "members")`` open it directly. Each
chunk's file is written to a hidden temporary file beside it, flushed and
renamed (:func:`analysis.output.write_atomic`), so a file named
``part-*.parquet`` is always complete; readers skip the hidden files
(pyarrow ignores names starting with ``.`` or ``_``). Killing a run at any
moment loses only the chunks being computed.

The folder is locked for the run (``PARENT/.DIR.lock``, as
:class:`analysis.output.OutputFolder` locks its folders). It is refused
before anything is written when it is a file, not writable, holds anything
but a study, holds another study (the stored configuration or hybridkit
version differs: the message names the differences), or holds this study
without ``resume``.
"""

from __future__ import annotations

import io
import json
import os
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
from filelock import FileLock, Timeout

from analysis import __version__
from analysis.output import (
    FolderBusyError,
    OutputLocationError,
    check_location,
    check_name_lengths,
    write_atomic,
)
from analysis.studies._chunks import RESULT_COLUMNS
from analysis.studies._config import StudyConfig

__all__ = ["CONFIG_FILE", "MEMBERS", "StudyFolder"]

#: The stored configuration.
CONFIG_FILE = "study.json"
#: The dataset of the members, one Parquet file per chunk.
MEMBERS = "members"
#: Layout version of a study folder.
FORMAT = 2
_PART = re.compile(r"^part-(\d{5,})\.parquet$")


def _document(config: StudyConfig) -> dict[str, Any]:
    return {"format": FORMAT, "hybridkit": __version__, "config": config.to_dict()}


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
    columns : sequence of str
        The result columns every chunk's file must have (besides ``member``); default
        a basin study's (:data:`~analysis.studies.RESULT_COLUMNS`). Any configuration
        with ``to_dict()``, ``n_chunks`` and ``chunk(index) -> (point, first, stop)``
        is stored the same way (``hybridkit falsify``'s too).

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
        columns: Sequence[str] = RESULT_COLUMNS,
    ) -> None:
        existing = os.path.isdir(path) and str(path).strip()  # False for too long a name
        # links resolved as check_location does, so that one folder has one lock
        self.path = Path(os.path.realpath(path)) if existing else check_location(path)
        if existing:
            check_name_lengths(self.path, self.path.parent, path)
        self.config = config
        self.resume = resume
        self.columns = tuple(columns)
        self._lock: FileLock | None = None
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
            entries = sorted(p.name for p in self.path.iterdir())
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
            stored = json.loads((self.path / CONFIG_FILE).read_text(encoding="utf-8"))
            if not isinstance(stored, dict) or not isinstance(stored.get("config"), dict):
                raise ValueError("not an object with a 'config' object")
        except (OSError, ValueError) as error:
            raise OutputLocationError(
                f"--out {self.path}: its {CONFIG_FILE} cannot be read ({error}); "
                "give another folder"
            ) from None
        wanted = _document(self.config)
        differences = _differences(
            {"hybridkit": stored.get("hybridkit"), **stored["config"]},
            {"hybridkit": wanted["hybridkit"], **wanted["config"]},
        )
        if differences:
            raise OutputLocationError(
                f"--out {self.path} holds another study: " + "; ".join(differences)
            )
        if not self.resume:
            done = len(self.finished())
            raise OutputLocationError(
                f"--out {self.path} already holds this study ({done} of "
                f"{self.config.n_chunks} chunks done): pass --resume to continue it, "
                "or give another folder"
            )

    def __enter__(self) -> StudyFolder:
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
            # the configuration first: a folder killed before it is empty, so still usable
            self.path.mkdir(exist_ok=True)
            if not (self.path / CONFIG_FILE).exists():
                document = json.dumps(_document(self.config), indent=2) + "\n"
                write_atomic(self.path / CONFIG_FILE, document.encode())
            self.members_path.mkdir(exist_ok=True)
            for stale in self.members_path.glob(".part-*.tmp"):  # a killed run's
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

    def _stored(self) -> dict[int, Path]:
        """The chunk files in the dataset, by chunk index."""
        if not self.members_path.is_dir():
            return {}
        found = ((_PART.match(p.name), p) for p in self.members_path.iterdir())
        return {int(m[1]): p for m, p in found if m and int(m[1]) < self.config.n_chunks}

    def damaged(self) -> dict[int, str]:
        """The chunks whose files are not their tables (truncated, not Parquet, other rows
        or columns), each with what is wrong: they are run again, their files replaced."""
        return {
            index: problem
            for index, path in sorted(self._stored().items())
            if (problem := self._problem(index, path)) is not None
        }

    def _problem(self, index: int, path: Path) -> str | None:
        """What is wrong with chunk ``index``'s file (its Parquet footer), or None."""
        import pyarrow.parquet as pq

        try:
            with open(path, "rb") as file:  # opened here: the path may not be UTF-8
                metadata = pq.read_metadata(file)
        except (OSError, ValueError) as error:  # pyarrow's ArrowInvalid is a ValueError
            return f"not a readable Parquet file: {error}"
        _, first, stop = self.config.chunk(index)
        if metadata.num_rows != stop - first:
            return f"{metadata.num_rows} rows where the chunk has {stop - first} members"
        names = metadata.schema.to_arrow_schema().names  # top-level: a list column is one name
        missing = [c for c in ("member", *self.columns) if c not in names]
        if missing:
            return f"no column {missing[0]!r}"
        return None

    def finished(self) -> set[int]:
        """The chunks whose files are in the dataset, whole (not :meth:`damaged`)."""
        stored = self._stored()
        return {i for i, path in stored.items() if self._problem(i, path) is None}

    def pending(self) -> list[int]:
        """The chunks still to run, in order."""
        done = self.finished()
        return [i for i in range(self.config.n_chunks) if i not in done]

    def write(self, index: int, table: pd.DataFrame) -> None:
        """Store chunk ``index``'s table, atomically."""
        if self._lock is None:
            raise RuntimeError("StudyFolder.write needs the folder's lock: use it in `with`")
        buffer = io.BytesIO()
        table.to_parquet(buffer, index=False)
        write_atomic(self.part(index), buffer.getvalue())

    def write_file(self, name: str, data: bytes) -> Path:
        """Store a file beside the dataset (the summary, a figure), atomically."""
        if Path(name).name != name or name in (CONFIG_FILE, MEMBERS):
            raise ValueError(f"study file names must be plain, not {CONFIG_FILE}: {name!r}")
        write_atomic(self.path / name, data)
        return self.path / name

    def table(self) -> pd.DataFrame:
        """Every finished member, in member order (the chunks' files, opened here: pyarrow
        takes only UTF-8 paths, and a path from a C locale's command line may not be)."""
        frames = []
        for index in sorted(self.finished()):
            with open(self.part(index), "rb") as file:
                frames.append(pd.read_parquet(file))
        table = pd.concat(frames, ignore_index=True)
        return table.sort_values("member", kind="stable").reset_index(drop=True)


def _is_study(path: Path) -> bool:
    return path.is_dir() and (path / CONFIG_FILE).is_file()
