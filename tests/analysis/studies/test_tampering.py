"""A resumed study trusts no chunk file it did not verify: copies, links, truncated,
swapped or corrupt chunks are run again, and stray files in ``members/`` are refused.

The reference is the same study run uninterrupted into another folder: the resumed
table must equal it exactly.
"""

import functools
import os
import shutil
import tempfile
from pathlib import Path

import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analysis.output import OutputLocationError
from analysis.studies import StudyConfig, StudyFolder, run_study

from .toy import MODELS

CONFIG = StudyConfig("toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(3, 2), chunk_size=2, t_final=10.0)
N_CHUNKS = 3


@functools.cache
def _reference() -> tuple[Path, pd.DataFrame]:
    """The study run whole once (kept for the session): its folder and table."""
    folder = Path(tempfile.mkdtemp(prefix="hybridkit-tampering-")) / "whole"
    return folder, run_study(CONFIG, folder, models=MODELS)


def _fresh_copy(root: Path) -> Path:
    study = root / "study"
    shutil.copytree(_reference()[0], study, symlinks=True)
    return study


def _part(study: Path, index: int) -> Path:
    return study / "members" / f"part-{index:05d}.parquet"


def _snapshot(root: Path) -> dict:
    return {
        str(p.relative_to(root)): os.readlink(p) if p.is_symlink() else p.read_bytes()
        for p in sorted(root.rglob("*"))
        if p.is_symlink() or p.is_file()
    }


def test_a_chunk_replaced_by_a_copy_of_another_is_run_again(tmp_path):
    """Regression: the copy was accepted, the members became [0, 0, 1, 1, 4, 5]."""
    study = _fresh_copy(tmp_path)
    shutil.copyfile(_part(study, 0), _part(study, 1))
    folder = StudyFolder(study, CONFIG, resume=True)
    assert folder.damaged() == {
        1: "not the file committed (its size or SHA-256 is not study.json's)"
    }
    table = run_study(CONFIG, study, resume=True, models=MODELS)
    assert table["member"].tolist() == [0, 1, 2, 3, 4, 5]
    pd.testing.assert_frame_equal(table, _reference()[1])


def test_a_chunk_replaced_by_a_link_to_another_is_run_again_and_the_target_kept(tmp_path):
    study = _fresh_copy(tmp_path)
    target = _part(study, 0).read_bytes()
    _part(study, 1).unlink()
    _part(study, 1).symlink_to(_part(study, 0).name)
    assert StudyFolder(study, CONFIG, resume=True).damaged() == {1: "a link"}
    pd.testing.assert_frame_equal(
        run_study(CONFIG, study, resume=True, models=MODELS), _reference()[1]
    )
    assert not _part(study, 1).is_symlink() and _part(study, 0).read_bytes() == target


def test_a_copy_of_another_chunk_with_its_record_is_caught_by_its_member_ids(tmp_path):
    """Both the file and its record copied (a hand-edited study.json): the ids tell."""
    import json

    study = _fresh_copy(tmp_path)
    shutil.copyfile(_part(study, 0), _part(study, 1))
    document = json.loads((study / "study.json").read_text())
    document["chunks"]["1"] = document["chunks"]["0"]
    (study / "study.json").write_text(json.dumps(document))
    assert StudyFolder(study, CONFIG, resume=True).damaged() == {1: "the members of another chunk"}


def _corrupt_a_data_page(part: Path) -> None:
    """Overwrite bytes just after the magic number: the footer stays valid."""
    data = bytearray(part.read_bytes())
    data[8:40] = b"\xff" * 32
    part.write_bytes(bytes(data))


def test_a_chunk_with_a_corrupt_data_page_is_run_again(tmp_path):
    """Regression: a valid footer over a corrupt page failed every resume."""
    import pyarrow.parquet as pq

    study = _fresh_copy(tmp_path)
    _corrupt_a_data_page(_part(study, 2))
    pq.read_metadata(_part(study, 2))  # the footer still reads
    assert list(StudyFolder(study, CONFIG, resume=True).damaged()) == [2]
    pd.testing.assert_frame_equal(
        run_study(CONFIG, study, resume=True, models=MODELS), _reference()[1]
    )


@pytest.mark.parametrize("name", ["part-00099.parquet", "extra.parquet", "notes.txt", "sub"])
def test_a_stray_entry_in_members_is_refused_untouched(tmp_path, name):
    """Regression: ``part-00099.parquet`` was read by ``pd.read_parquet(DIR / "members")``."""
    study = _fresh_copy(tmp_path)
    stray = study / "members" / name
    if name == "sub":
        stray.mkdir()
        shutil.copyfile(_part(study, 0), stray / "part-00000.parquet")
    else:
        shutil.copyfile(_part(study, 0), stray)
    before = _snapshot(tmp_path)
    with pytest.raises(OutputLocationError, match=f"not this study's chunks \\({name}\\)"):
        run_study(CONFIG, study, resume=True, models=MODELS)
    assert _snapshot(tmp_path) == before


def test_a_chunk_committed_before_its_record_is_run_again(tmp_path):
    """A run killed between a chunk's file and its record in study.json."""
    import json

    study = _fresh_copy(tmp_path)
    document = json.loads((study / "study.json").read_text())
    del document["chunks"]["1"]
    (study / "study.json").write_text(json.dumps(document))
    assert StudyFolder(study, CONFIG, resume=True).damaged() == {
        1: "not recorded in study.json as committed"
    }


# --- the property ------------------------------------------------------------------------

_chunk = st.integers(0, N_CHUNKS - 1)
_operation = st.one_of(
    st.tuples(st.just("copy"), _chunk, _chunk),
    st.tuples(st.just("link"), _chunk, _chunk),
    st.tuples(st.just("swap"), _chunk, _chunk),
    st.tuples(st.just("truncate"), _chunk, st.integers(0, 2000)),
    st.tuples(st.just("corrupt"), _chunk, _chunk),
    st.tuples(st.just("delete"), _chunk, _chunk),
    st.tuples(st.just("stray"), _chunk, st.sampled_from(["part-00099.parquet", "x.parquet"])),
)


def _tamper(study: Path, operation) -> str | None:
    """Apply one operation; return the stray file's name if it made one."""
    kind, a, b = operation
    source, target = _part(study, a), _part(study, b) if isinstance(b, int) else None
    if not os.path.lexists(source):
        return None
    if kind == "stray":
        shutil.copyfile(source, study / "members" / b, follow_symlinks=True)
        return b
    if kind == "truncate":
        data = source.read_bytes() if source.exists() else b""
        source.unlink()
        source.write_bytes(data[:b])
    elif kind == "corrupt":
        if source.exists():
            data = source.read_bytes()
            source.unlink()
            source.write_bytes(data[:8] + b"\xff" * 32 + data[40:])
    elif kind == "delete":
        source.unlink()
    elif a != b:
        if kind == "copy" and source.exists():
            data = source.read_bytes()  # first: the source may be a link to the target
            target.unlink(missing_ok=True)
            target.write_bytes(data)
        elif kind == "link":
            target.unlink(missing_ok=True)
            target.symlink_to(source.name)
        elif kind == "swap" and os.path.lexists(target):
            swap = target.with_name(".swap")
            os.rename(source, swap)
            os.rename(target, source)
            os.rename(swap, target)
    return None


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(operations=st.lists(_operation, min_size=1, max_size=4))
def test_any_tampering_resumes_to_the_uninterrupted_table(operations):
    """Copies, links, truncations, swaps, corrupt pages, deletions and stray files: the
    resumed table equals the uninterrupted one (once the strays, refused, are moved out)."""
    with tempfile.TemporaryDirectory() as root:
        study = _fresh_copy(Path(root))
        strays = {name for op in operations if (name := _tamper(study, op)) is not None}
        if strays:
            before = _snapshot(Path(root))
            with pytest.raises(OutputLocationError, match="not this study's chunks"):
                run_study(CONFIG, study, resume=True, models=MODELS)
            assert _snapshot(Path(root)) == before
            for name in strays:
                (study / "members" / name).unlink()
        table = run_study(CONFIG, study, resume=True, models=MODELS)
        pd.testing.assert_frame_equal(table, _reference()[1])
        assert StudyFolder(study, CONFIG, resume=True).damaged() == {}
