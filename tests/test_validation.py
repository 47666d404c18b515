"""The report's analysis: aggregation leaves out edge-limited impacts; claims follow the data."""

import math

from validation.cases import normal_regime, seed_fig2
from latticeimpact.sweep import aggregate
from validation.report import _claims
from validation.cases import seed_fig4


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


def _fig2(cors, edge_from_psi=math.inf):
    """Two rows (cor +- 0.01) per Psi1; from ``edge_from_psi`` on they are edge-limited."""
    psis = [0.0, 1.0, 2.0, 3.0, 5.0, 8.0]
    rows = [_row(math.degrees(math.atan(p)), c + d, mu=0.05 * p / (1 + p),
                 edge=0.2 if p >= edge_from_psi else 3.0)
            for p, c in zip(psis, cors) for d in (-0.01, 0.01)]
    return seed_fig2.analyse({0.1: rows}, 0.075, "test")


def _verdicts(cors, edge_from_psi=math.inf):
    fig2 = _fig2(cors, edge_from_psi)
    regime = normal_regime.analyse([dict(_row(0.0, cors[0]), task_speed=0.1)])
    return {c["claim"]: c["verdict"] for c in _claims(fig2, seed_fig4.analyse(fig2), regime)}


def test_claims_reproduced_when_the_data_rise_past_one_and_peak_at_five():
    claims = _verdicts([0.95, 0.97, 1.0, 1.03, 1.08, 1.02])
    assert claims["the COR grows with Psi1 = tan(gamma)"] == "reproduced"
    assert claims["the COR exceeds 1 at oblique incidence"] == "reproduced"
    assert claims["the COR peaks near Psi1 = 5"] == "reproduced"
    assert claims["normal-impact COR e(0) = 0.95 at v0 = 0.1 c"] == "reproduced"


def test_claims_not_reproduced_when_the_data_fall():
    claims = _verdicts([0.6, 0.5, 0.45, 0.4, 0.3, 0.2])
    assert claims["the COR grows with Psi1 = tan(gamma)"] == "not reproduced"
    assert claims["the COR exceeds 1 at oblique incidence"] == "not reproduced"
    assert claims["normal-impact COR e(0) = 0.95 at v0 = 0.1 c"] == "not reproduced"


def test_contact_scan_keeps_the_core_force_when_lambda_changes():
    from latticeimpact import preset
    from validation.cases.contact_law import _variants

    base = preset("tiny")
    ell = base.contact.lam / 0.1
    core = base.disk.material.ka * ell           # the preset's pair force at r = l/2
    for name, ch in _variants("tiny"):
        if "lam" in ch:
            force = ch["A"] / ch["lam"] * math.exp(-0.5 * ell / ch["lam"])
            assert math.isclose(force, core, rel_tol=1e-12), name
        if "rc" in ch:
            assert ch["gap"] > ch["rc"]


def test_a_dip_within_the_noise_is_not_a_fall():
    # standard error of each mean: 0.01; the 0.005 dip is well inside 2 se of the difference
    assert _verdicts([0.90, 0.895, 0.93, 0.95, 0.97, 0.96])[
        "the COR grows with Psi1 = tan(gamma)"] == "reproduced"
    assert _verdicts([0.90, 0.80, 0.93, 0.95, 0.97, 0.96])[
        "the COR grows with Psi1 = tan(gamma)"] == "partly"
    assert _verdicts([0.90, 0.91, 0.90, 0.905, 0.91, 0.90])[
        "the COR grows with Psi1 = tan(gamma)"] == "not reproduced"


def test_claims_are_untestable_when_only_small_angles_stay_off_the_walls_edges():
    verdicts = _verdicts([0.2, 0.3, 0.35, 0.4, 0.5, 0.6], 2.0)   # valid only at Psi1 < 2
    for claim in ("the COR grows with Psi1 = tan(gamma)", "the COR exceeds 1 at oblique incidence",
                  "the COR peaks near Psi1 = 5"):
        assert verdicts[claim] == "untestable"
    assert _verdicts([0.2, 0.3, 0.35, 0.4, 0.5, 0.6], 5.0)[
        "the COR grows with Psi1 = tan(gamma)"] == "reproduced"


def test_work_precision_case_runs_and_checks_the_default_fractions(tmp_path):
    """The report's work-precision case end to end on the tiny preset (seconds)."""
    import dataclasses

    from latticeimpact.integrators import SCHEMES
    from latticeimpact.sweep import run_tasks
    from validation.cases import work_precision
    from validation.profiles import profile

    prof = dataclasses.replace(profile("quick"), wp_preset="tiny", wp_chaos_samples=2,
                               wp_angles=(0.0,), wp_fractions=(0.9, 0.3))
    res = work_precision.analyse(prof, run_tasks(work_precision.tasks(prof), workers=1))
    for name, d in res["integrators"].items():
        assert d["default_fraction"] == SCHEMES[name].dt_fraction
        assert d["default_within_tolerance"], d
        assert len(d["points"]) == 2 and all(p["status"] == "ok" for p in d["points"])
    chaos = res["paper_speed"]
    assert chaos["reference"]["count"] == 2
    assert all(v["count"] == 2 and v["dt_mean"] > chaos["reference"]["dt"]
               for v in chaos["integrators"].values())
    work_precision.figure(res, tmp_path / "wp.png")
    assert (tmp_path / "wp.png").stat().st_size > 10_000
