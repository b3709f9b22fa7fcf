"""The two backends of the batched models: NumPy, and loops compiled with numba.

``"numba"`` is the optional extra ``hybridkit[numba]``; its modules are
imported only when asked for, through :func:`compiled`, so a machine without
numba runs everything on ``"numpy"`` and is told what to install otherwise.
The compiled modules, the only ones that import numba, are named
``_compiled.py`` or ``_*_compiled.py``. ``"auto"`` (:func:`resolve_backend`)
is ``"numba"`` where numba is installed and ``"numpy"`` elsewhere.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys

__all__ = ["BACKENDS", "BACKEND_CHOICES", "compiled", "numba_installed", "resolve_backend"]

#: The backends a model runs on.
BACKENDS = ("numpy", "numba")
_INSTALL = "backend='numba' needs numba: pip install 'hybridkit[numba]' (or pip install numba)"
#: What ``backend=`` accepts where the choice may be left to the installation.
BACKEND_CHOICES = ("auto", *BACKENDS)


def numba_installed() -> bool:
    """Whether numba is installed (found without importing it).

    Returns
    -------
    bool
    """
    if "numba" in sys.modules:  # imported already, or blocked (None)
        return sys.modules["numba"] is not None
    return importlib.util.find_spec("numba") is not None


def resolve_backend(backend: str, available: tuple[str, ...] = BACKENDS) -> str:
    """The backend that runs: ``backend`` itself, or for ``"auto"`` ``"numba"`` when
    numba is installed and ``available`` has it, else ``"numpy"``.

    Parameters
    ----------
    backend : {"auto", "numpy", "numba"}
        What was asked for.
    available : tuple of str
        The backends of the model that will run (default both).

    Returns
    -------
    str
        ``"numpy"`` or ``"numba"``.

    Raises
    ------
    ValueError
        For a name outside :data:`BACKEND_CHOICES`.
    ImportError
        For ``"numba"`` where numba is not installed, saying how to install it.
    """
    if backend not in BACKEND_CHOICES:
        raise ValueError(f"`backend` must be one of {BACKEND_CHOICES}, got {backend!r}")
    if backend == "numba" and not numba_installed():
        raise ImportError(_INSTALL)
    if backend != "auto":
        return backend
    return "numba" if "numba" in available and numba_installed() else "numpy"


def compiled(module: str, name: str):
    """``name`` from the compiled ``module`` (a module path such as
    ``"models.sensing._compiled"``), or an ImportError saying how to install numba."""
    try:
        return getattr(importlib.import_module(module), name)
    except ModuleNotFoundError as error:
        if error.name != "numba":
            raise
        raise ImportError(_INSTALL) from error
