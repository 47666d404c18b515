"""The elastic FEM disk (fem_reference.elastic_disk through fem_reference.dynamics): its mesh,
the node-to-segment contact law, the impact's symmetries, momentum and energy balances, the
stiff-disk limit, and bad input.  Coarse meshes (h = 0.1 on a 4 x 1 wall): the plumbing and
the invariants, not the convergence (docs/continuum.md has that)."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fem_reference.cli import main
from fem_reference.dynamics import (
    DiskSpec,
    FemNumerics,
    disk_model_for,
    impact,
)
from fem_reference.elastic_disk import (
    Corotated,
    disk_mesh,
    min_angle_deg,
    segment_contact_multipliers,
)
from fem_reference.elasticity import graded_offsets
from fem_reference.kernels import segments

# ------------------------------------------------------------------ tolerances, with reasons
# The stiff-disk limit: at E_disk = 1e2, 1e3, 3e3, 1e4, 1e5 (the wall: 1.07; h = 0.1, 4 x 1,
# normal impact) e - e_rigid was +4.9e-4, -1.2e-4, -1.3e-4, -2.5e-4, -2.7e-4: the disk's own
# compliance goes, and what stays is the two contact discretisations' difference (the rigid
# disk's wall nodes on an exact circle, the elastic disk's polygon on the wall's polyline).
# The test runs 3e3 (its steps grow as sqrt(E_disk)).
STIFF_E = 3e3
STIFF_COR_ATOL = 1e-3
# Frictionless energy: the slaves' inelastic arrivals (a loss) and, when the disk slides, the
# polygon riding over the polyline (a gain); measured 1.5e-3 (normal) and up to 7.0e-3
# (Psi1 = 1) at h = 0.1.
ENERGY_ATOL = 1.2e-2
# Symmetric scenes (the wall and the disk mesh mirror about x0 = 0): mirror images agree to
# round-off amplified over ~2000 steps; measured |J_t| / J_n <= 9e-12 (normal, mu = 0.5),
# mirrored J_t within 1.9e-13 J_n.
MIRROR_RTOL = 1e-10
# Frictionless oblique impacts: the tangential impulse is the arrivals' drag and the waves'
# (as for the rigid disk); measured mu <= 1.1e-3 over Psi1 = 0.3-8 at h = 0.1.
FRICTIONLESS_MU_ATOL = 3e-3
# The contact's forces on the two bodies are equal and opposite by construction (the shape
# functions sum to 1): measured 2e-20 of J_n; the disk's internal forces sum to zero, so its
# centre of mass moves by the contact's impulse alone: measured 1.6e-13 of J_n.
MOMENTUM_RTOL = 1e-11
# The balance of angular momentum: the corotational internal forces have no moment about the
# centre of mass at any rotation, and the central differences' discrete angular momentum
# changes by exactly the contact's moment at t_n: measured 1e-16-2e-15 relative.
ANGULAR_RTOL = 1e-11
# The stiff-disk limit with friction, 4 x 1 wall at h = 0.025 (E_disk = 100x and 1000x the
# wall's): |e - e_rigid| <= 5.4e-4, |mu - mu_rigid| <= 4.6e-4 and |spin - spin_rigid| <=
# 5.1e-6 (I |d spin| <= 5e-4 J_n R) at Psi1 = 0.5 (stick) and 5 (slip), mu = 0.3 and 0.1;
# the discretisations of the two contacts differ by this much (at h = 0.05 by up to 2.3e-3
# in e).
STIFF_FRICTION_H = 0.025
STIFF_FRICTION_ATOL = 1e-3
# The disk's mesh: the smallest angle was 22.1-22.7 deg at h = 0.1 ... 0.005.
MIN_ANGLE_DEG = 20.0

SCENE = {"E": 1.07, "nu": 0.28, "rho": 125.0, "disk_mass": 400.0, "speed": 0.0026,
         "width": 4.0, "height": 1.0, "h": 0.1}
DISK = {"disk": "elastic", "disk_E": 107.0, "disk_nu": 0.28}


def run(**kw):
    return impact(**{**SCENE, **DISK, **kw})


# --------------------------------------------------------------------------------- the mesh
@pytest.mark.parametrize("h", [0.1, 0.05, 0.02])
def test_disk_mesh_is_a_mirror_symmetric_graded_disk(h):
    layers = graded_offsets(2.0, h, 0.4, 1.15, 4 * h)
    p, t, boundary = disk_mesh(1.0, layers)
    assert np.allclose(p[:, 0], [0.0, -1.0]) and boundary[0] == 0
    assert np.allclose(np.hypot(*p[:, boundary]), 1.0, atol=1e-14)

    def triangles(points):
        return {frozenset(map(tuple, np.round(points[:, tri].T, 12))) for tri in t.T}

    assert triangles(p) == triangles(p * np.array([[-1.0], [1.0]]))
    assert min_angle_deg(p, t) >= MIN_ANGLE_DEG
    edges = np.concatenate([t[[0, 1]], t[[1, 2]], t[[2, 0]]], axis=1)
    length = np.hypot(*(p[:, edges[0]] - p[:, edges[1]]))
    mid = 0.5 * (p[:, edges[0]] + p[:, edges[1]])
    near = np.hypot(mid[0], mid[1] + 1.0) < 0.3                  # the uniform zone about P
    assert length[near].max() < 1.8 * h and length.max() < 2.5 * 4 * h


def test_disk_model_has_the_mass_and_the_uniform_disks_inertia():
    body = disk_model_for(DiskSpec(400.0, radius=1.0, model="elastic", E=107.0, nu=0.28),
                          FemNumerics(h=0.05))
    assert body.mass.sum() / 2 == pytest.approx(400.0, rel=1e-13)
    # the polygon's sagittae: pi s^2 / 6 at most for chords up to s = 4 h
    assert math.pi * (1 - (4 * 0.05) ** 2 / 6) < body.area < math.pi
    assert body.inertia == pytest.approx(200.0, rel=2e-2)          # M R^2 / 2
    assert abs(body.com[0]) < 1e-14
    ones = np.zeros(body.ndofs)
    ones[body.nodal[0]] = 1.0                                       # a rigid translation
    assert np.abs(body.K @ ones).max() < 1e-10 * abs(body.K).max()


# ---------------------------------------------------------------------------- contact law
def test_one_slave_on_a_segment_is_the_inelastic_collision():
    """A slave of mass m at gap g < 0 over a segment of masses ma, mb at xi: the closed form
    lambda = -g / (dt2 (1/m + (1 - xi)^2/ma + xi^2/mb)), and the gap closes exactly."""
    m, ma, mb, xi, g, dt2 = 0.02, 0.05, 0.03, 0.3, -1e-4, 1e-2
    n, t = np.array([[0.0, 1.0]]), np.array([[1.0, 0.0]])
    ln, lt, c, _ = segment_contact_multipliers(np.array([g]), np.array([0.0]), n, t,
                                               np.array([m]), a=np.array([0]), b=np.array([1]),
                                               xi=np.array([xi]), m_master=np.array([ma, mb]),
                                               dt2=dt2, friction=0.0)
    lam = -g / (dt2 * (1 / m + (1 - xi) ** 2 / ma + xi**2 / mb))
    assert ln[0] == pytest.approx(lam, rel=1e-12) and lt[0] == 0.0
    W = (1 - xi) * c[0] + xi * c[1]
    assert g + dt2 * ln[0] / m - n[0] @ W == pytest.approx(0.0, abs=1e-16)


def test_slaves_sharing_a_master_are_solved_together():
    """Three slaves on two segments (the middle master shared), one of them pulled away: the
    active ones end exactly on the surface, the other gets no force and stays outside."""
    rng = np.random.default_rng(3)
    gap = np.array([-2e-4, -1e-4, 3e-4])
    n = np.tile([0.0, 1.0], (3, 1))
    t = np.tile([1.0, 0.0], (3, 1))
    a, b, xi = np.array([0, 0, 1]), np.array([1, 1, 2]), np.array([0.2, 0.9, 0.5])
    ms, mm = rng.uniform(0.01, 0.03, 3), rng.uniform(0.01, 0.03, 3)
    for mu in (0.0, 0.4):
        slip = np.array([1e-5, -2e-3, 0.0])
        ln, lt, c, _ = segment_contact_multipliers(gap, slip, n, t, ms, a=a, b=b, xi=xi,
                                                   m_master=mm, dt2=1e-2, friction=mu)
        W = (1 - xi)[:, None] * c[a] + xi[:, None] * c[b]
        final = gap + 1e-2 * ln / ms - (W * n).sum(1)
        assert np.all(ln[:2] > 0) and ln[2] == 0.0
        assert np.abs(final[:2]).max() < 1e-15 and final[2] > 0
        assert np.all(np.abs(lt) <= mu * ln * (1 + 1e-12))
        if mu:                                   # the first sticks, the second slides
            stuck = slip[0] + 1e-2 * lt[0] / ms[0] - (W[0] * t[0]).sum()
            assert abs(stuck) < 1e-15 and lt[1] == pytest.approx(0.4 * ln[1], rel=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(3, 12), st.integers(0, 10_000), st.floats(-0.3, 0.3))
def test_slaves_find_their_segment_its_normal_gap_and_slip(nodes, seed, tilt):
    """On a straight master line (tilted by ``tilt``) every nodal normal is the line's own,
    so each slave's normal is it, its tangent ``n x z``, its gap its predicted distance to the
    predicted line, and its slip its own tangential motion less the master point's; its
    segment holds its projection, and a slave farther than the reach is dropped."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1.0, 1.0, nodes)) + np.arange(nodes) * 1e-3
    n_line = np.array([-math.sin(tilt), math.cos(tilt)])
    top = np.column_stack([x, x * math.tan(tilt)])
    shift = rng.normal(0.0, 1e-3, 2)
    pred = top + shift                                     # the line moves rigidly
    s_now = np.column_stack([rng.uniform(x[0], x[-1], 8), rng.uniform(-0.05, 0.2, 8)])
    s_now[:, 1] += s_now[:, 0] * math.tan(tilt)
    s_pred = s_now + rng.normal(0.0, 1e-3, s_now.shape)
    reach = 0.1
    sel, j, xi, n, t, gap, slip = segments(top, pred, s_now, s_pred, np.arange(8), reach)
    want = (s_pred - top[0] - shift) @ n_line
    assert np.array_equal(sel, np.flatnonzero(want < reach))
    t_line = np.array([n_line[1], -n_line[0]])
    assert np.allclose(n, n_line, atol=1e-12) and np.allclose(t, t_line, atol=1e-12)
    assert np.allclose(gap, want[sel], atol=1e-12)
    assert np.allclose(slip, ((s_pred - s_now - shift) @ t_line)[sel], atol=1e-12)
    assert np.all((top[j, 0] <= s_now[sel, 0] + 1e-12) & (s_now[sel, 0] <= top[j + 1, 0]))
    assert np.all((0.0 <= xi) & (xi <= 1.0))


# --------------------------------------------------------------------- the corotational body
@pytest.fixture(scope="module")
def body():
    disk = disk_model_for(DiskSpec(400.0, radius=1.0, model="elastic", E=107.0, nu=0.28),
                          FemNumerics(h=0.1))
    return disk, Corotated(disk, disk.p.T.copy())


def _displacement(disk, theta, shift, strain):
    """The displacement that rotates the disk by ``theta`` about its centre of mass, moves
    it by ``shift`` and adds the field ``strain`` (n, 2)."""
    X = disk.p.T - disk.com
    c, s = math.cos(theta), math.sin(theta)
    moved = X @ np.array([[c, s], [-s, c]]) + strain + disk.com + shift
    u = np.empty(disk.ndofs)
    u[disk.nodal[0]], u[disk.nodal[1]] = (moved - disk.p.T).T
    return u


@settings(max_examples=20, deadline=None)
@given(theta=st.floats(-3.1, 3.1), sx=st.floats(-2, 2), sy=st.floats(-2, 2))
def test_a_rigid_motion_of_the_corotational_disk_costs_nothing(body, theta, sx, sy):
    disk, cor = body
    f, energy = cor.forces(_displacement(disk, theta, (sx, sy), 0.0))
    assert np.abs(f).max() <= 1e-9 * disk.E and abs(energy) <= 1e-12 * disk.E
    assert cor.theta == pytest.approx(theta, abs=1e-12)


@settings(max_examples=10, deadline=None)
@given(theta=st.floats(-3.1, 3.1), seed=st.integers(0, 2**16))
def test_corotational_forces_are_the_energys_gradient_with_no_net_force_or_moment(
        body, theta, seed):
    disk, cor = body
    strain = 1e-3 * np.random.default_rng(seed).standard_normal((disk.p.shape[1], 2))
    u = _displacement(disk, theta, (0.3, -0.2), strain)
    f, energy = cor.forces(u)
    x = disk.p.T + np.column_stack([u[disk.nodal[0]], u[disk.nodal[1]]]) - cor.center
    fx, fy = f[disk.nodal[0]], f[disk.nodal[1]]
    scale = np.abs(f).max()
    assert abs(fx.sum()) <= 1e-11 * scale * len(fx) and abs(fy.sum()) <= 1e-11 * scale * len(fy)
    assert abs((x[:, 0] * fy - x[:, 1] * fx).sum()) <= 1e-11 * scale * len(fx)
    du = 1e-7 * np.random.default_rng(seed + 1).standard_normal(disk.ndofs)
    e_plus, e_minus = cor.forces(u + du)[1], cor.forces(u - du)[1]
    assert (e_plus - e_minus) / 2 == pytest.approx(-(f @ du), rel=1e-5)


def test_the_corotational_force_is_the_linear_one_at_no_rotation(body):
    disk, cor = body
    u = 1e-6 * np.random.default_rng(1).standard_normal(disk.ndofs)
    f, _ = cor.forces(u)
    linear = -(disk.K @ u)
    assert np.abs(f - linear).max() <= 1e-5 * np.abs(linear).max()


# ------------------------------------------------------------------------------- the impact
@pytest.fixture(scope="module")
def normal():
    return run()


def test_normal_frictionless_impact_has_no_tangential_impulse(normal):
    r = normal
    assert r.separated and r.disk_model == "elastic" and 0.9 < r.cor < 1.0
    assert abs(r.J_t) <= MIRROR_RTOL * r.J_n
    assert abs(r.spin_after) * r.disk_inertia <= MIRROR_RTOL * r.J_n * r.radius
    assert r.x_a == pytest.approx(-r.x_c, abs=MIRROR_RTOL * r.radius)   # measured 6e-12
    assert r.disk_share > 0 and r.wall_share > 0                  # the two loss channels


def test_frictionless_energy_balance(normal):
    assert normal.energy_error <= ENERGY_ATOL and normal.dissipated == 0.0
    e = normal.history["energy"]
    assert e[-1] < e[0]                                            # the arrivals: a loss


def test_contact_momentum_balance(normal):
    """The impulse on the disk is minus the one on the wall's nodes, and it is the disk's
    centre of mass's momentum change."""
    h, dt = normal.history, normal.dt
    on_disk = np.array([h["fx"].sum(), h["fy"].sum()]) * dt
    on_wall = np.array([h["wfx"].sum(), h["wfy"].sum()]) * dt
    assert np.abs(on_disk + on_wall).max() <= MOMENTUM_RTOL * normal.J_n
    assert on_disk[1] == pytest.approx(normal.J_n, rel=MOMENTUM_RTOL)
    assert abs(on_disk[0] - normal.J_t) <= MOMENTUM_RTOL * normal.J_n


def test_the_stiff_disk_is_the_rigid_disk(normal):
    stiff = run(disk_E=STIFF_E)
    rigid = impact(**SCENE, disk_inertia=stiff.disk_inertia)
    assert abs(stiff.cor - rigid.cor) <= STIFF_COR_ATOL
    assert stiff.disk_share < normal.disk_share                    # less to ring in
    assert stiff.omega_max_disk > normal.omega_max_disk > normal.omega_max_wall
    assert stiff.dt < normal.dt


@settings(max_examples=3)
@given(psi1=st.floats(0.3, 8.0))
def test_frictionless_oblique_keeps_the_tangential_momentum(psi1):
    r = run(psi1=psi1)
    assert r.separated and r.mu <= FRICTIONLESS_MU_ATOL
    assert r.energy_error <= ENERGY_ATOL


@settings(max_examples=2)
@given(psi1=st.floats(0.5, 5.0), friction=st.sampled_from([0.0, 0.3]))
def test_mirrored_incidence_mirrors_the_impulse(psi1, friction):
    a, b = run(psi1=psi1, friction=friction), run(psi1=-psi1, friction=friction)
    scale = a.J_n
    assert b.J_t == pytest.approx(-a.J_t, abs=MIRROR_RTOL * scale)
    assert b.J_n == pytest.approx(a.J_n, abs=MIRROR_RTOL * scale)
    assert b.spin_after * a.disk_inertia == pytest.approx(
        -a.spin_after * a.disk_inertia, abs=MIRROR_RTOL * scale * a.radius)


@pytest.mark.parametrize("psi1, friction", [(5.0, 0.1), (1.0, 0.3), (3.0, 0.3)])
def test_the_spin_follows_the_contacts_moment(psi1, friction):
    """Angular momentum: the disk's spin after the contact is the contact forces' angular
    impulse about its centre of mass (the test the small-strain disk failed by 8 %, its
    rigid rotation read as a strain); in gross slip the friction ratio in the contact's own
    frame is mu."""
    r = run(psi1=psi1, friction=friction)
    assert r.disk_inertia * r.spin_after == pytest.approx(r.contact_moment, rel=ANGULAR_RTOL)
    assert r.spin_after < 0                                       # friction spins it back
    if psi1 == 5.0:
        assert r.mu_contact == pytest.approx(friction, abs=1e-3)   # gross slip


@pytest.mark.parametrize("ratio", [100.0, 1000.0])
@pytest.mark.parametrize("psi1, friction", [(0.5, 0.3), (5.0, 0.1)])
def test_the_stiff_disk_with_friction_is_the_rigid_disk(ratio, psi1, friction):
    kw = {**SCENE, "h": STIFF_FRICTION_H, "psi1": psi1, "friction": friction}
    stiff = impact(**kw, **{**DISK, "disk_E": ratio * SCENE["E"]})
    rigid = impact(**kw, disk_inertia=stiff.disk_inertia)
    assert abs(stiff.cor - rigid.cor) <= STIFF_FRICTION_ATOL
    assert abs(stiff.mu - rigid.mu) <= STIFF_FRICTION_ATOL
    # the spin as the angular impulse over J_n R: the friction ratio of the moment
    assert abs(stiff.spin_after - rigid.spin_after) * stiff.disk_inertia \
        <= STIFF_FRICTION_ATOL * rigid.J_n * rigid.radius


def test_at_dundurs_beta_zero_friction_leaves_e_alone_as_the_contact_shrinks():
    """A disk of the wall's own E and nu (Dundurs beta = 0): the normal and tangential contact
    problems of two half-planes decouple, so mu cannot move e beyond the contact's finite
    size.  On the 4 x 1 wall at h = 0.025, Psi1 = 1, e(0.3) - e(0) was 1.58e-3 at v = 0.0026
    (a = 0.24 R) and 2.7e-4 at v / 4 (a = 0.105 R; 2.4e-4 at h = 0.0125): it falls about as
    (a / R)^2, the order of the disk's curvature over the contact."""
    kw = {**SCENE, "h": 0.025, "psi1": 1.0, "disk_E": SCENE["E"]}
    gap = {}
    for v in (SCENE["speed"], SCENE["speed"] / 4):
        e0, e3 = (run(**{**kw, "speed": v, "friction": mu}).cor for mu in (0.0, 0.3))
        gap[v] = abs(e3 - e0)
    big, small = gap[SCENE["speed"]], gap[SCENE["speed"] / 4]
    assert small <= 4e-4 and small <= big / 4


def test_friction_work_closes_the_energy_balance():
    r = run(psi1=3.0, friction=0.3)
    assert r.dissipated > 0.1 and r.mu == pytest.approx(0.3, abs=0.01)   # it slides
    assert r.energy_error <= ENERGY_ATOL
    assert r.spin_after < 0                                       # friction spins it back


# ------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize("kwargs,words", [
    ({"disk_E": None}, "needs its material"), ({"disk_nu": None}, "needs its material"),
    ({"disk_E": -1.0}, "disk E"), ({"disk_nu": 1.0}, "disk nu"),
    ({"dt": 1.0}, "stability limit"), ({"disk_reach": 0.0}, "disk_reach"),
])
def test_bad_input_is_one_line(kwargs, words):
    with pytest.raises(ValueError, match=words) as info:
        run(**kwargs)
    assert "\n" not in str(info.value)


def test_dt_limit_is_the_disks():
    r = run(t_max=1.0)
    assert r.dt_limit == pytest.approx(2.0 / r.omega_max_disk)
    assert run(dt=0.999 * r.dt_limit, t_max=1.0).steps > 0
    with pytest.raises(ValueError, match="stability limit"):
        run(dt=1.001 * r.dt_limit, t_max=1.0)


CLI = ["impact", "--E", "1.07", "--nu", "0.28", "--rho", "125", "--disk-mass", "400",
       "--speed", "0.0026", "--width", "4", "--height", "1", "--h", "0.1", "--disk", "elastic"]


@pytest.mark.parametrize("extra", [[], ["--disk-E", "107"], ["--disk-nu", "0.28"],
                                   ["--disk-E", "107", "--disk-nu", "0.28", "--dt", "1"],
                                   ["--disk-E", "107", "--disk-nu", "0.28", "--disk", "jelly"],
                                   ["--disk-E", "107", "--disk-nu", "0.28", "--friction", "-1"]])
def test_cli_bad_input_exits_2_with_one_line(extra, capsys):
    with pytest.raises(SystemExit) as info:
        sys.exit(main(CLI + extra))
    assert info.value.code == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.count("\n") == 1 and "error" in out.err


def test_cli_elastic_summary_and_json(capsys):
    assert main(CLI + ["--disk-E", "107", "--disk-nu", "0.28", "--disk-inertia", "219.7",
                       "--psi1", "1"]) == 0
    out = capsys.readouterr().out
    assert "disk    E=107" in out and "from the given I=219.7" in out and "disk share" in out
    p = subprocess.run([sys.executable, "-m", "fem_reference", *CLI, "--disk-E", "107",
                        "--disk-nu", "0.28", "--json"], capture_output=True, text=True,
                       timeout=300, check=False)
    assert p.returncode == 0, p.stderr
    d = json.loads(p.stdout)
    assert d["disk_model"] == "elastic" and d["disk_E"] == 107.0 and d["disk_dofs"] > 0
    assert {"cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "disk_share",
            "wall_share", "energy_error", "edge_limited", "disk_inertia", "disk_rho"} <= set(d)


def test_the_twin_runs_an_elastic_disk_of_the_disk_lattices_material():
    import contextlib
    import io

    from validation.twin import main as twin_main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = twin_main(["--preset", "tiny", "--v0-over-c-wall", "0.0546", "--psi1", "0",
                          "--band-seeds", "2", "--h", "0.1", "--disk", "elastic", "--json"])
    assert code == 0, err.getvalue()
    r = json.loads(out.getvalue())
    m = r["material"]
    assert m["disk_E"] > 10 * m["E"] and -1 < m["disk_nu"] < 1     # k_disk >> k_wall
    assert m["disk_rho"] == pytest.approx(m["disk_mass"] / (math.pi * m["radius"] ** 2))
    (i,) = r["impacts"]
    assert i["disk_model"] == "elastic" and i["disk_E"] == m["disk_E"]
    assert {"psi1", "cor", "mu", "contact_duration", "h", "dt"} <= set(i)
