"""Mitsuba conductor features pbrt lacks: specular_reflectance and the Beckmann distribution.

pbrt-v3 metal / pbrt-v4 conductor have no factor on the Fresnel term and only Trowbridge-Reitz
lobes. The writer dropped the factor (veach-mis's plates, 0.3, rendered 3.3x too bright) and
wrote the Beckmann alpha unchanged; now the factor is folded into eta/k with the same
hemispherical albedo (fresnel.scaled_conductor_eta_k) and the alpha is mapped to the GGX alpha of
the same median cone (roughness.beckmann_to_ggx_alpha): veach-mis -> pbrt-v3 18.05 -> 25.48 dB
at 128x72, 64 spp (floor 33.81).
"""
import os
import re
import sys

import numpy as np
import pytest

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import fresnel
from pbr_bridge.core.report import Report

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402

ETA, K = (0.200438, 0.924033, 1.10221), (3.91295, 2.45285, 2.14219)
XML = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective"><float name="fov" value="20"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <bsdf type="roughconductor" id="plate">
    <float name="alpha" value="0.05"/><string name="distribution" value="beckmann"/>
    {sr}<rgb name="eta" value="{e}"/><rgb name="k" value="{k}"/>
  </bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="4"/></transform><ref id="plate"/></shape>
  <emitter type="constant"/>
</scene>"""
SR = '<rgb name="specular_reflectance" value="0.3, 0.3, 0.3"/>'


def _convert(tmp_path, target, sr=SR, name="a"):
    src = tmp_path / f"{name}.xml"
    src.write_text(XML.format(sr=sr, e=", ".join(map(str, ETA)), k=", ".join(map(str, K))))
    rep = Report()
    out = tmp_path / name / target / "scene.pbrt"
    out.parent.mkdir(parents=True)
    pipeline.write_scene(pipeline.read_file(str(src), Report()), str(out), target, rep)
    return out, out.read_text(), " ".join(str(w) for w in rep.warnings)


def _vec(text, name):
    return np.array([float(x) for x in re.search(r'"rgb %s" \[ ([-\d. e]+) \]' % name, text).group(1).split()])


def _albedo(n, k):
    x, w = np.polynomial.legendre.leggauss(64)
    mu = 0.5 * (x + 1)
    return np.array([np.sum(w * mu * fresnel.conductor_reflectance(mu, a, b)) for a, b in zip(n, k)])


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_specular_reflectance_folded_into_eta_k(tmp_path, target):
    _, text, warnings = _convert(tmp_path, target)
    n, k = _vec(text, "eta"), _vec(text, "k")
    assert np.allclose(_albedo(n, k), 0.3 * _albedo(ETA, K), rtol=1e-6)
    assert "specular_reflectance folded into eta/k" in warnings
    assert "dropped" not in warnings


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_beckmann_alpha_mapped_to_the_same_median_cone(tmp_path, target):
    _, text, warnings = _convert(tmp_path, target)
    a = float(re.search(r'"float roughness" \[ ([\d.e-]+) \]', text).group(1))
    assert a == pytest.approx(0.05 * np.sqrt(np.log(2)), rel=1e-6)
    assert "Beckmann alpha written as the Trowbridge-Reitz alpha" in warnings


def test_without_the_factor_eta_k_are_kept(tmp_path):
    _, text, warnings = _convert(tmp_path, "pbrt-v3", sr="")
    assert np.allclose(_vec(text, "eta"), ETA) and np.allclose(_vec(text, "k"), K)
    assert "specular_reflectance" not in warnings


def test_rs_pbrt_plate_is_dimmed_by_the_factor(tmp_path):
    tinted, _, _ = _convert(tmp_path, "pbrt-v3", name="tinted")
    plain, _, _ = _convert(tmp_path, "pbrt-v3", sr="", name="plain")
    a = render.render_file(str(tinted), "rs_pbrt", 16, 16, 16, 0)[4:12, 4:12].mean((0, 1))
    b = render.render_file(str(plain), "rs_pbrt", 16, 16, 16, 0)[4:12, 4:12].mean((0, 1))
    # a near-normal view of a uniform sky: the ratio lies between the R0 and the albedo ratios
    r0 = np.asarray(fresnel.conductor_r0(np.array(ETA), np.array(K)))
    x = fresnel.scaled_conductor_eta_k(np.array(ETA), np.array(K), 0.3)
    r0_new = np.asarray(fresnel.conductor_r0(x[0], x[1]))
    assert np.all(a / b > 0.9 * r0_new / r0) and np.all(a / b < 0.35), a / b


def test_blender_view_shows_the_grey_factor_as_an_exact_mix(blender, tmp_path):
    """Blender shows a grey factor exactly: the Metallic BSDF with the source's eta/k in a Mix
    Shader with a black Diffuse, factor 1 - s (formulas.cycles.factor_as_mix_weight; the earlier
    fold into IOR/Extinction rose to 1 at grazing: veach-mis's plates x1.3); no fold warning."""
    from pbr_bridge.importers import blender_builder
    src = tmp_path / "a.xml"
    src.write_text(XML.format(sr=SR, e=", ".join(map(str, ETA)), k=", ".join(map(str, K))))
    rep = Report()
    blender_builder.build(pipeline.read_file(str(src), Report()), blender.context, rep, {})
    nodes = blender.data.materials["plate"].node_tree.nodes
    metal = next(n for n in nodes if n.type == "BSDF_METALLIC")
    assert np.allclose(metal.inputs["IOR"].default_value, ETA, rtol=1e-5)
    assert np.allclose(metal.inputs["Extinction"].default_value, K, rtol=1e-5)
    assert metal.distribution == "BECKMANN"
    mix = next(n for n in nodes if n.type == "MIX_SHADER")
    assert mix.inputs[0].default_value == pytest.approx(0.7)
    assert mix.inputs[1].links[0].from_node == metal
    assert "specular_reflectance folded" not in " ".join(str(w) for w in rep.warnings)


MASK_XML = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective"><float name="fov" value="20"/>
    <transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <bsdf type="mask" id="cut"><float name="opacity" value="{op}"/>
    <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf></bsdf>
  <shape type="obj"><string name="filename" value="plate.obj"/><ref id="cut"/></shape>
  <emitter type="constant"><rgb name="radiance" value="0.2, 0.4, 1.0"/></emitter>
</scene>"""


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_opacity_mask_becomes_the_shape_alpha(tmp_path, target):
    """Mitsuba mask (and a mix with an interface child, LuxCore's null) is a cut-out: the shape's
    alpha, not a material (the writer dropped it: the plate rendered opaque)."""
    (tmp_path / "plate.obj").write_text("v -3 -3 0\nv 3 -3 0\nv 3 3 0\nv -3 3 0\nf 1 2 3 4\n")
    (tmp_path / "m.xml").write_text(MASK_XML.format(op=0.0))
    out = tmp_path / target / "s.pbrt"
    out.parent.mkdir()
    rep = Report()
    pipeline.write_scene(pipeline.read_file(str(tmp_path / "m.xml"), Report()), str(out), target, rep)
    text = out.read_text()
    assert '"float alpha" [ 0 ]' in text
    if target == "pbrt-v3":
        img = render.render_file(str(out), "rs_pbrt", 16, 16, 4, 0)[4:12, 4:12].mean((0, 1))
        assert np.allclose(img, (0.2, 0.4, 1.0), rtol=0.05), img      # the sky through the cut-out


def test_mix_with_an_interface_child_is_a_cut_out(tmp_path):
    from pbr_bridge.core.scene import Material, TextureRef, Texture
    from pbr_bridge.exporters.pbrt import writer
    (tmp_path / "plate.obj").write_text("v -3 -3 0\nv 3 -3 0\nv 3 3 0\nv -3 3 0\nf 1 2 3 4\n")
    (tmp_path / "m.xml").write_text(MASK_XML.format(op=1.0))
    s = pipeline.read_file(str(tmp_path / "m.xml"), Report())
    s.textures["a"] = Texture("a", "checkerboard", {"tex1": 0.0, "tex2": 1.0}, value_type="float")
    s.materials["null"] = Material("null", "interface", {})
    s.materials["white"] = Material("white", "diffuse", {})
    s.materials["cutmix"] = Material("cutmix", "mix", {"weight": TextureRef("a")}, children=["white", "null"])
    for o in s.objects:
        o.material = "cutmix"
    out = tmp_path / "mix" / "s.pbrt"
    out.parent.mkdir()
    writer.write(s, str(out), Report(), {"target": "pbrt-v3"})
    text = out.read_text()
    # children[1] (the interface) has weight a, so the white's opacity is 1 - a
    assert 'Texture "a__one_minus" "float" "mix" "float tex1" [ 1 ] "float tex2" [ 0 ] "texture amount" [ "a" ]' in text
    assert '"texture alpha" [ "a__one_minus" ]' in text
    assert 'NamedMaterial "white"' in text
