"""Mitsuba shape plugins -> canonical :class:`Object` / :class:`Shape` / :class:`Mesh`.

Facts (Mitsuba 0.6 docs ch. 8.1; Mitsuba 3 docs "Shapes"): ``obj``, ``ply``,
``serialized`` (``shape_index``) meshes; ``sphere`` (center, radius),
``disk`` (unit disk, z = 0, facing +z), ``rectangle`` ([-1, 1]^2, z = 0,
facing +z), ``cube`` ([-1, 1]^3), ``cylinder`` (p0 (0,0,0), p1 (0,0,1),
radius 1), curves (``bsplinecurve``, ``linearcurve``, 0.x ``hair``),
``shapegroup`` + ``instance``; ``face_normals`` drops vertex normals;
``flip_normals`` flips the orientation; nested ``bsdf``, ``emitter``
(``area``), ``medium name="interior|exterior"``.
"""
from __future__ import annotations

import math
import os

import numpy as np

from ...core import obj as objfile
from ...core import ply, serialized
from ...core.formulas import frames
from ...core.formulas import mesh as meshf
from ...core.formulas import textures as texf
from ...core.report import ConversionError
from ...core.scene import InstanceGroup, Light, Object, Shape
from . import bsdfs, media

_CURVES = ("bsplinecurve", "linearcurve", "hair")


def _asks_face_colors(obj) -> bool:
    """Whether the shape's material reads Mitsuba 3's ``face_color`` mesh attribute (looked up
    without marking anything as used)."""
    b = obj.child("bsdf")
    for sub in (b.walk() if b is not None else ()):
        p = sub.props.get("name")
        if sub.tag == "texture" and sub.type == "mesh_attribute" and p is not None and p.value == "face_color":
            return True
    return False


def _mesh(obj, ctx, t: str) -> str:
    path = ctx.file(obj)
    if not path:
        raise ConversionError(f"{t} shape without a filename", obj.loc)
    index = int(obj.value("shape_index", 0)) if t == "serialized" else 0
    face_normals = bool(obj.value("face_normals", False))
    face_colors = t == "ply" and _asks_face_colors(obj)
    # Mitsuba 0.x's PLY loader sRGB-decodes every vertex colour unless srgb is false (3 has no such flag)
    srgb_float = t == "ply" and ctx.fmt != "mitsuba-3" and bool(obj.value("srgb", True))
    key = (ctx.resolver.realpath(path), index, face_normals, bool(obj.value("flip_tex_coords", True)),
           face_colors, srgb_float)
    if key in ctx.mesh_names:
        return ctx.mesh_names[key]
    if not ctx.resolver.exists(path):
        raise ConversionError(f"mesh file {obj.value('filename')!r} not found (looked for {path})", obj.loc)
    stem = os.path.splitext(os.path.basename(path))[0]
    try:
        if t == "obj":
            # Mitsuba's OBJ loader fan-triangulates polygons: the scene Mitsuba renders
            mesh = objfile.triangulate(objfile.read_obj(path, stem))
            # flip_tex_coords (default true, 0.6 and 3) is what makes OBJ uvs canonical; false keeps
            # the file's v as Mitsuba's internal v, i.e. flipped against the canonical convention
            if not obj.value("flip_tex_coords", True) and mesh.uvs is not None:
                mesh.uvs = texf.flip_v(mesh.uvs)
        elif t == "ply":
            if face_colors and not ply.has_face_colors(path):
                ctx.warn("unsupported-feature", f"{os.path.basename(path)!r} has no face colours for the "
                         "face_color mesh attribute; its vertex colours are used", obj.loc)
                face_colors = False
            mesh = ply.read_ply(path, face_colors=face_colors, srgb_float=srgb_float)
            mesh.name = stem
            if mesh.colors is not None and ctx.fmt == "mitsuba-3" and \
                    ply.color_types(path).get("face" if face_colors else "vertex") in ("u1", "i1"):
                ctx.warn("approximated-texture", f"{os.path.basename(path)!r}: 8-bit colours read as sRGB "
                         "/ 255 (mitsuba 3.9.1 itself uses them raw, 0..255, and warns)", obj.loc)
            if mesh.uvs is not None:
                mesh.uvs = texf.flip_v(mesh.uvs)
        else:
            mesh = ctx.prefetched.pop((ctx.resolver.realpath(path), index), None) or \
                serialized.read_serialized(path, index)
            if mesh.name == f"mesh_{index}":      # no name stored (version 3 files)
                mesh.name = f"{stem}_{index}"
            if mesh.uvs is not None:
                mesh.uvs = texf.flip_v(mesh.uvs)
    except ConversionError as e:
        if e.location is None or not e.location.line:
            raise ConversionError(f"{e.message} (mesh {obj.value('filename')!r})", obj.loc)
        raise
    if face_normals:
        mesh.normals = None
    elif mesh.normals is None and len(mesh.indices):
        # Mitsuba shades a mesh file without normals with computed vertex normals (the canonical
        # None is face-normal shading): the bunny of the docs scenes rendered faceted elsewhere.
        # Computed for all such meshes at once at the end of the read (compute_vertex_normals)
        ctx.pending_normals.append(mesh)
    mesh.filename = path
    mesh.source = obj.record()
    name = ctx.scene.add_mesh(mesh)
    ctx.mesh_names[key] = name
    return name


def _emission(obj, ctx):
    em = obj.children("emitter")
    if not em:
        return None
    e = em[0]
    if e.type != "area":
        ctx.warn("unsupported-plugin", f"emitter {e.type!r} nested in a shape is not an area light", e.loc)
        return None
    color = bsdfs.value(e, "radiance", ctx)
    light = Light(e.id or "area", "area", (1.0, 1.0, 1.0) if color is None else color, source=e.record())
    return light


def convert(obj, ctx, group: list | None = None) -> None:
    """Convert a top-level or shapegroup ``<shape>`` into objects appended to the scene (or ``group``)."""
    t = obj.type
    if t != t.lower():
        ctx.warn("renamed", f"shape type {t!r} read as {t.lower()!r} (Mitsuba plugin names are lower case)",
                 obj.loc)
        t = t.lower()
    target = ctx.scene.objects if group is None else group
    to_world = obj.value("to_world")   # (np.eye only when absent: a default argument would build it every call)
    m = np.eye(4) if to_world is None else np.asarray(to_world, dtype=np.float64)
    if t == "shapegroup":
        name = ctx.unique_name(ctx.scene.instance_groups, obj.id or "shapegroup")
        g = InstanceGroup(name)
        ctx.scene.instance_groups[name] = g
        ctx.group_names[id(obj)] = name
        for sub in obj.children("shape"):
            convert(sub, ctx, g.objects)
        return
    if t == "instance":
        ref = obj.child("shape")
        if ref is None or ref.type != "shapegroup":
            raise ConversionError("instance needs a reference to a shapegroup", obj.loc)
        if id(ref) not in ctx.group_names:
            convert(ref, ctx)
        target.append(Object(obj.id or "instance", frames.instance_to_blender(m),
                             instance_of=ctx.group_names[id(ref)], source=obj.record()))
        return
    params: dict = {}
    mesh = ""
    if t in ("obj", "ply", "serialized"):
        kind = "mesh"
        try:
            mesh = _mesh(obj, ctx, t)
        except ConversionError as e:
            if "not found" not in e.message or not (ctx.options.get("skip_missing")
                                                    or ctx.options.get("skip_missing_meshes")):
                raise
            if ctx.options.get("skip_missing"):
                which = f"the shape {obj.id!r}" if obj.id else f"the {t} shape"
                ctx.warn("missing-file", f"{e.message}: {which} was skipped (skip_missing; the file looks like a "
                         "fragment meant to be included from another folder, or the mesh is missing from this "
                         "copy of the scene)", obj.loc)
            else:
                ctx.warn("missing-file", f"{e.message}; the shape was skipped (skip_missing_meshes)", obj.loc)
            return
    elif t == "sphere":
        kind = "sphere"
        c = obj.value("center")
        if c is not None:
            tr = np.eye(4)
            tr[:3, 3] = c
            # I @ tr is tr bit for bit when the centre is finite and has no -0 (see values.transform)
            m = tr if to_world is None and all(math.isfinite(x) and (x or math.copysign(1.0, x) > 0)
                                               for x in c) else m @ tr
        params["radius"] = float(obj.value("radius", 1.0))
    elif t in ("disk", "rectangle", "cube"):
        kind = t
    elif t == "cylinder":
        kind = "cylinder"
        f, length = frames.segment_frame(obj.value("p0", (0.0, 0.0, 0.0)), obj.value("p1", (0.0, 0.0, 1.0)))
        m = m @ f
        params.update(radius=float(obj.value("radius", 1.0)), zmin=0.0, zmax=length)
    elif t in _CURVES:
        kind = "curve"
        params["basis"] = {"bsplinecurve": "bspline", "linearcurve": "linear", "hair": "linear"}[t]
        params["filename"] = ctx.file(obj)
        if params["filename"] and not os.path.exists(params["filename"]):
            ctx.warn("missing-file", f"curve file {obj.value('filename')!r} not found", obj.loc)
        if obj.has("radius"):
            params["radius"] = obj.value("radius")
    else:
        ctx.warn("unsupported-plugin", f"shape type {obj.type!r} kept as a pass-through record", obj.loc)
        obj.passthrough = True
        ctx.scene.passthrough.append(obj.record())
        return
    shape = Shape(kind, params, mesh, bool(obj.value("flip_normals", False)), obj.record())
    o = Object(obj.id or t, frames.object_to_blender(m), shape)
    o.source = obj.record()       # (set after: a dataclass called with keywords costs more, per object)
    b = obj.child("bsdf")
    if b is not None:
        o.material = bsdfs.convert(b, ctx)
    o.emission = _emission(obj, ctx)
    for side in ("interior", "exterior"):
        md = obj.named(side)
        if md is not None and md.tag == "medium":
            setattr(o, f"{side}_medium", media.convert(md, ctx))
    target.append(o)


def compute_vertex_normals(meshes) -> None:
    """The vertex normals Mitsuba computes (formulas.mesh.angle_weighted_vertex_normals) for
    ``meshes``, in one pass over all of them: a scene of many small meshes (mitsuba-cbox: 8)
    pays the numpy calls once, not per mesh (2.62 -> 2.0x ms of mi.load_file's import)."""
    if not meshes:
        return
    tris = [meshf.triangulate(m.indices, m.face_sizes)[0] for m in meshes]
    sizes = np.array([len(m.positions) for m in meshes])
    offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    pos = np.concatenate([np.asarray(m.positions, np.float64).reshape(-1, 3) for m in meshes])
    allt = np.concatenate([t + o for t, o in zip(tris, offsets)])
    normals = meshf.angle_weighted_vertex_normals(pos, allt)
    for m, o, n in zip(meshes, offsets, sizes):
        m.normals = normals[o:o + n].astype(np.asarray(m.positions).dtype)
