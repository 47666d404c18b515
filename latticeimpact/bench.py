"""``python -m latticeimpact bench``: how fast the kernels are, measured on this machine.

Each repeat times, one after another, the production force kernel, the straightforward numba
reference (:mod:`latticeimpact.reference`) and the NumPy baseline on the same configuration (the
preset's disk pressed into the wall, contact active); the medians over repeats are reported.
On a shared virtual machine absolute times drift by tens of percent between runs, so the ratios
measured within one run are the robust figures.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

from . import driver as D
from ._jit import kernel
from .integrators import SCHEMES
from .kernels import compute_forces, new_tally
from .observables import RECORD
from .reference import numpy_forces, reference_forces
from .scene import preset
from .simulate import Numerics, run_impact
from .system import build_system


@kernel
def _loop_production(pos, frc, bonds, contact, nlist, tally, n):
    for _ in range(n):
        compute_forces(pos, frc, bonds, contact, nlist, tally, False)


@kernel
def _loop_reference(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, law, out, n):
    for _ in range(n):
        reference_forces(pos, frc, bi, bj, rest, ka, kb, surf_d, surf_w, law, out)


def pressed_configuration(system, depth=0.3, jitter=1e-3, seed=0):
    """The disk lowered into contact range (``depth`` of rc) with small random strains."""
    scene = system.scene
    pos = system.pos0.copy()
    pos[: system.nd, 1] -= scene.impact.gap - scene.contact.rc * (1.0 - depth)
    rng = np.random.default_rng(seed)
    pos[system.mobile] += jitter * system.disk.spacing * rng.normal(size=(len(system.mobile), 2))
    return pos


def _time(fn, n):
    t = time.perf_counter()
    fn(n)
    return (time.perf_counter() - t) / n * 1e6


def _compile_times():
    """Seconds to import and run a first tiny impact with an empty and with a warm cache."""
    code = ("import time; t = time.perf_counter(); from latticeimpact import *; "
            "run_impact(preset('tiny'), Numerics(dt=4e-3, t_max=2.0)); "
            "print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = []
        for _ in range(2):
            p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                               text=True, check=True)
            out.append(float(p.stdout.strip().splitlines()[-1]))
    return {"cold_s": out[0], "cached_s": out[1]}


def run_bench(preset_name="kuninaka2004", repeats=7, impact=True, compile_times=True,
              progress=False) -> dict:
    """Medians over ``repeats`` of every timing; see the module docstring."""
    system = build_system(preset(preset_name))
    num = Numerics().resolved(system)
    pos = pressed_configuration(system)
    frc, tally = np.zeros_like(pos), new_tally()
    nlist, contact = system.neighbour_list(), system.contact_set(num.skin)
    out = np.zeros(5)
    args_ref = (system.bi, system.bj, system.rest, system.ka, system.kb, system.surf_d,
                system.surf_w, contact.law, out)
    _loop_production(pos, frc, system.bonds, contact, nlist, tally, 2)
    _loop_reference(pos, frc, *args_ref, 2)
    n_prod, n_ref, n_np = 4000, 2000, 50
    prod, ref, npy = [], [], []
    steps = {name: [] for name in SCHEMES}
    drift_kick = {name: s.arrays for name, s in SCHEMES.items()}
    n_steps = 1000
    log = D.Log(np.zeros(n_steps + 2, dtype=RECORD), np.zeros(1, dtype=np.int64),
                -np.ones(2, dtype=np.int64))
    free_run = D.StopRule(0.0, 1.0, 1e300, False, -np.inf)
    for _ in range(repeats):
        prod.append(_time(lambda n: _loop_production(pos, frc, system.bonds, contact, nlist,
                                                     tally, n), n_prod))
        ref.append(_time(lambda n: _loop_reference(pos, frc, *args_ref, n), n_ref))
        npy.append(_time(lambda n: [numpy_forces(pos, *args_ref[:-1]) for _ in range(n)], n_np))
        for name, (drift, kick) in drift_kick.items():
            state = D.State(pos.copy(), system.vel0.copy(), np.zeros_like(pos),
                            system.rigid_state())
            compute_forces(state.pos, state.frc, system.bonds, contact, nlist, tally, True)
            log.count[0] = 0
            t = time.perf_counter()
            D.advance(state, system.bodies, system.bonds, contact, nlist, tally,
                      D.Scheme(drift, kick), D.Clock(num.dt, 0, n_steps, 10), log, free_run)
            steps[name].append((time.perf_counter() - t) / n_steps * 1e6)
    med = statistics.median
    result = {
        "preset": preset_name, "particles": system.n, "mobile": int(len(system.mobile)),
        "bonds": int(len(system.bi)), "repeats": repeats,
        "force_eval_us": med(prod), "reference_numba_us": med(ref), "numpy_us": med(npy),
        "speedup_vs_reference": med(ref) / med(prod), "speedup_vs_numpy": med(npy) / med(prod),
        "step_us": {name: med(v) for name, v in steps.items()},
        "force_evaluations_per_step": {name: s.force_evaluations for name, s in SCHEMES.items()},
        "numba_threads": os.environ.get("NUMBA_NUM_THREADS"),
    }
    if impact:
        times = []
        r = None
        for _ in range(max(1, min(3, repeats // 3))):
            r = run_impact(preset(preset_name), num)
            times.append(r.wall_time_s)
        result["impact_s"] = med(times)
        result["impact_steps"] = r.steps
        result["impact_dt"] = num.dt
        result["impact_integrator"] = num.integrator
    if compile_times:
        result["compile"] = _compile_times()
    return result


def summary(r) -> str:
    lines = [
        f"bench   preset={r['preset']} ({r['particles']} particles, {r['mobile']} mobile, "
        f"{r['bonds']} bonds), median of {r['repeats']} repeats",
        f"force   {r['force_eval_us']:.2f} us per evaluation (springs + contact)",
        f"        straightforward numba: {r['reference_numba_us']:.2f} us "
        f"(x{r['speedup_vs_reference']:.2f}),  NumPy: {r['numpy_us']:.1f} us "
        f"(x{r['speedup_vs_numpy']:.1f})",
        "step    " + ",  ".join(f"{k}: {v:.1f} us ({r['force_evaluations_per_step'][k]} forces)"
                               for k, v in r["step_us"].items()),
    ]
    if "impact_s" in r:
        lines.append(f"impact  {r['impact_s']:.1f} s ({r['impact_steps']} steps of "
                     f"{r['impact_integrator']}, dt = {r['impact_dt']:g})")
    if "compile" in r:
        lines.append(f"compile first impact: {r['compile']['cold_s']:.1f} s cold, "
                     f"{r['compile']['cached_s']:.1f} s with the numba cache")
    return "\n".join(lines)


def main(args) -> int:
    r = run_bench(args.preset, args.repeats, impact=not args.no_impact,
                  compile_times=not args.no_compile)
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
    else:
        print(summary(r))
    return 0
