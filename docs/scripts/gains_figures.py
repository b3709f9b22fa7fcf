"""Figures of docs/gains.md: feasible region and the simulation cross-check.

Run from the repository root: ``python3 docs/scripts/gains_figures.py``.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from analysis.gains import (
    admissible_range,
    feasible_region,
    load_parameters,
    max_leader_speed,
    simulate_tracking,
)

OUT = Path(__file__).resolve().parents[1] / "figures"


def main() -> None:
    OUT.mkdir(exist_ok=True)
    p = load_parameters("tableC-1")
    region = feasible_region(
        p, "k_z", np.geomspace(1e-3, 0.05, 200), "v_L", np.linspace(0.0, 0.2, 200)
    )
    ax = region.plot()
    ax.set_title("Table C-1: feasible (green) over k_z and v_L")
    ax.figure.tight_layout()
    ax.figure.savefig(OUT / "gains_feasible_kz_vL.png", dpi=110)
    plt.close(ax.figure)

    fast = p.replace(v_L=max_leader_speed(p).upper)
    k_z, k_psi = admissible_range(fast, "k_z").lower, admissible_range(fast, "k_psi").lower
    fig, axes = plt.subplots(2, 2, figsize=(11, 5.5), sharex=True)
    for column, (attack, cases) in enumerate(
        {
            "z": {
                "k_z = 1.02 k_z,min (inside)": fast.replace(k_z=1.02 * k_z),
                "k_z = k_z,min / 10 (outside)": fast.replace(k_z=k_z / 10),
            },
            "psi": {
                "delta_psi = 0.1 (inside)": fast.replace(k_psi=1.02 * k_psi),
                "delta_psi = 1.0 (outside)": fast.replace(k_psi=1.02 * k_psi, delta_psi=1.0),
            },
        }.items()
    ):
        for label, params in cases.items():
            run = simulate_tracking(params, attack=attack, duration=60.0)
            run.plot(axes[:, column], label=label)
        axes[0, column].set_title(f"worst-case leader pushing {attack}, v_L = {fast.v_L:.4f}")
        axes[0, column].legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(OUT / "gains_crosscheck.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
