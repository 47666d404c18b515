"""Calibration of the impact speed on the normal-impact COR."""

import json
import math
import subprocess
import sys

import pytest

from latticeimpact.runs.calibrate import calibrate
from latticeimpact.model.scene import REGIMES


def test_targets_outside_0_1_are_refused_at_once(tmp_path):
    for bad in (0.0, 1.0, 1.2, -0.5, float("nan")):
        with pytest.raises(ValueError, match="target COR"):
            calibrate("tiny", bad)
    for args in (["--target-cor", "1.5"], ["--preset", "nosuch"], ["--samples", "1"]):
        p = subprocess.run([sys.executable, "-m", "latticeimpact", "calibrate", "--preset",
                            "tiny", *args, "--out", str(tmp_path / "store" / "x")],
                           capture_output=True, text=True, timeout=120)
        assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1
        assert not (tmp_path / "store").exists()      # refused before anything is written


def test_calibration_brackets_the_target_and_reports_every_point(tmp_path):
    p = subprocess.run([sys.executable, "-m", "latticeimpact", "calibrate", "--preset", "tiny",
                        "--target-cor", "0.9", "--samples", "3", "--out", str(tmp_path),
                        "--json"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    cal = json.loads(p.stdout)
    assert {"v0_over_c_wall", "v0_over_c_disk", "ci", "target_cor", "points"} <= set(cal)
    lo, hi = cal["ci"]
    assert lo < cal["v0_over_c_wall"] < hi
    cors = [q["cor"] for q in cal["points"]]
    assert min(cors) < 0.9 < max(cors)                        # the target was bracketed
    assert all(q["n"] == 3 and q["se"] > 0 for q in cal["points"])
    # the same command again runs nothing new: every impact is in the store
    again = subprocess.run([sys.executable, "-m", "latticeimpact", "calibrate", "--preset",
                            "tiny", "--target-cor", "0.9", "--samples", "3", "--out",
                            str(tmp_path), "--json"], capture_output=True, text=True,
                           timeout=600)
    assert json.loads(again.stdout) == cal


def test_an_unreachable_target_names_the_range_found(tmp_path):
    from latticeimpact.runs.sweep import Store
    with pytest.raises(ValueError, match=r"outside the range found: e\(0\) = .* over v0/c_wall"):
        calibrate("tiny", 0.999, samples=2, store=Store(tmp_path))


@pytest.mark.slow
def test_the_stored_calibrated_regime_lies_inside_a_fresh_small_calibration(tmp_path):
    from latticeimpact.runs.sweep import Store
    stored = REGIMES["kuninaka2004"]["calibrated"]
    fresh = calibrate("kuninaka2004", 0.95, samples=6, seed=7, store=Store(tmp_path))
    assert fresh.ci[0] <= stored.v0_over_c_wall <= fresh.ci[1]
    assert stored.ci[0] < stored.v0_over_c_wall < stored.ci[1]
    assert math.isclose(fresh.target_cor, 0.95)


def test_the_rigid_disk_calibrates_on_its_own_impacts(tmp_path):
    from latticeimpact.runs.sweep import Store
    store = Store(tmp_path)
    cal = calibrate("tiny", 0.9, samples=3, store=store, disk="rigid")
    assert cal.disk == "rigid" and cal.ci[0] < cal.v0_over_c_wall < cal.ci[1]
    rows = list(store.load().values())
    assert rows and all(r["disk_model"] == "rigid" for r in rows)
    with pytest.raises(ValueError, match="disk model"):
        calibrate("tiny", 0.9, samples=3, disk="soft")
