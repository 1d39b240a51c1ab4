"""Cycles' light paths as the source renders them: per-kind bounce limits at the total (Cycles'
defaults cap diffuse and glossy at 4), no indirect clamp, no glossy blur, and LuxCore's own
per-kind path depths (core.formulas.cycles: a LuxCore depth c lets light bounce c - 2 times)."""
import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import cycles
from tests.conftest import scene_path


def test_luxcore_depth_to_bounces():
    assert [cycles.luxcore_cap_to_bounces(c) for c in (1, 2, 3, 4, 6)] == [0, 0, 1, 2, 4]
    s, note = cycles.luxcore_caps_to_bounces(4, 5, 4, 4, 6)      # LuxCore's defaults, total 5
    assert (s["diffuse_bounces"], s["glossy_bounces"], s["transmission_bounces"]) == (2, 2, 3)
    assert "diffuse" in note
    s, note = cycles.luxcore_caps_to_bounces(1, 2, 64, 64, 64)   # never above Cycles' total
    assert (s["diffuse_bounces"], s["glossy_bounces"]) == (0, 0)
    u = cycles.uniform_bounces(1024)
    assert u["diffuse_bounces"] == u["glossy_bounces"] == u["transmission_bounces"] == 1024
    assert u["sample_clamp_indirect"] == 0.0 and u["blur_glossy"] == 0.0


def test_mitsuba_unbounded_depth_is_every_kind(blender):
    pipeline.import_file(scene_path("mitsuba-cbox", "mitsuba-0.5-lajolla", "cbox.xml"))
    c = blender.context.scene.cycles
    assert c.max_bounces == 1024           # maxDepth -1
    assert c.diffuse_bounces == c.glossy_bounces == c.transmission_bounces == 1024
    assert c.sample_clamp_indirect == 0.0 and c.blur_glossy == 0.0


def test_luxcore_cornell_caps(blender):
    pipeline.import_file(scene_path("luxcore", "scenes", "cornell", "cornell.cfg"))
    c = blender.context.scene.cycles
    # total 5 (canonical max_depth 5: Cycles 3), diffuse/glossy 4 and specular 6 by default
    assert (c.max_bounces, c.diffuse_bounces, c.glossy_bounces, c.transmission_bounces) == (3, 2, 2, 3)


def test_luxcore_old_maxdepth_sets_every_kind(blender):
    # path.maxdepth = 6 alone: LuxCore sets total and every kind to 6
    pipeline.import_file(scene_path("luxcore", "scenes", "alloy", "alloy.cfg"))
    c = blender.context.scene.cycles
    assert (c.diffuse_bounces, c.glossy_bounces, c.transmission_bounces) == (4, 4, 4)


def test_luxcore_cornell_brightness_matches_luxcore(tmp_path):
    """All-matte cornell (total 5, diffuse cap 4): Cycles with the mapped limits has LuxCore's mean
    (the bench at 128 px: x1.000; Cycles' defaults gave x1.068)."""
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
    from render import render_file
    src = scene_path("luxcore", "scenes", "cornell", "cornell.cfg")
    lux = render_file(src, "luxcore", 32, 32, 32, seed=0, threads=1)
    cyc = render_file(src, "cycles", 32, 32, 32, seed=0)
    ratio = float(cyc.mean() / lux.mean())
    assert 0.97 < ratio < 1.035, ratio


def test_mitsuba_tent_default_radius_is_one_pixel():
    # Mitsuba's tent without a radius is 1 px (Mitsuba 3.9.1's own default): Cycles' Gaussian of
    # its deviation 1/sqrt(6) has width 4/sqrt(6) (cornell-box (mitsuba3) -> blender 29.88 -> 34.93 dB)
    ftype, width, _ = cycles.pixel_filter_to_cycles("tent", {})
    assert ftype == "GAUSSIAN" and abs(width - 4.0 / np.sqrt(6.0)) < 1e-12
    assert abs(cycles.pixel_filter_to_cycles("triangle", {})[1] - 8.0 / np.sqrt(6.0)) < 1e-12   # pbrt: 2 px
