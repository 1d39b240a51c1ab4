"""LuxCore's per-kind path depth caps folded into LuxRender's one ``maxdepth`` (bench row
"luxcore cornell -> luxrender": 28.07 -> 29.86 dB, floor 30.10, mean x1.040 -> x0.999).

LuxCore's cornell sets ``path.pathdepth.total = 5`` and keeps the default diffuse cap 4; LuxRender
1.x has one depth, and ParseLXS passes ``maxdepth`` to LuxCore's ``path.maxdepth``, which sets the
total and every cap: maxdepth 5 added a fifth diffuse bounce.  All the scene's surfaces are matte,
so the diffuse cap is the binding depth (formulas.pathdepth.luxcore_binding_depth, exact)."""
import os
import sys

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
from render import render_file  # noqa: E402


def _write(tmp_path):
    src = scene_path("luxcore", "scenes", "cornell", "cornell.cfg")
    rep = Report()
    out = tmp_path / "c.lxs"
    pipeline.write_scene(pipeline.read_file(src, Report()), str(out), "luxrender", rep)
    return src, out, rep


def test_diffuse_cap_is_the_written_maxdepth(tmp_path):
    _, out, rep = _write(tmp_path)
    assert 'SurfaceIntegrator "path" "integer maxdepth" [4]' in out.read_text()
    assert any("written as LuxRender maxdepth 4" in w.message for w in rep.warnings)


def test_lxs_renders_as_bright_as_the_luxcore_source(tmp_path):
    src, out, _ = _write(tmp_path)
    kw = dict(width=48, height=48, spp=32, threads=1)
    ref = render_file(src, "luxcore", seed=0, **kw)
    img = render_file(str(out), "lxs", seed=1, **kw)
    ratio = img.mean() / ref.mean()
    assert 0.98 < ratio < 1.02, ratio           # maxdepth 5 (the total): x1.04
