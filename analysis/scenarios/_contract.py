"""The contract every ``hybridkit run`` scenario keeps.

A scenario states what a run will cost before it starts (:attr:`Scenario.check`
returns a :class:`Workload`, or raises for an option it cannot take) and then
turns :class:`RunOptions` into a :class:`ScenarioResult`: records and figures,
never files. The command line owns everything else (the output folder, its
lock, atomic writing, provenance, progress bars), so every scenario's
``metrics.json`` has one shape::

    {"schema_version": ..., "preset": name, "parameters": {...},
     "runs": [{"seed": ..., "outcome": ..., ...}, ...],
     "summary": {...}, "thesis": {...} or null, "figures": [...],
     "reading": {"name": ..., "values": {...}} or null, "provenance": {...}}

Per-run records share their keys across scenarios where the quantity exists
(``outcome``, ``time_to_source``, ``path_length``, ``convergence``, ...);
later scenarios add keys, never rename them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from analysis.scenarios._reading import ReadingProfile, load_reading
from models.backends import BACKEND_CHOICES

__all__ = ["Progress", "RunOptions", "Scenario", "ScenarioResult", "Workload"]

#: Called by a running scenario with the work just completed, in :attr:`Workload.unit`.
Progress = Callable[[float], None]


@dataclass(frozen=True)
class RunOptions:
    """What the user asked for; ``None`` means the scenario's own default.

    The options of ``hybridkit run``; a scenario refuses those that do not
    apply to it (in its :attr:`Scenario.check`).

    Parameters
    ----------
    runs : int or None
        Number of runs, >= 1.
    seed : int or None
        Seed of the run-to-run variation, >= 0 (numpy's generators take no
        negative seeds).
    model : str or None
        ``"zoh"`` or ``"continuous"`` (see :func:`analysis.seeking.run_preset`).
    engine : str or None
        ``"ensemble"`` or ``"simulate"`` (see :func:`analysis.seeking.run_preset`).
    t_final : float or None
        Horizon of each run [s], finite and > 0 (a scenario may require more).
    sensing : str or None
        How the Chapter 4 leaders detect the obstacle: ``"perfect"``,
        ``"analytic"`` or ``"raycast"`` (see :func:`analysis.avoidance.run_avoidance`).
    tracking : bool or None
        Whether those detections pass the Kalman tracker (``--tracking on|off``).
    animate : str or None
        Also write an animation of a run in this format, ``"gif"`` or ``"mp4"``
        (``--animate [FORMAT]``; scenarios with :attr:`Scenario.animates`
        only). Default None: no animation.
    plant : str or None
        Chapter 3's vehicle: ``"drive"`` (the presets' ROSbot drive with bounded
        accelerations) or ``"kinematic"`` (Eq. 3-1.2 as printed).
    backend : str or None
        The model code: ``"auto"`` (the default, also for None: compiled where
        numba is installed and the scenario has a compiled loop), ``"numpy"`` or
        ``"numba"`` (refused by a scenario without one; see :attr:`Scenario.backends`).
    reading : ReadingProfile or None
        The interpretation choices of Chapters 3-5
        (:class:`~analysis.scenarios.ReadingProfile`); None: the default
        profile, ``calibrated`` (``--reading``).

    Raises
    ------
    ValueError
        If ``runs < 1``, ``seed < 0`` or ``t_final`` is not finite and > 0;
        the message names the command-line flag.

    Examples
    --------
    >>> RunOptions(runs=2, t_final=20.0).runs
    2
    >>> RunOptions(seed=-1)
    Traceback (most recent call last):
    ...
    ValueError: --seed must be an integer >= 0, got -1
    """

    runs: int | None = None
    seed: int | None = None
    model: str | None = None
    engine: str | None = None
    t_final: float | None = None
    sensing: str | None = None
    tracking: bool | None = None
    animate: str | None = None
    plant: str | None = None
    backend: str | None = None
    reading: ReadingProfile | None = None

    def __post_init__(self) -> None:
        if self.runs is not None and self.runs < 1:
            raise ValueError(f"--runs must be an integer >= 1, got {self.runs}")
        if self.seed is not None and self.seed < 0:
            raise ValueError(f"--seed must be an integer >= 0, got {self.seed}")
        if self.t_final is not None and not (self.t_final > 0 and math.isfinite(self.t_final)):
            raise ValueError(f"--t-final must be a finite number > 0 s, got {self.t_final}")
        if self.backend is not None and self.backend not in BACKEND_CHOICES:
            raise ValueError(
                f"--backend must be one of {', '.join(BACKEND_CHOICES)}, got {self.backend!r}"
            )

    def given(self) -> dict[str, Any]:
        """The options the user set (not None), by field name."""
        return {k: v for k, v in vars(self).items() if v is not None}

    @property
    def profile(self) -> ReadingProfile:
        """The reading profile in force: ``reading``, or the default one."""
        return load_reading(self.reading)


@dataclass(frozen=True)
class Workload:
    """What a run will cost, stated by a scenario before it starts.

    Parameters
    ----------
    total : float
        Amount of work, in ``unit``; the length of the progress bar.
    unit : str
        Unit of ``total`` and of the :data:`Progress` calls, e.g. ``"s"``
        (simulated seconds summed over runs).
    memory : int
        Estimated peak memory of the run [bytes], >= 0.
    memory_basis : str
        How ``memory`` was estimated, for the message that refuses a run
        too large for the machine, e.g. ``"10 runs x 12001 samples x 128 bytes"``.

    Examples
    --------
    >>> Workload(total=3000.0, unit="s", memory=10**6, memory_basis="small").unit
    's'
    """

    total: float
    unit: str
    memory: int
    memory_basis: str


@dataclass(frozen=True)
class ScenarioResult:
    """Everything a run produced: the metrics.json content, a table and figures.

    Parameters
    ----------
    preset : str
        Name of the scenario or preset that ran (``"preset"`` in ``metrics.json``).
    parameters : Mapping[str, Any]
        The parameters the runs used.
    runs : list of dict
        One record per run (``seed``, ``outcome``, ...; see the module docstring).
    summary : Mapping[str, Any]
        Aggregates over the runs.
    table : str
        Aligned text that the command line prints.
    thesis : Mapping[str, Any] or None
        The values the thesis reports for the same configuration; default None
        (none reported).
    figures : Mapping[str, matplotlib.figure.Figure or bytes]
        File name (``"fig3-7.png"``) to figure, written as PNG, or to a file's
        content (an animation, ``"fig6-1.gif"``), written as it is; the command
        line writes them beside ``metrics.json``. Default empty.
    backend : str
        The model code that ran, ``"numpy"`` (default) or ``"numba"``; the
        command line records it as ``parameters.backend``.
    reading : ReadingProfile or None
        The reading profile the runs used (``"reading"`` in ``metrics.json``,
        by name and value); None for a scenario it does not concern.
    """

    preset: str
    parameters: Mapping[str, Any]
    runs: list[dict[str, Any]]
    summary: Mapping[str, Any]
    table: str
    thesis: Mapping[str, Any] | None = None
    figures: Mapping[str, Any] = field(default_factory=dict)
    backend: str = "numpy"
    reading: ReadingProfile | None = None


@dataclass(frozen=True)
class Scenario:
    """A named, runnable scenario.

    Parameters
    ----------
    name : str
        Name given to ``hybridkit run``, unique in :data:`analysis.scenarios.SCENARIOS`.
    description : str
        One-line description, printed by ``hybridkit list``.
    check : Callable[[RunOptions], Workload]
        Refuses options the scenario cannot take (``ValueError`` naming the
        flag) and states the cost of the run; does no simulation.
    run : Callable[[RunOptions, Progress or None], ScenarioResult]
        Runs the scenario with the user's options, reporting progress (None: none).
    animates : bool
        It can write an animation (``RunOptions.animate``); default False, and
        the command line refuses ``--animate`` for it.
    backends : tuple of str
        The backends it runs on; default ``("numpy",)``, and the command line
        refuses ``--backend numba`` for it.
    """

    name: str
    description: str
    check: Callable[[RunOptions], Workload]
    run: Callable[[RunOptions, Progress | None], ScenarioResult]
    animates: bool = False
    backends: tuple[str, ...] = ("numpy",)
