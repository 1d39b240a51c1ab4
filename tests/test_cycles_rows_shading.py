"""The Blender view of features the bench's Cycles rows fell short on (helper cycles-rows).

* A conductor's grey ``specular_reflectance`` (Mitsuba's factor on the Fresnel term) is a Mix
  with a black Diffuse BSDF, exact; it was folded into IOR/Extinction (same albedo), whose
  dielectric-like curve rises to 1 at grazing: veach-mis -> blender 26.38 -> 27.99 dB (128x72, 64
  spp, floor 33.81; at 1024 spp 29.64 -> 33.72).
* A one-sided emitter's material samples only its emitting side (``emission_sampling``): AUTO
  sampled the black back of veach-mis's sphere lights (27.99 -> 28.51 dB).
* An image texture's ``channel`` (LuxCore imagemap ``channel = alpha``) picks the node's output,
  and one file read as colour and as float gets two datablocks (the float one's Non-Color showed
  the colour texture unlinearised): luxcore simple-mat 18.11 -> 19.43 dB aligned (floor 20.44).
  A numeric ``gamma`` (LuxCore's default 2.2) decodes the raw value as v^gamma, not sRGB.
* A coated_diffuse with a coloured coat tint (LuxCore glossy2 ks (0, 0.5, 0)) is a Schlick coat
  (Metallic BSDF F82 with a white edge tint) over the base x (1 - F0): 19.43 -> 20.38 dB aligned.
"""
import os
import sys

import numpy as np
import pytest

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import cycles
from pbr_bridge.core.report import Report

from conftest import ROOT, luxcore_channel_card

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402

ETA, K = (0.200438, 0.924033, 1.10221), (3.91295, 2.45285, 2.14219)
PLATE = """<scene version="3.0.0">
  <integrator type="path"><integer name="max_depth" value="2"/></integrator>
  <sensor type="perspective"><float name="fov" value="20"/>
    <transform name="to_world"><lookat origin="0,-4.8,1.3" target="0,0,0" up="0,0,1"/></transform>
    <film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/></film>
  </sensor>
  <bsdf type="roughconductor" id="plate">
    <float name="alpha" value="0.05"/><string name="distribution" value="beckmann"/>
    <rgb name="specular_reflectance" value="0.3, 0.3, 0.3"/>
    <rgb name="eta" value="{e}"/><rgb name="k" value="{k}"/>
  </bsdf>
  <shape type="rectangle"><transform name="to_world"><scale value="4"/></transform><ref id="plate"/></shape>
  <emitter type="constant"/>
</scene>""".format(e=", ".join(map(str, ETA)), k=", ".join(map(str, K)))


def _build(bpy, path):
    from pbr_bridge.importers import blender_builder
    rep = Report()
    blender_builder.build(pipeline.read_file(str(path), Report()), bpy.context, rep, {})
    return rep


def _nodes(bpy, mat, kind):
    return [n for n in bpy.data.materials[mat].node_tree.nodes if n.bl_idname == kind]


def test_grey_conductor_factor_is_an_exact_mix(blender, tmp_path):
    src = tmp_path / "plate.xml"
    src.write_text(PLATE)
    _build(blender, src)
    metal, = _nodes(blender, "plate", "ShaderNodeBsdfMetallic")
    assert np.allclose(metal.inputs["IOR"].default_value, ETA, atol=1e-5)     # the source's eta/k
    assert np.allclose(metal.inputs["Extinction"].default_value, K, atol=1e-5)
    assert metal.distribution == "BECKMANN"
    mix = metal.outputs[0].links[0].to_node
    assert mix.bl_idname == "ShaderNodeMixShader" and mix.inputs[0].default_value == pytest.approx(0.7)
    black = mix.inputs[2].links[0].from_node
    assert black.bl_idname == "ShaderNodeBsdfDiffuse" and tuple(black.inputs["Color"].default_value)[:3] == (0, 0, 0)
    assert cycles.factor_as_mix_weight(0.3) == pytest.approx(0.7)


def test_grey_conductor_factor_renders_as_mitsuba_at_grazing_view(blender, tmp_path):
    """A plate seen 75 deg off its normal under a white sky: 0.3 x the conductor's Fresnel stays
    near 0.29; the old fold (k = 0, eta 3.09/2.23/2.00) rose towards 1 (measured: x1.27/1.58/1.68)."""
    src = tmp_path / "plate.xml"
    src.write_text(PLATE)
    _build(blender, src)
    blend = tmp_path / "plate.blend"
    blender.ops.wm.save_as_mainfile(filepath=str(blend))
    ref = render.render_file(str(src), "mitsuba", 16, 16, 64, seed=0)
    img = render.render_file(str(blend), "cycles", 16, 16, 64, seed=0)
    ratio = img[4:12, 4:12].mean((0, 1)) / ref[4:12, 4:12].mean((0, 1))
    assert np.all(np.abs(ratio - 1) < 0.05), ratio


def test_one_sided_emitter_samples_its_front_only(blender, tmp_path):
    src = tmp_path / "light.xml"
    src.write_text("""<scene version="3.0.0">
  <sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform></sensor>
  <shape type="rectangle"><emitter type="area"><rgb name="radiance" value="5, 5, 5"/></emitter></shape>
</scene>""")     # a rectangle: an emitting sphere is now a Cycles sphere light, not a mesh
    _build(blender, src)
    em = [m for m in blender.data.materials if m.node_tree and
          any(n.bl_idname == "ShaderNodeEmission" for n in m.node_tree.nodes)]
    assert em and all(m.cycles.emission_sampling == "FRONT" for m in em)


def _luxcore_scene(tmp_path, ks="0.0 0.5 0.0"):
    from PIL import Image
    rgba = np.zeros((4, 4, 4), np.uint8)
    rgba[..., :3] = 200
    rgba[..., 3] = np.array([[0, 255, 0, 255]] * 4, np.uint8)
    Image.fromarray(rgba, "RGBA").save(tmp_path / "rgba.png")
    (tmp_path / "quad.ply").write_text(
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "property float u\nproperty float v\nelement face 1\nproperty list uchar int vertex_indices\n"
        "end_header\n-1 -1 0 0 0\n1 -1 0 1 0\n1 1 0 1 1\n-1 1 0 0 1\n4 0 1 2 3\n")
    (tmp_path / "s.scn").write_text(f"""scene.camera.lookat = 0 -3 3 0 0 0
scene.textures.col.type = imagemap
scene.textures.col.file = rgba.png
scene.textures.cut.type = imagemap
scene.textures.cut.file = rgba.png
scene.textures.cut.channel = alpha
scene.materials.tex.type = matte
scene.materials.tex.kd = col
scene.materials.null.type = null
scene.materials.cutout.type = mix
scene.materials.cutout.amount = cut
scene.materials.cutout.material1 = null
scene.materials.cutout.material2 = tex
scene.materials.green.type = glossy2
scene.materials.green.kd = 0.0 0.5 0.0
scene.materials.green.ks = {ks}
scene.objects.a.ply = quad.ply
scene.objects.a.material = cutout
scene.objects.b.ply = quad.ply
scene.objects.b.material = green
""")
    (tmp_path / "s.cfg").write_text("scene.file = s.scn\nfilm.width = 16\nfilm.height = 16\n")
    return tmp_path / "s.cfg"


def _image_nodes(bpy):
    return {n.label: n for m in bpy.data.materials if m.node_tree
            for n in m.node_tree.nodes if n.bl_idname == "ShaderNodeTexImage"}


def test_image_channel_and_gamma(blender, tmp_path):
    """LuxCore imagemap: ``channel = alpha`` is the node's Alpha output; gamma 2.2 (LuxCore's
    default) is the raw value to the power 2.2 (a Gamma node on a Non-Color image), not sRGB."""
    _build(blender, _luxcore_scene(tmp_path))
    tex = _image_nodes(blender)
    cut, col = tex["cut"], tex["col"]
    assert cut.outputs["Alpha"].is_linked and not cut.outputs["Color"].is_linked
    assert cut.outputs["Alpha"].links[0].to_node.bl_idname == "ShaderNodeMixShader"
    assert col.image.colorspace_settings.name == "Non-Color"
    g = col.outputs["Color"].links[0].to_node
    assert g.bl_idname == "ShaderNodeGamma" and g.inputs["Gamma"].default_value == pytest.approx(2.2)


def test_one_image_datablock_per_colour_space(blender, tmp_path):
    """One file read as a colour texture (sRGB) and as a float texture (Non-Color): two
    datablocks (one shared datablock turned the colour texture Non-Color)."""
    from PIL import Image
    Image.fromarray(np.full((4, 4, 3), 128, np.uint8)).save(tmp_path / "t.png")
    src = tmp_path / "s.pbrt"
    src.write_text("""LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective"
WorldBegin
Texture "c" "spectrum" "imagemap" "string filename" "t.png"
Texture "f" "float" "imagemap" "string filename" "t.png"
Material "matte" "texture Kd" "c" "texture bumpmap" "f"
Shape "trianglemesh" "integer indices" [0 1 2] "point P" [-1 -1 0 1 -1 0 0 1 0]
WorldEnd
""")
    _build(blender, src)
    tex = _image_nodes(blender)
    assert tex["c"].image != tex["f"].image
    assert tex["c"].image.colorspace_settings.name == "sRGB"
    assert tex["f"].image.colorspace_settings.name == "Non-Color"


def test_coloured_coat_tint_is_a_schlick_coat(blender, tmp_path):
    rep = _build(blender, _luxcore_scene(tmp_path))
    metal, = _nodes(blender, "green", "ShaderNodeBsdfMetallic")
    assert metal.fresnel_type == "F82"
    assert np.allclose(metal.inputs["Base Color"].default_value[:3], (0, 0.5, 0), atol=1e-4)   # ks: F0
    assert tuple(metal.inputs["Edge Tint"].default_value)[:3] == (1, 1, 1)                    # pure Schlick
    base, = _nodes(blender, "green", "ShaderNodeBsdfDiffuse")
    assert np.allclose(base.inputs["Color"].default_value[:3], (0, 0.25, 0), atol=1e-4)        # kd (1 - F0)
    assert not _nodes(blender, "green", "ShaderNodeBsdfPrincipled")
    assert "Schlick coat" in " ".join(str(w) for w in rep.warnings)


def test_grey_coat_keeps_the_principled_coat(blender, tmp_path):
    _build(blender, _luxcore_scene(tmp_path, ks="0.5 0.5 0.5"))
    assert _nodes(blender, "green", "ShaderNodeBsdfPrincipled")
    assert not _nodes(blender, "green", "ShaderNodeBsdfMetallic")



@pytest.mark.parametrize("channel", ["alpha", "green", "colored_mean"])
def test_image_channel_renders_what_luxcore_reads(blender, tmp_path, channel):
    """A LuxCore matte whose kd is one channel of an RGBA PNG (255, 64, 128, 128), gamma 2.2, under
    a constant white light renders kd in Cycles: the value LuxCore reads (formulas.textures.
    select_image_channel, measured with pyluxcore; alpha raw, colour decoded as v^2.2).  Before:
    alpha gave the colour's luminance, and green (64/255) decoded by sRGB was 0.051, not 0.048."""
    from pbr_bridge.core.formulas import textures as texf
    cfg, img = luxcore_channel_card(str(tmp_path), channel)
    _build(blender, cfg)
    blend = tmp_path / "s.blend"
    blender.ops.wm.save_as_mainfile(filepath=str(blend))
    im = render.render_file(str(blend), "cycles", 16, 16, 16, seed=0)
    want = texf.select_image_channel(img / 255.0, channel, 2.2)[0, 0]
    assert im[4:12, 4:12].mean() == pytest.approx(want, rel=0.03, abs=2e-3)
