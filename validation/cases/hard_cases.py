"""Numerical stability on hard cases: grazing incidence, near-sonic impact, stiff contact,
dt near and beyond the stability limit, and a small lattice, each at the paper's literal speed
(v0/c_wall ~ 1) unless it names another: the hardest of the report's regimes."""

from __future__ import annotations

import math
from dataclasses import dataclass

from latticeimpact import build_system, dt_limit, preset
from latticeimpact.impl_numba import DEFAULT_INTEGRATOR
from latticeimpact.model.scene import LITERAL_SPEED
from latticeimpact.runs.sweep import Task

BASE = "small"


def scenarios(base_preset=BASE):
    """``(name, task)`` pairs on preset ``base_preset``; dt multiples refer to the scene's
    estimated limit."""
    def task(**kw):
        return Task(preset=base_preset, seed=0, **{"speed": LITERAL_SPEED, **kw})

    base = preset(base_preset, speed=LITERAL_SPEED)
    limit = dt_limit(build_system(base), DEFAULT_INTEGRATOR)
    stiff = (("A", base.contact.A * 1e3), ("lam", base.contact.lam * 0.5))
    stiff_limit = dt_limit(build_system(preset(base_preset, speed=LITERAL_SPEED, **dict(stiff))),
                           DEFAULT_INTEGRATOR)
    out = [(f"grazing {a} deg", task(angle_deg=a)) for a in (85.0, 87.0, 89.0)]
    out += [
        ("near-sonic v0 = 0.3 c (v0/c_wall ~ 3)", task(speed=0.3)),
        ("near-sonic v0 = 0.6 c (v0/c_wall ~ 6)", task(speed=0.6)),
        ("stiff contact (A x 1e3, lambda / 2), the paper's dt = 1e-3",
         task(changes=stiff, dt=1e-3)),
        ("stiff contact, default dt (0.9 of its limit)", task(changes=stiff)),
        ("stiff contact, dt = 1.1 of its limit, forced",
         task(changes=stiff, dt=1.1 * stiff_limit, allow_unstable=True)),
        ("dt = 0.95 of the limit", task(dt=0.95 * limit)),
        ("dt = 1.5 of the limit", task(dt=1.5 * limit)),
        ("dt = 1.5 of the limit, forced", task(dt=1.5 * limit, allow_unstable=True)),
        ("dt = 30 of the limit, forced", task(dt=30 * limit, allow_unstable=True)),
        ("small lattice (tiny: 40 + 200)", Task(preset="tiny", seed=0, speed=LITERAL_SPEED)),
    ]
    return out


@dataclass(frozen=True)
class HardCase:
    """One hard case: what became of it, at which dt, and its energy error and COR."""

    case: str
    outcome: str
    dt: float
    energy_error: float | None
    cor: float | None
    edge_margin: float | None
    wall_time_s: float | None
    message: str | None


def analyse(named_rows) -> list[HardCase]:
    out = []
    for name, row in named_rows:
        if row["status"] == "ok":
            outcome = "stable" if row["separated"] else "stable, time cap reached"
        else:
            outcome = {"refused": "refused", "diverged": "divergence detected"}[row["status"]]
        message = row.get("error")
        cor, angle = row.get("cor"), row.get("task_angle_deg") or 0.0
        if cor is not None and cor > 1.0 and angle >= 80.0:
            share = (cor * math.cos(math.radians(angle))) ** 2
            message = (f"e = {cor:.3g} is v_n'/v_n with v_n = v0 cos γ, tiny at grazing "
                       f"incidence: the outgoing normal motion holds (e cos γ)² = {share:.2g} "
                       "of the initial energy, taken from the tangential motion at the "
                       f"surface's jags (energy error {row.get('energy_error'):.1g})")
        out.append(HardCase(name, outcome, row.get("dt") or row["task_dt"],
                            row.get("energy_error"), cor, row.get("edge_margin"),
                            row.get("wall_time_s"), message))
    return out
