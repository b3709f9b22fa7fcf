"""`hybridkit run` on the Chapter 3 presets: the metrics.json contract, engines, determinism."""

import dataclasses
import json

import numpy as np
import pytest

from analysis.cli import main
from analysis.discretisation import compare_discretisation
from analysis.seeking_runs import run_preset
from models.presets import get_preset


def _run(tmp_path, *args):
    out = tmp_path / "out"
    assert main(["run", *args, "--out", str(out)]) == 0
    return json.loads((out / "metrics.json").read_text()), out


def test_metrics_json_contract(tmp_path, capsys):
    metrics, out = _run(tmp_path, "fig3-7", "--runs", "2", "--t-final", "20")
    assert set(metrics) == {"preset", "parameters", "runs", "summary", "thesis", "figures"}
    assert metrics["preset"] == "fig3-7"
    assert metrics["parameters"]["omega"] == 0.5 and metrics["parameters"]["n_runs"] == 2
    assert len(metrics["runs"]) == 2
    for record in metrics["runs"]:
        assert {"seed", "outcome", "time_to_source", "path_length", "convergence"} <= set(record)
        assert record["outcome"] in {"reached", "crashed", "stuck", "timeout"}
    assert metrics["thesis"]["time_to_source"] == 176.8
    assert set(metrics["summary"]) >= {
        "time_to_source",
        "path_length",
        "path_consistency",
        "convergence",
    }
    assert (out / "fig3-7.png").exists()
    printed = capsys.readouterr().out
    assert "thesis" in printed and "176.800" in printed


def test_same_seed_same_numbers_and_another_seed_other_numbers(tmp_path):
    a, _ = _run(tmp_path / "a", "figA-13", "--runs", "3", "--t-final", "10", "--seed", "7")
    b, _ = _run(tmp_path / "b", "figA-13", "--runs", "3", "--t-final", "10", "--seed", "7")
    c, _ = _run(tmp_path / "c", "figA-13", "--runs", "3", "--t-final", "10", "--seed", "8")
    assert a["runs"] == b["runs"]
    assert a["runs"][0]["initial_pose"] != c["runs"][0]["initial_pose"]


def test_ensemble_and_simulate_engines_give_the_same_trajectories():
    # fig3-8's loop is chaotic (rounding differences grow ~e^{1.2 t}: 1e-13 m at 2.5 s,
    # 3e-9 m at 10 s, 5e-4 m at 20 s), so the engines are compared over 10 s
    preset = dataclasses.replace(get_preset("fig3-8"), n_runs=2, t_final=10.0)
    ens = run_preset(preset, model="zoh", engine="ensemble")
    sim = run_preset(preset, model="zoh", engine="simulate")
    for (t1, p1), (t2, p2) in zip(ens.runs, sim.runs):
        k = min(len(t1), len(t2))
        assert k >= 399
        np.testing.assert_allclose(t2[:k], t1[:k], atol=1e-9)
        np.testing.assert_allclose(p2[:k], p1[:k], atol=1e-8)


def _misalignment(runs, seconds=60.0):
    """Mean angle between the 1-s displacement and the direction to the source."""
    angles = []
    for t, poses in runs.runs:
        grid = np.arange(0.0, seconds, 1.0)
        xy = np.stack([np.interp(grid, t, poses[:, k]) for k in (0, 1)], axis=-1)
        step = np.diff(xy, axis=0)
        to_source = -xy[:-1]
        cos = np.sum(step * to_source, axis=1) / (
            np.linalg.norm(step, axis=1) * np.linalg.norm(to_source, axis=1)
        )
        angles.append(np.arccos(np.clip(cos, -1, 1)))
    return float(np.mean(angles))


@pytest.mark.parametrize(
    ("plant", "bound"),
    # measured: 0.04 rad kinematic, 0.14 rad with the drive (the fixed sensor: 1.4 and 1.3 rad)
    [("default", 0.2), ("kinematic", 0.1)],
)
def test_oscillating_sensor_follows_the_gradient_more_directly_than_the_fixed_sensor(plant, bound):
    # Section 3-4: fixed-sensor paths loop sinusoidally; oscillating-sensor paths follow the
    # gradient. Over the first 60 s from (3, 3), in the quadratic field.
    def short(name):
        preset = dataclasses.replace(get_preset(name), n_runs=2, t_final=60.0)
        return preset if plant == "default" else dataclasses.replace(preset, drive=None)

    fixed, oscillating = run_preset(short("figA-2")), run_preset(short("figA-13"))
    assert _misalignment(oscillating) < bound  # rad
    assert _misalignment(fixed) > 5 * _misalignment(oscillating)


def test_zoh_drift_from_the_continuous_model_shrinks_with_the_period():
    preset = dataclasses.replace(get_preset("figA-13"), n_runs=1, t_final=10.0)
    comparison = compare_discretisation(preset, periods=(1 / 40, 1 / 160))
    coarse, fine = (comparison.drift[label].max() for label in comparison.labels[1:])
    assert fine < coarse / 2
    assert "drift max" in comparison.table()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["run", "fig3-7", "--runs", "0"], "runs must be >= 1, got 0"),
        (["run", "figZ-1"], "unknown scenario 'figZ-1'"),
        (
            ["run", "fig3-7", "--model", "continuous", "--engine", "ensemble"],
            "engine 'ensemble' runs sampled-data models only",
        ),
        (["run", "fig3-7", "--t-final", "-1"], "t_final must be > 0 s, got -1.0"),
    ],
)
def test_bad_run_arguments_are_named(tmp_path, capsys, args, message):
    assert main([*args, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err
