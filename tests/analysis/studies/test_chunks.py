"""A chunk's columns against a second computation: the shared metrics on recorded runs,
and individual runs of the same presets (the ``hybridkit run`` path) for the same starts."""

import dataclasses
import json
import math
import sys

import numpy as np
import pandas as pd
import pytest

from analysis.avoidance import run_avoidance
from analysis.metrics import (
    ROSBOT_FOOTPRINT,
    Outcome,
    classify_outcome,
    run_metrics,
    time_to_source,
)
from analysis.seeking import run_preset
from analysis.studies import StudyConfig, clearance, run_chunk, run_study
from hybrid import MemberStreams, simulate_ensemble
from models.avoidance import get_avoidance_preset
from models.presets import get_preset

from .toy import MODELS, OBSTACLE, toy_system


class _Stream(MemberStreams):
    """The study's noise streams for one member run alone: always stream ``stream``."""

    def __init__(self, seed, stream):
        super().__init__(seed)
        self.stream = stream

    def select(self, members):
        return super().select([self.stream])


def _reference(config, row):
    """The toy member ``row`` run alone, its history recorded, measured by analysis.metrics."""
    streams = _Stream(config.seeds()[1], row.stream) if row.noise_std > 0 else None
    system = toy_system(0.5, row.noise_std, streams)
    pose = np.array([[row.x0, row.y0, row.theta0]])
    n = round(config.t_final / system.period)
    run = simulate_ensemble(system, pose, np.zeros((1, 1)), n_samples=n, streams=streams)
    t, poses = run.member_history(0)
    gap = clearance(poses, OBSTACLE.center, OBSTACLE.radius)
    near = np.hypot(poses[:-1, 0] - 2.0, poses[:-1, 1]) < 1.5  # q after each update
    if gap.min() <= 0:
        outcome = Outcome.CRASHED
    else:
        outcome = classify_outcome(t, poses, (0.0, 0.0), stuck_window=5.0)
    arrival = time_to_source(t, poses, (0.0, 0.0))
    return outcome.value, arrival, gap.min(), np.count_nonzero(np.diff(near)), poses[-1]


def _member_preset(base, row, config, **model):
    """``base`` as a study member's run: its start, the study's seed and horizon, run
    ``row.stream`` of ``row.stream + 1`` without heading jitter, ``model`` replaced."""
    return dataclasses.replace(
        base,
        **model,
        initial_position=(row.x0, row.y0),
        heading_jitter_std=0.0,
        n_runs=row.stream + 1,
        seed=config.seed,
        t_final=config.t_final,
    )


@pytest.mark.parametrize("noise", [0.0, 0.02])
def test_running_metrics_equal_the_shared_metrics_on_recorded_runs(noise):
    config = StudyConfig(
        "toy", region=(-12.0, 4.0, -4.5, 4.5), grid=(5, 3), headings=4, noise=(noise,),
        t_final=20.0, chunk_size=20,
    )  # fmt: skip
    table = pd.concat([run_chunk(config, i, MODELS) for i in range(config.n_chunks)])
    assert set(table["outcome"]) == {"reached", "crashed", "timeout", "stuck"}
    assert table["member"].tolist() == list(range(config.n_members))
    for row in table.itertuples():
        outcome, arrival, gap, switches, final = _reference(config, row)
        assert row.outcome == outcome
        if arrival is None:
            assert math.isnan(row.time_to_source)
        else:
            assert row.time_to_source == pytest.approx(arrival, abs=1e-12)
        assert row.min_clearance == pytest.approx(gap, abs=1e-12)
        assert row.mode_switches == switches
        np.testing.assert_allclose([row.x_final, row.y_final], final[:2], atol=1e-12)


@pytest.mark.parametrize("noise", [0.0, 0.01])
def test_a_grid_study_reproduces_individual_preset_runs_member_for_member(noise):
    """Each member equals run ``stream`` of the preset started at its position (heading to
    the source, no jitter), with the study's seed and noise, as ``hybridkit run`` runs it
    (its default engine, one batch of the preset's runs, on NumPy like the study's seeker):
    to rounding, not to the bit, since the study's batch holds other starts."""
    config = StudyConfig(
        "fig3-8", region=(-1.0, 1.0, -1.0, 1.0), grid=(2, 2), noise=(noise,), seed=7,
        t_final=40.0, chunk_size=3,
    )  # fmt: skip
    table = run_chunk(config, 0, None), run_chunk(config, 1, None)
    rows = [row for frame in table for row in frame.itertuples()]
    assert len(rows) == 4
    base = get_preset("fig3-8")
    for row in rows:
        params = dataclasses.replace(base.params, noise_std=row.noise_std)
        preset = _member_preset(base, row, config, params=params)
        assert preset.initial_poses()[row.stream, 2] == pytest.approx(row.theta0, abs=1e-15)
        t, poses = run_preset(preset, engine="ensemble", backend="numpy").runs[row.stream]
        metrics = run_metrics(t, poses, preset.params.field.source)
        assert row.outcome == metrics.outcome.value
        if metrics.time_to_source is None:
            assert math.isnan(row.time_to_source)
        else:
            assert row.time_to_source == pytest.approx(metrics.time_to_source, abs=1e-12)
        np.testing.assert_allclose([row.x_final, row.y_final, row.theta_final], poses[-1],
                                   atol=1e-12)  # fmt: skip
    assert {row.outcome for row in rows} == {"reached"}


def test_a_model_without_obstacle_or_modes_has_nan_columns():
    config = StudyConfig("fig3-8", region=(1.0, 1.0, 1.0, 1.0), grid=(1, 1), t_final=1.0)
    row = run_chunk(config, 0).iloc[0]
    assert math.isnan(row["min_clearance"]) and math.isnan(row["mode_switches"])
    assert row["termination_cause"] == "T_REACHED_END_OF_TSPAN"


def test_a_sensing_leader_study_reproduces_individual_avoidance_runs_member_for_member():
    """The HAF leader fed by the analytic scan (the default sensing, with the LiDAR's
    range noise): each member equals run ``stream`` of the avoidance preset started at its
    pose, with the study's seed, as ``hybridkit run fig4-13`` runs it (its noise streams:
    measurement and range noise per run), to rounding (the batches differ)."""
    config = StudyConfig(
        "fig4-13", region=(4.5, 7.5, 4.5, 7.5), grid=(2, 2), noise=(0.01,), seed=11,
        t_final=10.0, chunk_size=3,
    )  # fmt: skip
    rows = [row for i in range(config.n_chunks) for row in run_chunk(config, i).itertuples()]
    assert len(rows) == 4
    base = get_avoidance_preset("fig4-13")
    switched = 0
    for row in rows:
        seeking = dataclasses.replace(base.seeking, noise_std=row.noise_std)
        preset = _member_preset(base, row, config, seeking=seeking)
        assert preset.initial_poses()[row.stream, 2] == pytest.approx(row.theta0, abs=1e-15)
        runs = run_avoidance(preset, sensing="analytic")
        assert (runs.model, runs.engine, runs.sensing) == ("zoh", "ensemble", "analytic")
        t, poses, q = runs.runs[row.stream]
        assert t[-1] == pytest.approx(row.end_time, abs=1e-12)
        np.testing.assert_allclose([row.x_final, row.y_final, row.theta_final], poses[-1],
                                   atol=1e-9)  # fmt: skip
        gap = clearance(poses, base.obstacle_center, base.obstacle_radius, ROSBOT_FOOTPRINT)
        assert row.min_clearance == pytest.approx(gap.min(), abs=1e-9)
        memory = np.r_[0, q[:-1]]  # the mode the controller held at each sample
        assert row.mode_switches == np.count_nonzero(np.diff(memory))
        switched += row.mode_switches > 0
    assert switched >= 1  # the start near the obstacle enters the perimeter


def test_the_sensing_is_stored_and_a_resume_with_another_is_refused(tmp_path):
    fields = dict(region=(5.0, 5.0, 5.0, 5.0), grid=(1, 1), t_final=0.5)
    run_study(StudyConfig("fig4-13", **fields), tmp_path / "study")
    stored = json.loads((tmp_path / "study" / "study.json").read_text())["config"]
    assert stored["sensing"] == "analytic"  # the default, written out
    assert stored["tracking"] is True  # likewise: the obstacle_detector's tracker on
    run_study(StudyConfig("fig4-13", **fields, sensing="analytic"), tmp_path / "study",
              resume=True)  # fmt: skip
    with pytest.raises(ValueError, match=r"sensing 'analytic' \(asked: 'raycast'\)"):
        run_study(StudyConfig("fig4-13", **fields, sensing="raycast"), tmp_path / "study",
                  resume=True)  # fmt: skip


def test_tracking_is_part_of_the_study_and_acts_on_its_members(tmp_path):
    """--tracking off is stored and refused on resume of a tracked study; the tracker
    changes what the leader acts on, so the members' final poses differ."""
    fields = dict(region=(4.5, 4.5, 4.5, 4.5), grid=(1, 1), t_final=3.0)
    tracked = run_study(StudyConfig("fig4-13", **fields), tmp_path / "on")
    raw = run_study(StudyConfig("fig4-13", **fields, tracking=False), tmp_path / "off")
    stored = json.loads((tmp_path / "off" / "study.json").read_text())["config"]
    assert stored["tracking"] is False
    assert tracked["x_final"].iloc[0] != raw["x_final"].iloc[0]
    with pytest.raises(ValueError, match="tracking"):
        run_study(StudyConfig("fig4-13", **fields, tracking=False), tmp_path / "on",
                  resume=True)  # fmt: skip


@pytest.mark.parametrize("tracking", [True, "on", 1])
def test_tracking_must_be_a_bool_and_needs_a_model_that_senses(tmp_path, tracking):
    match = "nothing to track" if tracking is True else "tracking must be True, False or None"
    with pytest.raises(ValueError, match=match):
        run_study(StudyConfig("fig3-8", region=(5, 6, 5, 6), tracking=tracking), tmp_path / "s")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    ("model", "sensing", "message"),
    [
        ("fig3-8", "analytic", "fig3-8 senses nothing"),
        ("pointmass-haf", "perfect", "pointmass-haf senses nothing"),
        ("fig4-13", "lidar", r"sensing must be one of \('perfect', 'analytic', 'raycast'\)"),
    ],
)
def test_a_sensing_the_model_lacks_is_refused_by_name(tmp_path, model, sensing, message):
    with pytest.raises(ValueError, match=message):
        run_study(StudyConfig(model, region=(5, 6, 5, 6), sensing=sensing), tmp_path / "s")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("sensing", ["perfect", "analytic"])
def test_the_compiled_haf_backend_gives_the_numpy_table(sensing):
    """On the true circle in range (``perfect``) the two backends' runs agree to 1e-9
    over 30 s. The scan's grouping is discontinuous in the pose (a ray joins or leaves
    a group), so there a last-bit difference between libm and NumPy can grow into a
    different run: with ``analytic`` the horizon is 2 s (80 samples, 20 scans)."""
    pytest.importorskip("numba", reason='the compiled backend needs pip install "hybridkit[numba]"')
    t_final = 30.0 if sensing == "perfect" else 2.0
    fields = dict(region=(4.5, 7.5, 4.5, 7.5), grid=(3, 2), headings=2, noise=(0.02,),
                  t_final=t_final, sensing=sensing)  # fmt: skip
    numpy_, numba_ = (
        run_chunk(StudyConfig("fig4-13", **fields, backend=backend), 0)
        for backend in ("numpy", "numba")
    )
    for column in ("outcome", "mode_switches", "termination_cause"):
        assert numba_[column].tolist() == numpy_[column].tolist()
    for column in ("min_clearance", "x_final", "y_final", "theta_final", "final_distance"):
        np.testing.assert_allclose(numba_[column], numpy_[column], rtol=0, atol=1e-9)
    if sensing == "perfect":
        assert (numpy_["mode_switches"] >= 1).sum() >= 6  # most starts reach the perimeter


def test_without_numba_the_compiled_backend_is_refused_with_the_extra_to_install(
    monkeypatch, tmp_path
):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba raises ImportError
    config = StudyConfig("fig4-14", region=(5, 6, 5, 6), backend="numba")
    with pytest.raises(ValueError, match=r'needs numba, .*pip install "hybridkit\[numba\]"'):
        run_study(config, tmp_path / "study")
    assert list(tmp_path.iterdir()) == []
    with pytest.raises(ValueError, match=r"fig4-12 has no 'numba' backend; it has numpy"):
        run_study(dataclasses.replace(config, model="fig4-12"), tmp_path / "study")
