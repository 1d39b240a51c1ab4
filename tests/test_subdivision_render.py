"""Loop subdivision against the renderers: a small pbrt loopsubdiv scene rendered by rs_pbrt
natively and pre-subdivided by formulas.subdivision, and the Mitsuba export against rs_pbrt.

Measured (48x48, 16 spp, directlighting, same sampler so differences are geometry only):
pre-subdivided without normals is bit-identical to rs_pbrt's own loopsubdiv (rs_pbrt 0.9.12
pushes to the limit like pbrt-v3 but gives the triangles no shading normals); with pbrt's
limit normals 45.4 dB (the shading normals pbrt-v3/v4 use); the control mesh 16.7 dB.
LuxCore's own subdiv (closed octahedron: valence-4 vertices, and an open sheet) against our
"luxcore" scheme 58.97 dB (same seed, threads=1; seed floor 46.9), against pbrt's scheme 41.2,
the control mesh 30.3: LuxCore's subdiv is not pbrt's loopsubdiv, and the variant reproduces it."""
import os
import re
import sys

import numpy as np

from conftest import ROOT
from pbr_bridge.core import pipeline, shape_modifiers
from pbr_bridge.core.report import Report
from test_subdivision_targets import PBRT

sys.path.insert(0, os.path.join(ROOT, "bench"))
from metrics import psnr_8bit  # noqa: E402
from render import render_file  # noqa: E402


def _variants(tmp_path):
    src = tmp_path / "octa.pbrt"
    src.write_text(PBRT)
    scene = pipeline.read_file(str(src), Report())
    pre = shape_modifiers.for_target(scene, "mitsuba-3", Report())     # the refined scene
    pipeline.write_scene(pre, str(tmp_path / "pre" / "s.pbrt"), "pbrt-v3", Report(), {"mesh_format": "inline"})
    text = (tmp_path / "pre" / "s.pbrt").read_text()
    no_n = re.sub(r'"normal N" \[[^\]]*\]', "", text)
    assert no_n != text
    (tmp_path / "pre" / "flat.pbrt").write_text(no_n)
    text_control = PBRT.replace('Shape "loopsubdiv" "integer nlevels" [2]', 'Shape "trianglemesh"')
    (tmp_path / "ctl.pbrt").write_text(text_control)
    return str(src), str(tmp_path / "pre" / "s.pbrt"), str(tmp_path / "pre" / "flat.pbrt"), str(tmp_path / "ctl.pbrt")


def test_rs_pbrt_native_vs_pre_subdivided(tmp_path):
    src, pre, flat, ctl = _variants(tmp_path)
    native = render_file(src, "rs_pbrt", 48, 48, 16)
    assert np.abs(render_file(flat, "rs_pbrt", 48, 48, 16) - native).max() < 1e-6   # same points
    smooth = psnr_8bit(render_file(pre, "rs_pbrt", 48, 48, 16), native)
    coarse = psnr_8bit(render_file(ctl, "rs_pbrt", 48, 48, 16), native)
    assert smooth > 40 and coarse < 25, (smooth, coarse)


def test_mitsuba_export_agrees_with_rs_pbrt_better_than_the_control_mesh(tmp_path):
    src, _, _, ctl = _variants(tmp_path)
    ref = render_file(src, "rs_pbrt", 48, 48, 64)
    pipeline.write_scene(pipeline.read_file(src, Report()), str(tmp_path / "m" / "s.xml"), "mitsuba-3", Report())
    pipeline.write_scene(pipeline.read_file(ctl, Report()), str(tmp_path / "mc" / "s.xml"), "mitsuba-3", Report())
    sub = psnr_8bit(render_file(str(tmp_path / "m" / "s.xml"), "mitsuba", 48, 48, 64), ref)
    coarse = psnr_8bit(render_file(str(tmp_path / "mc" / "s.xml"), "mitsuba", 48, 48, 64), ref)
    assert sub > coarse + 8, (sub, coarse)


LUXCORE_SCN = """scene.camera.lookat.orig = 0 -4 1.5
scene.camera.lookat.target = 0 0 0
scene.camera.fieldofview = 35
scene.lights.l1.type = "point"
scene.lights.l1.position = 2 -3 3
scene.lights.l1.gain = 12 12 12
scene.lights.sky.type = "constantinfinite"
scene.lights.sky.gain = 0.2 0.2 0.2
scene.materials.m.type = "matte"
scene.materials.m.kd = 0.6 0.6 0.6
scene.shapes.base.type = "inlinedmesh"
scene.shapes.base.vertices = 1.2 0 0 -1 0 0 0 1 0 0 -1 0 0 0 1.3 0 0 -1
scene.shapes.base.faces = 0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5
scene.shapes.sub.type = "subdiv"
scene.shapes.sub.source = "base"
scene.shapes.sub.maxlevel = 2
scene.objects.o1.shape = "sub"
scene.objects.o1.material = "m"
scene.shapes.open.type = "inlinedmesh"
scene.shapes.open.vertices = -3 -1 -1 -1 -1 -1 1 -1 -1 3 -1 -1 -3 1 -0.5 -1 1 -0.2 1 1 -0.4 3 1 -0.6 -3 3 -1 -1 3 0 1 3 -0.3 3 3 -1
scene.shapes.open.faces = 0 1 5 0 5 4 1 2 6 1 6 5 2 3 7 2 7 6 4 5 9 4 9 8 5 6 10 5 10 9 6 7 11 6 11 10
scene.shapes.osub.type = "subdiv"
scene.shapes.osub.source = "open"
scene.shapes.osub.maxlevel = 2
scene.objects.o2.shape = "osub"
scene.objects.o2.material = "m"
"""


def test_luxcore_scheme_reproduces_luxcore_subdiv(tmp_path):
    import copy
    from pbr_bridge.core.formulas.subdivision import subdivide_mesh
    (tmp_path / "m.scn").write_text(LUXCORE_SCN)
    (tmp_path / "m.cfg").write_text('scene.file = "m.scn"\nfilm.width = 48\nfilm.height = 48\n')
    scene = pipeline.read_file(str(tmp_path / "m.cfg"), Report())
    ours = shape_modifiers.for_target(scene, "pbrt-v3", Report())          # LuxCore's rules applied
    pipeline.write_scene(ours, str(tmp_path / "o" / "m.cfg"), "luxcore", Report())
    pbrt_rules = copy.copy(ours)
    pbrt_rules.meshes = {k: (subdivide_mesh(scene.meshes[k.split(".loop")[0]], 2, "pbrt", k) if ".loop" in k else m)
                         for k, m in ours.meshes.items()}
    pipeline.write_scene(pbrt_rules, str(tmp_path / "p" / "m.cfg"), "luxcore", Report())
    native = render_file(str(tmp_path / "m.cfg"), "luxcore", 48, 48, 64, threads=1)
    same = psnr_8bit(render_file(str(tmp_path / "o" / "m.cfg"), "luxcore", 48, 48, 64, threads=1), native)
    other = psnr_8bit(render_file(str(tmp_path / "p" / "m.cfg"), "luxcore", 48, 48, 64, threads=1), native)
    assert same > 52 and other < 45, (same, other)
