"""The Mitsuba reader after its speed pass (one expat pass, tuple nodes, locations made on use):
bad input is still located at the element (line and column), warnings too."""
import pytest

from pbr_bridge.core.report import ConversionError, Report
from pbr_bridge.importers.mitsuba import reader

#: a property (third line, column 3 / a transform step at column 30) and the message expected
BAD = [
    ('<float name="fov" value="abc"/>', 3, "bad number list in fov"),
    ('<rgb name="x" value="1 2"/>', 3, "rgb needs 1 or 3 numbers"),
    ('<transform name="to_world"><rotate x="1" angle="q"/></transform>', 30, "bad number list in angle"),
    ('<transform name="to_world"><lookat origin="0 0 0" target="0 0 0"/></transform>', 30, "identical eye"),
    ('<transform name="to_world"><shear value="1"/></transform>', 30, "unknown transform element"),
    ('<integer name="i" value="1.5"/>', 3, "integer value expected"),
    ('<boolean name="b" value="maybe"/>', 3, "boolean value expected"),
    ('<float name="f"/>', 3, "has no value"),
    ('<foo name="x"/>', 3, "unknown element <foo> inside <sensor>"),
    ('<point name="p" value="1 2"/>', 3, "value needs 1 or 3 numbers"),
    ('<srgb name="c" value="#12"/>', 3, "bad hex colour"),
    ('<spectrum name="s" filename="nowhere.spd"/>', 3, "not found"),
]


def scene(tmp_path, inner):
    p = tmp_path / "s.xml"
    p.write_text(f'<scene version="3.0.0">\n <sensor type="perspective">\n  {inner}\n </sensor>\n</scene>\n')
    return str(p)


@pytest.mark.parametrize("inner,column,message", BAD, ids=[b[2] for b in BAD])
def test_bad_property_is_located(tmp_path, inner, column, message):
    path = scene(tmp_path, inner)
    with pytest.raises(ConversionError) as e:
        reader.read(path, Report(), {})
    assert message in e.value.message
    assert (e.value.location.path, e.value.location.line, e.value.location.column) == (path, 3, column)


def test_warnings_and_records_are_located(tmp_path):
    path = scene(tmp_path, '<transform name="to_world"><lookat origin="0 0 0" target="0 1 0" up="0 1 0"/>'
                           '</transform><float name="not_a_parameter" value="1"/>')
    r = Report()
    s = reader.read(path, r, {})
    where = {w.code: (w.location.line, w.location.column) for w in r.warnings}
    assert where["degenerate-frame"] == (3, 30)         # at the lookat step
    assert where["unsupported-parameter"] == (2, 2)     # at the object that ignores it
    loc = s.camera.source.location
    assert (loc.path, loc.line, loc.column) == (path, 2, 2)


def test_include_errors_are_located_in_the_included_file(tmp_path):
    (tmp_path / "part.xml").write_text('<scene version="3.0.0">\n\n <bsdf type="diffuse">\n'
                                       '  <rgb name="reflectance" value="x"/>\n </bsdf>\n</scene>\n')
    (tmp_path / "main.xml").write_text('<scene version="3.0.0">\n <include filename="part.xml"/>\n</scene>\n')
    with pytest.raises(ConversionError) as e:
        reader.read(str(tmp_path / "main.xml"), Report(), {})
    loc = e.value.location
    assert loc.path.endswith("part.xml") and (loc.line, loc.column) == (4, 3)
