"""LuxRender 1.x writer: ``NAME.lxs`` (+ ``NAME-mat.lxm``/``NAME-geom.lxo`` with option
``split_includes``) and ``NAME-meshes/*.ply``.

Materials are declared with ``MakeNamedMaterial`` and used with ``NamedMaterial``;
meshes are ``plymesh`` (default) or ``trianglemesh`` with integer indices
(``mesh_format`` "inline").  Paths are relative to the ``.lxs`` folder, which is
where LuxRender resolves them.
"""
from __future__ import annotations

import os
from dataclasses import replace

import numpy as np

from ...core.assets import Assets
from ...core import up_axis
from ...core.formulas import camera as cam_f
from ...core.formulas import envmap, frames, pathdepth
from ...core.scene import Mesh, TextureRef
from ..luxcore.lights import projection_map
from ..luxcore.meshfiles import tessellate_shape, write_mesh_file
from ...importers.luxrender.reader import FILTER_PARAMS
from ..luxcore.writer import dependency_order, warn_lookat
from . import materials as wmat
from .params import Out, nums, param, raw, string, value

FMT = "luxrender"
RENDER_ORDER = ("Film", "PixelFilter", "Sampler", "SurfaceIntegrator", "VolumeIntegrator", "Accelerator",
                "Renderer")
INTEGRATOR = {"path": "path", "volpath": "path", "bdpt": "bidirectional", "direct": "directlighting",
              "photon": "exphotonmap", "sppm": "sppm"}


def _m16(m) -> str:
    """Row-major numpy -> LuxRender's column-major ``Transform [16]``."""
    return "[" + nums(np.asarray(m, dtype=np.float64).T.ravel()) + "]"


def write(scene, path: str, report, options: dict) -> list:
    options = options or {}
    up_marker = up_axis.marker_for(scene, up_axis.for_writing(scene))
    scene = up_axis.for_writing(scene)                # a Y-up source is written back Y-up
    out_dir = os.path.dirname(os.path.abspath(path))
    stem = os.path.splitext(os.path.basename(path))[0]
    written: list = []
    head, mats, geom = Out(report), Out(report), Out(report)
    mats.out_dir, mats.stem, mats.written = out_dir, stem, written

    assets = Assets(path, options, relative=False)    # ParseLXS resolves from its working folder
    image_path = assets.reference
    mats.assets = assets                              # the .nk file a metal names goes through it too

    head.add("# LuxRender 1.x scene written by PBR Bridge")
    if up_marker:
        head.add(up_marker)
    _camera(head, scene, report)
    _render(head, scene, report)
    head.add("WorldBegin")
    for name in dependency_order(scene.textures, lambda t: [v.name for v in t.params.values()
                                                            if isinstance(v, TextureRef)]):
        wmat.write_texture(mats, scene.textures[name], image_path, report)
    for name, md in scene.media.items():
        _volume(mats, name, md, report)
    for name in dependency_order(scene.materials, lambda m: m.children):
        if _is_folded(scene, name):
            continue
        wmat.write_material(mats, scene, scene.materials[name], name, report)
    _lights(head, scene, image_path, report)
    meshes = {"dir": os.path.join(out_dir, stem + "-meshes"), "written": {}, "out_dir": out_dir}
    for gname, g in scene.instance_groups.items():
        geom.add(f'ObjectBegin "{gname}"')
        for o in g.objects:
            _object(geom, scene, o, meshes, options, report, written)
        geom.add("ObjectEnd")
    for o in scene.objects:
        if o.instance_of:
            geom.add("AttributeBegin")
            geom.add("Transform " + _m16(frames.instance_from_blender(o.matrix, FMT)))
            geom.add(f'ObjectInstance "{o.instance_of}"')
            geom.add("AttributeEnd")
        else:
            _object(geom, scene, o, meshes, options, report, written)
    for rec in scene.passthrough:
        if rec.format != FMT:
            report.warn("unsupported-feature", f"{rec.format} {rec.directive} {rec.type} not written to LuxRender")
            continue
        args = f' "{rec.type}"' if rec.type else ""
        geom.add(f"{rec.directive}{args} " + " ".join(raw(k, p) for k, p in rec.params.items()))
    mat_text = "\n".join(mats.extra_textures + geom.extra_textures + head.extra_textures) + "\n" + mats.text()
    lxs = os.path.join(out_dir, stem + ".lxs")
    if options.get("split_includes"):
        for suffix, text in (("-mat.lxm", mat_text), ("-geom.lxo", geom.text())):
            p = os.path.join(out_dir, stem + suffix)
            with open(p, "w", encoding="utf-8") as f:
                f.write(text)
            written.append(p)
        body = head.text() + f'Include "{stem}-mat.lxm"\nInclude "{stem}-geom.lxo"\n'
    else:
        body = head.text() + mat_text + geom.text()
    with open(lxs, "w", encoding="utf-8") as f:
        f.write(body + "WorldEnd\n")
    written.append(lxs)
    return written + assets.files


def _is_folded(scene, name) -> bool:
    if name.endswith(wmat.rmat.SHINY_LOBES):
        users = [m for m in scene.materials.values() if name in m.children]
        return len(users) == 1 and wmat.is_read_shinymetal(scene, users[0])
    if not name.endswith("__base"):
        return False
    users = [m for m in scene.materials.values() if name in m.children]
    return len(users) == 1 and users[0].kind in ("bump", "normal_map")


def _camera(out, scene, report):
    c = scene.camera
    if c is None:
        return
    m = frames.camera_from_blender(c.matrix, FMT)
    # a mirrored camera (det < 0, e.g. pbrt's LookAt): the unmirrored LookAt plus a screen
    # window with x reversed (pyluxcore's ParseLXS renders a Transform camera black; measured)
    mirrored = frames.reverses_orientation(m)
    if mirrored:
        m = m @ np.diag([-1.0, 1.0, 1.0, 1.0])
    # LookAt, not Transform: pyluxcore's ParseLXS renders a Transform camera mirrored against the
    # same matrix given as LookAt (measured 2026-12-14: marker centroid x 14.3 vs 32.3 of 48 px)
    warn_lookat(m, "LuxRender", report)
    s = np.linalg.norm(m[:3, :3], axis=0)
    eye, d, up = m[:3, 3], m[:3, 2] / s[2], m[:3, 1] / s[1]
    out.add(f"LookAt {nums(eye)}  {nums(eye + d)}  {nums(up)}")
    types = {"perspective": "perspective", "orthographic": "orthographic", "spherical": "environment"}
    t = types.get(c.projection, "perspective")
    if c.projection not in types:
        report.warn("approximated-camera", f"{c.projection} camera written as LuxRender perspective")
    items = []
    w, h = scene.render.width or 640, scene.render.height or 480
    if t == "perspective" and c.fov is not None:
        fov = c.fov if c.fov_axis in (cam_f.LUX_FOV_AXIS, "longer") else \
            cam_f.convert_fov(c.fov, c.fov_axis, cam_f.LUX_FOV_AXIS, w, h)
        items.append(param("float", "fov", nums(fov)))
    if c.lens_radius:
        items.append(param("float", "lensradius", nums(c.lens_radius)))
    if c.focal_distance is not None:
        items.append(param("float", "focaldistance", nums(c.focal_distance)))
    window = c.screen_window
    if window is None and t == "orthographic" and c.ortho_scale is not None:
        hx, hy = cam_f.ortho_half_extents(c.ortho_scale, w, h,
                                          {"x": "HORIZONTAL", "y": "VERTICAL"}.get(c.fov_axis, "AUTO"))
        window = (-hx, hx, -hy, hy)
    if mirrored:
        x0, x1, y0, y1 = window if window is not None else cam_f.lux_default_screen_window(w, h)
        window = (x1, x0, y0, y1)
    if window is not None:
        items.append(param("float", "screenwindow", nums(window)))
    for attr, key in (("near_clip", "hither"), ("far_clip", "yon"), ("shutter_open", "shutteropen"),
                      ("shutter_close", "shutterclose")):
        if getattr(c, attr) is not None:
            items.append(param("float", key, nums(getattr(c, attr))))
    if c.source is not None and c.source.format == FMT:
        items += [raw(k, p) for k, p in c.source.params.items()]
    out.add(f'Camera "{t}" ' + " ".join(items))


#: LuxRender 1.x's pixel filters (LuxRender scene format, "PixelFilter")
LUXRENDER_FILTERS = ("box", "gaussian", "mitchell", "sinc", "triangle")


def _render(out, scene, report):
    r = scene.render
    srcs = {s.directive: s for s in r.sources if s.format == FMT}
    film = [param("integer", "xresolution", str(r.width or 640)), param("integer", "yresolution",
                                                                        str(r.height or 480))]
    if "Film" in srcs:
        out.add(f'Film "{srcs["Film"].type}" ' + " ".join(film + [raw(k, p) for k, p in srcs["Film"].params.items()]))
    else:
        out.add('Film "fleximage" ' + " ".join(film))
    if r.filter or "PixelFilter" in srcs:
        names = {v: k for k, v in FILTER_PARAMS.items()}
        items = [param("float", names[k], nums(v)) for k, v in r.filter_params.items() if k in names]
        s = srcs.get("PixelFilter")
        items += [raw(k, p) for k, p in s.params.items()] if s else []
        ftype = r.filter or s.type
        if ftype not in LUXRENDER_FILTERS:
            report.warn("unsupported-feature", f"pixel filter {ftype!r} has no LuxRender 1.x equivalent; "
                        "written as gaussian of the same radius")
            ftype = "gaussian"
        out.add(f'PixelFilter "{ftype}" ' + " ".join(items))
    if r.sampler or r.spp is not None or "Sampler" in srcs:
        s = srcs.get("Sampler")
        stype = s.type if s else ("lowdiscrepancy" if not r.sampler or r.sampler not in (
            "lowdiscrepancy", "random", "metropolis", "erpt", "sobol") else r.sampler)
        items = [param("integer", "pixelsamples", str(int(r.spp)))] if r.spp is not None else []
        items += [raw(k, p) for k, p in s.params.items()] if s else []
        out.add(f'Sampler "{stype}" ' + " ".join(items))
    if r.integrator or "SurfaceIntegrator" in srcs:
        s = srcs.get("SurfaceIntegrator")
        itype = s.type if s else INTEGRATOR.get(r.integrator)
        if itype is None:
            report.warn("unsupported-feature", f"integrator {r.integrator!r} written as LuxRender path")
            itype = "path"
        key = "eyedepth" if itype == "bidirectional" else "maxdepth"
        depth = _luxcore_binding_depth(scene, r, itype, report) if r.max_depth is not None else None
        items = [param("integer", key, str(depth))] if depth is not None else []
        if r.max_depth is not None and 0 <= r.max_depth < 2:
            report.warn("unsupported-parameter", f"max depth {r.max_depth} (no direct lighting) has no "
                        f"LuxRender {key}: written as 1, which renders direct lighting")
        if r.max_depth is not None and r.max_depth < 0:
            report.warn("unsupported-parameter", f"unbounded path depth written as LuxRender {key} "
                        f"{pathdepth.UNBOUNDED_BOUNCES}")
        items += [raw(k, p) for k, p in s.params.items()] if s else []
        out.add(f'SurfaceIntegrator "{itype}" ' + " ".join(items))
    for d in ("VolumeIntegrator", "Accelerator", "Renderer"):
        if d in srcs:
            out.add(f'{d} "{srcs[d].type}" ' + " ".join(raw(k, p) for k, p in srcs[d].params.items()))


def _luxcore_binding_depth(scene, r, itype, report) -> int:
    """LuxRender ``maxdepth`` (LuxCore's count: ParseLXS passes it to LuxCore's path.maxdepth,
    which sets the total and every per-kind cap) for the canonical ``max_depth``; a LuxCore
    source's per-kind caps (default diffuse/glossy 4 below the total) fold into the one depth
    LuxRender 1.x has (exporters/lux_depth.py single_max_depth, the rule of every one-depth
    writer). Measured, luxcore cornell (all matte, total 5, diffuse cap 4; 128 px, 64 spp,
    threads=1): the .lxs at maxdepth 5 rendered x1.040 (28.06 dB against the floor 30.10); with
    LuxCore's caps set on the parsed file x0.999, 29.86."""
    total = pathdepth.max_depth_to_lux_depth(r.max_depth)
    if r.max_depth < 2 or itype != "path":
        return total
    from ..lux_depth import single_max_depth
    depth, why = single_max_depth(scene)
    if why is None:
        return total
    depth = pathdepth.max_depth_to_lux_depth(depth)
    report.warn("unsupported-parameter", f"{why}: written as LuxRender maxdepth {depth}")
    return depth


def _volume(out, name, md, report):
    src = md.source if (md.source is not None and md.source.format == FMT) else None
    items = []
    if md.kind == "homogeneous":
        s = md.params.get("sigma_s", 0.0)
        clear = (src is not None and src.type == "clear") or (isinstance(s, float) and s == 0.0
                                                              and "g" not in md.params)
        t = "clear" if clear else "homogeneous"
        if clear:
            if "sigma_a" in md.params:
                items.append(value("color", "absorption", md.params["sigma_a"], out, name))
        else:
            for k in ("sigma_a", "sigma_s"):
                if k in md.params:
                    items.append(value("color", k, md.params[k], out, name))
            if "g" in md.params:
                items.append(value("color", "g", md.params["g"], out, name))
    elif src is not None:
        t = src.type
    else:
        report.warn("unsupported-feature", f"medium {name!r} ({md.kind}) written as a clear volume")
        t = "clear"
    if src is not None:
        items += [raw(k, p) for k, p in src.params.items()]
    out.add(f'MakeNamedVolume "{name}" "{t}" ' + " ".join(items))


def _light_items(l, out, name):
    items = [value("color", "L", l.color, out, name, mode="emission")]
    if l.scale != 1.0:
        items.append(param("float", "gain", nums(l.scale)))
    for k in ("power", "efficacy"):
        if k in l.params:
            items.append(param("float", k, nums(l.params[k])))
        elif l.kind == "area":      # LuxRender would normalise to its 100 W default: switch that off
            items.append(param("float", k, "0"))
    if l.source is not None and l.source.format == FMT:
        items += [raw(k, p) for k, p in l.source.params.items()]
    return items


def _lights(out, scene, image_path, report):
    group = None
    for l in scene.lights:
        g = l.params.get("light_group")
        if g and g != group:
            out.add(f'LightGroup "{g}"')
            group = g
        m = np.eye(4) if l.matrix is None else np.asarray(l.matrix, dtype=np.float64)
        items = _light_items(l, out, l.name)
        if l.kind == "point":
            mm = frames.object_from_blender(m, FMT)
            out.add("AttributeBegin")
            out.add("Transform " + _m16(mm))
            out.add('LightSource "point" ' + " ".join(items))
            out.add("AttributeEnd")
        elif l.kind in ("spot", "distant", "sun"):
            mm = frames.camera_from_blender(m, FMT)
            pos, d = mm[:3, 3], mm[:3, 2] / np.linalg.norm(mm[:3, 2])
            if l.kind == "sun":
                extra = [param("vector", "sundir", nums(-d))] + [param("float", k, nums(l.params[k]))
                                                                  for k in ("turbidity", "relsize") if k in l.params]
                out.add('LightSource "sun" ' + " ".join(extra + items))
                continue
            if l.kind == "distant":
                pos = np.zeros(3)
            extra = [param("point", "from", nums(pos)), param("point", "to", nums(pos + d))]
            if l.kind == "spot":
                extra += [param("float", k, nums(l.params[c])) for c, k in
                          (("cone_angle", "coneangle"), ("cone_delta_angle", "conedeltaangle")) if c in l.params]
            out.add(f'LightSource "{l.kind}" ' + " ".join(extra + items))
        elif l.kind == "projection":
            # LuxRender 1.x "projection" (wiki "LuxRender Lights": fov, mapname) emits along +Z of
            # the CTM, as pbrt's; its image is fitted to the shorter axis as pbrt's
            col, fn = projection_map(l, scene, report)
            items = _light_items(replace(l, color=col) if col is not l.color else l, out, l.name)
            extra = [param("float", "fov", nums(l.params["fov"]))] if "fov" in l.params else []
            if fn:
                extra.append(string("mapname", image_path(fn)))
            out.add("AttributeBegin")
            out.add("Transform " + _m16(frames.projector_from_blender(m, FMT)))
            out.add('LightSource "projection" ' + " ".join(extra + items))
            out.add("AttributeEnd")
        else:
            report.warn("unsupported-feature", f"{l.kind} light {l.name!r} not written to LuxRender")
    w = scene.world
    if w is None:
        return
    src_items = [raw(k, p) for k, p in w.source.params.items()] if (w.source is not None and
                                                                    w.source.format == FMT) else []
    gain = [param("float", "gain", nums(w.scale))] if w.scale != 1.0 else []
    if w.kind in ("constant", "envmap"):
        items = [value("color", "L", w.color, out, "world", mode="emission")] + gain
        lt = w.params.get("light_type", "infinite")
        if w.kind == "envmap":
            items.append(string("mapname", image_path(w.filename)))
            # LuxRender 1.x reads the map linearly by default (the reader stores 1.0), but
            # LuxCore's ParseLXS applies its infinite light's gamma 2.2 when none is given:
            # an explicit gamma keeps both linear (matpreview at 68x51: 9.6 -> 21.1 dB).
            items.append(param("float", "gamma", nums(w.params.get("gamma", 1.0))))
        out.add("AttributeBegin")
        if w.matrix is not None:
            out.add("Transform " + _m16(envmap.world_matrix_to_format(w.matrix, FMT)))
        out.add(f'LightSource "{lt}" ' + " ".join(items + src_items))
        out.add("AttributeEnd")
    elif w.kind in ("sky", "sun_sky"):
        lt = w.params.get("light_type", "sky2" if w.kind == "sky" else "sunsky2")
        items = _sky_gain(w, report)
        if "sun_direction" in w.params:
            items.append(param("vector", "sundir", nums(frames.point_from_blender(w.params["sun_direction"], FMT))))
        if "turbidity" in w.params:
            items.append(param("float", "turbidity", nums(w.params["turbidity"])))
        if "sun_relsize" in w.params and lt.startswith("sunsky"):
            items.append(param("float", "relsize", nums(w.params["sun_relsize"])))
        out.add(f'LightSource "{lt}" ' + " ".join(items + src_items))
        if w.kind == "sun_sky" and not lt.startswith("sunsky"):
            sitems = [param("vector", "sundir", nums(frames.point_from_blender(w.params.get("sun_direction",
                                                                                           (0, 0, 1)), FMT)))]
            if "sun_gain" in w.params:
                sitems.append(param("float", "gain", nums(w.params["sun_gain"])))
            for k in ("turbidity", "relsize"):
                if "sun_" + k in w.params:
                    sitems.append(param("float", k, nums(w.params["sun_" + k])))
            out.add('LightSource "sun" ' + " ".join(sitems))
    else:
        report.warn("unsupported-feature", f"world {w.kind!r} not written to LuxRender")


def _sky_gain(w, report) -> list:
    """A sky's brightness: ``color`` (LuxCore's ``gain``, e.g. twosided.scn's 8e-5) times
    ``scale``, as LuxRender's one ``"float gain"`` (a grey colour exactly; another colour by
    its channel mean, warned: LuxRender's sky has no colour)."""
    c = w.color
    if isinstance(c, (int, float)):
        g = float(c)
    elif isinstance(c, tuple) and len(c) == 3:
        g = sum(c) / 3.0
        if max(c) - min(c) > 1e-9 * max(abs(g), 1e-30):
            report.warn("approximated-light", f"sky colour {c} written as LuxRender's grey gain {g:.6g}")
    else:
        report.warn("approximated-light", f"sky colour {type(c).__name__} not written to LuxRender (gain 1)")
        g = 1.0
    g *= w.scale
    return [param("float", "gain", nums(g))] if g != 1.0 else []


def _object(out, scene, o, meshes, options, report, written):
    s = o.shape
    if s is None:
        return
    out.add(f"AttributeBegin # {o.name}")
    out.add("Transform " + _m16(frames.object_from_blender(o.matrix, FMT)))
    if o.motion_matrix is not None:
        report.warn("motion-dropped", f"object {o.name!r}: motion transform not written")
    if o.material:
        out.add(f'NamedMaterial "{o.material}"')
    if o.interior_medium:
        out.add(f'Interior "{o.interior_medium}"')
    if o.exterior_medium:
        out.add(f'Exterior "{o.exterior_medium}"')
    if o.emission is not None:
        e = o.emission
        g = e.params.get("light_group")
        if g:
            out.add(f'LightGroup "{g}"')
        out.add('AreaLightSource "area" ' + " ".join(_light_items(e, out, o.name)))
    if s.flip_normals:
        out.add("ReverseOrientation")
    src_items = [raw(k, p) for k, p in s.source.params.items()] if (s.source is not None and
                                                                    s.source.format == FMT) else []
    if s.kind == "mesh" and s.mesh in scene.meshes:
        mesh = scene.meshes[s.mesh]
        stype = s.source.type if (s.source is not None and s.source.format == FMT) else ""
        if s.params.get("subdivision") == "loop":     # LuxRender's loopsubdiv is pbrt's: native
            src_items = [i for i in src_items if '"integer nlevels"' not in i]
            out.add(_inline(mesh, "loopsubdiv") + " " + " ".join(
                [param("integer", "nlevels", str(int(s.params.get("levels", 3))))] + src_items))
        elif options.get("mesh_format") == "inline":
            out.add(_inline(mesh, "loopsubdiv" if stype == "loopsubdiv" else "trianglemesh") + " " +
                    " ".join(src_items))
        else:
            if stype == "loopsubdiv":
                report.warn("approximated-shape", f"loopsubdiv {o.name!r} written as its control mesh (plymesh)")
                src_items = [i for i in src_items if '"integer nlevels"' not in i]
            if s.mesh not in meshes["written"]:
                os.makedirs(meshes["dir"], exist_ok=True)
                fp = os.path.join(meshes["dir"], _safe(s.mesh) + ".ply")
                write_mesh_file(fp, mesh)
                written.append(fp)
                meshes["written"][s.mesh] = os.path.relpath(fp, meshes["out_dir"]).replace(os.sep, "/")
            out.add('Shape "plymesh" ' + " ".join([string("filename", meshes["written"][s.mesh])] + src_items))
    elif s.kind in ("sphere", "disk", "cylinder", "cone", "paraboloid", "hyperboloid"):
        names = {"inner_radius": "innerradius"}
        items = []
        for k, v in s.params.items():
            pt = "point" if k in ("p1", "p2") else "float"
            items.append(param(pt, names.get(k, k), nums(v)))
        out.add(f'Shape "{s.kind}" ' + " ".join(items + src_items))
    else:
        mesh = tessellate_shape(s, o.name, "LuxRender", options, report)
        if mesh is not None:
            key = ("tessellated", o.name, s.kind)
            if key not in meshes["written"]:
                os.makedirs(meshes["dir"], exist_ok=True)
                base = _safe(f"{o.name}_{s.kind}_tessellated")
                fp, i = os.path.join(meshes["dir"], base + ".ply"), 1
                while fp in written:
                    i += 1
                    fp = os.path.join(meshes["dir"], f"{base}_{i}.ply")
                write_mesh_file(fp, mesh)
                written.append(fp)
                meshes["written"][key] = os.path.relpath(fp, meshes["out_dir"]).replace(os.sep, "/")
            out.add('Shape "plymesh" ' + string("filename", meshes["written"][key]))
    out.add("AttributeEnd")


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "mesh"


def _inline(mesh: Mesh, stype: str) -> str:
    """``trianglemesh`` with integer indices (faces with more than 3 corners fanned)."""
    idx = np.asarray(mesh.indices, dtype=np.int64)
    if mesh.face_sizes is not None:
        sizes = np.asarray(mesh.face_sizes, dtype=np.int64)
        starts = np.cumsum(sizes) - sizes
        ntri = np.maximum(sizes - 2, 0)
        face = np.repeat(np.arange(len(sizes)), ntri)
        k = np.arange(ntri.sum()) - np.repeat(np.cumsum(ntri) - ntri, ntri)
        tri = np.stack([idx[starts[face]], idx[starts[face] + k + 1], idx[starts[face] + k + 2]], axis=1)
        idx = tri.ravel()
    parts = [f'Shape "{stype}"', param("integer", "indices", " ".join(idx.astype(str).tolist())),
             param("point", "P", nums(mesh.positions))]
    if mesh.normals is not None:
        parts.append(param("normal", "N", nums(mesh.normals)))
    if mesh.uvs is not None:
        parts.append(param("float", "uv", nums(mesh.uvs)))
    return " ".join(parts)
