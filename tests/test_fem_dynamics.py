"""The impact in elastodynamics (fem_reference.dynamics): d'Alembert's exact mass-bar impact,
energy, convergence in h and dt, symmetry properties, and bad input.

Scenes are the lattice's regime in its units (R = m = c = 1): a wall of E2D = 0.5,
nu2D = 0.28, rho = 125 (2000 particles on 16 R^2), a disk of M = 400, I = 200, v = 0.0026, on
coarse meshes (h = 0.04 R unless stated) so that the file runs in well under a minute.
"""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from fem_reference.cli import main
from fem_reference.dynamics import (DiskSpec, FemNumerics, ShotSpec, WallSpec, impact,
                                    omega_max, simulate, wall_model)
from fem_reference.rigid_disk import circle_contact_multipliers
from fem_reference.saint_venant import mass_on_bar

# ------------------------------------------------------------------ tolerances, with reasons
# Mass on a bar (nu = 0 strip, free sides, so plane stress is the 1D bar exactly): the
# closed form has force jumps (at the touch and at each return of the wave), which P1 with a
# lumped mass disperses; the COR, the contact duration and the force history then converge
# like sqrt(h) or faster (measured at L/h = 20, 40, 80: COR error 5.7e-4, 9.8e-5, 4.1e-5;
# duration 2.2 %, 1.2 %, 0.7 %; L1 force error 13 %, 10 %, 7.5 %).  The bounds are C sqrt(h/L).
BAR_COR_C = 3e-3
BAR_DURATION_C = 0.12
BAR_FORCE_C = 0.8
BAR_FORCE_RATE = 0.4            # measured 0.42; the front's dispersion error ~ h^(1/2)
BAR_RATE_TOL = 0.15
# Frictionless energy: each node's arrival on the circle is a perfectly inelastic collision
# (the method's error), O(h) of the initial kinetic energy: measured 0.040 h, 0.032 h,
# 0.028 h at h = 0.08, 0.04, 0.02 (normal impact); oblique impacts lose less.
ENERGY_PER_H = 0.045
# Frictionless oblique impacts: the circle's normal forces have no torque, so the spin is
# exactly zero.  The tangential impulse is not: the arriving nodes drag the disk back by an
# O(h) impulse, and the wall's waves by a small one that converges to a nonzero value and grows
# with the speed (mu at Psi1 = 1: 4.2e-4, 2.6e-4, 2.1e-4 at h = 0.04, 0.02, 0.01 for
# v = 0.0026; 1.1e-3, 9.7e-4, 9.1e-4 for v = 0.005).  Measured mu <= 1.1e-3 over v = 0.001-0.005,
# Psi1 = 0.2-10 at h = 0.04; the bound leaves room for the draws between the measured points.
FRICTIONLESS_MU_ATOL = 2e-3
# Symmetric scenes (the mesh mirrors about x0 = 0): the two mirror images of a run take the
# same steps on mirrored data, so they agree to round-off (measured 3e-15 of J_n).
MIRROR_RTOL = 1e-11
# Translating the impact point on a wall whose fixed sides are >= 10 R away (no wave returns
# from them during the contact): only the mesh's coarse columns move; e agrees to 3e-7.
TRANSLATION_COR_ATOL = 3e-6
# Convergence, as data: (expected log-log rate, its tolerance, ceiling at the finest level).
CONVERGENCE = {
    # e(h) - e(h/2) over h = 0.08, 0.04, 0.02: measured 1.0e-3, 5.6e-4 (rate 0.86, then 1.1
    # to h = 0.01): first order, from the arrival loss.
    "cor_h": (1.0, 0.35, 1e-3),
    # the frictionless energy error over h = 0.08, 0.04, 0.02: measured rates 1.33, 1.17
    "energy_h": (1.2, 0.35, 0.045 * 0.02),
    # rms error of the disk's V_n(t) over t <= 58, dt = 0.45, 0.225, 0.1125 of the limit,
    # against 0.9/32 of it (h = 0.04): measured fitted rate 1.87 (1.81 against 0.9/128); the
    # central differences' second order between arrivals (each arrival's timing adds an
    # O(dt) kink to V_n(t), which the rms over the contact averages)
    "trajectory_dt": (2.0, 0.5, 1e-5),
}
# Halving dt at the default fraction moves e by 1.4e-5 at h = 0.04 (measured).
DT_COR_ATOL = 1e-4

LATTICE = {"E": 0.5, "nu": 0.28, "rho": 125.0, "disk_mass": 400.0, "disk_inertia": 200.0,
           "speed": 0.0026}
COARSE = 0.04


def run(**kw):
    return impact(**{**LATTICE, "h": COARSE, **kw})


def rate(hs, errors):
    """Least-squares slope of log(error) against log(h)."""
    return float(np.polyfit(np.log(hs), np.log(errors), 1)[0])


# ------------------------------------------------------------------- the exact dynamic solution
def test_closed_form_is_self_consistent():
    """Goldsmith's first interval, ``F = Z V0 exp(-Z t / M)``, and the impulse theorem."""
    ex = mass_on_bar(2.0, 1.0, 1.0, 1.0, 1.0, 1.0)
    t = np.linspace(0, ex.period * 0.999, 50)
    assert ex.force(t) == pytest.approx(np.exp(-t / 2.0), rel=1e-12)
    ends = np.append(np.arange(0.0, ex.duration, ex.period), ex.duration)
    impulse = sum(np.trapezoid(ex.force(t), t)          # interval by interval: F jumps at nT
                  for t in (np.linspace(a, b * (1 - 1e-12), 20_001)
                            for a, b in zip(ends[:-1], ends[1:])))
    assert impulse == pytest.approx(ex.impulse(), rel=1e-7)
    assert ex.period < ex.duration < 3 * ex.period and 0 < ex.cor < 1


@pytest.fixture(scope="module")
def bar_runs():
    """A rigid mass of twice the bar's mass strikes a nu = 0 strip (0.1 x 1, free sides,
    fixed bottom) through a flat-enough circle (R = 1e4)."""
    b, L, M, v = 0.1, 1.0, 0.2, 1e-3
    exact = mass_on_bar(M, 1.0, 1.0, b, L, v)
    out = {}
    for n in (20, 40, 80):
        r = simulate(WallSpec(1.0, 0.0, 1.0, width=b, height=L, sides="free"),
                     DiskSpec(M, M, radius=1e4), ShotSpec(v),
                     FemNumerics(h=L / n, reach=1.0, fine_depth=2.0))
        t, f = r.history["t"], r.history["fy"]
        force_l1 = np.abs(f - exact.force(t)).sum() * r.dt / exact.impulse()
        out[L / n] = (r, force_l1)
    return exact, out


def test_mass_on_a_bar_matches_dalembert(bar_runs):
    exact, runs = bar_runs
    for h, (r, force_l1) in runs.items():
        assert r.separated and r.spin_after == 0.0
        assert abs(r.cor - exact.cor) <= BAR_COR_C * math.sqrt(h)
        assert abs(r.contact_duration / exact.duration - 1) <= BAR_DURATION_C * math.sqrt(h)
        assert force_l1 <= BAR_FORCE_C * math.sqrt(h)
    hs = sorted(runs)
    slope = rate(hs, [runs[h][1] for h in hs])
    assert slope == pytest.approx(BAR_FORCE_RATE, abs=BAR_RATE_TOL)


# ---------------------------------------------------------------------------------- energy
@pytest.fixture(scope="module")
def normal_h_series():
    return {h: run(h=h) for h in (0.08, 0.04, 0.02)}


def test_frictionless_energy_error_is_the_arrival_loss(normal_h_series):
    for h, r in normal_h_series.items():
        e = r.history["energy"]
        assert r.energy_error <= ENERGY_PER_H * h
        assert e[-1] < e[0]                            # a loss, never a gain
        assert r.dissipated == 0.0


def test_friction_work_closes_the_energy_balance():
    r = run(psi1=2.0, friction=0.2)
    assert r.dissipated > 0.1                          # sliding: a fifth of the energy
    assert r.energy_error <= ENERGY_PER_H * COARSE


# ----------------------------------------------------------------------------- convergence
def test_convergence_in_h(normal_h_series):
    hs = sorted(normal_h_series)                       # 0.02, 0.04, 0.08
    cor = [normal_h_series[h].cor for h in hs]
    diffs = np.abs(np.diff(cor))                       # |e(h) - e(2h)| at h = 0.02, 0.04
    expected, tol, ceiling = CONVERGENCE["cor_h"]
    assert rate(hs[:2], diffs) == pytest.approx(expected, abs=tol)
    assert diffs[0] < ceiling
    expected, tol, ceiling = CONVERGENCE["energy_h"]
    energy = [normal_h_series[h].energy_error for h in hs]
    assert rate(hs, energy) == pytest.approx(expected, abs=tol)
    assert energy[0] < ceiling


def test_convergence_in_dt():
    wall, h = WallSpec(0.5, 0.28, 125.0), COARSE
    model = wall_model(wall, FemNumerics(h=h))

    def capped(fraction):
        return simulate(wall, DiskSpec(400.0, 200.0), ShotSpec(0.0026),
                        FemNumerics(h=h, dt_fraction=fraction, t_max=60.0), model=model)

    ref = capped(0.9 / 32)
    assert not ref.separated and "time_cap" in ref.warnings and ref.cor is None
    t = np.linspace(2.0, 58.0, 2000)
    v_ref = np.interp(t, ref.history["t"], ref.history["vy"])
    fractions = (0.45, 0.225, 0.1125)
    errors = []
    for fraction in fractions:
        r = capped(fraction)
        dv = np.interp(t, r.history["t"], r.history["vy"]) - v_ref
        errors.append(np.sqrt(np.mean(dv**2)) / 0.0026)
    expected, tol, ceiling = CONVERGENCE["trajectory_dt"]
    assert rate(fractions, errors) == pytest.approx(expected, abs=tol)
    assert errors[-1] < ceiling


def test_halving_dt_leaves_the_cor():
    assert abs(run().cor - run(dt_fraction=0.45).cor) < DT_COR_ATOL


# ------------------------------------------------------------------------------- properties
speeds = st.floats(0.001, 0.005)
frictions = st.floats(0.0, 1.0)


@given(psi1=st.floats(0.2, 10.0), speed=speeds)
def test_frictionless_oblique_keeps_the_tangential_velocity(psi1, speed):
    r = run(psi1=psi1, speed=speed)
    assert r.separated and r.spin_after == 0.0
    assert r.mu <= FRICTIONLESS_MU_ATOL


@given(friction=frictions, speed=speeds, E=st.floats(0.3, 1.0))
def test_normal_impact_has_no_tangential_impulse(friction, speed, E):
    r = run(friction=friction, speed=speed, E=E)
    assert abs(r.J_t) <= MIRROR_RTOL * abs(r.J_n)
    assert abs(r.spin_after) * r.disk_inertia <= MIRROR_RTOL * abs(r.J_n) * r.radius
    assert r.x_a == pytest.approx(-r.x_c, abs=1e-12)


@given(psi1=st.floats(0.1, 8.0), friction=frictions)
def test_mirrored_incidence_mirrors_the_impulse(psi1, friction):
    a, b = run(psi1=psi1, friction=friction), run(psi1=-psi1, friction=friction)
    scale = abs(a.J_n)
    assert b.J_t == pytest.approx(-a.J_t, abs=MIRROR_RTOL * scale)
    assert b.J_n == pytest.approx(a.J_n, abs=MIRROR_RTOL * scale)
    assert b.spin_after == pytest.approx(-a.spin_after, abs=MIRROR_RTOL * scale)
    assert b.x_c == pytest.approx(-a.x_a, abs=1e-12)


@pytest.fixture(scope="module")
def centred_wide():
    return run(width=24.0)


@given(x0=st.floats(-2.0, 2.0))
def test_moving_the_impact_point_changes_nothing(centred_wide, x0):
    r = run(width=24.0, x0=x0)
    assert r.cor == pytest.approx(centred_wide.cor, abs=TRANSLATION_COR_ATOL)
    assert abs(r.J_t) <= 1e-6 * abs(r.J_n)
    assert not r.edge_limited


# -------------------------------------------------------------------- mesh, step, contact law
def test_mesh_is_mirror_symmetric_and_graded():
    model = wall_model(WallSpec(0.5, 0.28, 125.0), FemNumerics(h=COARSE))
    p, t = model.mesh.p, model.mesh.t

    def triangles(points):
        """The set of triangles as sets of vertex coordinates."""
        return {frozenset(map(tuple, np.round(points[:, tri].T, 12))) for tri in t.T}

    assert triangles(p) == triangles(p * np.array([[-1.0], [1.0]]))
    xs = np.unique(p[0])
    spacing, middle = np.diff(xs), 0.5 * (xs[1:] + xs[:-1])
    assert np.allclose(spacing[np.abs(middle) < 1.0], COARSE)           # the uniform strip
    assert spacing.max() <= 4 * COARSE + 1e-12                           # coarsest = 4 h
    assert model.mass.sum() / 2 < 125.0 * 16.0          # the fixed nodes carry the rest


def test_step_limit_is_below_gershgorin_and_stable_at_it():
    model = wall_model(WallSpec(0.5, 0.28, 125.0), FemNumerics(h=COARSE))
    s = 1.0 / np.sqrt(model.mass)
    gershgorin = abs(model.K.multiply(s[:, None]).multiply(s[None, :])).sum(1).max()
    w = omega_max(model)
    assert 0.8 * gershgorin < w**2 <= gershgorin
    r = run(dt=0.99 * 2.0 / w)
    assert r.separated and r.energy_error <= ENERGY_PER_H * COARSE


def test_circle_contact_multipliers_of_one_node_are_the_inelastic_collision():
    """One node of mass m at gap g < 0 under a free disk of mass M: lambda = -g m M /
    (dt^2 (m + M)), the gap closes exactly; sliding at friction mu it reaches the cone."""
    m, M, I, R, dt2, g = 0.01, 4.0, 2.0, 1.0, 0.01, -1e-3
    n, t = np.array([[0.0, -1.0]]), np.array([[1.0, 0.0]])
    rigid = dict(dt2=dt2, disk_mass=M, disk_inertia=I, radius=R)
    ln, lt, c, _ = circle_contact_multipliers(np.array([g]), np.array([0.0]), n, t,
                                              np.array([m]), **rigid, friction=0.0)
    assert ln[0] == pytest.approx(-g * m * M / (dt2 * (m + M)), rel=1e-12) and lt[0] == 0.0
    assert g + dt2 * ln[0] / m - n[0] @ c[:2] == pytest.approx(0.0, abs=1e-15)
    ln, lt, c, _ = circle_contact_multipliers(np.array([g]), np.array([1e-2]), n, t,
                                              np.array([m]), **rigid, friction=0.3)
    assert lt[0] == pytest.approx(-0.3 * ln[0], rel=1e-12)       # slides, against the slip
    ln, lt, c, _ = circle_contact_multipliers(np.array([g]), np.array([1e-6]), n, t,
                                              np.array([m]), **rigid, friction=0.3)
    assert abs(lt[0]) < 0.3 * ln[0]                               # sticks: no final slip
    final_slip = 1e-6 + dt2 * lt[0] / m - (t[0] @ c[:2] + R * c[2])
    assert final_slip == pytest.approx(0.0, abs=1e-15)


def test_edge_and_time_cap_are_reported():
    r = run(x0=3.5)
    assert r.separated and r.edge_limited and "edge_limited" in r.warnings
    assert r.edge_margin < 1.0
    capped = run(t_max=20.0)
    assert not capped.separated and capped.cor is None and capped.contact_duration is None
    assert "time_cap" in capped.warnings


# ------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("kwargs,name", [
    ({"h": 0.0}, "h must be"), ({"h": -0.01}, "h must be"), ({"h": float("nan")}, "h must be"),
    ({"h": float("inf")}, "h must be"), ({"h": 0.2}, "too coarse"),
    ({"dt": 10.0}, "stability limit"), ({"dt": -1.0}, "dt must be"),
    ({"disk": "elastic"}, "needs its material"), ({"disk": "moon"}, "disk model"),
    ({"disk_inertia": None}, "moment of inertia"), ({"disk_E": 100.0}, "rigid disk takes"),
    ({"friction": -0.1}, "friction"), ({"friction": float("nan")}, "friction"),
    ({"speed": 0.0}, "speed"), ({"nu": 1.0}, "nu"), ({"x0": 5.0}, "x0"),
    ({"sides": "glued"}, "sides"),
])
def test_bad_input_is_one_line(kwargs, name):
    with pytest.raises(ValueError, match=name) as info:
        run(**kwargs)
    assert "\n" not in str(info.value)


CLI = ["impact", "--E", "0.5", "--nu", "0.28", "--rho", "125", "--disk-mass", "400",
       "--disk-inertia", "200", "--speed", "0.0026", "--h", "0.04"]


@pytest.mark.parametrize("extra", [["--h", "0"], ["--h", "0.3"], ["--dt", "5"],
                                   ["--disk", "elastic"], ["--friction", "-1"],
                                   ["--angle", "95"], ["--speed", "x"]])
def test_cli_bad_input_exits_2_with_one_line(extra, capsys):
    with pytest.raises(SystemExit) as info:
        sys.exit(main(CLI + extra))
    assert info.value.code == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and "error" in out.err


def test_cli_json_is_one_object_with_every_observable():
    p = subprocess.run([sys.executable, "-m", "fem_reference", *CLI, "--angle", "30",
                        "--friction", "0.2", "--json"], capture_output=True, text=True,
                       timeout=300, check=False)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert {"cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "x_a", "x_c",
            "wall_share", "energy_error", "edge_limited", "h", "dt", "warnings"} <= set(d)
    assert d["h"] == 0.04 and d["psi1"] == pytest.approx(math.tan(math.radians(30)))


def test_cli_summary_is_readable(capsys):
    assert main(CLI + ["--psi1", "1"]) == 0
    out = capsys.readouterr().out
    assert "e=" in out and "wall share" in out and "dt=" in out


@pytest.mark.parametrize("disk", [{"disk_inertia": 200.0},
                                  {"disk": "elastic", "disk_E": 107.0, "disk_nu": 0.28}])
def test_the_surface_tilt_is_signed_toward_the_incoming_disk(disk):
    """The wall's top under the disk at the peak: flat under a normal impact, and the same
    signed tilt (> 0: the normal turns toward the incoming disk) under mirrored incidence."""
    scene = dict(E=1.07, nu=0.28, rho=125.0, disk_mass=400.0, speed=0.0026, width=4.0,
                 height=1.0, h=0.1, **disk)
    flat = impact(**scene)
    assert abs(flat.tan_alpha_surface) < 1e-9 and abs(flat.tan_alpha_chord) < 1e-9   # round-off
    right, left = (impact(**scene, psi1=p, friction=0.3) for p in (3.0, -3.0))
    assert right.tan_alpha_surface == pytest.approx(left.tan_alpha_surface, rel=1e-8)
    assert right.tan_alpha_chord == pytest.approx(left.tan_alpha_chord, rel=1e-8)
    assert right.tan_alpha_surface != 0.0
