"""The continuum reference: analytic checks, Johnson, convergence, band tests, bad input."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.sparse.linalg import spsolve

from fem_reference import theory as th
from fem_reference.band import band_fem
from fem_reference.contact import hertz_half_width, solve_tilt
from fem_reference.elasticity import assemble, graded_line, graded_nodes

from .tolerances import (CERRUTI_RTOL, HERTZ_RTOL, JOHNSON_RTOL, TILT_CONVERGENCE)


@given(st.floats(0.5, 20.0), st.floats(-0.9, 0.9), st.floats(0.005, 0.1),
       st.floats(0.0, 2.0), st.floats(1.0, 1.3), st.sampled_from([4.0, 16.0, math.inf]))
def test_graded_line_is_fine_about_its_point_and_grows_away(half, where, h, reach, growth,
                                                            coarsest):
    """Every mesh's node rows.  Each side of the fine point: the steps h within reach of it,
    then each at most growth times the one before and at most coarsest h, none shorter than
    h, but for the last, which ends on the edge (at most 1.5 times the step it replaces).
    The ends are exact, and a line about its midpoint is its own mirror image."""
    lo, hi, at, hmax = -half, half, where * half, coarsest * h
    xs = graded_line(lo, hi, at, h, reach, growth, hmax)
    assert xs[0] == lo and xs[-1] == hi and np.count_nonzero(xs == at) == 1
    for side in (xs[xs >= at] - at, (at - xs[xs <= at])[::-1]):
        steps = np.diff(side)
        body, last = steps[:-1], steps[-1]
        n_fine = math.floor(min(reach, side[-1]) / h + 1e-9)
        assert np.allclose(body[:n_fine], h, rtol=1e-9)
        assert np.all(body >= h * (1 - 1e-9)) and np.all(body <= hmax * (1 + 1e-9))
        assert np.all(body[1:] <= growth * body[:-1] * (1 + 1e-9))
        previous = body[-1] if len(body) else h
        assert 0 < last <= 1.5 * min(previous * growth, hmax) * (1 + 1e-9)
    mirror = graded_line(lo, hi, 0.0, h, reach, growth, hmax)
    assert np.allclose(mirror, -mirror[::-1], atol=1e-12 * half)


@pytest.fixture(scope="module")
def halfplane_sliding():
    return solve_tilt(0.2, 0.3, load=0.05, block="halfplane")


def test_frictionless_contact_is_hertz_and_untilted():
    r = solve_tilt(0.2, 0.0, load=0.05, block="halfplane")
    assert r.contact_length / 2 == pytest.approx(hertz_half_width(0.05), rel=HERTZ_RTOL)
    assert abs(r.x_a + r.x_c) < 1e-3 * r.contact_length
    assert abs(r.tan_alpha_linear) < 1e-3
    assert r.load == pytest.approx(0.05, rel=1e-12) and r.tangential_load == 0.0


def test_cerruti_sign_and_jump_of_a_tangential_point_force():
    """The FEM fixes the sign in theory.SLIDING_SURFACE_SIGN: the surface sinks ahead."""
    W, D, nu = 200.0, 100.0, 0.2
    m = assemble(graded_nodes(-W / 2, W / 2, -1, 1, 0.02), graded_nodes(-D, 0, -1, 0, 0.02),
                 1.0, nu)
    p = m.mesh.p
    fixed = np.flatnonzero((np.abs(np.abs(p[0]) - W / 2) < 1e-9) | (p[1] < -D + 1e-9))
    free = np.setdiff1d(np.arange(m.ndofs), m.node_dofs(fixed).ravel())
    f = np.zeros(m.ndofs)
    origin = np.flatnonzero((np.abs(p[0]) < 1e-12) & (np.abs(p[1]) < 1e-12))[0]
    f[m.node_dofs([origin])[0, 0]] = 1.0
    u = np.zeros(m.ndofs)
    u[free] = spsolve(m.K[free][:, free].tocsc(), f[free])
    uy = {x: u[m.node_dofs([np.flatnonzero((np.abs(p[0] - x) < 1e-9)
                                           & (np.abs(p[1]) < 1e-12))[0]])[0, 1]]
          for x in (-0.5, 0.5)}
    assert np.sign(uy[0.5]) == th.SLIDING_SURFACE_SIGN
    assert (uy[-0.5] - uy[0.5]) / 2 == pytest.approx((1 - nu) / 2, rel=CERRUTI_RTOL)


def test_fem_reproduces_johnson_on_the_large_block(halfplane_sliding):
    r = halfplane_sliding
    assert r.johnson_offset_ratio == pytest.approx(1.0, rel=JOHNSON_RTOL)
    assert r.tan_alpha_linear == pytest.approx(r.tan_alpha_johnson, rel=JOHNSON_RTOL)
    assert r.johnson_pressure_rel_l2 < 0.03
    assert r.tan_alpha_linear < 0           # the normal turns away from the incoming disk
    assert r.tan_alpha_paper > 0             # the paper's formula has the other sign


def test_tilt_is_converged_under_refinement():
    coarse = solve_tilt(0.28, 0.3, load=0.05, block="paper", resolution=40)
    fine = solve_tilt(0.28, 0.3, load=0.05, block="paper", resolution=80)
    assert fine.tan_alpha_linear == pytest.approx(coarse.tan_alpha_linear, rel=TILT_CONVERGENCE)
    assert fine.dofs > 2.5 * coarse.dofs


def test_indentation_control_matches_load_control():
    by_load = solve_tilt(0.2, 0.2, load=0.03, block="paper")
    by_indent = solve_tilt(0.2, 0.2, indent=by_load.indentation, block="paper", h=by_load.h)
    assert by_indent.load == pytest.approx(0.03, rel=2e-2)
    assert by_indent.tan_alpha_linear == pytest.approx(by_load.tan_alpha_linear, rel=5e-2)


@pytest.mark.parametrize("nu", [-0.3, 0.0, 0.28, 0.6])
def test_sliding_grips_give_the_material_constants(nu):
    r = band_fem(nu, "sliding", 4.0)
    assert r.nu_gauge == pytest.approx(nu, abs=1e-9) and r.nu_average == pytest.approx(nu, abs=1e-9)
    assert r.E_gauge == pytest.approx(1.0, rel=1e-9)


def test_clamped_grips_bias_shrinks_with_aspect():
    biases = [1 - band_fem(0.28, "clamped", a).nu_average / 0.28 for a in (1, 4, 20)]
    assert biases[0] > biases[1] > biases[2] > 0
    assert band_fem(0.28, "clamped", 8).nu_gauge == pytest.approx(0.28, rel=2e-3)


@pytest.mark.parametrize("kwargs,name", [
    (dict(nu=1.0, mu=0.1, load=0.05), "nu"), (dict(nu=float("nan"), mu=0.1, load=0.05), "nu"),
    (dict(nu=0.2, mu=-0.1, load=0.05), "mu"), (dict(nu=0.2, mu=0.1, load=0.0), "load"),
    (dict(nu=0.2, mu=0.1, indent=-1.0), "indent"), (dict(nu=0.2, mu=0.1), "exactly one"),
    (dict(nu=0.2, mu=0.1, load=0.05, resolution=2), "too coarse"),
    (dict(nu=0.2, mu=0.1, load=0.05, block="moon"), "block"),
])
def test_bad_fem_input_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        solve_tilt(**kwargs)


def test_bad_band_input():
    with pytest.raises(ValueError, match="grips"):
        band_fem(0.2, "glued")
    with pytest.raises(ValueError, match="nu"):
        band_fem(-1.0)
