"""Bad command lines, every subcommand: refused before any work, named, nothing written.

Each case runs ``hybridkit`` in-process from an empty working folder (so the
default output folders would land in it) and asserts the exit status, that
standard error names the offending flag or value, and that no file or folder
was created or changed anywhere under the working folder.
"""

import os

import pytest

from analysis.cli import main

FILE = "a-file"
NOT_TEXT = "latin1.toml"
FOREIGN = "notes"
PREVIOUS = "previous"

# (argv, exit status, strings standard error must contain)
CASES = [
    # hybridkit
    ([], 2, ["COMMAND"]),
    (["frobnicate"], 2, ["'frobnicate'"]),
    (["--vers", "list"], 2, ["--vers"]),
    # run
    (["run", "figZ-1"], 2, ["'figZ-1'", "fig3-7"]),
    (["run", "fig3-7", "--runs", "0"], 2, ["--runs", "'0'"]),
    (["run", "fig3-7", "--runs", "-3"], 2, ["--runs", "'-3'"]),
    (["run", "fig3-7", "--runs", "2.5"], 2, ["--runs", "'2.5'"]),
    (["run", "fig3-7", "--runs", "ten"], 2, ["--runs", "'ten'"]),
    (["run", "fig3-7", "--run", "2"], 2, ["--run"]),
    (["run", "fig3-7", "--seed", "-1"], 2, ["--seed", "'-1'"]),
    (["run", "fig3-7", "--seed", "1.5"], 2, ["--seed", "'1.5'"]),
    (["run", "fig3-7", "--seed", str(2**63)], 2, ["--seed", str(2**63)]),
    (["run", "fig3-7", "--t-final", "0"], 2, ["--t-final", "'0'"]),
    (["run", "fig3-7", "--t-final", "-1"], 2, ["--t-final", "'-1'"]),
    (["run", "fig3-7", "--t-final", "inf"], 2, ["--t-final", "'inf'"]),
    (["run", "fig3-7", "--t-final", "nan"], 2, ["--t-final", "'nan'"]),
    (["run", "fig3-7", "--t-final", "1e-9"], 2, ["--t-final", "1e-09", "0.025"]),
    (["run", "fig3-7", "--t-final", "abc"], 2, ["--t-final", "'abc'"]),
    (["run", "fig3-7", "--t", "5"], 2, ["--t"]),
    (["run", "fig3-7", "--model", "discrete"], 2, ["--model", "'discrete'"]),
    (["run", "fig3-7", "--engine", "gpu"], 2, ["--engine", "'gpu'"]),
    (
        ["run", "fig3-7", "--model", "continuous", "--engine", "ensemble"],
        2,
        ["--engine ensemble", "--model continuous"],
    ),
    (["run", "fig3-7", "--out", ""], 2, ["--out", "''"]),
    (["run", "fig3-7", "--out", "a\0b"], 2, ["--out", "'a\\x00b'"]),
    (["run", "fig3-7", "--out", FILE], 2, ["--out", FILE, "is a file"]),
    (["run", "fig3-7", "--out", f"{FILE}/sub"], 2, ["--out", FILE, "which is a file"]),
    (["run", "fig3-7", "--out", "/proc/1/out"], 2, ["--out", "/proc/1", "not writable"]),
    (["run", "fig3-7", "--out", FOREIGN], 2, ["--out", FOREIGN, "did not write", "mine.txt"]),
    (["run", "fig3-7", "--out"], 2, ["--out", "expected one argument"]),
    (
        ["run", "fig3-7", "--runs", "1000000000", "--t-final", "1"],
        2,
        ["--runs 1000000000 --t-final 1", "memory", "TiB", "samples"],
    ),
    (["run", "fig3-7", "--quiet=yes"], 2, ["--quiet", "'yes'"]),
    (["run", "fig3-7", "surplus"], 2, ["surplus"]),
    (["run", "bouncing-ball", "--runs", "3"], 2, ["--runs"]),
    (["run", "bouncing-ball", "--seed", "1"], 2, ["--seed"]),
    (["run", "bouncing-ball", "--t-final", "5"], 2, ["--t-final"]),
    (["run", "bouncing-ball", "--engine", "simulate"], 2, ["--engine"]),
    (["run", "bouncing-ball", "--sensing", "perfect"], 2, ["--sensing"]),
    (["run", "fig3-7", "--sensing", "raycast"], 2, ["--sensing", "fig3-7", "no obstacle"]),
    (["run", "figB-3", "--sensing", "lidar"], 2, ["--sensing", "'lidar'"]),
    (["run", "figB-1", "--sensing", "analytic"], 2, ["--sensing", "figB-1", "without"]),
    (
        ["run", "figB-3", "--model", "continuous", "--sensing", "perfect"],
        2,
        ["--sensing", "continuous"],
    ),
    (
        ["run", "fig4-13", "--model", "continuous", "--engine", "ensemble"],
        2,
        ["--engine ensemble", "--model continuous"],
    ),
    (["run", "figB-5", "--t-final", "0.01"], 2, ["--t-final", "0.01", "0.025"]),
    (["run", "pointmass-apf", "--model", "zoh"], 2, ["pointmass-apf", "--model"]),
    (["run", "pointmass-haf", "--engine", "ensemble"], 2, ["pointmass-haf", "--engine"]),
    (["run", "pointmass-haf", "--sensing", "raycast"], 2, ["--sensing", "pointmass-haf"]),
    (
        ["run", "fig4-14", "--runs", "1000000000"],
        2,
        ["--runs 1000000000", "memory", "samples"],
    ),
    (["run", "fig6-1", "--sensing", "raycast"], 2, ["--sensing", "fig6-1", "LiDARs"]),
    (["run", "pointmass-apf", "--runs", "3"], 2, ["--runs", "pointmass-apf", "line M"]),
    (["run", "figB-3", "--model", "continuous", "--plant", "drive"], 2, ["--plant", "figB-3"]),
    (["run", "pointmass-haf", "--tracking", "on"], 2, ["--tracking"]),
    (["run", "bouncing-ball", "--tracking", "off"], 2, ["bouncing-ball", "tracking"]),
    (["run", "fig6-1", "--plant", "drive"], 2, ["--plant", "fig6-1"]),
    (["run", "fig3-7", "--plant", "wheels"], 2, ["--plant", "'wheels'"]),
    (["run", "bouncing-ball", "--plant", "kinematic"], 2, ["bouncing-ball", "plant"]),
    (["run", "pointmass-haf", "--seed", "3"], 2, ["--seed", "pointmass-haf"]),
    (["run", "figC-2", "--sensing", "perfect"], 2, ["--sensing", "figC-2"]),
    (["run", "fig6-1", "--engine", "simulate"], 2, ["--engine simulate", "ensemble"]),
    (["run", "fig6-1", "--t-final", "0.01"], 2, ["--t-final", "0.025", "0.01"]),
    (["run", "figC-3", "--runs", "0"], 2, ["--runs", "'0'"]),
    (["run", "fig5-7b", "--seed", "-2"], 2, ["--seed", "'-2'"]),
    (["run", "fig3-7", "--animate"], 2, ["--animate", "fig3-7", "fig6-1"]),
    (["run", "bouncing-ball", "--animate"], 2, ["--animate", "bouncing-ball"]),
    (["run", "fig6-1", "--animate", "avi"], 2, ["--animate", "'avi'", "gif", "mp4"]),
    # list
    (["list", "--all"], 2, ["--all"]),
    (["list", "surplus"], 2, ["surplus"]),
    # compare-discretisation
    (["compare-discretisation"], 2, ["preset"]),
    (["compare-discretisation", "bouncing-ball"], 2, ["'bouncing-ball'", "fig3-8"]),
    (["compare-discretisation", "fig3-8", "--periods", "inf"], 2, ["--periods", "'inf'"]),
    (["compare-discretisation", "fig3-8", "--periods", "0"], 2, ["--periods", "'0'"]),
    (["compare-discretisation", "fig3-8", "--periods", "-0.01"], 2, ["--periods", "'-0.01'"]),
    (["compare-discretisation", "fig3-8", "--periods"], 2, ["--periods", "at least one"]),
    (["compare-discretisation", "fig3-8", "--periods", "1000"], 2, ["--periods 1000", "300"]),
    (
        ["compare-discretisation", "fig3-8", "--periods", "0.01", "0.02", "0.01"],
        2,
        ["--periods 0.01", "twice"],
    ),
    (["compare-discretisation", "fig6-1", "--periods", "0.01"], 2, ["--periods", "fig6-1"]),
    (["compare-discretisation", "fig6-1", "--runs", "2"], 2, ["--runs", "fig6-1", "run 0"]),
    (["compare-discretisation", "fig3-8", "--t-final", "5"], 2, ["--t-final", "fig3-8"]),
    (["compare-discretisation", "fig6-1", "--t-final", "0.01"], 2, ["--t-final", "0.025"]),
    (["compare-discretisation", "fig3-8", "--period", "0.01"], 2, ["--period"]),
    (["compare-discretisation", "fig3-8", "--runs", "0"], 2, ["--runs", "'0'"]),
    (["compare-discretisation", "fig3-8", "--seed", "-5"], 2, ["--seed", "'-5'"]),
    (["compare-discretisation", "fig3-8", "--out", ""], 2, ["--out", "''"]),
    (["compare-discretisation", "fig3-8", "--out", FILE], 2, ["--out", FILE]),
    (
        ["compare-discretisation", "fig3-8", "--runs", "1000000000"],
        2,
        ["--runs 1000000000", "memory"],
    ),
    # basin
    (["basin"], 2, ["PRESET"]),
    (["basin", "fig3-8", "--tracking", "on"], 2, ["fig3-8", "nothing to track"]),
    (["basin", "fig4-13", "--tracking", "yes"], 2, ["--tracking", "'yes'"]),
    (["basin", "figZ-1"], 2, ["'figZ-1'", "fig4-12"]),
    (["basin", "fig3-8", "--grid", "0", "5"], 2, ["--grid", "'0'"]),
    (["basin", "fig3-8", "--grid", "3"], 2, ["--grid", "expected 2 arguments"]),
    (["basin", "fig3-8", "--headings", "0"], 2, ["--headings", "'0'"]),
    (["basin", "fig3-8", "--samples", "-2"], 2, ["--samples", "'-2'"]),
    (["basin", "fig3-8", "--grid", "2", "2", "--samples", "3"], 2, ["--grid", "--samples"]),
    (["basin", "fig3-8", "--samples", "3", "--headings", "2"], 2, ["--headings", "grid"]),
    (["basin", "fig3-8", "--noise", "-0.1"], 2, ["--noise", "'-0.1'"]),
    (["basin", "fig3-8", "--noise", "nan"], 2, ["--noise", "'nan'"]),
    (["basin", "pointmass-apf", "--noise", "0.1"], 2, ["pointmass-apf", "noise", "0.1"]),
    (["basin", "fig3-8", "--repeats", "0"], 2, ["--repeats", "'0'"]),
    (["basin", "fig3-8", "--seed", "-1"], 2, ["--seed", "'-1'"]),
    (["basin", "fig3-8", "--workers", "0"], 2, ["--workers", "'0'"]),
    (["basin", "fig3-8", "--chunk-size", "0"], 2, ["--chunk-size", "'0'"]),
    (["basin", "fig3-8", "--t-final", "0.001"], 2, ["0.025", "0.001"]),
    (["basin", "fig3-8", "--sweep", "mu=1"], 2, ["'mu'", "omega"]),
    (["basin", "fig3-8", "--sweep", "c="], 2, ["--sweep", "NAME=V1,V2"]),
    (["basin", "fig3-8", "--sweep", "c=1,x"], 2, ["--sweep", "c", "'x'"]),
    (["basin", "fig3-8", "--region", "1", "0", "0", "1"], 2, ["--region", "XMIN <= XMAX"]),
    (["basin", "fig3-8", "--out", FILE], 2, ["--out", FILE, "is a file"]),
    (["basin", "fig3-8", "--out", FOREIGN], 2, ["--out", FOREIGN, "not a basin study", "mine.txt"]),
    (["basin", "fig3-8", "--scheduler", "http://x:1"], 2, ["--scheduler", "tcp://HOST:PORT"]),
    (["basin", "fig3-8", "--backend", "numba"], 2, ["fig3-8", "'numba'", "numpy"]),
    (["basin", "fig4-13", "--backend", "cuda"], 2, ["--backend", "'cuda'"]),
    (
        ["basin", "fig4-13", "--grid", "3000", "3000", "--chunk-size", "9000000"],
        2,
        ["--chunk-size 9000000", "memory", "GiB", "smaller --chunk-size"],
    ),
    # gains
    (["gains"], 2, ["PRESET|FILE"]),
    (["gains", "tableZ-9"], 2, ["'tableZ-9'"]),
    (["gains", "missing.toml"], 2, ["'missing.toml'"]),
    (["gains", "tableC-1", "--set", "psi_range=1/0pi"], 2, ["psi_range", "'1/0pi'"]),
    (["gains", "tableC-1", "--set", "k_z=-1"], 2, ["k_z", "-1"]),
    (["gains", "tableC-1", "--set", "k_z=abc"], 2, ["k_z", "'abc'"]),
    (["gains", "tableC-1", "--set", "k_z=inf"], 2, ["k_z", "inf"]),
    (["gains", "tableC-1", "--set", "nokey"], 2, ["--set", "'nokey'"]),
    (["gains", "tableC-1", "--set", "foo=1"], 2, ["'foo'"]),
    (["gains", "tableC-1", "--reading", "sideways"], 2, ["--reading", "'sideways'"]),
    (["gains", "tableC-1", "--js"], 2, ["--js"]),
    (["gains", NOT_TEXT], 2, [NOT_TEXT, "cannot be read", "utf-8"]),
    # horizons and periods so long or short that t_final / period overflows a count
    (["run", "fig3-7", "--t-final", "1e308", "--runs", "1"], 2, ["t_final=1e+308", "2**53"]),
    (["run", "fig4-14", "--t-final", "1e308"], 2, ["t_final=1e+308", "2**53"]),
    (["run", "fig6-1", "--t-final", "1e308"], 2, ["t_final=1e+308", "2**53"]),
    (["run", "pointmass-apf", "--t-final", "1e308"], 2, ["t_final=1e+308", "2**53"]),
    (["compare-discretisation", "fig3-8", "--periods", "5e-324"], 2, ["period=4.94066e-324"]),
    (["compare-discretisation", "fig6-1", "--t-final", "1e300"], 2, ["t_final=1e+300"]),
    (["basin", "fig4-13", "--t-final", "1e308"], 2, ["t_final=1e+308", "2**53"]),
    (["basin", "pointmass-apf", "--t-final", "1e300"], 2, ["memory", "EiB"]),
    (["run", "fig3-7", "--runs", "1" + "0" * 25], 2, ["--runs 1" + "0" * 25, "EiB"]),
    # horizons shorter than one 40 Hz period, for the continuous models too (below the
    # solver's event tolerance they failed inside the run)
    (["run", "fig4-13", "--model", "continuous", "--t-final", "1e-300"], 2, ["--t-final", "0.025"]),
    (["run", "pointmass-apf", "--t-final", "0.01"], 2, ["--t-final", "0.025", "0.01"]),
    (["basin", "pointmass-apf", "--t-final", "1e-300"], 2, ["t_final", "0.025", "1e-300"]),
    # swept values outside a parameter's range, refused before a chunk runs
    (["basin", "fig4-13", "--sweep", "mu=2,0.5"], 2, ["--sweep mu=0.5", "`mu` must be > 1"]),
    (["basin", "fig3-8", "--sweep", "h=1", "--sweep", "omega=-1"], 2, ["--sweep h=1, omega=-1"]),
    # every formation run is kept until the last ends: --runs sizes the memory
    (["run", "fig6-1", "--runs", "10000000"], 2, ["--runs 10000000", "runs kept", "TiB"]),
    (["run", "figC-1", "--runs", "1" + "0" * 20, "--t-final", "0.05"], 2, ["EiB"]),
    # did you mean?
    (["run", "fig3_8"], 2, ["'fig3_8'", "did you mean 'fig3-8'?", "fig6-1"]),
    (["run", "Fig6-1"], 2, ["did you mean 'fig6-1'?"]),
    (["basin", "fig4-13x"], 2, ["'fig4-13x'", "did you mean 'fig4-13'?"]),
    (["compare-discretisation", "fig6_1"], 2, ["did you mean 'fig6-1'?"]),
    (["gains", "tablec-1"], 2, ["did you mean 'tableC-1'?"]),
    # names the file system cannot hold, with the lock and staging names beside them
    (["run", "bouncing-ball", "--out", "a" * 220], 2, ["--out", "220 bytes", "207"]),
    (["run", "bouncing-ball", "--out", "é" * 110], 2, ["--out", "220 bytes"]),
    (["run", "bouncing-ball", "--out", "a" * 300 + "/x"], 2, ["300 bytes", "255"]),
    (["basin", "fig3-8", "--out", "a" * 300], 2, ["--out", "300 bytes"]),
    (["compare-discretisation", "fig3-8", "--out", "b" * 250], 2, ["--out", "250 bytes"]),
    (["run", "bouncing-ball", "--out", "/".join(["c" * 200] * 21)], 2, ["path is", "bytes long"]),
    # reproduce: the ledger, the selection, the folder, --compare's files
    (["reproduce", "--workers", "0"], 2, ["--workers", "got '0'"]),
    (["reproduce", "--only", "B-3.traped"], 2, ["'B-3.traped'", "did you mean 'B-3.trapped'?"]),
    (["reproduce", "--ledger", FILE], 2, ["--ledger a-file: invalid TOML"]),
    (["reproduce", "--ledger", NOT_TEXT], 2, ["not a UTF-8 text file"]),
    (["reproduce", "--out", FILE], 2, ["--out a-file is a file"]),
    (["reproduce", "--out", FOREIGN], 2, ["holds files that are not a reproduction (mine.txt)"]),
    (["reproduce", "--compare", FILE, FILE], 2, ["--compare a-file: not JSON"]),
]


def _snapshot(root):
    return {
        str(p.relative_to(root)): (
            p.is_dir(),
            p.stat().st_mtime_ns,
            p.read_bytes() if p.is_file() else b"",
        )
        for p in sorted(root.rglob("*"))
    }


@pytest.fixture
def workdir(tmp_path, monkeypatch):
    (tmp_path / FILE).write_text("not a folder\n")
    (tmp_path / NOT_TEXT).write_bytes("k_z = 0.02 # \u00b0".encode("latin-1"))
    (tmp_path / FOREIGN).mkdir()
    (tmp_path / FOREIGN / "mine.txt").write_text("the user's own notes\n")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_there_are_at_least_40_cases_covering_every_subcommand():
    assert len(CASES) >= 40
    commands = {argv[0] for argv, _, _ in CASES if argv and not argv[0].startswith("-")}
    assert {"run", "list", "compare-discretisation", "gains", "basin", "reproduce"} <= commands


@pytest.mark.parametrize(
    ("argv", "status", "needles"), CASES, ids=[" ".join(c[0]) or "(none)" for c in CASES]
)
def test_bad_command_line_is_refused_before_any_work(workdir, capsys, argv, status, needles):
    before = _snapshot(workdir)
    assert main(argv) == status
    err = capsys.readouterr().err
    for needle in needles:
        assert needle in err, f"{needle!r} not in {err!r}"
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("hybridkit"), err  # one error line last
    assert _snapshot(workdir) == before
    assert not os.path.exists(workdir / "hybridkit-out")
