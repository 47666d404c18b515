"""Every accepted input runs in bounded time and memory, or is refused with exit 2 and one
line, quickly and leaving nothing behind: extreme finite values of each numeric option of
``impact``, ``sweep``, ``calibrate``, ``band``, ``bench``, ``python -m fem_reference
impact|band|tilt``, ``python -m validation.twin`` and ``python -m validation.report``,
drawn by hypothesis, run in-process through each command line's ``main``."""

import contextlib
import io
import time
from unittest import mock

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fem_reference.cli
import fem_reference.dynamics
import validation.twin
import validation.report
from latticeimpact.cli import main

BUDGET = 100_000
"""The step budget given to every drawn run (``--max-steps``): the bound that every run
that is not refused stays inside."""
SECONDS = 60.0
"""A tiny run of at most ``BUDGET`` steps takes ~1 s here; the bound leaves room for a loaded
machine."""
REFUSAL_SECONDS = 10.0
"""A refusal comes before any work: the command's imports are done in this process, so it is
a matter of parsing and planning."""
FEM_WORK = 2e8
"""The FEM's work budget in these tests (degree-of-freedom steps, some seconds): an accepted
impact must then end in :data:`SECONDS`, which tests that the plan bounds the run."""

extreme_floats = st.one_of(
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-9, 1.0, -1.0, 1e9,
                     1e300, -1e300, 1.7976931348623157e308]),
    st.floats(allow_nan=False, allow_infinity=False))
extreme_ints = st.one_of(st.sampled_from([0, -1, 1, 2**31, 2**63, 10**30, -(10**30)]),
                         st.integers())


def _run(argv, entry=main):
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = entry(argv)
        except SystemExit as exc:           # argparse's own errors
            code = exc.code
    return code, out.getvalue(), err.getvalue(), time.perf_counter() - start


def _bounded_or_refused(argv, entry=main, out_dir=None):
    """``argv`` runs in :data:`SECONDS`, or is refused (exit 2, one line, within
    :data:`REFUSAL_SECONDS`) without making ``out_dir``."""
    code, out, err, seconds = _run(argv, entry)
    lines = [ln for ln in err.strip().splitlines() if "RuntimeWarning" not in ln
             and not ln.startswith("  ")]       # numpy's overflow warnings are not errors
    if code == 0:
        assert seconds < SECONDS, (argv, seconds)
    else:
        assert code == 2, (argv, code, err)
        assert len(lines) == 1 and "Traceback" not in err, (argv, err)
        assert seconds < REFUSAL_SECONDS, (argv, seconds)
        if out_dir is not None:
            assert not out_dir.exists(), (argv, sorted(out_dir.rglob("*")))
    return code


IMPACT_FLOATS = ["--angle", "--psi1", "--speed", "--v0-over-c-wall", "--wall-ratio",
                 "--angular-ratio", "--temperature", "--dt", "--t-max"]


@pytest.mark.parametrize("option", IMPACT_FLOATS)
@settings(max_examples=12)
@given(value=extreme_floats)
def test_each_numeric_option_of_impact_runs_bounded_or_is_refused(option, value):
    _bounded_or_refused(["impact", "--preset", "tiny", "--json", "--max-steps", str(BUDGET),
                         option, repr(value)])


@settings(max_examples=8)
@given(value=extreme_floats)
def test_frame_dt_runs_bounded_or_is_refused(tmp_path_factory, value):
    out = tmp_path_factory.mktemp("save")
    _bounded_or_refused(["impact", "--preset", "tiny", "--json", "--max-steps", str(BUDGET),
                         "--save", str(out), "--frame-dt", repr(value)])


@pytest.mark.parametrize("option", ["--seed", "--max-steps"])
@settings(max_examples=10)
@given(value=extreme_ints)
def test_integer_options_of_impact_run_bounded_or_are_refused(option, value):
    argv = ["impact", "--preset", "tiny", "--json", option, str(value)]
    if option != "--max-steps":
        argv += ["--max-steps", str(BUDGET)]
    _bounded_or_refused(argv)


@pytest.mark.parametrize("option, values", [
    ("--samples", st.one_of(st.integers(max_value=0), st.integers(min_value=10**7 + 1))),
    ("--workers", st.integers(max_value=0)),
    ("--seed", st.integers(max_value=-1))])
@settings(max_examples=6)
@given(data=st.data())
def test_sweep_sizes_past_the_limits_are_refused(tmp_path_factory, option, values, data):
    out = tmp_path_factory.mktemp("sweep")
    value = data.draw(values)
    assert _bounded_or_refused(["sweep", "--preset", "tiny", "--psi1", "0", "--out", str(out),
                                option, str(value)]) == 2


@pytest.mark.parametrize("option", ["--dt", "--speed", "--v0-over-c-wall"])
@settings(max_examples=6)
@given(value=extreme_floats)
def test_sweep_refuses_an_unrunnable_task_up_front(tmp_path_factory, option, value):
    """The sweep checks its worst task (dt against the stability limit, the step budget)
    before it starts, so it refuses at once what every impact would refuse."""
    out = tmp_path_factory.mktemp("sweep")
    code, _, err, _ = _run(["sweep", "--preset", "tiny", "--psi1", "0,1", "--samples", "1",
                            "--workers", "1", "--out", str(out), "--max-steps", str(BUDGET),
                            option, repr(value)])
    if code == 0:
        assert "refused" not in (out / "results.jsonl").read_text()
    else:
        assert code == 2 and "Traceback" not in err, err
        assert not (out / "results.jsonl").exists()         # nothing ran


@settings(max_examples=8)
@given(value=st.one_of(st.sampled_from([0, 1, -5, 10**9, 10**30]), st.integers(max_value=1),
                       st.integers(min_value=10**7 // 12 + 1)))
def test_calibrate_has_the_sweep_size_limit(tmp_path_factory, value):
    """Too few samples for a standard error, or more impacts than a sweep may hold (12
    speeds at most), are refused at once."""
    out = tmp_path_factory.mktemp("cal")
    assert _bounded_or_refused(["calibrate", "--preset", "tiny", "--samples", str(value),
                                "--out", str(out)]) == 2


def test_refusals_of_an_overlarge_bending_ratio_name_what_set_the_step():
    """An angular ratio whose stiffness overflows names itself; one that only makes the
    step tiny is refused by the step budget, which then names omega_max."""
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--angular-ratio", "1e308"])
    assert code == 2 and "angular_ratio = 1e+308 is too large" in err
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--angular-ratio", "1e30"])
    assert code == 2 and "step budget" in err and "omega_max" in err
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--dt", "1e-12"])
    assert code == 2 and "step budget" in err and "omega_max" not in err   # dt was given


def test_a_speed_that_steps_over_the_contact_is_refused_and_a_supersonic_one_runs():
    """A disk that would move more than the contact's range rc in one step could pass over
    the wall unseen: refused, naming rc.  A supersonic impact that the step resolves runs,
    and says the disk went through the wall."""
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--v0-over-c-wall", "1e6"])
    assert code == 2 and "contact's range rc" in err and "per step" in err
    code, out, err, _ = _run(["impact", "--preset", "tiny", "--v0-over-c-wall", "5",
                              "--json"])
    assert code == 0 and "punched_through" in out


def test_a_python_impact_of_a_name_instead_of_a_scene_says_what_it_takes():
    from latticeimpact import run_impact
    with pytest.raises(TypeError, match="takes a Scene"):
        run_impact("tiny")


def test_an_overflowing_wall_ratio_is_refused_by_its_own_name():
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--wall-ratio", "1e308"])
    assert code == 2 and "wall_ratio = 1e+308 is too large" in err


# ------------------------------------------------------------------ band and bench


@pytest.mark.parametrize("option, values", [
    ("--aspect", extreme_floats), ("--seeds", extreme_ints), ("--refine", extreme_ints)])
@settings(max_examples=8)
@given(data=st.data())
def test_band_sizes_run_bounded_or_are_refused(option, values, data):
    value = data.draw(values)
    argv = ["band", "--preset", "tiny", "--body", "wall", "--json", option, repr(value)]
    if option != "--seeds":
        argv += ["--seeds", "2"]
    _bounded_or_refused(argv)


def test_the_aspect_that_filled_the_memory_is_refused_at_once():
    code, _, err, seconds = _run(["band", "--body", "wall", "--aspect", "1e6"])
    assert code == 2 and "aspect must be in [0.25, 100]" in err and seconds < 2.0


@pytest.mark.parametrize("option, values", [
    ("--resolutions", st.one_of(st.integers(max_value=0), st.integers(min_value=9))),
    ("--repeats", st.one_of(st.integers(max_value=0), st.integers(min_value=1001)))])
@settings(max_examples=6)
@given(data=st.data())
def test_bench_sizes_past_their_bounds_are_refused_before_any_timing(option, values, data):
    value = data.draw(values)
    argv = ["bench", "--no-impact", "--no-compile", option, str(value)]
    if option != "--resolutions":
        argv += ["--resolutions", ""]
    assert _bounded_or_refused(argv) == 2


# ------------------------------------------------------------------ the FEM


FEM_IMPACT = ["impact", "--E", "1.07", "--nu", "0.28", "--rho", "125", "--disk-mass", "400",
              "--disk-inertia", "200", "--speed", "0.0026", "--width", "4", "--height", "1",
              "--h", "0.05", "--json"]
FEM_FLOATS = ["--h", "--speed", "--psi1", "--friction", "--E", "--rho", "--disk-mass",
              "--dt", "--t-max", "--width", "--x0"]


def _with(argv, option, value):
    """``argv`` with ``option`` set to ``value`` (replaced where it is there)."""
    out = list(argv)
    if option in out:
        out[out.index(option) + 1] = value
    else:
        out += [option, value]
    return out


@pytest.mark.parametrize("option", FEM_FLOATS)
@settings(max_examples=8)
@given(value=extreme_floats)
def test_each_numeric_option_of_the_fem_impact_runs_bounded_or_is_refused(option, value):
    with mock.patch.object(fem_reference.dynamics, "WORK_BUDGET", FEM_WORK):
        _bounded_or_refused(_with(FEM_IMPACT, option, repr(value)), fem_reference.cli.main)


def test_the_mesh_that_ran_out_of_memory_is_refused_at_once():
    code, _, err, seconds = _run(_with(FEM_IMPACT, "--h", "1e-4"), fem_reference.cli.main)
    assert code == 2 and "too fine" in err and "GiB" in err and seconds < 2.0


def test_the_fem_refuses_a_grazing_angle_whose_normal_speed_is_below_its_range():
    code, _, err, _ = _run(_with(FEM_IMPACT, "--psi1", "1e9"), fem_reference.cli.main)
    assert code == 2 and "normal speed" in err and "P-wave" in err


@pytest.mark.parametrize("command, option", [
    ("band", "--aspect"), ("band", "--nu"), ("tilt", "--resolution"), ("tilt", "--load"),
    ("tilt", "--mu"), ("tilt", "--nu")])
@settings(max_examples=8)
@given(value=extreme_floats)
def test_fem_band_and_tilt_run_bounded_or_are_refused(command, option, value):
    base = {"band": ["band", "--nu", "0.28"],
            "tilt": ["tilt", "--nu", "0.28", "--mu", "0.3", "--load", "0.01"]}[command]
    _bounded_or_refused(_with(base, option, repr(value)) + ["--json"], fem_reference.cli.main)


# ------------------------------------------------------------------ validation


TWIN = ["--preset", "tiny", "--v0-over-c-wall", "0.05", "--psi1", "0", "--h", "0.05",
        "--band-seeds", "2", "--json"]


@pytest.mark.parametrize("option, values", [
    ("--h", extreme_floats), ("--v0-over-c-wall", extreme_floats),
    ("--friction", extreme_floats), ("--band-seeds", extreme_ints),
    ("--refine", extreme_ints), ("--psi1", st.sampled_from(["0:1:1000000000", "0:1:201",
                                                            "-1", "1e308", "0:1:0", "x"]))])
@settings(max_examples=6)
@given(data=st.data())
def test_the_twin_runs_bounded_or_is_refused(option, values, data):
    value = data.draw(values)
    with mock.patch.object(fem_reference.dynamics, "WORK_BUDGET", FEM_WORK):
        _bounded_or_refused(_with(TWIN, option, value if isinstance(value, str) else repr(value)),
                            validation.twin.main)


@pytest.mark.parametrize("option, values", [
    ("--variant-max-samples", st.one_of(st.integers(max_value=4),
                                        st.integers(min_value=20_001))),
    ("--workers", st.integers(max_value=0)),
    ("--profile", st.text(min_size=1, max_size=8).filter(
        lambda t: t not in ("quick", "paper", "smoke") and not t.startswith("-")))])
@settings(max_examples=6)
@given(data=st.data())
def test_the_report_refuses_past_its_bounds_and_leaves_no_directory(
        tmp_path_factory, option, values, data):
    out = tmp_path_factory.mktemp("report") / "out"
    value = str(data.draw(values))
    argv = ["--out", str(out), option, value] + (["--profile", "smoke"]
                                                 if option != "--profile" else [])
    assert _bounded_or_refused(argv, validation.report.main, out_dir=out) == 2


def test_a_refused_mesh_names_the_finest_h_that_the_budget_takes():
    """Too fine for the floor or for the budget, the refusal names the finest h this impact
    may have: that h passes the plan, and one percent below it does not."""
    import re

    from fem_reference.dynamics import DiskSpec, FemNumerics, ShotSpec, WallSpec, plan
    wall, disk, shot = WallSpec(1.0, 0.28, 125.0), DiskSpec(400.0, 200.0), ShotSpec(0.0026)
    for h in (1e-5, 1e-3):
        with pytest.raises(ValueError) as err:
            plan(wall, disk, shot, FemNumerics(h=h))
        finest = float(re.search(r"the finest h within the budget here is ([0-9.e-]+)$",
                                 str(err.value)).group(1))
        plan(wall, disk, shot, FemNumerics(h=finest))
        with pytest.raises(ValueError, match="more than 4 GiB"):
            plan(wall, disk, shot, FemNumerics(h=0.99 * finest))
