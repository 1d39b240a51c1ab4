"""Loop subdivision of triangle meshes (whole-array numpy), as pbrt and as LuxCore compute it.

Formula (Loop 1987, "Smooth subdivision surfaces based on triangles"; the rules below are
pbrt-v3's, book section 3.8 and src/shapes/loopsubdiv.cpp, which rs_pbrt ports):
each level splits every triangle (a, b, c) into (a, m_ab, m_ca), (m_ab, b, m_bc),
(m_ca, m_bc, c), (m_ab, m_bc, m_ca) -- pbrt's child order -- so faces grow 4x per level.

* odd (edge) vertex of an interior edge ab with opposite vertices c, d:
  3/8 (a + b) + 1/8 (c + d); of a boundary edge: (a + b) / 2;
* even (old) interior vertex of valence n with one-ring p_i: (1 - n beta) v + beta sum p_i,
  beta = 3/16 for n = 3 else 3 / (8 n) (Warren's weights, pbrt's ``beta``; 1/16 for the
  regular n = 6); boundary vertex: 3/4 v + 1/8 (the two boundary neighbours);
* after the last level pbrt moves every vertex to its limit position: interior
  (1 - n gamma) v + gamma sum p_i with gamma = 1 / (n + 3 / (8 beta)); boundary
  3/5 v + 1/5 (boundary neighbours);
* pbrt's normals are Cross(S, T) of the limit tangents over the ordered one-ring: interior
  S = sum cos(2 pi j / n) p_j, T = sum sin(2 pi j / n) p_j; boundary S = p_last - p_0 and
  T by valence (2: p0 + p1 - 2v; 3: p1 - v; 4: -p0 + 2 p1 + 2 p2 - p3 - 2 v; else
  theta = pi / (n - 1), T = -(sin theta (p0 + p_last) + sum_k (2 cos theta - 2) sin(k theta) p_k)).
  pbrt walks interior rings clockwise (seen from the side its CCW winding faces), so its
  Cross(S, T) points against the winding's normal; only the cross product's direction
  depends on the ring order, never its start. Canonical normals follow the winding
  (core.scene.Mesh), so they are returned as -Cross(S, T), normalised.

LuxRender 1.x ``loopsubdiv`` (shapes/loopsubdiv.cpp) applies the same rules and limit push,
refines uvs with the same weights, and takes Cross(T, S) as normals (along the winding, as here).

LuxCore's ``subdiv`` shape (slg/shapes/subdiv.cpp, "simple" mode) refines with OpenSubdiv's
SCHEME_LOOP (sdc/loopScheme.h): Loop's original weights beta = (5/8 - (3/8 + 1/4 cos(2 pi / n))^2) / n
for n != 6, boundary edges sharp (VTX_BOUNDARY_EDGE_AND_CORNER), every boundary vertex of the
control mesh an infinitely sharp corner (weight 10 = Sdc::Crease::SHARPNESS_INFINITE), and the
refined points taken as they are (no push to the limit, no normals unless the source has
some). :func:`loop_subdivide` takes ``scheme="luxcore"`` for that variant.

Domain: triangles (polygons must be triangulated first). Non-manifold edges (3 or more faces)
are treated as creases (midpoint rule) and their vertices, like any vertex whose boundary
edges are not exactly two (a corner, a bow-tie), are held fixed: pbrt leaves these undefined
(its edge table pairs faces arbitrarily), OpenSubdiv makes them corners/creases. Unreferenced
vertices are kept unchanged. Per-vertex UVs and colours are refined with the same linear
stencils (as OpenSubdiv does; pbrt-v3 drops them).

Error: the refinement is exact arithmetic on float64 (pbrt computes in float32: differences
~1e-7 relative). After k levels the refined points lie within O(4^-k) of the limit surface;
the limit step puts them on it exactly (for the points themselves; faces stay flat).
"""
from __future__ import annotations

import numpy as np

SCHEMES = ("pbrt", "luxcore")


def _scatter(index, values, n):
    """Sum rows of ``values`` (m, k) into ``n`` rows by ``index`` (np.bincount per column:
    several times faster than np.add.at)."""
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        return np.bincount(index, weights=values, minlength=n)
    return np.stack([np.bincount(index, weights=values[:, j], minlength=n) for j in range(values.shape[1])],
                    axis=1) if values.shape[1] else np.zeros((n, 0))


def _beta(n, scheme):
    n = np.maximum(n, 1).astype(np.float64)
    if scheme == "luxcore":
        b = 0.375 + 0.25 * np.cos(2.0 * np.pi / n)
        return np.where(n == 6, 1.0 / 16.0, (0.625 - b * b) / n)
    return np.where(n == 3, 3.0 / 16.0, 3.0 / (8.0 * n))


class _Topology:
    """Edges, boundary flags and valences of one level (all whole-array)."""

    def __init__(self, tris, n):
        self.tris, self.n = tris, n
        a, b = tris.ravel(), tris[:, [1, 2, 0]].ravel()          # half-edge k of face f: v_k -> v_k+1
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        keys, self.edge_of_he, counts = np.unique(lo * n + hi, return_inverse=True, return_counts=True)
        self.edge_of_he = self.edge_of_he.ravel()
        self.edges = np.stack([keys // n, keys % n], axis=1)
        self.counts = counts
        self.crease = counts != 2                                # boundary or non-manifold edge
        ce = self.edges[self.crease]
        self.crease_count = np.bincount(ce.ravel(), minlength=n)
        self.valence = np.bincount(self.edges.ravel(), minlength=n)
        self.face_count = np.bincount(tris.ravel(), minlength=n)
        on_nonmanifold = np.zeros(n, bool)
        on_nonmanifold[self.edges[counts > 2].ravel()] = True
        # a boundary vertex with two boundary edges and a fan of faces (edges = faces + 1);
        # an interior one with edges = faces; anything else is held fixed
        self.boundary = (self.crease_count == 2) & ~on_nonmanifold & (self.valence == self.face_count + 1)
        self.interior = (self.crease_count == 0) & (self.valence == self.face_count) & (self.face_count > 0)
        self.fixed = ~(self.boundary | self.interior) & (self.face_count > 0)

    def ring_sum(self, p):
        e = self.edges
        return _scatter(e.T.ravel(), p[e[:, ::-1].T.ravel()], self.n)

    def boundary_sum(self, p):
        e = self.edges[self.crease]
        return _scatter(e.T.ravel(), p[e[:, ::-1].T.ravel()], self.n)


def _refine(p, topo, scheme, held):
    """One level: (new points, new triangles, new held mask)."""
    tris, n = topo.tris, topo.n
    e = topo.edges
    opp = tris[:, [2, 0, 1]].ravel()                             # vertex opposite half-edge k
    opp_sum = _scatter(topo.edge_of_he, p[opp], len(e))
    mid = p[e[:, 0]] + p[e[:, 1]]
    odd = np.where((topo.counts == 2)[:, None], 0.375 * mid + 0.125 * opp_sum, 0.5 * mid)
    beta = _beta(topo.valence, scheme)[:, None]
    even = (1.0 - topo.valence[:, None] * beta) * p + beta * topo.ring_sum(p)
    even = np.where(topo.boundary[:, None], 0.75 * p + 0.125 * topo.boundary_sum(p), even)
    keep = topo.fixed | (topo.face_count == 0) | held
    even = np.where(keep[:, None], p, even)
    m = n + topo.edge_of_he.reshape(-1, 3)                       # m01, m12, m20 per face
    a, b, c = tris[:, 0], tris[:, 1], tris[:, 2]
    m01, m12, m20 = m[:, 0], m[:, 1], m[:, 2]
    new = np.stack([np.stack([a, m01, m20], 1), np.stack([m01, b, m12], 1),
                    np.stack([m20, m12, c], 1), np.stack([m01, m12, m20], 1)], axis=1).reshape(-1, 3)
    new_held = np.concatenate([held, np.zeros(len(e), bool)])
    return np.concatenate([even, odd]), new, new_held


def _rank_in_chains(pred):
    """Wyllie's list ranking: steps from each node back to its chain head (pred -1); -1 for
    nodes on a cycle without a head (a ring that is not one cycle: the caller's fallback)."""
    d = (pred >= 0).astype(np.int64)
    nxt = pred.copy()
    for _ in range(max(int(len(pred)).bit_length(), 1) + 1):
        live = nxt >= 0
        if not live.any():
            break
        at = np.where(live, nxt, 0)
        d = d + np.where(live, d[at], 0)
        nxt = np.where(live, nxt[at], -1)
    return np.where(nxt >= 0, -1, d)


def _ordered_rings(topo):
    """Per corner: its vertex, its one-ring position j in pbrt's order and the ring vertex
    there, plus a per-vertex validity flag (interior cycle / boundary fan walked fully)."""
    tris, n = topo.tris, topo.n
    v = tris.ravel()
    nxt = tris[:, [1, 2, 0]].ravel()
    prv = tris[:, [2, 0, 1]].ravel()
    nc = len(v)
    # pbrt's nextFace(v) of a corner: the face holding the directed half-edge next -> v,
    # where v's prev is our next: succ links corners (v, prev) <- (v, next)
    key_prev = v * n + prv
    order = np.argsort(key_prev, kind="stable")
    sk = key_prev[order]
    want = v * n + nxt
    pos = np.clip(np.searchsorted(sk, want), 0, max(nc - 1, 0))
    found = sk[pos] == want
    succ = np.where(found, order[pos], -1)
    pred = np.full(nc, -1, np.int64)
    pred[succ[found]] = np.nonzero(found)[0]
    # break each interior cycle at the vertex's first corner
    by_v = np.argsort(v, kind="stable")
    first = np.full(n, -1, np.int64)
    vs = v[by_v]
    starts = np.r_[True, vs[1:] != vs[:-1]] if nc else np.zeros(0, bool)
    first[vs[starts]] = by_v[starts]
    is_first = np.zeros(nc, bool)
    is_first[first[topo.interior & (first >= 0)]] = True
    pred = np.where(is_first, -1, pred)
    q = _rank_in_chains(pred)
    val = topo.valence[v]
    interior = topo.interior[v]
    # boundary fan: corner with chain position q holds prev at ring index n-1-q; the last
    # corner (no succ) also holds ring[0] = its next
    j = np.where(interior, q, val - 1 - q)
    elem = np.where(interior, nxt, prv)
    ok = np.zeros(n, bool)
    ok[topo.interior] = True
    ok[topo.boundary] = True
    bad_v = v[(q < 0) | (q >= np.where(interior, val, val - 1))]
    ok[bad_v] = False
    heads = np.bincount(v[pred < 0], minlength=n)
    ok &= heads == 1
    last = (~interior) & (succ < 0)
    tails = np.bincount(v[last], minlength=n)
    ok[topo.boundary & (tails != 1)] = False
    cv = np.concatenate([v, v[last]])
    cj = np.concatenate([j, np.zeros(last.sum(), np.int64)])
    ce = np.concatenate([elem, nxt[last]])
    return cv, cj, ce, ok


def _pbrt_normals(p, topo):
    """-Cross(S, T) of pbrt's limit tangents (see the module docstring), normalised; area-
    weighted face normals where the ring is not a plain cycle or fan."""
    n = topo.n
    cv, cj, ce, ok = _ordered_rings(topo)
    val = topo.valence.astype(np.float64)
    vv = val[cv]
    interior = topo.interior[cv]
    pr = p[ce]
    S = np.zeros((n, 3))
    T = np.zeros((n, 3))
    ang = 2.0 * np.pi * cj / np.maximum(vv, 1)
    S += _scatter(cv[interior], np.cos(ang[interior])[:, None] * pr[interior], n)
    T += _scatter(cv[interior], np.sin(ang[interior])[:, None] * pr[interior], n)
    # boundary
    b = ~interior
    bv, bj, bp, bval = cv[b], cj[b], pr[b], vv[b]
    first = bj == 0
    last = bj == bval - 1
    S += _scatter(bv[last], bp[last], n) - _scatter(bv[first], bp[first], n)
    theta = np.pi / np.maximum(bval - 1, 1)
    w = np.select([bval == 2, bval == 3, bval == 4],
                  [np.ones_like(bval), (bj == 1).astype(float),
                   np.where((bj == 0) | (bj == 3), -1.0, 2.0)],
                  default=np.where(first | last, -np.sin(theta),
                                   -(2 * np.cos(theta) - 2) * np.sin(bj * theta)))
    T += _scatter(bv, w[:, None] * bp, n)
    vw = np.select([val == 2, val == 3, val == 4], [-2.0, -1.0, -2.0], default=0.0)
    T += np.where(topo.boundary[:, None], vw[:, None] * p, 0.0)
    N = -np.cross(S, T)
    fallback = vertex_normals_area(p, topo.tris)
    length = np.linalg.norm(N, axis=1)
    good = ok & (length > 1e-300)
    N = np.where(good[:, None], N / np.where(good, length, 1.0)[:, None], fallback)
    return N


def vertex_normals_area(p, tris):
    """Area-weighted vertex normals (the fallback for irregular rings), unit length."""
    fn = np.cross(p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]])
    vn = _scatter(tris.T.ravel(), np.tile(fn, (3, 1)), len(p))
    length = np.linalg.norm(vn, axis=1, keepdims=True)
    return np.where(length > 0, vn / np.where(length > 0, length, 1.0), 0.0)


def loop_subdivide(positions, triangles, levels: int, scheme: str = "pbrt", attributes=(), limit=None):
    """Loop-subdivide ``levels`` times. Returns ``(positions (V', 3), triangles (4^levels T, 3),
    normals (V', 3) or None, [refined attributes])``.

    ``scheme="pbrt"``: pbrt-v3/v4 ``loopsubdiv`` (Warren weights, limit push, limit normals).
    ``scheme="luxcore"``: LuxCore ``subdiv`` (Loop weights, control boundary held, refined
    points as they are, normals None). ``attributes``: per-vertex (V, k) arrays refined with
    the same stencils (UVs, colours). ``limit=False`` skips pbrt's limit step and normals
    (the refinement rules alone, for tests); None: the scheme's own behaviour."""
    if scheme not in SCHEMES:
        raise ValueError(f"unknown Loop scheme {scheme!r}")
    p0 = np.asarray(positions, dtype=np.float64).reshape(-1, 3)
    tris = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    attrs = [np.asarray(a, dtype=np.float64).reshape(len(p0), -1) for a in attributes]
    widths = [3] + [a.shape[1] for a in attrs]
    p = np.concatenate([p0] + attrs, axis=1) if attrs else p0
    held = np.zeros(len(p0), bool)
    for level in range(max(int(levels), 0)):
        topo = _Topology(tris, len(p))
        if scheme == "luxcore" and level == 0:
            held = topo.crease_count > 0       # every control boundary vertex a sharp corner
        p, tris, held = _refine(p, topo, scheme, held)
    normals = None
    if (scheme == "pbrt" if limit is None else limit) and len(tris):
        topo = _Topology(tris, len(p))
        gamma = 1.0 / (topo.valence + 3.0 / (8.0 * _beta(topo.valence, "pbrt")))
        lim = (1.0 - topo.valence * gamma)[:, None] * p + gamma[:, None] * topo.ring_sum(p)
        lim = np.where(topo.boundary[:, None], 0.6 * p + 0.2 * topo.boundary_sum(p), lim)
        keep = topo.fixed | (topo.face_count == 0)
        p = np.where(keep[:, None], p, lim)
        normals = _pbrt_normals(p[:, :3], topo)
    split = np.cumsum(widths)[:-1]
    parts = np.split(p, split, axis=1)
    return parts[0], tris, normals, parts[1:]


def subdivide_mesh(mesh, levels: int, scheme: str = "pbrt", name: str = ""):
    """A new ``core.scene.Mesh``: ``mesh`` triangulated and Loop-subdivided (see
    :func:`loop_subdivide`); the source mesh is not changed."""
    from ..scene import Mesh
    from .mesh import triangulate
    tris, _ = triangulate(mesh.indices, mesh.face_sizes)
    extra = [a for a in (mesh.uvs, mesh.colors) if a is not None]
    p, t, normals, refined = loop_subdivide(mesh.positions, tris, levels, scheme, extra)
    it = iter(refined)
    uvs = next(it) if mesh.uvs is not None else None
    colors = next(it) if mesh.colors is not None else None
    if normals is None and mesh.normals is not None:       # LuxCore refines given normals
        _, _, _, (nr,) = loop_subdivide(mesh.positions, tris, levels, scheme, [mesh.normals])
        length = np.linalg.norm(nr, axis=1, keepdims=True)
        normals = np.where(length > 0, nr / np.where(length > 0, length, 1.0), 0.0)
    return Mesh(name=name or mesh.name, positions=p, indices=t.ravel(), normals=normals,
                uvs=uvs, colors=colors)
