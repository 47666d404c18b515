"""docs/performance.md's tables are written from the bench's and the report's JSON
(``python -m validation.performance``): small synthetic JSONs, no benchmark runs."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from latticeimpact.runs import bench
from validation import performance as P

DOC = Path(__file__).resolve().parent.parent / "docs" / "performance.md"

META = {"machine": {"cpus": 2, "platform": "Linux-test", "processor": "Test CPU 9000",
                    "python": "3.11.7", "numpy": "2.4.6", "numba": "0.68.1"},
        "date": "2025-01-02T03:04:05+00:00", "commit": "abc1234",
        "command": ["python", "-m", "latticeimpact", "bench", "--json"]}


def _resolution(k, disk):
    return {"refine": k, "disk": disk, "particles": 2400 * k * k, "bonds": 6795 * k * k,
            "steps": 1645 * k, "dt": 0.07, "cor": 0.95, "build_s": 0.015, "rounds": 400,
            "omega_max_s": 0.0144, "loop_s": 0.0419, "run_s": 0.0430,
            "run_setup_s": 0.00104, "loop_ns_per_bond_step": 3.75, "force_ns_per_bond": 3.34,
            "loop_over_force": 1.12, "run_over_force": 1.15}


def _run(key, loop_s, dt, steps, integrator, disk, cor_error, **extra):
    return {"loop_s": loop_s, "total_s": loop_s + 0.03, "steps": steps, "dt": dt,
            "integrator": integrator, "disk": disk, "cor": 0.95, "cor_error": cor_error,
            **extra}


def bench_json(meta=True, impacts=True, compile_times=True):
    """A plain bench JSON as ``bench --json`` writes it (``meta``: with the run's
    metadata, else as before the bench recorded it)."""
    d = {"preset": "kuninaka2004", "particles": 2400, "mobile": 2274, "bonds": 6795,
         "repeats": 7, "force_eval_us": 30.0, "reference_numba_us": 60.0, "numpy_us": 900.0,
         "speedup_vs_reference": 2.0, "speedup_vs_numpy": 30.0,
         "step_us": {"verlet": 33.0, "pefrl": 120.0},
         "force_evaluations_per_step": {"verlet": 1, "pefrl": 4}, "numba_threads": "1",
         "resolutions": [_resolution(1, "elastic"), _resolution(1, "rigid")]}
    if impacts:
        imp = {"preset": "kuninaka2004", "seed": 0, "repeats": 5, "v0_over_c_wall": 0.0262,
               "reference": {"integrator": "pefrl", "fraction_of_limit": 0.03},
               "pefrl_old_default": _run("p", 0.2, 0.1041, 1123, "pefrl", "elastic", 1e-8),
               "default": _run("d", 0.05, 0.0710, 1645, "verlet", "elastic", 1.4e-7,
                               loop_speedup=4.0, total_speedup=2.5),
               "rigid": _run("r", 0.008, 0.633, 185, "verlet", "rigid", 1.3e-5,
                             loop_speedup=25.0, total_speedup=5.6,
                             cor_minus_elastic=-6.6e-4)}
        d["impacts"] = imp
        d["impacts_by_regime"] = {"calibrated": imp}
    if compile_times:
        d["compile"] = {"cold_s": 37.0, "cached_s": 1.4}
    return {**d, **(META if meta else {})}


def lammps_row(new_format=True):
    """One ``against_lammps`` row whose fastest loops give LAMMPS 3× slower at the largest
    stable step and 2.5× at the default; the rounds' medians 3.2× and 2.8×."""
    q = {"refine": 1, "disk": "elastic", "preset": "kuninaka2004", "seed": 0, "psi1": 2.0,
         "particles": 2400, "bonds": 6795, "integrator": "verlet", "dt": 0.01, "steps": 100,
         "loop_s": 1 / 3, "cor": 0.9873363903030904, "default_dt": 0.01, "default_steps": 100,
         "default_loop_s": 0.4, "default_cor": 0.98733640, "lammps_dt": 0.01,
         "lammps_steps": 100, "lammps_loop_s": 1.0, "lammps_cor": 0.987336390303928,
         "rounds": 12, "ratio_spread": {"median": 3.2, "q1": 3.1, "q3": 3.4},
         "ratio_at_default_spread": {"median": 2.8, "q1": 2.7, "q3": 2.9}}
    if new_format:
        return {**q, "ratio": 3.0, "ratio_median": 3.2, "ratio_at_default": 2.5,
                "ratio_at_default_median": 2.8}
    return {**q, "ratio": 3.2, "ratio_fastest": 3.0, "ratio_at_default": 2.8}


def lammps_json(new_format=True):
    d = {"preset": "kuninaka2004", "psi1": 2.0, "seed": 0, "repeats": 3,
         "against_lammps": [lammps_row(new_format)],
         "resolutions": [_resolution(1, "elastic")]}
    return {**d, **({**META, "command": ["python", "-m", "latticeimpact", "bench", "--against",
                                         "lammps", "--json"]} if new_format else {})}


def report_json(profile="quick", reused=0, commit="08d069e2209de07167b7527789f42edba53cc541"):
    return {"profile": profile, "commit": commit,
            "setup": {"machine": {"platform": "Linux-test", "cpus": 2},
                      "versions": {"python": "3.11.7", "numpy": "2.4.6", "numba": "0.68.1"}},
            "claims": [],
            "timing": {"total_wall_s": 178.7 if not reused else 16.5,
                       "first_batch": {"wall_s": 87.6, "distinct": 746, "reused": reused},
                       "sections": {"calibrated": {"impacts": 198, "worker_s": 19.4}},
                       "stages_wall_s": {"band tests": 3.93, "variants": 36.2}}}


def _write(tmp_path, name, data):
    path = tmp_path / name
    path.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return str(path)


def _rows(block):
    """The table rows of a block, each as its list of cells."""
    return [[c.strip() for c in line.strip("|").split(" | ")]
            for line in block.splitlines() if line.startswith("| ")]


# ---------------------------------------------------------------- (a) the tables

def test_a_bench_json_gives_each_measurement_its_table_with_the_run_in_its_header():
    blocks = P.bench_blocks(bench_json())
    assert set(blocks) == set(P.BENCH_BLOCKS)
    for block in blocks.values():
        head = block.splitlines()[0]
        assert "Command: `python -m latticeimpact bench --json`" in head
        assert "machine: 2 CPUs, Test CPU 9000, Linux-test" in head
        assert "date: 2025-01-02T03:04:05+00:00" in head and "commit: abc1234" in head
    assert ["straightforward numba", "60.0", "2.00×"] in _rows(blocks["kernels"])
    assert ["pefrl", "120", "4", "30.0"] in _rows(blocks["steps"])
    assert ["empty numba cache (compiles)", "37.0 s"] in _rows(blocks["compile"])
    rigid = _rows(blocks["impacts"])[-1]
    assert rigid[:6] == ["calibrated (v0/c_wall = 0.0262)", "the rigid disk at its default",
                         "rigid", "verlet", "0.633", "185"]
    assert rigid[6:] == ["8.00 ms (25.0×)", "38.0 ms (5.60×)", "1.3e-5", "-6.6e-4"]
    assert _rows(blocks["resolutions"])[1] == [
        "1", "elastic", "2 400", "6 795", "1 645", "15.0 ms", "14.4 ms", "41.9 ms",
        "1.04 ms", "400", "3.75", "3.34", "1.12", "1.15"]


def test_a_bench_json_from_before_the_metadata_says_not_recorded():
    blocks = P.bench_blocks(bench_json(meta=False, impacts=False, compile_times=False))
    assert set(blocks) == {"kernels", "steps", "resolutions"}     # the rest keep theirs
    assert blocks["kernels"].splitlines()[0].endswith(
        "Command: not recorded; machine: not recorded; date: not recorded; "
        "commit: not recorded.*")


def test_both_formats_of_the_lammps_ratios_give_the_same_cells():
    """New rows: ratio = fastest/fastest and ratio_median; old rows: ratio = the median,
    ratio_fastest, and the fastest at the default from the fastest loops."""
    new, old = (_rows(P.lammps_blocks(lammps_json(f))["lammps"])[1] for f in (True, False))
    assert new[8:10] == ["3.00×", "3.20× [3.10–3.40]"]
    assert new[12:14] == ["2.50×", "2.80× [2.70–2.90]"]
    assert new[4] == "100 / 100" and new[10] == "0.9873363903 / 0.9873363903"
    assert old == new
    head = P.lammps_blocks(lammps_json(True))["lammps"].splitlines()[0]
    assert "Command: `python -m latticeimpact bench --against lammps --json`" in head
    assert "lammps-resolutions" in P.lammps_blocks(lammps_json(False))


def test_reports_of_one_profile_are_the_columns_of_its_table():
    blocks = P.report_blocks([report_json(), report_json(reused=746, commit="c3564ef"),
                              report_json("paper")])
    assert set(blocks) == {"report-quick", "report-paper"}
    rows = _rows(blocks["report-quick"])
    assert rows[0] == ["where the time went", "from an empty store",
                       "a rerun: every impact read back"]
    assert ["the whole report (wall)", "179 s (2 min 59 s)", "16.5 s"] in rows
    assert ["section calibrated: impacts, worker time", "198, 19.4 s", "198, 19.4 s"] in rows
    assert ["stage variants (wall)", "36.2 s", "36.2 s"] in rows
    head = blocks["report-quick"].splitlines()[0]
    assert "commit: 08d069e, c3564ef (by column)" in head and "date: not recorded" in head
    assert "machine: 2 CPUs, CPU model not recorded, Linux-test, Python 3.11.7" in head
    assert "Command: not recorded (python -m validation.report --profile quick" in head


def test_a_report_that_recorded_its_run_names_its_command_date_and_cpu(tmp_path):
    (tmp_path / "validation").mkdir()
    (tmp_path / "validation" / "__init__.py").write_text("")
    module = tmp_path / "validation" / "report.py"
    assert bench._command([str(module), "--profile", "paper"]) == [
        "python", "-m", "validation.report", "--profile", "paper"]
    assert bench._command([str(tmp_path / "script.py"), "-v"]) == ["script.py", "-v"]
    r = report_json()
    r["run"] = {"date": "2026-12-25T13:04:06+00:00",
                "command": ["python", "-m", "validation.report", "--out", "r"]}
    r["setup"]["machine"]["processor"] = "AMD EPYC"
    head = P.report_blocks([r])["report-quick"].splitlines()[0]
    assert "Command: `python -m validation.report --out r`" in head
    assert "date: 2026-12-25T13:04:06+00:00" in head and "2 CPUs, AMD EPYC" in head


# ---------------------------------------------------------------- (b) rewriting the document

def _prose(text):
    """The document without its blocks' content."""
    return re.sub(r"(<!-- performance:(\S+) begin -->\n).*?(<!-- performance:\2 end -->)",
                  r"\1\3", text, flags=re.S)


def _inputs(tmp_path):
    return [_write(tmp_path, "bench.json", bench_json()),
            _write(tmp_path, "lammps.json", lammps_json(False)), "--report-timing",
            _write(tmp_path, "quick.json", report_json()),
            _write(tmp_path, "paper.json", report_json("paper"))]


def test_rewriting_twice_gives_the_same_bytes_and_keeps_the_prose(tmp_path):
    doc = tmp_path / "performance.md"
    doc.write_text(DOC.read_text())
    assert P.main([*_inputs(tmp_path), "--out", str(doc)]) == 0
    once = doc.read_bytes()
    assert P.main([*_inputs(tmp_path), "--out", str(doc)]) == 0
    assert doc.read_bytes() == once
    text = once.decode()
    assert _prose(text) == _prose(DOC.read_text())
    assert "| straightforward numba | 60.0 | 2.00× |" in text
    assert "3.20× [3.10–3.40]" in text and "from an empty store" in text


def test_a_block_whose_json_is_not_given_keeps_its_table(tmp_path):
    doc = tmp_path / "performance.md"
    doc.write_text(DOC.read_text())
    assert P.main([*_inputs(tmp_path), "--out", str(doc)]) == 0
    before = P.markers(doc.read_text(), P.BLOCKS)
    lammps = lambda t: t[slice(*P.markers(t, P.BLOCKS)["lammps"])]  # noqa: E731
    old_lammps = lammps(doc.read_text())
    bench_only = _write(tmp_path, "b2.json", {**bench_json(impacts=False), "force_eval_us": 15.0})
    assert P.main([bench_only, "--out", str(doc)]) == 0
    text = doc.read_text()
    assert lammps(text) == old_lammps and "| the production kernel | 15.0 | 1× |" in text
    assert "| calibrated (v0/c_wall = 0.0262) | the default |" in text    # impacts kept
    assert set(P.markers(text, P.BLOCKS)) == set(before)


# ---------------------------------------------------------------- (c) refusals

@pytest.mark.parametrize("case", ["missing", "not json", "a list", "claims only",
                                  "report given as bench", "bench given as report",
                                  "two benches"])
def test_the_cli_refuses_a_bad_input_in_one_line_and_writes_nothing(tmp_path, capsys, case):
    doc = tmp_path / "performance.md"
    doc.write_text(DOC.read_text())
    good = _write(tmp_path, "bench.json", bench_json())
    args = {"missing": [str(tmp_path / "nowhere.json")],
            "not json": [_write(tmp_path, "bad.json", "{not json")],
            "a list": [_write(tmp_path, "list.json", [1, 2])],
            "claims only": [_write(tmp_path, "claims.json", {"claims": [{}]})],
            "report given as bench": [_write(tmp_path, "r.json", report_json())],
            "bench given as report": [good, "--report-timing", good],
            "two benches": [good, good]}[case]
    assert P.main([*args, "--out", str(doc)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("python -m validation.performance: ") and err.count("\n") == 1
    assert doc.read_text() == DOC.read_text()


@pytest.mark.parametrize("damage", ["missing", "duplicated", "swapped"])
def test_the_cli_refuses_a_document_with_a_broken_marker(tmp_path, capsys, damage):
    begin, end = P.marker("steps", "begin"), P.marker("steps", "end")
    text = DOC.read_text()
    broken = {"missing": text.replace(end + "\n", ""),
              "duplicated": text.replace(begin, begin + "\n\n" + begin),
              "swapped": text.replace(begin, "@@").replace(end, begin).replace("@@", end)}
    doc = tmp_path / "performance.md"
    doc.write_text(broken[damage])
    assert P.main([_write(tmp_path, "bench.json", bench_json()), "--out", str(doc)]) == 2
    err = capsys.readouterr().err
    assert "performance:steps" in err and err.count("\n") == 1
    assert doc.read_text() == broken[damage]


def test_the_module_runs_as_a_command_and_exits_2_on_a_missing_file(tmp_path):
    p = subprocess.run([sys.executable, "-m", "validation.performance",
                        str(tmp_path / "nowhere.json")], capture_output=True, text=True,
                       cwd=DOC.parent.parent)
    assert p.returncode == 2 and p.stderr.strip().endswith("nowhere.json: no such file")
    assert p.stderr.count("\n") == 1


# ---------------------------------------------------------------- (d) the committed document

def test_the_committed_document_has_every_block_once_and_generated():
    text = DOC.read_text()
    spans = P.markers(text, P.BLOCKS, str(DOC))
    assert set(spans) == set(P.BLOCKS)
    for name, (start, stop) in spans.items():
        content = text[start:stop].strip()
        assert content.startswith("*") and "Command: " in content and "\n| " in content, name
    assert "python -m validation.performance" in text[:600]


def test_the_documents_prose_quotes_no_timing():
    """Timings live in the generated tables; the prose says what and why."""
    prose = _prose(DOC.read_text())
    assert not re.findall(r"\d\s?(?:ms|µs|min)\b|measured at|took \d", prose)


# ---------------------------------------------------------------- the bench's metadata

def test_the_bench_records_its_machine_date_commit_and_command():
    meta = bench.run_metadata()
    assert set(meta) == {"machine", "date", "commit", "command"}
    assert meta["machine"]["cpus"] >= 1 and meta["machine"]["numba"]
    assert meta["date"].endswith("+00:00")
    assert meta["commit"] is None or re.fullmatch(r"[0-9a-f]{4,40}", meta["commit"])
    assert bench._command(["/x/latticeimpact/__main__.py", "bench", "--json"]) == [
        "python", "-m", "latticeimpact", "bench", "--json"]


def test_the_commit_is_none_without_git(monkeypatch):
    def no_git(*args, **kwargs):
        raise FileNotFoundError("git")
    monkeypatch.setattr(bench.subprocess, "run", no_git)
    assert bench.checkout_commit() is None
