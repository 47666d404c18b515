"""Speed against error, and the choice of each integrator's default dt.

Two measurements on the profile's preset:

- **Deterministic regime** (``Profile.wp.speed``, v0/c_wall = 0.1): one impact is a smooth
  function of its initial state there, so the COR error of a run is ``|e - e_ref|`` against a reference
  run (PEFRL at ``wp.reference_fraction`` of its limit).  Each integrator runs at the
  fractions ``wp.fractions`` of its own stability limit, at each angle of ``wp.angles``.  The
  default dt of a scheme (its ``dt_fraction``) must be at most the largest fraction whose COR
  error stays below 1e-4 at every angle.
- **The paper's sonic speed** (v0 = 0.1 c): one impact is chaotic there (round-off alone moves
  e(0) by ~0.04), so no run has a COR error to speak of.  Instead ``wp.chaos_samples`` lattices
  run at each scheme's default dt and at the paper's dt = 1e-3 (Forest-Ruth), and the means are
  compared against their standard errors.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import NullFormatter

from latticeimpact import build_system, dt_limit, preset
from latticeimpact.impl_numba import DEFAULT_INTEGRATOR, SCHEMES, cost_per_time
from latticeimpact.runs.sweep import Task

from .. import html as H
from .common import PAPER, style

INTEGRATORS = ("verlet", "forest-ruth", "pefrl", "yoshida6")
COR_TOLERANCE = 1e-4
PAPER_DT = 1e-3             # the paper's time step, R/c
REFERENCE = "pefrl"


def _dt(profile, integrator, angle, fraction):
    scene = preset(profile.wp.preset, seed=0, angle_deg=angle, speed=profile.wp.speed)
    return float(fraction * dt_limit(build_system(scene), integrator))


def _task(profile, integrator, angle, fraction):
    return Task(preset=profile.wp.preset, seed=0, angle_deg=angle, speed=profile.wp.speed,
                integrator=integrator, dt=_dt(profile, integrator, angle, fraction))


def _chaos_task(profile, sample, integrator, dt=None):
    return Task(preset=profile.wp.preset, seed=sample, speed=PAPER["speed"],
                integrator=integrator, dt=dt, sample=sample)


def deterministic_tasks(profile):
    out = [_task(profile, REFERENCE, a, profile.wp.reference_fraction) for a in profile.wp.angles]
    out += [_task(profile, i, a, f) for a in profile.wp.angles for i in INTEGRATORS
            for f in profile.wp.fractions]
    return out


def chaos_tasks(profile):
    out = [_chaos_task(profile, s, "forest-ruth", PAPER_DT)
           for s in range(profile.wp.chaos_samples)]
    out += [_chaos_task(profile, s, i) for i in INTEGRATORS
            for s in range(profile.wp.chaos_samples)]
    return out


def tasks(profile):
    return deterministic_tasks(profile) + chaos_tasks(profile)


def _mean_se(values):
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if len(v) == 0:
        return None, None, 0
    se = float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else None
    return float(v.mean()), se, len(v)


def _chaos(profile, by_key):
    def rows(integrator, dt=None):
        return [by_key[_chaos_task(profile, s, integrator, dt).key]
                for s in range(profile.wp.chaos_samples)]

    def stats(rs):
        ok = [r for r in rs if r["status"] == "ok" and r["separated"]]
        m, se, n = _mean_se(r["cor"] for r in ok)
        return {"cor_mean": m, "cor_se": se, "count": n, "failed": len(rs) - len(ok),
                "energy_error_max": max((r["energy_error"] for r in ok), default=None),
                "wall_time_mean_s": _mean_se(r["wall_time_s"] for r in ok)[0],
                "dt_mean": _mean_se(r["dt"] for r in ok)[0]}

    ref = stats(rows("forest-ruth", PAPER_DT))
    out = {"speed": PAPER["speed"], "samples": profile.wp.chaos_samples,
           "reference": dict(ref, integrator="forest-ruth", dt=PAPER_DT), "integrators": {}}
    for name in INTEGRATORS:
        s = stats(rows(name))
        if s["cor_mean"] is not None and ref["cor_mean"] is not None:
            s["difference"] = s["cor_mean"] - ref["cor_mean"]
            s["difference_se"] = (float(np.hypot(s["cor_se"], ref["cor_se"]))
                                  if s["cor_se"] is not None and ref["cor_se"] is not None
                                  else None)
        out["integrators"][name] = s
    return out


@dataclass(frozen=True)
class WorkPrecision:
    """Speed against error: per integrator (``integrators``), its points at each fraction of
    its limit and angle, against a PEFRL reference at ``reference_fraction`` of its limit;
    and the paper's speed, where one impact is chaotic (``paper_speed``: means over lattices)."""

    preset: str
    speed: float
    v0_over_c_wall: float | None
    angles: list
    fractions: list
    reference_fraction: float
    reference: dict
    cor_tolerance: float
    integrators: dict
    paper_speed: dict

    def to_dict(self):
        return asdict(self)


def analyse(profile, rows) -> WorkPrecision:
    by_key = {r["key"]: r for r in rows}
    refs = {a: by_key[_task(profile, REFERENCE, a, profile.wp.reference_fraction).key]
            for a in profile.wp.angles}
    integrators = {}
    for name in INTEGRATORS:
        pts = []
        for a in profile.wp.angles:
            for f in profile.wp.fractions:
                r = by_key[_task(profile, name, a, f).key]
                p = {"angle_deg": a, "fraction": f, "dt": r["task_dt"]}
                if r["status"] != "ok" or not r["separated"]:
                    pts.append(dict(p, status=r["status"] if r["status"] != "ok" else "capped"))
                    continue
                ref_cor = refs[a].get("cor")
                pts.append(dict(p, status="ok", wall_time_s=r["wall_time_s"],
                                energy_error=r["energy_error"],
                                cor_error=abs(r["cor"] - ref_cor) if ref_cor else None))

        def passes(f):
            here = [p for p in pts if p["fraction"] == f]
            return all(p["status"] == "ok" and p["cor_error"] is not None
                       and p["cor_error"] < COR_TOLERANCE for p in here)

        within = [f for f in profile.wp.fractions if passes(f)]
        at0 = sorted((p for p in pts if p["status"] == "ok" and p["angle_deg"] == 0.0),
                     key=lambda p: p["dt"])
        order = (float(np.polyfit(np.log([p["dt"] for p in at0]),
                                  np.log([p["energy_error"] for p in at0]), 1)[0])
                 if len(at0) >= 3 else None)
        largest = max(within) if within else None
        default = SCHEMES[name].dt_fraction
        integrators[name] = {
            "default": name == DEFAULT_INTEGRATOR,
            "force_evaluations_per_step": SCHEMES[name].force_evaluations,
            "cost_per_time": cost_per_time(SCHEMES[name]),
            "points": pts, "energy_order": order, "largest_fraction_within_tolerance": largest,
            "default_fraction": default,
            "default_within_tolerance": largest is not None and default <= largest,
            "max_cor_error_at_default": max((p["cor_error"] for p in pts
                                             if p["fraction"] == default and p.get("cor_error")
                                             is not None), default=None)}
    return WorkPrecision(
        preset=profile.wp.preset, speed=profile.wp.speed,
        v0_over_c_wall=next(iter(refs.values())).get("v0_over_c_wall"),
        angles=list(profile.wp.angles), fractions=list(profile.wp.fractions),
        reference_fraction=profile.wp.reference_fraction,
        reference={str(a): {"integrator": REFERENCE, "dt": r.get("dt"), "cor": r.get("cor"),
                            "energy_error": r.get("energy_error")} for a, r in refs.items()},
        cor_tolerance=COR_TOLERANCE, integrators=integrators,
        paper_speed=_chaos(profile, by_key))


FONT = 10
"""The figure's font size (pt): it is drawn at most as wide as the page's column, so this is
the size a reader sees."""


def figure(res, path):
    """(a) COR error and (b) energy error against the cost, (c) the paper's speed; the legend,
    shared by the three, fills the fourth quadrant, clear of every point and line."""
    plt = style()
    with plt.rc_context({"font.size": FONT, "axes.titlesize": FONT, "axes.labelsize": FONT,
                         "xtick.labelsize": FONT, "ytick.labelsize": FONT,
                         "legend.fontsize": FONT}):
        fig, grid = plt.subplots(2, 2, figsize=(8.8, 7.6))
        _draw(res, grid[0, 0], grid[0, 1], grid[1, 0], grid[1, 1])
        fig.suptitle(f"work-precision, preset {res.preset}: each scheme at "
                     f"{', '.join(f'{f:g}' for f in res.fractions)} of its stability limit")
        fig.tight_layout()
        fig.savefig(path)
    plt.close(fig)


def _draw(res, ax_cor, ax_energy, ax_chaos, ax_legend):
    colours = dict(zip(INTEGRATORS, ("C0", "C1", "C2", "C3")))
    styles = (("o", "-"), ("s", "--"), ("^", ":"))
    handles = []
    for name, d in res.integrators.items():
        for k, a in enumerate(res.angles):
            ok = sorted((p for p in d["points"] if p["status"] == "ok" and p["angle_deg"] == a),
                        key=lambda p: p["wall_time_s"])
            t = [p["wall_time_s"] for p in ok]
            mk, ls = styles[k % len(styles)]
            ax_cor.loglog(t, [max(p["cor_error"], 1e-16) for p in ok], mk + ls, ms=4,
                          color=colours[name])
            ax_energy.loglog(t, [max(p["energy_error"], 1e-16) for p in ok], mk + ls, ms=4,
                             color=colours[name])
        slope = (fr": energy error $\propto \Delta t^{{{d['energy_order']:.2f}}}$ at γ = 0"
                 if d["energy_order"] else "")
        handles.append(Line2D([], [], color=colours[name], lw=2, label=name + slope))
    for k, a in enumerate(res.angles):
        mk, ls = styles[k % len(styles)]
        handles.append(Line2D([], [], color="gray", marker=mk, ls=ls, ms=4,
                              label=f"γ = {a:.3g}° (Ψ1 = {math.tan(math.radians(a)):.3g})"))
    for name, d in res.integrators.items():
        at = [p for p in d["points"] if p["status"] == "ok" and p["fraction"] == d[
            "default_fraction"] and p.get("cor_error") is not None]
        if d["default"] and at:
            ax_cor.loglog([p["wall_time_s"] for p in at],
                          [max(p["cor_error"], 1e-16) for p in at], "*", ms=16, mfc="none",
                          color="k")
            handles.append(Line2D([], [], marker="*", ms=12, mfc="none", color="k", ls="",
                                  label=f"(a) the default: {name} at {d['default_fraction']:g} "
                                        "of its limit"))
    ax_cor.axhline(res.cor_tolerance, color="gray", ls=":")
    handles.append(Line2D([], [], color="gray", ls=":",
                          label=f"(a) COR tolerance {res.cor_tolerance:g}"))
    ax_cor.set_ylabel(r"$|e - e_{ref}|$")
    ax_energy.set_ylabel(r"max$|E - E_0|$ / KE$_0$")
    for ax in (ax_cor, ax_energy):
        ax.xaxis.set_minor_formatter(NullFormatter())      # no crowded minor labels
        ax.set_xlabel("wall time per impact (s)")
    vc = f" ($v_0/c_{{wall}}$ = {res.v0_over_c_wall:.2g})" if res.v0_over_c_wall else ""
    ax_cor.set_title(f"(a) COR error, $v_0$ = {res.speed:g} c{vc}")
    ax_energy.set_title("(b) energy error, the same runs")
    _draw_chaos(res.paper_speed, ax_chaos, handles)
    ax_legend.axis("off")
    ax_legend.legend(handles=handles, loc="center", frameon=False, handlelength=2.4)


def _draw_chaos(ch, ax_chaos, handles):
    """Panel (c): each scheme's mean e(0) at the paper's chaotic speed, and the reference."""
    ref = ch["reference"]
    names = list(ch["integrators"])
    means = [ch["integrators"][n]["cor_mean"] for n in names]
    ses = [ch["integrators"][n]["cor_se"] or 0.0 for n in names]
    x = np.arange(len(names))
    ax_chaos.errorbar(x, [m if m is not None else np.nan for m in means], yerr=ses, fmt="o",
                      capsize=3, color="k")
    handles.append(Line2D([], [], marker="o", color="k", ls="",
                          label="(c) each scheme at its default Δt, mean ± se"))
    if ref["cor_mean"] is not None:
        se = ref["cor_se"] or 0.0
        ax_chaos.axhspan(ref["cor_mean"] - se, ref["cor_mean"] + se, color="gray", alpha=0.3)
        handles.append(Patch(color="gray", alpha=0.3, label=f"(c) forest-ruth at Δt = "
                                                            f"{ref['dt']:g}, mean ± se"))
    ax_chaos.set_xticks(x, names)
    ax_chaos.set_ylabel("mean e(0)")
    ax_chaos.set_title(f"(c) $v_0$ = {ch['speed']:g} c (chaotic): {ch['samples']} lattices")


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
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
                 "energy error; (c) the paper's speed, mean e(0) ± se over "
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
