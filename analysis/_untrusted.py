"""Files hybridkit reads are untrusted (a study's ``study.json``, a ledger, a preset's
document, a ``claims.json``): their size is bounded before they are decoded."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["read_bounded", "read_json_object"]


def read_bounded(path: Path, limit: int, what: str) -> bytes:
    """The bytes of ``path``, refused past ``limit`` before they are all read.

    Parameters
    ----------
    path : pathlib.Path
    limit : int
        Largest size accepted [bytes].
    what : str
        How messages name the file (``"--ledger mine.toml"``).

    Raises
    ------
    ValueError
        ``"WHAT: cannot be read (...)"`` or ``"WHAT: larger than LIMIT bytes"``.

    Examples
    --------
    >>> read_bounded(Path("/nonexistent"), 10, "--ledger /nonexistent")
    Traceback (most recent call last):
    ...
    ValueError: --ledger /nonexistent: cannot be read (No such file or directory)
    """
    try:
        with path.open("rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        raise ValueError(f"{what}: cannot be read ({error.strerror or error})") from None
    if len(data) > limit:
        raise ValueError(f"{what}: larger than {limit} bytes")
    return data


def read_json_object(path: Path, limit: int, what: str) -> dict[str, Any]:
    """``path`` decoded as a JSON object, its size bounded first (:func:`read_bounded`).

    Parameters
    ----------
    path : pathlib.Path
    limit : int
        Largest size accepted [bytes].
    what : str
        How messages name the file.

    Returns
    -------
    dict

    Raises
    ------
    ValueError
        Naming ``what``: unreadable, too large, not JSON, or not an object.
    """
    try:
        document = json.loads(read_bounded(path, limit, what))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{what}: not JSON ({error})") from None
    if not isinstance(document, dict):
        raise ValueError(f"{what}: not a JSON object")
    return document
