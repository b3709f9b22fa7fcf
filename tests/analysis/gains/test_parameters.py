"""GainParameters: validation, TOML files, overrides, leader speed derivation."""

import math

import pytest

from analysis.gains import GainParameters, LeaderLimits, list_presets, load_parameters, parse_value

FILE = """
title = "user file"
z_d = 1.0
z_min = 0.5
z_max = 2.0
psi_d = "-0.1pi"
psi_min = "-0.3pi"
psi_max = 0.2
beta_z = 2.0
beta_psi = 1.0
k_z = 0.02
k_psi = 0.5
delta_z = 0.3
delta_psi = 0.1
v_F = 0.8
omega_F = 5.0
v_L = 0.15
"""


def test_presets_are_the_thesis_tables():
    assert list_presets() == ("table5-1", "tableC-1", "tableC-2", "tableC-3", "tableC-4")
    c2 = load_parameters("tableC-2")
    assert (c2.z_min, c2.z_max) == (1.25 - 0.5, 1.25 + 0.5)
    assert c2.psi_max == pytest.approx(7 / 36 * math.pi, abs=1e-15)
    assert not c2.has_obstacle
    c4 = load_parameters("tableC-4")
    assert (c4.k_obs, c4.beta_obs, c4.psi_obs_d) == (0.2, 0.75, 0.5 * math.pi)
    assert load_parameters("table5-1") == load_parameters("tableC-3")  # same numbers


def test_user_file_with_explicit_bounds(tmp_path):
    path = tmp_path / "mine.toml"
    path.write_text(FILE)
    p = load_parameters(path)
    assert p.psi_d == -0.1 * math.pi and p.psi_min == -0.3 * math.pi and p.psi_max == 0.2
    assert p.v_L == 0.15 and p.v_L_source == "given"
    assert p.name == str(path)


def test_leader_speed_is_derived_from_its_controller_and_saturation():
    assert LeaderLimits(V_c=0.1, b=0.0).speed_bound == 0.1
    assert LeaderLimits(V_c=-0.2, b=0.0).speed_bound == 0.2
    assert LeaderLimits(V_c=0.1, b=0.5).speed_bound == 1.0  # xi unbounded: saturation
    assert LeaderLimits(V_c=0.1, b=0.5, xi_max=0.4).speed_bound == pytest.approx(0.3)
    assert LeaderLimits(V_c=0.1, b=5.0, xi_max=0.4, v_max=1.0).speed_bound == 1.0
    p = load_parameters("tableC-1")
    assert p.v_L == 0.1 and "Eq. 3-1.4b" in p.v_L_source


def test_overrides_convert_types_and_apply_in_order():
    p = load_parameters("tableC-1")
    q = p.with_overrides(["k_z = 0.02", "z_d=1.5", "z_range=0.5", "psi_range=0.1pi"])
    assert q.k_z == 0.02
    assert (q.z_min, q.z_max) == (1.0, 2.0)  # range about the new z_d
    assert q.psi_max == pytest.approx(0.25 * math.pi + 0.1 * math.pi, abs=1e-15)
    assert p.with_overrides(["z_d=1.5"]).z_max == p.z_max  # bounds are sensor limits
    faster = p.with_overrides(["leader.b=0.5", "leader.xi_max=0.2"])
    assert faster.v_L == pytest.approx(0.2) and faster.leader.b == 0.5
    assert p.with_overrides(["leader.b=0.5", "v_L=0.3"]).v_L == 0.3
    assert p.with_overrides(["v_F=0.8", "omega_F=6", "v_L=0.05"]).omega_F == 6.0
    assert p.k_z == 0.01  # immutable: overrides made copies


@pytest.mark.parametrize(
    ("assignment", "message"),
    [
        ("kz=1", r"unknown parameter 'kz'; allowed: z_d, .*k_z"),
        ("k_z", r"--set expects KEY=VALUE, got 'k_z'"),
        ("k_z=abc", r"k_z must be a number or a multiple of pi .* got 'abc'"),
        ("k_z=-1", r"k_z must be > 0, got -1.0"),
        ("delta_psi=0", r"delta_psi must be > 0, got 0.0"),
        ("z_min=1.414", r"need z_min < z_d < z_max, got z_min=1.414"),
        ("z_min=2", r"need z_min < z_d < z_max"),
        ("psi_d=2", r"need -pi <= psi_min < psi_d < psi_max <= pi"),
        ("psi_range=pi", r"need -pi <= psi_min"),
        ("v_L=-0.1", r"v_L must be >= 0, got -0.1"),
        ("v_F=inf", r"`v_F` must be finite, got inf"),
        ("z_range=0", r"z_range must be > 0, got 0.0"),
        ("k_obs=0.5", r"go together; missing \['beta_obs', 'psi_obs_d'\]"),
        ("leader.v_max=0", r"leader.v_max must be > 0"),
    ],
)
def test_bad_overrides_name_the_key(assignment, message):
    with pytest.raises(ValueError, match=message):
        load_parameters("tableC-1").with_overrides([assignment])


def test_bad_files_and_sources(tmp_path):
    with pytest.raises(ValueError, match=r"'nope' is neither a preset \(table5-1, .*\) nor a file"):
        load_parameters("nope")
    bad = tmp_path / "bad.toml"
    bad.write_text(FILE.replace("z_min = 0.5", "z_range = 0.5"))
    with pytest.raises(ValueError, match="give z_range or z_min/z_max, not both"):
        load_parameters(bad)
    bad.write_text(FILE.replace("v_L = 0.15", ""))
    with pytest.raises(ValueError, match=r"give v_L or a \[leader\] table"):
        load_parameters(bad)
    bad.write_text(FILE.replace("k_z = 0.02", "k_zz = 0.02"))
    with pytest.raises(ValueError, match="unknown key 'k_zz'"):
        load_parameters(bad)
    bad.write_text(FILE.replace("k_z = 0.02", ""))
    with pytest.raises(ValueError, match="missing k_z"):
        load_parameters(bad)
    bad.write_text("k_z = = 1")
    with pytest.raises(ValueError, match="invalid TOML"):
        load_parameters(bad)
    with pytest.raises(ValueError, match="k_z must be a number, got True of type bool"):
        GainParameters.from_mapping({**load_parameters("tableC-1").values(), "k_z": True})


def test_parse_value_pi_forms():
    assert parse_value("a", "0.25pi") == 0.25 * math.pi
    assert parse_value("a", "7/36 pi") == 7 / 36 * math.pi
    assert parse_value("a", "-0.5*pi") == -0.5 * math.pi
    assert parse_value("a", "pi") == math.pi
    assert parse_value("a", "1e-3") == 1e-3
    assert parse_value("a", 2) == 2.0


def test_a_key_set_twice_is_refused_naming_both_values():
    """Regression: ``--set k_z=0.02 --set k_z=0.5`` kept the last without notice."""
    with pytest.raises(ValueError, match=r"--set k_z is given twice \(0.02, then 0.5\)"):
        load_parameters("tableC-1").with_overrides(["k_z=0.02", "k_z = 0.5"])
