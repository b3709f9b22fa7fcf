"""The backends of the batched models: NumPy, or loops compiled with numba.

``"numba"`` is the optional extra ``hybridkit[numba]``. ``"auto"``, the
default of ``hybridkit run``, ``hybridkit basin``,
:func:`models.seeker.simulate_zoh_seeker` and
:func:`analysis.seeking.run_preset` (and accepted by
:class:`analysis.studies.StudyConfig`), is the compiled path where numba is
installed and the model has one, NumPy elsewhere; every result says which ran.

Examples
--------
>>> resolve_backend("numpy")
'numpy'
>>> resolve_backend("auto", ("numpy",))
'numpy'
"""

from models._backends import BACKEND_CHOICES, BACKENDS, numba_installed, resolve_backend

__all__ = ["BACKENDS", "BACKEND_CHOICES", "numba_installed", "resolve_backend"]
