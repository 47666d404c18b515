"""Many impacts: tasks, a result store that loses nothing, and a local process pool.

A :class:`Task` names one impact by its parameters; its ``key`` is a hash of them, so a store
knows which impacts are finished.  :class:`Store` appends one JSON line per finished impact
and flushes it to disk before the next, so an interrupted run keeps every finished row, and a
torn last line (a crash mid-write) is ignored on reading.  :func:`run_tasks` runs the missing
tasks on local processes and returns every row, in task order.

Seeds: :func:`sample_seed` derives the lattice seed of (angle, sample) from a sweep seed with
``numpy.random.SeedSequence``, so results do not depend on worker count or finishing order.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import signal
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import asdict, dataclass, field, fields as dc_fields
from functools import cached_property
from pathlib import Path

import numpy as np

from tqdm import tqdm

from latticeimpact.impl_numba import DEFAULT_INTEGRATOR
from latticeimpact.interop.io import csv_line, write_atomic
from latticeimpact.model.numerics import STEP_BUDGET, Numerics, plan
from latticeimpact.model.scene import EDGE_MARGIN_MIN, preset

from .simulate import DivergenceError, ImpactResult, run_impact

log = logging.getLogger(__name__)


def sample_seed(sweep_seed: int, angle_deg: float, sample: int) -> int:
    """Lattice seed of one (angle, sample) of a sweep."""
    words = [int(sweep_seed), int(round(angle_deg * 1e6)), int(sample)]
    return int(np.random.SeedSequence(words).generate_state(1, dtype=np.uint32)[0])


@dataclass(frozen=True)
class Task:
    """One impact: a preset, its changes, the numerics, and the sweep coordinates."""

    preset: str
    seed: int
    angle_deg: float = 0.0
    speed: float | None = None
    integrator: str = DEFAULT_INTEGRATOR
    dt: float | None = None                 # None: the integrator's default for the scene
    sample: int = 0
    changes: tuple = field(default=())      # further scene changes, as sorted (name, value)
    allow_unstable: bool = False
    step_budget: int = field(default=STEP_BUDGET, compare=False)   # bounds the run, not its result

    @cached_property
    def key(self) -> str:
        """A hash of every field that can change the result (not ``step_budget``).  A task
        without a speed runs at the preset's (its calibrated regime): its key says so, so
        that no row of a store from before that default (the literal 0.1 c) is taken for
        it."""
        fields = asdict(self)
        del fields["step_budget"]
        if fields["speed"] is None:
            fields["speed"] = "the preset's calibrated regime"
        text = json.dumps(fields, sort_keys=True, default=list)
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def scene(self):
        changes = dict(self.changes, angle_deg=self.angle_deg)
        if self.speed is not None:
            changes["speed"] = self.speed
        return preset(self.preset, seed=self.seed, **changes)

    def numerics(self):
        return Numerics(integrator=self.integrator, dt=self.dt,
                        allow_unstable=self.allow_unstable, step_budget=self.step_budget)


def run_task(task: Task) -> dict:
    """Run one task; the row holds every field of the impact JSON plus the task's fields.

    A refused or diverged run is a result too: its row has ``status`` ``refused`` or
    ``diverged`` and the message, and no observables.
    """
    row = {"key": task.key, **{f"task_{k}": v for k, v in asdict(task).items()
                               if k != "step_budget"}}
    row["task_changes"] = json.dumps(list(task.changes))
    try:
        result = run_impact(task.scene(), task.numerics())
    except DivergenceError as exc:
        return {**row, "status": "diverged", "error": str(exc)}
    except ValueError as exc:
        return {**row, "status": "refused", "error": str(exc)}
    d = result.to_dict()
    budget = d.pop("energy_budget")
    d.update({f"budget_{k}": v for k, v in budget.items()})
    return {**row, "status": "ok", **d}


class Store:
    """Finished impacts in ``directory/results.jsonl``, one JSON object per line.

    With ``csv_columns``, every row is also appended to ``directory/results.csv`` as it is
    stored; on opening, a CSV that does not match the JSON lines (a crash between the two
    writes) is rewritten from them.
    """

    def __init__(self, directory, csv_columns=None):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.path = self.directory / "results.jsonl"
        self.csv_columns = list(csv_columns) if csv_columns else None
        self.csv_path = self.directory / "results.csv"
        self._rows, self._read = {}, None    # the rows parsed so far, and (inode, bytes) read
        if self.csv_columns:
            self._sync_csv()

    def _csv_line(self, row):
        return csv_line([row.get(c) for c in self.csv_columns])

    def _sync_csv(self):
        """Rewrite the CSV from the JSON lines unless it holds its header and one line per
        stored row: so it has its header from the first row on, and no torn line."""
        rows = list(self.load().values())
        lines = -1
        if self.csv_path.exists():
            with open(self.csv_path, encoding="utf-8") as fh:
                text = fh.read()
            if text.startswith(",".join(self.csv_columns) + "\n") and text.endswith("\n"):
                lines = text.count("\n") - 1
        if lines != len(rows):
            self.write_csv(self.csv_path, rows)

    def write_csv(self, path, rows):
        """Write ``rows`` as CSV atomically (temporary file, then rename)."""
        tmp = Path(str(path) + ".tmp")
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(csv_line(self.csv_columns))
            for row in rows:
                fh.write(self._csv_line(row))
        os.replace(tmp, path)

    def _torn(self) -> bool:
        """Whether the JSON lines end without their newline (a write cut short)."""
        try:
            with open(self.path, "rb") as fh:
                fh.seek(-1, os.SEEK_END)
                return fh.read(1) != b"\n"
        except OSError:                # no file yet, or an empty one
            return False

    def load(self) -> dict:
        """``{key: row}`` of every complete line; a torn last line is skipped.

        The rows read are kept: a later call parses only the lines appended since (by this
        store or any other writer), so that a report which asks its store again before every
        batch does not parse every row again each time.  A file that shrank or was replaced
        is read again from its start."""
        try:
            stat = os.stat(self.path)
        except FileNotFoundError:
            self._rows, self._read = {}, None
            return {}
        if self._read is None or self._read[0] != stat.st_ino or stat.st_size < self._read[1]:
            self._rows, self._read = {}, (stat.st_ino, 0)
        offset = self._read[1]
        if stat.st_size > offset:
            with open(self.path, "rb") as fh:
                fh.seek(offset)
                data = fh.read()
            complete = data.rfind(b"\n") + 1
            if complete < len(data):
                log.warning("skipping a torn last line in %s", self.path)
            for line in data[:complete].splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    log.warning("skipping an unreadable line in %s", self.path)
                    continue
                self._rows[row["key"]] = row
            self._read = (stat.st_ino, offset + complete)
        return dict(self._rows)

    def append(self, row: dict) -> None:
        line = json.dumps(row, sort_keys=True) + "\n"
        if self._torn():               # a crash mid-line: the new row starts a line of its own
            line = "\n" + line
        with open(self.path, "a", encoding="utf-8") as fh:
            fh.write(line)
            fh.flush()
            os.fsync(fh.fileno())
        if self.csv_columns:
            with open(self.csv_path, "a", encoding="utf-8") as fh:
                fh.write(self._csv_line(row))
                fh.flush()


def initialise_worker():
    """Workers run serial kernels and leave Ctrl-C to the parent, which stops the sweep."""
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class ClusterError(RuntimeError):
    """The Dask cluster could not be reached or could not run the tasks."""


CONNECT_TIMEOUT_S = 10


class MissingExtra(ValueError):
    """An optional extra the command needs is not installed: a refusal like bad input."""


def require_distributed():
    """:class:`MissingExtra` unless dask.distributed can be imported (the 'dist' extra)."""
    try:
        import distributed  # noqa: F401  (an optional extra: imported only when asked for)
    except ImportError:
        raise MissingExtra("--scheduler needs dask.distributed: install the 'dist' extra "
                           "(pip install -e '.[dist]' in the project)") from None


def connect(address):
    """A ``distributed.Client`` of the scheduler at ``address``; :class:`MissingExtra` if the
    extra is missing, ``ClusterError`` (one line) if the scheduler cannot be reached within
    :data:`CONNECT_TIMEOUT_S`."""
    require_distributed()
    from distributed import Client       # the optional 'dist' extra, checked above
    _refused(address)
    try:
        return Client(address, timeout=f"{CONNECT_TIMEOUT_S}s")
    except ValueError as exc:                 # not an address at all: bad input
        raise ValueError(f"--scheduler {address!r} is not a scheduler's address ({exc}); "
                         "give tcp://HOST:PORT") from None
    except (OSError, TimeoutError) as exc:
        text = " ".join(str(exc).split())
        raise ClusterError(f"cannot reach the Dask scheduler at {address}: {text}") from exc


def _refused(address):
    """``ClusterError`` at once where a ``tcp://HOST:PORT`` scheduler's port refuses the
    connection (nothing listens there), instead of waiting out Dask's connect timeout; any
    other address, or a port that does not answer at once, is left to Dask."""
    import socket
    from urllib.parse import urlsplit
    try:
        url = urlsplit(address)
        host, port = url.hostname, url.port
    except ValueError:
        return
    if url.scheme != "tcp" or not host or not port:
        return
    try:
        socket.create_connection((host, port), timeout=1.0).close()
    except ConnectionRefusedError as exc:
        raise ClusterError(f"cannot reach the Dask scheduler at {address}: the connection was "
                           f"refused (nothing listens on port {port} of {host})") from exc
    except OSError:
        return


def _finished(todo, workers, scheduler):
    """Yield the row of every task in ``todo`` as it finishes."""
    if scheduler is not None:
        require_distributed()
        from distributed import Client, as_completed as dask_completed   # the 'dist' extra
        hint = ("latticeimpact (with its 'dist' extra) must be installed on the scheduler and "
                "on every worker")
        client = scheduler if isinstance(scheduler, Client) else connect(scheduler)
        try:
            futures = client.map(run_task, todo, pure=False)
            for fut in dask_completed(futures):
                yield fut.result()
        except Exception as exc:              # noqa: BLE001 (a remote failure of any kind)
            text = " ".join(str(exc).split())      # one line, whatever Dask says
            raise ClusterError(f"the Dask cluster failed to run an impact: "
                               f"{type(exc).__name__}: {text}; {hint}") from exc
        finally:
            if client is not scheduler:
                client.close()
    elif workers == 1 or len(todo) <= 1:
        for t in todo:
            yield run_task(t)
    else:
        with _local_pool(workers, len(todo)) as pool:
            for fut in as_completed([pool.submit(run_task, t) for t in todo]):
                yield fut.result()


_SHARED: dict = {}
"""The pools that :func:`shared_pool` keeps open, by worker count, with the process that
opened them (a worker forked from it inherits the dict, not the pool)."""


def _shared(workers):
    entry = _SHARED.get(workers)
    return entry[0] if entry is not None and entry[1] == os.getpid() else None


@contextmanager
def _local_pool(workers, jobs):
    """The enclosing :func:`shared_pool`'s pool for ``workers``, else a pool of its own for
    ``jobs`` jobs, shut down after the block.  A failure or Ctrl-C in the block stops either
    at once (the queue dropped, the running workers ended: :func:`stop_pool`)."""
    shared = _shared(workers)
    pool = shared or ProcessPoolExecutor(max_workers=min(workers, jobs),
                                         initializer=initialise_worker)
    try:
        yield pool
    except BaseException:          # Ctrl-C or a failure: drop the queue, keep the store
        stop_pool(pool)
        if shared is not None:
            _SHARED.pop(workers, None)
        raise
    if shared is None:
        pool.shutdown()


@contextmanager
def shared_pool(workers: int | None = None):
    """Inside the block, every local :func:`run_tasks` (and :func:`map_jobs`) with
    ``workers`` processes (default: all cores) submits to one pool, started once: a program
    that runs many small batches (a calibration's speeds, a study's rounds) then pays for
    starting its workers, and their kernels' loading from the cache, once instead of per
    batch, and the workers keep their caches of lattices and spring frequencies.  A failure
    or Ctrl-C stops the pool as :func:`run_tasks` always does, and the later batches start
    their own, as outside the block.  Yields the worker count."""
    workers = workers if workers is not None else os.cpu_count() or 1
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if workers == 1 or _shared(workers) is not None:     # serial, or an enclosing block's
        yield workers
        return
    _SHARED[workers] = (ProcessPoolExecutor(max_workers=workers, initializer=initialise_worker),
                        os.getpid())
    try:
        yield workers
    finally:
        entry = _SHARED.pop(workers, None)
        if entry is not None:
            entry[0].shutdown(cancel_futures=True)


def shared_workers() -> int:
    """The worker count of the enclosing :func:`shared_pool` (1 outside one, and in its
    workers)."""
    return max((w for w in _SHARED if _shared(w) is not None), default=1)


def map_jobs(fn, jobs, workers: int | None = None, desc: str | None = None) -> list:
    """``[fn(j) for j in jobs]`` in order, over up to ``workers`` processes where there is
    more than one job (None: the enclosing :func:`shared_pool`'s, else this process; the pool
    of an enclosing :func:`shared_pool` if there is one), with a progress bar when ``desc``
    is given.  A failure or Ctrl-C stops the pool at once."""
    jobs = list(jobs)
    workers = shared_workers() if workers is None else workers
    bar = tqdm(total=len(jobs), desc=desc, unit="job") if desc and jobs else None
    try:
        if workers <= 1 or len(jobs) <= 1:
            return [_counted(bar, fn(j)) for j in jobs]
        with _local_pool(workers, len(jobs)) as pool:
            futures = [pool.submit(fn, j) for j in jobs]
            return [_counted(bar, f.result()) for f in futures]
    finally:
        if bar is not None:
            bar.close()


def _counted(bar, result):
    if bar is not None:
        bar.update()
    return result


def stop_pool(pool):
    """Cancel the queued tasks and end the workers at once: they ignore Ctrl-C, so the ones
    running would finish their impacts (seconds to minutes) before the interpreter can exit,
    their rows lost all the same, and a second Ctrl-C during that wait would hang the exit."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        if proc.is_alive():
            proc.terminate()
    for proc in processes:
        proc.join(timeout=5)


def lattice_order(task: Task) -> tuple:
    """The order the tasks run in: those of one lattice next to each other, so that a worker
    builds a lattice and estimates its springs' frequency once for all its angles and speeds
    (:func:`latticeimpact.model.lattice.disk_lattice`'s cache,
    :func:`latticeimpact.model.system.springs_omega`).  No result depends on the order."""
    return (task.preset, repr(task.changes), task.seed)


def run_tasks(tasks, store: Store | None = None, workers: int | None = None,
              progress: bool = False, desc: str = "impacts", scheduler=None) -> list[dict]:
    """Run the tasks not yet in ``store`` and return the rows of all ``tasks``, in order.

    They run on ``workers`` local processes (default: all cores), or on a Dask distributed
    cluster when ``scheduler`` is an address (``tcp://...``) or a ``distributed.Client``.
    Each row is stored as soon as its impact finishes.
    """
    if workers is not None and workers < 1:       # 0 is not "all cores": None is
        raise ValueError(f"workers must be >= 1, got {workers}")
    tasks = list(tasks)
    done = store.load() if store is not None else {}
    todo = sorted((t for t in {t.key: t for t in tasks}.values() if t.key not in done),
                  key=lattice_order)
    workers = workers if workers is not None else os.cpu_count() or 1
    bar = None
    if progress and todo:
        bar = tqdm(total=len(todo), desc=desc, unit="impact")
    try:
        for row in _finished(todo, workers, scheduler):
            done[row["key"]] = row
            if store is not None:
                store.append(row)
            if bar is not None:
                bar.update()
    finally:
        if bar is not None:
            bar.close()
    return [done[t.key] for t in tasks]


# ---------------------------------------------------------------------------------------------
# the sweep command

def _result_columns():
    names = [f.name for f in dc_fields(ImpactResult) if f.name not in ("history", "frames",
                                                                        "energy_budget")]
    budget = [f"budget_{k}" for k in ("e_trans", "e_rot", "e_disk_internal", "e_wall",
                                      "e_contact", "e_total", "e_normal", "e_tangential")]
    task = [f"task_{f.name}" for f in dc_fields(Task) if f.name != "step_budget"]
    return ["key", "status"] + task + names + budget + ["error"]


ROW_COLUMNS = _result_columns()
SUMMARY_FIELDS = ("cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "x_a", "x_c",
                  "tan_alpha_lattice", "tan_alpha_chord", "energy_error", "edge_margin",
                  "wall_time_s")


def parse_values(text: str, name: str, example: str) -> list[float]:
    """``"a,b,c"`` or ``"START:STOP:N"`` (N evenly spaced values, both ends included)."""
    try:
        if ":" in text:
            start, stop, n = text.split(":")
            n = int(n)
            if not 1 <= n <= MAX_SWEEP:
                raise ValueError
            values = list(np.linspace(float(start), float(stop), n)) if n > 1 else [float(start)]
        else:
            values = [float(a) for a in text.split(",") if a.strip()]
    except ValueError:
        raise ValueError(f"{name} must be a list like {example} or START:STOP:N with "
                         f"1 <= N <= {MAX_SWEEP}, got {text!r}")
    if not values:
        raise ValueError(f"{name} must name at least one value")
    return values


MAX_SWEEP = 10_000_000
"""The most impacts one sweep command takes (its task list is built in memory)."""


def parse_angles(text: str) -> list[float]:
    """Angles in degrees, ``"0,30,45"`` or ``"START:STOP:N"``, each in [0, 90)."""
    angles = parse_values(text, "angles", "0,30,45")
    for a in angles:
        if not (np.isfinite(a) and 0.0 <= a < 90.0):
            raise ValueError(f"angles must be in [0, 90) degrees, got {a}")
    return [round(float(a), 9) for a in angles]


def parse_psi1(text: str) -> list[float]:
    """Angles given as Psi1 = tan(angle), ``"0,1,5"`` or ``"START:STOP:N"``, each finite and
    >= 0; returns the angles in degrees."""
    values = parse_values(text, "psi1", "0,1,5")
    for p in values:
        if not (np.isfinite(p) and p >= 0.0):
            raise ValueError(f"psi1 values must be finite and >= 0, got {p}")
    return [round(float(np.degrees(np.arctan(p))), 9) for p in values]


def sweep_tasks(preset_name, angles, samples, seed, **numerics) -> list[Task]:
    return [Task(preset=preset_name, seed=sample_seed(seed, a, s), angle_deg=a, sample=s,
                 **numerics)
            for a in angles for s in range(samples)]


OUTCOMES = ("valid", "edge_limited", "slid_off", "punched_through", "capped", "failed")


def outcome(row) -> str:
    """What became of one impact: ``valid`` (separated, contact at least ``EDGE_MARGIN_MIN``
    from the wall's fixed sides), ``edge_limited`` (separated, but closer), ``slid_off`` (the
    disk left the wall sideways), ``punched_through`` (it passed through the wall), ``capped``
    (the time cap came first) or ``failed`` (refused or diverged).  Only ``valid`` impacts
    enter the means."""
    if row.get("status") != "ok":
        return "failed"
    if not row.get("separated"):
        for kind in ("slid_off", "punched_through"):
            if row.get(kind):
                return kind
        return "capped"
    margin = row.get("edge_margin")
    return "valid" if margin is not None and margin >= EDGE_MARGIN_MIN else "edge_limited"


def aggregate(rows, fields=SUMMARY_FIELDS, by="task_angle_deg") -> list[dict]:
    """Per value of ``by``: ``count`` valid impacts of ``total``, the count of each other
    :data:`OUTCOMES` (and ``not_separated``, slid off or capped), and each field's mean, sd
    and se over the valid impacts (``f``,
    ``f_sd``, ``f_se``; None where undefined).  The sweep summary and the report both use it."""
    groups = {}
    for row in rows:
        groups.setdefault(row[by], []).append(row)
    out = []
    for key in sorted(groups):
        g = groups[key]
        kinds = [outcome(r) for r in g]
        ok = [r for r, k in zip(g, kinds) if k == "valid"]
        entry = {by: key, "count": len(ok), "total": len(g),
                 **{k: kinds.count(k) for k in OUTCOMES[1:]}}
        entry["not_separated"] = entry["slid_off"] + entry["punched_through"] + entry["capped"]
        for f in fields:
            v = np.array([r[f] for r in ok if r.get(f) is not None], dtype=float)
            entry[f] = float(v.mean()) if len(v) else None
            entry[f + "_sd"] = float(v.std(ddof=1)) if len(v) > 1 else None
            entry[f + "_se"] = entry[f + "_sd"] / math.sqrt(len(v)) if len(v) > 1 else None
        out.append(entry)
    return out


SWEEP_PARAMETERS = ("preset", "speed", "integrator", "dt", "changes", "allow_unstable")
"""The task fields that make one sweep's impacts one population: a summary line pools the
valid impacts of one angle that agree on all of them."""


def psi1_of(angle_deg: float) -> float:
    """``tan(angle)``, to the 10 significant digits that a stored angle (rounded to 1e-9
    degrees) determines."""
    return float(f"{math.tan(math.radians(angle_deg)):.10g}")


def summarise(rows) -> list[dict]:
    """:func:`aggregate` per population (:data:`SWEEP_PARAMETERS`) and angle, with
    ``psi1 = tan(angle)``; each line starts with its population's parameters."""
    groups = {}
    for row in rows:
        key = tuple(json.dumps(row.get(f"task_{f}")) for f in SWEEP_PARAMETERS)
        groups.setdefault(key, []).append(row)
    out = []
    for key in sorted(groups):
        first = groups[key][0]
        head = {f: first.get(f"task_{f}") for f in SWEEP_PARAMETERS}
        for e in aggregate(groups[key]):
            angle = e.pop("task_angle_deg")
            out.append({**head, "angle_deg": angle, "psi1": psi1_of(angle), **e})
    return out


def write_outputs(store: Store, rows, directory) -> dict:
    """Sorted results (CSV, and Parquet when pyarrow is installed) and the summary
    (:func:`summarise`) of ``rows``, one row per impact."""
    directory = Path(directory)
    rows = sorted({r["key"]: r for r in rows}.values(),
                  key=lambda r: (r["task_angle_deg"], r["task_sample"], r["key"]))
    store.write_csv(directory / "results.csv", rows)
    written = {"csv": str(directory / "results.csv")}
    try:
        import pyarrow as pa                   # the optional 'dist' extra
        import pyarrow.parquet as pq
        table = pa.table({c: [r.get(c) for r in rows] for c in ROW_COLUMNS})
        tmp = directory / "results.parquet.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, directory / "results.parquet")
        written["parquet"] = str(directory / "results.parquet")
    except ImportError:
        pass
    summary = summarise(rows)
    cols = list(summary[0]) if summary else list(SWEEP_PARAMETERS) + ["angle_deg", "psi1"]
    write_atomic(directory / "summary.csv",
                  csv_line(cols) + "".join(csv_line([e[c] for c in cols]) for e in summary))
    written["summary"] = str(directory / "summary.csv")
    return {"files": written, "summary": summary}


PARAMETERS_FILE = "sweep.json"
"""A sweep store's record of the parameters of every sweep that wrote into it."""


def sweep_parameters(tasks, seed) -> dict:
    """The parameters that make a sweep's tasks one population, and its sweep seed (angles
    and samples only extend a sweep)."""
    t = asdict(tasks[0])
    return {**{f: (list(map(list, t[f])) if f == "changes" else t[f])
               for f in SWEEP_PARAMETERS}, "seed": seed}


def check_parameters(directory, parameters: dict, merge: bool) -> None:
    """Refuse (``ValueError``) a sweep whose parameters differ from those recorded in
    ``directory/sweep.json``, unless ``merge``; record them (with ``merge``, beside the
    others).  A store made before the record existed is read from its first row."""
    path = Path(directory) / PARAMETERS_FILE
    known = json.loads(path.read_text())["sweeps"] if path.exists() else []
    if not known:
        rows = Store(directory).load()
        if rows:
            first = next(iter(rows.values()))
            old = {f: first.get(f"task_{f}") for f in SWEEP_PARAMETERS}
            old["changes"] = json.loads(old["changes"]) if old["changes"] else []
            known = [{**old, "seed": parameters["seed"]}]     # its seed is not stored
    if parameters in known:
        return
    if known and not merge:
        differ = [f"{k} {known[-1].get(k)!r} -> {v!r}" for k, v in parameters.items()
                  if known[-1].get(k) != v]
        raise ValueError(f"{directory} holds a sweep with other parameters "
                         f"({'; '.join(differ)}); use another --out, or --merge to add these "
                         "impacts to it (the summary then has a line per parameter set)")
    write_atomic(path, json.dumps({"sweeps": known + [parameters]}, indent=1) + "\n")


def check_tasks(tasks):
    """Plan the task with the longest free flight (the largest angle) as
    :func:`latticeimpact.model.numerics.plan` does, so that a sweep refuses at once (an
    unstable dt, a run past its step budget) what each of its impacts would refuse; returns
    that :class:`~latticeimpact.model.numerics.Plan` (the sweep's estimate per impact)."""
    worst = max(tasks, key=lambda t: t.angle_deg)
    return plan(worst.scene(), worst.numerics())
