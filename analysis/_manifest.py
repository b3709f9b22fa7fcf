"""Which files of a folder hybridkit wrote, with its manifest read as untrusted input.

A results folder comes from anywhere (a colleague's archive, a download), so
its ``manifest.json`` proves nothing by itself. A file counts as written by
hybridkit, and so may be deleted or replaced, only when all of these hold:

* the manifest is a plain file (not a link) of at most :data:`MANIFEST_LIMIT`
  bytes holding a JSON object whose ``files`` maps plain file names (no
  separator, not ``.`` or ``..``, not absolute, no NUL) to
  ``{"bytes": int, "sha256": "<64 hex digits>"}``; a manifest with any other
  entry (``../victim.txt``, ``/etc/passwd``, ``sub/x``) is not one hybridkit
  wrote, and nothing it lists counts;
* the file is directly inside the folder and is a plain file (not a link,
  not a folder);
* its size and SHA-256 are those its entry records.

The manifest itself counts when it is valid. The lock and owner files a folder
holds when its parent is not writable (:data:`HIDDEN`) are neither. :data:`PENDING` is the manifest
of a set being written file by file (:class:`analysis.output.OutputFolder`
where the folder cannot be renamed); a file matching either counts.
Everything else is kept, and named with the reason.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import stat
from collections.abc import Collection
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "HIDDEN",
    "INSIDE_LOCK",
    "INSIDE_OWNER",
    "MANIFEST",
    "PENDING",
    "Inventory",
    "file_record",
    "inventory",
    "is_plain_name",
    "kept_line",
    "plain_status",
    "sha256_of",
]

#: Name of the file that lists what a folder's run wrote (written last).
MANIFEST = "manifest.json"
#: The manifest of a set being written file by file; removed when the set is complete.
PENDING = ".manifest.pending.json"
#: The lock and owner files of a folder whose parent is not writable, kept inside it
#: (:func:`analysis.output.lock_place`): never results, never listed.
INSIDE_LOCK = ".hybridkit.lock"
INSIDE_OWNER = ".hybridkit.owner"
HIDDEN = frozenset({INSIDE_LOCK, INSIDE_OWNER})
#: Largest manifest read [bytes]; hybridkit's own are a few hundred bytes per file.
MANIFEST_LIMIT = 1 << 20
_SHA256 = re.compile(r"^[0-9a-f]{64}$")


class _NotHybridkits(ValueError):
    """A manifest hybridkit did not write (the reason is the message)."""


@dataclass(frozen=True)
class Inventory:
    """A folder's entries split into those hybridkit wrote and the others.

    Attributes
    ----------
    ours : frozenset of str
        Names of plain files that match their manifest entry (and the valid manifests).
    reasons : dict of str to str
        Every other entry's name, with why it is not hybridkit's.
    """

    ours: frozenset[str]
    reasons: dict[str, str]

    def kept_of(self, names: Collection[str] | None = None) -> tuple[str, ...]:
        """The other entries (those of ``names`` only, if given) as ``"name (why)"``,
        sorted by name."""
        return tuple(
            f"{name} ({why})"
            for name, why in sorted(self.reasons.items())
            if names is None or name in names
        )

    @property
    def kept(self) -> tuple[str, ...]:
        """Every other entry, as ``"name (why)"``, sorted by name."""
        return self.kept_of()


def is_plain_name(name: object) -> bool:
    """Whether ``name`` names a file directly inside a folder (no path, no ``..``)."""
    return (
        isinstance(name, str)
        and name not in ("", ".", "..")
        and "\0" not in name
        and "/" not in name
        and (os.altsep is None or os.altsep not in name)
        and os.sep not in name
    )


def plain_status(path: Path) -> os.stat_result | None:
    """``path``'s status if it is a plain file (not a link, not a folder), else None."""
    try:
        status = os.lstat(path)
    except OSError:
        return None
    return status if stat.S_ISREG(status.st_mode) else None


def sha256_of(path: Path) -> str:
    """The SHA-256 of a file's bytes, read in blocks."""
    digest = hashlib.sha256()
    with open(path, "rb") as file:
        for block in iter(lambda: file.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _entries(path: Path) -> dict[str, tuple[int, str]]:
    """A manifest's entries (name to size and SHA-256); raises :class:`_NotHybridkits`."""
    status = plain_status(path)
    if status is None:
        raise _NotHybridkits("not a plain file")
    if status.st_size > MANIFEST_LIMIT:
        raise _NotHybridkits(f"{status.st_size} bytes, more than {MANIFEST_LIMIT}")
    try:
        document = json.loads(path.read_bytes().decode("utf-8"))
    except (OSError, ValueError) as error:
        raise _NotHybridkits(f"not readable JSON: {error}") from None
    files = document.get("files") if isinstance(document, dict) else None
    if not isinstance(files, dict):
        raise _NotHybridkits("no 'files' object")
    entries = {}
    for name, entry in files.items():
        if not is_plain_name(name) or name in (MANIFEST, PENDING):
            raise _NotHybridkits(f"entry {name!r} is not a plain file name")
        record = file_record(entry)
        if record is None:
            raise _NotHybridkits(f"entry {name!r} is not a size and a SHA-256 of 64 hex digits")
        entries[name] = record
    return entries


def file_record(entry: object) -> tuple[int, str] | None:
    """``(bytes, sha256)`` of a record ``{"bytes": int, "sha256": "<64 hex digits>"}``,
    or None for anything else."""
    size = entry.get("bytes") if isinstance(entry, dict) else None
    digest = entry.get("sha256") if isinstance(entry, dict) else None
    if isinstance(size, bool) or not isinstance(size, int) or size < 0:
        return None
    return (size, digest) if isinstance(digest, str) and _SHA256.match(digest) else None


def _why_kept(folder: Path, name: str, listed: list[tuple[int, str]]) -> str | None:
    """Why the entry ``name``, listed with the sizes and digests ``listed``, is not
    hybridkit's (None: it is)."""
    path = folder / name
    if path.is_symlink():
        return "a link"
    status = plain_status(path)
    if status is None:
        return "a folder" if path.is_dir() else "not a plain file"
    matching = [digest for size, digest in listed if size == status.st_size]
    if not matching:
        return "changed since hybridkit wrote it"
    try:
        return None if sha256_of(path) in matching else "changed since hybridkit wrote it"
    except OSError as error:
        return f"unreadable: {error.strerror}"


def inventory(folder: Path, ignore: frozenset[str] | set[str] = frozenset()) -> Inventory:
    """Split ``folder``'s entries into those hybridkit wrote and the others (module docstring).

    Parameters
    ----------
    folder : pathlib.Path
        An existing folder.
    ignore : set of str, optional
        Entries left out of both parts: those another record vouches for (a study's
        ``study.json`` and ``members``).

    Returns
    -------
    Inventory

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "mine.txt").write_text("the user's")
    >>> _ = (folder / MANIFEST).write_text('{"files": {"../mine.txt": {}}}')
    >>> for kept in inventory(folder).kept:
    ...     print(kept)
    manifest.json (not hybridkit's: entry '../mine.txt' is not a plain file name)
    mine.txt (not in its manifest)
    """
    listed: dict[str, list[tuple[int, str]]] = {}
    manifests: dict[str, str | None] = {}
    for name in (MANIFEST, PENDING):
        if not os.path.lexists(folder / name):
            continue
        try:
            for entry, record in _entries(folder / name).items():
                listed.setdefault(entry, []).append(record)
            manifests[name] = None
        except _NotHybridkits as error:
            manifests[name] = f"not hybridkit's: {error}"
    ours, kept = set(), {}
    for name in sorted(set(os.listdir(folder)) - set(ignore) - HIDDEN):
        if name in manifests:
            why = manifests[name]
        elif name in listed:
            why = _why_kept(folder, name, listed[name])
        else:
            why = "a link" if (folder / name).is_symlink() else "not in its manifest"
        if why is None:
            ours.add(name)
        else:
            kept[name] = why
    return Inventory(frozenset(ours), kept)


def kept_line(kept: tuple[str, ...] | list[str], where: Path, limit: int = 5) -> str:
    """One line naming what was kept: ``kept 2 files hybridkit did not write in DIR: a, b``.

    Examples
    --------
    >>> kept_line(["a (a link)", "b (not in its manifest)"], Path("/out"))
    'kept 2 files hybridkit did not write in /out: a (a link), b (not in its manifest)'
    """
    shown = ", ".join(kept[:limit]) + (
        f", and {len(kept) - limit} more" if len(kept) > limit else ""
    )
    files = "file" if len(kept) == 1 else "files"
    return f"kept {len(kept)} {files} hybridkit did not write in {where}: {shown}"
