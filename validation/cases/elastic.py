"""Elastic constants: the lattice band test against the paper's nu, with the FEM protocol bias.

Also answers *why* the lattice's nu differs from the paper's, by scanning the construction
parameter that the seed leaves open (the RSA minimum distance).
"""

from __future__ import annotations

import numpy as np

from fem_reference.band import band_fem
from latticeimpact import preset
from latticeimpact.statics import band_test, body_band

from .common import PAPER, style

MIN_DISTANCES = (0.51, 0.6, 0.7, 0.75)


def analyse(preset_name, seeds):
    scene = preset(preset_name)
    lattice = {f"{body}_{grips}": body_band(scene, body, seeds=seeds, grips=grips)
               for body in ("disk", "wall") for grips in ("clamped", "sliding")}
    nu = lattice["disk_clamped"]["nu_mean"]
    fem = [band_fem(nu, g, float(a)).to_dict() for g in ("clamped", "sliding")
           for a in (1, 2, 4, 8, 20)]
    density = scene.disk.n / (np.pi * scene.disk.radius**2)
    scan = []
    for md in MIN_DISTANCES:
        v = [band_test(density, 1.0, s, min_distance=md, grips="sliding").nu_gauge
             for s in range(max(3, seeds // 2))]
        scan.append({"min_distance": md, "nu_mean": float(np.mean(v)),
                     "nu_sd": float(np.std(v, ddof=1))})
    d = lattice["disk_clamped"]
    return {
        "lattice": lattice, "fem_bias": fem, "min_distance_scan": scan,
        "nu_disk": d["nu_mean"], "nu_disk_sd": d["nu_sd"],
        "nu_wall": lattice["wall_clamped"]["nu_mean"],
        "nu_wall_sd": lattice["wall_clamped"]["nu_sd"],
        "E_disk": d["E_mean"], "E_wall": lattice["wall_clamped"]["E_mean"],
        "E_over_ka": d["E_mean"] / d["ka"],
        "paper_nu": PAPER["nu"], "paper_nu_sd": PAPER["nu_sd"],
        "nu_ratio_to_paper": d["nu_mean"] / PAPER["nu"],
        "bulk_over_shear_needed_for_paper_nu": (1 + PAPER["nu"]) / (1 - PAPER["nu"]),
        "bulk_over_shear_measured": (1 + d["nu_mean"]) / (1 - d["nu_mean"]),
    }


def figure(res, path):
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for grips, mk in (("clamped", "o-"), ("sliding", "s--")):
        rows = [r for r in res["fem_bias"] if r["grips"] == grips]
        a = [r["aspect"] for r in rows]
        axes[0].semilogx(a, [r["nu_gauge"] / r["nu"] for r in rows], mk, ms=4,
                         label=f"FEM {grips}, gauge")
        axes[0].semilogx(a, [r["nu_average"] / r["nu"] for r in rows], mk, ms=4, alpha=0.5,
                         label=f"FEM {grips}, full length")
    lat = res["lattice"]["disk_clamped"]
    axes[0].errorbar([lat["aspect"]], [lat["nu_average_mean"] / lat["nu_mean"]],
                     yerr=[lat["nu_average_sd"] / lat["nu_mean"]], fmt="k*", ms=9,
                     label="lattice clamped, full length / gauge")
    axes[0].set_xlabel("aspect ratio L / w")
    axes[0].set_ylabel(r"apparent $\nu$ / true $\nu$")
    axes[0].legend()
    s = res["min_distance_scan"]
    axes[1].errorbar([q["min_distance"] for q in s], [q["nu_mean"] for q in s],
                     yerr=[q["nu_sd"] for q in s], fmt="o-", ms=4, label="lattice (sliding grips)")
    axes[1].axhline(res["paper_nu"], color="r", ls=":", label="paper: 0.075")
    axes[1].axhline(1 / 3, color="gray", ls="--", lw=0.8, label="triangular lattice: 1/3")
    axes[1].set_xlabel("RSA minimum distance / mean spacing")
    axes[1].set_ylabel(r"$\nu_{2D}$")
    axes[1].set_ylim(0, 0.4)
    axes[1].legend()
    fig.savefig(path)
    plt.close(fig)
