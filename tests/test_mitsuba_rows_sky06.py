"""Mitsuba 0.6 gets a LuxCore/LuxRender sky as an ``envmap`` of the baked image (sky2's lower
hemisphere included), as Mitsuba 3 does, instead of ``sunsky``, which is black below the horizon.
Measured (bench.py --scene "luxcore twosided" --targets mitsuba-0.6, 128 px, 64 spp): 6.79 ->
26.71 dB aligned (floor 29.25); lux1 fullcornell 7.01 -> 16.27 (floor 23.09)."""
import os
import sys

import numpy as np

from conftest import scene_path
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.mitsuba import writer
from pbr_bridge.importers.luxcore import reader
from pbr_bridge.importers.pbrt.envimage import read_image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
LUM = np.array([0.2126, 0.7152, 0.0722])


def _twosided():
    return reader.read(scene_path("luxcore", "scenes", "twosided", "twosided.cfg"), Report(), {})


def test_06_luxcore_sky_is_the_baked_envmap_as_exr(tmp_path):
    w = Report()
    files = writer.write(_twosided(), str(tmp_path / "s.xml"), w, {"target": "mitsuba-0.6",
                                                                   "envmap_resolution": 32})
    text = (tmp_path / "s.xml").read_text()
    assert 'type="envmap"' in text and 'type="sunsky"' not in text and 'name="toWorld"' in text
    exr = [f for f in files if f.endswith("sky_preetham_latlong.exr")]
    assert exr and 'value="textures/sky_preetham_latlong.exr"' in text
    img = read_image(exr[0]) @ LUM
    assert img.shape == (32, 64)
    assert img[16:].mean() > 0.8 * img[:16].mean() > 0      # the lower hemisphere is lit
    msgs = [x.message for x in w.warnings]
    assert any("Mitsuba 0.6 envmap" in m for m in msgs)
    assert not any("is not written: Mitsuba's sunsky" in m for m in msgs)


def test_06_and_3_envmaps_hold_the_same_image_and_frame(tmp_path):
    """The two versions share envmap's uv convention (u = atan2(x, -z) / 2 pi, v = acos(y) / pi):
    the same image values and the same to_world."""
    import re
    scene = _twosided()
    f6 = writer.write(scene, str(tmp_path / "a" / "s.xml"), Report(), {"target": "mitsuba-0.6",
                                                                        "envmap_resolution": 16})
    f3 = writer.write(scene, str(tmp_path / "b" / "s.xml"), Report(), {"target": "mitsuba-3",
                                                                        "envmap_resolution": 16})
    i6 = read_image(next(f for f in f6 if f.endswith(".exr")))
    i3 = read_image(next(f for f in f3 if f.endswith(".pfm")))
    np.testing.assert_allclose(i6, i3, rtol=1e-6)

    def matrix(p):
        t = open(p).read()
        env = t[t.index('type="envmap"'):]
        return re.search(r'<matrix value="([^"]+)"', env).group(1)
    assert matrix(tmp_path / "a" / "s.xml") == matrix(tmp_path / "b" / "s.xml")


def test_06_twosided_renders_as_bright_as_luxcore(tmp_path):
    """The 0.6 export rendered (by Mitsuba 3, as the bench does) against LuxCore's source: mean
    within 10% (with sunsky it was x0.35, the ground black)."""
    import render
    out = tmp_path / "s.xml"
    writer.write(_twosided(), str(out), Report(), {"target": "mitsuba-0.6", "envmap_resolution": 64})
    mine = render.render_file(str(out), "mitsuba", width=32, spp=16, seed=0)
    src = scene_path("luxcore", "scenes", "twosided", "twosided.cfg")
    ref = render.render_file(src, "luxcore", width=32, spp=16, seed=0, threads=1)
    ratio = float((mine @ LUM).mean() / (ref @ LUM).mean())
    assert 0.9 < ratio < 1.1, ratio


def test_06_luxrender_sunsky_is_envmap_and_directional_sun(tmp_path):
    """LuxRender sunsky (lux1 fullcornell) to 0.6: the sky as the baked envmap and the sun as a
    directional light of LuxCore's measured sun (0.6 takes one environment emitter), no sunsky."""
    import re
    from pbr_bridge.importers.luxrender import reader as lxs_reader
    scene = lxs_reader.read(scene_path("lux1-mandatory", "luxrender-1.x", "fullcornell-path.lxs"), Report(), {})
    assert scene.world.kind == "sun_sky"
    w = Report()
    writer.write(scene, str(tmp_path / "s.xml"), w, {"target": "mitsuba-0.6", "envmap_resolution": 16})
    text = (tmp_path / "s.xml").read_text()
    assert 'type="sunsky"' not in text and 'type="sun"' not in text
    assert text.count('type="envmap"') == 1 and text.count('type="directional"') == 1
    d = re.search(r'<emitter type="directional">\s*<vector name="direction" x="([^"]+)" y="([^"]+)" z="([^"]+)"',
                  text)
    assert d and float(d.group(2)) < -0.9        # the sun is high: light travels down Mitsuba's -y
    assert any("Mitsuba 0.6 directional light" in x.message for x in w.warnings)
