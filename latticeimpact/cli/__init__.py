"""Command line: ``python -m latticeimpact impact ...``.

Bad input exits with code 2 and one line naming the parameter and its allowed range; a run
that diverges exits with code 3 and one line naming the step and the likely cause; a Dask
cluster that cannot be reached or fails exits with code 4 and one line.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys

from .integrators import DEFAULT_INTEGRATOR, SCHEMES
from .lattice import SURFACES
from .scene import (DEFAULT_REGIME, DISK_MODELS, EDGE_MARGIN_MIN, PRESET_SIZES, REGIMES,
                    WALL_TO_DISK_STIFFNESS, preset, speed_for)
from .simulate import STEP_BUDGET, DivergenceError, Numerics, run_impact
from .sweep import ClusterError

EXIT_BAD_INPUT = 2
EXIT_DIVERGED = 3
EXIT_CLUSTER = 4
DT_HELP = ("time step, R/c (default: "
           + ", ".join(f"{n} {s.dt_fraction:g}" for n, s in SCHEMES.items())
           + " of the integrator's stability limit)")


WARNINGS = {
    "edge_limited": f"the contact came within {EDGE_MARGIN_MIN:g} R of the wall's fixed sides; "
                    "the wall is too narrow for this impact",
    "slid_off": "the disk slid off the end of the wall before it bounced; no COR is reported",
    "punched_through": "the disk went through the wall (its centre fell a radius below the "
                       "wall's bottom); no COR is reported",
    "time_cap": "the time cap was reached before the disk left the wall; no COR is reported",
}
"""The text of each code of ``ImpactResult.warnings``."""


class OneLineParser(argparse.ArgumentParser):
    """An argparse parser whose errors are one line, with exit code 2."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(EXIT_BAD_INPUT)


def _summary(r) -> str:
    def f(x, fmt=".4g"):
        return "n/a" if x is None else format(x, fmt)

    lines = [
        f"impact  preset={r.preset} seed={r.seed} angle={r.angle_deg:g} deg speed={r.speed:g} c "
        f"disk={r.disk_model}",
        f"        {r.integrator}, dt={r.dt:g} R/c (limit {r.dt_limit:.3g}), {r.steps} steps, "
        f"{r.wall_time_s:.1f} s",
        f"groups  v0/c_disk={r.v0_over_c_disk:.4g}  v0/c_wall={r.v0_over_c_wall:.4g}  "
        f"k_wall/k_disk={r.k_wall_over_k_disk:g}  rc/l_disk={r.rc_over_l_disk:.3g}",
        f"result  separated={r.separated}{''.join(f'  {w}' for w in r.warnings)}  "
        f"e={f(r.cor)}  mu={f(r.mu)}  "
        f"J_n={f(r.J_n)}  J_t={f(r.J_t)}",
        f"        spin after={f(r.spin_after)} c/R  u_t before={r.u_t_before:.4g} "
        f"after={f(r.u_t_after)}  contact duration={f(r.contact_duration)} R/c",
        f"at max  F_n={f(r.normal_force_max)}  x_a={f(r.x_a)}  x_c={f(r.x_c)}  "
        f"tan(alpha)={f(r.tan_alpha_lattice)}",
        f"regime  penetration={f(r.penetration_max)} R  contact x in "
        f"[{f(r.contact_x_min)}, {f(r.contact_x_max)}]  edge margin={f(r.edge_margin)} R",
        f"energy  max|E-E0|/KE0={r.energy_error:.3g}",
    ]
    lines += [f"warning: {WARNINGS[code]}" for code in r.warnings]
    return "\n".join(lines)


def lattice_options(args) -> dict:
    """``--surface`` and ``--angular-ratio`` as :func:`preset` keywords (only where they
    differ from the seed's reading, so that the tasks' keys stay as they were)."""
    options = {}
    if args.surface != "row":
        options["surface"] = args.surface
    if args.angular_ratio:
        options["angular_ratio"] = args.angular_ratio
    return options


def scene_changes(args) -> dict:
    """The scene options shared by ``impact`` and ``sweep`` as :func:`preset` keywords:
    ``--speed``, ``--v0-over-c-wall`` or ``--regime`` (none of them: the preset's
    :data:`~latticeimpact.scene.DEFAULT_REGIME`), ``--wall-ratio``, ``--disk``, ``--surface``
    and ``--angular-ratio``."""
    changes = {"wall_ratio": args.wall_ratio, **lattice_options(args)}
    if args.disk != "elastic":
        changes["disk_model"] = args.disk
    if args.speed is not None:
        changes["speed"] = args.speed
    else:
        regime = None if args.v0_over_c_wall is not None else args.regime or DEFAULT_REGIME
        changes["speed"] = speed_for(args.preset, args.v0_over_c_wall, regime,
                                     args.wall_ratio, **lattice_options(args))
    return changes


def speed_source(args) -> dict:
    """Where the impact speed of the scene options came from, for the result JSON:
    ``speed_from`` (``default``, ``--regime``, ``--v0-over-c-wall`` or ``--speed``), the
    ``regime`` used (or None) and its provenance (it says that it is a calibration)."""
    if args.speed is not None or args.v0_over_c_wall is not None:
        flag = "--speed" if args.speed is not None else "--v0-over-c-wall"
        return {"speed_from": flag, "regime": None, "regime_provenance": None}
    name = args.regime or DEFAULT_REGIME
    return {"speed_from": "--regime" if args.regime else "default", "regime": name,
            "regime_provenance": REGIMES[args.preset][name].provenance}


def numerics_from_args(args, t_max=None) -> Numerics:
    """``--integrator``, ``--dt``, ``--force-dt`` and ``--max-steps`` as :class:`Numerics`."""
    return Numerics(integrator=args.integrator, dt=args.dt, t_max=t_max,
                    allow_unstable=args.force_dt, step_budget=args.max_steps)


def scene_from_args(args):
    """The scene of the ``impact``-like commands: the preset at ``--seed`` with the scene
    options, the angle and (where the command has it) the temperature."""
    changes = {k: v for k, v in dict(angle_deg=_angle(args),
                                     temperature=getattr(args, "temperature", None)).items()
               if v is not None}
    return preset(args.preset, seed=args.seed, **scene_changes(args), **changes)


def _angle(args):
    if args.psi1 is None:
        return args.angle
    if not (math.isfinite(args.psi1) and args.psi1 >= 0):
        raise ValueError(f"psi1 = tan(gamma) must be a finite number >= 0, got {args.psi1}")
    return math.degrees(math.atan(args.psi1))


def _impact(args) -> int:
    scene = scene_from_args(args)
    if args.save:
        from .sweep import check_writable
        check_writable(args.save, "save")
    numerics = numerics_from_args(args, t_max=args.t_max)
    progress = sys.stderr.isatty()
    if progress:
        sys.stderr.write("impact: building the scene (the numba kernels compile on the first "
                         "run only)\n")
    result = run_impact(scene, numerics, progress=progress,
                        frame_dt=args.frame_dt if args.save else None)
    if args.save:
        from .io import save_run
        save_run(result, scene, args.save)
    source = speed_source(args)
    if args.json:
        sys.stdout.write(json.dumps({**result.to_dict(), **source}) + "\n")
    else:
        print(_summary(result))
        if source["regime"]:
            print(f"speed   the {source['regime']} regime"
                  f"{' (the default)' if source['speed_from'] == 'default' else ''}: "
                  f"{source['regime_provenance'].split(';')[0]}")
        if args.save:
            from pathlib import Path
            print(f"saved   {Path(args.save) / 'trajectory.pvd'}, history.csv, result.json")
    return 0


def _band(args) -> int:
    from .statics import body_band

    scene = preset(args.preset, **lattice_options(args))
    r = body_band(scene, args.body, seeds=args.seeds, grips=args.grips, aspect=args.aspect)
    if args.json:
        sys.stdout.write(json.dumps(r) + "\n")
    else:
        print(f"band    {args.preset} {r['body']} lattice, {r['seeds']} seeds, {r['n']} particles, "
              f"{r['grips']} grips, aspect {r['aspect']:g}, k_theta/(k_a l^2) = "
              f"{args.angular_ratio:g}")
        print(f"        nu2D = {r['nu_mean']:.4f} +- {r['nu_sd']:.4f} (gauge), "
              f"{r['nu_average_mean']:.4f} +- {r['nu_average_sd']:.4f} (full length)")
        print(f"        E2D  = {r['E_mean']:.5g} +- {r['E_sd']:.3g} m c^2/R^2 "
              f"= {r['E_mean'] / r['ka']:.4f} k_a")
        print(f"        (mean +- sd over the {r['seeds']} seeds)")
    return 0


def _bench(args) -> int:
    from .bench import main as bench_main

    if args.repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {args.repeats}")
    return bench_main(args)


def _sweep(args) -> int:
    from .sweep import main as sweep_main

    return sweep_main(args)


def _export(args) -> int:
    from .lammps import export
    from .sweep import check_writable

    if args.format != "lammps":
        raise ValueError(f"format must be lammps, got {args.format!r}")
    check_writable(args.out, "out")
    scene = scene_from_args(args)
    info = export(scene, numerics_from_args(args), args.out)
    if args.json:
        sys.stdout.write(json.dumps({**info, **speed_source(args)}) + "\n")
    else:
        print(f"export  {', '.join(info['files'])} in {info['directory']}: {info['atoms']} "
              f"atoms, {info['bonds']} bonds, velocity Verlet at dt = {info['dt']:.6g} R/c, "
              f"stop rule every {info['check_every']} steps")
        print(f"        run: cd {info['directory']} && lmp -in in.impact   (or python -m "
              "validation.lammps to compare)")
    return 0


def _calibrate(args) -> int:
    from .calibrate import main as calibrate_main

    return calibrate_main(args)


def _scene_options(p, angles=True):
    """``--preset``, the angle (``--angle`` or ``--psi1``), the speed (``--speed``,
    ``--v0-over-c-wall`` or ``--regime``) and ``--wall-ratio``."""
    p.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help=f"scene preset: {', '.join(PRESET_SIZES)} (default kuninaka2004)")
    if angles:
        a = p.add_mutually_exclusive_group()
        a.add_argument("--angle", type=float, metavar="DEG",
                       help="incident angle from the wall normal, degrees in [0, 90) (default 0)")
        a.add_argument("--psi1", type=float, metavar="TAN",
                       help="the same as Psi1 = tan(angle) >= 0")
    v = p.add_mutually_exclusive_group()
    v.add_argument("--speed", type=float, metavar="V",
                   help="impact speed |v0| in c, the disk lattice's sound speed (0.1 is the "
                        "paper's literal reading, sonic for the wall; default: the preset's "
                        f"{DEFAULT_REGIME} regime)")
    v.add_argument("--v0-over-c-wall", type=float, metavar="X",
                   help="impact speed over the wall's nominal sound speed")
    v.add_argument("--regime", metavar="NAME",
                   help=f"a named speed of the preset (default {DEFAULT_REGIME}: the speed "
                        "calibrated on the paper's e(0) = 0.95, a calibration of the speed "
                        "alone; every preset has one)")
    p.add_argument("--wall-ratio", type=float, default=WALL_TO_DISK_STIFFNESS, metavar="R",
                   help=f"k_wall / k_disk (default {WALL_TO_DISK_STIFFNESS:g}, the seed's)")
    p.add_argument("--disk", choices=DISK_MODELS, default="elastic",
                   help="elastic (default): springs; rigid: the same particles as one body, "
                        "with the same contact law (valid where the disk stores no energy; "
                        "see the report)")
    _lattice_options(p)


def _run_options(p, force=True):
    """``--force-dt`` and ``--max-steps``: the checks made before a run starts."""
    if force:
        p.add_argument("--force-dt", action="store_true",
                       help="run even if dt exceeds the estimated stability limit")
    p.add_argument("--max-steps", type=int, default=STEP_BUDGET, metavar="N",
                   help="the step budget: a run whose step cap (the time to contact plus the "
                        "contact time, or --t-max, over dt) exceeds N is refused before it "
                        f"starts (default {STEP_BUDGET:.0e})")


def _lattice_options(p):
    p.add_argument("--surface", choices=SURFACES, default="row",
                   help="row (default): a regular row of particles on each contact surface; "
                        "random: the random lattice up to the edge, its outer layer the surface")
    p.add_argument("--angular-ratio", type=float, default=0.0, metavar="X",
                   help="bond-bending springs k_theta (theta - theta0)^2/2 on every Delaunay "
                        "angle, k_theta = X k_a l^2 (default 0: central springs only, the "
                        "seed's; about 0.1 gives nu2D = 0.075)")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(prog="python -m latticeimpact",
                     description="Random-lattice simulation of an inelastic oblique impact.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=OneLineParser)
    p = sub.add_parser("impact", help="simulate one impact and measure it")
    _scene_options(p)
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="lattice seed (>= 0; default 0)")
    p.add_argument("--temperature", type=float, metavar="T",
                   help="initial internal temperature, m c^2 per particle (>= 0; default 0)")
    p.add_argument("--dt", type=float, metavar="DT", help=DT_HELP)
    p.add_argument("--integrator", default=DEFAULT_INTEGRATOR, metavar="NAME",
                   help=f"{' | '.join(SCHEMES)} (default {DEFAULT_INTEGRATOR})")
    p.add_argument("--t-max", type=float, metavar="T",
                   help="time cap, R/c (default: the free flight + 400 R/c)")
    _run_options(p)
    p.add_argument("--json", action="store_true", help="print exactly one JSON object")
    p.add_argument("--save", metavar="PATH",
                   help="write a ParaView series, the histories and the JSON into PATH")
    p.add_argument("--frame-dt", type=float, default=1.0, metavar="T",
                   help="interval of saved frames, R/c (default 1)")
    p.set_defaults(func=_impact)
    b = sub.add_parser("band", help="band test of a preset's disk or wall lattice")
    b.add_argument("--body", required=True, help="disk | wall")
    b.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help="scene preset (default kuninaka2004)")
    b.add_argument("--seeds", type=int, default=10, metavar="N",
                   help="lattice seeds (>= 2; default 10)")
    b.add_argument("--grips", default="clamped", help="clamped | sliding (default clamped)")
    b.add_argument("--aspect", type=float, default=4.0, help="length / width (default 4)")
    _lattice_options(b)
    b.add_argument("--json", action="store_true")
    b.set_defaults(func=_band)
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
    c.set_defaults(func=_bench)
    w = sub.add_parser("sweep", help="many impacts over angles and samples, resumable")
    _scene_options(w, angles=False)
    a = w.add_mutually_exclusive_group(required=True)
    a.add_argument("--angles", metavar="LIST|START:STOP:N", help="degrees: 0,30,45 or 0:80:9")
    a.add_argument("--psi1", metavar="LIST|START:STOP:N",
                   help="Psi1 = tan(angle) values: 0,1,2,5 or 0:10:11")
    w.add_argument("--samples", type=int, default=10, metavar="N",
                   help="lattice samples per angle (default 10)")
    w.add_argument("--out", required=True, metavar="DIR", help="result directory (resumable)")
    w.add_argument("--workers", type=int, metavar="N", help="local processes (default: all cores)")
    w.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask distributed scheduler, tcp://host:port (needs the dist extra)")
    w.add_argument("--seed", type=int, default=0, metavar="S",
                   help="sweep seed, from which each impact's lattice seed is derived (default 0)")
    w.add_argument("--dt", type=float, metavar="DT", help=DT_HELP)
    w.add_argument("--integrator", default=DEFAULT_INTEGRATOR, metavar="NAME",
                   help=f"{' | '.join(SCHEMES)} (default {DEFAULT_INTEGRATOR})")
    _run_options(w)
    w.add_argument("--merge", action="store_true",
                   help="add to a store made with other parameters (preset, speed, scene "
                        "options, numerics or seed); without it such a store is refused")
    w.set_defaults(func=_sweep)
    x = sub.add_parser("export", help="write a scene as a LAMMPS data file and input script "
                                      "that run the impact as here")
    _scene_options(x)
    x.add_argument("--format", default="lammps", help="lammps (the only one)")
    x.add_argument("--out", required=True, metavar="DIR", help="directory to write into")
    x.add_argument("--seed", type=int, default=0, metavar="N", help="lattice seed (default 0)")
    x.add_argument("--temperature", type=float, metavar="T", help="initial temperature")
    x.add_argument("--dt", type=float, metavar="DT", help="time step (default: Verlet's)")
    x.add_argument("--integrator", default="verlet", metavar="NAME",
                   help="verlet (LAMMPS's fix nve; the only one it runs)")
    _run_options(x)
    x.add_argument("--json", action="store_true", help="print exactly one JSON object")
    x.set_defaults(func=_export)
    k = sub.add_parser("calibrate", help="find the speed at which the mean normal-impact COR "
                                         "equals a target (the paper's 0.95)")
    k.add_argument("--preset", default="kuninaka2004", metavar="NAME")
    k.add_argument("--target-cor", type=float, default=0.95, metavar="E",
                   help="mean e(0) to reach, in (0, 1) (default 0.95, the paper's)")
    k.add_argument("--samples", type=int, default=30, metavar="N",
                   help="lattices per speed (default 30)")
    k.add_argument("--seed", type=int, default=2004, metavar="S",
                   help="sweep seed of the lattices (default 2004, the report's)")
    k.add_argument("--start", type=float, default=0.1, metavar="X",
                   help="first v0/c_wall tried (default 0.1)")
    k.add_argument("--out", default="calibration", metavar="DIR",
                   help="result store, resumable (default ./calibration)")
    k.add_argument("--workers", type=int, metavar="N", help="local processes (default: all cores)")
    k.add_argument("--disk", choices=DISK_MODELS, default="elastic",
                   help="the disk model to calibrate (default elastic)")
    _lattice_options(k)
    k.add_argument("--json", action="store_true", help="print exactly one JSON object")
    k.set_defaults(func=_calibrate)
    return parser


def dispatch(parser, argv=None) -> int:
    """Parse ``argv`` and run the chosen subcommand; bad input (ValueError) and divergence
    become one line on stderr and exit codes 2 and 3, a failed cluster exit code 4.
    (``fem_reference`` has its own, smaller one: it imports nothing of this package.)"""
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return EXIT_BAD_INPUT
    except DivergenceError as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return EXIT_DIVERGED
    except ClusterError as exc:
        sys.stderr.write(f"{parser.prog} {args.command}: error: {exc}\n")
        return EXIT_CLUSTER


def main(argv=None) -> int:
    return dispatch(build_parser(), argv)
