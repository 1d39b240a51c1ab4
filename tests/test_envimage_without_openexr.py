"""Environment images where the OpenEXR package is absent (an installed add-on: Blender ships bpy
and numpy, not OpenEXR): EXR is written and read through Blender's image API, exactly, linear."""
import sys

import numpy as np

from pbr_bridge.importers.pbrt import envimage


def test_exr_round_trip_through_blender_is_exact_and_linear(tmp_path, monkeypatch, blender):
    rng = np.random.default_rng(3)
    img = (rng.random((5, 9, 3)) * 40).astype(np.float32)
    img[0, 0] = (1e4, 1e-3, 3.0)          # top-left: HDR and tiny values survive, rows from the top
    monkeypatch.setitem(sys.modules, "OpenEXR", None)     # import OpenEXR -> ImportError
    path = str(tmp_path / "sub" / "env.exr")
    envimage.write_exr(path, img)
    back = envimage.read_image(path)
    assert back.shape == img.shape and np.array_equal(back, img)
    n_images, n_scenes = len(blender.data.images), len(blender.data.scenes)
    envimage.write_exr(path, img)
    assert (len(blender.data.images), len(blender.data.scenes)) == (n_images, n_scenes)
    monkeypatch.delitem(sys.modules, "OpenEXR")
    import OpenEXR                       # another EXR reader sees the same linear values
    with OpenEXR.File(path) as f:
        px = f.channels()["RGBA"].pixels[..., :3]
    assert np.array_equal(px, img)
