"""The whole LTCA (face coupling, contact, rim coupling) against ISO 6336-1 method B for an
unmodified pair at 150 N/mm: single stiffness c' and mesh stiffness c_gamma_alpha as the LTCA
reports them (single_pair_stiffness_n_per_mm_um, mesh_stiffness_n_per_mm_um), beside the method B
values it reports (gear_core.ltca.iso6336), which are checked here against a hand calculation.
The paper pair with both faces 4.07 mm wide, as ISO's stiffness assumes."""

import math
import tomllib

import pytest

from gear_core import ltca
from gear_core.config import Design, parse_experiment
from gear_core.ltca import iso6336

pytestmark = pytest.mark.slow          # builds the tooth compliance of its own pair

PAPER = "experiments/paper_2022/gear_set.toml"
#: ISO's c' carries the empirical C_M = 0.8 (measured over theoretical stiffness of solid disc
#: gears), which an elastic model has not: expected at 1 / C_M = 1.25 x ISO, within 5 % (c') and
#: 12 % (c_gamma_alpha, whose factor 0.75 eps_a + 0.25 is itself empirical)
ELASTIC_OVER_ISO = 1.25
C_PRIME_REL, C_GAMMA_REL = 0.05, 0.12


def hand_iso_stiffness(z1, z2, x1, x2, hfp_over_m, alpha_deg, contact_ratio, load_n_per_mm):
    """ISO 6336-1:2019 method B written out: q', c'_th = 1/q', c' = c'_th C_M C_R C_B
    (load / 100)^0.25 below 100 N/mm, c_gamma_alpha = c' (0.75 eps_a + 0.25); C_M = 0.8,
    C_R = 1 (solid blanks), C_B = [1 + 0.5 (1.2 - h_fP/m)][1 - 0.02 (20 - alpha)], steel."""
    q = (0.04723 + 0.15551 / z1 + 0.25791 / z2 - 0.00635 * x1 - 0.11654 * x1 / z1
         - 0.00193 * x2 - 0.24188 * x2 / z2 + 0.00529 * x1**2 + 0.00182 * x2**2)
    c_b = (1 + 0.5 * (1.2 - hfp_over_m)) * (1 - 0.02 * (20 - alpha_deg))
    c_prime = 0.8 * c_b / q * min(load_n_per_mm / 100.0, 1.0) ** 0.25
    return c_b / q, c_prime, c_prime * (0.75 * contact_ratio + 0.25)


@pytest.fixture(scope="module")
def iso_case():
    """The unmodified paper pair at F_t / b = 150 N/mm (F_t at the pinion reference circle)."""
    data = tomllib.load(open(PAPER, "rb"))
    width_mm = data["gear"]["face_width_mm"]
    data["operating"]["pinion_torque_nmm"] = 150.0 * width_mm * 10.0   # r = 10 mm
    # ISO's c' is that of two faces of the same width: the paper pinion's 12 mm face would add
    # the support of its overhang (+19 % c', VALIDATION.md section 5, "Faces of different width")
    data["pinion"]["face_width_mm"] = width_mm
    exp = parse_experiment(data, "iso-case")
    model = ltca.ContactModel.from_experiment(exp)
    return model, model.analyse(Design(), exp.conditions["ideal"]).summary


def test_method_b_values_match_the_hand_calculation(iso_case):
    model, summary = iso_case
    theoretical, c_prime, c_gamma = hand_iso_stiffness(20, 58, 0.0, 0.0, 1.25, 20.0, model.pair.contact_ratio, 150.0)
    assert summary["iso_single_pair_stiffness_n_per_mm_um"] == pytest.approx(c_prime, rel=1e-12)
    assert summary["iso_mesh_stiffness_n_per_mm_um"] == pytest.approx(c_gamma, rel=1e-12)
    assert 1.0 / iso6336.theoretical_single_stiffness(20, 58, 0.0, 0.0) == pytest.approx(0.059452, rel=1e-4)
    # below 100 N/mm the load correction, for a steel / aluminium pair the modulus ratio
    low = iso6336.method_b_stiffness(model.pair, 25.0, 206e9, 70e9)
    assert low["c_prime"] == pytest.approx(c_prime * 0.25**0.25 * (2 * 206 * 70 / 276) / 206, rel=1e-12)
    assert iso6336.blank_factor(0.5, 3.0) == pytest.approx(1 + math.log(0.5) / (5 * math.exp(0.6)), rel=1e-12)


def test_mesh_stiffness_against_iso_6336(iso_case):
    model, summary = iso_case
    theoretical, c_prime, c_gamma = hand_iso_stiffness(20, 58, 0.0, 0.0, 1.25, 20.0, model.pair.contact_ratio, 150.0)
    c_single, c_mesh = summary["single_pair_stiffness_n_per_mm_um"], summary["mesh_stiffness_n_per_mm_um"]
    print(f"c' ours {c_single:.2f}, ISO {c_prime:.2f} (ratio {c_single / c_prime:.3f}); c'_th C_B {theoretical:.2f}; "
          f"c_gamma_alpha ours {c_mesh:.2f}, ISO {c_gamma:.2f} (ratio {c_mesh / c_gamma:.3f})")
    # the model is a theoretical (elastic) stiffness: 1 / C_M = 1.25 times ISO's c', the same
    # number and tolerances as tests/validation/test_compliance_iso.py (VALIDATION.md section 5)
    assert c_single / c_prime == pytest.approx(ELASTIC_OVER_ISO, rel=C_PRIME_REL)
    assert c_mesh / c_gamma == pytest.approx(ELASTIC_OVER_ISO, rel=C_GAMMA_REL)
    assert theoretical == pytest.approx(ELASTIC_OVER_ISO * c_prime, rel=1e-12)
