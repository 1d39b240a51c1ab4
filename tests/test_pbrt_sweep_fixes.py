"""pbrt writer regressions found by the end-to-end sweep (docs/sweep.md findings 1-3, 7)."""
import numpy as np
import pytest

from pbr_bridge.core.report import Report
from pbr_bridge.core.scene import Camera, Material, Medium, Scene, TextureRef, Texture
from pbr_bridge.exporters.pbrt import writer
from pbr_bridge.importers.pbrt import reader

TARGETS = ["pbrt-v3", "pbrt-v4"]


def trip(scene, tmp_path, target):
    r = Report()
    files = writer.write(scene, str(tmp_path / "out.pbrt"), r, {"target": target})
    return reader.read(files[0], Report(), {}), open(files[0]).read(), r


@pytest.mark.parametrize("target", TARGETS)
def test_rgb_medium_asymmetry_and_scale_are_written_as_floats(tmp_path, target):
    # LuxCore volumes give ``asymmetry`` per channel (sweep finding 1: TypeError).
    sc = Scene(media={"fog": Medium("fog", "homogeneous", {"sigma_a": (0.1, 0.2, 0.3), "sigma_s": (1.0, 1.0, 1.0),
                                                           "g": (0.2, 0.4, 0.6), "scale": (2.0, 2.0, 2.0)})})
    back, text, r = trip(sc, tmp_path, target)
    md = back.media["fog"]
    assert md.params["g"] == pytest.approx(0.4) and md.params["scale"] == pytest.approx(2.0)
    assert md.params["sigma_a"] == pytest.approx((0.1, 0.2, 0.3))
    msgs = [w.message for w in r.warnings]
    assert any("per-channel g" in m for m in msgs) and not any("per-channel scale" in m for m in msgs)


def test_equal_rgb_asymmetry_is_exact_without_warning(tmp_path):
    sc = Scene(media={"fog": Medium("fog", "homogeneous", {"sigma_s": (1.0, 1.0, 1.0), "g": (0.3, 0.3, 0.3)})})
    back, _, r = trip(sc, tmp_path, "pbrt-v4")
    assert back.media["fog"].params["g"] == pytest.approx(0.3)
    assert not r.warnings


@pytest.mark.parametrize("target", TARGETS)
def test_textured_mirror_reflectance(tmp_path, target):
    # A lux1 "mirror" with a textured Kr: conductor preset none (sweep finding 2: TypeError in v4).
    tex = Texture("kr", "checkerboard", {"tex1": (1.0, 1.0, 1.0), "tex2": (0.0, 0.0, 0.0)})
    m = Material("m", "conductor", {"preset": "none", "specular_reflectance": TextureRef("kr")})
    sc = Scene(materials={"m": m}, textures={"kr": tex})
    back, text, _ = trip(sc, tmp_path, target)
    if target == "pbrt-v4":
        assert '"texture reflectance" [ "kr" ]' in text
    else:
        assert '"texture Kr" [ "kr" ]' in text
    assert "kr" in back.textures


@pytest.mark.parametrize("target", TARGETS)
def test_orthographic_camera_keeps_its_view_width(tmp_path, target):
    # sweep finding 3: ValueError unpacking the (hx, hy, cx, cy) extents.
    from pbr_bridge.core.scene import RenderSettings
    cam = Camera(projection="orthographic", ortho_scale=3.0, fov_axis="x")
    sc = Scene(camera=cam, render=RenderSettings(width=64, height=32))
    back, text, _ = trip(sc, tmp_path, target)
    assert 'Camera "orthographic"' in text and "screenwindow" in text
    assert back.camera.projection == "orthographic"
    w = back.camera.ortho_scale if back.camera.fov_axis == "x" else back.camera.ortho_scale * 64 / 32
    assert w == pytest.approx(3.0)


# --- sky and sun_sky worlds (sweep finding 7) ----------------------------------------------

def _sun_sky_scene(kind="sun_sky", source="luxrender"):
    from pbr_bridge.core.scene import SourceRecord, World
    sun = np.array([0.3, -0.5, 0.8])
    sun = sun / np.linalg.norm(sun)
    params = {"light_type": "sunsky" if kind == "sun_sky" else "sky", "turbidity": 3.0,
              "sun_direction": tuple(sun)}
    w = World(kind, (1.0, 1.0, 1.0), 0.5, params=params, source=SourceRecord(source, "LightSource", "sunsky"))
    return Scene(world=w), sun


def _to_sun(light):
    z = np.asarray(light.matrix, float)[:3, 2]
    return z / np.linalg.norm(z)


@pytest.mark.parametrize("target", TARGETS)
def test_sun_sky_world_becomes_distant_sun_and_sky_image(tmp_path, target):
    from pbr_bridge.core.formulas import envmap, sky
    sc, sun = _sun_sky_scene()
    back, text, r = trip(sc, tmp_path, target)
    assert [l.kind for l in back.lights] == ["distant"]
    assert np.allclose(_to_sun(back.lights[0]), sun, atol=1e-8)
    zen = np.degrees(np.arccos(sun[2]))
    want = 0.5 * np.asarray(sky.luxcore_sun_irradiance(3.0, zen))
    assert np.allclose(back.lights[0].color, want, rtol=1e-8)
    assert back.world is not None and back.world.kind == "envmap"
    assert back.world.filename.endswith(".pfm") and (tmp_path / "textures").is_dir()
    codes = [w.code for w in r.warnings]
    assert codes.count("approximated-light") == 2 and "unsupported-feature" not in codes
    if target == "pbrt-v3":
        # the sky's brightest texel is circumsolar: back in the Blender world it points at the sun
        # (above the horizon: a LuxCore sky's lower hemisphere is the horizon's sky, as bright)
        img = envmap.read_pfm(back.world.filename)
        m = np.asarray(back.world.matrix, float) if back.world.matrix is not None else np.eye(4)
        h, w = img.shape[:2]
        uv = np.stack(np.meshgrid((np.arange(w) + 0.5) / w, (np.arange(h) + 0.5) / h), axis=-1)
        dirs = envmap.uv_to_direction(uv, "blender") @ m[:3, :3].T
        lum = np.where(dirs[..., 2] > 0, img.sum(axis=2), -np.inf)
        d = dirs.reshape(-1, 3)[int(np.argmax(lum))]
        assert np.arccos(np.clip(d @ sun, -1, 1)) < 2 * np.pi / img.shape[1] * 1.5


@pytest.mark.parametrize("target", TARGETS)
def test_sky_world_alone_is_an_infinite_light_without_sun(tmp_path, target):
    sc, _ = _sun_sky_scene("sky")
    back, text, r = trip(sc, tmp_path, target)
    assert back.lights == [] and back.world.kind == "envmap"
    assert '"infinite"' in text and '"distant"' not in text


def test_lux_sun_light_gets_the_measured_irradiance(tmp_path):
    from pbr_bridge.core.formulas import sky
    from pbr_bridge.core.scene import Light, SourceRecord
    sc = Scene(lights=[Light("sun", "sun", (2.0, 2.0, 2.0), 1.0, np.eye(4), {"turbidity": 2.2},
                             SourceRecord("luxcore", "scene.lights", "sun"))])
    back, _, _ = trip(sc, tmp_path, "pbrt-v4")
    assert np.allclose(back.lights[0].color, 2.0 * np.asarray(sky.luxcore_sun_irradiance(2.2, 0.0)))


def test_sun_of_a_sun_sky_world_renders_its_irradiance_in_rs_pbrt(tmp_path):
    """rs_pbrt (pbrt-v3): a white-ish floor under the written sun shows albedo/pi x E cos(theta),
    E from the measured LuxCore table (the sky is black here: rs_pbrt reads no PFM/EXR map and
    falls back to a constant 1, so the sky's share is measured apart and subtracted)."""
    import os
    import sys
    from conftest import ROOT
    from pbr_bridge.core.formulas import sky
    from pbr_bridge.core.scene import Object, RenderSettings, Shape
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    import render
    sc, sun = _sun_sky_scene()
    sc.world.scale = 1e-5
    cam = np.eye(4)
    cam[2, 3] = 1.0                                         # Blender camera looks down -Z
    sc.camera = Camera(matrix=cam, fov=10.0)
    sc.render = RenderSettings(width=16, height=16, spp=16, max_depth=2)
    sc.materials["w"] = Material("w", "diffuse", {"reflectance": (0.5, 0.5, 0.5)})
    sc.objects.append(Object("floor", np.diag([10.0, 10.0, 1.0, 1.0]), Shape("rectangle"), "w"))
    both = writer.write(sc, str(tmp_path / "a" / "s.pbrt"), Report(), {"target": "pbrt-v3"})[0]
    sc.world.kind = "sky"
    sky_only = writer.write(sc, str(tmp_path / "b" / "s.pbrt"), Report(), {"target": "pbrt-v3"})[0]
    got = (render.render_file(both, "rs_pbrt", 16, 16, 16).reshape(-1, 3).mean(0)
           - render.render_file(sky_only, "rs_pbrt", 16, 16, 16).reshape(-1, 3).mean(0))
    zen = np.degrees(np.arccos(sun[2]))
    want = 0.5 / np.pi * 1e-5 * np.asarray(sky.luxcore_sun_irradiance(3.0, zen)) * sun[2]
    assert np.allclose(got, want, rtol=0.04), (got, want)
    assert want.min() > 0.05                                # well above 8-bit quantisation


@pytest.mark.parametrize("turbidity,zenith_deg,measured", [
    # pi x radiance of a white plane under LuxCore sky2 alone (pyluxcore 2.11.2), off the table's grid
    (3.0, 36.1, (9826.5, 15279.6, 26688.0)),
    (5.0, 50.0, (17353.6, 21641.1, 28770.6)),
])
def test_sky2_image_gives_luxcores_horizontal_irradiance(tmp_path, turbidity, zenith_deg, measured):
    from pbr_bridge.core.formulas import envmap
    from pbr_bridge.core.scene import SourceRecord, World
    th = np.radians(zenith_deg)
    w = World("sky", (1.0, 1.0, 1.0), 1.0, params={"sky_type": "sky2", "turbidity": turbidity,
                                                   "sun_direction": (np.sin(th), 0.0, np.cos(th))},
              source=SourceRecord("luxcore", "scene.lights", "sky2"))
    back, _, r = trip(Scene(world=w), tmp_path, "pbrt-v3")
    img = envmap.read_pfm(back.world.filename).astype(np.float64)
    h, wd = img.shape[:2]
    up = np.maximum(np.cos(np.pi * (np.arange(h) + 0.5) / h), 0.0)     # Blender equirect: top row +Z
    e = (img * (envmap.latlong_texel_solid_angles(h, wd) * up)[:, None, None]).sum((0, 1))
    assert np.allclose(e, measured, rtol=0.06), (e, measured)
    print("sky2 irradiance ratio", (e / np.asarray(measured)).round(3))
    assert any("sky2" in x.message and x.code == "approximated-light" for x in r.warnings)


def test_v4_equal_area_sky_keeps_the_sun_side(tmp_path):
    """pbrt-v4: the equal-area square (pbrt light frame, then the written Transform) puts the
    circumsolar peak at the sun's Blender-world direction."""
    from pbr_bridge.core.formulas import envmap
    sc, sun = _sun_sky_scene("sky")
    r = Report()
    files = writer.write(sc, str(tmp_path / "out.pbrt"), r, {"target": "pbrt-v4", "envmap_resolution": 128})
    back = reader.read(files[0], Report(), {})
    assert back.world.params.get("parameterization") == "equal-area"
    square = envmap.read_pfm(back.world.filename)
    n = square.shape[0]
    d_light = envmap.equal_area_texel_directions(n).reshape(-1, 3)      # pbrt light frame
    dirs = (d_light @ envmap.ENV_FROM_BLENDER["pbrt"]) @ np.asarray(back.world.matrix, float)[:3, :3].T
    # above the horizon (a LuxCore sky's lower hemisphere is the horizon's sky, as bright)
    lum = np.where(dirs[:, 2] > 0, square.reshape(n * n, -1).sum(axis=1), -np.inf)
    d = dirs[int(np.argmax(lum))]
    assert np.degrees(np.arccos(np.clip(d @ sun, -1, 1))) < 4.0
