"""LuxRender 1.x ``.lxs`` reader (with ``.lxm``/``.lxo`` includes).

Transform directives follow pbrt (LuxRender wiki "Scene file format"): the CTM
is world -> local; ``Camera`` takes the CTM as world -> camera; shapes and
lights take it as local -> world.  Frames: ``frames.object_to_blender`` for
objects, ``frames.camera_to_blender(m, "luxrender")`` for the camera and
spot/distant lights.  Paths resolve from the main ``.lxs`` folder.
"""
from __future__ import annotations

import math
import os

import numpy as np

from ...core.texture_types import mark_height_textures_float
from ...core import up_axis
from ...core.formulas import camera as cam_f
from ...core.formulas import frames, pathdepth
from ...core.report import ConversionError
from ...core.scene import Camera, InstanceGroup, Object, Scene, SourceRecord
from . import lexer, lights, materials, shapes
from . import textures as ltex
from . import values as V
from .parser import statements

#: LuxRender PixelFilter parameter -> canonical filter parameter (x/ywidth are radii, as pbrt's)
FILTER_PARAMS = {"xwidth": "radius_x", "ywidth": "radius_y", "alpha": "alpha", "B": "b", "C": "c"}
RENDER_DIRECTIVES = ("Film", "Sampler", "SurfaceIntegrator", "VolumeIntegrator", "PixelFilter",
                     "Accelerator", "Renderer")


class State:
    def __init__(self):
        self.ctm = np.eye(4)
        self.material = ""
        self.area = None          # (statement, params) of the current AreaLightSource
        self.interior = ""
        self.exterior = ""
        self.reverse = False
        self.light_group = ""

    def copy(self):
        s = State()
        s.__dict__.update(self.__dict__)
        s.ctm = self.ctm.copy()
        return s


def _rotate(angle, axis):
    a = np.asarray(axis, dtype=np.float64)
    a = a / np.linalg.norm(a)
    c, s = math.cos(math.radians(angle)), math.sin(math.radians(angle))
    x, y, z = a
    m = np.eye(4)
    m[:3, :3] = [[c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
                 [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
                 [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)]]
    return m


class FreshNames:
    """``scene.unique_name`` over a growing list in O(1) per name (the same names it gives:
    ``base``, ``base.002``, ...).  Why: one dict of every object name per ``ObjectInstance``
    plus a scan from ``.002`` made 25,250 instances of one object take minutes (quadratic)."""

    def __init__(self, items: list):
        self.items, self.synced, self.taken, self.next = items, 0, set(), {}

    def __call__(self, base: str) -> str:
        for o in self.items[self.synced:]:      # names appended by others since the last call
            self.taken.add(o.name)
        i = self.next.get(base, 1)
        name = base if i == 1 else f"{base}.{i:03d}"
        while name in self.taken:
            i += 1
            name = f"{base}.{i:03d}"
        self.next[base] = i
        self.taken.add(name)
        self.synced = len(self.items)
        return name


def read(path: str, report, options: dict) -> Scene:
    options = options or {}
    main_dir = os.path.dirname(os.path.abspath(path))
    search = options.get("search_paths") or []
    # the user's choice to go on past files missing from a scene (cli --skip-missing): a missing
    # Include or mesh file is then a located warning and what it held is left out
    skip = bool(options.get("skip_missing") or options.get("skip_missing_meshes"))
    missing = [] if skip else None
    stream = lexer.tokenize(os.path.abspath(path), main_dir, search, missing=missing)
    for mpath, where in missing or ():
        report.warn("missing-file", f"included file not found: {mpath}; what it holds was left out "
                    "(skip_missing)", where)
    scene = Scene(source_path=os.path.abspath(path), source_format="luxrender")
    scene.render.width, scene.render.height = 640, 480     # LuxRender film defaults

    def resolve(name):
        if not name:
            return None
        p = lexer.resolve(name, main_dir, search)
        return p if os.path.exists(p) else None

    st_stack, state, named_cs = [], State(), {}
    group = None
    counter = {"n": 0}
    cam_mirrored = False
    instance_name = FreshNames(scene.objects)
    for st in statements(stream, report):
        d, a, prm = st.directive, st.args, st.params
        if d == "Identity":
            state.ctm = np.eye(4)
        elif d == "Translate":
            m = np.eye(4)
            m[:3, 3] = a[0]
            state.ctm = state.ctm @ m
        elif d == "Scale":
            state.ctm = state.ctm @ np.diag([a[0][0], a[0][1], a[0][2], 1.0])
        elif d == "Rotate":
            state.ctm = state.ctm @ _rotate(a[0][0], a[0][1:4])
        elif d == "LookAt":
            v = a[0]
            try:
                m, degenerate = frames.look_at(v[0:3], v[3:6], v[6:9])
            except ValueError:
                raise ConversionError("LookAt with identical eye and target", st.location) from None
            if degenerate:
                report.warn("degenerate-frame", "LookAt up is parallel to the view direction", st.location)
            state.ctm = state.ctm @ np.linalg.inv(m)
        elif d in ("Transform", "ConcatTransform"):
            m = np.asarray(a[0], dtype=np.float64).reshape(4, 4).T     # pbrt-style column-major
            state.ctm = m if d == "Transform" else state.ctm @ m
        elif d == "CoordinateSystem":
            named_cs[a[0]] = state.ctm.copy()
        elif d == "CoordSysTransform":
            if a[0] in named_cs:
                state.ctm = named_cs[a[0]].copy()
            else:
                report.warn("unsupported-feature", f"unknown coordinate system {a[0]!r}", st.location)
        elif d in ("AttributeBegin", "TransformBegin"):
            st_stack.append((d, state.copy()))
        elif d in ("AttributeEnd", "TransformEnd"):
            if not st_stack:
                raise ConversionError(f"{d} without a matching begin", st.location)
            kind, saved = st_stack.pop()
            if d == "TransformEnd":
                state.ctm = saved.ctm
            else:
                state = saved
        elif d == "ReverseOrientation":
            state.reverse = not state.reverse
        elif d == "Camera":
            cam_mirrored = _camera(scene, st, a[0], prm, state.ctm, report)
            named_cs["camera"] = np.linalg.inv(state.ctm)
        elif d in RENDER_DIRECTIVES:
            _render(scene, st, a[0], prm)
        elif d == "WorldBegin":
            state.ctm = np.eye(4)
        elif d == "WorldEnd":
            pass
        elif d == "Texture":
            ltex.make_texture(a[0], a[1], a[2], prm, st, scene, resolve, report)
        elif d == "Material":
            counter["n"] += 1
            name = scene.unique_name(scene.materials, f"material_{counter['n']}")
            materials.make_material(name, a[0], prm, st, scene, resolve, report)
            state.material = name
        elif d == "MakeNamedMaterial":
            mtype = V.string(prm, "type", "matte")
            materials.make_material(a[0], mtype, prm, st, scene, resolve, report)
        elif d == "NamedMaterial":
            if a[0] not in scene.materials:
                report.warn("unsupported-feature", f"NamedMaterial {a[0]!r} is not defined", st.location)
            state.material = a[0]
        elif d == "MakeNamedVolume":
            shapes.make_volume(a[0], a[1], prm, st, scene, report)
        elif d == "Interior":
            state.interior = a[0]
        elif d == "Exterior":
            state.exterior = a[0]
        elif d == "LightGroup":
            state.light_group = a[0]
        elif d == "LightSource":
            lights.make_light(st, a[0], prm, state.ctm, state.light_group, scene, resolve, report)
        elif d == "AreaLightSource":
            state.area = (st, a[0], prm)
        elif d in ("Shape", "PortalShape"):
            if d == "PortalShape":
                report.warn("unsupported-feature", "PortalShape (a sampling hint) kept as a pass-through record",
                            st.location)
                scene.passthrough.append(V.record(st, a[0], prm))
                continue
            try:
                obj = shapes.make_object(st, a[0], prm, state, scene, resolve, report)
            except ConversionError as e:
                if not (skip and "not found" in e.message):
                    raise
                report.warn("missing-file", f"{e.message}; the shape was skipped (skip_missing)", e.location)
                continue
            if obj is not None:
                (group.objects if group is not None else scene.objects).append(obj)
        elif d == "ObjectBegin":
            st_stack.append(("ObjectBegin", state.copy()))
            group = InstanceGroup(a[0])
            scene.instance_groups[a[0]] = group
        elif d == "ObjectEnd":
            group = None
            if st_stack and st_stack[-1][0] == "ObjectBegin":
                state = st_stack.pop()[1]
        elif d == "ObjectInstance":
            if a[0] not in scene.instance_groups:
                raise ConversionError(f"ObjectInstance of undefined object {a[0]!r}", st.location)
            name = instance_name(f"{a[0]}_instance")
            scene.objects.append(Object(name, frames.instance_to_blender(state.ctm, "luxrender"), instance_of=a[0]))
        else:
            report.warn("unsupported-directive", f"{d} kept as a pass-through record", st.location)
            scene.passthrough.append(SourceRecord("luxrender", d, "", dict(prm), st.location))
    c = scene.camera
    if c is not None and c.screen_window is not None and cam_mirrored:
        # a reversed default window only mirrored the image (the matrix carries it now)
        if np.allclose(c.screen_window, cam_f.lux_default_screen_window(scene.render.width or 640,
                                                                      scene.render.height or 480)):
            c.screen_window = None
    mark_height_textures_float(scene)    # untyped textures: a bump height is a float
    # a Y-up scene turned upright (core/up_axis.py)
    return up_axis.make_upright(scene, up_axis.declared_up_axis([os.path.abspath(path)]))


def _camera(scene, st, ctype, prm, ctm, report):
    cam2world = np.linalg.inv(ctm)
    window = tuple(float(x) for x in prm["screenwindow"].value) if "screenwindow" in prm else None
    mirrored = window is not None and len(window) == 4 and window[0] > window[1]
    if mirrored:
        # x reversed: the image is mirrored left-right (pbrt-style ScreenToRaster; measured with
        # pyluxcore's ParseLXS), i.e. a camera frame with x negated, as the LuxRender writer writes it
        cam2world = cam2world @ np.diag([-1.0, 1.0, 1.0, 1.0])
        window = (window[1], window[0], window[2], window[3])
    c = Camera(matrix=frames.camera_to_blender(cam2world, "luxrender"))
    used = {"fov", "lensradius", "focaldistance", "screenwindow", "hither", "yon", "shutteropen",
            "shutterclose"}
    if ctype == "perspective":
        c.fov = V.number(prm, "fov", 90.0)
        c.fov_axis = cam_f.LUX_FOV_AXIS      # measured: the larger image axis
    elif ctype == "orthographic":
        c.projection = "orthographic"
    elif ctype == "environment":
        c.projection = "spherical"
    else:
        report.warn("approximated-camera", f"LuxRender camera {ctype!r} read as perspective", st.location)
    c.lens_radius = V.number(prm, "lensradius", 0.0)
    c.focal_distance = V.number(prm, "focaldistance")
    if window is not None:
        c.screen_window = window
    c.near_clip = V.number(prm, "hither")
    c.far_clip = V.number(prm, "yon")
    c.shutter_open = V.number(prm, "shutteropen")
    c.shutter_close = V.number(prm, "shutterclose")
    c.source = V.record(st, ctype, prm, used)
    scene.camera = c
    return mirrored              # the default window is known only once the Film is read


def _render(scene, st, rtype, prm):
    r = scene.render
    used = set()
    if st.directive == "Film":
        if "xresolution" in prm:
            r.width = int(V.number(prm, "xresolution"))
        if "yresolution" in prm:
            r.height = int(V.number(prm, "yresolution"))
        used = {"xresolution", "yresolution"}
    elif st.directive == "SurfaceIntegrator":
        r.integrator = {"bidirectional": "bdpt", "directlighting": "direct", "exphotonmap": "photon",
                        "sppm": "sppm", "distributedpath": "path"}.get(rtype, rtype)
        # LuxRender 1.x defaults: path maxdepth 16; bidirectional eyedepth 8 (wiki "Integrators")
        key = "eyedepth" if rtype == "bidirectional" else "maxdepth"
        default = {"path": 16, "bidirectional": 8, "directlighting": 5, "distributedpath": None}.get(rtype)
        if key in prm:
            r.max_depth = pathdepth.lux_depth_to_max_depth(int(V.number(prm, key)))
        elif default is not None:
            r.max_depth = pathdepth.lux_depth_to_max_depth(default)
        used = {key}
    elif st.directive == "Sampler":
        r.sampler = rtype
        if "pixelsamples" in prm:
            r.spp = int(V.number(prm, "pixelsamples"))
        used = {"pixelsamples"}
    elif st.directive == "PixelFilter":
        r.filter = rtype
        for k, canon in FILTER_PARAMS.items():     # canonical names as the pbrt reader's
            if k in prm:
                r.filter_params[canon] = V.number(prm, k)
                used.add(k)
    r.sources.append(V.record(st, rtype, prm, used))
