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
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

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
    integrator: str = "forest-ruth"
    dt: float = 1e-3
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
    """Finished impacts in ``directory/results.jsonl``, one JSON object per line."""

    def __init__(self, directory):
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.path = self.directory / "results.jsonl"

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


def _initialise_worker():
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")


def run_tasks(tasks, store: Store | None = None, workers: int | None = None,
              progress: bool = False, desc: str = "impacts") -> list[dict]:
    """Run the tasks not yet in ``store`` on ``workers`` processes (default: all cores).

    Returns the rows of all ``tasks`` in their order.  Each row is stored as soon as its impact
    finishes.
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
        if workers == 1 or len(todo) <= 1:
            for t in todo:
                row = run_task(t)
                done[t.key] = row
                if store is not None:
                    store.append(row)
                if bar is not None:
                    bar.update()
        elif todo:
            with ProcessPoolExecutor(max_workers=min(workers, len(todo)),
                                     initializer=_initialise_worker) as pool:
                futures = {pool.submit(run_task, t): t for t in todo}
                for fut in as_completed(futures):
                    row = fut.result()
                    done[row["key"]] = row
                    if store is not None:
                        store.append(row)
                    if bar is not None:
                        bar.update()
    finally:
        if bar is not None:
            bar.close()
    return [done[t.key] for t in tasks]
