"""Y-up LuxRender/LuxCore scenes stand upright in Blender (core/up_axis.py).

LuxRender's small_test/26path.lxs is Y-up (LookAt up +Y, floor at y = -10, light at y = 9.9
facing -y): read with the Lux family's identity basis it lay on its side.  The reader detects
it from the camera, turns the whole scene once, records ``render.up_axis = "y"``, and the Lux
writers write the source numbers back.
"""
import glob
import os
import re
import sys

import numpy as np
import pytest

from pbr_bridge.core import pipeline, up_axis
from pbr_bridge.core.report import Report

from conftest import SCENES, scene_path

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))

P26 = ("lux1-small_test", "luxrender-1.x", "26path.lxs")


def _cam(eye, target, up):
    from pbr_bridge.core.formulas import frames
    m, _ = frames.look_at(eye, target, up)
    return frames.camera_to_blender(m, "luxrender")


@pytest.mark.parametrize("eye,target,up,expected", [
    ((0, 0, -35), (0, 0, 0), (0, 1, 0), "y"),          # 26path: a yz-plane view, up +Y
    ((5, 1, 5), (0, 0, 0), (0, 1, 0), "y"),             # a Y-up camera from the side
    ((0, 0, 29), (0, 0, 28), (0, 1, 0), ""),            # allmaterials: top view of a Z-up scene
    ((1.0, -2.73, 4.39), (0.82, -2.2, 3.56), (-0.27, 0.78, 0.56), ""),   # steep Z-up camera
    ((10, -20, 8), (0, 0, 1), (0, 0, 1), ""),           # LuxCore simple
])
def test_detection(eye, target, up, expected):
    assert up_axis.detect_up_axis(_cam(eye, target, up)) == expected


def test_only_the_y_up_scenes_of_the_snapshot_are_detected():
    scene_path("luxcore")
    files = sorted(glob.glob(os.path.join(SCENES, "**", "*.lxs"), recursive=True)) + \
        sorted(glob.glob(os.path.join(SCENES, "luxcore", "**", "*.scn"), recursive=True))
    detected, read = [], 0
    for f in files:
        try:
            s = pipeline.read_file(f, Report())
        except Exception:       # the two .lxs whose includes are missing from the snapshot
            continue
        read += 1
        if s.render.up_axis:
            detected.append(os.path.basename(f))
    assert read > 50
    assert sorted(detected) == ["26particlen.lxs", "26path.lxs"]


def test_26path_stands_upright():
    s = pipeline.read_file(scene_path(*P26), Report())
    assert s.render.up_axis == "y"
    light = next(o for o in s.objects if o.emission is not None)
    m = np.asarray(light.matrix)
    assert np.allclose(m[:3, 3], (0, 0, 9.9))                       # the light at the top
    assert np.allclose(m[:3, :3] @ (0, 0, 1), (0, 0, -1))           # facing down
    cam = s.camera.matrix
    assert np.allclose(cam[:3, 1], (0, 0, 1))                       # image up is Blender's up


@pytest.mark.parametrize("target,ext", [("luxrender", ".lxs"), ("luxcore", ".cfg")])
def test_written_back_in_the_source_frame(tmp_path, target, ext):
    s = pipeline.read_file(scene_path(*P26), Report())
    files = pipeline.write_scene(s, str(tmp_path / ("out" + ext)), target, Report())
    text = "".join(open(f).read() for f in files if f.endswith((".lxs", ".scn")))
    if target == "luxrender":
        nums = [float(x) for x in re.search(r"LookAt ([^\n]*)", text).group(1).split()]
        eye, d, up = np.array(nums[0:3]), np.array(nums[3:6]) - nums[0:3], nums[6:9]
        assert np.allclose(eye, (0, 0, -35)) and np.allclose(d / np.linalg.norm(d), (0, 0, 1)), nums
        assert np.allclose(up, (0, 1, 0)), nums
        assert re.search(r"Transform \[[^\]]* 0 9\.9 0 1\]", text), text[:3000]
    else:
        assert re.search(r"scene\.camera\.up = 0 1 0\n", text), text[:600]
        assert re.search(r"scene\.camera\.lookat\.orig = 0 0 -35\n", text), text[:600]
    back = pipeline.read_file(files[0] if target == "luxcore" else str(tmp_path / "out.lxs"), Report())
    assert back.render.up_axis == "y"


def test_render_unchanged_by_the_frame(tmp_path):
    """The same scene written in the source frame and in Blender's frame renders the same
    (LuxCore, threads=1): only the frame Blender shows changed."""
    from render import render_file
    s = pipeline.read_file(scene_path(*P26), Report())
    s.render.width = s.render.height = 32
    a = pipeline.write_scene(s, str(tmp_path / "a" / "a.cfg"), "luxcore", Report())
    flat = up_axis.rotate_scene(s, np.eye(4))
    import copy
    flat.render = copy.copy(s.render)
    flat.render.up_axis = ""                 # written as Blender holds it (Z-up numbers)
    b = pipeline.write_scene(flat, str(tmp_path / "b" / "b.cfg"), "luxcore", Report())
    assert "scene.camera.up = 0 0 1" in open(str(tmp_path / "b" / "b.scn")).read()
    ca, cb = ([f for f in x if f.endswith(".cfg")][0] for x in (a, b))
    ia = render_file(ca, "luxcore", 32, 32, spp=64, seed=1, threads=1)
    ia2 = render_file(ca, "luxcore", 32, 32, spp=64, seed=2, threads=1)
    ib = render_file(cb, "luxcore", 32, 32, spp=64, seed=1, threads=1)

    def psnr(x, y):
        return 10 * np.log10(1.0 / max(float(np.mean((np.clip(x, 0, 1) - np.clip(y, 0, 1)) ** 2)), 1e-12))
    floor = psnr(ia, ia2)
    assert ia.mean() > 0.05
    assert psnr(ia, ib) > floor - 1.5, (psnr(ia, ib), floor)
    assert abs(ia.mean() - ib.mean()) < 3 * abs(ia.mean() - ia2.mean()) + 0.01


def test_through_blender_the_file_keeps_its_frame(blender, tmp_path):
    """Import into Blender (upright there), export to LuxCore: the source's Y-up numbers."""
    from test_snapshots import blender_dump
    blender_dump(blender, scene_path(*P26))
    cam = blender.context.scene.camera
    assert abs(cam.matrix_world.col[1][2] - 1.0) < 1e-6          # image up is Blender's +Z
    out = tmp_path / "trip.cfg"
    pipeline.export_file(str(out), "luxcore")
    text = (tmp_path / "trip.scn").read_text()
    assert re.search(r"scene\.camera\.up = 0 1 0\n", text) and "lookat.orig = 0 0 -35\n" in text


@pytest.mark.parametrize("target,ext,scn", [("luxrender", ".lxs", ".lxs"), ("luxcore", ".cfg", ".scn")])
def test_a_z_up_scene_whose_camera_looks_y_up_is_marked(tmp_path, target, ext, scn):
    """A Blender (Z-up) camera that the detection would take for Y-up (level about +Y only)
    gets ``# up-axis: Z`` and comes back unturned; a Y-up source gets ``# up-axis: Y``."""
    from pbr_bridge.core.scene import Camera, Scene
    s = Scene()
    s.camera = Camera(matrix=_cam((5, 1, 5), (0, 0, 0), (0, 1, 0)), fov=40.0)
    pipeline.write_scene(s, str(tmp_path / ("z" + ext)), target, Report())
    assert "# up-axis: Z\n" in (tmp_path / ("z" + scn)).read_text()
    back = pipeline.read_file(str(tmp_path / ("z" + ext)), Report())
    assert back.render.up_axis == "" and np.allclose(back.camera.matrix, s.camera.matrix)
    y = pipeline.read_file(scene_path(*P26), Report())
    pipeline.write_scene(y, str(tmp_path / ("y" + ext)), target, Report())
    assert "# up-axis: Y\n" in (tmp_path / ("y" + scn)).read_text()
