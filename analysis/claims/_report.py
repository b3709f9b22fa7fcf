"""The reproduction's report, from one record: ``claims.json``, and Markdown and HTML for people.

:func:`claims_document` is the record (its JSON Schema is
``analysis/cli/claims.schema.json``); :func:`markdown_report` and
:func:`html_report` print it as a table per chapter (claim, thesis,
hybridkit, status, reason) with the presets' figures, the HTML page with
the figures inline so that it stands alone; :func:`compare_documents` sets
two records side by side.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from analysis.claims._evaluate import ClaimResult, summary_line, tally
from analysis.claims._ledger import CHAPTERS
from analysis.claims._predicates import show

__all__ = [
    "CHAPTER_TITLES",
    "CLAIMS_SCHEMA_VERSION",
    "claims_document",
    "compare_documents",
    "html_report",
    "markdown_report",
]

#: Version of the ``claims.json`` layout.
CLAIMS_SCHEMA_VERSION = 1
#: Each report table's heading.
CHAPTER_TITLES = {
    "3": "Chapter 3: source seeking",
    "4": "Chapter 4: obstacle avoidance",
    "5": "Chapter 5: formation control",
    "6": "Chapter 6: the whole system",
    "A": "Appendix A: source-seeking simulations",
    "B": "Appendix B: obstacle-avoidance simulations",
    "C": "Appendix C: formation simulations and gain conditions",
}
#: A figure of the report: its preset, its file name and its bytes.
Figure = tuple[str, str, bytes]


def claims_document(
    results: Sequence[ClaimResult],
    *,
    options: Mapping[str, Any],
    presets: Mapping[str, Mapping[str, Any]],
    provenance: Mapping[str, Any],
) -> dict[str, Any]:
    """The content of ``claims.json``.

    Parameters
    ----------
    results : sequence of ClaimResult
    options : Mapping
        What was asked (``quick``, ``only``, ``ledger``).
    presets : Mapping
        Each preset's record: ``folder``, ``ran`` (true, or false if it failed), ``error``.
    provenance : Mapping
        The versions of hybridkit and its numerical stack (no command line,
        so that a resumed run's document equals an uninterrupted one's).

    Returns
    -------
    dict
        ``schema_version``, ``summary`` (the counts and the summary line),
        ``options``, ``claims``, ``presets``, ``provenance``.
    """
    counts = tally(results)
    return {
        "schema_version": CLAIMS_SCHEMA_VERSION,
        "summary": {**counts, "line": summary_line(counts)},
        "options": dict(options),
        "claims": [r.record() for r in results],
        "presets": {name: dict(record) for name, record in presets.items()},
        "provenance": dict(provenance),
    }


def _by_chapter(document: Mapping[str, Any]) -> list[tuple[str, list[Mapping[str, Any]]]]:
    claims = document["claims"]
    return [
        (chapter, [c for c in claims if c["chapter"] == chapter])
        for chapter in CHAPTERS
        if any(c["chapter"] == chapter for c in claims)
    ]


def _cell(text: str) -> str:
    """Text as one Markdown table cell: its ``\\`` and ``|`` escaped, its line breaks
    (every kind ``str.splitlines`` knows) spaces."""
    return " ".join(text.replace("\\", "\\\\").replace("|", "\\|").splitlines())


def _header(document: Mapping[str, Any]) -> list[str]:
    options = document["options"]
    quick = (
        " A quick run (`--quick`): few runs, short horizons; its statuses are no verdict "
        "on the thesis."
        if options.get("quick")
        else ""
    )
    return [
        "# Reproduction of the thesis's claims",
        "",
        f"**{document['summary']['line']}**",
        "",
        "Each claim of the thesis that the ledger (`analysis/claims/ledger.toml`) records, "
        "checked against what hybridkit's presets give today (hybridkit "
        f"{document['provenance'].get('hybridkit', '?')}); each reason links to the section of "
        f"the thesis mapping that explains the reading.{quick}",
        "",
    ]


def markdown_report(
    document: Mapping[str, Any],
    figures: Mapping[str, Sequence[tuple[str, str]]],
    *,
    link: Callable[[str], str] = lambda target: target,
) -> str:
    """``report.md``: the summary line, then a table and the figures per chapter.

    Parameters
    ----------
    document : Mapping
        The content of ``claims.json`` (:func:`claims_document`).
    figures : Mapping
        Chapter to ``(caption, path)`` pairs, the paths as the page links them.
    link : callable
        Turns ``docs/thesis-mapping.md#anchor`` into the link the page needs
        (default unchanged).

    Returns
    -------
    str
    """
    lines = _header(document)
    for chapter, claims in _by_chapter(document):
        lines += [f"## {CHAPTER_TITLES[chapter]}", ""]
        lines += ["| claim | thesis | hybridkit | status | reason |", "|---|---|---|---|---|"]
        for c in claims:
            reason, _, _ = c["reason"].rpartition("; see ")
            why = f"{_cell(reason or c['reason'])} ([why]({link(c['section'])}))"
            claim = f"**{c['id']}** {_cell(c['where'])}: “{_cell(c['quote'])}”"
            lines.append(
                f"| {claim} | {_cell(show(c['thesis']))} | {_cell(show(c['measured']))} | "
                f"{c['status']} | {why} |"
            )
        lines.append("")
        for caption, path in figures.get(chapter, ()):
            lines += [f"![{caption}]({path})", ""]
    return "\n".join(lines)


_STYLE = (
    "body{font-family:sans-serif;max-width:75em;margin:auto;padding:1em}"
    "table{border-collapse:collapse;width:100%}td,th{border:1px solid #ccc;padding:.3em;"
    "vertical-align:top;font-size:90%}tr.reproduced td.status{background:#dfd}"
    "tr.not-reproduced td.status{background:#fdd}tr.not-checkable td.status{background:#eee}"
    "img{max-width:100%}figure{margin:1em 0}"
)


def html_report(document: Mapping[str, Any], figures: Mapping[str, Sequence[Figure]]) -> str:
    """``report.html``: one page that needs no other file, the figures inline (PNG, base64).

    Parameters
    ----------
    document : Mapping
        The content of ``claims.json``.
    figures : Mapping
        Chapter to ``(preset, file name, PNG bytes)`` triples.

    Returns
    -------
    str
    """
    e = html.escape
    summary = document["summary"]["line"]
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>hybridkit reproduce: {e(summary)}</title><style>{_STYLE}</style></head><body>",
        "<h1>Reproduction of the thesis's claims</h1>",
        f"<p><strong>{e(summary)}</strong></p>",
    ]
    if document["options"].get("quick"):
        parts.append("<p>A quick run: few runs, short horizons; its statuses are no verdict.</p>")
    for chapter, claims in _by_chapter(document):
        parts += [f"<h2>{e(CHAPTER_TITLES[chapter])}</h2>", "<table>"]
        parts.append(
            "<tr><th>claim</th><th>thesis</th><th>hybridkit</th><th>status</th><th>reason</th></tr>"
        )
        for c in claims:
            parts.append(
                f'<tr class="{c["status"].replace(" ", "-")}"><td><b>{e(c["id"])}</b> '
                f"{e(c['where'])}: “{e(c['quote'])}”</td><td>{e(show(c['thesis']))}</td>"
                f'<td>{e(show(c["measured"]))}</td><td class="status">{e(c["status"])}</td>'
                f"<td>{e(c['reason'])}</td></tr>"
            )
        parts.append("</table>")
        for preset, name, data in figures.get(chapter, ()):
            encoded = base64.b64encode(data).decode("ascii")
            parts.append(
                f'<figure><img alt="{e(name)}" src="data:image/png;base64,{encoded}">'
                f"<figcaption>{e(preset)}: {e(name)}</figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def compare_documents(before: Mapping[str, Any], after: Mapping[str, Any]) -> str:
    """Two ``claims.json`` documents side by side: each summary, then every claim that changed.

    Parameters
    ----------
    before, after : Mapping
        Decoded ``claims.json`` documents (validated by the caller).

    Returns
    -------
    str
        The two summary lines, and a table of the claims whose status
        differs (or that only one of them holds), or a line saying none did.

    Examples
    --------
    >>> one = {"summary": {"line": "reproduced 1 of 1 claims (0 not checkable)"},
    ...        "claims": [{"id": "B-3.trapped", "status": "reproduced", "measured": "3 of 10"}]}
    >>> two = {"summary": {"line": "reproduced 0 of 1 claims (0 not checkable)"},
    ...        "claims": [{"id": "B-3.trapped", "status": "not reproduced", "measured": "9 of 10"}]}
    >>> print(compare_documents(one, two))
    A: reproduced 1 of 1 claims (0 not checkable)
    B: reproduced 0 of 1 claims (0 not checkable)
    <BLANKLINE>
    claim        A                     B
    B-3.trapped  reproduced (3 of 10)  not reproduced (9 of 10)
    """
    a = {c["id"]: c for c in before["claims"]}
    b = {c["id"]: c for c in after["claims"]}
    lines = [f"A: {before['summary']['line']}", f"B: {after['summary']['line']}", ""]

    def state(record: Mapping[str, Any] | None) -> str:
        if record is None:
            return "(not in this ledger)"
        return f"{record['status']} ({show(record.get('measured'))})"

    changed = [
        (claim, state(a.get(claim)), state(b.get(claim)))
        for claim in [*a, *(k for k in b if k not in a)]
        if (a.get(claim) or {}).get("status") != (b.get(claim) or {}).get("status")
    ]
    if not changed:
        return "\n".join([*lines, "no claim changed status"])
    widths = [max(len(row[i]) for row in [("claim", "A", "B"), *changed]) for i in range(3)]
    for row in [("claim", "A", "B"), *changed]:
        lines.append("  ".join(cell.ljust(w) for cell, w in zip(row, widths, strict=True)).rstrip())
    return "\n".join(lines)
