"""The ``bouncing-ball`` scenario: jump times against the analytic ones, and plots."""

from __future__ import annotations

import numpy as np

from analysis.scenarios._contract import (
    Progress,
    RunOptions,
    Scenario,
    ScenarioResult,
    Workload,
)
from hybrid import plot_flows, plot_hybrid_time_domain, simulate
from models.bouncing_ball import BouncingBall

__all__ = ["N_JUMPS", "check", "run", "scenario"]

#: Bounces simulated.
N_JUMPS = 30


def check(options: RunOptions) -> Workload:
    """Refuse every option: the scenario is deterministic and has one run.

    Parameters
    ----------
    options : RunOptions
        The user's options; all must be None.

    Returns
    -------
    Workload
        One unit of work, a few kilobytes.

    Raises
    ------
    ValueError
        Naming the first option given, e.g. ``--model``.

    Examples
    --------
    >>> check(RunOptions()).total
    1.0
    >>> check(RunOptions(runs=3))
    Traceback (most recent call last):
    ...
    ValueError: the bouncing-ball scenario takes no --runs, got runs=3
    """
    for option, value in options.given().items():
        flag = option.replace("_", "-")
        raise ValueError(f"the bouncing-ball scenario takes no --{flag}, got {option}={value!r}")
    return Workload(total=1.0, unit="run", memory=0, memory_basis="one arc of 30 jumps")


def run(options: RunOptions, progress: Progress | None = None) -> ScenarioResult:
    """Simulate 30 bounces, compare with the analytic jump times, plot the arc.

    Parameters
    ----------
    options : RunOptions
        Checked by :func:`check` (none may be set).
    progress : callable, optional
        Called with 1 when the run is done; default None.

    Returns
    -------
    ScenarioResult
        The jump times, their largest error and the figure ``bouncing_ball.png``.
    """
    from matplotlib.figure import Figure

    check(options)
    ball = BouncingBall()
    arc = simulate(ball, ball.initial_state(), (0.0, 10.0), N_JUMPS)
    exact = ball.jump_times(arc.n_jumps)
    error = np.abs(arc.jump_times - exact)
    fig = Figure(figsize=(7, 6), dpi=150, layout="constrained")
    top, bottom = fig.subplots(2, 1)
    plot_flows(arc, ["height"], ax=top)
    top.set_ylabel("height [m]")
    top.set_title(f"Bouncing ball, e = {ball.restitution}: {arc.n_jumps} jumps")
    plot_hybrid_time_domain(arc, ax=bottom)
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
    if progress is not None:
        progress(1.0)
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
        figures={"bouncing_ball.png": fig},
    )


def scenario() -> Scenario:
    """The scenario, for the registry.

    Returns
    -------
    Scenario
        Named ``bouncing-ball``.

    Examples
    --------
    >>> scenario().name
    'bouncing-ball'
    """
    return Scenario("bouncing-ball", "HyEQ's bouncing ball: 30 jump times", check, run)
