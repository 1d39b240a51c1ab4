"""pbrt-rows helper (session 4): a 3-D texture's CTM in pbrt-v3 maps world to texture space
directly (pbrt-v3 api.cpp gives curTransform to IdentityMapping3D as its worldToTexture; rs_pbrt
the same), unlike pbrt-v4 (the CTM's inverse). The writer wrote the v4 form into v3 files: luxcore
bump-proc's fbm (M = 20 p + 40) ran 400x too coarse and its bump was flat (22.38 -> 24.86 dB)."""
import os
import re
import sys

import numpy as np

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
import render  # noqa: E402

# a plane seen from above through an orthographic window of half-width w, a 3-D marble texture
# (rs_pbrt has no 3-D checkerboard) whose CTM is Scale k
PLANE = """LookAt 0 0 10  0 0 0  0 1 0
Camera "orthographic" "float screenwindow" [ -{w} {w} -{w} {w} ]
Film "image" "integer xresolution" [ 32 ] "integer yresolution" [ 32 ]
WorldBegin
LightSource "infinite" "rgb L" [ 1 1 1 ]
TransformBegin
  Scale {k} {k} {k}
  Texture "c" "color" "marble" "float scale" [ 3 ]
TransformEnd
Material "matte" "texture Kd" "c"
Shape "trianglemesh" "integer indices" [ 0 1 2 0 2 3 ] "point P" [ -9 -9 0.5  9 -9 0.5  9 9 0.5  -9 9 0.5 ]
WorldEnd
"""


def test_rs_pbrt_maps_a_3d_texture_by_the_ctm(tmp_path):
    """Scale 2 over a window of half-width 1 shows texture points 2p in [-2, 2], the picture of
    Scale 1 over [-2, 2], if the CTM maps world to texture (pbrt-v3); Scale 1 over [-0.5, 0.5]
    if by its inverse (pbrt-v4)."""
    import metrics

    def img(k, w):
        p = tmp_path / f"k{k}_w{w}.pbrt"
        p.write_text(PLANE.replace("{k}", str(k)).replace("{w}", str(w)))
        return render.render_file(str(p), "rs_pbrt", 32, 32, 4)
    scaled = img(2, 1)
    direct, inverse = metrics.psnr_8bit(scaled, img(1, 2)), metrics.psnr_8bit(scaled, img(1, 0.5))
    assert direct > 30 and direct > inverse + 6, (direct, inverse)     # measured 34.6 and 24.4


def test_bump_proc_texture_ctm_per_version(tmp_path):
    src = scene_path("luxcore", "scenes", "bump", "bump-proc.cfg")
    p_pbrt = np.array([1.0, 3.0, -2.0, 1.0])        # the LuxCore/Blender point (1, 2, 3), Y-up
    want = 20 * np.array([1, 2, 3]) + 40
    for target in ("pbrt-v3", "pbrt-v4"):
        out = tmp_path / target / "s.pbrt"
        out.parent.mkdir()
        pipeline.write_scene(pipeline.read_file(src, Report()), str(out), target, Report())
        m = re.search(r'Begin\n    Transform \[ ([-\d. e]+) \]\nTexture "bumpmap"', out.read_text())
        ctm = np.array([float(x) for x in m.group(1).split()]).reshape(4, 4).T
        tex = ctm @ p_pbrt if target == "pbrt-v3" else np.linalg.solve(ctm, p_pbrt)
        assert np.allclose(tex[:3], want), (target, tex)
