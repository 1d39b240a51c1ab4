"""Errors and the conversion report (no ``bpy``).

Every approximation, dropped feature and missing file is a warning with a
stable code (``WARNING_CODES``), a message and the source location.  Bad input
raises :class:`ConversionError`, which the CLI prints as
``PATH:LINE[:COL]: error: MESSAGE``.
"""
from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Optional

from .scene import Location

#: Stable warning codes.  Add new ones here, with a one-line meaning.
WARNING_CODES = {
    "unsupported-directive": "a statement the reader does not understand was kept verbatim and not converted",
    "unsupported-plugin": "an unknown plugin/type was kept as a pass-through record",
    "unsupported-feature": "a feature the target cannot express was dropped",
    "unsupported-parameter": "a parameter was ignored",
    "approximated-material": "a material was mapped to the nearest kind the target has",
    "approximated-light": "a light's units or shape were approximated",
    "approximated-texture": "a texture was approximated (baked, replaced by a constant)",
    "approximated-shape": "an analytic shape was tessellated for a target without it",
    "approximated-camera": "a camera feature was approximated",
    "approximated-spectrum": "a spectrum was reduced to RGB",
    "missing-file": "a referenced file was not found",
    "missing-definition": "an id or $parameter used is defined nowhere (a fragment meant to be included); "
                          "left out on request (skip_missing)",
    "degenerate-geometry": "degenerate triangles, NaN coordinates or bad indices were removed",
    "degenerate-frame": "a look-at with up parallel to the view direction; another up was chosen",
    "motion-dropped": "a motion transform was kept but not written",
    "default-target": "the target format was chosen from the output extension",
    "renamed": "a name was changed to be valid or unique in the target",
    "subdivided-mesh": "a subdivision surface was written refined for a target without the same scheme",
}


class ConversionError(Exception):
    """Bad input: carries the location for ``PATH:LINE[:COL]: error: MESSAGE``."""

    def __init__(self, message: str, location: Optional[Location] = None):
        super().__init__(message)
        self.message = message
        self.location = location

    def __str__(self) -> str:
        where = str(self.location) if self.location else "<input>"
        return f"{where}: error: {self.message}"


@dataclass
class Warning_:
    code: str
    message: str
    location: Optional[Location] = None
    phase: str = ""       # the report phase it was given in: "build" ones are about Blender's own view

    def as_dict(self) -> dict:
        d = {"code": self.code, "message": self.message}
        if self.location:
            d["location"] = str(self.location)
        if self.phase:
            d["phase"] = self.phase
        return d


@dataclass
class Report:
    source_path: str = ""
    source_format: str = ""
    target_format: str = ""
    target_path: str = ""
    seconds: dict = field(default_factory=dict)
    counts: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    _seen: set = field(default_factory=set, repr=False, compare=False)
    _phase: str = field(default="", repr=False, compare=False)

    def warn(self, code: str, message: str, location: Optional[Location] = None) -> None:
        if code not in WARNING_CODES:
            raise KeyError(f"unknown warning code {code!r}")
        key = (code, message, str(location) if location else "")
        if key not in self._seen:  # a set: a writer may warn once per instance of 25,000
            self._seen.add(key)
            self.warnings.append(Warning_(code, message, location, self._phase))

    @contextmanager
    def phase(self, name: str):
        t, outer = time.perf_counter(), self._phase
        self._phase = name
        try:
            yield
        finally:
            self._phase = outer
            self.seconds[name] = self.seconds.get(name, 0.0) + time.perf_counter() - t

    def as_dict(self) -> dict:
        return {
            "source": {"path": self.source_path, "format": self.source_format},
            "target": {"path": self.target_path, "format": self.target_format},
            "seconds": {k: round(v, 6) for k, v in self.seconds.items()},
            "counts": self.counts,
            "warnings": [w.as_dict() for w in self.warnings],
            "notes": self.notes,
        }


def scene_counts(scene) -> dict:
    """The report's counts for a canonical scene."""
    kinds: dict = {}
    for m in scene.materials.values():
        kinds[m.kind] = kinds.get(m.kind, 0) + 1
    lights: dict = {}
    for l in scene.lights:
        lights[l.kind] = lights.get(l.kind, 0) + 1
    for o in scene.objects:
        if o.emission is not None:
            lights["area"] = lights.get("area", 0) + 1
    if scene.world is not None:
        lights["world:" + scene.world.kind] = 1
    tris = 0
    for o in scene.objects:
        if o.shape is not None and o.shape.mesh in scene.meshes:
            tris += scene.meshes[o.shape.mesh].triangle_count()
    return {
        "objects": len(scene.objects),
        "instances": sum(1 for o in scene.objects if o.instance_of),
        "mesh_triangles": tris,
        "meshes": len(scene.meshes),
        "materials": kinds,
        "lights": lights,
        "textures": len(scene.textures),
        "media": len(scene.media),
    }
