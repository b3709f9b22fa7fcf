"""Tests of models.presets against the thesis's Chapter 3 and Appendix A tables."""

import dataclasses
import math

import numpy as np
import pytest

from models.presets import ReportedPerformance, get_preset, list_presets

FIXED = ["fig3-7", *(f"figA-{i}" for i in range(1, 12))]
OSCILLATING = [*(f"figA-{i}" for i in range(12, 16)), "fig3-8"]
MISSING_TABLES = ["figA-3", "figA-5", "figA-9", "figA-11", "figA-13", "fig3-8"]

# (preset, parameter, value) as printed in the thesis's tables
PRINTED = [
    ("fig3-7", "omega", 0.5),
    ("fig3-7", "c", 80.0),
    ("fig3-7", "V_c", 0.005),
    ("figA-1", "omega", 0.25),
    ("figA-4", "c", 160.0),
    ("figA-6", "h", 0.5),
    ("figA-7", "alpha", 3.6),
    ("figA-8", "alpha", 0.9),
    ("figA-10", "V_c", 0.05),
    ("figA-12", "omega", 30.0),
    ("figA-12", "b", -0.25),
    ("figA-14", "omega", 10.0),
    ("figA-15", "h", 5.0),
    ("figA-15", "omega", 20.0),
]
# inferred preset -> (the preset it varies, the one parameter that differs, its value)
INFERRED = {
    "figA-3": ("figA-2", "omega", 1.0),
    "figA-5": ("figA-2", "h", 2.0),
    "figA-9": ("figA-2", "b", 1.0),
    "figA-11": ("fig3-7", "R", 0.05),
    "figA-13": ("figA-15", "h", 1.0),
    "fig3-8": ("figA-13", "c", 160.0),
}
PARAMETERS = ("omega", "h", "c", "alpha", "R", "b", "V_c")


def test_all_thesis_figures_are_presets():
    assert sorted(list_presets()) == sorted(FIXED + OSCILLATING)


@pytest.mark.parametrize("name", FIXED + OSCILLATING)
def test_common_set_up_of_section_3_3(name):
    preset = get_preset(name)
    assert preset.name == name
    assert preset.params.sensor == ("fixed" if name in FIXED else "oscillating")
    assert preset.n_runs == 10
    assert preset.initial_position == (3.0, 3.0)
    assert preset.nominal_heading == pytest.approx(-3 * math.pi / 4, rel=1e-15)
    assert preset.params.field.source == (0.0, 0.0)
    assert preset.params.T == 1 / 40
    assert preset.n_steps == 12000
    assert preset.params.discrete_filter_sign == "c2d"
    assert (preset.reported is None) == (name in MISSING_TABLES)
    assert bool(preset.inferred) == bool(preset.inference) == (name in MISSING_TABLES)


@pytest.mark.parametrize(("name", "key", "value"), PRINTED)
def test_printed_tables(name, key, value):
    assert getattr(get_preset(name).params, key) == value


def test_figure_3_7_is_figure_a_2():
    assert get_preset("fig3-7").params == get_preset("figA-2").params
    assert get_preset("fig3-7").reported == get_preset("figA-2").reported


def test_reported_performance():
    assert get_preset("figA-2").reported == ReportedPerformance(176.8, 4.13, 0.201, 0.152)
    assert get_preset("figA-8").reported == ReportedPerformance(140.2, 4.13, 0.764, 0.204)
    assert get_preset("figA-12").reported == ReportedPerformance(123.2, 4.09, 0.297, 0.784)
    assert get_preset("figA-15").reported == ReportedPerformance(121.2, 4.08, 0.432, 0.554)


@pytest.mark.parametrize("name", sorted(INFERRED))
def test_inferred_tables_change_one_parameter(name):
    base, key, value = INFERRED[name]
    preset, reference = get_preset(name), get_preset(base)
    differs = [k for k in PARAMETERS if getattr(preset.params, k) != getattr(reference.params, k)]
    assert differs == [key]
    assert getattr(preset.params, key) == value
    assert key in preset.inferred


def test_unknown_preset_lists_valid_names():
    with pytest.raises(ValueError, match=r"unknown preset 'fig3-9' .*; valid: fig3-7, figA-1"):
        get_preset("fig3-9")


def test_run_variation_is_seeded_heading_jitter():
    preset = get_preset("figA-12")
    poses = preset.initial_poses()
    assert poses.shape == (10, 3)
    np.testing.assert_array_equal(poses, get_preset("figA-12").initial_poses())
    np.testing.assert_array_equal(poses[:, :2], np.full((10, 2), 3.0))
    jitter = poses[:, 2] - preset.nominal_heading
    assert np.all(np.abs(jitter) < 5 * preset.heading_jitter_std)
    assert np.std(jitter) > 0.2 * preset.heading_jitter_std
    # common random numbers across presets; an independent stream for the noise
    np.testing.assert_array_equal(poses, get_preset("fig3-7").initial_poses())
    a = preset.noise_streams().select(range(5)).normal(size=5)
    b = preset.noise_streams().select(range(5)).normal(size=5)
    np.testing.assert_array_equal(a, b)
    still = dataclasses.replace(preset, heading_jitter_std=0.0).initial_poses()
    np.testing.assert_array_equal(still[:, 2], preset.nominal_heading)


def test_preset_validation():
    preset = get_preset("fig3-7")
    with pytest.raises(ValueError, match="`n_runs` must be an integer >= 1, got 0"):
        dataclasses.replace(preset, n_runs=0)
    with pytest.raises(ValueError, match="`t_final` must be > 0"):
        dataclasses.replace(preset, t_final=-1.0)
    with pytest.raises(ValueError, match="inferred names unknown parameters"):
        dataclasses.replace(preset, inferred=("gamma",))
