"""How to integrate one impact, and the checks made before it starts.

:class:`Numerics` is an immutable value like a scene: the scheme, the time step (by default a
fraction of the scheme's stability limit at the system's estimated ``omega_max``), the time
cap, the record clock and the budgets.  :func:`plan` checks a run of a scene against them
before any work: an unstable ``dt``, a step cap past the step budget, or records and frames
past the memory budget are refused with one line naming what to change.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from latticeimpact.impl_numba import DEFAULT_INTEGRATOR, RECORD, scheme as get_scheme
from latticeimpact.model.scene import Scene, check_positive
from latticeimpact.model.system import System, build_system


@dataclass(frozen=True)
class Numerics:
    """How to integrate.

    Parameters
    ----------
    integrator : ``verlet`` (the default,
        :data:`~latticeimpact.impl_numba.integrators.DEFAULT_INTEGRATOR`), ``forest-ruth``,
        ``pefrl`` or ``yoshida6``
    dt : time step, R/c; ``None`` (default) = the scheme's ``dt_fraction`` of its stability
        limit at the scene's estimated ``omega_max`` (see
        :mod:`latticeimpact.impl_numba.integrators`).  A given dt is refused beyond that limit
        unless ``allow_unstable``
    t_max : time cap, R/c; ``None`` = free flight to the wall + ``contact_time_cap``
    contact_time_cap : R/c allowed after the free flight (default 400)
    record_dt : interval of the recorded histories, R/c (rounded to whole steps, at least one):
        the energies, the stop tests and the contact range are taken on this clock.  ``None``
        (default): 0.5 for a scheme that ends in a kick, whose state of maximum normal force
        (x_a, x_c, the tilts) is found at every step regardless; 0.05 for one that does not
        (PEFRL), where that state is found on the record clock only.  With the default, a
        rigid disk keeps a record about every :data:`RIGID_RECORD_DT` R/c only, and tests
        the collision's end on this clock (:meth:`thinning`)
    energy_bound : a relative energy error ``|E - E0| / KE0`` above this stops the run as diverged
    skin : neighbour-list skin, R; ``None`` = 0.3 rc
    step_budget : the most steps a run may be planned for (its step cap, from ``t_max`` or
        the free flight); a run planned past it is refused before it starts (default
        :data:`STEP_BUDGET`).  It bounds the run's time and memory; it changes no result
    """

    integrator: str = DEFAULT_INTEGRATOR
    dt: float | None = None
    t_max: float | None = None
    contact_time_cap: float = 400.0
    record_dt: float | None = None
    energy_bound: float = 0.05
    skin: float | None = None
    allow_unstable: bool = False
    step_budget: int = 10_000_000

    def __post_init__(self):
        get_scheme(self.integrator)
        if isinstance(self.step_budget, bool) or not isinstance(self.step_budget, int) \
                or self.step_budget < 1:
            raise ValueError(f"max_steps (the step budget) must be an integer >= 1, "
                             f"got {self.step_budget!r}")
        if self.dt is not None:
            check_positive("dt", self.dt)
        if self.t_max is not None:
            check_positive("t_max", self.t_max)
        check_positive("contact_time_cap", self.contact_time_cap)
        if self.record_dt is not None:
            check_positive("record_dt", self.record_dt)
        check_positive("energy_bound", self.energy_bound)
        if self.skin is not None:
            check_positive("skin", self.skin)

    @property
    def record_every(self) -> int:
        """Steps between records: ``record_dt`` rounded to whole steps, at least one (needs a
        resolved ``dt``)."""
        record_dt = self.record_dt
        if record_dt is None:
            record_dt = 0.5 if get_scheme(self.integrator).ends_in_kick else 0.05
        ticks = min(record_dt / self.dt, 2.0**62)     # a record_dt past any run: finite
        return max(1, int(round(ticks)))

    def thinning(self, rigid: bool) -> int:
        """Ticks of the record clock per record kept: 1, except for a rigid disk at the default
        record clock of a scheme that ends in a kick, which keeps one record per about
        :data:`RIGID_RECORD_DT` R/c of ticks; the collision's end is still tested at every
        tick, and recorded where it is found (needs a resolved ``dt``)."""
        if not rigid or self.record_dt is not None or \
                not get_scheme(self.integrator).ends_in_kick:
            return 1
        return max(1, int(round(RIGID_RECORD_DT / (self.record_every * self.dt))))

    def time_cap(self, scene: Scene) -> float:
        """The simulated time cap, R/c: ``t_max``, or the free flight to the wall +
        ``contact_time_cap``."""
        return self.t_max or scene.impact.gap / -scene.impact.velocity[1] + \
            self.contact_time_cap

    def steps_per_chunk(self, frame_dt: float | None, max_steps: int, bonds: int = 0) -> int:
        """Steps between two returns of the driver to Python (where frames are kept, and a
        progress bar moves): ``frame_dt`` in steps; without frames, 1 R/c or
        :data:`CHUNK_BOND_STEPS` over ``bonds``, whichever is more (a return costs tens of
        microseconds, as much as a step of a few thousand bonds); at least one record
        interval and at most ``max_steps`` (needs a resolved ``dt``)."""
        steps = (frame_dt or 1.0) / self.dt
        if frame_dt is None and bonds > 0:
            steps = max(steps, CHUNK_BOND_STEPS / bonds)
        return max(self.record_every, int(round(min(steps, max_steps))))

    def max_steps(self, scene: Scene) -> int:
        """The step cap: :meth:`time_cap` over ``dt`` (needs a resolved ``dt``)."""
        return math.ceil(self.time_cap(scene) / self.dt)

    def resolved(self, system: System) -> "Numerics":
        """These numerics with ``dt`` fixed: the default one for ``system`` if ``dt`` is None."""
        if self.dt is not None:
            return self
        return replace(self, dt=default_dt(system, self.integrator))


RIGID_RECORD_DT = 4.0
"""About how often a rigid disk keeps a record by default, R/c (:meth:`Numerics.thinning`).
Its step is long, so the 0.5 R/c clock ticks at nearly every step, and a record (the
energies, the wall's kinetic energy, the contact range) costs a fair part of its force
evaluation.  Its collision's end is tested at every step, so where its runs end, and e, mu,
the spin and the contact duration, do not depend on this; only the extremes over records
(penetration, contact range, energy error) are sampled more coarsely (docs/conventions.md
gives how much)."""
STEP_BUDGET = Numerics.step_budget
"""The default step budget: 10^7 steps, about 10 min of a kuninaka2004 impact here."""
CHUNK_BOND_STEPS = 2e7
"""Bond-steps of one driver call without frames (about 0.1 s): the progress bar still moves
several times a second, and the calls' own cost is negligible."""
MEMORY_BUDGET = 4 << 30
"""The most memory (bytes) a run's records and frames may be planned to take."""
BOND_FORCE_S = 6e-9
"""About what one bond costs in one force evaluation with its share of the step, in s: of
the order of ``latticeimpact bench``'s loop per bond-step, for the plans' estimates only."""
BUILD_PARTICLE_S = 2e-5
"""About what building a scene's lattices, arrays and ``omega_max`` costs per particle, in s
(``latticeimpact bench``'s build and omega_max), for the plans' estimates only."""


@dataclass(frozen=True, eq=False)
class Plan:
    """A run checked before it starts: the ``system``, the resolved ``numerics``, the
    stability ``limit`` of its ``dt``, the step cap ``max_steps``, the memory its records
    and frames would take at that cap (``memory``, bytes) and about how long the steps to
    that cap would take with the scene's build (``seconds``, from :data:`BOND_FORCE_S` and
    :data:`BUILD_PARTICLE_S`; a run usually ends well before its cap)."""

    system: System
    numerics: Numerics
    limit: float
    max_steps: int
    memory: int
    seconds: float


def plan(scene: Scene, numerics: Numerics | None = None, frame_dt: float | None = None,
         system: System | None = None) -> Plan:
    """Check a run of ``scene`` before it starts, and size it.

    Parameters
    ----------
    scene : the scene
    numerics : how to integrate (default ``Numerics()``)
    frame_dt : the interval of kept frames, R/c (None: none)
    system : the scene already assembled (default: :func:`build_system`)

    Returns
    -------
    Plan : the resolved numerics, the system, the step cap and the memory the run will take

    Raises
    ------
    ValueError : one line, naming what to change, if ``dt`` exceeds the stability limit
        (unless ``numerics.allow_unstable``), if the disk would move more than the contact's
        range ``rc`` in one step, if the step cap (the time to contact plus the
        contact time, or ``t_max``, over ``dt``) exceeds ``numerics.step_budget``, or if the
        records and frames would take more than :data:`MEMORY_BUDGET`
    """
    numerics = numerics or Numerics()
    if frame_dt is not None:
        check_positive("frame_dt", frame_dt)
    system = system or build_system(scene)
    given_dt = numerics.dt is not None
    numerics = numerics.resolved(system)
    sch = get_scheme(numerics.integrator)
    limit = dt_limit(system, numerics.integrator)
    if numerics.dt > limit and not numerics.allow_unstable:
        raise ValueError(
            f"dt = {numerics.dt:g} R/c exceeds the stability limit {limit:.4g} R/c of "
            f"{sch.name} (omega_max dt <= {sch.stability_limit:.3f}, omega_max = "
            f"{system.omega_max:.4g} c/R); lower dt, or override the check explicitly "
            "(Numerics(allow_unstable=True); --force-dt on the command line)")
    travel = scene.impact.speed * numerics.dt
    if travel > scene.contact.rc:
        raise ValueError(
            f"speed = {scene.impact.speed:.3g} c moves the disk {travel:.3g} R per step of dt = "
            f"{numerics.dt:.3g} R/c, more than the contact's range rc = {scene.contact.rc:.3g} R: "
            "a step could pass over the contact; lower the speed or dt")
    if not math.isfinite(system.kinetic_energy0):
        raise ValueError(f"speed = {scene.impact.speed:g} c is too large: the initial kinetic "
                         "energy overflows")
    with np.errstate(over="ignore", divide="ignore"):
        t_cap = numerics.time_cap(scene)
    steps = t_cap / numerics.dt                  # inf for a speed that overflows the flight
    if steps > numerics.step_budget:
        why = ("t_max" if numerics.t_max else
               f"the free flight to the wall at v_n = {-scene.impact.velocity[1]:.3g} c "
               f"+ {numerics.contact_time_cap:g} R/c of contact")
        raise ValueError(
            f"the run would take up to {steps:.3g} steps of dt = {numerics.dt:.3g} R/c "
            f"({t_cap:.3g} R/c: {why}), more than the step budget {numerics.step_budget:.3g}; "
            "raise the speed or lower the angle or t_max, or raise the budget "
            "(--max-steps on the command line)" + ("" if given_dt else
            f"; this dt is {sch.dt_fraction:g} of the stability limit at omega_max = "
            f"{system.omega_max:.3g} c/R (the stiffest spring, bending spring or contact; "
            "docs/conventions.md, the time step)"))
    steps = math.ceil(steps)
    records = steps // numerics.record_every + 2
    memory = records * RECORD.itemsize
    if frame_dt is not None:
        chunk = numerics.steps_per_chunk(frame_dt, steps)
        memory += (steps // chunk + 2) * system.pos0.nbytes * 2
    if memory > MEMORY_BUDGET:
        raise ValueError(
            f"the run's records and frames would take up to {memory / 2**30:.3g} GiB "
            f"({steps:.3g} steps), more than {MEMORY_BUDGET / 2**30:g} GiB; "
            "raise frame_dt, or lower t_max")
    forces = len(system.bi) + 3 * len(system.angles) + len(system.surf_d)
    seconds = (system.n * BUILD_PARTICLE_S
               + steps * sch.force_evaluations * forces * BOND_FORCE_S)
    return Plan(system, numerics, limit, steps, memory, seconds)


def dt_limit(system: System, integrator: str) -> float:
    """The largest stable time step of ``integrator`` (a name of
    :data:`latticeimpact.SCHEMES`) at ``system``'s ``omega_max``, R/c: its stability limit
    over ``omega_max``."""
    return get_scheme(integrator).stability_limit / system.omega_max


def default_dt(system: System, integrator: str) -> float:
    """The time step used when none is given, R/c: the scheme's ``dt_fraction`` of
    :func:`dt_limit`."""
    return get_scheme(integrator).dt_fraction * dt_limit(system, integrator)
