"""python -m validation.continuum: the FEM twin of a lattice scene, made of the lattice's own
measured constants, one JSON object with an impact per angle, and one-line refusals."""

import contextlib
import io
import json

import pytest

from latticeimpact import preset
from validation.cases.continuum import twin_material
from validation.continuum import main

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
    scene = preset("tiny")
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


@pytest.mark.parametrize("bad, word", [
    (["--h", "0"], "h"), (["--h", "5"], "coarse"), (["--dt", "-1"], "dt"),
    (["--friction", "-0.1"], "friction"), (["--disk", "soft"], "disk"),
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
