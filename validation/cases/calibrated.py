"""The paper at its own calibration point: Figs. 2 and 4 at the calibrated speed, and the
statistics that decide its claims.

The speed is the one calibrated on the paper's normal COR e(0) = 0.95
(``latticeimpact.model.scene.REGIMES``); nothing else is adjusted.  Each angle's lattices also hit
the wall normally at the oblique impact's normal speed ``v0 cos(gamma)``: e(Psi1) minus that
control, paired by lattice, is the oblique effect itself, apart from the slower normal impact.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from fem_reference import theory as th
from latticeimpact.model.scene import REGIMES, speed_for
from latticeimpact.runs.sweep import Task, outcome

from .. import html as H
from .. import stats
from .common import PAPER, angle_tasks, psi_of, style

PAPER_C = PAPER["speed"]
"""The paper's v0 = 0.1 c: under the calibration its unit of velocity is c_paper = v0 / 0.1."""


def speed(profile) -> float:
    return speed_for(profile.preset, regime="calibrated")


def tasks(profile):
    """The oblique impacts, and the normal control of each at ``v0 cos(gamma)``."""
    v = speed(profile)
    oblique = angle_tasks(profile, v, profile.cal.angles, profile.cal.samples)
    control = [Task(preset=t.preset, seed=t.seed, angle_deg=0.0,
                    speed=v * math.cos(math.radians(t.angle_deg)), sample=t.sample)
               for t in oblique]
    return oblique, control


def pairs(profile, oblique):
    """The oblique impacts also run with the elastic disk: the first ``profile.cal.pairs``
    lattices of each angle, the check (:mod:`.rigid`) that chooses the section's disk."""
    return [t for t in oblique if t.sample < profile.cal.pairs]


@dataclass(frozen=True)
class Curve:
    """Per Psi1: mean, sd, se and count over the valid impacts."""

    psi1: list
    mean: list
    sd: list
    se: list
    n: list


@dataclass(frozen=True)
class CalibratedResult:
    v0_over_c_wall: float
    ci: tuple
    provenance: str
    speed: float
    cor: Curve
    mu: Curve
    normal_control: Curve
    gain: Curve
    tilt: Curve
    control_rotation: Curve        # the controls' disk rotation energy / initial energy
    control_wall: Curve            # the controls' wall energy / initial energy
    control_contact: Curve         # the controls' contact length x_c - x_a at maximum force, R
    left_out: dict
    tests: dict
    eq1: dict
    eq2: dict
    disk: str = "elastic"          # the disk the section's impacts ran with, and the paired
    disk_check: dict = None        # check that chose it (rigid.analyse_regime's overall)

    def to_dict(self):
        d = asdict(self)
        d["tests"] = {k: t.to_dict() for k, t in self.tests.items()}
        for name in ("cor", "mu"):
            d[f"{name}_vs_psi"] = {"psi1": d[name]["psi1"], name: d[name]["mean"],
                                   "sd": d[name]["sd"], "se": d[name]["se"], "n": d[name]["n"]}
        d["oblique_gain"] = {"psi1": d["gain"]["psi1"], "gain": d["gain"]["mean"],
                             "se": d["gain"]["se"], "n": d["gain"]["n"]}
        return d


def _curve(groups) -> Curve:
    keys = sorted(groups)
    cols = [stats.mean_se(groups[k]) for k in keys]
    return Curve(keys, *[[c[i] for c in cols] for i in range(4)])


def analyse(profile, oblique_rows, control_rows, nu, E_wall, fem_tilts=None):
    """Curves, the oblique gain, and the tests.  ``fem_tilts([(load, mu, nu), ...])`` gives
    the FEM's chord tilt at each load (in E_wall R) and mu, in one call, so that the solves
    can run side by side (None: leave that reading of Eq. (1) out)."""
    regime = REGIMES[profile.preset]["calibrated"]
    v = speed(profile)
    by_seed = {(r["task_seed"], r["task_sample"]): r for r in control_rows}
    groups = {k: {} for k in ("cor", "mu", "control", "gain", "tilt", "x_a", "x_c", "force",
                              "rot", "wall", "contact")}
    left_out = {}
    for r in oblique_rows:
        p = round(psi_of(r["task_angle_deg"]), 6)     # the angles are rounded to 1e-6 deg
        kind = outcome(r)
        if kind != "valid":
            left_out.setdefault(kind, {}).setdefault(p, 0)
            left_out[kind][p] += 1
            continue
        c = by_seed.get((r["task_seed"], r["task_sample"]))
        c = c if c is not None and outcome(c) == "valid" else None
        c_cor = c["cor"] if c is not None else None
        span = (c["x_c"] - c["x_a"]) if c is not None and c.get("x_a") is not None else None
        for name, value in (("rot", c and c.get("budget_e_rot")), ("contact", span),
                            ("wall", c and c.get("budget_e_wall")),
                            ("cor", r["cor"]), ("mu", r["mu"]), ("control", c_cor),
                            ("gain", None if c_cor is None else r["cor"] - c_cor),
                            ("tilt", r.get("tan_alpha_lattice")), ("x_a", r.get("x_a")),
                            ("x_c", r.get("x_c")), ("force", r.get("normal_force_max"))):
            if value is not None:
                groups[name].setdefault(p, []).append(value)
    cor, mu = _curve(groups["cor"]), _curve(groups["mu"])
    tests = {"trend": stats.trend(groups["cor"], upto=PAPER["psi_peak"]),
             "exceeds_one": stats.exceeds_one(groups["cor"]),
             "peak": stats.peak(groups["cor"], target=PAPER["psi_peak"])}
    means = {k: {p: float(np.mean(vals)) for p, vals in groups[k].items()}
             for k in ("mu", "tilt", "x_a", "x_c", "force")}
    e0 = cor.mean[cor.psi1.index(0.0)] if 0.0 in cor.psi1 else None
    return CalibratedResult(
        v0_over_c_wall=regime.v0_over_c_wall, ci=tuple(regime.ci), provenance=regime.provenance,
        speed=v, cor=cor, mu=mu, normal_control=_curve(groups["control"]),
        gain=_curve(groups["gain"]), tilt=_curve(groups["tilt"]),
        control_rotation=_curve(groups["rot"]), control_wall=_curve(groups["wall"]),
        control_contact=_curve(groups["contact"]), left_out=left_out, tests=tests,
        eq1=_eq1(cor, means, e0, nu, E_wall, fem_tilts), eq2=_eq2(cor, mu, v))


def _eq1(cor, means, e0, nu, E_wall, fem_tilts):
    """Eq. (1) with e^alpha = the measured e(0), read three ways: the paper's printed tilt, each
    angle's mean measured lattice tilt, and the FEM's tilt at the same load and mu."""
    if e0 is None:
        return {}
    out = {}
    ways = {"paper's formula": lambda p: float(th.tan_alpha_paper(
                means["x_a"][p], means["x_c"][p], means["mu"][p], nu)),
            "lattice (measured)": lambda p: means["tilt"][p]}
    angles = [(p, e, se) for p, e, se in zip(cor.psi1, cor.mean, cor.se)
              if p != 0.0 and p in means["tilt"] and se is not None]
    if fem_tilts is not None:
        fem = dict(zip([p for p, _, _ in angles], fem_tilts(
            [(means["force"][p] / E_wall, means["mu"][p], nu) for p, _, _ in angles])))
        ways["FEM, same load and mu"] = fem.get
    for name, tilt in ways.items():
        pts = []
        for p, e, se in angles:
            t = tilt(p)
            if t is None:
                continue
            pred = float(th.cor_paper(p, e0, means["mu"][p], t))
            pts.append({"psi1": p, "tan_alpha": t, "eq1": pred, "residual": e - pred,
                        "z": (e - pred) / se})
        res = np.array([q["residual"] for q in pts])
        z = np.array([q["z"] for q in pts])
        out[name] = {"points": pts, "rms_residual": float(np.sqrt(np.mean(res**2))) if pts
                     else None, "reduced_chi2": float(np.mean(z**2)) if pts else None}
    return out


def _eq2(cor, mu, v):
    """Fit Eq. (2) to mu(Psi1 > 0), in lattice units (c) and in the paper's units
    (c_paper = v0 / 0.1), where zeta and eta*rho compare directly with 0.317 and 0.0416.

    In the paper's units the log term is ``ln(4 c_paper / (v0 cos g)) = ln(40 / cos g)`` and
    ``eta*rho`` is in ``c_paper / R``: the fit (in lattice units, c/R) divided by c_paper."""
    rows = [(p, m, s, e) for p, m, s, e in zip(mu.psi1, mu.mean, mu.sd, cor.mean)
            if p > 0 and m is not None and e is not None]
    if len(rows) < 3:
        return {"points": len(rows)}
    psi, m, sd, e = (np.array(x, dtype=float) for x in zip(*rows))
    sigma = None if np.any(~np.isfinite(sd)) or np.any(sd <= 0) else sd
    out = {"points": len(rows)}
    for units, c in (("lattice", 1.0), ("paper", v / PAPER_C)):
        try:
            popt, perr, _ = th.fit_mu_toy(psi, m, e, v, sigma, c=c)
        except (RuntimeError, ValueError) as exc:
            out[units] = {"fit_error": str(exc)}
            continue
        fit = {"zeta": float(popt[0]), "zeta_err": float(perr[0]),
               "eta_rho": float(popt[1] / c), "eta_rho_err": float(perr[1] / c), "c": c}
        if units == "paper":
            fit["zeta_z"] = (fit["zeta"] - PAPER["zeta"]) / fit["zeta_err"]
            fit["eta_rho_z"] = (fit["eta_rho"] - PAPER["eta_rho"]) / fit["eta_rho_err"]
        out[units] = fit
    return out


def figure_cor(res: CalibratedResult, path):
    plt = style()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    c, n = res.cor, res.normal_control
    psi, mean = np.array(c.psi1), np.array(c.mean, float)
    se = np.array([s or 0.0 for s in c.se])
    # one kind of bar in the figure: the se of each mean, the text's comparisons being of means
    ax.errorbar(psi, mean, yerr=se, fmt="o", ms=4, color="C0", label="oblique, mean ± se")
    ax.errorbar(n.psi1, n.mean, yerr=[s or 0 for s in n.se], fmt="s", ms=3, color="C2",
                mfc="none", label=r"normal control at $v_0\cos\gamma$, mean ± se")
    x = np.linspace(0, max(psi), 200)
    ax.plot(x, th.cor_paper(x, PAPER["e_normal"], np.interp(x, c.psi1, res.mu.mean),
                           np.interp(x, [q["psi1"] for q in _pts(res, "paper's formula")],
                                     [q["tan_alpha"] for q in _pts(res, "paper's formula")])),
            "-", color="C3", lw=1, label=r"Eq. (1), $e^\alpha$ = 0.95, paper's tilt")
    ax.axhline(1.0, color="k", lw=0.6)
    ax.axvline(PAPER["psi_peak"], color="gray", lw=0.6, ls=":", label="paper's peak")
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel("coefficient of normal restitution $e$")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=2)
    fig.savefig(path)
    plt.close(fig)


def _pts(res, name):
    return res.eq1.get(name, {}).get("points") or [{"psi1": 0.0, "tan_alpha": 0.0}]


def figure_mu(res: CalibratedResult, path):
    plt = style()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    m = res.mu
    keep = [k for k, p in enumerate(m.psi1) if p > 0]        # mu at Psi1 = 0 is noise
    psi = np.array([m.psi1[k] for k in keep])
    ax.errorbar(psi, [m.mean[k] for k in keep], yerr=[m.se[k] or 0 for k in keep], fmt="o",
                ms=4, label="lattice, mean ± se")
    x = np.linspace(1e-3, max(psi), 200)
    cor = np.interp(x, res.cor.psi1, res.cor.mean)
    c_paper = res.speed / PAPER_C
    # eta*rho in c_paper / R is eta*rho * c_paper in the lattice's c / R
    ax.plot(x, th.mu_toy(x, PAPER["zeta"], PAPER["eta_rho"] * c_paper, cor, res.speed,
                         c=c_paper), "-",
            color="C3", lw=1, label=r"Eq. (2), paper's $\zeta$ = 0.317, $\eta\rho$ = 0.0416")
    fit = res.eq2.get("paper", {})
    if "zeta" in fit:
        ax.plot(x, th.mu_toy(x, fit["zeta"], fit["eta_rho"] * c_paper, cor, res.speed,
                             c=c_paper), "--",
                color="C0", lw=1, label=fr"Eq. (2) fit: $\zeta$ = {fit['zeta']:.3g}, "
                                        fr"$\eta\rho$ = {fit['eta_rho']:.3g}")
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel(r"$\mu = |J_t| / |J_n|$")
    ax.set_ylim(bottom=0)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.14))     # below: Eq. (2) peaks mid-axes
    fig.savefig(path)
    plt.close(fig)


def controls(c):
    """Section 1's normal controls as e(0) against the speed: per Psi1, v0/c_wall (the
    calibrated one times cos gamma), mean, se and n."""
    n = c.normal_control
    return [{"psi1": p, "v0_over_c_wall": c.v0_over_c_wall / math.sqrt(1 + p**2), "cor": m,
             "cor_se": se, "n": k} for p, m, se, k in zip(n.psi1, n.mean, n.se, n.n)]


# ---------------------------------------------------------------------------------------------
# the report's section


def _disk_note(c):
    """Which disk the section's impacts ran with, and the paired check that chose it."""
    o = c.disk_check or {}
    if c.disk == "rigid":
        return ("<p>This section's impacts ran with the <b>rigid disk</b>: the model the "
                "scene needs, as the paired check of section 8 admits it here. Over "
                f"{o['n']} oblique impacts run with both disks on the same lattices, "
                f"e<sub>rigid</sub> − e<sub>elastic</sub> = {H.unc(o['de'], o['de_se'])}, "
                f"within its bound {H.num(o['bound'], 2)}, and the elastic disk keeps at most "
                f"{H.num(o['internal_max'], 2)} of the initial energy inside it.</p>")
    return ("<p>This section's impacts ran with the <b>elastic disk</b>, the paper's model: "
            "the paired check of section 8 does not admit the rigid disk here"
            + (f" (e<sub>rigid</sub> − e<sub>elastic</sub> = {H.unc(o['de'], o['de_se'])} "
               f"over {o['n']} pairs)" if o.get("de") is not None else "") + ".</p>")


def section(r):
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
        _disk_note(c),
        H.figure("fig2_calibrated.png", f"<b>Fig. 2 at the calibrated speed.</b> Circles: mean "
                 f"e over n ≥ {n} lattices per angle. Squares: the same lattices at normal "
                 "incidence and the normal speed v0 cos γ. Every bar is ± se of the mean (the "
                 "table gives the sd over the lattices). Line: the "
                 "paper's Eq. (1) with e<sup>α</sup> = 0.95 and the paper's tilt formula at the "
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
