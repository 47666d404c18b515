"""One impact: observables, ending, bad input, and what a scene computes."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from latticeimpact import (DivergenceError, Numerics, build_system, preset, run_impact)
from latticeimpact.model.scene import (LITERAL_SPEED, Contact, Disk, Impact, Material, Seeds,
                                       Wall)
from latticeimpact.model.system import disk_centre
from latticeimpact.runs.simulate import SMOOTH_DEGREE, surface_tilt_parts

from .tolerances import TINY_ENERGY_ERROR

FAST = Numerics(dt=2e-3)


@pytest.fixture(scope="module")
def normal(tiny):
    return run_impact(tiny, FAST)


@pytest.fixture(scope="module")
def oblique(tiny):
    return run_impact(tiny.replaced(angle_deg=60.0), FAST)


def test_normal_impact_separates_with_a_physical_cor(normal):
    assert normal.separated
    assert 0.0 < normal.cor < 1.0
    assert normal.energy_error < TINY_ENERGY_ERROR
    assert normal.J_n > 0                         # the wall pushes the disk up
    assert normal.mu < 0.1                        # no tangential drive: little tangential impulse
    assert normal.contact_duration > 0
    assert normal.x_a < 0 < normal.x_c            # contact straddles the disk's centre


def test_observables_are_consistent_with_the_histories(normal, tiny):
    h = normal.history
    m = build_system(tiny).disk_mass
    assert normal.J_n == pytest.approx(m * (h["vy"][-1] - h["vy"][0]), rel=1e-12)
    assert normal.cor == pytest.approx(-h["vy"][-1] / h["vy"][0], rel=1e-12)
    # the maximum is found at every step, whatever the record clock: it is the maximum of
    # the histories recorded at every step
    assert h["fy"].max() <= normal.normal_force_max
    every = run_impact(tiny, dataclasses.replace(FAST, record_dt=FAST.dt))
    assert every.normal_force_max == every.history["fy"].max() == normal.normal_force_max
    assert (every.x_a, every.x_c, every.tan_alpha_chord) == (normal.x_a, normal.x_c,
                                                             normal.tan_alpha_chord)
    # the impulse is the time integral of the contact force on the disk
    assert np.trapezoid(h["fy"], h["t"]) == pytest.approx(normal.J_n, rel=2e-2)
    # energy budget: the parts add up to the total, which stays E0
    b = normal.energy_budget
    parts = b["e_trans"] + b["e_rot"] + b["e_disk_internal"] + b["e_wall"] + b["e_contact"]
    assert parts == pytest.approx(b["e_total"], rel=1e-12)
    assert b["e_total"] == pytest.approx(1.0, abs=TINY_ENERGY_ERROR)
    assert b["e_contact"] == 0.0                  # separated: no pair inside rc
    assert b["e_normal"] + b["e_tangential"] == pytest.approx(b["e_trans"], rel=1e-12)
    assert b["e_normal"] == pytest.approx(normal.cor ** 2, rel=1e-9)   # KE0 is all normal


def test_the_tilt_parts_add_up_to_the_tilt(oblique):
    parts = oblique.tan_alpha_smooth + oblique.tan_alpha_corrugation
    assert parts == pytest.approx(oblique.tan_alpha_lattice, rel=1e-9, abs=1e-15)
    assert oblique.tan_alpha_smooth != 0.0 and oblique.tan_alpha_corrugation != 0.0


def test_oblique_impact_has_friction_and_spin(oblique):
    assert oblique.separated
    assert oblique.J_t < 0                        # friction opposes the +x sliding
    assert oblique.mu > 0.05                      # (it can exceed tan(gamma): the soft wall throws
    #                                             the disk back out of its crater)
    assert oblique.u_t_before == pytest.approx(0.1 * math.sin(math.radians(60)), rel=1e-9)
    assert oblique.spin_after != 0.0


def test_dimensionless_groups_follow_the_preset(normal):
    assert normal.k_wall_over_k_disk == pytest.approx(1e-2)
    assert normal.v0_over_c_disk == pytest.approx(0.1, rel=0.03)   # l_d of seed 0 vs l_ref
    assert normal.v0_over_c_wall == pytest.approx(normal.v0_over_c_disk * 10, rel=0.1)
    assert (normal.n_disk, normal.n_wall) == (40, 200)


def test_time_cap_reports_no_cor(tiny):
    r = run_impact(tiny, Numerics(dt=2e-3, t_max=20.0))
    assert not r.separated and r.cor is None and r.mu is None and r.J_n is None
    assert r.steps == 10_000


def test_dt_beyond_the_limit_is_refused_and_divergence_is_caught(tiny):
    with pytest.raises(ValueError, match=r"dt = .* exceeds the stability limit"):
        run_impact(tiny, Numerics(dt=0.5))
    with pytest.raises(DivergenceError, match=r"step \d+ .*likely cause"):
        run_impact(tiny, Numerics(dt=0.5, allow_unstable=True))


def test_model_only_what_the_scene_needs(tiny):
    s = build_system(tiny)
    wall = s.wall
    fixed = s.wall_index[wall.on("left", "right", "bottom")]
    assert not np.isin(fixed, s.mobile).any()
    assert len(s.mobile) == s.n - len(fixed)
    np.testing.assert_array_equal(s.mobile, np.arange(s.n_mobile))     # contiguous, fixed last
    assert fixed.min() == s.n_mobile
    assert not (np.isin(s.bi, fixed) & np.isin(s.bj, fixed)).any()    # fixed-fixed dropped
    np.testing.assert_array_equal(s.surf_w, s.wall_index[wall.on("top")])  # contact: top only
    np.testing.assert_allclose(s.pos0[s.wall_index], wall.points)
    np.testing.assert_array_equal(s.surf_d, s.disk.surface)


def test_temperature_leaves_the_centre_of_mass_motion_alone(tiny):
    hot = build_system(tiny.replaced(temperature=1e-4))
    m = hot.mass[: hot.nd, None]
    v = hot.vel0[: hot.nd]
    np.testing.assert_allclose((m * v).sum(0) / m.sum(), tiny.impact.velocity, atol=1e-15)
    r = hot.pos0[: hot.nd] - (m * hot.pos0[: hot.nd]).sum(0) / m.sum()
    assert abs((m[:, 0] * (r[:, 0] * v[:, 1] - r[:, 1] * v[:, 0])).sum()) < 1e-14
    assert np.abs(v - tiny.impact.velocity).max() > 0


def test_initial_position_aims_at_contact_x(tiny):
    s = tiny.replaced(angle_deg=45.0, contact_x=0.5)
    system = build_system(s)
    pos, nd = system.pos0, system.nd
    centre = disk_centre(s)
    np.testing.assert_allclose(np.hypot(*(pos[system.surf_d] - centre).T), 1.0, rtol=1e-12)
    # following v for the free-flight time brings the disk's bottom to (contact_x, H)
    t = s.impact.gap / (s.impact.speed * math.cos(math.radians(45)))
    assert centre[0] + s.impact.velocity[0] * t == pytest.approx(0.5, abs=1e-12)
    assert centre[1] - 1.0 - s.wall.height == pytest.approx(s.impact.gap, rel=1e-12)
    assert pos[:nd, 1].min() - s.wall.height >= s.impact.gap


BAD = [
    (dict(angle_deg=90.0), "angle"), (dict(angle_deg=-1.0), "angle"),
    (dict(angle_deg=float("nan")), "angle"), (dict(speed=0.0), "speed"),
    (dict(speed=-0.1), "speed"), (dict(speed=float("inf")), "speed"),
    (dict(gap=0.0), "gap"), (dict(gap=0.01), "gap"), (dict(temperature=-1.0), "temperature"),
    (dict(seed=-1), "seed"), (dict(A=0.0), "A"), (dict(lam=-1.0), "lambda"),
    (dict(bogus=1.0), "bogus"),
]


@pytest.mark.parametrize("change,name", BAD)
def test_bad_scene_input_names_the_parameter(tiny, change, name):
    with pytest.raises(ValueError, match=name):
        tiny.replaced(**change)


@pytest.mark.parametrize("make,name", [
    (lambda: Material(ka=0.0), "ka"), (lambda: Material(ka=1.0, mass=-1.0), "mass"),
    (lambda: Material(ka=1.0, kb=-1.0), "kb"),
    (lambda: Disk(n=0, material=Material(1.0)), "n_disk"),
    (lambda: Disk(n=40, material=Material(1.0), radius=0.0), "radius"),
    (lambda: Wall(n=-5, material=Material(1.0)), "n_wall"),
    (lambda: Wall(n=200, material=Material(1.0), fixed=("top",)), "fixed"),
    (lambda: Contact(A=1.0, lam=1.0, rc=float("nan")), "rc"),
    (lambda: Impact(speed=float("nan")), "speed"),
    (lambda: Numerics(dt=0.0), "dt"), (lambda: Numerics(integrator="euler"), "integrator"),
    (lambda: preset("nope"), "preset"),
])
def test_bad_parts_name_the_parameter(make, name):
    with pytest.raises(ValueError, match=name):
        make()


def test_scene_is_immutable_and_hashable(tiny):
    with pytest.raises(dataclasses.FrozenInstanceError):
        tiny.impact.speed = 1.0
    assert hash(tiny) == hash(preset("tiny", speed=LITERAL_SPEED))
    assert tiny.replaced(seed=3).seeds == Seeds.from_int(3)
    assert tiny.replaced(seed=3) != tiny


def test_wall_ratio_sets_the_stiffness_ratio_and_is_checked():
    s = preset("tiny", speed=LITERAL_SPEED, wall_ratio=0.1)
    assert s.wall.material.ka / s.disk.material.ka == pytest.approx(0.1)
    assert s.wall.material.kb / s.wall.material.ka == pytest.approx(1e-3)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError, match="wall_ratio"):
            preset("tiny", speed=LITERAL_SPEED, wall_ratio=bad)


def test_beyond_the_wall_needs_the_whole_disk_past_an_end_by_rc():
    from latticeimpact.impl_numba import beyond_the_wall
    pos = np.array([[4.2, 1.0], [5.0, 1.0],             # disk surface
                    [-4.0, 0.0], [0.0, 0.0], [4.0, 0.0]])   # wall contact surface
    disk, wall = np.array([0, 1]), np.array([2, 3, 4])
    assert beyond_the_wall(pos, disk, wall, 0.15)
    assert not beyond_the_wall(pos, disk, wall, 0.25)          # within rc of the end
    pos[0, 0] = 3.9                                             # one particle still over it
    assert not beyond_the_wall(pos, disk, wall, 0.15)
    pos[:2, 0] = [-4.5, -4.3]                                   # the other end
    assert beyond_the_wall(pos, disk, wall, 0.15)


def test_a_disk_that_slides_off_the_wall_stops_there_without_a_cor():
    """kuninaka2004, seed 0, Psi1 = 7 at the paper's speed: the disk slides off the 8R wall."""
    r = run_impact(preset("kuninaka2004", seed=0, speed=LITERAL_SPEED,
                          angle_deg=math.degrees(math.atan(7.0))))
    assert r.slid_off and not r.separated
    assert r.cor is None and r.mu is None
    assert r.contact_x_max > 4.0 - 0.5
    t_cap = preset("kuninaka2004").impact.gap / LITERAL_SPEED + Numerics().contact_time_cap
    assert r.steps * r.dt < 0.5 * t_cap                        # stopped, not capped


@settings(max_examples=60, deadline=None)
@given(st.integers(2 * SMOOTH_DEGREE + 2, 40), st.floats(-0.05, 0.05), st.floats(-0.3, 0.3),
       st.lists(st.floats(-1e-2, 1e-2), min_size=5, max_size=5), st.integers(0, 2**31 - 1))
def test_the_tilt_split_is_exact_and_smooth_fields_have_no_corrugation(n, tilt, centre, coef,
                                                                       seed):
    """The split adds up to the whole least-squares tilt; a displacement of the fit's degree
    on a flat row has no corrugation; an undeformed rough row is all corrugation."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1.0, 1.0, n))
    touched = np.abs(x - centre) <= 0.3
    if touched.sum() < 2:
        touched[np.argsort(np.abs(x - centre))[:2]] = True
    u = np.polynomial.polynomial.polyval(x, coef) + tilt * x
    flat = np.zeros(n)
    smooth, corrugation = surface_tilt_parts(x, flat + u, flat, touched)
    dx = x[touched] - x[touched].mean()
    whole = (dx * u[touched]).sum() / (dx * dx).sum()
    assert smooth + corrugation == pytest.approx(whole, rel=1e-9, abs=1e-13)
    assert abs(corrugation) <= 1e-9 * (1.0 + abs(whole))
    rough = rng.normal(0.0, 1e-3, n)
    smooth, corrugation = surface_tilt_parts(x, rough, rough, touched)
    assert smooth == 0.0
    rough_slope = (dx * rough[touched]).sum() / (dx * dx).sum()
    assert corrugation == pytest.approx(rough_slope, rel=1e-9, abs=1e-15)


def test_the_tilt_split_needs_a_contact_and_a_surface():
    x = np.linspace(-1.0, 1.0, 20)
    one = np.zeros(20, dtype=bool)
    one[10] = True
    assert all(math.isnan(v) for v in surface_tilt_parts(x, x * 0, x * 0, one))
    few = np.linspace(-1.0, 1.0, 2 * SMOOTH_DEGREE + 1)
    assert all(math.isnan(v) for v in surface_tilt_parts(few, few * 0, few * 0, few > -2))
