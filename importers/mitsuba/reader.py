"""Mitsuba scene reader (0.4, 0.5, 0.6 camelCase and 2.x/3.x snake_case), no ``bpy``.

``read(path, report, options) -> Scene``.  Options: ``search_paths`` (extra
folders for files), ``defaults`` (``$name`` overrides, as ``mitsuba -D``),
``skip_missing_meshes`` (a missing mesh file is a warning and its shape is
skipped, instead of an error), ``skip_missing`` (for a fragment meant to be
included: a missing mesh file skips its shape, a ``<ref>`` to an unknown id
is dropped from its parent, an undefined ``$name`` leaves its property unset;
each a located ``missing-definition`` / ``missing-file`` warning; without it
each is a located error, as Mitsuba gives).

Flow: :mod:`.xmltree` parses the XML with locations and resolves includes,
defaults, substitutions and camelCase names; :mod:`.objects` turns nodes
into typed objects with references resolved; the plugin modules map them to
the canonical scene; every object keeps its untouched source record.
"""
from __future__ import annotations

import gc
import os

from ...core.report import ConversionError
from ...core.scene import Scene
from . import bsdfs, emitters, media, objects, sensors, shapes, textures
from .xmltree import CHILDREN, OBJECT_TAGS, SOURCE, TAG, Resolver, format_name, loc_of


class Context:
    def __init__(self, scene, report, resolver, fmt):
        self.scene, self.report, self.resolver, self.fmt = scene, report, resolver, fmt
        self.material_names: dict = {}
        self.texture_names: dict = {}
        self.medium_names: dict = {}
        self.group_names: dict = {}
        self.mesh_names: dict = {}
        self.prefetched: dict = {}     # (realpath, shape_index) -> Mesh read ahead
        self.pending_normals: list = []   # meshes that get Mitsuba's computed vertex normals
        self._name_hint: dict = {}     # (table id, base) -> the index of the last name given

    def unique_name(self, table: dict, base: str) -> str:
        """``Scene.unique_name`` (``base``, ``base.002``, ...: the first one free) without trying
        again, for the n-th anonymous ``diffuse``, the n - 1 names taken before it: tables only
        grow during a read, so every name below the last one given is still taken."""
        key = (id(table), base)
        i = self._name_hint.get(key, 1)
        name = base if i == 1 else f"{base}.{i:03d}"
        while name in table:
            i += 1
            name = f"{base}.{i:03d}"
        self._name_hint[key] = i
        return name

    def warn(self, code, message, loc=None):
        self.report.warn(code, message, loc)

    def file(self, obj, key: str = "filename") -> str:
        return objects.filename(obj, self, key)


def read(path: str, report, options: dict | None = None) -> Scene:
    # The read allocates thousands of small objects that all live until it ends and form no
    # garbage cycles; the cyclic collector, triggered every 700 allocations, would traverse
    # them again and again (12-15 % of a small scene's import, measured): paused meanwhile.
    paused = gc.isenabled()
    gc.disable()
    try:
        return _read(path, report, options)
    finally:
        if paused:
            gc.enable()


def _read(path: str, report, options: dict | None) -> Scene:
    options = dict(options or {})
    resolver = Resolver(report, options)
    with report.phase("parse"):
        root = resolver.load(path)
        built = objects.Built()
        top = []
        for node in root[CHILDREN]:
            if node[TAG] not in OBJECT_TAGS and node[TAG] != "spectrum":
                raise ConversionError(f"unexpected element <{node[TAG]}> at scene level", loc_of(node))
            top.append(objects.build(node, resolver, report, built))
        objects.resolve_refs(built, resolver.aliases, report if resolver.skip_missing else None)
        fmt = format_name(root[SOURCE].version)
        scene = Scene(os.path.abspath(path), fmt)          # source_path, source_format
        report.source_format = fmt
        report.source_path = path
        ctx = Context(scene, report, resolver, fmt)
        ctx.options = options
        _prefetch_serialized(built.serialized, ctx)
        for o in top:
            _dispatch(o, ctx)
        shapes.compute_vertex_normals(ctx.pending_normals)
        # ignored parameters, warned in the order of a walk of the scene (most scenes have none:
        # a flat look over every object first spares the walk)
        if any(not o.props.keys() <= o.used for o in built.all):
            _warn_unused(top, ctx)
    return scene


def _warn_unused(top, ctx) -> None:
    for sub in objects.Obj.walk_all(top):
        if sub.props.keys() <= sub.used:
            continue
        for k in sub.unused():
            ctx.warn("unsupported-parameter", f"{sub.tag} {sub.type!r}: parameter {k!r} ignored",
                     sub.props[k].location if hasattr(sub.props[k], "location") else sub.loc)


def _prefetch_serialized(shapes_, ctx) -> None:
    """Read every referenced ``.serialized`` mesh ahead, each file opened once and its meshes
    inflated on a thread pool (zlib releases the GIL; inflating is the whole cost of this format).
    Only the shapes the scene names are read."""
    wanted: dict = {}
    for sub in shapes_:
        if sub.props.get("filename") is not None:
            path = ctx.resolver.find(sub.props["filename"].value, sub.base_dir)
            idx = sub.props.get("shape_index")
            if ctx.resolver.exists(path):
                try:
                    index = int(idx.value) if idx is not None else 0
                except (TypeError, ValueError):
                    continue                      # reported, with its location, when the shape is read
                wanted.setdefault(ctx.resolver.realpath(path), (path, set()))[1].add(index)
    if sum(len(v[1]) for v in wanted.values()) < 2:
        return
    from ...core import serialized
    for real, (path, indices) in wanted.items():
        try:
            meshes = serialized.read_serialized_many(path, sorted(indices))
        except ConversionError:
            continue                                  # reported, with its location, when the shape is read
        ctx.prefetched.update({(real, i): m for i, m in meshes.items()})


def _dispatch(o, ctx) -> None:
    tag = o.tag
    if o._shared and (tag in ("sampler", "film", "rfilter", "phase", "volume", "spectrum")
                      or (tag == "emitter" and o.type == "area")):
        return      # defined at scene level only to be referenced from inside another object
    if tag == "bsdf":
        bsdfs.convert(o, ctx)
    elif tag == "texture":
        textures.convert(o, ctx)
    elif tag == "shape":
        if o.type == "shapegroup" and id(o) in ctx.group_names:
            return
        shapes.convert(o, ctx)
    elif tag == "emitter":
        emitters.convert(o, ctx)
    elif tag == "sensor":
        sensors.sensor(o, ctx)
    elif tag == "integrator":
        sensors.integrator(o, ctx)
    elif tag == "medium":
        media.convert(o, ctx)
    else:
        ctx.warn("unsupported-directive", f"top-level <{tag} type={o.type!r}> kept as a pass-through record", o.loc)
        o.passthrough = True
        ctx.scene.passthrough.append(o.record())
