"""The integrator driver: any splitting scheme of :mod:`.integrators`, advanced in three parts,
stepping (:func:`step`), recording (:func:`record`) and stop tests
(:func:`stop_status`), which :func:`advance` strings together.

The drift and the kick act on the mobile particles through :data:`Bodies`.  A rigid disk
(``Bodies.rigid``) is one body: its coordinates ``(X, Y, theta)`` drift with its momenta
``(P / M, L / I)`` and its momenta are kicked by the total contact force and torque on its
particles.  In 2D the free rigid body's flow is exact (theta grows linearly), so every
scheme stays symplectic and time-reversible with it.  The disk particles' positions and
velocities are kept equal to the body's (``x_i = X + R(theta) b_i``,
``v_i = V + omega z x (x_i - X)``), so that the forces and the records see them as usual.
The forces come from :func:`latticeimpact.impl_numba.kernels.compute_forces`.  Layout: see
:mod:`latticeimpact.impl_numba.kernels`.
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np

from .conf import kernel
from .kernels import compute_forces
from .observables import RECORD, beyond_the_wall, measure

Bodies = namedtuple("Bodies", "mass inv_mass_dof n_mobile nd rigid body inertia")
"""Masses (n,), inverse masses per mobile degree of freedom (2 n_mobile,), the number of
mobile particles (they come first) and of disk particles; for a ``rigid`` disk, its particles'
offsets ``body`` (nd, 2) from its centre of mass at ``theta = 0``, and ``inertia`` = (M, I)."""
State = namedtuple("State", "pos vel frc rb")
"""Particle positions, velocities and forces (n, 2); ``rb`` = (X, Y, theta, V_x, V_y, omega),
the rigid disk's coordinates and velocities (unused for an elastic disk)."""
Coefficients = namedtuple("Coefficients", "drift kick")
Clock = namedtuple("Clock", "dt step0 nsteps record_every")
StopRule = namedtuple("StopRule", "e0 ke0 energy_bound on_separation floor")
"""Stop when the energy error passes ``energy_bound * ke0``, when the collision has ended (if
``on_separation``), or when the disk's centre of mass falls below ``floor`` (it punched
through the wall)."""
Log = namedtuple("Log", "rec count contact_steps peak peak_pos")
"""Records (a :data:`latticeimpact.impl_numba.observables.RECORD` array), how many are filled (1,),
``contact_steps = [first, last]``, the global steps with an active contact pair (-1 before),
and the state of maximum normal contact force: ``peak = [t, fx, fy]`` (fy = -inf before) and
the positions then, ``peak_pos`` (n, 2).  The peak is checked at every step whose final
forces are known (every step of a scheme that ends in a kick, the record steps of others), so
it needs no record clock."""


def new_log(n_records, n_particles):
    return Log(np.zeros(n_records, dtype=RECORD), np.zeros(1, dtype=np.int64),
               -np.ones(2, dtype=np.int64), np.array([0.0, 0.0, -np.inf]),
               np.zeros((n_particles, 2)))

# status codes of advance()
RUNNING, NONFINITE, ENERGY_DRIFT, SEPARATED, SLID_OFF, PUNCHED_THROUGH = 0, 1, 2, 3, 4, 5


@kernel
def step(state, bodies, bonds, contact, nlist, tally, scheme, dt, valid, energy_at_end):
    """One step of ``scheme``.  ``valid``: the forces in ``state.frc`` belong to the current
    positions (first-same-as-last reuse).  With ``energy_at_end``, a force evaluation at the
    step's last kick also computes the energies.  Returns ``(valid, fresh)``: whether the
    final forces belong to the final positions, and whether they carry the energies."""
    n = 2 * bodies.n_mobile
    lo = 2 * bodies.nd if bodies.rigid else 0      # a rigid disk moves as one body
    x = state.pos.reshape(-1)[:n]
    v = state.vel.reshape(-1)[:n]
    f = state.frc.reshape(-1)[:n]
    w = bodies.inv_mass_dof
    nstage = scheme.kick.shape[0]
    fresh = False
    for k in range(nstage + 1):
        a = scheme.drift[k] * dt
        if a != 0.0:
            for q in range(lo, n):
                x[q] += a * v[q]
            if bodies.rigid:
                rigid_drift(state, bodies, a)
            valid = False
        if k < nstage and scheme.kick[k] != 0.0:
            if not valid:
                fresh = energy_at_end and k == nstage - 1
                compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, fresh)
                valid = True
            b = scheme.kick[k] * dt
            for q in range(lo, n):
                v[q] += b * w[q] * f[q]
            if bodies.rigid:
                rigid_kick(state, bodies, b)
    return valid, fresh


@kernel
def rigid_place(state, bodies):
    """Set the disk particles' positions and velocities from the rigid body's ``rb``."""
    rb = state.rb
    c = np.cos(rb[2])
    s = np.sin(rb[2])
    for i in range(bodies.nd):
        rx = c * bodies.body[i, 0] - s * bodies.body[i, 1]
        ry = s * bodies.body[i, 0] + c * bodies.body[i, 1]
        state.pos[i, 0] = rb[0] + rx
        state.pos[i, 1] = rb[1] + ry
        state.vel[i, 0] = rb[3] - rb[5] * ry
        state.vel[i, 1] = rb[4] + rb[5] * rx


@kernel
def rigid_drift(state, bodies, a):
    """``(X, Y, theta) += a (V_x, V_y, omega)``: the free flow of a 2D rigid body."""
    rb = state.rb
    rb[0] += a * rb[3]
    rb[1] += a * rb[4]
    rb[2] += a * rb[5]
    rigid_place(state, bodies)


@kernel
def rigid_kick(state, bodies, b):
    """``(P, L) += b (F, tau)``: the total force and torque (about the centre of mass) of the
    forces on the disk particles."""
    rb = state.rb
    fx = 0.0
    fy = 0.0
    tau = 0.0
    for i in range(bodies.nd):
        fi = state.frc[i, 0]
        fj = state.frc[i, 1]
        fx += fi
        fy += fj
        tau += (state.pos[i, 0] - rb[0]) * fj - (state.pos[i, 1] - rb[1]) * fi
    rb[3] += b * fx / bodies.inertia[0]
    rb[4] += b * fy / bodies.inertia[0]
    rb[5] += b * tau / bodies.inertia[1]
    for i in range(bodies.nd):
        state.vel[i, 0] = rb[3] - rb[5] * (state.pos[i, 1] - rb[1])
        state.vel[i, 1] = rb[4] + rb[5] * (state.pos[i, 0] - rb[0])


@kernel
def record(t, state, bodies, bonds, contact, nlist, tally, log, fresh):
    """Append one record at time ``t``; a force evaluation with energies first unless
    ``fresh``.  Returns the row."""
    if not fresh:
        compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, True)
    row = log.rec[log.count[0]]
    measure(t, state.pos, state.vel, bodies.mass, bodies.nd, contact.surf_w, nlist.pairs,
            nlist.count[0], contact.law.rc, tally, row)
    log.count[0] += 1
    return row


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
def advance(state, bodies, bonds, contact, nlist, tally, scheme, clock, log, rule):
    """Advance ``clock.nsteps`` steps from global step ``clock.step0``, recording every
    ``clock.record_every`` global steps.

    ``state.frc`` and ``tally`` must hold the forces of the current positions on entry; they
    hold those of the final positions on return.  Returns ``(status, steps_done)``.
    """
    nstage = scheme.kick.shape[0]
    # a scheme ending in a kick evaluates its last force at the step's final positions: on a
    # record step that evaluation also computes the energies, instead of an extra one
    kick_last = scheme.drift[nstage] == 0.0 and scheme.kick[nstage - 1] != 0.0
    valid = True
    for s in range(clock.nsteps):
        n = clock.step0 + s + 1
        recording = n % clock.record_every == 0
        valid, fresh = step(state, bodies, bonds, contact, nlist, tally, scheme, clock.dt,
                            valid, recording and kick_last)
        if tally[0]["pairs"] > 0:
            if log.contact_steps[0] < 0:
                log.contact_steps[0] = n
            log.contact_steps[1] = n
        if recording:
            row = record(n * clock.dt, state, bodies, bonds, contact, nlist, tally, log,
                         valid and fresh)
            valid = True
        if valid and tally[0]["fy"] > log.peak[2]:
            log.peak[0] = n * clock.dt
            log.peak[1] = tally[0]["fx"]
            log.peak[2] = tally[0]["fy"]
            log.peak_pos[:, :] = state.pos
        if recording:
            status = stop_status(row, state, contact, tally, log, rule)
            if status != RUNNING:
                return status, s + 1
    if not valid:
        compute_forces(state.pos, state.frc, bonds, contact, nlist, tally, True)
    return RUNNING, clock.nsteps
