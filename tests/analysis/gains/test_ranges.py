"""Admissible ranges, leader speed bound and the feasible-region map."""

import math

import matplotlib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.gains import (
    TANH_KAPPA,
    admissible_maxima,
    admissible_range,
    check,
    feasible_region,
    load_parameters,
    max_leader_speed,
)

matplotlib.use("Agg")


def test_k_z_range_of_table_c1_by_hand():
    r = admissible_range(load_parameters("tableC-1"), "k_z")
    # Lower end (C-1.2c/d): 1/(2*2.5) * sqrt(kappa*0.6/k_z) < 1  <=>  k_z > 0.6*kappa/25.
    assert r.lower == pytest.approx(0.6 * TANH_KAPPA / 25, rel=1e-12)
    # Upper end (C-1.2a): (1.0*cos(80 deg) - 0.1) / 5.
    assert r.upper == pytest.approx((math.cos(4 * math.pi / 9) - 0.1) / 5, rel=1e-12)
    assert (r.lower_by, r.upper_by) == ("C-1.2c", "C-1.2a")
    assert str(r).startswith("k_z in (0.00668315, 0.0147296]")


def test_largest_leader_speed_by_hand():
    p = load_parameters("tableC-1")
    g_psi = 2 * 1.35 / (7 * math.pi / 36)
    from_a = 1.0 * math.cos(4 * math.pi / 9) - 0.01 * 5
    from_b = 7.33 * 0.414 - 1.0 * math.sin(4 * math.pi / 9) - 0.6 * g_psi * 0.414
    r = max_leader_speed(p)
    assert r.upper == pytest.approx(min(from_a, from_b), rel=1e-12)
    assert r.upper_by == "C-1.2a"
    assert check(p.replace(v_L=r.upper * (1 - 1e-9)))["C-1.2a"].holds is True
    assert check(p.replace(v_L=r.upper * (1 + 1e-9)))["C-1.2a"].holds is False


def test_maxima_include_k_obs_with_obstacle_parameters():
    maxima = admissible_maxima(load_parameters("tableC-4"))
    assert set(maxima) == {"k_z", "k_psi", "k_obs"}
    assert maxima["k_obs"].upper == pytest.approx(7.33 / (2 * 0.75 / (0.5 * math.pi)), rel=1e-12)
    assert maxima["k_obs"].lower is None


def test_degenerate_and_empty_ranges_are_explicit():
    degenerate = admissible_range(load_parameters("table5-1"), "k_z")
    assert degenerate.empty and "C-1.2a" in degenerate.degenerate
    empty = admissible_range(load_parameters("tableC-1"), "k_z", reading="conservative")
    assert empty.empty and empty.degenerate is None  # needs k_z > 0.024 and <= 0.0147
    with pytest.raises(ValueError, match=r"no applicable condition involves 'k_obs'"):
        admissible_range(load_parameters("tableC-1"), "k_obs")


def test_feasible_region_agrees_with_check_and_plots():
    p = load_parameters("tableC-1")
    k_z = np.geomspace(1e-3, 0.05, 7)
    v_l = np.linspace(0.0, 0.2, 5)
    region = feasible_region(p, "k_z", k_z, "v_L", v_l)
    assert region.feasible.shape == (5, 7) and region.margin.shape == (5, 7, 7)
    for iy, ix in [(0, 0), (1, 3), (2, 4), (4, 6)]:
        report = check(p.replace(k_z=k_z[ix], v_L=v_l[iy]))
        assert region.feasible[iy, ix] == report.all_hold
    ax = region.plot()
    assert ax.get_xscale() == "log" and ax.get_xlabel() == "k_z"
    with pytest.raises(ValueError, match="unknown parameter 'kz'"):
        feasible_region(p, "kz", k_z, "v_L", v_l)


@pytest.mark.parametrize("start", [1e-10, 1e-3, 0.02, 0.5, 1e4, 1e8])
def test_the_k_z_range_does_not_depend_on_the_value_it_starts_from(start):
    """Regression: k_z=1e-10 or 1e8 gave "none", k_z=1e4 gave (0, 0.0147]; the search grid
    was centred on the current value. The ends by hand are those of the test above."""
    r = admissible_range(load_parameters("tableC-1").replace(k_z=start), "k_z")
    assert r.lower == pytest.approx(0.6 * TANH_KAPPA / 25, rel=1e-12)
    assert r.upper == pytest.approx((math.cos(4 * math.pi / 9) - 0.1) / 5, rel=1e-12)


@settings(max_examples=15, deadline=None)
@given(
    name=st.sampled_from(["k_z", "k_psi", "v_L"]),
    exponent=st.floats(-11.0, 11.0, allow_nan=False),
)
def test_no_range_depends_on_the_value_it_starts_from(name, exponent):
    """Any starting value in the search's span gives the same range as the table's own."""
    params = load_parameters("tableC-1")
    reference = admissible_range(params, name)
    moved = admissible_range(params.replace(**{name: 10.0**exponent}), name)
    assert str(moved) == str(reference)


@pytest.mark.parametrize(
    "assignment", ["v_F=1e308", "k_z=1e308", "beta_z=1e308", "k_z=1e-308", "delta_z=1e308"]
)
def test_extreme_values_give_a_report_not_a_traceback_or_warning(assignment):
    """Regression: ``PYTHONWARNINGS=error ... --set v_F=1e308`` raised an overflow; the
    range search's root finding failed on margins that round to 0 or overflow."""
    import warnings

    params = load_parameters("tableC-1").with_overrides([assignment])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        report = check(params)
        ranges = admissible_maxima(params)
    assert report.results and all(r.parameter for r in ranges.values())
