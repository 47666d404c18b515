"""Writing runs to disk: a ParaView time series through meshio, histories as CSV, the JSON.

``save_run(result, directory)`` writes

- ``trajectory.pvd``: a ParaView collection of ``frames/frame_NNNNN.vtu`` (one per kept frame),
  each with the particles as points (z = 0), every bond as a line cell, and point data
  ``velocity`` (3-vectors), ``body`` (0 disk, 1 wall) and ``fixed`` (1 if not integrated);
- ``history.csv``: the recorded time histories (columns of ``latticeimpact.observables.COLUMNS``);
- ``result.json``: the same object as ``python -m latticeimpact impact --json``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from xml.sax.saxutils import quoteattr

import meshio
import numpy as np

from .observables import COLUMNS
from .simulate import ImpactResult
from .system import build_system


def _atomic_write_text(path: Path, text: str):
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def save_run(result: ImpactResult, scene, directory) -> Path:
    """Write ``result`` of ``scene`` into ``directory`` (created); return the directory."""
    out = Path(directory)
    (out / "frames").mkdir(parents=True, exist_ok=True)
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
        entries.append(f'    <DataSet timestep="{t:.6g}" part="0" file={quoteattr(name)}/>')
    pvd = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
           + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    _atomic_write_text(out / "trajectory.pvd", pvd)
    hist = np.column_stack([result.history[c] for c in COLUMNS])
    np.savetxt(out / "history.csv", hist, delimiter=",", header=",".join(COLUMNS),
               comments="", fmt="%.10g")
    _atomic_write_text(out / "result.json", json.dumps(result.to_dict(), indent=2) + "\n")
    return out
