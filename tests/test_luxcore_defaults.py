"""LuxCore defaults that differ from the canonical (pbrt) ones are stored explicitly by the
reader: a scene without a pixel filter renders in LuxCore with BLACKMANHARRIS of width 2 px
(measured with pyluxcore 2.11.2, see importers/luxcore/reader.py), so other targets get it too."""
from conftest import scene_path
from pbr_bridge.core.report import Report
from pbr_bridge.exporters.luxcore import writer as luxcore_writer
from pbr_bridge.exporters.luxrender import writer as lxs_writer
from pbr_bridge.importers.luxcore import reader


def _cfg(tmp_path, text):
    scn = tmp_path / "s.scn"
    scn.write_text('scene.camera.lookat.orig = 0 -5 1\nscene.camera.lookat.target = 0 0 0\n')
    cfg = tmp_path / "s.cfg"
    cfg.write_text('scene.file = "s.scn"\n' + text)
    return str(cfg)


def test_no_filter_means_luxcore_default_blackman_harris_2px():
    rep = Report()
    s = reader.read(scene_path("luxcore", "scenes", "simple", "simple.cfg"), rep, {})
    assert s.render.filter == "blackmanharris"
    assert s.render.filter_params == {"radius_x": 2.0, "radius_y": 2.0}
    assert any("LuxCore's default" in n and "filter" in n for n in rep.notes)


def test_a_filter_without_width_gets_luxcore_default_width(tmp_path):
    s = reader.read(_cfg(tmp_path, 'film.filter.type = "BOX"\n'), Report(), {})
    assert (s.render.filter, s.render.filter_params["radius_x"]) == ("box", 2.0)
    s = reader.read(_cfg(tmp_path, 'film.filter.type = "GAUSSIAN"\nfilm.filter.width = 1.25\n'), Report(), {})
    assert (s.render.filter, s.render.filter_params["radius_y"]) == ("gaussian", 1.25)
    s = reader.read(_cfg(tmp_path, 'film.filter.type = "NONE"\n'), Report(), {})
    assert (s.render.filter, s.render.filter_params) == ("none", {})


def test_written_back_explicitly_and_to_luxrender_as_gaussian(tmp_path):
    s = reader.read(scene_path("luxcore", "scenes", "simple", "simple.cfg"), Report(), {})
    luxcore_writer.write(s, str(tmp_path / "o.cfg"), Report(), {})
    cfg = (tmp_path / "o.cfg").read_text()
    assert 'film.filter.type = "BLACKMANHARRIS"' in cfg and "film.filter.width = 2" in cfg
    rep = Report()
    lxs_writer.write(s, str(tmp_path / "o.lxs"), rep, {})
    assert 'PixelFilter "gaussian" "float xwidth" [2] "float ywidth" [2]' in (tmp_path / "o.lxs").read_text()
    assert any("blackmanharris" in w.message for w in rep.warnings)


def test_diffuse_cap_below_total_depth_is_warned(tmp_path):
    rep = Report()
    reader.read(_cfg(tmp_path, "path.pathdepth.total = 8\n"), rep, {})
    w = [w.message for w in rep.warnings if w.code == "unsupported-parameter" and "caps" in w.message]
    assert w and "diffuse bounces at 4" in w[0] and "specular bounces at 6" in w[0]
    rep = Report()
    reader.read(_cfg(tmp_path, "path.pathdepth.total = 3\n"), rep, {})
    assert not [w for w in rep.warnings if "caps" in w.message]


def test_gaussian_alpha_read_and_written(tmp_path):
    s = reader.read(_cfg(tmp_path, 'film.filter.type = "GAUSSIAN"\nfilm.filter.gaussian.alpha = 3.5\n'), Report(), {})
    assert s.render.filter_params["alpha"] == 3.5
    luxcore_writer.write(s, str(tmp_path / "o.cfg"), Report(), {})
    cfg = (tmp_path / "o.cfg").read_text()
    assert cfg.count("film.filter.gaussian.alpha") == 1 and "film.filter.gaussian.alpha = 3.5" in cfg


def test_path_maxdepth_alone_caps_every_kind_so_no_cap_warning():
    """bump-proc sets only path.maxdepth 5, which LuxCore applies to every kind (measured,
    formulas.pathdepth.luxcore_depth_caps); cornell sets path.pathdepth.total: diffuse/glossy
    keep their default 4 below it."""
    from pbr_bridge.core.report import Report
    from pbr_bridge.importers.luxcore import reader as lreader
    def caps_warned(*parts):
        r = Report()
        lreader.read(scene_path("luxcore", "scenes", *parts), r, {})
        return [w.message for w in r.warnings if "LuxCore caps" in w.message]
    assert caps_warned("bump", "bump-proc.cfg") == []
    assert any("diffuse bounces at 4" in m for m in caps_warned("cornell", "cornell.cfg"))
