"""Plane-stress linear elasticity with scikit-fem, on graded structured triangle meshes.

Material: the 2D Young's modulus ``E`` (force per length per unit strain) and the 2D Poisson
ratio ``nu`` in (-1, 1).  The plane-stress (2D) Lamé constants are
``mu = E / (2 (1 + nu))`` and ``lambda = E nu / (1 - nu^2)``, so that ``sigma = lambda tr(eps)
I + 2 mu eps`` (a 2D lattice is a plane-stress medium, docs/conventions.md).

Elements: vector P1 triangles.  Meshes are tensor products of graded node rows (the static
contact's :func:`graded_nodes`, the impacts' :func:`graded_line`): a uniform spacing ``h``
about the contact, and spacings growing geometrically (ratio ``growth``) to the domain's
edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from skfem import Basis, ElementTriP1, ElementVector, MeshTri, asm
from skfem.models.elasticity import linear_elasticity, plane_stress


def check_nu(nu):
    """The admissible 2D Poisson ratio range is (-1, 1)."""
    if not (isinstance(nu, (int, float)) and math.isfinite(nu) and -1.0 < nu < 1.0):
        raise ValueError(f"nu must be a 2D Poisson ratio in (-1, 1), got {nu}")


def lame_plane_stress(E, nu):
    """``(lambda, mu)`` of plane stress for the 2D modulus ``E`` and ratio ``nu``
    (scikit-fem's ``plane_stress``), after checking them."""
    check_nu(nu)
    if not E > 0:
        raise ValueError(f"E must be > 0, got {E}")
    return plane_stress(E, nu)


def nodal_areas(p, t) -> np.ndarray:
    """The row-sum lumped P1 mass per unit density of the mesh ``p`` (2, n), ``t`` (3, m): a
    third of each triangle's area per vertex (the row sums of the consistent mass matrix)."""
    x, y = p[0, t], p[1, t]
    area = 0.5 * np.abs((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))
    return np.bincount(t.ravel(), weights=np.tile(area / 3.0, 3), minlength=p.shape[1])


def dof_mass(nodal, node_mass) -> np.ndarray:
    """The lumped mass per degree of freedom of a vector P1 basis (``nodal``: its
    ``nodal_dofs``, (2, n)) from the mass per node."""
    m = np.empty(nodal.size)
    m[nodal[0]] = node_mass
    m[nodal[1]] = node_mass
    return m


def graded_offsets(length, h, reach, growth=1.15, hmax=math.inf):
    """Offsets ``0 = s_0 < s_1 < ... = length`` from a point, for the impacts' meshes:
    spacing ``h`` up to ``reach``, then growing by ``growth`` per element up to ``hmax``; the
    last step ends on ``length`` (it absorbs a remainder of up to 1.5 steps)."""
    s = list(np.arange(math.floor(min(reach, length) / h + 1e-9) + 1) * h)
    step = h
    while length - s[-1] > 1e-12 * length:
        step = min(step * growth, hmax)
        rest = length - s[-1]
        if rest <= 1.5 * step:
            s.append(length)
            break
        s.append(s[-1] + step)
    s[-1] = length
    return np.array(s)


def graded_count(length, h, reach, growth, hmax) -> float:
    """About how many intervals :func:`graded_offsets` makes, without making them."""
    uniform = min(reach, length) / h
    rest = max(length - reach, 0.0)
    if growth == 1.0 or hmax <= h:
        return uniform + rest / h
    ramp_steps = math.log(hmax / h) / math.log(growth)
    ramp_length = h * growth * (growth**ramp_steps - 1.0) / (growth - 1.0)
    if ramp_length >= rest:
        return uniform + math.log(1.0 + rest * (growth - 1.0) / (h * growth)) / math.log(growth)
    return uniform + ramp_steps + (rest - ramp_length) / hmax


def graded_nodes(lo, hi, fine_lo, fine_hi, h, growth=1.15):
    """Sorted node coordinates on [lo, hi] for the static contact: ``[fine_lo, fine_hi]``
    split into equal steps of at most ``h`` that end on it exactly, growing by ``growth``
    per element outside it.  Its own rule, not :func:`graded_line`'s: the static tilt is
    the chord between the discrete contact ends, so it moves with where the nodes sit
    about the contact, and a change of rule is a change of results, not a refactor."""
    fine_lo, fine_hi = max(lo, fine_lo), min(hi, fine_hi)
    n = max(1, int(math.ceil((fine_hi - fine_lo) / h)))
    core = np.linspace(fine_lo, fine_hi, n + 1)

    def ramp(start, end, sign):
        pts, x, step = [], start, h
        while sign * (end - x) > 1.5 * step:
            step *= growth
            x += sign * step
            pts.append(x)
        pts.append(end)
        return pts

    left = ramp(fine_lo, lo, -1.0)[::-1] if fine_lo > lo else []
    right = ramp(fine_hi, hi, 1.0) if fine_hi < hi else []
    return np.unique(np.concatenate([left, core, right]))


def graded_line(lo, hi, at, h, reach, growth=1.15, hmax=math.inf):
    """Sorted node coordinates on ``[lo, hi]``, graded away from ``at`` on both sides
    (:func:`graded_offsets` each way): spacing ``h`` within ``reach`` of it, growing
    outside.  ``at`` may be an end (a mesh fine along one edge)."""
    if not lo <= at <= hi:
        raise ValueError(f"the fine point {at:g} must lie in [{lo:g}, {hi:g}]")
    right = graded_offsets(hi - at, h, reach, growth, hmax)
    left = graded_offsets(at - lo, h, reach, growth, hmax)
    xs = np.concatenate([at - left[:0:-1], [at], at + right[1:]])
    xs[0], xs[-1] = lo, hi
    return xs


@dataclass(frozen=True, eq=False)
class Model:
    """An assembled elastic body: mesh, basis and stiffness matrix."""

    mesh: MeshTri
    basis: Basis
    K: object
    E: float
    nu: float

    @property
    def ndofs(self):
        return self.basis.N

    def node_dofs(self, nodes):
        """(len(nodes), 2) array of the x and y DOF of each mesh node."""
        return self.basis.nodal_dofs[:, nodes].T

    def stress(self, u):
        """Element-wise constant stress ``(3, nelements)``: sxx, syy, sxy (P1: constant)."""
        lam, mu = lame_plane_stress(self.E, self.nu)
        p, t = self.mesh.p, self.mesh.t
        ux, uy = u[self.basis.nodal_dofs[0]], u[self.basis.nodal_dofs[1]]
        x, y = p[0, t], p[1, t]
        det = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])
        bx = np.array([y[1] - y[2], y[2] - y[0], y[0] - y[1]]) / det
        by = np.array([x[2] - x[1], x[0] - x[2], x[1] - x[0]]) / det
        exx = (bx * ux[t]).sum(0)
        eyy = (by * uy[t]).sum(0)
        exy = 0.5 * ((by * ux[t]).sum(0) + (bx * uy[t]).sum(0))
        tr = exx + eyy
        return np.array([lam * tr + 2 * mu * exx, lam * tr + 2 * mu * eyy, 2 * mu * exy])


def assemble(xs, ys, E, nu) -> Model:
    """The tensor-product mesh of node rows ``xs``, ``ys`` and its plane-stress stiffness."""
    lam, mu = lame_plane_stress(E, nu)
    mesh = MeshTri.init_tensor(np.asarray(xs, float), np.asarray(ys, float))
    basis = Basis(mesh, ElementVector(ElementTriP1()))
    K = asm(linear_elasticity(lam, mu), basis).tocsr()
    return Model(mesh, basis, K, E, nu)


def save_vtu(model: Model, u, path, point_data=None):
    """Write the mesh with the displacement (and more point data) and the stress as VTU."""
    import meshio            # start-up: loaded only when a field is saved (~55 ms)

    disp = np.column_stack([u[model.basis.nodal_dofs[0]], u[model.basis.nodal_dofs[1]],
                            np.zeros(model.mesh.nvertices)])
    s = model.stress(u)
    data = {"displacement": disp, **(point_data or {})}
    meshio.Mesh(np.column_stack([model.mesh.p.T, np.zeros(model.mesh.nvertices)]),
                [("triangle", model.mesh.t.T)], point_data=data,
                cell_data={"stress_xx": [s[0]], "stress_yy": [s[1]], "stress_xy": [s[2]]}
                ).write(path)
