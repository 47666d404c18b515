"""``latticeimpact impact``: simulate one impact and measure it."""

from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from latticeimpact.interop.io import check_writable, save_run
from latticeimpact.model.scene import EDGE_MARGIN_MIN, check_positive
from latticeimpact.runs.simulate import run_impact

from .interrupt import keeping
from .options import (add_numerics_options, add_run_options, add_scene_options,
                      numerics_from_args, scene_from_args, speed_source)

WARNINGS = {
    "edge_limited": f"the contact came within {EDGE_MARGIN_MIN:g} R of the wall's fixed sides; "
                    "the wall is too narrow for this impact",
    "slid_off": "the disk slid off the end of the wall before it bounced; no COR is reported",
    "punched_through": "the disk went through the wall (its centre fell a radius below the "
                       "wall's bottom); no COR is reported",
    "time_cap": "the time cap was reached before the disk left the wall; no COR is reported",
}
"""The text of each code of ``ImpactResult.warnings``."""


def add_parser(sub):
    p = sub.add_parser("impact", help="simulate one impact and measure it")
    add_scene_options(p)
    p.add_argument("--seed", type=int, default=0, metavar="N",
                   help="lattice seed (>= 0; default 0)")
    p.add_argument("--temperature", type=float, metavar="T",
                   help="initial internal temperature, m c^2 per particle (>= 0; default 0)")
    add_numerics_options(p)
    p.add_argument("--t-max", type=float, metavar="T",
                   help="time cap, R/c (default: the free flight + 400 R/c)")
    p.add_argument("--record-dt", type=float, metavar="T",
                   help="interval of the recorded histories (history.csv), R/c (default 0.5; "
                        "0.05 for pefrl; a rigid disk keeps one record per about 4 R/c "
                        "unless this is given)")
    add_run_options(p)
    p.add_argument("--json", action="store_true", help="print exactly one JSON object")
    p.add_argument("--save", metavar="PATH",
                   help="write a ParaView series, the histories and the JSON into PATH")
    p.add_argument("--frame-dt", type=float, default=1.0, metavar="T",
                   help="interval of saved frames, R/c (default 1)")
    p.set_defaults(func=run)


def run(args) -> int:
    scene = scene_from_args(args)
    if args.save:
        check_positive("frame_dt", args.frame_dt)      # before the directory is made
        check_writable(args.save, "save")
    numerics = dataclasses.replace(numerics_from_args(args, t_max=args.t_max),
                                   record_dt=args.record_dt)
    progress = sys.stderr.isatty()
    if progress:
        sys.stderr.write("impact: building the scene (the numba kernels compile on the first "
                         "run only)\n")
    source = speed_source(args)
    result = run_impact(scene, numerics, progress=progress,
                        frame_dt=args.frame_dt if args.save else None)
    if args.save:
        with keeping(lambda: f"the impact ran, but {args.save} holds only part of its files; "
                             "rerun the command to write them"):
            save_run(result, scene, args.save)
    if args.json:
        sys.stdout.write(json.dumps({**result.to_dict(), **source, "refine": args.refine})
                         + "\n")
        return 0
    print(summary(result))
    print(speed_line(source))
    if args.save:
        print(f"saved   {Path(args.save) / 'trajectory.pvd'}, history.csv, result.json")
    return 0


def speed_line(source) -> str:
    """The summary's line on the speed: which option gave it, and whose calibration it is."""
    if not source["regime"]:
        return f"speed   given by {source['speed_from']}"
    default = " (the default)" if source["speed_from"] == "default" else ""
    whose = ("this scene's own calibration" if source["regime_of_this_scene"] and
             source["speed_from"] == "--calibration" else source["regime_provenance"]
             .split(":")[0])
    line = f"speed   the {source['regime']} regime{default}: {whose}"
    if source["regime_note"]:
        line += f"\nnote    {source['regime_note']}"
    return line


def summary(r) -> str:
    """The readable form of an :class:`~latticeimpact.runs.simulate.ImpactResult`."""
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
    if r.v0_over_c_wall > 1.0:
        lines.append(f"note: v0 is {r.v0_over_c_wall:.3g} times the wall lattice's nominal sound "
                     "speed: a supersonic impact, far outside the paper's regime")
    return "\n".join(lines)
