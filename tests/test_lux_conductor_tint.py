"""A conductor's specular_reflectance (Mitsuba's factor on the Fresnel term) reaches the Lux files.

LuxCore metal2 and LuxRender's fresnelcolor have no such factor; the writers dropped it silently
and veach-mis's plates (0.3) rendered 1.58x (LuxCore) and 1.37x (ParseLXS) too bright. Now it
is folded into the normal-incidence reflectance, with a warning.
"""
import re

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import fresnel
from pbr_bridge.core.report import Report

ETA, K = (0.200438, 0.924033, 1.10221), (3.91295, 2.45285, 2.14219)
XML = """<scene version="3.0.0">
  <bsdf type="roughconductor" id="plate">
    <float name="alpha" value="0.05"/>
    <rgb name="specular_reflectance" value="0.3, 0.3, 0.3"/>
    <rgb name="eta" value="{e}"/><rgb name="k" value="{k}"/>
  </bsdf>
  <shape type="rectangle"><ref id="plate"/></shape>
  <emitter type="constant"/>
</scene>""".format(e=", ".join(map(str, ETA)), k=", ".join(map(str, K)))


def _convert(tmp_path, target, name, xml=XML):
    src = tmp_path / "plate.xml"
    src.write_text(xml)
    rep = Report()
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / name), target, rep)
    text = "".join(open(f, errors="replace").read() for f in files if f.endswith((".scn", ".lxs")))
    return text, " ".join(str(w) for w in rep.warnings)


def _vec(text, pattern):
    return np.array([float(x) for x in re.search(pattern, text).group(1).split()])


def test_luxcore_metal2_nk_carry_the_specular_reflectance(tmp_path):
    """A coloured factor is folded (a grey one is an exact mix: tests/test_lux_scaled_conductor.py)."""
    tint = np.array([0.3, 0.4, 0.5])
    text, warnings = _convert(tmp_path, "luxcore", "s.cfg", XML.replace('value="0.3, 0.3, 0.3"',
                                                                         'value="0.3, 0.4, 0.5"'))
    n = _vec(text, r"\.n = ([-\d. e]+)\n")
    k = _vec(text, r"\.k = ([-\d. e]+)\n")
    want = tint * np.asarray(fresnel.conductor_r0(np.array(ETA), np.array(K)))
    assert np.allclose(fresnel.conductor_r0(n, k), want, rtol=1e-6)
    assert "specular_reflectance" in warnings


def test_luxrender_fresnelcolor_carries_the_specular_reflectance(tmp_path):
    text, warnings = _convert(tmp_path, "luxrender", "s.lxs")
    kr = _vec(text, r'"fresnelcolor" "color Kr" \[([-\d. e]+)\]')
    eta, kk = fresnel.fresnel_approx_eta_k(kr)
    want = 0.3 * np.asarray(fresnel.conductor_r0(np.array(ETA), np.array(K)))
    assert np.allclose(fresnel.conductor_r0(np.asarray(eta), np.asarray(kk)), want, rtol=1e-6)
    assert "specular_reflectance" in warnings
