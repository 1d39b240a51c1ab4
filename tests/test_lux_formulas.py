"""The formulas the Lux layers added: path depth, pbrt-v1 Fresnel approximation, LuxRender image v."""
import numpy as np
import pytest

from pbr_bridge.core.formulas import fresnel, pathdepth, textures
from pbr_bridge.importers.luxcore.names import lux_preset
from pbr_bridge.core.formulas import spectra


def test_path_depth_counts_bounces_plus_one():
    assert [pathdepth.bounces_to_max_depth(b) for b in (0, 1, 6)] == [1, 2, 7]   # pbrt
    assert [pathdepth.max_depth_to_bounces(d) for d in (0, 1, 2, 7)] == [0, 0, 1, 6]


def test_fresnel_approx_reproduces_r0_with_eta_alone_and_is_finite():
    r = np.array([0.0, 0.04, 0.5, 0.95, 1.0, 2.0])
    eta, k = fresnel.fresnel_approx_eta_k(r)
    assert np.all(np.isfinite(eta)) and np.all(np.isfinite(k))
    rc = np.clip(r, 0, 0.999)
    assert np.allclose(fresnel.conductor_r0(eta, np.zeros_like(eta)), rc, atol=1e-12)
    assert np.allclose(fresnel.fresnel_approx_reflectance(eta), rc, atol=1e-12)
    # k alone: R0(eta=1, k) = k^2 / (4 + k^2) = r as well
    assert np.allclose(fresnel.conductor_r0(np.ones_like(k), k), rc, atol=1e-12)
    assert fresnel.fresnel_approx_eta_k((0.5, 0.2, 0.1))[0][0] > 1


def test_luxrender_image_mapping_is_an_involution_and_luxblend_minus_one_is_identity():
    m = (2.0, 3.0, 0.25, 0.125)
    once = textures.luxrender_image_mapping_to_canonical(*m)
    assert textures.canonical_image_mapping_to_luxrender(*once) == m
    su, sv, du, dv = textures.luxrender_image_mapping_to_canonical(1.0, -1.0, 0.0, 0.0)
    v = np.linspace(0, 1, 11)
    assert (su, sv) == (1.0, 1.0) and np.allclose((sv * v + dv) % 1.0, v % 1.0)
    # lookup the image row LuxRender reads (t from the top) = Blender's v_img from the bottom
    t = 3.0 * v + 0.125
    assert np.allclose(1.0 - t, once[1] * v + once[3])


@pytest.mark.parametrize("name,preset", [("metal-Au-eta", "Au"), ("metal-Cu-eta", "Cu"), ("metal-Cr-eta", None)])
def test_named_metal_spectra_map_to_lux_presets(name, preset):
    eta = spectra.named_spectrum(name) if preset or name else None
    assert lux_preset({"eta": eta}) == preset
    assert lux_preset({"preset": "Ag"}) == "Ag"


def test_fresnelcolor_for_r0_is_exact_at_normal_incidence():
    r0 = np.array([0.0, 0.02, 0.3, 0.6, 0.95])
    kr = fresnel.fresnel_approx_reflectance_for_r0(r0)
    eta, k = fresnel.fresnel_approx_eta_k(kr)
    assert np.allclose(fresnel.conductor_r0(eta, k), r0, atol=1e-12)
    assert np.all(np.diff(kr) > 0)
