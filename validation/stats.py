"""The statistics behind the report's verdicts, as plain functions of per-impact samples.

Each test returns a :class:`Test`: its name, the statistic, a p-value or an interval, and the
sample size, so that ``report.json`` carries every number a verdict rests on.  A test whose
data are below its minimum sample size says so (``testable = False``) instead of guessing.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy import stats as sps

MIN_PER_ANGLE = 5
"""Fewer valid lattices than this at an angle: its mean and se are not used in a verdict."""
CHI2_MAX = 2.0
"""A model (Eq. (1)) follows data when the mean of its squared residuals in se is at most
this."""
BOOTSTRAP = 2000
ALPHA = 0.05


@dataclass(frozen=True)
class Test:
    """One statistical test: what was computed, on how many samples, and its outcome."""

    name: str
    statistic: str
    value: float | None
    n: int
    p_value: float | None = None
    interval: tuple | None = None
    testable: bool = True
    detail: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        d = asdict(self)
        d["interval"] = list(self.interval) if self.interval is not None else None
        return d


def mean_se(values):
    """Mean, sample sd and standard error of ``values`` (None where undefined)."""
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if len(v) == 0:
        return None, None, None, 0
    if len(v) == 1:
        return float(v[0]), None, None, 1
    sd = float(v.std(ddof=1))
    return float(v.mean()), sd, sd / math.sqrt(len(v)), len(v)


def samples_for_se(values, tried, target, cap):
    """How many lattices to try at one angle for a standard error of at most ``target``.

    ``values`` are the valid samples among the ``tried`` so far.  From their sd, the count
    is (sd / target)^2 valid samples, scaled by the share that came out valid, grown by at
    least half of ``tried`` per round (a small pilot underestimates sd as often as not), and
    never above ``cap``.  Returns ``tried`` once the target is met or the cap reached: the
    sequential design stops on its own se, as a batch-means estimate does.
    """
    _, sd, se, n = mean_se(values)
    if tried >= cap or (se is not None and se <= target):
        return tried
    if sd is None or n == 0:        # nothing to estimate sd from yet: double
        return min(cap, 2 * max(tried, 1))
    wanted = math.ceil((sd / target) ** 2 * tried / n)
    return min(cap, max(wanted, tried + math.ceil(tried / 2)))


def samples_needed(values, target):
    """Valid lattices for a standard error of ``target`` at the sd of ``values`` (None
    below two samples)."""
    sd = mean_se(values)[1]
    return None if sd is None else math.ceil((sd / target) ** 2)


def against(mean, se, n, target, what="the mean") -> Test:
    """Is ``mean`` (with standard error ``se``, over ``n`` samples) the paper's ``target``?
    Two-sided t test (H0: the population mean is ``target``); ``detail["t"]`` is the
    difference in standard errors.  Below :data:`MIN_PER_ANGLE` samples (or without an se)
    it is untestable."""
    name = f"two-sided t test of {what} against {target:g}"
    if mean is None or n < MIN_PER_ANGLE or not se:
        return Test(name, what, mean, n, testable=False,
                    detail={"needed": f">= {MIN_PER_ANGLE} valid impacts, got {n}"})
    t = (mean - target) / se
    return Test(name, what, float(mean), int(n), p_value=float(2.0 * sps.t.sf(abs(t), n - 1)),
                detail={"se": float(se), "t": float(t), "target": target})


def trend(groups, upto=5.0) -> Test:
    """Does e grow with Psi1 up to ``upto``?  Least-squares slope of e on Psi1 over the
    individual impacts of the angles with at least ``MIN_PER_ANGLE`` lattices, one-sided t
    test of slope > 0.  ``groups``: ``{psi1: [e of each lattice]}``."""
    pairs = [(p, e) for p, v in groups.items() if p <= upto + 1e-9 and len(v) >= MIN_PER_ANGLE
             for e in v]
    n = len(pairs)
    if len({p for p, _ in pairs}) < 3:
        return Test("linear trend of e in Psi1", "slope de/dPsi1", None, n, testable=False,
                    detail={"needed": f">= 3 angles up to Psi1 = {upto:g} with >= "
                                      f"{MIN_PER_ANGLE} lattices"})
    psi, e = np.array(pairs, dtype=float).T
    fit = sps.linregress(psi, e)
    t = fit.slope / fit.stderr if fit.stderr > 0 else math.inf
    p = float(sps.t.sf(t, n - 2))
    return Test("linear trend of e in Psi1", "slope de/dPsi1", float(fit.slope), n, p_value=p,
                detail={"se": float(fit.stderr), "t": float(t), "psi1_max": float(psi.max()),
                        "psi1_cap": upto})


def exceeds_one(groups) -> Test:
    """Is e > 1 at some angle?  One-sided t test per angle (H0: mean <= 1), Holm-corrected
    at 5 % over the testable angles.  ``groups``: ``{psi1: [e of each lattice]}``."""
    rows = []
    for p, values in sorted(groups.items()):
        m, sd, se, n = mean_se(values)
        if n < MIN_PER_ANGLE or not se:
            continue
        t = (m - 1.0) / se
        rows.append({"psi1": p, "mean": m, "se": se, "n": n, "t": t,
                     "p": float(sps.t.sf(t, n - 1))})
    if not rows:
        return Test("one-sided t test of e > 1 per angle, Holm 5 %", "largest mean e", None, 0,
                    testable=False, detail={"needed": f">= {MIN_PER_ANGLE} lattices per angle"})
    reject = holm([r["p"] for r in rows], ALPHA)
    for r, rej in zip(rows, reject):
        r["rejects_e_le_1"] = bool(rej)
    best = max(rows, key=lambda r: r["mean"])
    return Test("one-sided t test of e > 1 per angle, Holm 5 %", "largest mean e",
                best["mean"], sum(r["n"] for r in rows), p_value=min(r["p"] for r in rows),
                detail={"at_psi1": best["psi1"], "se": best["se"],
                        "angles_above_1": [r["psi1"] for r in rows if r["rejects_e_le_1"]],
                        "per_angle": rows})


def holm(pvalues, alpha=ALPHA):
    """Holm's step-down procedure: which hypotheses are rejected at family-wise ``alpha``."""
    order = np.argsort(pvalues)
    m = len(pvalues)
    reject = np.zeros(m, dtype=bool)
    for k, i in enumerate(order):
        if pvalues[i] > alpha / (m - k):
            break
        reject[i] = True
    return reject


def peak(groups, target=5.0, level=0.90, seed=0) -> Test:
    """Where is the maximum of the per-angle mean e?  Bootstrap over the lattices of each
    angle; the ``level`` interval of the arg-max Psi1, whether the measured peak is interior
    (not the last angle), whether the interval excludes the last angle (an interior peak beyond
    the noise) and whether ``target`` lies inside the interval."""
    keys = sorted(p for p, v in groups.items() if len(v) >= MIN_PER_ANGLE)
    if len(keys) < 3:
        return Test("bootstrap of the arg-max of the mean e(Psi1)", "Psi1 of the maximum", None,
                    0, testable=False, detail={"needed": f">= 3 angles with >= {MIN_PER_ANGLE} "
                                                         "lattices"})
    data = [np.asarray(groups[k], float) for k in keys]
    means = np.array([d.mean() for d in data])
    rng = np.random.default_rng(seed)
    boot = np.empty((BOOTSTRAP, len(keys)))
    for j, d in enumerate(data):
        boot[:, j] = rng.choice(d, size=(BOOTSTRAP, len(d)), replace=True).mean(axis=1)
    arg = np.asarray(keys)[np.argmax(boot, axis=1)]
    lo, hi = np.quantile(arg, [(1 - level) / 2, (1 + level) / 2])
    best = keys[int(np.argmax(means))]
    interior = best not in (keys[0], keys[-1])
    return Test("bootstrap of the arg-max of the mean e(Psi1)", "Psi1 of the maximum",
                float(best), int(sum(len(d) for d in data)), interval=(float(lo), float(hi)),
                detail={"interior": bool(interior), "target_in_interval": bool(lo <= target <= hi),
                        "interval_excludes_last": bool(hi < keys[-1]),
                        "fraction_at_last_angle": float(np.mean(arg == keys[-1])),
                        "level": level, "resamples": BOOTSTRAP})


def paired_difference(pairs):
    """Mean and se of ``a - b`` over ``(a, b)`` pairs with both present."""
    return mean_se([a - b for a, b in pairs if a is not None and b is not None])


def extrapolate_gap(spacing, gaps):
    """Two models of a gap against the spacing ``l`` over R, each fitted by weighted least
    squares over the refinements (weights 1/se^2, se by propagation):

    - linear, ``gap = g0 + a l``: the limit ``g0`` and its se, and ``chi2_linear``;
    - a power law through 0, ``|gap| = b l^p`` (where the gaps share a sign): the exponent
      ``p`` and its se, and ``chi2_power`` (in ``log |gap|``, whose se is ``se / |gap|``).

    Each chi^2 has ``dof = refinements - 2`` (None below 3 refinements)."""
    pts = [(spacing[k], g, se) for k, (g, se) in gaps.items() if g is not None and se]
    out = {"g0": None, "g0_se": None, "exponent": None, "exponent_se": None,
           "chi2_linear": None, "chi2_power": None, "dof": len(pts) - 2}
    if len(pts) < 2:
        return out
    (g0, _), g0_var, chi2 = wls([(1.0, q[0]) for q in pts], [q[1] for q in pts],
                                [q[2] for q in pts])
    out.update(g0=g0, g0_se=math.sqrt(g0_var), chi2_linear=chi2 if len(pts) > 2 else None)
    if len({np.sign(q[1]) for q in pts}) == 1 and all(q[1] != 0.0 for q in pts):
        try:
            (_, slope), _, chi2 = wls([(1.0, math.log(q[0])) for q in pts],
                                      [math.log(abs(q[1])) for q in pts],
                                      [q[2] / abs(q[1]) for q in pts], slope_var=True)
        except np.linalg.LinAlgError:       # gaps so small against their se that the
            return out                      # weights underflow: no power law to fit
        out.update(exponent=slope[0], exponent_se=math.sqrt(slope[1]),
                   chi2_power=chi2 if len(pts) > 2 else None)
    return out


def wls(rows, y, se, slope_var=False):
    """Weighted least squares of ``y`` on the columns ``rows``: the coefficients, the
    variance of the first (or, with ``slope_var``, the second and its value), and chi^2."""
    x, y, w = np.array(rows), np.array(y), 1.0 / np.array(se) ** 2
    cov = np.linalg.inv(x.T @ (x * w[:, None]))
    beta = cov @ x.T @ (w * y)
    chi2 = float((w * (y - x @ beta) ** 2).sum())
    if slope_var:
        return (float(beta[0]), (float(beta[1]), float(cov[1, 1]))), None, chi2
    return (float(beta[0]), float(beta[1])), float(cov[0, 0]), chi2


def converged(g) -> str | None:
    """One angle's verdict from :func:`extrapolate_gap`'s two models (at least 3
    refinements): ``converges`` where the power law through 0 fits (chi^2 within the 95 %
    quantile of its dof) at least as well as the line and its exponent is > 0 by 2 se, or
    where the line fits and its limit is within 2 se of 0; ``elsewhere`` where the line fits
    better and its limit is not 0; None where neither model fits."""
    if g["dof"] is None or g["dof"] < 1 or g["chi2_linear"] is None:
        return None
    bound = float(sps.chi2.ppf(0.95, g["dof"]))
    line = g["chi2_linear"] <= bound
    power = (g["chi2_power"] is not None and g["chi2_power"] <= bound
             and g["exponent"] - 2 * g["exponent_se"] > 0)
    if power and (not line or g["chi2_power"] <= g["chi2_linear"]):
        return "converges"
    if line:
        return "converges" if abs(g["g0"]) <= 2 * g["g0_se"] else "elsewhere"
    return None
