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
import os
import sys
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from .integrators import DEFAULT_INTEGRATOR
from .scene import EDGE_MARGIN_MIN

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

    @property
    def key(self) -> str:
        text = json.dumps(asdict(self), sort_keys=True, default=list)
        return hashlib.sha1(text.encode()).hexdigest()[:16]

    def scene(self):
        from .scene import preset
        changes = dict(self.changes, angle_deg=self.angle_deg)
        if self.speed is not None:
            changes["speed"] = self.speed
        return preset(self.preset, seed=self.seed, **changes)

    def numerics(self):
        from .simulate import Numerics
        return Numerics(integrator=self.integrator, dt=self.dt,
                        allow_unstable=self.allow_unstable)


def run_task(task: Task) -> dict:
    """Run one task; the row holds every field of the impact JSON plus the task's fields.

    A refused or diverged run is a result too: its row has ``status`` ``refused`` or
    ``diverged`` and the message, and no observables.
    """
    from .simulate import DivergenceError, run_impact

    row = {"key": task.key, **{f"task_{k}": v for k, v in asdict(task).items()}}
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
        if self.csv_columns:
            self._sync_csv()

    def _csv_line(self, row):
        import csv
        import io
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(
            ["" if row.get(c) is None else row.get(c) for c in self.csv_columns])
        return buf.getvalue()

    def _sync_csv(self):
        rows = list(self.load().values())
        lines = 0
        if self.csv_path.exists():
            with open(self.csv_path, encoding="utf-8") as fh:
                text = fh.read()
            lines = text.count("\n") - 1 if text.endswith("\n") else -1
        if lines != len(rows):
            self.write_csv(self.csv_path, rows)

    def write_csv(self, path, rows):
        """Write ``rows`` as CSV atomically (temporary file, then rename)."""
        tmp = Path(str(path) + ".tmp")
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(",".join(self.csv_columns) + "\n")
            for row in rows:
                fh.write(self._csv_line(row))
        os.replace(tmp, path)

    def load(self) -> dict:
        """``{key: row}`` of every complete line; a torn last line is skipped."""
        rows = {}
        if not self.path.exists():
            return rows
        with open(self.path, encoding="utf-8") as fh:
            for line in fh:
                if not line.endswith("\n"):
                    log.warning("skipping a torn last line in %s", self.path)
                    break
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    log.warning("skipping an unreadable line in %s", self.path)
                    continue
                rows[row["key"]] = row
        return rows

    def append(self, row: dict) -> None:
        line = json.dumps(row, sort_keys=True) + "\n"
        with open(self.path, "a", encoding="utf-8") as fh:
            fh.write(line)
            fh.flush()
            os.fsync(fh.fileno())
        if self.csv_columns:
            with open(self.csv_path, "a", encoding="utf-8") as fh:
                fh.write(self._csv_line(row))
                fh.flush()


def _initialise_worker():
    """Workers run serial kernels and leave Ctrl-C to the parent, which stops the sweep."""
    import signal

    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)


class ClusterError(RuntimeError):
    """The Dask cluster could not be reached or could not run the tasks."""


CONNECT_TIMEOUT_S = 10


def _finished(todo, workers, scheduler):
    """Yield the row of every task in ``todo`` as it finishes."""
    if scheduler is not None:
        try:
            from distributed import Client, as_completed as dask_completed
        except ImportError as exc:
            raise ClusterError("--scheduler needs dask.distributed: install the 'dist' extra "
                               "(pip install 'latticeimpact[dist]')") from exc
        hint = ("latticeimpact (with its 'dist' extra) must be installed on the scheduler and "
                "on every worker")
        try:
            client = (scheduler if isinstance(scheduler, Client)
                      else Client(scheduler, timeout=f"{CONNECT_TIMEOUT_S}s"))
        except (OSError, TimeoutError) as exc:
            text = " ".join(str(exc).split())
            raise ClusterError(f"cannot reach the Dask scheduler at {scheduler}: {text}") from exc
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
        pool = ProcessPoolExecutor(max_workers=min(workers, len(todo)),
                                   initializer=_initialise_worker)
        try:
            for fut in as_completed([pool.submit(run_task, t) for t in todo]):
                yield fut.result()
        except BaseException:          # Ctrl-C or a failure: drop the queue, keep the store
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        pool.shutdown()


def run_tasks(tasks, store: Store | None = None, workers: int | None = None,
              progress: bool = False, desc: str = "impacts", scheduler=None) -> list[dict]:
    """Run the tasks not yet in ``store`` and return the rows of all ``tasks``, in order.

    They run on ``workers`` local processes (default: all cores), or on a Dask distributed
    cluster when ``scheduler`` is an address (``tcp://...``) or a ``distributed.Client``.
    Each row is stored as soon as its impact finishes.
    """
    tasks = list(tasks)
    done = store.load() if store is not None else {}
    todo = [t for t in {t.key: t for t in tasks}.values() if t.key not in done]
    workers = workers or os.cpu_count() or 1
    bar = None
    if progress and todo:
        from tqdm import tqdm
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
    from dataclasses import fields as dc_fields

    from .simulate import ImpactResult

    names = [f.name for f in dc_fields(ImpactResult) if f.name not in ("history", "frames",
                                                                        "energy_budget")]
    budget = [f"budget_{k}" for k in ("e_trans", "e_rot", "e_disk_internal", "e_wall",
                                      "e_contact", "e_total")]
    task = [f"task_{f.name}" for f in dc_fields(Task)]
    return ["key", "status"] + task + names + budget + ["error"]


ROW_COLUMNS = _result_columns()
SUMMARY_FIELDS = ("cor", "mu", "J_n", "J_t", "spin_after", "contact_duration", "x_a", "x_c",
                  "tan_alpha_lattice", "tan_alpha_chord", "energy_error", "edge_margin",
                  "wall_time_s")


def _parse_values(text: str, name: str, example: str) -> list[float]:
    """``"a,b,c"`` or ``"START:STOP:N"`` (N evenly spaced values, both ends included)."""
    try:
        if ":" in text:
            start, stop, n = text.split(":")
            n = int(n)
            if n < 1:
                raise ValueError
            values = list(np.linspace(float(start), float(stop), n)) if n > 1 else [float(start)]
        else:
            values = [float(a) for a in text.split(",") if a.strip()]
    except ValueError:
        raise ValueError(f"{name} must be a list like {example} or START:STOP:N, got {text!r}")
    if not values:
        raise ValueError(f"{name} must name at least one value")
    return values


MAX_SWEEP = 10_000_000
"""The most impacts one sweep command takes (its task list is built in memory)."""


def check_writable(path, name="path"):
    """Create directory ``path`` if needed and check that files can be written there;
    ``ValueError`` naming the path and the reason otherwise (before any work starts)."""
    directory = Path(path)
    try:
        directory.mkdir(parents=True, exist_ok=True)
        probe = directory / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise ValueError(f"{name} {str(path)!r} is not a writable directory: "
                         f"{exc.strerror or exc}") from None


def parse_angles(text: str) -> list[float]:
    """Angles in degrees, ``"0,30,45"`` or ``"START:STOP:N"``, each in [0, 90)."""
    angles = _parse_values(text, "angles", "0,30,45")
    for a in angles:
        if not (np.isfinite(a) and 0.0 <= a < 90.0):
            raise ValueError(f"angles must be in [0, 90) degrees, got {a}")
    return [round(float(a), 9) for a in angles]


def parse_psi1(text: str) -> list[float]:
    """Angles given as Psi1 = tan(angle), ``"0,1,5"`` or ``"START:STOP:N"``, each finite and
    >= 0; returns the angles in degrees."""
    values = _parse_values(text, "psi1", "0,1,5")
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
            entry[f + "_se"] = entry[f + "_sd"] / np.sqrt(len(v)) if len(v) > 1 else None
        out.append(entry)
    return out


def summarise(rows) -> list[dict]:
    """:func:`aggregate` per angle, with ``psi1 = tan(angle)``."""
    out = []
    for e in aggregate(rows):
        angle = e.pop("task_angle_deg")
        out.append({"angle_deg": angle, "psi1": float(np.tan(np.radians(angle))), **e})
    return out


def write_outputs(store: Store, rows, directory) -> dict:
    """Sorted results (CSV, and Parquet when pyarrow is installed) and the per-angle summary."""
    directory = Path(directory)
    rows = sorted(rows, key=lambda r: (r["task_angle_deg"], r["task_sample"]))
    store.write_csv(directory / "results.csv", rows)
    written = {"csv": str(directory / "results.csv")}
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
        table = pa.table({c: [r.get(c) for r in rows] for c in ROW_COLUMNS})
        tmp = directory / "results.parquet.tmp"
        pq.write_table(table, tmp)
        os.replace(tmp, directory / "results.parquet")
        written["parquet"] = str(directory / "results.parquet")
    except ImportError:
        pass
    summary = summarise(rows)
    cols = list(summary[0]) if summary else ["angle_deg"]
    tmp = directory / "summary.csv.tmp"
    with open(tmp, "w", encoding="utf-8") as fh:
        fh.write(",".join(cols) + "\n")
        for e in summary:
            fh.write(",".join("" if e[c] is None else repr(e[c]) for c in cols) + "\n")
    os.replace(tmp, directory / "summary.csv")
    written["summary"] = str(directory / "summary.csv")
    return {"files": written, "summary": summary}


def main(args) -> int:
    from .integrators import scheme
    from .scene import WALL_TO_DISK_STIFFNESS, preset as get_preset

    from .cli import scene_changes

    get_preset(args.preset)                       # validates the name
    scheme(args.integrator)
    angles = parse_angles(args.angles) if args.angles is not None else parse_psi1(args.psi1)
    for name in ("samples", "workers"):
        v = getattr(args, name)
        if v is not None and v < 1:
            raise ValueError(f"{name} must be >= 1, got {v}")
    if args.seed < 0:
        raise ValueError(f"seed must be >= 0, got {args.seed}")
    if args.dt is not None and not (np.isfinite(args.dt) and args.dt > 0):
        raise ValueError(f"dt must be > 0, got {args.dt}")
    numerics = dict(dt=args.dt, integrator=args.integrator)
    changes = scene_changes(args)
    if "speed" in changes:
        if not (np.isfinite(changes["speed"]) and changes["speed"] > 0):
            raise ValueError(f"speed must be > 0, got {changes['speed']}")
        numerics["speed"] = changes.pop("speed")
    if changes["wall_ratio"] == WALL_TO_DISK_STIFFNESS:
        del changes["wall_ratio"]                 # the default: keep the tasks' keys as before
    if changes:
        numerics["changes"] = tuple(sorted(changes.items()))
    if len(angles) * args.samples > MAX_SWEEP:
        raise ValueError(f"a sweep of {len(angles)} angles x {args.samples} samples = "
                         f"{len(angles) * args.samples} impacts exceeds the limit of {MAX_SWEEP}; "
                         "split it into several sweeps")
    check_writable(args.out, "out")
    tasks = sweep_tasks(args.preset, angles, args.samples, args.seed, **numerics)
    store = Store(args.out, csv_columns=ROW_COLUMNS)
    have = len(set(store.load()) & {t.key for t in tasks})
    print(f"sweep   {len(tasks)} impacts of {args.preset} ({len(angles)} angles x "
          f"{args.samples} samples): {have} already in {args.out}, {len(tasks) - have} to run",
          flush=True)
    try:
        rows = run_tasks(tasks, store, workers=args.workers, progress=True,
                         desc=f"sweep {args.preset}", scheduler=args.scheduler)
    except KeyboardInterrupt:
        saved = len(set(store.load()) & {t.key for t in tasks})
        print(f"interrupted: {saved} of {len(tasks)} impacts are saved in {args.out}; resume "
              f"with: python -m latticeimpact {' '.join(sys.argv[1:])}", file=sys.stderr)
        return 130
    out = write_outputs(store, rows, args.out)
    print(f"sweep   {len(tasks)} impacts ({len(tasks) - have} run now, {have} reused) in "
          f"{args.out}")
    for e in out["summary"]:
        m, se = e["cor"], e["cor_se"]
        others = ", ".join(f"{e[k]} {k.replace('_', ' ')}" for k in OUTCOMES[1:] if e[k])
        print(f"  angle {e['angle_deg']:7.3f}  Psi1 {e['psi1']:7.3f}  n={e['count']:4d}  "
              f"e = {'n/a' if m is None else f'{m:.4f}'} +- "
              f"{'n/a' if se is None else f'{se:.4f}'} (se)"
              + (f"  [left out: {others}]" if others else ""))
    if any(e["edge_limited"] for e in out["summary"]):
        print(f"note: edge-limited impacts came within {EDGE_MARGIN_MIN:g} R of the wall's fixed "
              "sides (the wall is too narrow for them) and are left out of the means")
    return 0
