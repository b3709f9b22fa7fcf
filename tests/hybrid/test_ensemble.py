"""The lock-step ensemble engine against exact discretisations and against `simulate`."""

import dataclasses
import math

import control
import numpy as np
import pytest

from hybrid import (
    MemberStreams,
    SampledDataSystem,
    TerminationCause,
    simulate,
    simulate_ensemble,
)
from hybrid.batch import as_component_major, stack_states

A = np.array([[0.0, 1.0], [-2.0, -0.3]])
B = np.array([[0.0], [1.0]])
K = np.array([[1.5, 0.8]])
PERIOD = 0.05


def _linear_loop(closed_form: bool) -> SampledDataSystem:
    """x' = A x + B u, u = -K x sampled with period T (batched over leading axes)."""
    sysd = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), PERIOD, "zoh")

    def solution(x, u, t, dt):
        if not np.isclose(dt, PERIOD, rtol=0, atol=1e-12):
            d = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), dt, "zoh")
            return x @ np.asarray(d.A).T + u @ np.asarray(d.B).T
        return x @ np.asarray(sysd.A).T + u @ np.asarray(sysd.B).T

    return SampledDataSystem(
        plant_flow=lambda x, u, t: x @ A.T + u @ B.T,
        controller=lambda xc, y, t, k: (xc, -(y @ K.T)),
        period=PERIOD,
        n_plant=2,
        n_controller=0,
        n_input=1,
        plant_solution=solution if closed_form else None,
        substeps=8,
    )


def _exact_samples(x0, n):
    """x(kT) of the closed loop from control.c2d: x+ = (Ad - Bd K) x."""
    d = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), PERIOD, "zoh")
    phi = np.asarray(d.A) - np.asarray(d.B) @ K
    out = [np.asarray(x0, float)]
    for _ in range(n):
        out.append(phi @ out[-1])
    return np.array(out)


@pytest.mark.parametrize("closed_form", [True, False])
def test_ensemble_of_a_zoh_loop_matches_control_c2d_at_every_sample(closed_form):
    x0 = np.array([[1.0, 0.0], [-0.5, 2.0], [0.0, -1.0]])
    run = simulate_ensemble(_linear_loop(closed_form), x0, np.zeros((3, 0)), n_samples=60)
    for i in range(3):
        exact = _exact_samples(x0[i], 60)
        # closed form: rounding only; RK4 with 8 sub-steps of 6.25 ms: error ~1e-11
        np.testing.assert_allclose(run.plant[:, i], exact, atol=1e-9, rtol=0)
    np.testing.assert_allclose(run.t, PERIOD * np.arange(61))


@pytest.mark.parametrize("closed_form", [True, False])
def test_simulate_of_the_hybrid_form_matches_control_c2d_at_every_sample(closed_form):
    loop = _linear_loop(closed_form)
    x0 = np.array([1.0, -0.5])
    arc = simulate(
        loop.hybrid_system(closed_form=closed_form),
        loop.initial_state(x0, []),
        (0.0, 3.0 - 1e-9),
        1000,
        rtol=1e-11,
        atol=1e-13,
    )
    pre = arc.x[arc.jump_indices, :2]  # the plant at each sample instant
    np.testing.assert_allclose(arc.jump_times, PERIOD * np.arange(len(pre)), atol=1e-11)
    np.testing.assert_allclose(pre, _exact_samples(x0, len(pre) - 1), atol=1e-9, rtol=0)


def test_rk4_error_falls_with_the_fourth_power_of_the_substep():
    x0 = np.array([[1.0, 0.0]])
    exact = _exact_samples(x0[0], 40)[-1]
    errors = []
    for substeps in (1, 2, 4):
        loop = SampledDataSystem(**{**_linear_loop(False).__dict__, "substeps": substeps})
        run = simulate_ensemble(loop, x0, np.zeros((1, 0)), n_samples=40, record_every=None)
        errors.append(np.max(np.abs(run.plant_final[0] - exact)))
    order = np.polyfit(np.log([1, 2, 4]), np.log(errors), 1)[0]
    assert order == pytest.approx(-4.0, abs=0.3)


def test_members_that_stop_freeze_while_the_others_go_on():
    base = _linear_loop(True)
    loop = SampledDataSystem(**{**base.__dict__, "alive": lambda x, t: 0.5 - x[..., 0]})
    x0 = np.array([[0.0, 2.0], [0.0, 0.1], [np.inf, 0.0]])
    run = simulate_ensemble(loop, x0[:2], np.zeros((2, 0)), n_samples=60)
    causes = list(run.termination_cause)
    assert causes == [
        TerminationCause.STATE_NOT_IN_C_UNION_D,
        TerminationCause.T_REACHED_END_OF_TSPAN,
    ]
    k = round(run.end_time[0] / PERIOD)
    assert run.plant[k - 1, 0, 0] <= 0.5 < run.plant[k, 0, 0]
    np.testing.assert_array_equal(run.plant[k:, 0], np.broadcast_to(run.plant[k, 0], (61 - k, 2)))
    np.testing.assert_allclose(run.plant[:, 1], _exact_samples(x0[1], 60), atol=1e-9)
    with pytest.raises(ValueError, match="must be finite"):
        simulate_ensemble(loop, x0, np.zeros((3, 0)), n_samples=5)


def test_results_export_to_pandas_and_stop_where_members_stop():
    base = _linear_loop(True)
    loop = SampledDataSystem(
        **{**base.__dict__, "alive": lambda x, t: 0.5 - x[..., 0]},
    )
    named = SampledDataSystem(**{**loop.__dict__, "plant_names": ("pos", "vel")})
    x0 = np.array([[0.0, 2.0], [0.0, 0.1]])
    run = simulate_ensemble(named, x0, np.zeros((2, 0)), n_samples=60)
    final = run.to_dataframe()
    assert final.columns.tolist() == ["end_time", "termination_cause", "pos", "vel", "input.u0"]
    assert final.index.name == "member"
    assert final["termination_cause"].tolist() == [
        "STATE_NOT_IN_C_UNION_D",
        "T_REACHED_END_OF_TSPAN",
    ]
    np.testing.assert_array_equal(final[["pos", "vel"]].to_numpy(), run.plant_final)
    history = run.history_dataframe()
    for i in range(2):
        t, plant = run.member_history(i)
        rows = history[history["member"] == i]
        np.testing.assert_array_equal(rows["t"], t)
        np.testing.assert_array_equal(rows[["pos", "vel"]].to_numpy(), plant)
    assert len(history) == 61 + round(run.end_time[0] / PERIOD) + 1
    quiet = simulate_ensemble(named, x0, np.zeros((2, 0)), n_samples=5, record_every=None)
    with pytest.raises(ValueError, match="no history was recorded"):
        quiet.history_dataframe()


def test_nan_members_are_stopped_and_reported():
    loop = SampledDataSystem(
        plant_flow=lambda x, u, t: u,
        controller=lambda xc, y, t, k: (xc, np.where(y > 2, np.nan, 1.0)),
        period=1.0,
        n_plant=1,
        n_controller=0,
        n_input=1,
        plant_solution=lambda x, u, t, dt: x + u * dt,
    )
    run = simulate_ensemble(loop, np.array([[0.0], [-10.0]]), np.zeros((2, 0)), n_samples=6)
    assert run.termination_cause[0] is TerminationCause.STATE_IS_NAN
    assert run.end_time[0] == 4.0
    assert run.termination_cause[1] is TerminationCause.T_REACHED_END_OF_TSPAN
    np.testing.assert_allclose(run.plant_final[1], [-4.0])


def test_workers_do_not_change_results(rng):
    loop = _linear_loop(False)
    x0 = rng.normal(size=(101, 2))
    one = simulate_ensemble(loop, x0, np.zeros((101, 0)), n_samples=20)
    two = simulate_ensemble(loop, x0, np.zeros((101, 0)), n_samples=20, workers=2)
    np.testing.assert_array_equal(one.plant, two.plant)


def test_observer_sees_every_sample_of_the_running_members():
    seen = []
    loop = _linear_loop(True)
    simulate_ensemble(
        loop,
        np.ones((4, 2)),
        np.zeros((4, 0)),
        n_samples=5,
        observe=lambda k, t, xp, xc, members: seen.append((k, xp.shape, members[-1])),
    )
    assert [s[0] for s in seen] == list(range(6)) and seen[0][1] == (4, 2) and seen[0][2] == 3


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"plant0": np.zeros((2, 3))}, r"`plant0` must have shape \(B, 2\)"),
        ({"controller0": np.zeros((3, 0))}, "same number of members"),
        ({"n_samples": -1}, "`n_samples` must be an integer >= 0"),
        ({"record_every": 0}, "`record_every`"),
        ({"workers": 0}, "`workers`"),
    ],
)
def test_bad_ensemble_arguments(kwargs, match):
    args = {"plant0": np.zeros((2, 2)), "controller0": np.zeros((2, 0)), "n_samples": 3} | kwargs
    with pytest.raises(ValueError, match=match):
        simulate_ensemble(_linear_loop(True), args.pop("plant0"), args.pop("controller0"), **args)


def test_bad_sampled_data_system():
    with pytest.raises(ValueError, match="`period` must be > 0, got 0"):
        SampledDataSystem(lambda x, u, t: u, lambda xc, y, t, k: (xc, y), 0, 1, 0, 1)
    with pytest.raises(ValueError, match="plant_names has 2 names for 1 components"):
        SampledDataSystem(
            lambda x, u, t: u, lambda xc, y, t, k: (xc, y), 1.0, 1, 0, 1, plant_names=("a", "b")
        )


def test_component_major_layout_keeps_values_and_makes_components_contiguous(rng):
    x = rng.normal(size=(5, 3))
    y = as_component_major(x)
    np.testing.assert_array_equal(x, y)
    assert y[:, 1].flags.c_contiguous
    z = stack_states([x[:, 0], x[:, 1], 2.0])
    np.testing.assert_array_equal(z, np.stack([x[:, 0], x[:, 1], np.full(5, 2.0)], axis=-1))


def _gain_sweep_loop() -> SampledDataSystem:
    """x' = A x + B u with u = -p K x: the gain scale p varies between members."""
    return SampledDataSystem(
        plant_flow=lambda x, u, t, p: x @ A.T + u @ B.T,
        controller=lambda xc, y, t, k, p: (xc, -p[..., :1] * (y @ K.T)),
        period=PERIOD,
        n_plant=2,
        n_controller=0,
        n_input=1,
        substeps=8,
        n_parameters=1,
    )


def _exact_with_gain(x0, n, scale):
    d = control.c2d(control.ss(A, B, np.eye(2), np.zeros((2, 1))), PERIOD, "zoh")
    phi = np.asarray(d.A) - np.asarray(d.B) @ (scale * K)
    out = [np.asarray(x0, float)]
    for _ in range(n):
        out.append(phi @ out[-1])
    return np.array(out)


def test_per_member_parameters_sweep_a_gain():
    loop = _gain_sweep_loop()
    scales = np.array([[0.5], [1.0], [2.0]])
    x0 = np.tile([1.0, 0.0], (3, 1))
    run = simulate_ensemble(loop, x0, np.zeros((3, 0)), n_samples=40, parameters=scales)
    for i, (scale,) in enumerate(scales):
        np.testing.assert_allclose(run.plant[:, i], _exact_with_gain(x0[i], 40, scale), atol=1e-9)
    # the same member through simulate, its parameters bound
    arc = simulate(
        loop.hybrid_system(parameters=scales[2]),
        loop.initial_state(x0[2], []),
        (0.0, 2.0 - 1e-9),
        100,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
    )
    np.testing.assert_allclose(arc.x[arc.jump_indices, :2], run.plant[:40, 2], atol=1e-9)


def test_parameters_follow_their_members_when_others_stop():
    base = _gain_sweep_loop()
    loop = SampledDataSystem(**{**base.__dict__, "alive": lambda x, t, p: 0.5 - x[..., 0]})
    scales = np.array([[1.0], [2.0]])
    x0 = np.array([[0.0, 2.0], [0.0, 0.1]])  # member 0 crosses x = 0.5 and stops
    run = simulate_ensemble(loop, x0, np.zeros((2, 0)), n_samples=60, parameters=scales)
    assert run.termination_cause[0] is TerminationCause.STATE_NOT_IN_C_UNION_D
    np.testing.assert_allclose(run.plant[:, 1], _exact_with_gain(x0[1], 60, 2.0), atol=1e-9)


def test_parameters_are_checked():
    loop = _gain_sweep_loop()
    with pytest.raises(ValueError, match=r"needs `parameters` of shape \(B, 1\)"):
        simulate_ensemble(loop, np.ones((2, 2)), np.zeros((2, 0)), n_samples=3)
    with pytest.raises(ValueError, match=r"`parameters` must have shape \(2, 1\)"):
        simulate_ensemble(
            loop, np.ones((2, 2)), np.zeros((2, 0)), n_samples=3, parameters=np.ones((3, 1))
        )
    with pytest.raises(ValueError, match="needs `parameters` of length 1"):
        loop.hybrid_system()


# -- random draws that belong to members ------------------------------------------------
def _noisy_integrator(streams):
    """z' = u, u = -z + noise: each member's path is a function of its own draws."""
    return SampledDataSystem(
        plant_flow=lambda xp, u, t: u,
        controller=lambda xc, y, t, k: (xc, -y + streams.normal(0.0, 0.1, size=(y.shape[0], 1))),
        period=0.1,
        n_plant=1,
        n_controller=0,
        n_input=1,
        plant_solution=lambda xp, u, t, dt: xp + dt * u,
    )


def _noisy_run(workers, n=9, block=4, alive=None, plant0=None):
    streams = MemberStreams(11, block=block)
    loop = _noisy_integrator(streams)
    if alive is not None:
        loop = dataclasses.replace(loop, alive=alive)
    plant0 = np.ones((n, 1)) if plant0 is None else plant0
    return simulate_ensemble(
        loop, plant0, np.zeros((n, 0)), n_samples=50, workers=workers, streams=streams
    )


def test_noise_from_member_streams_does_not_depend_on_the_workers():
    one, two = _noisy_run(1), _noisy_run(2)
    np.testing.assert_array_equal(one.plant_final, two.plant_final)
    np.testing.assert_array_equal(one.plant, two.plant)
    assert np.unique(one.plant_final).size == one.plant_final.size  # members differ


def test_a_members_noise_does_not_depend_on_which_others_stop():
    """Members 0-3 start at z = 10 and stop when z falls below 9 (alive < 0), or run on;
    members 4-8, in their block and the next, draw the same numbers either way."""
    plant0 = np.r_[np.full(4, 10.0), np.ones(5)][:, None]
    stop_high = lambda xp, t: np.where(xp[:, 0] > 5.0, xp[:, 0] - 9.0, 1.0)  # noqa: E731
    free = _noisy_run(1, plant0=plant0)
    stopping = _noisy_run(2, plant0=plant0, alive=stop_high)
    assert np.all(stopping.end_time[:4] < free.end_time[:4])
    np.testing.assert_array_equal(stopping.plant_final[4:], free.plant_final[4:])
    # regression: a worker's chunk whose members all stop at once keeps the full history
    alone = _noisy_run(1, plant0=plant0, alive=stop_high)
    np.testing.assert_array_equal(stopping.plant, alone.plant)


def test_member_streams_are_reproducible_and_differ_by_seed():
    a = MemberStreams(3).select(range(3)).normal(size=3)
    b = MemberStreams(3).select(range(3)).normal(size=3)
    c = MemberStreams(4).select(range(3)).normal(size=3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("t0", [math.nan, math.inf, "0"])
def test_t0_must_be_finite(t0):
    loop = _noisy_integrator(MemberStreams(1))
    with pytest.raises(ValueError, match="`t0` must be"):
        simulate_ensemble(loop, np.ones((2, 1)), np.zeros((2, 0)), n_samples=3, t0=t0)


def test_a_controller_input_of_the_wrong_shape_is_refused():
    loop = SampledDataSystem(
        plant_flow=lambda xp, u, t: u,
        controller=lambda xc, y, t, k: (xc, np.zeros(1)),  # one input for all members
        period=0.1, n_plant=1, n_controller=0, n_input=1,
        plant_solution=lambda xp, u, t, dt: xp + dt * u,
    )  # fmt: skip
    with pytest.raises(ValueError, match=r"returned an input of shape \(1,\) at sample 0 for 3"):
        simulate_ensemble(loop, np.ones((3, 1)), np.zeros((3, 0)), n_samples=3)
