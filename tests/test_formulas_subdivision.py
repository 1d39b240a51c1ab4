"""Loop subdivision (core.formulas.subdivision): counts, the refinement rules, and a
slow per-face reference written here from the rules pbrt-v3 documents for its loopsubdiv
shape (Pharr, Jakob, Humphreys, "Physically Based Rendering" 3rd ed., section 3.8: even/odd
vertex weights, boundary rules, limit push, limit tangents), with Python loops allowed in a
test, for positions, limit positions and normals."""
import math

import numpy as np

from pbr_bridge.core.formulas.subdivision import loop_subdivide, subdivide_mesh
from pbr_bridge.core.scene import Mesh

OCTA_P = np.array([[1.2, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.3], [0, 0, -1]], float)
OCTA_T = np.array([[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]])


def _grid(g=5, z=None):
    x, y = np.meshgrid(np.arange(g, dtype=float), np.arange(g, dtype=float))
    p = np.c_[x.ravel(), y.ravel(), np.zeros(g * g) if z is None else z]
    i = np.arange(g * g).reshape(g, g)
    a, b, c, d = i[:-1, :-1].ravel(), i[:-1, 1:].ravel(), i[1:, 1:].ravel(), i[1:, :-1].ravel()
    return p, np.r_[np.c_[a, b, c], np.c_[a, c, d]]


# --- the book's rules, per vertex and per face (the slow reference) --------------------

def _pbrt_reference(P, T, levels):
    P = [np.array(p, float) for p in P]
    faces = [list(t) for t in T]
    for _ in range(levels + 1):
        n = len(P)
        # directed half-edge -> face; a vertex's faces
        he = {}
        for fi, f in enumerate(faces):
            for k in range(3):
                he[(f[k], f[(k + 1) % 3])] = fi
        vf = [[] for _ in range(n)]
        for fi, f in enumerate(faces):
            for k in range(3):
                vf[f[k]].append(fi)

        def nxt(fi, v):
            f = faces[fi]
            return f[(f.index(v) + 1) % 3]

        def prv(fi, v):
            f = faces[fi]
            return f[(f.index(v) + 2) % 3]

        def next_face(fi, v):            # across edge (v, next(v))
            return he.get((nxt(fi, v), v))

        def prev_face(fi, v):            # across edge (prev(v), v)
            return he.get((v, prv(fi, v)))

        def ring(v):
            start = vf[v][-1]            # pbrt: the last face that named v
            f, boundary = start, False
            while True:
                f = next_face(f, v)
                if f is None:
                    boundary = True
                    break
                if f == start:
                    break
            out = []
            if not boundary:
                f = start
                while True:
                    out.append(nxt(f, v))
                    f = next_face(f, v)
                    if f == start:
                        return out, False
            f = start
            while next_face(f, v) is not None:
                f = next_face(f, v)
            out.append(nxt(f, v))
            while f is not None:
                out.append(prv(f, v))
                f = prev_face(f, v)
            return out, True

        def beta(k):
            return 3 / 16 if k == 3 else 3 / (8 * k)

        rings = [ring(v) for v in range(n)]
        if _ == levels:
            break
        newP = []
        for v in range(n):
            r, b = rings[v]
            if b:
                newP.append(0.75 * P[v] + 0.125 * (P[r[0]] + P[r[-1]]))
            else:
                k = len(r)
                newP.append((1 - k * beta(k)) * P[v] + beta(k) * sum(P[j] for j in r))
        edge_id = {}
        for fi, f in enumerate(faces):
            for k in range(3):
                a, b = f[k], f[(k + 1) % 3]
                key = (min(a, b), max(a, b))
                if key in edge_id:
                    continue
                other = he.get((b, a))
                if other is None:
                    q = 0.5 * (P[a] + P[b])
                else:
                    c = [x for x in f if x not in key][0]
                    d = [x for x in faces[other] if x not in key][0]
                    q = 0.375 * (P[a] + P[b]) + 0.125 * (P[c] + P[d])
                edge_id[key] = len(newP)
                newP.append(q)
        nf = []
        for f in faces:
            a, b, c = f
            m = [edge_id[(min(x, y), max(x, y))] for x, y in ((a, b), (b, c), (c, a))]
            nf += [[a, m[0], m[2]], [m[0], b, m[1]], [m[2], m[1], c], [m[0], m[1], m[2]]]
        P, faces = newP, nf
    lim = []
    for v in range(len(P)):
        r, b = rings[v]
        if b:
            lim.append(0.6 * P[v] + 0.2 * (P[r[0]] + P[r[-1]]))
        else:
            k = len(r)
            g = 1 / (k + 3 / (8 * (3 / 16 if k == 3 else 3 / (8 * k))))
            lim.append((1 - k * g) * P[v] + g * sum(P[j] for j in r))
    N = []
    for v in range(len(P)):
        r, b = rings[v]
        pr = [lim[j] for j in r]
        k = len(r)
        if not b:
            S = sum(math.cos(2 * math.pi * j / k) * pr[j] for j in range(k))
            T_ = sum(math.sin(2 * math.pi * j / k) * pr[j] for j in range(k))
        else:
            S = pr[-1] - pr[0]
            if k == 2:
                T_ = pr[0] + pr[1] - 2 * lim[v]
            elif k == 3:
                T_ = pr[1] - lim[v]
            elif k == 4:
                T_ = -pr[0] + 2 * pr[1] + 2 * pr[2] - pr[3] - 2 * lim[v]
            else:
                th = math.pi / (k - 1)
                T_ = math.sin(th) * (pr[0] + pr[-1])
                for j in range(1, k - 1):
                    T_ = T_ + (2 * math.cos(th) - 2) * math.sin(j * th) * pr[j]
                T_ = -T_
        N.append(np.cross(S, T_))
    return np.array(lim), faces, np.array(N)


def _match(p_ref, n_ref, p, n):
    """Vertex order differs: match by position."""
    order = np.lexsort(np.round(p_ref, 9).T)
    order2 = np.lexsort(np.round(p, 9).T)
    assert np.allclose(p_ref[order], p[order2], atol=1e-12)
    nr = n_ref[order] / np.linalg.norm(n_ref[order], axis=1, keepdims=True)
    # canonical normals follow the winding: pbrt's Cross(S, T) negated
    assert np.allclose(-nr, n[order2], atol=1e-9)


def test_matches_pbrt_closed_mesh_with_extraordinary_vertices():
    rng = np.random.default_rng(3)
    P = OCTA_P + rng.normal(0, 0.05, OCTA_P.shape)          # valence-4 vertices, then valence 6
    for levels in (1, 2):
        lim, faces, N = _pbrt_reference(P, OCTA_T, levels)
        p, t, n, _ = loop_subdivide(P, OCTA_T, levels)
        assert len(t) == len(faces) == 8 * 4 ** levels
        _match(lim, N, p, n)


def test_matches_pbrt_open_mesh_boundary_rules_and_normals():
    rng = np.random.default_rng(5)
    p0, t0 = _grid(5, rng.normal(0, 0.2, 25))
    # extraordinary boundary valences (corners of valence 2 and 3, edges of valence 4)
    lim, faces, N = _pbrt_reference(p0, t0, 2)
    p, t, n, _ = loop_subdivide(p0, t0, 2)
    _match(lim, N, p, n)
    # a boundary vertex of valence 5 and more: a fan
    ang = np.linspace(0, np.pi, 7)
    fan = np.r_[[[0, 0, 0.3]], np.c_[np.cos(ang), np.sin(ang), rng.normal(0, 0.1, 7)]]
    ft = np.c_[np.zeros(6, int), np.arange(1, 7), np.arange(2, 8)]
    lim, faces, N = _pbrt_reference(fan, ft, 1)
    p, t, n, _ = loop_subdivide(fan, ft, 1)
    _match(lim, N, p, n)


def test_counts_are_4_to_the_n_and_euler_holds():
    for levels in range(4):
        p, t, n, _ = loop_subdivide(OCTA_P, OCTA_T, levels)
        assert len(t) == 8 * 4 ** levels
        edges = len(t) * 3 // 2
        assert len(p) - edges + len(t) == 2                  # a sphere stays a sphere


def test_planar_mesh_stays_planar_with_normals_up():
    p0, t0 = _grid(6)
    p, t, n, _ = loop_subdivide(p0, t0, 3)
    assert np.abs(p[:, 2]).max() == 0
    assert np.allclose(n, [0, 0, 1])
    assert p[:, 0].min() == 0 and p[:, 0].max() == 5          # the boundary rule keeps the border


def test_regular_interior_and_boundary_rules_before_the_limit():
    p0, t0 = _grid(5)
    z = np.zeros(25)
    z[12] = 1.0                                             # the centre, valence 6, regular
    p0 = p0.copy()
    p0[:, 2] = z
    p, t, _, _ = loop_subdivide(p0, t0, 1, limit=False)
    assert math.isclose(p[12, 2], 1 - 6 / 16)               # (1 - n beta) v, beta = 1/16
    # an edge point next to the centre: 3/8 of it; one opposite the centre: 1/8
    # an interior even vertex next to the centre gets beta = 1/16 of it
    assert math.isclose(p[7, 2], 1 / 16)
    edge_z = np.sort(np.unique(np.round(p[25:, 2], 12)))
    assert np.allclose(edge_z, [0, 1 / 8, 3 / 8])
    # boundary: vertex 2 on the bottom row, 3/4 v + 1/8 each boundary neighbour (none lifted)
    q = _grid(5)[0]
    q[2, 2] = 1.0
    r, _, _, _ = loop_subdivide(q, t0, 1, limit=False)
    assert math.isclose(r[2, 2], 0.75) and math.isclose(r[1, 2], 0.125) and math.isclose(r[7, 2], 1 / 16)


def test_luxcore_scheme_holds_the_control_boundary_and_uses_loop_weights():
    p0, t0 = _grid(5, np.random.default_rng(1).normal(0, 0.2, 25))
    p, t, n, _ = loop_subdivide(p0, t0, 2, scheme="luxcore")
    assert n is None and len(t) == len(t0) * 16
    border = (p0[:, 0] == 0) | (p0[:, 0] == 4) | (p0[:, 1] == 0) | (p0[:, 1] == 4)
    assert np.array_equal(p[:25][border], p0[border])
    # valence 4 (the octahedron): Loop's beta (5/8 - (3/8 + 1/4 cos(pi/2))^2) / 4 = 31/256 / 4
    q, _, _, _ = loop_subdivide(OCTA_P, OCTA_T, 1, scheme="luxcore")
    b = (5 / 8 - (3 / 8) ** 2) / 4
    assert math.isclose(q[0, 0], (1 - 4 * b) * 1.2 + b * 0.0)


def test_subdivide_mesh_carries_uvs_and_triangulates_quads():
    m = Mesh("q", np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float), np.arange(4),
             np.array([4]), uvs=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float))
    s = subdivide_mesh(m, 2)
    assert s.face_count == 2 * 16 and s.uvs.shape == (len(s.positions), 2)
    assert np.allclose(s.uvs, s.positions[:, :2])            # a planar map stays the identity
