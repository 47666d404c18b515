"""Assembly of a :class:`~latticeimpact.model.scene.Scene` into the kernels' array layout.

The assembly computes only what the scene declares: fixed particles are left out of the
integrated set, bonds between two fixed particles are dropped (they never change), the quartic
term is switched off when every ``kb`` is 0, and the contact list only holds the disk's surface
and the wall's top (the only faces that can touch).  Layout: see
:mod:`latticeimpact.impl_numba.kernels`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from latticeimpact.impl_numba import Bodies, Bonds, ContactSet, NeighbourList
from latticeimpact.physics import (bend_angle, closest_approach, contact_curvature, exp_contact,
                                   kinetic_energy)

from .lattice import Lattice, disk_lattice, rect_lattice, triangle_angles
from .scene import Scene
from .stiffness import stiffness_matrix


@dataclass(frozen=True, eq=False)
class System:
    """A scene as arrays (read-only).

    Layout: the ``nd`` disk particles first, then the wall's mobile particles, then its fixed
    ones, so that the integrated particles are the contiguous range ``0 .. n_mobile - 1``.
    ``wall_index[k]`` is the system index of the wall lattice's particle ``k``.
    """

    scene: Scene
    disk: Lattice
    wall: Lattice | None
    pos0: np.ndarray
    vel0: np.ndarray
    mass: np.ndarray
    inv_mass: np.ndarray
    mobile: np.ndarray
    nd: int
    bi: np.ndarray
    bj: np.ndarray
    rest: np.ndarray
    ka: np.ndarray
    kb: np.ndarray
    nbd: int
    quartic: bool
    surf_d: np.ndarray
    surf_w: np.ndarray
    wall_index: np.ndarray
    angles: np.ndarray          # (na, 3) bond-bending angles (i, j, vertex), the disk's first
    theta0: np.ndarray
    kt: np.ndarray
    ntd: int

    @property
    def n_mobile(self) -> int:
        return len(self.mobile)

    @property
    def n(self) -> int:
        return len(self.pos0)

    @functools.cached_property
    def bonds(self) -> Bonds:
        """The kernels' bonds: one material per body.

        The kernels index with the flat offsets ``2 bi``, ``2 bj`` as unsigned 32-bit
        integers: numba then emits no negative-index wraparound code and no stride
        arithmetic, and the bond loop runs about 25 % faster than with ``bi``, ``bj``.
        """
        kd = (self.ka[0], self.kb[0]) if self.nbd else (0.0, 0.0)
        kw = (self.ka[-1], self.kb[-1]) if len(self.ka) > self.nbd else (0.0, 0.0)
        bi, bj = (2 * self.bi).astype(np.uint32), (2 * self.bj).astype(np.uint32)
        _readonly(bi, bj)
        ai, aj, ak = (2 * self.angles.T).astype(np.uint32)
        ktd = float(self.kt[0]) if self.ntd else 0.0
        ktw = float(self.kt[-1]) if len(self.kt) > self.ntd else 0.0
        _readonly(ai, aj, ak)
        return Bonds(bi, bj, self.rest, float(kd[0]), float(kd[1]), float(kw[0]), float(kw[1]),
                     self.quartic, self.nbd, ai, aj, ak, self.theta0, ktd, ktw, self.ntd)

    @property
    def rigid(self) -> bool:
        """Whether the disk is one rigid body (``scene.disk.model == "rigid"``)."""
        return self.scene.disk.rigid

    @functools.cached_property
    def bodies(self) -> Bodies:
        """The driver's view of the bodies (masses, mobile degrees of freedom, and the rigid
        disk's particle offsets and (M, I))."""
        inv_dof = np.repeat(self.inv_mass[: self.n_mobile], 2)
        body = self.pos0[: self.nd] - self.disk_centre_of_mass
        inertia = np.array([self.disk_mass, float((self.mass[: self.nd, None] * body**2).sum())])
        loaded = np.zeros(0, dtype=np.int64)
        if self.rigid:
            # the disk particles any force acts on: a rigid disk has no springs or angles, so
            # only the contact's, on its surface
            if self.nbd or self.ntd:
                raise RuntimeError("a rigid disk cannot have springs or bending angles")
            loaded = np.unique(self.surf_d).astype(np.int64)
        else:
            body = np.zeros((0, 2))
        kicked = self.inv_mass[self.nd if self.rigid else 0: self.n_mobile]
        common = float(kicked[0]) if len(kicked) and (kicked == kicked[0]).all() else 0.0
        _readonly(inv_dof, body, inertia, loaded)
        return Bodies(self.mass, inv_dof, common, self.n_mobile, self.nd, self.rigid, body,
                      inertia, loaded)

    @property
    def disk_centre_of_mass(self) -> np.ndarray:
        m = self.mass[: self.nd, None]
        return (m * self.pos0[: self.nd]).sum(axis=0) / m.sum()

    def rigid_state(self, pos=None, vel=None) -> np.ndarray:
        """The driver's ``rb`` = (X, Y, theta, V_x, V_y, omega) of the disk at ``pos``, ``vel``
        (default: the initial state, fitted once), fitted to the particles (exact for a rigid
        disk).  A new array each call: the driver advances it."""
        if pos is None and vel is None:
            return self._rigid_state0.copy()
        return self._fit_rigid_state(pos, vel)

    @functools.cached_property
    def _rigid_state0(self) -> np.ndarray:
        return self._fit_rigid_state(None, None)

    def _fit_rigid_state(self, pos, vel) -> np.ndarray:
        pos = self.pos0 if pos is None else np.asarray(pos)
        vel = self.vel0 if vel is None else np.asarray(vel)
        m = self.mass[: self.nd, None]
        x, v = pos[: self.nd], vel[: self.nd]
        com, vcm = (m * x).sum(axis=0) / m.sum(), (m * v).sum(axis=0) / m.sum()
        r, b = x - com, self.pos0[: self.nd] - self.disk_centre_of_mass
        theta = math.atan2((m[:, 0] * (b[:, 0] * r[:, 1] - b[:, 1] * r[:, 0])).sum(),
                           (m[:, 0] * (b * r).sum(axis=1)).sum())
        spin = ((m[:, 0] * (r[:, 0] * (v[:, 1] - vcm[1]) - r[:, 1] * (v[:, 0] - vcm[0]))).sum()
                / (m[:, 0] * (r**2).sum(axis=1)).sum())
        return np.array([com[0], com[1], theta, vcm[0], vcm[1], spin])

    def contact_set(self, skin: float | None = None) -> ContactSet:
        """The kernels' contact: the two surfaces, the pair law, and the neighbour-list skin
        (default 0.3 rc)."""
        c = self.scene.contact
        skin = 0.3 * c.rc if skin is None else skin
        return ContactSet(self.surf_d, self.surf_w, exp_contact(c.A, c.lam, c.rc), float(skin),
                          len(self.surf_w) > 0)

    def neighbour_list(self) -> NeighbourList:
        """An empty contact neighbour list (built at the first force evaluation)."""
        cap = max(1, len(self.surf_d) * len(self.surf_w))
        return NeighbourList(np.zeros((cap, 2), dtype=np.int64), np.zeros(1, dtype=np.int64),
                             np.full((len(self.surf_d) + len(self.surf_w), 2), np.inf))

    @property
    def disk_mass(self) -> float:
        return float(self.mass[: self.nd].sum())

    @functools.cached_property
    def kinetic_energy0(self) -> float:
        return kinetic_energy(self.mass, self.vel0)

    @functools.cached_property
    def omega_springs(self) -> float:
        """Largest angular frequency of the harmonic spring network about the rest state
        (:func:`hessian_omega` without the contact).  A rigid disk's is the wall's alone,
        the same matrix whatever the impact, so it is kept per :func:`bodies_key`
        (:func:`springs_omega`): a sweep's impacts of one lattice at many angles and speeds
        estimate it once per process.  An elastic disk's bonds are differences of its
        positions, which depend on where the impact puts it in their last bits: it is
        estimated per system."""
        if self.rigid and self.wall is not None:
            return springs_omega(self)
        return hessian_omega(self, contact_stiffness=0.0)

    def contact_stiffness(self, contact=None) -> float:
        """The contact's stiffest expected pair stiffness, ``U_s''(r_min)``.

        No pair can hold more than the total energy E, so ``r >= r_min`` with
        ``U_s(r_min) = E``.
        """
        c = self.scene.contact if contact is None else contact
        energy = self.kinetic_energy0
        if energy <= 0.0 or self.wall is None:
            return 0.0
        law = exp_contact(c.A, c.lam, c.rc)
        return contact_curvature(closest_approach(energy, law), law)

    @functools.cached_property
    def omega_bound(self) -> float:
        """:func:`hessian_omega` of the springs plus the contact at the stiffest state the
        initial energy allows (:meth:`contact_stiffness`): a bound, safe before any run."""
        return hessian_omega(self, self.contact_stiffness())

    @functools.cached_property
    def omega_max(self) -> float:
        """The largest angular frequency the time step is planned for.

        With an elastic disk (or no wall), :attr:`omega_bound`: the disk's springs set it,
        and it is sharp to 2 % (blow-up scans).  With a rigid disk on a wall, the contact
        sets the bound, and it is the whole energy in one pair: safe, but 1.5, 2.8 and 5.5
        times the springs' own frequency at K = 1, 2 and 4 (kuninaka2004 at its calibrated
        speed), which the stiffest pair of a run raises by less than 7 %.  So the rigid disk's
        step is planned for :data:`RIGID_ALLOWANCE` times the springs' own frequency, the
        contact allowed to raise it that far, and the run checks afterwards that it did not
        (:meth:`contact_omega`; :func:`latticeimpact.runs.simulate.run_impact` runs again at
        the bound's step if it did)."""
        if self.rigid and self.wall is not None:
            return RIGID_ALLOWANCE * self.omega_springs
        return self.omega_bound

    def contact_omega(self, push_max: float) -> float:
        """The largest frequency with the stiffest pair a run had (its largest pair force
        ``push_max``, :data:`latticeimpact.impl_numba.TALLY`): :func:`hessian_omega` with that
        pair's stiffness, ``U''(r) = (push + f_cut) / lam``, where :attr:`omega_bound` puts
        the whole energy.  Weyl's inequality bounds it by ``sqrt(omega_springs^2 + k g)``
        (``g = 1/m_wall + 1/M + R^2/I``, the pair's mass-weighted length); when that bound is
        within the plan, the Lanczos solve is skipped and the bound returned."""
        law = self.contact_set().law
        if push_max <= 0.0 or self.wall is None:
            return self.omega_springs
        k = (push_max + law.f_cut) / law.lam
        m_wall = float(self.mass[self.surf_w].min())
        g = 1.0 / m_wall
        if self.rigid:
            M, inertia = self.bodies.inertia
            g += 1.0 / M + self.scene.disk.radius**2 / inertia
        else:
            g += 1.0 / float(self.mass[self.surf_d].min())
        weyl = math.sqrt(self.omega_springs**2 + k * g)
        if weyl <= self.omega_max:
            return weyl
        return hessian_omega(self, k)


RIGID_ALLOWANCE = 1.1
"""How far the contact may raise a rigid disk's largest frequency above the springs' own in
the step's plan (:attr:`System.omega_max`): the default step is then 0.9 / 1.1 = 0.82 of the
springs' limit.  At the calibrated speed the contact raises it by nothing measurable at
K = 1, 2 (the one-pair Hessian with the stiffest pair of the run equals the springs')."""


def bodies_key(scene: Scene, with_wall: bool = True) -> tuple:
    """What a system's springs depend on: the bodies and their lattice seeds (not the
    impact, the contact or the thermal seed)."""
    return (scene.disk, scene.wall if with_wall else None, scene.seeds.disk,
            scene.seeds.wall if with_wall else None)


_SPRINGS_OMEGA: dict = {}
SPRINGS_OMEGA_KEPT = 256
"""How many bodies' :func:`springs_omega` a process keeps (a float each)."""


def springs_omega(system: System) -> float:
    """:func:`hessian_omega` of a rigid disk's ``system``'s springs alone, once per
    :func:`bodies_key` in a process (the oldest dropped past :data:`SPRINGS_OMEGA_KEPT`).
    The rigid disk's rows of the Hessian are exact zeros, and the wall's do not depend on
    the impact: the same matrix, so the same bits, as estimating it again."""
    key = bodies_key(system.scene, system.wall is not None)
    if key not in _SPRINGS_OMEGA:
        if len(_SPRINGS_OMEGA) >= SPRINGS_OMEGA_KEPT:
            _SPRINGS_OMEGA.pop(next(iter(_SPRINGS_OMEGA)))
        _SPRINGS_OMEGA[key] = hessian_omega(system, contact_stiffness=0.0)
    return _SPRINGS_OMEGA[key]


springs_omega.cache_clear = _SPRINGS_OMEGA.clear      # as functools' caches (the bench's cold runs)


def hessian_omega(system: System, contact_stiffness: float) -> float:
    """Largest eigenfrequency of the mass-weighted Hessian about the rest state.

    The Hessian holds the springs (``sum_bonds ka e e^T``: the quartic and geometric terms
    vanish at rest) and, if ``contact_stiffness`` > 0, one contact pair of that stiffness
    between the disk's lowest surface particle and the wall-top particle nearest below it,
    along the normal: the state in which one pair carries the whole energy.  The coordinates
    are the mobile degrees of freedom, with a rigid disk's particles replaced by its
    ``(X, Y, theta)`` (masses M, M, I).  Largest eigenvalue by Lanczos (``eigsh``).
    """
    n, nd = system.n, system.nd
    bonds = np.column_stack([system.bi, system.bj])
    k = stiffness_matrix(system.pos0, bonds, system.ka, system.angles, system.kt)
    if contact_stiffness > 0.0 and len(system.surf_w):
        i = system.surf_d[np.argmin(system.pos0[system.surf_d, 1])]
        j = system.surf_w[np.argmin(np.abs(system.pos0[system.surf_w, 0]
                                           - system.pos0[i, 0]))]
        yi, yj = 2 * i + 1, 2 * j + 1
        k = k + sp.csr_matrix((contact_stiffness * np.array([1.0, 1.0, -1.0, -1.0]),
                               ([yi, yj, yi, yj], [yi, yj, yj, yi])), shape=k.shape)
    dof = np.flatnonzero(np.repeat(np.isin(np.arange(n), system.mobile), 2))
    mass = np.repeat(system.mass, 2)[dof]
    t = sp.identity(2 * n, format="csr")[:, dof]
    if system.rigid:
        # the disk's 2 nd coordinates become (X, Y, theta), linearised about the rest state
        inertia = system.bodies.inertia
        body = system.bodies.body
        rows = np.arange(2 * nd)
        rig = sp.csr_matrix((np.concatenate([np.ones(2 * nd), -body[:, 1], body[:, 0]]),
                             (np.concatenate([rows, rows[0::2], rows[1::2]]),
                              np.concatenate([rows % 2, np.full(nd, 2), np.full(nd, 2)]))),
                            shape=(2 * n, 3))
        t = sp.hstack([rig, t[:, 2 * nd:]]).tocsr()
        mass = np.concatenate([[inertia[0], inertia[0], inertia[1]], mass[2 * nd:]])
    scale = sp.diags(1.0 / np.sqrt(mass))
    dyn = (scale @ (t.T @ k @ t) @ scale).tocsr()
    if dyn.shape[0] <= 8:
        return float(np.sqrt(np.abs(np.linalg.eigvalsh(dyn.toarray())).max()))
    lam = eigsh(dyn, k=1, which="LA", v0=np.ones(dyn.shape[0]), return_eigenvectors=False,
                tol=1e-6)
    return float(np.sqrt(max(lam[0], 0.0)))


def _readonly(*arrays):
    for a in arrays:
        a.flags.writeable = False


def disk_centre(scene: Scene) -> np.ndarray:
    """Initial disk centre: ``gap`` above the wall's top, aimed to touch at ``contact_x``."""
    imp, r = scene.impact, scene.disk.radius
    y0 = scene.wall.height + imp.gap + r
    x0 = imp.contact_x - imp.gap * math.tan(math.radians(imp.angle_deg))
    return np.array([x0, y0])


@functools.lru_cache(maxsize=8)
def build_system(scene: Scene, with_wall: bool = True) -> System:
    """Assemble ``scene``.  ``with_wall=False`` gives a free disk (for conservation tests)."""
    dl = disk_lattice(scene.disk.n, scene.disk.radius, scene.seeds.disk, scene.disk.min_distance,
                      scene.disk.surface)
    wl = None
    if with_wall:
        w = scene.wall
        wl = rect_lattice(w.n, w.width, w.height, scene.seeds.wall, w.min_distance, w.surface)
    nd = dl.n
    pos = [dl.points + disk_centre(scene)]
    mass = [np.full(nd, scene.disk.material.mass)]
    nbd = 0 if scene.disk.rigid else len(dl.bonds)      # a rigid disk has no springs
    bonds = [dl.bonds[:nbd]]
    mats = [(scene.disk.material, nbd)]
    rest = [dl.rest[:nbd]]
    kt_disk = 0.0 if scene.disk.rigid else scene.disk.material.k_theta
    angles = [triangle_angles(dl.triangles) if kt_disk > 0.0 else np.zeros((0, 3), np.int64)]
    kts = [np.full(len(angles[0]), kt_disk)]
    n_fixed = 0
    wall_index = np.zeros(0, dtype=np.int64)
    if wl is not None:
        fixed_w = np.zeros(wl.n, dtype=bool)
        if scene.wall.fixed:
            fixed_w[wl.on(*scene.wall.fixed)] = True
        n_fixed = int(fixed_w.sum())
        # mobile wall particles first, fixed ones last, each in lattice order
        order = np.concatenate([np.flatnonzero(~fixed_w), np.flatnonzero(fixed_w)])
        wall_index = np.empty(wl.n, dtype=np.int64)
        wall_index[order] = nd + np.arange(wl.n)
        pos.append(wl.points[order])
        mass.append(np.full(wl.n, scene.wall.material.mass))
        keep = ~(fixed_w[wl.bonds[:, 0]] & fixed_w[wl.bonds[:, 1]])
        bonds.append(wall_index[wl.bonds[keep]])
        rest.append(wl.rest[keep])
        mats.append((scene.wall.material, int(keep.sum())))
        if scene.wall.material.k_theta > 0.0:
            a = triangle_angles(wl.triangles)
            a = a[~fixed_w[a].all(axis=1)]
            angles.append(wall_index[a])
            kts.append(np.full(len(a), scene.wall.material.k_theta))
    pos = np.ascontiguousarray(np.concatenate(pos))
    mass = np.concatenate(mass)
    bonds = np.concatenate(bonds)
    ka = np.concatenate([np.full(k, m.ka) for m, k in mats])
    kb = np.concatenate([np.full(k, m.kb) for m, k in mats])
    mobile = np.arange(len(pos) - n_fixed, dtype=np.int64)
    vel = np.zeros_like(pos)
    vel[:nd] = scene.impact.velocity
    if scene.impact.temperature > 0.0:
        vel += _thermal_velocities(scene, pos, mass, mobile, nd)
        if scene.disk.rigid:
            vel[:nd] = scene.impact.velocity      # a rigid disk has no internal motion
    angles = np.ascontiguousarray(np.concatenate(angles))
    u, v = pos[angles[:, 0]] - pos[angles[:, 2]], pos[angles[:, 1]] - pos[angles[:, 2]]
    theta0 = bend_angle(u[:, 0], u[:, 1], v[:, 0], v[:, 1])
    surf_d = dl.surface.astype(np.int64)
    surf_w = wall_index[wl.on("top")] if wl is not None else np.zeros(0, np.int64)
    system = System(
        scene=scene, disk=dl, wall=wl, pos0=pos, vel0=vel, mass=mass, inv_mass=1.0 / mass,
        mobile=mobile, nd=nd, bi=np.ascontiguousarray(bonds[:, 0]),
        bj=np.ascontiguousarray(bonds[:, 1]), rest=np.concatenate(rest), ka=ka, kb=kb,
        nbd=nbd, quartic=bool(np.any(kb != 0.0)), surf_d=surf_d, surf_w=surf_w,
        wall_index=wall_index, angles=angles, theta0=theta0, kt=np.concatenate(kts),
        ntd=len(kts[0]))
    _readonly(system.pos0, system.vel0, system.mass, system.inv_mass, system.mobile, system.bi,
              system.bj, system.rest, system.ka, system.kb, system.surf_d, system.surf_w,
              system.wall_index, system.angles, system.theta0, system.kt)
    return system


def _thermal_velocities(scene, pos, mass, mobile, nd):
    """Maxwell-Boltzmann velocities at ``temperature`` for the mobile particles, with the
    disk's net momentum and angular momentum removed and the wall's net momentum removed."""
    rng = np.random.Generator(np.random.PCG64(scene.seeds.thermal))
    v = np.zeros_like(pos)
    v[mobile] = rng.normal(size=(len(mobile), 2)) * np.sqrt(scene.impact.temperature
                                                            / mass[mobile])[:, None]
    d = slice(0, nd)
    m = mass[d, None]
    v[d] -= (m * v[d]).sum(axis=0) / m.sum()
    r = pos[d] - (m * pos[d]).sum(axis=0) / m.sum()
    ang = (m[:, 0] * (r[:, 0] * v[d, 1] - r[:, 1] * v[d, 0])).sum()
    omega = ang / (m[:, 0] * (r**2).sum(axis=1)).sum()
    v[d] -= omega * np.column_stack([-r[:, 1], r[:, 0]])
    wall_mobile = mobile[mobile >= nd]
    if len(wall_mobile):
        mw = mass[wall_mobile, None]
        v[wall_mobile] -= (mw * v[wall_mobile]).sum(axis=0) / mw.sum()
    return v
