"""Write docs/figures/bouncing_ball.png (the figure of the getting-started page)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from analysis.scenario import RunOptions
from analysis.scenario_bouncing_ball import run

if __name__ == "__main__":
    run(RunOptions(out=Path(__file__).resolve().parents[1] / "figures"))
