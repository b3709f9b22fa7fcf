"""Calibration of the readings of Chapters 4 and 5 against the thesis's claims (thesis-mapping).

The thesis leaves open where the barrier is evaluated, what Algorithm 1's
ratio test compares, ``z_obs,safe``, ``z_obs,range``, the signs in Θ_SF and
more; each is a field of :class:`analysis.scenarios.ReadingProfile`. A
*candidate* is the ``calibrated`` profile with some fields changed. For every
candidate and seed the script runs the scenarios the claims need, through the
same ``preset_for`` as ``hybridkit run``, and scores each claim of the table of
docs/thesis-mapping.md ("Reading profiles"): reproduced or not, with the number
it was decided on. The joint score of a candidate is the mean number of claims
reproduced over the seeds; the default is chosen on it, not figure by figure.

Run from the repository root::

    PYTHONPATH=. python3 docs/scripts/calibrate_chapters4_5.py --seeds 2020 1 2 --out /tmp/cal45

``--quick`` cuts the horizons to where each claim is decided (the crash on
line M, the first minute of switching, the followers' pass at the crest) and
leaves out the 300 s fixed-sensor claims; ``--candidates NAME ...`` runs a
subset. The results are printed as Markdown tables and written to
``OUT/calibration.json``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from analysis.avoidance import avoidance_metrics, failed, run_avoidance
from analysis.formation import formation_metrics, run_formation
from analysis.scenarios import RunOptions, shipped_reading
from analysis.scenarios.avoidance import preset_for as avoidance_preset
from analysis.scenarios.avoidance import with_reading
from analysis.scenarios.formation import preset_for as formation_preset

CALIBRATED = shipped_reading("calibrated")

#: Candidates: name -> fields changed from ``calibrated``. The first block is the joint grid
#: of the two readings the claims pull apart (the barrier's point and z_obs,safe); the second
#: changes one reading at a time.
CANDIDATES: dict[str, dict] = {
    **{
        f"beta={b} zsafe={z}": {"sensor_fraction": b, "z_obs_safe": z}
        for b in (1.0, 0.4, 0.3, 0.2)
        for z in (0.1, 0.2, 0.3)
    },
    "ratio positive": {"ratio_costs": "positive"},
    "ratio printed": {"ratio_costs": "printed"},
    "barrier at centre": {"barrier_at": "centre"},
    "barrier at LiDAR": {"barrier_at": "lidar"},
    "Θ_SF turns away": {"safe_front_turn": "away"},
    "Θ_SF forward": {"safe_front_speed": "forward"},
    "z_obs to centre": {"obstacle_distance": "centre", "z_obs_safe": 0.6, "z_obs_range": 1.5},
    "z_obs,range 2": {"z_obs_range": 2.0},
    "entry mode 1": {"haf_entry": "mode-1"},
    "printed": None,
}


@dataclass(frozen=True)
class Claim:
    """One claim of the thesis: what it says, and how a candidate's runs decide it."""

    name: str
    thesis: str
    decide: Callable[[object, int, bool], tuple[bool, str]]
    quick: bool = True


def _avoidance(name, reading, seed, t_final=None, runs=None):
    options = with_reading(name, RunOptions(reading=reading, seed=seed, t_final=t_final, runs=runs))
    preset = avoidance_preset(name, options)
    result = run_avoidance(preset, sensing=options.sensing, tracking=options.tracking)
    return preset, [avoidance_metrics(preset, t, poses, q) for t, poses, q in result.runs]


def _formation(name, reading, seed, t_final=None):
    preset = formation_preset(name, RunOptions(reading=reading, seed=seed, t_final=t_final))
    return formation_metrics(run_formation(preset))


def _passes(m) -> bool:
    return (
        not m.collisions
        and all(f.outcome in ("reached", "timeout") for f in m.followers)
        and all(f.ise < 80.0 for f in m.followers)
    )


def _formation_text(m) -> str:
    return "/".join(m.robot_outcomes) + " ISE " + "/".join(f"{f.ise:.0f}" for f in m.followers)


def _failures(name, low, high, t_quick):
    def decide(reading, seed, quick):
        preset, metrics = _avoidance(name, reading, seed, t_quick if quick else None)
        n = sum(failed(preset, m) for m in metrics)
        return low <= n <= high, f"{n} of {len(metrics)} fail"

    return decide


def _switching(reading, seed, quick):
    t_final = 60.0 if quick else None
    _, (m13,) = _avoidance("fig4-13", reading, seed, t_final)
    _, (m15,) = _avoidance("fig4-15", reading, seed, t_final)
    ok = m13.cross_switches >= 20 and m15.cross_switches < m13.cross_switches / 10
    ok = ok and m13.min_clearance > 0 and m15.min_clearance > 0
    return ok, (
        f"1<->2: {m13.cross_switches} vs {m15.cross_switches}; 0<->q "
        f"{m13.perimeter_switches} vs {m15.perimeter_switches}; clearance "
        f"{m13.min_clearance:.2f}/{m15.min_clearance:.2f}"
    )


def _formation_pass(name, t_quick=None):
    def decide(reading, seed, quick):
        m = _formation(name, reading, seed, t_quick if quick else None)
        return _passes(m), _formation_text(m)

    return decide


def _crash_57a(reading, seed, quick):
    m = _formation("fig5-7a", reading, seed, 80.0 if quick else None)
    return "crashed" in m.robot_outcomes[1:], _formation_text(m)


def _mistaken_57b(reading, seed, quick):
    m = _formation("fig5-7b", reading, seed, 150.0 if quick else None)
    events = [f.leader_mistaken_events for f in m.followers]
    return any(events), f"mistaken events {events}; " + _formation_text(m)


def _no_obstacle_unchanged(reading, seed, quick):
    texts, ok = [], True
    for name in ("figC-5", "figC-7", "figC-8"):
        m = _formation(name, reading, seed)
        ok = ok and not m.collisions and all(f.outcome != "lost" for f in m.followers)
        texts.append(f"{name} {_formation_text(m)}")
    return ok, "; ".join(texts)


CLAIMS = (
    Claim("B-3", "APF, oscillating: trapped on line M 4 of 10", _failures("figB-3", 2, 6, 100.0)),
    Claim("4-12", "APF on line M crashes", _failures("fig4-12", 1, 1, 100.0)),
    Claim("B-5", "HAF, oscillating: none crash (of 20)", _failures("figB-5", 0, 0, 60.0)),
    Claim("4-13/4-15", "rapid 1<->2 switching in 4-13, fewer in 4-15, no crash", _switching),
    Claim("6-1", "both followers pass, formation kept", _formation_pass("fig6-1")),
    Claim("5-7a", "k_obs too low: a follower crashes", _crash_57a),
    Claim("5-7b", "k_obs too high: a follower takes the other for the leader", _mistaken_57b),
    Claim("5-8", "Table 5-1: the follower passes", _formation_pass("fig5-8", 120.0)),
    Claim(
        "C-6", "Table C-3, oscillating: passes, shape recovered", _formation_pass("figC-6", 120.0)
    ),
    Claim("B-2", "APF, fixed: 20 of 20 avoid", _failures("figB-2", 0, 0, None), quick=False),
    Claim(
        "B-4",
        "APF diamond: enters the safety zone 2 of 20",
        _failures("figB-4", 1, 4, None),
        quick=False,
    ),
    Claim("B-6", "HAF, fixed: avoids", _failures("figB-6", 0, 0, None), quick=False),
    Claim("C-5,C-7,C-8", "unchanged: pass, no follower lost", _no_obstacle_unchanged, quick=False),
)


def candidate(name: str):
    """The profile of candidate ``name``."""
    changes = CANDIDATES[name]
    if changes is None:
        return shipped_reading("printed")
    return dataclasses.replace(CALIBRATED, name=name, **changes)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[2020, 1, 2])
    parser.add_argument("--candidates", nargs="+", default=list(CANDIDATES))
    parser.add_argument("--claims", nargs="+", default=[c.name for c in CLAIMS])
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--out", type=Path, default=Path("calibration-chapters4-5"))
    args = parser.parse_args(argv)
    unknown = set(args.candidates) - set(CANDIDATES)
    if unknown:
        parser.error(f"unknown candidates {sorted(unknown)}; choose from {list(CANDIDATES)}")
    claims = [c for c in CLAIMS if c.name in args.claims and (c.quick or not args.quick)]
    args.out.mkdir(parents=True, exist_ok=True)
    results: dict = {}
    start = time.process_time()
    for name in args.candidates:
        reading = candidate(name)
        results[name] = {"changes": CANDIDATES[name], "claims": {}}
        for claim in claims:
            rows = []
            for seed in args.seeds:
                ok, text = claim.decide(reading, seed, args.quick)
                rows.append({"seed": seed, "reproduced": bool(ok), "result": text})
                print(f"{name:24} {claim.name:12} seed {seed:5}: {'yes' if ok else 'no':3} {text}",
                      flush=True)  # fmt: skip
            results[name]["claims"][claim.name] = rows
        per_seed = [
            sum(results[name]["claims"][c.name][k]["reproduced"] for c in claims)
            for k in range(len(args.seeds))
        ]
        results[name]["joint_score"] = float(np.mean(per_seed))
        results[name]["score_per_seed"] = per_seed
        (args.out / "calibration.json").write_text(json.dumps(results, indent=1))
    print(f"\n| candidate | joint score (of {len(claims)}) | per seed |\n|---|---|---|")
    for name, r in sorted(results.items(), key=lambda item: -item[1]["joint_score"]):
        print(f"| {name} | {r['joint_score']:.2f} | {r['score_per_seed']} |")
    print(f"\nCPU time {time.process_time() - start:.0f} s")


if __name__ == "__main__":
    main()
