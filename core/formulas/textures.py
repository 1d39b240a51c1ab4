"""Texture-coordinate conventions and procedural-texture scales.

Facts, checked with the ``mitsuba`` 3.9.1 package: Mitsuba's OBJ loader
stores ``(u, 1 - v)`` of the file's ``vt`` (obj.cpp), its PLY and
``.serialized`` loaders store uvs as written, and its bitmap lookup puts
uv (0, 0) at the image's top-left.  So Mitsuba's internal v points down
while the canonical (OpenGL / Blender / OBJ) v points up:
``v_canonical = 1 - v_mitsuba``.  Mitsuba's ``checkerboard`` returns
``color0`` where ``floor(2u) + floor(2v)`` is even (two checks per unit);
the canonical checkerboard (pbrt's) has one check per unit, ``tex1`` where
``floor(u) + floor(v)`` is even.

Domain: any finite uv.  Error bound: exact affine maps (one rounding per
operation).
"""
from __future__ import annotations

import numpy as np

#: Mitsuba checks per uv unit on each axis, relative to the canonical checkerboard.
MITSUBA_CHECKS_PER_UNIT = 2.0


def flip_v(uvs: np.ndarray) -> np.ndarray:
    """``(u, v) -> (u, 1 - v)``: Mitsuba mesh uvs (PLY, .serialized) <-> canonical. An involution."""
    out = np.array(uvs, dtype=np.float64, copy=True)
    out[:, 1] = 1.0 - out[:, 1]
    return out


def mitsuba_uv_transform_to_canonical(su: float, sv: float, du: float, dv: float) -> tuple:
    """Mitsuba ``to_uv`` (``uv' = S uv + d`` in Mitsuba's v-down space) -> canonical
    ``(uscale, vscale, udelta, vdelta)`` acting on v-up coordinates:
    ``v_c' = 1 - (sv (1 - v_c) + dv) = sv v_c + (1 - sv - dv)``."""
    return su, sv, du, 1.0 - sv - dv


def canonical_uv_transform_to_mitsuba(su: float, sv: float, du: float, dv: float) -> tuple:
    """Inverse of :func:`mitsuba_uv_transform_to_canonical` (the same form: it is an involution)."""
    return su, sv, du, 1.0 - sv - dv


def mitsuba_checkerboard_to_canonical(su: float, sv: float, du: float, dv: float) -> tuple:
    """A Mitsuba checkerboard's ``to_uv`` -> the canonical checkerboard mapping
    ``(uscale, vscale, udelta, vdelta)`` and ``swap`` (True: canonical tex1 is Mitsuba's color1).

    Canonical checks are at ``2 uv'`` (two Mitsuba checks per unit); the v flip
    ``floor(2 - 2v) = 1 - floor(2v)`` (v not on a check edge) flips the parity,
    so the colours swap."""
    su, sv, du, dv = mitsuba_uv_transform_to_canonical(su, sv, du, dv)
    k = MITSUBA_CHECKS_PER_UNIT
    return (k * su, k * sv, k * du, k * dv), True


def canonical_checkerboard_to_mitsuba(su: float, sv: float, du: float, dv: float) -> tuple:
    """Inverse of :func:`mitsuba_checkerboard_to_canonical`: Mitsuba ``to_uv`` (su, sv, du, dv),
    to be used with the colours swapped (Mitsuba color0 = canonical tex2)."""
    k = MITSUBA_CHECKS_PER_UNIT
    return canonical_uv_transform_to_mitsuba(su / k, sv / k, du / k, dv / k)


def srgb_to_linear(c):
    """sRGB-encoded values in [0, 1] -> linear (IEC 61966-2-1: ``c / 12.92`` below 0.04045,
    else ``((c + 0.055) / 1.055) ** 2.4``).  Used for Mitsuba 0.x ``<srgb>``. Exact to float64."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    """Inverse of :func:`srgb_to_linear` (``12.92 c`` below 0.0031308, else ``1.055 c^(1/2.4) - 0.055``)."""
    c = np.asarray(c, dtype=np.float64)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(np.maximum(c, 0), 1 / 2.4) - 0.055)


def luxrender_image_mapping_to_canonical(su: float, sv: float, du: float, dv: float) -> tuple:
    """LuxRender 1.x ``imagemap`` uv mapping -> canonical ``(uscale, vscale, udelta, vdelta)``.

    Fact (LuxRender 1.x ``UVMapping2D``: ``s = su u + du``, ``t = sv v + dv``; its image
    lookup puts t = 0 at the image's first (top) row, while Blender's v = 0 is the bottom
    row): the image row LuxRender reads at mesh v is Blender's ``v_img = 1 - t``, so
    ``v_img = (-sv) v + (1 - dv)``.  LuxBlend therefore wrote ``"float vscale" [-1]``
    for Blender-made uvs, which this maps to the identity (up to a whole-period shift
    ``vdelta = 1`` that repeat wrapping ignores).  An involution: the same function
    maps back.  Exact (one rounding in ``1 - dv``).
    """
    return su, -sv, du, 1.0 - dv


def canonical_image_mapping_to_luxrender(su: float, sv: float, du: float, dv: float) -> tuple:
    """Inverse of :func:`luxrender_image_mapping_to_canonical` (it is an involution)."""
    return luxrender_image_mapping_to_canonical(su, sv, du, dv)


def luxcore_image_mapping_to_canonical(su: float, sv: float, du: float, dv: float) -> tuple:
    """LuxCore ``imagemap`` with ``uvmapping2d`` (``uvscale``, ``uvdelta``) -> canonical mapping:
    the same reversal as LuxRender 1.x (:func:`luxrender_image_mapping_to_canonical`).

    Fact, measured with pyluxcore 2.11.2 (tests/test_lux_render.py): a quad whose mesh uv has
    v = 1 at its top edge, textured with an image whose top rows are white, shows the white
    rows at the quad's *bottom*: LuxCore reads the file's first row at v = 0.  An involution."""
    return luxrender_image_mapping_to_canonical(su, sv, du, dv)


def canonical_image_mapping_to_luxcore(su: float, sv: float, du: float, dv: float) -> tuple:
    """Inverse of :func:`luxcore_image_mapping_to_canonical` (the same involution)."""
    return luxrender_image_mapping_to_canonical(su, sv, du, dv)


#: LuxCore's image channel names (``imagemap`` ``channel``) -> the one value per texel it reads.
LUX_CHANNELS = ("red", "green", "blue", "alpha", "mean", "colored_mean")


def select_image_channel(rgba: np.ndarray, channel: str, gamma: float = 1.0) -> np.ndarray:
    """One float per texel of an image as LuxCore's ``imagemap`` reads it with ``channel``.

    ``rgba``: (H, W, 4) encoded values in [0, 1] (an 8-bit file / 255).  LuxCore raises the
    colour channels to ``gamma`` and leaves alpha as stored; ``mean`` is the mean of the three
    decoded colour channels, ``colored_mean`` their luminance 0.212671 r + 0.715160 g +
    0.072169 b (LuxCore ``Spectrum::Y``).  Measured with pyluxcore 2.11.2 on a matte whose kd is
    the channel of an 8x8 RGBA PNG (255, 64, 128, 128) under a constant white light: alpha
    0.4995 at gamma 2.2 and 0.4991 at 1 (128/255 = 0.502), green 0.0468 at 2.2 ((64/255)^2.2 =
    0.0477), mean 0.4212 (0.4224), colored_mean 0.2615 (0.2626).
    Domain: gamma > 0; ``channel`` in LUX_CHANNELS.  Returns linear values (float64), exact up
    to one pow and three products per texel."""
    a = np.asarray(rgba, dtype=np.float64)
    if channel == "alpha":
        return a[..., 3].copy()
    rgb = np.power(np.clip(a[..., :3], 0.0, None), gamma)
    if channel in ("red", "green", "blue"):
        return rgb[..., "rgb".index(channel[0])]
    if channel == "mean":
        return rgb.mean(axis=-1)
    if channel == "colored_mean":
        return rgb @ np.array([0.212671, 0.715160, 0.072169])
    raise ValueError(f"unknown image channel {channel!r}")
