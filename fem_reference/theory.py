"""Theory as plain functions: the paper's Eqs. (1)-(2) and Johnson's sliding cylinder.

Conventions.  The disk moves in +x along the wall; the wall's normal is +y.  ``Psi1 = tan
gamma`` for a spin-free disk.  A tilt ``tan_alpha > 0`` turns the normal toward the incoming
disk, ``n^alpha = (-sin alpha, cos alpha)``: the surface rises in the direction of sliding.
``mu = |J_t| / |J_n| >= 0`` is measured in the lab frame.

References
----------
- Seed: Kuninaka & Hayakawa, "The Simulation of the Inelastic Impact", arXiv:cond-mat/0310094,
  Eq. (1) (COR in the tilted frame), the tilt formula below it, and Eq. (2) (the mu toy model).
- Walton & Braun, J. Rheol. 30, 949 (1986); Walton, in *Particulate Two-Phase Flow* (1993):
  the sliding and sticking branches of oblique impact.
- Johnson, *Contact Mechanics* (CUP 1985), Eq. (2.25b) and ch. 7.1: a cylinder sliding with
  Coulomb friction on an elastic half-plane.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import curve_fit
from scipy.special import beta as beta_fn

INERTIA_FACTOR_UNIFORM_DISK = 3.0
"""``1 + M R^2 / I`` for a uniform disk (I = M R^2 / 2); the paper's factor 3."""


def beta_plane_strain(nu: float) -> float:
    """Dundurs-type coupling ``beta = (1 - 2 nu) / (2 - 2 nu)`` of a half-plane in plane strain
    against a rigid body (Johnson Eq. 5.4 with one body rigid)."""
    return (1.0 - 2.0 * nu) / (2.0 - 2.0 * nu)


def beta_plane_stress(nu2d: float) -> float:
    """The same in plane stress with the 2D Poisson ratio: ``nu -> nu/(1+nu)`` gives
    ``beta = (1 - nu2d) / 2`` (docs/conventions.md)."""
    return (1.0 - nu2d) / 2.0


def johnson_exponent(mu, beta):
    """Johnson's exponent ``g = arctan(beta mu) / pi >= 0`` (``tan(pi g) = beta mu``)."""
    return np.arctan(beta * np.asarray(mu, dtype=float)) / np.pi


SLIDING_SURFACE_SIGN = -1.0
"""Sign of the surface displacement ahead of a tangential traction, fixed by the FEM.

A tangential surface force Q in +x on an elastic half-plane lowers the surface ahead of it
and raises it behind, by ``(1 - nu) Q / (2E)`` each in plane stress (Flamant-Cerruti; checked
against ``fem_reference`` in tests/test_fem.py).  Inside the contact of a cylinder sliding in
+x, with ``q = mu p`` dragging the surface along, the normal-displacement equation is then

``(1/pi) PV int p(s)/(x - s) ds - beta mu p(x) = (E*/2R) x``     (x from the lowest point).
"""


def johnson_contact(a_half, mu, beta, R=1.0):
    """Contact ends ``(x_a, x_c)`` of a rigid cylinder sliding in +x, relative to its lowest
    point, for half-width ``a_half``.

    The bounded solution of the equation in :data:`SLIDING_SURFACE_SIGN` is ``p = A w`` about
    the contact centre ``e`` with ``w = (a + xi)^{1/2 - g} (a - xi)^{1/2 + g}``, because
    ``(1/pi) PV int w(s)/(x - s) ds = tan(pi g) w(x) + (x - 2 g a)/cos(pi g)``; matching the
    linear terms gives ``e = -2 g a``: the contact moves *backward* (against the sliding) by
    ``2 g a``, and the pressure maximum moves toward the trailing edge.
    """
    g = johnson_exponent(mu, beta)
    e = -2.0 * g * a_half
    return e - a_half, e + a_half


def johnson_pressure(x, x_a, x_c, load, mu, beta):
    """Johnson's sliding pressure on ``[x_a, x_c]``, normalised to the normal ``load``:
    ``p ∝ (x - x_a)^{1/2 - g} (x_c - x)^{1/2 + g}`` for sliding in +x."""
    g = johnson_exponent(mu, beta)
    a = 0.5 * (x_c - x_a)
    x = np.asarray(x, dtype=float)
    inside = (x > x_a) & (x < x_c)
    u = np.where(inside, (x - x_a) / (2 * a), 0.5)
    shape = np.where(inside, u ** (0.5 - g) * (1 - u) ** (0.5 + g), 0.0)
    norm = 2 * a * beta_fn(1.5 - g, 1.5 + g)      # integral of the shape over the contact
    return load * shape / norm


def tan_alpha_johnson(x_a, x_c, mu, beta, R=1.0):
    """Tilt of the contact from Johnson's solution, in the convention of this module
    (> 0: the normal turns toward the incoming disk).

    The tilt is the slope of the chord between the contact ends of the deformed surface.  That
    surface conforms to the circle ``y = x^2 / 2R`` (lowest point at x = 0), so the chord slope
    is ``(x_a + x_c) / 2R = e / R``, and with ``e = -2 g a``

    ``tan alpha = -g |x_c - x_a| / R``, ``g = arctan(beta mu) / pi``:

    the surface under a disk sliding in +x slopes *down* ahead, and the normal turns away from
    the incoming disk, the opposite of the paper's assumption.  For a surface that conforms to
    the circle the chord slope equals the mean surface rotation over the contact.
    """
    return -johnson_exponent(mu, beta) * np.abs(np.asarray(x_c) - np.asarray(x_a)) / R


def paper_theta(nu, mu):
    """The paper's ``theta = (1/pi) arctan[(1 - 2 nu) / (mu (2 - 2 nu))]``, as printed
    (``theta -> 1/2`` as ``mu -> 0``)."""
    mu = np.asarray(mu, dtype=float)
    with np.errstate(divide="ignore"):
        return np.arctan((1.0 - 2.0 * nu) / (mu * (2.0 - 2.0 * nu))) / np.pi


def tan_alpha_paper(x_a, x_c, mu, nu, R=1.0):
    """The paper's tilt, as printed: ``tan alpha = |x_c - x_a| (1 - 2 theta) / (R (2 - 2 theta))``.

    Note: ``1 - 2 theta = (2/pi) arctan(mu / beta)`` with the plane-strain ``beta``, while
    Johnson's tilt grows with ``arctan(beta mu)``; for small mu the paper's tilt is about
    ``2 / beta^2`` times the magnitude of Johnson's (≈ 9.5 at nu = 0.075), and of the opposite
    sign.
    """
    theta = paper_theta(nu, mu)
    width = np.abs(np.asarray(x_c) - np.asarray(x_a))
    return width * (1.0 - 2.0 * theta) / (R * (2.0 - 2.0 * theta))


def psi1_alpha(psi1, tan_alpha):
    """``Psi1^alpha = (Psi1 - tan alpha) / (1 + Psi1 tan alpha)``: Psi1 in the tilted frame."""
    return (psi1 - tan_alpha) / (1.0 + psi1 * tan_alpha)


def mu_tilted(mu, tan_alpha, convention="paper"):
    """The friction coefficient seen in the tilted frame.

    ``"paper"``: ``(mu + tan alpha) / (1 - mu tan alpha)``, as printed in the paper.
    ``"lab"``: ``(mu - tan alpha) / (1 + mu tan alpha)``, what a lab-frame ``mu = |J_t|/|J_n|``
    becomes when the normal turns toward the incoming disk (J = (-mu J_n, J_n) projected on
    ``t^alpha = (cos a, sin a)`` and ``n^alpha = (-sin a, cos a)``).  The paper's form is the
    ``"lab"`` form with the tilt reversed.
    """
    if convention == "paper":
        return (mu + tan_alpha) / (1.0 - mu * tan_alpha)
    if convention == "lab":
        return (mu - tan_alpha) / (1.0 + mu * tan_alpha)
    raise ValueError(f"convention must be 'paper' or 'lab', got {convention!r}")


def psi2_alpha(psi1, e_alpha, mu, tan_alpha, *, convention="paper", branch="sliding",
               beta0=0.0, inertia_factor=INERTIA_FACTOR_UNIFORM_DISK):
    """Walton's rebound tangential velocity ratio in the tilted frame.

    Sliding: ``Psi2^alpha = Psi1^alpha - k (1 + e^alpha) mu^alpha`` with ``k = 1 + MR^2/I``
    (the paper's Eq. (1) with k = 3).  ``branch="walton"`` also has the sticking branch
    ``Psi2^alpha = -beta0 Psi1^alpha`` for ``Psi1^alpha < k (1 + e^alpha) mu^alpha /
    (1 + beta0)``, beta0 being the tangential restitution.
    """
    p1 = psi1_alpha(psi1, tan_alpha)
    m = mu_tilted(mu, tan_alpha, convention)
    sliding = p1 - inertia_factor * (1.0 + e_alpha) * m
    if branch == "sliding":
        return sliding
    if branch != "walton":
        raise ValueError(f"branch must be 'sliding' or 'walton', got {branch!r}")
    sticking = -beta0 * p1
    critical = inertia_factor * (1.0 + e_alpha) * m / (1.0 + beta0)
    return np.where(p1 < critical, sticking, sliding)


def cor_paper(psi1, e_alpha, mu, tan_alpha, **kwargs):
    """The paper's Eq. (1): ``e = (e^alpha + Psi2^alpha tan alpha) / (1 - Psi1^alpha tan alpha)``.

    Exact kinematics: with ``e = -u'.n / u.n`` and ``e^alpha = -u'.n^alpha / u.n^alpha`` one
    gets ``e = cos^2(alpha) (1 + Psi1 tan alpha) (e^alpha + Psi2^alpha tan alpha)``, which is
    Eq. (1).  Keyword arguments go to :func:`psi2_alpha`.
    """
    p1 = psi1_alpha(psi1, tan_alpha)
    p2 = psi2_alpha(psi1, e_alpha, mu, tan_alpha, **kwargs)
    return (e_alpha + p2 * tan_alpha) / (1.0 - p1 * tan_alpha)


def mu_toy(psi1, zeta, eta_rho, cor, speed, R=1.0, c=1.0):
    """The paper's Eq. (2): ``mu = |zeta tan g - eta rho tan g pi (R/c) sqrt(ln(4c / (|v0| cos
    g)))| / (e + 1)``, with ``tan g = psi1`` and ``eta_rho`` in c/R."""
    psi1 = np.asarray(psi1, dtype=float)
    cos_g = 1.0 / np.sqrt(1.0 + psi1**2)
    log_term = np.sqrt(np.log(4.0 * c / (speed * cos_g)))
    return np.abs(zeta * psi1 - eta_rho * psi1 * math.pi * (R / c) * log_term) / (cor + 1.0)


def fit_mu_toy(psi1, mu, cor, speed, mu_sd=None, R=1.0, c=1.0):
    """Fit Eq. (2) for ``(zeta, eta_rho)``; returns values, 1-sigma errors and the covariance.

    The model is linear in ``(zeta, eta_rho)`` inside the absolute value; the fit is weighted by
    ``mu_sd`` when given.  Starting values are the paper's (0.317, 0.0416).  Because of the
    absolute value, ``(zeta, eta_rho)`` and ``(-zeta, -eta_rho)`` fit equally well; the branch
    with ``zeta >= 0`` is returned.
    """
    psi1 = np.asarray(psi1, dtype=float)
    cor = np.asarray(cor, dtype=float)

    def model(x, zeta, eta_rho):
        return mu_toy(x, zeta, eta_rho, cor, speed, R, c)

    sigma = None if mu_sd is None else np.maximum(np.asarray(mu_sd, dtype=float), 1e-12)
    popt, pcov = curve_fit(model, psi1, np.asarray(mu, dtype=float), p0=(0.317, 0.0416),
                           sigma=sigma, absolute_sigma=sigma is not None)
    if popt[0] < 0:
        popt = -popt                  # same model; the covariance is unchanged
    return popt, np.sqrt(np.diag(pcov)), pcov
