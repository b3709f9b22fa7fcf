"""The two backends of the batched models: NumPy, and loops compiled with numba.

``"numba"`` is the optional extra ``hybridkit[numba]``; its modules are
imported only when asked for, through :func:`compiled`, so a machine without
numba runs everything on ``"numpy"`` and is told what to install otherwise.
The compiled modules, the only ones that import numba, are named
``_compiled.py`` or ``_*_compiled.py``.
"""

from __future__ import annotations

import importlib

__all__ = ["BACKENDS", "compiled"]

#: What ``backend=`` accepts.
BACKENDS = ("numpy", "numba")


def compiled(module: str, name: str):
    """``name`` from the compiled ``module`` (a module path such as
    ``"models.sensing._compiled"``), or an ImportError saying how to install numba."""
    try:
        return getattr(importlib.import_module(module), name)
    except ModuleNotFoundError as error:
        if error.name != "numba":
            raise
        raise ImportError(
            "backend='numba' needs numba: pip install 'hybridkit[numba]' (or pip install numba)"
        ) from error
