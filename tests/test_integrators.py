"""Integrators: stability limits, orders, conservation and divergence detection."""

import math

import numpy as np
import pytest

from latticeimpact import (DivergenceError, Numerics, build_system, default_dt, dt_limit,
                           integrate, preset, run_impact)
from latticeimpact.impl_numba import SCHEMES, scheme
from latticeimpact.impl_numba import C
from latticeimpact.model.scene import LITERAL_SPEED

from .tolerances import (DEFAULT_DT_COR_ATOL, DETERMINISTIC_SPEED, MOMENTUM_ATOL, ORDER_SLOPE_TOL,
                         STABILITY_LIMITS, STABILITY_RTOL)

EXPECTED_ORDER = {"verlet": 2, "forest-ruth": 4, "pefrl": 4, "yoshida6": 6}
FORCE_EVALUATIONS = {"verlet": 1, "forest-ruth": 3, "pefrl": 4, "yoshida6": 7}


@pytest.fixture(scope="module")
def free_disk():
    """The tiny preset's disk alone, with a small internal temperature and no wall."""
    return build_system(preset("tiny", speed=LITERAL_SPEED, temperature=1e-4), with_wall=False)


def _energy_error(system, name, dt, duration):
    n = int(round(duration / dt))
    traj = integrate(system, Numerics(integrator=name, dt=dt, record_dt=dt), n,
                     stop_on_separation=False)
    e = traj.records[:, C["e_total"]]
    return np.abs(e - e[0]).max() / system.kinetic_energy0, traj


@pytest.mark.parametrize("name", list(STABILITY_LIMITS))
def test_stability_limit_matches_the_literature(name):
    assert SCHEMES[name].stability_limit == pytest.approx(STABILITY_LIMITS[name],
                                                          rel=STABILITY_RTOL)


@pytest.mark.parametrize("name", list(SCHEMES))
def test_force_evaluations_per_step(name):
    assert SCHEMES[name].force_evaluations == FORCE_EVALUATIONS[name]


def test_unknown_scheme_names_the_choices():
    with pytest.raises(ValueError, match="integrator.*verlet"):
        scheme("rk4")


@pytest.mark.parametrize("name", ["verlet", "forest-ruth", "pefrl"])
def test_energy_error_has_the_scheme_order(free_disk, name):
    omega = free_disk.omega_springs
    zs = np.array([0.4, 0.2, 0.1]) if name != "verlet" else np.array([0.2, 0.1, 0.05])
    errors = [_energy_error(free_disk, name, z / omega, 3.0)[0] for z in zs]
    slope = np.polyfit(np.log(zs), np.log(errors), 1)[0]
    assert abs(slope - EXPECTED_ORDER[name]) < ORDER_SLOPE_TOL, (slope, errors)


@pytest.mark.parametrize("name", ["verlet", "forest-ruth", "pefrl", "yoshida6"])
def test_trajectory_error_has_the_scheme_order(free_disk, name):
    omega = free_disk.omega_springs
    duration = 2.0
    zs = np.array([0.4, 0.2]) if name != "verlet" else np.array([0.1, 0.05])

    def final_pos(z):
        dt = duration / math.ceil(duration * omega / z)       # land exactly on `duration`
        return _energy_error(free_disk, name, dt, duration)[1].pos

    ref = final_pos(zs[-1] / 8)
    errs = [np.abs(final_pos(z) - ref).max() for z in zs]
    slope = math.log(errs[0] / errs[1]) / math.log(2.0)
    assert abs(slope - EXPECTED_ORDER[name]) < ORDER_SLOPE_TOL + 0.3, (slope, errs)


@pytest.mark.parametrize("name", list(SCHEMES))
def test_free_disk_conserves_momentum_and_angular_momentum(free_disk, name):
    _, traj = _energy_error(free_disk, name, 0.2 / free_disk.omega_springs, 20.0)
    m = free_disk.mass[:, None]
    p0, p1 = (m * free_disk.vel0).sum(axis=0), (m * traj.vel).sum(axis=0)
    np.testing.assert_allclose(p1, p0, atol=MOMENTUM_ATOL)

    def ang(pos, vel):
        return (m[:, 0] * (pos[:, 0] * vel[:, 1] - pos[:, 1] * vel[:, 0])).sum()

    assert ang(traj.pos, traj.vel) == pytest.approx(ang(free_disk.pos0, free_disk.vel0),
                                                    abs=MOMENTUM_ATOL * 10)


@pytest.mark.parametrize("name", ["verlet", "forest-ruth", "pefrl"])
def test_stable_below_the_limit_and_divergence_detected_above(free_disk, name):
    limit = SCHEMES[name].stability_limit / free_disk.omega_springs
    err, _ = _energy_error(free_disk, name, 0.97 * limit, 40.0)
    assert np.isfinite(err) and err < 0.05
    with pytest.raises(DivergenceError, match=r"diverged at step \d+"):
        _energy_error(free_disk, name, 1.05 * limit, 40.0)


@pytest.mark.parametrize("name", list(SCHEMES))
def test_default_dt_is_the_schemes_fraction_of_its_limit(name):
    system = build_system(preset("tiny", speed=LITERAL_SPEED))
    expected = SCHEMES[name].dt_fraction * SCHEMES[name].stability_limit / system.omega_max
    assert default_dt(system, name) == pytest.approx(expected, rel=1e-12)
    assert Numerics(integrator=name).resolved(system).dt == pytest.approx(expected, rel=1e-12)
    assert Numerics(integrator=name, dt=1e-3).resolved(system).dt == 1e-3
    assert 0.0 < SCHEMES[name].dt_fraction < 1.0


@pytest.fixture(scope="module")
def deterministic_reference():
    scene = preset("tiny", speed=DETERMINISTIC_SPEED)
    dt = 0.03 * dt_limit(build_system(scene), "pefrl")
    return scene, run_impact(scene, Numerics(integrator="pefrl", dt=dt))


@pytest.mark.parametrize("name", list(SCHEMES))
def test_default_dt_keeps_the_cor_error_below_the_criterion(deterministic_reference, name):
    """The criterion the default fractions were chosen by, checked on the tiny preset."""
    scene, ref = deterministic_reference
    r = run_impact(scene, Numerics(integrator=name))
    assert r.dt == pytest.approx(default_dt(build_system(scene), name))
    assert r.separated and ref.separated
    assert abs(r.cor - ref.cor) < DEFAULT_DT_COR_ATOL


def test_the_default_is_the_cheapest_scheme_per_simulated_time():
    from latticeimpact.impl_numba import DEFAULT_INTEGRATOR, cost_per_time
    costs = {name: cost_per_time(s) for name, s in SCHEMES.items()}
    assert DEFAULT_INTEGRATOR == min(costs, key=costs.get) == "verlet"
    assert costs["pefrl"] > 2.5 * costs["verlet"]


@pytest.mark.parametrize("regime", [{"speed": DETERMINISTIC_SPEED}, {"regime": "calibrated"},
                                    {"speed": DETERMINISTIC_SPEED, "angular_ratio": 0.1}])
def test_the_refused_dt_is_within_5_percent_of_the_dt_that_diverges(regime):
    """A blow-up scan: Verlet runs the whole impact at the estimated limit and diverges at
    1.05 of it.  (The old estimate, sqrt(omega_springs^2 + 2 k_c / m), refused dt 26 % below
    the divergence on kuninaka2004; the Hessian with the contact pair in it is within 2 %.)"""
    from latticeimpact.model.scene import speed_for
    speed = regime.get("speed") or speed_for("tiny", regime=regime["regime"])
    scene = preset("tiny", speed=speed, angular_ratio=regime.get("angular_ratio", 0.0))
    limit = dt_limit(build_system(scene), "verlet")
    r = run_impact(scene, Numerics(integrator="verlet", dt=limit))
    assert r.separated and r.energy_error < 1e-3
    with pytest.raises(DivergenceError):
        run_impact(scene, Numerics(integrator="verlet", dt=1.05 * limit, allow_unstable=True))


def test_the_rigid_disks_limit_is_safe():
    """For a rigid disk the contact sets the limit, estimated with one pair holding the whole
    energy: a bound, not a sharp estimate.  The run is stable at it (measured: it diverges at
    1.2x on the tiny preset and 1.5x on kuninaka2004, where the wall's springs take over)."""
    from latticeimpact.model.scene import speed_for
    scene = preset("tiny", speed=speed_for("tiny", regime="calibrated")).replaced(
        disk_model="rigid")
    limit = dt_limit(build_system(scene), "verlet")
    r = run_impact(scene, Numerics(integrator="verlet", dt=limit))
    assert r.separated and r.energy_error < 0.01
