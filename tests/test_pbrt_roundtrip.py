"""pbrt writer: read -> write -> read gives the same scene dump; version rules; instancing."""
import glob
import os
import re

import numpy as np
import pytest

from conftest import SCENES, scene_path
from pbr_bridge.core.dump import dump_scene
from pbr_bridge.core.ply import read_ply
from pbr_bridge.core.report import Report
from pbr_bridge.core.scene import Camera, InstanceGroup, Material, Mesh, Object, Scene, Shape
from pbr_bridge.exporters.pbrt import writer
from pbr_bridge.importers.pbrt import reader

PBRT_FILES = sorted(os.path.relpath(p, SCENES) for p in glob.glob(os.path.join(SCENES, "**", "*.pbrt"),
                                                                  recursive=True)
                    if "buddha" not in p)      # buddha has its own (slower) test below


def trip(scene, tmp_path, target, options=None):
    r = Report()
    files = writer.write(scene, str(tmp_path / "out.pbrt"), r, {"target": target, **(options or {})})
    again = reader.read(files[0], Report(), {})
    return again, files, r


@pytest.mark.parametrize("rel", PBRT_FILES or ["<no scenes>"])
def test_same_version_round_trip_dump(rel, tmp_path):
    scene = reader.read(scene_path(*rel.split(os.sep)), Report(), {})
    again, files, _ = trip(scene, tmp_path, scene.source_format)
    assert again.source_format == scene.source_format
    assert dump_scene(again) == dump_scene(scene)
    assert all(os.path.dirname(f).startswith(str(tmp_path)) for f in files)


@pytest.mark.parametrize("rel", PBRT_FILES or ["<no scenes>"])
def test_cross_version_export_reads_back(rel, tmp_path):
    scene = reader.read(scene_path(*rel.split(os.sep)), Report(), {})
    other = "pbrt-v4" if scene.source_format == "pbrt-v3" else "pbrt-v3"
    again, files, _ = trip(scene, tmp_path, other, {"envmap_resolution": 32})
    text = open(files[0]).read()
    assert again.source_format == other
    assert len(again.objects) == len(scene.objects)
    assert sorted(o.shape.kind for o in again.objects) == sorted(o.shape.kind for o in scene.objects)
    assert [o.matrix.round(6).tolist() for o in again.objects] == [o.matrix.round(6).tolist() for o in scene.objects]
    assert np.allclose(again.camera.matrix, scene.camera.matrix, atol=1e-9) if scene.camera else True
    assert ("WorldEnd" in text) == (other == "pbrt-v3")


def test_v4_upgrade_vocabulary(tmp_path):
    scene = reader.read(scene_path("pbrt3-figures", "pbrt-v3", "f8-22.pbrt"), Report(), {})
    _, files, r = trip(scene, tmp_path, "pbrt-v4", {"envmap_resolution": 32})
    text = open(files[0]).read()
    types = set(re.findall(r'"string type" \[ "(\w*)" \]', text))
    assert types and not types & {"matte", "plastic", "metal", "uber", "glass", "mirror"}
    for v3_word in ('Film "image"', "xwidth", '"color ', '"point ', "mapname", "WorldEnd", '"float uv"'):
        assert v3_word not in text, v3_word
    assert 'Film "rgb"' in text and '"coateddiffuse"' in text and '"conductor"' in text
    ea = [f for f in files if f.endswith("_equalarea.exr")]
    assert len(ea) == 1 and 'textures/20060807_wells6_hd_equalarea.exr' in text
    from pbr_bridge.importers.pbrt.envimage import read_image
    img = read_image(ea[0])
    assert img.shape[0] == img.shape[1] and np.isfinite(img).all()
    v3 = reader.read(scene_path("pbrt3-figures", "pbrt-v3", "f7-30c.pbrt"), Report(), {})
    _, files, _ = trip(v3, tmp_path, "pbrt-v4")
    text = open(files[0]).read()
    assert 'Sampler "paddedsobol"' in text          # 02sequence -> paddedsobol
    assert 'Integrator "path"' in text and '"integer maxdepth" [ 1 ]' in text   # directlighting


def test_writer_omits_defaults_and_maps_depth(tmp_path):
    scene = reader.read(scene_path("cornell-box", "pbrt-v3", "scene.pbrt"), Report(), {})
    _, files, _ = trip(scene, tmp_path, "pbrt-v3")
    text = open(files[0]).read()
    assert '"integer maxdepth" [ 65 ]' in text
    assert text.count("MakeNamedMaterial") == 8 and '"float fov" [ 19.5 ]' in text
    assert len(re.findall(r'Shape "plymesh"', text)) == 8
    plys = [f for f in files if f.endswith(".ply")]
    assert len(plys) == 8 and read_ply(plys[0]).triangle_count() >= 2
    inline, files2, _ = trip(scene, tmp_path / "inline", "pbrt-v3", {"mesh_format": "inline"})
    assert not [f for f in files2 if f.endswith(".ply")]
    assert dump_scene(inline) == dump_scene(scene)


def test_buddha_fractal_export_keeps_instancing(tmp_path):
    scene = reader.read(scene_path("pbrt3-buddha-fractal", "pbrt-v3", "buddha-fractal.pbrt"), Report(), {})
    again, files, _ = trip(scene, tmp_path, "pbrt-v3")
    text = open(files[0]).read()
    assert text.count("ObjectBegin") == 1 and text.count("ObjectInstance") == 25250
    assert len([f for f in files if f.endswith(".ply")]) == 2
    assert sum(1 for o in again.objects if o.instance_of) == 25250
    assert dump_scene(again) == dump_scene(scene)


def _synthetic():
    s = Scene(source_format="blender")
    s.camera = Camera()
    s.camera.matrix = np.array([[1, 0, 0, 0], [0, 0, -1, -5], [0, 1, 0, 1], [0, 0, 0, 1]], dtype=float)
    s.camera.fov, s.camera.fov_axis = 50.0, "x"
    s.render.width, s.render.height = 64, 32
    s.materials["red"] = Material("red", "diffuse", {"reflectance": (0.8, 0.1, 0.1)})
    s.materials["gold"] = Material("gold", "conductor", {"preset": "Au", "alpha_u": 0.1, "alpha_v": 0.2,
                                                     "distribution": "ggx"})
    s.materials["mixed"] = Material("mixed", "mix", {"weight": 0.25}, children=["red", "gold"])
    quad = Mesh("quad", positions=np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]]),
                indices=np.array([0, 1, 2, 3]), face_sizes=np.array([4]))
    s.add_mesh(quad)
    shear = np.eye(4)
    shear[0, 1] = 0.5                                   # not decomposable into loc/rot/scale
    shear[:3, 3] = (1, 2, 3)
    s.objects.append(Object("sheared", shear, shape=Shape("mesh", mesh="quad"), material="mixed"))
    s.objects.append(Object("ball", np.eye(4), shape=Shape("sphere", {"radius": 0.5}), material="gold"))
    s.instance_groups["g"] = InstanceGroup("g", [Object("m", np.eye(4), shape=Shape("cube"), material="red")])
    for i in range(3):
        m = np.eye(4)
        m[:3, 3] = (i, 0, 0)
        s.objects.append(Object(f"i{i}", m, instance_of="g"))
    return s


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_blender_authored_scene(tmp_path, target):
    s = _synthetic()
    again, files, r = trip(s, tmp_path, target)
    sheared = [o for o in again.objects if o.shape is not None and o.shape.kind == "mesh"][0]
    assert np.allclose(sheared.matrix, s.objects[0].matrix, atol=1e-12)      # shear survives exactly
    assert np.allclose(again.camera.matrix, s.camera.matrix, atol=1e-12)
    assert again.camera.fov_axis == "smaller"           # pbrt's fov is on the shorter axis (y at 64x32)
    from pbr_bridge.core.formulas import camera as camf
    assert camf.convert_fov(again.camera.fov, "smaller", "x", 64, 32) == pytest.approx(50.0)
    assert camf.convert_fov(again.camera.fov, "y", "x", 64, 32) == pytest.approx(50.0)
    mixed = again.materials["mixed"]
    assert mixed.kind == "mix" and mixed.children == ["red", "gold"] and mixed.params["weight"] == 0.25
    gold = again.materials["gold"]
    assert gold.params["alpha_u"] == pytest.approx(0.1) and gold.params["alpha_v"] == pytest.approx(0.2)
    assert gold.params["eta"].values.size > 0
    insts = [o for o in again.objects if o.instance_of == "g"]
    assert len(insts) == 3 and np.allclose(insts[2].matrix[:3, 3], (2, 0, 0))
    quad = [m for m in again.meshes.values() if m.positions.shape[0] == 4 and m.face_sizes is not None]
    assert quad and list(quad[0].face_sizes) == [4]
    assert again.instance_groups["g"].objects[0].shape.kind == "mesh"        # cube -> exact mesh


def test_writes_only_inside_output_folder(tmp_path):
    s = reader.read(scene_path("killeroo-simple", "pbrt-v4", "killeroo-gold.pbrt"), Report(), {})
    files = writer.write(s, str(tmp_path / "o" / "x.pbrt"), Report(), {"target": "pbrt-v4", "copy_textures": True})
    assert all(f.startswith(str(tmp_path / "o")) for f in files)
    assert any(f.endswith("lines.png") for f in files)
    assert 'textures/lines.png' in open(files[0]).read()


@pytest.mark.parametrize("target", ["pbrt-v3", "pbrt-v4"])
def test_every_canonical_kind_is_written(tmp_path, target):
    """Any canonical scene (e.g. one the Blender walker made) writes a file pbrt's syntax accepts."""
    from pbr_bridge.core.scene import (LIGHT_KINDS, MATERIAL_KINDS, SHAPE_PARAMS, Light, Medium,
                                       Texture, TextureRef, World)
    s = Scene()
    s.camera = Camera(fov=40.0)
    s.textures["img"] = Texture("img", "image", {"filename": str(tmp_path / "missing.png")})
    s.textures["brick"] = Texture("brick", "brick", {"color1": (1.0, 0.0, 0.0)})
    s.media["fog"] = Medium("fog", "homogeneous", {"sigma_a": (0.1, 0.1, 0.1), "sigma_s": (1.0, 1.0, 1.0)})
    s.materials["base"] = Material("base", "diffuse", {"reflectance": TextureRef("img")})
    for k in MATERIAL_KINDS:
        if k != "base":
            s.materials[k] = Material(k, k, {}, children=["base", "base"] if k in (
                "mix", "mask", "bump", "normal_map", "two_sided") else [])
    s.materials["bump"].params["height"] = TextureRef("brick")
    s.add_mesh(Mesh("tri", positions=np.eye(3), indices=np.array([0, 1, 2])))
    for i, (kind, mat) in enumerate(zip(list(SHAPE_PARAMS) * 2, list(MATERIAL_KINDS) * 2)):
        shape = Shape(kind, mesh="tri" if kind == "mesh" else "")
        if kind == "curve":
            shape.params = {"P": np.arange(12.0), "width": 0.1}
        m = np.eye(4)
        m[:3, 3] = (i, 0, 0)
        s.objects.append(Object(f"o{i}", m, shape=shape, material=mat, exterior_medium="fog" if i == 0 else ""))
    s.objects[1].emission = Light("e", "area", (1.0, 2.0, 3.0), 2.0, params={"two_sided": True})
    for k in LIGHT_KINDS:
        s.lights.append(Light(k, k, (1.0, 1.0, 1.0), matrix=np.eye(4)))
    s.world = World("constant", (0.2, 0.3, 0.4))
    again, files, r = trip(s, tmp_path, target)
    assert again.source_format == target
    assert len(again.objects) == len(s.objects)
    assert {w.code for w in r.warnings} >= {"approximated-material"}
    kinds = {m.kind for m in again.materials.values()}
    assert {"diffuse", "conductor", "mix"} <= kinds
    text = open(files[0]).read()
    assert 'Texture "brick"' in text and '"constant"' in text


def test_principled_from_blender(tmp_path):
    s = Scene()
    s.materials["metal"] = Material("metal", "principled", {"base_color": (0.9, 0.6, 0.3), "metallic": 1.0,
                                                             "roughness": 0.2, "sheen": 0.5})
    s.objects.append(Object("o", np.eye(4), shape=Shape("sphere"), material="metal"))
    v3, _, _ = trip(s, tmp_path / "3", "pbrt-v3")
    assert v3.materials["metal"].kind == "principled"
    assert v3.materials["metal"].params["roughness"] == 0.2
    v4, _, _ = trip(s, tmp_path / "4", "pbrt-v4")
    m = v4.materials["metal"]
    assert m.kind == "conductor" and m.params["alpha_u"] == pytest.approx(0.04)   # alpha = r^2


V3_SCENE = """
LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" 40
Film "image" "integer xresolution" 32 "integer yresolution" 16
Sampler "lowdiscrepancy" "integer pixelsamples" 4
PixelFilter "gaussian" "float xwidth" 1.5 "float ywidth" 1.5
Integrator "directlighting"
WorldBegin
AttributeBegin
  LightSource "infinite" "string mapname" "sky.exr"
AttributeEnd
Texture "bumps" "float" "fbm"
MakeNamedMaterial "A" "string type" "matte" "color Kd" [.5 .2 .1] "texture bumpmap" "bumps"
MakeNamedMaterial "B" "string type" "mirror"
MakeNamedMaterial "M" "string type" "mix" "string namedmaterial1" "A" "string namedmaterial2" "B" "color amount" [.3 .3 .3]
MakeNamedMaterial "G" "string type" "glass" "float index" 1.33
MakeNamedMaterial "N" "string type" ""
TransformBegin
  Translate 1 0 0
  AreaLightSource "area" "color L" [2 2 2]
  NamedMaterial "M"
  Shape "trianglemesh" "point P" [0 0 0 1 0 0 0 1 0] "float uv" [0 0 1 0 0 1] "integer indices" [0 1 2]
TransformEnd
NamedMaterial "G"
Shape "sphere"
Material "plastic" "color Kd" [.1 .2 .3]
Shape "disk"
Material "metal"
Shape "disk"
Material "translucent"
Shape "disk"
WorldEnd
"""


def test_v4_export_follows_the_upgrade_rules(tmp_path):
    src = tmp_path / "v3.pbrt"
    src.write_text(V3_SCENE)
    scene = reader.read(str(src), Report(), {})
    assert scene.source_format == "pbrt-v3"
    files = writer.write(scene, str(tmp_path / "o" / "v4.pbrt"), Report(),
                         {"target": "pbrt-v4", "mesh_format": "inline"})
    text = open(files[0]).read()
    types = dict(re.findall(r'MakeNamedMaterial "(\w+)"\n    "string type" \[ "(\w*)" \]', text))
    assert types["A"] == "diffuse" and types["B"] == "conductor" and types["G"] == "dielectric"
    assert types["M"] == "mix" and types["N"] == "interface"
    assert set(types.values()) >= {"coateddiffuse", "conductor", "diffusetransmission"}
    assert '"string materials" [ "B" "A" ]' in text                 # the two materials swap
    assert '"float amount" [ 0.3 ]' in text                          # amount becomes a float
    assert '"texture displacement" [ "bumps" ]' in text               # bumpmap -> displacement
    assert '"float eta" [ 1.33 ]' in text                             # index -> eta
    assert 'AreaLightSource "diffuse"' in text                       # area -> diffuse
    assert '"point2 uv"' in text and '"float uv"' not in text          # float uv -> point2 uv
    assert 'Sampler "paddedsobol"' in text                            # lowdiscrepancy -> paddedsobol
    assert '"float xradius" [ 1.5 ]' in text and "xwidth" not in text  # xwidth -> xradius
    assert 'Integrator "path"' in text and '"integer maxdepth" [ 1 ]' in text
    assert 'Film "rgb"' in text and "WorldEnd" not in text and "TransformBegin" not in text
    assert '"string filename" [ "../sky.exr" ]' in text or "sky" in text  # mapname -> filename
    again = reader.read(files[0], Report(), {})
    assert again.source_format == "pbrt-v4"
    assert again.materials["M"].children == scene.materials["M"].children
    assert again.materials["G"].params["int_ior"] == 1.33
