"""PLY vertex colours in LuxCore 2.11 (measured with a matte whose kd is a hitpointcolor texture,
under a constantinfinite of 1, so the pixel is the colour): only ``red``/``green``/``blue``
properties are read (``r``/``g``/``b`` are ignored: white); uchar is divided by 255 and used
raw (128 -> 0.502, not sRGB-decoded 0.216); float is used raw.  The LuxCore reader keeps uchar
colours linear-raw, the canonical ``vertex_color`` texture is LuxCore's ``hitpointcolor``, and
the writers write float red/green/blue.
"""
import os
import sys

import numpy as np

from pbr_bridge.core import pipeline, ply
from pbr_bridge.core.report import Report

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))

SCN = """scene.camera.lookat.orig = 0 0 2
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 1 0
scene.camera.fieldofview = 5
scene.lights.sky.type = "constantinfinite"
scene.lights.sky.color = 1 1 1
scene.textures.vc.type = "hitpointcolor"
scene.materials.m.type = "matte"
scene.materials.m.kd = "vc"
scene.shapes.q.type = "mesh"
scene.shapes.q.ply = "q.ply"
scene.objects.q.shape = "q"
scene.objects.q.material = "m"
"""


def _quad(path, names, typ, val):
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")] + [(n, typ) for n in names]
    v = np.zeros(4, dtype=fields)
    v["x"], v["y"] = [-10, 10, 10, -10], [-10, -10, 10, 10]
    for n, c in zip(names, val):
        v[n] = c
    f = np.empty(2, dtype=[("n", "u1"), ("i", "<i4", (3,))])
    f["n"], f["i"] = 3, [[0, 1, 2], [0, 2, 3]]
    t = {"<f4": "float", "u1": "uchar"}[typ]
    hdr = ("ply\nformat binary_little_endian 1.0\nelement vertex 4\n" + "".join(f"property float {n}\n" for n in "xyz")
           + "".join(f"property {t} {n}\n" for n in names)
           + "element face 2\nproperty list uchar int vertex_indices\nend_header\n")
    path.write_bytes(hdr.encode() + v.tobytes() + f.tobytes())


def _scene(d, names, typ, val):
    d.mkdir()
    _quad(d / "q.ply", names, typ, val)
    (d / "s.scn").write_text(SCN)
    (d / "s.cfg").write_text(f'scene.file = "{d / "s.scn"}"\nfilm.width = 8\nfilm.height = 8\n'
                             'renderengine.type = "PATHCPU"\npath.pathdepth.total = 2\n')
    return str(d / "s.cfg")


def _pixel(cfg):
    from render import render_file
    return render_file(cfg, "luxcore", 8, 8, spp=16, threads=1).reshape(-1, 3).mean(0)


def test_luxcore_reads_uchar_raw_and_ignores_r_g_b(tmp_path):
    u = _pixel(_scene(tmp_path / "u", ["red", "green", "blue"], "u1", (128, 64, 255)))
    assert np.allclose(u, (128 / 255, 64 / 255, 1.0), atol=0.01), u
    r = _pixel(_scene(tmp_path / "r", ["r", "g", "b"], "<f4", (0.5, 0.25, 1.0)))
    assert np.allclose(r, 1.0, atol=0.01), r           # ignored: hitpointcolor's default white


def test_uchar_colours_convert_and_render_as_in_the_source(tmp_path):
    cfg = _scene(tmp_path / "src", ["red", "green", "blue"], "u1", (128, 64, 255))
    s = pipeline.read_file(cfg, Report())
    assert s.textures["vc"].kind == "vertex_color"
    mesh = next(iter(s.meshes.values()))
    assert np.allclose(mesh.colors, (128 / 255, 64 / 255, 1.0))
    out = tmp_path / "out" / "c.cfg"
    files = pipeline.write_scene(s, str(out), "luxcore", Report())
    assert "hitpointcolor" in (tmp_path / "out" / "c.scn").read_text()
    written = ply.read_ply([f for f in files if f.endswith(".ply")][0], int_srgb=False)
    assert np.allclose(written.colors, mesh.colors)          # the source file itself, unchanged
    assert np.allclose(_pixel(str(out)), _pixel(cfg), atol=0.01)
    back = pipeline.read_file(str(out), Report())
    assert np.allclose(next(iter(back.meshes.values())).colors, mesh.colors)
    assert back.textures["vc"].kind == "vertex_color"


def test_changed_colours_are_written_as_float_red_green_blue(tmp_path):
    cfg = _scene(tmp_path / "src", ["red", "green", "blue"], "u1", (128, 64, 255))
    s = pipeline.read_file(cfg, Report())
    mesh = next(iter(s.meshes.values()))
    mesh.colors = np.tile([0.1, 0.7, 0.3], (4, 1))
    out = tmp_path / "out" / "c.cfg"
    files = pipeline.write_scene(s, str(out), "luxcore", Report())
    head = open([f for f in files if f.endswith(".ply")][0], "rb").read(400).decode("latin-1")
    assert "property float red" in head and "property float r\n" not in head
    assert np.allclose(_pixel(str(out)), (0.1, 0.7, 0.3), atol=0.01)


LXS = """LookAt 0 0 2  0 0 0  0 1 0
Camera "perspective" "float fov" [5]
Film "fleximage" "integer xresolution" [8] "integer yresolution" [8]
WorldBegin
LightSource "infinite" "color L" [1 1 1]
Texture "vc" "color" "hitpointcolor"
MakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["vc"]
NamedMaterial "m"
Shape "plymesh" "string filename" ["q.ply"]
WorldEnd
"""


def test_luxrender_hitpointcolor(tmp_path):
    """LuxRender's hitpointcolor: ParseLXS renders uchar 128 as 0.50 as LuxCore does; read as
    vertex_color with raw colours, written back as hitpointcolor, rendering the same."""
    from render import render_file
    d = tmp_path / "src"
    d.mkdir()
    _quad(d / "q.ply", ["red", "green", "blue"], "u1", (128, 64, 255))
    (d / "s.lxs").write_text(LXS)
    src = render_file(str(d / "s.lxs"), "lxs", 8, 8, spp=16, threads=1).reshape(-1, 3).mean(0)
    assert np.allclose(src, (128 / 255, 64 / 255, 1.0), atol=0.02), src
    s = pipeline.read_file(str(d / "s.lxs"), Report())
    assert s.textures["vc"].kind == "vertex_color"
    assert np.allclose(next(iter(s.meshes.values())).colors, (128 / 255, 64 / 255, 1.0))
    files = pipeline.write_scene(s, str(tmp_path / "out" / "o.lxs"), "luxrender", Report())
    assert '"hitpointcolor"' in "".join(open(f).read() for f in files if f.endswith(".lxs"))
    got = render_file(str(tmp_path / "out" / "o.lxs"), "lxs", 8, 8, spp=16, threads=1).reshape(-1, 3).mean(0)
    assert np.allclose(got, src, atol=0.02)
