"""The run's set-up: what it ran on and with, and where its time went (the report's last
section)."""

from __future__ import annotations

import platform
import subprocess
from pathlib import Path

import matplotlib
import numba
import numpy as np
import scipy
import skfem

from latticeimpact.model.scene import preset
from latticeimpact.runs.bench import machine

from .. import html as H


def commit() -> str:
    """The git commit of this tree (``-dirty`` with uncommitted changes), or ``unknown``."""
    root = Path(__file__).resolve().parent.parent
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, capture_output=True, text=True).stdout.strip() != ""
        return sha + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def versions() -> dict:
    """The versions of Python and of the libraries the numbers depend on."""
    return {"python": platform.python_version(), "numpy": np.__version__,
            "numba": numba.__version__, "scipy": scipy.__version__,
            "scikit-fem": getattr(skfem, "__version__", "unknown"),
            "matplotlib": matplotlib.__version__}


def setup(prof, first, section_time, machine_info=None):
    """The run's set-up: the profile's sizes, versions, machine (``machine_info``, else
    :func:`~latticeimpact.runs.bench.machine`'s), the dimensionless groups of the first
    calibrated impact, and each section's compute time."""
    wall = preset(prof.preset).wall
    return {"preset": prof.preset, "samples": prof.cal.samples,
            "wall_size": [wall.width, wall.height],
            "regime_samples": prof.regime_samples, "psi1": list(prof.cal.psis),
            "versions": versions(),
            "machine": machine_info or machine(),
            "dimensionless_groups": {k: first[k] for k in (
                "v0_over_c_disk", "v0_over_c_wall", "k_wall_over_k_disk",
                "rc_over_l_disk", "rc_over_l_wall", "n_disk", "n_wall")},
            "section_time_s": section_time}


def section(r):
    """Section 10: the set-up, the versions and the compute time of each section."""
    s = r["setup"]
    return H.section(
        "setup", "10. Set-up, versions and compute time",
        H.table([{"k": k, "v": v} for k, v in s["dimensionless_groups"].items()],
                [H.col("dimensionless group", "k", ""), H.col("value", "v", "", 4)],
                caption="At the calibrated speed"),
        H.table([{"k": k, "v": v} for k, v in s["section_time_s"].items()],
                [H.col("section", "k", ""), H.col("compute time (s)", "v", "summed over "
                                                  "impacts; wall time for the FEM and band")]),
        f"<p class='legend'>{', '.join(f'{k} {v}' for k, v in s['versions'].items())}; "
        f"{s['machine']['platform']}.</p>")
