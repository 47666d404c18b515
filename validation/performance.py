"""docs/performance.md's tables, written from the bench's and the report's JSON, so that no
timing is copied by hand.

``python -m validation.performance BENCH.json [LAMMPS.json] [--report-timing REPORT.json ...]
[--out docs/performance.md]`` turns ``python -m latticeimpact bench --json``'s output, ``bench
--against lammps --json``'s and the ``timing`` of ``python -m validation.report``'s
report.json into Markdown tables, one per measurement, each headed by one line with the
command, the machine, the date and the commit its JSON recorded.  With ``--out`` it replaces
only the blocks between the document's markers (``<!-- performance:NAME begin -->`` and
``<!-- performance:NAME end -->``), and leaves the hand-written prose and every block whose
measurement was not given as they are: the document can be refreshed from a new bench JSON
alone, and rewriting it from the same files gives the same bytes.  Without ``--out`` it
prints the blocks.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shlex
import sys
from pathlib import Path

from latticeimpact.interop.io import write_atomic

BENCH_BLOCKS = ("kernels", "steps", "compile", "impacts", "resolutions")
"""The blocks written from a plain bench JSON."""
LAMMPS_BLOCKS = ("lammps", "lammps-resolutions")
"""The blocks written from a ``bench --against lammps`` JSON."""
REPORT_PROFILES = ("quick", "paper")
"""The profiles whose report timing docs/performance.md has a block for (``report-NAME``)."""
BLOCKS = BENCH_BLOCKS + LAMMPS_BLOCKS + tuple(f"report-{p}" for p in REPORT_PROFILES)
"""Every block docs/performance.md must hold, each once."""
NOT_RECORDED = "not recorded"
_MARKER = re.compile(r"^<!-- performance:([A-Za-z0-9_-]+) (begin|end) -->[ \t]*$", re.M)
"""A marker: a line of its own (the prose may quote one inline)."""


def marker(name, which) -> str:
    """A block's marker line.

    Parameters
    ----------
    name : str
        The block, one of :data:`BLOCKS` (or ``report-PROFILE``).
    which : str
        ``begin`` or ``end``.

    Returns
    -------
    str
        ``<!-- performance:NAME begin -->`` or ``... end -->``.
    """
    return f"<!-- performance:{name} {which} -->"


# ---------------------------------------------------------------- reading the JSON files

def _kind_of(data) -> str | None:
    """``bench``, ``lammps`` or ``report`` for the JSON these commands write, else None."""
    if not isinstance(data, dict):
        return None
    if isinstance(data.get("against_lammps"), list) and data["against_lammps"] and all(
            isinstance(q, dict) for q in data["against_lammps"]):
        return "lammps"
    if isinstance(data.get("step_us"), dict) and "force_eval_us" in data:
        return "bench"
    timing = data.get("timing")
    if isinstance(timing, dict) and "total_wall_s" in timing and isinstance(
            data.get("profile"), str):
        return "report"
    return None


def load(path) -> tuple:
    """``(kind, data)`` of one JSON file (:func:`_kind_of`).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    tuple
        Its kind and its content; ``ValueError`` in one line naming the file where it is
        missing, is not JSON, or is none of the three kinds.
    """
    try:
        text = Path(path).read_text()
    except FileNotFoundError:
        raise ValueError(f"{path}: no such file") from None
    except OSError as exc:
        raise ValueError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path} is not JSON ({exc})") from None
    kind = _kind_of(data)
    if kind is None:
        raise ValueError(f"{path} is not the JSON of 'python -m latticeimpact bench --json', "
                         "of 'bench --against lammps --json' or a report.json with its timing")
    return kind, data


# ---------------------------------------------------------------- cells and headers

def _num(x, digits=3) -> str:
    """``x`` to ``digits`` significant figures, without an exponent between 1e-3 and 1e6."""
    if x is None:
        return "—"
    if isinstance(x, int) and not isinstance(x, bool):
        return _int(x)
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    if not 1e-3 <= abs(x) < 1e6:
        return _sci(x, digits - 1)
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(x))))
    return f"{x:.{decimals}f}"


def _sci(x, decimals=1) -> str:
    """``1.4e-7``: scientific notation without the exponent's padding."""
    mantissa, exponent = f"{x:.{decimals}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def _int(n) -> str:
    """``113 598``: digits in groups of three."""
    return f"{int(n):,}".replace(",", " ")


def _dur(s) -> str:
    """A duration in µs, ms or s to three figures; beyond a minute also in min and s."""
    if s is None:
        return "—"
    if s < 1e-3:
        return f"{_num(s * 1e6)} µs"
    if s < 1:
        return f"{_num(s * 1e3)} ms"
    if s < 60:
        return f"{_num(s)} s"
    minutes, seconds = divmod(round(s), 60)
    return f"{round(s)} s ({minutes} min {seconds} s)"


def _times(x) -> str:
    return f"{_num(x)}×"


def _cell(value) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def _table(head, rows) -> str:
    """A Markdown table of ``head`` (the column titles) and ``rows`` (lists of cells)."""
    lines = ["| " + " | ".join(map(_cell, head)) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(map(_cell, r)) + " |" for r in rows]
    return "\n".join(lines)


def _short_commit(commit) -> str:
    """A commit as git's short form (``-dirty`` kept); :data:`NOT_RECORDED` without one."""
    if not commit or commit == "unknown":
        return NOT_RECORDED
    sha, dirty, rest = str(commit).partition("-")
    return (sha[:7] if re.fullmatch(r"[0-9a-f]{8,40}", sha) else sha) + dirty + rest


def _machine_text(machine, versions=None) -> str:
    """The machine of a run in words: its CPUs and CPU model, its platform and versions."""
    if not isinstance(machine, dict) or not machine:
        return NOT_RECORDED
    versions = {**(versions or {}), **{k: machine[k] for k in
                                       ("python", "numpy", "numba", "lammps") if k in machine}}
    parts = [f"{machine.get('cpus', '?')} CPUs",
             machine.get("processor") or "CPU model not recorded"]
    if machine.get("platform"):
        parts.append(machine["platform"])
    names = {"python": "Python", "numpy": "NumPy", "numba": "numba", "lammps": "LAMMPS"}
    parts += [f"{names[k]} {versions[k]}" for k in names if versions.get(k)]
    return ", ".join(parts)


def _command_text(command) -> str:
    """A recorded argv as one shell line in backquotes; :data:`NOT_RECORDED` without one."""
    if not command:
        return NOT_RECORDED
    return "`" + (shlex.join(command) if isinstance(command, list) else str(command)) + "`"


def header(what, meta) -> str:
    """The one line above a table written from a bench JSON: what it measures, then the
    command, the machine, the date and the commit the JSON recorded.

    Parameters
    ----------
    what : str
        What the table measures, in words.
    meta : dict
        The bench JSON: its ``command``, ``machine``, ``date`` and ``commit``, each
        :data:`NOT_RECORDED` where the JSON predates it.

    Returns
    -------
    str
        One Markdown line (:func:`_header_line`).
    """
    return _header_line(what, _command_text(meta.get("command")),
                       _machine_text(meta.get("machine")), meta.get("date") or NOT_RECORDED,
                       _short_commit(meta.get("commit")))


def _header_line(what, command, machine, date, commit) -> str:
    """``*WHAT. Command: ...; machine: ...; date: ...; commit: ....*``, from words."""
    return f"*{what}. Command: {command}; machine: {machine}; date: {date}; commit: {commit}.*"


# ---------------------------------------------------------------- the bench's tables

def _size(d) -> str:
    mobile = f", {_int(d['mobile'])} mobile" if "mobile" in d else ""
    return f"{d['preset']} ({_int(d['particles'])} particles{mobile}, {_int(d['bonds'])} bonds)"


def _kernels_table(d) -> str:
    """One force evaluation: the production kernel, the straightforward numba kernel and
    NumPy on the same configuration, and the production kernel's speed-up on each."""
    what = (f"One force evaluation of {_size(d)}, the disk pressed into the wall, median of "
            f"{d['repeats']} repeats, NUMBA_NUM_THREADS {d.get('numba_threads') or 'unset'}")
    rows = [["the production kernel", _num(d["force_eval_us"]), "1×"],
            ["straightforward numba", _num(d["reference_numba_us"]),
             _times(d["speedup_vs_reference"])],
            ["NumPy", _num(d["numpy_us"]), _times(d["speedup_vs_numpy"])]]
    return header(what, d) + "\n\n" + _table(
        ["kernel", "µs per evaluation", "the production kernel is faster by"], rows)


def _steps_table(d) -> str:
    """One step of each integrator, its force evaluations and its cost per evaluation."""
    what = f"One step of each integrator on {_size(d)}, median of {d['repeats']} repeats"
    evals = d["force_evaluations_per_step"]
    rows = [[name, _num(us), evals[name], _num(us / evals[name])]
            for name, us in d["step_us"].items()]
    return header(what, d) + "\n\n" + _table(
        ["integrator", "µs per step", "force evaluations per step",
         "µs per force evaluation"], rows)


def _compile_table(d) -> str:
    """The first impact in a fresh process, import included, with an empty and a warm
    numba cache."""
    what = "The first impact of the tiny preset in a fresh process, import included"
    rows = [["empty numba cache (compiles)", _dur(d["compile"]["cold_s"])],
            ["warm numba cache", _dur(d["compile"]["cached_s"])]]
    return header(what, d) + "\n\n" + _table(["numba cache", "time"], rows)


_IMPACT_RUNS = (("pefrl_old_default", "PEFRL at the old default"),
                ("default", "the default"), ("rigid", "the rigid disk at its default"))


def _impacts_table(d) -> str:
    """One whole impact, each regime three ways (:data:`_IMPACT_RUNS`): Δt, steps, the loop,
    the whole impact from nothing, their speed-ups on PEFRL at the old default, the COR
    error against the same model's fine reference and the rigid disk's model error."""
    by_regime = d.get("impacts_by_regime") or {"": d["impacts"]}
    first = next(iter(by_regime.values()))
    ref = first["reference"]
    what = (f"One whole {first['preset']} impact, seed {first['seed']}, fastest of "
            f"{first['repeats']}, the three runs interleaved; |e − e_ref| against "
            f"{ref['integrator']} at {ref['fraction_of_limit']:g} of its limit, the same "
            "disk model")
    rows = []
    for regime, imp in by_regime.items():
        speed = f"v0/c_wall = {imp['v0_over_c_wall']:.3g}"
        label = f"{regime} ({speed})" if regime == "calibrated" else speed
        for key, name in _IMPACT_RUNS:
            r = imp[key]
            gain = ((f" ({_times(r['loop_speedup'])})", f" ({_times(r['total_speedup'])})")
                    if "loop_speedup" in r else ("", ""))
            rows.append([label, name, r["disk"], r["integrator"], _num(r["dt"]),
                         _int(r["steps"]), _dur(r["loop_s"]) + gain[0],
                         _dur(r["total_s"]) + gain[1], _sci(r["cor_error"]),
                         _sci(r["cor_minus_elastic"]) if "cor_minus_elastic" in r else "—"])
    return header(what, d) + "\n\n" + _table(
        ["regime", "run", "disk", "integrator", "Δt", "steps", "loop", "whole impact",
         "|e − e_ref|", "e − e(elastic reference)"], rows)


def _resolutions_table(d, what) -> str:
    """Per refinement K and disk model: the sizes, the build, the ω_max estimate, the loop,
    the run's set-up and end, the rounds, the loop's cost per bond and step beside one force
    evaluation's per bond, and their ratios (with and without the set-up and end)."""
    rows = [[q["refine"], q["disk"], _int(q["particles"]), _int(q["bonds"]), _int(q["steps"]),
             _dur(q["build_s"]), _dur(q["omega_max_s"]), _dur(q["loop_s"]),
             _dur(q["run_setup_s"]), q["rounds"], _num(q["loop_ns_per_bond_step"]),
             _num(q["force_ns_per_bond"]), _num(q["loop_over_force"]),
             _num(q["run_over_force"])] for q in d["resolutions"]]
    return header(what, d) + "\n\n" + _table(
        ["K", "disk", "particles", "bonds", "steps", "build", "ω_max", "loop",
         "set-up and end", "rounds", "ns per bond-step", "ns per bond, one force evaluation",
         "loop / force", "run / force"], rows)


def _resolutions_what(preset) -> str:
    return (f"One impact of {preset} refined K times at its calibrated speed, the default "
            "numerics; loop and force batch timed in turn, fastest of the rounds")


def bench_blocks(d) -> dict:
    """The tables of a plain bench JSON.

    Parameters
    ----------
    d : dict
        ``python -m latticeimpact bench --json``'s output.

    Returns
    -------
    dict
        ``{block name: content}`` for the measurements ``d`` holds: a run with
        ``--no-impact``, ``--no-compile`` or ``--resolutions ''`` leaves theirs out, so that
        their blocks keep the tables they had.
    """
    out = {"kernels": _kernels_table(d), "steps": _steps_table(d)}
    if d.get("compile"):
        out["compile"] = _compile_table(d)
    if d.get("impacts") or d.get("impacts_by_regime"):
        out["impacts"] = _impacts_table(d)
    if d.get("resolutions"):
        out["resolutions"] = _resolutions_table(d, _resolutions_what(d["preset"]))
    return out


# ---------------------------------------------------------------- against LAMMPS

def _per_time(loop_s, steps, dt) -> float:
    return loop_s / (steps * dt)


def ratios(q) -> dict:
    """A side-by-side row's ratios, LAMMPS's loop time over this project's per simulated
    time: ``fastest``, ``median``, ``q1``, ``q3``, and the same at this project's default
    step (``default_...``).

    Parameters
    ----------
    q : dict
        One row of ``against_lammps``.  Rows with ``ratio_median`` have ``ratio`` = the
        fastest over the fastest; older rows have ``ratio`` = the median of the rounds'
        ratios, ``ratio_fastest`` and ``ratio_at_default`` = a median.

    Returns
    -------
    dict
        The ratios, None where the row has none.  A fastest ratio an old row lacks is the
        ratio of its fastest loops, which it holds (``loop_s``, ``default_loop_s`` and
        ``lammps_loop_s`` are each code's fastest round): that is its definition.
    """
    lammps = _per_time(q["lammps_loop_s"], q["lammps_steps"], q["lammps_dt"])
    if "ratio_median" in q:
        fastest, median = q["ratio"], q["ratio_median"]
        default_fastest = q.get("ratio_at_default")
        default_median = q.get("ratio_at_default_median")
    else:
        fastest = q.get("ratio_fastest") or lammps / _per_time(q["loop_s"], q["steps"], q["dt"])
        median, default_median = q["ratio"], q.get("ratio_at_default")
        default_fastest = None
    if default_fastest is None and q.get("default_loop_s"):
        default_fastest = lammps / _per_time(q["default_loop_s"], q["default_steps"],
                                             q["default_dt"])
    spread, default_spread = q.get("ratio_spread") or {}, q.get("ratio_at_default_spread") or {}
    return {"fastest": fastest, "median": median, "q1": spread.get("q1"), "q3": spread.get("q3"),
            "default_fastest": default_fastest, "default_median": default_median,
            "default_q1": default_spread.get("q1"), "default_q3": default_spread.get("q3")}


def _median_cell(median, q1, q3) -> str:
    if median is None:
        return "—"
    quartiles = f" [{_num(q1)}–{_num(q3)}]" if q1 is not None and q3 is not None else ""
    return _times(median) + quartiles


def _lammps_table(d) -> str:
    """Per K and disk model: both codes' Δt and steps, each one's fastest loop, the rounds,
    the ratios (fastest over fastest; the rounds' median with its quartiles), both codes'
    COR, and this project at its default step against the same LAMMPS run."""
    first = d["against_lammps"][0]
    what = (f"One {d.get('preset', first.get('preset'))} impact at Ψ1 = "
            f"{d.get('psi1', first.get('psi1')):g}, seed {d.get('seed', first.get('seed'))}"
            ", the calibrated speed of each K, velocity Verlet, each code at its own largest "
            "stable Δt, LAMMPS bare; the codes' rounds alternate; a ratio is LAMMPS's loop "
            "time over this project's per simulated time")
    rows = []
    for q in d["against_lammps"]:
        r = ratios(q)
        default = (f"{_dur(q['default_loop_s'])}, {_int(q['default_steps'])} × "
                   f"{_num(q['default_dt'])}" if q.get("default_loop_s") else "—")
        rows.append([q["refine"], q["disk"], _int(q["particles"]),
                     f"{_num(q['dt'], 4)} / {_num(q['lammps_dt'], 4)}",
                     f"{_int(q['steps'])} / {_int(q['lammps_steps'])}", _dur(q["loop_s"]),
                     _dur(q["lammps_loop_s"]), q["rounds"], _times(r["fastest"]),
                     _median_cell(r["median"], r["q1"], r["q3"]),
                     f"{q['cor']:.10f} / {q['lammps_cor']:.10f}", default,
                     _times(r["default_fastest"]) if r["default_fastest"] else "—",
                     _median_cell(r["default_median"], r["default_q1"], r["default_q3"])])
    return header(what, d) + "\n\n" + _table(
        ["K", "disk", "particles", "Δt here / LAMMPS", "steps here / LAMMPS", "loop here",
         "loop LAMMPS", "rounds", "LAMMPS slower by (fastest / fastest)",
         "median of the rounds [quartiles]", "e here / LAMMPS",
         "here at the default Δt: loop, steps × Δt", "LAMMPS slower by (fastest / fastest)",
         "median of the rounds [quartiles]"], rows)


def lammps_blocks(d) -> dict:
    """The tables of a ``bench --against lammps`` JSON.

    Parameters
    ----------
    d : dict
        ``python -m latticeimpact bench --against lammps --json``'s output.

    Returns
    -------
    dict
        ``{block name: content}``: the side-by-side and, where the run has them, its
        resolutions.
    """
    out = {"lammps": _lammps_table(d)}
    if d.get("resolutions"):
        preset = d.get("preset", d["against_lammps"][0].get("preset"))
        out["lammps-resolutions"] = _resolutions_table(
            d, _resolutions_what(preset) + ", in the same run as the side-by-side")
    return out


# ---------------------------------------------------------------- the report's run times

def _store_state(batch) -> str:
    distinct, reused = batch["distinct"], batch.get("reused", 0)
    if not reused:
        return "from an empty store"
    if reused == distinct:
        return "a rerun: every impact read back"
    return f"{_int(reused)} of {_int(distinct)} impacts read back"


def _report_table(profile, reports) -> str:
    """The run times of one profile's reports, one column each (in the order given): the
    whole report's wall time, the first batch's wall time and distinct impacts, each
    section's impacts and worker seconds (the impacts' own times, summed) and each later
    stage's wall time."""
    timings = [r["timing"] for r in reports]
    rows = [["the whole report (wall)"] + [_dur(t["total_wall_s"]) for t in timings],
            ["its first batch (wall)"] + [_dur(t["first_batch"]["wall_s"]) for t in timings],
            ["the first batch's distinct impacts"]
            + [_int(t["first_batch"]["distinct"]) for t in timings]]
    sections = list(dict.fromkeys(k for t in timings for k in t.get("sections", {})))
    for name in sections:
        cells = [t.get("sections", {}).get(name) for t in timings]
        rows.append([f"section {name}: impacts, worker time"]
                    + [f"{_int(c['impacts'])}, {_dur(c['worker_s'])}" if c else "—"
                       for c in cells])
    stages = list(dict.fromkeys(k for t in timings for k in t.get("stages_wall_s", {})))
    for name in stages:
        rows.append([f"stage {name} (wall)"]
                    + [_dur(t["stages_wall_s"][name]) if name in t.get("stages_wall_s", {})
                       else "—" for t in timings])
    machines = list(dict.fromkeys(_machine_text((r.get("setup") or {}).get("machine"),
                                               (r.get("setup") or {}).get("versions"))
                                  for r in reports))
    commits = [_short_commit(r.get("commit")) for r in reports]
    commands = list(dict.fromkeys(" ".join((r.get("run") or {}).get("command") or []) or
                                  f"{NOT_RECORDED} (python -m validation.report --profile "
                                  f"{profile}, its other options unknown)" for r in reports))
    command = "; ".join(f"`{c}`" if not c.startswith(NOT_RECORDED) else c for c in commands)
    if len(commands) > 1:
        command += " (by column)"
    dates = [(r.get("run") or {}).get("date") or NOT_RECORDED for r in reports]
    date = dates[0] if len(set(dates)) == 1 else ", ".join(dates) + " (by column)"
    machine = " / ".join(machines) + (" (by column)" if len(machines) > 1 else "")
    commit = commits[0] if len(set(commits)) == 1 else ", ".join(commits) + " (by column)"
    runs = "one run" if len(reports) == 1 else f"{len(reports)} runs, one column each"
    what = f"The {profile} profile's report, {runs}"
    return _header_line(what, command, machine, date, commit) + "\n\n" + _table(
        ["where the time went"] + [_store_state(t["first_batch"]) for t in timings], rows)


def report_blocks(reports) -> dict:
    """The run-time tables of reports.

    Parameters
    ----------
    reports : list of dict
        report.json contents (their ``timing``, ``profile``, ``commit`` and ``setup``).

    Returns
    -------
    dict
        ``{"report-PROFILE": content}``: one table per profile, one column per report of it
        in the order given.
    """
    by_profile = {}
    for r in reports:
        by_profile.setdefault(r["profile"], []).append(r)
    return {f"report-{p}": _report_table(p, rs) for p, rs in by_profile.items()}


# ---------------------------------------------------------------- the document's blocks

def markers(text, names, where="the document") -> dict:
    """Where each block's content lies, after checking the markers.

    Parameters
    ----------
    text : str
        The document.
    names : iterable of str
        The blocks it must hold (those whose marker it holds are checked too).
    where : str
        The document's name in error messages.

    Returns
    -------
    dict
        ``{block name: (end of its begin line, start of its end line)}``; ``ValueError`` in
        one line unless each block has its begin marker once and its end marker once after
        it, no block inside another.
    """
    found = [(m, m.group(1), m.group(2)) for m in _MARKER.finditer(text)]
    for name in dict.fromkeys([*names, *(n for _, n, _ in found)]):
        for which in ("begin", "end"):
            count = sum(1 for _, n, w in found if (n, w) == (name, which))
            if count != 1:
                state = "is missing" if count == 0 else f"appears {count} times"
                raise ValueError(f"{where}: the marker '{marker(name, which)}' {state} "
                                 "(each block needs one begin and one end marker line)")
    spans = {}
    for (begin, name, which), (end, after, after_which) in zip(found[::2], found[1::2]):
        if which != "begin":
            raise ValueError(f"{where}: the marker '{marker(name, which)}' comes before "
                             "its block's begin marker")
        if (after, after_which) != (name, "end"):
            raise ValueError(f"{where}: the block '{name}' is not closed before the next "
                             f"marker ('{marker(after, after_which)}')")
        spans[name] = (begin.end(), end.start())
    return spans


def rewrite(text, blocks, where="the document") -> str:
    """``text`` with the content between each block's markers replaced by ``blocks[name]``
    (after :func:`markers` has checked those of :data:`BLOCKS` and ``blocks``); the rest as
    it was.

    Parameters
    ----------
    text : str
        The document.
    blocks : dict
        ``{block name: its new content}``.
    where : str
        The document's name in error messages.

    Returns
    -------
    str
        The document with those blocks rewritten.
    """
    spans = markers(text, [*BLOCKS, *blocks], where)
    for name in sorted(blocks, key=lambda n: spans[n][0], reverse=True):
        start, stop = spans[name]
        text = text[:start] + "\n\n" + blocks[name].strip("\n") + "\n\n" + text[stop:]
    return text


def blocks_from(sources) -> dict:
    """Every table the given files make.

    Parameters
    ----------
    sources : list of tuple
        ``(path, kind, data)`` of each file (:func:`load`).

    Returns
    -------
    dict
        ``{block name: content}``; ``ValueError`` naming the file for a JSON of its kind
        that lacks a key the tables read.
    """
    out, reports = {}, []
    for path, kind, data in sources:
        try:
            if kind == "bench":
                out.update(bench_blocks(data))
            elif kind == "lammps":
                out.update(lammps_blocks(data))
            else:
                reports.append(data)
                report_blocks([data])                # each file's own check, for the message
        except (KeyError, TypeError, IndexError, ZeroDivisionError) as exc:
            raise ValueError(f"{path}: its {kind} JSON is incomplete ({type(exc).__name__}: "
                             f"{exc})") from None
    out.update(report_blocks(reports))
    return out


def _sources(json_files, report_files) -> list:
    """``(path, kind, data)`` of every file, checked: the positional files a bench and at
    most one ``--against lammps`` JSON (one of each), the ``--report-timing`` files
    report.json's."""
    sources, seen = [], {}
    for path in json_files:
        kind, data = load(path)
        if kind == "report":
            raise ValueError(f"{path} is a report.json: give it with --report-timing")
        if kind in seen:
            raise ValueError(f"{seen[kind]} and {path} are both {kind} JSONs: give at most "
                             "one plain bench JSON and one --against lammps JSON")
        seen[kind] = path
        sources.append((path, kind, data))
    for path in report_files:
        kind, data = load(path)
        if kind != "report":
            raise ValueError(f"{path} is a {kind} JSON, not a report.json: give it before "
                             "the options")
        sources.append((path, kind, data))
    if not sources:
        raise ValueError("give a bench JSON, an --against lammps JSON or --report-timing "
                         "REPORT.json")
    return sources


def main(argv=None) -> int:
    """The command line (see the module docstring).

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 2 with a one-line message on stderr and no file changed.
    """
    p = argparse.ArgumentParser(
        prog="python -m validation.performance",
        description="docs/performance.md's tables from the bench's and the report's JSON.")
    p.add_argument("json", nargs="*", metavar="BENCH.json",
                   help="'python -m latticeimpact bench --json' output, and/or 'bench "
                        "--against lammps --json' output")
    p.add_argument("--report-timing", nargs="+", default=[], metavar="REPORT.json",
                   help="report.json files of 'python -m validation.report' (their timing); "
                        "several of one profile become that table's columns")
    p.add_argument("--out", metavar="FILE",
                   help="rewrite the blocks between this document's markers (default: print "
                        "the blocks)")
    args = p.parse_args(argv)
    try:                # every file is read and checked before the document is written
        blocks = blocks_from(_sources(args.json, args.report_timing))
        if args.out:
            try:
                text = Path(args.out).read_text()
            except OSError as exc:
                raise ValueError(f"--out {args.out}: cannot be read "
                                 f"({exc.strerror or exc})") from None
            new = rewrite(text, blocks, args.out)
            if new != text:
                write_atomic(args.out, new)
    except (OSError, ValueError) as exc:
        print(f"python -m validation.performance: {exc}", file=sys.stderr)
        return 2
    if args.out:
        kept = [n for n in BLOCKS if n not in blocks]
        print(f"{args.out}: rewrote {', '.join(blocks)}"
              + (f"; kept {', '.join(kept)}" if kept else ""))
    else:
        print("\n\n".join(f"{marker(n, 'begin')}\n\n{c}\n\n{marker(n, 'end')}"
                          for n, c in blocks.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
