"""Seed Fig. 2: the COR against Psi1 = tan(gamma), with the seed's Eq. (1).

Eq. (1) is evaluated with the measured mean mu, x_a and x_c at each angle, ``e^alpha`` = the
measured normal-impact COR, and a Poisson ratio ``nu``.  Two tilts: the seed's formula as
printed, and Johnson's sliding-cylinder tilt in plane stress (``beta = (1 - nu)/2``).
"""

from __future__ import annotations

import numpy as np

from fem_reference import theory as th

from latticeimpact.sweep import aggregate

from .common import PAPER, psi_of, style

FIELDS = ("cor", "mu", "x_a", "x_c", "tan_alpha_lattice", "tan_alpha_chord",
          "contact_duration", "penetration_max",
          "normal_force_max", "wall_time_s")


def analyse(rows_by_speed, nu, nu_source):
    """Per speed: the aggregated curve, Eq. (1) with both tilts, and the peak."""
    out = {}
    for speed, rows in rows_by_speed.items():
        agg = aggregate(rows, FIELDS)
        for entry in agg:
            entry["psi1"] = psi_of(entry["task_angle_deg"])
        e0 = next((a["cor"] for a in agg if a["task_angle_deg"] == 0.0), None)
        for entry in agg:
            ok = e0 is not None and entry["mu"] is not None and entry["x_a"] is not None
            for name, tilt in (("seed", th.tan_alpha_seed), ("johnson", _johnson)):
                if ok:
                    t = float(tilt(entry["x_a"], entry["x_c"], entry["mu"], nu))
                    entry[f"tan_alpha_{name}"] = t
                    entry[f"eq1_{name}"] = float(th.cor_seed(entry["psi1"], e0, entry["mu"], t))
                else:
                    entry[f"tan_alpha_{name}"] = entry[f"eq1_{name}"] = None
        means = [(a["psi1"], a["cor"], a["cor_sd"]) for a in agg if a["cor"] is not None]
        peak = max(means, key=lambda m: m[1]) if means else (None, None, None)
        out[str(speed)] = {
            "speed": speed, "e_normal": e0, "curve": agg, "nu": nu, "nu_source": nu_source,
            "peak_psi1": peak[0], "peak_cor": peak[1], "peak_cor_sd": peak[2],
            "exceeds_one": bool(any(m[1] > 1.0 for m in means)),
            "v0_over_c_wall": _mean_field(rows, "v0_over_c_wall"),
        }
    return out


def _johnson(x_a, x_c, mu, nu):
    return th.tan_alpha_johnson(x_a, x_c, mu, th.beta_plane_stress(nu))


def _mean_field(rows, name):
    vals = [r[name] for r in rows if r.get(name) is not None]
    return float(np.mean(vals)) if vals else None


def figure(result, path):
    plt = style()
    fig, ax = plt.subplots()
    markers = iter("osd^v")
    for key, res in result.items():
        c = [a for a in res["curve"] if a["cor"] is not None]
        psi = np.array([a["psi1"] for a in c])
        mean = np.array([a["cor"] for a in c])
        sd = np.array([a["cor_sd"] or 0.0 for a in c])
        label = f"lattice, $v_0/c_{{wall}}$ = {res['v0_over_c_wall']:.2g}"
        line = ax.errorbar(psi, mean, yerr=sd, fmt=next(markers), ms=4, label=label)
        for name, ls in (("seed", "-"), ("johnson", "--")):
            eq = [(a["psi1"], a[f"eq1_{name}"]) for a in c if a[f"eq1_{name}"] is not None]
            if eq:
                x, y = np.array(eq).T
                ax.plot(x, y, ls, color=line[0].get_color(), lw=1,
                        label=f"Eq. (1), {name} tilt" if key == next(iter(result)) else None)
    ax.axhline(1.0, color="k", lw=0.6)
    ax.axvline(PAPER["psi_peak"], color="gray", lw=0.6, ls=":", label="paper's peak")
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel("coefficient of normal restitution $e$")
    ax.set_ylim(bottom=0)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
