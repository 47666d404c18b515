"""The physics layer: every interaction formula, the contact law's rule and the units, once.

The bottom layer of the package: plain Python and NumPy, no numba.  The numba layer compiles
the pair formulas into its kernels (:mod:`latticeimpact.impl_numba.formulae`, as PySDM's
backend compiles its ``physics`` formulae); the straightforward reference kernels, the
frequency estimate, the presets and the validation cases call them as they are (they also
take NumPy arrays).  Changing a formula here changes it everywhere.

Units (docs/conventions.md): lengths in R, masses in m, velocities in c, the one-dimensional
sound speed of the disk lattice, times in R/c and energies in m c^2.
"""

from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np


def spring_energy(s, ka, kb):
    """Bond energy ``V(s) = ka s^2/2 + kb s^4/4`` at stretch ``s`` (seed, Sec. 2)."""
    s2 = s * s
    return 0.5 * ka * s2 + 0.25 * kb * s2 * s2


def spring_tension(s, ka, kb):
    """``dV/ds = (ka + kb s^2) s``: the bond's tension (> 0 pulls its ends together)."""
    return (ka + kb * s * s) * s


_TAN_PI_12 = 0.2679491924311227
_SQRT3 = 1.7320508075688772
_ATAN_G = (-0.3333333333333335, 0.2000000000000812, -0.14285714286724638, 0.11111111135139436,
           -0.090909059817232, 0.07692055471928588, -0.06658502958608642, 0.05744793185599907,
           -0.040515964018795286)
"""``(atan(t) - t) / t^3`` as a polynomial in ``z = t^2`` on ``|t| <= tan(pi/12)``: a least-
squares fit of degree 8 to that function (its Taylor series summed in extended precision) on
400 Chebyshev nodes; the polynomial's own error in atan is 8e-18 relative, below the
rounding of the operations around it (``tests/test_variants.py`` checks :func:`atan2`
against NumPy's)."""


def atan2(y, x):
    """``arctan2(y, x)`` in arithmetic alone: ``|y/x|`` is reduced to ``[0, 1]`` by symmetry
    and to ``|t| <= tan(pi/12)`` by ``atan t = pi/6 + atan((sqrt(3) t - 1) / (t + sqrt(3)))``,
    then a polynomial (:data:`_ATAN_G`).  Within one ulp of pi (4.4e-16) of NumPy's
    ``arctan2`` in absolute terms (measured on 2e6 random inputs; it is not correctly
    rounded, and for small angles it can be 4 ulps off relative to the angle).  The C library's ``atan2``
    is a scalar call of about 35 ns here; this is the same operations on every input, which
    the compiler runs four at a time in a contiguous loop.

    Scalars and arrays alike: each choice is a sum of both branches weighted by 0.0 and 1.0,
    which is exact for finite inputs; NaN or an infinite input gives NaN (a diverged run)."""
    ax = np.abs(x)
    ay = np.abs(y)
    steep = 1.0 * (ay > ax)
    hi = steep * ay + (1.0 - steep) * ax
    t = (steep * ax + (1.0 - steep) * ay) / (hi + 1.0 * (hi == 0.0))
    big = 1.0 * (t > _TAN_PI_12)
    t = (1.0 - big) * t + big * ((t * _SQRT3 - 1.0) / (t + _SQRT3))
    z = t * t
    c = _ATAN_G
    g = c[0] + z * (c[1] + z * (c[2] + z * (c[3] + z * (c[4] + z * (c[5] + z * (
        c[6] + z * (c[7] + z * c[8])))))))
    a = t + t * z * g + big * (math.pi / 6.0)
    a = (1.0 - steep) * a + steep * (0.5 * math.pi - a)
    back = 1.0 * (np.copysign(1.0, x) < 0.0)          # x = -0.0 too, as arctan2
    a = (1.0 - back) * a + back * (math.pi - a)
    return np.copysign(a, y)


def bend_angle(ux, uy, vx, vy):
    """The angle from ``u`` to ``v``, counter-clockwise, in [-pi, pi]: the angle at a
    triangle's vertex between its edges ``u`` and ``v`` (positive for a counter-clockwise
    triangle), by :func:`atan2`."""
    return atan2(ux * vy - uy * vx, ux * vx + uy * vy)


def bend_energy(d, kt):
    """Bond-bending energy ``V = kt (theta - theta0)^2 / 2`` at ``d = theta - theta0``; its
    derivative ``dV/dtheta = kt d``.  With ``dtheta/du = (u_y, -u_x)/|u|^2`` and
    ``dtheta/dv = (-v_y, v_x)/|v|^2`` for ``theta`` = :func:`bend_angle` ``(u, v)``."""
    return 0.5 * kt * d * d


ExpContact = namedtuple("ExpContact", "A lam rc u_cut f_cut")
"""The exponential contact law ``U(r) = A e^{-r/lam}`` cut at ``rc``, with ``U(rc)`` and
``-U'(rc)`` precomputed for the shift (the kernels' form of a
:class:`latticeimpact.model.scene.Contact`)."""


def exp_contact(A, lam, rc) -> ExpContact:
    """The kernels' contact law for amplitude ``A``, range ``lam`` and cutoff ``rc``."""
    A, lam, rc = float(A), float(lam), float(rc)
    return ExpContact(A, lam, rc, A * math.exp(-rc / lam), A / lam * math.exp(-rc / lam))


def contact_pair(r, law):
    """Shifted-force contact at distance ``r < law.rc``: ``(U_s(r), -dU_s/dr)``.

    ``U_s(r) = U(r) - U(rc) - (r - rc) U'(rc)`` with ``U = A e^{-r/lam}``, so that both the
    energy and the force vanish continuously at the cutoff (a plain cut would break energy
    conservation at every crossing; Allen & Tildesley, *Computer Simulation of Liquids*,
    Sec. 5.2.3).
    """
    u = law.A * np.exp(-r / law.lam)
    return u - law.u_cut + (r - law.rc) * law.f_cut, u / law.lam - law.f_cut


def contact_curvature(r, law):
    """``U_s''(r) = A e^{-r/lam} / lam^2``: the pair stiffness (the shift is linear in r)."""
    return law.A * math.exp(-r / law.lam) / law.lam**2


def closest_approach(energy, law):
    """The smallest pair distance that ``energy`` can reach: ``U_s(r) = energy`` (0 if
    ``U_s(0) <= energy``), by bisection."""
    u_s = contact_pair
    if u_s(0.0, law)[0] <= energy:
        return 0.0
    lo, hi = 0.0, law.rc
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if u_s(mid, law)[0] > energy else (lo, mid)
    return hi


def kinetic_energy(mass, vel) -> float:
    """``sum m v^2 / 2`` of particles with masses ``(n,)`` and velocities ``(n, 2)``."""
    return float(0.5 * (np.asarray(mass)[:, None] * np.asarray(vel) ** 2).sum())


def sound_speed(spacing, ka, mass=1.0) -> float:
    """One-dimensional sound speed ``l sqrt(ka / m)`` of a lattice of mean bond length ``l``."""
    return spacing * math.sqrt(ka / mass)


@dataclass(frozen=True)
class ContactRule:
    """How a preset sets the contact law from a reference spacing ``l`` and stiffness ``k``.

    ``lam = lam_over_l * l``, ``rc = rc_over_l * l``, and ``A`` such that the pair force at
    ``r = core_over_l * l`` equals ``k l``: a hard core at half a spacing by default, so that a
    surface particle cannot slip between two neighbours of the other surface.  The cut force
    at ``rc`` is then ``e^{-(rc - core)/lam} = e^{-10}`` of the core force.
    """

    lam_over_l: float = 0.1
    rc_over_l: float = 1.5
    core_over_l: float = 0.5

    def parameters(self, spacing: float, k_core: float) -> dict:
        """``A``, ``lam`` and ``rc`` for reference spacing ``spacing`` and core stiffness
        ``k_core``."""
        lam = self.lam_over_l * spacing
        A = k_core * spacing * lam * math.exp(self.core_over_l * spacing / lam)
        return {"A": A, "lam": lam, "rc": self.rc_over_l * spacing}


@dataclass(frozen=True)
class Units:
    """The reference lengths that fix a preset's units, kept on its scene.

    ``spacing_disk`` is the mean natural bond length of the preset's disk lattice at the
    reference seed; ``k_a,disk = m c^2 / spacing_disk^2`` makes c its sound speed.
    ``spacing_wall`` is the same for the wall lattice, for the wall's nominal sound speed.
    Each sample's own lattice differs from these by its seed-to-seed spread (~0.2 %); results
    report their measured ratios.
    """

    spacing_disk: float
    spacing_wall: float

    def c_wall(self, ka_wall: float, mass: float = 1.0) -> float:
        """The wall's nominal sound speed, c."""
        return sound_speed(self.spacing_wall, ka_wall, mass)
