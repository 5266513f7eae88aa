"""Single-degree-of-freedom spur gear dynamics along the line of action.

Equation of motion (DESIGN.md section 3; paper section 4.1, eq. 2):

    m_eq y'' + c (y' - a_d e') + K(t) f(y - e(t)) = F

- y   dynamic transmission error (DTE) along the line of action, m, positive = driven gear lags;
- e   unloaded static transmission error (STE), m, same sign convention;
- K   time-varying mesh stiffness (secant F / (LTE - STE) by default), N/m;
- f   contact function: f(x) = x for x > 0, 0 for -b_l <= x <= 0 (loss of contact),
      x + b_l for x < -b_l (back-side contact when a backlash b_l is given, same stiffness);
      f(x) = x in the linear mode. Written as f(x) = x - clip(x, -b_l, 0): b_l = inf is contact
      loss without back side, b_l = 0 is the linear model;
- m_eq = J1 J2 / (J1 r_b2^2 + J2 r_b1^2), c = 2 zeta sqrt(K_mean m_eq), F = T1 / r_b1;
- a_d = 0 (default, DESIGN.md: damping on the DTE rate y'), a_d = 1 (``damping_on="deflection"``:
  damping on the mesh deflection rate x' = y' - e', the paper's eq. (2) exactly, since
  m x'' + c x' + K x = F - m e'' with x = y - e).

K(t) and e(t) are periodic with one mesh cycle T = 1 / f_m, f_m = z1 n1 / 60. They come as
samples over one cycle at uniform mesh phases in [0, 1) (LTCA positions).

Excitation representation (documented choice). The LTCA stiffness jumps when a tooth pair enters
or leaves contact; a truncated Fourier series of such a curve rings (Gibbs) and overshoots by
about 9 percent of each jump, which would put spurious high-order stiffness into the time
integration. The time integrator therefore uses the periodic piecewise-linear interpolant of the
samples, which reproduces them exactly (a jump becomes a ramp over one sample interval); the time
grid is a multiple of the sample grid so every integration step lies inside one linear piece.
The harmonic-balance solver (linear model) uses the exact Fourier coefficients of that same
interpolant, c_k = DFT_k / N sinc^2(k / N), truncated at ``harmonics``; both solvers therefore
converge to the same solution. :func:`fourier_fit_error` reports the truncation error at the
samples for the record, and ``excitation="fourier"`` lets the time integrator use the truncated
series instead (for the convergence study).

Steady state (per speed, all cases of a batch integrated together as numpy arrays):
the equation is written in the mesh phase tau = f_m t and scaled by the static deflection
delta = F / K_mean:  s^2 Y'' + 2 zeta s (Y' - a_d E') + kappa(tau) f(Y - E) = 1,
s = 2 pi f_m / omega_n ... (here s = f_m / omega_n with tau in cycles, see ``_rhs``).
A fixed-step fourth-order Runge-Kutta scheme integrates one mesh cycle; the periodic orbit is the
fixed point of the cycle map P(x0) = x(T), found by Newton's method (shooting) with the monodromy
matrix dP/dx0 from finite differences of two perturbed copies integrated alongside. For the
linear model the map is affine and one Newton step gives the exact periodic solution
y0 = (I - Phi(T))^-1 x_p(T) (REFERENCES.md). Criterion for the steady state: the cycle-to-cycle
change of the state |P(x0) - x0| (in units of the static deflection) below ``tol``, i.e. the
integrated cycle *is* the periodic orbit. The orbit's stability is checked with the eigenvalues
of the monodromy matrix (Floquet multipliers). An unstable or not-converging orbit falls back to
plain cycle-by-cycle integration with a period-n check (n <= 8) for subharmonic responses.
Sweeps run up and down in speed, each speed started from the previous speed's orbit
(continuation), which exposes jumps of the nonlinear (contact loss) response.

Acceleration y'' is taken from the equation of motion at the integration nodes (never by finite
differences); the reported RMS is that of its fluctuating part over the steady cycle(s).

References: Kahraman & Singh 1990 (JSV 142(1):49) and 1991 for contact loss and backlash;
Ozguven & Houser 1988 (JSV 125(1):71); Blankenship & Kahraman 1995 (harmonic balance); Hill's
method / Floquet theory (e.g. Nayfeh & Mook, Nonlinear Oscillations, 1979, ch. 5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

__all__ = [
    "DynamicsError",
    "blank_inertia_kgm2",
    "equivalent_mass_kg",
    "natural_frequency_hz",
    "mesh_frequency_hz",
    "damping_coefficient_n_s_per_m",
    "fourier_coefficients",
    "fourier_fit_error",
    "simulate_sweep",
    "simulate_sweeps",
    "harmonic_balance",
    "floquet_multipliers",
    "solve_ivp_sweep",
    "sweep_summary",
    "gear_set_parameters",
    "excitation_from_lte",
    "response_for_experiment",
    "acceleration_harmonics_for_experiment",
    "DynamicsResult",
]


class DynamicsError(ValueError):
    """Bad input to the dynamics model (names the case / key and what is wrong)."""


# --------------------------------------------------------------------------- mass, stiffness


def blank_inertia_kgm2(outer_diameter_m, face_width_m, density_kg_m3, bore_diameter_m=0.0):
    """Polar moment of inertia of a gear blank modelled as a disc with a bore.

    J = rho pi b (r_o^4 - r_i^4) / 2. For a gear the outer diameter we use is the pitch diameter
    (see :func:`gear_set_parameters`): the tooth ring between root and tip circle is about half
    material, and a full disc to the pitch circle has about the same mass and inertia
    (within a few percent for m << r).
    """
    ro = 0.5 * np.asarray(outer_diameter_m, dtype=float)
    ri = 0.5 * np.asarray(bore_diameter_m, dtype=float)
    if np.any(ri >= ro):
        raise DynamicsError(f"bore diameter {2 * ri} m is not smaller than the outer diameter {2 * ro} m")
    return density_kg_m3 * math.pi * np.asarray(face_width_m, dtype=float) * (ro**4 - ri**4) / 2.0


def equivalent_mass_kg(pinion_inertia_kgm2, gear_inertia_kgm2, pinion_base_radius_m, gear_base_radius_m):
    """m_eq = J1 J2 / (J1 r_b2^2 + J2 r_b1^2) (REFERENCES.md, Dynamics)."""
    j1, j2 = pinion_inertia_kgm2, gear_inertia_kgm2
    return j1 * j2 / (j1 * gear_base_radius_m**2 + j2 * pinion_base_radius_m**2)


def natural_frequency_hz(stiffness_n_per_m, m_eq_kg):
    """f_n = sqrt(K_mean / m_eq) / (2 pi); an array of stiffness samples is averaged first."""
    k = np.asarray(stiffness_n_per_m, dtype=float)
    k_mean = float(k.mean()) if k.ndim else float(k)
    return math.sqrt(k_mean / m_eq_kg) / (2 * math.pi)


def mesh_frequency_hz(speed_rpm, pinion_teeth):
    """f_m = z1 n1 / 60."""
    return np.asarray(speed_rpm, dtype=float) * pinion_teeth / 60.0


def damping_coefficient_n_s_per_m(damping_ratio, k_mean_n_per_m, m_eq_kg):
    """c = 2 zeta sqrt(K_mean m_eq)."""
    return 2.0 * damping_ratio * math.sqrt(k_mean_n_per_m * m_eq_kg)


# --------------------------------------------------------------------------- excitation


def _check_samples(mesh_phase, values, name):
    phase = np.asarray(mesh_phase, dtype=float)
    vals = np.asarray(values, dtype=float)
    if phase.ndim != 1 or vals.shape != phase.shape:
        raise DynamicsError(f"{name}: needs one value per mesh phase, got shapes {vals.shape} and {phase.shape}")
    n = phase.size
    if n < 4:
        raise DynamicsError(f"{name}: at least 4 samples per mesh cycle are needed, got {n}")
    if not np.all(np.isfinite(vals)):
        raise DynamicsError(f"{name}: non-finite values")
    if phase[0] < 0 or phase[-1] >= 1:
        raise DynamicsError(f"{name}: mesh_phase must lie in [0, 1), got {phase[0]} .. {phase[-1]}")
    d = np.diff(phase)
    if not np.allclose(d, 1.0 / n, rtol=1e-6, atol=1e-9):
        raise DynamicsError(f"{name}: mesh_phase must be uniform with step 1/{n} (one cycle, 1 excluded)")
    return phase, vals


def fourier_coefficients(mesh_phase, values, harmonics):
    """Complex Fourier coefficients c_0..c_H of the periodic piecewise-linear interpolant.

    For uniform samples v_j at tau_j = tau_0 + j / N, the interpolant is the sample train
    convolved with a hat of width 1/N, so c_k = (1/N) sum_j v_j exp(-2 pi i k tau_j) sinc^2(k/N)
    exactly (sinc(x) = sin(pi x)/(pi x)); g(tau) = sum_{|k|<=H} c_k exp(2 pi i k tau).
    """
    phase, vals = _check_samples(mesh_phase, values, "fourier_coefficients")
    n = vals.size
    k = np.arange(harmonics + 1)
    fft = np.fft.fft(vals)
    ck = fft[k % n] / n * np.sinc(k / n) ** 2 * np.exp(-2j * np.pi * k * phase[0])
    return ck


def _fourier_eval(ck, tau):
    k = np.arange(ck.size)
    z = np.exp(2j * np.pi * np.outer(np.asarray(tau, dtype=float), k[1:]))
    return ck[0].real + 2.0 * (z @ ck[1:]).real


def fourier_fit_error(mesh_phase, values, harmonics):
    """Largest error at the samples of the H-harmonic Fourier series, relative to the range.

    Returns max_j |g_H(tau_j) - v_j| / (max v - min v) (0 when the values are constant).
    """
    phase, vals = _check_samples(mesh_phase, values, "fourier_fit_error")
    g = _fourier_eval(fourier_coefficients(phase, vals, harmonics), phase)
    rng = float(vals.max() - vals.min())
    return 0.0 if rng == 0 else float(np.max(np.abs(g - vals)) / rng)


def _periodic_interp(phase, vals, tau):
    """Periodic piecewise-linear interpolation of uniform samples at phases ``tau``."""
    xp = np.concatenate([phase - 1.0, phase, phase + 1.0])
    fp = np.concatenate([vals, vals, vals])
    return np.interp(np.mod(tau, 1.0), xp, fp)


@dataclass
class _Case:
    """One excitation (design / condition) in scaled form."""

    phase: np.ndarray
    kappa: np.ndarray       # K / K_mean at the samples
    ste: np.ndarray         # e / delta at the samples
    k_mean: float
    delta_m: float          # static deflection F / K_mean
    omega_n: float          # rad/s

    def grid(self, n_steps: int, excitation: str, harmonics: int):
        """kappa and E at tau = i / (2 n_steps), i = 0..2 n_steps, and E' per step."""
        tau = np.arange(2 * n_steps + 1) / (2.0 * n_steps)
        if excitation == "fourier":
            kap = _fourier_eval(fourier_coefficients(self.phase, self.kappa, harmonics), tau)
            e = _fourier_eval(fourier_coefficients(self.phase, self.ste, harmonics), tau)
        else:
            kap = _periodic_interp(self.phase, self.kappa, tau)
            e = _periodic_interp(self.phase, self.ste, tau)
        ed = (e[2::2] - e[:-2:2]) * n_steps        # mean slope over each step
        return kap, e, ed


def _make_case(mesh_phase, stiffness_n_per_m, ste_m, force_n, m_eq_kg, name="case") -> _Case:
    phase, k = _check_samples(mesh_phase, stiffness_n_per_m, f"{name} stiffness_n_per_m")
    _, e = _check_samples(mesh_phase, ste_m, f"{name} ste_m")
    if np.any(k <= 0):
        raise DynamicsError(f"{name}: stiffness_n_per_m must be > 0 at every mesh phase (min {k.min():.4g})")
    if force_n <= 0 or m_eq_kg <= 0:
        raise DynamicsError(f"{name}: force_n and m_eq_kg must be > 0 (got {force_n}, {m_eq_kg})")
    k_mean = float(k.mean())
    delta = force_n / k_mean
    return _Case(phase, k / k_mean, e / delta, k_mean, delta, math.sqrt(k_mean / m_eq_kg))


# --------------------------------------------------------------------------- integrator


def _contact(x, backlash):
    """f(x) = max(x, 0) + min(x + b_l, 0): b_l = inf contact loss only, b_l = 0 linear."""
    return np.maximum(x, 0.0) + np.minimum(x + backlash, 0.0)


class _Batch:
    """The systems of a sweep (case x direction); a call integrates any subset of them."""

    def __init__(self, cases, case_index, zeta, backlash, damping_on, excitation, harmonics,
                 steps_per_period, min_steps_per_cycle):
        self.cases = cases
        self.ci = np.asarray(case_index)
        self.zeta = float(zeta)
        self.bl = np.asarray(backlash, dtype=float)       # scaled b_l per system
        self.ad = 1.0 if damping_on == "deflection" else 0.0
        self.excitation = excitation
        self.harmonics = harmonics
        self.p = steps_per_period
        self.nmin = min_steps_per_cycle
        self.nsamp = max(c.phase.size for c in cases)
        self._grids = {}
        self.wn = np.array([cases[i].omega_n for i in self.ci])

    def steps_for(self, s):
        """Steps per mesh cycle: >= p steps per natural period (f_n / f_m = 1 / (2 pi s)
        natural periods per cycle), >= the minimum, a multiple of the sample count."""
        need = max(self.nmin, int(math.ceil(self.p / (float(np.min(s)) * 2 * math.pi))))
        m = self.nsamp
        return int(math.ceil(need / m) * m)

    def case_grid(self, n):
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
        s^2 Y'' + 2 zeta s (Y' - a_d E') + kappa(tau) f(Y - E) = g (g = 1, or 0 for the
        homogeneous equation). y, u, s, force, idx: arrays of the same length.
        """
        kc, ec, edc = self.case_grid(n)
        ci = self.ci[idx]
        kap = kc[ci].T.copy()
        e = ec[ci].T.copy()
        bl = self.bl[idx]
        h = 1.0 / n
        hh = 0.5 * h
        h26 = h * h / 6.0
        h6 = h / 6.0
        z2s = 2.0 * self.zeta * s
        inv = 1.0 / (s * s)
        fi = force * inv
        zi = z2s * inv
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
        c = self.cases[self.ci[b]]
        bl = self.bl[b]
        m = ys.size
        tau_n = (np.arange(m) % n) / n

        def exc(tau):
            if self.excitation == "fourier":
                kk = _fourier_eval(fourier_coefficients(c.phase, c.kappa, self.harmonics), tau)
                ee = _fourier_eval(fourier_coefficients(c.phase, c.ste, self.harmonics), tau)
            else:
                kk = _periodic_interp(c.phase, c.kappa, tau)
                ee = _periodic_interp(c.phase, c.ste, tau)
            return kk, ee

        kc, ec, edc = self.case_grid(n)
        ed_n = edc[self.ci[b], np.arange(m) % n]

        def accel(y, u, kk, ee, ed):
            fm_ = kk * _contact(y - ee, bl)
            return 1.0 - 2.0 * self.zeta * s * (u - self.ad * ed) - fm_, fm_, y - ee

        kn, en = exc(tau_n)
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
        kk, ee = exc(tau)
        acc, fmesh, x = accel(y.ravel(), u.ravel(), kk, ee, np.repeat(ed_n, R))
        return acc, fmesh, x, R


@dataclass
class _Orbit:
    y0: np.ndarray          # orbit start (mesh phase 0), scaled
    u0: np.ndarray
    period: np.ndarray      # cycles; 0 = no periodic orbit found
    converged: np.ndarray
    cycles: np.ndarray      # mesh cycles integrated (base copy)
    multiplier: np.ndarray  # largest |Floquet multiplier| of the orbit's P^period map
    traj: list              # per system: (n, ys, us) over `period` cycles (max_period if none)


def _eig_dominant(m11, m12, m21, m22):
    tr = m11 + m22
    det = m11 * m22 - m12 * m21
    disc = np.sqrt(complex(tr * tr / 4 - det))
    l1, l2 = tr / 2 + disc, tr / 2 - disc
    lam = l1 if abs(l1) >= abs(l2) else l2
    v = np.array([m12, lam - m11]) if abs(m12) + abs(lam - m11) > 1e-14 else np.array([lam - m22, m21])
    v = np.real(v)
    nv = np.linalg.norm(v)
    return abs(lam), (v / nv if nv > 0 else np.array([1.0, 0.0]))


def _steady_state(batch: _Batch, y0, u0, s, *, tol, max_newton, max_cycles, fd_step,
                  max_period=8, plain_cycles=12):
    """Periodic orbits of all systems at one speed: Newton shooting on P^p with a fallback to
    plain integration and a period-n search (see the module docstring)."""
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
        s3 = s[idx3]
        y1, u1, ysr, usr = batch.cycle(yy, uu, s3, force[idx3], n, idx3, record=True)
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
                lam, v = _eig_dominant(J[0, 0], J[0, 1], J[1, 0], J[1, 1])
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
    left = np.flatnonzero(mode != DONE)
    for b in left:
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
    return _Orbit(start[:, 0], start[:, 1], period, conv, cycles, mult, traj)


def _orbit_stats(batch: _Batch, orb: _Orbit, s, case_objs, fm_hz, max_frequency_hz, history):
    """Per-system results of one speed (SI / engineering units)."""
    out, harm, hist = [], [], []
    for b in range(orb.y0.size):
        c = case_objs[b]
        n, ys, us = orb.traj[b]
        nc = ys.size // n
        acc_sc, fmesh, x, R = batch.node_values(b, ys, us, s[b], n)
        m = acc_sc.size
        yb = ys * c.delta_m
        ab = acc_sc * (c.delta_m * c.omega_n**2)       # y'' = (F / m_eq) * scaled
        a_ac = ab - ab.mean()
        y_ac = yb - yb.mean()
        bl = batch.bl[b]
        out.append(dict(
            rms_acceleration_mps2=float(np.sqrt(np.mean(a_ac**2))),
            dte_mean_um=float(yb.mean() * 1e6),
            dte_rms_um=float(np.sqrt(np.mean(y_ac**2)) * 1e6),
            dte_pp_um=float((yb.max() - yb.min()) * 1e6),
            dynamic_factor=float(fmesh.max()),
            contact_loss=bool(x.min() < 0.0),
            back_contact=bool(0 < bl < np.inf and x.min() < -bl),
            min_mesh_deflection_um=float(x.min() * c.delta_m * 1e6),
            period_cycles=int(orb.period[b]),
            converged=bool(orb.converged[b]),
            cycles_integrated=int(orb.cycles[b]),
            floquet_multiplier=float(orb.multiplier[b]),
            steps_per_cycle=int(n),
        ))
        spec = np.fft.rfft(ab) / m
        kmax = min(m // 2 - 1, int(math.floor(max_frequency_hz / fm_hz[b] * nc)))
        kk = np.arange(1, max(kmax, 1) + 1)
        harm.append((kk / nc, 2.0 * np.abs(spec[kk]), np.angle(spec[kk])))
        if history[b]:
            mn = ys.size
            t = np.arange(mn) / (fm_hz[b] * n)
            eb = _periodic_interp(c.phase, c.ste, (np.arange(mn) % n) / n) * c.delta_m
            hist.append((b, t, yb, ab[::R], fmesh[::R] * (c.delta_m * c.k_mean), eb))
    return out, harm, hist


def _sweep_batch(cases, case_names, *, pinion_teeth, m_eq_kg, force_n, damping_ratio, speeds_rpm,
                 contact_loss=True, backlash_m=None, directions=("up", "down"), damping_on="dte",
                 excitation="linear", harmonics=40, steps_per_period=24, min_steps_per_cycle=None,
                 tol=1e-8, max_newton=12, max_cycles=150, fd_step=1e-6, max_frequency_hz=25000.0,
                 history_speeds_rpm=()):
    speeds = np.asarray(speeds_rpm, dtype=float)
    if speeds.ndim != 1 or speeds.size == 0 or np.any(speeds <= 0):
        raise DynamicsError("speeds_rpm must be a non-empty 1-D array of positive speeds")
    if damping_on not in ("dte", "deflection"):
        raise DynamicsError(f"damping_on must be 'dte' or 'deflection', got {damping_on!r}")
    if excitation not in ("linear", "fourier"):
        raise DynamicsError(f"excitation must be 'linear' or 'fourier', got {excitation!r}")
    if damping_ratio < 0:
        raise DynamicsError("damping_ratio must be >= 0")
    for d in directions:
        if d not in ("up", "down"):
            raise DynamicsError(f"direction must be 'up' or 'down', got {d!r}")
    speeds = np.sort(speeds)
    if min_steps_per_cycle is None:
        min_steps_per_cycle = 2 * max(c.phase.size for c in cases)
    nd, nc = len(directions), len(cases)
    ci = np.tile(np.arange(nc), nd)
    dir_of = np.repeat(np.arange(nd), nc)
    if not contact_loss:
        bl = np.zeros(nc * nd)
    elif backlash_m is None:
        bl = np.full(nc * nd, np.inf)
    else:
        if backlash_m <= 0:
            raise DynamicsError("backlash_m must be > 0")
        bl = np.array([backlash_m / cases[i].delta_m for i in ci])
    batch = _Batch(cases, ci, damping_ratio, bl, damping_on, excitation, harmonics,
                   steps_per_period, min_steps_per_cycle)
    B = ci.size
    case_objs = [cases[i] for i in ci]
    order = {d: (speeds if d == "up" else speeds[::-1]) for d in directions}
    y0 = np.array([co.ste[0] + 1.0 / co.kappa[0] for co in case_objs])   # static start
    u0 = np.zeros(B)
    rows, hrows, hists = [], [], []
    s_prev = None
    hist_set = set(float(v) for v in np.atleast_1d(history_speeds_rpm))
    for j in range(speeds.size):
        sp = np.array([order[directions[dir_of[b]]][j] for b in range(B)])
        fm = mesh_frequency_hz(sp, pinion_teeth)
        s = fm / batch.wn
        if s_prev is not None:
            u0 = u0 * s_prev / s       # continuity of the physical velocity dY/dt
        orb = _steady_state(batch, y0, u0, s, tol=tol, max_newton=max_newton,
                            max_cycles=max_cycles, fd_step=fd_step)
        want = np.array([float(v) in hist_set for v in sp])
        stats, harm, hist = _orbit_stats(batch, orb, s, case_objs, fm, max_frequency_hz, want)
        for b in range(B):
            design, condition = case_names[ci[b]]
            dr = directions[dir_of[b]]
            rows.append(dict(design=design, condition=condition, direction=dr,
                             speed_rpm=float(sp[b]), mesh_frequency_hz=float(fm[b]),
                             frequency_ratio=float(fm[b] * 2 * math.pi / batch.wn[b]), **stats[b]))
            orders, amp, ph = harm[b]
            hrows.append(pd.DataFrame(dict(design=design, condition=condition, direction=dr,
                                           speed_rpm=float(sp[b]), order=orders,
                                           frequency_hz=orders * fm[b], amplitude_mps2=amp,
                                           phase_rad=ph)))
        for b, t, yb, ab, fb, eb in hist:
            design, condition = case_names[ci[b]]
            hists.append(pd.DataFrame(dict(design=design, condition=condition,
                                           direction=directions[dir_of[b]], speed_rpm=float(sp[b]),
                                           time_s=t, dte_um=yb * 1e6, ste_um=eb * 1e6,
                                           acceleration_mps2=ab, mesh_force_n=fb)))
        y0, u0, s_prev = orb.y0, orb.u0, s
    model = "linear" if not contact_loss else ("backlash" if backlash_m is not None else "contact_loss")
    resp = pd.DataFrame(rows)
    resp.insert(3, "model", model)
    harm_df = pd.concat(hrows, ignore_index=True) if hrows else pd.DataFrame()
    hist_df = pd.concat(hists, ignore_index=True) if hists else pd.DataFrame()
    return resp, harm_df, hist_df


def simulate_sweeps(cases: dict, *, pinion_teeth, m_eq_kg, force_n, damping_ratio, speeds_rpm,
                    contact_loss=True, backlash_m=None, directions=("up", "down"), damping_on="dte",
                    excitation="linear", harmonics=40, steps_per_period=24, min_steps_per_cycle=None,
                    tol=1e-8, max_newton=12, max_cycles=150, max_frequency_hz=25000.0,
                    history_speeds_rpm=(), return_all=False):
    """Speed sweeps of several excitations at once (all integrated as one numpy batch).

    ``cases`` maps (design, condition) -> (mesh_phase, stiffness_n_per_m, ste_m). Returns the
    tidy response table (see :func:`simulate_sweep`); with ``return_all`` a tuple
    (response, acceleration_harmonics, histories).
    """
    if not cases:
        raise DynamicsError("no cases to simulate")
    names = list(cases)
    objs = [_make_case(*cases[k], force_n=force_n, m_eq_kg=m_eq_kg, name=f"{k}") for k in names]
    names = [k if isinstance(k, tuple) else (str(k), "") for k in names]
    resp, harm, hist = _sweep_batch(
        objs, names, pinion_teeth=pinion_teeth, m_eq_kg=m_eq_kg, force_n=force_n,
        damping_ratio=damping_ratio, speeds_rpm=speeds_rpm, contact_loss=contact_loss,
        backlash_m=backlash_m, directions=directions, damping_on=damping_on, excitation=excitation,
        harmonics=harmonics, steps_per_period=steps_per_period,
        min_steps_per_cycle=min_steps_per_cycle, tol=tol, max_newton=max_newton,
        max_cycles=max_cycles, max_frequency_hz=max_frequency_hz,
        history_speeds_rpm=history_speeds_rpm)
    kmean = {nm: o.k_mean for nm, o in zip(names, objs)}
    resp["natural_frequency_hz"] = [natural_frequency_hz(kmean[(d, c)], m_eq_kg)
                                    for d, c in zip(resp.design, resp.condition)]
    if return_all:
        return resp, harm, hist
    return resp


def simulate_sweep(mesh_phase, stiffness_n_per_m, ste_m, *, pinion_teeth, m_eq_kg, force_n,
                   damping_ratio, speeds_rpm, contact_loss=True, backlash_m=None,
                   design="design", condition="ideal", **kwargs) -> pd.DataFrame:
    """Steady-state response of one excitation over a speed sweep (up and down).

    Parameters: samples over one mesh cycle (uniform ``mesh_phase`` in [0, 1)), the mesh
    stiffness K (N/m) and the unloaded STE e (m, positive = driven gear lags); the pinion tooth
    count z1 (f_m = z1 n / 60), m_eq (kg), F = T1 / r_b1 (N), zeta, speeds (rpm).
    ``contact_loss=False`` is the linear model f(x) = x; ``backlash_m`` adds back-side contact.
    Options (keyword): directions, damping_on ('dte' | 'deflection'), excitation ('linear' |
    'fourier'), harmonics, steps_per_period (RK4 steps per natural period, default 24),
    min_steps_per_cycle, tol (steady-state criterion in static deflections, default 1e-8).

    Returns one row per direction and speed: design, condition, direction, model, speed_rpm,
    mesh_frequency_hz, frequency_ratio (omega_m / omega_n), rms_acceleration_mps2 (RMS of the
    fluctuating part of y''), dte_mean_um, dte_rms_um (RMS of the fluctuating part of y),
    dte_pp_um, dynamic_factor (max K f(y - e) / F), contact_loss, back_contact,
    min_mesh_deflection_um, period_cycles (1 = period-1 orbit, n = subharmonic, 0 = not
    converged), converged, cycles_integrated, floquet_multiplier (largest |mu| of the orbit),
    steps_per_cycle, natural_frequency_hz.
    """
    return simulate_sweeps({(design, condition): (mesh_phase, stiffness_n_per_m, ste_m)},
                           pinion_teeth=pinion_teeth, m_eq_kg=m_eq_kg, force_n=force_n,
                           damping_ratio=damping_ratio, speeds_rpm=speeds_rpm,
                           contact_loss=contact_loss, backlash_m=backlash_m, **kwargs)


# --------------------------------------------------------------------------- linear: Floquet, HB


def floquet_multipliers(mesh_phase, stiffness_n_per_m, *, m_eq_kg, damping_ratio, mesh_frequency_hz,
                        steps_per_period=48, min_steps_per_cycle=None, excitation="linear", harmonics=40):
    """Monodromy matrices of the homogeneous linear equation m y'' + c y' + K(t) y = 0.

    Returns (multipliers (n, 2) complex, monodromy (n, 2, 2)) for each mesh frequency, in the
    scaled state (Y, dY/dtau). The response is unstable (parametric resonance) where a
    multiplier has |mu| > 1; for 2x2 this is |tr Phi| > 1 + det Phi.
    """
    phase, k = _check_samples(mesh_phase, stiffness_n_per_m, "stiffness_n_per_m")
    case = _make_case(phase, k, np.zeros_like(k), 1.0, m_eq_kg)
    fm = np.atleast_1d(np.asarray(mesh_frequency_hz, dtype=float))
    s = fm / case.omega_n
    nmin = 2 * phase.size if min_steps_per_cycle is None else min_steps_per_cycle
    batch = _Batch([case], np.zeros(2 * fm.size, int), damping_ratio, np.zeros(2 * fm.size), "dte",
                   excitation, harmonics, steps_per_period, nmin)
    ss = np.concatenate([s, s])
    n = batch.steps_for(ss)
    y = np.concatenate([np.ones(fm.size), np.zeros(fm.size)])
    u = np.concatenate([np.zeros(fm.size), np.ones(fm.size)])
    y1, u1 = batch.cycle(y, u, ss, np.zeros_like(ss), n, np.arange(ss.size))
    nn = fm.size
    M = np.empty((nn, 2, 2))
    M[:, 0, 0], M[:, 1, 0] = y1[:nn], u1[:nn]
    M[:, 0, 1], M[:, 1, 1] = y1[nn:], u1[nn:]
    return np.linalg.eigvals(M), M


def harmonic_balance(mesh_phase, stiffness_n_per_m, ste_m, *, m_eq_kg, force_n, damping_ratio,
                     mesh_frequency_hz, harmonics=40, damping_on="dte"):
    """Periodic solution of the linear model by harmonic balance (Hill's method).

    With y(t) = sum_{|k|<=H} Y_k exp(i k w_m t), K = sum K_k exp(...), e = sum E_k exp(...)
    (Fourier coefficients of the piecewise-linear interpolants, :func:`fourier_coefficients`),
    balancing harmonic k gives  (-m (k w)^2 + i c k w) Y_k + sum_j K_{k-j} Y_j
    = F delta_k0 + sum_j K_{k-j} E_j + a_d i c k w E_k  for |k| <= H.

    Returns a dict of arrays over the mesh frequencies: ``y_coef`` (n, 2H+1) complex, m, for
    k = -H..H; ``rms_acceleration_mps2``; ``dte_rms_um``; ``dte_mean_um``.
    """
    phase, k = _check_samples(mesh_phase, stiffness_n_per_m, "stiffness_n_per_m")
    _, e = _check_samples(mesh_phase, ste_m, "ste_m")
    H = int(harmonics)
    kc = fourier_coefficients(phase, k, 2 * H)
    ec = fourier_coefficients(phase, e, H)
    kfull = np.concatenate([np.conj(kc[:0:-1]), kc])     # index j + 2H for j = -2H..2H
    efull = np.concatenate([np.conj(ec[:0:-1]), ec])     # k = -H..H
    idx = np.arange(-H, H + 1)
    T = kfull[(idx[:, None] - idx[None, :]) + 2 * H]    # Toeplitz K_{k-j}
    c = damping_coefficient_n_s_per_m(damping_ratio, float(k.mean()), m_eq_kg)
    ad = 1.0 if damping_on == "deflection" else 0.0
    fm = np.atleast_1d(np.asarray(mesh_frequency_hz, dtype=float))
    w = 2 * np.pi * fm[:, None] * idx[None, :]            # (n, 2H+1)
    A = T[None, :, :] + np.einsum("nk,kj->nkj", -m_eq_kg * w**2 + 1j * c * w, np.eye(idx.size))
    rhs = (T @ efull)[None, :] + ad * 1j * c * w * efull[None, :]
    rhs = rhs.astype(complex)
    rhs[:, H] += force_n
    yk = np.linalg.solve(A, rhs[..., None])[..., 0]
    ak = -(w**2) * yk
    rms_a = np.sqrt(np.sum(np.abs(ak) ** 2, axis=1))     # sum over +-k of |a_k|^2 (a_0 = 0)
    y_ac = np.sqrt(np.sum(np.abs(yk) ** 2, axis=1) - np.abs(yk[:, H]) ** 2)
    return dict(y_coef=yk, rms_acceleration_mps2=rms_a, dte_rms_um=y_ac * 1e6,
                dte_mean_um=yk[:, H].real * 1e6)


# --------------------------------------------------------------------------- baseline


def solve_ivp_sweep(mesh_phase, stiffness_n_per_m, ste_m, *, pinion_teeth, m_eq_kg, force_n,
                    damping_ratio, speeds_rpm, contact_loss=True, backlash_m=None, rtol=1e-9,
                    tol=1e-8, max_cycles=2000, chunk=10, samples_per_cycle=512, method="DOP853"):
    """Plain reference: scipy.integrate.solve_ivp in physical time, speed by speed (up sweep).

    Each speed starts from the previous speed's state and is integrated in chunks of ``chunk``
    mesh cycles until the state at consecutive cycle ends changes by less than ``tol`` static
    deflections; then one more cycle is sampled at ``samples_per_cycle`` points and the
    acceleration is taken from the equation of motion. Used by the benchmark and the tests.
    """
    from scipy.integrate import solve_ivp

    phase, k = _check_samples(mesh_phase, stiffness_n_per_m, "stiffness_n_per_m")
    _, e = _check_samples(mesh_phase, ste_m, "ste_m")
    kmean = float(k.mean())
    c = damping_coefficient_n_s_per_m(damping_ratio, kmean, m_eq_kg)
    delta = force_n / kmean
    bl = (np.inf if backlash_m is None else backlash_m) if contact_loss else 0.0
    xp = np.concatenate([phase - 1, phase, phase + 1])
    kp = np.tile(k, 3)
    ep = np.tile(e, 3)

    def contact(x):
        return x - min(max(x, -bl), 0.0)

    rows = []
    y = np.array([e[0] + force_n / k[0], 0.0])
    for sp in np.sort(np.asarray(speeds_rpm, dtype=float)):
        fm = sp * pinion_teeth / 60.0
        T = 1.0 / fm

        def rhs(t, z):
            ph = (t * fm) % 1.0
            kk = np.interp(ph, xp, kp)
            ee = np.interp(ph, xp, ep)
            return [z[1], (force_n - c * z[1] - kk * contact(z[0] - ee)) / m_eq_kg]

        t0 = 0.0
        ncyc = 0
        max_step = T / max(64, 2 * phase.size)
        while ncyc < max_cycles:
            tev = t0 + T * np.arange(1, chunk + 1)
            sol = solve_ivp(rhs, (t0, tev[-1]), y, method=method, t_eval=tev, rtol=rtol,
                            atol=1e-6 * delta * np.array([1.0, 2 * np.pi * fm]), max_step=max_step)
            ncyc += chunk
            zs = sol.y
            y = zs[:, -1]
            t0 = tev[-1]
            d = max(abs(zs[0, -1] - zs[0, -2]) / delta, abs(zs[1, -1] - zs[1, -2]) / (delta * fm))
            if d < tol * 10:
                break
        tev = t0 + T * np.arange(samples_per_cycle + 1) / samples_per_cycle
        sol = solve_ivp(rhs, (t0, tev[-1]), y, method=method, t_eval=tev, rtol=rtol,
                        atol=1e-6 * delta * np.array([1.0, 2 * np.pi * fm]), max_step=max_step)
        yy, vv = sol.y[:, :-1]
        ph = (tev[:-1] * fm) % 1.0
        kk = np.interp(ph, xp, kp)
        ee = np.interp(ph, xp, ep)
        fx = np.array([contact(v) for v in yy - ee])
        acc = (force_n - c * vv - kk * fx) / m_eq_kg
        rows.append(dict(speed_rpm=sp, rms_acceleration_mps2=float(np.std(acc)),
                         dte_rms_um=float(np.std(yy) * 1e6), dte_pp_um=float(np.ptp(yy) * 1e6),
                         dynamic_factor=float(np.max(kk * fx) / force_n), cycles_integrated=ncyc,
                         contact_loss=bool(np.min(yy - ee) < 0)))
        y = sol.y[:, -1]
    return pd.DataFrame(rows)


# --------------------------------------------------------------------------- summaries


def sweep_summary(response: pd.DataFrame, reference_design="original") -> pd.DataFrame:
    """Per design and condition: natural frequency, peak RMS acceleration, its speed and mesh
    frequency (over both sweep directions), the up/down hysteresis and the improvement
    100 (1 - peak / peak_reference) over the reference design (paper Table 6 layout)."""
    rows = []
    for (d, c), g in response.groupby(["design", "condition"], sort=False):
        i = g["rms_acceleration_mps2"].idxmax()
        pk = g.loc[i]
        up = g[g.direction == "up"].set_index("speed_rpm")["rms_acceleration_mps2"]
        dn = g[g.direction == "down"].set_index("speed_rpm")["rms_acceleration_mps2"]
        common = up.index.intersection(dn.index)
        hyst = float((abs(up[common] - dn[common]) / up[common].clip(lower=1e-30)).max()) if len(common) else np.nan
        rows.append(dict(design=d, condition=c, model=pk.get("model", ""),
                         natural_frequency_hz=float(g["natural_frequency_hz"].iloc[0]),
                         peak_rms_acceleration_mps2=float(pk.rms_acceleration_mps2),
                         peak_speed_rpm=float(pk.speed_rpm),
                         peak_mesh_frequency_hz=float(pk.mesh_frequency_hz),
                         peak_direction=pk.direction,
                         peak_dte_pp_um=float(pk.dte_pp_um),
                         peak_dynamic_factor=float(pk.dynamic_factor),
                         contact_loss_speeds=int(g[g.direction == g.direction.iloc[0]].contact_loss.sum()),
                         max_up_down_difference=hyst,
                         all_converged=bool(g.converged.all())))
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    ref = out[out.design == reference_design].set_index("condition")["peak_rms_acceleration_mps2"]
    out["improvement_percent"] = [
        100.0 * (1.0 - p / ref[c]) if c in ref.index else np.nan
        for p, c in zip(out.peak_rms_acceleration_mps2, out.condition)]
    return out


# --------------------------------------------------------------------------- experiment glue


@dataclass
class GearSetParameters:
    pinion_teeth: int
    pinion_inertia_kgm2: float
    gear_inertia_kgm2: float
    pinion_base_radius_m: float
    gear_base_radius_m: float
    m_eq_kg: float
    force_n: float
    damping_ratio: float
    contact_loss: bool
    backlash_m: float | None
    inertia_source: str


def gear_set_parameters(exp) -> GearSetParameters:
    """m_eq, F and the switches of the [dynamics] table of an experiment.

    Inertias: ``dynamics.pinion_inertia_kgm2`` / ``gear_inertia_kgm2`` when given, otherwise a
    steel disc of the pitch diameter, the member's face width and bore (:func:`blank_inertia_kgm2`).
    F = T1 / r_b1 with the pinion torque and base radius. ``backlash_um`` is taken along the line
    of action.
    """
    from .geometry import member_from_experiment

    p = member_from_experiment(exp, "pinion")
    g = member_from_experiment(exp, "gear")
    dyn = exp.dynamics
    rho = exp.material.density_kg_m3
    j1 = dyn.pinion_inertia_kgm2 or float(blank_inertia_kgm2(2 * p.pitch_radius_m, exp.pinion.face_width_m, rho,
                                                             exp.pinion.bore_diameter_mm * 1e-3))
    j2 = dyn.gear_inertia_kgm2 or float(blank_inertia_kgm2(2 * g.pitch_radius_m, exp.gear.face_width_m, rho,
                                                           exp.gear.bore_diameter_mm * 1e-3))
    src = "file" if (dyn.pinion_inertia_kgm2 and dyn.gear_inertia_kgm2) else "pitch-disc blanks"
    m_eq = float(equivalent_mass_kg(j1, j2, p.base_radius_m, g.base_radius_m))
    return GearSetParameters(
        pinion_teeth=p.teeth, pinion_inertia_kgm2=j1, gear_inertia_kgm2=j2,
        pinion_base_radius_m=p.base_radius_m, gear_base_radius_m=g.base_radius_m, m_eq_kg=m_eq,
        force_n=exp.operating.pinion_torque_nm / p.base_radius_m, damping_ratio=dyn.damping_ratio,
        contact_loss=dyn.contact_loss,
        backlash_m=None if dyn.backlash_um is None else dyn.backlash_um * 1e-6,
        inertia_source=src)


_LTE_COLUMNS = ("design", "condition", "mesh_phase", "ste_um")


def excitation_from_lte(lte_table: pd.DataFrame, stiffness="secant") -> dict:
    """(design, condition) -> (mesh_phase, stiffness_n_per_m, ste_m) from the LTCA table.

    Expects the columns design, condition, mesh_phase (uniform in [0, 1)), ste_um and
    stiffness_secant_n_per_m / stiffness_tangent_n_per_m; rows are sorted by mesh phase and a
    duplicated phase (a closing point at 1.0 or repeated position) is an error.
    """
    col = f"stiffness_{stiffness}_n_per_m"
    missing = [c for c in (*_LTE_COLUMNS, col) if c not in lte_table.columns]
    if missing:
        raise DynamicsError(f"ltca_lte table: missing column(s) {', '.join(missing)}")
    out = {}
    for (d, c), g in lte_table.groupby(["design", "condition"], sort=False):
        g = g.sort_values("mesh_phase")
        ph = g["mesh_phase"].to_numpy(float)
        if ph.size and ph[-1] >= 1.0 - 1e-12 and np.isclose(ph[0], 0.0):
            g = g.iloc[:-1]
            ph = ph[:-1]
        k = g[col].to_numpy(float)
        if not np.all(np.isfinite(k)) or np.any(k <= 0):
            bad = g.loc[~(np.isfinite(k) & (k > 0)), "mesh_phase"].tolist()[:3]
            raise DynamicsError(f"ltca_lte design {d!r} condition {c!r}: {col} not positive at mesh_phase {bad}")
        out[(d, c)] = (ph, k, g["ste_um"].to_numpy(float) * 1e-6)
    return out


@dataclass
class DynamicsResult:
    response: pd.DataFrame                 # dynamic_response
    summary: pd.DataFrame                  # dynamic_summary
    harmonics: pd.DataFrame                # acceleration_harmonics
    fidelity: pd.DataFrame                 # Fourier fit error of K and e per case
    histories: pd.DataFrame = field(default_factory=pd.DataFrame)
    parameters: GearSetParameters | None = None


def fidelity_table(cases: dict, harmonics: int) -> pd.DataFrame:
    rows = []
    for (d, c), (ph, k, e) in cases.items():
        rows.append(dict(design=d, condition=c, samples=len(ph), harmonics=harmonics,
                         stiffness_fit_error=fourier_fit_error(ph, k, harmonics),
                         ste_fit_error=fourier_fit_error(ph, e, harmonics),
                         stiffness_mean_n_per_m=float(np.mean(k)),
                         stiffness_pp_n_per_m=float(np.ptp(k)), ste_pp_um=float(np.ptp(e) * 1e6)))
    return pd.DataFrame(rows)


def response_for_experiment(exp, lte_table: pd.DataFrame, *, designs=None, conditions=None,
                            history_at_peak=True, **kwargs) -> DynamicsResult:
    """Nonlinear speed sweeps (up and down) of every design / condition of ``lte_table``.

    Uses exp.dynamics (speeds, damping ratio, inertias, contact_loss, backlash_um, harmonics,
    stiffness 'secant' | 'tangent'). With ``history_at_peak`` the DTE time history at each
    case's peak speed is recomputed (same continuation) and returned in ``histories``.
    """
    par = gear_set_parameters(exp)
    cases = excitation_from_lte(lte_table, exp.dynamics.stiffness)
    if designs is not None:
        cases = {k: v for k, v in cases.items() if k[0] in designs}
    if conditions is not None:
        cases = {k: v for k, v in cases.items() if k[1] in conditions}
    if not cases:
        raise DynamicsError("ltca_lte: no rows for the requested designs / conditions")
    speeds = exp.dynamics.speeds_rpm.values()
    common = dict(pinion_teeth=par.pinion_teeth, m_eq_kg=par.m_eq_kg, force_n=par.force_n,
                  damping_ratio=par.damping_ratio, speeds_rpm=speeds, contact_loss=par.contact_loss,
                  backlash_m=par.backlash_m, harmonics=exp.dynamics.harmonics)
    common.update(kwargs)
    resp, harm, _ = simulate_sweeps(cases, return_all=True, **common)
    summ = sweep_summary(resp)
    hist = pd.DataFrame()
    if history_at_peak:
        peaks = sorted(set(summ.peak_speed_rpm))
        _, _, hist = simulate_sweeps(cases, return_all=True, history_speeds_rpm=peaks,
                                     **{**common, "speeds_rpm": speeds})
        keep = summ.set_index(["design", "condition"])[["peak_speed_rpm", "peak_direction"]]
        if not hist.empty:
            sel = [keep.loc[(d, c)].peak_speed_rpm == sp and keep.loc[(d, c)].peak_direction == dr
                   for d, c, sp, dr in zip(hist.design, hist.condition, hist.speed_rpm, hist.direction)]
            hist = hist[np.array(sel, bool)].reset_index(drop=True)
    return DynamicsResult(resp, summ, harm, fidelity_table(cases, exp.dynamics.harmonics), hist, par)


def _ltca_tables(exp, designs, conditions):
    try:
        from . import ltca
        model = ltca.ContactModel.from_experiment(exp)
    except (ImportError, AttributeError) as err:
        raise DynamicsError(f"{exp.source}: the LTCA module (gear_core.ltca.ContactModel) is not "
                            f"available yet ({err}); dynamics needs its mesh stiffness and STE") from None
    frames = []
    for d in designs:
        if d not in exp.designs:
            raise DynamicsError(f"{exp.source}: design {d!r} does not exist (designs: {', '.join(exp.designs)})")
        for c in conditions:
            if c not in exp.conditions:
                raise DynamicsError(f"{exp.source}: condition {c!r} does not exist "
                                    f"(conditions: {', '.join(exp.conditions)})")
            frames.append(model.analyse(exp.designs[d], exp.conditions[c], d, c).lte)
    return pd.concat(frames, ignore_index=True)


def result_for_experiment(exp, designs=None, conditions=None, **kwargs) -> DynamicsResult:
    """Runs the LTCA for the designs / conditions and then :func:`response_for_experiment`."""
    designs = list(exp.designs) if designs is None else list(designs)
    conditions = list(exp.conditions) if conditions is None else list(conditions)
    return response_for_experiment(exp, _ltca_tables(exp, designs, conditions), **kwargs)


def acceleration_harmonics_for_experiment(exp, designs=None, conditions=("ideal",), direction="up",
                                          **kwargs) -> pd.DataFrame:
    """Tidy table design, condition, speed_rpm, order, frequency_hz, amplitude_mps2, phase_rad.

    y''(t) = sum over orders of amplitude cos(2 pi frequency t + phase) at steady state
    (t = 0 at mesh phase 0), from the ``direction`` sweep (default up) over exp's speeds.
    """
    res = result_for_experiment(exp, designs, conditions, history_at_peak=False,
                                directions=(direction,), **kwargs)
    return res.harmonics.drop(columns=["direction"]).reset_index(drop=True)


def synthetic_mesh(n_samples=64, k_single_n_per_m=1.6e7, k_double_n_per_m=3.2e7, contact_ratio=1.67,
                   ste_amplitude_m=0.0, phase_offset=0.0):
    """A stand-in for the LTCA output (tests, benchmarks): rectangular-wave stiffness.

    Double contact over the fraction (contact_ratio - 1) of the mesh cycle, centred on phase
    0.5 + phase_offset's complement, single contact elsewhere; STE
    e = ste_amplitude (1 - cos 2 pi tau) / 2. Returns (mesh_phase, stiffness_n_per_m, ste_m).
    """
    if not 1.0 < contact_ratio < 2.0:
        raise DynamicsError(f"synthetic_mesh: contact_ratio must be in (1, 2), got {contact_ratio}")
    tau = np.arange(n_samples) / n_samples
    t = np.mod(tau - phase_offset, 1.0)
    dbl = (contact_ratio - 1.0)
    k = np.where((t < 0.5 * dbl) | (t >= 1.0 - 0.5 * dbl), k_double_n_per_m, k_single_n_per_m)
    e = ste_amplitude_m * 0.5 * (1.0 - np.cos(2 * np.pi * tau))
    return tau, k.astype(float), e
