"""A LuxCore source's per-kind path depth caps for targets with one depth (pbrt ``maxdepth``,
Mitsuba ``max_depth``, LuxRender ``maxdepth``): one rule for every writer.

A LuxCore path also ends when one kind of bounce reaches its cap (``path.pathdepth.diffuse/
glossy/specular``, defaults 4/4/6 below a total of 6; ``path.maxdepth`` alone sets every kind);
the canonical scene keeps the total only.  For the kinds the scene's materials scatter with, the
depth that ends the same paths is formulas.pathdepth.luxcore_binding_depth (exact with one kind,
or when the total binds).  Measured on luxcore cornell (all matte, total 5, diffuse cap 4;
128 px, 64 spp): pbrt at the total x1.042 of LuxCore, at the cap x1.001; the .lxs x1.040 ->
x0.999; Mitsuba 3 likewise (tests/test_lux_depth_targets.py)."""
from __future__ import annotations

import os

from ..core.formulas import pathdepth


def luxcore_cfg_depths(scene) -> "dict | None":
    """The integer depth keys (``path.maxdepth``, ``path.pathdepth.*``) of a LuxCore source .cfg, or
    None when the scene is not from one.  The canonical scene keeps only the total, and the cfg
    record drops the converted keys (``path.maxdepth``, ``path.pathdepth.total``): the source file
    is read again for them (as importers/blender_builder.py does); the record's keys otherwise."""
    if scene.source_format != "luxcore":
        return None
    keys = ("path.maxdepth", "path.pathdepth.total", "path.pathdepth.diffuse", "path.pathdepth.glossy",
            "path.pathdepth.specular")
    found = {}
    path = scene.source_path or ""
    props = None
    if path.lower().endswith(".cfg") and os.path.isfile(path):
        try:
            from ..importers.luxcore.props import parse_file
            props = parse_file(path)
        except Exception:           # an unreadable cfg was reported by the reader
            props = None
    if props is not None:
        for k in keys:
            if k in props and props[k].values:
                try:
                    found[k] = int(float(props[k].values[0]))
                except (TypeError, ValueError):
                    pass
        return found
    for rec in scene.render.sources:
        if rec.format == "luxcore" and rec.directive == "cfg":
            for k in keys:
                if k in rec.params and rec.params[k].value:
                    try:
                        found[k] = int(float(rec.params[k].value[0]))
                    except (TypeError, ValueError):
                        pass
    return found


def used_materials(scene) -> list:
    """The materials the scene's objects (and instance groups' members) scatter with, wrappers'
    and mixes' children included; every material when no object names one."""
    mats = scene.materials
    objs = list(scene.objects) + [o for g in scene.instance_groups.values() for o in g.objects]
    todo = [o.material for o in objs if o.material in mats]
    if not todo:
        return list(mats.values())
    seen = {}
    while todo:
        n = todo.pop()
        if n in seen or n not in mats:
            continue
        seen[n] = mats[n]
        todo.extend(mats[n].children)
    return list(seen.values())



def single_max_depth(scene) -> tuple:
    """``(canonical max_depth, why)``: the scene's own max_depth and None, or the depth LuxCore's
    caps bind at and a sentence naming them (the caller adds how it is written and warns)."""
    r = scene.render
    if r.max_depth is None or r.max_depth < 2 or r.integrator not in ("", "path", "volpath"):
        return r.max_depth, None
    cfg = luxcore_cfg_depths(scene)
    if cfg is None:
        return r.max_depth, None
    _, caps = pathdepth.luxcore_depth_caps(cfg)
    mats = used_materials(scene)
    if any(m.kind == "passthrough" for m in mats):
        return r.max_depth, None        # a material of unknown scattering: keep the total
    kinds = {pathdepth.scattering_kind(m.kind, m.params) for m in mats} - {None} or {"diffuse"}
    total = pathdepth.max_depth_to_lux_depth(r.max_depth)   # LuxCore's default material is matte ^
    depth, exact = pathdepth.luxcore_binding_depth(total, caps, sorted(kinds))
    if depth == total:
        return r.max_depth, None
    why = (f"LuxCore's per-kind path depth caps ({', '.join(f'{k} {caps[k]}' for k in sorted(kinds))}) "
           f"end this scene's paths before the total {total}"
           + ("" if exact else " (paths mixing these kinds may be longer in LuxCore)"))
    return pathdepth.lux_depth_to_max_depth(depth), why
