"""Calibration of the Chapter 3 implementation details against Appendix A (docs/source-seeking.md).

The thesis leaves open how its 40 Hz loop was implemented and how the Gazebo
ROSbot followed its commands. Each open detail is a model option
(``models.source_seeking``, ``models.unicycle``, ``models.drive``,
``models.seeker``); each *candidate* below is one reading of them. For every
candidate the script

1. runs every Chapter 3 preset (the 11 tabled figures and the 6 inferred
   ones, 10 runs each, 300 s, the presets' initial headings) over a grid of
   the candidate's continuous parameters, all in one lock-step batch per
   sensor (``zoh_seeker(..., vary=...)``);
2. fits the continuous parameters by least squares on the grid: the residual
   of a tabled figure is the mean time to source over its 10 runs, a run that
   does not arrive counting as the 300 s horizon (the thesis's A-1 reports
   300 s), minus the thesis's value;
3. prints the fit, the residual per figure and the direction of every
   single-parameter trend of Sections 3-3/3-4 beside the thesis's.

Then, for the chosen default, it reports the thesis-way metrics
(``analysis.seeking.thesis_way_metrics``) and the run-to-run variation as a distribution
over seeds, and writes docs/figures/calibration_residuals.png.

Run from the repository root: ``PYTHONPATH=. python3 docs/scripts/calibrate_chapter3.py``
(about two minutes of CPU time on one core; it prints its wall-clock time).
"""

from __future__ import annotations

import dataclasses
import itertools
import time
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np

from analysis.metrics import path_consistency
from analysis.seeking import thesis_way_metrics
from hybrid import simulate_ensemble
from models.drive import Drive
from models.presets import get_preset
from models.seeker import zoh_controller_state, zoh_seeker
from models.unicycle import UnicycleLimits

OUT = Path(__file__).resolve().parents[1] / "figures"
HORIZON = 300.0
RUNS = 10
TUNING = ("omega", "h", "c", "alpha", "R", "b", "V_c")
#: Figures with a printed performance table (Fig. 3-7's is A-2's).
TABLED = (
    "fig3-7",
    "figA-1",
    "figA-2",
    "figA-4",
    "figA-6",
    "figA-7",
    "figA-8",
    "figA-10",
    "figA-12",
    "figA-14",
    "figA-15",
)
SIMULATED = {
    "fixed": (
        "figA-1",
        "figA-2",
        "figA-3",
        "figA-4",
        "figA-5",
        "figA-6",
        "figA-7",
        "figA-8",
        "figA-9",
        "figA-10",
        "figA-11",
    ),
    "oscillating": ("figA-12", "figA-13", "figA-14", "figA-15", "fig3-8"),
}
SAME_AS = {"fig3-7": "figA-2"}  # identical tables: one simulation serves both
#: Single-parameter trends of Sections 3-3/3-4: (label, reference, changed, thesis's direction).
#: "faster"/"slower" is the time to source; from the tables where both are printed,
#: otherwise from the text.
TRENDS = (
    ("ω 0.5→0.25 (fixed)", "figA-2", "figA-1", "slower", "A-1 300 s (timeout)"),
    ("ω 0.5→1 (fixed)", "figA-2", "figA-3", "faster", "text, §3-4"),
    ("α 1.8→3.6 (fixed)", "figA-2", "figA-7", "faster", "176.8→173.3 s"),
    ("α 1.8→0.9 (fixed)", "figA-2", "figA-8", "faster", "176.8→140.2 s"),
    ("c 80→160 (fixed)", "figA-2", "figA-4", "faster", "176.8→168.1 s"),
    ("h 1→0.5 (fixed)", "figA-2", "figA-6", "slower", "176.8→221.4 s"),
    ("h 1→2 (fixed)", "figA-2", "figA-5", "slower", "text: 'more consistent but slower'"),
    ("V_c 0.005→0.05 (fixed)", "figA-2", "figA-10", "faster", "176.8→122.2 s"),
    ("ω 10→30 (oscillating)", "figA-14", "figA-12", "faster", "166.7→123.2 s"),
    ("ω 10→20 (oscillating)", "figA-14", "figA-13", "faster", "text, §3-4"),
    ("h 1→5 (oscillating)", "figA-13", "figA-15", "faster", "text, §3-4 (A-15 121.2 s)"),
    ("c 80→160 (oscillating)", "figA-13", "fig3-8", "slower", "text, §3-4"),
)
#: A time difference below this is reported as "same" [s].
SAME = 2.0
#: Trends of the path consistency ("worse" = a larger spread), from the tables or the text.
SPREAD_TRENDS = (
    ("ω 0.5→1 (fixed)", "figA-2", "figA-3", "worse", "text: 'path reliability decreases'"),
    ("α 1.8→3.6 (fixed)", "figA-2", "figA-7", "better", "0.201→0.167"),
    ("α 1.8→0.9 (fixed)", "figA-2", "figA-8", "worse", "0.201→0.764"),
    ("c 80→160 (fixed)", "figA-2", "figA-4", "worse", "0.201→0.241"),
    ("h 1→0.5 (fixed)", "figA-2", "figA-6", "worse", "0.201→0.461"),
    ("h 1→2 (fixed)", "figA-2", "figA-5", "better", "text: 'more consistent'"),
    ("V_c 0.005→0.05 (fixed)", "figA-2", "figA-10", "worse", "0.201→0.332"),
    ("b 0.5→1 (fixed)", "figA-2", "figA-9", "worse", "text: 'deterioration of the paths'"),
    ("R 0.1→0.05 (fixed)", "fig3-7", "figA-11", "worse", "text: 'consistency decays'"),
    ("ω 10→30 (oscillating)", "figA-14", "figA-12", "better", "0.391→0.297"),
)
#: A spread difference below this is reported as "same" [m].
SAME_SPREAD = 0.02


@dataclass(frozen=True)
class Candidate:
    """One reading of the open implementation details."""

    name: str
    description: str
    changes: dict = field(default_factory=dict)  # SourceSeekingParameters fields
    drive: Drive | None = None
    sensor_rate: float | None = None
    grid: dict = field(default_factory=dict)  # continuous parameters to fit


NO_REVERSE = {"limits": UnicycleLimits(reverse=False)}
XI = {"xi_scale": [round(x, 2) for x in np.arange(0.5, 4.01, 0.25)]}
XI_COARSE = {"xi_scale": [1.0, 1.25, 1.5, 1.75, 2.0, 2.5]}
ACCEL = {"accel": [0.05, 0.1, 0.15, 0.25, 0.5, 1.0]}
PERIOD = {"filter_period": [0.025, 0.02, 0.0167, 0.0125, 0.01, 0.008, 0.00667]}
CANDIDATES = (
    Candidate("kinematic", "Eq. 3-1.2, c2d filter, t = kT from 0: the current presets"),
    Candidate(
        "printed-filter",
        "the printed difference equation of Eq. 3-2.1 (pole -e^{-hT})",
        {"discrete_filter_sign": "thesis-printed"},
        grid={"xi_scale": [1.0, 10.0, 40.0, 80.0]},
    ),
    Candidate(
        "filter-period",
        "pole e^{-h T_f} with the sensor topics' period T_f in the 40 Hz loop",
        grid=PERIOD,
    ),
    Candidate("xi-scale", "a gain k_xi on the filter output", grid=XI),
    Candidate(
        "sensor-100Hz", "k_xi, and the sensor at 100 Hz (Fig. 3-5)", sensor_rate=100.0, grid=XI
    ),
    Candidate("no-reverse", "k_xi, and v >= 0 (the drive does not reverse)", NO_REVERSE, grid=XI),
    Candidate(
        "lag",
        "k_xi, and a first-order lag tau on v and Omega",
        drive=Drive(tau=0.05),
        grid={**XI_COARSE, "tau": [0.025, 0.05, 0.1, 0.2, 0.4]},
    ),
    Candidate(
        "drive-accel",
        "the drive's acceleration limit a on v (2a/0.2 m on Omega), nothing else",
        drive=Drive(accel=1.0),
        grid={"accel": [0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.75, 1.0]},
    ),
    Candidate(
        "accel",
        "k_xi, and the acceleration limits a",
        drive=Drive(accel=1.0),
        grid={**XI_COARSE, **ACCEL},
    ),
    Candidate(
        "accel+filter-period",
        "acceleration limits a, and the pole e^{-h T_f}",
        drive=Drive(accel=1.0),
        grid={**PERIOD, **ACCEL},
    ),
    Candidate(
        "command-10Hz",
        "k_xi, and the drive reading cmd_vel at 10 Hz",
        drive=Drive(command_rate=10.0),
        grid=XI,
    ),
    Candidate(
        "no-reverse+filter-period",
        "v >= 0 and the pole e^{-h T_f}",
        NO_REVERSE,
        grid=PERIOD,
    ),
    Candidate(
        "no-reverse+accel",
        "k_xi, v >= 0 and acceleration limits",
        NO_REVERSE,
        drive=Drive(accel=1.0),
        grid={**XI_COARSE, **ACCEL},
    ),
)
#: Skid steer of the ROSbot's Gazebo model: Omega' bound = 2 a / track width (0.2 m).
TRACK = 0.2


@dataclass
class Batch:
    """Results of one candidate and sensor over its grid: arrays (grid, figure, run)."""

    names: tuple[str, ...]
    combos: list[tuple]
    arrival: np.ndarray
    final: np.ndarray
    history: object = None  # the EnsembleResult when histories were kept


def run_batch(candidate, sensor, combos, names, *, seeds=(None,), dither="zero", record=None):
    """Run every figure in ``names`` for every grid point in ``combos`` (and seed) in one batch."""
    presets = [get_preset(n) for n in names]
    grid_names = list(candidate.grid)
    vary = [*TUNING, *grid_names]
    if "accel" in grid_names:
        vary.append("angular_accel")
    if dither == "random":
        vary.append("dither_t0")
    rows, poses = [], []
    for combo in combos:
        for seed in seeds:
            for preset in presets:
                preset = preset if seed is None else dataclasses.replace(preset, seed=seed)
                start = preset.initial_poses()[:RUNS]
                phase = np.random.default_rng(preset.seed).uniform(0.0, 2 * np.pi, RUNS)
                for r in range(RUNS):
                    row = [getattr(preset.params, k) for k in TUNING] + list(combo)
                    if "accel" in grid_names:
                        row.append(2.0 * combo[grid_names.index("accel")] / TRACK)
                    if dither == "random":
                        row.append(phase[r] / preset.params.omega)
                    rows.append(row)
                    poses.append(start[r])
    P, poses = np.array(rows), np.array(poses)
    params = dataclasses.replace(presets[0].params, **candidate.changes)
    loop = zoh_seeker(params, vary=vary, drive=candidate.drive, sensor_rate=candidate.sensor_rate)
    arrival = np.full(len(poses), np.nan)

    def first_arrival(k, t, xp, xc, members):
        inside = np.hypot(xp[:, 0], xp[:, 1]) < 0.1
        new = members[inside & np.isnan(arrival[members])]
        arrival[new] = t

    controller0 = zoh_controller_state(
        poses, params, sensor_rate=candidate.sensor_rate, drive=candidate.drive
    )
    result = simulate_ensemble(
        loop,
        poses,
        controller0,
        n_samples=round(HORIZON / params.T),
        record_every=record,
        observe=first_arrival,
        parameters=P,
    )
    shape = (len(combos), len(seeds), len(names), RUNS)
    final = np.hypot(*result.plant_final[:, :2].T)
    return Batch(
        tuple(names),
        combos,
        arrival.reshape(shape),
        final.reshape(shape),
        result if record else None,
    )


def censored_time(arrival):
    """Mean time to source over runs, a run that never arrives counted as the horizon."""
    return np.where(np.isnan(arrival), HORIZON, arrival).mean(axis=-1)


def thesis_time(name):
    return get_preset(name).reported.time_to_source


def evaluate(candidate):
    """Fit one candidate: its grid point of least squares and the times of every figure."""
    combos = list(itertools.product(*candidate.grid.values())) or [()]
    times, reached = {}, {}
    for sensor, names in SIMULATED.items():
        batch = run_batch(candidate, sensor, combos, names)
        t = censored_time(batch.arrival[:, 0])  # (grid, figure)
        n = (~np.isnan(batch.arrival[:, 0])).sum(axis=-1)
        for i, name in enumerate(names):
            times[name], reached[name] = t[:, i], n[:, i]
    for alias, name in SAME_AS.items():
        times[alias], reached[alias] = times[name], reached[name]
    residual = np.stack([times[n] - thesis_time(n) for n in TABLED], axis=-1)  # (grid, 11)
    cost = (residual**2).sum(axis=-1)
    best = int(np.argmin(cost))
    return {
        "consistency": consistency_at(candidate, combos[best]),
        "candidate": candidate,
        "fit": dict(zip(candidate.grid, combos[best], strict=True)),
        "rms": float(np.sqrt(cost[best] / len(TABLED))),
        "residual": dict(zip(TABLED, residual[best], strict=True)),
        "times": {n: float(t[best]) for n, t in times.items()},
        "reached": {n: int(r[best]) for n, r in reached.items()},
    }


def consistency_at(candidate, combo):
    """Section 3-3 path consistency of every figure at one grid point (histories at 4 Hz)."""
    out = {}
    for sensor, names in SIMULATED.items():
        result = run_batch(candidate, sensor, [combo], names, record=10).history
        for i, name in enumerate(names):
            runs = [result.member_history(i * RUNS + r) for r in range(RUNS)]
            out[name] = path_consistency(runs, (0.0, 0.0))
    out.update({alias: out[name] for alias, name in SAME_AS.items()})
    return out


def arrival_agreement(fit):
    """How many tabled figures arrive (all 10 runs) or not as the thesis's do."""
    agree = 0
    for name in TABLED:
        thesis_arrives = thesis_time(name) < HORIZON
        agree += (fit["reached"][name] == RUNS) == thesis_arrives
    return agree


def direction(before, after):
    if abs(after - before) < SAME:
        return "same"
    return "faster" if after < before else "slower"


def trend_agreement(fit):
    return sum(direction(fit["times"][a], fit["times"][b]) == d for _, a, b, d, _ in TRENDS)


def spread_direction(before, after):
    if abs(after - before) < SAME_SPREAD:
        return "same"
    return "worse" if after > before else "better"


def spread_agreement(fit):
    c = fit["consistency"]
    return sum(spread_direction(c[a], c[b]) == d for _, a, b, d, _ in SPREAD_TRENDS)


def _fit_label(fit):
    return ", ".join(f"{k} = {v:g}" for k, v in fit["fit"].items()) or "—"


def print_fits(fits):
    print("## Fit per candidate (least squares over the 11 tabled times to source)\n")
    print(
        "| candidate | reading | fitted | RMS residual [s] "
        "| arrival as thesis (of 11) | time trends as thesis (of 12) "
        "| spread trends as thesis (of 10) |"
    )
    print("|---|---|---|---|---|---|---|")
    for fit in fits:
        c = fit["candidate"]
        print(
            f"| {c.name} | {c.description} | {_fit_label(fit)} | {fit['rms']:.1f} "
            f"| {arrival_agreement(fit)} | {trend_agreement(fit)} | {spread_agreement(fit)} |"
        )


def print_residuals(fits):
    print("\n## Residual per tabled figure: model − thesis [s] (runs reached of 10)\n")
    print("| figure | thesis [s] | " + " | ".join(f["candidate"].name for f in fits) + " |")
    print("|---|---|" + "---|" * len(fits))
    for name in TABLED:
        cells = [f"{f['residual'][name]:+.0f} ({f['reached'][name]})" for f in fits]
        print(f"| {name} | {thesis_time(name):g} | " + " | ".join(cells) + " |")


def print_consistency_trends(fits):
    print("\n## Trend directions of the path consistency (Section 3-3 reading, seed 2020)\n")
    print("| change | thesis | " + " | ".join(f["candidate"].name for f in fits) + " |")
    print("|---|---|" + "---|" * len(fits))
    for label, a, b, thesis, source in SPREAD_TRENDS:
        cells = []
        for f in fits:
            before, after = f["consistency"][a], f["consistency"][b]
            d = spread_direction(before, after)
            cells.append(f"{'✓' if d == thesis else '✗'} {before:.2f}→{after:.2f}")
        print(f"| {label} | {thesis} ({source}) | " + " | ".join(cells) + " |")


def print_trends(fits):
    print("\n## Trend directions of the time to source (model at its fitted values)\n")
    print("| change | thesis | " + " | ".join(f["candidate"].name for f in fits) + " |")
    print("|---|---|" + "---|" * len(fits))
    for label, a, b, thesis, source in TRENDS:
        cells = []
        for f in fits:
            d = direction(f["times"][a], f["times"][b])
            mark = "✓" if d == thesis else "✗"
            cells.append(f"{mark} {f['times'][a]:.0f}→{f['times'][b]:.0f}")
        print(f"| {label} | {thesis} ({source}) | " + " | ".join(cells) + " |")


def plot_residuals(fits, path):
    fig, ax = plt.subplots(figsize=(12, 4.8), constrained_layout=True)
    width = 0.85 / len(fits)
    x = np.arange(len(TABLED))
    colours = plt.cm.tab20(np.linspace(0.0, 1.0, 20))
    for i, fit in enumerate(fits):
        name = fit["candidate"].name
        chosen = name == DEFAULT
        ax.bar(
            x + (i - len(fits) / 2) * width,
            [fit["residual"][n] for n in TABLED],
            width,
            color="k" if chosen else colours[i % 20],
            label=f"{name}{' (default)' if chosen else ''}: RMS {fit['rms']:.0f} s",
        )
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x, TABLED, rotation=30)
    ax.set_ylabel("time to source: model − thesis [s]")
    ax.set_title("Residual per tabled figure at each candidate's least-squares fit")
    ax.legend(fontsize=7, ncols=3)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def variation_study(candidate, fitted, seeds, dither):
    """Consistency and times over ``seeds`` for the tabled figures (histories at 4 Hz)."""
    combo = [tuple(fitted[k] for k in candidate.grid)]
    out = {}
    for sensor, names in SIMULATED.items():
        names = [n for n in names if n in TABLED]
        batch = run_batch(candidate, sensor, combo, names, seeds=seeds, dither=dither, record=10)
        result = batch.history
        for s, seed in enumerate(seeds):
            for i, name in enumerate(names):
                members = [(s * len(names) + i) * RUNS + r for r in range(RUNS)]
                runs = [result.member_history(m) for m in members]
                out[(name, seed)] = (
                    thesis_way_metrics(runs, (0.0, 0.0)),
                    thesis_way_metrics(runs, (0.0, 0.0), until="mean-time"),
                    batch.arrival[0, s, i],
                )
    return out


def print_variation(study, seeds, label):
    print(f"\n## Run-to-run variation over {len(seeds)} seeds ({label})\n")
    print(
        "| figure | time to source [s] median (5–95 %) | runs reached | "
        "mean-path length [m]: to entry / to mean time | thesis [m] "
        "| consistency [m] median (5–95 %) | thesis [m] |"
    )
    print("|---|---|---|---|---|---|---|")
    for name in TABLED:
        key = SAME_AS.get(name, name)
        rows = [study[(key, seed)] for seed in seeds]
        t = np.array([censored_time(a) for *_, a in rows])
        n = np.array([(~np.isnan(a)).sum() for *_, a in rows])
        entry = np.median([m.mean_path_length for m, _, _ in rows])
        by_time = np.median([m.mean_path_length for _, m, _ in rows])
        spread = np.array([m.consistency for m, _, _ in rows])
        q = np.percentile
        reported = get_preset(name).reported
        print(
            f"| {name} | {np.median(t):.0f} ({q(t, 5):.0f}–{q(t, 95):.0f}) | "
            f"{np.median(n):.0f} | {entry:.2f} / {by_time:.2f} | {reported.path_length:g} | "
            f"{np.median(spread):.3f} ({q(spread, 5):.3f}–{q(spread, 95):.3f}) | "
            f"{reported.path_consistency:g} |"
        )


def main():
    start = time.perf_counter()
    fits = [evaluate(c) for c in CANDIDATES]
    print_fits(fits)
    print_residuals(fits)
    print_trends(fits)
    print_consistency_trends(fits)
    OUT.mkdir(exist_ok=True)
    plot_residuals(fits, OUT / "calibration_residuals.png")
    print(f"\n(fits: {time.perf_counter() - start:.0f} s)")
    chosen = next(f for f in fits if f["candidate"].name == DEFAULT)
    seeds = tuple(range(1, 11))
    for dither in ("zero", "random"):
        study = variation_study(chosen["candidate"], chosen["fit"], seeds, dither)
        variation = "heading jitter" if dither == "zero" else "heading jitter, random dither origin"
        label = f"{DEFAULT} at its fit, {variation}"
        print_variation(study, seeds, label)
    total = time.perf_counter() - start
    print(f"\nwrote {OUT / 'calibration_residuals.png'}; total {total:.0f} s")


DEFAULT = "drive-accel"

if __name__ == "__main__":
    main()
