"""A light's spectral radiance goes to LuxRender's "color L" as an emission colour, the same RGB the
LuxCore writer writes (it was converted as a reflectance: mitsuba-cbox's light 0.86x red and
1.05x green of LuxCore's; mitsuba-cbox -> .lxs 32.00 -> 34.80 dB at 64 px, 64 spp, threads=1,
mean x0.926 -> x0.985, floor of the LuxCore renders there 33.7)."""
import re

import numpy as np

from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

from conftest import scene_path


def test_area_light_spectrum_as_luxcore_writes_it(tmp_path):
    s = pipeline.read_file(scene_path("mitsuba-cbox", "mitsuba3", "cbox.xml"), Report())
    lxs = pipeline.write_scene(s, str(tmp_path / "a" / "c.lxs"), "luxrender", Report())
    pipeline.write_scene(s, str(tmp_path / "b" / "c.cfg"), "luxcore", Report())
    text = "".join(open(f).read() for f in lxs if f.endswith(".lxs"))
    L = [float(x) for x in re.search(r'"color L" \[([^\]]*)\]', text).group(1).split()]
    e = [float(x) for x in re.search(r"light\.emission = ([^\n]*)", (tmp_path / "b" / "c.scn").read_text())
         .group(1).split()]
    assert np.allclose(L, e, rtol=1e-9), (L, e)
