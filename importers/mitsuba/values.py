"""Mitsuba property values: numbers, colours, spectra, points and transforms.

Facts (Mitsuba 0.6 docs sec. 6.1; Mitsuba 3 docs "Scene XML file format"):
numbers may be separated by commas and/or spaces; ``<rgb>``/``<color>`` take
one or three numbers (linear); ``<srgb>`` (0.x) takes numbers or ``#rrggbb``
in sRGB encoding; ``<spectrum value="0.5">`` is a constant, ``value="400:0.1,
500:0.2"`` a tabulated spectrum, ``filename=`` a two-column ``.spd`` file;
``<blackbody temperature scale>`` (0.x) and ``<spectrum type="blackbody">``
(3) a Planckian emitter; ``<transform>`` children are applied in document
order, each one multiplying on the left.
"""
from __future__ import annotations

import os
import re

import numpy as np

from ...core.formulas import frames
from ...core.report import ConversionError
from ...core.scene import Blackbody, Location, Param, Spectrum
from .xmltree import ATTRS, CHILDREN, SOURCE, TAG, loc_of

_SEP = re.compile(r"[,\s]+")


def numbers(text: str, loc: Location, what: str = "value") -> list:
    text = (text or "").strip()
    if not text:
        return []
    try:
        # str.split() splits on the same whitespace as the separator pattern and is several
        # times faster; commas (also separators) are turned into spaces first
        return list(map(float, (text.replace(",", " ") if "," in text else text).split()))
    except ValueError:
        raise ConversionError(f"bad number list in {what}: {text!r}", loc)


def number(text: str, loc: Location, what: str = "value") -> float:
    try:
        return float(text)      # the common case, one plain number: no list built
    except (TypeError, ValueError):
        pass
    v = numbers(text, loc, what)
    if len(v) != 1:
        raise ConversionError(f"{what} needs one number, got {text!r}", loc)
    return v[0]


def integer(text: str, loc: Location) -> int:
    try:
        return int(text.strip())
    except (ValueError, AttributeError):
        f = number(text, loc, "integer")
        if f != int(f):
            raise ConversionError(f"integer value expected, got {text!r}", loc)
        return int(f)


def boolean(text: str, loc: Location) -> bool:
    t = (text or "").strip().lower()
    if t in ("true", "1", "yes"):
        return True
    if t in ("false", "0", "no"):
        return False
    raise ConversionError(f"boolean value expected (true/false), got {text!r}", loc)


def rgb(text: str, loc: Location) -> tuple:
    v = numbers(text, loc, "rgb")
    if len(v) == 1:
        return (v[0],) * 3
    if len(v) != 3:
        raise ConversionError(f"rgb needs 1 or 3 numbers, got {text!r}", loc)
    return tuple(v)


def srgb(text: str, loc: Location) -> tuple:
    from ...core.formulas import textures as texf
    t = (text or "").strip()
    if t.startswith("#"):
        h = t[1:]
        if len(h) != 6:
            raise ConversionError(f"bad hex colour {t!r}", loc)
        try:
            enc = [int(h[i:i + 2], 16) / 255.0 for i in (0, 2, 4)]
        except ValueError:
            raise ConversionError(f"bad hex colour {t!r}", loc)
    else:
        enc = list(rgb(t, loc))
    return tuple(float(x) for x in texf.srgb_to_linear(np.array(enc)))


def read_spd(path: str, loc: Location) -> Spectrum:
    """A two-column ``.spd`` file (wavelength nm, value; '#' comments)."""
    try:
        with open(path) as f:
            text = re.sub(r"#.*", "", f.read())
    except OSError:
        raise ConversionError(f"spectrum file {path!r} not found", loc)
    v = np.array(numbers(text, loc, os.path.basename(path)))
    if v.size % 2 or v.size == 0:
        raise ConversionError(f"spectrum file {path!r} needs wavelength/value pairs", loc)
    v = v.reshape(-1, 2)
    return Spectrum(v[:, 0].copy(), v[:, 1].copy())


def spectrum(node, loc: Location, find):
    """A ``<spectrum>`` property: float (constant), Spectrum (tabulated/file) or Blackbody."""
    a = node[ATTRS]
    if a.get("type") == "blackbody" or node[TAG] == "blackbody":
        sub = {c[ATTRS].get("name"): c[ATTRS].get("value") for c in node[CHILDREN]}
        temp = a.get("temperature", sub.get("temperature"))
        if temp is None:
            raise ConversionError("blackbody needs a temperature", loc)
        temp = temp.strip().rstrip("kK")
        return Blackbody(number(temp, loc, "temperature"), number(a.get("scale", sub.get("scale", "1")), loc))
    if "filename" in a:
        return read_spd(find(a["filename"]), loc)
    text = a.get("value", "")
    if node[CHILDREN] and not text:
        sub = {c[ATTRS].get("name"): c for c in node[CHILDREN]}
        if "value" in sub:
            text = sub["value"][ATTRS].get("value", "")
        elif "filename" in sub:
            return read_spd(find(sub["filename"][ATTRS].get("value", "")), loc)
    if ":" in text:
        try:    # each pair split once (str.split: the same separators as _SEP, and faster)
            pairs = [p.split(":") for p in text.replace(",", " ").split()]
            wl = np.array([float(p[0]) for p in pairs])
            val = np.array([float(p[1]) for p in pairs])
        except (ValueError, IndexError):
            raise ConversionError(f"bad spectrum {text!r} (expected wavelength:value pairs)", loc)
        return Spectrum(wl, val)
    v = numbers(text, loc, "spectrum")
    if len(v) == 1:
        return v[0]
    if len(v) == 3:        # 0.x allowed an RGB triple in a spectrum tag
        return tuple(v)
    raise ConversionError(f"bad spectrum value {text!r}", loc)


def _vec(node, loc, default=0.0, keys="xyz") -> list:
    """Three floats (a plain list: numpy costs more than it saves on three numbers)."""
    a = node[ATTRS]
    if "value" in a:
        v = numbers(a["value"], loc, node[TAG])
        if len(v) == 1:
            v = v * 3
        if len(v) != 3:
            raise ConversionError(f"<{node[TAG]}> value needs 1 or 3 numbers", loc)
        return v
    return [number(a[k], loc, k) if k in a else default for k in keys]


def point(node, loc) -> tuple:
    return tuple(float(x) for x in _vec(node, loc))


def rotation(axis, angle_deg: float, normalize: bool = True) -> np.ndarray:
    """Rotation by ``angle_deg`` about ``axis`` (right-handed, Rodrigues' formula).

    Mitsuba 0.6 normalises the axis (``Transform::rotate``); Mitsuba 2/3 uses it as
    given (checked against mitsuba 3.9.1: ``value="0.3, 1, 0.2"`` is not normalised),
    so a non-unit axis in a 3.x file gives a non-orthonormal matrix, reproduced here."""
    axis = np.asarray(axis, float)
    n = np.linalg.norm(axis)
    m = np.eye(4)
    if n == 0:
        return m
    x, y, z = axis / n if normalize else axis
    t = np.radians(angle_deg)
    c, s = np.cos(t), np.sin(t)
    m[:3, :3] = [[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                 [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                 [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]]
    return m


_EYE = np.eye(4)       # the start of every chain: each step multiplies into a new array
_EYE.flags.writeable = False


def transform(node, report) -> np.ndarray:
    """A ``<transform>`` element -> 4x4 matrix (children composed in document order)."""
    m = _EYE
    for c in node[CHILDREN]:
        try:        # an error is located at its step (the location made only then)
            loc = None
            tag, attrs = c[TAG], c[ATTRS]
            if tag == "translate":
                t = np.eye(4)
                t[:3, 3] = _vec(c, loc)
                m = t @ m
            elif tag == "scale":
                if "value" in attrs:
                    s = _vec(c, loc)
                else:
                    s = _vec(c, loc, default=1.0)
                m = np.diag([s[0], s[1], s[2], 1.0]) @ m
            elif tag == "rotate":
                if "value" in attrs:
                    axis = _vec(c, loc)
                else:
                    axis = _vec(c, loc, default=0.0)
                m = rotation(axis, number(attrs.get("angle", "0"), loc, "angle"), c[SOURCE].version[0] < 2) @ m
            elif tag == "matrix":
                text = attrs.get("value", "")
                v = numbers(text, loc, "matrix")
                if len(v) == 16:
                    t = np.array(v).reshape(4, 4)
                elif len(v) == 9:
                    t = np.eye(4)
                    t[:3, :3] = np.array(v).reshape(3, 3)
                else:
                    raise ConversionError(f"<matrix> needs 16 (or 9) numbers, got {len(v)}", loc)
                # t @ I is t itself, bit for bit, when t is finite and holds no negative zero (a -0
                # entry plus the +0 products of its row gives +0): the product is then skipped
                if m is _EYE and "-0" not in text and "-." not in text and "n" not in text and "N" not in text:
                    m = t
                else:
                    m = t @ m
            elif tag == "lookat":
                origin = numbers(attrs.get("origin", ""), loc, "origin")
                target = numbers(attrs.get("target", ""), loc, "target")
                if len(origin) != 3 or len(target) != 3:
                    raise ConversionError("<lookat> needs origin and target (3 numbers each)", loc)
                up = numbers(attrs.get("up", ""), loc, "up") or [0.0, 0.0, 0.0]
                try:
                    t, degenerate = frames.look_at(origin, target, up)
                except ValueError as e:
                    raise ConversionError(str(e), loc)
                if degenerate and "up" in attrs:
                    report.warn("degenerate-frame", "lookat up is parallel to the view direction", loc_of(c))
                m = t @ m
            else:
                raise ConversionError(f"unknown transform element <{tag}>", loc)
        except ConversionError as e:
            if e.location is None:
                e.location = loc_of(c)
            raise
    return m.copy() if m is _EYE else m


def parse_property(node, find, report) -> Param:
    """One property element -> ``Param(tag, python value)``; an error is located at the element
    (its location made only then: most properties never need one)."""
    try:
        return _property(node, find, report)
    except ConversionError as e:
        if e.location is None:
            e.location = loc_of(node)
        raise


def _property(node, find, report) -> Param:
    tag, a, loc = node[TAG], node[ATTRS], None
    if tag == "transform":
        return Param("transform", transform(node, report))
    if tag in ("point", "vector"):
        return Param(tag, point(node, loc))
    if tag == "blackbody":
        return Param("spectrum", spectrum(node, loc, find))
    if tag == "spectrum":
        return Param("spectrum", spectrum(node, loc, find))
    if "value" not in a:
        raise ConversionError(f"<{tag} name={a.get('name')!r}> has no value", loc)
    v = a["value"]
    if tag == "float":
        return Param("float", number(v, loc, a.get("name", "float")))
    if tag == "integer":
        return Param("integer", integer(v, loc))
    if tag == "boolean":
        return Param("boolean", boolean(v, loc))
    if tag == "string":
        return Param("string", v)
    if tag in ("rgb", "color"):
        return Param("rgb", rgb(v, loc))
    if tag == "srgb":
        return Param("rgb", srgb(v, loc))
    raise ConversionError(f"unknown property element <{tag}>", loc)
