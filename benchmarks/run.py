"""hybridkit's benchmarks; each prints one JSON object and updates docs/performance.md.

    python benchmarks/run.py [NAME ...] [--quick] [--no-update]
    python benchmarks/run.py basin_10000     # the 10,000-start study, minutes

Every benchmark measures its baseline in the same run. ``value`` and
``baseline`` are in ``unit``; ``ratio = value / baseline``, so for times lower
is better and for rates (``traj-steps/s``) higher is better. The reference
implementations in ``../shared/bench`` (a C program and a NumPy script) are
used where that folder exists; the benchmarks that need them are skipped
cleanly without it.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import importlib.util
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.metrics import ROSBOT_FOOTPRINT  # noqa: E402
from analysis.robustness import (  # noqa: E402
    band_starts,
    falsification_model,
    noise_margin,
    pointmass_loop,
    requirement,
)
from hybrid import (  # noqa: E402
    Everywhere,
    HybridSystem,
    Inequalities,
    MemberStreams,
    Nowhere,
    simulate,
    simulate_ensemble,
)
from models.bouncing_ball import BouncingBall  # noqa: E402
from models.seeker import (  # noqa: E402
    compose_fig_3_2,
    composed_continuous_seeker,
    continuous_seeker,
    zoh_controller_state,
    zoh_seeker,
)
from models.source_seeking import SourceSeekingParameters, initial_filter_state  # noqa: E402

BENCH = ROOT.parent / "shared" / "bench"
PERFORMANCE = ROOT / "docs" / "performance.md"
RESULTS = ROOT / "benchmarks" / "results.json"
START, END = "<!-- benchmarks:start -->", "<!-- benchmarks:end -->"

#: The reference configuration of ../shared/bench (oscillating sensor).
REFERENCE = SourceSeekingParameters(
    sensor="oscillating", omega=20.0, h=1.0, c=80.0, alpha=1.8, R=0.1, b=0.0, V_c=0.1
)


class Skip(Exception):
    """A benchmark that cannot run here (a reference implementation is missing)."""


def _timed(repeat: int, number: int = 1, **fns: Callable[[], object]) -> dict[str, tuple]:
    """``{name: (seconds, result)}``: each function's wall time for one call, the best of
    ``repeat`` rounds of ``number`` calls (the timeit convention: the minimum is the run
    least disturbed by the rest of the machine), and its last result.

    The functions take turns within each round, so a change in the machine's speed
    during the benchmark (this virtual machine's varies by up to 40 %) falls on a
    candidate and its baseline alike instead of on whichever happened to run then.
    """
    times: dict[str, list[float]] = {name: [] for name in fns}
    results: dict[str, object] = {}
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            for _ in range(number):
                results[name] = fn()
            times[name].append((time.perf_counter() - t0) / number)
    return {name: (min(times[name]), results[name]) for name in fns}


def _record(name, value, unit, baseline, note, **extra):
    return {
        "name": name,
        "value": value,
        "unit": unit,
        "baseline": baseline,
        "ratio": value / baseline if baseline else None,
        "note": note,
        **extra,
    }


# -- the hybrid-system core ------------------------------------------------------
def bench_timer40hz(quick: bool) -> dict:
    """A 40 Hz timer for 300 s (12,000 jumps) vs a solve_ivp loop restarted at each event."""
    T, t_end = 1 / 40, (30.0 if quick else 300.0)
    timer = HybridSystem(
        lambda x: np.ones(1),
        lambda x: np.zeros(1),
        Inequalities(lambda x: T - x[0]),
        Inequalities(lambda x: x[0] - T),
    )

    def event(t, y):
        return y[0] - T

    event.terminal, event.direction = True, 1

    def scipy_loop():
        t, y, jumps = 0.0, np.zeros(1), 0
        while t < t_end:
            sol = solve_ivp(
                lambda s, x: np.ones(1), (t, t_end), y, events=event, rtol=1e-6, atol=1e-9
            )
            t = sol.t[-1]
            if sol.status != 1:
                break
            y, jumps = np.zeros(1), jumps + 1
        return jumps

    # the baselines keep no interpolants: neither does simulate here (like for like)
    timed = _timed(
        3,
        ours=lambda: simulate(timer, [0.0], (0.0, t_end), 10**6, dense_output=False),
        base=scipy_loop,
    )
    (ours, arc), (base, jumps) = timed["ours"], timed["base"]
    return _record(
        "timer40hz",
        ours,
        "s",
        base,
        f"{arc.n_jumps} jumps (loop: {jumps}); per jump {1e6 * ours / arc.n_jumps:.0f}"
        f" µs vs {1e6 * base / max(jumps, 1):.0f} µs; target ratio <= 0.75",
    )


def bench_bouncing_ball(quick: bool) -> dict:
    """30 bounces to a jump-time error <= 1e-8 vs a solve_ivp restart loop."""
    ball = BouncingBall()
    exact = ball.jump_times(30)

    def ground(t, y):
        return y[0]

    ground.terminal, ground.direction = True, -1

    def scipy_loop():
        t, y, times = 0.0, ball.initial_state(), []
        while len(times) < 30:
            sol = solve_ivp(
                lambda s, x: [x[1], -ball.gravity],
                (t, 10.0),
                y,
                events=ground,
                rtol=1e-6,
                atol=1e-9,
            )
            t, y = sol.t_events[0][0], sol.y_events[0][0].copy()
            y[1] = -ball.restitution * y[1]
            times.append(t)
        return np.array(times)

    timed = _timed(
        7,
        20,
        ours=lambda: simulate(ball, ball.initial_state(), (0.0, 10.0), 30, dense_output=False),
        base=scipy_loop,
    )
    (ours, arc), (base, times) = timed["ours"], timed["base"]
    error = float(np.max(np.abs(arc.jump_times - exact)))
    base_error = float(np.max(np.abs(times - exact)))
    return _record(
        "bouncing_ball",
        1e3 * ours,
        "ms",
        1e3 * base,
        f"jump-time error {error:.1e} (loop {base_error:.1e}); target <= 15 ms",
        error=error,
    )


# -- the ensemble engine ----------------------------------------------------------
def _stiff_sampled_loop():
    """A stiff plant (eigenvalues -1000 and -1) under a 100 Hz sampled feedback, with
    its timer: ``(rate, system, x0, event)``, one right-hand side for both engines."""
    T, K = 0.01, 2.0

    def rate(y, u):
        return np.array([-1000.0 * y[0] + 1000.0 * u, y[0] - y[1], 1.0])

    def f(x):
        out = np.zeros(4)
        out[[0, 1, 3]] = rate(x[[0, 1, 3]], x[2])
        return out

    system = HybridSystem(
        f,
        lambda x: np.array([x[0], x[1], 1.0 - K * x[1], 0.0]),
        Inequalities(lambda x: T - x[3]),
        Inequalities(lambda x: x[3] - T),
        discrete_states=(2,),
        continuous_flow=lambda x, j: lambda t, y, u=x[2]: rate(y, u),
    )

    def event(t, y):
        return y[2] - T

    event.terminal, event.direction = True, 1
    return rate, system, np.array([0.0, 0.0, 1.0, 0.0]), event, K


def bench_stiff_restarts(quick: bool) -> list[dict]:
    """LSODA and BDF on a stiff sampled loop (300 samples) vs a solve_ivp loop restarted
    at each sample event with the same right-hand side."""
    rate, system, x0, event, K = _stiff_sampled_loop()
    t_end = 0.995 if quick else 2.995
    records = []
    for method in ("LSODA", "BDF"):

        def scipy_loop(method=method):
            y, u, t, jumps = np.zeros(3), 1.0, 0.0, 0
            while t < t_end:
                sol = solve_ivp(
                    lambda s, z, u=u: rate(z, u), (t, t_end), y, method=method,
                    events=event, rtol=1e-6, atol=1e-9,
                )  # fmt: skip
                t = sol.t[-1]
                if sol.status != 1:
                    break
                y = sol.y_events[0][0].copy()
                y[2], u, jumps = 0.0, 1.0 - K * y[1], jumps + 1
            return jumps

        timed = _timed(
            3,
            ours=lambda method=method: simulate(
                system, x0, (0.0, t_end), 10**4, method=method, dense_output=False
            ),
            base=scipy_loop,
        )
        (ours, arc), (base, jumps) = timed["ours"], timed["base"]
        records.append(
            _record(
                f"stiff_{method.lower()}",
                1e3 * ours,
                "ms",
                1e3 * base,
                f"{arc.n_jumps} samples (loop: {jumps}), {method}; target ratio <= 1.2",
            )
        )
    return records


def _reference_init(n: int) -> np.ndarray:
    """The reference's initial states: seed 12345, x, y ~ U(4, 8), theta ~ U(-pi, pi)."""
    rng = np.random.default_rng(12345)
    x0, y0, th0 = rng.uniform(4.0, 8.0, n), rng.uniform(4.0, 8.0, n), rng.uniform(-np.pi, np.pi, n)
    return np.stack([x0, y0, th0], axis=1)


def _ensemble(poses: np.ndarray, n_steps: int, workers: int):
    loop = zoh_seeker(REFERENCE)
    return simulate_ensemble(
        loop,
        poses,
        zoh_controller_state(poses, REFERENCE),
        n_samples=n_steps,
        record_every=None,
        workers=workers,
    )


#: The C reference's SIMD build, the ceiling of this machine for the seeker's loop.
SIMD_FLAGS = ("-O3", "-march=native", "-ffast-math", "-fopenmp-simd", "-DLOCKSTEP")


@contextlib.contextmanager
def _c_reference(poses: np.ndarray, flags: tuple[str, ...] = ("-O2",)):
    """``run(n_steps) -> final states`` of the C reference on ``poses`` (built with gcc
    ``flags``, -O2 by default, in a temporary folder)."""
    source = BENCH / "zoh_ref.c"
    gcc = shutil.which("gcc")
    if not source.exists() or gcc is None:
        raise Skip("the C reference (../shared/bench/zoh_ref.c) or gcc is not available")
    with tempfile.TemporaryDirectory() as tmp:
        exe, init, final = Path(tmp) / "zoh_ref", Path(tmp) / "init.bin", Path(tmp) / "final.bin"
        subprocess.run([gcc, *flags, "-o", str(exe), str(source), "-lm"], check=True)
        poses.astype(np.float64).tofile(init)

        def run(n_steps: int) -> np.ndarray:
            command = [str(exe), str(init), str(final), str(n_steps), "1"]
            subprocess.run(command, check=True, capture_output=True)
            return np.fromfile(final).reshape(-1, 3)

        yield run


def _median_distance(poses: np.ndarray) -> float:
    return float(np.median(np.hypot(poses[:, 0], poses[:, 1])))


def bench_ensemble_zoh(quick: bool) -> list[dict]:
    """Case C: 10,000 unicycles, 40 Hz controller, 12,000 steps; vs C -O2 and plain NumPy.

    Agreement with C is checked where the loop is not yet chaotic (the first 20 s)
    and, at the end, on the distribution of the distance to the source.
    """
    n, steps, early = (2000, 2000, 800) if quick else (10_000, 12_000, 800)
    poses = _reference_init(n)
    numpy_ref = _numpy_reference()
    with _c_reference(poses) as c_run:
        early_gap = float(np.abs(_ensemble(poses, early, 1).plant_final - c_run(early)).max())
        candidates = {
            "c": lambda: c_run(steps),
            "ours": lambda: _ensemble(poses, steps, 1),
            "two": lambda: _ensemble(poses, steps, 2),
        }
        if numpy_ref is not None:
            candidates["numpy"] = lambda: numpy_ref.simulate(*poses.T, steps)
        timed = _timed(3, **candidates)
    (c_time, c_final), (ours, result), (two, result2) = timed["c"], timed["ours"], timed["two"]
    rate = n * steps
    ours_d, c_d = _median_distance(result.plant_final), _median_distance(c_final)
    rows = [
        _record(
            "ensemble_zoh",
            rate / ours,
            "traj-steps/s",
            rate / c_time,
            f"{n} x {steps}, one core; within {early_gap:.0e} of the C reference after "
            f"{early} steps; final median distance to the source {ours_d:.4f} m (C: {c_d:.4f} m); "
            "target ratio >= 0.6",
        ),
        _record(
            "ensemble_zoh_2workers",
            rate / two,
            "traj-steps/s",
            rate / c_time,
            "two processes (workers=2) vs the single-thread C reference",
            bitwise_equal_to_one_worker=bool(
                np.array_equal(result.plant_final, result2.plant_final)
            ),
        ),
    ]
    if numpy_ref is not None:
        few = poses[:10]
        small = _timed(
            5,
            ours=lambda: _ensemble(few, steps, 1),
            numpy=lambda: numpy_ref.simulate(*few.T, steps),
        )
        rows += [
            _record(
                "ensemble_zoh_vs_numpy",
                rate / ours,
                "traj-steps/s",
                rate / timed["numpy"][0],
                "the same engine run vs the plain NumPy lock-step reference",
            ),
            _record(
                "ensemble_zoh_10_members",
                10 * steps / small["ours"][0],
                "traj-steps/s",
                10 * steps / small["numpy"][0],
                "a preset's 10 runs vs the plain NumPy reference on the same 10: per-call "
                "overhead, not arithmetic, sets the pace",
            ),
        ]
    return rows


def _kernel(params, poses, n_steps, workers, drive=None):
    """The seeker on its compiled kernel (models.seeker.simulate_zoh_seeker, backend numba)."""
    from models.seeker import simulate_zoh_seeker

    return simulate_zoh_seeker(
        params, poses, zoh_controller_state(poses, params, drive=drive), n_samples=n_steps,
        drive=drive, backend="numba", record_every=None, workers=workers,
    )  # fmt: skip


def _load_average() -> str:
    return ", ".join(f"{v:.1f}" for v in os.getloadavg())


def bench_seeker_kernel(quick: bool) -> list[dict]:
    """Chapter 3's seeker on its compiled kernel (the whole 40 Hz loop in one call per block
    of samples, members across SIMD lanes): 10,000 x 12,000 vs the C reference's SIMD build
    (the ceiling) and its -O2 build, 1 and 2 threads; a preset's 10 runs vs the plain NumPy
    loop; and each model's rate as a fraction of the ceiling."""
    if importlib.util.find_spec("numba") is None:
        raise Skip("the compiled kernel needs the numba extra")
    from models.drive import Drive
    from models.presets import get_preset

    n, steps, early = (2000, 2000, 800) if quick else (10_000, 12_000, 800)
    poses = _reference_init(n)
    numpy_ref = _numpy_reference()
    _kernel(REFERENCE, poses[:8], 2, 1)  # compiled (or loaded from the cache) outside the rounds
    load_before = _load_average()
    with _c_reference(poses) as c_run, _c_reference(poses, SIMD_FLAGS) as simd_run:
        early_gap = float(
            np.abs(_kernel(REFERENCE, poses, early, 1).plant_final - c_run(early)).max()
        )
        timed = _timed(
            3,
            simd=lambda: simd_run(steps),
            one=lambda: _kernel(REFERENCE, poses, steps, 1),
            two=lambda: _kernel(REFERENCE, poses, steps, 2),
            c=lambda: c_run(steps),
        )
    load_after = _load_average()
    rate = n * steps
    simd, one, two, c = (timed[k][0] for k in ("simd", "one", "two", "c"))
    final = timed["one"][1].plant_final
    load = f"load average {load_before} at the start, {load_after} at the end, 2 cores"
    rows = [
        _record(
            "seeker_kernel",
            rate / one,
            "traj-steps/s",
            rate / simd,
            f"{n} x {steps}, one thread, vs the C reference's SIMD build (gcc "
            f"{' '.join(SIMD_FLAGS)}, one core; target ratio >= 0.5); {rate / c:.3g} for gcc -O2 "
            f"({c / one:.2f}x); within {early_gap:.0e} of C -O2 after {early} steps; final median "
            f"distance to the source {_median_distance(final):.4f} m "
            f"(C SIMD: {_median_distance(timed['simd'][1]):.4f} m); {load}",
        ),
        _record(
            "seeker_kernel_2threads",
            rate / two,
            "traj-steps/s",
            rate / one,
            "the same on two threads (each a disjoint range of members, blocks of 512) vs "
            f"one: scaling {one / two:.2f}x (target >= 1.9x); "
            f"{rate / two / (rate / simd):.2f} of the SIMD build on one core; {load}",
        ),
    ]
    # a preset's 10 runs: per-call overhead vs the plain NumPy loop on the same 10 members
    few = poses[:10]
    if numpy_ref is not None:
        small = _timed(
            5,
            kernel=lambda: _kernel(REFERENCE, few, steps, 1),
            numpy=lambda: numpy_ref.simulate(*few.T, steps),
        )
        rows.append(
            _record(
                "seeker_kernel_10_members",
                10 * steps / small["kernel"][0],
                "traj-steps/s",
                10 * steps / small["numpy"][0],
                f"a preset's 10 runs x {steps} on the kernel vs the plain NumPy lock-step loop "
                "on the same 10 (target ratio >= 5)",
            )
        )
    # each model's rate as a fraction of the ceiling, on one thread
    fixed = get_preset("fig3-7").params
    drive = get_preset("fig3-8").drive
    models = {
        "oscillating sensor, kinematic": (REFERENCE, None),
        "oscillating sensor, ROSbot drive": (REFERENCE, drive),
        "fixed sensor, kinematic": (fixed, None),
        "fixed sensor, ROSbot drive": (fixed, drive),
        "oscillating sensor, lagged drive": (REFERENCE, Drive(tau=0.1, accel=0.3)),
    }
    m_steps = steps // 4
    for params, d in models.values():
        _kernel(params, poses[:8], 2, 1, d)  # compile outside the rounds
    per_model = _timed(
        3,
        **{
            name: functools.partial(_kernel, p, poses, m_steps, 1, d)
            for name, (p, d) in models.items()
        },
    )
    fractions = {name: n * m_steps / per_model[name][0] / (rate / simd) for name in models}
    for name, fraction in fractions.items():
        rows.append(
            _record(
                "seeker_kernel_fraction_" + name.replace(", ", "_").replace(" ", "_"),
                n * m_steps / per_model[name][0],
                "traj-steps/s",
                rate / simd,
                f"{name}: {n} x {m_steps} on one thread, {fraction:.2f} of the SIMD ceiling "
                "(the C reference's SIMD build of the oscillating, kinematic loop)",
            )
        )
    return rows


def _numpy_reference():
    """../shared/bench/zoh_numpy.py, whose `import models` means the reference's models.py."""
    if not (BENCH / "zoh_numpy.py").exists():
        return None
    ours = sys.modules.get("models")

    def load(name: str, path: Path):
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    try:
        sys.modules["models"] = load("models", BENCH / "models.py")
        return load("bench_zoh_numpy", BENCH / "zoh_numpy.py")
    finally:
        sys.modules["models"] = ours


# -- the continuous closed loop (case B) --------------------------------------------
def _monolithic_rhs(t: float, z: np.ndarray) -> list[float]:
    """Case B in one hand-written right-hand side (scalar math), the baseline."""
    p = REFERENCE
    x, y, th, eta = z
    swt = math.sin(p.omega * t)
    a = th + p.alpha * swt
    sx, sy = x + p.R * math.cos(a), y + p.R * math.sin(a)
    xi = 1.0 - sx * sx - sy * sy - eta
    om = min(max(p.c * xi * swt, -7.33), 7.33)
    v = min(max(p.V_c + p.b * xi, -1.0), 1.0)
    return [v * math.cos(th), v * math.sin(th), om, p.h * xi]


def _scalar_composite():
    """Case B composed of five subsystems whose maps are scalar math like the baseline's."""
    p = REFERENCE

    def sensor(x, u, t):
        a = u[2] + p.alpha * math.sin(p.omega * t)
        sx, sy = u[0] + p.R * math.cos(a), u[1] + p.R * math.sin(a)
        return np.array([1.0 - sx * sx - sy * sy])

    return compose_fig_3_2(
        lambda x, u: np.array([u[0] * math.cos(x[2]), u[0] * math.sin(x[2]), u[1]]),
        sensor,
        lambda x, u, t: np.array([p.V_c + p.b * u[0], p.c * u[0] * math.sin(p.omega * t)]),
        p,
    )


def bench_continuous_loop(quick: bool) -> list[dict]:
    """Case B, 300 s from (6, 6): composed from subsystems, fused, and one scalar RHS."""
    t_end = 30.0 if quick else 300.0
    pose = np.array([6.0, 6.0, math.atan2(-6.0, -6.0)])
    eta0 = float(initial_filter_state(pose, REFERENCE))
    composed = composed_continuous_seeker(REFERENCE)
    fused = continuous_seeker(REFERENCE)
    scalar = _scalar_composite()
    z0 = composed.initial_state({"unicycle": pose, "hpf": [eta0]})
    z0_scalar = scalar.initial_state({"unicycle": pose, "hpf": [eta0]})
    monolithic = HybridSystem(
        lambda z, t: _monolithic_rhs(t, z), lambda z: z, Everywhere(), Nowhere()
    )
    timed = _timed(
        3,
        # the same tolerances as simulate's defaults (solve_ivp's own are 1e-3 / 1e-6)
        base=lambda: solve_ivp(_monolithic_rhs, (0.0, t_end), [*pose, eta0], rtol=1e-6, atol=1e-9),
        composed=lambda: simulate(composed, z0, (0.0, t_end), 0, dense_output=False),
        fused=lambda: simulate(fused, np.r_[pose, eta0], (0.0, t_end), 0, dense_output=False),
        scalar=lambda: simulate(scalar, z0_scalar, (0.0, t_end), 0, dense_output=False),
        mono=lambda: simulate(monolithic, [*pose, eta0], (0.0, t_end), 0, dense_output=False),
    )
    base, t_comp, t_fused, t_scalar, t_mono = (
        timed[k][0] for k in ("base", "composed", "fused", "scalar", "mono")
    )
    # the solver integrates the subsystems' states only (the counters are held), and the
    # scalar blocks do the baseline's arithmetic in its order: the same steps, to the bit
    reference, blocks = timed["base"][1], timed["scalar"][1]
    same_arc = bool(
        np.array_equal(reference.t, blocks.t) and np.array_equal(reference.y.T, blocks.x[:, :4])
    )
    steps = len(reference.t) - 1
    per_step = {k: 1e6 * timed[k][0] / steps for k in ("base", "scalar")}
    return [
        _record(
            "continuous_composed_scalar_maps",
            t_scalar,
            "s",
            base,
            f"{t_end:g} s, 5 subsystems with scalar-math maps like the baseline's under "
            "simulate vs one scalar RHS under solve_ivp; "
            f"{'the same' if same_arc else 'NOT the same'} {steps} steps, to the bit "
            f"({per_step['scalar']:.1f} µs vs {per_step['base']:.1f} µs per step); "
            "target <= 1.0 s at a 0.63 s baseline and ratio <= 1.6",
            bitwise_equal_to_baseline=same_arc,
        ),
        _record(
            "continuous_composed_vs_monolithic",
            t_scalar,
            "s",
            t_mono,
            "the same, vs the baseline's right-hand side as one HybridSystem under simulate: "
            "composition alone, the same solver loop on both sides",
        ),
        _record(
            "continuous_composed",
            t_comp,
            "s",
            base,
            "the five blocks with the model code (models.seeker.composed_continuous_seeker) "
            "on one trajectory",
        ),
        _record(
            "continuous_fused",
            t_fused,
            "s",
            base,
            "the same loop as one flow map of the model code (models.seeker.continuous_seeker)",
        ),
        _record(
            "continuous_composed_vs_fused",
            t_comp,
            "s",
            t_fused,
            "cost of composition itself, with the model code",
        ),
    ]


# -- presets -----------------------------------------------------------------------
def bench_preset(quick: bool) -> list[dict]:
    """A 10-run Chapter 3 preset (fig3-8, 300 s) on each engine."""
    import dataclasses

    from analysis.seeking import run_preset
    from models.presets import get_preset

    preset = get_preset("fig3-8")
    if quick:
        preset = dataclasses.replace(preset, t_final=20.0)
    span = f"{preset.t_final:g} s"
    one = dataclasses.replace(preset, n_runs=1)
    compiled = importlib.util.find_spec("numba") is not None
    if compiled:
        run_preset(one, backend="numba")  # compiled (or loaded from the cache) outside the rounds
    kernel = {"kernel": lambda: run_preset(preset, backend="numba")} if compiled else {}
    timed = _timed(
        2,
        ensemble=lambda: run_preset(preset, model="zoh", engine="ensemble", backend="numpy"),
        **kernel,
        simulate=lambda: run_preset(one, model="zoh", engine="simulate"),
        continuous_one=lambda: run_preset(one, model="continuous"),
        continuous=lambda: run_preset(preset, model="continuous"),
    )
    ens, sim, cont_one, cont = (
        timed[k][0] for k in ("ensemble", "simulate", "continuous_one", "continuous")
    )
    kernel_rows = [
        _record(
            "preset_zoh_kernel",
            timed["kernel"][0],
            "s",
            ens,
            f"fig3-8, 10 runs x {span} through run_preset on the compiled kernel (the default "
            "where numba is installed) vs the NumPy ensemble engine, histories included",
        )
    ] if compiled else []  # fmt: skip
    return [
        *kernel_rows,
        _record(
            "preset_zoh_ensemble",
            ens,
            "s",
            10 * sim,
            f"fig3-8, 10 runs x {span} on the ensemble engine (NumPy) vs 10 x one run under "
            "simulate",
        ),
        _record("preset_zoh_simulate_1run", sim, "s", None, f"one {span} run, ZOH, simulate"),
        _record(
            "preset_continuous",
            cont,
            "s",
            10 * cont_one,
            f"fig3-8, 10 runs x {span}, continuous model (RK45, rtol 1e-8), replicated into "
            "one ODE vs 10 x one run",
        ),
    ]


# -- sensing (Chapter 4) -------------------------------------------------------------
def _sensing_times(poses: np.ndarray, repeat: int, number: int) -> dict[str, float]:
    """Seconds per call: one scan, a scan + extraction, the analytic model (3 circles)."""
    from models.sensing import RPLIDAR_A2, Extraction, analytic_detections

    circles = np.array([[3.0, 3.0, 0.5], [4.0, 6.5, 0.15], [6.5, 4.0, 0.15]])
    extraction, rng = Extraction(), np.random.default_rng(1)
    timed = _timed(
        repeat,
        number,
        scan=lambda: RPLIDAR_A2.scan(poses, circles, rng=rng),
        raycast=lambda: extraction.extract(RPLIDAR_A2, RPLIDAR_A2.scan(poses, circles, rng=rng)),
        analytic=lambda: analytic_detections(RPLIDAR_A2, poses, circles, rng=rng),
    )
    return {name: seconds for name, (seconds, _) in timed.items()}


def bench_sensing(quick: bool) -> list[dict]:
    """Scans per second of the RPLIDAR A2 (400 rays) at the thesis's obstacle and two
    robots: ray casting + extraction vs the analytic model, for 1 and 1,000 vehicles."""
    rows = []
    for n in (1, 100 if quick else 1000):
        poses = _reference_init(n)
        t = _sensing_times(poses[0] if n == 1 else poses, 3 if n > 1 else 20, 1 if n > 1 else 10)
        rows.append(
            _record(
                f"sensing_{n}_vehicles",
                n / t["analytic"],
                "scans/s",
                n / t["raycast"],
                f"{n} vehicle(s), 3 circles: analytic model vs ray casting + extraction "
                f"(ray casting alone {n / t['scan']:.3g} scans/s); the LiDAR runs at 10 Hz",
            )
        )
    return rows


# -- the HAF leader at scale (issue: basin studies) --------------------------------
#: Fig. 4-13's HAF (the moving average of phi: 1000 samples at 40 Hz).
HAF_SCENARIO = {"center": (3.0, 3.0), "radius": 0.5}
HAF = {"kappa": 3.0, "mu": 1e4 + 0.5, "lam": 0.5}


def _haf_system(backend: str, sensing: bool):
    """The 40 Hz HAF leader; with ``sensing``, fed the obstacle by the analytic scan
    (RPLIDAR A2, range noise from per-member streams) at the LiDAR's 10 Hz."""
    from hybrid import MemberStreams
    from models.avoidance import HafParameters, haf_zoh_leader
    from models.sensing import RPLIDAR_A2, Sensing

    haf = HafParameters(**HAF)
    sensed = Sensing(lidar=RPLIDAR_A2, model="analytic", backend=backend) if sensing else None
    streams = MemberStreams(1) if sensing else None
    leader = haf_zoh_leader(
        REFERENCE, haf, **HAF_SCENARIO, rng=streams, backend=backend, sensing=sensed
    )
    return leader, haf, sensed, streams


def _haf_starts(n: int) -> np.ndarray:
    """Starts beyond the obstacle as seen from the source, heading at the source."""
    rng = np.random.default_rng(15)
    xy = rng.uniform(4.0, 8.0, (n, 2))
    return np.column_stack([xy, np.arctan2(-xy[:, 1], -xy[:, 0])])


def _haf_ensemble(poses, n_steps: int, workers: int, backend: str, sensing: bool):
    from models.avoidance import haf_zoh_controller_state

    system, haf, sensed, streams = _haf_system(backend, sensing)
    xc0 = haf_zoh_controller_state(poses, REFERENCE, haf, HAF_SCENARIO["center"], sensing=sensed)
    return simulate_ensemble(
        system, poses, xc0, n_samples=n_steps, record_every=None, workers=workers,
        streams=streams,
    )  # fmt: skip


def _cpu_seconds() -> float:
    """User + system CPU time of this process and of its finished children (the forked
    workers, the C program)."""
    return sum(
        r.ru_utime + r.ru_stime
        for r in (
            resource.getrusage(resource.RUSAGE_SELF),
            resource.getrusage(resource.RUSAGE_CHILDREN),
        )
    )


def _charged(cpu: dict[str, list[float]], name: str, fn: Callable[[], object]):
    """``fn`` that also appends the CPU seconds it used to ``cpu[name]``."""

    def run():
        start = _cpu_seconds()
        result = fn()
        cpu.setdefault(name, []).append(_cpu_seconds() - start)
        return result

    return run


def bench_haf_ensemble(quick: bool) -> list[dict]:
    """The 40 Hz HAF leader on the ensemble engine, with and without the 10 Hz analytic
    scan, NumPy and compiled backends, 1 and 2 workers; vs the plain seeker and C.

    Rates are per wall-clock second (the best of two rounds) and, as ``cpu_rate``, per
    CPU second (the machine is shared: on a loaded machine the second is the per-core
    figure, the first depends on what else runs).
    """
    try:
        import numba  # noqa: F401
    except ModuleNotFoundError as error:
        raise Skip("the compiled backend needs numba (pip install 'hybridkit[numba]')") from error
    steps, numpy_steps = (120, 40) if quick else (1200, 240)
    load = os.getloadavg()[0]
    rows = []
    for n in (1000, 100 if quick else 10_000):
        poses = _haf_starts(n)
        _haf_ensemble(poses[:8], 8, 1, "numba", True)  # compile (or load) the kernels
        work = {"c": n * steps, "seeker": n * steps}
        cpu: dict[str, list[float]] = {}
        with _c_reference(poses) as c_run:
            candidates = {
                "c": functools.partial(c_run, steps),
                "seeker": functools.partial(_ensemble, poses, steps, 1),
            }
            for sensing in (False, True):
                for backend, workers in (("numba", 1), ("numba", 2), ("numpy", 1)):
                    k = numpy_steps if backend == "numpy" else steps
                    name = f"{backend}_{workers}{'_sensing' if sensing else ''}"
                    work[name] = n * k
                    candidates[name] = functools.partial(
                        _haf_ensemble, poses, k, workers, backend, sensing
                    )
            timed = _timed(2, **{k: _charged(cpu, k, fn) for k, fn in candidates.items()})
        rate = {k: work[k] / v[0] for k, v in timed.items()}
        cpu_rate = {k: work[k] / min(v) for k, v in cpu.items()}
        for suffix, label in (
            ("", "without sensing"),
            ("_sensing", "with the 10 Hz analytic scan"),
        ):
            one, two = rate[f"numba_1{suffix}"], rate[f"numba_2{suffix}"]
            numpy_rate = rate[f"numpy_1{suffix}"]
            rows += [
                _record(
                    f"haf_ensemble_{n}{suffix}",
                    one,
                    "traj-steps/s",
                    rate["seeker"],
                    f"HAF leader, backend='numba', {label}, {n} x {steps} steps, one worker, vs "
                    f"the plain seeker's ensemble; {one / rate['c']:.2f} of the C reference; "
                    f"{one / numpy_rate:.1f}x the NumPy backend; per CPU second "
                    f"{cpu_rate[f'numba_1{suffix}']:.3g} (seeker {cpu_rate['seeker']:.3g}, C "
                    f"{cpu_rate['c']:.3g}, NumPy backend {cpu_rate[f'numpy_1{suffix}']:.3g}); "
                    f"load average {load:.1f} on 2 cores",
                    c_reference=rate["c"],
                    numpy_backend=numpy_rate,
                    cpu_rate=cpu_rate[f"numba_1{suffix}"],
                    cpu_rate_seeker=cpu_rate["seeker"],
                    cpu_rate_c=cpu_rate["c"],
                    cpu_rate_numpy_backend=cpu_rate[f"numpy_1{suffix}"],
                    load_average=load,
                ),
                _record(
                    f"haf_ensemble_{n}{suffix}_2workers",
                    two,
                    "traj-steps/s",
                    one,
                    f"the same on two processes (workers=2) vs one: the scaling, target >= 1.8; "
                    f"per CPU second {cpu_rate[f'numba_2{suffix}']:.3g}; load average "
                    f"{load:.1f} on 2 cores",
                    cpu_rate=cpu_rate[f"numba_2{suffix}"],
                    load_average=load,
                ),
            ]
    return rows


# -- obstacle avoidance (Chapter 4) ---------------------------------------------------
def _haf_loop(sensing, n: int):
    """The HAF of Figs. 4-13 and B-5 (lambda 0.5) from (6, 6), ``n`` jittered headings;
    ``sensing`` a :class:`models.sensing.Sensing` or None (the true circle)."""
    from models.avoidance import HafParameters, haf_zoh_controller_state, haf_zoh_leader

    haf = HafParameters(kappa=3.0, mu=1e4 + 0.5, lam=0.5)
    poses = np.tile([6.0, 6.0, -3 * np.pi / 4], (n, 1))
    poses[:, 2] += np.random.default_rng(1).normal(0.0, 0.05, n)
    loop = haf_zoh_leader(REFERENCE, haf, (3.0, 3.0), 0.5, sensing=sensing)
    return loop, poses, haf_zoh_controller_state(poses, REFERENCE, haf, (3.0, 3.0), sensing=sensing)


def _timed_sensing(model: str):
    """A :class:`models.sensing.Sensing` that adds the seconds of each detection to ``spent``."""
    from dataclasses import dataclass, field

    from models.sensing import Sensing

    @dataclass(frozen=True)
    class TimedSensing(Sensing):
        spent: list = field(default_factory=lambda: [0.0])

        def detect(self, poses, circles, *, rng=None):
            t0 = time.perf_counter()
            try:
                return super().detect(poses, circles, rng=rng)
            finally:
                self.spent[0] += time.perf_counter() - t0

    return TimedSensing(model=model)


def bench_avoidance(quick: bool) -> list[dict]:
    """One 300 s HAF run at 40 Hz fed by the LiDAR at 10 Hz (its share spent sensing), and
    1,000 HAF vehicles on the ensemble engine vs the plain seeker's vehicle-steps per second."""
    from models.sensing import Sensing

    n_steps = 800 if quick else 12_000
    span = f"{n_steps * REFERENCE.T:g} s"
    rows = []
    for model in ("raycast", "analytic"):
        sensing = _timed_sensing(model)
        loop, poses, xc0 = _haf_loop(sensing, 1)
        t0 = time.perf_counter()
        simulate_ensemble(loop, poses, xc0, n_samples=n_steps, record_every=None)
        total, spent = time.perf_counter() - t0, sensing.spent[0]
        rows.append(
            _record(
                f"haf_1run_{model}",
                total,
                "s",
                total - spent,
                f"one HAF run of {span} at 40 Hz, the obstacle from {model} sensing at 10 Hz "
                f"(RPLIDAR A2, 400 rays): {100 * spent / total:.0f} % of the time is sensing "
                "(baseline: the run without it)",
            )
        )
    n, steps = (100, 200) if quick else (1000, 400)
    loop, poses, xc0 = _haf_loop(Sensing(model="analytic"), n)
    seeker = zoh_seeker(REFERENCE)
    timed = _timed(
        1,
        haf=lambda: simulate_ensemble(loop, poses, xc0, n_samples=steps, record_every=None),
        seeker=lambda: simulate_ensemble(
            seeker,
            poses,
            zoh_controller_state(poses, REFERENCE),
            n_samples=steps,
            record_every=None,
        ),
    )
    rows.append(
        _record(
            f"haf_ensemble_{n}",
            n * steps / timed["haf"][0],
            "vehicle-steps/s",
            n * steps / timed["seeker"][0],
            f"{n} HAF vehicles (moving average of phi, analytic sensing at 10 Hz), {steps} "
            "samples, ensemble engine, vs the plain seeker of Chapter 3",
        )
    )
    return rows


# -- formation (Chapter 5) -------------------------------------------------------------
#: The code before the fig6-1 speed work (2026-12-15), timed beside the current code.
FIG6_1_BASELINE = "6a279a5"


def _cli_run(tree: Path, t_final: float) -> tuple[float, float]:
    """``(wall, cpu)`` seconds of ``hybridkit run fig6-1`` end to end (interpreter start,
    imports, the run, metrics and figure) in the checkout ``tree``, in a fresh process."""
    with tempfile.TemporaryDirectory() as out:
        command = [sys.executable, "-m", "analysis.cli", "run", "fig6-1"]
        command += ["--t-final", f"{t_final:g}", "--out", out, "--quiet"]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(command, cwd=tree, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)


@contextlib.contextmanager
def _checkout(revision: str):
    """A temporary git worktree of ``revision`` of this repository (Skip without git or
    without that commit)."""
    if shutil.which("git") is None:
        raise Skip("git is needed to check out the baseline code")
    with tempfile.TemporaryDirectory() as tmp:
        tree = Path(tmp) / "baseline"
        made = subprocess.run(
            ["git", "worktree", "add", "--detach", str(tree), revision],
            cwd=ROOT, capture_output=True, text=True,
        )  # fmt: skip
        if made.returncode:
            raise Skip(f"cannot check out {revision}: {made.stderr.strip()}")
        try:
            yield tree
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT)


def bench_fig6_1(quick: bool) -> list[dict]:
    """fig6-1 over 300 s (HAF leader at 40 Hz, two followers on ray-cast LiDARs at 10 Hz):
    ``hybridkit run`` end to end, wall and CPU seconds, against the code before the speed
    work (:data:`FIG6_1_BASELINE`, checked out beside it) in the same rounds; and the run
    itself in this process with the share of its CPU time spent sensing
    (``Sensing.detect``: ray casting and circle extraction)."""
    from analysis.formation import formation_preset, run_formation
    from models.sensing import Sensing

    t_final, rounds = (20.0, 1) if quick else (300.0, 2)
    times: dict[str, list[tuple[float, float]]] = {"current": [], "baseline": []}
    with _checkout(FIG6_1_BASELINE) as baseline:
        for _ in range(rounds):  # taking turns, as _timed does
            times["current"].append(_cli_run(ROOT, t_final))
            times["baseline"].append(_cli_run(baseline, t_final))
    (wall, cpu), (old_wall, old_cpu) = (
        tuple(min(v) for v in zip(*times[k], strict=True)) for k in ("current", "baseline")
    )
    detect, spent = Sensing.detect, [0.0]

    def timed_detect(self, *args, **kwargs):
        t0 = time.process_time()
        try:
            return detect(self, *args, **kwargs)
        finally:
            spent[0] += time.process_time() - t0

    Sensing.detect = timed_detect
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        run_formation(formation_preset("fig6-1").replace(t_final=t_final))
        run_wall, run_cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        Sensing.detect = detect
    span = f"{t_final:g} s"
    load = os.getloadavg()[0]
    return [
        _record(
            "fig6_1",
            cpu,
            "s",
            old_cpu,
            f"`hybridkit run fig6-1 --t-final {t_final:g}` end to end (imports, run, metrics, "
            f"figure), CPU seconds, vs the code of {FIG6_1_BASELINE} in the same rounds; wall "
            f"{wall:.2f} s vs {old_wall:.2f} s (load {load:.1f}); target <= 4 s",
            wall=wall,
            baseline_wall=old_wall,
            load=load,
        ),
        _record(
            "fig6_1_run",
            run_cpu,
            "s",
            None,
            f"the {span} run alone (run_formation), CPU seconds ({run_wall:.2f} s wall): "
            f"{100 * spent[0] / run_cpu:.0f} % of it sensing (the followers' ray casting and "
            f"extraction, {spent[0]:.2f} s)",
            wall=run_wall,
            sensing_share=spent[0] / run_cpu,
        ),
    ]


# -- basin studies (Chapter 4) --------------------------------------------------------
def bench_basin(quick: bool) -> list[dict]:
    """A basin study of the 40 Hz HAF leader (fig4-13) through run_study (chunks stored as
    Parquet), members per second on 1 and 2 workers, with the NumPy and the compiled
    backend, beside the plain seeker's study rate and the C reference's trajectory rate."""
    from analysis.studies import LocalExecutor, StudyConfig, run_study

    # two chunks of the default size, so that each of 2 workers has one
    n, t_final, chunk = (64, 10.0, 32) if quick else (512, 50.0, 256)
    steps = round(t_final * 40)

    def cpu() -> float:  # this process's and its reaped workers' CPU seconds
        own, children = (
            resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)
        )
        return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime

    def study(model: str, workers: int, backend: str = "numpy", size: int = n):
        """Members per wall second and per CPU second."""
        config = StudyConfig(
            model, region=(4.5, 7.5, 4.5, 7.5), grid=(size // 16 or 1, min(size, 16)),
            t_final=t_final, chunk_size=chunk, backend=backend,
        )  # fmt: skip
        with tempfile.TemporaryDirectory() as tmp:
            t0, c0 = time.perf_counter(), cpu()
            run_study(config, Path(tmp) / "study", executor=LocalExecutor(workers))
            return config.n_members / (time.perf_counter() - t0), config.n_members / (cpu() - c0)

    seeker, _ = study("fig3-8", 1)
    try:
        with _c_reference(_reference_init(n)) as c_run:
            t0 = time.perf_counter()
            c_run(steps)
            c_rate = n / (time.perf_counter() - t0)
    except Skip:
        c_rate = None
    backends = ["numpy"]
    with contextlib.suppress(ImportError):
        import numba  # noqa: F401

        study("fig4-13", 1, "numba", size=1)  # compile (or load) the kernels before timing
        backends.append("numba")
    rows = []
    for backend in backends:
        (wall1, cpu1), (wall2, cpu2) = study("fig4-13", 1, backend), study("fig4-13", 2, backend)
        rows += [
            _record(
                f"basin_haf_{backend}_1worker",
                wall1,
                "members/s",
                seeker,
                f"fig4-13 (HAF, moving average of phi, analytic scan, tracker on, {backend}), "
                f"{n} members x "
                f"{t_final:g} s on one core, chunks stored as Parquet, vs the plain seeker "
                f"(fig3-8) study; {wall1 * steps:.3g} member-steps/s; {cpu1:.3g} members per "
                f"CPU second (this machine is shared); C reference (seeker only): "
                f"{_fmt(c_rate)} members/s",
                c_reference=c_rate,
                members_per_cpu_second=cpu1,
            ),
            _record(
                f"basin_haf_{backend}_2workers",
                wall2,
                "members/s",
                wall1,
                f"the same on 2 workers vs 1 (scaling {wall2 / wall1:.2f}x, target >= 1.8x); "
                f"{cpu2:.3g} members per CPU second; chunks of {chunk}, where per-call "
                f"overhead still counts: the issue's study itself is basin_10000",
                members_per_cpu_second=cpu2,
            ),
        ]
    return rows


def _basin_command(
    samples: int, t_final: float, workers: int, out: Path, tracking: str = "off"
) -> list[str]:
    """``hybridkit basin fig4-14``: HAF leader, analytic scan, numba, the default chunks;
    the detections through the Kalman tracker or not."""
    return [
        sys.executable, "-m", "analysis.cli", "basin", "fig4-14", "--samples", str(samples),
        "--t-final", f"{t_final:g}", "--backend", "numba", "--sensing", "analytic",
        "--tracking", tracking, "--workers", str(workers), "--quiet", "--out", str(out),
    ]  # fmt: skip


def _timed_command(command: list[str]) -> tuple[float, float]:
    """Wall and CPU seconds of ``command`` (its CPU and its reaped workers')."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(command, check=True, cwd=ROOT, env=env, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def bench_basin_10000(quick: bool) -> list[dict]:
    """The issue's study end to end: ``hybridkit basin fig4-14 --samples 10000 --t-final 300
    --backend numba --workers 2`` (the HAF leader at 40 Hz with the moving average of phi,
    the 10 Hz analytic scan and circle fit with range noise, chunks stored as Parquet, the
    summary and plots), against the 60 s target; the same on one worker (the scaling, target
    >= 1.8x); members per CPU second, and the member-steps per CPU second against the plain
    seeker's ensemble and the C reference. Minutes per round: not in the default set.
    """
    try:
        import numba  # noqa: F401
    except ModuleNotFoundError as error:
        raise Skip(
            "the study runs the compiled backend (pip install 'hybridkit[numba]')"
        ) from error
    samples, t_final = (1000, 30.0) if quick else (10_000, 300.0)
    steps = round(t_final * 40)
    with tempfile.TemporaryDirectory() as tmp:
        _timed_command(_basin_command(8, 1.0, 2, Path(tmp) / "warm"))  # numba's cache on disk
        load_start = os.getloadavg()
        runs = {w: _timed_command(_basin_command(samples, t_final, w, Path(tmp) / f"w{w}"))
                for w in (2, 1)}  # fmt: skip
        tracked = _timed_command(
            _basin_command(samples, t_final, 2, Path(tmp) / "tracked", tracking="on")
        )
        load_end = os.getloadavg()
    poses = _reference_init(10_000)
    reference_steps = 400
    cpu0 = _cpu_seconds()
    _ensemble(poses, reference_steps, 1)
    seeker = 10_000 * reference_steps / (_cpu_seconds() - cpu0)
    try:
        with _c_reference(poses) as c_run:
            cpu0 = _cpu_seconds()
            c_run(reference_steps)
            c_rate = 10_000 * reference_steps / (_cpu_seconds() - cpu0)
    except Skip:
        c_rate = None
    (wall2, cpu2), (wall1, cpu1) = runs[2], runs[1]
    per_core = samples / cpu2  # members per CPU second
    step_rate = samples * steps / cpu2
    scaling = wall1 / wall2
    load = f"load average {load_start[0]:.1f} at the start, {load_end[0]:.1f} at the end, 2 cores"
    ratios = (
        f"member-steps per CPU second {step_rate:.3g}: {step_rate / seeker:.2f} of the plain "
        f"seeker's ensemble ({seeker:.3g}), "
        + (f"{step_rate / c_rate:.3f} of the C reference ({c_rate:.3g})" if c_rate else "no C")
    )
    return [
        _record(
            f"basin_fig4_14_{samples}_2workers",
            wall2,
            "s",
            60.0,
            f"hybridkit basin fig4-14 --samples {samples} --t-final {t_final:g} --backend numba "
            f"--tracking off --workers 2 end to end (HAF, moving average of phi, 10 Hz analytic "
            f"scan and circle fit), wall vs the 60 s target; {cpu2:.0f} CPU s; "
            f"{per_core:.1f} members per CPU second; "
            f"{ratios}; {load}",
            cpu_seconds=cpu2,
            members_per_cpu_second=per_core,
            member_steps_per_cpu_second=step_rate,
            seeker_steps_per_cpu_second=seeker,
            c_steps_per_cpu_second=c_rate,
            load_average=[load_start[0], load_end[0]],
        ),
        _record(
            f"basin_fig4_14_{samples}_scaling",
            scaling,
            "x",
            1.8,
            f"wall on 1 worker ({wall1:.1f} s, {cpu1:.0f} CPU s) over wall on 2 workers "
            f"({wall2:.1f} s), target >= 1.8; CPU on 2 workers / on 1: {cpu2 / cpu1:.2f}; {load}",
            wall_1worker=wall1,
            cpu_1worker=cpu1,
        ),
        _record(
            f"basin_fig4_14_{samples}_2workers_tracked",
            tracked[0],
            "s",
            60.0,
            f"the same with --tracking on (the default: the obstacle_detector's Kalman tracker, "
            f"2-3 ticks a sample, compiled on this backend); {tracked[1]:.0f} CPU s; {load}",
            cpu_seconds=tracked[1],
        ),
    ]


# -- worst-case noise (analysis.robustness) ---------------------------------------
def _load() -> str:
    return f"load average {os.getloadavg()[0]:.1f}, {os.cpu_count()} cores"


def bench_falsify_margin(quick: bool) -> list[dict]:
    """``hybridkit falsify pointmass --margin``'s work: APF and HAF, starts across line M
    4 m along it, 10 bisection steps, one IPOPT solve per step; wall and CPU against the
    60 s target, and against the cost of one noise-free replay of each law measured in the
    same run (the unit every verdict pays)."""
    starts, steps = (3, 2) if quick else (41, 10)
    across = np.linspace(-1.0, 1.0, starts)
    load = _load()
    replay = {}
    for law in ("apf", "haf"):
        loop = pointmass_loop(law, band_starts(f"pointmass-{law}", 4.0, 0.3)[:2])
        t0 = time.perf_counter()
        loop.replay(np.zeros((loop.steps, 2)))
        replay[law] = time.perf_counter() - t0
    wall0, cpu0, evaluations = time.perf_counter(), _cpu_seconds(), 0
    for law in ("apf", "haf"):
        name = f"pointmass-{law}"
        for pose in band_starts(name, 4.0, across):
            loop = falsification_model(name, pose)
            req = requirement("both", source=(0.0, 0.0), center=loop.center, radius=loop.radius)
            evaluations += noise_margin(loop, req, 0.2, steps=steps, budget=1).evaluations
    wall, cpu = time.perf_counter() - wall0, _cpu_seconds() - cpu0
    unit = replay["apf"] + replay["haf"]
    return [
        _record(
            "falsify_margin_pointmass",
            wall,
            "s",
            60.0,
            f"margin map of the point mass, APF and HAF, {starts} starts across M, {steps} "
            f"bisection steps, 1 IPOPT solve a step, wall vs the 60 s target; {cpu:.0f} CPU s; "
            f"{evaluations} trajectories (solves and replays); one noise-free replay "
            f"{replay['apf']:.2f} s (APF) and {replay['haf']:.2f} s (HAF) in the same run: "
            f"the map costs {wall / unit:.0f} pairs of replays; {load}",
            cpu_seconds=cpu,
            replay_apf=replay["apf"],
            replay_haf=replay["haf"],
        )
    ]


def bench_falsify_leader(quick: bool) -> list[dict]:
    """One 40 Hz HAF leader start on line M (fig4-13, compiled backend, signal channel),
    ``candidates`` noise schedules x 300 s in generations of 200 (the sampling search's
    work without its final replay), against the same batches drawing Gaussian noise from
    ``MemberStreams`` (the basin studies' engine, no schedule) in the same run."""
    candidates, horizon = (200, 30.0) if quick else (2000, 300.0)
    population = 200
    pose = band_starts("fig4-13", 4.0, 0.0)
    loop = falsification_model("fig4-13", pose, horizon=horizon, backend="numba")
    req = requirement("both", source=(0.0, 0.0), center=(3.0, 3.0), radius=0.5,
                      footprint=ROSBOT_FOOTPRINT)  # fmt: skip
    rng = np.random.default_rng(0)
    loop.scores(req, 0.5, rng.uniform(-1, 1, (2, loop.steps)))  # compile
    load = _load()
    wall0, cpu0 = time.perf_counter(), _cpu_seconds()
    for _ in range(candidates // population):
        loop.scores(req, 0.5, rng.uniform(-1, 1, (population, loop.steps)))
    wall, cpu = time.perf_counter() - wall0, _cpu_seconds() - cpu0
    streams = MemberStreams(0)
    system = loop.build(streams, 0.5)
    base0 = _cpu_seconds()
    simulate_ensemble(system, np.tile(loop.plant0, (population, 1)),
                      np.tile(loop.controller0, (population, 1)), n_samples=loop.n_samples,
                      record_every=None, streams=streams)  # fmt: skip
    base = (_cpu_seconds() - base0) * (candidates // population)
    rate = candidates / cpu
    return [
        _record(
            "falsify_leader_numba",
            cpu,
            "s",
            10.0,
            f"fig4-13 (HAF, numba, analytic scan, tracker), one start on M, {candidates} "
            f"candidates x {horizon:g} s, CPU s vs the 10 s target (wall {wall:.1f} s on a "
            f"shared machine); {rate:.1f} candidates per CPU second; the same batches with "
            f"Gaussian noise from MemberStreams: {base:.1f} CPU s (schedule overhead "
            f"{cpu / base:.2f}x); {load}",
            wall_seconds=wall,
            candidates_per_cpu_second=rate,
            gaussian_cpu_seconds=base,
        )
    ]


BENCHMARKS: dict[str, Callable[[bool], dict | list[dict]]] = {
    "timer40hz": bench_timer40hz,
    "bouncing_ball": bench_bouncing_ball,
    "stiff_restarts": bench_stiff_restarts,
    "ensemble_zoh": bench_ensemble_zoh,
    "seeker_kernel": bench_seeker_kernel,
    "continuous_loop": bench_continuous_loop,
    "preset": bench_preset,
    "sensing": bench_sensing,
    "haf_ensemble": bench_haf_ensemble,
    "avoidance": bench_avoidance,
    "fig6_1": bench_fig6_1,
    "basin": bench_basin,
}
#: Benchmarks of minutes per round, run only when named.
LONG_BENCHMARKS: dict[str, Callable[[bool], dict | list[dict]]] = {
    "basin_10000": bench_basin_10000,
    "falsify_margin": bench_falsify_margin,
    "falsify_leader": bench_falsify_leader,
}


def _fmt(v) -> str:
    if v is None:
        return "—"
    return f"{v:.3g}" if abs(v) < 1e4 else f"{v:.3e}"


def update_performance(rows: list[dict]) -> None:
    """Merge ``rows`` into benchmarks/results.json and rewrite the table in docs/performance.md."""
    stored = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    stored.update({r["name"]: r for r in rows})
    stored = dict(sorted(stored.items()))  # each benchmark's rows together
    RESULTS.write_text(json.dumps(stored, indent=2) + "\n")
    lines = [
        START,
        "",
        "| benchmark | value | baseline | ratio | unit | measured | note |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in stored.values():
        lines.append(
            f"| `{r['name']}` | {_fmt(r['value'])} | {_fmt(r['baseline'])} | "
            f"{_fmt(r['ratio'])} | {r['unit']} | {r.get('date', '')} | {r['note']} |"
        )
    lines += ["", END]
    text = PERFORMANCE.read_text()
    head, _, rest = text.partition(START)
    _, _, tail = rest.partition(END)
    PERFORMANCE.write_text(head + "\n".join(lines) + tail)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "names",
        nargs="*",
        choices=[*BENCHMARKS, *LONG_BENCHMARKS, []],
        metavar="NAME",
        help=f"benchmarks to run (default all of {', '.join(BENCHMARKS)}); minutes each, "
        f"only when named: {', '.join(LONG_BENCHMARKS)}",
    )
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke test)")
    parser.add_argument(
        "--no-update", action="store_true", help="print only; do not touch docs/performance.md"
    )
    args = parser.parse_args(argv)
    rows = []
    for name in args.names or list(BENCHMARKS):
        try:
            produced = {**BENCHMARKS, **LONG_BENCHMARKS}[name](args.quick)
        except Skip as why:
            print(json.dumps({"name": name, "skipped": str(why)}))
            continue
        for row in produced if isinstance(produced, list) else [produced]:
            row["date"] = time.strftime("%Y-%m-%d")
            row["quick"] = args.quick
            print(json.dumps(row))
            rows.append(row)
    if rows and not args.no_update and not args.quick:
        update_performance(rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
