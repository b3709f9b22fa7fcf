"""The ledger: one record per claim of the thesis, read from TOML and validated on load.

A ledger file is a list of ``[[claim]]`` tables (the shipped one is
``analysis/claims/ledger.toml``)::

    [[claim]]
    id = "B-3.trapped"                 # unique: figure or table, a dot, what is claimed
    chapter = "B"                      # 3, 4, 5, 6, A, B or C: the report's table
    where = "Figure B-3 (caption)"     # where the thesis says it
    quote = "not capable of steering the ROSbot away from line M 4 out of 10 times"
    section = "reproduction-ledger"    # the docs/thesis-mapping.md section explaining it
    quick = true                       # optional: in `hybridkit reproduce --quick`
    predicate = { kind = "count", count = "figB-3:summary/n_failed",
                  runs = "figB-3:summary/n_runs", thesis = 4, of = 10, band = [2, 6] }

Every problem is reported before any run, as a :class:`LedgerError` naming
the file, the claim and the field: a missing or unknown field, a duplicate
id, a preset that does not exist, a metric its document does not have.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from analysis._untrusted import read_bounded
from analysis.claims._catalogue import check_reference
from analysis.claims._predicates import Predicate, predicate_from
from hybrid.validate import parse_toml

__all__ = [
    "CHAPTERS",
    "LEDGER_PATH",
    "Claim",
    "LedgerError",
    "load_ledger",
    "parse_ledger",
    "select",
]

#: The shipped ledger.
LEDGER_PATH = Path(__file__).with_name("ledger.toml")
#: The report's tables, in the thesis's order: Chapters 3 to 6, then Appendices A to C.
CHAPTERS = ("3", "4", "5", "6", "A", "B", "C")
#: Largest ledger file read [bytes]: a ledger is text a person writes.
MAX_BYTES = 1 << 20

_ID = re.compile(r"^[0-9A-C][0-9A-Za-z-]*(\.[0-9A-Za-z_-]+)+$")
_SECTION = re.compile(r"^[a-z0-9][a-z0-9_-]*$")
_REQUIRED = ("id", "chapter", "where", "quote", "section", "predicate")
_OPTIONAL = ("quick",)


class LedgerError(ValueError):
    """A ledger that cannot be used (bad input: exit status 2)."""


@dataclass(frozen=True)
class Claim:
    """One claim of the thesis, and how to check it.

    Parameters
    ----------
    id : str
        Unique, e.g. ``"B-3.trapped"``.
    chapter : str
        One of :data:`CHAPTERS`.
    where : str
        Figure, table or section of the thesis.
    quote : str
        The words it rests on (short).
    section : str
        Anchor of the section of ``docs/thesis-mapping.md`` that explains the reading.
    predicate : Predicate
        What is checked (:mod:`analysis.claims._predicates`).
    quick : bool
        Whether ``--quick`` checks it; default False.
    """

    id: str
    chapter: str
    where: str
    quote: str
    section: str
    predicate: Predicate
    quick: bool = False

    @property
    def presets(self) -> tuple[str, ...]:
        """The presets (and gain tables) it reads, each once, in order of mention."""
        return tuple(dict.fromkeys(r.preset for r in self.predicate.references))


def _text(record: Mapping[str, Any], key: str) -> str:
    value = record[key]
    if not isinstance(value, str) or not value.strip():
        raise ValueError(f"{key} must be non-empty text, got {value!r}")
    return value.strip()


def _claim(record: Any) -> Claim:
    if not isinstance(record, Mapping):
        raise ValueError(f"must be a table, got {record!r}")
    for key in _REQUIRED:
        if key not in record:
            raise ValueError(f"missing field {key} (a claim has {', '.join(_REQUIRED)})")
    unknown = sorted(set(record) - {*_REQUIRED, *_OPTIONAL})
    if unknown:
        fields = ", ".join((*_REQUIRED, *_OPTIONAL))
        raise ValueError(f"unknown field {unknown[0]} (a claim has {fields})")
    chapter = record["chapter"]
    if chapter not in CHAPTERS:
        raise ValueError(f"chapter must be one of {', '.join(CHAPTERS)}, got {chapter!r}")
    section = _text(record, "section")
    if not _SECTION.match(section):
        raise ValueError(
            f"section must be a heading anchor of docs/thesis-mapping.md (lower case, digits, "
            f"-), got {section!r}"
        )
    quick = record.get("quick", False)
    if not isinstance(quick, bool):
        raise ValueError(f"quick must be true or false, got {quick!r}")
    predicate = predicate_from(record["predicate"])
    for reference in predicate.references:
        try:
            check_reference(reference)
        except ValueError as error:
            raise ValueError(f"predicate: {error}") from None
    return Claim(
        id=_text(record, "id"),
        chapter=chapter,
        where=_text(record, "where"),
        quote=_text(record, "quote"),
        section=section,
        predicate=predicate,
        quick=quick,
    )


def parse_ledger(document: Mapping[str, Any], source: str = "the ledger") -> tuple[Claim, ...]:
    """Validate a decoded ledger and build its claims.

    Parameters
    ----------
    document : Mapping
        The decoded TOML: ``{"claim": [{...}, ...]}``.
    source : str
        Named in messages (the file).

    Returns
    -------
    tuple of Claim
        In the file's order.

    Raises
    ------
    LedgerError
        ``"SOURCE: claim ID: FIELD ..."`` for the first problem found.

    Examples
    --------
    >>> parse_ledger({"claim": [{"id": "B-3.trapped", "chapter": "B"}]})
    Traceback (most recent call last):
    ...
    analysis.claims._ledger.LedgerError: the ledger: claim B-3.trapped: missing field where ...
    """
    unknown = sorted(set(document) - {"claim"})
    if unknown:
        raise LedgerError(f"{source}: unknown top-level key {unknown[0]!r}; a ledger has [[claim]]")
    records = document.get("claim")
    if not isinstance(records, list) or not records:
        raise LedgerError(f"{source}: no claims: a ledger is a list of [[claim]] tables")
    claims: dict[str, Claim] = {}
    for number, record in enumerate(records, 1):
        name = record.get("id") if isinstance(record, Mapping) else None
        label = f"claim {name}" if isinstance(name, str) and name.strip() else f"claim {number}"
        try:
            if isinstance(name, str) and not _ID.match(name.strip()):
                raise ValueError(
                    f"id must be FIGURE.WHAT, e.g. 'B-3.trapped' or '5-1.gains', got {name!r}"
                )
            claim = _claim(record)
        except ValueError as error:
            raise LedgerError(f"{source}: {label}: {error}") from None
        if claim.id in claims:
            raise LedgerError(f"{source}: {label}: id is used twice (claims {number} and earlier)")
        claims[claim.id] = claim
    return tuple(claims.values())


def load_ledger(path: str | Path = LEDGER_PATH) -> tuple[Claim, ...]:
    """Read and validate a ledger file.

    Parameters
    ----------
    path : str or pathlib.Path
        A TOML ledger; default the shipped one (:data:`LEDGER_PATH`).

    Returns
    -------
    tuple of Claim

    Raises
    ------
    LedgerError
        If the file cannot be read, is larger than 1 MiB, is not TOML, or
        holds a claim that does not validate (see :func:`parse_ledger`).

    Examples
    --------
    >>> claims = load_ledger()
    >>> claims[0].id
    '3-7.time_to_source'
    """
    path = Path(path)
    try:
        data = read_bounded(path, MAX_BYTES, f"--ledger {path}")
    except ValueError as error:
        raise LedgerError(str(error)) from None
    try:
        document = parse_toml(data.decode("utf-8"), f"--ledger {path}")
    except UnicodeDecodeError as error:
        raise LedgerError(f"--ledger {path}: not a UTF-8 text file ({error})") from None
    except ValueError as error:
        raise LedgerError(str(error)) from None
    return parse_ledger(document, source=str(path))


def select(
    claims: Sequence[Claim], only: Sequence[str] = (), quick: bool = False
) -> tuple[Claim, ...]:
    """The claims ``--only`` and ``--quick`` select, in the ledger's order.

    Parameters
    ----------
    claims : sequence of Claim
    only : sequence of str
        Chapters (``"B"``, ``"4"``) or claim ids; empty: every claim.
    quick : bool
        Only the claims marked ``quick``.

    Returns
    -------
    tuple of Claim

    Raises
    ------
    ValueError
        For a name that is neither a chapter nor an id (with the closest ids),
        or a selection with no claim in it.
    """
    from hybrid.validate import did_you_mean

    ids = {c.id for c in claims}
    for name in only:
        if name not in CHAPTERS and name not in ids:
            raise ValueError(
                f"--only {name!r} is neither a chapter ({', '.join(CHAPTERS)}) nor a claim id"
                f"{did_you_mean(name, ids)}"
            )
    chosen = tuple(
        c
        for c in claims
        if (not only or c.chapter in only or c.id in only) and (c.quick or not quick)
    )
    if not chosen:
        asked = " ".join(["--quick"] * quick + [f"--only {' '.join(only)}"] * bool(only))
        raise ValueError(f"{asked} selects no claim; --quick takes the claims marked quick")
    return chosen
