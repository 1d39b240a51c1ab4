"""Mitsuba writer: sky frame and LuxCore units, 0.6 sky as sunsky, scale textures written as what
they scale, an environment image's gamma baked into a linear copy (session 3 bench rows)."""
import math

import numpy as np
import pytest

from pbr_bridge.core.formulas import envmap as envf
from pbr_bridge.core.formulas import sky as skyf
from pbr_bridge.core.formulas.lights import luminance
from pbr_bridge.core.report import Report
from pbr_bridge.core.scene import Material, Scene, SourceRecord, Texture, TextureRef, World
from pbr_bridge.exporters.mitsuba import writer
from pbr_bridge.importers.pbrt.envimage import read_image, write_exr


def _mi():
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    return mi


def _plane_radiance(mi, sky_xml: str) -> np.ndarray:
    """Mean radiance of a white diffuse rectangle facing +Y (Mitsuba's up) under the emitter."""
    xml = f"""<scene version="3.0.0"><integrator type="direct"/>
    <sensor type="perspective"><float name="fov" value="5"/>
      <transform name="to_world"><lookat origin="0, 5, 0" target="0, 0, 0" up="0, 0, 1"/></transform>
      <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
      <sampler type="independent"><integer name="sample_count" value="64"/></sampler></sensor>
    <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/></transform>
      <bsdf type="diffuse"><rgb name="reflectance" value="1, 1, 1"/></bsdf></shape>
    {sky_xml}</scene>"""
    return np.array(mi.render(mi.load_string(xml))).reshape(-1, 3).mean(0)


def _emitter_xml(text: str) -> str:
    a = text.index("<emitter")
    return text[a:text.index("</emitter>", a) + len("</emitter>")]


def _sky_scene(kind="sky", source="mitsuba-3", color=(1.0, 1.0, 1.0), scale=1.0, params=None):
    p = {"sun_direction": (0.0, 0.0, 1.0), "turbidity": 3.0}
    p.update(params or {})
    return Scene(world=World(kind, color, scale, params=p, source=SourceRecord(source, "emitter", kind)))


def test_mitsuba3_sky_zenith_is_local_z_so_an_upright_sky_gets_a_to_world(tmp_path):
    """A sun at the zenith: without the to_world Mitsuba 3 puts it on the horizon (black sky)."""
    mi = _mi()
    out = tmp_path / "s.xml"
    writer.write(_sky_scene(), str(out), Report(), {"target": "mitsuba-3"})
    em = _emitter_xml(out.read_text())
    assert 'name="to_world"' in em
    lit = _plane_radiance(mi, em)
    bare = em.replace(em[em.index("<transform"):em.index("</transform>") + len("</transform>")], "")
    assert luminance(lit) > 0.05 and luminance(_plane_radiance(mi, bare)) < 1e-6


def test_luxcore_sky_is_an_envmap_in_luxcore_units(tmp_path):
    """A LuxCore sky2 (gain 0.5) to Mitsuba 3: an envmap of the baked image (not sunsky, which is
    black below the horizon), whose upper hemisphere gives a horizontal plane LuxCore sky2's
    irradiance (Preetham x luxcore_sky2_scale) x gain."""
    mi = _mi()
    zen = 30.0
    d = (math.sin(math.radians(zen)), 0.0, math.cos(math.radians(zen)))
    s = _sky_scene("sky", "luxcore", color=(0.5, 0.5, 0.5), params={"sun_direction": d, "turbidity": 2.0,
                                                                      "sky_type": "sky2"})
    out = tmp_path / "s.xml"
    r = Report()
    writer.write(s, str(out), r, {"target": "mitsuba-3"})
    em = _emitter_xml(out.read_text())
    assert 'type="envmap"' in em and 'type="sunsky"' not in em
    mi.file_resolver().prepend(str(tmp_path))      # the envmap's relative name
    e = math.pi * luminance(_plane_radiance(mi, em))
    lux = skyf.preetham_horizontal_irradiance(2.0, zen) * np.asarray(skyf.luxcore_sky2_scale(2.0, zen))
    assert e == pytest.approx(0.5 * luminance(lux), rel=0.05)


def test_scales_formula_is_the_tables_luminance_ratio_on_the_grid():
    k_sun, k_sky = skyf.mitsuba3_sunsky_scales_for_luxcore(3.0, 45.0)
    assert k_sun == pytest.approx(luminance(skyf.LUXCORE_SUN[1, 2]) / luminance(skyf.MITSUBA3_SUN[1, 2]))
    lux = skyf.preetham_horizontal_irradiance(3.0, 45.0) * np.asarray(skyf.luxcore_sky2_scale(3.0, 45.0))
    assert k_sky == pytest.approx(luminance(lux) / luminance(skyf.MITSUBA3_SKY[1, 2]))


def test_06_sky_is_sunsky_without_sun_and_loads_in_mitsuba3(tmp_path):
    mi = _mi()
    out = tmp_path / "s.xml"
    writer.write(_sky_scene(), str(out), Report(), {"target": "mitsuba-0.6"})
    em = _emitter_xml(out.read_text())
    assert 'type="sunsky"' in em and 'name="sunScale" value="0"' in em and 'type="sky"' not in em
    text = out.read_text().replace("<scene version=\"0.6.0\">", "<scene version=\"0.6.0\"><integrator type=\"path\"/>", 1)
    out.write_text(text)
    mi.load_file(str(out))


def _scale_scene(factor):
    img = Texture("img", "image", {"filename": "x.png"})
    one = Texture("one", "constant", {"value": factor})
    sc = Texture("kd", "scale", {"tex": TextureRef("img"), "scale": TextureRef("one")})
    return Scene(textures={"img": img, "one": one, "kd": sc},
                 materials={"m": Material("m", "diffuse", {"reflectance": TextureRef("kd")})})


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6"])
def test_scale_by_one_is_the_scaled_texture_itself(tmp_path, target):
    out = tmp_path / "s.xml"
    writer.write(_scale_scene((1.0, 1.0, 1.0)), str(out), Report(), {"target": target})
    text = out.read_text()
    assert 'type="scale"' not in text and '<ref name="reflectance" id="img"/>' in text


def test_scale_by_a_constant_is_06_scale_and_dropped_for_mitsuba3(tmp_path):
    out6, out3 = tmp_path / "a" / "s.xml", tmp_path / "b" / "s.xml"
    writer.write(_scale_scene(0.5), str(out6), Report(), {"target": "mitsuba-0.6"})
    r = Report()
    writer.write(_scale_scene(0.5), str(out3), r, {"target": "mitsuba-3"})
    assert 'type="scale"' in out6.read_text()
    assert '<ref name="reflectance" id="img"/>' in out3.read_text()
    assert any("scale factor 0.5 dropped" in w.message for w in r.warnings)


def test_bump_height_scaled_by_a_constant_texture_folds_into_bumpmap_scale(tmp_path):
    s = _scale_scene(0.02)
    s.textures["img"].value_type = s.textures["kd"].value_type = s.textures["one"].value_type = "float"
    s.materials = {"base": Material("base", "diffuse"),
                   "m": Material("m", "bump", {"height": TextureRef("kd")}, ["base"])}
    for target in ("mitsuba-3", "mitsuba-0.6"):
        out = tmp_path / target / "s.xml"
        writer.write(s, str(out), Report(), {"target": target})
        text = out.read_text()
        assert 'type="scale"' not in text and '<float name="scale" value="0.02"/>' in text


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6"])
def test_envmap_gamma_baked_into_a_linear_copy(tmp_path, target):
    src = tmp_path / "sky.exr"
    img = np.full((4, 8, 3), 0.5, np.float32)
    img[0, 0] = (2.0, 0.25, 1.0)
    write_exr(str(src), img)
    s = Scene(world=World("envmap", (1.0, 1.0, 1.0), 1.0, str(src), params={"gamma": 2.2}))
    out = tmp_path / target / "s.xml"
    files = writer.write(s, str(out), Report(), {"target": target})
    text = out.read_text()
    assert "gamma" not in text.split("<emitter")[1].split("</emitter>")[0].replace("_gamma2.2_", "")
    baked = [f for f in files if f.endswith("_linear.exr")]
    assert len(baked) == 1
    assert np.allclose(read_image(baked[0]), envf.apply_image_gamma(img, 2.2), rtol=1e-6)
    assert read_image(baked[0])[0, 1, 0] == pytest.approx(0.5 ** 2.2, rel=1e-5)


def test_image_channel_is_warned(tmp_path):
    """LuxCore imagemap ``channel`` (e.g. alpha as a mix amount): Mitsuba cannot select it (warned)."""
    s = Scene(textures={"a": Texture("a", "image", {"filename": "x.png", "channel": "alpha"}, "float")},
              materials={"m": Material("m", "mix", {"weight": TextureRef("a")}, ["d1", "d2"]),
                         "d1": Material("d1", "diffuse"), "d2": Material("d2", "diffuse")})
    r = Report()
    writer.write(s, str(tmp_path / "s.xml"), r, {"target": "mitsuba-3"})
    assert any("channel 'alpha' not selectable" in w.message for w in r.warnings)


def test_mitsuba3_sunsky_without_to_world_keeps_mitsubas_frame(tmp_path):
    """A Mitsuba 3 sunsky without to_world has its zenith on Mitsuba's world +Z (Blender -Y), not
    on the scene's up axis: the canonical sky carries that frame, and a Mitsuba 3 export gives it back."""
    import numpy as np
    from pbr_bridge.core.formulas import frames
    from pbr_bridge.core.report import Report
    from pbr_bridge.importers.mitsuba import reader
    from pbr_bridge.exporters.mitsuba import writer
    src = tmp_path / "sky.xml"
    src.write_text('<scene version="3.0.0"><emitter type="sunsky"><float name="turbidity" value="4"/>'
                   '</emitter></scene>')
    s = reader.read(str(src), Report(), {})
    m = np.array(s.world.params["matrix"]).reshape(4, 4)
    assert np.allclose(m, frames.object_to_blender(np.eye(4)))
    assert np.allclose(m[:3, 2], frames.point_to_blender([0, 0, 1]))
    out = tmp_path / "out" / "sky.xml"
    out.parent.mkdir()
    writer.write(s, str(out), Report(), {"target": "mitsuba-3"})
    s2 = reader.read(str(out), Report(), {})
    assert np.allclose(np.array(s2.world.params["matrix"]).reshape(4, 4), m)
