"""Random mass-spring lattices (docs/conventions.md).

Construction, for a disk of radius R or a rectangle W x H holding ``n`` particles:

1. the mean spacing is that of a triangular lattice of the same density,
   ``a = sqrt(2 * area / (sqrt(3) * n))``;
2. boundary particles are placed on the boundary at spacing ``a`` (evenly on the circle with a
   random phase; on each side of the rectangle evenly between its corners);
3. the interior is filled by random sequential addition (RSA): uniform candidates are accepted
   when no particle lies closer than ``d_min = min_distance * a``;
4. bonds are the edges of the Delaunay triangulation, and each natural length is the initial
   edge length, so the body starts stress-free.

The boundary particles are the surface particles.  Output is bit-identical for a given seed:
candidates come from ``numpy.random.Generator(PCG64(seed))`` in fixed-size batches, and the
acceptance loop is sequential.

Arrays: ``points (n, 2)``, ``bonds (nb, 2)`` (int64, i < j), ``rest (nb,)``,
``surface (ns,)`` (particle indices), ``tags (n,)`` (int8 bit mask, see ``TAG_*``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from ._jit import kernel

TAG_TOP, TAG_BOTTOM, TAG_LEFT, TAG_RIGHT, TAG_CIRCLE = 1, 2, 4, 8, 16
TAG_NAMES = {"top": TAG_TOP, "bottom": TAG_BOTTOM, "left": TAG_LEFT, "right": TAG_RIGHT,
             "circle": TAG_CIRCLE}

_BATCH = 4096
_MAX_BATCHES = 2000


@dataclass(frozen=True, eq=False)
class Lattice:
    """A random lattice: particle positions, Delaunay bonds and natural lengths.

    Attributes
    ----------
    points : (n, 2) float64
    bonds : (nb, 2) int64, each row ``i < j``
    rest : (nb,) float64, natural lengths (the initial edge lengths)
    surface : (ns,) int64, indices of boundary particles, in boundary order
    tags : (n,) int8, bit mask of the boundary pieces a particle lies on (0 = interior)
    spacing : float, the nominal mean spacing ``a``
    """

    points: np.ndarray
    bonds: np.ndarray
    rest: np.ndarray
    surface: np.ndarray
    tags: np.ndarray
    spacing: float

    @property
    def n(self) -> int:
        return len(self.points)

    @property
    def mean_bond_length(self) -> float:
        return float(self.rest.mean())

    def on(self, *names: str) -> np.ndarray:
        """Indices of particles on any of the named boundary pieces (``"top"``, ``"left"``...)."""
        mask = 0
        for name in names:
            mask |= TAG_NAMES[name]
        return np.flatnonzero(self.tags & mask).astype(np.int64)


def nominal_spacing(area: float, n: int) -> float:
    """Spacing of a triangular lattice holding ``n`` particles on ``area``."""
    return float(np.sqrt(2.0 * area / (np.sqrt(3.0) * n)))


@kernel
def _rsa_accept(points, count, target, candidates, d_min, grid, cell, x0, y0):
    """Accept candidates in order while they keep ``d_min`` from every particle.

    ``grid`` is a (gx, gy) int64 array of particle indices (-1 = empty) with cells of size
    ``cell <= d_min / sqrt(2)``, so each cell holds at most one particle.  Returns the new count.
    """
    gx, gy = grid.shape
    reach = int(np.ceil(d_min / cell))
    d2 = d_min * d_min
    for k in range(candidates.shape[0]):
        if count >= target:
            break
        x = candidates[k, 0]
        y = candidates[k, 1]
        ci = int((x - x0) / cell)
        cj = int((y - y0) / cell)
        ok = True
        for i in range(max(ci - reach, 0), min(ci + reach + 1, gx)):
            for j in range(max(cj - reach, 0), min(cj + reach + 1, gy)):
                p = grid[i, j]
                if p >= 0:
                    dx = points[p, 0] - x
                    dy = points[p, 1] - y
                    if dx * dx + dy * dy < d2:
                        ok = False
                        break
            if not ok:
                break
        if ok:
            points[count, 0] = x
            points[count, 1] = y
            grid[ci, cj] = count
            count += 1
    return count


def _fill(boundary, n, d_min, bbox, sample, rng):
    """RSA-fill up to ``n`` particles around the fixed ``boundary`` points."""
    x0, y0, x1, y1 = bbox
    cell = d_min / np.sqrt(2.0) * 0.999
    grid = -np.ones((int((x1 - x0) / cell) + 1, int((y1 - y0) / cell) + 1), dtype=np.int64)
    points = np.empty((n, 2))
    nb = len(boundary)
    points[:nb] = boundary
    for k, (x, y) in enumerate(boundary):
        grid[int((x - x0) / cell), int((y - y0) / cell)] = k
    count = nb
    for _ in range(_MAX_BATCHES):
        if count >= n:
            return points
        count = _rsa_accept(points, count, n, sample(rng, _BATCH), d_min, grid, cell, x0, y0)
    raise ValueError(
        f"min_distance too large: random sequential addition placed {count} of {n} particles; "
        "use a smaller min_distance (RSA jams near 0.77)")


def _triangulate(points):
    tri = Delaunay(points)
    simplices = tri.simplices
    p = points[simplices]
    area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    simplices = simplices[area > 1e-12 * area.max()]
    edges = np.concatenate([simplices[:, [0, 1]], simplices[:, [1, 2]], simplices[:, [0, 2]]])
    edges = np.sort(edges, axis=1).astype(np.int64)
    n = len(points)
    # unique rows in lexicographic order, as unique keys i n + j (a 1D sort: ~10x faster)
    keys = np.unique(edges[:, 0] * n + edges[:, 1])
    bonds = np.column_stack([keys // n, keys % n])
    if np.count_nonzero(np.bincount(bonds.ravel(), minlength=n)) != n:
        raise RuntimeError("Delaunay triangulation left a particle without bonds")
    rest = np.hypot(*(points[bonds[:, 1]] - points[bonds[:, 0]]).T)
    return bonds, rest


def _frozen(lattice: Lattice) -> Lattice:
    for arr in (lattice.points, lattice.bonds, lattice.rest, lattice.surface, lattice.tags):
        arr.flags.writeable = False
    return lattice


def _check(n, min_distance, n_boundary):
    if not 0.5 < min_distance <= 0.75:
        raise ValueError(
            f"min_distance must be in (0.5, 0.75] times the spacing, got {min_distance}")
    if n < n_boundary + 1:
        raise ValueError(f"n must be at least {n_boundary + 1} for this shape, got {n}")


@functools.lru_cache(maxsize=64)
def disk_lattice(n: int, radius: float, seed: int, min_distance: float = 0.6) -> Lattice:
    """A random lattice of ``n`` particles filling a disk of ``radius`` centred at the origin.

    The boundary holds ``round(2 pi R / a)`` particles on the circle (tag ``circle``).
    """
    a = nominal_spacing(np.pi * radius**2, n)
    nb = max(int(round(2.0 * np.pi * radius / a)), 3)
    _check(n, min_distance, nb)
    rng = np.random.Generator(np.random.PCG64(seed))
    phase = rng.uniform(0.0, 2.0 * np.pi / nb)
    theta = phase + 2.0 * np.pi * np.arange(nb) / nb
    boundary = radius * np.column_stack([np.cos(theta), np.sin(theta)])

    def sample(rng, size):
        r = radius * np.sqrt(rng.uniform(0.0, 1.0, size))
        t = rng.uniform(0.0, 2.0 * np.pi, size)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])

    pad = 1e-9 * radius
    points = _fill(boundary, n, min_distance * a, (-radius - pad, -radius - pad,
                                                    radius + pad, radius + pad), sample, rng)
    bonds, rest = _triangulate(points)
    tags = np.zeros(n, dtype=np.int8)
    tags[:nb] = TAG_CIRCLE
    return _frozen(Lattice(points, bonds, rest, np.arange(nb, dtype=np.int64), tags, a))


@functools.lru_cache(maxsize=64)
def rect_lattice(n: int, width: float, height: float, seed: int,
                 min_distance: float = 0.6) -> Lattice:
    """A random lattice of ``n`` particles filling ``[-W/2, W/2] x [0, H]``.

    Each side holds evenly spaced particles at about the spacing ``a``, corners included; a
    corner carries the tags of both of its sides.  Surface order: bottom, right, top (right to
    left), left (top to bottom), i.e. counter-clockwise.
    """
    a = nominal_spacing(width * height, n)
    nx = max(int(round(width / a)), 1)
    ny = max(int(round(height / a)), 1)
    _check(n, min_distance, 2 * (nx + ny))
    rng = np.random.Generator(np.random.PCG64(seed))
    xs = np.linspace(-width / 2, width / 2, nx + 1)
    ys = np.linspace(0.0, height, ny + 1)
    bottom = np.column_stack([xs[:-1], np.zeros(nx)])
    right = np.column_stack([np.full(ny, width / 2), ys[:-1]])
    top = np.column_stack([xs[::-1][:-1], np.full(nx, height)])
    left = np.column_stack([np.full(ny, -width / 2), ys[::-1][:-1]])
    boundary = np.concatenate([bottom, right, top, left])
    nb = len(boundary)
    tags = np.zeros(n, dtype=np.int8)
    bx, by = boundary[:, 0], boundary[:, 1]
    eps = 1e-12 * max(width, height)
    tags[:nb] |= np.where(np.abs(by - height) < eps, TAG_TOP, 0).astype(np.int8)
    tags[:nb] |= np.where(np.abs(by) < eps, TAG_BOTTOM, 0).astype(np.int8)
    tags[:nb] |= np.where(np.abs(bx + width / 2) < eps, TAG_LEFT, 0).astype(np.int8)
    tags[:nb] |= np.where(np.abs(bx - width / 2) < eps, TAG_RIGHT, 0).astype(np.int8)

    def sample(rng, size):
        return np.column_stack([rng.uniform(-width / 2, width / 2, size),
                                rng.uniform(0.0, height, size)])

    pad = 1e-9 * max(width, height)
    points = _fill(boundary, n, min_distance * a,
                   (-width / 2 - pad, -pad, width / 2 + pad, height + pad), sample, rng)
    bonds, rest = _triangulate(points)
    return _frozen(Lattice(points, bonds, rest, np.arange(nb, dtype=np.int64), tags, a))
