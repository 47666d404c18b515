"""Numba kernels: forces, energies, the contact neighbour list and the integrator driver.

Kernels see raw contiguous arrays only.  Layout, stated once:

- ``pos, vel, frc``: (n, 2) float64, disk particles first (``0 .. nd-1``), then the wall;
- ``inv_mass``: (n,) float64; the integrated (mobile) particles are ``0 .. n_mobile-1``, the
  fixed ones follow and are never touched by a drift or a kick;
- bonds: ``bi, bj`` (nb,) uint32 flat offsets ``2 * particle`` into ``pos.reshape(-1)``,
  ``rest`` (nb,) float64, the disk's bonds first
  (``0 .. nbd-1``), one material per body ``mats = (ka_d, kb_d, ka_w, kb_w)``; bonds between
  two fixed particles are not in the list;
- contact: ``surf_d`` (disk surface, global indices), ``surf_w`` (wall contact surface, global
  indices); ``pairs`` (cap, 2) int64 holds (disk particle, wall particle) candidates within
  ``rc + skin``, rebuilt when a surface particle has moved ``skin / 2`` since the last build;
- ``scal``: (6,) float64, filled by :func:`compute_forces`:
  ``[pe_disk_springs, pe_wall_springs, pe_contact, fx_on_disk, fy_on_disk, active_pairs]``.

Energies (physics.md §2):
  springs ``V(s) = ka s^2/2 + kb s^4/4`` with ``s = |x_j - x_i| - rest``;
  contact ``U_s(r) = A e^{-r/lam} - A e^{-rc/lam} + (r - rc) (A/lam) e^{-rc/lam}``, ``r < rc``.
"""

from __future__ import annotations

import numpy as np

from ._jit import kernel

# record columns
COLUMNS = ("t", "vx", "vy", "omega", "fx", "fy", "pairs", "x_a", "x_c", "slope",
           "e_trans", "e_rot", "e_disk_internal", "e_wall", "e_contact", "e_total", "cx", "cy")
NCOL = len(COLUMNS)
C = {name: k for k, name in enumerate(COLUMNS)}
E_TOTAL = C["e_total"]

# status codes of advance()
RUNNING, NONFINITE, ENERGY_DRIFT, SEPARATED, SLID_OFF = 0, 1, 2, 3, 4


@kernel
def _bond_force(x, i, j, rest, ka, kb, quartic):
    """Force on the particle at flat offset ``i`` from the spring to ``j``, and the stretch."""
    dx = x[j] - x[i]
    dy = x[j + 1] - x[i + 1]
    r = np.sqrt(dx * dx + dy * dy)
    s = r - rest
    if quartic:
        g = (ka + kb * s * s) * s / r
    else:
        g = ka * s / r
    return g * dx, g * dy, s


@kernel
def _spring_range(x, f, bi, bj, rest, lo, hi, ka, kb, quartic, want_energy):
    """Springs ``lo .. hi-1`` of one body (one material): add forces, return the energy
    (0 unless ``want_energy``).

    ``x``, ``f``: flat positions and forces; ``bi``, ``bj``: flat offsets ``2 * particle``.
    """
    e = 0.0
    for k in range(lo, hi):
        i = bi[k]
        j = bj[k]
        fx, fy, s = _bond_force(x, i, j, rest[k], ka, kb, quartic)
        if want_energy:
            s2 = s * s
            e += 0.5 * ka * s2 + 0.25 * kb * s2 * s2
        f[i] += fx
        f[i + 1] += fy
        f[j] -= fx
        f[j + 1] -= fy
    return e


@kernel
def spring_forces(pos, frc, bi, bj, rest, mats, quartic, nbd, want_energy):
    """Add spring forces to ``frc``; return (disk energy, wall energy) (0 unless wanted).

    ``bi``, ``bj`` are flat offsets (``2 * particle``) into ``pos.reshape(-1)``: no index
    arithmetic is left in the bond loop.  ``mats = (ka_disk, kb_disk, ka_wall, kb_wall)``: one
    material per body, bonds ``0 .. nbd-1`` are the disk's.
    """
    x = pos.reshape(-1)
    f = frc.reshape(-1)
    e_disk = _spring_range(x, f, bi, bj, rest, 0, nbd, mats[0], mats[1], quartic, want_energy)
    e_wall = _spring_range(x, f, bi, bj, rest, nbd, bi.shape[0], mats[2], mats[3], quartic,
                           want_energy)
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
def contact_forces(pos, frc, pairs, npairs, A, lam, rc):
    """Add shifted-force contact forces; return (energy, fx on disk, fy on disk, active)."""
    f_cut = A / lam * np.exp(-rc / lam)
    u_cut = A * np.exp(-rc / lam)
    rc2 = rc * rc
    energy = 0.0
    fx = 0.0
    fy = 0.0
    active = 0
    for p in range(npairs):
        i = pairs[p, 0]
        j = pairs[p, 1]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        r2 = dx * dx + dy * dy
        if r2 >= rc2:
            continue
        r = np.sqrt(r2)
        u = A * np.exp(-r / lam)
        energy += u - u_cut + (r - rc) * f_cut
        g = (u / lam - f_cut) / r          # force on j along +d
        frc[j, 0] += g * dx
        frc[j, 1] += g * dy
        frc[i, 0] -= g * dx
        frc[i, 1] -= g * dy
        fx -= g * dx
        fy -= g * dy
        active += 1
    return energy, fx, fy, active


@kernel
def compute_forces(pos, frc, bonds, contact, nlist, scal, want_energy=True):
    """Zero ``frc`` and fill it with all forces; fill ``scal`` (see module docstring; the
    spring energies are left 0 unless ``want_energy``).

    ``bonds = (bi, bj, rest, mats, quartic, nbd)``, ``mats = (ka_d, kb_d, ka_w, kb_w)``,
    ``contact = (surf_d, surf_w, A, lam, rc, skin, active)``,
    ``nlist = (pairs, npairs_box, ref)``.
    """
    bi, bj, rest, mats, quartic, nbd = bonds
    surf_d, surf_w, A, lam, rc, skin, contact_on = contact
    pairs, npairs_box, ref = nlist
    frc[:, :] = 0.0
    e_disk, e_wall = spring_forces(pos, frc, bi, bj, rest, mats, quartic, nbd, want_energy)
    e_c = 0.0
    fx = 0.0
    fy = 0.0
    active = 0
    if contact_on:
        if needs_rebuild(pos, surf_d, surf_w, ref, 0.5 * skin):
            npairs_box[0] = build_pairs(pos, surf_d, surf_w, rc + skin, pairs, ref)
        e_c, fx, fy, active = contact_forces(pos, frc, pairs, npairs_box[0], A, lam, rc)
    scal[0] = e_disk
    scal[1] = e_wall
    scal[2] = e_c
    scal[3] = fx
    scal[4] = fy
    scal[5] = active


@kernel
def measure(t, pos, vel, mass, nd, surf_w, pairs, npairs, rc, scal, row):
    """Fill one record ``row`` (see ``COLUMNS``) from the state and a fresh ``scal``."""
    m_tot = 0.0
    cx = 0.0
    cy = 0.0
    vx = 0.0
    vy = 0.0
    ke_disk = 0.0
    for i in range(nd):
        m = mass[i]
        m_tot += m
        cx += m * pos[i, 0]
        cy += m * pos[i, 1]
        vx += m * vel[i, 0]
        vy += m * vel[i, 1]
        ke_disk += 0.5 * m * (vel[i, 0] ** 2 + vel[i, 1] ** 2)
    cx /= m_tot
    cy /= m_tot
    vx /= m_tot
    vy /= m_tot
    ang = 0.0
    inertia = 0.0
    for i in range(nd):
        m = mass[i]
        rx = pos[i, 0] - cx
        ry = pos[i, 1] - cy
        ang += m * (rx * (vel[i, 1] - vy) - ry * (vel[i, 0] - vx))
        inertia += m * (rx * rx + ry * ry)
    ke_wall = 0.0
    for i in range(nd, pos.shape[0]):
        ke_wall += 0.5 * mass[i] * (vel[i, 0] ** 2 + vel[i, 1] ** 2)
    e_trans = 0.5 * m_tot * (vx * vx + vy * vy)
    e_rot = 0.5 * ang * ang / inertia
    # wall surface particles in contact: the x-range and a least-squares line y = a + b x
    rc2 = rc * rc
    touched = np.zeros(pos.shape[0], dtype=np.bool_)
    for p in range(npairs):
        i = pairs[p, 0]
        j = pairs[p, 1]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        if dx * dx + dy * dy < rc2:
            touched[j] = True
    xa = np.inf
    xc = -np.inf
    count = 0
    sx = 0.0
    sy = 0.0
    for b in range(surf_w.shape[0]):
        j = surf_w[b]
        if touched[j]:
            x = pos[j, 0]
            xa = min(xa, x)
            xc = max(xc, x)
            sx += x
            sy += pos[j, 1]
            count += 1
    slope = np.nan
    if count >= 2:
        mx = sx / count
        my = sy / count
        sxx = 0.0
        sxy = 0.0
        for b in range(surf_w.shape[0]):
            j = surf_w[b]
            if touched[j]:
                sxx += (pos[j, 0] - mx) ** 2
                sxy += (pos[j, 0] - mx) * (pos[j, 1] - my)
        slope = sxy / sxx
    if count == 0:
        xa = np.nan
        xc = np.nan
    else:
        xa -= cx
        xc -= cx
    row[0] = t
    row[1] = vx
    row[2] = vy
    row[3] = ang / inertia
    row[4] = scal[3]
    row[5] = scal[4]
    row[6] = scal[5]
    row[7] = xa
    row[8] = xc
    row[9] = slope
    row[10] = e_trans
    row[11] = e_rot
    row[12] = ke_disk - e_trans - e_rot + scal[0]
    row[13] = ke_wall + scal[1]
    row[14] = scal[2]
    row[15] = ke_disk + ke_wall + scal[0] + scal[1] + scal[2]
    row[16] = cx
    row[17] = cy


@kernel
def beyond_the_wall(pos, surf_d, surf_w, rc):
    """True when the whole disk surface is more than ``rc`` beyond either end of the wall's
    contact surface: only that surface is in contact with the disk, so it cannot touch
    again."""
    if surf_w.shape[0] == 0:
        return False
    wlo = np.inf
    whi = -np.inf
    for b in range(surf_w.shape[0]):
        wlo = min(wlo, pos[surf_w[b], 0])
        whi = max(whi, pos[surf_w[b], 0])
    dlo = np.inf
    dhi = -np.inf
    for a in range(surf_d.shape[0]):
        dlo = min(dlo, pos[surf_d[a], 0])
        dhi = max(dhi, pos[surf_d[a], 0])
    return dlo > whi + rc or dhi < wlo - rc


@kernel
def advance(pos, vel, frc, mass, inv_mass, n_mobile, nd, bonds, contact, nlist, scal,
            drift, kick, dt, step0, nsteps, record_every, rec, nrec_box,
            e0, ke0, energy_bound, contact_steps, stop_on_separation):
    """Advance ``nsteps`` steps of the scheme (``drift``, ``kick``) from global step ``step0``.

    ``frc``/``scal`` must hold the forces of the current positions on entry; they hold those
    of the final positions on return.  Every ``record_every`` global steps a row is appended
    to ``rec`` (``nrec_box[0]`` rows so far).  ``contact_steps = [first, last]`` global steps
    with an active contact pair (-1 before any).

    Returns ``(status, steps_done)``; status is ``RUNNING``, ``NONFINITE`` or ``ENERGY_DRIFT``
    (the run diverged: the state is garbage), ``SEPARATED`` (the collision has ended) or
    ``SLID_OFF`` (the disk left the wall sideways, see :func:`beyond_the_wall`).
    """
    pairs, npairs_box, ref = nlist
    rc = contact[4]
    nstage = kick.shape[0]
    # a scheme ending in a kick evaluates its last force at the step's final positions: on a
    # record step that evaluation also computes the energies, instead of an extra one
    kick_last = drift[nstage] == 0.0 and kick[nstage - 1] != 0.0
    flat_pos = pos.reshape(-1)[: 2 * n_mobile]
    flat_vel = vel.reshape(-1)[: 2 * n_mobile]
    flat_frc = frc.reshape(-1)[: 2 * n_mobile]
    w_dof = np.empty(2 * n_mobile)
    for i in range(n_mobile):
        w_dof[2 * i] = inv_mass[i]
        w_dof[2 * i + 1] = inv_mass[i]
    valid = True
    fresh = False
    for s in range(nsteps):
        recording = (step0 + s + 1) % record_every == 0
        for k in range(nstage + 1):
            a = drift[k] * dt
            if a != 0.0:
                for q in range(flat_pos.shape[0]):
                    flat_pos[q] += a * flat_vel[q]
                valid = False
            if k < nstage and kick[k] != 0.0:
                if not valid:
                    fresh = recording and kick_last and k == nstage - 1
                    compute_forces(pos, frc, bonds, contact, nlist, scal, fresh)
                    valid = True
                b = kick[k] * dt
                for q in range(flat_vel.shape[0]):
                    flat_vel[q] += b * w_dof[q] * flat_frc[q]
        step = step0 + s + 1
        if scal[5] > 0:
            if contact_steps[0] < 0:
                contact_steps[0] = step
            contact_steps[1] = step
        if recording:
            if not (valid and fresh):
                compute_forces(pos, frc, bonds, contact, nlist, scal, True)
                valid = True
            fresh = False
            row = rec[nrec_box[0]]
            measure(step * dt, pos, vel, mass, nd, contact[1], pairs, npairs_box[0], rc,
                    scal, row)
            nrec_box[0] += 1
            e = row[E_TOTAL]
            if not np.isfinite(e):
                return NONFINITE, s + 1
            if abs(e - e0) > energy_bound * ke0:
                return ENERGY_DRIFT, s + 1
            if stop_on_separation and contact_steps[0] >= 0 and scal[5] == 0:
                if row[2] > 0.0:
                    return SEPARATED, s + 1
                if beyond_the_wall(pos, contact[0], contact[1], rc):
                    return SLID_OFF, s + 1
    if not valid:
        compute_forces(pos, frc, bonds, contact, nlist, scal, True)
    return RUNNING, nsteps
