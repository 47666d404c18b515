"""The optimized kernels give the physics of the straightforward ones."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from latticeimpact import Numerics, build_system, evaluate, preset, run_impact
from latticeimpact.runs.bench import pressed_configuration
from latticeimpact.impl_numba import numpy_forces, reference_forces
from latticeimpact.model.scene import LITERAL_SPEED

from .strategies import small_seeds
from .tolerances import PIN_RTOL


def _reference(system, pos):
    frc, out = np.zeros_like(pos), np.zeros(5)
    reference_forces(pos, frc, system.bi, system.bj, system.rest, system.ka, system.kb,
                     system.surf_d, system.surf_w, system.contact_set().law, out)
    return frc, out


@given(seed=small_seeds, depth=st.floats(0.0, 0.8), name=st.sampled_from(["tiny",
                                                                                    "small"]))
def test_production_forces_equal_the_reference(seed, depth, name):
    system = build_system(preset(name))
    pos = pressed_configuration(system, depth=depth, jitter=0.05, seed=seed)
    frc, e = evaluate(system, pos)
    ref, out = _reference(system, pos)
    scale = np.abs(ref).max()
    np.testing.assert_allclose(frc, ref, atol=PIN_RTOL * scale)
    assert e["springs_disk"] + e["springs_wall"] == pytest.approx(out[0], rel=1e-11)
    assert e["contact"] == pytest.approx(out[1], rel=1e-11, abs=1e-300)
    assert e["pairs"] == out[4]
    npf, e_np, ec_np = numpy_forces(pos, system.bi, system.bj, system.rest, system.ka,
                                    system.kb, system.surf_d, system.surf_w,
                                    system.contact_set().law)
    np.testing.assert_allclose(npf, ref, atol=PIN_RTOL * scale)


@given(seed=small_seeds, name=st.sampled_from(["tiny", "kuninaka2004"]))
def test_spring_forces_are_the_one_loop_formula_bit_for_bit(seed, name):
    """The production springs (gather, vectorised bond forces, scatter) do the reference's
    operations on the same numbers in the same order: the same bits, not just close ones.
    The disk is out of contact range, so only springs act."""
    system = build_system(preset(name))
    pos = system.pos0 + 0.02 * system.disk.spacing * np.random.default_rng(seed).normal(
        size=system.pos0.shape)
    frc, _ = evaluate(system, pos)
    ref, out = _reference(system, pos)
    assert out[4] == 0
    np.testing.assert_array_equal(frc, ref)


@given(u=st.lists(st.floats(-1e3, 1e3), max_size=100))
def test_lane_sums_are_the_sum_to_round_off_and_repeat_bit_for_bit(u):
    """The energies' summation order (:func:`lane_sum`): within ``len(u)`` ulps of
    ``sum |u|`` of the exact sum, and the same bits every time."""
    import math
    from latticeimpact.impl_numba.kernels import lane_sum
    a = np.array(u, dtype=np.float64)
    total = lane_sum(a)
    bound = max(len(u), 1) * np.finfo(float).eps * float(np.abs(a).sum())
    assert abs(total - math.fsum(u)) <= bound
    assert lane_sum(a.copy()) == total


def test_pinned_impact_observables():
    """A regression pin: the tiny preset's normal impact at dt = 4e-3, recorded every 0.01 R/c
    (measured at the commit that optimised the kernels).  A physics change moves these numbers
    far more than the tolerance, which only absorbs round-off from the summation order."""
    r = run_impact(preset("tiny", speed=LITERAL_SPEED),
                   Numerics(integrator="forest-ruth", dt=4e-3, record_dt=0.01))
    assert r.cor == pytest.approx(PINNED["cor"], rel=1e-6)
    assert r.contact_duration == pytest.approx(PINNED["contact_duration"], rel=1e-6)
    assert r.steps == PINNED["steps"]


# The straightforward kernel (before the optimisation) gave cor = 0.3673777162672288 for this
# run: 3e-9 from the value below, the round-off of a different summation order over 45878 steps.
PINNED = {"cor": 0.3673777150429414, "contact_duration": 183.148, "steps": 45878}


def test_numba_cache_is_dropped_when_any_source_changes(tmp_path):
    """numba re-checks only a kernel's own file; the package drops its cache on any change."""
    from latticeimpact.impl_numba import drop_stale_cache
    (tmp_path / "a.py").write_text("x = 1\n")
    cache = tmp_path / "__pycache__"
    drop_stale_cache(tmp_path)
    (cache / "a.f-1.py311.nbi").write_text("index")
    drop_stale_cache(tmp_path)                       # unchanged sources: the cache stays
    assert (cache / "a.f-1.py311.nbi").exists()
    (tmp_path / "b.py").write_text("y = 2\n")         # another file changed
    drop_stale_cache(tmp_path)
    assert not (cache / "a.f-1.py311.nbi").exists()
