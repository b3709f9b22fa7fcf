"""Results survive faults: a full disk, SIGTERM while writing, two runs into one folder.

The invariant checked throughout: the output folder holds either the complete
previous set of files or the complete new one (``manifest.json`` lists each
file's SHA-256, and ``metrics.json`` names only figures beside it), and
nothing hybridkit did not write is ever deleted.
"""

import errno
import hashlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from analysis.cli import main
from analysis.output import OutputFolder, check_location, write_atomic

ROOT = Path(__file__).resolve().parents[3]
needs_proc = pytest.mark.skipif(
    not Path("/proc/self/fd").is_dir(), reason="the slow writer finds its files in /proc"
)
ARGS = ["run", "fig3-7", "--runs", "2", "--t-final", "2", "--quiet"]


def _folder_state(out: Path) -> dict:
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


def _assert_consistent(out: Path) -> dict:
    """The folder is one complete set: manifest digests match, figures are beside metrics."""
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(p.name for p in out.iterdir()) == sorted([*manifest["files"], "manifest.json"])
    for name, entry in manifest["files"].items():
        data = (out / name).read_bytes()
        assert len(data) == entry["bytes"] and hashlib.sha256(data).hexdigest() == entry["sha256"]
    metrics = json.loads((out / "metrics.json").read_text())
    assert all(figure in manifest["files"] for figure in metrics["figures"])
    return metrics


def _siblings(out: Path) -> list[str]:
    return sorted(p.name for p in out.parent.iterdir() if p.name.startswith(f".{out.name}."))


def test_write_atomic_leaves_the_old_file_when_the_disk_fills(tmp_path, monkeypatch):
    target = tmp_path / "metrics.json"
    target.write_bytes(b'{"old": true}\n')
    real_write = os.write

    def full_disk(fd, data):
        real_write(fd, bytes(data[:100]))
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "write", full_disk)
    with pytest.raises(OSError, match="No space left"):
        write_atomic(target, b"x" * 10_000)
    monkeypatch.undo()
    assert target.read_bytes() == b'{"old": true}\n'
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


@pytest.mark.parametrize("fail_after", [0, 1, 2])
def test_a_full_disk_leaves_the_previous_results_whole_and_exits_1(
    tmp_path, monkeypatch, capsys, fail_after
):
    # the disk fills while writing metrics.json (0), the figure (1) or the manifest (2);
    # the first file a run writes is its owner record beside the lock
    out = tmp_path / "out"
    assert main([*ARGS, "--seed", "1", "--out", str(out)]) == 0
    before = _folder_state(out)
    real_write, files = os.write, []

    def full_disk(fd, data):
        inode = os.fstat(fd).st_ino
        if inode not in files:
            files.append(inode)
        if len(files) > 1 + fail_after:
            real_write(fd, bytes(data[:4096]))
            raise OSError(errno.ENOSPC, "No space left on device")
        return real_write(fd, data)

    monkeypatch.setattr(os, "write", full_disk)
    assert main([*ARGS, "--seed", "2", "--out", str(out)]) == 1
    monkeypatch.undo()
    assert "No space left on device" in capsys.readouterr().err
    assert _folder_state(out) == before
    assert _assert_consistent(out)["runs"][0]["seed"] == 1
    assert _siblings(out) == [".out.lock"]


_SLOW_WRITER = textwrap.dedent(
    """
    import os, signal, sys, time
    from pathlib import Path

    # Ctrl-C's KeyboardInterrupt even when the suite runs from a background job, which
    # hands its children SIGINT ignored
    signal.signal(signal.SIGINT, signal.default_int_handler)

    marker = Path(sys.argv[1])
    real_write = os.write

    def slow_write(fd, data):
        # slow, and says so, once writing the results (into the staged folder)
        if ".partial-" not in os.readlink(f"/proc/self/fd/{fd}"):
            return real_write(fd, data)
        n = real_write(fd, bytes(data[:2048]))
        marker.touch()
        time.sleep(0.02)
        return n

    os.write = slow_write
    from analysis.cli import main

    sys.exit(main(sys.argv[2:]))
    """
)


def _start_slow_writer(tmp_path, out, *args):
    marker = tmp_path / f"writing-{len(list(tmp_path.iterdir()))}"
    process = subprocess.Popen(
        [sys.executable, "-c", _SLOW_WRITER, str(marker), *ARGS, *args, "--out", str(out)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60
    while not marker.exists():
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the writer never started writing"
        time.sleep(0.01)
    return process


@needs_proc
@pytest.mark.parametrize(
    ("signum", "status", "word"),
    [(signal.SIGTERM, 143, "terminated"), (signal.SIGINT, 130, "interrupted")],
)
def test_a_signal_while_writing_leaves_the_previous_results(tmp_path, signum, status, word):
    out = tmp_path / "out"
    assert main([*ARGS, "--seed", "1", "--out", str(out)]) == 0
    before = _folder_state(out)
    process = _start_slow_writer(tmp_path, out, "--seed", "2")
    process.send_signal(signum)
    _, err = process.communicate(timeout=60)
    assert process.returncode == status, err
    assert err.strip().splitlines() == [f"hybridkit run: {word}"]
    assert _folder_state(out) == before
    assert _assert_consistent(out)["runs"][0]["seed"] == 1
    assert _siblings(out) == [".out.lock"]


@needs_proc
def test_a_second_run_into_a_held_folder_is_refused_naming_the_folder_and_pid(tmp_path, capsys):
    out = tmp_path / "out"
    first = _start_slow_writer(tmp_path, out, "--seed", "1")
    try:
        assert main([*ARGS, "--seed", "2", "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert f"--out {out} is being written by another hybridkit run" in err
        assert f"PID {first.pid}" in err
    finally:
        _, first_err = first.communicate(timeout=120)
    assert first.returncode == 0, first_err
    assert _assert_consistent(out)["runs"][0]["seed"] == 1


def test_two_concurrent_runs_never_splice_their_files(tmp_path):
    out = tmp_path / "out"
    processes = {
        seed: subprocess.Popen(
            [sys.executable, "-m", "analysis.cli", *ARGS, "--seed", str(seed), "--out", str(out)],
            cwd=ROOT,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for seed in (1, 2)
    }
    status = {seed: (p.wait(timeout=120), p.communicate()[1]) for seed, p in processes.items()}
    assert all(code in (0, 2) for code, _ in status.values()), status
    for code, err in status.values():
        if code == 2:
            assert "is being written by another hybridkit run (PID" in err
    winners = [seed for seed, (code, _) in status.items() if code == 0]
    assert winners
    assert _assert_consistent(out)["runs"][0]["seed"] in winners
    assert _siblings(out) == [".out.lock"]


def test_a_commit_interrupted_between_its_two_renames_is_rolled_back_by_the_next_run(tmp_path):
    out = tmp_path / "out"
    assert main([*ARGS, "--seed", "1", "--out", str(out)]) == 0
    before = _folder_state(out)
    # a run killed (SIGKILL) after moving the old folder aside and before moving the new in
    os.rename(out, tmp_path / ".out.previous-123")
    (tmp_path / ".out.partial-456-789").mkdir()
    (tmp_path / ".out.partial-456-789" / "metrics.json").write_text("{")
    with OutputFolder(check_location(out), ["test"]) as folder:
        assert folder.notes == [f"restored {out} from an interrupted commit"]
    assert _folder_state(out) == before
    assert _siblings(out) == [".out.lock"]


def test_files_hybridkit_did_not_write_are_never_deleted(tmp_path, capsys):
    out = tmp_path / "out"
    assert main([*ARGS, "--out", str(out)]) == 0
    (out / "mine.txt").write_text("the user's\n")
    assert main([*ARGS, "--out", str(out)]) == 2
    assert "mine.txt" in capsys.readouterr().err
    assert (out / "mine.txt").read_text() == "the user's\n"


def test_a_rerun_replaces_the_previous_set_and_leaves_no_debris(tmp_path):
    out = tmp_path / "out"
    assert main([*ARGS, "--seed", "1", "--out", str(out)]) == 0
    assert main([*ARGS, "--seed", "2", "--out", str(out)]) == 0
    assert _assert_consistent(out)["runs"][0]["seed"] == 2
    assert _siblings(out) == [".out.lock"]
    assert oct(out.stat().st_mode & 0o777) == oct(0o777 & ~_umask())


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_an_empty_folder_or_a_new_nested_one_is_taken(tmp_path):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main([*ARGS, "--out", str(empty)]) == 0
    _assert_consistent(empty)
    nested = tmp_path / "a" / "b" / "c"
    assert main([*ARGS, "--out", str(nested)]) == 0
    _assert_consistent(nested)


def test_a_superseded_set_left_by_a_crash_is_deleted_but_not_the_users_files(tmp_path):
    out = tmp_path / "out"
    assert main([*ARGS, "--seed", "1", "--out", str(out)]) == 0
    stale = tmp_path / ".out.previous-0001"
    stale.mkdir()
    digest = hashlib.sha256(b"{}").hexdigest()
    (stale / "manifest.json").write_text(
        json.dumps({"files": {"metrics.json": {"bytes": 2, "sha256": digest}}})
    )
    (stale / "metrics.json").write_text("{}")
    assert main([*ARGS, "--seed", "2", "--out", str(out)]) == 0
    assert not stale.exists()
    kept = tmp_path / ".out.previous-0002"
    kept.mkdir()
    (kept / "mine.txt").write_text("the user's\n")
    assert main([*ARGS, "--seed", "3", "--out", str(out)]) == 0
    assert (kept / "mine.txt").read_text() == "the user's\n"
    assert _assert_consistent(out)["runs"][0]["seed"] == 3
