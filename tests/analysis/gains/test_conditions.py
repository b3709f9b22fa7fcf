"""Conditions of Appendix C: hand arithmetic, gradients, degenerate and invalid inputs."""

import json
import math

import numpy as np
import pytest

from analysis.gains import (
    CONDITION_IDS,
    PARAMETER_NAMES,
    TANH_KAPPA,
    check,
    conditions,
    load_parameters,
)
from analysis.gains._numeric import parameter_vector

PI = math.pi


def test_tanh_kappa_is_the_fixed_point_of_the_tanh_inequality():
    assert pytest.approx(math.exp(-(TANH_KAPPA + 1)), abs=1e-15) == TANH_KAPPA
    assert pytest.approx(0.2785, abs=1e-4) == TANH_KAPPA
    x = np.linspace(-50, 50, 20001)
    assert np.max(np.abs(x) - x * np.tanh(x)) <= TANH_KAPPA + 1e-12


def test_table_c1_by_hand_derived_reading():
    report = check(load_parameters("tableC-1"))
    # Table C-1: psi_d = pi/4, psi_range = 7pi/36 -> [pi/18, 4pi/9]; z in [0.414, 2.414].
    psi_min, psi_max, z_min, z_max, z_d = PI / 18, 4 * PI / 9, 0.414, 1.414 + 1.0, 1.414
    xi_z = math.cos(4 * PI / 9)  # cos(80 deg) < cos(10 deg)
    g_z = 2 * 2.5 / 1.0
    xi_psi = math.sin(4 * PI / 9)  # max |sin| on [10, 80] deg
    g_psi = 2 * 1.35 / (7 * PI / 36)
    expected = {
        "C-1.1": (xi_z, 0.0),
        "C-1.2a": (0.01, (1.0 * xi_z - 0.1) / g_z),
        "C-1.2b": (0.6, (7.33 * 0.414 - 0.1 - 1.0 * xi_psi) / (g_psi * 0.414)),
        "C-1.2c": (z_min, z_d - 1.0**2 / (2 * 2.5) * math.sqrt(TANH_KAPPA * 0.6 / 0.01)),
        "C-1.2d": (z_max, z_d + 1.0**2 / (2 * 2.5) * math.sqrt(TANH_KAPPA * 0.6 / 0.01)),
        "C-1.2e": (
            psi_min,
            PI / 4 - (7 * PI / 36) ** 2 / (2 * 1.35) * math.sqrt(TANH_KAPPA * 0.1 / 0.6),
        ),
        "C-1.2f": (
            psi_max,
            PI / 4 + (7 * PI / 36) ** 2 / (2 * 1.35) * math.sqrt(TANH_KAPPA * 0.1 / 0.6),
        ),
    }
    for cid, (lhs, rhs) in expected.items():
        result = report[cid]
        assert result.lhs == pytest.approx(lhs, abs=1e-12), cid
        assert result.rhs == pytest.approx(rhs, abs=1e-12), cid
        sign = -1 if result.relation == ">" else 1
        assert result.margin == pytest.approx(sign * (rhs - lhs), abs=1e-12), cid
        assert result.holds is True, cid
    assert report["C-1.1"].quantities == pytest.approx(
        {"xi_z": xi_z, "G_z": g_z, "xi_psi": xi_psi, "G_psi": g_psi}, abs=1e-12
    )
    assert report["C-2.1"].holds is None and not report["C-2.1"].applicable


def test_table_c4_literal_reading_and_obstacle_condition_by_hand():
    report = check(load_parameters("tableC-4"), reading="literal")
    # Snake: psi in [-7pi/36, 7pi/36], z in [0.75, 1.75].
    g_psi = 2 * 1.35 / (7 * PI / 36)
    xi_psi_printed = min(math.sin(-7 * PI / 36), math.sin(7 * PI / 36))  # negative!
    assert report["C-1.2b"].rhs == pytest.approx(
        (7.33 * 0.75 - 0.1 - 1.0 * xi_psi_printed) / (g_psi * 0.75), abs=1e-12
    )
    # sqrt(k_z delta_z / k_z) = sqrt(0.6): independent of k_z.
    assert report["C-1.2c"].rhs == pytest.approx(
        1.25 - 0.5**2 / (2 * 2.5) * math.sqrt(0.6), abs=1e-12
    )
    assert "k_z" not in report["C-1.2c"].gradient
    assert "k_z" in check(load_parameters("tableC-4"))["C-1.2c"].gradient
    g_obs = 2 * 0.75 / (0.5 * PI)
    assert report["C-2.1"].rhs == pytest.approx(7.33 / g_obs, abs=1e-12)
    assert report["C-2.1"].quantities["G_obs"] == pytest.approx(g_obs, abs=1e-12)
    assert report["C-2.1"].lhs == 0.2


@pytest.mark.parametrize("reading", ["derived", "conservative", "literal"])
@pytest.mark.parametrize("preset", ["tableC-1", "tableC-4"])
def test_symbolic_gradients_match_finite_differences(preset, reading):
    # Symmetric ranges tie the max/min in G_z, G_psi, xi_z, where the margins have
    # only one-sided derivatives; move the bounds off the tie.
    base = load_parameters(preset)
    params = base.replace(z_min=base.z_min + 0.05, psi_min=base.psi_min + 0.05)
    function = conditions(reading).function
    p0 = parameter_vector(params)
    jacobian = function(p0)[3].full()
    numeric = np.empty_like(jacobian)
    for k in range(len(PARAMETER_NAMES)):
        h = 1e-6 * max(1.0, abs(p0[k]))
        up, down = p0.copy(), p0.copy()
        up[k] += h
        down[k] -= h
        numeric[:, k] = (function(up)[2].full() - function(down)[2].full()).ravel() / (2 * h)
    np.testing.assert_allclose(jacobian, numeric, rtol=1e-6, atol=1e-7)
    report = check(params, reading=reading)
    for i, cid in enumerate(CONDITION_IDS):
        for name, value in report[cid].gradient.items():
            assert value == pytest.approx(jacobian[i, PARAMETER_NAMES.index(name)], abs=1e-12)


def test_failing_condition_gets_fixes_that_work():
    params = load_parameters("tableC-1")
    report = check(params, reading="conservative")
    assert report.failing == ("C-1.2c", "C-1.2d")
    fixes = {f.parameter: f for f in report["C-1.2d"].fixes}
    # sqrt(delta_z / k_z) / (2 beta_z) * 1^2 < 1  <=>  k_z > delta_z / (2 beta_z)^2 = 0.6 / 25.
    assert fixes["k_z"].required == pytest.approx(0.6 / 25, rel=1e-12)
    assert fixes["k_z"].relation == ">"
    assert "raise k_z from 0.01 to > 0.024" in str(fixes["k_z"])
    for fix in fixes.values():
        nudged = fix.required * (1.001 if fix.relation.startswith(">") else 0.999)
        fixed = check(params.replace(**{fix.parameter: nudged}), reading="conservative")
        assert fixed["C-1.2d"].holds is True, fix


@pytest.mark.parametrize("preset", ["table5-1", "tableC-3"])
def test_bearing_range_reaching_pi_over_2_is_flagged_not_nan(preset):
    report = check(load_parameters(preset))
    assert report["C-1.1"].holds is False  # psi_max = pi/2: cos bound is 0
    assert report["C-1.2a"].holds is None
    assert "reaches +-pi/2" in report["C-1.2a"].degenerate
    assert report.degenerate == ("C-1.2a",)
    text = json.dumps(report.to_dict(), allow_nan=False)  # raises on NaN/inf
    assert json.loads(text)["C-1.2a"]["holds"] is None


def test_bearing_range_beyond_pi_over_2_is_degenerate():
    params = load_parameters("tableC-2").replace(psi_range=0.6 * PI)
    report = check(params)
    assert report["C-1.1"].lhs == pytest.approx(math.cos(0.6 * PI), abs=1e-12)
    assert report["C-1.2a"].holds is None
    # max |sin psi| over a range containing pi/2 is 1, not an endpoint value.
    assert report["C-1.1"].quantities["xi_psi"] == 1.0


def test_unknown_reading_is_rejected():
    with pytest.raises(ValueError, match="reading must be one of derived, conservative"):
        conditions("typo")
