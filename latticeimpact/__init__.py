"""latticeimpact: inelastic impact of a random-lattice elastic disk on a random-lattice wall.

Reproduces and extends H. Kuninaka and H. Hayakawa, "The Simulation of the Inelastic Impact",
arXiv:cond-mat/0310094 (Phys. Rev. Lett. 93, 154301 (2004)), under the conventions of
``docs/conventions.md``.

>>> from latticeimpact import preset, run_impact, Numerics
>>> result = run_impact(preset("tiny", angle_deg=30.0), Numerics(dt=2e-3))  # doctest: +SKIP
>>> result.cor  # doctest: +SKIP

The public names are loaded on first use (PEP 562), so that ``import latticeimpact`` (and
every command's start, which Ctrl-C may interrupt) does not load numba.
"""

import os
from importlib import import_module

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
"""This project runs impacts side by side in processes, never threads inside one (numba's
``NUMBA_NUM_THREADS``: :mod:`latticeimpact.impl_numba.conf`).  So NumPy's and SciPy's BLAS run
on one thread unless the user set otherwise: two FEM workers on two cores, each with a BLAS
pool of two threads, ran 3-10 times slower than with one (the threads spin waiting for a
core).  It must be set before NumPy is first imported, which the package's commands do."""

_HOMES = {
    "latticeimpact.impl_numba": ("DEFAULT_INTEGRATOR", "SCHEMES", "Scheme"),
    "latticeimpact.model.numerics": ("Numerics", "default_dt", "dt_limit", "plan"),
    "latticeimpact.model.scene": ("PRESET_SIZES", "Contact", "Disk", "Impact", "Material",
                                  "Scene", "Seeds", "Wall", "preset", "speed_for"),
    "latticeimpact.model.system": ("build_system",),
    "latticeimpact.runs.simulate": ("DivergenceError", "ImpactResult", "Trajectory",
                                    "evaluate", "integrate", "run_impact"),
}
_HOME = {name: module for module, names in _HOMES.items() for name in names}

__all__ = sorted(_HOME)


def __getattr__(name):
    try:
        module = _HOME[name]
    except KeyError:
        raise AttributeError(f"module 'latticeimpact' has no attribute {name!r}") from None
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
