"""Progress bars on a terminal only, and never with --quiet."""

import io

import pytest

from analysis.cli import main

ARGS = ["run", "fig3-7", "--runs", "2", "--t-final", "2"]


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.mark.parametrize(
    ("terminal", "quiet", "shown"),
    [(True, False, True), (True, True, False), (False, False, False)],
)
def test_progress_bar_only_on_a_terminal_and_not_quiet(
    tmp_path, monkeypatch, terminal, quiet, shown
):
    monkeypatch.setenv("TQDM_MININTERVAL", "0")  # draw every update, however fast the run
    stderr = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr("sys.stderr", stderr)
    argv = [*ARGS, "--out", str(tmp_path / "out"), *(["--quiet"] if quiet else [])]
    assert main(argv) == 0
    text = stderr.getvalue()
    if shown:
        assert "fig3-7:" in text and "%|" in text and "4/4 s simulated" in text
    else:
        assert text == ""


@pytest.mark.parametrize(
    ("terminal", "quiet", "shown"), [(True, False, True), (False, False, False)]
)
def test_basin_bar_shows_chunks_members_per_second_and_time_left(
    tmp_path, monkeypatch, terminal, quiet, shown
):
    monkeypatch.setenv("TQDM_MININTERVAL", "0")
    stderr = _Terminal() if terminal else io.StringIO()
    monkeypatch.setattr("sys.stderr", stderr)
    argv = ["basin", "fig3-8", "--grid", "2", "2", "--t-final", "1", "--chunk-size", "1"]
    assert main([*argv, "--out", str(tmp_path / "out")]) == 0
    text = stderr.getvalue()
    if shown:
        assert "fig3-8:" in text and "4/4 chunks" in text and "members/s of 4" in text
        assert "<00:00" in text  # the time left
    else:
        assert text == ""
