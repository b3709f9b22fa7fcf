"""Claims judged against the documents their presets wrote: a status and a one-line reason each."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from analysis.claims._documents import MissingMetric, Reference
from analysis.claims._ledger import Claim
from analysis.claims._predicates import Status

__all__ = ["MAPPING_PAGE", "ClaimResult", "PresetFailed", "evaluate", "summary_line", "tally"]

#: The page whose sections every reason links to.
MAPPING_PAGE = "docs/thesis-mapping.md"


class PresetFailed(Exception):
    """A preset a claim reads did not run to the end; its message says how it failed."""


@dataclass(frozen=True)
class ClaimResult:
    """Where one claim stands.

    Parameters
    ----------
    claim : Claim
    status : Status
    thesis : Any
        The thesis's value.
    measured : Any
        Ours (None: not defined, or not measured).
    reason : str
        One line: what was compared, and the section of the mapping that explains it.
    """

    claim: Claim
    status: Status
    thesis: Any
    measured: Any
    reason: str

    def record(self) -> dict[str, Any]:
        """As a ``claims.json`` record."""
        c = self.claim
        return {
            "id": c.id,
            "chapter": c.chapter,
            "where": c.where,
            "quote": c.quote,
            "presets": list(c.presets),
            "status": self.status.value,
            "thesis": self.thesis,
            "measured": self.measured,
            "reason": self.reason,
            "section": f"{MAPPING_PAGE}#{c.section}",
        }


def _judge(claim: Claim, read: Callable[[Reference], Any]) -> ClaimResult:
    link = f"see {MAPPING_PAGE}#{claim.section}"
    try:
        verdict = claim.predicate.judge(read)
    except PresetFailed as failure:
        return ClaimResult(claim, Status.NOT_REPRODUCED, None, None, f"{failure}; {link}")
    except MissingMetric as missing:  # e.g. a second run's value, of a quick run of one
        return ClaimResult(claim, Status.NOT_CHECKABLE, None, None, f"{missing}; {link}")
    except TypeError as wrong:  # a value of another kind than the predicate compares
        return ClaimResult(claim, Status.NOT_CHECKABLE, None, None, f"{wrong}; {link}")
    return ClaimResult(
        claim, verdict.status, verdict.thesis, verdict.measured, f"{verdict.comparison}; {link}"
    )


def evaluate(
    claims: Sequence[Claim], document: Callable[[str], Mapping[str, Any]]
) -> tuple[ClaimResult, ...]:
    """Judge each claim on the documents its presets wrote.

    Parameters
    ----------
    claims : sequence of Claim
    document : callable
        ``document(preset)``: the preset's ``metrics.json`` (or ``gains.json``) as
        decoded JSON; raises :class:`PresetFailed` for a preset that failed.

    Returns
    -------
    tuple of ClaimResult
        In the order of ``claims``. A failed preset makes its claims not
        reproduced; a value the document lacks (a run a quick run did not
        make) or holds as another kind (a label where a number is compared),
        not checkable; each reason says which.

    Examples
    --------
    >>> from analysis.claims._ledger import parse_ledger
    >>> claims = parse_ledger({"claim": [{
    ...     "id": "B-3.trapped", "chapter": "B", "where": "Figure B-3", "quote": "4 out of 10",
    ...     "section": "reproduction-ledger", "predicate": {"kind": "count",
    ...     "count": "figB-3:summary/n_failed", "runs": "figB-3:summary/n_runs",
    ...     "thesis": 4, "of": 10, "band": [2, 6]}}]})
    >>> [result] = evaluate(claims, lambda preset: {"summary": {"n_failed": 3, "n_runs": 10}})
    >>> result.status.value, result.reason
    ('reproduced', '3 of 10 in 2-6 of 10; see docs/thesis-mapping.md#reproduction-ledger')
    """
    cache: dict[str, Any] = {}

    def read(reference: Reference) -> Any:
        if reference.preset not in cache:
            try:
                cache[reference.preset] = document(reference.preset)
            except PresetFailed as failure:
                cache[reference.preset] = failure
        found = cache[reference.preset]
        if isinstance(found, PresetFailed):
            raise found
        return reference.read(found)

    return tuple(_judge(claim, read) for claim in claims)


def tally(results: Sequence[ClaimResult]) -> dict[str, int]:
    """Claims by status: ``claims``, ``reproduced``, ``not_reproduced``, ``not_checkable``.

    Parameters
    ----------
    results : sequence of ClaimResult

    Examples
    --------
    >>> tally([])
    {'claims': 0, 'reproduced': 0, 'not_reproduced': 0, 'not_checkable': 0}
    """
    counts = {"claims": len(results)}
    for status in Status:
        counts[status.value.replace(" ", "_")] = sum(r.status is status for r in results)
    return counts


def summary_line(counts: Mapping[str, int]) -> str:
    """``reproduced 41 of 57 claims (3 not checkable)``.

    Parameters
    ----------
    counts : Mapping
        As :func:`tally` returns them.

    Examples
    --------
    >>> summary_line({"claims": 57, "reproduced": 41, "not_reproduced": 13, "not_checkable": 3})
    'reproduced 41 of 57 claims (3 not checkable)'
    """
    return (
        f"reproduced {counts['reproduced']} of {counts['claims']} claims "
        f"({counts['not_checkable']} not checkable)"
    )
