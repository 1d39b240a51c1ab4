"""Environment images as Radiance RGBE (``.hdr``), the one image format rs_pbrt 0.9.12 reads for lights.

rs_pbrt 0.9.12 is built without its ``openexr`` feature: an ``infinite`` (and ``projection`` /
``goniometric``) light's ``mapname`` is opened only with the image crate's ``HdrDecoder``
(src/lights/infinite.rs ``new_hdr``); an EXR, PFM, PNG or TGA map renders as the constant
``L``. pbrt-v3 itself reads all of those (src/core/imageio.cpp ``ReadImage``), so the harness
gives rs_pbrt a copy of each such map re-encoded as ``.hdr`` (``bench/pbrt_text.py``
``envmaps_to_hdr``); the scene file and its images are never touched.

Decoding follows pbrt-v3's ``ReadImage``: EXR as stored (linear; the OpenEXR package), PFM with
its rows flipped (PFM stores the bottom row first; a negative scale means little-endian), 8-bit
PNG/TGA through the sRGB decode (pbrt-v3 calls ``InverseGammaCorrect`` on 8-bit images).

Encoding is Greg Ward's RGBE ("Real Pixels", Graphics Gems II, 1991, pp. 80-83; the Radiance
picture format): one shared exponent per pixel, ``frexp(max(r, g, b)) = (m, e)``, mantissas
``c * m * 256 / max`` in one byte each, exponent byte ``e + 128``; a pixel whose maximum is
below 1e-32 is all zero. Domain: non-negative finite radiance (negatives, NaN become 0; RGBE
has no sign). Error: each component within 2^-8 of the pixel's maximum component (rounded
mantissas; the image crate decodes ``c * 2^(e - 136)``), so a component far below its
pixel's maximum loses relative precision, as in every RGBE file.
"""
from __future__ import annotations

import os

import numpy as np

MAP_SUFFIXES = (".exr", ".pfm", ".png", ".tga")


def encode_rgbe(img) -> np.ndarray:
    """(H, W, 3) linear RGB -> (H, W, 4) uint8 RGBE (Ward, Graphics Gems II)."""
    img = np.nan_to_num(np.asarray(img, np.float64), nan=0.0, posinf=np.finfo(np.float32).max)
    img = np.clip(img, 0.0, None)
    m = img.max(axis=2)
    mant, ex = np.frexp(m)
    live = m >= 1e-32
    scale = np.where(live, mant * 256.0 / np.where(live, m, 1.0), 0.0)
    rgbe = np.zeros(img.shape[:2] + (4,), np.uint8)
    rgbe[..., :3] = np.clip(np.floor(img * scale[..., None] + 0.5), 0, 255).astype(np.uint8)
    rgbe[..., 3] = np.where(live, ex + 128, 0).astype(np.uint8)
    return rgbe


def decode_rgbe(rgbe) -> np.ndarray:
    """(H, W, 4) uint8 RGBE -> (H, W, 3) float32, as the image crate's ``to_hdr`` does."""
    rgbe = np.asarray(rgbe)
    e = rgbe[..., 3].astype(np.int32)
    f = np.where(e > 0, np.ldexp(1.0, e - 136), 0.0)
    return (rgbe[..., :3] * f[..., None]).astype(np.float32)


def write_hdr(path, img) -> None:
    """A Radiance picture with flat (not run-length encoded) scanlines, top row first (``-Y``).
    Flat scanlines cannot be mistaken for run-length markers: a live pixel's largest mantissa
    is >= 128, so no pixel is (2, 2, <128) or (1, 1, 1)."""
    rgbe = encode_rgbe(img)
    h, w = rgbe.shape[:2]
    with open(path, "wb") as f:
        f.write(f"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {h} +X {w}\n".encode("ascii"))
        f.write(np.ascontiguousarray(rgbe).tobytes())


def read_pfm(path) -> np.ndarray:
    """Portable float map -> (H, W, 3) float32, top row first."""
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:           # "PF"/"Pf", width, height, scale; one whitespace after scale
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while end < len(data) and not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end].decode("ascii"))
        pos = end
    pos += 1
    kind, w, h, scale = fields[0], int(fields[1]), int(fields[2]), float(fields[3])
    if kind not in ("PF", "Pf"):
        raise ValueError(f"{path}: not a PFM file ({kind!r})")
    nc = 3 if kind == "PF" else 1
    arr = np.frombuffer(data, dtype="<f4" if scale < 0 else ">f4", count=w * h * nc, offset=pos)
    arr = arr.reshape(h, w, nc)[::-1].astype(np.float32)
    return np.repeat(arr, 3, axis=2) if nc == 1 else arr


def read_exr(path) -> np.ndarray:
    import OpenEXR
    with OpenEXR.File(path) as f:
        ch = f.channels()
        if "RGB" in ch or "RGBA" in ch:
            img = ch["RGB" if "RGB" in ch else "RGBA"].pixels[..., :3]
        elif all(c in ch for c in "RGB"):
            img = np.stack([ch[c].pixels for c in "RGB"], axis=-1)
        elif "Y" in ch:
            img = np.repeat(ch["Y"].pixels[..., None], 3, axis=2)
        else:
            raise ValueError(f"{path}: no RGB or Y channels ({', '.join(ch)})")
    return np.asarray(img, np.float32)


def read_8bit(path) -> np.ndarray:
    from PIL import Image
    with Image.open(path) as im:
        v = np.asarray(im.convert("RGB"), np.float64) / 255.0
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4).astype(np.float32)


def read_map(path) -> np.ndarray:
    """An environment image as pbrt-v3 reads it: (H, W, 3) float32 linear, top row first."""
    ext = os.path.splitext(path)[1].lower()
    if ext == ".exr":
        return read_exr(path)
    if ext == ".pfm":
        return read_pfm(path)
    if ext in (".png", ".tga"):
        return read_8bit(path)
    raise ValueError(f"{path}: not an image pbrt-v3 reads as a light map")


def to_hdr(path, out_path) -> str:
    """Write ``path`` (EXR/PFM/PNG/TGA) as the Radiance picture ``out_path``; returns it."""
    write_hdr(out_path, read_map(path))
    return out_path
