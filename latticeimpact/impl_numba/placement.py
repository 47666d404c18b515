"""The lattice builder's one kernel: random sequential addition on a cell grid
(:mod:`latticeimpact.model.lattice` draws the candidates and keeps the grid)."""

from __future__ import annotations

import numpy as np

from .conf import kernel


@kernel
def rsa_accept(points, count, target, candidates, d_min, grid, cell, x0, y0):
    """Accept candidates in order while they keep ``d_min`` from every particle.

    ``grid`` is a (gx, gy) int64 array of particle indices (-1 = empty) with cells of size
    ``cell <= d_min / sqrt(2)``, so each cell holds at most one particle.  Returns the new count.
    """
    gx, gy = grid.shape
    reach = int(np.ceil(d_min / cell))
    d2 = d_min * d_min
    for k in range(candidates.shape[0]):
        if count >= target:
            break
        x = candidates[k, 0]
        y = candidates[k, 1]
        ci = int((x - x0) / cell)
        cj = int((y - y0) / cell)
        ok = True
        for i in range(max(ci - reach, 0), min(ci + reach + 1, gx)):
            for j in range(max(cj - reach, 0), min(cj + reach + 1, gy)):
                p = grid[i, j]
                if p >= 0:
                    dx = points[p, 0] - x
                    dy = points[p, 1] - y
                    if dx * dx + dy * dy < d2:
                        ok = False
                        break
            if not ok:
                break
        if ok:
            points[count, 0] = x
            points[count, 1] = y
            grid[ci, cj] = count
            count += 1
    return count
