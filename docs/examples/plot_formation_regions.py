r"""
Followers passing an obstacle: the regions of Algorithm 2
=========================================================

A leader drives along the :math:`x` axis at 0.1 m/s; two followers keep it at
:math:`z_d = 1.414` m and :math:`\psi_d = \pm\pi/4` (the triangle of Fig. 5-6a)
with the tracking law (5-2.5). An obstacle of radius 0.5 m stands off to the
side. Each follower's region of Eq. (5-2.7) (``FREE``, :math:`\Theta_{TF}`,
:math:`\Theta_{TB}`, :math:`\Theta_{SF}`, :math:`\Theta_{SB}`) is a discrete
state of the continuous-time model, switched where its trajectory crosses a
region boundary. Beside it, the thesis's implementation: each follower at
40 Hz on the circles its own LiDAR extracts at 10 Hz.
"""

import matplotlib.pyplot as plt
import numpy as np

from hybrid import simulate, simulate_ensemble
from models.formation import (
    TRIANGLE,
    FollowerParameters,
    FormationGroup,
    Region,
    range_bearing,
    relative_position,
    straight_line_leader,
)
from models.sensing import Sensing

params = FollowerParameters(psi_range=7 / 36 * np.pi)  # Table C-1, Table 5-1's avoidance
group = FormationGroup(
    straight_line_leader((0.0, 0.0, 0.0), 0.1), TRIANGLE, params, obstacles=[[5.0, -2.3, 0.5]]
)
followers = [[-1.0, -1.0, 0.0], [-1.0, 1.0, 0.0]]
arc = simulate(
    group.continuous(), group.continuous_initial_state(followers), (0, 90), 50, priority="flow"
)
xp0, xc0 = group.zoh_initial_state(followers)
run = simulate_ensemble(group.zoh(Sensing(model="raycast")), xp0[None], xc0[None], n_samples=3600)

# %%
# Follower 1 (on the obstacle's side) enters the tracking band in front of the
# obstacle, turns away from it, and leaves behind it:

region = arc.x[:, 9].astype(int)
print("follower 1:", " -> ".join(Region(r).name for r in region[np.r_[0, arc.jump_indices + 1]]))

# %%
# Trajectories (continuous: lines; 40 Hz on LiDAR: dots), and follower 1's
# distance and bearing to the leader with the region shaded:

poses = group.robot_poses(arc.x[:, :9], arc.t[:, None])
fig, (top, mid, low) = plt.subplots(3, 1, figsize=(7, 8), constrained_layout=True)
for k, colour in enumerate(("tab:red", "tab:green", "tab:purple")):
    top.plot(poses[:, k, 0], poses[:, k, 1], color=colour)
    history = run.plant[::40, 0, 3 * k : 3 * k + 2]
    top.plot(history[:, 0], history[:, 1], ".", color=colour, markersize=3)
top.add_patch(plt.Circle((5.0, -2.3), 0.5, color="tab:blue", alpha=0.5))
top.set_aspect("equal")
top.set_xlabel("x [m]")
top.set_ylabel("y [m]")
z, psi = range_bearing(relative_position(poses[:, 1], poses[:, 0, :2]))
mid.plot(arc.t, z)
mid.axhline(TRIANGLE.z_d, color="k", lw=0.5)
mid.set_ylabel("z [m]")
low.plot(arc.t, psi)
low.axhline(TRIANGLE.bearings[0], color="k", lw=0.5)
low.set_ylabel("psi [rad]")
low.set_xlabel("t [s]")
for ax in (mid, low):
    ax.fill_between(
        arc.t,
        0,
        1,
        where=region != Region.FREE,
        color="tab:red",
        alpha=0.15,
        transform=ax.get_xaxis_transform(),
        step="post",
    )
plt.show()
