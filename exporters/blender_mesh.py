"""Blender mesh -> canonical Mesh (foreach_get, numpy; no Python loop per element).

A mesh the importer made and nobody edited comes back exactly (float64
positions, per-vertex normals and uvs from the hidden bit-exact attributes,
the source dtypes).  Any other mesh is derived: per-corner UVs (the active
render UV map) and normals (only for smooth or custom-normal meshes; flat
meshes let renderers use the geometric normal) are split into per-vertex
attributes at seams by ``core.formulas.mesh.split_corners``.  Colours come from the render
colour attribute (point or corner domain, byte or float: Blender gives scene-linear values) into
``Mesh.colors``; on an unedited imported mesh the exact copy is used unless vertex painting
changed the live attribute.
"""
from __future__ import annotations

import numpy as np

from ..core import scene as cs
from ..core.formulas.mesh import split_corners
from ..core.serialize import loads
from ..importers import blender_state as st
from ..importers.blender_meshes import load_exact


def _exact(me, meta, arrays):
    pos = load_exact(me, "positions", meta["positions"], 3)
    if pos is None:
        pos = arrays["co"].astype(meta["positions"])
    idx = arrays["vertex_index"].astype(meta["indices"])
    fs = None if meta["face_sizes"] is None else arrays["loop_total"].astype(meta["face_sizes"])
    normals = uvs = None
    if meta["normals"] is not None:
        normals = load_exact(me, "normals", *meta["normals"])
    if meta["uvs"] is not None:
        uvs = load_exact(me, "uvs", *meta["uvs"])
    colors = None
    if meta.get("colors") is not None:
        colors = load_exact(me, "colors", *meta["colors"])
        live = _point_colors(me)
        # vertex painting does not change the geometry fingerprint: the live attribute wins when edited
        if live is None or colors is None or not np.array_equal(live, colors.astype(np.float32)):
            colors = live
    return cs.Mesh(meta["name"], pos, idx, fs, normals, uvs, meta["source"], meta["filename"], colors)


def _color_layer(me):
    ca = me.color_attributes
    if not len(ca):
        return None
    i = ca.render_color_index
    return ca[i] if 0 <= i < len(ca) else ca[0]


def _point_colors(me):
    """The render colour attribute per vertex (linear RGB; Blender gives ``color`` scene-linear for
    byte and float colours alike), or None if it is absent or per corner."""
    layer = _color_layer(me)
    if layer is None or layer.domain != "POINT":
        return None
    c = np.empty(len(layer.data) * 4, np.float32)
    layer.data.foreach_get("color", c)
    return c.reshape(-1, 4)[:, :3]


def _corner_colors(me):
    """The render colour attribute per corner (point colours spread to their corners), or None."""
    layer = _color_layer(me)
    if layer is None or layer.domain not in ("POINT", "CORNER"):
        return None
    c = np.empty(len(layer.data) * 4, np.float32)
    layer.data.foreach_get("color", c)
    c = c.reshape(-1, 4)[:, :3]
    if layer.domain == "POINT":
        vi = np.empty(len(me.loops), np.int32)
        me.loops.foreach_get("vertex_index", vi)
        c = c[vi]
    return c


def _corner_data(me):
    nl = len(me.loops)
    uv = None
    layer = next((u for u in me.uv_layers if u.active_render), None) or (me.uv_layers[0] if len(me.uv_layers) else None)
    if layer is not None:
        uv = np.empty(nl * 2, np.float32)
        layer.data.foreach_get("uv", uv)
        uv = uv.reshape(nl, 2)
    normals = None
    smooth = np.empty(len(me.polygons), bool)
    me.polygons.foreach_get("use_smooth", smooth)
    if me.has_custom_normals or smooth.any():
        normals = np.empty(nl * 3, np.float32)
        me.corner_normals.foreach_get("vector", normals)
        normals = normals.reshape(nl, 3)
    return uv, normals


def derive(me, name, arrays=None, poly_mask=None) -> cs.Mesh:
    a = arrays or st.mesh_arrays(me)
    co, vi, tot = a["co"], a["vertex_index"], a["loop_total"]
    uv, normals = _corner_data(me)
    col = _corner_colors(me)
    if poly_mask is not None:
        corner_mask = np.repeat(poly_mask, tot)
        vi, tot = vi[corner_mask], tot[poly_mask]
        uv = None if uv is None else uv[corner_mask]
        normals = None if normals is None else normals[corner_mask]
        col = None if col is None else col[corner_mask]
    attrs = [x for x in (uv, normals, col) if x is not None]
    corner_new, new_to_old, vals = split_corners(vi, attrs)
    vals = list(vals)
    uvs = vals.pop(0) if uv is not None else None
    nrm = vals.pop(0) if normals is not None else None
    colors = vals.pop(0) if col is not None else None
    fs = None if len(tot) and np.all(tot == 3) else tot.astype(np.int32)
    if not len(tot):
        fs = None
    return cs.Mesh(name, co[new_to_old], corner_new.astype(np.int32), fs, nrm, uvs, colors=colors)


def mesh(me, ob, report) -> tuple:
    """(canonical Mesh, import order) of Blender mesh ``me``."""
    p = me.pbr_bridge
    arrays = st.mesh_arrays(me)
    meta = loads(p.canonical_json) if p.canonical_json else None
    same = bool(p.fingerprint) and p.fingerprint == st.fingerprint(st.mesh_hash(me, arrays), p)
    if isinstance(meta, dict) and same and isinstance(meta.get("control_mesh"), cs.Mesh):
        return meta["control_mesh"], p.order        # shown subdivided: the exact control mesh
    if isinstance(meta, dict) and same:
        m = _exact(me, meta, arrays)
        if all(x is not None for x in (m.positions,)) and (meta["normals"] is None or m.normals is not None) \
                and (meta["uvs"] is None or m.uvs is not None) and \
                (m.colors is not None or (meta.get("colors") is None and _color_layer(me) is None)):
            return m, p.order
    m = derive(me, (meta or {}).get("name", me.name) if isinstance(meta, dict) else me.name, arrays)
    if isinstance(meta, dict):
        m.source, m.filename = None, ""    # edited (a subdivided display: the refined mesh as drawn): the source file no longer describes it
    return m, (p.order if meta else -1)


def split_by_material(me, ob, report) -> list:
    """[(material slot index, Mesh)] for a mesh whose faces use several slots."""
    arrays = st.mesh_arrays(me)
    mi = np.empty(len(me.polygons), np.int32)
    me.polygons.foreach_get("material_index", mi)
    used = np.unique(mi)
    if len(used) <= 1:
        return [(int(used[0]) if len(used) else 0, mesh(me, ob, report)[0])]
    return [(int(k), derive(me, f"{me.name}.{int(k):03d}", arrays, mi == k)) for k in used]
