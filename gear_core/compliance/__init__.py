"""Tooth compliance for the LTCA: potential energy (energy.py), 2D finite elements (fe.py),
coupling across the face (face.py) and the cached per-macro-geometry build (build.py).

Reference for the LTCA: see build_tooth_compliance(method=...). All SI; per-width compliance
q in m^2/N (deflection of one tooth along the line of action = q F / L), influence in m/N.
"""

from .build import (MemberCompliance, ToothCompliance, active_roll_range_m,  # noqa: F401
                    build_tooth_compliance)
from .energy import (ComplianceError, default_inner_radius_m, load_geometry,  # noqa: F401
                     sainsot_foundation, tooth_compliance_pe, yang_lin_base_circle)
from .face import face_influence_matrix, slice_centres_m  # noqa: F401


def tooth_compliance_fe(*args, **kwargs):
    """2D FE tooth compliance (lazy import of scikit-fem); see gear_core.compliance.fe."""
    from .fe import tooth_compliance_fe as _fe
    return _fe(*args, **kwargs)
