"""What a basin study is: a model, a sampling of starts, sweeps and noise seeds.

A :class:`StudyConfig` is checked when built (every error names the option
and the value, before any work) and expands into one table of members
(:meth:`StudyConfig.members`) in a fixed order: sweep point (noise level x
swept parameter values, the last varying fastest), then start, then repeat.
A chunk is a run of consecutive members of one sweep point (one system, so
one batch of the ensemble engine), numbered from 0 in that order.

Random numbers (``numpy.random.SeedSequence(seed).spawn(2)``, as the presets
of :mod:`models.presets` use them): the first child draws the random starts;
the second is the root of the measurement noise, whose stream ``s`` (a
:class:`hybrid.MemberStreams` index) belongs to start ``s // repeats``,
repeat ``s % repeats`` of every sweep point. The same start and repeat
therefore see the same standard-normal draws at every noise level and
parameter value (common random numbers), and a member's noise depends only
on the seed and its stream, never on the chunking or the workers.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from analysis.avoidance import SENSING_MODELS
from analysis.scenarios import ReadingProfile
from models.backends import BACKEND_CHOICES

__all__ = ["BACKENDS", "SAMPLINGS", "SENSINGS", "StudyConfig"]

#: How starts are laid out: a grid over the region or seeded uniform samples in it.
SAMPLINGS = ("grid", "random")
#: The backends of the model code, and ``"auto"`` (:func:`models.backends.resolve_backend`).
BACKENDS = BACKEND_CHOICES
#: How a 40 Hz leader learns of the obstacle (:class:`models.sensing.Sensing`'s models).
SENSINGS = SENSING_MODELS


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def _number(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a number, got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class StudyConfig:
    """A basin study, validated when built; its dictionary form is what a study folder stores.

    Parameters
    ----------
    model : str
        A basin model (:func:`analysis.studies.basin_models`); checked by
        :func:`analysis.studies.check_study`, which knows the models.
    region : (float, float, float, float)
        ``(x_min, x_max, y_min, y_max)`` of the starts [m] in ``frame``,
        ``x_min <= x_max``, ``y_min <= y_max``.
    frame : (float, float, float)
        ``(ox, oy, angle)``: the region's coordinates are along and across the
        direction ``angle`` [rad] from the point ``(ox, oy)``; a start at ``(a, c)``
        is at ``o + a u + c n`` with ``u = (cos angle, sin angle)``, ``n`` ``u``
        turned by +90 degrees. Default ``(0, 0, 0)``: the world's coordinates.
        (Fig. 4-14's green region is a band along line M from the obstacle's
        centre: :func:`analysis.studies.basin_models`.)
    sampling : {"grid", "random"}
        ``"grid"``: ``grid[0] x grid[1]`` points spanning the region (a
        single point in an axis sits at its middle), each with ``headings``
        headings; ``"random"``: ``samples`` starts uniform in the region with
        headings uniform in ``[-pi, pi)`` (Fig. 4-14's sampling: the first
        coordinate, the second and the heading drawn in turn, ``samples`` each,
        as :meth:`models.avoidance.AvoidancePreset.initial_poses` draws them).
    grid : (int, int)
        Points along x and y, each >= 1 (``"grid"`` only).
    headings : int
        Headings per grid point, >= 1: one is the heading towards the source
        (the presets' start); ``K`` are that heading plus ``2 pi k / K``,
        ``k = 0 .. K-1``, wrapped to ``[-pi, pi)``.
    samples : int
        Random starts, >= 1 (``"random"`` only).
    seed : int
        Seed of the random starts and of the noise, >= 0.
    noise : tuple of float
        Measurement-noise standard deviations, each >= 0: one sweep axis.
    repeats : int
        Noise seeds per start and sweep point, >= 1.
    sweep : tuple of (str, tuple of float)
        Model parameters and the values each takes; the sweep is their
        product (with ``noise``). Names must be unique.
    t_final : float
        Horizon of every member [s], finite and > 0.
    chunk_size : int
        Members per chunk, >= 1.
    backend : {"auto", "numpy", "numba"}
        The model code's backend (``"numba"``: the compiled HAF leader of
        :func:`models.avoidance.haf_zoh_leader`, and the analytic scan's compiled
        walk, for the models that have it); ``"auto"`` (``hybridkit basin``'s
        default) is ``"numba"`` where numba is installed and the model has it,
        resolved before the study folder stores it. Default ``"numpy"``: a study
        folder holds a resolved backend, and one made with an explicit config
        must resume with the same.
    sensing : {"perfect", "analytic", "raycast"} or None
        How the 40 Hz leaders detect the obstacle (the RPLIDAR A2 at 10 Hz with
        its range noise, and the circle fit of Eq. 4-2.4; :class:`models.sensing.Sensing`);
        None: the model's default (:func:`analysis.studies.run_study` stores
        it), and the only value for a model that senses nothing.
    tracking : bool or None
        Whether the detections pass the Kalman tracker of the obstacle_detector
        pipeline (:class:`models.sensing.CircleTracker`), as ``hybridkit run
        --tracking on|off``; None: on where the model senses (stored like
        ``sensing``), and the only value for a model that senses nothing.
    reading : ReadingProfile or None
        The reading profile the leaders' laws run under
        (:class:`analysis.scenarios.ReadingProfile`, ``hybridkit basin --reading``);
        None (default): the presets' own parameters. Stored in ``study.json`` by
        name and value.

    Examples
    --------
    >>> config = StudyConfig("fig3-8", region=(-1.0, 1.0, -1.0, 1.0), grid=(3, 2), headings=2)
    >>> config.n_members, config.n_chunks
    (12, 1)
    >>> StudyConfig("fig3-8", region=(0.0, 1.0, 0.0, 1.0), noise=(-0.1,))
    Traceback (most recent call last):
    ...
    ValueError: noise levels must be >= 0, got -0.1
    """

    model: str
    region: tuple[float, float, float, float]
    frame: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sampling: str = "grid"
    grid: tuple[int, int] = (11, 11)
    headings: int = 1
    samples: int = 100
    seed: int = 2020
    noise: tuple[float, ...] = (0.0,)
    repeats: int = 1
    sweep: tuple[tuple[str, tuple[float, ...]], ...] = ()
    t_final: float = 300.0
    chunk_size: int = 256
    backend: str = "numpy"
    sensing: str | None = None
    tracking: bool | None = None
    reading: ReadingProfile | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.model, str) or not self.model:
            raise ValueError(f"model must name a basin model, got {self.model!r}")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {self.backend!r}")
        if self.sensing is not None and self.sensing not in SENSINGS:
            raise ValueError(f"sensing must be one of {SENSINGS} or None, got {self.sensing!r}")
        if self.tracking is not None and not isinstance(self.tracking, bool):
            raise ValueError(f"tracking must be True, False or None, got {self.tracking!r}")
        if self.reading is not None and not isinstance(self.reading, ReadingProfile):
            raise ValueError(f"reading must be a ReadingProfile or None, got {self.reading!r}")
        if self.sampling not in SAMPLINGS:
            raise ValueError(f"sampling must be one of {SAMPLINGS}, got {self.sampling!r}")
        region = tuple(self.region)
        if len(region) != 4:
            raise ValueError(f"region must be (x_min, x_max, y_min, y_max), got {self.region!r}")
        region = tuple(_number("region", v) for v in region)
        if region[0] > region[1] or region[2] > region[3]:
            raise ValueError(
                f"region must have x_min <= x_max and y_min <= y_max, got {self.region!r}"
            )
        object.__setattr__(self, "region", region)
        frame = tuple(self.frame)
        if len(frame) != 3:
            raise ValueError(f"frame must be (ox, oy, angle), got {self.frame!r}")
        object.__setattr__(self, "frame", tuple(_number("frame", v) for v in frame))
        grid = tuple(self.grid)
        if len(grid) != 2:
            raise ValueError(f"grid must be (NX, NY), got {self.grid!r}")
        object.__setattr__(self, "grid", tuple(_count("grid", n) for n in grid))
        for name in ("headings", "samples", "repeats", "chunk_size"):
            object.__setattr__(self, name, _count(name, getattr(self, name)))
        if self.sampling == "random" and self.headings != 1:
            raise ValueError(
                f"headings apply to a grid; random starts draw their headings "
                f"uniformly in [-pi, pi), got headings={self.headings}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)):
            raise ValueError(f"seed must be an integer >= 0, got {self.seed!r}")
        if not 0 <= self.seed < 2**63:
            raise ValueError(f"seed must be an integer from 0 to 2**63 - 1, got {self.seed!r}")
        noise = tuple(_number("noise levels", v) for v in self.noise)
        if not noise:
            raise ValueError("noise must give at least one level (0 for none), got ()")
        if min(noise) < 0:
            raise ValueError(f"noise levels must be >= 0, got {min(noise):g}")
        object.__setattr__(self, "noise", noise)
        sweep = []
        for entry in self.sweep:
            name, values = entry
            if not isinstance(name, str) or not name:
                raise ValueError(f"sweep names must be parameter names, got {name!r}")
            values = tuple(_number(f"sweep {name}", v) for v in values)
            if not values:
                raise ValueError(f"sweep {name} must give at least one value, got ()")
            sweep.append((name, values))
        names = [name for name, _ in sweep]
        if len(set(names)) != len(names):
            raise ValueError(f"sweep names must be unique, got {names}")
        object.__setattr__(self, "sweep", tuple(sweep))
        t_final = _number("t_final", self.t_final)
        if not t_final > 0:
            raise ValueError(f"t_final must be > 0 s, got {self.t_final!r}")
        object.__setattr__(self, "t_final", t_final)

    # -- sizes -------------------------------------------------------------------------

    @property
    def n_starts(self) -> int:
        """Starts per sweep point: grid points x headings, or samples."""
        if self.sampling == "grid":
            return self.grid[0] * self.grid[1] * self.headings
        return self.samples

    @property
    def points(self) -> list[dict[str, float]]:
        """The sweep points in order: ``{"noise_std": ..., <swept name>: ...}``."""
        names = ["noise_std", *(name for name, _ in self.sweep)]
        axes = [self.noise, *(values for _, values in self.sweep)]
        return [dict(zip(names, combo)) for combo in itertools.product(*axes)]

    @property
    def members_per_point(self) -> int:
        return self.n_starts * self.repeats

    @property
    def n_members(self) -> int:
        return len(self.points) * self.members_per_point

    @property
    def chunks_per_point(self) -> int:
        return -(-self.members_per_point // self.chunk_size)

    @property
    def n_chunks(self) -> int:
        return len(self.points) * self.chunks_per_point

    def chunk(self, index: int) -> tuple[int, int, int]:
        """``(point, first, stop)``: chunk ``index``'s sweep point and its members'
        stream indices ``first .. stop - 1`` within that point."""
        if not 0 <= index < self.n_chunks:
            raise ValueError(f"chunk index must be in [0, {self.n_chunks}), got {index}")
        point, k = divmod(index, self.chunks_per_point)
        first = k * self.chunk_size
        return point, first, min(first + self.chunk_size, self.members_per_point)

    def chunk_member_ids(self, index: int) -> range:
        """The member ids chunk ``index`` holds, in order (its ``member`` column)."""
        point, first, stop = self.chunk(index)
        offset = point * self.members_per_point
        return range(offset + first, offset + stop)

    # -- members -----------------------------------------------------------------------

    def seeds(self) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
        """The seeds of the random starts and of the noise (module docstring)."""
        starts, noise = np.random.SeedSequence(self.seed).spawn(2)
        return starts, noise

    def starts(self, source: Sequence[float]) -> np.ndarray:
        """The starts ``(x0, y0, theta0)``, shape ``(n_starts, 3)``.

        Parameters
        ----------
        source : (float, float)
            The source, towards which a grid point's first heading points.
        """
        x_min, x_max, y_min, y_max = self.region
        if self.sampling == "random":
            rng = np.random.default_rng(self.seeds()[0])
            a = rng.uniform(x_min, x_max, size=self.samples)
            c = rng.uniform(y_min, y_max, size=self.samples)
            theta = rng.uniform(-np.pi, np.pi, size=self.samples)
            return np.column_stack([self._world(a, c), theta])

        def axis(lo, hi, n):
            return np.array([(lo + hi) / 2.0]) if n == 1 else np.linspace(lo, hi, n)

        yy, xx = np.meshgrid(axis(y_min, y_max, self.grid[1]), axis(x_min, x_max, self.grid[0]))
        a, c = np.repeat(xx.ravel(), self.headings), np.repeat(yy.ravel(), self.headings)
        x, y = self._world(a, c).T
        towards = np.arctan2(source[1] - y, source[0] - x)
        turn = np.tile(2.0 * np.pi * np.arange(self.headings) / self.headings, xx.size)
        return np.column_stack([x, y, np.mod(towards + turn + np.pi, 2.0 * np.pi) - np.pi])

    def _world(self, a: np.ndarray, c: np.ndarray) -> np.ndarray:
        """World ``(x, y)`` of the region's coordinates ``(a, c)``, shape ``(n, 2)``."""
        ox, oy, angle = self.frame
        if angle == 0.0:
            return np.column_stack([ox + a, oy + c])
        u = np.array([math.cos(angle), math.sin(angle)])
        n = np.array([-math.sin(angle), math.cos(angle)])
        return np.array([ox, oy]) + a[:, None] * u + c[:, None] * n

    def members(self, source: Sequence[float]) -> pd.DataFrame:
        """One row per member, in member order: ``member``, ``chunk``, ``point``,
        ``stream``, ``start``, ``repeat``, ``x0``, ``y0``, ``theta0``,
        ``noise_std`` and one column per swept parameter.

        Parameters
        ----------
        source : (float, float)
            The model's source (for the headings of a grid).

        Returns
        -------
        pandas.DataFrame

        Examples
        --------
        >>> c = StudyConfig("m", region=(0.0, 2.0, 0.0, 0.0), grid=(2, 1), repeats=2,
        ...                 noise=(0.0, 0.1), chunk_size=3)
        >>> c.members((0.0, 0.0))[["member", "chunk", "stream", "x0", "noise_std"]]
           member  chunk  stream   x0  noise_std
        0       0      0       0  0.0        0.0
        1       1      0       1  0.0        0.0
        2       2      0       2  2.0        0.0
        3       3      1       3  2.0        0.0
        4       4      2       0  0.0        0.1
        5       5      2       1  0.0        0.1
        6       6      2       2  2.0        0.1
        7       7      3       3  2.0        0.1
        """
        starts = self.starts(source)
        stream = np.arange(self.members_per_point)
        frames = [self._rows(p, stream, starts) for p in range(len(self.points))]
        return pd.concat(frames, ignore_index=True)

    def chunk_members(self, index: int, source: Sequence[float]) -> pd.DataFrame:
        """The rows of :meth:`members` that chunk ``index`` holds (built alone).

        Examples
        --------
        >>> c = StudyConfig("m", region=(0.0, 1.0, 0.0, 1.0), grid=(2, 2), chunk_size=3)
        >>> every = c.members((0.0, 0.0))
        >>> c.chunk_members(1, (0.0, 0.0)).equals(every.iloc[3:].reset_index(drop=True))
        True
        """
        point, first, stop = self.chunk(index)
        return self._rows(point, np.arange(first, stop), self.starts(source))

    def _rows(self, point: int, stream: np.ndarray, starts: np.ndarray) -> pd.DataFrame:
        start = stream // self.repeats
        frame = {
            "member": point * self.members_per_point + stream,
            # the same quotient (stream < members_per_point), in numpy's integers for any size
            "chunk": point * self.chunks_per_point
            + stream // min(self.chunk_size, self.members_per_point),
            "point": np.full(stream.size, point),
            "stream": stream,
            "start": start,
            "repeat": stream % self.repeats,
            "x0": starts[start, 0],
            "y0": starts[start, 1],
            "theta0": starts[start, 2],
        }
        values = self.points[point]
        frame.update({name: np.full(stream.size, value) for name, value in values.items()})
        return pd.DataFrame(frame)

    # -- storage -----------------------------------------------------------------------

    def to_dict(self) -> dict[str, Any]:
        """The configuration as JSON-ready values (lists for tuples).

        Examples
        --------
        >>> c = StudyConfig("m", region=(0.0, 1.0, 0.0, 1.0), sweep=(("c", (40.0, 80.0)),))
        >>> StudyConfig.from_dict(c.to_dict()) == c
        True
        """
        return {
            "model": self.model,
            "region": list(self.region),
            "frame": list(self.frame),
            "sampling": self.sampling,
            "grid": list(self.grid),
            "headings": self.headings,
            "samples": self.samples,
            "seed": self.seed,
            "noise": list(self.noise),
            "repeats": self.repeats,
            "sweep": [[name, list(values)] for name, values in self.sweep],
            "t_final": self.t_final,
            "chunk_size": self.chunk_size,
            "backend": self.backend,
            "sensing": self.sensing,
            "tracking": self.tracking,
            # written only when given, so the studies stored before profiles still resume
            **({} if self.reading is None else {"reading": self.reading.record()}),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> StudyConfig:
        """The configuration that :meth:`to_dict` wrote."""
        data = dict(data)
        data["sweep"] = tuple((name, tuple(values)) for name, values in data.get("sweep", ()))
        for key in ("region", "frame", "grid", "noise"):
            if key in data:
                data[key] = tuple(data[key])
        reading = data.get("reading")
        if isinstance(reading, Mapping):
            data["reading"] = ReadingProfile(name=reading.get("name"), **reading.get("values", {}))
        return cls(**data)
