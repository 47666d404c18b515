"""Report profiles: how many samples, which angles, speeds and time steps.

``quick`` finishes in minutes on 2 cores; ``paper`` uses the seed's 100 samples per angle at
the calibrated regime. ``samples`` is the literal reading's count per angle: that section is
kept short (sonic impacts cost ~10x a calibrated one, and every e(Psi1) claim there is
untestable: the disk slides off the wall), and the rigid disk's v0/c_wall = 0.1 pairing; at
least 5 (:data:`validation.stats.MIN_PER_ANGLE`) for the literal e(0)'s t test.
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
    speeds: tuple            # the literal reading of the seed's speed
    regime_speeds: tuple
    regime_samples: int
    wp_preset: str
    wp_chaos_samples: int
    wp_speed: float = 0.01                           # v0/c_wall = 0.1: deterministic
    wp_angles: tuple = (0.0, 78.690068)              # Psi1 = 0 and 5
    wp_fractions: tuple = (0.9, 0.75, 0.6, 0.45, 0.3, 0.15)   # of each scheme's dt limit
    wp_reference_fraction: float = 0.03              # PEFRL
    band_seeds: int = 10
    cal_psis: tuple = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5,
                       7.0, 8.0, 10.0)     # the calibrated regime: denser between 2 and 8
    cal_samples: int = 6
    aspects: tuple = (0.25, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0)   # the FEM band: >= 0.25
    hard_preset: str = "small"
    variant_names: tuple = ()                # the unstated choices' study (cases/variants.py)
    variant_samples: int = 16                # lattices per angle, to start with ...
    variant_se_target: float = 0.005         # ... grown until e's se at the angle is this
    variant_max_samples: int = 0             # ... or it holds this many (0: no growth)
    variant_cal_samples: int = 20            # lattices per speed of each recalibration
    variant_psis: tuple = (0.0, 1.0, 2.0, 3.0, 5.0, 8.0)
    variant_band_seeds: int = 10
    wall_ratios: tuple = (1e-2, 3e-2, 1e-1, 3e-1)
    sweep_seed: int = 2004
    continuum_refines: tuple = ()            # the continuum limit (cases/continuum.py): K
    continuum_samples: int = 6               # lattices per angle at each K (and speed: the
    #                                          slow root's refinement has the same design)
    continuum_psis: tuple = (0.0, 2.0, 5.0)  # the first must be 0
    continuum_h: float = 0.01                # the FEM twin's mesh size at the contact, R
    continuum_band_seeds: int = 4            # band tests for the twin's E2D and nu2D
    continuum_friction: tuple = (("calibrated", "rigid"),)   # the twin with friction: (speed,
    continuum_friction_elastic_psis: tuple = (1.0, 3.0, 5.0)   # disk); the elastic's angles
    continuum_friction_h: float | None = None   # its rows' h (None: continuum_h; elastic: 2x)
    continuum_wall_sizes: tuple = ()         # the normal impact's wall: (W, H) in R ...
    continuum_wall_speeds: tuple = (0.003, 0.01, 0.03, 0.1)   # ... at these v0/c_wall

    @property
    def variant_cap(self):
        """The study's most lattices per angle (its first batch where it does not grow)."""
        return max(self.variant_max_samples, self.variant_samples)

    @property
    def angles(self):
        return angles_for_psi(self.psis)

    @property
    def cal_angles(self):
        return angles_for_psi(self.cal_psis)


ALL_VARIANTS = ("seed's reading", "seed's reading, slow crossing", "random surface",
                "λ/ℓ = 0.05", "λ/ℓ = 0.3", "core × 10", "k_wall/k_disk = 0.02",
                "bending springs, ν = 0.075", "wall 12R × 3R", "wall 16R × 4R",
                "closest to the paper")
QUICK_VARIANTS = ("seed's reading", "bending springs, ν = 0.075")

PROFILES = {
    "quick": Profile(
        name="quick", preset="kuninaka2004", samples=5,     # the literal e(0)'s t test: 5
        psis=(0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0), speeds=(0.1,),
        regime_speeds=(0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1), regime_samples=4,
        wp_preset="kuninaka2004", wp_chaos_samples=2, wp_fractions=(0.9, 0.6, 0.3),
        variant_names=QUICK_VARIANTS, variant_samples=5, variant_cal_samples=6,
        variant_psis=(0.0, 2.0, 5.0), variant_band_seeds=4, continuum_refines=(1, 2),
        continuum_samples=12, continuum_friction_h=0.02),
    "paper": Profile(
        name="paper", preset="kuninaka2004", samples=10,
        psis=(0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0),
        speeds=(0.1,), regime_speeds=(0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2),
        regime_samples=10, wp_preset="kuninaka2004", wp_chaos_samples=16, band_seeds=50,
        cal_samples=100, variant_names=ALL_VARIANTS, variant_max_samples=100,
        continuum_refines=(1, 2, 4), continuum_samples=30,
        continuum_psis=(0.0, 1.0, 2.0, 3.0, 5.0, 8.0), continuum_band_seeds=10,
        continuum_friction=(("calibrated", "rigid"), ("calibrated", "elastic"),
                            ("slow", "rigid")),
        continuum_wall_sizes=((8.0, 2.0), (16.0, 4.0), (32.0, 8.0))),
}


PROFILES["smoke"] = Profile(
    name="smoke", preset="tiny", samples=1, psis=(0.0, 2.0), speeds=(0.1,),
    regime_speeds=(0.01, 0.1), regime_samples=2, wp_preset="tiny", wp_chaos_samples=2,
    wp_angles=(0.0,), wp_fractions=(0.9,), band_seeds=2, wall_ratios=(1e-2,),
    cal_psis=(0.0, 1.0, 2.0, 3.0), cal_samples=5, aspects=(0.5, 1.0, 4.0), hard_preset="tiny",
    variant_names=("seed's reading", "random surface"), variant_samples=5, variant_cal_samples=5,
    variant_max_samples=8, variant_psis=(0.0, 2.0), variant_band_seeds=2,
    continuum_refines=(1, 2), continuum_samples=2, continuum_psis=(0.0, 2.0), continuum_h=0.05,
    continuum_band_seeds=2)
"""A minute on the tiny preset: the whole report end to end, for the tests."""


def profile(name: str) -> Profile:
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown profile {name!r}; choose one of {', '.join(PROFILES)}") from None
