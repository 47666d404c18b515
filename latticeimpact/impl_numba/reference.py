"""Straightforward force kernels, kept to pin the optimized ones and to time them against.

``reference_forces`` is the plain numba loop: every bond with its own stiffness and energy,
and the contact by brute force over every (disk surface, wall contact surface) pair, no
neighbour list.  ``numpy_forces`` is the same physics vectorised with NumPy.  Tests require
the production kernel (:func:`.kernels.compute_forces`) to give the same forces and energies
to round-off.  ``repeat_*`` run either ``n`` times in one kernel, for the benchmark.
"""

from __future__ import annotations

import numpy as np

from .conf import kernel
from .formulae import bend_angle, bend_energy, contact_pair, spring_energy, spring_tension
from .kernels import compute_forces


@kernel
def reference_forces(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, law, out):
    """All forces into ``frc``; ``out = [e_springs, e_contact, fx_disk, fy_disk, active]``.

    ``bi``, ``bj``: particle indices (nb,); ``ka``, ``kb``: per bond; ``law``: the contact
    law (:func:`latticeimpact.physics.exp_contact`)."""
    frc[:, :] = 0.0
    e = 0.0
    for k in range(bi.shape[0]):
        i = bi[k]
        j = bj[k]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r = np.sqrt(dx * dx + dy * dy)
        s = r - rest[k]
        e += spring_energy(s, ka[k], kb[k])
        g = spring_tension(s, ka[k], kb[k]) / r
        frc[i, 0] += g * dx
        frc[i, 1] += g * dy
        frc[j, 0] -= g * dx
        frc[j, 1] -= g * dy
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
            if r >= law.rc:
                continue
            u, push = contact_pair(r, law)
            ec += u
            g = push / r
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


def numpy_forces(pos, bi, bj, rest, ka, kb, surf_d, surf_w, law):
    """The same forces with NumPy (the physics layer's formulas on arrays); returns
    ``(frc, e_springs, e_contact)``."""
    d = pos[bj] - pos[bi]
    r = np.hypot(d[:, 0], d[:, 1])
    s = r - rest
    g = spring_tension.py_func(s, ka, kb) / r
    f = g[:, None] * d
    frc = np.zeros_like(pos)
    np.add.at(frc, bi, f)
    np.add.at(frc, bj, -f)
    e = float(spring_energy.py_func(s, ka, kb).sum())
    dc = pos[surf_w][None, :, :] - pos[surf_d][:, None, :]
    rr = np.hypot(dc[..., 0], dc[..., 1])
    a, b = np.nonzero(rr < law.rc)
    ec = 0.0
    if len(a):
        rr = rr[a, b]
        u, push = contact_pair.py_func(rr, law)
        ec = float(u.sum())
        fc = (push / rr)[:, None] * dc[a, b]
        np.add.at(frc, surf_w[b], fc)
        np.add.at(frc, surf_d[a], -fc)
    return frc, e, ec


@kernel
def reference_bending(pos, frc, angles, theta0, kt):
    """Add the bond-bending forces of ``angles`` ((na, 3) rows (i, j, vertex), one ``kt`` per
    angle) to ``frc`` by the chain rule written out per particle; return their energy."""
    e = 0.0
    for a in range(angles.shape[0]):
        i, j, k = angles[a, 0], angles[a, 1], angles[a, 2]
        u = pos[i] - pos[k]
        v = pos[j] - pos[k]
        d = bend_angle(u[0], u[1], v[0], v[1]) - theta0[a]
        e += bend_energy(d, kt[a])
        du = np.array([u[1], -u[0]]) / (u[0] ** 2 + u[1] ** 2)       # d theta / d x_i
        dv = np.array([-v[1], v[0]]) / (v[0] ** 2 + v[1] ** 2)       # d theta / d x_j
        frc[i] -= kt[a] * d * du
        frc[j] -= kt[a] * d * dv
        frc[k] += kt[a] * d * (du + dv)
    return e


@kernel
def repeat_forces(pos, frc, bonds, contact, nlist, tally, n):
    """``n`` production force evaluations (:func:`.kernels.compute_forces`), for timing."""
    for _ in range(n):
        compute_forces(pos, frc, bonds, contact, nlist, tally, False)


@kernel
def repeat_reference_forces(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, law, out, n):
    """``n`` evaluations of :func:`reference_forces`, for timing."""
    for _ in range(n):
        reference_forces(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, law, out)
