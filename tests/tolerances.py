"""Every tolerance of the test suite, with its reason.  Tests import from here."""

# Finite-difference check of F = -grad E: central differences with h = 1e-6 R have a
# truncation error ~ h^2 |E'''| and a round-off error ~ eps |E| / h; on the tiny lattice both
# stay below 1e-6 of the largest force component.
FD_STEP = 1e-6
FD_RTOL = 1e-6

# Newton's third law: forces are accumulated pairwise with opposite signs, so the total force
# cancels to round-off, a few ulps of the largest force times the number of bonds.
NEWTON_ATOL = 1e-11

# Symplectic orders fitted from energy errors over a factor-4 range of dt: the leading error
# term dominates there but the next one biases the slope by up to ~0.4.
ORDER_SLOPE_TOL = 0.45

# Conservation of momentum / angular momentum of a free disk: exact for the splitting, so only
# round-off accumulates over ~1e4 steps.
MOMENTUM_ATOL = 1e-12

# The tiny preset at gamma = 0, Forest-Ruth, dt = 2e-3 conserves energy to ~5e-9 (measured);
# 1e-6 leaves room for seeds with a close encounter between surface particles.
TINY_ENERGY_ERROR = 1e-6

# The harmonic stability limit of each scheme, computed from its coefficients, against the
# values in the literature (Verlet 2 exactly; Forest-Ruth 1.5734; PEFRL 2.9894, Omelyan 2002).
STABILITY_LIMITS = {"verlet": 2.0, "forest-ruth": 1.5734, "pefrl": 2.9894}
STABILITY_RTOL = 1e-4
