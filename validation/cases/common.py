"""Shared pieces of the validation cases: task lists, aggregation and plotting style."""

from __future__ import annotations

import math


from latticeimpact.runs.sweep import Task, sample_seed

PAPER = {
    "nu": 0.075, "nu_sd": 0.0011, "e_normal": 0.95, "zeta": 0.317, "eta_rho": 0.0416,
    "psi_peak": 5.0, "speed": 0.1,
}
"""The paper's reported numbers (docs/conventions.md)."""

def angle_tasks(profile, speed, angles=None, samples=None):
    """One task per (angle, sample) of the profile's preset at ``speed``."""
    angles = profile.angles if angles is None else angles
    samples = profile.samples if samples is None else samples
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, a, s),
                 angle_deg=a, speed=speed, sample=s)
            for a in angles for s in range(samples)]


def psi_of(angle_deg):
    return math.tan(math.radians(angle_deg))


def style():
    """Matplotlib settings for paper-like figures, on the Agg backend."""
    # imported here: the backend must be chosen before pyplot is first imported, and the
    # cases that never draw (tests, python -m validation.twin) never load matplotlib
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "figure.figsize": (5.6, 4.0), "figure.dpi": 110, "font.size": 10,
        "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8, "legend.frameon": False,
        "errorbar.capsize": 2.5, "savefig.bbox": "tight",
    })
    return plt
