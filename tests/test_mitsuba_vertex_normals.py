"""A Mitsuba mesh file without normals is shaded by Mitsuba with computed vertex normals (unless
``face_normals``); the canonical None means face-normal shading, so the Mitsuba reader stores the
normals Mitsuba computes (formulas.mesh.angle_weighted_vertex_normals), checked against mitsuba
3.9.1's own."""
import numpy as np

from conftest import scene_path
from pbr_bridge.core import pipeline
from pbr_bridge.core.formulas import mesh as meshf
from pbr_bridge.core.report import Report

BUNNY = ("mitsuba3-docs-scenes", "common", "meshes", "bunny_lowres.ply")


def test_angle_weighted_normals_are_mitsubas():
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    shape = mi.load_dict({"type": "ply", "filename": scene_path(*BUNNY)})
    p = mi.traverse(shape)
    v = np.array(p["vertex_positions"]).reshape(-1, 3)
    f = np.array(p["faces"]).reshape(-1, 3)
    want = np.array(p["vertex_normals"]).reshape(-1, 3)
    got = meshf.angle_weighted_vertex_normals(v, f)
    off = np.abs(got - want).max(axis=1) > 1e-5
    # the only differences: 6 vertices whose faces come in exact opposite pairs (zero-thickness
    # flaps): their sum cancels, and the direction left is rounding residue in both
    assert off.sum() <= 6
    area = meshf.vertex_normals(v, f)                # the other common rule differs
    assert np.abs(area - want).max() > 0.1


def test_reader_stores_them_unless_face_normals(tmp_path):
    for flag, has in (("", True), ('<boolean name="face_normals" value="true"/>', False)):
        xml = tmp_path / f"s{int(has)}.xml"
        xml.write_text(f'<scene version="3.0.0"><shape type="ply"><string name="filename" '
                       f'value="{scene_path(*BUNNY)}"/>{flag}</shape></scene>')
        s = pipeline.read_file(str(xml), Report())
        (m,) = s.meshes.values()
        assert (m.normals is not None) == has
        if has:
            assert np.allclose(np.linalg.norm(m.normals, axis=1), 1.0)
