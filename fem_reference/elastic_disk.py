"""The elastic FEM disk: its mesh, and its node-to-segment contact with the elastic wall.

The disk (docs/continuum.md) is a P1 plane-stress disk of radius ``R`` centred at the origin,
its lowest point ``P = (0, -R)`` the point that first touches the wall.  The mesh
(:func:`disk_mesh`) is graded toward ``P``: its nodes lie on arcs of circles about ``P`` at
the distances ``d_k`` given by the caller (uniform, ``h``, near ``P``, then growing), spaced
along each arc by the local layer spacing, plus boundary nodes on the circle at about the
same spacing; the right half ``x >= 0`` is triangulated by Delaunay (scipy) and mirrored, so
the mesh is exactly its own mirror image about ``x = 0``.

The body (:class:`Corotated`) is linear elastic in its own rotating frame, so that a spin
driven by friction is not read as a strain.

Contact (:func:`segment_contact_multipliers`): node-to-segment, one pass.  The disk's boundary
nodes are the slaves, the wall's top polyline the master.  The forward-increment Lagrange
multipliers of N. J. Carpenter, R. L. Taylor and M. G. Katona, "Lagrange constraints for
transient finite element surface contact", IJNME 32 (1991) 103-128 (their section 3, the
slave node against a master segment): the force on a slave, ``F = lambda_n n + lambda_t t``,
acts at ``t_n`` and puts it exactly on or outside its segment at ``t_{n+1}``; minus ``F`` is
distributed to the segment's two nodes by the linear shape functions ``(1 - xi, xi)``, so the
contact's forces on the two bodies sum to zero exactly.  With Coulomb friction a slave sticks
to the master's material point over the step or slides with ``|lambda_t| = mu lambda_n``
against its slip (their section 4).  The wall's top nodes are shared by neighbouring slaves,
so the slaves couple through them: the unknowns are the corrections ``c`` of the master
nodes' positions at ``t_{n+1}``; given ``c`` each slave (a lumped mass of its own) solves its
constraint in closed form, and ``c`` is the root of a piecewise-linear map in ``2 x`` (the
number of master nodes involved), found exactly (to round-off) by a semismooth Newton
iteration with a backtracking line search on the residual.  The segment, its normal and the
slave's parameter ``xi`` are those at ``t_n``; the gap is evaluated at the predicted
positions, linear in the corrections.

Error of the method.  As for the rigid disk, each slave's arrival on the wall is a perfectly
inelastic collision of that slave with its segment's nodes: a loss of order ``rho h^2 w^2``
per arrival, ``w`` the relative normal velocity, that vanishes with ``h``, and the whole
frictionless energy error apart from the central differences' ``O(dt^2)``.  One pass keeps the
slaves out of the wall, not the wall's nodes out of the disk: a wall node between two slaves
may lie inside the disk's polygon by the disk's sagitta ``h^2 / (8 R)`` (1.25e-5 R at h =
0.01), far below the indentation.

Nothing here knows the lattice, and nothing here imports :mod:`fem_reference.dynamics`: the
driver (:func:`fem_reference.dynamics.simulate`) passes plain arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay
from skfem import Basis, ElementTriP1, ElementVector, MeshTri, asm
from skfem.models.elasticity import linear_elasticity

from .elasticity import dof_mass, lame_plane_stress, nodal_areas
from .kernels import segment_newton, segments
from .stepping import Bookkeeping, Run

NEWTON_MAX_ITER = 60
LINE_SEARCH_HALVINGS = 30
BOUNDARY_MARGIN = 0.5
"""Interior nodes closer than this many local spacings to the circle or the axis are
dropped: the boundary and axis nodes stand there."""


# -------------------------------------------------------------------------------- the mesh
def disk_mesh(radius, layers):
    """The P1 mesh of the disk of radius ``radius`` about the origin, graded toward its
    lowest point ``P = (0, -R)``.

    ``layers`` (K+1,): increasing distances from ``P``, ``0 = d_0 < ... < d_K = 2 R``; the
    local mesh size at distance ``d`` from ``P`` is the layer spacing ``d_{k+1} - d_k`` there.
    Returns ``(p, t, boundary)``: nodes ``(2, n)``, counter-clockwise triangles ``(3, m)``
    and the boundary nodes ``(nb,)`` in counter-clockwise order starting at ``P`` (node 0).
    Raises ``ValueError`` if the Delaunay triangulation drops a node or does not cover the
    half disk (it never did on the meshes of the tests).
    """
    R = float(radius)
    d = np.asarray(layers, dtype=float)
    if not (d[0] == 0.0 and abs(d[-1] - 2 * R) <= 1e-12 * R and np.all(np.diff(d) > 0)):
        raise ValueError("layers must increase from 0 to 2 R")
    spacing = np.diff(d)

    def size(dist):
        return np.interp(dist, d[:-1], spacing)

    # the axis x = 0: P, one node per layer, the top
    axis = np.column_stack([np.zeros(len(d)), -R + d])
    ring, inner = _ring(d, spacing, R), _inner(d, spacing, R, size)
    half = np.concatenate([axis, ring, inner])
    tri = Delaunay(half).simplices.T
    tri = _oriented(half, tri)
    area = _areas(half, tri)
    tri = tri[:, area > 1e-12 * spacing.min() ** 2]
    used = np.zeros(len(half), dtype=bool)
    used[tri.ravel()] = True
    poly = np.concatenate([axis[::-1], ring])      # the half disk's polygon: top, P, ring
    poly_area = 0.5 * abs(np.dot(poly[:, 0], np.roll(poly[:, 1], -1))
                          - np.dot(poly[:, 1], np.roll(poly[:, 0], -1)))
    if not used.all() or abs(_areas(half, tri).sum() - poly_area) > 1e-9 * poly_area:
        raise ValueError("the disk's Delaunay triangulation does not cover the half disk")
    return _mirrored(half, tri, len(axis), len(ring))


def _ring(d, spacing, R):
    """The right half of the circle's nodes: the layers' arcs meet it at the central angles
    2 asin(d_k / 2R) from P; each interval is split to the layer's spacing."""
    theta = 2.0 * np.arcsin(np.clip(d / (2 * R), 0.0, 1.0))
    bth = []
    for k in range(1, len(d) - 1):
        lo, hi = theta[k], theta[k + 1]
        parts = max(1, math.ceil((hi - lo) * R / spacing[k] - 1e-9))
        bth.extend(lo + (hi - lo) * np.arange(parts) / parts)
    first = max(1, math.ceil(theta[1] * R / spacing[0] - 1e-9))
    bth = np.concatenate([theta[1] * np.arange(1, first) / first, bth])
    bth = bth[(bth > 0) & (bth < math.pi)]
    return np.column_stack([R * np.sin(bth), -R * np.cos(bth)])


def _inner(d, spacing, R, size):
    """The interior nodes: the arcs about P, x > 0, away from the circle and the axis by
    :data:`BOUNDARY_MARGIN` local spacings."""
    inner = []
    for k in range(1, len(d) - 1):
        phi_max = math.acos(d[k] / (2 * R))
        n = max(1, round(phi_max * d[k] / spacing[k]))
        phi = phi_max * np.arange(1, n) / n
        pts = np.column_stack([d[k] * np.sin(phi), -R + d[k] * np.cos(phi)])
        s = size(d[k])
        keep = (R - np.hypot(pts[:, 0], pts[:, 1]) >= BOUNDARY_MARGIN * s) & \
               (pts[:, 0] >= BOUNDARY_MARGIN * s)
        inner.append(pts[keep])
    return np.concatenate(inner) if inner else np.zeros((0, 2))


def _mirrored(half, tri, na, nring):
    """The whole disk from its right half: the axis nodes (the first ``na``) are shared, the
    others get an image at -x.  Returns ``(p, t, boundary)`` as :func:`disk_mesh`."""
    right = np.arange(na, len(half))
    image = np.arange(len(half))
    image[right] = len(half) + np.arange(len(right))
    p = np.ascontiguousarray(np.concatenate([half, half[right] * np.array([-1.0, 1.0])]).T)
    t = np.concatenate([tri, _oriented(p.T, image[tri])], axis=1)
    ring_nodes = na + np.arange(nring)               # counter-clockwise from P on the right
    boundary = np.concatenate([[0], ring_nodes, [na - 1], image[ring_nodes][::-1]])
    return p, t, boundary


def _areas(p, t):
    x, y = p[t, 0], p[t, 1]
    return 0.5 * ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]))


def _oriented(p, t):
    t = t.copy()
    neg = _areas(p, t) < 0
    t[[1, 2]] = np.where(neg, t[[2, 1]], t[[1, 2]])
    return t


def min_angle_deg(p, t):
    """The smallest interior angle of the triangles ``t`` (3, m) of the nodes ``p`` (2, n)."""
    x = p[:, t]                                     # (2, 3, m)
    out = np.inf
    for i in range(3):
        a = x[:, (i + 1) % 3] - x[:, i]
        b = x[:, (i + 2) % 3] - x[:, i]
        cos = (a * b).sum(0) / np.sqrt((a * a).sum(0) * (b * b).sum(0))
        out = min(out, float(np.degrees(np.arccos(np.clip(cos, -1, 1))).min()))
    return out


# ------------------------------------------------------------------------------- the body
@dataclass(frozen=True, eq=False)
class DiskModel:
    """The assembled elastic disk, a free body (no fixed DOF).

    Numbers: the 2D modulus ``E``, ``nu``, the areal density ``rho`` (mass over the mesh's
    area), the ``mass`` (the input M, exactly), ``inertia`` (the lumped masses' moment about
    their centre of mass), ``radius`` and the finest size ``h``.  Arrays: ``p`` (2, n) the
    nodes about the circle's centre; ``t`` (3, m); ``K`` (2n, 2n) CSR stiffness; ``mass``
    (2n,) lumped mass per DOF; ``nodal`` (2, n) the x and y DOF of each node; ``boundary``
    (nb,) the circle's nodes, counter-clockwise from the lowest point (node 0); ``com`` (2,)
    the centre of mass about the circle's centre; ``area`` the mesh's area (``pi R^2`` less
    the polygon's sagittae).
    """

    E: float
    nu: float
    rho: float
    mass_total: float
    inertia: float
    radius: float
    h: float
    area: float
    min_angle_deg: float
    p: np.ndarray
    t: np.ndarray
    K: object
    mass: np.ndarray
    nodal: np.ndarray
    boundary: np.ndarray
    com: np.ndarray

    @property
    def ndofs(self):
        return len(self.mass)


def disk_model(radius, E, nu, mass, layers) -> DiskModel:
    """Mesh the disk (:func:`disk_mesh` on ``layers``) and assemble its plane-stress
    stiffness and its lumped mass: the row sums of the consistent P1 mass matrix (a third of
    each triangle's area per vertex, as for the wall), at the density that gives the mesh the
    mass ``mass`` exactly."""
    p, t, boundary = disk_mesh(radius, layers)
    mesh = MeshTri(p, t)
    basis = Basis(mesh, ElementVector(ElementTriP1()))
    lam, mu = lame_plane_stress(E, nu)
    K = asm(linear_elasticity(lam, mu), basis).tocsr()
    node_area = nodal_areas(p, t)
    area = float(node_area.sum())
    rho = mass / area
    node_mass = rho * node_area
    nodal = basis.nodal_dofs
    m = dof_mass(nodal, node_mass)
    com = (p * node_mass).sum(1) / node_mass.sum()
    r2 = ((p - com[:, None]) ** 2).sum(0)
    return DiskModel(E=float(E), nu=float(nu), rho=float(rho), mass_total=float(mass),
                     inertia=float(node_mass @ r2), radius=float(radius),
                     h=float(layers[1] - layers[0]), area=area,
                     min_angle_deg=min_angle_deg(p, t), p=p, t=t, K=K, mass=m, nodal=nodal,
                     boundary=boundary, com=com)



# ---------------------------------------------------------------------------- the contact
def segment_contact_multipliers(gap, slip, n, t, m_slave, *, a, b, xi, m_master, dt2,
                                friction):
    """Forward-increment Lagrange multipliers (Carpenter, Taylor & Katona 1991) of ``k``
    slave nodes against master segments whose ``nm`` nodes are shared.

    ``gap`` (k,): each slave's predicted gap to its segment at ``t_{n+1}`` (< 0: inside);
    ``slip`` (k,): its predicted tangential increment over the step relative to the
    segment's material point; ``n``, ``t`` (k, 2): the master surface's outward normal at the
    slave's point (:func:`.kernels.segments`, interpolated) and the tangent ``t = n x z``;
    ``m_slave`` (k,); ``a``, ``b`` (k,): the segment's two nodes (indices into ``m_master``
    (nm,), the master nodes' lumped masses); ``xi`` (k,): the slave's parameter on its
    segment, shape functions ``(1 - xi, xi)``; ``dt2`` the position factor ``dt^2``.

    The slave's force ``F = lambda_n n + lambda_t t`` moves it by ``dt2 F / m``; its segment's
    nodes get ``-(1 - xi) F`` and ``-xi F``.  Given the masters' corrections ``c`` (nm, 2),
    with ``W = (1 - xi) c_a + xi c_b`` the correction of the slave's master point, each slave
    solves its own constraint:

        lambda_n = (m / dt2) max(0, n . W - gap),
        lambda_t = clip((m / dt2) (t . W - slip), -mu lambda_n, mu lambda_n),

    so ``c`` is the root of ``r(c) = c + dt2 M^{-1} sum_s N_s F_s(c)``, piecewise linear in
    ``2 nm`` dimensions: semismooth Newton from ``c = 0`` with a backtracking line search on
    ``|r|``, to ``|r| <= 1e-13`` of the corrections' scale.  Frictionless, ``r`` is the
    gradient of a strongly convex piecewise-quadratic function and the iteration finds its
    minimiser exactly.  The iteration is compiled (:func:`.kernels.segment_newton`).

    Returns ``(lambda_n, lambda_t, c, iterations)``.
    """
    ln, lt, c, it = segment_newton(
        np.ascontiguousarray(gap, dtype=float), np.ascontiguousarray(slip, dtype=float),
        np.ascontiguousarray(n, dtype=float), np.ascontiguousarray(t, dtype=float),
        np.asarray(m_slave, dtype=float) / dt2, np.asarray(a, dtype=np.int64),
        np.asarray(b, dtype=np.int64), np.ascontiguousarray(xi, dtype=float),
        dt2 / np.repeat(np.asarray(m_master, dtype=float), 2), float(friction),
        NEWTON_MAX_ITER, LINE_SEARCH_HALVINGS)
    if it < 0:
        raise RuntimeError(f"the node-to-segment contact's Newton iteration did not converge "
                           f"in {NEWTON_MAX_ITER} iterations")
    return ln, lt, c.reshape(len(m_master), 2), it


# ---------------------------------------------------------------- the corotational body
class Corotated:
    """The disk's elastic energy in its own rotating frame (corotational small strain).

    Small-strain elasticity is not invariant under rotation: a disk spun by friction through
    an angle ``theta`` reads the rigid rotation as a strain of order ``theta`` and answers with
    spurious internal forces, whose moment breaks the balance of angular momentum (the disk's
    spin then no longer follows the contact's moment, and its COR moves by 0.02-0.04 at the
    paper's scene).  Here the strain is measured after removing one best-fit rotation of the
    whole body, as in C. A. Felippa and B. Haugen, "A unified formulation of small-strain
    corotational finite elements: I. Theory", CMAME 194 (2005) 2285-2335, with a single
    body frame instead of one per element (the disk's deformation is small; its rotation is
    not):

        x' = x - x_c,   theta = atan2(sum m X0 x x', sum m X0 . x'),
        d = R(theta)^T x' - X0,   E = d^T K d / 2,

    ``X0`` the nodes about their centre of mass in the reference, ``x_c`` the current centre
    of mass, ``m`` the lumped masses.  The force is the exact gradient of ``E``:

        f_i = -dE/dx_i = R g_i - tau m_i J R X0_i / rho,   g = -K d,

    with ``tau = sum d_i x g_i``, ``rho = sum m X0 . R^T x'`` and ``J`` the rotation by 90
    degrees, so that the internal forces sum to zero and have no moment about ``x_c`` at any
    rotation; at ``theta = 0`` and small ``d`` it is the linear force ``-K u``.
    """

    def __init__(self, disk: DiskModel, reference: np.ndarray):
        self.K = disk.K
        self.dx, self.dy = disk.nodal
        if not (np.array_equal(self.dx, 2 * np.arange(len(self.dx)))
                and np.array_equal(self.dy, self.dx + 1)):
            raise ValueError("the disk's DOFs must be interleaved (x0, y0, x1, y1, ...)")
        self.m = disk.mass[self.dx]
        self.ref = reference                                 # (n, 2)
        self.X0 = reference - self.m @ reference / self.m.sum()
        self.d = np.zeros(disk.ndofs)
        self.theta = 0.0
        self.center = self.m @ reference / self.m.sum()

    def forces(self, u):
        """The internal forces ``(2n,)`` at the displacement ``u`` and the elastic energy;
        sets ``theta`` and ``center`` (the centre of mass) at ``u``."""
        X0, m = self.X0, self.m                   # the DOFs are interleaved: (n, 2) views
        x = self.ref + u.reshape(-1, 2)
        self.center = m @ x / m.sum()
        x -= self.center
        S = m @ (X0[:, 0] * x[:, 1] - X0[:, 1] * x[:, 0])
        C = m @ (X0[:, 0] * x[:, 0] + X0[:, 1] * x[:, 1])
        self.theta = theta = math.atan2(S, C)
        c, s = math.cos(theta), math.sin(theta)
        qx, qy = c * x[:, 0] + s * x[:, 1], -s * x[:, 0] + c * x[:, 1]     # R^T x'
        d = self.d
        d[0::2], d[1::2] = qx - X0[:, 0], qy - X0[:, 1]
        g = -(self.K @ d)
        gx, gy = g[0::2], g[1::2]
        tau = float((d[0::2] * gy - d[1::2] * gx).sum())
        rho = float(m @ (X0[:, 0] * qx + X0[:, 1] * qy))
        rx, ry = c * X0[:, 0] - s * X0[:, 1], s * X0[:, 0] + c * X0[:, 1]   # R X0
        f = np.empty_like(g)
        f[0::2] = c * gx - s * gy + tau * m * ry / rho                        # -tau m J R X0
        f[1::2] = s * gx + c * gy - tau * m * rx / rho
        return f, -0.5 * float(d @ g)


# ---------------------------------------------------------------------------- the stepper
CLEAR_FRACTION = 0.05
"""The elastic disk's collision ends when its centre of mass moves away and no slave has
touched for this fraction of the contact so far.  Its boundary nodes chatter: contact-free
steps occur while it still pushes, so ending at the first one (the rigid disk's and the
lattice's rule) would cut a stiff disk's contact short (docs/continuum.md gives the measured
gaps and what waiting longer changes)."""
SEARCH_LAYERS = 4.0
"""A slave is a contact candidate when its predicted gap is below this many h."""


class _Bodies:
    """The arrays one elastic-disk run reads: the wall's (a
    :class:`fem_reference.dynamics.WallModel`) and the disk's (a :class:`DiskModel` placed with
    its circle's centre at ``origin``)."""

    def __init__(self, wall, disk, origin):
        self.Kw, self.mw, self.h = wall.K, wall.mass, wall.h
        self.tx, self.ty = wall.top_dofs[:, 0], wall.top_dofs[:, 1]
        self.x_top = wall.xy[wall.top]
        self.m_top = self.mw[self.ty]
        self.md = disk.mass
        self.dx, self.dy = disk.nodal
        self.node_m = self.md[self.dx]
        self.M, self.I = float(self.node_m.sum()), disk.inertia
        self.ref = disk.p.T + np.asarray(origin)       # (n, 2) the disk's nodes, undeformed
        self.body = Corotated(disk, self.ref)
        bnd = disk.boundary
        self.sx, self.sy = self.dx[bnd], self.dy[bnd]
        self.x_bnd = self.ref[bnd]
        self.m_bnd = self.node_m[bnd]
        self.top_level = float(self.x_top[:, 1].max())
        self.depth0 = float(self.ref[:, 1] @ self.node_m) / self.M

    def rigid(self, v, u):
        """Centre-of-mass velocity (2,) and spin (angular momentum about it / I), and the
        centre of mass (the DOFs are interleaved, :class:`Corotated` checks it)."""
        node_m, M = self.node_m, self.M
        vx, vy = v[0::2], v[1::2]
        V = np.array([node_m @ vx, node_m @ vy]) / M
        x = self.ref + u.reshape(-1, 2)
        xc = node_m @ x / M
        L = node_m @ ((x[:, 0] - xc[0]) * (vy - V[1]) - (x[:, 1] - xc[1]) * (vx - V[0]))
        return V, L / self.I, xc


def _contact(b, uw, vw_new, vd_new, s_now, s_pred, friction, dt, bk):
    """One step's node-to-segment contact: kicks the slaves' ``vd_new`` and the masters'
    ``vw_new`` in place and adds the friction's work to ``bk``.  Returns ``(F_disk, F_wall,
    (torque, f_n, f_t), on, touched)``: the slaves in contact and their masters."""
    F_disk, F_wall = np.zeros(2), np.zeros(2)
    torque = f_n = f_t = 0.0
    top_now = b.x_top + np.column_stack([uw[b.tx], uw[b.ty]])
    top_pred = top_now + dt * np.column_stack([vw_new[b.tx], vw_new[b.ty]])
    near = np.flatnonzero(s_pred[:, 1] < b.top_level + float(uw[b.ty].max())
                          + SEARCH_LAYERS * b.h)
    on = touched = near[:0]
    if not len(near):
        return F_disk, F_wall, (torque, f_n, f_t), on, touched
    sel, j, xi, nvec, tvec, gap, slip = segments(top_now, top_pred, s_now, s_pred, near,
                                                 SEARCH_LAYERS * b.h)
    if not len(sel):
        return F_disk, F_wall, (torque, f_n, f_t), on, touched
    xi_ = xi[:, None]
    masters, loc = np.unique(np.concatenate([j, j + 1]), return_inverse=True)
    a_loc, b_loc = loc[:len(j)], loc[len(j):]
    ln, lt, c, _ = segment_contact_multipliers(gap, slip, nvec, tvec, b.m_bnd[sel], a=a_loc,
                                               b=b_loc, xi=xi, m_master=b.m_top[masters],
                                               dt2=dt * dt, friction=friction)
    active = ln > 0
    if active.any():
        F = ln[:, None] * nvec + lt[:, None] * tvec      # on the slaves
        vd_new[b.sx[sel]] += dt * F[:, 0] / b.m_bnd[sel]
        vd_new[b.sy[sel]] += dt * F[:, 1] / b.m_bnd[sel]
        Fm = np.zeros((len(masters), 2))                 # on the masters
        np.add.at(Fm, a_loc, -(1 - xi_) * F)
        np.add.at(Fm, b_loc, -xi_ * F)
        vw_new[b.tx[masters]] += dt * Fm[:, 0] / b.m_top[masters]
        vw_new[b.ty[masters]] += dt * Fm[:, 1] / b.m_top[masters]
        F_disk, F_wall = F.sum(0), Fm.sum(0)
        arm = s_now[sel] - b.body.center
        torque = float((arm[:, 0] * F[:, 1] - arm[:, 1] * F[:, 0]).sum())
        f_n, f_t = float(ln.sum()), float(lt.sum())
        if friction > 0:                    # the friction's work on the final slip
            W = (1 - xi_) * c[a_loc] + xi_ * c[b_loc]
            s_final = slip + dt * dt * lt / b.m_bnd[sel] - (W * tvec).sum(1)
            bk.dissipated -= float(lt @ s_final)
        on = sel[active]
        touched = masters[np.unique(np.concatenate([a_loc[active], b_loc[active]]))]
    return F_disk, F_wall, (torque, f_n, f_t), on, touched


def march(wall, disk, origin, velocity, dt, n_max, friction, hist, clear_time=None) -> Run:
    """Central differences on the wall and the disk with the node-to-segment contact, until
    the disk leaves the wall or ``n_max`` steps.

    ``wall``: the wall's ``K``, ``mass``, ``top_dofs`` (ntop, 2), ``xy``, ``top`` and ``h``
    (a :class:`fem_reference.dynamics.WallModel`); ``disk``: a :class:`DiskModel`, placed with
    its circle's centre at ``origin`` (2,) and moving rigidly at ``velocity`` (2,).  ``hist``:
    the driver's per-step arrays (:data:`fem_reference.dynamics.HISTORY`), filled here
    (:class:`fem_reference.stepping.Bookkeeping`).  ``clear_time(steps)``: how long no slave
    may touch before the collision ends, after a contact of ``steps`` (default
    :data:`CLEAR_FRACTION` of it).

    The disk's internal forces are corotational (:class:`Corotated`), the wall's linear.
    The step, as for the rigid disk: internal forces at ``t_n`` give the predicted
    ``v_{n+1/2}`` of both bodies, hence the predicted positions; the slaves near the wall get
    their segment, gap and slip, :func:`segment_contact_multipliers` the multipliers; both bodies
    are kicked by them (each node ``dt F / m``) and drift.
    """
    if clear_time is None:
        def clear_time(steps):
            return CLEAR_FRACTION * steps * dt
    b = _Bodies(wall, disk, origin)
    bk = Bookkeeping(hist, dt)
    uw, vw = np.zeros(len(b.mw)), np.zeros(len(b.mw))
    ud, vd = np.zeros(len(b.md)), np.zeros(len(b.md))
    vd[b.dx], vd[b.dy] = velocity
    separated = False
    step = 0
    for step in range(n_max):
        fw = -(b.Kw @ uw)
        fd, disk_elastic = b.body.forces(ud)
        elastic = -0.5 * (uw @ fw) + disk_elastic
        vw_new = vw + dt * fw / b.mw
        vd_new = vd + dt * fd / b.md
        s_now = b.x_bnd + np.column_stack([ud[b.sx], ud[b.sy]])
        s_pred = s_now + dt * np.column_stack([vd_new[b.sx], vd_new[b.sy]])
        F_disk, F_wall, forces, on, touched = _contact(b, uw, vw_new, vd_new, s_now, s_pred,
                                                       friction, dt, bk)
        vwm, vdm = 0.5 * (vw + vw_new), 0.5 * (vd + vd_new)
        V_mid, w_mid, _ = b.rigid(vdm, ud)
        energy = 0.5 * (vwm * vwm) @ b.mw + 0.5 * (vdm * vdm) @ b.md + elastic
        uw += dt * vw_new
        ud += dt * vd_new
        vw, vd = vw_new, vd_new
        V, omega, xc = b.rigid(vd, ud)
        bk.step(step, F_disk, F_wall, V_mid, w_mid, forces, energy, len(on), b.depth0 - xc[1])
        if len(on):
            xs = b.x_bnd[on, 0] + ud[b.sx[on]]      # at t_{n+1}, where the slaves touch
            bk.touch(step, xs, xc[0], (b.x_top[touched, 0] + uw[b.tx[touched]],
                                       b.x_top[touched, 1] + uw[b.ty[touched]]))
        elif bk.first is not None and V[1] > 0 and \
                (step - bk.last) * dt > clear_time(bk.last - bk.first):
            separated = True
            break
    wall_energy = 0.5 * (vw * vw) @ b.mw + 0.5 * (uw @ (b.Kw @ uw))
    V, omega, _ = b.rigid(vd, ud)
    disk_energy = 0.5 * (vd * vd) @ b.md + b.body.forces(ud)[1]
    return bk.run(step, separated, V, omega, wall_energy,
                  float(disk_energy - 0.5 * b.M * V @ V - 0.5 * b.I * omega**2))
