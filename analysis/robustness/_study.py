"""``hybridkit falsify``'s study: one model and start per chunk, stored as a Parquet dataset.

A :class:`FalsifyConfig` expands into members (model x start, the models in
order); chunk ``i`` is member ``i``. Each finished chunk is one file of
``DIR/members`` (:class:`analysis.studies.StudyFolder`: atomic files, the
folder locked, a killed run resumed with the same results), one row with the
columns of :data:`COLUMNS`. The noise of the certificate is stored with it
(``noise``, flattened row-major, ``noise_channels`` values per step, held
``noise_period`` seconds), so the certificate replays from the table alone
(:func:`replay_member`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np
import pandas as pd

from analysis.metrics import ROSBOT_FOOTPRINT
from analysis.robustness._falsify import falsify, noise_margin
from analysis.robustness._models import (
    FAMILIES,
    band,
    band_starts,
    falsification_model,
    model_channels,
)
from analysis.robustness._pointmass import PointMassLoop
from analysis.robustness._requirements import REQUIREMENTS, requirement
from analysis.studies import StudyFolder, clearance
from models.avoidance import get_avoidance_preset

__all__ = ["COLUMNS", "FalsifyConfig", "model_band", "replay_member", "run_falsification"]

#: The result columns of every member (after ``member``, ``model``, ``along``,
#: ``across``, ``x0``, ``y0``, ``theta0``).
COLUMNS = (
    "bound",
    "robustness",
    "violated",
    "search_robustness",
    "evaluations",
    "margin_low",
    "margin_high",
    "min_clearance",
    "final_distance",
    "termination_cause",
    "noise",
    "noise_channels",
    "noise_period",
)


@dataclass(frozen=True)
class FalsifyConfig:
    """What ``hybridkit falsify`` runs, validated when built (errors name the option).

    Parameters
    ----------
    models : tuple of str
        Shipped models (:data:`~analysis.robustness.MODELS`), or one family name
        (:data:`~analysis.robustness.FAMILIES`: ``pointmass``, ``leaders``).
    bound : float
        ``EPS`` >= 0 (with ``margin``, the largest bound tried, > 0).
    channel : str, optional
        Default each model's first.
    requirement : {"reach", "clear", "both"}
    horizon : float, optional
        Default each model's (:func:`default_horizon`).
    along, across : tuple of float
        The starts: every pair, in line M's frame [m].
    budget : int, optional
        Per search (:func:`~analysis.robustness.falsify`).
    seed : int
    margin : bool
        Bisect ``EPS`` per start (:func:`~analysis.robustness.noise_margin`).
    steps : int
        Bisection steps.
    backend : {"numpy", "numba"}
    safety : float
        ``clear``'s safety margin [m].
    arrival : float
        ``reach``'s arrival radius [m].
    """

    models: tuple[str, ...]
    bound: float
    channel: str | None = None
    requirement: str = "both"
    horizon: float | None = None
    along: tuple[float, ...] = (4.0,)
    across: tuple[float, ...] = (0.0,)
    budget: int | None = None
    seed: int = 0
    margin: bool = False
    steps: int = 10
    backend: str = "numpy"
    safety: float = 0.0
    arrival: float = 0.1
    names: tuple[str, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        models = tuple(self.models)
        if len(models) == 1 and models[0] in FAMILIES:
            models = FAMILIES[models[0]]
        for name in models:
            model_channels(name)
        object.__setattr__(self, "names", models)
        object.__setattr__(self, "models", tuple(self.models))
        if not (isinstance(self.bound, (int, float)) and math.isfinite(self.bound)):
            raise ValueError(f"--bound must be a finite number, got {self.bound!r}")
        if self.bound < 0:
            raise ValueError(f"--bound must be >= 0, got {self.bound!r}")
        if self.margin and self.bound == 0:
            raise ValueError("--bound must be > 0 with --margin (the largest EPS tried)")
        if self.requirement not in REQUIREMENTS:
            raise ValueError(
                f"--requirement must be one of {', '.join(REQUIREMENTS)}, got {self.requirement!r}"
            )
        if self.channel is not None:
            for name in models:
                if self.channel not in model_channels(name):
                    raise ValueError(
                        f"--channel {self.channel}: {name} has the channels "
                        f"{', '.join(model_channels(name))}"
                    )
        if self.horizon is not None and not (math.isfinite(self.horizon) and self.horizon > 0):
            raise ValueError(f"--horizon must be finite and > 0, got {self.horizon!r}")
        if self.budget is not None and (not isinstance(self.budget, int) or self.budget < 1):
            raise ValueError(f"--budget must be an integer >= 1, got {self.budget!r}")
        if not isinstance(self.seed, int) or self.seed < 0:
            raise ValueError(f"--seed must be an integer >= 0, got {self.seed!r}")
        if not (math.isfinite(self.arrival) and self.arrival > 0):
            raise ValueError(f"--arrival must be finite and > 0, got {self.arrival!r}")
        if not (math.isfinite(self.safety) and self.safety >= 0):
            raise ValueError(f"--safety must be finite and >= 0, got {self.safety!r}")
        if not isinstance(self.steps, int) or self.steps < 1:
            raise ValueError(f"bisection steps must be an integer >= 1, got {self.steps!r}")
        if not self.along or not self.across:
            raise ValueError("--starts must give at least one start")
        object.__setattr__(self, "along", tuple(float(v) for v in self.along))
        object.__setattr__(self, "across", tuple(float(v) for v in self.across))

    @property
    def n_starts(self) -> int:
        return len(self.along) * len(self.across)

    @property
    def n_chunks(self) -> int:
        """One chunk per model and start."""
        return len(self.names) * self.n_starts

    def chunk(self, index: int) -> tuple[int, int, int]:
        """``(model, first, stop)`` of chunk ``index``: member ``index`` alone."""
        if not 0 <= index < self.n_chunks:
            raise ValueError(f"chunk index must be in [0, {self.n_chunks}), got {index}")
        return index // self.n_starts, index, index + 1

    def chunk_member_ids(self, index: int) -> range:
        """The member ids chunk ``index`` holds: ``index`` alone."""
        _, first, stop = self.chunk(index)
        return range(first, stop)

    def members(self) -> pd.DataFrame:
        """Every member: ``member``, ``model``, ``along``, ``across``, ``x0``, ``y0``,
        ``theta0``."""
        along, across = np.meshgrid(self.along, self.across, indexing="ij")
        rows = []
        for name in self.names:
            poses = band_starts(name, along.ravel(), across.ravel())
            for a, c, pose in zip(along.ravel(), across.ravel(), poses):
                rows.append((name, a, c, *pose))
        table = pd.DataFrame(rows, columns=["model", "along", "across", "x0", "y0", "theta0"])
        table.insert(0, "member", np.arange(len(table)))
        return table

    def to_dict(self) -> dict[str, Any]:
        document = asdict(self)
        document.pop("names")
        document["models"] = list(self.models)
        document["along"], document["across"] = list(self.along), list(self.across)
        return document

    @classmethod
    def from_dict(cls, document) -> FalsifyConfig:
        """The configuration :meth:`to_dict` wrote (``DIR/study.json``'s ``config``).

        Parameters
        ----------
        document : Mapping
            Its fields; every value is checked as when built.

        Raises
        ------
        ValueError
            For a document that is not a mapping of this configuration's fields.
        """
        known = {f.name for f in fields(cls) if f.init}
        if not isinstance(document, Mapping) or not set(document) <= known:
            extra = sorted(set(document) - known) if isinstance(document, Mapping) else []
            raise ValueError(
                f"not a falsification study's configuration (unknown fields {extra})"
                if extra
                else f"not a falsification study's configuration: {document!r}"
            )
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in document.items()})

    def requirement_of(self, name: str):
        """The requirement on model ``name`` (the leaders' with the ROSbot's footprint)."""
        preset = get_avoidance_preset(name)
        footprint = None if name.startswith("pointmass") else ROSBOT_FOOTPRINT
        return requirement(
            self.requirement, source=preset.source, center=preset.obstacle_center,
            radius=preset.obstacle_radius, footprint=footprint, margin=self.safety,
            arrival=self.arrival,
        )  # fmt: skip

    def model_of(self, member: pd.Series):
        return falsification_model(
            member["model"], member[["x0", "y0", "theta0"]].to_numpy(float),
            channel=self.channel, horizon=self.horizon, backend=self.backend,
        )  # fmt: skip


def _row(config: FalsifyConfig, member: pd.Series) -> dict[str, Any]:
    model = config.model_of(member)
    req = config.requirement_of(member["model"])
    search = {"budget": config.budget, "seed": config.seed}
    low = high = math.nan
    if config.margin:
        margin = noise_margin(model, req, config.bound, steps=config.steps, **search)
        result, evaluations = margin.certificate, margin.evaluations
        low, high = margin.low, margin.high
    else:
        result = falsify(model, req, config.bound, **search)
        evaluations = result.evaluations
    preset = get_avoidance_preset(member["model"])
    footprint = None if isinstance(model, PointMassLoop) else ROSBOT_FOOTPRINT
    poses = result.plant[:, : 2 if footprint is None else 3]
    gap = clearance(poses, preset.obstacle_center, preset.obstacle_radius, footprint)
    final = result.plant[-1, :2] - np.asarray(preset.source)
    return {
        "bound": result.bound,
        "robustness": result.robustness,
        "violated": result.violated,
        "search_robustness": result.search_robustness,
        "evaluations": evaluations,
        "margin_low": low,
        "margin_high": high,
        "min_clearance": float(np.min(gap)),
        "final_distance": float(np.hypot(*final)),
        "termination_cause": result.arc.termination_cause.name,
        "noise": result.noise.ravel().tolist(),
        "noise_channels": result.noise.shape[1],
        "noise_period": result.noise_period,
    }


def run_chunk(config: FalsifyConfig, index: int) -> pd.DataFrame:
    """Chunk ``index``'s table: its member with the result columns."""
    _, first, stop = config.chunk(index)
    members = config.members().iloc[first:stop].reset_index(drop=True)
    rows = [_row(config, member) for _, member in members.iterrows()]
    return pd.concat([members, pd.DataFrame(rows)], axis=1)


def replay_member(config: FalsifyConfig, member: pd.Series):
    """The certificate of a stored member, replayed from its stored noise.

    Parameters
    ----------
    config : FalsifyConfig
        The study (``FalsifyConfig.from_dict`` of ``DIR/study.json``'s ``config``).
    member : pandas.Series
        The member's row of ``DIR/members``.

    Returns
    -------
    robustness : float
    arc : hybrid.HybridArc
    plant : ndarray
    """
    model = config.model_of(member)
    req = config.requirement_of(member["model"])
    noise = np.asarray(member["noise"], dtype=float).reshape(-1, int(member["noise_channels"]))
    if isinstance(model, PointMassLoop):
        arc = model.replay(noise)
        plant = arc.x[:, :2]
        return req.robustness(arc.t, plant), arc, plant
    bound = float(member["bound"])
    values = noise[:, 0] / bound if bound > 0 else np.zeros(len(noise))
    return model.replay(req, bound, values)


def run_falsification(
    config: FalsifyConfig,
    out,
    *,
    resume: bool = False,
    progress: Callable[[int], None] | None = None,
) -> pd.DataFrame:
    """Run ``config`` into the folder ``out``, chunk by chunk; return every member's row.

    Parameters
    ----------
    config : FalsifyConfig
    out : str or pathlib.Path
        The folder (created; refused before any work if it holds anything else).
    resume : bool
        Continue the study ``out`` holds.
    progress : callable, optional
        Called with 1 after each stored chunk.

    Returns
    -------
    pandas.DataFrame
    """
    folder = StudyFolder(out, config, resume=resume, columns=COLUMNS)
    with folder:
        for index in folder.pending():
            folder.write(index, run_chunk(config, index))
            if progress is not None:
                progress(1)
        return folder.table()


def model_band(name: str):
    """Fig. 4-14's band of model ``name`` or of a family (for the CLI's ``--starts``)."""
    if name in FAMILIES:
        name = FAMILIES[name][0]
    return band(name)
