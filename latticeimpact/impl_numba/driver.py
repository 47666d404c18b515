"""The integrator driver: any splitting scheme of :mod:`.integrators`, advanced in three parts,
stepping (:func:`step`), recording (:func:`record`) and stop tests
(:func:`stop_status`), which :func:`advance` strings together.

The drift and the kick act on the mobile particles through :data:`Bodies`.  A rigid disk
(``Bodies.rigid``) is one body: its coordinates ``(X, Y, theta)`` drift with its momenta
``(P / M, L / I)`` and its momenta are kicked by the total contact force and torque on its
particles.  In 2D the free rigid body's flow is exact (theta grows linearly), so every
scheme stays symplectic and time-reversible with it.  The disk particles' positions and
velocities are the body's (``x_i = X + R(theta) b_i``, ``v_i = V + omega z x (x_i - X)``):
its surface's positions at every drift, for the forces; every particle's where the caller
sees them.  The records read the body's coordinates themselves.
The forces come from :func:`latticeimpact.impl_numba.kernels.compute_forces`.  Layout: see
:mod:`latticeimpact.impl_numba.kernels`.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .conf import kernel
from .kernels import build_pairs, compute_forces
from .observables import RECORD, beyond_the_wall, measure

Bodies = namedtuple("Bodies", "mass inv_mass_dof inv_mass_common n_mobile nd rigid body "
                    "inertia loaded")
"""Masses (n,), inverse masses per mobile degree of freedom (2 n_mobile,),
``inv_mass_common``, the inverse mass that every particle-kicked degree of freedom shares
(an elastic disk's and the wall's mobile ones; a rigid disk's wall's), or 0 where they
differ (:func:`kick_drift` then loads no inverse-mass array), the number of mobile particles
(they come first) and of disk particles; for a ``rigid`` disk, its particles'
offsets ``body`` (nd, 2) from its centre of mass at ``theta = 0``, ``inertia`` = (M, I), and
``loaded``, the disk particles that any force acts on (its surface: a rigid disk has no
springs).  Only those are placed at every drift and summed at every kick; the others are
placed, and every disk particle's velocity set, only where the caller sees them (the end of
:func:`advance`; :func:`rigid_place` with ``everything``)."""
State = namedtuple("State", "pos vel frc rb")
"""Particle positions, velocities and forces (n, 2); ``rb`` = (X, Y, theta, V_x, V_y, omega),
the rigid disk's coordinates and velocities (unused for an elastic disk)."""
Coefficients = namedtuple("Coefficients", "drift kick")
Clock = namedtuple("Clock", "dt step0 nsteps record_every keep_every")
"""The step ``dt``, the first global step ``step0`` and how many to take; the record clock
ticks every ``record_every`` global steps, and every ``keep_every``-th tick a record is kept
(:meth:`latticeimpact.model.numerics.Numerics.thinning`): at the other ticks only the
collision's end is tested, and recorded where found."""
StopRule = namedtuple("StopRule", "e0 ke0 energy_bound on_separation floor")
"""Stop when the energy error passes ``energy_bound * ke0``, when the collision has ended (if
``on_separation``), or when the disk's centre of mass falls below ``floor`` (it punched
through the wall)."""
Log = namedtuple("Log", "rec count contact_steps peak peak_pos peak_rb touched")
"""Records (a :data:`latticeimpact.impl_numba.observables.RECORD` array), how many are filled (1,),
``contact_steps = [first, last]``, the global steps with an active contact pair (-1 before),
and the state of maximum normal contact force: ``peak = [t, fx, fy]`` (fy = -inf before) and
the positions then of what its record needs, ``peak_pos`` (nd + len(surf_w), 2): the disk's
particles (a rigid disk's: its ``rb`` then, ``peak_rb``, places them afterwards), then the
wall's contact surface.  The peak is checked at every step whose final
forces are known (every step of a scheme that ends in a kick, the record steps of others), so
it needs no record clock.  ``touched`` (n,) is the records' scratch (all False between
records)."""


def new_log(n_records, n_particles, n_peak):
    """An empty log: room for ``n_records`` records of a system of ``n_particles``, whose peak
    state holds ``n_peak`` = nd + len(surf_w) positions."""
    return Log(np.zeros(n_records, dtype=RECORD), np.zeros(1, dtype=np.int64),
               -np.ones(2, dtype=np.int64), np.array([0.0, 0.0, -np.inf]),
               np.zeros((n_peak, 2)), np.zeros(6), np.zeros(n_particles, dtype=np.bool_))

# status codes of advance()
RUNNING, NONFINITE, ENERGY_DRIFT, SEPARATED, SLID_OFF, PUNCHED_THROUGH = 0, 1, 2, 3, 4, 5


@kernel
def step(state, bodies, bonds, contact, nlist, tally, scheme, dt, valid, energy_at_end,
         pending, defer):
    """One step of ``scheme``.  ``valid``: the forces in ``state.frc`` belong to the current
    positions (first-same-as-last reuse).  With ``energy_at_end``, a force evaluation at the
    step's last kick also computes the energies.

    A kick is applied in one pass with the drift that follows it (and a kick left over by the
    previous step, ``pending``, with the first): ``v += b w f`` then ``x += a v`` element by
    element, the same operations in the same order as two passes, so the same bits.  With
    ``defer`` the step's last kick, when nothing follows it, is left pending for the next
    step instead (the velocities are then half a kick behind until it is applied).
    Returns ``(valid, fresh, pending)``: whether the final forces belong to the final
    positions, whether they carry the energies, and the kick coefficient (times dt) left
    pending (0: none)."""
    n = 2 * bodies.n_mobile
    lo = 2 * bodies.nd if bodies.rigid else 0      # a rigid disk moves as one body
    x = state.pos.reshape(-1)[lo:n]
    v = state.vel.reshape(-1)[lo:n]
    f = state.frc.reshape(-1)[lo:n]
    w = bodies.inv_mass_dof[lo:n]
    wc = bodies.inv_mass_common
    nstage = scheme.kick.shape[0]
    fresh = False
    p1 = pending                                   # kicks not applied yet, in their order
    p2 = 0.0
    for k in range(nstage + 1):
        a = scheme.drift[k] * dt
        if a != 0.0:
            kick_drift(x, v, f, w, wc, p1, p2, a)
            if bodies.rigid:
                if p1 != 0.0:
                    rigid_kick(state, bodies, p1, p2)
                rigid_drift(state, bodies, a)
            p1 = 0.0
            p2 = 0.0
            valid = False
        if k < nstage and scheme.kick[k] != 0.0:
            if not valid:
                if p1 != 0.0:          # pending kicks use the old forces: apply them first
                    flush(state, bodies, x, v, f, w, wc, p1, p2)
                    p1 = 0.0
                    p2 = 0.0
                fresh = energy_at_end and k == nstage - 1
                compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, fresh)
                valid = True
            b = scheme.kick[k] * dt
            if p1 == 0.0:
                p1 = b
            elif p2 == 0.0:
                p2 = b
            else:
                flush(state, bodies, x, v, f, w, wc, p1, p2)
                p1 = b
                p2 = 0.0
    if p2 != 0.0 or (p1 != 0.0 and not defer):
        flush(state, bodies, x, v, f, w, wc, p1, p2)
        p1 = 0.0
    return valid, fresh, p1


@kernel
def kick_drift(x, v, f, w, wc, b1, b2, a):
    """``v += b1 w f``, then ``v += b2 w f`` (if ``b2`` is non-zero), then ``x += a v`` (if
    ``a`` is), element by element in one pass; ``b1 = 0``: the drift alone.  Where every
    mass is alike (``wc``, the common inverse mass, non-zero), ``b w f`` is ``(b wc) f``:
    the same bits, without loading ``w`` (one stream less to read).  The loops
    start at 0 (the caller slices): from a run-time start numba keeps its negative-index
    check in the loop, which then does not vectorise and costs about twice as much."""
    m = x.shape[0]
    if b1 == 0.0:
        for q in range(m):
            x[q] += a * v[q]
    elif wc != 0.0:
        c1 = b1 * wc
        c2 = b2 * wc
        if b2 != 0.0 and a != 0.0:
            for q in range(m):
                v[q] += c1 * f[q]
                v[q] += c2 * f[q]
                x[q] += a * v[q]
        elif b2 != 0.0:
            for q in range(m):
                v[q] += c1 * f[q]
                v[q] += c2 * f[q]
        elif a != 0.0:
            for q in range(m):
                v[q] += c1 * f[q]
                x[q] += a * v[q]
        else:
            for q in range(m):
                v[q] += c1 * f[q]
    elif b2 != 0.0 and a != 0.0:
        for q in range(m):
            v[q] += b1 * w[q] * f[q]
            v[q] += b2 * w[q] * f[q]
            x[q] += a * v[q]
    elif b2 != 0.0:
        for q in range(m):
            v[q] += b1 * w[q] * f[q]
            v[q] += b2 * w[q] * f[q]
    elif a != 0.0:
        for q in range(m):
            v[q] += b1 * w[q] * f[q]
            x[q] += a * v[q]
    else:
        for q in range(m):
            v[q] += b1 * w[q] * f[q]


@kernel
def flush(state, bodies, x, v, f, w, wc, b1, b2):
    """Apply the pending kicks ``b1`` (then ``b2``, if non-zero) with the current forces."""
    kick_drift(x, v, f, w, wc, b1, b2, 0.0)
    if bodies.rigid:
        rigid_kick(state, bodies, b1, b2)


@kernel
def rigid_place(state, bodies, everything=True):
    """Set the disk particles' positions from the rigid body's ``rb``: every particle's, and
    its velocity, with ``everything``; else the positions of the ``loaded`` ones only."""
    rb = state.rb
    c = np.cos(rb[2])
    s = np.sin(rb[2])
    m = bodies.nd if everything else bodies.loaded.shape[0]
    for a in range(m):
        i = a if everything else bodies.loaded[a]
        rx = c * bodies.body[i, 0] - s * bodies.body[i, 1]
        ry = s * bodies.body[i, 0] + c * bodies.body[i, 1]
        state.pos[i, 0] = rb[0] + rx
        state.pos[i, 1] = rb[1] + ry
        if everything:
            state.vel[i, 0] = rb[3] - rb[5] * ry
            state.vel[i, 1] = rb[4] + rb[5] * rx


@kernel
def rigid_drift(state, bodies, a):
    """``(X, Y, theta) += a (V_x, V_y, omega)``: the free flow of a 2D rigid body; the loaded
    particles follow."""
    rb = state.rb
    rb[0] += a * rb[3]
    rb[1] += a * rb[4]
    rb[2] += a * rb[5]
    rigid_place(state, bodies, False)


@kernel
def rigid_kick(state, bodies, b, b2=0.0):
    """``(P, L) += b (F, tau)``, then ``+= b2 (F, tau)`` if ``b2`` is non-zero (two kicks
    with the same forces, summed once): the total force and torque (about the centre of
    mass) of the forces on the disk particles (the loaded ones: on the others they are 0)."""
    rb = state.rb
    fx = 0.0
    fy = 0.0
    tau = 0.0
    for a in range(bodies.loaded.shape[0]):
        i = bodies.loaded[a]
        fi = state.frc[i, 0]
        fj = state.frc[i, 1]
        fx += fi
        fy += fj
        tau += (state.pos[i, 0] - rb[0]) * fj - (state.pos[i, 1] - rb[1]) * fi
    rb[3] += b * fx / bodies.inertia[0]
    rb[4] += b * fy / bodies.inertia[0]
    rb[5] += b * tau / bodies.inertia[1]
    if b2 != 0.0:
        rb[3] += b2 * fx / bodies.inertia[0]
        rb[4] += b2 * fy / bodies.inertia[0]
        rb[5] += b2 * tau / bodies.inertia[1]


@kernel
def record(t, state, bodies, bonds, contact, nlist, tally, log, fresh):
    """Append one record at time ``t``; a force evaluation with energies first unless
    ``fresh``.  Returns the row.  A rigid disk's inner particles are not placed: the record
    reads its body's coordinates and its surface (placed at every drift)."""
    if not fresh:
        compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, True)
    row = log.rec[log.count[0]]
    measure(t, state.pos, state.vel, bodies, state.rb, contact.surf_w, nlist.pairs,
            nlist.count[0], contact.law.rc, tally, row, log.touched)
    log.count[0] += 1
    return row


@kernel
def start(state, bodies, bonds, contact, nlist, tally, log):
    """Make a run's first record, at t = 0, into an empty ``log``: a rigid disk's particles
    placed from its ``rb`` first, then the forces of the initial positions with their
    energies (:func:`advance` needs them on entry).  One call for what a run does before
    its steps (each call from Python costs tens of microseconds in unpacking its tuples)."""
    if bodies.rigid:
        rigid_place(state, bodies, True)
    return record(0.0, state, bodies, bonds, contact, nlist, tally, log, False)


@kernel
def stop_status(row, state, contact, tally, log, rule):
    """``NONFINITE`` or ``ENERGY_DRIFT`` (the run diverged: the state is garbage),
    ``SEPARATED`` (no pair inside rc and the disk moves away), ``SLID_OFF`` (the disk left
    the wall sideways, see :func:`~latticeimpact.impl_numba.observables.beyond_the_wall`),
    ``PUNCHED_THROUGH`` (the whole disk passed below the wall's bottom), or ``RUNNING``."""
    e = row["e_total"]
    if not np.isfinite(e):
        return NONFINITE
    if abs(e - rule.e0) > rule.energy_bound * rule.ke0:
        return ENERGY_DRIFT
    if row["cy"] < rule.floor:
        return PUNCHED_THROUGH
    if rule.on_separation and log.contact_steps[0] >= 0 and tally[0]["pairs"] == 0:
        if row["vy"] > 0.0:
            return SEPARATED
        if beyond_the_wall(state.pos, contact.surf_d, contact.surf_w, contact.law.rc):
            return SLID_OFF
    return RUNNING


@kernel
def moving_away(state, bodies):
    """Whether the disk's centre of mass moves up (away from the wall): a rigid disk's
    ``V_y``, an elastic disk's momentum summed over its particles."""
    if bodies.rigid:
        return state.rb[4] > 0.0
    p = 0.0
    for i in range(bodies.nd):
        p += bodies.mass[i] * state.vel[i, 1]
    return p > 0.0


@kernel
def settle(state, bodies, pending):
    """Apply the kick ``pending`` (times dt) that :func:`step` left with ``defer``: the step's
    velocities are then current, the same bits as a step that did not defer it."""
    n = 2 * bodies.n_mobile
    lo = 2 * bodies.nd if bodies.rigid else 0
    flush(state, bodies, state.pos.reshape(-1)[lo:n], state.vel.reshape(-1)[lo:n],
          state.frc.reshape(-1)[lo:n], bodies.inv_mass_dof[lo:n], bodies.inv_mass_common,
          pending, 0.0)


@kernel
def keep_peak(state, bodies, contact, log):
    """Copy what the peak's record needs: the disk's positions (a rigid disk's ``rb``), then
    the wall surface's."""
    nd = bodies.nd
    if bodies.rigid:
        log.peak_rb[:] = state.rb
    else:
        for i in range(nd):
            log.peak_pos[i, 0] = state.pos[i, 0]
            log.peak_pos[i, 1] = state.pos[i, 1]
    for b in range(contact.surf_w.shape[0]):
        j = contact.surf_w[b]
        log.peak_pos[nd + b, 0] = state.pos[j, 0]
        log.peak_pos[nd + b, 1] = state.pos[j, 1]


@kernel
def peak_record(pos, vel, bodies, contact, nlist, tally, log, row):
    """Fill ``row`` with the record of the state of maximum normal force (its geometry: the
    contact ends and tilts; its energies mean nothing): the disk's and the contact surface's
    positions then are set in ``pos`` (any positions elsewhere; a rigid disk's placed from
    its ``peak_rb``), the pairs found again in ``nlist``.  ``vel`` (n, 2) zeros (a rigid
    disk's record reads its body's velocities), ``tally`` a new one: scratch."""
    nd = bodies.nd
    surf_w = contact.surf_w
    for b in range(surf_w.shape[0]):
        j = surf_w[b]
        pos[j, 0] = log.peak_pos[nd + b, 0]
        pos[j, 1] = log.peak_pos[nd + b, 1]
    if bodies.rigid:
        rigid_place(State(pos, vel, vel, log.peak_rb), bodies, True)
    else:
        for i in range(nd):
            pos[i, 0] = log.peak_pos[i, 0]
            pos[i, 1] = log.peak_pos[i, 1]
    npairs = build_pairs(pos, contact.surf_d, surf_w, contact.law.rc, nlist.pairs, nlist.ref)
    t = tally[0]
    t["fx"] = log.peak[1]
    t["fy"] = log.peak[2]
    t["pairs"] = npairs
    measure(log.peak[0], pos, vel, bodies, log.peak_rb, surf_w, nlist.pairs, npairs,
            contact.law.rc, tally, row, log.touched)


@kernel
def advance(state, bodies, bonds, contact, nlist, tally, scheme, clock, log, rule):
    """Advance ``clock.nsteps`` steps from global step ``clock.step0``, recording every
    ``clock.record_every * clock.keep_every`` global steps (and where the collision ends).

    ``state.frc`` and ``tally`` must hold the forces of the current positions on entry; they
    hold those of the final positions on return, and every particle's position and velocity
    is current (a rigid disk's too).  Between records a step's last kick is deferred to the
    next step's first pass (:func:`step`).  Returns ``(status, steps_done)``.

    The stop rule is tested at every kept record.  Between them the collision's end alone is
    tested, where the step's final forces are known (a scheme that ends in a kick): at every
    tick of the record clock, and for a rigid disk at every step (its ``V_y`` is one number,
    an elastic disk's a sum over its particles).  With no pair inside rc after a contact and
    the disk moving away, that step is recorded and the stop rule ends the run there.
    """
    nstage = scheme.kick.shape[0]
    # a scheme ending in a kick evaluates its last force at the step's final positions: on a
    # record step that evaluation also computes the energies, instead of an extra one
    kick_last = scheme.drift[nstage] == 0.0 and scheme.kick[nstage - 1] != 0.0
    valid = True
    pending = 0.0
    for s in range(clock.nsteps):
        n = clock.step0 + s + 1
        tick = n % clock.record_every == 0
        recording = tick and (n // clock.record_every) % clock.keep_every == 0
        defer = not recording and s < clock.nsteps - 1
        valid, fresh, pending = step(state, bodies, bonds, contact, nlist, tally, scheme,
                                     clock.dt, valid, recording and kick_last, pending, defer)
        if tally[0]["pairs"] > 0:
            if log.contact_steps[0] < 0:
                log.contact_steps[0] = n
            log.contact_steps[1] = n
        elif ((tick or bodies.rigid) and not recording and valid and rule.on_separation
              and log.contact_steps[0] >= 0 and moving_away(state, bodies)):
            if pending != 0.0:
                settle(state, bodies, pending)
                pending = 0.0
            recording = True              # the collision has ended: record, then stop
            fresh = False
        if recording:
            row = record(n * clock.dt, state, bodies, bonds, contact, nlist, tally, log,
                         valid and fresh)
            valid = True
        if valid and tally[0]["fy"] > log.peak[2]:
            log.peak[0] = n * clock.dt
            log.peak[1] = tally[0]["fx"]
            log.peak[2] = tally[0]["fy"]
            keep_peak(state, bodies, contact, log)
        if recording:
            status = stop_status(row, state, contact, tally, log, rule)
            if status != RUNNING:
                if bodies.rigid:
                    rigid_place(state, bodies, True)
                return status, s + 1
    if not valid:
        compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, True)
    if bodies.rigid:
        rigid_place(state, bodies, True)
    return RUNNING, clock.nsteps
