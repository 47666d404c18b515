"""Theory functions: limits and identities that the paper's and Johnson's formulas must obey."""

import numpy as np
import pytest
from hypothesis import given, strategies as st
from scipy.integrate import quad

from fem_reference import theory as th

from .strategies import cors, mus, psi1s as psi, tilts as tilt


@given(psi, cors, mus)
def test_eq1_reduces_to_e_alpha_without_tilt(p, e_alpha, mu):
    assert th.cor_paper(p, e_alpha, mu, 0.0) == pytest.approx(e_alpha, rel=1e-12)


@given(psi, cors, mus, tilt)
def test_eq1_is_the_exact_kinematics_of_a_tilted_normal(p, e_alpha, mu, t):
    """Build u, u' explicitly, rotate the normal by alpha, and compare with Eq. (1)."""
    a = np.arctan(t)
    u = np.array([p, -1.0])                          # u_n = 1, Psi1 = p
    n_a, t_a = np.array([-np.sin(a), np.cos(a)]), np.array([np.cos(a), np.sin(a)])
    if 1 + p * t <= 0:
        return
    p2 = th.psi2_alpha(p, e_alpha, mu, t)
    d = -(u @ n_a)
    # u' from its tilted components: u'.n^a = e^a d, u'.t^a = Psi2^a d
    u_after = e_alpha * d * n_a + p2 * d * t_a
    e_lab = -(u_after @ [0, 1]) / (u @ [0, 1])
    assert th.cor_paper(p, e_alpha, mu, t) == pytest.approx(e_lab, rel=1e-9, abs=1e-12)


@given(psi, tilt)
def test_psi1_alpha_is_the_tangent_of_the_rotated_incidence(p, t):
    if 1 + p * t <= 0:
        return
    assert th.psi1_alpha(p, t) == pytest.approx(np.tan(np.arctan(p) - np.arctan(t)), rel=1e-9,
                                                abs=1e-12)


@given(mus, tilt)
def test_mu_conventions_differ_by_the_sign_of_the_tilt(mu, t):
    if mu * abs(t) >= 1:
        return
    assert th.mu_tilted(mu, t, "paper") == pytest.approx(th.mu_tilted(mu, -t, "lab"), rel=1e-12)
    assert th.mu_tilted(mu, t, "lab") == pytest.approx(np.tan(np.arctan(mu) - np.arctan(t)),
                                                       rel=1e-9, abs=1e-12)


def test_johnson_exponent_and_tilt_vanish_without_friction():
    for beta in (0.3, 0.46, 0.5):
        assert th.johnson_exponent(0.0, beta) == 0.0
        assert th.johnson_exponent(1e-9, beta) < 1e-9
        assert th.tan_alpha_johnson(-0.5, 0.5, 0.0, beta) == 0.0
        assert th.tan_alpha_johnson(-0.5, 0.5, 1e-9, beta) > -1e-9
    assert th.tan_alpha_paper(-0.5, 0.5, 1e-12, 0.075) < 1e-10
    assert th.tan_alpha_paper(-0.5, 0.5, 0.0, 0.075) == 0.0


@given(st.floats(0.01, 2.0), st.floats(0.2, 0.5))
def test_johnson_pressure_solves_the_sliding_integral_equation(mu, beta):
    """(1/pi) PV int p/(x-s) ds - beta mu p(x) must be linear in x with slope E*/2R
    (the sign of the friction term is the FEM's, see theory.SLIDING_SURFACE_SIGN)."""
    x_a, x_c = th.johnson_contact(0.5, mu, beta)
    p = lambda s: th.johnson_pressure(s, x_a, x_c, 1.0, mu, beta)   # noqa: E731
    xs = np.linspace(x_a + 0.1, x_c - 0.1, 5)
    lhs = [-quad(p, x_a, x_c, weight="cauchy", wvar=x, limit=200)[0] / np.pi - beta * mu * p(x)
           for x in xs]
    slope, intercept = np.polyfit(xs, lhs, 1)
    # linear through the cylinder's lowest point x = 0: intercept 0, and slope > 0
    assert abs(intercept) < 1e-6 * slope and slope > 0
    assert np.allclose(np.polyval([slope, intercept], xs), lhs, rtol=1e-6, atol=1e-9)


def test_johnson_pressure_carries_the_load():
    x_a, x_c = th.johnson_contact(0.4, 0.5, 0.45)
    total = quad(lambda s: th.johnson_pressure(s, x_a, x_c, 2.5, 0.5, 0.45), x_a, x_c)[0]
    assert total == pytest.approx(2.5, rel=1e-8)


def test_paper_tilt_is_about_2_over_beta_squared_johnson_for_small_mu():
    nu, mu = 0.075, 1e-4
    beta = th.beta_plane_strain(nu)
    ratio = th.tan_alpha_paper(-0.5, 0.5, mu, nu) / th.tan_alpha_johnson(-0.5, 0.5, mu, beta)
    assert ratio == pytest.approx(-2 / beta**2, rel=1e-3)


def test_plane_stress_beta_is_plane_strain_beta_of_the_equivalent_nu():
    for nu2d in (0.0, 0.075, 1 / 3, 0.5):
        assert th.beta_plane_stress(nu2d) == pytest.approx(
            th.beta_plane_strain(nu2d / (1 + nu2d)), rel=1e-12)


def test_walton_sticking_branch_applies_below_the_critical_ratio():
    e_a, mu, b0 = 0.9, 0.3, 0.4
    crit = 3 * (1 + e_a) * mu / (1 + b0)
    low, high = 0.5 * crit, 2 * crit
    assert th.psi2_alpha(low, e_a, mu, 0.0, branch="walton", beta0=b0) == pytest.approx(-b0 * low)
    assert th.psi2_alpha(high, e_a, mu, 0.0, branch="walton", beta0=b0) == pytest.approx(
        high - 3 * (1 + e_a) * mu)


def test_mu_toy_fit_recovers_its_parameters():
    psi1 = np.linspace(0.2, 8.0, 15)
    cor = np.full_like(psi1, 0.9)
    mu = th.mu_toy(psi1, 0.317, 0.0416, cor, 0.1)
    popt, perr, _ = th.fit_mu_toy(psi1, mu, cor, 0.1)
    np.testing.assert_allclose(popt, [0.317, 0.0416], rtol=1e-6)
    assert np.all(perr < 1e-6)
    # the mirror branch (-zeta, -eta_rho) is the same model; the zeta >= 0 branch is returned
    mu_neg = th.mu_toy(psi1, -0.2, -0.05, cor, 0.1)
    popt, _, _ = th.fit_mu_toy(psi1, mu_neg, cor, 0.1)
    np.testing.assert_allclose(popt, [0.2, 0.05], rtol=1e-6)
