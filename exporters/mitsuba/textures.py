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

    def aliases(self) -> dict:
        """Scale textures written as the texture they scale: a factor of 1 (exact; e.g. LuxRender's
        ``Kd-scale`` constant 1 around every image), and for Mitsuba 3, which has no scale texture,
        any constant factor (dropped, warned).  {name: the name written in its place}."""
        s, out = self.w.scene, {}
        other_use = set()         # textures read elsewhere than as a bump height the bumpmap folds
        for m in s.materials.values():
            for k, v in m.params.items():
                if isinstance(v, TextureRef) and not (m.kind == "bump" and k == "height" and
                                                      self.w.mw.bump_scale_fold(v) is not None):
                    other_use.add(v.name)
        for t in s.textures.values():
            other_use.update(v.name for v in t.params.values() if isinstance(v, TextureRef))
        for light in list(s.lights) + [o.emission for o in s.objects if o.emission is not None]:
            if isinstance(light.color, TextureRef):
                other_use.add(light.color.name)
        if s.world is not None and isinstance(s.world.color, TextureRef):
            other_use.add(s.world.color.name)
        for name in sorted(s.textures):
            t = s.textures[name]
            if t.kind != "scale":
                continue
            a, b = self.w.constant_of(t.params.get("tex", 1.0)), self.w.constant_of(t.params.get("scale", 1.0))
            if not isinstance(a, TextureRef):
                a, b = b, a                      # tex x scale commutes
            if not isinstance(a, TextureRef) or isinstance(b, TextureRef) or a.name not in s.textures:
                continue
            one = bool(np.allclose(np.asarray(b, float), 1.0, rtol=0, atol=1e-12)) \
                if isinstance(b, (int, float, tuple)) else False
            if not one and name not in other_use:
                pass                             # only bump heights read it: their bumpmap scales
            elif not one and not self.out.v3:
                continue                         # 0.6 writes its scale texture
            elif not one:
                self.w.warn("approximated-texture", f"texture {name!r}: scale factor {b} dropped (Mitsuba 3 "
                            f"has no scale texture); {a.name!r} written in its place")
            out[name] = a.name
        for name in list(out):                  # chains: the last texture that is written
            seen = {name}
            while out[name] in out and out[name] not in seen:
                seen.add(out[name])
                out[name] = out[out[name]]
        return out

    def texture(self, tex, tid: str) -> E | None:
        o, p = self.out, tex.params
        m = tex.mapping or {}
        su, sv = m.get("uscale", 1.0), m.get("vscale", 1.0)
        du, dv = m.get("udelta", 0.0), m.get("vdelta", 0.0)
        if tex.kind == "image":
            e = o.obj("texture", "bitmap", tid)
            channel = p.get("channel")
            one = None
            if channel not in (None, "rgb", "default"):
                # Mitsuba 3's bitmap has no channel choice (a float lookup reads the RGB's
                # luminance) and 0.6's `channel` does not load through Mitsuba 3's upgrade: the
                # channel as its own grey image, linear values as LuxCore reads them (alpha as
                # stored, colour channels decoded with the image's gamma; sRGB taken as 2.2)
                gamma = p.get("gamma")
                one = self.w.assets.channel_image(p.get("filename", ""), channel,
                                                  2.2 if gamma is None else float(gamma))
                if one is None:
                    self.w.warn("approximated-texture", f"texture {tex.name!r}: image channel {channel!r} "
                                "not selectable in Mitsuba; the image's RGB (as luminance where a float is "
                                "read) used")
            e.add(o.string("filename", one or self.w.texture_file(p.get("filename", ""))))
            if p.get("filter") and p["filter"] != "bilinear":
                e.add(o.string("filter_type", p["filter"]))
            if p.get("wrap") and p["wrap"] != "repeat":
                e.add(o.string("wrap_mode", p["wrap"]))
            if p.get("raw") or one:
                e.add(o.boolean("raw", True))
            g = p.get("gamma")
            if g is not None and not p.get("raw") and not one:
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
