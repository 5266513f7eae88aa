"""Periodic steady state of a batch of scaled mesh models at one speed.

Scaled equation (package docstring): tau = f_m t in mesh cycles, Y = y / delta, s = f_m / omega_n,

    s^2 Y'' + 2 zeta s (Y' - a_d E') + kappa(tau) f(Y - E) = 1.

:class:`Batch` integrates any subset of the systems of a sweep over one mesh cycle with a
fixed-step fourth-order Runge-Kutta scheme (numpy arrays over the systems). :func:`steady_state`
finds the periodic orbit as the fixed point of the cycle map P by Newton shooting, with a
fallback to plain cycle-by-cycle integration and a period-n search (n <= 8).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def contact(x, backlash):
    """f(x) = max(x, 0) + min(x + b_l, 0): b_l = inf contact loss only, b_l = 0 linear."""
    return np.maximum(x, 0.0) + np.minimum(x + backlash, 0.0)


class Batch:
    """The systems of a sweep (case x direction); a call integrates any subset of them.

    ``cases``: the :class:`~gear_core.dynamics.excitation.ScaledCase` objects; ``case_index``:
    the case of each system; ``backlash``: scaled b_l per system (inf: contact loss only, 0:
    linear); ``damping_on``: 'dte' (a_d = 0) or 'deflection' (a_d = 1).
    """

    def __init__(self, cases, case_index, zeta, backlash, damping_on, excitation, harmonics,
                 steps_per_period, min_steps_per_cycle):
        self.cases = cases
        self.case_index = np.asarray(case_index)
        self.zeta = float(zeta)
        self.backlash = np.asarray(backlash, dtype=float)
        self.ad = 1.0 if damping_on == "deflection" else 0.0
        self.excitation = excitation
        self.harmonics = harmonics
        self.steps_per_period = steps_per_period
        self.min_steps_per_cycle = min_steps_per_cycle
        self.samples_per_cycle = max(c.phase.size for c in cases)
        self.omega_n = np.array([cases[i].omega_n for i in self.case_index])
        self._grids = {}

    def steps_for(self, s):
        """Steps per mesh cycle: >= steps_per_period steps per natural period (f_n / f_m =
        1 / (2 pi s) natural periods per cycle), >= the minimum, a multiple of the sample count."""
        need = max(self.min_steps_per_cycle,
                   int(math.ceil(self.steps_per_period / (float(np.min(s)) * 2 * math.pi))))
        m = self.samples_per_cycle
        return int(math.ceil(need / m) * m)

    def case_grid(self, n):
        """(kappa, E, E') of every case on the grid of n steps (ScaledCase.grid), stacked."""
        g = self._grids.get(n)
        if g is None:
            per = [c.grid(n, self.excitation, self.harmonics) for c in self.cases]
            g = tuple(np.stack([pc[i] for pc in per]) for i in range(3))
            if len(self._grids) > 256:
                self._grids.clear()
            self._grids[n] = g
        return g

    def cycle(self, y, u, s, force, n, idx, record=False):
        """One mesh cycle (tau 0 -> 1) of the systems ``idx`` with n RK4 steps.

        Scaled equation (tau in cycles, d/dt = f_m d/dtau, Y = y / delta, s = f_m / omega_n):
        s^2 Y'' + 2 zeta s (Y' - a_d E') + kappa(tau) f(Y - E) = g (g = ``force``: 1, or 0 for
        the homogeneous equation). y, u, s, force, idx: arrays of the same length. Returns the
        end state (Y, Y'), with ``record`` also the states at the n + 1 nodes.
        """
        kc, ec, edc = self.case_grid(n)
        ci = self.case_index[idx]
        kap = kc[ci].T.copy()
        e = ec[ci].T.copy()
        bl = self.backlash[idx]
        h = 1.0 / n
        hh = 0.5 * h
        h26 = h * h / 6.0
        h6 = h / 6.0
        inv = 1.0 / (s * s)
        fi = force * inv
        zi = 2.0 * self.zeta * s * inv
        if self.ad:
            ed = (edc[ci].T * (self.ad * zi)).copy()
        y = np.array(y, dtype=float)
        u = np.array(u, dtype=float)
        if record:
            ys = np.empty((n + 1, y.size))
            us = np.empty((n + 1, y.size))
            ys[0], us[0] = y, u
        mx, mn = np.maximum, np.minimum
        for i in range(n):
            j = 2 * i
            k0, k1, k2 = kap[j] * inv, kap[j + 1] * inv, kap[j + 2] * inv
            e0, e1, e2 = e[j], e[j + 1], e[j + 2]
            f0 = fi + ed[i] if self.ad else fi
            x = y - e0
            a1 = f0 - zi * u - k0 * (mx(x, 0.0) + mn(x + bl, 0.0))
            u2 = u + hh * a1
            y2 = y + hh * u
            x = y2 - e1
            a2 = f0 - zi * u2 - k1 * (mx(x, 0.0) + mn(x + bl, 0.0))
            u3 = u + hh * a2
            x = y2 + (hh * hh) * a1 - e1
            a3 = f0 - zi * u3 - k1 * (mx(x, 0.0) + mn(x + bl, 0.0))
            u4 = u + h * a3
            yh = y + h * u
            x = yh + (h * hh) * a2 - e2
            a4 = f0 - zi * u4 - k2 * (mx(x, 0.0) + mn(x + bl, 0.0))
            y = yh + h26 * (a1 + a2 + a3)
            u = u + h6 * (a1 + 2.0 * (a2 + a3) + a4)
            if record:
                ys[i + 1], us[i + 1] = y, u
        if record:
            return y, u, ys, us
        return y, u

    def node_values(self, b, ys, us, s, n, min_samples=1024):
        """Scaled acceleration m y'' / F, mesh force K f / F and mesh deflection x = Y - E of a
        recorded trajectory of system b (one or more cycles, last node excluded).

        Between the integration nodes the state is rebuilt by quintic Hermite interpolation from
        (Y, Y', Y'') at the nodes (Y'' from the equation of motion), then y'' is evaluated from
        the equation of motion at >= ``min_samples`` points per cycle: the RMS and harmonics are
        then not limited by the coarse time grid at high speed. Returns (acc, fmesh, x, R) with
        R samples per step.
        """
        c = self.cases[self.case_index[b]]
        bl = self.backlash[b]
        m = ys.size
        tau_n = (np.arange(m) % n) / n
        ed_n = self.case_grid(n)[2][self.case_index[b], np.arange(m) % n]

        def accel(y, u, kk, ee, ed):
            fm_ = kk * contact(y - ee, bl)
            return 1.0 - 2.0 * self.zeta * s * (u - self.ad * ed) - fm_, fm_, y - ee

        kn, en = c.evaluate(tau_n, self.excitation, self.harmonics)
        a_n, f_n, x_n = accel(ys, us, kn, en, ed_n)
        R = max(1, int(math.ceil(min_samples / n)))
        if R == 1:
            return a_n, f_n, x_n, 1
        h = 1.0 / n
        # node values of the next node (periodic wrap: the orbit closes)
        y1, u1, a1 = np.roll(ys, -1), np.roll(us, -1), np.roll(a_n, -1)
        A0, A1 = a_n / (s * s), a1 / (s * s)          # Y'' in tau
        t = np.arange(R) / R
        t2, t3, t4, t5 = t**2, t**3, t**4, t**5
        H = [1 - 10 * t3 + 15 * t4 - 6 * t5, t - 6 * t3 + 8 * t4 - 3 * t5,
             0.5 * t2 - 1.5 * t3 + 1.5 * t4 - 0.5 * t5, 0.5 * t3 - t4 + 0.5 * t5,
             -4 * t3 + 7 * t4 - 3 * t5, 10 * t3 - 15 * t4 + 6 * t5]
        dH = [-30 * t2 + 60 * t3 - 30 * t4, 1 - 18 * t2 + 32 * t3 - 15 * t4,
              t - 4.5 * t2 + 6 * t3 - 2.5 * t4, 1.5 * t2 - 4 * t3 + 2.5 * t4,
              -12 * t2 + 28 * t3 - 15 * t4, 30 * t2 - 60 * t3 + 30 * t4]
        o = np.outer
        y = (o(ys, H[0]) + h * o(us, H[1]) + h * h * (o(A0, H[2]) + o(A1, H[3]))
             + h * o(u1, H[4]) + o(y1, H[5]))
        u = ((o(ys, dH[0]) + o(y1, dH[5])) / h + o(us, dH[1]) + o(u1, dH[4])
             + h * (o(A0, dH[2]) + o(A1, dH[3])))
        tau = (tau_n[:, None] + t[None, :] * h).ravel()
        kk, ee = c.evaluate(tau, self.excitation, self.harmonics)
        acc, fmesh, x = accel(y.ravel(), u.ravel(), kk, ee, np.repeat(ed_n, R))
        return acc, fmesh, x, R


@dataclass
class Orbit:
    """Steady state of every system of a batch at one speed (scaled state)."""

    y0: np.ndarray          # orbit start (mesh phase 0), scaled
    u0: np.ndarray
    period: np.ndarray      # cycles; 0 = no periodic orbit found
    converged: np.ndarray
    cycles: np.ndarray      # mesh cycles integrated (base copy)
    multiplier: np.ndarray  # largest |Floquet multiplier| of the orbit's P^period map
    traj: list              # per system: (n, ys, us) over `period` cycles (max_period if none)


def _dominant_eigen(m11, m12, m21, m22):
    """|lambda| and unit eigenvector (real part) of the eigenvalue of largest modulus of a 2x2."""
    tr = m11 + m22
    det = m11 * m22 - m12 * m21
    disc = np.sqrt(complex(tr * tr / 4 - det))
    l1, l2 = tr / 2 + disc, tr / 2 - disc
    lam = l1 if abs(l1) >= abs(l2) else l2
    v = np.array([m12, lam - m11]) if abs(m12) + abs(lam - m11) > 1e-14 else np.array([lam - m22, m21])
    v = np.real(v)
    nv = np.linalg.norm(v)
    return abs(lam), (v / nv if nv > 0 else np.array([1.0, 0.0]))


def steady_state(batch: Batch, y0, u0, s, *, tol, max_newton, max_cycles, fd_step,
                 max_period=8, plain_cycles=12) -> Orbit:
    """Periodic orbits of all systems at one speed: Newton shooting on P^p with a fallback to
    plain integration and a period-n search (see the package docstring)."""
    B = y0.size
    NEWTON, PLAIN, DONE = 0, 1, 2
    mode = np.zeros(B, int)
    p = np.ones(B, int)
    k = np.zeros(B, int)
    x0 = np.stack([y0, u0], 1).astype(float)          # iterate start
    cur = x0.copy()                                   # base copy, current state
    # norms weight the state as (Y, s U) = (y, y' / omega_n) / delta: both of the same scale
    w = np.stack([np.ones(B), s], 1)
    hu = fd_step / s
    cpy = np.stack([x0 + np.stack([np.full(B, fd_step), 0 * s], 1),
                    x0 + np.stack([0 * s, hu], 1)], 1)   # (B, 2 copies, 2)
    cycles = np.zeros(B, int)
    newton_iters = np.zeros(B, int)
    plain_n = np.zeros(B, int)
    best = np.full(B, np.inf)
    stall = np.zeros(B, int)
    conv = np.zeros(B, bool)
    mult = np.full(B, np.nan)
    hist = [[] for _ in range(B)]
    unstable = [[] for _ in range(B)]     # unstable orbits met (cycle-start states)
    traj = [None] * B
    need_rec = np.zeros(B, bool)
    n_of = np.zeros(B, int)
    force = np.ones(B)
    loops = 0
    while (mode != DONE).any() and loops < max_cycles:
        loops += 1
        A = np.flatnonzero(mode != DONE)
        n = batch.steps_for(s[A])
        idx3 = np.concatenate([A, A, A])
        yy = np.concatenate([cur[A, 0], cpy[A, 0, 0], cpy[A, 1, 0]])
        uu = np.concatenate([cur[A, 1], cpy[A, 0, 1], cpy[A, 1, 1]])
        y1, u1, ysr, usr = batch.cycle(yy, uu, s[idx3], force[idx3], n, idx3, record=True)
        na = A.size
        cur[A, 0], cur[A, 1] = y1[:na], u1[:na]
        cpy[A, 0, 0], cpy[A, 0, 1] = y1[na:2 * na], u1[na:2 * na]
        cpy[A, 1, 0], cpy[A, 1, 1] = y1[2 * na:], u1[2 * na:]
        cycles[A] += 1
        k[A] += 1
        for jj, b in enumerate(A):
            if mode[b] == NEWTON and k[b] >= p[b]:
                r = cur[b] - x0[b]
                res = float(np.max(np.abs(r) * w[b]))
                J = ((cpy[b] - cur[b]) / np.array([[fd_step], [hu[b]]])).T   # columns d/dy0, d/du0
                lam, v = _dominant_eigen(J[0, 0], J[0, 1], J[1, 0], J[1, 1])
                newton_iters[b] += 1
                if res < tol:
                    if lam <= 1.0 + 1e-6:
                        mode[b] = DONE
                        conv[b] = True
                        mult[b] = lam
                        n_of[b] = n
                        if p[b] == 1:
                            traj[b] = (n, ysr[:-1, jj].copy(), usr[:-1, jj].copy())
                        else:
                            need_rec[b] = True
                        continue
                    # unstable orbit: leave it along its unstable direction, integrate plainly
                    # (Newton is tried again only once the motion is away from it)
                    unstable[b].append(x0[b].copy())
                    mode[b] = PLAIN
                    plain_n[b] = 0
                    hist[b] = []
                    cur[b] = x0[b] + 5e-2 * (v / w[b]) * max(1.0, abs(x0[b, 0]))
                    continue
                stall[b] = 0 if res < 0.5 * best[b] else stall[b] + 1
                best[b] = min(best[b], res)
                if stall[b] >= 3 or newton_iters[b] > max_newton:
                    mode[b] = PLAIN           # cur = P^p(x0) is the plain iterate
                    plain_n[b] = 0
                    hist[b] = []
                    continue
                M = J - np.eye(2)
                try:
                    dx = -np.linalg.solve(M, r)
                except np.linalg.LinAlgError:
                    dx = r
                lim = 0.5 + max(abs(x0[b, 0]), 1.0)
                st = float(np.max(np.abs(dx) * w[b]))
                if not np.isfinite(st):
                    dx, st = r, float(np.max(np.abs(r) * w[b]))
                if st > lim:
                    dx = dx * (lim / st)
                x0[b] = x0[b] + dx
                cur[b] = x0[b]
                cpy[b, 0] = x0[b] + [fd_step, 0.0]
                cpy[b, 1] = x0[b] + [0.0, hu[b]]
                k[b] = 0
            elif mode[b] == PLAIN:
                h_ = hist[b]
                found = 0
                for q in range(1, min(max_period, len(h_)) + 1):
                    if np.max(np.abs(cur[b] - h_[-q]) * w[b]) < tol:
                        found = q
                        break
                h_.append(cur[b].copy())
                if len(h_) > max_period:
                    h_.pop(0)
                plain_n[b] += 1
                if found:
                    mode[b] = DONE
                    conv[b] = True
                    p[b] = found
                    x0[b] = cur[b]
                    n_of[b] = n
                    need_rec[b] = True
                    continue
                far = all(np.max(np.abs(cur[b] - xu) * w[b]) > 0.05 * max(1.0, abs(xu[0]))
                          for xu in unstable[b])
                if len(h_) > 1 and ((plain_n[b] >= plain_cycles and far) or plain_n[b] >= 6 * plain_cycles):
                    d = [np.max(np.abs(cur[b] - h_[-1 - q]) * w[b]) for q in range(1, len(h_))]
                    q = int(np.argmin(d)) + 1
                    mode[b] = NEWTON
                    p[b] = q
                    x0[b] = cur[b]
                    newton_iters[b] = 0
                    best[b] = np.inf
                    stall[b] = 0
                    k[b] = 0
                cpy[b, 0] = cur[b] + [fd_step, 0.0]
                cpy[b, 1] = cur[b] + [0.0, hu[b]]
    # systems without a periodic orbit: record max_period cycles from the current state
    for b in np.flatnonzero(mode != DONE):
        x0[b] = cur[b]
        p[b] = max_period
        need_rec[b] = True
        n_of[b] = batch.steps_for(s[[b]])
    # record multi-cycle orbits, grouped by their step count
    for n in sorted(set(n_of[need_rec])):
        R = np.flatnonzero(need_rec & (n_of == n))
        P = int(p[R].max())
        yc, uc = x0[R, 0].copy(), x0[R, 1].copy()
        ys_l, us_l = [], []
        for _ in range(P):
            yc, uc, ysr, usr = batch.cycle(yc, uc, s[R], force[R], n, R, record=True)
            ys_l.append(ysr[:-1])
            us_l.append(usr[:-1])
        ys_a, us_a = np.concatenate(ys_l), np.concatenate(us_l)
        for jj, b in enumerate(R):
            m = n * p[b]
            traj[b] = (n, ys_a[:m, jj].copy(), us_a[:m, jj].copy())
        if (~conv[R]).any():
            nc = R[~conv[R]]
            cur[nc, 0] = yc[~conv[R]]
            cur[nc, 1] = uc[~conv[R]]
    period = np.where(conv, p, 0)
    start = np.where(conv[:, None], x0, cur)
    return Orbit(start[:, 0], start[:, 1], period, conv, cycles, mult, traj)
