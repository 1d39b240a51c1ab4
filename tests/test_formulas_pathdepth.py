"""core.formulas.pathdepth: bounce counts <-> canonical max_depth, unbounded included."""
import pytest

from pbr_bridge.core import pipeline
from pbr_bridge.core import scene as cs
from pbr_bridge.core.formulas import pathdepth
from pbr_bridge.core.report import Report


def test_round_trip_and_unbounded():
    for b in range(0, 50):
        assert pathdepth.max_depth_to_bounces(pathdepth.bounces_to_max_depth(b)) == b
    assert pathdepth.max_depth_to_bounces(0) == 0            # nothing below emitters-only
    assert pathdepth.max_depth_to_bounces(-1) == pathdepth.UNBOUNDED_BOUNCES > 100


@pytest.mark.parametrize("target,ext,needle", [("pbrt-v3", "pbrt", '"integer maxdepth" [ 1024 ]'),
                                               ("luxcore", "cfg", "path.pathdepth.total = 1024"),
                                               ("luxrender", "lxs", '"integer maxdepth" [1024]')])
def test_unbounded_depth_is_written_as_the_cap_with_a_warning(tmp_path, target, ext, needle):
    """Mitsuba's max_depth -1 must not become 0 bounces (matpreview -> pbrt-v3 rendered black)."""
    s = cs.Scene(source_format="mitsuba-3")
    s.render = cs.RenderSettings(width=8, height=8, integrator="path", max_depth=-1)
    r = Report()
    files = pipeline.write_scene(s, str(tmp_path / f"x.{ext}"), target, r)
    text = "".join(open(f).read() for f in files if f.endswith((".pbrt", ".cfg", ".lxs")))
    assert needle.replace(" ", "") in text.replace(" ", "")
    assert any("unbounded path depth" in w.message for w in r.warnings)


def test_luxcore_depth_counts_path_vertices():
    """LuxCore depth d is the canonical max_depth d (its last vertex samples no light; measured on
    luxcore cornell against pbrt and Cycles); 1 renders about direct lighting (x0.96), read as 2."""
    assert [pathdepth.lux_depth_to_max_depth(d) for d in (1, 2, 3, 6)] == [2, 2, 3, 6]
    assert [pathdepth.max_depth_to_lux_depth(m) for m in (0, 1, 2, 6)] == [1, 1, 2, 6]
    assert pathdepth.max_depth_to_lux_depth(-1) == pathdepth.UNBOUNDED_BOUNCES
    for d in range(2, 40):
        assert pathdepth.max_depth_to_lux_depth(pathdepth.lux_depth_to_max_depth(d)) == d
