"""Files a scene refers to (images, spectra, .nk data) as every writer references or copies them.

One rule for all targets, so that two exports of one scene differ only in syntax:

- ``copy_textures`` on: the file is copied to ``textures/`` beside the output and referenced as
  ``textures/NAME``; two different sources with one basename get ``NAME_2``, ``NAME_3``...; one
  source used twice is copied once.
- off: the original is referenced where it is, relative to the folder the export finally lands in
  when the target resolves relative paths from the scene file (pbrt, Mitsuba), absolute when it
  resolves them from the renderer's working directory (LuxCore, and LuxRender through ParseLXS).

The pipeline stages an export in a temporary folder inside the output folder and passes the final
folder as the writer option ``final_dir``; a writer called directly writes in place.
"""
import os
import shutil

import numpy as np

from . import png


class Assets:
    """The referenced files of one export.  ``files`` lists the copies written (absolute paths)."""

    def __init__(self, out_path: str, options: dict | None, relative: bool):
        options = options or {}
        self.out_dir = os.path.dirname(os.path.abspath(out_path))
        self.final_dir = os.path.abspath(options.get("final_dir") or self.out_dir)
        self.copy = bool(options.get("copy_textures"))
        self.relative = relative
        self.by_source: dict = {}     # real path of a source -> its reference
        self.sources: dict = {}       # reference -> real path of its source
        self.files: list = []

    def reference(self, path: str, folder: str = "textures") -> str:
        """The string the scene file should hold for ``path`` (forward slashes)."""
        if not path:
            return path
        if self.copy and os.path.isfile(path):
            return self._copy(path, folder)
        if not os.path.isabs(path):
            return path.replace(os.sep, "/")
        if not self.relative:
            return path
        try:
            return os.path.relpath(path, self.final_dir).replace(os.sep, "/")
        except ValueError:            # another drive (Windows): keep it absolute
            return path

    def _copy(self, path: str, folder: str) -> str:
        real = os.path.realpath(path)
        if real in self.by_source:
            return self.by_source[real]
        stem, ext = os.path.splitext(os.path.basename(path))
        ref, dst = self._new_file(folder, stem, ext, real)
        shutil.copyfile(path, dst)
        return ref

    def _new_file(self, folder: str, stem: str, ext: str, key) -> tuple:
        """A reference not yet taken (``NAME``, ``NAME_2``...) for a file this export writes, and
        its path under the output folder (created), recorded as written for ``key``."""
        ref, i = f"{folder}/{stem}{ext}", 1
        while ref in self.sources:
            i += 1
            ref = f"{folder}/{stem}_{i}{ext}"
        dst = os.path.join(self.out_dir, *ref.split("/"))
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        self.by_source[key], self.sources[ref] = ref, key
        self.files.append(dst)
        return ref, dst

    def channel_image(self, path: str, channel: str, gamma: float = 1.0):
        """One channel of an image as its own grey file under ``textures/``, for a target whose
        image lookup has no channel choice (pbrt, Mitsuba read a colour image's luminance or
        RGB).  Values are what LuxCore reads (formulas.textures.select_image_channel), so the
        copy is to be read linearly: an 8-bit alpha is written as stored (exact), every other
        channel as 16-bit linear values.  Returns the reference, or None when the file is not a
        readable PNG (the caller warns as before)."""
        from .formulas import textures as texf
        img = _rgba_encoded(path)
        if img is None or channel not in texf.LUX_CHANNELS:
            return None
        key = (os.path.realpath(path), channel, float(gamma))
        if key in self.by_source:
            return self.by_source[key]
        vals = texf.select_image_channel(img[0], channel, gamma)
        if channel == "alpha" and img[1] == 8:
            out = np.round(vals * 255.0).astype(np.uint8)
        else:
            out = np.round(np.clip(vals, 0.0, 1.0) * 65535.0).astype(np.uint16)
        stem = os.path.splitext(os.path.basename(path))[0]
        ref, dst = self._new_file("textures", f"{stem}_{channel}", ".png", key)
        png.write_png(dst, out)
        return ref


def _rgba_encoded(path: str):
    """(H, W, 4) float values in [0, 1] as stored (not decoded) and the bit depth, or None
    (a file that is not PNG, unreadable or absent)."""
    if os.path.splitext(path)[1].lower() != ".png" or not os.path.isfile(path):
        return None
    try:
        a = png.read_png(path)
    except (png.PNGError, OSError):
        return None
    depth = 16 if a.dtype == np.uint16 else 8
    f = a.astype(np.float64) / (65535.0 if depth == 16 else 255.0)
    ch = f.shape[2]
    rgb = np.repeat(f[..., :1], 3, axis=2) if ch in (1, 2) else f[..., :3]
    alpha = f[..., -1:] if ch in (2, 4) else np.ones(f.shape[:2] + (1,))
    return np.concatenate([rgb, alpha], axis=2), depth
