"""The continuum limit where e > 1 lives: the lattice refined at the slow root.

At the calibrated speed e > 1 is not reproduced at any K, so the refinement there cannot say
whether e > 1 survives it.  e > 1 is seen at the slow root (:data:`REGIMES`' ``slow``: the
other speed where e(0) = 0.95 at K = 1).  This case refines the lattice there, with the same
design as the calibrated refinement (:func:`.refinement.tasks`: rigid disk, each lattice the
same at every angle, its normal control at v0 cos gamma), in two ways:

- ``fixed``: every K at K = 1's slow root, the same v0/c_wall;
- ``own``: every K at its own slow root, where its own e(0) = 0.95 (the crossing of its normal
  controls at the fixed speed, :func:`own_roots`; K = 1's is the fixed speed by its
  calibration), where K has one among those controls' speeds.

Per angle, e - 1 is extrapolated to l -> 0 as the gaps are
(:func:`validation.stats.extrapolate_gap`,
judged by :func:`validation.stats.converged`): e > 1 survives at an angle where the finest K has
e > 1 (one-sided t test, Holm 5 % over the angles) and a line fits better than a power law
through 0, with its limit above 0 by 2 se (a line that climbs toward 1 from below is not an
e > 1).
"""

from __future__ import annotations

import math

from latticeimpact.model.scene import REGIMES, preset

from .. import html as H
from .. import stats
from . import refinement
from .common import style

REGIME = "slow"
TARGET = 0.95
"""e(0) at each K's own root: the criterion of the calibration (the paper's e(0))."""


def fixed_speeds(profile) -> dict:
    """``{K: v0/c_wall}``: every K of the profile at K = 1's slow root ({} where the preset
    has none, or the profile refines nothing)."""
    regime = REGIMES.get(profile.preset, {}).get(REGIME)
    if regime is None:
        return {}
    return {k: regime.v0_over_c_wall for k in profile.continuum.refines}


def own_roots(by_refine, rows_of, speeds) -> dict:
    """``{K: v0/c_wall or None}``: where each K > 1's normal controls at the fixed speed
    (and its Psi1 = 0 there) cross e(0) = 0.95, linear in log v between the bracketing
    points nearest the fixed speed (:func:`.refinement.crossing`); None where they do not."""
    out = {}
    for k, (oblique, control) in by_refine.items():
        if k == 1:
            continue
        curve = refinement.normal_curve(oblique, control, rows_of(oblique + control),
                                        speeds[k])
        out[k] = refinement.crossing(curve, TARGET, branch="slow")
    return out


def root_interval(curve):
    """Where the curve's e(0) +- se crosses 0.95: the root's +-1 se interval, lowest first
    (either end None where the shifted curve does not cross)."""
    ends = [refinement.crossing([{**p, "cor": p["cor"] + s * (p["cor_se"] or 0.0)}
                                 for p in curve if p["cor"] is not None], TARGET, "slow")
            for s in (1.0, -1.0)]
    known = sorted(e for e in ends if e is not None)
    return [known[0], known[-1]] if len(known) == 2 else ends


def _extrapolation(spacing, lattice):
    """Per Psi1 > 0: e - 1 against l/R over the refinements, and its verdict."""
    out = []
    for q in lattice[min(lattice)]:
        if q["psi1"] <= 0:
            continue
        at = {k: next(r for r in rows if r["psi1"] == q["psi1"]) for k, rows in lattice.items()}
        x = stats.extrapolate_gap(spacing, {k: ((r["cor"] - 1.0) if r["cor"] is not None
                                                    else None, r["cor_se"])
                                                for k, r in at.items()})
        out.append({"psi1": q["psi1"], **x, "verdict": stats.converged(x)})
    return out


def _largest(lattice):
    """Per K: the angle of the largest mean e, that e, its se and n."""
    out = {}
    for k, rows in lattice.items():
        ok = [r for r in rows if r["cor"] is not None and r["n"] >= stats.MIN_PER_ANGLE]
        if ok:
            r = max(ok, key=lambda q: q["cor"])
            out[str(k)] = {"psi1": r["psi1"], "cor": r["cor"], "cor_se": r["cor_se"],
                           "n": r["n"]}
    return out


def _set(name, speeds, by_refine, rows_of, spacing):
    """One set of runs (``fixed`` or ``own``): its rows per K, the largest e per K, the
    extrapolation of e - 1 per angle and of the largest e, and the test."""
    lattice, normal = {}, {}
    for k, (oblique, control) in by_refine.items():
        rows = rows_of(oblique + control)
        lattice[k] = refinement.lattice_rows(oblique, control, rows)
        normal[k] = refinement.normal_curve(oblique, control, rows, speeds[k])
    sp = {k: spacing[k] for k in lattice}
    extrap = _extrapolation(sp, lattice)
    largest = _largest(lattice)
    top = stats.extrapolate_gap(
        sp, {int(k): (q["cor"] - 1.0, q["cor_se"]) for k, q in largest.items()})
    refines = sorted(lattice)
    enough = bool(lattice) and all(r["n"] >= stats.MIN_PER_ANGLE for rows in lattice.values()
                                   for r in rows)
    finest = lattice[max(refines)] if refines else []
    above = stats.exceeds_one({r["psi1"]: r["cor_values"] for r in finest})
    finest_above = set(above.detail.get("angles_above_1", ()))
    survives = [g["psi1"] for g in extrap if g["verdict"] == "elsewhere" and g["g0"] > 0
                and g["psi1"] in finest_above]
    test = stats.Test(
        "per angle, e - 1 against l/R: a power law through 0 or a line (weighted, chi^2 at "
        "95 %; see validation.stats.converged); e > 1 survives where the finest K "
        "has e > 1 (one-sided t, Holm 5 %) and the line fits better, its limit > 0 by 2 se",
        "angles where e > 1 survives", float(len(survives)),
        sum(r["n"] for rows in lattice.values() for r in rows),
        testable=enough and len(refines) >= 3,
        detail={"survives_at": survives,
                "verdicts": {str(g["psi1"]): g["verdict"] for g in extrap},
                "extrapolated": {str(g["psi1"]): [g["g0"], g["g0_se"]] for g in extrap},
                "largest": largest, "largest_extrapolated": [top["g0"], top["g0_se"]],
                "largest_exponent": [top["exponent"], top["exponent_se"]],
                "finest_exceeds_one": above.to_dict(), "refines": refines,
                "needed": f"at least 3 refinements and {stats.MIN_PER_ANGLE} valid lattices "
                          "per angle"})
    return {"name": name, "speeds": {str(k): v for k, v in speeds.items()},
            "lattice": {str(k): v for k, v in lattice.items()},
            "normal": {str(k): v for k, v in normal.items()}, "extrapolation": extrap,
            "largest_fit": top, "test": test}


def analyse(profile, fixed_by_refine, own_by_refine, rows_of, fixed, own) -> dict:
    """The two sets (``fixed_by_refine`` at ``fixed`` = :func:`fixed_speeds`, and
    ``own_by_refine`` at ``own`` = :func:`own_roots`' found roots, with K = 1's fixed run as
    its own) as ``{"fixed": set, "own": set, "roots": {K: v or None}}``; each set's ``test``
    is a :class:`validation.stats.Test`."""
    spacing = {k: preset(profile.preset, refine=k).units.spacing_disk for k in fixed}
    out = {"fixed": _set("fixed", fixed, fixed_by_refine, rows_of, spacing), "roots": own}
    out["roots_interval"] = {k: root_interval(out["fixed"]["normal"][str(k)])
                             for k in own if own[k] is not None}
    found = {k: v for k, v in own.items() if v is not None}
    if 1 in fixed_by_refine:
        merged = {1: fixed_by_refine[1], **{k: own_by_refine[k] for k in found}}
        out["own"] = _set("own", {1: fixed[1], **found}, merged, rows_of, spacing)
    return out


def own_tasks(profile, roots) -> dict:
    """The refinement's tasks at each K's own root (:func:`own_roots`; None: none)."""
    speeds = {k: v for k, v in roots.items() if v is not None and math.isfinite(v)}
    return refinement.tasks(profile, speeds) if speeds else {}


# ---------------------------------------------------------------------------------------------
# the report's part of section 9


def text(c) -> str:
    """The slow root's refinement in words and a table (``c``: the section's
    :class:`.continuum.ContinuumResult`); "" where it did not run."""
    s = c.slow_root
    if not s:
        return ""
    fixed, own, roots = s["fixed"], s.get("own"), s["roots"]
    t = fixed["test"]
    v = fixed["speeds"][str(min(c.refines))]
    span = s.get("roots_interval", {})
    def ends(k):
        lo, hi = span.get(k, (None, None))
        return (f", e(0) ± se crossing from {H.num(lo, 3) if lo else 'below the slowest control'}"
                f" to {H.num(hi, 3) if hi else 'above the fixed speed'}")

    root = "; ".join(f"K = {k}: " + (f"{H.num(x, 3)}{ends(k)}" if x else
                                     "none among its controls' speeds")
                     for k, x in roots.items())
    out = (f"<p><b>The continuum limit where e &gt; 1 lives.</b> The same refinement at the "
           f"slow root, v0/c_wall = {H.num(v, 4)} (K = 1's other speed where e(0) = 0.95, a "
           "calibration: docs/conventions.md), and at each K's own slow root, where its own "
           f"normal controls cross e(0) = 0.95 ({root}). " + _largest_words(fixed, "there")
           + " " + _verdict_words(t, "at K = 1's root")
           + (" " + _largest_words(own, "at each K's own root") + " "
              + _verdict_words(own["test"], "at its own root", again=not t.testable)
              if own else "") + "</p>")
    return out + H.table(_rows(s), _COLUMNS, caption="e(Ψ1) at the slow root: each K at K = "
                         "1's root (fixed) and at its own")


def _largest_words(st, where):
    d = st["test"].detail
    top = "; ".join(f"K = {k}: {H.unc(q['cor'], q['cor_se'])} at Ψ1 = {q['psi1']:g} "
                    f"(n = {q['n']})" for k, q in d["largest"].items())
    g0, se = d["largest_extrapolated"]
    p, pse = d["largest_exponent"]
    fit = (f"; the largest e − 1 against ℓ/R: a line reaches {H.unc(g0, se)} at ℓ = 0"
           if g0 is not None else "")
    if p is not None:
        fit += f", a power law through 0 has exponent {H.unc(p, pse)}"
    return f"The largest mean e {where}: {top}{fit}."


def _verdict_words(t, where, again=False):
    d = t.detail
    above = d["finest_exceeds_one"]
    head = f"At the finest K, {where},"
    at_finest = (f"{head} e &gt; 1 at Ψ1 = "
                 f"{', '.join(f'{p:g}' for p in above['detail']['angles_above_1'])} (Holm 5 %)"
                 if above["testable"] and above["detail"].get("angles_above_1") else
                 f"{head} no angle has e &gt; 1 at 5 % after Holm's correction"
                 if above["testable"] else f"{head} e &gt; 1 is untestable")
    if not t.testable:
        return at_finest + ("." if again else
                            f". Whether it survives the limit is untestable here: "
                            f"{d['needed']}.")
    return (at_finest + ". " + (f"e &gt; 1 survives the limit at Ψ1 = "
                                f"{', '.join(f'{p:g}' for p in d['survives_at'])}"
                                if d["survives_at"] else
                                "At no angle does e &gt; 1 survive the limit (e − 1 falls "
                                "toward 0 or below it, or no model fits)") + ".")


def _rows(s):
    out = []
    for name in ("fixed", "own"):
        st = s.get(name)
        if not st:
            continue
        for k, rows in st["lattice"].items():
            if name == "own" and k == "1":
                continue                     # K = 1's own root is the fixed speed
            for r in rows:
                out.append({"set": name, "k": k, "v": st["speeds"][k], "psi1": r["psi1"],
                            "n": r["n"], "e": r["cor"], "e_se": r["cor_se"], "gain": r["gain"],
                            "gain_se": r["gain_se"], "mu": r["mu"], "mu_se": r["mu_se"]})
    return out


_COLUMNS = [
    H.col("speed", "set", "fixed: K = 1's slow root at every K; own: each K's own (K = 1's "
          "is the fixed one)"),
    H.col("K", "k", "refinement"),
    H.col("v0/c_wall", "v", "the impact speed", 4),
    H.col("Ψ1", "psi1", "tan γ"),
    H.col("n", "n", "valid lattices"),
    H.col_unc("e", "e", "e_se", "mean COR ± se"),
    H.col_unc("gain", "gain", "gain_se", "e − e(0) at v0 cos γ, paired by lattice, ± se"),
    H.col_unc("μ", "mu", "mu_se", "|J_t|/|J_n|, mean ± se"),
]


def figure(c, path):
    """e(Psi1) at the slow root per K (fixed speed solid, own root dashed with open markers),
    and the largest mean e against l/R."""
    s = c.slow_root
    if not s:
        return
    plt = style()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    colour = {k: f"C{i}" for i, k in enumerate(sorted(s["fixed"]["lattice"], key=int))}
    for name, ls, shade in (("fixed", "o-", "k"), ("own", "s--", "0.55")):
        st = s.get(name)
        if not st:
            continue
        for k, rows in st["lattice"].items():
            if name == "own" and k == "1":
                continue
            ax.errorbar([r["psi1"] for r in rows], [r["cor"] for r in rows],
                        yerr=[r["cor_se"] or 0.0 for r in rows], fmt=ls, ms=4, capsize=2,
                        color=colour[k], mfc="none" if name == "own" else colour[k],
                        label=f"K = {k}, {name} (v0/c_wall = {st['speeds'][k]:.4f})")
        top = st["test"].detail["largest"]
        ks = sorted(top, key=int)
        bx.errorbar([c.spacing[int(k)] for k in ks], [top[k]["cor"] for k in ks],
                    yerr=[top[k]["cor_se"] or 0.0 for k in ks], fmt=ls, ms=7 if name == "fixed"
                    else 5, capsize=2, color=shade, mfc="none" if name == "own" else shade,
                    label=f"{name}: the largest mean e, ± se (K = 1: the same)")
    for axis in (ax, bx):
        axis.axhline(1.0, color="gray", ls=":", label="e = 1")
    ax.set_title("e(Ψ1) at the slow root", fontsize=9)
    bx.set_title("the largest mean e against the spacing", fontsize=9)
    ax.set_xlabel("Ψ1 = tan γ")
    ax.set_ylabel("e")
    ax.legend(fontsize=7)
    bx.set_xlabel("ℓ/R")
    bx.set_ylabel("largest mean e over Ψ1")
    bx.set_xlim(left=0.0)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
