"""The study folder: resume after SIGKILL or Ctrl-C to the identical table, refusals that touch
nothing."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from analysis.studies import LocalExecutor, StudyConfig, StudyFolder, run_study

from .toy import MODELS

ROOT = Path(__file__).resolve().parents[3]
ARGS = ["fig3-8", "--grid", "4", "4", "--t-final", "20", "--chunk-size", "2", "--quiet"]


def _snapshot(root):
    return {
        str(p.relative_to(root)): (p.stat().st_mtime_ns, p.read_bytes() if p.is_file() else b"")
        for p in sorted(root.rglob("*"))
    }


def _basin(*args, cwd):
    return [sys.executable, "-m", "analysis.cli", "basin", *ARGS, *args]


def _uninterrupted(tmp_path, env):
    """The study run whole, in ``tmp_path / "whole"``, to compare a resumed one with."""
    whole = tmp_path / "whole"
    done = subprocess.run(
        _basin("--out", str(whole), cwd=tmp_path), cwd=tmp_path, env=env, capture_output=True
    )
    assert done.returncode == 0, done.stderr.decode()
    return whole


def test_a_study_killed_by_sigkill_resumes_to_the_identical_table(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    whole, killed = _uninterrupted(tmp_path, env), tmp_path / "killed"
    process = subprocess.Popen(
        _basin("--out", str(killed), cwd=tmp_path), cwd=tmp_path, env=env,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    members = killed / "members"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(members.glob("part-*.parquet"))) < 2:
        time.sleep(0.01)
    process.send_signal(signal.SIGKILL)
    process.wait()
    finished = len(list(members.glob("part-*.parquet")))
    assert 2 <= finished < 8, "the kill came too late to test a resume"
    again = subprocess.run(
        _basin("--out", str(killed), cwd=tmp_path), cwd=tmp_path, env=env, capture_output=True
    )
    assert again.returncode == 2 and b"--resume" in again.stderr  # refused without --resume
    resumed = subprocess.run(
        _basin("--out", str(killed), "--resume", cwd=tmp_path),
        cwd=tmp_path, env=env, capture_output=True,
    )  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr.decode()
    a = pd.read_parquet(whole / "members").sort_values("member", ignore_index=True)
    b = pd.read_parquet(killed / "members").sort_values("member", ignore_index=True)
    pd.testing.assert_frame_equal(a, b)
    assert len(a) == 16 and not list(members.glob(".*"))
    stored = json.loads((killed / "study.json").read_text())
    assert stored["config"]["grid"] == [4, 4] and "hybridkit" in stored


def _interruptible() -> None:
    """In the child: SIGINT's default action, which Python turns into KeyboardInterrupt (a
    suite run from a background job would pass it on ignored, and Python would keep that)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@pytest.mark.parametrize(
    ("signum", "status", "word"),
    [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")],
    ids=["ctrl-c", "sigterm"],
)
def test_a_signal_keeps_the_finished_chunks_and_a_resume_completes(tmp_path, signum, status, word):
    """SIGINT to the whole process group, as a terminal's Ctrl-C sends it, or SIGTERM to
    the command (as a batch system stops it), on 2 workers."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    whole, stopped = _uninterrupted(tmp_path, env), tmp_path / "stopped"
    process = subprocess.Popen(
        _basin("--out", str(stopped), "--workers", "2", cwd=tmp_path), cwd=tmp_path, env=env,
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, start_new_session=True,
        preexec_fn=_interruptible,
    )  # fmt: skip
    members = stopped / "members"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(list(members.glob("part-*.parquet"))) < 2:
        time.sleep(0.01)
    if signum == signal.SIGINT:
        os.killpg(process.pid, signum)
    else:
        process.send_signal(signum)
    _, err = process.communicate(timeout=60)
    assert process.returncode == status
    assert err.decode().strip() == f"hybridkit basin: {word}"  # no worker's traceback
    kept = sorted(members.glob("part-*.parquet"))
    assert 2 <= len(kept) < 8, "the interrupt came too late to test a resume"
    assert not list(members.glob(".*"))  # no partial file left
    before = {p.name: p.read_bytes() for p in kept}
    resumed = subprocess.run(
        _basin("--out", str(stopped), "--resume", cwd=tmp_path),
        cwd=tmp_path, env=env, capture_output=True,
    )  # fmt: skip
    assert resumed.returncode == 0, resumed.stderr.decode()
    assert all((members / name).read_bytes() == data for name, data in before.items())
    a = pd.read_parquet(whole / "members").sort_values("member", ignore_index=True)
    b = pd.read_parquet(stopped / "members").sort_values("member", ignore_index=True)
    pd.testing.assert_frame_equal(a, b)


def test_workers_and_chunking_leave_the_table_unchanged(tmp_path):
    def study(**changes):
        fields = dict(region=(-12.0, 4.0, -4.5, 4.5), grid=(5, 3), headings=2, noise=(0.0, 0.02))
        return StudyConfig("toy", **{**fields, **changes}, t_final=20.0)

    one = run_study(study(chunk_size=7), tmp_path / "a", models=MODELS)
    two = run_study(study(chunk_size=4), tmp_path / "b", models=MODELS, executor=LocalExecutor(2))
    result = [c for c in one.columns if c != "chunk"]
    pd.testing.assert_frame_equal(one[result], two[result])


CONFIGURATIONS = {
    "unknown preset": ({"model": "figZ-9"}, "unknown basin model 'figZ-9'"),
    "swept parameter it lacks": ({"sweep": (("mu", (1.0,)),)}, "no parameter 'mu'"),
    "horizon under a period": ({"t_final": 0.01}, "at least one controller period"),
}


@pytest.mark.parametrize("case", CONFIGURATIONS, ids=list(CONFIGURATIONS))
def test_bad_configuration_is_refused_and_touches_nothing(tmp_path, case):
    changes, message = CONFIGURATIONS[case]
    fields = {"model": "fig3-8", "region": (0.0, 1.0, 0.0, 1.0), "grid": (1, 1), **changes}
    with pytest.raises(ValueError, match=message):
        run_study(StudyConfig(**fields), tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        ({"grid": (0, 3)}, "grid must be an integer >= 1, got 0"),
        ({"noise": (0.1, -0.1)}, "noise levels must be >= 0, got -0.1"),
        ({"noise": ()}, "at least one level"),
        ({"region": (1.0, 0.0, 0.0, 1.0)}, "x_min <= x_max"),
        ({"sampling": "random", "headings": 2}, "headings apply to a grid"),
        ({"seed": -1}, "seed must be an integer from 0"),
        ({"sweep": (("c", ()),)}, "sweep c must give at least one value"),
        ({"t_final": float("inf")}, "t_final must be finite"),
    ],
)
def test_bad_configuration_values_name_the_option(fields, message):
    with pytest.raises(ValueError, match=message):
        StudyConfig("fig3-8", **{"region": (0.0, 1.0, 0.0, 1.0), **fields})


def test_a_folder_of_another_study_or_of_other_files_is_refused_untouched(tmp_path):
    config = StudyConfig("fig3-8", region=(0.0, 1.0, 0.0, 1.0), grid=(1, 2), t_final=1.0)
    run_study(config, tmp_path / "study")
    before = _snapshot(tmp_path)
    other = StudyConfig("fig3-8", region=(0.0, 1.0, 0.0, 1.0), grid=(2, 2), t_final=1.0)
    with pytest.raises(ValueError, match=r"holds another study: grid \[1, 2\] \(asked: \[2, 2\]\)"):
        run_study(other, tmp_path / "study", resume=True)
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "mine.txt").write_text("mine")
    before = _snapshot(tmp_path)
    with pytest.raises(ValueError, match=r"not a basin study \(mine\.txt\)"):
        run_study(config, tmp_path / "notes")
    assert _snapshot(tmp_path) == before


def _whole_and_damaged(tmp_path):
    config = StudyConfig("toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(4, 3), chunk_size=3)
    whole = run_study(config, tmp_path / "whole", models=MODELS)
    return config, whole


DAMAGE = {
    "truncated": lambda part: part.write_bytes(part.read_bytes()[:100]),
    "empty": lambda part: part.write_bytes(b""),
    "not parquet": lambda part: part.write_text("garbage\n"),
    "another table": lambda part: pd.DataFrame({"a": [1]}).to_parquet(part),
    "rows missing": lambda part: pd.read_parquet(part).iloc[:1].to_parquet(part, index=False),
}


@pytest.mark.parametrize("damage", DAMAGE, ids=list(DAMAGE))
def test_a_damaged_chunk_file_is_run_again_on_resume_to_the_identical_table(tmp_path, damage):
    config, whole = _whole_and_damaged(tmp_path)
    study = tmp_path / "study"
    run_study(config, study, models=MODELS)
    part = study / "members" / "part-00002.parquet"
    DAMAGE[damage](part)
    folder = StudyFolder(study, config, resume=True)
    assert list(folder.damaged()) == [2] and folder.pending() == [2]
    pd.testing.assert_frame_equal(run_study(config, study, resume=True, models=MODELS), whole)
    assert StudyFolder(study, config, resume=True).damaged() == {}


@pytest.mark.parametrize(
    "text",
    ["[1, 2, 3]", '{"format": 2, "config": [1]}', '"study"', '{"format": 2, "hybr'],
)
def test_a_study_json_of_another_shape_is_refused_naming_it(tmp_path, text):
    config = StudyConfig("toy", region=(-1.0, 1.0, -1.0, 1.0), grid=(1, 1))
    run_study(config, tmp_path / "study", models=MODELS)
    (tmp_path / "study" / "study.json").write_text(text)
    before = _snapshot(tmp_path)
    with pytest.raises(ValueError, match=r"study\.json cannot be read"):
        run_study(config, tmp_path / "study", resume=True, models=MODELS)
    assert _snapshot(tmp_path) == before


def test_a_study_whose_members_is_a_file_is_refused_before_any_work(tmp_path):
    config = StudyConfig("toy", region=(-1.0, 1.0, -1.0, 1.0), grid=(1, 1))
    run_study(config, tmp_path / "study", models=MODELS)
    shutil.rmtree(tmp_path / "study" / "members")
    (tmp_path / "study" / "members").write_text("not a folder")
    before = _snapshot(tmp_path)
    with pytest.raises(ValueError, match=r"its members is a file"):
        run_study(config, tmp_path / "study", resume=True, models=MODELS)
    assert _snapshot(tmp_path) == before


def test_a_chunk_size_beyond_numpys_integers_is_one_chunk_per_point(tmp_path):
    """``--chunk-size 99999999999999999999``: larger than any sweep point, so one chunk each
    (the chunk column was computed in int64 and overflowed)."""
    fields = dict(region=(-12.0, 4.0, -4.5, 4.5), grid=(2, 2), noise=(0.0, 0.02))
    huge = StudyConfig("toy", **fields, chunk_size=10**20)
    table = run_study(huge, tmp_path / "huge", models=MODELS)
    one = run_study(StudyConfig("toy", **fields, chunk_size=4), tmp_path / "four", models=MODELS)
    pd.testing.assert_frame_equal(table, one)
    assert table["chunk"].tolist() == [0, 0, 0, 0, 1, 1, 1, 1]


def test_a_study_in_a_folder_whose_name_is_not_utf8_runs_and_resumes(tmp_path):
    """A Latin-1 name typed under ``LC_ALL=C`` reaches Python as lone surrogates; pyarrow
    takes only UTF-8 paths, so the chunk files are opened by Python."""
    out = tmp_path / os.fsdecode(b"b\xe4sin")
    config = StudyConfig("toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(2, 2), chunk_size=1)
    table = run_study(config, out, models=MODELS)
    (out / "members" / "part-00001.parquet").unlink()
    pd.testing.assert_frame_equal(run_study(config, out, resume=True, models=MODELS), table)
    assert len(table) == 4 and StudyFolder(out, config, resume=True).damaged() == {}
