"""The sweep's files are right at every moment: numbers as numbers, one row per impact, a
header from the first row on, and no silent mix of two sweeps in one store."""

import contextlib
import csv
import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from latticeimpact.cli import main
from latticeimpact.runs.sweep import ROW_COLUMNS, Store, Task, run_tasks

pa_csv = pytest.importorskip("pyarrow.csv")

SWEEP = ["sweep", "--preset", "tiny", "--workers", "1", "--samples", "2",
         "--v0-over-c-wall", "0.05"]


def _sweep(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main([*SWEEP, *args])
    return code, out.getvalue(), err.getvalue()


def _numeric_columns_are_numbers(path, columns):
    """Every value of ``columns`` reads as a number, with the csv module and with pyarrow."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for row in rows:
        for c in columns:
            if row[c] != "":
                float(row[c])                    # 'np.float64(...)' fails here
    table = pa_csv.read_csv(path)
    for c in columns:
        assert str(table.schema.field(c).type) in ("double", "int64", "null"), c
    return rows


def test_a_repeated_angle_is_one_task_and_every_file_holds_numbers(tmp_path):
    code, out, _ = _sweep("--psi1", "2,2", "--out", str(tmp_path))
    assert code == 0
    assert "2 impacts of tiny (1 angles x 2 samples)" in out and "2 run now" in out
    assert len((tmp_path / "results.jsonl").read_text().splitlines()) == 2
    results = _numeric_columns_are_numbers(tmp_path / "results.csv",
                                           ["cor", "mu", "task_angle_deg", "steps"])
    assert len(results) == 2 and len({r["key"] for r in results}) == 2
    summary = _numeric_columns_are_numbers(
        tmp_path / "summary.csv", ["psi1", "count", "cor", "cor_sd", "cor_se", "mu_se"])
    (line,) = summary
    assert line["count"] == "2" and line["psi1"] == "2.0"      # not 2.0000000000068052
    assert line["preset"] == "tiny"


def test_a_partial_results_csv_has_its_header_during_and_after_an_interruption(tmp_path):
    store = Store(tmp_path / "during", csv_columns=ROW_COLUMNS)
    assert (tmp_path / "during" / "results.csv").read_text() == ",".join(ROW_COLUMNS) + "\n"
    run_tasks([Task(preset="tiny", seed=0, speed=0.005)], store, workers=1)
    (row,) = _numeric_columns_are_numbers(tmp_path / "during" / "results.csv", ["cor", "mu"])
    assert row["status"] == "ok"

    cut = tmp_path / "cut"
    slow = [a if a != "--v0-over-c-wall" else "--speed" for a in SWEEP]
    slow[slow.index("--speed") + 1] = "0.1"      # the literal speed: long enough to interrupt
    proc = subprocess.Popen([sys.executable, "-m", "latticeimpact", *slow, "--psi1", "0:4:5",
                             "--out", str(cut)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    jsonl = cut / "results.jsonl"
    deadline = time.time() + 300
    while time.time() < deadline and not (jsonl.exists() and jsonl.read_text().count("\n")):
        time.sleep(0.02)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done = jsonl.read_text().count("\n")
    assert (cut / "results.csv").read_text().startswith(",".join(ROW_COLUMNS) + "\n")
    rows = _numeric_columns_are_numbers(cut / "results.csv", ["cor", "mu"])
    # the CSV follows the JSON lines (a kill between the two writes leaves it one behind,
    # until the store is opened again); its header is never taken for an impact
    assert done - 1 <= len(rows) <= done < 10
    Store(cut, csv_columns=ROW_COLUMNS)              # opening it again catches it up
    assert len(_numeric_columns_are_numbers(cut / "results.csv", ["cor"])) == done


def test_a_store_refuses_a_sweep_with_other_parameters_unless_merged(tmp_path):
    assert _sweep("--psi1", "0", "--out", str(tmp_path))[0] == 0
    code, _, err = _sweep("--psi1", "0", "--out", str(tmp_path), "--wall-ratio", "0.02")
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "other parameters" in err and "wall_ratio" in err and "--merge" in err
    # more angles or samples of the same sweep only extend it
    assert _sweep("--psi1", "0,1", "--out", str(tmp_path))[0] == 0
    code, out, _ = _sweep("--psi1", "0", "--out", str(tmp_path), "--wall-ratio", "0.02",
                          "--merge")
    assert code == 0 and "the summary covers all 6 stored" in out
    summary = _numeric_columns_are_numbers(tmp_path / "summary.csv", ["cor", "count"])
    assert sorted(int(r["count"]) for r in summary) == [2, 2, 2]
    assert {r["changes"] for r in summary} == {"[]", '[["wall_ratio", 0.02]]'}
    recorded = json.loads((tmp_path / "sweep.json").read_text())["sweeps"]
    assert len(recorded) == 2 and recorded[1]["changes"] == [["wall_ratio", 0.02]]


def test_an_unstable_dt_is_refused_before_the_sweep_starts(tmp_path):
    code, out, err = _sweep("--psi1", "0", "--out", str(tmp_path), "--dt", "10")
    assert code == 2 and "stability limit" in err and "--force-dt" in err and out == ""
    assert not (tmp_path / "results.jsonl").exists()


def test_a_missing_dist_extra_is_reported_before_any_progress_bar(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)       # import fails
    code, out, err = _sweep("--psi1", "0", "--out", str(tmp_path), "--scheduler",
                            "tcp://127.0.0.1:1")
    assert code == 2 and out == "" and err.count("\n") == 1 and "dist" in err
