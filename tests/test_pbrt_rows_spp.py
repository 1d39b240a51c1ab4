"""pbrt-rows helper (session 4): the harness gives rs_pbrt the asked spp in the Sampler statement.

rs_pbrt 0.9.12's ``-s N`` swaps ``pixelsamples`` only in a Sampler statement that has it, so a
written scene at pbrt's default (16, omitted) rendered 16 spp whatever the bench asked."""
import os
import sys

import numpy as np

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import metrics  # noqa: E402
import pbrt_text  # noqa: E402
import render  # noqa: E402

SCENE = """LookAt 0 0 5  0 0 0  0 1 0
Camera "perspective" "float fov" [ 40 ]
Film "image" "integer xresolution" [ 16 ] "integer yresolution" [ 16 ]
WorldBegin
AttributeBegin
  AreaLightSource "diffuse" "rgb L" [ 4 4 4 ]
  Translate 0 0 3
  Shape "disk" "float radius" [ 0.5 ]
AttributeEnd
Material "matte" "rgb Kd" [ 0.5 0.5 0.5 ]
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ]
  "point P" [ -2 -2 0  2 -2 0  2 2 0  -2 2 0 ]
WorldEnd
"""


def test_sampler_statement():
    toks = pbrt_text.tokens_of('Sampler "sobol" "integer pixelsamples" [ 8 ]\nWorldBegin\n')
    assert pbrt_text.sampler_statement(toks) == []
    assert pbrt_text.to_text(pbrt_text.sampler_statement(toks, spp=64)).strip() == \
        'Sampler "sobol" "integer pixelsamples" [ 64 ]'
    # no Sampler: pbrt's default halton, spp written
    none = pbrt_text.tokens_of("WorldBegin\n")
    assert pbrt_text.to_text(pbrt_text.sampler_statement(none, "random", 32)).strip() == \
        'Sampler "random" "integer pixelsamples" [ 32 ]'
    strat = pbrt_text.tokens_of('Sampler "stratified" "bool jitter" "false"\nWorldBegin\n')
    text = pbrt_text.to_text(pbrt_text.sampler_statement(strat, spp=64))
    assert '"integer xsamples" [ 8 ]' in text and '"integer ysamples" [ 8 ]' in text and "jitter" in text
    new, _ = render.pbrt_override_text('Film "image"\nWorldBegin\nWorldEnd\n', 8, 8, spp=16)
    assert new[:new.index("WorldBegin")].rstrip().endswith('Sampler "halton" "integer pixelsamples" [ 16 ]')


def test_rs_pbrt_renders_the_asked_spp(tmp_path):
    p = tmp_path / "s.pbrt"
    p.write_text(SCENE)
    lo = [render.render_file(str(p), "rs_pbrt", 16, 16, 4, seed=s) for s in (0, 2)]
    hi = [render.render_file(str(p), "rs_pbrt", 16, 16, 256, seed=s) for s in (0, 2)]
    assert not np.array_equal(lo[0], hi[0])           # -s alone left both at 16 spp, bit for bit
    floor_lo, floor_hi = metrics.psnr_8bit(*lo), metrics.psnr_8bit(*hi)
    assert floor_hi > floor_lo + 8, (floor_lo, floor_hi)   # 64x the samples: ~18 dB in theory
