"""Output folders whose files appear together or not at all.

A command's results (``metrics.json``, its figures, ``manifest.json``) are one
folder, ``--out DIR``, and that folder is replaced as a whole:

1. **Checked before any work** (:func:`check_location`): ``DIR`` is not a
   file, not under a file, its nearest existing ancestor is writable, and if
   ``DIR`` exists it holds only files that hybridkit wrote there, so that
   replacing it deletes nothing else. The folder's ``manifest.json`` is
   untrusted input (:mod:`analysis._manifest`): a file counts as hybridkit's
   only if it is a plain file directly in ``DIR``, named by a valid manifest,
   with the size and SHA-256 recorded there; a manifest entry with a path
   (``../x``, ``/x``, ``a/b``) makes the whole manifest invalid. A file
   edited since hybridkit wrote it (``metrics.json``) is the user's.
2. **Locked** (:class:`OutputFolder`): the lock is ``PARENT/.DIR.lock``, held
   with `filelock <https://py-filelock.readthedocs.io>`_ for the whole run;
   ``PARENT/.DIR.owner`` names the holder's PID and command. A second run
   into the same folder is refused at once, naming the folder and that PID.
3. **Staged**: every file is written into a fresh sibling folder
   ``PARENT/.DIR.partial-XXXX`` (each file to a temporary file in that folder,
   flushed to disk, then renamed into its name); ``manifest.json``, with the
   size and SHA-256 of every other file, is written last.
4. **Committed** by two renames in ``PARENT``: the old ``DIR`` (if any) to
   ``PARENT/.DIR.previous-XXXX``, the staged folder to ``DIR`` (Ctrl-C and
   SIGTERM are held back until both are done). A reader sees
   the complete old set, the complete new set, or (between the two renames)
   no folder: ``metrics.json`` never names a figure other than the one beside
   it. Then the previous folder's files hybridkit wrote are deleted (verified
   as in step 1, again); anything else found there is kept and named in one
   line. Where ``DIR`` itself cannot be renamed (a mount point, such as a
   container's volume: ``EBUSY``, or ``EXDEV``), its files are replaced one
   by one inside it instead, each atomically, the manifest last (written
   first as ``.manifest.pending.json``, so that a crash leaves every file
   matching one of the two manifests): a reader may then see a mixed set
   for a moment. Where ``PARENT`` is not writable but ``DIR`` is (a mount
   point in a read-only parent: ``--out /out``), the lock and owner files are
   kept inside ``DIR`` under hidden names (``.hybridkit.lock``,
   ``.hybridkit.owner``, :func:`lock_place`) that are never results, and its
   files are replaced one by one in the same way.
5. **Recovered** on the next run into ``DIR`` (under the lock): a crash
   between the two renames leaves ``DIR`` missing and a ``.previous``
   folder, which is renamed back; a ``.previous`` folder beside ``DIR`` (a
   crash while deleting it) is deleted as in step 4; staged folders of
   killed runs are removed. Links named like these siblings are left alone.

A failure anywhere before the commit (disk full, Ctrl-C, SIGTERM) removes
the staged folder and leaves the previous results as they were.
"""

from __future__ import annotations

import errno
import glob
import hashlib
import json
import os
import shutil
import signal
import tempfile
import time
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from filelock import FileLock, Timeout

from analysis._manifest import (
    INSIDE_LOCK,
    INSIDE_OWNER,
    MANIFEST,
    PENDING,
    inventory,
    is_plain_name,
    kept_line,
)

__all__ = [
    "MANIFEST",
    "FolderBusyError",
    "OutputFolder",
    "OutputLocationError",
    "acquire_lock",
    "check_location",
    "check_name_lengths",
    "lock_place",
    "manifest_for",
    "replace_files",
    "signals_deferred",
    "writable",
    "write_atomic",
]

MANIFEST_VERSION = 1
#: Bytes the names beside an output folder add to its own (``.DIR.partial-TIME-RANDOM-PID``).
SIBLING_BYTES = 48
#: Bytes the paths in an output folder add to its own (``members/.part-00000.parquet.RANDOM.tmp``).
INSIDE_BYTES = 64
#: Why a folder cannot be renamed: a mount point (``EBUSY``), another file system (``EXDEV``).
UNMOVABLE = (errno.EBUSY, errno.EXDEV)


class OutputLocationError(ValueError):
    """``--out`` names a place results cannot be written (bad input, exit status 2)."""


class FolderBusyError(ValueError):
    """Another live run holds the output folder (exit status 2)."""


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder.

    The bytes go to a temporary file beside ``path``, are flushed to disk
    (``fsync``), and the file is renamed onto ``path`` (``os.replace``): a
    reader sees the old file or the new one, never a part. On any failure
    the temporary file is removed and ``path`` is untouched.

    Parameters
    ----------
    path : pathlib.Path
        Destination; its folder must exist.
    data : bytes
        The complete content.

    Examples
    --------
    >>> import tempfile
    >>> target = Path(tempfile.mkdtemp()) / "a.txt"
    >>> write_atomic(target, b"one"); write_atomic(target, b"two")
    >>> target.read_bytes(), sorted(p.name for p in target.parent.iterdir())
    (b'two', ['a.txt'])
    """
    fd, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        view = memoryview(data)
        while view:
            view = view[os.write(fd, view) :]
        os.fsync(fd)
    except BaseException:
        os.close(fd)
        os.unlink(temporary)
        raise
    os.close(fd)
    os.replace(temporary, path)


def _fsync_folder(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def check_location(path: str | Path, flag: str = "--out") -> Path:
    """Refuse an output folder that cannot be written, before any work.

    Parameters
    ----------
    path : str or pathlib.Path
        The requested folder (``Path("")`` is ``"."``: pass the user's text).
    flag : str
        Option named in messages; default ``"--out"``.

    Returns
    -------
    pathlib.Path
        ``path`` made absolute, with symbolic links resolved (a link to a folder, or
        a dangling one, leads to the folder that is written).

    Raises
    ------
    OutputLocationError
        If ``path`` is empty, the filesystem root, a file, under a file,
        not writable, too long a name for the file system
        (:func:`check_name_lengths`), or an existing folder holding files
        hybridkit did not write (which replacing it would delete).

    Examples
    --------
    >>> check_location("")
    Traceback (most recent call last):
    ...
    analysis.output.OutputLocationError: --out must name a folder, got ''
    """
    if not str(path).strip():
        raise OutputLocationError(f"{flag} must name a folder, got {str(path)!r}")
    # a symbolic link is followed: its target is the folder replaced, and the link kept
    try:
        os.path.realpath(path, strict=True)
    except OSError as error:  # a new folder or a dangling link (created), a file on the way
        if error.errno == errno.ELOOP:  # (said below); but a loop of links resolves nowhere
            raise OutputLocationError(f"{flag} {path}: {error.strerror}") from None
    target = Path(os.path.realpath(path))
    if target.parent == target:
        raise OutputLocationError(f"{flag} {path} is the filesystem root; name a folder in it")
    # os.path's tests, not Path's: they answer False for a name too long to look up
    ancestor = target.parent
    while not os.path.exists(ancestor):
        ancestor = ancestor.parent
    if not os.path.isdir(ancestor):
        raise OutputLocationError(f"{flag} {path} is under {ancestor}, which is a file")
    if os.path.exists(target) and not os.path.isdir(target):
        raise OutputLocationError(f"{flag} {path} is a file, not a folder")
    if os.path.isdir(target) and not writable(target):
        raise OutputLocationError(f"{flag} {path} is a folder that is not writable")
    if not writable(ancestor) and not os.path.isdir(target):  # else: kept inside it
        raise OutputLocationError(f"{flag} {path}: the folder {ancestor} is not writable")
    check_name_lengths(target, ancestor, path, flag)
    if os.path.isdir(target):
        kept = inventory(target).kept
        if kept:
            shown = ", ".join(kept[:5]) + (f", and {len(kept) - 5} more" if len(kept) > 5 else "")
            raise OutputLocationError(
                f"{flag} {path} holds files hybridkit did not write there ({shown}); "
                "replacing the folder would delete them: move them out, or give a new or "
                "empty folder"
            )
    return target


def _limit(folder: Path, name: str, default: int) -> int:
    try:
        return os.pathconf(folder, name)
    except (AttributeError, OSError, ValueError):  # no pathconf (Windows), or no such limit
        return default


def check_name_lengths(target: Path, ancestor: Path, path: str | Path, flag: str = "--out") -> None:
    """Refuse an output folder whose name, or whose files' paths, the file system cannot hold.

    The folder's siblings (lock, staging and previous folders) take its name
    plus up to :data:`SIBLING_BYTES` bytes, and its files' paths (with their
    temporary names) up to :data:`INSIDE_BYTES` bytes more than the folder's
    own, so the name may have at most ``NAME_MAX - SIBLING_BYTES`` bytes, every
    folder to be created at most ``NAME_MAX``, and the whole path at most
    ``PATH_MAX - 1 - SIBLING_BYTES - INSIDE_BYTES`` (the limits of the file
    system of ``ancestor``, else 255 and 4096; ``PATH_MAX`` counts the
    terminating NUL).

    Parameters
    ----------
    target : pathlib.Path
        The folder, absolute.
    ancestor : pathlib.Path
        Its nearest existing ancestor.
    path : str or pathlib.Path
        The folder as the user named it, for the message.
    flag : str
        Option named in messages; default ``"--out"``.

    Raises
    ------
    OutputLocationError
        Naming the part that is too long, its length and the limit.

    Examples
    --------
    >>> check_name_lengths(Path("/tmp") / ("a" * 240), Path("/tmp"), "a" * 240)
    Traceback (most recent call last):
    ...
    analysis.output.OutputLocationError: --out aaa...aaa: its name is 240 bytes long, ...
    """
    name_max = _limit(ancestor, "PC_NAME_MAX", 255)
    path_max = _limit(ancestor, "PC_PATH_MAX", 4096)
    shown = str(path) if len(str(path)) <= 60 else f"{str(path)[:3]}...{str(path)[-3:]}"
    name = len(os.fsencode(target.name))
    if name > name_max - SIBLING_BYTES:
        raise OutputLocationError(
            f"{flag} {shown}: its name is {name} bytes long, more than the "
            f"{name_max - SIBLING_BYTES} hybridkit can use there (the file system takes "
            f"{name_max} bytes per name, and the folder's lock and staging names add "
            f"{SIBLING_BYTES}): give a shorter name"
        )
    for part in target.relative_to(ancestor).parts[:-1]:
        if len(os.fsencode(part)) > name_max:
            raise OutputLocationError(
                f"{flag} {shown}: the folder name {part[:20]}... is "
                f"{len(os.fsencode(part))} bytes long, more than the file system's "
                f"{name_max}: give a shorter name"
            )
    whole, usable = len(os.fsencode(str(target))), path_max - 1 - SIBLING_BYTES - INSIDE_BYTES
    if whole > usable:
        raise OutputLocationError(
            f"{flag} {shown}: its path is {whole} bytes long, more than the {usable} "
            f"hybridkit can use (the file system takes {path_max - 1} bytes per path, and the "
            f"staging folder and the files in it add up to {SIBLING_BYTES + INSIDE_BYTES}): "
            "give a shorter path"
        )


@dataclass
class OutputFolder:
    """The lock on an output folder and the atomic commit of its files.

    Use as a context manager around the run; see the module docstring for
    the protocol. Construct only after :func:`check_location`.

    Parameters
    ----------
    path : pathlib.Path
        The output folder (absolute; the result of :func:`check_location`).
    command : sequence of str
        The command line, recorded in the owner file and the manifest.

    Examples
    --------
    >>> import tempfile
    >>> out = Path(tempfile.mkdtemp()) / "results"
    >>> with OutputFolder(check_location(out), ["hybridkit", "run"]) as folder:
    ...     written = folder.commit({"metrics.json": b"{}"})
    >>> sorted(p.name for p in out.iterdir())
    ['manifest.json', 'metrics.json']
    """

    path: Path
    command: Sequence[str] = ()
    _lock: FileLock | None = field(default=None, init=False, repr=False)
    notes: list[str] = field(default_factory=list, init=False)

    @property
    def _inside(self) -> bool:
        """Whether the lock and owner files are inside the folder (its parent not writable):
        then there is no staging folder, and its files are replaced one by one."""
        return lock_place(self.path) == self.path

    @property
    def _lock_path(self) -> Path:
        return _lock_file(self.path)

    @property
    def _owner_path(self) -> Path:
        if self._inside:
            return self.path / INSIDE_OWNER
        return self.path.parent / f".{self.path.name}.owner"

    def _siblings(self, kind: str) -> list[Path]:
        """Folders ``.DIR.KIND-*`` beside the folder (links to folders are not hybridkit's;
        none where the parent is not writable)."""
        if self._inside:
            return []
        found = self.path.parent.glob(f".{glob.escape(self.path.name)}.{kind}-*")
        return sorted(p for p in found if p.is_dir() and not p.is_symlink())

    def __enter__(self) -> OutputFolder:
        lock = acquire_lock(self.path)
        if lock is None:
            raise FolderBusyError(
                f"--out {self.path} is being written by another hybridkit run "
                f"({self._owner()}); wait for it to finish or choose another --out"
            )
        self._lock = lock
        try:
            owner = {"pid": os.getpid(), "command": list(self.command), "since": _now()}
            write_atomic(self._owner_path, json.dumps(owner).encode())
            self._recover()
            check_location(self.path)  # again, under the lock
        except BaseException:
            self._release()
            raise
        return self

    def __exit__(self, *exc_info: Any) -> None:
        for partial in self._siblings("partial"):
            if partial.name.endswith(f"-{os.getpid()}"):
                shutil.rmtree(partial, ignore_errors=True)
        self._release()

    def _owner(self, attempts: int = 40) -> str:
        # the holder writes its record just after taking the lock: allow it a moment
        for _ in range(attempts):
            try:
                owner = json.loads(self._owner_path.read_text(encoding="utf-8"))
                return f"PID {owner['pid']}, since {owner['since']}: {' '.join(owner['command'])}"
            except (OSError, ValueError, KeyError, TypeError):
                time.sleep(0.025)
        return f"PID unknown: its lock is {self._lock_path}"

    def _release(self) -> None:
        if self._lock is not None:
            self._owner_path.unlink(missing_ok=True)
            self._lock.release()
            self._lock = None

    def _recover(self) -> None:
        previous = self._siblings("previous")  # oldest first: the names hold the time
        if previous and not self.path.exists():
            os.rename(previous.pop(), self.path)
            self.notes.append(f"restored {self.path} from an interrupted commit")
        for old in previous:  # superseded sets whose deletion was interrupted
            self._discard(old)
        for partial in self._siblings("partial"):
            shutil.rmtree(partial, ignore_errors=True)

    def commit(self, files: Mapping[str, bytes]) -> list[Path]:
        """Write ``files`` as the folder's new content, all at once.

        Parameters
        ----------
        files : Mapping[str, bytes]
            File name (no folders) to content; :data:`MANIFEST` is added.

        Returns
        -------
        list of pathlib.Path
            The paths written, in the order of ``files``, then the manifest.

        Raises
        ------
        OSError
            If writing fails (e.g. the disk is full); the previous content
            of the folder is then as it was.
        """
        if self._lock is None:
            raise RuntimeError("OutputFolder.commit needs the folder's lock: use it in `with`")
        manifest_bytes = manifest_for(files, self.command)
        if self._inside:
            replace_files(self.path, files, manifest_bytes)
            self.notes.append(
                f"the folder holding {self.path} is not writable: its files were replaced one "
                "by one, the manifest last"
            )
            return [self.path / name for name in (*files, MANIFEST)]
        staging = Path(
            tempfile.mkdtemp(
                prefix=f".{self.path.name}.partial-{time.time_ns():x}-",
                suffix=f"-{os.getpid()}",
                dir=self.path.parent,
            )
        )
        os.chmod(staging, 0o777 & ~_umask())
        for name, data in files.items():
            write_atomic(staging / name, data)
        write_atomic(staging / MANIFEST, manifest_bytes)
        _fsync_folder(staging)
        previous, swapped = None, True
        with signals_deferred():  # Ctrl-C or SIGTERM between the renames waits for both
            if self.path.exists():
                previous = self.path.parent / f".{self.path.name}.previous-{time.time_ns():x}"
                try:
                    os.rename(self.path, previous)
                except OSError as error:
                    if error.errno not in UNMOVABLE:
                        raise
                    previous, swapped = None, False
            if swapped:
                os.rename(staging, self.path)
        if not swapped:
            shutil.rmtree(staging, ignore_errors=True)
            replace_files(self.path, files, manifest_bytes)
            self.notes.append(
                f"{self.path} cannot be renamed (a mount point?): its files were replaced one "
                "by one, the manifest last"
            )
        _fsync_folder(self.path.parent)
        if previous is not None:
            self._discard(previous)
        return [self.path / name for name in (*files, MANIFEST)]

    def _discard(self, previous: Path) -> None:
        """Delete what the previous run wrote (:func:`analysis._manifest.inventory`); keep
        anything else, and say so in one line."""
        found = inventory(previous)
        for name in found.ours:
            (previous / name).unlink(missing_ok=True)
        if found.kept:
            self.notes.append(kept_line(found.kept, previous))
        else:
            previous.rmdir()


def manifest_for(files: Mapping[str, bytes], command: Sequence[str]) -> bytes:
    """The bytes of the :data:`MANIFEST` of ``files``: each one's size and SHA-256, and the
    command that wrote them.

    Raises
    ------
    ValueError
        If a name is not a plain file name (:func:`analysis._manifest.is_plain_name`) or is
        one of the manifests'.

    Examples
    --------
    >>> json.loads(manifest_for({"a.txt": b""}, ["hybridkit"]))["files"]["a.txt"]["bytes"]
    0
    """
    for name in files:
        if not is_plain_name(name) or name in (MANIFEST, PENDING):
            raise ValueError(f"output file names must be plain and not {MANIFEST}: {name!r}")
    manifest = {
        "manifest_version": MANIFEST_VERSION,
        "command": list(command),
        "written": _now(),
        "files": {
            name: {"bytes": len(data), "sha256": hashlib.sha256(data).hexdigest()}
            for name, data in files.items()
        },
    }
    return (json.dumps(manifest, indent=2) + "\n").encode()


def replace_files(
    folder: Path,
    files: Mapping[str, bytes],
    manifest: bytes,
    ignore: frozenset[str] | set[str] = frozenset(),
) -> None:
    """Replace a folder's files one by one, each atomically (:func:`write_atomic`), where the
    folder itself is not swapped (a mount point: ``EBUSY``; another file system: ``EXDEV``;
    a study's folder): the new manifest first as :data:`PENDING`, so that at any moment
    each file matches the old manifest or the pending one, then the files, then
    :data:`MANIFEST`; then what only the old set had is deleted. The caller has refused
    files hybridkit did not write under the new names; those of other names are kept.

    Parameters
    ----------
    folder : pathlib.Path
        The folder, existing.
    files : Mapping[str, bytes]
        The new set (plain names).
    manifest : bytes
        Its manifest (:func:`manifest_for`).
    ignore : set of str, optional
        Entries that are not results (:func:`analysis._manifest.inventory`).
    """
    old = inventory(folder, ignore).ours - {*files, MANIFEST, PENDING}
    with signals_deferred():
        write_atomic(folder / PENDING, manifest)
        for name, data in files.items():
            write_atomic(folder / name, data)
        write_atomic(folder / MANIFEST, manifest)
        (folder / PENDING).unlink()
        for name in old:
            (folder / name).unlink(missing_ok=True)
        _fsync_folder(folder)


def writable(folder: str | Path) -> bool:
    """Whether files can be created and removed in ``folder`` (write and search access)."""
    return os.access(folder, os.W_OK | os.X_OK)


def lock_place(path: Path) -> Path:
    """Where the folder ``path``'s lock, owner and staging live: its parent, unless the
    parent is not writable while ``path`` is an existing, writable folder (a mount point
    such as ``--out /out`` in a container): then inside it, under hidden names
    (:data:`analysis._manifest.HIDDEN`) that are never results.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> lock_place(folder / "new") == folder
    True
    """
    if os.path.isdir(path) and not writable(path.parent) and writable(path):
        return path
    return path.parent


def _lock_file(path: Path) -> Path:
    if lock_place(path) == path:
        return path / INSIDE_LOCK
    return path.parent / f".{path.name}.lock"


def acquire_lock(path: Path) -> FileLock | None:
    """Take the lock of the folder ``path`` at once: ``PARENT/.DIR.lock`` (creating
    ``PARENT``), or ``DIR/.hybridkit.lock`` where the parent is not writable
    (:func:`lock_place`); None if another process holds it.

    Raises
    ------
    OutputLocationError
        If the lock file cannot be created there (a file system such as ``/proc`` that
        takes no new files, a full disk, a link in its place), naming it and why: not
        taken for a busy folder.
    """
    lock_path = _lock_file(path)
    lock_path.parent.mkdir(parents=True, exist_ok=True)
    try:  # not through a link: filelock truncates the file it opens
        os.close(os.open(lock_path, os.O_WRONLY | os.O_CREAT | getattr(os, "O_NOFOLLOW", 0), 0o666))
    except OSError as error:
        raise OutputLocationError(
            f"--out {path}: its lock file {lock_path} cannot be created ({error.strerror})"
        ) from None
    lock = FileLock(lock_path)
    try:
        lock.acquire(timeout=0)
    except Timeout:
        return None
    return lock


@contextmanager
def signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back for the duration (where the platform can): they are
    delivered when it ends. Processes forked meanwhile inherit the mask, and must
    unblock the two themselves.

    Examples
    --------
    >>> with signals_deferred():
    ...     pass  # a SIGTERM here is raised after the block
    """
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover - Windows
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _now() -> str:
    return time.strftime("%Y-%m-%dT%H:%M:%S%z")
