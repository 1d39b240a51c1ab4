"""The benchmark's renderers harness and metrics, on raw third-party scenes and the sample."""
import math
import os
import sys

import numpy as np
import pytest

from conftest import ROOT, scene_path

sys.path.insert(0, os.path.join(ROOT, "bench"))
import metrics  # noqa: E402
import render  # noqa: E402


def test_psnr_matches_matlab_definition():
    codes = np.arange(256, dtype=np.float64)
    lin = render.srgb_to_linear(codes / 255.0)
    img = np.tile(lin[1:255], (4, 1))[..., None].repeat(3, -1)
    # every 8-bit code survives the encode round trip
    assert np.array_equal(metrics.to_8bit(img)[0, :, 0], np.arange(1, 255))
    one_up = np.tile(lin[2:256], (4, 1))[..., None].repeat(3, -1)
    assert metrics.psnr_8bit(one_up, img) == pytest.approx(10 * math.log10(255 ** 2), abs=1e-9)
    assert metrics.psnr_8bit(img, img) == math.inf
    # clamp: radiance above 1 encodes as 255, so 2 and 5 do not differ in 8 bits
    assert metrics.psnr_8bit(np.full((2, 2, 3), 2.0), np.full((2, 2, 3), 5.0)) == math.inf
    assert metrics.mae(np.full((2, 2, 3), 2.0), np.full((2, 2, 3), 5.0)) == pytest.approx(3.0)
    assert metrics.rel_mse(np.full((1, 1, 3), 2.0), np.full((1, 1, 3), 1.0)) == pytest.approx(1 / 1.01)
    d = metrics.diff_image(one_up, img)
    assert d.dtype == np.uint8 and int(d.max()) == 5


def test_pbrt_file_override_keeps_film_parameters():
    text = 'Film "image" "integer xresolution" [ 400 ] "integer yresolution" [200]\n' \
           '  "float cropwindow" [0 1 0 1] "string filename" "a.png"\nWorldBegin\nWorldEnd\n'
    new, size = render.pbrt_override_text(text, 64, None, scale=0.5, sampler="halton")
    assert size == (64, 32)
    head = new[:new.index("WorldBegin")]
    assert head.rstrip().endswith('Sampler "halton"')
    last_film = head[head.rindex("Film"):]
    assert '"integer xresolution" [ 64 ]' in last_film and '"integer yresolution" [ 32 ]' in last_film
    assert '"float cropwindow" [ 0 1 0 1 ]' in last_film and '"float scale" [ 0.5 ]' in last_film


def test_same_cornell_box_in_mitsuba3_and_pbrt_v3_agrees():
    mi_img = render.render_file(scene_path("cornell-box", "mitsuba3", "scene_v3.xml"), "mitsuba",
                                32, 32, 32, seed=0)
    mi_img2 = render.render_file(scene_path("cornell-box", "mitsuba3", "scene_v3.xml"), "mitsuba",
                                 32, 32, 32, seed=1)
    pb_img = render.render_file(scene_path("cornell-box", "pbrt-v3", "scene.pbrt"), "rs_pbrt",
                                32, 32, 32)
    for im in (mi_img, mi_img2, pb_img):
        assert im.shape == (32, 32, 3) and im.dtype == np.float32 and np.isfinite(im).all()
    noise = metrics.psnr_8bit(mi_img2, mi_img)
    cross = metrics.psnr_8bit(pb_img, mi_img)
    mirrored = metrics.psnr_8bit(pb_img[:, ::-1], mi_img)
    assert 18 < noise < 60  # two seeds differ, but only by noise
    assert cross > noise - 6  # same scene, two renderers: close to the noise floor
    assert mirrored < cross - 3  # a mirrored image is caught
    assert abs(pb_img.mean() / mi_img.mean() - 1) < 0.1
    assert pb_img.max() > 1.5  # the clipped light is recovered above 1 from the dimmed render


def test_luxcore_cfg_keeps_aspect_and_seeds_differ():
    path = scene_path("luxcore", "scenes", "simple", "simple.cfg")
    a = render.render_file(path, "luxcore", width=32, spp=8, seed=0)
    b = render.render_file(path, "luxcore", width=32, spp=8, seed=1)
    assert a.shape == (24, 32, 3)  # 640x480 scaled to width 32
    assert a.mean() > 0.01 and not np.array_equal(a, b)
    # floor (lit) at the bottom: LuxCore rows come bottom-up and are flipped
    assert a[18:, 10:22].mean() > a[:4, :].mean()


def test_lxs_fixups_area_light_scope_and_glass():
    path = scene_path("lux1-small_test", "luxrender-1.x", "26path.lxs")
    img = render.render_file(path, "lxs", 32, 32, 8)
    assert img.shape == (32, 32, 3) and np.isfinite(img).all()
    # without the fix-up every wall after the disk light emits 36: the mean would exceed 30
    assert 0.05 < img.mean() < 5.0
    # the disk light (a "disk" shape ParseLXS drops) is tessellated and seen near the top
    assert img[:6].max() > 10.0


def test_render_errors_are_reported(tmp_path):
    bad = tmp_path / "bad.pbrt"
    bad.write_text('Camera "perspective"\nWorldBegin\nShape "nosuchshape"\nWorldEnd\n')
    with pytest.raises(render.RenderError):
        render.render_file(str(bad), "rs_pbrt", 8, 8, 1)
    with pytest.raises(ValueError):
        render.render_file(str(bad), "povray")


def test_lxs_rewrite_materials_and_scopes(tmp_path):
    import lxs_fixups
    (tmp_path / "inc.lxo").write_text('Shape "sphere" "float radius" [2]\n')
    main = tmp_path / "m.lxs"
    main.write_text('WorldBegin\nAttributeBegin\nAreaLightSource "area" "color L" [1 1 1]\n'
                    'Shape "disk" "float radius" [1]\nAttributeEnd\n'
                    'MakeNamedMaterial "g" "string type" ["glass"]\n'
                    'AttributeBegin\nMaterial "metal" "float roughness" [0.1]\n'
                    'Shape "trianglemesh" "integer indices" [0 1 2] "point P" [0 0 0 1 0 0 0 1 0]\n'
                    'AttributeEnd\nNamedMaterial "g"\nInclude "inc.lxo"\nWorldEnd\n')
    text, emitting, n_shape, shape_mat = lxs_fixups.rewrite(str(main))
    assert n_shape == 3 and emitting == {0}  # only the disk is inside the area light's scope
    assert shape_mat[1].startswith("__bench_m") and shape_mat[2] == "g"
    assert '"string type" [ "metal" ]' in text and 'NamedMaterial' not in text.replace("MakeNamedMaterial", "")
    assert 'Shape "sphere"' not in text and 'Shape "disk"' not in text  # both tessellated, Include inlined
    assert text.count('Shape "trianglemesh"') == 3


def test_pbrt_flatten_makes_paths_absolute(tmp_path):
    import pbrt_text
    (tmp_path / "geo").mkdir()
    (tmp_path / "geo" / "m.ply").write_bytes(b"ply\n")
    (tmp_path / "geo" / "part.pbrt").write_text('Shape "plymesh" "string filename" "geo/m.ply"\n')
    (tmp_path / "s.pbrt").write_text('Film "image" "integer xresolution" [10]\nWorldBegin\n'
                                     'Include "geo/part.pbrt"\nInclude "geo/part.pbrt"\nWorldEnd\n')
    toks = pbrt_text.absolutize(pbrt_text.flatten(str(tmp_path / "s.pbrt")), str(tmp_path))
    assert "Include" not in toks
    assert toks.count('"' + str(tmp_path / "geo" / "m.ply") + '"') == 2


def test_row_alignment_undoes_luxcore_offset_either_way():
    rng = np.random.default_rng(3)
    ref = rng.random((8, 5, 3))
    lower = np.concatenate([rng.random((1, 5, 3)), ref[:-1]])  # the same image one row lower
    assert metrics.row_shift("luxcore", "rs_pbrt") == 1 and metrics.row_shift("mitsuba", "lxs") == -1
    assert metrics.row_shift("luxcore", "lxs") == 0 and metrics.row_shift("cycles", "mitsuba") == 0
    assert metrics.aligned_psnr(lower, ref, "luxcore", "mitsuba") == math.inf
    assert metrics.psnr_8bit(lower, ref) < 20
    # a LuxCore reference: the other renderer's image is the higher one
    assert metrics.aligned_psnr(ref, lower, "cycles", "luxcore") == math.inf
    a, b = metrics.align_rows(ref, lower, 0)
    assert a is not None and a.shape == b.shape == ref.shape


def test_vertex_colours_stripped_for_rs_pbrt(tmp_path):
    import ply_colors
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n").encode()
    v = np.zeros(3, [("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("red", "u1"), ("green", "u1"), ("blue", "u1")])
    v["x"], v["y"], v["z"], v["red"] = [0, 1, 0], [0, 0, 1], [2, 2, 2], 200
    face = np.array([3], "u1").tobytes() + np.array([0, 1, 2], "<i4").tobytes()
    src = tmp_path / "m.ply"
    src.write_bytes(head + v.tobytes() + face)
    out = ply_colors.without_colors(str(src), str(tmp_path))
    data = open(out, "rb").read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    assert b"red" not in data[:end] and b"property float z" in data[:end]
    xyz = np.frombuffer(data[end:end + 36], "<f4").reshape(3, 3)
    assert np.array_equal(xyz, np.stack([v["x"], v["y"], v["z"]], 1)) and data[end + 36:] == face
    plain = tmp_path / "plain.ply"
    plain.write_bytes(head.replace(b"property uchar red\nproperty uchar green\nproperty uchar blue\n", b"")
                      + np.zeros(9, "<f4").tobytes() + face)
    assert ply_colors.without_colors(str(plain), str(tmp_path)) == str(plain)  # nothing to strip
    ascii_src = tmp_path / "a.ply"
    ascii_src.write_text("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float r\n"
                         "property float y\nproperty float z\nend_header\n1 0.5 2 3\n")
    assert open(ply_colors.without_colors(str(ascii_src), str(tmp_path))).read().rstrip().endswith(
        "property float z\nend_header\n1 2 3")


def test_mitsuba_0x_linear_ply_colours_flag_dropped():
    text = '<shape type="ply"><string name="filename" value="a.ply"/><boolean name="srgb" value="false"/></shape>'
    assert "srgb" not in render._mitsuba_fix_text(text)
    assert "srgb" in render._mitsuba_fix_text(text.replace('"false"', '"true"'))  # not the same: kept


def test_mitsuba_0x_uv_offset_rendered_as_0x_computes_it(tmp_path):
    """0.6 maps uv' = s uv + o; Mitsuba 3.9.1's upgrade alone gives s (uv + o) (an emitting
    gradient rectangle seen by an orthographic camera differs by 0.8 without the fix-up)."""
    from pbr_bridge.core import png
    x = np.linspace(0, 255, 16).astype(np.uint8)
    g = np.stack(np.meshgrid(x, x[::-1]), -1)
    png.write_png(str(tmp_path / "g.png"), np.concatenate([g, np.zeros_like(g[..., :1])], -1))

    def scene(ver, world, tex):
        return (f'<scene version="{ver}"><sensor type="orthographic"><transform name="{world}">'
                '<lookat origin="0,0,5" target="0,0,0" up="0,1,0"/></transform><film type="hdrfilm">'
                '<integer name="width" value="32"/><integer name="height" value="32"/><rfilter type="box"/>'
                '</film></sensor><integrator type="path"/><shape type="rectangle"><emitter type="area">'
                '<texture type="bitmap" name="radiance"><string name="filename" value="g.png"/>'
                f'<boolean name="raw" value="true"/>{tex}</texture></emitter></shape></scene>')
    (tmp_path / "v6.xml").write_text(scene("0.6.0", "toWorld",
        '<float name="uscale" value="2"/><float name="vscale" value="-2"/>'
        '<float name="uoffset" value="0.25"/><float name="voffset" value="2.25"/>'))
    (tmp_path / "v3.xml").write_text(scene("3.0.0", "to_world",
        '<transform name="to_uv"><scale x="2" y="-2"/><translate x="0.25" y="2.25"/></transform>'))
    a = render.render_file(str(tmp_path / "v6.xml"), "mitsuba", spp=4)
    b = render.render_file(str(tmp_path / "v3.xml"), "mitsuba", spp=4)
    assert a.mean() > 0.2 and np.abs(a - b).max() < 1e-5


def test_rs_pbrt_gets_spectra_as_relative_spd_files(tmp_path):
    """rs_pbrt ignores inline spectra and reads .spd only by a name relative to its working folder:
    the harness writes them there (mitsuba-cbox -> pbrt-v3 had 5-8% of the light; now within 20%)."""
    import pbrt_text
    toks = pbrt_text.tokens_of('Material "matte" "spectrum Kd" [ 400 0.5 700 0.25 ] "rgb Ks" [ 1 1 1 ]')
    out = pbrt_text.spectra_to_files(toks, str(tmp_path))
    assert out[:3] == ['Material', '"matte"', '"spectrum Kd"'] and out[3] == '"_spd_1.spd"'
    assert (tmp_path / "_spd_1.spd").read_text().split() == ["400", "0.5", "700", "0.25"]
    assert out[4:] == ['"rgb Ks"', "[", "1", "1", "1", "]"]
    from pbr_bridge.core import pipeline
    from pbr_bridge.core.report import Report
    src = scene_path("mitsuba-cbox", "mitsuba3", "cbox.xml")
    dst = str(tmp_path / "cb" / "x.pbrt")
    pipeline.write_scene(pipeline.read_file(src, Report()), dst, "pbrt-v3", Report())
    a = render.render_file(src, "mitsuba", 32, 32, 32)
    b = render.render_file(dst, "rs_pbrt", 32, 32, 32)
    assert abs(b.mean() / a.mean() - 1) < 0.2


def test_rs_pbrt_recovers_radiance_far_above_one_render_range():
    """killeroo-simple's visible light sphere has radiance 2000: dimmer re-renders recover it (one
    1/64 render stopped at 64, which made every other renderer look 9.5x too bright there)."""
    img = render.render_file(scene_path("killeroo-simple", "pbrt-v3", "killeroo-simple.pbrt"), "rs_pbrt", 48, 48, 8)
    assert 1500 < img.max() < 2600
