"""``python -m validation.report [--profile quick|paper] [--out DIR]``: the validation report.

Runs (or reuses, from ``DIR/store``) every impact the report needs, compares the lattice with
the theory and the paper, and writes ``DIR/index.html`` with its PNG figures and
``DIR/report.json`` with every number.  The page leads with the paper at its calibration point
and a summary of the verdicts (:mod:`validation.claims`); each section below is one function
of the results, and every number in its text comes from them.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import math
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from fem_reference.contact import solve_tilt
from latticeimpact.model.scene import EDGE_MARGIN_MIN
from latticeimpact.runs.sweep import Store, run_tasks

from . import claims as C
from . import stats
from . import html as H
from .cases import (calibrated, contact_law, elastic, hard_cases, normal_regime, rigid,
                    seed_fig2, tilt, variants, work_precision)
from .cases.common import PAPER, angle_tasks
from .profiles import profile as get_profile

log = logging.getLogger("validation.report")


def _commit():
    root = Path(__file__).resolve().parent.parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip() != ""
        return sha + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _versions():
    import matplotlib
    import numba
    import scipy
    import skfem
    return {"python": platform.python_version(), "numpy": np.__version__,
            "numba": numba.__version__, "scipy": scipy.__version__,
            "scikit-fem": getattr(skfem, "__version__", "unknown"),
            "matplotlib": matplotlib.__version__}


def _fem_tilt(load, mu, nu):
    """The FEM's chord tilt on the seed's wall; None where the small-strain contact does not
    hold (a load past the solver's range), which the tables then mark '–'."""
    try:
        return solve_tilt(nu, mu, load=load, block="seed").tan_alpha_linear
    except ValueError:
        return None


# ---------------------------------------------------------------------------------------------
# sections: each takes the results and returns (anchor, title, html)


def _header(r):
    c, s = r["calibrated"], r["setup"]
    return (f"<p>Profile <b>{r['profile']}</b>, commit <code>{r['commit']}</code>, "
            f"{r['wall_time_s']:.0f} s on {s['machine']['cpus']} cores. Preset "
            f"<b>{s['preset']}</b>: a 400-particle random-lattice disk on a 2000-particle wall "
            "8R × 2R, sides and bottom fixed (Kuninaka &amp; Hayakawa, arXiv:cond-mat/0310094).</p>"
            f'<p class="note"><b>Regime.</b> The impact speed is <b>calibrated</b> on the '
            f"paper's one number for its regime, the normal-impact COR e(0) = 0.95: "
            f"v0/c_wall = {c.v0_over_c_wall:.4f} (95 % interval {c.ci[0]:.4f}–{c.ci[1]:.4f}), "
            f"v0 = {c.speed:.5f} c. Nothing else is adjusted; every other claim below is a "
            "prediction at that speed.</p>")


def _summary(r):
    cols = [H.Col("claim", "the paper's claim", lambda q: q["claim"]),
            H.Col("paper", "what the paper reports", lambda q: q["paper"]),
            H.Col("measured", "this report's measurement and its test",
                  lambda q: f'{q["measured"]} (<a href="#{q["section"]}">§</a>)'),
            H.Col("verdict", "reproduced, not reproduced, untestable (too few samples for "
                  "the test), or calibrated (used to fix the speed)",
                  lambda q: H.verdict(q["verdict"]))]
    return H.table(r["claims"], cols).replace("<table>", '<table class="summary">', 1)


def _calibrated_section(r):
    c = r["calibrated"]
    n = min(c.cor.n) if c.cor.n else 0
    rows = [{"psi1": p, "e": e, "e_se": se, "e_sd": sd, "n": k} for p, e, sd, se, k in
            zip(c.cor.psi1, c.cor.mean, c.cor.sd, c.cor.se, c.cor.n)]
    for row, key in ((c.normal_control, "ctrl"), (c.gain, "gain"), (c.mu, "mu")):
        vals = dict(zip(row.psi1, zip(row.mean, row.se)))
        for q in rows:
            q[key], q[key + "_se"] = vals.get(q["psi1"], (None, None))
    left = {p: ", ".join(f"{k}: {v[p]}" for k, v in c.left_out.items() if p in v)
            for p in c.cor.psi1}
    table = H.table(rows, [
        H.col("Ψ1", "psi1", "tan γ, the incident angle's tangent"),
        H.col_unc("e", "e", "e_se", "mean COR over the valid lattices ± its standard error"),
        H.col("sd", "e_sd", "sample standard deviation of e over the lattices", 2),
        H.col("n", "n", "valid lattices (contact ≥ 1 R from the wall's fixed sides)"),
        H.col_unc("e normal at v0 cos γ", "ctrl", "ctrl_se", "the same lattices hitting "
                  "normally at the oblique impact's normal speed, mean ± se"),
        H.col_unc("oblique gain", "gain", "gain_se", "e − e normal at v0 cos γ, paired by "
                  "lattice, mean ± se"),
        H.col_unc("μ", "mu", "mu_se", "|J_t| / |J_n|, mean ± se"),
        H.Col("left out", "impacts not in the means, by outcome", lambda q: left[q["psi1"]])])
    return H.section(
        "calibrated", "1. The paper at its calibration point",
        H.figure("fig2_calibrated.png", f"<b>Fig. 2 at the calibrated speed.</b> Circles: mean "
                 f"e over n ≥ {n} lattices per angle. Squares: the same lattices at normal "
                 "incidence and the normal speed v0 cos γ. Every bar is ± se of the mean (the "
                 "table gives the sd over the lattices). Line: the "
                 "seed's Eq. (1) with e<sup>α</sup> = 0.95 and the seed's tilt formula at the "
                 "measured μ, x<sub>a</sub>, x<sub>c</sub> and the lattice's ν."),
        H.figure("fig4_calibrated.png", "<b>Fig. 4 at the calibrated speed.</b> Circles: mean "
                 "μ ± se for Ψ1 &gt; 0 (at Ψ1 = 0, where nothing drives the disk sideways, μ = "
                 f"{H.unc(c.mu.mean[0], c.mu.se[0])} is the noise floor). Solid: Eq. (2) with "
                 "the paper's constants, in the paper's units (c<sub>paper</sub> = v0 / 0.1), "
                 "at the measured e(Ψ1). Dashed: Eq. (2) fitted."),
        table, _tests_table(c), _eq_tables(c))


def _tests_table(c):
    rows = [dict(t.to_dict(), key=k) for k, t in c.tests.items()]
    return H.table(rows, [
        H.col("test", "name", "what was computed"),
        H.col("statistic", "statistic", "the quantity the test is about"),
        H.col("value", "value", "its measured value", 4),
        H.Col("p or interval", "one-sided p-value, or the bootstrap interval",
              lambda t: H.num(t["p_value"], 2) if t["interval"] is None else
              f"{t['interval'][0]:g}–{t['interval'][1]:g}"),
        H.col("n", "n", "impacts the test used"),
        H.col("testable", "testable", "enough samples for the test")],
        caption="The tests behind the verdicts")


def _eq_tables(c):
    e1 = [{"way": k, **v} for k, v in c.eq1.items()]
    out = H.table(e1, [
        H.col("tilt used in Eq. (1)", "way", "where tan α comes from"),
        H.col("rms residual", "rms_residual", "root mean square of e − Eq. (1) over Ψ1 > 0"),
        H.col("χ²/n", "reduced_chi2", "mean of ((e − Eq. (1)) / se)²; ≈ 1 if Eq. (1) follows "
              "the data within its noise", 3)], caption="Eq. (1), three readings of its tilt")
    fits = [{"units": k, **v} for k, v in c.eq2.items() if isinstance(v, dict) and "zeta" in v]
    return out + H.table(fits, [
        H.col("units", "units", "lattice: c; paper: c_paper = v0 / 0.1"),
        H.col_unc("ζ", "zeta", "zeta_err", "fitted ζ ± 1σ (paper: 0.317)"),
        H.col_unc("ηρ", "eta_rho", "eta_rho_err", "fitted ηρ ± 1σ, in c/R of the units "
                  "(paper: 0.0416)")], caption="Eq. (2) fitted to μ(Ψ1)")


# the study's two tables (section 2): each variant's set-up, and the claims at its speed
_VARIANT_NAME = H.col("variant", "name", "the one choice changed from the seed's reading")
VARIANT_SETUP = [
    _VARIANT_NAME, H.col("choice", "choice", "which of the seed's open choices it is"),
    H.col("v0/c_wall", "v0_over_c_wall", "its own calibration on e(0) = 0.95 (a "
          "calibration of the speed, nothing else), or, where 0.95 is out of its reach, "
          "the speed of its largest e(0)", 3),
    H.col("95 % interval", "ci_text", "of the calibrated v0/c_wall"),
    H.col("ν2D disk", "nu_disk", "band test, gauge section", 2),
    H.col("ν2D wall", "nu_wall", "band test, gauge section", 2),
    H.col("rms (wall)", "wall_rms", "rms height of the wall's top surface over its "
          "spacing (0 for a row)", 2),
    H.col("contact (R/c)", "contact_time", "normal-impact contact time at the calibrated "
          "speed", 3),
    H.col("wall mode (R/c)", "wall_period", "period of the wall's lowest mode (fixed sides "
          "and bottom)", 3),
    H.col("wall share", "wall_share", "the wall's energy after a normal impact, of the "
          "initial energy", 2)]
VARIANT_RESULTS = [
    _VARIANT_NAME,
    H.col_unc("μ(2)", "mu_at_2", "mu2_se", "μ at Ψ1 = 2, mean ± se"),
    H.col_unc("μ(5)", "mu_at_5", "mu5_se", "μ at Ψ1 = 5, mean ± se"),
    H.col_unc("e(5)", "cor_at_5", "cor5_se", "e at Ψ1 = 5, mean ± se"),
    H.col_unc("gain(5)", "gain5", "gain5_se", "e(5) − e of the same lattices hitting "
              "normally at v0 cos γ, paired, mean ± se"),
    H.col("max e", "cor_max", "the largest per-angle mean e", 4),
    H.col("at Ψ1", "cor_max_psi1", "where it is"),
    H.Col("peak [90 %]", "bootstrap interval of the Ψ1 of the maximum", lambda q: "–" if
          not q["peak_interval"] else "–".join(f"{x:g}" for x in q["peak_interval"])),
    H.Col("e > 1", "one-sided t test per angle, Holm 5 %",
          lambda q: H.verdict(q["exceeds_one_verdict"])),
    H.Col("peak near 5", "the 90 % interval excludes the last angle and holds Ψ1 = 5",
          lambda q: H.verdict(q["peak_verdict"])),
    H.col("n", "n_text", "valid lattices per angle (fewest–most): each angle grows until "
          "its se of e meets the target, or to the profile's cap"),
    H.col("se target", "se_text", "angles whose se of e meets the target; where some do "
          "not, the most lattices an angle would need at its sd")]


def _variants_section(r):
    vs, bend = r["variants"], r["bending"]
    if not vs:
        return H.section("variants", "2. What the seed's unstated choices do",
                         "<p>Not in this profile.</p>")
    rows = []
    for v in vs:
        q = v.to_dict()
        q["ci_text"] = (f"{v.ci[0]:.4f}–{v.ci[1]:.4f}" if v.calibrated else
                        "not reachable: at max e(0)")
        if v.calibrated and not v.calibration_samples:
            q["ci_text"] += " (stored regime, §1)"
        q["mu2_se"], q["mu5_se"], q["cor5_se"] = (v.at("mu_se", 2.0), v.at("mu_se", 5.0),
                                                  v.at("cor_se", 5.0))
        q["gain5"], q["gain5_se"] = v.at("gain", 5.0), v.at("gain_se", 5.0)
        q["n_text"], q["se_text"] = _sample_text(v)
        rows.append(q)
    failures = "".join(f"<li><b>{v.name}</b> cannot reach e(0) = 0.95: {v.failure}.</li>"
                       for v in vs if v.failure)
    n = max((k for v in vs for k in v.n), default=0)
    psis = sorted({p for v in vs for p in v.psi1})
    return H.section(
        "variants", "2. What the seed's unstated choices do",
        "<p>Each variant changes one choice that the seed leaves open, is calibrated again on "
        "e(0) = 0.95 (each choice moves e(0)), and is then measured at its own speed against "
        f"Ψ1 = {', '.join(f'{p:g}' for p in psis)}, with "
        f"{max(v.calibration_samples for v in vs)} lattices per calibration speed (the seed's "
        "reading keeps the stored calibration of §1, and so §1's impacts). Each angle starts "
        "with a first batch of lattices and gets more, in rounds sized from its sd, until the "
        f"standard error of its mean e is at most {vs[0].se_target:g} or it holds "
        f"{vs[0].max_samples} lattices; the table says which angles met the target, and what "
        "the others would need.</p>",
        H.table(rows, VARIANT_SETUP, caption="Each variant's calibration and construction"),
        f"<ul>{failures}</ul>" if failures else "",
        H.table(rows, VARIANT_RESULTS, caption="At its calibrated speed: the paper's claims"),
        H.figure("variants.png", "e (left) and μ (right) against Ψ1 for each variant at its "
                 f"own calibrated speed: mean ± se over up to {n} lattices per angle."),
        _what_it_would_take(vs), _bounce(vs), _bending(bend))


BOUNCE = [
    _VARIANT_NAME, H.col("Ψ1", "psi1", "tan γ"), H.col("n", "n", "valid lattices"),
    H.col("R²", "r2", "of the fit e = a + b J_t/J_n over the lattices at this angle", 3),
    H.col_unc("slope b", "slope", "slope_se", "fitted, ± se"),
    H.col("bounce's b", "slope_bounce", "−(1 + a) Ψ1: a frictionless bounce off a plane "
          "tilted by tan α = −J_t/J_n", 3),
    H.col_unc("a = e_α", "intercept", "intercept_se", "the fit's intercept: e at no tilt"),
    H.col_unc("⟨J_t/J_n⟩", "tau", "tau_se", "mean signed impulse ratio (negative: against "
              "the incoming motion)"),
    H.col("tilt's part of e", "tilt_share", "b ⟨J_t/J_n⟩: mean e = a + this", 3)]


def _bounce(vs):
    """The oblique e as a bounce off a tilted plane: each variant's fit at Psi1 = 2 and 5,
    the collapse figure, and a sentence on how well the tilt explains e."""
    rows = [dict(b, name=v.name) for v in vs for b in v.bounce
            if b.get("testable") and b["psi1"] in (2.0, 5.0)]
    if not rows:
        return ""
    follows, strays = [], []
    for v in vs:
        b = v.bounce_verdict
        if b:
            (follows if b["follows"] else strays).append(
                f"{v.name} (R² {b['r2']:.2f}, slope {b['slope_ratio']:.2f} of the bounce's)")
    return "".join((
        "<p>Where the spread of e over the lattices, and e > 1, come from. A frictionless "
        "bounce off a plane tilted by tan α = −J_t/J_n, with a normal COR e_α along its "
        "normal, gives e ≈ e_α − (1 + e_α) Ψ1 J_t/J_n (the seed's Eq. (1) with no friction in "
        "the tilted frame). The fit e = a + b J_t/J_n over the lattices at each angle (at "
        f"least {stats.MIN_PER_ANGLE}) tests it: a variant follows the bounce if, over its "
        f"angles, the median R² is at least {variants.BOUNCE_R2:g} and the median b is "
        f"within {variants.BOUNCE_SLOPE:.0%} of −(1 + a) Ψ1. There, μ = |J_t|/|J_n| is the "
        "tilt of the contact plane, not sliding friction, and a mean e above e_α is a mean "
        "tilt against the incoming motion (⟨J_t/J_n⟩ < 0), the seed's explanation of e > 1. "
        f"<b>Follow the bounce:</b> {', '.join(follows) or 'none'}. <b>Do not</b>, so e there "
        f"is not the tilt alone: {', '.join(strays) or 'none'}.</p>",
        H.table(rows, BOUNCE, caption="e against the impulse's tilt, at Ψ1 = 2 and 5"),
        H.figure("variants_bounce.png", "Every oblique impact of the study, collapsed: "
                 "(e − e_α)/(1 + e_α) against −Ψ1 J_t/J_n, with e_α each angle's fitted "
                 "intercept. The diagonal (slope 1, not fitted) is a frictionless bounce off "
                 "a tilted plane.")))


def _sample_text(v):
    """A variant's lattices per angle, and how many of its angles meet the se target."""
    n = f"{min(v.n)}–{max(v.n)}" if min(v.n) != max(v.n) else f"{v.n[0]}"
    met = sum(se is not None and se <= v.se_target for se in v.cor_se)
    short = [k for k, se in zip(v.needed, v.cor_se) if k and (se is None or se > v.se_target)]
    text = f"{met}/{len(v.cor_se)} at ≤ {v.se_target:g}"
    return n, text + (f"; needs up to {max(short)}" if short else "")


def _bending(bend):
    """The bending springs at nu2D = 0.075: their ratio, and their continuum check."""
    if "disk" not in bend:
        return ""
    check = bend.get("check") or {}
    text = (
        f"<p>Bending springs V = k<sub>θ</sub>(θ − θ<sub>0</sub>)²/2 on every Delaunay angle "
        f"reach ν<sub>2D</sub> = 0.075 at k<sub>θ</sub>/(k<sub>a</sub> ℓ²) = "
        f"{bend['disk']['ratio']:.3f} (disk) and {bend['wall']['ratio']:.3f} (wall); the "
        f"study uses their mean, {bend['ratio']:.3f}, for both bodies. The continuum check "
        "at that ratio: the band's grip bias (full-length over gauge ν) is "
        + ", ".join(f"{check[b]['lattice_bias']:.2f} for the {b} lattice against "
                    f"{check[b]['fem_bias']:.2f} for the FEM at its ν" for b in ("disk", "wall")
                    if b in check) + ".</p>")
    tilt_rows = check.get("tilt") or []
    return text + (H.table(tilt_rows, [
        H.col("μ", "mu", "imposed friction"),
        H.col_unc("lattice chord", "lattice", "lattice_se", "bending lattice, paired with "
                  "its own μ = 0 tilt, mean ± se"),
        H.col("FEM chord", "fem_linear", "the FEM at the bending lattice's ν, E and load", 3),
        H.col("seeds", "seeds", "wall lattices")],
        caption="Quasi-static tilt of the bending wall lattice against the FEM")
        if tilt_rows else "")


def _what_it_would_take(vs):
    """Which choices move e and mu toward the paper, by how much, and whether any variant
    reproduces both claims, from the table's numbers."""
    base = next((v for v in vs if v.name == "seed's reading"), None)
    lines = []
    for v in vs:
        if v is base or base is None:
            continue
        parts = []
        for field, label in (("cor", "e(5)"), ("mu", "μ(5)")):
            a, b = v.at(field, 5.0), base.at(field, 5.0)
            sa, sb = v.at(f"{field}_se", 5.0), base.at(f"{field}_se", 5.0)
            if a is None or b is None:
                continue
            se = math.hypot(sa or 0.0, sb or 0.0) or None
            z = (a - b) / se if se else None
            # the paper has e > 1 and mu ~ 0.03-0.04 at Psi1 = 5: both above the seed's reading
            where = ("" if z is None or abs(z) < 2 else
                     ", toward the paper" if z > 0 else ", away from the paper")
            parts.append(f"{label} {'+' if a >= b else '−'}{H.unc(abs(a - b), se)}"
                         + (f" (z = {z:.1f}{where})" if z is not None else ""))
        if parts:
            lines.append(f"<li><b>{v.name}</b>: {', '.join(parts)}</li>")
    unreachable = [v.name for v in vs if not v.calibrated]
    if unreachable:
        lines.append(f"<li>e(0) = 0.95 is out of reach of <b>{', '.join(unreachable)}</b> at any "
                     "speed tried: these rows are at their largest e(0), not at the paper's "
                     "regime.</li>")
    resonant = [f"{v.name} {v.contact_time / v.wall_period:.2f}" for v in vs
                if v.contact_time and v.wall_period]
    if resonant:
        lines.append("<li>Normal-impact contact time over the period of the wall's lowest "
                     f"mode: {', '.join(resonant)}. Near 1, the contact lasts one period of "
                     "the whole wall: the wall rings as a resonator and hands energy back, "
                     "rather than carrying it away as a half-space would.</li>")
    both = [v.name for v in vs if v.calibrated
            and v.exceeds_one_verdict == v.peak_verdict == "reproduced"]
    best = variants.closest(vs)
    if both:
        end = (f"<p><b>{', '.join(both)}</b> reproduce{'s' if len(both) == 1 else ''} both e > 1 "
               "and a peak near Ψ1 = 5 at e(0) = 0.95.</p>")
    elif best is not None:
        end = ("<p><b>No variant reproduces e > 1 with a peak near Ψ1 = 5 at e(0) = 0.95.</b> "
               f"The closest is <b>{best.name}</b> ("
               + ("calibrated on e(0) = 0.95" if best.calibrated else "e(0) = 0.95 out of "
                  "reach") + f"): its largest mean e is {H.num(best.cor_max, 4)} at Ψ1 = "
               f"{best.cor_max_psi1:g} (e > 1: {best.exceeds_one_verdict}; peak near 5: "
               f"{best.peak_verdict}).</p>")
    else:
        end = ""
    return ("<p>What each choice does, against the seed's reading at Ψ1 = 5 (difference ± "
            "combined se; independent lattices):</p><ul>" + "".join(lines) + "</ul>" + end)


def _normal_section(r):
    nr = r["normal_regime"]
    c = r["calibrated"]
    return H.section(
        "normal", "3. Normal impacts: e(0) against the impact speed",
        H.figure("normal_regime.png", "Top left: mean e(0) ± se over "
                 f"{r['setup']['regime_samples']} lattices against v0/c_wall (circles), and "
                 "against k_wall/k_disk at v0 = 0.1 c (squares); the band marks the "
                 "calibrated speed and its 95 % interval. Top right: e(0) against "
                 "k_wall/k_disk. Bottom: the slow end, this section's lattices (blue circles, "
                 "the table) against §1's normal controls (green squares, each speed its own "
                 "angle's lattices); open marks: each set of lattices at the other's speed, "
                 "where they meet. Every bar is ± se of the mean."),
        H.table(nr.points, [
            H.col("v0/c_wall", "v0_over_c_wall", "impact speed over the wall's sound speed"),
            H.col_unc("e(0)", "cor", "cor_se", "mean ± se over the valid lattices"),
            H.col("sd", "cor_sd", "sd over the lattices", 2),
            H.col("n", "count", "valid lattices"),
            H.col("penetration (R)", "penetration_max", "deepest point of the disk below the "
                  "undeformed wall top, from its centre of mass (negative: never reached)", 3),
            H.col("contact (R/c)", "contact_duration", "contact duration")],
            caption=_lattices_caption(nr)),
        _slow_end(c, nr), _meetings(nr, c))


def _lattices_caption(nr):
    n = max((q["total"] for q in nr.points), default=0)
    shared = ("" if not nr.shared_with_psi0 else " (§1's lattices at Ψ1 = 0)"
              if nr.shared_with_psi0 == n else f", {nr.shared_with_psi0} of them §1's "
              "lattices at Ψ1 = 0")
    return f"e(0) against the speed: the same {n} lattices at every speed{shared}"


def _signed(x, se):
    return "–" if x is None else f"{'+' if x >= 0 else '−'}{H.unc(abs(x), se)}"


MEETING = [
    H.col("lattices", "what", "which set of lattices"),
    H.col("n", "n", "valid lattices (at this section's speed / at the controls')"),
    H.col_unc("e(0) at this section's speed", "at_table", "at_table_se", "mean ± se; for "
              "the difference, this section's lattices − the controls', ± combined se"),
    H.col_unc("e(0) at the controls' speed", "at_control", "at_control_se", "likewise"),
    H.Col("speed's part", "e at this section's speed − e at the controls', paired by "
          "lattice, mean ± se", lambda q: _signed(q.get("speed"), q.get("speed_se"))
          if q.get("speed") is not None else "–")]


def _meetings(nr, c):
    """Where the table meets section 1's controls in speed: the cross-runs, a table, and
    what splits a difference between the two (the speed, or the lattices)."""
    if not nr.meetings:
        return ""
    rows, says = [], []
    for m in nr.meetings:
        v, (t, k) = m["v0_over_c_wall"], m["sets"]
        head = f"v0/c_wall {v['table']:.4f}; the controls' {v['control']:.4f}"
        for q, what in ((t, "this section's"), (k, f"§1's controls of Ψ1 = {m['psi1']:g}")):
            rows.append({"what": f"{what} ({head})" if q is t else what,
                         "n": f"{q['n_at_table']} / {q['n_at_control']}",
                         "at_table": q["cor_at_table"], "at_table_se": q["se_at_table"],
                         "at_control": q["cor_at_control"],
                         "at_control_se": q["se_at_control"],
                         "speed": q["speed_part"], "speed_se": q["speed_part_se"]})
        lp = m["lattice_part"]
        rows.append({"what": "difference: this section's − the controls'", "n": "",
                     "at_table": lp["table"]["difference"], "at_table_se": lp["table"]["se"],
                     "at_control": lp["control"]["difference"],
                     "at_control_se": lp["control"]["se"]})
        z_lat = [abs(d["difference"] / d["se"]) for d in lp.values()
                 if d["difference"] is not None and d["se"]]
        z_speed = [abs(q["speed_part"] / q["speed_part_se"]) for q in (t, k)
                   if q["speed_part"] is not None and q["speed_part_se"]]
        lat = max((abs(d["difference"]) for d in lp.values() if d["difference"] is not None),
                  default=None)
        spd = max((abs(q["speed_part"]) for q in (t, k) if q["speed_part"] is not None),
                  default=None)
        text = (f"At v0/c_wall = {v['table']:.4f} the table gives e(0) = "
                f"{H.unc(t['cor_at_table'], t['se_at_table'])} (n = {t['n_at_table']}); the "
                f"controls of Ψ1 = {m['psi1']:g}, at {v['control']:.4f}, give "
                f"{H.unc(k['cor_at_control'], k['se_at_control'])} (n = {k['n_at_control']}). "
                "Run at each other's speed, the table's lattices give "
                f"{H.unc(t['cor_at_control'], t['se_at_control'])} and the controls' "
                f"{H.unc(k['cor_at_table'], k['se_at_table'])}: the speed moves e(0) by "
                f"{_signed(t['speed_part'], t['speed_part_se'])} on the table's lattices and "
                f"{_signed(k['speed_part'], k['speed_part_se'])} on the controls' (paired), "
                f"while at one speed the two sets differ by "
                f"{_signed(lp['table']['difference'], lp['table']['se'])} and "
                f"{_signed(lp['control']['difference'], lp['control']['se'])}.")
        moves = bool(z_speed) and max(z_speed) >= 2
        if z_lat and max(z_lat) >= 2 and spd is not None and lat > 2 * spd:
            text += " <b>They differ by their lattices, not by their speeds.</b>"
        elif z_lat and max(z_lat) < 2:
            text += (" The two sets agree within their se" + (
                f"; the speed moves e(0) by at most {H.num(spd, 2)} between the two speeds."
                if moves else "."))
        elif z_lat:
            text += " Both the speed and the lattices move e(0) here."
        says.append(text)
    sds = [q[f"sd_at_{at}"] for m in nr.meetings for q in m["sets"] for at in ("table",
                                                                               "control")
           if q[f"sd_at_{at}"] is not None]
    n = c.normal_control
    spread = (f" At these speeds e(0) varies from lattice to lattice with sd "
              f"{H.num(min(sds), 2)}–{H.num(max(sds), 2)} ({H.num(n.sd[0], 2)} at the "
              "calibrated speed): the controls' e(0) against the speed carries that spread "
              "from one angle's lattices to the next, the table's does not."
              if sds and n.sd and n.sd[0] else "")
    return (
        "<p><b>Where the table meets §1's controls.</b> Both measure e(0) at normal incidence "
        "on the same preset, but on different lattices: the table runs the same lattices at "
        "every speed, while each control runs its own angle's lattices at v0 cos γ, so along "
        "the controls the lattices change with the speed. Where a speed of the table lies "
        "among the controls', both sets of lattices also ran at the other's speed, which "
        "splits their difference into the speed's part and the lattices' part. "
        + " ".join(says) + spread + "</p>"
        + H.table(rows, MEETING, caption="Each set of lattices at both speeds"))


def _slow_end(c, nr=None):
    """What the normal controls of section 1 say about slow normal impacts (and, with the
    section's ``nr``, whether its fixed lattices put the controls' peak elsewhere)."""
    n = c.normal_control
    if len(n.psi1) < 2:
        return ""
    slow = len(n.psi1) - 1
    v_slow = c.v0_over_c_wall / math.sqrt(1 + n.psi1[slow] ** 2)
    text = (f"<p>The slow end, from the normal controls of §1 (the same lattices at v0 cos γ): "
            f"at the calibrated v0/c_wall = {c.v0_over_c_wall:.4f}, e(0) = "
            f"{H.unc(n.mean[0], n.se[0])} (sd {H.num(n.sd[0], 2)}); at v0/c_wall = "
            f"{v_slow:.4f} (Ψ1 = {n.psi1[slow]:g}), e(0) = {H.unc(n.mean[slow], n.se[slow])} "
            f"(sd {H.num(n.sd[slow], 2)}, n = {n.n[slow]}). A slower normal impact is "
            f"{'not ' if n.mean[slow] <= n.mean[0] else ''}more elastic here.")
    top = int(np.argmax(n.mean))
    if 0 < top < slow and n.mean[top] > PAPER["e_normal"] > n.mean[slow]:
        speeds = [c.v0_over_c_wall / math.sqrt(1 + p**2) for p in n.psi1]
        k = next(k for k in range(top, slow) if n.mean[k + 1] < PAPER["e_normal"])
        w = (n.mean[k] - PAPER["e_normal"]) / (n.mean[k] - n.mean[k + 1])
        cross = math.exp((1 - w) * math.log(speeds[k]) + w * math.log(speeds[k + 1]))
        text += (f" e(0) is not monotone in the speed: it peaks at "
                 f"{H.unc(n.mean[top], n.se[top])} near v0/c_wall = {speeds[top]:.4f} and "
                 f"falls through 0.95 again near v0/c_wall ≈ {cross:.4f} (interpolated), so "
                 "the calibration has a second, slow root; §2 measures the claims there too "
                 "(the paper profile).")
        later = [m for m in (nr.meetings if nr is not None else [])
                 if m["v0_over_c_wall"]["table"] < speeds[top]
                 and (m["sets"][0]["cor_at_table"] or 0) > n.mean[top]]
        if later:
            m = min(later, key=lambda m: m["v0_over_c_wall"]["table"])
            t = m["sets"][0]
            text += (f" On the table's fixed lattices, though, e(0) is still "
                     f"{H.unc(t['cor_at_table'], t['se_at_table'])} at v0/c_wall = "
                     f"{m['v0_over_c_wall']['table']:.4f}, slower than that peak and above it: "
                     "where the controls' e(0) peaks, and where it crosses 0.95, depend on "
                     "which lattices sit at which speed (below).")
    rot, wall, span = c.control_rotation, c.control_wall, c.control_contact
    if len(rot.psi1) == len(n.psi1) and len(wall.psi1) == len(n.psi1) == len(span.psi1):
        text += (f" Where the energy goes: the disk leaves spinning with "
                 f"{H.unc(rot.mean[0], rot.se[0])} of the initial energy at the calibrated "
                 f"speed and {H.unc(rot.mean[slow], rot.se[slow])} at the slowest, while the "
                 f"wall keeps {H.unc(wall.mean[0], wall.se[0])} and "
                 f"{H.unc(wall.mean[slow], wall.se[slow])}; the contact spans "
                 f"{H.num(span.mean[0], 2)} R and {H.num(span.mean[slow], 2)} R.")
        if rot.mean[slow] > rot.mean[0] and span.mean[slow] < span.mean[0]:
            text += (" The slower disk rests on fewer surface particles and rocks off them: "
                     "its normal impact spins it, and that energy is missing from e.")
    return text + "</p>"


def _elastic_section(r):
    el, a = r["elastic"], r["aspect_scan"]
    cross = [{"what": k, "at": getattr(a, k)["crossing"],
              "interval": getattr(a, k).get("crossing_interval")} for k in ("disk", "wall", "fem")]
    return H.section(
        "elastic", "4. Elastic constants, and the paper's ν = 0.075",
        f"<p>The band test (clamped grips, aspect 4, gauge section) gives ν<sub>2D</sub> = "
        f"{H.unc(el.nu_disk, el.nu_disk_sd)} (disk lattice, sd over seeds) and "
        f"{H.unc(el.nu_wall, el.nu_wall_sd)} (wall), E<sub>2D</sub> = "
        f"{el.E_over_ka:.3f} k<sub>a</sub>: {el.nu_ratio_to_paper:.1f} times the paper's "
        f"0.075. Central springs on a Delaunay lattice give B/G = "
        f"{el.bulk_over_shear_measured:.2f}; the paper's ν needs "
        f"{el.bulk_over_shear_needed_for_paper_nu:.2f}.</p>",
        H.figure("nu_vs_aspect.png", "A hypothesis about the paper's band: the apparent ν of "
                 "a clamped strip (fit over its whole length) against its aspect ratio, for "
                 "both lattices (mean ± se over the seeds) and the FEM at the lattice's own ν. "
                 "Short, wide bands under-report ν."),
        H.table(cross, [H.col("band", "what", "which body"),
                        H.col("aspect where apparent ν = 0.075", "at", "log-interpolated; – "
                              "if never reached in the scanned range"),
                        H.Col("interval", "from the mean ± se curves", lambda q: "–" if not
                              q["interval"] else "–".join(f"{x:.3g}" for x in q["interval"]))]),
        H.figure("elastic.png", "Left: the FEM band test's bias (apparent ν over true ν) "
                 "against the aspect ratio for both grips, and the lattice's (star, mean ± se over "
                 "the seeds). Right: ν<sub>2D</sub> against the RSA minimum distance (mean ± se "
                 "over the seeds)."))


def _tilt_section(r):
    c = r["calibrated"]
    dyn = c.eq1
    pts = {p: {"tan_alpha": m, "tan_alpha_se": se} for p, m, se in
           zip(c.tilt.psi1, c.tilt.mean, c.tilt.se) if p > 0}
    for way, key in (("seed formula", "seed"), ("FEM, same load and mu", "fem")):
        for p in dyn.get(way, {}).get("points", []):
            pts.setdefault(p["psi1"], {})[key] = p["tan_alpha"]
    return H.section(
        "tilt", "5. The tilt of the wall under the disk",
        "<p>tan α &gt; 0 turns the normal toward the incoming disk, as the seed assumes. "
        "Continuum elasticity (the FEM, and Johnson's solution) gives tan α &lt; 0: the "
        "contact moves backward under a sliding disk.</p>",
        H.table(r["tilt_quasi_static"], [
            H.col("μ", "mu", "imposed friction"), H.col("seeds", "seeds", "wall lattices"),
            H.col_unc("lattice chord", "lattice", "lattice_se", "chord between the contact "
                      "ends, paired with each lattice's own μ = 0 tilt, mean ± se"),
            H.col_unc("lattice fit", "lattice_fit", "lattice_fit_se", "least-squares line "
                      "through the contact particles, paired likewise"),
            H.col("FEM chord", "fem_linear", "the FEM's chord at the same ν, E and load", 3),
            H.col("FEM fit", "fem_fit", "the FEM's least-squares line", 3),
            H.col("Johnson", "johnson", "Johnson's sliding cylinder", 3),
            H.col("seed formula", "seed_formula", "the seed's printed tilt", 3)],
            caption="Quasi-static: the wall lattice and the FEM under the same sliding circle"),
        H.table([dict(v, psi1=k) for k, v in sorted(pts.items())], [
            H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("lattice", "tan_alpha", "tan_alpha_se", "measured lattice tilt at maximum "
                      "force (least-squares line), mean ± se"),
            H.col("FEM", "fem", "the FEM at the same load and μ", 2),
            H.col("seed formula", "seed", "the seed's formula at the measured contact", 2)],
            caption="Dynamic, at the calibrated speed (lattice tilt at maximum normal force)"))


def _literal_section(r):
    lit = r["literal"]
    rows = lit.curve
    return H.section(
        "literal", "6. The literal reading: v0 = 0.1 c",
        f"<p>Read literally, the seed's v0 = 0.1 c is v0/c_wall = {lit.v0_over_c_wall:.2f}: "
        "sonic for the wall. The disk drives the wall's surface past its fixed bottom row, the "
        "contact lasts long enough for the disk to slide to the 8R wall's fixed sides, and one "
        "impact is chaotic (round-off alone changes it). That is not the paper's regime.</p>",
        H.table(rows, [
            H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("e", "cor", "cor_se", "mean ± se over the valid impacts"),
            H.col("n", "count", "valid impacts"), H.col("of", "total", "impacts run"),
            H.col("edge-limited", "edge_limited", f"contact within {EDGE_MARGIN_MIN:g} R of "
                  "the wall's fixed sides: left out"),
            H.col("slid off", "slid_off", "the disk left the wall sideways: no COR"),
            H.col("penetration (R)", "penetration_max", "deepest point below the wall top", 3)
        ]))


def _numerics_section(r):
    wp, ch = r["work_precision"], r["work_precision"].paper_speed
    rows = [{"integrator": k, **v} for k, v in wp.integrators.items()]
    hard = r["hard_cases"]
    notes = "".join(f"<li><b>{q.case}</b>: {q.message}</li>" for q in hard if q.message)
    return H.section(
        "numerics", "7. Speed against error, hard cases and the contact law",
        H.figure("work_precision.png", "(a) Cost (wall time per impact) against the COR "
                 f"error |e − e_ref| at v0 = {wp.speed:g} c, against PEFRL at "
                 f"{wp.reference_fraction:g} of its limit (star: the default scheme at its "
                 f"default Δt; dotted: the tolerance {wp.cor_tolerance:g}); (b) the same runs' "
                 "energy error; (c) the seed's speed, mean e(0) ± se over "
                 f"{ch['samples']} lattices at each default Δt. The legend (bottom right) is "
                 "the three panels'."),
        H.table(rows, [
            H.Col("integrator", "splitting scheme; the default is the cheapest per simulated "
                  "time among those within the COR tolerance at their default Δt",
                  lambda q: q["integrator"] + (" (default)" if q["default"] else "")),
            H.col("cost", "cost_per_time", "force evaluations per unit of ω_max t at the "
                  "default Δt", 3),
            H.col("largest fraction", "largest_fraction_within_tolerance", "largest tested "
                  f"fraction of the stability limit with |e − e_ref| < {wp.cor_tolerance:g}"),
            H.col("default", "default_fraction", "the default Δt's fraction of the limit"),
            H.col("max error at default", "max_cor_error_at_default", "largest |e − e_ref| "
                  "at the default", 2)]),
        H.table(hard, [H.col("case", "case", "what is hard"),
                       H.col("outcome", "outcome", "how the run ended"),
                       H.col("Δt", "dt", "time step, R/c"),
                       H.col("energy error", "energy_error", "max |E − E0| / KE0", 2),
                       H.col("e", "cor", "COR if it separated")], caption="Hard cases"),
        f"<ul class='legend'>{notes}</ul>",
        H.table(r["contact_law"], [
            H.col("variant", "variant", "one contact parameter changed"),
            H.col("e(0)", "cor", "normal COR at v0/c_wall = 0.1, seed 0", 4),
            H.col("e − e(defaults)", "delta_cor", "change from the defaults", 2)],
            caption="How e(0) depends on the contact law"))


def _rigid_section(r):
    ps = r["rigid"]
    rows = [{"regime": p.regime, "v": p.v0_over_c_wall, "psi1": q, "de": de, "de_se": se,
             "dmu": dm, "dmu_se": dms, "internal": u, "n": n}
            for p in ps for q, de, se, dm, dms, u, n in
            zip(p.psi1, p.de, p.de_se, p.dmu, p.dmu_se, p.internal, p.n)]
    lines = []
    for p in ps:
        o = p.overall
        if o["de"] is None:
            lines.append(f"<li><b>{p.regime}</b>: no impact valid with both disks.</li>")
            continue
        use = {"untestable": "cannot be judged (too few pairs)"}.get(o["verdict"], o["verdict"])
        lines.append(
            f"<li><b>{p.regime}</b> (v0/c_wall = {H.num(p.v0_over_c_wall, 3)}): over "
            f"{o['n']} paired impacts e<sub>rigid</sub> − e<sub>elastic</sub> = "
            f"{H.unc(o['de'], o['de_se'])} (largest |Δe| {H.num(o['max_abs_de'], 2)}); the "
            f"bound is {H.num(o['bound'], 2)} (the larger of 2 se and {rigid.TOLERANCE:g}), "
            f"and the elastic disk keeps at most {H.num(o['internal_max'], 2)} of the initial "
            f"energy inside it (criterion ≤ {rigid.INTERNAL_MAX:g}): the rigid disk "
            f"<b>{use}</b> here. It ran {H.num(p.speedup, 2)}× faster (summed wall "
            "times).</li>")
    return H.section(
        "rigid", "8. The rigid disk: where the disk needs no elasticity",
        "<p>The rigid disk keeps each lattice's particles and surface and the scene's contact "
        "law, and drops the disk's springs: it moves as one body (docs/conventions.md). Each "
        "impact below ran with both disks on the same lattice.</p>",
        f"<ul>{''.join(lines)}</ul>",
        H.figure("rigid.png", "Left: e(rigid) − e(elastic) per angle, paired by lattice, ± se; "
                 f"dotted: ±{rigid.TOLERANCE:g}. Right: the energy the elastic disk keeps as "
                 "vibration after the impact, the criterion: the rigid disk has none."),
        H.table(rows, [
            H.col("regime", "regime", "impact speed"), H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("Δe", "de", "de_se", "e(rigid) − e(elastic), paired, mean ± se"),
            H.col_unc("Δμ", "dmu", "dmu_se", "μ(rigid) − μ(elastic), paired, mean ± se"),
            H.col("internal energy", "internal", "the elastic disk's internal energy after "
                  "the impact, over the initial energy (mean)", 2),
            H.col("n", "n", "impacts valid with both disks")]))


def _setup_section(r):
    s = r["setup"]
    return H.section(
        "setup", "9. Set-up, versions and compute time",
        H.table([{"k": k, "v": v} for k, v in s["dimensionless_groups"].items()],
                [H.col("dimensionless group", "k", ""), H.col("value", "v", "", 4)],
                caption="At the calibrated speed"),
        H.table([{"k": k, "v": v} for k, v in s["section_time_s"].items()],
                [H.col("section", "k", ""), H.col("compute time (s)", "v", "summed over "
                                                  "impacts; wall time for the FEM and band")]),
        f"<p class='legend'>{', '.join(f'{k} {v}' for k, v in s['versions'].items())}; "
        f"{s['machine']['platform']}.</p>")


SECTIONS = (_calibrated_section, _variants_section, _normal_section, _elastic_section,
            _tilt_section,
            _literal_section, _numerics_section, _rigid_section, _setup_section)


# ---------------------------------------------------------------------------------------------


def _tasks(prof):
    oblique, control = calibrated.tasks(prof)
    hard, contact_scan = hard_cases.scenarios(prof.hard_preset), contact_law.tasks(prof)
    literal = [t for v in prof.speeds for t in angle_tasks(prof, v)]
    paired = rigid.elastic_tasks(prof, oblique, literal)
    meet = normal_regime.meetings(prof, oblique, control)
    return {"calibrated": oblique + control, "literal": literal,
            "rigid disk": [t for ts in paired.values() for t in ts] + [
                rigid.rigid_twin(t) for ts in paired.values() for t in ts],
            "normal_regime": normal_regime.tasks(prof) + normal_regime.stiffness_tasks(prof)
            + normal_regime.meeting_tasks(meet),
            "work_precision": work_precision.tasks(prof),
            "hard_cases": [t for _, t in hard], "contact_law": [t for _, t in contact_scan]
            }, (oblique, control, hard, contact_scan, paired, meet)


def _announce(name, everything, store):
    """The run's first line: the impacts the sections ask for, how many of them are the same
    impact asked for twice (run once), how many the store already holds, and how many are left
    to run: the count the progress bar then shows, as run_tasks counts it."""
    distinct = {t.key for t in everything}
    stored = distinct & set(store.load())
    shared = len(everything) - len(distinct)
    return (f"report ({name}): {len(everything)} impacts in the sections, {shared} of them "
            f"repeats (the same impact asked for twice, run once): {len(distinct)} distinct, "
            f"{len(stored)} reused from {store.directory}, {len(distinct) - len(stored)} to run "
            "(the numba kernels compile on the first run only)")


def build(profile_name="quick", out_dir="report", workers=None, progress=True,
          variant_max_samples=None):
    """Write the report of profile ``profile_name`` to ``out_dir``; ``variant_max_samples``
    overrides the profile's cap on the study's lattices per angle."""
    t0 = time.perf_counter()
    prof = get_profile(profile_name)
    if variant_max_samples is not None:
        if variant_max_samples < prof.variant_samples:
            raise ValueError(f"--variant-max-samples must be at least the profile's first "
                             f"batch, {prof.variant_samples}; got {variant_max_samples}")
        prof = dataclasses.replace(prof, variant_max_samples=variant_max_samples)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    store = Store(out / "store")
    stage = (lambda text: print(text, file=sys.stderr, flush=True)) if progress else log.info
    sections, (oblique, control, hard, contact_scan, paired, meet) = _tasks(prof)
    everything = [t for ts in sections.values() for t in ts]
    stage(_announce(prof.name, everything, store))
    by_key = {r["key"]: r for r in run_tasks(everything, store, workers=workers,
                                             progress=progress, desc=f"report ({prof.name})")}
    rows = lambda ts: [by_key[t.key] for t in ts]  # noqa: E731
    section_time = {name: float(sum(r.get("wall_time_s") or 0.0 for r in
                                    {t.key: by_key[t.key] for t in ts}.values()))
                    for name, ts in sections.items()}

    stage(f"band tests: {prof.band_seeds} lattice seeds per body and aspect, and the FEM's")
    t = time.perf_counter()
    el = elastic.analyse(prof.preset, prof.band_seeds)
    aspects = elastic.aspect_scan(prof.preset, prof.band_seeds, prof.aspects, el.nu_disk)
    section_time["band tests"] = time.perf_counter() - t
    stage("FEM tilts: one solve per angle at the calibrated speed, and the quasi-static "
          "lattice against the FEM")
    t = time.perf_counter()
    cal = calibrated.analyse(prof, rows(oblique), rows(control), el.nu_disk, el.E_wall,
                             _fem_tilt)
    quasi = tilt.quasi_static(prof.preset, el.E_wall, el.nu_wall, prof.band_seeds)
    section_time["FEM tilts"] = time.perf_counter() - t
    literal = seed_fig2.analyse(rows(sections["literal"]), PAPER["speed"], el.nu_disk,
                                "the lattice's own nu2D")
    regime = normal_regime.analyse(rows(normal_regime.tasks(prof)),
                                   rows(normal_regime.stiffness_tasks(prof)),
                                   normal_regime.analyse_meetings(meet, rows),
                                   shared_with_psi0=len(
                                       {t.seed for t in normal_regime.tasks(prof)}
                                       & {t.seed for t in oblique if t.angle_deg == 0.0}))
    wp = work_precision.analyse(prof, rows(sections["work_precision"]))

    pairings = rigid.analyse(paired, rows)
    _figures(out, cal, el, aspects, regime, wp, pairings)
    stage(f"the unstated choices: {len(prof.variant_names)} variants, each calibrated on "
          "e(0) = 0.95 and swept over Psi1")
    t = time.perf_counter()
    bending, study = _study(prof, store, workers, progress, out)
    section_time["variants"] = time.perf_counter() - t

    first = next(r for r in rows(oblique) if r.get("status") == "ok")
    results = {
        "profile": prof.name, "commit": _commit(),
        "setup": {"preset": prof.preset, "samples": prof.cal_samples,
                  "regime_samples": prof.regime_samples, "psi1": list(prof.cal_psis),
                  "versions": _versions(),
                  "machine": {"platform": platform.platform(), "cpus": os.cpu_count()},
                  "dimensionless_groups": {k: first[k] for k in (
                      "v0_over_c_disk", "v0_over_c_wall", "k_wall_over_k_disk",
                      "rc_over_l_disk", "rc_over_l_wall", "n_disk", "n_wall")},
                  "section_time_s": section_time},
        "calibrated": cal, "elastic": el, "aspect_scan": aspects, "tilt_quasi_static": quasi,
        "literal": literal, "normal_regime": regime, "work_precision": wp,
        "hard_cases": hard_cases.analyse([(n, by_key[t.key]) for n, t in hard]),
        "contact_law": contact_law.analyse([(n, by_key[t.key]) for n, t in contact_scan]),
        "rigid": pairings, "variants": study, "bending": bending,
    }
    results["claims"] = C.judge(results)
    results["wall_time_s"] = time.perf_counter() - t0
    text = json.dumps(results, indent=1, default=_json)
    (out / "report.json").write_text(text + "\n")
    (out / "index.html").write_text(H.page(
        "latticeimpact validation report", _header(results), _summary(results),
        [s(results) for s in SECTIONS]))
    return json.loads(text)


def _figures(out, cal, el, aspects, regime, wp, pairings):
    calibrated.figure_cor(cal, out / "fig2_calibrated.png")
    calibrated.figure_mu(cal, out / "fig4_calibrated.png")
    elastic.figure(el, out / "elastic.png")
    elastic.aspect_figure(aspects, out / "nu_vs_aspect.png")
    normal_regime.figure(regime, out / "normal_regime.png",
                         calibration=(cal.v0_over_c_wall, cal.ci), controls=_controls(cal))
    work_precision.figure(wp, out / "work_precision.png")
    rigid.figure(pairings, out / "rigid.png")


def _controls(c):
    """Section 1's normal controls as e(0) against the speed: per Psi1, v0/c_wall (the
    calibrated one times cos gamma), mean, se and n."""
    n = c.normal_control
    return [{"psi1": p, "v0_over_c_wall": c.v0_over_c_wall / math.sqrt(1 + p**2), "cor": m,
             "cor_se": se, "n": k} for p, m, se, k in zip(n.psi1, n.mean, n.se, n.n)]


def _study(prof, store, workers, progress, out):
    """The unstated choices: the bending ratio for nu2D = 0.075 and its continuum check, then
    each variant calibrated and swept (``({}, [])`` for a profile without the study)."""
    if not prof.variant_names:
        return {}, []
    bending = variants.bending_fit(prof.preset, prof.variant_band_seeds)
    bending["check"] = variants.bending_check(prof.preset, bending["ratio"],
                                              prof.variant_band_seeds)
    check = bending["check"]
    study = variants.run(prof, store, workers, progress, bending["ratio"],
                         {bending["ratio"]: {b: check[b]["nu"] for b in ("disk", "wall")}})
    variants.figure(study, out / "variants.png")
    variants.bounce_figure(study, out / "variants_bounce.png")
    return bending, study


def _json(x):
    if dataclasses.is_dataclass(x):
        return x.to_dict() if hasattr(x, "to_dict") else dataclasses.asdict(x)
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(f"not JSON: {type(x).__name__}")


def main(argv=None):
    logging.basicConfig(level=logging.WARNING)
    p = argparse.ArgumentParser(prog="python -m validation.report",
                                description="Write the validation report (HTML + JSON).")
    p.add_argument("--profile", default="quick", help="quick (default) or paper")
    p.add_argument("--out", default="report", help="output directory (default ./report)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    p.add_argument("--variant-max-samples", type=int, default=None, metavar="N",
                   help="the study's cap on lattices per angle (default: the profile's; "
                        "each angle stops earlier once its se of e is 0.005)")
    args = p.parse_args(argv)
    try:
        rep = build(args.profile, args.out, args.workers, progress=True,
                    variant_max_samples=args.variant_max_samples)
    except ValueError as exc:
        sys.stderr.write(f"python -m validation.report: error: {exc}\n")
        return 2
    page = (Path(args.out) / "index.html").resolve()
    print(f"wrote {Path(args.out) / 'index.html'} and {Path(args.out) / 'report.json'} in "
          f"{rep['wall_time_s']:.0f} s; open {page.as_uri()}")
    for c in rep["claims"]:
        print(f"  {c['verdict']:>15}: {c['claim']} ({c['regime']}): {c['measured']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
