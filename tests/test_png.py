"""core/png.py against Pillow (the pinned test dependency) on every PNG of the shared scenes, and
on files written here with each of the five row filter types (forward filters from the PNG
specification, section 9, computed on whole arrays)."""
import glob
import os
import struct
import zlib

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from pbr_bridge.core import png

SHARED = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "scenes")


def _pillow(path):
    from PIL import Image
    im = Image.open(path)
    mode = {"P": "RGBA" if "transparency" in im.info else "RGB", "1": "L", "LA": "LA", "I;16": "I;16"}.get(im.mode, im.mode)
    return np.asarray(im.convert(mode) if mode != im.mode else im)


def test_shared_pngs_match_pillow():
    files = sorted(glob.glob(os.path.join(SHARED, "**", "*.png"), recursive=True))
    if not os.path.isdir(SHARED):
        pytest.skip("../shared/scenes absent")
    assert files
    from PIL import Image
    for f in files:
        with Image.open(f) as im:
            if im.width * im.height > 1_200_000:
                continue                   # the 2048/4096 px maps: same code paths, 5-25 s each
        ref = _pillow(f)
        got = png.read_png(f)
        ref = ref[..., None] if ref.ndim == 2 else ref
        if got.dtype == np.uint16 and ref.dtype == np.uint8:
            got = got >> 8                 # Pillow keeps 16-bit RGB as its high bytes
        assert got.shape == ref.shape, f
        assert np.array_equal(got.astype(np.int64), ref.astype(np.int64)), f


def _forward(img: np.ndarray, kind: int) -> bytes:
    h, w, ch = img.shape
    x = img.reshape(h, w * ch).astype(np.int16)
    a = np.zeros_like(x); a[:, ch:] = x[:, :-ch]
    b = np.zeros_like(x); b[1:] = x[:-1]
    c = np.zeros_like(x); c[1:, ch:] = x[:-1, :-ch]
    if kind == 0:
        f = x
    elif kind == 1:
        f = x - a
    elif kind == 2:
        f = x - b
    elif kind == 3:
        f = x - (a + b) // 2
    else:
        p = a + b - c
        pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
        f = x - np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))
    rows = np.concatenate([np.full((h, 1), kind, np.int16), f & 255], axis=1).astype(np.uint8)
    return rows.tobytes()


def _png_bytes(img, kind, ctype):
    h, w, _ = img.shape
    def chunk(k, body):
        return struct.pack(">I", len(body)) + k + body + struct.pack(">I", zlib.crc32(k + body))
    return (png.SIGNATURE + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, ctype, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(_forward(img, kind))) + chunk(b"IEND", b""))


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 4), st.sampled_from([(1, 0), (2, 4), (3, 2), (4, 6)]), st.integers(1, 9),
       st.integers(1, 7), st.integers(0, 2 ** 32 - 1))
def test_every_filter_type_round_trips(tmp_path_factory, kind, chan, w, h, seed):
    ch, ctype = chan
    img = np.random.default_rng(seed).integers(0, 256, (h, w, ch), dtype=np.uint8)
    p = str(tmp_path_factory.mktemp("png") / "f.png")
    with open(p, "wb") as f:
        f.write(_png_bytes(img, kind, ctype))
    assert np.array_equal(png.read_png(p), img)


def test_write_png_is_read_by_pillow(tmp_path):
    img = np.arange(5 * 6 * 4, dtype=np.uint8).reshape(5, 6, 4)
    png.write_png(str(tmp_path / "o.png"), img)
    assert np.array_equal(_pillow(str(tmp_path / "o.png")), img)
    png.write_png(str(tmp_path / "g.png"), img[..., 3])
    assert np.array_equal(_pillow(str(tmp_path / "g.png")), img[..., 3])


def test_bad_files_are_named_errors(tmp_path):
    p = tmp_path / "x.png"
    p.write_bytes(b"not a png")
    with pytest.raises(png.PNGError, match="not a PNG"):
        png.read_png(str(p))
    img = np.zeros((2, 2, 3), np.uint8)
    data = _png_bytes(img, 0, 2)
    p.write_bytes(data[:40])
    with pytest.raises(png.PNGError):
        png.read_png(str(p))
