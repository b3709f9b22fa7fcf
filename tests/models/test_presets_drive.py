"""The presets' plant: the calibrated ROSbot drive, with the kinematic model one option away."""

import dataclasses

import numpy as np
import pytest

from hybrid import simulate_ensemble
from models.drive import Drive
from models.presets import Preset, get_preset, list_presets
from models.seeker import zoh_controller_state, zoh_seeker


def test_every_preset_runs_on_the_calibrated_drive_and_names_its_plant():
    for name in list_presets():
        preset = get_preset(name)
        assert preset.drive == Drive(accel=0.3, angular_accel=3.0)
        assert preset.model.startswith("unicycle + ROSbot drive")
    kinematic = dataclasses.replace(get_preset("figA-2"), drive=None)
    assert kinematic.model == "kinematic unicycle (Eq. 3-1.2)"
    with pytest.raises(TypeError, match="`drive` must be a Drive or None"):
        dataclasses.replace(kinematic, drive=0.3)


def test_the_tabled_arrivals_of_the_thesis_arrive_in_the_default_model():
    # Appendix A, A-10 (fixed) arrive in 122-221 s. One lock-step
    # batch, 2 runs each; the ZOH engine's first arrival within 0.1 m before 300 s.
    names = ["figA-2", "figA-4", "figA-6", "figA-7", "figA-8", "figA-10"]
    presets = [dataclasses.replace(get_preset(n), n_runs=2) for n in names]
    keys = ("c", "alpha", "h", "V_c")
    P = np.array([[getattr(p.params, k) for k in keys] for p in presets for _ in range(2)])
    poses = np.concatenate([p.initial_poses() for p in presets])
    params, drive = presets[0].params, presets[0].drive
    loop = zoh_seeker(params, drive=drive, vary=keys)
    reached = np.zeros(len(poses), dtype=bool)

    def observe(k, t, xp, xc, members):
        reached[members] |= np.hypot(xp[:, 0], xp[:, 1]) < 0.1

    simulate_ensemble(
        loop,
        poses,
        zoh_controller_state(poses, params, drive=drive),
        n_samples=12000,
        record_every=None,
        observe=observe,
        parameters=P,
    )
    assert reached.all(), dict(zip(np.repeat(names, 2), reached, strict=True))


def test_preset_type_is_unchanged_for_callers_without_a_drive():
    preset = Preset(name="x", figure="x", description="", params=get_preset("figA-2").params)
    assert preset.drive is None and preset.model == "kinematic unicycle (Eq. 3-1.2)"
