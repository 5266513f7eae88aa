"""Tooth compliance built once per macro-geometry for the LTCA (cached in the store)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..contact import halfspace_depth_matrix
from ..geometry import Member, Pair
from .energy import ComplianceError, default_inner_radius_m, tooth_compliance_pe
from .face import face_influence_matrix, slice_centres_m

MEMBERS = ("pinion", "gear")
_Q_COLUMNS = ("bending", "shear", "axial", "foundation", "total")


def active_roll_range_m(pair: Pair, member_name: str, margin: float = 0.05):
    """Roll range of the active profile, SAP - margin * (tip - SAP) .. tip (not below the form
    circle nor the base circle), for 'pinion' or 'gear'."""
    if member_name == "pinion":
        mem, sap = pair.pinion, pair.start_roll_m
    elif member_name == "gear":
        mem, sap = pair.gear, pair.line_of_action_length_m - pair.end_roll_m
    else:
        raise ComplianceError(f"member must be 'pinion' or 'gear', got {member_name!r}")
    tip = mem.tip_roll_length_m
    low = max(sap - margin * (tip - sap), mem.form_roll_length_m, 1e-3 * mem.module_m)
    return low, tip


@dataclass
class MemberCompliance:
    roll_m: np.ndarray          # (R,)
    q: pd.DataFrame             # per-width compliance components (m^2/N), one row per roll
    depth_m: np.ndarray         # (R,) flank-to-centre-line distance along the load line
    lever_arm_m: np.ndarray     # (R,) root circle to load line on the centre line
    B: np.ndarray               # (R, N, N) face influence (m/N)


@dataclass
class ToothCompliance:
    """Per-member roll grid, per-width compliance q(rho) and face influence B[r, i, j].

    LTCA use: C = B_pinion(rho1) + B_gear(rho2) + H(b) - D_pinion - D_gear, with H from
    gear_core.contact.boussinesq_strip_matrix and D = :meth:`depth_matrix` (the half-space part
    below the tooth centre line, which the tooth compliance already contains).
    """

    face_width_m: float
    n_slices: int
    youngs_modulus_pa: float
    poisson_ratio: float
    method: str
    members: dict = field(default_factory=dict)

    @property
    def z_m(self):
        return slice_centres_m(self.face_width_m, self.n_slices)[0]

    @property
    def dz_m(self):
        return self.face_width_m / self.n_slices

    def _member(self, member: str) -> MemberCompliance:
        if member not in self.members:
            raise ComplianceError(f"member must be one of {sorted(self.members)}, got {member!r}")
        return self.members[member]

    def _weights(self, member, roll_m):
        mc = self._member(member)
        roll = np.asarray(roll_m, dtype=float)
        x = np.clip(roll, mc.roll_m[0], mc.roll_m[-1])
        i0 = np.clip(np.searchsorted(mc.roll_m, x, side="right") - 1, 0, mc.roll_m.size - 2)
        t = (x - mc.roll_m[i0]) / (mc.roll_m[i0 + 1] - mc.roll_m[i0])
        return mc, i0, t

    def interpolate(self, member: str, roll_m):
        """B (..., N, N) (m/N) at roll lengths (...,), linear in roll, clamped to the grid."""
        mc, i0, t = self._weights(member, roll_m)
        t = t[..., None, None]
        return (1 - t) * mc.B[i0] + t * mc.B[i0 + 1]

    def compliance_per_width(self, member: str, roll_m, component: str = "total"):
        """q (m^2/N) at roll lengths, linear interpolation."""
        mc, i0, t = self._weights(member, roll_m)
        v = mc.q[component].to_numpy()
        return (1 - t) * v[i0] + t * v[i0 + 1]

    def depth(self, member: str, roll_m):
        mc, i0, t = self._weights(member, roll_m)
        return (1 - t) * mc.depth_m[i0] + t * mc.depth_m[i0 + 1]

    def depth_matrix(self, member: str, roll_m):
        """D (..., N, N) (m/N): Boussinesq displacement of this body at the centre-line depth
        (gear_core.contact.halfspace_depth_matrix) to subtract from the contact term."""
        h = np.asarray(self.depth(member, roll_m))[..., None] * np.ones(self.n_slices)
        return halfspace_depth_matrix(self.z_m, self.dz_m, h, self.youngs_modulus_pa, self.poisson_ratio)

    # -- tidy frame for the store ---------------------------------------------------------
    def to_frame(self) -> pd.DataFrame:
        """One row per (member, roll index, slice i, slice j) with influence_m_per_n, and the
        per-roll and global quantities repeated as columns (tidy, Parquet friendly)."""
        n = self.n_slices
        ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        frames = []
        for name, mc in self.members.items():
            r = mc.roll_m.size
            df = pd.DataFrame({
                "member": name,
                "roll_index": np.repeat(np.arange(r), n * n),
                "slice_i": np.tile(ii.ravel(), r),
                "slice_j": np.tile(jj.ravel(), r),
                "influence_m_per_n": mc.B.reshape(-1),
            })
            per_roll = mc.q.copy()
            per_roll["depth_m"] = mc.depth_m
            per_roll["lever_arm_m"] = mc.lever_arm_m
            per_roll = per_roll.rename(columns={c: f"q_{c}_m2_per_n" for c in _Q_COLUMNS})
            per_roll["roll_index"] = np.arange(r)
            frames.append(df.merge(per_roll, on="roll_index", how="left"))
        out = pd.concat(frames, ignore_index=True)
        out["face_width_m"] = self.face_width_m
        out["n_slices"] = n
        out["youngs_modulus_pa"] = self.youngs_modulus_pa
        out["poisson_ratio"] = self.poisson_ratio
        out["method"] = self.method
        return out

    @classmethod
    def from_frame(cls, df: pd.DataFrame) -> "ToothCompliance":
        need = {"member", "roll_index", "slice_i", "slice_j", "influence_m_per_n", "roll_m",
                "face_width_m", "n_slices", "youngs_modulus_pa", "poisson_ratio", "method"}
        missing = need - set(df.columns)
        if missing:
            raise ComplianceError(f"tooth compliance frame: missing columns {sorted(missing)}")
        n = int(df["n_slices"].iloc[0])
        tc = cls(float(df["face_width_m"].iloc[0]), n, float(df["youngs_modulus_pa"].iloc[0]),
                 float(df["poisson_ratio"].iloc[0]), str(df["method"].iloc[0]))
        for name, g in df.groupby("member", sort=False):
            g = g.sort_values(["roll_index", "slice_i", "slice_j"])
            r = int(g["roll_index"].max()) + 1
            if len(g) != r * n * n:
                raise ComplianceError(f"tooth compliance frame: member {name!r} has {len(g)} rows, expected {r * n * n}")
            per = g.drop_duplicates("roll_index")
            q = pd.DataFrame({"roll_m": per["roll_m"].to_numpy()})
            for c in _Q_COLUMNS:
                q[c] = per[f"q_{c}_m2_per_n"].to_numpy()
            tc.members[str(name)] = MemberCompliance(
                q["roll_m"].to_numpy(), q, per["depth_m"].to_numpy(), per["lever_arm_m"].to_numpy(),
                g["influence_m_per_n"].to_numpy().reshape(r, n, n))
        return tc


def build_tooth_compliance(pair: Pair, youngs_modulus_pa: float, poisson_ratio: float, face_slices: int,
                           roll_points: int = 25, method: str = "pe", plane: str = "strain",
                           inner_radius_m: dict | None = None) -> ToothCompliance:
    """Build the LTCA compliance of both members on the common contact face.

    method: 'pe' (potential energy, :func:`tooth_compliance_pe`), 'fe' (2D FE,
    :func:`gear_core.compliance.fe.tooth_compliance_fe`) or 'pe_fe' (PE with its components scaled
    by the FE/PE ratio on the grid, smoothed). Reference for the LTCA: 'pe' (default): its single
    pair stiffness is within 5 % of ISO 6336-1 c' and c_gamma_alpha for the paper pair, while the
    2D FE is 15-30 % stiffer than PE and matches c'_th C_B (tests/validation/test_compliance_iso.py).
    Common face: width min(b1, b2), both centred on the same mid-face; N equal slices.
    """
    if face_slices < 1:
        raise ComplianceError(f"face_slices must be >= 1, got {face_slices}")
    width = min(pair.pinion.face_width_m, pair.gear.face_width_m)
    tc = ToothCompliance(width, int(face_slices), float(youngs_modulus_pa), float(poisson_ratio), method)
    for name in MEMBERS:
        mem: Member = getattr(pair, name)
        lo, hi = active_roll_range_m(pair, name)
        roll = np.linspace(lo, hi, int(roll_points))
        r_int = (inner_radius_m or {}).get(name) or default_inner_radius_m(mem)
        q = tooth_compliance_pe(mem, youngs_modulus_pa, poisson_ratio, roll, plane=plane, inner_radius_m=r_int)
        if method in ("fe", "pe_fe"):
            from .fe import tooth_compliance_fe
            fe = tooth_compliance_fe(mem, youngs_modulus_pa, poisson_ratio, roll, plane=plane, inner_radius_m=r_int)
            ratio = fe["total"].to_numpy() / q["total"].to_numpy()
            if method == "pe_fe":
                # smooth the FE/PE ratio with a quadratic fit in roll (FE mesh noise)
                c = np.polyfit(roll, ratio, 2)
                ratio = np.polyval(c, roll)
            for col in _Q_COLUMNS:
                q[col] = q[col] * ratio
        elif method != "pe":
            raise ComplianceError(f"method must be 'pe', 'fe' or 'pe_fe', got {method!r}")
        B = face_influence_matrix(q["total"].to_numpy(), q["u_f_m"].to_numpy(), width, int(face_slices))
        qq = q[["roll_m", *_Q_COLUMNS]].reset_index(drop=True)
        tc.members[name] = MemberCompliance(roll, qq, q["depth_m"].to_numpy(), q["u_f_m"].to_numpy(), B)
    return tc
