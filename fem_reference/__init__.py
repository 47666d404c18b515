"""fem_reference: what continuum elasticity predicts, independently of the lattice.

``fem_reference.theory`` holds the closed-form theory (the paper's Eqs. (1)-(2), Walton's
branches, Johnson's sliding cylinder) as plain functions; ``python -m fem_reference`` runs
the continuum models from the command line (:mod:`fem_reference.cli`).  The package imports
nothing at its start, so that a command's imports can be interrupted cleanly; it sets BLAS to
one thread unless the user set otherwise (its FEM runs side by side in processes).
"""

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")     # runs side by side in processes: see latticeimpact

__all__ = ["theory"]
