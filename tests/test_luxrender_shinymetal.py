"""LuxRender 1.x shinymetal = a glossy lobe (Fresnel of Ks) PLUS a mirror lobe (Fresnel of Kr)
(materials/shinymetal.cpp): read as a canonical mix of two conductors that keeps each lobe's
normal-incidence reflectance (formulas.fresnel.shinymetal_lobes), written back as shinymetal.
Before: one conductor with Kr as its tint (0.6 x 0.4 where LuxRender reflects 0.6 + 0.4):
lux1 26path -> LuxCore 22.52 dB, now 24.79 (floor 24.60; 48 px, 64 spp, threads=1)."""
import os
import sys

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import fresnel
from pbr_bridge.core.report import Report

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))

LXS = """LookAt 0 -4 0  0 0 0  0 0 1
Camera "perspective" "float fov" [40]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [32]
WorldBegin
LightSource "infinite" "color L" [1 1 1]
Material "shinymetal" "color Ks" [0.6 0.6 0] "color Kr" [0.4 0.4 0]
Shape "sphere" "float radius" [1]
WorldEnd
"""


def test_lobes():
    a, g, s = fresnel.shinymetal_lobes((0.3, 0.2, 0.0), (0.1, 0.1, 0.1))
    assert np.isclose(a, 0.25)
    assert np.allclose((1 - a) * g, (0.3, 0.2, 0.0)) and np.allclose(a * s, 0.1)


def test_read_as_two_lobes_and_written_back(tmp_path):
    (tmp_path / "s.lxs").write_text(LXS)
    s = pipeline.read_file(str(tmp_path / "s.lxs"), Report())
    mix = next(m for m in s.materials.values() if m.kind == "mix")
    glossy, mirror = (s.materials[c] for c in mix.children)
    assert np.isclose(mix.params["weight"], 0.4)
    assert glossy.params["alpha_u"] > 0 and mirror.params["alpha_u"] == 0
    files = pipeline.write_scene(s, str(tmp_path / "out" / "o.lxs"), "luxrender", Report())
    text = "".join(open(f).read() for f in files if f.endswith((".lxs", ".lxm")))
    assert '"string type" ["shinymetal"]' in text and "__shiny_" not in text


def test_luxcore_conversion_renders_as_the_fixed_parselxs(tmp_path):
    from render import render_file
    (tmp_path / "s.lxs").write_text(LXS)
    s = pipeline.read_file(str(tmp_path / "s.lxs"), Report())
    pipeline.write_scene(s, str(tmp_path / "c" / "c.cfg"), "luxcore", Report())
    ref = render_file(str(tmp_path / "s.lxs"), "lxs", 32, 32, 16, threads=1)[12:20, 12:20].reshape(-1, 3).mean(0)
    got = render_file(str(tmp_path / "c" / "c.cfg"), "luxcore", 32, 32, 16, threads=1)[12:20, 12:20]
    got = got.reshape(-1, 3).mean(0)
    assert np.allclose(got, ref, atol=0.05), (got, ref)      # one conductor: 0.24 where this is ~0.95
