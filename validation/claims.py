"""The paper's claims as data: each with its statement, the paper's value, the test that
judges it, its threshold and the report section that shows it.

A judge takes the report's results and returns ``(verdict, measured, test)``: the verdict
(``reproduced``, ``not reproduced``, ``untestable``, ``not run`` in this profile, or
``calibrated``), one plain sentence of rounded numbers, and the
:class:`validation.stats.Test` (or a dict) behind it.
"""

from __future__ import annotations

import html
import math
import re

from . import stats
from .cases.common import PAPER
from .html import unc

Z_MAX = 2.0
"""A measured value within this many standard errors of the paper's reproduces it."""
P_MAX = 0.05
"""Significance level of the one-sided tests."""


def _untestable(test, what):
    return "untestable", f"{what}: {test.detail.get('needed', 'too few samples')}", test


def calibration(r):
    c = r["calibrated"]
    return ("calibrated", f"used to calibrate the speed: v0/c_wall = {c.v0_over_c_wall:.4f} "
                          f"(95 % interval {c.ci[0]:.4f}–{c.ci[1]:.4f})", None)


def trend(r):
    t = r["calibrated"].tests["trend"]
    if not t.testable:
        return _untestable(t, "trend")
    grows = t.value > 0 and t.p_value < P_MAX
    return ("reproduced" if grows else "not reproduced",
            f"slope de/dΨ1 = {unc(t.value, t.detail['se'])} up to Ψ1 = {t.detail['psi1_max']:g} "
            f"(one-sided p = {t.p_value:.2g}, n = {t.n} impacts, {r['calibrated'].disk} disk)", t)


def exceeds_one(r):
    t = r["calibrated"].tests["exceeds_one"]
    if not t.testable:
        return _untestable(t, "e > 1")
    above = t.detail["angles_above_1"]
    text = (f"largest mean e = {unc(t.value, t.detail['se'])} at Ψ1 = {t.detail['at_psi1']:g}; "
            + (f"e > 1 at Ψ1 = {', '.join(f'{p:g}' for p in above)} (Holm 5 %; " if above else
               f"no angle has e > 1 at 5 % after Holm's correction (smallest p = "
               f"{t.p_value:.2g}; ") + f"{r['calibrated'].disk} disk)")
    return ("reproduced" if above else "not reproduced"), text, t


def peak(r):
    t = r["calibrated"].tests["peak"]
    if not t.testable:
        return _untestable(t, "peak")
    lo, hi = t.interval
    d = t.detail
    # an interior peak needs the interval to exclude the last angle, and "near 5" needs 5 in it
    ok = d["interval_excludes_last"] and d["target_in_interval"]
    where = "an interior maximum" if d["interior"] else "the maximum at the last angle"
    return ("reproduced" if ok else "not reproduced",
            f"{where}, at Ψ1 = {t.value:g} (90 % bootstrap interval {lo:g}–{hi:g}; the last "
            f"angle is the maximum in {100 * d['fraction_at_last_angle']:.0f} % of resamples; "
            f"{r['calibrated'].disk} disk)", t)


def eq2(r):
    fit = r["calibrated"].eq2.get("paper")
    if not fit or "zeta" not in fit:
        return "untestable", "Eq. (2) could not be fitted: " + str(
            (fit or {}).get("fit_error", "too few angles")), fit
    ok = abs(fit["zeta_z"]) <= Z_MAX and abs(fit["eta_rho_z"]) <= Z_MAX
    n = r["calibrated"].eq2["points"]
    return ("reproduced" if ok else "not reproduced",
            f"in the paper's units ζ = {unc(fit['zeta'], fit['zeta_err'])} "
            f"({fit['zeta'] / PAPER['zeta']:.2g} × the paper's, z = {fit['zeta_z']:.1f}), ηρ = "
            f"{unc(fit['eta_rho'], fit['eta_rho_err'])} "
            f"({fit['eta_rho'] / PAPER['eta_rho']:.2g} ×, z = {fit['eta_rho_z']:.1f}); "
            f"a fit to the mean μ at n = {n} angles", {**fit, "n": n})


def eq1(r):
    ways = r["calibrated"].eq1
    if not ways:
        return "untestable", "no normal-impact COR to use as e<sup>α</sup>", None
    paper = ways["paper's formula"]
    best = min(ways, key=lambda k: ways[k]["reduced_chi2"] or math.inf)
    ok = paper["reduced_chi2"] is not None and paper["reduced_chi2"] <= stats.CHI2_MAX
    parts = ", ".join(f"{k}: rms {v['rms_residual']:.3f}, χ²/n {v['reduced_chi2']:.2g}"
                      for k, v in ways.items() if v["rms_residual"] is not None)
    return ("reproduced" if ok else "not reproduced",
            f"residuals of e − Eq. (1): {parts}; closest: {best} (n = {len(paper['points'])} "
            f"angles)", {"n": len(paper["points"]), **ways})


def nu(r):
    el = r["elastic"]
    z = abs(el.nu_disk - PAPER["nu"]) / math.hypot(el.nu_disk_sd, PAPER["nu_sd"])
    n = el.lattice["disk_clamped"]["seeds"]
    return ("reproduced" if z <= Z_MAX else "not reproduced",
            f"ν2D = {unc(el.nu_disk, el.nu_disk_sd)} (sd over n = {n} disk lattices), "
            f"{el.nu_ratio_to_paper:.1f} × the paper's (z = {z:.1f}, a lattice against the "
            f"paper's lattices)", {"z": z, "nu2D": el.nu_disk, "sd": el.nu_disk_sd, "n": n})


def tilt_sign(r):
    if not r["tilt_quasi_static"]:
        return "untestable", "the wall lattice is too coarse for the quasi-static contact", None
    q = max(r["tilt_quasi_static"], key=lambda q: q.mu)
    z = q.lattice / q.lattice_se
    verdict = ("reproduced" if z > Z_MAX else "not reproduced" if z < -Z_MAX else "untestable")
    return (verdict, f"quasi-static tilt at μ = {q.mu:g}: lattice "
                     f"{unc(q.lattice, q.lattice_se)} (se), FEM "
                     + (f"{unc(q.fem_linear, q.fem_delta)} (δ, a mesh twice as coarse)"
                        if q.fem_delta is not None else f"{q.fem_linear:.3f}") + ", "
                     f"paper's formula {q.paper_formula:+.3f}",
            {"z": z, "n": q.seeds, **q.to_dict()})


def literal(r):
    lit = r["literal"]
    a = next((a for a in lit.curve if a["psi1"] == 0.0), None) or {}
    t = stats.against(a.get("cor"), a.get("cor_se"), a.get("count", 0), PAPER["e_normal"],
                      "the mean e(0)")
    if not t.testable:
        verdict, text, t = _untestable(t, "e(0) at the literal speed")
        return verdict, text + (f" (measured e(0) = {t.value:.3f} at v0/c_wall = "
                                f"{lit.v0_over_c_wall:.2f})" if t.value is not None else ""), t
    return ("reproduced" if abs(t.detail["t"]) <= Z_MAX else "not reproduced",
            f"e(0) = {unc(t.value, t.detail['se'])} (se, n = {t.n} impacts) at v0/c_wall = "
            f"{lit.v0_over_c_wall:.2f}: {abs(t.detail['t']):.0f} se "
            f"{'below' if t.detail['t'] < 0 else 'above'} 0.95", t)


SLOW_ROOT = "paper-slow"


def slow_root(r):
    """e > 1 and a peak near 5 at the other speed where e(0) = 0.95 (section 2's study)."""
    v = next((v for v in r.get("variants") or [] if v.id == SLOW_ROOT), None)
    if v is None:
        return "not run", "measured in the paper profile's study only", None
    both = v.exceeds_one_verdict == v.peak_verdict == "reproduced"
    if "untestable" in (v.exceeds_one_verdict, v.peak_verdict):
        verdict = "untestable"
    else:
        verdict = "reproduced" if both else "not reproduced"
    lo, hi = v.peak.get("interval") or (None, None)
    n = f"{min(v.n)}–{max(v.n)}" if v.n and min(v.n) < max(v.n) else f"{v.n[0] if v.n else 0}"
    return (verdict,
            f"at v0/c_wall = {v.v0_over_c_wall:.4f} ({n} lattices per angle, {v.disk} "
            f"disk): largest mean e = {v.cor_max:.3f} at Ψ1 = {v.cor_max_psi1:g} (e > 1: "
            f"{v.exceeds_one_verdict}, Holm 5 %); peak interval {lo:g}–{hi:g} (90 %)"
            if v.cor_max is not None and lo is not None else "no valid impacts",
            {"n": sum(v.n or ()), "exceeds_one": v.exceeds_one, "peak": v.peak})


def _continuum_test(r, name, what):
    """Section 9's result, its test ``name``, and the verdict where it cannot be judged (not
    run in this profile, or untestable), else None."""
    c = r.get("continuum")
    if c is None:
        return None, None, ("not run", "not run in this profile (§9)", None)
    t = c.tests.get(name)
    if t is None:
        return c, None, ("not run", f"not run for preset {c.preset} (§9)", None)
    return c, t, (None if t.testable else _untestable(t, what))


def converges(r):
    """The lattice's e against its FEM twin's, extrapolated to l -> 0 (section 9)."""
    c, t, early = _continuum_test(r, "converges", "convergence")
    if early:
        return early
    psi0 = c.gaps[0]
    every = int(t.value) == t.detail["angles"]
    return ("reproduced" if every else "not reproduced",
            f"K = {', '.join(map(str, c.refines))}: the gap e − e_FEM falls toward 0 at "
            f"{int(t.value)} of {t.detail['angles']} angles; at Ψ1 = 0 it is "
            f"{unc(psi0['gap'][str(min(c.refines))], psi0['gap_se'][str(min(c.refines))])} at "
            f"K = {min(c.refines)} and "
            f"{unc(psi0['gap'][str(max(c.refines))], psi0['gap_se'][str(max(c.refines))])} at "
            f"K = {max(c.refines)}, ∝ (ℓ/R)<sup>p</sup>, p = "
            f"{unc(psi0['exponent'], psi0['exponent_se'])} "
            f"(rigid disk, the calibrated speed, {c.samples} lattices per angle and K)", t)


def gain_survives(r):
    """The oblique gain extrapolated to l -> 0 against the FEM twin's (section 9)."""
    c, t, early = _continuum_test(r, "gain_survives", "gain")
    if early:
        return early
    at = t.detail["gain_at"]
    k = max(c.refines)
    fine = "; ".join(f"Ψ1 = {float(p):g}: {unc(*g)}" for p, g in t.detail["finest"].items())
    falls = [p for p, v in t.detail["verdicts"].items() if v == "converges"]
    return ("reproduced" if at else "not reproduced",
            f"the paired gain at K = {k}: {fine}; " + (
                f"it survives the limit at Ψ1 = {', '.join(f'{p:g}' for p in at)}" if at else
                f"its excess over the frictionless twin's (≈ 0) falls toward 0 with ℓ/R at "
                f"{len(falls)} of {len(t.detail['verdicts'])} angles"), t)


def _row_place(q):
    return f"{q['disk']} disk, {q['regime']} speed, μ_c = {q['level']}, Ψ1 = {q['psi1']:g}"


def friction_gain(r):
    """The FEM twin with Coulomb friction: a gain over its own normal control (section 9)."""
    c, t, early = _continuum_test(r, "friction_gain", "the gain with friction")
    if early:
        return early
    d = t.detail
    at, above = d["gain_at"], d["exceeds_one_at"]
    best = max(at, key=lambda q: q["value"]) if at else None
    return ("reproduced" if at else "not reproduced",
            f"{int(t.value)} of {t.n} rows (disk, speed, μ_c, Ψ1) gain more than 2δ over the "
            "twin's own normal control at v0 cos γ (δ: the change on a mesh twice as coarse)"
            + (f"; the largest, {best['value']:+.4f} (δ = {best['delta']:.1e}), at "
               f"{_row_place(best)}" if best else
               f"; the largest gain is {d['largest']:+.4f}" if d["largest"] is not None else "")
            + "; a continuum e exceeds 1 by 2δ "
            + (f"at {'; '.join(_row_place(q) for q in above)}" if above else "in no row")
            + (f" (largest e {d['largest_cor']:.4f})" if d["largest_cor"] is not None else ""),
            t)


def eq1_fem(r):
    """The paper's Eq. (1) with the FEM impact's own x_a, x_c and mu (section 9)."""
    c, t, early = _continuum_test(r, "friction_eq1", "Eq. (1) on the FEM")
    if early:
        return early
    fits = t.detail["fits"]
    names = {"paper": "the paper's tilt", "johnson": "Johnson's tilt",
             "surface": "the FEM surface's own tilt"}
    parts = "; ".join(f"{names[k]}: χ²/n = {f['reduced_chi2']:.3g}, rms {f['rms_residual']:.2g}"
                      for k, f in fits.items() if f["reduced_chi2"] is not None)
    return ("reproduced" if fits["paper"]["follows"] else "not reproduced",
            f"e_FEM − Eq. (1), e<sup>α</sup> the twin's normal control, in units of δ (the "
            f"change on a mesh twice as coarse), over {t.n} rows: {parts} (it follows where "
            f"χ²/n ≤ {stats.CHI2_MAX:g})", t)


def slow_root_survives(r):
    """e > 1 at the slow root, refined toward the continuum (section 9)."""
    c, t, early = _continuum_test(r, "slow_root_survives", "e > 1 in the limit")
    if early:
        return early
    d = t.detail
    top = "; ".join(f"K = {k}: {unc(q['cor'], q['cor_se'])} at Ψ1 = {q['psi1']:g}"
                    for k, q in d["largest"].items())
    at = d["survives_at"]
    return ("reproduced" if at else "not reproduced",
            f"the largest mean e at v0/c_wall = "
            f"{c.slow_root['fixed']['speeds'][str(min(c.refines))]:.4f}: {top}; "
            + (f"e > 1 survives the limit at Ψ1 = {', '.join(f'{p:g}' for p in at)}" if at else
               f"e − 1 falls toward 0 or below it with ℓ/R at every one of "
               f"{len(d['verdicts'])} angles, or no model fits") + " (rigid disk, "
            f"{c.samples} lattices per angle and K)", t)


def corrugation_carries(r):
    """Which part of the surface's tilt carries the lattice's gain (section 9)."""
    c, t, early = _continuum_test(r, "corrugation_carries", "the gain's anatomy")
    if early:
        return early
    names = {"calibrated": "calibrated speed", "slow": "slow root"}
    rows = []
    for name, st in c.anatomy["sets"].items():
        for k, q in st["by_k"].items():
            g = q["regression"]
            if g["beta"]:
                rows.append(f"{names.get(name, name)} K = {k}: β_c − β_s = "
                            f"{unc(g['difference'], g['difference_se'])} (n = {g['n']})")
    d = t.detail
    every = int(t.value) == len(d["of"])
    smooth = ", ".join(f"{names.get(s, s)} K = {k}" for s, k in d["smooth_at"])
    return ("reproduced" if every else "not reproduced",
            f"the corrugation carries the gain at {int(t.value)} of {len(d['of'])} (speed, K)"
            + (f", the smooth part at {smooth}" if smooth else "") + ": " + "; ".join(rows)
            + " (z > 2 decides)", t)


CLAIMS = [
    ("normal-impact COR e(0) = 0.95", "0.95", "calibrated regime", calibration, "calibrated"),
    ("the COR grows with Ψ1 = tan γ", "grows up to Ψ1 ≈ 5", "calibrated regime", trend,
     "calibrated"),
    ("the COR exceeds 1 at oblique incidence", "e > 1", "calibrated regime", exceeds_one,
     "calibrated"),
    ("the COR peaks near Ψ1 = 5", "peak at Ψ1 ≈ 5", "calibrated regime", peak, "calibrated"),
    ("Eq. (2) fits μ(Ψ1) with ζ = 0.317, ηρ = 0.0416", "ζ = 0.317, ηρ = 0.0416 c/R",
     "calibrated regime", eq2, "calibrated"),
    ("Eq. (1) with the paper's tilt reproduces e(Ψ1)", "the solid curve of Fig. 2",
     "calibrated regime", eq1, "calibrated"),
    ("the lattice's Poisson ratio is ν = 0.075", "0.0750 ± 0.0011", "band test", nu,
     "elastic"),
    ("friction tilts the surface so that its normal turns toward the incoming disk",
     "tan α > 0 (the paper's formula)", "quasi-static contact", tilt_sign, "tilt"),
    ("e(0) = 0.95 at the literal v0 = 0.1 c", "0.95", "literal reading", literal, "literal"),
    ("the COR exceeds 1 and peaks near Ψ1 = 5, at the slow speed where e(0) = 0.95 too",
     "e > 1, peak at Ψ1 ≈ 5", "calibrated regime, slow root", slow_root, "variants"),
    ("the lattice is an elastic continuum: its COR converges to elasticity's as it is refined",
     "the study is 'based upon the theory of elasticity'", "continuum limit", converges,
     "continuum"),
    ("the oblique gain survives the continuum limit",
     "the rise is elastic: a tilt of the wall's surface (Eq. (1))", "continuum limit",
     gain_survives, "continuum"),
    ("Coulomb friction gives an oblique gain in the continuum",
     "the rise comes from the tilt of a sliding contact", "continuum twin with friction",
     friction_gain, "continuum"),
    ("Eq. (1) predicts the continuum's e", "the tilt estimated 'by the theory of elasticity'",
     "continuum twin with friction", eq1_fem, "continuum"),
    ("e > 1 at the slow root survives the continuum limit", "e > 1",
     "continuum limit, slow root", slow_root_survives, "continuum"),
    ("the lattice's gain is carried by its corrugation",
     "a smooth elastic tilt (Eq. (1)); this claim is the alternative to it",
     "continuum limit, calibrated speed and slow root",
     corrugation_carries, "continuum"),
]
"""``(claim, paper, regime, judge, section)`` for each claim, in the report's order."""


UNDECIDED = ("untestable", "not run")
"""The verdicts that leave a claim open in the profile that was run."""
DECIDING_PROFILE = "paper"
"""The profile with the paper's sample sizes, every section and the whole study: the one that
decides the claims a smaller profile leaves open (the README's claims table is its run)."""


def judge(results) -> list[dict]:
    """Every claim of :data:`CLAIMS` judged on ``results``: its verdict, the measured
    sentence, the test, and ``decided_by``, the profile that would decide a claim this
    profile left open (None where it was decided, or where no profile decides it)."""
    out = []
    for claim, paper, regime, fn, section in CLAIMS:
        verdict, measured, test = fn(results)
        if hasattr(test, "to_dict"):
            test = test.to_dict()
        open_here = verdict in UNDECIDED and results.get("profile") != DECIDING_PROFILE
        out.append({"claim": claim, "paper": paper, "regime": regime, "verdict": verdict,
                    "measured": measured, "test": test, "section": section,
                    "decided_by": DECIDING_PROFILE if open_here else None})
    return out


def profile_note(profile: str, claims: list[dict]) -> str:
    """What this profile decides, and the command that decides the rest (plain text)."""
    left = [c for c in claims if c["verdict"] in UNDECIDED]
    decided = len(claims) - len(left)
    text = f"The {profile} profile decides {decided} of the {len(claims)} claims."
    if not left:
        return text
    later = [c for c in left if c["decided_by"]]
    if later:
        text += (f" Of the {len(left)} it leaves open (untestable at its sample sizes, or not "
                 f"run), {len(later)} are decided by the {DECIDING_PROFILE} profile, the "
                 f"README's table: python -m validation.report --profile {DECIDING_PROFILE} "
                 "--out DIR.")
    if len(later) < len(left):
        text += (f" {len(left) - len(later)} stay open even there; each row says what its "
                 "test would need.")
    return text


_TAG = re.compile(r"<[^>]+>")


def plain(text: str) -> str:
    """``text`` without its HTML: ``(ℓ/R)<sup>p</sup>`` becomes ``(ℓ/R)^p``."""
    return html.unescape(_TAG.sub("", text.replace("<sup>", "^")))


def terminal_summary(report: dict) -> str:
    """The verdicts as plain lines, and :func:`profile_note`."""
    lines = []
    for c in report["claims"]:
        later = (f" [decided by --profile {c['decided_by']}]" if c["decided_by"] else "")
        lines.append(f"  {c['verdict']:>15}: {c['claim']} ({c['regime']}): "
                     f"{plain(c['measured'])}{later}")
    lines.append(profile_note(report["profile"], report["claims"]))
    return "\n".join(lines)
