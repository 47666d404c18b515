"""The bench command runs (its numbers are measurements, not asserted), on the tiny preset."""

import pytest

import latticeimpact.runs.bench as bench
from latticeimpact.runs.bench import impact_costs, run_bench, summary
from latticeimpact.model.scene import LITERAL_SPEED


@pytest.fixture(autouse=True)
def short_rounds(monkeypatch):
    """A resolution's rounds fill 1 s here, not the bench's 20."""
    monkeypatch.setattr(bench, "MIN_TIMED_S", 1.0)


def test_bench_measures_the_kernels_and_the_steps():
    r = run_bench("tiny", repeats=1, impact=False, compile_times=False)
    assert r["force_eval_us"] > 0 and set(r["step_us"]) == set(r["force_evaluations_per_step"])
    assert "force" in summary(r)


def test_bench_times_one_impact_three_ways_with_their_cor_errors():
    r = impact_costs("tiny", v0_over_c_wall=0.1, repeats=1)
    for name in ("default", "rigid", "pefrl_old_default"):
        d = r[name]
        assert {"loop_s", "total_s", "steps", "dt", "integrator", "cor_error"} <= set(d)
        assert d["loop_s"] > 0 and d["total_s"] >= d["loop_s"] * 0.5
    assert r["default"]["integrator"] == "verlet" and r["rigid"]["disk"] == "rigid"
    assert r["default"]["cor_error"] < 1e-4 and r["pefrl_old_default"]["cor_error"] < 1e-4
    assert abs(r["rigid"]["cor_minus_elastic"]) < 0.01


def test_bench_times_each_resolution_with_its_loop_and_force_apart():
    r = run_bench("tiny", repeats=1, impact=False, compile_times=False, resolutions=(1, 2))
    rows = r["resolutions"]
    assert [(q["refine"], q["disk"]) for q in rows] == [
        (1, "elastic"), (1, "rigid"), (2, "elastic"), (2, "rigid")]
    for q in rows:
        assert q["loop_ns_per_bond_step"] > 0 and q["force_ns_per_bond"] > 0
        assert q["build_s"] > 0 and q["omega_max_s"] > 0 and q["steps"] > 0
        assert 0 < q["loop_s"] < q["run_s"] and q["run_setup_s"] > 0
        assert q["run_over_force"] > q["loop_over_force"]
    assert rows[2]["particles"] == 4 * rows[0]["particles"]
    assert "ns per bond-step" in summary(r) and "set-up and end" in summary(r)


def test_a_trajectory_times_the_drivers_steps_alone():
    """``Trajectory.loop_s`` is the time inside the driver's steps: more than nothing, less
    than the whole call, and it grows with the steps (chunked runs add their chunks)."""
    import time
    from latticeimpact import integrate
    from latticeimpact.model.numerics import Numerics
    from latticeimpact.model.scene import preset
    from latticeimpact.model.system import build_system
    system = build_system(preset("tiny", speed=LITERAL_SPEED))
    num = Numerics(dt=4e-3, t_max=2.0).resolved(system)
    t = time.perf_counter()
    short = integrate(system, num, 50, stop_on_separation=False)
    whole = time.perf_counter() - t
    assert 0 < short.loop_s < whole
    long = integrate(system, num, 500, stop_on_separation=False, frame_dt=0.2)
    assert long.steps == 500 and long.loop_s > short.loop_s


def test_the_stable_step_scan_brackets_the_threshold_from_either_side():
    """The scan behind both codes' largest stable dt: from 1 up where 1 is stable, halving
    down where it is not, then bisection to the resolution."""
    from latticeimpact.runs.bench import largest_stable_factor
    for threshold in (1.37, 1.0, 0.3):
        tried = []

        def separated(f):
            tried.append(f)
            return f <= threshold

        found = largest_stable_factor(separated, resolution=0.01)
        assert found <= threshold < found * 1.0101
        assert len(tried) < 30
    with pytest.raises(ValueError, match="diverged at every step"):
        largest_stable_factor(lambda f: False, who="LAMMPS")


def test_this_codes_largest_stable_step_separates_and_a_step_above_does_not():
    from latticeimpact import Numerics, build_system, preset, run_impact
    from latticeimpact.model.numerics import dt_limit
    from latticeimpact.runs.bench import own_stable_dt
    from latticeimpact.runs.simulate import DivergenceError
    scene = preset("tiny", speed=LITERAL_SPEED)
    limit = dt_limit(build_system(scene), "verlet")
    best, scan = own_stable_dt(scene, limit, resolution=0.02)
    assert best["dt"] >= 0.9 * limit and best["steps"] > 0 and best["cor"] > 0
    assert any(run["status"] != "separated" for run in scan)
    above = min(run["dt"] for run in scan if run["status"] != "separated")
    assert above > best["dt"]
    try:
        r = run_impact(scene, Numerics(integrator="verlet", dt=above, allow_unstable=True))
        assert not r.separated
    except DivergenceError:
        pass


def test_against_lammps_refuses_no_refinement_and_an_unknown_preset_in_one_line():
    """Before any progress bar or LAMMPS check: the same one line with or without LAMMPS."""
    import subprocess
    import sys
    for args, message in ((["--resolutions", ""], "needs at least one refinement"),
                          (["--preset", "nosuch"], "unknown preset 'nosuch'")):
        p = subprocess.run([sys.executable, "-m", "latticeimpact", "bench", "--against",
                            "lammps", *args], capture_output=True, text=True, timeout=300)
        assert p.returncode == 2 and p.stdout == ""
        assert message in p.stderr and len(p.stderr.strip().splitlines()) == 1, p.stderr


def test_resolutions_are_distinct_integers_and_a_bad_one_is_named():
    """``--resolutions``: '' is none; an empty entry, a K below 1 or a K twice is refused by
    name (``1,,2`` and ``,`` used to pass silently, ``1,1`` to time K = 1 twice)."""
    from latticeimpact.cli.bench import parse_resolutions
    assert parse_resolutions("1,2,4") == (1, 2, 4) and parse_resolutions(" 2 ") == (2,)
    assert parse_resolutions("") == ()
    for text, message in (("1,,2", "list of integers"), (",", "list of integers"),
                          ("abc", "list of integers"), ("1,0", "got 0 in '1,0'"),
                          ("-1", "got -1 in"), ("1,1", "K = 1 twice")):
        with pytest.raises(ValueError, match=message):
            parse_resolutions(text)


def test_a_ratio_carries_its_spread_and_a_wide_one_is_flagged():
    from latticeimpact.runs.bench import SPREAD_MAX, against_summary, spread
    tight = spread([2.0, 2.02, 1.98, 2.01, 1.99])
    assert tight["median"] == 2.0 and tight["trusted"] and tight["rounds"] == 5
    assert tight["min"] == 1.98 and tight["max"] == 2.02
    wide = spread([2.0, 3.0, 2.4, 3.2, 2.2])
    assert wide["relative_iqr"] > SPREAD_MAX and not wide["trusted"]
    row = {"refine": 1, "disk": "elastic", "particles": 2400, "loop_s": 0.1, "steps": 100,
           "dt": 0.1, "lammps_loop_s": 0.3, "lammps_steps": 100, "lammps_dt": 0.1,
           "rounds": 5, "ratio": 2.4, "ratio_spread": wide, "cor": 0.95, "lammps_cor": 0.95,
           "default_loop_s": 0.1, "default_steps": 100, "default_dt": 0.1,
           "ratio_at_default": 2.0, "ratio_at_default_spread": tight, "default_cor": 0.95}
    text = against_summary({"preset": "kuninaka2004", "psi1": 2.0, "seed": 0, "repeats": 3,
                            "against_lammps": [row]})
    assert "LAMMPS x2.40 slower per simulated time (median x2.40 [2.20-3.00])" in text
    warnings = [line for line in text.splitlines() if "warning" in line]
    assert len(warnings) == 1 and "the ratio's rounds spread by" in warnings[0]
