"""A rigid circle sliding with full slip on a linear elastic body, by a primal-dual active set.

The body is given by its stiffness ``K`` (any discretisation: FEM nodes or lattice particles)
and its top-surface degrees of freedom; :func:`influence` condenses it to the surface's
influence matrices, and :func:`solve_active_set` solves the unilateral normal contact on
them (see :mod:`fem_reference.contact` for the method).  Two tilts of the contact are
reported: ``tan_alpha``, the slope of the chord between the contact ends, and
``tan_alpha_fit``, the least-squares slope of the deformed surface over the contact nodes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse.linalg import splu

MIN_CONTACT_NODES = 8
"""Fewer nodes in contact than this cannot resolve the contact: the mesh is refused."""


@dataclass(frozen=True)
class ContactSolution:
    """One solve.  Lengths in R, loads per unit thickness in E R."""

    gap: str
    x_a: float
    x_c: float
    contact_length: float
    load: float
    tangential_load: float
    indentation: float
    tan_alpha: float
    tan_alpha_fit: float
    active_nodes: int
    iterations: int
    x: np.ndarray = field(repr=False)          # contact-node abscissae (deformed if geometric)
    pressure: np.ndarray = field(repr=False)   # pressure at those nodes (force / length)
    nodal_force: np.ndarray = field(repr=False)  # normal nodal force of each contact node


def contact_ends(x, p, active):
    """Contact ends from the outermost active nodes, extrapolating p^2 to zero."""
    idx = np.flatnonzero(active)
    lo, hi = idx[0], idx[-1]

    def end(i0, i1, i_out):
        p0, p1 = p[i0] ** 2, p[i1] ** 2
        if p1 <= p0:
            return x[i0]
        xe = x[i0] - p0 * (x[i1] - x[i0]) / (p1 - p0)
        a, b = sorted((x[i0], x[i_out]))
        return float(min(max(xe, a), b))

    x_a = end(lo, lo + 1, max(lo - 1, 0))
    x_c = end(hi, hi - 1, min(hi + 1, len(x) - 1))
    return x_a, x_c


def chord_tilt(x_a, x_c, R):
    """Slope of the chord between the contact ends of a surface conforming to the circle."""
    s = lambda x: R - math.sqrt(R * R - x * x)  # noqa: E731
    return (s(x_c) - s(x_a)) / (x_c - x_a)


def fit_tilt(x, y):
    """Least-squares slope of the deformed surface points ``(x, y)`` in contact."""
    return float(np.polyfit(x, y, 1)[0])


def surface_slopes(x, y):
    """The least-squares slope and the end-to-end chord's slope of surface points ``(x, y)``
    (at least two, any order): the lattice's ``tan_alpha_lattice`` and ``tan_alpha_chord``
    of the deformed surface in contact, unsigned (dy/dx in the lab frame)."""
    dx = x - x.mean()
    lo, hi = np.argmin(x), np.argmax(x)
    return (float(dx @ (y - y.mean()) / (dx @ dx)),
            float((y[hi] - y[lo]) / (x[hi] - x[lo])))


def hertz_half_width(load, E=1.0, R=1.0):
    """2D Hertz: ``a = sqrt(4 P R / (pi E*))``, with E* = E in plane stress (rigid indenter)."""
    return math.sqrt(4.0 * load * R / (math.pi * E))


def influence(K, free, tdofs, mu):
    """Factorise ``K_ff`` and return the displacements (x, y) of the candidate nodes under a
    unit nodal force ``mu e_x - e_y`` at each of them: ``(Gx, Gy, lu, fx, fy)``."""
    lu = splu(K[free][:, free].tocsc())
    pos = -np.ones(K.shape[0], dtype=np.int64)
    pos[free] = np.arange(len(free))
    fx, fy = pos[tdofs[:, 0]], pos[tdofs[:, 1]]
    n = len(tdofs)
    Gx, Gy = np.empty((n, n)), np.empty((n, n))
    for start in range(0, n, 64):
        cols = np.arange(start, min(start + 64, n))
        rhs = np.zeros((len(free), len(cols)))
        rhs[fx[cols], np.arange(len(cols))] = mu
        rhs[fy[cols], np.arange(len(cols))] = -1.0
        sol = lu.solve(rhs)
        Gx[:, cols] = sol[fx]
        Gy[:, cols] = sol[fy]
    return Gx, Gy, lu, fx, fy


def solve_active_set(Gx, Gy, xt, dx, load, indent, R, E, h, gap, mu, max_iter=200):
    n = len(xt)
    ux = np.zeros(n)
    guess = hertz_half_width(load, E, R) if load is not None else math.sqrt(2 * R * indent)
    active = np.abs(xt) < guess
    c = E          # complementarity scale: nodal force per length of gap
    for it in range(1, max_iter + 1):
        x = xt + ux if gap == "geometric" else xt
        s = R - np.sqrt(np.maximum(R * R - x * x, 0.0))
        A = np.flatnonzero(active)
        m = len(A)
        if m == 0:
            raise ValueError("the load opens no contact")
        G = Gy[np.ix_(A, A)]
        if load is not None:
            M = np.zeros((m + 1, m + 1))
            M[:m, :m] = G
            M[:m, m] = 1.0
            M[m, :m] = 1.0
            sol = np.linalg.solve(M, np.concatenate([s[A], [load]]))
            lam_a, delta = sol[:m], sol[m]
        else:
            lam_a, delta = np.linalg.solve(G, s[A] - indent), indent
        lam = np.zeros(n)
        lam[A] = lam_a
        uy = Gy[:, A] @ lam_a
        ux_new = Gx[:, A] @ lam_a
        gaps = (s - delta) - uy
        new_active = lam - c * gaps > 0
        moved = np.abs(ux_new - ux).max() if gap == "geometric" else 0.0
        ux = ux_new
        if np.array_equal(new_active, active) and moved <= 1e-10 * h:
            break
        active = new_active
    else:
        raise RuntimeError(f"active set did not converge in {max_iter} iterations")
    if active.sum() < MIN_CONTACT_NODES:
        raise ValueError(f"mesh too coarse to resolve the contact: {int(active.sum())} nodes in "
                         f"contact (need {MIN_CONTACT_NODES}); use a finer mesh (a larger "
                         "resolution, a smaller h)")
    if active[0] or active[-1]:
        raise ValueError("the contact reached the end of the refined zone; use a smaller load")
    x = xt + ux if gap == "geometric" else xt
    pressure = lam / dx
    x_a, x_c = contact_ends(x, pressure, active)
    return ContactSolution(
        gap=gap, x_a=x_a, x_c=x_c, contact_length=x_c - x_a, load=float(lam.sum()),
        tangential_load=float(mu * lam.sum()), indentation=float(delta),
        tan_alpha=chord_tilt(x_a, x_c, R),
        tan_alpha_fit=fit_tilt(x[active], (s - delta)[active]),
        active_nodes=int(active.sum()), iterations=it,
        x=x, pressure=pressure, nodal_force=lam)
