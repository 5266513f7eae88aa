"""The FZG type C test gear (experiments/fzg_type_c/gear_set.toml, ISO 14635-1) against the
standards: its geometry against the closed forms of ISO 21771, the LTCA's single stiffness c' and
mesh stiffness c_gamma_alpha against ISO 6336-1 method B, and the LTCA's Hertz pressure at the
pitch point against ISO 6336-2 sigma_H0, at load stage 9 (T1 = 302 N m) and at 150 N/mm.

Every reference is written out here from the published data (z 16 / 24, m 4.5 mm, alpha 20 deg,
x 0.1817 / 0.1715, a = 91.5 mm, b = 14 mm, d_a 82.46 / 118.36 mm, steel E 206 GPa, nu 0.3,
ISO 53 profile A rack h_fP = 1.25 m). VALIDATION.md section 1, "FZG type C against ISO".
"""

import math
import warnings

import numpy as np
import pytest

from gear_core import geometry as g
from gear_core import ltca
from gear_core.compliance import build_tooth_compliance
from gear_core.config import load_experiment
from gear_core.ltca.summary import edge_zone

from helpers import ROOT

pytestmark = pytest.mark.slow          # builds the tooth compliance of its own pair

FZG_C = ROOT / "experiments" / "fzg_type_c" / "gear_set.toml"
Z1, Z2, M, X1, X2, A, B = 16, 24, 4.5, 0.1817, 0.1715, 91.5, 14.0        # mm
DA1, DA2 = 82.46, 118.36
ALPHA = math.radians(20.0)
E, NU, T1_NMM = 206e3, 0.3, 302.0e3                                       # N/mm^2, N mm
#: an elastic model has no C_M = 0.8 (ISO's measured-over-theoretical factor of solid disc gears):
#: its c' is expected at 1 / C_M = 1.25 x ISO's, as for the paper pair (tests/validation/test_ltca_iso.py)
ELASTIC_OVER_ISO = 1.25
#: c' at 150 N/mm (ISO's c' does not depend on the load above 100 N/mm): the paper pair's tolerance
C_PRIME_REL = 0.05
#: c' at load stage 9 (600 N/mm): the secant stiffness of the Hertz contact rises with the load
#: (the flattening grows less than in proportion), which ISO's constant c' leaves out: 10 %
C_PRIME_LS9_REL = 0.10
#: c_gamma_alpha: ISO's c' (0.75 eps_a + 0.25) is empirical too (as for the paper pair)
C_GAMMA_REL = 0.12
#: LTCA pressure at the pitch point against the Hertz line contact of the whole load on one pair
PITCH_PRESSURE_REL = 0.02
#: the LTCA grid: mesh positions per cycle, face slices
POSITIONS, SLICES = 32, 10


def inv(a):
    return math.tan(a) - a


def iso_21771():
    """Closed forms of ISO 21771 for the published pair (mm, rad)."""
    r1, r2 = M * Z1 / 2, M * Z2 / 2
    rb1, rb2 = r1 * math.cos(ALPHA), r2 * math.cos(ALPHA)
    ra1, ra2 = DA1 / 2, DA2 / 2
    aw = math.acos((rb1 + rb2) / A)
    pb = math.pi * M * math.cos(ALPHA)
    rho_a1, rho_a2 = math.sqrt(ra1**2 - rb1**2), math.sqrt(ra2**2 - rb2**2)
    line = A * math.sin(aw)
    g_a = rho_a1 + rho_a2 - line
    rho_start1 = line - rho_a2                   # A: start of the pinion's active profile
    rho_start2 = line - rho_a1
    diam = lambda rb, rho: 2 * math.sqrt(rb**2 + rho**2)

    def tip_thickness(z, x, da):
        d, s = M * z, M * (math.pi / 2 + 2 * x * math.tan(ALPHA))
        aa = math.acos(d * math.cos(ALPHA) / da)
        return da * (s / d + inv(ALPHA) - inv(aa))

    def span(z, x, k):
        return M * math.cos(ALPHA) * (math.pi * (k - 0.5) + z * inv(ALPHA)) + 2 * x * M * math.sin(ALPHA)

    return {
        "aw": aw, "pb": pb, "g_a": g_a, "eps_a": g_a / pb, "line": line,
        "pinion": {"sap": diam(rb1, rho_start1), "lowest_single": diam(rb1, rho_a1 - pb),
                   "highest_single": diam(rb1, rho_start1 + pb), "tip_thickness": tip_thickness(Z1, X1, DA1),
                   "span": span(Z1, X1, 3), "rho_pitch": rb1 * math.tan(aw)},
        "gear": {"sap": diam(rb2, rho_start2), "lowest_single": diam(rb2, rho_a2 - pb),
                 "highest_single": diam(rb2, rho_start2 + pb), "tip_thickness": tip_thickness(Z2, X2, DA2),
                 "span": span(Z2, X2, 3)},
    }


def iso_6336_1(eps_a, load_n_per_mm):
    """Method B for spur gears, steel, solid blanks (C_R = 1), C_M = 0.8: q', c'_th = 1/q',
    C_B = [1 + 0.5 (1.2 - h_fP/m)][1 - 0.02 (20 - alpha)], c' = c'_th C_M C_R C_B
    (load / 100)^0.25 below 100 N/mm, c_gamma_alpha = c' (0.75 eps_a + 0.25), N/(mm um)."""
    q = (0.04723 + 0.15551 / Z1 + 0.25791 / Z2 - 0.00635 * X1 - 0.11654 * X1 / Z1
         - 0.00193 * X2 - 0.24188 * X2 / Z2 + 0.00529 * X1**2 + 0.00182 * X2**2)
    c_b = (1 + 0.5 * (1.2 - 1.25)) * (1 - 0.02 * (20 - 20))
    c_prime = 0.8 * c_b / q * min(load_n_per_mm / 100.0, 1.0) ** 0.25
    return c_prime, c_prime * (0.75 * eps_a + 0.25)


def iso_6336_2(aw, eps_a):
    """sigma_H0 = Z_H Z_E Z_eps Z_beta sqrt(F_t / (d1 b) (u + 1) / u) (N/mm^2) for spur gears:
    Z_H = sqrt(2 cos(a_w) / (cos(a)^2 sin(a_w))), Z_E = sqrt(1 / (pi 2 (1 - nu^2) / E)),
    Z_eps = sqrt((4 - eps_a) / 3), Z_beta = 1, F_t = 2 T1 / d1. Also Z_B, the single pair
    factor that carries the pitch-point value to the pinion's inner point of single contact B."""
    d1, u = M * Z1, Z2 / Z1
    z_h = math.sqrt(2 * math.cos(aw) / (math.cos(ALPHA) ** 2 * math.sin(aw)))
    z_e = math.sqrt(1 / (math.pi * 2 * (1 - NU**2) / E))
    z_eps = math.sqrt((4 - eps_a) / 3)
    nominal = math.sqrt(2 * T1_NMM / d1 / (d1 * B) * (u + 1) / u)
    rb1, rb2 = d1 / 2 * math.cos(ALPHA), M * Z2 / 2 * math.cos(ALPHA)
    m1 = math.sqrt((DA1 / 2 / rb1) ** 2 - 1) - 2 * math.pi / Z1
    m2 = math.sqrt((DA2 / 2 / rb2) ** 2 - 1) - (eps_a - 1) * 2 * math.pi / Z2
    z_b = math.tan(aw) / math.sqrt(m1 * m2)
    return {"Z_H": z_h, "Z_E": z_e, "Z_eps": z_eps, "Z_B": z_b,
            "hertz_one_pair": z_h * z_e * nominal, "sigma_H0": z_h * z_e * z_eps * nominal}


@pytest.fixture(scope="module")
def fzg_c():
    """The published pair and its LTCA (unmodified, aligned) on a 32 x 10 grid with the default
    (FE-corrected) compliance on 9 roll points: 0.6 % from the default 64 x 30 grid in c'."""
    exp = load_experiment(FZG_C)
    exp = exp.model_copy(update={"ltca": exp.ltca.model_copy(update={"positions": POSITIONS, "face_slices": SLICES})})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")                     # the tight mesh of the rounded shifts
        pair = g.pair_from_experiment(exp)
        comp = build_tooth_compliance(pair, *exp.elastic_constants(), exp.ltca.face_slices, roll_points=9)
        model = ltca.ContactModel.from_experiment(exp, compliance=comp)
    design, ideal = exp.designs["unmodified"], exp.conditions["ideal"]
    ls9 = model.analyse(design, ideal)
    p = pair.pinion
    at_150 = model.at_force(150.0 * B * p.pitch_radius_m / p.base_radius_m).analyse(design, ideal)
    return pair, ls9, at_150


def test_geometry_against_iso_21771(fzg_c):
    pair, _, _ = fzg_c
    iso, s = iso_21771(), pair.summary()
    print(f"p_b {iso['pb']:.6f} mm, g_a {iso['g_a']:.6f} mm, eps_a {iso['eps_a']:.6f}, a_w "
          f"{math.degrees(iso['aw']):.6f} deg; SAP {iso['pinion']['sap']:.4f} / {iso['gear']['sap']:.4f} mm")
    pairwise = {"base_pitch_mm": iso["pb"], "path_of_contact_mm": iso["g_a"], "contact_ratio": iso["eps_a"],
                "operating_pressure_angle_deg": math.degrees(iso["aw"]), "line_of_action_mm": iso["line"]}
    for key, value in pairwise.items():
        assert s["pair"][key] == pytest.approx(value, rel=1e-9), key
    for name in ("pinion", "gear"):
        ours, ref = s[name], iso[name]
        assert ours["start_active_profile_diameter_mm"] == pytest.approx(ref["sap"], rel=1e-9)
        assert ours["lowest_single_contact_diameter_mm"] == pytest.approx(ref["lowest_single"], rel=1e-9)
        assert ours["highest_single_contact_diameter_mm"] == pytest.approx(ref["highest_single"], rel=1e-9)
        # measured on the generated flank: the tip thickness and the span over 3 teeth
        assert ours["tip_thickness_mm"] == pytest.approx(ref["tip_thickness"], rel=1e-6)
        assert ours["span_teeth"] == 3 and ours["span_measurement_mm"] == pytest.approx(ref["span"], rel=1e-9)
        # the active profile starts on the involute: no interference
        assert ours["start_active_profile_diameter_mm"] > ours["form_diameter_mm"]
    # the pitch point lies in single contact (eps_a < 2): there one pair carries the whole load
    rho_c = iso["pinion"]["rho_pitch"]
    assert 2 * math.hypot(pair.pinion.base_radius_m * 1e3, rho_c) == pytest.approx(2 * A * Z1 / (Z1 + Z2), rel=1e-12)
    assert s["pinion"]["lowest_single_contact_diameter_mm"] < 2 * A * Z1 / (Z1 + Z2) < s["pinion"]["highest_single_contact_diameter_mm"]


def test_stiffness_against_iso_6336_1(fzg_c):
    pair, ls9, at_150 = fzg_c
    eps_a = iso_21771()["eps_a"]
    ratios = {}
    for label, res, load in (("150 N/mm", at_150, 150.0), ("LS 9", ls9, 2 * T1_NMM / (M * Z1) / B)):
        s = res.summary
        c_prime, c_gamma = iso_6336_1(eps_a, load)
        assert s["iso_single_pair_stiffness_n_per_mm_um"] == pytest.approx(c_prime, rel=1e-12)
        assert s["iso_mesh_stiffness_n_per_mm_um"] == pytest.approx(c_gamma, rel=1e-12)
        c1, cg = s["single_pair_stiffness_n_per_mm_um"], s["mesh_stiffness_n_per_mm_um"]
        ratios[label] = (c1, cg, c1 / c_prime, cg / c_gamma)
        print(f"{label} ({load:.1f} N/mm): c' ours {c1:.2f}, ISO {c_prime:.2f} (ratio {c1 / c_prime:.3f}); "
              f"c_gamma_alpha ours {cg:.2f}, ISO {c_gamma:.2f} (ratio {cg / c_gamma:.3f}); "
              f"c_gamma_alpha / c' ours {cg / c1:.3f}, ISO {0.75 * eps_a + 0.25:.3f}")
    assert ratios["150 N/mm"][2] == pytest.approx(ELASTIC_OVER_ISO, rel=C_PRIME_REL)
    assert ratios["LS 9"][2] == pytest.approx(ELASTIC_OVER_ISO, rel=C_PRIME_LS9_REL)
    for label in ratios:
        assert ratios[label][3] == pytest.approx(ELASTIC_OVER_ISO, rel=C_GAMMA_REL)
    # what the LS 9 gap is made of: the secant stiffness rises with the load (Hertz flattening)
    rise = ratios["LS 9"][0] / ratios["150 N/mm"][0]
    print(f"c' at LS 9 / c' at 150 N/mm = {rise:.3f}")
    assert 1.02 < rise < 1.10


def hertz_one_pair_mpa(rho1_mm):
    """Hertz line contact of the whole load on one pair at pinion roll rho1: p0 = sqrt(w E* / (pi R)),
    w = F_bn / b = T1 / (r_b1 b), R = rho1 rho2 / (rho1 + rho2), rho1 + rho2 = a sin(a_w) (Johnson 1985)."""
    rb1 = M * Z1 / 2 * math.cos(ALPHA)
    rho2_mm = iso_21771()["line"] - rho1_mm
    e_star = E / (2 * (1 - NU**2))
    return math.sqrt(T1_NMM / rb1 / B * e_star / (math.pi * rho1_mm * rho2_mm / (rho1_mm + rho2_mm)))


def test_pitch_point_pressure_against_iso_6336_2(fzg_c):
    pair, ls9, _ = fzg_c
    iso = iso_21771()
    hertz = iso_6336_2(iso["aw"], iso["eps_a"])
    rho_c = iso["pinion"]["rho_pitch"]
    # ISO's Z_H Z_E sqrt(F_t / (d1 b) (u + 1) / u) is the Hertz pressure of the whole load at the pitch point
    assert hertz["hertz_one_pair"] == pytest.approx(hertz_one_pair_mpa(rho_c), rel=1e-12)
    dist = ls9.load_distribution
    pairs = dist.groupby("position").pair.nunique()
    edge = edge_zone(int(dist.face_slice.max()) + 1)
    flank = dist[~dist.corner_contact & ~edge[dist.face_slice.to_numpy()]]
    # the flank pressure away from the face ends at each position of single contact, linearly
    # interpolated to the pitch point
    per_position = flank.groupby("position").agg(roll=("pinion_roll_mm", "mean"), p=("pressure_mpa", "max"))
    single = per_position[pairs.reindex(per_position.index) == 1].sort_values("roll")
    assert single.roll.min() < rho_c < single.roll.max()        # eps_a < 2: the pitch point is in single contact
    ours = float(np.interp(rho_c, single.roll, single.p))
    s = ls9.summary
    print(f"pitch point: ours {ours:.1f} MPa; Hertz, whole load on one pair (Z_eps = 1) {hertz['hertz_one_pair']:.1f}; "
          f"ISO sigma_H0 {hertz['sigma_H0']:.1f} (Z_H {hertz['Z_H']:.4f}, Z_E {hertz['Z_E']:.2f}, Z_eps {hertz['Z_eps']:.4f}); "
          f"ours / sigma_H0 {ours / hertz['sigma_H0']:.4f}")
    assert ours == pytest.approx(hertz["hertz_one_pair"], rel=PITCH_PRESSURE_REL)
    # ISO's Z_eps = sqrt((4 - eps_a) / 3) < 1 is its contact-ratio factor: sigma_H0 sits below the
    # pressure of the single pair at the pitch point by that factor
    assert ours / hertz["sigma_H0"] == pytest.approx(1 / hertz["Z_eps"], rel=PITCH_PRESSURE_REL)
    # the cycle's largest flank pressure: where loaded single contact begins. ISO's Z_B puts it at the
    # inner point B of the rigid pair; under load the leaving pair stays in contact past E
    # (contact_after_path_mm), so single contact, and the peak, begin that much later on the pinion
    rho_b = math.sqrt((DA1 / 2) ** 2 - (M * Z1 / 2 * math.cos(ALPHA)) ** 2) - iso["pb"]
    first_single = float(single.roll.iloc[0])
    step = iso["pb"] / POSITIONS                 # roll between two mesh positions
    print(f"cycle max {s['max_contact_pressure_mpa']:.1f} MPa at roll {first_single:.3f} mm; ISO Z_B x Hertz "
          f"{hertz['Z_B'] * hertz['hertz_one_pair']:.1f} (Z_B {hertz['Z_B']:.4f}) at B, roll {rho_b:.3f} mm; "
          f"Hertz at the first single-contact roll {hertz_one_pair_mpa(first_single):.1f}; "
          f"contact past E {s['contact_after_path_mm']:.3f} mm")
    # the last position with the leaving pair loaded is contact_after_path_mm past E, i.e. past B
    # for the pinion's pair; single contact begins at the next position
    assert first_single == pytest.approx(rho_b + s["contact_after_path_mm"] + step, abs=1e-6)
    assert s["max_contact_pressure_mpa"] == pytest.approx(hertz_one_pair_mpa(first_single), rel=PITCH_PRESSURE_REL)
    assert hertz["hertz_one_pair"] < s["max_contact_pressure_mpa"] < hertz["Z_B"] * hertz["hertz_one_pair"]
