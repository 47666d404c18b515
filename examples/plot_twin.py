"""
The continuum twin of one impact
================================

The FEM twin (:mod:`validation.cases.twin`) is the same impact in plane-stress
elastodynamics: a wall of the lattice wall's band-test E2D and nu2D and its areal density,
struck by a rigid disk of the lattice disk's mass and moment of inertia.  Here it meets the
lattice's rigid disk (the same disk, its springs dropped) at the calibrated speed (a
calibration on the paper's normal COR), Psi1 = 0 and 2, on a coarse mesh (h = 0.05 R) so
that the example runs in seconds.
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import latticeimpact as li
from validation.cases.twin import twin_impacts, twin_material

material = twin_material("kuninaka2004", band_seeds=2)
print(f"the twin's wall: E2D = {material.E:.4f}, nu2D = {material.nu:.3f}, "
      f"rho = {material.rho:.1f}; disk M = {material.disk_mass:.1f}, I = {material.disk_inertia:.1f}")
speed = li.speed_for("kuninaka2004", regime="calibrated")
psis = [0.0, 2.0]
fem = twin_impacts(material, speed, psis, h=0.05)
lattice = [li.run_impact(li.preset("kuninaka2004", speed=speed, disk_model="rigid",
                                   angle_deg=math.degrees(math.atan(p)))) for p in psis]
for p, f, r in zip(psis, fem, lattice):
    print(f"Psi1 = {p:g}: e lattice {r.cor:.4f} (one lattice), FEM {f.cor:.4f}; "
          f"mu lattice {r.mu:.4f}, FEM {f.mu:.2e}")

# %%
# The normal contact force of the twin's impact at Psi1 = 2 against the lattice's, each from
# its first contact.
fig, ax = plt.subplots(figsize=(6, 3.2))
for h, label in ((lattice[1].history, "lattice (rigid disk)"),
                 (fem[1].history, "FEM twin, h = 0.05 R")):
    t0 = h["t"][np.argmax(np.asarray(h["fy"]) > 0)]
    ax.plot(np.asarray(h["t"]) - t0, h["fy"], label=label)
ax.set_xlabel("t from the first contact (R/c)")
ax.set_ylabel("normal force on the disk")
ax.legend()
fig.tight_layout()
