"""The tilt of the wall's surface under the disk: lattice, seed's formula and Johnson."""

from __future__ import annotations

import numpy as np

from .common import style


def analyse(fig2):
    out = {}
    for key, res in fig2.items():
        rows = []
        for a in res["curve"]:
            if a["tan_alpha_lattice"] is None or a["psi1"] == 0:
                continue
            lat, seed, john = a["tan_alpha_lattice"], a["tan_alpha_seed"], a["tan_alpha_johnson"]
            rows.append({"psi1": a["psi1"], "lattice": lat, "lattice_sd": a["tan_alpha_lattice_sd"],
                         "seed": seed, "johnson": john,
                         "lattice_over_seed": lat / seed if seed else None,
                         "lattice_over_johnson": lat / john if john else None})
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
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel(r"$\tan\alpha$ at maximum normal force")
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
