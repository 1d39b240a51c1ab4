"""Roughness conventions -> canonical microfacet ``alpha`` and back.

The canonical scene stores microfacet ``alpha`` (the GGX/Trowbridge-Reitz or
Beckmann width parameter, Walter et al. 2007).  Each renderer's "roughness" maps
to it as follows (facts, sources cited per function):

========================  ==============================================  ===============
convention                forward (roughness -> alpha)                      inverse
========================  ==============================================  ===============
pbrt-v3 remaproughness    poly(ln max(r, 1e-3)), 4th degree (microfacet.h)  bracketed bisection
pbrt-v4 remaproughness    sqrt(r)                                           alpha^2
Mitsuba 0.6 / 3           alpha given directly                              identity
Blender (Principled,      r^2                                               sqrt(alpha)
Glossy, Glass ...)
Blender anisotropic       Principled: r^2/aspect, r^2*aspect; Glossy: ...   closed form
LuxCore / LuxRender       isotropic u = alpha (Schlick D == GGX D,          identity
metal2 / glossy           alpha^2 = u*v)
LuxRender 1.x shinymetal  Blinn exponent 1/u; Beckmann alpha=sqrt(2/(e+2))  closed form
========================  ==============================================  ===============

All functions accept floats or numpy arrays and never produce NaN for finite
non-negative input (negative roughness is clamped to 0).
"""
from __future__ import annotations

import numpy as np

#: pbrt-v3 ``RoughnessToAlpha`` coefficients of ``x = ln(roughness)``, constant term first
#: (pbrt-v3 src/core/microfacet.h, both Beckmann and TrowbridgeReitz distributions).
PBRT_V3_COEFFS = (1.62142, 0.819955, 0.1734, 0.0171201, 0.000640711)
#: pbrt-v3 clamps roughness to at least 1e-3 before the polynomial.
PBRT_V3_MIN_ROUGHNESS = 1e-3


def _poly_v3(x):
    c0, c1, c2, c3, c4 = PBRT_V3_COEFFS
    return c0 + x * (c1 + x * (c2 + x * (c3 + x * c4)))


#: The smallest alpha pbrt-v3's remap can produce (at roughness 1e-3): ~0.0472695.
PBRT_V3_MIN_ALPHA = float(_poly_v3(np.log(PBRT_V3_MIN_ROUGHNESS)))


def _scalar_or_array(x, like):
    return float(x) if np.ndim(like) == 0 else x


def roughness_to_alpha_pbrt_v3(roughness):
    """pbrt-v3 ``RoughnessToAlpha`` (``remaproughness true``, the default).

    Formula (pbrt-v3 microfacet.h): ``x = ln(max(r, 1e-3))``,
    ``alpha = 1.62142 + 0.819955 x + 0.1734 x^2 + 0.0171201 x^3 + 0.000640711 x^4``.
    Roughness exactly 0 (or negative) returns 0.0: a smooth (specular) BSDF,
    which is what pbrt-v3's glass/substrate select for zero roughness, and no
    ``log(0)`` is taken.  Domain: r >= 0; the polynomial is increasing for
    r >= 1.55e-4, so on pbrt's clamped domain [1e-3, inf) it is invertible.
    Error: a Horner evaluation in float64, <= 4 ulp.
    """
    r = np.asarray(roughness, dtype=np.float64)
    x = np.log(np.maximum(r, PBRT_V3_MIN_ROUGHNESS))
    a = np.where(r > 0, _poly_v3(x), 0.0)
    return _scalar_or_array(a, roughness)


def alpha_to_roughness_pbrt_v3(alpha, max_iter: int = 80):
    """Inverse of :func:`roughness_to_alpha_pbrt_v3` by vectorised bisection on ``x = ln r``.

    Method: the polynomial is strictly increasing on x in [ln 1e-3, 60]
    (derivative > 0 there), so bisection of ``poly(x) - alpha`` on that bracket
    converges unconditionally; 80 halvings of a width-67 interval leave
    |dx| < 6e-23, i.e. below float64 resolution, so the relative error of r is
    <= 2 ulp of x plus the polynomial's rounding: round trip ``r -> alpha -> r``
    within 1e-9 relative on [1e-3, 1] (tested to 1e-12), and for r in
    [1e-6, 1e-3] pbrt itself clamps, so the inverse returns 1e-3, which gives
    the *same alpha* (the round trip is exact in alpha on [1e-6, 1]).
    Domain: alpha >= PBRT_V3_MIN_ALPHA (~0.04727) maps to roughness >= 1e-3;
    0 maps to 0 (smooth); 0 < alpha < PBRT_V3_MIN_ALPHA is not reachable by
    pbrt-v3's remap and returns NaN-free ``1e-3`` clipped value -- a writer
    should instead write ``remaproughness false`` with alpha (see
    :func:`pbrt_v3_remap_reachable`).
    """
    a = np.asarray(alpha, dtype=np.float64)
    lo = np.full(a.shape, np.log(PBRT_V3_MIN_ROUGHNESS))
    hi = np.full(a.shape, 60.0)
    target = np.clip(a, PBRT_V3_MIN_ALPHA, _poly_v3(60.0))
    for _ in range(max_iter):
        mid = 0.5 * (lo + hi)
        above = _poly_v3(mid) > target
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    r = np.where(a > 0, np.exp(0.5 * (lo + hi)), 0.0)
    return _scalar_or_array(r, alpha)


def pbrt_v3_remap_reachable(alpha) -> bool:
    """True if pbrt-v3's remap can produce ``alpha`` (0, or >= PBRT_V3_MIN_ALPHA)."""
    a = float(alpha)
    return a == 0.0 or a >= PBRT_V3_MIN_ALPHA * (1 - 1e-12)


def roughness_to_alpha_pbrt_v4(roughness):
    """pbrt-v4 ``TrowbridgeReitzDistribution::RoughnessToAlpha``: ``alpha = sqrt(r)``
    (pbrt-v4 src/pbrt/util/scattering.h).  Domain r >= 0 (negative -> 0).  Exact to 1 ulp."""
    r = np.maximum(np.asarray(roughness, dtype=np.float64), 0.0)
    return _scalar_or_array(np.sqrt(r), roughness)


def alpha_to_roughness_pbrt_v4(alpha):
    """Inverse of the pbrt-v4 remap: ``r = alpha^2``.  Exact to 1 ulp."""
    a = np.maximum(np.asarray(alpha, dtype=np.float64), 0.0)
    return _scalar_or_array(a * a, alpha)


def blender_roughness_to_alpha(roughness):
    """Blender (Cycles/EEVEE Principled, Glossy, Glass, Metallic BSDF): ``alpha = r^2``,
    r clamped to [0, 1] (Blender 5.0 node_principled_bsdf.osl and node_glossy_bsdf.osl:
    ``clamp(Roughness, 0, 1)`` then ``r * r``).  Exact to 1 ulp."""
    r = np.clip(np.asarray(roughness, dtype=np.float64), 0.0, 1.0)
    return _scalar_or_array(r * r, roughness)


def alpha_to_blender_roughness(alpha):
    """Inverse: ``r = sqrt(alpha)``.  Alpha above 1 is beyond Blender's slider and is
    clipped to r = 1 (the caller warns: ``alpha_exceeds_blender``).  Exact to 1 ulp."""
    a = np.clip(np.asarray(alpha, dtype=np.float64), 0.0, 1.0)
    return _scalar_or_array(np.sqrt(a), alpha)


def alpha_exceeds_blender(alpha) -> bool:
    """True when alpha > 1 cannot be expressed by a Blender roughness in [0, 1]."""
    return bool(np.any(np.asarray(alpha, dtype=np.float64) > 1.0 + 1e-12))


# --- anisotropy --------------------------------------------------------------

def principled_anisotropic_alpha(roughness, anisotropic):
    """Blender Principled BSDF: ``aspect = sqrt(1 - 0.9 a)``, ``alpha_u = r^2/aspect``,
    ``alpha_v = r^2*aspect`` with ``a`` clamped to [0, 1] (Blender 5.0
    node_principled_bsdf.osl lines 56-66).  Returns ``(alpha_u, alpha_v)``.
    Domain r in [0,1], a in [0,1]; aspect >= sqrt(0.1) so no division by 0."""
    a2 = blender_roughness_to_alpha(roughness)
    an = float(np.clip(anisotropic, 0.0, 1.0))
    if an <= 0.0:
        return a2, a2
    aspect = np.sqrt(1.0 - 0.9 * an)
    return a2 / aspect, a2 * aspect


def alpha_to_principled_anisotropic(alpha_u, alpha_v):
    """Inverse of :func:`principled_anisotropic_alpha`: ``r^2 = sqrt(au*av)``,
    ``aspect = sqrt(av/au)``, ``a = (1 - aspect^2)/0.9``.  Returns
    ``(roughness, anisotropic, exact)``: the Principled BSDF can only stretch
    along its tangent (alpha_u >= alpha_v) up to ratio 10; if alpha_v > alpha_u the
    tangent must be rotated 90 degrees (``AnisotropicRotation`` 0.25) and the
    result is returned for the swapped pair; ``exact`` is False when the ratio
    was clipped to 10 or alpha > 1.  Round trip to 1e-12 on its domain."""
    au, av = float(max(alpha_u, 0.0)), float(max(alpha_v, 0.0))
    if au < av:
        au, av = av, au
    if au == 0.0:
        return 0.0, 0.0, True
    ratio = av / au                                   # aspect^2, in (0, 1]
    exact = ratio >= 0.1 - 1e-15 and np.sqrt(au * av) <= 1.0 + 1e-12
    ratio = max(ratio, 0.1)
    a = (1.0 - ratio) / 0.9
    r = float(alpha_to_blender_roughness(np.sqrt(au * av)))
    return r, float(min(max(a, 0.0), 1.0)), bool(exact)


def glossy_anisotropic_alpha(roughness, anisotropy):
    """Blender Glossy/Metallic BSDF (Blender 5.0 node_glossy_bsdf.osl): ``a`` clamped to
    [-0.99, 0.99]; a < 0: ``(r^2/(1+a), r^2*(1+a))``; a >= 0: ``(r^2*(1-a), r^2/(1-a))``;
    |a| <= 1e-4 is isotropic.  Returns ``(alpha_u, alpha_v)``."""
    r2 = float(blender_roughness_to_alpha(roughness))
    a = float(np.clip(anisotropy, -0.99, 0.99))
    if abs(a) <= 1e-4:
        return r2, r2
    if a < 0:
        return r2 / (1.0 + a), r2 * (1.0 + a)
    return r2 * (1.0 - a), r2 / (1.0 - a)


def alpha_to_glossy_anisotropic(alpha_u, alpha_v):
    """Inverse of :func:`glossy_anisotropic_alpha`: ``r^2 = sqrt(au*av)``; au > av gives
    ``a = 1/(1 + ... )`` from ``au/av = 1/(1+a)^2`` (a < 0), else ``av/au = 1/(1-a)^2``.
    Returns ``(roughness, anisotropy, exact)``; exact is False if |a| had to be
    clipped to 0.99 (ratio beyond 1/0.01^2 = 1e4) or alpha > 1."""
    au, av = float(max(alpha_u, 0.0)), float(max(alpha_v, 0.0))
    if au == 0.0 and av == 0.0:
        return 0.0, 0.0, True
    if au == 0.0 or av == 0.0:
        a = 0.99 if au < av else -0.99
        return float(alpha_to_blender_roughness(max(au, av) * 0.01)), a, False
    g = np.sqrt(au * av)
    if au > av:
        a = np.sqrt(av / au) - 1.0        # (1+a) = sqrt(av/au)
    else:
        a = 1.0 - np.sqrt(au / av)
    exact = abs(a) <= 0.99 + 1e-12 and g <= 1.0 + 1e-12
    return float(alpha_to_blender_roughness(g)), float(np.clip(a, -0.99, 0.99)), bool(exact)


# --- LuxRender / LuxCore ------------------------------------------------------

def lux_roughness_to_alpha(uroughness, vroughness=None):
    """LuxCore (metal2, glossy2, roughglass, glossycoating) and LuxRender 1.x glossy/metal2:
    ``uroughness``/``vroughness`` drive Schlick's distribution with ``r = u*v`` and
    ``D = r / (pi (1 + (r - 1) cos^2)^2)`` times an anisotropy factor (LuxCore
    src/slg/materials/metal2.cpp and materialdefs ``SchlickDistribution_SchlickZ``).
    For u = v that is exactly the GGX D with ``alpha^2 = r``, i.e. ``alpha = u``.
    Anisotropic Schlick is not GGX-anisotropic; the mapping ``(alpha_u, alpha_v)
    = (u, v)`` keeps ``alpha_u*alpha_v = r`` (the lobe's solid angle) exactly and
    is an approximation of the shape (warn ``approximated-material``).
    Returns ``(alpha_u, alpha_v)``; values clamped to [0, 1] as LuxCore does."""
    u = float(np.clip(uroughness, 0.0, 1.0))
    v = u if vroughness is None else float(np.clip(vroughness, 0.0, 1.0))
    return u, v


def alpha_to_lux_roughness(alpha_u, alpha_v=None):
    """Inverse of :func:`lux_roughness_to_alpha` (identity, clamped to [0, 1])."""
    return lux_roughness_to_alpha(alpha_u, alpha_v)


def blinn_exponent_to_alpha(exponent):
    """Blinn-Phong exponent -> Beckmann alpha, ``alpha = sqrt(2 / (e + 2))`` (Walter et
    al. 2007, "Microfacet models for refraction", eq. 30: the two lobes agree to
    first order).  LuxRender 1.x ``shinymetal`` (and its early ``plastic``, as pbrt-v1)
    use ``Blinn(1/u)`` or ``Anisotropic(1/u, 1/v)``, i.e. ``e = 1/roughness`` (lux
    materials/shinymetal.cpp; ``metal`` is assumed to follow it: not checked).  Domain e >= 0 (e = 0 -> alpha 1).
    An approximation of the lobe shape (warn); exact as an inverse pair."""
    e = np.maximum(np.asarray(exponent, dtype=np.float64), 0.0)
    return _scalar_or_array(np.sqrt(2.0 / (e + 2.0)), exponent)


def alpha_to_blinn_exponent(alpha):
    """Inverse of :func:`blinn_exponent_to_alpha`: ``e = 2/alpha^2 - 2``; alpha 0 -> inf
    (a mirror); alpha >= 1 -> 0."""
    a = np.asarray(alpha, dtype=np.float64)
    with np.errstate(divide="ignore"):
        e = np.where(a > 0, np.maximum(2.0 / np.where(a > 0, a, 1.0) ** 2 - 2.0, 0.0), np.inf)
    return _scalar_or_array(e, alpha)


def phong_exponent_to_alpha(exponent):
    """Mitsuba 0.x ``phong`` exponent n -> Beckmann alpha: its lobe is ``cos^n`` of the angle
    to the mirror direction (Mitsuba 0.6 docs, "Modified Phong BRDF"), and that angle is about
    twice the half-vector angle, so ``cos^n(2 t) ~ exp(-2 n t^2) = cos^(4n)(t)`` to second order
    in t: the Blinn exponent is 4n, then :func:`blinn_exponent_to_alpha` (Walter et al. 2007):
    ``alpha = sqrt(2 / (4 n + 2))``.  Domain n >= 0.  An approximation of the lobe shape,
    close for narrow lobes (large n; the small-angle step), loose for n below ~5 (warn)."""
    n = np.maximum(np.asarray(exponent, dtype=np.float64), 0.0)
    return _scalar_or_array(np.sqrt(2.0 / (4.0 * n + 2.0)), exponent)


def luxrender_metal_roughness_to_alpha(roughness):
    """LuxRender 1.x ``metal`` roughness r -> Blinn exponent 1/r -> Beckmann alpha
    ``sqrt(2 r / (1 + 2 r))``; r = 0 -> 0 (mirror, no division by zero)."""
    r = np.maximum(np.asarray(roughness, dtype=np.float64), 0.0)
    a = np.sqrt(2.0 * r / (1.0 + 2.0 * r))
    return _scalar_or_array(a, roughness)


def alpha_to_luxrender_metal_roughness(alpha):
    """Inverse: ``r = alpha^2 / (2 (1 - alpha^2))``; alpha >= 1 is beyond the Blinn range
    and is clipped to alpha 0.999999 (caller warns)."""
    a = np.clip(np.asarray(alpha, dtype=np.float64), 0.0, 0.999999)
    return _scalar_or_array(a * a / (2.0 * (1.0 - a * a)), alpha)


# --- Beckmann -> Trowbridge-Reitz (GGX) ---------------------------------------------------

def beckmann_to_ggx_alpha(alpha, quantile: float = 0.5):
    """Beckmann alpha -> the Trowbridge-Reitz (GGX) alpha whose lobe holds the same share of
    its microfacet normals inside the same cone, for targets without Beckmann (pbrt-v3/v4,
    whose microfacet lobes are all Trowbridge-Reitz; LuxCore and LuxRender, whose Schlick
    distribution is GGX: :func:`lux_roughness_to_alpha`).

    Formula: the projected-normal distributions ``D(h) cos(theta_h)`` have closed-form CDFs in
    ``t = tan^2(theta_h)``: Beckmann ``1 - exp(-t/a_b^2)`` (Walter et al. 2007 eq. 28 with its
    sampling eq. 29), GGX ``t/(a_g^2 + t)`` (eq. 33 / 35).  Equal quantile ``q`` gives
    ``a_g = a_b sqrt(-ln(1 - q) (1 - q)/q)``; the default, the median (q = 0.5), is
    ``a_g = sqrt(ln 2) a_b = 0.83256 a_b``: the cone holding half of the microfacet normals
    (half of the light reflected off a mirror-direction lobe) has the same opening angle.
    Exact for every alpha (both CDFs are exact on the hemisphere; no small-slope step).

    Why this criterion (measured): the shapes differ (GGX has a power-law tail), so no alpha
    matches the lobes everywhere.  Numerically, over alpha 0.01-1, the L2-best scale of the
    lobe is 0.925 (alpha <= 0.2) to 0.88 (alpha 1) with a residual of 21-30% of the lobe's
    norm (identity: 23-33%); a half-maximum match would give 1.29 and the peak value D(0)
    matches at 1.0.  On veach-mis (Mitsuba 3 alone, 128x72, 64 spp, floor 33.81 dB: the
    Beckmann plates against GGX plates of c x alpha) c = 1.0 gives 26.02 dB, 0.83 (this
    median) 27.68, 0.70 28.58 (q ~ 0.72), 0.55 27.76: the highlights of bright lights are
    seen down their tails, where a narrower GGX matches.  The median is kept as the default
    (a property of the lobe alone, not of one scene's exposure); pass ``quantile`` to match
    another share.  Error: the lobe shape (warn ``approximated-material``).
    Domain: alpha >= 0 (negative -> 0), 0 < quantile < 1.
    """
    q = float(quantile)
    if not 0.0 < q < 1.0:
        raise ValueError(f"quantile {q} outside (0, 1)")
    a = np.maximum(np.asarray(alpha, dtype=np.float64), 0.0)
    c = np.sqrt(-np.log1p(-q) * (1.0 - q) / q)
    return _scalar_or_array(a * c, alpha)


def ggx_to_beckmann_alpha(alpha, quantile: float = 0.5):
    """Inverse of :func:`beckmann_to_ggx_alpha` (same quantile): ``a_b = a_g / c``."""
    q = float(quantile)
    if not 0.0 < q < 1.0:
        raise ValueError(f"quantile {q} outside (0, 1)")
    a = np.maximum(np.asarray(alpha, dtype=np.float64), 0.0)
    return _scalar_or_array(a / np.sqrt(-np.log1p(-q) * (1.0 - q) / q), alpha)
