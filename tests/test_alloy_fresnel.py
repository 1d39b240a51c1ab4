"""LuxCore metal2's n/k follow LuxCore's own Fresnel curve, not the exact conductor Fresnel.

luxcore alloy (metal2 with the default n = k = 0.5) rendered its metal floor about twice as
bright in pbrt-v3, Mitsuba and Cycles as in LuxCore (25.4 dB aligned, floor 36.4): LuxCore's
FresnelTexture::GeneralEvaluate clamps sin^2 of a real-Snell refraction angle at 1 for n < 1
and reflects 0.20 at 60 degrees where the exact Fresnel gives 0.49.  The LuxCore reader now
reads n/k as the eta/k whose exact curve is nearest LuxCore's (formulas.lux_fresnel).
"""
import os
import re
import sys

import numpy as np

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import fresnel, lux_fresnel
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
from render import render_file  # noqa: E402

MU = np.linspace(0.0, 1.0, 201)


def test_lux_curve_facts():
    # n = k = 0.5 at cos 0.5: sin_t^2 clamps to 1, cos_t = sqrt(0.5 / 2) = 0.5, both terms 0.2
    assert abs(lux_fresnel.lux_conductor_reflectance(0.5, 0.5, 0.5) - 0.2) < 1e-12
    assert abs(fresnel.conductor_reflectance(0.5, 0.5, 0.5) - 0.4868) < 1e-3
    # normal incidence: R0 for any pair; grazing: 1
    for e, k in ((0.5, 0.5), (0.2, 3.5), (1.5, 0.3)):
        assert abs(lux_fresnel.lux_conductor_reflectance(1.0, e, k) - fresnel.conductor_r0(e, k)) < 1e-12
        assert abs(lux_fresnel.lux_conductor_reflectance(0.0, e, k) - 1.0) < 1e-12
    # k = 0 with eta >= 1: LuxCore's curve is the exact one
    for e in (1.0, 1.5, 2.6923809, 10.0):
        d = lux_fresnel.lux_conductor_reflectance(MU, e, 0.0) - fresnel.conductor_reflectance(MU, e, 0.0)
        assert np.abs(d).max() < 1e-12


def _rms(a, b):
    w = MU / MU.sum()
    return float(np.sqrt((((a - b) ** 2) * w).sum()))


def test_fit_of_the_default_pair():
    e, k, rms, mx = lux_fresnel.exact_eta_k_for_lux(0.5, 0.5)
    assert 2.6 < e < 2.7 and k == 0.0
    assert abs(fresnel.conductor_r0(e, k) - fresnel.conductor_r0(0.5, 0.5)) < 1e-12    # R0 kept
    lux = lux_fresnel.lux_conductor_reflectance(MU, 0.5, 0.5)
    fitted = _rms(fresnel.conductor_reflectance(MU, e, k), lux)
    assert fitted < 0.036 and abs(fitted - rms) < 0.005 and mx < 0.065
    assert _rms(fresnel.conductor_reflectance(MU, 0.5, 0.5), lux) > 0.2     # unfitted
    # a pair LuxCore evaluates exactly is kept; RGB stays RGB
    assert lux_fresnel.exact_eta_k_for_lux(2.6, 0.0)[:2] == (2.6, 0.0)
    e3, k3, _, _ = lux_fresnel.exact_eta_k_for_lux((0.5, 0.5, 0.5), 0.5)
    assert isinstance(e3, tuple) and len(e3) == 3 and e3 == (e,) * 3 and k3 == (0.0,) * 3
    # a gold-like pair: the fit is closer to LuxCore's curve than the pair itself, R0 kept
    eg, kg, rg, _ = lux_fresnel.exact_eta_k_for_lux(0.2, 3.5)
    luxg = lux_fresnel.lux_conductor_reflectance(MU, 0.2, 3.5)
    assert rg < 0.004 < 0.01 < _rms(fresnel.conductor_reflectance(MU, 0.2, 3.5), luxg)
    assert abs(fresnel.conductor_r0(eg, kg) - fresnel.conductor_r0(0.2, 3.5)) < 1e-12


def test_alloy_metal2_read_as_the_fitted_pair():
    rep = Report()
    scene = pipeline.read_file(scene_path("luxcore", "scenes", "alloy", "alloy.cfg"), rep)
    e, k, _, _ = lux_fresnel.exact_eta_k_for_lux(0.5, 0.5)
    for name in ("mat_metal", "mat2"):
        m = scene.materials[name]
        assert m.kind == "conductor"
        assert m.params["eta"] == e and m.params["k"] == k
    text = " ".join(str(w) for w in rep.warnings)
    assert "metal2 'mat_metal'" in text and "GeneralEvaluate" in text


PLANE_SCN = """\
scene.camera.lookat.orig = 0 -3 1
scene.camera.lookat.target = 0 0 0
scene.camera.fieldofview = 30
scene.materials.metal.type = metal2
scene.shapes.quad.type = inlinedmesh
scene.shapes.quad.vertices = -50 -50 0 50 -50 0 50 50 0 -50 50 0
scene.shapes.quad.faces = 0 1 2 0 2 3
scene.objects.o.shape = quad
scene.objects.o.material = metal
scene.lights.sky.type = constantinfinite
scene.lights.sky.color = 1 1 1
"""


def test_default_metal2_plane_renders_as_in_luxcore(tmp_path):
    """A default metal2 plane seen at 55-85 degrees under a white sky: Mitsuba 3 of the conversion
    x1.001 of LuxCore (32 px, 32 spp); with n/k written as read (0.5, 0.5) it was x1.98."""
    (tmp_path / "plane.scn").write_text(PLANE_SCN)
    (tmp_path / "plane.cfg").write_text("scene.file = plane.scn\nfilm.width = 32\nfilm.height = 32\n"
                                        "path.maxdepth = 4\n")
    out = tmp_path / "m" / "plane.xml"
    pipeline.write_scene(pipeline.read_file(str(tmp_path / "plane.cfg"), Report()), str(out), "mitsuba-3", Report())
    lux = render_file(str(tmp_path / "plane.cfg"), "luxcore", width=32, height=32, spp=32, seed=0, threads=1)
    mi = render_file(str(out), "mitsuba", width=32, height=32, spp=32, seed=0)
    ratio = float(mi.mean() / lux.mean())
    assert 0.92 < ratio < 1.10, ratio
    eta = float(re.search(r'name="eta" value="([^"]+)"', out.read_text()).group(1))
    assert abs(eta - lux_fresnel.exact_eta_k_for_lux(0.5, 0.5)[0]) < 1e-9
