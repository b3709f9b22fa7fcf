"""Figure and table of docs/studies.md: Fig. 3-8's seeker from a grid of starting points.

Run from the repository root (with hybridkit installed, or ``PYTHONPATH=.``):
``python3 docs/scripts/study_figures.py``. Takes a few seconds.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from hybrid import simulate_ensemble
from models.presets import get_preset
from models.seeker import zoh_controller_state, zoh_seeker

OUT = Path(__file__).resolve().parents[1] / "figures"


def study():
    """The study exactly as docs/studies.md shows it; returns the per-member table."""
    params = get_preset("fig3-8").params
    source = np.asarray(params.field.source)
    rng = np.random.default_rng(7)  # the seed of the initial headings
    grid = np.linspace(-5.0, 5.0, 41)
    x0, y0 = np.meshgrid(grid, grid)
    poses = np.column_stack([x0.ravel(), y0.ravel(), rng.uniform(-np.pi, np.pi, x0.size)])
    arrival = np.full(len(poses), np.nan)

    def first_arrival(k, t, xp, xc, members):
        """Called at every sample with the running members' states."""
        inside = np.hypot(xp[:, 0] - source[0], xp[:, 1] - source[1]) < 0.1
        new = members[inside & np.isnan(arrival[members])]
        arrival[new] = t

    loop = zoh_seeker(params)
    run = simulate_ensemble(
        loop,
        poses,
        zoh_controller_state(poses, params),
        n_samples=round(400.0 / params.T),
        record_every=None,
        observe=first_arrival,
    )
    return run.to_dataframe().assign(
        x0=poses[:, 0],
        y0=poses[:, 1],
        theta0=poses[:, 2],
        distance0=np.hypot(poses[:, 0] - source[0], poses[:, 1] - source[1]),
        arrival=arrival,
    )


def main() -> None:
    table = study()
    arrived = table["arrival"].notna()
    print(f"{arrived.sum()} of {len(table)} starts reach 0.1 m within 400 s")
    typical = table.groupby(np.round(table["distance0"] * 4))["arrival"].transform("median")
    dash = table["arrival"] < 0.6 * typical
    facing_away = np.cos(table["theta0"] - np.arctan2(-table["y0"], -table["x0"])) < 0
    print(
        f"{dash.sum()} arrive in under 60 % of the usual time for their distance; nearest "
        f"start {table['distance0'][dash].min():.2f} m, {facing_away[dash].sum()} facing away"
    )
    usual = table[~dash & (table["distance0"] > 1.0)]
    speed = usual["distance0"] / usual["arrival"]
    print(
        f"the others, from beyond 1 m: approach speed {speed.min():.3f}-{speed.max():.3f} m/s, "
        f"median {speed.median():.3f}"
    )

    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    arrival_map = table.pivot(index="y0", columns="x0", values="arrival")
    image = left.pcolormesh(
        arrival_map.columns, arrival_map.index, arrival_map.to_numpy(), shading="nearest"
    )
    fig.colorbar(image, ax=left, label="time to reach 0.1 m [s]")
    left.plot(0.0, 0.0, "w*", markersize=12)
    left.set(xlabel="x0 [m]", ylabel="y0 [m]", aspect="equal", title="(a) time to source")
    heading_error = table["theta0"] - np.arctan2(-table["y0"], -table["x0"])
    points = right.scatter(
        table["distance0"], table["arrival"], s=6, c=np.cos(heading_error), cmap="coolwarm"
    )
    fig.colorbar(points, ax=right, label="cos of the initial heading error")
    right.set(
        xlabel="initial distance to the source [m]",
        ylabel="time to reach 0.1 m [s]",
        title="(b) time to source against initial distance",
    )
    fig.savefig(OUT / "study_arrival.png", dpi=100, bbox_inches="tight")
    print(f"wrote {OUT / 'study_arrival.png'}")


if __name__ == "__main__":
    main()
