"""Renders: LuxCore originals vs their read -> write LuxCore export; exported .lxs through ParseLXS.

pyluxcore runs in its own process (bench/render.py).  The .lxs checks test the file against
pyluxcore's ParseLXS, a second reader with known defects (fix-ups in bench/lxs_fixups.py), not
against LuxRender 1.x itself.
"""
import os
import sys

import numpy as np
import pytest

from conftest import ROOT, scene_path
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.luxcore import writer as luxcore_writer
from pbr_bridge.exporters.luxrender import writer as lxs_writer
from pbr_bridge.importers.luxcore import reader as luxcore_reader
from pbr_bridge.importers.luxrender import reader as lxs_reader

sys.path.insert(0, os.path.join(ROOT, "bench"))
import metrics  # noqa: E402
import render  # noqa: E402

from test_luxrender_read import READABLE  # noqa: E402

SIZE, SPP = 32, 64
#: one render thread: multithreaded, the seed-to-seed PSNR of simple.cfg at 32 px ranged 33.5-37.5 dB,
#: enough to fail a 2 dB margin by chance.  One thread is still not bit-reproducible in LuxCore 2.11
#: (max |diff| 0.02 between two runs of one seed), so the floor is also the lower of two seed pairs.
ONE = dict(threads=1)


def _reference_and_floor(path, renderer, spp):
    """(seed-0 render, seed-to-seed noise floor): the lower PSNR of seed 0 against seeds 1 and 2."""
    a = render.render_file(path, renderer, SIZE, SIZE, spp, seed=0, **ONE)
    floor = min(_psnr(a, render.render_file(path, renderer, SIZE, SIZE, spp, seed=k, **ONE)) for k in (1, 2))
    return a, floor


def _psnr(ref, img):
    """8-bit sRGB PSNR (bench metrics) after one exposure that puts the reference's mean at 0.18:
    the sun/sky scenes are in the thousands and would saturate otherwise."""
    k = 0.18 / max(float(ref.mean()), 1e-12)
    return metrics.psnr_8bit(ref * k, img * k)


def _write_png(path, rgb8):
    """A minimal 8-bit RGB PNG (PNG spec: signature, IHDR, one IDAT of filter-0 rows, IEND)."""
    import struct
    import zlib

    def chunk(tag, data):
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))
    h, w, _ = rgb8.shape
    raw = b"".join(b"\0" + rgb8[y].tobytes() for y in range(h))
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def _mean_rel(a, b):
    return abs(float(a.mean()) - float(b.mean())) / max(float(a.mean()), 1e-9)


@pytest.mark.parametrize("name", ["simple/simple.cfg", "simple-mat/simple-mat.cfg", "cornell/cornell.cfg",
                                  "alloy/alloy.cfg", "bump/bump.cfg"])
def test_luxcore_export_renders_within_seed_noise(name, tmp_path):
    src = scene_path("luxcore", "scenes", *name.split("/"))
    scene = luxcore_reader.read(src, Report(), {})
    out = str(tmp_path / "export.cfg")
    luxcore_writer.write(scene, out, Report(), {})
    a, noise = _reference_and_floor(src, "luxcore", SPP)
    c = render.render_file(out, "luxcore", SIZE, SIZE, SPP, seed=1, **ONE)
    got = _psnr(a, c)
    assert got >= noise - 1.5, f"export {got:.1f} dB vs seed-to-seed {noise:.1f} dB"
    assert _mean_rel(a, c) < 0.03


#: originals that pyluxcore's ParseLXS (+ bench fix-ups) cannot read, and why (checked on this machine);
#: their exports are not checked against it
PARSELXS_CANNOT_READ_ORIGINAL = {
    "lux1-core_regression_tests/luxrender-1.x/tests/integrators/directlighting/simple/default.lxs":
        "Wrong number of values in property: L (a point light with \"texture L\")",
    "lux1-core_regression_tests/luxrender-1.x/tests/materials/bumpmapping/default.lxs":
        "Wrong number of values in property: L",
    "lux1-handwritten-examples/luxrender-1.x/texture-examples.lxs": "LuxCore supports only perspective camera",
    "lux1-sunsky_low-mid-high/luxrender-1.x/sunsky_high.lxs": "ObjectInstance: Unknown file extension",
    "lux1-sunsky_low-mid-high/luxrender-1.x/sunsky_low.lxs": "ObjectInstance: Unknown file extension",
    "lux1-sunsky_low-mid-high/luxrender-1.x/sunsky_mid.lxs": "ObjectInstance: Unknown file extension",
}


@pytest.mark.parametrize("rel", [r for r in READABLE if r not in PARSELXS_CANNOT_READ_ORIGINAL])
def test_parselxs_reads_every_exported_lxs(rel, tmp_path):
    scene = lxs_reader.read(scene_path(rel), Report(), {})
    out = str(tmp_path / "export.lxs")
    lxs_writer.write(scene, out, Report(), {})
    img = render.render_file(out, "lxs", 8, 8, 1)
    assert img.shape == (8, 8, 3) and np.all(np.isfinite(img)) and img.max() > 0


@pytest.mark.parametrize("rel", ["lux1-uvmaptest/luxrender-1.x/uvmaptest.lxs",
                                 "lux1-dispersion/luxrender-1.x/dispersion-random.lxs"])
def test_lxs_export_renders_close_to_the_luxcore_export_of_the_same_scene(rel, tmp_path):
    scene = lxs_reader.read(scene_path(rel), Report(), {})
    lxs, cfg = str(tmp_path / "x.lxs"), str(tmp_path / "x.cfg")
    lxs_writer.write(scene, lxs, Report(), {})
    luxcore_writer.write(scene, cfg, Report(), {})
    a, noise = _reference_and_floor(lxs, "lxs", 16)
    c = render.render_file(cfg, "luxcore", SIZE, SIZE, 16, seed=1, **ONE)
    assert _psnr(a, c) >= noise - 3.0
    assert _mean_rel(a, c) < 0.12


def test_luxcore_camera_handedness_fact(tmp_path):
    """A fact for core.formulas.frames: LuxCore's look-at camera is right-handed.  Camera at the
    origin looking along +Y with +Z up; a quad at world +X shows on the image's RIGHT half (pbrt's
    LookAt, x = up x dir, would show it on the left).  Measured alongside: Cycles, rendering an
    imported LuxCore scene (bench "cycles"), gives LuxCore's orientation, not its mirror image."""
    (tmp_path / "h.scn").write_text("\n".join([
        "scene.camera.lookat.orig = 0 0 0", "scene.camera.lookat.target = 0 1 0", "scene.camera.up = 0 0 1",
        "scene.camera.fieldofview = 60", "scene.lights.l.type = constantinfinite", "scene.lights.l.color = 1 1 1",
        "scene.materials.m.type = matte", "scene.materials.m.kd = 0.1 0.1 0.1",
        "scene.shapes.t.type = inlinedmesh", "scene.shapes.t.vertices = 0.5 5 -0.5 1.5 5 -0.5 1.5 5 0.5 0.5 5 0.5",
        "scene.shapes.t.faces = 0 1 2 0 2 3", "scene.objects.o.shape = t", "scene.objects.o.material = m"]) + "\n")
    (tmp_path / "h.cfg").write_text("scene.file = h.scn\nfilm.width = 32\nfilm.height = 32\n")
    lum = render.render_file(str(tmp_path / "h.cfg"), "luxcore", 32, 32, 4).mean(axis=2)
    assert lum[:, 16:].mean() < lum[:, :16].mean() - 0.05     # the dark quad is on the right


@pytest.mark.parametrize("target", ["luxcore", "luxrender"])
def test_luxcore_through_blender_renders_within_seed_noise(target, blender, tmp_path):
    """LuxCore file -> Blender -> LuxCore or LuxRender file: the same picture (LuxRender's area-light
    power default is switched off by the writer, otherwise it would be 3.5 times brighter)."""
    from pbr_bridge.core import pipeline
    src = scene_path("luxcore", "scenes", "simple", "simple.cfg")
    out = str(tmp_path / ("x.cfg" if target == "luxcore" else "x.lxs"))
    pipeline.convert(src, out, target)
    a, noise = _reference_and_floor(src, "luxcore", SPP)
    c = render.render_file(out, "luxcore" if target == "luxcore" else "lxs", SIZE, SIZE, SPP, seed=1, **ONE)
    assert _psnr(a, c) >= noise - 2.0
    assert _mean_rel(a, c) < 0.04


def test_luxcore_fieldofview_is_on_the_larger_axis(tmp_path):
    """The fact behind ``formulas.camera.LUX_FOV_AXIS``: a quad of half-angle atan(0.2) covers
    the pixels a 60-degree fov on the LARGER axis predicts, landscape and portrait."""
    import math
    (tmp_path / "f.scn").write_text("\n".join([
        "scene.camera.lookat.orig = 0 0 0", "scene.camera.lookat.target = 0 1 0", "scene.camera.up = 0 0 1",
        "scene.camera.fieldofview = 60", "scene.lights.l.type = constantinfinite", "scene.lights.l.color = 1 1 1",
        "scene.materials.m.type = matte", "scene.materials.m.kd = 0 0 0",
        "scene.shapes.t.type = inlinedmesh", "scene.shapes.t.vertices = -1 5 -1 1 5 -1 1 5 1 -1 5 1",
        "scene.shapes.t.faces = 0 1 2 0 2 3", "scene.objects.o.shape = t", "scene.objects.o.material = m"]) + "\n")
    (tmp_path / "f.cfg").write_text("scene.file = f.scn\nfilm.width = 64\nfilm.height = 32\n")
    for w, h in ((64, 32), (32, 64)):
        dark = render.render_file(str(tmp_path / "f.cfg"), "luxcore", w, h, 4).mean(axis=2) < 0.5
        larger_px = dark.any(axis=0).sum() if w > h else dark.any(axis=1).sum()
        expected = 0.2 / math.tan(math.radians(30)) * max(w, h)
        assert abs(larger_px - expected) <= 1.5


def test_luxcore_reads_an_images_first_row_at_v0(tmp_path):
    """The fact behind ``formulas.textures.luxcore_image_mapping_to_canonical``: a quad with uv v = 1
    at its top edge, emitting an image whose top rows are white, shows the white at its bottom."""
    img = np.zeros((16, 16, 3), np.uint8)
    img[:8] = 255      # the file's top rows are white
    _write_png(str(tmp_path / "top_white.png"), img)
    (tmp_path / "uv.scn").write_text("\n".join([
        "scene.camera.lookat.orig = 0 -3 0", "scene.camera.lookat.target = 0 0 0", "scene.camera.up = 0 0 1",
        "scene.camera.fieldofview = 60", "scene.textures.t.type = imagemap", "scene.textures.t.file = top_white.png",
        "scene.textures.t.gamma = 1", "scene.materials.m.type = matte", "scene.materials.m.kd = 0 0 0",
        "scene.materials.m.emission = t", "scene.shapes.q.type = inlinedmesh",
        "scene.shapes.q.vertices = -1 0 -1 1 0 -1 1 0 1 -1 0 1", "scene.shapes.q.faces = 0 1 2 0 2 3",
        "scene.shapes.q.uvs = 0 0 1 0 1 1 0 1", "scene.objects.o.shape = q", "scene.objects.o.material = m"]) + "\n")
    (tmp_path / "uv.cfg").write_text("scene.file = uv.scn\nfilm.width = 32\nfilm.height = 32\n")
    lum = render.render_file(str(tmp_path / "uv.cfg"), "luxcore", 32, 32, 4).mean(axis=2)
    assert lum[16:].mean() > 10 * lum[:16].mean() + 0.05


def test_mitsuba_twosided_reaches_luxrender_with_both_sides(tmp_path):
    """A Mitsuba twosided (one child) is a doubleside naming the child on both sides: ParseLXS left
    the back black (cornell-box from Mitsuba 3: 11.7 dB in the bench); now the .lxs renders like the
    LuxCore export of the same scene."""
    from pbr_bridge.core import pipeline
    scene = pipeline.read_file(scene_path("cornell-box", "mitsuba3", "scene_v3.xml"), Report())
    lxs, cfg = str(tmp_path / "l" / "x.lxs"), str(tmp_path / "c" / "x.cfg")
    pipeline.write_scene(scene, lxs, "luxrender", Report())
    pipeline.write_scene(scene, cfg, "luxcore", Report())
    text = open(lxs).read()
    assert '"string frontnamed" ["diffuse"] "string backnamed" ["diffuse"]' in text
    # two seeds each: the cornell box's small light makes a 64 spp mean swing by ~5% between
    # seeds (LuxCore, one thread: 0.1128 vs 0.1181 for one file), more than this test's bound
    a = sum(render.render_file(lxs, "lxs", SIZE, SIZE, SPP, seed=k, **ONE) for k in (1, 2)) / 2
    b = sum(render.render_file(cfg, "luxcore", SIZE, SIZE, SPP, seed=k, **ONE) for k in (1, 2)) / 2
    assert _mean_rel(b, a) < 0.05 and _psnr(b, a) > 25
