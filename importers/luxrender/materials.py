"""LuxRender 1.x materials -> canonical materials.

Facts: LuxRender wiki "LuxRender Materials" (types and parameters) and the
LuxRender 1.x sources (defaults: matte Kd 0.9; glossy Kd 0.5, Ks 0.5,
uroughness 0.1; glass Kr 1, Kt 1, index 1.5; metal name "aluminium",
uroughness 0.001; mix amount 0.5 weights ``namedmaterial2``).  Roughness:
``core.formulas.roughness`` (glossy/metal2: Schlick, alpha = u; metal,
shinymetal, roughglass: Blinn exponent 1/u -> Beckmann alpha).
"""
from __future__ import annotations

from ...core.formulas import fresnel as fresnel_f
from ...core.formulas import roughness as rough_f
from ...core.scene import Material, Spectrum, TextureRef
from ..luxcore import materials as lcmat
from ..luxcore.names import LUX_METAL_TO_PRESET
from . import nk
from . import values as V

#: type -> (kind, {param: canonical}, explicit source defaults)
SIMPLE = {
    "matte": ("diffuse", {"Kd": "reflectance"}, {"reflectance": (0.9, 0.9, 0.9)}),
    "mattetranslucent": ("diffuse_transmission", {"Kr": "reflectance", "Kt": "transmittance"}, {}),
    "glossy": ("coated_diffuse", {"Kd": "reflectance", "Ks": "specular_reflectance", "index": "int_ior",
                                  "Ka": "coat_albedo", "d": "thickness"},
               {"reflectance": (0.5, 0.5, 0.5), "specular_reflectance": (0.5, 0.5, 0.5)}),
    "glossy_lossy": ("coated_diffuse", {"Kd": "reflectance", "Ks": "specular_reflectance", "index": "int_ior"},
                     {"reflectance": (0.5, 0.5, 0.5), "specular_reflectance": (0.5, 0.5, 0.5)}),
    "glass": ("dielectric", {"Kr": "specular_reflectance", "Kt": "specular_transmittance", "index": "int_ior"},
              {"int_ior": 1.5, "ext_ior": 1.0}),
    "glass2": ("dielectric", {}, {}),
    "roughglass": ("rough_dielectric", {"Kr": "specular_reflectance", "Kt": "specular_transmittance",
                                        "index": "int_ior"}, {"int_ior": 1.5, "ext_ior": 1.0}),
    "metal": ("conductor", {}, {}),
    "metal2": ("conductor", {}, {}),
    "shinymetal": ("conductor", {}, {}),
    "mirror": ("conductor", {"Kr": "specular_reflectance"}, {"preset": "none"}),
    "mix": ("mix", {"amount": "weight"}, {}),
    "null": ("interface", {}, {}),
    "doubleside": ("two_sided", {}, {}),
}
# LuxRender 1.x registers its old names "substrate" and "plastic" as glossy itself ("backwards
# compatibility", glossy.cpp: Kd .5, Ks .5, uroughness/vroughness .1; plastic's pbrt-v1
# "roughness" is not read): the same mapping
SIMPLE["substrate"] = SIMPLE["plastic"] = SIMPLE["glossy"]
APPROX = {"glossy", "glossy_lossy", "glass2", "shinymetal", "substrate", "plastic"}
SCHLICK = {"glossy", "glossy_lossy", "metal2", "substrate", "plastic"}
BLINN = {"metal", "shinymetal", "roughglass"}
ROUGH_DEFAULT = {"glossy": 0.1, "glossy_lossy": 0.1, "metal2": 0.1, "metal": 0.001, "shinymetal": 0.1,
                 "roughglass": 0.001, "substrate": 0.1, "plastic": 0.1}
CHILDREN = {"mix": ("namedmaterial1", "namedmaterial2"), "doubleside": ("frontnamed", "backnamed")}
OTHER_CHILDREN = ("namedmaterial1", "namedmaterial2", "basematerial", "frontnamed", "backnamed")
BASE_SUFFIX = "__base"


def make_material(name: str, mtype: str, params: dict, st, scene, resolve, report) -> Material:
    """Canonical material(s) for one statement; returns the material objects use."""
    used = {"type", "bumpmap"}
    p, children = {}, []
    if mtype in SIMPLE:
        kind, keymap, defaults = SIMPLE[mtype]
        p.update(defaults)
        for key, canon in keymap.items():
            if key in params:
                p[canon] = V.value(params[key])
                used.add(key)
        if mtype in APPROX:
            report.warn("approximated-material", f"LuxRender {mtype} {name!r} read as " + (
                "a mix of a rough and a smooth conductor (its glossy and mirror lobes)"
                if mtype == "shinymetal" else kind), st.location)
    else:
        kind = "passthrough"
        report.warn("unsupported-plugin", f"LuxRender material type {mtype!r} ({name!r}) kept as a "
                    "pass-through record", st.location)
    if mtype == "glass" and V.boolean(params, "architectural"):
        kind = "thin_dielectric"
        used.add("architectural")
    if mtype in SCHLICK or mtype in BLINN:
        d = ROUGH_DEFAULT[mtype]
        # a constant texture (LuxBlend wraps every value in one) is its value
        u = _constant(V.value(params["uroughness"]) if "uroughness" in params else d, scene)
        v = _constant(V.value(params["vroughness"]) if "vroughness" in params else d, scene)
        used.update(("uroughness", "vroughness"))
        if mtype in SCHLICK:
            if isinstance(u, float) and isinstance(v, float):
                p["alpha_u"], p["alpha_v"] = rough_f.lux_roughness_to_alpha(u, v)
            else:
                p["alpha_u"], p["alpha_v"] = u, v
            p["distribution"] = "ggx"
        else:
            if isinstance(u, float) and isinstance(v, float):
                p["alpha_u"] = rough_f.luxrender_metal_roughness_to_alpha(u)
                p["alpha_v"] = rough_f.luxrender_metal_roughness_to_alpha(v)
            else:
                report.warn("approximated-material", f"{name!r}: textured Blinn roughness kept as alpha",
                            st.location)
                p["alpha_u"], p["alpha_v"] = u, v
            p["distribution"] = "beckmann"
    if mtype == "metal":
        _metal(name, params, p, used, st, resolve, report)
    elif mtype == "shinymetal":
        ks = _constant(V.value(params["Ks"]) if "Ks" in params else 1.0, scene)
        kr = _constant(V.value(params["Kr"]) if "Kr" in params else 1.0, scene)
        lobes = _shinymetal_lobes(name, ks, kr, p, scene)
        if lobes is not None:
            used.update(("Ks", "Kr"))
            # the record keeps Ks/Kr/roughness: the LuxRender writer writes the shinymetal back
            mat = Material(name, "mix", {"weight": lobes[0]}, list(lobes[1:]),
                           V.record(st, mtype, params, {"type", "bumpmap"}))
            return _finish(name, mat, params, scene)
        used.update(("Ks", "Kr"))
        if "Kr" in params:
            p["specular_reflectance"] = V.value(params["Kr"])
        if not isinstance(ks, TextureRef):
            p["eta"], p["k"] = fresnel_f.fresnel_approx_eta_k(ks)
        else:
            report.warn("approximated-material", f"shinymetal {name!r}: textured Ks {ks.name!r} has no "
                        "constant eta/k; kept only in the source record", st.location)
            used.discard("Ks")
    elif mtype in GLOSSY:
        _glossy_coat(name, mtype, params, p, used, scene, report, st)
    elif mtype == "metal2":
        if "fresnel" in params:
            used.add("fresnel")
            _metal2_fresnel(V.value(params["fresnel"]), p, scene, resolve, report)
    for key in CHILDREN.get(mtype, OTHER_CHILDREN if kind == "passthrough" else ()):
        if key in params:
            children.append(V.string(params, key) or str(V.value(params[key])))
            if kind != "passthrough":
                used.add(key)
    mat = Material(name, kind, p, children, V.record(st, mtype, params, used))
    if mtype == "metal2" and "fresnel" in params:     # the texture's name, for the LuxRender writer
        mat.source.params["fresnel"] = params["fresnel"]
    return _finish(name, mat, params, scene)


#: LuxRender's glossy family (Ks is the coat's F0 unless ``index`` > 0)
GLOSSY = ("glossy", "glossy_lossy", "substrate", "plastic")


def _glossy_coat(name, mtype, params, p, used, scene, report, st):
    """glossy / substrate / plastic without a positive ``index``: Ks is the coat's reflectance
    at normal incidence (LuxRender 1.x glossy, ported as LuxCore glossy2: ks is scaled by
    ((i-1)/(i+1))^2 only for index i > 0; ParseLXS renders these as glossy2), read as the
    canonical coat's IOR (luxcore materials.coat_from_ks); Ks stays in the source record so
    the LuxRender writer writes it back unchanged.  Measured: lux1 fullcornell -> Mitsuba 3
    with the green substrate's coat at IOR 5.83 (F0 0.5) instead of a tint on IOR 1.5:
    14.55 -> 17.06 dB aligned (bench/explanations.py)."""
    index = _constant(V.value(params["index"]), scene) if "index" in params else 0.0
    if isinstance(index, float) and index > 0.0:
        if "index" in params:
            p["int_ior"] = index
        return
    ks = _constant(p.get("specular_reflectance", (0.5, 0.5, 0.5)), scene)
    if not lcmat.coat_from_ks(name, ks, p, report, st.location, f"LuxRender {mtype}"):
        return
    used.discard("Ks")
    used.discard("index")       # index 0 (off) written back as read


#: suffixes of the two conductors a shinymetal is read as (the LuxRender writer folds them back)
SHINY_LOBES = ("__shiny_glossy", "__shiny_mirror")


def _shinymetal_lobes(name, ks, kr, p, scene):
    """shinymetal (a glossy plus a mirror lobe, summed) as a canonical mix of two conductors
    (``formulas.fresnel.shinymetal_lobes``; eta from ``FresnelApproxEta`` with k 0, as
    shinymetal.cpp).  Measured on lux1 26path (Mitsuba 3, 128 px): as one conductor with Kr as
    its tint 22.25 dB, as the two lobes 24.54 (floor 24.80).  Returns (a, glossy, mirror)
    names, or None for textured Ks/Kr (then one conductor, warned)."""
    from ...core.formulas import spectra
    if isinstance(ks, TextureRef) or isinstance(kr, TextureRef):
        return None
    a, g_r0, s_r0 = fresnel_f.shinymetal_lobes(*(spectra.to_rgb(x) if isinstance(x, Spectrum) else x
                                                 for x in (ks, kr)))
    zero = (0.0, 0.0, 0.0)
    glossy, mirror = name + SHINY_LOBES[0], name + SHINY_LOBES[1]
    gp = {k: v for k, v in p.items() if k in ("alpha_u", "alpha_v", "distribution")}
    gp.update(eta=tuple(float(x) for x in fresnel_f.fresnel_approx_eta_k(g_r0)[0]), k=zero)
    scene.materials[glossy] = Material(glossy, "conductor", gp)
    scene.materials[mirror] = Material(mirror, "conductor", {
        "eta": tuple(float(x) for x in fresnel_f.fresnel_approx_eta_k(s_r0)[0]), "k": zero,
        "alpha_u": 0.0, "alpha_v": 0.0})
    return a, glossy, mirror


def _finish(name, mat, params, scene):
    bump = V.value(params["bumpmap"]) if "bumpmap" in params else None
    if bump is not None:
        mat.name = name + BASE_SUFFIX
        scene.materials[mat.name] = mat
        top = Material(name, "bump", {"height": bump}, [mat.name])
        scene.materials[name] = top
        return top
    scene.materials[name] = mat
    return mat


def _metal2_fresnel(ref, p, scene, resolve=None, report=None):
    """metal2's ``fresnel`` texture: ``fresnelcolor`` of a constant Kr -> eta/k by pbrt-v1's
    approximation (LuxRender 1.x fresnelcolor), ``fresnelname`` of a preset -> the preset,
    ``luxpop`` / ``sopra`` of a readable ``.nk`` file -> spectral eta/k (``nk.read_nk``);
    each is consumed (it *is* the conductor's eta/k).  Anything else stays a reference."""
    t = scene.textures.get(ref.name) if isinstance(ref, TextureRef) else None
    src = t.source if t is not None and t.kind == "passthrough" else None
    if src is not None and src.type == "fresnelcolor" and "Kr" in src.params \
            and not isinstance(V.value(src.params["Kr"]), TextureRef):
        p["eta"], p["k"] = fresnel_f.fresnel_approx_eta_k(V.value(src.params["Kr"]))
        del scene.textures[ref.name]
        return
    if src is not None and src.type in ("fresnelname", "preset") and \
            LUX_METAL_TO_PRESET.get(V.string(src.params, "name").lower()):
        p["preset"] = LUX_METAL_TO_PRESET[V.string(src.params, "name").lower()]
        del scene.textures[ref.name]
        return
    if src is not None and src.type in ("luxpop", "sopra") and resolve is not None:
        written = V.string(src.params, "filename")
        path = resolve(written) if written else None
        try:
            wl, n, k = nk.read_nk(path) if path else (None, None, None)
        except (OSError, ValueError) as e:
            if report is not None:
                report.warn("missing-file", f"{src.type} data {written!r} not read ({e}); kept as a "
                            "pass-through texture", t.source.location if t.source else None)
            wl = None
        if wl is not None:
            p["eta"], p["k"] = Spectrum(wl, n), Spectrum(wl, k.copy())
            del scene.textures[ref.name]
            return
    p["eta"] = ref


def _constant(v, scene):
    """A reference to a ``constant`` texture -> its value (LuxBlend wraps every colour in one)."""
    if isinstance(v, TextureRef):
        t = scene.textures.get(v.name)
        if t is not None and t.kind == "constant" and not isinstance(t.params.get("value"), TextureRef) \
                and "value" in t.params:
            return t.params["value"]
    return v


def _metal(name, params, p, used, st, resolve, report):
    used.add("name")
    metal = V.string(params, "name", "aluminium")
    preset = LUX_METAL_TO_PRESET.get(metal.lower())
    if preset is not None:
        p["preset"] = preset
        return
    path = resolve(metal)
    if path:
        try:
            wl, n, k = nk.read_nk(path)
        except (OSError, ValueError):
            wl = None
        if wl is not None:                   # the .nk data itself: spectral eta/k, exact
            p["eta"], p["k"] = Spectrum(wl, n), Spectrum(wl, k.copy())
            p["filename"] = path
            return
    report.warn("approximated-material", f"metal {name!r}: .nk data {metal!r} kept by file name only "
                f"({'found' if path else 'missing'})", st.location)
    p["filename"] = path or metal
