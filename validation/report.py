"""``python -m validation.report [--profile quick|paper] [--out DIR]``: the validation report.

Runs (or reuses, from ``DIR/store``) every impact the report needs, compares the lattice with
the theory and the paper, and writes ``DIR/index.html`` with its PNG figures and
``DIR/report.json`` with every headline number.
"""

from __future__ import annotations

import argparse
import html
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

from latticeimpact.sweep import Store, run_tasks

from .cases import (contact_law, elastic, hard_cases, normal_regime, seed_fig2, seed_fig4, tilt,
                    work_precision)
from latticeimpact.scene import EDGE_MARGIN_MIN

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


def _machine():
    return {"platform": platform.platform(), "processor": platform.processor() or
            platform.machine(), "cpus": os.cpu_count()}


# ---------------------------------------------------------------------------------------------
# claims


def _claims(fig2, mu_fit, regime):
    """One entry per claim of the paper and per speed regime of the report."""
    claims = []
    for key in fig2:
        claims += _angle_claims(fig2[key], mu_fit[key])
    claims.append(_normal_claim(fig2[str(PAPER["speed"])], regime))
    return claims


def _nu_claim(el):
    nu, sd = el["nu_disk"], el["nu_disk_sd"]
    z = abs(nu - PAPER["nu"]) / math.hypot(sd, PAPER["nu_sd"])
    return {"claim": "the lattice's Poisson ratio is nu = 0.0750 +- 0.0011",
            "paper": {"nu": PAPER["nu"], "sd": PAPER["nu_sd"]},
            "measured": {"nu2D_disk": nu, "sd": sd, "nu2D_wall": el["nu_wall"],
                         "ratio_to_paper": el["nu_ratio_to_paper"], "z_score": z},
            "verdict": "reproduced" if z <= 2 else "not reproduced",
            "regime": "band test, clamped grips, aspect 4, gauge section"}


def _tilt_claim(quasi):
    worst = max(quasi, key=lambda q: q["mu"])
    toward = worst["lattice"] > 0 and worst["fem_linear"] > 0
    return {"claim": "friction tilts the wall's surface so that its normal turns toward the "
                     "incoming disk (tan alpha > 0), as the seed's formula gives",
            "paper": {"tan_alpha_seed_formula": worst["seed_formula"], "mu": worst["mu"]},
            "measured": {"lattice_quasi_static": worst["lattice"],
                         "lattice_se": worst["lattice_se"], "fem": worst["fem_linear"],
                         "johnson": worst["johnson"]},
            "verdict": "reproduced" if toward else "not reproduced",
            "regime": f"quasi-static, load {worst['load_over_E_R']} E R, mu = {worst['mu']}"}


COVERAGE_PSI1 = 2.5
"""The e(Psi1) claims need valid impacts up to at least half the paper's peak Psi1 = 5."""


def _angle_claims(paper, fit):
    regime = f"v0 = {paper['speed']:g} c (v0/c_wall = {paper['v0_over_c_wall']:.2g})"
    curve = [a for a in paper["curve"] if a["cor"] is not None]
    claims = []

    # 1. e grows with Psi1, up to the paper's peak: judged against the standard errors of the
    # means, so that a step within the noise is neither a rise nor a fall
    psi = np.array([a["psi1"] for a in curve])
    e = np.array([a["cor"] for a in curve])
    se = np.array([(a["cor_sd"] or 0.0) / math.sqrt(max(a["count"], 1)) for a in curve])
    upto = psi <= PAPER["psi_peak"] + 1e-9
    falls, rise = None, None
    if upto.sum() >= 3:
        steps, step_se = np.diff(e[upto]), np.hypot(se[upto][1:], se[upto][:-1])
        falls = int(np.sum(steps < -2.0 * step_se))
        rise = float(e[upto][-1] - e[upto][0])
        rise_se = float(math.hypot(se[upto][0], se[upto][-1]))
    if falls is None or rise <= 2.0 * rise_se:
        verdict = "not reproduced"
    else:
        verdict = "reproduced" if falls == 0 else "partly"
    claims.append({"claim": "the COR grows with Psi1 = tan(gamma)",
                   "paper": "e rises from 0.95 at Psi1 = 0 to a peak above 1",
                   "measured": {"psi1": psi.tolist(), "cor": e.tolist(), "se": se.tolist(),
                                "rise_up_to_psi1_5": rise,
                                "significant_falls_up_to_psi1_5": falls},
                   "verdict": verdict})

    # 2. e exceeds 1
    best = max(curve, key=lambda a: a["cor"]) if curve else None
    exceeds = best is not None and best["cor"] > 1.0
    claims.append({"claim": "the COR exceeds 1 at oblique incidence",
                   "paper": "e > 1 near Psi1 = 5",
                   "measured": {"max_mean_cor": best and best["cor"],
                                "at_psi1": best and best["psi1"],
                                "sd": best and best["cor_sd"]},
                   "verdict": "reproduced" if exceeds else "not reproduced"})

    # 3. peak near Psi1 = 5
    pk = paper["peak_psi1"]
    interior = pk is not None and 0 < pk < psi.max()
    near = pk is not None and abs(pk - PAPER["psi_peak"]) <= 1.5
    claims.append({"claim": "the COR peaks near Psi1 = 5",
                   "paper": PAPER["psi_peak"],
                   "measured": {"peak_psi1": pk, "peak_cor": paper["peak_cor"]},
                   "verdict": "reproduced" if near and interior and exceeds else
                   ("partly" if interior else "not reproduced")})

    # 5. mu fit
    f = fit
    if "zeta" in f:
        dz = abs(f["zeta"] - PAPER["zeta"]) / max(f["zeta_err"], 1e-12)
        de = abs(f["eta_rho"] - PAPER["eta_rho"]) / max(f["eta_rho_err"], 1e-12)
        within2 = dz <= 2 and de <= 2
        factor2 = all(0.5 <= v / p <= 2 for v, p in ((f["zeta"], PAPER["zeta"]),
                                                      (f["eta_rho"], PAPER["eta_rho"])))
        verdict = "reproduced" if within2 else ("partly" if factor2 else "not reproduced")
        meas = {k: f[k] for k in ("zeta", "zeta_err", "eta_rho", "eta_rho_err", "rms_residual")}
    else:
        verdict, meas = "not reproduced", {"fit_error": f.get("fit_error", "too few points")}
    claims.append({"claim": "Eq. (2) fits mu(Psi1) with zeta = 0.317, eta*rho = 0.0416 c/R",
                   "paper": {"zeta": PAPER["zeta"], "eta_rho": PAPER["eta_rho"]},
                   "measured": meas, "verdict": verdict})

    # 6. Eq. (1) reproduces e(Psi1)
    dev = [(a["cor"] - a["eq1_seed"]) for a in curve if a["eq1_seed"] is not None]
    sds = [a["cor_sd"] for a in curve if a["cor_sd"]]
    rms = float(np.sqrt(np.mean(np.square(dev)))) if dev else None
    sd = float(np.mean(sds)) if sds else None
    claims.append({"claim": "Eq. (1) with the seed's tilt reproduces the simulated e(Psi1)",
                   "paper": "the solid curve of Fig. 2 follows the data",
                   "measured": {"rms_deviation": rms, "mean_sample_sd": sd,
                                "nu_used": paper["nu"], "nu_source": paper["nu_source"]},
                   "verdict": ("not reproduced" if rms is None else
                               "reproduced" if sd and rms <= 2 * sd else
                               "partly" if rms <= 0.1 else "not reproduced")})
    # the claims are about e(Psi1) up to and past Psi1 = 5: with valid impacts only at small
    # angles (the rest reached the wall's fixed sides) they cannot be judged
    reach = float(psi.max()) if len(psi) else None
    testable = len(curve) >= 3 and reach >= COVERAGE_PSI1
    for c in claims:
        c["regime"] = regime
        if not testable:
            c["verdict"] = "untestable"
            c["measured"]["note"] = (
                f"only {len(curve)} of {len(paper['curve'])} angles, up to Psi1 = "
                f"{_fmt(reach)}, had impacts whose contact stayed {EDGE_MARGIN_MIN} R away from "
                f"the wall's fixed sides (needed: up to Psi1 >= {COVERAGE_PSI1:g}); at this speed "
                "the disk slides to the ends of the 8R wall, so the claim cannot be tested here")
    return claims


def _normal_claim(paper, regime):
    curve = [a for a in paper["curve"] if a["cor"] is not None]
    # 4. normal-impact COR 0.95
    e0 = paper["e_normal"]
    e0_sd = next((a["cor_sd"] for a in curve if a["psi1"] == 0.0), None)
    gap = None if e0 is None else e0 - PAPER["e_normal"]
    return {"claim": "normal-impact COR e(0) = 0.95 at v0 = 0.1 c",
                   "paper": PAPER["e_normal"],
                   "measured": {"cor": e0, "sd": e0_sd, "difference": gap,
                                "v0_over_c_wall": paper["v0_over_c_wall"],
                                "v0_over_c_wall_giving_0.95": regime["v0_over_c_wall_at_paper_e"]},
                   "verdict": ("not reproduced" if gap is None or abs(gap) > 0.1 else
                               "reproduced" if abs(gap) <= 0.02 else "partly"),
            "regime": f"v0 = {paper['speed']:g} c (v0/c_wall = {paper['v0_over_c_wall']:.2g})"}



# ---------------------------------------------------------------------------------------------
# HTML


def _fmt(x, spec=".4g"):
    if x is None:
        return "–"
    if isinstance(x, float):
        return format(x, spec)
    return html.escape(str(x))


def _table(rows, columns):
    head = "".join(f"<th>{html.escape(c)}</th>" for c, _ in columns)
    body = "".join("<tr>" + "".join(f"<td>{_fmt(r.get(k))}</td>" for _, k in columns) + "</tr>"
                   for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _html(rep):
    s = rep["setup"]
    groups = s["dimensionless_groups"]
    out = [f"""<!doctype html><html><head><meta charset="utf-8">
<title>latticeimpact validation report ({rep['profile']})</title>
<style>body{{font-family:sans-serif;max-width:1000px;margin:2em auto;line-height:1.45}}
table{{border-collapse:collapse;margin:.6em 0;font-size:90%}}td,th{{border:1px solid #bbb;
padding:2px 6px;text-align:right}}th{{background:#eee}}img{{max-width:100%}}
.v-reproduced{{color:#060}}.v-partly{{color:#a60}}.v-not{{color:#b00}}.v-untestable{{color:#666}}
.note{{background:#f6f6f0;border-left:4px solid #cc9;padding:.4em .8em}}</style></head><body>
<h1>latticeimpact validation report</h1>
<p>Profile <b>{rep['profile']}</b>, commit <code>{rep['commit']}</code>, {rep['wall_time_s']:.0f} s
on {html.escape(str(s['machine']['cpus']))} cores ({html.escape(s['machine']['platform'])}).
Versions: {html.escape(', '.join(f'{k} {v}' for k, v in s['versions'].items()))}.</p>
<h2>1. Set-up</h2>
<p>Preset <b>{s['preset']}</b> (seed paper: 400-particle disk, 2000-particle wall 8R x 2R, sides and
bottom fixed). Samples per angle: {s['samples']}. Speeds: {', '.join(map(str, s['speeds']))} c.</p>
""", _table([{"group": k, "value": v} for k, v in groups.items()],
            [("dimensionless group", "group"), ("value", "value")]),
           _table([{"section": k, "t": v} for k, v in s["section_time_s"].items()],
                  [("section", "section"), ("compute time (s, summed over impacts)", "t")])]
    el = rep["elastic"]
    out.append("<h2>2. Elastic constants</h2>")
    out.append(_table([dict(v, case=k) for k, v in el["lattice"].items()], [
        ("lattice, grips", "case"), ("seeds", "seeds"), ("particles", "n"),
        ("nu2D gauge", "nu_gauge_mean"), ("sd", "nu_gauge_sd"),
        ("nu2D full length", "nu_average_mean"), ("sd", "nu_average_sd"),
        ("E2D gauge (m c^2/R^2)", "E_gauge_mean"), ("sd", "E_gauge_sd"), ("k_a", "ka")]))
    out.append(f"""<p class="note">The paper reports &nu; = {el['paper_nu']} &plusmn;
{el['paper_nu_sd']}. The lattice's own &nu;<sub>2D</sub> is {el['nu_disk']:.4f} &plusmn;
{el['nu_disk_sd']:.4f} (disk lattice) and {el['nu_wall']:.4f} &plusmn; {el['nu_wall_sd']:.4f}
(wall lattice): {el['nu_ratio_to_paper']:.2f} times the paper's value. E<sub>2D</sub> =
{el['E_over_ka']:.3f} k<sub>a</sub> (a triangular lattice has 2/&radic;3 = 1.155 k and &nu; = 1/3).
The RSA minimum distance barely moves &nu; (right panel), and removing bonds raises it. With
central springs only, a Delaunay lattice gives a bulk/shear ratio B/G =
{el['bulk_over_shear_measured']:.2f}; the paper's &nu; needs B/G =
{el['bulk_over_shear_needed_for_paper_nu']:.2f}, that is, shear stiffness that central springs
do not provide (for example bond-bending springs), or a different definition of &nu;. The FEM
band test (left panel) shows the protocol's bias: clamped grips lower the full-length &nu; at
small aspect ratios, and the lattice follows that bias. Eq. (1) below uses the lattice's own
&nu;<sub>2D</sub>.</p>""")
    out.append(_table(el["fem_bias"], [("grips", "grips"), ("aspect", "aspect"),
                                       ("nu (true)", "nu"), ("nu gauge", "nu_gauge"),
                                       ("nu full length", "nu_average"), ("E gauge", "E_gauge"),
                                       ("E full length", "E_average")]))
    out.append('<img src="elastic.png" alt="band-test bias and nu against the RSA distance">')
    out.append("<h2>3. COR against &Psi;<sub>1</sub></h2>")
    for key, res in rep["cor_vs_psi"].items():
        out.append(f"<h3>v0 = {res['speed']} c (v0/c_wall = {_fmt(res['v0_over_c_wall'])})</h3>")
        out.append(_table(res["curve"], [
            ("Psi1", "psi1"), ("e mean", "cor"), ("e sd", "cor_sd"), ("n", "count"),
            ("of", "total"), ("edge-limited", "edge_limited"), ("slid off", "slid_off"),
            ("no COR", "not_separated"), ("mu", "mu"), ("x_a", "x_a"), ("x_c", "x_c"),
            ("Eq.1 seed tilt", "eq1_seed"), ("Eq.1 Johnson tilt", "eq1_johnson"),
            ("penetration (R)", "penetration_max"), ("contact (R/c)", "contact_duration")]))
    out.append('<img src="cor_vs_psi.png" alt="COR against Psi1">')
    out.append(f"""<p class="note">Rows whose contact came within {EDGE_MARGIN_MIN} R of the wall's
fixed sides ("edge-limited") measure the wall's edge, not the impact, and are left out of the
means. "Slid off": the disk left the 8R wall sideways before it bounced (it is stopped there, as
only the wall's top can touch it); these and runs that hit the time cap have no COR.</p>""")
    out.append("<h2>4. &mu; against &Psi;<sub>1</sub>, Eq. (2) fit</h2>")
    out.append(_table([dict(v, speed=v["speed"]) for v in rep["mu_fit"].values()], [
        ("v0", "speed"), ("zeta", "zeta"), ("+-", "zeta_err"), ("eta*rho", "eta_rho"),
        ("+-", "eta_rho_err"), ("rms residual", "rms_residual"), ("paper zeta", "paper_zeta"),
        ("paper eta*rho", "paper_eta_rho")]))
    out.append('<img src="mu_vs_psi.png" alt="mu against Psi1">')
    out.append("<h2>5. Tilt</h2>")
    for key, t in rep["tilt"].items():
        out.append(f"<h3>v0 = {t['speed']} c (nu = {t['nu']:.4f}, {html.escape(t['nu_source'])})"
                   "</h3>")
        out.append(_table(t["points"], [
            ("Psi1", "psi1"), ("lattice", "lattice"), ("sd", "lattice_sd"), ("seed formula", "seed"),
            ("Johnson", "johnson"), ("FEM linear", "fem_linear"),
            ("FEM geometric", "fem_geometric"), ("lattice/seed", "lattice_over_seed"),
            ("lattice/Johnson", "lattice_over_johnson"), ("lattice/FEM", "lattice_over_fem"),
            ("contact length lattice", "lattice_contact_length"),
            ("contact length FEM", "fem_contact_length"), ("FEM note", "fem_error")]))
    out.append("""<p class="note">Sign convention: tan &alpha; &gt; 0 turns the normal toward the
incoming disk, as the seed assumes. For a surface dragged forward by friction, continuum
elasticity (FEM, and Johnson's solution with the FEM's sign) gives tan &alpha; &lt; 0: the contact
moves backward, and the surface under the disk slopes down in the sliding direction. The seed's
formula has the opposite sign and, for small &mu;, about 2/&beta;&sup2; times the magnitude.</p>""")
    out.append('<img src="tilt.png" alt="tilt against Psi1">')
    out.append("""<h3>Quasi-static: the wall lattice against the FEM</h3><p>The wall lattice is
pressed by a rigid circle that slides with full slip, and solved statically with the same
active-set method as the FEM, on the lattice's own stiffness. Each lattice's tilt at &mu; &gt; 0
is paired with its own tilt at &mu; = 0, which removes that lattice's disorder offset. The FEM
uses the lattice's &nu;<sub>2D</sub> and E<sub>2D</sub> at the same load.</p>""")
    out.append(_table(rep["tilt_quasi_static"], [
        ("mu", "mu"), ("load (E R)", "load_over_E_R"), ("seeds", "seeds"),
        ("lattice", "lattice"), ("sd", "lattice_sd"), ("se", "lattice_se"),
        ("FEM linear", "fem_linear"), ("FEM geometric", "fem_geometric"),
        ("Johnson", "johnson"), ("seed formula", "seed_formula"),
        ("lattice/FEM", "lattice_over_fem"), ("contact length lattice", "lattice_contact_length"),
        ("contact length FEM", "fem_contact_length")]))
    nr = rep["normal_regime"]
    out.append("<h2>6. Normal-impact regime</h2>")
    out.append(_table(nr["points"], [("v0 (c)", "task_speed"), ("v0/c_wall", "v0_over_c_wall"),
                                     ("e(0)", "cor"), ("sd", "cor_sd"), ("n", "count"),
                                     ("penetration (R)", "penetration_max"),
                                     ("contact (R/c)", "contact_duration")]))
    out.append(_table(nr["stiffness"]["points"], [
        ("k_wall/k_disk", "k_wall_over_k_disk"), ("v0/c_wall", "v0_over_c_wall"),
        ("e(0)", "cor"), ("sd", "cor_sd"), ("n", "count"), ("penetration (R)", "penetration_max"),
        ("contact (R/c)", "contact_duration")]))
    out.append(f"<p>e(0) = 0.95 is reached at v0/c_wall = "
               f"{_fmt(nr['v0_over_c_wall_at_paper_e'])} (interpolated; '–' = not within the "
               "measured range).</p>")
    out.append('<img src="normal_regime.png" alt="e(0) against v0/c_wall">')
    wp = rep["work_precision"]
    ch = wp["paper_speed"]
    out.append(f"""<h2>7. Speed against error, and the default time steps</h2><p>Each scheme
runs at fractions of its own stability limit (&omega;<sub>max</sub>&Delta;t, with
&omega;<sub>max</sub> estimated per scene), in the deterministic regime v0 = {wp['speed']:g} c
(v0/c_wall = {_fmt(wp['v0_over_c_wall'])}) at &gamma; = {', '.join(f'{a:g}' for a in wp['angles'])}
degrees, against {wp['reference'][str(wp['angles'][0])]['integrator']} at
{wp['reference_fraction']:g} of its limit. A scheme's default &Delta;t (used when none is given)
is its <code>dt_fraction</code> of its limit; it must be no larger than the largest fraction whose COR
error stays below {wp['cor_tolerance']:g} at every angle. At the seed's v0 = {ch['speed']:g} c one
impact is chaotic, so there the check is statistical: the mean e(0) over {ch['samples']} lattices at
each default &Delta;t against Forest&ndash;Ruth at the seed's &Delta;t = {ch['reference']['dt']:g}.
</p>""")
    out.append(_table([{"integrator": k, "order": v["energy_order"],
                        "largest": v["largest_fraction_within_tolerance"],
                        "default": v["default_fraction"],
                        "ok": "yes" if v["default_within_tolerance"] else "NO",
                        "err": v["max_cor_error_at_default"]}
                       for k, v in wp["integrators"].items()],
                      [("integrator", "integrator"),
                       ("slope of log energy error in log dt (γ = 0; not asymptotic)", "order"),
                       (f"largest fraction with |e - e_ref| < {wp['cor_tolerance']:g}", "largest"),
                       ("default fraction", "default"), ("default within tolerance", "ok"),
                       ("max |e - e_ref| at the default", "err")]))
    ref = ch["reference"]
    out.append(_table([{**ref, "integrator": f"forest-ruth, dt = {ref['dt']:g} (reference)"}]
                      + [{**v, "integrator": k + " (default dt)"}
                         for k, v in ch["integrators"].items()],
                      [("v0 = 0.1 c", "integrator"), ("mean dt", "dt_mean"),
                       ("mean e(0)", "cor_mean"), ("se", "cor_se"), ("n", "count"),
                       ("failed", "failed"), ("difference", "difference"),
                       ("se of difference", "difference_se"),
                       ("max energy error", "energy_error_max"),
                       ("mean time per impact (s)", "wall_time_mean_s")]))
    rows = [dict(p, integrator=name) for name, d in wp["integrators"].items() for p in d["points"]]
    out.append(_table(rows, [("integrator", "integrator"), ("angle", "angle_deg"),
                             ("fraction", "fraction"), ("dt", "dt"), ("status", "status"),
                             ("wall time (s)", "wall_time_s"), ("energy error", "energy_error"),
                             ("COR error", "cor_error")]))
    out.append('<img src="work_precision.png" alt="work-precision"><img src="energy_history.png" '
               'alt="energy error over time">')
    out.append("<h2>8. Hard cases</h2>")
    out.append(_table(rep["hard_cases"], [("case", "case"), ("outcome", "outcome"), ("dt", "dt"),
                                          ("energy error", "energy_error"), ("e", "cor"),
                                          ("edge margin (R)", "edge_margin"),
                                          ("time (s)", "wall_time_s"), ("message", "message")]))
    out.append(f"""<h3>The contact law</h3><p>e(0) on the preset at v0 = {contact_law.SPEED} c
(v0/c_wall = 0.1, a deterministic regime), &Delta;t = {contact_law.DT}, with one contact parameter
changed at a time.</p>""")
    out.append(_table(rep["contact_law"], [("variant", "variant"), ("e(0)", "cor"),
                                           ("e - e(defaults)", "delta_cor"),
                                           ("contact (R/c)", "contact_duration"),
                                           ("x_c - x_a (R)", "x_c_minus_x_a"),
                                           ("energy error", "energy_error"), ("status", "status"),
                                           ("message", "message")]))
    out.append("<h2>9. Conclusions</h2><table><tr><th>claim</th><th>regime</th><th>paper</th>"
               "<th>measured</th><th>verdict</th></tr>")
    for c in rep["claims"]:
        cls = "v-" + c["verdict"].split()[0]
        out.append(f"<tr><td style='text-align:left'>{html.escape(c['claim'])}</td>"
                   f"<td>{html.escape(c['regime'])}</td>"
                   f"<td style='text-align:left'>{html.escape(json.dumps(c['paper']))}</td>"
                   f"<td style='text-align:left'><code>{html.escape(json.dumps(c['measured'], default=float))}"
                   f"</code></td><td class='{cls}'>{c['verdict']}</td></tr>")
    out.append("</table></body></html>")
    return "\n".join(out)


# ---------------------------------------------------------------------------------------------


def build(profile_name="quick", out_dir="report", workers=None, progress=True):
    t0 = time.perf_counter()
    prof = get_profile(profile_name)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    store = Store(out / "store")

    sections = {
        "cor_vs_psi": [t for v in prof.speeds for t in angle_tasks(prof, v)],
        "normal_regime": normal_regime.tasks(prof) + normal_regime.stiffness_tasks(prof),
        "work_precision": work_precision.tasks(prof),
    }
    hard = hard_cases.scenarios()
    sections["hard_cases"] = [t for _, t in hard]
    contact_scan = contact_law.tasks(prof)
    sections["contact_law"] = [t for _, t in contact_scan]
    everything = [t for ts in sections.values() for t in ts]

    def stage(text):
        if progress:
            print(text, file=sys.stderr, flush=True)

    stage(f"report ({prof.name}): {len(everything)} impacts (reused from {store.directory} "
          "where already run; the numba kernels compile on the first run only)")
    rows = run_tasks(everything, store, workers=workers, progress=progress,
                     desc=f"report ({prof.name})")
    by_key = {r["key"]: r for r in rows}
    section_time = {name: float(sum(by_key[t.key].get("wall_time_s") or 0.0
                                    for t in {t.key: t for t in ts}.values()))
                    for name, ts in sections.items()}

    stage(f"band tests: {prof.band_seeds} lattice seeds per body, and the FEM band tests")
    t_el = time.perf_counter()
    el = elastic.analyse(prof.preset, prof.band_seeds)
    section_time["elastic"] = time.perf_counter() - t_el
    rows_by_speed = {v: [by_key[t.key] for t in angle_tasks(prof, v)] for v in prof.speeds}
    fig2 = seed_fig2.analyse(rows_by_speed, el["nu_disk"],
                             "the lattice's own nu2D (band test, disk lattice, clamped, gauge)")
    mu_fit = seed_fig4.analyse(fig2)
    stage("tilt: one FEM solve per angle and speed, and the quasi-static lattice against the "
          "FEM (about a minute)")
    t_tilt = time.perf_counter()
    tilts = tilt.analyse(fig2, el["E_wall"])
    quasi = tilt.quasi_static(prof.preset, el["E_wall"], el["nu_wall"], prof.band_seeds)
    section_time["tilt (FEM solves)"] = time.perf_counter() - t_tilt
    regime = normal_regime.analyse([by_key[t.key] for t in normal_regime.tasks(prof)])
    regime["stiffness"] = normal_regime.analyse_stiffness(
        [by_key[t.key] for t in normal_regime.stiffness_tasks(prof)])
    wp = work_precision.analyse(prof, [by_key[t.key] for t in sections["work_precision"]])
    hard_res = hard_cases.analyse([(n, by_key[t.key]) for n, t in hard])
    contact_res = contact_law.analyse([(n, by_key[t.key]) for n, t in contact_scan])

    elastic.figure(el, out / "elastic.png")
    seed_fig2.figure(fig2, out / "cor_vs_psi.png")
    seed_fig4.figure(fig2, mu_fit, out / "mu_vs_psi.png")
    tilt.figure(tilts, fig2, out / "tilt.png")
    normal_regime.figure(regime, out / "normal_regime.png", regime["stiffness"])
    work_precision.figure(wp, out / "work_precision.png")
    work_precision.history_figure(work_precision.energy_histories(prof),
                                  out / "energy_history.png")

    first = next(r for r in rows_by_speed[PAPER["speed"]] if r.get("status") == "ok")
    rep = {
        "profile": prof.name, "commit": _commit(),
        "setup": {
            "preset": prof.preset, "samples": prof.samples, "speeds": list(prof.speeds),
            "psi1": list(prof.psis), "versions": _versions(), "machine": _machine(),
            "dimensionless_groups": {k: first[k] for k in (
                "v0_over_c_disk", "v0_over_c_wall", "k_wall_over_k_disk", "rc_over_l_disk",
                "rc_over_l_wall", "n_disk", "n_wall")},
            "section_time_s": section_time,
        },
        "elastic": el, "cor_vs_psi": fig2, "mu_fit": mu_fit, "tilt": tilts,
        "tilt_quasi_static": quasi, "normal_regime": regime,
        "work_precision": wp, "hard_cases": hard_res, "contact_law": contact_res,
        "claims": [_nu_claim(el), _tilt_claim(quasi)] + _claims(fig2, mu_fit, regime),
    }
    rep["wall_time_s"] = time.perf_counter() - t0
    (out / "report.json").write_text(json.dumps(rep, indent=1, default=float) + "\n")
    (out / "index.html").write_text(_html(rep))
    return rep


def main(argv=None):
    logging.basicConfig(level=logging.WARNING)
    p = argparse.ArgumentParser(prog="python -m validation.report",
                                description="Write the validation report (HTML + JSON).")
    p.add_argument("--profile", default="quick", help="quick (default) or paper")
    p.add_argument("--out", default="report", help="output directory (default ./report)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: all cores)")
    args = p.parse_args(argv)
    try:
        rep = build(args.profile, args.out, args.workers, progress=True)
    except ValueError as exc:
        sys.stderr.write(f"python -m validation.report: error: {exc}\n")
        return 2
    page = (Path(args.out) / "index.html").resolve()
    print(f"wrote {Path(args.out) / 'index.html'} and {Path(args.out) / 'report.json'} in "
          f"{rep['wall_time_s']:.0f} s; open {page.as_uri()}")
    for c in rep["claims"]:
        print(f"  {c['verdict']:>15}: {c['claim']} [{c['regime']}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
