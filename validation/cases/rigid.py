"""Where the rigid disk may stand in for the elastic one: paired by lattice seed.

The rigid disk keeps the elastic disk's particles and surface, and the scene's contact law;
only its springs are gone.  Each elastic impact of the report is run again with the rigid disk
on the same lattices: at the calibrated speed (section 1's first ``Profile.cal.pairs`` lattices per
angle, the study's first batch of each variant), at
v0/c_wall = 0.1 and at the literal v0 = 0.1 c (v0/c_wall ~ 1, the literal section's impacts).
The criterion for the rigid disk is the energy the elastic disk keeps inside it after the
impact (its vibrations): the rigid disk cannot store any.  The verdict: the rigid disk may not
be used where the elastic disk keeps more than ``INTERNAL_MAX`` of the initial energy inside it
at some angle; elsewhere it may be used if, over at least ``MIN_PAIRS`` paired impacts, the
mean e difference is within the larger of 2 se and ``TOLERANCE``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from latticeimpact.model.scene import speed_for
from latticeimpact.runs.sweep import outcome

from .. import html as H
from .. import stats
from .common import angle_tasks, psi_of, style

RIGID = (("disk_model", "rigid"),)
TOLERANCE = 0.002
"""|e_rigid - e_elastic| below which the rigid disk is as good as the elastic one for the
report's purposes, whatever the standard error (issue: the larger of 2 se and this)."""
INTERNAL_MAX = 1e-3
"""The elastic disk's internal energy after the impact, over the initial energy, below which
the disk's elasticity can matter for e at most at ~ this level (the rigid disk stores none)."""
MIN_PAIRS = 10
"""Fewer paired impacts than this: no verdict on the rigid disk ("untestable")."""
PSIS_0_1 = (0.0, 2.0, 5.0)


def rigid_twin(task):
    """The same impact with the rigid disk."""
    return dataclasses.replace(task, changes=tuple(sorted(dict(task.changes, **dict(RIGID))
                                                          .items())))


def disk_of(check) -> str:
    """The disk a sweep runs with: ``rigid`` where its check (:func:`analyse_regime`) admits
    the rigid disk (verdict "may be used"), else ``elastic``."""
    return "rigid" if check.overall["verdict"] == "may be used" else "elastic"


def elastic_tasks(profile, calibrated_oblique, literal):
    """``{regime: elastic tasks}``; the calibrated and literal ones are the report's own."""
    v01 = speed_for(profile.preset, 0.1)
    angles = [a for a, p in zip(profile.angles, profile.psis) if p in PSIS_0_1]
    return {"calibrated": list(calibrated_oblique),
            "v0/c_wall = 0.1": angle_tasks(profile, v01, angles, max(profile.samples, 4)),
            "literal v0 = 0.1 c": list(literal)}


@dataclass(frozen=True)
class Pairing:
    """One regime: per Psi1, the paired differences rigid - elastic and the elastic disk's
    internal energy after the impact (a fraction of the initial energy)."""

    regime: str
    v0_over_c_wall: float | None
    psi1: list
    de: list            # mean e_rigid - e_elastic
    de_se: list
    dmu: list
    dmu_se: list
    internal: list      # mean internal energy of the elastic disk after the impact / E0
    n: list
    overall: dict       # over all angles: mean de, its se, n, and whether it is within bounds
    speedup: float | None   # summed elastic wall time / summed rigid wall time


def _pairs(elastic_rows, rigid_rows):
    """Rows of impacts valid with both disks, grouped by Psi1."""
    groups = {}
    for e, r in zip(elastic_rows, rigid_rows):
        if outcome(e) == "valid" and outcome(r) == "valid":
            groups.setdefault(round(psi_of(e["task_angle_deg"]), 6), []).append((e, r))
    return dict(sorted(groups.items()))


def analyse_regime(regime, elastic_rows, rigid_rows) -> Pairing:
    groups = _pairs(elastic_rows, rigid_rows)
    cols = {k: [] for k in ("de", "de_se", "dmu", "dmu_se", "internal", "n")}
    all_de = []
    for pairs in groups.values():
        de = [r["cor"] - e["cor"] for e, r in pairs]
        dmu = [r["mu"] - e["mu"] for e, r in pairs]
        all_de += de
        for key, v in (("de", de), ("dmu", dmu)):
            m, _, se, _ = stats.mean_se(v)
            cols[key].append(m)
            cols[key + "_se"].append(se)
        cols["internal"].append(float(np.mean([e["budget_e_disk_internal"] for e, _ in pairs])))
        cols["n"].append(len(pairs))
    m, _, se, _ = stats.mean_se(all_de)
    bound = max(2.0 * (se or 0.0), TOLERANCE)
    internal = max(cols["internal"], default=None)
    within = m is not None and abs(m) <= bound
    # the elastic disk storing energy rules the rigid one out on its own; otherwise the
    # paired difference decides, given enough pairs
    verdict = ("untestable" if internal is None else
               "may not be used" if internal > INTERNAL_MAX else
               "untestable" if len(all_de) < MIN_PAIRS else
               "may be used" if within else "may not be used")
    overall = {"de": m, "de_se": se, "n": len(all_de), "bound": bound, "within": within,
               "internal_max": internal, "verdict": verdict,
               "max_abs_de": float(np.max(np.abs(all_de))) if all_de else None}
    t_el = sum(e.get("wall_time_s") or 0.0 for e in elastic_rows)
    t_rg = sum(r.get("wall_time_s") or 0.0 for r in rigid_rows)
    v = next((e.get("v0_over_c_wall") for e in elastic_rows if e.get("v0_over_c_wall")), None)
    return Pairing(regime, v, list(groups), **cols, overall=overall,
                   speedup=t_el / t_rg if t_rg > 0 else None)


def analyse(elastic, rows_of) -> list[Pairing]:
    """``elastic``: ``{regime: tasks}``; ``rows_of(tasks)``: their stored rows."""
    return [analyse_regime(k, rows_of(ts), rows_of([rigid_twin(t) for t in ts]))
            for k, ts in elastic.items()]


def _speed_words(speedup) -> str:
    """``2.1× faster`` or ``2.1× slower`` (summed wall times), or ``at an unmeasured speed``."""
    if not speedup:
        return "at an unmeasured speed"
    if speedup >= 1.0:
        return f"{H.num(speedup, 2)}× faster"
    return f"{H.num(1.0 / speedup, 2)}× slower"


def figure(pairings, path):
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    def arr(v):
        return np.array([np.nan if x is None else x for x in v], dtype=float)

    for k, p in enumerate(pairings):
        x = np.asarray(p.psi1) + 0.08 * (k - 1)
        axes[0].errorbar(x, arr(p.de), yerr=arr(p.de_se), fmt="os^"[k % 3] + "-", ms=4,
                         label=f"{p.regime} (v0/c_wall = {p.v0_over_c_wall:.3g})")
        axes[1].semilogy(p.psi1, np.maximum(p.internal, 1e-12), "os^"[k % 3] + "-", ms=4,
                         label=p.regime)
    axes[0].axhline(0.0, color="k", lw=0.8)
    for s in (-1, 1):
        axes[0].axhline(s * TOLERANCE, color="gray", ls=":")
    axes[0].set_xlabel("Ψ1 = tan γ")
    axes[0].set_ylabel("e(rigid) − e(elastic), paired (± se)")
    axes[0].legend()
    axes[1].set_xlabel("Ψ1 = tan γ")
    axes[1].set_ylabel("elastic disk's internal energy after / E0")
    axes[1].legend()
    fig.savefig(path)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
    ps = r["rigid"]
    rows = [{"regime": p.regime, "v": p.v0_over_c_wall, "psi1": q, "de": de, "de_se": se,
             "dmu": dm, "dmu_se": dms, "internal": u, "n": n}
            for p in ps for q, de, se, dm, dms, u, n in
            zip(p.psi1, p.de, p.de_se, p.dmu, p.dmu_se, p.internal, p.n)]
    lines = []
    for p in ps:
        o = p.overall
        if o["de"] is None:
            lines.append(f"<li><b>{p.regime}</b>: no impact valid with both disks.</li>")
            continue
        use = {"untestable": "cannot be judged (too few pairs)"}.get(o["verdict"], o["verdict"])
        lines.append(
            f"<li><b>{p.regime}</b> (v0/c_wall = {H.num(p.v0_over_c_wall, 3)}): over "
            f"{o['n']} paired impacts e<sub>rigid</sub> − e<sub>elastic</sub> = "
            f"{H.unc(o['de'], o['de_se'])} (largest |Δe| {H.num(o['max_abs_de'], 2)}); the "
            f"bound is {H.num(o['bound'], 2)} (the larger of 2 se and {TOLERANCE:g}), "
            f"and the elastic disk keeps at most {H.num(o['internal_max'], 2)} of the initial "
            f"energy inside it (criterion ≤ {INTERNAL_MAX:g}): the rigid disk "
            f"<b>{use}</b> here. It ran {_speed_words(p.speedup)} (summed wall "
            "times).</li>")
    return H.section(
        "rigid", "8. The rigid disk: where the disk needs no elasticity",
        "<p>The rigid disk keeps each lattice's particles and surface and the scene's contact "
        "law, and drops the disk's springs: it moves as one body (docs/conventions.md). Each "
        "impact below ran with both disks on the same lattice.</p>",
        f"<ul>{''.join(lines)}</ul>",
        H.figure("rigid.png", "Left: e(rigid) − e(elastic) per angle, paired by lattice, ± se; "
                 f"dotted: ±{TOLERANCE:g}. Right: the energy the elastic disk keeps as "
                 "vibration after the impact, the criterion: the rigid disk has none."),
        H.table(rows, [
            H.col("regime", "regime", "impact speed"), H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("Δe", "de", "de_se", "e(rigid) − e(elastic), paired, mean ± se"),
            H.col_unc("Δμ", "dmu", "dmu_se", "μ(rigid) − μ(elastic), paired, mean ± se"),
            H.col("internal energy", "internal", "the elastic disk's internal energy after "
                  "the impact, over the initial energy (mean)", 2),
            H.col("n", "n", "impacts valid with both disks")]))
