"""LuxCore SDL writer: ``NAME.cfg`` + ``NAME.scn`` + ``NAME-meshes/*.ply`` (binary PLY).

Relative paths in the files are relative to the ``.cfg``'s folder (LuxCore
opens them from its working directory: start it in that folder; this project's
LuxCore reader tries that folder first).  Every element that carries a LuxCore
``SourceRecord`` gets its unconverted keys back, so LuxCore -> LuxCore loses
nothing the reader kept.
"""
from __future__ import annotations

import os

import numpy as np

from ...core.assets import Assets
from ...core import up_axis
from ...core.shape_modifiers import modifier_chain
from ...core.formulas import camera as cam_f
from ...core.formulas import frames, pathdepth
from ...core.scene import FILTER_RADIUS, Material, TextureRef
from ...core.dump import value_text
from . import lights as wlights
from .meshfiles import reversed_winding, tessellate_shape, write_mesh_file
from . import materials as wmat
from .values import Sink, fmt_float, matrix, nums, safe

#: canonical / other renderers' sampler names -> LuxCore 2.x sampler (LuxCore SDL manual, "sampler.type")
SAMPLERS = {"sobol": "SOBOL", "random": "RANDOM", "metropolis": "METROPOLIS", "lowdiscrepancy": "SOBOL",
            "halton": "SOBOL", "zerotwosequence": "SOBOL", "stratified": "SOBOL", "independent": "RANDOM",
            "pmj02bn": "SOBOL", "erpt": "METROPOLIS", "tilepath": "TILEPATHSAMPLER"}
FILTERS = ("NONE", "BOX", "GAUSSIAN", "MITCHELL", "MITCHELL_SS", "BLACKMANHARRIS", "SINC")
#: filters LuxCore lacks -> the nearest it has, measured on Mitsuba's Cornell box (64 px, 256 spp,
#: LuxCore one row up vs Mitsuba's tent): GAUSSIAN width 1 37.96 dB, BLACKMANHARRIS 1.3 37.3,
#: LuxCore's default (BLACKMANHARRIS 2) 31.0, BOX 0.5 29.3, MITCHELL 1 28.3 (floor 42.3)
FILTER_SUBSTITUTES = {"tent": "GAUSSIAN", "triangle": "GAUSSIAN"}
#: default radius of filters the canonical table (pbrt's) does not list: Mitsuba's tent is 1 px
#: (Mitsuba 3 docs, "tent" rfilter, radius 1.0)
OTHER_FILTER_RADIUS = {"tent": 1.0}
IDENTITY = np.eye(4)
#: a camera frame further than this from orthonormal is warned when written as a look-at
ORTHONORMAL_TOL = 1e-9
ENGINE_FOR = {"path": "PATHCPU", "volpath": "PATHCPU", "bdpt": "BIDIRCPU", "vcm": "BIDIRVMCPU",
              "light": "LIGHTCPU"}


def write(scene, path: str, report, options: dict) -> list:
    options = options or {}
    up_marker = up_axis.marker_for(scene, up_axis.for_writing(scene))
    scene = up_axis.for_writing(scene)                # a Y-up source is written back Y-up
    out_dir = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    cfg_path = os.path.join(out_dir, stem + ".cfg")
    scn_path = os.path.join(out_dir, stem + ".scn")
    written: list = []
    assets = Assets(path, options, relative=False)   # LuxCore resolves from its working folder
    sink = Sink(report)
    _camera(sink, scene, report)
    # materials first so their names are reserved before objects create variants
    for name in scene.materials:
        sink.name("material", name)
    obj_lines = Sink(report)
    obj_lines.names, obj_lines.used = sink.names, sink.used
    variants = _objects(obj_lines, scene, out_dir, stem, options, report, written)
    mat_sink = Sink(report)
    mat_sink.names, mat_sink.used = sink.names, sink.used
    mat_sink.out_dir, mat_sink.stem, mat_sink.written = out_dir, stem, written
    by_material: dict = {}
    for key, val in variants.items():
        by_material.setdefault(val[1], []).append(val)
    for name in dependency_order(scene.materials, lambda m: m.children):
        mat = scene.materials[name]
        if name in by_material:
            for out_name, _, emission, media in by_material[name]:
                wmat.write_material(mat_sink, scene, mat, out_name, report, emission, media)
        elif not _is_folded(scene, name):     # children of mixes etc., and unused materials
            wmat.write_material(mat_sink, scene, mat, sink.name("material", name), report)
    for out_name, mat_name, emission, media in variants.values():
        if mat_name not in scene.materials:     # no material: LuxRender's and LuxCore's default matte
            wmat.write_material(mat_sink, scene, Material(out_name, "diffuse"), out_name, report, emission, media)
    tex_sink = Sink(report)
    tex_sink.names, tex_sink.used = sink.names, sink.used
    for name in dependency_order(scene.textures, _texture_refs):
        wmat.write_texture(tex_sink, scene.textures[name], assets, report)
    for name, params in sink.extra_textures + mat_sink.extra_textures + obj_lines.extra_textures:
        for k, v in params.items():
            tex_sink.set(f"scene.textures.{name}.{k}", v)
    light_sink = Sink(report)
    light_sink.names, light_sink.used = sink.names, sink.used
    wlights.write_lights(light_sink, scene, assets, report)
    vol_sink = Sink(report)
    vol_sink.names, vol_sink.used = sink.names, sink.used
    _volumes(vol_sink, scene, report)
    for name, params in light_sink.extra_textures + vol_sink.extra_textures:
        for k, v in params.items():
            tex_sink.set(f"scene.textures.{name}.{k}", v)
    rest = Sink(report)
    for rec in scene.passthrough:
        if rec.format != "luxcore":
            report.warn("unsupported-feature", f"{rec.format} statement {rec.directive} {rec.type} not written "
                        "to LuxCore")
            continue
        if rec.directive == "scene":
            for k, prm in rec.params.items():
                rest.raw("scene." + k, prm)
        else:
            rest.set(rec.directive + ".type", '"' + rec.type + '"')
            for k, prm in rec.params.items():
                rest.raw(rec.directive + "." + k, prm)
    scn_text = "# LuxCore scene written by PBR Bridge\n" + (up_marker + "\n" if up_marker else "") + "".join(
        s.text() for s in (sink, tex_sink, vol_sink, mat_sink, light_sink, obj_lines, rest) if s.lines)
    with open(scn_path, "w", encoding="utf-8") as f:
        f.write(scn_text)
    written.append(scn_path)
    with open(cfg_path, "w", encoding="utf-8") as f:
        f.write(_cfg(scene, stem + ".scn", report).text())
    written.append(cfg_path)
    return written + assets.files


def _texture_refs(t) -> list:
    return [v.name for v in t.params.values() if isinstance(v, TextureRef)]


def dependency_order(table: dict, deps) -> list:
    """Names of ``table`` with every dependency before its user (LuxCore needs definitions first)."""
    out, state = [], {}
    for root in table:
        stack = [(root, False)]
        while stack:
            name, done = stack.pop()
            if done:
                state[name] = 2
                out.append(name)
                continue
            if state.get(name) or name not in table:
                continue
            state[name] = 1
            stack.append((name, True))
            for d in reversed(deps(table[name])):
                if d in table and not state.get(d):
                    stack.append((d, False))
    return out


def _is_folded(scene, name) -> bool:
    """A BSDF behind a bump / normal-map wrapper is written inside the wrapper's material."""
    if not name.endswith(("__base", "__normal")):
        return False
    for m in scene.materials.values():
        if m.kind in ("bump", "normal_map") and name in m.children:
            return sum(1 for o in scene.materials.values() if name in o.children) == 1
    return False


def _cfg(scene, scn_name, report) -> Sink:
    s = Sink(report)
    r = scene.render
    s.set("scene.file", '"' + scn_name + '"')
    s.set("film.width", str(r.width or 640))
    s.set("film.height", str(r.height or 480))
    src = next((x for x in r.sources if x.format == "luxcore" and x.directive == "cfg"), None)
    engine = r.integrator_params.get("engine") if src is not None else None
    if engine is None:
        engine = ENGINE_FOR.get(r.integrator or "path")
        if engine is None:
            report.warn("unsupported-feature", f"integrator {r.integrator!r} has no LuxCore engine; PATHCPU")
            engine = "PATHCPU"
    s.set("renderengine.type", '"' + engine + '"')
    if r.max_depth is not None:
        b = pathdepth.max_depth_to_lux_depth(r.max_depth)
        if r.max_depth < 0:
            report.warn("unsupported-parameter", f"unbounded path depth written as LuxCore depth {b}")
        elif r.max_depth < 2:
            report.warn("unsupported-parameter", f"max depth {r.max_depth} (no direct lighting) has no "
                        "LuxCore depth: written as 1, which renders direct lighting")
        s.set("path.pathdepth.total", str(b))
        if src is None:   # LuxCore caps diffuse/glossy at 4 by default: the canonical depth is total
            for k in ("diffuse", "glossy", "specular"):
                s.set(f"path.pathdepth.{k}", str(b))
    if r.rr_depth is not None:
        s.set("path.russianroulette.depth", str(pathdepth.max_depth_to_lux_depth(r.rr_depth)))
    if r.sampler:
        sampler = SAMPLERS.get(r.sampler.lower())
        if sampler is None:
            report.warn("unsupported-feature", f"sampler {r.sampler!r} written as LuxCore SOBOL")
            sampler = "SOBOL"
        s.set("sampler.type", '"' + sampler + '"')
    if r.spp is not None:
        s.set("batch.haltspp", str(int(r.spp)))
    fname = (r.filter or "").lower()
    if r.filter:
        f = r.filter.upper() if r.filter.upper() in FILTERS else FILTER_SUBSTITUTES.get(fname)
        if f is None:
            report.warn("unsupported-feature", f"pixel filter {r.filter!r} has no LuxCore equivalent; "
                        "LuxCore's default used")
        else:
            if f != r.filter.upper():
                report.warn("approximated-camera", f"pixel filter {r.filter!r} written as LuxCore {f} of "
                            "the same radius")
            s.set("film.filter.type", '"' + f + '"')
    # LuxCore's default width is 2 px whatever the filter (measured, importers/luxcore/reader.py);
    # the canonical default is pbrt's.
    fp = r.filter_params
    width = fp.get("radius_x", fp.get("radius_y", fp.get("radius", FILTER_RADIUS.get(
        fname, OTHER_FILTER_RADIUS.get(fname)))))
    if "radius_y" in r.filter_params and r.filter_params["radius_y"] != width:
        report.warn("unsupported-parameter", "LuxCore filters have one width: radius_x written for both axes")
    if width is not None:
        s.set("film.filter.width", fmt_float(width))
    if fname == "gaussian" and "alpha" in fp:    # LuxCore's gaussian is pbrt-v3's exp(-alpha x^2)
        s.set("film.filter.gaussian.alpha", fmt_float(fp["alpha"]))
    elif fname == "gaussian" and any(k in fp and fp[k] != 0.5 for k in ("sigma", "stddev")):
        report.warn("unsupported-parameter", "gaussian filter deviation not written to LuxCore (its alpha "
                    "2 is a deviation of 0.5 px)")
    if src is not None:
        for k, prm in src.params.items():
            s.raw(k, prm)
    else:
        s.set("film.imagepipeline.0.type", '"TONEMAP_LINEAR"')
        s.set("film.imagepipeline.1.type", '"GAMMA_CORRECTION"')
        s.set("film.imagepipeline.1.value", "2.2")
    return s


def warn_lookat(m, target: str, report) -> None:
    """A look-at keeps eye, direction and up only: a frame that is not orthonormal within 1e-9
    (scale, shear, 6-digit rounding) comes back re-orthonormalised."""
    err = frames.orthonormality_error(m)
    if err > ORTHONORMAL_TOL:
        report.warn("approximated-camera", f"camera matrix is not orthonormal (off by {err:.2g}); written as a "
                    f"{target} look-at, which re-orthonormalises it")


def _camera(sink, scene, report):
    c = scene.camera
    if c is None:
        return
    m = frames.camera_from_blender(c.matrix, "luxcore")
    # a mirrored camera (det < 0, e.g. from pbrt's left-handed LookAt): the look-at of the
    # unmirrored frame plus a screen window with x reversed mirrors the image exactly
    mirrored = frames.reverses_orientation(m)
    if mirrored:
        m = m @ np.diag([-1.0, 1.0, 1.0, 1.0])
    warn_lookat(m, "LuxCore", report)     # this writer's LuxCore camera is a look-at (finding 10)
    scale = np.linalg.norm(m[:3, :3], axis=0)
    orig, d, up = m[:3, 3], m[:3, 2] / scale[2], m[:3, 1] / scale[1]
    types = {"perspective": "perspective", "orthographic": "orthographic", "spherical": "environment"}
    t = types.get(c.projection)
    if t is None:
        report.warn("approximated-camera", f"{c.projection} camera written as LuxCore perspective")
        t = "perspective"
    p = "scene.camera."
    sink.set(p + "type", '"' + t + '"')
    sink.set(p + "lookat.orig", nums(orig))
    sink.set(p + "lookat.target", nums(orig + d))
    sink.set(p + "up", nums(up))
    w, h = scene.render.width or 640, scene.render.height or 480
    if t == "perspective" and c.fov is not None:
        fov = c.fov if c.fov_axis in (cam_f.LUX_FOV_AXIS, "longer") else \
            cam_f.convert_fov(c.fov, c.fov_axis, cam_f.LUX_FOV_AXIS, w, h)
        sink.set(p + "fieldofview", fmt_float(fov))
    if c.lens_radius:
        sink.set(p + "lensradius", fmt_float(c.lens_radius))
    if c.focal_distance is not None:
        sink.set(p + "focaldistance", fmt_float(c.focal_distance))
    window = c.screen_window
    if window is None and t == "orthographic" and c.ortho_scale is not None:
        hx, hy = cam_f.ortho_half_extents(
            c.ortho_scale, w, h, {"x": "HORIZONTAL", "y": "VERTICAL"}.get(c.fov_axis, "AUTO"))
        window = (-hx, hx, -hy, hy)
    if mirrored:
        x0, x1, y0, y1 = window if window is not None else cam_f.lux_default_screen_window(w, h)
        window = (x1, x0, y0, y1)
    if window is not None:
        sink.set(p + "screenwindow", nums(window))
    for attr, key in (("near_clip", "cliphither"), ("far_clip", "clipyon"), ("shutter_open", "shutteropen"),
                      ("shutter_close", "shutterclose")):
        if getattr(c, attr) is not None:
            sink.set(p + key, fmt_float(getattr(c, attr)))
    if c.medium:
        sink.set(p + "volume", '"' + sink.name("volume", c.medium) + '"')
    if c.source is not None and c.source.format == "luxcore":
        for k, prm in c.source.params.items():
            sink.raw(p + k, prm)


def _volumes(sink, scene, report):
    for name, md in scene.media.items():
        p = f"scene.volumes.{sink.name('volume', name)}."
        src = md.source if (md.source is not None and md.source.format == "luxcore") else None
        if md.kind == "homogeneous":
            sig_s = md.params.get("sigma_s", 0.0)
            clear = (src is not None and src.type == "clear") or (isinstance(sig_s, float) and sig_s == 0.0
                                                                  and "g" not in md.params)
            sink.set(p + "type", '"clear"' if clear else '"homogeneous"')
            if "sigma_a" in md.params:
                sink.set(p + "absorption", wmat.color(md.params["sigma_a"], sink, name + "_a", "unbounded"))
            if not clear:
                sink.set(p + "scattering", wmat.color(sig_s, sink, name + "_s", "unbounded"))
                if "g" in md.params:
                    sink.set(p + "asymmetry", wmat.color(md.params["g"], sink, name + "_g", "unbounded"))
            if "scale" in md.params:
                report.warn("approximated-texture", f"medium {name!r}: scale folded into nothing (LuxCore "
                            "has no density scale)") if not isinstance(md.params["scale"], float) else None
        elif src is not None:
            sink.set(p + "type", '"' + src.type + '"')
        else:
            report.warn("unsupported-feature", f"medium {name!r} ({md.kind}) written as a clear volume")
            sink.set(p + "type", '"clear"')
        if src is not None:
            for k, prm in src.params.items():
                sink.raw(p + k, prm)


def _emission_key(o) -> str:
    e = o.emission
    if e is None:
        return ""
    src = "" if e.source is None else repr(sorted((k, v.value) for k, v in e.source.params.items()))
    return f"{value_text(e.color)} {e.scale} {value_text(e.params)} {src}"


def _flatten(scene):
    """Top-level objects with instances expanded (LuxCore instancing is shared shapes)."""
    for o in scene.objects:
        if o.instance_of and o.instance_of in scene.instance_groups:
            for member in scene.instance_groups[o.instance_of].objects:
                from dataclasses import replace
                yield replace(member, name=f"{o.name}_{member.name}", matrix=o.matrix @ member.matrix,
                              material=member.material or o.material)
        else:
            yield o


def _objects(sink, scene, out_dir, stem, options, report, written):
    """Write meshes, shapes and objects; return material variants
    {(material, emission key, media): (written name, material, emission, media)}."""
    mesh_dir = os.path.join(out_dir, stem + "-meshes")
    mesh_written: dict = {}
    meshes = dict(scene.meshes)     # plus tessellated analytic shapes (the scene is not changed)
    tessellated: dict = {}
    modifiers: dict = {}
    variants: dict = {}
    mat_users: dict = {}
    for o in _flatten(scene):
        s = o.shape
        if s is None:
            continue
        mesh_name = s.mesh
        if s.kind != "mesh" or mesh_name not in meshes:
            # one mesh per distinct analytic shape (objects sharing a name may differ in size)
            key = (s.kind, value_text(s.params))
            if key not in tessellated:
                mesh = tessellate_shape(s, o.name, "LuxCore", options, report)
                if mesh is None:
                    continue
                name, i = mesh.name, 1
                while name in meshes:
                    i += 1
                    name = f"{mesh.name}_{i}"
                mesh.name = name
                meshes[name] = mesh
                tessellated[key] = name
            mesh_name = tessellated[key]
        if s.flip_normals:      # LuxCore has no orientation flag: a reversed copy of the mesh
            flipped = mesh_name + "__flipped"
            if flipped not in meshes:
                meshes[flipped] = reversed_winding(meshes[mesh_name], flipped)
            mesh_name = flipped
        if mesh_name not in mesh_written:
            shape = sink.name("shape", mesh_name)
            os.makedirs(mesh_dir, exist_ok=True)
            fpath = os.path.join(mesh_dir, shape + ".ply")
            write_mesh_file(fpath, meshes[mesh_name])
            written.append(fpath)
            sink.set(f"scene.shapes.{shape}.type", '"mesh"')
            sink.set(f"scene.shapes.{shape}.ply", '"' + os.path.relpath(fpath, out_dir).replace(os.sep, "/") + '"')
            mesh_written[mesh_name] = shape
        shape_name = mesh_written[mesh_name]
        if s.source is not None and s.source.format == "luxcore" and s.source.directive == "scene.shapes":
            shape_name = _modifiers(sink, s.source, shape_name, modifiers, report, o.name)
        media = (o.interior_medium, o.exterior_medium)
        key = (o.material, _emission_key(o), media)
        if key not in variants:
            n_before = mat_users.get(o.material, 0)
            mat_users[o.material] = n_before + 1
            base = o.material or "__default"
            out_name = sink.name("material", base) if n_before == 0 else \
                sink.name("material_variant", f"{safe(base)}_v{n_before + 1}")
            if o.material not in scene.materials:
                if o.material:
                    report.warn("unsupported-feature", f"object {o.name!r}: material {o.material!r} missing; "
                                "a default matte is written")
                out_name = sink.name("material_variant", f"__default_v{len(variants) + 1}")
            variants[key] = (out_name, o.material, o.emission, media)
        out_name = variants[key][0]
        p = f"scene.objects.{sink.unique('object', o.name)}."
        sink.set(p + "shape", '"' + shape_name + '"')
        sink.set(p + "material", '"' + out_name + '"')
        m = frames.object_from_blender(o.matrix, "luxcore")
        if not np.array_equal(m, IDENTITY):     # exact (allclose costs 0.1 ms per object)
            sink.set(p + "transformation", matrix(m))
        if o.motion_matrix is not None:
            report.warn("motion-dropped", f"object {o.name!r}: motion transform not written")
        if o.source is not None and o.source.format == "luxcore":
            for k, prm in o.source.params.items():
                sink.raw(p + k, prm)
    return variants


def _modifiers(sink, rec, base_shape, written, report, obj_name):
    """Write the LuxCore shape modifiers of ``rec`` on top of the written mesh shape
    ``base_shape`` (each once per base shape); return the shape name the object uses."""
    chain = modifier_chain(rec)
    if not chain:
        report.warn("unsupported-feature", f"shape modifier {rec.type!r} of {obj_name!r} not written "
                    "(its record has no chain)")
        return base_shape
    below = base_shape
    for name, stype, params in chain:
        key = (below, name, stype, value_text({k: v.value for k, v in params.items()}))
        if key not in written:
            out = sink.unique("shape", name)
            sink.set(f"scene.shapes.{out}.type", '"' + stype + '"')
            sink.set(f"scene.shapes.{out}.source", '"' + below + '"')
            for k, prm in params.items():
                if k != "source":
                    sink.raw(f"scene.shapes.{out}.{k}", prm)
            written[key] = out
        below = written[key]
    return below

