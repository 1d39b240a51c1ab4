"""``sky`` / ``sun_sky`` worlds for pbrt, which has neither: the sun as a ``distant`` light,
the sky as an ``infinite`` light with a computed image (``core.formulas.sky``).

Facts: pbrt ``distant`` ``L`` is the irradiance on a surface facing the light, which
travels from ``from`` to ``to`` (pbrt-v3/v4 file-format pages); v3 ``infinite`` takes a
lat-long ``mapname``, v4 an equal-area square ``filename`` (``formulas.envmap``); both read
PFM.  Canonical sky worlds keep the source renderer's own parameters (``sun_direction``
towards the sun, Blender world frame; ``turbidity``; LuxCore ``sky_type``, ``sun_color``;
LuxRender ``light_type``, ``sun_gain``), and ``World.scale`` multiplies sun and sky
(LuxRender ``sunsky`` ``gain``), ``World.color`` the sky (LuxCore sky ``gain``).
"""
from __future__ import annotations

import os

import numpy as np

from ...core.formulas import envmap, frames
from ...core.formulas import sky as skyf
from ..sky_world import sky_colour, sun_of_sky_world
from .emit import ParamList, nums

FMT = "pbrt"


def _source(wd) -> str:
    return wd.source.format if wd.source is not None else ""


def write_sky_world(w, wd) -> None:
    """Emit the sun (``sun_sky``) and the sky of a sky world; every part warned as approximated."""
    p = wd.params
    sun, up, zenith_deg = skyf.sun_and_zenith(p.get("sun_direction"), wd.matrix)
    turbidity = float(p.get("turbidity", 2.2))
    src = _source(wd)
    lux = src.startswith("lux")
    if wd.kind == "sun_sky":
        _sun(w, wd, sun, zenith_deg, turbidity, lux)
    _sky(w, wd, sun, up, zenith_deg, turbidity, lux)


def _sun(w, wd, sun, zenith_deg, sky_turbidity, lux):
    e, turbidity = sun_of_sky_world(wd, sky_turbidity, zenith_deg, w.warn)
    how = ("its irradiance is LuxCore's measured sun at this turbidity and angle "
           f"(formulas.sky.luxcore_sun_irradiance, T={turbidity:g}, zenith {zenith_deg:.1f} deg)")
    if not lux:
        how += f"; the {_source(wd) or 'source'} sun's own units are not converted"
    w.warn("approximated-light", f"sun of the {wd.kind} world written as a pbrt distant light (no disk, "
                                 f"{'relsize' if lux else 'sun size'} dropped); {how}")
    pl = ParamList(w.version)
    pl.add("point3", "from", nums(frames.point_from_blender(sun, FMT)))
    pl.add("point3", "to", "0 0 0")
    pl.rgb("L", tuple(float(x) for x in e))
    w.emit(f"LightSource \"distant\"{pl.lines()}")


def _sky(w, wd, sun, up, zenith_deg, turbidity, lux):
    p = wd.params
    sky_model = str(p.get("sky_type") or p.get("light_type") or "")
    res = w.options.get("envmap_resolution")
    height = int(res or 256)
    # LuxCore sky2 (and an .lxs sky, which LuxCore renders as sky2) lights the lower hemisphere
    # with the horizon's sky (formulas.sky.sky_world_latlong)
    img = skyf.sky_world_latlong(height, sun, up, turbidity, sky_colour(wd.color, w.warn, "sky colour"),
                                 float(wd.scale), lux)
    note = ""
    if lux:
        note = ("; scaled to LuxCore sky2's measured irradiance on a horizontal plane"
                + (" (its Hosek-Wilkie angular distribution differs)" if sky_model == "sky2" else
                   " (LuxRender 1.x's own sky scale assumed equal)"))
    else:
        note = f"; the {_source(wd) or 'source'} sky's units are not converted (Y in cd/m^2)"
    ground = ("below the horizon LuxCore sky2's continuation of the horizon's sky, in Preetham's shape, "
              "scaled to sky2's measured irradiance on a plane facing down"
              if lux else "no ground below the horizon")
    stem = "sky_preetham"
    if w.v4:
        out = envmap.latlong_to_equal_area(img, int(res or 256))
        rel = f"textures/{stem}_equalarea.pfm"
    else:
        out = img
        rel = f"textures/{stem}_latlong.pfm"
    path = os.path.join(w.out_dir, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    envmap.write_pfm(path, out)
    w.files.append(path)
    w.warn("approximated-light", f"{sky_model or wd.kind} sky written as a pbrt infinite light with a "
                                 f"{out.shape[1]}x{out.shape[0]} image of the Preetham et al. 1999 sky "
                                 f"(T={turbidity:g}, {ground}){note}: {rel}")
    pl = ParamList(w.version)
    pl.string("filename" if w.v4 else "mapname", rel)
    w.emit("AttributeBegin")
    m = envmap.pbrt_from_blender(np.eye(4))     # the image is in Blender's equirect = world frame
    from .options import matrix_text
    if not np.allclose(m, np.eye(4), atol=0, rtol=0):
        w.emit(f"    Transform {matrix_text(m)}")
    w.emit(f"    LightSource \"infinite\"{pl.lines('        ')}")
    w.emit("AttributeEnd")


def sun_light_irradiance(w, light):
    """The colour to write for a ``sun`` Light as a pbrt distant light: a LuxRender/LuxCore sun's
    canonical colour is its gain x colour, times the measured LuxCore sun irradiance at its
    turbidity and zenith angle; other sources keep their colour (warned)."""
    src = light.source.format if light.source is not None else ""
    m = np.asarray(light.matrix, dtype=np.float64) if light.matrix is not None else np.eye(4)
    _, _, zenith_deg = skyf.sun_and_zenith(m[:3, 2])     # the light travels along local -Z
    turbidity = float(light.params.get("turbidity", 2.2))
    if src.startswith("lux") and not isinstance(light.color, str):
        e = skyf.sun_irradiance(sky_colour(light.color, w.warn, f"sun light {light.name!r} colour"), 1.0,
                                turbidity, zenith_deg)
        w.warn("approximated-light", f"sun light {light.name!r} written as a pbrt distant light (no disk); "
                                     "irradiance from LuxCore's measured sun (formulas.sky.luxcore_sun_irradiance, "
                                     f"T={turbidity:g}, zenith {zenith_deg:.1f} deg)")
        return tuple(float(x) for x in e)
    w.warn("approximated-light", f"sun light {light.name!r} written as a pbrt distant light (no disk; "
                                 f"the {src or 'source'} sun's turbidity-dependent spectrum not converted)")
    return light.color
