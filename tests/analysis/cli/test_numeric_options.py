"""Every numeric option of every subcommand, over any text: a value that meets its rule, or
exit status 2 naming the option; and every horizon or period that parses is either run or
refused with a ValueError, never an overflow.

The options are found by walking the parser, so an option added later with a type this file
does not know fails :func:`test_every_typed_option_has_a_rule` until its rule is written here.
"""

import argparse
import contextlib
import io
import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from analysis.cli import basin, build_parser, falsify
from analysis.cli._arguments import count, finite_positive, folder, seed
from analysis.scenarios import SCENARIOS, RunOptions
from analysis.scenarios.source_seeking import preset_for, workload
from analysis.studies import StudyConfig, basin_models, check_study, with_default_sensing

#: What each argument type accepts (the rule its parsed value must meet).
RULES = {
    count: lambda v: isinstance(v, int) and v >= 1,
    basin._workers: lambda v: isinstance(v, int) and v >= 1,
    seed: lambda v: isinstance(v, int) and 0 <= v < 2**63,
    finite_positive: lambda v: isinstance(v, float) and math.isfinite(v) and v > 0,
    basin._number: lambda v: isinstance(v, float) and math.isfinite(v),
    basin._noise: lambda v: isinstance(v, float) and math.isfinite(v) and v >= 0,
    falsify._bound: lambda v: isinstance(v, float) and math.isfinite(v) and v >= 0,
    falsify._starts: lambda v: all(isinstance(n, int) and n >= 1 for n in v) and len(v) == 2,
}
#: Types that are not numbers (checked elsewhere: test_bad_input, test_output).
NOT_NUMERIC = {folder, basin._sweep}
#: The positional arguments each subcommand needs before its options.
POSITIONAL = {"run": [], "list": [], "basin": ["fig3-8"], "compare-discretisation": ["fig3-8"]}
POSITIONAL["gains"] = ["tableC-1"]
POSITIONAL["reproduce"] = []
POSITIONAL["falsify"] = ["pointmass", "--bound", "0.1"]  # --bound is required


def _options():
    parser = build_parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    for name, sub in commands.choices.items():
        for action in sub._actions:
            if action.option_strings and action.type is not None:
                yield name, action


OPTIONS = [(name, action) for name, action in _options() if action.type not in NOT_NUMERIC]
IDS = [f"{name} {action.option_strings[0]}" for name, action in OPTIONS]

#: Text a user might type where a number goes: every float and integer spelling (NaN, inf,
#: 1e300, subnormals, huge integers), and anything else.
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.floats(allow_nan=True, allow_infinity=True).map(str),
    st.integers(-(10**30), 10**30).map(str),
    st.sampled_from(["0", "-0", "1e300", "-1e300", "1e-320", "2.5", "1.0", "0x10", "1_000", ""]),
    st.text(max_size=8),
)


def _parse(argv):
    stderr = io.StringIO()
    with contextlib.redirect_stderr(stderr), contextlib.redirect_stdout(io.StringIO()):
        try:
            return build_parser().parse_args(argv), None
        except SystemExit as exit_:
            return exit_.code, stderr.getvalue()


def test_every_typed_option_has_a_rule():
    unknown = [i for i, (_, a) in zip(IDS, OPTIONS) if a.type not in RULES]
    assert not unknown, f"no rule for {unknown}"
    assert len(OPTIONS) >= 15  # --runs, --seed, --t-final, --periods, --grid, --workers, ...


@pytest.mark.parametrize(("command", "action"), OPTIONS, ids=IDS)
@settings(max_examples=60, deadline=None)
@given(text=NUMBERS)
def test_a_numeric_option_takes_a_valid_value_or_exits_2_naming_it(command, action, text):
    flag = action.option_strings[0]
    width = action.nargs if isinstance(action.nargs, int) else 1
    if width == 1 and action.nargs is None:
        words = [f"{flag}={text}"]  # argparse takes the text whole, even "-x" or ""
    else:
        words = [flag, text, *["1"] * (width - 1)]
    parsed, error = _parse([command, *POSITIONAL[command], *words])
    if error is None:
        value = getattr(parsed, action.dest)
        values = value if isinstance(value, list) else [value]
        assert all(RULES[action.type](v) for v in values), (text, value)
    else:
        assert parsed == 2
        assert "Traceback" not in error
        last = error.strip().splitlines()[-1]
        assert flag in last, last
        assert repr(text) in last or "expected" in last, last  # the value, or its absence


HORIZONS = st.floats(min_value=0.0, max_value=1.7976931348623157e308, exclude_min=True)


@settings(max_examples=80, deadline=None)
@given(t_final=HORIZONS)
def test_any_horizon_of_run_is_checked_or_refused_by_a_value_error(t_final):
    for name, scenario in SCENARIOS.items():
        try:
            work = scenario.check(RunOptions(t_final=t_final))
        except ValueError as error:
            assert "t_final" in str(error) or "--t-final" in str(error), (name, error)
        else:
            assert work.total > 0 and 0 <= work.memory < math.inf, name


@settings(max_examples=80, deadline=None)
@given(period=st.floats(min_value=0.0, max_value=300.0, exclude_min=True))
def test_any_period_of_compare_discretisation_is_sized_or_refused(period):
    preset = preset_for("fig3-8", RunOptions())
    try:
        work = workload(preset, "zoh", (period,))
    except ValueError as error:
        assert "period=" in str(error)
    else:
        assert work.memory > 0


@settings(max_examples=40, deadline=None)
@given(t_final=HORIZONS)
def test_any_horizon_of_a_study_is_sized_or_refused_before_it_runs(t_final):
    for name, model in basin_models().items():
        config = StudyConfig(name, region=model.region, t_final=t_final)
        try:
            config = with_default_sensing(config, check_study(config))
        except ValueError as error:
            assert "t_final" in str(error), (name, error)
            continue
        work = basin._workload(model, config, workers=1)
        assert 0 < work.memory < math.inf, name


GAIN_KEYS = ["k_z", "k_psi", "v_F", "omega_F", "beta_z", "z_d", "psi_range", "k_obs", "v_L"]


@settings(max_examples=150, deadline=None)
@given(key=st.sampled_from(GAIN_KEYS), text=NUMBERS)
def test_any_gains_set_value_is_taken_or_refused_naming_the_key(key, text):
    """``gains --set KEY=VALUE``, the gains' numeric input: a parameter set, or a ValueError
    that names the key (the command line's exit status 2)."""
    from analysis.gains import load_parameters

    try:
        params = load_parameters("tableC-3").with_overrides([f"{key}={text}"])
    except ValueError as error:
        assert key in str(error) or "psi_" in str(error) or "--set" in str(error), error
    else:
        assert all(math.isfinite(getattr(params, k)) for k in GAIN_KEYS if k != "psi_range")


@pytest.mark.parametrize("value", ["1e300", "1e-320"])
@pytest.mark.parametrize("key", ["k_z", "k_psi", "k_obs"])
def test_extreme_gains_are_checked_without_a_traceback(key, value, capsys):
    from analysis.cli import main

    assert main(["gains", "tableC-3", "--set", f"{key}={value}", "--json"]) in (0, 1)
    assert "Traceback" not in capsys.readouterr().err


@settings(max_examples=40, deadline=None)
@example(chunk=2**63, counts=(1, 1, 1, 1))  # the first size past numpy's int64
@given(
    chunk=st.one_of(st.integers(1, 50), st.integers(1, 10**30)),
    counts=st.tuples(st.integers(1, 6), st.integers(1, 6), st.integers(1, 3), st.integers(1, 3)),
)
def test_any_study_size_that_passes_the_checks_lays_out_its_chunks(chunk, counts):
    """Every count of ``basin`` as the command line checks it (parser, configuration,
    memory), then the layout of the first and last chunks: no integer overflows numpy's."""
    from analysis.cli._resources import check_memory
    from analysis.studies import get_basin_model

    nx, ny, headings, repeats = counts
    argv = ["basin", "fig4-13", "--grid", str(nx), str(ny), "--headings", str(headings)]
    argv += ["--repeats", str(repeats), "--chunk-size", str(chunk), "--noise", "0", "0.1"]
    args, _ = _parse(argv)
    model = get_basin_model(args.preset)
    config = with_default_sensing(
        basin._config(args, model), check_study(basin._config(args, model))
    )
    check_memory(basin._workload(model, config, 1), "")
    for index in (0, config.n_chunks - 1):
        members = config.chunk_members(index, model.source)
        assert members["chunk"].eq(index).all() and len(members) <= chunk
