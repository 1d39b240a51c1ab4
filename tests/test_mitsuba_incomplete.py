"""Mitsuba fragments and incomplete copies: the ``skip_missing`` reader option (issue 4).

Without it each file of EXPECTED_ERRORS stops with its located error (test_mitsuba_read.py);
with it every one imports and a located warning names the missing id, $parameter or file."""
import os
import subprocess
import sys

import pytest

from conftest import scene_path
from pbr_bridge.core.report import ConversionError, Report
from pbr_bridge.importers.mitsuba import reader
from test_mitsuba_read import EXPECTED_ERRORS, read

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.mark.parametrize("rel", sorted(EXPECTED_ERRORS))
def test_every_incomplete_file_imports_with_skip_missing(rel):
    path = scene_path(rel)
    with pytest.raises(ConversionError):
        read(path)
    scene, r = read(path, skip_missing=True)
    named = [w for w in r.warnings if EXPECTED_ERRORS[rel] in w.message]
    assert named, [w.message for w in r.warnings]
    for w in named:
        assert w.code in ("missing-definition", "missing-file")
        assert "skip_missing" in w.message and "fragment" in w.message
        assert w.location is not None and w.location.line > 0
    # something was read, or (a fragment of shapes whose meshes lie beside the including file)
    # every shape was skipped, each with its warning
    assert scene.objects or scene.camera or scene.materials or any(w.code == "missing-file" for w in r.warnings)


def test_unknown_ref_leaves_the_shape_without_a_material():
    scene, r = read(scene_path("mitsuba-cbox/mitsuba3/fragments/shapes.xml"), skip_missing=True,
                    search_paths=[scene_path("mitsuba-cbox/mitsuba3")])
    assert len(scene.objects) == 8 and all(o.material == "" for o in scene.objects)
    assert all(o.emission is None for o in scene.objects)       # the emitter was a <ref> too
    assert {w.message.split("'")[1] for w in r.warnings if w.code == "missing-definition"} == \
        {"light", "area-emitter", "white", "green", "red", "box"}


def test_undefined_parameter_unsets_only_its_property(tmp_path):
    p = tmp_path / "s.xml"
    p.write_text('<scene version="3.0.0">\n'
                 '  <sensor type="perspective">\n'
                 '    <float name="fov" value="$fov"/>\n'
                 '    <transform name="to_world"><translate x="1"/><rotate y="1" angle="$angle"/></transform>\n'
                 '    <sampler type="independent"><integer name="sample_count" value="8"/></sampler>\n'
                 '  </sensor>\n'
                 '  <integrator type="$integrator"/>\n'
                 '  <shape type="sphere"/>\n'
                 '</scene>\n')
    with pytest.raises(ConversionError) as e:
        reader.read(str(p), Report(), {})
    assert "$fov" in e.value.message and e.value.location.line == 3
    r = Report()
    scene = reader.read(str(p), r, {"skip_missing": True})
    msgs = {w.location.line: w.message for w in r.warnings if w.code == "missing-definition"}
    assert "$fov" in msgs[3] and "<float name='fov'> left unset" in msgs[3]
    assert "$angle" in msgs[4] and "<transform name='to_world'> left unset" in msgs[4]
    assert "$integrator" in msgs[7] and "<integrator type='$integrator'> dropped" in msgs[7]
    assert scene.camera.fov is None or scene.camera.fov != 0       # Mitsuba's default, not a $-string
    assert scene.render.spp == 8 and len(scene.objects) == 1
    assert not scene.render.integrator


def test_skip_missing_meshes_kept_as_before():
    _, r = read(scene_path("teapot/mitsuba-0.6_and_3/scene_v3.xml"), skip_missing_meshes=True)
    assert any(w.message.endswith("the shape was skipped (skip_missing_meshes)") for w in r.warnings)


def test_cli_skip_missing():
    rel = "mitsuba3-docs-scenes/docs/scenes/include/sampler_scene.xml"
    cmd = [sys.executable, os.path.join(ROOT, "cli.py"), "info", scene_path(rel)]
    bad = subprocess.run(cmd, capture_output=True, text=True)
    assert bad.returncode == 1 and "unknown id 'my_sampler'" in bad.stderr
    ok = subprocess.run(cmd + ["--skip-missing"], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert "missing-definition" in ok.stdout and "my_sampler" in ok.stdout
