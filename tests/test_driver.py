"""The driver's fused passes change no bit.

:func:`latticeimpact.impl_numba.driver.step` applies a kick in one pass with the drift after
it, defers a step's last kick to the next step's first pass between records, and places a
rigid disk's inner particles only where a record needs them.  Each is the same floating-point
operations in the same order as the textbook loop below (one pass per kick and per drift,
every particle placed at every drift), so the states must be equal bit for bit, at every
record and at the end, for every scheme and both disk models.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from latticeimpact import impl_numba as D
from latticeimpact.impl_numba import SCHEMES, compute_forces, new_tally
from latticeimpact.model.numerics import Numerics
from latticeimpact.model.scene import preset
from latticeimpact.model.system import build_system


def textbook_steps(system, numerics, pos, vel, nsteps):
    """``nsteps`` of the scheme as separate passes: ``x += a dt v`` for every drift, a force
    evaluation whenever the positions moved, ``v += b dt w f`` for every kick; a rigid disk
    drifts and is kicked as one body, and all its particles are placed at every drift."""
    scheme = SCHEMES[numerics.integrator]
    bodies, dt = system.bodies, numerics.dt
    state = D.State(pos.copy(), vel.copy(), np.zeros_like(pos), system.rigid_state(pos, vel))
    if system.rigid:
        D.rigid_place(state, bodies)
    tally, nlist = new_tally(), system.neighbour_list()
    contact = system.contact_set(numerics.skin)
    compute_forces(state.pos, state.frc, system.bonds, contact, nlist, tally)
    lo, n = (2 * system.nd if system.rigid else 0), 2 * system.n_mobile
    x, v, f = (a.reshape(-1) for a in (state.pos, state.vel, state.frc))
    w = bodies.inv_mass_dof
    valid = True
    for _ in range(nsteps):
        for k, a in enumerate(scheme.drift):
            if a != 0.0:
                x[lo:n] += (a * dt) * v[lo:n]
                if system.rigid:
                    rb = state.rb
                    rb[:3] += (a * dt) * rb[3:]
                    D.rigid_place(state, bodies)
                valid = False
            if k < len(scheme.kick) and scheme.kick[k] != 0.0:
                if not valid:
                    compute_forces(state.pos, state.frc, system.bonds, contact, nlist, tally,
                                   False)
                    valid = True
                b = scheme.kick[k] * dt
                v[lo:n] += b * w[lo:n] * f[lo:n]
                if system.rigid:
                    rigid_kick(state, bodies, b)
    if system.rigid:
        D.rigid_place(state, bodies)
    return state


def rigid_kick(state, bodies, b):
    """The rigid disk's kick as the driver sums it (over the particles a force acts on)."""
    rb, fx, fy, tau = state.rb, 0.0, 0.0, 0.0
    for i in bodies.loaded:
        fi, fj = state.frc[i]
        fx += fi
        fy += fj
        tau += (state.pos[i, 0] - rb[0]) * fj - (state.pos[i, 1] - rb[1]) * fi
    rb[3] += b * fx / bodies.inertia[0]
    rb[4] += b * fy / bodies.inertia[0]
    rb[5] += b * tau / bodies.inertia[1]


def driver_steps(system, numerics, pos, vel, nsteps, record_every, keep_every=1):
    state = D.State(pos.copy(), vel.copy(), np.zeros_like(pos), system.rigid_state(pos, vel))
    if system.rigid:
        D.rigid_place(state, system.bodies)
    tally, nlist = new_tally(), system.neighbour_list()
    contact = system.contact_set(numerics.skin)
    compute_forces(state.pos, state.frc, system.bonds, contact, nlist, tally)
    log = D.new_log(nsteps // record_every + 2, system.n, system.nd + len(system.surf_w))
    rule = D.StopRule(0.0, 1.0, 1e300, False, -np.inf)
    status, done = D.advance(state, system.bodies, system.bonds, contact, nlist, tally,
                             D.Coefficients(*SCHEMES[numerics.integrator].arrays),
                             D.Clock(numerics.dt, 0, nsteps, record_every, keep_every), log,
                             rule)
    assert (status, done) == (D.RUNNING, nsteps)
    return state


def _heavier_disk(scene, ratio=2.0):
    """``scene`` with the disk's particles ``ratio`` times heavier than the wall's: the
    kicks' inverse masses differ, so the driver loads them (``Bodies.inv_mass_common`` 0)."""
    material = dataclasses.replace(scene.disk.material,
                                   mass=ratio * scene.disk.material.mass)
    return dataclasses.replace(scene, disk=dataclasses.replace(scene.disk, material=material))


@pytest.mark.parametrize("disk", ["elastic", "rigid", "elastic-heavier"])
@pytest.mark.parametrize("integrator", sorted(SCHEMES))
@settings(max_examples=3, deadline=None)
@given(nsteps=st.integers(1, 40), record_every=st.integers(1, 9), keep_every=st.integers(1, 3))
def test_the_driver_gives_the_textbook_loops_bits(disk, integrator, nsteps, record_every,
                                                  keep_every):
    """Through a contact (the disk starts inside the contact range), at any record clock,
    keeping every record or thinning them; with one mass for every particle (the kicks'
    shared inverse mass) and with a heavier disk (the inverse mass of each)."""
    scene = preset("tiny", disk_model=disk.split("-")[0], speed=0.05)
    system = build_system(_heavier_disk(scene) if disk.endswith("heavier") else scene)
    assert (system.bodies.inv_mass_common == 0.0) == disk.endswith("heavier")
    sch = SCHEMES[integrator]        # a step the pressed start is stable at, for both disks
    numerics = Numerics(integrator=integrator, dt=0.5 * sch.stability_limit
                        / system.omega_bound).resolved(system)
    pos, vel = system.pos0.copy(), system.vel0.copy()
    pos[: system.nd, 1] -= system.scene.impact.gap - 0.5 * system.scene.contact.rc
    a = textbook_steps(system, numerics, pos, vel, nsteps)
    b = driver_steps(system, numerics, pos, vel, nsteps, record_every, keep_every)
    np.testing.assert_array_equal(b.pos, a.pos)
    np.testing.assert_array_equal(b.vel, a.vel)
    if system.rigid:
        np.testing.assert_array_equal(b.rb, a.rb)


@pytest.mark.parametrize("integrator", ["verlet", "forest-ruth"])
@settings(max_examples=4, deadline=None)
@given(seed=st.integers(0, 4), psi1=st.sampled_from([0.0, 2.0, 5.0, 8.0]))
def test_a_rigid_disks_thinned_records_change_none_of_what_it_measures(integrator, seed, psi1):
    """With its records thinned (the default), a rigid disk's run ends at the same step as
    with every record kept, and e, mu, the spin, the contact duration and the impulses are
    the same bits; its last record is the last step's."""
    import math
    from latticeimpact import run_impact
    from latticeimpact.model.scene import speed_for
    scene = preset("kuninaka2004", seed=seed, disk_model="rigid",      # its dt: 0.63 R/c
                   speed=speed_for("kuninaka2004", regime="calibrated"),
                   angle_deg=math.degrees(math.atan(psi1)))
    num = Numerics(integrator=integrator).resolved(build_system(scene))
    kept = run_impact(scene, Numerics(integrator=integrator, record_dt=0.5))
    thinned = run_impact(scene, Numerics(integrator=integrator))
    assert num.thinning(True) > 1
    assert thinned.separated and kept.separated
    for name in ("cor", "mu", "spin_after", "contact_duration", "steps", "J_n", "J_t",
                 "tan_alpha_lattice", "x_a", "x_c"):
        assert getattr(thinned, name) == getattr(kept, name), name
    assert len(thinned.history["t"]) < len(kept.history["t"])
    assert thinned.history["t"][-1] == kept.history["t"][-1]
