"""pbrt-v3 plastic as Mitsuba blendbsdf and as a Blender Mix Shader (core.material_forms).

pbrt-v3's plastic adds a Lambert lobe and a GGX lobe whose Fresnel is FresnelDielectric(1.5, 1)
(pbrt-v3 issue #210: total reflection past a 41.8 deg half-angle).  The Mitsuba writer and the
Blender view now show it as ``(1 - a) diffuse(kd') + a conductor(n 1/1.5, k 0)`` (a = Ks,
kd' = Kd / (1 - a)), as the Lux writers do.  Bench killeroo-simple (pbrt-v3), 128 px 64 spp,
floor 34.17 dB: -> mitsuba-3 30.96 -> 34.10 dB, -> blender 31.87 -> 34.11."""
import os
import re
import sys

import numpy as np

from conftest import ROOT
from pbr_bridge.core import material_forms, pipeline
from pbr_bridge.core.report import Report
from test_lux_rows_pbrt_plastic import SCENE

sys.path.insert(0, os.path.join(ROOT, "bench"))
from render import render_file  # noqa: E402


def _scene(tmp_path, kd="0.2 0.2 0.2"):
    src = tmp_path / "p.pbrt"
    src.write_text(SCENE.replace("MAT", "plastic").replace('"rgb Kd" [0.2 0.2 0.2]', f'"rgb Kd" [{kd}]'))
    return src, pipeline.read_file(str(src), Report())


def test_shared_module_is_what_the_lux_writers_use():
    from pbr_bridge.exporters.luxcore import materials as lux
    assert lux.pbrt3_additive is material_forms.pbrt3_additive
    assert lux.additive_lobes is material_forms.additive_lobes


def test_mitsuba_writes_blendbsdf_of_diffuse_and_k0_roughconductor(tmp_path):
    src, scene = _scene(tmp_path, "0.1 0.2 0.3")          # kd' = Kd / (1 - 0.6)
    for target in ("mitsuba-3", "mitsuba-0.6"):
        rep = Report()
        out = tmp_path / target / "p.xml"
        pipeline.write_scene(scene, str(out), target, rep)
        xml = out.read_text()
        m = re.search(r'<bsdf type="blendbsdf" id="plastic">\s*<float name="weight" value="0.6"/>\s*'
                      r'<bsdf type="diffuse">\s*<rgb name="reflectance" value="([0-9., ]+)"/>\s*</bsdf>\s*'
                      r'<bsdf type="roughconductor">\s*<rgb name="eta" value="0.6666666666666666, '
                      r'0.6666666666666666, 0.6666666666666666"/>\s*<rgb name="k" value="0, 0, 0"/>\s*'
                      r'<float name="alpha" value="([0-9.]+)"/>\s*<string name="distribution" value="ggx"/>', xml)
        assert m, xml
        assert np.allclose([float(x) for x in m.group(1).split(",")], (0.25, 0.5, 0.75), rtol=0, atol=1e-12)
        assert abs(float(m.group(2)) - scene.materials["plastic"].params["alpha_u"]) < 1e-12
        assert "roughplastic" not in xml and "diffuse_reflectance" not in xml
        assert any("blendbsdf mix of diffuse and roughconductor" in w.message for w in rep.warnings)


def test_mitsuba_uber_of_index_1_is_its_diffuse(tmp_path):
    src = tmp_path / "u.pbrt"
    src.write_text(SCENE.replace('"MAT" "rgb Kd" [0.2 0.2 0.2]', '"uber" "float index" [1] "rgb Kd" [0.64 0.64 0.64]'))
    scene = pipeline.read_file(str(src), Report())
    pipeline.write_scene(scene, str(tmp_path / "m" / "u.xml"), "mitsuba-3", Report())
    xml = (tmp_path / "m" / "u.xml").read_text()
    assert re.search(r'<bsdf type="diffuse" id="uber">\s*<rgb name="reflectance" value="0.64, 0.64, 0.64"/>', xml)
    assert "conductor" not in xml


def test_mitsuba_render_matches_rs_pbrt_where_the_coat_did_not(tmp_path):
    """The plane below the light at grazing angles: pbrt-v3's plastic reflects the light totally
    there; the old roughplastic (a coating, no total reflection) rendered it far darker."""
    src, scene = _scene(tmp_path)
    out = tmp_path / "m3" / "p.xml"
    pipeline.write_scene(scene, str(out), "mitsuba-3", Report())
    old = tmp_path / "m3" / "old.xml"
    # the writer's output before: roughplastic, Kd raised by fresnel.additive_to_coated_diffuse
    # (x1.2 for eta 1.5, alpha 0.31, close enough for a 0.2x gap), Ks 0.6
    old.write_text(re.sub(r'<bsdf type="blendbsdf" id="plastic">.*?</bsdf>\s*</bsdf>',
                          '<bsdf type="roughplastic" id="plastic"><rgb name="diffuse_reflectance" value="0.24"/>'
                          '<float name="int_ior" value="1.5"/><float name="ext_ior" value="1"/>'
                          '<rgb name="specular_reflectance" value="0.6"/><float name="alpha" value="0.3125"/>'
                          '<string name="distribution" value="ggx"/></bsdf>', out.read_text(), flags=re.S))
    kw = dict(width=32, height=32, spp=64)
    ref = render_file(str(src), "rs_pbrt", **kw)[12:31].mean()
    new = render_file(str(out), "mitsuba", **kw)[12:31].mean() / ref
    before = render_file(str(old), "mitsuba", **kw)[12:31].mean() / ref
    assert 0.93 < new < 1.07, new
    assert before < 0.4, before          # measured 0.99 and 0.18


def test_blender_view_is_mix_of_diffuse_and_k0_metallic_and_walks_back(blender, tmp_path):
    from pbr_bridge.core.dump import dump_scene
    src, scene = _scene(tmp_path)
    canon = scene.materials["plastic"]
    pipeline.import_file(str(src))
    bm = next(m for m in blender.data.materials if m.pbr_bridge.canonical_json and "plastic" in m.name)
    nodes = bm.node_tree.nodes
    out = next(n for n in nodes if n.bl_idname == "ShaderNodeOutputMaterial")
    mix = out.inputs["Surface"].links[0].from_node
    assert mix.bl_idname == "ShaderNodeMixShader" and abs(mix.inputs[0].default_value - 0.6) < 1e-6
    d, metal = (mix.inputs[i].links[0].from_node for i in (1, 2))
    assert d.bl_idname == "ShaderNodeBsdfDiffuse" and np.allclose(d.inputs["Color"].default_value[:3], 0.5)
    assert metal.bl_idname == "ShaderNodeBsdfMetallic" and metal.fresnel_type == "PHYSICAL_CONDUCTOR"
    assert metal.distribution == "GGX"
    assert np.allclose(metal.inputs["IOR"].default_value, 1 / 1.5, atol=1e-6)
    assert np.allclose(metal.inputs["Extinction"].default_value, 0.0)
    assert abs(metal.inputs["Roughness"].default_value ** 2 - canon.params["alpha_u"]) < 1e-6
    walked = pipeline.walk_scene(blender.context, Report())
    back = walked.materials["plastic"]
    assert back.kind == "coated_diffuse" and back.params == canon.params
    assert back.source is not None and (back.source.format, back.source.type) == ("pbrt-v3", "plastic")
    assert "coated_diffuse" in dump_scene(walked)
