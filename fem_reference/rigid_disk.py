"""The rigid disk's stepper: the wall's top nodes against an exact circle (node-to-rigid-
surface), the disk a body of mass M and inertia I.

The method (central differences, the forward-increment multipliers of Carpenter, Taylor and
Katona 1991, Coulomb friction node by node) is :mod:`fem_reference.dynamics`'s docstring;
:func:`circle_contact_multipliers` solves one step's multipliers and :func:`march` runs the
steps.
"""

from __future__ import annotations

import numpy as np

from .stepping import Bookkeeping, Run

NEWTON_MAX_ITER = 50
"""Semismooth Newton iterations of one step's contact before it is declared stuck."""
SEARCH_LAYERS = 4.0
"""A wall node is a contact candidate when its predicted distance to the circle is below
R + this many h."""


def circle_contact_multipliers(gap, slip, n, t, m, *, dt2, disk_mass, disk_inertia, radius,
                               friction):
    """Forward-increment Lagrange multipliers (Carpenter, Taylor & Katona 1991) for a rigid
    circle against nodes of lumped masses ``m`` (k,).

    ``gap`` (k,): each node's predicted gap to the circle at ``t_{n+1}`` (< 0: inside);
    ``slip`` (k,): its predicted tangential increment over the step relative to the disk's
    surface point; ``n``, ``t`` (k, 2): the outward normal of the circle at the node and the
    tangent ``t = z x n``; ``dt2`` = the step's position factor (``dt^2``).

    A node's force ``F = lambda_n n + lambda_t t`` moves it by ``dt2 F / m``; the disk moves
    by ``c = (dX, dY, dtheta) = -dt2 (sum F / M, R sum lambda_t / I)``.  Given ``c`` each node
    solves its own constraint:

        lambda_n = (m / dt2) max(0, n . dX - gap),
        lambda_t = clip((m / dt2) (t . dX + R dtheta - slip), -mu lambda_n, mu lambda_n),

    (stick inside the Coulomb cone, slip on its edge), so ``c`` is the root of a piecewise
    linear map in 3 dimensions, found by semismooth Newton from ``c = 0``.

    Returns ``(lambda_n, lambda_t, c, iterations)``.
    """
    k = m / dt2
    w = np.array([1.0 / disk_mass, 1.0 / disk_mass, 1.0 / disk_inertia])
    c = np.zeros(3)
    for it in range(1, NEWTON_MAX_ITER + 1):
        ln_trial = k * (n @ c[:2] - gap)
        on = ln_trial > 0
        ln = np.where(on, ln_trial, 0.0)
        lt_trial = k * (t @ c[:2] + radius * c[2] - slip)
        cone = friction * ln
        stick = on & (np.abs(lt_trial) <= cone)
        lt = np.where(stick, lt_trial, np.sign(lt_trial) * cone)
        F = ln[:, None] * n + lt[:, None] * t
        r = c + dt2 * w * np.array([F[:, 0].sum(), F[:, 1].sum(), radius * lt.sum()])
        # Jacobian d(sum F, R sum lt)/dc, node by node
        dln = np.where(on, k, 0.0)[:, None] * np.column_stack([n, np.zeros(len(k))])
        slide = on & ~stick
        dlt = (np.where(stick, k, 0.0)[:, None] * np.column_stack([t, np.full(len(k), radius)])
               + (np.sign(lt_trial) * friction * slide)[:, None] * dln)
        dF = n[:, :, None] * dln[:, None, :] + t[:, :, None] * dlt[:, None, :]
        J = np.eye(3) + dt2 * w[:, None] * np.vstack([dF[:, 0].sum(0), dF[:, 1].sum(0),
                                                      radius * dlt.sum(0)])
        scale = dt2 * (np.abs(F).sum() * w[0] + radius * np.abs(lt).sum() * w[2]) + 1e-300
        if np.abs(r).max() <= 1e-13 * scale:
            return ln, lt, c, it
        c = c - np.linalg.solve(J, r)
    raise RuntimeError(f"the contact's Newton iteration did not converge in "
                       f"{NEWTON_MAX_ITER} iterations")


class _Wall:
    """The wall's arrays the rigid disk's contact reads (from a
    :class:`fem_reference.dynamics.WallModel`)."""

    def __init__(self, model):
        self.K, self.m, self.h = model.K, model.mass, model.h
        self.tx, self.ty = model.top_dofs[:, 0], model.top_dofs[:, 1]
        self.x_ref = model.xy[model.top]             # (ntop, 2) undeformed top nodes
        self.m_top = self.m[self.ty]


def _contact(w, u, v_new, X, V, omega, disk, friction, dt, bk):
    """One step's contact: the multipliers at ``t_n`` that keep the top nodes on or outside
    the circle at ``t_{n+1}``; kicks the nodes' ``v_new`` in place and adds the friction's
    work to ``bk``.  Returns ``(F_disk, (torque, f_n, f_t), on)``, ``on`` the nodes in
    contact."""
    R, M, I = disk.radius, disk.mass, disk.inertia
    dt2 = dt * dt
    x_now = w.x_ref + np.column_stack([u[w.tx], u[w.ty]])
    x_pred = x_now + dt * np.column_stack([v_new[w.tx], v_new[w.ty]])
    X_pred = X + dt * V
    d = x_pred - X_pred
    r = np.hypot(d[:, 0], d[:, 1])
    near = np.flatnonzero(r < R + SEARCH_LAYERS * w.h)
    F_disk = np.zeros(2)
    torque = f_n = f_t = 0.0
    on = near[:0]
    if len(near):
        d_now = x_now[near] - X                     # the circle's normal at t_n
        nvec = d_now / np.hypot(d_now[:, 0], d_now[:, 1])[:, None]
        tvec = np.column_stack([-nvec[:, 1], nvec[:, 0]])
        gap = r[near] - R
        rel = (x_pred[near] - x_now[near]) - (X_pred - X)
        slip = (rel * tvec).sum(1) - R * dt * omega
        mk = w.m_top[near]
        ln, lt, c, _ = circle_contact_multipliers(gap, slip, nvec, tvec, mk, dt2=dt2,
                                                  disk_mass=M, disk_inertia=I, radius=R,
                                                  friction=friction)
        active = ln > 0
        if active.any():
            F = ln[:, None] * nvec + lt[:, None] * tvec
            v_new[w.tx[near]] += dt * F[:, 0] / mk
            v_new[w.ty[near]] += dt * F[:, 1] / mk
            F_disk = -F.sum(0)
            torque = -R * lt.sum()
            f_n, f_t = float(ln.sum()), -float(lt.sum())
            if friction > 0:                        # the friction's work on the final slip
                s_final = slip + dt2 * lt / mk - (tvec @ c[:2] + R * c[2])
                bk.dissipated -= float(lt @ s_final)
            on = near[active]
    return F_disk, (torque, f_n, f_t), on


def march(model, wall, disk, shot, dt, n_max, hist) -> Run:
    """The rigid disk's steps from ``shot`` (see :func:`fem_reference.dynamics.simulate`)
    until it leaves the wall or ``n_max`` steps; fills ``hist``."""
    R, M, I = disk.radius, disk.mass, disk.inertia
    w = _Wall(model)
    bk = Bookkeeping(hist, dt)
    u = np.zeros(model.ndofs)
    v = np.zeros(model.ndofs)                       # v_{n-1/2}
    X = np.array([shot.x0, wall.height + R])
    V = shot.velocity.copy()
    omega = 0.0
    separated = False
    step = 0
    for step in range(n_max):
        f = -(w.K @ u)
        elastic = -0.5 * (u @ f)                    # at t_n
        v_new = v + dt * f / w.m                    # predicted v_{n+1/2}
        F_disk, forces, on = _contact(w, u, v_new, X, V, omega, disk, shot.friction, dt, bk)
        V_new = V + dt * F_disk / M
        omega_new = omega + dt * forces[0] / I
        vn, Vn, wn = 0.5 * (v + v_new), 0.5 * (V + V_new), 0.5 * (omega + omega_new)
        energy = 0.5 * (vn * vn) @ w.m + elastic + 0.5 * M * Vn @ Vn + 0.5 * I * wn * wn
        u += dt * v_new
        v = v_new
        X = X + dt * V_new
        V, omega = V_new, omega_new
        bk.step(step, F_disk, -F_disk, Vn, wn, forces, energy, len(on),
                wall.height + R - X[1])
        if len(on):
            xc = w.x_ref[on, 0] + u[w.tx[on]]       # at t_{n+1}, where the nodes touch
            bk.touch(step, xc, X[0], (xc, w.x_ref[on, 1] + u[w.ty[on]]) if len(on) > 1
                     else None)
        elif bk.first is not None and V[1] > 0:
            separated = True
            break
    f = -(w.K @ u)
    return bk.run(step, separated, V, omega, 0.5 * (v * v) @ w.m - 0.5 * (u @ f))
