"""The paper's Fig. 2: the COR against Psi1 = tan(gamma), with the paper's Eq. (1).

Eq. (1) is evaluated with the measured mean mu, x_a and x_c at each angle, ``e^alpha`` = the
measured normal-impact COR, and a Poisson ratio ``nu``.  Two tilts: the paper's formula as
printed, and Johnson's sliding-cylinder tilt in plane stress (``beta = (1 - nu)/2``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from fem_reference import theory as th

from latticeimpact.model.scene import EDGE_MARGIN_MIN
from latticeimpact.runs.sweep import aggregate

from .. import html as H
from .common import psi_of

FIELDS = ("cor", "mu", "x_a", "x_c", "tan_alpha_lattice", "tan_alpha_chord",
          "contact_duration", "penetration_max",
          "normal_force_max", "wall_time_s")


@dataclass(frozen=True)
class SpeedCurve:
    """One speed's e(Psi1): the aggregate rows (``curve``, with ``psi1`` and Eq. (1) under
    both tilts), the normal-impact e(0), and the nu that Eq. (1) was given."""

    speed: float
    e_normal: float | None
    curve: list
    nu: float
    nu_source: str
    v0_over_c_wall: float | None

    def to_dict(self):
        return asdict(self)


def analyse(rows, speed, nu, nu_source) -> SpeedCurve:
    """The aggregated curve at ``speed`` and Eq. (1) with both tilts (the verdicts on the
    curve are in :mod:`validation.stats`)."""
    agg = aggregate(rows, FIELDS)
    for entry in agg:
        entry["psi1"] = psi_of(entry["task_angle_deg"])
    e0 = next((a["cor"] for a in agg if a["task_angle_deg"] == 0.0), None)
    for entry in agg:
        ok = e0 is not None and entry["mu"] is not None and entry["x_a"] is not None
        for name, tilt in (("paper", th.tan_alpha_paper), ("johnson", _johnson)):
            if ok:
                t = float(tilt(entry["x_a"], entry["x_c"], entry["mu"], nu))
                entry[f"tan_alpha_{name}"] = t
                entry[f"eq1_{name}"] = float(th.cor_paper(entry["psi1"], e0, entry["mu"], t))
            else:
                entry[f"tan_alpha_{name}"] = entry[f"eq1_{name}"] = None
    return SpeedCurve(speed, e0, agg, nu, nu_source, _mean_field(rows, "v0_over_c_wall"))


def _johnson(x_a, x_c, mu, nu):
    return th.tan_alpha_johnson(x_a, x_c, mu, th.beta_plane_stress(nu))


def _mean_field(rows, name):
    vals = [r[name] for r in rows if r.get(name) is not None]
    return float(np.mean(vals)) if vals else None


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
    lit = r["literal"]
    rows = lit.curve
    return H.section(
        "literal", "6. The literal reading: v0 = 0.1 c",
        f"<p>Read literally, the paper's v0 = 0.1 c is v0/c_wall = {lit.v0_over_c_wall:.2f}: "
        "sonic for the wall. The disk drives the wall's surface past its fixed bottom row, the "
        "contact lasts long enough for the disk to slide to the 8R wall's fixed sides, and one "
        "impact is chaotic (round-off alone changes it). That is not the paper's regime.</p>",
        H.table(rows, [
            H.col("Ψ1", "psi1", "tan γ"),
            H.col_unc("e", "cor", "cor_se", "mean ± se over the valid impacts"),
            H.col("n", "count", "valid impacts"), H.col("of", "total", "impacts run"),
            H.col("edge-limited", "edge_limited", f"contact within {EDGE_MARGIN_MIN:g} R of "
                  "the wall's fixed sides: left out"),
            H.col("slid off", "slid_off", "the disk left the wall sideways: no COR"),
            H.col("penetration (R)", "penetration_max", "deepest point below the wall top", 3)
        ]))
