"""``latticeimpact bench``: time the kernels, the integrators and one impact."""

from __future__ import annotations

import json
import sys

from latticeimpact.model.scene import check_preset
from latticeimpact.runs.bench import (RESOLUTIONS, against_lammps, against_summary,
                                      check_resolutions, resolutions_costs,
                                      resolutions_summary, run_bench, summary)

MAX_REPEATS = 1000
"""The most repeats of each timing (the kernels' medians settle within a few dozen)."""


def add_parser(sub):
    c = sub.add_parser("bench", help="time the kernels, the integrators and one impact")
    c.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help="scene preset (default kuninaka2004)")
    c.add_argument("--repeats", type=int, default=7, metavar="N",
                   help="repeats of each timing: the medians of the kernel and step "
                        "timings are printed, the fastest of the loops; a resolution's "
                        "short loop runs more rounds, 20 s in all (default 7)")
    c.add_argument("--no-impact", action="store_true", help="skip the whole-impact timing")
    c.add_argument("--no-compile", action="store_true", help="skip the compile timings")
    c.add_argument("--against", metavar="CODE",
                   help="lammps: one impact here and in LAMMPS at each K of --resolutions, "
                        "elastic and rigid disk, LAMMPS timed bare (needs the lammps extra; "
                        "at most 3 repeats), and each K's loop against its forces")
    c.add_argument("--resolutions", default=",".join(map(str, RESOLUTIONS)), metavar="LIST",
                   help="refinements K to time, elastic and rigid disk, each with its build, "
                        "omega_max estimate, loop (the driver's steps) and whole run (the "
                        "loop with its set-up and end) apart (default 1,2,4; '' for none)")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=run)


def run(args) -> int:
    if not 1 <= args.repeats <= MAX_REPEATS:
        raise ValueError(f"repeats must be in [1, {MAX_REPEATS}], got {args.repeats}")
    check_preset(args.preset)
    ks = parse_resolutions(args.resolutions)
    check_resolutions(args.preset, ks)                   # before any timing
    if args.against is not None:
        if args.against != "lammps":
            raise ValueError(f"--against must be lammps, got {args.against!r}")
        r = against_lammps(args.preset, resolutions=ks, repeats=min(args.repeats, 3),
                           progress=not args.json)
        # the same run also times each K's loop against its forces: every figure of the
        # comparison then comes from one run
        r["resolutions"] = resolutions_costs(args.preset, ks, args.repeats)
        print(json.dumps(r) if args.json else
              against_summary(r) + "\n" + resolutions_summary(r["resolutions"]))
        return 0
    r = run_bench(args.preset, args.repeats, impact=not args.no_impact,
                  compile_times=not args.no_compile,
                  resolutions=ks)
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
    else:
        print(summary(r))
    return 0


def parse_resolutions(text):
    """``--resolutions``: distinct integers >= 1, comma-separated; '' for none."""
    if not text.strip():
        return ()
    parts = [k.strip() for k in text.split(",")]
    try:
        ks = [int(k) for k in parts]
    except ValueError:
        raise ValueError(f"resolutions must be a list of integers like 1,2,4, got {text!r}")
    bad = [k for k in ks if k < 1]
    if bad:
        raise ValueError(f"resolutions must be integers >= 1, got {bad[0]} in {text!r}")
    repeated = sorted({k for k in ks if ks.count(k) > 1})
    if repeated:
        raise ValueError(f"resolutions must differ, got K = {repeated[0]} twice in {text!r}")
    return tuple(ks)
