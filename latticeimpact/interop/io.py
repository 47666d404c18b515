"""Files: a run as a ParaView time series through meshio, histories as CSV and the JSON; and
the file handling the rest of the package shares (the check that a directory is writable,
atomic writes, one CSV line of numbers).

``save_run(result, directory)`` writes

- ``trajectory.pvd``: a ParaView collection of ``frames/frame_NNNNN.vtu`` (one per kept frame),
  each with the particles as points (z = 0), every bond as a line cell, and point data
  ``velocity`` (3-vectors), ``body`` (0 disk, 1 wall) and ``fixed`` (1 if not integrated);
- ``history.csv``: the recorded time histories (columns of
  ``latticeimpact.impl_numba.COLUMNS``);
- ``result.json``: the same object as ``python -m latticeimpact impact --json``.
"""

from __future__ import annotations

import contextlib
import csv
import html
import io
import json
import os
from pathlib import Path

import numpy as np

from latticeimpact.impl_numba import COLUMNS
from latticeimpact.model.system import build_system


def write_atomic(path, text: str):
    """Write ``text`` to ``path`` through a temporary file and a rename, so that a reader
    never sees half a file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def check_writable(path, name="path"):
    """Check, before any work starts, that ``path`` is a directory where files can be
    written (or can be made one); ``ValueError`` naming the path and the reason otherwise.
    It leaves nothing behind: the directories it makes to try are removed again, so that a
    command refused later has written nothing."""
    directory = Path(path)
    made = []
    try:
        for parent in reversed([directory, *directory.parents]):
            if not parent.exists():
                parent.mkdir()
                made.append(parent)
        probe = directory / ".write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise ValueError(f"{name} {str(path)!r} is not a writable directory: "
                         f"{exc.strerror or exc}") from None
    finally:
        for d in reversed(made):
            with contextlib.suppress(OSError):
                d.rmdir()


def csv_line(values) -> str:
    """One CSV line: None as an empty field, numbers (NumPy's too) as plain decimal numbers,
    the rest as text, quoted where needed."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(v) for v in values])
    return buf.getvalue()


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return str(bool(v))
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return v


def save_run(result, scene, directory) -> Path:
    """Write ``result`` (an :class:`~latticeimpact.runs.simulate.ImpactResult` with its
    frames) of ``scene`` into ``directory`` (created); return the directory."""
    import meshio            # start-up: loaded only when a run is saved (~55 ms)

    out = Path(directory)
    (out / "frames").mkdir(parents=True, exist_ok=True)
    for old in (out / "frames").glob("frame_*.vtu"):     # a run saved here before
        old.unlink()
    system = build_system(scene)
    lines = [system.disk.bonds]
    if system.wall is not None:
        lines.append(system.wall_index[system.wall.bonds])
    cells = [("line", np.concatenate(lines).astype(np.int64))]
    body = np.zeros(system.n, dtype=np.int32)
    body[system.nd:] = 1
    fixed = np.ones(system.n, dtype=np.int32)
    fixed[system.mobile] = 0
    entries = []
    for k, (t, pos, vel) in enumerate(result.frames):
        name = f"frames/frame_{k:05d}.vtu"
        pts = np.column_stack([pos, np.zeros(len(pos))])
        vel3 = np.column_stack([vel, np.zeros(len(vel))])
        meshio.Mesh(pts, cells, point_data={"velocity": vel3, "body": body, "fixed": fixed}
                    ).write(out / name)
        entries.append(f'    <DataSet timestep="{t:.6g}" part="0" file="{html.escape(name)}"/>')
    pvd = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
           + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    write_atomic(out / "trajectory.pvd", pvd)
    hist = np.column_stack([result.history[c] for c in COLUMNS])
    np.savetxt(out / "history.csv", hist, delimiter=",", header=",".join(COLUMNS),
               comments="", fmt="%.10g")
    write_atomic(out / "result.json", json.dumps(result.to_dict(), indent=2) + "\n")
    return out
