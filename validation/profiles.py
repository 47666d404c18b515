"""Report profiles: how many samples, which angles, speeds and time steps.

``quick`` finishes in minutes on 2 cores; ``paper`` uses the paper's 100 samples per angle at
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
class WorkPrecision:
    """Section 7, speed against error: the scene, its deterministic regime and the paper's
    chaotic one (cases/work_precision.py)."""

    preset: str = "kuninaka2004"
    chaos_samples: int = 2                    # lattices at the paper's speed, where it is chaotic
    speed: float = 0.01                       # v0/c_wall = 0.1: deterministic
    angles: tuple = (0.0, 78.690068)          # Psi1 = 0 and 5
    fractions: tuple = (0.9, 0.75, 0.6, 0.45, 0.3, 0.15)   # of each scheme's dt limit
    reference_fraction: float = 0.03          # PEFRL


@dataclass(frozen=True)
class Calibrated:
    """Section 1, the paper at its calibration point (cases/calibrated.py)."""

    psis: tuple = (0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5,
                   7.0, 8.0, 10.0)        # the calibrated regime: denser between 2 and 8
    samples: int = 6
    pairs: int = 16          # of them per angle, also run with the elastic disk: the check that
    #                          chooses the section's disk (the rigid one where it admits it)

    @property
    def angles(self):
        return angles_for_psi(self.psis)


@dataclass(frozen=True)
class Study:
    """Section 2, the study of the paper's unstated choices (cases/variants.py)."""

    ids: tuple = ()                  # the variants, by id (:data:`ALL_VARIANTS`)
    samples: int = 16                # lattices per angle, to start with ...
    se_target: float = 0.005         # ... grown until e's se at the angle is this
    max_samples: int = 0             # ... or it holds this many (0: no growth)
    cal_samples: int = 20            # lattices per speed of each recalibration
    psis: tuple = (0.0, 1.0, 2.0, 3.0, 5.0, 8.0)
    band_seeds: int = 10

    @property
    def cap(self):
        """The most lattices per angle (the first batch where the study does not grow)."""
        return max(self.max_samples, self.samples)


@dataclass(frozen=True)
class Continuum:
    """Section 9, the continuum limit and the FEM twin (cases/continuum.py)."""

    refines: tuple = ()            # K; none: no section 9
    samples: int = 6               # lattices per angle at each K (and speed: the slow root's
    #                                refinement has the same design)
    psis: tuple = (0.0, 2.0, 5.0)  # the first must be 0
    h: float = 0.01                # the FEM twin's mesh size at the contact, R
    band_seeds: int = 4            # band tests for the twin's E2D and nu2D
    friction: tuple = (("calibrated", "rigid"),)   # the twin with friction: (speed, disk) ...
    friction_elastic_psis: tuple = (1.0, 3.0, 5.0)   # ... the elastic disk's angles ...
    friction_h: float | None = None   # ... its rows' h (None: ``h``; the elastic disk: 2x)
    wall_sizes: tuple = ()         # the normal impact's wall: (W, H) in R ...
    wall_speeds: tuple = (0.003, 0.01, 0.03, 0.1)   # ... at these v0/c_wall


@dataclass(frozen=True)
class Profile:
    """One profile: the scene, the sections' own sizes, and one group per larger section."""

    name: str
    preset: str
    samples: int
    psis: tuple
    speeds: tuple            # the literal reading of the paper's speed
    regime_speeds: tuple
    regime_samples: int
    band_seeds: int = 10
    aspects: tuple = (0.25, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0, 4.0)   # the FEM band: >= 0.25
    hard_preset: str = "small"
    wall_ratios: tuple = (1e-2, 3e-2, 1e-1, 3e-1)
    sweep_seed: int = 2004
    wp: WorkPrecision = WorkPrecision()
    cal: Calibrated = Calibrated()
    study: Study = Study()
    continuum: Continuum = Continuum()

    @property
    def angles(self):
        return angles_for_psi(self.psis)


ALL_VARIANTS = ("paper", "paper-slow", "random-surface", "range-0.05", "range-0.3", "core-x10",
                "wall-ratio-0.02", "bending", "wall-12x3", "wall-16x4", "closest")
"""The study's variants by id (:func:`validation.cases.variants.variants` labels them)."""
QUICK_VARIANTS = ("paper", "bending")

PROFILES = {
    "quick": Profile(
        name="quick", preset="kuninaka2004", samples=5,     # the literal e(0)'s t test: 5
        psis=(0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0), speeds=(0.1,),
        regime_speeds=(0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1), regime_samples=4,
        wp=WorkPrecision(fractions=(0.9, 0.6, 0.3)),
        study=Study(ids=QUICK_VARIANTS, samples=5, cal_samples=6, psis=(0.0, 2.0, 5.0),
                    band_seeds=4),
        continuum=Continuum(refines=(1, 2), samples=12, friction_h=0.02)),
    "paper": Profile(
        name="paper", preset="kuninaka2004", samples=10,
        psis=(0.0, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0),
        speeds=(0.1,), regime_speeds=(0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2),
        regime_samples=10, band_seeds=50, wp=WorkPrecision(chaos_samples=16),
        cal=Calibrated(samples=100), study=Study(ids=ALL_VARIANTS, max_samples=100),
        continuum=Continuum(refines=(1, 2, 4), samples=30, psis=(0.0, 1.0, 2.0, 3.0, 5.0, 8.0),
                            band_seeds=10,
                            friction=(("calibrated", "rigid"), ("calibrated", "elastic"),
                                      ("slow", "rigid")),
                            wall_sizes=((8.0, 2.0), (16.0, 4.0), (32.0, 8.0)))),
}


PROFILES["smoke"] = Profile(
    name="smoke", preset="tiny", samples=1, psis=(0.0, 2.0), speeds=(0.1,),
    regime_speeds=(0.01, 0.1), regime_samples=2, band_seeds=2, wall_ratios=(1e-2,),
    aspects=(0.5, 1.0, 4.0), hard_preset="tiny",
    wp=WorkPrecision(preset="tiny", angles=(0.0,), fractions=(0.9,)),
    cal=Calibrated(psis=(0.0, 1.0, 2.0, 3.0), samples=5),
    study=Study(ids=("paper", "random-surface"), samples=5, cal_samples=5, max_samples=8,
                psis=(0.0, 2.0), band_seeds=2),
    continuum=Continuum(refines=(1, 2), samples=2, psis=(0.0, 2.0), h=0.05, band_seeds=2))
"""A minute on the tiny preset: the whole report end to end, for the tests."""


def profile(name: str) -> Profile:
    try:
        return PROFILES[name]
    except KeyError:
        raise ValueError(f"unknown profile {name!r}; choose one of {', '.join(PROFILES)}") from None
