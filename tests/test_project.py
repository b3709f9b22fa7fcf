"""Project-level gates: the layer contracts, the CLI entry point, the benchmarks."""

import fnmatch
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_layers_hold_as_import_linter_contracts():
    lint = shutil.which("lint-imports")
    if lint is None:
        pytest.skip("import-linter is not installed (pip install '.[test]')")
    result = subprocess.run([lint], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_hybridkit_run_writes_the_metrics_contract(tmp_path):
    out = tmp_path / "ball"
    result = subprocess.run(
        [sys.executable, "-m", "analysis.cli", "run", "bouncing-ball", "--out", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) >= {"preset", "parameters", "runs", "summary"}
    assert metrics["summary"]["n_jumps"] == 30
    assert metrics["summary"]["max_jump_time_error"] < 1e-8
    assert (out / "bouncing_ball.png").stat().st_size > 10_000


def test_unknown_scenario_is_a_clear_error(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "analysis.cli", "run", "fig9-9"],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert "unknown scenario 'fig9-9'" in result.stderr and "; choose from" in result.stderr


def test_benchmarks_run_as_a_smoke_test():
    result = subprocess.run(
        [
            sys.executable,
            "benchmarks/run.py",
            "--quick",
            "--no-update",
            "timer40hz",
            "bouncing_ball",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 0, result.stderr
    rows = [json.loads(line) for line in result.stdout.splitlines()]
    assert [r["name"] for r in rows] == ["timer40hz", "bouncing_ball"]
    assert all(r["value"] > 0 and r["baseline"] > 0 for r in rows)
    assert rows[1]["error"] <= 1e-8


def test_an_option_a_scenario_does_not_use_is_refused(tmp_path):
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "analysis.cli",
            "run",
            "bouncing-ball",
            "--model",
            "zoh",
            "--out",
            str(tmp_path),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    assert "the bouncing-ball scenario takes no --model, got model='zoh'" in result.stderr


def test_only_the_compiled_modules_import_numba_at_their_top():
    # conftest.py leaves the modules named so out of doctest collection without numba
    # (and models._backends.compiled imports them only on request)
    import conftest

    globs = ["models/_*_compiled.py", "models/*/_compiled.py", "models/*/_*_compiled.py"]
    importing = sorted(
        path.relative_to(ROOT).as_posix()
        for package in ("hybrid", "models", "analysis")
        for path in (ROOT / package).rglob("*.py")
        if any(
            line.startswith(("import numba", "from numba"))
            for line in path.read_text(encoding="utf-8").splitlines()
        )
    )
    assert len(importing) >= 3
    assert all(any(fnmatch.fnmatch(p, g) for g in globs) for p in importing), importing
    assert getattr(conftest, "collect_ignore_glob", globs) == globs
