"""A conductor's grey specular_reflectance s (Mitsuba's factor on the Fresnel term) is written to
LuxCore exactly, as a mix of the plain metal2 and a black matte with amount 1 - s.

Before: s was folded into n/k, which keeps only the normal-incidence reflectance; at grazing
angles the Fresnel term still tends to 1 (veach-mis's plates 1.45x too bright in LuxCore).
"""
import os
import re
import sys

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))

XML = """<scene version="3.0.0">
  <bsdf type="roughconductor" id="plate">
    <float name="alpha" value="0.2"/>
    {extra}
    <rgb name="eta" value="0.200438, 0.924033, 1.10221"/>
    <rgb name="k" value="3.91295, 2.45285, 2.14219"/>
  </bsdf>
  <sensor type="perspective"><float name="fov" value="10"/>
    <transform name="to_world"><lookat origin="0, 2, 3.4" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
  <shape type="rectangle"><transform name="to_world"><scale value="10"/><rotate x="1" angle="-90"/></transform>
    <ref id="plate"/></shape>
</scene>"""


def _write(tmp_path, name, extra):
    src = tmp_path / (name + ".xml")
    src.write_text(XML.format(extra=extra))
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / name / "s.cfg"),
                                 "luxcore", Report())
    return [f for f in files if f.endswith(".cfg")][0], (tmp_path / name / "s.scn").read_text()


def test_grey_factor_is_a_mix_with_black(tmp_path):
    _, text = _write(tmp_path, "a", '<rgb name="specular_reflectance" value="0.3"/>')
    assert re.search(r'scene\.materials\.plate\.type = "mix"', text), text
    assert re.search(r'scene\.materials\.plate\.amount = 0\.7\n', text)
    assert re.search(r'scene\.materials\.plate_black\.kd = 0 0 0\n', text)
    assert re.search(r'scene\.materials\.plate_conductor\.n = 0\.200438 0\.924033 1\.10221\n', text)
    # a coloured factor keeps the fold (a mix amount is one number)
    _, text = _write(tmp_path, "b", '<rgb name="specular_reflectance" value="0.3, 0.5, 0.7"/>')
    assert '"mix"' not in text


def test_mix_renders_s_times_the_plain_conductor(tmp_path):
    """In LuxCore (threads=1) the mix renders 0.3 x the plain metal2 at a 30-degree grazing view
    (measured 0.312; the n/k fold 0.371: its grazing Fresnel still tends to 1)."""
    from render import render_file
    mix_cfg, _ = _write(tmp_path, "m", '<rgb name="specular_reflectance" value="0.3"/>')
    plain_cfg, _ = _write(tmp_path, "p", "")
    a = render_file(mix_cfg, "luxcore", 8, 8, spp=256, threads=1).mean()
    b = render_file(plain_cfg, "luxcore", 8, 8, spp=256, threads=1).mean()
    assert b > 0.3
    assert abs(a / b - 0.3) < 0.03, (a, b)       # the n/k fold: 0.371 (measured)


def test_beckmann_alpha_written_as_the_ggx_of_the_same_median_cone(tmp_path):
    """Schlick's distribution (LuxCore metal2, LuxRender metal2/glossy) is GGX: a Beckmann alpha
    goes through formulas.roughness.beckmann_to_ggx_alpha (x sqrt(ln 2) = 0.8326)."""
    _, text = _write(tmp_path, "r", "")
    u = float(re.search(r"plate\.uroughness = ([0-9.e-]+)", text).group(1))
    assert abs(u - 0.2 * np.sqrt(np.log(2))) < 1e-9
    src = tmp_path / "r.xml"
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / "lr" / "s.lxs"),
                                 "luxrender", Report())
    lxs = "".join(open(f).read() for f in files if f.endswith((".lxs", ".lxm")))
    m = re.search(r'"float uroughness" \[([0-9.e-]+)\]', lxs)
    assert m and abs(float(m.group(1)) - 0.2 * np.sqrt(np.log(2))) < 1e-9, lxs[-800:]
