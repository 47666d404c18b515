"""``python -m validation.against_lammps``: one impact here and in LAMMPS, from the same export.

It exports the scene and runs the export through LAMMPS's Python module
(:mod:`latticeimpact.interop.lammps`; the optional extra: ``pip install -e '.[lammps]'``),
runs the same impact here with
velocity Verlet at the same dt, and prints both codes' COR, mu, steps and contact duration
and their differences.  Below v0/c_wall = 0.3 one impact is a smooth function of its initial
state, so the two must agree to ``TOLERANCE``; it exits 1 if they do not, 2 on bad input or
without LAMMPS.  Faster impacts are chaotic (round-off grows by ~e every 2 R/c after
t ~ 40 R/c): there it prints the differences and exits 0.
"""

from __future__ import annotations

from latticeimpact.cli import interrupt

interrupt.install(__name__)     # Ctrl-C from here on, the imports below too: one line, 130

import dataclasses
import json
import sys
import tempfile

from latticeimpact.cli.options import OneLineParser, add_scene_options, scene_from_args
from latticeimpact.interop.lammps import export, run_lammps
from latticeimpact.model.numerics import Numerics
from latticeimpact.runs.simulate import run_impact

TOLERANCE = 1e-10
"""|e_LAMMPS - e_here| and |mu_LAMMPS - mu_here| in the deterministic regime: the same step
in another summation order, and the contact from a spline table (measured ~1e-13)."""
DETERMINISTIC = 0.3     # v0/c_wall below which one impact is not chaotic


def compare(scene, numerics=None, directory=None) -> dict:
    """Both codes on ``scene`` (velocity Verlet at the default or given dt)."""
    numerics = numerics or Numerics(integrator="verlet")
    with tempfile.TemporaryDirectory() as tmp:
        info = export(scene, numerics, directory or tmp)
        theirs = run_lammps(info["directory"])
    here = run_impact(scene, dataclasses.replace(numerics, dt=info["dt"]))
    ours = {"status": "separated" if here.separated else
            "slid_off" if here.slid_off else "punched_through" if here.punched_through
            else "capped", "steps": here.steps, "cor": here.cor, "mu": here.mu,
            "contact_duration": here.contact_duration, "time_s": here.wall_time_s}
    diff = {k: (abs(theirs[k] - ours[k]) if ours[k] is not None else None)
            for k in ("cor", "mu", "contact_duration", "steps")}
    deterministic = here.v0_over_c_wall < DETERMINISTIC
    agree = (theirs["status"] == ours["status"] and diff["steps"] == 0
             and diff["cor"] is not None and diff["cor"] <= TOLERANCE
             and diff["mu"] <= TOLERANCE)
    return {"v0_over_c_wall": here.v0_over_c_wall, "dt": info["dt"], "lammps": theirs,
            "latticeimpact": ours, "difference": diff, "deterministic": deterministic,
            "tolerance": TOLERANCE, "agree": agree}


def main(argv=None) -> int:
    """Run the comparison with ``argv``; returns the exit code (0 agree, 1 disagree, 2 bad
    input or no LAMMPS, 130 Ctrl-C)."""
    return interrupt.run(_main, argv)


def _main(argv) -> int:
    p = OneLineParser(prog="python -m validation.against_lammps",
                      description="One impact here and in LAMMPS, from the same export.")
    add_scene_options(p)
    p.add_argument("--seed", type=int, default=0, metavar="N", help="lattice seed (default 0)")
    p.add_argument("--dt", type=float, metavar="DT", help="time step (default Verlet's)")
    p.add_argument("--json", action="store_true", help="print exactly one JSON object")
    args = p.parse_args(argv)
    try:
        scene = scene_from_args(args)
        r = compare(scene, Numerics(integrator="verlet", dt=args.dt))
    except (ValueError, RuntimeError) as exc:
        sys.stderr.write(f"{p.prog}: error: {exc}\n")
        return 2
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
    else:
        a, b, d = r["lammps"], r["latticeimpact"], r["difference"]
        print(f"lammps  v0/c_wall = {r['v0_over_c_wall']:.4g}, velocity Verlet, dt = "
              f"{r['dt']:.6g} R/c")
        for name, x in (("LAMMPS", a), ("latticeimpact", b)):
            print(f"  {name:14s} {x['status']:10s} steps={x['steps']:<7d} cor={x['cor']!r:22s} "
                  f"mu={x['mu']!r:22s} contact={x['contact_duration']!r} R/c  "
                  f"({x['time_s']:.2f} s)")
        print(f"  difference     steps {d['steps']}, cor {d['cor']:.2e}, mu {d['mu']:.2e}, "
              f"contact {d['contact_duration']:.2e} R/c (tolerance {r['tolerance']:g})")
        if not r["deterministic"]:
            print("  chaotic regime: round-off grows, so no agreement is required")
    if r["deterministic"] and not r["agree"]:
        return 1
    return 0


if __name__ == "__main__":
    interrupt.exit(main())
