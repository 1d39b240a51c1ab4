"""A single image channel written as its own grey file (core/assets.Assets.channel_image), with the
values LuxCore reads for that channel (formulas.textures.select_image_channel), checked against
LuxCore itself: a matte whose kd is the channel, under a constant white light, renders kd."""
import os
import sys

import numpy as np
import pytest

from conftest import CHANNEL_CARD_RGBA, ROOT, luxcore_channel_card

from pbr_bridge.core import png
from pbr_bridge.core.assets import Assets
from pbr_bridge.core.formulas import textures as texf


def _rgba(tmp_path):
    img = np.zeros((8, 8, 4), np.uint8)
    img[...] = CHANNEL_CARD_RGBA
    p = str(tmp_path / "a.png")
    png.write_png(p, img)
    return p, img


@pytest.mark.parametrize("channel", ["alpha", "green", "mean", "colored_mean"])
def test_channel_values_are_what_luxcore_reads(tmp_path, channel):
    sys.path.insert(0, os.path.join(ROOT, "bench"))
    from render import render_file     # as tests/test_bench_render.py imports it
    cfg, img = luxcore_channel_card(str(tmp_path), channel)
    im = render_file(cfg, "luxcore", width=16, height=16, spp=16, threads=1)
    want = texf.select_image_channel(img / 255.0, channel, 2.2)[0, 0]
    assert im[4:12, 4:12].mean() == pytest.approx(want, rel=0.02, abs=2e-3)


def test_channel_image_writes_a_grey_copy_once(tmp_path):
    p, img = _rgba(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    a = Assets(str(out / "scene.xml"), {}, relative=True)
    ref = a.channel_image(p, "alpha", 2.2)
    assert ref == "textures/a_alpha.png" and a.channel_image(p, "alpha", 2.2) == ref
    got = png.read_png(str(out / ref))
    assert got.dtype == np.uint8 and np.array_equal(got[..., 0], img[..., 3])
    ref2 = a.channel_image(p, "green", 2.2)
    g = png.read_png(str(out / ref2)).astype(float) / 65535.0
    assert np.allclose(g, (64 / 255) ** 2.2, atol=1e-5)
    assert a.files == [str(out / ref), str(out / ref2)]
    assert a.channel_image(str(tmp_path / "missing.png"), "alpha") is None
    assert a.channel_image(p, "rgb") is None
