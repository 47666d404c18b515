"""Quasi-static sliding contact of a rigid circle on a plane-stress body (physics.md §5).

Set-up.  The body occupies ``[-W/2, W/2] x [-D, 0]`` (top surface at y = 0) with its sides and
bottom fixed: ``block="seed"`` is the seed's wall (8R x 2R), ``block="halfplane"`` a block of
400R x 200R standing in for the half-plane.  A rigid circle of radius R, lowest point at
x = 0 and depth ``delta``, slides in +x with full slip: on every contact node the tangential
nodal force is ``mu`` times the normal one, pointing in +x (the surface is dragged along).

Method.  Only the normal condition is unilateral, so a primal-dual active set (semismooth
Newton) iteration on the top-surface nodes solves it exactly: on the active set the surface
follows the circle, off it the pressure is zero; the set is updated from
``lambda - c gap > 0`` until it no longer changes.  The load is given as a normal load ``P``
(then ``delta`` is an unknown) or as an indentation ``delta``.

Gap.  ``linear``: the circle is evaluated at the node's undeformed abscissa x.  ``geometric``:
at the deformed abscissa ``x + u_x`` (a fixed point over ``u_x``).

Tilt.  ``tan alpha`` is the slope of the chord between the contact ends of the deformed
surface, measured from the surface's undeformed direction.  Because the surface conforms to
the circle ``y = -delta + s(x)``, ``s = R - sqrt(R^2 - x^2)``, between the ends, the chord
slope is ``(s(x_c) - s(x_a)) / (x_c - x_a)`` (≈ ``(x_a + x_c) / 2R``), which is also the
mean surface rotation over the contact.  ``x_a`` and ``x_c`` are located between the last
active and first inactive node by extrapolating ``p^2`` (linear near an end, Johnson's exponents
being ``1/2 ± g``) to zero.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.sparse.linalg import splu

from . import theory as th
from .elasticity import assemble, check_nu, graded_nodes

BLOCKS = {"seed": (8.0, 2.0), "halfplane": (400.0, 200.0)}
"""Width and depth of each block, in R."""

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
    active_nodes: int
    iterations: int
    x: np.ndarray = field(repr=False)          # contact-node abscissae (deformed if geometric)
    pressure: np.ndarray = field(repr=False)   # pressure at those nodes (force / length)
    nodal_force: np.ndarray = field(repr=False)  # normal nodal force of each contact node


def _ends(x, p, active):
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


def _chord(x_a, x_c, R):
    s = lambda x: R - math.sqrt(R * R - x * x)  # noqa: E731
    return (s(x_c) - s(x_a)) / (x_c - x_a)


def _mesh_for(a_est, block, h, R):
    width, depth = BLOCKS[block]
    reach = min(1.8 * a_est + 0.1 * R, width / 2 - 0.05 * R)
    xs = graded_nodes(-width / 2, width / 2, -reach, reach, h)
    ys = graded_nodes(-depth, 0.0, -min(1.2 * a_est, depth), 0.0, h)
    return xs, ys, reach


def hertz_half_width(load, E=1.0, R=1.0):
    """2D Hertz: ``a = sqrt(4 P R / (pi E*))``, with E* = E in plane stress (rigid indenter)."""
    return math.sqrt(4.0 * load * R / (math.pi * E))


@dataclass(frozen=True)
class TiltResult:
    """Both solves, the theory at the same contact, and the cost."""

    nu: float
    mu: float
    block: str
    h: float
    x_a: float
    x_c: float
    contact_length: float
    load: float
    tangential_load: float
    indentation: float
    tan_alpha_linear: float
    tan_alpha_geometric: float
    tan_alpha_johnson: float
    tan_alpha_seed: float
    johnson_offset_ratio: float | None
    johnson_pressure_rel_l2: float
    dofs: int
    solve_time_s: float
    setup_time_s: float
    linear: ContactSolution = field(repr=False)
    geometric: ContactSolution = field(repr=False)

    def to_dict(self):
        d = asdict(self)
        for k in ("linear", "geometric"):
            sol = d.pop(k)
            d[f"{k}_iterations"] = sol["iterations"]
            d[f"{k}_active_nodes"] = sol["active_nodes"]
        d.pop("field", None)
        return d


def _check(nu, mu, load, indent, block):
    check_nu(nu)
    if not (math.isfinite(mu) and mu >= 0):
        raise ValueError(f"mu must be >= 0, got {mu}")
    if block not in BLOCKS:
        raise ValueError(f"block must be one of {', '.join(BLOCKS)}, got {block!r}")
    if (load is None) == (indent is None):
        raise ValueError("give exactly one of load and indent")
    value, name = (load, "load") if load is not None else (indent, "indent")
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be > 0 to open a contact, got {value}")
    if value >= 0.5:
        raise ValueError(f"{name} must be < 0.5 (in E R resp. R) for a contact narrower than the "
                         f"indenter, got {value}")


def solve_tilt(nu, mu, load=None, indent=None, block="seed", h=None, E=1.0, R=1.0,
               resolution=40, keep_field=False) -> TiltResult:
    """Solve the sliding contact with both gap definitions and compare with the theory.

    Parameters
    ----------
    nu : 2D Poisson ratio in (-1, 1); mu : friction coefficient >= 0
    load : normal load P per unit thickness (E R), or indent : depth (R); exactly one
    block : ``seed`` (8R x 2R, sides and bottom fixed) or ``halfplane`` (400R x 200R)
    h : element size at the contact; default ``a / resolution`` with ``a`` the Hertz estimate
    keep_field : also return the model and the full displacement of the linear solve
        (``result.field = (model, u)``) for export

    Raises ``ValueError`` on bad input, or when the mesh resolves fewer than
    ``MIN_CONTACT_NODES`` nodes in contact.

    Method: ``K_ff`` is factorised once; the displacements of the contact-candidate nodes
    under unit nodal forces (influence matrices) then turn every active-set iteration of both
    gap variants into a small dense solve.
    """
    _check(nu, mu, load, indent, block)
    a_est = hertz_half_width(load, E, R) if load is not None else math.sqrt(2 * R * indent)
    h = h if h is not None else a_est / resolution
    if not (h > 0 and math.isfinite(h)):
        raise ValueError(f"h must be > 0, got {h}")
    t0 = time.perf_counter()
    xs, ys, reach = _mesh_for(a_est, block, h, R)
    if np.count_nonzero(np.abs(xs) < a_est) < MIN_CONTACT_NODES:
        raise ValueError(f"mesh too coarse to resolve the contact: h = {h:.3g} R leaves fewer "
                         f"than {MIN_CONTACT_NODES} nodes across the contact; use a smaller h")
    model = assemble(xs, ys, E, nu)
    width, depth = BLOCKS[block]
    p = model.mesh.p
    tol = 1e-9 * width
    fixed_nodes = np.flatnonzero((np.abs(np.abs(p[0]) - width / 2) < tol) | (p[1] < -depth + tol))
    top = np.flatnonzero((np.abs(p[1]) < tol) & (np.abs(p[0]) <= reach + tol))
    top = top[np.argsort(p[0, top])]
    fixed = model.node_dofs(fixed_nodes).ravel()
    free = np.setdiff1d(np.arange(model.ndofs), fixed)
    xt = p[0, top]
    influence = _influence(model.K, free, model.node_dofs(top), mu)
    setup = time.perf_counter() - t0
    t1 = time.perf_counter()
    sols = {gap: _active_set(*influence[:2], xt, np.gradient(xt), load, indent, R, E, h, gap, mu)
            for gap in ("linear", "geometric")}
    solve = time.perf_counter() - t1
    lu, fx, fy = influence[2], influence[3], influence[4]
    lin = sols["linear"]
    beta = th.beta_plane_stress(nu)
    t_j = float(th.tan_alpha_johnson(lin.x_a, lin.x_c, mu, beta, R))
    t_s = float(th.tan_alpha_seed(lin.x_a, lin.x_c, mu, nu, R))
    e_fem = 0.5 * (lin.x_a + lin.x_c)
    x_a_j, x_c_j = th.johnson_contact(0.5 * lin.contact_length, mu, beta, R)
    e_j = 0.5 * (x_a_j + x_c_j)
    pj = th.johnson_pressure(lin.x, lin.x_a, lin.x_c, lin.load, mu, beta)
    rel = float(np.linalg.norm(lin.pressure - pj) / np.linalg.norm(pj))
    result = TiltResult(
        nu=nu, mu=mu, block=block, h=h, x_a=lin.x_a, x_c=lin.x_c,
        contact_length=lin.contact_length, load=lin.load, tangential_load=lin.tangential_load,
        indentation=lin.indentation, tan_alpha_linear=lin.tan_alpha,
        tan_alpha_geometric=sols["geometric"].tan_alpha, tan_alpha_johnson=t_j,
        tan_alpha_seed=t_s, johnson_offset_ratio=(e_fem / e_j) if e_j != 0 else None,
        johnson_pressure_rel_l2=rel, dofs=int(model.ndofs), solve_time_s=solve,
        setup_time_s=setup, linear=lin, geometric=sols["geometric"])
    if keep_field:
        f = np.zeros(len(free))
        f[fx] += mu * lin.nodal_force
        f[fy] -= lin.nodal_force
        u = np.zeros(model.ndofs)
        u[free] = lu.solve(f)
        object.__setattr__(result, "field", (model, u))
    return result


def _influence(K, free, tdofs, mu):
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


def lattice_tilt(wall_lattice, ka, mu, load, R=1.0, fixed=("left", "right", "bottom")):
    """The same quasi-static sliding contact on a random lattice instead of a continuum.

    The wall lattice (top at its maximum y) with its harmonic stiffness at rest
    (``latticeimpact.statics.stiffness_matrix``) replaces the FEM model; the rigid circle acts
    on the top-surface particles.  Returns the linear-gap :class:`ContactSolution`.
    """
    from latticeimpact.statics import stiffness_matrix

    pts = wall_lattice.points - [0.0, wall_lattice.points[:, 1].max()]
    K = stiffness_matrix(pts, wall_lattice.bonds, ka)
    fixed_nodes = wall_lattice.on(*fixed)
    free = np.setdiff1d(np.arange(2 * wall_lattice.n),
                        np.concatenate([2 * fixed_nodes, 2 * fixed_nodes + 1]))
    top = np.setdiff1d(wall_lattice.on("top"), fixed_nodes)
    top = top[np.argsort(pts[top, 0])]
    tdofs = np.column_stack([2 * top, 2 * top + 1])
    Gx, Gy, *_ = _influence(K, free, tdofs, mu)
    xt = pts[top, 0]
    h = float(np.diff(xt).mean())
    E = ka                       # only scales the complementarity test, not the solution
    return _active_set(Gx, Gy, xt, np.gradient(xt), load, None, R, E, h, "linear", mu)


def _active_set(Gx, Gy, xt, dx, load, indent, R, E, h, gap, mu, max_iter=200):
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
                         f"contact (need {MIN_CONTACT_NODES}); use a smaller h")
    if active[0] or active[-1]:
        raise ValueError("the contact reached the end of the refined zone; use a smaller load")
    x = xt + ux if gap == "geometric" else xt
    pressure = lam / dx
    x_a, x_c = _ends(x, pressure, active)
    return ContactSolution(
        gap=gap, x_a=x_a, x_c=x_c, contact_length=x_c - x_a, load=float(lam.sum()),
        tangential_load=float(mu * lam.sum()), indentation=float(delta),
        tan_alpha=_chord(x_a, x_c, R), active_nodes=int(active.sum()), iterations=it,
        x=x, pressure=pressure, nodal_force=lam)
