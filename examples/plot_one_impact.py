"""
One impact, its observables and its ParaView files
==================================================

The paper's scene (``kuninaka2004``: a 400-particle disk on a 2000-particle wall) at the
calibrated speed (a calibration: the speed at which the lattice's normal COR is the paper's
0.95), at Psi1 = tan(gamma) = 2.  The run keeps a frame every 5 R/c, which
:func:`latticeimpact.interop.io.save_run` writes as a ParaView time series.
"""

import math
import tempfile

import matplotlib.pyplot as plt

import latticeimpact as li
from latticeimpact.interop.io import save_run

scene = li.preset("kuninaka2004", angle_deg=math.degrees(math.atan(2.0)))   # calibrated speed
result = li.run_impact(scene, frame_dt=5.0)
print(f"e = {result.cor:.4f}, mu = {result.mu:.4f}, spin after = {result.spin_after:.3g} c/R, "
      f"contact {result.contact_duration:.1f} R/c, {result.steps} steps of {result.dt:.4f} R/c")

out = save_run(result, scene, tempfile.mkdtemp())
print("ParaView:", out / "trajectory.pvd", f"({len(result.frames)} frames)")

# %%
# The contact force on the disk through the impact, normal and tangential.
h = result.history
fig, ax = plt.subplots(figsize=(6, 3.2))
ax.plot(h["t"], h["fy"], label="normal force on the disk")
ax.plot(h["t"], h["fx"], label="tangential force")
ax.set_xlabel("t (R/c)")
ax.set_ylabel("force (m c² / R)")
ax.legend()
fig.tight_layout()
