"""Sky worlds in Blender: Cycles' Preetham sky at the brightness of core.formulas.sky, a sun_sky's
sun as a Sun light that the walker does not export twice, and a LuxCore sky2 scene in Cycles."""
import math
import os
import sys

import numpy as np

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core import scene as cs
from pbr_bridge.core.formulas import sky as skyf
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402


def _pixel_mean(bpy, tmp_path, direction, size=4, spp=4):
    """Mean of a tiny Cycles render through a 0.5-degree camera looking along ``direction``."""
    import mathutils
    sc = bpy.context.scene
    sc.render.engine, sc.cycles.device, sc.cycles.samples = "CYCLES", "CPU", spp
    sc.cycles.use_denoising = False     # OIDN shifts colours by up to 10% here
    sc.render.resolution_x = sc.render.resolution_y = size

    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.filepath = str(tmp_path / "r.exr")
    if sc.camera is None:
        cam = bpy.data.cameras.new("probe")
        cam.angle = math.radians(0.5)
        ob = bpy.data.objects.new("probe", cam)
        sc.collection.objects.link(ob)
        sc.camera = ob
    ob = sc.camera
    ob.rotation_mode = "QUATERNION"
    ob.rotation_quaternion = mathutils.Vector(tuple(-np.asarray(direction))).to_track_quat("Z", "Y")
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(sc.render.filepath)
    px = np.array(img.pixels[:], dtype=np.float64).reshape(-1, 4)[:, :3].mean(axis=0)
    bpy.data.images.remove(img)
    return px


def _sky_scene(kind="sky"):
    s = cs.Scene(source_format="pbrt-v3")
    sun = np.array([0.3, 0.4, 0.6]) / np.linalg.norm([0.3, 0.4, 0.6])
    s.world = cs.World(kind, (1.0, 1.0, 1.0), 2.0, params={"sun_direction": tuple(sun), "turbidity": 3.0})
    return s, sun


def test_cycles_preetham_sky_shows_the_formulas_sky(blender, tmp_path):
    """The measured factor CYCLES_PREETHAM_PER_CD holds (1%) at the zenith, near the horizon and
    away from the sun: the imported sky is the one the pbrt writer writes as an image."""
    s, sun = _sky_scene()
    pipeline.build_scene(s, blender.context, Report())
    for d in ((0, 0, 1), (0.98, 0, 0.2), (-0.69, -0.69, 0.21)):
        d = np.asarray(d, float) / np.linalg.norm(d)
        expected = 2.0 * skyf.preetham_sky_rgb(d[None], sun, 3.0)[0]
        got = _pixel_mean(blender, tmp_path, d)
        assert np.all(np.abs(got / expected - 1) < 0.01), (d, got, expected)


def test_sun_sky_sun_is_a_sun_light_exported_once(blender):
    s, sun = _sky_scene("sun_sky")
    pipeline.build_scene(s, blender.context, Report())
    suns = [o for o in blender.data.objects if o.type == "LIGHT" and o.data.type == "SUN"]
    assert len(suns) == 1
    z = np.array(suns[0].matrix_world)[:3, 2]
    assert np.allclose(z, sun, atol=1e-6)       # shines along its -Z: from the sun
    zen = math.degrees(math.acos(sun[2]))
    assert math.isclose(suns[0].data.energy, 2.0 * max(skyf.luxcore_sun_irradiance(3.0, zen)), rel_tol=1e-5)
    back = pipeline.walk_scene(blender.context, Report())
    assert back.world.kind == "sun_sky" and not back.lights      # the sun is inside the world
    blender.context.scene.world.node_tree.nodes["Background"].inputs["Strength"].default_value *= 2
    edited = pipeline.walk_scene(blender.context, Report())
    assert [l.kind for l in edited.lights] == ["distant"]          # an edited world: the lamp is a light


def test_luxcore_sky2_scene_in_cycles_is_as_bright_as_in_luxcore():
    """luxcore/scenes/sky/sky2.cfg (sky2 + sun): Cycles renders the import within 25% of LuxCore's
    mean (measured 0.85: Cycles' Preetham vs LuxCore's Hosek-Wilkie; before, Blender's default sky)."""
    p = scene_path("luxcore", "scenes", "sky", "sky2.cfg")
    a = render.render_file(p, "luxcore", 48, 36, 32, threads=1)
    c = render.render_file(p, "cycles", 48, 36, 32)
    assert abs(c.mean() / a.mean() - 1) < 0.25


def test_user_sky_textures_export_as_preetham_skies(blender):
    """A Blender-authored Preetham sky keeps direction, turbidity and brightness; a multiple-scattering
    sky keeps its sun direction (sun_rotation from +Y towards +X, measured)."""
    bpy = blender
    w = bpy.data.worlds.new("user")
    bpy.context.scene.world = w
    nt = w.node_tree
    sky = nt.nodes.new("ShaderNodeTexSky")
    nt.links.new(sky.outputs["Color"], nt.nodes["Background"].inputs["Color"])
    nt.nodes["Background"].inputs["Strength"].default_value = 3.0
    sky.sky_type, sky.turbidity, sky.sun_direction = "PREETHAM", 4.0, (0.0, 0.6, 0.8)
    wd = pipeline.walk_scene(bpy.context, Report()).world
    assert wd.kind == "sky" and wd.params["turbidity"] == 4.0
    assert np.allclose(wd.params["sun_direction"], (0.0, 0.6, 0.8), atol=1e-6)
    assert math.isclose(wd.scale, 3.0 * skyf.CYCLES_PREETHAM_PER_CD)
    sky.sky_type, sky.sun_elevation, sky.sun_rotation = "MULTIPLE_SCATTERING", 0.3, 0.5
    wd = pipeline.walk_scene(bpy.context, Report()).world
    assert np.allclose(wd.params["sun_direction"], (math.sin(0.5) * math.cos(0.3), math.cos(0.5) * math.cos(0.3),
                                                    math.sin(0.3)), atol=1e-6)


def test_world_typed_property_edits_are_exported(blender):
    """Editing the world's typed properties (not its nodes) changes the export; untouched values
    keep their exact stored form."""
    s, _ = _sky_scene()
    s.world.params["turbidity"] = 3.000000001
    pipeline.build_scene(s, blender.context, Report())
    p = blender.context.scene.world.pbr_bridge
    assert pipeline.walk_scene(blender.context, Report()).world.params["turbidity"] == 3.000000001
    p.scale = 5.0
    next(it for it in p.params if it.name == "turbidity").float_value = 7.0
    wd = pipeline.walk_scene(blender.context, Report()).world
    assert wd.kind == "sky" and wd.scale == 5.0 and wd.params["turbidity"] == 7.0
    assert wd.params["sun_direction"] == s.world.params["sun_direction"]
    p.kind = "constant"
    assert pipeline.walk_scene(blender.context, Report()).world.kind == "constant"


def test_environment_gamma_is_a_gamma_node_and_comes_back(blender, tmp_path):
    """LuxCore raises an infinite light's image to its gamma (2.2 by default): Cycles gets a Gamma
    node; edited nodes export it again; the pbrt and Mitsuba writers, whose renderers read an
    image linearly, write a linearised copy of a float image (warned)."""
    img = tmp_path / "env.pfm"
    from pbr_bridge.core.formulas import envmap
    envmap.write_pfm(str(img), np.full((4, 8, 3), 0.5, np.float32))
    s = cs.Scene(source_format="luxcore")
    s.world = cs.World("envmap", (1.0, 1.0, 1.0), 1.0, str(img), params={"gamma": 2.2})
    pipeline.build_scene(s, blender.context, Report())
    nt = blender.context.scene.world.node_tree
    g = next(n for n in nt.nodes if n.bl_idname == "ShaderNodeGamma")
    assert math.isclose(g.inputs["Gamma"].default_value, 2.2, rel_tol=1e-6)
    nt.nodes["Background"].inputs["Strength"].default_value = 2.0      # an edit: derived from nodes
    wd = pipeline.walk_scene(blender.context, Report()).world
    assert wd.kind == "envmap" and math.isclose(wd.params["gamma"], 2.2, rel_tol=1e-6) and wd.scale == 2.0
    for target, ext in (("pbrt-v3", "pbrt"), ("pbrt-v4", "pbrt"), ("mitsuba-3", "xml")):
        r = Report()
        files = pipeline.write_scene(s, str(tmp_path / target / f"x.{ext}"), target, r)
        assert any("written linearised" in w.message for w in r.warnings), target
        copies = [f for f in files if f.endswith(".exr")]
        assert copies, target
        from pbr_bridge.importers.pbrt.envimage import read_image
        got = read_image(copies[0])
        assert np.allclose(got, 0.5 ** 2.2, rtol=1e-5), (target, got.mean())


def test_warnings_carry_the_phase_they_were_given_in(blender, tmp_path):
    """The report says which warnings describe Blender's own view (phase "build": e.g. the sky shown
    with Cycles' Preetham model) and which the export (the benchmark reads only the latter for a
    non-Blender target)."""
    r = pipeline.convert(scene_path("luxcore", "scenes", "sky", "sky2.cfg"), str(tmp_path / "x.pbrt"), "pbrt-v3")
    phases = {w.phase for w in r.warnings if ("Preetham sky" in w.message or "Hosek-Wilkie sky" in w.message)
                  and "Cycles" in w.message}
    assert phases == {"build"}
    assert {w.phase for w in r.warnings} >= {"build", "write"}
    assert all("phase" in d for d in r.as_dict()["warnings"])
