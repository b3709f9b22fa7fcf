"""What a falsification returns: the worst noise found and its replayed certificate."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hybrid import HybridArc

__all__ = ["Falsification"]


@dataclass(frozen=True)
class Falsification:
    """The worst noise found for one start, and the hybrid arc that certifies it.

    Attributes
    ----------
    robustness : float
        The requirement's robustness on :attr:`arc`, the trajectory
        :func:`hybrid.simulate` gives under :attr:`noise` (never the
        optimiser's own value); negative: violated.
    noise : ndarray, shape (steps, channels)
        The noise, piecewise constant over :attr:`noise_period`, ``|noise| <= bound``.
    noise_period : float
        How long each value is held [s].
    bound : float
        The noise bound ``EPS``.
    arc : hybrid.HybridArc
        The replayed certificate.
    plant : ndarray, shape (len(arc.t), n_plant)
        The plant's states along :attr:`arc` (what the requirement scores).
    search_robustness : float
        The search's best value (on its own discretisation: the samples of the
        lock-step batch, or the shooting grid).
    evaluations : int
        Trajectories the search evaluated (candidates, or shooting solves and replays).
    method : str
        ``"cross-entropy"`` or ``"multiple-shooting"``.
    """

    robustness: float
    noise: np.ndarray
    noise_period: float
    bound: float
    arc: HybridArc
    plant: np.ndarray
    search_robustness: float
    evaluations: int
    method: str

    @property
    def violated(self) -> bool:
        """Whether the certificate violates the requirement (robustness < 0)."""
        return bool(self.robustness < 0.0)
