"""The lattice refined at fixed R: the tasks of a refinement (each lattice the same at every
angle, with its normal control at v0 cos gamma), their rows per angle, e(0) against the
speed, and the fits of a quantity against l/R that judge a limit.  Section 9's cases
(:mod:`.continuum`, :mod:`.slow_root`, :mod:`.anatomy`) share them.
"""

from __future__ import annotations

import math

from latticeimpact.model.scene import REGIMES, speed_for
from latticeimpact.runs.sweep import Task, outcome, sample_seed

from .. import stats
from ..profiles import angles_for_psi
from .common import psi_of


SPEED_REGIME = "calibrated"
"""The case runs at the preset's calibrated speed (a calibration on e(0) = 0.95 at K = 1)."""


def _changes(refine):
    """The lattice side's scene changes: the rigid disk (the FEM's disk is rigid, so both
    sides model the same disk), and the refinement."""
    return tuple(sorted((("disk_model", "rigid"),) + ((("refine", refine),) if refine > 1
                                                       else ())))


def tasks(profile, speeds=None) -> dict:
    """``{K: (oblique, control)}``: at each refinement, each sample's lattice (the same at
    every angle, so that gains are paired) at each Psi1 of the profile, and its normal
    control at ``v0 cos(gamma)``; rigid disk.  ``speeds``: ``{K: v0/c_wall}`` (default: the
    calibrated speed at each of the profile's K)."""
    if speeds is None:
        v0 = REGIMES[profile.preset][SPEED_REGIME].v0_over_c_wall
        speeds = {k: v0 for k in profile.continuum.refines}
    out = {}
    for k, x in speeds.items():
        v = speed_for(profile.preset, v0_over_c_wall=x, refine=k)
        seeds = [sample_seed(profile.sweep_seed, 0.0, s)
                 for s in range(profile.continuum.samples)]
        oblique = [Task(preset=profile.preset, seed=seed, angle_deg=a, speed=v, sample=s,
                        changes=_changes(k))
                   for a in angles_for_psi(profile.continuum.psis)
                   for s, seed in enumerate(seeds)]
        control = [Task(preset=profile.preset, seed=t.seed, angle_deg=0.0,
                        speed=v * math.cos(math.radians(t.angle_deg)), sample=t.sample,
                        changes=t.changes)
                   for t in oblique if t.angle_deg > 0.0]
        out[k] = (oblique, control)
    return out


def all_tasks(by_refine) -> list:
    return [t for oblique, control in by_refine.values() for t in oblique + control]


def paired(oblique, control, rows):
    """``(by, control_of)``: each task's row by key, and ``control_of(task)``, the row of the
    normal control of an oblique task's lattice at v0 cos gamma (None where there is none)."""
    by = {t.key: r for t, r in zip(oblique + control, rows)}
    ctrl = {(t.seed, round(t.speed, 15)): by[t.key] for t in control}

    def control_of(t):
        return ctrl.get((t.seed, round(t.speed * math.cos(math.radians(t.angle_deg)), 15)))

    return by, control_of


def lattice_rows(oblique, control, rows):
    """Per Psi1: e, mu and J_t/J_n over the valid impacts, the normal control at v0 cos
    gamma, and the gain paired by lattice."""
    by, control_of = paired(oblique, control, rows)
    out = []
    for a in sorted({t.angle_deg for t in oblique}):
        ts = [t for t in oblique if t.angle_deg == a]
        ok = [(t, by[t.key]) for t in ts if outcome(by[t.key]) == "valid"]
        e = [r["cor"] for _, r in ok]
        tilt = [r["J_t"] / r["J_n"] for _, r in ok if r["J_n"]]
        pairs = []
        for t, r in ok:
            c = control_of(t)
            if a > 0.0 and c is not None and outcome(c) == "valid":
                pairs.append((r["cor"], c["cor"]))
        cm, _, cse, _ = stats.mean_se([b for _, b in pairs])
        gm, _, gse, gn = stats.paired_difference(pairs)
        m, sd, se, n = stats.mean_se(e)
        mu, _, mu_se, _ = stats.mean_se([r["mu"] for _, r in ok])
        tm, tsd, _, _ = stats.mean_se(tilt)
        out.append({"psi1": round(psi_of(a), 6), "n": n, "total": len(ts), "cor": m,
                    "cor_sd": sd, "cor_se": se, "cor_values": e, "mu": mu, "mu_se": mu_se,
                    "tilt_mean": tm, "tilt_sd": tsd, "control": cm if a > 0 else m,
                    "control_se": cse if a > 0 else se, "gain": gm if a > 0 else 0.0,
                    "gain_se": gse, "gain_n": gn})
    return out


def normal_curve(oblique, control, rows, v0):
    """e(0) against v0/c_wall: the controls at each v0 cos(gamma), and Psi1 = 0 at v0."""
    by = {t.key: r for t, r in zip(oblique + control, rows)}
    points = {}
    for t in [t for t in oblique if t.angle_deg == 0.0] + control:
        x = v0 * (t.speed / max(u.speed for u in oblique))
        points.setdefault(round(x, 12), []).append(by[t.key])
    out = []
    for x, rs in sorted(points.items()):
        m, _, se, n = stats.mean_se([r["cor"] for r in rs if outcome(r) == "valid"])
        out.append({"v0_over_c_wall": x, "cor": m, "cor_se": se, "n": n})
    return out


def crossing(points, target=0.95, branch="fast"):
    """The v0/c_wall where a curve of e(0) crosses ``target`` on ``branch`` (``fast``: where
    e(0) falls as the speed grows, the calibration's root; ``slow``: where it rises, the
    slow root), linear in log v between the bracketing points nearest the fastest speed, or
    None where the curve does not cross there."""
    pts = [(p["v0_over_c_wall"], p["cor"]) for p in points if p["cor"] is not None]
    for (x1, e1), (x2, e2) in reversed(list(zip(pts, pts[1:]))):
        falls = e2 < e1
        if (e1 - target) * (e2 - target) <= 0 and e1 != e2 and falls == (branch == "fast"):
            w = (target - e1) / (e2 - e1)
            return float(math.exp(math.log(x1) + w * (math.log(x2) - math.log(x1))))
    return None

