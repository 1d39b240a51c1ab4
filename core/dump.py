"""A sorted, stable text dump of a canonical scene, for snapshot and round-trip tests.

In the manner of Blender's own importer tests: import, dump, compare with a
stored reference.  Numbers are printed to 6 significant digits (matrices to
1e-6 absolute), mesh data as counts plus a hash of its float32 rounding, so a
trip through Blender's float32 storage or a float32 PLY compares equal.
Source records are not dumped: the dump says what the scene *means*.
"""
from __future__ import annotations

import hashlib
import os

import numpy as np

from .scene import Blackbody, Spectrum, TextureRef


def _num(x) -> str:
    x = float(x)
    if not np.isfinite(x):
        return str(x)
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def value_text(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.floating, np.integer)):
        return _num(v)
    if isinstance(v, str):
        # Resolved file paths compare by their real location, however a writer spelled them,
        # and are named from the project (or the folder beside it, where ../shared lives) so a
        # dump does not depend on where the clone is.
        return repr(_portable_path(v) if os.path.isabs(v) else v)
    if isinstance(v, TextureRef):
        return f"texture({v.name})"
    if isinstance(v, Blackbody):
        return f"blackbody({_num(v.temperature)}K, {_num(v.scale)})"
    if isinstance(v, Spectrum):
        if v.name:
            return f"spectrum({v.name})"
        w, s = np.asarray(v.wavelengths, float), np.asarray(v.values, float)
        return f"spectrum({len(w)} samples {_num(w.min()) if len(w) else ''}-{_num(w.max()) if len(w) else ''}nm " \
               f"mean {_num(s.mean()) if len(s) else ''} #{_hash(np.round(s, 6))})"
    if isinstance(v, np.ndarray):
        if v.size <= 16:
            return "(" + ", ".join(_num(x) for x in v.ravel()) + ")"
        return f"array{v.shape} #{_hash(np.asarray(v, np.float32))}"
    if isinstance(v, (tuple, list)):
        return "(" + ", ".join(value_text(x) for x in v) + ")"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k}: {value_text(v[k])}" for k in sorted(v)) + "}"
    if v is None:
        return "none"
    return repr(v)


_PROJECT = os.path.dirname(os.path.dirname(os.path.realpath(__file__)))


def _portable_path(path: str) -> str:
    real = os.path.realpath(path)
    for base, name in ((_PROJECT, "<project>"), (os.path.dirname(_PROJECT), "<beside-project>")):
        if real == base or real.startswith(base + os.sep):
            return name + "/" + os.path.relpath(real, base)
    return real


def _hash(a: np.ndarray) -> str:
    return hashlib.sha1(np.ascontiguousarray(a).tobytes()).hexdigest()[:12]


def _matrix(m) -> str:
    if m is None:
        return "none"
    m = np.round(np.asarray(m, dtype=np.float64), 6) + 0.0
    return "[" + "; ".join(" ".join(f"{x:.6f}" for x in row) for row in m) + "]"


def _params(p: dict) -> str:
    return " ".join(f"{k}={value_text(p[k])}" for k in sorted(p))


def mesh_text(m) -> str:
    pos = np.asarray(m.positions, dtype=np.float32)
    parts = [f"verts={len(pos)}", f"faces={m.face_count}", f"tris={m.triangle_count()}",
             f"pos#{_hash(pos)}", f"idx#{_hash(np.asarray(m.indices, np.int64))}"]
    if m.face_sizes is not None:
        parts.append(f"sizes#{_hash(np.asarray(m.face_sizes, np.int64))}")
    if m.normals is not None:
        parts.append(f"normals#{_hash(np.round(np.asarray(m.normals, np.float32), 4))}")
    if m.uvs is not None:
        parts.append(f"uvs#{_hash(np.round(np.asarray(m.uvs, np.float32), 5))}")
    if getattr(m, "colors", None) is not None:
        parts.append(f"colors#{_hash(np.round(np.asarray(m.colors, np.float32), 4))}")
    return " ".join(parts)


def dump_scene(scene) -> str:
    out = []
    r = scene.render
    out.append(f"render {r.width}x{r.height} integrator={r.integrator!r} max_depth={r.max_depth} "
               f"rr_depth={r.rr_depth} sampler={r.sampler!r} spp={r.spp} filter={r.filter!r} "
               f"{_params(r.filter_params)} {_params(r.integrator_params)}".rstrip()
               + (f" up_axis={r.up_axis}" if getattr(r, "up_axis", "") else ""))
    c = scene.camera
    if c is not None:
        out.append(f"camera {c.projection} fov={value_text(c.fov)} axis={c.fov_axis} "
                   f"ortho={value_text(c.ortho_scale)} lens_radius={_num(c.lens_radius)} "
                   f"focal={value_text(c.focal_distance)} clip={value_text(c.near_clip)},{value_text(c.far_clip)} "
                   f"medium={c.medium!r} {_params(c.params)}".rstrip())
        out.append(f"  matrix {_matrix(c.matrix)}")
    w = scene.world
    if w is not None:
        out.append(f"world {w.kind} color={value_text(w.color)} scale={_num(w.scale)} "
                   f"file={value_text(w.filename)} {_params(w.params)}".rstrip())
        if w.matrix is not None:
            out.append(f"  matrix {_matrix(w.matrix)}")
    for name in sorted(scene.materials):
        m = scene.materials[name]
        out.append(f"material {name!r} {m.kind} {_params(m.params)} children={m.children}".rstrip())
    for name in sorted(scene.textures):
        t = scene.textures[name]
        out.append(f"texture {name!r} {t.kind} {t.value_type} {_params(t.params)} "
                   f"mapping={value_text(t.mapping)}".rstrip())
    for name in sorted(scene.media):
        md = scene.media[name]
        out.append(f"medium {name!r} {md.kind} {_params(md.params)}".rstrip())
    for name in sorted(scene.meshes):
        out.append(f"mesh {name!r} {mesh_text(scene.meshes[name])}")
    for l in sorted(scene.lights, key=lambda l: (l.kind, l.name)):
        out.append(f"light {l.kind} color={value_text(l.color)} scale={_num(l.scale)} {_params(l.params)}".rstrip())
        if l.matrix is not None:
            out.append(f"  matrix {_matrix(l.matrix)}")

    def obj_lines(objs, indent):
        lines = []
        for o in objs:
            s = o.shape
            shape = "none" if s is None else f"{s.kind}({_params(s.params)}) mesh={s.mesh!r} flip={s.flip_normals}"
            e = o.emission
            emit = "" if e is None else f" emission=({value_text(e.color)} x{_num(e.scale)} {_params(e.params)})"
            lines.append((f"{indent}object shape={shape} material={o.material!r} inst={o.instance_of!r} "
                          f"media={o.interior_medium!r},{o.exterior_medium!r}{emit}", _matrix(o.matrix),
                          o.motion_matrix))
        lines.sort()
        res = []
        for head, mat, motion in lines:
            res.append(head)
            res.append(f"{indent}  matrix {mat}")
            if motion is not None:
                res.append(f"{indent}  motion {_matrix(motion)}")
        return res

    for name in sorted(scene.instance_groups):
        g = scene.instance_groups[name]
        out.append(f"group {name!r}")
        out.extend(obj_lines(g.objects, "  "))
    out.extend(obj_lines(scene.objects, ""))
    return "\n".join(out) + "\n"
