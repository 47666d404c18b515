"""The tilt of the wall's surface under the disk: lattice, FEM, paper's formula and Johnson.

Like is compared with like: the lattice's chord between its contact ends with the FEM's chord,
and the lattice's least-squares line with the FEM's least-squares line over its contact nodes.
Loads cross between the two by the wall lattice's 2D Young's modulus.
"""

from __future__ import annotations

import logging
from dataclasses import asdict, dataclass

import numpy as np

from fem_reference import theory as th
from fem_reference.contact import RESOLUTION, solve_tilt
from latticeimpact import preset
from latticeimpact.model.lattice import rect_lattice
from latticeimpact.runs.statics import lattice_tilt

from .. import html as H

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class QuasiStaticTilt:
    """The quasi-static tilt at one mu: the lattice's (chord and least-squares fit, paired
    with each lattice's own mu = 0 tilt, mean, sd and se over ``seeds``) against the FEM's,
    Johnson's and the paper's formula at the same nu, E and load.  ``fem_delta``: the FEM
    chord's change on a mesh :data:`FEM_COARSE` times as coarse, its error (None in a
    result kept before it was measured)."""

    mu: float
    load_over_E_R: float
    seeds: int
    lattice: float
    lattice_sd: float
    lattice_se: float
    lattice_fit: float
    lattice_fit_se: float
    fem_linear: float
    fem_geometric: float
    fem_fit: float
    johnson: float
    paper_formula: float
    lattice_over_fem: float
    lattice_contact_length: float
    fem_contact_length: float
    fem_delta: float | None = None

    def to_dict(self):
        return asdict(self)

    @classmethod
    def from_dict(cls, d):
        """From :meth:`to_dict`'s dict, or from a kept one written when ``paper_formula`` was
        called ``seed_formula`` (a store of an earlier version reads back the same)."""
        d = dict(d)
        if "seed_formula" in d:
            d["paper_formula"] = d.pop("seed_formula")
        return cls(**d)


MUS = (0.3, 0.6)
"""The quasi-static tilt's friction coefficients."""
FEM_COARSE = 2.0
"""The FEM's static tilt is solved again on a mesh this many times as coarse; the change is
its error, as for the twin's rows: the chord joins the discrete contact ends, and moves
with where the nodes sit about them."""


def quasi_static(preset_name, E_wall, nu, seeds, load=0.3, mus=MUS,
                 options=()) -> list[QuasiStaticTilt]:
    """The wall lattice pressed by a sliding rigid circle, solved statically with the FEM's
    active-set method on the lattice's own stiffness, against the FEM (same nu2D, E2D, load)
    and the theory.  Each seed's tilt at mu > 0 is paired with its own tilt at mu = 0, which
    removes the disorder offset of that lattice.  ``options``: the preset's choices (e.g.
    bond-bending springs), as (name, value) pairs."""
    scene = preset(preset_name, **dict(options))
    w = scene.wall
    out = []
    for mu in mus:
        paired, paired_fit, lengths = [], [], []
        for seed in range(seeds):
            lat = rect_lattice(w.n, w.width, w.height, seed, w.min_distance, w.surface)
            force = load * E_wall                    # an FEM load (E R) as a lattice force
            try:
                kw = dict(k_theta=w.material.k_theta)
                slide = lattice_tilt(lat, w.material.ka, mu, force, **kw)
                still = lattice_tilt(lat, w.material.ka, 0.0, force, **kw)
            except ValueError as exc:                # a wall too coarse for this contact
                log.warning("quasi-static tilt of the %s wall left out (mu = %g, seed %d): %s",
                            scene.name + "".join(f", {k} = {v}" for k, v in options), mu,
                            seed, exc)
                continue
            paired.append(slide.tan_alpha - still.tan_alpha)
            paired_fit.append(slide.tan_alpha_fit - still.tan_alpha_fit)
            lengths.append(slide.contact_length)
        if len(paired) < 2:
            continue
        fem = solve_tilt(nu, mu, load=load, block="paper")
        coarse = solve_tilt(nu, mu, load=load, block="paper",
                            resolution=RESOLUTION / FEM_COARSE)
        seeds_used = len(paired)
        mean, sd = float(np.mean(paired)), float(np.std(paired, ddof=1))
        out.append(QuasiStaticTilt(
            mu=mu, load_over_E_R=load, seeds=seeds_used, lattice=mean, lattice_sd=sd,
            lattice_se=float(sd / np.sqrt(seeds_used)),
            lattice_fit=float(np.mean(paired_fit)),
            lattice_fit_se=float(np.std(paired_fit, ddof=1) / np.sqrt(seeds_used)),
            fem_linear=fem.tan_alpha_linear, fem_geometric=fem.tan_alpha_geometric,
            fem_fit=fem.tan_alpha_fit_linear, johnson=fem.tan_alpha_johnson,
            paper_formula=float(th.tan_alpha_paper(fem.x_a, fem.x_c, mu, nu)),
            lattice_over_fem=mean / fem.tan_alpha_linear,
            lattice_contact_length=float(np.mean(lengths)),
            fem_contact_length=fem.contact_length,
            fem_delta=abs(fem.tan_alpha_linear - coarse.tan_alpha_linear)))
    return out


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
    c = r["calibrated"]
    dyn = c.eq1
    pts = {p: {"tan_alpha": m, "tan_alpha_se": se} for p, m, se in
           zip(c.tilt.psi1, c.tilt.mean, c.tilt.se) if p > 0}
    for way, key in (("paper's formula", "paper"), ("FEM, same load and mu", "fem")):
        for p in dyn.get(way, {}).get("points", []):
            pts.setdefault(p["psi1"], {})[key] = p["tan_alpha"]
    return H.section(
        "tilt", "5. The tilt of the wall under the disk",
        "<p>tan α &gt; 0 turns the normal toward the incoming disk, as the paper assumes. "
        "Continuum elasticity (the FEM, and Johnson's solution) gives tan α &lt; 0: the "
        "contact moves backward under a sliding disk.</p>",
        H.table(r["tilt_quasi_static"], [
            H.col("μ", "mu", "imposed friction"), H.col("seeds", "seeds", "wall lattices"),
            H.col_unc("lattice chord", "lattice", "lattice_se", "chord between the contact "
                      "ends, paired with each lattice's own μ = 0 tilt, mean ± se"),
            H.col_unc("lattice fit", "lattice_fit", "lattice_fit_se", "least-squares line "
                      "through the contact particles, paired likewise"),
            H.col_unc("FEM chord", "fem_linear", "fem_delta", "the FEM's chord at the same ν, "
                      "E and load ± δ, its change on a mesh twice as coarse"),
            H.col("FEM fit", "fem_fit", "the FEM's least-squares line", 3),
            H.col("Johnson", "johnson", "Johnson's sliding cylinder", 3),
            H.col("paper's formula", "paper_formula", "the paper's printed tilt", 3)],
            caption="Quasi-static: the wall lattice and the FEM under the same sliding circle"),
        H.table([dict(v, psi1=k) for k, v in sorted(pts.items())], [
            H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("lattice", "tan_alpha", "tan_alpha_se", "measured lattice tilt at maximum "
                      "force (least-squares line), mean ± se"),
            H.col("FEM", "fem", "the FEM at the same load and μ", 2),
            H.col("paper's formula", "paper", "the paper's formula at the measured contact", 2)],
            caption="Dynamic, at the calibrated speed (lattice tilt at maximum normal force)"))


def fem_chord_tilt(load, mu, nu):
    """The FEM's chord tilt on the paper's wall; None where the small-strain contact does not
    hold (a load past the solver's range), which the tables then mark '–'."""
    try:
        return solve_tilt(nu, mu, load=load, block="paper").tan_alpha_linear
    except ValueError:
        return None
