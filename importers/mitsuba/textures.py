"""Mitsuba texture plugins -> canonical :class:`Texture`.

Facts (Mitsuba 0.6 docs ch. 8.3; Mitsuba 3 docs "Textures"): ``bitmap``
(filename, ``filter_type`` bilinear|nearest (0.x also ewa), ``wrap_mode``
repeat|mirror|clamp, ``raw``), ``checkerboard`` (color0 0.4, color1 0.2),
``to_uv`` (3) or ``uoffset``/``voffset``/``uscale``/``vscale`` (0.x) for the
uv transform; 0.x ``scale`` (a texture times a factor), ``gridtexture``,
``curvature``, ``vertexcolors``; 3 ``mesh_attribute`` (``name`` vertex_color or
face_color: the mesh's colours, canonical kind ``vertex_color``; other attribute names
are passed through).
"""
from __future__ import annotations

import os

import numpy as np

from ...core.formulas import textures as texf
from ...core.scene import Texture, TextureRef


def _to_uv(obj):
    """(su, sv, du, dv, exact) of the texture's uv transform in Mitsuba's own uv space."""
    if obj.has("to_uv"):
        m = np.asarray(obj.value("to_uv"))
        exact = abs(m[0, 1]) < 1e-12 and abs(m[1, 0]) < 1e-12
        return m[0, 0], m[1, 1], m[0, 3], m[1, 3], exact
    su, sv = obj.value("uscale", 1.0), obj.value("vscale", 1.0)
    du, dv = obj.value("uoffset", 0.0), obj.value("voffset", 0.0)
    return su, sv, du, dv, True


def _or_default(v, default: float):
    """``v``, or ``default`` when absent or equal to it (so 0.2 and (0.2, 0.2, 0.2) read alike)."""
    if v is None:
        return default
    if isinstance(v, (float, int, tuple)) and np.all(np.asarray(v, float) == default):
        return default
    return v


def _has_uv(obj) -> bool:
    return any(obj.has(k) for k in ("to_uv", "uscale", "vscale", "uoffset", "voffset"))


def spectrum_object(obj, ctx):
    """A nested ``<spectrum type=...>`` object (3): blackbody, d65, srgb... -> canonical value."""
    from ...core.scene import Blackbody
    if obj.type == "blackbody":
        return Blackbody(obj.value("temperature", 6504.0), obj.value("scale", 1.0))
    if obj.type in ("srgb", "rgb") and obj.has("color"):
        return obj.value("color")
    if obj.has("value"):
        return obj.value("value")
    ctx.warn("approximated-spectrum", f"spectrum type {obj.type!r} read as white", obj.loc)
    return 1.0


def convert(obj, ctx, value_type: str = "color") -> str:
    """Convert a ``<texture>`` object (once) and return its canonical name."""
    key = id(obj)
    if key in ctx.texture_names:
        name = ctx.texture_names[key]
        if value_type == "float":
            ctx.scene.textures[name].value_type = "float"
        return name
    name = ctx.unique_name(ctx.scene.textures, obj.id or obj.type or "texture")
    ctx.texture_names[key] = name
    t = obj.type.lower()
    params: dict = {}
    mapping: dict = {}
    if t == "bitmap":
        kind = "image"
        fn = ctx.file(obj)
        params["filename"] = fn
        if fn and not os.path.exists(fn):
            ctx.warn("missing-file", f"texture image {obj.value('filename')!r} not found", obj.loc)
        ft = obj.value("filter_type")
        if ft is not None:
            params["filter"] = "bilinear" if ft == "ewa" else ft
            if ft == "ewa":
                ctx.warn("approximated-texture", "bitmap filter_type ewa read as bilinear", obj.loc)
        if obj.has("wrap_mode"):
            params["wrap"] = obj.value("wrap_mode")
        if obj.value("raw"):
            params["raw"] = True
        if obj.has("gamma"):
            params["gamma"] = obj.value("gamma")
        if _has_uv(obj):
            su, sv, du, dv, exact = _to_uv(obj)
            su, sv, du, dv = texf.mitsuba_uv_transform_to_canonical(su, sv, du, dv)
            mapping = {"kind": "uv", "uscale": su, "vscale": sv, "udelta": du, "vdelta": dv}
            if not exact:
                ctx.warn("approximated-texture", "to_uv rotation/shear dropped (scale and offset kept)", obj.loc)
    elif t == "checkerboard":
        kind = "checkerboard"
        from .bsdfs import value
        c0 = value(obj, "color0", ctx)
        c1 = value(obj, "color1", ctx)
        su, sv, du, dv, exact = _to_uv(obj)
        (su, sv, du, dv), swap = texf.mitsuba_checkerboard_to_canonical(su, sv, du, dv)
        params["tex1"], params["tex2"] = (c1, c0) if swap else (c0, c1)
        # Mitsuba's defaults (color0 0.4, color1 0.2) are facts of the source: stated, as floats
        params["tex1"] = _or_default(params["tex1"], 0.2)
        params["tex2"] = _or_default(params["tex2"], 0.4)
        mapping = {"kind": "uv", "uscale": su, "vscale": sv, "udelta": du, "vdelta": dv}
        if not exact:
            ctx.warn("approximated-texture", "to_uv rotation/shear dropped (scale and offset kept)", obj.loc)
    elif t == "vertexcolors" or (t == "mesh_attribute" and obj.props.get("name") is not None
                                 and obj.value("name") in ("vertex_color", "face_color")):
        # the mesh's colours (0.x vertexcolors; 3 mesh_attribute vertex_color / face_color): the
        # shape reader stores the asked ones in Mesh.colors (face colours on per-face vertices)
        kind = "vertex_color"
    elif t == "scale" and obj.children("texture"):
        kind = "scale"
        params["tex"] = TextureRef(convert(obj.children("texture")[0], ctx, value_type))
        params["scale"] = obj.value("scale", 1.0)
    else:
        obj.passthrough = True
        kind = "passthrough"
        ctx.warn("unsupported-plugin", f"texture type {obj.type!r} kept as a pass-through record", obj.loc)
    ctx.scene.textures[name] = Texture(name, kind, params, value_type, mapping, obj.record())
    return name
