"""LuxRender 1.x textures -> canonical textures.

Facts: LuxRender wiki "LuxRender Textures" (imagemap: filename, gamma 2.2, gain 1,
filtertype, wrap, channel; 2D mapping uv/spherical/cylindrical/planar with
uscale, vscale, udelta, vdelta; checkerboard ``dimension`` 2/3; scale, mix,
dots, fbm, wrinkled, windy, marble, brick, uv; blender_* procedurals, band,
harlequin, fresnel*, ... are kept as pass-through records).  The image v
reversal is ``formulas.textures.luxrender_image_mapping_to_canonical``.
"""
from __future__ import annotations

from ...core.formulas import textures as tex_f
from ...core.scene import Blackbody, Texture
from . import values as V

KINDS = {
    "imagemap": ("image", {"gain": "scale", "gamma": "gamma", "filtertype": "filter", "wrap": "wrap",
                           "channel": "channel"}),
    "constant": ("constant", {"value": "value"}),
    "scale": ("scale", {"tex1": "tex", "tex2": "scale"}),
    "mix": ("mix", {"tex1": "tex1", "tex2": "tex2", "amount": "amount"}),
    "checkerboard": ("checkerboard", {"tex1": "tex1", "tex2": "tex2", "dimension": "dimension"}),
    "dots": ("dots", {"inside": "inside", "outside": "outside"}),
    "fbm": ("fbm", {"octaves": "octaves", "roughness": "roughness"}),
    "wrinkled": ("wrinkled", {"octaves": "octaves", "roughness": "roughness"}),
    "windy": ("windy", {}),
    "marble": ("marble", {"octaves": "octaves", "roughness": "roughness", "scale": "scale",
                          "variation": "variation"}),
    "brick": ("brick", {"bricktex": "tex1", "mortartex": "tex2", "brickmodtex": "brickmod",
                        "brickwidth": "brick_width", "brickheight": "brick_height",
                        "brickdepth": "brick_depth", "mortarsize": "mortar_size", "brickbond": "brick_bond"}),
    "uv": ("uv", {}),
    # the mesh's PLY vertex colours (red/green/blue; ParseLXS measured: uchar / 255 raw, as LuxCore)
    "hitpointcolor": ("vertex_color", {}),
    "blackbody": ("constant", {}),
}
STRINGS = {"filter", "wrap", "channel", "brick_bond"}
MAPPING_KEYS = ("mapping", "uscale", "vscale", "udelta", "vdelta")


def make_texture(name, vtype, ttype, params, st, scene, resolve, report) -> None:
    used = {"type"}
    p, mapping = {}, {}
    if ttype in KINDS:
        kind, keymap = KINDS[ttype]
        for key, canon in keymap.items():
            if key in params:
                p[canon] = V.string(params, key) if canon in STRINGS else V.value(params[key])
                used.add(key)
    else:
        kind = "passthrough"
        report.warn("unsupported-plugin", f"LuxRender texture type {ttype!r} ({name!r}) kept as a "
                    "pass-through record", st.location)
    if ttype == "blackbody":
        p["value"] = Blackbody(V.number(params, "temperature", 6500.0))
        used.add("temperature")
    if ttype == "checkerboard" and "dimension" not in p:
        p["dimension"] = 2.0
    if ttype == "imagemap":
        written = V.string(params, "filename")
        used.add("filename")
        path = resolve(written)
        if path is None:
            report.warn("missing-file", f"image {written!r} of texture {name!r} not found", st.location)
            path = written
        p["filename"] = path
        p.setdefault("gamma", 2.2)
    if kind != "passthrough":
        mkind = V.string(params, "mapping", "uv")
        su, sv = V.number(params, "uscale", 1.0), V.number(params, "vscale", 1.0)
        du, dv = V.number(params, "udelta", 0.0), V.number(params, "vdelta", 0.0)
        has_uv = any(k in params for k in MAPPING_KEYS[1:])
        if mkind == "uv" and (has_uv or kind == "image"):
            if kind == "image":
                su, sv, du, dv = tex_f.luxrender_image_mapping_to_canonical(su, sv, du, dv)
            mapping = {"kind": "uv", "uscale": su, "vscale": sv, "udelta": du, "vdelta": dv}
            used.update(MAPPING_KEYS)
        elif mkind != "uv":
            mapping = {"kind": mkind}
            if has_uv:
                mapping.update({"uscale": su, "vscale": sv, "udelta": du, "vdelta": dv})
            used.update(MAPPING_KEYS)
    rec = V.record(st, ttype, params, used)
    if vtype not in ("float", "color"):      # e.g. "fresnel": the class is kept for LuxRender
        rec.directive = f"Texture.{vtype}"
    scene.textures[name] = Texture(name, kind, p, "float" if vtype == "float" else "color", mapping, rec)
