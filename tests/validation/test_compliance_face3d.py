"""Face coupling (face.py, Pasternak slice model) against the 3D solid FE (solid.py), paper gear."""

import math

import numpy as np
import pytest

from gear_core.compliance.face import face_influence_matrix
from gear_core.compliance.solid import ToothSolidFE, section_compliance_2d
from gear_core.geometry import Member


def test_face_matrix_matches_3d_solid():
    # narrow case (z = 30, m = 2 mm, b = 3 mm): coarse P2 tetrahedra, ~19k dofs, ~6 s
    mem = Member(30, 2e-3, math.radians(20), 0.0, 1.0, 1.25, 0.25, 3e-3)
    n = 5
    solid = ToothSolidFE(mem, 206e9, 0.3, 3e-3, n, 1, h_tooth=0.35, h_flank=0.17)
    rho = 0.5 * (max(mem.form_roll_length_m, 2e-6) + mem.tip_roll_length_m)
    W = solid.influence(rho).W
    q2 = section_compliance_2d(solid, 206e9, 0.3, [rho])[0]
    B = face_influence_matrix(q2, 1.0, 3e-3, n, tooth_height_m=mem.tip_radius_m - mem.root_radius_m)
    k = n // 2
    print("self", B[k, k] / W[k, k], "near", B[k, k + 1] / W[k, k + 1],
          "edge", (B[0, 0] / B[k, k]) / (W[0, 0] / W[k, k]), "uniform 3D/2D", W.sum(1)[k] * 3e-3 / n / q2)
    assert np.abs(W - W.T).max() < 0.03 * W.max()                       # Maxwell-Betti
    assert W.sum(1)[k] * 3e-3 / n == pytest.approx(q2, rel=0.10)         # uniform load ~ 2D per width
    assert B[k, k] == pytest.approx(W[k, k], rel=0.15)
    assert B[k, k + 1] == pytest.approx(W[k, k + 1], rel=0.15)
    assert B[0, 0] / B[k, k] == pytest.approx(W[0, 0] / W[k, k], rel=0.25)
