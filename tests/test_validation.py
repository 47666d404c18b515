"""The report's analysis: aggregation leaves out edge-limited impacts; claims follow the data."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from latticeimpact.runs.sweep import aggregate
from latticeimpact.model.scene import LITERAL_SPEED


def _row(angle, cor, mu=0.1, edge=3.0, separated=True, speed=0.1):
    return {"status": "ok", "separated": separated, "edge_margin": edge, "task_angle_deg": angle,
            "task_speed": speed, "cor": cor, "mu": mu, "x_a": -0.5, "x_c": 0.5,
            "tan_alpha_lattice": 0.01, "contact_duration": 50.0, "penetration_max": 0.1,
            "wall_time_s": 1.0, "v0_over_c_wall": 1.0, "k_wall_over_k_disk": 0.01}


def test_aggregate_leaves_out_edge_limited_and_unseparated_rows():
    rows = [_row(0.0, 0.9), _row(0.0, 0.8), _row(0.0, 5.0, edge=0.2),
            _row(0.0, None, separated=False)]
    (entry,) = aggregate(rows, ("cor",))
    assert entry["count"] == 2 and entry["edge_limited"] == 1 and entry["not_separated"] == 1
    assert math.isclose(entry["cor"], 0.85) and math.isclose(entry["cor_sd"], math.sqrt(0.005))


def _calibrated(means, n=8, sd=0.01, edge_from_psi=math.inf):
    """Synthetic calibrated-regime rows: ``n`` lattices per Psi1 of ``PSIS`` around ``means``
    (spread +-sd), the normal control 0.02 below; from ``edge_from_psi`` on, edge-limited."""
    from validation.cases import calibrated
    from validation.profiles import angles_for_psi, profile

    oblique, control = [], []
    for p, a, m in zip(PSIS, angles_for_psi(PSIS), means):     # angles as the tasks round them
        for s in range(n):
            e = m + sd * (s - (n - 1) / 2) / ((n - 1) / 2)
            row = dict(_row(a, e, mu=0.02 * p / (1 + p),
                            edge=0.2 if p >= edge_from_psi else 3.0),
                       task_seed=s + 100 * PSIS.index(p), task_sample=s,
                       normal_force_max=0.01)
            oblique.append(row)
            control.append(dict(row, cor=e - 0.02, edge_margin=3.0))
    return calibrated.analyse(profile("quick"), oblique, control, 0.28, 1.0)


PSIS = [0.0, 1.0, 2.0, 3.0, 5.0, 8.0]


def _verdicts(means, **kw):
    from validation import claims
    r = {"calibrated": _calibrated(means, **kw)}
    return {name: fn(r)[0] for name, fn in (("trend", claims.trend),
                                            ("exceeds", claims.exceeds_one),
                                            ("peak", claims.peak))}


def test_claims_reproduced_when_the_data_rise_past_one_and_peak_at_five():
    v = _verdicts([0.95, 0.97, 1.0, 1.03, 1.08, 1.02])
    assert v == {"trend": "reproduced", "exceeds": "reproduced", "peak": "reproduced"}


def test_claims_not_reproduced_when_the_data_fall_or_rise_to_the_last_angle():
    assert _verdicts([0.6, 0.5, 0.45, 0.4, 0.3, 0.2]) == {
        "trend": "not reproduced", "exceeds": "not reproduced", "peak": "not reproduced"}
    # a rise that stays below 1 and keeps rising: no interior peak, no e > 1
    v = _verdicts([0.90, 0.92, 0.94, 0.96, 0.97, 0.99])
    assert v == {"trend": "reproduced", "exceeds": "not reproduced", "peak": "not reproduced"}


def test_a_mean_just_above_one_within_its_noise_is_not_e_above_one():
    # the largest mean is 1.002 with se ~ 0.0027 at n = 8: not significant after Holm
    assert _verdicts([0.95, 0.97, 0.99, 1.0, 1.002, 0.99])["exceeds"] == "not reproduced"


def test_claims_are_untestable_below_the_sample_size_the_tests_need():
    few = _verdicts([0.95, 0.97, 1.0, 1.03, 1.08, 1.02], n=3)
    assert set(few.values()) == {"untestable"}
    edge = _verdicts([0.95, 0.97, 1.0, 1.03, 1.08, 1.02], edge_from_psi=2.0)
    assert edge["peak"] == "untestable" and edge["exceeds"] == "not reproduced"


def test_the_literal_e0_is_judged_by_its_standard_error_and_untestable_below_5_impacts():
    from types import SimpleNamespace

    from validation import claims

    def judged(mean, se, n):
        lit = SimpleNamespace(curve=[{"psi1": 0.0, "cor": mean, "cor_se": se, "count": n}],
                              v0_over_c_wall=1.01)
        return claims.literal({"literal": lit})

    verdict, text, t = judged(0.21, 0.007, 10)
    assert verdict == "not reproduced" and t.n == 10 and t.p_value < 1e-10
    assert "n = 10 impacts" in text and "106 se below 0.95" in text
    assert judged(0.945, 0.004, 10)[0] == "reproduced"         # 1.25 se: within Z_MAX
    assert judged(0.21, 0.007, 4)[0] == "untestable"
    assert judged(None, None, 0)[0] == "untestable"


def test_holm_rejects_stepwise():
    from validation.stats import holm
    assert holm([0.01, 0.04, 0.03], 0.05).tolist() == [True, False, False]
    assert holm([0.001, 0.02, 0.02], 0.05).tolist() == [True, True, True]


def test_the_oblique_gain_is_paired_by_lattice():
    res = _calibrated([0.95, 0.97, 1.0, 1.03, 1.08, 1.02])
    assert all(abs(g - 0.02) < 1e-12 for g in res.gain.mean)
    assert all(se < 1e-12 for se in res.gain.se)          # paired: the lattice spread cancels


def test_contact_scan_keeps_the_core_force_when_lambda_changes():
    from latticeimpact import preset
    from validation.cases.contact_law import law_variants

    base = preset("tiny", speed=LITERAL_SPEED)
    ell = base.contact.lam / 0.1
    core = base.disk.material.ka * ell           # the preset's pair force at r = l/2
    for name, ch in law_variants("tiny"):
        if "lam" in ch:
            force = ch["A"] / ch["lam"] * math.exp(-0.5 * ell / ch["lam"])
            assert math.isclose(force, core, rel_tol=1e-12), name
        if "rc" in ch:
            assert ch["gap"] > ch["rc"]


def test_work_precision_case_runs_and_checks_the_default_fractions(tmp_path):
    """The report's work-precision case end to end on the tiny preset (seconds)."""
    import dataclasses

    from latticeimpact.impl_numba import SCHEMES
    from latticeimpact.runs.sweep import run_tasks
    from validation.cases import work_precision
    from validation.profiles import profile

    prof = dataclasses.replace(profile("quick"), wp=dataclasses.replace(
        profile("quick").wp, preset="tiny", chaos_samples=2, angles=(0.0,), fractions=(0.9, 0.3)))
    res = work_precision.analyse(prof, run_tasks(work_precision.tasks(prof), workers=1))
    for name, d in res.integrators.items():
        assert d["default_fraction"] == SCHEMES[name].dt_fraction
        assert d["default_within_tolerance"], d
        assert len(d["points"]) == 2 and all(p["status"] == "ok" for p in d["points"])
    chaos = res.paper_speed
    assert chaos["reference"]["count"] == 2
    assert all(v["count"] == 2 and v["dt_mean"] > chaos["reference"]["dt"]
               for v in chaos["integrators"].values())
    work_precision.figure(res, tmp_path / "wp.png")
    assert (tmp_path / "wp.png").stat().st_size > 10_000


@given(values=st.lists(st.floats(0.5, 1.5), min_size=0, max_size=40),
       invalid=st.integers(0, 5), target=st.floats(1e-3, 0.1), cap=st.integers(1, 400))
def test_the_adaptive_count_grows_until_its_se_target_or_its_cap(values, invalid, target, cap):
    from validation.stats import mean_se, samples_for_se

    tried = len(values) + invalid
    nxt = samples_for_se(values, tried, target, cap)
    se = mean_se(values)[2]
    if tried >= cap or (se is not None and se <= target):
        assert nxt == tried                      # done: no more lattices
    else:
        assert tried < nxt <= cap                # grows, by at least half, never past the cap
        assert nxt == cap or nxt >= tried + tried / 2


def test_the_adaptive_count_reaches_the_se_target_on_a_known_spread():
    from validation.stats import mean_se, samples_for_se, samples_needed

    rng = np.random.default_rng(0)
    draw = rng.normal(1.0, 0.05, 10_000)         # sd 0.05, target 0.005: ~100 lattices
    tried, rounds = 16, 0
    while (nxt := samples_for_se(draw[:tried], tried, 0.005, 10_000)) > tried:
        tried, rounds = nxt, rounds + 1
    assert mean_se(draw[:tried])[2] <= 0.005 and 80 <= tried <= 160 and rounds <= 4
    assert 90 <= samples_needed(draw, 0.005) <= 110        # (0.05 / 0.005)^2 = 100
    assert samples_for_se(draw[:16], 16, 0.005, 40) == 40   # the cap binds


def test_the_closest_variant_is_at_the_papers_regime_before_it_is_the_highest():
    from types import SimpleNamespace

    from validation.cases.variants import closest

    def variant(name, calibrated, above, peak, at, top):
        return SimpleNamespace(name=name, calibrated=calibrated, exceeds_one_verdict=above,
                               peak_verdict=peak, cor_max_psi1=at, cor_max=top)

    loud = variant("big wall", False, "reproduced", "not reproduced", 8.0, 1.31)
    slow = variant("slow root", True, "reproduced", "not reproduced", 2.0, 1.09)
    flat = variant("flat", True, "not reproduced", "not reproduced", 3.0, 0.998)
    assert closest([loud, flat, slow]).name == "slow root"
    assert closest([loud, flat]).name == "flat"
    assert closest([loud]).name == "big wall" and closest([]) is None


def _meeting_rows(found, base, slope=0.0):
    """Synthetic rows for every cell of ``found``: e(0) = base(lattice) + slope ln(speed)."""
    def rows_of(tasks):
        return [{"status": "ok", "separated": True, "edge_margin": 3.0,
                 "v0_over_c_wall": 10 * t.speed,
                 "cor": base(t.seed) + slope * math.log(t.speed)} for t in tasks]
    return rows_of


def test_the_meetings_cross_the_tables_lattices_with_the_nearest_controls():
    """Section 3's speeds inside the controls' range meet the control nearest in log speed,
    never Psi1 = 0's (their lattices are the table's); each cross-run keeps its lattice and
    takes the other set's speed."""
    from validation.cases import calibrated, normal_regime
    from validation.profiles import profile

    prof = profile("quick")
    oblique, control = calibrated.tasks(prof)
    found = normal_regime.meetings(prof, oblique, control)
    assert [(m["psi1"], m["speeds"]["table"]) for m in found] == [(2.5, 0.001), (1.0, 0.002)]
    for m in found:
        cells = m["cells"]
        for lat, other in (("table", "control"), ("control", "table")):
            own, cross = cells[(lat, lat)], cells[(lat, other)]
            assert [t.seed for t in own] == [t.seed for t in cross]
            assert {t.speed for t in cross} == {m["speeds"][other]}
            assert {t.speed for t in own} == {m["speeds"][lat]}
        assert not {t.seed for t in cells[("table", "table")]} & {
            t.seed for t in cells[("control", "control")]}
    assert len(normal_regime.meeting_tasks(found)) == 2 * (prof.regime_samples
                                                          + 2 * prof.cal.samples)
    # every cell the analysis reads is run by the report, section 1's controls (which section
    # 1 itself may run with the rigid disk) with the elastic disk
    from validation.report import section_tasks
    run = {t.key for ts in section_tasks(prof)[0].values() for t in ts}
    for m in found:
        assert all(t.key in run for cell in m["cells"].values() for t in cell)
        assert all("disk_model" not in dict(t.changes) for t in m["cells"][("control",
                                                                             "control")])


def test_a_meeting_splits_a_difference_into_the_speeds_part_and_the_lattices_part():
    """Lattices 0.025 apart and a speed that barely matters: the page says it is the lattices;
    the same lattices and a speed that matters: it says the sets agree."""
    from types import SimpleNamespace

    from validation.cases import calibrated, normal_regime
    from validation.profiles import profile
    from validation.cases.normal_regime import meeting_table

    prof = profile("quick")
    oblique, control = calibrated.tasks(prof)
    found = normal_regime.meetings(prof, oblique, control)[:1]
    table = {t.seed for t in found[0]["cells"][("table", "table")]}
    c = SimpleNamespace(normal_control=SimpleNamespace(sd=[0.003]))

    def spread(seed):                       # a fixed, lattice-to-lattice spread of sd ~0.01
        return 0.01 * ((seed % 7) - 3) / 2

    res = normal_regime.analyse_meetings(found, _meeting_rows(
        found, lambda s: (0.978 if s in table else 0.953) + spread(s), slope=1e-3))
    (m,) = res
    t, k = m["sets"]
    speed = 1e-3 * math.log(found[0]["speeds"]["table"] / found[0]["speeds"]["control"])
    assert math.isclose(t["speed_part"], speed) and math.isclose(k["speed_part"], speed)
    assert t["speed_part_se"] < 1e-12                   # paired: the lattice spread cancels
    for at in ("table", "control"):
        d = m["lattice_part"][at]
        assert math.isclose(d["difference"], t[f"cor_at_{at}"] - k[f"cor_at_{at}"])
        assert d["se"] == math.hypot(t[f"se_at_{at}"], k[f"se_at_{at}"])
    page = meeting_table(SimpleNamespace(meetings=res), c)
    assert "They differ by their lattices, not by their speeds." in page
    same = normal_regime.analyse_meetings(found, _meeting_rows(
        found, lambda s: 0.965 + spread(s), slope=0.01))
    page = meeting_table(SimpleNamespace(meetings=same), c)
    assert "agree within their se" in page and "differ by their lattices" not in page


def test_the_pages_numbers_are_plain_below_a_million():
    from validation.html import num
    assert [num(180.4, 2), num(99.96, 2), num(1234.5, 3), num(-2345.0, 2)] == [
        "180", "100", "1230", "-2300"]
    assert [num(0.0123, 2), num(3.1e-5, 2), num(5e6, 2), num(None)] == [
        "0.012", "3.1e-05", "5e+06", "–"]


def test_a_kept_solve_is_read_back_by_a_new_run_as_it_was_kept(tmp_path):
    """What the report keeps of its FEM and quasi-static tilts (``validation.kept``): the
    value a rerun reads back is the one the first run used (through JSON), by name and
    inputs, and nothing else matches it."""
    import math

    from validation.kept import Kept
    first = Kept(tmp_path)
    first.put("fem_chord_tilt", {"load": 0.1, "mu": 0.3}, [0.1 + 0.2, None, float("nan")])
    again = Kept(tmp_path)
    assert len(again) == 1 and again.holds("fem_chord_tilt", {"mu": 0.3, "load": 0.1})
    value = again.value("fem_chord_tilt", {"load": 0.1, "mu": 0.3})
    assert value[:2] == [0.1 + 0.2, None] and math.isnan(value[2])
    assert value == first.value("fem_chord_tilt", {"load": 0.1, "mu": 0.3})[:2] + value[2:]
    assert not again.holds("fem_chord_tilt", {"load": 0.1, "mu": 0.30000000000000004})
    assert not again.holds("quasi_static", {"load": 0.1, "mu": 0.3})
    assert not Kept(tmp_path / "other").holds("fem_chord_tilt", {"load": 0.1, "mu": 0.3})
    calls = []
    assert again.solved("quasi_static", {"mu": 0.3}, lambda: calls.append(1) or [1.5]) == [1.5]
    assert Kept(tmp_path).solved("quasi_static", {"mu": 0.3}, lambda: calls.append(1)) == [1.5]
    assert calls == [1]                      # solved once, then read back


def test_the_fem_static_tilt_carries_its_change_on_a_mesh_twice_as_coarse():
    """The quasi-static tilt's FEM chord comes with delta, its change at half the resolution
    (its error, as the twin's rows have theirs); a result kept before delta was measured
    reads back with None."""
    from fem_reference.contact import RESOLUTION, solve_tilt
    from validation.cases.tilt import QuasiStaticTilt, quasi_static
    q, = quasi_static("kuninaka2004", 1.0, 0.2766, 2, load=0.3, mus=(0.6,))
    fine = solve_tilt(0.2766, 0.6, load=0.3, block="paper")
    coarse = solve_tilt(0.2766, 0.6, load=0.3, block="paper", resolution=RESOLUTION / 2)
    assert q.fem_linear == fine.tan_alpha_linear
    assert q.fem_delta == abs(fine.tan_alpha_linear - coarse.tan_alpha_linear) > 0
    assert q.fem_delta < 0.1 * abs(q.fem_linear)
    old = {k: v for k, v in q.to_dict().items() if k != "fem_delta"}
    assert QuasiStaticTilt.from_dict(old).fem_delta is None
