"""``python -m latticeimpact bench``: how fast the kernels are, measured on this machine.

Each repeat times, one after another, the production force kernel, the straightforward numba
reference (:mod:`latticeimpact.impl_numba.reference`) and the NumPy baseline on the same
configuration (the preset's disk pressed into the wall, contact active); the medians over
repeats are reported.
On a shared virtual machine absolute times drift by tens of percent between runs, so the ratios
measured within one run are the robust figures.

``impacts`` times one whole impact (:func:`impact_costs`) at the calibrated regime and at
v0/c_wall = 0.1, three ways: the default (elastic disk, :data:`DEFAULT_INTEGRATOR` at its
default dt), the rigid disk at its default, and PEFRL at the old default (0.9 of its limit at
the old estimate ``omega^2 = omega_springs^2 + 2 k_c / m_min``, records every 0.05 R/c), each
with its COR error against a fine reference of the same model.

Both ``run_bench`` and ``against_lammps`` also record what they ran on (:func:`run_metadata`:
``machine``, ``date``, ``commit``, ``command``), so that a table written from their JSON
(``python -m validation.performance``) says where and when its numbers were measured.
"""

from __future__ import annotations

import datetime
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np
from tqdm import tqdm

from latticeimpact import impl_numba as D
from latticeimpact.impl_numba import (SCHEMES, compute_forces, new_tally, numpy_forces,
                                      repeat_forces, repeat_reference_forces)
from latticeimpact.interop.lammps import export, lammps_module, run_lammps
from latticeimpact.model.lattice import disk_lattice, rect_lattice
from latticeimpact.model.numerics import Numerics, dt_limit
from latticeimpact.model.scene import PRESET_SIZES, REGIMES, preset, speed_for
from latticeimpact.model.system import build_system, springs_omega

from .simulate import DivergenceError, integrate, run_impact


def _cpu_model():
    """The CPU's model name from ``/proc/cpuinfo`` (``platform.processor()`` is often empty
    or only the architecture on Linux), else ``platform.processor()``, else None."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name" and value.strip():
                return value.strip()
    except OSError:
        pass
    return platform.processor() or None


def machine(lammps=False) -> dict:
    """What a timing ran on: times only compare on the same machine, so every bench JSON
    carries it.

    Parameters
    ----------
    lammps : bool
        Also give the version of LAMMPS's Python module.

    Returns
    -------
    dict
        ``cpus``, ``platform``, ``processor`` (the CPU model, :func:`_cpu_model`),
        ``python``, ``numpy``, ``numba``, and with ``lammps`` the ``lammps`` version (None
        where the module is not importable).
    """
    out = {"cpus": os.cpu_count(), "platform": platform.platform(), "processor": _cpu_model(),
           "python": platform.python_version(), "numpy": np.__version__,
           "numba": numba.__version__}
    if lammps:
        module = lammps_module()
        version = getattr(module, "__version__", None) if module is not None else None
        out["lammps"] = None if version is None else str(version)
    return out


def checkout_commit():
    """The commit of the checkout this package runs from.

    Returns
    -------
    str or None
        ``git rev-parse --short HEAD`` there, or None where the package is not a git
        checkout's top level (an installed copy) or git cannot be run: a bench never fails
        for want of it.
    """
    root = Path(__file__).resolve().parents[2]
    try:
        p = subprocess.run(["git", "rev-parse", "--show-toplevel", "--short", "HEAD"],
                           cwd=root, capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    lines = p.stdout.split()
    if p.returncode != 0 or len(lines) != 2 or Path(lines[0]).resolve() != root:
        return None                   # the package is not its own checkout's top level
    return lines[1]


def _command(argv=None) -> list:
    """The run's argv, as ``python -m PACKAGE`` for a package's ``__main__`` and ``python -m
    PACKAGE.MODULE`` for a module run so (``python -m validation.report``)."""
    argv = list(sys.argv if argv is None else argv)
    if not argv:
        return []
    head = Path(argv[0])
    if head.name == "__main__.py":
        return ["python", "-m", head.parent.name, *argv[1:]]
    if head.suffix == ".py" and (head.parent / "__init__.py").is_file():
        return ["python", "-m", f"{head.parent.name}.{head.stem}", *argv[1:]]
    return [head.name, *argv[1:]]


def run_metadata(lammps=False) -> dict:
    """``{machine, date, commit, command}`` of a run starting now: taken before its first
    timing, so that the commit is the one whose code the run imported.

    Parameters
    ----------
    lammps : bool
        Record LAMMPS's version in ``machine`` too.

    Returns
    -------
    dict
        ``machine`` (:func:`machine`), ``date`` (now, ISO 8601 in UTC, to the second),
        ``commit`` (:func:`checkout_commit`) and ``command`` (the run's argv,
        :func:`_command`).
    """
    now = datetime.datetime.now(datetime.timezone.utc)
    return {"machine": machine(lammps), "date": now.isoformat(timespec="seconds"),
            "commit": checkout_commit(), "command": _command()}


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


def _old_default_dt(system) -> float:
    """PEFRL's default dt before the Hessian estimate: 0.9 of its limit at
    ``sqrt(omega_springs^2 + 2 k_c / m_min)``."""
    old = math.hypot(system.omega_springs,
                     math.sqrt(2.0 * system.contact_stiffness() / float(system.mass.min())))
    return 0.9 * SCHEMES["pefrl"].stability_limit / old


def _fresh_impact(scene, numerics):
    """One impact with nothing cached: lattices, assembly and frequency estimate included."""
    for f in (build_system, disk_lattice, rect_lattice, springs_omega):
        f.cache_clear()
    t = time.perf_counter()
    r = run_impact(scene, numerics)
    return r, time.perf_counter() - t


def impact_costs(preset_name, v0_over_c_wall=None, regime=None, seed=0, repeats=3,
                 reference_fraction=0.03) -> dict:
    """``{default, rigid, pefrl_old_default}``: each with ``loop_s`` (the driver's steps,
    :attr:`Trajectory.loop_s`),
    ``total_s`` (one impact from nothing: lattices, assembly, frequency estimate and loop),
    ``steps``, ``dt``, ``integrator``, ``cor`` and ``cor_error`` (against the same model at
    ``reference_fraction`` of PEFRL's limit); the rigid disk also has ``cor_minus_elastic``,
    its model error against the elastic reference.  Times are the fastest of ``repeats``, the
    three runs interleaved: on a shared machine the noise only ever adds time."""
    speed = speed_for(preset_name, v0_over_c_wall, regime)
    elastic = preset(preset_name, seed=seed, speed=speed)
    rigid = elastic.replaced(disk_model="rigid")
    runs = {"pefrl_old_default": (elastic, Numerics(       # its record clock is the old one
                integrator="pefrl", dt=_old_default_dt(build_system(elastic)))),
            "default": (elastic, Numerics()), "rigid": (rigid, Numerics())}
    refs = {}
    for name, scene in (("elastic", elastic), ("rigid", rigid)):
        dt = reference_fraction * dt_limit(build_system(scene), "pefrl")
        refs[name] = run_impact(scene, Numerics(integrator="pefrl", dt=dt)).cor
    out = {"preset": preset_name, "seed": seed, "repeats": repeats,
           "reference": {"integrator": "pefrl", "fraction_of_limit": reference_fraction, **refs}}
    best = {name: [math.inf, math.inf] for name in runs}
    results = {}
    for _ in range(repeats):
        for name, (scene, num) in runs.items():
            r, total = _fresh_impact(scene, num)
            loop_s = _timed_run(build_system(scene), num, r.steps)[0]
            best[name] = [min(best[name][0], loop_s), min(best[name][1], total)]
            results[name] = r
    for name, (scene, _) in runs.items():
        r = results[name]
        ref = refs["rigid" if scene.disk.rigid else "elastic"]
        out[name] = {"loop_s": best[name][0], "total_s": best[name][1], "steps": r.steps,
                     "dt": r.dt, "integrator": r.integrator, "disk": scene.disk.model,
                     "cor": r.cor, "cor_error": abs(r.cor - ref)}
        out["v0_over_c_wall"] = r.v0_over_c_wall
    out["rigid"]["cor_minus_elastic"] = out["rigid"]["cor"] - refs["elastic"]
    base = out["pefrl_old_default"]
    for name in ("default", "rigid"):
        out[name]["loop_speedup"] = base["loop_s"] / out[name]["loop_s"]
        out[name]["total_speedup"] = base["total_s"] / out[name]["total_s"]
    return out


RESOLUTIONS = (1, 2, 4)
"""The refinements :func:`run_bench` times (``preset(..., refine=K)``)."""
MAX_RESOLUTION = 8
"""The finest refinement the bench times: kuninaka2004 at K = 8 has 153 600 particles, and its
elastic impact alone some 10^4 steps of 4.6e5 bonds."""


def check_resolutions(preset_name, resolutions):
    """``ValueError`` for a refinement beyond :data:`MAX_RESOLUTION`, naming the bound and
    the size it would time, before any work."""
    sizes = PRESET_SIZES[preset_name]
    for k in resolutions:
        if k > MAX_RESOLUTION:
            raise ValueError(f"resolutions: K = {k} would time {preset_name} with "
                             f"{k * k * sum(sizes):.3g} particles and about "
                             f"{3 * k * k * sum(sizes):.2g} bonds, each impact some {k} times "
                             f"the steps of K = 1; the bound is K <= {MAX_RESOLUTION} "
                             f"({MAX_RESOLUTION**2 * sum(sizes)} particles)")


MIN_TIMED_S = 20.0
"""A resolution's loop is timed in at least ``--repeats`` rounds, and in as many more (up to
:data:`MAX_ROUNDS`) as take this long in all, s: a loop of a few milliseconds needs hundreds
of rounds before its fastest stops moving with the machine's noise."""
MAX_ROUNDS = 400


def resolution_costs(preset_name, refine, disk="elastic", seed=0, repeats=3) -> dict:
    """One impact of ``preset_name`` refined ``refine`` times, at its calibrated speed with
    the default numerics, its parts timed apart: building the system from nothing (lattices
    and arrays), the estimate of ``omega_max``, the integration loop (the driver's steps,
    ``loop_s``) and the whole :func:`integrate` call (``run_s``: the loop and the run's
    set-up and end; ``run_setup_s`` is the difference of the two fastest), each the fastest
    of ``repeats``; the loop's cost per
    bond and step (``loop_ns_per_bond_step``; the whole call's: ``run_over_force``) beside one
    force evaluation's per bond over the same arrays, with the disk pressed into the wall
    (``force_ns_per_bond``, fastest of as many batches of as many evaluations as the loop has
    steps, interleaved with the loop's rounds: ``repeats``, or more for a short loop,
    :data:`MIN_TIMED_S`), and their ratio."""
    speed = speed_for(preset_name, regime="calibrated", refine=refine)
    scene = preset(preset_name, seed=seed, speed=speed, refine=refine, disk_model=disk)
    for f in (build_system, disk_lattice, rect_lattice, springs_omega):
        f.cache_clear()
    t = time.perf_counter()
    system = build_system(scene)
    build_s = time.perf_counter() - t
    t = time.perf_counter()
    system.omega_max                               # a cached property: estimated once here
    omega_s = time.perf_counter() - t
    r = run_impact(scene)
    num = Numerics().resolved(system)
    bonds = len(system.bi)
    pos = pressed_configuration(system)
    frc, tally = np.zeros_like(pos), new_tally()
    nlist, contact = system.neighbour_list(), system.contact_set(num.skin)
    n = r.steps          # a batch as long as the loop: a noisy spell weighs on both alike
    repeat_forces(pos, frc, system.bonds, contact, nlist, tally, 2)
    loop_s, run_s = _timed_run(system, num, r.steps)
    force_us = math.inf
    rounds = max(repeats, min(MAX_ROUNDS, math.ceil(MIN_TIMED_S / run_s)))
    for _ in range(rounds):              # interleaved: a noisy spell slows both
        loop, run = _timed_run(system, num, r.steps)
        loop_s, run_s = min(loop_s, loop), min(run_s, run)
        force_us = min(force_us, _time(lambda k: repeat_forces(pos, frc, system.bonds, contact,
                                                               nlist, tally, k), n))
    loop_ns = loop_s / (r.steps * bonds) * 1e9
    run_ns = run_s / (r.steps * bonds) * 1e9
    force_ns = force_us / bonds * 1e3
    return {"refine": refine, "disk": disk, "particles": system.n, "bonds": bonds,
            "steps": r.steps, "dt": r.dt, "cor": r.cor, "build_s": build_s, "rounds": rounds,
            "omega_max_s": omega_s, "loop_s": loop_s, "run_s": run_s,
            "run_setup_s": run_s - loop_s, "loop_ns_per_bond_step": loop_ns,
            "force_ns_per_bond": force_ns, "loop_over_force": loop_ns / force_ns,
            "run_over_force": run_ns / force_ns}


def resolutions_costs(preset_name, resolutions=RESOLUTIONS, repeats=3) -> list:
    """:func:`resolution_costs` at each refinement, for the elastic and the rigid disk."""
    return [resolution_costs(preset_name, k, disk, repeats=repeats)
            for k in resolutions for disk in ("elastic", "rigid")]


def resolutions_summary(rows) -> str:
    return "\n".join(
        f"refine  K={q['refine']} {q['disk']:7s} {q['particles']:6d} particles "
        f"{q['bonds']:6d} bonds: build {q['build_s']:.3f} s, omega_max "
        f"{q['omega_max_s']:.3f} s, loop {q['loop_s'] * 1e3:.3g} ms ({q['steps']} steps, "
        f"fastest of {q['rounds']}): {q['loop_ns_per_bond_step']:.2f} ns per bond-step against "
        f"{q['force_ns_per_bond']:.2f} ns per bond for one force evaluation "
        f"(x{q['loop_over_force']:.2f}); with the run's set-up and end "
        f"({q['run_setup_s'] * 1e3:.2f} ms) x{q['run_over_force']:.2f}" for q in rows)


def _timed_run(system, numerics, steps) -> tuple:
    """``(loop_s, run_s)`` of one :func:`integrate` call: the time in the driver's steps
    (:attr:`Trajectory.loop_s`, as LAMMPS's "Loop time") and the whole call's (the run's
    set-up, first forces and record, and the peak's record after it, too)."""
    t = time.perf_counter()
    loop_s = integrate(system, numerics, steps).loop_s
    return loop_s, time.perf_counter() - t


LAMMPS_PSI1 = 2.0
"""The angle of the side-by-side impacts (oblique, as in the paper's range)."""


def _lammps_loop(directory) -> float:
    """LAMMPS's "Loop time" of the last run in ``directory``'s log, s."""
    log = (Path(directory) / "log.lammps").read_text()
    return float(re.findall(r"Loop time of (\S+) on", log)[-1])


def _fresh_lammps(directory) -> dict:
    """:func:`run_lammps` on ``directory`` in a process of its own, so that each timed round
    places LAMMPS's arrays in memory afresh: rounds that share one process share one
    placement, and the fastest of them then moves between bench runs."""
    code = ("import json, sys; from latticeimpact.interop.lammps import run_lammps; "
            "print(json.dumps(run_lammps(sys.argv[1])))")
    done = subprocess.run([sys.executable, "-c", code, str(directory)], capture_output=True,
                          text=True, check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def largest_stable_factor(separated, resolution=0.01, max_factor=4.0, who="the code"):
    """The largest factor of a reference step at which ``separated(factor)`` (an impact
    with the stop rule ends separated), to ``resolution``: from 1 up (or, where the run is
    unstable there, from the first of its halves that is stable), factors growing 1 %, 2 %,
    4 %, ... until a run does not separate, then bisection."""
    lo = 1.0
    while not separated(lo):                 # unstable at the reference: halve down to it
        lo *= 0.5
        if lo < 1e-3:
            raise ValueError(f"{who} diverged at every step down to 1e-3 of this project's "
                             "Verlet limit")
    step = resolution * lo
    while lo + step <= max_factor and separated(lo + step):
        lo, step = lo + step, 2.0 * step
    hi = lo + step
    while hi - lo > resolution * lo * 1.0001 and hi <= max_factor:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if separated(mid) else (lo, mid)
    return lo


def _scan_result(runs, factor) -> tuple:
    best = runs[factor]
    return ({"dt": best["dt"], "steps": best["steps"], "cor": best["cor"]},
            [{"dt": v["dt"], "status": v["status"]} for _, v in sorted(runs.items())])


def lammps_stable_dt(scene, limit, tmp, resolution=0.01, max_factor=4.0) -> tuple:
    """LAMMPS's largest stable Verlet dt, to ``resolution`` of this project's ``limit``
    (:func:`largest_stable_factor`).  Returns the largest stable one (dt, steps, COR) and
    every run of the scan."""
    runs = {}

    def separated(factor):
        dt = limit * factor
        d = Path(tmp) / f"scan{len(runs)}"
        export(scene, Numerics(integrator="verlet", dt=dt, allow_unstable=True), d, lean=True)
        r = run_lammps(d)
        runs[factor] = {"dt": dt, "status": r["status"], "steps": r["steps"], "cor": r["cor"]}
        return r["status"] == "separated"

    return _scan_result(runs, largest_stable_factor(separated, resolution, max_factor,
                                                    "LAMMPS"))


def own_stable_dt(scene, limit, resolution=0.01, max_factor=4.0) -> tuple:
    """This project's largest stable Verlet dt, found as LAMMPS's is
    (:func:`lammps_stable_dt`): a run is stable when it ends separated without diverging."""
    runs = {}

    def separated(factor):
        dt = limit * factor
        try:
            r = run_impact(scene, Numerics(integrator="verlet", dt=dt, allow_unstable=True))
            status, steps, cor = ("separated" if r.separated else "not separated"), r.steps, \
                r.cor
        except DivergenceError:
            status, steps, cor = "diverged", None, None
        runs[factor] = {"dt": dt, "status": status, "steps": steps, "cor": cor}
        return status == "separated"

    return _scan_result(runs, largest_stable_factor(separated, resolution, max_factor,
                                                    "this project"))


def lammps_side_by_side(preset_name, refine, disk, seed=0, repeats=3,
                        psi1=LAMMPS_PSI1) -> dict:
    """One impact of ``preset_name`` refined ``refine`` times at its calibrated speed and
    ``psi1``, here and in LAMMPS, for the ``disk`` model (LAMMPS's rigid disk: ``fix
    rigid/nve single``, the disk's bonds deleted), both with velocity Verlet.

    Each code runs at its own largest stable dt, found the same way (:func:`own_stable_dt`,
    :func:`lammps_stable_dt`); ``ratio`` compares those runs.  This project's default step
    (0.9 of its estimated limit, for a margin) is timed too, and ``ratio_at_default``
    compares it.  LAMMPS's loop is timed bare
    (:func:`latticeimpact.interop.lammps.bare_script`: the stop step of its own stop-rule run
    known in advance, no per-step compute, thermo off, its default atom sorting); this
    project's loop is :func:`integrate`'s steps with their records and stop tests
    (:attr:`Trajectory.loop_s`: as LAMMPS's "Loop time", without the set-up before the
    first step).  The codes' rounds alternate (ABAB): at least ``repeats`` and
    :data:`LAMMPS_MIN_ROUNDS`, or as many more (up to :data:`MAX_ROUNDS`) as fill
    :data:`MIN_TIMED_S` of LAMMPS and this project together.  A ratio is LAMMPS's loop time
    over this project's for the same simulated time.  ``ratio`` is the fastest LAMMPS loop
    over the fastest here (the fastest of many rounds is the least disturbed by the machine's
    other work); ``ratio_median`` is the median of the rounds' own ratios, and
    ``ratio_spread`` their spread (:func:`spread`).  ``ratio_at_default`` and its
    ``_median``, ``_spread`` are the same at this project's default step."""
    speed = speed_for(preset_name, regime="calibrated", refine=refine)
    scene = preset(preset_name, seed=seed, speed=speed, refine=refine, disk_model=disk,
                   angle_deg=math.degrees(math.atan(psi1)))
    system = build_system(scene)
    r = run_impact(scene)
    num = Numerics().resolved(system)
    limit = dt_limit(system, "verlet")
    own, own_scan = own_stable_dt(scene, limit)
    own_num = Numerics(integrator="verlet", dt=own["dt"], allow_unstable=True)
    with tempfile.TemporaryDirectory() as tmp:
        stable, scan = lammps_stable_dt(scene, limit, tmp)
        d = Path(tmp) / "bare"
        export(scene, Numerics(integrator="verlet", dt=stable["dt"], allow_unstable=True), d,
               bare_steps=stable["steps"])
        times = {"own": [], "default": [], "lammps": []}
        rounds, bare = repeats, None
        while len(times["own"]) < rounds:   # ABAB: a noisy spell slows every code alike
            times["own"].append(_timed_run(system, own_num, own["steps"])[0])
            times["default"].append(_timed_run(system, num, r.steps)[0])
            t = time.perf_counter()
            bare = _fresh_lammps(d)
            times["lammps"].append(_lammps_loop(d))
            if len(times["own"]) == 1:       # the rounds fill MIN_TIMED_S in all
                once = times["own"][0] + times["default"][0] + (time.perf_counter() - t)
                rounds = max(repeats, LAMMPS_MIN_ROUNDS,
                             min(MAX_ROUNDS, math.ceil(MIN_TIMED_S / once)))
    per_time = {k: np.array(v) / s for (k, v), s in
                zip(times.items(), (own["steps"] * own["dt"], r.steps * r.dt,
                                    stable["steps"] * stable["dt"]))}
    ratios = per_time["lammps"] / per_time["own"]
    at_default = per_time["lammps"] / per_time["default"]
    loop_s, default_s, lammps_loop = (min(times[k]) for k in ("own", "default", "lammps"))
    fastest = {k: float(v.min()) for k, v in per_time.items()}
    return {"refine": refine, "disk": disk, "preset": preset_name, "seed": seed, "psi1": psi1,
            "particles": system.n, "bonds": len(system.bi), "integrator": "verlet",
            "dt": own["dt"], "steps": own["steps"], "loop_s": loop_s, "cor": own["cor"],
            "own_scan": own_scan,
            "default_dt": r.dt, "default_steps": r.steps, "default_loop_s": default_s,
            "default_cor": r.cor,
            "lammps_dt": stable["dt"], "lammps_steps": stable["steps"],
            "lammps_loop_s": lammps_loop, "lammps_cor": bare["cor"],
            "lammps_stop_rule_cor": stable["cor"], "lammps_scan": scan, "rounds": rounds,
            "ratio": fastest["lammps"] / fastest["own"],
            "ratio_median": float(np.median(ratios)), "ratio_spread": spread(ratios),
            "ratio_at_default": fastest["lammps"] / fastest["default"],
            "ratio_at_default_median": float(np.median(at_default)),
            "ratio_at_default_spread": spread(at_default)}


LAMMPS_MIN_ROUNDS = 10
"""The fewest rounds of each code in a side-by-side: a K = 4 impact fills
:data:`MIN_TIMED_S` in three, too few for a fastest that does not move between runs."""


SPREAD_MAX = 0.10
"""A ratio whose rounds' interquartile range exceeds this fraction of their median is too
noisy to hold a target: the summary warns."""


def spread(values) -> dict:
    """The spread of a quantity's rounds, as pyperf reports one: the median, the quartiles,
    the extremes, the interquartile range over the median (``relative_iqr``) and whether it
    is within :data:`SPREAD_MAX` (``trusted``)."""
    v = np.asarray(values, dtype=float)
    q1, med, q3 = np.percentile(v, [25, 50, 75])
    rel = float((q3 - q1) / med) if med else math.inf
    return {"median": float(med), "q1": float(q1), "q3": float(q3), "min": float(v.min()),
            "max": float(v.max()), "rounds": int(len(v)), "relative_iqr": rel,
            "trusted": bool(rel <= SPREAD_MAX)}


def against_lammps(preset_name="kuninaka2004", resolutions=RESOLUTIONS, seed=0, repeats=3,
                   progress=False) -> dict:
    """:func:`lammps_side_by_side` at each refinement, for the elastic and the rigid disk:
    ``{"against_lammps": [...]}``, one object per K and disk model."""
    if not resolutions:
        raise ValueError("--against lammps needs at least one refinement in --resolutions "
                         "(e.g. 1,2,4)")
    preset(preset_name)                    # refuses an unknown name before any bar starts
    if lammps_module() is None:
        raise ValueError("LAMMPS's Python module is not importable: pip install -e '.[lammps]'")
    meta = run_metadata(lammps=True)
    jobs = [(k, disk) for k in resolutions for disk in ("elastic", "rigid")]
    rows = []
    for k, disk in tqdm(jobs, desc="against LAMMPS", unit="impact", disable=not progress,
                        leave=False):
        rows.append(lammps_side_by_side(preset_name, k, disk, seed=seed, repeats=repeats))
    return {"preset": preset_name, "psi1": LAMMPS_PSI1, "seed": seed, "repeats": repeats,
            "against_lammps": rows, **meta}


def run_bench(preset_name="kuninaka2004", repeats=7, impact=True, compile_times=True,
              progress=False, resolutions=RESOLUTIONS) -> dict:
    """Medians over ``repeats`` of every timing; see the module docstring.  ``resolutions``:
    the refinements timed by :func:`resolution_costs`, for the elastic and the rigid disk
    (``result["resolutions"]``); ``machine``, ``date``, ``commit`` and ``command``:
    :func:`run_metadata`."""
    meta = run_metadata()
    system = build_system(preset(preset_name))
    num = Numerics().resolved(system)
    pos = pressed_configuration(system)
    frc, tally = np.zeros_like(pos), new_tally()
    nlist, contact = system.neighbour_list(), system.contact_set(num.skin)
    out = np.zeros(5)
    args_ref = (system.bi, system.bj, system.rest, system.ka, system.kb, system.surf_d,
                system.surf_w, contact.law, out)
    repeat_forces(pos, frc, system.bonds, contact, nlist, tally, 2)
    repeat_reference_forces(pos, frc, *args_ref, 2)
    n_prod, n_ref, n_np = 4000, 2000, 50
    prod, ref, npy = [], [], []
    steps = {name: [] for name in SCHEMES}
    drift_kick = {name: s.arrays for name, s in SCHEMES.items()}
    n_steps = 1000
    log = D.new_log(n_steps + 2, system.n, system.nd + len(system.surf_w))
    free_run = D.StopRule(0.0, 1.0, 1e300, False, -np.inf)
    def time_steps(drift, kick, n):
        state = D.State(pos.copy(), system.vel0.copy(), np.zeros_like(pos),
                        system.rigid_state())
        compute_forces(state.pos, state.frc, system.bonds, contact, nlist, tally, True)
        log.count[0] = 0
        t = time.perf_counter()
        D.advance(state, system.bodies, system.bonds, contact, nlist, tally,
                  D.Coefficients(drift, kick), D.Clock(num.dt, 0, n, 10, 1), log, free_run)
        return (time.perf_counter() - t) / n * 1e6

    time_steps(*drift_kick["verlet"], 10)      # loads the driver before the first timing
    for _ in range(repeats):
        prod.append(_time(lambda n: repeat_forces(pos, frc, system.bonds, contact, nlist,
                                                     tally, n), n_prod))
        ref.append(_time(lambda n: repeat_reference_forces(pos, frc, *args_ref, n), n_ref))
        npy.append(_time(lambda n: [numpy_forces(pos, *args_ref[:-1]) for _ in range(n)], n_np))
        for name, (drift, kick) in drift_kick.items():
            steps[name].append(time_steps(drift, kick, n_steps))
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
        n = max(1, min(5, repeats))
        regimes = {"v0/c_wall=0.1": dict(v0_over_c_wall=0.1)}
        if "calibrated" in REGIMES.get(preset_name, {}):
            regimes = {"calibrated": dict(regime="calibrated"), **regimes}
        by_regime = {k: impact_costs(preset_name, repeats=n, **kw) for k, kw in regimes.items()}
        result["impacts"] = next(iter(by_regime.values()))
        result["impacts_by_regime"] = by_regime
    result["resolutions"] = resolutions_costs(preset_name, resolutions, repeats)
    if compile_times:
        result["compile"] = _compile_times()
    result.update(meta)
    return result


def summary(r) -> str:
    lines = [
        f"bench   preset={r['preset']} ({r['particles']} particles, {r['mobile']} mobile, "
        f"{r['bonds']} bonds), " + (f"median of {r['repeats']} repeats" if r['repeats'] > 1
                                      else "one repeat"),
        f"force   {r['force_eval_us']:.2f} us per evaluation (springs + contact)",
        f"        straightforward numba: {r['reference_numba_us']:.2f} us "
        f"(x{r['speedup_vs_reference']:.2f}),  NumPy: {r['numpy_us']:.1f} us "
        f"(x{r['speedup_vs_numpy']:.1f})",
        "step    " + ",  ".join(f"{k}: {v:.1f} us ({r['force_evaluations_per_step'][k]} forces)"
                               for k, v in r["step_us"].items()),
    ]
    if r.get("resolutions"):
        lines.append(resolutions_summary(r["resolutions"]))
    for regime, imp in r.get("impacts_by_regime", {}).items():
        ref = imp["reference"]
        label = regime if regime == "calibrated" else "at"
        lines.append(f"impact  {label} v0/c_wall = {imp['v0_over_c_wall']:.3g}, seed "
                     f"{imp['seed']}, fastest of {imp['repeats']}: loop / whole impact; |de| "
                     f"against {ref['integrator']} at {ref['fraction_of_limit']:g} of its limit")
        for name, d in ((k, imp[k]) for k in ("pefrl_old_default", "default", "rigid")):
            speed = (f"  x{d['loop_speedup']:.1f} / x{d['total_speedup']:.1f}"
                     if "loop_speedup" in d else "")
            lines.append(f"  {name:18s} {d['disk']:7s} {d['integrator']:7s} dt={d['dt']:<8.4g} "
                         f"{d['steps']:6d} steps  {d['loop_s']:6.3f} s / {d['total_s']:6.3f} s  "
                         f"|de| = {d['cor_error']:.1e}{speed}")
        lines.append("  rigid - elastic disk: e differs by "
                     f"{imp['rigid']['cor_minus_elastic']:+.1e}")
    if "compile" in r:
        lines.append(f"compile first impact: {r['compile']['cold_s']:.1f} s cold, "
                     f"{r['compile']['cached_s']:.1f} s with the numba cache")
    return "\n".join(lines)


def against_summary(r) -> str:
    lines = [f"against LAMMPS  {r['preset']}, Psi1 = {r['psi1']:g}, seed {r['seed']}, at the "
             "calibrated speed of each K, velocity Verlet; the codes' rounds alternate, at "
             f"least {max(r['repeats'], LAMMPS_MIN_ROUNDS)} and {MIN_TIMED_S:g} s in all; each code at its own "
             "largest stable dt, here with records and stop tests, LAMMPS bare; and here at "
             "the default dt (0.9 of the estimated limit); ratios: LAMMPS's fastest round "
             "over the fastest here, then the median of the rounds' own ratios [quartiles]"]
    for q in r["against_lammps"]:
        s, sd = q["ratio_spread"], q["ratio_at_default_spread"]
        lines.append(
            f"  K={q['refine']} {q['disk']:7s} {q['particles']:6d} particles: here "
            f"{q['loop_s']:7.3f} s ({q['steps']} steps of {q['dt']:.4g}), LAMMPS "
            f"{q['lammps_loop_s']:7.3f} s ({q['lammps_steps']} of {q['lammps_dt']:.4g}), "
            f"fastest of {q['rounds']}: LAMMPS x{q['ratio']:.2f} slower per simulated time "
            f"(median x{s['median']:.2f} [{s['q1']:.2f}-{s['q3']:.2f}]); e = {q['cor']:.10f} "
            f"here, {q['lammps_cor']:.10f} in LAMMPS")
        lines.append(
            f"  {'':16s}{'':17s}here at the default {q['default_loop_s']:7.3f} s "
            f"({q['default_steps']} of {q['default_dt']:.4g}): LAMMPS "
            f"x{q['ratio_at_default']:.2f} slower (median x{sd['median']:.2f} "
            f"[{sd['q1']:.2f}-{sd['q3']:.2f}]); e = {q['default_cor']:.10f}")
        for name, x in (("ratio", s), ("ratio at the default", sd)):
            if not x["trusted"]:
                lines.append(f"  warning: K={q['refine']} {q['disk']}: the {name}'s rounds "
                             f"spread by {x['relative_iqr']:.0%} of their median (quartiles), "
                             f"more than {SPREAD_MAX:.0%}: too noisy to hold a target; rerun "
                             "on a quiet machine")
    return "\n".join(lines)
