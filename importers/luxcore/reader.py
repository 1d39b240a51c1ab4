"""LuxCore SDL reader: ``.cfg`` (render configuration naming a ``.scn``) or ``.scn`` alone.

Facts: LuxCore SDL reference manual v2.  ``scene.file`` in the ``.cfg`` names the
scene; ``scene.*`` keys in the ``.cfg`` itself (often the camera) apply to the scene
too.  Paths are resolved as ``paths.Resolver`` documents.  Frames: world through
``frames.object_to_blender``, camera and spot/distant lights through
``frames.camera_to_blender(m, "luxcore")``.
"""
from __future__ import annotations

import os
import re

import numpy as np

from ...core.texture_types import mark_height_textures_float
from ...core import ply
from ...core import up_axis
from ...core.formulas import camera as cam_f
from ...core.formulas import frames, pathdepth
from ...core.report import ConversionError
from ...core.scene import (Camera, Location, Medium, Mesh, Object, Param, RenderSettings, Scene, Shape,
                           SourceRecord)
from . import common, lights, materials, textures
from .paths import Resolver
from .props import group, parse_file

SCENE_GROUPS = ("camera", "lights", "materials", "textures", "shapes", "objects", "volumes")
ENGINES = {"PATHCPU": "path", "PATHOCL": "path", "TILEPATHCPU": "path", "TILEPATHOCL": "path",
           "RTPATHCPU": "path", "RTPATHOCL": "path", "BIDIRCPU": "bdpt", "BIDIRVMCPU": "vcm",
           "LIGHTCPU": "light"}
CFG_CONVERTED = {"scene.file", "film.width", "film.height", "renderengine.type", "path.pathdepth.total",
                 "path.maxdepth", "path.russianroulette.depth", "sampler.type", "batch.haltspp",
                 "film.filter.type", "film.filter.width", "film.filter.gaussian.alpha"}
#: LuxCore 2.11.2's defaults where the canonical (pbrt) ones differ, measured with pyluxcore
#: (PATHCPU, 64x48, 1024 spp, one thread): a cfg without film.filter.* renders as
#: BLACKMANHARRIS width 2.0 (RMS difference 0.00108 = the seed-to-seed floor 0.00108; width 1.5:
#: 0.0075, 1.75: 0.0035, 2.25: 0.0034); BOX and MITCHELL without a width render as width 2.0 too.
#: Diffuse bounces are capped at 4 (diffuse 4 = floor; diffuse 6: 1% brighter, on luxcore simple).
#: Clamping is off by default and Russian roulette (depth 3, cap 0.5) is unbiased: neither is stored.
LUXCORE_DEFAULT_FILTER = "blackmanharris"
LUXCORE_DEFAULT_FILTER_WIDTH = 2.0
LUXCORE_DEPTH_CAPS = {"diffuse": 4, "glossy": 4, "specular": 6}


def safe_name(name: str) -> str:
    """LuxCore names are the segment between dots of a key: no dots, no spaces."""
    return re.sub(r"[.\s=#\"]", "_", name) or "unnamed"


def read(path: str, report, options: dict) -> Scene:
    options = options or {}
    resolver = Resolver(path, options.get("search_paths"), report)
    scene = Scene(source_path=os.path.abspath(path), source_format="luxcore")
    cfg_props = {}
    if path.lower().endswith(".cfg"):
        cfg_props = parse_file(path)
        sf = cfg_props.get("scene.file")
        if sf is None:
            raise ConversionError("render configuration has no scene.file", Location(path, 1, 1))
        scn_path = resolver.resolve(common.text(sf))
        if scn_path is None:
            raise ConversionError(f"scene file {common.text(sf)!r} not found (searched the .cfg folder, "
                                  "its parents and the search paths)", sf.location)
        scn_props = parse_file(scn_path)
        main_files = [path, scn_path]
        props = dict(scn_props)
        for k, p in cfg_props.items():          # the .cfg's scene.* keys apply to the scene as well
            if k.startswith("scene.") and k != "scene.file":
                props[k] = p
    else:
        props = parse_file(path)
        main_files = [path]
    _render_settings(scene, cfg_props, report)
    _camera(scene, props, report)
    tex_groups = group(props, "scene.textures.")
    extras, consumed = materials.read_materials(group(props, "scene.materials."), tex_groups, scene, report,
                                               resolver)
    textures.read_textures(tex_groups, consumed, scene, resolver, report)
    lights.read_lights(group(props, "scene.lights."), scene, resolver, report)
    _old_style_lights(props, scene, resolver, report)
    _volumes(group(props, "scene.volumes."), scene, report)
    shape_meshes = _shapes(group(props, "scene.shapes."), scene, resolver, report)
    _objects(group(props, "scene.objects."), scene, shape_meshes, extras, resolver, report)
    rest = {k: p for k, p in props.items()
            if k.startswith("scene.") and k.split(".")[1] not in SCENE_GROUPS
            and not k.startswith(("scene.infinitelight.", "scene.skylight.", "scene.sunlight."))}
    if rest:
        scene.passthrough.append(SourceRecord(
            "luxcore", "scene", "", {k[len("scene."):]: Param("bare", list(p.values)) for k, p in rest.items()},
            next(iter(rest.values())).location))
    mark_height_textures_float(scene)    # untyped textures: a bump height is a float
    # a Y-up scene turned upright (core/up_axis.py)
    return up_axis.make_upright(scene, up_axis.declared_up_axis(main_files))


def _render_settings(scene, cfg, report):
    r = scene.render
    get = cfg.get
    r.width = int(common.number(get("film.width"))) if get("film.width") else 640
    r.height = int(common.number(get("film.height"))) if get("film.height") else 480
    if not cfg:
        _filter(r, cfg, report)
        return
    engine = common.text(get("renderengine.type")) if get("renderengine.type") else "PATHCPU"
    r.integrator = ENGINES.get(engine.upper(), engine.lower())
    r.integrator_params["engine"] = engine
    depth = get("path.pathdepth.total") or get("path.maxdepth")
    r.max_depth = pathdepth.lux_depth_to_max_depth(int(common.number(depth))) if depth else \
        pathdepth.lux_depth_to_max_depth(6)
    if get("path.russianroulette.depth"):
        r.rr_depth = pathdepth.lux_depth_to_max_depth(int(common.number(get("path.russianroulette.depth"))))
    r.sampler = common.text(get("sampler.type")).lower() if get("sampler.type") else "sobol"
    if get("batch.haltspp"):
        r.spp = int(common.number(get("batch.haltspp")))
    _filter(r, cfg, report)
    _depth_caps(r, cfg, report)
    rest = {k: Param("quoted" if p.quoted and any(p.quoted) else "bare", list(p.values))
            for k, p in cfg.items() if k not in CFG_CONVERTED and not k.startswith("scene.")}
    r.sources.append(SourceRecord("luxcore", "cfg", "", rest, Location(scene.source_path)))


def _filter(r, cfg, report):
    """The pixel filter LuxCore renders, stored explicitly: a scene that sets no filter (or no
    width) means LuxCore's default, which differs from the canonical (pbrt) defaults."""
    get = cfg.get
    if get("film.filter.type"):
        r.filter = common.text(get("film.filter.type")).lower()
    else:
        r.filter = LUXCORE_DEFAULT_FILTER
        report.notes.append(f"film.filter.type not set: LuxCore's default {LUXCORE_DEFAULT_FILTER} stored")
    if r.filter == "none":
        return
    if get("film.filter.width"):
        # LuxCore's filter width is a radius in pixels, like pbrt's xwidth (luxrays Filter(xw, yw))
        w = common.number(get("film.filter.width"))
    else:
        w = LUXCORE_DEFAULT_FILTER_WIDTH
        report.notes.append(f"film.filter.width not set: LuxCore's default {w} px stored")
    r.filter_params["radius_x"] = r.filter_params["radius_y"] = w
    if r.filter == "gaussian" and get("film.filter.gaussian.alpha"):   # pbrt-v3's alpha, same function
        r.filter_params["alpha"] = common.number(get("film.filter.gaussian.alpha"))


def _depth_caps(r, cfg, report):
    """LuxCore also caps each kind of bounce (``path.pathdepth.diffuse/glossy/specular``,
    defaults 4/4/6; ``path.maxdepth`` alone sets every kind, formulas.pathdepth.luxcore_depth_caps);
    the canonical depth is the total only, which other targets apply to every kind unless
    their writer folds the caps in: warn where a cap is below the total."""
    if r.max_depth is None or r.integrator != "path":     # the caps are the path engines' keys
        return
    keys = ["path.maxdepth"] + [f"path.pathdepth.{k}" for k in ("total", *LUXCORE_DEPTH_CAPS)]
    depths = {k: int(common.number(cfg[k])) for k in keys if cfg.get(k)}
    total, caps = pathdepth.luxcore_depth_caps(depths)
    low = {k: v for k, v in caps.items() if v < total}
    if low:
        report.warn("unsupported-parameter", "LuxCore caps " + ", ".join(f"{k} bounces at {v}" for k, v in low.items())
                    + f" below the total depth {total} (path.pathdepth.*, LuxCore defaults 4/4/6); "
                    "other targets apply the total to every kind of bounce unless their writer "
                    "folds the caps in")


def _camera(scene, props, report):
    cam = group(props, "scene.")["camera"] if any(k.startswith("scene.camera.") for k in props) else {}
    if not cam:     # no camera key at all: store none (invent nothing; the writer writes none either)
        return
    c = Camera()
    ctype = common.text(cam["type"]) if "type" in cam else "perspective"
    used = {"type", "lookat", "lookat.orig", "lookat.target", "up", "transformation", "fieldofview",
            "lensradius", "focaldistance", "screenwindow", "cliphither", "clipyon", "shutteropen",
            "shutterclose"}
    if "lookat" in cam:
        v = common.floats(cam["lookat"])
        if len(v) < 6:
            raise ConversionError("scene.camera.lookat needs 6 numbers (orig and target)", cam["lookat"].location)
        orig, target = v[:3], v[3:6]
    else:
        orig = common.vector(cam["lookat.orig"]) if "lookat.orig" in cam else (0.0, 10.0, 0.0)
        target = common.vector(cam["lookat.target"]) if "lookat.target" in cam else (0.0, 0.0, 0.0)
    up = common.vector(cam["up"]) if "up" in cam else (0.0, 0.0, 1.0)
    if "transformation" in cam:
        m = common.matrix(cam["transformation"])
    else:
        try:
            m, degenerate = frames.look_at(orig, target, up)
        except ValueError:
            raise ConversionError("camera orig and target are the same point",
                                  cam.get("lookat.orig", cam.get("lookat")).location) from None
        if degenerate:
            report.warn("degenerate-frame", "camera up is parallel to the view direction",
                        cam.get("up", cam.get("lookat.orig")).location if cam else None)
    window = tuple(common.vector(cam["screenwindow"], 4)) if "screenwindow" in cam else None
    if window is not None and window[0] > window[1]:
        # x reversed: LuxCore renders the image mirrored left-right (measured), which is a
        # camera frame with its x axis negated (determinant -1), as the LuxCore writer writes it
        m = np.asarray(m, dtype=np.float64) @ np.diag([-1.0, 1.0, 1.0, 1.0])
        window = (window[1], window[0], window[2], window[3])
        w, h = scene.render.width, scene.render.height      # read before the camera
        if w and h and np.allclose(window, cam_f.lux_default_screen_window(w, h), rtol=1e-6, atol=1e-9):
            window = None                   # the default window, only mirrored
    c.matrix = frames.camera_to_blender(m, "luxcore")
    c.projection = {"perspective": "perspective", "orthographic": "orthographic",
                    "environment": "spherical"}.get(ctype, ctype)
    if ctype not in ("perspective", "orthographic", "environment"):
        report.warn("approximated-camera", f"LuxCore camera type {ctype!r} read as perspective",
                    cam["type"].location)
        c.projection = "perspective"
    if c.projection == "perspective":
        c.fov = common.number(cam["fieldofview"]) if "fieldofview" in cam else 45.0
        c.fov_axis = cam_f.LUX_FOV_AXIS      # measured: the larger image axis
    if "lensradius" in cam:
        c.lens_radius = common.number(cam["lensradius"])
    if "focaldistance" in cam:
        c.focal_distance = common.number(cam["focaldistance"])
    if window is not None:
        c.screen_window = window
    if "cliphither" in cam:
        c.near_clip = common.number(cam["cliphither"])
    if "clipyon" in cam:
        c.far_clip = common.number(cam["clipyon"])
    if "shutteropen" in cam:
        c.shutter_open = common.number(cam["shutteropen"])
    if "shutterclose" in cam:
        c.shutter_close = common.number(cam["shutterclose"])
    if "volume" in cam:
        c.medium = common.text(cam["volume"])
        used.add("volume")
    c.source = common.record("scene.camera", ctype, cam, used) if cam else None
    scene.camera = c


def _old_style_lights(props, scene, resolver, report):
    """LuxCore 1.x ``scene.infinitelight.*`` / ``scene.skylight.*`` / ``scene.sunlight.*``."""
    old = {}
    for kind in ("infinitelight", "skylight", "sunlight"):
        sub = {k[len(f"scene.{kind}."):]: p for k, p in props.items() if k.startswith(f"scene.{kind}.")}
        if sub:
            sub["type"] = common.Prop("type", [{"infinitelight": "infinite", "skylight": "sky",
                                               "sunlight": "sun"}[kind]], next(iter(sub.values())).location)
            old[kind] = sub
    if old:
        lights.read_lights(old, scene, resolver, report)


def _volumes(groups, scene, report):
    for name, props in groups.items():
        vtype = common.text(props["type"]) if "type" in props else ""
        loc = props.get("type", next(iter(props.values()))).location
        used = {"type", "absorption", "scattering", "asymmetry"}
        params = {}
        if vtype in ("clear", "homogeneous"):
            kind = "homogeneous"
            if "absorption" in props:
                params["sigma_a"] = common.value(props["absorption"])
            params["sigma_s"] = common.value(props["scattering"]) if vtype == "homogeneous" and \
                "scattering" in props else 0.0
            if vtype == "homogeneous" and "asymmetry" in props:
                params["g"] = common.value(props["asymmetry"])
        else:
            kind = "passthrough"
            used = {"type"}
            report.warn("unsupported-plugin", f"LuxCore volume type {vtype!r} ({name!r}) kept as a "
                        "pass-through record", loc)
        scene.media[name] = Medium(name, kind, params, common.record("scene.volumes", vtype, props, used, loc))


def _unique_mesh_name(scene, base):
    base = safe_name(base)
    name, i = base, 1
    while name in scene.meshes:
        i += 1
        name = f"{base}_{i}"
    return name


def _load_ply(written, p, scene, resolver, report, name, cache):
    path = resolver.resolve(written)
    if path is None:
        raise ConversionError(f"mesh file {written!r} not found (searched the main file's folder, its "
                              "parents and the search paths)", p.location)
    if path in cache:
        return cache[path]
    mesh = ply.read_ply(path, int_srgb=False)    # LuxCore reads uchar colours /255, not sRGB (measured)
    mesh.name = _unique_mesh_name(scene, name)
    scene.meshes[mesh.name] = mesh
    cache[path] = mesh.name
    return mesh.name


def _array(p, dtype):
    """A long numeric value as one numpy conversion (C parsing, no Python loop per number)."""
    try:
        return np.array(p.values, dtype=np.float64).astype(dtype)
    except ValueError:
        raise ConversionError(f"{p.key}: expected numbers", p.location) from None


def _inline_mesh(props, name, scene, loc):
    """``vertices``/``faces``/``uvs``/``normals`` keys (inlinedmesh, old object syntax)."""
    pos = _array(props["vertices"], np.float64).reshape(-1, 3)
    idx = _array(props["faces"], np.int64) if "faces" in props else np.zeros(0, np.int64)
    if len(idx) % 3 or (len(idx) and (idx.min() < 0 or idx.max() >= len(pos))):
        raise ConversionError(f"inline mesh {name!r}: faces are not triangles of valid vertex indices", loc)
    m = Mesh(_unique_mesh_name(scene, name), pos, idx)
    if "uvs" in props:
        m.uvs = _array(props["uvs"], np.float64).reshape(-1, 2)
    if "normals" in props:
        m.normals = _array(props["normals"], np.float64).reshape(-1, 3)
    scene.meshes[m.name] = m
    return m.name


#: LuxCore shape modifiers that only attach per-vertex AOV data (read by textures such as
#: hitpointvertexaov); the geometry is the source mesh's (LuxCore SDL manual, "Shapes")
AOV_MODIFIERS = {"pointiness", "harlequin", "islandaovmap", "randomtriangleaov", "edgedetectoraov"}


def _warn_modifier(report, stype, name, loc):
    if stype == "subdiv":     # OpenSubdiv Loop, reproduced by core.shape_modifiers for other targets
        report.warn("unsupported-feature", f"shape modifier {stype!r} ({name!r}) is written natively only for "
                    "LuxCore: other targets get its mesh pre-subdivided (LuxCore's OpenSubdiv Loop rules)", loc)
    elif stype in AOV_MODIFIERS:
        report.warn("unsupported-feature", f"shape modifier {stype!r} ({name!r}) is kept only for LuxCore: "
                    "other targets get its source mesh (exact geometry) without the vertex data it adds", loc)
    else:
        report.warn("unsupported-feature", f"shape modifier {stype!r} ({name!r}) is kept only for LuxCore: "
                    "other targets get its source mesh, unmodified", loc)


def modifier_record(name, stype, props, upstream, loc):
    """The SourceRecord of a LuxCore shape modifier, with everything needed to write its chain
    back exactly: its own keys (``source`` included), its name as ``@name``, and each upstream
    modifier's keys as ``@NAME.key`` (LuxCore names have no dots; ``@`` is no LuxCore key)."""
    rec = common.record("scene.shapes", stype, props, (), loc)
    rec.params["@name"] = Param("quoted", [name])
    if upstream is not None:
        up = upstream.params["@name"].value[0]
        rec.params[f"@{up}.type"] = Param("quoted", [upstream.type])
        for k, v in upstream.params.items():
            if k == "@name":
                continue
            rec.params[k if k.startswith("@") else f"@{up}.{k}"] = v
    return rec


def _shapes(groups, scene, resolver, report):
    """scene.shapes.NAME -> {shape name: (mesh name, SourceRecord or None)}."""
    out, cache = {}, {}
    pending = dict(groups)
    for _ in range(len(groups) + 1):     # modifiers name their source shape: resolve in dependency order
        for name, props in list(pending.items()):
            stype = common.text(props["type"]) if "type" in props else "mesh"
            loc = props.get("type", next(iter(props.values()))).location
            if stype == "mesh":
                if "ply" not in props:
                    raise ConversionError(f"mesh shape {name!r} has no ply", loc)
                out[name] = (_load_ply(common.text(props["ply"]), props["ply"], scene, resolver, report,
                                       name, cache), None)
            elif stype == "inlinedmesh":
                out[name] = (_inline_mesh(props, name, scene, loc), None)
            else:
                src = common.text(props["source"]) if "source" in props else ""
                if src not in out:
                    if src in pending:
                        continue
                    raise ConversionError(f"shape {name!r} names an undefined source shape {src!r}", loc)
                _warn_modifier(report, stype, name, loc)
                out[name] = (out[src][0], modifier_record(name, stype, props, out[src][1], loc))
            del pending[name]
        if not pending:
            break
    if pending:
        raise ConversionError(f"shapes with circular sources: {sorted(pending)}",
                              next(iter(next(iter(pending.values())).values())).location)
    return out


def _objects(groups, scene, shape_meshes, extras, resolver, report):
    cache = {}
    for name, props in groups.items():
        loc = next(iter(props.values())).location
        used = {"ply", "shape", "material", "transformation", "vertices", "faces", "uvs", "normals"}
        shape_src = None
        if "shape" in props or ("ply" in props and common.text(props["ply"]) in shape_meshes):
            sname = common.text(props.get("shape") or props["ply"])
            if sname not in shape_meshes:
                raise ConversionError(f"object {name!r} names an undefined shape {sname!r}",
                                      props.get("shape", props.get("ply")).location)
            mesh, shape_src = shape_meshes[sname]
        elif "ply" in props:
            mesh = _load_ply(common.text(props["ply"]), props["ply"], scene, resolver, report, name, cache)
        elif "vertices" in props:
            mesh = _inline_mesh(props, name, scene, loc)
        else:
            raise ConversionError(f"object {name!r} has no shape, ply or vertices", loc)
        mat = common.text(props["material"]) if "material" in props else ""
        if mat and mat not in scene.materials:
            report.warn("unsupported-feature", f"object {name!r} names an undefined material {mat!r}",
                        props["material"].location)
        m = common.matrix(props["transformation"]) if "transformation" in props else np.eye(4)
        emission, interior, exterior = extras.get(mat, (None, "", ""))
        if emission is not None:
            emission = _copy_light(emission, name)
        obj = Object(name, frames.object_to_blender(m, "luxcore"), Shape("mesh", mesh=mesh, source=shape_src), mat,
                     emission, interior, exterior,
                     source=common.record("scene.objects", "", props, used, loc))
        scene.objects.append(obj)


def _copy_light(light, name):
    from dataclasses import replace
    return replace(light, name=name, params=dict(light.params))
