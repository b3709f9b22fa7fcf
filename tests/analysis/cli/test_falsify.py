"""``hybridkit falsify``: bad input exits 2 before any work, a run's dataset and its
certificates, and a resumed run."""

import json
import os

import numpy as np
import pandas as pd
import pytest

from analysis.cli import main
from analysis.robustness._study import FalsifyConfig, replay_member

QUICK = ["--starts", "1", "--horizon", "1", "--budget", "1", "--quiet"]


@pytest.mark.parametrize(
    ("argv", "needles"),
    [
        (["pointmass", "--bound", "-0.1"], ["--bound", "'-0.1'"]),
        (["pointmass", "--bound", "nan"], ["--bound", "'nan'"]),
        (["pointmass"], ["--bound"]),
        (["pointmass", "--bound", "0.1", "--channel", "sound"], ["--channel", "'sound'"]),
        (["pointmass", "--bound", "0.1", "--requirement", "fast"], ["--requirement", "'fast'"]),
        (["pointmass", "--bound", "0.1", "--budget", "0"], ["--budget", "'0'"]),
        (["pointmass", "--bound", "0.1", "--starts", "0"], ["--starts", "'0'"]),
        (["pointmass", "--bound", "0.1", "--starts", "2x0"], ["--starts", "'2x0'"]),
        (["pointmass", "--bound", "0.1", "--horizon", "0"], ["--horizon", "'0'"]),
        (["pointmass", "--bound", "0.1", "--seed", "-2"], ["--seed", "'-2'"]),
        (["pointmass", "--bound", "0", "--margin"], ["--bound must be > 0 with --margin"]),
        (
            ["pointmass", "--bound", "0.1", "--channel", "signal"],
            ["--channel signal", "position"],
        ),
        (
            ["leaders", "--bound", "0.1", "--channel", "position"],
            ["--channel position", "signal, distance"],
        ),
        (["fig9-9", "--bound", "0.1"], ["'fig9-9'"]),
    ],
)
def test_bad_input_exits_2_before_any_work(argv, needles, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    import analysis.robustness._study as study

    monkeypatch.setattr(study, "run_chunk", lambda *a: pytest.fail("work started"))
    assert main(["falsify", *argv]) == 2
    err = capsys.readouterr().err
    for needle in needles:
        assert needle in err
    assert os.listdir(tmp_path) == []


def test_a_run_stores_each_start_and_its_certificate_replays(tmp_path, capsys):
    out = tmp_path / "pm"
    argv = ["falsify", "pointmass-apf", "--bound", "0.02", *QUICK, "--out", str(out)]
    assert main(argv) == 0
    table = pd.read_parquet(out / "members")
    assert len(table) == 1 and table["model"].tolist() == ["pointmass-apf"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["models"]["pointmass-apf"]["starts"] == 1
    for name in ("map.png", "worst-pointmass-apf.png"):
        assert (out / name).stat().st_size > 10_000
    stored = json.loads((out / "study.json").read_text())["config"]
    config = FalsifyConfig.from_dict(stored)
    member = table.iloc[0]
    robustness, _, _ = replay_member(config, member)
    assert robustness == pytest.approx(member["robustness"], abs=1e-9)
    noise = np.asarray(member["noise"])
    assert np.all(np.abs(noise) <= 0.02)
    # the same study again without --resume is refused; with it, nothing is redone
    assert main(argv) == 2
    assert "--resume" in capsys.readouterr().err
    assert main([*argv, "--resume"]) == 0


@pytest.mark.parametrize(("channel", "period"), [("signal", 0.025), ("distance", 0.1)])
def test_a_leader_is_searched_on_its_channel_at_its_rate(channel, period, tmp_path):
    out = tmp_path / channel
    argv = ["falsify", "fig4-12", "--bound", "0.05", "--channel", channel, "--starts", "1",
            "--horizon", "1", "--budget", "8", "--quiet", "--out", str(out)]  # fmt: skip
    assert main(argv) == 0
    member = pd.read_parquet(out / "members").iloc[0]
    assert member["noise_period"] == pytest.approx(period)
    assert np.all(np.abs(member["noise"]) <= 0.05)
    assert member["evaluations"] == 8
    config = FalsifyConfig.from_dict(json.loads((out / "study.json").read_text())["config"])
    robustness, _, _ = replay_member(config, member)
    assert robustness == pytest.approx(member["robustness"], abs=1e-9)


def test_a_stored_configuration_with_unknown_fields_is_refused():
    with pytest.raises(ValueError, match=r"unknown fields \['sweep'\]"):
        FalsifyConfig.from_dict({"models": ["pointmass"], "bound": 0.1, "sweep": []})
    with pytest.raises(ValueError, match="--bound must be >= 0, got -1"):
        FalsifyConfig.from_dict({"models": ["pointmass"], "bound": -1})


def _resolved_backend(argv, monkeypatch, numba_installed):
    import sys

    from analysis.cli import build_parser
    from analysis.cli.falsify import _config

    if not numba_installed:
        monkeypatch.setitem(sys.modules, "numba", None)  # import numba fails
    else:
        monkeypatch.setitem(sys.modules, "numba", object())
    return _config(build_parser().parse_args(["falsify", *argv, "--bound", "0.1"])).backend


def test_auto_is_the_compiled_law_where_installed_and_numpy_elsewhere(monkeypatch):
    # the study records the backend that ran, never "auto", so a resume is unambiguous
    assert _resolved_backend(["fig4-13"], monkeypatch, True) == "numba"
    assert _resolved_backend(["fig4-13"], monkeypatch, False) == "numpy"
    assert _resolved_backend(["pointmass"], monkeypatch, True) == "numpy"  # NumPy's flows only
    with pytest.raises(ValueError, match=r"hybridkit\[numba\]"):
        _resolved_backend(["fig4-13", "--backend", "numba"], monkeypatch, False)
    with pytest.raises(ValueError, match="--backend numba: pointmass-apf, pointmass-haf run on"):
        _resolved_backend(["pointmass", "--backend", "numba"], monkeypatch, True)
