"""Contact mechanics building blocks for the LTCA: Hertz formulas, the elastic half-space
(Boussinesq) influence over the contact strip, and a plain reference contact solver.

All SI: m, N, Pa. ``e_star_pa`` is the contact modulus 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
(Johnson, *Contact Mechanics*, 1985, eq. 4.22); Hamrock & Brewe use E' = 2 E*.

Reference depth (how the local contact term joins the tooth compliance)
-----------------------------------------------------------------------
The Boussinesq displacement of the surface is relative to a point at infinity of the half-space.
The tooth compliance of :mod:`gear_core.compliance` (potential energy and FE) is the deflection of
the tooth *centre line* at the point where the line of action crosses it (Weber 1949; Cornell
1981): the flattening between the flank and the centre line is left to the contact term. To avoid
counting the half-space deformation below the centre line twice, the LTCA subtracts, for each body,
the Boussinesq displacement at the centre-line depth h (:func:`halfspace_depth_matrix`):

    C = B_pinion + B_gear + H(b) - D_pinion(h1) - D_gear(h2).

For a long uniform strip this combination reproduces exactly Weber's 2D flattening
(REFERENCES.md): w = 2 w'(1 - nu^2)/(pi E) [ln(2 h/b_H) - nu/(2 (1 - nu))] per body
(checked in tests/test_contact.py), while for a short crowned contact it keeps the 3D near field.
"""

from __future__ import annotations

import functools
import math

import numpy as np


class ContactError(ValueError):
    """Bad input to a contact function (names the argument and what is wrong)."""


# --------------------------------------------------------------------------- Hertz


def contact_modulus_pa(e1_pa, nu1, e2_pa=None, nu2=None):
    """E* from 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 (Johnson 1985, eq. 4.22)."""
    e2_pa = e1_pa if e2_pa is None else e2_pa
    nu2 = nu1 if nu2 is None else nu2
    return 1.0 / ((1 - nu1**2) / e1_pa + (1 - nu2**2) / e2_pa)


def reduced_radius_m(rho1_m, rho2_m):
    """Reduced radius of relative curvature of two convex involutes, R = rho1 rho2 / (rho1 + rho2).

    The radius of curvature of an involute at a point is its roll length (distance to the base
    tangent point), so rho1 = pinion roll, rho2 = gear roll = T1T2 - rho1.
    """
    rho1 = np.asarray(rho1_m, dtype=float)
    rho2 = np.asarray(rho2_m, dtype=float)
    if np.any(rho1 <= 0) or np.any(rho2 <= 0):
        raise ContactError("reduced_radius_m: roll lengths must be positive (contact below a base circle)")
    return rho1 * rho2 / (rho1 + rho2)


def hertz_line(load_per_length_n_per_m, radius_m, e_star_pa):
    """Hertz line contact (Johnson 1985, eqs. 4.43-4.45) for a load per unit length w.

    half-width b = sqrt(4 w R / (pi E*)),  p_max = sqrt(w E* / (pi R)) = 2 w / (pi b).
    Returns (half_width_m, p_max_pa), broadcast over the inputs.
    """
    w = np.maximum(np.asarray(load_per_length_n_per_m, dtype=float), 0.0)
    r = np.asarray(radius_m, dtype=float)
    b = np.sqrt(4.0 * w * r / (math.pi * e_star_pa))
    p = np.sqrt(w * e_star_pa / (math.pi * r))
    return b, p


def hertz_line_half_width_m(load_per_length_n_per_m, radius_m, e_star_pa):
    """b = sqrt(4 w R / (pi E*)) (Johnson 1985, eq. 4.43)."""
    return hertz_line(load_per_length_n_per_m, radius_m, e_star_pa)[0]


def hertz_elliptical(load_n, rx_m, ry_m, e_star_pa):
    """Hertz point contact, Hamrock & Brewe (1983) approximations (J. Lubr. Technol. 105:171).

    R_x <= R_y are the reduced radii in the two principal planes, 1/R = 1/R_x + 1/R_y,
    E' = 2 E*, k = a/b = 1.0339 (R_y/R_x)^0.636, elliptic integrals E ~ 1.0003 + 0.5968 R_x/R_y,
    F ~ 1.5277 + 0.6023 ln(R_y/R_x):

        a = (6 k^2 E W R / (pi E'))^(1/3)      (semi-axis along y, the larger one)
        b = (6 E W R / (pi k E'))^(1/3)        (semi-axis along x)
        delta = F [9/(2 E R) (W/(pi k E'))^2]^(1/3),   p_max = 3 W / (2 pi a b).

    Returns dict with a_m, b_m, approach_m, p_max_pa, k. Inputs are swapped if R_x > R_y.
    """
    rx = np.asarray(rx_m, dtype=float)
    ry = np.asarray(ry_m, dtype=float)
    rx, ry = np.minimum(rx, ry), np.maximum(rx, ry)
    w = np.asarray(load_n, dtype=float)
    e_prime = 2.0 * e_star_pa
    r = rx * ry / (rx + ry)
    k = 1.0339 * (ry / rx) ** 0.636
    ell_e = 1.0003 + 0.5968 * rx / ry
    ell_f = 1.5277 + 0.6023 * np.log(ry / rx)
    a = (6 * k**2 * ell_e * w * r / (math.pi * e_prime)) ** (1 / 3)
    b = (6 * ell_e * w * r / (math.pi * k * e_prime)) ** (1 / 3)
    delta = ell_f * (9 / (2 * ell_e * r) * (w / (math.pi * k * e_prime)) ** 2) ** (1 / 3)
    return {"a_m": a, "b_m": b, "approach_m": delta, "p_max_pa": 3 * w / (2 * math.pi * a * b), "k": k}


def weber_flattening_m(load_per_length_n_per_m, half_width_m, depth_m, youngs_modulus_pa, poisson_ratio):
    """Weber (1949) flattening of ONE body between the flank and the point at depth h:

        w = 2 w' (1 - nu^2)/(pi E) [ln(2 h / b_H) - nu / (2 (1 - nu))]

    (plane strain, semi-elliptic Hertz pressure of half-width b_H; Weber & Banaschek 1953; the
    pair value sums both bodies as in REFERENCES.md). Derived here as the 2D limit of
    surface-minus-depth Boussinesq displacement (see the module docstring).
    """
    nu = poisson_ratio
    w = np.asarray(load_per_length_n_per_m, dtype=float)
    return 2 * w * (1 - nu**2) / (math.pi * youngs_modulus_pa) * (
        np.log(2 * np.asarray(depth_m) / np.asarray(half_width_m)) - nu / (2 * (1 - nu)))


# --------------------------------------------------------------------------- Boussinesq strip table

_BETA_MIN, _BETA_MAX, _BETA_PER_DECADE = 1e-4, 1e3, 48


def _strip_kernel_direct(beta, k):
    """G(beta, k) = (2/pi) int_{-1}^{1} sqrt(1 - xi^2) [asinh((k+1/2)/(beta|xi|)) - asinh((k-1/2)/(beta|xi|))] dxi

    for arrays beta (nb,) and k (nk,) -> (nb, nk). Substitution xi = sin(theta), composite
    Gauss-Legendre on intervals graded geometrically towards theta = 0, where the self term
    (k = 0) has its integrable logarithmic singularity and where the kernel changes at
    xi ~ |k|/beta.
    """
    beta = np.asarray(beta, dtype=float)
    k = np.asarray(k, dtype=float)
    edges = (math.pi / 2) * np.concatenate([[0.0], 2.0 ** -np.arange(40, -1, -1)])
    gx, gw = np.polynomial.legendre.leggauss(12)
    lo, hi = edges[:-1, None], edges[1:, None]
    theta = (0.5 * (hi - lo) * gx[None, :] + 0.5 * (hi + lo)).ravel()
    wts = (0.5 * (hi - lo) * gw[None, :]).ravel()
    xi = np.sin(theta)
    weight = (2 / math.pi) * np.cos(theta) ** 2 * wts * 2.0   # x2: symmetric in xi
    out = np.empty((beta.size, k.size))
    for ib, bt in enumerate(beta):
        a = bt * xi[None, :]
        kk = k[:, None]
        f = np.arcsinh((kk + 0.5) / a) - np.arcsinh((kk - 0.5) / a)
        out[ib] = f @ weight
    return out


@functools.lru_cache(maxsize=8)
def _strip_table(k_max: int):
    n = int(round(math.log10(_BETA_MAX / _BETA_MIN) * _BETA_PER_DECADE)) + 1
    log_beta = np.linspace(math.log(_BETA_MIN), math.log(_BETA_MAX), n)
    table = _strip_kernel_direct(np.exp(log_beta), np.arange(k_max + 1))
    table.setflags(write=False)
    return log_beta, table


def strip_kernel(beta, k):
    """Dimensionless strip kernel G(beta, |k|) from the precomputed table (linear in ln beta).

    H[i, j] = G(b_j / dz, |i - j|) / (pi E* dz). beta is clipped to [1e-4, 1e3].
    """
    beta = np.asarray(beta, dtype=float)
    k = np.abs(np.asarray(k, dtype=int))
    k_max = max(64, 1 << int(np.max(k, initial=0)).bit_length())
    log_beta, table = _strip_table(k_max)
    x = (np.log(np.clip(beta, _BETA_MIN, _BETA_MAX)) - log_beta[0]) / (log_beta[1] - log_beta[0])
    i0 = np.clip(np.floor(x).astype(int), 0, log_beta.size - 2)
    t = x - i0
    return (1 - t) * table[i0, k] + t * table[i0 + 1, k]


def _slice_offsets(z_m, dz_m):
    z = np.asarray(z_m, dtype=float)
    if z.ndim != 1 or z.size < 1:
        raise ContactError("z_m must be a 1D array of slice centres")
    if dz_m <= 0:
        raise ContactError(f"dz_m must be positive, got {dz_m}")
    steps = (z[:, None] - z[None, :]) / dz_m
    k = np.rint(steps)
    if np.max(np.abs(steps - k), initial=0.0) > 1e-6:
        raise ContactError("z_m must be equally spaced slice centres with spacing dz_m")
    return np.abs(k).astype(int)


def boussinesq_strip_matrix(z_m, dz_m, half_width_m, e_star_pa):
    """Half-space influence matrix H[..., i, j] (m/N) over the contact strip along the face.

    Approach (normal surface displacement of both bodies, 1/E* combined, relative to infinity)
    at the centre of slice i due to a unit total load on slice j, the load spread semi-
    elliptically across the profile direction with half-width b_j and uniformly over the slice
    length dz (Boussinesq: w = (1/(pi E*)) int p / r dA; Johnson 1985, eq. 3.20):

        H[i, j] = G(b_j / dz, |i - j|) / (pi E* dz),
        G(beta, k) = (2/pi) int_{-1}^{1} sqrt(1 - xi^2)
                     [asinh((k + 1/2)/(beta |xi|)) - asinh((k - 1/2)/(beta |xi|))] dxi

    (the z integral done analytically; the self term is singular but integrable). G is
    tabulated once in (ln beta, k) with graded Gauss quadrature and interpolated, so the call is
    a vectorised gather: half_width_m may have any leading shape (..., N) -> (..., N, N);
    e_star_pa a scalar or an array broadcasting with the leading shape. Half-widths are clipped
    to b/dz in [1e-4, 1e3] (an unloaded slice still needs a finite self term).
    """
    k = _slice_offsets(z_m, dz_m)
    b = np.asarray(half_width_m, dtype=float)
    n = k.shape[0]
    if b.shape[-1] != n:
        raise ContactError(f"half_width_m has {b.shape[-1]} slices, z_m has {n}")
    log_beta, table = _strip_table(max(64, 1 << int(n).bit_length()))
    x = (np.log(np.clip(b / dz_m, _BETA_MIN, _BETA_MAX)) - log_beta[0]) / (log_beta[1] - log_beta[0])
    i0 = np.clip(np.floor(x).astype(int), 0, log_beta.size - 2)
    t = (x - i0)[..., None]
    sub = table[:, :n]
    rows = (1 - t) * sub[i0] + t * sub[i0 + 1]          # (..., j, |k|): G(b_j, 0..N-1)
    flat = (np.arange(n)[None, :] * n + k).ravel()      # H[i, j] = rows[j, |i - j|]
    g = np.take(rows.reshape(b.shape[:-1] + (n * n,)), flat, axis=-1).reshape(b.shape[:-1] + (n, n))
    e = np.asarray(e_star_pa, dtype=float)
    return g / (math.pi * dz_m * e[..., None, None])


def boussinesq_strip_matrix_batch(z_m, dz_m, half_width_m, e_star_pa):
    """Batched variant: half_width_m (M, N) -> (M, N, N); same as :func:`boussinesq_strip_matrix`."""
    b = np.asarray(half_width_m, dtype=float)
    if b.ndim != 2:
        raise ContactError("half_width_m must be (M, N) for the batched variant")
    return boussinesq_strip_matrix(z_m, dz_m, b, e_star_pa)


def halfspace_depth_matrix(z_m, dz_m, depth_m, youngs_modulus_pa, poisson_ratio):
    """D[..., i, j] (m/N): Boussinesq normal displacement of ONE body at depth h_i below the centre
    of slice i due to a unit load spread uniformly along slice j (a line segment; the Hertz
    half-width b << h is neglected). Point load (Johnson 1985, eq. 3.22a):
    u_z = P (1 + nu)/(2 pi E) [2 (1 - nu)/R + h^2/R^3], integrated along the segment:

        D = (1 + nu)/(2 pi E dz) [2 (1 - nu)(asinh(s2/h) - asinh(s1/h)) + s2/R2 - s1/R1],
        s1,2 = (z_i - z_j) -/+ dz/2,  R = sqrt(s^2 + h^2).

    It is subtracted from H to measure the contact approach relative to the tooth centre line
    (see the module docstring). depth_m: scalar or (..., N) (depth under slice i).
    """
    z = np.asarray(z_m, dtype=float)
    _slice_offsets(z, dz_m)
    h = np.asarray(depth_m, dtype=float)
    if np.any(h <= 0):
        raise ContactError("depth_m must be positive")
    h = np.broadcast_to(h, h.shape[:-1] + (z.size,)) if h.ndim else np.full(z.size, float(h))
    d = z[:, None] - z[None, :]
    hh = h[..., :, None]
    s1, s2 = d - dz_m / 2, d + dz_m / 2
    r1, r2 = np.hypot(s1, hh), np.hypot(s2, hh)
    nu = poisson_ratio
    return (1 + nu) / (2 * math.pi * youngs_modulus_pa * dz_m) * (
        2 * (1 - nu) * (np.arcsinh(s2 / hh) - np.arcsinh(s1 / hh)) + s2 / r2 - s1 / r1)


# --------------------------------------------------------------------------- reference solver


def solve_contact_reference(C, gap_m, total_load_n, tol=1e-12, max_iter=500):
    """Plain active-set solution of the discrete contact problem (Conry & Seireg 1973):

        s = C p + g - delta >= 0,  p >= 0,  p_i s_i = 0,  sum p = F

    C (N, N) compliance (m/N), g (N,) initial separation (m), F total load (N); unknowns the
    loads p (N) and the rigid approach delta (m). (The separation s is the gap left after
    loading; the task text writes the same complementarity as C p + g - delta = -s with s <= 0.)
    Active set A: solve [C_AA -1; 1^T 0] [p_A; delta] = [-g_A; F]; drop the most negative
    load, add the most penetrating point, until no change. Readable, not fast.
    Returns (loads_n (N,), approach_m).
    """
    C = np.asarray(C, dtype=float)
    g = np.asarray(gap_m, dtype=float)
    n = g.size
    if C.shape != (n, n):
        raise ContactError(f"C must be ({n}, {n}), got {C.shape}")
    if total_load_n <= 0:
        return np.zeros(n), float(np.min(g))
    active = np.zeros(n, dtype=bool)
    active[np.argmin(g)] = True
    p = np.zeros(n)
    delta = float(np.min(g))
    for _ in range(max_iter):
        idx = np.flatnonzero(active)
        m = idx.size
        a = np.zeros((m + 1, m + 1))
        a[:m, :m] = C[np.ix_(idx, idx)]
        a[:m, m] = -1.0
        a[m, :m] = 1.0
        rhs = np.concatenate([-g[idx], [total_load_n]])
        sol = np.linalg.solve(a, rhs)
        pa, delta = sol[:m], sol[m]
        if np.any(pa < -tol * total_load_n):
            active[idx[np.argmin(pa)]] = False
            continue
        p = np.zeros(n)
        p[idx] = np.maximum(pa, 0.0)
        s = C @ p + g - delta
        s[active] = 0.0
        worst = int(np.argmin(s))
        if s[worst] < -tol * max(abs(delta), 1e-12):
            active[worst] = True
            continue
        return p, float(delta)
    raise ContactError("solve_contact_reference: active set did not converge")
