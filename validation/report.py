"""``python -m validation.report [--profile quick|paper] [--out DIR]``: the validation report.

Runs (or reuses, from ``DIR/store``) every impact the report needs, compares the lattice with
the theory and the paper, and writes ``DIR/index.html`` with its PNG figures and
``DIR/report.json`` with every number.  Each case of :mod:`validation.cases` computes a typed
result and renders its own section (``section(results)``); this module only gathers the
tasks, orders the sections (:data:`SECTIONS`), writes the summary of the verdicts
(:mod:`validation.claims`), the figures' files and ``report.json``.
"""

from __future__ import annotations

from latticeimpact.cli import interrupt

interrupt.install(__name__)     # Ctrl-C from here on, the imports below too: one line, 130

import dataclasses
import html
import json
import logging
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from latticeimpact.cli.options import OneLineParser
from latticeimpact.interop.io import check_writable
from latticeimpact.model.scene import preset
from latticeimpact.runs.bench import run_metadata
from latticeimpact.runs.sweep import (ClusterError, Store, connect, map_jobs, run_tasks,
                                      shared_pool)

from . import claims as C
from . import html as H
from .cases import (anatomy, calibrated, continuum, contact_law, elastic, hard_cases,
                    normal_regime, refinement, rigid, paper_fig2, setup, slow_root, tilt, twin,
                    variants, work_precision)
from .cases.common import PAPER, angle_tasks
from .kept import Kept
from .profiles import profile as get_profile

log = logging.getLogger("validation.report")


# ---------------------------------------------------------------------------------------------
# sections: each takes the results and returns (anchor, title, html)


def _header(r):
    c, s = r["calibrated"], r["setup"]
    groups, (width, height) = s["dimensionless_groups"], s["wall_size"]
    batch = r["timing"]["first_batch"]
    reused = (f" (this run's, resumed: {batch['reused']} of the {batch['distinct']} lattice "
              "impacts it began with were read from the store, and so were any FEM impacts "
              "and solves kept there)" if batch["reused"] else "")
    return (f"<p>Profile <b>{r['profile']}</b>, commit <code>{r['commit']}</code>, "
            f"{r['wall_time_s']:.0f} s on {s['machine']['cpus']} cores{reused}. Preset "
            f"<b>{s['preset']}</b>: a {groups['n_disk']}-particle random-lattice disk on a "
            f"{groups['n_wall']}-particle wall {width:g}R × {height:g}R, sides and bottom fixed "
            "(Kuninaka &amp; Hayakawa, arXiv:cond-mat/0310094).</p>"
            f'<p class="note"><b>Regime.</b> The impact speed is <b>calibrated</b> on the '
            f"paper's one number for its regime, the normal-impact COR e(0) = 0.95: "
            f"v0/c_wall = {c.v0_over_c_wall:.4f} (95 % interval {c.ci[0]:.4f}–{c.ci[1]:.4f}), "
            f"v0 = {c.speed:.5f} c. Nothing else is adjusted; every other claim below is a "
            "prediction at that speed.</p>")


def _summary(r):
    cols = [H.Col("claim", "the paper's claim", lambda q: q["claim"]),
            H.Col("paper", "what the paper reports", lambda q: q["paper"]),
            H.Col("measured", "this report's measurement and its test",
                  lambda q: f'{q["measured"]} (<a href="#{q["section"]}">§</a>)'),
            H.Col("verdict", "reproduced, not reproduced, untestable (too few samples for "
                  "the test, or no test possible), not run (in this profile), or calibrated "
                  "(used to fix the speed)",
                  lambda q: H.verdict(q["verdict"]) + (
                      f' <span class="legend">(decided by <code>--profile '
                      f'{q["decided_by"]}</code>)</span>' if q["decided_by"] else ""))]
    return (f'<p class="note">{html.escape(C.profile_note(r["profile"], r["claims"]))}</p>'
            + H.table(r["claims"], cols).replace("<table>", '<table class="summary">', 1))


# the study's two tables (section 2): each variant's set-up, and the claims at its speed


SECTIONS = (calibrated.section, variants.section, normal_regime.section, elastic.section,
            tilt.section, paper_fig2.section, work_precision.section, rigid.section,
            continuum.section, setup.section)
"""The page's sections, in order: each case renders its own from the results (``(anchor,
title, html)``); the set-up section is the report's own."""


# ---------------------------------------------------------------------------------------------


def section_tasks(prof):
    """Every section's impacts, ``{section: tasks}``, and the parts the analysis needs:
    ``(oblique, control, hard, contact_scan, paired, meet, refined, slow)``.  Section 1's
    oblique impacts and controls run with the rigid disk, its first ``prof.cal.pairs``
    lattices per angle with the elastic disk too (the check, in section 8); ``oblique`` and
    ``control`` are the elastic disk's tasks, which :func:`_section_one` runs only where the
    check keeps the elastic disk."""
    oblique, control = calibrated.tasks(prof)
    hard, contact_scan = hard_cases.scenarios(prof.hard_preset), contact_law.tasks(prof)
    literal = [t for v in prof.speeds for t in angle_tasks(prof, v)]
    paired = rigid.elastic_tasks(prof, calibrated.pairs(prof, oblique), literal)
    meet = normal_regime.meetings(prof, oblique, control)
    refined = refinement.tasks(prof)
    slow = refinement.tasks(prof, slow_root.fixed_speeds(prof)) if refined else {}
    return {"calibrated": [rigid.rigid_twin(t) for t in oblique + control], "literal": literal,
            "rigid disk": [t for ts in paired.values() for t in ts] + [
                rigid.rigid_twin(t) for ts in paired.values() for t in ts],
            "normal_regime": normal_regime.tasks(prof) + normal_regime.stiffness_tasks(prof)
            + normal_regime.meeting_tasks(meet),
            "work_precision": work_precision.tasks(prof),
            "hard_cases": [t for _, t in hard], "contact_law": [t for _, t in contact_scan],
            "continuum": refinement.all_tasks(refined),
            "continuum, slow root": refinement.all_tasks(slow),
            }, (oblique, control, hard, contact_scan, paired, meet, refined, slow)


def _announce(name, everything, store):
    """The run's first line: the impacts the sections ask for, how many of them are the same
    impact asked for twice (run once), how many the store already holds, and how many are left
    to run: the count the progress bar then shows, as run_tasks counts it."""
    distinct = {t.key for t in everything}
    stored = distinct & set(store.load())
    shared = len(everything) - len(distinct)
    return (f"report ({name}): {len(everything)} impacts in the sections, {shared} of them "
            f"repeats (the same impact asked for twice, run once): {len(distinct)} distinct, "
            f"{len(stored)} reused from {store.directory}, {len(distinct) - len(stored)} to run "
            "(the numba kernels compile on the first run only)")


def build(profile_name="quick", out_dir="report", workers=None, progress=True,
          variant_max_samples=None, scheduler=None):
    """Write the validation report: ``index.html``, its figures and ``report.json``.

    Parameters
    ----------
    profile_name : ``quick``, ``paper`` or ``smoke`` (:mod:`validation.profiles`)
    out_dir : the folder; its ``store`` keeps every impact, FEM impact and solve for a rerun
    workers : local processes for the impacts (None: one per core)
    progress : progress bars and stage lines on stderr
    variant_max_samples : overrides the profile's cap on the study's lattices per angle
    scheduler : a Dask scheduler's address or a ``distributed.Client``: every impact runs
        there, through the same store; the band tests and the FEM stay on local processes

    Returns
    -------
    dict : ``report.json``'s content (every section's result, the claims and the timing)
    """
    with shared_pool(workers):      # one pool of local workers for every batch of the run
        return _build(profile_name, out_dir, workers, progress, variant_max_samples,
                      scheduler)


def _build(profile_name, out_dir, workers, progress, variant_max_samples, scheduler):
    t0 = time.perf_counter()
    meta = run_metadata()         # the machine goes in the set-up, the commit is setup.commit()'s
    run = {"date": meta["date"], "command": meta["command"]}
    prof = _profile(profile_name, variant_max_samples)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    store = Store(out / "store")
    stage = (lambda text: print(text, file=sys.stderr, flush=True)) if progress else log.info
    sections, parts = section_tasks(prof)
    everything = [t for ts in sections.values() for t in ts]
    stage(_announce(prof.name, everything, store))
    reused = len({t.key for t in everything} & set(store.load()))
    t = time.perf_counter()
    by_key = {r["key"]: r for r in run_tasks(everything, store, workers=workers,
                                             progress=progress, desc=f"report ({prof.name})",
                                             scheduler=scheduler)}
    batch_s = time.perf_counter() - t
    section_time = {name: float(sum(r.get("wall_time_s") or 0.0 for r in
                                    {t.key: by_key[t.key] for t in ts}.values()))
                    for name, ts in sections.items()}
    results = _analyse(prof, sections, parts, by_key, section_time, stage, out, workers,
                       (store, progress, scheduler))
    stage(f"the unstated choices: {len(prof.study.ids)} variants, each calibrated on "
          "e(0) = 0.95 and swept over Psi1")
    t = time.perf_counter()
    bending, results["variants"] = variants.study(prof, store, workers, progress, out,
                                                  scheduler)
    results["bending"] = bending
    section_time["variants"] = time.perf_counter() - t
    first = next(by_key[t.key] for t in calibrated.pairs(prof, parts[0])
                 if by_key[t.key].get("status") == "ok")
    results = {"profile": prof.name, "commit": setup.commit(), "run": run,
               "setup": setup.setup(prof, first, section_time, meta["machine"]), **results}
    results["claims"] = C.judge(results)
    results["wall_time_s"] = time.perf_counter() - t0
    results["timing"] = timing(sections, by_key, section_time, batch_s, reused,
                               results["wall_time_s"])
    text = json.dumps(results, indent=1, default=_json)
    (out / "report.json").write_text(text + "\n")
    (out / "index.html").write_text(H.page(
        "latticeimpact validation report", _header(results), _summary(results),
        [s(results) for s in SECTIONS]))
    return json.loads(text)


def timing(sections, by_key, section_time, batch_s, reused, total_s) -> dict:
    """Where the report's time went: per section of the first batch its distinct impacts
    and their worker seconds (the impacts' own wall times, summed); the batch's wall time
    and how many of its impacts the store already held; each later stage's wall time (the
    band tests, the FEM, the slow root's second stage, the study, its impacts included);
    and the whole run's.  ``python -m validation.report --timing-only`` prints it."""
    return {"total_wall_s": total_s,
            "first_batch": {"wall_s": batch_s, "distinct": len(by_key), "reused": reused},
            "sections": {name: {"impacts": len({t.key for t in ts}),
                                "worker_s": section_time[name]}
                         for name, ts in sections.items()},
            "stages_wall_s": {name: v for name, v in section_time.items()
                              if name not in sections}}


def _profile(name, variant_max_samples):
    prof = get_profile(name)
    if variant_max_samples is None:
        return prof
    if variant_max_samples < prof.study.samples:
        raise ValueError(f"--variant-max-samples must be at least the profile's first "
                         f"batch, {prof.study.samples}; got {variant_max_samples}")
    _check_study_cap(prof, variant_max_samples)
    return dataclasses.replace(prof, study=dataclasses.replace(prof.study,
                                                               max_samples=variant_max_samples))


def _analyse(prof, sections, parts, by_key, section_time, stage, out, workers=None,
             runner=(None, False, None)):
    """Every case's analysis of its impacts (and the band tests and FEM solves it needs),
    and the figures; ``section_time`` gains the band tests' and the FEM's wall time.
    ``runner``: ``(store, progress, scheduler)`` for the impacts that depend on others'
    results (the slow root's refinement at each K's own root)."""
    oblique, control, hard, contact_scan, paired, meet, refined, slow = parts
    rows = lambda ts: [by_key[t.key] for t in ts]  # noqa: E731
    stage(f"band tests: {prof.band_seeds} lattice seeds per body and aspect, and the FEM's")
    t = time.perf_counter()
    el = elastic.analyse(prof.preset, prof.band_seeds)
    aspects = elastic.aspect_scan(prof.preset, prof.band_seeds, prof.aspects, el.nu_disk)
    section_time["band tests"] = time.perf_counter() - t
    stage("FEM tilts: one solve per angle at the calibrated speed, and the quasi-static "
          "lattice against the FEM")
    t = time.perf_counter()
    kept = Kept(out / "store" / "kept")
    if len(kept):
        stage(f"{len(kept)} FEM and quasi-static tilts kept in {out / 'store' / 'kept'} are "
              "read back where they are asked for again")

    quasi = [("quasi_static", {"preset": prof.preset, "E_wall": el.E_wall, "nu": el.nu_wall,
                               "seeds": prof.band_seeds, "mu": mu}) for mu in tilt.MUS]

    def fem_tilts(inputs):          # the quasi-static tilts (the longest) ride in the pool
        jobs = [("fem_chord_tilt", {"load": load, "mu": mu, "nu": nu})
                for load, mu, nu in inputs]
        kept_solves(kept, quasi + jobs, workers)
        return [kept.value(*job) for job in jobs]

    pairings = rigid.analyse(paired, rows)
    cal = _section_one(prof, (oblique, control), pairings, rows, el, fem_tilts,
                       (workers, *runner))
    kept_solves(kept, quasi, workers)
    quasi = [tilt.QuasiStaticTilt.from_dict(q) for job in quasi for q in kept.value(*job)]
    section_time["FEM tilts"] = time.perf_counter() - t
    normal = normal_regime.tasks(prof)
    regime = normal_regime.analyse(
        rows(normal), rows(normal_regime.stiffness_tasks(prof)),
        normal_regime.analyse_meetings(meet, rows),
        shared_with_psi0=len({t.seed for t in normal}
                             & {t.seed for t in oblique if t.angle_deg == 0.0}))
    wp = work_precision.analyse(prof, rows(sections["work_precision"]))
    _figures(out, cal, el, aspects, regime, wp, pairings)
    t = time.perf_counter()
    found = _slow_root(prof, slow, rows, stage, workers, *runner) if slow else None
    section_time["continuum, own slow roots"] = time.perf_counter() - t
    limit = (_continuum(prof, refined, rows, stage, out, workers, found, runner[1])
             if refined else None)
    section_time["continuum FEM"] = limit.time_s["fem_and_analysis"] if limit else 0.0
    return {
        "calibrated": cal, "elastic": el, "aspect_scan": aspects, "tilt_quasi_static": quasi,
        "literal": paper_fig2.analyse(rows(sections["literal"]), PAPER["speed"], el.nu_disk,
                                     "the lattice's own nu2D"),
        "normal_regime": regime, "work_precision": wp,
        "hard_cases": hard_cases.analyse([(n, by_key[t.key]) for n, t in hard]),
        "contact_law": contact_law.analyse([(n, by_key[t.key]) for n, t in contact_scan]),
        "rigid": pairings, "continuum": limit}


def _section_one(prof, tasks, pairings, rows, el, fem_tilts, runner):
    """Section 1's analysis with the disk its check chose (:func:`.rigid.disk_of` on the
    calibrated pairs): the rigid disk's impacts where it admits it, else the elastic disk's
    (``tasks``: their ``(oblique, control)``), run here (``runner``: ``(workers, store,
    progress, scheduler)``)."""
    oblique, control = tasks
    check = next(p for p in pairings if p.regime == "calibrated")
    disk = rigid.disk_of(check)
    if disk == "rigid":
        ob, ct = rows([rigid.rigid_twin(t) for t in oblique]), \
            rows([rigid.rigid_twin(t) for t in control])
    else:
        workers, store, progress, scheduler = runner
        done = {r["key"]: r for r in run_tasks(oblique + control, store, workers=workers,
                                               progress=progress,
                                               desc="section 1, the elastic disk",
                                               scheduler=scheduler)}
        ob, ct = [done[t.key] for t in oblique], [done[t.key] for t in control]
    cal = calibrated.analyse(prof, ob, ct, el.nu_disk, el.E_wall, fem_tilts)
    return dataclasses.replace(cal, disk=disk, disk_check=dict(check.overall))


def kept_solves(kept, jobs, workers=None):
    """Run the ``(name, inputs)`` solves of ``jobs`` that ``kept`` does not hold yet (the
    FEM's chord tilts, the quasi-static tilts: :func:`solve`), side by side over ``workers``
    processes, and keep them."""
    todo = list({kept.key(*j): j for j in jobs if not kept.holds(*j)}.values())
    for job, value in zip(todo, map_jobs(solve, todo, workers or os.cpu_count() or 1)):
        kept.put(*job, value)


def solve(job):
    """One kept solve's value, by its name: ``fem_chord_tilt`` (:func:`.tilt.fem_chord_tilt`)
    or ``quasi_static`` at one mu (:func:`.tilt.quasi_static`, as dicts)."""
    name, a = job
    if name == "fem_chord_tilt":
        return tilt.fem_chord_tilt(a["load"], a["mu"], a["nu"])
    return [q.to_dict() for q in tilt.quasi_static(a["preset"], a["E_wall"], a["nu"],
                                                   a["seeds"], mus=(a["mu"],))]


def _slow_root(prof, slow, rows, stage, workers, store, progress, scheduler=None):
    """The refinement at the slow root: the fixed speed's impacts (already run), each K's own
    root from them, the impacts there: ``(result, fixed tasks, own tasks, rows_of)``, the
    result :func:`.slow_root.analyse`'s, ``rows_of`` the rows of both sets' tasks."""
    fixed = slow_root.fixed_speeds(prof)
    roots = slow_root.own_roots(slow, rows, fixed)
    own = slow_root.own_tasks(prof, roots)
    todo = refinement.all_tasks(own)
    stage("the slow root: each K's own root of e(0) = 0.95 ("
          + ", ".join(f"K = {k}: {v:.4g}" if v else f"K = {k}: none among the controls"
                      for k, v in roots.items()) + f"), {len(todo)} impacts there")
    extra = {r["key"]: r for r in run_tasks(todo, store, workers=workers, progress=progress,
                                            desc="the slow root, own roots",
                                            scheduler=scheduler)}

    def both(ts):
        return [extra[t.key] if t.key in extra else rows([t])[0] for t in ts]

    return slow_root.analyse(prof, slow, own, both, fixed, roots), slow, own, both


def _continuum(prof, refined, rows, stage, out, workers=None, slow=None, progress=False):
    """The continuum limit: the FEM twin's material, its impacts, and the comparison;
    ``slow``: :func:`_slow_root`'s, whose impacts join the anatomy; ``progress``: bars over
    the FEM impacts."""
    stage(f"the continuum limit: the FEM twin (band tests, then elastodynamic impacts at "
          f"h = {prof.continuum.h:g} R) against the lattice at K = "
          f"{', '.join(map(str, prof.continuum.refines))}")
    material = twin.twin_material(prof.preset, band_seeds=prof.continuum.band_seeds)
    kept = len(Store(out / "store" / "fem").load()) if (out / "store" / "fem").is_dir() else 0
    if kept:
        stage(f"the FEM twin: {kept} FEM impacts kept in {out / 'store' / 'fem'} are read back "
              "where they are asked for again")
    sets = {"calibrated": (refined, rows)}
    found = None
    if slow is not None:
        found, fixed_tasks, _, both = slow
        sets["slow"] = (fixed_tasks, both)
    spacing = {k: preset(prof.preset, refine=k).units.spacing_disk
               for k in prof.continuum.refines}
    result = continuum.analyse(prof, refined, rows, material, workers, slow=found,
                               anatomy=anatomy.analyse(spacing, sets),
                               store=out / "store" / "fem", progress=progress)
    continuum.figure(result, out / "continuum.png")
    slow_root.figure(result, out / "continuum_slow.png")
    return result


def _figures(out, cal, el, aspects, regime, wp, pairings):
    calibrated.figure_cor(cal, out / "fig2_calibrated.png")
    calibrated.figure_mu(cal, out / "fig4_calibrated.png")
    elastic.figure(el, out / "elastic.png")
    elastic.aspect_figure(aspects, out / "nu_vs_aspect.png")
    normal_regime.figure(regime, out / "normal_regime.png", calibration=(cal.v0_over_c_wall,
                         cal.ci), controls=calibrated.controls(cal))
    work_precision.figure(wp, out / "work_precision.png")
    rigid.figure(pairings, out / "rigid.png")


def _json(x):
    if dataclasses.is_dataclass(x):
        return x.to_dict() if hasattr(x, "to_dict") else dataclasses.asdict(x)
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    raise TypeError(f"not JSON: {type(x).__name__}")


def _check_study_cap(prof, variant_max_samples):
    """``--variant-max-samples`` within (the profile's first batch, :data:`STUDY_CAP_MAX`),
    with the study's size at that cap in the refusal."""
    impacts = lambda n: 2 * len(prof.study.ids) * len(prof.study.psis) * n  # noqa: E731
    if variant_max_samples > STUDY_CAP_MAX:
        raise ValueError(f"--variant-max-samples {variant_max_samples} would let the study run "
                         f"up to {impacts(variant_max_samples):.3g} impacts; the bound is "
                         f"{STUDY_CAP_MAX} lattices per angle ({impacts(STUDY_CAP_MAX):.3g} "
                         "impacts)")


STUDY_CAP_MAX = 20_000
"""The most lattices per angle ``--variant-max-samples`` may allow the study (the se target
of 0.005 needs about 11 000 at the widest variant's worst angle)."""


def _parser():
    p = OneLineParser(prog="python -m validation.report",
                      description="Write the validation report (HTML + JSON).")
    p.add_argument("--profile", default="quick",
                   help="quick (default, minutes), paper (the paper's sample sizes, about "
                        "half an hour on 2 cores) or smoke (a check that everything runs)")
    p.add_argument("--out", default="report", help="output directory (default ./report)")
    p.add_argument("--workers", type=int, default=None,
                   help="local processes (default: all cores); with --scheduler, for the "
                        "band tests and the FEM only")
    p.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run every impact on this Dask distributed scheduler, tcp://host:port "
                        "(needs the dist extra on this machine and on every worker), through "
                        "the same store as a local run")
    p.add_argument("--timing-only", action="store_true",
                   help="print only where the time went, as JSON (report.json's timing: per "
                        "section its impacts and worker seconds, each stage's wall seconds); "
                        "the report is written as without it")
    p.add_argument("--variant-max-samples", type=int, default=None, metavar="N",
                   help="the study's cap on lattices per angle (default: the profile's; "
                        "each angle stops earlier once its se of e is 0.005)")
    return p


def main(argv=None):
    """Write the report from the command line; returns the exit code (2: refused before any
    work, with nothing written; 4: the Dask cluster failed, with what the store keeps; 130:
    Ctrl-C, the same)."""
    return interrupt.run(_main, argv)


def _main(argv):
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    args = _parser().parse_args(argv)
    store = Path(args.out) / "store"

    def saved():
        count = lambda d: len(Store(d).load()) if d.is_dir() else 0  # noqa: E731
        n, fem, kept = count(store), count(store / "fem"), count(store / "kept")
        more = (f", with {fem} FEM impacts and {kept} FEM and quasi-static solves"
                if fem or kept else "")
        return (f"{n} impacts are saved in {store}{more}; the same command resumes from them: "
                f"python -m validation.report "
                f"{' '.join(argv if argv is not None else sys.argv[1:])}")

    try:
        if args.workers is not None and args.workers < 1:
            raise ValueError(f"--workers must be at least 1 (omit it for all cores), got "
                             f"{args.workers}")
        prof = _profile(args.profile, args.variant_max_samples)     # before --out is made
        client = connect(args.scheduler) if args.scheduler is not None else None   # before
        try:                                     # --out is made: an unreachable one leaves none
            check_writable(args.out, "--out")
            with interrupt.keeping(saved):
                rep = build(prof.name, args.out, args.workers, progress=True,
                            variant_max_samples=args.variant_max_samples, scheduler=client)
        finally:
            if client is not None:
                client.close()
    except ValueError as exc:
        sys.stderr.write(f"python -m validation.report: error: {exc}\n")
        return 2
    except ClusterError as exc:
        kept = f"; {saved()}" if store.is_dir() else ""
        sys.stderr.write(f"python -m validation.report: error: {exc}{kept}\n")
        return 4
    if args.timing_only:
        print(json.dumps(rep["timing"], indent=1))
        return 0
    page = (Path(args.out) / "index.html").resolve()
    print(f"wrote {Path(args.out) / 'index.html'} and {Path(args.out) / 'report.json'} in "
          f"{rep['wall_time_s']:.0f} s; open {page.as_uri()}")
    print(C.terminal_summary(rep))
    return 0


if __name__ == "__main__":
    interrupt.exit(main())
