"""``latticeimpact sweep``: many impacts over angles and samples, resumable
(:mod:`latticeimpact.runs.sweep`)."""

from __future__ import annotations

import json
import sys

from latticeimpact.impl_numba import scheme
from latticeimpact.interop.io import check_writable
from latticeimpact.model.scene import EDGE_MARGIN_MIN, preset
from latticeimpact.runs.sweep import (MAX_SWEEP, OUTCOMES, ROW_COLUMNS, SWEEP_PARAMETERS, Store,
                                      check_parameters, check_tasks, connect, parse_angles,
                                      parse_psi1, require_distributed, run_tasks,
                                      sweep_parameters, sweep_tasks, write_outputs)

from .interrupt import keeping
from .options import (add_numerics_options, add_run_options, add_scene_options, duration,
                      scene_keywords, speed_source)


def add_parser(sub):
    w = sub.add_parser("sweep", help="many impacts over angles and samples, resumable")
    add_scene_options(w, angles=False)
    a = w.add_mutually_exclusive_group(required=True)
    a.add_argument("--angles", metavar="LIST|START:STOP:N", help="degrees: 0,30,45 or 0:80:9")
    a.add_argument("--psi1", dest="psi1_list", metavar="LIST|START:STOP:N",
                   help="Psi1 = tan(angle) values: 0,1,2,5 or 0:10:11")
    w.add_argument("--samples", type=int, default=10, metavar="N",
                   help="lattice samples per angle (default 10)")
    w.add_argument("--out", required=True, metavar="DIR", help="result directory (resumable)")
    w.add_argument("--workers", type=int, metavar="N", help="local processes (default: all cores)")
    w.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask distributed scheduler, tcp://host:port (needs the dist extra)")
    w.add_argument("--seed", type=int, default=0, metavar="S",
                   help="sweep seed, from which each impact's lattice seed is derived (default 0)")
    add_numerics_options(w)
    add_run_options(w)
    w.add_argument("--merge", action="store_true",
                   help="add to a store made with other parameters (preset, speed, scene "
                        "options, numerics or seed); without it such a store is refused")
    w.set_defaults(func=run)


def tasks_from_args(args):
    """The sweep's tasks, each (angle, sample) once; ``ValueError`` for bad input."""
    preset(args.preset)                           # validates the name
    scheme(args.integrator)
    angles = (parse_angles(args.angles) if args.angles is not None
              else parse_psi1(args.psi1_list))
    angles = list(dict.fromkeys(angles))          # a repeated angle is one angle
    for name in ("samples", "workers"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise ValueError(f"{name} must be >= 1, got {v}")
    if args.seed < 0:
        raise ValueError(f"seed must be >= 0, got {args.seed}")
    if len(angles) * args.samples > MAX_SWEEP:
        raise ValueError(f"a sweep of {len(angles)} angles x {args.samples} samples = "
                         f"{len(angles) * args.samples} impacts exceeds the limit of {MAX_SWEEP}; "
                         "split it into several sweeps")
    changes = scene_keywords(args)
    speed = changes.pop("speed")
    return sweep_tasks(args.preset, angles, args.samples, args.seed, speed=speed,
                       changes=tuple(sorted(changes.items())), dt=args.dt,
                       integrator=args.integrator, allow_unstable=args.force_dt,
                       step_budget=args.max_steps)


def run(args) -> int:
    tasks = tasks_from_args(args)
    if args.scheduler is not None:
        require_distributed()                     # before any work or progress bar
    worst = check_tasks(tasks)                    # an unstable dt or a huge run, at once
    check_writable(args.out, "out")
    client = connect(args.scheduler) if args.scheduler is not None else None
    try:
        store, have = _sweep(args, tasks, worst, client)
    finally:
        if client is not None:
            client.close()
    stored = list(store.load().values())
    out = write_outputs(store, stored, args.out)
    print(f"sweep   {len(tasks)} impacts ({len(tasks) - have} run now, {have} reused) in "
          f"{args.out}" + (f"; the summary covers all {len(stored)} stored"
                            if len(stored) > len(tasks) else ""))
    print_summary(out["summary"])
    return 0


def _sweep(args, tasks, worst, client):
    """Record the sweep's parameters, run its missing impacts into its store (Ctrl-C says
    how many are saved), and return the store and how many were there before."""
    check_parameters(args.out, sweep_parameters(tasks, args.seed), args.merge)
    store = Store(args.out, csv_columns=ROW_COLUMNS)
    keys = {t.key for t in tasks}
    have = len(set(store.load()) & keys)
    print(f"sweep   {len(tasks)} impacts of {args.preset} ({len(tasks) // args.samples} angles "
          f"x {args.samples} samples): {have} already in {args.out}, {len(tasks) - have} to "
          f"run, each at most {worst.max_steps} steps (up to about "
          f"{duration(worst.seconds)} of one core at that cap)", flush=True)
    note = speed_source(args)["regime_note"]
    if note:
        print(f"note    {note}", flush=True)

    def saved():
        return (f"{len(set(store.load()) & keys)} of {len(tasks)} impacts are saved in "
                f"{args.out}; resume with: python -m latticeimpact {' '.join(sys.argv[1:])}")

    with keeping(saved):
        run_tasks(tasks, store, workers=args.workers, progress=True,
                  desc=f"sweep {args.preset}", scheduler=client)
    return store, have


def print_summary(summary):
    """One line per summary entry: the angle, n and e +- se, and what was left out."""
    several = len({tuple(map(json.dumps, (e[f] for f in SWEEP_PARAMETERS)))
                   for e in summary}) > 1
    for e in summary:
        m, se = e["cor"], e["cor_se"]
        others = ", ".join(f"{e[k]} {k.replace('_', ' ')}" for k in OUTCOMES[1:] if e[k])
        label = (f"  {e['preset']} v0={e['speed']:.4g} c"
                 + "".join(f" {k}={v}" for k, v in json.loads(e["changes"] or "[]"))
                 if several else "")
        print(f"{label}  angle {e['angle_deg']:7.3f}  Psi1 {e['psi1']:7.3f}  n={e['count']:4d}  "
              f"e = {'n/a' if m is None else f'{m:.4f}'} +- "
              f"{'n/a' if se is None else f'{se:.4f}'} (se)"
              + (f"  [left out: {others}]" if others else ""))
    if any(e["edge_limited"] for e in summary):
        print(f"note: edge-limited impacts came within {EDGE_MARGIN_MIN:g} R of the wall's fixed "
              "sides (the wall is too narrow for them) and are left out of the means")
