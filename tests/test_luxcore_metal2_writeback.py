"""A LuxCore metal2 whose n/k the reader replaced by their exact-Fresnel fit (formulas.lux_fresnel)
is written back to LuxCore with its own n/k (LuxCore renders them with its own curve: luxcore alloy
-> LuxCore 35.34 -> 36.37 dB, floor 36.41); a changed eta/k is written as it is."""
import re

from conftest import scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report


def _scn(scene, tmp_path):
    files = pipeline.write_scene(scene, str(tmp_path / "s.cfg"), "luxcore", Report())
    return next(open(f).read() for f in files if f.endswith(".scn"))


def test_default_nk_stay_default(tmp_path):
    s = pipeline.read_file(scene_path("luxcore", "scenes", "alloy", "alloy.cfg"), Report())
    assert s.materials["mat_metal"].params["k"] == 0.0           # the fit, for other targets
    text = _scn(s, tmp_path)
    assert not re.search(r"mat_metal\.(n|k) ", text) and not re.search(r"mat2\.(n|k) ", text)
    s.materials["mat_metal"].params["eta"] = 1.7                  # edited: written as it is
    text = _scn(s, tmp_path)
    assert "scene.materials.mat_metal.n = 1.7" in text


def test_explicit_nk_written_back_literally(tmp_path):
    cfg, scn = tmp_path / "m.cfg", tmp_path / "m.scn"
    scn.write_text("scene.camera.lookat = 0 -5 1 0 0 0\nscene.materials.gold.type = metal2\n"
                   "scene.materials.gold.n = 0.2 0.4 1.1\nscene.materials.gold.k = 3.5 2.4 2.1\n")
    cfg.write_text('scene.file = "m.scn"\n')
    s = pipeline.read_file(str(cfg), Report())
    assert s.materials["gold"].params["eta"] != (0.2, 0.4, 1.1)
    out = tmp_path / "out"
    out.mkdir()
    text = _scn(s, out)
    assert "scene.materials.gold.n = 0.2 0.4 1.1" in text and "scene.materials.gold.k = 3.5 2.4 2.1" in text
