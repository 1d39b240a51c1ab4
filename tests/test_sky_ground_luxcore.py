"""LuxCore sky2 (without ``ground.enable``) lights the lower hemisphere with the horizon's sky
(sky2light.cpp clamps cos theta to 0 there); the pbrt writer's baked sky for a LuxCore/LuxRender
source carries it (formulas.sky.preetham_sky_rgb below_horizon="luxcore"), other sources stay
black below the horizon."""
import math
import os
import sys

import numpy as np

from conftest import scene_path
from pbr_bridge.core.formulas import envmap
from pbr_bridge.core.formulas import sky as skyf
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.pbrt import writer
from pbr_bridge.importers.luxcore import reader

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
LUM = np.array([0.2126, 0.7152, 0.0722])


def test_lower_hemisphere_is_the_horizon_sky_at_the_true_sun_angle():
    z = math.radians(50.0)
    sun = np.array([math.sin(z), 0.0, math.cos(z)])
    below = np.array([[1.0, 0.0, -0.3], [-1.0, 0.0, -0.3], [0.0, 0.0, -1.0]])
    below /= np.linalg.norm(below, axis=1)[:, None]
    lux = skyf.preetham_sky_rgb(below, sun, 2.2, below_horizon="luxcore")
    assert np.all(skyf.preetham_sky_rgb(below, sun, 2.2) == 0.0)
    assert np.all(lux > 0.0)
    # theta clamped to 90 deg, gamma the true angle: the same as the horizon direction whose
    # angle to the sun is the same; the sun's side is brighter
    gamma = math.acos(float(below[0] @ sun))
    phi = math.acos(math.cos(gamma) / math.sin(z))       # on the horizon: cos g = sin z cos phi
    horizon = np.array([[math.cos(phi), math.sin(phi), 0.0]])
    ref = skyf.preetham_sky_rgb(horizon, sun, 2.2, below_horizon="luxcore")[0]
    np.testing.assert_allclose(lux[0], ref, rtol=1e-9)
    assert lux[0] @ LUM > 1.2 * (lux[1] @ LUM)
    # above the horizon nothing changes
    above = np.array([[0.3, 0.2, 0.9]]) / np.linalg.norm([0.3, 0.2, 0.9])
    np.testing.assert_array_equal(skyf.preetham_sky_rgb(above, sun, 2.2, below_horizon="luxcore"),
                                  skyf.preetham_sky_rgb(above, sun, 2.2))


def _read_pfm(path):
    with open(path, "rb") as f:
        data = f.read()
    head = data.split(b"\n", 3)
    w, h = (int(x) for x in head[1].split())
    img = np.frombuffer(head[3], dtype="<f4" if float(head[2]) < 0 else ">f4", count=w * h * 3)
    return img.reshape(h, w, 3)[::-1]          # PFM rows bottom first -> top first


def test_pbrt_writer_bakes_sky2_ground(tmp_path):
    r = Report()
    scene = reader.read(scene_path("luxcore", "scenes", "twosided", "twosided.cfg"), r, {})
    assert scene.world.params.get("sky_type") == "sky2"
    w = Report()
    files = writer.write(scene, str(tmp_path / "s.pbrt"), w, {"target": "pbrt-v3", "envmap_resolution": 32})
    pfm = [f for f in files if f.endswith(".pfm")]
    assert len(pfm) == 1
    img = _read_pfm(pfm[0]) @ LUM
    upper, lower = img[:16].mean(), img[16:].mean()
    assert upper > 0 and lower > 0.8 * upper
    assert any("LuxCore sky2's continuation" in x.message for x in w.warnings)


def test_luxcore_renders_the_lower_hemisphere_as_the_formula_shape():
    """pyluxcore, environment camera under sky2 alone, zenith sun: the lower hemisphere is lit
    (each row >= 0.8 x the horizon's, as the formula's 0.94-1.06; sky2's Hosek-Wilkie rows rise
    to 1.4 x towards the nadir, Preetham's to 1.06)."""
    import render
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "env.scn"), "w") as f:
            f.write('scene.camera.type = "environment"\nscene.camera.lookat.orig = 0 0 0\n'
                    'scene.camera.lookat.target = 0 1 0\nscene.camera.up = 0 0 1\n'
                    'scene.lights.sky.type = "sky2"\nscene.lights.sky.gain = 0.00008 0.00008 0.00008\n')
        with open(os.path.join(d, "env.cfg"), "w") as f:
            f.write('scene.file = "env.scn"\nfilm.width = 32\nfilm.height = 16\n')
        img = render.render_file(os.path.join(d, "env.cfg"), "luxcore", 32, 16, 4, seed=0, threads=1)
    rows = (img @ LUM).mean(axis=1)
    pre = (skyf.preetham_sky_latlong(16, (0, 0, 1), 2.2, below_horizon="luxcore") @ LUM).mean(axis=1)
    assert np.all(rows[8:] > 0.8 * rows[7]) and np.all(pre[8:] > 0.8 * pre[7])


def test_ground_scale_table():
    """The measured table on its grid, clamped outside it, never negative."""
    np.testing.assert_allclose(skyf.luxcore_sky2_ground_scale(3.0, 45.0), (2.197, 2.634, 2.118))
    np.testing.assert_allclose(skyf.luxcore_sky2_ground_scale(1.0, 95.0), skyf.luxcore_sky2_ground_scale(2.0, 88.0))
    assert np.all(skyf.LUXCORE_SKY2_GROUND_TO_PREETHAM >= 0.0)
    mid = skyf.luxcore_sky2_ground_scale(2.5, 0.0)
    np.testing.assert_allclose(mid, (np.array([0.696, 1.384, 1.424]) + [1.327, 2.267, 3.292]) / 2)


def test_mitsuba3_writes_a_luxcore_sky_as_the_baked_envmap(tmp_path):
    """Mitsuba 3: the same baked image as an envmap (sunsky has no ground), so the 'not written'
    warning is gone; Mitsuba 0.6 too (an EXR of the same image)."""
    from pbr_bridge.exporters.mitsuba import writer as mwriter
    r = Report()
    scene = reader.read(scene_path("luxcore", "scenes", "twosided", "twosided.cfg"), r, {})
    w = Report()
    files = mwriter.write(scene, str(tmp_path / "s.xml"), w, {"target": "mitsuba-3", "envmap_resolution": 32})
    text = open(tmp_path / "s.xml").read()
    assert 'type="envmap"' in text and 'type="sunsky"' not in text
    pfm = [f for f in files if f.endswith(".pfm")]
    img = _read_pfm(pfm[0]) @ LUM
    assert img[16:].mean() > 0.8 * img[:16].mean() > 0
    assert not any("below the horizon (its ground) is not written" in x.message for x in w.warnings)
    w6 = Report()
    mwriter.write(scene, str(tmp_path / "s6.xml"), w6, {"target": "mitsuba-0.6"})
    assert 'type="envmap"' in open(tmp_path / "s6.xml").read()


def test_mitsuba3_renders_the_envmap_sky_like_luxcore(tmp_path):
    """A white floor under the twosided sky alone: Mitsuba 3's export within 15% of LuxCore's
    mean (the floor sees the upper hemisphere, matched by the sky2 irradiance table)."""
    import render
    (tmp_path / "f.scn").write_text(
        'scene.camera.lookat.orig = 0 -3 2\nscene.camera.lookat.target = 0 0 0\nscene.camera.up = 0 0 1\n'
        'scene.camera.fieldofview = 30\n'
        'scene.lights.sky.type = "sky2"\nscene.lights.sky.gain = 0.00008 0.00008 0.00008\n'
        'scene.materials.white.type = "matte"\nscene.materials.white.kd = 0.5 0.5 0.5\n'
        'scene.shapes.floor.type = "mesh"\nscene.shapes.floor.ply = "floor.ply"\n'
        'scene.objects.floor.material = "white"\nscene.objects.floor.shape = "floor"\n')
    (tmp_path / "floor.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "-3 -3 0\n3 -3 0\n3 3 0\n-3 3 0\n3 0 1 2\n3 0 2 3\n")
    (tmp_path / "f.cfg").write_text('scene.file = "f.scn"\nfilm.width = 16\nfilm.height = 16\n'
                                    'path.pathdepth.total = 1\n')
    ref = render.render_file(str(tmp_path / "f.cfg"), "luxcore", 16, 16, 16, seed=0, threads=1)
    from pbr_bridge.exporters.mitsuba import writer as mwriter
    scene = reader.read(str(tmp_path / "f.cfg"), Report(), {})
    out = tmp_path / "mi" / "s.xml"
    out.parent.mkdir()
    mwriter.write(scene, str(out), Report(), {"target": "mitsuba-3", "envmap_resolution": 64})
    got = render.render_file(str(out), "mitsuba", 16, 16, 16, seed=0)
    c = slice(5, 11)
    ratio = float((got[c, c] @ LUM).mean() / (ref[c, c] @ LUM).mean())
    print("floor ratio", ratio)
    assert 0.85 < ratio < 1.15, ratio
