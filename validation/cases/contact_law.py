"""How the COR depends on the contact law's A, lambda and rc (docs/conventions.md).

The scan runs where a single impact is deterministic (v0/c_wall = 0.1, normal incidence),
so that differences are the contact's and not chaos; one parameter moves at a time, about the
preset's defaults (lambda = 0.1 l, rc = 1.5 l, A with a pair force of k_a l at r = l/2).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from latticeimpact import preset
from latticeimpact.model.scene import CONTACT_RULE, GAP
from latticeimpact.runs.sweep import Task

SPEED = 0.01
DT = None                  # each scheme's default: COR error < 1e-6 here (work-precision)


def law_variants(preset_name):
    base = preset(preset_name)
    c = base.contact
    ell, ka = base.units.spacing_disk, base.disk.material.ka
    out = [("defaults", {})]
    for lam_l in (0.05, 0.2):                        # same core force at l/2, other decay
        rule = dataclasses.replace(CONTACT_RULE, lam_over_l=lam_l)
        law = rule.parameters(ell, ka)
        out.append((f"lambda = {lam_l:g} l", {"lam": law["lam"], "A": law["A"]}))
    for rc_l in (1.2, 2.0):
        out.append((f"rc = {rc_l:g} l", {"rc": rc_l * ell, "gap": GAP * rc_l * ell}))
    for factor in (0.1, 10.0):
        out.append((f"A x {factor:g}", {"A": c.A * factor}))
    return out


def tasks(profile):
    return [(name, Task(preset=profile.preset, seed=0, angle_deg=0.0, speed=SPEED, dt=DT,
                        changes=tuple(sorted(ch.items()))))
            for name, ch in law_variants(profile.preset)]


@dataclass(frozen=True)
class ContactVariant:
    """One contact law of the scan: its COR, the change from the defaults, the contact."""

    variant: str
    status: str | None
    cor: float | None
    delta_cor: float | None
    contact_duration: float | None
    x_c_minus_x_a: float | None
    energy_error: float | None
    message: str | None


def analyse(named_rows) -> list[ContactVariant]:
    base = next(r for n, r in named_rows if n == "defaults")
    out = []
    for name, r in named_rows:
        ok = r.get("status") == "ok" and r.get("separated")
        out.append(ContactVariant(
            name, r.get("status"), r.get("cor"),
            (r["cor"] - base["cor"]) if ok and base.get("cor") else None,
            r.get("contact_duration"),
            (r["x_c"] - r["x_a"]) if ok and r.get("x_a") is not None else None,
            r.get("energy_error"), r.get("error")))
    return out
