"""Canonical materials and textures -> LuxCore ``scene.materials.*`` / ``scene.textures.*``."""
from __future__ import annotations

import os

from ...core.formulas import roughness as rough_f
from ...core.formulas import textures as tex_f
from ...core.material_forms import additive_lobes, additive_warning, pbrt3_additive  # noqa: F401  (re-exported: shared with Mitsuba and the Blender view)
from ...core.scene import MATERIAL_PARAMS, Material, TextureRef
from ...importers.luxcore import materials as rmat
from ...importers.luxcore import textures as rtex
from ...importers.luxcore.names import PRESET_TO_LUX_METAL, lux_preset
from .values import Sink, blackbody_textures, color, fmt_float, nums

#: canonical kind -> LuxCore type written when the source type does not apply
KIND_TO_TYPE = {"diffuse": "matte", "dielectric": "glass", "thin_dielectric": "archglass",
                "rough_dielectric": "roughglass", "conductor": "metal2", "coated_diffuse": "glossy2",
                "diffuse_transmission": "mattetranslucent", "mix": "mix", "interface": "null",
                "two_sided": "twosided", "principled": "disney", "coated_conductor": "metal2",
                "measured": "matte", "mask": "mix"}
#: LuxCore default of canonical params, per type (where the canonical default differs)
LUX_DEFAULTS = {
    "glass": {"int_ior": 1.5, "ext_ior": 1.0}, "archglass": {"int_ior": 1.5, "ext_ior": 1.0},
    "roughglass": {"int_ior": 1.5, "ext_ior": 1.0, "alpha_u": 0.1, "alpha_v": 0.1},
    "glossy2": {"specular_reflectance": 0.5, "alpha_u": 0.1, "alpha_v": 0.1},
    "metal2": {"alpha_u": 0.1, "alpha_v": 0.1},
    # LuxCore's matte kd defaults to 0.75, not 0.5 (measured: a matte plane without kd under a
    # constantinfinite of 1 renders 0.7475; with kd 0.5, 0.5004): Mitsuba's implied 0.5 walls of
    # veach-mis rendered 1.5x too bright (LuxCore 22.73 -> 25.74 dB with kd written)
    # roughmatte the same (measured: 0.5154 without kd, 0.5145 with kd 0.75)
    "matte": {"reflectance": (0.75, 0.75, 0.75)}, "roughmatte": {"reflectance": (0.75, 0.75, 0.75)},
    "mattetranslucent": {"reflectance": 0.5, "transmittance": 0.5},
    "roughmattetranslucent": {"reflectance": 0.5, "transmittance": 0.5},
    "mirror": {}, "mix": {"weight": 0.5}, "disney": {},
}
EMISSION_KEYS = {"power": "emission.power", "efficacy": "emission.efficiency", "spread_angle": "emission.theta"}


def lux_type(mat) -> str:
    src = mat.source
    if src is not None and src.format == "luxcore" and src.type in rmat.SIMPLE \
            and rmat.SIMPLE[src.type][0] == mat.kind:
        if mat.kind != "conductor" or (src.type == "mirror") == (mat.params.get("preset") == "none"):
            return src.type
    if mat.kind == "conductor" and mat.params.get("preset") == "none":
        return "mirror"
    return KIND_TO_TYPE.get(mat.kind, "matte")


def write_material(sink: Sink, scene, mat, out_name: str, report, emission=None, media=("", ""),
                   extra=None) -> None:
    """Write ``mat`` (flattening bump / normal-map wrappers) under ``out_name``."""
    prefix = f"scene.materials.{out_name}."
    wrappers = []
    while mat.kind in ("bump", "normal_map") and mat.children and mat.children[0] in scene.materials:
        wrappers.append(mat)
        mat = scene.materials[mat.children[0]]
    for w in wrappers:
        if w.kind == "bump" and "height" in w.params:
            sink.set(prefix + "bumptex", color(w.params["height"], sink, out_name + "_bump", "unbounded"))
        if w.kind == "normal_map" and "normal" in w.params:
            sink.set(prefix + "normaltex", color(w.params["normal"], sink, out_name + "_normal", "unbounded"))
    src = mat.source if (mat.source is not None and mat.source.format == "luxcore") else None
    smooth = near_smooth_dielectric(mat, "luxcore")
    if smooth is not None:
        report.warn("approximated-material", f"{mat.name!r}: rough dielectric of alpha <= {SMOOTH_ALPHA:g} "
                    "written as LuxCore glass (its roughglass renders such a lobe dark)")
        mat = smooth
    grey = _grey_specular_factor(mat)
    if grey is not None and not wrappers and emission is None and not any(media) and lux_type(mat) == "metal2":
        _scaled_conductor(sink, scene, mat, grey, out_name, report)
        return
    additive = pbrt3_additive(mat)
    if additive is not None and not wrappers and emission is None and not any(media):
        _pbrt3_additive_mix(sink, scene, mat, additive, out_name, report, "LuxCore")
        return
    if mat.kind == "passthrough":
        if src is None:
            report.warn("unsupported-feature", f"material {mat.name!r} (pass-through from "
                        f"{mat.source.format if mat.source else 'nowhere'}) written as matte")
            sink.set(prefix + "type", '"matte"')
        else:
            sink.set(prefix + "type", '"' + src.type + '"')
            for k, p in src.params.items():
                if k in rmat.OTHER_CHILD_KEYS:
                    sink.set(prefix + k, '"' + sink.name("material", p.value[0]) + '"')
                else:
                    sink.raw(prefix + k, p)
    else:
        _canonical(sink, scene, mat, prefix, out_name, report)
        if src is not None:
            for k, p in src.params.items():
                if k != "fresnel":
                    sink.raw(prefix + k, p)
    if emission is not None:
        _emission(sink, emission, prefix, out_name)
    if media[0]:
        sink.set(prefix + "volume.interior", '"' + sink.name("volume", media[0]) + '"')
    if media[1]:
        sink.set(prefix + "volume.exterior", '"' + sink.name("volume", media[1]) + '"')


#: a rough dielectric this smooth (alpha, a lobe of ~0.06 degrees) is written as plain glass
SMOOTH_ALPHA = 1e-3


def near_smooth_dielectric(mat, fmt: str):
    """A plain ``dielectric`` copy of a ``rough_dielectric`` from another format whose constant
    alphas are <= SMOOTH_ALPHA, else None.  Measured: matpreview (mitsuba 0.5)'s water sphere
    (Beckmann alpha 1e-4) as LuxCore roughglass renders 21.53 dB against Mitsuba 3 (64x48,
    LuxCore at 1024 spp, threads=1; mean x0.975), as glass 27.81 (x1.006); roughglass at
    u 1e-3 and 1e-2 gives 21.62 and 21.49: LuxCore's roughglass, not the roughness mapping."""
    if mat.kind != "rough_dielectric" or (mat.source is not None and mat.source.format == fmt):
        return None
    au, av = mat.params.get("alpha_u", 0.1), mat.params.get("alpha_v", mat.params.get("alpha_u", 0.1))
    if isinstance(au, TextureRef) or isinstance(av, TextureRef) or max(float(au), float(av)) > SMOOTH_ALPHA:
        return None
    p = {k: v for k, v in mat.params.items() if k not in ("alpha_u", "alpha_v", "distribution")}
    return Material(mat.name, "dielectric", p, list(mat.children), mat.source)


def _grey_specular_factor(mat):
    """A conductor's constant grey ``specular_reflectance`` s < 1 (Mitsuba's factor on the
    Fresnel term), else None."""
    if mat.kind != "conductor":
        return None
    sr = mat.params.get("specular_reflectance")
    if sr is None or isinstance(sr, TextureRef):
        return None
    rgb = (float(sr),) * 3 if isinstance(sr, (int, float)) else tuple(float(x) for x in sr)
    if max(rgb) - min(rgb) > 1e-9 or not 0.0 <= rgb[0] < 1.0 - 1e-12:
        return None
    return rgb[0]


def _scaled_conductor(sink, scene, mat, s, out_name, report):
    """s x conductor, exactly: LuxCore ``mix`` (``(1 - amount) material1 + amount material2``,
    LuxCore SDL reference "mix") of the plain metal2 and a black matte (kd 0 reflects nothing),
    amount 1 - s.  Folding s into n/k kept only the normal-incidence reflectance (grazing still
    tends to 1): veach-mis's plates (s 0.3, seen at grazing angles) rendered x1.45 too bright
    (LuxCore 25.7 -> 27.2 dB against Mitsuba 3 at 64x36/256 spp, mean x1.049 -> x1.012)."""
    plain = Material(mat.name, mat.kind, {k: v for k, v in mat.params.items() if k != "specular_reflectance"},
                     list(mat.children), mat.source)
    metal, black = sink.name("material", out_name + "_conductor"), sink.name("material", out_name + "_black")
    write_material(sink, scene, plain, metal, report)
    sink.set(f"scene.materials.{black}.type", '"matte"')
    sink.set(f"scene.materials.{black}.kd", "0 0 0")
    prefix = f"scene.materials.{out_name}."
    sink.set(prefix + "type", '"mix"')
    sink.set(prefix + "material1", '"' + metal + '"')
    sink.set(prefix + "material2", '"' + black + '"')
    sink.set(prefix + "amount", fmt_float(1.0 - s))


def _pbrt3_additive_mix(sink, scene, mat, additive, out_name, report, target):
    """pbrt-v3 plastic / uber (Lambert + dielectric microfacet lobe, added) as LuxCore ``mix``
    ``(1 - a) matte(kd') + a metal2(n, k 0)`` (formulas.fresnel.pbrt3_additive_as_mix).  As
    glossy2 (a coating: the Ashikhmin-Shirley diffuse darkens grazing views, and no total
    reflection) killeroo-simple's kangaroos rendered 0.55-0.9x blockwise (LuxCore 512 spp
    against rs_pbrt 1024 spp, 128 px: 31.82 dB; as this mix 36.83, every block x0.98-1.02);
    rs_pbrt's ``uber`` (the unswapped Fresnel) is 0.65-0.95x of its plastic there."""
    a, _, n, exact = additive
    lambert, spec = additive_lobes(mat, additive, False)
    warn_additive(report, mat, n, exact, target)
    if a == 0.0:
        write_material(sink, scene, lambert, out_name, report)
        return
    names = sink.name("material", out_name + "_lambert"), sink.name("material", out_name + "_specular")
    write_material(sink, scene, lambert, names[0], report)
    write_material(sink, scene, spec, names[1], report)
    prefix = f"scene.materials.{out_name}."
    sink.set(prefix + "type", '"mix"')
    sink.set(prefix + "material1", '"' + names[0] + '"')
    sink.set(prefix + "material2", '"' + names[1] + '"')
    sink.set(prefix + "amount", fmt_float(a))


def warn_additive(report, mat, n, exact, target):
    """The approximated-material warning of a pbrt-v3 plastic/uber written as a Lux mix of matte
    and metal2 (core.material_forms.additive_warning: nothing for index 1)."""
    msg = additive_warning(mat, n, exact, target, "matte and metal2")
    if msg:
        report.warn("approximated-material", msg)


def _canonical(sink, scene, mat, prefix, out_name, report):
    t = lux_type(mat)
    p = dict(mat.params)
    sink.set(prefix + "type", '"' + t + '"')
    if mat.kind in ("coated_conductor", "measured"):
        report.warn("approximated-material", f"{mat.kind} {mat.name!r} written as LuxCore {t}")
    if mat.kind == "principled":
        report.warn("approximated-material", f"principled {mat.name!r} written as LuxCore disney")
    if mat.kind == "mask":
        null = out_name + "_null"
        sink.set(f"scene.materials.{null}.type", '"null"')
        sink.set(prefix + "amount", color(p.get("opacity", 1.0), sink, out_name))
        sink.set(prefix + "material1", '"' + null + '"')
        if mat.children:
            sink.set(prefix + "material2", '"' + sink.name("material", mat.children[0]) + '"')
        return
    # canonical defaults that LuxCore does not share are written explicitly
    lux_def = LUX_DEFAULTS.get(t, {})
    for name, cdef in MATERIAL_PARAMS.get(mat.kind, {}).items():
        if name not in p and cdef is not None and name in lux_def and lux_def[name] != cdef:
            p[name] = cdef
    if t == "glossy2" and _coat_from_recorded_ks(mat):
        # the coat the reader derived from the recorded ks (its F0): the record writes ks back
        p.pop("int_ior", None)
        p.pop("specular_reflectance", None)
    keymap = {}
    for key, canon in rmat.SIMPLE.get(t, ("", {}, {}))[1].items():
        keymap.setdefault(canon, key)
    for canon, key in keymap.items():
        if canon in p:
            sink.set(prefix + key, color(p[canon], sink, f"{out_name}_{key}"))
    if t in rmat.ROUGH:
        au, av = p.get("alpha_u", 0.0), p.get("alpha_v", p.get("alpha_u", 0.0))
        if not isinstance(au, TextureRef) and not isinstance(av, TextureRef):
            if p.get("distribution", "beckmann") == "beckmann":
                # Schlick's distribution is GGX: the GGX alpha with the Beckmann lobe's median cone
                au, av = rough_f.beckmann_to_ggx_alpha(au), rough_f.beckmann_to_ggx_alpha(av)
            au, av = rough_f.alpha_to_lux_roughness(au, av)
            if p.get("distribution", "beckmann") != "ggx" and max(au, av) > 0:
                report.warn("approximated-material", f"{mat.name!r}: {p.get('distribution', 'beckmann')} "
                            "roughness written as LuxCore's Schlick (GGX) distribution"
                            + (" (alpha x0.833, formulas.roughness.beckmann_to_ggx_alpha)"
                               if p.get("distribution", "beckmann") == "beckmann" else ""))
        sink.set(prefix + "uroughness", color(au, sink, out_name))
        sink.set(prefix + "vroughness", color(av, sink, out_name))
    if t == "metal2":
        _metal2(sink, scene, mat, p, prefix, out_name, report)
    kids = {"mix": ("material1", "material2"), "twosided": ("frontmaterial", "backmaterial")}.get(t, ())
    children = list(mat.children)
    if t == "twosided" and len(children) == 1:
        # one child: the same BSDF on both sides (Mitsuba twosided); LuxCore needs backmaterial
        # (without it: "Reference to an undefined NamedObject name: back")
        children.append(children[0])
    for key, child in zip(kids, children):
        sink.set(prefix + key, '"' + sink.name("material", child) + '"')
    if t == "glossy2" and "coat_albedo" in p:
        sink.set(prefix + "ka", color(p["coat_albedo"], sink, out_name))


def _coat_from_recorded_ks(mat) -> bool:
    """A LuxCore glossy2 read without a positive ``index`` whose canonical coat is still the
    one its recorded ``ks`` (default 0.5) gives (importers/luxcore/materials.py _glossy2_coat)."""
    src = mat.source
    if src is None or src.format != "luxcore" or src.type != "glossy2":
        return False
    def number(key, default):
        if key not in src.params:
            return default
        vals = src.params[key].value
        try:
            nums = tuple(float(v) for v in vals)
        except (TypeError, ValueError):
            return None         # a texture name
        return nums[0] if len(nums) == 1 else nums
    index = number("index", 0.0)
    if not isinstance(index, float) or index > 0.0:
        return False
    ks = number("ks", rmat.GLOSSY2_KS)
    return ks is not None and rmat.coat_from_ks_matches(mat.params, ks)


def _metal2(sink, scene, mat, p, prefix, out_name, report):
    preset = lux_preset(p) or p.get("preset")
    src = mat.source
    fres_name = src.params["fresnel"].value[0] if src is not None and "fresnel" in src.params else \
        out_name + "_fresnel"
    if preset:
        lux = PRESET_TO_LUX_METAL.get(preset)
        if lux is not None:
            sink.extra_textures.append((fres_name, {"type": '"fresnelpreset"', "name": '"' + lux + '"'}))
            sink.set(prefix + "fresnel", '"' + fres_name + '"')
            return
        if "eta" not in p:
            from ...core.formulas import spectra
            try:
                p["eta"], p["k"] = spectra.conductor_preset(preset)   # tabulated: .nk below
            except KeyError:
                report.warn("approximated-material", f"{mat.name!r}: conductor preset {preset!r} unknown; "
                            "written as LuxCore metal2 defaults")
                return
    eta, k = p.get("eta", 0.5), p.get("k", 0.5)
    if isinstance(eta, TextureRef):
        t = scene.textures.get(eta.name)
        src_t = t.source.type if (t is not None and t.source is not None) else ""
        if t is not None and t.kind == "passthrough" and src_t.startswith("fresnel"):
            sink.set(prefix + "fresnel", '"' + sink.name("texture", eta.name) + '"')
            return
    from ...core.scene import Spectrum
    tint = _specular_tint(mat, p, report)
    if tint is not None:
        eta, k = _tinted_eta_k(eta, k, tint)
    if isinstance(eta, Spectrum) and isinstance(k, Spectrum):
        # spectral eta/k: exact as a luxpop .nk file read by fresnelluxpop (LuxCore SDL
        # reference, "fresnelluxpop": file); RGB n/k only when it cannot be written
        path = None
        if sink.out_dir is not None:
            import os
            from ...importers.luxrender import nk
            path = nk.write_conductor_nk(os.path.join(sink.out_dir, sink.stem + "-nk"), out_name, eta, k,
                                         f"conductor {mat.name}")
        if path is not None:
            if sink.written is not None:
                sink.written.append(path)
            rel = os.path.relpath(path, sink.out_dir).replace(os.sep, "/")
            sink.extra_textures.append((fres_name, {"type": '"fresnelluxpop"', "file": '"' + rel + '"'}))
            sink.set(prefix + "fresnel", '"' + fres_name + '"')
            return
        from ...core.formulas import spectra
        report.warn("approximated-material", f"{mat.name!r}: spectral eta/k written as LuxCore RGB n/k")
        eta, k = spectra.conductor_rgb(eta, k)
    if tint is None:
        back = _source_nk_of_fit(mat, eta, k)
        if back is not None:            # LuxCore's own pair, rendered by LuxCore's own curve
            for key, v in zip(("n", "k"), back):
                if v is not None:
                    sink.set(prefix + key, color(v, sink, out_name + "_" + key, "unbounded"))
            return
    sink.set(prefix + "n", color(eta, sink, out_name + "_n", "unbounded"))
    sink.set(prefix + "k", color(k, sink, out_name + "_k", "unbounded"))


def _source_nk_of_fit(mat, eta, k):
    """A LuxCore metal2's own n/k (None where the source left LuxCore's default 0.5) when the
    canonical eta/k are still the reader's fit of them (formulas.lux_fresnel.exact_eta_k_for_lux,
    importers/luxcore/materials.py): LuxCore renders its own pair with its own Fresnel curve,
    exactly, where the fitted pair follows another LuxCore curve (luxcore alloy -> LuxCore
    35.34 dB with the fit written, 36.37 with the source's defaults; floor 36.41).  None when
    the material is not such a metal2 or its eta/k were changed (in Blender, say)."""
    import numpy as np
    from ...core.formulas import lux_fresnel
    src = mat.source
    if src is None or src.format != "luxcore" or src.type != "metal2" or isinstance(eta, TextureRef) \
            or isinstance(k, TextureRef):
        return None

    def own(key):
        if key not in src.params:
            return None
        vals = [float(x) for x in src.params[key].value]
        return vals[0] if len(vals) == 1 else tuple(vals)
    try:
        n0, k0 = own("n"), own("k")
        fit_e, fit_k, _, _ = lux_fresnel.exact_eta_k_for_lux(0.5 if n0 is None else n0, 0.5 if k0 is None else k0)
        same = np.allclose(np.broadcast_to(fit_e, np.broadcast(fit_e, eta).shape), eta, rtol=1e-9, atol=1e-12) \
            and np.allclose(np.broadcast_to(fit_k, np.broadcast(fit_k, k).shape), k, rtol=1e-9, atol=1e-12)
    except (TypeError, ValueError):
        return None
    return (n0, k0) if same else None


def _specular_tint(mat, p, report):
    """A conductor's ``specular_reflectance`` (Mitsuba's factor on the Fresnel term) as an RGB
    tuple, or None when absent or 1. metal2 has no such factor; dropping it made veach-mis's
    plates (0.3) 1.58x too bright (LuxCore 18.5 dB at 64x36, 256 spp; 21.3 against the source
    without the factor). A texture is dropped with a warning."""
    sr = p.get("specular_reflectance")
    if sr is None or isinstance(sr, TextureRef):
        if sr is not None:
            report.warn("unsupported-parameter", f"{mat.name!r}: conductor specular_reflectance texture "
                        "dropped (LuxCore metal2 has no such factor)")
        return None
    rgb = (float(sr),) * 3 if isinstance(sr, (int, float)) else tuple(float(x) for x in sr)
    if all(abs(x - 1.0) < 1e-12 for x in rgb):
        return None
    report.warn("approximated-material", f"{mat.name!r}: conductor specular_reflectance folded into "
                "LuxCore n/k (same normal-incidence reflectance; grazing reflectance still tends to 1)")
    return rgb


def _tinted_eta_k(eta, k, tint):
    """eta/k whose normal-incidence reflectance is ``tint`` x that of ``eta``/``k``, with the same
    Gulbrandsen edge tint (formulas.fresnel: eta_k_to_gulbrandsen / gulbrandsen_to_eta_k)."""
    import numpy as np
    from ...core.formulas import fresnel, spectra
    from ...core.scene import Spectrum
    if isinstance(eta, TextureRef) or isinstance(k, TextureRef) or \
            isinstance(eta, Spectrum) != isinstance(k, Spectrum):
        return eta, k
    if isinstance(eta, Spectrum):
        eta, k = spectra.conductor_rgb(eta, k)
    rgb = lambda v: np.broadcast_to(np.asarray(v, dtype=np.float64), (3,))  # noqa: E731
    r, g = fresnel.eta_k_to_gulbrandsen(rgb(eta), rgb(k))
    n2, k2 = fresnel.gulbrandsen_to_eta_k(np.asarray(r) * np.asarray(tint), g)
    return tuple(float(x) for x in n2), tuple(float(x) for x in k2)


def _emission(sink, light, prefix, out_name):
    sink.set(prefix + "emission", color(light.color, sink, out_name + "_emission", "emission"))
    gain = light.params.get("gain")
    if light.scale != 1.0 or gain is not None:
        g = gain if gain is not None else 1.0
        gt = (g, g, g) if isinstance(g, float) else tuple(g)
        sink.set(prefix + "emission.gain", nums(tuple(x * light.scale for x in gt)))
    for canon, key in EMISSION_KEYS.items():
        if canon in light.params:
            sink.set(prefix + key, fmt_float(light.params[canon]))
    if light.source is not None and light.source.format == "luxcore":
        for k, prm in light.source.params.items():
            sink.raw(prefix + k, prm)
    else:
        # the other renderers always sample area lights; LuxCore's AUTO leaves some out (the
        # tessellated light sphere of pbrt's killeroo-simple: 99% of pixels black, 8.3 dB;
        # 21.4 dB with ENABLED, pbrt helper's measurement)
        sink.set(prefix + "emission.directlightsampling.type", '"ENABLED"')


# --- textures -----------------------------------------------------------------------

KIND_TO_TEX = {"image": "imagemap", "scale": "scale", "mix": "mix", "checkerboard": "checkerboard2d",
               "fbm": "fbm", "wrinkled": "wrinkled", "windy": "windy", "marble": "marble", "dots": "dots",
               "brick": "brick", "uv": "uv", "vertex_color": "hitpointcolor"}


def tex_type(t) -> str:
    src = t.source
    if src is not None and src.format == "luxcore" and src.type in rtex.KINDS \
            and rtex.KINDS[src.type][0] == t.kind:
        return src.type
    if t.kind == "constant":
        from ...core.scene import Blackbody
        if isinstance(t.params.get("value"), Blackbody):
            return "blackbody"
        return "constfloat1" if t.value_type == "float" else "constfloat3"
    if t.kind == "checkerboard" and t.params.get("dimension") == 3.0:
        return "checkerboard3d"
    return KIND_TO_TEX.get(t.kind, "")


def write_texture(sink: Sink, t, assets, report) -> None:
    name = sink.name("texture", t.name)
    prefix = f"scene.textures.{name}."
    src = t.source if (t.source is not None and t.source.format == "luxcore") else None
    if t.kind == "passthrough":
        if src is None:
            report.warn("unsupported-feature", f"texture {t.name!r} (pass-through) written as a constant 0.5")
            sink.set(prefix + "type", '"constfloat1"')
            sink.set(prefix + "value", "0.5")
            return
        sink.set(prefix + "type", '"' + src.type + '"')
        _mapping(sink, prefix, t.mapping)
        for k, p in src.params.items():
            sink.raw(prefix + k, p)
        return
    ttype = tex_type(t)
    if not ttype:
        report.warn("approximated-texture", f"texture {t.name!r} ({t.kind}) written as a constant 0.5")
        sink.set(prefix + "type", '"constfloat1"')
        sink.set(prefix + "value", "0.5")
        return
    if ttype == "blackbody":
        for tname, props in blackbody_textures(name, t.params["value"]):
            for k, v in props.items():
                sink.set(f"scene.textures.{tname}.{k}", v)
        return
    sink.set(prefix + "type", '"' + ttype + '"')
    p = dict(t.params)
    if ttype == "imagemap":
        sink.set(prefix + "file", '"' + assets.reference(p.get("filename", "")) + '"')
    keymap = {}
    for key, canon in rtex.KINDS.get(ttype, ("", "", {}))[2].items():
        keymap.setdefault(canon, key)
    for canon, key in keymap.items():
        if canon in p:
            v = p[canon]
            sink.set(prefix + key, '"' + v + '"' if isinstance(v, str) else color(v, sink, f"{name}_{key}"))
    m = t.mapping
    if ttype == "imagemap" and m.get("kind", "uv") == "uv":
        su, sv, du, dv = tex_f.canonical_image_mapping_to_luxcore(
            m.get("uscale", 1.0), m.get("vscale", 1.0), m.get("udelta", 0.0), m.get("vdelta", 0.0))
        m = dict(m, kind="uv", uscale=su, vscale=sv, udelta=du, vdelta=dv)
    _mapping(sink, prefix, m)
    if src is None:
        _texture_space(sink, prefix, t)
    if src is not None:
        for k, prm in src.params.items():
            sink.raw(prefix + k, prm)


def _texture_space(sink, prefix, t):
    """A 3-D procedural texture read from another format: LuxCore ``mapping.type`` (global /
    local / uv mapping3d) and ``mapping.transformation`` (texture point = M p, 16 numbers
    column-major) in LuxCore's world.  Without them LuxCore takes uvmapping3d at the identity
    (its default): a LuxRender fbm (global by default) would run over the uv square.  M is the
    source's (exporters/bake.py mapping3d: LuxRender ``coordinates``/``scale``/``rotate``/
    ``translate``, pbrt's texture space = its world) times the change of basis from LuxCore's world
    (Blender's) to the source's world (for "global" only)."""
    from ...core.formulas import frames
    from ...core.formulas import procedural as proc_f
    from ..bake import mapping3d
    import numpy as np
    if t.kind not in proc_f.KINDS or not proc_f.is_3d(t.kind, t.params):
        return
    space, m = mapping3d(t)
    if space == "global" and t.source is not None:
        try:
            m = np.asarray(m, dtype=np.float64) @ frames.world_from_blender(t.source.format) \
                @ frames.world_to_blender("luxcore")
        except Exception:
            pass
    sink.set(prefix + "mapping.type", '"' + {"global": "globalmapping3d", "local": "localmapping3d"}.get(
        space, "uvmapping3d") + '"')
    if not np.allclose(m, np.eye(4), atol=1e-12):
        sink.set(prefix + "mapping.transformation", nums(np.asarray(m, dtype=np.float64).T.ravel()))


def _mapping(sink, prefix, m):
    if m and m.get("kind", "uv") == "uv":
        if "uscale" in m or "vscale" in m:
            sink.set(prefix + "mapping.uvscale", nums((m.get("uscale", 1.0), m.get("vscale", 1.0))))
        if "udelta" in m or "vdelta" in m:
            sink.set(prefix + "mapping.uvdelta", nums((m.get("udelta", 0.0), m.get("vdelta", 0.0))))
        if "rotation" in m:
            sink.set(prefix + "mapping.rotation", fmt_float(m["rotation"]))
