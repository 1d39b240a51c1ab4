"""LuxCore's matte kd defaults to 0.75, so a diffuse left at the canonical 0.5 must write kd.

Before: Mitsuba's `diffuse` with reflectance 0.5 (the default, not stored) was written as a
LuxCore matte without kd, i.e. 0.75 (veach-mis walls 1.5x too bright).
"""
import os
import re
import sys

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))

SCENE = """scene.camera.type = "perspective"
scene.camera.lookat.orig = 0 0 2
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 1 0
scene.camera.fieldofview = 5
scene.lights.sky.type = "constantinfinite"
scene.lights.sky.color = 1 1 1
scene.materials.m.type = "{t}"
scene.shapes.q.type = "inlinedmesh"
scene.shapes.q.vertices = -10 -10 0 10 -10 0 10 10 0 -10 10 0
scene.shapes.q.faces = 0 1 2 0 2 3
scene.objects.q.shape = "q"
scene.objects.q.material = "m"
"""


def test_luxcore_matte_without_kd_renders_0_75(tmp_path, ltype="matte"):
    from render import render_file
    (tmp_path / "s.scn").write_text(SCENE.format(t=ltype))
    (tmp_path / "s.cfg").write_text(f'scene.file = "{tmp_path / "s.scn"}"\nfilm.width = 8\nfilm.height = 8\n'
                                    'renderengine.type = "PATHCPU"\npath.pathdepth.total = 2\n')
    v = render_file(str(tmp_path / "s.cfg"), "luxcore", 8, 8, spp=16, threads=1).reshape(-1, 3).mean(0)
    assert np.allclose(v, 0.75, atol=0.02)


def test_default_diffuse_writes_kd_half(tmp_path):
    src = tmp_path / "d.xml"
    src.write_text('<scene version="3.0.0"><bsdf type="diffuse" id="wall"/>'
                   '<shape type="rectangle"><ref id="wall"/></shape></scene>')
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / "d.cfg"), "luxcore",
                                 Report())
    text = "".join(open(f).read() for f in files if f.endswith(".scn"))
    assert re.search(r'scene\.materials\.wall\.kd = 0\.5 0\.5 0\.5\n', text), text


def test_reader_stores_luxcore_matte_default(tmp_path):
    """The reader's side: a LuxCore matte without kd means LuxCore's 0.75, stored explicitly, so
    other targets render it as LuxCore does."""
    (tmp_path / "m.scn").write_text(SCENE.format(t="matte") + "\n")
    (tmp_path / "m.cfg").write_text("scene.file = m.scn\n")
    s = pipeline.read_file(str(tmp_path / "m.cfg"), Report())
    assert s.materials["m"].params["reflectance"] == (0.75, 0.75, 0.75)


def test_luxcore_roughmatte_without_kd_renders_as_kd_0_75(tmp_path):
    """roughmatte's kd default is LuxCore's 0.75 as well (measured: without kd 0.5154, kd 0.75
    0.5145, kd 0.5 0.3434: Oren-Nayar darkens at normal view, so compare with kd 0.75 written)."""
    from render import render_file
    out = []
    for extra in ("", "scene.materials.m.kd = 0.75 0.75 0.75\n", "scene.materials.m.kd = 0.5 0.5 0.5\n"):
        (tmp_path / "s.scn").write_text(SCENE.format(t="roughmatte") + extra)
        (tmp_path / "s.cfg").write_text(f'scene.file = "{tmp_path / "s.scn"}"\nfilm.width = 8\nfilm.height = 8\n'
                                        'renderengine.type = "PATHCPU"\npath.pathdepth.total = 2\n')
        out.append(render_file(str(tmp_path / "s.cfg"), "luxcore", 8, 8, spp=16, threads=1).mean())
    assert abs(out[0] - out[1]) < 0.01 and abs(out[0] - out[2]) > 0.1, out


def test_reader_stores_luxcore_roughmatte_default(tmp_path):
    (tmp_path / "m.scn").write_text(SCENE.format(t="roughmatte") + "\n")
    (tmp_path / "m.cfg").write_text("scene.file = m.scn\n")
    s = pipeline.read_file(str(tmp_path / "m.cfg"), Report())
    assert s.materials["m"].params["reflectance"] == (0.75, 0.75, 0.75)
