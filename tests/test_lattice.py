"""Random lattices: construction rules of docs/conventions.md, determinism and bad input."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.spatial import cKDTree

from latticeimpact.model.lattice import disk_lattice, nominal_spacing, rect_lattice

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
