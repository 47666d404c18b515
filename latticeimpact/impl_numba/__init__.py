"""The numba layer: every kernel, and the one place of their jit options (PySDM's
``backends/impl_numba/``).

Kernels are plain ``@njit`` functions over contiguous arrays and namedtuples of them; they
never see a dataclass, a file or a plot.  The code above this layer sees only the names
below, its interface; the modules behind it are:

- :mod:`.conf`: the jit options (``cache=True``) and the cache's staleness check;
- :mod:`.formulae`: :mod:`latticeimpact.physics`'s pair formulas, compiled;
- :mod:`.kernels`: the forces (springs, bond bending, the contact neighbour list and the
  contact), with their array layout and the named tuples ``Bonds``, ``ContactSet`` and
  ``NeighbourList``;
- :mod:`.observables`: one record row (``RECORD``) and the test for a disk off the wall;
- :mod:`.driver`: stepping, recording and stop tests, and the rigid disk's drift and kick;
- :mod:`.integrators`: the splitting schemes as coefficient tables, their stability limits
  and the rule that picks the default;
- :mod:`.reference`: the straightforward kernels the fast ones are pinned to;
- :mod:`.placement`: random sequential addition, for the lattice builder.
"""

from .conf import JIT_OPTIONS, drop_stale_cache, kernel
from .driver import (ENERGY_DRIFT, NONFINITE, PUNCHED_THROUGH, RUNNING, SEPARATED, SLID_OFF,
                     Bodies, Clock, Coefficients, Log, State, StopRule, advance, new_log,
                     peak_record, record, rigid_place, start, step)
from .integrators import DEFAULT_INTEGRATOR, SCHEMES, Scheme, cost_per_time, scheme
from .kernels import (TALLY, Bonds, ContactSet, NeighbourList, build_pairs, compute_forces,
                      new_tally)
from .observables import COLUMNS, RECORD, C, as_table, beyond_the_wall, measure
from .placement import rsa_accept
from .reference import (numpy_forces, reference_bending, reference_forces, repeat_forces,
                        repeat_reference_forces)

__all__ = [
    "JIT_OPTIONS", "drop_stale_cache", "kernel",
    "ENERGY_DRIFT", "NONFINITE", "PUNCHED_THROUGH", "RUNNING", "SEPARATED", "SLID_OFF",
    "Bodies", "Clock", "Coefficients", "Log", "State", "StopRule", "advance", "new_log",
    "peak_record", "record", "rigid_place", "start", "step",
    "DEFAULT_INTEGRATOR", "SCHEMES", "Scheme", "cost_per_time", "scheme",
    "TALLY", "Bonds", "ContactSet", "NeighbourList", "build_pairs", "compute_forces", "new_tally",
    "COLUMNS", "RECORD", "C", "as_table", "beyond_the_wall", "measure",
    "rsa_accept",
    "numpy_forces", "reference_bending", "reference_forces", "repeat_forces",
    "repeat_reference_forces",
]
