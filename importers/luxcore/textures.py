"""LuxCore ``scene.textures.*`` -> canonical textures.

Facts: LuxCore SDL reference manual v2, "Textures" and "Texture mapping"
(``uvmapping2d``: ``uvscale``, ``uvdelta``, ``rotation``).  LuxCore reads an image's first
row at v = 0, the reverse of Blender: ``formulas.textures.luxcore_image_mapping_to_canonical``.
"""
from __future__ import annotations

from ...core.formulas import textures as tex_f
from ...core.formulas import spectra
from ...core.scene import Blackbody, Texture
from . import common

#: LuxCore type -> (canonical kind, value type or None = colour, {key: canonical param})
KINDS = {
    "imagemap": ("image", None, {"gain": "scale", "gamma": "gamma", "channel": "channel",
                                 "wrap": "wrap"}),
    "constfloat1": ("constant", "float", {"value": "value"}),
    "constfloat3": ("constant", "color", {"value": "value"}),
    "scale": ("scale", None, {"texture1": "tex", "texture2": "scale"}),
    "mix": ("mix", None, {"amount": "amount", "texture1": "tex1", "texture2": "tex2"}),
    "checkerboard2d": ("checkerboard", None, {"texture1": "tex1", "texture2": "tex2"}),
    "checkerboard3d": ("checkerboard", None, {"texture1": "tex1", "texture2": "tex2"}),
    "fbm": ("fbm", "float", {"octaves": "octaves", "roughness": "roughness"}),
    "wrinkled": ("wrinkled", "float", {"octaves": "octaves", "roughness": "roughness"}),
    "windy": ("windy", "float", {}),
    "marble": ("marble", None, {"octaves": "octaves", "roughness": "roughness", "scale": "scale",
                                "variation": "variation"}),
    "dots": ("dots", None, {"inside": "inside", "outside": "outside"}),
    "brick": ("brick", None, {"bricktex": "tex1", "mortartex": "tex2", "brickmodtex": "brickmod",
                              "brickwidth": "brick_width", "brickheight": "brick_height",
                              "brickdepth": "brick_depth", "mortarsize": "mortar_size",
                              "brickbond": "brick_bond"}),
    "uv": ("uv", "color", {}),
    # the mesh's PLY vertex colours (red/green/blue; measured: floats raw, uchar / 255, linear)
    "hitpointcolor": ("vertex_color", "color", {}),
    "blackbody": ("constant", "color", {}),
}
STRING_PARAMS = {"channel", "wrap", "filter", "brick_bond"}


def read_textures(groups: dict, skip: set, scene, resolver, report) -> None:
    for name, props in groups.items():
        if name in skip:
            continue
        type_p = props.get("type")
        ttype = common.text(type_p) if type_p else "imagemap"     # LuxCore's default texture type
        loc = (type_p or next(iter(props.values()))).location
        used = {"type"}
        params, mapping = {}, {}
        if ttype in KINDS:
            kind, vtype, keymap = KINDS[ttype]
            for key, canon in keymap.items():
                if key in props:
                    params[canon] = common.text(props[key]) if canon in STRING_PARAMS else common.value(props[key])
                    used.add(key)
        else:
            kind, vtype = "passthrough", None
            if not ttype.startswith("fresnel"):
                report.warn("unsupported-plugin", f"LuxCore texture type {ttype!r} ({name!r}) kept as a "
                            "pass-through record", loc)
        if ttype in ("checkerboard2d", "checkerboard3d"):
            params["dimension"] = 2.0 if ttype.endswith("2d") else 3.0
        if ttype == "blackbody":
            t = common.number(props["temperature"]) if "temperature" in props else 6500.0
            norm = common.flag(props, "normalize")
            # LuxCore's blackbody texture is ~7.3e4 times the peak-normalised Planck the canonical
            # Blackbody is (formulas.spectra.luxcore_blackbody_scale, measured with pyluxcore)
            params["value"] = Blackbody(t, spectra.luxcore_blackbody_scale(t, norm) if t > 0 else 1.0)
            used.update(("temperature", "normalize"))
        if ttype == "imagemap":
            written = common.text(props["file"]) if "file" in props else ""
            used.add("file")
            path = resolver.resolve(written)
            if path is None:
                report.warn("missing-file", f"image {written!r} of texture {name!r} not found", props.get("file", type_p).location if props.get("file") else loc)
                path = written
            params["filename"] = path
            if "gamma" not in params:
                params["gamma"] = 2.2      # LuxCore imagemap default gamma
        if vtype is None:
            vtype = "float" if params.get("channel") in ("red", "green", "blue", "alpha", "mean",
                                                         "colored_mean") else "color"
        mt = common.text(props["mapping.type"]) if "mapping.type" in props else "uvmapping2d"
        if mt == "uvmapping2d":
            used.add("mapping.type")
            if "mapping.uvscale" in props:
                mapping["uscale"], mapping["vscale"] = common.vector(props["mapping.uvscale"], 2)
                used.add("mapping.uvscale")
            if "mapping.uvdelta" in props:
                mapping["udelta"], mapping["vdelta"] = common.vector(props["mapping.uvdelta"], 2)
                used.add("mapping.uvdelta")
            if "mapping.rotation" in props:
                mapping["rotation"] = common.number(props["mapping.rotation"])
                used.add("mapping.rotation")
            if kind == "image":     # LuxCore reads an image's first row at v = 0 (measured)
                su, sv, du, dv = tex_f.luxcore_image_mapping_to_canonical(
                    mapping.get("uscale", 1.0), mapping.get("vscale", 1.0),
                    mapping.get("udelta", 0.0), mapping.get("vdelta", 0.0))
                mapping.update(uscale=su, vscale=sv, udelta=du, vdelta=dv)
            if mapping:
                mapping["kind"] = "uv"
        scene.textures[name] = Texture(name, kind, params, vtype, mapping,
                                       common.record("scene.textures", ttype, props, skip=used, location=loc))
