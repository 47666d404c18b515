"""A rigid mass striking the free end of an elastic bar whose other end is fixed: d'Alembert's
closed form (the Saint-Venant / Boussinesq mass-bar problem).

References
----------
- W. Goldsmith, *Impact* (Arnold 1960; Dover 2001), ch. 3 (longitudinal impact of a mass on a
  bar), and Timoshenko & Goodier, *Theory of Elasticity* (3rd ed. 1970), §143 (the same
  problem, after Saint-Venant and Boussinesq).

Set-up.  A bar of length ``L``, cross-section ``A`` (per unit thickness in 2D: the strip's
width), modulus ``E`` and density ``rho`` (mass per volume; per area in 2D), wave speed
``c = sqrt(E / rho)`` and impedance ``Z = rho c A``, is fixed at ``x = L`` and struck at
``x = 0`` by a rigid mass ``M`` moving into it at ``V0``.

Solution.  ``u(x, t) = f(t - x/c) + g(t + x/c)``; the fixed end gives ``g(s) = -f(s - T)``
with ``T = 2L/c``, so with ``phi = f'`` the struck end moves at ``V(t) = phi(t) - phi(t - T)``
and the bar pushes the mass back with ``F(t) = Z (phi(t) + phi(t - T))``.  Newton's law for
the mass, ``M V' = -F``, is the delay equation

    M phi'(t) + Z phi(t) = M phi'(t - T) - Z phi(t - T).

On the n-th interval ``t = nT + s``, ``0 <= s < T``, ``phi = exp(-beta s) p_n(s)`` with
``beta = Z / M`` and polynomials ``p_n`` of degree n:

    p_0 = V0,   p_n' = p_{n-1}' - 2 beta p_{n-1},
    p_n(0) = p_{n-1}(0) + exp(-beta T) (p_{n-1}(T) - p_{n-2}(T))   (V continuous at nT).

The contact ends at the first zero of ``F``, and the mass leaves with ``V`` there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Polynomial


@dataclass(frozen=True)
class MassOnBar:
    """The closed form of one impact; times from the first touch."""

    mass: float
    impedance: float        # Z = rho c A
    period: float           # T = 2 L / c, the wave's round trip
    speed: float            # V0 > 0, into the bar
    polys: tuple            # p_0 ... p_n, one per round trip up to the separation
    duration: float         # first zero of the force
    rebound: float          # V after the contact (< 0: the mass moves back)

    @property
    def cor(self) -> float:
        """``e = -V(after) / V0``."""
        return -self.rebound / self.speed

    def force(self, t):
        """Contact force ``F(t)`` on the mass (>= 0, pushing it back); zero after the
        separation.  ``t`` may be an array."""
        t = np.asarray(t, dtype=float)
        out = np.zeros_like(t)
        beta = self.impedance / self.mass
        for n, p in enumerate(self.polys):
            prev = self.polys[n - 1] if n else Polynomial([0.0])
            on = (t >= n * self.period) & (t < (n + 1) * self.period) & (t <= self.duration)
            s = t[on] - n * self.period
            out[on] = self.impedance * np.exp(-beta * s) * (p(s) + prev(s))
        return out

    def impulse(self) -> float:
        """``int F dt = M (V0 - V(after))``."""
        return self.mass * (self.speed - self.rebound)


def mass_on_bar(mass, E, rho, area, length, speed, max_periods=200) -> MassOnBar:
    """d'Alembert's solution of the mass-bar impact (see the module docstring).

    Parameters
    ----------
    mass : striker mass M; E, rho : the bar's modulus and density; area : its cross-section
    length : L (fixed at x = L); speed : V0 > 0 into the bar
    max_periods : refuse (ValueError) a contact longer than this many round trips ``2L/c``
    """
    for name, value in (("mass", mass), ("E", E), ("rho", rho), ("area", area),
                        ("length", length), ("speed", speed)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be > 0, got {value}")
    c = math.sqrt(E / rho)
    Z = rho * c * area
    T = 2.0 * length / c
    beta = Z / mass
    decay = math.exp(-beta * T)
    zero = Polynomial([0.0])
    polys = [Polynomial([float(speed)])]
    for n in range(max_periods):
        p, prev = polys[n], polys[n - 1] if n else zero
        roots = (p + prev).roots()
        s = [r.real for r in np.atleast_1d(roots)
             if abs(r.imag) < 1e-12 * T and 0.0 < r.real < T]
        if s:
            s0 = min(s)
            v = math.exp(-beta * s0) * (p(s0) - prev(s0))
            return MassOnBar(mass=mass, impedance=Z, period=T, speed=speed,
                             polys=tuple(polys), duration=n * T + s0, rebound=float(v))
        start = p(0.0) + decay * (p(T) - (prev(T) if n >= 1 else 0.0))
        integ = (-2.0 * beta * p).integ()          # int_0^s of -2 beta p, zero at s = 0
        nxt = p + integ
        nxt = nxt - nxt(0.0) + start
        polys.append(nxt)
    raise ValueError(f"the contact lasts more than {max_periods} round trips 2L/c")
