"""Canonical lights and world -> Mitsuba emitters (a mixin of the scene writer).

Facts: Mitsuba's point ``intensity`` (W/sr), area ``radiance``, directional
``irradiance`` and constant/envmap radiance are the canonical quantities, so
only ``Light.scale`` is folded in; spot ``cutoff_angle``/``beam_width`` are
the canonical cone angle and cone angle minus delta; spot, directional and
projector emit along +z (``frames.camera_from_blender``); the envmap frame is
``formulas.envmap.mitsuba_from_blender``.
"""
from __future__ import annotations

import os

import numpy as np

from ...core.formulas import envmap as envf
from ...core.formulas import frames
from ...core.formulas import sky as skyf
from ..sky_world import sky_colour, sun_of_sky_world
from ...core.scene import TextureRef
from ...importers.pbrt.envimage import linearised_copy, write_exr
from .xmlout import E, num, record_element


#: sunsky parameters of Mitsuba 3.9 and 0.6 (docs "sunsky"; 0.6 sec. 8.8.7)
_SUNSKY_V3 = {"turbidity", "albedo", "sun_scale", "sky_scale", "sun_direction", "matrix", "sun_aperture"}
_SUNSKY_V06 = {"turbidity", "albedo", "year", "month", "day", "hour", "minute", "second", "latitude", "longitude",
               "timezone", "sun_direction", "stretch", "resolution", "scale", "sun_scale", "sky_scale",
               "sun_radius_scale", "extend", "matrix"}


def _m(matrix):
    return np.eye(4) if matrix is None else matrix


class LightsMixin:
    def emitter_textures(self) -> set:
        """Textures used only by emitters: Mitsuba 3 reads RGB values at scene level as
        reflectances (bounded to [0, 1]) and inside an emitter as unbounded illuminants,
        so these are written nested in their emitter."""
        s = self.scene
        used = set()
        for light in list(s.lights) + [o.emission for o in s.objects if o.emission is not None]:
            if isinstance(light.color, TextureRef):
                used.add(light.color.name)
        if s.world is not None and isinstance(s.world.color, TextureRef):
            used.add(s.world.color.name)
        for m in s.materials.values():
            for v in m.params.values():
                if isinstance(v, TextureRef):
                    used.discard(v.name)
        return used

    def emit_color(self, name: str, v) -> E | None:
        v = self.resolve_tex(v)
        if isinstance(v, TextureRef) and v.name in getattr(self, "inline_tex", ()) and v.name in self.tex_ids:
            e = self.tw.texture(self.scene.textures[v.name], self.tex_ids[v.name])
            if e is not None:
                e.attrs = {"type": e.attrs["type"], "name": self.out.name(name), "id": e.attrs["id"]}
                return e
        return self.out.color(name, v, self.tex_ids)

    # --- lights ---------------------------------------------------------------------
    def _scaled(self, color, scale):
        if scale == 1.0:
            return color
        if isinstance(color, (int, float)):
            return color * scale
        if isinstance(color, tuple):
            return tuple(x * scale for x in color)
        self.warn("approximated-light", f"a light scale {scale} on a spectrum or texture was dropped")
        return color

    def light(self, light):
        o = self.out
        col = self._scaled(light.color, light.scale)
        if light.kind == "point":
            e = o.obj("emitter", "point")
            e.add(o.transform("to_world", frames.object_from_blender(light.matrix if light.matrix is not None
                                                                     else np.eye(4))))
            e.add(self.emit_color("intensity", col))
            return e
        if light.kind == "spot":
            e = o.obj("emitter", "spot")
            cutoff = float(light.params.get("cone_angle", 30.0))
            beam = cutoff - float(light.params.get("cone_delta_angle", 5.0))
            if cutoff != 20.0:
                e.add(o.float("cutoff_angle", cutoff))
            if abs(beam - 0.75 * cutoff) > 1e-12:
                e.add(o.float("beam_width", beam))
            e.add(o.transform("to_world", frames.camera_from_blender(_m(light.matrix), "mitsuba")))
            e.add(self.emit_color("intensity", col))
            tex = light.params.get("texture")
            if tex and tex in self.tex_ids:
                e.add(o.ref(self.tex_ids[tex], "texture"))
            return e
        if light.kind == "projection":
            e = o.obj("emitter", "projector")
            if "fov" in light.params:
                e.add(o.float("fov", light.params["fov"]))
            if light.scale != 1.0:
                e.add(o.float("scale", light.scale))
            e.add(o.transform("to_world", frames.camera_from_blender(_m(light.matrix), "mitsuba")))
            e.add(self.emit_color("irradiance", light.color))
            return e
        if light.kind == "distant":
            e = o.obj("emitter", "directional")
            e.add(o.transform("to_world", frames.camera_from_blender(_m(light.matrix), "mitsuba")))
            e.add(self.emit_color("irradiance", col))
            return e
        if light.kind == "sun" and not self.v3:
            e = o.obj("emitter", "sun")
            self._sky_params(e, light.params)
            if light.scale != 1.0:
                e.add(o.float("scale", light.scale))
            return e
        if light.kind == "sun" and self.v3 and "sun_direction" in light.params:
            # Mitsuba 3 has no plain sun: its sunsky with the sky switched off (read back as a sun)
            params = {k: v for k, v in light.params.items() if k in _SUNSKY_V3 and k != "sky_scale"}
            dropped = sorted(set(light.params) - set(params) - {"sky_scale"})
            sun_scale = float(params.pop("sun_scale", 1.0)) * light.scale
            if sun_scale != 1.0:
                params["sun_scale"] = sun_scale
            params["sky_scale"] = 0.0
            params.setdefault("matrix", tuple(np.eye(4).ravel()))   # the sky's zenith is local +Z
            self.warn("approximated-light", f"sun {light.name!r} written as Mitsuba 3 sunsky with sky_scale 0 "
                      "(Mitsuba 3's Hosek-Wilkie sun, not 0.6's)")
            if dropped:
                self.warn("unsupported-parameter", f"sun parameters {dropped} have no Mitsuba 3 equivalent")
            e = o.obj("emitter", "sunsky")
            self._sky_params(e, params)
            return e
        src = light.source
        if src is not None and src.format.startswith("mitsuba") and not (self.v3 and src.type == "sun"):
            return record_element(o, src)
        self.warn("unsupported-feature", f"{light.kind} light {light.name!r} not written")
        return None

    def _gamma_baked(self, filename: str, gamma: float):
        """A float environment image read with ``gamma`` (LuxCore's infinite light, Mitsuba 0.6's
        envmap ``gamma``) written linearised beside the scene (formulas.envmap.apply_image_gamma),
        so both versions read the same radiance without the parameter (Mitsuba 3 has none, and
        its 0.x upgrade step rejects it); the written reference, or None (not a float image, or
        unreadable: the caller writes the parameter or warns)."""
        done = linearised_copy(filename, gamma, self.dir)
        if done is None:
            return None
        rel, path = done
        self.files.append(path)
        self.warn("approximated-light", f"environment image {os.path.basename(filename)!r} read with gamma "
                                        f"{gamma:g}: written linearised (x^{gamma:g}) as {rel} (no gamma parameter)")
        return rel

    def _lux_sky_envmap(self, w, root):
        """A LuxCore/LuxRender sky for Mitsuba 3 and 0.6 as an ``envmap`` of the image the pbrt
        writer bakes (formulas.sky.sky_world_latlong: Preetham in LuxCore sky2's measured units,
        and sky2's lower hemisphere, which sunsky leaves black); a sun_sky's sun as a directional
        light beside it.  Measured on luxcore twosided -> mitsuba-3 (bench/explanations.py).
        Both versions map an envmap direction v (emitter space) to u = atan2(v.x, -v.z) / 2 pi,
        v = acos(v.y) / pi (0.6 src/emitters/envmap.cpp evalEnvironment, 3 envmap.cpp eval), so
        the image and its to_world are the same; 0.6 gets an OpenEXR file (its envmap plugin
        lists JPEG, PNG, OpenEXR, RGBE, TGA, BMP; not PFM), 3 a PFM."""
        o, p = self.out, w.params
        sun, up, zenith_deg = skyf.sun_and_zenith(p.get("sun_direction"), w.matrix)
        turbidity = float(p.get("turbidity", 2.2))
        height = int(self.options.get("envmap_resolution") or 256)
        img = skyf.sky_world_latlong(height, sun, up, turbidity, sky_colour(w.color, self.warn, "sky colour"),
                                     float(w.scale), True)
        rel = "textures/sky_preetham_latlong." + ("pfm" if self.v3 else "exr")
        path = os.path.join(self.dir, *rel.split("/"))
        os.makedirs(os.path.dirname(path), exist_ok=True)
        if self.v3:
            envf.write_pfm(path, img)
        else:
            write_exr(path, img)
        self.files.append(path)
        model = p.get("sky_type") or p.get("light_type") or w.kind
        version = "3" if self.v3 else "0.6"
        self.warn("approximated-light", f"{model} sky written as a Mitsuba {version} envmap of a "
                  f"{2 * height}x{height} image of the Preetham et al. 1999 sky (T={turbidity:g}) scaled to "
                  "LuxCore sky2's measured irradiance, with sky2's lower hemisphere "
                  "(formulas.sky.sky_world_latlong): " + rel)
        e = o.obj("emitter", "envmap")
        e.add(o.string("filename", rel))
        e.add(o.transform("to_world", envf.mitsuba_from_blender(np.eye(4))))   # image in the world frame
        if w.kind == "sun_sky":
            # Mitsuba takes one environment emitter (3 rejects a sunsky beside the envmap; 0.6's
            # sun plugin is its own model): the sun as a directional light of LuxCore's measured
            # sun irradiance, as for pbrt
            irr, sun_t = sun_of_sky_world(w, turbidity, zenith_deg, self.warn)
            sun_e = o.obj("emitter", "directional")
            d = -np.asarray(frames.point_from_blender(sun, "mitsuba"), dtype=np.float64)
            sun_e.add(E("vector", {"name": "direction", "x": num(d[0]), "y": num(d[1]), "z": num(d[2])}))
            sun_e.add(self.emit_color("irradiance", tuple(float(x) for x in irr)))
            self.warn("approximated-light", f"sun of the sun_sky world written as a Mitsuba {version} "
                      "directional light (no disk) of LuxCore's measured sun irradiance "
                      f"(formulas.sky.luxcore_sun_irradiance, T={sun_t:g}, zenith {zenith_deg:.1f} deg)")
            root.add(sun_e)
        return e

    def _sky_params(self, e, params):
        o = self.out
        for k, v in sorted(params.items()):
            if k == "sun_direction":
                d = frames.point_from_blender(v)
                e.add(E("vector", {"name": o.name(k), "x": num(d[0]), "y": num(d[1]), "z": num(d[2])}))
            elif k == "matrix":
                e.add(o.transform("to_world", frames.object_from_blender(np.array(v).reshape(4, 4))))
            elif isinstance(v, bool):
                e.add(o.boolean(k, v))
            elif isinstance(v, (int, float)) and k not in ("year", "month", "day", "resolution"):
                e.add(o.float(k, v))
            elif isinstance(v, (int, float)):
                e.add(o.integer(k, v))
            elif isinstance(v, (tuple, list)):
                e.add(o.color(k, tuple(v)))

    def world(self, root):
        w, o = self.scene.world, self.out
        if w is None:
            return
        if w.kind == "constant":
            e = o.obj("emitter", "constant")
            e.add(self.emit_color("radiance", self._scaled(w.color, w.scale)))
        elif w.kind == "envmap":
            e = o.obj("emitter", "envmap")
            gamma = w.params.get("gamma")
            baked = self._gamma_baked(w.filename, float(gamma)) if gamma is not None and float(gamma) != 1.0 \
                else None
            e.add(o.string("filename", baked or self.texture_file(w.filename)))
            if w.scale != 1.0:
                e.add(o.float("scale", w.scale))
            # no matrix: Blender's default orientation, which is not Mitsuba's
            e.add(o.transform("to_world", envf.mitsuba_from_blender(_m(w.matrix))))
            if gamma is not None and not self.v3 and baked is None:
                e.add(o.float("gamma", gamma))
            elif baked is None and gamma is not None and float(gamma) != 1.0:
                self.warn("approximated-light", f"environment image gamma {float(gamma):g} not applied "
                                                "(Mitsuba 3's envmap has no gamma)")
        elif w.kind in ("sky", "sun_sky") and w.source is not None and w.source.format.startswith("lux"):
            e = self._lux_sky_envmap(w, root)
        elif w.kind in ("sky", "sun_sky"):
            # 0.6 too writes a sky as sunsky with sunScale 0 (0.6's sunsky is its sun + sky, the
            # same parameters): exact in 0.6, and mitsuba 3's upgrade step has no "sky" plugin
            plugin = "sunsky"
            if self.v3 and w.kind == "sky":
                self.warn("approximated-light", "sky written as Mitsuba 3 sunsky")
            e = o.obj("emitter", plugin)
            params = dict(w.params)
            keep = _SUNSKY_V3 if self.v3 else _SUNSKY_V06
            params = {k: v for k, v in params.items() if k in keep}
            if w.kind == "sky" and "sun_scale" not in params:
                params["sun_scale"] = 0.0  # Mitsuba 3 has only sunsky: switch its sun off
            if self.v3:
                # Mitsuba 3's sky has its zenith on local +Z (measured, formulas.sky.MITSUBA3_SKY):
                # the Blender frame itself, so to_world is the world matrix taken to Mitsuba's frame
                params.setdefault("matrix", tuple(np.asarray(_m(w.matrix), float).ravel()))
            dropped = sorted(set(w.params) - set(params))
            if dropped:
                self.warn("unsupported-parameter", f"{plugin} parameters {dropped} have no Mitsuba "
                          f"{'3' if self.v3 else '0.6'} equivalent")
            self._sky_params(e, params)
        else:
            self.warn("unsupported-feature", f"world {w.kind} not written")
            return
        root.add(e)

