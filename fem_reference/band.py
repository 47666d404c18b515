"""The band test in plane-stress FEM, with the lattice band test's protocol (docs/conventions.md).

A strip ``[0, L] x [-w/2, w/2]`` (w = 1, L = aspect w) of a continuum with known ``(E, nu)`` is
pulled to the strain 1e-3 with clamped or sliding grips; the apparent ``nu`` and ``E`` are
measured by the protocol of :mod:`fem_reference.protocol`, as in the lattice band test
(least-squares strains over the middle third, or over the whole strip).  With sliding grips
the stress is uniform and the test
returns the material's ``nu`` and ``E``; clamped grips restrain the lateral contraction near the
grips and bias both, the more the shorter the strip: that is the protocol's bias.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np
from scipy.sparse.linalg import spsolve

from .elasticity import assemble, check_nu
from .protocol import GRIPS, STRAIN, check_aspect, gauge_mask, strain_fit


@dataclass(frozen=True)
class FemBand:
    nu: float
    E: float
    grips: str
    aspect: float
    nu_gauge: float
    nu_average: float
    E_gauge: float
    E_average: float
    dofs: int

    def to_dict(self):
        return asdict(self)


def band_fem(nu, grips="clamped", aspect=4.0, E=1.0, h=1 / 24) -> FemBand:
    """Band test of a plane-stress strip; ``h`` is the element size (in units of the width)."""
    check_nu(nu)
    if grips not in GRIPS:
        raise ValueError(f"grips must be one of {', '.join(GRIPS)}, got {grips!r}")
    check_aspect(aspect)
    width, length = 1.0, aspect
    xs = np.linspace(0.0, length, int(np.ceil(length / h)) + 1)
    ys = np.linspace(-width / 2, width / 2, int(np.ceil(width / h)) + 1)
    model = assemble(xs, ys, E, nu)
    p = model.mesh.p
    tol = 1e-9
    left = np.flatnonzero(p[0] < tol)
    right = np.flatnonzero(p[0] > length - tol)
    dl, dr = model.node_dofs(left), model.node_dofs(right)
    disp = STRAIN * length
    if grips == "clamped":
        dofs = np.concatenate([dl[:, 0], dl[:, 1], dr[:, 0], dr[:, 1]])
        vals = np.concatenate([np.zeros(2 * len(left)), np.full(len(right), disp),
                               np.zeros(len(right))])
    else:
        anchor = model.node_dofs([left[np.argmin(np.abs(p[1, left]))]])[0, 1]
        dofs = np.concatenate([dl[:, 0], dr[:, 0], [anchor]])
        vals = np.concatenate([np.zeros(len(left)), np.full(len(right), disp), [0.0]])
    free = np.setdiff1d(np.arange(model.ndofs), dofs)
    u = np.zeros(model.ndofs)
    u[dofs] = vals
    u[free] = spsolve(model.K[free][:, free].tocsc(), -model.K[free][:, dofs] @ vals)
    force = (model.K @ u)[dr[:, 0]].sum()
    pts = p.T
    uu = np.column_stack([u[model.basis.nodal_dofs[0]], u[model.basis.nodal_dofs[1]]])
    g = gauge_mask(pts[:, 0], length)
    exx_g, eyy_g = strain_fit(pts[g], uu[g])
    _, eyy_a = strain_fit(pts, uu)
    sigma = force / width
    return FemBand(nu=nu, E=E, grips=grips, aspect=aspect, nu_gauge=-eyy_g / exx_g,
                   nu_average=-eyy_a / STRAIN, E_gauge=sigma / exx_g, E_average=sigma / STRAIN,
                   dofs=int(model.ndofs))


def bias_table(nu, aspects=(1, 2, 4, 8, 20)):
    """Apparent / true nu and E for both grips over aspect ratios."""
    rows = []
    for grips in GRIPS:
        for a in aspects:
            r = band_fem(nu, grips, float(a))
            rows.append({"grips": grips, "aspect": a, "nu_gauge_ratio": r.nu_gauge / nu,
                         "nu_average_ratio": r.nu_average / nu, "E_gauge_ratio": r.E_gauge,
                         "E_average_ratio": r.E_average})
    return rows
