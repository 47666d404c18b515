"""Shared pieces of the validation cases: task lists, aggregation and plotting style."""

from __future__ import annotations

import math

import numpy as np

from latticeimpact.sweep import Task, outcome_counts, sample_seed

PAPER = {
    "nu": 0.075, "nu_sd": 0.0011, "e_normal": 0.95, "zeta": 0.317, "eta_rho": 0.0416,
    "psi_peak": 5.0, "speed": 0.1,
}
"""The seed paper's reported numbers (physics.md §1)."""

EDGE_MARGIN_MIN = 1.0
"""An impact whose contact came closer than this (R) to the wall's fixed sides measures the
wall's edge, not the impact: such rows are counted and flagged, and left out of the claims."""


def angle_tasks(profile, speed, angles=None, samples=None):
    """One task per (angle, sample) of the profile's preset at ``speed``."""
    angles = profile.angles if angles is None else angles
    samples = profile.samples if samples is None else samples
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, a, s),
                 angle_deg=a, speed=speed, sample=s)
            for a in angles for s in range(samples)]


def valid(row) -> bool:
    """A finished impact whose contact stayed away from the wall's fixed sides."""
    return (row.get("status") == "ok" and row.get("separated")
            and row.get("edge_margin") is not None and row["edge_margin"] >= EDGE_MARGIN_MIN)


def aggregate(rows, fields, by="task_angle_deg"):
    """Per value of ``by``: mean, sd and count of each field over the valid rows, plus the
    number of rows that were not valid (and why)."""
    groups = {}
    for row in rows:
        groups.setdefault(row[by], []).append(row)
    out = []
    for key in sorted(groups):
        g = groups[key]
        ok = [r for r in g if valid(r)]
        entry = {by: key, "count": len(ok), "total": len(g),
                 "edge_limited": sum(1 for r in g if r.get("status") == "ok"
                                     and r.get("separated") and not valid(r)),
                 **outcome_counts(g)}
        for f in fields:
            vals = np.array([r[f] for r in ok if r.get(f) is not None], dtype=float)
            entry[f] = float(vals.mean()) if len(vals) else None
            entry[f + "_sd"] = float(vals.std(ddof=1)) if len(vals) > 1 else None
        out.append(entry)
    return out


def psi_of(angle_deg):
    return math.tan(math.radians(angle_deg))


def style():
    """Matplotlib settings for paper-like figures."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "figure.figsize": (5.6, 4.0), "figure.dpi": 110, "font.size": 10,
        "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8, "legend.frameon": False,
        "errorbar.capsize": 2.5, "savefig.bbox": "tight",
    })
    return plt
