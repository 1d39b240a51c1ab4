"""LuxCore sky2 (the Hosek-Wilkie model) shown by Cycles' own Hosek-Wilkie sky, scaled by the
measured core.formulas.cycles.CYCLES_HOSEK_PER_LUXCORE_SKY2; re-measured here against LuxCore."""
import sys
import os

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import cycles

SCN = """scene.camera.lookat.orig = 0 0 0
scene.camera.lookat.target = 0 1 0.35
scene.camera.up = 0 0 1
scene.camera.fieldofview = 90
scene.lights.sky.type = sky2
scene.lights.sky.dir = 0.3 0.4 0.6
scene.lights.sky.turbidity = 2.2
scene.lights.sky.gain = 0.5 0.5 0.5
scene.materials.m.type = matte
scene.shapes.tri.type = inlinedmesh
scene.shapes.tri.vertices = 0 -10 0  1 -10 0  0 -10 1
scene.shapes.tri.faces = 0 1 2
scene.objects.tri.shape = tri
scene.objects.tri.material = m
"""


def _write(tmp_path):
    (tmp_path / "sky.scn").write_text(SCN)
    cfg = tmp_path / "sky.cfg"
    cfg.write_text("film.width = 32\nfilm.height = 24\nscene.file = sky.scn\npath.pathdepth.total = 1\n")
    return str(cfg)


def test_sky2_is_cycles_hosek_wilkie(blender, tmp_path):
    pipeline.import_file(_write(tmp_path))
    nt = blender.context.scene.world.node_tree
    sky = next(n for n in nt.nodes if n.bl_idname == "ShaderNodeTexSky")
    bg = next(n for n in nt.nodes if n.bl_idname == "ShaderNodeBackground")
    assert sky.sky_type == "HOSEK_WILKIE" and abs(sky.turbidity - 2.2) < 1e-6 and sky.ground_albedo == 0.0
    assert abs(bg.inputs["Strength"].default_value * cycles.CYCLES_HOSEK_PER_LUXCORE_SKY2 - 0.5) < 1e-6


def test_sky2_brightness_against_luxcore(tmp_path):
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
    from render import render_file
    cfg = _write(tmp_path)
    lux = render_file(cfg, "luxcore", 32, 24, 4, seed=0, threads=1)
    cyc = render_file(cfg, "cycles", 32, 24, 16, seed=0)
    ratio = cyc[1:].reshape(-1, 3).mean(0) / lux[:-1].reshape(-1, 3).mean(0)    # LuxCore's one-row offset
    assert np.all(np.abs(ratio - 1.0) < 0.08), ratio
