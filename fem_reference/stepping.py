"""What the two steppers (:mod:`.rigid_disk`, :mod:`.elastic_disk`) share: the per-step
history, the contact's bookkeeping and the run's result.

Both integrate the same way (central differences with forward-increment contact multipliers,
:mod:`fem_reference.dynamics`); they differ in the disk and so in the contact's geometry.
Each step ends with :meth:`Bookkeeping.step` (the history at ``t_n``) and, where nodes touch
at ``t_{n+1}``, :meth:`Bookkeeping.touch`; the stepper returns :meth:`Bookkeeping.run`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .active_set import surface_slopes


@dataclass(frozen=True)
class Run:
    """One stepper's run: ``steps`` taken, whether the disk ``separated``, the ``first`` and
    ``last`` steps with a node in contact (None: never), the disk's centre-of-mass velocity
    ``V`` (2,) and spin ``omega`` at the end, the contact's x-range in the lab ``lab_lo``,
    ``lab_hi``, the centre of mass's deepest approach ``depth_max``, the wall's energy at
    the end, the disk's internal energy (its energy less that of its rigid motion; None for
    the rigid disk) and the friction's ``dissipated`` work."""

    steps: int
    separated: bool
    first: int | None
    last: int | None
    V: np.ndarray
    omega: float
    lab_lo: float
    lab_hi: float
    depth_max: float
    wall_energy: float
    disk_internal: float | None
    dissipated: float


class Bookkeeping:
    """The contact's running record of one run: its first and last steps, its lab range,
    the deepest approach and the friction's work, and the writes into ``hist`` (the
    per-step arrays of :data:`fem_reference.dynamics.HISTORY`)."""

    def __init__(self, hist: dict, dt: float):
        self.hist, self.dt = hist, dt
        self.first = self.last = None
        self.lab_lo, self.lab_hi = np.inf, -np.inf
        self.depth_max = -np.inf
        self.dissipated = 0.0

    def step(self, step, F_disk, F_wall, V, omega, forces, energy, nodes, depth):
        """Record step ``step``: the contact force on the disk and on the wall, the disk's
        velocity and spin at ``t_n``, ``forces = (torque, f_n, f_t)``, the total energy, the
        nodes in contact and the centre of mass's approach at ``t_{n+1}``."""
        h = self.hist
        h["t"][step] = step * self.dt
        h["fx"][step], h["fy"][step] = F_disk
        h["wfx"][step], h["wfy"][step] = F_wall
        h["vx"][step], h["vy"][step] = V
        h["omega"][step] = omega
        h["torque"][step], h["fn"][step], h["ft"][step] = forces
        h["energy"][step] = energy
        h["dissipated"][step] = self.dissipated
        h["nodes"][step] = nodes
        self.depth_max = max(self.depth_max, depth)

    def touch(self, step, xs, x_centre, surface=None):
        """Nodes touch at ``t_{n+1}`` at abscissae ``xs``: the contact's ends from the disk
        centre's ``x_centre``, and the slopes of ``surface = (x, y)``, the wall's top in
        contact (None: too few nodes)."""
        h = self.hist
        self.first = step if self.first is None else self.first
        self.last = step
        h["x_a"][step], h["x_c"][step] = xs.min() - x_centre, xs.max() - x_centre
        if surface is not None:
            h["slope"][step], h["chord"][step] = surface_slopes(*surface)
        self.lab_lo, self.lab_hi = min(self.lab_lo, xs.min()), max(self.lab_hi, xs.max())

    def run(self, step, separated, V, omega, wall_energy, disk_internal=None) -> Run:
        return Run(step + 1, separated, self.first, self.last, V, float(omega), self.lab_lo,
                   self.lab_hi, self.depth_max, float(wall_energy), disk_internal,
                   self.dissipated)
