"""Statics of a lattice: the band test and a quasi-static contact, on its harmonic stiffness
(:func:`latticeimpact.model.stiffness.stiffness_matrix`).

Band test (docs/conventions.md): a strip ``[0, L] x [-w/2, w/2]`` of the random lattice, built by
this package's own generator with a body's density, spring constant and minimum distance, is
pulled by its grips and relaxed statically (the quartic term vanishes to first order at rest),
then measured by the protocol of :mod:`fem_reference.protocol`, the same as the FEM band test
(``clamped`` grips, or ``sliding`` ones with one particle of the left grip also held
vertically, against the rigid translation).

Quasi-static contact (:func:`lattice_tilt`): the wall lattice pressed by a sliding rigid
circle, solved with the FEM's active-set method on the lattice's own stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial

import numpy as np
from scipy.optimize import brentq
from scipy.sparse.linalg import spsolve

from fem_reference.active_set import influence, solve_active_set
from fem_reference.protocol import GRIPS, STRAIN, check_aspect, gauge_mask, strain_fit

from latticeimpact.model.lattice import rect_lattice, triangle_angles
from latticeimpact.model.scene import preset
from latticeimpact.model.stiffness import stiffness_matrix

from .sweep import map_jobs


@dataclass(frozen=True)
class BandResult:
    nu_gauge: float
    nu_average: float
    E_gauge: float
    E_average: float
    grips: str
    aspect: float
    n: int


def _solve(K, fixed_dofs, fixed_values, ndof):
    free = np.setdiff1d(np.arange(ndof), fixed_dofs)
    u = np.zeros(ndof)
    u[fixed_dofs] = fixed_values
    rhs = -K[free][:, fixed_dofs] @ fixed_values
    u[free] = spsolve(K[free][:, free].tocsc(), rhs)
    return u


BAND_MAX_PARTICLES = 200_000
"""The most particles a band test's strip may hold: about a gigabyte and 20 s to solve."""
BAND_BYTES_PER_PARTICLE = 5e3
BAND_SECONDS_PER_PARTICLE = 8e-5
"""About what a band test costs per particle of its strip (lattice, stiffness, sparse
solve), for the up-front estimates only."""
MAX_BAND_SEEDS = 1000


@dataclass(frozen=True)
class BandPlan:
    """A band test sized before it runs: ``particles`` per strip, and about the ``memory``
    (bytes) and ``seconds`` of one strip's test."""

    particles: int
    memory: float
    seconds: float


def plan_band(density, aspect, width=2.0, grips="clamped") -> BandPlan:
    """Check a band test before any lattice is built: its grips, its aspect
    (:data:`fem_reference.protocol.ASPECT_RANGE`) and its particle count
    (:data:`BAND_MAX_PARTICLES`); ``ValueError`` naming the bound and the estimate."""
    if grips not in GRIPS:
        raise ValueError(f"grips must be one of {', '.join(GRIPS)}, got {grips!r}")
    check_aspect(aspect)
    n = int(round(density * aspect * width * width))
    size = BandPlan(n, n * BAND_BYTES_PER_PARTICLE, n * BAND_SECONDS_PER_PARTICLE)
    if n > BAND_MAX_PARTICLES:
        raise ValueError(f"the band at aspect {aspect:g} would hold {n} particles (about "
                         f"{size.memory / 2**30:.2g} GiB and {size.seconds:.0f} s per seed); the "
                         f"bound is {BAND_MAX_PARTICLES} particles: lower the aspect or the "
                         "refinement")
    return size


def band_test(density, ka, seed, *, aspect=4.0, width=2.0, grips="clamped",
              min_distance=0.6, k_theta=0.0) -> BandResult:
    """Band test of a random-lattice strip ``aspect * width`` long.

    ``density`` is the body's particles per unit area (R^-2), ``ka`` its spring constant,
    ``k_theta`` its bond-bending stiffness (on every triangle angle; 0: central springs).
    Sized first by :func:`plan_band` (``ValueError`` beyond its bounds).
    """
    n = plan_band(density, aspect, width, grips).particles
    length = aspect * width
    lat = rect_lattice(n, length, width, seed, min_distance)
    pts = lat.points + [length / 2, -width / 2]          # [0, L] x [-w/2, w/2]
    K = stiffness_matrix(pts, lat.bonds, ka, triangle_angles(lat.triangles) if k_theta else None,
                         k_theta)
    left, right = lat.on("left"), lat.on("right")
    disp = STRAIN * length
    if grips == "clamped":
        dofs = np.concatenate([2 * left, 2 * left + 1, 2 * right, 2 * right + 1])
        vals = np.concatenate([np.zeros(2 * len(left)), np.full(len(right), disp),
                               np.zeros(len(right))])
    else:
        anchor = left[np.argmin(np.abs(pts[left, 1]))]
        dofs = np.concatenate([2 * left, 2 * right, [2 * anchor + 1]])
        vals = np.concatenate([np.zeros(len(left)), np.full(len(right), disp), [0.0]])
    u = _solve(K, dofs, vals, 2 * lat.n).reshape(-1, 2)
    force = (K @ u.ravel()).reshape(-1, 2)[right, 0].sum()
    g = gauge_mask(pts[:, 0], length)
    exx_g, eyy_g = strain_fit(pts[g], u[g])
    _, eyy_a = strain_fit(pts, u)
    sigma = force / width
    return BandResult(nu_gauge=-eyy_g / exx_g, nu_average=-eyy_a / STRAIN,
                      E_gauge=sigma / exx_g, E_average=sigma / STRAIN, grips=grips,
                      aspect=aspect, n=lat.n)


def body_band(scene, body, seeds=10, *, workers=None, **kwargs) -> dict:
    """Band test of a scene's ``disk`` or ``wall`` lattice over ``seeds`` seeds:
    mean and sd of nu (gauge and average) and E.  The seeds run over ``workers`` processes
    (None: those of an enclosing :func:`latticeimpact.runs.sweep.shared_pool`, else this
    one); no number depends on it."""
    if body == "disk":
        density = scene.disk.n / (np.pi * scene.disk.radius**2)
        mat, md = scene.disk.material, scene.disk.min_distance
    elif body == "wall":
        density = scene.wall.n / (scene.wall.width * scene.wall.height)
        mat, md = scene.wall.material, scene.wall.min_distance
    else:
        raise ValueError(f"body must be disk or wall, got {body!r}")
    check_band_seeds(seeds)
    plan_band(density, kwargs.get("aspect", 4.0), grips=kwargs.get("grips", "clamped"))
    one = partial(band_test, density, mat.ka, min_distance=md, k_theta=mat.k_theta, **kwargs)
    res = map_jobs(one, range(seeds), workers)
    out = {"body": body, "seeds": seeds, "ka": mat.ka, "density": density,
           "grips": res[0].grips, "aspect": res[0].aspect, "n": res[0].n}
    for name in ("nu_gauge", "nu_average", "E_gauge", "E_average"):
        v = np.array([getattr(r, name) for r in res])
        out[f"{name}_mean"], out[f"{name}_sd"] = float(v.mean()), float(v.std(ddof=1))
    out["nu_mean"], out["nu_sd"] = out["nu_gauge_mean"], out["nu_gauge_sd"]
    out["E_mean"], out["E_sd"] = out["E_gauge_mean"], out["E_gauge_sd"]
    return out


def check_band_seeds(seeds):
    """``ValueError`` unless ``seeds`` is an integer in ``[2, MAX_BAND_SEEDS]`` (a spread
    needs two)."""
    if not (isinstance(seeds, int) and 2 <= seeds <= MAX_BAND_SEEDS):
        raise ValueError(f"seeds must be an integer in [2, {MAX_BAND_SEEDS}], got {seeds!r}")


@dataclass(frozen=True)
class AngularFit:
    """The bond-bending ratio ``k_theta / (k_a l^2)`` at which a body's band test gives
    ``target`` (gauge nu2D, mean over ``seeds`` lattices), and the nu measured there."""

    preset: str
    body: str
    target: float
    ratio: float
    nu: float
    nu_sd: float
    seeds: int


ANGULAR_RATIO_RANGE = (0.0, 1.0)


def angular_ratio_for_nu(preset_name, body, target, seeds=10, xtol=1e-3) -> AngularFit:
    """Solve ``nu2D(ratio) = target`` for a preset's ``disk`` or ``wall`` by Brent's method
    on :data:`ANGULAR_RATIO_RANGE`, with the same ``seeds`` lattices at every ratio (so the
    mean is a smooth, decreasing function of the ratio: bending stiffens only shear)."""

    def nu(ratio):
        return body_band(preset(preset_name, angular_ratio=ratio), body, seeds=seeds)

    lo, hi = (nu(r)["nu_mean"] for r in ANGULAR_RATIO_RANGE)
    if not hi < target < lo:
        raise ValueError(f"target nu {target} is outside the range the bending springs reach: "
                         f"nu2D = {hi:.3f} to {lo:.3f} over k_theta/(k_a l^2) in "
                         f"{ANGULAR_RATIO_RANGE}")
    ratio = brentq(lambda r: nu(r)["nu_mean"] - target, *ANGULAR_RATIO_RANGE, xtol=xtol)
    at = nu(ratio)
    return AngularFit(preset_name, body, float(target), float(ratio), at["nu_mean"],
                      at["nu_sd"], seeds)


def lattice_tilt(wall_lattice, ka, mu, load, R=1.0, fixed=("left", "right", "bottom"),
                 k_theta=0.0):
    """The same quasi-static sliding contact on a random lattice instead of a continuum.

    The wall lattice (top at its maximum y) with its harmonic stiffness at rest
    (:func:`stiffness_matrix`) replaces the FEM model; the rigid circle acts on the
    top-surface particles, solved by :func:`fem_reference.active_set.solve_active_set`.
    Returns the linear-gap :class:`~fem_reference.active_set.ContactSolution`.
    """
    pts = wall_lattice.points - [0.0, wall_lattice.points[:, 1].max()]
    K = stiffness_matrix(pts, wall_lattice.bonds, ka,
                         triangle_angles(wall_lattice.triangles) if k_theta else None, k_theta)
    fixed_nodes = wall_lattice.on(*fixed)
    free = np.setdiff1d(np.arange(2 * wall_lattice.n),
                        np.concatenate([2 * fixed_nodes, 2 * fixed_nodes + 1]))
    top = np.setdiff1d(wall_lattice.on("top"), fixed_nodes)
    top = top[np.argsort(pts[top, 0])]
    tdofs = np.column_stack([2 * top, 2 * top + 1])
    Gx, Gy, *_ = influence(K, free, tdofs, mu)
    xt = pts[top, 0]
    h = float(np.diff(xt).mean())
    E = ka                       # only scales the complementarity test, not the solution
    return solve_active_set(Gx, Gy, xt, np.gradient(xt), load, None, R, E, h, "linear", mu)
