"""MuJoCo geoms as Rerun archetypes: each geom in its own shape, size and colour.

Shapes are expressed in the geom frame; the geom's pose in its body frame (`geom_pos`,
`geom_quat`) is a static Transform3D on the geom entity, and the body's world pose is the
(temporal or static) Transform3D on the body entity, so Rerun composes world_T_body @ body_T_geom.

Conventions converted here (measured with rerun-sdk 0.41, see MUJOCO-NOTES.md):
- MuJoCo quaternions are (w, x, y, z); Rerun's are (x, y, z, w).
- MuJoCo capsules and cylinders are centred on the geom origin with half-length `size[1]`;
  Rerun capsules run from z = 0 to z = length, Rerun cylinders are centred.
- An infinite MuJoCo plane (size 0) is drawn as a finite quad.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import rerun as rr

from cell.recording import paths

G = mujoco.mjtGeom
GEOM_KIND: dict[int, str] = {
    int(G.mjGEOM_PLANE): "plane",
    int(G.mjGEOM_HFIELD): "hfield",
    int(G.mjGEOM_SPHERE): "sphere",
    int(G.mjGEOM_CAPSULE): "capsule",
    int(G.mjGEOM_ELLIPSOID): "ellipsoid",
    int(G.mjGEOM_CYLINDER): "cylinder",
    int(G.mjGEOM_BOX): "box",
    int(G.mjGEOM_MESH): "mesh",
    int(G.mjGEOM_SDF): "sdf",
}

# The archetype each kind is drawn with and the name of its colour component.
KIND_ARCHETYPE: dict[str, tuple[type, str]] = {
    "box": (rr.Boxes3D, "colors"),
    "sphere": (rr.Ellipsoids3D, "colors"),
    "ellipsoid": (rr.Ellipsoids3D, "colors"),
    "capsule": (rr.Capsules3D, "colors"),
    "cylinder": (rr.Cylinders3D, "colors"),
    "plane": (rr.Mesh3D, "albedo_factor"),
    "hfield": (rr.Mesh3D, "albedo_factor"),
    "mesh": (rr.Mesh3D, "albedo_factor"),
    "sdf": (rr.Mesh3D, "albedo_factor"),
}

# MuJoCo XML reference, geom/rgba: the internal default; any other value takes precedence over
# the geom's material colour.
MUJOCO_DEFAULT_GEOM_RGBA = np.array([0.5, 0.5, 0.5, 1.0])
# An infinite plane (size[0] or size[1] == 0) is drawn this many model extents wide (half size),
# and never smaller than INFINITE_PLANE_MIN_HALF_M (m); MuJoCo itself draws to the far clip plane.
INFINITE_PLANE_EXTENTS = 2.0
INFINITE_PLANE_MIN_HALF_M = 5.0
RGB_TEXTURE_ROLE = int(mujoco.mjtTextureRole.mjTEXROLE_RGB)
# MuJoCo's default visual groups: 0, 1 and 2 are shown, 3..5 hidden (mjvOption.geomgroup).
FIRST_HIDDEN_GROUP = 3


@dataclass(frozen=True)
class GeomShape:
    """One geom ready to log: entity, kind, local pose (Rerun order) and colour."""

    geom_id: int
    body_id: int
    kind: str
    entity: str
    shape: rr.AsComponents
    pos: np.ndarray
    quat_xyzw: np.ndarray
    rgba: np.ndarray
    group: int

    @property
    def hidden_by_default(self) -> bool:
        """True for geoms MuJoCo's viewer hides by default (collision group 3 and above)."""
        return self.group >= FIRST_HIDDEN_GROUP or self.rgba[3] <= 0.0


def wxyz_to_xyzw(quat: np.ndarray) -> np.ndarray:
    """MuJoCo (w, x, y, z) -> Rerun (x, y, z, w); works on (..., 4) arrays."""
    return quat[..., [1, 2, 3, 0]]


def rgba_u8(rgba: np.ndarray) -> np.ndarray:
    """RGBA in 0..1 floats -> 0..255 bytes (Rerun's Rgba32 storage)."""
    return np.clip(np.round(np.asarray(rgba, dtype=float) * 255.0), 0, 255).astype(np.uint8)


def texture_mean_rgb(model: mujoco.MjModel, tex_id: int) -> np.ndarray:
    """Mean RGB (0..1) of a texture: the one colour a textured material is drawn with here."""
    adr, channels = int(model.tex_adr[tex_id]), int(model.tex_nchannel[tex_id])
    size = int(model.tex_width[tex_id]) * int(model.tex_height[tex_id]) * channels
    pixels = np.asarray(model.tex_data[adr:adr + size]).reshape(-1, channels)
    rgb = pixels[:, :3].mean(axis=0) / 255.0 if channels >= 3 else np.repeat(pixels.mean() / 255.0, 3)
    return np.asarray(rgb, dtype=float)


def geom_rgba(model: mujoco.MjModel, geom_id: int) -> np.ndarray:
    """The colour MuJoCo draws the geom in: its rgba unless default and a material is set.

    A material's RGB texture (e.g. a checker floor) is reduced to its mean colour.
    """
    rgba = np.array(model.geom_rgba[geom_id], dtype=float)
    mat = int(model.geom_matid[geom_id])
    if mat < 0 or not np.allclose(rgba, MUJOCO_DEFAULT_GEOM_RGBA):
        return rgba
    rgba = np.array(model.mat_rgba[mat], dtype=float)
    tex = int(model.mat_texid[mat, RGB_TEXTURE_ROLE])
    if tex >= 0:
        rgba[:3] *= texture_mean_rgb(model, tex)
    return rgba


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals of a triangle mesh, unit length (zero for isolated vertices)."""
    v = vertices[faces]
    face_n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    normals = np.zeros_like(vertices)
    for corner in range(3):
        np.add.at(normals, faces[:, corner], face_n)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return np.divide(normals, length, out=np.zeros_like(normals), where=length > 0)


def mesh_arrays(model: mujoco.MjModel, mesh_id: int) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n,3) in the mesh frame, triangles (m,3) int) of a compiled MuJoCo mesh."""
    v0, nv = int(model.mesh_vertadr[mesh_id]), int(model.mesh_vertnum[mesh_id])
    f0, nf = int(model.mesh_faceadr[mesh_id]), int(model.mesh_facenum[mesh_id])
    return np.array(model.mesh_vert[v0:v0 + nv], dtype=float), np.array(model.mesh_face[f0:f0 + nf])


def hfield_arrays(model: mujoco.MjModel, hfield_id: int) -> tuple[np.ndarray, np.ndarray]:
    """A height field as a triangle grid: size = (radius_x, radius_y, elevation_z, base_z)."""
    nrow, ncol = int(model.hfield_nrow[hfield_id]), int(model.hfield_ncol[hfield_id])
    rx, ry, ez, _ = model.hfield_size[hfield_id]
    adr = int(model.hfield_adr[hfield_id])
    height = np.array(model.hfield_data[adr:adr + nrow * ncol], dtype=float).reshape(nrow, ncol)
    x, y = np.meshgrid(np.linspace(-rx, rx, ncol), np.linspace(-ry, ry, nrow))
    vertices = np.column_stack([x.ravel(), y.ravel(), (height * ez).ravel()])
    idx = np.arange(nrow * ncol).reshape(nrow, ncol)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return vertices, faces


def plane_arrays(model: mujoco.MjModel, geom_id: int) -> tuple[np.ndarray, np.ndarray]:
    """A MuJoCo plane as a quad in its z = 0 plane (two triangles facing +z)."""
    half = np.array(model.geom_size[geom_id][:2], dtype=float)
    infinite = max(INFINITE_PLANE_MIN_HALF_M, INFINITE_PLANE_EXTENTS * float(model.stat.extent))
    half = np.where(half > 0.0, half, infinite)
    hx, hy = half
    vertices = np.array([[-hx, -hy, 0.0], [hx, -hy, 0.0], [hx, hy, 0.0], [-hx, hy, 0.0]])
    return vertices, np.array([[0, 1, 2], [0, 2, 3]])


def shape_archetype(model: mujoco.MjModel, geom_id: int, kind: str) -> rr.AsComponents | None:
    """The geom's shape in its own frame, without colour (None for an SDF without a mesh)."""
    size = np.array(model.geom_size[geom_id], dtype=float)
    solid = rr.components.FillMode.Solid
    if kind == "box":
        return rr.Boxes3D(half_sizes=[size], fill_mode=solid)
    if kind == "sphere":
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], fill_mode=solid)
    if kind == "ellipsoid":
        return rr.Ellipsoids3D(half_sizes=[size], fill_mode=solid)
    if kind == "capsule":
        # Rerun's capsule runs from z=0 to z=length; MuJoCo's is centred.
        return rr.Capsules3D(lengths=[2.0 * size[1]], radii=[size[0]],
                             translations=[[0.0, 0.0, -size[1]]], fill_mode=solid)
    if kind == "cylinder":
        return rr.Cylinders3D(lengths=[2.0 * size[1]], radii=[size[0]], fill_mode=solid)
    data_id = int(model.geom_dataid[geom_id])
    if kind == "plane":
        vertices, faces = plane_arrays(model, geom_id)
    elif kind == "hfield":
        vertices, faces = hfield_arrays(model, data_id)
    elif kind in ("mesh", "sdf") and data_id >= 0:
        vertices, faces = mesh_arrays(model, data_id)
    else:
        return None
    return rr.Mesh3D(vertex_positions=vertices, triangle_indices=faces,
                     vertex_normals=vertex_normals(vertices, faces))


def colour_archetype(kind: str, rgba: np.ndarray) -> rr.AsComponents:
    """Only the colour component of the archetype that draws `kind`."""
    cls, field = KIND_ARCHETYPE[kind]
    value = rgba_u8(rgba)
    return cls.from_fields(**{field: value if field == "albedo_factor" else [value]})


def colour_columns(kind: str, rgba_rows: np.ndarray) -> rr.ComponentColumnList:
    """Colour columns (one row per entry of `rgba_rows`, shape (n,4) in 0..1) for `kind`."""
    cls, field = KIND_ARCHETYPE[kind]
    return cls.columns(**{field: rgba_u8(rgba_rows)})


def geom_shapes(model: mujoco.MjModel) -> list[GeomShape]:
    """Every drawable geom of the model, in geom id order."""
    shapes: list[GeomShape] = []
    for g in range(model.ngeom):
        kind = GEOM_KIND.get(int(model.geom_type[g]))
        if kind is None:
            continue
        shape = shape_archetype(model, g, kind)
        if shape is None:
            continue
        shapes.append(GeomShape(
            geom_id=g, body_id=int(model.geom_bodyid[g]), kind=kind,
            entity=paths.geom_entity(model, g), shape=shape,
            pos=np.array(model.geom_pos[g], dtype=float),
            quat_xyzw=wxyz_to_xyzw(np.array(model.geom_quat[g], dtype=float)),
            rgba=geom_rgba(model, g), group=int(model.geom_group[g])))
    return shapes


def moving_bodies(model: mujoco.MjModel) -> np.ndarray:
    """Boolean per body: True when it can move (has a joint, is mocap, or hangs below one)."""
    moving = np.zeros(model.nbody, dtype=bool)
    for b in range(1, model.nbody):
        parent = int(model.body_parentid[b])
        moving[b] = bool(model.body_jntnum[b] > 0 or model.body_mocapid[b] >= 0 or moving[parent])
    return moving
