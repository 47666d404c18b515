"""Every accepted input runs in bounded time and memory, or is refused with exit 2 and one
line: extreme finite values of each numeric option of ``impact``, ``sweep`` and
``calibrate``, drawn by hypothesis, run in-process through the command line's ``main``."""

import contextlib
import io
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from latticeimpact.cli import main

BUDGET = 100_000
"""The step budget given to every drawn run (``--max-steps``): the bound that every run
that is not refused stays inside."""
SECONDS = 60.0
"""A tiny run of at most ``BUDGET`` steps takes ~1 s here; the bound leaves room for a loaded
machine."""

extreme_floats = st.one_of(
    st.sampled_from([0.0, -0.0, 5e-324, -5e-324, 1e-300, -1e-300, 1e-9, 1.0, -1.0, 1e9,
                     1e300, -1e300, 1.7976931348623157e308]),
    st.floats(allow_nan=False, allow_infinity=False))
extreme_ints = st.one_of(st.sampled_from([0, -1, 1, 2**31, 2**63, 10**30, -(10**30)]),
                         st.integers())


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(argv)
        except SystemExit as exc:           # argparse's own errors
            code = exc.code
    return code, out.getvalue(), err.getvalue(), time.perf_counter() - start


def _bounded_or_refused(argv):
    code, out, err, seconds = _run(argv)
    lines = [ln for ln in err.strip().splitlines() if "RuntimeWarning" not in ln
             and not ln.startswith("  ")]       # numpy's overflow warnings are not errors
    if code == 0:
        assert seconds < SECONDS, (argv, seconds)
    else:
        assert code == 2, (argv, code, err)
        assert len(lines) == 1 and "Traceback" not in err, (argv, err)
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


def test_an_overflowing_wall_ratio_is_refused_by_its_own_name():
    code, _, err, _ = _run(["impact", "--preset", "tiny", "--wall-ratio", "1e308"])
    assert code == 2 and "wall_ratio = 1e+308 is too large" in err
