"""``python -m validation.twin``: the FEM twin of a lattice scene, at its speed and angles.

It measures the scene's wall lattice (the band test: E2D and nu2D), its areal density, its
disk's mass and moment of inertia and the disk lattice's own E2D and nu2D (the same band
test, for ``--disk elastic``) (:mod:`validation.cases.continuum`), and runs the same
impact in plane-stress elastodynamics (:mod:`fem_reference.dynamics`) at each Psi1.  With
``--json`` it prints one object: the material, a list ``impacts``, one per friction
coefficient and angle, each with ``psi1``, ``friction``, ``cor``, ``mu``, ``contact_duration``,
the ``h`` and ``dt`` used, and the rest of the FEM's observables; and a list ``rows``, one
per friction coefficient and angle ``Psi1 > 0``: the gain over the twin's own normal control
at ``v0 cos(gamma)``, the surface's tilt and the paper's Eq. (1) on the impact, each with its
``delta`` (the change on a mesh twice as coarse, at most R/10)
(:mod:`validation.cases.twin_friction`); none with ``--dt`` (``rows_note`` says why).
Bad input exits with code 2 and one line.
"""

from __future__ import annotations

from latticeimpact.cli import interrupt

interrupt.install(__name__)     # Ctrl-C from here on, the imports below too: one line, 130

import json
import math
import os
import sys

from fem_reference.dynamics import FemNumerics

from latticeimpact.cli.options import OneLineParser, add_lattice_options, scene_keywords
from latticeimpact.model.scene import PRESET_SIZES, speed_for
from latticeimpact.runs.statics import MAX_BAND_SEEDS
from latticeimpact.runs.sweep import parse_psi1, parse_values, psi1_of

from .cases.twin import (BAND_SEEDS, MAX_TWIN_ANGLES, plan_twin, twin_impacts,
                         twin_material)
from .cases.twin_friction import friction_rows

MAX_WORKERS = 256
MAX_FRICTIONS = 20
"""The most friction coefficients one command runs."""
FEM_H = FemNumerics().h
ROW_FIELDS = ("friction", "psi1", "cor", "control", "gain", "mu", "spin", "tan_alpha_surface",
              "eq1_paper", "eq1_johnson", "eq1_surface")

FIELDS = ("psi1", "cor", "mu", "contact_duration", "h", "dt")


def _parser():
    p = OneLineParser(prog="python -m validation.twin",
                      description="The continuum twin of a lattice scene, in FEM "
                                  "elastodynamics.")
    p.add_argument("--preset", default="kuninaka2004", metavar="NAME",
                   help=f"scene preset: {', '.join(PRESET_SIZES)} (default kuninaka2004)")
    p.add_argument("--v0-over-c-wall", type=float, required=True, metavar="X",
                   help="impact speed over the wall lattice's nominal sound speed")
    p.add_argument("--psi1", dest="psi1_list", required=True, metavar="LIST",
                   help="Psi1 = tan(angle) values: 0,5 or START:STOP:N")
    p.add_argument("--friction", default="0", metavar="LIST",
                   help=f"Coulomb friction coefficients of the contact, each >= 0, at most "
                        f"{MAX_FRICTIONS}: 0.3 or 0,0.1,0.3 or START:STOP:N (default 0)")
    p.add_argument("--disk", default="rigid", metavar="MODEL",
                   help="the FEM disk: rigid (default) or elastic (the disk lattice's "
                        "band-test E2D and nu2D)")
    p.add_argument("--h", type=float, default=None, metavar="H",
                   help="finest element size at the contact, R (default: the FEM's)")
    p.add_argument("--dt", type=float, default=None, metavar="DT",
                   help="time step, R/c (default: 0.9 of the mesh's stability limit)")
    p.add_argument("--band-seeds", type=int, default=BAND_SEEDS, metavar="N",
                   help=f"wall lattices whose band test gives E2D and nu2D (default "
                        f"{BAND_SEEDS})")
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help="processes for the rows (default: all cores)")
    add_lattice_options(p)
    p.add_argument("--json", action="store_true", help="print exactly one JSON object")
    return p


def run(args) -> dict:
    """The twin's material and its impacts, as one JSON-ready object."""
    if not 2 <= args.band_seeds <= MAX_BAND_SEEDS:
        raise ValueError(f"band-seeds must be an integer in [2, {MAX_BAND_SEEDS}], got "
                         f"{args.band_seeds}")
    if args.workers is not None and not 1 <= args.workers <= MAX_WORKERS:
        raise ValueError(f"--workers must be an integer in [1, {MAX_WORKERS}], got "
                         f"{args.workers}")
    psi1s = list(dict.fromkeys(psi1_of(a) for a in parse_psi1(args.psi1_list)))
    frictions = parse_frictions(args.friction)
    if len(psi1s) * len(frictions) > MAX_TWIN_ANGLES:
        raise ValueError(f"the twin runs at most {MAX_TWIN_ANGLES} impacts (angles times "
                         f"friction coefficients), got {len(psi1s) * len(frictions)}")
    options = scene_keywords(args)
    speed = speed_for(args.preset, args.v0_over_c_wall, **options)
    numerics = {k: v for k, v in (("h", args.h), ("dt", args.dt)) if v is not None}
    plan_twin(args.preset, speed, psi1s, band_seeds=args.band_seeds, friction=max(frictions),
              disk=args.disk, refine=options.get("refine", 1), **numerics)   # before any work
    material = twin_material(args.preset, band_seeds=args.band_seeds, **options)
    impacts = [r.to_dict() for mu in frictions
               for r in twin_impacts(material, speed, psi1s, friction=mu, disk=args.disk,
                                     **numerics)]
    rows = ([] if args.dt is not None else
            friction_rows(material, speed, psi1s, {}, args.disk, numerics.get("h", FEM_H),
                          levels=frictions, workers=args.workers or os.cpu_count() or 1))
    return {"preset": args.preset, "v0_over_c_wall": args.v0_over_c_wall, "speed": speed,
            "friction": frictions, "disk": args.disk, "material": material.to_dict(),
            "impacts": impacts, "rows": rows,
            "rows_note": (ROWS_WITH_DT if args.dt is not None else None)}


ROWS_WITH_DT = ("no rows: a row runs on two meshes, each at its own default step, and --dt "
                "fixes one step for all")


def parse_frictions(text: str) -> list[float]:
    """Friction coefficients ``"0.3"``, ``"0,0.1,0.3"`` or ``"START:STOP:N"``, each finite
    and >= 0, at most :data:`MAX_FRICTIONS` of them, without repeats."""
    if ":" not in text and any(not item.strip() for item in text.split(",")):
        raise ValueError(f"friction must be a list like 0,0.1,0.3 with no empty item, got "
                         f"{text!r}")
    values = list(dict.fromkeys(mu + 0.0 for mu in parse_values(text, "friction",
                                                                "0,0.1,0.3")))
    if len(values) > MAX_FRICTIONS:
        raise ValueError(f"at most {MAX_FRICTIONS} friction coefficients, got {len(values)}")
    for mu in values:
        if not (math.isfinite(mu) and mu >= 0.0):
            raise ValueError(f"friction must be a finite number >= 0, got {mu}")
    return values


def main(argv=None) -> int:
    """Run the command with ``argv``; returns the exit code (2: refused before any work, one
    line; 130: Ctrl-C, one line)."""
    return interrupt.run(_main, argv)


def _main(argv) -> int:
    p = _parser()
    args = p.parse_args(argv)
    try:
        out = run(args)
    except ValueError as exc:
        sys.stderr.write(f"{p.prog}: error: {exc}\n")
        return 2
    if args.json:
        sys.stdout.write(json.dumps(out) + "\n")
        return 0
    m = out["material"]
    print(f"continuum  twin of {out['preset']} (refine {m['refine']}): E2D = {m['E']:.4g} "
          f"+- {m['E_sd']:.2g}, nu2D = {m['nu']:.3f} +- {m['nu_sd']:.3f} (sd over "
          f"{m['band_seeds']} band tests), rho = {m['rho']:.4g} m/R^2, disk M = "
          f"{m['disk_mass']:.4g}, I = {m['disk_inertia']:.4g}; v0/c_wall = "
          f"{out['v0_over_c_wall']:g}, friction {', '.join(map('{:g}'.format, out['friction']))}"
          f", {out['disk']} disk")
    if out["disk"] == "elastic" and out["impacts"]:
        own = out["impacts"][0]["disk_inertia"]
        print(f"  elastic disk: E2D = {m['disk_E']:.4g} +- {m['disk_E_sd']:.2g}, nu2D = "
              f"{m['disk_nu']:.3f} +- {m['disk_nu_sd']:.3f} (band tests of the disk lattice), "
              f"rho = {m['disk_rho']:.4g} m/R^2; its own I = {own:.4g} m R^2, "
              f"{own / m['disk_inertia'] - 1:+.1%} from the lattice disk's")
    for r in out["impacts"]:
        cells = "  ".join(_cell(k, r[k]) for k in ("friction",) + FIELDS)
        print(f"  {cells}" + (f"  [{', '.join(r['warnings'])}]" if r["warnings"] else ""))
    if out["rows"]:
        print(f"  the gain over the normal control at v0 cos(gamma), and Eq. (1) with e^alpha "
              f"the control's e (h = {out['rows'][0]['h']:g}; delta: the change at "
              f"h = {out['rows'][0]['h_coarse']:g})")
    for r in out["rows"]:
        cells = "  ".join(_cell(k, r[k]) for k in ROW_FIELDS)
        print(f"  {cells}  delta_gain={_num(r['delta_gain'])}"
              + (f"  [{', '.join(r['warnings'])}]" if r["warnings"] else ""))
    if out["rows_note"]:
        print(f"  {out['rows_note']}")
    return 0


def _num(v):
    return "None" if v is None else f"{v:.6g}" if isinstance(v, float) else str(v)


def _cell(k, v):
    return f"{k}={_num(v)}"


if __name__ == "__main__":
    interrupt.exit(main())
