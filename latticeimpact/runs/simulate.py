"""One impact: integrate a scene until the disk leaves the wall, and measure it.

Conventions: docs/conventions.md.

Observables, all from the lattice:

- ``cor`` e = -V_n(after) / V_n(before), V the disk's centre-of-mass velocity;
- ``J_n = M dV_n``, ``J_t = M dV_t``, ``mu = |J_t| / |J_n|``;
- ``spin_after``: disk angular momentum about its centre of mass / its moment of inertia
  (counter-clockwise > 0); ``u_t_before/after``: the contact point's tangential velocity
  ``V_x + omega R``;
- ``contact_duration``: time from the first to the last step with a pair inside rc;
- at the moment of maximum normal force: ``x_a``, ``x_c`` (the x-range of wall surface
  particles in contact, measured from the disk centre's abscissa) and two tilts of those
  particles: ``tan_alpha_lattice``, the slope of a least-squares line through them, and
  ``tan_alpha_chord``, the slope of the chord between the two end particles (the FEM's
  definition, :mod:`fem_reference.active_set`); both signed so that > 0 means the surface
  rises in the direction of the incident tangential velocity, i.e. the normal turns toward
  the incoming disk; and the least-squares tilt split in two (:func:`surface_tilt_parts`):
  ``tan_alpha_smooth``, the tilt of a low-order fit of the surface's displacement over a
  window around the contact (the part a continuum also has), and
  ``tan_alpha_corrugation``, the rest (the particle scale); the two add up to
  ``tan_alpha_lattice``;
- ``energy_error`` = ``max |E(t) - E(0)| / KE(0)`` over the records, and the energy budget;
- diagnostics of the regime: ``penetration_max`` (how far the disk's lowest point went below
  the undeformed wall top, from the centre of mass: ``H - (y_cm - R)``), the lab-frame range
  ``contact_x_min/max`` of the contact over the whole collision, and ``edge_margin``, the
  distance from that range to the wall's fixed sides (< R: the contact reached the sides and
  the wall is too narrow for this impact).

The collision ends when no pair is inside rc and the disk's centre of mass moves away from the
wall.  A disk that slides off the end of the wall (the whole disk beyond the wall's contact
surface, the only face it can touch) stops there with ``slid_off: true``; a disk whose centre
of mass falls a radius below the wall's bottom has punched through the wall and stops there
with ``punched_through: true``.  None of these, nor a run that reaches ``t_max`` first, is
``separated``, and none has a COR.

The rigid disk's step is planned for the springs' frequency ``omega_springs`` with room for
the contact (``omega_max`` = 1.1 of it, :attr:`latticeimpact.model.system.System.omega_max`),
and checked after the run: ``omega_contact`` is the largest frequency with the stiffest pair
the run had, or Weyl's upper bound of it where that bound is within the plan
(:meth:`~latticeimpact.model.system.System.contact_omega`); None for an elastic disk, and
when the planned run diverged.  If it passed the plan (or the run diverged), a run at the
default step is made again at the contact's energy bound (``rerun_at_bound: true``;
``omega_max`` and ``dt_limit`` are then the bound's), and a run at a given dt beyond the
contact's limit is refused.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import time
from dataclasses import asdict, dataclass, field

import numpy as np
from tqdm import tqdm

from latticeimpact import impl_numba as D
from latticeimpact.impl_numba import COLUMNS, RECORD, C, as_table, compute_forces, new_tally, \
    scheme as get_scheme
from latticeimpact.model.numerics import Numerics, dt_limit, plan
from latticeimpact.model.scene import EDGE_MARGIN_MIN, Scene
from latticeimpact.model.system import System
from latticeimpact.physics import kinetic_energy, sound_speed

log = logging.getLogger(__name__)


class DivergenceError(RuntimeError):
    """The integration blew up; the message names the step and the likely cause."""

    def __init__(self, message, step, time_):
        super().__init__(message)
        self.step = step
        self.time = time_


@dataclass(frozen=True)
class ImpactResult:
    """The measured outcome of one impact.  ``to_dict()`` is the CLI's JSON object."""

    preset: str
    seed: int | None
    angle_deg: float
    speed: float
    disk_model: str
    integrator: str
    dt: float
    steps: int
    separated: bool
    slid_off: bool
    punched_through: bool
    cor: float | None
    mu: float | None
    J_n: float | None
    J_t: float | None
    spin_after: float | None
    u_t_before: float
    u_t_after: float | None
    contact_duration: float | None
    x_a: float | None
    x_c: float | None
    tan_alpha_lattice: float | None
    tan_alpha_chord: float | None
    tan_alpha_smooth: float | None
    tan_alpha_corrugation: float | None
    normal_force_max: float | None
    tangential_force_at_max: float | None
    time_of_max_force: float | None
    penetration_max: float | None
    contact_x_min: float | None
    contact_x_max: float | None
    edge_margin: float | None
    energy_error: float
    energy_budget: dict
    v0_over_c_disk: float
    v0_over_c_wall: float
    k_wall_over_k_disk: float
    rc_over_l_disk: float
    rc_over_l_wall: float
    n_disk: int
    n_wall: int
    omega_max: float
    dt_limit: float
    omega_springs: float | None
    omega_contact: float | None
    rerun_at_bound: bool
    wall_time_s: float
    history: dict = field(repr=False, compare=False, default_factory=dict)
    frames: list = field(repr=False, compare=False, default_factory=list)

    @property
    def warnings(self) -> list[str]:
        """Stable codes of what makes this impact less than a clean measurement:
        ``edge_limited`` (its contact came within ``EDGE_MARGIN_MIN`` of the wall's fixed
        sides), ``slid_off``, ``punched_through`` and ``time_cap`` (no COR for the last three).
        """
        out = []
        if self.edge_margin is not None and self.edge_margin < EDGE_MARGIN_MIN:
            out.append("edge_limited")
        if self.slid_off:
            out.append("slid_off")
        elif self.punched_through:
            out.append("punched_through")
        elif not self.separated:
            out.append("time_cap")
        return out

    def to_dict(self) -> dict:
        """JSON-ready fields (no histories, no frames) and the ``warnings`` list."""
        d = asdict(self)
        d.pop("history")
        d.pop("frames")
        d["warnings"] = self.warnings
        return d


@dataclass(frozen=True, eq=False)
class Trajectory:
    """The outcome of :func:`integrate`: final state, records and how the run ended.

    ``records`` is (nrec, len(COLUMNS)); ``contact_steps`` = [first, last] step with a contact
    pair (-1 if none); ``frames`` is a list of ``(t, pos, vel)``; ``peak`` is the record row
    (len(COLUMNS),) of the state of maximum normal force, checked at every step (see
    :data:`latticeimpact.impl_numba.driver.Log`; only its time, force and geometry are filled), or
    None if the disk never touched; ``peak_tilt_parts`` its least-squares tilt's smooth and
    corrugation parts (:func:`surface_tilt_parts`, unsigned).  ``loop_s`` is the wall time spent in the driver's
    steps, s (as LAMMPS's "Loop time": the run's set-up, its first forces and record, and
    the peak's record after it are not in it).
    """

    pos: np.ndarray
    vel: np.ndarray
    records: np.ndarray
    contact_steps: np.ndarray
    steps: int
    separated: bool
    frames: list
    slid_off: bool = False
    punched_through: bool = False
    peak: np.ndarray | None = None
    peak_tilt_parts: tuple = (math.nan, math.nan)
    push_max: float = 0.0
    loop_s: float = 0.0


def evaluate(system: System, pos: np.ndarray) -> tuple[np.ndarray, dict]:
    """Forces and energies of ``system`` at positions ``pos``.

    Parameters
    ----------
    system : an assembled scene (:func:`latticeimpact.build_system`)
    pos : (n, 2) positions, in the system's particle order

    Returns
    -------
    forces : (n, 2) array, m c^2 / R
    parts : dict of the energies ``springs_disk``, ``springs_wall``, ``contact`` (m c^2), the
        contact force on the disk ``fx``, ``fy`` and the active pair count ``pairs``
    """
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    if pos.shape != system.pos0.shape:
        raise ValueError(f"pos must have shape {system.pos0.shape}, got {pos.shape}")
    frc = np.zeros_like(pos)
    tally = new_tally()
    compute_forces(pos, frc, system.bonds, system.contact_set(), system.neighbour_list(), tally)
    t = tally[0]
    return frc, {"springs_disk": float(t["pe_disk"]), "springs_wall": float(t["pe_wall"]),
                 "contact": float(t["pe_contact"]), "fx": float(t["fx"]),
                 "fy": float(t["fy"]), "pairs": float(t["pairs"])}


def integrate(system: System, numerics: Numerics, max_steps: int, *,
              stop_on_separation: bool = True, progress: bool = False,
              frame_dt: float | None = None, pos=None, vel=None) -> Trajectory:
    """Advance ``system`` from its initial state (or ``pos``, ``vel``) by up to ``max_steps``.

    Stops early when the collision has ended (if ``stop_on_separation``).  No stability check
    is made here (see :func:`run_impact`); divergence raises :class:`DivergenceError`.
    """
    scene = system.scene
    numerics = numerics.resolved(system)
    sch = get_scheme(numerics.integrator)
    every = numerics.record_every
    keep = numerics.thinning(system.rigid)
    state = D.State(np.array(system.pos0 if pos is None else pos, dtype=np.float64, order="C"),
                    np.array(system.vel0 if vel is None else vel, dtype=np.float64, order="C"),
                    np.zeros_like(system.pos0, dtype=np.float64),
                    system.rigid_state(pos, vel) if system.rigid else np.zeros(6))
    tally = new_tally()
    nlist = system.neighbour_list()
    contact = system.contact_set(numerics.skin)
    log = D.new_log(min(max_steps // (every * keep) + 3, LOG_CHUNK), system.n,
                    system.nd + len(system.surf_w))
    scheme = D.Coefficients(*sch.arrays)

    D.start(state, system.bodies, system.bonds, contact, nlist, tally, log)
    e0 = float(log.rec[0]["e_total"])
    ke0 = system.kinetic_energy0 if vel is None else kinetic_energy(system.mass, state.vel)
    floor = -scene.disk.radius if system.wall is not None else -np.inf   # wall bottom: y = 0
    rule = D.StopRule(e0, ke0, numerics.energy_bound, stop_on_separation, float(floor))
    frames = [(0.0, state.pos.copy(), state.vel.copy())] if frame_dt is not None else []
    chunk = numerics.steps_per_chunk(frame_dt, max_steps, len(system.bi))

    bar = None
    if progress:
        bar = tqdm(total=round(max_steps * numerics.dt, 3), unit="R/c", leave=False,
                   desc=f"{scene.name} {scene.impact.angle_deg:g} deg")
    step, status, loop_s = 0, D.RUNNING, 0.0
    try:
        while step < max_steps and status == D.RUNNING:
            clock = D.Clock(numerics.dt, step, min(chunk, max_steps - step), every, keep)
            log = _room(log, clock.nsteps // (every * keep) + 2)   # + the collision's end
            t = time.perf_counter()
            status, done = D.advance(state, system.bodies, system.bonds, contact, nlist, tally,
                                     scheme, clock, log, rule)
            loop_s += time.perf_counter() - t
            step += done
            if bar is not None:
                bar.update(round(done * numerics.dt, 3))
            if frame_dt is not None and status not in (D.NONFINITE, D.ENERGY_DRIFT):
                frames.append((step * numerics.dt, state.pos.copy(), state.vel.copy()))
    finally:
        if bar is not None:
            bar.close()
    if status == D.RUNNING and keep > 1 and step % (every * keep):
        log = _room(log, 1)          # thinned records, stopped by the cap: keep the last step
        D.record(step * numerics.dt, state, system.bodies, system.bonds, contact, nlist, tally,
                 log, False)
    records = as_table(log.rec[: log.count[0]])
    if status in (D.NONFINITE, D.ENERGY_DRIFT):
        _raise_divergence(status, step, numerics, system, records[-1], e0, ke0)
    return Trajectory(state.pos, state.vel, records, log.contact_steps, step,
                      status == D.SEPARATED, frames, status == D.SLID_OFF,
                      status == D.PUNCHED_THROUGH, *_peak_row(system, contact, nlist, log),
                      float(tally[0]["push_max"]), loop_s)


LOG_CHUNK = 4096
"""Records allocated at the start of a run; the log doubles when a chunk could fill it, so
its memory follows the run's length, not its cap."""


def _room(log, more):
    """``log``, or a copy with twice the records, so that ``more`` records fit."""
    if log.count[0] + more <= len(log.rec):
        return log
    rec = np.zeros(max(2 * len(log.rec), log.count[0] + more), dtype=log.rec.dtype)
    rec[: log.count[0]] = log.rec[: log.count[0]]
    return log._replace(rec=rec)


def _peak_row(system, contact, nlist, log):
    """The record of the state of maximum normal force (its geometry: the contact ends and
    tilts, from the positions then) and the two parts of its least-squares tilt
    (:func:`surface_tilt_parts`), or ``(None, (nan, nan))`` if the disk never touched;
    ``nlist``: the run's, now scratch."""
    if not np.isfinite(log.peak[2]):
        return None, (math.nan, math.nan)
    pos = np.array(system.pos0)
    row = np.zeros(1, dtype=RECORD)
    D.peak_record(pos, np.zeros_like(pos), system.bodies, contact, nlist, new_tally(), log,
                  row[0])
    sw, sd = system.surf_w, system.surf_d
    gap2 = ((pos[sw, None, :] - pos[None, sd, :]) ** 2).sum(axis=-1).min(axis=1)
    parts = surface_tilt_parts(pos[sw, 0], pos[sw, 1], system.pos0[sw, 1],
                               gap2 < system.scene.contact.rc ** 2)
    return as_table(row)[0], parts


SMOOTH_DEGREE = 4
"""The degree of the smooth part's polynomial (:func:`surface_tilt_parts`): the lowest that
holds the continuum's displacement under a tilted contact, even (the indentation) and odd
(the tilt) to third order."""

SMOOTH_WINDOW = 3.0
"""The smooth fit's window, in contact half-widths either side of the contact's centre: wide
enough that the fit is decided by the surface around the contact, not only by the particles
in it (a fit of degree >= 1 over those alone would leave a residual with no tilt by
construction)."""


def surface_tilt_parts(x, y, y0, touched, degree=SMOOTH_DEGREE, window=SMOOTH_WINDOW):
    """The least-squares tilt of the surface particles ``touched`` (their slope ``dy/dx``,
    as ``tan_alpha_lattice`` before its sign), split as ``(smooth, corrugation)``.

    ``x``, ``y``: the surface particles' positions; ``y0``: their undeformed heights.  The
    smooth part is the tilt of a polynomial of ``degree`` in ``x`` fitted by least squares to
    the displacement ``y - y0`` of every surface particle within ``window`` contact
    half-widths of the contact's centre (and at least the ``2 (degree + 1)`` nearest, where
    the contact holds only a few), evaluated at the touched particles; the corrugation
    is the rest: the tilt of the fit's residual there and of the undeformed surface ``y0``
    (particle-scale roughness, zero on a regular row).  The least-squares slope is linear in
    the heights, so the two add up to the whole tilt to rounding.  ``(nan, nan)`` with fewer
    than two touched particles, or fewer than ``2 (degree + 1)`` on the surface."""
    x, y, y0 = (np.asarray(a, dtype=float) for a in (x, y, y0))
    touched = np.asarray(touched, dtype=bool)
    if touched.sum() < 2:
        return math.nan, math.nan
    xa, xc = x[touched].min(), x[touched].max()
    mid = 0.5 * (xa + xc)
    dist = np.abs(x - mid)
    fewest = 2 * (degree + 1)
    if len(x) < fewest:
        return math.nan, math.nan
    reach = max(window * 0.5 * (xc - xa), np.partition(dist, fewest - 1)[fewest - 1])
    near = dist <= reach
    s = (x - mid) / reach                      # the window is [-1, 1]: a conditioned fit
    coef = np.polynomial.polynomial.polyfit(s[near], (y - y0)[near], degree)
    smooth = np.polynomial.polynomial.polyval(s[touched], coef)

    def slope(h):
        dx = x[touched] - x[touched].mean()
        return float((dx * (h - h.mean())).sum() / (dx * dx).sum())

    whole = slope(y[touched])
    part = slope(smooth)
    return part, whole - part


def run_impact(scene: Scene, numerics: Numerics | None = None, *, progress: bool = False,
               frame_dt: float | None = None) -> ImpactResult:
    """Simulate one impact of ``scene`` and measure it.

    Parameters
    ----------
    scene : the scene (see :func:`latticeimpact.preset`)
    numerics : how to integrate; defaults to ``Numerics()`` (Verlet at its default dt)
    progress : show a progress bar (tqdm, on stderr)
    frame_dt : also keep snapshots ``(t, pos, vel)`` of every particle each ``frame_dt`` R/c,
        for :func:`latticeimpact.interop.io.save_run`

    Raises
    ------
    TypeError : ``scene`` is not a :class:`~latticeimpact.model.scene.Scene`
    ValueError : bad input, a ``dt`` beyond the stability limit, or a run past its step or
        memory budget (:func:`plan`)
    DivergenceError : the run diverged anyway (non-finite values or energy error past the bound)

    Returns
    -------
    ImpactResult : the observables (COR, impulses, mu, spin, contact ends, tilts, energy
        budget; :class:`ImpactResult`), the recorded histories and, with ``frame_dt``, the
        frames
    """
    t_start = time.perf_counter()
    if not isinstance(scene, Scene):
        raise TypeError(f"run_impact takes a Scene (latticeimpact.preset(...)), got "
                        f"{type(scene).__name__} {scene!r}")
    p = plan(scene, numerics, frame_dt)
    system = p.system
    checked = system.rigid and system.wall is not None
    diverged = None
    try:
        traj = integrate(system, p.numerics, p.max_steps, progress=progress, frame_dt=frame_dt)
        omega = system.contact_omega(traj.push_max) if checked else None
    except DivergenceError as e:
        if not checked:
            raise
        omega, diverged = math.inf, e
    given = numerics is not None and numerics.dt is not None
    sch = get_scheme(p.numerics.integrator)
    if checked and given and not numerics.allow_unstable \
            and numerics.dt * omega > sch.stability_limit:
        safe = (f"{bound_dt(system, p.numerics):.4g} (safe for any run: the contact's energy "
                "bound), or leave it to the default")
        if math.isinf(omega):
            raise ValueError(f"the run diverged: the contact got stiffer than dt = "
                             f"{numerics.dt:g} R/c allows; lower dt to {safe}")
        raise ValueError(
            f"the contact got stiffer than dt = {numerics.dt:g} R/c allows: the stiffest pair "
            f"raised omega_max to {omega:.4g} c/R, whose limit is "
            f"{sch.stability_limit / omega:.4g} R/c (at this dt; another dt reaches another "
            f"pair); lower dt to {safe}")
    rerun = bool(checked and not given and omega > system.omega_max)
    if diverged is not None and not rerun:       # a given dt, allowed to be unstable
        raise diverged
    if rerun:
        # the contact got stiffer than the rigid disk's plan allows (System.omega_max)
        safe = dataclasses.replace(p.numerics, dt=bound_dt(system, p.numerics))
        p = plan(scene, safe, frame_dt, system)
        traj = integrate(system, p.numerics, p.max_steps, progress=progress, frame_dt=frame_dt)
        p = dataclasses.replace(p, limit=get_scheme(safe.integrator).stability_limit
                                / system.omega_bound)
    return _observe(system, p.numerics, traj, p.limit, time.perf_counter() - t_start,
                    omega if omega is None or math.isfinite(omega) else None, rerun)


def bound_dt(system, numerics) -> float:
    """The default step at the contact's energy bound :attr:`System.omega_bound`."""
    sch = get_scheme(numerics.integrator)
    return sch.dt_fraction * sch.stability_limit / system.omega_bound


def _raise_divergence(status, step, numerics, system, row, e0, ke0):
    t = step * numerics.dt
    limit = dt_limit(system, numerics.integrator)
    if status == D.NONFINITE:
        what = "positions or velocities became non-finite"
    else:
        err = abs(row[C["e_total"]] - e0) / ke0
        what = (f"relative energy error {err:.3g} passed the bound {numerics.energy_bound:g}")
    ratio = numerics.dt / limit
    if ratio > 0.5:
        cause = (f"dt = {numerics.dt:g} is {ratio:.2f} times the estimated stability limit "
                 f"{limit:.3g}: lower dt")
    else:
        cause = ("the contact or the springs got stiffer than estimated (deep interpenetration, "
                 "a near-sonic impact or a too-soft contact core): lower dt or stiffen the "
                 "contact")
    raise DivergenceError(f"run diverged at step {step} (t = {t:.4g} R/c): {what}; "
                          f"likely cause: {cause}", step, t)


def _observe(system, numerics, traj, limit, wall_time, omega_contact=None, rerun=False):
    scene = system.scene
    records, contact_steps, separated = traj.records, traj.contact_steps, traj.separated
    col = C
    hist = {name: records[:, k].copy() for k, name in enumerate(COLUMNS)}
    first, last = records[0], records[-1]
    mass = system.disk_mass
    radius = scene.disk.radius
    v_before = first[[col["vx"], col["vy"]]]
    v_after = last[[col["vx"], col["vy"]]]
    u_t_before = float(v_before[0] + first[col["omega"]] * radius)
    touched = contact_steps[0] >= 0
    after = {}
    if separated:
        j_n = mass * (v_after[1] - v_before[1])
        j_t = mass * (v_after[0] - v_before[0])
        after = dict(
            cor=float(-v_after[1] / v_before[1]), J_n=float(j_n), J_t=float(j_t),
            mu=float(abs(j_t) / abs(j_n)), spin_after=float(last[col["omega"]]),
            u_t_after=float(v_after[0] + last[col["omega"]] * radius))
    at_max = {}
    if touched and traj.peak is not None:
        row = traj.peak
        sign = 1.0 if v_before[0] >= 0 else -1.0
        slope = row[col["slope"]]
        at_max = dict(
            x_a=_finite_or_none(row[col["x_a"]]), x_c=_finite_or_none(row[col["x_c"]]),
            tan_alpha_lattice=_finite_or_none(sign * slope),
            tan_alpha_chord=_finite_or_none(sign * row[col["chord"]]),
            tan_alpha_smooth=_finite_or_none(sign * traj.peak_tilt_parts[0]),
            tan_alpha_corrugation=_finite_or_none(sign * traj.peak_tilt_parts[1]),
            normal_force_max=float(row[col["fy"]]),
            tangential_force_at_max=float(row[col["fx"]]),
            time_of_max_force=float(row[col["t"]]))
    on = records[:, col["pairs"]] > 0
    if touched and on.any():             # a disk that passes through between records has none
        lab_a = (records[on, col["x_a"]] + records[on, col["cx"]])
        lab_c = (records[on, col["x_c"]] + records[on, col["cx"]])
        depth = scene.wall.height - (records[:, col["cy"]] - radius)
        at_max.update(
            penetration_max=float(depth.max()), contact_x_min=float(np.nanmin(lab_a)),
            contact_x_max=float(np.nanmax(lab_c)),
            edge_margin=float(scene.wall.width / 2 - max(abs(np.nanmin(lab_a)),
                                                         abs(np.nanmax(lab_c)))))
    ke0 = system.kinetic_energy0
    e_total = records[:, col["e_total"]]
    budget = {name: float(last[col[name]] / ke0) for name in
              ("e_trans", "e_rot", "e_disk_internal", "e_wall", "e_contact", "e_total")}
    budget.update(e_normal=0.5 * mass * float(v_after[1]) ** 2 / ke0,      # e_trans's parts
                  e_tangential=0.5 * mass * float(v_after[0]) ** 2 / ke0)
    l_d = system.disk.mean_bond_length
    l_w = system.wall.mean_bond_length
    ka_d = scene.disk.material.ka
    ka_w = scene.wall.material.ka
    c_disk = sound_speed(l_d, ka_d, scene.disk.material.mass)
    c_wall = sound_speed(l_w, ka_w, scene.wall.material.mass)
    return ImpactResult(
        preset=scene.name, seed=scene.seed, angle_deg=scene.impact.angle_deg,
        speed=scene.impact.speed, disk_model=scene.disk.model, integrator=numerics.integrator,
        dt=numerics.dt, steps=traj.steps,
        separated=bool(separated), slid_off=bool(traj.slid_off),
        punched_through=bool(traj.punched_through), cor=after.get("cor"),
        mu=after.get("mu"), J_n=after.get("J_n"), J_t=after.get("J_t"),
        spin_after=after.get("spin_after"),
        u_t_before=u_t_before, u_t_after=after.get("u_t_after"),
        contact_duration=(float((contact_steps[1] - contact_steps[0]) * numerics.dt)
                          if touched and separated else None),
        x_a=at_max.get("x_a"), x_c=at_max.get("x_c"),
        tan_alpha_lattice=at_max.get("tan_alpha_lattice"),
        tan_alpha_chord=at_max.get("tan_alpha_chord"),
        tan_alpha_smooth=at_max.get("tan_alpha_smooth"),
        tan_alpha_corrugation=at_max.get("tan_alpha_corrugation"),
        normal_force_max=at_max.get("normal_force_max"),
        tangential_force_at_max=at_max.get("tangential_force_at_max"),
        time_of_max_force=at_max.get("time_of_max_force"),
        penetration_max=at_max.get("penetration_max"),
        contact_x_min=at_max.get("contact_x_min"), contact_x_max=at_max.get("contact_x_max"),
        edge_margin=at_max.get("edge_margin"),
        energy_error=float(np.max(np.abs(e_total - e_total[0])) / ke0),
        energy_budget=budget,
        v0_over_c_disk=scene.impact.speed / c_disk, v0_over_c_wall=scene.impact.speed / c_wall,
        k_wall_over_k_disk=ka_w / ka_d, rc_over_l_disk=scene.contact.rc / l_d,
        rc_over_l_wall=scene.contact.rc / l_w, n_disk=system.nd, n_wall=system.wall.n,
        omega_max=system.omega_bound if rerun else system.omega_max, dt_limit=limit,
        omega_springs=system.omega_springs if system.rigid else None,
        omega_contact=omega_contact, rerun_at_bound=rerun, wall_time_s=wall_time,
        history=hist, frames=traj.frames)


def _finite_or_none(x):
    return float(x) if np.isfinite(x) else None
