"""Argument checks with one message format, for the framework and the code built on it.

Every check takes the argument's name and its value, returns the value in
its canonical type, and raises before any work with a message that names
the argument, shows the value and says what is allowed::

    ValueError: `period` must be > 0, got -1

A value of the wrong type raises :class:`ParameterTypeError`, a
``TypeError`` that is also a ``ValueError`` (as NumPy's ``AxisError`` is both
a ``ValueError`` and an ``IndexError``), so code that reports bad parameter
values to a user (a command line, a parameter file) reports it too.

:func:`parse_toml` reads a parameter file's text, naming the file when it is
not valid TOML.

Examples
--------
>>> from hybrid import validate
>>> validate.positive("period", 0.025)
0.025
>>> validate.count("n", 0)
Traceback (most recent call last):
...
ValueError: `n` must be an integer >= 1, got 0
"""

from __future__ import annotations

import difflib
import math
import numbers
import sys
from collections.abc import Iterable, Mapping
from typing import Any, TypeVar

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

T = TypeVar("T")

__all__ = [
    "ParameterTypeError",
    "count",
    "did_you_mean",
    "distinct_points",
    "finite",
    "in_range",
    "named",
    "nonnegative",
    "nonnegative_everywhere",
    "packaged_toml",
    "parse_toml",
    "point",
    "positive",
]


class ParameterTypeError(TypeError, ValueError):
    """A parameter of the wrong type (both a ``TypeError`` and a ``ValueError``)."""


def finite(name: str, value: Any) -> float:
    """``value`` as a float; it must be a finite real number (not a bool).

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.

    Raises
    ------
    ParameterTypeError
        If ``value`` is not a real number.
    ValueError
        If it is not finite.

    Examples
    --------
    >>> finite("c", 80)
    80.0
    >>> finite("c", float("inf"))
    Traceback (most recent call last):
    ...
    ValueError: `c` must be finite, got inf
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ParameterTypeError(
            f"`{name}` must be a real number, got {value!r} of type {type(value).__name__}"
        )
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"`{name}` must be finite, got {value!r}")
    return v


def positive(name: str, value: Any) -> float:
    """``value`` as a float; it must be finite and ``> 0``.

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.

    Examples
    --------
    >>> positive("period", -1)
    Traceback (most recent call last):
    ...
    ValueError: `period` must be > 0, got -1
    """
    v = finite(name, value)
    if not v > 0.0:
        raise ValueError(f"`{name}` must be > 0, got {value!r}")
    return v


def nonnegative(name: str, value: Any) -> float:
    """``value`` as a float; it must be finite and ``>= 0``.

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.

    Examples
    --------
    >>> nonnegative("b", 0)
    0.0
    """
    v = finite(name, value)
    if not v >= 0.0:
        raise ValueError(f"`{name}` must be >= 0, got {value!r}")
    return v


def in_range(
    name: str, value: Any, low: float, high: float, *, closed: tuple[bool, bool] = (True, True)
) -> float:
    """``value`` as a float; it must lie in the interval from ``low`` to ``high``.

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.
    low, high
        The interval's ends.
    closed
        Whether each end belongs to the interval (default both: ``[low, high]``).

    Examples
    --------
    >>> in_range("restitution", 1.0, 0.0, 1.0, closed=(True, False))
    Traceback (most recent call last):
    ...
    ValueError: `restitution` must be in [0.0, 1.0), got 1.0
    """
    v = finite(name, value)
    above = v >= low if closed[0] else v > low
    below = v <= high if closed[1] else v < high
    if not (above and below):
        interval = f"{'[('[not closed[0]]}{low!r}, {high!r}{'])'[not closed[1]]}"
        raise ValueError(f"`{name}` must be in {interval}, got {value!r}")
    return v


def count(name: str, value: Any, minimum: int = 1) -> int:
    """``value`` as an int; it must be an integer (not a bool) ``>= minimum``.

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.
    minimum
        The smallest allowed value (default 1).

    Examples
    --------
    >>> count("memory", 0, minimum=0)
    0
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < minimum:
        raise ValueError(f"`{name}` must be an integer >= {minimum}, got {value!r}")
    return int(value)


def nonnegative_everywhere(name: str, value: Any, *, nan: str | None = None) -> Any:
    """``value`` unchanged (a number or an array of them); every element must be finite
    and ``>= 0``, or NaN where ``nan`` says what a NaN means (then it is allowed).

    For the arrays a model takes per vehicle (the detected radii of a batch), where
    NaN may stand for "nothing detected".

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The number or array to check.
    nan
        What a NaN element means (allowed, and said in the message); default None:
        NaN is refused.

    Examples
    --------
    >>> nonnegative_everywhere("radius", [0.5, float("nan")], nan="no detection")
    [0.5, nan]
    >>> nonnegative_everywhere("radius", [0.5, -1.0])
    Traceback (most recent call last):
    ...
    ValueError: `radius` must be finite and >= 0 everywhere, got -1.0 (at index 1)
    """
    import numpy as np

    scalar = float(value) if isinstance(value, np.ndarray) and value.ndim == 0 else value
    if isinstance(scalar, float) and 0.0 <= scalar < math.inf:  # one vehicle: the fast path
        return value

    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ParameterTypeError(
            f"`{name}` must be a number or an array of numbers, got {value!r}"
        ) from None
    if ((array >= 0.0) & (array < math.inf)).all():
        return value
    good = np.isfinite(array) & (array >= 0.0)
    if nan is not None:
        good |= np.isnan(array)
    if not good.all():
        where = np.argwhere(~good)[0]
        bad = float(array[tuple(where)]) if array.ndim else float(array)
        at = f" (at index {', '.join(map(str, where))})" if array.ndim else ""
        allowed = "finite and >= 0" + (f" (or NaN: {nan})" if nan is not None else "")
        raise ValueError(f"`{name}` must be {allowed} everywhere, got {bad!r}{at}")
    return value


def distinct_points(names: tuple[str, str], first: Any, second: Any) -> None:
    """Refuse two points ``(x, y)`` that coincide (a direction between them is undefined).

    Parameters
    ----------
    names
        The two arguments' names, for the message.
    first, second
        The points (checked with :func:`point`).

    Examples
    --------
    >>> distinct_points(("source", "center"), (3, 3), (3.0, 3.0))
    Traceback (most recent call last):
    ...
    ValueError: `source` and `center` must differ (the direction between them is ...
    """
    a, b = point(names[0], first), point(names[1], second)
    if a == b:
        raise ValueError(
            f"`{names[0]}` and `{names[1]}` must differ (the direction between them is "
            f"undefined), got {a} twice"
        )


def point(name: str, value: Any) -> tuple[float, float]:
    """``value`` as a pair ``(x, y)`` of finite floats.

    Parameters
    ----------
    name
        The argument's name, for the message.
    value
        The value to check.

    Examples
    --------
    >>> point("source", [0, 1.5])
    (0.0, 1.5)
    """
    try:
        x, y = value
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be a pair (x, y), got {value!r}") from None
    return (finite(f"{name}[0]", x), finite(f"{name}[1]", y))


def parse_toml(text: str, source: str) -> dict[str, Any]:
    """The table of a TOML document, or a ValueError naming its ``source``.

    Parameters
    ----------
    text
        The document.
    source
        Where it comes from (a file name or a preset's), for the message.

    Examples
    --------
    >>> parse_toml("T = 0.025", "preset")
    {'T': 0.025}
    >>> parse_toml("T = ", "gains.toml")
    Traceback (most recent call last):
    ...
    ValueError: gains.toml: invalid TOML: Invalid value (at end of document)
    """
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise ValueError(f"{source}: invalid TOML: {error}") from None


def packaged_toml(package: str, name: str) -> dict[str, Any]:
    """The table of the TOML file ``presets/name`` shipped inside ``package``.

    Parameters
    ----------
    package
        An importable package holding a ``presets`` folder, e.g. ``"models"``.
    name
        The file's name, e.g. ``"chapter3.toml"``.

    Examples
    --------
    >>> sorted(packaged_toml("models", "chapter3.toml"))[:2]
    ['defaults', 'presets']
    """
    from importlib import resources

    text = resources.files(package).joinpath("presets", name).read_text(encoding="utf-8")
    return parse_toml(text, name)


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """``" (did you mean 'x'?)"`` for the choice closest to a mistyped ``name``, else ``""``.

    The comparison ignores case (``Fig3-8`` suggests ``fig3-8``); a choice is
    close when :func:`difflib.get_close_matches` rates it 0.7 or more (one or two
    characters off in a name like ``fig3-8``).

    Parameters
    ----------
    name : str
        What was asked for.
    choices : iterable of str
        The valid names.

    Returns
    -------
    str
        The hint, to append to a message, or ``""`` when no choice is close.

    Examples
    --------
    >>> did_you_mean("fig3-9", ["fig3-7", "fig3-8", "figA-1"])
    " (did you mean 'fig3-8'?)"
    >>> did_you_mean("Fig3-8", ["fig3-7", "fig3-8"])
    " (did you mean 'fig3-8'?)"
    >>> did_you_mean("zzz", ["fig3-7", "fig3-8"])
    ''
    """
    choices = [str(c) for c in choices]
    folded = {c.casefold(): c for c in choices}
    close = difflib.get_close_matches(str(name).casefold(), list(folded), n=1, cutoff=0.7)
    return f" (did you mean {folded[close[0]]!r}?)" if close else ""


def named(kind: str, name: str, table: Mapping[str, T]) -> T:
    """``table[name]``, or a ValueError naming the ``kind`` of thing, the closest
    name (:func:`did_you_mean`) and the valid names.

    Examples
    --------
    >>> named("preset", "b", {"a": 1, "b": 2})
    2
    >>> named("avoidance preset", "c", {"a": 1, "b": 2})
    Traceback (most recent call last):
    ...
    ValueError: unknown avoidance preset 'c'; valid: a, b
    >>> named("preset", "fig4-13x", {"fig4-12": 1, "fig4-13": 2})
    Traceback (most recent call last):
    ...
    ValueError: unknown preset 'fig4-13x' (did you mean 'fig4-13'?); valid: fig4-12, fig4-13
    """
    try:
        return table[name]
    except (KeyError, TypeError):
        hint = did_you_mean(name, table) if isinstance(name, str) else ""
        raise ValueError(f"unknown {kind} {name!r}{hint}; valid: {', '.join(table)}") from None
