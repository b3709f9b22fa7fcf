"""A study's results (summary, figures) are a run folder's files: only hybridkit's replaced."""

import json
import shutil

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analysis.studies import StudyConfig, StudyFolder, run_study

from .toy import MODELS

CONFIG = StudyConfig("toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(2, 2), chunk_size=2)
RESULTS = {"summary.json": b'{"members": 4}\n', "basin.png": b"\x89PNG one"}


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A copy of one completed study with its results (run once)."""
    path = tmp_path_factory.mktemp("finished") / "study"
    run_study(CONFIG, path, models=MODELS)
    with StudyFolder(path, CONFIG, resume=True) as study:
        assert study.commit_files(RESULTS, ["hybridkit", "basin"]) == []

    def copy(where):
        return shutil.copytree(path, where / "study", symlinks=True)

    return copy


def _files(path):
    return {p.name: p.read_bytes() for p in path.iterdir() if p.is_file()}


def test_results_are_recorded_in_the_manifest_and_replaced_on_the_next_completion(
    tmp_path, finished
):
    out = finished(tmp_path)
    listed = json.loads((out / "manifest.json").read_text())["files"]
    assert sorted(listed) == ["basin.png", "summary.json"]
    with StudyFolder(out, CONFIG, resume=True, results=RESULTS) as study:
        assert study.commit_files({"summary.json": b"{}\n"}) == []
    assert (out / "summary.json").read_bytes() == b"{}\n"
    assert not (out / "basin.png").exists()  # hybridkit's, and no longer in the set


def test_an_edited_summary_refuses_the_study_before_any_work_and_is_kept(tmp_path, finished):
    out = finished(tmp_path)
    (out / "summary.json").write_text("my notes")
    before = _files(out)
    with pytest.raises(
        ValueError,
        match=r"holds files hybridkit did not write there \(summary\.json \(changed since "
        r"hybridkit wrote it\)\), which completing the study would replace",
    ):
        StudyFolder(out, CONFIG, resume=True, results=RESULTS)
    assert _files(out) == before


def test_a_foreign_file_of_another_name_is_kept_and_named_in_one_line(tmp_path, finished):
    out = finished(tmp_path)
    (out / "notes.txt").write_text("mine")
    with StudyFolder(out, CONFIG, resume=True, results=RESULTS) as study:
        notes = study.commit_files(RESULTS)
    assert notes == [
        f"kept 1 file hybridkit did not write in {out}: notes.txt (not in its manifest)"
    ]
    assert (out / "notes.txt").read_text() == "mine"


NAMES = st.sampled_from(["summary.json", "basin.png", "manifest.json", "notes.txt", "x.png"])
CONTENT = st.binary(max_size=20)


@settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    foreign=st.dictionaries(NAMES, CONTENT, max_size=3),
    edited=st.sets(st.sampled_from(sorted(RESULTS))),
)
def test_no_file_hybridkit_did_not_write_is_ever_replaced(
    tmp_path_factory, finished, foreign, edited
):
    """Whatever the folder holds beside the study (edited results, foreign files, a foreign
    manifest), completing it replaces only hybridkit's files: a conflict writes nothing."""
    out = finished(tmp_path_factory.mktemp("results"))
    for name in edited:
        (out / name).write_bytes((out / name).read_bytes() + b" edited")
    for name, data in foreign.items():
        (out / name).write_bytes(data)
    ours = {name for name in RESULTS if name not in edited and name not in foreign}
    ours |= {"manifest.json"} if "manifest.json" not in foreign else set()
    theirs = {n: d for n, d in _files(out).items() if n not in ours and n != "study.json"}
    blocked = set(theirs) & {*RESULTS, "manifest.json"}
    new = {"summary.json": b"new", "basin.png": b"new png"}
    before = _files(out)
    with StudyFolder(out, CONFIG, resume=True) as study:
        if blocked:
            with pytest.raises(FileExistsError, match="hybridkit did not write"):
                study.commit_files(new)
            assert _files(out) == before
            return
        notes = study.commit_files(new)
    after = _files(out)
    assert {n: after[n] for n in theirs} == theirs
    assert all(after[n] == d for n, d in new.items())
    assert bool(notes) == bool(theirs)
