"""Mesh files for the Lux writers: the source PLY itself when the mesh is unchanged.

A PLY can hold more than the canonical mesh keeps (LuxCore reads several uv
sets, vertex colours and alpha: ``mapping.uvindex``); copying the source file
when its data equals the mesh keeps them.  Otherwise the mesh is written anew.
"""
from __future__ import annotations

import os
import shutil

import numpy as np

from ...core import ply


def _same(a, b) -> bool:
    if (a is None) != (b is None):
        return False
    return a is None or (np.shape(a) == np.shape(b) and np.array_equal(np.asarray(a), np.asarray(b)))


def write_mesh_file(path: str, mesh) -> None:
    src = getattr(mesh, "filename", "")
    if src and src.lower().endswith(".ply") and os.path.isfile(src):
        try:
            orig = ply.read_ply(src, int_srgb=False)      # integer colours as LuxCore reads them
        except Exception:   # an unreadable source: write the canonical mesh instead
            orig = None
        if orig is not None and all(_same(getattr(orig, k), getattr(mesh, k))
                                    for k in ("positions", "indices", "face_sizes", "normals", "uvs", "colors")):
            shutil.copyfile(src, path)
            return
    # LuxCore's PLY loader (and LuxRender's, as LuxBlend wrote it) reads uvs as "s"/"t" only:
    # "u"/"v" are silently ignored (measured with pyluxcore 2.11.2); colours only as
    # "red"/"green"/"blue" (r/g/b ignored; floats read raw, uchar /255 raw: measured, 2.11.2)
    ply.write_ply(path, mesh, uv_names=("s", "t"), color_names=("red", "green", "blue"))


def reversed_winding(mesh, name: str):
    """A copy of ``mesh`` facing the other way (each face's corners in reverse order, normals
    negated): how a format without a per-object orientation flag writes ``flip_normals``."""
    from dataclasses import replace
    idx = np.asarray(mesh.indices, dtype=np.int64)
    if mesh.face_sizes is None:
        new_idx = idx.reshape(-1, 3)[:, ::-1].ravel()
    else:
        sizes = np.asarray(mesh.face_sizes, dtype=np.int64)
        starts = np.repeat(np.cumsum(sizes) - sizes, sizes)
        ends = np.repeat(np.cumsum(sizes) - 1, sizes)
        pos = np.arange(len(idx))
        new_idx = idx[starts + ends - pos]        # corner j of a face <- corner (n - 1 - j)
    return replace(mesh, name=name, indices=new_idx, filename="",
                   normals=None if mesh.normals is None else -np.asarray(mesh.normals))


def tessellate_shape(shape, obj_name: str, target: str, options: dict, report):
    """An analytic shape the Lux target has no primitive for -> a mesh through
    ``formulas.shapes.tessellate`` with the writer option ``tessellation_segments`` (steps per
    full turn; the formula's default when unset), warned ``approximated-shape``; None, warned
    ``unsupported-feature``, when there is no tessellation (e.g. curves).  One function for the
    LuxCore and LuxRender writers."""
    from ...core.formulas import shapes as shapes_f
    segments = (options or {}).get("tessellation_segments")
    try:
        segments = shapes_f.SEGMENTS if segments is None else int(segments)
    except (TypeError, ValueError):
        report.warn("unsupported-parameter", f"tessellation_segments {segments!r} is not an integer; "
                    f"{shapes_f.SEGMENTS} used")
        segments = shapes_f.SEGMENTS
    if segments < 3:
        report.warn("unsupported-parameter", f"tessellation_segments {segments} below 3; 3 used")
        segments = 3
    try:
        mesh = shapes_f.tessellate(shape.kind, shape.params, segments=segments)
    except (ValueError, KeyError, TypeError):
        mesh = None
    if mesh is None or not hasattr(mesh, "positions"):
        report.warn("unsupported-feature", f"{shape.kind} shape of {obj_name!r} not written to {target}")
        return None
    report.warn("approximated-shape", f"{shape.kind} of object {obj_name!r} tessellated for {target} "
                f"({segments} segments per turn)")
    mesh.name = f"{obj_name}_{shape.kind}_tessellated"
    return mesh
