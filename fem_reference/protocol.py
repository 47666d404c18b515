"""The band-test protocol, shared by the FEM band test and the lattice's (docs/conventions.md).

A strip ``[0, L] x [-w/2, w/2]`` is pulled axially by its grips to the strain ``STRAIN``:

- ``clamped`` grips: the left grip is fixed, the right one moved by ``(eps L, 0)``;
- ``sliding`` grips: only the axial displacement of the grips is imposed.

Strains come from a least-squares fit ``u_x = a + e_xx x + c y``, ``u_y = b + e_yy y + d x``
over the gauge section (the middle third of the length), or over the whole strip;
``nu = -e_yy / e_xx`` and ``E = (F / w) / e_xx``.
"""

from __future__ import annotations

import numpy as np

GRIPS = ("clamped", "sliding")
STRAIN = 1e-3
ASPECT_RANGE = (0.25, 100.0)
"""The band's length over width that both band tests take: a band shorter than a quarter of
its width has no gauge section away from its grips, one longer than 100 widths nothing the
protocol's bias needs."""


def check_aspect(aspect):
    """``ValueError`` unless ``aspect`` lies in :data:`ASPECT_RANGE`."""
    lo, hi = ASPECT_RANGE
    if not (isinstance(aspect, (int, float)) and np.isfinite(aspect) and lo <= aspect <= hi):
        raise ValueError(f"aspect must be in [{lo:g}, {hi:g}] (length over width), got {aspect}")


def strain_fit(x, u):
    """Least-squares ``(e_xx, e_yy)`` of displacements ``u`` (m, 2) at points ``x`` (m, 2)."""
    A = np.column_stack([np.ones(len(x)), x[:, 0], x[:, 1]])
    cx = np.linalg.lstsq(A, u[:, 0], rcond=None)[0]
    cy = np.linalg.lstsq(A, u[:, 1], rcond=None)[0]
    return float(cx[1]), float(cy[2])


def gauge_mask(x, length):
    """The middle third of the length: the gauge section, away from the grips."""
    return (x >= length / 3) & (x <= 2 * length / 3)
