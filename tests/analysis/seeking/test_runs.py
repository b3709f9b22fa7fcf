"""Running the Chapter 3 presets: engines on one sample grid, sensor designs, drift."""

import dataclasses

import numpy as np
import pytest

from analysis.metrics import ensemble_metrics
from analysis.seeking import compare_discretisation, run_preset, sample_count
from models.drive import REGULARISATION_TAU
from models.presets import get_preset


def test_ensemble_and_simulate_engines_give_the_same_trajectories():
    # fig3-8's loop is chaotic (rounding differences grow ~e^{1.2 t}: 1e-13 m at 2.5 s,
    # 3e-9 m at 10 s, 5e-4 m at 20 s), so the engines are compared over 10 s
    preset = dataclasses.replace(get_preset("fig3-8"), n_runs=2, t_final=10.0)
    ens = run_preset(preset, model="zoh", engine="ensemble")
    sim = run_preset(preset, model="zoh", engine="simulate")
    for (t1, p1), (t2, p2) in zip(ens.runs, sim.runs):
        np.testing.assert_allclose(t2, t1, atol=1e-9)
        np.testing.assert_allclose(p2, p1, atol=1e-8)


def test_simulate_engine_records_the_ensembles_sample_grid_regression_800_vs_801():
    # the simulate engine stopped 1e-9 s short of the horizon and lost sample n: 800
    # samples where the ensemble has 801 for 20 s, and final_distance one period apart.
    # Over 2 s of the non-chaotic fixed-sensor fig3-7 the two must agree to rounding.
    preset = dataclasses.replace(get_preset("fig3-7"), n_runs=2, t_final=2.0)
    ens = run_preset(preset, engine="ensemble")
    sim = run_preset(preset, engine="simulate")
    grid = np.arange(81) * 0.025
    for (t_ens, _), (t_sim, _) in zip(ens.runs, sim.runs):
        assert len(t_ens) == len(t_sim) == 81
        np.testing.assert_allclose(t_ens, grid, atol=1e-12)
        np.testing.assert_allclose(t_sim, grid, atol=1e-9)
    m_ens = ensemble_metrics(ens.runs, ens.source)
    m_sim = ensemble_metrics(sim.runs, sim.source)
    assert m_sim.final_distance == pytest.approx(m_ens.final_distance, abs=1e-9)
    for a, b in zip(m_ens.runs, m_sim.runs):
        assert b.total_path_length == pytest.approx(a.total_path_length, abs=1e-9)
        assert b.outcome == a.outcome


@pytest.mark.parametrize(
    ("t_final", "n"), [(20.0, 800), (0.025, 1), (0.01, 1), (0.0374, 1), (0.0376, 2)]
)
def test_sample_count_rounds_the_horizon_to_whole_periods(t_final, n):
    assert sample_count(t_final, 0.025) == n


@pytest.mark.parametrize("engine", ["ensemble", "simulate"])
def test_a_horizon_between_samples_is_rounded_alike_by_both_engines(engine):
    preset = dataclasses.replace(get_preset("fig3-7"), n_runs=1, t_final=0.06)
    ((t, poses),) = run_preset(preset, engine=engine).runs
    np.testing.assert_allclose(t, [0.0, 0.025, 0.05], atol=1e-9)
    assert poses.shape == (3, 3)


def test_progress_reports_the_simulated_time_of_every_run():
    preset = dataclasses.replace(get_preset("fig3-7"), n_runs=3, t_final=1.0)
    for engine in ("ensemble", "simulate"):
        done = []
        run_preset(preset, engine=engine, progress=done.append)
        assert sum(done) == pytest.approx(3.0, rel=1e-12)
    done = []
    run_preset(preset, model="continuous", progress=done.append)
    assert sum(done) == pytest.approx(3.0, rel=1e-12)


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
    # with the preset's drive on both sides; measured 0.0099 m at 1/40 s, 0.0011 m at 1/640 s
    # (at 1/160 s still 0.0073 m: the rate limits saturate at other instants than at 40 Hz)
    preset = dataclasses.replace(get_preset("figA-13"), n_runs=1, t_final=10.0)
    comparison = compare_discretisation(preset, periods=(1 / 40, 1 / 640))
    coarse, fine = (comparison.drift[label].max() for label in comparison.labels[1:])
    assert fine < coarse / 4
    assert "drift max" in comparison.table()


def test_continuous_drive_is_the_limit_of_the_sampled_drive():
    # fig3-7 with its ROSbot drive, 5 s from (3, 3): the continuous model (drive_rates, the
    # rate limits regularised by a 1 ms lag) against the 40 Hz loop at T = 1/40, 1/160, 1/640.
    # On the same ODE (the sampled drive given the 1 ms lag) the drift is first order in T,
    # measured 0.022, 0.0063, 0.0013 m; on the pure rate limit it levels at the regularisation's
    # 0.0025 m. The continuous reference at rtol 1e-10 (1e-8 is off by 0.002 m at 5 s).
    preset = dataclasses.replace(get_preset("fig3-7"), n_runs=1, t_final=5.0)
    grid = np.linspace(0.0, preset.t_final, 601)
    ((t, poses),) = run_preset(preset, model="continuous", rtol=1e-10).runs
    reference = np.stack([np.interp(grid, t, poses[:, k]) for k in (0, 1)], axis=-1)

    def drift(drive, period):
        ((t, poses),) = run_preset(
            dataclasses.replace(preset, drive=drive), model="zoh", period=period
        ).runs
        xy = np.stack([np.interp(grid, t, poses[:, k]) for k in (0, 1)], axis=-1)
        return np.linalg.norm(xy - reference, axis=-1).max()

    periods = (1 / 40, 1 / 160, 1 / 640)
    lagged = dataclasses.replace(preset.drive, tau=REGULARISATION_TAU)
    drifts = [drift(lagged, T) for T in periods]
    assert drifts[1] < drifts[0] / 2.5 and drifts[2] < drifts[1] / 2.5  # first order: / 4
    assert drifts[2] < 2e-3  # m
    assert drift(preset.drive, periods[-1]) < 4e-3  # m


@pytest.mark.slow
def test_zoh_drift_shrinks_with_the_period_at_the_defaults_of_the_command_line():
    # compare-discretisation figA-13 as the command line runs it: 10 runs of 300 s at
    # 1/40, 1/100 and 1/400 s. Until the runs reach the source (~170 s) the drift is
    # ordered by the period; after, every model circles the source and it is not.
    comparison = compare_discretisation(get_preset("figA-13"))
    before = comparison.grid <= 150.0
    drifts = [comparison.drift[label][:, before].max() for label in comparison.labels[1:]]
    assert drifts == sorted(drifts, reverse=True)
    assert drifts[-1] < drifts[0] / 4


@pytest.mark.parametrize("periods", [(), (0.0,), (float("inf"),), (float("nan"),)])
def test_bad_periods_are_refused_before_any_run(periods):
    preset = dataclasses.replace(get_preset("figA-13"), n_runs=1, t_final=1.0)
    with pytest.raises(ValueError, match="periods must"):
        compare_discretisation(preset, periods)
