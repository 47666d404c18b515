"""Observables of the state, as numba kernels: one record row, and the test for a disk that
has left the wall sideways.  Their meaning is in :mod:`latticeimpact.runs.simulate`.

A record is one row of :data:`RECORD`, a structured dtype of float64 fields named by
:data:`COLUMNS`; a record array viewed as ``(nrec, NCOL)`` floats is indexed by ``C[name]``.
"""

from __future__ import annotations

import numpy as np

from .conf import kernel
from .kernels import lane_sum

COLUMNS = ("t", "vx", "vy", "omega", "fx", "fy", "pairs", "x_a", "x_c", "slope", "chord",
           "e_trans", "e_rot", "e_disk_internal", "e_wall", "e_contact", "e_total", "cx", "cy")
NCOL = len(COLUMNS)
C = {name: k for k, name in enumerate(COLUMNS)}
RECORD = np.dtype([(name, np.float64) for name in COLUMNS])


def as_table(records) -> np.ndarray:
    """A (nrec,) :data:`RECORD` array as a (nrec, NCOL) float64 view."""
    return records.view(np.float64).reshape(-1, NCOL)


@kernel
def measure(t, pos, vel, bodies, rb, surf_w, pairs, npairs, rc, tally, row, touched):
    """Fill one record ``row`` from the state and the fresh ``tally[0]`` of its forces;
    ``bodies``: the driver's :data:`~latticeimpact.impl_numba.driver.Bodies`; ``rb``: a rigid
    disk's coordinates and velocities (unused for an elastic disk).

    Disk centre of mass, its velocity, spin and energies (an elastic disk's summed over its
    particles; a rigid disk's are its body's, so that only its surface, which the contact
    part reads, needs to be placed); the contact ends ``x_a``, ``x_c``
    (the x-range of the wall's surface particles within rc of the disk, from the centre of
    mass), and two tilts of those particles: ``slope``, a least-squares line through them, and
    ``chord``, the line through the two end particles.  The wall's kinetic energy sums the
    mobile particles ``nd .. n_mobile-1`` (the fixed ones never move), in the lanes of
    :func:`~latticeimpact.impl_numba.kernels.lane_sum`.  ``touched`` (n,) is
    scratch, all False on entry and on return.
    """
    mass = bodies.mass
    nd = bodies.nd
    n_mobile = bodies.n_mobile
    if bodies.rigid:                 # the body's own coordinates: exact, and no sum over it
        m_tot = bodies.inertia[0]
        inertia = bodies.inertia[1]
        cx = rb[0]
        cy = rb[1]
        vx = rb[3]
        vy = rb[4]
        omega = rb[5]
        e_trans = 0.5 * m_tot * (vx * vx + vy * vy)
        e_rot = 0.5 * inertia * omega * omega
        ke_disk = e_trans + e_rot
    else:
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
        e_trans = 0.5 * m_tot * (vx * vx + vy * vy)
        e_rot = 0.5 * ang * ang / inertia
        omega = ang / inertia
    m_wall = mass[nd:n_mobile]             # from 0 over slices: no wraparound checks, and
    v_wall = vel.reshape(-1)[2 * nd:2 * n_mobile]              # half the time (measured)
    ke = np.empty(n_mobile - nd)
    for q in range(n_mobile - nd):
        ke[q] = 0.5 * m_wall[q] * (v_wall[2 * q] ** 2 + v_wall[2 * q + 1] ** 2)
    ke_wall = lane_sum(ke)
    # wall surface particles in contact: the x-range, the chord and a least-squares line
    rc2 = rc * rc
    for p in range(npairs):
        i = pairs[p, 0]
        j = pairs[p, 1]
        dx = pos[j, 0] - pos[i, 0]
        dy = pos[j, 1] - pos[i, 1]
        if dx * dx + dy * dy < rc2:
            touched[j] = True
    xa = np.inf
    xc = -np.inf
    ya = 0.0
    yc = 0.0
    count = 0
    sx = 0.0
    sy = 0.0
    for b in range(surf_w.shape[0]):
        j = surf_w[b]
        if touched[j]:
            x = pos[j, 0]
            if x < xa:
                xa = x
                ya = pos[j, 1]
            if x > xc:
                xc = x
                yc = pos[j, 1]
            sx += x
            sy += pos[j, 1]
            count += 1
    slope = np.nan
    chord = np.nan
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
        chord = (yc - ya) / (xc - xa)
    for p in range(npairs):
        touched[pairs[p, 1]] = False
    if count == 0:
        xa = np.nan
        xc = np.nan
    else:
        xa -= cx
        xc -= cx
    s = tally[0]
    row["t"] = t
    row["vx"] = vx
    row["vy"] = vy
    row["omega"] = omega
    row["fx"] = s["fx"]
    row["fy"] = s["fy"]
    row["pairs"] = s["pairs"]
    row["x_a"] = xa
    row["x_c"] = xc
    row["slope"] = slope
    row["chord"] = chord
    row["e_trans"] = e_trans
    row["e_rot"] = e_rot
    row["e_disk_internal"] = ke_disk - e_trans - e_rot + s["pe_disk"]
    row["e_wall"] = ke_wall + s["pe_wall"]
    row["e_contact"] = s["pe_contact"]
    row["e_total"] = ke_disk + ke_wall + s["pe_disk"] + s["pe_wall"] + s["pe_contact"]
    row["cx"] = cx
    row["cy"] = cy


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
