"""Running a study: every check first, then the pending chunks, each stored as it finishes."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from analysis.seeking import sample_count
from analysis.studies._config import StudyConfig
from analysis.studies._executors import DaskExecutor, LocalExecutor
from analysis.studies._models import BasinModel, get_basin_model, with_default_sensing
from analysis.studies._store import StudyFolder
from models.backends import resolve_backend

__all__ = ["check_study", "run_study"]

#: The shortest horizon of a continuous model's study [s]: one period of the thesis's 40 Hz
#: controllers, as the sampled models' (shorter ones are below the solver's tolerances).
SHORTEST_HORIZON = 0.025
#: Called after each stored chunk with ``(chunks, members)`` just finished.
ChunkProgress = Callable[[int, int], None]


def check_study(config: StudyConfig, models: Mapping[str, BasinModel] | None = None) -> BasinModel:
    """Refuse a configuration its model cannot run; return the model. Runs nothing.

    Parameters
    ----------
    config : StudyConfig
        The study.
    models : Mapping[str, BasinModel], optional
        Where ``config.model`` is looked up; default :func:`analysis.studies.basin_models`.

    Returns
    -------
    BasinModel

    Raises
    ------
    ValueError
        For an unknown model, a swept parameter the model does not have or a
        swept value outside its range, noise for a model without noise,
        headings for a model without a heading, repeats of a noise-free sweep
        point (identical runs), a start inside the obstacle or so far from the
        source that the field overflows, a
        sensing or backend it lacks (or numba missing), or a horizon shorter
        than one controller period or of 2**53 periods or more
        (:func:`analysis.seeking.sample_count`).

    Examples
    --------
    >>> check_study(StudyConfig("fig3-8", region=(0, 1, 0, 1), sweep=(("mu", (2.0,)),)))
    Traceback (most recent call last):
    ...
    ValueError: fig3-8 has no parameter 'mu' to sweep; it has omega, h, c, alpha, R, b, V_c
    """
    model = get_basin_model(config.model, models, config.reading)
    for name, _ in config.sweep:
        if name not in model.parameters:
            raise ValueError(
                f"{model.name} has no parameter {name!r} to sweep; "
                f"it has {', '.join(model.parameters)}"
            )
    _check_sweep_values(model, config)
    if not model.noisy and max(config.noise) > 0:
        raise ValueError(
            f"{model.name} takes no measurement noise (a continuous model), "
            f"got noise {max(config.noise):g}"
        )
    _check_no_duplicates(model, config)
    _check_starts(model, config)
    if config.sensing is not None and config.sensing not in model.sensings:
        if not model.sensings:
            raise ValueError(
                f"{model.name} senses nothing (no obstacle, or a law that knows it); "
                f"got sensing {config.sensing!r}"
            )
        raise ValueError(
            f"{model.name} has no sensing {config.sensing!r}; it has {', '.join(model.sensings)}"
        )
    if config.tracking is not None and config.sensing is None and model.default_sensing is None:
        raise ValueError(
            f"{model.name} senses nothing, so there is nothing to track; "
            f"got tracking {config.tracking!r}"
        )
    auto = config.backend == "auto"
    backend = resolve_backend("auto", model.backends) if auto else config.backend
    if backend not in model.backends:
        raise ValueError(
            f"{model.name} has no {config.backend!r} backend; it has {', '.join(model.backends)}"
        )
    if backend == "numba":
        try:
            import numba  # noqa: F401
        except ImportError:
            raise ValueError(
                "the numba backend needs numba, which is not installed: "
                'pip install "hybridkit[numba]"'
            ) from None
    if model.engine == "ensemble":
        period = model.build({"noise_std": 0.0}, None).period
        if config.t_final < period:
            raise ValueError(
                f"t_final must be at least one controller period ({period:g} s), "
                f"got {config.t_final:g}"
            )
        sample_count(config.t_final, period)  # refuses a horizon of 2**53 periods or more
    elif config.t_final < SHORTEST_HORIZON:
        raise ValueError(
            f"t_final must be at least {SHORTEST_HORIZON:g} s (one period of the thesis's "
            f"40 Hz controllers, the shortest horizon of every model), got {config.t_final:g}"
        )
    return model


def _check_starts(model: BasinModel, config: StudyConfig) -> None:
    """Refuse starts where the model is undefined, naming the first: so far from the
    source that the field's squared distance overflows (Eq. 3-1.5), or inside the
    obstacle (where the APF's gradient is undefined at the centre, and every model
    starts crashed)."""
    starts = config.starts(model.source)[:, :2]
    offset = starts - np.asarray(model.source, dtype=float)
    with np.errstate(over="ignore"):
        squared = np.einsum("ij,ij->i", offset, offset)
    far = np.flatnonzero(~np.isfinite(squared))
    if far.size:
        x, y = starts[far[0]]
        raise ValueError(
            f"the start ({x:g}, {y:g}) is too far from the source {model.source} for "
            f"{model.name}'s field (its squared distance overflows): give a region nearer"
        )
    if model.obstacle is not None:
        o = model.obstacle
        inside = np.flatnonzero(np.hypot(*(starts - np.asarray(o.center)).T) < o.radius)
        if inside.size:
            x, y = starts[inside[0]]
            raise ValueError(
                f"the start ({x:g}, {y:g}) is inside {model.name}'s obstacle (centre "
                f"{tuple(o.center)}, radius {o.radius:g}), where the model is undefined: "
                "give a region outside it"
            )


def _check_no_duplicates(model: BasinModel, config: StudyConfig) -> None:
    """Refuse members that are exact copies of others, which would count one run several
    times (and narrow the Wilson intervals): headings for a model without one (the point
    mass), repeats where a sweep point draws no noise at all."""
    if not model.heading and config.sampling == "grid" and config.headings != 1:
        raise ValueError(
            f"{model.name} has no heading (a point mass), so headings={config.headings} "
            "would repeat every start identically; headings must be 1"
        )
    sensing = config.sensing if config.sensing is not None else model.default_sensing
    if config.repeats > 1 and min(config.noise) == 0 and not model.sensing_noise(sensing):
        raise ValueError(
            f"{model.name} draws no noise at noise 0, so repeats={config.repeats} would "
            "count identical runs; repeats must be 1, or every noise level > 0"
        )


def _check_sweep_values(model: BasinModel, config: StudyConfig) -> None:
    """Build the model at every combination of swept values, so that a value outside a
    parameter's range (``mu=0.5`` where the HAF needs ``mu > 1``) is refused before any chunk
    runs, naming the sweep point."""
    names = [name for name, _ in config.sweep]
    for combination in itertools.product(*(values for _, values in config.sweep)):
        values = dict(zip(names, combination))
        if not values:
            continue
        try:
            model.build({"noise_std": 0.0, **values}, None)
        except ValueError as error:
            shown = ", ".join(f"{k}={v:g}" for k, v in values.items())
            raise ValueError(f"--sweep {shown}: {error}") from None


def run_study(
    config: StudyConfig,
    out: str | Path,
    *,
    resume: bool = False,
    executor: LocalExecutor | DaskExecutor | None = None,
    progress: ChunkProgress | None = None,
    models: Mapping[str, BasinModel] | None = None,
) -> pd.DataFrame:
    """Run ``config`` into the study folder ``out``; return the table of every member.

    The configuration and the folder are checked before anything runs or is
    written (:func:`check_study`, :class:`~analysis.studies._store.StudyFolder`;
    a configuration naming no sensing gets its model's default, :func:`with_default_sensing`);
    then the pending chunks run on ``executor`` and each is stored as it
    finishes. A run killed at any moment and resumed (``resume=True``) gives
    the same table as an uninterrupted one.

    Parameters
    ----------
    config : StudyConfig
        The study.
    out : str or pathlib.Path
        Its folder (created if needed).
    resume : bool
        Continue the study ``out`` holds, skipping its finished chunks.
    executor : LocalExecutor or DaskExecutor, optional
        Where the chunks run (entered here); default one local process.
    progress : callable, optional
        ``progress(chunks, members)`` after each stored chunk.
    models : Mapping[str, BasinModel], optional
        Where ``config.model`` is looked up; default :func:`analysis.studies.basin_models`.

    Returns
    -------
    pandas.DataFrame
        One row per member in member order (the columns of
        :func:`analysis.studies.run_chunk`).

    Examples
    --------
    >>> import tempfile
    >>> config = StudyConfig("fig3-8", region=(-1.0, 1.0, -1.0, 1.0), grid=(2, 2),
    ...                      t_final=40.0, chunk_size=2)
    >>> table = run_study(config, Path(tempfile.mkdtemp()) / "basin")
    >>> table["outcome"].tolist()
    ['reached', 'reached', 'reached', 'reached']
    """
    config = with_default_sensing(config, check_study(config, models))
    folder = StudyFolder(out, config, resume=resume)
    executor = executor or LocalExecutor(1)
    with executor, folder:
        pending = folder.pending()
        for index, table in executor.map(config, pending, models):
            folder.write(index, table)
            if progress is not None:
                progress(1, len(table))
        return folder.table()
