"""A reflectance spectrum reaches pbrt-v3 as the colour the canonical scene means.

pbrt-v3's RGB build converts a sampled spectrum with no white balance (XYZ under illuminant E),
so a flat white written as a spectrum renders (1.205, 0.948, 0.909): mitsuba-cbox -> pbrt-v3 was
1.2x too red (27.1 dB, floor 35.1). The writer now gives pbrt-v3 a reflectance spectrum as its
D65 RGB (what Mitsuba's RGB variants and the canonical scene read); emission spectra stay spectra.
"""
import os
import re
import sys

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402

XML = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective"><float name="fov" value="20"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <bsdf type="diffuse" id="grey"><spectrum name="reflectance" value="400:0.5, 700:0.5"/></bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="4"/></transform><ref id="grey"/></shape>
  <emitter type="constant"><spectrum name="radiance" value="400:1, 700:1"/></emitter>
</scene>"""


def _convert(tmp_path, target):
    src = tmp_path / "grey.xml"
    src.write_text(XML)
    rep = Report()
    out = tmp_path / target / "scene.pbrt"
    out.parent.mkdir()
    pipeline.write_scene(pipeline.read_file(str(src), Report()), str(out), target, rep)
    return out, out.read_text(), " ".join(str(w) for w in rep.warnings)


def test_pbrt_v3_gets_the_d65_rgb_of_a_reflectance_spectrum(tmp_path):
    _, text, warnings = _convert(tmp_path, "pbrt-v3")
    kd = np.array([float(x) for x in re.search(r'"rgb Kd" \[ ([-\d. e]+) \]', text).group(1).split()])
    assert np.allclose(kd, 0.5, atol=2e-3)          # not the E-balanced (0.60, 0.47, 0.45)
    assert "reflectance spectrum" in warnings


def test_pbrt_v4_keeps_the_spectrum(tmp_path):
    _, text, _ = _convert(tmp_path, "pbrt-v4")
    assert '"spectrum reflectance" [ 400 0.5 700 0.5 ]' in text


def test_rs_pbrt_renders_the_flat_grey_grey(tmp_path):
    out, _, _ = _convert(tmp_path, "pbrt-v3")
    img = render.render_file(str(out), "rs_pbrt", 16, 16, 16, 0)
    c = img[4:12, 4:12].reshape(-1, 3).mean(0)
    # the E-balanced constant sky times a grey plate: red/blue ratio as Mitsuba's RGB render
    # (1.205/0.909 = 1.33 from the light alone), not 1.77 (the light's tint twice)
    assert 1.2 < c[0] / c[2] < 1.45, c


def test_luxcore_global_mapping_becomes_the_texture_ctm(tmp_path):
    """LuxCore globalmapping3d (texture point = M p) -> a CTM around the pbrt Texture: pbrt-v3
    inside TransformBegin (an AttributeEnd would drop the texture: pbrt-v3 keeps named textures in
    the graphics state), pbrt-v4 inside AttributeBegin."""
    from conftest import scene_path
    src = scene_path("luxcore", "scenes", "bump", "bump-proc.cfg")
    for target, begin in (("pbrt-v3", "TransformBegin"), ("pbrt-v4", "AttributeBegin")):
        out = tmp_path / target / "s.pbrt"
        out.parent.mkdir()
        pipeline.write_scene(pipeline.read_file(src, Report()), str(out), target, Report())
        text = out.read_text()
        m = re.search(begin + r'\n    Transform \[ ([-\d. e]+) \]\nTexture "bumpmap" "float" "fbm"', text)
        assert m, text[:800]
        ctm = np.array([float(x) for x in m.group(1).split()]).reshape(4, 4).T
        # pbrt world point of the Blender/LuxCore point (1, 2, 3): (1, 3, -2) with the Y-up basis;
        # the texture point is M p = 20 p + 40
        p_pbrt = np.array([1.0, 3.0, -2.0, 1.0])
        # pbrt-v4 maps by the CTM's inverse; pbrt-v3 (and rs_pbrt) by the CTM itself
        # (IdentityMapping3D(tex2world) as worldToTexture; tests/test_pbrt_rows_texture_space.py)
        tex = (ctm @ p_pbrt) if target == "pbrt-v3" else np.linalg.solve(ctm, p_pbrt)
        assert np.allclose(tex[:3], 20 * np.array([1, 2, 3]) + 40)


def test_float_mix_amount_gets_a_spectrum_twin_for_pbrt_v3(tmp_path):
    """pbrt-v3's mix reads a spectrum "amount"; luxcore simple-mat's float alpha texture stopped
    rs_pbrt ("Couldn't find spectrum texture ... amount"). Now a "color" twin is written and used;
    pbrt has no image channel choice: both read the alpha channel written as its own grey image
    (core.assets.channel_image), linear, not warned."""
    from conftest import scene_path
    src = scene_path("luxcore", "scenes", "simple-mat", "simple-mat.cfg")
    out = tmp_path / "v3" / "s.pbrt"
    out.parent.mkdir()
    rep = Report()
    pipeline.write_scene(pipeline.read_file(src, Report()), str(out), "pbrt-v3", rep)
    text = out.read_text()
    assert 'Texture "imagemap_alpha_rgb" "color" "imagemap"' in text
    assert '"texture amount" [ "imagemap_alpha_rgb" ]' in text
    assert "image channel 'alpha' not selectable" not in " ".join(str(w) for w in rep.warnings)
    assert text.count('"string filename" [ "textures/rgba_alpha.png" ]') == 2
    assert (out.parent / "textures" / "rgba_alpha.png").is_file()
    img = render.render_file(str(out), "rs_pbrt", 24, 18, 2, 0)       # it renders (it stopped before)
    assert img.shape == (18, 24, 3) and np.isfinite(img).all()
    v4 = tmp_path / "v4" / "s.pbrt"
    v4.parent.mkdir()
    pipeline.write_scene(pipeline.read_file(src, Report()), str(v4), "pbrt-v4", Report())
    assert "imagemap_alpha_rgb" not in v4.read_text()                  # v4's mix takes a float
