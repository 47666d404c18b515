"""The FEM's compiled kernels: the elastic disk's node-to-segment contact, one step's.

The elastic disk's step is short (its own stiffness), so a collision takes ~10^4 steps, each
with a contact problem of the slaves near the wall (tens of them, a few touching) and their
master nodes: :func:`segments` finds each slave's segment, normal, gap and slip, and
:func:`segment_newton` solves for the multipliers.  Each slave's constraint rows keep their
four entries (its segment's two nodes, two components each), and the Newton system is solved
on the master degrees of freedom that a touching slave reaches: on every other one the
Jacobian is the identity, so its step is ``-r`` exactly.  The iteration is the one
:func:`fem_reference.elastic_disk.segment_contact_multipliers` documents.  The kernels use
loops rather than array expressions, which numba would compile into a loop each.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _rows(n, t, a, b, xi):
    """Each slave's four degrees of freedom (k, 4) and its normal and tangential rows'
    entries there (k, 4): the shape functions ``(1 - xi, xi)`` times ``n`` and ``t``."""
    k = len(xi)
    dof, rn, rt = np.empty((k, 4), np.int64), np.empty((k, 4)), np.empty((k, 4))
    for s in range(k):
        w = (1.0 - xi[s], xi[s])
        node = (a[s], b[s])
        for j in range(2):
            for d in range(2):
                dof[s, 2 * j + d] = 2 * node[j] + d
                rn[s, 2 * j + d] = w[j] * n[s, d]
                rt[s, 2 * j + d] = w[j] * t[s, d]
    return dof, rn, rt


@njit(cache=True, nogil=True)
def _residual(c, dof, rn, rt, gap, slip, k_s, winv, friction):
    """``r(c)`` and the slaves' ``lambda_n``, ``lambda_t``, ``on``, ``stick`` and the
    tangential trial at the corrections ``c``."""
    k = len(gap)
    ln, lt, lt_trial = np.zeros(k), np.zeros(k), np.zeros(k)
    on, stick = np.zeros(k, np.bool_), np.zeros(k, np.bool_)
    push = np.zeros(len(c))
    for s in range(k):
        wn = wt = 0.0
        for e in range(4):
            wn += rn[s, e] * c[dof[s, e]]
            wt += rt[s, e] * c[dof[s, e]]
        trial = k_s[s] * (wn - gap[s])
        if trial > 0:
            on[s], ln[s] = True, trial
        if friction > 0:
            lt_trial[s] = k_s[s] * (wt - slip[s])
            cone = friction * ln[s]
            stick[s] = on[s] and abs(lt_trial[s]) <= cone
            lt[s] = lt_trial[s] if stick[s] else np.sign(lt_trial[s]) * cone
        for e in range(4):
            push[dof[s, e]] += rn[s, e] * ln[s] + rt[s, e] * lt[s]
    r = np.empty(len(c))
    for d in range(len(c)):
        r[d] = c[d] + winv[d] * push[d]
    return r, ln, lt, on, stick, lt_trial


@njit(cache=True, nogil=True)
def _newton_step(r, dof, rn, rt, on, stick, lt_trial, k_s, winv, friction):
    """The semismooth Newton step ``J^{-1} (-r)``, ``J = I + winv H`` with ``H`` the sum of
    the touching slaves' rows (sticking: both; sliding: the normal one and the cone's)."""
    nd = len(r)
    where = np.full(nd, -1, np.int64)          # the reduced system's index of each dof
    m = 0
    for s in range(len(on)):
        if on[s]:
            for e in range(4):
                if where[dof[s, e]] < 0:
                    where[dof[s, e]] = m
                    m += 1
    step = np.empty(nd)
    for d in range(nd):
        step[d] = -r[d]
    if m == 0:
        return step
    H = np.zeros((m, m))
    for s in range(len(on)):
        if not on[s]:
            continue
        for i in range(4):
            for j in range(4):
                h = rn[s, i] * k_s[s] * rn[s, j]
                if friction > 0:
                    if stick[s]:
                        h += rt[s, i] * k_s[s] * rt[s, j]
                    else:
                        h += rt[s, i] * np.sign(lt_trial[s]) * friction * k_s[s] * rn[s, j]
                H[where[dof[s, i]], where[dof[s, j]]] += h
    rhs = np.empty(m)
    for d in range(nd):
        i = where[d]
        if i >= 0:
            for j in range(m):
                H[i, j] *= winv[d]
            H[i, i] += 1.0
            rhs[i] = -r[d]
    x = _solve(H, rhs)
    for d in range(nd):
        if where[d] >= 0:
            step[d] = x[where[d]]
    return step


@njit(cache=True, nogil=True)
def _solve(A, b):
    """``A^{-1} b`` by Gaussian elimination with partial pivoting, in place on ``A`` and
    ``b`` (the systems are a few dozen unknowns; LAPACK's binding would cost more to
    compile than all the solves of an impact)."""
    m = len(b)
    for k in range(m):
        p = k
        for i in range(k + 1, m):
            if abs(A[i, k]) > abs(A[p, k]):
                p = i
        if p != k:
            for j in range(m):
                A[k, j], A[p, j] = A[p, j], A[k, j]
            b[k], b[p] = b[p], b[k]
        for i in range(k + 1, m):
            f = A[i, k] / A[k, k]
            if f != 0.0:
                for j in range(k + 1, m):
                    A[i, j] -= f * A[k, j]
                b[i] -= f * b[k]
    x = np.empty(m)
    for i in range(m - 1, -1, -1):
        acc = b[i]
        for j in range(i + 1, m):
            acc -= A[i, j] * x[j]
        x[i] = acc / A[i, i]
    return x


@njit(cache=True, nogil=True)
def _square(v):
    total = 0.0
    for x in v:
        total += x * x
    return total


@njit(cache=True, nogil=True)
def _moved(c, alpha, step):
    out = np.empty(len(c))
    for d in range(len(c)):
        out[d] = c[d] + alpha * step[d]
    return out


@njit(cache=True, nogil=True)
def segment_newton(gap, slip, n, t, k_s, a, b, xi, winv, friction, max_iter, halvings):
    """The multipliers and corrections of ``k`` slaves on their master segments: the
    arguments of :func:`fem_reference.elastic_disk.segment_contact_multipliers`, with
    ``k_s = m_slave / dt2`` and ``winv`` the masters' ``dt2 / m`` per degree of freedom.
    Returns ``(lambda_n, lambda_t, c, iterations)``, ``c`` (2 nm,); ``iterations`` is -1
    where the iteration did not converge in ``max_iter``."""
    dof, rn, rt = _rows(n, t, a, b, xi)
    c = np.zeros(len(winv))
    r, ln, lt, on, stick, lt_trial = _residual(c, dof, rn, rt, gap, slip, k_s, winv, friction)
    for it in range(1, max_iter + 1):
        size = np.zeros(len(c))           # the corrections' scale
        for s in range(len(gap)):
            for e in range(4):
                size[dof[s, e]] += abs(rn[s, e]) * ln[s] + abs(rt[s, e]) * abs(lt[s])
        norm = scale = 0.0
        for d in range(len(c)):
            norm, scale = max(norm, abs(r[d])), max(scale, winv[d] * size[d])
        if norm <= 1e-13 * scale or norm == 0.0:
            return ln, lt, c, it
        step = _newton_step(r, dof, rn, rt, on, stick, lt_trial, k_s, winv, friction)
        alpha, merit = 1.0, _square(r)
        trial = _residual(_moved(c, alpha, step), dof, rn, rt, gap, slip, k_s, winv, friction)
        for _ in range(halvings):
            if _square(trial[0]) < (1.0 - 1e-4 * alpha) * merit:
                break
            alpha *= 0.5
            trial = _residual(_moved(c, alpha, step), dof, rn, rt, gap, slip, k_s, winv,
                              friction)
        c = _moved(c, alpha, step)
        r, ln, lt, on, stick, lt_trial = trial
    return ln, lt, c, -1


@njit(cache=True, nogil=True)
def _node_normal(line, i):
    """The unit normal at node ``i`` of the polyline ``line`` (ordered by x, the body
    below): the normalised mean of its two segments' outward normals (one at the ends)."""
    nx = ny = 0.0
    for s in (i - 1, i):
        if 0 <= s < len(line) - 1:
            dx, dy = line[s + 1, 0] - line[s, 0], line[s + 1, 1] - line[s, 1]
            length = np.hypot(dx, dy)
            nx, ny = nx - dy / length, ny + dx / length
    norm = np.hypot(nx, ny)
    return nx / norm, ny / norm


@njit(cache=True, nogil=True)
def segments(top_now, top_pred, s_now, s_pred, near, reach):
    """The slaves ``near`` (indices) on their master segments of the wall's top polyline
    (``top_now``, ordered by x, and its predicted ``top_pred``): each slave's segment ``j``
    (the one below it in x), its parameter ``xi`` (its projection, clipped to the segment),
    the normal there (the segment's two nodal normals interpolated by the shape functions,
    normalised, so that it is continuous along the surface and no slave's force jumps when
    it passes a master node), the tangent ``t = n x z``, its predicted gap and its slip
    relative to the master's material point.  Returns ``(sel, j, xi, n, t, gap, slip)`` of
    the slaves whose predicted gap is below ``reach``."""
    k, last = len(near), len(top_now) - 2
    sel, js = np.empty(k, np.int64), np.empty(k, np.int64)
    xis, gaps, slips = np.empty(k), np.empty(k), np.empty(k)
    ns, ts = np.empty((k, 2)), np.empty((k, 2))
    m = 0
    for q in range(k):
        s = near[q]
        j = min(max(np.searchsorted(top_now[:, 0], s_now[s, 0]) - 1, 0), last)
        ax, ay = top_now[j, 0], top_now[j, 1]
        sx, sy = top_now[j + 1, 0] - ax, top_now[j + 1, 1] - ay
        xi = min(max(((s_now[s, 0] - ax) * sx + (s_now[s, 1] - ay) * sy) / (sx * sx + sy * sy),
                     0.0), 1.0)
        n0x, n0y = _node_normal(top_now, j)
        n1x, n1y = _node_normal(top_now, j + 1)
        nx, ny = (1 - xi) * n0x + xi * n1x, (1 - xi) * n0y + xi * n1y
        norm = np.hypot(nx, ny)
        nx, ny = nx / norm, ny / norm
        px = (1 - xi) * top_pred[j, 0] + xi * top_pred[j + 1, 0]
        py = (1 - xi) * top_pred[j, 1] + xi * top_pred[j + 1, 1]
        gap = (s_pred[s, 0] - px) * nx + (s_pred[s, 1] - py) * ny
        if not gap < reach:
            continue
        cx = (1 - xi) * top_now[j, 0] + xi * top_now[j + 1, 0]
        cy = (1 - xi) * top_now[j, 1] + xi * top_now[j + 1, 1]
        rx = (s_pred[s, 0] - s_now[s, 0]) - (px - cx)
        ry = (s_pred[s, 1] - s_now[s, 1]) - (py - cy)
        sel[m], js[m], xis[m], gaps[m] = s, j, xi, gap
        ns[m, 0], ns[m, 1], ts[m, 0], ts[m, 1] = nx, ny, ny, -nx
        slips[m] = rx * ny - ry * nx
        m += 1
    return sel[:m], js[:m], xis[:m], ns[:m], ts[:m], gaps[:m], slips[:m]
