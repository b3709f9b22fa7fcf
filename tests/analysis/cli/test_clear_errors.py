"""Errors that named the wrong cause now name the right one, before any work."""

import errno
import os

import pytest

import analysis.output
from analysis.cli import main
from analysis.output import OutputLocationError, check_location


def test_an_out_through_a_link_loop_is_refused_before_the_run(tmp_path, capsys):
    """Regression: a symlink loop as ``--out`` failed after the whole run."""
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(OutputLocationError, match="Too many levels of symbolic links"):
        check_location(tmp_path / "a")
    assert main(["run", "bouncing-ball", "--quiet", "--out", str(tmp_path / "a")]) == 2
    assert "Too many levels of symbolic links" in capsys.readouterr().err


@pytest.mark.parametrize("command", ["run", "basin"])
def test_a_folder_where_no_lock_file_can_be_made_says_so(tmp_path, monkeypatch, capsys, command):
    """Regression: ``--out /proc/hk`` said "being written by another hybridkit run"."""
    real = os.open

    def refusing(path, flags, *args):
        if str(path).endswith(".lock"):
            raise OSError(errno.EROFS, os.strerror(errno.EROFS))
        return real(path, flags, *args)

    monkeypatch.setattr(analysis.output.os, "open", refusing)
    args = {
        "run": ["run", "bouncing-ball", "--quiet"],
        "basin": ["basin", "fig3-8", "--grid", "1", "1", "--t-final", "1", "--quiet"],
    }[command]
    assert main([*args, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "lock file" in err and "cannot be created (Read-only file system)" in err
    assert "another hybridkit run" not in err


def test_the_point_mass_memory_estimate_names_t_final(tmp_path, capsys):
    """Regression: ``--t-final 1e12`` for the point mass advised ``--chunk-size`` only."""
    out = tmp_path / "s"
    assert main(["basin", "pointmass-apf", "--t-final", "1e12", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "--t-final 1e+12" in err and "use a shorter --t-final" in err
    assert not out.exists()
