"""An image texture of one channel (LuxCore imagemap ``channel = alpha``) is written for Mitsuba as
its own grey image (core.assets.Assets.channel_image), read raw; a mix of a null material and X is
Mitsuba's opacity mask of X (both versions have ``mask``; 0.6 has no null BSDF).  Measured: bench.py
--scene "luxcore simple-mat" --targets mitsuba-3 (128x96, 64 spp): 18.58 -> 19.68 dB aligned
(floor 20.44)."""
import re

import numpy as np

from conftest import scene_path
from pbr_bridge.core import png
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.mitsuba import writer
from pbr_bridge.importers.luxcore import reader


def _simple_mat():
    return reader.read(scene_path("luxcore", "scenes", "simple-mat", "simple-mat.cfg"), Report(), {})


def _element(text, tag, id_):
    m = re.search(rf'<{tag} type="(\w+)" id="{id_}">(.*?)</{tag}>', text, re.S)
    assert m, id_
    return m.group(1), m.group(2)


def test_alpha_channel_is_its_own_grey_image(tmp_path):
    for target in ("mitsuba-3", "mitsuba-0.6"):
        out = tmp_path / target / "s.xml"
        w = Report()
        writer.write(_simple_mat(), str(out), w, {"target": target})
        kind, body = _element(out.read_text(), "texture", "imagemap_alpha")
        assert kind == "bitmap" and 'value="textures/rgba_alpha.png"' in body and 'name="raw" value="true"' in body
        grey = png.read_png(str(out.parent / "textures" / "rgba_alpha.png"))
        src = png.read_png(scene_path("luxcore", "scenes", "simple-mat", "rgba.png"))
        np.testing.assert_array_equal(grey.reshape(src.shape[:2]), src[..., 3])
        assert not any("not selectable in Mitsuba" in x.message for x in w.warnings)
        # the colour texture of the same file keeps the file itself
        kind, body = _element(out.read_text(), "texture", "imagemap")
        assert "rgba.png" in body and "rgba_alpha" not in body


def test_mitsuba3_reads_the_alpha_as_the_mix_amount(tmp_path):
    """Mitsuba 3 evaluates the written texture at texel centres: the PNG's alpha / 255 (the RGB,
    read before, is nearly white where the alpha cuts out)."""
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    out = tmp_path / "s.xml"
    writer.write(_simple_mat(), str(out), Report(), {"target": "mitsuba-3"})
    tex = mi.load_string(f'<texture version="3.0.0" type="bitmap"><string name="filename" '
                         f'value="{tmp_path}/textures/rgba_alpha.png"/><boolean name="raw" value="true"/>'
                         '<string name="filter_type" value="nearest"/></texture>')
    src = png.read_png(scene_path("luxcore", "scenes", "simple-mat", "rgba.png"))
    h, w = src.shape[:2]
    for (row, col) in ((10, 10), (128, 40), (200, 230), (5, 250)):
        si = mi.SurfaceInteraction3f()
        si.uv = mi.Point2f((col + 0.5) / w, (row + 0.5) / h)
        assert abs(float(tex.eval_1(si)) - src[row, col, 3] / 255.0) < 1e-6


def test_mix_of_null_is_an_opacity_mask(tmp_path):
    for target in ("mitsuba-3", "mitsuba-0.6"):
        out = tmp_path / target / "s.xml"
        writer.write(_simple_mat(), str(out), Report(), {"target": target})
        kind, body = _element(out.read_text(), "bsdf", "mixmat")
        assert kind == "mask"
        assert '<ref name="opacity" id="imagemap_alpha"/>' in body and '<ref id="texmap"/>' in body
        assert "nullmat" not in body
