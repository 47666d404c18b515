"""The normal-impact regime: e(gamma = 0) against v0/c_wall (docs/conventions.md).

Its speeds run the same ``regime_samples`` lattices at every speed (those of section 1's
Psi1 = 0).  Section 1's normal controls run e(0) at speeds ``v0 cos(gamma)`` too, but each on
its own angle's lattices: where the two meet in speed, the meetings run each set of lattices at
the other's speed, so that a difference between them splits into the speed's part and the
lattices' part (:func:`meetings`, :func:`analyse_meetings`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from latticeimpact.runs.sweep import Task, aggregate, outcome, sample_seed

from .. import stats
from .common import PAPER, psi_of, style


def tasks(profile):
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, 0.0, s),
                 angle_deg=0.0, speed=v, sample=s)
            for v in profile.regime_speeds for s in range(profile.regime_samples)]


def stiffness_tasks(profile):
    """e(0) against k_wall/k_disk at the paper's speed (the seed's ratio is 1e-2)."""
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, 0.0, s),
                 angle_deg=0.0, speed=PAPER["speed"], sample=s,
                 changes=(() if r == 1e-2 else (("wall_ratio", r),)))
            for r in profile.wall_ratios for s in range(profile.regime_samples)]


SETS = ("table", "control")
"""The two sets of lattices at a meeting: this section's, and one angle's normal controls."""


def meetings(profile, oblique, control):
    """Where this section's speeds meet section 1's normal controls (``oblique[i]``'s control
    is ``control[i]``): for each speed of the section inside the controls' range, the control
    speed nearest it (in log speed), and the tasks of the four cells, ``(lattices, speed)``
    for lattices and speed each of ``SETS``.  The controls of Psi1 = 0 are left out: their
    lattices are this section's."""
    table = tasks(profile)
    seeds = {t.seed for t in table}
    by_angle = {}
    for o, c in zip(oblique, control):
        by_angle.setdefault(o.angle_deg, []).append(c)
    by_angle = {a: cs for a, cs in by_angle.items() if not seeds & {c.seed for c in cs}}
    if not by_angle:
        return []
    speed = {a: cs[0].speed for a, cs in by_angle.items()}
    lo, hi = min(speed.values()), max(speed.values())
    out = []
    for u in profile.regime_speeds:
        if not lo <= u <= hi:
            continue
        a = min(speed, key=lambda a: abs(math.log(speed[a] / u)))
        own = [t for t in table if t.speed == u]
        out.append({"psi1": round(psi_of(a), 6), "speeds": {"table": u, "control": speed[a]},
                    "cells": {("table", "table"): own,
                              ("table", "control"): [replace(t, speed=speed[a]) for t in own],
                              ("control", "control"): by_angle[a],
                              ("control", "table"): [replace(c, speed=u)
                                                     for c in by_angle[a]]}})
    return out


def meeting_tasks(found):
    """The meetings' new impacts: each set of lattices at the other set's speed."""
    return [t for m in found for k in (("table", "control"), ("control", "table"))
            for t in m["cells"][k]]


def analyse_meetings(found, rows_of):
    """Per meeting: each set's e(0) at both speeds, the speed's part (paired by lattice,
    e at the table's speed minus e at the control's) and the lattices' part (the table's
    lattices minus the control's, at each speed, independent samples)."""
    out = []
    for m in found:
        rows = {k: rows_of(ts) for k, ts in m["cells"].items()}
        cor = {k: [r["cor"] if outcome(r) == "valid" else None for r in rs]
               for k, rs in rows.items()}
        speed = {s: float(np.mean([r["v0_over_c_wall"] for r in rows[(s, s)]
                                   if r.get("v0_over_c_wall") is not None])) for s in SETS}
        sets = []
        for lat in SETS:
            paired = [a - b for a, b in zip(cor[(lat, "table")], cor[(lat, "control")])
                      if a is not None and b is not None]
            q = {"lattices": lat, "lattices_n": len(rows[(lat, lat)]),
                 "seeds": [t.seed for t in m["cells"][(lat, lat)]]}
            for at in SETS:
                q[f"cor_at_{at}"], q[f"sd_at_{at}"], q[f"se_at_{at}"], q[f"n_at_{at}"] = \
                    stats.mean_se(cor[(lat, at)])
            q["speed_part"], _, q["speed_part_se"], q["speed_part_n"] = stats.mean_se(paired)
            sets.append(q)
        lattice_part = {}
        for at in SETS:
            a, b = (next(q for q in sets if q["lattices"] == lat) for lat in SETS)
            d = (a[f"cor_at_{at}"] - b[f"cor_at_{at}"]
                 if a[f"cor_at_{at}"] is not None and b[f"cor_at_{at}"] is not None else None)
            ses = (a[f"se_at_{at}"], b[f"se_at_{at}"])
            lattice_part[at] = {"difference": d, "se": math.hypot(*ses) if d is not None and
                                None not in ses else None}
        out.append({"psi1": m["psi1"], "speed": m["speeds"], "v0_over_c_wall": speed,
                    "sets": sets, "lattice_part": lattice_part})
    return out


@dataclass(frozen=True)
class NormalRegime:
    """e(0) against the speed (``points``, one aggregate row per speed) and against
    k_wall/k_disk at the paper's speed (``stiffness``); where the speeds meet section 1's
    normal controls, the cross-runs (``meetings``, :func:`analyse_meetings`).  The speed at
    e(0) = 0.95 is :mod:`latticeimpact.runs.calibrate`'s."""

    points: list
    stiffness: list
    meetings: list = field(default_factory=list)
    shared_with_psi0: int = 0      # of its lattices, how many are section 1's at Psi1 = 0

    def to_dict(self):
        return asdict(self)


def analyse(rows, stiffness_rows, meeting_results=(), shared_with_psi0=0) -> NormalRegime:
    return NormalRegime(
        points=aggregate(rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                "contact_duration", "penetration_max", "wall_time_s"),
                         by="task_speed"),
        stiffness=aggregate(stiffness_rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                             "penetration_max", "contact_duration"),
                            by="k_wall_over_k_disk"),
        meetings=list(meeting_results), shared_with_psi0=shared_with_psi0)


BELOW = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.16), "ncol": 1}
"""Each panel's legend below it, clear of its data and lines."""


def figure(res: NormalRegime, path, calibration=None, controls=None):
    """e(0) against v0/c_wall (and k_wall/k_disk); ``calibration = (v, (lo, hi))`` marks
    the calibrated speed and its interval.  With ``controls`` (section 1's normal controls:
    rows of ``psi1``, ``v0_over_c_wall``, ``cor``, ``cor_se``), a third panel below shows the
    slow end: this section's lattices, the controls', and the meetings' cross-runs."""
    plt = style()
    slow = bool(controls)
    fig = plt.figure(figsize=(8.8, 9.4 if slow else 4.6))
    grid = fig.add_gridspec(2 if slow else 1, 2)
    ax, ax_k = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    p = [a for a in res.points if a["cor"] is not None]
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_se"] or 0 for a in p], fmt="o-", ms=4,
                label="γ = 0, speed varied, mean ± se")
    if res.stiffness:
        q = [a for a in res.stiffness if a["cor"] is not None]
        ax.errorbar([a["v0_over_c_wall"] for a in q], [a["cor"] for a in q],
                    yerr=[a["cor_se"] or 0 for a in q], fmt="s--", ms=4,
                    label="$v_0$ = 0.1 c, $k_{wall}$ varied, mean ± se")
        ax_k.errorbar([a["k_wall_over_k_disk"] for a in q], [a["cor"] for a in q],
                      yerr=[a["cor_se"] or 0 for a in q], fmt="s-", ms=4,
                      label="γ = 0, $v_0$ = 0.1 c, mean ± se")
    ax_k.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    ax_k.axvline(1e-2, color="gray", lw=0.6, ls="--", label="seed's ratio")
    ratios = {a["k_wall_over_k_disk"] for a in res.stiffness if a["cor"] is not None} | {1e-2}
    if len(ratios) == 1:                   # one ratio (the smoke profile): a decade around it
        ax_k.set_xlim(min(ratios) / 3, min(ratios) * 3)
    ax_k.set_xscale("log")
    ax_k.set_xlabel(r"$k_{wall} / k_{disk}$")
    for a_ in (ax, ax_k):
        a_.set_ylabel(r"$e(\gamma = 0)$")
        a_.set_ylim(0, 1.05)
    ax_k.legend(**BELOW)
    ax.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    if calibration is not None:
        v, (lo, hi) = calibration
        ax.axvspan(lo, hi, color="C3", alpha=0.2, lw=0)
        ax.axvline(v, color="C3", lw=0.8, label=f"calibrated: $v_0/c_{{wall}}$ = {v:.3g}")
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.legend(**BELOW)
    if slow:
        _slow_panel(fig.add_subplot(grid[1, :]), res, controls, calibration)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _slow_panel(ax, res, controls, calibration):
    """The slow end: this section's lattices (the same at every speed, blue) against section
    1's controls (each speed its own angle's lattices, green), and each meeting's cross-runs
    (open marks: a set of lattices at the other set's speed)."""
    c = [q for q in controls if q["cor"] is not None]
    vmin, vmax = min(q["v0_over_c_wall"] for q in c), max(q["v0_over_c_wall"] for q in c)
    p = [a for a in res.points if a["cor"] is not None
         and vmin / 1.5 <= a["v0_over_c_wall"] <= vmax * 1.5]
    n_table = max((a["count"] for a in p), default=0)
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_se"] or 0 for a in p], fmt="o-", ms=5, color="C0",
                label=f"this section: the same {n_table} lattices at every speed, mean ± se")
    ax.errorbar([q["v0_over_c_wall"] for q in c], [q["cor"] for q in c],
                yerr=[q["cor_se"] or 0 for q in c], fmt="s-", ms=4, lw=0.8, color="C2",
                label="§1's normal controls: each speed its own angle's "
                      f"{max(q['n'] for q in c)} lattices, mean ± se")
    for k, m in enumerate(res.meetings):
        v = m["v0_over_c_wall"]
        for q, colour, mk in zip(m["sets"], ("C0", "C2"), ("o", "s")):
            other = "control" if q["lattices"] == "table" else "table"
            if q[f"cor_at_{other}"] is None:
                continue
            label = ("meeting: this section's lattices at the controls' speed"
                     if q["lattices"] == "table" else
                     "meeting: the controls' lattices at this section's speed")
            ax.errorbar([v[other]], [q[f"cor_at_{other}"]], yerr=[q[f"se_at_{other}"] or 0],
                        fmt=mk, ms=8, mfc="none", color=colour, mew=1.4,
                        label=None if k else label)
    ax.axhline(PAPER["e_normal"], color="gray", ls=":")
    if calibration is not None:
        v, (lo, hi) = calibration
        ax.axvspan(lo, hi, color="C3", alpha=0.2, lw=0)
        ax.axvline(v, color="C3", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.set_ylabel(r"$e(\gamma = 0)$")
    ax.set_title("the slow end")
    ax.legend(**dict(BELOW, ncol=2, bbox_to_anchor=(0.5, -0.14)))
