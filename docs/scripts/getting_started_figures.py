"""Write docs/figures/bouncing_ball.png (the figure of the getting-started page)."""

from pathlib import Path

from analysis.scenarios import RunOptions
from analysis.scenarios.bouncing_ball import run

if __name__ == "__main__":
    for name, figure in run(RunOptions()).figures.items():
        figure.savefig(Path(__file__).resolve().parents[1] / "figures" / name)
