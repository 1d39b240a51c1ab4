"""Mesh attribute layouts: Blender's per-corner attributes -> per-vertex attributes.

Fact: Blender stores UVs and custom normals per face corner ("loop"), the
renderers' meshes (PLY, pbrt ``trianglemesh``, Mitsuba, LuxCore) per vertex.
A vertex whose corners carry different values (a UV seam, a hard edge) must
become several vertices; a vertex whose corners agree stays one.

Method (:func:`split_corners`): each corner gets the key (vertex index, the
exact bytes of its attribute values); equal keys share one new vertex.  Keys
are compared bit for bit after ``+ 0.0`` (so -0.0 equals 0.0); NaN payloads
compare as bytes.  New vertices are ordered by (source vertex, first corner),
so a mesh without seams keeps its vertex order exactly.  Fully vectorised
(``np.unique`` on a void view): O(L log L) for L corners, no Python loop.
Error bound: none (values are copied, never interpolated).
"""
from __future__ import annotations

import numpy as np


def split_corners(corner_vertex, corner_attrs) -> tuple:
    """Split vertices at attribute seams.

    ``corner_vertex``: (L,) vertex index of each corner.  ``corner_attrs``: a list
    of (L, k) arrays (per-corner values).  Returns ``(corner_new_vertex (L,),
    new_to_old (V',), [per-vertex arrays (V', k)])``; positions of the new
    vertices are ``positions[new_to_old]``.  Vertices no corner uses are dropped.
    """
    cv = np.asarray(corner_vertex, dtype=np.int64).ravel()
    n = len(cv)
    if n == 0:
        return cv.astype(np.int64), cv.astype(np.int64), [np.asarray(a)[:0] for a in corner_attrs]
    cols = [cv.reshape(n, 1).view(np.uint8).reshape(n, 8)]
    clean = []
    for a in corner_attrs:
        a = np.ascontiguousarray(np.asarray(a).reshape(n, -1))
        if a.dtype.kind == "f":
            a = a + a.dtype.type(0.0)
        clean.append(a)
        cols.append(a.view(np.uint8).reshape(n, -1))
    key = np.ascontiguousarray(np.concatenate(cols, axis=1))
    void = key.view(np.dtype((np.void, key.shape[1]))).ravel()
    _, first, inverse = np.unique(void, return_index=True, return_inverse=True)
    order = np.lexsort((first, cv[first]))          # by source vertex, then first use
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    corner_new = rank[inverse.ravel()]
    reps = first[order]                             # one corner per new vertex
    return corner_new, cv[reps], [a[reps] for a in clean]


# --- triangulation and clean-up ----------------------------------------------------

def triangulate(indices, face_sizes=None) -> tuple:
    """Fan triangulation of polygons, vectorised.

    ``indices`` flat corner list, ``face_sizes`` vertex count per face (None: already
    triangles).  Face ``f`` with corners c0..c(k-1) gives (c0, ci, ci+1), i = 1..k-2,
    in order, so CCW winding is kept.  Faces with fewer than 3 corners give nothing.
    Returns ``(triangles (T, 3) int64, face_of_triangle (T,))``.  Exact for convex
    polygons (Blender's and PLY's quads/ngons as stored); a concave ngon fan can
    overlap -- the caller may triangulate such meshes in Blender first.
    """
    idx = np.asarray(indices, dtype=np.int64).ravel()
    if face_sizes is None:
        t = idx[: len(idx) // 3 * 3].reshape(-1, 3)
        return t, np.arange(len(t), dtype=np.int64)
    fs = np.asarray(face_sizes, dtype=np.int64).ravel()
    if fs.sum() != len(idx):
        raise ValueError(f"face sizes add up to {int(fs.sum())} corners, indices has {len(idx)}")
    start = np.concatenate([[0], np.cumsum(fs)[:-1]])
    k = np.maximum(fs - 2, 0)
    face = np.repeat(np.arange(len(fs), dtype=np.int64), k)
    j = np.arange(int(k.sum()), dtype=np.int64) - np.repeat(np.cumsum(k) - k, k)
    s = start[face]
    t = np.stack([idx[s], idx[s + j + 1], idx[s + j + 2]], axis=1)
    return t, face


def vertex_normals(positions, triangles) -> np.ndarray:
    """Area-weighted vertex normals (sum of unnormalised face normals), unit length;
    vertices with no non-degenerate face get (0, 0, 1).  Never NaN."""
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    fn = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
    n = np.zeros_like(p)
    for c in range(3):
        np.add.at(n, t[:, c], fn)
    ln = np.linalg.norm(n, axis=1, keepdims=True)
    ok = ln[:, 0] > 0
    out = np.tile([0.0, 0.0, 1.0], (len(p), 1))
    out[ok] = n[ok] / ln[ok]
    return out


def angle_weighted_vertex_normals(positions, triangles) -> np.ndarray:
    """Vertex normals as Mitsuba computes them for a mesh file without normals (unless
    ``face_normals``): the sum of the unit face normals of the faces around a vertex, each
    weighted by the face's angle at that vertex (Thuermer and Wuethrich, "Computing vertex
    normals from polygonal facets", JGT 1998), unit length; a vertex no face uses gets (1, 0, 0).
    Measured against mitsuba 3.9.1 (``mi.traverse(shape)['vertex_normals']`` of the docs scenes'
    bunny.ply, 35947 vertices, 1113 unused): median difference 1.5e-8, the unused ones (1, 0, 0);
    where a vertex's faces cancel (pairs of one triangle in both windings: 6 vertices of
    bunny_lowres.ply) the direction left is rounding residue, here and in Mitsuba alike.
    Domain: finite positions; degenerate faces add nothing.  Error: float64 rounding (Mitsuba
    computes in float32, ~1e-7)."""
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    c = p[t]                                                  # (T, 3 corners, 3)
    e1 = np.roll(c, -1, axis=1) - c                           # corner -> next corner
    e2 = np.roll(c, -2, axis=1) - c                           # corner -> previous corner
    fn = np.cross(e1[:, 0], e2[:, 0])
    ln = np.sqrt(np.einsum("ij,ij->i", fn, fn))[:, None]
    unit = fn / np.where(ln > 0, ln, np.inf)                  # degenerate faces add nothing
    l12 = np.sqrt(np.einsum("tcj,tcj->tc", e1, e1) * np.einsum("tcj,tcj->tc", e2, e2))
    w = np.arccos(np.clip(np.einsum("tcj,tcj->tc", e1, e2) / np.maximum(l12, 1e-300), -1.0, 1.0))
    contrib = (w[:, :, None] * unit[:, None, :]).reshape(-1, 3)   # per corner
    idx = t.ravel()
    n = np.stack([np.bincount(idx, weights=contrib[:, k], minlength=len(p)) for k in range(3)], axis=1)
    ln = np.sqrt(np.einsum("ij,ij->i", n, n))[:, None]
    used = np.bincount(idx, minlength=len(p)) > 0
    return np.where((used[:, None] & (ln > 0)), n / np.where(ln > 0, ln, 1.0), [1.0, 0.0, 0.0])


#: Names of the clean-up counts (each non-zero count is one ``degenerate-geometry`` warning).
CLEANUP_COUNTS = {
    "out_of_range_indices": "triangles referencing a vertex index outside the vertex list (dropped)",
    "nonfinite_positions": "vertices with NaN or infinite coordinates (their triangles dropped)",
    "degenerate_triangles": "triangles with a repeated vertex or zero area (dropped)",
    "bad_normals": "zero-length or non-finite normals (replaced by face-averaged normals)",
    "bad_uvs": "non-finite texture coordinates (set to 0)",
    "unused_vertices": "vertices no remaining triangle uses (removed)",
}


def cleanup(positions, triangles, normals=None, uvs=None, area_eps: float = 0.0,
            compact: bool = True) -> tuple:
    """Remove what renderers choke on; returns ``(positions, triangles, normals, uvs, counts)``.

    Order: out-of-range indices, then non-finite positions, then degenerate
    triangles (repeated index, or area <= ``area_eps`` times the squared longest
    edge -- 0 keeps every triangle of positive area), then normals (zero length
    or non-finite -> area-weighted vertex normal), UVs (non-finite -> 0), and with
    ``compact`` unused vertices are dropped and indices renumbered.  ``counts``
    maps each CLEANUP_COUNTS key to how many were found.  The output holds no NaN
    or infinity.  Vectorised (one pass of numpy per rule).
    """
    p = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    t = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    nv = len(p)
    counts = dict.fromkeys(CLEANUP_COUNTS, 0)
    bad_index = np.any((t < 0) | (t >= nv), axis=1)
    counts["out_of_range_indices"] = int(bad_index.sum())
    t = t[~bad_index]
    finite_v = np.all(np.isfinite(p), axis=1)
    counts["nonfinite_positions"] = int((~finite_v).sum())
    t = t[np.all(finite_v[t], axis=1)]
    p = np.where(finite_v[:, None], p, 0.0)
    rep = (t[:, 0] == t[:, 1]) | (t[:, 1] == t[:, 2]) | (t[:, 0] == t[:, 2])
    e1, e2 = p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]
    a2 = np.linalg.norm(np.cross(e1, e2), axis=1)
    e3 = p[t[:, 2]] - p[t[:, 1]]
    longest = np.max(np.stack([np.einsum("ij,ij->i", e, e) for e in (e1, e2, e3)]), axis=0)
    flat = ~(a2 > area_eps * longest) if len(t) else np.zeros(0, bool)
    degenerate = rep | flat
    counts["degenerate_triangles"] = int(degenerate.sum())
    t = t[~degenerate]
    n = None
    if normals is not None:
        n = np.asarray(normals, dtype=np.float64).reshape(-1, 3).copy()
        ln = np.linalg.norm(n, axis=1)
        bad = ~np.isfinite(ln) | (ln == 0)
        counts["bad_normals"] = int(bad.sum())
        if bad.any():
            n[bad] = vertex_normals(p, t)[bad]
            ln = np.linalg.norm(n, axis=1)
        n = n / ln[:, None]
    uv = None
    if uvs is not None:
        uv = np.asarray(uvs, dtype=np.float64).reshape(len(p), -1).copy()
        bad = ~np.all(np.isfinite(uv), axis=1)
        counts["bad_uvs"] = int(bad.sum())
        uv[bad] = 0.0
    if compact:
        used = np.zeros(len(p), bool)
        used[t.ravel()] = True
        counts["unused_vertices"] = int((~used).sum() - 0)
        remap = np.cumsum(used) - 1
        t = remap[t]
        p = p[used]
        n = n[used] if n is not None else None
        uv = uv[used] if uv is not None else None
    return p, t, n, uv, counts


def warn_cleanup(report, counts: dict, what: str, location=None) -> None:
    """One ``degenerate-geometry`` warning per non-zero count (``unused_vertices`` alone is
    not worth a warning: it changes nothing visible)."""
    for key, meaning in CLEANUP_COUNTS.items():
        k = counts.get(key, 0)
        if k and key != "unused_vertices":
            report.warn("degenerate-geometry", f"{what}: {k} {meaning}", location)


def clean_mesh(mesh, area_eps: float = 0.0) -> tuple:
    """:func:`cleanup` on a ``core.scene.Mesh`` (polygons fan-triangulated first).
    Returns ``(new Mesh, counts)``; the source record and filename are kept."""
    from ..scene import Mesh
    tris, _ = triangulate(mesh.indices, mesh.face_sizes)
    colors = getattr(mesh, "colors", None)
    per_vertex = mesh.uvs
    if colors is not None:
        # vertex colours follow the vertices exactly as uvs do (same row selection)
        c = np.asarray(colors, dtype=np.float64).reshape(-1, 3)
        per_vertex = c if mesh.uvs is None else np.column_stack([np.asarray(mesh.uvs, np.float64), c])
    p, t, n, uv, counts = cleanup(mesh.positions, tris, mesh.normals, per_vertex, area_eps)
    if colors is not None:
        uv, colors = (None, uv) if mesh.uvs is None else (uv[:, :-3], uv[:, -3:])
    out = Mesh(name=mesh.name, positions=p, indices=t.ravel(), normals=n, uvs=uv,
               source=mesh.source, filename=mesh.filename, colors=colors)
    return out, counts
