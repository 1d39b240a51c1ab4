"""pbrt-v3 plastic for the Lux targets (bench rows killeroo-simple -> luxrender 27.78 -> 28.78 dB
aligned, -> luxcore 27.71 -> 28.68, against the same rs_pbrt reference; LuxCore's own noise
predicts 28.8).

pbrt-v3's plastic adds a Lambert lobe and a Trowbridge-Reitz lobe whose Fresnel is
``FresnelDielectric(1.5, 1)`` (pbrt-v3 issue #210, kept): seen from the normals' side it totally
reflects past a half-angle of 41.8 deg.  As LuxCore glossy2 (a coating, no total reflection) the
killeroos rendered 0.55-0.9x blockwise; the writers now write LuxCore/LuxRender ``mix`` of a matte
and a metal2 of n = 1/1.5, k = 0 (formulas.fresnel.pbrt3_additive_as_mix)."""
import os
import re
import sys

import numpy as np

from conftest import ROOT
from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import fresnel
from pbr_bridge.core.report import Report

sys.path.insert(0, os.path.join(ROOT, "bench"))
from render import render_file  # noqa: E402

SCENE = """LookAt 0 -6 2.2  0 0 0  0 0 1
Camera "perspective" "float fov" [30]
Film "image" "integer xresolution" [32] "integer yresolution" [32] "string filename" "p.exr"
Sampler "halton" "integer pixelsamples" [64]
Integrator "path" "integer maxdepth" [5]
WorldBegin
AttributeBegin
Material "matte" "color Kd" [0 0 0]
Translate 0 6 2.2
AreaLightSource "diffuse" "rgb L" [20 20 20]
Shape "sphere" "float radius" [1.5]
AttributeEnd
Material "MAT" "rgb Kd" [0.2 0.2 0.2] "rgb Ks" [0.6 0.6 0.6] "float roughness" [0.05]
Shape "trianglemesh" "point P" [-3 -3 0  3 -3 0  3 3 0  -3 3 0] "integer indices" [0 1 2 0 2 3]
WorldEnd
"""


def test_k0_conductor_is_the_dielectric_fresnel_with_total_reflection():
    cos = np.linspace(0.0, 1.0, 201)
    for n in (1 / 1.5, 1.5):
        assert np.allclose(fresnel.conductor_reflectance(cos, n, 0.0), fresnel.dielectric_reflectance(cos, n),
                           atol=1e-9)
    crit = np.sqrt(1 - (1 / 1.5) ** 2)                   # cos of 41.8 deg
    assert np.all(fresnel.conductor_reflectance(cos[cos < crit - 1e-6], 1 / 1.5, 0.0) > 1 - 1e-9)


def test_additive_mix_parameters():
    a, kd, n, exact = fresnel.pbrt3_additive_as_mix((0.4, 0.2, 0.2), (0.5, 0.5, 0.5))
    assert (a, n, exact) == (0.5, 1 / 1.5, True) and np.allclose(kd, (0.8, 0.4, 0.4))
    assert fresnel.pbrt3_additive_as_mix(0.3, 0.3, 1.7, swapped=False)[2] == 1.7        # uber: 1 -> eta
    a, kd, _, exact = fresnel.pbrt3_additive_as_mix((0.9, 0.9, 0.9), (0.4, 0.2, 0.2))
    assert a == 0.4 and not exact and max(kd) == 1.0


def _convert(tmp_path, mtype="plastic"):
    src = tmp_path / "p.pbrt"
    src.write_text(SCENE.replace("MAT", mtype))
    scene = pipeline.read_file(str(src), Report())
    outs, reps = {}, {}
    for target, ext in (("luxcore", ".cfg"), ("luxrender", ".lxs")):
        reps[target] = Report()
        outs[target] = tmp_path / target / ("p" + ext)
        pipeline.write_scene(scene, str(outs[target]), target, reps[target])
    return src, outs, reps


def test_written_as_matte_plus_k0_metal2(tmp_path):
    _, outs, reps = _convert(tmp_path)
    for rep in reps.values():
        assert any("mix of matte and metal2" in w.message for w in rep.warnings)
    scn = (tmp_path / "luxcore" / "p.scn").read_text()
    assert re.search(r'\.type = "mix"', scn) and re.search(r'\.amount = 0\.6\b', scn)
    assert re.search(r'_specular\.n = 0\.66666', scn) and re.search(r'_specular\.k = 0 0 0', scn)
    assert re.search(r'_lambert\.kd = 0\.5 0\.5 0\.5', scn)
    lxs = outs["luxrender"].read_text()
    assert '"string type" ["mix"]' in lxs and '"luxpop"' in lxs and '"float amount" [0.6]' in lxs
    nk = next((tmp_path / "luxrender" / "p-nk").iterdir()).read_text()
    assert "0.66666667 0.00000000" in nk


def test_glossy_reflection_matches_rs_pbrt(tmp_path):
    """The plane seen at grazing angles (rows below the light): rs_pbrt's plastic reflects the
    light totally there (its uber, the unswapped Fresnel, renders about 0.2x)."""
    src, outs, _ = _convert(tmp_path)
    kw = dict(width=32, height=32, spp=64, threads=1)
    ref = render_file(str(src), "rs_pbrt", **kw)[12:31].mean()
    for target, renderer in (("luxcore", "luxcore"), ("luxrender", "lxs")):
        img = render_file(str(outs[target]), renderer, **kw)[13:32].mean()     # LuxCore: one row lower
        assert 0.93 < img / ref < 1.07, (target, img / ref)


def test_uber_of_index_1_is_its_matte(tmp_path):
    """caustic-glass's uber (index 1: F = 0, no specular lobe) is the Lambert lobe alone."""
    src = tmp_path / "u.pbrt"
    src.write_text(SCENE.replace('"MAT" "rgb Kd" [0.2 0.2 0.2]', '"uber" "float index" [1] "rgb Kd" [0.64 0.64 0.64]'))
    scene = pipeline.read_file(str(src), Report())
    pipeline.write_scene(scene, str(tmp_path / "lc" / "u.cfg"), "luxcore", Report())
    pipeline.write_scene(scene, str(tmp_path / "lr" / "u.lxs"), "luxrender", Report())
    scn = (tmp_path / "lc" / "u.scn").read_text()
    assert re.search(r'materials\.uber\.type = "matte"', scn) and "0.64 0.64 0.64" in scn and "metal2" not in scn
    assert re.search(r'MakeNamedMaterial "uber" "string type" \["matte"\] "color Kd" \[0.64 0.64 0.64\]',
                     (tmp_path / "lr" / "u.lxs").read_text())
