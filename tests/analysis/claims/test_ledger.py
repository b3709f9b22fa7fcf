"""The ledger as data: the shipped one against the thesis's numbers and the mapping's sections,
and every kind of bad ledger refused before any run, naming the claim and the field."""

import copy
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from myst_parser.mdit_to_docutils.base import default_slugify

from analysis.claims import (
    CHAPTERS,
    Count,
    LedgerError,
    NotCheckable,
    Value,
    load_ledger,
    parse_ledger,
    select,
)
from models.avoidance import get_avoidance_preset
from models.presets import get_preset

ROOT = Path(__file__).resolve().parents[3]
CLAIMS = load_ledger()

#: Fig. 3-7's and Appendix A's tables as printed in the thesis (Sections 3-4 and A-1/A-2),
#: transcribed here a second time: time [s], path length [m], consistency, convergence [m].
PRINTED = {
    "3-7": (176.8, 4.13, 0.201, 0.152),
    "A-2": (176.8, 4.13, 0.201, 0.152),
    "A-4": (168.1, 4.13, 0.241, 0.125),
    "A-6": (221.4, 4.14, 0.461, 0.124),
    "A-7": (173.3, 4.13, 0.167, 0.124),
    "A-8": (140.2, 4.13, 0.764, 0.204),
    "A-10": (122.2, 4.13, 0.332, 0.113),
    "A-12": (123.2, 4.09, 0.297, 0.784),
    "A-14": (166.7, 4.10, 0.391, 0.269),
    "A-15": (121.2, 4.08, 0.432, 0.554),
}
KEYS = ("time_to_source", "path_length", "path_consistency", "convergence")


def _valid_record():
    return {
        "id": "B-3.trapped",
        "chapter": "B",
        "where": "Figure B-3",
        "quote": "4 out of 10 times",
        "section": "tolerances-and-bands",
        "predicate": {
            "kind": "count",
            "count": "figB-3:summary/n_failed",
            "runs": "figB-3:summary/n_runs",
            "thesis": 4,
            "of": 10,
            "band": [2, 6],
        },
    }


def _parse(record):
    return parse_ledger({"claim": [record]}, source="test.toml")


def test_the_shipped_ledger_covers_every_chapter_and_every_tabled_figure_of_appendix_a():
    assert {c.chapter for c in CLAIMS} == set(CHAPTERS)
    ids = {c.id for c in CLAIMS}
    assert {f"{fig}.{key}" for fig in PRINTED for key in KEYS} <= ids
    assert {"B-3.trapped", "6-1.collision-free", "5-1.gains"} <= ids
    assert {f"C-{i}.gains" for i in range(1, 5)} <= ids
    assert len(CLAIMS) >= 57


def test_every_tabled_value_is_the_thesis_s_and_the_preset_s_reported_value():
    """Three transcriptions of the same tables agree: this file's, the ledger's and the
    presets' ``reported`` (which metrics.json prints as ``thesis``)."""
    by_id = {c.id: c for c in CLAIMS}
    for fig, values in PRINTED.items():
        preset = get_preset(f"fig{fig}")
        for key, printed in zip(KEYS, values, strict=True):
            predicate = by_id[f"{fig}.{key}"].predicate
            assert isinstance(predicate, Value)
            assert predicate.thesis == printed
            assert getattr(preset.reported, key) == printed
            assert str(predicate.of) == f"fig{fig}:summary/{key}"


def test_every_count_of_chapter_4_and_appendix_b_is_the_preset_s_reported_count():
    for claim in CLAIMS:
        p = claim.predicate
        if isinstance(p, Count) and p.count.path == ("summary", "n_failed"):
            reported = get_avoidance_preset(p.count.preset).reported
            assert (p.thesis, p.of) == (reported["failed"], reported["runs"]), claim.id
            assert p.band[0] <= p.thesis <= p.band[1], claim.id


def test_count_bands_are_the_thesis_count_plus_or_minus_a_fifth_of_its_runs():
    """The rule of docs/thesis-mapping.md ("Tolerances and bands"), not today's numbers."""
    for claim in CLAIMS:
        p = claim.predicate
        if isinstance(p, Count) and p.of > 1:
            margin = p.of / 5
            assert p.band == (max(0, p.thesis - margin), min(p.of, p.thesis + margin)), claim.id


def test_every_section_is_a_heading_of_the_thesis_mapping():
    text = (ROOT / "docs" / "thesis-mapping.md").read_text(encoding="utf-8")
    anchors = {default_slugify(h) for h in re.findall(r"^#{1,3} (.+)$", text, re.MULTILINE)}
    missing = {c.id: c.section for c in CLAIMS if c.section not in anchors}
    assert not missing


def test_a_claim_that_cannot_be_checked_says_why_and_reads_nothing():
    unchecked = [c for c in CLAIMS if isinstance(c.predicate, NotCheckable)]
    assert unchecked
    for claim in unchecked:
        assert claim.presets == () and len(claim.predicate.reason) > 20


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda r: r.pop("quote"), "claim B-3.trapped: missing field quote"),
        (lambda r: r.update(colour="red"), "claim B-3.trapped: unknown field colour"),
        (lambda r: r.update(chapter="D"), "claim B-3.trapped: chapter must be one of"),
        (lambda r: r.update(section="Tolerances"), "claim B-3.trapped: section must be"),
        (lambda r: r.update(id="trapped"), "claim trapped: id must be FIGURE.WHAT"),
        (lambda r: r["predicate"].pop("band"), "claim B-3.trapped: predicate: missing field band"),
        (
            lambda r: r["predicate"].update(kind="about"),
            "claim B-3.trapped: predicate.kind must be one of value, count",
        ),
        (
            lambda r: r["predicate"].update(count="figB-33:summary/n_failed"),
            r"claim B-3.trapped: predicate: no preset is named 'figB-33' \(did you mean 'figB-3'",
        ),
        (
            lambda r: r["predicate"].update(count="figB-3:summary/n_trapped"),
            "claim B-3.trapped: predicate: figB-3's metrics.json has no summary/n_trapped; "
            "summary has failure, max_mode_switches",
        ),
        (
            lambda r: r["predicate"].update(count="figB-3"),
            "claim B-3.trapped: predicate.count must be PRESET:PATH",
        ),
        (
            lambda r: r["predicate"].update(band=[6, 2]),
            r"claim B-3.trapped: predicate.band must have LOW <= HIGH, got \[6, 2\]",
        ),
        (
            lambda r: r["predicate"].update(thesis=11),
            "claim B-3.trapped: predicate.thesis must be an integer count from 0 to of = 10",
        ),
    ],
)
def test_a_bad_claim_is_refused_naming_the_claim_and_the_field(change, message):
    record = _valid_record()
    change(record)
    with pytest.raises(LedgerError, match=f"^test.toml: {message}"):
        _parse(record)


def test_a_duplicate_id_and_an_empty_ledger_are_refused():
    with pytest.raises(LedgerError, match=r"claim B-3\.trapped: id is used twice"):
        parse_ledger({"claim": [_valid_record(), _valid_record()]})
    with pytest.raises(LedgerError, match="no claims"):
        parse_ledger({"claim": []})
    with pytest.raises(LedgerError, match="unknown top-level key 'claims'"):
        parse_ledger({"claims": [_valid_record()]})


def test_a_ledger_file_that_is_not_toml_not_text_too_large_or_missing_is_refused(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[[claim]\n")
    with pytest.raises(LedgerError, match=r"--ledger .*bad.toml: invalid TOML"):
        load_ledger(bad)
    bad.write_bytes(b"\xff\xfe")
    with pytest.raises(LedgerError, match="not a UTF-8 text file"):
        load_ledger(bad)
    bad.write_bytes(b"#" * (1 << 20) + b"\n")
    with pytest.raises(LedgerError, match="larger than 1048576 bytes"):
        load_ledger(bad)
    with pytest.raises(LedgerError, match=r"missing\.toml: cannot be read"):
        load_ledger(tmp_path / "missing.toml")


def test_only_selects_chapters_and_ids_and_refuses_other_names():
    assert {c.chapter for c in select(CLAIMS, ["B"])} == {"B"}
    assert [c.id for c in select(CLAIMS, ["B-3.trapped"])] == ["B-3.trapped"]
    with pytest.raises(ValueError, match=r"--only 'B-3.traped' .* \(did you mean 'B-3.trapped'"):
        select(CLAIMS, ["B-3.traped"])
    quick = select(CLAIMS, quick=True)
    assert quick and all(c.quick for c in quick)


REQUIRED = ("id", "chapter", "where", "quote", "section", "predicate")
PREDICATE_FIELDS = ("count", "runs", "thesis", "of", "band")


@settings(max_examples=30, deadline=None)
@given(field=st.sampled_from(REQUIRED[1:]), inner=st.sampled_from(PREDICATE_FIELDS))
def test_any_missing_field_is_named_with_the_claim(field, inner):
    """Property: whichever field is left out, of the claim or of its predicate, the error
    names the claim's id and that field."""
    record = _valid_record()
    del record[field]
    with pytest.raises(LedgerError, match=f"claim B-3.trapped: missing field {field}"):
        _parse(record)
    record = _valid_record()
    del record["predicate"][inner]
    with pytest.raises(LedgerError, match=f"claim B-3.trapped: predicate: missing field {inner}"):
        _parse(record)


@settings(max_examples=40, deadline=None)
@given(key=st.text(alphabet="abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=12))
def test_any_summary_key_the_avoidance_document_lacks_is_refused(key):
    """Property: a claim naming ``summary/KEY`` loads exactly when the avoidance scenarios'
    summary has KEY (the keys their ``summary()`` docstring lists)."""
    has = {
        "n_runs", "n_reached", "n_timeout", "n_stuck", "n_crashed", "n_entered_safety_region",
        "failure", "n_failed", "min_clearance", "mean_mode_switches", "max_mode_switches",
        "time_to_source",
    }  # fmt: skip
    record = copy.deepcopy(_valid_record())
    record["predicate"]["count"] = f"figB-3:summary/{key}"
    if key in has:
        assert _parse(record)[0].predicate.count.path == ("summary", key)
    else:
        with pytest.raises(LedgerError, match=f"has no summary/{key};"):
            _parse(record)


def test_the_committed_report_page_lists_every_claim_of_the_ledger_once():
    """docs/reproduction.md is regenerated from a full run whenever the ledger changes: every
    claim has its row, and the counts of its summary line add up to the ledger's."""
    page = (ROOT / "docs" / "reproduction.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| \*\*([^*]+)\*\* ", page, re.MULTILINE)
    assert sorted(rows) == sorted(c.id for c in CLAIMS)
    reproduced, total, unchecked = map(
        int, re.search(r"reproduced (\d+) of (\d+) claims \((\d+) not checkable\)", page).groups()
    )
    assert total == len(CLAIMS) and reproduced + unchecked <= total
    assert page.count("| not checkable |") == unchecked
    assert page.count("| reproduced |") == reproduced
