"""A linear sampled loop with a known worst case: ``x_{k+1} = A x_k + b n_k``, bounded ``n``."""

import numpy as np

from analysis.robustness import Requirement, SampledLoop
from hybrid import SampledDataSystem

PERIOD = 0.1
A = 0.9 * np.array([[np.cos(1.0), -np.sin(1.0)], [np.sin(1.0), np.cos(1.0)]])
B = np.array([1.0, 0.0])
#: The half-plane ``a . x(T) >= c`` the requirement asks for.
NORMAL, OFFSET = np.array([0.0, 1.0]), -0.2


def loop(samples: int, x0=(1.0, 0.0)) -> SampledLoop:
    """The plant ``x' = u`` held over ``T``, the controller ``u = ((A - I) y + b n) / T``."""

    def build(noise, bound):
        def controller(xc, y, t, k):
            n = noise.normal(0.0, bound, size=y.shape[:-1]) if bound > 0 else 0.0 * y[..., 0]
            u = (y @ (A - np.eye(2)).T + np.multiply.outer(n, B)) / PERIOD
            return xc, u

        return SampledDataSystem(
            lambda xp, u, t: u, controller, PERIOD, 2, 0, 2,
            plant_solution=lambda xp, u, t, dt: xp + dt * u,
        )  # fmt: skip

    return SampledLoop(build, list(x0), [], horizon=samples * PERIOD)


def half_plane() -> Requirement:
    return Requirement("a.x(T) >= c", final=lambda t, xp: xp[..., :2] @ NORMAL - OFFSET)


def worst_case(samples: int, bound: float, x0=(1.0, 0.0)) -> tuple[float, np.ndarray]:
    """The analytic minimum of ``a . x_N - c`` over ``|n_k| <= bound``, and the bang-bang
    noise that attains it: ``n_k = -bound sign(a . A^(N-1-k) b)``."""
    gains = np.array([NORMAL @ np.linalg.matrix_power(A, samples - 1 - k) @ B
                      for k in range(samples)])  # fmt: skip
    free = NORMAL @ np.linalg.matrix_power(A, samples) @ np.asarray(x0) - OFFSET
    return free - bound * np.abs(gains).sum(), -bound * np.sign(gains)
