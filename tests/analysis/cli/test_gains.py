"""The ``hybridkit gains`` subcommand."""

import argparse
import json
import math

import pytest

from analysis.cli import gains as cli_gains
from analysis.cli import main


def run(argv):
    parser = argparse.ArgumentParser(prog="hybridkit")
    cli_gains.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.handler(args)


def test_exit_status_is_1_when_a_condition_fails_and_0_when_all_hold(capsys):
    assert main(["gains", "tableC-1"]) == 0
    assert main(["gains", "tableC-1", "--reading", "conservative"]) == 1


def test_table_output(capsys):
    assert run(["gains", "tableC-1"]) == 0
    out = capsys.readouterr().out
    assert "C-1.2a" in out and "holds" in out and "k_z in (0.00668315, 0.0147296]" in out
    assert "v_L = min(|V_c| + |b|*xi_max, v_max)" in out


def test_json_is_keyed_by_condition_and_valid(capsys):
    assert run(["gains", "table5-1", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert list(data) == [
        "C-1.1",
        "C-1.2a",
        "C-1.2b",
        "C-1.2c",
        "C-1.2d",
        "C-1.2e",
        "C-1.2f",
        "C-2.1",
    ]
    for value in data.values():
        assert {"lhs", "rhs", "margin", "holds"} <= set(value)
    assert data["C-1.2a"]["holds"] is None and "degenerate" in data["C-1.2a"]
    assert data["C-2.1"]["rhs"] == pytest.approx(7.33 / (1.5 / (0.5 * math.pi)), abs=1e-12)


def test_set_overrides_robot_limits(capsys):
    run(
        [
            "gains",
            "tableC-2",
            "--json",
            "--set",
            "v_F=0.5",
            "--set",
            "omega_F=3",
            "--set",
            "v_L=0.2",
        ]
    )
    data = json.loads(capsys.readouterr().out)
    xi_z = math.cos(7 * math.pi / 36)
    assert data["C-1.2a"]["rhs"] == pytest.approx((0.5 * xi_z - 0.2) / 10, abs=1e-12)


def test_failing_condition_lists_fixes(capsys):
    assert run(["gains", "tableC-1", "--reading", "conservative"]) == 1
    assert "fix: raise k_z from 0.01 to > 0.024" in capsys.readouterr().out


def test_bad_value_raises_value_error_naming_it():
    with pytest.raises(ValueError, match=r"k_z must be > 0, got -1\.0"):
        run(["gains", "tableC-1", "--set", "k_z=-1"])


def test_a_key_set_twice_exits_2_naming_it(capsys):
    """Regression: ``--set k_z=0.02 --set k_z=0.5`` ran with the last, without notice."""
    assert main(["gains", "tableC-1", "--set", "k_z=0.02", "--set", "k_z=0.5"]) == 2
    assert "--set k_z is given twice (0.02, then 0.5)" in capsys.readouterr().err


@pytest.mark.parametrize("start", ["1e-10", "1e4", "1e8"])
def test_the_printed_k_z_range_does_not_depend_on_the_given_k_z(capsys, start):
    """Regression: these printed "none" or (0, 0.0147]; tableC-1's range by hand is
    (0.6 kappa / 25, (cos 80 deg - 0.1) / 5] = (0.00668315, 0.0147296]."""
    main(["gains", "tableC-1", "--set", f"k_z={start}"])
    assert "k_z in (0.00668315, 0.0147296]" in capsys.readouterr().out
