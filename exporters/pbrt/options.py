"""The options block of a pbrt file (camera, Film, Sampler, PixelFilter, Integrator): a Writer mixin.

Facts: pbrt's CTM before ``Camera`` is world -> camera; ``fov`` spans the shorter image
axis (``formulas.camera.convert_fov``); Film ``image`` (v3) / ``rgb`` (v4); sampler and
integrator renames of the pbrt-v4 upgrade (../shared/notes/ANCHORS.md); ``maxdepth`` =
canonical max_depth - 1 (``formulas.pathdepth``); defaults omitted (16 samples,
maxdepth 5, fov 90).  Statements of the scene's own pbrt file in the same version add
the parameters the canonical scene does not hold (Film ``scale``, ``cropwindow`` ...).
"""
from __future__ import annotations

import numpy as np

from ...core.formulas import camera as camf
from ...core.formulas import frames, pathdepth
from .. import lux_depth
from ..lux_depth import luxcore_cfg_depths  # noqa: F401  (the LuxRender writer imports it from here)
from .emit import ParamList, nums, raw_param, string

FMT = "pbrt"
_V3_TO_V4_SAMPLER = {"02sequence": "paddedsobol", "lowdiscrepancy": "paddedsobol", "maxmindist": "pmj02bn",
                     "random": "independent"}
_V4_TO_V3_SAMPLER = {"independent": "random", "paddedsobol": "sobol", "zsobol": "sobol", "pmj02bn": "maxmindist"}
_V3_SAMPLERS = {"halton", "sobol", "random", "stratified", "02sequence", "lowdiscrepancy", "maxmindist"}
_V4_SAMPLERS = {"halton", "sobol", "independent", "stratified", "paddedsobol", "zsobol", "pmj02bn"}
_INTEGRATORS_V3 = {"path", "volpath", "bdpt", "mlt", "sppm", "whitted", "ambientocclusion"}
_INTEGRATORS_V4 = {"path", "volpath", "bdpt", "mlt", "sppm", "randomwalk", "simplepath",
                   "simplevolpath", "lightpath", "ambientocclusion", "aov"}
_FILTERS = {"box", "gaussian", "mitchell", "sinc", "triangle"}


def matrix_text(m) -> str:
    """pbrt ``Transform`` numbers: the matrix in column-major order."""
    return "[ " + " ".join(_n(x) for x in np.asarray(m, dtype=np.float64).T.ravel()) + " ]"


def _n(x) -> str:
    x = float(x)
    if x == 0:
        return "0"
    return f"{x:.17g}" if abs(x - round(x)) > 0 else str(int(round(x)))


#: the integrator parameters the pbrt reader keeps (importers/pbrt/options.py d_Integrator): the
#: only ones written; another renderer's integrator settings would be unused pbrt parameters
PBRT_INTEGRATOR_PARAMS = ("rrthreshold", "lightsamplestrategy", "regularize", "numiterations", "radius",
                          "photonsperiteration", "strategy", "samplelights", "samplebsdf")


class OptionsMixin:
    def _luxcore_depth(self, r):
        """Canonical max_depth to write: LuxCore's per-kind caps fold into pbrt's single depth
        (exporters/lux_depth.py).  Measured, luxcore cornell (all matte, total 5, diffuse cap 4;
        128 px, 64 spp): pbrt maxdepth 4 (the total) 27.32 dB aligned, mean x1.042; maxdepth 3
        (the cap) 29.68, x1.001 (floor 30.10)."""
        if r.integrator not in ("", "path", "volpath"):
            return r.max_depth
        depth, why = lux_depth.single_max_depth(self.scene)
        if why:
            self.warn("unsupported-parameter", f"{why}: written as pbrt maxdepth "
                                               f"{pathdepth.max_depth_to_bounces(depth)}")
        return depth

    # --- options block -------------------------------------------------------------
    def _source_extras(self, directive, pl, handled, type_=None):
        """Parameters of the scene's own pbrt statement that the canonical scene does not hold."""
        for rec in self.scene.render.sources:
            if rec.directive != directive or not rec.format.startswith("pbrt"):
                continue
            if type_ is not None and rec.type != type_:
                return
            if rec.format != self.version:
                dropped = [k for k in rec.params if k not in handled]
                if dropped:
                    self.warn("unsupported-parameter", f"{directive} {', '.join(dropped)} from {rec.format} "
                                                       f"not carried to {self.version}")
                return
            for k, prm in rec.params.items():
                if k not in handled:
                    raw_param(pl, k, prm)

    def camera(self):
        cam = self.scene.camera
        r = self.scene.render
        if cam is None:
            return
        w, h = r.width or (1280 if self.v4 else 640), r.height or (720 if self.v4 else 480)
        if cam.medium:
            self.emit(f"MediumInterface \"\" {string(cam.medium)}")
        for rec in r.sources:
            if rec.directive == "TransformTimes" and rec.format.startswith("pbrt"):
                self.emit(f"TransformTimes {_n(rec.params['start'].value[0])} {_n(rec.params['end'].value[0])}")
        cam_to_world = frames.camera_from_blender(cam.matrix, FMT)
        try:
            self.emit(f"Transform {matrix_text(np.linalg.inv(cam_to_world))}")
        except np.linalg.LinAlgError:
            self.warn("approximated-camera", "singular camera matrix; the camera is written at the origin")
        pl = ParamList(self.version)
        ctype = "perspective"
        if cam is not None:
            frame = cam.params.get("frame_aspect_ratio", w / h)
            shorter = "y" if frame > 1 else "x"
            if cam.projection == "perspective":
                if cam.fov is not None:
                    fov = cam.fov
                    if cam.fov_axis != shorter:
                        fov = camf.convert_fov(fov, cam.fov_axis, shorter, w, h)
                    if abs(fov - 90.0) > 1e-12:
                        pl.float("fov", fov)
            elif cam.projection == "orthographic":
                ctype = "orthographic"
                if cam.ortho_scale is not None and cam.screen_window is None and abs(cam.ortho_scale - 2.0) > 1e-12:
                    hx, hy = camf.pbrt_ortho_half_extents(w, h)[:2]   # (hx, hy, cx, cy)
                    k = cam.ortho_scale / (2 * (hx if cam.fov_axis == "x" else hy))
                    pl.add("float", "screenwindow", nums([-hx * k, hx * k, -hy * k, hy * k]))
            elif cam.projection == "spherical":
                ctype = "spherical" if self.v4 else "environment"
                mapping = cam.params.get("mapping", "equirectangular")
                if self.v4:
                    if mapping != "equalarea":
                        pl.string("mapping", "equirectangular")
                elif mapping == "equalarea":
                    self.warn("approximated-camera", "equal-area spherical camera written as pbrt-v3 "
                                                     "environment (latitude-longitude)")
            elif cam.projection == "realistic":
                ctype = "realistic"
                pl.string("lensfile", self.asset(cam.params.get("lens_file", "")))
                for k in ("aperturediameter", "focusdistance"):
                    if k in cam.params:
                        pl.float(k, cam.params[k])
            if cam.screen_window is not None:
                pl.add("float", "screenwindow", nums(cam.screen_window))
            if "frame_aspect_ratio" in cam.params:
                pl.float("frameaspectratio", cam.params["frame_aspect_ratio"])
            if cam.lens_radius:
                pl.float("lensradius", cam.lens_radius)
            if cam.focal_distance is not None:
                pl.float("focaldistance", cam.focal_distance)
            if cam.shutter_open is not None:
                pl.float("shutteropen", cam.shutter_open)
            if cam.shutter_close is not None:
                pl.float("shutterclose", cam.shutter_close)
            if cam.near_clip is not None or cam.far_clip is not None:
                self.warn("approximated-camera", "clipping planes are not a pbrt camera feature; dropped")
        self._source_extras("Camera", pl, {"fov", "screenwindow", "frameaspectratio", "lensradius",
                                           "focaldistance", "shutteropen", "shutterclose", "lensfile",
                                           "aperturediameter", "focusdistance", "mapping"}, ctype)
        self.emit(f"Camera {string(ctype)}{pl.lines()}")

    def options_block(self):
        r = self.scene.render
        for rec in r.sources:
            # pbrt-v4 Option and ColorSpace statements carry over to pbrt-v4 unchanged.
            if rec.directive in ("Option", "ColorSpace") and rec.format == "pbrt-v4":
                if not self.v4:
                    self.warn("unsupported-directive", f"pbrt-v4 {rec.directive} has no pbrt-v3 form; dropped")
                    continue
                pl = ParamList(self.version)
                for k, prm in rec.params.items():
                    raw_param(pl, k, prm)
                arg = f" {string(rec.type)}" if rec.directive == "ColorSpace" else ""
                self.emit(f"{rec.directive}{arg} {pl}".rstrip())
        pl = ParamList(self.version)
        has_film = any(x.directive == "Film" for x in r.sources)
        if r.width:
            pl.int("xresolution", r.width)
        if r.height:
            pl.int("yresolution", r.height)
        if r.output:
            pl.string("filename", r.output)
        self._source_extras("Film", pl, {"xresolution", "yresolution", "filename"})
        film = "rgb" if self.v4 else "image"
        own = [x for x in r.sources if x.directive == "Film" and x.format == self.version]
        if own and own[0].type in (("rgb", "gbuffer", "spectral") if self.v4 else ("image",)):
            film = own[0].type                 # pbrt-v4 gbuffer / spectral films are kept
        if pl.items or has_film:
            self.emit(f"Film {string(film)}{pl.lines()}")
        if r.sampler or r.spp is not None:
            s = r.sampler or "halton"
            if self.v4 and s not in _V4_SAMPLERS:
                s = _V3_TO_V4_SAMPLER.get(s, "zsobol")
            elif not self.v4 and s not in _V3_SAMPLERS:
                s = _V4_TO_V3_SAMPLER.get(s, "halton")
            if s != (r.sampler or "halton"):
                self.warn("unsupported-parameter",
                          f"sampler {r.sampler!r} written as {s!r} for {self.version}")
            pl = ParamList(self.version)
            if r.spp is not None:
                if s == "stratified":
                    root = int(round(r.spp ** 0.5))
                    xs, ys = (root, root) if root * root == r.spp else (r.spp, 1)
                    if (xs, ys) != (4, 4):
                        pl.int("xsamples", xs)
                        pl.int("ysamples", ys)
                elif r.spp != 16:
                    pl.int("pixelsamples", r.spp)
            self._source_extras("Sampler", pl, {"pixelsamples", "xsamples", "ysamples"}, r.sampler)
            self.emit(f"Sampler {string(s)}{pl.lines()}")
        if r.filter:
            pl = ParamList(self.version)
            fp = r.filter_params
            rx, ry = ("xradius", "yradius") if self.v4 else ("xwidth", "ywidth")
            if "radius_x" in fp:
                pl.float(rx, fp["radius_x"])
            if "radius_y" in fp:
                pl.float(ry, fp["radius_y"])
            for src, dst in (("b", "B"), ("c", "C"), ("tau", "tau")):
                if src in fp:
                    pl.float(dst, fp[src])
            key = "sigma" if self.v4 else "alpha"
            if key in fp:
                pl.float(key, fp[key])
            elif ("alpha" if self.v4 else "sigma") in fp:
                self.warn("unsupported-parameter", "gaussian filter width parameter of the other pbrt "
                                                   "version dropped")
            name = r.filter if r.filter in _FILTERS else "gaussian"
            self.emit(f"PixelFilter {string(name)}{pl.lines()}")
        if r.integrator or r.max_depth is not None:
            pl = ParamList(self.version)
            name = r.integrator or "path"
            depth = None if r.max_depth is None else pathdepth.max_depth_to_bounces(self._luxcore_depth(r))
            if r.max_depth is not None and r.max_depth < 0:
                self.warn("unsupported-parameter", f"unbounded path depth written as pbrt maxdepth "
                                                   f"{depth}")
            if name == "direct":
                if self.v4:
                    name, depth = "path", 1
                    self.warn("unsupported-parameter",
                              "direct lighting written as pbrt-v4 path with maxdepth 1")
                else:
                    name = "directlighting"
            known = _INTEGRATORS_V4 if self.v4 else _INTEGRATORS_V3 | {"directlighting"}
            if name not in known:
                self.warn("unsupported-parameter", f"integrator {name!r} written as path")
                name = "path"
            if depth is not None and depth != 5:
                pl.int("maxdepth", depth)
            for k, v in r.integrator_params.items():
                if k not in PBRT_INTEGRATOR_PARAMS:
                    # another renderer's setting (LuxCore's engine name is the integrator itself)
                    if k != "engine":
                        self.warn("unsupported-parameter", f"integrator parameter {k!r} has no pbrt form; dropped")
                    continue
                if isinstance(v, str):
                    pl.string(k, v)
                elif isinstance(v, bool):
                    pl.bool(k, v)
                elif k in ("numiterations", "photonsperiteration"):
                    pl.int(k, v)
                else:
                    pl.float(k, v)
            self.emit(f"Integrator {string(name)}{pl.lines()}")
