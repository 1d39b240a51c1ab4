"""Canonical textures -> Mitsuba 0.6 / 3 texture plugins (split from materials.py).

Plugin facts (Mitsuba 0.6 docs ch. 8.11; Mitsuba 3.9.1 plugin list): image -> ``bitmap``
(0.6 has ``gamma``, Mitsuba 3 only sRGB or ``raw``), ``checkerboard``, 0.6 ``scale`` (Mitsuba 3
has none), vertex colours -> 0.6 ``vertexcolors`` / Mitsuba 3 ``mesh_attribute``.  Procedural
kinds neither version has are baked before writing (exporters/bake.py); a texture this module
cannot write returns None and its users fall back (``SceneWriter.resolve_tex``).
"""
from __future__ import annotations

import numpy as np

from ...core.formulas import textures as texf
from ...core.scene import TextureRef
from .xmlout import E, record_element


class TextureWriter:
    def __init__(self, w):
        self.w = w                      # the scene writer (out, report, ids, options, mw)
        self.out = w.out

    def color(self, e, name, v, default=None):
        self.w.mw.color(e, name, v, default)

    def scalar(self, e, name, v, default=None):
        self.w.mw.scalar(e, name, v, default)

    def texture(self, tex, tid: str) -> E | None:
        o, p = self.out, tex.params
        m = tex.mapping or {}
        su, sv = m.get("uscale", 1.0), m.get("vscale", 1.0)
        du, dv = m.get("udelta", 0.0), m.get("vdelta", 0.0)
        if tex.kind == "image":
            e = o.obj("texture", "bitmap", tid)
            e.add(o.string("filename", self.w.texture_file(p.get("filename", ""))))
            if p.get("filter") and p["filter"] != "bilinear":
                e.add(o.string("filter_type", p["filter"]))
            if p.get("wrap") and p["wrap"] != "repeat":
                e.add(o.string("wrap_mode", p["wrap"]))
            if p.get("raw"):
                e.add(o.boolean("raw", True))
            g = p.get("gamma")
            if g is not None and not p.get("raw"):
                if g == 1.0:
                    e.add(o.boolean("raw", True))           # gamma 1 is linear: both versions read raw
                elif abs(g - 2.2) > 1e-6 and not o.v3:
                    e.add(o.float("gamma", g))
                else:
                    self.w.warn("approximated-texture", f"texture {tex.name!r}: gamma {g} read as sRGB")
            if m:
                self.uv(e, *texf.canonical_uv_transform_to_mitsuba(su, sv, du, dv))
        elif tex.kind == "checkerboard":
            e = o.obj("texture", "checkerboard", tid)
            self.color(e, "color0", p.get("tex2"), 0.4)
            self.color(e, "color1", p.get("tex1"), 0.2)
            if not m:
                su = sv = texf.MITSUBA_CHECKS_PER_UNIT
                du = dv = 0.0
            self.uv(e, *texf.canonical_checkerboard_to_mitsuba(su, sv, du, dv))
        elif tex.kind == "scale" and not o.v3:
            e = o.obj("texture", "scale", tid)
            inner, factor = self.w.constant_of(p.get("tex", 1.0)), self.w.constant_of(p.get("scale", 1.0))
            if not isinstance(inner, TextureRef) and isinstance(factor, TextureRef):
                inner, factor = factor, inner      # tex x scale commutes; 0.x scales one nested texture
            if isinstance(inner, TextureRef):
                e.add(o.ref(self.w.tex_ids.get(inner.name, inner.name)))
            if isinstance(factor, TextureRef) or (isinstance(factor, tuple) and max(factor) != min(factor)):
                self.w.warn("approximated-texture", f"texture {tex.name!r}: Mitsuba 0.6 scales by a float; "
                            "a texture or colour factor written as 1" if isinstance(factor, TextureRef) else
                            f"texture {tex.name!r}: colour factor written as its mean")
                factor = 1.0 if isinstance(factor, TextureRef) else float(np.mean(factor))
            self.scalar(e, "scale", factor[0] if isinstance(factor, tuple) else factor, 1.0)
        elif tex.kind == "vertex_color":
            # the mesh's colours, written as float r, g, b in its PLY/.serialized (Mitsuba 3 reads them
            # as the vertex_color attribute; 0.x's vertexcolors texture reads the same data)
            if o.v3:
                e = o.obj("texture", "mesh_attribute", tid)
                e.add(o.prop("string", "name", "vertex_color"))
            else:
                e = o.obj("texture", "vertexcolors", tid)
        elif tex.source is not None and tex.source.format.startswith("mitsuba") and tex.kind == "passthrough":
            e = record_element(o, tex.source)
            e.attrs["id"] = tid
            if tex.source.type == "mesh_attribute":
                self.w.warn("unsupported-feature", f"texture {tex.name!r} reads a mesh attribute that the "
                            "written meshes do not carry (only vertex_color/face_color are kept)")
        else:
            return None
        return e

    def uv(self, e, su, sv, du, dv):
        if su == 1 and sv == 1 and du == 0 and dv == 0:
            return
        if self.out.v3:
            m = np.eye(4)
            m[0, 0], m[1, 1], m[0, 3], m[1, 3] = su, sv, du, dv
            e.add(self.out.transform("to_uv", m))
        else:
            for n, v, d in (("uoffset", du, 0.0), ("voffset", dv, 0.0), ("uscale", su, 1.0), ("vscale", sv, 1.0)):
                if v != d:
                    e.add(self.out.float(n, v))


__all__ = ["TextureWriter"]
