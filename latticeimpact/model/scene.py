"""Scenes: immutable descriptions of what exists in one impact (docs/conventions.md).

Units: lengths in R (the disk radius), masses in m (one particle), velocities in c, the
one-dimensional sound velocity of the disk lattice, ``c = l_d sqrt(k_a,disk / m)`` with ``l_d``
the mean natural bond length of the disk.  Times are in R/c, energies in m c^2.

A :class:`Scene` holds the bodies, materials, the contact law, the initial conditions and the
random seeds.  Every value is checked on construction, and a bad one raises ``ValueError`` with
a message that names the parameter and its allowed range.  How to integrate (scheme, time step)
is not part of the scene: see :class:`latticeimpact.model.numerics.Numerics`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .lattice import SURFACES, disk_lattice, rect_lattice
from latticeimpact.physics import ContactRule, Units

# ---------------------------------------------------------------------------------------------
# checks


def _finite(name, value):
    try:
        ok = math.isfinite(value)
    except TypeError:
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not ok:
        raise ValueError(f"{name} must be a finite number, got {value}")


def check_positive(name, value):
    """Raise ``ValueError`` unless ``value`` is a finite number > 0."""
    _finite(name, value)
    if value <= 0:
        raise ValueError(f"{name} must be > 0, got {value}")


def check_nonnegative(name, value):
    """Raise ``ValueError`` unless ``value`` is a finite number >= 0."""
    _finite(name, value)
    if value < 0:
        raise ValueError(f"{name} must be >= 0, got {value}")


def _count(name, value, minimum):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value}")


# ---------------------------------------------------------------------------------------------
# the parts of a scene


@dataclass(frozen=True)
class Material:
    """Springs ``V(x) = ka x^2/2 + kb x^4/4`` (x = stretch), the particle mass, and
    bond-bending springs ``V = k_theta (theta - theta0)^2 / 2`` on every angle of the
    lattice's Delaunay triangles (none when ``k_theta = 0``, the paper's model).

    Parameters
    ----------
    ka : harmonic stiffness, m c^2 / R^2, > 0
    kb : quartic stiffness, m c^2 / R^4, >= 0 (0 drops the quartic term from the kernel)
    mass : particle mass, m, > 0
    k_theta : bending stiffness, m c^2 / rad^2, >= 0
    """

    ka: float
    kb: float = 0.0
    mass: float = 1.0
    k_theta: float = 0.0

    def __post_init__(self):
        check_positive("ka", self.ka)
        check_nonnegative("kb", self.kb)
        check_positive("mass", self.mass)
        check_nonnegative("k_theta", self.k_theta)


DISK_MODELS = ("elastic", "rigid")


@dataclass(frozen=True)
class Disk:
    """A disk of ``radius`` filled with ``n`` particles; none is fixed.

    ``model="elastic"`` bonds the particles by springs of ``material``; ``model="rigid"``
    keeps the same particles (and so the same surface) moving as one body, with the mass and
    moment of inertia of its particles and no springs (``material.mass`` still sets the
    particle mass).  The contact law is the scene's in both cases.  ``surface`` is how the
    lattice builds its edge (:data:`latticeimpact.model.lattice.SURFACES`).
    """

    n: int
    material: Material
    radius: float = 1.0
    min_distance: float = 0.6
    model: str = "elastic"
    surface: str = "row"

    def __post_init__(self):
        _count("n_disk", self.n, 8)
        check_positive("radius", self.radius)
        _check_min_distance(self.min_distance)
        _check_surface(self.surface)
        if self.model not in DISK_MODELS:
            raise ValueError(f"disk model must be one of {', '.join(DISK_MODELS)}, "
                             f"got {self.model!r}")

    @property
    def rigid(self) -> bool:
        return self.model == "rigid"


@dataclass(frozen=True)
class Wall:
    """A rectangular wall ``[-W/2, W/2] x [0, H]`` with ``n`` particles.

    ``fixed`` names the boundary pieces whose particles do not move (the paper: sides and
    bottom).  The top is the contact surface, built as ``surface`` says
    (:data:`latticeimpact.model.lattice.SURFACES`).
    """

    n: int
    material: Material
    width: float = 8.0
    height: float = 2.0
    min_distance: float = 0.6
    fixed: tuple = ("left", "right", "bottom")
    surface: str = "row"

    def __post_init__(self):
        _count("n_wall", self.n, 8)
        _check_surface(self.surface)
        check_positive("wall width", self.width)
        check_positive("wall height", self.height)
        _check_min_distance(self.min_distance)
        bad = set(self.fixed) - {"left", "right", "bottom"}
        if bad:
            raise ValueError(f"wall fixed pieces must be among left, right, bottom; got {bad}")


def _check_surface(value):
    if value not in SURFACES:
        raise ValueError(f"surface must be one of {', '.join(SURFACES)}, got {value!r}")


def _check_min_distance(value):
    _finite("min_distance", value)
    if not 0.5 < value <= 0.75:
        raise ValueError(f"min_distance must be in (0.5, 0.75] times the spacing, got {value}")


@dataclass(frozen=True)
class Contact:
    """Exponential repulsion ``U(r) = A exp(-r/lam)`` between surface particles of different
    bodies, cut at ``rc`` with a shifted force (docs/conventions.md):

    ``U_s(r) = U(r) - U(rc) - (r - rc) U'(rc)`` for ``r < rc``, else 0,

    so that both the force and the energy are continuous at the cutoff.
    """

    A: float
    lam: float
    rc: float

    def __post_init__(self):
        check_positive("contact A", self.A)
        check_positive("contact lambda", self.lam)
        check_positive("contact rc", self.rc)


TEMPERATURE_MAX = 1.0
"""The hottest start accepted, m c^2 per particle: thermal speeds of the order of the sound
speed.  Far beyond it the bonds stretch by many spacings in one step, the quartic springs
outgrow the time step's stability estimate, and the run diverges."""


@dataclass(frozen=True)
class Impact:
    """Initial conditions.

    Parameters
    ----------
    angle_deg : incident angle gamma from the wall normal, degrees, in [0, 90)
    speed : ``|v(0)|``, c, > 0; ``v_t = speed sin(gamma)`` along +x, ``v_n = speed cos(gamma)``
        toward the wall
    gap : distance from the disk's lowest point to the wall's top at t = 0, R; must exceed the
        contact cutoff so that the bodies start apart
    contact_x : abscissa where the disk would first touch the wall in free flight, R
    temperature : initial internal kinetic temperature (m c^2 per particle, k_B = 1) of the
        mobile particles, drawn from Maxwell-Boltzmann with the net momentum and the disk's
        angular momentum removed; 0 by default, at most :data:`TEMPERATURE_MAX`
    """

    angle_deg: float = 0.0
    speed: float = 0.1              # LITERAL_SPEED; a preset's scene has its calibrated speed
    gap: float = 0.2
    contact_x: float = 0.0
    temperature: float = 0.0

    def __post_init__(self):
        _finite("angle", self.angle_deg)
        if not 0.0 <= self.angle_deg < 90.0:
            raise ValueError(f"angle must be in [0, 90) degrees, got {self.angle_deg}")
        check_positive("speed", self.speed)
        check_positive("gap", self.gap)
        _finite("contact_x", self.contact_x)
        check_nonnegative("temperature", self.temperature)
        if self.temperature > TEMPERATURE_MAX:
            raise ValueError(f"temperature must be at most {TEMPERATURE_MAX:g} m c^2 per "
                             f"particle (thermal speeds up to the sound speed c), got "
                             f"{self.temperature}")

    @property
    def velocity(self) -> np.ndarray:
        g = math.radians(self.angle_deg)
        return np.array([self.speed * math.sin(g), -self.speed * math.cos(g)])


@dataclass(frozen=True)
class Seeds:
    """Seeds of the disk lattice, the wall lattice and the thermal velocities."""

    disk: int
    wall: int
    thermal: int

    @classmethod
    def from_int(cls, seed: int) -> "Seeds":
        """Three independent seeds derived from one with ``numpy.random.SeedSequence``."""
        _count("seed", seed, 0)
        a, b, c = np.random.SeedSequence(int(seed)).generate_state(3, dtype=np.uint32)
        return cls(int(a), int(b), int(c))


@dataclass(frozen=True)
class Scene:
    """Everything that exists in one impact.  Immutable; derive variants with :meth:`replaced`."""

    name: str
    disk: Disk
    wall: Wall
    contact: Contact
    impact: Impact
    seeds: Seeds
    seed: int | None = field(default=None, compare=False)

    def __post_init__(self):
        if self.impact.gap <= self.contact.rc:
            raise ValueError(
                f"gap must be > the contact cutoff rc = {self.contact.rc:.4g} R so that the bodies "
                f"start apart, got {self.impact.gap}")
        if 2.0 * self.disk.radius >= self.wall.width:
            raise ValueError(f"wall width must exceed the disk diameter {2 * self.disk.radius}, "
                             f"got {self.wall.width}")

    _IMPACT_KEYS = ("angle_deg", "speed", "gap", "contact_x", "temperature")
    _CONTACT_KEYS = ("A", "lam", "rc")

    @property
    def units(self) -> Units:
        """The reference spacings of this scene's bodies (their lattices at
        ``REFERENCE_SEED``), which fix the unit of velocity of its preset."""
        return reference_units(self.disk, self.wall)

    @property
    def v0_over_c_wall(self) -> float:
        """The impact speed over the wall lattice's nominal sound speed (the commands' and
        the report's measure of speed: 0.0262 is kuninaka2004's calibrated regime)."""
        return self.impact.speed / self.units.c_wall(self.wall.material.ka,
                                                     self.wall.material.mass)

    def replaced(self, **changes) -> "Scene":
        """A copy with changed initial conditions (``angle_deg``, ``speed``, ``gap``,
        ``contact_x``, ``temperature``), contact (``A``, ``lam``, ``rc``), ``disk_model``
        (``"elastic"`` or ``"rigid"``: the contact law stays as it is) or ``seed``."""
        impact = {k: changes.pop(k) for k in self._IMPACT_KEYS if k in changes}
        contact = {k: changes.pop(k) for k in self._CONTACT_KEYS if k in changes}
        kw = {}
        if "disk_model" in changes:
            kw["disk"] = dataclasses.replace(self.disk, model=changes.pop("disk_model"))
        if "seed" in changes:
            kw["seed"] = changes.pop("seed")
            kw["seeds"] = Seeds.from_int(kw["seed"])
        if changes:
            raise ValueError(f"unknown scene parameter(s): {', '.join(sorted(changes))}")
        return dataclasses.replace(
            self, impact=dataclasses.replace(self.impact, **impact),
            contact=dataclasses.replace(self.contact, **contact), **kw)


# ---------------------------------------------------------------------------------------------
# presets

REFERENCE_SEED = 0
"""The disk lattice of this seed fixes the unit of velocity of a preset (see :func:`preset`)."""

PRESET_SIZES = {
    "kuninaka2004": (400, 2000),   # the paper
    "small": (100, 500),           # quick looks: same geometry and density ratio, coarser
    "tiny": (40, 200),             # tests
}

WALL_TO_DISK_STIFFNESS = 1e-2      # seed: k_a,wall / k_a,disk
QUARTIC_RATIO = 1e-3               # seed: k_b = k_a * 1e-3 / R^2
CONTACT_RULE = ContactRule()       # lambda = 0.1 l, rc = 1.5 l, core force k_a,disk l at l/2
GAP = 1.05                         # gap / rc
EDGE_MARGIN_MIN = 1.0
"""An impact whose contact came closer than this (R) to the wall's fixed sides measures the
wall's edge as much as the impact: it is ``edge_limited`` and left out of means."""


@dataclass(frozen=True)
class Regime:
    """A named impact speed of a preset, in units of the wall's nominal sound speed, with
    the interval and the command that produced it."""

    v0_over_c_wall: float
    ci: tuple
    provenance: str
    start: float | None = None
    """Where ``latticeimpact calibrate`` must start (``--start``, v0/c_wall) to find this
    root; None: its default start."""


REGIMES = {"kuninaka2004": {"calibrated": Regime(
    v0_over_c_wall=0.026197682053974627, ci=(0.02404182714056055, 0.028546854654123526),
    provenance="a calibration, not a fit: the speed at which the mean normal-impact COR over "
               "40 lattices equals the paper's e(0) = 0.95; python -m latticeimpact calibrate "
               "--preset kuninaka2004 --target-cor 0.95 --samples 40 --seed 2004 (6 speeds, "
               "3.1 min on 2 cores; 95 % interval from the se and the local slope "
               "de(0)/dln v0 = -0.032)"),
    "slow": Regime(
    v0_over_c_wall=0.005598131607680472, ci=(0.0041025103773326054, 0.007639000176591235),
    provenance="a calibration, not a fit: the other, slow root of the same criterion (the "
               "mean normal-impact COR over 100 lattices equals the paper's e(0) = 0.95, here "
               "on a branch where e(0) rises with the speed); python -m latticeimpact "
               "calibrate --preset kuninaka2004 --target-cor 0.95 --samples 100 --seed 2004 "
               "--start 0.0039 (5 speeds, 37 s on 2 cores; 95 % interval from the se and the "
               "local slope de(0)/dln v0 = +0.026)", start=0.0039)},
           "small": {"calibrated": Regime(
    v0_over_c_wall=0.04214599276748191, ci=(0.038332487344639475, 0.04633888457032356),
    provenance="a calibration, not a fit: the speed at which the mean normal-impact COR over "
               "20 lattices equals the paper's e(0) = 0.95; python -m latticeimpact calibrate "
               "--preset small --target-cor 0.95 --samples 20 --seed 2004 (5 speeds, 27 s on "
               "1 core; 95 % interval from the se and the local slope de(0)/dln v0 = -0.048)")},
           "tiny": {"calibrated": Regime(
    v0_over_c_wall=0.05463929941738887, ci=(0.04992860219383356, 0.05979444465985451),
    provenance="a calibration, for the tests' smoke report: python -m latticeimpact calibrate "
               "--preset tiny --target-cor 0.95 --samples 20 --seed 2004")}}
"""``{preset: {name: Regime}}``; see :func:`speed_for`.  ``calibrated`` is the speed
calibrated on the paper's normal COR; nothing else in the scene is adjusted.  Every preset
has one, and it is the commands' default speed (:data:`DEFAULT_REGIME`).  ``slow`` (the paper's
preset only) is the other speed where e(0) = 0.95, by the same criterion, where the paper's
e > 1 is seen."""

DEFAULT_REGIME = "calibrated"
"""The regime of :func:`preset`'s scenes and of the commands (``impact``, ``sweep``,
``export``) when no speed is given."""

LITERAL_SPEED = 0.1
"""The paper's literal reading of its speed, ``|v(0)| = 0.1 c`` (v0/c_wall ~ 1: sonic for the
wall); :class:`Impact`'s default, and ``preset(..., speed=LITERAL_SPEED)``."""


MAX_PARTICLES = 1_000_000
"""The most particles a scene may hold (its lattices are built before any other check)."""


def check_preset(name):
    """``ValueError`` unless ``name`` is a preset (:data:`PRESET_SIZES`); builds nothing."""
    if name not in PRESET_SIZES:
        raise ValueError(f"unknown preset {name!r}; choose one of {', '.join(PRESET_SIZES)}")


def speed_for(name: str, v0_over_c_wall: float | None = None, regime: str | None = None,
              wall_ratio: float = WALL_TO_DISK_STIFFNESS, **options) -> float:
    """The impact speed of a preset at a speed over the wall's sound speed, or at a regime.

    Parameters
    ----------
    name : a preset (:data:`PRESET_SIZES`)
    v0_over_c_wall : the speed over the wall lattice's nominal sound speed
    regime : instead, a named regime of :data:`REGIMES` (``"calibrated"``: the calibration on
        the paper's e(0) = 0.95; ``"slow"``: the slower speed with the same e(0); ``"literal"``)
    wall_ratio, options : the preset's other choices (:func:`preset`), which can change the
        wall's sound speed

    Returns
    -------
    float : v0 in units of c (the disk lattice's ``l_ref`` sqrt(k_a / m))

    Raises
    ------
    ValueError : an unknown preset or regime, or a speed that is not > 0
    """
    check_preset(name)
    if regime is not None:
        known = REGIMES.get(name, {})
        if regime not in known:
            raise ValueError(f"preset {name!r} has no regime {regime!r}; it has: "
                             f"{', '.join(known) or 'none'}")
        v0_over_c_wall = known[regime].v0_over_c_wall
    check_positive("v0/c_wall", v0_over_c_wall)
    scene = preset(name, wall_ratio=wall_ratio, **options)
    return v0_over_c_wall * scene.units.c_wall(scene.wall.material.ka, scene.wall.material.mass)


def reference_units(disk: Disk, wall: Wall) -> Units:
    """The mean natural bond lengths of ``disk`` and ``wall`` built with ``REFERENCE_SEED``."""
    return Units(
        spacing_disk=disk_lattice(disk.n, disk.radius, REFERENCE_SEED, disk.min_distance,
                                  disk.surface).mean_bond_length,
        spacing_wall=rect_lattice(wall.n, wall.width, wall.height, REFERENCE_SEED,
                                  wall.min_distance, wall.surface).mean_bond_length)


def preset(name: str, seed: int = 0, wall_ratio: float = WALL_TO_DISK_STIFFNESS,
           angular_ratio: float = 0.0, surface: str = "row", contact_range: float | None = None,
           contact_core: float | None = None, wall_scale: float = 1.0, refine: int = 1,
           **changes) -> Scene:
    """A named scene.

    ``kuninaka2004`` is the paper's scene: a 400-particle disk of radius R = 1 on a
    2000-particle wall 8R x 2R, sides and bottom fixed, ``k_wall/k_disk = 1e-2``,
    ``k_b = 1e-3 k_a / R^2``.  ``small`` and ``tiny`` keep the geometry and the ratios with
    fewer particles.

    The impact speed is the preset's calibrated regime (:data:`DEFAULT_REGIME`, as in every
    command): ``REGIMES[name]["calibrated"]``, the speed at which the mean normal-impact COR
    equals the paper's e(0) = 0.95, a calibration of the speed alone, kept as v0/c_wall
    (0.0262 for kuninaka2004) and applied to this scene's own wall.  ``impact.speed`` is that
    speed in units of c (:func:`speed_for` gives the same speed); :attr:`Scene.v0_over_c_wall`
    gives it back as v0/c_wall.  ``speed=`` (in c) sets another, e.g. :data:`LITERAL_SPEED`,
    the paper's literal ``|v(0)| = 0.1 c``.

    The unit of velocity is fixed once per preset, not per sample: ``l_ref``
    (``scene.units.spacing_disk``) is the mean natural bond length of the preset's disk
    lattice built with ``REFERENCE_SEED``, and ``k_a,disk = m c^2 / l_ref^2``.  Samples of
    other seeds then have ``v0/c_disk`` within the seed-to-seed spread of ``l_d`` (about
    0.2 %) of the nominal value; every result reports the measured ratio.

    The contact law follows ``CONTACT_RULE`` (:class:`latticeimpact.physics.ContactRule`) at
    ``l_ref`` and ``k_a,disk``; ``gap = 1.05 rc``.

    The choices that the paper leaves open, each at the paper's reading by default:

    - ``wall_ratio``: ``k_a,wall / k_a,disk`` (the paper: 1e-2);
    - ``angular_ratio``: bond-bending springs on both bodies with
      ``k_theta = angular_ratio * k_a * l^2`` (``l`` each body's reference spacing; 0: none);
    - ``surface``: ``"row"`` or ``"random"`` for both bodies (:mod:`latticeimpact.model.lattice`);
    - ``contact_range``: ``lam / l_ref`` (default 0.1), with ``rc = (0.5 + 10 lam / l_ref)
      l_ref`` so that the cut force stays ``e^{-10}`` of the core force;
    - ``contact_core``: the core stiffness in units of ``k_a,wall`` (the pair force at
      ``l_ref / 2`` is ``contact_core k_a,wall l_ref``); default ``k_a,disk / k_a,wall``;
    - ``wall_scale``: the wall's width and height times this, at the same particle density.

    ``refine = K`` refines both lattices at fixed geometry: ``K^2`` times the particles per
    body (kuninaka2004 at K = 2: 1600 + 8000), so the spacing is ``1/K`` of the preset's.
    Everything else follows the spacing as above: ``k_a = m c^2 / l_ref^2`` (the same
    definition of the units, so the lattices' sound speeds stay the same and the areal density
    and the 2D modulus both grow as ``K^2``), the same stiffness ratios, and the contact law of
    the same ``CONTACT_RULE`` at the new ``l_ref``.

    ``changes`` go to :meth:`Scene.replaced`.
    """
    check_preset(name)
    _count("refine", refine, 1)
    n_disk, n_wall = (n * refine**2 for n in PRESET_SIZES[name])
    if (n_disk + n_wall * wall_scale**2) > MAX_PARTICLES:
        raise ValueError(f"refine = {refine} gives {n_disk + round(n_wall * wall_scale**2)} "
                         f"particles, more than the {MAX_PARTICLES:.0e} a scene may hold "
                         f"(kuninaka2004 at refine = 4 has 38400)")
    check_positive("wall_ratio", wall_ratio)
    check_nonnegative("angular_ratio", angular_ratio)
    check_positive("wall_scale", wall_scale)
    rule = CONTACT_RULE
    if contact_range is not None:
        check_positive("contact_range", contact_range)
        rule = ContactRule(lam_over_l=contact_range,
                           rc_over_l=rule.core_over_l + 10.0 * contact_range,
                           core_over_l=rule.core_over_l)
    wall = Wall(max(int(round(n_wall * wall_scale**2)), 8), Material(ka=1.0),
                width=8.0 * wall_scale, height=2.0 * wall_scale, surface=surface)
    disk = Disk(n_disk, Material(ka=1.0), surface=surface)
    units = reference_units(disk, wall)
    ka = 1.0 / units.spacing_disk**2
    kw = wall_ratio * ka

    def material(ratio, spacing):        # the products in the order they always had
        k = ka if ratio is None else ratio * ka
        kb = QUARTIC_RATIO * ka if ratio is None else QUARTIC_RATIO * ratio * ka
        if not (math.isfinite(k) and math.isfinite(kb)):
            raise ValueError(f"wall_ratio = {wall_ratio:g} is too large: the wall's spring "
                             f"stiffness wall_ratio k_a overflows")
        k_theta = angular_ratio * k * spacing**2
        if not math.isfinite(k_theta):
            raise ValueError(f"angular_ratio = {angular_ratio:g} is too large: the bending "
                             f"stiffness angular_ratio k_a l^2 overflows")
        return Material(ka=k, kb=kb, k_theta=k_theta)

    disk = dataclasses.replace(disk, material=material(None, units.spacing_disk))
    wall = dataclasses.replace(wall, material=material(wall_ratio, units.spacing_wall))
    k_core = ka if contact_core is None else contact_core * kw
    if contact_core is not None:
        check_positive("contact_core", contact_core)
    contact = Contact(**rule.parameters(units.spacing_disk, k_core))
    speed = REGIMES[name][DEFAULT_REGIME].v0_over_c_wall * units.c_wall(wall.material.ka,
                                                                        wall.material.mass)
    scene = Scene(name=name, disk=disk, wall=wall, contact=contact,
                  impact=Impact(speed=speed, gap=GAP * contact.rc), seeds=Seeds.from_int(seed),
                  seed=seed)
    return scene.replaced(**changes) if changes else scene
