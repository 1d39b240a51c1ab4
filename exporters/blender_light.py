"""Blender light object -> canonical Light, or an emissive Object for area lights.

Units (formulas.lights): point/spot I = P / (4 pi) W/sr; sun E = strength W/m^2;
area L = P / (pi A) W/(m^2 sr), exported as an emitting rectangle or disk
(the formats' area lights are shapes), facing the light's -Z; a point light of radius r with
soft falloff off is a uniform sphere, L = P / (4 pi^2 r^2), exported as an emitting sphere
(``sphere_emitter``: the builder's sphere lights give their canonical sphere back).
"""
from __future__ import annotations

import math

import numpy as np

from ..core import scene as cs
from ..core.formulas import cycles, lights as flights
from ..core.serialize import loads
from ..importers import blender_state as st


def _color(l, scale):
    """(colour, scale): a temperature light is a blackbody (a colour tint on it is warned and dropped)."""
    if l.use_temperature:
        return cs.Blackbody(float(l.temperature)), scale
    return tuple(float(c) for c in l.color), scale


def light(ob, report):
    from .blender_walker import exact_matrix
    l, p = ob.data, ob.data.pbr_bridge
    stored = loads(p.canonical_json)
    if isinstance(stored, cs.Light) and p.fingerprint == st.fingerprint(st.light_hash(ob), p):
        return "light", stored
    name = stored.name if isinstance(stored, cs.Light) else ob.name
    if isinstance(stored, cs.Light) and st.split(p.fingerprint)[0] == st.light_hash(ob):
        # only the typed properties were edited: they are the light now
        from ..ui.properties import get_params
        color = stored.color
        if p.color_type == "blackbody":
            color = cs.Blackbody(p.temperature, getattr(stored.color, "scale", 1.0))
        elif p.color_type == "rgb":
            color = tuple(float(c) for c in p.color)
            if isinstance(stored.color, tuple) and len(stored.color) == 3 and \
                    np.allclose(stored.color, color, rtol=1e-6, atol=0):
                color = stored.color
        elif p.spectrum_json:
            color = loads(p.spectrum_json)
        scale = stored.scale if abs(stored.scale - p.scale) <= 1e-6 * max(1.0, abs(p.scale)) else p.scale
        return "light", cs.Light(stored.name, p.kind, color, scale, stored.matrix, get_params(p.params),
                                 stored.source if p.kind == stored.kind else None)
    m = exact_matrix(stored.matrix if isinstance(stored, cs.Light) else None, ob.matrix_world, p.matrix_hash)
    if l.use_temperature and tuple(l.color) != (1.0, 1.0, 1.0):
        report.warn("approximated-light", f"light {ob.name!r}: colour tint on a temperature dropped")
    if is_uniform_sphere(l):
        # a sphere light without soft falloff is a uniform emitting sphere (formulas.cycles)
        return "object", sphere_from_light(ob, None, name, m)
    if l.type in ("POINT", "SPOT"):
        color, scale = _color(l, flights.blender_point_watts_to_intensity(l.energy))
        out = cs.Light(name, "spot" if l.type == "SPOT" else "point", color, scale, m)
        if l.shadow_soft_size > 0:
            report.warn("approximated-light", f"light {ob.name!r}: radius {l.shadow_soft_size:g} dropped "
                        "(a point light)")
        if l.type == "SPOT":
            cone, delta = flights.blender_spot_to_pbrt_cone(l.spot_size, l.spot_blend)
            out.params.update(cone_angle=cone, cone_delta_angle=delta)
            report.warn("approximated-light", f"spot {ob.name!r}: Blender's blend ramp differs from the formats'")
    elif l.type == "SUN":
        color, scale = _color(l, flights.blender_sun_strength_to_irradiance(l.energy))
        out = cs.Light(name, "distant", color, scale, m)
        if l.angle > 1e-6:
            report.warn("approximated-light", f"sun {ob.name!r}: angular diameter dropped (a distant light)")
    elif isinstance(stored, cs.Light) and stored.kind == "area":
        # an area light the source wrote as a light stays one (its size in params)
        sy = l.size if l.shape in ("SQUARE", "DISK") else l.size_y
        area = cycles.area_light_area(l.shape, l.size, l.size_y)
        color, scale = _color(l, flights.blender_area_watts_to_radiance(l.energy, area))
        out = cs.Light(name, "area", color, scale, m, {**stored.params, "width": float(l.size),
                                                      "height": float(sy)})
    else:
        return "object", _area_object(ob, name, m, report)
    if isinstance(stored, cs.Light):
        out.source = stored.source
    return "light", out


def _area_object(ob, name, m, report):
    l = ob.data
    sx = l.size
    sy = l.size if l.shape in ("SQUARE", "DISK") else l.size_y
    area = cycles.area_light_area(l.shape, l.size, l.size_y)
    color, scale = _color(l, flights.blender_area_watts_to_radiance(l.energy, area))
    if not l.normalize:
        scale = flights.blender_area_watts_to_radiance(l.energy, 1.0)
    # canonical rectangle [-1,1]^2 / disk radius 1 face +z; Blender's light faces -z: rotate 180 about x
    local = np.diag([sx / 2.0, -sy / 2.0, -1.0, 1.0])
    kind = "disk" if l.shape in ("DISK", "ELLIPSE") else "rectangle"
    if l.spread < math.pi - 1e-6:
        report.warn("approximated-light", f"area light {ob.name!r}: spread {math.degrees(l.spread):g} dropped")
    return cs.Object(name, m @ local, cs.Shape(kind), emission=cs.Light(name, "area", color, scale))


# --- sphere lights (helper blender-lights, session 4) ----------------------------------------------

def is_uniform_sphere(l) -> bool:
    """A Blender point light of radius > 0 with ``use_soft_falloff`` off: a sphere of uniform
    radiance (Cycles 5.0; ``formulas.cycles.sphere_radiance_to_point_watts``)."""
    return l.type == "POINT" and l.shadow_soft_size > 0 and not l.use_soft_falloff


def sphere_emitter(ob, report):
    """The canonical emitting sphere a light made by the builder for one stands for
    (``importers.blender_lights.sphere_light_object``): the stored Object while the light is
    as built, else derived from the light (its stored material, name and source kept); None
    when the light is no longer a uniform sphere (it is then exported as a light)."""
    from ..importers.blender_lights import sphere_light_hash
    p = ob.pbr_bridge
    stored = loads(p.canonical_json) if p.canonical_json else None
    if not isinstance(stored, cs.Object):
        stored = None
    if stored is not None and p.fingerprint == st.fingerprint(sphere_light_hash(ob), p):
        from .blender_walker import exact_matrix
        stored.matrix = exact_matrix(stored.matrix, ob.matrix_world, p.matrix_hash)
        return stored
    if not is_uniform_sphere(ob.data):
        return None
    from .blender_walker import exact_matrix
    m = exact_matrix(None, ob.matrix_world)
    return sphere_from_light(ob, stored, stored.name if stored else ob.name, m)


def sphere_from_light(ob, stored, name, m):
    """A uniform sphere light -> canonical Object: a sphere of the light's radius at its
    (unscaled: Cycles ignores the object's scale) matrix, with an area emitter of radiance
    ``P / (4 pi^2 r^2)``.  While the light's own settings are as built (only moved), the
    emission is ``stored``'s, exactly; while it is not moved either, the shape and matrix too."""
    from ..importers.blender_lights import SPHERE_DATA_KEY, sphere_light_data_hash
    l = ob.data
    r = float(l.shadow_soft_size)
    color, scale = _color(l, cycles.point_watts_to_sphere_radiance(l.energy, r))
    emission = cs.Light(name, "area", color, scale)
    shape = cs.Shape("sphere", {"radius": r})
    material, source = "", None
    if stored is not None:
        material, source = stored.material, stored.source
        if ob.get(SPHERE_DATA_KEY) == sphere_light_data_hash(ob) and stored.emission is not None:
            emission = stored.emission
            if st.matrix_hash(ob.matrix_world) == ob.pbr_bridge.matrix_hash:
                shape, m = stored.shape, np.asarray(stored.matrix, np.float64)
    p = ob.pbr_bridge
    return cs.Object(name, m, shape, material=material, emission=emission,
                     interior_medium=p.interior_medium, exterior_medium=p.exterior_medium, source=source)
