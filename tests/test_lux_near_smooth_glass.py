"""A rough dielectric with alpha <= 1e-3 from another format is written to LuxCore/LuxRender as
plain glass: LuxCore's roughglass renders such a lobe dark (matpreview (mitsuba 0.5)'s water,
alpha 1e-4: LuxCore 21.53 -> 27.80 dB, .lxs 21.36 -> 27.78, 64x48, 1024 spp, threads=1, against
Mitsuba 3; roughglass at u 1e-3 / 1e-2 renders 21.62 / 21.49, so not the roughness mapping)."""
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

XML = """<scene version="3.0.0">
  <bsdf type="roughdielectric" id="water"><float name="alpha" value="{a}"/>
    <float name="int_ior" value="1.33"/></bsdf>
  <shape type="sphere"><ref id="water"/></shape>
</scene>"""


def _lux(tmp_path, alpha, target, name):
    src = tmp_path / f"{name}.xml"
    src.write_text(XML.format(a=alpha))
    rep = Report()
    ext = ".cfg" if target == "luxcore" else ".lxs"
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / name / ("s" + ext)),
                                 target, rep)
    text = "".join(open(f).read() for f in files if f.endswith((".scn", ".lxs", ".lxm")))
    return text, rep


def test_near_smooth_is_glass_rough_stays_rough(tmp_path):
    text, rep = _lux(tmp_path, 1e-4, "luxcore", "a")
    assert 'water.type = "glass"' in text and "roughness" not in text
    assert any("written as LuxCore glass" in w.message for w in rep.warnings)
    text, _ = _lux(tmp_path, 0.05, "luxcore", "b")
    assert 'water.type = "roughglass"' in text
    text, _ = _lux(tmp_path, 1e-4, "luxrender", "c")
    assert '"string type" ["glass"]' in text and "uroughness" not in text


def test_a_luxcore_roughglass_keeps_its_type(tmp_path):
    scn = tmp_path / "r.scn"
    scn.write_text('scene.materials.g.type = "roughglass"\nscene.materials.g.uroughness = 0.0001\n'
                   'scene.materials.g.vroughness = 0.0001\n')
    s = pipeline.read_file(str(scn), Report())
    pipeline.write_scene(s, str(tmp_path / "o" / "o.cfg"), "luxcore", Report())
    assert 'g.type = "roughglass"' in (tmp_path / "o" / "o.scn").read_text()
