"""Unit checks of gear_core.contact: strip kernel quadrature, Weber limit, reference solver."""

import math

import numpy as np
import pytest
from scipy import integrate

from gear_core import contact as c

E, NU = 206e9, 0.3


def _g_quad(beta, k):
    def f(xi):
        return (4 / math.pi) * math.sqrt(1 - xi * xi) * (
            math.asinh((k + 0.5) / (beta * xi)) - math.asinh((k - 0.5) / (beta * xi)))
    pts = [k / beta] if 0 < k / beta < 1 else None
    return integrate.quad(f, 0, 1, points=pts, limit=400, epsabs=1e-13)[0]


@pytest.mark.parametrize("beta", [1e-3, 0.05, 0.4, 1.0, 3.7, 40.0])
@pytest.mark.parametrize("k", [0, 1, 3, 29])
def test_strip_kernel_matches_adaptive_quadrature(beta, k):
    assert c.strip_kernel(beta, k) == pytest.approx(_g_quad(beta, k), rel=5e-4)


def test_strip_matrix_symmetric_for_equal_widths_and_batched():
    z = (np.arange(30) - 14.5) * 1e-4
    b = np.full(30, 3e-5)
    h = c.boussinesq_strip_matrix(z, 1e-4, b, 1e11)
    assert np.allclose(h, h.T, rtol=1e-12)
    bb = np.random.default_rng(1).uniform(1e-6, 1e-4, (7, 30))
    hb = c.boussinesq_strip_matrix_batch(z, 1e-4, bb, 1e11)
    assert hb.shape == (7, 30, 30)
    assert np.allclose(hb[3], c.boussinesq_strip_matrix(z, 1e-4, bb[3], 1e11))
    with pytest.raises(c.ContactError):
        c.boussinesq_strip_matrix(z * np.linspace(1, 2, 30), 1e-4, b, 1e11)


def test_long_strip_minus_depth_gives_weber_flattening():
    """3D Boussinesq approach of a long uniform strip minus the displacement at depth h of both
    bodies equals Weber's plane-strain flattening (the reference-depth consistency).
    The load is uniform, so the sum over the slices is the same strip for any slicing: 201
    slices of 1 mm (b/dz = 0.05, a kernel point checked against quadrature above) give the
    same difference from Weber as 2001 of 0.1 mm (3.0876e-6 relative both), and the kernel
    table for 256 offsets instead of 2048 (0.5 s instead of 8 s of CPU)."""
    n, length = 201, 0.2
    dz = length / n
    z = (np.arange(n) - (n - 1) / 2) * dz
    es = c.contact_modulus_pa(E, NU)
    bh, h = 5e-5, 1e-3
    hm = c.boussinesq_strip_matrix(z, dz, np.full(n, bh), es)
    dm = c.halfspace_depth_matrix(z, dz, h, E, NU)
    p = np.full(n, dz)          # 1 N/m
    mid = n // 2
    assert (hm @ p)[mid] - 2 * (dm @ p)[mid] == pytest.approx(2 * c.weber_flattening_m(1.0, bh, h, E, NU), rel=1e-4)


def test_reference_solver_rigid_flat_and_parabola():
    n = 21
    C = np.eye(n) * 1e-9
    p, d = c.solve_contact_reference(C, np.zeros(n), 21.0)
    assert np.allclose(p, 1.0) and d == pytest.approx(1e-9)
    x = np.linspace(-1, 1, n)
    gap = 1e-6 * x**2
    p, d = c.solve_contact_reference(C, gap, 5.0)
    s = C @ p + gap - d
    assert p.sum() == pytest.approx(5.0, rel=1e-12)
    assert np.all(p >= 0) and np.all(s >= -1e-15) and np.all(np.abs(p * s) < 1e-18)
    assert 0 < np.count_nonzero(p) < n


def test_hertz_line_and_ellipse_limits():
    b, pm = c.hertz_line(1e5, 5e-3, 1e11)
    assert pm == pytest.approx(2 * 1e5 / (math.pi * b))
    # nearly circular Hamrock-Brewe -> Hertz sphere (Johnson eq. 4.22): a = (3 F R / (4 E*))^(1/3)
    r = 0.01
    hb = c.hertz_elliptical(10.0, r, r * 1.0001, 1e11)
    a_sphere = (3 * 10.0 * r / (4 * 1e11)) ** (1 / 3)   # R_x = R_y = R (Johnson 1985)
    assert hb["b_m"] == pytest.approx(a_sphere, rel=0.01)
    # the Hamrock-Brewe fits are about 5 percent low on the approach at the circular limit
    assert hb["approach_m"] == pytest.approx(a_sphere**2 / r, rel=0.06)
    assert c.reduced_radius_m(2.0, 2.0) == pytest.approx(1.0)
