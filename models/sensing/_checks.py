"""Checks of the arrays every sensing function takes: poses and circles (private)."""

from __future__ import annotations

import numpy as np

__all__ = ["check_circles", "check_poses"]


def check_poses(poses) -> np.ndarray:
    """``poses`` as a float array of shape ``(..., 3)`` with finite entries."""
    poses = np.asarray(poses, dtype=float)
    if poses.ndim < 1 or poses.shape[-1] != 3:
        raise ValueError(f"`poses` must have shape (..., 3) = (x, y, theta), got {poses.shape}")
    if not np.isfinite(poses).all():
        bad = poses[~np.isfinite(poses).all(axis=-1)][0]
        raise ValueError(f"`poses` must be finite, got {bad.tolist()}")
    return poses


def check_circles(circles) -> np.ndarray:
    """``circles`` as a float array of shape ``(..., n_circles, 3)``, finite, radii > 0."""
    circles = np.asarray(circles, dtype=float)
    if circles.ndim < 2 or circles.shape[-1] != 3:
        raise ValueError(
            f"`circles` must have shape (n_circles, 3) or (..., n_circles, 3) = (cx, cy, r), "
            f"got {circles.shape}"
        )
    if not np.isfinite(circles).all():
        raise ValueError("`circles` must be finite (cx, cy, r); got a NaN or inf entry")
    if (circles[..., 2] <= 0.0).any():
        r = float(circles[..., 2][circles[..., 2] <= 0.0][0])
        raise ValueError(f"the radii of `circles` must be > 0, got {r!r}")
    return circles
