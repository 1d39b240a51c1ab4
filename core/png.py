"""PNG reading and writing with zlib and numpy, for image files a writer must derive (a single
channel of an RGBA texture written as its own grey image), where the add-on has only what
Blender ships.  Format facts: the PNG specification (W3C, Second Edition, 2003): chunks
IHDR/PLTE/tRNS/IDAT/IEND, filter method 0 with per-row filter types 0-4 (None, Sub, Up, Average,
Paeth, section 9), colour types 0/2/3/4/6, bit depths 1-16, Adam7 interlace (section 8).

None/Sub/Up rows are undone on whole rows with numpy (Sub as a running sum modulo 256 along
the row).  Average and Paeth depend on the reconstructed pixel to the left, so an image with
such rows is undone along anti-diagonals, each one a numpy step over all rows.  Interlaced
files are refused with a clear error (rare in texture sets)."""
from __future__ import annotations

import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


class PNGError(ValueError):
    pass


def read_png(path: str) -> np.ndarray:
    """(H, W, C) uint8 or uint16 array, row 0 at the top; C = 1 grey, 2 grey+alpha, 3 RGB,
    4 RGBA (a palette image is expanded to RGB, or RGBA when it has tRNS)."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(SIGNATURE):
        raise PNGError(f"{path}: not a PNG file")
    pos, idat, palette, trns, hdr = 8, [], None, None, None
    while pos + 8 <= len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            hdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            palette = np.frombuffer(body, np.uint8).reshape(-1, 3)
        elif kind == b"tRNS":
            trns = np.frombuffer(body, np.uint8)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + n
    if hdr is None:
        raise PNGError(f"{path}: no IHDR chunk")
    w, h, depth, ctype, _, _, interlace = hdr
    if ctype not in _CHANNELS or depth not in (1, 2, 4, 8, 16):
        raise PNGError(f"{path}: unsupported colour type {ctype} / bit depth {depth}")
    if interlace:
        raise PNGError(f"{path}: interlaced (Adam7) PNG is not read; save it non-interlaced")
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as e:
        raise PNGError(f"{path}: corrupt image data ({e})") from None
    ch = _CHANNELS[ctype]
    bpp = max(1, ch * depth // 8)
    stride = (w * ch * depth + 7) // 8
    if len(raw) < h * (stride + 1):
        raise PNGError(f"{path}: image data ends early")
    rows = np.frombuffer(raw, np.uint8, count=h * (stride + 1)).reshape(h, stride + 1)
    out = _unfilter(rows[:, 0], rows[:, 1:], bpp, path)
    img = _samples(out, w, h, ch, depth)
    if ctype == 3:
        if palette is None:
            raise PNGError(f"{path}: palette image without PLTE")
        idx = img[..., 0]
        rgb = palette[np.minimum(idx, len(palette) - 1)]
        if trns is not None:
            alpha = np.full(len(palette), 255, np.uint8)
            alpha[:len(trns)] = trns[:len(palette)]
            return np.concatenate([rgb, alpha[idx][..., None]], axis=2)
        return rgb
    return img


def _unfilter(kinds: np.ndarray, rows: np.ndarray, bpp: int, path: str) -> np.ndarray:
    if kinds.size and int(kinds.max()) > 4:
        y = int(np.argmax(kinds > 4))
        raise PNGError(f"{path}: row {y} has unknown filter type {int(kinds[y])}")
    if np.any(kinds >= 3):
        return _unfilter_wavefront(kinds, rows, bpp)
    out = np.empty_like(rows)
    prev = np.zeros(rows.shape[1], np.uint8)
    pad = (-rows.shape[1]) % bpp
    for y, kind in enumerate(kinds.tolist()):
        line = rows[y]
        if kind == 0:
            out[y] = line
        elif kind == 1:      # a running sum modulo 256 over the bytes-per-pixel stride
            out[y] = np.cumsum(np.concatenate([line, np.zeros(pad, np.uint8)]).reshape(-1, bpp),
                               axis=0, dtype=np.uint8).ravel()[:len(line)]
        else:
            out[y] = line + prev
        prev = out[y]
    return out


def _unfilter_wavefront(kinds: np.ndarray, rows: np.ndarray, bpp: int) -> np.ndarray:
    """Average and Paeth need the reconstructed pixel to the left, above and above-left: pixel
    (y, x) is ready once (y, x-1) and (y-1, x) are, so every anti-diagonal y + x = k is undone
    at once (H + W - 1 vector steps instead of H * W scalar ones)."""
    h, stride = rows.shape
    units = -(-stride // bpp)
    f = np.zeros((h, units * bpp), np.int16)
    f[:, :stride] = rows
    f = f.reshape(h, units, bpp)
    r = np.zeros((h + 1, units + 1, bpp), np.int16)     # a zero row above, a zero column left
    kk = kinds.astype(np.int16)
    for k in range(h + units - 1):
        ys = np.arange(max(0, k - units + 1), min(h - 1, k) + 1)
        xs = k - ys
        a, b, c = r[ys + 1, xs], r[ys, xs + 1], r[ys, xs]
        kind = kk[ys][:, None]
        pa, pb, pc = np.abs(b - c), np.abs(a - c), np.abs(a + b - 2 * c)
        paeth = np.where((pa <= pb) & (pa <= pc), a, np.where(pb <= pc, b, c))
        pred = np.select([kind == 1, kind == 2, kind == 3, kind == 4],
                         [a, b, (a + b) >> 1, paeth], 0)
        r[ys + 1, xs + 1] = (f[ys, xs] + pred) & 255
    return r[1:, 1:].reshape(h, units * bpp)[:, :stride].astype(np.uint8)


def _samples(out: np.ndarray, w: int, h: int, ch: int, depth: int) -> np.ndarray:
    if depth == 8:
        return out[:, :w * ch].reshape(h, w, ch)
    if depth == 16:
        return out[:, :w * ch * 2].copy().view(">u2").astype(np.uint16).reshape(h, w, ch)
    bits = np.unpackbits(out, axis=1)[:, :w * ch * depth].reshape(h, w * ch, depth)
    weights = (1 << np.arange(depth - 1, -1, -1)).astype(np.uint8)
    return (bits * weights).sum(axis=2, dtype=np.uint8).reshape(h, w, ch)


def write_png(path: str, img: np.ndarray) -> None:
    """(H, W) or (H, W, C) uint8 or uint16 array (C 1-4) as an 8- or 16-bit PNG, filter type 0
    on every row (16-bit samples big-endian, as the specification stores them)."""
    a = np.asarray(img)
    if a.ndim == 2:
        a = a[..., None]
    if a.dtype not in (np.uint8, np.uint16) or a.ndim != 3 or a.shape[2] not in (1, 2, 3, 4):
        raise ValueError("write_png takes (H, W[, 1-4]) uint8 or uint16")
    h, w, ch = a.shape
    depth = 8 * a.dtype.itemsize
    ctype = {1: 0, 2: 4, 3: 2, 4: 6}[ch]
    body = np.ascontiguousarray(a.astype(">u2") if depth == 16 else a).view(np.uint8)
    rows = np.concatenate([np.zeros((h, 1), np.uint8), body.reshape(h, -1)], axis=1)

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    with open(path, "wb") as f:
        f.write(SIGNATURE + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, depth, ctype, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + chunk(b"IEND", b""))
