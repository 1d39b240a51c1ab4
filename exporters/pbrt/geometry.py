"""Canonical shapes and meshes -> pbrt ``Shape`` statements (binary PLY or inline arrays).

Facts: pbrt-v3 and pbrt-v4 ``plymesh`` read binary or ASCII PLY with
triangles and quads; ``trianglemesh`` needs triangles; ``loopsubdiv`` takes
inline ``indices``/``P`` (v3 ``nlevels``, v4 ``levels``); the analytic shapes'
parameter names are those of the reader (``importers/pbrt/shapes.py``).
"""
from __future__ import annotations

import os
import re

import numpy as np

from ...core.formulas.mesh import triangulate
from ...core.ply import write_ply
from ...core.scene import Mesh
from .emit import ParamList, ints, nums, raw_param, string

#: Shape parameters only the source record holds, carried to the same pbrt version.
_KEPT_FROM_SOURCE = ("alpha", "shadowalpha", "displacement", "edgelength", "emission")

_ANALYTIC = {
    "sphere": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
    "disk": {"radius": "radius", "inner_radius": "innerradius", "height": "height", "phimax": "phimax"},
    "cylinder": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
    "cone": {"radius": "radius", "height": "height", "phimax": "phimax"},
    "paraboloid": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
}
#: pbrt's defaults for the same (omitted when equal).
_DEFAULTS = {"radius": 1.0, "phimax": 360.0, "innerradius": 0.0, "height": 0.0}
_SHAPE_DEFAULTS = {"cylinder": {"zmin": -1.0, "zmax": 1.0}, "cone": {"height": 1.0},
                   "paraboloid": {"zmin": 0.0, "zmax": 1.0}}

# Canonical rectangle [-1,1]^2 at z=0 facing +z, and cube [-1,1]^3 (outward, counter-clockwise).
RECT_P = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float64)
RECT_UV = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float64)
RECT_I = np.array([0, 1, 2, 0, 2, 3])
CUBE_P = np.array([[x, y, z] for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)], dtype=np.float64)
CUBE_I = np.array([0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                   2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5])


#: Gap between the two shells of a two-sided material with another back (Writer._two_sided), as
#: a fraction of the mesh's bounding-box diagonal: far above pbrt's ray-origin error bounds
#: (~1e-6 of the coordinates), far below a pixel at any usual view.
TWO_SIDED_GAP = 1e-4


def safe_name(name: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "mesh"
    return s


def triangulated(mesh: Mesh) -> np.ndarray:
    """Flat triangle indices of a polygon mesh (``formulas.mesh.triangulate``: fans, numpy)."""
    return triangulate(mesh.indices, mesh.face_sizes)[0].ravel()


class GeometryWriter:
    def __init__(self, w):
        self.w = w
        self.written = {}            # mesh name -> relative PLY path

    def mesh_file(self, mesh: Mesh) -> str:
        if mesh.name in self.written:
            return self.written[mesh.name]
        base = safe_name(mesh.name)
        rel = f"meshes/{base}.ply"
        i = 1
        while rel in self.written.values():
            i += 1
            rel = f"meshes/{base}.{i}.ply"
        path = os.path.join(self.w.out_dir, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        m = mesh
        if mesh.face_sizes is not None and np.any(np.asarray(mesh.face_sizes) > 4):
            m = Mesh(name=mesh.name, positions=mesh.positions, indices=triangulated(mesh),
                     normals=mesh.normals, uvs=mesh.uvs)
        write_ply(path, m)
        self.w.files.append(path)
        self.written[mesh.name] = rel
        return rel

    def offset_copy(self, mesh: Mesh, side: float, suffix: str) -> Mesh:
        """A copy of ``mesh`` moved by ``side`` x TWO_SIDED_GAP/2 of its bounding-box diagonal
        along its area-weighted winding normals (formulas.mesh.vertex_normals): the faces of a
        two-sided material's front (side +1) or back (-1) shell (Writer._two_sided)."""
        import dataclasses
        from ...core.formulas.mesh import vertex_normals
        p = np.asarray(mesh.positions, dtype=np.float64)
        diag = float(np.linalg.norm(p.max(axis=0) - p.min(axis=0))) if len(p) else 0.0
        n = vertex_normals(p, triangulated(mesh))
        moved = p + n * (side * 0.5 * TWO_SIDED_GAP * diag)
        return dataclasses.replace(mesh, name=f"{mesh.name}{suffix}", positions=moved.astype(np.asarray(mesh.positions).dtype))

    def inline_mesh(self, pl: ParamList, mesh: Mesh, indices=None):
        pl.add("integer", "indices", ints(triangulated(mesh) if indices is None else indices))
        pl.add("point3", "P", nums(mesh.positions))
        if mesh.normals is not None:
            pl.add("normal", "N", nums(mesh.normals))
        if mesh.uvs is not None:
            pl.add("point2" if self.w.v4 else "float", "uv", nums(mesh.uvs))

    def statement(self, shape, mesh_override=None) -> str:
        """The ``Shape`` statement for canonical ``shape`` (None if not writable), with the
        parameters of its own pbrt statement that the canonical shape does not hold
        (``alpha`` cut-outs, v4 ``displacement``...) when the target version is the source's."""
        text = self._statement(shape, mesh_override)
        src = shape.source
        if text is None or src is None or src.format != self.w.version:
            return text
        pl = ParamList(self.w.version)
        for k in _KEPT_FROM_SOURCE:
            if k in src.params:
                raw_param(pl, k, src.params[k])
        return text + pl.lines() if pl.items else text

    def _statement(self, shape, mesh_override=None) -> str:
        w = self.w
        pl = ParamList(w.version)
        kind = shape.kind
        if kind in _ANALYTIC:
            defaults = {**_DEFAULTS, **_SHAPE_DEFAULTS.get(kind, {})}
            for src, dst in _ANALYTIC[kind].items():
                v = shape.params.get(src)
                if v is not None and v != defaults.get(dst):
                    pl.float(dst, v)
            return f"Shape {string(kind)}{pl.lines()}"
        if kind == "hyperboloid":
            for k in ("p1", "p2"):
                if k in shape.params:
                    pl.add("point3", k, nums(shape.params[k]))
            if shape.params.get("phimax", 360.0) != 360.0:
                pl.float("phimax", shape.params["phimax"])
            return f"Shape \"hyperboloid\"{pl.lines()}"
        if kind == "rectangle":
            pl.add("integer", "indices", ints(RECT_I))
            pl.add("point3", "P", nums(RECT_P))
            pl.add("point2" if w.v4 else "float", "uv", nums(RECT_UV))
            return f"Shape \"trianglemesh\"{pl.lines()}"
        if kind == "cube":
            pl.add("integer", "indices", ints(CUBE_I))
            pl.add("point3", "P", nums(CUBE_P))
            return f"Shape \"trianglemesh\"{pl.lines()}"
        if kind == "curve":
            for k, v in shape.params.items():
                if isinstance(v, str):
                    pl.string(k, v)
                elif isinstance(v, tuple):
                    pl.strings(k, v)
                elif isinstance(v, np.ndarray):
                    pl.add("normal" if k == "N" else "point3", k, nums(v))
                elif k in ("degree", "splitdepth"):
                    pl.int(k, v)
                else:
                    pl.float(k, v)
            return f"Shape \"curve\"{pl.lines()}"
        if kind == "mesh":
            mesh = mesh_override or w.scene.meshes.get(shape.mesh)
            if mesh is None:
                w.report.warn("degenerate-geometry", f"mesh {shape.mesh!r} is missing; shape skipped")
                return None
            if shape.params.get("subdivision") == "loop":
                pl.int("levels" if w.v4 else "nlevels", int(shape.params.get("levels", 3)))
                pl.add("integer", "indices", ints(triangulated(mesh)))
                pl.add("point3", "P", nums(mesh.positions))
                return f"Shape \"loopsubdiv\"{pl.lines()}"
            if w.options.get("mesh_format") == "inline":
                self.inline_mesh(pl, mesh)
                return f"Shape \"trianglemesh\"{pl.lines()}"
            pl.string("filename", self.mesh_file(mesh))
            return f"Shape \"plymesh\"{pl.lines()}"
        w.report.warn("unsupported-feature", f"shape kind {kind!r} has no pbrt form; skipped")
        return None
