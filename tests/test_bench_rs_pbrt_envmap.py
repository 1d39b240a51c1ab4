"""The harness gives rs_pbrt EXR/PFM/PNG light maps as Radiance .hdr copies (bench/radiance_hdr.py).

rs_pbrt 0.9.12 reads an ``infinite`` light's ``mapname`` only as .hdr and renders any other
image as the constant ``L`` (tests/test_pbrt_envmap_render.py, ../shared/notes/RENDERERS.md).
pbrt-v3 reads EXR/PFM/PNG, so the harness, never the scene, converts them. Here one small
image with an off-centre bright block, stored as EXR, PFM, PNG and .hdr, must render the same
in rs_pbrt, with the block where pbrt-v3's infinite light puts it (``InfiniteAreaLight::Le``:
light-space direction -> u = phi / 2 pi, v = theta / pi, top row v = 0) and the camera's
``LookAt`` projects it; the scene folder must be left as it was.
"""
import math
import os
import subprocess
import sys

import numpy as np
import OpenEXR
import pytest
from PIL import Image

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "bench"))
import pbrt_text  # noqa: E402
import radiance_hdr  # noqa: E402
import render  # noqa: E402

W, H = 48, 32
EW, EH = 64, 32
ROW, COL = 10, 12          # top-left texel of the 2x2 bright block
SCENE = """LookAt 0 0 0  0 1 0  0 0 1
Camera "perspective" "float fov" [ 90 ]
Sampler "halton" "integer pixelsamples" [ 4 ]
Integrator "path" "integer maxdepth" [ 1 ]
Film "image" "integer xresolution" [ 48 ] "integer yresolution" [ 32 ] "string filename" "x.png"
WorldBegin
LightSource "infinite" "string mapname" [ "MAP" ]
WorldEnd
"""


def _image():
    img = np.full((EH, EW, 3), 0.0625, np.float32)        # exact in half, RGBE and 8-bit sRGB-ish
    img[ROW:ROW + 2, COL:COL + 2] = (1.0, 0.5, 0.25)
    return img


def _write_maps(folder, img):
    paths = {}
    paths["hdr"] = str(folder / "sky.hdr")
    radiance_hdr.write_hdr(paths["hdr"], img)
    paths["exr"] = str(folder / "sky.exr")
    OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                 {"RGB": img.astype(np.float16)}).write(paths["exr"])
    paths["pfm"] = str(folder / "sky.pfm")
    with open(paths["pfm"], "wb") as f:                  # bottom row first, little-endian
        f.write(f"PF\n{EW} {EH}\n-1.0\n".encode())
        f.write(np.ascontiguousarray(img[::-1]).astype("<f4").tobytes())
    paths["png"] = str(folder / "sky.png")
    srgb = np.where(img <= 0.0031308, img * 12.92, 1.055 * img ** (1 / 2.4) - 0.055)
    Image.fromarray(np.round(srgb * 255).astype(np.uint8)).save(paths["png"])
    return paths


def _predicted():
    """Pixel of the block's centre: pbrt-v3 u, v -> direction (z up) -> LookAt camera
    (forward +y, up +z, so camera +x = cross(up, forward) = world -x) -> raster (fov on the
    shorter axis, y down)."""
    u, v = (COL + 1) / EW, (ROW + 1) / EH
    phi, theta = 2 * math.pi * u, math.pi * v
    d = np.array([math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta)])
    cx, cy, cz = -d[0], d[2], d[1]
    half = min(W, H) / 2                                  # tan(90 / 2) = 1
    return np.array([W / 2 + cx / cz * half, H / 2 - cy / cz * half])


def _spot(img):
    lum = img.sum(axis=2)
    mask = lum > 0.5 * lum.max()
    ys, xs = np.nonzero(mask)
    w = lum[mask]
    return np.array([(xs + 0.5) @ w / w.sum(), (ys + 0.5) @ w / w.sum()])


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    folder = tmp_path_factory.mktemp("envscene")
    paths = _write_maps(folder, _image())
    for kind, p in paths.items():
        (folder / f"{kind}.pbrt").write_text(SCENE.replace("MAP", os.path.basename(p)))
    before = sorted(os.listdir(folder))
    out = {k: render.render_file(str(folder / f"{k}.pbrt"), "rs_pbrt", W, H, 4) for k in paths}
    assert sorted(os.listdir(folder)) == before        # only copies in the render's temp folder
    return out


@pytest.mark.parametrize("kind", ["hdr", "exr", "pfm", "png"])
def test_map_renders_with_its_structure_where_pbrt_puts_it(renders, kind):
    img = renders[kind]
    lum = img.sum(axis=2)
    assert lum.max() > 5 * np.median(lum)               # the map was read, not a constant
    assert np.allclose(np.median(img, axis=(0, 1)), 0.0625, rtol=0.03)
    want = _predicted()
    assert 4 < want[0] < W - 4 and 2 < want[1] < H / 2 - 4      # off-centre: a flip would show
    assert np.all(np.abs(_spot(img) - want) < 1.5), (_spot(img), want)


@pytest.mark.parametrize("kind", ["exr", "pfm", "png"])
def test_converted_map_renders_as_the_native_hdr(renders, kind):
    ref = renders["hdr"]
    assert np.abs(renders[kind] - ref).max() <= 0.02 * ref.max()


def test_rgbe_within_ward_bound_and_read_by_mitsuba(tmp_path):
    rng = np.random.default_rng(3)
    img = (rng.random((5, 9, 3)) * np.logspace(-3, 4, 9)[None, :, None]).astype(np.float32)
    img[0, 0] = 0.0
    back = radiance_hdr.decode_rgbe(radiance_hdr.encode_rgbe(img))
    bound = img.max(axis=2, keepdims=True) * 2.0 ** -8
    assert np.all(np.abs(back - img) <= bound + 1e-30)
    assert np.all(back[0, 0] == 0)
    p = tmp_path / "x.hdr"
    radiance_hdr.write_hdr(p, img)
    code = ("import sys, numpy as np, mitsuba as mi; mi.set_variant('scalar_rgb'); "
            "np.save(sys.argv[2], np.array(mi.Bitmap(sys.argv[1])))")
    subprocess.run([render.python_executable(), "-c", code, str(p), str(tmp_path / "m.npy")],
                   check=True, capture_output=True)
    theirs = np.load(tmp_path / "m.npy")[..., :3]
    assert theirs.shape == img.shape
    # a decoder may add half a mantissa step (Radiance's does; the image crate, rs_pbrt's, does
    # not): at most one step, 2 * 2^-8 of the pixel's maximum
    assert np.all(np.abs(theirs - img) <= 2 * bound + 1e-30)


def test_only_light_maps_are_rewritten(tmp_path):
    exr = tmp_path / "t.exr"
    OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                 {"RGB": np.ones((2, 4, 3), np.float32)}).write(str(exr))
    toks = pbrt_text.tokens_of(
        f'Texture "t" "spectrum" "imagemap" "string filename" "{exr}"\n'
        f'LightSource "infinite" "string mapname" "{exr}" "rgb L" [ 2 2 2 ]\n'
        f'LightSource "infinite" "string mapname" [ "{exr}" ]\n'
        'LightSource "infinite" "string mapname" [ "absent.exr" ]\n')
    work = tmp_path / "work"
    work.mkdir()
    out = pbrt_text.envmaps_to_hdr(toks, str(work))
    assert out[5] == f'"{exr}"'                           # not a light's map: left as it is
    hdr = str(work / "_env_1.hdr")
    assert out.count(f'"{hdr}"') == 2 and os.listdir(work) == ["_env_1.hdr"]
    assert '"absent.exr"' in out
    assert toks[5] == f'"{exr}"' and f'"{hdr}"' not in toks      # the input list is not changed
