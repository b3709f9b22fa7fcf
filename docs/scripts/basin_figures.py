"""Figures and tables of docs/basins.md: line M for the point masses and the 40 Hz leaders.

Run from the repository root (with hybridkit installed, or ``PYTHONPATH=.``):
``python3 docs/scripts/basin_figures.py``. The studies are kept in
``$TMPDIR/hybridkit-docs-basins`` and resumed, so a second run only redraws;
the first takes a few minutes on two cores.
"""

import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from analysis.studies import (
    LocalExecutor,
    StudyConfig,
    get_basin_model,
    line_m_estimate,
    outcome_fractions,
    plot_basin,
    plot_fractions,
    run_study,
    wilson_interval,
)

OUT = Path(__file__).resolve().parents[1] / "figures"
STUDIES = Path(tempfile.gettempdir()) / "hybridkit-docs-basins"
NOISE = (0.0, 0.02, 0.05, 0.1)


def study(model: str, **fields) -> pd.DataFrame:
    """The study of ``model`` (resumed from STUDIES when it is there)."""
    config = StudyConfig(model, region=(4.5, 7.5, 4.5, 7.5), chunk_size=32, **fields)
    return run_study(config, STUDIES / model, resume=True, executor=LocalExecutor(2))


def side_by_side(names, tables, path, title, rows=1):
    cols = -(-len(names) // rows)
    figure, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 5.0 * rows), squeeze=False)
    for ax, name, table in zip(axes.ravel(), names, tables):
        plot_basin(table, get_basin_model(name), ax=ax, title=name)
    figure.suptitle(title)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main() -> None:
    OUT.mkdir(exist_ok=True)
    # the point masses of Poveda et al.: 9 x 9 starts about (6, 6), 10 s
    pointmass = {
        name: study(name, grid=(9, 9), t_final=10.0) for name in ("pointmass-apf", "pointmass-haf")
    }
    side_by_side(
        list(pointmass),
        list(pointmass.values()),
        OUT / "basins_pointmass.png",
        "Point mass: the APF fails exactly on line M, the HAF nowhere",
    )
    # the 40 Hz leaders, barrier at the sensor and at the centre, 11 x 11 starts, 200 s
    leaders = {}
    for name in ("fig4-12", "fig4-13", "fig4-12-centre", "fig4-13-centre"):
        leaders[name] = study(name, grid=(11, 11), noise=NOISE, t_final=200.0)
    noise_free = {name: table[table["noise_std"] == 0.0] for name, table in leaders.items()}
    side_by_side(
        list(noise_free),
        list(noise_free.values()),
        OUT / "basins_leaders.png",
        "40 Hz leaders, no noise: APF and HAF, barrier at the sensor and at the centre",
        rows=2,
    )
    figure, ax = plt.subplots(figsize=(9.0, 4.2))
    plot_fractions(list(noise_free.items()), ax=ax)
    figure.tight_layout()
    figure.savefig(OUT / "basins_fractions.png", dpi=110)
    plt.close(figure)

    rows = []
    for name, table in leaders.items():
        model = get_basin_model(name)
        estimate = line_m_estimate(table, model.source, model.obstacle.center, by=["noise_std"])
        rows.append(estimate.assign(model=name))
    for name, table in pointmass.items():
        model = get_basin_model(name)
        estimate = line_m_estimate(table, model.source, model.obstacle.center, by=["noise_std"])
        rows.append(estimate.assign(model=name))
    estimates = pd.concat(rows, ignore_index=True)
    columns = ["model", "noise_std", "n", "failures", "offset", "width", "spread", "angle_error"]
    print(estimates[columns].round(3).to_string(index=False))
    fractions = pd.concat(
        [outcome_fractions(t, by=["noise_std"]).assign(model=n) for n, t in leaders.items()]
    )
    crashed = fractions[fractions["outcome"] == "crashed"]
    print(crashed[["model", "noise_std", "count", "n", "low", "high"]].round(3).to_string())

    figure, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for name in ("fig4-12-centre", "fig4-13-centre"):
        part = estimates[estimates["model"] == name]
        fraction = (part["failures"] / part["n"]).to_numpy()
        bounds = [wilson_interval(k, n) for k, n in zip(part["failures"], part["n"])]
        low, high = np.array(bounds).T
        left.errorbar(part["noise_std"], fraction, yerr=[fraction - low, high - fraction],
                      marker="o", capsize=3, label=name)  # fmt: skip
        right.plot(part["noise_std"], part["spread"], "o-", label=name)
    left.set_ylim(0.0, 1.0)
    right.set_ylim(0.0, None)
    left.set_xlabel("measurement noise σ")
    left.set_ylabel("fraction of starts that fail (95 % Wilson)")
    right.set_xlabel("measurement noise σ")
    right.set_ylabel("spread of the failures across M [m]")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend()
    figure.suptitle("Barrier at the centre: the failure set about line M against the noise")
    figure.tight_layout()
    figure.savefig(OUT / "basins_noise.png", dpi=110)
    plt.close(figure)


if __name__ == "__main__":
    main()
