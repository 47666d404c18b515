"""Statics of a lattice: the harmonic stiffness matrix and the band test (physics.md §3).

Band test: a strip ``[0, L] x [-w/2, w/2]`` of the random lattice, built by this package's own
generator with a body's density, spring constant and minimum distance, is pulled axially by
its grips (the particles on its left and right sides) to a small strain, and relaxed
statically (the quartic term vanishes to first order at rest).

- ``clamped`` grips: the left grip is fixed, the right one moved by ``(eps L, 0)``;
- ``sliding`` grips: only the axial displacement of the grips is imposed (one particle of the
  left grip is also held vertically, against the rigid translation).

Strains come from a least-squares fit ``u_x = a + e_xx x + c y``, ``u_y = b + e_yy y + d x``
over the particles of the gauge section (the middle third of the length), or over every
particle (the full-length average, with ``e_xx = eps``).  ``nu = -e_yy / e_xx`` and the 2D
Young's modulus ``E = (F / w) / e_xx``, F being the grip's reaction force.  The FEM band test in
``fem_reference.band`` applies the same protocol to a continuum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from .lattice import rect_lattice

GRIPS = ("clamped", "sliding")
STRAIN = 1e-3


def stiffness_matrix(points, bonds, ka) -> sp.csr_matrix:
    """Harmonic stiffness ``K = sum_bonds ka e e^T`` (2n x 2n, DOF ``2i + axis``) at rest."""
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


def strain_fit(x, u):
    """Least-squares ``(e_xx, e_yy)`` of displacements ``u`` (m, 2) at points ``x`` (m, 2)."""
    A = np.column_stack([np.ones(len(x)), x[:, 0], x[:, 1]])
    cx = np.linalg.lstsq(A, u[:, 0], rcond=None)[0]
    cy = np.linalg.lstsq(A, u[:, 1], rcond=None)[0]
    return float(cx[1]), float(cy[2])


def gauge_mask(x, length):
    """The middle third of the length: the gauge section, away from the grips."""
    return (x >= length / 3) & (x <= 2 * length / 3)


@dataclass(frozen=True)
class BandResult:
    nu_gauge: float
    nu_average: float
    E_gauge: float
    E_average: float
    grips: str
    aspect: float
    n: int


def _solve(K, fixed_dofs, fixed_values, ndof):
    free = np.setdiff1d(np.arange(ndof), fixed_dofs)
    u = np.zeros(ndof)
    u[fixed_dofs] = fixed_values
    rhs = -K[free][:, fixed_dofs] @ fixed_values
    u[free] = spsolve(K[free][:, free].tocsc(), rhs)
    return u


def band_test(density, ka, seed, *, aspect=4.0, width=2.0, grips="clamped",
              min_distance=0.6) -> BandResult:
    """Band test of a random-lattice strip ``aspect * width`` long.

    ``density`` is the body's particles per unit area (R^-2), ``ka`` its spring constant.
    """
    if grips not in GRIPS:
        raise ValueError(f"grips must be one of {', '.join(GRIPS)}, got {grips!r}")
    if not aspect > 0:
        raise ValueError(f"aspect must be > 0, got {aspect}")
    length = aspect * width
    n = int(round(density * length * width))
    lat = rect_lattice(n, length, width, seed, min_distance)
    pts = lat.points + [length / 2, -width / 2]          # [0, L] x [-w/2, w/2]
    K = stiffness_matrix(pts, lat.bonds, ka)
    left, right = lat.on("left"), lat.on("right")
    disp = STRAIN * length
    if grips == "clamped":
        dofs = np.concatenate([2 * left, 2 * left + 1, 2 * right, 2 * right + 1])
        vals = np.concatenate([np.zeros(2 * len(left)), np.full(len(right), disp),
                               np.zeros(len(right))])
    else:
        anchor = left[np.argmin(np.abs(pts[left, 1]))]
        dofs = np.concatenate([2 * left, 2 * right, [2 * anchor + 1]])
        vals = np.concatenate([np.zeros(len(left)), np.full(len(right), disp), [0.0]])
    u = _solve(K, dofs, vals, 2 * lat.n).reshape(-1, 2)
    force = (K @ u.ravel()).reshape(-1, 2)[right, 0].sum()
    g = gauge_mask(pts[:, 0], length)
    exx_g, eyy_g = strain_fit(pts[g], u[g])
    _, eyy_a = strain_fit(pts, u)
    sigma = force / width
    return BandResult(nu_gauge=-eyy_g / exx_g, nu_average=-eyy_a / STRAIN,
                      E_gauge=sigma / exx_g, E_average=sigma / STRAIN, grips=grips,
                      aspect=aspect, n=lat.n)


def body_band(scene, body, seeds=10, **kwargs) -> dict:
    """Band test of a scene's ``disk`` or ``wall`` lattice over ``seeds`` seeds:
    mean and sd of nu (gauge and average) and E."""
    if body == "disk":
        density = scene.disk.n / (np.pi * scene.disk.radius**2)
        mat, md = scene.disk.material, scene.disk.min_distance
    elif body == "wall":
        density = scene.wall.n / (scene.wall.width * scene.wall.height)
        mat, md = scene.wall.material, scene.wall.min_distance
    else:
        raise ValueError(f"body must be disk or wall, got {body!r}")
    if not (isinstance(seeds, int) and seeds >= 2):
        raise ValueError(f"seeds must be an integer >= 2, got {seeds!r}")
    res = [band_test(density, mat.ka, s, min_distance=md, **kwargs) for s in range(seeds)]
    out = {"body": body, "seeds": seeds, "ka": mat.ka, "density": density,
           "grips": res[0].grips, "aspect": res[0].aspect, "n": res[0].n}
    for name in ("nu_gauge", "nu_average", "E_gauge", "E_average"):
        v = np.array([getattr(r, name) for r in res])
        out[f"{name}_mean"], out[f"{name}_sd"] = float(v.mean()), float(v.std(ddof=1))
    out["nu_mean"], out["nu_sd"] = out["nu_gauge_mean"], out["nu_gauge_sd"]
    out["E_mean"], out["E_sd"] = out["E_gauge_mean"], out["E_gauge_sd"]
    return out
