"""The report's continuum case: the lattice refined toward its FEM twin (:mod:`.twin`), and
the twin with friction (:mod:`.twin_friction`).
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import asdict, dataclass

import numpy as np

from latticeimpact.model.scene import REGIMES, preset
from latticeimpact.runs.sweep import map_jobs

from .. import html as H
from .. import stats
from . import anatomy, slow_root, twin_friction
from .common import style
from ..stats import converged, extrapolate_gap
from .refinement import SPEED_REGIME, crossing, lattice_rows, normal_curve
from .twin import c_wall, impacts_over, wall_size_scan


# ---------------------------------------------------------------------------------------------
# the report's case: the lattice refined toward its continuum twin









@dataclass(frozen=True)
class ContinuumResult:
    """The lattice at each refinement against its FEM twin (see :func:`analyse`)."""

    preset: str
    v0_over_c_wall: float
    refines: tuple
    spacing: dict                 # K -> the disk's mean spacing over R
    samples: int
    lattice: dict                 # K -> per-Psi1 rows
    normal: dict                  # K -> e(0) against v0/c_wall
    fem: dict
    gaps: list                    # per Psi1: lattice - FEM at each K, extrapolated
    gains: list                   # per Psi1 > 0: the gain extrapolated, and the FEM's
    tilt_exponent: dict
    calibrated_speed: dict        # K (or "fem") -> v0/c_wall where e(0) = 0.95, or None
    tests: dict
    time_s: dict
    slow_root: dict | None = None     # the refinement at the slow root (:mod:`.slow_root`)
    anatomy: dict | None = None       # the tilt's two parts against the gain (:mod:`.anatomy`)

    def to_dict(self):
        d = asdict(self)
        d["lattice"] = {str(k): v for k, v in self.lattice.items()}
        d["normal"] = {str(k): v for k, v in self.normal.items()}
        d["spacing"] = {str(k): v for k, v in self.spacing.items()}
        d["calibrated_speed"] = {str(k): v for k, v in self.calibrated_speed.items()}
        d["tests"] = {k: t.to_dict() for k, t in self.tests.items()}
        for name in ("slow_root", "anatomy"):
            d[name] = _plain(getattr(self, name))
        return d


def _plain(x):
    """``x`` with every :class:`validation.stats.Test` in it as its dict."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    return x.to_dict() if isinstance(x, stats.Test) else x








def _fem_runs(material, v0, psis, mu_by_psi, h, store=None, workers=1, progress=False):
    """The twin at each Psi1 (the first is 0), frictionless and with Coulomb mu at the
    lattice's measured mu(Psi1), and normal at each v0 cos(gamma): the continuum's own
    control, against which its oblique gain is measured; and the disk check
    (:func:`_disk_models`); every impact over ``workers`` processes at once."""
    speed = v0 * c_wall(material)
    rubbed = [p for p in psis if p > 0 and mu_by_psi.get(p)]
    ends, hd = [psis[0], psis[-1]], min(DISK_CHECK_H_FACTOR * h, 0.1)
    # the elastic disk's impacts first: they take longest, and the pool's tail is shorter so
    shots = ([(speed, p, 0.0, disk, hd) for disk in ("elastic", "rigid") for p in ends]
             + [(speed, p, 0.0, "rigid", h) for p in psis]
             + [(speed / math.hypot(1.0, p), 0.0, 0.0, "rigid", h) for p in psis if p > 0]
             + [(speed, p, mu_by_psi[p], "rigid", h) for p in rubbed])
    done = iter(impacts_over(material, shots, workers, store,
                             "the FEM twin" if progress else None))
    checks = {disk: [next(done) for _ in ends] for disk in ("elastic", "rigid")}
    free = {p: next(done) for p in psis}
    ctrl = {p: next(done) if p > 0 else free[p] for p in psis}
    rub = {p: next(done) for p in rubbed}
    rows = []
    for p, f in free.items():
        r = rub.get(p)
        rows.append({"psi1": p, "cor": f.cor, "mu": f.mu,
                     "tilt": (f.J_t / f.J_n) if f.J_n else None,
                     "contact_duration": f.contact_duration,
                     "friction": mu_by_psi.get(p) if r is not None else None,
                     "cor_friction": r.cor if r is not None else None,
                     "mu_friction": r.mu if r is not None else None,
                     "control": ctrl[p].cor, "gain": f.cor - ctrl[p].cor,
                     "gain_friction": (r.cor - ctrl[p].cor) if r is not None else None,
                     "warnings": sorted(set(f.warnings) | set(r.warnings if r else ())),
                     "dt": f.dt, "h": f.h})
    curve = sorted(({"v0_over_c_wall": v0 / math.hypot(1.0, p), "cor": c.cor}
                    for p, c in ctrl.items()), key=lambda q: q["v0_over_c_wall"])
    disks = _disk_models(ends, hd, checks["rigid"], checks["elastic"])
    return {"material": material.to_dict(), "h": h, "rows": rows, "normal": curve,
            "disk_models": disks,
            "impacts": len(free) + len(ctrl) - 1 + len(rub) + 2 * len(disks)}


DISK_CHECK_H_FACTOR = 2.0
"""The rigid-against-elastic FEM disk check runs at this multiple of the section's h (at most
R/10): the elastic disk's step is 17 times the rigid one's shorter (its own stiffness), and at
twice the default h it costs 15 s instead of 70 s, with e within 2.4e-4 of h = 0.01
(docs/continuum.md)."""


def _disk_models(psis, h, rigid, elastic):
    """The FEM twin's two disks, frictionless, at ``psis``: the rigid disk (the lattice's
    mass and I) and the elastic disk (the disk lattice's own E2D and nu2D), on one mesh of
    size ``h``: what the disk's compliance does in the continuum, where both sides of the
    section use the rigid disk."""
    return [{"psi1": p, "h": h, "rigid": a.cor, "elastic": b.cor,
             "difference": (b.cor - a.cor) if a.cor is not None and b.cor is not None
             else None, "disk_share": b.disk_share, "wall_time_s": b.wall_time_s}
            for p, a, b in zip(psis, rigid, elastic)]


def friction_runs(profile, material, mu_lattice, workers=None, store=None,
                  progress=False) -> list:
    """The twin with Coulomb friction (:mod:`.twin_friction`) for each ``(regime, disk)``
    of the profile's ``continuum.friction`` (a speed of :data:`REGIMES`, a FEM disk): one
    entry each, ``{"regime", "disk", "v0_over_c_wall", "rows", "note"}``.  The level
    ``"lattice"`` is the finest lattice's |J_t/J_n| at the calibrated speed, where the
    lattice runs; at another speed it is left out.  Every entry's rows share one pool of
    ``workers`` processes."""
    out, jobs = [], []
    regimes = REGIMES.get(profile.preset, {})
    for name, disk in profile.continuum.friction:
        regime = regimes.get(name)
        entry = {"regime": name, "disk": disk, "rows": [], "note": None,
                 "v0_over_c_wall": regime.v0_over_c_wall if regime else None}
        out.append(entry)
        if regime is None:
            entry["note"] = f"preset {profile.preset} has no {name!r} speed"
            continue
        psis = (profile.continuum.psis if disk == "rigid"
                else profile.continuum.friction_elastic_psis)
        levels = twin_friction.FRICTION_LEVELS
        if name != SPEED_REGIME:
            levels = tuple(v for v in levels if v != "lattice")
            entry["note"] = "the lattice's own mu is measured at the calibrated speed only"
        speed = regime.v0_over_c_wall * c_wall(material)
        h = twin_friction.section_h(profile.continuum.friction_h or profile.continuum.h, disk)
        jobs += [(entry, speed, job) for job in twin_friction.row_jobs(
            material, speed, psis, mu_lattice, disk, h, levels, store)]
    jobs.sort(key=lambda j: j[2][5] != "elastic")    # the longest first (a stable sort)
    rows = map_jobs(twin_friction.row, [j for _, _, j in jobs], workers or os.cpu_count() or 1,
                   "the FEM twin with friction" if progress else None)
    for (entry, speed, _), r in zip(jobs, rows):
        entry["rows"].append({**r, "regime": entry["regime"], "speed_v0": speed})
    return out








def _gaps(spacing, lattice, fem):
    out = []
    for q in fem["rows"]:
        by_k = {k: next(r for r in rows if math.isclose(r["psi1"], q["psi1"]))
                for k, rows in lattice.items()}
        gaps = {k: ((r["cor"] - q["cor"]) if r["cor"] is not None else None, r["cor_se"])
                for k, r in by_k.items()}
        out.append({"psi1": q["psi1"], "gap": {str(k): g for k, (g, _) in gaps.items()},
                    "gap_se": {str(k): s for k, (_, s) in gaps.items()},
                    **extrapolate_gap(spacing, gaps)})
    return out


def _tests(refines, lattice, fem, gaps, gains):
    """The claims' tests: does the lattice converge to its twin, does the oblique gain survive
    at the finest lattice, and is e > 1 there (see :mod:`validation.claims`)."""
    finest = lattice[max(refines)]
    enough = all(r["n"] >= stats.MIN_PER_ANGLE for rows in lattice.values() for r in rows)
    verdicts = [converged(g) for g in gaps]
    converge = stats.Test(
        "per angle, the gap e_lattice - e_FEM against l/R: a power law through 0 or a line "
        "(weighted, chi^2 at 95 %), the better-fitting one judging (see converged)",
        "angles that converge", float(verdicts.count("converges")),
        sum(r["n"] for rows in lattice.values() for r in rows),
        testable=enough and len(refines) >= 3,
        detail={"verdicts": {str(g["psi1"]): v for g, v in zip(gaps, verdicts)},
                "angles": len(gaps), "refines": list(refines),
                "needed": f"at least 3 refinements (the extrapolation's form is tested on "
                          f"the third) and {stats.MIN_PER_ANGLE} valid lattices per angle"})
    survives = [g["psi1"] for g in gains if g["verdict"] == "elsewhere" and g["g0"] > 0]
    fine = {r["psi1"]: r for r in finest}
    gain = stats.Test(
        "per angle, the paired gain in excess of the frictionless twin's against l/R: a power "
        "law through 0 or a line (see converged); it survives where the line fits better "
        "and its limit is > 0 by 2 se",
        "angles where the gain survives", float(len(survives)),
        sum(fine[g["psi1"]]["gain_n"] for g in gains),
        testable=enough and len(refines) >= 3 and bool(gains),
        detail={"gain_at": survives,
                "verdicts": {str(g["psi1"]): g["verdict"] for g in gains},
                "extrapolated": {str(g["psi1"]): [g["g0"], g["g0_se"]] for g in gains},
                "exponent": {str(g["psi1"]): [g["exponent"], g["exponent_se"]] for g in gains},
                "finest": {str(p): [r["gain"], r["gain_se"]] for p, r in fine.items()
                           if p > 0},
                "fem_gain": {str(g["psi1"]): g["fem_gain"] for g in gains},
                "needed": f"at least 3 refinements and {stats.MIN_PER_ANGLE} valid pairs "
                          "per angle"})
    above = stats.exceeds_one({r["psi1"]: r["cor_values"] for r in finest})
    return {"converges": converge, "gain_survives": gain, "exceeds_one": above}


def analyse(profile, by_refine, rows_of, material, workers=None, slow=None,
            anatomy=None, store=None, progress=False) -> ContinuumResult:
    """The lattice at each refinement (``by_refine`` from :func:`tasks`, ``rows_of`` maps
    tasks to their rows) against the FEM twin of ``material`` (:func:`.twin.twin_material`), and
    the twin with friction (:func:`friction_runs`, over ``workers`` processes); ``slow`` and
    ``anatomy``: :func:`.slow_root.analyse`'s and :func:`.anatomy.analyse`'s results, whose
    tests join the result's (``slow_root_survives``, ``corrugation_carries``); ``store``: a
    folder that keeps the FEM impacts for a rerun (:func:`.twin.twin_impacts`); with
    ``progress``, a bar per pool of FEM impacts."""
    v0 = REGIMES[profile.preset][SPEED_REGIME].v0_over_c_wall
    t = time.perf_counter()
    lattice, normal, spacing, cost = {}, {}, {}, {}
    for k, (oblique, control) in by_refine.items():
        rows = rows_of(oblique + control)
        lattice[k] = lattice_rows(oblique, control, rows)
        normal[k] = normal_curve(oblique, control, rows, v0)
        spacing[k] = preset(profile.preset, refine=k).units.spacing_disk
        cost[k] = float(np.mean([r.get("wall_time_s") or 0.0 for r in rows]))
    finest = lattice[max(by_refine)]
    mu = {r["psi1"]: r["mu"] for r in finest}
    fem = _fem_runs(material, v0, list(profile.continuum.psis), mu, profile.continuum.h, store,
                    workers or os.cpu_count() or 1, progress)
    lattice_tilt = {r["psi1"]: r["tilt_mean"] for r in finest}
    fem["friction"] = friction_runs(profile, material,
                                    {p: abs(t) for p, t in lattice_tilt.items()
                                     if t is not None}, workers, store, progress)
    fem["wall_size"] = (wall_size_scan(material, profile.continuum.wall_speeds,
                                       profile.continuum.wall_sizes, profile.continuum.h,
                                       c_wall(material), workers or os.cpu_count() or 1,
                                       store, "the FEM twin's wall sizes" if progress else None)
                        if profile.continuum.wall_sizes else [])
    fem_s = time.perf_counter() - t
    gaps = _gaps(spacing, lattice, fem)
    gains = gain_extrapolation(spacing, lattice, fem)
    tilt = {}
    for r in finest:
        if r["psi1"] > 0:
            sds = {k: (next(q for q in lattice[k] if q["psi1"] == r["psi1"])["tilt_sd"], None)
                   for k in lattice}
            pts = [(spacing[k], sd) for k, (sd, _) in sds.items() if sd]
            if len(pts) >= 2:
                x, y = np.log([p[0] for p in pts]), np.log([p[1] for p in pts])
                tilt[str(r["psi1"])] = {"exponent": float(np.polyfit(x, y, 1)[0]),
                                        "sd": {str(k): sd for k, (sd, _) in sds.items()}}
    speeds = {k: crossing(c) for k, c in normal.items()}
    speeds["fem"] = crossing(fem["normal"])
    return ContinuumResult(
        preset=profile.preset, v0_over_c_wall=v0, refines=tuple(by_refine), spacing=spacing,
        samples=profile.continuum.samples, lattice=lattice, normal=normal, fem=fem, gaps=gaps,
        gains=gains, tilt_exponent=tilt,
        calibrated_speed=speeds,
        tests={**_tests(tuple(by_refine), lattice, fem, gaps, gains),
               **{f"friction_{k}": v for k, v in
                  twin_friction.tests([r for q in fem["friction"] for r in q["rows"]]).items()},
               **({"slow_root_survives": slow["fixed"]["test"]} if slow else {}),
               **({"corrugation_carries": anatomy["test"]} if anatomy else {})},
        time_s={"lattice_per_impact": {str(k): v for k, v in cost.items()},
                "fem_and_analysis": fem_s, "fem_impacts": fem["impacts"]},
        slow_root=slow, anatomy=anatomy)


def figure(res: ContinuumResult, path):
    """Left: e(Psi1) at each refinement (mean +- se) and the FEM twin, frictionless and
    with the lattice's mu, and its elastic disk where it ran.  Right: e(0) against v0/c_wall,
    the same."""
    plt = style()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(10.0, 4.0))
    for k, rows in res.lattice.items():
        ax.errorbar([r["psi1"] for r in rows], [r["cor"] for r in rows],
                    yerr=[r["cor_se"] or 0.0 for r in rows], fmt="o-", ms=4,
                    label=f"lattice K = {k} (ℓ/R = {res.spacing[k]:.3f}), ± se")
        pts = res.normal[k]
        bx.errorbar([p["v0_over_c_wall"] for p in pts], [p["cor"] for p in pts],
                    yerr=[p["cor_se"] or 0.0 for p in pts], fmt="o-", ms=4,
                    label=f"lattice K = {k}, ± se")
    rows = res.fem["rows"]
    ax.plot([q["psi1"] for q in rows], [q["cor"] for q in rows], "k-s", ms=4,
            label="FEM twin, frictionless")
    rub = [q for q in rows if q["cor_friction"] is not None]
    if rub:
        ax.plot([q["psi1"] for q in rub], [q["cor_friction"] for q in rub], "k--^", ms=4,
                label="FEM twin, Coulomb μ = the finest lattice's μ(Ψ1)")
    disks = [q for q in res.fem.get("disk_models", []) if q["elastic"] is not None]
    if disks:
        ax.plot([q["psi1"] for q in disks], [q["elastic"] for q in disks], "ks", ms=7,
                mfc="none", label=f"FEM twin, elastic disk, frictionless (h = {disks[0]['h']:g})")
    bx.plot([p["v0_over_c_wall"] for p in res.fem["normal"]],
            [p["cor"] for p in res.fem["normal"]], "k-s", ms=4, label="FEM twin")
    bx.axhline(0.95, color="gray", ls=":", label="the paper's e(0) = 0.95")
    bx.set_xscale("log")
    ax.set_xlabel("Ψ1 = tan γ")
    ax.set_ylabel("e")
    ax.set_title(f"at the calibrated speed, v0/c_wall = {res.v0_over_c_wall:.4f}")
    bx.set_xlabel("v0/c_wall (normal impacts)")
    bx.set_ylabel("e(0)")
    bx.set_title("normal impacts at v0 cos γ")
    for a in (ax, bx):
        a.legend(loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=1)
    fig.savefig(path)
    plt.close(fig)


def section(r):
    """Section 9: the continuum limit (``r["continuum"]``, absent in a profile without it)."""
    c = r.get("continuum")
    if c is None:
        return H.section("continuum", "9. The continuum limit",
                         "<p>This profile does not run it.</p>")
    return H.section(
        "continuum", "9. The continuum limit: the same impact in elastodynamics, and the "
        "lattice refined toward it",
        _intro(c),
        H.figure("continuum.png", "<b>The lattice at each refinement and its continuum "
                 "twin.</b> Rigid disk on both sides, at the calibrated speed; every bar is ± "
                 "se of the mean over the valid lattices. Left: e(Ψ1). Right: e(0) at the "
                 "normal speeds v0 cos γ."),
        H.table(_rows(c), _COLUMNS, caption="e, μ and J_t/J_n at each refinement, the "
                "gap to the FEM and its extrapolation to ℓ → 0"),
        _verdicts(c), _friction(c), wall_size_text(c), *_slow_and_anatomy(c))


def _slow_and_anatomy(c):
    """The slow root's refinement (its figure where it ran) and the gain's anatomy."""
    out = [slow_root.text(c)]
    if c.slow_root:
        out.append(H.figure("continuum_slow.png", "<b>The slow root, refined.</b> Left: "
                            "e(Ψ1) at each K, at K = 1's slow root (solid) and at the K's own "
                            "(dashed), ± se. Right: the largest mean e against ℓ/R."))
    return out + [anatomy.text(c)]


_COLUMNS = [
    H.col("Ψ1", "psi1", "tan γ"),
    H.col("K", "k", "refinement: K² times the particles of the preset"),
    H.col("ℓ/R", "l", "the disk lattice's mean spacing over R", 3),
    H.col("n", "n", "valid lattices"),
    H.col_unc("e", "e", "e_se", "mean COR ± se"),
    H.col_unc("gain", "gain", "gain_se", "e − e(0) at v0 cos γ, paired by lattice, ± se"),
    H.col_unc("μ", "mu", "mu_se", "|J_t|/|J_n|, mean ± se"),
    H.col("sd J_t/J_n", "tsd", "spread of the local tilt over the lattices", 2),
    H.col_unc("e − e_FEM", "gap", "gap_se", "the gap to the frictionless FEM twin ± se; on the "
              "FEM's row, the lattice's gap extrapolated linearly in ℓ/R to ℓ = 0"),
]


_FRICTION_COLUMNS = [
    H.col("disk", "disk", "the FEM disk: rigid (M, I of the lattice disk) or elastic (the "
          "disk lattice's band-test E2D, ν2D)"),
    H.col("speed", "regime", "the calibrated speed, or the slow root of e(0) = 0.95"),
    H.col("μ_c", "mu_c", "the Coulomb coefficient: the finest lattice's |J_t/J_n| at the angle, "
          "or a fixed value", 3),
    H.col("Ψ1", "psi1", "tan γ"),
    H.col_unc("e", "cor", "delta_cor", "the twin's COR ± δ, δ its change on a mesh twice as "
              "coarse"),
    H.col_unc("gain", "gain", "delta_gain", "e − e(0) of the twin's own normal control at "
              "v0 cos γ (same disk and μ_c) ± δ"),
    H.col_unc("μ", "mu", "delta_mu", "|J_t|/|J_n| ± δ"),
    H.col("Rω/v0", "spin_v", "the spin after the contact, as the rim's speed over v0", 3),
    H.col("tan α (FEM)", "tan_alpha_surface", "the tilt of the wall's top under the disk at "
          "the peak force (least squares; > 0: the normal turns toward the disk)", 3),
    H.col("tan α (paper)", "tan_alpha_paper", "the paper's tilt formula with the FEM's x_a, "
          "x_c, μ", 3),
    H.col("tan α (Johnson)", "tan_alpha_johnson", "Johnson's sliding cylinder, plane stress", 3),
    H.col("e − Eq. (1)", "residual_paper", "the FEM's e less Eq. (1) with the paper's tilt, "
          "e_α the control's e", 3),
    H.col("e − Eq. (1), FEM tilt", "residual_surface", "the same with the FEM surface's own "
          "tilt", 3),
]


def _friction(c):
    """The twin with friction: its rows and the verdicts of :mod:`.twin_friction`."""
    entries = c.fem.get("friction") or []
    rows = [{**r, "mu_c": r["friction"],
             "spin_v": (r["spin"] * c.fem["material"]["radius"] / r["speed_v0"]
                        if r.get("speed_v0") and r["spin"] is not None else None)}
            for e in entries for r in e["rows"]]
    notes = "; ".join(f"{e['disk']} disk at the {e['regime']} speed: {e['note']}"
                      for e in entries if e["note"])
    if not rows:
        return ("<p><b>The twin with Coulomb friction</b>: not run in this profile"
                + (f" ({notes})" if notes else "") + ".</p>")
    gain, eq1 = c.tests["friction_gain"], c.tests["friction_eq1"]
    fits = eq1.detail["fits"]
    text = (f"<p><b>The twin with Coulomb friction</b> ({len(rows)} rows; "
            f"{', '.join(sorted({e['disk'] for e in entries if e['rows']}))} disk; μ_c the "
            "finest lattice's own |J_t/J_n| at each angle, 0.1 and 0.3). Each row runs twice, "
            f"at h = {rows[0]['h']:g}"
            + (f" (the elastic disk at {twin_friction.ELASTIC_H_FACTOR:g} times it)"
               if any(r["disk"] == "elastic" for r in rows) else "")
            + f" and on a mesh {twin_friction.COARSE_FACTOR:g} times "
            "coarser; δ, their difference, is the FEM's error and the se of the verdicts. "
            f"{int(gain.value)} of {gain.n} rows gain more than 2δ over the twin's own normal "
            f"control (largest gain {H.num(gain.detail['largest'], 3)}); a continuum e exceeds "
            "1 by 2δ in " + (f"{len(gain.detail['exceeds_one_at'])} rows"
                             if gain.detail["exceeds_one_at"] else "no row")
            + f" (largest e {H.num(gain.detail['largest_cor'], 5)}). <b>Eq. (1) on the "
            "FEM</b>, with the FEM impact's own x_a, x_c and μ and e<sup>α</sup> its normal "
            "control's e: "
            + "; ".join(f"{name}: χ²/n = {H.num(fits[k]['reduced_chi2'], 3)}, rms residual "
                        f"{H.num(fits[k]['rms_residual'], 2)}" for k, name in
                        (("paper", "the paper's tilt"), ("johnson", "Johnson's"),
                         ("surface", "the FEM surface's own tilt")))
            + f" (it follows where χ²/n ≤ {stats.CHI2_MAX:g}). The FEM surface's own tilt "
            "under the disk at the peak force against the formulas': "
            + "; ".join(f"{name} has its sign in {q['same_sign']} of {q['n']} rows, rms "
                        f"difference {H.num(q['rms_difference'], 2)} (the FEM's rms tilt "
                        f"{H.num(q['rms_surface'], 2)})" for k, name in
                        (("paper", "the paper's"), ("johnson", "Johnson's"))
                        for q in [eq1.detail["tilt"][k]]) + "."
            + (f" Not run: {notes}." if notes else "") + "</p>")
    return text + H.table(rows, _FRICTION_COLUMNS, caption="the FEM twin with Coulomb "
                          "friction, and Eq. (1) on it")


_WALL_COLUMNS = [
    H.col("wall W × H", "size", "the twin's wall, in R (the paper's: 8 × 2)"),
    H.col("v0/c_wall", "v0_over_c_wall", "the normal impact's speed"),
    H.col("e(0)", "cor", "the twin's normal COR (rigid disk, frictionless)", 4),
    H.col("wall share", "wall_share", "the energy the wall keeps in its modes after the "
          "contact, over KE0", 3),
    H.col("contact", "contact_duration", "the contact's duration, R/c", 4),
]


def wall_size_text(c):
    """The twin's normal impact on walls of three sizes: what the paper's wall does to e."""
    rows = c.fem.get("wall_size") or []
    if not rows:
        return ""
    rows = [{**r, "size": f"{r['width']:g} × {r['height']:g}"} for r in rows]
    small = [r for r in rows if (r["width"], r["height"]) == (c.fem["material"]["width"],
                                                               c.fem["material"]["height"])]
    big = max(rows, key=lambda r: r["height"])
    large = [r for r in rows if r["height"] == big["height"]]
    pairs = "; ".join(f"v0/c_wall = {a['v0_over_c_wall']:g}: e(0) = {H.num(a['cor'], 3)} "
                      f"against {H.num(b['cor'], 3)}" for a, b in zip(small, large))
    return (f"<p><b>The wall's size.</b> The twin's normal impact on the paper's wall and on "
            f"larger ones, all with fixed sides and bottom (h = {c.fem['h']:g}). A wall "
            "deeper than the waves travel during the contact acts as a half-plane and keeps "
            "what it is given; a shallow one sends it back to the disk. The paper's wall "
            f"against the {big['size']} one: {pairs}.</p>"
            + H.table(rows, _WALL_COLUMNS, caption="the twin's e(0) against its wall's size"))


def _rows(c):
    out = []
    for g in c.gaps:
        for k in c.refines:
            q = next(x for x in c.lattice[k] if math.isclose(x["psi1"], g["psi1"]))
            out.append({"psi1": g["psi1"], "k": k, "l": c.spacing[k], "n": q["n"],
                        "e": q["cor"], "e_se": q["cor_se"], "gain": q["gain"],
                        "gain_se": q["gain_se"], "mu": q["mu"], "mu_se": q["mu_se"],
                        "tsd": q["tilt_sd"], "gap": g["gap"][str(k)],
                        "gap_se": g["gap_se"][str(k)]})
        f = next(q for q in c.fem["rows"] if q["psi1"] == g["psi1"])
        out.append({"psi1": g["psi1"], "k": "FEM (ℓ → 0)", "l": 0.0, "n": "", "e": f["cor"],
                    "e_se": None, "gain": f["gain"], "gain_se": None, "mu": f["mu"],
                    "mu_se": None, "tsd": None, "gap": g["g0"], "gap_se": g["g0_se"]})
    return out


def _intro(c):
    m = c.fem["material"]
    speeds = c.calibrated_speed
    cross = ", ".join(f"K = {k}: {H.num(speeds[k], 3) if speeds[k] else _uncrossed(c.normal[k])}"
                      for k in c.refines)
    fem = H.num(speeds["fem"], 3) if speeds["fem"] else _uncrossed(c.fem["normal"])
    return (f"<p>The twin is the same wall in plane-stress elastodynamics with the wall "
            f"lattice's own band-test constants, E2D = {H.unc(m['E'], m['E_sd'])} m c²/R² and "
            f"ν2D = {H.unc(m['nu'], m['nu_sd'])} (sd over {m['band_seeds']} lattices), its "
            f"areal density {H.num(m['rho'], 4)} m/R², and a rigid disk of the lattice "
            f"disk's mass {H.num(m['disk_mass'], 4)} m and moment of inertia "
            f"{H.num(m['disk_inertia'], 4)} m R² (mesh size h = {c.fem['h']:g} R at the "
            "contact; central differences, Carpenter's Lagrange-multiplier contact: "
            "docs/continuum.md). The lattice side uses the rigid disk too, so that both "
            f"model the same disk; {c.samples} lattices per angle at each refinement K, "
            "each lattice the same at every angle, so that the gains are paired. The speed "
            "where e(0) falls through 0.95 as the impact gets faster (the calibration's "
            "root, not the slow one), from the normal impacts at v0 cos γ: "
            f"{cross}; the FEM: {fem}.</p>" + _disk_check(c))


def _uncrossed(points) -> str:
    """Why a curve of e(0) has no speed where it falls through 0.95, from where its points
    lie: still above it at the fastest speed run, or below it at every speed."""
    pts = sorted((p["v0_over_c_wall"], p["cor"]) for p in points if p["cor"] is not None)
    if not pts:
        return "none (no valid normal impact)"
    (x0, _), (x1, e1) = pts[0], pts[-1]
    if e1 > 0.95:
        return (f"above the fastest speed run (e(0) is still {H.num(e1, 3)} at v0/c_wall = "
                f"{H.num(x1, 3)})")
    return (f"none (e(0) < 0.95 at every speed run, v0/c_wall {H.num(x0, 3)}–"
            f"{H.num(x1, 3)})")


def _disk_check(c):
    """The FEM's rigid disk against its elastic disk, in words."""
    rows = [q for q in c.fem.get("disk_models", []) if q["difference"] is not None]
    if not rows:
        return ""
    m = c.fem["material"]
    cells = "; ".join(f"Ψ1 = {H.num(q['psi1'], 3)}: e = {H.num(q['rigid'], 5)} rigid, "
                      f"{H.num(q['elastic'], 5)} elastic ({q['difference']:+.1e}; the disk "
                      f"keeps {q['disk_share']:.1e} of the energy)" for q in rows)
    kmin = str(min(c.refines))
    gap = next((g["gap"].get(kmin) for g in c.gaps if g["psi1"] == 0.0), None)
    if gap is None:
        return ""
    worst = max(abs(q["difference"]) for q in rows)
    verdict = ("a tenth of it or less, so the rigid disk on both sides changes no conclusion "
               "about the gap." if worst <= 0.1 * abs(gap) else
               "more than a tenth of it, so the disk's compliance is part of the gap's size.")
    return (f"<p><b>The disk's compliance in the continuum.</b> The FEM's elastic disk (the "
            f"disk lattice's own band-test constants, E2D = "
            f"{H.unc(m['disk_E'], m['disk_E_sd'])}, ν2D = {H.unc(m['disk_nu'], m['disk_nu_sd'])}"
            f"), frictionless, against its rigid disk on one mesh (h = {rows[0]['h']:g} R): "
            f"{cells}. The disk's compliance moves the continuum's e by "
            f"{worst:.1e} at most, against the gap {gap:+.4f} between the lattice at K = "
            f"{kmin} and the FEM at Ψ1 = 0: {verdict}</p>")


def _verdicts(c):
    """The claims' tests in words, and which findings are elasticity and which the lattice,
    every number from the results."""
    conv, gain, above = (c.tests[k] for k in ("converges", "gain_survives", "exceeds_one"))
    kmin, kmax = min(c.refines), max(c.refines)
    lines = []
    for g in c.gaps:
        f = next(q for q in c.fem["rows"] if q["psi1"] == g["psi1"])
        fits = ""
        if g["chi2_linear"] is not None:
            power = (f"a power law through 0, |gap| ∝ (ℓ/R)<sup>p</sup> with p = "
                     f"{H.unc(g['exponent'], g['exponent_se'])} (χ² = {g['chi2_power']:.2f})"
                     if g["chi2_power"] is not None else "no power law (the gaps change sign)")
            fits = (f"; a line gives the limit {H.unc(g['g0'], g['g0_se'])} (χ² = "
                    f"{g['chi2_linear']:.2f}, {g['dof']} dof), {power}: "
                    f"{conv.detail['verdicts'][str(g['psi1'])] or 'neither fits'}")
        elif g["g0"] is not None:
            fits = f"; a line through them reaches {H.unc(g['g0'], g['g0_se'])} at ℓ = 0"
        lines.append(f"Ψ1 = {g['psi1']:g}: FEM e = {H.num(f['cor'], 4)}; the gap is "
                     f"{H.unc(g['gap'][str(kmin)], g['gap_se'][str(kmin)])} at K = {kmin} and "
                     f"{H.unc(g['gap'][str(kmax)], g['gap_se'][str(kmax)])} at K = {kmax}"
                     + fits)
    text = "<p><b>Does the lattice converge to its twin?</b> " + "; ".join(lines) + ". "
    n = int(conv.value or 0)
    if not conv.testable:
        text += f"Untestable here: {conv.detail['needed']}.</p>"
    elif n == conv.detail["angles"]:
        text += (f"At all {n} angles the gap falls toward 0 as the lattice is refined: the "
                 "lattice converges to continuum elasticity, at the rate the power law "
                 "gives.</p>")
    else:
        text += (f"{n} of {conv.detail['angles']} angles converge by this test; at the others "
                 "the gap levels off at a limit other than 0, or neither model fits.</p>")
    finest = {r["psi1"]: r for r in c.lattice[kmax]}
    gains = "; ".join(
        f"Ψ1 = {q['psi1']:g}: {H.unc(finest[q['psi1']]['gain'], finest[q['psi1']]['gain_se'])}"
        f" (FEM {H.num(q['gain'], 3)})" for q in c.fem["rows"] if q["psi1"] > 0)
    text += (f"<p><b>The oblique gain</b> (e − e(0) at v0 cos γ) at K = {kmax}, against the "
             f"frictionless twin's own: {gains}. ")
    if gain.testable:
        at = gain.detail["gain_at"]
        text += ((f"It survives the limit at Ψ1 = {', '.join(f'{p:g}' for p in at)}"
                  if at else "At no angle does it survive the limit: its excess over the "
                  "twin's falls toward 0, or no model decides") + ". ")
    else:
        text += f"Untestable here: {gain.detail['needed']}. "
    last = c.fem["rows"][-1]
    at_last = {k: next(r for r in c.lattice[k] if r["psi1"] == last["psi1"]) for k in c.refines}
    mus = "; ".join(f"K = {k}: {H.unc(q['mu'], q['mu_se'])}" for k, q in at_last.items())
    text += (f"μ at Ψ1 = {last['psi1']:g}: {mus}; the frictionless twin's is "
             f"{H.num(last['mu'], 2)}.</p>")
    text += _which(c)
    text += ("<p><b>e &gt; 1 at the finest lattice</b>: " + (
        (f"e &gt; 1 at Ψ1 = {', '.join(f'{p:g}' for p in above.detail['angles_above_1'])}"
         if above.detail.get("angles_above_1") else
         f"no angle (largest mean {H.num(above.value, 4)}, smallest Holm p = "
         f"{above.p_value:.2g})") if above.testable else
        f"untestable here ({above.detail.get('needed', 'too few lattices')})") + ".</p>")
    return text


def gain_extrapolation(spacing, lattice, fem) -> list:
    """Per Psi1 > 0: the lattice's paired gain in excess of the frictionless twin's, at each
    refinement, against l/R (:func:`extrapolate_gap`, judged by :func:`converged`: an excess
    that ``converges`` vanishes in the limit)."""
    out = []
    for q in fem["rows"]:
        if q["psi1"] > 0:
            at = {k: next(r for r in rows if r["psi1"] == q["psi1"])
                  for k, rows in lattice.items()}
            x = extrapolate_gap(spacing, {k: (r["gain"] - q["gain"], r["gain_se"])
                                          for k, r in at.items()})
            out.append({"psi1": q["psi1"], "fem_gain": q["gain"],
                        "fem_gain_friction": q["gain_friction"], **x,
                        "verdict": converged(x)})
    return out


def _which(c):
    """Which findings are elasticity and which the lattice, from the tests above."""
    conv = c.tests["converges"]
    parts = []
    if conv.testable:
        every = int(conv.value) == conv.detail["angles"]
        parts.append("e itself is " + ("elasticity's in the limit: the lattice's gap to its "
                                       "twin falls toward 0 at every angle, and what remains "
                                       "at a finite K is the lattice's" if every else
                                       "not elasticity's at every angle: its gap to the twin "
                                       "does not fall toward 0 at all of them"))
    for g in c.gains:
        if g["verdict"] is None and g["dof"] < 1:
            continue
        head = f"the oblique gain at Ψ1 = {g['psi1']:g} (the twin's: {g['fem_gain']:+.4f})"
        if g["verdict"] == "converges":
            parts.append(head + " is the lattice's: its excess over the twin's falls toward 0 "
                         + (f"as (ℓ/R)<sup>p</sup>, p = {H.unc(g['exponent'], g['exponent_se'])}"
                            if g["exponent"] is not None else "with ℓ"))
        elif g["verdict"] == "elsewhere":
            parts.append(head + (f" survives the limit: {H.unc(g['g0'], g['g0_se'])} above "
                                 "the twin's" if g["g0"] > 0 else " falls below the twin's"))
        else:
            parts.append(head + ": neither model fits its change with ℓ")
    last = c.fem["rows"][-1]
    fine = next(r for r in c.lattice[max(c.refines)] if r["psi1"] == last["psi1"])
    if fine["mu"] is not None and fine["mu_se"]:
        z = (fine["mu"] - last["mu"]) / fine["mu_se"]
        parts.append(f"μ at Ψ1 = {last['psi1']:g} is {H.unc(fine['mu'], fine['mu_se'])} at "
                     f"K = {max(c.refines)} against the frictionless twin's "
                     f"{H.num(last['mu'], 2)}" + (f" ({z:.0f} se apart: μ is the lattice's, "
                                                  "its surface)" if z > 2 else ""))
    if not parts:
        return ""
    return ("<p><b>Which findings are elasticity, and which the lattice.</b> "
            + "; ".join(parts) + ".</p>")
