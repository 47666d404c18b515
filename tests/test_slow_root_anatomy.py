"""The slow root's refinement and the anatomy of the gain, on rows of known answers: the
verdicts follow the data they are given (the impacts themselves are the report's)."""

import dataclasses
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from latticeimpact.model.scene import preset
from validation import claims
from validation.cases import anatomy, continuum, refinement, slow_root
from validation.profiles import profile

PROF = dataclasses.replace(profile("quick"), continuum=dataclasses.replace(
    profile("quick").continuum, refines=(1, 2, 4), samples=12, psis=(0.0, 2.0, 5.0)))
SPACING = {k: preset(PROF.preset, refine=k).units.spacing_disk for k in (1, 2, 4)}
SPEED = 0.0056


def _rows(by_refine, cor, parts=lambda rng: (0.0, 0.0), seed=0):
    """Rows for every task: ``cor(K, psi1, rng, smooth, corrugation, v/v0)`` for the oblique
    impacts and the controls (at Psi1 = 0), each with its tilt parts and a budget."""
    rng = np.random.default_rng(seed)
    out = {}
    for k, (oblique, control) in by_refine.items():
        top = max(t.speed for t in oblique)
        for t in oblique + control:
            psi = math.tan(math.radians(t.angle_deg))
            s, c = parts(rng)
            e = cor(k, psi, rng, s, c, t.speed / top)
            c2 = math.cos(math.radians(t.angle_deg)) ** 2
            out[t.key] = {"key": t.key, "status": "ok", "separated": True, "cor": e,
                          "mu": 0.1, "J_t": -0.1, "J_n": 1.0, "warnings": [], "edge_margin": 3.0,
                          "tan_alpha_smooth": s, "tan_alpha_corrugation": c,
                          "budget_e_normal": c2 * e * e, "budget_e_tangential": 1.0 - c2 - 0.02,
                          "budget_e_rot": 0.001, "budget_e_wall": 0.02 - 0.001 - c2 * (e * e - 1),
                          "budget_e_disk_internal": 0.0, "budget_e_contact": 0.0}
    return lambda ts: [out[t.key] for t in ts]


def _slow(cor):
    fixed = {k: SPEED for k in PROF.continuum.refines}
    by = refinement.tasks(PROF, fixed)
    return slow_root.analyse(PROF, by, {}, _rows(by, cor), fixed, {2: None, 4: None})


def test_an_e_above_1_that_stays_survives_and_one_that_fades_does_not():
    stays = _slow(lambda k, p, rng, s, c, v: (1.05 if p > 0 else 0.95) + rng.normal(0, 0.005))
    t = stays["fixed"]["test"]
    assert t.testable and t.detail["survives_at"] == [2.0, 5.0]
    assert t.detail["largest_extrapolated"][0] == pytest.approx(0.05, abs=0.01)
    fades = _slow(lambda k, p, rng, s, c, v: (1 + 0.5 * SPACING[k] if p > 0 else 0.95)
                  + rng.normal(0, 0.002))
    t = fades["fixed"]["test"]
    assert t.testable and t.detail["survives_at"] == []
    assert set(t.detail["verdicts"].values()) == {"converges"}
    assert t.detail["largest_exponent"][0] == pytest.approx(1.0, abs=0.2)
    # a line that climbs toward 1 from below and would cross it beyond the finest K
    climbs = _slow(lambda k, p, rng, s, c, v: (1.02 - 0.9 * SPACING[k] if p > 0 else 0.95)
                   + rng.normal(0, 0.001))
    t = climbs["fixed"]["test"]
    assert set(t.detail["verdicts"].values()) == {"elsewhere"}
    assert t.testable and t.detail["survives_at"] == []


def test_each_k_own_root_is_where_its_controls_cross_095():
    fixed = {k: SPEED for k in PROF.continuum.refines}
    by = refinement.tasks(PROF, fixed)
    # e(0) rises with speed: 0.95 at half the fixed speed for every K
    rows = _rows(by, lambda k, p, rng, s, c, v: 0.95 + 0.1 * math.log(2.0 * v))
    roots = slow_root.own_roots(by, rows, fixed)
    assert set(roots) == {2, 4}
    assert roots[2] == pytest.approx(SPEED / 2, rel=1e-9)
    assert slow_root.own_roots(by, _rows(by, lambda *a: 0.99), fixed) == {2: None, 4: None}


def _anatomy(carrier):
    by = refinement.tasks(PROF)
    parts = lambda rng: (rng.normal(0, 1e-3), rng.normal(0, 1e-3))  # noqa: E731
    rows = _rows(by, lambda k, p, rng, s, c, v: (0.95 if p == 0 else
                                              0.96 + 5.0 * (c if carrier == "c" else s)
                                              + rng.normal(0, 1e-4)), parts)
    return anatomy.analyse(SPACING, {"calibrated": (by, rows)})


def test_the_part_that_carries_the_gain_is_found():
    a = _anatomy("c")
    t = a["test"]
    assert t.testable and int(t.value) == 3 == len(t.detail["of"])
    reg = a["sets"]["calibrated"]["by_k"]["4"]["regression"]
    assert reg["b"]["corrugation"] == pytest.approx(5.0, rel=0.05)
    assert abs(reg["b"]["smooth"]) < 5 * reg["b_se"]["smooth"]
    assert reg["r2"] > 0.9
    t = _anatomy("s")["test"]
    assert t.testable and t.value == 0.0 and len(t.detail["smooth_at"]) == 3


def test_the_budget_says_what_pays_for_e_above_1():
    by = refinement.tasks(PROF)
    rows = _rows(by, lambda k, p, rng, s, c, v: 1.1 if p > 0 else 0.95)
    pairs = anatomy._pairs(*by[1], rows(by[1][0] + by[1][1]))
    b = anatomy._budgets(pairs, [q for q in pairs if q[5] > 1])
    assert b["e_above_1"]["n"] == b["all"]["n"] == 24
    assert b["e_above_1"]["normal"] > 0 > b["e_above_1"]["tangential"]


def test_too_few_pairs_is_untestable_not_a_verdict():
    small = dataclasses.replace(PROF, continuum=dataclasses.replace(PROF.continuum, samples=3))
    by = refinement.tasks(small)
    rows = _rows(by, lambda *a: 0.97, lambda rng: (rng.normal(0, 1e-3), rng.normal(0, 1e-3)))
    t = anatomy.analyse(SPACING, {"calibrated": (by, rows)})["test"]
    assert not t.testable and "20 valid pairs" in t.detail["needed"]
    assert t.detail["undecided"] == [["calibrated", 1], ["calibrated", 2], ["calibrated", 4]]


def test_the_section_and_the_claims_say_what_the_tests_found(tmp_path):
    fixed = {k: SPEED for k in PROF.continuum.refines}
    by = refinement.tasks(PROF, fixed)
    rows = _rows(by, lambda k, p, rng, s, c, v: (1.05 if p > 0 else 0.95)
                 + 5.0 * c + rng.normal(0, 1e-4),
                 lambda rng: (rng.normal(0, 1e-3), rng.normal(0, 1e-3)))
    slow = slow_root.analyse(PROF, by, {}, rows, fixed, {2: None, 4: None})
    an = anatomy.analyse(SPACING, {"slow": (by, rows)})
    c = SimpleNamespace(slow_root=slow, anatomy=an, refines=(1, 2, 4), spacing=SPACING,
                        samples=PROF.continuum.samples, preset=PROF.preset,
                        tests={"slow_root_survives": slow["fixed"]["test"],
                               "corrugation_carries": an["test"]})
    text = slow_root.text(c) + anatomy.text(c)
    assert "e &gt; 1 survives the limit at Ψ1 = 2, 5" in text
    assert "none among its controls' speeds" in text
    assert ("The corrugation carries the gain (its β exceeds the smooth part's by 2 se) at slow "
            "root K = 1, slow root K = 2, slow root K = 4; the smooth part at none") in text
    slow_root.figure(c, tmp_path / "slow.png")
    assert (tmp_path / "slow.png").stat().st_size > 10_000
    verdict, measured, _ = claims.slow_root_survives({"continuum": c})
    assert verdict == "reproduced" and "Ψ1 = 2, 5" in measured
    verdict, measured, _ = claims.corrugation_carries({"continuum": c})
    assert verdict == "reproduced" and "3 of 3" in measured
    json.dumps(continuum._plain({"slow": slow, "anatomy": an}))     # report.json can hold it
    no = SimpleNamespace(tests={}, preset="tiny")
    assert claims.slow_root_survives({"continuum": no})[0] == "not run"
