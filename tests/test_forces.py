"""Forces: F = -grad E for springs and contact, Newton's third law, the shifted cutoff."""

import math

import numpy as np
import pytest
from hypothesis import given

from latticeimpact import build_system, evaluate
from latticeimpact.runs.bench import pressed_configuration
from latticeimpact.model.scene import Material

from .strategies import jitters, press_depths, small_seeds
from .tolerances import FD_RTOL, FD_STEP, NEWTON_ATOL


def _energy(system, pos):
    _, e = evaluate(system, pos)
    return e["springs_disk"] + e["springs_wall"] + e["contact"]


def finite_difference_forces(system, pos):
    """-dE/dx by central differences of step ``FD_STEP``, for every coordinate."""
    fd = np.zeros_like(pos)
    for i in range(system.n):
        for a in range(2):
            p, m = pos.copy(), pos.copy()
            p[i, a] += FD_STEP
            m[i, a] -= FD_STEP
            fd[i, a] = -(_energy(system, p) - _energy(system, m)) / (2 * FD_STEP)
    return fd


def _pressed(system, depth, jitter, seed):
    """The disk lowered until its bottom is ``depth`` below the contact cutoff, plus noise."""
    return pressed_configuration(system, depth=depth, jitter=jitter, seed=seed)


@given(seed=small_seeds, depth=press_depths, jitter=jitters)
def test_force_is_minus_the_gradient_of_the_energy(tiny, seed, depth, jitter):
    system = build_system(tiny.replaced(seed=seed % 5))
    pos = _pressed(system, depth, jitter, seed)
    frc, _ = evaluate(system, pos)
    fd = finite_difference_forces(system, pos)
    scale = np.abs(frc).max()
    np.testing.assert_allclose(frc, fd, atol=FD_RTOL * max(scale, 1e-3))


def test_contact_is_active_in_the_pressed_configuration(tiny):
    system = build_system(tiny)
    _, e = evaluate(system, _pressed(system, 0.5, 0.0, 0))
    assert e["pairs"] > 0 and e["contact"] > 0 and e["fy"] > 0


@given(seed=small_seeds, depth=press_depths)
def test_forces_are_equal_and_opposite(tiny, seed, depth):
    system = build_system(tiny)
    pos = _pressed(system, depth, 0.03, seed)
    frc, e = evaluate(system, pos)
    np.testing.assert_allclose(frc.sum(axis=0), 0.0, atol=NEWTON_ATOL)
    # the contact force on the disk equals minus that on the wall's contact surface
    disk_only = build_system(tiny, with_wall=False)
    f_springs_disk, _ = evaluate(disk_only, pos[: system.nd])
    np.testing.assert_allclose(frc[: system.nd].sum(axis=0) - f_springs_disk.sum(axis=0),
                               [e["fx"], e["fy"]], atol=NEWTON_ATOL)


def test_contact_energy_and_force_vanish_continuously_at_the_cutoff(tiny):
    system = build_system(tiny)
    c = tiny.contact
    # the disk's lowest particle straight above a wall particle near the middle: every other
    # pair is then farther than rc, and a rigid shift of the disk strains no spring
    i = system.surf_d[np.argmin(system.pos0[system.surf_d, 1])]
    j = system.surf_w[np.argmin(np.abs(system.pos0[system.surf_w, 0]))]

    def pair(r):
        pos = system.pos0.copy()
        pos[: system.nd] += pos[j] + [0.0, r] - pos[i]
        frc, e = evaluate(system, pos)
        assert e["pairs"] <= 1
        return e["contact"], frc[i, 1]

    for eps in (1e-3, 1e-5, 1e-7):
        u, f = pair(c.rc - eps * c.rc)
        # U_s ~ U''(rc) (rc - r)^2 / 2 and F ~ U''(rc) (rc - r) near the cutoff
        k = c.A / c.lam**2 * math.exp(-c.rc / c.lam)
        assert 0 < u <= k * (eps * c.rc) ** 2
        assert 0 < f <= 1.01 * k * eps * c.rc
    u, f = pair(c.rc * (1 + 1e-9))
    assert u == 0.0 and abs(f) < NEWTON_ATOL     # only the round-off of the rigid shift


def test_quartic_term_is_dropped_only_where_kb_is_zero(tiny):
    assert build_system(tiny).quartic
    import dataclasses
    harmonic = dataclasses.replace(
        tiny, disk=dataclasses.replace(tiny.disk, material=Material(tiny.disk.material.ka)),
        wall=dataclasses.replace(tiny.wall, material=Material(tiny.wall.material.ka)))
    system = build_system(harmonic)
    assert not system.quartic
    pos = _pressed(system, 0.3, 0.05, 1)
    _, e = evaluate(system, pos)
    s = np.hypot(*(pos[system.bj] - pos[system.bi]).T) - system.rest
    assert e["springs_disk"] + e["springs_wall"] == pytest.approx(
        0.5 * (system.ka * s**2).sum(), rel=1e-12)
