"""The harmonic stiffness of a lattice about its rest state: central springs and bond bending.

The frequency estimate (:func:`latticeimpact.model.system.hessian_omega`), the band test and
the quasi-static contact (:mod:`latticeimpact.runs.statics`) all use it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp


def stiffness_matrix(points, bonds, ka, angles=None, kt=None) -> sp.csr_matrix:
    """Harmonic stiffness ``K = sum_bonds ka e e^T`` (2n x 2n, DOF ``2i + axis``) at rest,
    plus ``sum_angles kt g g^T`` (``g = grad theta``) for bond-bending springs ``angles``
    ((na, 3) rows (i, j, vertex), :func:`latticeimpact.model.lattice.triangle_angles`)."""
    k = _central(points, bonds, ka)
    if angles is not None and len(angles):
        k = k + _bending(points, np.asarray(angles), np.broadcast_to(kt, (len(angles),)))
    return k


def _bending(points, angles, kt):
    i, j, v = angles.T
    u, w = points[i] - points[v], points[j] - points[v]
    gu = np.column_stack([u[:, 1], -u[:, 0]]) / (u**2).sum(axis=1)[:, None]
    gw = np.column_stack([-w[:, 1], w[:, 0]]) / (w**2).sum(axis=1)[:, None]
    grad = np.concatenate([gu, gw, -gu - gw], axis=1)                   # (na, 6)
    dof = np.column_stack([2 * i, 2 * i + 1, 2 * j, 2 * j + 1, 2 * v, 2 * v + 1])
    vals = kt[:, None, None] * grad[:, :, None] * grad[:, None, :]
    rows = np.broadcast_to(dof[:, :, None], vals.shape)
    cols = np.broadcast_to(dof[:, None, :], vals.shape)
    return sp.csr_matrix((vals.ravel(), (rows.ravel(), cols.ravel())),
                         shape=(2 * len(points), 2 * len(points)))


def _central(points, bonds, ka):
    n = len(points)
    bi, bj = bonds[:, 0], bonds[:, 1]
    d = points[bj] - points[bi]
    e = d / np.hypot(d[:, 0], d[:, 1])[:, None]
    ka = np.broadcast_to(ka, (len(bonds),))
    rows, cols, vals = [], [], []
    for a in range(2):
        for b in range(2):
            kab = ka * e[:, a] * e[:, b]
            for p, q, sign in ((bi, bi, 1), (bj, bj, 1), (bi, bj, -1), (bj, bi, -1)):
                rows.append(2 * p + a)
                cols.append(2 * q + b)
                vals.append(sign * kab)
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(2 * n, 2 * n))
