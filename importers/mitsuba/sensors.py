"""Mitsuba sensors, films, filters, samplers and integrators -> canonical Camera / RenderSettings.

Facts (Mitsuba 0.6 docs ch. 8.9-8.12; Mitsuba 3 docs "Sensors", "Films",
"Reconstruction filters", "Samplers", "Integrators"): ``perspective``
(``fov`` on ``fov_axis`` x|y|diagonal|smaller|larger, default x; or
``focal_length`` "50mm" in 35 mm film equivalents, measured on the 36x24 mm
diagonal as Mitsuba 3's ``parse_fov`` does), ``thinlens`` (+ ``aperture_radius``,
``focus_distance``), ``orthographic`` (to_world scale sets the extent),
``spherical``/``radiancemeter``/``irradiancemeter``; near/far clip;
``hdrfilm``/``ldrfilm`` width 768, height 576 by default, ``crop_*``;
``rfilter`` default gaussian (stddev 0.5); sampler ``sample_count`` default 4;
integrator ``max_depth`` -1 (infinite) and ``rr_depth`` 5 by default.
"""
from __future__ import annotations

import math

import numpy as np

from ...core.formulas import frames
from ...core.scene import Camera

_PROJECTION = {"perspective": "perspective", "thinlens": "perspective", "orthographic": "orthographic",
               "telecentric": "orthographic", "spherical": "spherical"}
_INTEGRATOR = {"photonmapper": "photon", "ppm": "sppm"}
_FILTER_KEYS = ("radius", "stddev", "b", "c", "lobes")
_INTEGRATOR_SKIP = ("max_depth", "rr_depth")
#: Mitsuba integrator parameter defaults (0.6 and 3 docs, "Integrators")
INTEGRATOR_DEFAULTS = {"hide_emitters": False, "emitter_samples": 1, "bsdf_samples": 1, "shading_samples": 1,
                       "strict_normals": False, "light_image": True, "sample_direct": True}


def _focal_length_to_fov(text: str) -> float:
    """Mitsuba 3 ``focal_length`` ("50mm") -> diagonal fov of a 36x24 mm film (parse_fov)."""
    f = float(str(text).strip().rstrip("m").rstrip("m"))
    return math.degrees(2.0 * math.atan(math.hypot(36.0, 24.0) / (2.0 * f)))


def sensor(obj, ctx) -> None:
    s = ctx.scene
    r = s.render
    t = obj.type
    m = obj.value("to_world")     # (np.eye only when absent: a default argument would build it every call)
    m = np.eye(4) if m is None else np.asarray(m, dtype=np.float64)
    proj = _PROJECTION.get(t)
    if proj is None:
        ctx.warn("unsupported-plugin", f"sensor type {t!r} is not a camera; kept as a pass-through record", obj.loc)
        obj.passthrough = True
        s.passthrough.append(obj.record())
        proj = None
    cam = None
    if proj is not None:
        if s.camera is not None:
            ctx.warn("unsupported-feature", "a second sensor kept only as a pass-through record", obj.loc)
            obj.passthrough = True
            s.passthrough.append(obj.record())
            return
        # (matrix and projection positional: the matrix is set below, so no identity is built for it)
        cam = Camera(None, proj)
        cam.source = obj.record()
        if proj == "orthographic":
            sx = float(np.linalg.norm(m[:3, 0]))
            sy = float(np.linalg.norm(m[:3, 1]))
            cam.ortho_scale = 2.0 * sx
            cam.fov_axis = "x"
            if abs(sx - sy) > 1e-9 * max(sx, sy):
                cam.params["ortho_scale_y"] = 2.0 * sy
            norm = np.ones(4)
            norm[:2] = [sx or 1.0, sy or 1.0]
            m = m @ np.diag(1.0 / norm)
        elif proj == "perspective":
            if obj.has("fov"):
                cam.fov = float(obj.value("fov"))
            elif obj.has("focal_length"):
                cam.fov = _focal_length_to_fov(obj.value("focal_length"))
                cam.fov_axis = "diagonal"
            else:
                cam.fov = 45.0      # Mitsuba's default field of view is not optional: state it
            if not obj.has("focal_length") or obj.has("fov"):
                cam.fov_axis = str(obj.value("fov_axis", "x")).lower()
        cam.matrix = frames.camera_to_blender(m, "mitsuba")
        if obj.has("near_clip"):
            cam.near_clip = float(obj.value("near_clip"))
        if obj.has("far_clip"):
            cam.far_clip = float(obj.value("far_clip"))
        if t == "thinlens":
            cam.lens_radius = float(obj.value("aperture_radius", 0.03))
            cam.focal_distance = float(obj.value("focus_distance", 0.0)) if obj.has("focus_distance") else None
        elif obj.has("focus_distance"):
            cam.params["focus_distance"] = float(obj.value("focus_distance"))
        if obj.has("shutter_open"):
            cam.shutter_open = float(obj.value("shutter_open"))
        if obj.has("shutter_close"):
            cam.shutter_close = float(obj.value("shutter_close"))
        md = obj.named("medium") or obj.child("medium")
        if md is not None:
            from . import media
            cam.medium = media.convert(md, ctx)
        s.camera = cam
    film = obj.child("film")
    if film is not None:
        r.width = int(film.value("width", 768))
        r.height = int(film.value("height", 576))
        r.output = film.type
        r.sources.append(film.record())
        # output encoding only (kept in the film's source record for Mitsuba writers)
        film.used.update(("pixel_format", "file_format", "component_format", "banner", "attach_log", "gamma",
                          "high_quality_edges", "rfilter", "dithering", "tonemap_method", "exposure"))
        if any(film.has(k) for k in ("crop_offset_x", "crop_offset_y", "crop_width", "crop_height")) and cam:
            cam.params["crop"] = tuple(int(film.value(k, d)) for k, d in
                                       (("crop_offset_x", 0), ("crop_offset_y", 0),
                                        ("crop_width", r.width), ("crop_height", r.height)))
        rf = film.child("rfilter")
        if rf is not None:
            r.filter = rf.type
            r.filter_params = {k: rf.value(k) for k in _FILTER_KEYS if rf.has(k)}
            for k in ("B", "C"):            # Mitsuba 3 spells mitchell/catmullrom B and C in capitals
                if rf.has(k):
                    r.filter_params[k.lower()] = rf.value(k)
            r.sources.append(rf.record())
        else:
            r.filter = "gaussian"
    sampler = obj.child("sampler")
    if sampler is not None:
        r.sampler = sampler.type
        r.spp = int(sampler.value("sample_count", 4))
        sampler.used.update(("dimension", "seed", "scramble", "jitter"))   # pattern details
        r.sources.append(sampler.record())


def integrator(obj, ctx) -> None:
    r = ctx.scene.render
    if r.integrator:
        ctx.warn("unsupported-feature", "a second integrator ignored", obj.loc)
        return
    t = obj.type
    inner = obj.child("integrator")
    if t in ("aov", "stokes", "moment") and inner is not None:
        if t == "aov":
            r.integrator_params["aovs"] = obj.value("aovs", "")
        else:
            ctx.warn("unsupported-feature", f"the {t} integrator wrapper is not converted; its inner "
                     f"{inner.type!r} integrator is", obj.loc)
        r.sources.append(obj.record())
        obj = inner
        t = obj.type
    r.integrator = _INTEGRATOR.get(t, t)
    r.max_depth = int(obj.value("max_depth", -1))
    r.rr_depth = int(obj.value("rr_depth", 5))
    obj.used.update(obj.props)
    for k, p in obj.props.items():
        if k not in _INTEGRATOR_SKIP and p.type in ("integer", "float", "boolean", "string"):
            if k in INTEGRATOR_DEFAULTS and p.value == INTEGRATOR_DEFAULTS[k]:
                continue        # the default: sets nothing
            r.integrator_params[k] = p.value
    r.sources.append(obj.record())
