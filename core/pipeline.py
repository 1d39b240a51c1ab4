"""Import, export and convert: the one orchestration used by operators, ``cli.py`` and tests.

This is the only ``core`` module that drives Blender, and it imports ``bpy``
inside its functions so the rest of ``core`` stays importable without it.

Guarantees (issue 2, point 6):
* a failed import leaves ``bpy.data`` as it was: every ID created during the
  import is removed and the scene's settings are restored;
* an export is written into a staging folder inside the output folder and
  moved into place only when the writer finished; no file outside the output
  folder is written, and no input file is ever replaced.
"""
from __future__ import annotations

import os
import shutil
import tempfile

from . import formats
from .report import ConversionError, Report, scene_counts

_ID_COLLECTIONS = ("objects", "meshes", "materials", "images", "textures", "node_groups", "lights",
                   "cameras", "worlds", "collections", "curves", "volumes", "texts")


# --- reading ---------------------------------------------------------------

def read_file(path: str, report: Report, options: dict | None = None):
    """Parse ``path`` with its format's reader (no Blender involved)."""
    if not os.path.isfile(path):
        raise ConversionError("no such file", _loc(path))
    reader = formats.reader_for(path)
    report.source_path = path
    with report.phase("parse"):
        scene = reader.read(path, report, dict(options or {}))
    scene.source_path = scene.source_path or path
    report.source_format = scene.source_format
    with report.phase("parse"):
        clean_meshes(scene, report)
    return scene


def _suspect(mesh) -> bool:
    """Cheap whole-array test for what ``formulas.mesh.cleanup`` repairs (most meshes pass)."""
    import numpy as np
    p, idx = np.asarray(mesh.positions), np.asarray(mesh.indices)
    if not np.isfinite(p).all() or (len(idx) and (idx.min() < 0 or idx.max() >= len(p))):
        return True
    for a in (mesh.normals, mesh.uvs):
        if a is not None and not np.isfinite(np.asarray(a)).all():
            return True
    if mesh.face_sizes is None and len(idx) >= 3:
        t = idx.reshape(-1, 3)
        e1, e2 = p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]]
        if not np.any(np.cross(e1, e2), axis=1).all():
            return True
    return False


def clean_meshes(scene, report: Report) -> None:
    """Repair every mesh any reader produced (one place for all formats): NaN or infinite
    coordinates, out-of-range indices and zero-area triangles are removed and named in a
    ``degenerate-geometry`` warning, so no NaN reaches Blender or a writer."""
    from .formulas import mesh as mesh_f
    for name, m in list(scene.meshes.items()):
        if _suspect(m):
            fixed, counts = mesh_f.clean_mesh(m)
            mesh_f.warn_cleanup(report, counts, f"mesh {name!r}", m.source.location if m.source else None)
            scene.meshes[name] = fixed


def _loc(path):
    from .scene import Location
    return Location(path)


# --- Blender transaction ------------------------------------------------------

def _snapshot_ids(bpy):
    return {name: {id_.as_pointer() for id_ in getattr(bpy.data, name)} for name in _ID_COLLECTIONS}


def _rna_values(group):
    out = {}
    for p in group.bl_rna.properties:
        if p.identifier == "rna_type" or p.is_readonly or p.type in ("POINTER", "COLLECTION"):
            continue
        v = getattr(group, p.identifier)
        out[p.identifier] = v[:] if hasattr(v, "__len__") and not isinstance(v, str) else v
    return out


def _snapshot_scene(scene):
    snap = {"camera": scene.camera, "world": scene.world, "render": _rna_values(scene.render)}
    if hasattr(scene, "cycles"):
        snap["cycles"] = _rna_values(scene.cycles)
    if hasattr(scene, "pbr_bridge"):
        snap["pbr_bridge"] = _rna_values(scene.pbr_bridge)
    return snap


def _restore_scene(scene, snap):
    scene.camera = snap["camera"]
    scene.world = snap["world"]
    for key in ("render", "cycles", "pbr_bridge"):
        if key in snap:
            group = getattr(scene, key)
            for k, v in snap[key].items():
                try:
                    setattr(group, k, v)
                except (AttributeError, TypeError, ValueError):
                    pass


def _remove_new_ids(bpy, before):
    new = []
    for name in _ID_COLLECTIONS:
        for id_ in getattr(bpy.data, name):
            if id_.as_pointer() not in before[name]:
                new.append(id_)
    if new:
        bpy.data.batch_remove(new)


def build_scene(scene, context, report: Report, options: dict | None = None) -> dict:
    """Build ``scene`` into Blender; on any error remove everything the build created."""
    import bpy
    from ..importers import blender_builder
    before, snap = _snapshot_ids(bpy), _snapshot_scene(context.scene)
    try:
        with report.phase("build"):
            from .shape_modifiers import mark_display_subdivision
            mark_display_subdivision(scene)      # Blender has no Loop scheme: shown refined
            result = blender_builder.build(scene, context, report, dict(options or {}))
    except BaseException:
        _remove_new_ids(bpy, before)
        _restore_scene(context.scene, snap)
        raise
    report.counts = scene_counts(scene)
    return result


def import_file(path: str, context=None, options: dict | None = None, report: Report | None = None) -> Report:
    """Read ``path`` and build it into ``context.scene``. Raises ConversionError on bad input."""
    import bpy
    context = context or bpy.context
    report = report or Report()
    scene = read_file(path, report, options)
    build_scene(scene, context, report, options)
    return report


# --- writing ---------------------------------------------------------------

def walk_scene(context, report: Report, options: dict | None = None):
    from ..exporters import blender_walker
    with report.phase("export"):
        return blender_walker.walk(context, report, dict(options or {}))


def _inputs_of(scene) -> set:
    paths = {scene.source_path} | {m.filename for m in scene.meshes.values() if m.filename}
    paths |= {str(t.params.get("filename")) for t in scene.textures.values() if t.params.get("filename")}
    if scene.world is not None and scene.world.filename:
        paths.add(scene.world.filename)
    return {os.path.realpath(p) for p in paths if p}


def write_scene(scene, out_path: str, target: str, report: Report, options: dict | None = None) -> list:
    """Write ``scene`` as ``target`` to ``out_path`` atomically; returns the final file paths."""
    writer = formats.writer_for(target)
    out_path = os.path.abspath(out_path)
    out_dir = os.path.dirname(out_path)
    os.makedirs(out_dir, exist_ok=True)
    inputs = _inputs_of(scene)
    if os.path.realpath(out_path) in inputs:
        raise ConversionError("refusing to overwrite an input file with the export", _loc(out_path))
    opts = dict(options or {})
    opts["target"] = target
    opts["final_dir"] = out_dir      # files referenced, not copied, are relative to where the export lands
    stage = tempfile.mkdtemp(prefix=".pbr_bridge-staging-", dir=out_dir)
    try:
        with report.phase("write"):
            from .shape_modifiers import for_target
            scene = for_target(scene, target, report)   # subdivision the target lacks, pre-applied
            writer.write(scene, os.path.join(stage, os.path.basename(out_path)), report, opts)
        staged = []
        for root, _, files in os.walk(stage):
            for f in files:
                staged.append(os.path.relpath(os.path.join(root, f), stage))
        finals = [os.path.join(out_dir, rel) for rel in staged]
        clash = [f for f in finals if os.path.realpath(f) in inputs]
        if clash:
            raise ConversionError(f"the export would overwrite input file {clash[0]}; choose another folder",
                                  _loc(clash[0]))
        for rel, final in zip(staged, finals):
            os.makedirs(os.path.dirname(final), exist_ok=True)
            os.replace(os.path.join(stage, rel), final)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    report.target_format, report.target_path = target, out_path
    return finals


def export_file(out_path: str, target: str, context=None, options: dict | None = None,
                report: Report | None = None) -> Report:
    """Walk ``context.scene`` and write it as ``target``."""
    import bpy
    context = context or bpy.context
    report = report or Report()
    scene = walk_scene(context, report, options)
    if not report.counts:
        report.counts = scene_counts(scene)
    write_scene(scene, out_path, target, report, options)
    return report


def resolve_target(out_path: str, target: str | None, report: Report) -> str:
    if target:
        return target
    ext = os.path.splitext(out_path)[1].lower()
    if ext not in formats.DEFAULT_TARGET_FOR_EXT:
        raise ConversionError(f"cannot tell the target from extension {ext!r}; give --to", _loc(out_path))
    target = formats.DEFAULT_TARGET_FOR_EXT[ext]
    report.warn("default-target", f"target {target} taken from the output extension {ext}")
    return target


def convert(in_path: str, out_path: str, target: str | None = None, options: dict | None = None,
            save_blend: str | None = None) -> Report:
    """File -> reader -> builder -> Blender -> walker -> writer -> file, in a fresh empty scene."""
    import bpy
    report = Report()
    target = resolve_target(out_path, target, report)
    formats.writer_for(target)  # fail on an unknown target before any work
    if os.path.exists(out_path) and os.path.exists(in_path) and os.path.samefile(in_path, out_path):
        raise ConversionError("output is the input file", _loc(out_path))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _ensure_registered()
    import_file(in_path, bpy.context, options, report)
    if save_blend:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(save_blend), check_existing=False)
    export_file(out_path, target, bpy.context, options, report)
    return report


def _ensure_registered():
    from .. import blender_register
    blender_register.ensure_registered()
