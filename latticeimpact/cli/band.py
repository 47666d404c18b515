"""``latticeimpact band``: the band test of a preset's disk or wall lattice."""

from __future__ import annotations

import json
import sys

from latticeimpact.model.scene import preset

from .options import add_lattice_options, scene_keywords


def add_parser(sub):
    b = sub.add_parser("band", help="band test of a preset's disk or wall lattice")
    b.add_argument("--body", required=True, help="disk | wall")
    b.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help="scene preset (default kuninaka2004)")
    b.add_argument("--seeds", type=int, default=10, metavar="N",
                   help="lattice seeds (>= 2; default 10)")
    b.add_argument("--grips", default="clamped", help="clamped | sliding (default clamped)")
    b.add_argument("--aspect", type=float, default=4.0, help="length / width (default 4)")
    add_lattice_options(b)
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=run)


def run(args) -> int:
    # start-up: the band test needs scikit-fem (the shared protocol) and scipy.optimize,
    # which no other command loads
    from latticeimpact.runs.statics import body_band, check_aspect, check_band_seeds

    check_aspect(args.aspect)                      # before the preset's lattices are built
    check_band_seeds(args.seeds)
    scene = preset(args.preset, **scene_keywords(args))
    r = body_band(scene, args.body, seeds=args.seeds, grips=args.grips, aspect=args.aspect)
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
        return 0
    print(f"band    {args.preset} {r['body']} lattice, {r['seeds']} seeds, {r['n']} particles, "
          f"{r['grips']} grips, aspect {r['aspect']:g}, k_theta/(k_a l^2) = "
          f"{args.angular_ratio:g}")
    print(f"        nu2D = {r['nu_mean']:.4f} +- {r['nu_sd']:.4f} (gauge), "
          f"{r['nu_average_mean']:.4f} +- {r['nu_average_sd']:.4f} (full length)")
    print(f"        E2D  = {r['E_mean']:.5g} +- {r['E_sd']:.3g} m c^2/R^2 "
          f"= {r['E_mean'] / r['ka']:.4f} k_a")
    print(f"        (mean +- sd over the {r['seeds']} seeds)")
    return 0
