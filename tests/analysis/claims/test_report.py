"""The report pages built from claims.json: a ledger's text is data, never markup."""

import html
import re

from hypothesis import given
from hypothesis import strategies as st

from analysis.claims import html_report, markdown_report

TEXT = st.text(
    alphabet=st.characters(blacklist_categories=("Cs",), blacklist_characters="\x00"),
    min_size=1,
    max_size=40,
)


def _document(quote, where, reason):
    return {
        "summary": {"line": "reproduced 0 of 1 claims (0 not checkable)"},
        "options": {"quick": False},
        "provenance": {"hybridkit": "0"},
        "claims": [
            {
                "id": "B-3.trapped",
                "chapter": "B",
                "where": where,
                "quote": quote,
                "status": "not reproduced",
                "thesis": "4 of 10",
                "measured": None,
                "reason": f"{reason}; see docs/thesis-mapping.md#tolerances-and-bands",
                "section": "docs/thesis-mapping.md#tolerances-and-bands",
            }
        ],
    }


@given(quote=TEXT, where=TEXT, reason=TEXT)
def test_any_text_of_a_claim_is_escaped_in_the_html_page(quote, where, reason):
    """Property: whatever a ledger's quote, place and reason hold (``<script>``, ``&``,
    quotes), the page shows them as text: each appears escaped, and the page has no tag
    but those the report writes."""
    page = html_report(_document(quote, where, reason), {})
    for text in (quote, where, reason):
        assert html.escape(text) in page
    tags = set(re.findall(r"<\s*/?\s*([A-Za-z!][A-Za-z0-9]*)", page))
    assert tags <= {"!DOCTYPE", "html", "head", "meta", "title", "style", "body", "h1", "h2",
                    "p", "strong", "table", "tr", "th", "td", "b"}  # fmt: skip


@given(quote=TEXT, where=TEXT, reason=TEXT)
def test_any_text_of_a_claim_stays_in_its_cell_of_the_markdown_table(quote, where, reason):
    """Property: a ``|``, a backslash or a line break in the ledger's text cannot add a
    column or a row."""
    page = markdown_report(_document(quote, where, reason), {})
    [row] = [line for line in page.splitlines() if line.startswith("| **B-3.trapped**")]
    unescaped = re.sub(r"\\.", "", row)  # a backslash escapes the character after it
    assert unescaped.count("|") == 6  # the edges and the four walls of five columns
