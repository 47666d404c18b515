"""The continuum twin with Coulomb friction, and the paper's Eq. (1) on the continuum impact.

At each angle and friction coefficient mu_c, the FEM twin (:func:`.twin.twin_impacts`)
runs the oblique impact and its own normal control at ``v0 cos(gamma)`` with the same mu_c, on
the rigid disk or the elastic one.  A row (:func:`friction_rows`) holds what the lattice's
rows hold (e, mu, spin, the contact ends at the peak and the surface's tilt there), the gain
over the control, and Eq. (1) evaluated with the FEM impact's own x_a, x_c and mu, with
e^alpha the control's e and three tilts: the paper's formula, Johnson's sliding cylinder in
plane stress, and the FEM's own surface under the disk.

The FEM is deterministic; what it gets wrong is its mesh.  Each row therefore runs twice, at
the section's h and at :data:`COARSE_FACTOR` times it, and ``delta`` (the two's difference)
stands for the standard error of every verdict on the rows (:func:`tests`).
"""

from __future__ import annotations

import math

from fem_reference import theory as th
from latticeimpact.runs.sweep import map_jobs

from .. import stats
from .twin import twin_impacts

FRICTION_LEVELS = ("lattice", 0.1, 0.3)
"""The twin's Coulomb coefficients: the lattice's own J_t/J_n at each angle, and two fixed."""
COARSE_FACTOR = 2.0
"""Each row also runs at this multiple of its h: the difference is its discretisation error."""
ELASTIC_H_FACTOR = 2.0
"""In the report, the elastic disk's rows run at this multiple of the section's h (its step is
about 17 times the rigid disk's shorter, its own stiffness); at most R/10."""
H_MAX = 0.1
EQ1_TILTS = ("paper", "johnson", "surface")
"""The tilts Eq. (1) is given: the paper's formula, Johnson's, and the FEM surface's own."""
MEASURES = ("cor", "control", "gain", "mu", "mu_contact", "spin", "x_a", "x_c",
            "tan_alpha_surface", "tan_alpha_chord", "tan_alpha_paper", "tan_alpha_johnson",
            *(f"eq1_{t}" for t in EQ1_TILTS), *(f"residual_{t}" for t in EQ1_TILTS))


def mesh_sizes(h: float) -> tuple:
    """A row's fine and coarse mesh sizes at ``h``: ``h`` and :data:`COARSE_FACTOR` ``h``,
    the coarse one at most :data:`H_MAX` (so that the two are one mesh at ``h = H_MAX``)."""
    return h, min(COARSE_FACTOR * h, H_MAX)


def section_h(h: float, disk: str) -> float:
    """The mesh size of ``disk``'s rows in a section at ``h``: :data:`ELASTIC_H_FACTOR` times
    coarser for the elastic disk, at most :data:`H_MAX`."""
    return min(h * (ELASTIC_H_FACTOR if disk == "elastic" else 1.0), H_MAX)


def measure(oblique, control, psi1, nu) -> dict:
    """One mesh's observables of a row: the impact, its control, and Eq. (1) on them."""
    if oblique.cor is None or control.cor is None or oblique.x_a is None:
        return {k: None for k in MEASURES}
    mu, x_a, x_c = oblique.mu, oblique.x_a, oblique.x_c
    tilts = {"paper": float(th.tan_alpha_paper(x_a, x_c, mu, nu)),
             "johnson": float(th.tan_alpha_johnson(x_a, x_c, mu, th.beta_plane_stress(nu))),
             "surface": oblique.tan_alpha_surface}
    out = {"cor": oblique.cor, "control": control.cor, "gain": oblique.cor - control.cor,
           "mu": mu, "mu_contact": oblique.mu_contact, "spin": oblique.spin_after,
           "x_a": x_a, "x_c": x_c, "tan_alpha_surface": oblique.tan_alpha_surface,
           "tan_alpha_chord": oblique.tan_alpha_chord, "tan_alpha_paper": tilts["paper"],
           "tan_alpha_johnson": tilts["johnson"]}
    for name, tilt in tilts.items():
        eq1 = float(th.cor_paper(psi1, control.cor, mu, tilt)) if tilt is not None else None
        out[f"eq1_{name}"] = eq1
        out[f"residual_{name}"] = oblique.cor - eq1 if eq1 is not None else None
    return out


def friction_rows(material, speed: float, psis, mu_lattice: dict, disk: str, h: float,
                  levels=FRICTION_LEVELS, workers: int = 1, store=None) -> list:
    """The twin's rows at ``speed`` (c) for each ``Psi1 > 0`` of ``psis`` and each level of
    ``levels`` (``"lattice"``: ``mu_lattice[psi1]``, the lattice's J_t/J_n there, skipped
    where absent; or a number), on ``disk``, over ``workers`` processes.  Each row:
    ``level``, ``friction`` (the mu_c used), ``psi1``, ``disk``, ``h``, ``h_coarse``, every
    name of :data:`MEASURES` at ``h`` and its ``delta_<name>`` (the difference to the coarse
    mesh; None where the two meshes are one), ``warnings`` and ``wall_time_s``.  ``store``:
    a folder that keeps the FEM impacts for a rerun (:func:`.twin.twin_impacts`)."""
    return map_jobs(row, row_jobs(material, speed, psis, mu_lattice, disk, h, levels, store),
                   workers)


def row_jobs(material, speed, psis, mu_lattice, disk, h, levels=FRICTION_LEVELS,
             store=None) -> list:
    """:func:`friction_rows`' jobs, one per row, for :func:`row` (so that several sets of
    rows can share one pool)."""
    return [(material, speed, level, mu, p, disk, h, store)
            for level in levels for p in psis if p > 0
            for mu in [mu_lattice.get(p) if level == "lattice" else float(level)]
            if mu is not None]


def row(job) -> dict:
    """One row of :func:`friction_rows` from its job (:func:`row_jobs`)."""
    material, speed, level, mu, p, disk, h, store = job
    fine, coarse = mesh_sizes(h)
    runs, seconds, warnings = {}, 0.0, set()
    for hh in dict.fromkeys((fine, coarse)):
        a = twin_impacts(material, speed, [p], friction=mu, disk=disk, h=hh, store=store)[0]
        b = twin_impacts(material, speed / math.hypot(1.0, p), [0.0], friction=mu, disk=disk,
                         h=hh, store=store)[0]
        runs[hh] = measure(a, b, p, material.nu)
        seconds += a.wall_time_s + b.wall_time_s
        if hh == fine:
            warnings |= set(a.warnings) | set(b.warnings)
    row = {"level": level, "friction": mu, "psi1": p, "disk": disk, "h": fine,
           "h_coarse": coarse, **runs[fine], "warnings": sorted(warnings),
           "wall_time_s": seconds}
    for k in MEASURES:
        f, c = runs[fine][k], runs[coarse][k]
        row[f"delta_{k}"] = (abs(f - c) if coarse != fine and f is not None and c is not None
                             else None)
    return row


def _testable(rows, key):
    return bool(rows) and all(r[key] is not None and r[f"delta_{key}"] for r in rows)


def tests(rows) -> dict:
    """The verdicts on the rows (all speeds and disks together), with ``delta`` as the se:

    - ``gain``: does Coulomb friction give an oblique gain in the continuum?  The rows whose
      gain over the control exceeds ``2 delta`` (and those whose e exceeds 1 by
      ``2 delta``);
    - ``eq1``: does Eq. (1) predict the FEM's e?  Per tilt, the mean of ``(residual /
      delta)^2`` against :data:`validation.stats.CHI2_MAX` (as for the lattice), and the
      rms residual; and the FEM surface's own tilt against the two formulas' (how often the
      signs agree, and the rms difference).
    """
    positive = [r for r in rows if r["gain"] is not None and r["delta_gain"]
                and r["gain"] > 2 * r["delta_gain"]]
    above = [r for r in rows if r["cor"] is not None and r["delta_cor"]
             and r["cor"] - 1.0 > 2 * r["delta_cor"]]

    def where(rs):
        return [{"disk": r["disk"], "regime": r.get("regime"), "level": r["level"],
                 "psi1": r["psi1"], "value": r["gain"], "cor": r["cor"],
                 "delta": r["delta_gain"]} for r in rs]

    gain = stats.Test(
        "per row (disk, speed, mu_c, Psi1), the gain e - e_control against 2 delta, delta the "
        "difference between the row's two meshes", "rows with a gain > 2 delta",
        float(len(positive)), len(rows), testable=_testable(rows, "gain"),
        detail={"gain_at": where(positive), "exceeds_one_at": where(above),
                "largest": max((r["gain"] for r in rows if r["gain"] is not None),
                               default=None),
                "largest_cor": max((r["cor"] for r in rows if r["cor"] is not None),
                                   default=None),
                "needed": "rows on two distinct meshes"})
    fits = {}
    for t in EQ1_TILTS:
        key = f"residual_{t}"
        ok = [r for r in rows if r[key] is not None and r[f"delta_{key}"]]
        chi2 = (sum((r[key] / r[f"delta_{key}"]) ** 2 for r in ok) / len(ok)) if ok else None
        rms = math.sqrt(sum(r[key] ** 2 for r in ok) / len(ok)) if ok else None
        fits[t] = {"n": len(ok), "reduced_chi2": chi2, "rms_residual": rms,
                   "follows": chi2 is not None and chi2 <= stats.CHI2_MAX}
    tilt = {}
    for t in ("paper", "johnson"):
        pairs = [(r["tan_alpha_surface"], r[f"tan_alpha_{t}"]) for r in rows
                 if r["tan_alpha_surface"] is not None and r[f"tan_alpha_{t}"] is not None]
        tilt[t] = {"n": len(pairs),
                   "same_sign": sum(1 for a, b in pairs if a * b > 0),
                   "rms_difference": (math.sqrt(sum((a - b) ** 2 for a, b in pairs)
                                                / len(pairs)) if pairs else None),
                   "rms_surface": (math.sqrt(sum(a * a for a, _ in pairs) / len(pairs))
                                   if pairs else None)}
    best = min((t for t in fits if fits[t]["reduced_chi2"] is not None),
               key=lambda t: fits[t]["reduced_chi2"], default=None)
    eq1 = stats.Test(
        "per tilt reading, the mean of ((e_FEM - Eq. (1)) / delta)^2 over the rows, e^alpha "
        "the control's e; it follows where this is at most "
        f"{stats.CHI2_MAX:g}", "readings that follow", float(sum(f["follows"] for f in
                                                                  fits.values())),
        len(rows), testable=_testable(rows, "residual_paper"),
        detail={"fits": fits, "closest": best, "tilt": tilt,
                "needed": "rows on two distinct meshes"})
    return {"gain": gain, "eq1": eq1}
