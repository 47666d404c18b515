"""The normal-impact regime: e(gamma = 0) against v0/c_wall (physics.md §4)."""

from __future__ import annotations

import numpy as np

from latticeimpact.sweep import Task, sample_seed

from .common import PAPER, aggregate, style


def tasks(profile):
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, 0.0, s),
                 angle_deg=0.0, speed=v, sample=s)
            for v in profile.regime_speeds for s in range(profile.regime_samples)]


def analyse(rows):
    agg = aggregate(rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk", "contact_duration",
                           "penetration_max", "wall_time_s"), by="task_speed")
    pts = [(a["v0_over_c_wall"], a["cor"]) for a in agg if a["cor"] is not None]
    crossing = None
    for (x0, e0), (x1, e1) in zip(pts, pts[1:]):
        lo, hi = sorted((e0, e1))
        if lo <= PAPER["e_normal"] <= hi and e0 != e1:
            crossing = x0 + (PAPER["e_normal"] - e0) * (x1 - x0) / (e1 - e0)
    return {"points": agg, "v0_over_c_wall_at_paper_e": crossing,
            "paper_e_normal": PAPER["e_normal"],
            "e_at_paper_speed": next((a["cor"] for a in agg if a["task_speed"] == PAPER["speed"]),
                                     None)}


def figure(res, path):
    plt = style()
    fig, ax = plt.subplots()
    p = [a for a in res["points"] if a["cor"] is not None]
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_sd"] or 0 for a in p], fmt="o-", ms=4, label="lattice, $\\gamma$ = 0")
    ax.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    if res["v0_over_c_wall_at_paper_e"]:
        ax.axvline(res["v0_over_c_wall_at_paper_e"], color="gray", lw=0.6)
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.set_ylabel(r"$e(\gamma = 0)$")
    ax.set_ylim(0, 1.05)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
