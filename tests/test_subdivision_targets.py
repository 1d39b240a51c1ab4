"""Subdivision surfaces per target (core.shape_modifiers): pbrt/LuxRender loopsubdiv written
natively where the target has pbrt's Loop rules, pre-subdivided with a named warning elsewhere;
LuxCore subdiv applied with LuxCore's rules for other targets; Blender shows the refined mesh
and exports the control mesh + levels."""
import os
import re

import numpy as np

from conftest import scene_path
from pbr_bridge.core import pipeline, shape_modifiers
from pbr_bridge.core.ply import read_ply
from pbr_bridge.core.report import Report

PBRT = """LookAt 0 -4 1.5  0 0 0  0 0 1
Camera "perspective" "float fov" [35]
Sampler "halton" "integer pixelsamples" [16]
Integrator "directlighting"
Film "image" "integer xresolution" [48] "integer yresolution" [48] "string filename" "o.png"
WorldBegin
LightSource "point" "point from" [2 -3 3] "rgb I" [12 12 12]
LightSource "distant" "point from" [-1 -1 0.5] "point to" [0 0 0] "rgb L" [0.4 0.4 0.4]
Material "matte" "rgb Kd" [0.6 0.6 0.6]
AttributeBegin
Rotate 20 0 0 1
Shape "loopsubdiv" "integer nlevels" [2] "integer indices" [0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5 ]
  "point P" [1.2 0 0 -1 0 0 0 1 0 0 -1 0 0 0 1.3 0 0 -1]
AttributeEnd
AttributeBegin
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point P" [-3 -3 -1 3 -3 -1 3 3 -1 -3 3 -1]
AttributeEnd
WorldEnd
"""


def _src(tmp_path):
    p = tmp_path / "octa.pbrt"
    p.write_text(PBRT)
    return str(p)


def _warned(rep, code="subdivided-mesh"):
    return [w.message for w in rep.warnings if w.code == code]


def test_mitsuba_and_luxcore_get_the_refined_mesh_with_a_named_warning(tmp_path):
    scene = pipeline.read_file(_src(tmp_path), Report())
    for target, out in (("mitsuba-3", "m/s.xml"), ("mitsuba-0.6", "m6/s.xml"), ("luxcore", "l/s.cfg")):
        rep = Report()
        files = pipeline.write_scene(scene, str(tmp_path / out), target, rep)
        msg = _warned(rep)
        assert len(msg) == 1 and "2 level(s), 8 -> 128 faces" in msg[0] and target in msg[0]
        plys = [read_ply(f) for f in files if f.endswith(".ply")]
        assert sorted(m.face_count for m in plys) == [2, 128]
        refined = [m for m in plys if m.face_count == 128][0]
        assert refined.normals is not None
    # the scene given is not changed
    assert [m.face_count for m in scene.meshes.values()] == [8, 2]


def test_pbrt_and_luxrender_write_loopsubdiv_natively(tmp_path):
    scene = pipeline.read_file(_src(tmp_path), Report())
    rep = Report()
    pipeline.write_scene(scene, str(tmp_path / "p" / "s.pbrt"), "pbrt-v4", rep)
    assert '"loopsubdiv"' in (tmp_path / "p" / "s.pbrt").read_text() and not _warned(rep)
    rep = Report()
    pipeline.write_scene(scene, str(tmp_path / "x" / "s.lxs"), "luxrender", rep)
    text = (tmp_path / "x" / "s.lxs").read_text()
    assert re.search(r'Shape "loopsubdiv" .*"integer nlevels" \[ ?2 ?\]', text) and not _warned(rep)
    back = pipeline.read_file(str(tmp_path / "x" / "s.lxs"), Report())
    sub = [o for o in back.objects if o.shape.params.get("subdivision") == "loop"]
    assert len(sub) == 1 and sub[0].shape.params["levels"] == 2
    # and LuxRender -> Mitsuba now subdivides (was: the control mesh, warned)
    rep = Report()
    pipeline.write_scene(back, str(tmp_path / "xm" / "s.xml"), "mitsuba-3", rep)
    assert "8 -> 128 faces" in _warned(rep)[0]


def test_luxrender_loopsubdiv_read_by_parselxs(tmp_path):
    """pyluxcore's ParseLXS (through the bench harness's fix-ups) reads the native loopsubdiv and
    refines it: the limit surface lies inside the control octahedron, so it covers less."""
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
    from render import render_file
    scene = pipeline.read_file(_src(tmp_path), Report())
    pipeline.write_scene(scene, str(tmp_path / "x" / "s.lxs"), "luxrender", Report())
    text = (tmp_path / "x" / "s.lxs").read_text()
    (tmp_path / "x" / "c.lxs").write_text(text.replace('Shape "loopsubdiv"', 'Shape "trianglemesh"'))
    sub = render_file(str(tmp_path / "x" / "s.lxs"), "lxs", 32, 32, 16, threads=1)
    ctl = render_file(str(tmp_path / "x" / "c.lxs"), "lxs", 32, 32, 16, threads=1)
    assert 0 < sub.mean() < 0.8 * ctl.mean()


LUXCORE_SCN = """scene.camera.lookat.orig = 0 -5 2
scene.camera.lookat.target = 0 0 0
scene.lights.sky.type = "sky2"
scene.materials.m.type = "matte"
scene.shapes.base.type = "inlinedmesh"
scene.shapes.base.vertices = -1 -1 0 1 -1 0 1 1 0 -1 1 0
scene.shapes.base.faces = 0 1 2 0 2 3
scene.shapes.sub.type = "subdiv"
scene.shapes.sub.source = "base"
scene.shapes.sub.maxlevel = 3
scene.objects.o1.shape = "sub"
scene.objects.o1.material = "m"
"""


def test_luxcore_subdiv_applied_for_pbrt_and_mitsuba(tmp_path):
    (tmp_path / "m.scn").write_text(LUXCORE_SCN)
    (tmp_path / "m.cfg").write_text('scene.file = "m.scn"\nfilm.width = 32\nfilm.height = 24\n')
    scene = pipeline.read_file(str(tmp_path / "m.cfg"), Report())
    rep = Report()
    files = pipeline.write_scene(scene, str(tmp_path / "p" / "s.pbrt"), "pbrt-v3", rep)
    assert "LuxCore subdiv" in _warned(rep)[0] and "2 -> 128 faces" in _warned(rep)[0]
    (m,) = [read_ply(f) for f in files if f.endswith(".ply")]
    # LuxCore holds every control boundary vertex: the square's corners stay put, the plane flat
    assert m.face_count == 128 and np.abs(m.positions[:, 2]).max() == 0
    for c in ([-1, -1], [1, -1], [1, 1], [-1, 1]):
        assert np.any(np.all(m.positions[:, :2] == c, axis=1))
    # the same scene back to LuxCore keeps the modifier (no pre-subdivision)
    rep = Report()
    pipeline.write_scene(scene, str(tmp_path / "l" / "s.cfg"), "luxcore", rep)
    assert not _warned(rep) and 'scene.shapes.sub.type = "subdiv"' in (tmp_path / "l" / "s.scn").read_text()


def test_plan_per_target():
    from pbr_bridge.core.scene import Shape
    s = Shape("mesh", {"subdivision": "loop", "levels": 2.0}, "m")
    assert shape_modifiers.plan(s, "pbrt-v3") is None and shape_modifiers.plan(s, "luxrender") is None
    assert shape_modifiers.plan(s, "mitsuba-3") == (2, "pbrt", [])
    assert shape_modifiers.plan(s, "luxcore") == (2, "pbrt", [])
    assert shape_modifiers.plan(Shape("mesh", {}, "m"), "mitsuba-3") is None


def test_blender_shows_the_refined_mesh_and_exports_the_control_mesh(tmp_path, blender):
    src = _src(tmp_path)
    rep = pipeline.import_file(src, blender.context)
    shown = [ob for ob in blender.data.objects if ob.type == "MESH" and len(ob.data.polygons) == 128]
    assert len(shown) == 1 and any(w.phase == "build" for w in rep.warnings if w.code == "subdivided-mesh")
    out = tmp_path / "b" / "s.pbrt"
    pipeline.export_file(str(out), "pbrt-v3", blender.context)
    text = out.read_text()
    assert '"loopsubdiv"' in text and re.search(r'"integer nlevels" \[ ?2 ?\]', text)
    again = pipeline.read_file(str(out), Report())
    first = pipeline.read_file(src, Report())
    ctl = [m for m in again.meshes.values() if m.face_count == 8]
    assert len(ctl) == 1
    np.testing.assert_array_equal(ctl[0].positions, [m for m in first.meshes.values() if m.face_count == 8][0].positions)


def test_blender_authored_subdivision_modifier_exports_the_evaluated_mesh(tmp_path, blender):
    bpy = blender
    bpy.ops.mesh.primitive_cube_add()
    ob = bpy.context.active_object
    md = ob.modifiers.new("Subdivision", "SUBSURF")
    md.levels = md.render_levels = 2
    out = tmp_path / "c" / "s.xml"
    pipeline.export_file(str(out), "mitsuba-3", bpy.context)
    plys = [read_ply(str(tmp_path / "c" / d / f)) for d in os.listdir(tmp_path / "c")
            if os.path.isdir(tmp_path / "c" / d) for f in os.listdir(tmp_path / "c" / d) if f.endswith(".ply")]
    assert [m.triangle_count() for m in plys] == [6 * 16 * 2]     # 96 quads, triangulated


def test_killeroo_simple_through_blender_keeps_loopsubdiv(tmp_path):
    src = scene_path("killeroo-simple", "pbrt-v3", "killeroo-simple.pbrt")
    out = tmp_path / "k" / "k.pbrt"
    pipeline.convert(src, str(out), "pbrt-v3")
    text = out.read_text()
    assert text.count('Shape "loopsubdiv"') == 2 and len(re.findall(r'"integer nlevels" \[ ?1 ?\]', text)) == 2


def test_luxcore_subdiv_shown_refined_in_blender_and_kept_for_luxcore(tmp_path, blender):
    (tmp_path / "m.scn").write_text(LUXCORE_SCN)
    (tmp_path / "m.cfg").write_text('scene.file = "m.scn"\nfilm.width = 32\nfilm.height = 24\n')
    pipeline.import_file(str(tmp_path / "m.cfg"), blender.context)
    assert [len(ob.data.polygons) for ob in blender.data.objects if ob.type == "MESH"] == [128]
    out = tmp_path / "b" / "o.cfg"
    pipeline.export_file(str(out), "luxcore", blender.context)
    text = (tmp_path / "b" / "o.scn").read_text()
    assert 'scene.shapes.sub.type = "subdiv"' in text and "scene.shapes.sub.maxlevel = 3" in text
