"""Every tolerance of the test suite, with its reason.  Tests import from here."""

# Finite-difference check of F = -grad E: central differences with h = 1e-6 R have a
# truncation error ~ h^2 |E'''| and a round-off error ~ eps |E| / h; on the tiny lattice both
# stay below 1e-6 of the largest force component.
FD_STEP = 1e-6
FD_RTOL = 1e-6

# Production against straightforward kernels: the summation order differs (per-body loops,
# neighbour list), so forces agree to a few ulps of the largest force.
PIN_RTOL = 1e-12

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

# FEM (P1, h = a/40 at the contact).  Frictionless 2D Hertz half-width: P1 under-resolves the
# square-root pressure ends by about h/4 per end, 1.7 % of a at h = a/40 (measured).
HERTZ_RTOL = 0.03
# Johnson on the 400R x 200R block at mu = 0.3, nu = 0.2: the tilt agrees to 0.6 % and the
# offset to 2.6 % (measured); the end location carries an O(h) error that oscillates between
# refinements, so allow 5 %.
JOHNSON_RTOL = 0.05
# Cerruti jump (1 - nu) Q / (2E) of the surface across a tangential point force: the P1 solution
# at x = +-0.5 R on a 200R block is within 2 % of it (finite block, mesh).
CERRUTI_RTOL = 0.03
# Tilt convergence: halving h from a/40 to a/80 changes the linear tilt by < 1 % (measured 0.0 %
# on the paper's block and 1 % on the half-plane block).
TILT_CONVERGENCE = 0.01
# The lattice band test has the FEM protocol's grip bias: full-length / gauge nu with clamped
# grips at aspect 4 is 0.915 in FEM; the lattice's, over 4 seeds, is within the seed spread.
BAND_BIAS_ATOL = 0.04
# Quasi-static lattice tilt against FEM: a lattice contact spans ~12 particles, so one sample's
# contact ends carry +-h/2 of discreteness, a tilt noise of ~0.03 (measured sd).  Pairing each
# lattice's mu > 0 tilt with its own mu = 0 tilt removes the disorder offset; over 12 seeds the
# mean then has a standard error ~0.009, and must lie within 3 of them of the FEM tilt.
LATTICE_TILT_SE = 3.0

# The default dt (each scheme's dt_fraction of its limit) must keep the COR within this of a
# reference run at 1/30 of PEFRL's limit, where one impact is deterministic (v0/c_wall = 0.1).
# It is the criterion the fractions were chosen by; measured errors there are below 1e-6.
DEFAULT_DT_COR_ATOL = 1e-4
DETERMINISTIC_SPEED = 0.01          # v0/c_wall = 0.1 at the presets' stiffness ratio

# The rigid disk: its particles are placed from (X, Y, theta) each drift, so their distances
# change only by the round-off of a rotation (a few ulps of R).
RIGID_DISTANCE_ATOL = 1e-12
# Through a contact on the tiny preset at v0/c_wall = 0.1, Verlet at 0.3 of its limit: the
# energy error is ~1e-5 (measured); 1e-3 leaves room for hard seeds.
RIGID_ENERGY_ERROR = 1e-3
# Elastic disks 10x stiffer (k_disk/k_wall 100 -> 1000) come ~10x closer to the rigid disk in
# e and mu (measured 10x and 10x on the tiny preset); at least 4x, for seeds where the
# elastic disk's own discretisation error is a larger part of the difference.
RIGID_APPROACH_FACTOR = 4.0

# Bond-bending springs: the band test's gauge nu2D at k_theta/(k_a l^2) = angular_ratio_for_nu's
# answer is the target to within the bracket's noise (4 seeds with common lattices: the mean's
# se ~0.003, measured sd 0.006 per seed).
NU_TARGET_ATOL = 0.01
