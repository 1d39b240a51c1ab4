"""Mitsuba emitter plugins -> canonical :class:`Light` / :class:`World`.

Facts (Mitsuba 0.6 docs ch. 8.8; Mitsuba 3 docs "Emitters"): ``point``
(intensity, position or to_world), ``spot`` (intensity, cutoff_angle 20,
beam_width 0.75 cutoff, emits along +z of to_world), ``directional``
(irradiance, direction or to_world +z), ``collimated`` (power along +z),
``projector`` (+z, fov), ``constant`` (radiance), ``envmap`` (filename,
scale, to_world), ``sky``/``sun``/``sunsky`` (0.x: turbidity, albedo,
year..second, latitude/longitude/timezone or sun_direction, scales; 3.9:
``sunsky`` with sun_direction, turbidity, albedo, sun_scale, sky_scale).
An ``area`` emitter is read with its shape (``shapes._emission``).
"""
from __future__ import annotations

import numpy as np

from ...core.formulas import envmap as envf
from ...core.formulas import frames
from ...core.scene import Light, World
from . import bsdfs

_SKY_KEYS = ("turbidity", "albedo", "year", "month", "day", "hour", "minute", "second", "latitude",
             "longitude", "timezone", "stretch", "resolution", "sun_scale", "sky_scale", "sun_radius_scale",
             "extend", "scale", "complex")


def _direction_frame(direction) -> np.ndarray:
    """A Mitsuba light frame whose +z is ``direction`` (at the origin)."""
    m, _ = frames.look_at((0.0, 0.0, 0.0), direction, (0.0, 1.0, 0.0))
    return m


def _set_world(ctx, world, obj):
    if ctx.scene.world is not None:
        ctx.warn("unsupported-feature", f"a second environment emitter ({obj.type}) kept only as a pass-through",
                 obj.loc)
        obj.passthrough = True
        ctx.scene.passthrough.append(obj.record())
        return
    ctx.scene.world = world


def convert(obj, ctx) -> None:
    t = obj.type
    m = np.asarray(obj.value("to_world", np.eye(4)), dtype=np.float64)
    name = obj.id or t
    params: dict = {}
    if t == "point":
        color = bsdfs.value(obj, "intensity", ctx)
        if obj.has("position"):
            tr = np.eye(4)
            tr[:3, 3] = obj.value("position")
            m = tr @ m
        ctx.scene.lights.append(Light(name, "point", (1.0, 1.0, 1.0) if color is None else color,
                                      matrix=frames.object_to_blender(m), source=obj.record()))
    elif t == "spot":
        color = bsdfs.value(obj, "intensity", ctx)
        cutoff = float(obj.value("cutoff_angle", 20.0))
        beam = float(obj.value("beam_width", cutoff * 0.75))
        params["cone_angle"] = cutoff
        params["cone_delta_angle"] = cutoff - beam
        tex = obj.named("texture")
        if tex is not None:
            from . import textures
            params["texture"] = textures.convert(tex, ctx)
        ctx.scene.lights.append(Light(name, "spot", (1.0, 1.0, 1.0) if color is None else color,
                                      matrix=frames.camera_to_blender(m, "mitsuba"), params=params,
                                      source=obj.record()))
    elif t in ("directional", "distant"):
        color = bsdfs.value(obj, "irradiance", ctx)
        if obj.has("direction"):
            m = _direction_frame(obj.value("direction"))
        ctx.scene.lights.append(Light(name, "distant", (1.0, 1.0, 1.0) if color is None else color,
                                      matrix=frames.camera_to_blender(m, "mitsuba"), source=obj.record()))
    elif t == "projector":
        color = bsdfs.value(obj, "irradiance", ctx)
        if obj.has("fov"):
            params["fov"] = obj.value("fov")
        ctx.scene.lights.append(Light(name, "projection", (1.0, 1.0, 1.0) if color is None else color,
                                      scale=float(obj.value("scale", 1.0)),
                                      matrix=frames.camera_to_blender(m, "mitsuba"), params=params,
                                      source=obj.record()))
    elif t == "constant":
        color = bsdfs.value(obj, "radiance", ctx)
        _set_world(ctx, World("constant", (1.0, 1.0, 1.0) if color is None else color, source=obj.record()), obj)
    elif t == "envmap":
        fn = ctx.file(obj)
        import os
        if fn and not os.path.exists(fn):
            ctx.warn("missing-file", f"environment map {obj.value('filename')!r} not found", obj.loc)
        w = World("envmap", (1.0, 1.0, 1.0), float(obj.value("scale", 1.0)), fn,
                  envf.mitsuba_to_blender(m), source=obj.record())
        if obj.has("gamma"):
            w.params["gamma"] = obj.value("gamma")
        _set_world(ctx, w, obj)
    elif t in ("sky", "sunsky", "sun", "timed_sunsky"):
        for k in _SKY_KEYS:
            if obj.has(k):
                params[k] = obj.value(k)
        if obj.has("sun_direction"):
            params["sun_direction"] = tuple(frames.point_to_blender(obj.value("sun_direction")))
        # Mitsuba 3's sunsky has its zenith on its local +Z (measured by the Mitsuba writer's
        # helper: without a to_world a zenith sun lies on the horizon of a Y-up scene), so even
        # a sky without to_world has a frame in Blender's: the Mitsuba world's own axes.
        if (obj.has("to_world") or (ctx.fmt == "mitsuba-3" and t in ("sunsky", "sky"))) and \
                not np.allclose(frames.object_to_blender(m), np.eye(4), rtol=0, atol=1e-12):
            # (the Mitsuba writer gives every Mitsuba 3 sky the to_world of Blender's frame, whose
            # zenith is the sky's local +Z: that identity in Blender's frame is no parameter)
            params["matrix"] = tuple(np.round(frames.object_to_blender(m), 12).ravel())
        if t == "sun" or (t == "sunsky" and params.get("sky_scale") == 0.0 and ctx.fmt == "mitsuba-3"):
            # A Mitsuba 3 sunsky whose sky is switched off is a sun (Mitsuba 3 has no sun plugin)
            scale = float(params.pop("scale", 1.0))         # the light's scale, not a sky parameter
            if t == "sunsky":
                del params["sky_scale"]
                scale = float(params.pop("sun_scale", 1.0))
            ctx.scene.lights.append(Light(name, "sun", (1.0, 1.0, 1.0), scale, params=params,
                                          source=obj.record()))
        else:
            # A sunsky whose sun is switched off is a sky (Mitsuba 3 has no sky plugin).
            sky_only = t == "sky" or (t == "sunsky" and params.get("sun_scale") == 0.0)
            if sky_only and t == "sunsky":
                del params["sun_scale"]
            _set_world(ctx, World("sky" if sky_only else "sun_sky", (1.0, 1.0, 1.0),
                                  params=params, source=obj.record()), obj)
    elif t == "area":
        ctx.warn("unsupported-feature", "area emitter outside a shape ignored", obj.loc)
    else:
        ctx.warn("unsupported-plugin", f"emitter type {t!r} kept as a pass-through record", obj.loc)
        obj.passthrough = True
        ctx.scene.passthrough.append(obj.record())
