"""One entry point for detected objects: ray casting, the analytic model, or perfect sensing."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from models.sensing._analytic import BACKENDS, analytic_detections
from models.sensing._detections import perfect_detections
from models.sensing._extraction import Extraction
from models.sensing._lidar import RPLIDAR_A2, Lidar
from models.sensing._tracking import CircleTracker

__all__ = ["Sensing"]

_MODELS = ("raycast", "analytic", "perfect")


@dataclass(frozen=True)
class Sensing:
    """How a robot learns of the circles around it.

    Parameters
    ----------
    lidar : Lidar
        The scanner (default :data:`RPLIDAR_A2`).
    model : {"raycast", "analytic", "perfect"}
        ``"raycast"``: scan every ray (:meth:`Lidar.scan`) and extract circles
        (:meth:`Extraction.extract`), the thesis's pipeline; ``"analytic"``:
        the same detections in closed form per circle
        (:func:`analytic_detections`), for large batches; ``"perfect"``: the
        true circles in range (:func:`perfect_detections`).
    extraction : Extraction
        Extraction parameters (not used by ``"perfect"``).
    backend : {"numpy", "numba"}
        The analytic model's backend (see :func:`analytic_detections`), and
        that of the tracker's ticks in the 40 Hz leaders (the same bits on
        either); ``"numba"`` needs the extra ``hybridkit[numba]``. The scan of
        the other models ignores it.
    tracking : CircleTracker, optional
        The obstacle_detector's Kalman tracker (Section 4-2-1; the thesis's
        ``R = 1``, ``Q = 0.01``, rate variance 0.1 at 100 Hz is
        ``CircleTracker()``) through which a closed loop passes the detections,
        or None (default) for the raw detections. :meth:`detect` is one scan
        and does not track; the 40 Hz avoidance leaders hold the track in their
        controller state (:mod:`models.avoidance`).

    Examples
    --------
    >>> sensing = Sensing(model="analytic")
    >>> sensing.detect([6.0, 6.0, 0.0], [[3.0, 3.0, 0.5]]).round(3)
    array([[-3.016, -3.016,  0.511]])
    >>> Sensing(model="perfect").detect([6.0, 6.0, 0.0], [[3.0, 3.0, 0.5]])
    array([[-3. , -3. ,  0.5]])
    """

    lidar: Lidar = RPLIDAR_A2
    model: str = "raycast"
    extraction: Extraction = field(default_factory=Extraction)
    backend: str = "numpy"
    tracking: CircleTracker | None = None

    def __post_init__(self):
        if not isinstance(self.lidar, Lidar):
            raise TypeError(f"`lidar` must be a Lidar, got {type(self.lidar).__name__}")
        if self.model not in _MODELS:
            raise ValueError(f"`model` must be one of {_MODELS}, got {self.model!r}")
        if not isinstance(self.extraction, Extraction):
            raise TypeError(
                f"`extraction` must be an Extraction, got {type(self.extraction).__name__}"
            )
        if self.backend not in BACKENDS:
            raise ValueError(f"`backend` must be one of {BACKENDS}, got {self.backend!r}")
        if self.tracking is not None and not isinstance(self.tracking, CircleTracker):
            raise TypeError(
                f"`tracking` must be a CircleTracker or None, got {type(self.tracking).__name__}"
            )

    def detect(self, poses, circles, *, rng: np.random.Generator | None = None) -> np.ndarray:
        """Detections ``(..., n_slots, 3)`` in the robot frame (layout: :mod:`models.sensing`).

        Parameters
        ----------
        poses : array_like, shape (..., 3)
            Robot poses ``(x, y, theta)`` in the world frame.
        circles : array_like, shape (n_circles, 3) or (..., n_circles, 3)
            World-frame circles (obstacles, other robots).
        rng : numpy.random.Generator, optional
            Range noise (``"raycast"``, ``"analytic"``); none without it.
        """
        if self.model == "raycast":
            return self.extraction.extract(self.lidar, self.lidar.scan(poses, circles, rng=rng))
        if self.model == "analytic":
            return analytic_detections(
                self.lidar, poses, circles, extraction=self.extraction, rng=rng,
                backend=self.backend,
            )  # fmt: skip
        return perfect_detections(self.lidar, poses, circles)
