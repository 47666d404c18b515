"""The anatomy of the lattice's gain: which part of the surface's tilt carries it, and what
pays for an e > 1.

The lattice's oblique gain falls about as l/R as it is refined, which points to the surface's
particle-scale corrugation, not its smooth elastic tilt.  Each impact's least-squares tilt
under the disk at the peak force is split in two (:func:`latticeimpact.runs.simulate.
surface_tilt_parts`): a smooth part, the tilt of a low-order fit of the surface's
displacement around the contact (the part a continuum also has), and the corrugation, the
rest.  Per refinement K and speed, over the impacts at Psi1 > 0 paired with their lattice's
normal control at v0 cos gamma:

- the paired gain regressed on both parts at once (least squares with an intercept, the
  classical se), and each part's standardised coefficient ``beta = b sd(part) / sd(gain)``;
- each part's rms and mean, and how fast the rms falls with l/R (a power law, as the gaps);
- the kinetic-energy budget: the changes of the disk's normal and tangential energy, its spin
  and what the wall keeps, over KE(0), for all the impacts and for those with e > 1.

The claim "the lattice's gain is carried by its corrugation" holds at a (speed, K) where the
corrugation's beta exceeds the smooth part's by 2 se (z > 2, the se from the coefficients'
covariance), and fails at one where the smooth part's exceeds it by 2 se.  It is reproduced
where it holds at every (speed, K), not reproduced where it fails at one, and untestable
otherwise (some (speed, K) too close to tell, or below :data:`MIN_PAIRS` pairs).
"""

from __future__ import annotations

import math

import numpy as np
from scipy import stats as sps

from latticeimpact.runs.sweep import outcome

from .. import html as H
from .. import stats
from . import refinement

MIN_PAIRS = 20
"""Fewer pairs than this at a K: its regression is not used in the verdict (three
coefficients, and the se of a difference of two of them)."""
Z_DECIDES = 2.0
"""|z| of beta_corrugation - beta_smooth beyond which a (speed, K) decides which part carries
the gain."""
PARTS = ("smooth", "corrugation")


def _pairs(oblique, control, rows):
    """``(psi1, gain, smooth, corrugation, budget, e)`` of each valid impact at Psi1 > 0
    whose lattice's normal control is valid too."""
    by, control_of = refinement.paired(oblique, control, rows)
    out = []
    for t in oblique:
        r = by[t.key]
        if t.angle_deg <= 0.0 or outcome(r) != "valid":
            continue
        c = control_of(t)
        s, q = r.get("tan_alpha_smooth"), r.get("tan_alpha_corrugation")
        if c is None or outcome(c) != "valid" or s is None or q is None:
            continue
        out.append((math.tan(math.radians(t.angle_deg)), r["cor"] - c["cor"], s, q,
                    _budget(r, t.angle_deg), r["cor"]))
    return out


def _budget(r, angle_deg):
    """The impact's kinetic-energy changes over KE(0): normal, tangential, spin, and what
    the wall (and the disk's interior) keeps; None where the row has no split budget."""
    b = {k: r.get(f"budget_e_{k}") for k in ("normal", "tangential", "rot", "wall",
                                              "disk_internal", "contact")}
    if None in b.values():
        return None
    c2 = math.cos(math.radians(angle_deg)) ** 2
    return {"normal": b["normal"] - c2, "tangential": b["tangential"] - (1.0 - c2),
            "spin": b["rot"], "wall": b["wall"] + b["disk_internal"] + b["contact"]}


def regression(pairs) -> dict:
    """The gain on both tilt parts: coefficients, se, standardised betas and the test of
    beta_corrugation - beta_smooth (None below :data:`MIN_PAIRS` pairs)."""
    n = len(pairs)
    out = {"n": n, "b": None, "b_se": None, "beta": None, "difference": None,
           "difference_se": None, "z": None, "p": None, "r2": None}
    if n < MIN_PAIRS:
        return out
    g = np.array([p[1] for p in pairs])
    x = np.array([[1.0, p[2], p[3]] for p in pairs])
    beta, res, rank, _ = np.linalg.lstsq(x, g, rcond=None)
    if rank < 3:
        return out
    resid = g - x @ beta
    s2 = float(resid @ resid) / (n - 3)
    cov = s2 * np.linalg.inv(x.T @ x)
    sd = x[:, 1:].std(axis=0, ddof=1)
    sg = g.std(ddof=1)
    scale = sd / sg
    std = beta[1:] * scale
    d = float(std[1] - std[0])
    w = np.array([-scale[0], scale[1]])
    d_se = float(math.sqrt(w @ cov[1:, 1:] @ w))
    z = d / d_se if d_se > 0 else math.inf
    out.update(b=dict(zip(PARTS, map(float, beta[1:]))),
               b_se=dict(zip(PARTS, map(float, np.sqrt(np.diag(cov)[1:])))),
               beta=dict(zip(PARTS, map(float, std))), difference=d, difference_se=d_se,
               z=float(z), p=float(sps.norm.sf(z)),
               r2=float(1.0 - (resid @ resid) / ((g - g.mean()) @ (g - g.mean()))))
    return out


def _parts(pairs):
    out = {}
    for j, name in enumerate(PARTS):
        v = np.array([p[2 + j] for p in pairs])
        m, sd, se, n = stats.mean_se(v)
        rms = float(np.sqrt((v * v).mean())) if n else None
        out[name] = {"mean": m, "mean_se": se, "rms": rms,
                     "rms_se": rms / math.sqrt(2 * n) if n else None, "n": n}
    return out


def _budgets(pairs, gains_above):
    """Mean energy changes over the impacts (all, and those with e > 1)."""
    out = {}
    for label, chosen in (("all", pairs), ("e_above_1", gains_above)):
        bs = [p[4] for p in chosen if p[4] is not None]
        out[label] = {"n": len(bs), **{k: (float(np.mean([b[k] for b in bs])) if bs else None)
                                       for k in ("normal", "tangential", "spin", "wall")}}
    return out


def analyse(spacing, sets) -> dict:
    """``sets``: ``{name: (by_refine, rows_of)}`` (the calibrated refinement, and the
    slow root's); per set and K the regression, the parts and the budgets, the parts' rms
    exponents in l/R, and the claim's test."""
    out = {}
    verdicts = []
    n_total = 0
    for name, (by_refine, rows_of) in sets.items():
        per_k = {}
        for k, (oblique, control) in by_refine.items():
            rows = rows_of(oblique + control)
            pairs = _pairs(oblique, control, rows)
            above = [p for p in pairs if p[5] > 1.0]
            reg = regression(pairs)
            per_k[str(k)] = {"regression": reg, "parts": _parts(pairs),
                             "budget": _budgets(pairs, above)}
            n_total += reg["n"]
            if reg["z"] is not None:
                verdicts.append((name, k, "corrugation" if reg["z"] > Z_DECIDES else
                                 "smooth" if reg["z"] < -Z_DECIDES else None))
            else:
                verdicts.append((name, k, None))
        exps = {}
        for part in PARTS:
            pts = {int(k): (q["parts"][part]["rms"], q["parts"][part]["rms_se"])
                   for k, q in per_k.items() if q["parts"][part]["rms"]}
            x = stats.extrapolate_gap({k: spacing[k] for k in pts}, pts)
            exps[part] = [x["exponent"], x["exponent_se"]]
        out[name] = {"by_k": per_k, "rms_exponent": exps}
    carried = [[s, k] for s, k, v in verdicts if v == "corrugation"]
    smooth = [[s, k] for s, k, v in verdicts if v == "smooth"]
    undecided = [[s, k] for s, k, v in verdicts if v is None]
    test = stats.Test(
        "per K and speed, the paired gain regressed on the smooth and the corrugation tilt "
        "(least squares with an intercept); z of beta_corrugation - beta_smooth "
        "(standardised coefficients): > 2 the corrugation carries the gain, < -2 the smooth "
        "part does",
        "(speed, K) where the corrugation carries the gain", float(len(carried)), n_total,
        testable=bool(verdicts) and (bool(smooth) or not undecided),
        detail={"carried_at": carried, "smooth_at": smooth, "undecided": undecided,
                "of": [[s, k] for s, k, _ in verdicts],
                "by": {f"{s} K = {k}": {key: q["by_k"][str(k)]["regression"][key]
                                        for key in ("n", "difference", "difference_se", "z",
                                                    "r2")}
                       for s, q in out.items() for k in map(int, q["by_k"])},
                "needed": f"at least {MIN_PAIRS} valid pairs (impact and control) at every K "
                          f"of each speed, and |z| > {Z_DECIDES:g} at each (or a smooth part "
                          "that carries the gain at one)"})
    return {"sets": out, "test": test}



# ---------------------------------------------------------------------------------------------
# the report's part of section 9

_NAMES = {"calibrated": "the calibrated speed",
          "slow": "the slow root (K = 1's, v0/c_wall = 0.0056, at every K)"}
_SHORT = {"calibrated": "calibrated", "slow": "slow root"}


def text(c) -> str:
    """The anatomy in words and a table (``c``: the section's
    :class:`.continuum.ContinuumResult`); "" where it did not run."""
    a = c.anatomy
    if not a:
        return ""
    t = a["test"]
    parts = []
    for name, st in a["sets"].items():
        e = st["rms_exponent"]
        parts.append(f"At {_NAMES.get(name, name)} the rms smooth tilt falls as (ℓ/R)<sup>p</sup>"
                     f" with p = {H.unc(*e['smooth'])}, the corrugation's with p = "
                     f"{H.unc(*e['corrugation'])}" if None not in e["smooth"] + e["corrugation"]
                     else f"At {_NAMES.get(name, name)} the parts' rates need two refinements")
    d = t.detail
    where = lambda cells: ", ".join(f"{_SHORT.get(s, s)} K = {k}" for s, k in cells) or "none"  # noqa: E731
    verdict = (f"The corrugation carries the gain (its β exceeds the smooth part's by 2 se) at "
               f"{where(d['carried_at'])}; the smooth part at {where(d['smooth_at'])}; neither "
               f"by 2 se at {where(d['undecided'])}" + (
                   "." if t.testable else
                   f": which part carries the gain is untestable here ({d['needed']})."))
    budget = _budget_words(a)
    return ("<p><b>The anatomy of the lattice's gain.</b> Each impact's least-squares tilt "
            "under the disk at the peak force, split into a smooth part (the tilt of a "
            "degree-4 fit of the surface's displacement within three contact half-widths: "
            "the part a continuum also has) and the corrugation (the rest, at the particle "
            "scale; docs/conventions.md), and the paired gain regressed on both (least "
            "squares with an intercept; β = b sd(part)/sd(gain)). " + ". ".join(parts) + ". "
            + verdict + " " + budget + "</p>"
            + H.table(_rows(a), _COLUMNS, caption="the gain against the tilt's two parts, "
                      "and the energy budget (means over all the pairs), per speed and K; "
                      "slow root: K = 1's at every K"))


def _budget_words(a):
    rows = [(name, k, q["budget"]["e_above_1"]) for name, st in a["sets"].items()
            for k, q in st["by_k"].items() if q["budget"]["e_above_1"]["n"]]
    if not rows:
        return "No impact of the oblique ones has e &gt; 1."
    cells = "; ".join(f"{_NAMES.get(n, n)}, K = {k} ({b['n']} impacts): normal "
                      f"{b['normal']:+.4f}, tangential {b['tangential']:+.4f}, spin "
                      f"{b['spin']:+.4f}, wall {b['wall']:+.4f}" for n, k, b in rows)
    return ("What pays for e &gt; 1, the mean changes of the disk's kinetic energy and what the "
            f"wall keeps, over KE(0), over the impacts with e &gt; 1: {cells}.")


def _rows(a):
    out = []
    for name, st in a["sets"].items():
        for k, q in st["by_k"].items():
            reg, p, b = q["regression"], q["parts"], q["budget"]["all"]
            beta = reg["beta"] or {}
            out.append({"set": _SHORT.get(name, name), "k": k, "n": reg["n"],
                        "s_mean": p["smooth"]["mean"], "s_mean_se": p["smooth"]["mean_se"],
                        "c_mean": p["corrugation"]["mean"],
                        "c_mean_se": p["corrugation"]["mean_se"],
                        "s_rms": p["smooth"]["rms"], "c_rms": p["corrugation"]["rms"],
                        "beta_s": beta.get("smooth"), "beta_c": beta.get("corrugation"),
                        "d": reg["difference"], "d_se": reg["difference_se"],
                        "r2": reg["r2"], "normal": b["normal"], "tangential": b["tangential"],
                        "spin": b["spin"], "wall": b["wall"]})
    return out


_COLUMNS = [
    H.col("speed", "set", "the refinement's speed"),
    H.col("K", "k", "refinement"),
    H.col("pairs", "n", "valid impacts at Ψ1 > 0 with a valid normal control"),
    H.col_unc("smooth tilt", "s_mean", "s_mean_se", "the smooth part's mean ± se"),
    H.col_unc("corrugation", "c_mean", "c_mean_se", "the corrugation's mean ± se"),
    H.col("rms smooth", "s_rms", "the smooth part's rms", 2),
    H.col("rms corr.", "c_rms", "the corrugation's rms", 2),
    H.col("β smooth", "beta_s", "the smooth part's standardised coefficient", 2),
    H.col("β corr.", "beta_c", "the corrugation's standardised coefficient", 2),
    H.col_unc("β_c − β_s", "d", "d_se", "the difference ± se: > 2 se, the corrugation "
              "carries the gain"),
    H.col("R²", "r2", "the share of the gain's variance the two parts explain", 2),
    H.col("Δ normal", "normal", "mean change of the disk's normal kinetic energy, over "
          "KE(0)", 2),
    H.col("Δ tangential", "tangential", "the same, tangential", 2),
    H.col("spin", "spin", "the disk's spin energy after, over KE(0)", 2),
    H.col("wall", "wall", "what the wall (and the disk's interior) keeps, over KE(0)", 2),
]
