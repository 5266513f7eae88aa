"""3D tooth flank surfaces with micro-geometry, and STL meshes of whole gears.

The unmodified flank is the rack-cutter envelope of :func:`gear_core.geometry.generate_flank`
(right flank of the tooth centred on +y, root-space centre to tip); the left flank is its mirror
image in the tooth's symmetry plane x = 0. The face coordinate z runs from -b/2 to +b/2 about the
common mid-face.

Modifications are normal deviations delta(rho, z) = tip relief(rho) + crowning(z) of
:func:`gear_core.geometry.flank_deviation_m` (material removed), applied on the involute only;
the root circle and the trochoidal fillet are left as generated. A modified point moves inward
along the unmodified unit normal n0:

    P(rho, z) = P0(rho) + z e_z - delta(rho, z) n0(rho)

and the modified surface normal is, to first order in the slopes of delta,

    n = normalise(n0 + (d delta / ds) / (1 - delta / rho) t0 + (d delta / dz) e_z),

with t0 the unit profile tangent towards the tip, ds = rho / r_b d rho the involute arc length
(REFERENCES.md) and rho the involute's radius of curvature (its roll length): this is the exact
normal of P (it is perpendicular to dP/ds and dP/dz).

The STL of a whole gear joins every tooth's modified flanks, tip arcs and the root, at every
face slice, into a closed triangulated surface with both end faces. The end faces are fans
about the axis (or rings to the bore), which needs the transverse outline to be star-shaped
about the axis: its polar angle must increase monotonically, which holds for gears without
undercut and is checked. Coordinates in the STL are in millimetres (STL has no units; CAD
assumes mm).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from . import geometry
from .config import Experiment, FlankModification
from .geometry import GeometryError, Member

KIND_NAMES = {geometry.ROOT: "root", geometry.FILLET: "fillet", geometry.INVOLUTE: "involute",
              geometry.TIP: "tip"}
MEMBERS = ("pinion", "gear")
_H_ROLL = 1e-9   # m, step for the slope of the deviation


def _tangent(p: geometry.Flank):
    """Unit profile tangent towards the tip, perpendicular to the normal."""
    tx, ty = -p.ny, p.nx
    dx, dy = np.gradient(p.x_m), np.gradient(p.y_m)
    sign = np.where(tx * dx + ty * dy >= 0, 1.0, -1.0)
    return sign * tx, sign * ty


def member_surface(member: Member, modification: FlankModification | None,
                   n_profile: int = 200, n_face: int = 41) -> dict[str, np.ndarray]:
    """Modified right-flank surface of one member on an (n_face, n_profile) grid, SI units.

    Returns arrays x, y, z, nx, ny, nz, deviation (all (n_face, n_profile)), and the profile
    arrays roll (m, NaN off the involute) and kind (n_profile,). The left flank is the mirror
    image (x -> -x, nx -> -nx), see :func:`mirror`.
    """
    if n_face < 2:
        raise ValueError(f"n_face must be at least 2, got {n_face}")
    mod = modification if modification is not None else FlankModification()
    p = geometry.generate_flank(member, n_profile)
    b = member.face_width_m
    z = np.linspace(-0.5 * b, 0.5 * b, n_face)
    inv = p.kind == geometry.INVOLUTE
    roll = np.where(inv, p.roll_m, 0.0)
    zz = z[:, None]
    dev = np.where(inv, geometry.flank_deviation_m(member, mod, roll[None, :], zz), 0.0)
    # slopes of the deviation: along the profile arc length and across the face
    d_roll = (geometry.flank_deviation_m(member, mod, roll + _H_ROLL, 0.0)
              - geometry.flank_deviation_m(member, mod, roll - _H_ROLL, 0.0)) / (2 * _H_ROLL)
    ds_droll = np.maximum(roll, 1e-12) / member.base_radius_m
    # the offset curve is shorter by (1 - delta / rho): the involute's radius of curvature is rho
    shrink = 1.0 - dev / np.maximum(roll, 1e-12)[None, :]
    slope_s = np.where(inv, d_roll / ds_droll, 0.0)[None, :] / shrink
    hz = 1e-6 * b
    slope_z = np.where(inv, (geometry.crowning_m(member, mod, zz + hz)
                             - geometry.crowning_m(member, mod, zz - hz)) / (2 * hz), 0.0)
    tx, ty = _tangent(p)
    x = p.x_m - dev * p.nx
    y = p.y_m - dev * p.ny
    nx = p.nx + slope_s * tx
    ny = p.ny + slope_s * ty
    nz = np.broadcast_to(slope_z, dev.shape)
    norm = np.sqrt(nx**2 + ny**2 + nz**2)
    return {
        "x": x, "y": y, "z": np.broadcast_to(zz, dev.shape), "nx": nx / norm, "ny": ny / norm,
        "nz": nz / norm, "deviation": dev, "roll": np.where(inv, p.roll_m, np.nan), "kind": p.kind,
    }


def mirror(surface: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Left flank from the right one: mirror in the tooth's symmetry plane x = 0."""
    out = dict(surface)
    out["x"], out["nx"] = -surface["x"], -surface["nx"]
    return out


def _right_surfaces(exp: Experiment, designs, n_profile: int, n_face: int):
    """(design, member name, right-flank surface) of both gears of the designs (all when None)."""
    designs = list(exp.designs) if designs is None else list(designs)
    members = {name: geometry.member_from_experiment(exp, name) for name in MEMBERS}
    for design in designs:
        spec = exp.designs[design]
        for name, mem in members.items():
            yield design, name, member_surface(mem, getattr(spec, name), n_profile, n_face)


def _kind_names(kind) -> np.ndarray:
    """Point kind codes (0 root, 1 fillet, 2 involute, 3 tip) as names."""
    return np.array([KIND_NAMES[k] for k in range(4)], dtype=object)[kind]


def surface_table(exp: Experiment, designs=None, n_profile: int = 200, n_face: int = 41) -> pd.DataFrame:
    """Tidy table of the modified flank surfaces of both gears of every design.

    Columns: design, member, flank ('left'|'right'), profile_index (0 at the root-space centre),
    face_index (0 at z = -b/2), x_mm, y_mm, z_mm, nx, ny, nz (unit outward normal), roll_mm
    (NaN off the involute), kind ('root'|'fillet'|'involute'), deviation_um.
    """
    frames = []
    for design, name, right in _right_surfaces(exp, designs, n_profile, n_face):
        for flank, s in (("left", mirror(right)), ("right", right)):
            frames.append(_frame(design, name, flank, s))
    return pd.concat(frames, ignore_index=True)


def _frame(design: str, member: str, flank: str, s: dict) -> pd.DataFrame:
    n_face, n_prof = s["x"].shape
    fi, pi = np.meshgrid(np.arange(n_face), np.arange(n_prof), indexing="ij")
    kinds = _kind_names(s["kind"])
    n = n_face * n_prof
    return pd.DataFrame({
        "design": np.full(n, design, dtype=object),
        "member": np.full(n, member, dtype=object),
        "flank": np.full(n, flank, dtype=object),
        "profile_index": pi.ravel(), "face_index": fi.ravel(),
        "x_mm": 1e3 * s["x"].ravel(), "y_mm": 1e3 * s["y"].ravel(), "z_mm": 1e3 * np.asarray(s["z"]).ravel(),
        "nx": s["nx"].ravel(), "ny": s["ny"].ravel(), "nz": np.asarray(s["nz"]).ravel(),
        "roll_mm": np.tile(1e3 * s["roll"], n_face),
        "kind": np.tile(kinds, n_face),
        "deviation_um": 1e6 * s["deviation"].ravel(),
    })


def profile_table(exp: Experiment, designs=None, n_points: int = 200) -> pd.DataFrame:
    """2D transverse profiles of both gears of every design at mid-face (z = 0, no crowning).

    Columns: design, member, flank, point_index, x_mm, y_mm, radius_mm, nx, ny, roll_mm, kind,
    deviation_um (tip relief at mid-face).
    """
    frames = []
    for design, name, right in _right_surfaces(exp, designs, n_points, 3):
        mid = {k: (v[1] if np.ndim(v) == 2 else v) for k, v in right.items()}
        for flank, s in (("left", mirror(mid)), ("right", mid)):
            n = len(s["x"])
            frames.append(pd.DataFrame({
                "design": np.full(n, design, dtype=object), "member": np.full(n, name, dtype=object),
                "flank": np.full(n, flank, dtype=object), "point_index": np.arange(n),
                "x_mm": 1e3 * s["x"], "y_mm": 1e3 * s["y"], "radius_mm": 1e3 * np.hypot(s["x"], s["y"]),
                "nx": s["nx"], "ny": s["ny"], "roll_mm": 1e3 * s["roll"], "kind": _kind_names(s["kind"]),
                "deviation_um": 1e6 * s["deviation"],
            }))
    return pd.concat(frames, ignore_index=True)


# --------------------------------------------------------------------------- whole-gear mesh


def transverse_outlines(member: Member, modification: FlankModification | None,
                        n_profile: int = 40, n_face: int = 11, n_tip: int = 6):
    """Closed outlines (counterclockwise, all teeth) at every face slice.

    Returns (xy, z): xy of shape (n_face, N, 2) in m, without repeating the first point, and the
    face positions z (n_face,). Per tooth: right flank root -> tip, ``n_tip`` points on the tip
    arc, left flank tip -> root (its root-space-centre point is the next tooth's first point).
    Raises GeometryError when an outline is not star-shaped about the axis.
    """
    if member.form_roll_length_m < 0:
        raise GeometryError(
            f"gear with z = {member.teeth}, x = {member.profile_shift}: undercut, the transverse "
            "outline is not star-shaped about the axis; cannot close the end faces"
        )
    right = member_surface(member, modification, n_profile, n_face)
    left = mirror(right)
    xr, yr = right["x"], right["y"]
    xl, yl = left["x"][:, ::-1][:, :-1], left["y"][:, ::-1][:, :-1]
    # tip arc between the two (modified) tip corners, at their radius
    r_tip = np.hypot(xr[:, -1], yr[:, -1])
    phi_r = np.arctan2(yr[:, -1], xr[:, -1])
    phi_l = np.arctan2(yl[:, 0], xl[:, 0])
    t = np.linspace(0, 1, n_tip + 2)[1:-1]
    phi_t = phi_r[:, None] + (phi_l - phi_r)[:, None] * t[None, :]
    xt, yt = r_tip[:, None] * np.cos(phi_t), r_tip[:, None] * np.sin(phi_t)
    tooth_x = np.concatenate([xr, xt, xl], axis=1)
    tooth_y = np.concatenate([yr, yt, yl], axis=1)
    z_teeth = member.teeth
    k = 2 * math.pi * np.arange(z_teeth) / z_teeth
    c, s = np.cos(k)[:, None, None], np.sin(k)[:, None, None]
    # (teeth, n_face, n_tooth) -> (n_face, teeth * n_tooth)
    X = (c * tooth_x[None] - s * tooth_y[None]).transpose(1, 0, 2).reshape(n_face, -1)
    Y = (s * tooth_x[None] + c * tooth_y[None]).transpose(1, 0, 2).reshape(n_face, -1)
    phi = np.unwrap(np.arctan2(Y, X), axis=1)
    step = np.diff(np.concatenate([phi, phi[:, :1] + 2 * math.pi], axis=1), axis=1)
    if np.any(step <= 0) or np.any(np.abs(phi[:, -1] - phi[:, 0] + step[:, -1] - 2 * math.pi) > 1e-9):
        raise GeometryError(
            f"gear with z = {member.teeth}, x = {member.profile_shift}: the transverse outline is "
            "not star-shaped about the axis (undercut or looping fillet); cannot close the end faces"
        )
    z = np.asarray(right["z"])[:, 0]
    return np.stack([X, Y], axis=-1), z


def gear_triangles(member: Member, modification: FlankModification | None = None, *,
                   n_profile: int = 40, n_face: int = 11, n_tip: int = 6,
                   bore_diameter_m: float = 0.0) -> np.ndarray:
    """Triangles (n, 3, 3) in m of the closed surface of the whole gear, outward oriented.

    Side: quads between consecutive face slices, split in two. End faces: fans about the axis,
    or rings to the bore circle (same angles as the outline) plus the bore cylinder.
    """
    xy, z = transverse_outlines(member, modification, n_profile, n_face, n_tip)
    n_face, n = xy.shape[:2]
    if bore_diameter_m and 0.5 * bore_diameter_m >= member.root_radius_m:
        raise GeometryError(f"bore diameter {bore_diameter_m * 1e3:.3f} mm reaches the root circle")
    V = np.concatenate([xy, np.broadcast_to(z[:, None, None], (n_face, n, 1))], axis=-1)
    i, j = np.arange(n), np.roll(np.arange(n), -1)
    a, b = V[:-1, i], V[:-1, j]   # lower slice
    c, d = V[1:, j], V[1:, i]     # upper slice
    side = np.concatenate([np.stack([a, b, c], axis=-2), np.stack([a, c, d], axis=-2)], axis=0).reshape(-1, 3, 3)
    parts = [side]
    top, bot = V[-1], V[0]
    if not bore_diameter_m:
        for ring, zc, flip in ((top, z[-1], False), (bot, z[0], True)):
            centre = np.broadcast_to(np.array([0.0, 0.0, zc]), (n, 3))
            tri = np.stack([centre, ring[j], ring[i]] if flip else [centre, ring[i], ring[j]], axis=-2)
            parts.append(tri)
    else:
        rb = 0.5 * bore_diameter_m
        phi = np.arctan2(xy[..., 1], xy[..., 0])
        B = np.stack([rb * np.cos(phi), rb * np.sin(phi), np.broadcast_to(z[:, None], phi.shape)], axis=-1)
        for k, flip in ((-1, False), (0, True)):
            o, inner = V[k], B[k]
            t1 = [inner[i], o[i], o[j]]
            t2 = [inner[i], o[j], inner[j]]
            if flip:
                t1, t2 = t1[::-1], t2[::-1]
            parts += [np.stack(t1, axis=-2), np.stack(t2, axis=-2)]
        a, b, c, d = B[:-1, i], B[:-1, j], B[1:, j], B[1:, i]
        parts.append(np.concatenate([np.stack([a, c, b], axis=-2), np.stack([a, d, c], axis=-2)]).reshape(-1, 3, 3))
    return np.concatenate(parts, axis=0)


def gear_mesh(member: Member, modification: FlankModification | None = None, **kwargs):
    """numpy-stl Mesh of the whole gear, coordinates in mm (see :func:`gear_triangles`)."""
    from stl import mesh as stl_mesh

    class _Mesh(stl_mesh.Mesh):
        def get_header(self, name) -> str:   # reproducible bytes: no time stamp in the header
            name = name.decode() if isinstance(name, bytes) else str(name)
            return f"gearcore {Path(name).name}"[:80].ljust(80, " ")

    tri = gear_triangles(member, modification, **kwargs)
    m = _Mesh(np.zeros(len(tri), dtype=stl_mesh.Mesh.dtype))
    m.vectors[:] = 1e3 * tri
    m.update_normals()
    return m


def write_stl(path, member: Member, modification: FlankModification | None = None, **kwargs) -> Path:
    """Write the binary STL of the whole gear (mm) to ``path`` and return it."""
    from stl import Mode

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    gear_mesh(member, modification, **kwargs).save(str(path), mode=Mode.BINARY)
    return path


def stl_bytes(member: Member, modification: FlankModification | None = None, *, name: str = "gear", **kwargs) -> bytes:
    """Binary STL (mm) as bytes, e.g. for :func:`gear_core.store.write_file`."""
    import io

    from stl import Mode

    buf = io.BytesIO()
    gear_mesh(member, modification, **kwargs).save(name, fh=buf, mode=Mode.BINARY, update_normals=False)
    return buf.getvalue()
