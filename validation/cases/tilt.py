"""The tilt of the wall's surface under the disk: lattice, seed's formula and Johnson."""

from __future__ import annotations

import numpy as np

from fem_reference.contact import solve_tilt

from .common import style


def _fem(load, mu, nu):
    """FEM tilt on the seed's wall at the lattice's normal load (in E_wall R) and mu."""
    try:
        r = solve_tilt(nu, mu, load=load, block="seed")
    except ValueError as exc:               # e.g. a load too large for a small-strain contact
        return {"fem_error": str(exc)}
    return {"fem_linear": r.tan_alpha_linear, "fem_geometric": r.tan_alpha_geometric,
            "fem_contact_length": r.contact_length, "fem_load": load}


def analyse(fig2, E_wall):
    """Per angle: the lattice's tilt at maximum normal force, the FEM's at the same load, mu
    and nu (on the seed's wall), Johnson's and the seed formula's at the lattice's contact."""
    out = {}
    for key, res in fig2.items():
        rows = []
        for a in res["curve"]:
            if a["tan_alpha_lattice"] is None or a["psi1"] == 0:
                continue
            lat, seed, john = a["tan_alpha_lattice"], a["tan_alpha_seed"], a["tan_alpha_johnson"]
            row = {"psi1": a["psi1"], "lattice": lat, "lattice_sd": a["tan_alpha_lattice_sd"],
                   "seed": seed, "johnson": john,
                   "lattice_contact_length": a["x_c"] - a["x_a"],
                   "lattice_over_seed": lat / seed if seed else None,
                   "lattice_over_johnson": lat / john if john else None}
            if a.get("normal_force_max") is not None:
                row.update(_fem(a["normal_force_max"] / E_wall, a["mu"], res["nu"]))
                fem = row.get("fem_linear")
                row["lattice_over_fem"] = lat / fem if fem else None
            rows.append(row)
        out[key] = {"speed": res["speed"], "nu": res["nu"], "nu_source": res["nu_source"],
                    "points": rows}
    return out


def figure(tilt, fig2, path):
    plt = style()
    fig, ax = plt.subplots()
    for key, t in tilt.items():
        p = t["points"]
        if not p:
            continue
        psi = [q["psi1"] for q in p]
        line = ax.errorbar(psi, [q["lattice"] for q in p], yerr=[q["lattice_sd"] or 0 for q in p],
                           fmt="o", ms=4,
                           label=f"lattice, $v_0/c_{{wall}}$ = {fig2[key]['v0_over_c_wall']:.2g}")
        col = line[0].get_color()
        ax.plot(psi, [q["seed"] for q in p], "-", color=col, lw=1, label="seed formula")
        ax.plot(psi, [q["johnson"] for q in p], "--", color=col, lw=1, label="Johnson")
        fem = [(q["psi1"], q["fem_linear"]) for q in p if q.get("fem_linear") is not None]
        if fem:
            x, y = np.array(fem).T
            ax.plot(x, y, "^", color=col, mfc="none", ms=6, label="FEM (seed wall), same load")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel(r"$\tan\alpha$ at maximum normal force")
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
