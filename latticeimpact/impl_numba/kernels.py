"""Numba force kernels: springs, the contact neighbour list and the contact.

Kernels see raw contiguous arrays and namedtuples of them, never a dataclass.  Layout, stated
once:

- ``pos, frc``: (n, 2) float64, disk particles first (``0 .. nd-1``), then the wall's mobile
  particles, then its fixed ones;
- :data:`Bonds`: ``bi, bj`` (nb,) uint32 flat offsets ``2 * particle`` into
  ``pos.reshape(-1)``, ``rest`` (nb,) float64, the disk's bonds first (``0 .. n_disk-1``),
  one material per body; bonds between two fixed particles are not in the list.  The
  bond-bending springs (none unless a material has ``k_theta > 0``) are angles at the vertex
  ``ak`` between the edges to ``ai`` and ``aj`` (flat offsets), natural angle ``theta0``, the
  disk's first (``0 .. nt_disk-1``);
- :data:`ContactSet`: ``surf_d`` (disk surface) and ``surf_w`` (wall contact surface), global
  indices, and the pair law (:data:`latticeimpact.physics.ExpContact`);
- :data:`NeighbourList`: ``pairs`` (cap, 2) int64 (disk, wall) candidates within
  ``rc + skin``, ``count`` (1,), and ``ref``, the surface positions at the last build; it is
  rebuilt when a surface particle has moved ``skin / 2`` since;
- ``tally``: a (1,) array of :data:`TALLY` that :func:`compute_forces` fills.

The pair formulas are :mod:`latticeimpact.physics`'s, compiled (:mod:`.formulae`).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .conf import kernel
from .formulae import bend_angle, bend_energy, contact_pair, spring_energy, spring_tension

Bonds = namedtuple("Bonds", "bi bj rest ka_disk kb_disk ka_wall kb_wall quartic n_disk "
                   "ai aj ak theta0 kt_disk kt_wall nt_disk")
ContactSet = namedtuple("ContactSet", "surf_d surf_w law skin on")
NeighbourList = namedtuple("NeighbourList", "pairs count ref")

TALLY = np.dtype([("pe_disk", np.float64), ("pe_wall", np.float64),
                  ("pe_contact", np.float64), ("fx", np.float64), ("fy", np.float64),
                  ("pairs", np.float64), ("push_max", np.float64)])
"""What one force evaluation adds up: spring energies of each body (0 unless wanted), contact
energy, the contact force on the disk and the number of pairs inside rc; and ``push_max``,
the largest single pair force of every evaluation since the tally was made (the contact's
stiffest state, for the rigid disk's step check: :meth:`latticeimpact.model.system.System.
contact_omega`)."""


def new_tally():
    return np.zeros(1, dtype=TALLY)


LANES = 8
"""The partial sums of :func:`lane_sum`."""


@kernel
def lane_sum(u):
    """``sum(u)`` as :data:`LANES` partial sums over the residues of the index, added
    pairwise at the end: a fixed order, so the same bits on every run, and about 0.2 ns per
    term against 1.1 for one running sum, whose every addition waits for the one before
    (measured).  It differs from the running sum by round-off: at most ``len(u)`` ulps of
    ``sum(|u|)``."""
    n = u.shape[0]
    m = n - n % LANES
    e0 = e1 = e2 = e3 = e4 = e5 = e6 = e7 = 0.0
    for k in range(0, m, LANES):
        e0 += u[k]
        e1 += u[k + 1]
        e2 += u[k + 2]
        e3 += u[k + 3]
        e4 += u[k + 4]
        e5 += u[k + 5]
        e6 += u[k + 6]
        e7 += u[k + 7]
    for k in range(m, n):
        e0 += u[k]
    return ((e0 + e1) + (e2 + e3)) + ((e4 + e5) + (e6 + e7))


@kernel
def _spring_range(x, f, bi, bj, rest, lo, hi, ka, kb, quartic, want_energy, gx, gy, es):
    """Springs ``lo .. hi-1`` of one body (one material): add forces, return the energy
    (0 unless ``want_energy``).  ``x``, ``f``: flat positions and forces; ``gx``, ``gy``
    and, with ``want_energy``, ``es`` (the bond energies): scratch of at least ``hi - lo``
    each.

    Three passes: gather the bond vectors ``d``, compute the bond forces ``g d`` (one
    contiguous loop, which LLVM vectorises: its square root and division are most of a
    bond's cost and run four at a time), scatter them.  A single fused loop cannot
    vectorise (its loads are gathers) and cost 5.0-5.5 ns per bond against 4.2-4.4 here,
    measured at K = 1 and 4.  With ``want_energy`` the second pass keeps every bond's
    energy and :func:`lane_sum` adds them up (a running sum inside the second pass would
    keep its square roots scalar).  Every bond's force is the same operations on the same
    numbers, added in the same order, as in one fused loop, so the same bits.  The loops
    run from 0 over slices: from a run-time start numba checks every index for
    wraparound."""
    e = 0.0
    if not quartic:
        kb = 0.0
    n = hi - lo
    bi = bi[lo:hi]
    bj = bj[lo:hi]
    rest = rest[lo:hi]
    gx = gx[:n]
    gy = gy[:n]
    es = es[:n]
    for k in range(n):
        i = bi[k]
        j = bj[k]
        gx[k] = x[j] - x[i]
        gy[k] = x[j + 1] - x[i + 1]
    for k in range(n):
        dx = gx[k]
        dy = gy[k]
        r = np.sqrt(dx * dx + dy * dy)
        s = r - rest[k]
        g = spring_tension(s, ka, kb) / r
        gx[k] = g * dx
        gy[k] = g * dy
        if want_energy:
            es[k] = spring_energy(s, ka, kb)
    if want_energy:
        e = lane_sum(es)
    for k in range(n):
        i = bi[k]
        j = bj[k]
        f[i] += gx[k]
        f[i + 1] += gy[k]
        f[j] -= gx[k]
        f[j + 1] -= gy[k]
    return e


@kernel
def _bend_range(x, f, ai, aj, ak, theta0, lo, hi, kt, want_energy, sx, sy, tx, ty, es):
    """Bond-bending springs ``lo .. hi-1`` of one body: add forces, return the energy (0
    unless ``want_energy``).  ``sx, sy, tx, ty`` and, with ``want_energy``, ``es``: scratch
    of at least ``hi - lo`` each.

    Three passes, as :func:`_spring_range`: gather the edges ``u``, ``v``; compute the
    forces on the edges' ends in one contiguous loop, which vectorises (its angle is
    :func:`latticeimpact.physics.atan2`, arithmetic alone); scatter them in the angles'
    order."""
    e = 0.0
    n = hi - lo
    ai = ai[lo:hi]
    aj = aj[lo:hi]
    ak = ak[lo:hi]
    theta0 = theta0[lo:hi]
    sx = sx[:n]
    sy = sy[:n]
    tx = tx[:n]
    ty = ty[:n]
    es = es[:n]
    for a in range(n):
        i = ai[a]
        j = aj[a]
        k = ak[a]
        sx[a] = x[i] - x[k]
        sy[a] = x[i + 1] - x[k + 1]
        tx[a] = x[j] - x[k]
        ty[a] = x[j + 1] - x[k + 1]
    for a in range(n):
        ux = sx[a]
        uy = sy[a]
        vx = tx[a]
        vy = ty[a]
        d = bend_angle(ux, uy, vx, vy) - theta0[a]
        if want_energy:
            es[a] = bend_energy(d, kt)
        g = kt * d
        guu = g / (ux * ux + uy * uy)
        gvv = g / (vx * vx + vy * vy)
        sx[a] = -guu * uy              # the force on i, then on j
        sy[a] = guu * ux
        tx[a] = gvv * vy
        ty[a] = -gvv * vx
    if want_energy:
        e = lane_sum(es)
    for a in range(n):
        i = ai[a]
        j = aj[a]
        k = ak[a]
        f[i] += sx[a]
        f[i + 1] += sy[a]
        f[j] += tx[a]
        f[j + 1] += ty[a]
        f[k] -= sx[a] + tx[a]
        f[k + 1] -= sy[a] + ty[a]
    return e


@kernel
def spring_forces(pos, frc, bonds, want_energy):
    """Add spring forces to ``frc``; return (disk energy, wall energy) (0 unless wanted)."""
    x = pos.reshape(-1)
    f = frc.reshape(-1)
    b = bonds
    nb = b.bi.shape[0]
    gx = np.empty(nb)          # per call, not per system: concurrent runs share a system
    gy = np.empty(nb)
    es = np.empty(nb if want_energy else 0)
    e_disk = _spring_range(x, f, b.bi, b.bj, b.rest, 0, b.n_disk, b.ka_disk, b.kb_disk,
                           b.quartic, want_energy, gx, gy, es)
    e_wall = _spring_range(x, f, b.bi, b.bj, b.rest, b.n_disk, nb, b.ka_wall,
                           b.kb_wall, b.quartic, want_energy, gx, gy, es)
    nt = b.ak.shape[0]
    if nt:
        sx = np.empty(nt)
        sy = np.empty(nt)
        tx = np.empty(nt)
        ty = np.empty(nt)
        es = np.empty(nt if want_energy else 0)
        e_disk += _bend_range(x, f, b.ai, b.aj, b.ak, b.theta0, 0, b.nt_disk, b.kt_disk,
                              want_energy, sx, sy, tx, ty, es)
        e_wall += _bend_range(x, f, b.ai, b.aj, b.ak, b.theta0, b.nt_disk, nt, b.kt_wall,
                              want_energy, sx, sy, tx, ty, es)
    return e_disk, e_wall


@kernel
def build_pairs(pos, surf_d, surf_w, reach, pairs, ref):
    """List (disk, wall) surface pairs closer than ``reach``; store reference positions."""
    nd = surf_d.shape[0]
    for a in range(nd):
        ref[a, 0] = pos[surf_d[a], 0]
        ref[a, 1] = pos[surf_d[a], 1]
    for b in range(surf_w.shape[0]):
        ref[nd + b, 0] = pos[surf_w[b], 0]
        ref[nd + b, 1] = pos[surf_w[b], 1]
    # the wall's contact surface can only be reached inside the disk's padded bounding box
    xmin = np.inf
    xmax = -np.inf
    ymin = np.inf
    for a in range(nd):
        xmin = min(xmin, pos[surf_d[a], 0])
        xmax = max(xmax, pos[surf_d[a], 0])
        ymin = min(ymin, pos[surf_d[a], 1])
    r2 = reach * reach
    n = 0
    for b in range(surf_w.shape[0]):
        j = surf_w[b]
        xj = pos[j, 0]
        yj = pos[j, 1]
        if xj < xmin - reach or xj > xmax + reach or yj < ymin - reach:
            continue
        for a in range(nd):
            i = surf_d[a]
            dx = xj - pos[i, 0]
            dy = yj - pos[i, 1]
            if dx * dx + dy * dy < r2:
                pairs[n, 0] = i
                pairs[n, 1] = j
                n += 1
    return n


@kernel
def needs_rebuild(pos, surf_d, surf_w, ref, half_skin):
    """True when any surface particle moved more than ``half_skin`` since the last build."""
    h2 = half_skin * half_skin
    nd = surf_d.shape[0]
    for a in range(nd):
        dx = pos[surf_d[a], 0] - ref[a, 0]
        dy = pos[surf_d[a], 1] - ref[a, 1]
        if dx * dx + dy * dy > h2:
            return True
    for b in range(surf_w.shape[0]):
        dx = pos[surf_w[b], 0] - ref[nd + b, 0]
        dy = pos[surf_w[b], 1] - ref[nd + b, 1]
        if dx * dx + dy * dy > h2:
            return True
    return False


@kernel
def contact_forces(pos, frc, pairs, npairs, law):
    """Add the contact forces of the listed pairs; return (energy, fx on disk, fy on disk,
    active pairs, the largest pair force)."""
    rc2 = law.rc * law.rc
    energy = 0.0
    fx = 0.0
    fy = 0.0
    active = 0
    strongest = 0.0
    for p in range(npairs):
        i = pairs[p, 0]
        j = pairs[p, 1]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= rc2:
            continue
        r = np.sqrt(r2)
        u, push = contact_pair(r, law)
        energy += u
        g = push / r          # force on j along +d
        frc[j, 0] += g * dx
        frc[j, 1] += g * dy
        frc[i, 0] -= g * dx
        frc[i, 1] -= g * dy
        fx -= g * dx
        fy -= g * dy
        active += 1
        strongest = max(strongest, push)
    return energy, fx, fy, active, strongest


@kernel
def compute_forces(pos, frc, bonds, contact, nlist, tally, want_energy=True):
    """Zero ``frc`` and fill it with all forces; fill ``tally[0]`` (the spring energies are
    left 0 unless ``want_energy``)."""
    frc[:, :] = 0.0
    e_disk, e_wall = spring_forces(pos, frc, bonds, want_energy)
    t = tally[0]
    t["pe_contact"] = 0.0
    t["fx"] = 0.0
    t["fy"] = 0.0
    t["pairs"] = 0.0
    if contact.on:
        if needs_rebuild(pos, contact.surf_d, contact.surf_w, nlist.ref, 0.5 * contact.skin):
            nlist.count[0] = build_pairs(pos, contact.surf_d, contact.surf_w,
                                         contact.law.rc + contact.skin, nlist.pairs, nlist.ref)
        e_c, fx, fy, active, strongest = contact_forces(pos, frc, nlist.pairs,
                                                        nlist.count[0], contact.law)
        t["pe_contact"] = e_c
        t["fx"] = fx
        t["fy"] = fy
        t["pairs"] = active
        t["push_max"] = max(t["push_max"], strongest)
    t["pe_disk"] = e_disk
    t["pe_wall"] = e_wall
