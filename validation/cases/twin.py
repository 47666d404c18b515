"""The continuum twin of a lattice scene: its material and its FEM impacts.

The twin (:func:`twin_material`) takes from a lattice scene only what a continuum has: the
wall's geometry, its own measured 2D modulus and Poisson ratio (the band test of its wall
lattice, :func:`latticeimpact.runs.statics.body_band`), the wall's areal density (its
particles' mass over its area), the disk's mass and moment of inertia (its particles', about
their centre of mass), and the disk's own 2D modulus and Poisson ratio, measured by the same
band test on a band of the disk's lattice (its density, spacing and springs), and its areal
density ``M / (pi R^2)``.  :func:`twin_impacts` then runs
:func:`fem_reference.dynamics.impact` at the lattice's speed and angles, frictionless or with
Coulomb friction, with a rigid disk (M, I) or an elastic one (M, disk E, disk nu; its I is
its own, ``M R^2 / 2``).

Units are the lattice's (R, m, c): E2D in m c^2 / R^2, rho in m / R^2, the disk's mass in m
and its inertia in m R^2, the speed in c.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, fields

import numpy as np

from fem_reference.dynamics import DiskSpec, FemImpact, FemNumerics, ShotSpec, WallSpec
from fem_reference.dynamics import impact as fem_impact
from fem_reference.dynamics import plan as fem_plan
from latticeimpact.model.scene import preset
from latticeimpact.model.system import build_system
from latticeimpact.runs.statics import body_band, check_band_seeds, plan_band
from latticeimpact.runs.sweep import Store, map_jobs

BAND_SEEDS = 4
"""Band tests per twin: the wall's E2D and nu2D are means over this many lattices."""
INERTIA_SEEDS = 4
"""Disk lattices over which the twin's mass and moment of inertia are averaged."""


@dataclass(frozen=True)
class TwinMaterial:
    """What the continuum twin of a lattice scene is made of (the lattice's units)."""

    preset: str
    refine: int
    E: float
    E_sd: float
    nu: float
    nu_sd: float
    rho: float
    disk_mass: float
    disk_inertia: float
    width: float
    height: float
    radius: float
    band_seeds: int
    spacing_wall: float
    disk_E: float
    disk_E_sd: float
    disk_nu: float
    disk_nu_sd: float
    disk_rho: float

    @property
    def c_longitudinal(self) -> float:
        """The plane-stress P-wave speed ``sqrt(E / (rho (1 - nu^2)))``, in c."""
        return float(np.sqrt(self.E / (self.rho * (1.0 - self.nu**2))))

    def to_dict(self) -> dict:
        return {**asdict(self), "c_longitudinal": self.c_longitudinal}


def twin_material(preset_name: str, refine: int = 1, band_seeds: int = BAND_SEEDS,
                  **options) -> TwinMaterial:
    """The continuum twin of preset ``preset_name`` (refined ``refine`` times, with the
    preset's other ``options``): the wall lattice's band-test E2D and nu2D (mean and sd over
    ``band_seeds`` lattices), its areal density, the disk lattices' mean mass and moment of
    inertia, and the band-test E2D and nu2D of the disk's lattice (the same test on a band of
    the disk's density, spacing and springs) with the disk's areal density."""
    scene = preset(preset_name, refine=refine, **options)
    band = body_band(scene, "wall", seeds=band_seeds)
    disk_band = body_band(scene, "disk", seeds=band_seeds)
    wall = scene.wall
    inertia = [build_system(scene.replaced(seed=s)).bodies.inertia
               for s in range(INERTIA_SEEDS)]
    mass, moment = np.mean(inertia, axis=0)
    return TwinMaterial(
        preset=preset_name, refine=refine, E=band["E_mean"], E_sd=band["E_sd"],
        nu=band["nu_mean"], nu_sd=band["nu_sd"],
        rho=wall.n * wall.material.mass / (wall.width * wall.height),
        disk_mass=float(mass), disk_inertia=float(moment), width=wall.width,
        height=wall.height, radius=scene.disk.radius, band_seeds=band_seeds,
        spacing_wall=scene.units.spacing_wall, disk_E=disk_band["E_mean"],
        disk_E_sd=disk_band["E_sd"], disk_nu=disk_band["nu_mean"],
        disk_nu_sd=disk_band["nu_sd"],
        disk_rho=scene.disk.n * scene.disk.material.mass / (math.pi * scene.disk.radius**2))


MAX_TWIN_ANGLES = 200
"""The most angles one twin command runs (each is one FEM impact)."""


def plan_twin(preset_name: str, speed: float, psi1s, band_seeds: int = BAND_SEEDS,
              friction: float = 0.0, disk: str = "rigid", refine: int = 1, **numerics) -> dict:
    """Size a twin before its band tests run: the band tests (:func:`plan_band`) and one
    FEM impact (:func:`fem_reference.dynamics.plan`) per angle, the FEM planned on the
    scene's nominal continuum (an ideal triangular lattice of its springs: ``E2D = 2 k /
    sqrt 3``, ``nu = 1/3``), which the band tests then replace.  ``ValueError`` (naming the
    bound and the estimate) for too many angles, band seeds or particles, or an FEM mesh
    beyond its bounds.  Returns ``{"band": BandPlan, "fem": FemPlan, "angles": n}``."""
    if not 1 <= len(psi1s) <= MAX_TWIN_ANGLES:
        raise ValueError(f"the twin runs 1 to {MAX_TWIN_ANGLES} angles (one FEM impact each), "
                         f"got {len(psi1s)}")
    check_band_seeds(band_seeds)
    scene = preset(preset_name, refine=refine)
    wall, body = scene.wall, scene.disk
    bands = [plan_band(b.n / area, 4.0) for b, area in
             ((wall, wall.width * wall.height), (body, math.pi * body.radius**2))]
    mass = body.n * body.material.mass
    nominal = dict(E=2 * wall.material.ka / math.sqrt(3), nu=1 / 3,
                   rho=wall.n * wall.material.mass / (wall.width * wall.height))
    own = (dict(E=2 * body.material.ka / math.sqrt(3), nu=1 / 3) if disk == "elastic" else {})
    fem = fem_plan(WallSpec(width=wall.width, height=wall.height, **nominal),
                   DiskSpec(mass, 0.5 * mass * body.radius**2 if disk == "rigid" else None,
                            body.radius, disk, **own),
                   ShotSpec(speed, max(psi1s), 0.0, friction), FemNumerics(**numerics))
    return {"band": max(bands, key=lambda b: b.particles), "fem": fem, "angles": len(psi1s)}


def twin_impacts(material: TwinMaterial, speed: float, psi1s, friction: float = 0.0,
                 disk: str = "rigid", store=None, **numerics) -> list:
    """The FEM impact of ``material``'s twin at ``speed`` (c) for each ``Psi1`` in
    ``psi1s``: a list of :class:`fem_reference.dynamics.FemImpact` (``numerics``: the FEM's
    ``h``, ``dt``, ...).  An ``elastic`` disk is made of the disk lattice's band-test E2D and
    nu2D and has the lattice disk's mass (its own I, which the FEM reports beside the
    lattice's).  ``store``: a folder (:class:`latticeimpact.runs.sweep.Store`) that keeps each
    impact by its inputs, so that a rerun reads it instead of running it again (without its
    histories, which no caller of this function reads)."""
    own = {"disk_E": material.disk_E, "disk_nu": material.disk_nu} if disk == "elastic" else {}
    kept = Store(store).load() if store is not None else {}
    out = []
    for p in psi1s:
        args = dict(E=material.E, nu=material.nu, rho=material.rho,
                    disk_mass=material.disk_mass, disk_inertia=material.disk_inertia,
                    speed=speed, psi1=float(p), friction=friction, disk=disk,
                    radius=material.radius, width=material.width, height=material.height,
                    **own, **numerics)
        key = hashlib.sha1(json.dumps(args, sort_keys=True).encode()).hexdigest()[:16]
        if key in kept:
            out.append(_stored_impact(kept[key]))
            continue
        r = fem_impact(**args)
        if store is not None:
            Store(store).append({"key": key, **r.to_dict()})
        out.append(r)
    return out


def _stored_impact(row) -> FemImpact:
    """A stored :class:`FemImpact` (no histories)."""
    names = {f.name for f in fields(FemImpact)} - {"history"}
    return FemImpact(**{k: v for k, v in row.items() if k in names})


def c_wall(material: TwinMaterial) -> float:
    """The wall lattice's nominal sound speed in c, from its spacing and k_a (the units of
    v0/c_wall): sqrt(k_wall/k_disk) l_w / l_d, through the twin's preset."""
    scene = preset(material.preset, refine=material.refine)
    return scene.units.c_wall(scene.wall.material.ka, scene.wall.material.mass)


def wall_size_scan(material: TwinMaterial, v0s, sizes, h: float, c_wall: float,
                   workers: int = 1, store=None, desc: str | None = None) -> list:
    """The twin's normal impact (rigid disk, frictionless) at each ``v0/c_wall`` of ``v0s``
    on each wall ``(width, height)`` of ``sizes`` (in R), ``c_wall`` the lattice's nominal
    sound speed in c: one row per pair, ``width``, ``height``, ``v0_over_c_wall``, ``cor``,
    ``wall_share`` (the energy the wall keeps in its modes after the contact, over KE0),
    ``contact_duration``, ``warnings``.  A deeper wall returns its waves to the disk later,
    so what a wall keeps, and e, depend on its size (docs/continuum.md)."""
    jobs = [(material, float(w), float(d), float(v), h, c_wall, store)
            for w, d in sizes for v in v0s]
    return map_jobs(_wall_size_row, jobs, workers, desc)


def impacts_over(material: TwinMaterial, shots, workers: int = 1, store=None,
                 desc: str | None = None) -> list:
    """:func:`twin_impacts` of one impact per ``(speed, psi1, friction, disk, h)`` of
    ``shots``, over up to ``workers`` processes, in order (``desc``: the progress bar's name,
    :func:`latticeimpact.runs.sweep.map_jobs`)."""
    return map_jobs(_one_impact, [(material, shot, store) for shot in shots], workers, desc)


def _one_impact(job):
    material, (speed, psi1, friction, disk, h), store = job
    return twin_impacts(material, speed, [psi1], friction=friction, disk=disk, store=store,
                        h=h)[0]


def _wall_size_row(job) -> dict:
    from dataclasses import replace
    material, width, height, v, h, c_wall, store = job
    r = twin_impacts(replace(material, width=width, height=height), v * c_wall, [0.0], h=h,
                     store=store)[0]
    return {"width": width, "height": height, "v0_over_c_wall": v, "cor": r.cor,
            "wall_share": r.wall_share, "contact_duration": r.contact_duration,
            "warnings": r.warnings, "wall_time_s": r.wall_time_s}
