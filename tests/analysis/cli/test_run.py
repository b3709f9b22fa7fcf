"""`hybridkit run`, `list`, `--version`: the metrics.json contract and schema, order, Ctrl-C."""

import json
import re
import sys
from importlib.metadata import PackageNotFoundError, version

import jsonschema
import pytest

import analysis
from analysis.cli import main
from analysis.cli._results import SCHEMA_PATH
from analysis.formation import ffmpeg_path
from analysis.scenarios import SCENARIOS, natural_key

SCHEMA = json.loads(SCHEMA_PATH.read_text())


def _run(out, *args):
    assert main(["run", *args, "--out", str(out)]) == 0
    return json.loads((out / "metrics.json").read_text())


def test_metrics_json_contract(tmp_path, capsys):
    out = tmp_path / "out"
    metrics = _run(out, "fig3-7", "--runs", "2", "--t-final", "20")
    assert {"preset", "parameters", "runs", "summary", "thesis"} <= set(metrics)
    assert metrics["schema_version"] == 1
    assert metrics["preset"] == "fig3-7"
    assert metrics["parameters"]["omega"] == 0.5 and metrics["parameters"]["n_runs"] == 2
    assert len(metrics["runs"]) == 2
    for record in metrics["runs"]:
        assert {"seed", "outcome", "time_to_source", "path_length", "convergence"} <= set(record)
        assert record["outcome"] in {"reached", "crashed", "stuck", "timeout"}
    assert metrics["thesis"]["time_to_source"] == 176.8
    assert metrics["figures"] == ["fig3-7.png"]
    import numpy
    import scipy

    assert metrics["provenance"]["hybridkit"] == analysis.__version__
    assert metrics["provenance"]["numpy"] == numpy.__version__
    assert metrics["provenance"]["scipy"] == scipy.__version__
    manifest = json.loads((out / "manifest.json").read_text())
    assert set(manifest["files"]) == {"metrics.json", "fig3-7.png"}
    assert sorted(p.name for p in out.iterdir()) == ["fig3-7.png", "manifest.json", "metrics.json"]
    printed = capsys.readouterr().out
    assert "thesis" in printed and "176.800" in printed


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_every_scenario_writes_metrics_valid_against_the_schema(tmp_path, name):
    # the ball and the point mass take no --runs (one exact or noise-free run)
    args = [] if name == "bouncing-ball" else ["--runs", "2", "--t-final", "1"]
    if name.startswith("pointmass-"):
        args = ["--t-final", "1"]
    metrics = _run(tmp_path / name, name, *args)
    jsonschema.validate(
        metrics, SCHEMA, format_checker=jsonschema.Draft202012Validator.FORMAT_CHECKER
    )
    for figure in metrics["figures"]:
        assert (tmp_path / name / figure).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_schema_is_a_valid_draft_2020_12_schema_that_rejects_a_broken_file():
    jsonschema.Draft202012Validator.check_schema(SCHEMA)
    broken = {"preset": "fig3-7", "runs": []}
    assert not jsonschema.Draft202012Validator(SCHEMA).is_valid(broken)


def test_same_seed_same_numbers_and_another_seed_other_numbers(tmp_path):
    args = ("figA-13", "--runs", "3", "--t-final", "10")
    a = _run(tmp_path / "a", *args, "--seed", "7")
    b = _run(tmp_path / "b", *args, "--seed", "7")
    c = _run(tmp_path / "c", *args, "--seed", "8")
    assert a["runs"] == b["runs"]
    assert a["runs"][0]["initial_pose"] != c["runs"][0]["initial_pose"]


def test_list_keeps_the_thesis_order(capsys):
    assert main(["list"]) == 0
    names = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert names == sorted(SCENARIOS, key=natural_key)
    assert names.index("figA-2") < names.index("figA-10") < names.index("figA-11")
    assert names.index("fig3-8") < names.index("figA-1")
    assert names.index("fig3-8") < names.index("fig4-12") < names.index("fig4-15")
    assert names.index("fig4-15") < names.index("figA-1") < names.index("figB-1")
    assert names.index("figA-15") < names.index("figC-1") < names.index("figC-8")
    assert len(names) == len(SCENARIOS)


def test_version_is_the_installed_metadata_or_the_checkouts(capsys):
    assert main(["--version"]) == 0
    printed = capsys.readouterr().out.strip()
    try:
        expected = version("hybridkit")
    except PackageNotFoundError:
        pyproject = (SCHEMA_PATH.parents[2] / "pyproject.toml").read_text()
        expected = re.search(r'^version = "(.+)"', pyproject, re.MULTILINE)[1] + "+checkout"
    assert printed == f"hybridkit {expected}" == f"hybridkit {analysis.__version__}"


def test_version_falls_back_to_unknown_without_metadata_or_checkout(tmp_path):
    from hybrid._version import distribution_version

    assert distribution_version("no-such-distribution", tmp_path / "pyproject.toml") == "0+unknown"
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\nversion = "2.3"\n')
    assert (
        distribution_version("no-such-distribution", tmp_path / "pyproject.toml") == "2.3+checkout"
    )


def test_ctrl_c_prints_one_line_exits_130_and_writes_nothing(tmp_path, capsys, monkeypatch):
    from analysis.scenarios import source_seeking

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(source_seeking, "run_preset", interrupted)
    out = tmp_path / "out"
    assert main(["run", "fig3-7", "--runs", "2", "--t-final", "1", "--out", str(out)]) == 130
    err = capsys.readouterr().err
    assert err == "hybridkit run: interrupted\n"
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == [".out.lock"]


def test_the_default_job_runs_from_a_fresh_folder(tmp_path, monkeypatch, capsys):
    # `hybridkit run` with no scenario is Fig. 6-1: its table, its figure, its metrics
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--t-final", "2", "--quiet"]) == 0
    folder = tmp_path / "hybridkit-out" / "fig6-1"
    assert (folder / "fig6-1.png").is_file()
    metrics = json.loads((folder / "metrics.json").read_text())
    assert metrics["preset"] == "fig6-1" and metrics["parameters"]["t_final"] == 2.0
    out = capsys.readouterr().out
    for needle in ("time to source", "ISE", "min clearance", "min inter-robot distance"):
        assert needle in out
    assert "collisions: none" in out
    assert "gain conditions (Appendix C): FAIL C-1.1" in out  # Table 5-1's bearing range


def test_a_formation_run_records_per_follower_metrics_and_the_gain_verdict(tmp_path):
    metrics = _run(tmp_path / "c2", "figC-2", "--t-final", "2", "--seed", "4")
    (record,) = metrics["runs"]
    assert record["seed"] == 4 and record["outcome"] == "timeout"
    assert record["robot_outcomes"] == ["timeout"] * 3 and record["collisions"] == []
    assert [f["follower"] for f in record["followers"]] == [1, 2]
    for follower in record["followers"]:
        assert {
            "ise",
            "min_obstacle_clearance",
            "leader_lost_events",
            "leader_mistaken_events",
            "region_time",
        } <= set(follower)
        assert follower["min_obstacle_clearance"] is None  # no obstacle in Fig. C-2
    gains = metrics["summary"]["gain_conditions"]
    assert gains["all_hold"] is True and gains["failing"] == []
    assert set(gains["conditions"]) >= {"C-1.1", "C-1.2a", "C-2.1"}


def test_animate_writes_a_gif_of_the_run_beside_the_figure(tmp_path):
    metrics = _run(tmp_path / "a", "fig6-1", "--t-final", "3", "--animate", "--quiet")
    assert metrics["figures"] == ["fig6-1.png", "fig6-1.gif"]
    assert (tmp_path / "a" / "fig6-1.gif").read_bytes()[:6] == b"GIF89a"
    jsonschema.validate(metrics, SCHEMA)


@pytest.mark.skipif(ffmpeg_path() is None, reason="no ffmpeg (the 'video' extra)")
def test_animate_mp4_writes_a_video_of_the_run(tmp_path):
    """``--animate mp4``: an ISO media file with one frame per simulated second (0..3 s)."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")  # its reader counts the frames
    metrics = _run(tmp_path / "a", "fig6-1", "--t-final", "3", "--animate", "mp4", "--quiet")
    assert metrics["figures"] == ["fig6-1.png", "fig6-1.mp4"]
    video = tmp_path / "a" / "fig6-1.mp4"
    assert video.read_bytes()[4:8] == b"ftyp"
    frames = imageio_ffmpeg.read_frames(str(video))
    meta = next(frames)
    assert meta["size"] == (560, 560) and sum(1 for _ in frames) == 4


def test_plant_kinematic_runs_eq_3_1_2_and_says_so(tmp_path):
    """--plant kinematic removes the presets' drive: the record names the plant, and the
    runs differ from the drive's."""
    drive = _run(tmp_path / "drive", "fig3-7", "--runs", "1", "--t-final", "5")
    kinematic = _run(
        tmp_path / "kin", "fig3-7", "--runs", "1", "--t-final", "5", "--plant", "kinematic"
    )
    assert "drive" in drive["parameters"]["plant"].lower()
    assert "kinematic" in kinematic["parameters"]["plant"].lower()
    assert drive["runs"][0]["final_distance"] != kinematic["runs"][0]["final_distance"]


def test_continuous_model_runs_the_presets_drive_unless_plant_kinematic(tmp_path):
    """--model continuous integrates the preset's drive (regularised, and recorded so);
    --plant kinematic makes it Eq. 3-1.2, and the runs differ."""
    args = ("fig3-7", "--runs", "1", "--t-final", "5", "--model", "continuous")
    drive = _run(tmp_path / "drive", *args)
    kinematic = _run(tmp_path / "kin", *args, "--plant", "kinematic")
    assert drive["parameters"]["model"] == "continuous"
    assert drive["parameters"]["plant"].endswith("in continuous time, lag floored at 0.001 s")
    assert kinematic["parameters"]["plant"] == "kinematic unicycle (Eq. 3-1.2)"
    assert drive["runs"][0]["final_distance"] != kinematic["runs"][0]["final_distance"]


def test_metrics_json_says_which_backend_ran(tmp_path, monkeypatch):
    numba = pytest.importorskip("numba", reason="the compiled backend is the optional extra")
    assert numba is not None
    auto = _run(tmp_path / "auto", "fig3-8", "--runs", "2", "--t-final", "1")
    numpy_run = _run(tmp_path / "numpy", "fig3-8", "--runs", "2", "--t-final", "1",
                     "--backend", "numpy")  # fmt: skip
    assert auto["parameters"]["backend"] == "numba"
    assert numpy_run["parameters"]["backend"] == "numpy"
    # one second of the loop: the two agree far below the printed digits
    for a, b in zip(auto["runs"], numpy_run["runs"], strict=True):
        assert a["final_distance"] == pytest.approx(b["final_distance"], abs=1e-12)
    ball = _run(tmp_path / "ball", "bouncing-ball")
    assert ball["parameters"]["backend"] == "numpy"  # no compiled loop: auto runs NumPy


def test_without_numba_auto_runs_numpy_and_numba_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    metrics = _run(tmp_path / "auto", "fig3-8", "--runs", "1", "--t-final", "1")
    assert metrics["parameters"]["backend"] == "numpy"
    out = tmp_path / "numba"
    assert main(["run", "fig3-8", "--backend", "numba", "--out", str(out)]) == 2
    assert 'pip install "hybridkit[numba]"' in capsys.readouterr().err
    assert not out.exists()
    assert main(["run", "fig6-1", "--backend", "numba", "--out", str(out)]) == 2
    assert "fig6-1 has no 'numba' backend; it has numpy" in capsys.readouterr().err
