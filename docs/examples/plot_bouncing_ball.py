r"""
The bouncing ball: jump times against the analytic ones
=======================================================

HyEQ's first example. A ball of height :math:`h` and velocity :math:`v` falls
under gravity :math:`g` and bounces with restitution :math:`e`:

.. math::

    C = \{h \ge 0\},\ f(h, v) = (v, -g); \qquad
    D = \{h \le 0,\ v \le 0\},\ g(h, v) = (h, -e v).

Released at rest from :math:`h_0`, it bounces at
:math:`t_1 = \sqrt{2 h_0 / g}` and then every
:math:`t_{k+1} - t_k = 2 e^k \sqrt{2 g h_0} / g`.
"""

import matplotlib.pyplot as plt
import numpy as np

from hybrid import HybridSystem, Inequalities, plot_flows, plot_hybrid_time_domain, simulate

g, e, h0 = 9.81, 0.8, 1.0
ball = HybridSystem(
    flow_map=lambda x: np.array([x[1], -g]),
    jump_map=lambda x: np.array([x[0], -e * x[1]]),
    flow_set=Inequalities(lambda x: x[0]),  # h >= 0
    jump_set=Inequalities(lambda x: np.array([-x[0], -x[1]])),  # -h >= 0 and -v >= 0
    state_names=("height", "velocity"),
)
arc = simulate(ball, [h0, 0.0], t_span=(0.0, 10.0), j_span=30, dense_output=True)
print(arc.termination_cause)

# %%
# The jumps are located by root-finding on the jump set's margin, to
# ``event_tol`` (1e-12 s by default). The 30 simulated jump times against the
# analytic ones:

gaps = 2.0 * e ** np.arange(1, 30) * np.sqrt(2.0 * g * h0) / g
analytic = np.sqrt(2.0 * h0 / g) + np.concatenate(([0.0], np.cumsum(gaps)))
error = np.abs(arc.jump_times - analytic)
print("first jump times:", arc.jump_times[:3])
print(f"largest error over {arc.n_jumps} jumps: {error.max():.1e} s")

# %%
# The height over ordinary time (flows solid, jumps dashed, as in HyEQ) and
# the hybrid time domain, :math:`j` against :math:`t`:

fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 5), sharex=True, constrained_layout=True)
plot_flows(arc, ["height"], ax=top)
top.set_xlabel("")
plot_hybrid_time_domain(arc, ax=bottom)
plt.show()
