"""Figures of docs/robustness.md: the point mass's noise-margin map, APF and HAF, and the
APF's worst trajectory.

Run from the repository root (with hybridkit installed, or ``PYTHONPATH=.``):
``python3 docs/scripts/robustness_figures.py``. The two studies are those of

    hybridkit falsify pointmass-apf --margin --bound 0.3 --arrival 0.5 --starts 11 \\
        --steps 5 --budget 1 --out $TMPDIR/hybridkit-docs-margin/apf
    hybridkit falsify pointmass-haf ... --out $TMPDIR/hybridkit-docs-margin/haf

kept in ``$TMPDIR/hybridkit-docs-margin`` and resumed, so a second run only redraws.
"""

import json
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pandas as pd
from matplotlib.figure import Figure

from analysis.robustness import (
    FalsifyConfig,
    plot_map,
    plot_worst,
    replay_member,
    run_falsification,
)

OUT = Path(__file__).resolve().parents[1] / "figures"
STUDIES = Path(tempfile.gettempdir()) / "hybridkit-docs-margin"
OPTIONS = {"bound": 0.3, "arrival": 0.5, "steps": 5, "budget": 1, "margin": True,
           "along": (4.0,)}  # fmt: skip


def study(law: str, folder: Path = STUDIES) -> tuple[FalsifyConfig, pd.DataFrame]:
    """The margin study of ``pointmass-LAW`` (resumed from ``folder`` when it is there)."""
    path = folder / law
    if (path / "study.json").exists():
        config = FalsifyConfig.from_dict(json.loads((path / "study.json").read_text())["config"])
    else:
        across = tuple(-1.0 + 0.2 * i for i in range(11))
        config = FalsifyConfig(models=(f"pointmass-{law}",), across=across, **OPTIONS)
    return config, run_falsification(config, path, resume=True)


def main() -> None:
    (apf_config, apf), (_, haf) = study("apf"), study("haf")
    table = pd.concat([apf, haf], ignore_index=True)
    figure = plot_map(table, margin=True, figure=Figure(figsize=(7.5, 4.5)))
    figure.savefig(OUT / "robustness_margin_pointmass.png", dpi=100)
    member = apf.loc[apf["across"].abs().sort_values().index[2]]  # next to M, off it
    _, arc, plant = replay_member(apf_config, member)
    figure = plot_worst(member, arc, plant, figure=Figure(figsize=(10.0, 4.5)))
    figure.savefig(OUT / "robustness_worst_apf.png", dpi=100)
    print(table[["model", "across", "margin_low", "margin_high", "evaluations"]].to_string())


if __name__ == "__main__":
    main()
