"""python -m validation.twin: the FEM twin of a lattice scene, made of the lattice's own
measured constants, one JSON object with an impact per angle, and one-line refusals."""

import contextlib
import io
import json
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from latticeimpact import preset
from latticeimpact.model.scene import LITERAL_SPEED
from validation.cases.twin import twin_material
from validation.twin import main

COARSE = ["--h", "0.05"]      # a coarse mesh: the twin's plumbing, not its convergence


def _run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def test_the_twin_is_made_of_the_lattices_own_constants():
    scene = preset("tiny", speed=LITERAL_SPEED)
    m = twin_material("tiny", band_seeds=2)
    assert m.rho == scene.wall.n / (scene.wall.width * scene.wall.height)
    assert m.disk_mass == scene.disk.n
    # a uniform disk has I = M R^2 / 2; the random lattice's particles reach its edge
    assert 0.45 * m.disk_mass < m.disk_inertia < 0.8 * m.disk_mass
    assert 0.2 < m.nu < 0.35 and m.E > 0                      # central springs: nu2D ~ 0.28


def test_the_twin_prints_one_object_with_an_impact_per_angle():
    code, out, err = _run("--preset", "tiny", "--v0-over-c-wall", "0.0546", "--psi1", "0,2,2",
                          "--band-seeds", "2", "--json", *COARSE)
    assert code == 0, err
    r = json.loads(out)
    assert [i["psi1"] for i in r["impacts"]] == [0.0, 2.0]          # a repeated angle: once
    for i in r["impacts"]:
        assert {"psi1", "cor", "mu", "contact_duration", "h", "dt"} <= set(i)
        assert i["h"] == 0.05 and 0 < i["cor"] < 1.5
    assert r["impacts"][0]["mu"] < 1e-12                            # normal, frictionless
    assert r["material"]["band_seeds"] == 2 and r["speed"] > 0


def test_the_twin_with_friction_gives_a_row_per_coefficient_and_angle():
    code, out, err = _run("--preset", "tiny", "--v0-over-c-wall", "0.0546", "--psi1", "0,2",
                          "--friction", "0,0.3", "--band-seeds", "2", "--json", *COARSE)
    assert code == 0, err
    r = json.loads(out)
    assert r["friction"] == [0.0, 0.3]
    assert [(i["friction"], i["psi1"]) for i in r["impacts"]] == [
        (0.0, 0.0), (0.0, 2.0), (0.3, 0.0), (0.3, 2.0)]
    assert [(q["friction"], q["psi1"]) for q in r["rows"]] == [(0.0, 2.0), (0.3, 2.0)]
    for q in r["rows"]:
        assert q["h"] == 0.05 and q["h_coarse"] == 0.1 and q["delta_gain"] > 0
        assert q["gain"] == pytest.approx(q["cor"] - q["control"], abs=1e-15)
        oblique = next(i for i in r["impacts"] if (i["friction"], i["psi1"]) ==
                       (q["friction"], 2.0))
        assert q["cor"] == oblique["cor"] and q["mu"] == oblique["mu"]
    rough = r["rows"][1]
    assert rough["mu"] > 0.2 and rough["spin"] < 0 and rough["mu_contact"] >= rough["mu"] - 0.05


def test_eq1_without_a_tilt_is_the_control_and_its_residual_the_gain():
    from types import SimpleNamespace

    from validation.cases.twin_friction import measure
    hit = SimpleNamespace(cor=0.93, mu=0.2, x_a=-0.1, x_c=0.1, tan_alpha_surface=0.0,
                          tan_alpha_chord=0.0, mu_contact=0.2, spin_after=-1e-3)
    row = measure(hit, SimpleNamespace(cor=0.91), 2.0, 0.28)
    assert row["eq1_surface"] == pytest.approx(0.91, abs=1e-15)
    assert row["residual_surface"] == pytest.approx(row["gain"], abs=1e-15)
    assert row["tan_alpha_paper"] > 0 > row["tan_alpha_johnson"]       # opposite signs


def test_the_friction_verdicts_count_only_what_exceeds_the_mesh_error():
    from validation.cases.twin_friction import tests
    base = {"disk": "rigid", "regime": "calibrated", "level": 0.3, "psi1": 2.0,
            **{f"residual_{t}": 0.001 for t in ("paper", "johnson", "surface")},
            **{f"delta_residual_{t}": 0.001 for t in ("paper", "johnson", "surface")},
            "tan_alpha_surface": -0.004, "tan_alpha_paper": 0.05, "tan_alpha_johnson": -0.003}
    rows = [{**base, "gain": 0.01, "delta_gain": 0.001, "cor": 1.01, "delta_cor": 0.001},
            {**base, "gain": 0.01, "delta_gain": 0.01, "cor": 0.99, "delta_cor": 0.001}]
    t = tests(rows)
    assert t["gain"].testable and t["gain"].value == 1.0
    assert [q["cor"] for q in t["gain"].detail["exceeds_one_at"]] == [1.01]
    assert t["eq1"].detail["fits"]["paper"]["reduced_chi2"] == pytest.approx(1.0)
    assert t["eq1"].value == 3.0
    tilt = t["eq1"].detail["tilt"]
    assert tilt["johnson"]["same_sign"] == 2 and tilt["paper"]["same_sign"] == 0
    assert tilt["johnson"]["rms_difference"] == pytest.approx(0.001)
    untestable = tests([{**rows[0], "delta_gain": None}])
    assert not untestable["gain"].testable


@pytest.mark.parametrize("bad, word", [
    (["--h", "0"], "h"), (["--h", "5"], "coarse"), (["--dt", "-1"], "dt"),
    (["--friction", "-0.1"], "friction"), (["--friction", "0,,0.3"], "empty"),
    (["--friction", "0.3,"], "empty"), (["--friction", "0:0.3:25"], "at most"),
    (["--friction", "x"], "friction"), (["--friction", "0:1:100"], "friction"),
    (["--friction", "nan"], "friction"), (["--disk", "soft"], "disk"),
    (["--refine", "0"], "refine"), (["--psi1", "x"], "psi1"),
    (["--band-seeds", "1"], "band-seeds"), (["--v0-over-c-wall", "-1"], "v0/c_wall")])
def test_bad_input_exits_2_with_one_line(bad, word):
    argv = ["--preset", "tiny", "--v0-over-c-wall", "0.05", "--psi1", "0", "--band-seeds", "2"]
    for k in range(0, len(bad), 2):                  # the bad value replaces the good one
        if bad[k] in argv:
            argv[argv.index(bad[k]) + 1] = bad[k + 1]
        else:
            argv += bad[k:k + 2]
    code, _, err = _run(*argv)
    assert code == 2 and len(err.strip().splitlines()) == 1 and word in err, err


@given(g0=st.floats(-0.05, 0.05), a=st.floats(-0.5, 0.5), se=st.floats(1e-4, 1e-2))
def test_the_gap_extrapolates_exactly_when_it_is_linear_in_the_spacing(g0, a, se):
    from validation.stats import extrapolate_gap
    spacing = {1: 0.1, 2: 0.05, 4: 0.025}
    out = extrapolate_gap(spacing, {k: (g0 + a * x, se) for k, x in spacing.items()})
    assert out["g0"] == pytest.approx(g0, abs=1e-12)
    # three points, equal se: the intercept's se from the weighted fit's covariance
    x = np.array(list(spacing.values()))
    assert out["g0_se"] == pytest.approx(se * math.sqrt((x**2).sum() / (3 * (x**2).sum()
                                                                      - x.sum()**2)), rel=1e-9)


@given(c=st.floats(0.01, 1.0), p=st.floats(0.3, 2.5))
def test_the_exponent_of_a_power_law_gap_is_recovered(c, p):
    from validation.stats import extrapolate_gap
    spacing = {1: 0.1, 2: 0.05}
    out = extrapolate_gap(spacing, {k: (c * x**p, 1e-3 * c * x**p) for k, x in spacing.items()})
    assert out["exponent"] == pytest.approx(p, rel=1e-9)
    mixed = extrapolate_gap(spacing, {1: (0.01, 1e-3), 2: (-0.01, 1e-3)})
    assert mixed["exponent"] is None and mixed["g0"] is not None     # no sign, no power law


def test_the_calibrated_speed_is_read_off_the_fast_root():
    from validation.cases.continuum import crossing
    curve = [{"v0_over_c_wall": x, "cor": e} for x, e in
             ((0.004, 0.93), (0.008, 0.96), (0.016, 0.97), (0.032, 0.94))]
    x = crossing(curve)            # between 0.016 and 0.032, linear in log v
    assert 0.016 < x < 0.032 and x == pytest.approx(0.016 * 2 ** (2 / 3), rel=1e-12)
    assert crossing([{"v0_over_c_wall": 0.01, "cor": 0.9}, {"v0_over_c_wall": 0.02,
                                                                "cor": 0.91}]) is None


def test_the_convergence_verdict_follows_the_model_that_fits():
    from validation.stats import converged, extrapolate_gap
    spacing = {1: 0.1, 2: 0.05, 4: 0.025}
    root = {k: (0.1 * x**0.5, 1e-4) for k, x in spacing.items()}        # falls as sqrt(l)
    assert converged(extrapolate_gap(spacing, root)) == "converges"
    floor = {k: (0.01 + 0.2 * x, 1e-4) for k, x in spacing.items()}     # levels off at 0.01
    assert converged(extrapolate_gap(spacing, floor)) == "elsewhere"
    two = extrapolate_gap({1: 0.1, 2: 0.05}, {1: (0.03, 1e-3), 2: (0.02, 1e-3)})
    assert converged(two) is None and two["dof"] == 0       # two refinements cannot tell


def test_a_deeper_wall_keeps_more_of_the_impact():
    from types import SimpleNamespace

    from validation.cases.continuum import wall_size_text
    from validation.cases.twin import c_wall, wall_size_scan
    m = twin_material("tiny", band_seeds=2)
    rows = wall_size_scan(m, [0.05], [(m.width, m.height), (2 * m.width, 2 * m.height)], 0.05,
                          c_wall(m))
    small, deep = rows
    assert deep["wall_share"] > small["wall_share"] and deep["cor"] < small["cor"]
    html = wall_size_text(SimpleNamespace(fem={"wall_size": rows, "h": 0.05,
                                           "material": m.to_dict()}))
    assert "e(0) against its wall's size" in html and f"{deep['cor']:.3g}" in html


def test_a_stored_fem_impact_is_read_back_not_run_again(tmp_path):
    from unittest import mock

    from validation.cases import twin
    m = twin_material("tiny", band_seeds=2)
    speed = 0.0546 * twin.c_wall(m)
    first = twin.twin_impacts(m, speed, [0.0, 2.0], friction=0.1, h=0.05,
                              store=tmp_path / "fem")
    with mock.patch.object(twin, "fem_impact", side_effect=AssertionError("ran again")):
        again = twin.twin_impacts(m, speed, [0.0, 2.0], friction=0.1, h=0.05,
                                  store=tmp_path / "fem")
    assert [a.to_dict() for a in again] == [f.to_dict() for f in first]
    other = twin.twin_impacts(m, speed, [2.0], friction=0.2, h=0.05, store=tmp_path / "fem")
    assert other[0].mu != first[1].mu                    # another input is another impact
    assert len((tmp_path / "fem" / "results.jsonl").read_text().splitlines()) == 3
