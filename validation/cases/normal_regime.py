"""The normal-impact regime: e(gamma = 0) against v0/c_wall (docs/conventions.md)."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from latticeimpact.sweep import Task, aggregate, sample_seed

from .common import PAPER, style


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


@dataclass(frozen=True)
class NormalRegime:
    """e(0) against the speed (``points``, one aggregate row per speed) and against
    k_wall/k_disk at the paper's speed (``stiffness``).  The speed at e(0) = 0.95 is
    :mod:`latticeimpact.calibrate`'s."""

    points: list
    stiffness: list

    def to_dict(self):
        return asdict(self)


def analyse(rows, stiffness_rows) -> NormalRegime:
    return NormalRegime(
        points=aggregate(rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                "contact_duration", "penetration_max", "wall_time_s"),
                         by="task_speed"),
        stiffness=aggregate(stiffness_rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                             "penetration_max", "contact_duration"),
                            by="k_wall_over_k_disk"))


def figure(res: NormalRegime, path, calibration=None):
    """e(0) against v0/c_wall (and k_wall/k_disk); ``calibration = (v, (lo, hi))`` marks
    the calibrated speed and its interval."""
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    ax = axes[0]
    p = [a for a in res.points if a["cor"] is not None]
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_se"] or 0 for a in p], fmt="o-", ms=4,
                label="lattice, $\\gamma$ = 0, speed varied, mean ± se")
    if res.stiffness:
        q = [a for a in res.stiffness if a["cor"] is not None]
        ax.errorbar([a["v0_over_c_wall"] for a in q], [a["cor"] for a in q],
                    yerr=[a["cor_se"] or 0 for a in q], fmt="s--", ms=4,
                    label="lattice, $v_0$ = 0.1 c, $k_{wall}$ varied, mean ± se")
        axes[1].errorbar([a["k_wall_over_k_disk"] for a in q], [a["cor"] for a in q],
                         yerr=[a["cor_se"] or 0 for a in q], fmt="s-", ms=4,
                         label="lattice, $\\gamma$ = 0, $v_0$ = 0.1 c, mean ± se")
    axes[1].axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    axes[1].axvline(1e-2, color="gray", lw=0.6, ls="--", label="seed's ratio")
    axes[1].set_xscale("log")
    axes[1].set_xlabel(r"$k_{wall} / k_{disk}$")
    axes[1].set_ylabel(r"$e(\gamma = 0)$")
    axes[1].set_ylim(0, 1.05)
    axes[1].legend()
    ax.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    if calibration is not None:
        v, (lo, hi) = calibration
        ax.axvspan(lo, hi, color="C3", alpha=0.2, lw=0)
        ax.axvline(v, color="C3", lw=0.8, label=f"calibrated: $v_0/c_{{wall}}$ = {v:.3g}")
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.set_ylabel(r"$e(\gamma = 0)$")
    ax.set_ylim(0, 1.05)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
