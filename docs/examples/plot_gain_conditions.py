r"""
Gain conditions of Appendix C
=============================

Before simulating a leader-follower formation, check which conditions of the
thesis's Appendix C the follower's gains satisfy, by how much, and how far a
gain may go. Table C-1's parameters under the default (``"derived"``)
reading of the misprinted formulas:
"""

import matplotlib.pyplot as plt
import numpy as np

from analysis.gains import admissible_range, check, feasible_region, load_parameters

params = load_parameters("tableC-1")
report = check(params)
for r in report.results:
    if r.applicable:
        verdict = {True: "holds", False: "fails", None: "degenerate"}[r.holds]
        print(f"{r.id:7} {r.lhs:.6g} {r.relation} {r.rhs:.6g}: {verdict}, margin {r.margin:.3g}")
print("all hold:", report.all_hold)

# %%
# A gain below its admissible range fails a condition, and the report says
# how to fix it:

k_z = admissible_range(params, "k_z")
print(k_z)
weak = check(params.replace(k_z=0.5 * k_z.lower))
for condition in weak.failing:
    print(f"{condition} fails; any one of these fixes it:")
    for fix in weak[condition].fixes:
        print("   ", fix)

# %%
# Where the conditions hold over the follower's gain :math:`k_z` and the
# leader's speed bound :math:`v_L`:

region = feasible_region(
    params, "k_z", np.geomspace(1e-3, 0.05, 60), "v_L", np.linspace(0.0, 0.2, 60)
)
ax = region.plot()
ax.set_title("Table C-1: feasible (green) over $k_z$ and $v_L$")
plt.show()
