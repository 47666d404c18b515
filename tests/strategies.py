"""Hypothesis strategies for small random scenes, in one place (xarray's ``properties/`` style)."""

import dataclasses
import math

from hypothesis import strategies as st

from latticeimpact import Numerics, preset
from latticeimpact.model.scene import LITERAL_SPEED, Disk, Material, Wall

lattice_seeds = st.integers(0, 2**32 - 1)
small_seeds = st.integers(0, 10_000)
angles = st.floats(0.0, 80.0)
speeds = st.floats(0.005, 0.15)
press_depths = st.floats(0.0, 0.6)           # of rc: the disk lowered into contact range
jitters = st.floats(0.0, 0.05)               # of the spacing: random strains

# the theory's arguments
psi1s = st.floats(0.0, 20.0)
tilts = st.floats(-0.2, 0.2)
mus = st.floats(0.0, 1.0)
cors = st.floats(0.05, 1.0)


@st.composite
def small_scenes(draw, n_min=20, n_max=200):
    """A ``tiny``-like scene with random lattice sizes (disk 20-200 particles, wall 4-5 times
    as many), stiffness ratio, speed, angle and seeds."""
    base = preset("tiny", speed=LITERAL_SPEED)
    n_disk = draw(st.integers(n_min, min(n_max, 120)))
    n_wall = draw(st.integers(max(60, 4 * n_disk), max(60, 5 * n_disk)))
    ratio = draw(st.sampled_from([1e-2, 3e-2, 1e-1]))
    ka = base.disk.material.ka * (40 / n_disk)          # keep c = l sqrt(ka/m) near 1
    disk = Disk(n_disk, Material(ka=ka, kb=1e-3 * ka))
    wall = Wall(n_wall, Material(ka=ratio * ka, kb=1e-3 * ratio * ka))
    scene = dataclasses.replace(base, name="random", disk=disk, wall=wall)
    spacing = math.sqrt(2 * math.pi / (math.sqrt(3) * n_disk))
    scene = scene.replaced(A=base.contact.A * spacing / 0.3, lam=0.1 * spacing,
                           rc=1.5 * spacing, gap=1.6 * spacing)
    return scene.replaced(seed=draw(st.integers(0, 10_000)), angle_deg=draw(angles),
                          speed=draw(speeds))


@st.composite
def numerics(draw, integrators=("verlet", "forest-ruth", "pefrl")):
    return Numerics(integrator=draw(st.sampled_from(integrators)),
                    dt=draw(st.sampled_from([2e-3, 4e-3])))


bad_numbers = st.one_of(st.just(float("nan")), st.just(float("inf")), st.just(-float("inf")),
                        st.floats(max_value=0.0, allow_nan=False))

BAD_SCENE_CHANGES = {
    "speed": (bad_numbers, "speed"),
    "angle_deg": (st.one_of(st.just(float("nan")), st.floats(max_value=-1e-9, allow_nan=False),
                            st.floats(min_value=90.0, allow_nan=False)), "angle"),
    "gap": (bad_numbers, "gap"),
    "temperature": (st.one_of(st.just(float("nan")),
                              st.floats(max_value=-1e-12, allow_nan=False)), "temperature"),
    "A": (bad_numbers, "A"),
    "lam": (bad_numbers, "lambda"),
    "rc": (bad_numbers, "rc"),
}
