"""LuxCore's per-kind depth caps folded into the one depth of Mitsuba (exporters/lux_depth.py, the
rule the pbrt and LuxRender writers share): luxcore cornell (total 5, all matte, diffuse cap 4)
renders in Mitsuba 3 as bright as in LuxCore with max_depth 4; at the total 5 it is ~x1.04."""
import os
import re
import sys

import pytest

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402


def _mitsuba(tmp_path, rel, target="mitsuba-3"):
    r = Report()
    s = pipeline.read_file(scene_path(*rel), r)
    files = pipeline.write_scene(s, str(tmp_path / target / "s.xml"), target, r)
    return files[0], open(files[0]).read(), r


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6"])
@pytest.mark.parametrize("rel,want", [(("luxcore", "scenes", "cornell", "cornell.cfg"), "4"),
                                      (("luxcore", "scenes", "bump", "bump-proc.cfg"), "5")])
def test_caps_written_as_mitsuba_max_depth(tmp_path, rel, want, target):
    _, text, r = _mitsuba(tmp_path, rel, target)
    assert re.findall(r'name="(?:max_depth|maxDepth)" value="(\d+)"', text) == [want]
    assert any("per-kind path depth caps" in w.message for w in r.warnings) == (want == "4")


def test_mitsuba_renders_cornell_as_bright_as_luxcore(tmp_path):
    path, _, _ = _mitsuba(tmp_path, ("luxcore", "scenes", "cornell", "cornell.cfg"))
    src = render.render_file(scene_path("luxcore", "scenes", "cornell", "cornell.cfg"), "luxcore",
                             width=32, height=32, spp=64, threads=1)
    out = render.render_file(path, "mitsuba", width=32, height=32, spp=64)
    assert abs(out.mean() / src.mean() - 1.0) < 0.025
