"""Studies that would give a traceback or a silently wrong table are refused before any
work: starts inside the obstacle or where the field overflows, headings of a point mass,
repeats of a noise-free run."""

import pytest

from analysis.cli import main
from analysis.studies import StudyConfig, check_study

from .toy import MODELS


@pytest.mark.parametrize(
    ("fields", "message"),
    [
        (
            {"region": (1e300, 1e300, 1e300, 1e300), "grid": (1, 1)},
            r"the start \(1e\+300, 1e\+300\) is too far from the source",
        ),
        (
            {"region": (3.0, 3.0, 3.0, 3.0), "grid": (1, 1)},
            r"the start \(3, 3\) is inside pointmass-apf's obstacle \(centre \(3.0, 3.0\), "
            r"radius 0.5\)",
        ),
        (
            {"region": (2.0, 4.0, 2.0, 4.0), "grid": (3, 3)},
            r"the start \(3, 3\) is inside",  # the grid's centre point
        ),
        ({"headings": 2}, "has no heading .* headings must be 1"),
        ({"repeats": 3}, "draws no noise at noise 0, so repeats=3 would count identical runs"),
    ],
)
def test_the_reported_point_mass_studies_are_refused_naming_the_cause(fields, message):
    config = StudyConfig("pointmass-apf", **{"region": (5.0, 7.0, 5.0, 7.0), **fields})
    with pytest.raises(ValueError, match=message):
        check_study(config)


def test_a_start_on_the_obstacles_edge_or_outside_is_taken():
    """The boundary is where the clearance is 0 (crashed), a defined outcome."""
    check_study(StudyConfig("pointmass-apf", region=(3.5, 3.5, 3.0, 3.0), grid=(1, 1)))


def test_repeats_are_taken_where_every_sweep_point_draws_noise():
    check_study(StudyConfig("toy", region=(-1, 1, -1, 1), noise=(0.01, 0.02), repeats=3), MODELS)
    with pytest.raises(ValueError, match="repeats=3 would count identical runs"):
        check_study(StudyConfig("toy", region=(-1, 1, -1, 1), noise=(0.0, 0.02), repeats=3), MODELS)


@pytest.mark.parametrize(
    "options",
    [
        ["--region", "1e300", "1e300", "1e300", "1e300"],
        ["--grid", "1", "1", "--region", "3", "3", "3", "3"],
        ["--headings", "2"],
        ["--repeats", "3"],
    ],
)
def test_the_reported_command_lines_exit_2_in_one_line_writing_nothing(tmp_path, capsys, options):
    """Regression: the first two were ValueError tracebacks from the flow; the others
    counted identical runs."""
    assert main(["basin", "pointmass-apf", *options, "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0]
    assert list(tmp_path.iterdir()) == []
