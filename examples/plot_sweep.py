"""
A sweep over the incident angle: e(Psi1)
========================================

Impacts of the paper's scene at its calibrated speed (a calibration on the paper's normal
COR), six lattices per angle, with the rigid disk (the disk's springs dropped: where the
report's criterion admits it, the same e within its bound, several times faster), run
through :func:`latticeimpact.runs.sweep.run_tasks` (one process per core; a ``Store`` would
keep them for a rerun).  Each lattice is drawn from the sweep's seed, the angle and the
sample, so the rows do not depend on how many workers ran them.
"""

import matplotlib.pyplot as plt
import numpy as np

import latticeimpact as li
from latticeimpact.runs.sweep import aggregate, parse_psi1, run_tasks, sweep_tasks

speed = li.speed_for("kuninaka2004", regime="calibrated")
angles = parse_psi1("0:6:4")                     # Psi1 = 0, 2, 4, 6, as angles
tasks = sweep_tasks("kuninaka2004", angles, samples=6, seed=0, speed=speed,
                    changes=(("disk_model", "rigid"),))
table = aggregate(run_tasks(tasks, workers=2))
for r in table:
    print(f"gamma = {r['task_angle_deg']:5.1f} deg: e = {r['cor']:.4f} ± {r['cor_se']:.4f} "
          f"({r['count']} valid of {r['total']})")

# %%
psi = np.tan(np.radians([r["task_angle_deg"] for r in table]))
fig, ax = plt.subplots(figsize=(5, 3.2))
ax.errorbar(psi, [r["cor"] for r in table], yerr=[r["cor_se"] for r in table], fmt="o-")
ax.set_xlabel("Ψ1 = tan γ")
ax.set_ylabel("e (mean ± se over 6 lattices)")
fig.tight_layout()
