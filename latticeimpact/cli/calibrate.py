"""``latticeimpact calibrate``: the speed at which the mean normal-impact COR equals a target
(the paper's 0.95); see :func:`latticeimpact.runs.calibrate.calibrate`."""

from __future__ import annotations

import json
import sys

from latticeimpact.interop.io import check_writable, write_atomic
from latticeimpact.model.scene import WALL_TO_DISK_STIFFNESS
from latticeimpact.model.numerics import plan
from latticeimpact.runs.calibrate import (CALIBRATION_FILE, MAX_POINTS, PAPER_NORMAL_COR,
                                          calibrate, check_calibration)
from latticeimpact.runs.sweep import Store

from .interrupt import keeping
from .options import add_disk_option, add_lattice_options, duration, scene_keywords


def add_parser(sub):
    k = sub.add_parser("calibrate", help="find the speed at which the mean normal-impact COR "
                                         "equals a target (the paper's 0.95)")
    k.add_argument("--preset", default="kuninaka2004", metavar="NAME")
    k.add_argument("--target-cor", type=float, default=PAPER_NORMAL_COR, metavar="E",
                   help=f"mean e(0) to reach, in (0, 1) (default {PAPER_NORMAL_COR:g}, the "
                        "paper's)")
    k.add_argument("--samples", type=int, default=30, metavar="N",
                   help="lattices per speed (default 30)")
    k.add_argument("--seed", type=int, default=2004, metavar="S",
                   help="sweep seed of the lattices (default 2004, the report's)")
    k.add_argument("--start", type=float, default=0.1, metavar="X",
                   help="first v0/c_wall tried (default 0.1)")
    k.add_argument("--out", default="calibration", metavar="DIR",
                   help="result store, resumable (default ./calibration)")
    k.add_argument("--workers", type=int, metavar="N", help="local processes (default: all cores)")
    k.add_argument("--wall-ratio", type=float, default=WALL_TO_DISK_STIFFNESS, metavar="R",
                   help=f"k_wall / k_disk (default {WALL_TO_DISK_STIFFNESS:g}, the paper's)")
    add_disk_option(k, "the disk model to calibrate (default elastic)")
    add_lattice_options(k)
    k.add_argument("--json", action="store_true", help="print exactly one JSON object")
    k.set_defaults(func=run)


def run(args) -> int:
    options = scene_keywords(args)
    disk = options.pop("disk_model", "elastic")
    scene = check_calibration(args.preset, args.target_cor, samples=args.samples,
                              start=args.start, disk=disk, options=options)
    check_writable(args.out, "out")                # a refusal leaves no directory behind
    c_wall = scene.units.c_wall(scene.wall.material.ka, scene.wall.material.mass)
    first = plan(scene.replaced(speed=args.start * c_wall))
    print(f"calibrate  {args.preset}: up to {MAX_POINTS} speeds x {args.samples} lattices "
          f"({MAX_POINTS * args.samples} normal impacts); at v0/c_wall = {args.start:g} each "
          f"is at most {first.max_steps} steps (up to about {duration(first.seconds)} of one "
          "core), slower speeds take longer", file=sys.stderr if args.json else sys.stdout,
          flush=True)
    store = Store(args.out)

    def saved():
        return (f"{len(store.load())} impacts are saved in {store.directory}; resume with "
                f"the same command: python -m latticeimpact {' '.join(sys.argv[1:])}")

    with keeping(saved):
        cal = calibrate(args.preset, args.target_cor, samples=args.samples, seed=args.seed,
                        store=store, workers=args.workers, progress=sys.stderr.isatty(),
                        start=args.start, disk=disk, options=options)
    out = cal.to_dict()
    write_atomic(store.directory / CALIBRATION_FILE, json.dumps(out, indent=1) + "\n")
    if args.json:
        sys.stdout.write(json.dumps(out) + "\n")
        return 0
    print(f"calibrate  {cal.preset} ({cal.disk} disk): mean e(0) over {cal.samples} lattices = "
          f"{cal.target_cor} (a calibration of the impact speed, nothing else)")
    print(f"  v0/c_wall = {cal.v0_over_c_wall:.4g}  (95 % interval {cal.ci[0]:.4g} to "
          f"{cal.ci[1]:.4g}),  v0/c_disk = {cal.v0_over_c_disk:.4g}")
    print(f"  slope de(0)/dln(v0) = {cal.slope_per_log_speed:.4g}")
    for p in cal.points:
        print(f"  v0/c_wall = {p.v0_over_c_wall:8.4g}  e(0) = {p.cor:.4f} +- {p.se:.4f} (se, "
              f"n = {p.n} of {p.total})")
    print(f"  stored in {store.directory}/ (rerun the same command to resume)")
    return 0
