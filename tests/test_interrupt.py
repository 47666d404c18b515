"""Ctrl-C at every moment of every long command: exit code 130, one line saying what is kept,
never a traceback.  Each command is started as from a terminal (its own process group, SIGINT
at its default) and sent SIGINT, to the whole group as a terminal does, at 0.5 s (its
imports), 2 s (the imports or the kernels' loading) and 10 s (the work)."""

import os
import signal
import subprocess
import sys
import time

import pytest

MOMENTS = (0.5, 2.0, 10.0)
"""Seconds after the start at which SIGINT is sent."""

PY = [sys.executable, "-m"]
COMMANDS = {
    # a grazing impact: its free flight alone is about 10^6 steps
    "impact": [*PY, "latticeimpact", "impact", "--psi1", "1000",
               "--max-steps", "100000000"],
    "sweep": [*PY, "latticeimpact", "sweep", "--preset", "tiny", "--psi1", "0:5:20",
              "--samples", "200", "--speed", "0.1", "--workers", "2", "--out", "store"],
    "calibrate": [*PY, "latticeimpact", "calibrate", "--samples", "40",
                  "--workers", "2", "--out", "store"],
    "validation.report": [*PY, "validation.report", "--profile", "smoke", "--out", "report",
                          "--workers", "2"],
    "fem_reference impact": [*PY, "fem_reference", "impact", "--E", "1.07", "--nu", "0.28",
                             "--rho", "125", "--disk-mass", "400", "--disk-inertia", "200",
                             "--speed", "0.0026", "--h", "0.004"],
}
STORES = {"sweep": "store/results.jsonl", "calibrate": "store/results.jsonl",
          "validation.report": "report/store/results.jsonl"}


def _interrupted(argv, after, cwd):
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=cwd, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(after)
    assert proc.poll() is None, f"{argv} ended before {after} s: {proc.stderr.read()}"
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, err


@pytest.mark.parametrize("name", list(COMMANDS))
def test_ctrl_c_at_any_moment_exits_130_with_one_line(name, tmp_path):
    for after in MOMENTS:
        cwd = tmp_path / f"at_{after:g}s"
        cwd.mkdir()
        code, err = _interrupted(COMMANDS[name], after, cwd)
        lines = [line for line in err.replace("\r", "\n").splitlines() if line.strip()]
        assert code == 130, (name, after, code, err[-2000:])
        assert "Traceback" not in err and "Error" not in err, (name, after, err[-2000:])
        assert lines[-1].startswith("interrupted: "), (name, after, lines[-3:])
        assert sum(line.startswith("interrupted: ") for line in lines) == 1
        store = cwd / STORES.get(name, "-")
        if store.exists() and " impacts are saved in " in lines[-1]:
            said = int(lines[-1].split("interrupted: ")[1].split()[0])
            assert said == store.read_text().count("\n"), (name, after, lines[-1])
