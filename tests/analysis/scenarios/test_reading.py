"""Reading profiles: the shipped files, TOML round trips, errors naming the field, application."""

import dataclasses
import json

import jsonschema
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from analysis.cli import main
from analysis.cli._results import SCHEMA_PATH
from analysis.scenarios import (
    READINGS,
    ReadingProfile,
    RunOptions,
    load_reading,
    reading_from_toml,
    shipped_reading,
)
from analysis.scenarios._reading import _CHOICES
from analysis.scenarios.avoidance import preset_for as avoidance_preset_for
from analysis.scenarios.formation import preset_for as formation_preset_for
from analysis.scenarios.source_seeking import preset_for as seeking_preset_for

SCHEMA = json.loads(SCHEMA_PATH.read_text())
FIELDS = [f.name for f in dataclasses.fields(ReadingProfile)]


@pytest.mark.parametrize("name", READINGS)
def test_shipped_profiles_round_trip_through_toml(name, tmp_path):
    profile = shipped_reading(name)
    assert profile.name == name
    assert reading_from_toml(profile.to_toml(), "x.toml") == profile
    path = tmp_path / "mine.toml"
    path.write_text(profile.to_toml())
    assert load_reading(str(path)) == profile


def _profiles():
    base = shipped_reading("calibrated")
    choices = {k: st.sampled_from(v) for k, v in _CHOICES.items()}
    safe = st.floats(0.01, 0.5)
    return st.builds(
        lambda name, fraction, tracking, z_safe, extra, **chosen: dataclasses.replace(
            base,
            name=name,
            sensor_fraction=fraction,
            obstacle_tracking=tracking,
            z_obs_safe=z_safe,
            z_obs_range=z_safe + extra,
            **chosen,
        ),
        name=st.text(st.characters(codec="utf-8", exclude_categories=("Cs",)), min_size=1),
        fraction=st.floats(0.0, 1.0),
        tracking=st.booleans(),
        z_safe=safe,
        extra=st.floats(0.01, 3.0),
        **choices,
    )


@settings(max_examples=60, deadline=None)
@given(_profiles())
def test_any_valid_profile_round_trips_through_toml(profile):
    assert reading_from_toml(profile.to_toml(), "x.toml") == profile


def test_printed_and_calibrated_differ_where_the_calibration_chose():
    diff = shipped_reading("calibrated").diff(shipped_reading("printed"))
    assert diff["ratio_costs"] == ("barrier", "printed")
    assert diff["z_obs_safe"] == (0.1, 0.3)
    assert diff["safe_front_speed"] == ("reverse", "forward")
    assert "haf_entry" not in diff and "z_obs_range" not in diff


def test_unknown_field_is_named_with_the_nearest_one():
    text = shipped_reading("printed").to_toml() + "ratio_cost = 'printed'\n"
    with pytest.raises(
        ValueError,
        match=r"bad\.toml: unknown reading field `ratio_cost` "
        r"\(did you mean 'ratio_costs'\?\)",
    ):
        reading_from_toml(text, "bad.toml")


def test_missing_field_is_named():
    text = "\n".join(
        line
        for line in shipped_reading("printed").to_toml().splitlines()
        if not line.startswith("v_col")
    )
    with pytest.raises(ValueError, match=r"bad\.toml: reading fields missing: v_col"):
        reading_from_toml(text, "bad.toml")


@pytest.mark.parametrize(
    ("line", "message"),
    [
        ('z_obs_safe = "0.1"', r"bad\.toml: `reading `z_obs_safe`` must be a real number"),
        ("ratio_costs = 1", r"bad\.toml: reading `ratio_costs` must be a string, one of"),
        ('obstacle_tracking = "yes"', r"bad\.toml: reading `obstacle_tracking` must be true"),
        ('ratio_costs = "cheapest"', r"reading `ratio_costs` must be one of \('positive', "),
        ("sensor_fraction = 1.5", r"`reading `sensor_fraction`` must be in \[0.0, 1.0\]"),
        ("z_obs_safe = 2.0", r"reading `z_obs_safe` must be < z_obs_range"),
        ("v_avoid = -0.1", r"`reading `v_avoid`` must be > 0"),
    ],
)
def test_wrong_type_or_value_is_a_clear_error_naming_the_field(line, message):
    key = line.split(" = ")[0]
    lines = [
        line if text.startswith(key + " ") else text
        for text in shipped_reading("printed").to_toml().splitlines()
    ]
    with pytest.raises((TypeError, ValueError), match=message):
        reading_from_toml("\n".join(lines), "bad.toml")


def test_load_reading_refuses_unknown_names_and_unreadable_files(tmp_path):
    with pytest.raises(ValueError, match=r"unknown reading 'calibratd' \(did you mean"):
        load_reading("calibratd")
    with pytest.raises(ValueError, match=r"--reading .*missing\.toml: cannot read the file"):
        load_reading(str(tmp_path / "missing.toml"))
    (tmp_path / "broken.toml").write_text("name = ")
    with pytest.raises(ValueError, match=r"broken\.toml: invalid TOML"):
        load_reading(str(tmp_path / "broken.toml"))


def test_the_default_is_calibrated():
    assert RunOptions().profile == shipped_reading("calibrated")
    assert RunOptions(reading=shipped_reading("printed")).profile.name == "printed"


def test_a_profile_writes_the_models_parameters_and_nothing_else():
    printed = RunOptions(reading=shipped_reading("printed"))
    formation = formation_preset_for("fig6-1", printed)
    assert formation.followers.z_obs_safe == 0.3
    assert formation.followers.safe_front_speed == "forward"
    assert formation.followers.saturation == "upper" and formation.followers.match == "bearing"
    assert formation.followers.k_obs == 0.6  # the figure's table is untouched
    assert formation.haf.ratio_costs == "printed" and formation.haf.evaluate_at == "centre"
    assert formation.seeking.discrete_filter_sign == "thesis-printed"
    haf = avoidance_preset_for("fig4-13", RunOptions())
    assert haf.haf.ratio_costs == "barrier" and haf.haf.sensor_fraction == 1.0
    assert haf.haf.rho == 0.75 and haf.haf.ratio == 1e4
    apf = avoidance_preset_for("figB-3", printed)
    assert apf.apf.potential == "printed" and apf.apf.evaluate_at == "centre"
    # the point mass is [19]'s problem: no reading of the thesis's ROSbot applies to it
    assert avoidance_preset_for("pointmass-haf", printed).haf.ratio_costs == "positive"
    assert seeking_preset_for("fig3-7", printed).drive is None
    assert seeking_preset_for("fig3-7", RunOptions()).drive is not None


def test_metrics_json_records_the_profile_by_name_and_value(tmp_path):
    out = tmp_path / "out"
    args = ["run", "figB-5", "--runs", "1", "--t-final", "2", "--reading", "printed"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    jsonschema.validate(metrics, SCHEMA)
    assert metrics["reading"]["name"] == "printed"
    assert metrics["reading"]["values"] == shipped_reading("printed").values()
    assert set(metrics["reading"]["values"]) == set(FIELDS) - {"name"}
    assert metrics["parameters"]["haf"]["ratio_costs"] == "printed"


def test_a_bad_reading_file_is_refused_before_any_work(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(shipped_reading("printed").to_toml().replace("z_obs_safe", "z_obs_sfe"))
    out = tmp_path / "out"
    assert main(["run", "fig6-1", "--reading", str(bad), "--out", str(out)]) == 2
    assert "unknown reading field `z_obs_sfe`" in capsys.readouterr().err
    assert not out.exists()


def test_the_schema_lists_every_field_of_the_profile():
    values = SCHEMA["properties"]["reading"]["properties"]["values"]
    assert values["required"] == FIELDS[1:]
    assert list(values["properties"]) == FIELDS[1:]
    for key, allowed in _CHOICES.items():
        assert values["properties"][key]["enum"] == list(allowed)


def test_a_formation_run_records_its_profile_and_the_leaders_switch_split(tmp_path):
    out = tmp_path / "out"
    assert main(["run", "fig6-1", "--t-final", "2", "--out", str(out), "--quiet"]) == 0
    metrics = json.loads((out / "metrics.json").read_text())
    jsonschema.validate(metrics, SCHEMA)
    assert metrics["reading"] == shipped_reading("calibrated").record()
    (record,) = metrics["runs"]
    assert (record["perimeter_switches"], record["cross_switches"]) == (0, 0)  # 2 s: beyond kappa
    assert metrics["parameters"]["followers"]["z_obs_safe"] == 0.1


def test_a_basin_study_runs_its_leaders_under_the_profile_and_stores_it(tmp_path):
    from analysis.studies import StudyConfig, get_basin_model

    printed = shipped_reading("printed")
    config = StudyConfig("fig4-13", region=(5.0, 6.0, 5.0, 6.0), reading=printed)
    assert StudyConfig.from_dict(json.loads(json.dumps(config.to_dict()))) == config
    assert config.to_dict()["reading"] == printed.record()
    model = get_basin_model("fig4-13", reading=printed)
    # the model's named point (the sensor) stays; the profile's other readings apply
    assert get_basin_model("fig4-14", reading=printed).sampling == "random"
    assert model.read is not None and get_basin_model("fig3-7", reading=printed).read is None
    out = tmp_path / "basin"
    args = ["basin", "fig4-13", "--grid", "2", "1", "--t-final", "1", "--reading", "printed"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    stored = json.loads((out / "study.json").read_text())["config"]["reading"]
    assert stored == printed.record()


def test_a_basin_study_is_not_resumed_under_another_profile(tmp_path, capsys):
    out = tmp_path / "basin"
    args = ["basin", "fig4-13", "--grid", "2", "1", "--t-final", "1", "--out", str(out), "--quiet"]
    assert main([*args, "--reading", "printed"]) == 0
    capsys.readouterr()
    assert main([*args, "--resume"]) == 2
    assert "reading" in capsys.readouterr().err
