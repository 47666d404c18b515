"""Quasi-static sliding contact of a rigid circle on a plane-stress body (docs/conventions.md).

Set-up.  The body occupies ``[-W/2, W/2] x [-D, 0]`` (top surface at y = 0) with its sides and
bottom fixed: ``block="paper"`` is the paper's wall (8R x 2R), ``block="halfplane"`` a block of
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

from . import theory as th
from .active_set import (MIN_CONTACT_NODES, ContactSolution, hertz_half_width, influence,
                         solve_active_set)
from .elasticity import assemble, check_nu, graded_nodes

BLOCKS = {"paper": (8.0, 2.0), "halfplane": (400.0, 200.0)}
"""Width and depth of each block, in R."""
RESOLUTION = 40
"""The default elements across the contact's Hertz half-width (``h = a / RESOLUTION``)."""
MAX_RESOLUTION = 400
"""The most elements across the contact's half-width: the tilt converges long before (the
default is 40), and the influence matrices grow as its square."""
MAX_DOFS = 2e6
"""The most degrees of freedom of the mesh's uniform zone (about 2 GB with its factors)."""
MU_MAX = 2.0
"""The largest friction coefficient: Eq. (1) is a first-order theory in mu, and above about 2
the active-set iteration of the sliding contact need not converge."""
MAX_CANDIDATES = 2000
"""The most top-surface nodes that may touch: each costs a solve of the factorised stiffness
and a row and column of the influence matrices."""

def _mesh_for(a_est, block, h, R):
    width, depth = BLOCKS[block]
    reach = min(1.8 * a_est + 0.1 * R, width / 2 - 0.05 * R)
    xs = graded_nodes(-width / 2, width / 2, -reach, reach, h)
    ys = graded_nodes(-depth, 0.0, -min(1.2 * a_est, depth), 0.0, h)
    return xs, ys, reach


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
    tan_alpha_fit_linear: float
    tan_alpha_johnson: float
    tan_alpha_paper: float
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
    if not (math.isfinite(mu) and 0 <= mu <= MU_MAX):
        raise ValueError(f"mu must be in [0, {MU_MAX:g}], got {mu}")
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


def _element_size(a_est, h, resolution, block, R, by_load) -> float:
    """The element size at the contact: ``h``, or ``a_est / resolution``; ``ValueError`` past
    the bounds on the resolution, the degrees of freedom and the contact candidates
    (``by_load``: the contact is set by a load, else by an indent)."""
    if h is None:
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"resolution must be a finite number > 0, got {resolution}")
        h = a_est / resolution
    if not (h > 0 and math.isfinite(h)):
        raise ValueError(f"h must be > 0, got {h}")
    across = 2 * min(1.8 * a_est + 0.1 * R, BLOCKS[block][0] / 2) / h   # the fine zone's
    dofs = 2 * across * min(1.2 * a_est, BLOCKS[block][1]) / h            # nodes, about
    if a_est / h > MAX_RESOLUTION or dofs > MAX_DOFS or across > MAX_CANDIDATES:
        raise ValueError(f"h = {h:.3g} R is {a_est / h:.3g} elements across the contact's "
                         f"half-width (the bound is {MAX_RESOLUTION}) and would need about "
                         f"{dofs:.3g} degrees of freedom (the bound is {MAX_DOFS:.3g}) and "
                         f"{across:.3g} contact candidates (the bound is {MAX_CANDIDATES}), "
                         f"with {16 * across * across / 2**30:.3g} GiB of influence matrices; use "
                         "a coarser mesh (a smaller resolution, a larger h) or a larger "
                         f"{'load' if by_load else 'indent'}")
    return h


def _result(nu, mu, block, h, sols, dofs, times, R) -> TiltResult:
    """The tilt's result from both gap variants' solutions ``sols``, against Johnson's and the
    paper's theory; ``times = (solve, setup)`` in s."""
    lin = sols["linear"]
    beta = th.beta_plane_stress(nu)
    t_j = float(th.tan_alpha_johnson(lin.x_a, lin.x_c, mu, beta, R))
    t_s = float(th.tan_alpha_paper(lin.x_a, lin.x_c, mu, nu, R))
    e_fem = 0.5 * (lin.x_a + lin.x_c)
    x_a_j, x_c_j = th.johnson_contact(0.5 * lin.contact_length, mu, beta, R)
    e_j = 0.5 * (x_a_j + x_c_j)
    pj = th.johnson_pressure(lin.x, lin.x_a, lin.x_c, lin.load, mu, beta)
    rel = float(np.linalg.norm(lin.pressure - pj) / np.linalg.norm(pj))
    return TiltResult(
        nu=nu, mu=mu, block=block, h=h, x_a=lin.x_a, x_c=lin.x_c,
        contact_length=lin.contact_length, load=lin.load, tangential_load=lin.tangential_load,
        indentation=lin.indentation, tan_alpha_linear=lin.tan_alpha,
        tan_alpha_fit_linear=lin.tan_alpha_fit,
        tan_alpha_geometric=sols["geometric"].tan_alpha, tan_alpha_johnson=t_j,
        tan_alpha_paper=t_s, johnson_offset_ratio=(e_fem / e_j) if e_j != 0 else None,
        johnson_pressure_rel_l2=rel, dofs=dofs, solve_time_s=times[0],
        setup_time_s=times[1], linear=lin, geometric=sols["geometric"])


def solve_tilt(nu, mu, load=None, indent=None, block="paper", h=None, E=1.0, R=1.0,
               resolution=RESOLUTION, keep_field=False) -> TiltResult:
    """Solve the sliding contact with both gap definitions and compare with the theory.

    Parameters
    ----------
    nu : 2D Poisson ratio in (-1, 1); mu : friction coefficient >= 0
    load : normal load P per unit thickness (E R), or indent : depth (R); exactly one
    block : ``paper`` (8R x 2R, sides and bottom fixed) or ``halfplane`` (400R x 200R)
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
    h = _element_size(a_est, h, resolution, block, R, load is not None)
    t0 = time.perf_counter()
    xs, ys, reach = _mesh_for(a_est, block, h, R)
    if np.count_nonzero(np.abs(xs) < a_est) < MIN_CONTACT_NODES:
        raise ValueError(f"mesh too coarse to resolve the contact: h = {h:.3g} R leaves fewer "
                         f"than {MIN_CONTACT_NODES} nodes across the contact; use a finer mesh "
                         "(a larger resolution, a smaller h)")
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
    matrices = influence(model.K, free, model.node_dofs(top), mu)
    setup = time.perf_counter() - t0
    t1 = time.perf_counter()
    sols = {gap: solve_active_set(*matrices[:2], xt, np.gradient(xt), load, indent, R, E, h,
                                  gap, mu)
            for gap in ("linear", "geometric")}
    solve = time.perf_counter() - t1
    lu, fx, fy = matrices[2:]
    lin = sols["linear"]
    result = _result(nu, mu, block, h, sols, int(model.ndofs), (solve, setup), R)
    if keep_field:
        f = np.zeros(len(free))
        f[fx] += mu * lin.nodal_force
        f[fy] -= lin.nodal_force
        u = np.zeros(model.ndofs)
        u[free] = lu.solve(f)
        object.__setattr__(result, "field", (model, u))
    return result
