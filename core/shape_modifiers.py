"""Subdivision surfaces for targets that lack the scene's scheme (bpy-free; run by
``core.pipeline`` before a writer and before the Blender build).

Which target has which scheme natively (so no pre-subdivision is needed):

* pbrt-v3/v4 ``loopsubdiv``: Loop with pbrt's rules (``formulas.subdivision``, scheme "pbrt");
* LuxRender 1.x ``loopsubdiv``: pbrt's rules (LuxRender shapes/loopsubdiv.cpp: the same odd/even
  and boundary weights, the same limit push, uvs refined alike, normals Cross(T, S), i.e. along
  the winding as ours; its ``displacementmap``/``dmsharpboundary`` extras stay LuxRender-only,
  warned for other targets), so a pbrt or LuxRender loopsubdiv is written natively there;
* LuxCore ``subdiv`` shape modifier: OpenSubdiv Loop with Loop's original weights, control
  boundary vertices held as corners and no push to the limit (slg/shapes/subdiv.cpp): NOT
  pbrt's result, so a pbrt/LuxRender loopsubdiv is pre-subdivided for LuxCore, and a LuxCore
  ``subdiv`` is pre-subdivided (scheme "luxcore") for every other target;
* Mitsuba 0.6/3 and Blender: no Loop subdivision (Blender's Subdivision Surface modifier is
  Catmull-Clark): pre-subdivided.

A pre-subdivided shape is a plain mesh named ``<control>.loop<levels>`` with the refined
normals; every one is named in a ``subdivided-mesh`` warning (levels, face counts). The scene
given is not changed: :func:`for_target` returns a shallow copy with new objects/meshes.
"""
from __future__ import annotations

import copy

from .formulas.subdivision import subdivide_mesh

#: targets with pbrt's Loop scheme natively
LOOP_NATIVE = {"pbrt-v3", "pbrt-v4", "luxrender"}
#: LuxCore's ``subdiv`` defaults (LuxCore SDL: maxlevel 2)
LUXCORE_SUBDIV_MAXLEVEL = 2


def _luxcore_chain(shape):
    rec = shape.source
    if rec is None or rec.format != "luxcore" or rec.directive != "scene.shapes" or "@name" not in rec.params:
        return None
    return modifier_chain(rec)


def modifier_chain(rec):
    """A LuxCore shape-modifier record (importers.luxcore.reader.modifier_record; canonical data,
    read here and by the LuxCore writer) -> [(name, type, {key: Param})]
    from the one applied first to ``rec``'s own; None when the record has no chain data."""
    if "@name" not in rec.params:
        return None
    top = rec.params["@name"].value[0]
    entries = {top: [rec.type, {k: v for k, v in rec.params.items() if not k.startswith("@")}]}
    for k, v in rec.params.items():
        if k.startswith("@") and "." in k:
            name, sub = k[1:].split(".", 1)
            e = entries.setdefault(name, ["", {}])
            if sub == "type":
                e[0] = v.value[0]
            else:
                e[1][sub] = v
    chain, name, seen = [], top, set()
    while name in entries and name not in seen:
        seen.add(name)
        chain.append((name, *entries[name]))
        src = entries[name][1].get("source")
        name = src.value[0] if src is not None and src.value else None
    return chain[::-1]


def _param_value(prm, default):
    try:
        return float(prm.value[0])
    except (AttributeError, IndexError, TypeError, ValueError):
        return default


def plan(shape, target):
    """``(levels, scheme, dropped modifier names)`` to apply to ``shape`` for ``target``, or
    None when the target writes the shape's subdivision natively (or it has none)."""
    if shape is None or shape.kind != "mesh":
        return None
    if shape.params.get("subdivision") == "loop":
        if target in LOOP_NATIVE:
            return None
        return int(shape.params.get("levels", 3)), "pbrt", []
    chain = _luxcore_chain(shape)
    if not chain or target == "luxcore":
        return None
    levels, others = 0, []
    for name, stype, params in chain:
        if stype == "subdiv":
            levels += int(_param_value(params.get("maxlevel"), LUXCORE_SUBDIV_MAXLEVEL))
            if _param_value(params.get("maxedgescreensize"), 0.0) > 0:
                others.append(f"{name} (maxedgescreensize: camera-adaptive levels; maxlevel used)")
        else:
            others.append(f"{name} ({stype})")
    if not levels:
        return None
    return levels, "luxcore", others


def _plain_shape(shape, mesh_name, scheme):
    params = {k: v for k, v in shape.params.items() if k not in ("subdivision", "levels")}
    src = None if scheme == "luxcore" else shape.source   # the modifier chain is applied
    return type(shape)(kind="mesh", params=params, mesh=mesh_name, flip_normals=shape.flip_normals,
                       source=src)


def for_target(scene, target: str, report):
    """``scene`` itself when nothing needs subdividing for ``target``, else a shallow copy
    whose subdivided shapes are plain refined meshes (warned one by one)."""
    jobs = []
    for where, objs in [(None, scene.objects)] + [(k, g.objects) for k, g in scene.instance_groups.items()]:
        for i, o in enumerate(objs):
            p = plan(o.shape, target)
            if p is not None and o.shape.mesh in scene.meshes:
                jobs.append((where, i, o, p))
    if not jobs:
        return scene
    out = copy.copy(scene)
    out.meshes = dict(scene.meshes)
    out.objects = list(scene.objects)
    out.instance_groups = {k: copy.copy(g) for k, g in scene.instance_groups.items()}
    for g in out.instance_groups.values():
        g.objects = list(g.objects)
    made = {}
    for where, i, o, (levels, scheme, others) in jobs:
        key = (o.shape.mesh, levels, scheme)
        if key not in made:
            src = scene.meshes[o.shape.mesh]
            name = f"{src.name}.loop{levels}"
            while name in out.meshes:
                name += "_"
            out.meshes[name] = subdivide_mesh(src, levels, scheme, name)
            made[key] = name
        mesh = out.meshes[made[key]]
        what = "pbrt/LuxRender loopsubdiv" if scheme == "pbrt" else "LuxCore subdiv (OpenSubdiv Loop)"
        report.warn("subdivided-mesh", f"{o.name!r}: {what} applied for {target}, which has no such "
                    f"subdivision: {levels} level(s), {scene.meshes[o.shape.mesh].face_count} -> "
                    f"{mesh.face_count} faces", o.source.location if o.source is not None else None)
        rec = o.shape.source
        if rec is not None and rec.format == "luxrender":
            for k in sorted(set(rec.params) & {"displacementmap", "dmscale", "dmoffset", "dmsharpboundary",
                                               "dmnormalsmooth", "dmnormalsplit"}):
                report.warn("unsupported-parameter", f"{o.name!r}: LuxRender loopsubdiv {k!r} not applied for "
                            f"{target} (written back to LuxRender only)")
        for other in others:
            report.warn("unsupported-feature", f"{o.name!r}: LuxCore shape modifier {other} not applied "
                        f"for {target} (only subdiv is)")
        new = copy.copy(o)
        new.shape = _plain_shape(o.shape, made[key], scheme)
        (out.objects if where is None else out.instance_groups[where].objects)[i] = new
    return out


def mark_display_subdivision(scene) -> dict:
    """Tag the meshes Blender should display subdivided: ``{mesh name: (levels, scheme)}`` for
    meshes whose every user has the same subdivision (Blender has no Loop scheme, so the
    builder shows the refined mesh and keeps the control mesh for export). The tag is the
    attribute ``display_subdivision`` on the Mesh object (not a dataclass field: never
    dumped or serialised)."""
    users: dict = {}
    for objs in [scene.objects] + [g.objects for g in scene.instance_groups.values()]:
        for o in objs:
            if o.shape is not None and o.shape.mesh:
                p = plan(o.shape, "blender")
                users.setdefault(o.shape.mesh, set()).add(None if p is None else p[:2])
    marks = {}
    for name, plans in users.items():
        if len(plans) == 1 and None not in plans and name in scene.meshes:
            marks[name] = next(iter(plans))
            scene.meshes[name].display_subdivision = marks[name]
    return marks
