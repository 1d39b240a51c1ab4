"""Loop subdivision against the renderers: a small pbrt loopsubdiv scene rendered by rs_pbrt
natively and pre-subdivided by formulas.subdivision, and the Mitsuba export against rs_pbrt.

Measured (48x48, 16 spp, directlighting, same sampler so differences are geometry only):
pre-subdivided without normals is bit-identical to rs_pbrt's own loopsubdiv (rs_pbrt 0.9.12
pushes to the limit like pbrt-v3 but gives the triangles no shading normals); with pbrt's
limit normals 45.4 dB (the shading normals pbrt-v3/v4 use); the control mesh 16.7 dB."""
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
