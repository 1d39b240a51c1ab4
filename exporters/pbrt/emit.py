"""Text of pbrt parameters and values (numpy on whole arrays for long lists)."""
from __future__ import annotations

import numpy as np

from ...core.scene import Blackbody, Spectrum, TextureRef

#: pbrt-v4 renamed these parameter types (pbrt-v4 --upgrade).
V4_TYPES = {"point": "point3", "vector": "vector3", "normal": "normal", "color": "rgb"}
V3_TYPES = {"point3": "point", "vector3": "vector", "normal3": "normal"}


def num(x) -> str:
    x = float(x)
    if not np.isfinite(x):
        raise ValueError(f"non-finite number {x} cannot be written to pbrt")
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    return f"{x:.9g}"


def nums(a) -> str:
    """Space-separated numbers of a whole array (numpy's vectorised shortest repr)."""
    a = np.asarray(a, dtype=np.float64).ravel()
    if a.size == 0:
        return ""
    if a.size <= 32:
        return " ".join(num(x) for x in a)
    if np.all(a == np.round(a)) and np.all(np.abs(a) < 2 ** 53):
        return " ".join(a.astype(np.int64).astype(str))
    return " ".join(a.astype(np.float32).astype(str))


def ints(a) -> str:
    return " ".join(np.asarray(a, dtype=np.int64).ravel().astype(str))


def string(s) -> str:
    """A quoted pbrt string; backslash and quote escaped (the readers of both versions unescape)."""
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


#: Prefixes of pbrt-v4's built-in spectrum names (pbrt-v4 src/pbrt/util/spectrum.cpp
#: ``namedSpectra``: metal-X-eta/k, glass-X, stdillum-X, illum-X, canon_eos_X ...).
PBRT_V4_NAMED_PREFIXES = ("metal-", "glass-", "stdillum-", "illum-", "canon_", "nikon_", "sony_")


class ParamList:
    """Collects ``"type name" [ value ]`` items for one statement."""

    def __init__(self, version: str):
        self.version = version
        self.items = []

    def add(self, ptype: str, name: str, text: str, bracket=True):
        if self.version == "pbrt-v4":
            ptype = V4_TYPES.get(ptype, ptype)
        else:
            ptype = V3_TYPES.get(ptype, ptype)
        self.items.append(f'"{ptype} {name}" [ {text} ]' if bracket else f'"{ptype} {name}" {text}')

    def float(self, name, v):
        self.add("float", name, num(v))

    def int(self, name, v):
        self.add("integer", name, str(int(v)))

    def bool(self, name, v):
        # pbrt-v3 reads bools as quoted strings only (rs_pbrt misreads a bare false); v4 bare.
        word = "true" if v else "false"
        self.add("bool", name, word if self.version == "pbrt-v4" else f'"{word}"')

    def string(self, name, v):
        self.add("string", name, string(v))

    def strings(self, name, vs):
        self.add("string", name, " ".join(string(v) for v in vs))

    def rgb(self, name, v):
        self.add("rgb", name, nums(v))

    def texture(self, name, tex):
        self.add("texture", name, string(tex))

    def __str__(self):
        return " ".join(self.items)

    def lines(self, indent="    "):
        return "".join("\n" + indent + it for it in self.items)


def _is_number(x) -> bool:
    return isinstance(x, (int, float, np.number)) and not isinstance(x, bool)


def v3_albedo_rgb(value, report=None, what="", location=None):
    """A sampled reflectance spectrum as the linear sRGB pbrt-v3 must be given, else ``value``.

    pbrt-v3's (default) RGB build turns a sampled spectrum into RGB with no white balance
    (``RGBSpectrum::FromSampled``: XYZ under the equal-energy illuminant E, then XYZToRGB), so a
    flat unit reflectance becomes (1.205, 0.948, 0.909): 1.2x red per diffuse bounce.  Mitsuba's
    RGB variants, like the canonical scene, read a reflectance spectrum under D65 (flat white
    stays white; emission spectra are not balanced in either, so those stay spectra).
    Measured: mitsuba-cbox (Mitsuba 3) -> pbrt-v3 at 64 px 32 spp, 27.1 dB (mean x1.20 red)
    -> 35.0 dB (x1.00) with only the Kd spectra written so; floor 35.1."""
    if _sampled(value):
        from ...core.formulas import spectra
        if report is not None:
            report.warn("approximated-spectrum", f"{what}: reflectance spectrum written as its D65 RGB for "
                                                 "pbrt-v3 (its RGB build reads spectra without white balance)",
                        location)
        return tuple(spectra.to_rgb(value, "reflectance"))
    return value


def _sampled(value) -> bool:
    return isinstance(value, Spectrum) and len(value.wavelengths) > 0


def spectrum_param(pl: ParamList, name: str, value, report=None, what="", location=None, float_ok=False,
                   albedo=False):
    """Write a canonical spectrum-valued Value as the right pbrt type; False if not expressible.
    ``albedo``: the value is a reflectance (see :func:`v3_albedo_rgb`, pbrt-v3 only)."""
    v4 = pl.version == "pbrt-v4"
    if albedo and not v4:
        value = v3_albedo_rgb(value, report, what or name, location)
    if isinstance(value, TextureRef):
        pl.texture(name, value.name)
    elif isinstance(value, tuple) and len(value) == 3 and all(_is_number(x) for x in value):
        pl.rgb(name, value)
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        if float_ok:
            pl.float(name, value)
        else:
            pl.rgb(name, (value, value, value))
    elif isinstance(value, Spectrum):
        if v4 and value.name.startswith(PBRT_V4_NAMED_PREFIXES):
            pl.add("spectrum", name, string(value.name))
        elif len(value.wavelengths):
            pairs = np.column_stack([value.wavelengths, value.values]).ravel()
            pl.add("spectrum", name, nums(pairs))
        else:
            if report is not None:
                report.warn("approximated-spectrum", f"{what} spectrum {value.name!r} has no data for "
                                                     f"{pl.version}; omitted", location)
            return False
    elif isinstance(value, Blackbody):
        if v4:
            pl.add("blackbody", name, num(value.temperature))
            if value.scale != 1.0:
                return ("scale", value.scale)
        else:
            pl.add("blackbody", name, f"{num(value.temperature)} {num(value.scale)}")
    else:
        return False
    return True


def float_param(pl: ParamList, name: str, value):
    if isinstance(value, TextureRef):
        pl.texture(name, value.name)
        return True
    if isinstance(value, Spectrum):
        return spectrum_param(pl, name, value)
    if isinstance(value, tuple):
        pl.float(name, sum(value) / len(value))
        return True
    pl.float(name, value)
    return True


def raw_param(pl: ParamList, name: str, param) -> None:
    """A source-record Param written back as read (type renamed for the target version)."""
    v = param.value
    t = param.type
    if isinstance(v, np.ndarray):
        pl.add(t, name, ints(v) if t == "integer" else nums(v))
    elif t == "bool":
        q = "" if pl.version == "pbrt-v4" else '"'
        pl.add(t, name, " ".join(f"{q}true{q}" if x else f"{q}false{q}" for x in v))
    else:
        pl.add(t, name, " ".join(string(x) for x in v))
