"""Figures of docs/composition.md: a plant under a 40 Hz controller through a ZOH, a
three-mode automaton, and a 100 Hz sensor feeding a 40 Hz controller.

Run from the repository root with ``PYTHONPATH=.`` (the automaton is the tests' example):
``python3 docs/scripts/composition_figures.py``.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import control
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from hybrid import (
    gain,
    interconnect,
    lti,
    plot_flows,
    plot_modes,
    saturation,
    simulate,
    zero_order_hold,
)
from tests.hybrid.examples import three_modes  # the automaton the tests check

OUT = Path(__file__).resolve().parents[1] / "figures"

# the plant and gain of docs/composition.md
A = np.array([[0.0, 1.0], [-2.0, -0.5]])
B = np.array([[0.0], [1.0]])
K = np.array([[3.0, 1.5]])
T = 1 / 40


def zoh_loop():
    plant = lti(control.ss(A, B, np.eye(2), 0), initial=[1.0, -0.5])
    return interconnect(
        [
            plant,
            gain(-K, input="x", output="v"),
            saturation((-2.0, 2.0), input="v", output="v_sat"),
            zero_order_hold(T, input="v_sat", output="u"),
        ],
        {
            "gain.x": "plant.y",
            "saturation.v": "gain.v",
            "zoh.v_sat": "saturation.v_sat",
            "plant.u": "zoh.u",
        },
    )


def main() -> None:
    OUT.mkdir(exist_ok=True)

    # 1. plant + 40 Hz state feedback through a ZOH, beside the continuous loop
    loop = zoh_loop()
    arc = simulate(
        loop,
        loop.initial_state(),
        (0.0, 3.0),
        1000,
        rtol=1e-9,
        atol=1e-12,
        dense_output=True,
    )
    arcs = loop.split(arc)
    continuous = lti(
        control.ss(A - B @ K, np.zeros((2, 1)), np.eye(2), 0), name="cl", initial=[1.0, -0.5]
    )
    cl = interconnect([continuous], inputs={"cl.u": [0.0]})
    cl_arc = simulate(cl, cl.initial_state(), (0.0, 3.0), 0, max_step=0.01)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(cl_arc.t, cl_arc.x[:, 0], color="0.6", label="continuous u = -K x")
    plot_flows(arcs["plant"], ["x0"], ax=top)
    top.set_ylabel("position x0")
    top.set_title("plant under 40 Hz state feedback through a zero-order hold")
    top.legend(["continuous u = -K x", "40 Hz ZOH"])
    plot_flows(arcs["zoh"], ["held"], ax=bottom)
    bottom.set_ylabel("held input u")
    bottom.legend(["ZOH output (jumps dashed)"])
    fig.tight_layout()
    fig.savefig(OUT / "composition_zoh_loop.png", dpi=110)
    plt.close(fig)

    # 2. the three-mode automaton: mode vs t and the continuous state
    automaton = three_modes()
    arc = simulate(automaton, automaton.initial_state("rise", [0.0, 0.0]), (0, 10.5), 20)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    plot_flows(arc, ["level", "timer"], ax=top)
    plot_modes(arc, automaton, ax=bottom)
    top.set_title("three-mode automaton: rise -> hold -> fall -> rise")
    fig.tight_layout()
    fig.savefig(OUT / "composition_automaton.png", dpi=110)
    plt.close(fig)

    # 3. rate conversion: a 100 Hz sensor read by a 40 Hz controller
    sensor = zero_order_hold(0.01, name="sensor", output="measured")
    controller = zero_order_hold(
        0.025, name="controller", input="measured", output="command", first_sample=1e-6
    )
    rates = interconnect(
        [sensor, controller], inputs={"sensor.u": lambda t: np.array([np.sin(2 * np.pi * t)])}
    )
    arc = simulate(rates, rates.initial_state(), (0.0, 0.3), 1000)
    split = rates.split(arc)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    t = np.linspace(0, 0.3, 400)
    ax.plot(t, np.sin(2 * np.pi * t), color="0.6", label="signal")
    plot_flows(split["sensor"], ["held"], ax=ax)
    plot_flows(split["controller"], ["held"], ax=ax)
    handles = [Line2D([], [], color=c) for c in ("0.6", "C0", "C1")]
    ax.legend(handles, ["signal", "100 Hz sensor", "40 Hz controller"])
    ax.set_title("sample-rate conversion: 100 Hz sensor -> 40 Hz controller")
    fig.tight_layout()
    fig.savefig(OUT / "composition_rates.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
