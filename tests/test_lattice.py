"""Random lattices: construction rules of docs/conventions.md, determinism and bad input."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial import cKDTree

from latticeimpact.model.lattice import disk_lattice, nominal_spacing, rect_lattice
from latticeimpact.model.scene import LITERAL_SPEED

build_disk = disk_lattice.__wrapped__      # bypass the cache: every call really builds
build_rect = rect_lattice.__wrapped__


def _check_lattice(lat, n, min_distance):
    assert lat.points.shape == (n, 2)
    # minimum distance: boundary particles are spaced ~a, interior ones keep d_min from all
    d, _ = cKDTree(lat.points).query(lat.points, k=2)
    assert d[:, 1].min() >= min_distance * lat.spacing * (1 - 1e-9)
    # every particle bonded, bonds unique with i < j, natural length = initial length
    assert np.all(lat.bonds[:, 0] < lat.bonds[:, 1])
    assert len(np.unique(lat.bonds, axis=0)) == len(lat.bonds)
    assert set(np.unique(lat.bonds)) == set(range(n))
    lengths = np.hypot(*(lat.points[lat.bonds[:, 1]] - lat.points[lat.bonds[:, 0]]).T)
    np.testing.assert_array_equal(lengths, lat.rest)
    # a planar triangulation: mean coordination below 6
    assert 4.0 < 2 * len(lat.bonds) / n < 6.0


@given(n=st.integers(20, 200), seed=st.integers(0, 2**32 - 1))
def test_disk_lattice_follows_the_construction(n, seed):
    lat = build_disk(n, 1.0, seed)
    _check_lattice(lat, n, 0.6)
    r = np.hypot(*lat.points.T)
    np.testing.assert_allclose(r[lat.surface], 1.0, rtol=1e-12)
    interior = np.setdiff1d(np.arange(n), lat.surface)
    assert r[interior].max() < 1.0
    assert len(lat.surface) == round(2 * np.pi / nominal_spacing(np.pi, n))


@given(n=st.integers(60, 200), seed=st.integers(0, 2**32 - 1))
def test_rect_lattice_follows_the_construction(n, seed):
    lat = build_rect(n, 8.0, 2.0, seed)
    _check_lattice(lat, n, 0.6)
    top = lat.on("top")
    np.testing.assert_allclose(lat.points[top, 1], 2.0)
    assert np.all(np.isin(top, lat.surface))
    for name, coord, value in (("bottom", 1, 0.0), ("left", 0, -4.0), ("right", 0, 4.0)):
        np.testing.assert_allclose(lat.points[lat.on(name), coord], value, atol=1e-12)
    # corners carry two tags
    corners = np.intersect1d(lat.on("top"), lat.on("left", "right"))
    assert len(corners) == 2


def test_same_seed_gives_identical_bits_and_different_seeds_differ():
    a, b, c = build_disk(400, 1.0, 7), build_disk(400, 1.0, 7), build_disk(400, 1.0, 8)
    assert a.points.tobytes() == b.points.tobytes()
    assert a.bonds.tobytes() == b.bonds.tobytes()
    assert a.points.tobytes() != c.points.tobytes()
    w1, w2 = build_rect(300, 8.0, 2.0, 3), build_rect(300, 8.0, 2.0, 3)
    assert w1.points.tobytes() == w2.points.tobytes()


def test_lattice_arrays_are_read_only():
    lat = disk_lattice(40, 1.0, 0)
    with pytest.raises(ValueError):
        lat.points[0, 0] = 1.0


@pytest.mark.parametrize("md", [0.3, 0.5, 0.9, float("nan")])
def test_bad_min_distance_names_the_parameter(md):
    with pytest.raises(ValueError, match="min_distance"):
        build_disk(100, 1.0, 0, md)


def test_too_few_particles_are_refused():
    with pytest.raises(ValueError, match="n must be at least"):
        build_rect(20, 8.0, 2.0, 0)


def _permuted(lat, rng):
    """``lat`` with its particles in a random order (bonds keep i < j)."""
    from latticeimpact.model.lattice import Lattice
    order = rng.permutation(lat.n)
    new = np.empty(lat.n, dtype=np.int64)
    new[order] = np.arange(lat.n)
    b = np.sort(new[lat.bonds], axis=1)
    return Lattice(lat.points[order], b, lat.rest, new[lat.triangles], new[lat.surface],
                   lat.tags[order], lat.spacing)


@pytest.mark.parametrize("build", [lambda: build_disk(400, 1.0, 3),
                                   lambda: build_rect(2000, 8.0, 2.0, 4)])
def test_particles_are_numbered_along_the_hilbert_curve(build):
    """The numbering is a function of the point set alone (any order renumbers to the same
    bits), and it is local: a bond spans far fewer indices than in a random order."""
    from latticeimpact.model.lattice import hilbert_renumbered
    lat = build()
    again = hilbert_renumbered(_permuted(lat, np.random.default_rng(0)))
    for name in ("points", "bonds", "rest", "triangles", "surface", "tags"):
        np.testing.assert_array_equal(getattr(again, name), getattr(lat, name))
    assert np.all(np.diff(lat.bonds[:, 0]) >= 0)            # sorted by the first particle
    span = np.abs(np.diff(lat.bonds, axis=1)).mean()
    shuffled = _permuted(lat, np.random.default_rng(1))
    assert span < 0.2 * np.abs(np.diff(shuffled.bonds, axis=1)).mean()


RENUMBERING_RTOL = 1e-10
"""The numbering changes only the order of the force sums: measured on 16 impacts of
kuninaka2004 (K = 1, 2; three schemes; both disks) against the lattices' RSA order, every
observable moved by at most 1.0e-12 relative (the COR by 4.8e-14).  The bound leaves room."""


def test_a_random_numbering_changes_the_impact_only_by_the_summation_order(monkeypatch):
    from latticeimpact.model import system as system_module
    from latticeimpact.model.numerics import Numerics
    from latticeimpact.model.scene import preset
    from latticeimpact.runs.simulate import run_impact
    scene = preset("tiny", angle_deg=30.0, speed=LITERAL_SPEED)
    fields = ("cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "x_a", "x_c")
    numerics = Numerics(integrator="verlet", dt=0.01)
    a = run_impact(scene, numerics)
    rng = np.random.default_rng(5)
    for name in ("disk_lattice", "rect_lattice"):
        real = getattr(system_module, name)
        monkeypatch.setattr(system_module, name,
                            lambda *args, real=real: _permuted(real(*args), rng))
    system_module.build_system.cache_clear()
    b = run_impact(scene, numerics)
    system_module.build_system.cache_clear()
    assert b.steps == a.steps
    for f in fields:
        assert getattr(b, f) == pytest.approx(getattr(a, f), rel=RENUMBERING_RTOL), f
