"""fem_reference: what continuum elasticity predicts, independently of the lattice.

``fem_reference.theory`` holds the closed-form theory (the seed's Eqs. (1)-(2), Walton's
branches, Johnson's sliding cylinder) as plain functions.
"""

from . import theory

__all__ = ["theory"]
