"""``python -m fem_reference tilt|band|impact``: the continuum reference from the command line.

Bad input, or a run too large to be worth starting, exits with code 2 and one line naming the
parameter (and its bound); Ctrl-C at any moment exits with code 130 and one line.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys

from .band import band_fem
from .contact import BLOCKS, solve_tilt
from .dynamics import DISK_MODELS, SIDES, FemNumerics, impact
from .elasticity import save_vtu

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130


class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line, with exit code 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(EXIT_BAD_INPUT)

    def parse_args(self, args=None, namespace=None):
        """As argparse's, but an unknown option is named with the subcommand that refused
        it (``prog impact: error: ...``), not the top-level program."""
        namespace, extras = self.parse_known_args(args, namespace)
        if extras:
            command = getattr(namespace, "command", None)
            prog = f"{self.prog} {command}" if command else self.prog
            sys.stderr.write(f"{prog}: error: unrecognized arguments: {' '.join(extras)}\n")
            sys.exit(EXIT_BAD_INPUT)
        return namespace


def check_vtu_path(path):
    """``ValueError`` (one line) unless ``path`` names a ``.vtu`` file that can be written:
    checked before the solve, so that a bad path costs no work and loses no result."""
    if not path.endswith(".vtu"):
        raise ValueError(f"--save must name a .vtu file, got {path!r}")
    if os.path.isdir(path):
        raise ValueError(f"--save {path!r} is a directory; give a file name ending in .vtu")
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise ValueError(f"--save {path!r}: {folder!r} is a file, not a directory")
    if not os.path.isdir(folder):
        raise ValueError(f"--save {path!r}: the directory {folder!r} does not exist")
    existed = os.path.exists(path)
    try:                                    # a probe: permissions alone miss /proc and others
        with open(path, "a"):
            pass
        if not existed:
            os.remove(path)
    except OSError as exc:
        raise ValueError(f"--save {path!r} cannot be written: {exc.strerror}") from None


def _tilt(args):
    if args.save is not None:
        check_vtu_path(args.save)
    r = solve_tilt(args.nu, args.mu, load=args.load, indent=args.indent, block=args.block,
                   resolution=args.resolution, keep_field=bool(args.save))
    if args.save:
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
              f"  Johnson={r.tan_alpha_johnson:.5g}  paper's formula={r.tan_alpha_paper:.5g}")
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


def _impact(args):
    if args.angle is not None:
        if not (math.isfinite(args.angle) and -90.0 < args.angle < 90.0):
            raise ValueError(f"angle must be in (-90, 90) degrees, got {args.angle}")
        psi1 = math.tan(math.radians(args.angle))
    else:
        psi1 = args.psi1
    r = impact(args.E, args.nu, args.rho, args.disk_mass, args.disk_inertia, args.speed, psi1,
               friction=args.friction, disk=args.disk, disk_E=args.disk_E, disk_nu=args.disk_nu,
               radius=args.radius, x0=args.x0, width=args.width, height=args.height,
               sides=args.sides, h=args.h, dt=args.dt, t_max=args.t_max)
    d = r.to_dict()
    if args.json:
        print(json.dumps(d, default=float))
        return 0
    print(f"impact  {r.disk_model} disk M={r.disk_mass:g} I={r.disk_inertia:g} R={r.radius:g} on a "
          f"{r.width:g} x {r.height:g} wall (E={r.E:g} nu={r.nu:g} rho={r.rho:g}, sides {r.sides})")
    if r.disk_model == "elastic":
        given = ("" if r.disk_inertia_given is None else
                 f", {r.disk_inertia / r.disk_inertia_given - 1:+.2%} from the given "
                 f"I={r.disk_inertia_given:g}")
        print(f"disk    E={r.disk_E:g} nu={r.disk_nu:g} rho={r.disk_rho:.5g} (M over the mesh's "
              f"area), {r.disk_dofs} dofs; its own I={r.disk_inertia:.5g} "
              f"= {r.disk_inertia / (r.disk_mass * r.radius**2):.4f} M R^2{given}")
    print(f"        v={r.speed:g} Psi1={r.psi1:g} ({r.angle_deg:.4g} deg) x0={r.x0:g} "
          f"friction={r.friction:g}")
    print(f"mesh    h={r.h:g} R, {r.dofs} dofs; dt={r.dt:.4g} (limit {r.dt_limit:.4g}), "
          f"{r.steps} steps, {r.wall_time_s:.2f} s")
    if r.separated:
        print(f"result  e={r.cor:.6f}  mu={r.mu:.4g}  J_n={r.J_n:.5g}  J_t={r.J_t:.4g}  "
              f"spin={r.spin_after:.4g}  contact {r.contact_duration:.5g}")
    else:
        print(f"result  no COR: the time cap came first ({r.steps} steps)")
    if r.x_a is not None:
        print(f"peak    F_n={r.normal_force_max:.5g} at t={r.time_of_max_force:.5g}: "
              f"x_a={r.x_a:.4g} x_c={r.x_c:.4g} ({r.contact_nodes_at_max} nodes)")
    disk_share = "" if r.disk_share is None else f", disk share {r.disk_share:.4g}"
    print(f"energy  wall share {r.wall_share:.5g}{disk_share}, friction {r.dissipated:.4g}, "
          f"balance error {r.energy_error:.3g} (of the initial kinetic energy)")
    if d["warnings"]:
        print(f"warning {', '.join(d['warnings'])}")
    return 0


def build_parser():
    parser = OneLineParser(prog="python -m fem_reference",
                     description="Continuum (plane-stress FEM) reference for latticeimpact.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    t = sub.add_parser("tilt", help="sliding contact of a rigid circle: contact ends and tilt")
    t.add_argument("--nu", type=float, required=True, help="2D Poisson ratio in (-1, 1)")
    t.add_argument("--mu", type=float, required=True, help="friction coefficient in [0, 2]")
    g = t.add_mutually_exclusive_group(required=True)
    g.add_argument("--load", type=float, help="normal load per unit thickness, in E R")
    g.add_argument("--indent", type=float, help="indentation depth, in R")
    t.add_argument("--block", default="paper", help=f"{' | '.join(BLOCKS)} (default paper)")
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
    i = sub.add_parser("impact", help="the impact in elastodynamics: a disk on the wall")
    i.add_argument("--E", type=float, required=True, help="the wall's 2D Young's modulus")
    i.add_argument("--nu", type=float, required=True, help="the wall's 2D Poisson ratio")
    i.add_argument("--rho", type=float, required=True, help="the wall's areal density")
    i.add_argument("--disk-mass", type=float, required=True, help="the disk's mass M")
    i.add_argument("--disk-inertia", type=float,
                   help="its moment of inertia I: required for the rigid disk (the default); "
                        "with an elastic disk, only reported beside the disk's own")
    i.add_argument("--speed", type=float, required=True, help="impact speed v > 0")
    a = i.add_mutually_exclusive_group()
    a.add_argument("--psi1", type=float, default=0.0, help="tan(gamma) (default 0)")
    a.add_argument("--angle", type=float, help="gamma in degrees, from the wall's normal")
    i.add_argument("--friction", type=float, default=0.0,
                   help="Coulomb mu >= 0 (default 0)")
    i.add_argument("--disk", default="rigid", help=f"{' | '.join(DISK_MODELS)} (default rigid)")
    i.add_argument("--disk-E", type=float,
                   help="the elastic disk's 2D Young's modulus (required with --disk elastic)")
    i.add_argument("--disk-nu", type=float,
                   help="the elastic disk's 2D Poisson ratio in (-1, 1) (required with --disk "
                        "elastic)")
    i.add_argument("--radius", type=float, default=1.0, help="disk radius R (default 1)")
    i.add_argument("--x0", type=float, default=0.0, help="impact point (default 0)")
    i.add_argument("--width", type=float, default=8.0, help="wall width (default 8)")
    i.add_argument("--height", type=float, default=2.0, help="wall height (default 2)")
    i.add_argument("--sides", default="fixed", help=f"{' | '.join(SIDES)} (default fixed)")
    i.add_argument("--h", type=float, default=FemNumerics.h,
                   help=f"finest element size, at the contact (default {FemNumerics.h:g})")
    i.add_argument("--dt", type=float, help="time step (default 0.9 of 2/omega_max)")
    i.add_argument("--t-max", type=float, help="time cap (default 20 pi sqrt(M/E) or more)")
    i.add_argument("--json", action="store_true", help="print exactly one JSON object")
    i.set_defaults(func=_impact)
    return parser


def _kept(path):
    """What an interrupted command leaves: a ``--save`` file begun, or nothing."""
    if path and os.path.exists(path):
        return f"{path} may be incomplete"
    return "nothing was written"


def main(argv=None):
    """Run ``python -m fem_reference`` with ``argv``; returns the exit code (2: bad input,
    one line; 130: Ctrl-C, one line)."""
    parser = build_parser()
    args = None
    try:
        args = parser.parse_args(argv)
        return args.func(args)
    except ValueError as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)   # a second Ctrl-C waits
        kept = _kept(getattr(args, "save", None))
        sys.stderr.write(f"interrupted: {kept}\n")
        signal.signal(signal.SIGINT, previous)
        return EXIT_INTERRUPTED
