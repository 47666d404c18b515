"""Straightforward force kernels, kept to pin the optimized ones and to time them against.

``reference_forces`` is the plain numba loop: every bond with its own stiffness and energy,
and the contact by brute force over every (disk surface, wall contact surface) pair, no
neighbour list.  ``numpy_forces`` is the same physics vectorised with NumPy.  Tests require
the production kernel (:func:`latticeimpact.kernels.compute_forces`) to give the same forces
and energies to round-off.
"""

from __future__ import annotations

import numpy as np

from ._jit import kernel


@kernel
def reference_forces(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, A, lam, rc, out):
    """All forces into ``frc``; ``out = [e_springs, e_contact, fx_disk, fy_disk, active]``."""
    frc[:, :] = 0.0
    e = 0.0
    for k in range(bi.shape[0]):
        i = bi[k]
        j = bj[k]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r = np.sqrt(dx * dx + dy * dy)
        s = r - rest[k]
        e += 0.5 * ka[k] * s * s + 0.25 * kb[k] * s**4
        g = (ka[k] * s + kb[k] * s**3) / r
        frc[i, 0] += g * dx
        frc[i, 1] += g * dy
        frc[j, 0] -= g * dx
        frc[j, 1] -= g * dy
    f_cut = A / lam * np.exp(-rc / lam)
    u_cut = A * np.exp(-rc / lam)
    ec = 0.0
    fx = 0.0
    fy = 0.0
    active = 0
    for a in range(surf_d.shape[0]):
        i = surf_d[a]
        for b in range(surf_w.shape[0]):
            j = surf_w[b]
            dx = pos[j, 0] - pos[i, 0]
            dy = pos[j, 1] - pos[i, 1]
            r = np.sqrt(dx * dx + dy * dy)
            if r >= rc:
                continue
            u = A * np.exp(-r / lam)
            ec += u - u_cut + (r - rc) * f_cut
            g = (u / lam - f_cut) / r
            frc[j, 0] += g * dx
            frc[j, 1] += g * dy
            frc[i, 0] -= g * dx
            frc[i, 1] -= g * dy
            fx -= g * dx
            fy -= g * dy
            active += 1
    out[0] = e
    out[1] = ec
    out[2] = fx
    out[3] = fy
    out[4] = active


def numpy_forces(pos, bi, bj, rest, ka, kb, surf_d, surf_w, A, lam, rc):
    """The same forces with NumPy; returns ``(frc, e_springs, e_contact)``."""
    d = pos[bj] - pos[bi]
    r = np.hypot(d[:, 0], d[:, 1])
    s = r - rest
    g = (ka * s + kb * s**3) / r
    f = g[:, None] * d
    frc = np.zeros_like(pos)
    np.add.at(frc, bi, f)
    np.add.at(frc, bj, -f)
    e = float((0.5 * ka * s**2 + 0.25 * kb * s**4).sum())
    dc = pos[surf_w][None, :, :] - pos[surf_d][:, None, :]
    rr = np.hypot(dc[..., 0], dc[..., 1])
    a, b = np.nonzero(rr < rc)
    ec = 0.0
    if len(a):
        rr = rr[a, b]
        u = A * np.exp(-rr / lam)
        f_cut, u_cut = A / lam * np.exp(-rc / lam), A * np.exp(-rc / lam)
        ec = float((u - u_cut + (rr - rc) * f_cut).sum())
        fc = ((u / lam - f_cut) / rr)[:, None] * dc[a, b]
        np.add.at(frc, surf_w[b], fc)
        np.add.at(frc, surf_d[a], -fc)
    return frc, e, ec
