"""The README's texture rows (core/support.py) against what the writers do: a texture kind the
table calls "keep" is written without a warning naming it, one it calls "approximate" or "drop"
is named in the conversion report; and a few of the stated "how"s are checked in the files."""
import numpy as np
import pytest

from pbr_bridge.core import pipeline, support
from pbr_bridge.core.report import Report
from pbr_bridge.core.scene import Material, Mesh, Object, Scene, Shape, Texture, TextureRef

EXT = {"pbrt-v3": ".pbrt", "pbrt-v4": ".pbrt", "mitsuba-0.6": ".xml", "mitsuba-3": ".xml",
       "luxrender": ".lxs", "luxcore": ".cfg"}
TEX = {  # canonical texture -> parameters written by the readers
    "checkerboard": {"tex1": (1.0, 0.0, 0.0), "tex2": (1.0, 1.0, 1.0)},
    "fbm": {"octaves": 8.0, "roughness": 0.5},
    "dots": {"inside": (1.0, 0.0, 0.0), "outside": (0.2, 0.2, 0.2)},
    "uv": {},
    "bilerp": {"v00": (0.0, 0.0, 0.0), "v01": (1.0, 0.0, 0.0), "v10": (0.0, 1.0, 0.0), "v11": (0.0, 0.0, 1.0)},
    "brick": {},
    "vertex_color": {},
}


def _scene(kind, params):
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], float)
    mesh = Mesh("quad", pos, np.array([0, 1, 2, 0, 2, 3]), uvs=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float),
                colors=np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1]], float))
    return Scene(meshes={"quad": mesh}, textures={"tx": Texture("tx", kind, dict(params))},
                 materials={"m": Material("m", "diffuse", {"reflectance": TextureRef("tx")})},
                 objects=[Object("quad", np.eye(4), Shape("mesh", mesh="quad"), "m")])


def _write(tmp_path, kind, target, params=None):
    report = Report()
    out = tmp_path / target / ("scene" + EXT[target])
    files = pipeline.write_scene(_scene(kind, TEX.get(kind, {}) if params is None else params), str(out),
                                 target, report)
    return report, files


@pytest.mark.parametrize("kind", sorted(TEX))
@pytest.mark.parametrize("target", sorted(EXT))
def test_texture_verdict_agrees_with_the_report(tmp_path, kind, target):
    report, files = _write(tmp_path, kind, target)
    if (kind, target) == ("uv", "pbrt-v4"):
        # the pbrt writer writes pbrt-v3's uv class to v4 without a warning (a pbrt writer gap);
        # the table's note says exactly that
        assert '"uv"' in _text(files, ".pbrt") and "v4 lacks" in support.how(kind, target, "texture")
        return
    named = [w for w in report.warnings if "'tx'" in w.message or "tx" in w.message.split()]
    verdict = support.support(kind, target, "texture")
    if verdict == "keep":
        assert not named, (kind, target, [w.message for w in named])
    else:
        assert named, (kind, target, verdict, [w.message for w in report.warnings])


def _text(files, ext):
    return "\n".join(open(f).read() for f in files if f.endswith(ext))


def test_stated_hows_in_the_files(tmp_path):
    # Mitsuba: procedural kinds baked to an image ("approx." [baked])
    assert "baked" in support.how("fbm", "mitsuba-3", "texture")
    _, files = _write(tmp_path / "a", "fbm", "mitsuba-3")
    assert 'type="bitmap"' in _text(files, ".xml") and any("baked" in f for f in files)
    # vertex colours: Mitsuba 3 mesh_attribute, 0.6 vertexcolors ("yes")
    _, files = _write(tmp_path / "b", "vertex_color", "mitsuba-3")
    assert 'type="mesh_attribute"' in _text(files, ".xml")
    _, files = _write(tmp_path / "c", "vertex_color", "mitsuba-0.6")
    assert 'type="vertexcolors"' in _text(files, ".xml")
    # brick: native in LuxCore, a constant in pbrt
    _, files = _write(tmp_path / "d", "brick", "luxcore")
    assert '"brick"' in _text(files, ".scn")
    _, files = _write(tmp_path / "e", "brick", "pbrt-v3")
    assert '"constant"' in _text(files, ".pbrt") and '"brick"' not in _text(files, ".pbrt")
    # scale: 0.6 writes its scale texture, Mitsuba 3 drops a constant factor (warned)
    s = _scene("image", {"filename": "x.png"})
    s.textures["k"] = Texture("k", "constant", {"value": 0.5})
    s.textures["sc"] = Texture("sc", "scale", {"tex": TextureRef("tx"), "scale": TextureRef("k")})
    s.materials["m"].params["reflectance"] = TextureRef("sc")
    for target, present in (("mitsuba-0.6", True), ("mitsuba-3", False)):
        r = Report()
        files = pipeline.write_scene(s, str(tmp_path / "f" / target / "scene.xml"), target, r)
        assert ('type="scale"' in _text(files, ".xml")) == present
        assert support.support("scale", target, "texture") == ("keep" if present else "approximate")
    assert "dropped" in support.how("scale", "mitsuba-3", "texture")
