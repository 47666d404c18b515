"""latticeimpact: inelastic impact of a random-lattice elastic disk on a random-lattice wall.

Reproduces and extends H. Kuninaka and H. Hayakawa, "The Simulation of the Inelastic Impact",
arXiv:cond-mat/0310094 (Phys. Rev. Lett. 93, 154301 (2004)), under the conventions of
``docs/conventions.md``.

>>> from latticeimpact import preset, run_impact, Numerics
>>> result = run_impact(preset("tiny", angle_deg=30.0), Numerics(dt=2e-3))  # doctest: +SKIP
>>> result.cor  # doctest: +SKIP
"""

from .impl_numba import DEFAULT_INTEGRATOR, SCHEMES, Scheme
from .model.numerics import Numerics, default_dt, dt_limit, plan
from .model.scene import (PRESET_SIZES, Contact, Disk, Impact, Material, Scene, Seeds, Wall,
                          preset, speed_for)
from .model.system import build_system
from .runs.simulate import (DivergenceError, ImpactResult, Trajectory, evaluate, integrate,
                            run_impact)

__all__ = [
    "DEFAULT_INTEGRATOR", "Contact", "Disk", "DivergenceError", "Impact", "ImpactResult",
    "Material", "Numerics",
    "PRESET_SIZES", "SCHEMES", "Scene", "Scheme", "Seeds", "Wall", "build_system", "default_dt",
    "dt_limit", "evaluate", "integrate", "plan", "preset", "run_impact", "speed_for",
    "Trajectory",
]
