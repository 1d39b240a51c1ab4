"""LuxRender 1.x reader and writer: every .lxs of ../shared/scenes, includes, mapping, round trip."""
import glob
import os

import numpy as np
import pytest

from conftest import SCENES, scene_path
from pbr_bridge.core.dump import dump_scene
from pbr_bridge.core.formulas import frames, roughness
from pbr_bridge.core.report import WARNING_CODES, ConversionError, Report
from pbr_bridge.exporters.luxrender import writer
from pbr_bridge.importers.luxrender import reader

ALL = sorted(os.path.relpath(p, SCENES) for p in glob.glob(os.path.join(SCENES, "lux1-*", "**", "*.lxs"),
                                                            recursive=True))
#: files of the snapshot whose data is missing (MISSING_FROM_SNAPSHOT.txt): a located, clear error
EXPECTED_ERRORS = {
    "lux1-core_regression_tests/luxrender-1.x/tests/generic/luxball4/default.lxs": "default-geom.lxo",
    "lux1-handwritten-examples/luxrender-1.x/material-examples.lxs": "luxball3-outer.ply",
}
READABLE = [p for p in ALL if p not in EXPECTED_ERRORS]


def read(path, **options):
    r = Report()
    return reader.read(path, r, options), r


def test_the_snapshot_has_the_lux_scenes():
    assert len(ALL) >= 20


@pytest.mark.parametrize("rel", ALL)
def test_every_lxs_reads_with_named_warnings_or_a_located_missing_file_error(rel):
    if rel in EXPECTED_ERRORS:
        with pytest.raises(ConversionError) as e:
            read(scene_path(rel))
        assert EXPECTED_ERRORS[rel] in str(e.value) and ":" in str(e.value).split(": error:")[0]
        return
    scene, report = read(scene_path(rel))
    assert scene.objects and scene.camera is not None
    assert all(w.code in WARNING_CODES for w in report.warnings)


@pytest.mark.parametrize("rel", sorted(EXPECTED_ERRORS))
def test_files_missing_from_the_snapshot_are_skipped_when_asked(rel):
    """skip_missing (cli --skip-missing): the missing Include or PLY is a located warning naming
    it, and the rest of the scene is read."""
    scene, report = read(scene_path(rel), skip_missing=True)
    named = [w for w in report.warnings if w.code == "missing-file" and EXPECTED_ERRORS[rel] in w.message]
    assert named and all(w.location is not None and w.location.line > 0 for w in named)
    assert scene.camera is not None


@pytest.mark.parametrize("rel", READABLE)
def test_lxs_read_write_read_gives_the_same_dump(rel, tmp_path):
    s1, _ = read(scene_path(rel))
    files = writer.write(s1, str(tmp_path / "out.lxs"), Report(), {})
    assert all(os.path.dirname(f).startswith(str(tmp_path)) for f in files)
    s2, _ = read(str(tmp_path / "out.lxs"))
    assert dump_scene(s1) == dump_scene(s2)


def test_inline_meshes_and_split_includes_round_trip(tmp_path):
    s1, _ = read(scene_path("lux1-uvmaptest", "luxrender-1.x", "uvmaptest.lxs"))
    files = writer.write(s1, str(tmp_path / "u.lxs"), Report(), {"mesh_format": "inline", "split_includes": True})
    assert {os.path.basename(f) for f in files} == {"u.lxs", "u-mat.lxm", "u-geom.lxo"}
    assert '"integer indices"' in (tmp_path / "u-geom.lxo").read_text()
    s2, _ = read(str(tmp_path / "u.lxs"))
    assert dump_scene(s1) == dump_scene(s2)


def test_include_and_mesh_paths_resolve_from_the_main_file_folder(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "main.lxs").write_text(
        'LookAt 0 -5 1 0 0 0 0 0 1\nCamera "perspective" "float fov" [30]\nWorldBegin\n'
        'Include "sub/a.lxo"\nWorldEnd\n')
    # a.lxo lives in sub/ but names b.lxo relative to the main folder, as LuxRender reads it
    (tmp_path / "sub" / "a.lxo").write_text('Include "b.lxo"\n')
    (tmp_path / "b.lxo").write_text('AttributeBegin\nShape "trianglemesh" "integer indices" [0 1 2] '
                                    '"point P" [0 0 0 1 0 0 0 1 0]\nAttributeEnd\n')
    (tmp_path / "sub" / "b.lxo").write_text("this would be a syntax error")
    s, _ = read(str(tmp_path / "main.lxs"))
    assert len(s.objects) == 1 and s.meshes[s.objects[0].shape.mesh].triangle_count() == 1


def test_fullcornell_materials_frames_and_image_v_flip():
    s, r = read(scene_path("lux1-mandatory", "luxrender-1.x", "fullcornell-path.lxs"))
    assert s.render.width == 600 and s.render.max_depth == 7      # maxdepth 7, LuxCore's count (ParseLXS)
    assert s.world.kind == "sun_sky" and s.world.scale == 0.5
    assert np.allclose(s.world.params["sun_direction"],
                       frames.point_to_blender((-0.102797, 0.187277, 0.976914), "luxrender"))
    # LuxRender scenes are Z-up (W = I): the sun above the horizon stays above it in Blender
    assert s.world.params["sun_direction"][2] > 0.9
    img = s.textures["Kd-map-pngdiffuse"]
    # LuxBlend's vscale -1 undoes LuxRender's reversed image v: canonical identity (+1 period)
    assert img.mapping["vscale"] == 1.0 and img.mapping["uscale"] == 1.0
    kinds = {m.kind for m in s.materials.values()}
    assert {"diffuse", "conductor", "dielectric", "bump"} <= kinds
    assert sum(o.emission is not None for o in s.objects) == 1


def test_metal_presets_and_roughness_conventions(tmp_path):
    (tmp_path / "m.lxs").write_text(
        'LookAt 0 -5 1 0 0 0 0 0 1\nCamera "perspective"\nWorldBegin\n'
        'MakeNamedMaterial "g" "string type" ["metal"] "string name" ["gold"] "float uroughness" [0.01] '
        '"float vroughness" [0.01]\n'
        'MakeNamedMaterial "s" "string type" ["glossy"] "color Kd" [0.2 0.3 0.4] "float uroughness" [0.2]\n'
        'NamedMaterial "g"\nShape "sphere" "float radius" [1]\n'
        'NamedMaterial "s"\nShape "disk" "float radius" [2]\nWorldEnd\n')
    s, r = read(str(tmp_path / "m.lxs"))
    g, gl = s.materials["g"].params, s.materials["s"].params
    assert g["preset"] == "Au" and g["distribution"] == "beckmann"
    assert g["alpha_u"] == pytest.approx(roughness.luxrender_metal_roughness_to_alpha(0.01))
    assert gl["alpha_u"] == 0.2 and gl["alpha_v"] == 0.1 and gl["distribution"] == "ggx"
    assert {o.shape.kind for o in s.objects} == {"sphere", "disk"}
    writer.write(s, str(tmp_path / "o.lxs"), Report(), {})
    text = (tmp_path / "o.lxs").read_text()
    assert '"string name" ["gold"]' in text and '"float uroughness" [0.01' in text
    s2, _ = read(str(tmp_path / "o.lxs"))
    assert dump_scene(s2) == dump_scene(s)


def test_bad_input_is_located(tmp_path):
    (tmp_path / "bad.lxs").write_text('WorldBegin\nShape "trianglemesh" "integer indices" [0 1 5] '
                                      '"point P" [0 0 0 1 0 0 0 1 0]\nWorldEnd\n')
    with pytest.raises(ConversionError) as e:
        read(str(tmp_path / "bad.lxs"))
    assert "bad.lxs:2:1" in str(e.value) and "out of range" in str(e.value)
    (tmp_path / "bad2.lxs").write_text('Translate 1 2\n')
    with pytest.raises(ConversionError) as e:
        read(str(tmp_path / "bad2.lxs"))
    assert "bad2.lxs:1:1" in str(e.value)


def test_unknown_material_is_kept_for_luxrender(tmp_path):
    s, r = read(scene_path("lux1-old_scenes-allmaterials", "luxrender-1.x", "allmaterials.lxs"))
    kept = {m.source.type for m in s.materials.values() if m.kind == "passthrough"}
    assert "carpaint" in kept
    assert any(w.code == "unsupported-plugin" and "carpaint" in w.message for w in r.warnings)
    writer.write(s, str(tmp_path / "a.lxs"), Report(), {})
    assert '"string type" ["carpaint"]' in (tmp_path / "a.lxs").read_text()


def test_stlmesh_binary_and_ascii(tmp_path):
    import struct
    tri = [(0, 0, 1), (0, 0, 0), (1, 0, 0), (0, 1, 0)]
    with open(tmp_path / "b.stl", "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", 1) + struct.pack("<12fH", *[c for v in tri for c in v], 0))
    (tmp_path / "a.stl").write_text("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 2 0 0\n"
                                    "vertex 0 2 0\nendloop\nendfacet\nendsolid x\n")
    (tmp_path / "s.lxs").write_text('WorldBegin\nShape "stlmesh" "string filename" ["b.stl"]\n'
                                    'Shape "stlmesh" "string filename" ["a.stl"]\nWorldEnd\n')
    s, _ = read(str(tmp_path / "s.lxs"))
    meshes = [s.meshes[o.shape.mesh] for o in s.objects]
    assert [m.triangle_count() for m in meshes] == [1, 1]
    assert meshes[0].positions[1].tolist() == [1, 0, 0] and meshes[1].positions[2].tolist() == [0, 2, 0]
