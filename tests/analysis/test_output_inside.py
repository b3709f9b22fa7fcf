"""An output folder whose parent is not writable (a mount point, ``--out /out``) keeps its
lock and owner inside itself, under hidden names that are never results."""

import os
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import analysis.output as output
from analysis.cli import main
from analysis.output import OutputFolder, check_location, lock_place


@pytest.fixture
def read_only_parent(tmp_path, monkeypatch):
    """A folder ``out`` in a parent the writability probe calls read-only."""
    parent = tmp_path / "root"
    (parent / "out").mkdir(parents=True)
    probe = output.writable
    monkeypatch.setattr(output, "writable", lambda p: Path(p) != parent and probe(p))
    return parent


@settings(max_examples=30, deadline=None)
@given(parent_writable=st.booleans(), exists=st.booleans(), folder_writable=st.booleans())
def test_lock_and_staging_go_where_they_can_be_written(parent_writable, exists, folder_writable):
    """Whatever can be written: the folder is refused only if neither it nor its parent
    can hold the lock, the lock is inside only where the parent cannot hold it, and a
    commit then adds nothing beside the folder."""
    with tempfile.TemporaryDirectory() as where:
        parent = Path(where)
        out = parent / "out"
        if exists:
            out.mkdir()
        closed = {parent} if not parent_writable else set()
        closed |= {out} if not folder_writable else set()
        with pytest.MonkeyPatch.context() as monkeypatch:
            monkeypatch.setattr(output, "writable", lambda p: Path(p) not in closed)
            if (not exists and not parent_writable) or (exists and not folder_writable):
                with pytest.raises(ValueError, match="not writable"):
                    check_location(out)
                return
            inside = exists and not parent_writable
            assert (lock_place(out) == out) == inside
            with OutputFolder(check_location(out), ["test"]) as folder:
                folder.commit({"a.txt": b"one"})
            expected = ["out"] if inside else [".out.lock", "out"]
            assert sorted(p.name for p in parent.iterdir()) == expected
            assert (out / "a.txt").read_bytes() == b"one"


def test_a_new_folder_in_a_read_only_parent_is_still_refused(read_only_parent):
    with pytest.raises(ValueError, match=r"the folder .*root is not writable"):
        check_location(read_only_parent / "new")


def test_a_run_into_a_mount_point_keeps_lock_and_owner_inside_and_reruns(read_only_parent, capsys):
    out = read_only_parent / "out"
    assert lock_place(out) == out
    for _ in range(2):  # the second run finds the hidden files and replaces its own
        assert main(["run", "bouncing-ball", "--out", str(out)]) == 0
        assert sorted(p.name for p in read_only_parent.iterdir()) == ["out"]
        names = sorted(p.name for p in out.iterdir())
        assert names == [".hybridkit.lock", "bouncing_ball.png", "manifest.json", "metrics.json"]
        assert "the folder holding" in capsys.readouterr().out


def test_a_study_into_a_mount_point_runs_and_resumes(read_only_parent, capsys):
    out = read_only_parent / "out"
    args = ["basin", "fig3-8", "--grid", "2", "1", "--t-final", "1", "--out", str(out)]
    assert main(args) == 0
    assert main([*args, "--resume"]) == 0, capsys.readouterr().err
    assert sorted(p.name for p in read_only_parent.iterdir()) == ["out"]
    assert (out / ".hybridkit.lock").is_file() and (out / "summary.json").is_file()


def test_a_link_in_the_place_of_the_lock_is_refused_untouched(read_only_parent, tmp_path):
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me")
    (read_only_parent / "out" / ".hybridkit.lock").symlink_to(victim)
    refused = pytest.raises(
        ValueError, match=r"its lock file .*\.hybridkit\.lock cannot be created"
    )
    with refused, OutputFolder(check_location(read_only_parent / "out")):
        pass
    assert victim.read_text() == "keep me"


def _as_nobody(work):
    """``work()``'s text, run in a forked child that has become the user nobody (65534):
    no interpreter to start, so no access to it needed."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        status = 1
        try:
            os.setgid(65534)
            os.setuid(65534)
            os.write(write, work().encode())
            status = 0
        except BaseException as error:
            os.write(write, repr(error).encode())
        finally:
            os._exit(status)
    os.close(write)
    with os.fdopen(read) as stream:
        text = stream.read()
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status), text


@pytest.mark.skipif(
    not hasattr(os, "fork") or os.geteuid() != 0, reason="needs root, to become another user"
)
def test_as_a_user_who_cannot_write_the_parent():
    """No probe replaced: the parent is root's, the folder the user's (nobody, 65534)."""
    with tempfile.TemporaryDirectory() as where:  # pytest's own is root's alone (0700)
        os.chmod(where, 0o755)
        parent = Path(where) / "root"
        (parent / "out").mkdir(parents=True)
        os.chmod(parent, 0o755)
        os.chown(parent / "out", 65534, 65534)
        _check_as_nobody(parent)


def _check_as_nobody(parent):

    def work():
        with OutputFolder(check_location(parent / "out"), ["test"]) as folder:
            folder.commit({"a.txt": b"one"})
        return folder.notes[0]

    status, text = _as_nobody(work)
    assert status == 0, text
    assert "is not writable: its files were replaced one by one" in text
    assert sorted(p.name for p in parent.iterdir()) == ["out"]
    assert (parent / "out" / "a.txt").read_bytes() == b"one"
    assert sorted(p.name for p in (parent / "out").iterdir()) == [
        ".hybridkit.lock", "a.txt", "manifest.json"
    ]  # fmt: skip
