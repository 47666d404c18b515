"""The tilt of the wall's surface under the disk: lattice, FEM, seed's formula and Johnson.

Like is compared with like: the lattice's chord between its contact ends with the FEM's chord,
and the lattice's least-squares line with the FEM's least-squares line over its contact nodes.
Loads cross between the two by the wall lattice's 2D Young's modulus (:func:`fem_load`).
"""

from __future__ import annotations

import numpy as np

from fem_reference.contact import solve_tilt

from .common import style


def fem_load(force, E_wall):
    """A lattice normal force (m c^2 / R) as an FEM load per unit thickness (E R)."""
    return force / E_wall


def _fem(load, mu, nu):
    """FEM tilt on the seed's wall at the lattice's normal load (in E_wall R) and mu."""
    try:
        r = solve_tilt(nu, mu, load=load, block="seed")
    except ValueError as exc:               # e.g. a load too large for a small-strain contact
        return {"fem_error": str(exc)}
    return {"fem_linear": r.tan_alpha_linear, "fem_geometric": r.tan_alpha_geometric,
            "fem_fit": r.tan_alpha_fit_linear, "fem_contact_length": r.contact_length,
            "fem_load": load}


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
                   "lattice_chord": a["tan_alpha_chord"],
                   "lattice_chord_sd": a["tan_alpha_chord_sd"],
                   "seed": seed, "johnson": john,
                   "lattice_contact_length": a["x_c"] - a["x_a"],
                   "lattice_over_seed": lat / seed if seed else None,
                   "lattice_over_johnson": lat / john if john else None}
            if a.get("normal_force_max") is not None:
                row.update(_fem(fem_load(a["normal_force_max"], E_wall), a["mu"], res["nu"]))
                fem = row.get("fem_linear")
                chord = row["lattice_chord"]
                row["lattice_over_fem"] = chord / fem if fem and chord is not None else None
            rows.append(row)
        out[key] = {"speed": res["speed"], "nu": res["nu"], "nu_source": res["nu_source"],
                    "points": rows}
    return out


def figure(tilt, fig2, path):
    plt = style()
    fig, ax = plt.subplots()
    first = True
    for key, t in tilt.items():
        p = t["points"]
        if not p:
            continue
        psi = [q["psi1"] for q in p]
        line = ax.errorbar(psi, [q["lattice"] for q in p], yerr=[q["lattice_sd"] or 0 for q in p],
                           fmt="o", ms=4,
                           label=f"lattice, $v_0/c_{{wall}}$ = {fig2[key]['v0_over_c_wall']:.2g}")
        col = line[0].get_color()
        ax.plot(psi, [q["seed"] for q in p], "-", color=col, lw=1,
                label="seed formula" if first else None)
        ax.plot(psi, [q["johnson"] for q in p], "--", color=col, lw=1,
                label="Johnson" if first else None)
        fem = [(q["psi1"], q["fem_linear"]) for q in p if q.get("fem_linear") is not None]
        if fem:
            x, y = np.array(fem).T
            ax.plot(x, y, "^", color=col, mfc="none", ms=6,
                    label="FEM (seed wall), same load" if first else None)
        first = False
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel(r"$\tan\alpha$ at maximum normal force")
    ax.legend()
    fig.savefig(path)
    plt.close(fig)


def quasi_static(preset_name, E_wall, nu, seeds, load=0.3, mus=(0.3, 0.6)):
    """The wall lattice pressed by a sliding rigid circle, solved statically with the FEM's
    active-set method on the lattice's own stiffness, against the FEM (same nu2D, E2D, load)
    and the theory.  Each seed's tilt at mu > 0 is paired with its own tilt at mu = 0, which
    removes the disorder offset of that lattice."""
    from fem_reference import theory as th
    from latticeimpact.statics import lattice_tilt
    from latticeimpact import preset
    from latticeimpact.lattice import rect_lattice

    scene = preset(preset_name)
    w = scene.wall
    out = []
    for mu in mus:
        paired, paired_fit, lengths = [], [], []
        for seed in range(seeds):
            lat = rect_lattice(w.n, w.width, w.height, seed, w.min_distance)
            force = load * E_wall                    # the inverse of fem_load
            slide = lattice_tilt(lat, w.material.ka, mu, force)
            still = lattice_tilt(lat, w.material.ka, 0.0, force)
            paired.append(slide.tan_alpha - still.tan_alpha)
            paired_fit.append(slide.tan_alpha_fit - still.tan_alpha_fit)
            lengths.append(slide.contact_length)
        fem = solve_tilt(nu, mu, load=load, block="seed")
        mean, sd = float(np.mean(paired)), float(np.std(paired, ddof=1))
        out.append({
            "mu": mu, "load_over_E_R": load, "seeds": seeds,
            "lattice": mean, "lattice_sd": sd, "lattice_se": sd / np.sqrt(seeds),
            "lattice_fit": float(np.mean(paired_fit)),
            "lattice_fit_se": float(np.std(paired_fit, ddof=1) / np.sqrt(seeds)),
            "fem_linear": fem.tan_alpha_linear, "fem_geometric": fem.tan_alpha_geometric,
            "fem_fit": fem.tan_alpha_fit_linear,
            "johnson": fem.tan_alpha_johnson,
            "seed_formula": float(th.tan_alpha_seed(fem.x_a, fem.x_c, mu, nu)),
            "lattice_over_fem": mean / fem.tan_alpha_linear,
            "lattice_contact_length": float(np.mean(lengths)),
            "fem_contact_length": fem.contact_length,
        })
    return out
