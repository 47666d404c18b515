"""The LAMMPS export (no LAMMPS needed) and, where LAMMPS is importable, the cross-check."""

import json
import subprocess
import sys

import numpy as np
import pytest

from latticeimpact import Numerics, build_system, preset
from latticeimpact.interop.lammps import TABLE_POINTS, atom_types, export
from latticeimpact.model.scene import LITERAL_SPEED, speed_for


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "latticeimpact", *args], capture_output=True,
                          text=True)


def test_the_export_holds_the_scene_exactly(tmp_path):
    scene = preset("tiny", speed=speed_for("tiny", 0.1), angle_deg=30.0)
    info = export(scene, Numerics(integrator="verlet"), tmp_path)
    system = build_system(scene)
    data = (tmp_path / "data.impact").read_text()
    assert f"{system.n} atoms" in data and f"{len(system.bi)} bonds" in data
    atoms = data.split("Atoms # bond")[1].split("Velocities")[0].split()
    atoms = np.array(atoms, dtype=float).reshape(-1, 6)
    np.testing.assert_array_equal(atoms[:, 3:5], system.pos0)       # repr round-trips
    np.testing.assert_array_equal(atoms[:, 2].astype(int), atom_types(system))
    coeffs = data.split("Bond Coeffs # class2")[1].split("Atoms")[0].split()
    coeffs = np.array(coeffs, dtype=float).reshape(-1, 5)
    np.testing.assert_array_equal(coeffs[:, 1], system.rest)
    np.testing.assert_array_equal(coeffs[:, 2], system.ka / 2)
    np.testing.assert_array_equal(coeffs[:, 4], system.kb / 4)
    script = (tmp_path / "in.impact").read_text()
    assert f"timestep {info['dt']!r}" in script and "fix step mobile nve" in script
    table = (tmp_path / "contact.table").read_text().splitlines()
    assert sum(1 for line in table if line[:1].isdigit()) == TABLE_POINTS


def test_only_central_springs_and_verlet_are_exported(tmp_path):
    for extra in (["--integrator", "pefrl"], ["--angular-ratio", "0.1"]):
        p = _cli("export", "--preset", "tiny", "--out", str(tmp_path / "x" / "run"), *extra)
        assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
        assert not (tmp_path / "x").exists()          # refused before anything is written
    p = _cli("export", "--preset", "tiny", "--out", str(tmp_path / "y"), "--json")
    assert p.returncode == 0
    assert set(json.loads(p.stdout)["files"]) == {"data.impact", "contact.table", "in.impact"}


def test_the_rigid_disk_is_one_lammps_body_without_bonds(tmp_path):
    scene = preset("tiny", disk_model="rigid", speed=LITERAL_SPEED)
    info = export(scene, Numerics(integrator="verlet"), tmp_path)
    system = build_system(scene)
    script = (tmp_path / "in.impact").read_text()
    assert "fix body disk rigid/nve single" in script and "fix step wmobile nve" in script
    assert "fix step mobile nve" not in script
    assert info["bonds"] == len(system.bi) and np.all(system.bi >= system.nd)


def test_the_bare_timing_input_has_no_per_step_work(tmp_path):
    """Known stop step, no compute, thermo only at the ends, no halt: LAMMPS timed bare."""
    scene = preset("tiny", speed=LITERAL_SPEED)
    export(scene, Numerics(integrator="verlet"), tmp_path, bare_steps=123)
    script = (tmp_path / "in.impact").read_text()
    assert "run 123" in script and "thermo 0" in script
    for word in ("compute", "fix stop", "fix cfirst", "halt", "atom_modify sort"):
        assert word not in script, word


def _lammps():
    from latticeimpact.interop.lammps import lammps_module
    return lammps_module()


@pytest.mark.skipif(_lammps() is None, reason="LAMMPS's Python module is not installed "
                                               "(pip install -e '.[lammps]')")
@pytest.mark.parametrize("psi1", [0.0, 2.0])
def test_lammps_runs_the_export_to_the_same_impact(psi1):
    import math

    from validation.against_lammps import TOLERANCE, compare
    r = compare(preset("tiny", speed=speed_for("tiny", 0.1),
                       angle_deg=math.degrees(math.atan(psi1))))
    assert r["deterministic"] and r["agree"], r
    assert r["lammps"]["steps"] == r["latticeimpact"]["steps"]
    assert r["difference"]["cor"] < TOLERANCE
    assert r["difference"]["contact_duration"] < 1e-9


@pytest.mark.skipif(_lammps() is None, reason="LAMMPS's Python module is not installed "
                                               "(pip install -e '.[lammps]')")
def test_lammps_rigid_body_runs_the_same_rigid_impact(tmp_path):
    """fix rigid/nve is not this project's rigid drift (it integrates quaternions), so the
    two agree to the step's error, not to round-off: measured 2e-12 at kuninaka2004 K = 1."""
    from latticeimpact.interop.lammps import run_lammps
    from latticeimpact.runs.simulate import bound_dt, run_impact
    scene = preset("tiny", disk_model="rigid", angle_deg=30.0, speed=LITERAL_SPEED)
    # at the contact's energy bound: this project's planned step (0.82 of the springs' limit)
    # is beyond what fix rigid/nve keeps stable on this coarse preset
    numerics = Numerics(integrator="verlet", dt=bound_dt(build_system(scene), Numerics()))
    ours = run_impact(scene, numerics)
    export(scene, numerics, tmp_path / "lean", lean=True)      # the bench's scans' export
    lean = run_lammps(tmp_path / "lean")
    assert lean["status"] == "separated" and lean["steps"] == ours.steps
    export(scene, numerics, tmp_path)
    r = run_lammps(tmp_path)
    assert r["status"] == "separated" and r["steps"] == ours.steps
    assert r["cor"] == pytest.approx(ours.cor, abs=1e-8)
    assert r["mu"] == pytest.approx(ours.mu, rel=1e-6)
