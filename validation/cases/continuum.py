"""The continuum twin of a lattice scene: the same impact in elastodynamics.

The twin (:func:`twin_material`) takes from a lattice scene only what a continuum has: the
wall's geometry, its own measured 2D modulus and Poisson ratio (the band test of its wall
lattice, :func:`latticeimpact.runs.statics.body_band`), the wall's areal density (its
particles' mass over its area), and the disk's mass and moment of inertia (its particles',
about their centre of mass).  :func:`twin_impacts` then runs
:func:`fem_reference.dynamics.impact` at the lattice's speed and angles, frictionless or with
Coulomb friction, with a rigid disk: the FEM's only disk model so far.

Units are the lattice's (R, m, c): E2D in m c^2 / R^2, rho in m / R^2, the disk's mass in m
and its inertia in m R^2, the speed in c.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from fem_reference.dynamics import impact as fem_impact
from latticeimpact.model.scene import preset
from latticeimpact.model.system import build_system
from latticeimpact.runs.statics import body_band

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
    ``band_seeds`` lattices), its areal density, and the disk lattices' mean mass and moment
    of inertia."""
    scene = preset(preset_name, refine=refine, **options)
    band = body_band(scene, "wall", seeds=band_seeds)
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
        spacing_wall=scene.units.spacing_wall)


def twin_impacts(material: TwinMaterial, speed: float, psi1s, friction: float = 0.0,
                 disk: str = "rigid", **numerics) -> list:
    """The FEM impact of ``material``'s twin at ``speed`` (c) for each ``Psi1`` in
    ``psi1s``: a list of :class:`fem_reference.dynamics.FemImpact` (``numerics``: the FEM's
    ``h``, ``dt``, ...)."""
    return [fem_impact(material.E, material.nu, material.rho, material.disk_mass,
                       material.disk_inertia, speed, float(p), friction=friction, disk=disk,
                       radius=material.radius, width=material.width, height=material.height,
                       **numerics)
            for p in psi1s]
