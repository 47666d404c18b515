"""The rigid disk (``Disk(model="rigid")``): one body driven by the contact alone."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from latticeimpact import Numerics, build_system, integrate, preset, run_impact
from latticeimpact.impl_numba import C
from latticeimpact.model.scene import Material, speed_for
from latticeimpact.model.numerics import RIGID_RECORD_DT, dt_limit
from latticeimpact.model.scene import LITERAL_SPEED

from .tolerances import (MOMENTUM_ATOL, RIGID_APPROACH_FACTOR, RIGID_DISTANCE_ATOL,
                         RIGID_ENERGY_ERROR)


def _rigid(seed=0, **changes):
    return preset("tiny", seed=seed, **{"speed": LITERAL_SPEED, **changes}).replaced(
        disk_model="rigid")


def _momenta(system, pos, vel):
    m = system.mass[system.mobile, None]
    x, v = pos[system.mobile], vel[system.mobile]
    return (m * v).sum(axis=0), float((m[:, 0] * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])).sum())


def _free_wall(scene):
    """``scene`` with nothing fixed: total momentum and angular momentum are conserved."""
    return dataclasses.replace(scene, wall=dataclasses.replace(scene.wall, fixed=()))


def test_a_rigid_disk_has_no_springs_and_keeps_its_surface():
    elastic, rigid = build_system(preset("tiny", speed=LITERAL_SPEED)), build_system(_rigid())
    assert rigid.nbd == 0 and len(rigid.bi) == len(elastic.bi) - elastic.nbd
    np.testing.assert_array_equal(rigid.surf_d, elastic.surf_d)
    np.testing.assert_array_equal(rigid.pos0, elastic.pos0)
    assert rigid.omega_springs < 0.2 * elastic.omega_springs     # the wall's springs only


def test_distances_within_the_rigid_disk_never_change_through_an_impact():
    scene = _rigid(angle_deg=60.0, speed=speed_for("tiny", 0.1))
    r = run_impact(scene, frame_dt=5.0)
    assert r.separated and r.spin_after != 0.0
    nd = r.n_disk
    d0 = np.linalg.norm(r.frames[0][1][:nd, None] - r.frames[0][1][None, :nd], axis=-1)
    for _, pos, _ in r.frames[1:]:
        d = np.linalg.norm(pos[:nd, None] - pos[None, :nd], axis=-1)
        assert np.abs(d - d0).max() < RIGID_DISTANCE_ATOL
    assert abs(r.energy_budget["e_disk_internal"]) < 1e-12


@given(seed=st.integers(0, 1000), angle=st.floats(0.0, 80.0))
def test_energy_and_momentum_are_conserved_through_a_contact(seed, angle):
    """A wall with nothing fixed: the contact is the only force on the disk and an internal one
    of the whole system, so P and L are conserved to round-off, and E to the scheme's error."""
    scene = _free_wall(_rigid(seed, angle_deg=angle, speed=speed_for("tiny", 0.1)))
    system = build_system(scene)
    num = Numerics(dt=0.3 * dt_limit(system, "verlet"))
    traj = integrate(system, num, int(60.0 / num.dt), stop_on_separation=False)
    assert traj.contact_steps[0] >= 0
    p0, l0 = _momenta(system, system.pos0, system.vel0)
    p1, l1 = _momenta(system, traj.pos, traj.vel)
    assert np.abs(p1 - p0).max() < MOMENTUM_ATOL
    assert abs(l1 - l0) < MOMENTUM_ATOL * 100          # |x| ~ 10 R: a larger lever arm
    e = traj.records[:, C["e_total"]]
    assert np.abs(e - e[0]).max() / system.kinetic_energy0 < RIGID_ENERGY_ERROR


def test_a_spinning_rigid_disk_in_free_flight_keeps_its_energy_and_momenta():
    system = build_system(_rigid(), with_wall=False)
    vel = np.array(system.vel0)
    r = system.pos0[: system.nd] - system.disk_centre_of_mass
    vel[: system.nd] += 0.05 * np.column_stack([-r[:, 1], r[:, 0]])
    traj = integrate(system, Numerics(dt=0.5), 400, stop_on_separation=False, vel=vel)
    p0, l0 = _momenta(system, system.pos0, vel)
    p1, l1 = _momenta(system, traj.pos, traj.vel)
    assert np.abs(p1 - p0).max() < MOMENTUM_ATOL and abs(l1 - l0) < MOMENTUM_ATOL
    e = traj.records[:, C["e_total"]]
    assert np.abs(e - e[0]).max() < 1e-14
    assert traj.records[-1, C["omega"]] == pytest.approx(0.05, rel=1e-12)


@given(seed=st.integers(0, 1000), name=st.sampled_from(["verlet", "pefrl"]))
def test_the_rigid_disk_is_time_reversible_through_a_contact(seed, name):
    scene = _rigid(seed, angle_deg=45.0, speed=speed_for("tiny", 0.1))
    system = build_system(scene)
    num = Numerics(integrator=name, dt=0.5 * dt_limit(system, name))
    steps = int(40.0 / num.dt)
    fwd = integrate(system, num, steps, stop_on_separation=False)
    assert fwd.contact_steps[0] >= 0
    back = integrate(system, num, steps, stop_on_separation=False, pos=fwd.pos, vel=-fwd.vel)
    assert np.abs(back.pos - system.pos0).max() < 1e-9
    assert np.abs(-back.vel - system.vel0).max() < 1e-9


@pytest.mark.parametrize("psi1", [0.0, 5.0])
def test_stiffer_elastic_disks_approach_the_rigid_disk(psi1):
    """k_disk/k_wall = 100, 300, 1000 with the contact law held fixed (the preset's, in the
    wall's terms): e and mu approach the rigid disk's, roughly as 1/k_disk (measured on the
    tiny preset at its calibrated speed: the e difference falls 8e-4, 2.6e-4, 8e-5)."""
    base = preset("tiny", seed=3, speed=speed_for("tiny", regime="calibrated"),
                  angle_deg=math.degrees(math.atan(psi1)))
    rigid = base.replaced(disk_model="rigid")
    ref = run_impact(rigid, Numerics(dt=0.1 * dt_limit(build_system(rigid), "verlet")))
    diffs = []
    for factor in (1, 3, 10):
        m = base.disk.material
        stiff = dataclasses.replace(base, disk=dataclasses.replace(
            base.disk, material=Material(m.ka * factor, m.kb * factor, m.mass)))
        assert stiff.contact == base.contact
        r = run_impact(stiff)
        diffs.append((abs(r.cor - ref.cor), abs(r.mu - ref.mu)))
    de, dmu = np.array(diffs).T
    assert de[0] > de[1] > de[2] and de[0] > RIGID_APPROACH_FACTOR * de[2]
    assert dmu[0] > dmu[2] and dmu[0] > RIGID_APPROACH_FACTOR * dmu[2]


def test_bad_disk_model_is_refused_with_the_choices():
    with pytest.raises(ValueError, match="elastic, rigid"):
        preset("tiny", speed=LITERAL_SPEED).replaced(disk_model="soft")


# ------------------------------------------------------------- the rigid disk's planned step
def test_the_rigid_step_is_planned_for_the_springs_and_meets_the_cor_criterion():
    """At the calibrated speed the contact raises the frequency by nothing the plan does not
    allow (no second run), and the default step keeps the COR within the integrators' 1e-4
    of PEFRL at 0.03 of the contact's energy-bound limit (measured: 1.3e-5 at Psi1 = 0)."""
    from latticeimpact.impl_numba import SCHEMES
    from latticeimpact.model.system import RIGID_ALLOWANCE
    scene = preset("kuninaka2004", speed=speed_for("kuninaka2004", regime="calibrated"),
                   disk_model="rigid")
    system = build_system(scene)
    assert system.omega_max == pytest.approx(RIGID_ALLOWANCE * system.omega_springs)
    assert system.omega_max < system.omega_bound
    r = run_impact(scene)
    assert r.separated and not r.rerun_at_bound and r.omega_contact <= r.omega_max
    ref = run_impact(scene, Numerics(integrator="pefrl", dt=0.03 * SCHEMES["pefrl"]
                                     .stability_limit / system.omega_bound))
    assert abs(r.cor - ref.cor) < 1e-4 and r.energy_error < 1e-3


def test_a_contact_stiffer_than_planned_reruns_at_the_bound():
    """At the literal sonic speed the contact's stiffness passes the plan: the default run
    is made again at the bound's step, and is then the run at that step given explicitly."""
    from latticeimpact.runs.simulate import bound_dt
    scene = preset("kuninaka2004", speed=0.1, disk_model="rigid")
    system = build_system(scene)
    r = run_impact(scene)
    assert r.rerun_at_bound and r.omega_max == system.omega_bound
    again = run_impact(scene, Numerics(dt=bound_dt(system, Numerics())))
    assert (r.cor, r.steps, r.dt) == (again.cor, again.steps, again.dt)
    assert not again.rerun_at_bound


def test_a_given_step_the_contact_made_unstable_is_refused_with_one_line():
    scene = preset("kuninaka2004", speed=0.1, disk_model="rigid")
    system = build_system(scene)
    with pytest.raises(ValueError, match="the contact got stiffer than dt") as e:
        run_impact(scene, Numerics(dt=0.95 * dt_limit(system, "verlet")))
    assert "\n" not in str(e.value)


def test_a_given_unstable_step_allowed_to_be_unstable_raises_the_divergence():
    """``allow_unstable`` lets a rigid run past the limit start; when it diverges, the
    divergence is what the caller gets (not a failure to observe a run that has none)."""
    from latticeimpact.runs.simulate import DivergenceError
    scene = preset("kuninaka2004", disk_model="rigid",
                   speed=speed_for("kuninaka2004", regime="calibrated"))
    system = build_system(scene)
    with pytest.raises(DivergenceError):
        run_impact(scene, Numerics(dt=3.0 * dt_limit(system, "verlet"), allow_unstable=True))


@given(push=st.floats(1e-6, 1e3))
def test_the_weyl_shortcut_bounds_the_lanczos_frequency(push):
    """``contact_omega`` returns Weyl's bound only where it is within the plan, and that bound
    is never below the one-pair Hessian's frequency it stands for."""
    from latticeimpact.model.system import hessian_omega
    system = build_system(preset("tiny", disk_model="rigid", speed=LITERAL_SPEED))
    law = system.contact_set().law
    exact = hessian_omega(system, (push + law.f_cut) / law.lam)
    assert system.contact_omega(push) >= exact * (1 - 1e-6)


def test_the_rigid_disk_keeps_a_record_about_every_four_r_over_c_by_default():
    """The default record clock thinned to about RIGID_RECORD_DT for a rigid disk and a
    scheme that ends in a kick; kept whole for the elastic disk, for PEFRL, and for a given
    record_dt."""
    scene = preset("kuninaka2004", speed=speed_for("kuninaka2004", regime="calibrated"),
                   disk_model="rigid")                     # its dt: 0.63 R/c
    rigid, elastic = build_system(scene), build_system(preset("tiny", speed=LITERAL_SPEED))
    num = Numerics().resolved(rigid)
    keep = num.thinning(True)
    assert keep == max(1, round(RIGID_RECORD_DT / (num.record_every * num.dt))) > 1
    assert Numerics().resolved(elastic).thinning(False) == 1
    assert Numerics(integrator="pefrl").resolved(rigid).thinning(True) == 1
    assert Numerics(record_dt=0.5).resolved(rigid).thinning(True) == 1
    t = run_impact(scene, num).history["t"]
    assert np.allclose(np.diff(t[:-1]), keep * num.record_every * num.dt)
    assert Numerics(dt=2.5 * RIGID_RECORD_DT).thinning(True) == 1    # a tick past it: keep all


def test_a_capped_rigid_run_with_thinned_records_records_its_last_step():
    """Stopped by its time cap, a thinned run's last record (its energy budget) is its last
    step's, as with every record kept."""
    scene = preset("kuninaka2004", speed=speed_for("kuninaka2004", regime="calibrated"),
                   disk_model="rigid", angle_deg=math.degrees(math.atan(2.0)))
    a, b = (run_impact(scene, Numerics(t_max=59.8, record_dt=r)) for r in (None, 0.5))
    assert not a.separated and a.steps == b.steps
    assert a.history["t"][-1] == pytest.approx(a.steps * a.dt) == b.history["t"][-1]
    assert a.energy_budget == b.energy_budget


def test_a_record_clock_longer_than_any_run_runs_to_its_cap():
    """record_dt past the run (its ticks past int64): the run has only its first record and
    is never tested, so it ends at its cap, unseparated (no crash)."""
    r = run_impact(_rigid(), Numerics(record_dt=1e308, t_max=50.0))
    assert not r.separated and r.cor is None


@given(seed=st.integers(0, 3), angle=st.floats(0.0, 85.0), speed=st.floats(1e-3, 0.3))
def test_the_kept_springs_frequency_is_a_fresh_estimate_bit_for_bit(seed, angle, speed):
    """A rigid disk's springs frequency, kept per lattice (``springs_omega``), is the same bits
    as estimating it again for this impact, whatever the angle and speed; a lattice of
    another seed gets its own."""
    from latticeimpact.model.system import hessian_omega, springs_omega
    scene = preset("tiny", disk_model="rigid", seed=seed, angle_deg=angle, speed=speed)
    system = build_system(scene)
    assert system.omega_springs == springs_omega(system) == hessian_omega(system, 0.0)
    other = build_system(scene.replaced(seed=seed + 10))
    assert other.omega_springs == hessian_omega(other, 0.0) != system.omega_springs
