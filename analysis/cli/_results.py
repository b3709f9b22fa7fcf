"""What the command line writes: ``metrics.json`` with its provenance, and the figures as PNG.

A scenario supplies records (:class:`~analysis.scenarios.ScenarioResult`);
this module turns them into bytes, the same way for every scenario, so every
``metrics.json`` has the shape of ``metrics.schema.json`` (in this package):
``schema_version``, ``preset``, ``parameters``, ``runs``, ``summary``,
``thesis``, ``figures`` and ``provenance`` (hybridkit's version and those of
Python, numpy, scipy and matplotlib, and the command line).
"""

from __future__ import annotations

import io
import json
import math
import platform
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from analysis import __version__
from analysis.scenarios import ScenarioResult

__all__ = [
    "SCHEMA_PATH",
    "SCHEMA_VERSION",
    "encode_json",
    "jsonable",
    "metrics_document",
    "png",
    "provenance",
    "result_files",
]

#: Version of the ``metrics.json`` layout; raised when a key changes meaning or is removed.
SCHEMA_VERSION = 1
#: The JSON Schema of ``metrics.json``.
SCHEMA_PATH = Path(__file__).with_name("metrics.schema.json")


def jsonable(value: Any) -> Any:
    """NaN and inf become null (JSON has neither); numpy scalars become Python's.

    Parameters
    ----------
    value : Any
        Converted recursively: mappings become dicts with ``str`` keys; lists,
        tuples and numpy arrays become lists; other values pass unchanged.

    Returns
    -------
    Any
        ``value`` in a form ``json.dumps`` writes as valid JSON.

    Examples
    --------
    >>> jsonable({"d": np.float64(0.5), 1: [np.int64(2), math.nan, np.inf]})
    {'d': 0.5, '1': [2, None, None]}
    """
    if isinstance(value, Mapping):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def encode_json(document: Mapping[str, Any]) -> bytes:
    """``document`` as indented, strictly valid JSON (no NaN), UTF-8, newline-terminated.

    Examples
    --------
    >>> encode_json({"a": float("nan")})
    b'{\\n  "a": null\\n}\\n'
    """
    return (json.dumps(jsonable(document), indent=2, allow_nan=False) + "\n").encode()


def provenance(command: Sequence[str]) -> dict[str, Any]:
    """What produced a file: the versions of hybridkit and its numerical stack, the command.

    Parameters
    ----------
    command : sequence of str
        The command line (``["hybridkit", "run", ...]``).

    Returns
    -------
    dict
        ``hybridkit``, ``python``, ``numpy``, ``scipy``, ``matplotlib`` versions
        and ``command``.

    Examples
    --------
    >>> sorted(provenance(["hybridkit", "run"]))
    ['command', 'hybridkit', 'matplotlib', 'numpy', 'python', 'scipy']
    """
    import matplotlib
    import scipy

    return {
        "hybridkit": __version__,
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "matplotlib": matplotlib.__version__,
        "command": list(command),
    }


def metrics_document(result: ScenarioResult, command: Sequence[str]) -> dict[str, Any]:
    """The content of ``metrics.json`` for ``result``.

    Parameters
    ----------
    result : ScenarioResult
        What the scenario produced.
    command : sequence of str
        The command line, recorded in ``provenance``.

    Returns
    -------
    dict
        Keys ``schema_version``, ``preset``, ``parameters``, ``runs``,
        ``summary``, ``thesis``, ``figures`` (file names beside it), ``reading``
        (the reading profile by name and value, or null) and ``provenance``;
        JSON-ready (:func:`jsonable`).
    """
    return jsonable(
        {
            "schema_version": SCHEMA_VERSION,
            "preset": result.preset,
            "parameters": {**result.parameters, "backend": result.backend},
            "runs": list(result.runs),
            "summary": dict(result.summary),
            "thesis": dict(result.thesis) if result.thesis is not None else None,
            "figures": list(result.figures),
            "reading": None if result.reading is None else result.reading.record(),
            "provenance": provenance(command),
        }
    )


def png(figure: Any) -> bytes:
    """A matplotlib figure as PNG bytes, at the figure's own size and dpi.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.

    Returns
    -------
    bytes
        The PNG file, its ``Software`` text naming hybridkit's version.
    """
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", metadata={"Software": f"hybridkit {__version__}"})
    return buffer.getvalue()


def result_files(result: ScenarioResult, command: Sequence[str]) -> dict[str, bytes]:
    """Every file of a run: ``metrics.json`` and each figure (PNG) or file, as bytes.

    Parameters
    ----------
    result : ScenarioResult
        What the scenario produced.
    command : sequence of str
        The command line, recorded in ``provenance``.

    Returns
    -------
    dict
        File name to content, ``metrics.json`` first.
    """
    files = {"metrics.json": encode_json(metrics_document(result, command))}
    files.update(
        {
            name: figure if isinstance(figure, bytes) else png(figure)
            for name, figure in result.figures.items()
        }
    )
    return files
