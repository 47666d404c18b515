"""What a newcomer meets first: physicist's parameters, warnings in the JSON, punch-through,
bad paths, a huge sweep and Ctrl-C."""

import json
import math
import os
import signal
import subprocess
import sys
import time

import pytest

from latticeimpact import Numerics, run_impact
from latticeimpact.model.scene import REGIMES, speed_for


def _run(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "latticeimpact", *args], capture_output=True,
                          text=True, timeout=timeout)


def _one_line_error(p, *words):
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in p.stderr, p.stderr
    for w in words:
        assert w in lines[0], lines[0]


def test_psi1_and_v0_over_c_wall_are_the_angle_and_speed_a_physicist_gives():
    p = _run("impact", "--preset", "tiny", "--psi1", "2", "--v0-over-c-wall", "0.1",
             "--wall-ratio", "0.02", "--dt", "4e-3", "--json")
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["angle_deg"] == pytest.approx(math.degrees(math.atan(2.0)), rel=1e-12)
    assert r["speed"] == pytest.approx(speed_for("tiny", 0.1, wall_ratio=0.02), rel=1e-12)
    assert r["v0_over_c_wall"] == pytest.approx(0.1, rel=0.02)     # this lattice's own c_wall
    assert r["k_wall_over_k_disk"] == pytest.approx(0.02)
    assert r["warnings"] == []


def test_bad_physical_parameters_exit_2_with_one_line():
    _one_line_error(_run("impact", "--preset", "tiny", "--psi1", "-1"), "psi1")
    _one_line_error(_run("impact", "--preset", "tiny", "--v0-over-c-wall", "0"), "v0/c_wall")
    _one_line_error(_run("impact", "--preset", "tiny", "--regime", "nope"), "regime")
    _one_line_error(_run("impact", "--preset", "tiny", "--wall-ratio", "-2"), "wall_ratio")
    _one_line_error(_run("sweep", "--preset", "tiny", "--psi1", "0,x", "--out", "/tmp/x"),
                    "psi1")
    _one_line_error(_run("impact", "--preset", "tiny", "--dt", "5"), "--force-dt")


def test_every_capped_impact_says_so_in_its_warnings(tiny):
    r = run_impact(tiny, Numerics(dt=2e-3, t_max=20.0))
    assert r.warnings == ["time_cap"] and r.to_dict()["warnings"] == ["time_cap"]


def test_a_disk_that_goes_through_the_wall_is_stopped_and_flagged(tiny):
    """At 5 c the tiny disk passes through its 2R wall; it is stopped a radius below the
    wall's bottom, flagged, and has no COR (it used to be reported as sliding off)."""
    r = run_impact(tiny.replaced(speed=5.0), Numerics(allow_unstable=True, energy_bound=1e9))
    assert r.punched_through and not r.slid_off and not r.separated
    assert r.cor is None and r.warnings == ["punched_through"]
    assert r.penetration_max >= tiny.wall.height + tiny.disk.radius - 0.1


@pytest.mark.parametrize("args", [
    ["impact", "--preset", "tiny", "--save", "/proc/nope"],
    ["sweep", "--preset", "tiny", "--angles", "0", "--out", "/etc/passwd/x"],
    ["calibrate", "--preset", "tiny", "--out", "/etc/passwd/x"],
])
def test_unwritable_paths_exit_2_with_one_line_before_any_work(args):
    t = time.perf_counter()
    p = _run(*args)
    _one_line_error(p, "not a writable directory")
    assert time.perf_counter() - t < 30                        # nothing was simulated


def test_a_huge_sweep_is_refused_at_once(tmp_path):
    p = _run("sweep", "--preset", "tiny", "--angles", "0", "--samples", "1000000000", "--out",
             str(tmp_path / "s"), timeout=60)
    _one_line_error(p, "exceeds the limit")


def test_ctrl_c_on_a_sweep_prints_one_line_and_the_sweep_resumes(tmp_path):
    out = tmp_path / "s"
    cmd = [sys.executable, "-m", "latticeimpact", "sweep", "--preset", "tiny", "--angles",
           "0,25,50", "--samples", "6", "--out", str(out), "--dt", "4e-3", "--workers", "2",
           "--speed", "0.1"]      # the paper's literal speed: impacts long enough to interrupt,
    # and 18 of them: on a loaded machine the rest cannot all finish before the signal lands
    # as from a terminal: Ctrl-C not ignored, whatever this test process inherited (a process
    # started with SIGINT ignored keeps ignoring it, and Python then never raises
    # KeyboardInterrupt: a suite run from such a process would fail here)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert proc.poll() is None
    jsonl = out / "results.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline and not (jsonl.exists() and jsonl.read_text().count("\n")):
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 130
    last = [line for line in err.splitlines() if line.strip()][-1]
    assert "Traceback" not in err and last.startswith("interrupted: ")
    assert "resume with: python -m latticeimpact sweep" in last
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0
    assert len(jsonl.read_text().splitlines()) == 18


@pytest.mark.slow
def test_with_no_speed_given_an_impact_runs_at_the_calibrated_regime():
    p = _run("impact", "--preset", "kuninaka2004", "--disk", "rigid", "--json")
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["speed_from"] == "default" and r["regime"] == "calibrated"
    assert "calibration" in r["regime_provenance"]
    assert r["v0_over_c_wall"] == pytest.approx(0.0262, abs=1e-4)   # this lattice's own c_wall


def test_every_preset_has_a_calibrated_regime_and_speed_0_1_is_the_literal_reading():
    from latticeimpact.model.scene import PRESET_SIZES
    for name in PRESET_SIZES:
        regime = REGIMES[name]["calibrated"]
        assert regime.ci[0] < regime.v0_over_c_wall < regime.ci[1]
        assert "calibrate --preset " + name in regime.provenance
    p = _run("impact", "--preset", "tiny", "--speed", "0.1", "--json")
    r = json.loads(p.stdout)
    assert r["speed"] == 0.1 and r["speed_from"] == "--speed" and r["regime"] is None
    p = _run("impact", "--preset", "small", "--psi1", "1", "--json")
    r = json.loads(p.stdout)
    assert r["regime"] == "calibrated" and r["v0_over_c_wall"] == pytest.approx(0.0421, rel=0.02)


@pytest.mark.parametrize("options", [{}, {"wall_ratio": 0.02}, {"refine": 2},
                                     {"disk_model": "rigid", "angle_deg": 30.0}])
def test_a_preset_in_python_runs_at_the_calibrated_regime_as_the_commands_do(options):
    """``preset()`` without a speed is the commands' default: the calibrated regime, as
    v0/c_wall of the scene's own wall (the same number as ``speed_for``)."""
    from latticeimpact import preset
    from latticeimpact.model.scene import LITERAL_SPEED, speed_for
    scene = preset("kuninaka2004", **options)
    scene_options = {k: v for k, v in options.items() if k in ("wall_ratio", "refine")}
    assert scene.impact.speed == speed_for("kuninaka2004", regime="calibrated",
                                           **scene_options)
    c_wall = scene.units.c_wall(scene.wall.material.ka, scene.wall.material.mass)
    assert scene.impact.speed / c_wall == pytest.approx(
        REGIMES["kuninaka2004"]["calibrated"].v0_over_c_wall, rel=1e-12)
    assert scene.v0_over_c_wall == pytest.approx(0.0262, abs=5e-5)
    if not options:
        assert round(scene.impact.speed / c_wall, 4) == 0.0262
    assert preset("kuninaka2004", speed=LITERAL_SPEED, **options).impact.speed == 0.1


def test_the_help_says_the_default_speed():
    p = _run("impact", "--help")
    assert "default: the preset's calibrated regime" in " ".join(p.stdout.split())


def test_saved_paths_and_band_output_read_cleanly(tmp_path):
    p = _run("impact", "--preset", "tiny", "--save", str(tmp_path / "run") + "/",
             "--frame-dt", "100")
    assert p.returncode == 0, p.stderr
    assert f"{tmp_path / 'run'}/trajectory.pvd" in p.stdout and "//" not in p.stdout
    p = _run("band", "--body", "disk", "--preset", "tiny", "--seeds", "2")
    assert p.returncode == 0 and "mean +- sd over the 2 seeds" in p.stdout


def test_the_console_script_runs():
    script = os.path.join(os.path.dirname(sys.executable), "latticeimpact")
    p = subprocess.run([script, "--help"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "impact" in p.stdout


def test_a_variant_scene_at_the_default_speed_says_whose_calibration_it_is():
    p = _run("impact", "--preset", "tiny", "--wall-ratio", "0.02", "--json")
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    assert r["speed_from"] == "default" and r["regime_of_this_scene"] is False
    assert "preset tiny's calibrated regime" in r["regime_provenance"]
    assert "preset's own scene" in r["regime_provenance"]
    assert "wall_ratio=0.02" in r["regime_provenance"]
    assert "latticeimpact calibrate --preset tiny --wall-ratio 0.02" in r["regime_note"]
    p = _run("impact", "--preset", "tiny", "--json")
    r = json.loads(p.stdout)
    assert r["regime_of_this_scene"] is True and r["regime_note"] is None


def _calibration_file(directory, v0_over_c_wall, **options):
    directory.mkdir(parents=True)
    (directory / "calibration.json").write_text(json.dumps({
        "preset": "tiny", "target_cor": 0.95, "samples": 4, "seed": 2004,
        "v0_over_c_wall": v0_over_c_wall, "v0_over_c_disk": 0.0, "ci": [0.05, 0.07],
        "slope_per_log_speed": -0.03, "points": [], "disk": "elastic", "options": options}))


def test_a_stored_calibration_of_the_scene_is_offered_and_used(tmp_path):
    _calibration_file(tmp_path / "calibration", 0.06, wall_ratio=0.02)

    def run(*args):
        return subprocess.run([sys.executable, "-m", "latticeimpact", "impact", "--preset",
                               "tiny", *args], capture_output=True, text=True, cwd=tmp_path,
                              timeout=600)

    r = json.loads(run("--wall-ratio", "0.02", "--json").stdout)
    assert "--calibration calibration/calibration.json" in r["regime_note"]
    r = json.loads(run("--wall-ratio", "0.02", "--calibration", "calibration", "--json").stdout)
    assert r["speed_from"] == "--calibration" and r["regime_of_this_scene"] is True
    assert r["v0_over_c_wall"] == pytest.approx(0.06, rel=0.02)   # this lattice's own c_wall
    assert "this scene's own calibration" in r["regime_provenance"]
    p = run("--calibration", "calibration")                  # of wall_ratio 0.02, not 0.01
    _one_line_error(p, "is of tiny (elastic disk, wall_ratio=0.02), not of this scene")
    p = run("--calibration", "nowhere")
    _one_line_error(p, "no such file")


def test_the_slow_root_is_a_regime_of_its_own():
    p = _run("impact", "--regime", "slow", "--psi1", "0", "--json")
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout)
    slow = REGIMES["kuninaka2004"]["slow"]
    assert r["regime"] == "slow" and "slow root" in r["regime_provenance"]
    assert r["v0_over_c_wall"] == pytest.approx(slow.v0_over_c_wall, rel=1e-3)   # own c_wall
    assert slow.v0_over_c_wall < 0.5 * REGIMES["kuninaka2004"]["calibrated"].v0_over_c_wall
    p = _run("impact", "--regime", "slow", "--disk", "rigid", "--psi1", "0", "--json")
    assert p.returncode == 0, p.stderr
    assert "--start 0.0039" in json.loads(p.stdout)["regime_note"]     # the slow root's start
    _one_line_error(_run("impact", "--regime", ""), "empty")
