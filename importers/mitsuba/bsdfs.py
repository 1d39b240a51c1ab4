"""Mitsuba BSDF plugins -> canonical :class:`Material` (and textures).

Facts (Mitsuba 0.6 docs ch. 8.2; Mitsuba 3 docs "BSDFs"): the roughness
``alpha`` of Mitsuba 0.x and 3 is the microfacet alpha (the canonical
quantity), ``alpha`` sets both ``alpha_u`` and ``alpha_v``; defaults used
below where they differ from the canonical ones: roughconductor /
roughdielectric / roughplastic alpha 0.1 (beckmann), conductor material
"none" (a perfect mirror), roughdiffuse alpha 0.2, mask opacity 0.5,
difftrans transmittance 0.5, plastic int_ior 1.49 (polypropylene).
"""
from __future__ import annotations

from ...core.formulas import fresnel, roughness, spectra
from ...core.report import ConversionError
import numpy as np

from ...core.scene import MATERIAL_PARAMS, Material, TextureRef
from . import textures

_ROUGH_DEFAULT_ALPHA = 0.1


def value(obj, key, ctx, value_type="color"):
    """A property or a nested/referenced texture for ``key``; None when absent."""
    if obj.has(key):
        return obj.value(key)
    sub = obj.named(key)
    if sub is not None:
        if sub.tag == "texture":
            return TextureRef(textures.convert(sub, ctx, value_type))
        if sub.tag == "spectrum":
            return textures.spectrum_object(sub, ctx)
    return None


def _ior(obj, key, ctx):
    v = obj.value(key)
    if v is None:
        return None
    try:
        return fresnel.ior_value(v)
    except KeyError:
        raise ConversionError(f"unknown IOR preset {v!r} for {key}", obj.loc)


def _set(params, key, v):
    if v is not None:
        params[key] = v


def _roughness(obj, ctx, params, rough: bool, default_alpha=_ROUGH_DEFAULT_ALPHA):
    a = value(obj, "alpha", ctx, "float")
    au = value(obj, "alpha_u", ctx, "float")
    av = value(obj, "alpha_v", ctx, "float")
    if a is None and au is None and av is None:
        if rough:
            params["alpha_u"] = params["alpha_v"] = default_alpha
    elif a is not None:
        params["alpha_u"] = params["alpha_v"] = a
    else:
        params["alpha_u"] = au if au is not None else default_alpha
        params["alpha_v"] = av if av is not None else default_alpha
    d = obj.value("distribution")
    if d is not None:
        d = d.lower()
        if d == "as":   # 0.x anisotropic Ashikhmin-Shirley: the nearest microfacet model
            ctx.warn("approximated-material", f"{obj.type}: distribution 'as' read as ggx", obj.loc)
            d = "ggx"
        params["distribution"] = d


def _conductor(obj, ctx, params):
    eta, k = value(obj, "eta", ctx), value(obj, "k", ctx)
    material = obj.value("material")
    if eta is not None or k is not None:
        _set(params, "eta", eta)
        _set(params, "k", k)
    else:
        preset = material or "none"
        params["preset"] = preset
        if preset != "none":
            try:
                params["eta"], params["k"] = spectra.conductor_preset(preset)
            except KeyError:
                ctx.warn("approximated-material", f"conductor preset {preset!r} has no tabulated data here; "
                         "kept by name only", obj.loc)
    _set(params, "specular_reflectance", value(obj, "specular_reflectance", ctx))
    ext = _ior(obj, "ext_eta", ctx)
    if ext is not None and ext != 1.0:
        ctx.warn("unsupported-parameter", f"{obj.type}: ext_eta {ext} kept only in the source record", obj.loc)


def _as_rgb(v):
    """A number or a 1- or 3-tuple as three floats (a number stands for a grey), as numpy would
    broadcast it; pure Python because these are scalars and numpy's call cost dominated the import."""
    if isinstance(v, (int, float)):
        f = float(v)
        return f, f, f
    if isinstance(v, tuple):
        if len(v) == 3:
            return float(v[0]), float(v[1]), float(v[2])
        if len(v) == 1:
            f = float(v[0])
            return f, f, f
    raise ValueError("not a number or colour")


_DEFAULT_RGB: dict = {}       # (kind, parameter) -> the canonical default as three floats, or None


def _default_rgb(kind, k, d):
    key = (kind, k)
    if key not in _DEFAULT_RGB:
        try:
            _DEFAULT_RGB[key] = _as_rgb(d)
        except (TypeError, ValueError):
            _DEFAULT_RGB[key] = None
    return _DEFAULT_RGB[key]


def _drop_canonical_defaults(kind, params) -> None:
    """A value equal to the canonical default (which here is also Mitsuba's) sets nothing."""
    defaults = MATERIAL_PARAMS.get(kind, {})
    for k in list(params):
        d, v = defaults.get(k), params[k]
        if isinstance(v, str) and v == d:
            del params[k]
            continue
        if d is None or isinstance(d, str) or not isinstance(v, (int, float, tuple)):
            continue
        b = _default_rgb(kind, k, d)
        if b is None:
            continue
        try:
            a = _as_rgb(v)
        except (TypeError, ValueError):
            continue
        # channel by channel (not tuple ==, which calls a NaN equal to itself)
        if a[0] == b[0] and a[1] == b[1] and a[2] == b[2]:
            del params[k]


def _phong_ward(obj, ctx, params, t: str) -> str:
    """0.x ``phong`` / ``ward`` (diffuse plus a Fresnel-free glossy lobe) read as the nearest
    canonical material, a rough plastic: the diffuse reflectance kept, the coat's index chosen so
    that its normal-incidence reflectance is the lobe's specular reflectance (its largest channel,
    the others as a tint), Beckmann alpha from the exponent (phong) or Ward's alphas, which are
    RMS slopes as Beckmann's are (ward).  Mitsuba 0.6 writes the source record back unchanged."""
    kd, ks = value(obj, "diffuse_reflectance", ctx), value(obj, "specular_reflectance", ctx)
    params["reflectance"] = 0.5 if kd is None else kd             # Mitsuba 0.6's defaults
    ks = 0.2 if ks is None else ks
    if isinstance(ks, (int, float, tuple)):
        peak = float(np.max(ks))
        params["int_ior"] = float(fresnel.ior_from_r0(peak)) if peak > 0 else 1.0
        if np.ptp(np.atleast_1d(ks)) > 0:
            params["specular_reflectance"] = tuple(float(c) / peak for c in ks)
    else:
        params["specular_reflectance"] = ks
        ctx.warn("approximated-material", f"{t}: textured specular reflectance used as the coat's tint",
                 obj.loc)
    if t == "phong":
        e = value(obj, "exponent", ctx, "float")
        if not isinstance(e, (int, float)):
            if e is not None:
                ctx.warn("approximated-material", "phong: textured exponent read as 30", obj.loc)
            e = 30.0
        params["alpha_u"] = params["alpha_v"] = float(roughness.phong_exponent_to_alpha(e))
    else:
        for k in ("alpha_u", "alpha_v"):
            a = value(obj, k, ctx, "float")
            params[k] = 0.1 if a is None else a
        obj.has("variant")       # ward / ward-duer / balanced: one lobe shape here
    ctx.warn("approximated-material", f"{t} read as a rough plastic (its Fresnel-free lobe becomes a "
             "Fresnel coat of the same normal reflectance)", obj.loc)
    return "coated_diffuse"


def convert(obj, ctx, parent: str = "") -> str:
    """Convert a ``<bsdf>`` object (once) and return the canonical material name.
    An anonymous nested bsdf is named after its plugin type (``diffuse.002``)."""
    key = id(obj)
    if key in ctx.material_names:
        return ctx.material_names[key]
    base = obj.id or obj.type or "bsdf"     # ``parent`` kept for a later naming after the parent
    name = ctx.unique_name(ctx.scene.materials, base)
    ctx.material_names[key] = name
    ctx.scene.materials[name] = Material(name, "passthrough")   # placeholder against cycles
    t = obj.type.lower()
    params: dict = {}
    children: list = []
    kind = None

    def inner(i=0):
        subs = obj.children("bsdf")
        if len(subs) <= i:
            raise ConversionError(f"{obj.type} needs a nested bsdf", obj.loc)
        return convert(subs[i], ctx, name)

    if t in ("diffuse", "roughdiffuse"):
        kind = "diffuse"
        _set(params, "reflectance", value(obj, "reflectance", ctx))
        if t == "roughdiffuse":
            a = value(obj, "alpha", ctx, "float")
            params["alpha"] = 0.2 if a is None else a
    elif t in ("dielectric", "roughdielectric", "thindielectric"):
        rough = t == "roughdielectric"
        kind = {"dielectric": "dielectric", "roughdielectric": "rough_dielectric",
                "thindielectric": "thin_dielectric"}[t]
        _set(params, "int_ior", _ior(obj, "int_ior", ctx))
        _set(params, "ext_ior", _ior(obj, "ext_ior", ctx))
        if obj.has("eta"):
            params["int_ior"] = obj.value("eta")
            params["ext_ior"] = 1.0
        _set(params, "specular_reflectance", value(obj, "specular_reflectance", ctx))
        _set(params, "specular_transmittance", value(obj, "specular_transmittance", ctx))
        if rough:
            _roughness(obj, ctx, params, True)
            obj.has("sample_visible")
        elif obj.has("alpha"):
            ctx.warn("unsupported-parameter", f"{obj.type}: alpha ignored (smooth plugin)", obj.loc)
    elif t in ("conductor", "roughconductor"):
        kind = "conductor"
        _conductor(obj, ctx, params)
        if t == "roughconductor":
            _roughness(obj, ctx, params, True)
            obj.has("sample_visible")
        elif obj.has("alpha"):
            ctx.warn("unsupported-parameter", f"{obj.type}: alpha ignored (smooth plugin)", obj.loc)
    elif t in ("plastic", "roughplastic"):
        kind = "coated_diffuse"
        _set(params, "reflectance", value(obj, "diffuse_reflectance", ctx))
        _set(params, "int_ior", _ior(obj, "int_ior", ctx))
        _set(params, "ext_ior", _ior(obj, "ext_ior", ctx))
        _set(params, "specular_reflectance", value(obj, "specular_reflectance", ctx))
        obj.has("nonlinear")    # a Mitsuba-only switch: kept in the source record for Mitsuba writers
        if t == "roughplastic":
            _roughness(obj, ctx, params, True)
    elif t in ("coating", "roughcoating"):
        base = obj.children("bsdf")
        if base and base[0].type.lower() in ("conductor", "roughconductor"):
            kind = "coated_conductor"
            cond: dict = {}
            _conductor(base[0], ctx, cond)
            _roughness(base[0], ctx, cond, base[0].type.lower() == "roughconductor")
            params.update({k: v for k, v in cond.items() if k in ("eta", "k", "preset", "alpha_u", "alpha_v")})
            ior = _ior(obj, "int_ior", ctx)
            params["int_ior"] = 1.5046 if ior is None else ior     # Mitsuba's default (bk7), not 1.5
            if t == "roughcoating":
                a = value(obj, "alpha", ctx, "float")
                params["coat_alpha"] = _ROUGH_DEFAULT_ALPHA if a is None else a
            _set(params, "thickness", value(obj, "thickness", ctx, "float"))
        else:
            obj.passthrough = True
            kind = "passthrough"
            children = [inner()]
            ctx.warn("approximated-material", f"{obj.type} over a non-conductor kept as a pass-through", obj.loc)
    elif t == "difftrans":
        kind = "diffuse_transmission"
        tr = value(obj, "transmittance", ctx)
        params["transmittance"] = 0.5 if tr is None else tr
        params["reflectance"] = (0.0, 0.0, 0.0)
    elif t == "twosided":
        kind = "two_sided"
        children = [inner()] + ([inner(1)] if len(obj.children("bsdf")) > 1 else [])
    elif t == "mask":
        kind = "mask"
        op = value(obj, "opacity", ctx, "float")
        params["opacity"] = 0.5 if op is None else op
        children = [inner()]
    elif t == "blendbsdf":
        kind = "mix"
        _set(params, "weight", value(obj, "weight", ctx, "float"))
        children = [inner(0), inner(1)]
    elif t == "mixturebsdf":
        kind = "mix"
        w = [float(x) for x in str(obj.value("weights", "")).replace(",", " ").split()]
        subs = obj.children("bsdf")
        if len(subs) != 2 or len(w) != 2 or sum(w) <= 0:
            obj.passthrough = True
            kind = "passthrough"
            children = [convert(s, ctx, name) for s in subs]
            ctx.warn("approximated-material", "mixturebsdf with other than two weighted bsdfs kept as pass-through",
                     obj.loc)
        else:
            params["weight"] = w[1] / (w[0] + w[1])
            if abs(w[0] + w[1] - 1) > 1e-6:
                ctx.warn("approximated-material", "mixturebsdf weights not summing to 1 renormalised", obj.loc)
            children = [inner(0), inner(1)]
    elif t == "bumpmap":
        kind = "bump"
        tex = obj.children("texture")
        if tex:
            params["height"] = TextureRef(textures.convert(tex[0], ctx, "float"))
        _set(params, "scale", obj.value("scale"))
        children = [inner()]
    elif t == "normalmap":
        kind = "normal_map"
        n = value(obj, "normalmap", ctx) or (TextureRef(textures.convert(obj.children("texture")[0], ctx))
                                              if obj.children("texture") else None)
        _set(params, "normal", n)
        children = [inner()]
    elif t in ("principled", "principledthin"):
        kind = "principled"
        for src, dst, vt in (("base_color", "base_color", "color"), ("roughness", "roughness", "float"),
                             ("metallic", "metallic", "float"), ("specular", "specular", "float"),
                             ("eta", "ior", "float"), ("spec_trans", "transmission", "float"),
                             ("anisotropic", "anisotropic", "float"), ("sheen", "sheen", "float"),
                             ("clearcoat", "clearcoat", "float"), ("clearcoat_gloss", "clearcoat_gloss", "float")):
            _set(params, dst, value(obj, src, ctx, vt))
        if "base_color" not in params:
            params["base_color"] = 0.5      # Mitsuba's default, not the canonical 0.8
        if "clearcoat_gloss" in params:
            ctx.warn("approximated-material", "principled clearcoat_gloss kept as given (no canonical inverse)",
                     obj.loc)
            params.pop("clearcoat_gloss")
        if t == "principledthin":
            ctx.warn("approximated-material", "principledthin read as principled", obj.loc)
    elif t in ("phong", "ward"):
        kind = _phong_ward(obj, ctx, params, t)
    elif t == "measured":
        kind = "measured"
        params["filename"] = ctx.file(obj)
    elif t == "null":
        kind = "interface"
    else:
        obj.passthrough = True
        kind = "passthrough"
        children = [convert(s, ctx, name) for s in obj.children("bsdf")]
        ctx.warn("unsupported-plugin", f"bsdf type {obj.type!r} kept as a pass-through record", obj.loc)
    _drop_canonical_defaults(kind, params)
    mat = Material(name, kind, params, children, obj.record())
    ctx.scene.materials[name] = mat
    return name
