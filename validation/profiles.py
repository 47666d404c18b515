"""Report profiles: how many samples, which angles, speeds and time steps.

``quick`` finishes in minutes on 2 cores; ``paper`` uses the seed's 100 samples per angle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def angles_for_psi(psis):
    """Incident angles (degrees) for the given ``Psi1 = tan(gamma)`` values."""
    return tuple(round(math.degrees(math.atan(p)), 6) for p in psis)


@dataclass(frozen=True)
class Profile:
    name: str
    preset: str
    samples: int
    psis: tuple
    speeds: tuple            # the seed's speed first, then the comparison regimes
    regime_speeds: tuple
    regime_samples: int
    wp_preset: str
    wp_chaos_samples: int
    wp_speed: float = 0.01                           # v0/c_wall = 0.1: deterministic
    wp_angles: tuple = (0.0, 78.690068)              # Psi1 = 0 and 5
    wp_fractions: tuple = (0.9, 0.75, 0.6, 0.45, 0.3, 0.15)   # of each scheme's dt limit
    wp_reference_fraction: float = 0.03              # PEFRL
    band_seeds: int = 10
    wall_ratios: tuple = (1e-2, 3e-2, 1e-1, 3e-1)
    sweep_seed: int = 2004

    @property
    def angles(self):
        return angles_for_psi(self.psis)


PROFILES = {
    "quick": Profile(
        name="quick", preset="kuninaka2004", samples=2,
        psis=(0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0), speeds=(0.1, 0.01),
        regime_speeds=(0.005, 0.01, 0.02, 0.05, 0.1), regime_samples=2,
        wp_preset="kuninaka2004", wp_chaos_samples=4),
    "paper": Profile(
        name="paper", preset="kuninaka2004", samples=100,
        psis=(0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0),
        speeds=(0.1, 0.01), regime_speeds=(0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2),
        regime_samples=10, wp_preset="kuninaka2004", wp_chaos_samples=16, band_seeds=50),
}


def profile(name: str) -> Profile:
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown profile {name!r}; choose one of {', '.join(PROFILES)}") from None
