"""The lattice band test: the protocol agrees with the FEM's, and the lattice's constants."""

import numpy as np
import pytest

from fem_reference.band import band_fem
from latticeimpact import preset
from latticeimpact.runs.statics import band_test, body_band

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


def test_quasi_static_lattice_tilt_agrees_with_the_fem_tilt():
    """The wall lattice pressed by a sliding rigid circle (same active-set solver on the
    lattice's stiffness) tilts like the continuum with the lattice's own nu2D and E2D."""
    from fem_reference.contact import solve_tilt
    from latticeimpact.runs.statics import lattice_tilt
    from latticeimpact.model.lattice import rect_lattice

    from .tolerances import LATTICE_TILT_SE

    scene = preset("kuninaka2004")
    ka = scene.wall.material.ka
    band = body_band(scene, "wall", seeds=6)
    load, mu = 0.3, 0.6
    paired, lengths = [], []
    for seed in range(12):
        wall = rect_lattice(2000, 8.0, 2.0, seed)
        slide = lattice_tilt(wall, ka, mu, load * band["E_mean"])
        still = lattice_tilt(wall, ka, 0.0, load * band["E_mean"])
        paired.append(slide.tan_alpha - still.tan_alpha)
        lengths.append(slide.contact_length)
    fem = solve_tilt(band["nu_mean"], mu, load=load, block="paper")
    se = np.std(paired, ddof=1) / np.sqrt(len(paired))
    assert abs(np.mean(paired) - fem.tan_alpha_linear) < LATTICE_TILT_SE * se
    assert np.mean(paired) < 0                          # the continuum's sign, not the paper's
    assert np.mean(lengths) == pytest.approx(fem.contact_length, rel=0.05)


def test_a_band_test_over_processes_gives_the_serial_numbers():
    """body_band spreads its seeds over workers (or an enclosing shared pool): the same
    numbers, bit for bit, as one process."""
    from latticeimpact.runs.sweep import shared_pool
    scene = preset("tiny")
    serial = body_band(scene, "wall", seeds=4, workers=1)
    assert body_band(scene, "wall", seeds=4, workers=2) == serial
    with shared_pool(2):
        assert body_band(scene, "wall", seeds=4) == serial
