"""Hard cases of core.formulas.roughness: pbrt-v3 remap inverse, roughness 0, Blender, anisotropy, Lux."""
import math

import numpy as np
import pytest

from pbr_bridge.core.formulas import roughness as R


def _poly(r):
    # pbrt-v3 microfacet.h RoughnessToAlpha written out independently (the fact under test)
    x = math.log(max(r, 1e-3))
    return 1.62142 + 0.819955 * x + 0.1734 * x * x + 0.0171201 * x ** 3 + 0.000640711 * x ** 4


def test_pbrt_v3_forward_matches_the_polynomial():
    for r in (1e-6, 1e-4, 1e-3, 0.01, 0.1, 0.5, 1.0, 3.0):
        assert R.roughness_to_alpha_pbrt_v3(r) == pytest.approx(_poly(r), rel=1e-14)


def test_pbrt_v3_round_trip_1e_9_on_1e_3_to_1_and_exact_in_alpha_down_to_1e_6():
    r = np.geomspace(1e-6, 1.0, 20001)
    a = R.roughness_to_alpha_pbrt_v3(r)
    back = R.alpha_to_roughness_pbrt_v3(a)
    on = r >= 1e-3
    assert np.max(np.abs(back[on] / r[on] - 1)) < 1e-9
    # below 1e-3 pbrt clamps: the inverse gives 1e-3, which renders identically
    assert np.allclose(back[~on], 1e-3, rtol=1e-9)
    assert np.max(np.abs(R.roughness_to_alpha_pbrt_v3(back) - a)) < 1e-12


def test_roughness_zero_is_smooth_and_raises_no_float_warning():
    with np.errstate(all="raise"):
        assert R.roughness_to_alpha_pbrt_v3(0.0) == 0.0
        assert R.roughness_to_alpha_pbrt_v3(-1.0) == 0.0
        assert R.alpha_to_roughness_pbrt_v3(0.0) == 0.0
        assert R.roughness_to_alpha_pbrt_v4(0.0) == 0.0
        assert R.luxrender_metal_roughness_to_alpha(0.0) == 0.0
        assert math.isinf(R.alpha_to_blinn_exponent(0.0))


def test_pbrt_v3_unreachable_alpha_is_flagged():
    assert R.pbrt_v3_remap_reachable(0.0)
    assert R.pbrt_v3_remap_reachable(0.1)
    assert not R.pbrt_v3_remap_reachable(0.01)          # below the 1e-3 clamp's alpha 0.0473
    assert R.PBRT_V3_MIN_ALPHA == pytest.approx(0.0472695, rel=1e-5)


def test_pbrt_v4_and_blender_round_trips():
    r = np.linspace(0, 1, 1001)
    assert np.allclose(R.alpha_to_roughness_pbrt_v4(R.roughness_to_alpha_pbrt_v4(r)), r, atol=1e-15)
    assert np.allclose(R.alpha_to_blender_roughness(R.blender_roughness_to_alpha(r)), r, atol=1e-15)
    assert R.blender_roughness_to_alpha(0.5) == 0.25
    assert R.roughness_to_alpha_pbrt_v4(0.25) == 0.5
    assert R.alpha_exceeds_blender(1.5) and not R.alpha_exceeds_blender(1.0)
    assert R.alpha_to_blender_roughness(4.0) == 1.0


@pytest.mark.parametrize("r", [0.05, 0.3, 0.7, 1.0])
@pytest.mark.parametrize("a", [0.0, 0.1, 0.5, 0.9, 1.0])
def test_principled_anisotropy_round_trip(r, a):
    au, av = R.principled_anisotropic_alpha(r, a)
    assert au * av == pytest.approx(r ** 4, rel=1e-12)           # the lobe's solid angle is kept
    r2, a2, exact = R.alpha_to_principled_anisotropic(au, av)
    assert exact
    assert r2 == pytest.approx(r, rel=1e-12) and a2 == pytest.approx(a, abs=1e-12)
    # swapped axes come back as the same stretch (caller rotates the tangent)
    assert R.alpha_to_principled_anisotropic(av, au)[:2] == pytest.approx((r2, a2))


@pytest.mark.parametrize("a", [-0.99, -0.5, -0.01, 0.0, 0.3, 0.99])
def test_glossy_anisotropy_round_trip(a):
    au, av = R.glossy_anisotropic_alpha(0.4, a)
    r2, a2, exact = R.alpha_to_glossy_anisotropic(au, av)
    assert exact and r2 == pytest.approx(0.4, rel=1e-12) and a2 == pytest.approx(a, abs=1e-12)


def test_anisotropy_beyond_the_node_range_is_reported():
    assert not R.alpha_to_principled_anisotropic(0.5, 0.01)[2]       # ratio 50 > 10
    assert not R.alpha_to_glossy_anisotropic(1e-6, 0.5)[2]
    assert R.alpha_to_glossy_anisotropic(0.0, 0.3)[2] is False
    assert all(map(math.isfinite, R.alpha_to_glossy_anisotropic(0.0, 0.3)[:2]))


def test_lux_schlick_distribution_is_ggx_with_alpha_equal_uroughness():
    cos = np.linspace(0.0, 1.0, 101)
    for u in (0.01, 0.1, 0.5, 1.0):
        rr = u * u                                                  # LuxCore: roughness = u*v
        schlick = rr / (1 + (rr - 1) * cos ** 2) ** 2 / math.pi     # SchlickDistribution_SchlickZ / pi
        a = R.lux_roughness_to_alpha(u)[0]
        ggx = a * a / (math.pi * (1 + (a * a - 1) * cos ** 2) ** 2)
        assert np.allclose(schlick, ggx, rtol=1e-12)
    assert R.alpha_to_lux_roughness(0.3, 0.2) == (0.3, 0.2)


def test_blinn_and_luxrender_metal_pairs():
    e = np.geomspace(1e-3, 1e6, 50)
    assert np.allclose(R.alpha_to_blinn_exponent(R.blinn_exponent_to_alpha(e)), e, rtol=1e-9)
    r = np.geomspace(1e-6, 10, 50)
    assert np.allclose(R.alpha_to_luxrender_metal_roughness(R.luxrender_metal_roughness_to_alpha(r)),
                       r, rtol=1e-9)
    # the Walter et al. relation: Blinn exponent 1/r
    assert R.luxrender_metal_roughness_to_alpha(0.1) == pytest.approx(R.blinn_exponent_to_alpha(10.0))


def _cdf_beckmann(t, a):          # share of projected microfacet normals with tan^2 <= t
    return 1.0 - np.exp(-t / (a * a))


def _cdf_ggx(t, a):
    return t / (a * a + t)


@pytest.mark.parametrize("q", [0.25, 0.5, 0.72, 0.9])
def test_beckmann_to_ggx_keeps_the_quantile_cone(q):
    for ab in (0.01, 0.05, 0.3, 1.0):
        ag = R.beckmann_to_ggx_alpha(ab, q)
        t = -ab * ab * math.log1p(-q)                 # Beckmann's q-cone
        assert _cdf_ggx(t, ag) == pytest.approx(q, rel=1e-12)
        assert R.ggx_to_beckmann_alpha(ag, q) == pytest.approx(ab, rel=1e-12)
    assert R.beckmann_to_ggx_alpha(0.1) == pytest.approx(0.1 * math.sqrt(math.log(2)), rel=1e-12)


def test_beckmann_cdf_is_the_projected_distribution():
    # numerically integrate D(h) cos sin over theta and compare with the closed forms the
    # mapping rests on (both distributions, alpha 0.05 and 0.8)
    th = np.linspace(0.0, math.pi / 2 - 1e-7, 400001)
    for a in (0.05, 0.8):
        t2 = np.tan(th) ** 2
        for d, cdf in ((np.exp(-t2 / a ** 2) / (math.pi * a * a * np.cos(th) ** 4), _cdf_beckmann),
                       (1 / (math.pi * a * a * np.cos(th) ** 4 * (1 + t2 / a ** 2) ** 2), _cdf_ggx)):
            f = d * np.cos(th) * np.sin(th) * 2 * math.pi
            c = np.concatenate([[0], np.cumsum((f[1:] + f[:-1]) / 2 * np.diff(th))])
            i = np.searchsorted(t2, a * a)           # at tan^2 = a^2
            assert c[i] == pytest.approx(cdf(t2[i], a), abs=2e-4)


def test_beckmann_to_ggx_domain():
    assert R.beckmann_to_ggx_alpha(0.0) == 0.0
    assert R.beckmann_to_ggx_alpha(-1.0) == 0.0
    assert np.allclose(R.beckmann_to_ggx_alpha(np.array([0.1, 0.2])), [0.083256, 0.166511], atol=1e-6)
    with pytest.raises(ValueError):
        R.beckmann_to_ggx_alpha(0.1, 1.0)
