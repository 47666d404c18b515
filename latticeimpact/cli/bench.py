"""``latticeimpact bench``: time the kernels, the integrators and one impact."""

from __future__ import annotations

import json
import sys

from latticeimpact.runs.bench import against_lammps, against_summary, run_bench, summary


def add_parser(sub):
    c = sub.add_parser("bench", help="time the kernels, the integrators and one impact")
    c.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help="scene preset (default kuninaka2004)")
    c.add_argument("--repeats", type=int, default=7, metavar="N",
                   help="repeats of each timing; medians are printed (default 7)")
    c.add_argument("--no-impact", action="store_true", help="skip the whole-impact timing")
    c.add_argument("--no-compile", action="store_true", help="skip the compile timings")
    c.add_argument("--against", metavar="CODE",
                   help="lammps: time one impact here and in LAMMPS (needs the lammps extra)")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=run)


def run(args) -> int:
    if args.repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {args.repeats}")
    if args.against is not None:
        if args.against != "lammps":
            raise ValueError(f"--against must be lammps, got {args.against!r}")
        r = against_lammps(args.preset, repeats=args.repeats)
        print(json.dumps(r) if args.json else against_summary(r))
        return 0
    r = run_bench(args.preset, args.repeats, impact=not args.no_impact,
                  compile_times=not args.no_compile)
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
    else:
        print(summary(r))
    return 0
