"""LuxCore ``scene.materials.*`` -> canonical materials (plus emission, bump, media).

Facts: LuxCore SDL reference manual v2, "Materials" (keys and defaults per
type); roughness convention in ``core.formulas.roughness.lux_roughness_to_alpha``.
"""
from __future__ import annotations

import numpy as np

from ...core.formulas import fresnel as fresnel_f
from ...core.formulas import lux_fresnel
from ...core.formulas import roughness as rough_f
from ...core.scene import Light, Material, Spectrum, TextureRef
from ..luxrender import nk
from . import common
from .names import LUX_METAL_TO_PRESET

#: LuxCore type -> (canonical kind, {luxcore key: canonical param}, source defaults written explicitly)
SIMPLE = {
    # a matte without kd renders at LuxCore's 0.75, not the canonical 0.5 (measured with pyluxcore,
    # the writer's counterpart: exporters/luxcore/materials.py); roughmatte too (measured: without
    # kd 0.5154 under a constantinfinite of 1, with kd 0.75 0.5145, with kd 0.5 0.3434;
    # tests/test_lux_matte_default.py)
    "matte": ("diffuse", {"kd": "reflectance"}, {"reflectance": (0.75, 0.75, 0.75)}),
    "roughmatte": ("diffuse", {"kd": "reflectance"}, {"reflectance": (0.75, 0.75, 0.75)}),
    "mirror": ("conductor", {"kr": "specular_reflectance"}, {"preset": "none"}),
    "glass": ("dielectric", {"kr": "specular_reflectance", "kt": "specular_transmittance",
                             "interiorior": "int_ior", "exteriorior": "ext_ior",
                             "iorinside": "int_ior", "ioroutside": "ext_ior"},
              {"int_ior": 1.5, "ext_ior": 1.0}),
    "archglass": ("thin_dielectric", {"kr": "specular_reflectance", "kt": "specular_transmittance",
                                      "interiorior": "int_ior", "exteriorior": "ext_ior",
                                      "iorinside": "int_ior", "ioroutside": "ext_ior"},
                  {"int_ior": 1.5, "ext_ior": 1.0}),
    "roughglass": ("rough_dielectric", {"kr": "specular_reflectance", "kt": "specular_transmittance",
                                        "interiorior": "int_ior", "exteriorior": "ext_ior",
                                        "iorinside": "int_ior", "ioroutside": "ext_ior"},
                   {"int_ior": 1.5, "ext_ior": 1.0}),
    "glossy2": ("coated_diffuse", {"kd": "reflectance", "ks": "specular_reflectance", "index": "int_ior"},
                {"specular_reflectance": 0.5}),
    "metal2": ("conductor", {}, {}),
    "mix": ("mix", {"amount": "weight"}, {}),
    "null": ("interface", {}, {}),
    "mattetranslucent": ("diffuse_transmission", {"kr": "reflectance", "kt": "transmittance"},
                         {"reflectance": 0.5, "transmittance": 0.5}),
    "roughmattetranslucent": ("diffuse_transmission", {"kr": "reflectance", "kt": "transmittance"},
                              {"reflectance": 0.5, "transmittance": 0.5}),
    "twosided": ("two_sided", {}, {}),
    "disney": ("principled", {"basecolor": "base_color", "roughness": "roughness", "metallic": "metallic",
                              "specular": "specular", "anisotropic": "anisotropic", "sheen": "sheen",
                              "clearcoat": "clearcoat"}, {}),
}
#: types whose canonical kind only approximates them
APPROX = {"roughmatte", "glossy2", "roughmattetranslucent", "disney"}
#: types with microfacet roughness (LuxCore default u = v = 0.1)
ROUGH = {"roughglass", "glossy2", "metal2"}
CHILD_KEYS = {"mix": ("material1", "material2"), "twosided": ("frontmaterial", "backmaterial")}
#: keys of any other type that name materials (kept as children of a pass-through)
OTHER_CHILD_KEYS = ("base", "material1", "material2", "frontmaterial", "backmaterial")
#: LuxCore 2.x spells "efficiency" (scene ToProperties of 2.11); its older scenes "efficency": both read
EMISSION_CANON = {"emission.power": "power", "emission.efficency": "efficacy", "emission.efficiency": "efficacy",
                  "emission.theta": "spread_angle"}
#: LuxCore default of the canonical params it sets (0 = off) -- written back only when set
FRESNEL_TYPES = ("fresnelpreset", "fresnelconst", "fresnelcolor", "fresnelsopra", "fresnelluxpop")

BASE_SUFFIX = "__base"


def read_materials(groups: dict, textures_raw: dict, scene, report, resolver=None) -> dict:
    """Fill ``scene.materials``; returns {material: (emission Light or None, interior, exterior)}."""
    extras = {}
    consumed_textures = set()
    for name, props in groups.items():
        type_p = props.get("type")
        mtype = common.text(type_p) if type_p else "matte"
        loc = (type_p or next(iter(props.values()))).location
        used = {"type"}
        params, children = {}, []
        if mtype in SIMPLE:
            kind, keymap, defaults = SIMPLE[mtype]
            params.update(defaults)
            for key, canon in keymap.items():
                if key in props:
                    params[canon] = common.value(props[key])
                    used.add(key)
            if mtype in APPROX:
                report.warn("approximated-material",
                            f"LuxCore {mtype} {name!r} read as canonical {kind}", loc)
        else:
            kind = "passthrough"
            report.warn("unsupported-plugin", f"LuxCore material type {mtype!r} ({name!r}) kept as a "
                        "pass-through record", loc)
        if mtype in ROUGH:
            u = common.value(props["uroughness"]) if "uroughness" in props else 0.1
            v = common.value(props["vroughness"]) if "vroughness" in props else 0.1
            used.update(("uroughness", "vroughness"))
            if isinstance(u, float) and isinstance(v, float):
                params["alpha_u"], params["alpha_v"] = rough_f.lux_roughness_to_alpha(u, v)
            else:   # LuxCore u is alpha itself, so a roughness texture is an alpha texture
                params["alpha_u"], params["alpha_v"] = u, v
            params["distribution"] = "ggx"
        if mtype == "glossy2":
            _glossy2_coat(name, props, params, used, report, loc)
        if mtype == "metal2":
            _metal2(name, props, params, used, textures_raw, consumed_textures, report, resolver)
        for key in CHILD_KEYS.get(mtype, OTHER_CHILD_KEYS if kind == "passthrough" else ()):
            if key in props:
                children.append(common.text(props[key]))
                if kind != "passthrough":     # a pass-through keeps its keys for its own writer
                    used.add(key)
        if mtype == "twosided" and not children:
            children = []
        # emission -> the objects' area light
        emission = None
        if "emission" in props:
            col = common.value(props["emission"])
            gain = common.value(props["emission.gain"]) if "emission.gain" in props else None
            lparams = {}
            color = col
            if gain is not None:
                prod = common.rgb_mul(col, gain)
                if prod is None:
                    lparams["gain"] = gain
                else:
                    color = prod
            for key, canon in EMISSION_CANON.items():
                if key in props:
                    lparams[canon] = common.number(props[key])
            tinted = common.with_temperature(props, color, "emission.")     # LuxCore's own RGB numbers
            applied, color = tinted is not color, tinted
            rest = {k: p for k, p in props.items() if k.startswith("emission.")
                    and k not in EMISSION_CANON and k != "emission.gain"
                    and not (applied and k.startswith("emission.temperature"))}
            emission = Light(name=name, kind="area", color=color, params=lparams,
                             source=common.record("scene.materials.emission", "area", rest, location=loc))
        used.update(k for k in props if k == "emission" or k.startswith("emission."))
        interior = common.text(props["volume.interior"]) if "volume.interior" in props else ""
        exterior = common.text(props["volume.exterior"]) if "volume.exterior" in props else ""
        used.update(("volume.interior", "volume.exterior"))
        bump = common.value(props["bumptex"]) if "bumptex" in props else None
        normal = common.value(props["normaltex"]) if "normaltex" in props else None
        used.update(("bumptex", "normaltex"))
        source = common.record("scene.materials", mtype, props, skip=used, location=loc)
        if "fresnel" in props and mtype == "metal2":
            source.params["fresnel"] = common.Param("bare", [common.text(props["fresnel"])])
        base = Material(name, kind, params, children, source)
        top = base
        if bump is not None or normal is not None:
            # wrappers keep the name objects use; the BSDF moves to NAME__base
            base.name = name + BASE_SUFFIX
            scene.materials[base.name] = base
            inner = base.name
            if normal is not None:
                nm = Material(name + "__normal" if bump is not None else name, "normal_map",
                              {"normal": normal}, [inner])
                scene.materials[nm.name] = nm
                inner = nm.name
            if bump is not None:
                scene.materials[name] = Material(name, "bump", {"height": bump}, [inner])
        else:
            scene.materials[name] = top
        extras[name] = (emission, interior, exterior)
    return extras, consumed_textures


#: glossy2's ks when absent (LuxCore SDL reference: ks 0.5)
GLOSSY2_KS = 0.5


def _glossy2_coat(name, props, params, used, report, loc):
    """glossy2 without a positive ``index``: ``ks`` is the coat's F0, read as the canonical coat's
    IOR (and a tint for a coloured ks); ``ks`` stays in the source record, so the LuxCore writer
    writes it back unchanged (``coat_from_ks_matches``)."""
    index = common.value(props["index"]) if "index" in props else 0.0
    if isinstance(index, float) and index > 0.0:
        return          # ks tints the F0 of ``index``: ks -> specular_reflectance, index -> int_ior
    ks = common.value(props["ks"]) if "ks" in props else GLOSSY2_KS
    if not coat_from_ks(name, ks, params, report, loc, "LuxCore glossy2"):
        return          # a textured ks stays the tint of the canonical coat (warned)
    used.discard("ks")
    used.discard("index")       # index 0 (LuxCore's default: off) is written back as read


def coat_from_ks(name, ks, params, report, loc, what) -> bool:
    """Set ``int_ior`` (and ``specular_reflectance`` for a coloured ks) of a Lux coat whose
    F0 is ``ks`` (formulas.fresnel.schlick_coat_from_f0); False (params untouched, warned)
    for a textured ks.  Shared by the LuxCore and LuxRender readers."""
    if isinstance(ks, TextureRef):
        if report is not None:
            report.warn("approximated-material", f"{what} {name!r}: textured ks {ks.name!r} is the coat's "
                        "normal-incidence reflectance; read as the tint of the canonical coat's IOR", loc)
        return False
    ior, tint, spread = fresnel_f.schlick_coat_from_f0(ks)
    params["int_ior"] = ior
    if tint is None:
        params.pop("specular_reflectance", None)
    else:
        params["specular_reflectance"] = tint
        if report is not None:
            report.warn("approximated-material", f"{what} {name!r}: coloured ks {tuple(ks)} read as a coat of "
                        f"IOR {ior:.4g} (F0 {max(ks):.4g}, the largest channel) tinted {tint} (ks spread "
                        f"{spread:.3g}); the grazing reflectance tends to the tint, not 1", loc)
    return True


def coat_from_ks_matches(params, ks) -> bool:
    """The writers' test: ``params`` still carry the coat the reader derived from ``ks`` (so
    the recorded ks, not int_ior/specular_reflectance, is written back)."""
    if isinstance(ks, TextureRef) or "int_ior" not in params:
        return False
    probe = {}
    coat_from_ks("", ks, probe, None, None, "")
    if not isinstance(params["int_ior"], float) or abs(params["int_ior"] - probe["int_ior"]) > 1e-9 * probe["int_ior"]:
        return False
    sr = params.get("specular_reflectance")
    if "specular_reflectance" not in probe:
        return sr is None
    return sr is not None and not isinstance(sr, TextureRef) and \
        all(abs(float(a) - b) < 1e-9 for a, b in zip(sr if isinstance(sr, tuple) else (sr,) * 3,
                                                     probe["specular_reflectance"]))


def _metal2(name, props, params, used, textures_raw, consumed, report, resolver=None):
    """metal2: ``fresnel`` texture (preset / const / colour / a readable luxpop or sopra
    ``.nk`` file, read as spectral eta/k) or ``n`` and ``k``."""
    if "fresnel" in props:
        used.add("fresnel")
        tex = common.text(props["fresnel"])
        tp = textures_raw.get(tex, {})
        ttype = common.text(tp["type"]) if "type" in tp else ""
        if ttype == "fresnelpreset" and "name" in tp:
            lux = common.text(tp["name"]).lower()
            preset = LUX_METAL_TO_PRESET.get(lux)
            if preset is not None:
                params["preset"] = preset
                consumed.add(tex)
                return
        if ttype == "fresnelconst":
            params["eta"] = common.value(tp["n"]) if "n" in tp else (0.5, 0.5, 0.5)
            params["k"] = common.value(tp["k"]) if "k" in tp else (0.5, 0.5, 0.5)
            consumed.add(tex)
            _as_exact_fresnel(name, params, report, props["fresnel"].location)
            return
        if ttype == "fresnelcolor" and "kr" in tp:
            kr = common.value(tp["kr"])
            if not isinstance(kr, TextureRef):
                eta, k = fresnel_f.fresnel_approx_eta_k(kr)
                params["eta"], params["k"] = eta, k
                consumed.add(tex)
                _as_exact_fresnel(name, params, report, props["fresnel"].location)
                return
        if ttype in ("fresnelluxpop", "fresnelsopra") and "file" in tp and resolver is not None:
            path = resolver.resolve(common.text(tp["file"]))
            try:
                wl, n, k = nk.read_nk(path) if path else (None, None, None)
            except (OSError, ValueError):
                wl = None
            if wl is not None:
                params["eta"], params["k"] = Spectrum(wl, n), Spectrum(wl, k.copy())
                consumed.add(tex)
                return
        params["eta"] = TextureRef(tex)     # file-based fresnel data: kept as a pass-through texture
        report.warn("approximated-material", f"metal2 {name!r}: fresnel texture {tex!r} ({ttype}) kept "
                    "by name only", props["fresnel"].location)
        return
    for key, canon in (("n", "eta"), ("k", "k")):
        if key in props:
            params[canon] = common.value(props[key])
            used.add(key)
        else:
            params[canon] = 0.5     # LuxCore metal2 default n = k = 0.5
    loc = props["n"].location if "n" in props else props["k"].location if "k" in props else \
        (props["type"].location if "type" in props else None)
    if _as_exact_fresnel(name, params, report, loc):
        # LuxCore's own n/k stay in the source record (a LuxCore writer may write them back
        # when eta/k are still their fit; the canonical n/k are written first and win)
        used.difference_update(("n", "k"))


def _number_or_rgb(v) -> bool:
    return isinstance(v, float) or (isinstance(v, tuple) and len(v) == 3 and
                                    all(isinstance(x, float) for x in v))


def _as_exact_fresnel(name, params, report, loc):
    """metal2's n/k as the canonical (physical) eta/k: LuxCore evaluates them with its own
    Fresnel curve (FresnelTexture::GeneralEvaluate, formulas.lux_fresnel), not the exact one
    that pbrt, Mitsuba and Cycles use; e.g. the default n = k = 0.5 reflects 0.20 at 60 degrees
    in LuxCore, 0.49 with the exact Fresnel, and luxcore alloy's metal floor rendered twice as
    bright in Mitsuba 3 (25.49 -> 36.36 dB aligned with eta/k fitted, floor 36.25; 96x128).  So the
    canonical eta/k are the pair whose exact curve is nearest LuxCore's (warned with its error);
    a pair LuxCore evaluates exactly (k = 0, eta >= 1) is kept.  True when eta/k were replaced."""
    eta, k = params.get("eta"), params.get("k")
    if not (_number_or_rgb(eta) and _number_or_rgb(k)):
        return False    # textures and spectra: kept as read
    e2, k2, rms, mx = lux_fresnel.exact_eta_k_for_lux(eta, k)
    if np.array_equal(np.broadcast_to(e2, np.shape(e2)), np.broadcast_to(eta, np.shape(e2))) and \
            np.array_equal(np.broadcast_to(k2, np.shape(k2)), np.broadcast_to(k, np.shape(k2))):
        return False
    params["eta"], params["k"] = e2, k2
    if report is not None:
        fmt = lambda v: f"{v:.4g}" if isinstance(v, float) else "(" + ", ".join(f"{x:.4g}" for x in v) + ")"  # noqa: E731
        report.warn("approximated-material",
                    f"metal2 {name!r}: LuxCore's n {fmt(eta)}, k {fmt(k)} follow its own Fresnel curve "
                    f"(FresnelTexture::GeneralEvaluate, not the exact conductor Fresnel); read as eta "
                    f"{fmt(e2)}, k {fmt(k2)}, whose exact curve is within {rms:.3g} RMS ({mx:.3g} at most) "
                    "of LuxCore's", loc)
    return True
