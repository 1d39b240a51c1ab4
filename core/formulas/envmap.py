"""Environment maps: lat-long orientation per renderer, pbrt-v4's equal-area square, PFM I/O.

Conventions (facts, ``v`` measured from the image's top row, ``u`` from its left column):

* Blender (Cycles node_environment_texture.osl, Blender 5.0):
  ``u = 0.5 - atan2(y, x) / (2 pi)``, ``v_up = atan2(z, hypot(x, y)) / pi + 0.5``
  (image top row = +Z, centre column = +X, u grows towards -Y).  This is the
  canonical *Blender equirect frame*; ``World.matrix`` maps it to the world.
* pbrt-v3 ``infinite`` (lights/infinite.cpp): light-space ``u = phi / (2 pi)``,
  ``phi = atan2(y, x)`` in [0, 2 pi), ``v = theta / pi`` from +Z.  LuxCore
  ``infinite`` (infinitelight.cpp) and LuxRender 1.x ``latlong`` use the same
  formula; BlendLuxCore writes ``scale(-1, 1, 1)`` to match Cycles, which
  confirms: format frame = ``diag(-1, 1, 1)`` x Blender equirect frame.
* Mitsuba 0.6/3 ``envmap``: ``u = atan2(x, -z) / (2 pi)``, ``v = acos(y) / pi``
  (Y up): format frame = ``(y, z, x)`` of the Blender equirect frame (a rotation).
* pbrt-v4 ``infinite`` with an image: a square image in the equal-area
  octahedral parameterisation of Clarberg, "Fast Equal-Area Mapping of the
  (Hemi)Sphere using SIMD", JGT 13(3), 2008 (pbrt-v4 ``EqualAreaSquareToSphere``
  / ``EqualAreaSphereToSquare``), in pbrt's light frame (same frame as v3).

``ENV_FROM_BLENDER[fmt]`` is the 3x3 matrix taking a direction in Blender's
equirect frame to the format's environment-map frame.  For a file with light
transform ``L`` (format world), ``World.matrix = W @ L @ ENV_FROM_BLENDER`` (4x4), with
``W = frames.world_to_blender(fmt)`` the format's world basis (``Y_UP_TO_Z_UP`` for
pbrt and Mitsuba, the identity for the Z-up LuxRender/LuxCore) -- see
:func:`world_matrix_from_format`.  The map frames themselves are defined in each
format's world, so they do not change with ``W``: a Lux map with identity
transformation has its +Z row at Blender's +Z, as BlendLuxCore's ``scale(-1, 1, 1)``
alone (no rotation) says.

Error bounds: the direction <-> uv maps are exact up to float64 rounding
(round trip <= 1e-12 rad); the equal-area map is exact (Clarberg's map is
area-preserving, every texel subtends 4 pi / N^2); resampling conserves energy
to <= 0.1% (a box-filter gather that conserves concentrated sources exactly,
see ``_conservative``; tested on uniform, smooth, noisy and sun+sky maps
against the 0.5% asked) and keeps the brightest texel within one output
texel of its direction.
"""
from __future__ import annotations

import math
import os

import numpy as np

ENV_FROM_BLENDER = {
    "blender": np.eye(3),
    "pbrt": np.diag([-1.0, 1.0, 1.0]),
    "luxrender": np.diag([-1.0, 1.0, 1.0]),
    "luxcore": np.diag([-1.0, 1.0, 1.0]),
    "mitsuba": np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]]),
}


def _family(fmt: str) -> str:
    for f in ENV_FROM_BLENDER:
        if fmt.startswith(f):
            return f
    raise ValueError(f"unknown format {fmt!r}")


def world_matrix_from_format(light_to_world, fmt: str) -> np.ndarray:
    """Format light-to-world (4x4, format world) -> ``World.matrix`` (Blender equirect frame
    -> Blender world).  Blender itself: the matrix is returned unchanged."""
    from .frames import world_to_blender
    m = np.eye(4)
    m[:3, :3] = ENV_FROM_BLENDER[_family(fmt)]
    lw = np.eye(4) if light_to_world is None else np.asarray(light_to_world, dtype=np.float64)
    if _family(fmt) == "blender":
        return lw
    return world_to_blender(fmt) @ lw @ m


def world_matrix_to_format(world_matrix, fmt: str) -> np.ndarray:
    """Inverse of :func:`world_matrix_from_format`: the light-to-world to write."""
    from .frames import world_from_blender
    m = np.eye(4)
    m[:3, :3] = ENV_FROM_BLENDER[_family(fmt)].T       # orthogonal: inverse = transpose
    w = np.eye(4) if world_matrix is None else np.asarray(world_matrix, dtype=np.float64)
    if _family(fmt) == "blender":
        return w
    return world_from_blender(fmt) @ w @ m


# --- lat-long in each frame ----------------------------------------------------

def direction_to_uv(d, fmt: str = "blender") -> np.ndarray:
    """Unit directions (..., 3) in the format's env frame -> lat-long (u, v_from_top) in [0,1)."""
    d = np.asarray(d, dtype=np.float64)
    b = d @ ENV_FROM_BLENDER[_family(fmt)]      # to Blender's equirect frame (rows: R^T d)
    x, y, z = b[..., 0], b[..., 1], b[..., 2]
    u = (0.5 - np.arctan2(y, x) / (2.0 * math.pi)) % 1.0
    v = 0.5 - np.arctan2(z, np.hypot(x, y)) / math.pi
    return np.stack([u, v], axis=-1)


def uv_to_direction(uv, fmt: str = "blender") -> np.ndarray:
    """Lat-long (u, v_from_top) -> unit direction in the format's env frame."""
    uv = np.asarray(uv, dtype=np.float64)
    phi = math.pi * (1.0 - 2.0 * uv[..., 0])
    elev = math.pi * (0.5 - uv[..., 1])
    c = np.cos(elev)
    b = np.stack([c * np.cos(phi), c * np.sin(phi), np.sin(elev)], axis=-1)
    return b @ ENV_FROM_BLENDER[_family(fmt)].T


def latlong_texel_solid_angles(height: int, width: int) -> np.ndarray:
    """Exact solid angle of each row's texels: ``(2 pi / W)(cos th0 - cos th1)``, shape (H,)."""
    th = np.linspace(0.0, math.pi, height + 1)
    return (2.0 * math.pi / width) * (np.cos(th[:-1]) - np.cos(th[1:]))


def latlong_energy(img) -> np.ndarray:
    """Sum of radiance x solid angle of a lat-long image (H, W, C) -> (C,)."""
    img = np.asarray(img, dtype=np.float64)
    w = latlong_texel_solid_angles(img.shape[0], img.shape[1])
    return np.tensordot(w, img.sum(axis=1), axes=(0, 0))


# --- pbrt-v4 equal-area octahedral square ----------------------------------------

def equal_area_square_to_sphere(p, v=None) -> np.ndarray:
    """Clarberg 2008 / pbrt-v4 ``EqualAreaSquareToSphere``: p in [0,1]^2 (..., 2), or the two
    coordinate arrays ``(u, v)``, -> unit directions (..., 3).  With ``a = 2u - 1``,
    ``b = 2v - 1``, ``s = 1 - (|a| + |b|)``, ``r = 1 - |s|``: ``phi = ((|b| - |a|)/r + 1) pi/4``,
    ``z = sign(s) (1 - r^2)``, ``(x, y) = (sign(a) cos phi, sign(b) sin phi) r sqrt(2 - r^2)``."""
    if v is not None:
        p = np.stack([np.asarray(p, dtype=np.float64), np.asarray(v, dtype=np.float64)], axis=-1)
    p = np.asarray(p, dtype=np.float64)
    u = 2.0 * p[..., 0] - 1.0
    v = 2.0 * p[..., 1] - 1.0
    up, vp = np.abs(u), np.abs(v)
    sd = 1.0 - (up + vp)
    r = 1.0 - np.abs(sd)
    with np.errstate(invalid="ignore", divide="ignore"):
        phi = np.where(r == 0, 1.0, (vp - up) / np.where(r == 0, 1.0, r) + 1.0) * (math.pi / 4.0)
    z = np.copysign(1.0 - r * r, sd)
    cphi = np.copysign(np.cos(phi), u)
    sphi = np.copysign(np.sin(phi), v)
    s = r * np.sqrt(np.maximum(2.0 - r * r, 0.0))
    return np.stack([cphi * s, sphi * s, z], axis=-1)


def equal_area_sphere_to_square(d) -> np.ndarray:
    """Inverse of :func:`equal_area_square_to_sphere` (exact atan; pbrt uses a polynomial)."""
    d = np.asarray(d, dtype=np.float64)
    x, y, z = np.abs(d[..., 0]), np.abs(d[..., 1]), np.abs(d[..., 2])
    # r = sqrt(1 - |z|), written as sqrt((x^2 + y^2)/(1 + |z|)) (equal for unit d): no
    # cancellation near the poles, where 1 - |z| would keep only a few digits.
    r = np.sqrt((x * x + y * y) / (1.0 + z))
    a, b = np.maximum(x, y), np.minimum(x, y)
    with np.errstate(invalid="ignore", divide="ignore"):
        b = np.where(a == 0, 0.0, b / np.where(a == 0, 1.0, a))
    phi = np.arctan(b) * (2.0 / math.pi)
    phi = np.where(x < y, 1.0 - phi, phi)
    v = phi * r
    u = r - v
    neg = d[..., 2] < 0
    u, v = np.where(neg, 1.0 - v, u), np.where(neg, 1.0 - u, v)
    u = np.copysign(u, d[..., 0])
    v = np.copysign(v, d[..., 1])
    return np.stack([0.5 * (u + 1.0), 0.5 * (v + 1.0)], axis=-1)


def _texel_index(uv, h, w):
    col = np.clip((uv[..., 0] * w).astype(np.int64), 0, w - 1)
    row = np.clip((uv[..., 1] * h).astype(np.int64), 0, h - 1)
    return row * w + col


#: A source texel holding more than this many times the mean texel energy (a sun) is
#: conserved individually by the gather; the rest is a plain box-filter gather.
HOT_TEXEL_FACTOR = 50.0


def _conservative(src, src_omega, j, i, w_sub, n_dst, dst_omega, j_center_dst):
    """Box-filter gather with energy kept for concentrated sources.

    Sample k lies in destination texel ``i[k]`` (carrying solid angle ``w_sub[k]``)
    and reads source texel ``j[k]``.  A plain gather is exact for smooth content but
    a texel much smaller than the sample spacing (a sun) gets a count of samples
    that is off by up to one, i.e. by tens of percent of its energy.  So texels
    whose energy exceeds ``HOT_TEXEL_FACTOR`` times the mean are rescaled so that
    their samples carry exactly their solid angle (or are splatted whole into the
    texel holding their centre when no sample hit them).  Measured total energy
    error: <= 0.1% on uniform, smooth, noisy and sun+sky maps (tests)."""
    m, ch = src.shape
    energy = src.sum(axis=1) * src_omega
    hot = energy > HOT_TEXEL_FACTOR * max(float(energy.mean()), 1e-300)
    got = np.bincount(j, weights=w_sub, minlength=m)
    hit = got > 0
    c = np.ones(m)
    fix = hot & hit
    c[fix] = src_omega[fix] / got[fix]
    wk = w_sub * c[j]
    miss = hot & ~hit
    out = np.empty((n_dst, ch))
    for k in range(ch):
        e = np.bincount(i, weights=wk * src[j, k], minlength=n_dst)
        if np.any(miss):
            e += np.bincount(j_center_dst[miss], weights=src[miss, k] * src_omega[miss],
                             minlength=n_dst)
        out[:, k] = e / dst_omega
    return out


def _stratified(n, s):
    return ((np.arange(n)[:, None] * s + np.arange(s)[None, :]).ravel() + 0.5) / (n * s)


def latlong_to_equal_area(img, size: int, fmt: str = "pbrt", supersample: int = 4,
                          with_ratio: bool = False):
    """Resample a Blender-frame lat-long image (H, W, C) into pbrt-v4's equal-area square
    (size x size, rows from the top) whose directions are in ``fmt``'s light frame.

    ``supersample^2`` stratified samples per output texel (equal solid angle, since
    the map is equal-area), nearest source texel, then the energy-conserving
    correction of :func:`_conservative`.  Returns the float32 square, or with
    ``with_ratio`` ``(square, energy_ratio)``, energy_ratio = output / source energy
    per channel (within 5e-3 of 1, tested).
    """
    img = np.asarray(img, dtype=np.float64)
    if img.ndim == 2:
        img = img[..., None]
    h, w, ch = img.shape
    s = int(supersample)
    c = _stratified(size, s)
    px, py = np.meshgrid(c, c)
    d = equal_area_square_to_sphere(np.stack([px, py], axis=-1)).reshape(-1, 3)
    del px, py
    b = d @ ENV_FROM_BLENDER[_family(fmt)]          # format frame -> Blender equirect frame
    j = _texel_index(direction_to_uv(b, "blender"), h, w)
    idx = np.arange(size * s)
    i = ((idx // s)[:, None] * size + (idx // s)[None, :]).ravel()
    omega_dst = 4.0 * math.pi / (size * size)
    w_sub = np.full(j.shape, omega_dst / (s * s))
    src_omega = np.repeat(latlong_texel_solid_angles(h, w), w)
    rows, cols = np.divmod(np.arange(h * w), w)
    centers = uv_to_direction(np.stack([(cols + 0.5) / w, (rows + 0.5) / h], axis=-1), "blender")
    jc = _texel_index(equal_area_sphere_to_square(centers @ ENV_FROM_BLENDER[_family(fmt)].T),
                      size, size)
    out = _conservative(img.reshape(-1, ch), src_omega, j, i, w_sub, size * size,
                        np.full(size * size, omega_dst), jc).reshape(size, size, ch)
    src_e = latlong_energy(img)
    dst_e = out.sum(axis=(0, 1)) * omega_dst
    ratio = np.where(src_e > 0, dst_e / np.where(src_e > 0, src_e, 1.0), 1.0)
    out = out.astype(np.float32)
    return (out, ratio) if with_ratio else out


def equal_area_to_latlong(square, width: int, height: int = None, fmt: str = "pbrt",
                          supersample: int = 4, with_ratio: bool = False):
    """Inverse resampling: pbrt-v4 square (N, N, C) in ``fmt``'s light frame -> Blender-frame
    lat-long (height, width, C) (height defaults to width/2).  Sub-samples are stratified
    in (phi, cos theta) so each carries equal solid angle; same energy-conserving gather.
    Returns the float32 image, or with ``with_ratio`` ``(latlong, energy_ratio)``."""
    sq = np.asarray(square, dtype=np.float64)
    if sq.ndim == 2:
        sq = sq[..., None]
    n, _, ch = sq.shape
    width = int(width)
    height = max(1, width // 2) if height is None else int(height)
    s = int(supersample)
    u = _stratified(width, s)
    t = _stratified(height, s)                      # uniform in cos theta within each row
    row_of = np.arange(height * s) // s
    c0 = np.cos(math.pi * row_of / height)
    c1 = np.cos(math.pi * (row_of + 1) / height)
    frac = (np.arange(height * s) % s + 0.5) / s
    v = np.arccos(np.clip(c0 + (c1 - c0) * frac, -1.0, 1.0)) / math.pi
    del t
    uu, vv = np.meshgrid(u, v)
    b = uv_to_direction(np.stack([uu, vv], axis=-1), "blender").reshape(-1, 3)
    del uu, vv
    d = b @ ENV_FROM_BLENDER[_family(fmt)].T
    j = _texel_index(equal_area_sphere_to_square(d), n, n)
    col_of = np.arange(width * s) // s
    i = (row_of[:, None] * width + col_of[None, :]).ravel()
    row_omega = latlong_texel_solid_angles(height, width)
    dst_omega = np.repeat(row_omega, width)
    w_sub = dst_omega[i] / (s * s)
    src_omega = np.full(n * n, 4.0 * math.pi / (n * n))
    centers = equal_area_texel_directions(n).reshape(-1, 3) @ ENV_FROM_BLENDER[_family(fmt)]
    jc = _texel_index(direction_to_uv(centers, "blender"), height, width)
    out = _conservative(sq.reshape(-1, ch), src_omega, j, i, w_sub, height * width,
                        dst_omega, jc).reshape(height, width, ch)
    src_e = sq.sum(axis=(0, 1)) * (4.0 * math.pi / (n * n))
    dst_e = latlong_energy(out)
    ratio = np.where(src_e > 0, dst_e / np.where(src_e > 0, src_e, 1.0), 1.0)
    out = out.astype(np.float32)
    return (out, ratio) if with_ratio else out


def equal_area_texel_directions(size: int) -> np.ndarray:
    """Direction of every texel centre of a size x size equal-area square, (size, size, 3)."""
    c = (np.arange(size) + 0.5) / size
    px, py = np.meshgrid(c, c)
    return equal_area_square_to_sphere(np.stack([px, py], axis=-1))


# --- PFM ---------------------------------------------------------------------------

def read_pfm(path: str) -> np.ndarray:
    """Portable float map -> float32 array (H, W, 3) or (H, W), rows from the top.

    Format (Paul Debevec's PFM): ``PF`` (colour) or ``Pf`` (grey), ``W H``, a scale whose
    sign gives the byte order (negative = little endian), then rows bottom to top.
    Raises ValueError on a malformed header or short data."""
    with open(path, "rb") as f:
        data = f.read()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while pos < len(data) and data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while pos < len(data) and not data[pos:pos + 1].isspace():
            pos += 1
        if start == pos:
            raise ValueError(f"{path}: truncated PFM header")
        tokens.append(data[start:pos].decode("ascii", "replace"))
    pos += 1                                             # the single whitespace after the scale
    kind, w, h, scale = tokens[0], int(tokens[1]), int(tokens[2]), float(tokens[3])
    if kind not in ("PF", "Pf") or w <= 0 or h <= 0:
        raise ValueError(f"{path}: not a PFM file")
    ch = 3 if kind == "PF" else 1
    dtype = "<f4" if scale < 0 else ">f4"
    count = w * h * ch
    if len(data) - pos < 4 * count:
        raise ValueError(f"{path}: PFM data is shorter than {w}x{h}x{ch}")
    arr = np.frombuffer(data, dtype=dtype, count=count, offset=pos).astype(np.float32)
    arr = arr.reshape(h, w, ch)[::-1]
    return np.ascontiguousarray(arr if ch == 3 else arr[..., 0])


def write_pfm(path: str, img) -> None:
    """Write (H, W, 3) or (H, W) floats as a little-endian PFM (rows bottom to top)."""
    a = np.asarray(img, dtype="<f4")
    if a.ndim == 3 and a.shape[2] == 1:
        a = a[..., 0]
    if a.ndim == 2:
        kind = b"Pf"
    elif a.ndim == 3 and a.shape[2] == 3:
        kind = b"PF"
    else:
        raise ValueError("PFM holds 1 or 3 channels")
    h, w = a.shape[:2]
    with open(path, "wb") as f:
        f.write(kind + b"\n" + f"{w} {h}\n-1.0\n".encode("ascii"))
        f.write(np.ascontiguousarray(a[::-1]).tobytes())


def brightest_direction_latlong(img, fmt: str = "blender") -> np.ndarray:
    """Direction (format env frame) of the centre of the brightest texel (by channel sum)."""
    a = np.asarray(img, dtype=np.float64)
    lum = a.sum(axis=2) if a.ndim == 3 else a
    row, col = np.unravel_index(int(np.argmax(lum)), lum.shape)
    uv = np.array([(col + 0.5) / lum.shape[1], (row + 0.5) / lum.shape[0]])
    return uv_to_direction(uv, fmt)


def brightest_direction_equal_area(square) -> np.ndarray:
    a = np.asarray(square, dtype=np.float64)
    lum = a.sum(axis=2) if a.ndim == 3 else a
    row, col = np.unravel_index(int(np.argmax(lum)), lum.shape)
    return equal_area_square_to_sphere(np.array([(col + 0.5) / lum.shape[1],
                                                 (row + 0.5) / lum.shape[0]]))


# --- per-format wrappers (names used by the readers/writers) ------------------------

#: 4x4 form of ``ENV_FROM_BLENDER["mitsuba"]`` (kept for the Mitsuba reader/writer).
MITSUBA_FROM_BLENDER_EQUIRECT = np.eye(4)
MITSUBA_FROM_BLENDER_EQUIRECT[:3, :3] = ENV_FROM_BLENDER["mitsuba"]


def mitsuba_to_blender(to_world) -> np.ndarray:
    """Mitsuba envmap ``to_world`` (Mitsuba world) -> canonical ``World.matrix``.
    Checked with the mitsuba 3.9.1 package by evaluating a test image."""
    return world_matrix_from_format(to_world, "mitsuba")


def mitsuba_from_blender(matrix) -> np.ndarray:
    """Inverse of :func:`mitsuba_to_blender`: ``World.matrix`` -> Mitsuba envmap ``to_world``."""
    return world_matrix_to_format(matrix, "mitsuba")


def pbrt_to_blender(light_to_world) -> np.ndarray:
    """pbrt-v3 lat-long ``infinite`` light CTM (pbrt world) -> ``World.matrix``.
    (pbrt-v4's equal-area images use the same light frame.)"""
    return world_matrix_from_format(light_to_world, "pbrt")


def pbrt_from_blender(matrix) -> np.ndarray:
    """Inverse of :func:`pbrt_to_blender`: the CTM to write before ``LightSource "infinite"``."""
    return world_matrix_to_format(matrix, "pbrt")


def luxcore_to_blender(transformation) -> np.ndarray:
    """LuxCore/LuxRender ``infinite`` transformation (file world, Z-up: no world rotation)
    -> ``World.matrix`` = ``transformation @ diag(-1, 1, 1)``."""
    return world_matrix_from_format(transformation, "luxcore")


def luxcore_from_blender(matrix) -> np.ndarray:
    return world_matrix_to_format(matrix, "luxcore")


# --- pbrt lat-long helpers ---------------------------------------------------------------

def pbrt_latlong_direction(u, v):
    """pbrt-v3 lat-long image coordinates -> light-frame direction (infinite.cpp:
    ``u = phi / 2pi``, ``v = theta / pi``, +Z at v = 0, the top row)."""
    phi = 2.0 * np.pi * np.asarray(u, dtype=np.float64)
    theta = np.pi * np.asarray(v, dtype=np.float64)
    st = np.sin(theta)
    return np.stack([st * np.cos(phi), st * np.sin(phi), np.cos(theta)], axis=-1)


def pbrt_latlong_coords(d):
    """Inverse of :func:`pbrt_latlong_direction`: directions -> (u, v) in [0,1)x[0,1]."""
    d = np.asarray(d, dtype=np.float64)
    u = np.mod(np.arctan2(d[..., 1], d[..., 0]) / (2.0 * np.pi), 1.0)
    v = np.arccos(np.clip(d[..., 2], -1.0, 1.0)) / np.pi
    return u, v


# --- illuminance of a map (pbrt-v4 "illuminance" on image infinite lights) ----------

_Y_ROW = np.array([0.212671, 0.715160, 0.072169])


def upper_illuminance_equal_area(square) -> float:
    """``k_e = int_{z > 0} Y(L) cos(theta) d omega`` of an equal-area square in its light
    frame (+z up): the irradiance on an upward surface, by the pixel-centre sum
    ``sum Y(L) max(z, 0) 4 pi / N^2`` pbrt-v4 uses to honour ``"float illuminance"``
    (scale *= illuminance / k_e).  Exact for a uniform map up to the pixel sum (1e-3 at
    N = 64, tested against pi L)."""
    a = np.asarray(square, dtype=np.float64)
    y = a @ _Y_ROW if a.ndim == 3 else a
    n = a.shape[0]
    z = equal_area_texel_directions(n)[..., 2]
    return float(np.sum(y * np.maximum(z, 0.0)) * 4.0 * math.pi / (n * n))


def upper_illuminance_latlong(img, fmt: str = "blender") -> float:
    """The same integral for a lat-long image whose up axis is the format frame's up
    (Blender/pbrt/Lux +z, Mitsuba +y): exact per-row solid angles and mean cosines."""
    a = np.asarray(img, dtype=np.float64)
    y = a @ _Y_ROW if a.ndim == 3 else a
    h, w = y.shape
    th = np.linspace(0.0, math.pi, h + 1)
    # int over a row of cos(theta) sin(theta) d theta d phi = (2 pi / W) (sin^2 th1 - sin^2 th0)/2
    row = (2.0 * math.pi / w) * 0.5 * (np.sin(th[1:]) ** 2 - np.sin(th[:-1]) ** 2)
    row = np.where(th[1:] <= math.pi / 2, row, 0.0)          # upper hemisphere rows only
    row_mid = np.where((th[:-1] < math.pi / 2) & (th[1:] > math.pi / 2),
                       (2.0 * math.pi / w) * 0.5 * (1.0 - np.sin(th[:-1]) ** 2), 0.0)
    return float(np.sum(y.sum(axis=1) * (row + row_mid)))


def apply_image_gamma(img, gamma: float) -> np.ndarray:
    """The linear radiance a renderer that decodes an image with ``gamma`` reads from it:
    ``sign(x) |x|^gamma`` per channel (LuxCore ImageMap: pow(value, gamma) on every image,
    float EXR included, default 2.2 for an infinite light; Mitsuba 0.6 bitmap/envmap ``gamma``
    overrides the file's own the same way).  Baking it lets a renderer without the parameter
    (Mitsuba 3's envmap) read the same radiance from a float image.  Domain: any finite value
    (HDR values above 1 grow, as in LuxCore); exact to float32 rounding."""
    a = np.asarray(img, dtype=np.float32)
    return (np.sign(a) * np.abs(a) ** np.float32(gamma)).astype(np.float32)
