"""Seed Fig. 4: mu against Psi1, with the fit of the seed's Eq. (2) for zeta and eta*rho."""

from __future__ import annotations

import numpy as np

from fem_reference import theory as th

from .common import PAPER, style


def analyse(fig2):
    """Fit Eq. (2) to the mean mu(Psi1) of each speed (Psi1 > 0, weighted by the sd)."""
    out = {}
    for key, res in fig2.items():
        c = [a for a in res["curve"] if a["psi1"] > 0 and a["mu"] is not None
             and a["cor"] is not None]
        entry = {"speed": res["speed"], "points": len(c)}
        if len(c) >= 3:
            psi = np.array([a["psi1"] for a in c])
            mu = np.array([a["mu"] for a in c])
            sd = np.array([a["mu_sd"] or np.nan for a in c])
            cor = np.array([a["cor"] for a in c])
            weights = None if np.isnan(sd).any() or (sd <= 0).any() else sd
            try:
                popt, perr, _ = th.fit_mu_toy(psi, mu, cor, res["speed"], weights)
                entry.update(zeta=float(popt[0]), zeta_err=float(perr[0]),
                             eta_rho=float(popt[1]), eta_rho_err=float(perr[1]),
                             rms_residual=float(np.sqrt(np.mean(
                                 (th.mu_toy(psi, *popt, cor, res["speed"]) - mu) ** 2))))
            except (RuntimeError, ValueError) as exc:     # no convergence: say so
                entry["fit_error"] = str(exc)
        entry.update(paper_zeta=PAPER["zeta"], paper_eta_rho=PAPER["eta_rho"])
        out[key] = entry
    return out


def figure(fig2, fit, path):
    plt = style()
    fig, ax = plt.subplots()
    for key, res in fig2.items():
        c = [a for a in res["curve"] if a["mu"] is not None]
        psi = np.array([a["psi1"] for a in c])
        line = ax.errorbar(psi, [a["mu"] for a in c], yerr=[a["mu_sd"] or 0 for a in c],
                           fmt="o", ms=4,
                           label=f"lattice, $v_0/c_{{wall}}$ = {res['v0_over_c_wall']:.2g}")
        f = fit[key]
        if "zeta" in f:
            x = np.linspace(max(psi.min(), 1e-3), psi.max(), 200)
            cor = np.interp(x, psi, [a["cor"] for a in c])
            ax.plot(x, th.mu_toy(x, f["zeta"], f["eta_rho"], cor, res["speed"]), "-",
                    color=line[0].get_color(), lw=1,
                    label=fr"Eq. (2) fit: $\zeta$={f['zeta']:.3g}, $\eta\rho$={f['eta_rho']:.3g}")
    ax.set_xlabel(r"$\Psi_1 = \tan\gamma$")
    ax.set_ylabel(r"$\mu = |J_t| / |J_n|$")
    ax.legend()
    fig.savefig(path)
    plt.close(fig)
