"""Table and figures of docs/source-seeking.md (thesis Chapter 3 and Appendix A).

1. Runs every Chapter 3 preset in the 40 Hz ZOH model on the ensemble engine
   (the preset's 10 runs), and prints a Markdown table of the Section 3-3
   characteristics beside the thesis's reported values.
2. Writes docs/figures/fig3-7.png and docs/figures/fig3-8.png (the three plots
   of Fig. 3-7 a-c) through the ``hybridkit run`` scenario code.
3. Compares the continuous model with the ZOH model at 40, 100 and 400 Hz for
   Fig. 3-8 (2 runs), prints the table and writes
   docs/figures/discretisation_fig3-8.png.

Run from the repository root (with hybridkit installed, or ``PYTHONPATH=.``):
``python3 docs/scripts/source_seeking_figures.py``.  Takes a few minutes.
"""

import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from analysis.metrics import ensemble_metrics
from analysis.scenarios import RunOptions
from analysis.scenarios.source_seeking import run as run_scenario
from analysis.seeking import compare_discretisation, run_preset
from models.presets import get_preset, list_presets

OUT = Path(__file__).resolve().parents[1] / "figures"
DPI = 100


def _changed(preset, reference):
    """The parameters where ``preset`` differs from ``reference`` (e.g. ``"ω = 1"``)."""
    symbols = {"omega": "ω", "h": "h", "c": "c", "alpha": "α", "R": "R", "b": "b", "V_c": "V_c"}
    diffs = [
        f"{symbols[k]} = {getattr(preset.params, k):g}"
        for k in symbols
        if getattr(preset.params, k) != getattr(reference.params, k)
    ]
    return ", ".join(diffs) or "—"


def _pair(ours, theirs, fmt):
    left = "—" if ours is None else format(ours, fmt)
    right = "—" if theirs is None else format(theirs, fmt)
    return f"{left} / {right}"


def reproduction_table() -> str:
    """Markdown table: every preset, our ZOH metrics / the thesis's values."""
    reference = {"fixed": get_preset("figA-2"), "oscillating": get_preset("figA-13")}
    rows = [
        "| preset | sensor | vs. A-2 / A-13 | time to source [s] | path length [m] "
        "| path consistency [m] | convergence [m] | final dist. [m] | reached |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in list_presets():
        preset = get_preset(name)
        runs = run_preset(preset, model="zoh", engine="ensemble")
        m = ensemble_metrics(runs.runs, runs.source)
        r = preset.reported
        theirs = {
            k: getattr(r, k) if r is not None else None
            for k in ("time_to_source", "path_length", "path_consistency", "convergence")
        }
        mark = "*" if preset.inferred else ""
        rows.append(
            f"| {name}{mark} | {preset.params.sensor} "
            f"| {_changed(preset, reference[preset.params.sensor])} "
            f"| {_pair(m.time_to_source, theirs['time_to_source'], '.1f')} "
            f"| {_pair(m.path_length, theirs['path_length'], '.2f')} "
            f"| {_pair(m.path_consistency, theirs['path_consistency'], '.3f')} "
            f"| {_pair(m.convergence, theirs['convergence'], '.3f')} "
            f"| {m.final_distance:.3f} | {m.n_reached}/{len(m.runs)} |"
        )
    return "\n".join(rows)


def three_panel_figures() -> None:
    """fig3-7.png and fig3-8.png through the ``hybridkit run`` scenario (10 runs, ZOH)."""
    for name in ("fig3-7", "fig3-8"):
        result = run_scenario(name, RunOptions(model="zoh", engine="ensemble"))
        for file_name, figure in result.figures.items():
            figure.savefig(OUT / file_name)
            print(f"\nwrote {OUT / file_name}")


def discretisation_figure() -> None:
    """Continuous vs ZOH at 1/40, 1/100, 1/400 s for Fig. 3-8, 2 runs."""
    comparison = compare_discretisation(dataclasses.replace(get_preset("fig3-8"), n_runs=2))
    print("\n```text\n" + comparison.table() + "\n```")
    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    comparison.plot(ax=ax)
    path = OUT / "discretisation_fig3-8.png"
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    print(f"\nwrote {path}")


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    print(reproduction_table())
    three_panel_figures()
    discretisation_figure()
