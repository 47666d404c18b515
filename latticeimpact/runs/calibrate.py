"""Calibrate the impact speed on the normal-impact COR.

The seed fixes its units loosely: its ``v0 = 0.1 c`` is sonic for the wall under this project's
units (docs/conventions.md), where the lattice gives e(0) ~ 0.2, not the paper's 0.95.  The
one number the paper gives for its regime is the normal-impact COR, ``e^alpha = 0.95``.  So the
one ambiguous unit, the impact speed over the wall's sound speed, is *calibrated* on that one
number, and every other claim of the paper is then a prediction.  This is a calibration, not a
fit: one parameter, one target; nothing else (lattice, contact law, stiffness ratios) changes.

Method.  The mean e(0) over ``samples`` lattices (the same lattices at every speed, so that
differences between speeds are paired) is measured at ``v0/c_wall = start`` and then at
speeds a factor ``factor`` apart until the target is bracketed (in the direction in which
e(0) approaches it; if a step takes e(0) farther away, beyond its se, the search turns back
once and goes the other way from ``start``).  The bracket is then narrowed
by regula falsi in ``log v0`` (Illinois variant) until the bracketing means differ from the
target by less than their standard error, or the bracket is within ``rtol``.  The calibrated
speed interpolates the final bracket linearly in ``log v0``; its confidence interval is
``log v* +- z se / |de/dlog v|``, from the interpolated standard error and the bracket's slope.
Every impact goes through the sweep's store, so an interrupted calibration resumes.
"""

from __future__ import annotations

import json
import logging
import math
from dataclasses import asdict, dataclass
from pathlib import Path

from latticeimpact.model.scene import preset

from .sweep import MAX_SWEEP, Store, Task, aggregate, run_tasks, sample_seed

log = logging.getLogger(__name__)

PAPER_NORMAL_COR = 0.95
"""The paper's normal-impact COR e(0), the one number the speed is calibrated on."""
SPEED_RANGE = (1e-3, 3.0)
"""The v0/c_wall range searched for a bracket."""
Z_95 = 1.959963984540054
MAX_POINTS = 12
"""The most speeds a calibration tries (its bracket and its regula falsi together)."""


class Unreachable(ValueError):
    """No speed in the range searched brings the mean e(0) to the target; ``points`` holds
    every speed tried (so a caller can fall back on the closest one)."""

    def __init__(self, message, points):
        super().__init__(message)
        self.points = tuple(points)


class NoCOR(ValueError):
    """Too few impacts at a speed gave a COR (they punched through or slid off)."""


@dataclass(frozen=True)
class Point:
    """The mean normal-impact COR at one speed."""

    v0_over_c_wall: float
    speed: float
    cor: float | None
    se: float | None
    n: int
    total: int


@dataclass(frozen=True)
class Calibration:
    """The calibrated speed, its 95 % interval, and every point evaluated (in order)."""

    preset: str
    target_cor: float
    samples: int
    seed: int
    v0_over_c_wall: float
    v0_over_c_disk: float
    ci: tuple
    slope_per_log_speed: float
    points: tuple
    disk: str = "elastic"
    options: tuple = ()            # the preset's other choices, sorted (name, value) pairs

    def to_dict(self) -> dict:
        d = asdict(self)
        d["ci"] = list(self.ci)
        d["options"] = dict(self.options)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "Calibration":
        """The inverse of :meth:`to_dict` (a ``calibration.json``)."""
        fields = dict(d)
        fields["ci"] = tuple(fields["ci"])
        fields["points"] = tuple(Point(**p) for p in fields.get("points", ()))
        fields["options"] = tuple(sorted(dict(fields.get("options") or {}).items()))
        return cls(**fields)

    def is_of(self, preset_name: str, disk: str, options) -> bool:
        """Whether this calibration is of that scene: the preset, the disk model and the
        preset's other choices (``options``, name -> value) all the same."""
        return (self.preset == preset_name and self.disk == disk
                and dict(self.options) == dict(options))

    def describe(self) -> str:
        """``kuninaka2004 (elastic disk, wall_ratio=0.02)``: whose calibration it is."""
        return f"{self.preset} ({', '.join([f'{self.disk} disk', *scene_options(self.options)])})"


CALIBRATION_FILE = "calibration.json"
"""The file :func:`calibrate`'s command writes into its store (``--out``)."""
KNOWN_CALIBRATIONS = ("calibration", "report/calibrations")
"""Where :func:`find_calibration` looks, relative to the working directory: ``calibrate``'s
default store, and the default report's calibrations of its study's variants."""


def scene_options(options) -> list[str]:
    """``["wall_ratio=0.02", ...]``: the preset choices of a scene, as the CLI names them."""
    return [f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}"
            for k, v in sorted(dict(options).items())]


def load_calibration(path) -> Calibration:
    """The calibration in ``path`` (a ``calibration.json``, or the store holding one);
    ``ValueError`` if it is missing or is not one."""
    path = Path(path)
    if path.is_dir():
        path = path / CALIBRATION_FILE
    if not path.exists():
        raise ValueError(f"calibration {str(path)!r}: no such file (give the calibration.json "
                         "of 'latticeimpact calibrate', or the --out directory holding it)")
    try:
        return Calibration.from_dict(json.loads(path.read_text()))
    except (OSError, ValueError, TypeError, KeyError) as exc:
        raise ValueError(f"calibration {str(path)!r} is not a calibration file of "
                         f"'latticeimpact calibrate': {exc}") from None


def find_calibration(preset_name: str, disk: str, options, target_cor: float,
                     places=KNOWN_CALIBRATIONS) -> tuple:
    """``(path, Calibration)`` of a stored calibration of exactly that scene on
    ``target_cor``, in ``places`` (:data:`KNOWN_CALIBRATIONS`), or ``(None, None)``."""
    for place in places:
        for path in sorted(Path(place).glob("*.json")) if Path(place).is_dir() else ():
            try:
                cal = load_calibration(path)
            except ValueError:
                continue
            if cal.is_of(preset_name, disk, options) and cal.target_cor == target_cor:
                return path, cal
    return None, None


def normal_tasks(preset_name, speed, samples, seed, disk="elastic", options=()):
    """``samples`` normal impacts at ``speed`` (c), on the lattices of sweep seed ``seed``,
    with the ``disk`` model and the preset's ``options`` (sorted (name, value) pairs)."""
    changes = tuple(sorted(tuple(options) + (() if disk == "elastic" else
                                             (("disk_model", disk),))))
    return [Task(preset=preset_name, seed=sample_seed(seed, 0.0, s), angle_deg=0.0,
                 speed=speed, sample=s, changes=changes) for s in range(samples)]


def check_calibration(preset_name: str, target_cor: float, samples: int = 30,
                      start: float = 0.1, max_points: int = MAX_POINTS, disk: str = "elastic",
                      options=(), speed_range: tuple = SPEED_RANGE):
    """The scene :func:`calibrate` would calibrate, or its ``ValueError`` for bad input,
    before any impact runs or anything is written."""
    if not (isinstance(target_cor, (int, float)) and 0.0 < target_cor < 1.0):
        raise ValueError(f"target COR must be in (0, 1) for a normal impact, got {target_cor}")
    if not (isinstance(samples, int) and samples >= 2):
        raise ValueError(f"samples must be an integer >= 2 (a standard error needs two), "
                         f"got {samples!r}")
    if samples * max_points > MAX_SWEEP:
        raise ValueError(f"samples x the {max_points} speeds it may try = "
                         f"{samples * max_points} impacts exceeds the limit of {MAX_SWEEP}; "
                         f"use at most {MAX_SWEEP // max_points} samples")
    if not (math.isfinite(start) and speed_range[0] <= start <= speed_range[1]):
        raise ValueError(f"start must be a v0/c_wall in {tuple(speed_range)}, got {start}")
    return preset(preset_name, **dict(options)).replaced(disk_model=disk)   # checks them


def calibrate(preset_name: str, target_cor: float, samples: int = 30, seed: int = 2004,
              store: Store | None = None, workers: int | None = None, progress: bool = False,
              start: float = 0.1, factor: float = 3.0, rtol: float = 0.02,
              max_points: int = MAX_POINTS, disk: str = "elastic", options=(),
              speed_range: tuple = SPEED_RANGE, scheduler=None) -> Calibration:
    """Find the v0/c_wall at which the mean e(0) over ``samples`` lattices is ``target_cor``.

    ``options`` are the preset's choices (:func:`latticeimpact.model.scene.preset` keywords, as
    (name, value) pairs or a dict): a variant of the scene is calibrated on its own impacts.
    ``speed_range`` bounds the v0/c_wall searched (default :data:`SPEED_RANGE`).  The impacts
    run on ``workers`` local processes, or on the Dask cluster ``scheduler``
    (:func:`latticeimpact.runs.sweep.run_tasks`).

    Raises ``ValueError`` for a target outside (0, 1) (a normal impact cannot return more
    energy than it had), for too few samples, or when no speed in :data:`SPEED_RANGE` brackets
    the target; the message names the range of e(0) found.
    """
    scene = check_calibration(preset_name, target_cor, samples, start, max_points, disk,
                              options, speed_range)
    options = tuple(sorted(dict(options).items()))
    c_wall = scene.units.c_wall(scene.wall.material.ka, scene.wall.material.mass)
    points = []

    def measure(x):
        tasks = normal_tasks(preset_name, x * c_wall, samples, seed, disk, options)
        rows = run_tasks(tasks, store, workers=workers, progress=progress,
                         desc=f"e(0) at v0/c_wall = {x:.4g}", scheduler=scheduler)
        (agg,) = aggregate(rows, ("cor",))
        p = Point(x, x * c_wall, agg["cor"], agg["cor_se"], agg["count"], agg["total"])
        if p.n < 2:
            raise NoCOR(f"only {p.n} of {p.total} normal impacts at v0/c_wall = {x:.4g} "
                             "gave a COR; cannot calibrate there")
        log.info("v0/c_wall = %.4g: e(0) = %.4f +- %.4f (n = %d)", x, p.cor, p.se, p.n)
        points.append(p)
        return p

    # 1. bracket: e(0) falls as the impact gets faster, usually; where a step moves e(0)
    # away from the target (e(0) is not monotone: it falls again at the slow end), the
    # search turns back and goes the other way from the start
    first = a = b = measure(start)
    step = factor if a.cor > target_cor else 1.0 / factor
    turned = False
    while (b.cor > target_cor) == (a.cor > target_cor):
        x = b.v0_over_c_wall * step
        c = None
        if speed_range[0] <= x <= speed_range[1] and len(points) < max_points:
            try:
                c = measure(x)
            except NoCOR:                  # the end of the range where e(0) exists
                pass
        if c is None:
            if not turned and len(points) < max_points:
                turned, step, a, b = True, 1.0 / step, first, first
                continue
            lo, hi = min(p.cor for p in points), max(p.cor for p in points)
            xs = [p.v0_over_c_wall for p in points]
            raise Unreachable(
                f"target COR {target_cor} is outside the range found: e(0) = {lo:.3f} to "
                f"{hi:.3f} over v0/c_wall = {min(xs):.3g} to {max(xs):.3g}", points)
        a, b = b, c
        if (not turned and (b.cor > target_cor) == (a.cor > target_cor)
                and abs(b.cor - target_cor) > abs(a.cor - target_cor) + b.se):
            turned, step, a, b = True, 1.0 / step, first, first
    # 2. regula falsi in log v0 (Illinois), to the resolution the noise allows
    lo, hi = sorted((a, b), key=lambda p: p.v0_over_c_wall)       # e(lo) > target > e(hi)
    wlo = whi = 1.0
    last = None
    while len(points) < max_points:
        if (hi.v0_over_c_wall / lo.v0_over_c_wall - 1.0 < rtol
                or max(abs(lo.cor - target_cor) - lo.se, abs(hi.cor - target_cor) - hi.se) < 0):
            break
        flo, fhi = (lo.cor - target_cor) * wlo, (hi.cor - target_cor) * whi
        ulo, uhi = math.log(lo.v0_over_c_wall), math.log(hi.v0_over_c_wall)
        m = measure(math.exp((ulo * fhi - uhi * flo) / (fhi - flo)))
        if m.cor > target_cor:       # Illinois: halve the side that stayed twice
            lo, wlo, whi, last = m, 1.0, (0.5 * whi if last == "lo" else 1.0), "lo"
        else:
            hi, whi, wlo, last = m, 1.0, (0.5 * wlo if last == "hi" else 1.0), "hi"
    # 3. interpolate the final bracket
    ulo, uhi = math.log(lo.v0_over_c_wall), math.log(hi.v0_over_c_wall)
    slope = (hi.cor - lo.cor) / (uhi - ulo)
    w = (target_cor - lo.cor) / (hi.cor - lo.cor)
    u_star = ulo + w * (uhi - ulo)
    se = (1.0 - w) * lo.se + w * hi.se
    half = Z_95 * se / abs(slope)
    x_star = math.exp(u_star)
    return Calibration(
        preset=preset_name, target_cor=float(target_cor), samples=samples, seed=seed,
        v0_over_c_wall=x_star, v0_over_c_disk=x_star * c_wall,
        ci=(math.exp(u_star - half), math.exp(u_star + half)), slope_per_log_speed=slope,
        points=tuple(points), disk=disk, options=options)
