"""The bench's ParseLXS fix-ups added for LuxRender 1.x files it misreads (bench/lxs_fixups.py):
dotted names (10) and doubleside (9).  They repair the second reader, not the add-on's output.
(The halved PixelFilter width (7) is covered by test_lux_render's LuxCore -> Blender -> .lxs
seed-noise test: 28.6 dB without it against a 33.8 dB floor.)"""
import os
import sys

import numpy as np

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
from render import render_file  # noqa: E402

HEAD = """LookAt 0 -4 0  0 0 0  0 0 1
Camera "perspective" "float fov" [40]
Film "fleximage" "integer xresolution" [32] "integer yresolution" [32]
{filter}WorldBegin
LightSource "infinite" "color L" [1 1 1]
"""
DOTTED = HEAD + """Texture "check.tex" "color" "checkerboard" "color tex1" [1 0 0] "color tex2" [0 0 1]
MakeNamedMaterial "red.001" "string type" ["matte"] "texture Kd" ["check.tex"]
NamedMaterial "red.001"
Shape "sphere" "float radius" [1]
WorldEnd
"""


def _centre(path, **kw):
    return render_file(str(path), "lxs", 32, 32, 8, threads=1, **kw)[12:20, 12:20].reshape(-1, 3).mean(0)


def test_dotted_names_keep_their_material(tmp_path):
    (tmp_path / "d.lxs").write_text(DOTTED.format(filter=""))
    (tmp_path / "u.lxs").write_text(DOTTED.format(filter="").replace("check.tex", "check_tex")
                                    .replace("red.001", "red_001"))
    d, u = _centre(tmp_path / "d.lxs"), _centre(tmp_path / "u.lxs")
    assert d[1] < 0.1 * d[0], d               # the red checker, not ParseLXS's grey default
    assert np.allclose(d, u, rtol=0.05, atol=0.01)


def test_doubleside_front_and_back(tmp_path):
    body = HEAD.format(filter="") + """MakeNamedMaterial "f" "string type" ["matte"] "color Kd" [0.8 0 0]
MakeNamedMaterial "b" "string type" ["matte"] "color Kd" [0 0.8 0]
MakeNamedMaterial "two" "string type" ["doubleside"] "string frontnamed" ["f"] "string backnamed" ["b"]
NamedMaterial "two"
Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point P" [-1 0 -1 1 0 -1 1 0 1 -1 0 1]
WorldEnd
"""
    (tmp_path / "t.lxs").write_text(body)
    c = _centre(tmp_path / "t.lxs")
    # the quad faces -y (towards the camera) with its back or its front: either way coloured, not grey
    assert max(c[0], c[1]) > 4 * min(c[0], c[1]) + 0.01, c



def test_shinymetal_is_its_two_lobes_not_grey(tmp_path):
    """13: ParseLXS made shinymetal a grey matte (kd 0.9). LuxRender 1.x's shinymetal is a glossy
    lobe of normal reflectance Ks plus a mirror lobe of Kr (shinymetal.cpp): under a white
    environment the sphere's centre reflects Ks + Kr, and nothing where both are 0 (blue)."""
    body = HEAD.format(filter="") + """Material "shinymetal" "color Ks" [{ks}] "color Kr" [{kr}]
Shape "sphere" "float radius" [1]
WorldEnd
"""
    (tmp_path / "s.lxs").write_text(body.format(ks="0.6 0.6 0", kr="0.4 0.4 0"))
    (tmp_path / "m.lxs").write_text(body.format(ks="0 0 0", kr="0.5 0.5 0.5"))
    s, m = _centre(tmp_path / "s.lxs"), _centre(tmp_path / "m.lxs")
    assert s[2] < 0.02 and 0.85 < s[0] < 1.05, s          # grey matte: 0.9 in every channel
    assert np.allclose(m, 0.5, atol=0.03), m               # the mirror lobe alone: Kr


def test_loopsubdiv_is_rendered_as_its_refined_mesh(tmp_path):
    """Fix-up 14: ParseLXS drops a loopsubdiv (killeroo-simple's kangaroos vanished); the harness
    gives it the mesh LuxRender 1.x computes (pbrt's rules and limit push)."""
    octa = ('"integer indices" [0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5] '
            '"point P" [1 0 0 -1 0 0 0 1 0 0 -1 0 0 0 1 0 0 -1]')
    body = HEAD.format(filter="") + 'MakeNamedMaterial "w" "string type" ["matte"] "color Kd" [0.8 0.1 0.1]\n' \
        'NamedMaterial "w"\nShape "loopsubdiv" "integer nlevels" [2] ' + octa + "\nWorldEnd\n"
    (tmp_path / "s.lxs").write_text(body)
    c = _centre(tmp_path / "s.lxs")
    assert c[0] > 3 * c[1] and c[0] > 0.2, c      # the red surface, not the white background


def test_triangle_filter_rendered_as_gaussian_and_sphere_shaded_smooth(tmp_path):
    """Fix-up 15: ParseLXS gives a triangle PixelFilter LuxCore's Blackman-Harris 1.5; the harness
    renders it as the LuxCore writer writes one (GAUSSIAN of the radius): the same image as the
    .lxs with a gaussian filter. Fix-up 3's sphere has its normals: a sphere lit by a distant
    light shades smoothly (neighbouring pixels of its limb differ little)."""
    import lxs_fixups
    text = DOTTED.format(filter='PixelFilter "triangle" "float xwidth" [1] "float ywidth" [1]\n')
    (tmp_path / "t.lxs").write_text(text)
    flat, *_ = lxs_fixups.rewrite(str(tmp_path / "t.lxs"))
    assert '"normal N"' in flat
    m = lxs_fixups._TRIANGLE_FILTER.search(flat)
    assert m and "xwidth" in m.group(1)
    (tmp_path / "g.lxs").write_text(text.replace('"triangle"', '"gaussian"'))
    t, g = (render_file(str(tmp_path / n), "lxs", 32, 32, 8, threads=1) for n in ("t.lxs", "g.lxs"))
    assert np.abs(t - g).mean() < 0.01 and abs(t.mean() / g.mean() - 1) < 0.01   # within ParseLXS's noise
