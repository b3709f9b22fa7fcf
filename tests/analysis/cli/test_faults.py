"""Faults around a run: an error deep in the work, a read-only folder, a hostile environment
(no HOME, a misspelt MPLBACKEND, an ASCII locale), standard output closed by ``| head``."""

import io
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

import analysis.cli.run as run_command
import analysis.studies._executors as executors
from analysis.cli import main

ROOT = Path(__file__).resolve().parents[3]
RUN = ["run", "figA-2", "--runs", "1", "--t-final", "2", "--quiet"]
BASIN = ["basin", "fig3-8", "--grid", "2", "2", "--t-final", "1", "--chunk-size", "1", "--quiet"]


def _state(out: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


def test_a_value_error_inside_a_run_is_a_failure_not_bad_input(tmp_path, monkeypatch, capsys):
    """Exit status 2 promises that nothing ran: an error raised by the work itself is a
    failure (1), with its traceback and a last line saying what was kept."""
    out = tmp_path / "out"
    assert main([*RUN, "--out", str(out)]) == 0
    before = _state(out)

    def broken(result, command):
        raise ValueError("x must be > 0, got -1")

    monkeypatch.setattr(run_command, "result_files", broken)
    capsys.readouterr()
    assert main([*RUN, "--seed", "2", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "Traceback" in err and "in broken" in err  # the cause, to report
    last = err.strip().splitlines()[-1]
    assert last.startswith("hybridkit run: error: the run failed (ValueError: x must be > 0")
    assert "untouched" in last
    assert _state(out) == before


def _two_chunks_kept_then_resumed(out, monkeypatch):
    """The study at ``out`` stopped at its third chunk: the first two are stored, and with
    the fault undone ``--resume`` completes the four."""
    assert sorted(p.name for p in (out / "members").iterdir()) == [
        "part-00000.parquet", "part-00001.parquet"
    ]  # fmt: skip
    monkeypatch.undo()
    assert main([*BASIN, "--out", str(out), "--resume"]) == 0
    assert len(pd.read_parquet(out / "members")) == 4


def test_a_study_failing_part_way_keeps_its_chunks_and_a_resume_completes(
    tmp_path, monkeypatch, capsys
):
    out = tmp_path / "study"
    real = executors.run_chunk

    def fails_at_chunk_2(config, index, models=None):
        if index == 2:
            raise ValueError("a chunk failed")
        return real(config, index, models)

    monkeypatch.setattr(executors, "run_chunk", fails_at_chunk_2)
    assert main([*BASIN, "--out", str(out)]) == 1
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert "the run failed (ValueError: a chunk failed)" in last and "--resume" in last
    _two_chunks_kept_then_resumed(out, monkeypatch)


def test_an_existing_read_only_folder_is_refused_not_replaced(tmp_path, monkeypatch, capsys):
    """A folder the user made read-only is not swapped for a writable one (``os.access`` is
    faked: the suite may run as root, for whom every folder is writable)."""
    out = tmp_path / "locked"
    out.mkdir()
    real_access = os.access
    monkeypatch.setattr(os, "access", lambda p, mode: Path(p) != out and real_access(p, mode))
    for command in (RUN, BASIN):
        assert main([*command, "--out", str(out)]) == 2
        assert "is not writable" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == [out] and list(out.iterdir()) == []


def test_text_the_output_encoding_cannot_hold_is_printed_escaped(monkeypatch, capsys):
    ascii_out = io.TextIOWrapper(io.BytesIO(), encoding="ascii")
    monkeypatch.setattr(sys, "stdout", ascii_out)
    assert main(["list"]) == 0
    print("clearance \u2014 none")
    ascii_out.flush()
    assert ascii_out.buffer.getvalue().endswith(b"clearance \\u2014 none\n")


def _cli(*args, env=None, **kwargs):
    env = {**os.environ, "PYTHONPATH": str(ROOT), **(env or {})}
    return [sys.executable, "-m", "analysis.cli", *args], env


def test_no_home_a_misspelt_backend_and_an_ascii_locale_still_write_the_results(tmp_path):
    argv, env = _cli(*RUN, "--out", "results")
    env = {k: v for k, v in env.items() if k != "HOME"}
    env.update(MPLBACKEND="nonsense", LC_ALL="C", LANG="C", PYTHONUTF8="0")
    done = subprocess.run(argv, cwd=tmp_path, env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert (tmp_path / "results" / "figA-2.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("command", [["list"], ["gains", "tableC-1"]])
def test_a_reader_that_leaves_early_ends_the_output_quietly(command):
    """``hybridkit list | head -1``: no traceback, no message; exit status 1 (not all
    was printed), as Python's own advice for a closed pipe."""
    argv, env = _cli(*command)
    process = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    process.stdout.close()  # the reader is gone before the first line
    err = process.stderr.read().decode()
    assert process.wait() == 1, err
    assert err == ""


def test_started_with_every_standard_stream_closed_it_still_writes_the_results(tmp_path):
    """``hybridkit run ... <&- >&- 2>&-`` (a careless cron job): the results are written,
    and neither a message nor the lock lands on a descriptor 0-2 a file took."""
    argv, env = _cli("run", "bouncing-ball", "--out", "results")
    shell = " ".join(f"'{a}'" for a in argv) + " <&- >&- 2>&-; echo $? > status"
    subprocess.run(["sh", "-c", shell], cwd=tmp_path, env=env, check=True)
    assert (tmp_path / "status").read_text().strip() == "0"
    assert (tmp_path / ".results.lock").read_bytes() == b""
    assert (tmp_path / "results" / "bouncing_ball.png").read_bytes()[:4] == b"\x89PNG"


def test_no_more_workers_start_than_there_are_chunks(tmp_path, monkeypatch):
    """``--workers 100000 --scheduler local`` starts a LocalCluster of as many processes as
    chunks to run (4), not 100,000."""
    import analysis.studies

    asked = []

    def recording(scheduler, workers):
        asked.append((scheduler, workers))
        return executors.LocalExecutor(1)

    monkeypatch.setattr(analysis.studies, "executor_for", recording)
    args = ["--workers", "100000", "--scheduler", "local", "--out", str(tmp_path / "s")]
    assert main([*BASIN, *args]) == 0
    assert asked == [("local", 4)]


def test_a_symbolic_link_as_out_writes_the_folder_it_names_and_keeps_the_link(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to("real")
    (tmp_path / "dangling").symlink_to("later")
    for _ in range(2):  # the second replaces the first set, through the link
        assert main(["run", "bouncing-ball", "--out", str(tmp_path / "link")]) == 0
    assert main([*BASIN, "--out", str(tmp_path / "dangling")]) == 0
    assert main([*BASIN, "--out", str(tmp_path / "dangling"), "--resume"]) == 0
    assert (tmp_path / "link").is_symlink() and (tmp_path / "dangling").is_symlink()
    assert sorted(p.name for p in (tmp_path / "real").iterdir()) == [
        "bouncing_ball.png", "manifest.json", "metrics.json"
    ]  # fmt: skip
    assert (tmp_path / "later" / "summary.json").is_file()
    locks = sorted(p.name for p in tmp_path.iterdir() if p.name.endswith(".lock"))
    assert locks == [".later.lock", ".real.lock"]  # one lock per folder, whatever its name


def test_a_disk_that_fills_mid_study_keeps_the_chunks_before_it(tmp_path, monkeypatch, capsys):
    """The stand-in for a full disk: the third chunk's write fails with ENOSPC. Exit status
    1, the two finished chunks stored whole, no temporary file left, and a resume completes."""
    import errno

    from analysis.studies import StudyFolder

    real_write, out = StudyFolder.write, tmp_path / "study"

    def fills_at_chunk_2(self, index, table):
        if index == 2:
            raise OSError(errno.ENOSPC, "No space left on device")
        real_write(self, index, table)

    monkeypatch.setattr(StudyFolder, "write", fills_at_chunk_2)
    assert main([*BASIN, "--out", str(out)]) == 1
    assert "No space left on device" in capsys.readouterr().err
    _two_chunks_kept_then_resumed(out, monkeypatch)


def test_an_unreachable_scheduler_is_bad_input_and_writes_nothing(tmp_path, monkeypatch, capsys):
    """Found only when the study starts, yet bad input: status 2, no folder (the connection
    is refused at once here instead of after Dask's 10 s)."""
    distributed = pytest.importorskip("distributed", reason='needs pip install "hybridkit[dask]"')

    def refused(*args, **kwargs):
        raise OSError("Connection refused")

    monkeypatch.setattr(distributed, "Client", refused)
    out = tmp_path / "study"
    assert main([*BASIN, "--scheduler", "tcp://127.0.0.1:1", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].endswith("could not connect (Connection refused)")
    assert list(tmp_path.iterdir()) == []


def test_compare_discretisation_counts_the_memory_of_every_model_it_keeps(
    tmp_path, monkeypatch, capsys
):
    """16 periods of about 0.3 M samples: each fits in 8 GiB, all of them (kept together
    for the comparison) do not; the estimate was the largest one alone."""
    import analysis.cli._resources as resources
    import analysis.cli.discretisation as discretisation

    def never(*args, **kwargs):
        raise AssertionError("the comparison ran")

    monkeypatch.setattr(resources, "available_memory", lambda: 8 * 2**30)
    monkeypatch.setattr(discretisation, "compare_discretisation", never)
    periods = [f"{0.001 + 0.00001 * k:.5f}" for k in range(16)]
    argv = ["compare-discretisation", "fig3-8", "--runs", "10", "--periods", *periods]
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "17 models kept" in err and "more than half of the 8.0 GiB available" in err
    assert list(tmp_path.iterdir()) == []
