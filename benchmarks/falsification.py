"""Benchmarks of ``analysis.robustness``: the point mass's noise-margin map and one 40 Hz
leader's sampling search (run by ``benchmarks/run.py falsify_margin falsify_leader``)."""

from __future__ import annotations

import os
import time

import numpy as np

from analysis.metrics import ROSBOT_FOOTPRINT
from analysis.robustness import (
    band_starts,
    falsification_model,
    noise_margin,
    pointmass_loop,
    requirement,
)
from hybrid import MemberStreams, simulate_ensemble


def _cpu() -> float:
    return time.process_time()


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
    wall0, cpu0, evaluations = time.perf_counter(), _cpu(), 0
    for law in ("apf", "haf"):
        name = f"pointmass-{law}"
        for pose in band_starts(name, 4.0, across):
            loop = falsification_model(name, pose)
            req = requirement("both", source=(0.0, 0.0), center=loop.center, radius=loop.radius)
            evaluations += noise_margin(loop, req, 0.2, steps=steps, budget=1).evaluations
    wall, cpu = time.perf_counter() - wall0, _cpu() - cpu0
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
    wall0, cpu0 = time.perf_counter(), _cpu()
    for _ in range(candidates // population):
        loop.scores(req, 0.5, rng.uniform(-1, 1, (population, loop.steps)))
    wall, cpu = time.perf_counter() - wall0, _cpu() - cpu0
    streams = MemberStreams(0)
    system = loop.build(streams, 0.5)
    base0 = _cpu()
    simulate_ensemble(system, np.tile(loop.plant0, (population, 1)),
                      np.tile(loop.controller0, (population, 1)), n_samples=loop.n_samples,
                      record_every=None, streams=streams)  # fmt: skip
    base = (_cpu() - base0) * (candidates // population)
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
