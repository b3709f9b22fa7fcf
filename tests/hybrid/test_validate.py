"""hybrid.validate: one message format, "`name` must be ..., got value", raised before any work."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hybrid import validate
from hybrid.validate import ParameterTypeError


@pytest.mark.parametrize(
    ("check", "value", "message"),
    [
        (lambda v: validate.positive("period", v), -1, "`period` must be > 0, got -1"),
        (lambda v: validate.positive("period", v), 0.0, "`period` must be > 0, got 0.0"),
        (lambda v: validate.nonnegative("b", v), -0.5, "`b` must be >= 0, got -0.5"),
        (lambda v: validate.finite("c", v), math.inf, "`c` must be finite, got inf"),
        (lambda v: validate.finite("c", v), math.nan, "`c` must be finite, got nan"),
        (lambda v: validate.count("n", v), 0, "`n` must be an integer >= 1, got 0"),
        (lambda v: validate.count("n", v), 2.0, "`n` must be an integer >= 1, got 2.0"),
        (lambda v: validate.count("n", v, minimum=0), -1, "`n` must be an integer >= 0, got -1"),
        (
            lambda v: validate.in_range("e", v, 0.0, 1.0, closed=(True, False)),
            1.0,
            "`e` must be in [0.0, 1.0), got 1.0",
        ),
        (
            lambda v: validate.in_range("q", v, 0.0, 1.0, closed=(False, True)),
            0.0,
            "`q` must be in (0.0, 1.0], got 0.0",
        ),
        (lambda v: validate.point("source", v), 3.0, "`source` must be a pair (x, y), got 3.0"),
        (lambda v: validate.point("source", v), (0, math.inf), "`source[1]` must be finite"),
    ],
)
def test_messages_name_the_argument_and_show_the_value(check, value, message):
    with pytest.raises(ValueError) as info:
        check(value)
    assert str(info.value).startswith(message)


@pytest.mark.parametrize("value", [True, "1.8", None, [1.0]])
def test_a_wrong_type_is_both_a_type_error_and_a_value_error(value):
    with pytest.raises(ParameterTypeError, match=r"`alpha` must be a real number, got .* of type"):
        validate.positive("alpha", value)
    assert issubclass(ParameterTypeError, TypeError) and issubclass(ParameterTypeError, ValueError)


def test_valid_values_come_back_in_their_canonical_type():
    assert validate.positive("T", 1) == 1.0 and type(validate.positive("T", 1)) is float
    assert validate.count("n", 3) == 3 and type(validate.count("n", 3)) is int
    assert validate.in_range("e", 0.0, 0.0, 1.0) == 0.0  # a closed end belongs to the range
    assert validate.point("p", [1, 2]) == (1.0, 2.0)


def test_parse_toml_names_the_source_of_invalid_text():
    assert validate.parse_toml('a = 1\n[b]\nc = "x"', "f.toml") == {"a": 1, "b": {"c": "x"}}
    with pytest.raises(ValueError, match=r"^gains\.toml: invalid TOML: "):
        validate.parse_toml("a = = 1", "gains.toml")


_elements = st.floats(allow_nan=True, allow_infinity=True, width=64)


@given(values=st.lists(_elements, min_size=0, max_size=6), nan=st.booleans())
def test_nonnegative_everywhere_accepts_exactly_the_finite_nonnegative_arrays(values, nan):
    """Against the rule elementwise, in plain Python: finite and >= 0, or NaN if allowed."""
    allowed = all((math.isfinite(v) and v >= 0) or (nan and math.isnan(v)) for v in values)
    if allowed:
        assert validate.nonnegative_everywhere("r", values, nan="none" if nan else None) is values
    else:
        with pytest.raises(ValueError, match=r"^`r` must be finite and >= 0"):
            validate.nonnegative_everywhere("r", values, nan="none" if nan else None)


def test_distinct_points_refuses_a_point_given_twice():
    with pytest.raises(ValueError, match=r"`a` and `b` must differ .* got \(1.0, 2.0\) twice"):
        validate.distinct_points(("a", "b"), (1, 2), [1.0, 2.0])
    validate.distinct_points(("a", "b"), (1, 2), (1, 2.5))
