"""``hybridkit basin``: a study end to end, its files and summary, a resume that adds nothing."""

import dataclasses
import json

import numpy as np
import pandas as pd
import pytest

from analysis.cli import main
from models.avoidance import get_avoidance_preset

ARGS = ["basin", "pointmass-apf", "--grid", "3", "3", "--region", "5", "7", "5", "7",
        "--t-final", "10", "--chunk-size", "4", "--workers", "2"]  # fmt: skip


def test_basin_writes_the_dataset_summary_and_figures(tmp_path, capsys):
    out = tmp_path / "study"
    assert main([*ARGS, "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "failure set behind the obstacle against line M" in printed
    assert sorted(p.name for p in out.iterdir()) == [
        "basin.png", "fractions.png", "manifest.json", "members", "study.json", "summary.json"
    ]  # fmt: skip
    table = pd.read_parquet(out / "members")
    assert len(table) == 9 and (table["outcome"] == "stuck").sum() == 3
    summary = json.loads((out / "summary.json").read_text())
    assert summary["line_m"][0]["failures"] == 3 and summary["line_m"][0]["far"] == 0
    stuck = next(f for f in summary["fractions"] if f["outcome"] == "stuck")
    assert (stuck["count"], stuck["n"]) == (3, 9) and stuck["low"] < 1 / 3 < stuck["high"]
    for name in ("basin.png", "fractions.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = {p.name: p.stat().st_mtime_ns for p in (out / "members").iterdir()}
    assert main([*ARGS, "--out", str(out), "--resume"]) == 0  # nothing left to run
    assert {p.name: p.stat().st_mtime_ns for p in (out / "members").iterdir()} == before
    capsys.readouterr()
    (out / "summary.json").write_text("my edit")  # regression: it was replaced silently
    assert main([*ARGS, "--out", str(out), "--resume"]) == 2
    assert "summary.json (changed since hybridkit wrote it)" in capsys.readouterr().err
    assert (out / "summary.json").read_text() == "my edit"


def test_a_result_file_that_appears_during_the_study_is_kept_in_one_line(
    tmp_path, capsys, monkeypatch
):
    from analysis.cli import basin

    out = tmp_path / "study"
    summary = basin._summary

    def and_a_user_writes_summary_json(*args):
        (out / "summary.json").write_text("mine")
        return summary(*args)

    monkeypatch.setattr(basin, "_summary", and_a_user_writes_summary_json)
    assert main([*ARGS, "--workers", "1", "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert "summary.json (not in its manifest)" in err and "--resume continues" in err
    assert sorted(p.name for p in out.iterdir()) == ["members", "study.json", "summary.json"]
    assert (out / "summary.json").read_text() == "mine"
    monkeypatch.setattr(basin, "_summary", summary)
    (out / "summary.json").unlink()
    assert main([*ARGS, "--out", str(out), "--resume"]) == 0
    assert json.loads((out / "summary.json").read_text())["members"] == 9


def test_fig4_14_draws_random_starts_and_headings_in_its_green_region(tmp_path):
    """The avoidance preset's band along line M (3.25-4.75 m from the obstacle's centre,
    +-1 m across), the same draws as ``hybridkit run fig4-14`` for the same seed."""
    out = tmp_path / "fig4-14"
    args = ["basin", "fig4-14", "--samples", "6", "--t-final", "1", "--seed", "5"]
    assert main([*args, "--out", str(out)]) == 0
    config = json.loads((out / "study.json").read_text())["config"]
    assert (config["sampling"], config["region"]) == ("random", [3.25, 4.75, -1.0, 1.0])
    assert config["frame"] == [3.0, 3.0, pytest.approx(np.pi / 4, abs=1e-15)]
    table = pd.read_parquet(out / "members")
    offset = table[["x0", "y0"]].to_numpy() - 3.0
    along = offset @ np.array([1.0, 1.0]) / np.sqrt(2.0)
    across = offset @ np.array([-1.0, 1.0]) / np.sqrt(2.0)
    assert np.all((along >= 3.25) & (along <= 4.75)) and np.all(np.abs(across) <= 1.0)
    assert table["theta0"].between(-3.1416, 3.1416).all() and table["theta0"].nunique() == 6
    assert (table["mode_switches"] >= 0).all() and (table["min_clearance"] > 0).all()
    preset = dataclasses.replace(get_avoidance_preset("fig4-14"), n_runs=6, seed=5)
    np.testing.assert_array_equal(table[["x0", "y0", "theta0"]], preset.initial_poses())
