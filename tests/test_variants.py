"""The paper's unstated choices as options: bond-bending springs and the random surface."""

import math

import numpy as np
import pytest
from hypothesis import given, strategies as st

from latticeimpact import Numerics, build_system, evaluate, physics, preset, run_impact
from latticeimpact.runs.bench import pressed_configuration
from latticeimpact.model.lattice import SURFACES, disk_lattice, rect_lattice, roughness
from latticeimpact.impl_numba import formulae, reference_bending, reference_forces
from latticeimpact.runs.statics import angular_ratio_for_nu, body_band

from .strategies import jitters, press_depths, small_seeds
from .test_forces import finite_difference_forces
from .tolerances import FD_RTOL, NEWTON_ATOL, NU_TARGET_ATOL, PIN_RTOL, TINY_ENERGY_ERROR

BENT = dict(angular_ratio=0.3)


@given(seed=small_seeds, depth=press_depths, jitter=jitters,
       surface=st.sampled_from(SURFACES))
def test_bending_force_is_minus_the_gradient_of_the_energy(seed, depth, jitter, surface):
    system = build_system(preset("tiny", seed=seed % 5, surface=surface, **BENT))
    assert len(system.angles) > 0
    pos = pressed_configuration(system, depth=depth, jitter=max(jitter, 0.01), seed=seed)
    frc, _ = evaluate(system, pos)
    fd = finite_difference_forces(system, pos)
    np.testing.assert_allclose(frc, fd, atol=FD_RTOL * np.abs(frc).max())


@given(seed=small_seeds, depth=press_depths)
def test_production_bending_equals_the_reference_and_obeys_newton(seed, depth):
    system = build_system(preset("tiny", **BENT))
    pos = pressed_configuration(system, depth=depth, jitter=0.05, seed=seed)
    frc, e = evaluate(system, pos)
    ref, out = np.zeros_like(pos), np.zeros(5)
    reference_forces(pos, ref, system.bi, system.bj, system.rest, system.ka, system.kb,
                     system.surf_d, system.surf_w, system.contact_set().law, out)
    e_bend = reference_bending(pos, ref, system.angles, system.theta0, system.kt)
    assert e_bend > 0
    np.testing.assert_allclose(frc, ref, atol=PIN_RTOL * np.abs(ref).max())
    assert e["springs_disk"] + e["springs_wall"] == pytest.approx(out[0] + e_bend, rel=1e-11)
    np.testing.assert_allclose(frc.sum(axis=0), 0.0, atol=NEWTON_ATOL)


@given(seed=small_seeds, shift=st.tuples(st.floats(-3, 3), st.floats(-3, 3)),
       theta=st.floats(-np.pi, np.pi))
def test_bending_energy_is_invariant_and_forces_rotate_with_the_body(seed, shift, theta):
    """A free bent disk, strained at random, then moved rigidly: the energy stays, the forces
    turn with it, and they have no net force or torque."""
    system = build_system(preset("tiny", **BENT), with_wall=False)
    pos = pressed_configuration(system, depth=0.0, jitter=0.05, seed=seed)
    frc, e = evaluate(system, pos)
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    moved = pos @ rot.T + np.array(shift)
    frc2, e2 = evaluate(system, moved)
    assert e2["springs_disk"] == pytest.approx(e["springs_disk"], rel=1e-9)
    np.testing.assert_allclose(frc2, frc @ rot.T, atol=1e-9 * np.abs(frc).max())
    r = pos - pos.mean(axis=0)
    assert abs((r[:, 0] * frc[:, 1] - r[:, 1] * frc[:, 0]).sum()) < 1e-9 * np.abs(frc).max()
    np.testing.assert_allclose(frc.sum(axis=0), 0.0, atol=NEWTON_ATOL)


@pytest.mark.parametrize("options", [BENT, dict(surface="random"),
                                     dict(surface="random", **BENT)])
def test_an_impact_with_the_options_conserves_energy(options):
    scene = preset("tiny", seed=2, speed=0.005, angle_deg=45.0, **options)
    r = run_impact(scene, Numerics(integrator="forest-ruth", dt=2e-2))
    assert r.separated and r.cor is not None
    assert r.energy_error < 100 * TINY_ENERGY_ERROR


def test_the_seeds_reading_has_no_bending_springs_and_row_surfaces():
    system = build_system(preset("tiny"))
    assert len(system.angles) == 0 and system.bonds.ak.shape == (0,)
    assert preset("tiny").disk.surface == preset("tiny").wall.surface == "row"


def test_bending_stiffens_shear_and_lowers_the_poisson_ratio():
    """Angles do not change under a dilation, so bending springs stiffen only shear:
    nu2D = (B - G)/(B + G) falls as k_theta grows (small preset, 3 seeds)."""
    nus = [body_band(preset("small", angular_ratio=r), "disk", seeds=3)["nu_mean"]
           for r in (0.0, 0.05, 0.1, 0.2)]
    assert 0.2 < nus[0] < 0.35           # central springs on a Delaunay lattice: nu2D ~ 0.28
    assert all(a > b + 0.03 for a, b in zip(nus, nus[1:]))


def test_the_angular_ratio_for_a_target_nu_gives_that_nu():
    r = angular_ratio_for_nu("small", "wall", 0.075, seeds=4)
    assert 0.05 < r.ratio < 0.2
    nu = body_band(preset("small", angular_ratio=r.ratio), "wall", seeds=4)["nu_mean"]
    assert nu == pytest.approx(0.075, abs=NU_TARGET_ATOL)
    with pytest.raises(ValueError, match="nu"):
        angular_ratio_for_nu("small", "wall", 0.6, seeds=2)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_random_surface_is_the_lattices_outer_layer(seed):
    disk = disk_lattice.__wrapped__(400, 1.0, seed, surface="random")
    wall = rect_lattice.__wrapped__(2000, 8.0, 2.0, seed, surface="random")
    for lat in (disk, wall):
        assert np.count_nonzero(np.bincount(lat.bonds.ravel(), minlength=lat.n)) == lat.n
        assert lat.rest.max() < 3.0 * lat.spacing      # no hull slivers left as bonds
    r_surf = np.hypot(*disk.points[disk.surface].T)
    r_all = np.hypot(*disk.points.T)
    assert r_surf.min() > 1.0 - 3 * disk.spacing and r_all.max() <= 1.0     # pits, no holes
    # every particle farther out than the surface's mean radius is on the surface
    assert set(np.flatnonzero(r_all > r_surf.mean() + 2 * r_surf.std())) <= set(disk.surface)
    top = wall.on("top")
    assert np.ptp(wall.points[top, 0]) == pytest.approx(8.0)
    assert wall.points[:, 1].max() <= 2.0 and wall.points[top, 1].min() > 2.0 - 5 * wall.spacing
    for lat, body in ((disk, "disk"), (wall, "wall")):
        rough = roughness(lat, body)
        assert 0.1 * lat.spacing < rough.rms < lat.spacing
        assert rough.correlation_length is not None and rough.gap_sd > 0.1 * rough.gap_mean
    again = rect_lattice.__wrapped__(2000, 8.0, 2.0, seed, surface="random")
    assert again.points.tobytes() == wall.points.tobytes()
    assert again.surface.tobytes() == wall.surface.tobytes()


def test_a_row_surface_has_no_height_roughness():
    for lat, body in ((disk_lattice(400, 1.0, 0), "disk"), (rect_lattice(2000, 8.0, 2.0, 0),
                                                           "wall")):
        rough = roughness(lat, body)
        assert rough.rms < 1e-12 and rough.correlation_length is None
        assert rough.gap_sd < 1e-9


def test_bad_options_name_the_parameter():
    with pytest.raises(ValueError, match="surface"):
        preset("tiny", surface="bumpy")
    with pytest.raises(ValueError, match="angular_ratio"):
        preset("tiny", angular_ratio=-0.1)
    with pytest.raises(ValueError, match="body"):
        roughness(disk_lattice(40, 1.0, 0), "floor")


def test_the_walls_lowest_mode_scales_with_its_size():
    """At the same density and stiffness, the lowest mode's period grows as the wall's size
    (omega_1 ~ c / L); the study compares it with the contact time."""
    from validation.cases.variants import wall_period
    small, large = (wall_period(preset("small", wall_scale=s)) for s in (1.0, 2.0))
    assert large / small == pytest.approx(2.0, rel=0.1)


def test_the_preset_options_change_what_they_name():
    base, near = preset("tiny"), preset("tiny", contact_range=0.3, contact_core=1000.0,
                                        wall_scale=1.5)
    l_ref = base.units.spacing_disk
    assert near.contact.lam == pytest.approx(0.3 * l_ref)
    assert near.contact.rc == pytest.approx(3.5 * l_ref)
    # the core force at l/2 is contact_core k_wall l
    f_core = near.contact.A / near.contact.lam * np.exp(-0.5 * l_ref / near.contact.lam)
    assert f_core == pytest.approx(1000.0 * near.wall.material.ka * l_ref, rel=1e-12)
    assert (near.wall.width, near.wall.height, near.wall.n) == (12.0, 3.0, 450)
    assert preset("tiny", contact_range=0.1).contact == base.contact     # the default rule


@given(e_alpha=st.floats(0.3, 1.0), psi1=st.floats(0.5, 8.0), seed=st.integers(0, 2**16))
def test_a_bounce_off_a_tilted_plane_has_the_slope_its_tilt_predicts(e_alpha, psi1, seed):
    from validation.cases.variants import tilted_bounce

    tau = np.random.default_rng(seed).normal(0.0, 0.005, 40)     # J_t/J_n = -tan(alpha)
    cor = (1 + e_alpha) * (1 - psi1 * tau) / (1 + tau**2) - 1    # exact, no friction
    fit = tilted_bounce(psi1, cor, tau)
    # the small-tilt line, up to the tau^2 of the exact bounce
    assert fit["r2"] > 0.995 and fit["intercept"] == pytest.approx(e_alpha, abs=1e-3)
    assert fit["slope"] == pytest.approx(fit["slope_bounce"], rel=3e-2)
    assert fit["intercept"] + fit["tilt_share"] == pytest.approx(cor.mean(), abs=1e-12)
    # an e that does not follow the tilt: the slope is nowhere near the bounce's
    other = tilted_bounce(psi1, np.random.default_rng(seed + 1).permutation(cor), tau)
    assert other["r2"] < 0.5
    assert tilted_bounce(psi1, cor[:4], tau[:4]) == {"psi1": psi1, "n": 4, "testable": False}


def test_a_variant_follows_the_bounce_by_the_median_of_its_angles():
    from validation.cases.variants import bounce_verdict

    def fit(r2, ratio):
        return {"testable": True, "r2": r2, "slope": -ratio, "slope_bounce": -1.0}

    assert bounce_verdict([fit(0.99, 1.0), fit(0.95, 0.9), fit(0.5, 0.5)])["follows"]
    assert not bounce_verdict([fit(0.99, 1.0), fit(0.5, 0.5), fit(0.6, 0.7)])["follows"]
    assert not bounce_verdict([fit(0.99, 1.3), fit(0.99, 1.25)])["follows"]   # slope off
    assert bounce_verdict([{"testable": False}]) == {}


@given(y=st.floats(-1e6, 1e6), x=st.floats(-1e6, 1e6))
def test_atan2_is_numpys_within_one_ulp_of_pi(y, x):
    """The bending angle's arctan2 (arithmetic alone, :func:`latticeimpact.physics.atan2`),
    compiled and on NumPy arrays, against NumPy's, and the two agree bit for bit (the natural
    angles are computed with NumPy, the forces with the kernels)."""
    want = np.arctan2(y, x)
    got = formulae.atan2(y, x)
    assert abs(got - want) <= np.spacing(np.pi)
    assert got == physics.atan2(np.array([y]), np.array([x]))[0]
    assert np.sign(got) == np.sign(want) or want == 0.0


def test_atan2_keeps_the_quadrants_signed_zeros_and_nan():
    cases = [(0.0, 1.0), (0.0, -1.0), (-0.0, -1.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 0.0),
             (0.0, -0.0), (-0.0, -0.0), (-0.0, 0.0),
             (1.0, 1.0), (-1.0, -1.0), (1e-300, -1.0), (3.0, 1e-300)]
    for y, x in cases:
        assert formulae.atan2(y, x) == pytest.approx(np.arctan2(y, x), abs=4.5e-16)
        assert math.copysign(1.0, formulae.atan2(y, x)) == math.copysign(1.0, np.arctan2(y, x))
    assert math.isnan(formulae.atan2(math.nan, 1.0)) and math.isnan(formulae.atan2(1.0, math.nan))


def test_a_bent_lattice_at_rest_has_no_bending_force_at_all():
    """The natural angles (NumPy, at build) and the kernels' angles are the same bits."""
    system = build_system(preset("small", **BENT))
    frc = np.zeros_like(system.pos0)
    e = reference_bending(system.pos0, frc, system.angles, system.theta0, system.kt)
    assert e == 0.0 and not frc.any()


@pytest.mark.parametrize("forced", [None, "elastic"])
def test_the_study_runs_each_variant_with_the_disk_its_check_chose(tmp_path, monkeypatch,
                                                                    forced):
    """The first batch's oblique impacts run with both disks on the same lattices, its
    controls with the rigid disk; every task a variant keeps (its analysis's) is then its
    chosen disk's, that disk is the check's verdict, and the elastic disk's controls run only
    for a variant that keeps it (``forced``: the check's verdict replaced by this disk)."""
    import dataclasses

    from latticeimpact.model.scene import speed_for
    from latticeimpact.runs.sweep import Store
    from validation.cases import variants as V
    from validation.profiles import profile

    prof = dataclasses.replace(profile("smoke"), study=dataclasses.replace(
        profile("smoke").study, samples=5, max_samples=5))
    chosen = [v for v in V.variants(0.0) if v.id in prof.study.ids]
    speed = {v.id: speed_for("tiny", regime="calibrated") for v in chosen}
    store = Store(tmp_path)
    if forced is not None:
        monkeypatch.setattr(V, "disk_of", lambda check: forced)
    tasks, by_key, checks = V._sweep(prof, chosen, speed, store, 1, False)
    stored = store.load()
    for v in chosen:
        disk = V.disk_of(checks[v.id])
        oblique, control = tasks[v.id]
        assert all(t.key in stored for t in oblique + control)
        strip = lambda t: dataclasses.replace(  # noqa: E731
            t, changes=tuple(c for c in t.changes if c[0] != "disk_model"))
        assert all(V.rigid.rigid_twin(t).key in stored for t in control)
        assert all((strip(t).key in stored) == (disk == "elastic") for t in control)
        assert len(oblique) == 5 * len(prof.study.psis) and control
        assert {dict(t.changes).get("disk_model", "elastic") for t in oblique + control} \
            == {disk}
        elastic = oblique if disk == "elastic" else [
            dataclasses.replace(t, changes=tuple(c for c in t.changes if c[0] != "disk_model"))
            for t in oblique]
        for t in elastic:                  # both disks ran the first batch
            assert t.key in stored and V.rigid.rigid_twin(t).key in stored
        assert checks[v.id].overall["n"] == sum(
            stored[t.key]["status"] == "ok" and stored[V.rigid.rigid_twin(t).key]["status"]
            == "ok" for t in elastic)


def test_the_disk_check_chooses_rigid_only_where_the_criterion_admits_it():
    from validation.cases import rigid
    from validation.cases.variants import disk_of, disk_reason

    def check(**o):
        base = dict(de=1e-4, de_se=1e-4, n=50, bound=rigid.TOLERANCE, within=True,
                    internal_max=1e-5, verdict="may be used")
        return rigid.Pairing("v", 0.01, [], [], [], [], [], [], [], {**base, **o}, None)

    assert disk_of(check()) == "rigid"
    assert disk_reason(check().overall) == "|Δe|\u00a0≤\u00a00.002, 50\u00a0pairs"
    for o, why in ((dict(verdict="may not be used", internal_max=2 * rigid.INTERNAL_MAX),
                    "keeps 2e-03 of E0 inside"),
                   (dict(verdict="may not be used", within=False, de=0.01), "|Δe| > 0.002"),
                   (dict(verdict="untestable", n=rigid.MIN_PAIRS - 1), "9 pairs (< 10)")):
        assert disk_of(check(**o)) == "elastic"
        assert disk_reason(check(**o).overall).replace("\u00a0", " ").startswith(why)


@pytest.mark.parametrize("forced", [None, "elastic"])
def test_a_variant_is_calibrated_with_the_disk_its_sweep_runs(tmp_path, monkeypatch, forced):
    """Calibrated with the rigid disk first; where the check keeps the elastic disk, the
    variant is calibrated again with it and its sweep is the elastic disk's at that speed."""
    import dataclasses
    import json

    from latticeimpact.runs.sweep import Store
    from validation.cases import variants as V
    from validation.profiles import profile

    prof = profile("smoke")
    prof = dataclasses.replace(prof, study=dataclasses.replace(
        prof.study, ids=("random-surface",), samples=5, max_samples=5))
    if forced is not None:
        monkeypatch.setattr(V, "disk_of", lambda check: forced)
    (r,) = V.run(prof, Store(tmp_path / "store"), 1, False, 0.0,
                 calibrations=tmp_path / "cal")
    admitted = "rigid" if r.disk_check["verdict"] == "may be used" else "elastic"
    assert r.id == "random-surface" and r.disk == (forced or admitted)
    assert r.calibration_disk == r.disk
    if r.calibrated:
        saved = json.loads((tmp_path / "cal" / "random-surface.json").read_text())
        assert saved["disk"] == r.disk and saved["v0_over_c_wall"] == r.v0_over_c_wall
