"""Environment images for the writers: read EXR or PFM (``core.formulas.envmap.read_pfm``),
write EXR; rows from the top.

EXR goes through the OpenEXR package where it is installed (the tests' and the benchmark's
venv) and otherwise through Blender's own image API (``bpy.data.images``), which is what an
installed add-on has: the add-on's runtime dependencies are what Blender ships (bpy, numpy).
Blender keeps pixel rows bottom-up, RGBA float, linear for float images."""
from __future__ import annotations

import os

import numpy as np


def read_image(path: str):
    """(H, W, 3) float32 linear image with row 0 at the top, or None if unreadable."""
    ext = os.path.splitext(path)[1].lower()
    try:
        if ext == ".exr":
            try:
                import OpenEXR
            except ImportError:
                return _read_with_blender(path)
            with OpenEXR.File(path) as f:
                ch = f.channels()
                if "RGB" in ch:
                    return np.asarray(ch["RGB"].pixels, dtype=np.float32)
                if "RGBA" in ch:
                    return np.asarray(ch["RGBA"].pixels[..., :3], dtype=np.float32)
                if all(k in ch for k in "RGB"):
                    return np.stack([ch[k].pixels for k in "RGB"], axis=-1).astype(np.float32)
                return None
        if ext == ".pfm":
            from ...core.formulas import envmap
            a = np.asarray(envmap.read_pfm(path), dtype=np.float32)
            return np.repeat(a[..., None], 3, axis=2) if a.ndim == 2 else a[..., :3]
    except Exception:  # an unreadable image is reported by the caller
        return None
    return None


def write_exr(path: str, img: np.ndarray) -> None:
    os.makedirs(os.path.dirname(path), exist_ok=True)
    try:
        import OpenEXR
    except ImportError:
        _write_with_blender(path, img)
        return
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"RGB": np.ascontiguousarray(img, dtype=np.float32)}).write(path)


def linearised_copy(filename: str, gamma: float, out_dir: str):
    """A float environment image that its source renderer reads with ``gamma`` (LuxCore's
    infinite light: 2.2 by default, EXR included; Mitsuba 0.6's envmap ``gamma``) written
    linearised into ``out_dir/textures`` (formulas.envmap.apply_image_gamma), for a target that
    reads the file's values as they are.  Returns (relative name, written path), or None when
    the file is not a readable float image (EXR/PFM): the caller then warns."""
    from ...core.formulas import envmap as envf
    if os.path.splitext(filename)[1].lower() not in (".exr", ".pfm") or not os.path.isfile(filename):
        return None
    img = read_image(filename)
    if img is None:
        return None
    stem = os.path.splitext(os.path.basename(filename))[0]
    rel = f"textures/{stem}_gamma{gamma:g}_linear.exr"
    path = os.path.join(out_dir, *rel.split("/"))
    write_exr(path, envf.apply_image_gamma(img, gamma))
    return rel, path


def _read_with_blender(path: str):
    import bpy
    im = bpy.data.images.load(path, check_existing=False)
    try:
        _linear(im)
        w, h = im.size
        c = im.channels
        px = np.empty(w * h * c, dtype=np.float32)
        im.pixels.foreach_get(px)
        return np.ascontiguousarray(px.reshape(h, w, c)[::-1, :, :3])
    finally:
        bpy.data.images.remove(im)


def _write_with_blender(path: str, img: np.ndarray) -> None:
    """Through a scratch scene's output settings (32-bit float EXR, linear override): Image.save()
    of a generated float image writes sRGB-encoded values (measured in bpy 5.0: 100 -> 7.13)."""
    import bpy
    a = np.asarray(img, dtype=np.float32)
    h, w = a.shape[:2]
    rgba = np.ones((h, w, 4), dtype=np.float32)
    rgba[..., :3] = a[::-1, :, :3] if a.ndim == 3 else a[::-1, :, None]
    im = bpy.data.images.new("pbr_bridge_envmap_out", w, h, alpha=True, float_buffer=True)
    sc = bpy.data.scenes.new("pbr_bridge_envmap_out")
    try:
        im.pixels.foreach_set(rgba.ravel())
        out = sc.render.image_settings
        out.file_format, out.color_depth = "OPEN_EXR", "32"
        out.color_management = "OVERRIDE"
        _linear(out.linear_colorspace_settings)
        im.save_render(path, scene=sc)
    finally:
        bpy.data.images.remove(im)
        bpy.data.scenes.remove(sc)


def _linear(settings) -> None:
    """Blender's scene-linear space on an image or output (names by version)."""
    settings = getattr(settings, "colorspace_settings", settings)
    for name in ("Linear Rec.709", "Linear"):
        try:
            settings.name = name
            return
        except TypeError:
            continue
