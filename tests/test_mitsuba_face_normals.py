"""A mesh without normals is shaded with its face normals (the canonical rule: pbrt, LuxCore,
Blender flat). Mitsuba computes smooth vertex normals for such a mesh unless ``face_normals`` is
set, so the writer sets it (the sample's gold box rendered rounded in Mitsuba: cornell-sample
-> Mitsuba 3 28.33 -> 30.39 dB, floor 32.01); a Mitsuba source mesh read without normals keeps
Mitsuba's own smooth shading (no face_normals written)."""
import os
import sys

import numpy as np
import pytest

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402

CUBE_SHARED = ('"integer indices" [ 0 2 1 0 3 2 4 5 6 4 6 7 0 1 5 0 5 4 3 7 6 3 6 2 1 2 6 1 6 5 0 4 7 0 7 3 ] '
               '"point P" [ -1 -1 -1 1 -1 -1 1 1 -1 -1 1 -1 -1 -1 1 1 -1 1 1 1 1 -1 1 1 ]')


def _unshared():
    p = np.array([-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1.0]).reshape(8, 3)
    idx = np.array([0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 3, 7, 6, 3, 6, 2, 1, 2, 6, 1, 6, 5,
                    0, 4, 7, 0, 7, 3])
    pts = " ".join(f"{x:g}" for x in p[idx].ravel())
    return f'"integer indices" [ {" ".join(map(str, range(36)))} ] "point P" [ {pts} ]'


def _scene(tmp_path, name, mesh):
    text = ('LookAt 3 2.5 4  0 0 0  0 1 0\nCamera "perspective" "float fov" [ 40 ]\n'
            'Film "image" "integer xresolution" [ 24 ] "integer yresolution" [ 24 ]\n'
            'Integrator "path" "integer maxdepth" [ 2 ]\nWorldBegin\n'
            'LightSource "distant" "point from" [ 1 3 2 ] "point to" [ 0 0 0 ] "rgb L" [ 3 3 3 ]\n'
            'Material "matte" "rgb Kd" [ 0.7 0.7 0.7 ]\n'
            f'Shape "trianglemesh" {mesh}\nWorldEnd\n')
    src = tmp_path / f"{name}.pbrt"
    src.write_text(text)
    out = tmp_path / name / "s.xml"
    files = pipeline.write_scene(pipeline.read_file(str(src), Report()), str(out), "mitsuba-3", Report())
    return files[0]


def test_shared_vertex_cube_renders_flat_in_mitsuba(tmp_path):
    shared = _scene(tmp_path, "shared", CUBE_SHARED)
    assert 'name="face_normals" value="true"' in open(shared).read()
    a = render.render_file(shared, "mitsuba", 24, 24, 4)
    b = render.render_file(_scene(tmp_path, "flat", _unshared()), "mitsuba", 24, 24, 4)
    assert a.mean() > 0.05 and np.abs(a - b).max() < 0.02


def test_mitsuba_source_mesh_keeps_its_smooth_shading(tmp_path):
    src = scene_path("cornell-box", "mitsuba3", "scene_v3.xml")
    files = pipeline.write_scene(pipeline.read_file(src, Report()), str(tmp_path / "s.xml"), "mitsuba-3", Report())
    assert "face_normals" not in open(files[0]).read()
