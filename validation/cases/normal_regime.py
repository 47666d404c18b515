"""The normal-impact regime: e(gamma = 0) against v0/c_wall (docs/conventions.md).

Its speeds run the same ``regime_samples`` lattices at every speed (those of section 1's
Psi1 = 0).  Section 1's normal controls run e(0) at speeds ``v0 cos(gamma)`` too, but each on
its own angle's lattices: where the two meet in speed, the meetings run each set of lattices at
the other's speed, so that a difference between them splits into the speed's part and the
lattices' part (:func:`meetings`, :func:`analyse_meetings`).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from latticeimpact.runs.sweep import Task, aggregate, outcome, sample_seed

from .. import html as H
from .. import stats
from .common import PAPER, psi_of, style


def tasks(profile):
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, 0.0, s),
                 angle_deg=0.0, speed=v, sample=s)
            for v in profile.regime_speeds for s in range(profile.regime_samples)]


def stiffness_tasks(profile):
    """e(0) against k_wall/k_disk at the paper's speed (the paper's ratio is 1e-2)."""
    return [Task(preset=profile.preset, seed=sample_seed(profile.sweep_seed, 0.0, s),
                 angle_deg=0.0, speed=PAPER["speed"], sample=s,
                 changes=(() if r == 1e-2 else (("wall_ratio", r),)))
            for r in profile.wall_ratios for s in range(profile.regime_samples)]


SETS = ("table", "control")
"""The two sets of lattices at a meeting: this section's, and one angle's normal controls."""


def meetings(profile, oblique, control):
    """Where this section's speeds meet section 1's normal controls (``oblique[i]``'s control
    is ``control[i]``): for each speed of the section inside the controls' range, the control
    speed nearest it (in log speed), and the tasks of the four cells, ``(lattices, speed)``
    for lattices and speed each of ``SETS``.  The controls of Psi1 = 0 are left out: their
    lattices are this section's."""
    table = tasks(profile)
    seeds = {t.seed for t in table}
    by_angle = {}
    for o, c in zip(oblique, control):
        by_angle.setdefault(o.angle_deg, []).append(c)
    by_angle = {a: cs for a, cs in by_angle.items() if not seeds & {c.seed for c in cs}}
    if not by_angle:
        return []
    speed = {a: cs[0].speed for a, cs in by_angle.items()}
    lo, hi = min(speed.values()), max(speed.values())
    out = []
    for u in profile.regime_speeds:
        if not lo <= u <= hi:
            continue
        a = min(speed, key=lambda a: abs(math.log(speed[a] / u)))
        own = [t for t in table if t.speed == u]
        out.append({"psi1": round(psi_of(a), 6), "speeds": {"table": u, "control": speed[a]},
                    "cells": {("table", "table"): own,
                              ("table", "control"): [replace(t, speed=speed[a]) for t in own],
                              ("control", "control"): by_angle[a],
                              ("control", "table"): [replace(c, speed=u)
                                                     for c in by_angle[a]]}})
    return out


def meeting_tasks(found):
    """The meetings' impacts beyond this section's table: each set of lattices at the other
    set's speed, and section 1's controls at their own, with the elastic disk as this
    section's (section 1 itself may run the rigid disk)."""
    return [t for m in found for k in (("table", "control"), ("control", "table"),
                                       ("control", "control"))
            for t in m["cells"][k]]


def analyse_meetings(found, rows_of):
    """Per meeting: each set's e(0) at both speeds, the speed's part (paired by lattice,
    e at the table's speed minus e at the control's) and the lattices' part (the table's
    lattices minus the control's, at each speed, independent samples)."""
    out = []
    for m in found:
        rows = {k: rows_of(ts) for k, ts in m["cells"].items()}
        cor = {k: [r["cor"] if outcome(r) == "valid" else None for r in rs]
               for k, rs in rows.items()}
        speed = {s: float(np.mean([r["v0_over_c_wall"] for r in rows[(s, s)]
                                   if r.get("v0_over_c_wall") is not None])) for s in SETS}
        sets = []
        for lat in SETS:
            paired = [a - b for a, b in zip(cor[(lat, "table")], cor[(lat, "control")])
                      if a is not None and b is not None]
            q = {"lattices": lat, "lattices_n": len(rows[(lat, lat)]),
                 "seeds": [t.seed for t in m["cells"][(lat, lat)]]}
            for at in SETS:
                q[f"cor_at_{at}"], q[f"sd_at_{at}"], q[f"se_at_{at}"], q[f"n_at_{at}"] = \
                    stats.mean_se(cor[(lat, at)])
            q["speed_part"], _, q["speed_part_se"], q["speed_part_n"] = stats.mean_se(paired)
            sets.append(q)
        lattice_part = {}
        for at in SETS:
            a, b = (next(q for q in sets if q["lattices"] == lat) for lat in SETS)
            d = (a[f"cor_at_{at}"] - b[f"cor_at_{at}"]
                 if a[f"cor_at_{at}"] is not None and b[f"cor_at_{at}"] is not None else None)
            ses = (a[f"se_at_{at}"], b[f"se_at_{at}"])
            lattice_part[at] = {"difference": d, "se": math.hypot(*ses) if d is not None and
                                None not in ses else None}
        out.append({"psi1": m["psi1"], "speed": m["speeds"], "v0_over_c_wall": speed,
                    "sets": sets, "lattice_part": lattice_part})
    return out


@dataclass(frozen=True)
class NormalRegime:
    """e(0) against the speed (``points``, one aggregate row per speed) and against
    k_wall/k_disk at the paper's speed (``stiffness``); where the speeds meet section 1's
    normal controls, the cross-runs (``meetings``, :func:`analyse_meetings`).  The speed at
    e(0) = 0.95 is :mod:`latticeimpact.runs.calibrate`'s."""

    points: list
    stiffness: list
    meetings: list = field(default_factory=list)
    shared_with_psi0: int = 0      # of its lattices, how many are section 1's at Psi1 = 0

    def to_dict(self):
        return asdict(self)


def analyse(rows, stiffness_rows, meeting_results=(), shared_with_psi0=0) -> NormalRegime:
    return NormalRegime(
        points=aggregate(rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                "contact_duration", "penetration_max", "wall_time_s"),
                         by="task_speed"),
        stiffness=aggregate(stiffness_rows, ("cor", "v0_over_c_wall", "k_wall_over_k_disk",
                                             "penetration_max", "contact_duration"),
                            by="k_wall_over_k_disk"),
        meetings=list(meeting_results), shared_with_psi0=shared_with_psi0)


BELOW = {"loc": "upper center", "bbox_to_anchor": (0.5, -0.16), "ncol": 1}
"""Each panel's legend below it, clear of its data and lines."""


def figure(res: NormalRegime, path, calibration=None, controls=None):
    """e(0) against v0/c_wall (and k_wall/k_disk); ``calibration = (v, (lo, hi))`` marks
    the calibrated speed and its interval.  With ``controls`` (section 1's normal controls:
    rows of ``psi1``, ``v0_over_c_wall``, ``cor``, ``cor_se``), a third panel below shows the
    slow end: this section's lattices, the controls', and the meetings' cross-runs."""
    plt = style()
    slow = bool(controls)
    fig = plt.figure(figsize=(8.8, 9.4 if slow else 4.6))
    grid = fig.add_gridspec(2 if slow else 1, 2)
    ax, ax_k = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    p = [a for a in res.points if a["cor"] is not None]
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_se"] or 0 for a in p], fmt="o-", ms=4,
                label="γ = 0, speed varied, mean ± se")
    if res.stiffness:
        q = [a for a in res.stiffness if a["cor"] is not None]
        ax.errorbar([a["v0_over_c_wall"] for a in q], [a["cor"] for a in q],
                    yerr=[a["cor_se"] or 0 for a in q], fmt="s--", ms=4,
                    label="$v_0$ = 0.1 c, $k_{wall}$ varied, mean ± se")
        ax_k.errorbar([a["k_wall_over_k_disk"] for a in q], [a["cor"] for a in q],
                      yerr=[a["cor_se"] or 0 for a in q], fmt="s-", ms=4,
                      label="γ = 0, $v_0$ = 0.1 c, mean ± se")
    ax_k.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    ax_k.axvline(1e-2, color="gray", lw=0.6, ls="--", label="paper's ratio")
    ratios = {a["k_wall_over_k_disk"] for a in res.stiffness if a["cor"] is not None} | {1e-2}
    if len(ratios) == 1:                   # one ratio (the smoke profile): a decade around it
        ax_k.set_xlim(min(ratios) / 3, min(ratios) * 3)
    ax_k.set_xscale("log")
    ax_k.set_xlabel(r"$k_{wall} / k_{disk}$")
    for a_ in (ax, ax_k):
        a_.set_ylabel(r"$e(\gamma = 0)$")
        a_.set_ylim(0, 1.05)
    ax_k.legend(**BELOW)
    ax.axhline(PAPER["e_normal"], color="gray", ls=":", label="paper's $e^\\alpha$ = 0.95")
    if calibration is not None:
        v, (lo, hi) = calibration
        ax.axvspan(lo, hi, color="C3", alpha=0.2, lw=0)
        ax.axvline(v, color="C3", lw=0.8, label=f"calibrated: $v_0/c_{{wall}}$ = {v:.3g}")
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.legend(**BELOW)
    if slow:
        _slow_panel(fig.add_subplot(grid[1, :]), res, controls, calibration)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def _slow_panel(ax, res, controls, calibration):
    """The slow end: this section's lattices (the same at every speed, blue) against section
    1's controls (each speed its own angle's lattices, green), and each meeting's cross-runs
    (open marks: a set of lattices at the other set's speed)."""
    c = [q for q in controls if q["cor"] is not None]
    vmin, vmax = min(q["v0_over_c_wall"] for q in c), max(q["v0_over_c_wall"] for q in c)
    p = [a for a in res.points if a["cor"] is not None
         and vmin / 1.5 <= a["v0_over_c_wall"] <= vmax * 1.5]
    n_table = max((a["count"] for a in p), default=0)
    ax.errorbar([a["v0_over_c_wall"] for a in p], [a["cor"] for a in p],
                yerr=[a["cor_se"] or 0 for a in p], fmt="o-", ms=5, color="C0",
                label=f"this section: the same {n_table} lattices at every speed, mean ± se")
    ax.errorbar([q["v0_over_c_wall"] for q in c], [q["cor"] for q in c],
                yerr=[q["cor_se"] or 0 for q in c], fmt="s-", ms=4, lw=0.8, color="C2",
                label="§1's normal controls: each speed its own angle's "
                      f"{max(q['n'] for q in c)} lattices, mean ± se")
    for k, m in enumerate(res.meetings):
        v = m["v0_over_c_wall"]
        for q, colour, mk in zip(m["sets"], ("C0", "C2"), ("o", "s")):
            other = "control" if q["lattices"] == "table" else "table"
            if q[f"cor_at_{other}"] is None:
                continue
            label = ("meeting: this section's lattices at the controls' speed"
                     if q["lattices"] == "table" else
                     "meeting: the controls' lattices at this section's speed")
            ax.errorbar([v[other]], [q[f"cor_at_{other}"]], yerr=[q[f"se_at_{other}"] or 0],
                        fmt=mk, ms=8, mfc="none", color=colour, mew=1.4,
                        label=None if k else label)
    ax.axhline(PAPER["e_normal"], color="gray", ls=":")
    if calibration is not None:
        v, (lo, hi) = calibration
        ax.axvspan(lo, hi, color="C3", alpha=0.2, lw=0)
        ax.axvline(v, color="C3", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel(r"$v_0 / c_{wall}$")
    ax.set_ylabel(r"$e(\gamma = 0)$")
    ax.set_title("the slow end")
    ax.legend(**dict(BELOW, ncol=2, bbox_to_anchor=(0.5, -0.14)))


# ---------------------------------------------------------------------------------------------
# the report's section


def section(r):
    nr = r["normal_regime"]
    c = r["calibrated"]
    return H.section(
        "normal", "3. Normal impacts: e(0) against the impact speed",
        H.figure("normal_regime.png", "Top left: mean e(0) ± se over "
                 f"{r['setup']['regime_samples']} lattices against v0/c_wall (circles), and "
                 "against k_wall/k_disk at v0 = 0.1 c (squares); the band marks the "
                 "calibrated speed and its 95 % interval. Top right: e(0) against "
                 "k_wall/k_disk. Bottom: the slow end, this section's lattices (blue circles, "
                 "the table) against §1's normal controls (green squares, each speed its own "
                 "angle's lattices); open marks: each set of lattices at the other's speed, "
                 "where they meet. Every bar is ± se of the mean."),
        H.table(nr.points, [
            H.col("v0/c_wall", "v0_over_c_wall", "impact speed over the wall's sound speed"),
            H.col_unc("e(0)", "cor", "cor_se", "mean ± se over the valid lattices"),
            H.col("sd", "cor_sd", "sd over the lattices", 2),
            H.col("n", "count", "valid lattices"),
            H.col("penetration (R)", "penetration_max", "deepest point of the disk below the "
                  "undeformed wall top, from its centre of mass (negative: never reached)", 3),
            H.col("contact (R/c)", "contact_duration", "contact duration")],
            caption=_lattices_caption(nr)),
        _slow_end(c, nr), meeting_table(nr, c))


def _lattices_caption(nr):
    n = max((q["total"] for q in nr.points), default=0)
    shared = ("" if not nr.shared_with_psi0 else " (§1's lattices at Ψ1 = 0)"
              if nr.shared_with_psi0 == n else f", {nr.shared_with_psi0} of them §1's "
              "lattices at Ψ1 = 0")
    return f"e(0) against the speed: the same {n} lattices at every speed{shared}"


def _signed(x, se):
    return "–" if x is None else f"{'+' if x >= 0 else '−'}{H.unc(abs(x), se)}"


MEETING = [
    H.col("lattices", "what", "which set of lattices"),
    H.col("n", "n", "valid lattices (at this section's speed / at the controls')"),
    H.col_unc("e(0) at this section's speed", "at_table", "at_table_se", "mean ± se; for "
              "the difference, this section's lattices − the controls', ± combined se"),
    H.col_unc("e(0) at the controls' speed", "at_control", "at_control_se", "likewise"),
    H.Col("speed's part", "e at this section's speed − e at the controls', paired by "
          "lattice, mean ± se", lambda q: _signed(q.get("speed"), q.get("speed_se"))
          if q.get("speed") is not None else "–")]


def meeting_table(nr, c):
    """Where the table meets section 1's controls in speed: the cross-runs, a table, and
    what splits a difference between the two (the speed, or the lattices)."""
    if not nr.meetings:
        return ""
    rows = [row for m in nr.meetings for row in _meeting_rows(m)]
    says = [_meeting_text(m) for m in nr.meetings]
    sds = [q[f"sd_at_{at}"] for m in nr.meetings for q in m["sets"] for at in ("table",
                                                                               "control")
           if q[f"sd_at_{at}"] is not None]
    n = c.normal_control
    spread = (f" At these speeds e(0) varies from lattice to lattice with sd "
              f"{H.num(min(sds), 2)}–{H.num(max(sds), 2)} ({H.num(n.sd[0], 2)} at the "
              "calibrated speed): the controls' e(0) against the speed carries that spread "
              "from one angle's lattices to the next, the table's does not."
              if sds and n.sd and n.sd[0] else "")
    return (
        "<p><b>Where the table meets §1's controls.</b> Both measure e(0) at normal incidence "
        "on the same preset, but on different lattices: the table runs the same lattices at "
        "every speed, while each control runs its own angle's lattices at v0 cos γ, so along "
        "the controls the lattices change with the speed. Where a speed of the table lies "
        "among the controls', both sets of lattices also ran at the other's speed, which "
        "splits their difference into the speed's part and the lattices' part. "
        + " ".join(says) + spread + "</p>"
        + H.table(rows, MEETING, caption="Each set of lattices at both speeds"))


def _meeting_rows(m):
    """The table's rows of one meeting: each set at both speeds, and their difference."""
    v, (t, k) = m["v0_over_c_wall"], m["sets"]
    head = f"v0/c_wall {v['table']:.4f}; the controls' {v['control']:.4f}"
    rows = []
    for q, what in ((t, "this section's"), (k, f"§1's controls of Ψ1 = {m['psi1']:g}")):
        rows.append({"what": f"{what} ({head})" if q is t else what,
                     "n": f"{q['n_at_table']} / {q['n_at_control']}",
                     "at_table": q["cor_at_table"], "at_table_se": q["se_at_table"],
                     "at_control": q["cor_at_control"],
                     "at_control_se": q["se_at_control"],
                     "speed": q["speed_part"], "speed_se": q["speed_part_se"]})
    lp = m["lattice_part"]
    rows.append({"what": "difference: this section's − the controls'", "n": "",
                 "at_table": lp["table"]["difference"], "at_table_se": lp["table"]["se"],
                 "at_control": lp["control"]["difference"],
                 "at_control_se": lp["control"]["se"]})
    return rows


def _meeting_text(m):
    """One meeting in words, and what splits its difference (made from its numbers)."""
    v, (t, k), lp = m["v0_over_c_wall"], m["sets"], m["lattice_part"]
    z_lat = [abs(d["difference"] / d["se"]) for d in lp.values()
             if d["difference"] is not None and d["se"]]
    z_speed = [abs(q["speed_part"] / q["speed_part_se"]) for q in (t, k)
               if q["speed_part"] is not None and q["speed_part_se"]]
    lat = max((abs(d["difference"]) for d in lp.values() if d["difference"] is not None),
              default=None)
    spd = max((abs(q["speed_part"]) for q in (t, k) if q["speed_part"] is not None),
              default=None)
    text = (f"At v0/c_wall = {v['table']:.4f} the table gives e(0) = "
            f"{H.unc(t['cor_at_table'], t['se_at_table'])} (n = {t['n_at_table']}); the "
            f"controls of Ψ1 = {m['psi1']:g}, at {v['control']:.4f}, give "
            f"{H.unc(k['cor_at_control'], k['se_at_control'])} (n = {k['n_at_control']}). "
            "Run at each other's speed, the table's lattices give "
            f"{H.unc(t['cor_at_control'], t['se_at_control'])} and the controls' "
            f"{H.unc(k['cor_at_table'], k['se_at_table'])}: the speed moves e(0) by "
            f"{_signed(t['speed_part'], t['speed_part_se'])} on the table's lattices and "
            f"{_signed(k['speed_part'], k['speed_part_se'])} on the controls' (paired), "
            f"while at one speed the two sets differ by "
            f"{_signed(lp['table']['difference'], lp['table']['se'])} and "
            f"{_signed(lp['control']['difference'], lp['control']['se'])}.")
    moves = bool(z_speed) and max(z_speed) >= 2
    if z_lat and max(z_lat) >= 2 and spd is not None and lat > 2 * spd:
        text += " <b>They differ by their lattices, not by their speeds.</b>"
    elif z_lat and max(z_lat) < 2:
        text += (" The two sets agree within their se" + (
            f"; the speed moves e(0) by at most {H.num(spd, 2)} between the two speeds."
            if moves else "."))
    elif z_lat:
        text += " Both the speed and the lattices move e(0) here."
    return text


def _slow_end(c, nr=None):
    """What the normal controls of section 1 say about slow normal impacts (and, with the
    section's ``nr``, whether its fixed lattices put the controls' peak elsewhere)."""
    n = c.normal_control
    if len(n.psi1) < 2:
        return ""
    slow = len(n.psi1) - 1
    v_slow = c.v0_over_c_wall / math.sqrt(1 + n.psi1[slow] ** 2)
    text = (f"<p>The slow end, from the normal controls of §1 (the same lattices at v0 cos γ): "
            f"at the calibrated v0/c_wall = {c.v0_over_c_wall:.4f}, e(0) = "
            f"{H.unc(n.mean[0], n.se[0])} (sd {H.num(n.sd[0], 2)}); at v0/c_wall = "
            f"{v_slow:.4f} (Ψ1 = {n.psi1[slow]:g}), e(0) = {H.unc(n.mean[slow], n.se[slow])} "
            f"(sd {H.num(n.sd[slow], 2)}, n = {n.n[slow]}). A slower normal impact is "
            f"{'not ' if n.mean[slow] <= n.mean[0] else ''}more elastic here.")
    top = int(np.argmax(n.mean))
    if 0 < top < slow and n.mean[top] > PAPER["e_normal"] > n.mean[slow]:
        speeds = [c.v0_over_c_wall / math.sqrt(1 + p**2) for p in n.psi1]
        k = next(k for k in range(top, slow) if n.mean[k + 1] < PAPER["e_normal"])
        w = (n.mean[k] - PAPER["e_normal"]) / (n.mean[k] - n.mean[k + 1])
        cross = math.exp((1 - w) * math.log(speeds[k]) + w * math.log(speeds[k + 1]))
        text += (f" e(0) is not monotone in the speed: it peaks at "
                 f"{H.unc(n.mean[top], n.se[top])} near v0/c_wall = {speeds[top]:.4f} and "
                 f"falls through 0.95 again near v0/c_wall ≈ {cross:.4f} (interpolated), so "
                 "the calibration has a second, slow root; §2 measures the claims there too "
                 "(the paper profile).")
        later = [m for m in (nr.meetings if nr is not None else [])
                 if m["v0_over_c_wall"]["table"] < speeds[top]
                 and (m["sets"][0]["cor_at_table"] or 0) > n.mean[top]]
        if later:
            m = min(later, key=lambda m: m["v0_over_c_wall"]["table"])
            t = m["sets"][0]
            text += (f" On the table's fixed lattices, though, e(0) is still "
                     f"{H.unc(t['cor_at_table'], t['se_at_table'])} at v0/c_wall = "
                     f"{m['v0_over_c_wall']['table']:.4f}, slower than that peak and above it: "
                     "where the controls' e(0) peaks, and where it crosses 0.95, depend on "
                     "which lattices sit at which speed (below).")
    rot, wall, span = c.control_rotation, c.control_wall, c.control_contact
    if len(rot.psi1) == len(n.psi1) and len(wall.psi1) == len(n.psi1) == len(span.psi1):
        text += (f" Where the energy goes: the disk leaves spinning with "
                 f"{H.unc(rot.mean[0], rot.se[0])} of the initial energy at the calibrated "
                 f"speed and {H.unc(rot.mean[slow], rot.se[slow])} at the slowest, while the "
                 f"wall keeps {H.unc(wall.mean[0], wall.se[0])} and "
                 f"{H.unc(wall.mean[slow], wall.se[slow])}; the contact spans "
                 f"{H.num(span.mean[0], 2)} R and {H.num(span.mean[slow], 2)} R.")
        if rot.mean[slow] > rot.mean[0] and span.mean[slow] < span.mean[0]:
            text += (" The slower disk rests on fewer surface particles and rocks off them: "
                     "its normal impact spins it, and that energy is missing from e.")
    return text + "</p>"
