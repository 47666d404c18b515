"""The options that several commands share, and the one mapping from options to a scene.

:func:`scene_keywords` turns whatever scene options a command has into
:func:`latticeimpact.model.scene.preset` keywords; every command builds its scene (or its
tasks) from it.  A command that lacks an option gets that option's default.
"""

from __future__ import annotations

import argparse
import math
import sys

from latticeimpact.impl_numba import DEFAULT_INTEGRATOR, SCHEMES
from latticeimpact.model.lattice import SURFACES
from latticeimpact.model.numerics import STEP_BUDGET, Numerics
from latticeimpact.model.scene import (DEFAULT_REGIME, DISK_MODELS, PRESET_SIZES, REGIMES,
                                       WALL_TO_DISK_STIFFNESS, preset, speed_for)
from latticeimpact.runs.calibrate import (PAPER_NORMAL_COR, find_calibration,
                                          load_calibration, scene_options)

EXIT_BAD_INPUT = 2
DT_HELP = ("time step, R/c (default: "
           + ", ".join(f"{n} {s.dt_fraction:g}" for n, s in SCHEMES.items())
           + " of the integrator's stability limit; with --disk rigid that limit is planned "
           "for 1.1 times the wall springs' frequency and checked after the run against its "
           "stiffest contact pair: a default run that passed it is run again at the contact's "
           "energy bound, a given dt beyond it is refused)")


def duration(seconds: float) -> str:
    """``seconds`` as a rounded duration: ``40 s``, ``12 min``, ``3.2 h``, ``5 days``."""
    if not math.isfinite(seconds):
        return "forever"
    for unit, size in (("days", 86400.0), ("h", 3600.0), ("min", 60.0)):
        if seconds >= 2 * size:
            return f"{seconds / size:.2g} {unit}"
    return f"{seconds:.2g} s"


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


# ---------------------------------------------------------------------------------------------
# the options


def add_scene_options(p, angles=True):
    """``--preset``, the angle (``--angle`` or ``--psi1``, unless ``angles`` is False), the
    speed (``--speed``, ``--v0-over-c-wall`` or ``--regime``), ``--wall-ratio``, ``--disk``
    and the lattice options (:func:`add_lattice_options`)."""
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
                        "calibrated on the paper's e(0) = 0.95 on the preset's own scene, a "
                        "calibration of the speed alone; every preset has one)")
    v.add_argument("--calibration", metavar="PATH",
                   help="the speed of a calibration of this very scene: the calibration.json "
                        "(or the store holding it) that 'latticeimpact calibrate' with the "
                        "same preset, --disk and lattice options wrote")
    p.add_argument("--wall-ratio", type=float, default=WALL_TO_DISK_STIFFNESS, metavar="R",
                   help=f"k_wall / k_disk (default {WALL_TO_DISK_STIFFNESS:g}, the paper's)")
    add_disk_option(p)
    add_lattice_options(p)


def add_disk_option(p, what="elastic (default): springs; rigid: the same particles as one "
                            "body, with the same contact law (valid where the disk stores no "
                            "energy; see the report)"):
    p.add_argument("--disk", choices=DISK_MODELS, default="elastic", help=what)


def add_lattice_options(p):
    """``--surface``, ``--angular-ratio`` and ``--refine``: how the lattices are built."""
    p.add_argument("--surface", choices=SURFACES, default="row",
                   help="row (default): a regular row of particles on each contact surface; "
                        "random: the random lattice up to the edge, its outer layer the surface")
    p.add_argument("--angular-ratio", type=float, default=0.0, metavar="X",
                   help="bond-bending springs k_theta (theta - theta0)^2/2 on every Delaunay "
                        "angle, k_theta = X k_a l^2 (default 0: central springs only, the "
                        "paper's; about 0.1 gives nu2D = 0.075)")
    p.add_argument("--refine", type=int, default=1, metavar="K",
                   help="refine both lattices at fixed geometry: K^2 times the particles, the "
                        "spacing and the contact law 1/K of the preset's (default 1)")


def add_numerics_options(p, integrator_help=None):
    """``--dt`` and ``--integrator``."""
    p.add_argument("--dt", type=float, metavar="DT", help=DT_HELP)
    p.add_argument("--integrator", default=DEFAULT_INTEGRATOR, metavar="NAME",
                   help=integrator_help or f"{' | '.join(SCHEMES)} (default {DEFAULT_INTEGRATOR})")


def add_run_options(p):
    """``--force-dt`` and ``--max-steps``: the checks made before a run starts."""
    p.add_argument("--force-dt", action="store_true",
                   help="run even if dt exceeds the estimated stability limit")
    p.add_argument("--max-steps", type=int, default=STEP_BUDGET, metavar="N",
                   help="the step budget: a run whose step cap (the time to contact plus the "
                        "contact time, or --t-max, over dt) exceeds N is refused before it "
                        f"starts (default {STEP_BUDGET:.0e})")


# ---------------------------------------------------------------------------------------------
# options -> scene


def scene_keywords(args) -> dict:
    """The :func:`~latticeimpact.model.scene.preset` keywords of the scene options in
    ``args``: ``--wall-ratio``, ``--surface``, ``--angular-ratio``, ``--refine`` and ``--disk``
    where they differ from the paper's reading (so that a sweep's task keys stay as they
    were), the speed where the command takes one (``--speed``, ``--v0-over-c-wall`` or ``--regime``;
    none of them: the preset's :data:`~latticeimpact.model.scene.DEFAULT_REGIME`), the angle
    (``--angle`` or ``--psi1``) and ``--temperature`` where given."""
    kw = {}
    if getattr(args, "wall_ratio", WALL_TO_DISK_STIFFNESS) != WALL_TO_DISK_STIFFNESS:
        kw["wall_ratio"] = args.wall_ratio
    if getattr(args, "surface", "row") != "row":
        kw["surface"] = args.surface
    if getattr(args, "angular_ratio", 0.0):
        kw["angular_ratio"] = args.angular_ratio
    if getattr(args, "refine", 1) != 1:
        kw["refine"] = args.refine
    if getattr(args, "disk", "elastic") != "elastic":
        kw["disk_model"] = args.disk
    if hasattr(args, "speed"):
        kw["speed"] = _speed(args, {k: v for k, v in kw.items() if k != "disk_model"})
    angle = _angle(args)
    if angle is not None:
        kw["angle_deg"] = angle
    if getattr(args, "temperature", None) is not None:
        kw["temperature"] = args.temperature
    return kw


def scene_from_args(args):
    """The scene of the one-impact commands: the preset at ``--seed`` with
    :func:`scene_keywords`."""
    return preset(args.preset, seed=args.seed, **scene_keywords(args))


def _speed(args, lattice):
    if args.speed is not None:
        return args.speed
    if getattr(args, "calibration", None) is not None:
        return speed_for(args.preset, _own_calibration(args).v0_over_c_wall,
                         **_scene_choices(args))
    if args.regime is not None and not args.regime.strip():
        raise ValueError("--regime needs a name, got an empty one")
    regime = None if args.v0_over_c_wall is not None else args.regime or DEFAULT_REGIME
    wall_ratio = lattice.pop("wall_ratio", WALL_TO_DISK_STIFFNESS)
    return speed_for(args.preset, args.v0_over_c_wall, regime, wall_ratio, **lattice)


def _scene_choices(args) -> dict:
    """The scene's preset choices other than the disk (``wall_ratio``, ``surface``,
    ``angular_ratio``, ``refine``) where they differ from the preset's own."""
    kw = scene_keywords(argparse.Namespace(**{k: v for k, v in vars(args).items()
                                              if k not in ("speed", "psi1", "angle",
                                                           "temperature")}))
    kw.pop("disk_model", None)
    return kw


def _own_calibration(args):
    """The calibration of ``--calibration``, checked to be of this scene."""
    cal = load_calibration(args.calibration)
    options = _scene_choices(args)
    if not cal.is_of(args.preset, args.disk, options):
        here = ", ".join([f"{args.disk} disk", *scene_options(options)])
        raise ValueError(f"calibration {args.calibration!r} is of {cal.describe()}, not of "
                         f"this scene, {args.preset} ({here})")
    return cal


def _angle(args):
    psi1 = getattr(args, "psi1", None)
    if psi1 is None:
        return getattr(args, "angle", None)
    if not (math.isfinite(psi1) and psi1 >= 0):
        raise ValueError(f"psi1 = tan(gamma) must be a finite number >= 0, got {psi1}")
    return math.degrees(math.atan(psi1))


def speed_source(args) -> dict:
    """Where the impact speed of the scene options came from, for the result JSON:
    ``speed_from`` (``default``, ``--regime``, ``--calibration``, ``--v0-over-c-wall`` or
    ``--speed``), the ``regime`` used (or None), its provenance (whose calibration it is: of
    which preset's scene, or of this scene's own), ``regime_of_this_scene`` (whether that
    calibration was made on this very scene) and ``regime_note`` (None, or what to do for
    this scene's own calibration)."""
    none = {"regime": None, "regime_provenance": None, "regime_of_this_scene": None,
            "regime_note": None}
    if args.speed is not None or args.v0_over_c_wall is not None:
        return {"speed_from": "--speed" if args.speed is not None else "--v0-over-c-wall",
                **none}
    if getattr(args, "calibration", None) is not None:
        cal = _own_calibration(args)
        return {"speed_from": "--calibration", "regime": "calibrated",
                "regime_provenance": f"this scene's own calibration, {cal.describe()}, in "
                                     f"{args.calibration}: v0/c_wall = "
                                     f"{cal.v0_over_c_wall:.4g} (95 % interval "
                                     f"{cal.ci[0]:.4g}-{cal.ci[1]:.4g}) at which the mean e(0) "
                                     f"over {cal.samples} lattices is {cal.target_cor:g}",
                "regime_of_this_scene": True, "regime_note": None}
    name = args.regime or DEFAULT_REGIME
    choices = _scene_choices(args)
    variant = [*(["disk=rigid"] if args.disk != "elastic" else []),
               *scene_options(choices)]
    provenance = (f"preset {args.preset}'s {name} regime, made on the preset's own scene "
                  f"(elastic disk, the paper's choices): {REGIMES[args.preset][name].provenance}")
    note = None
    if variant:
        note = (f"this scene ({', '.join(variant)}) is not the one {args.preset}'s {name} "
                "speed was calibrated on; "
                + _calibration_hint(args, choices, REGIMES[args.preset][name].start))
        provenance += f"; applied here to a variant of that scene ({', '.join(variant)})"
    return {"speed_from": "--regime" if args.regime else "default", "regime": name,
            "regime_provenance": provenance, "regime_of_this_scene": not variant,
            "regime_note": note}


def _calibration_hint(args, choices, start=None) -> str:
    """A stored calibration of this scene to use, or the command that makes one (from
    ``start``, for a regime that is not the root found from calibrate's default start: a
    stored calibration cannot say which root it found, so none is offered then)."""
    path, cal = (find_calibration(args.preset, args.disk, choices, PAPER_NORMAL_COR)
                 if start is None else (None, None))
    if cal is not None:
        return (f"its own calibration is in {path} (v0/c_wall = {cal.v0_over_c_wall:.4g}): "
                f"pass --calibration {path}")
    flags = "".join(f" --{k.replace('_', '-')} {v:g}" if isinstance(v, float) else
                    f" --{k.replace('_', '-')} {v}" for k, v in sorted(choices.items()))
    disk = f" --disk {args.disk}" if args.disk != "elastic" else ""
    begin = f" --start {start:g}" if start is not None else ""
    return (f"calibrate it with: latticeimpact calibrate --preset {args.preset}{disk}{flags}"
            f"{begin} --out DIR, then pass --calibration DIR")


def numerics_from_args(args, t_max=None) -> Numerics:
    """``--integrator``, ``--dt``, ``--force-dt`` and ``--max-steps`` as :class:`Numerics`."""
    return Numerics(integrator=args.integrator, dt=args.dt, t_max=t_max,
                    allow_unstable=args.force_dt, step_budget=args.max_steps)
