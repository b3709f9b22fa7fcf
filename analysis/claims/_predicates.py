"""The kinds of claim a thesis makes, as predicates over the values its presets' documents hold.

- :class:`Value`: a number the thesis prints, within a tolerance
  (``|ours - thesis| <= tolerance * |thesis|``, or an absolute one).
- :class:`Count`: "4 out of 10": a count of runs inside a band scaled to the
  runs made (``2 <= count * 10 / runs <= 6``).
- :class:`Compare`: a trend or an ordering, ``left < right`` or ``left > right``
  (between two presets: "increasing ω decreases the time"; or within one:
  "the first follower has a significantly higher ISE").
- :class:`Ratio`: "similar": ``left / right`` inside a band.
- :class:`Holds`: a verdict, true or false (an inequality of Appendix C).
- :class:`Outcome`: an outcome the thesis names ("a follower crashes").
- :class:`NotCheckable`: the thesis gives nothing to check against; the reason says why.

Each predicate names what it reads (:attr:`references`) and judges the values
read (:meth:`judge`); none computes a metric.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from analysis.claims._documents import Reference, parse_reference

__all__ = [
    "PREDICATES",
    "Compare",
    "Count",
    "Holds",
    "NotCheckable",
    "Outcome",
    "Predicate",
    "Ratio",
    "Status",
    "Value",
    "Verdict",
    "predicate_from",
]


class Status(enum.Enum):
    """Where a claim stands after a reproduction."""

    REPRODUCED = "reproduced"
    NOT_REPRODUCED = "not reproduced"
    NOT_CHECKABLE = "not checkable"


@dataclass(frozen=True)
class Verdict:
    """A predicate's judgement: the status, both sides and the one-line comparison.

    Parameters
    ----------
    status : Status
    thesis : Any
        The thesis's value (a number, a pair, a boolean, or None).
    measured : Any
        Ours, read from the documents (None: not defined, e.g. no run arrived).
    comparison : str
        What was compared, in words, e.g. ``"183.2 s is within 20 % of 176.8 s"``.
    """

    status: Status
    thesis: Any
    measured: Any
    comparison: str


def show(value: Any) -> str:
    """A value as the report prints it: 4 significant digits, ``-`` for not defined.

    Examples
    --------
    >>> show(176.83333), show(None), show(True), show(4)
    ('176.8', '-', 'true', '4')
    """
    if value is None:
        return "-"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return ", ".join(show(v) for v in value)
    return str(value)


def between(band: tuple[float, float]) -> str:
    """A band as the report prints it.

    Examples
    --------
    >>> between((2, 6)), between((1, 1)), between((1.5, math.inf))
    ('2-6', '1', '>= 1.5')
    """
    low, high = band
    if high == math.inf:
        return f">= {show(low)}"
    return show(low) if low == high else f"{show(low)}-{show(high)}"


def _number(value: Any, reference: Reference) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{reference} is {value!r}, not a number")
    return float(value) if math.isfinite(value) else None


def _judged(holds: bool | None, thesis: Any, measured: Any, comparison: str) -> Verdict:
    status = Status.REPRODUCED if holds else Status.NOT_REPRODUCED
    return Verdict(status, thesis, measured, comparison)


Read = Callable[[Reference], Any]


@dataclass(frozen=True)
class Value:
    """The thesis's number, within a relative ``tolerance`` or an ``absolute`` one.

    Parameters
    ----------
    of : Reference
    thesis : float
    tolerance : float or None
        Relative: ``|ours - thesis| <= tolerance * |thesis|``.
    absolute : float or None
        Absolute: ``|ours - thesis| <= absolute``. Exactly one of the two is given.

    Examples
    --------
    >>> v = Value(parse_reference("figA-2:summary/time_to_source"), 176.8, tolerance=0.2)
    >>> v.judge(lambda ref: 150.0).status
    <Status.REPRODUCED: 'reproduced'>
    >>> v.judge(lambda ref: None).comparison
    'not defined (e.g. no run arrived), against 176.8 +- 20 %'
    """

    of: Reference
    thesis: float
    tolerance: float | None = None
    absolute: float | None = None

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.of,)

    def _band(self) -> str:
        return (
            f"{self.tolerance:.0%}".replace("%", " %") if self.tolerance else f"{self.absolute:g}"
        )

    def judge(self, read: Read) -> Verdict:
        """Compare the value read with the thesis's."""
        ours = _number(read(self.of), self.of)
        wanted = f"{show(self.thesis)} +- {self._band()}"
        if ours is None:
            return _judged(
                False, self.thesis, None, f"not defined (e.g. no run arrived), against {wanted}"
            )
        allowed = self.absolute if self.absolute is not None else self.tolerance * abs(self.thesis)
        holds = abs(ours - self.thesis) <= allowed
        return _judged(
            holds, self.thesis, ours, f"{show(ours)} {'in' if holds else 'outside'} {wanted}"
        )


@dataclass(frozen=True)
class Count:
    """A count of ``thesis`` runs of ``of``, reproduced when ``count * of / runs`` is in ``band``.

    Parameters
    ----------
    count : Reference
        The count, e.g. ``figB-3:summary/n_failed``.
    runs : Reference
        The runs made, e.g. ``figB-3:summary/n_runs``.
    thesis : int
        The thesis's count.
    of : int
        The thesis's runs.
    band : tuple of float
        Counts out of ``of`` that reproduce the claim, inclusive.

    Examples
    --------
    >>> c = Count(parse_reference("figB-3:summary/n_failed"),
    ...           parse_reference("figB-3:summary/n_runs"), 4, 10, (2, 6))
    >>> c.judge({c.count: 7, c.runs: 10}.get).comparison
    '7 of 10 outside 2-6 of 10'
    >>> c.judge({c.count: 1, c.runs: 2}.get).status.value
    'reproduced'
    """

    count: Reference
    runs: Reference
    thesis: int
    of: int
    band: tuple[float, float]

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.count, self.runs)

    def judge(self, read: Read) -> Verdict:
        """Scale the count read to the thesis's runs and compare it with the band."""
        n, runs = _number(read(self.count), self.count), _number(read(self.runs), self.runs)
        band = f"{between(self.band)} of {self.of}"
        thesis = f"{self.thesis} of {self.of}"
        if n is None or not runs:
            return _judged(False, thesis, None, f"no count, against {band}")
        scaled = n * self.of / runs
        holds = self.band[0] <= scaled <= self.band[1]
        measured = f"{show(int(n))} of {show(int(runs))}"
        return _judged(holds, thesis, measured, f"{measured} {'in' if holds else 'outside'} {band}")


_RELATIONS = {"<": lambda a, b: a < b, ">": lambda a, b: a > b}


@dataclass(frozen=True)
class Compare:
    """A trend or an ordering: ``left relation right``, ``relation`` ``"<"`` or ``">"``.

    Parameters
    ----------
    left, right : Reference
    relation : str
    thesis : tuple of float or None
        The thesis's two numbers, where it prints them.

    Examples
    --------
    >>> c = Compare(parse_reference("figA-2:summary/time_to_source"), ">",
    ...             parse_reference("figA-4:summary/time_to_source"), (176.8, 168.1))
    >>> c.judge({c.left: 200.0, c.right: 210.0}.get).comparison
    'figA-2:summary/time_to_source > figA-4:summary/time_to_source: 200, 210 (it is not)'
    """

    left: Reference
    relation: str
    right: Reference
    thesis: tuple[float, float] | None = None

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.left, self.right)

    def judge(self, read: Read) -> Verdict:
        """Order the two values read."""
        a, b = _number(read(self.left), self.left), _number(read(self.right), self.right)
        said = f"{self.left} {self.relation} {self.right}"
        thesis = list(self.thesis) if self.thesis is not None else self.relation
        if a is None or b is None:
            return _judged(False, thesis, [a, b], f"{said}: {show([a, b])} (not defined)")
        holds = _RELATIONS[self.relation](a, b)
        return _judged(
            holds, thesis, [a, b], f"{said}: {show([a, b])} ({'it is' if holds else 'it is not'})"
        )


@dataclass(frozen=True)
class Ratio:
    """ "Similar": ``left / right`` inside ``band``.

    Parameters
    ----------
    left, right : Reference
    band : tuple of float
        Ratios that reproduce the claim, inclusive (``(0.5, 2.0)``: within a factor of 2;
        ``(1.5, inf)``: at least 1.5, ``inf`` in the ledger's TOML).

    Examples
    --------
    >>> r = Ratio(parse_reference("figC-1:runs/0/followers/0/ise"),
    ...           parse_reference("figC-1:runs/0/followers/1/ise"), (0.5, 2.0))
    >>> r.judge({r.left: 3.0, r.right: 2.0}.get).measured
    1.5
    """

    left: Reference
    right: Reference
    band: tuple[float, float]

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.left, self.right)

    def judge(self, read: Read) -> Verdict:
        """Divide the values read and compare the ratio with the band."""
        a, b = _number(read(self.left), self.left), _number(read(self.right), self.right)
        band = between(self.band)
        thesis = f"ratio {band}"
        if a is None or not b:
            return _judged(False, thesis, None, f"{self.left} / {self.right} not defined")
        ratio = a / b
        holds = self.band[0] <= ratio <= self.band[1]
        said = f"{self.left} / {self.right} = {show(ratio)}"
        return _judged(holds, thesis, ratio, f"{said} {'in' if holds else 'outside'} {band}")


@dataclass(frozen=True)
class Holds:
    """A verdict the thesis states, ``True`` or ``False``, read as a boolean.

    Parameters
    ----------
    flag : Reference
        E.g. ``tableC-1:all_hold``.
    thesis : bool

    Examples
    --------
    >>> h = Holds(parse_reference("tableC-1:all_hold"), True)
    >>> h.judge(lambda ref: False).comparison
    'tableC-1:all_hold is false, the thesis true'
    """

    flag: Reference
    thesis: bool

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.flag,)

    def judge(self, read: Read) -> Verdict:
        """Compare the verdict read with the thesis's."""
        ours = read(self.flag)
        if ours is not None and not isinstance(ours, bool):
            raise TypeError(f"{self.flag} is {ours!r}, not true or false")
        said = f"{self.flag} is {show(ours)}, the thesis {show(self.thesis)}"
        return _judged(ours is self.thesis, self.thesis, ours, said)


@dataclass(frozen=True)
class Outcome:
    """An outcome the thesis names (``"crashed"``), equal to the label read or one of a list's.

    Parameters
    ----------
    of : Reference
        A label (``runs/0/outcome``) or a list of them (``runs/0/robot_outcomes``).
    thesis : str

    Examples
    --------
    >>> o = Outcome(parse_reference("fig5-7a:runs/0/robot_outcomes"), "crashed")
    >>> o.judge(lambda ref: ["reached", "reached", "lost"]).comparison
    "fig5-7a:runs/0/robot_outcomes is reached, reached, lost: no 'crashed'"
    """

    of: Reference
    thesis: str

    @property
    def references(self) -> tuple[Reference, ...]:
        """What the predicate reads."""
        return (self.of,)

    def judge(self, read: Read) -> Verdict:
        """Look for the thesis's outcome in the label (or labels) read."""
        ours = read(self.of)
        labels = ours if isinstance(ours, list) else [ours]
        if not all(isinstance(label, str) for label in labels):
            raise TypeError(f"{self.of} is {ours!r}, not an outcome label")
        holds = self.thesis in labels
        said = f"{self.of} is {show(ours)}: {'' if holds else 'no '}{self.thesis!r}"
        return _judged(holds, self.thesis, ours, said)


@dataclass(frozen=True)
class NotCheckable:
    """A claim with nothing to compare against; ``reason`` says why.

    Parameters
    ----------
    reason : str

    Examples
    --------
    >>> NotCheckable("the thesis prints no count").judge(None).status.value
    'not checkable'
    """

    reason: str

    @property
    def references(self) -> tuple[Reference, ...]:
        """Nothing: the claim reads no document."""
        return ()

    def judge(self, read: Read | None) -> Verdict:
        """Not checkable, whatever the runs gave."""
        return Verdict(Status.NOT_CHECKABLE, None, None, self.reason)


Predicate = Value | Count | Compare | Ratio | Holds | Outcome | NotCheckable


def _finite(table: Mapping[str, Any], key: str, *, positive: bool = False) -> float:
    value = table[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{key} must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise ValueError(f"{key} must be > 0, got {value!r}")
    return float(value)


def _ref(table: Mapping[str, Any], key: str) -> Reference:
    try:
        return parse_reference(table[key])
    except ValueError as error:
        raise ValueError(f"{key} {error}") from None


def _band(table: Mapping[str, Any], *, open_above: bool = False) -> tuple[float, float]:
    band = table["band"]
    if not isinstance(band, list) or len(band) != 2:
        raise ValueError(f"band must be [LOW, HIGH], got {band!r}")
    low = _finite({"band": band[0]}, "band")
    high = math.inf if open_above and band[1] == math.inf else _finite({"band": band[1]}, "band")
    if low > high:
        raise ValueError(f"band must have LOW <= HIGH, got {band!r}")
    return low, high


def _value(t: Mapping[str, Any]) -> Value:
    given = [k for k in ("tolerance", "absolute") if k in t]
    if len(given) != 1:
        raise ValueError(f"give one of tolerance (relative) or absolute, got {given or 'neither'}")
    return Value(
        _ref(t, "of"),
        _finite(t, "thesis"),
        **{given[0]: _finite(t, given[0], positive=True)},
    )


def _count(t: Mapping[str, Any]) -> Count:
    of = t["of"]
    if isinstance(of, bool) or not isinstance(of, int) or of < 1:
        raise ValueError(f"of must be an integer >= 1 (the thesis's runs), got {of!r}")
    thesis = t["thesis"]
    if isinstance(thesis, bool) or not isinstance(thesis, int) or not 0 <= thesis <= of:
        raise ValueError(f"thesis must be an integer count from 0 to of = {of}, got {thesis!r}")
    return Count(_ref(t, "count"), _ref(t, "runs"), thesis, of, _band(t))


def _compare(t: Mapping[str, Any]) -> Compare:
    if t["relation"] not in _RELATIONS:
        raise ValueError(f"relation must be '<' or '>', got {t['relation']!r}")
    thesis = t.get("thesis")
    if thesis is not None:
        if not isinstance(thesis, list) or len(thesis) != 2:
            raise ValueError(f"thesis must be [LEFT, RIGHT], got {thesis!r}")
        thesis = tuple(_finite({"thesis": v}, "thesis") for v in thesis)
    return Compare(_ref(t, "left"), t["relation"], _ref(t, "right"), thesis)


def _ratio(t: Mapping[str, Any]) -> Ratio:
    return Ratio(_ref(t, "left"), _ref(t, "right"), _band(t, open_above=True))


def _holds(t: Mapping[str, Any]) -> Holds:
    if not isinstance(t["thesis"], bool):
        raise ValueError(f"thesis must be true or false, got {t['thesis']!r}")
    return Holds(_ref(t, "flag"), t["thesis"])


def _outcome(t: Mapping[str, Any]) -> Outcome:
    if not isinstance(t["thesis"], str) or not t["thesis"].strip():
        raise ValueError(f"thesis must be an outcome label, got {t['thesis']!r}")
    return Outcome(_ref(t, "of"), t["thesis"].strip())


def _not_checkable(t: Mapping[str, Any]) -> NotCheckable:
    if not isinstance(t["reason"], str) or not t["reason"].strip():
        raise ValueError(f"reason must be a sentence saying why, got {t['reason']!r}")
    return NotCheckable(t["reason"].strip())


#: Each kind of predicate: its fields (required, optional) and its constructor.
PREDICATES: Mapping[str, tuple[tuple[str, ...], tuple[str, ...], Callable]] = {
    "value": (("of", "thesis"), ("tolerance", "absolute"), _value),
    "count": (("count", "runs", "thesis", "of", "band"), (), _count),
    "compare": (("left", "relation", "right"), ("thesis",), _compare),
    "ratio": (("left", "right", "band"), (), _ratio),
    "holds": (("flag", "thesis"), (), _holds),
    "outcome": (("of", "thesis"), (), _outcome),
    "not-checkable": (("reason",), (), _not_checkable),
}


def predicate_from(table: Any) -> Predicate:
    """Build a predicate from its ledger table (``kind`` and the kind's fields).

    Parameters
    ----------
    table : Mapping
        E.g. ``{"kind": "count", "count": "figB-3:summary/n_failed", ...}``.

    Returns
    -------
    Predicate

    Raises
    ------
    ValueError
        Naming the field: an unknown ``kind``, a missing or unknown field, a
        value of the wrong type or range.

    Examples
    --------
    >>> predicate_from({"kind": "holds", "flag": "tableC-1:all_hold"})
    Traceback (most recent call last):
    ...
    ValueError: predicate: missing field thesis (a holds predicate has flag, thesis)
    """
    if not isinstance(table, Mapping):
        raise ValueError(f"predicate must be a table, got {table!r}")
    kind = table.get("kind")
    if kind not in PREDICATES:
        raise ValueError(f"predicate.kind must be one of {', '.join(PREDICATES)}, got {kind!r}")
    required, optional, build = PREDICATES[kind]
    fields = ", ".join((*required, *optional))
    for name in required:
        if name not in table:
            raise ValueError(f"predicate: missing field {name} (a {kind} predicate has {fields})")
    unknown = sorted(set(table) - {"kind", *required, *optional})
    if unknown:
        raise ValueError(f"predicate: unknown field {unknown[0]} (a {kind} predicate has {fields})")
    try:
        return build(table)
    except ValueError as error:
        raise ValueError(f"predicate.{error}") from None
