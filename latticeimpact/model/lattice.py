"""Random mass-spring lattices (docs/conventions.md).

Construction, for a disk of radius R or a rectangle W x H holding ``n`` particles:

1. the mean spacing is that of a triangular lattice of the same density,
   ``a = sqrt(2 * area / (sqrt(3) * n))``;
2. boundary particles are placed on the boundary at spacing ``a`` (evenly on the circle with a
   random phase; on each side of the rectangle evenly between its corners);
3. the interior is filled by random sequential addition (RSA): uniform candidates are accepted
   when no particle lies closer than ``d_min = min_distance * a``;
4. bonds are the edges of the Delaunay triangulation, and each natural length is the initial
   edge length, so the body starts stress-free;
5. the particles are numbered along a Hilbert curve through the body's bounding square
   (:func:`hilbert_order`) and the bonds sorted by their first particle, so that particles
   near in space are near in memory: a bond loop over 38 400 particles in the RSA's order is
   1.5x slower than along a space-filling curve.

The contact surface (the circle, the rectangle's top) is built in one of two ways
(:data:`SURFACES`):

- ``"row"`` (the default): the boundary row of step 2; its particles are the surface;
- ``"random"``: no row there.  The RSA points fill the body up to that edge, and the surface
  is the outer layer of the triangulation: boundary triangles whose circumradius exceeds the
  spacing ``a`` (the long, flat slivers that the convex hull spans across a random edge) are
  peeled off, and the vertices of the remaining boundary edges on that side are the surface.
  The rectangle keeps its rows on the other three sides (they are held fixed in a scene).

:func:`roughness` measures a surface from the lattice itself.  Output is bit-identical for a
given seed: candidates come from ``numpy.random.Generator(PCG64(seed))`` in fixed-size
batches, and the acceptance loop is sequential.

Arrays: ``points (n, 2)``, ``bonds (nb, 2)`` (int64, i < j), ``rest (nb,)``,
``triangles (nt, 3)`` (int64, counter-clockwise), ``surface (ns,)`` (particle indices, in
boundary order), ``tags (n,)`` (int8 bit mask, see ``TAG_*``).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from latticeimpact.impl_numba import rsa_accept

TAG_TOP, TAG_BOTTOM, TAG_LEFT, TAG_RIGHT, TAG_CIRCLE = 1, 2, 4, 8, 16
TAG_NAMES = {"top": TAG_TOP, "bottom": TAG_BOTTOM, "left": TAG_LEFT, "right": TAG_RIGHT,
             "circle": TAG_CIRCLE}

SURFACES = ("row", "random")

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
    triangles : (nt, 3) int64, the triangulation's triangles, counter-clockwise
    surface : (ns,) int64, indices of boundary particles, in boundary order
    tags : (n,) int8, bit mask of the boundary pieces a particle lies on (0 = interior)
    spacing : float, the nominal mean spacing ``a``
    """

    points: np.ndarray
    bonds: np.ndarray
    rest: np.ndarray
    triangles: np.ndarray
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
        count = rsa_accept(points, count, n, sample(rng, _BATCH), d_min, grid, cell, x0, y0)
    raise ValueError(
        f"min_distance too large: random sequential addition placed {count} of {n} particles; "
        "use a smaller min_distance (RSA jams near 0.77)")


def _triangulate(points, peel=None, keep=None):
    """Delaunay bonds, natural lengths and counter-clockwise triangles of ``points``.

    With ``peel`` (a length), boundary triangles whose circumradius exceeds it are removed,
    repeatedly, as long as no particle is left without a triangle (see the module notes);
    triangles with a vertex in the mask ``keep`` stay.
    """
    simplices = Delaunay(points).simplices
    p = points[simplices]
    cross = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
             - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    flat = np.abs(cross) <= 1e-12 * np.abs(cross).max()
    simplices = np.where((cross < 0)[:, None], simplices[:, [0, 2, 1]], simplices)[~flat]
    if peel is not None:
        simplices = _peeled(points, simplices, peel, keep)
    n = len(points)
    # unique rows in lexicographic order, as unique keys i n + j (a 1D sort: ~10x faster)
    keys = np.unique(_edge_keys(simplices.astype(np.int64), n))
    bonds = np.column_stack([keys // n, keys % n])
    if np.count_nonzero(np.bincount(bonds.ravel(), minlength=n)) != n:
        raise RuntimeError("Delaunay triangulation left a particle without bonds")
    rest = np.hypot(*(points[bonds[:, 1]] - points[bonds[:, 0]]).T)
    return bonds, rest, simplices.astype(np.int64)


def _edge_keys(tri, n):
    e = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    return e[:, 0] * n + e[:, 1]


def boundary_edges(triangles, n):
    """``(ne, 2)`` edges that belong to exactly one triangle."""
    keys, counts = np.unique(_edge_keys(triangles, n), return_counts=True)
    once = keys[counts == 1]
    return np.column_stack([once // n, once % n])


def _circumradius(p):
    a = np.hypot(*(p[:, 1] - p[:, 2]).T)
    b = np.hypot(*(p[:, 0] - p[:, 2]).T)
    c = np.hypot(*(p[:, 0] - p[:, 1]).T)
    area2 = np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                   - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    return a * b * c / (2.0 * area2)


def _peeled(points, tri, limit, keep):
    n = len(points)
    radius = _circumradius(points[tri])
    if keep is not None:
        radius = np.where(keep[tri].any(axis=1), 0.0, radius)
    while True:
        keys = _edge_keys(tri, n)
        uniq, inverse, counts = np.unique(keys, return_inverse=True, return_counts=True)
        on_boundary = (counts[inverse] == 1).reshape(3, -1).any(axis=0)
        uses = np.bincount(tri.ravel(), minlength=n)
        lonely = (uses[tri] == 1).any(axis=1)
        drop = on_boundary & (radius > limit) & ~lonely
        if not drop.any():
            return tri
        # one triangle per vertex per pass, so that no vertex loses its last triangle
        first = np.zeros(n, dtype=bool)
        chosen = np.zeros(len(tri), dtype=bool)
        for t in np.flatnonzero(drop):
            if not first[tri[t]].any():
                chosen[t] = True
                first[tri[t]] = True
        tri, radius = tri[~chosen], radius[~chosen]


def _outline(points, triangles, candidates):
    """The boundary vertices among ``candidates`` (a mask)."""
    edges = boundary_edges(triangles, len(points))
    on = np.zeros(len(points), dtype=bool)
    on[edges.ravel()] = True
    return np.flatnonzero(on & candidates)


HILBERT_BITS = 16
"""Bits per coordinate of the Hilbert curve's grid (65 536 cells a side)."""


def hilbert_order(points: np.ndarray, bits: int = HILBERT_BITS) -> np.ndarray:
    """The permutation that sorts ``points`` (n, 2) along a Hilbert curve through their
    bounding square, gridded ``2**bits`` cells a side (ties, points in one cell, keep their
    order).  The curve's index of a cell is the usual one (Hilbert 1891; the iterative
    ``xy2d`` of Warren's *Hacker's Delight*, 2nd ed., section 16-2), vectorised."""
    lo = points.min(axis=0)
    side = float((points.max(axis=0) - lo).max()) or 1.0
    cells = 1 << bits
    g = np.minimum(((points - lo) / side * cells).astype(np.int64), cells - 1)
    x, y = g[:, 0].copy(), g[:, 1].copy()
    d = np.zeros(len(points), dtype=np.int64)
    s = cells >> 1
    while s > 0:
        rx = (x & s) > 0
        ry = (y & s) > 0
        d += s * s * ((3 * rx) ^ ry)
        flip = ~ry & rx                       # rotate the quadrant so the curve joins up
        x = np.where(flip, cells - 1 - x, x)
        y = np.where(flip, cells - 1 - y, y)
        swap = ~ry
        x, y = np.where(swap, y, x), np.where(swap, x, y)
        s >>= 1
    return np.argsort(d, kind="stable")


def hilbert_renumbered(lattice: Lattice) -> Lattice:
    """The same lattice with its particles in :func:`hilbert_order`: every index array is
    mapped, the bonds re-sorted by (first, second) particle with ``i < j``, the triangles and
    the surface kept in their order (each triangle still counter-clockwise)."""
    order = hilbert_order(lattice.points)
    new = np.empty(lattice.n, dtype=np.int64)
    new[order] = np.arange(lattice.n)
    b = new[lattice.bonds]
    swap = b[:, 0] > b[:, 1]
    b[swap] = b[swap][:, ::-1]
    by = np.lexsort((b[:, 1], b[:, 0]))
    return Lattice(lattice.points[order], b[by], lattice.rest[by], new[lattice.triangles],
                   new[lattice.surface], lattice.tags[order], lattice.spacing)


def _frozen(lattice: Lattice) -> Lattice:
    for arr in (lattice.points, lattice.bonds, lattice.rest, lattice.triangles, lattice.surface,
                lattice.tags):
        arr.flags.writeable = False
    return lattice


def _check(n, min_distance, n_boundary, surface):
    if surface not in SURFACES:
        raise ValueError(f"surface must be one of {', '.join(SURFACES)}, got {surface!r}")
    if not 0.5 < min_distance <= 0.75:
        raise ValueError(
            f"min_distance must be in (0.5, 0.75] times the spacing, got {min_distance}")
    if n < n_boundary + 1:
        raise ValueError(f"n must be at least {n_boundary + 1} for this shape, got {n}")


@functools.lru_cache(maxsize=64)
def disk_lattice(n: int, radius: float, seed: int, min_distance: float = 0.6,
                 surface: str = "row") -> Lattice:
    """A random lattice of ``n`` particles filling a disk of ``radius`` centred at the origin.

    With ``surface="row"`` the boundary holds ``round(2 pi R / a)`` particles on the circle;
    with ``"random"``, the surface is the outer layer of the triangulation (module notes).
    Surface particles carry the tag ``circle`` and are listed counter-clockwise.
    """
    a = nominal_spacing(np.pi * radius**2, n)
    nb = max(int(round(2.0 * np.pi * radius / a)), 3)
    _check(n, min_distance, nb, surface)
    rng = np.random.Generator(np.random.PCG64(seed))
    phase = rng.uniform(0.0, 2.0 * np.pi / nb)
    theta = phase + 2.0 * np.pi * np.arange(nb) / nb
    boundary = radius * np.column_stack([np.cos(theta), np.sin(theta)])
    if surface == "random":
        boundary = boundary[:0]

    def sample(rng, size):
        r = radius * np.sqrt(rng.uniform(0.0, 1.0, size))
        t = rng.uniform(0.0, 2.0 * np.pi, size)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])

    pad = 1e-9 * radius
    points = _fill(boundary, n, min_distance * a, (-radius - pad, -radius - pad,
                                                    radius + pad, radius + pad), sample, rng)
    if surface == "row":
        bonds, rest, tri = _triangulate(points)
        surf = np.arange(nb, dtype=np.int64)
    else:
        bonds, rest, tri = _triangulate(points, peel=a)
        surf = _outline(points, tri, np.ones(n, dtype=bool))
        surf = surf[np.argsort(np.arctan2(points[surf, 1], points[surf, 0]))]
    tags = np.zeros(n, dtype=np.int8)
    tags[surf] = TAG_CIRCLE
    return _frozen(hilbert_renumbered(Lattice(points, bonds, rest, tri, surf, tags, a)))


@functools.lru_cache(maxsize=64)
def rect_lattice(n: int, width: float, height: float, seed: int,
                 min_distance: float = 0.6, surface: str = "row") -> Lattice:
    """A random lattice of ``n`` particles filling ``[-W/2, W/2] x [0, H]``.

    Each side holds evenly spaced particles at about the spacing ``a``, corners included; a
    corner carries the tags of both of its sides.  Surface order: bottom, right, top (right to
    left), left (top to bottom), i.e. counter-clockwise.  With ``surface="random"`` the top
    has no row (only its two corners): its particles (tag ``top``) are the outer layer of the
    triangulation between the corners (module notes), and ``surface`` lists the rows of the
    other sides, then the top from right to left.
    """
    a = nominal_spacing(width * height, n)
    nx = max(int(round(width / a)), 1)
    ny = max(int(round(height / a)), 1)
    _check(n, min_distance, 2 * (nx + ny), surface)
    rng = np.random.Generator(np.random.PCG64(seed))
    xs = np.linspace(-width / 2, width / 2, nx + 1)
    ys = np.linspace(0.0, height, ny + 1)
    bottom = np.column_stack([xs[:-1], np.zeros(nx)])
    right = np.column_stack([np.full(ny, width / 2), ys[:-1]])
    top = np.column_stack([xs[::-1][:-1], np.full(nx, height)])
    if surface == "random":
        top = top[:1]                                     # the top-right corner only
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
    if surface == "row":
        bonds, rest, tri = _triangulate(points)
        return _frozen(hilbert_renumbered(Lattice(points, bonds, rest, tri,
                                           np.arange(nb, dtype=np.int64), tags, a)))
    sides = (tags & (TAG_LEFT | TAG_RIGHT | TAG_BOTTOM)) != 0
    corners = np.abs(points[:, 1] - height) < eps
    bonds, rest, tri = _triangulate(points, peel=a, keep=sides & ~corners)
    top_row = _outline(points, tri, ~sides | corners)
    top_row = top_row[np.argsort(-points[top_row, 0])]
    tags[top_row] |= TAG_TOP
    rows = np.flatnonzero(sides & ~(tags & TAG_TOP).astype(bool))
    return _frozen(hilbert_renumbered(Lattice(points, bonds, rest, tri,
                                           np.concatenate([rows, top_row]), tags, a)))


def triangle_angles(triangles) -> np.ndarray:
    """``(3 nt, 3)`` rows ``(i, j, k)``: every angle of the counter-clockwise ``triangles``, at
    vertex ``k`` from the edge to ``i`` to the edge to ``j`` (so each lies in (0, pi))."""
    t = np.asarray(triangles)
    return np.concatenate([t[:, [1, 2, 0]], t[:, [2, 0, 1]], t[:, [0, 1, 2]]]).astype(np.int64)


@dataclass(frozen=True)
class Roughness:
    """A contact surface measured from its particles.

    ``rms`` is the root-mean-square height about the mean line (the circle of mean radius,
    or the wall's mean top height); ``correlation_length`` the lag along the surface at which
    the height autocorrelation first falls below 1/e (``None`` for a surface of zero
    height variance, such as a row); ``gap_mean`` and ``gap_sd`` the distances between
    neighbouring surface particles.  Lengths in the lattice's units.
    """

    count: int
    rms: float
    correlation_length: float | None
    gap_mean: float
    gap_sd: float


def roughness(lattice: Lattice, body: str) -> Roughness:
    """The roughness of the contact surface of a ``"disk"`` (centred at the origin) or a
    ``"wall"`` (its ``top``) lattice."""
    if body == "disk":
        idx = lattice.surface
        p = lattice.points[idx]
        r, phi = np.hypot(p[:, 0], p[:, 1]), np.arctan2(p[:, 1], p[:, 0])
        order = np.argsort(phi)
        s, h, period = phi[order] * r.mean(), r[order] - r.mean(), 2.0 * np.pi * r.mean()
        closed = np.vstack([p[order], p[order][:1]])
    elif body == "wall":
        idx = lattice.on("top")
        p = lattice.points[idx]
        order = np.argsort(p[:, 0])
        s, h, period = p[order, 0], p[order, 1] - p[:, 1].mean(), None
        closed = p[order]
    else:
        raise ValueError(f"body must be disk or wall, got {body!r}")
    gaps = np.hypot(*np.diff(closed, axis=0).T)
    rms = float(np.sqrt(np.mean(h**2)))
    return Roughness(len(idx), rms, _correlation_length(s, h, period, lattice.spacing),
                     float(gaps.mean()), float(gaps.std(ddof=1)))


def _correlation_length(s, h, period, spacing):
    """First lag at which the autocorrelation of the profile ``h(s)`` (sorted ``s``; periodic
    with ``period`` if given) falls below 1/e, on a grid of ``spacing / 8``."""
    if np.sqrt(np.mean(h**2)) < 1e-9 * spacing:
        return None
    step = spacing / 8.0
    if period is not None:
        grid = np.arange(s[0], s[0] + period, step)
        y = np.interp(grid, s, h, period=period)
        y = y - y.mean()
        spec = np.fft.rfft(y)
        acf = np.fft.irfft(spec * np.conj(spec), n=len(y))[: len(y) // 2] / len(y)
    else:
        grid = np.arange(s[0], s[-1], step)
        y = np.interp(grid, s, h)
        y = y - y.mean()
        acf = (np.correlate(y, y, mode="full")[len(y) - 1:] / np.arange(len(y), 0, -1))
        acf = acf[: len(y) // 2]
    below = np.flatnonzero(acf < acf[0] / np.e)
    return float(below[0] * step) if len(below) else None
