"""What each target keeps, approximates or drops, per canonical kind (no ``bpy``).

``support(kind, target, category)`` answers "keep", "approximate" or "drop".
The Properties-editor panel shows it for the active material, light, object
and world, so a user sees before exporting what each target will do.  The
table states facts about each renderer's plugin list (pbrt-v3 and pbrt-v4
file-format pages, Mitsuba 0.6 and 3 plugin docs, LuxRender 1.x scene format,
LuxCore SDL reference, Blender Cycles manual); the writers' own warnings are
the final word for one scene.
"""
from __future__ import annotations

TARGETS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore", "cycles")

K, A, D = "keep", "approximate", "drop"

#: category -> kind -> one letter per target, in the order of ``TARGETS``.
_TABLE = {
    "material": {
        "diffuse":              "KKKKKKK",
        "dielectric":           "KKKKKKK",
        "thin_dielectric":      "AKKKKKA",   # pbrt-v3 has no thin glass; Cycles has no thin-walled glass
        "rough_dielectric":     "KKKKKKK",
        "conductor":            "KKKKAKK",   # LuxRender 1.x metal2 takes a fresnelcolor (R0 kept, not the
                                             # grazing tint); Cycles: Metallic BSDF, physical conductor
        "coated_diffuse":       "AKKKAAA",   # pbrt-v3 plastic, LuxRender glossy are not a dielectric coat
        "coated_conductor":     "AKKAKKA",   # Mitsuba 0.6 "coating"; Mitsuba 3 has no coating plugin
        "diffuse_transmission": "AKKKKKA",
        "mix":                  "KKKKKKK",
        "mask":                 "AKKKAKK",
        "bump":                 "KKKKKKK",
        "normal_map":           "DKDKAKK",
        "two_sided":            "KKKKKKK",
        "measured":             "KKAKDDD",
        "principled":           "KAAKAKK",   # pbrt-v3 "disney", LuxCore "disney", Mitsuba 3 "principled"
        "interface":            "KKKKKKA",
        "passthrough":          "DDDDDDD",   # only the writer of the source format keeps it
    },
    "light": {
        "point":       "KKKKKKK",
        "spot":        "KKKKKKK",
        "distant":     "KKKKKKK",
        "area":        "KKKKKKK",
        "sun":         "AAKAKKA",
        "goniometric": "KKDDKKA",
        "projection":  "KKDKKKA",
    },
    "world": {
        "constant": "KKKKKKK",
        "envmap":   "KKKKKKK",
        "sky":      "AAKKKKA",
        "sun_sky":  "AAKKKKA",
    },
    "texture": {
        "image":        "KKKKKKK",
        "constant":     "KKKKKKK",
        "checkerboard": "KKKKKKK",   # Mitsuba: 2D native, a 3D checkerboard is baked
        "scale":        "KKKAKKK",
        "mix":          "KKAAKKK",
        "fbm":          "KKAAKKA",
        "wrinkled":     "KKAAKKA",
        "windy":        "KKAAKKA",
        "marble":       "KKAAKKA",
        "dots":         "KKAAKKD",
        "uv":           "KDAAKKK",
        "bilerp":       "KKDDDDD",
        "brick":        "DDDDKKD",
        "vertex_color": "DDKKKKK",
    },
    "shape": {
        "mesh":        "KKKKKKK",
        "sphere":      "KKKKKAA",
        "disk":        "KKKKKAA",
        "cylinder":    "KKKKKAA",
        "rectangle":   "AAKKAAA",
        "cube":        "AAKKAAA",
        "cone":        "KKAAKAA",
        "paraboloid":  "KKAAKAA",
        "hyperboloid": "KKAAKAA",
        "curve":       "KKAAAAA",
        "loop_subdivision": "KKAAKAA",   # pbrt/LuxRender loopsubdiv; elsewhere pre-subdivided
    },
}
_WORD = {"K": K, "A": A, "D": D}

_MITSUBA = ("mitsuba-0.6", "mitsuba-3")
_BAKED = "baked to an image (exporters/bake.py)"
#: (category, kind) -> {target: how it is approximated or what replaces it}; the README shows these
_HOW = {
    ("texture", "checkerboard"): {t: "3D: " + _BAKED for t in _MITSUBA},
    ("texture", "scale"): {"mitsuba-0.6": "float factor (a colour factor as its mean)",
                           "mitsuba-3": "factor 1 exact, a bump height's in the bumpmap scale, another "
                                        "constant factor dropped; of procedural textures: " + _BAKED},
    ("texture", "mix"): {t: "of procedural/constant inputs: " + _BAKED + "; else 0.5" for t in _MITSUBA},
    **{("texture", k): {**{t: _BAKED for t in _MITSUBA}, "cycles": "Blender noise"}
       for k in ("fbm", "wrinkled", "windy", "marble")},
    ("texture", "dots"): {**{t: _BAKED for t in _MITSUBA}, "cycles": "mid grey"},
    ("texture", "uv"): {**{t: _BAKED for t in _MITSUBA}, "pbrt-v4": "written as pbrt-v3's uv class, "
                                                                    "which pbrt-v4 lacks"},
    ("texture", "bilerp"): {**{t: "0.5" for t in _MITSUBA}, "luxrender": "constant 0.5",
                            "luxcore": "constant 0.5", "cycles": "mid grey"},
    ("texture", "brick"): {"pbrt-v3": "constant", "pbrt-v4": "constant", "mitsuba-0.6": "0.5",
                           "mitsuba-3": "0.5", "cycles": "mid grey"},
    ("shape", "loop_subdivision"): {**{t: "pre-subdivided with pbrt's rules (core/shape_modifiers.py, "
                                           "warning subdivided-mesh)" for t in _MITSUBA + ("luxcore",)},
                                    "cycles": "shown refined (pbrt's rules), the control mesh kept for export"},
    ("texture", "vertex_color"): {"pbrt-v3": "constant", "pbrt-v4": "constant",
                                  "luxrender": "hitpointcolor (PLY red/green/blue)",
                                  "luxcore": "hitpointcolor (PLY red/green/blue)"},
}


def category_of(kind: str) -> str:
    """The first category that has ``kind`` (material before light, world, texture, shape)."""
    for cat, kinds in _TABLE.items():
        if kind in kinds:
            return cat
    raise KeyError(f"unknown canonical kind {kind!r}")


def support(kind: str, target: str, category: str = "", source_format: str = "") -> str:
    """"keep" | "approximate" | "drop" for ``kind`` written to ``target``.

    ``target`` is a name of ``TARGETS`` (``cycles`` is Blender's own shading).
    A pass-through element is kept only by a target of its own format family
    (``source_format`` given), dropped by every other.
    """
    if target not in TARGETS:
        raise KeyError(f"unknown target {target!r}")
    cat = category or category_of(kind)
    if kind == "passthrough" and source_format:
        return K if target.split("-")[0] == source_format.split("-")[0] else D
    row = _TABLE[cat].get(kind)
    if row is None:
        return D
    return _WORD[row[TARGETS.index(target)]]


def how(kind: str, target: str, category: str = "") -> str:
    """How ``target`` approximates ``kind`` (or what stands for a dropped one), "" when not noted."""
    return _HOW.get((category or category_of(kind), kind), {}).get(target, "")


def table(kind: str, category: str = "", source_format: str = "") -> list:
    """``[(target, verdict), ...]`` for every target, for the panel."""
    return [(t, support(kind, t, category, source_format)) for t in TARGETS]
