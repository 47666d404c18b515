"""The command line: JSON output, saving, exit codes and one-line errors."""

import json
import subprocess
import sys

import meshio
import numpy as np
import pytest

REQUIRED = {"cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "x_a", "x_c",
            "tan_alpha_lattice", "energy_error", "separated", "steps", "dt", "integrator",
            "preset", "seed", "wall_time_s", "v0_over_c_disk", "v0_over_c_wall",
            "k_wall_over_k_disk"}


def _run(*args):
    return subprocess.run([sys.executable, "-m", "latticeimpact", *args], capture_output=True,
                          text=True, timeout=600)


def test_json_is_exactly_one_object_with_the_required_keys():
    p = _run("impact", "--preset", "tiny", "--angle", "30", "--dt", "2e-3", "--json",
             "--integrator", "pefrl")
    assert p.returncode == 0, p.stderr
    obj = json.loads(p.stdout)                     # fails if stdout holds anything else
    assert REQUIRED <= set(obj)
    assert obj["integrator"] == "pefrl" and obj["preset"] == "tiny" and obj["separated"]


def test_save_writes_a_paraview_series_and_histories(tmp_path):
    out = tmp_path / "run"
    p = _run("impact", "--preset", "tiny", "--dt", "2e-3", "--save", str(out),
             "--frame-dt", "20")
    assert p.returncode == 0, p.stderr
    assert "e=" in p.stdout                          # the readable summary
    frames = sorted((out / "frames").glob("*.vtu"))
    assert len(frames) >= 3
    assert (out / "trajectory.pvd").read_text().count("<DataSet") == len(frames)
    mesh = meshio.read(frames[-1])
    assert mesh.points.shape == (240, 3)
    assert mesh.point_data["velocity"].shape == (240, 3)
    assert len(mesh.cells_dict["line"]) > 400
    hist = np.genfromtxt(out / "history.csv", delimiter=",", names=True)
    assert {"t", "vy", "fy", "e_total"} <= set(hist.dtype.names)
    assert json.loads((out / "result.json").read_text())["separated"] is True


@pytest.mark.parametrize("args,name", [
    (["--angle", "90"], "angle"), (["--angle", "nan"], "angle"), (["--speed", "-1"], "speed"),
    (["--speed", "0"], "speed"), (["--preset", "nope"], "preset"),
    (["--integrator", "euler"], "integrator"), (["--dt", "0"], "dt"),
    (["--dt", "1.0"], "dt"), (["--seed", "-3"], "seed"), (["--angle", "abc"], "angle"),
    (["--record-dt", "0"], "record_dt"), (["--record-dt", "-1"], "record_dt"),
])
def test_bad_input_exits_2_with_one_line(args, name):
    p = _run("impact", "--preset", "tiny", *args)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and "Traceback" not in p.stderr
    assert p.stdout == ""


def test_record_dt_keeps_a_rigid_disks_every_record_and_changes_no_result(tmp_path):
    """A rigid disk keeps one record per about 4 R/c by default; --record-dt 0.5 keeps them
    all (a finer history.csv), with the same e."""
    rows, cor = {}, {}
    for name, extra in (("thinned", []), ("every", ["--record-dt", "0.5"])):
        out = tmp_path / name
        p = _run("impact", "--preset", "tiny", "--disk", "rigid", "--save", str(out),
                 "--frame-dt", "50", *extra)
        assert p.returncode == 0, p.stderr
        rows[name] = len(np.genfromtxt(out / "history.csv", delimiter=",", names=True))
        cor[name] = json.loads((out / "result.json").read_text())["cor"]
    assert rows["every"] > 1.5 * rows["thinned"] and cor["every"] == cor["thinned"]


def test_divergence_exits_3_with_one_line():
    p = _run("impact", "--preset", "tiny", "--dt", "0.5", "--force-dt", "--json")
    assert p.returncode == 3
    assert len(p.stderr.strip().splitlines()) == 1 and "diverged at step" in p.stderr
    assert p.stdout == ""


def _module(mod, *args):
    return subprocess.run([sys.executable, "-m", mod, *args], capture_output=True, text=True,
                          timeout=600)


def test_fem_tilt_json_and_vtu(tmp_path):
    out = tmp_path / "tilt.vtu"
    p = _module("fem_reference", "tilt", "--nu", "0.28", "--mu", "0.3", "--load", "0.05",
                "--resolution", "20", "--json", "--save", str(out))
    assert p.returncode == 0, p.stderr
    obj = json.loads(p.stdout)
    assert {"x_a", "x_c", "contact_length", "load", "tan_alpha_linear", "tan_alpha_geometric",
            "tan_alpha_johnson", "tan_alpha_paper", "dofs", "solve_time_s"} <= set(obj)
    mesh = meshio.read(out)
    assert mesh.point_data["displacement"].shape[1] == 3 and "stress_xx" in mesh.cell_data


@pytest.mark.parametrize("where", ["nodir/t.vtu", "t.txt", ".", ""])
def test_fem_tilt_refuses_an_unwritable_save_path_before_the_solve(tmp_path, where):
    target = str(tmp_path / where) if where else ""
    p = _module("fem_reference", "tilt", "--nu", "0.28", "--mu", "0.3", "--load", "0.05",
                "--save", target)
    assert p.returncode == 2 and p.stdout == "" and p.stderr.count("\n") == 1
    assert "--save" in p.stderr and "Traceback" not in p.stderr
    assert sorted(x.name for x in tmp_path.iterdir()) == []          # nothing written


@pytest.mark.parametrize("module, argv", [
    ("latticeimpact", ["impact", "--foo"]),
    ("fem_reference", ["tilt", "--nu", "0.28", "--mu", "0.3", "--load", "0.05", "--foo"])])
def test_an_unknown_option_is_named_with_its_subcommand(module, argv):
    p = _module(module, *argv)
    assert p.returncode == 2 and p.stderr.count("\n") == 1
    assert f"{module} {argv[0]}: error: unrecognized arguments: --foo" in p.stderr


def test_fem_band_and_lattice_band_json():
    p = _module("fem_reference", "band", "--nu", "0.3", "--grips", "sliding", "--json")
    assert p.returncode == 0, p.stderr
    assert {"nu_gauge", "nu_average", "E"} <= set(json.loads(p.stdout))
    p = _run("band", "--body", "wall", "--preset", "small", "--seeds", "3", "--json")
    assert p.returncode == 0, p.stderr
    assert {"nu_mean", "nu_sd", "E_mean", "E_sd"} <= set(json.loads(p.stdout))


@pytest.mark.parametrize("args,name", [
    (["tilt", "--nu", "1.5", "--mu", "0.1", "--load", "0.05"], "nu"),
    (["tilt", "--nu", "0.2", "--mu", "-0.1", "--load", "0.05"], "mu"),
    (["tilt", "--nu", "0.2", "--mu", "0.1", "--load", "-1"], "load"),
    (["tilt", "--nu", "0.2", "--mu", "0.1", "--indent", "0.05", "--resolution", "1"], "coarse"),
    (["band", "--nu", "0.2", "--grips", "glued"], "grips"),
])
def test_fem_bad_input_exits_2_with_one_line(args, name):
    p = _module("fem_reference", *args)
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0] and "Traceback" not in p.stderr


def test_unreachable_dask_scheduler_exits_4_with_one_line(tmp_path):
    pytest.importorskip("distributed")
    p = _run("sweep", "--preset", "tiny", "--angles", "0", "--samples", "1", "--out",
             str(tmp_path / "s"), "--scheduler", "tcp://127.0.0.1:9")
    assert p.returncode == 4
    lines = p.stderr.strip().splitlines()
    assert "cannot reach the Dask scheduler" in lines[-1] and "Traceback" not in p.stderr
    assert "the connection was refused" in lines[-1]      # at once, not after the timeout


def test_a_supersonic_impact_says_so():
    """Five times the wall's sound speed runs (the disk goes through the wall) and the text
    says that the impact is supersonic; the calibrated default does not."""
    fast = _run("impact", "--preset", "tiny", "--v0-over-c-wall", "5")
    assert fast.returncode == 0 and "supersonic" in fast.stdout
    assert "supersonic" not in _run("impact", "--preset", "tiny").stdout
