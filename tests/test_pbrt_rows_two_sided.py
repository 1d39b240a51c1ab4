"""pbrt-rows helper (session 4): a two-sided material with another back is written for pbrt as
two shells of the mesh, each side's material on its own side (bench row luxcore twosided, whose
camera sees the panel's matte back: the writer had put the glossy front on both sides)."""
import os
import re
import sys

import numpy as np

from conftest import ROOT
from pbr_bridge.core import scene as cs
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.pbrt import writer

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402


def _scene(cam_z):
    s = cs.Scene(source_format="luxcore")
    s.render = cs.RenderSettings(width=8, height=8)
    rot = np.eye(4) if cam_z > 0 else np.diag([1.0, -1.0, -1.0, 1.0])    # look at the origin
    cam = rot.copy()
    cam[2, 3] = cam_z
    s.camera = cs.Camera(matrix=cam, fov=20.0)
    s.world = cs.World(kind="constant", color=(1.0, 1.0, 1.0))
    # a quad in the xy plane, counter-clockwise seen from +z: its front faces +z
    s.meshes["q"] = cs.Mesh(name="q", positions=np.array([[-2, -2, 0], [2, -2, 0], [2, 2, 0], [-2, 2, 0]], float),
                            indices=np.array([0, 1, 2, 0, 2, 3]))
    s.materials["red"] = cs.Material("red", "diffuse", {"reflectance": (0.8, 0.0, 0.0)})
    s.materials["green"] = cs.Material("green", "diffuse", {"reflectance": (0.0, 0.8, 0.0)})
    s.materials["ts"] = cs.Material("ts", "two_sided", {}, ["red", "green"])
    s.objects.append(cs.Object("o", np.eye(4), cs.Shape("mesh", mesh="q"), material="ts"))
    return s


def test_two_shells_with_their_materials(tmp_path):
    r = Report()
    files = writer.write(_scene(5.0), str(tmp_path / "s.pbrt"), r, {"target": "pbrt-v3"})
    text = open(files[0]).read()
    shells = re.findall(r'NamedMaterial "(\w+)"\s+Shape "plymesh"\s+"string filename" \[ "([^"]+)" \]', text)
    assert shells == [("ts", "meshes/q__front.ply"), ("green", "meshes/q__back.ply")]
    from pbr_bridge.core.ply import read_ply
    zf = read_ply(str(tmp_path / "meshes/q__front.ply")).positions[:, 2]
    zb = read_ply(str(tmp_path / "meshes/q__back.ply")).positions[:, 2]
    # mesh-local positions: the front shell moved along the winding normal (+z), the back against it
    diag = np.sqrt(32.0)
    assert np.allclose(zf, 0.5e-4 * diag) and np.allclose(zb, -0.5e-4 * diag)
    assert any("two shells" in w.message for w in r.warnings)


def test_each_side_renders_its_material(tmp_path):
    for z, want in ((5.0, 0), (-5.0, 1)):          # front: red; back: green
        d = tmp_path / f"z{z:g}"
        files = writer.write(_scene(z), str(d / "s.pbrt"), Report(), {"target": "pbrt-v3"})
        img = render.render_file(files[0], "rs_pbrt", 8, 8, 16)
        c = img[2:6, 2:6].reshape(-1, 3).mean(axis=0)
        assert c[want] > 0.5 and c[1 - want] < 0.05, (z, c)
