"""Canonical materials and textures -> LuxRender 1.x ``MakeNamedMaterial`` / ``Texture``."""
from __future__ import annotations

import os

import numpy as np

from ...core.formulas import fresnel as fresnel_f
from ...core.formulas import roughness as rough_f
from ...core.formulas import textures as tex_f
from ...core.formulas import procedural as proc_f
from ...core.scene import MATERIAL_PARAMS, Spectrum, TextureRef
from ...importers.luxcore.names import PRESET_TO_LUX_METAL, lux_preset
from ...importers.luxrender import materials as rmat
from ...importers.luxrender import textures as rtex
from .params import Out, nums, param, raw, string, value

KIND_TO_TYPE = {"diffuse": "matte", "dielectric": "glass", "thin_dielectric": "glass",
                "rough_dielectric": "roughglass", "coated_diffuse": "glossy", "conductor": "metal",
                "diffuse_transmission": "mattetranslucent", "mix": "mix", "interface": "null",
                "two_sided": "doubleside", "principled": "glossy", "coated_conductor": "metal",
                "measured": "matte", "mask": "mix"}
FLOAT_PARAMS = {"index", "amount", "d", "sigma", "cauchyb", "film", "filmindex"}
LUX_DEFAULTS = {"matte": {"reflectance": (0.9, 0.9, 0.9)},
                "glossy": {"reflectance": (0.5, 0.5, 0.5), "specular_reflectance": (0.5, 0.5, 0.5)},
                "glass": {"int_ior": 1.5}, "roughglass": {"int_ior": 1.5}, "mix": {"weight": 0.5}}


def lux_type(mat) -> str:
    src = mat.source
    if src is not None and src.format == "luxrender" and src.type in rmat.SIMPLE:
        kind = rmat.SIMPLE[src.type][0]
        if src.type == "glass" and mat.kind == "thin_dielectric":
            kind = "thin_dielectric"
        if kind == mat.kind and (mat.kind != "conductor" or
                                 (src.type == "mirror") == (mat.params.get("preset") == "none")):
            return src.type
    p = mat.params
    if mat.kind == "conductor":
        if p.get("preset") == "none":
            return "mirror"
        if lux_preset(p) or "filename" in p:
            return "metal"
        return "metal2"
    return KIND_TO_TYPE.get(mat.kind, "matte")


def write_material(out: Out, scene, mat, name: str, report) -> None:
    wrappers = []
    while mat.kind in ("bump", "normal_map") and mat.children and mat.children[0] in scene.materials:
        wrappers.append(mat)
        mat = scene.materials[mat.children[0]]
    items = []
    for w in wrappers:
        if w.kind == "bump" and "height" in w.params:
            items.append(value("float", "bumpmap", w.params["height"], out, name))
        elif w.kind == "normal_map":
            report.warn("unsupported-feature", f"normal map of {name!r} dropped (LuxRender 1.x has bump maps only)")
    src = mat.source if (mat.source is not None and mat.source.format == "luxrender") else None
    from ..luxcore.materials import SMOOTH_ALPHA, near_smooth_dielectric
    smooth = near_smooth_dielectric(mat, "luxrender")
    if smooth is not None:     # as the LuxCore writer (ParseLXS renders roughglass with LuxCore's)
        report.warn("approximated-material", f"{mat.name!r}: rough dielectric of alpha <= {SMOOTH_ALPHA:g} "
                    "written as LuxRender glass")
        mat = smooth
    from ...core.material_forms import additive_lobes, pbrt3_additive
    from ..luxcore.materials import warn_additive
    additive = pbrt3_additive(mat)
    if additive is not None and not wrappers:
        # pbrt-v3 plastic / uber: Lambert + dielectric lobe added (exporters/luxcore/materials.py
        # _pbrt3_additive_mix); n < 1 has no fresnelcolor, so the metal2 lobe takes a luxpop .nk
        a, _, n, exact = additive
        warn_additive(report, mat, n, exact, "LuxRender")
        if a == 0.0:
            write_material(out, scene, additive_lobes(mat, additive, True)[0], name, report)
            return
        names = (name + "_lambert", name + "_specular")
        for part, pname in zip(additive_lobes(mat, additive, True), names):
            write_material(out, scene, part, pname, report)
        out.add(f'MakeNamedMaterial "{name}" ' + " ".join([
            string("type", "mix"), string("namedmaterial1", names[0]), string("namedmaterial2", names[1]),
            param("float", "amount", nums(a))]))
        return
    if is_read_shinymetal(scene, mat):
        # the mix of two conductors the reader made of a shinymetal: the statement itself
        out.add(f'MakeNamedMaterial "{name}" ' + " ".join([string("type", "shinymetal")] + items
                                                           + [raw(k, p) for k, p in src.params.items()]))
        return
    if mat.kind == "passthrough":
        if src is None:
            report.warn("unsupported-feature", f"material {mat.name!r} (pass-through) written as matte")
            t = "matte"
        else:
            t = src.type
            items += [raw(k, p) for k, p in src.params.items()]
    else:
        t = lux_type(mat)
        items += _canonical(out, scene, mat, t, name, report)
        if src is not None:
            items += [raw(k, p) for k, p in src.params.items() if k not in _keys(items)]
    out.add(f'MakeNamedMaterial "{name}" ' + " ".join([string("type", t)] + items))


def is_read_shinymetal(scene, mat) -> bool:
    """``mat`` is the unchanged mix of two conductors the LuxRender reader made of a shinymetal
    (importers/luxrender/materials.py _shinymetal_lobes): its weight is still the one its
    recorded Ks/Kr give, and both lobes are there."""
    src = mat.source
    if mat.kind != "mix" or src is None or src.format != "luxrender" or src.type != "shinymetal":
        return False
    if len(mat.children) != 2 or not all(c.endswith(suffix) and c in scene.materials
                                         for c, suffix in zip(mat.children, rmat.SHINY_LOBES)):
        return False
    try:
        ks, kr = (_record_floats(scene, src.params[k]) if k in src.params else [1.0] for k in ("Ks", "Kr"))
    except (TypeError, ValueError, KeyError):
        return False
    return abs(fresnel_f.shinymetal_lobes(ks, kr)[0] - float(mat.params.get("weight", 0.5))) < 1e-9


def _record_floats(scene, prm):
    """A recorded colour parameter's numbers (a ``texture`` naming a constant: its value)."""
    v = prm.value
    if prm.type == "texture":
        t = scene.textures[str(np.ravel(v)[0]) if not isinstance(v, str) else v]
        if t.kind != "constant":
            raise ValueError("not a constant")
        v = t.params["value"]
    return [float(x) for x in np.ravel(np.asarray(v, dtype=np.float64))]


def _keys(items) -> set:
    return {it.split('"', 2)[1].split()[1] for it in items}


def _coat_from_recorded_ks(scene, mat) -> bool:
    """A LuxRender glossy / substrate / plastic read without a positive ``index`` whose canonical
    coat is still the one its recorded Ks (default 0.5) gives (importers/luxrender/materials.py
    _glossy_coat)."""
    src = mat.source
    if src is None or src.format != "luxrender" or src.type not in rmat.GLOSSY:
        return False
    from ...importers.luxcore import materials as lcmat
    from ...importers.luxrender import values as V

    def recorded(key, default):
        return rmat._constant(V.value(src.params[key]), scene) if key in src.params else default
    index = recorded("index", 0.0)
    if not isinstance(index, float) or index > 0.0:
        return False
    return lcmat.coat_from_ks_matches(mat.params, recorded("Ks", (0.5, 0.5, 0.5)))


def _canonical(out, scene, mat, t, name, report) -> list:
    p = dict(mat.params)
    items = []
    if mat.kind in ("principled", "coated_conductor", "measured"):
        report.warn("approximated-material", f"{mat.kind} {mat.name!r} written as LuxRender {t}")
    if mat.kind == "principled":
        return _principled(out, p, name)
    if mat.kind == "mask":
        null = name + "_null"
        out.add(f'MakeNamedMaterial "{null}" ' + string("type", "null"))
        items.append(string("namedmaterial1", null))
        if mat.children:
            items.append(string("namedmaterial2", mat.children[0]))
        items.append(value("float", "amount", p.get("opacity", 1.0), out, name))
        return items
    for cname, cdef in MATERIAL_PARAMS.get(mat.kind, {}).items():
        if cname not in p and cdef is not None and cname in LUX_DEFAULTS.get(t, {}) \
                and LUX_DEFAULTS[t][cname] != cdef:
            p[cname] = cdef
    if t in rmat.GLOSSY and _coat_from_recorded_ks(scene, mat):
        # the coat the reader derived from the recorded Ks (its F0): the record writes Ks back
        p.pop("int_ior", None)
        p.pop("specular_reflectance", None)
    keymap = {}
    for key, canon in rmat.SIMPLE.get(t, ("", {}, {}))[1].items():
        keymap.setdefault(canon, key)
    for canon, key in keymap.items():
        if canon in p:
            items.append(value("float" if key in FLOAT_PARAMS else "color", key, p[canon], out, name))
    if t == "glass" and mat.kind == "thin_dielectric":
        items.append(param("bool", "architectural", '"true"'))
    if t in rmat.SCHLICK or t in rmat.BLINN:
        au, av = p.get("alpha_u", 0.0), p.get("alpha_v", p.get("alpha_u", 0.0))
        if not isinstance(au, TextureRef) and not isinstance(av, TextureRef):
            want = "ggx" if t in rmat.SCHLICK else "beckmann"
            if p.get("distribution", "beckmann") != want and max(au, av) > 0:
                report.warn("approximated-material", f"{mat.name!r}: {p.get('distribution', 'beckmann')} "
                            f"roughness written for LuxRender {t} ({want}-like)")
            src = p.get("distribution", "beckmann")
            if t in rmat.SCHLICK and src == "beckmann":     # Schlick is GGX: same median cone
                au, av = rough_f.beckmann_to_ggx_alpha(au), rough_f.beckmann_to_ggx_alpha(av)
            elif t in rmat.BLINN and src == "ggx":          # Blinn is Beckmann-like
                au, av = rough_f.ggx_to_beckmann_alpha(au), rough_f.ggx_to_beckmann_alpha(av)
            if t in rmat.SCHLICK:
                au, av = rough_f.alpha_to_lux_roughness(au, av)
            else:
                au = float(rough_f.alpha_to_luxrender_metal_roughness(au))
                av = float(rough_f.alpha_to_luxrender_metal_roughness(av))
        items.append(value("float", "uroughness", au, out, name))
        items.append(value("float", "vroughness", av, out, name))
    if t == "metal":
        metal = PRESET_TO_LUX_METAL.get(lux_preset(p)) or p.get("filename")
        assets = getattr(out, "assets", None)
        if metal and metal == p.get("filename") and assets is not None and os.path.isfile(metal):
            metal = assets.reference(metal, "nk")     # copy_textures copies the .nk data as well
        if metal is None:
            report.warn("approximated-material", f"{mat.name!r}: conductor written as LuxRender aluminium")
            metal = "aluminium"
        items.append(string("name", metal))
    elif t == "shinymetal":
        eta = p.get("eta", 1.0)
        ks = eta if isinstance(eta, TextureRef) else fresnel_f.fresnel_approx_reflectance(_rgb(eta))
        items.append(value("color", "Ks", ks, out, name))
        if "specular_reflectance" in p:
            items.append(value("color", "Kr", p["specular_reflectance"], out, name))
    elif t == "metal2":
        eta = p.get("eta")
        if isinstance(eta, TextureRef):
            items.append(param("texture", "fresnel", '"' + eta.name + '"'))
        k = p.get("k", 0.0)
        nk_ref = _spectral_nk(out, mat, p, name)
        if nk_ref is not None:               # spectral eta/k or a tabulated preset: exact
            items.append(param("texture", "fresnel", '"' + nk_ref + '"'))
            eta = None
        elif eta is None and p.get("preset"):
            eta, k = _preset_rgb(p["preset"])
        if eta is not None and not isinstance(eta, TextureRef):
            if isinstance(eta, Spectrum) and isinstance(k, Spectrum):
                from ...core.formulas import spectra
                eta, k = spectra.conductor_rgb(eta, k)
            r0 = fresnel_f.conductor_r0(np.asarray(_rgb(eta)), np.asarray(_rgb(k)))
            sr = p.get("specular_reflectance")
            if sr is not None and not isinstance(sr, TextureRef) and not np.allclose(_rgb(sr), 1.0):
                # Mitsuba's factor on the Fresnel term, folded into the normal-incidence
                # reflectance (dropped, veach-mis's plates (0.3) rendered 1.37x too bright)
                r0 = r0 * np.asarray(_rgb(sr))
                report.warn("approximated-material", f"{mat.name!r}: conductor specular_reflectance folded "
                            "into the fresnelcolor's normal-incidence reflectance (grazing still tends to 1)")
            kr = fresnel_f.fresnel_approx_reflectance_for_r0(r0)
            back = fresnel_f.conductor_r0(*[np.asarray(x) for x in fresnel_f.fresnel_approx_eta_k(kr)])
            if not (np.allclose(fresnel_f.fresnel_approx_eta_k(kr)[0], _rgb(eta), rtol=1e-9)
                    and np.allclose(back, r0)):
                report.warn("approximated-material", f"{mat.name!r}: eta/k written as a LuxRender fresnelcolor "
                            "with the same normal-incidence reflectance (the grazing tint is not kept)")
            src = mat.source
            tname = src.params["fresnel"].value[0] if (src is not None and src.format == "luxrender"
                                                       and "fresnel" in src.params) else name + "_fresnel"
            out.extra_textures.append(f'Texture "{tname}" "fresnel" "fresnelcolor" '
                                      + param("color", "Kr", nums(kr)))
            items.append(param("texture", "fresnel", '"' + tname + '"'))
    kids = rmat.CHILDREN.get(t, ())
    children = list(mat.children)
    if t == "doubleside" and len(children) == 1:
        # one child: the same BSDF on both sides (Mitsuba twosided); LuxRender's doubleside names
        # both, and ParseLXS left the back black (cornell-box from Mitsuba: 11.7 dB)
        children *= 2
    for key, child in zip(kids, children):
        items.append(string(key, child))
    return items


def _principled(out, p, name) -> list:
    """Principled -> LuxRender glossy: Kd = base colour, Ks = the dielectric F0 (from ior, else
    ``formulas.fresnel.principled_specular_to_f0``), roughness alpha = r^2 (Blender) as the
    Schlick u; metallic and the other lobes are not expressed (warned by the caller)."""
    base = p.get("base_color", (0.8, 0.8, 0.8))
    if "ior" in p and not isinstance(p["ior"], TextureRef):
        f0 = fresnel_f.dielectric_r0(float(p["ior"]))
    else:
        f0 = fresnel_f.principled_specular_to_f0(p.get("specular", 0.5)) \
            if not isinstance(p.get("specular", 0.5), TextureRef) else 0.04
    r = p.get("roughness", 0.5)
    alpha = r if isinstance(r, TextureRef) else float(rough_f.blender_roughness_to_alpha(r))
    return [value("color", "Kd", base, out, name), value("color", "Ks", (f0, f0, f0), out, name),
            value("float", "uroughness", alpha, out, name), value("float", "vroughness", alpha, out, name)]


def _spectral_nk(out: Out, mat, p, name: str):
    """Spectral eta/k (or a conductor preset whose tables ``formulas.spectra`` has) -> a luxpop
    ``.nk`` file under the output folder and a ``luxpop`` fresnel texture naming it; returns
    the texture's name, or None when the data is RGB / textured / not writable.

    Fact: LuxRender 1.x's ``luxpop`` fresnel texture (``"string filename"``) and LuxCore's
    ``fresnelluxpop`` read the file's (wavelength, n, k) samples and interpolate them
    linearly (IrregularSPD), so writing the union of both tables' wavelengths, each
    evaluated piecewise-linearly (``spectra.evaluate``), is exact.  ``metal``'s
    ``"string name"`` also takes a file in LuxRender 1.x, but pyluxcore's ParseLXS reads
    it as a preset name only (measured: it rendered aluminium), so metal2 + luxpop is used."""
    from ...core.formulas import spectra
    from ...importers.luxrender import nk
    eta, k = p.get("eta"), p.get("k")
    if not (isinstance(eta, Spectrum) and isinstance(k, Spectrum)):
        preset = p.get("preset")
        if eta is not None or not preset or preset == "none":
            return None
        try:
            eta, k = spectra.conductor_preset(preset)
        except KeyError:
            return None
    if out.out_dir is None:
        return None
    import os
    path = nk.write_conductor_nk(os.path.join(out.out_dir, out.stem + "-nk"), name, eta, k,
                                 f"conductor {mat.name}")
    if path is None:
        return None
    if out.written is not None:
        out.written.append(path)
    tname = name + "_nk"
    out.extra_textures.append(f'Texture "{tname}" "fresnel" "luxpop" '
                              + string("filename", os.path.relpath(path, out.out_dir).replace(os.sep, "/")))
    return tname


def _preset_rgb(preset):
    """A Mitsuba conductor preset LuxRender does not have -> per-channel (eta, k)."""
    from ...core.formulas import spectra
    try:
        return spectra.conductor_rgb(*spectra.conductor_preset(preset))
    except KeyError:
        return (0.5, 0.5, 0.5), (0.5, 0.5, 0.5)


def _rgb(v):
    from ...core.formulas import spectra
    if isinstance(v, Spectrum):
        return spectra.to_rgb(v, "unbounded")
    return spectra.to_rgb(v)


# --- textures ---------------------------------------------------------------------

KIND_TO_TEX = {"image": "imagemap", "constant": "constant", "scale": "scale", "mix": "mix",
               "checkerboard": "checkerboard", "dots": "dots", "fbm": "fbm", "wrinkled": "wrinkled",
               "windy": "windy", "marble": "marble", "brick": "brick", "uv": "uv", "vertex_color": "hitpointcolor"}
TEX_FLOATS = {"amount", "octaves", "roughness", "scale", "variation", "gamma", "gain", "dimension",
              "brickwidth", "brickheight", "brickdepth", "mortarsize"}


def write_texture(out: Out, t, image_path, report) -> None:
    from ...core.scene import Blackbody
    vt = "float" if t.value_type == "float" else "color"
    src = t.source if (t.source is not None and t.source.format == "luxrender") else None
    if src is not None and src.directive.startswith("Texture."):
        vt = src.directive.split(".", 1)[1]
    if t.kind == "passthrough":
        if src is None:
            report.warn("approximated-texture", f"texture {t.name!r} (pass-through) written as a constant")
            out.add(f'Texture "{t.name}" "{vt}" "constant" ' + value(vt, "value", 0.5, out, t.name))
            return
        out.add(f'Texture "{t.name}" "{vt}" "{src.type}" ' + " ".join(raw(k, p) for k, p in src.params.items()))
        return
    ttype = "blackbody" if isinstance(t.params.get("value"), Blackbody) else KIND_TO_TEX.get(t.kind)
    if ttype is None:
        report.warn("approximated-texture", f"texture {t.name!r} ({t.kind}) written as a constant")
        out.add(f'Texture "{t.name}" "{vt}" "constant" ' + value(vt, "value", 0.5, out, t.name))
        return
    items = []
    if ttype == "blackbody":
        items.append(param("float", "temperature", nums(t.params["value"].temperature)))
    elif ttype == "imagemap":
        items.append(string("filename", image_path(t.params.get("filename", ""))))
    keymap = {}
    for key, canon in rtex.KINDS.get(ttype, ("", {}))[1].items():
        keymap.setdefault(canon, key)
    for canon, key in keymap.items():
        if canon in t.params:
            v = t.params[canon]
            if isinstance(v, str):
                items.append(string(key, v))
            elif key == "dimension":
                items.append(param("integer", key, str(int(v))))
            else:
                items.append(value("float" if (key in TEX_FLOATS or vt == "float") else "color", key, v, out,
                                   t.name))
    ctm = None
    solid = ttype in proc_f.KINDS and proc_f.is_3d(t.kind, t.params)
    if solid and src is None:
        coords, ctm = texture_space(t)
        items.append(string("coordinates", coords))
        if t.kind in ("fbm", "wrinkled", "marble") and "roughness" not in t.params:
            omega = _luxcore_omega(t)
            if omega is not None:
                items.append(param("float", "roughness", nums(omega)))
    m = {} if solid else t.mapping
    if t.kind == "image" and not m:
        m = {"kind": "uv"}      # the canonical identity is LuxRender's vscale -1, vdelta 1
    if m:
        su, sv = m.get("uscale", 1.0), m.get("vscale", 1.0)
        du, dv = m.get("udelta", 0.0), m.get("vdelta", 0.0)
        if t.kind == "image" and m.get("kind", "uv") == "uv":
            su, sv, du, dv = tex_f.canonical_image_mapping_to_luxrender(su, sv, du, dv)
        if m.get("kind", "uv") != "uv":
            items.append(string("mapping", m["kind"]))
        items += [param("float", k, nums(x)) for k, x in
                  (("uscale", su), ("vscale", sv), ("udelta", du), ("vdelta", dv))]
    if src is not None:
        have = _keys(items) if items else set()
        items += [raw(k, p) for k, p in src.params.items() if k not in have]
    line = f'Texture "{t.name}" "{vt}" "{ttype}" ' + " ".join(items)
    if ctm is not None:
        # LuxRender 1.x (and ParseLXS, measured) take a 3-D texture's WorldToTexture from the
        # CTM at its Texture statement; TransformBegin keeps the named texture (an AttributeEnd
        # would drop it with the graphics state)
        line = f"TransformBegin\nTransform [{nums(ctm.T.ravel())}]\n{line}\nTransformEnd"
    out.add(line)


def texture_space(t):
    """(LuxRender ``coordinates``, CTM or None) for a 3-D procedural texture read from another
    format: LuxRender 1.x ``TextureMapping3D`` maps a point by WorldToTexture = CTM^-1 at the
    Texture statement (coordinates "global": the world point; "local": the object-space point;
    "uv": (u, v, 0)).  The source's mapping M (texture point = M p_source, exporters/bake.py
    mapping3d: LuxCore ``mapping.transformation``, pbrt's texture CTM^-1) in the written world
    frame gives CTM = (Lux world from Blender) (Blender from source world) M^-1 (LuxCore and
    LuxRender share the world numbers, the up-axis rotation included: M^-1).  None at the identity."""
    from ...core.formulas import frames
    from ..bake import mapping3d
    space, m = mapping3d(t)
    try:        # a texture made in Blender (no record): Blender's world, the Lux world
        to_blender = frames.world_to_blender(t.source.format) if t.source is not None else np.eye(4)
    except Exception:
        to_blender = frames.world_to_blender("pbrt")
    if space != "global":
        to_blender = np.eye(4)           # object space or (u, v, 0): no world change of basis
    ctm = frames.world_from_blender("luxrender") @ to_blender @ np.linalg.inv(np.asarray(m, dtype=np.float64))
    return space, (None if np.allclose(ctm, np.eye(4), atol=1e-12) else ctm)


def _luxcore_omega(t):
    """LuxCore's ``omega`` (fbm / wrinkled / marble persistence; LuxRender 1.x calls it
    ``roughness``, both default 0.5), left in a LuxCore source record by the reader."""
    src = t.source
    if src is None or src.format != "luxcore" or "omega" not in src.params:
        return None
    try:
        return float(np.ravel(src.params["omega"].value)[0])
    except (TypeError, ValueError):
        return None
