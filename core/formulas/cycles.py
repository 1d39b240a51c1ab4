"""Blender / Cycles conventions not in ``lights.py``: area-light area, mesh emission
strength, bounces, depth of field (light watts and spot cones: ``formulas.lights``).

Facts (Blender 5.0 Cycles source, ``intern/cycles/scene/light.cpp`` and
``intern/cycles/blender/camera.cpp``; Blender manual "Light Objects"):

* Area lights: A = ``size * size_y`` (square/rectangle) or ``pi/4 size * size_y``
  (disk/ellipse); emission only on the local -Z side.
* Emission shader on a mesh, and the world Background: radiance ``L = strength * c``.
* ``max_bounces`` B: B = 0 renders direct lighting only, so B = max_depth - 2 in
  the canonical (Mitsuba) path-segment count; max_depth = -1 (unbounded) and
  values above Cycles' 1024 map to 1024, max_depth 1 (emitters only) is not
  expressible (0 is the nearest).
* Depth of field: aperture radius ``r = 0.5 * lens_mm * 1e-3 / fstop`` (scene
  units = metres; ``camera.cpp``: ``aperturesize = 0.5 * lens * 1e-3 / fstop``).

All maps are exact algebra (one or two roundings, <= 4 ulp) on their domain:
strengths >= 0; sizes > 0; fstop > 0.
"""
from __future__ import annotations

import math

CYCLES_MAX_BOUNCES = 1024


def area_light_area(shape: str, size: float, size_y: float) -> float:
    """Area of a Blender area light of ``shape`` (SQUARE, RECTANGLE, DISK, ELLIPSE)."""
    sy = size if shape in ("SQUARE", "DISK") else size_y
    a = size * sy
    return a * math.pi / 4.0 if shape in ("DISK", "ELLIPSE") else a


def emission_strength_to_radiance(strength: float) -> float:
    """Cycles Emission shader (on a mesh) strength S -> radiance ``S`` (times its colour).

    Measured with Cycles 5.0.1 (``tests/test_blender_render.py``): an emitter of
    strength 6 seen directly renders 6.0 (+-10% at 32x32), and an emitting disk lights a
    diffuse floor to ``rho E / pi`` with ``E = pi S R^2/(h^2+R^2)`` within 3%: there is
    no 1/pi between strength and radiance (``lights.blender_emission_strength_to_radiance``
    delegates here).
    """
    return float(strength)


def radiance_to_emission_strength(radiance: float) -> float:
    """Inverse of :func:`emission_strength_to_radiance`."""
    return float(radiance)


def max_depth_to_bounces(max_depth: int) -> int:
    """Canonical ``max_depth`` (path segments) -> Cycles ``max_bounces``: ``max_depth - 2``."""
    if max_depth is None or max_depth < 0:
        return CYCLES_MAX_BOUNCES
    return min(max(int(max_depth) - 2, 0), CYCLES_MAX_BOUNCES)


def bounces_to_max_depth(bounces: int) -> int:
    """Inverse of :func:`max_depth_to_bounces`: ``B + 2``."""
    return int(bounces) + 2


def fstop_for_lens_radius(lens_radius: float, lens_mm: float) -> float:
    """Thin-lens radius (m) -> Blender f-stop for focal length ``lens_mm``: ``0.5 lens 1e-3 / r``."""
    return 0.5 * lens_mm * 1e-3 / lens_radius


def lens_radius_for_fstop(fstop: float, lens_mm: float) -> float:
    """Inverse of :func:`fstop_for_lens_radius`."""
    return 0.5 * lens_mm * 1e-3 / fstop


# --- pixel filter ------------------------------------------------------------------------
# Facts measured with Cycles 5.0.1 (an emitting half-plane whose edge lies on a pixel centre,
# orthographic camera, 2048 spp, no denoising; the pixel one to the side reads P(X > 1) of the
# filter): BOX is one pixel wide whatever ``filter_width`` says (0.4995 / 0.0 at the edge for
# widths 1 and 2); GAUSSIAN of width w has sigma w/4 (P = 0.0039 and 0.0913 for w = 1.5 and 3,
# sigma 0.376 and 0.750) with support +-w; BLACKMAN_HARRIS of width w spans +-w (P = 0.0063
# and 0.1187, the Blackman-Harris window over +-w gives 0.0062 and 0.1186).

#: Cycles' default pixel filter (a new scene's ``pixel_filter_type``, ``filter_width``)
CYCLES_DEFAULT_FILTER = ("BLACKMAN_HARRIS", 1.5)


#: Mitsuba's ``tent`` (0.6 and 3) has radius 1 px unless set (Mitsuba 3.9.1: ``load_dict({"type":
#: "tent"}).radius()`` is 1.0); pbrt's ``triangle`` defaults to 2 (core.scene.FILTER_RADIUS)
TENT_DEFAULT_RADIUS = 1.0


def _filter_radius(kind: str, params: dict) -> float:
    from ..scene import FILTER_RADIUS
    for key in ("radius_x", "radius", "radius_y"):
        if key in params:
            return float(params[key])
    if kind == "tent":
        return TENT_DEFAULT_RADIUS
    return FILTER_RADIUS.get(kind, 2.0 if kind != "blackmanharris" else 1.5)


def _gaussian_sigma(params: dict) -> float:
    """The standard deviation of a canonical gaussian: ``sigma`` (pbrt-v4), ``stddev``
    (Mitsuba), or pbrt-v3's falloff ``alpha`` (exp(-alpha x^2): sigma = 1/sqrt(2 alpha)); 0.5,
    the default of all three (v3 alpha 2), when none is set."""
    if "sigma" in params:
        return float(params["sigma"])
    if "stddev" in params:
        return float(params["stddev"])
    if "alpha" in params and float(params["alpha"]) > 0:
        return 1.0 / math.sqrt(2.0 * float(params["alpha"]))
    return 0.5


def pixel_filter_to_cycles(kind: str, params: dict) -> tuple:
    """Canonical pixel filter -> (Cycles ``pixel_filter_type``, ``filter_width``, note); note is
    "" when Cycles' filter is the same function, else what differs.

    box radius 0.5 -> BOX (exact); gaussian sigma s, radius r -> GAUSSIAN width 4 s (the same
    Gaussian; exact when r = 4 s, as Mitsuba's and pbrt-v3's defaults are, else truncated at 4 s
    instead of r); blackmanharris radius r -> BLACKMAN_HARRIS width r (exact); triangle of radius
    r -> GAUSSIAN of its standard deviation r/sqrt(6); every other kind (mitchell, sinc, lanczos,
    catmullrom) -> BLACKMAN_HARRIS over the same radius.  Domain: radius > 0, sigma > 0."""
    params = params or {}
    r = _filter_radius(kind, params)
    if kind == "box":
        return "BOX", 1.0, "" if abs(r - 0.5) < 1e-9 else f"box of radius {r:g} shown as Cycles' 1-pixel box"
    if kind == "gaussian":
        s = _gaussian_sigma(params)
        note = "" if abs(r - 4.0 * s) <= 1e-6 * r else f"gaussian truncated at 4 sigma = {4 * s:g} px, not {r:g}"
        return "GAUSSIAN", 4.0 * s, note
    if kind == "blackmanharris":
        return "BLACKMAN_HARRIS", r, ""
    if kind in ("triangle", "tent"):
        return "GAUSSIAN", 4.0 * r / math.sqrt(6.0), f"triangle filter shown as a Gaussian of its deviation"
    return "BLACKMAN_HARRIS", r, f"{kind or 'unknown'} filter shown as Cycles' Blackman-Harris of radius {r:g}"


def cycles_to_pixel_filter(filter_type: str, width: float) -> tuple:
    """Inverse of :func:`pixel_filter_to_cycles` for Cycles' own filters: (kind, params)."""
    if filter_type == "BOX":
        return "box", {"radius": 0.5}
    if filter_type == "GAUSSIAN":
        return "gaussian", {"radius": float(width), "sigma": float(width) / 4.0}
    return "blackmanharris", {"radius": float(width)}


# --- light paths: per-kind bounce limits -------------------------------------------------
# Facts: Cycles 5.0 caps a path by kind besides its total (``scene.cycles.diffuse_bounces``,
# ``glossy_bounces``, ``transmission_bounces``, ``volume_bounces``, ``transparent_max_bounces``;
# defaults 4 / 4 / 12 / 0 / 8, ``intern/cycles/blender/addon/properties.py``) and, by default,
# clamps indirect samples at 10 (``sample_clamp_indirect``) and blurs glossy paths after a
# diffuse bounce (``blur_glossy`` 1.0): both biases that no source renderer applies.
# LuxCore 2.11 ends a path at a vertex whose BSDF can scatter a kind whose count has reached
# its cap: ``depth + 1 >= total``, or ``diffuseDepth + 1 >= path.pathdepth.diffuse`` when the
# BSDF can scatter diffusely, and likewise glossy and specular (slg ``PathDepthInfo::
# IsLastPathVertex``); and that last vertex samples no light unless it is the first ("I avoid to
# do DL on the last vertex", slg ``PathTracer::RenderSample``): it adds only the emission its
# predecessor's BSDF sample hit.  So a cap c >= 2 lets light bounce c - 2 times off its kind
# (Cycles: 0 bounces = direct lighting only).  Measured: luxcore cornell (all matte, total 5,
# diffuse cap 4) in Cycles with diffuse_bounces 2 has mean x1.000 of LuxCore's and renders
# 30.49 dB aligned against floor 30.10 (diffuse_bounces 4: x1.068, 26.61 dB).

def uniform_bounces(max_bounces: int) -> dict:
    """Cycles light-path settings for a source that caps only the total path length: every
    per-kind limit at the total (Cycles' defaults 4 diffuse / 4 glossy would cut a Mitsuba or
    pbrt path short), no indirect clamp, no glossy blur.  Exact (the same paths are traced)."""
    b = int(max_bounces)
    return {"diffuse_bounces": b, "glossy_bounces": b, "transmission_bounces": b,
            "volume_bounces": b, "transparent_max_bounces": max(b, 8),
            "sample_clamp_indirect": 0.0, "blur_glossy": 0.0}


def luxcore_cap_to_bounces(cap: int) -> int:
    """A LuxCore path depth (total or per kind) -> the bounces light makes: ``max(c - 2, 0)``
    (the last vertex samples no light; depth 1 and 2 both render direct lighting only)."""
    return max(int(cap) - 2, 0)


def luxcore_caps_to_bounces(max_bounces: int, total: int, diffuse: int, glossy: int, specular: int) -> tuple:
    """LuxCore path depths (``path.pathdepth.total/diffuse/glossy/specular``) -> (Cycles
    light-path settings, note), Cycles' total kept at ``max_bounces`` (the canonical depth's):
    each kind's limit is :func:`luxcore_cap_to_bounces` of the smaller of its cap and the total,
    never above ``max_bounces``.  Specular (mirror and clear refraction) -> Cycles' transmission
    limit, a mirror bounce counting as glossy in Cycles.  Note, "" when exact: LuxCore ends the
    path at a vertex whose BSDF *can* scatter a capped kind (a coated diffuse stops at either
    cap), Cycles when the sampled kind exceeds its limit, and a path mixing kinds is held to
    LuxCore's total only through ``max_bounces``; the two agree on purely diffuse or purely
    glossy surfaces.  Domain: depths >= 1."""
    tot = int(max_bounces)
    kinds = {k: min(luxcore_cap_to_bounces(min(v, total)), tot) for k, v in
             (("diffuse_bounces", diffuse), ("glossy_bounces", glossy), ("transmission_bounces", specular))}
    out = uniform_bounces(tot)
    out.update(kinds)
    capped = [k.split("_")[0] for k, v in kinds.items() if v < tot]
    note = "" if not capped else ("LuxCore's path depths shown as Cycles' " + "/".join(capped) +
                                  " bounce limits (LuxCore stops at a surface that can scatter a capped kind)")
    return out, note


# --- LuxCore sky2 as Cycles' Hosek-Wilkie sky ----------------------------------------------
#: Cycles' Hosek-Wilkie Sky Texture (strength 1) over LuxCore 2.11's sky2 (gain 1), both the
#: Hosek-Wilkie model: measured pixel by pixel (64x48, 90 deg camera 19 deg above the horizon,
#: Cycles' ground albedo 0 as LuxCore's default) at sun (0.3, 0.4, 0.6), turbidity 2.2: mean
#: 1.40e-5 / 1.40e-5 / 1.38e-5 (R/G/B), per-pixel spread 5-7%; sun (-0.5, 0.7, 0.25), turbidity 5:
#: 1.47e-5 / 1.43e-5 / 1.39e-5, spread 10-12%.  (Cycles' Preetham at the measured sky2 irradiance
#: instead: per-pixel spread 14-22%, mean 0.90-0.99.)  Bound: ~5% on the mean, ~12% per direction.
CYCLES_HOSEK_PER_LUXCORE_SKY2 = 1.41e-5


# --- BSDF factors and Schlick coats (helper cycles-rows, session 4) -------------------------------

def factor_as_mix_weight(scale: float) -> float:
    """A BSDF times a grey factor ``s`` -> the Mix Shader factor ``1 - s`` between that BSDF
    (first input) and a black Diffuse BSDF (second): ``(1 - f) B + f 0 = s B``.

    Fact (Cycles 5.0 ``svm_node_mix_closure``: the two closures get weights ``1 - f`` and ``f``;
    a closure of zero weight is dropped, so the black Diffuse adds neither energy nor a sampled
    lobe).  Exact for ``0 <= s <= 1`` (Mitsuba's ``specular_reflectance`` on a conductor: "factor
    that modulates the specular reflection component"); values outside are clamped (the Mix
    factor is clamped to [0, 1])."""
    return min(max(1.0 - float(scale), 0.0), 1.0)


def schlick_f0(ior: float) -> float:
    """Normal-incidence reflectance of a dielectric interface of relative IOR ``n``:
    ``((n - 1) / (n + 1))^2`` (Fresnel at cos = 1; exact).  Domain ``n > 0``."""
    n = float(ior)
    return ((n - 1.0) / (n + 1.0)) ** 2


#: Cycles' Metallic BSDF in "F82" mode: ``F(c) = F0 + (1 - F0)(1 - c)^5 - b c (1 - c)^6`` with
#: ``b`` chosen so that F at cos = 1/7 is the Schlick value times Edge Tint (Cycles 5.0
#: ``bsdf_microfacet.h`` ``fresnel_f82tint``: ``b = F_schlick(1/7) * 7 / (6/7)^5 * (1 - f82)``).
#: An Edge Tint of white gives b = 0: Schlick's Fresnel per channel, evaluated at the microfacet
#: normal -- LuxCore glossy2's coat (slg ``glossy2.cpp``: ``FresnelTexture::SchlickEvaluate(ks,
#: VdotH)``, Schlick distribution = GGX of alpha u).
SCHLICK_EDGE_TINT = (1.0, 1.0, 1.0)


def schlick_coat_colours(ior: float, tint, base):
    """A coat of relative IOR ``ior`` tinted by ``tint`` over a diffuse ``base`` -> (Schlick F0
    per channel, the base's colour under it): ``F0 = schlick_f0(ior) * tint`` (the tint is the
    coat's normal-incidence reflectance factor: exact at cos = 1; LuxCore's glossy2 ks) and
    ``base * (1 - F0)`` (glossy2 weighs its base by ``1 - S(VdotH)``; ``S`` taken at normal
    incidence: exact at cos = 1, the base too bright by ``S(c) - F0`` towards grazing).  Both
    clamped to [0, 1].  Domain: ior > 0, tint and base RGB >= 0."""
    f = schlick_f0(ior)
    f0 = tuple(min(max(f * float(t), 0.0), 1.0) for t in tint)
    under = tuple(min(max(float(b) * (1.0 - c), 0.0), 1.0) for b, c in zip(base, f0))
    return f0, under


# --- sphere lights (helper blender-lights, session 4) --------------------------------------------

def sphere_radiance_to_point_watts(radiance: float, radius: float) -> float:
    """A uniform sphere emitter of radius ``r`` and radiance ``L`` -> the power ``P`` of a
    Cycles point light of radius ``r`` with ``use_soft_falloff`` off: ``P = 4 pi^2 r^2 L``.

    Fact (Cycles 5.0 ``scene/light.cpp``: a point light's strength is divided by ``4 pi`` (the
    intensity ``P / (4 pi)``, as for a radius 0) and by the disk area ``pi r^2`` the sphere
    shows from afar: the sphere's radiance is ``P / (4 pi^2 r^2)``; a Lambertian sphere of
    radiance L emits ``L pi 4 pi r^2``).  Measured by rendering (Cycles 5.0.1, 48x48, 64 spp,
    ``tests/test_blender_sphere_lights.py``): r 0.5, P 100 W seen directly renders 10.1321 against
    ``100 / pi^2`` = 10.1321; the object's scale does not scale the radius (the same image at
    scale 2).  With ``use_soft_falloff`` on (Blender's default) the light is not a uniform sphere
    (its irradiance near the sphere is softened).  Exact algebra; domain ``r > 0``, ``L >= 0``."""
    r = float(radius)
    if r <= 0:
        raise ValueError("sphere light of radius <= 0")
    return 4.0 * math.pi * math.pi * r * r * float(radiance)


def point_watts_to_sphere_radiance(power: float, radius: float) -> float:
    """Inverse of :func:`sphere_radiance_to_point_watts`: ``L = P / (4 pi^2 r^2)``."""
    r = float(radius)
    if r <= 0:
        raise ValueError("sphere light of radius <= 0")
    return float(power) / (4.0 * math.pi * math.pi * r * r)
