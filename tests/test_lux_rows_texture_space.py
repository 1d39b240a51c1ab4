"""A 3-D procedural texture's space written for LuxRender 1.x (bench row "luxcore bump-proc ->
luxrender": 23.09 -> 34.76 dB aligned, floor 34.93).

LuxCore's ``globalmapping3d`` ``transformation`` M (texture point = M p_world) was not written,
so the .lxs's fbm ran 20x coarser and its bump was flat (1.8x too bright).  LuxRender 1.x and
pyluxcore's ParseLXS (measured: ``scene.textures.T.mapping.transformation`` = CTM^-1 and
``mapping.type`` globalmapping3d only with ``"string coordinates" ["global"]``) take a 3-D
texture's WorldToTexture from the CTM at its Texture statement: the writer puts the texture in a
``TransformBegin`` with CTM = M^-1."""
import os
import re
import sys

import numpy as np

from conftest import ROOT, scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
from metrics import aligned_psnr  # noqa: E402
from render import render_file  # noqa: E402


def _write(tmp_path):
    src = scene_path("luxcore", "scenes", "bump", "bump-proc.cfg")
    scene = pipeline.read_file(src, Report())
    out = tmp_path / "bp.lxs"
    pipeline.write_scene(scene, str(out), "luxrender", Report())
    return src, out


def test_fbm_global_mapping_written_as_the_texture_ctm(tmp_path):
    _, out = _write(tmp_path)
    text = out.read_text()
    m = re.search(r'TransformBegin\nTransform \[([^\]]*)\]\nTexture "bumpmap" "float" "fbm" ([^\n]*)\n'
                  r'TransformEnd', text)
    assert m, text[:800]
    ctm = np.array([float(x) for x in m.group(1).split()]).reshape(4, 4).T     # column-major
    # the source's M = 20 p + 40: CTM = M^-1 = p / 20 - 2
    assert np.allclose(ctm, [[0.05, 0, 0, -2], [0, 0.05, 0, -2], [0, 0, 0.05, -2], [0, 0, 0, 1]])
    assert '"string coordinates" ["global"]' in m.group(2)


def test_fbm_bump_renders_as_the_source(tmp_path):
    """Rendered through ParseLXS, the .lxs matches the LuxCore source (without the mapping the
    bump is flat: mean x1.8, about 12 dB below the floor)."""
    src, out = _write(tmp_path)
    kw = dict(width=48, height=36, spp=32, threads=1)
    ref = render_file(src, "luxcore", seed=0, **kw)
    lxs = render_file(str(out), "lxs", seed=1, **kw)
    ratio = lxs.mean() / ref.mean()
    assert 0.9 < ratio < 1.1, ratio
    floor = aligned_psnr(render_file(src, "luxcore", seed=2, **kw), ref, "luxcore", "luxcore")
    assert aligned_psnr(lxs, ref, "lxs", "luxcore") > floor - 2.0


def test_texture_space_frames():
    """A pbrt 3-D texture (texture space = pbrt's world, Y-up) gets the change of basis to the Lux
    (Blender, Z-up) world; a texture made in Blender (no record) stays in the world."""
    from pbr_bridge.core.formulas import frames
    from pbr_bridge.core.scene import SourceRecord, Texture
    from pbr_bridge.exporters.luxrender.materials import texture_space
    assert texture_space(Texture("n", "fbm", {"octaves": 8.0}, "float")) == ("global", None)
    pbrt = Texture("n", "fbm", {"octaves": 8.0}, "float", source=SourceRecord("pbrt-v3", "Texture", "fbm"))
    space, ctm = texture_space(pbrt)
    assert space == "global" and np.allclose(ctm, frames.world_to_blender("pbrt-v3"))


LXS_FBM = """LookAt 0 -4 0  0 0 0  0 0 1
Camera "perspective" "float fov" [40]
Film "fleximage" "integer xresolution" [16] "integer yresolution" [16]
WorldBegin
LightSource "infinite" "color L" [1 1 1]
Texture "n" "float" "fbm" "float octaves" [4] "vector scale" [0.5 0.5 0.5]
MakeNamedMaterial "m" "string type" ["matte"] "texture Kd" ["n"]
NamedMaterial "m"
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point P" [-1 0 -1 1 0 -1 1 0 1 -1 0 1]
WorldEnd
"""


def test_luxcore_writer_gives_a_foreign_3d_texture_its_mapping(tmp_path):
    """LuxRender's fbm (coordinates "global" by default, scale 0.5: texture point = 2 p) written for
    LuxCore: without mapping.type LuxCore takes uvmapping3d at the identity."""
    src = tmp_path / "f.lxs"
    src.write_text(LXS_FBM)
    pipeline.write_scene(pipeline.read_file(str(src), Report()), str(tmp_path / "lc" / "f.cfg"), "luxcore", Report())
    scn = (tmp_path / "lc" / "f.scn").read_text()
    assert re.search(r'textures\.n\.mapping\.type = "globalmapping3d"', scn), scn
    m = re.search(r"textures\.n\.mapping\.transformation = ([^\n]*)", scn)
    assert m and np.allclose([float(x) for x in m.group(1).split()],
                             [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1])
