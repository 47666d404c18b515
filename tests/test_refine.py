"""The lattice refined at fixed geometry: K^2 times the particles, the same ratios, the
contact law at the new spacing and the same units."""

import math
import subprocess
import sys

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from latticeimpact import preset
from latticeimpact.model.scene import LITERAL_SPEED, PRESET_SIZES, speed_for


@settings(max_examples=3)
@given(k=st.integers(2, 3))
def test_refining_keeps_the_geometry_the_ratios_and_the_units(k):
    base, fine = preset("tiny", speed=LITERAL_SPEED), preset("tiny", speed=LITERAL_SPEED, refine=k)
    assert (fine.disk.n, fine.wall.n) == tuple(n * k * k for n in PRESET_SIZES["tiny"])
    assert (fine.wall.width, fine.wall.height, fine.disk.radius) == \
           (base.wall.width, base.wall.height, base.disk.radius)
    # the spacing shrinks as 1/K, up to the boundary row's share of the bonds, which falls
    # as 1/sqrt(n): measured 2.15 (tiny), 2.10 (small) and 2.04 (kuninaka2004) at K = 2
    ratio = base.units.spacing_disk / fine.units.spacing_disk
    assert ratio == pytest.approx(k, rel=0.1)
    for scene in (base, fine):
        ell = scene.units.spacing_disk
        assert scene.contact.lam / ell == pytest.approx(0.1, rel=1e-12)
        assert scene.contact.rc / ell == pytest.approx(1.5, rel=1e-12)
        # the unit of velocity: the disk lattice's sound speed is 1
        assert ell * math.sqrt(scene.disk.material.ka) == pytest.approx(1.0, rel=1e-12)
        assert scene.wall.material.ka / scene.disk.material.ka == pytest.approx(0.01)
        assert scene.disk.material.kb / scene.disk.material.ka == pytest.approx(1e-3)
    # the same v0/c_wall is the same speed in c, to the lattices' spread
    assert speed_for("tiny", 0.05, refine=k) == pytest.approx(speed_for("tiny", 0.05),
                                                              rel=0.05)


@pytest.mark.parametrize("bad", [0, -1, 1.5, True])
def test_a_refine_that_is_not_a_positive_integer_is_refused(bad):
    with pytest.raises(ValueError, match="refine"):
        preset("tiny", refine=bad)


@pytest.mark.parametrize("value", ["0", "-2", "1.5", "x"])
def test_the_command_line_refuses_a_bad_refine_with_one_line(value):
    p = subprocess.run([sys.executable, "-m", "latticeimpact", "impact", "--preset", "tiny",
                        "--refine", value], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1, p.stderr
    assert "refine" in p.stderr


def test_a_refined_impact_reports_its_particle_counts():
    p = subprocess.run([sys.executable, "-m", "latticeimpact", "impact", "--preset", "tiny",
                        "--refine", "2", "--disk", "rigid", "--json"], capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    import json
    r = json.loads(p.stdout)
    assert (r["n_disk"], r["n_wall"]) == (160, 800) and r["cor"] is not None
    assert r["refine"] == 2


def test_a_refinement_past_the_particle_limit_is_refused_before_any_lattice_is_built():
    import time
    t = time.perf_counter()
    with pytest.raises(ValueError, match="particles"):
        preset("tiny", refine=100)                    # 2.4 million particles
    assert time.perf_counter() - t < 5


@pytest.mark.parametrize("name", ["nope", "TINY"])
def test_an_unknown_preset_is_named_as_such_whatever_the_speed_option(name):
    with pytest.raises(ValueError, match="unknown preset"):
        speed_for(name, regime="calibrated")
