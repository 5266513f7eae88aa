"""Coupling across the face width: slice influence matrix B[i, j] (m/N) of one tooth.

Model: elastic foundation with shear coupling between slices (Pasternak foundation), the slice
model of Ajmi & Velex (2005, Mech. Mach. Theory 40:173) for solid wide-faced gears. Per unit
width the tooth is a Winkler foundation of stiffness 1/q (q the 2D per-width compliance from
:mod:`.energy` or :mod:`.fe`) coupled by a shear layer of stiffness T = lambda^2 / q:

    w / q - (lambda^2 / q) w'' = p(z),   free edges: w'(+-L/2) = 0,

discretised on N equal slices (slice spring dz/q, coupling springs lambda^2/(q dz)):

    K = (dz/q) I + (lambda^2/(q dz)) Lap_N,    B0 = K^-1.

A uniform load F/N on every slice then gives w = q F / L exactly (the 2D per-width deflection),
and an isolated slice load spreads as exp(-|z|/lambda)/(2 lambda) along the face. The free edge of
a real cantilever plate is softer than its middle (plane stress at the edge instead of plane
strain, twisting of the edge strip); this is represented by a symmetric edge factor

    B = S B0 S,  S = diag(sqrt(1 + e_edge (exp(-d_i/l_e))))

with d_i the distance of slice i from the nearer face edge. The decay length lambda and the edge
parameters are meant to be FE-derived (fitted to a 3D scikit-fem model of the tooth extruded from
the 2D mesh); that fit is NOT done yet: the values below are provisional (no edge softening,
lambda = 0.6 u, of the order of the cantilever plate influence width), so edge slices are not
softer than the middle ones in this version:

    lambda = c_lambda * u,  u = lever arm from the root circle to the load line on the centre
    line (u_f of the PE model), l_e = c_edge * u.
"""

from __future__ import annotations

import numpy as np

# provisional constants (see module docstring): not yet fitted to a 3D model
C_LAMBDA = 0.6
EDGE_FACTOR = 0.0
C_EDGE = 0.5


def slice_centres_m(face_width_m: float, n_slices: int):
    """N equal strips over the face, centres measured from mid-face, and the strip length dz."""
    dz = face_width_m / n_slices
    return (np.arange(n_slices) - (n_slices - 1) / 2) * dz, dz


def face_influence_matrix(q_m2_per_n, lever_arm_m, face_width_m: float, n_slices: int,
                          c_lambda: float = None, edge_factor: float = None, c_edge: float = None):
    """B[..., i, j] (m/N) for per-width compliances q (...,) and lever arms u (...,) (see module)."""
    c_lambda = C_LAMBDA if c_lambda is None else c_lambda
    edge_factor = EDGE_FACTOR if edge_factor is None else edge_factor
    c_edge = C_EDGE if c_edge is None else c_edge
    q = np.asarray(q_m2_per_n, dtype=float)
    u = np.broadcast_to(np.asarray(lever_arm_m, dtype=float), q.shape)
    z, dz = slice_centres_m(face_width_m, n_slices)
    lap = np.zeros((n_slices, n_slices))
    idx = np.arange(n_slices - 1)
    lap[idx, idx] += 1
    lap[idx + 1, idx + 1] += 1
    lap[idx, idx + 1] -= 1
    lap[idx + 1, idx] -= 1
    lam = c_lambda * np.maximum(u, 1e-6)
    eye = np.eye(n_slices)
    k = (dz / q)[..., None, None] * eye + (lam**2 / (q * dz))[..., None, None] * lap
    b0 = np.linalg.inv(k)
    d_edge = face_width_m / 2 - np.abs(z)
    le = c_edge * np.maximum(u, 1e-6)
    s = np.sqrt(1 + edge_factor * np.exp(-d_edge / le[..., None]))
    return s[..., :, None] * b0 * s[..., None, :]
