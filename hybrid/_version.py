"""The distribution's version, from the installed metadata.

One version for the three packages of the ``hybridkit`` distribution
(``hybrid``, ``models``, ``analysis``). Installed (``pip install .``), it is
the metadata's; run from a checkout that is not installed, it is the
``version`` of the ``pyproject.toml`` beside the package, marked
``+checkout``; with neither, ``0+unknown``.
"""

from __future__ import annotations

import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

__all__ = ["__version__", "distribution_version"]

DISTRIBUTION = "hybridkit"


def _checkout_version(pyproject: Path) -> str | None:
    try:
        text = pyproject.read_text(encoding="utf-8")
    except OSError:
        return None
    project = re.search(r"^\[project\]\s*$(.*?)(?=^\[|\Z)", text, re.MULTILINE | re.DOTALL)
    found = project and re.search(r'^version\s*=\s*"([^"]+)"', project[1], re.MULTILINE)
    return f"{found[1]}+checkout" if found else None


def distribution_version(
    name: str = DISTRIBUTION, pyproject: Path = Path(__file__).parents[1] / "pyproject.toml"
) -> str:
    """The installed version of ``name``, else the checkout's, else ``"0+unknown"``.

    Parameters
    ----------
    name : str
        Distribution name; default ``"hybridkit"``.
    pyproject : pathlib.Path
        The ``pyproject.toml`` read when ``name`` is not installed; default
        the one of the checkout this file is in.

    Returns
    -------
    str
        A PEP 440 version.

    Examples
    --------
    >>> distribution_version("no-such-distribution", Path("/nonexistent"))
    '0+unknown'
    """
    try:
        return version(name)
    except PackageNotFoundError:
        return _checkout_version(pyproject) or "0+unknown"


__version__ = distribution_version()
