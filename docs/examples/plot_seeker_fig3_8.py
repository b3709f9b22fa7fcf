r"""
Source seeking: the trajectories of Fig. 3-8
============================================

The unicycle with the oscillating sensor (thesis Eq. 3-1.6 to 3-1.8) in the
40 Hz sampled loop of Fig. 3-4, with the parameters of Fig. 3-8 (preset
``fig3-8``). The preset's ten runs start at (3, 3) with slightly different
headings and run for 300 s on the lock-step ensemble engine.
"""

import matplotlib.pyplot as plt
import numpy as np

from hybrid import simulate_ensemble
from models.presets import get_preset
from models.seeker import zoh_controller_state, zoh_seeker

preset = get_preset("fig3-8")
params = preset.params
poses = preset.initial_poses()
run = simulate_ensemble(
    zoh_seeker(params),
    poses,
    zoh_controller_state(poses, params),
    n_samples=preset.n_steps,
)
print(preset.description)
print(f"{len(poses)} runs of {preset.t_final:g} s, {preset.n_steps} samples each")

# %%
# The final distance of each run to the source, and the first time each run
# comes within 0.1 m of it (the thesis's time to source, Section 3-3):

source = np.asarray(params.field.source)
for i in range(len(poses)):
    t, plant = run.member_history(i)
    distance = np.hypot(*(plant[:, :2] - source).T)
    inside = np.flatnonzero(distance < 0.1)
    arrival = f"{t[inside[0]]:6.1f} s" if inside.size else "   never"
    print(f"run {i}: final distance {distance[-1]:.3f} m, within 0.1 m at {arrival}")

# %%
# The paths of the vehicle's centre and their distance to the source, as in
# Fig. 3-8 (a) and (b). After arriving, each run overshoots and turns back
# through the source along a line, again and again.

fig, (paths, distances) = plt.subplots(1, 2, figsize=(10, 4.5), constrained_layout=True)
for i in range(len(poses)):
    t, plant = run.member_history(i)
    paths.plot(plant[:, 0], plant[:, 1], linewidth=0.8)
    distances.plot(t, np.hypot(*(plant[:, :2] - source).T), linewidth=0.8)
paths.plot(*source, marker="*", color="red", markersize=14, linestyle="none", label="source")
paths.plot(*preset.initial_position, marker="o", color="black", linestyle="none", label="start")
paths.set_aspect("equal", adjustable="datalim")
paths.set_xlabel("x [m]")
paths.set_ylabel("y [m]")
paths.legend()
distances.axhline(0.1, color="red", linestyle=":", label="0.1 m")
distances.set_xlabel("t [s]")
distances.set_ylabel("distance to source [m]")
distances.legend()
plt.show()
