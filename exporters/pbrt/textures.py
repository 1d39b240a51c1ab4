"""Canonical textures -> pbrt ``Texture`` statements (v3 ``color`` / v4 ``spectrum`` space).

Facts (pbrt-v3/v4 texture pages): imagemap ``filename``, ``wrap``, ``filter``, v3 ``gamma``
(bool) / v4 ``encoding``, ``scale``, ``invert``; scale is v3 ``tex1 * tex2`` and v4
``tex * scale``; mix ``tex1``/``tex2``/``amount``; checkerboard ``dimension``; 2D
mappings ``uscale vscale udelta vdelta`` (defaults 1, 1, 0, 0).
"""
from __future__ import annotations

from .emit import ParamList, float_param, raw_param, spectrum_param, string

_CLASS = {"image": "imagemap"}
_PBRT_TEXTURES = {"imagemap", "constant", "checkerboard", "scale", "mix", "bilerp", "dots", "fbm", "wrinkled",
                  "windy", "marble", "uv", "directionmix", "ptex"}


def texture_statement(w, t) -> str:
    v4 = w.v4
    space = "float" if t.value_type == "float" else ("spectrum" if v4 else "color")
    pl = ParamList(w.version)
    p = dict(t.params)

    def val(name, v, default=None):
        if v is None or v == default:
            return
        if t.value_type == "float" and not isinstance(v, tuple):
            float_param(pl, name, v)
        else:
            spectrum_param(pl, name, v, w.report, f"texture {t.name!r} {name}", albedo=True)

    cls = _CLASS.get(t.kind, t.kind)
    if t.kind == "image":
        channel = p.pop("channel", None)
        one = None
        if channel not in (None, "rgb", "default"):
            # pbrt reads a float image as its luminance and a colour image as RGB: no channel
            # choice, so the channel as its own grey image of linear values (as LuxCore reads it)
            g = p.get("gamma")
            one = w.assets.channel_image(p.get("filename", ""), channel, 2.2 if g is None else float(g))
            if one is None:
                w.report.warn("approximated-texture", f"texture {t.name!r}: image channel {channel!r} not "
                                                      f"selectable in {w.version}; the image's "
                                                      f"{'luminance' if t.value_type == 'float' else 'RGB'} is used")
        pl.string("filename", one or w.asset(p.pop("filename", "")))
        p.pop("filename", None)
        enc = "linear" if one else p.pop("encoding", None)
        if one:
            p.pop("encoding", None)
        if enc is not None:
            if v4:
                pl.string("encoding", enc)
            else:
                pl.bool("gamma", enc.lower() == "srgb")
        if "wrap" in p:
            pl.string("wrap", p.pop("wrap"))
        if "filter" in p:
            f = p.pop("filter")
            if v4:
                pl.string("filter", f)
            elif f == "trilinear":
                pl.bool("trilinear", True)
        if "max_anisotropy" in p:
            pl.float("maxanisotropy", p.pop("max_anisotropy"))
        if "scale" in p:
            pl.float("scale", p.pop("scale"))
        if "invert" in p:
            pl.bool("invert", p.pop("invert"))
    elif t.kind == "scale":
        a, b = p.pop("tex", 1.0), p.pop("scale", 1.0)
        if v4:
            val("tex", a)
            float_param(pl, "scale", b) if b != 1.0 else None
        else:
            val("tex1", a)
            val("tex2", b)
    elif t.kind in ("mix", "checkerboard"):
        val("tex1", p.pop("tex1", None))
        val("tex2", p.pop("tex2", None))
        if "amount" in p:
            a = p.pop("amount")
            if a != 0.5:
                float_param(pl, "amount", a)
        if "dimension" in p:
            d = int(p.pop("dimension"))
            if d != 2:
                pl.int("dimension", d)
    elif t.kind == "passthrough" and t.source is not None and t.source.format.startswith("pbrt"):
        cls = t.source.type            # the reader keeps the texture class as the record's type
        for k, prm in t.source.params.items():
            if k not in ("mapping", "uscale", "vscale", "udelta", "vdelta"):
                raw_param(pl, k, prm)
        p = {}
    elif cls not in _PBRT_TEXTURES:
        w.report.warn("approximated-texture", f"texture {t.name!r} of kind {t.kind!r} has no pbrt class; "
                                              "written as a constant")
        cls = "constant"
        v = next((x for x in p.values() if isinstance(x, (tuple, float))), None)
        val("value", v if v is not None else (0.5 if t.value_type == "float" else (0.5, 0.5, 0.5)))
    else:
        for k in list(p):
            v = p.pop(k)
            if isinstance(v, str):
                pl.string(k, v)
            elif isinstance(v, bool):
                pl.bool(k, v)
            else:
                val(k, v)
    mp = t.mapping
    if mp.get("kind"):
        pl.string("mapping", mp["kind"])
    for k in ("uscale", "vscale", "udelta", "vdelta"):
        if k in mp and mp[k] != (1.0 if "scale" in k else 0.0):
            pl.float(k, mp[k])
    for k in ("v1", "v2"):
        if k in mp:
            pl.add("vector3", k, " ".join(f"{x:.9g}" for x in mp[k]))
    text = f"Texture {string(t.name)} {string(space)} {string(cls)}{pl.lines()}"
    ctm = _texture_space(w, t, cls)
    if ctm is None:
        return text
    from .emit import nums
    # pbrt-v3 keeps named textures in the graphics state, so an AttributeEnd would drop the
    # texture again (measured: rs_pbrt renders the bump flat): TransformBegin keeps only the CTM.
    # pbrt-v4 deprecates TransformBegin and keeps textures outside the graphics state.
    begin, end = ("AttributeBegin", "AttributeEnd") if v4 else ("TransformBegin", "TransformEnd")
    return f"{begin}\n    Transform [ {nums(ctm.T.ravel())} ]\n{text}\n{end}"


def _texture_space(w, t, cls):
    """The CTM to write around a 3-D texture so that pbrt's texture space is the source's:
    LuxCore ``globalmapping3d`` ``transformation`` M (texture point = M p_world,
    exporters/bake.py mapping3d) in the source's world frame; A = (pbrt world from Blender)
    (Blender from source world).

    pbrt-v4 maps a point by the inverse of the CTM (TextureMapping3D::Create:
    PointTransformMapping(Inverse(renderFromTexture))): CTM = A M^-1. pbrt-v3 hands the CTM to
    IdentityMapping3D as its worldToTexture unchanged (api.cpp MakeFloatTexture(name,
    curTransform[0], ...) -> CreateFBmFloatTexture(tex2world) -> IdentityMapping3D(tex2world);
    rs_pbrt 0.9.12 the same, src/core/api.rs / texture.rs): texture point = CTM p, so
    CTM = M A^-1. Measured, luxcore bump-proc (M = 20x + 40) -> pbrt-v3, 128x96, 64 spp: the
    v4 form in a v3 file (a 400x coarser noise) 22.38 dB aligned, mean x1.92 (the bump flat);
    the v3 form 24.86, x1.64 (floor 34.93).  None when the texture is 2-D, not procedural, or
    already at the identity."""
    import numpy as np
    from ...core.formulas import frames
    from ...core.formulas import procedural as proc
    if cls not in proc.KINDS or not proc.is_3d(t.kind, t.params):
        return None
    from ..bake import mapping3d
    kind, m = mapping3d(t)
    if kind != "global":
        w.report.warn("approximated-texture", f"texture {t.name!r}: {kind} 3-D mapping written as pbrt's "
                                              "world texture space")
        return None
    fmt = t.source.format if t.source is not None else "pbrt"
    try:
        src = frames.world_to_blender(fmt)
    except Exception:
        src = frames.world_to_blender("pbrt")
    a = frames.world_from_blender("pbrt") @ src
    m = np.asarray(m, dtype=np.float64)
    ctm = a @ np.linalg.inv(m) if w.v4 else m @ np.linalg.inv(a)
    return None if np.allclose(ctm, np.eye(4), atol=1e-12) else ctm
