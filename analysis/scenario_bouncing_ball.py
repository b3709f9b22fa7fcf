"""The ``bouncing-ball`` scenario: jump times against the analytic ones, and plots."""

from __future__ import annotations

import numpy as np

from analysis.scenario import RunOptions, Scenario, ScenarioResult, register
from hybrid import plot_flows, plot_hybrid_time_domain, simulate
from models.bouncing_ball import BouncingBall

N_JUMPS = 30


def run(options: RunOptions) -> ScenarioResult:
    """Simulate 30 bounces, compare with the analytic jump times, plot the arc.

    Raises
    ------
    ValueError
        For an option the scenario has no use for (it is deterministic, one run).
    """
    for option in ("runs", "seed", "model", "engine", "t_final"):
        if getattr(options, option) is not None:
            flag = option.replace("_", "-")
            raise ValueError(
                f"the bouncing-ball scenario takes no --{flag}, got {flag}="
                f"{getattr(options, option)!r}"
            )
    import matplotlib.pyplot as plt

    ball = BouncingBall()
    arc = simulate(ball, ball.initial_state(), (0.0, 10.0), N_JUMPS, dense_output=True)
    exact = ball.jump_times(arc.n_jumps)
    error = np.abs(arc.jump_times - exact)
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 6), constrained_layout=True)
    plot_flows(arc, ["height"], ax=top)
    top.set_ylabel("height [m]")
    top.set_title(f"Bouncing ball, e = {ball.restitution}: {arc.n_jumps} jumps")
    plot_hybrid_time_domain(arc, ax=bottom)
    options.out.mkdir(parents=True, exist_ok=True)
    figure = options.out / "bouncing_ball.png"
    fig.savefig(figure, dpi=150)
    plt.close(fig)
    rows = [f"{'j':>3} {'t_j (simulated)':>18} {'t_j (analytic)':>18} {'error':>9}"]
    rows += [
        f"{k + 1:>3} {ts:>18.12f} {te:>18.12f} {e:>9.1e}"
        for k, (ts, te, e) in enumerate(zip(arc.jump_times, exact, error))
    ]
    record = {
        "seed": None,
        "outcome": arc.termination_cause.name,
        "jump_times": arc.jump_times.tolist(),
        "max_jump_time_error": float(error.max()),
    }
    return ScenarioResult(
        preset="bouncing-ball",
        parameters={
            "gravity": ball.gravity,
            "restitution": ball.restitution,
            "height": ball.height,
            "j_span": N_JUMPS,
        },
        runs=[record],
        summary={
            "n_jumps": arc.n_jumps,
            "max_jump_time_error": float(error.max()),
            "zeno_time": ball.zeno_time,
        },
        table="\n".join(rows),
        figures=[figure],
    )


SCENARIO = register(Scenario("bouncing-ball", "HyEQ's bouncing ball: 30 jump times", run))
