"""``latticeimpact export``: a scene as a LAMMPS data file and input script that run the
impact as here (:mod:`latticeimpact.interop.lammps`)."""

from __future__ import annotations

import json
import sys

from latticeimpact.interop.io import check_writable
from latticeimpact.interop.lammps import export, export_plan

from .options import (add_run_options, add_scene_options, numerics_from_args, scene_from_args,
                      speed_source)


def add_parser(sub):
    x = sub.add_parser("export", help="write a scene as a LAMMPS data file and input script "
                                      "that run the impact as here")
    add_scene_options(x)
    x.add_argument("--format", default="lammps", help="lammps (the only one)")
    x.add_argument("--out", required=True, metavar="DIR", help="directory to write into")
    x.add_argument("--seed", type=int, default=0, metavar="N", help="lattice seed (default 0)")
    x.add_argument("--temperature", type=float, metavar="T", help="initial temperature")
    x.add_argument("--dt", type=float, metavar="DT", help="time step (default: Verlet's)")
    x.add_argument("--integrator", default="verlet", metavar="NAME",
                   help="verlet (LAMMPS's fix nve; the only one it runs)")
    add_run_options(x)
    x.add_argument("--json", action="store_true", help="print exactly one JSON object")
    x.set_defaults(func=run)


def run(args) -> int:
    if args.format != "lammps":
        raise ValueError(f"format must be lammps, got {args.format!r}")
    scene, numerics = scene_from_args(args), numerics_from_args(args)
    export_plan(scene, numerics)          # a refused run leaves no directory behind
    check_writable(args.out, "out")
    info = export(scene, numerics, args.out)
    if args.json:
        sys.stdout.write(json.dumps({**info, **speed_source(args)}) + "\n")
        return 0
    print(f"export  {', '.join(info['files'])} in {info['directory']}: {info['atoms']} "
          f"atoms, {info['bonds']} bonds, velocity Verlet at dt = {info['dt']:.6g} R/c, "
          f"stop rule every {info['check_every']} steps")
    print(f"        run: cd {info['directory']} && lmp -in in.impact   (or python -m "
          "validation.against_lammps to compare)")
    return 0
