"""The impact in elastodynamics: a rigid or elastic disk strikes the plane-stress wall (the
lattice's twin).

Set-up (docs/continuum.md).  The wall is the rectangle ``[-W/2, W/2] x [0, H]`` of a linear
elastic plane-stress continuum with the 2D modulus ``E`` (force per length), the 2D Poisson
ratio ``nu`` and the areal density ``rho`` (mass per area); its bottom is fixed, and so are
its sides unless ``sides="free"``.  A rigid disk of radius ``R``, mass ``M`` and moment of
inertia ``I`` starts touching the undeformed top at ``x0`` with the velocity
``v (sin gamma, -cos gamma)``, ``tan gamma = Psi1``, and no spin.  Nothing here knows the
lattice: every input is a plain number.

Discretisation.  Vector P1 triangles on a tensor-product mesh that is uniform (size ``h``) on
the top strip ``|x - x0| <= reach``, ``y >= H - fine_depth`` and grows geometrically (ratio
``growth``, capped at ``coarsest h``) away from it; each cell is cut along the diagonal that
points away from ``x0``, so the mesh is the mirror image of itself about ``x = x0`` when the
wall is.  The mass matrix is lumped by rows (each vertex carries ``rho`` times a third of the
area of its triangles, the row sums of the consistent P1 mass matrix).

Time integration.  Central differences (leapfrog, the velocity-Verlet family) on the wall and
the disk: ``v_{n+1/2} = v_{n-1/2} + dt M^{-1} (f_n + G_n^T lambda_n)``,
``u_{n+1} = u_n + dt v_{n+1/2}``; the disk's free flight is exact.  The stability limit is
``dt < 2 / omega_max``, with ``omega_max^2`` the largest eigenvalue of ``M^{-1} K`` (scipy's
``eigsh``); the contact adds no stiffness (below) and so leaves the limit unchanged.

Contact.  The forward-increment Lagrange multiplier method of N. J. Carpenter, R. L. Taylor
and M. G. Katona, "Lagrange constraints for transient finite element surface contact",
IJNME 32 (1991) 103-128: the contact forces ``lambda_n`` at ``t_n`` are the ones that put the
wall's top nodes exactly on or outside the disk's circle at ``t_{n+1}``, with ``lambda_n >= 0``
and complementarity, node by node (node-to-rigid-surface).  With Coulomb friction ``mu`` a
node in contact either sticks to the disk's surface over the step (no tangential increment
relative to it) or slides with ``|lambda_t| = mu lambda_n`` against its slip (Carpenter et al.,
section 4).  The disk couples all the nodes; its correction ``c = (dX, dY, dtheta)`` is the
one unknown of a 3-dimensional piecewise-linear equation, solved exactly by a semismooth
Newton iteration (:func:`.rigid_disk.circle_contact_multipliers`).  The gap is the exact
circle's, evaluated at the predicted positions and linearised once per step.

Error of the method.  Enforcing the gap exactly makes each node's arrival on the circle a
perfectly inelastic collision of that node with the disk: it loses the kinetic energy of its
normal velocity relative to the circle, and its tangential one when it sticks.  That is a
loss of order ``rho h^2 w^2`` per arriving node, ``w`` its relative velocity at arrival: it
vanishes with ``h`` (measured in docs/continuum.md), and it is the whole frictionless energy
error apart from the central-difference error ``O(dt^2)``.  Unlike a penalty, the method has
no stiffness to choose and needs no smaller step.

The elastic disk (``DiskSpec(model="elastic")``, :mod:`fem_reference.elastic_disk`): a P1
plane-stress disk of mass ``M`` with its own ``E``, ``nu``, lumped like the wall, on a mesh
graded toward its lowest point, which starts on the undeformed top at ``x0``; all its nodes
move at ``v (sin gamma, -cos gamma)``.  Its boundary nodes are the slaves of a node-to-segment
contact on the wall's top polyline by the same forward-increment multipliers; the step limit
is the stiffer body's, ``2 / max(omega_max)``.  Its observables are those of its centre of
mass (the spin: its angular momentum about it over its inertia); it adds ``disk_share``, its
internal energy after the contact.  The collision of an elastic disk ends only after no node
has touched for ``CLEAR_FRACTION`` of the contact so far (its boundary nodes chatter: single
steps without contact occur while it still pushes).

Observables (as on the lattice, latticeimpact.simulate): ``e = -V_n(after) / V_n(before)``
of the disk's centre, ``J_n = M dV_n``, ``J_t = M dV_t``, ``mu = |J_t| / |J_n|``, the spin
after, the contact duration (first to last step with a node in contact, ``lambda_n > 0``),
and at the step of maximum normal force the contact ends ``x_a``, ``x_c``: the x-range of the
wall's top nodes in contact, from the disk centre's abscissa.  The collision ends when no
node is in contact and the disk's centre moves away from the wall.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np
from scipy.sparse.linalg import eigsh
from skfem import Basis, ElementTriP1, ElementVector, MeshTri, asm
from skfem.models.elasticity import linear_elasticity

from .active_set import MIN_CONTACT_NODES
from . import elastic_disk, rigid_disk
from .elastic_disk import DiskModel, disk_model
from .elasticity import (check_nu, dof_mass, graded_count, graded_line, graded_offsets,
                         lame_plane_stress, nodal_areas)

log = logging.getLogger(__name__)

DISK_MODELS = ("rigid", "elastic")
"""Disk models this module integrates: the rigid disk (M, I, R) and the elastic P1 disk of
:mod:`fem_reference.elastic_disk` (M, R and its own E, nu; its rho and I follow from them)."""
SIDES = ("fixed", "free")
H_MAX_FRACTION = 0.1
"""The finest element may be at most this fraction of R: a coarser mesh puts too few nodes
in the contact for the contact to be resolved (and is refused)."""
H_MIN_FRACTION = 1e-3
"""The finest element must be at least this fraction of R (or of the wall's height, where
that is smaller): a million wall nodes in the uniform strip, and hours of steps."""
MASS_RATIO_RANGE = (1e-3, 1e3)
"""The disk's mass over the wall's, ``M / (rho width height)``: outside it, the disk's and
the wall nodes' accelerations differ by so much that the contact's Newton iteration is ill
conditioned (the paper's scene has about 1)."""
INERTIA_RATIO_RANGE = (1e-3, 10.0)
"""A rigid disk's ``I / (M R^2)`` under friction: 1/2 for a uniform disk, 1 for a ring; the
bounds refuse a point mass and a disk whose spin could not follow its contact (without
friction the spin is not driven and any ``I`` is allowed)."""
MACH_RANGE = (1e-6, 1.0)
"""The impact speed over the wall's P-wave speed: a faster impact drives a shock, outside
linear elasticity; a slower one deposits an energy lost in the solver's round-off."""
MEMORY_BUDGET = 4 << 30
"""The most memory (bytes) an impact may be planned to take (:func:`plan`)."""
WORK_BUDGET = 2e11
"""The most degree-of-freedom steps an impact may be planned to take up to its time cap
(:func:`plan`): hours of a single core."""
BYTES_PER_DOF = 3e3
SECONDS_PER_DOF_STEP = {"rigid": 4e-8, "elastic": 4e-8}
OMEGA_H_OVER_C = 3.0
"""About what a degree of freedom costs (its share of the mesh, K and the assembly; of a
step, with the contact), and the highest frequency of a P1 mesh of size h, ``omega_max h /
c_L``: for :func:`plan`'s estimates only, which the run itself replaces by its measured
``omega_max``."""
EDGE_MARGIN = 1.0
"""A contact that comes within this many R of a fixed side is ``edge_limited`` (the
lattice's ``EDGE_MARGIN_MIN``)."""


def _positive(name, value):
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value}")


@dataclass(frozen=True)
class WallSpec:
    """The wall ``[-width/2, width/2] x [0, height]``: plane stress, bottom fixed, the sides
    fixed or free."""

    E: float
    nu: float
    rho: float
    width: float = 8.0
    height: float = 2.0
    sides: str = "fixed"

    def __post_init__(self):
        _positive("E", self.E)
        check_nu(self.nu)
        _positive("rho", self.rho)
        _positive("width", self.width)
        _positive("height", self.height)
        if self.sides not in SIDES:
            raise ValueError(f"sides must be one of {', '.join(SIDES)}, got {self.sides!r}")

    @property
    def c_longitudinal(self):
        """P-wave speed of plane stress, ``sqrt(E / (rho (1 - nu^2)))``."""
        return math.sqrt(self.E / (self.rho * (1.0 - self.nu**2)))


@dataclass(frozen=True)
class DiskSpec:
    """The disk: ``model="rigid"`` with its mass, moment of inertia and radius, or
    ``model="elastic"``, a P1 plane-stress disk of mass ``mass`` (areal density ``M / area``)
    with its own 2D modulus ``E`` and Poisson ratio ``nu``.  An elastic disk's moment of
    inertia is its mesh's (``M R^2 / 2`` up to the polygon); an ``inertia`` given with it is
    only reported beside it (the lattice disk's, for comparison)."""

    mass: float
    inertia: float | None = None
    radius: float = 1.0
    model: str = "rigid"
    E: float | None = None
    nu: float | None = None

    def __post_init__(self):
        if self.model not in DISK_MODELS:
            raise ValueError(f"disk model must be one of {', '.join(DISK_MODELS)}, "
                             f"got {self.model!r}")
        _positive("disk mass", self.mass)
        _positive("radius", self.radius)
        if self.model == "rigid":
            if self.inertia is None:
                raise ValueError("the rigid disk needs its moment of inertia (disk_inertia; "
                                 "--disk-inertia on the command line)")
            if self.E is not None or self.nu is not None:
                raise ValueError("the rigid disk takes no material: disk E and nu are for "
                                 "the elastic disk")
        else:
            if self.E is None or self.nu is None:
                raise ValueError("the elastic disk needs its material: disk_E and disk_nu "
                                 "(--disk-E and --disk-nu on the command line)")
            _positive("disk E", self.E)
            if not (isinstance(self.nu, (int, float)) and math.isfinite(self.nu)
                    and -1.0 < self.nu < 1.0):
                raise ValueError(f"disk nu must be a 2D Poisson ratio in (-1, 1), "
                                 f"got {self.nu}")
        if self.inertia is not None:
            _positive("disk inertia", self.inertia)


@dataclass(frozen=True)
class ShotSpec:
    """The impact: speed ``v``, ``Psi1 = tan gamma`` (gamma from the wall's normal, > 0: the
    disk moves in +x), the impact point ``x0`` and the Coulomb coefficient ``friction``."""

    speed: float
    psi1: float = 0.0
    x0: float = 0.0
    friction: float = 0.0

    def __post_init__(self):
        _positive("speed", self.speed)
        if not (isinstance(self.psi1, (int, float)) and math.isfinite(self.psi1)):
            raise ValueError(f"psi1 must be finite, got {self.psi1}")
        if not (isinstance(self.x0, (int, float)) and math.isfinite(self.x0)):
            raise ValueError(f"x0 must be finite, got {self.x0}")
        if not (isinstance(self.friction, (int, float)) and math.isfinite(self.friction)
                and self.friction >= 0):
            raise ValueError(f"friction must be a finite number >= 0, got {self.friction}")

    @property
    def angle_deg(self):
        return math.degrees(math.atan(self.psi1))

    @property
    def velocity(self):
        """``(v sin gamma, -v cos gamma)``."""
        g = math.atan(self.psi1)
        return np.array([self.speed * math.sin(g), -self.speed * math.cos(g)])


@dataclass(frozen=True)
class FemNumerics:
    """Mesh and step.  ``h``: finest element size (at the contact), in the units of R.
    ``reach``: half-width of the uniform top strip about x0; ``fine_depth``: its depth;
    ``disk_reach``: the elastic disk's uniform zone, the distance from its lowest point.
    ``dt``: the step, default ``dt_fraction`` of the limit ``2 / omega_max``.  ``t_max``: the
    time cap, default 20 times the larger of ``pi sqrt(M / E)`` and ``2 H / c_L``."""

    h: float = 0.01
    dt: float | None = None
    dt_fraction: float = 0.9
    reach: float = 1.0
    fine_depth: float = 0.3
    growth: float = 1.15
    coarsest: float = 4.0
    t_max: float | None = None
    disk_reach: float = 0.4

    def __post_init__(self):
        if not (isinstance(self.h, (int, float)) and math.isfinite(self.h) and self.h > 0):
            raise ValueError(f"h must be a finite mesh size > 0, got {self.h}")
        if self.dt is not None and not (math.isfinite(self.dt) and self.dt > 0):
            raise ValueError(f"dt must be a finite step > 0, got {self.dt}")
        if not 0 < self.dt_fraction < 1:
            raise ValueError(f"dt_fraction must be in (0, 1), got {self.dt_fraction}")
        _positive("reach", self.reach)
        _positive("fine_depth", self.fine_depth)
        if not 1.0 <= self.growth <= 2.0:
            raise ValueError(f"growth must be in [1, 2], got {self.growth}")
        if not self.coarsest >= 1:
            raise ValueError(f"coarsest must be >= 1 (in units of h), got {self.coarsest}")
        if self.t_max is not None:
            _positive("t_max", self.t_max)
        _positive("disk_reach", self.disk_reach)


# --------------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class FemPlan:
    """An impact sized before it is built: about its ``dofs``, its step cap ``steps``, the
    ``memory`` (bytes) it needs and the ``seconds`` its steps to the cap would take (an impact
    usually ends well before)."""

    dofs: float
    steps: float
    memory: float
    seconds: float

    def describe(self) -> str:
        return (f"about {self.dofs:.3g} degrees of freedom, up to {self.steps:.3g} steps, "
                f"{self.memory / 2**30:.3g} GiB and {self.seconds / 3600:.3g} hours of one core")


def plan(wall: WallSpec, disk: DiskSpec, shot: ShotSpec, numerics: FemNumerics) -> FemPlan:
    """Check an impact's mesh and size before anything is built.

    Raises ``ValueError``, naming the bound, for a disk's mass or moment of inertia outside
    :data:`MASS_RATIO_RANGE` or :data:`INERTIA_RATIO_RANGE`, a speed or a normal speed over
    the wall's P-wave speed outside :data:`MACH_RANGE`; and naming the bound and the
    estimate, for ``h`` outside
    ``[H_MIN_FRACTION R, H_MAX_FRACTION R]`` (the floor of the wall's height, where smaller)
    or above a quarter of the wall's height or half its width, and for
    an impact that would need more than :data:`MEMORY_BUDGET` or :data:`WORK_BUDGET`.
    """
    R, h = disk.radius, numerics.h
    _in_range("the disk's mass over the wall's, M / (rho width height)",
              disk.mass / (wall.rho * wall.width * wall.height), MASS_RATIO_RANGE)
    c = wall.c_longitudinal
    _in_range("the speed over the wall's P-wave speed", shot.speed / c if c > 0 else math.inf,
              MACH_RANGE)
    _in_range("the normal speed v cos(gamma) over the wall's P-wave speed",
              shot.speed * math.cos(math.atan(shot.psi1)) / c if c > 0 else math.inf,
              MACH_RANGE)
    if disk.model == "rigid" and shot.friction > 0:
        _in_range("the disk's I / (M R^2) under friction", disk.inertia / (disk.mass * R * R),
                  INERTIA_RATIO_RANGE)
    if h > H_MAX_FRACTION * R:
        raise ValueError(f"h = {h:g} is too coarse for the contact: it must be at most "
                         f"{H_MAX_FRACTION:g} R = {H_MAX_FRACTION * R:g}")
    if h > wall.height / 4:
        raise ValueError(f"h = {h:g} is too coarse for the wall of height {wall.height:g}: it "
                         "must be at most a quarter of it")
    if h > wall.width / 2:
        raise ValueError(f"h = {h:g} is too coarse for the wall of width {wall.width:g}: it "
                         "must be at most half of it")
    size = _estimate(wall, disk, shot, numerics)
    scale, name = min((R, "R"), (wall.height, "the wall's height"))
    if h < H_MIN_FRACTION * scale:
        raise ValueError(f"h = {h:g} is too fine: it must be at least {H_MIN_FRACTION:g} of "
                         f"{name}, {H_MIN_FRACTION * scale:g} (it would need {size.describe()})"
                         + _finest_text(wall, disk, shot, numerics))
    if not _within_budget(size):
        raise ValueError(f"the impact at h = {h:g} would need {size.describe()}: more than "
                         f"{MEMORY_BUDGET / 2**30:g} GiB or {WORK_BUDGET:.3g} degree-of-freedom "
                         "steps; raise h or dt, or lower t_max"
                         + _finest_text(wall, disk, shot, numerics))
    return size


def _within_budget(size) -> bool:
    return size.memory <= MEMORY_BUDGET and size.dofs * size.steps <= WORK_BUDGET


def _finest_text(wall, disk, shot, numerics) -> str:
    """``"; the finest h within the budget here is X"`` (bisection on the estimate, which
    grows as h falls; X rounded up to three digits, so that it fits), or nothing if even the
    coarsest h allowed is over it."""
    lo, hi = H_MIN_FRACTION * min(disk.radius, wall.height), H_MAX_FRACTION * disk.radius

    def fits(h):
        return _within_budget(_estimate(wall, disk, shot, replace(numerics, h=h)))

    if not fits(hi):
        return ""
    if fits(lo):
        return f"; the finest h within the budget here is {lo:.3g}"
    for _ in range(40):
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if fits(mid) else (mid, hi)
    q = 10.0 ** (math.floor(math.log10(hi)) - 2)       # three digits, rounded up: it fits
    return f"; the finest h within the budget here is {math.ceil(hi / q) * q:.3g}"


def _in_range(name, value, bounds):
    low, high = bounds
    if not low <= value <= high:
        raise ValueError(f"{name} is {value:.3g}: it must be in [{low:g}, {high:g}]")


def _estimate(wall, disk, shot, numerics) -> FemPlan:
    """The wall's nodes from its graded rows and columns; the elastic disk's from its uniform
    half disk about its lowest point and the rest at the coarsest size."""
    h, R = numerics.h, disk.radius
    hmax = numerics.coarsest * h
    across = sum(graded_count(wall.width / 2 + side, h, numerics.reach, numerics.growth, hmax)
                 for side in (-shot.x0, shot.x0)) + 1
    down = graded_count(wall.height, h, numerics.fine_depth, numerics.growth, hmax) + 1
    dofs = 2.0 * across * down
    omega = OMEGA_H_OVER_C * wall.c_longitudinal / h
    if disk.model == "elastic":
        reach = min(numerics.disk_reach, 2 * R)
        dofs += 2.0 * (0.5 * math.pi * reach**2 / h**2 + math.pi * R * R / hmax**2)
        c_disk = math.sqrt(disk.E / (disk.mass / (math.pi * R * R) * (1.0 - disk.nu**2)))
        omega = max(omega, OMEGA_H_OVER_C * c_disk / h)
    dt = numerics.dt or numerics.dt_fraction * 2.0 / omega
    steps = time_cap(wall, disk, numerics) / dt if dt > 0 else math.inf
    per_step = SECONDS_PER_DOF_STEP[disk.model]
    return FemPlan(dofs=dofs, steps=steps,
                   memory=dofs * BYTES_PER_DOF + steps * len(HISTORY) * 8.0,
                   seconds=dofs * steps * per_step)


def time_cap(wall: WallSpec, disk: DiskSpec, numerics: FemNumerics) -> float:
    """``numerics.t_max``, or by default 20 times the larger of ``pi sqrt(M / E)`` (the
    contact's time scale) and ``2 H / c_L`` (a wave's return through the wall)."""
    if numerics.t_max is not None:
        return numerics.t_max
    return 20.0 * max(math.pi * math.sqrt(disk.mass / wall.E),
                      2.0 * wall.height / wall.c_longitudinal)


# --------------------------------------------------------------------------------- the mesh
def mirrored_triangles(nx, ny, xs, x0):
    """P1 connectivity ``(3, 2 (nx-1) (ny-1))`` of the tensor grid (node ``i + nx j``); cells
    left of ``x0`` are cut along ``/``, the others along ``\\``, so the mesh is its own
    mirror image about ``x0`` when the node rows are."""
    i, j = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), indexing="ij")
    i, j = i.ravel(), j.ravel()
    bl, br = i + nx * j, i + 1 + nx * j
    tl, tr = bl + nx, br + nx
    left = 0.5 * (xs[i] + xs[i + 1]) < x0
    t1 = np.where(left, [bl, br, tr], [bl, br, tl])
    t2 = np.where(left, [bl, tr, tl], [br, tr, tl])
    return np.concatenate([t1, t2], axis=1)


@dataclass(frozen=True, eq=False)
class WallModel:
    """The assembled wall on its free DOFs.

    Arrays: ``K`` (nfree, nfree) CSR stiffness; ``mass`` (nfree,) lumped mass per DOF;
    ``top`` (ntop,) mesh nodes of the top surface, sorted by x; ``top_dofs`` (ntop, 2) their
    x and y positions in the free-DOF vector; ``xy`` (nnodes, 2) node coordinates.
    """

    spec: WallSpec
    mesh: MeshTri
    K: object
    mass: np.ndarray
    free: np.ndarray
    top: np.ndarray
    top_dofs: np.ndarray
    xy: np.ndarray
    h: float
    fine_x: tuple

    @property
    def ndofs(self):
        return len(self.free)


def wall_model(wall: WallSpec, numerics: FemNumerics, x0=0.0) -> WallModel:
    """Mesh the wall graded toward the top strip about ``x0``, assemble K and the lumped M."""
    h, W, H = numerics.h, wall.width, wall.height
    if not -W / 2 < x0 < W / 2:
        raise ValueError(f"x0 must lie on the wall's top, |x0| < {W / 2:g}, got {x0}")
    hmax = numerics.coarsest * h
    xs = graded_line(-W / 2, W / 2, x0, h, numerics.reach, numerics.growth, hmax)
    ys = graded_line(0.0, H, H, h, numerics.fine_depth, numerics.growth, hmax)
    nx, ny = len(xs), len(ys)
    X, Y = np.meshgrid(xs, ys, indexing="xy")
    p = np.vstack([X.ravel(), Y.ravel()])
    mesh = MeshTri(p, mirrored_triangles(nx, ny, xs, x0))
    lam, mu = lame_plane_stress(wall.E, wall.nu)
    basis = Basis(mesh, ElementVector(ElementTriP1()))
    K = asm(linear_elasticity(lam, mu), basis).tocsr()
    node_mass = wall.rho * nodal_areas(mesh.p, mesh.t)
    tol = 1e-9 * max(W, H)
    bottom = mesh.p[1] < tol
    sides = np.abs(np.abs(mesh.p[0]) - W / 2) < tol
    fixed_nodes = bottom | sides if wall.sides == "fixed" else bottom
    nodal = basis.nodal_dofs                       # (2, nnodes)
    fixed = nodal[:, fixed_nodes].ravel()
    free = np.setdiff1d(np.arange(basis.N), fixed)
    pos = -np.ones(basis.N, dtype=np.int64)
    pos[free] = np.arange(len(free))
    top = np.flatnonzero((np.abs(mesh.p[1] - H) < tol) & ~(fixed_nodes))
    top = top[np.argsort(mesh.p[0, top])]
    mass = dof_mass(nodal, node_mass)[free]
    return WallModel(
        spec=wall, mesh=mesh, K=K[free][:, free].tocsr(), mass=mass, free=free, top=top,
        top_dofs=np.column_stack([pos[nodal[0, top]], pos[nodal[1, top]]]),
        xy=mesh.p.T.copy(), h=h,
        fine_x=(max(x0 - numerics.reach, -W / 2), min(x0 + numerics.reach, W / 2)))


def omega_max(model: WallModel, tol=1e-4):
    """Largest eigenfrequency of the wall: ``sqrt(lambda_max(M^{-1} K))`` by ``eigsh`` on the
    symmetric ``M^{-1/2} K M^{-1/2}``, from a fixed start vector (so that a mesh always gets
    the same step).  ARPACK stops at a Ritz value within ``tol`` of an eigenvalue, so the value
    is raised by ``tol`` to stay above ``lambda_max``."""
    s = 1.0 / np.sqrt(model.mass)
    A = model.K.multiply(s[:, None]).multiply(s[None, :]).tocsr()
    start = np.random.default_rng(0).standard_normal(A.shape[0])
    lam = eigsh(A, k=1, which="LA", tol=tol, v0=start, return_eigenvectors=False)[0]
    lam *= 1.0 + tol
    return math.sqrt(lam)


# -------------------------------------------------------------------------------- the result
PEAK_WINDOW = 0.01
"""The normal force's peak is searched on its moving average over this fraction of the
contact duration: each node's arrival on the circle is an impulse (the method's inelastic
node collisions), so the step-by-step force carries spikes that grow as ``1/dt``."""

HISTORY = ("t", "fx", "fy", "wfx", "wfy", "vx", "vy", "omega", "torque", "fn", "ft", "energy",
           "dissipated", "x_a", "x_c", "slope", "chord", "nodes")
"""Per-step records: time t_n, contact force on the disk at t_n and on the wall's nodes, the
disk's (centre-of-mass) velocity and spin at t_n, the contact forces' moment about the disk's
centre of mass, the sums of the contact's normal and tangential multipliers (each along its
own contact normal; the tangential one on the disk, toward +x), the total energy (kinetic +
elastic of both bodies) and the friction's dissipated work up to t_n, the contact ends from
the disk centre's abscissa, the wall's top in contact (its nodes under the disk, deformed, at
t_{n+1}): its least-squares slope and its chord's, dy/dx, and the number of nodes in contact
(the wall's top nodes for the rigid disk, the disk's boundary nodes for the elastic one)."""


@dataclass(frozen=True)
class FemImpact:
    """One continuum impact.  Lengths in the units of R, times in those of the inputs.

    ``disk_inertia`` is the disk's own moment of inertia: the input for the rigid disk, the
    mesh's for the elastic one (then ``disk_inertia_given`` is the input, if any, for
    comparison).  ``disk_share``: the elastic disk's internal (vibrational and elastic)
    energy after the contact over the initial kinetic energy, its own loss channel (None for
    the rigid disk).  ``mu_contact``: the tangential over the normal impulse in the contact's
    own frame (each multiplier along its node's normal), ``mu_c`` in gross slip where ``mu``,
    in the lab frame, is moved by the surface's tilt; ``contact_moment``: the contact
    forces' angular impulse about the disk's centre of mass, equal to
    ``disk_inertia * spin_after`` by the balance of angular momentum.  ``tan_alpha_surface``
    and ``tan_alpha_chord``: the tilt of the wall's top in contact at the maximum normal
    force (the least-squares line through its deformed nodes, and the chord between its end
    nodes), the lattice's ``tan_alpha_lattice`` and ``tan_alpha_chord``: > 0 turns the
    normal toward the incoming disk."""

    E: float
    nu: float
    rho: float
    width: float
    height: float
    sides: str
    disk_model: str
    disk_mass: float
    disk_inertia: float
    radius: float
    speed: float
    psi1: float
    angle_deg: float
    x0: float
    friction: float
    h: float
    dt: float
    dt_limit: float
    omega_max: float
    dofs: int
    steps: int
    separated: bool
    cor: float | None
    mu: float | None
    J_n: float | None
    J_t: float | None
    spin_after: float | None
    contact_duration: float | None
    x_a: float | None
    x_c: float | None
    normal_force_max: float | None
    tangential_force_at_max: float | None
    time_of_max_force: float | None
    contact_nodes_at_max: int
    indentation_max: float | None
    contact_x_min: float | None
    contact_x_max: float | None
    edge_margin: float | None
    edge_limited: bool
    left_fine_zone: bool
    wall_share: float
    dissipated: float
    energy_error: float
    wall_time_s: float
    cpu_time_s: float
    disk_E: float | None = None
    disk_nu: float | None = None
    disk_rho: float | None = None
    disk_inertia_given: float | None = None
    disk_dofs: int = 0
    disk_min_angle_deg: float | None = None
    omega_max_wall: float | None = None
    omega_max_disk: float | None = None
    disk_share: float | None = None
    mu_contact: float | None = None
    contact_moment: float | None = None
    tan_alpha_surface: float | None = None
    tan_alpha_chord: float | None = None
    history: dict = field(repr=False, compare=False, default_factory=dict)

    @property
    def warnings(self) -> list[str]:
        """``edge_limited`` (contact within ``EDGE_MARGIN`` R of a fixed side),
        ``coarse_contact`` (contact outside the uniform strip), ``under_resolved`` (fewer than
        ``MIN_CONTACT_NODES`` nodes in contact at the peak) and ``time_cap`` (no COR)."""
        out = []
        if self.edge_limited:
            out.append("edge_limited")
        if self.left_fine_zone:
            out.append("coarse_contact")
        if self.indentation_max is not None and self.contact_nodes_at_max < MIN_CONTACT_NODES:
            out.append("under_resolved")
        if not self.separated:
            out.append("time_cap")
        return out

    def to_dict(self) -> dict:
        """JSON-ready fields (no history) and the ``warnings`` list."""
        d = asdict(self)
        d.pop("history")
        d["warnings"] = self.warnings
        return d


def _peak(hist, first, last):
    """Step of the maximum of the normal force averaged over ``PEAK_WINDOW`` of the contact
    (steps ``first`` to ``last``), and that maximum."""
    fy = hist["fy"][first:last + 1]
    k = min(max(1, round(PEAK_WINDOW * (last - first))), len(fy))
    smooth = np.convolve(fy, np.ones(k) / k, mode="same")
    i = int(np.argmax(smooth))
    return first + i, float(smooth[i])


# -------------------------------------------------------------------------------- the driver
def disk_model_for(disk: DiskSpec, numerics: FemNumerics) -> DiskModel:
    """Mesh and assemble an elastic disk: the layers about its lowest point are uniform (size
    ``h``) up to ``disk_reach`` and grow by ``growth`` up to ``coarsest h`` (as the wall's)."""
    h = numerics.h
    layers = graded_offsets(2.0 * disk.radius, h, numerics.disk_reach, numerics.growth,
                            numerics.coarsest * h)
    return disk_model(disk.radius, disk.E, disk.nu, disk.mass, layers)


def simulate(wall: WallSpec, disk: DiskSpec, shot: ShotSpec,
             numerics: FemNumerics = FemNumerics(), model: WallModel | None = None,
             disk_body: DiskModel | None = None) -> FemImpact:
    """Integrate one impact until the disk leaves the wall (or ``t_max``) and measure it.

    ``model`` reuses an assembled wall (from :func:`wall_model` with the same ``wall``,
    ``numerics`` and ``shot.x0``), ``disk_body`` an assembled elastic disk (from
    :func:`disk_model_for` with the same ``disk`` and ``numerics``).  Raises ``ValueError``
    for a mesh too coarse for the contact (``h > H_MAX_FRACTION R`` or more than a quarter
    of the wall's height), a step beyond the stability limit ``2 / omega_max`` (of both
    bodies: the contact couples them without stiffness).

    The step (see the module docstring): the internal forces at ``t_n`` give the predicted
    ``v_{n+1/2}``, hence predicted positions at ``t_{n+1}``; the contact's multipliers
    (:func:`.rigid_disk.circle_contact_multipliers`,
    :func:`.elastic_disk.segment_contact_multipliers` for the elastic one) give the forces at
    ``t_n`` that keep the contact closed but not crossed at ``t_{n+1}``; both bodies are
    kicked by them and drift.
    """
    clock = (time.perf_counter(), time.process_time())
    R = disk.radius
    plan(wall, disk, shot, numerics)
    model = model if model is not None else wall_model(wall, numerics, shot.x0)
    w_wall = omega_max(model)
    body = None
    if disk.model == "elastic":
        body = disk_body if disk_body is not None else disk_model_for(disk, numerics)
    w_disk = omega_max(body) if body is not None else None
    limit = 2.0 / max(w_wall, w_disk or 0.0)
    if numerics.dt is not None and numerics.dt > limit:
        raise ValueError(f"dt = {numerics.dt:g} exceeds the stability limit 2/omega_max = "
                         f"{limit:.6g}")
    dt = numerics.dt if numerics.dt is not None else numerics.dt_fraction * limit
    t_max = time_cap(wall, disk, numerics)
    n_max = math.ceil(t_max / dt)
    hist = {key: np.full(n_max, np.nan) for key in HISTORY}
    if body is None:
        run = rigid_disk.march(model, wall, disk, shot, dt, n_max, hist)
    else:
        run = elastic_disk.march(model, body, (shot.x0, wall.height + R), shot.velocity,
                                 dt, n_max, shot.friction, hist)
    if not run.separated:
        log.info("time cap t_max = %g reached before the disk left the wall", t_max)
    hist = {key: a[:run.steps] for key, a in hist.items()}
    return _result(wall, disk, shot, numerics, model, body, run, hist,
                   (dt, limit, w_wall, w_disk), clock)


def _after(run, M, V0, dt) -> dict:
    """The observables of a separated run: e, the impulses, mu, the spin, the duration."""
    if not run.separated:
        return {}
    V = run.V
    j_n, j_t = M * (V[1] - V0[1]), M * (V[0] - V0[0])
    return {"cor": float(-V[1] / V0[1]), "J_n": float(j_n), "J_t": float(j_t),
            "mu": float(abs(j_t) / abs(j_n)), "spin_after": float(run.omega),
            "contact_duration": float((run.last - run.first) * dt)}


def _at_peak(hist, run, V0) -> dict:
    """The state of maximum normal force (:func:`_peak`): the contact ends, the force and the
    wall's slopes there (signed so that a tilt against the incoming motion is positive)."""
    if run.first is None:
        return {}
    i, fmax = _peak(hist, run.first, run.last)
    if not hist["nodes"][i] > 0:                    # a gap in the contact: take the nearest
        on_steps = np.flatnonzero(hist["nodes"] > 0)
        i = int(on_steps[np.argmin(np.abs(on_steps - i))])
    sign = 1.0 if V0[0] >= 0 else -1.0
    slopes = {k: float(sign * hist[k][i]) if np.isfinite(hist[k][i]) else None
              for k in ("slope", "chord")}
    return {"x_a": float(hist["x_a"][i]), "x_c": float(hist["x_c"][i]), "fy": fmax, **slopes,
            "fx": float(hist["fx"][i]), "t": float(hist["t"][i]),
            "nodes": int(hist["nodes"][i])}


def _result(wall, disk, shot, numerics, model, body, run, hist, steps, clock) -> FemImpact:
    """The impact's :class:`FemImpact` from its run; ``steps = (dt, limit, omega_max of the
    wall, of the disk)``, ``clock`` the wall and CPU times at its start."""
    dt, limit, w_wall, w_disk = steps
    elastic = body is not None
    M, I = (body.mass_total, body.inertia) if elastic else (disk.mass, disk.inertia)
    V0 = shot.velocity
    ke0 = 0.5 * M * V0 @ V0
    after, peak = _after(run, M, V0, dt), _at_peak(hist, run, V0)
    touched = run.first is not None
    balance = hist["energy"] + hist["dissipated"]
    W = wall.width
    margin = float(W / 2 - max(abs(run.lab_lo), abs(run.lab_hi))) if touched else None
    lo, hi = model.fine_x
    return FemImpact(
        E=wall.E, nu=wall.nu, rho=wall.rho, width=W, height=wall.height, sides=wall.sides,
        disk_model=disk.model, disk_mass=M, disk_inertia=I, radius=disk.radius,
        speed=shot.speed, psi1=shot.psi1, angle_deg=shot.angle_deg, x0=shot.x0,
        friction=shot.friction, h=numerics.h, dt=dt, dt_limit=limit,
        omega_max=max(w_wall, w_disk or 0.0),
        dofs=model.ndofs + (body.ndofs if elastic else 0), steps=run.steps,
        separated=run.separated, cor=after.get("cor"), mu=after.get("mu"),
        J_n=after.get("J_n"), J_t=after.get("J_t"), spin_after=after.get("spin_after"),
        contact_duration=after.get("contact_duration"),
        x_a=peak.get("x_a"), x_c=peak.get("x_c"), normal_force_max=peak.get("fy"),
        tangential_force_at_max=peak.get("fx"), time_of_max_force=peak.get("t"),
        contact_nodes_at_max=int(peak.get("nodes", 0)),
        indentation_max=float(run.depth_max) if touched else None,
        contact_x_min=float(run.lab_lo) if touched else None,
        contact_x_max=float(run.lab_hi) if touched else None, edge_margin=margin,
        edge_limited=bool(wall.sides == "fixed" and margin is not None
                          and margin < EDGE_MARGIN * disk.radius),
        left_fine_zone=bool(touched and (run.lab_lo < lo - 1e-12 or run.lab_hi > hi + 1e-12)),
        wall_share=float(run.wall_energy / ke0), dissipated=float(run.dissipated / ke0),
        energy_error=float(np.max(np.abs(balance - ke0)) / ke0),
        wall_time_s=time.perf_counter() - clock[0], cpu_time_s=time.process_time() - clock[1],
        disk_E=disk.E, disk_nu=disk.nu, disk_rho=body.rho if elastic else None,
        disk_inertia_given=disk.inertia if elastic else None,
        disk_dofs=body.ndofs if elastic else 0,
        disk_min_angle_deg=body.min_angle_deg if elastic else None,
        omega_max_wall=w_wall, omega_max_disk=w_disk,
        disk_share=float(run.disk_internal / ke0) if elastic else None,
        mu_contact=(float(abs(np.nansum(hist["ft"])) / np.nansum(hist["fn"]))
                    if run.separated else None),
        contact_moment=float(np.nansum(hist["torque"]) * dt) if run.separated else None,
        tan_alpha_surface=peak.get("slope"), tan_alpha_chord=peak.get("chord"),
        history=hist)


def impact(E, nu, rho, disk_mass, disk_inertia=None, speed=None, psi1=0.0, *, friction=0.0,
           disk="rigid", disk_E=None, disk_nu=None, radius=1.0, x0=0.0, width=8.0,
           height=2.0, sides="fixed", **numerics) -> FemImpact:
    """One impact from plain numbers.

    Parameters
    ----------
    E, nu, rho : the wall's 2D modulus, 2D Poisson ratio and areal density
    disk_mass, disk_inertia : the disk's M and I (the rigid disk needs I)
    speed, psi1 : the impact speed and tan(gamma)
    friction : Coulomb's mu at the contact
    disk : ``rigid`` or ``elastic`` (then ``disk_E``, ``disk_nu``: its own constants)
    radius, x0, width, height, sides : the disk's radius, where it lands, the wall's size and
        its sides (``fixed`` or ``free``)
    numerics : :class:`FemNumerics`' fields (``h``, ``dt``, ``dt_fraction``, ``reach``,
        ``fine_depth``, ``growth``, ``coarsest``, ``t_max``, ``disk_reach``)

    Returns
    -------
    FemImpact : :func:`simulate` on ``WallSpec(E, nu, rho, width, height, sides)``,
        ``DiskSpec(disk_mass, disk_inertia, radius, disk, disk_E, disk_nu)`` and
        ``ShotSpec(speed, psi1, x0, friction)``
    """
    return simulate(WallSpec(E, nu, rho, width, height, sides),
                    DiskSpec(disk_mass, disk_inertia, radius, disk, disk_E, disk_nu),
                    ShotSpec(speed, psi1, x0, friction), FemNumerics(**numerics))
