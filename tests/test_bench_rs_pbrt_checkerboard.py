"""The harness shifts a checkerboard's offsets by an even number of checks for rs_pbrt.

rs_pbrt 0.9.12 casts floor(s) and floor(t) to u32 (saturating), so a checkerboard on negative
texture coordinates renders as one check (matpreview's ``vdelta`` -14 gave bands instead of
checks: 17.9 -> 27.7 dB with the offsets shifted). pbrt-v3's checks depend only on the parity
of floor(s) + floor(t), so offsets -2 and 0 are the same pattern; rendered through the harness
both must match, and the shifted one must show 4 x 4 checks.
"""
import os
import sys

import numpy as np

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import pbrt_text  # noqa: E402
import render  # noqa: E402

SCENE = """LookAt 0 0 2.2  0 0 0  0 1 0
Camera "perspective" "float fov" [ 50 ]
Sampler "halton" "integer pixelsamples" [ 4 ]
Integrator "path" "integer maxdepth" [ 1 ]
Film "image" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ] "string filename" "x.png"
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
Texture "checks" "color" "checkerboard" "rgb tex1" [ 0.8 0.8 0.8 ] "rgb tex2" [ 0.1 0.1 0.1 ]
  "float uscale" [ 4 ] "float vscale" [ 4 ] DELTAS
Material "matte" "texture Kd" "checks"
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
  "point P" [ -1 -1 0  1 -1 0  1 1 0  -1 1 0 ] "float uv" [ 0 0  1 0  1 1  0 1 ]
WorldEnd
"""


def _render(tmp_path, name, deltas):
    p = tmp_path / name
    p.write_text(SCENE.replace("DELTAS", deltas))
    return render.render_file(str(p), "rs_pbrt", 32, 32, 4)


def test_negative_offsets_render_the_same_checks(tmp_path):
    plain = _render(tmp_path, "plain.pbrt", "")
    shifted = _render(tmp_path, "shifted.pbrt", '"float udelta" [ -2 ] "float vdelta" [ -2 ]')
    assert np.abs(shifted - plain).max() < 0.02
    # 4 x 4 checks on the quad: along the middle row the luminance alternates bright/dark
    # several times (a band would be one run)
    row = plain[16, :, 0]
    bright = row > 0.45
    assert np.count_nonzero(np.diff(bright.astype(int))) >= 3


def test_only_2d_uv_checkerboards_are_shifted():
    toks = pbrt_text.tokens_of(
        'Texture "a" "color" "checkerboard" "float vdelta" [ -14 ] "rgb tex1" [ 1 1 1 ]\n'
        'Texture "b" "float" "checkerboard" "integer dimension" [ 3 ]\n'
        'Texture "c" "color" "checkerboard" "string mapping" "spherical"\n'
        'Texture "d" "color" "imagemap" "float vdelta" [ -14 ] "string filename" "x.png"\n'
        'WorldEnd\n')
    out = pbrt_text.to_text(pbrt_text.checkerboards_shifted(toks)).splitlines()
    a = pbrt_text.parse_params(pbrt_text.tokens_of(out[0]), 4)[0]
    assert a["float vdelta"] == [repr(-14.0 + pbrt_text.CHECKER_SHIFT)]
    assert a["float udelta"] == [repr(0.0 + pbrt_text.CHECKER_SHIFT)]
    assert a["rgb tex1"] == ["1", "1", "1"]
    assert pbrt_text.CHECKER_SHIFT % 2 == 0
    assert out[1:] == pbrt_text.to_text(toks).splitlines()[1:]
