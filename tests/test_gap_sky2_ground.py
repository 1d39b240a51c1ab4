"""LuxCore sky2 lights the lower hemisphere (its "ground"); Mitsuba's sunsky is black below the
horizon. Measured on luxcore twosided -> Mitsuba 3 (bench/explanations.py, gap helper): with
LuxCore's lower hemisphere blacked out by a black plane under the scene the export is 27.5 dB
from the source instead of 7.8. The writer cannot bake it (no sky2 model here), so it warns.
"""
import os
import sys

import numpy as np
import pytest

from conftest import scene_path
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.mitsuba import writer
from pbr_bridge.importers.luxcore import reader

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))

GROUND = "below the horizon (its ground) is not written"


@pytest.mark.parametrize("target", ["mitsuba-3", "mitsuba-0.6"])
def test_sky2_ground_is_written_or_warned(target, tmp_path):
    """Mitsuba 3 and 0.6 get the sky as an envmap of the baked image, lower hemisphere
    included: no sunsky, no warning."""
    r = Report()
    scene = reader.read(scene_path("luxcore", "scenes", "twosided", "twosided.cfg"), r, {})
    assert scene.world.params.get("sky_type") == "sky2"
    w = Report()
    writer.write(scene, str(tmp_path / "s.xml"), w, {"target": target})
    text = (tmp_path / "s.xml").read_text()
    warned = any(GROUND in x.message for x in w.warnings)
    assert not warned and 'type="envmap"' in text and 'type="sunsky"' not in text


def test_other_skies_not_warned(tmp_path):
    r = Report()
    scene = reader.read(scene_path("luxcore", "scenes", "twosided", "twosided.cfg"), r, {})
    scene.world.params["sky_type"] = "sky"      # LuxCore's older sky: not measured, not claimed
    w = Report()
    writer.write(scene, str(tmp_path / "s.xml"), w, {"target": "mitsuba-3"})
    assert not any(GROUND in x.message for x in w.warnings)


def test_luxcore_sky2_is_bright_below_the_horizon(tmp_path):
    """The fact the warning rests on: a LuxCore environment camera under sky2 alone (zenith sun)
    sees the lower hemisphere at about the zenith's luminance, not black."""
    import render
    (tmp_path / "env.scn").write_text(
        'scene.camera.type = "environment"\nscene.camera.lookat.orig = 0 0 0\n'
        'scene.camera.lookat.target = 0 1 0\nscene.camera.up = 0 0 1\n'
        'scene.lights.sky.type = "sky2"\nscene.lights.sky.gain = 0.00008 0.00008 0.00008\n')
    (tmp_path / "env.cfg").write_text('scene.file = "env.scn"\nfilm.width = 16\nfilm.height = 8\n')
    img = render.render_file(str(tmp_path / "env.cfg"), "luxcore", 16, 8, 4, seed=0, threads=1)
    lum = img @ np.array([0.2126, 0.7152, 0.0722])
    upper, lower = lum[:4].mean(), lum[4:].mean()
    assert upper > 0.1
    assert lower > 0.8 * upper      # measured 1.3-1.8x the zenith row at 64x32
