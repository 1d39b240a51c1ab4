"""Lux readers' fidelity: glossy2 / glossy ks as the coat's F0, metal2 roughness convention."""
import os

import numpy as np
import pytest

from conftest import quad_ply, scene_path
from pbr_bridge.core.formulas import fresnel
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.luxcore import writer as lc_writer
from pbr_bridge.exporters.luxrender import writer as lx_writer
from pbr_bridge.importers.luxcore import reader as lc_reader
from pbr_bridge.importers.luxrender import reader as lx_reader

GLOSSY2_SCN = """\
scene.camera.lookat.orig = 0 -5 1
scene.camera.lookat.target = 0 0 0
scene.textures.ksgreen.type = constfloat3
scene.textures.ksgreen.value = 0 0.5 0
scene.materials.coat_f0.type = glossy2
scene.materials.coat_f0.kd = 0.5 0 0
scene.materials.coat_f0.ks = 0.5 0.5 0.5
scene.materials.coat_default.type = glossy2
scene.materials.coat_index.type = glossy2
scene.materials.coat_index.ks = 0.8 0.8 0.8
scene.materials.coat_index.index = 1.5
scene.materials.coat_green.type = glossy2
scene.materials.coat_green.ks = 0 0.5 0
scene.materials.coat_tex.type = glossy2
scene.materials.coat_tex.ks = ksgreen
scene.shapes.quad.type = mesh
scene.shapes.quad.ply = quad.ply
scene.objects.a.shape = quad
scene.objects.a.material = coat_f0
scene.objects.b.shape = quad
scene.objects.b.material = coat_default
scene.objects.c.shape = quad
scene.objects.c.material = coat_index
scene.objects.d.shape = quad
scene.objects.d.material = coat_green
scene.objects.e.shape = quad
scene.objects.e.material = coat_tex
"""


QUAD_PLY = quad_ply(1, "xy")


def _write_scene(tmp_path):
    d = str(tmp_path)
    with open(os.path.join(d, "quad.ply"), "w") as f:
        f.write(QUAD_PLY)
    scn = os.path.join(d, "s.scn")
    with open(scn, "w") as f:
        f.write(GLOSSY2_SCN)
    return scn


def _read_text(path):
    with open(path) as f:
        return f.read()


def _material_lines(text, name):
    return sorted(line for line in text.splitlines() if line.startswith(f"scene.materials.{name}."))


def test_schlick_coat_from_f0():
    ior, tint, spread = fresnel.schlick_coat_from_f0(0.5)
    assert ior == pytest.approx((1 + np.sqrt(0.5)) / (1 - np.sqrt(0.5))) and tint is None and spread == 0
    assert fresnel.dielectric_r0(ior) == pytest.approx(0.5)
    ior, tint, spread = fresnel.schlick_coat_from_f0((0.0, 0.5, 0.25))
    assert tint == pytest.approx((0.0, 1.0, 0.5)) and spread == pytest.approx(0.5)
    assert np.asarray(tint) * fresnel.dielectric_r0(ior) == pytest.approx((0.0, 0.5, 0.25))
    assert fresnel.schlick_coat_from_f0(0.0)[0] == 1.0


def test_luxcore_glossy2_ks_is_the_coat_f0_and_round_trips(tmp_path):
    scn = _write_scene(tmp_path)
    report = Report()
    s = lc_reader.read(scn, report, {})
    m = {n: s.materials[n].params for n in ("coat_f0", "coat_default", "coat_index", "coat_green", "coat_tex")}
    assert fresnel.dielectric_r0(m["coat_f0"]["int_ior"]) == pytest.approx(0.5)
    assert "specular_reflectance" not in m["coat_f0"]
    assert fresnel.dielectric_r0(m["coat_default"]["int_ior"]) == pytest.approx(0.5)     # ks default 0.5
    assert m["coat_index"]["int_ior"] == 1.5 and m["coat_index"]["specular_reflectance"] == (0.8, 0.8, 0.8)
    assert m["coat_green"]["specular_reflectance"] == pytest.approx((0.0, 1.0, 0.0))
    assert "int_ior" not in m["coat_tex"]                  # textured ks: the tint, warned
    assert any("coloured ks" in w.message for w in report.warnings)
    assert any("textured ks" in w.message for w in report.warnings)
    assert "ks" in s.materials["coat_f0"].source.params
    lc_writer.write(s, os.path.join(str(tmp_path), "out", "scene.cfg"), Report(), {})
    out = _read_text(os.path.join(str(tmp_path), "out", "scene.scn"))
    src = GLOSSY2_SCN
    for name in ("coat_f0", "coat_default", "coat_index", "coat_green"):
        got = [l.split(" = ")[0].split(".")[-1] + "=" + " ".join(l.split(" = ")[1].split())
               for l in _material_lines(out, name)]
        want = [l.split(" = ")[0].split(".")[-1] + "=" + " ".join(l.split(" = ")[1].split())
                for l in _material_lines(src, name)]
        gotd, wantd = dict(x.split("=", 1) for x in got), dict(x.split("=", 1) for x in want)
        for key in ("ks", "index"):
            assert (key in gotd) == (key in wantd), (name, key, got)
            if key in wantd:
                assert [float(v) for v in gotd[key].split()] == [float(v) for v in wantd[key].split()]


def test_luxcore_glossy2_edited_coat_is_written_from_the_canonical_ior(tmp_path):
    scn = _write_scene(tmp_path)
    s = lc_reader.read(scn, Report(), {})
    s.materials["coat_f0"].params["int_ior"] = 1.5          # edited: the record's ks no longer holds
    lc_writer.write(s, os.path.join(str(tmp_path), "out", "scene.cfg"), Report(), {})
    lines = _material_lines(_read_text(os.path.join(str(tmp_path), "out", "scene.scn")), "coat_f0")
    assert any(l.startswith("scene.materials.coat_f0.index = 1.5") for l in lines), lines


def test_luxrender_substrate_and_plastic_ks_as_the_coat_f0(tmp_path):
    s = lx_reader.read(scene_path("lux1-mandatory", "luxrender-1.x", "fullcornell-path.lxs"), Report(), {})
    floor = s.materials["material_21__base"]          # substrate Ks constant 0.010
    plastic = s.materials["material_2__base"]         # plastic Ks constant 0.112
    assert fresnel.dielectric_r0(floor.params["int_ior"]) == pytest.approx(0.010, rel=1e-6)
    assert fresnel.dielectric_r0(plastic.params["int_ior"]) == pytest.approx(0.112, rel=1e-6)
    assert "specular_reflectance" not in floor.params and "Ks" in floor.source.params
    files = lx_writer.write(s, os.path.join(str(tmp_path), "out.lxs"), Report(), {})
    text = "\n".join(_read_text(f) for f in files if f.endswith((".lxs", ".lxm", ".lxo")))
    stmt = next(l for l in text.splitlines() if l.startswith('MakeNamedMaterial "material_21__base"')
                or l.startswith('MakeNamedMaterial "material_21"'))
    assert '"index"' not in stmt and '"Ks-floor"' in stmt, stmt


PLANE_SCN = """scene.camera.type = "perspective"
scene.camera.lookat.orig = 0 0 2
scene.camera.lookat.target = 0 0 0
scene.camera.up = 0 1 0
scene.camera.fieldofview = 5
scene.lights.sky.type = "constantinfinite"
scene.lights.sky.color = 1 1 1
scene.materials.m.type = "glossy2"
scene.materials.m.kd = 0 0 0
scene.materials.m.ks = 0.5 0.5 0.5
scene.materials.m.uroughness = 0.1
scene.materials.m.vroughness = 0.1
scene.shapes.q.type = "inlinedmesh"
scene.shapes.q.vertices = -10 -10 0 10 -10 0 10 10 0 -10 10 0
scene.shapes.q.faces = 0 1 2 0 2 3
scene.objects.q.shape = "q"
scene.objects.q.material = "m"
"""


def test_glossy2_coat_renders_alike_in_luxcore_and_mitsuba(tmp_path):
    """A black-based glossy2 (ks 0.5, no index) seen head-on under a white sky reflects about
    its F0; its Mitsuba 3 export must too (as a tint on the IOR-1.49 coat it reflected ~0.03).
    Measured: LuxCore 0.482, the Mitsuba 3 export 0.495 (8 px, 64 spp)."""
    import sys
    from pbr_bridge.core import pipeline
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bench"))
    from render import render_file
    d = str(tmp_path)
    with open(os.path.join(d, "s.scn"), "w") as f:
        f.write(PLANE_SCN)
    with open(os.path.join(d, "s.cfg"), "w") as f:
        f.write('scene.file = "s.scn"\nfilm.width = 8\nfilm.height = 8\nrenderengine.type = "PATHCPU"\n'
                'path.pathdepth.total = 2\n')
    lux = render_file(os.path.join(d, "s.cfg"), "luxcore", 8, 8, spp=64, threads=1).mean()
    s = pipeline.read_file(os.path.join(d, "s.cfg"), Report())
    pipeline.write_scene(s, os.path.join(d, "m", "s.xml"), "mitsuba-3", Report())
    mts = render_file(os.path.join(d, "m", "s.xml"), "mitsuba", 8, 8, spp=64).mean()
    assert lux > 0.4, lux
    assert abs(mts / lux - 1.0) < 0.15, (mts, lux)
