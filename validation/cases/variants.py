"""What the paper's unstated choices do, at the calibrated regime: one factor at a time.

The paper leaves open how a body's surface is built, the contact law's range and hardness, the
wall's stiffness ratio (1e-2 in the paper, 2e-2 on an earlier page of its authors) and size, and
the bond network (central springs give nu2D ~ 0.28, not the paper's 0.075).  Each variant
changes one of these from the paper's reading (plus one combination, the closest to the paper),
is calibrated again on e(0) = 0.95 (the one calibration: each choice moves e(0)), and is then
measured against Psi1 with its normal controls at ``v0 cos(gamma)``.  Nothing else is tuned.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse.linalg as sla
from scipy import stats as sps

from fem_reference.band import band_fem
from latticeimpact.interop.io import write_atomic
from latticeimpact.runs.calibrate import Calibration, Unreachable, calibrate
from latticeimpact.model.lattice import disk_lattice, rect_lattice, roughness, triangle_angles
from latticeimpact.model.scene import REGIMES, preset, speed_for
from latticeimpact.model.stiffness import stiffness_matrix
from latticeimpact.runs.statics import angular_ratio_for_nu, body_band
from latticeimpact.runs.sweep import Task, outcome, run_tasks, sample_seed

from .. import html as H
from .. import stats
from ..kept import Kept
from ..profiles import angles_for_psi
from . import rigid
from .common import PAPER, psi_of, style
from .rigid import disk_of
from .tilt import QuasiStaticTilt, quasi_static

CAL_FACTOR = 1.6             # the calibrations start at the paper's reading's calibrated speed
CAL_SPAN = 10.0              # ... and search v0/c_wall within this factor of it
ROUGHNESS_SEEDS = 5


@dataclass(frozen=True)
class Variant:
    """One reading of the paper: an id (the profiles', the calibration files' and the JSON's
    key), its label, the choice it changes, the preset's keywords, and where its calibration
    starts (a factor on the paper's reading's calibrated speed)."""

    id: str
    name: str
    choice: str
    options: tuple
    start: float = 1.0


def variants(angular_ratio: float) -> list[Variant]:
    """Every variant of the study; ``angular_ratio`` gives nu2D = 0.075 (bending springs)."""
    bent = ("angular_ratio", angular_ratio)
    return [
        Variant("paper", "paper's reading", "none", ()),
        # e(0) is not monotone in the speed: it peaks near v0/c_wall = 0.012 and falls at the
        # slow end, so 0.95 is crossed twice; the paper's reading calibrates on the fast crossing
        Variant("paper-slow", "paper's reading, slow crossing", "calibration root", (),
                start=0.15),
        Variant("random-surface", "random surface", "surface", (("surface", "random"),)),
        Variant("range-0.05", "λ/ℓ = 0.05", "contact range", (("contact_range", 0.05),)),
        Variant("range-0.3", "λ/ℓ = 0.3", "contact range", (("contact_range", 0.3),)),
        Variant("core-x10", "core × 10", "contact hardness", (("contact_core", 1000.0),)),
        Variant("wall-ratio-0.02", "k_wall/k_disk = 0.02", "wall stiffness",
                (("wall_ratio", 0.02),)),
        Variant("bending", "bending springs, ν = 0.075", "bond network", (bent,)),
        Variant("wall-12x3", "wall 12R × 3R", "wall size", (("wall_scale", 1.5),)),
        Variant("wall-16x4", "wall 16R × 4R", "wall size", (("wall_scale", 2.0),)),
        Variant("closest", "closest to the paper", "combination",
                (bent, ("surface", "random"), ("wall_ratio", 0.02))),
    ]


@dataclass(frozen=True)
class VariantResult:
    """One variant at its own calibrated speed (the table's row; lists are per Psi1)."""

    id: str
    name: str
    choice: str
    options: dict
    v0_over_c_wall: float           # calibrated, or where e(0) came closest to 0.95
    ci: tuple
    calibrated: bool
    calibration_samples: int        # lattices per calibration speed; 0: the stored regime
    calibration_disk: str           # the disk it was calibrated with
    nu_disk: float
    nu_wall: float
    wall_rms: float            # roughness of the wall's top, in its spacing
    disk_rms: float
    psi1: list
    cor: list
    cor_se: list
    mu: list
    mu_se: list
    gain: list
    gain_se: list
    n: list
    se_target: float                # the sweep grows each angle toward this se of e ...
    max_samples: int                # ... up to this many lattices
    needed: list                    # valid lattices for se = se_target at each angle's sd
    bounce: list                    # per Psi1 > 0: e against J_t/J_n (:func:`tilted_bounce`)
    bounce_verdict: dict            # over the angles (:func:`bounce_verdict`)
    cor_max: float | None
    cor_max_psi1: float | None
    peak: dict
    exceeds_one: dict
    peak_verdict: str
    exceeds_one_verdict: str
    contact_time: float | None      # normal impact, R/c
    wall_share: float | None        # normal impact: the wall's energy after, of the initial
    wall_period: float              # the wall's lowest mode, R/c
    disk: str = "elastic"           # the disk its sweep ran with, and the paired check
    disk_check: dict = field(default_factory=dict)   # that chose it (rigid.analyse_regime)
    failure: str | None = None      # why the variant could not be calibrated, and instead
    impacts: dict = field(default_factory=dict, repr=False)   # Psi1 -> (e, J_t/J_n) lists,
    #                                   for the figure (the store has them; not in the JSON)

    def at(self, field, psi1):
        values = getattr(self, field)
        return values[self.psi1.index(psi1)] if psi1 in self.psi1 else None

    def to_dict(self):
        d = asdict(self)
        del d["impacts"]
        d["ci"] = list(self.ci)
        for p in (2.0, 5.0):
            d[f"mu_at_{p:g}"], d[f"cor_at_{p:g}"] = self.at("mu", p), self.at("cor", p)
        d["peak_psi1"], d["peak_interval"] = self.peak.get("value"), self.peak.get("interval")
        return d


def bending_fit(preset_name, seeds):
    """The bending ratio k_theta/(k_a l^2) at nu2D = 0.075, for each body; the study uses their
    mean for both bodies."""
    fits = {b: angular_ratio_for_nu(preset_name, b, PAPER["nu"], seeds=seeds)
            for b in ("disk", "wall")}
    return {"ratio": round(float(np.mean([f.ratio for f in fits.values()])), 4),
            **{b: asdict(f) for b, f in fits.items()}}


def bending_check(preset_name, ratio, seeds, kept=None):
    """The bending lattice's continuum limit: its band test against the FEM's at its own nu
    (the full-length over gauge ratio, the protocol's grip bias), and its quasi-static tilt
    against the FEM at the same nu, E and load (read from ``kept``, a
    :class:`validation.kept.Kept`, where it holds it, and kept there)."""
    scene = preset(preset_name, angular_ratio=ratio)
    band = {b: body_band(scene, b, seeds=seeds) for b in ("disk", "wall")}
    out = {"ratio": ratio, "seeds": seeds}
    for b, r in band.items():
        fem = band_fem(r["nu_mean"], "clamped", r["aspect"])
        out[b] = {"nu": r["nu_mean"], "nu_sd": r["nu_sd"], "E_over_ka": r["E_mean"] / r["ka"],
                  "lattice_bias": r["nu_average_mean"] / r["nu_mean"],
                  "fem_bias": fem.nu_average / fem.nu_gauge}
    E, nu = band["wall"]["E_mean"], band["wall"]["nu_mean"]
    name, inputs = "quasi_static", {"preset": preset_name, "E_wall": E, "nu": nu,
                                    "seeds": seeds, "angular_ratio": ratio}
    tilts = (kept if kept is not None else Kept()).solved(name, inputs, lambda: [
        q.to_dict() for q in quasi_static(preset_name, E, nu, seeds,
                                          options=(("angular_ratio", ratio),))])
    out["tilt"] = [QuasiStaticTilt.from_dict(q) for q in tilts]
    return out


CALIBRATIONS = "calibrations"
"""The report's folder of its variants' calibration files (``latticeimpact calibrate``'s
format), where the commands find a variant scene's own calibrated speed."""


def run(profile, store, workers, progress, ratio, nus=None, calibrations=None,
        scheduler=None):
    """Calibrate each of the profile's variants, run its sweep, and analyse it.  ``nus``:
    ``{angular_ratio: {"disk": nu, "wall": nu}}`` already measured (band tests at
    ``profile.study.band_seeds`` seeds).  ``calibrations``: a folder to write each new
    calibration into, as ``latticeimpact calibrate`` writes its own.  ``scheduler``: a Dask
    cluster to run the impacts on instead of ``workers`` local processes.

    A variant is calibrated with the rigid disk, the disk its sweep then runs with where the
    paired check of its first batch admits it (:func:`_sweep`); where the check keeps the
    elastic disk, the variant is calibrated again with the elastic disk and swept again at
    that speed."""
    chosen = [v for v in variants(ratio) if v.id in profile.study.ids]
    run_on = (store, workers, progress, scheduler)
    cals, failed = _calibrations(profile, chosen, "rigid", run_on)
    tasks, by_key, checks = _sweep(profile, chosen, _speeds(chosen, cals, failed), store,
                                   workers, progress, scheduler)
    redo = [v for v in chosen if disk_of(checks[v.id]) == "elastic"
            and (cals[v.id].disk if v.id in cals else "rigid") == "rigid"]
    if redo:
        again, again_failed = _calibrations(profile, redo, "elastic", run_on)
        for v in redo:
            cals.pop(v.id, None), failed.pop(v.id, None)
        cals.update(again), failed.update(again_failed)
        t2, b2, c2 = _sweep(profile, redo, _speeds(redo, cals, failed), store, workers,
                            progress, scheduler)
        tasks.update(t2), by_key.update(b2), checks.update(c2)
    if calibrations is not None:
        Path(calibrations).mkdir(parents=True, exist_ok=True)
        for v in chosen:
            if v.id in cals and cals[v.id].samples:      # the stored regime has no file
                write_atomic(Path(calibrations) / f"{v.id}.json",
                             json.dumps(cals[v.id].to_dict(), indent=1) + "\n")
    nus = dict(nus or {})  # nu2D is a bulk property: it depends on the bending springs only
    for v in chosen:
        r = dict(v.options).get("angular_ratio", 0.0)
        if r not in nus:
            scene = preset(profile.preset, angular_ratio=r)
            nus[r] = {b: body_band(scene, b, seeds=profile.study.band_seeds)["nu_mean"]
                      for b in ("disk", "wall")}
    return [_analyse(profile, v, cals.get(v.id), [by_key[t.key] for t in tasks[v.id][0]],
                     [by_key[t.key] for t in tasks[v.id][1]],
                     nus[dict(v.options).get("angular_ratio", 0.0)], failed.get(v.id),
                     checks[v.id])
            for v in chosen]


def _calibrations(profile, chosen, disk, run_on):
    """Each variant's calibration on e(0) = 0.95 with ``disk``: ``(cals, failed)``, by id;
    ``failed[id]``: (why, the point of its largest e(0), where it is measured instead, and the
    disk) where 0.95 is out of its reach.  The paper's reading keeps the stored calibration (of the
    elastic disk, section 1's).  ``run_on``: ``(store, workers, progress, scheduler)``."""
    store, workers, progress, scheduler = run_on
    paper_start = REGIMES[profile.preset]["calibrated"].v0_over_c_wall
    cals, failed = {}, {}
    for v in chosen:
        start = paper_start * v.start
        if not v.options and v.start == 1.0:    # the paper's reading: the stored calibration
            cals[v.id] = _stored(profile.preset)  # (so its impacts are section 1's)
            continue
        try:
            cals[v.id] = calibrate(profile.preset, PAPER["e_normal"],
                                   samples=profile.study.cal_samples, seed=profile.sweep_seed,
                                   store=store, workers=workers, progress=progress,
                                   start=start, factor=CAL_FACTOR, disk=disk,
                                   options=v.options,
                                   speed_range=(start / CAL_SPAN, start * CAL_SPAN),
                                   scheduler=scheduler)
        except Unreachable as exc:      # e(0) = 0.95 is out of this variant's reach: measure
            best = max(exc.points, key=lambda p: p.cor)       # it where e(0) comes closest
            failed[v.id] = (f"{exc}; measured instead at its largest e(0) = "
                            f"{best.cor:.3f} ± {best.se:.3f}, v0/c_wall = "
                            f"{best.v0_over_c_wall:.3g} ({disk} disk)", best, disk)
    return cals, failed


def _speeds(chosen, cals, failed):
    """Each variant's speed (v0/c_disk): its calibration's, or its largest e(0)'s."""
    return {v.id: cals[v.id].v0_over_c_disk if v.id in cals else failed[v.id][1].speed
            for v in chosen}


def _stored(preset_name) -> Calibration:
    """The preset's stored calibrated regime as a :class:`Calibration` (no points)."""
    regime = REGIMES[preset_name]["calibrated"]
    return Calibration(preset=preset_name, target_cor=PAPER["e_normal"], samples=0, seed=-1,
                       v0_over_c_wall=regime.v0_over_c_wall,
                       v0_over_c_disk=speed_for(preset_name, regime="calibrated"),
                       ci=tuple(regime.ci), slope_per_log_speed=float("nan"), points=())


def _sweep(profile, chosen, speed, store, workers, progress, scheduler=None):
    """Each variant's impacts, in rounds.  Every angle starts with ``profile.study.samples``
    lattices and grows (:func:`stats.samples_for_se`) until its e has a standard error of at
    most ``profile.study.se_target`` or it holds ``profile.study.max_samples``.

    The first batch's oblique impacts run with both disks, paired by lattice, and its normal
    controls with the rigid disk: the rigid disk's criterion (:func:`.rigid.analyse_regime`
    on the oblique pairs) then chooses each variant's disk, and its later rounds and its
    analysis use that disk alone (the first batch's impacts with it included; a variant that
    keeps the elastic disk runs its elastic controls then).  Returns each variant's
    (oblique, control) tasks with its disk, the rows by key, and each variant's check
    (:class:`.rigid.Pairing`)."""
    angles = angles_for_psi(profile.study.psis)
    counts = {v.id: dict.fromkeys(angles, profile.study.samples) for v in chosen}
    by_key, grown, rounds, checks = {}, True, 0, {}
    while grown:
        rounds += 1
        tasks = {v.id: _tasks(profile, v, speed[v.id], counts[v.id]) for v in chosen}
        if rounds == 1:                 # both disks for the check, the controls rigid
            tasks = {name: (ob + [rigid.rigid_twin(t) for t in ob],
                            [rigid.rigid_twin(t) for t in ct])
                     for name, (ob, ct) in tasks.items()}
        else:
            tasks = {name: _with_disk(both, checks[name]) for name, both in tasks.items()}
        todo = [t for ob, ct in tasks.values() for t in ob + ct if t.key not in by_key]
        rows = run_tasks(todo, store, workers=workers, progress=progress,
                         desc="variants" if rounds == 1 else f"variants, round {rounds}",
                         scheduler=scheduler)
        by_key.update((r["key"], r) for r in rows)
        if rounds == 1:
            for v in chosen:
                ob = tasks[v.id][0]
                elastic = ob[:len(ob) // 2]
                checks[v.id] = rigid.analyse_regime(
                    v.name, [by_key[t.key] for t in elastic],
                    [by_key[rigid.rigid_twin(t).key] for t in elastic])
            tasks = {v.id: _with_disk(_tasks(profile, v, speed[v.id], counts[v.id]),
                                      checks[v.id]) for v in chosen}
            todo = [t for ob, ct in tasks.values() for t in ct if t.key not in by_key]
            by_key.update((r["key"], r) for r in run_tasks(
                todo, store, workers=workers, progress=progress,
                desc="variants, the elastic disk's controls", scheduler=scheduler))
        grown = False
        for v in chosen:
            for a in angles:
                cors = [by_key[t.key]["cor"] for t in tasks[v.id][0]
                        if t.angle_deg == a and outcome(by_key[t.key]) == "valid"]
                n = stats.samples_for_se(cors, counts[v.id][a], profile.study.se_target,
                                         profile.study.cap)
                grown |= n > counts[v.id][a]
                counts[v.id][a] = n
    return tasks, by_key, checks


def _with_disk(both, check):
    """``(oblique, control)`` elastic tasks as the variant's disk runs them."""
    if disk_of(check) == "elastic":
        return both
    return tuple([rigid.rigid_twin(t) for t in ts] for ts in both)


def _tasks(profile, variant, speed, counts):
    """The oblique impacts (``counts[angle]`` lattices at each angle) and their normal
    controls at ``speed cos(gamma)``."""
    oblique = [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, a, s),
                    angle_deg=a, speed=speed, sample=s, changes=variant.options)
               for a, n in counts.items() for s in range(n)]
    control = [Task(preset=t.preset, seed=t.seed, angle_deg=0.0, sample=t.sample,
                    speed=speed * math.cos(math.radians(t.angle_deg)), changes=t.changes)
               for t in oblique if t.angle_deg > 0]
    return oblique, control


def _analyse(profile, variant, cal, oblique, control, nu, failure=None, check=None):
    """``failure``: (message, the calibration point used instead) where e(0) = 0.95 is out
    of reach; ``check``: the rigid disk's paired check (:func:`_sweep`), which chose the
    disk of ``oblique`` and ``control``."""
    opts = dict(variant.options)
    by_seed = {(r["task_seed"], r["task_sample"]): r for r in control if outcome(r) == "valid"}
    groups = {k: {} for k in ("cor", "mu", "gain", "time", "wall", "tau")}
    for r in oblique:
        if outcome(r) != "valid":
            continue
        p = round(psi_of(r["task_angle_deg"]), 6)
        c = by_seed.get((r["task_seed"], r["task_sample"]))
        for name, value in (("cor", r["cor"]), ("mu", r["mu"]),
                            ("gain", None if c is None or p == 0 else r["cor"] - c["cor"])):
            if value is not None:
                groups[name].setdefault(p, []).append(value)
        groups["tau"].setdefault(p, []).append(r["J_t"] / r["J_n"])
        if p == 0:
            groups["time"].setdefault(p, []).append(r["contact_duration"])
            groups["wall"].setdefault(p, []).append(r["budget_e_wall"])
    psis = sorted(groups["cor"])
    cols = {k: [stats.mean_se(groups[k].get(p, [])) for p in psis] for k in ("cor", "mu", "gain")}
    peak = stats.peak(groups["cor"], target=PAPER["psi_peak"])
    above = stats.exceeds_one(groups["cor"])
    testable = {p: v for p, v in groups["cor"].items() if len(v) >= stats.MIN_PER_ANGLE}
    best = max(testable, key=lambda p: np.mean(testable[p])) if testable else None
    scene = preset(profile.preset, **opts)
    rough = _roughness(scene)
    bounce = [tilted_bounce(p, groups["cor"][p], groups["tau"][p]) for p in psis if p > 0]
    return VariantResult(
        id=variant.id, name=variant.name, choice=variant.choice, options=opts,
        v0_over_c_wall=cal.v0_over_c_wall if cal else failure[1].v0_over_c_wall,
        ci=tuple(cal.ci) if cal else (None, None), calibrated=cal is not None,
        calibration_samples=cal.samples if cal else profile.study.cal_samples,
        calibration_disk=cal.disk if cal else failure[2],
        failure=failure[0] if failure else None,
        nu_disk=nu["disk"], nu_wall=nu["wall"], wall_rms=rough["wall"], disk_rms=rough["disk"],
        psi1=psis, cor=[c[0] for c in cols["cor"]], cor_se=[c[2] for c in cols["cor"]],
        mu=[c[0] for c in cols["mu"]], mu_se=[c[2] for c in cols["mu"]],
        gain=[c[0] for c in cols["gain"]], gain_se=[c[2] for c in cols["gain"]],
        n=[c[3] for c in cols["cor"]], se_target=profile.study.se_target,
        max_samples=profile.study.cap,
        needed=[stats.samples_needed(groups["cor"][p], profile.study.se_target)
                for p in psis],
        bounce=bounce, bounce_verdict=bounce_verdict(bounce),
        cor_max=None if best is None else float(np.mean(testable[best])), cor_max_psi1=best,
        peak=peak.to_dict(), exceeds_one=above.to_dict(), peak_verdict=_peak_verdict(peak),
        exceeds_one_verdict=_above_verdict(above),
        contact_time=stats.mean_se(groups["time"].get(0.0, []))[0],
        wall_share=stats.mean_se(groups["wall"].get(0.0, []))[0],
        wall_period=wall_period(scene),
        impacts={p: (groups["cor"][p], groups["tau"][p]) for p in psis if p > 0},
        disk=disk_of(check) if check else "elastic",
        disk_check=dict(check.overall) if check else {})


def tilted_bounce(psi1, cor, tau):
    """How far an oblique impact is a frictionless bounce off a plane tilted by alpha.

    With the impulse along the tilted normal, tan(alpha) = -J_t/J_n = -tau, and a normal COR
    e_alpha along it, e = (1 + e_alpha)(1 - Psi1 tau)/(1 + tau^2) - 1, which is
    e ~ e_alpha - (1 + e_alpha) Psi1 tau for a small tilt: the paper's Eq. (1) with no friction
    in the tilted frame.  Over the lattices at one angle, the fit e = a + b tau has, if so,
    b = -(1 + a) Psi1, and the tilt carries b <tau> of the mean e, a + b <tau>.  Returns the
    fit (a, b and their se, R^2), that prediction of b, and the tilt's share b <tau>
    (untestable below ``stats.MIN_PER_ANGLE`` lattices)."""
    e, t = np.asarray(cor, float), np.asarray(tau, float)
    if len(e) < stats.MIN_PER_ANGLE or np.ptp(t) == 0:
        return {"psi1": psi1, "n": len(e), "testable": False}
    fit = sps.linregress(t, e)
    return {"psi1": psi1, "n": len(e), "testable": True, "intercept": float(fit.intercept),
            "intercept_se": float(fit.intercept_stderr), "slope": float(fit.slope),
            "slope_se": float(fit.stderr), "slope_bounce": -(1 + fit.intercept) * psi1,
            "r2": float(fit.rvalue ** 2), "tau": float(t.mean()),
            "tau_se": float(t.std(ddof=1) / math.sqrt(len(t))),
            "tilt_share": float(fit.slope * t.mean())}


BOUNCE_R2 = 0.9          # a variant's impacts are bounces off a tilted plane if, in the median
BOUNCE_SLOPE = 0.2       # over its angles, R^2 >= this and the slope is within this of it


def bounce_verdict(fits):
    """Whether a variant's impacts are bounces off a tilted plane: over its testable angles,
    the median R^2 and the median fitted slope over the bounce's, against ``BOUNCE_R2`` and
    ``BOUNCE_SLOPE`` (``{}`` without a testable angle)."""
    fits = [b for b in fits if b.get("testable")]
    if not fits:
        return {}
    r2 = float(np.median([b["r2"] for b in fits]))
    ratio = float(np.median([b["slope"] / b["slope_bounce"] for b in fits]))
    return {"r2": r2, "slope_ratio": ratio,
            "follows": r2 >= BOUNCE_R2 and abs(ratio - 1) <= BOUNCE_SLOPE}


def _peak_verdict(t):
    if not t.testable:
        return "untestable"
    d = t.detail
    return ("reproduced" if d["interval_excludes_last"] and d["target_in_interval"]
            else "not reproduced")


def _above_verdict(t):
    if not t.testable:
        return "untestable"
    return "reproduced" if t.detail["angles_above_1"] else "not reproduced"


def _roughness(scene):
    """The mean rms height of each body's contact surface, in its lattice spacing."""
    out = {}
    for body in ("disk", "wall"):
        vals = []
        for seed in range(ROUGHNESS_SEEDS):
            if body == "disk":
                d = scene.disk
                lat = disk_lattice(d.n, d.radius, seed, d.min_distance, d.surface)
            else:
                w = scene.wall
                lat = rect_lattice(w.n, w.width, w.height, seed, w.min_distance, w.surface)
            vals.append(roughness(lat, body).rms / lat.spacing)
        out[body] = float(np.mean(vals))
    return out


def wall_period(scene, seed=0) -> float:
    """The period 2 pi / omega_1 of the wall's lowest mode (fixed sides and bottom, the
    harmonic stiffness at rest, unit masses), in R/c."""
    w = scene.wall
    lat = rect_lattice(w.n, w.width, w.height, seed, w.min_distance, w.surface)
    k = stiffness_matrix(lat.points, lat.bonds, w.material.ka,
                         triangle_angles(lat.triangles) if w.material.k_theta else None,
                         w.material.k_theta)
    fixed = lat.on(*w.fixed)
    free = np.setdiff1d(np.arange(2 * lat.n), np.concatenate([2 * fixed, 2 * fixed + 1]))
    kf = (k[free][:, free] / w.material.mass).tocsc()
    lam = sla.eigsh(kf, k=1, sigma=0.0, which="LM", v0=np.ones(kf.shape[0]),
                    return_eigenvectors=False)[0]      # a fixed start: the same bits each run
    return float(2 * math.pi / math.sqrt(lam))


def closest(results):
    """The variant nearest the paper's claims at its regime: first one calibrated on
    e(0) = 0.95, then one with e > 1, then one with a peak near 5, then the maximum's Psi1
    nearest 5, then the largest max e."""
    def rank(r):
        return (r.calibrated, r.exceeds_one_verdict == "reproduced",
                r.peak_verdict == "reproduced",
                -abs((r.cor_max_psi1 or 0.0) - PAPER["psi_peak"]), r.cor_max)
    return max((r for r in results if r.cor_max is not None), key=rank, default=None)


def figure(results, path):
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for r, color in zip(results, _colors(plt, len(results))):
        axes[0].errorbar(r.psi1, r.cor, yerr=[s or 0 for s in r.cor_se], fmt="o-", ms=3,
                         lw=0.8, label=r.name, color=color)
        keep = [i for i, p in enumerate(r.psi1) if p > 0]
        axes[1].errorbar([r.psi1[i] for i in keep], [r.mu[i] for i in keep],
                         yerr=[r.mu_se[i] or 0 for i in keep], fmt="o-", ms=3, lw=0.8,
                         color=color)
    axes[0].axhline(1.0, color="k", lw=0.6)
    axes[0].axvline(PAPER["psi_peak"], color="gray", lw=0.6, ls=":")
    axes[0].set_xlabel(r"$\Psi_1 = \tan\gamma$")
    axes[0].set_ylabel("e, mean ± se")
    axes[1].set_xlabel(r"$\Psi_1 = \tan\gamma$")
    axes[1].set_ylabel(r"$\mu = |J_t|/|J_n|$, mean ± se")
    axes[0].legend(loc="upper center", bbox_to_anchor=(1.1, -0.14), ncol=4)
    fig.savefig(path)
    plt.close(fig)


def bounce_figure(results, path):
    """Each oblique impact's e against the tilt of its impulse, collapsed over the angles:
    (e - a)/(1 + a) against -Psi1 J_t/J_n, with ``a`` the angle's fitted intercept.  A
    frictionless bounce off a tilted plane lies on the diagonal (slope 1 is not fitted)."""
    plt = style()
    fig, ax = plt.subplots(figsize=(6.4, 6.2))
    for r, color in zip(results, _colors(plt, len(results))):
        fits = {b["psi1"]: b for b in r.bounce if b.get("testable")}
        xs, ys = [], []
        for p, (cor, tau) in r.impacts.items():
            if p in fits:
                a = fits[p]["intercept"]
                xs += [-p * t for t in tau]
                ys += [(e - a) / (1 + a) for e in cor]
        if xs:
            ax.plot(xs, ys, "o", ms=2.5, alpha=0.6, label=r.name, color=color)
    lim = ax.get_xlim()
    ax.plot(lim, lim, "k-", lw=0.8, label="bounce off a tilted plane")
    ax.set_xlabel(r"$-\Psi_1 J_t/J_n$  (the impulse's tilt, times $\Psi_1$)")
    ax.set_ylabel(r"$(e - e_\alpha)/(1 + e_\alpha)$")
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncol=3)
    fig.savefig(path)
    plt.close(fig)


def _colors(plt, n):
    """``n`` distinct colours: tab10's, then tab20's lighter shades."""
    tab = plt.get_cmap("tab20")
    return [tab((2 * i) % 20 + (2 * i) // 20) for i in range(n)]


def study(prof, store, workers, progress, out, scheduler=None):
    """The unstated choices: the bending ratio for nu2D = 0.075 and its continuum check, then
    each variant calibrated and swept (``({}, [])`` for a profile without the study)."""
    if not prof.study.ids:
        return {}, []
    bending = bending_fit(prof.preset, prof.study.band_seeds)
    bending["check"] = bending_check(prof.preset, bending["ratio"], prof.study.band_seeds,
                                     Kept(out / "store" / "kept"))
    check = bending["check"]
    study = run(prof, store, workers, progress, bending["ratio"],
                         {bending["ratio"]: {b: check[b]["nu"] for b in ("disk", "wall")}},
                calibrations=out / CALIBRATIONS, scheduler=scheduler)
    figure(study, out / "variants.png")
    bounce_figure(study, out / "variants_bounce.png")
    return bending, study


# ---------------------------------------------------------------------------------------------
# the report's section


_VARIANT_NAME = H.col("variant", "name", "the one choice changed from the paper's reading")


VARIANT_SETUP = [
    _VARIANT_NAME, H.col("choice", "choice", "which of the paper's open choices it is"),
    H.col("v0/c_wall", "v0_over_c_wall", "its own calibration on e(0) = 0.95 (a "
          "calibration of the speed, nothing else), or, where 0.95 is out of its reach, "
          "the speed of its largest e(0)", 3),
    H.col("95 % interval", "ci_text", "of the calibrated v0/c_wall"),
    H.col("calibrated with", "calibration_disk", "the disk of its calibration: the rigid "
          "disk, or the elastic disk where its check keeps that (the paper's reading: the "
          "stored calibration, section 1's)"),
    H.col("ν2D disk", "nu_disk", "band test, gauge section", 2),
    H.col("ν2D wall", "nu_wall", "band test, gauge section", 2),
    H.col("rms (wall)", "wall_rms", "rms height of the wall's top surface over its "
          "spacing (0 for a row)", 2),
    H.col("contact (R/c)", "contact_time", "normal-impact contact time at the calibrated "
          "speed", 3),
    H.col("wall mode (R/c)", "wall_period", "period of the wall's lowest mode (fixed sides "
          "and bottom)", 3),
    H.col("wall share", "wall_share", "the wall's energy after a normal impact, of the "
          "initial energy", 2),
    H.col_unc("Δe check", "disk_de", "disk_de_se", "e(rigid) − e(elastic) over the first "
              "batch's impacts at every angle (Ψ1 = 0 included), paired by lattice, "
              "mean ± se"),
    H.Col("disk", "the disk its sweep ran with, chosen by the rigid disk's check on its "
          "first batch (§8's criterion), and why",
          lambda q: f"{q['disk']}: {q['disk_why']}")]


def disk_reason(check) -> str:
    """Why a variant's check chose its disk, in a few words (the table's "why")."""
    o = check or {}
    if not o or o.get("de") is None:
        return "no pair valid with both disks"
    internal = o["internal_max"]
    if internal is not None and internal > rigid.INTERNAL_MAX:
        return f"keeps {internal:.0e} of E0 inside (> {rigid.INTERNAL_MAX:g})"
    if o["n"] < rigid.MIN_PAIRS:
        return f"{o['n']} pairs (< {rigid.MIN_PAIRS})"
    nb = "\u00a0"                    # no-break spaces: the narrow column breaks at the comma
    return f"|Δe|{nb}{'≤' if o['within'] else '>'}{nb}{o['bound']:.2g}, {o['n']}{nb}pairs"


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


def section(r):
    vs, bend = r["variants"], r["bending"]
    if not vs:
        return H.section("variants", "2. What the paper's unstated choices do",
                         "<p>Not in this profile.</p>")
    rows = []
    for v in vs:
        q = v.to_dict()
        q["ci_text"] = (f"{v.ci[0]:.4f}–{v.ci[1]:.4f}" if v.calibrated else
                        "unreachable (below)")
        if v.calibrated and not v.calibration_samples:
            q["ci_text"] += " (stored regime, §1)"
        q["mu2_se"], q["mu5_se"], q["cor5_se"] = (v.at("mu_se", 2.0), v.at("mu_se", 5.0),
                                                  v.at("cor_se", 5.0))
        q["gain5"], q["gain5_se"] = v.at("gain", 5.0), v.at("gain_se", 5.0)
        q["n_text"], q["se_text"] = _sample_text(v)
        q["disk_de"], q["disk_de_se"] = v.disk_check.get("de"), v.disk_check.get("de_se")
        q["disk_why"] = disk_reason(v.disk_check)
        rows.append(q)
    failures = "".join(f"<li><b>{v.name}</b> cannot reach e(0) = 0.95: {v.failure}.</li>"
                       for v in vs if v.failure)
    n = max((k for v in vs for k in v.n), default=0)
    psis = sorted({p for v in vs for p in v.psi1})
    return H.section(
        "variants", "2. What the paper's unstated choices do",
        "<p>Each variant changes one choice that the paper leaves open, is calibrated again on "
        "e(0) = 0.95 (each choice moves e(0)), and is then measured at its own speed against "
        f"Ψ1 = {', '.join(f'{p:g}' for p in psis)}, with "
        f"{max(v.calibration_samples for v in vs)} lattices per calibration speed (the paper's "
        "reading keeps the stored calibration of §1, and so §1's lattices). Each angle starts "
        "with a first batch of lattices and gets more, in rounds sized from its sd, until the "
        f"standard error of its mean e is at most {vs[0].se_target:g} or it holds "
        f"{vs[0].max_samples} lattices; the table says which angles met the target, and what "
        "the others would need. The first batch runs with both disks on the same lattices: "
        "where the rigid disk's criterion of §8 admits it for the variant (the elastic disk "
        f"keeps at most {rigid.INTERNAL_MAX:g} of the initial energy inside it, and the paired "
        f"|Δe| is within the larger of 2 se and {rigid.TOLERANCE:g}), every impact of the "
        "variant below is the rigid disk's, the first batch's included; elsewhere the "
        "elastic disk's. A variant is calibrated with the rigid disk; one whose check keeps "
        "the elastic disk is calibrated again with it, and its first batch runs again at that "
        f"speed. Rigid disk: {_disk_list(vs, 'rigid')}; elastic disk: "
        f"{_disk_list(vs, 'elastic')}.</p>",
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
        "normal, gives e ≈ e_α − (1 + e_α) Ψ1 J_t/J_n (the paper's Eq. (1) with no friction in "
        "the tilted frame). The fit e = a + b J_t/J_n over the lattices at each angle (at "
        f"least {stats.MIN_PER_ANGLE}) tests it: a variant follows the bounce if, over its "
        f"angles, the median R² is at least {BOUNCE_R2:g} and the median b is "
        f"within {BOUNCE_SLOPE:.0%} of −(1 + a) Ψ1. There, μ = |J_t|/|J_n| is the "
        "tilt of the contact plane, not sliding friction, and a mean e above e_α is a mean "
        "tilt against the incoming motion (⟨J_t/J_n⟩ < 0), the paper's explanation of e > 1. "
        f"<b>Follow the bounce:</b> {', '.join(follows) or 'none'}. <b>Do not</b>, so e there "
        f"is not the tilt alone: {', '.join(strays) or 'none'}.</p>",
        H.table(rows, BOUNCE, caption="e against the impulse's tilt, at Ψ1 = 2 and 5"),
        H.figure("variants_bounce.png", "Every oblique impact of the study, collapsed: "
                 "(e − e_α)/(1 + e_α) against −Ψ1 J_t/J_n, with e_α each angle's fitted "
                 "intercept. The diagonal (slope 1, not fitted) is a frictionless bounce off "
                 "a tilted plane.")))


def _disk_list(vs, disk):
    return ", ".join(v.name for v in vs if v.disk == disk) or "none"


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
        H.col_unc("FEM chord", "fem_linear", "fem_delta", "the FEM at the bending lattice's "
                  "ν, E and load ± δ, its change on a mesh twice as coarse"),
        H.col("seeds", "seeds", "wall lattices")],
        caption="Quasi-static tilt of the bending wall lattice against the FEM")
        if tilt_rows else "")


def _what_it_would_take(vs):
    """Which choices move e and mu toward the paper, by how much, and whether any variant
    reproduces both claims, from the table's numbers."""
    base = next((v for v in vs if v.id == "paper"), None)
    lines = []
    for v in vs:
        if v is base or base is None:
            continue
        parts = []
        for quantity, label in (("cor", "e(5)"), ("mu", "μ(5)")):
            a, b = v.at(quantity, 5.0), base.at(quantity, 5.0)
            sa, sb = v.at(f"{quantity}_se", 5.0), base.at(f"{quantity}_se", 5.0)
            if a is None or b is None:
                continue
            se = math.hypot(sa or 0.0, sb or 0.0) or None
            z = (a - b) / se if se else None
            # the paper has e > 1 and mu ~ 0.03-0.04 at Psi1 = 5: both above the paper's reading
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
    resonant = [f"{v.name}: {v.contact_time / v.wall_period:.2f}" for v in vs
                if v.contact_time and v.wall_period]
    if resonant:
        lines.append("<li>Normal-impact contact time over the period of the wall's lowest "
                     f"mode ({'; '.join(resonant)}). Near 1, the contact lasts one period of "
                     "the whole wall: the wall rings as a resonator and hands energy back, "
                     "rather than carrying it away as a half-space would.</li>")
    both = [v.name for v in vs if v.calibrated
            and v.exceeds_one_verdict == v.peak_verdict == "reproduced"]
    best = closest(vs)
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
    return ("<p>What each choice does, against the paper's reading at Ψ1 = 5 (difference ± "
            "combined se; independent lattices):</p><ul>" + "".join(lines) + "</ul>" + end)
