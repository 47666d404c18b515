"""Symplectic splitting schemes as data (docs/conventions.md).

A scheme is the alternating sequence ``drift(a_0) kick(b_0) drift(a_1) ... kick(b_{s-1})
drift(a_s)``, where ``drift(a)``: ``x += a dt v`` and ``kick(b)``: ``v += b dt F(x) / m``.  One
driver kernel (:func:`.driver.advance`) runs any row of this table; a force is reused when the
positions have not moved since it was computed (first-same-as-last).

References
----------
- Velocity Verlet (kick-drift-kick): order 2.
- Forest & Ruth, Physica D 43, 105 (1990); Yoshida, Phys. Lett. A 150, 262 (1990): the triple
  jump of Verlet, order 4, written here in its velocity (kick-first) form.
- Omelyan, Mryglod & Folk, Comput. Phys. Commun. 146, 188 (2002), Eq. (20): PEFRL, the
  position-extended Forest-Ruth-like scheme, order 4 with a ~100x smaller error constant.
- Yoshida (1990), solution A: order 6, a 7-fold composition of Verlet.

The stability limit of each scheme, in ``omega dt``, is computed here from its own coefficients:
for ``x'' = -omega^2 x`` one step is a 2x2 map ``M(z)``, ``z = omega dt``, and the scheme is
stable while ``|tr M| < 2``.  This gives 2 for Verlet, 1.573 for Forest-Ruth, 2.99 for PEFRL.

Default time step: ``dt_fraction`` of that limit at the scene's estimated ``omega_max``
(:func:`latticeimpact.model.numerics.dt_limit`).  It is the largest fraction tested by the
work-precision measurement (``validation/cases/work_precision.py``; numbers in docs/performance.md)
that keeps the COR error below 1e-4 against a reference run at 0.03 of PEFRL's limit, and
runs the preset's sonic impact without divergence.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Scheme:
    """A splitting scheme: ``drift`` has ``s + 1`` coefficients, ``kick`` has ``s``."""

    name: str
    order: int
    drift: tuple
    kick: tuple
    dt_fraction: float = 0.5        # the default dt, as a fraction of the stability limit

    def __post_init__(self):
        if len(self.drift) != len(self.kick) + 1:
            raise ValueError("a scheme needs one more drift coefficient than kicks")
        if not (np.isclose(sum(self.drift), 1.0) and np.isclose(sum(self.kick), 1.0)):
            raise ValueError(f"{self.name}: drift and kick coefficients must each sum to 1")

    @property
    def force_evaluations(self) -> int:
        """Force evaluations per step in a long run, counting first-same-as-last reuse."""
        moved = True
        for _ in range(2):          # the second pass is the steady state
            count = 0
            for k, a in enumerate(self.drift):
                moved = moved or a != 0.0
                if k < len(self.kick) and self.kick[k] != 0.0 and moved:
                    count += 1
                    moved = False
        return count

    @property
    def ends_in_kick(self) -> bool:
        """Whether the step's last force evaluation is at its final positions (no drift after
        the last kick), so that the step's end state has its forces for free."""
        return self.drift[-1] == 0.0 and self.kick[-1] != 0.0

    def transfer_matrix(self, z) -> np.ndarray:
        """One step on ``x'' = -x`` with ``dt = z``, acting on ``(x, v)``; for an array of
        ``z``, a stack of matrices (..., 2, 2)."""
        z = np.asarray(z, dtype=float)
        one, zero = np.ones_like(z), np.zeros_like(z)
        m = np.broadcast_to(np.eye(2), z.shape + (2, 2))
        for k, a in enumerate(self.drift):
            m = np.stack([np.stack([one, a * z], -1), np.stack([zero, one], -1)], -2) @ m
            if k < len(self.kick):
                m = np.stack([np.stack([one, zero], -1),
                              np.stack([-self.kick[k] * z, one], -1)], -2) @ m
        return m

    @functools.cached_property
    def stability_limit(self) -> float:
        """The smallest ``omega dt > 0`` at which the harmonic step stops being stable."""
        def unstable(z):
            return np.abs(np.trace(self.transfer_matrix(z), axis1=-2, axis2=-1)) >= 2.0

        zs = np.linspace(1e-3, 8.0, 2000)
        bad = np.flatnonzero(unstable(zs))
        lo, hi = zs[bad[0] - 1], zs[bad[0]]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
        return float(lo)

    @property
    def arrays(self):
        return np.asarray(self.drift, dtype=np.float64), np.asarray(self.kick, dtype=np.float64)


def _composition(weights) -> Scheme:
    """Drift/kick rows of a symmetric composition of kick-drift-kick Verlet steps."""
    w = list(weights)
    drift = [0.0] + w + [0.0]
    kick = [w[0] / 2] + [(w[k] + w[k + 1]) / 2 for k in range(len(w) - 1)] + [w[-1] / 2]
    return drift, kick


_THETA = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))
_XI, _LAMBDA, _CHI = 0.1786178958448091, -0.2123418310626054, -0.06626458266981849
_Y6 = (0.784513610477560, 0.235573213359357, -1.17767998417887)
_Y6_W0 = 1.0 - 2.0 * sum(_Y6)

# dt_fraction: measured (see the module docstring).  On kuninaka2004 at v0/c_wall = 0.1 every
# scheme keeps |e - e_ref| < 1e-6 up to 0.9 of its limit, the largest fraction tested; at the
# paper's sonic speed all four ran 8 of 8 seeds at 0.9 with energy errors <= 6e-5.
SCHEMES = {
    "verlet": Scheme("verlet", 2, *_composition([1.0]), dt_fraction=0.9),
    "forest-ruth": Scheme("forest-ruth", 4, *_composition([_THETA, 1.0 - 2.0 * _THETA, _THETA]),
                          dt_fraction=0.9),
    "pefrl": Scheme(
        "pefrl", 4,
        drift=(_XI, _CHI, 1.0 - 2.0 * (_CHI + _XI), _CHI, _XI),
        kick=((1.0 - 2.0 * _LAMBDA) / 2.0, _LAMBDA, _LAMBDA, (1.0 - 2.0 * _LAMBDA) / 2.0),
        dt_fraction=0.9),
    "yoshida6": Scheme("yoshida6", 6, *_composition(
        [_Y6[0], _Y6[1], _Y6[2], _Y6_W0, _Y6[2], _Y6[1], _Y6[0]]), dt_fraction=0.9),
}


def cost_per_time(s: Scheme) -> float:
    """Force evaluations per unit of ``omega_max t`` at the scheme's default dt: the cost of
    simulating a given time span, in units of one force evaluation."""
    return s.force_evaluations / (s.dt_fraction * s.stability_limit)


DEFAULT_INTEGRATOR = min(SCHEMES, key=lambda name: cost_per_time(SCHEMES[name]))
"""The rule: the scheme with the least :func:`cost_per_time`, among schemes that meet the COR
criterion (``|e - e_ref| < 1e-4``) at their default dt.  Every scheme meets it (the work-precision
measurement; the report checks it again), so this is velocity Verlet: one force evaluation
per step at 0.9 of a limit of 2, against 4 at 0.9 of 2.99 for PEFRL (2.7x the cost per R/c).
Its COR error at its default dt is ~1e-7 (docs/performance.md)."""


def scheme(name: str) -> Scheme:
    """The scheme called ``name``; ``ValueError`` names the choices otherwise."""
    try:
        return SCHEMES[name]
    except KeyError:
        raise ValueError(
            f"unknown integrator {name!r}; choose one of {', '.join(SCHEMES)}") from None
