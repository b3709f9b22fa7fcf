"""Empirical cross-check: a follower with saturated inputs against a worst-case leader."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from analysis.gains._parameters import GainParameters
from models.formation import Barrier, LeaderTracking, relative_dynamics

__all__ = ["TrackingRun", "simulate_tracking"]

_BOUNDS = ("z_min", "z_max", "psi_min", "psi_max")


@dataclass(frozen=True)
class TrackingRun:
    """One simulated leader-tracking run in relative coordinates.

    Attributes
    ----------
    params : GainParameters
    v_leader : float
        The leader's actual speed.
    t, z, psi, v, omega : ndarray
        Time, distance, bearing and the follower's applied (saturated) inputs.
    exits : dict
        For each bound (``"z_min"``, ``"z_max"``, ``"psi_min"``, ``"psi_max"``)
        the first time it is crossed outwards, or ``None``.
    """

    params: GainParameters
    v_leader: float
    t: NDArray
    z: NDArray
    psi: NDArray
    v: NDArray
    omega: NDArray
    exits: dict[str, float | None]

    @property
    def stayed_inside(self) -> bool:
        """Whether ``z`` and ``psi`` never left their bounds."""
        return all(time is None for time in self.exits.values())

    @property
    def first_exit(self) -> tuple[str, float] | None:
        """``(bound, time)`` of the earliest exit, or ``None``."""
        crossed = [(time, bound) for bound, time in self.exits.items() if time is not None]
        return None if not crossed else min(crossed)[::-1]

    @property
    def saturated_fraction(self) -> float:
        """Fraction of samples at which either input is at its limit."""
        at_limit = (np.abs(self.v) >= self.params.v_F * (1 - 1e-9)) | (
            np.abs(self.omega) >= self.params.omega_F * (1 - 1e-9)
        )
        return float(at_limit.mean())

    def plot(self, axes=None, *, label: str | None = None):
        """Plot ``z`` and ``psi`` against time with their bounds; return the two Axes."""
        import matplotlib.pyplot as plt

        if axes is None:
            _, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
        p = self.params
        for ax, values, name, (low, high) in (
            (axes[0], self.z, "z [m]", (p.z_min, p.z_max)),
            (axes[1], self.psi, "psi [rad]", (p.psi_min, p.psi_max)),
        ):
            (line,) = ax.plot(self.t, values, label=label)
            for bound in (low, high):
                ax.axhline(bound, color="k", ls="--", lw=0.8)
            for bound, time in self.exits.items():
                if time is not None and bound.startswith(name[0]):
                    ax.axvline(time, color=line.get_color(), ls=":", lw=1)
            ax.set_ylabel(name)
        axes[1].set_xlabel("t [s]")
        return axes


def simulate_tracking(
    params: GainParameters,
    *,
    duration: float = 120.0,
    attack: Literal["z", "psi"] = "z",
    v_leader: float | None = None,
    initial: tuple[float, float] | None = None,
    max_step: float = 0.05,
) -> TrackingRun:
    """Simulate Eq. (5-2.3) under the tracking law (5-2.5) against a worst-case leader.

    The follower applies Eq. (5-2.5) with its inputs saturated at
    ``|v| <= v_F``, ``|omega| <= omega_F`` (the saturated ``v`` is fed to
    (5-2.5b)). The leader drives at ``v_leader`` and, at every instant, in
    the direction that pushes one coordinate away from its desired value
    fastest (its heading may change instantly, so no leader with speed
    ``<= v_leader`` pushes that coordinate out faster):

    * ``attack="z"``: relative heading ``theta_j - theta_i - psi = 0`` (drive
      away) while ``z >= z_d``, ``pi`` (drive at the follower) below;
    * ``attack="psi"``: ``+-pi/2`` (cross the line of sight) with the sign of
      ``psi - psi_d``.

    Parameters
    ----------
    params : GainParameters
        Shape, gains, limits; ``params.v_L`` is the speed bound the follower uses.
    duration : float, keyword-only
        Simulated time [s].
    attack : {"z", "psi"}, keyword-only
        Which coordinate the worst-case leader pushes out.
    v_leader : float, keyword-only
        The leader's actual speed; defaults to ``params.v_L`` (the bound).
    initial : (z, psi), keyword-only
        Initial relative position; defaults to the desired ``(z_d, psi_d)``.
    max_step : float, keyword-only
        Largest integrator step [s].

    Returns
    -------
    TrackingRun
    """
    if attack not in ("z", "psi"):
        raise ValueError(f"attack must be 'z' or 'psi', got {attack!r}")
    v_l = params.v_L if v_leader is None else float(v_leader)
    law = LeaderTracking(
        Barrier(params.z_d, params.z_min, params.z_max, params.beta_z),
        Barrier(params.psi_d, params.psi_min, params.psi_max, params.beta_psi),
        k_z=params.k_z,
        k_psi=params.k_psi,
        delta_z=params.delta_z,
        delta_psi=params.delta_psi,
        v_leader=params.v_L,
    )

    def inputs(z: NDArray, psi: NDArray) -> tuple[NDArray, NDArray]:
        v = np.clip(law.forward_velocity(z, psi), -params.v_F, params.v_F)
        omega = np.clip(law.angular_velocity(z, psi, v), -params.omega_F, params.omega_F)
        return v, omega

    def rhs(_t: float, x: NDArray) -> NDArray:
        z, psi = x
        v, omega = inputs(z, psi)
        if attack == "z":
            alpha = np.where(law.barrier_z.gradient(z) >= 0, 0.0, np.pi)
        else:
            alpha = np.where(law.barrier_psi.gradient(psi) >= 0, np.pi / 2, -np.pi / 2)
        return np.array(relative_dynamics(z, psi, alpha + psi, v, omega, v_l))

    def crossing(index: int, bound: float, sign: float):
        def event(_t: float, x: NDArray) -> float:
            return sign * (x[index] - bound)

        event.direction = -1.0
        return event

    events = [
        crossing(0, params.z_min, 1.0),
        crossing(0, params.z_max, -1.0),
        crossing(1, params.psi_min, 1.0),
        crossing(1, params.psi_max, -1.0),
    ]
    collapse = crossing(0, 1e-3 * params.z_min, 1.0)
    collapse.terminal = True
    x0 = (params.z_d, params.psi_d) if initial is None else initial
    sol = solve_ivp(
        rhs,
        (0.0, duration),
        np.asarray(x0, dtype=float),
        events=[*events, collapse],
        max_step=max_step,
        rtol=1e-8,
        atol=1e-10,
        dense_output=True,
    )
    if sol.status < 0:  # pragma: no cover - integrator failure is reported, not hidden
        raise RuntimeError(f"solve_ivp failed: {sol.message}")
    t = np.linspace(0.0, sol.t[-1], 2001)
    z, psi = sol.sol(t)
    v, omega = inputs(z, psi)
    exits = {
        bound: (float(times[0]) if times.size else None)
        for bound, times in zip(_BOUNDS, sol.t_events[:4], strict=True)
    }
    return TrackingRun(params, v_l, t, z, psi, v, omega, exits)
