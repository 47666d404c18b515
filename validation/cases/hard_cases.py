"""Numerical stability on hard cases: grazing incidence, near-sonic impact, stiff contact,
dt near and beyond the stability limit, and a small lattice."""

from __future__ import annotations

from latticeimpact import build_system, dt_limit, preset
from latticeimpact.integrators import DEFAULT_INTEGRATOR
from latticeimpact.sweep import Task

BASE = "small"


def scenarios():
    """``(name, task)`` pairs; dt multiples refer to the scene's estimated limit."""
    base = preset(BASE)
    limit = dt_limit(build_system(base), DEFAULT_INTEGRATOR)
    stiff = (("A", base.contact.A * 1e3), ("lam", base.contact.lam * 0.5))
    stiff_limit = dt_limit(build_system(preset(BASE, **dict(stiff))), DEFAULT_INTEGRATOR)
    out = [(f"grazing {a} deg", Task(preset=BASE, seed=0, angle_deg=a)) for a in (85.0, 87.0, 89.0)]
    out += [
        ("near-sonic v0 = 0.3 c (v0/c_wall ~ 3)", Task(preset=BASE, seed=0, speed=0.3)),
        ("near-sonic v0 = 0.6 c (v0/c_wall ~ 6)", Task(preset=BASE, seed=0, speed=0.6)),
        ("stiff contact (A x 1e3, lambda / 2), the seed's dt = 1e-3",
         Task(preset=BASE, seed=0, changes=stiff, dt=1e-3)),
        ("stiff contact, default dt (0.9 of its limit)", Task(preset=BASE, seed=0,
                                                              changes=stiff)),
        ("stiff contact, dt = 1.1 of its limit, forced",
         Task(preset=BASE, seed=0, changes=stiff, dt=1.1 * stiff_limit, allow_unstable=True)),
        ("dt = 0.95 of the limit", Task(preset=BASE, seed=0, dt=0.95 * limit)),
        ("dt = 1.5 of the limit", Task(preset=BASE, seed=0, dt=1.5 * limit)),
        ("dt = 1.5 of the limit, forced", Task(preset=BASE, seed=0, dt=1.5 * limit,
                                               allow_unstable=True)),
        ("dt = 30 of the limit, forced", Task(preset=BASE, seed=0, dt=30 * limit,
                                              allow_unstable=True)),
        ("small lattice (tiny: 40 + 200)", Task(preset="tiny", seed=0)),
    ]
    return out


def analyse(named_rows):
    out = []
    for name, row in named_rows:
        if row["status"] == "ok":
            outcome = "stable" if row["separated"] else "stable, time cap reached"
        else:
            outcome = {"refused": "refused", "diverged": "divergence detected"}[row["status"]]
        out.append({
            "case": name, "outcome": outcome, "dt": row.get("dt") or row["task_dt"],
            "energy_error": row.get("energy_error"), "cor": row.get("cor"),
            "edge_margin": row.get("edge_margin"), "wall_time_s": row.get("wall_time_s"),
            "message": row.get("error"),
        })
    return out
