"""Elastic constants: the lattice band test against the paper's nu, with the FEM protocol bias.

Also answers *why* the lattice's nu differs from the paper's, by scanning the construction
parameter that the paper leaves open (the RSA minimum distance).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import partial

import numpy as np

from fem_reference.band import band_fem
from latticeimpact import preset
from latticeimpact.runs.statics import band_test, body_band
from latticeimpact.runs.sweep import map_jobs

from .. import html as H
from .common import PAPER, style

MIN_DISTANCES = (0.51, 0.6, 0.7, 0.75)


@dataclass(frozen=True)
class ElasticResult:
    """The band tests: each lattice's constants (``lattice``: per body and grips, the mean
    and sd over seeds), the FEM protocol's bias against the aspect, and the RSA scan."""

    lattice: dict
    fem_bias: list
    min_distance_scan: list
    nu_disk: float
    nu_disk_sd: float
    nu_wall: float
    nu_wall_sd: float
    E_disk: float
    E_wall: float
    E_over_ka: float
    paper_nu: float
    paper_nu_sd: float
    nu_ratio_to_paper: float
    bulk_over_shear_needed_for_paper_nu: float
    bulk_over_shear_measured: float

    def to_dict(self):
        return asdict(self)


def analyse(preset_name, seeds) -> ElasticResult:
    scene = preset(preset_name)
    lattice = {f"{body}_{grips}": body_band(scene, body, seeds=seeds, grips=grips)
               for body in ("disk", "wall") for grips in ("clamped", "sliding")}
    nu = lattice["disk_clamped"]["nu_mean"]
    fem = [band_fem(nu, g, float(a)).to_dict() for g in ("clamped", "sliding")
           for a in (1, 2, 4, 8, 20)]
    density = scene.disk.n / (np.pi * scene.disk.radius**2)
    scan = []
    for md in MIN_DISTANCES:
        v = [r.nu_gauge for r in map_jobs(partial(band_test, density, 1.0, min_distance=md,
                                                  grips="sliding"), range(max(3, seeds // 2)))]
        scan.append({"min_distance": md, "nu_mean": float(np.mean(v)),
                     "nu_sd": float(np.std(v, ddof=1)), "seeds": len(v)})
    d, w = lattice["disk_clamped"], lattice["wall_clamped"]
    return ElasticResult(
        lattice=lattice, fem_bias=fem, min_distance_scan=scan,
        nu_disk=d["nu_mean"], nu_disk_sd=d["nu_sd"], nu_wall=w["nu_mean"], nu_wall_sd=w["nu_sd"],
        E_disk=d["E_mean"], E_wall=w["E_mean"], E_over_ka=d["E_mean"] / d["ka"],
        paper_nu=PAPER["nu"], paper_nu_sd=PAPER["nu_sd"],
        nu_ratio_to_paper=d["nu_mean"] / PAPER["nu"],
        bulk_over_shear_needed_for_paper_nu=(1 + PAPER["nu"]) / (1 - PAPER["nu"]),
        bulk_over_shear_measured=(1 + d["nu_mean"]) / (1 - d["nu_mean"]))


BELOW = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.15)}
"""A legend below its panel: the lines run through every corner of these."""


def figure(res, path):
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for grips, mk in (("clamped", "o-"), ("sliding", "s--")):
        rows = [r for r in res.fem_bias if r["grips"] == grips]
        a = [r["aspect"] for r in rows]
        axes[0].semilogx(a, [r["nu_gauge"] / r["nu"] for r in rows], mk, ms=4,
                         label=f"FEM {grips}, gauge")
        axes[0].semilogx(a, [r["nu_average"] / r["nu"] for r in rows], mk, ms=4, alpha=0.5,
                         label=f"FEM {grips}, full length")
    lat = res.lattice["disk_clamped"]
    # every bar of the figure is the se of a mean over the seeds
    axes[0].errorbar([lat["aspect"]], [lat["nu_average_mean"] / lat["nu_mean"]],
                     yerr=[lat["nu_average_sd"] / lat["nu_mean"] / np.sqrt(lat["seeds"])],
                     fmt="k*", ms=9, label=f"lattice clamped, full length / gauge, mean ± se "
                                           f"over {lat['seeds']} seeds")
    axes[0].set_xlabel("aspect ratio L / w")
    axes[0].set_ylabel(r"apparent $\nu$ / true $\nu$")
    axes[0].legend(**BELOW)
    s = res.min_distance_scan
    axes[1].errorbar([q["min_distance"] for q in s], [q["nu_mean"] for q in s],
                     yerr=[q["nu_sd"] / np.sqrt(q["seeds"]) for q in s], fmt="o-", ms=4,
                     label=f"lattice (sliding grips), mean ± se over {s[0]['seeds']} seeds")
    axes[1].axhline(res.paper_nu, color="r", ls=":", label="paper: 0.075")
    axes[1].axhline(1 / 3, color="gray", ls="--", lw=0.8, label="triangular lattice: 1/3")
    axes[1].set_xlabel("RSA minimum distance / mean spacing")
    axes[1].set_ylabel(r"$\nu_{2D}$")
    axes[1].set_ylim(0, 0.4)
    axes[1].legend(**BELOW)
    fig.savefig(path)
    plt.close(fig)


@dataclass(frozen=True)
class AspectScan:
    """Apparent nu against the band's aspect: per lattice (``disk``, ``wall``: mean, se,
    seeds, and the aspect where it crosses the paper's nu with an interval) and the FEM."""

    aspects: list
    paper_nu: float
    disk: dict
    wall: dict
    fem: dict

    def to_dict(self):
        return asdict(self)


def aspect_scan(preset_name, seeds, aspects, nu_true) -> AspectScan:
    """Apparent nu (the whole strip's, clamped grips) against the band's aspect L / w, for
    both lattices over ``seeds`` seeds and for the FEM at the lattice's own ``nu_true``; and
    the aspect at which each falls to the paper's 0.075 (with an interval from mean +- se)."""
    scene = preset(preset_name)
    out = {"aspects": list(aspects), "paper_nu": PAPER["nu"]}
    for body in ("disk", "wall"):
        rows = [body_band(scene, body, seeds=seeds, grips="clamped", aspect=float(a))
                for a in aspects]
        mean = [r["nu_average_mean"] for r in rows]
        se = [r["nu_average_sd"] / np.sqrt(seeds) for r in rows]
        out[body] = {"nu": mean, "se": se, "seeds": seeds,
                     "crossing": _crossing(aspects, mean),
                     "crossing_interval": sorted(c for c in (
                         _crossing(aspects, np.add(mean, se)),
                         _crossing(aspects, np.subtract(mean, se))) if c is not None)}
    fem = [band_fem(nu_true, "clamped", float(a)).nu_average for a in aspects]
    out["fem"] = {"nu": fem, "nu_true": nu_true, "crossing": _crossing(aspects, fem)}
    return AspectScan(**out)


def _crossing(x, y, level=PAPER["nu"]):
    """The first x (log-interpolated) at which y rises through ``level``; None if it does not."""
    for (x0, y0), (x1, y1) in zip(zip(x, y), zip(x[1:], y[1:])):
        if y0 <= level <= y1 and y1 != y0:
            w = (level - y0) / (y1 - y0)
            return float(np.exp(np.log(x0) + w * (np.log(x1) - np.log(x0))))
    return None


def aspect_figure(scan, path):
    plt = style()
    fig, ax = plt.subplots()
    a = scan.aspects
    for body, mk in (("disk", "o-"), ("wall", "s-")):
        b = getattr(scan, body)
        ax.errorbar(a, b["nu"], yerr=b["se"], fmt=mk, ms=4,
                    label=f"{body} lattice, mean ± se over {b['seeds']} seeds")
    ax.plot(a, scan.fem["nu"], "k^--", ms=5, mfc="none",
            label=fr"FEM at the lattice's $\nu$ = {scan.fem['nu_true']:.3f}")
    ax.axhline(scan.paper_nu, color="r", ls=":", label="paper: 0.075")
    ax.set_xscale("log")
    ax.set_xticks(a, [f"{x:g}" for x in a], minor=False)
    ax.minorticks_off()
    ax.set_xlabel("band aspect ratio L / w")
    ax.set_ylabel(r"apparent $\nu$ (whole strip, clamped grips)")
    ax.set_ylim(bottom=0)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
    el, a = r["elastic"], r["aspect_scan"]
    cross = [{"what": k, "at": getattr(a, k)["crossing"],
              "interval": getattr(a, k).get("crossing_interval")} for k in ("disk", "wall", "fem")]
    return H.section(
        "elastic", "4. Elastic constants, and the paper's ν = 0.075",
        f"<p>The band test (clamped grips, aspect 4, gauge section) gives ν<sub>2D</sub> = "
        f"{H.unc(el.nu_disk, el.nu_disk_sd)} (disk lattice, sd over seeds) and "
        f"{H.unc(el.nu_wall, el.nu_wall_sd)} (wall), E<sub>2D</sub> = "
        f"{el.E_over_ka:.3f} k<sub>a</sub>: {el.nu_ratio_to_paper:.1f} times the paper's "
        f"0.075. Central springs on a Delaunay lattice give B/G = "
        f"{el.bulk_over_shear_measured:.2f}; the paper's ν needs "
        f"{el.bulk_over_shear_needed_for_paper_nu:.2f}.</p>",
        H.figure("nu_vs_aspect.png", "A hypothesis about the paper's band: the apparent ν of "
                 "a clamped strip (fit over its whole length) against its aspect ratio, for "
                 "both lattices (mean ± se over the seeds) and the FEM at the lattice's own ν. "
                 "Short, wide bands under-report ν."),
        H.table(cross, [H.col("band", "what", "which body"),
                        H.col("aspect where apparent ν = 0.075", "at", "log-interpolated; – "
                              "if never reached in the scanned range"),
                        H.Col("interval", "from the mean ± se curves", lambda q: "–" if not
                              q["interval"] else "–".join(f"{x:.3g}" for x in q["interval"]))]),
        H.figure("elastic.png", "Left: the FEM band test's bias (apparent ν over true ν) "
                 "against the aspect ratio for both grips, and the lattice's (star, mean ± se over "
                 "the seeds). Right: ν<sub>2D</sub> against the RSA minimum distance (mean ± se "
                 "over the seeds)."))
