r"""
A timer and a sampled-data loop
===============================

The HyEQ Toolbox's sampled-data examples are built on a timer :math:`\tau`
that flows at rate 1 and is reset at each sample. Here it drives a
zero-order hold: the plant :math:`\dot z = u` is steered by
:math:`u = -K z`, sampled every :math:`T` and held in between. With the state
:math:`x = (z, u, \tau)`,

.. math::

    f(x) = (u, 0, 1) \text{ on } C = \{\tau \le T\}, \qquad
    g(x) = (z, -K z, 0) \text{ on } D = \{\tau \ge T\},

and at the samples :math:`t_k = kT` the loop is the recursion
:math:`z(t_k) = (1 - K T)^k z(0)`.
"""

import matplotlib.pyplot as plt
import numpy as np

from hybrid import HybridSystem, Inequalities, plot_flows, simulate

period, K = 0.1, 2.0  # T and the gain K
loop = HybridSystem(
    flow_map=lambda x: np.array([x[1], 0.0, 1.0]),
    jump_map=lambda x: np.array([x[0], -K * x[0], 0.0]),
    flow_set=Inequalities(lambda x: period - x[2]),  # tau <= T
    jump_set=Inequalities(lambda x: x[2] - period),  # tau >= T
    state_names=("z", "u", "tau"),
)
# the sample at t = 0 is in the initial state: u(0) = -K z(0), tau(0) = 0
arc = simulate(loop, [1.0, -K, 0.0], t_span=(0.0, 2.0 - 1e-9), j_span=100)

# %%
# The samples happen every :math:`T`, and the state just after each one
# matches the recursion to rounding:

z_after = arc.x[arc.jump_indices + 1, 0]
exact = (1.0 - K * period) ** np.arange(1, len(z_after) + 1)
print("sample times:", np.round(arc.jump_times[:5], 12), "...")
print(f"{arc.n_jumps} samples; largest |z - exact| = {np.abs(z_after - exact).max():.1e}")

# %%
# The plant state, the held input and the timer's saw-tooth:

fig, axes = plt.subplots(3, 1, figsize=(7, 6), sharex=True, constrained_layout=True)
for ax, name in zip(axes, loop.state_names):
    plot_flows(arc, [name], ax=ax)
for ax in axes[:-1]:
    ax.set_xlabel("")
plt.show()
