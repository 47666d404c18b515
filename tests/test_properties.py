"""Physical properties on random small scenes (issue: the property-based validation suite)."""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from latticeimpact import Numerics, build_system, integrate, preset, run_impact
from latticeimpact.impl_numba import C
from latticeimpact.model.numerics import dt_limit
from latticeimpact.runs.simulate import DivergenceError
from latticeimpact.model.scene import LITERAL_SPEED

from .strategies import BAD_SCENE_CHANGES, numerics, small_scenes


def _free(scene):
    return build_system(scene.replaced(temperature=1e-4), with_wall=False)


def _run(system, name, dt, steps, pos=None, vel=None):
    return integrate(system, Numerics(integrator=name, dt=dt, record_dt=dt), steps,
                     stop_on_separation=False, pos=pos, vel=vel)


@pytest.mark.parametrize("name", ["verlet", "forest-ruth", "pefrl"])
def test_energy_error_stays_bounded_without_secular_drift(name):
    """A symplectic scheme's energy error oscillates: over 2000 periods of the fastest mode the
    error of the second half is no larger than that of the first (no drift)."""
    system = _free(preset("tiny", speed=LITERAL_SPEED))
    dt = 0.3 / system.omega_springs
    steps = int(2000 * 2 * math.pi / system.omega_springs / dt)
    e = _run(system, name, dt, steps).records[:, C["e_total"]]
    err = np.abs(e - e[0]) / system.kinetic_energy0
    half = len(err) // 2
    assert err[half:].max() < 2.0 * err[:half].max()
    assert err.max() < 1e-3


@given(seed=st.integers(0, 1000), name=st.sampled_from(["verlet", "forest-ruth", "pefrl",
                                                        "yoshida6"]))
def test_time_reversibility(seed, name):
    """Forward, flip the velocities, back: the start again.  Symmetric splittings are exactly
    reversible; only round-off (~1e-16 per step, grown by the dynamics) remains."""
    system = _free(preset("tiny", speed=LITERAL_SPEED).replaced(seed=seed))
    dt = 0.2 / system.omega_springs
    fwd = _run(system, name, dt, 500)
    back = _run(system, name, dt, 500, pos=fwd.pos, vel=-fwd.vel)
    assert np.abs(back.pos - system.pos0).max() < 1e-11
    assert np.abs(-back.vel - system.vel0).max() < 1e-11


def _rotated(a, theta):
    c, s = math.cos(theta), math.sin(theta)
    return a @ np.array([[c, s], [-s, c]])


@given(shift=st.tuples(st.floats(-50, 50), st.floats(-50, 50)), theta=st.floats(0, 2 * math.pi),
       seed=st.integers(0, 1000))
def test_translating_or_rotating_a_free_disk_changes_nothing(shift, theta, seed):
    system = _free(preset("tiny", speed=LITERAL_SPEED).replaced(seed=seed))
    dt, n = 0.2 / system.omega_springs, 300
    ref = _run(system, "forest-ruth", dt, n)
    moved = _run(system, "forest-ruth", dt, n, pos=system.pos0 + shift, vel=system.vel0)
    np.testing.assert_allclose(moved.pos - shift, ref.pos, atol=1e-9)
    np.testing.assert_allclose(moved.vel, ref.vel, atol=1e-12)
    turned = _run(system, "forest-ruth", dt, n, pos=_rotated(system.pos0, theta),
                  vel=_rotated(system.vel0, theta))
    np.testing.assert_allclose(_rotated(turned.pos, -theta), ref.pos, atol=1e-9)
    np.testing.assert_allclose(_rotated(turned.vel, -theta), ref.vel, atol=1e-11)
    rec, rec_t = ref.records, turned.records
    for col in ("e_total", "e_rot", "e_disk_internal", "omega"):
        np.testing.assert_allclose(rec_t[:, C[col]], rec[:, C[col]], rtol=1e-9, atol=1e-15)


@given(perm_seed=st.integers(0, 1000))
def test_relabelling_the_particles_changes_nothing(perm_seed):
    system = _free(preset("tiny", speed=LITERAL_SPEED))
    n = system.n
    perm = np.random.default_rng(perm_seed).permutation(n)        # new -> old
    inv = np.argsort(perm)                                        # old -> new
    relabelled = dataclasses.replace(
        system, pos0=system.pos0[perm], vel0=system.vel0[perm], mass=system.mass[perm],
        inv_mass=system.inv_mass[perm], bi=inv[system.bi], bj=inv[system.bj],
        surf_d=inv[system.surf_d])
    dt, steps = 0.2 / system.omega_springs, 300
    a = _run(system, "pefrl", dt, steps)
    b = _run(relabelled, "pefrl", dt, steps)
    np.testing.assert_allclose(b.pos[inv], a.pos, atol=1e-11)
    np.testing.assert_allclose(b.records[:, C["e_total"]], a.records[:, C["e_total"]], rtol=1e-11)


def _below_surface(system, frame_pos):
    """How far the disk's particles got below the wall's top surface (polyline through the
    top particles in their order along the surface); > 0 means passed through."""
    top = system.surf_w[np.argsort(system.pos0[system.surf_w, 0])]
    sx, sy = frame_pos[top, 0], frame_pos[top, 1]
    order = np.argsort(sx)
    disk = frame_pos[: system.nd]
    inside = (disk[:, 0] > sx.min()) & (disk[:, 0] < sx.max())
    y_surface = np.interp(disk[inside, 0], sx[order], sy[order])
    return float(np.max(y_surface - disk[inside, 1], initial=-np.inf))


@pytest.mark.parametrize("speed_name,speed", [("v0/c_wall = 0.1", 0.01), ("preset", None)])
def test_no_disk_particle_passes_through_the_wall_surface(speed_name, speed):
    scene = preset("small") if speed is None else preset("small", speed=speed)
    system = build_system(scene)
    r = run_impact(scene, Numerics(dt=2e-3), frame_dt=1.0)
    assert r.separated
    worst = max(_below_surface(system, pos) for _, pos, _ in r.frames)
    assert worst < 0.0, f"a disk particle was {worst:.3g} R below the wall's surface"


@settings(max_examples=8)
@given(scene=small_scenes(), num=numerics(), fraction=st.sampled_from([0.3, 0.6, 0.9]))
def test_random_small_scenes_end_cleanly(scene, num, fraction):
    """Any small scene run within its stability limit (a fraction of the scheme's limit at
    the scene's own estimate, so that no draw is refused) either separates with finite
    observables and a small energy error or stops with a divergence error; it never returns
    NaN.  A refusal fails the test: the refusals have their own tests."""
    dt = fraction * dt_limit(build_system(scene), num.integrator)
    try:
        r = run_impact(scene, dataclasses.replace(num, dt=dt, contact_time_cap=150.0))
    except DivergenceError:
        return
    d = r.to_dict()
    for k, v in d.items():
        if isinstance(v, float):
            assert math.isfinite(v), k
    assert r.energy_error < 1e-3
    if r.separated:
        assert r.cor > 0 and r.mu >= 0


@given(data=st.data(), name=st.sampled_from(sorted(BAD_SCENE_CHANGES)))
def test_bad_scene_values_raise_naming_the_parameter(data, name):
    strategy, label = BAD_SCENE_CHANGES[name]
    value = data.draw(strategy)
    with pytest.raises(ValueError, match=label):
        preset("tiny", speed=LITERAL_SPEED).replaced(**{name: value})


@given(dt=st.one_of(st.just(float("nan")), st.floats(max_value=0.0, allow_nan=False),
                    st.floats(min_value=1.0, max_value=1e6)))
def test_bad_or_unstable_dt_is_refused(dt):
    with pytest.raises(ValueError, match="dt"):
        run_impact(preset("tiny", speed=LITERAL_SPEED), Numerics(dt=dt))
