"""pbrt-rows helper (session 4): LuxCore's per-kind depth caps folded into pbrt's one maxdepth,
and no other renderer's integrator settings in a pbrt file (bench rows luxcore cornell/simple)."""
import re

import numpy as np
import pytest

from pbr_bridge.core import pipeline
from pbr_bridge.core import scene as cs
from pbr_bridge.core.formulas import pathdepth
from pbr_bridge.core.report import Report

from conftest import scene_path


def _maxdepth(text):
    m = re.search(r'"integer maxdepth" \[ (\d+) \]', text)
    return int(m.group(1)) if m else 5          # pbrt's default


def test_luxcore_depth_caps_rules():
    # defaults: total 6, caps 4/4/6
    assert pathdepth.luxcore_depth_caps({}) == (6, {"diffuse": 4, "glossy": 4, "specular": 6})
    # the old key alone sets every kind (measured: path.maxdepth 5 == total/diffuse/glossy 5)
    assert pathdepth.luxcore_depth_caps({"path.maxdepth": 5}) == (5, {"diffuse": 5, "glossy": 5, "specular": 5})
    # with a pathdepth key the caps keep their defaults
    assert pathdepth.luxcore_depth_caps({"path.pathdepth.total": 5}) == (5, {"diffuse": 4, "glossy": 4, "specular": 6})
    assert pathdepth.luxcore_depth_caps({"path.maxdepth": 8, "path.pathdepth.diffuse": 2})[1]["diffuse"] == 2


def test_luxcore_binding_depth():
    caps = {"diffuse": 4, "glossy": 4, "specular": 6}
    assert pathdepth.luxcore_binding_depth(5, caps, ["diffuse"]) == (4, True)
    assert pathdepth.luxcore_binding_depth(6, caps, ["diffuse", "glossy"]) == (4, False)
    assert pathdepth.luxcore_binding_depth(5, caps, ["diffuse", "specular"]) == (5, False)
    assert pathdepth.luxcore_binding_depth(3, caps, ["diffuse", "specular"]) == (3, True)
    assert pathdepth.luxcore_binding_depth(5, caps, []) == (5, True)
    assert pathdepth.scattering_kind("conductor", {"alpha_u": 0.0}) == "specular"
    assert pathdepth.scattering_kind("conductor", {"alpha_u": 0.1}) == "glossy"
    assert pathdepth.scattering_kind("mix", {}) is None


def _convert_read(src, tmp_path, target="pbrt-v3"):
    r = Report()
    s = pipeline.read_file(src, r)
    out = tmp_path / target / "scene.pbrt"
    out.parent.mkdir(parents=True)
    files = pipeline.write_scene(s, str(out), target, r)
    return open(files[0]).read(), r


@pytest.mark.parametrize("rel,want", [
    (("luxcore", "scenes", "cornell", "cornell.cfg"), 3),   # total 5, all matte: diffuse cap 4
    (("luxcore", "scenes", "simple", "simple.cfg"), 3),     # total 6 (default), all matte
    (("luxcore", "scenes", "bump", "bump-proc.cfg"), 4),    # path.maxdepth 5 sets every kind: 5
])
def test_luxcore_caps_written_as_pbrt_maxdepth(tmp_path, rel, want):
    text, r = _convert_read(scene_path(*rel), tmp_path)
    assert _maxdepth(text) == want
    assert '"string engine"' not in text          # LuxCore's engine name is no pbrt parameter
    if want == 3:
        assert any("per-kind path depth caps" in w.message for w in r.warnings)


def test_caps_survive_blender(blender, tmp_path):
    out = tmp_path / "b" / "scene.pbrt"
    out.parent.mkdir()
    pipeline.convert(scene_path("luxcore", "scenes", "cornell", "cornell.cfg"), str(out), "pbrt-v3")
    assert _maxdepth(out.read_text()) == 3


def test_non_luxcore_scene_keeps_its_depth(tmp_path):
    s = cs.Scene(source_format="mitsuba-3")
    s.camera = cs.Camera()
    s.render = cs.RenderSettings(width=8, height=8, integrator="path", max_depth=6,
                                 integrator_params={"hide_emitters": True})
    s.materials["m"] = cs.Material("m", "diffuse")
    r = Report()
    files = pipeline.write_scene(s, str(tmp_path / "x.pbrt"), "pbrt-v3", r)
    text = open(files[0]).read()
    assert _maxdepth(text) == 5 and "hide_emitters" not in text
    assert any("hide_emitters" in w.message for w in r.warnings)


def test_cornell_brightness_matches_luxcore(tmp_path):
    """Rendered: the pbrt-v3 export in rs_pbrt has LuxCore's brightness (the total as maxdepth
    made it x1.04-1.07 brighter)."""
    import sys, os
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
    import render
    src = scene_path("luxcore", "scenes", "cornell", "cornell.cfg")
    text, _ = _convert_read(src, tmp_path)
    out = tmp_path / "pbrt-v3" / "scene.pbrt"
    ref = render.render_file(src, "luxcore", 32, 32, 64, seed=0, threads=1,
                             search_paths=[scene_path("luxcore")])
    img = render.render_file(str(out), "rs_pbrt", 32, 32, 64)
    ratio = float(img.mean() / ref.mean())
    assert 0.975 < ratio < 1.025, ratio


def test_only_the_materials_in_use_set_the_binding_kind(tmp_path):
    """An unused glass (specular, LuxCore cap 6) does not lift an all-matte scene to the total."""
    def scene(glass_used):
        s = cs.Scene(source_format="luxcore")
        s.camera = cs.Camera()
        s.render = cs.RenderSettings(width=8, height=8, integrator="path", max_depth=6)
        s.materials["m"] = cs.Material("m", "diffuse")
        s.materials["g"] = cs.Material("g", "dielectric")
        s.meshes["q"] = cs.Mesh(name="q", positions=np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0]], float),
                                indices=np.array([0, 1, 2]))
        s.objects.append(cs.Object("a", np.eye(4), cs.Shape("mesh", mesh="q"), material="m"))
        if glass_used:
            s.objects.append(cs.Object("b", np.eye(4), cs.Shape("mesh", mesh="q"), material="g"))
        return s
    for used, want in ((False, 3), (True, 5)):        # defaults: total 6, diffuse 4, specular 6
        files = pipeline.write_scene(scene(used), str(tmp_path / f"{used}" / "x.pbrt"), "pbrt-v3", Report())
        assert _maxdepth(open(files[0]).read()) == want, used
