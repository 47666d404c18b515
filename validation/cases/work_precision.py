"""Speed against error: COR and energy errors against wall time for each integrator.

Each run is compared with a reference run (PEFRL at a small dt) of the same scene.  The
default dt of an integrator is the largest tested dt whose COR error is below 1e-4.
"""

from __future__ import annotations

import numpy as np

from latticeimpact import Numerics, preset, run_impact
from latticeimpact.sweep import Task

from .common import style

INTEGRATORS = ("verlet", "forest-ruth", "pefrl", "yoshida6")
COR_TOLERANCE = 1e-4
FIT_POINTS = 3             # the order is fitted on the largest stable dts: smaller ones reach
#                            the round-off floor (~1e-11 of KE0 over 1e5 steps)


def _task(profile, integrator, dt):
    return Task(preset=profile.wp_preset, seed=0, angle_deg=profile.wp_angle,
                integrator=integrator, dt=dt)


def tasks(profile):
    out = [_task(profile, "pefrl", profile.wp_reference_dt)]
    out += [_task(profile, i, dt) for i in INTEGRATORS for dt in profile.wp_dts]
    return out


def analyse(profile, rows):
    by_key = {r["key"]: r for r in rows}
    ref = by_key[_task(profile, "pefrl", profile.wp_reference_dt).key]
    out = {"preset": profile.wp_preset, "angle_deg": profile.wp_angle,
           "reference": {"integrator": "pefrl", "dt": profile.wp_reference_dt,
                         "cor": ref.get("cor"), "energy_error": ref.get("energy_error")},
           "cor_tolerance": COR_TOLERANCE, "integrators": {}}
    for name in INTEGRATORS:
        pts = []
        for dt in profile.wp_dts:
            r = by_key[_task(profile, name, dt).key]
            if r["status"] != "ok" or not r["separated"]:
                pts.append({"dt": dt, "status": r["status"] if r["status"] != "ok" else "capped"})
                continue
            pts.append({"dt": dt, "status": "ok", "wall_time_s": r["wall_time_s"],
                        "energy_error": r["energy_error"],
                        "cor_error": abs(r["cor"] - ref["cor"]) if ref.get("cor") else None})
        good = sorted((p for p in pts if p["status"] == "ok"), key=lambda p: -p["dt"])[:FIT_POINTS]
        order = (float(np.polyfit(np.log([p["dt"] for p in good]),
                                  np.log([p["energy_error"] for p in good]), 1)[0])
                 if len(good) >= 3 else None)
        within = [p["dt"] for p in pts if p["status"] == "ok" and p["cor_error"] is not None
                  and p["cor_error"] < COR_TOLERANCE]
        out["integrators"][name] = {"points": pts, "energy_order": order,
                                    "largest_dt_within_tolerance": max(within) if within else None}
    return out


def energy_histories(profile, dt=2e-3):
    """Energy error over time of one run per integrator (not stored: seconds on tiny)."""
    scene = preset(profile.wp_preset, seed=0, angle_deg=profile.wp_angle)
    out = {}
    for name in INTEGRATORS:
        r = run_impact(scene, Numerics(integrator=name, dt=dt))
        e = r.history["e_total"]
        ke0 = 0.5 * scene.disk.n * scene.impact.speed**2
        out[name] = (r.history["t"], np.abs(e - e[0]) / ke0)
    return out


def figure(res, path):
    plt = style()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for name, d in res["integrators"].items():
        ok = [p for p in d["points"] if p["status"] == "ok"]
        t = [p["wall_time_s"] for p in ok]
        order = f" (order {d['energy_order']:.2f})" if d["energy_order"] else ""
        axes[0].loglog(t, [max(p["cor_error"], 1e-16) for p in ok], "o-", ms=4, label=name)
        axes[1].loglog(t, [max(p["energy_error"], 1e-16) for p in ok], "o-", ms=4,
                       label=name + order)
    axes[0].axhline(res["cor_tolerance"], color="gray", ls=":", label="COR tolerance")
    axes[0].set_ylabel("|e - e_ref|")
    axes[1].set_ylabel(r"max$|E - E_0|$ / KE$_0$")
    for ax in axes:
        ax.set_xlabel("wall time per impact (s)")
        ax.legend()
    fig.suptitle(f"work-precision, preset {res['preset']}, $\\gamma$ = {res['angle_deg']:g}°",
                 fontsize=10)
    fig.savefig(path)
    plt.close(fig)


def history_figure(hist, path):
    plt = style()
    fig, ax = plt.subplots()
    for name, (t, err) in hist.items():
        ax.semilogy(t, np.maximum(err, 1e-17), lw=0.8, label=name)
    ax.set_xlabel("t (R/c)")
    ax.set_ylabel(r"$|E(t) - E_0|$ / KE$_0$")
    ax.set_title(r"energy error over one impact, $\Delta t$ = 2e-3 R/c", fontsize=10)
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
