"""The lattice band test: the protocol agrees with the FEM's, and the lattice's constants."""

import numpy as np
import pytest

from fem_reference.band import band_fem
from latticeimpact import preset
from latticeimpact.statics import band_test, body_band

from .tolerances import BAND_BIAS_ATOL


def test_lattice_band_has_the_fem_protocol_bias():
    """Clamped-grip full-length nu / gauge nu: the lattice follows the continuum protocol."""
    lat = [band_test(127.3, 1.0, s, grips="clamped") for s in range(4)]
    ratio = np.mean([r.nu_average / r.nu_gauge for r in lat])
    nu = np.mean([r.nu_gauge for r in lat])
    fem = band_fem(nu, "clamped", 4.0)
    assert ratio == pytest.approx(fem.nu_average / fem.nu_gauge, abs=BAND_BIAS_ATOL)


def test_sliding_and_clamped_gauges_agree_for_the_lattice():
    for s in range(3):
        c, g = band_test(127.3, 1.0, s, grips="clamped"), band_test(127.3, 1.0, s, grips="sliding")
        assert c.nu_gauge == pytest.approx(g.nu_gauge, abs=0.01)


def test_modulus_scales_with_the_spring_constant_and_nu_does_not():
    a, b = band_test(127.3, 1.0, 0), band_test(127.3, 7.0, 0)
    assert b.E_gauge == pytest.approx(7.0 * a.E_gauge, rel=1e-9)
    assert b.nu_gauge == pytest.approx(a.nu_gauge, rel=1e-9)


def test_default_lattices_have_the_measured_constants():
    """Central springs on a Delaunay lattice: nu2D ≈ 0.28, E ≈ 1.14 k_a (the paper: 0.075)."""
    for body in ("disk", "wall"):
        r = body_band(preset("small"), body, seeds=4)
        assert 0.2 < r["nu_mean"] < 0.34
        assert 1.0 < r["E_mean"] / r["ka"] < 1.25


def test_bad_band_input_names_the_parameter():
    with pytest.raises(ValueError, match="body"):
        body_band(preset("tiny"), "moon")
    with pytest.raises(ValueError, match="seeds"):
        body_band(preset("tiny"), "disk", seeds=1)
    with pytest.raises(ValueError, match="grips"):
        band_test(100.0, 1.0, 0, grips="glued")
