"""LuxRender 1.x typed parameter text: ``"type name" [values]``."""
from __future__ import annotations

import numpy as np

from ...core.formulas import spectra
from ...core.scene import Blackbody, Param, Spectrum, TextureRef
from ...importers.luxcore.props import fmt_float


def nums(v) -> str:
    a = np.ravel(np.asarray(v, dtype=np.float64))
    if a.size > 16:     # mesh data: numpy's C float-to-text (shortest round-trip repr), no Python loop
        return " ".join(a.astype(str).tolist())
    return " ".join(fmt_float(x) for x in a)


def _ints(v) -> str:
    return " ".join(str(int(x)) for x in np.ravel(v))


class Out:
    """Text lines plus the textures invented on the way (blackbody, spectra)."""

    def __init__(self, report):
        self.lines: list = []
        self.report = report
        self.extra_textures: list = []     # text lines of Texture statements to put first
        self.names: set = set()
        self.out_dir = None                # where side files (.nk) go, and their list
        self.stem = "scene"
        self.written = None

    def add(self, line: str) -> None:
        self.lines.append(line)

    def text(self) -> str:
        return "\n".join(self.lines) + ("\n" if self.lines else "")


def param(ptype: str, name: str, values: str) -> str:
    return f'"{ptype} {name}" [{values}]'


def string(name: str, s: str) -> str:
    return param("string", name, '"' + str(s) + '"')


def raw(name: str, p: Param) -> str:
    """A source-record parameter as it was read."""
    v = p.value
    if isinstance(v, list):
        return param(p.type, name, " ".join('"' + str(x) + '"' for x in v))
    if p.type in ("integer", "bool"):
        return param(p.type, name, _ints(v))
    return param(p.type, name, nums(v))


def value(kind: str, name: str, v, out: Out, owner: str, mode: str = "") -> str:
    """A canonical Value as a ``color``/``float`` parameter or a ``texture`` reference."""
    if isinstance(v, TextureRef):
        return param("texture", name, '"' + v.name + '"')
    if isinstance(v, Blackbody):
        tname = f"{owner}_{name}_blackbody"
        out.extra_textures.append(f'Texture "{tname}" "color" "blackbody" '
                                  + param("float", "temperature", fmt_float(v.temperature)))
        if v.scale != 1.0:
            out.extra_textures.append(f'Texture "{tname}_scaled" "color" "scale" '
                                      + param("texture", "tex1", f'"{tname}"') + " "
                                      + param("color", "tex2", nums((v.scale,) * 3)))
            tname += "_scaled"
        return param("texture", name, '"' + tname + '"')
    if isinstance(v, Spectrum):
        out.report.warn("approximated-spectrum", f"{owner}.{name}: spectrum reduced to RGB for LuxRender")
        # mode "emission" for a light's L (as the LuxCore writer's emission): a reflectance
        # conversion made mitsuba-cbox's light 0.86x red, 1.05x green of LuxCore's
        v = spectra.to_rgb(v, mode or ("reflectance" if kind == "color" else "unbounded"))
    if kind == "color":
        if isinstance(v, (int, float, np.floating)):
            v = (float(v),) * 3
        return param("color", name, nums(v))
    if isinstance(v, tuple):
        v = float(np.mean(v))
    return param("float", name, fmt_float(float(v)))
