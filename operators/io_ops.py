"""File > Import and File > Export operators, and drag-and-drop FileHandlers.

Every option is a typed operator property; names carry the add-on's own prefix
(``pbr_bridge.``) so it coexists with Mitsuba's official add-on.
"""
import os

import bpy
from bpy.props import BoolProperty, EnumProperty, IntProperty, StringProperty
from bpy_extras.io_utils import ExportHelper, ImportHelper

from ..core import pipeline
from ..core.report import ConversionError, Report

_IMPORTS = {
    # family: (label, extensions)
    "pbrt": ("PBRT (.pbrt)", ".pbrt"),
    "mitsuba": ("Mitsuba (.xml)", ".xml"),
    "luxrender": ("LuxRender (.lxs)", ".lxs"),
    "luxcore": ("LuxCore (.cfg/.scn)", ".cfg;.scn"),
}
_EXPORTS = {
    # family: (label, extension, versions)
    "pbrt": ("PBRT", ".pbrt", (("pbrt-v4", "pbrt-v4", ""), ("pbrt-v3", "pbrt-v3", ""))),
    "mitsuba": ("Mitsuba", ".xml", (("mitsuba-3", "Mitsuba 3", ""), ("mitsuba-0.6", "Mitsuba 0.6", ""))),
    "luxrender": ("LuxRender 1.x", ".lxs", (("luxrender", "LuxRender 1.x", ""),)),
    "luxcore": ("LuxCore", ".cfg", (("luxcore", "LuxCore SDL", ""),)),
}


def _report_to_operator(op, report: Report):
    for w in report.warnings:
        where = f" ({w.location})" if w.location else ""
        op.report({"WARNING"}, f"[{w.code}] {w.message}{where}")


def _run_steps(op, context, report: Report, steps) -> bool:
    """Run (produce the scene, consume it) with the window manager's progress bar; a bad input
    becomes one ERROR report (the pipeline has already undone a half-built import)."""
    wm = context.window_manager
    wm.progress_begin(0, len(steps))
    try:
        scene = steps[0]()
        wm.progress_update(1)
        steps[1](scene)
        wm.progress_update(2)
    except ConversionError as e:
        op.report({"ERROR"}, str(e))
        return False
    finally:
        wm.progress_end()
    _report_to_operator(op, report)
    return True


class _ImportBase:
    search_paths: StringProperty(name="Search Folders", description="Extra folders (separated by ';') "
                                 "where referenced files are looked for", default="")
    defaults: StringProperty(name="Mitsuba Defaults", description="name=value;name=value overrides of "
                             "<default> values (Mitsuba only)", default="")
    skip_missing: BoolProperty(name="Skip Missing", description="Import a scene fragment: skip shapes whose "
                               "mesh file is missing and (Mitsuba) drop references to undefined ids and "
                               "properties using undefined $names, each with a warning", default=False)

    def execute(self, context):
        options = {"search_paths": [p for p in self.search_paths.split(";") if p]}
        if self.skip_missing:
            # skip_missing: the Mitsuba reader's option; skip_missing_meshes: the other readers' one
            options["skip_missing"] = options["skip_missing_meshes"] = True
        if self.defaults:
            options["defaults"] = dict(kv.split("=", 1) for kv in self.defaults.split(";") if "=" in kv)
        report = Report()
        steps = (lambda: pipeline.read_file(self.filepath, report, options),
                 lambda scene: pipeline.build_scene(scene, context, report, options))
        if not _run_steps(self, context, report, steps):
            return {"CANCELLED"}
        self.report({"INFO"}, f"Imported {report.source_format} scene: {report.counts.get('objects', 0)} objects, "
                    f"{len(report.warnings)} warnings")
        return {"FINISHED"}

    def invoke(self, context, event):
        if self.filepath and os.path.isfile(self.filepath):  # dropped on the viewport
            return self.execute(context)
        return ImportHelper.invoke(self, context, event)


class _ExportBase:
    mesh_format: EnumProperty(name="Meshes", items=(("ply", "PLY files", "Binary PLY, one file per mesh"),
                                                    ("inline", "Inline", "Written into the scene file"),
                                                    ("serialized", "Serialized", "Mitsuba .serialized (Mitsuba only)")),
                              default="ply")
    copy_textures: BoolProperty(name="Copy Textures", description="Copy image files next to the export",
                                default=False)
    use_selection: BoolProperty(name="Selection Only", default=False)
    envmap_resolution: IntProperty(name="Env Map Resolution", description="Side of pbrt-v4's equal-area "
                                   "environment square (0: from the source width)", default=0, min=0, max=16384)

    def execute(self, context):
        options = {"mesh_format": self.mesh_format, "copy_textures": self.copy_textures,
                   "selection_only": self.use_selection}
        if self.envmap_resolution:
            options["envmap_resolution"] = self.envmap_resolution
        report = Report()
        steps = (lambda: pipeline.walk_scene(context, report, options),
                 lambda scene: pipeline.write_scene(scene, self.filepath, self.version, report, options))
        if not _run_steps(self, context, report, steps):
            return {"CANCELLED"}
        self.report({"INFO"}, f"Exported {self.version} to {self.filepath}")
        return {"FINISHED"}


def _make_import(family, label, exts):
    glob = ";".join(f"*{e}" for e in exts.split(";"))
    return type(f"PBR_BRIDGE_OT_import_{family}", (_ImportBase, bpy.types.Operator, ImportHelper), {
        "bl_idname": f"pbr_bridge.import_{family}",
        "bl_label": f"Import {label}",
        "bl_description": f"Import a {label} scene through PBR Bridge",
        "bl_options": {"REGISTER", "UNDO", "PRESET"},
        "filename_ext": exts.split(";")[0],
        "__annotations__": {**_ImportBase.__annotations__,
                            "filter_glob": StringProperty(default=glob, options={"HIDDEN"})},
    })


def _make_export(family, label, ext, versions):
    return type(f"PBR_BRIDGE_OT_export_{family}", (_ExportBase, bpy.types.Operator, ExportHelper), {
        "bl_idname": f"pbr_bridge.export_{family}",
        "bl_label": f"Export {label}",
        "bl_description": f"Export the scene as {label} through PBR Bridge",
        "bl_options": {"REGISTER", "PRESET"},
        "filename_ext": ext,
        "__annotations__": {**_ExportBase.__annotations__,
                            "version": EnumProperty(name="Version", items=versions, default=versions[0][0]),
                            "filter_glob": StringProperty(default=f"*{ext}", options={"HIDDEN"})},
    })


IMPORT_OPERATORS = {f: _make_import(f, *v) for f, v in _IMPORTS.items()}
EXPORT_OPERATORS = {f: _make_export(f, *v) for f, v in _EXPORTS.items()}


def _make_handler(family, label, exts):
    def poll_drop(cls, context):
        return context.area is not None and context.area.type == "VIEW_3D"
    return type(f"PBR_BRIDGE_FH_{family}", (bpy.types.FileHandler,), {
        "bl_idname": f"PBR_BRIDGE_FH_{family}",
        "bl_label": label,
        "bl_import_operator": f"pbr_bridge.import_{family}",
        "bl_file_extensions": exts,
        "poll_drop": classmethod(poll_drop),
    })


FILE_HANDLERS = [_make_handler(f, *v) for f, v in _IMPORTS.items()]


def menu_import(self, context):
    for family, (label, _) in _IMPORTS.items():
        self.layout.operator(f"pbr_bridge.import_{family}", text=f"{label} [PBR Bridge]")


def menu_export(self, context):
    for family, (label, ext, versions) in _EXPORTS.items():
        for key, name, _ in versions:
            op = self.layout.operator(f"pbr_bridge.export_{family}", text=f"{name} ({ext}) [PBR Bridge]")
            op.version = key


CLASSES = (*IMPORT_OPERATORS.values(), *EXPORT_OPERATORS.values(), *FILE_HANDLERS)
