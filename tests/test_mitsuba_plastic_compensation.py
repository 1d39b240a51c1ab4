"""pbrt plastic (additive Kd + Ks) -> Mitsuba (rough)plastic (coated): the diffuse reflectance
is raised so the coated base's average albedo is pbrt's Kd (fresnel.additive_to_coated_diffuse)."""
import os
import re
import sys

import numpy as np
import pytest

from conftest import ROOT, scene_path
from pbr_bridge.core.formulas import fresnel as F

sys.path.insert(0, os.path.join(ROOT, "bench"))


def test_diffuse_fresnel_reflectance_values_and_identity():
    assert F.diffuse_fresnel_reflectance(1.0) == 0.0
    assert abs(F.diffuse_fresnel_reflectance(1.5) - 0.0918) < 5e-4       # d'Eon & Irving's fit: 0.0918
    for eta in (1.2, 1.5, 2.0):
        inside = F.diffuse_fresnel_reflectance(1.0 / eta)
        assert abs((1.0 - inside) - (1.0 - F.diffuse_fresnel_reflectance(eta)) / eta ** 2) < 1e-6


@pytest.mark.parametrize("alpha", [0.0, 0.05, 0.3, 0.8])
@pytest.mark.parametrize("nonlinear", [False, True])
def test_compensation_bounds_and_inverse(alpha, nonlinear):
    kd = np.linspace(0.0, 0.6, 7)
    r = F.additive_to_coated_diffuse(kd, 1.5, alpha, nonlinear)
    assert r[0] == 0.0 and np.all(r[1:] > kd[1:])            # the coat only ever darkens: R > Kd
    assert np.all(np.diff(r) > 0)
    back = F.coated_diffuse_to_additive(r, 1.5, alpha, nonlinear)
    assert np.allclose(back, kd, atol=1e-12)
    assert abs(F.additive_to_coated_diffuse(0.4, 1.0, 0.0) - 0.4) < 1e-12   # no coat: unchanged


def test_smooth_gain_is_one_over_one_minus_fdr_and_rough_is_larger():
    g0 = F.additive_to_coated_diffuse(1.0, 1.5, 0.0)
    assert abs(g0 - 1.0 / (1.0 - F.diffuse_fresnel_reflectance(1.5))) < 1e-4
    gains = [F.additive_to_coated_diffuse(1.0, 1.5, a) for a in (0.0, 0.2, 0.4, 0.6)]
    assert all(b > a for a, b in zip(gains, gains[1:])), gains


def _mitsuba_average_albedo(mi, plugin, r, alpha):
    """Cosine-weighted average over wi of the directional albedo of Mitsuba's own plastic
    (specular off), by quadrature with its BSDF.eval."""
    d = {"type": plugin, "diffuse_reflectance": {"type": "rgb", "value": [r] * 3}, "int_ior": 1.5,
         "ext_ior": 1.0, "specular_reflectance": {"type": "rgb", "value": [0.0] * 3}}
    if plugin == "roughplastic":
        d.update(alpha=alpha, distribution="ggx")
    bsdf = mi.load_dict(d)
    si = mi.SurfaceInteraction3f()
    si.n = mi.Normal3f(0, 0, 1)
    si.sh_frame = mi.Frame3f(si.n)
    ctx = mi.BSDFContext()
    x, w = np.polynomial.legendre.leggauss(6)
    mus, wmu = 0.5 * (x + 1), 0.5 * w
    u = (np.arange(24) + 0.5) / 24
    v = (np.arange(8) + 0.5) / 8
    total = 0.0
    for mu, wm in zip(mus, wmu):
        si.wi = mi.Vector3f(float(np.sqrt(1 - mu * mu)), 0.0, float(mu))
        acc = 0.0
        for a in u:
            for b in v:
                s, ph = np.sqrt(a), 2 * np.pi * b
                wo = mi.Vector3f(float(s * np.cos(ph)), float(s * np.sin(ph)), float(np.sqrt(1 - a)))
                acc += bsdf.eval(ctx, si, wo)[0] * np.pi / float(np.sqrt(1 - a))   # eval has the cosine
        total += 2 * mu * wm * acc / (len(u) * len(v))
    return total


@pytest.mark.parametrize("plugin,alpha", [("plastic", 0.0), ("roughplastic", 0.2156), ("roughplastic", 0.58)])
def test_mitsubas_own_albedo_matches_kd(plugin, alpha):
    mi = pytest.importorskip("mitsuba")
    mi.set_variant("scalar_rgb")
    kd = 0.3
    r = F.additive_to_coated_diffuse(kd, 1.5, alpha)
    got = _mitsuba_average_albedo(mi, plugin, r, alpha)
    raw = _mitsuba_average_albedo(mi, plugin, kd, alpha)
    assert abs(got - kd) < 0.03 * kd, (got, kd)
    assert abs(raw - kd) > 0.07 * kd, raw                 # uncompensated it was visibly darker


def test_killeroo_render_closer_to_pbrt(blender, tmp_path):
    """killeroo-simple pbrt-v3 -> Mitsuba 3, against rs_pbrt's render of the source: pbrt-v3's
    plastic is no coating (core/material_forms.py: a blend of a diffuse and a k = 0 conductor),
    so the compensated roughplastic is not used for it; the kangaroos keep pbrt's brightness."""
    from render import render_file
    from pbr_bridge.core import pipeline
    src = scene_path("killeroo-simple", "pbrt-v3", "killeroo-simple.pbrt")
    out = tmp_path / "k.xml"
    rep = pipeline.convert(src, str(out), "mitsuba-3")
    assert not any("additive_to_coated_diffuse" in w.message for w in rep.warnings)
    assert 'type="blendbsdf"' in out.read_text() and 'type="roughplastic"' not in out.read_text()
    kw = dict(width=32, height=32, spp=16)
    ref = render_file(src, "rs_pbrt", **kw)
    after = render_file(str(out), "mitsuba", **kw)
    mask = (np.maximum(after[..., 0], after[..., 1]) > after[..., 2] + 0.01) & (after.max(-1) < 1.5)
    assert mask.sum() > 20
    assert 0.9 < after[mask].mean() / ref[mask].mean() < 1.1
