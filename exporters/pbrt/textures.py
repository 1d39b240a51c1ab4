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
        pl.string("filename", w.asset(p.pop("filename", "")))
        enc = p.pop("encoding", None)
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
    return f"Texture {string(t.name)} {string(space)} {string(cls)}{pl.lines()}"
