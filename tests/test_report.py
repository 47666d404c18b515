"""The whole report end to end on the smoke profile (tiny preset): what a reader sees."""

import json
import re

import pytest

VERDICTS = {"reproduced", "not reproduced", "untestable", "not run", "calibrated"}


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    import contextlib
    import io

    from validation.report import build
    out = tmp_path_factory.mktemp("report")
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rep = build("smoke", out, workers=2, progress=True)
    return out, dict(rep, stderr=err.getvalue())


def test_every_long_stage_says_what_it_is_doing(report):
    _, rep = report
    for words in ("impacts in the sections", "reused from", "compile on the first run only",
                  "band tests:", "FEM tilts:"):
        assert words in rep["stderr"], words
    # the FEM twin's pools count their jobs as the impacts' bars do
    assert re.search(r"the FEM twin:\s+100%\|[^|]*\|\s*(\d+)/\1", rep["stderr"])


def test_the_announced_count_is_the_progress_bars(report):
    """The first line's impacts add up (repeats, distinct, reused, to run), and its count to
    run is the total of the progress bar that follows it."""
    _, rep = report
    m = re.search(r"report \(smoke\): (\d+) impacts in the sections, (\d+) of them repeats "
                  r".*?: (\d+) distinct, (\d+) reused from .*?, (\d+) to run", rep["stderr"])
    assert m, rep["stderr"][:300]
    total, repeats, distinct, reused, to_run = map(int, m.groups())
    assert total - repeats == distinct == reused + to_run and repeats > 0
    bar = re.search(r"report \(smoke\):\s+\d+%\|[^|]*\|\s*\d+/(\d+)", rep["stderr"])
    assert bar and int(bar.group(1)) == to_run


def test_report_json_carries_the_calibrated_regime_and_every_test(report):
    out, rep = report
    on_disk = json.loads((out / "report.json").read_text())
    cal = on_disk["calibrated"]
    lo, hi = cal["ci"]
    assert lo < cal["v0_over_c_wall"] < hi
    for key, value in (("cor_vs_psi", "cor"), ("mu_vs_psi", "mu")):
        curve = cal[key]
        assert {"psi1", value, "sd", "se", "n"} <= set(curve)
        assert len(curve["psi1"]) == len(curve[value]) == 4
    assert {"psi1", "gain", "se"} <= set(cal["oblique_gain"])
    for c in on_disk["claims"]:
        assert c["verdict"] in VERDICTS, c
        assert "test" in c and c["measured"]
        if c["verdict"] in ("reproduced", "not reproduced"):     # a verdict needs a test
            assert c["test"] and c["test"].get("n"), c
    tests = cal["tests"]
    assert {"trend", "exceeds_one", "peak"} <= set(tests)
    assert all({"name", "statistic", "n", "testable"} <= set(t) for t in tests.values())


def test_the_page_has_no_broken_image_and_no_raw_json_or_errors_in_its_tables(report):
    out, _ = report
    page = (out / "index.html").read_text()
    images = re.findall(r'<img src="([^"]+)"', page)
    assert len(images) >= 5
    for src in images:
        assert (out / src).stat().st_size > 5_000, src
    cells = re.findall(r"<td>(.*?)</td>", page, flags=re.S)
    assert cells
    for cell in cells:
        assert "{" not in cell and "Traceback" not in cell and "Error" not in cell, cell
        assert not re.search(r"\d\.\d{7,}", cell), cell         # rounded, not 16 digits
    for anchor in re.findall(r'href="#([^"]+)"', page):
        assert f'id="{anchor}"' in page, anchor
    assert "partly" not in page


def test_the_rigid_disk_is_paired_with_the_elastic_one_in_every_regime(report):
    out, _ = report
    rigid = json.loads((out / "report.json").read_text())["rigid"]
    assert [p["regime"] for p in rigid] == ["calibrated", "v0/c_wall = 0.1",
                                            "literal v0 = 0.1 c"]
    for p in rigid:
        assert len(p["psi1"]) == len(p["de"]) == len(p["internal"]) == len(p["n"])
        assert p["overall"]["n"] == sum(p["n"]) > 0
    # the speed-up is the store's summed elastic wall time over the rigid twins' (a
    # measurement, compiles included, so its value is not a target: its arithmetic is)
    from validation.cases import rigid as R
    from validation.profiles import profile
    from validation.report import section_tasks
    stored = {}
    for line in (out / "store" / "results.jsonl").read_text().splitlines():
        row = json.loads(line)
        stored[row["key"]] = row
    paired = section_tasks(profile("smoke"))[1][4]
    for p, ts in zip(rigid, paired.values()):
        t_el = sum(stored[t.key]["wall_time_s"] for t in ts)
        t_rg = sum(stored[R.rigid_twin(t).key]["wall_time_s"] for t in ts)
        assert p["speedup"] == pytest.approx(t_el / t_rg, rel=1e-12)
    page = (out / "index.html").read_text()
    assert 'id="rigid"' in page and "rigid.png" in page
    wp = json.loads((out / "report.json").read_text())["work_precision"]["integrators"]
    assert [k for k, v in wp.items() if v["default"]] == ["verlet"]


def test_section_one_runs_the_disk_its_paired_check_chose(report):
    """Section 1's impacts are the rigid disk's where its check (the calibrated pairs, its
    first ``cal.pairs`` lattices per angle) admits it, else the elastic disk's; the JSON and
    the page say which, with the check."""
    from validation.cases import rigid as R
    from validation.profiles import profile
    from validation.report import section_tasks
    out, _ = report
    on_disk = json.loads((out / "report.json").read_text())
    cal, check = on_disk["calibrated"], on_disk["rigid"][0]
    assert check["regime"] == "calibrated" and cal["disk_check"] == check["overall"]
    admitted = check["overall"]["verdict"] == "may be used"
    assert cal["disk"] == ("rigid" if admitted else "elastic")
    prof = profile("smoke")
    sections, parts = section_tasks(prof)
    oblique = parts[0]
    assert check["overall"]["n"] <= sum(t.sample < prof.cal.pairs for t in oblique)
    assert {dict(t.changes).get("disk_model") for t in sections["calibrated"]} == {"rigid"}
    stored = {json.loads(line)["key"] for line in
              (out / "store" / "results.jsonl").read_text().splitlines()}
    ran = [t if cal["disk"] == "elastic" else R.rigid_twin(t) for t in oblique]
    assert all(t.key in stored for t in ran)
    assert sum(n for n in cal["cor_vs_psi"]["n"]) <= len(oblique)
    page = (out / "index.html").read_text()
    section = page[page.index('id="calibrated"'):page.index('id="variants"')]
    assert f"ran with the <b>{cal['disk']} disk</b>" in section


def test_the_unstated_choices_study_is_in_the_json_and_on_the_page(report):
    out, rep = report
    variants = json.loads((out / "report.json").read_text())["variants"]
    assert [v["name"] for v in variants] == ["paper's reading", "random surface"]
    columns = {"v0_over_c_wall", "ci", "nu_disk", "nu_wall", "mu_at_2", "mu_at_5", "cor_at_5",
               "cor_max", "peak_psi1", "peak_interval", "exceeds_one_verdict", "peak_verdict",
               "wall_rms", "contact_time", "wall_period", "failure"}
    for v in variants:
        assert columns <= set(v)
        assert v["exceeds_one_verdict"] in VERDICTS and v["peak_verdict"] in VERDICTS
        # calibrated on its own impacts, or the reason it could not be, never silently
        assert (v["ci"][0] < v["v0_over_c_wall"] < v["ci"][1]) if v["calibrated"] \
            else "outside the range found" in v["failure"] and "largest e(0)" in v["failure"]
        assert v["cor"] and v["v0_over_c_wall"] > 0
        # each angle grew from the first batch (5) until its se met the target or the cap (8)
        for n, se, needed in zip(v["n"], v["cor_se"], v["needed"]):
            assert n <= 8 and (n == 8 or se <= v["se_target"] or n < 5)
            assert needed is None or (needed <= n) == (se <= v["se_target"])
    assert variants[0]["wall_rms"] == 0.0 and variants[1]["wall_rms"] > 0.1
    page = (out / "index.html").read_text()
    assert 'id="variants"' in page and "variants.png" in page
    assert "until the standard error of its mean e is at most 0.005" in page
    assert "the unstated choices:" in rep["stderr"]


def test_a_bad_study_cap_is_refused_in_one_line(capsys, tmp_path):
    from validation.report import main

    assert main(["--profile", "smoke", "--out", str(tmp_path), "--variant-max-samples", "2"]) == 2
    err = capsys.readouterr().err
    assert "--variant-max-samples must be at least the profile's first batch, 5" in err
    assert not (tmp_path / "report.json").exists()


def test_ctrl_c_in_the_report_says_what_is_saved_and_how_to_resume(monkeypatch, capsys, tmp_path):
    from latticeimpact.runs.sweep import Store
    from validation import report

    def interrupted(profile, out, *args, **kwargs):
        Store(f"{out}/store").append({"key": "a", "status": "ok"})   # one impact finished
        raise KeyboardInterrupt

    monkeypatch.setattr(report, "build", interrupted)
    argv = ["--profile", "smoke", "--out", str(tmp_path)]
    assert report.main(argv) == 130
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert f"interrupted: 1 impacts are saved in {tmp_path / 'store'}" in err
    assert err.strip().endswith("python -m validation.report " + " ".join(argv))


def test_bad_workers_and_an_unwritable_out_are_refused_in_one_line_before_any_work(
        capsys, tmp_path):
    from validation.report import main

    a_file = tmp_path / "a_file"
    a_file.write_text("")
    for argv, words in ((["--workers", "0"], "--workers must be at least 1"),
                        (["--workers", "-1"], "--workers must be at least 1"),
                        (["--out", str(a_file)], "--out")):
        out = ["--out", str(tmp_path / "r")] if "--out" not in argv else []
        assert main(["--profile", "smoke", *out, *argv]) == 2, argv
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err and "Traceback" not in err, err
    assert not (tmp_path / "r").exists()


TIMES = re.compile(r"(^|_)(time|times|seconds)(_|$)|_s$|^wall|^commit$|^machine$|^speedup$|^run$")


def _numbers(x, path=""):
    """``x`` without its clocks: every key that is a time, a ratio of times or a machine's,
    dropped."""
    if isinstance(x, dict):
        return {k: _numbers(v, f"{path}.{k}") for k, v in x.items() if not TIMES.search(k)}
    if isinstance(x, list):
        return [_numbers(v, path) for v in x]
    return x


def _differences(a, b, path=""):
    """The paths where ``a`` and ``b`` differ."""
    if isinstance(a, dict) and isinstance(b, dict):
        return [d for k in sorted(set(a) | set(b))
                for d in (_differences(a.get(k), b.get(k), f"{path}.{k}") if k in a and k in b
                          else [f"{path}.{k}"])]
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        return [d for i, (x, y) in enumerate(zip(a, b)) for d in _differences(x, y, f"{path}[{i}]")]
    return [] if a == b else [path]


def test_the_report_on_a_dask_cluster_is_the_local_report(report, tmp_path):
    """The same profile on a LocalCluster of two worker processes, from an empty store:
    every number of report.json is the local run's (the clocks aside)."""
    distributed = pytest.importorskip("distributed")
    import contextlib
    import io

    from validation.report import build
    local_dir, _ = report
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client, contextlib.redirect_stderr(io.StringIO()):
        build("smoke", tmp_path, workers=2, progress=True, scheduler=client)
    local = json.loads((local_dir / "report.json").read_text())
    remote = json.loads((tmp_path / "report.json").read_text())
    assert _differences(_numbers(remote), _numbers(local)) == []
    keys = [json.loads(line)["key"] for line in
            (tmp_path / "store" / "results.jsonl").read_text().splitlines()]
    assert len(keys) == len(set(keys))


def test_the_timing_says_where_the_time_went(report):
    """report.json's timing, and ``--timing-only`` printing it as one JSON object (a rerun
    on the same store: every impact of the first batch reused)."""
    import subprocess
    import sys
    out, rep = report
    t = rep["timing"]
    assert sum(s["impacts"] for s in t["sections"].values()) >= t["first_batch"]["distinct"]
    assert all(s["worker_s"] >= 0.0 for s in t["sections"].values())
    assert {"band tests", "FEM tilts", "variants"} <= set(t["stages_wall_s"])
    assert t["total_wall_s"] >= t["first_batch"]["wall_s"] + t["stages_wall_s"]["variants"]
    p = subprocess.run([sys.executable, "-m", "validation.report", "--profile", "smoke",
                        "--out", str(out), "--timing-only"], capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr
    again = json.loads(p.stdout)
    assert again["first_batch"]["reused"] == again["first_batch"]["distinct"]
    # the FEM's and the lattice's static tilts are read back too, to the same numbers
    assert "FEM and quasi-static tilts kept in" in p.stderr
    assert again["stages_wall_s"]["FEM tilts"] < 0.5 * t["stages_wall_s"]["FEM tilts"]
    first = {k: v for k, v in rep.items() if k not in ("stderr", "timing")}
    rerun = json.loads((out / "report.json").read_text())
    del rerun["timing"]
    assert _differences(_numbers(rerun), _numbers(first)) == []
    assert set(again["sections"]) == set(t["sections"])


def test_the_readmes_claims_table_is_written_from_the_paper_profiles_claims():
    """The README's table is the one ``python -m validation.claims_table`` writes from the
    paper profile's kept claims (docs/claims.json), so that no number in it is copied by
    hand."""
    from pathlib import Path

    from validation.claims_table import BEGIN, END, block, load
    root = Path(__file__).resolve().parent.parent
    kept = load(root / "docs" / "claims.json")
    assert kept["profile"] == "paper" and len(kept["claims"]) == 16
    readme = (root / "README.md").read_text()
    assert readme.count(BEGIN) == readme.count(END) == 1
    assert block(kept).startswith(BEGIN) and block(kept).endswith(END) and block(kept) in readme


def test_the_claims_table_command_rewrites_a_readme_between_its_markers(report, tmp_path,
                                                                         capsys):
    from validation.claims_table import BEGIN, END, main
    out, rep = report
    readme = tmp_path / "README.md"
    before = f"# title\n\n{BEGIN}\nold\n{END}\n\nafter\n"
    readme.write_text(before)
    # the smoke profile's claims are kept, but never put in the README: it is the paper's
    assert main([str(out / "report.json"), "--readme", str(readme),
                 "--keep", str(tmp_path / "claims.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "paper profile's" in err and readme.read_text() == before
    assert not (tmp_path / "claims.json").exists()            # nothing half done
    assert main([str(out / "report.json"), "--keep", str(tmp_path / "claims.json")]) == 0
    kept = json.loads((tmp_path / "claims.json").read_text())
    assert kept["profile"] == "smoke" and len(kept["claims"]) == len(rep["claims"])
    (tmp_path / "paper.json").write_text(json.dumps(dict(kept, profile="paper")))
    assert main([str(tmp_path / "paper.json"), "--readme", str(readme)]) == 0
    text = readme.read_text()
    assert text.startswith("# title\n\n") and text.endswith(f"{END}\n\nafter\n")
    assert "old" not in text and text.count(BEGIN) == 1
    rows = [line for line in text.splitlines() if line.startswith("| ") and "---" not in line]
    assert len(rows) == 1 + len(rep["claims"]) and "<sup>" not in text
    capsys.readouterr()
    for bad, words in ((["--readme", str(tmp_path / "none.md")], "No such file"),
                       (["--keep", str(tmp_path / "no" / "k.json")], "does not exist")):
        assert main([str(tmp_path / "paper.json"), *bad]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and words in err, err
    readme.write_text("no markers\n")
    assert main([str(tmp_path / "paper.json"), "--readme", str(readme)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "needs one" in err and "Traceback" not in err
    for text in ("not json", "[1, 2]", '{"claims": [{}]}', '{"claims": null}'):
        (tmp_path / "bad.json").write_text(text)
        assert main([str(tmp_path / "bad.json")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "bad.json" in err, err
