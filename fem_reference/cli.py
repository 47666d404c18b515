"""``python -m fem_reference tilt|band``: the continuum reference from the command line.

Bad input exits with code 2 and one line naming the parameter.
"""

from __future__ import annotations

import argparse
import json
import sys

from .band import band_fem
from .contact import BLOCKS, solve_tilt

EXIT_BAD_INPUT = 2


class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line, with exit code 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(EXIT_BAD_INPUT)


def _tilt(args):
    r = solve_tilt(args.nu, args.mu, load=args.load, indent=args.indent, block=args.block,
                   resolution=args.resolution, keep_field=bool(args.save))
    if args.save:
        from .elasticity import save_vtu
        model, u = r.field
        save_vtu(model, u, args.save)
    d = r.to_dict()
    if args.json:
        print(json.dumps(d, default=float))
    else:
        print(f"tilt    block={r.block} nu={r.nu:g} mu={r.mu:g} load={r.load:.4g} E R "
              f"indent={r.indentation:.4g} R  ({r.dofs} dofs, h={r.h:.3g} R)")
        print(f"contact x_a={r.x_a:.5g}  x_c={r.x_c:.5g}  length={r.contact_length:.5g} R")
        print(f"tan(alpha): linear={r.tan_alpha_linear:.5g}  geometric={r.tan_alpha_geometric:.5g}"
              f"  Johnson={r.tan_alpha_johnson:.5g}  seed formula={r.tan_alpha_seed:.5g}")
        print(f"Johnson offset ratio={d['johnson_offset_ratio']}  pressure rel. L2 "
              f"difference={r.johnson_pressure_rel_l2:.3g}")
        print(f"time    set-up {r.setup_time_s:.2f} s, both solves {r.solve_time_s:.4f} s")
    return 0


def _band(args):
    r = band_fem(args.nu, args.grips, args.aspect)
    if args.json:
        print(json.dumps(r.to_dict(), default=float))
    else:
        print(f"band    nu={r.nu:g} grips={r.grips} aspect={r.aspect:g} ({r.dofs} dofs)")
        print(f"        nu_gauge={r.nu_gauge:.5g}  nu_average={r.nu_average:.5g}  "
              f"E_gauge={r.E_gauge:.5g}  E_average={r.E_average:.5g}  (true E = 1)")
    return 0


def build_parser():
    parser = OneLineParser(prog="python -m fem_reference",
                     description="Continuum (plane-stress FEM) reference for latticeimpact.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    t = sub.add_parser("tilt", help="sliding contact of a rigid circle: contact ends and tilt")
    t.add_argument("--nu", type=float, required=True, help="2D Poisson ratio in (-1, 1)")
    t.add_argument("--mu", type=float, required=True, help="friction coefficient >= 0")
    g = t.add_mutually_exclusive_group(required=True)
    g.add_argument("--load", type=float, help="normal load per unit thickness, in E R")
    g.add_argument("--indent", type=float, help="indentation depth, in R")
    t.add_argument("--block", default="seed", help=f"{' | '.join(BLOCKS)} (default seed)")
    t.add_argument("--resolution", type=float, default=40,
                   help="elements across the contact half-width (default 40)")
    t.add_argument("--save", metavar="PATH.vtu", help="write the mesh and fields (VTU)")
    t.add_argument("--json", action="store_true")
    t.set_defaults(func=_tilt)
    b = sub.add_parser("band", help="band test of a continuum strip: the protocol's bias")
    b.add_argument("--nu", type=float, required=True, help="2D Poisson ratio in (-1, 1)")
    b.add_argument("--grips", default="clamped", help="clamped | sliding")
    b.add_argument("--aspect", type=float, default=4.0, help="length / width (default 4)")
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=_band)
    return parser


def main(argv=None):
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return EXIT_BAD_INPUT
