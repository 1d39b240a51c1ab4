"""Canonical Mesh -> Blender mesh (numpy + foreach_set; no Python loop per element).

Exact round trip: what Blender cannot hold (float64 positions, per-vertex normals and
uvs, the source dtypes) is kept bit for bit as hidden INT32_2D point attributes
(``.pbrb_*``) and a small JSON meta (``mesh_meta``) on the mesh's typed properties.
``Mesh.colors`` become the FLOAT_COLOR point attribute ``COLOR_ATTRIBUTE`` (the active and
render colour), which the Color Attribute node of a ``vertex_color`` texture reads.
"""
from __future__ import annotations

import numpy as np

from ..core import scene as cs
from ..core.serialize import dumps
from . import blender_state as st

EXACT_PREFIX = ".pbrb_"
#: the colour attribute holding ``Mesh.colors`` (linear, FLOAT_COLOR, per point), read by the
#: Color Attribute node of a ``vertex_color`` texture
COLOR_ATTRIBUTE = "Col"

# --- exact per-vertex arrays as integer attributes ----------------------------

def store_exact(me, key: str, arr: np.ndarray) -> None:
    """Keep ``arr`` (n, k) of any 4- or 8-byte dtype bit for bit as INT32_2D point attributes."""
    a = np.ascontiguousarray(arr).reshape(len(arr), -1)
    bits = a.view(np.int32).reshape(len(a), -1)
    if bits.shape[1] % 2:
        bits = np.concatenate([bits, np.zeros((len(bits), 1), np.int32)], axis=1)
    for j in range(bits.shape[1] // 2):
        at = me.attributes.new(f"{EXACT_PREFIX}{key}_{j}", "INT32_2D", "POINT")
        at.data.foreach_set("value", np.ascontiguousarray(bits[:, 2 * j:2 * j + 2]).ravel())


def load_exact(me, key: str, dtype, k: int):
    """Inverse of :func:`store_exact`, or None if the attributes are gone or resized."""
    dt = np.dtype(dtype)
    words = k * dt.itemsize // 4
    n = len(me.vertices)
    cols = []
    for j in range((words + 1) // 2):
        at = me.attributes.get(f"{EXACT_PREFIX}{key}_{j}")
        if at is None or at.domain != "POINT" or at.data_type != "INT32_2D":
            return None
        buf = np.empty(n * 2, np.int32)
        at.data.foreach_get("value", buf)
        cols.append(buf.reshape(n, 2))
    bits = np.ascontiguousarray(np.concatenate(cols, axis=1)[:, :words])
    return bits.view(dt).reshape(n, k)


def mesh_meta(m: cs.Mesh) -> dict:
    """What the walker needs besides Blender's arrays to give ``m`` back exactly."""
    return {
        "name": m.name, "filename": m.filename, "source": m.source,
        "positions": str(m.positions.dtype), "indices": str(np.asarray(m.indices).dtype),
        "face_sizes": None if m.face_sizes is None else str(np.asarray(m.face_sizes).dtype),
        "normals": None if m.normals is None else [str(m.normals.dtype), int(m.normals.shape[1])],
        "uvs": None if m.uvs is None else [str(m.uvs.dtype), int(m.uvs.shape[1])],
        "colors": None if m.colors is None else [str(np.asarray(m.colors).dtype), 3],
    }


def build_mesh(m: cs.Mesh, report, order=-1):
    """A Blender mesh from a canonical Mesh (numpy + foreach_set).

    A mesh tagged ``display_subdivision`` (``core.shape_modifiers.mark_display_subdivision``)
    is shown Loop-subdivided (Blender has no Loop scheme; its Subdivision Surface modifier is
    Catmull-Clark) and keeps the exact control mesh in its meta for the walker."""
    sub = getattr(m, "display_subdivision", None)
    if sub is not None:
        from ..core.formulas.subdivision import subdivide_mesh
        levels, scheme = sub
        shown = subdivide_mesh(m, levels, scheme, m.name)
        report.warn("subdivided-mesh", f"mesh {m.name!r}: Blender shows its {scheme} Loop subdivision "
                    f"({levels} level(s), {m.face_count} -> {shown.face_count} faces); the control mesh and "
                    "levels are kept for export (editing the shown mesh exports it as drawn)")
        me = _build(shown, order)
        p = me.pbr_bridge
        meta = mesh_meta(shown)
        meta["control_mesh"] = m
        p.canonical_json = dumps(meta)
        p.source_record = dumps(m.source) if m.source is not None else ""
        p.filename = m.filename
        p.fingerprint = st.fingerprint(st.mesh_hash(me), p)
        return me
    return _build(m, order)


def _build(m: cs.Mesh, order):
    import bpy
    me = bpy.data.meshes.new(m.name or "mesh")
    pos = np.asarray(m.positions)
    idx = np.asarray(m.indices).astype(np.int32)
    sizes = (np.full(len(idx) // 3, 3, np.int32) if m.face_sizes is None
             else np.asarray(m.face_sizes).astype(np.int32))
    me.vertices.add(len(pos))
    pos32 = pos.astype(np.float32)
    me.vertices.foreach_set("co", pos32.ravel())
    me.loops.add(len(idx))
    me.loops.foreach_set("vertex_index", idx)
    me.polygons.add(len(sizes))
    starts = np.zeros(len(sizes), np.int32)
    if len(sizes):
        starts[1:] = np.cumsum(sizes)[:-1]
    me.polygons.foreach_set("loop_start", starts)
    me.polygons.foreach_set("loop_total", sizes)
    if pos.dtype != np.float32 and not np.array_equal(pos32.astype(pos.dtype), pos, equal_nan=True):
        store_exact(me, "positions", pos)
    if m.uvs is not None:
        uv = me.uv_layers.new(name="UVMap")
        uv.data.foreach_set("uv", np.asarray(m.uvs, np.float32)[idx].ravel())
        store_exact(me, "uvs", np.asarray(m.uvs))
    if m.colors is not None:
        # FLOAT_COLOR holds scene-linear floats unclamped, as Mesh.colors are; alpha 1
        col = np.asarray(m.colors, np.float64)
        ca = me.color_attributes.new(COLOR_ATTRIBUTE, "FLOAT_COLOR", "POINT")
        ca.data.foreach_set("color", np.column_stack([col, np.ones(len(col))]).astype(np.float32).ravel())
        me.color_attributes.active_color = ca
        me.color_attributes.render_color_index = me.color_attributes.active_color_index
        store_exact(me, "colors", col)
    me.update(calc_edges=True)
    me.materials.append(None)     # one slot, filled per object
    if m.normals is not None:
        store_exact(me, "normals", np.asarray(m.normals))
        me.polygons.foreach_set("use_smooth", np.ones(len(sizes), bool))
        nrm = np.asarray(m.normals, np.float64)
        ln = np.linalg.norm(nrm, axis=1, keepdims=True)
        me.normals_split_custom_set_from_vertices(np.where(ln > 0, nrm / np.where(ln > 0, ln, 1), 0.0))
    elif len(sizes):
        # no normals: the renderers shade with the face normal; polygons made without a
        # sharp_face attribute are smooth in Blender >= 4.1 (cornell-box in Cycles: 27.3 dB
        # smooth, 35.0 flat against rs_pbrt, bench)
        me.polygons.foreach_set("use_smooth", np.zeros(len(sizes), bool))
    p = me.pbr_bridge
    p.canonical_json = dumps(mesh_meta(m))
    p.source_record = dumps(m.source) if m.source is not None else ""
    p.filename = m.filename
    p.order = order
    p.fingerprint = st.fingerprint(st.mesh_hash(me), p)
    return me
