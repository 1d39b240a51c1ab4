"""Hard cases of core.formulas.fresnel: k = 0, eta = 1, r = 0 and 1, IOR 1, TIR, presets."""
import math

import numpy as np
import pytest

from pbr_bridge.core.formulas import fresnel as F
from pbr_bridge.core.formulas import spectra

COS = np.linspace(1e-6, 1.0, 2001)


@pytest.mark.parametrize("eta,k", [(0.2, 3.0), (0.05, 10.0), (1.0, 0.0), (1.5, 0.0), (2.5, 0.3),
                                   (1.0, 1e-9), (0.0, 0.0), (1e3, 1e3), (0.5, 0.0)])
def test_conductor_fresnel_matches_complex_snell(eta, k):
    with np.errstate(all="ignore"):
        ref = F.conductor_reflectance_complex(COS, eta, k)
    got = F.conductor_reflectance(COS, eta, k)
    ok = np.isfinite(ref)
    assert np.all(np.isfinite(got))
    if not ok.any():                       # eta = k = 0: the complex formula is 0/0; a perfect mirror
        assert np.allclose(got, 1.0)
        return
    assert np.max(np.abs(got[ok] - ref[ok])) < 1e-12
    assert F.conductor_reflectance(1.0, eta, k) == pytest.approx(F.conductor_r0(eta, k), abs=1e-15)
    assert F.conductor_reflectance(0.0, eta, k) == pytest.approx(1.0)


def test_k_zero_conductor_is_the_dielectric():
    for n in (1.0, 1.33, 1.5, 2.4):
        assert np.max(np.abs(F.conductor_reflectance(COS, n, 0.0) - F.dielectric_reflectance(COS, n))) < 1e-10   # grazing cos 1e-6 rounding


def test_dielectric_ior_1_and_total_internal_reflection():
    with np.errstate(all="raise"):
        assert np.all(F.dielectric_reflectance(COS, 1.0) == 0.0)
        assert F.dielectric_r0(1.0) == 0.0
    assert F.dielectric_r0(1.5) == pytest.approx(0.04)
    # inside glass, beyond the critical angle asin(1/1.5)
    c = math.cos(math.radians(60))
    assert F.dielectric_reflectance(-c, 1.5) == 1.0
    assert F.dielectric_reflectance(-1.0, 1.5) == pytest.approx(0.04)
    assert F.ior_from_r0(0.04) == pytest.approx(1.5)
    assert math.isfinite(F.ior_from_r0(1.0))


EDGE = [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0), (0.5, 0.5), (0.999, 0.2), (1e-12, 0.7)]


@pytest.mark.parametrize("r,g", EDGE)
def test_gulbrandsen_is_finite_on_the_edges(r, g):
    with np.errstate(all="raise"):
        n, k = F.gulbrandsen_to_eta_k(r, g)
    assert math.isfinite(n) and math.isfinite(k) and n >= 0 and k >= 0
    assert F.conductor_r0(n, k) == pytest.approx(min(r, F.R_MAX), abs=2e-7)


def test_gulbrandsen_round_trip_on_real_metals_and_hard_values():
    cases = [(0.2, 3.0), (1.1, 2.6), (0.05, 4.0), (1.0, 0.0), (1.5, 0.0), (3.0, 3.0), (0.0, 0.0)]
    for name in ("Au", "Ag", "Cu", "Al", "Cr"):
        eta, k = spectra.conductor_preset(name)
        cases += list(zip(eta.values[::7], k.values[::7]))
    for eta, k in cases:
        r, g = F.eta_k_to_gulbrandsen(eta, k)
        assert 0 <= r < 1 and 0 <= g <= 1
        if r > 0.999:
            continue
        n2, k2 = F.gulbrandsen_to_eta_k(r, g)
        assert n2 == pytest.approx(eta, rel=1e-9, abs=1e-9)
        assert k2 == pytest.approx(k, rel=1e-7, abs=1e-7)
    assert F.eta_k_to_gulbrandsen(1.0, 0.0) == (0.0, 0.0)      # eta = 1, k = 0: no division by 0


def test_f82_tint_reproduces_the_exact_curve_at_0_and_82_degrees():
    for name in ("Au", "Ag", "Cu", "Al"):
        eta, k = spectra.conductor_rgb(*spectra.conductor_preset(name))
        f0, tint = F.f82_tint(np.array(eta), np.array(k))
        f0, tint = np.asarray(f0), np.asarray(tint)
        exact = np.array([F.conductor_reflectance(COS, e, kk) for e, kk in zip(eta, k)])
        model = np.array([F.f82_reflectance(COS, a, t) for a, t in zip(f0, tint)])
        assert np.allclose(model[:, -1], exact[:, -1], atol=1e-12)
        i82 = np.argmin(np.abs(COS - 1 / 7))
        assert np.allclose(F.f82_reflectance(1 / 7, f0, tint), F.conductor_reflectance(1 / 7, np.array(eta), np.array(k)),
                           atol=1e-6) or np.any(tint >= 1.0)
        assert np.max(np.abs(model - exact)) < 0.03, name
        del i82


def test_mitsuba_ior_presets():
    assert F.ior_value("bk7") == 1.5046
    assert F.ior_value("vacuum") == 1.0
    assert F.ior_value(" Water ") == 1.333
    assert F.ior_value(1.7) == 1.7
    assert len(F.IOR_PRESETS) == 23
    with pytest.raises(KeyError):
        F.ior_value("unobtainium")


def test_gulbrandsen_domain_covers_the_presets_and_keeps_r_outside_it():
    from pbr_bridge.core.formulas.data.conductors import CONDUCTORS
    for name, (wl, eta, k) in CONDUCTORS.items():
        eta, k = np.array(eta), np.array(k)
        r, g = (np.asarray(v) for v in F.eta_k_to_gulbrandsen(eta, k))
        n2, k2 = (np.asarray(v) for v in F.gulbrandsen_to_eta_k(r, g))
        assert np.allclose(F.conductor_r0(n2, k2), np.minimum(r, F.R_MAX), atol=1e-9), name
        inside = (eta >= (1 - r) / (1 + r)) & (r < 0.999)
        if not name.startswith("K"):
            assert inside[r < 0.999].all(), name
        assert np.allclose(n2[inside], eta[inside], rtol=1e-9) and np.allclose(k2[inside], k[inside], rtol=1e-7, atol=2e-7)
    r, g = F.eta_k_to_gulbrandsen(0.01, 0.0)            # not a metal: g clipped, r kept
    assert g == 1.0 and F.conductor_r0(*F.gulbrandsen_to_eta_k(r, g)) == pytest.approx(r, abs=1e-12)


# --- scaled_conductor_eta_k: Mitsuba's specular_reflectance folded into eta/k -------------------

VEACH_ETA, VEACH_K = np.array([0.200438, 0.924033, 1.10221]), np.array([3.91295, 2.45285, 2.14219])
_X, _W = np.polynomial.legendre.leggauss(64)
_MU, _WMU = 0.5 * (_X + 1), 0.5 * (_X + 1) * _W


def _albedo(n, k):
    return float(np.sum(_WMU * F.conductor_reflectance(_MU, n, k)))


@pytest.mark.parametrize("scale", [0.05, 0.3, 0.7, 0.9, 0.98])
def test_scaled_conductor_keeps_the_albedo(scale):
    n2, k2, rms, r0e = (np.asarray(v) for v in F.scaled_conductor_eta_k(VEACH_ETA, VEACH_K, scale))
    r0 = scale * np.asarray(F.conductor_r0(VEACH_ETA, VEACH_K))
    for c in range(3):
        assert _albedo(n2[c], k2[c]) == pytest.approx(scale * _albedo(VEACH_ETA[c], VEACH_K[c]), rel=1e-9)
        target = scale * F.conductor_reflectance(_MU, VEACH_ETA[c], VEACH_K[c])
        got = F.conductor_reflectance(_MU, n2[c], k2[c])
        assert rms[c] == pytest.approx(np.sqrt(np.sum(_WMU * (got - target) ** 2)), rel=1e-9, abs=1e-12)
        assert F.conductor_r0(n2[c], k2[c]) == pytest.approx(r0[c] * (1 + r0e[c]), rel=1e-9)
    if scale >= 0.7:            # close to 1 both the albedo and R0 can be kept
        assert np.allclose(r0e, 0.0, atol=1e-9)
    elif scale <= 0.3:          # far below 1: the dielectric end, R0 a little low
        assert np.all(k2 == 0.0) and np.all(r0e < 0)


def test_scaled_conductor_figures_of_the_docstring():
    n2, k2, rms, r0e = (np.asarray(v) for v in F.scaled_conductor_eta_k(VEACH_ETA, VEACH_K, 0.3))
    assert np.allclose(n2, [3.085, 2.232, 2.000], atol=2e-3) and np.all(k2 == 0.0)
    assert np.allclose(rms, [0.0571, 0.0753, 0.0784], atol=5e-4)
    assert np.allclose(r0e, [-0.088, -0.218, -0.274], atol=2e-3)
    # the Lux writers' rule (R0 with Gulbrandsen's edge tint) is further from scale x F
    for c in range(3):
        r, g = F.eta_k_to_gulbrandsen(VEACH_ETA[c], VEACH_K[c])
        gn, gk = F.gulbrandsen_to_eta_k(0.3 * r, g)
        target = 0.3 * F.conductor_reflectance(_MU, VEACH_ETA[c], VEACH_K[c])
        assert np.sqrt(np.sum(_WMU * (F.conductor_reflectance(_MU, gn, gk) - target) ** 2)) > 1.5 * rms[c]


def test_scaled_conductor_edges():
    assert F.scaled_conductor_eta_k(0.2, 3.9, 1.0) == (0.2, 3.9, 0.0, 0.0)
    n, k, rms, _ = F.scaled_conductor_eta_k(0.2, 3.9, 0.0)     # no reflection at all
    assert F.conductor_r0(n, k) == pytest.approx(0.0, abs=1e-12) and rms == pytest.approx(0.0, abs=1e-9)
    n, k, rms, _ = F.scaled_conductor_eta_k(0.2, 3.9, 5.0)     # beyond 1: the brightest member, finite
    assert F.conductor_r0(n, k) > 0.999 and math.isfinite(rms)
    out = F.scaled_conductor_eta_k(VEACH_ETA, VEACH_K, np.array([0.3, 1.0, 0.5]))
    assert out[0][1] == VEACH_ETA[1] and isinstance(out[0], np.ndarray)
