"""Mitsuba scene writer: canonical Scene -> Mitsuba 3 (``version="3.0.0"``) or 0.6 XML, no ``bpy``.

``write(scene, path, report, options) -> list[str]``; ``options["target"]``
is ``"mitsuba-3"`` (default) or ``"mitsuba-0.6"``; ``mesh_format`` ``"ply"``
(default, binary, one file per mesh under ``meshes/``) or ``"serialized"``
(one ``meshes.serialized``); ``copy_textures`` copies images under
``textures/``.  Frames via ``core.formulas.frames`` (objects
``object_from_blender``, camera and spot/directional ``camera_from_blender``,
instances ``instance_from_blender``), envmaps via ``core.formulas.envmap``,
mesh uvs flipped to Mitsuba's v-down convention (``formulas.textures.flip_v``).
"""
from __future__ import annotations

import os

import numpy as np

from ...core import serialized
from ...core.formulas import frames
from ...core.scene import TextureRef
from .. import lux_depth
from .geometry import GeometryMixin
from .lights import LightsMixin
from ...core.assets import Assets
from .materials import MaterialWriter
from .textures import TextureWriter
from .xmlout import E, Out, record_element

_V3_INTEGRATORS = {"path", "volpath", "volpathmis", "direct", "ptracer", "aov", "depth", "moment", "stokes"}
_V06_INTEGRATORS = {"path", "volpath", "volpath_simple", "direct", "bdpt", "pssmlt", "mlt", "erpt", "sppm",
                    "ppm", "photonmapper", "ptracer", "adaptive", "irrcache", "multichannel", "field", "ao"}
_INTEGRATOR_PARAMS = {  # parameter, type, Mitsuba default
    "max_depth": ("integer", -1), "rr_depth": ("integer", 5), "hide_emitters": ("boolean", False),
    "emitter_samples": ("integer", 1), "bsdf_samples": ("integer", 1), "shading_samples": ("integer", 1),
    "strict_normals": ("boolean", False), "samples_per_pass": ("integer", None),
    "light_image": ("boolean", True), "sample_direct": ("boolean", True), "photon_count": ("integer", None),
    "initial_radius": ("float", None), "alpha": ("float", None), "aovs": ("string", None),
}
#: the parameters each integrator takes (Mitsuba 0.6 docs ch. 8.10, Mitsuba 3 docs "Integrators";
#: Mitsuba 3 rejects unreferenced parameters)
_DEPTH = {"max_depth", "rr_depth", "hide_emitters", "strict_normals"}
_ACCEPTS = {"path": _DEPTH, "volpath": _DEPTH, "volpathmis": _DEPTH, "volpath_simple": _DEPTH,
            "ptracer": _DEPTH | {"samples_per_pass"},
            "direct": {"emitter_samples", "bsdf_samples", "shading_samples", "hide_emitters", "strict_normals"},
            "bdpt": _DEPTH | {"light_image", "sample_direct"}, "pssmlt": _DEPTH, "mlt": _DEPTH, "erpt": _DEPTH,
            "sppm": {"max_depth", "photon_count", "initial_radius", "alpha"},
            "ppm": {"max_depth", "photon_count", "initial_radius", "alpha"},
            "photonmapper": {"max_depth", "rr_depth", "hide_emitters"}}
_V3_SAMPLERS = {"independent", "stratified", "multijitter", "orthogonal", "ldsampler"}
_V06_SAMPLERS = {"independent", "stratified", "ldsampler", "halton", "hammersley", "sobol"}
#: every plugin the mitsuba 3.9.1 package ships (its plugins/*.so; tests/test_mitsuba_v06_only.py
#: checks the list against the installed package): a 0.6 output using any other type is valid 0.6
#: that mitsuba 3's 0.x upgrade step cannot load, and is named in a warning
MITSUBA3_PLUGINS = frozenset("""
    aov area batch bitmap blackbody blendbsdf blender blendphase box bsplinecurve bumpmap catmullrom
    checkerboard circular conductor constant constvolume cube cylinder d65 depth dielectric diffuse direct
    directional directionalarea disk distant ellipsoids ellipsoidsmesh envmap gaussian gridvolume hair
    hdrfilm heterogeneous hg homogeneous independent instance irradiancemeter irregular isotropic lanczos
    ldsampler linearcurve mask measured measured_polarized merge mesh_attribute mitchell moment multijitter
    normalmap null obj orthogonal orthographic path perspective plastic ply point polarizer pplastic
    principled principledthin projector ptracer radiancemeter rawconstant rayleigh rectangle regular
    retarder roughconductor roughdielectric roughplastic sdfgrid serialized sggx shapegroup specfilm sphere
    spot srgb stokes stratified sunsky tabphase tent thindielectric thinlens timed_sunsky twosided uniform
    volpath volpathmis volume""".split())
#: 0.x elements the upgrade step refuses whatever their type (../shared/notes/RENDERERS.md)
_V06_ONLY_TAGS = {"srgb", "blackbody"}
def _plain(v) -> bool:
    """A float or an RGB tuple (not a texture or a spectrum)."""
    return isinstance(v, (int, float)) or (isinstance(v, tuple) and len(v) == 3 and
                                            all(isinstance(x, (int, float)) for x in v))


_FILTERS = {"box", "tent", "gaussian", "mitchell", "catmullrom", "lanczos"}
_FILTER_SYNONYMS = {"triangle": "tent", "sinc": "lanczos"}      # pbrt / Lux names of the same filters


class SceneWriter(LightsMixin, GeometryMixin):
    def __init__(self, scene, path, report, options):
        self.scene, self.report, self.options = scene, report, options
        target = options.get("target") or "mitsuba-3"
        self.v3 = target != "mitsuba-0.6"
        self.out = Out(self.v3)
        self.dir = os.path.dirname(os.path.abspath(path))
        self.path = path
        self.files = [path]
        self.ids: set = set()
        self.mat_ids: dict = {}
        self.tex_ids: dict = {}
        self.med_ids: dict = {}
        self.mesh_refs: dict = {}
        self.assets = Assets(path, self.options, relative=True)
        self.mw = MaterialWriter(self)
        self.tw = TextureWriter(self)
        if options.get("mesh_format") == "inline" and scene.meshes:
            report.warn("unsupported-feature", "Mitsuba has no inline meshes: binary PLY files written instead")

    def warn(self, code, message):
        self.report.warn(code, message)

    def claim(self, name: str, table: dict) -> str:
        base = name or "id"
        i, out = 1, base
        while out in self.ids:
            i += 1
            out = f"{base}_{i}"
        if out != base:
            self.warn("renamed", f"id {base!r} renamed {out!r} (Mitsuba ids are shared by all objects)")
        self.ids.add(out)
        table[name] = out
        return out

    def constant_of(self, v):
        """A reference to a constant texture becomes its value (Mitsuba has no constant texture);
        anything else is returned as it is."""
        t = self.scene.textures.get(v.name) if isinstance(v, TextureRef) else None
        if t is not None and t.kind == "constant":
            return t.params.get("value", 1.0)
        if t is not None and t.kind == "scale":
            # a scale of two constants is their product (Mitsuba 3 has no scale texture)
            a, b = self.constant_of(t.params.get("tex", 1.0)), self.constant_of(t.params.get("scale", 1.0))
            if _plain(a) and _plain(b):
                prod = np.broadcast_to(np.asarray(a, float), (3,)) * np.broadcast_to(np.asarray(b, float), (3,))
                return float(prod[0]) if isinstance(a, (int, float)) and isinstance(b, (int, float)) \
                    else tuple(float(x) for x in prod)
        return v

    def resolve_tex(self, v):
        """``constant_of``, and a reference to a texture that was not written becomes 0.5 (warned)."""
        v = self.constant_of(v)
        if isinstance(v, TextureRef):
            if v.name not in self.tex_ids:
                self.warn("approximated-texture", f"texture {v.name!r} not written; 0.5 used")
                return 0.5
        return v

    def texture_file(self, fn: str) -> str:
        if not fn:
            return fn
        return self.assets.reference(fn)

    # --- scene ---------------------------------------------------------------
    def build(self) -> E:
        s, o = self.scene, self.out
        root = E("scene", {"version": "3.0.0" if self.v3 else "0.6.0"})
        self.root, self.two_sided_ids = root, {}
        self.integrator(root)
        self.sensor(root)
        for name in sorted(s.textures):
            self.claim(name, self.tex_ids)
        for name in sorted(s.materials):
            self.claim(name, self.mat_ids)
        self.inline_tex = self.emitter_textures()
        aliases = self.tw.aliases()
        for name, target in aliases.items():
            self.tex_ids[name] = self.tex_ids[target]
        for name in sorted(s.textures):
            if name in aliases:
                continue
            e = self.tw.texture(s.textures[name], self.tex_ids[name])
            if e is not None and name in self.inline_tex:
                continue        # written inside its emitter (see emit_color)
            if e is None:
                self.warn("approximated-texture", f"texture {name!r} ({s.textures[name].kind}) not written")
                del self.tex_ids[name]
            else:
                root.add(e)
        for name, target in aliases.items():
            if target not in self.tex_ids:
                del self.tex_ids[name]
        for name in self.material_order():
            root.add(self.mw.material(s.materials[name], self.mat_ids[name]))
        for name in sorted(s.media):
            mid = self.claim(name, self.med_ids)
            e = self.mw.medium(s.media[name], mid)
            if e is None:
                del self.med_ids[name]
            else:
                root.add(e)
        self.world(root)
        for light in s.lights:
            e = self.light(light)
            if e is not None:
                root.add(e)
        for gname in sorted(s.instance_groups):
            gid = self.claim(gname, {})
            self.group_ids = getattr(self, "group_ids", {})
            self.group_ids[gname] = gid
            g = o.obj("shape", "shapegroup", gid)
            for ob in s.instance_groups[gname].objects:
                g.add(self.shape(ob))
            root.add(g)
        for ob in s.objects:
            root.add(self.shape(ob))
        for rec in s.passthrough:
            if rec.format.startswith("mitsuba"):
                root.add(record_element(o, rec))
            else:
                self.warn("unsupported-directive", f"{rec.format} {rec.directive} {rec.type} not written")
        return root

    def material_order(self) -> list:
        """Materials with their children first (Mitsuba references must point backwards)."""
        done, order = set(), []

        def visit(n, stack=()):
            if n in done or n not in self.scene.materials or n in stack:
                return
            for c in self.scene.materials[n].children:
                visit(c, stack + (n,))
            done.add(n)
            order.append(n)
        for n in sorted(self.scene.materials):
            visit(n)
        return order

    # --- render settings, camera ---------------------------------------------------
    def integrator(self, root):
        r, o = self.scene.render, self.out
        if not r.integrator:
            return
        t = {"photon": "photonmapper"}.get(r.integrator, r.integrator)
        allowed = _V3_INTEGRATORS if self.v3 else _V06_INTEGRATORS
        if t not in allowed:
            src = next((x for x in r.sources if x.directive == "integrator" and x.type != "aov"), None)
            if src is not None and src.format.startswith("mitsuba") and src.type == t:
                self.warn("unsupported-plugin", f"integrator {t!r} (not a stock "
                          f"{'Mitsuba 3' if self.v3 else 'Mitsuba 0.6'} plugin) written as the source had it")
                root.add(record_element(o, src))
                return
            self.warn("unsupported-feature", f"integrator {t!r} is not in {'Mitsuba 3' if self.v3 else '0.6'}; "
                      "path written instead")
            t = "path"
        e = o.obj("integrator", t)
        accepted = _ACCEPTS.get(t, _ACCEPTS["path"])
        depth = r.max_depth
        if t in ("path", "volpath") and "max_depth" in accepted:
            depth, why = lux_depth.single_max_depth(self.scene)
            if why:
                self.warn("unsupported-parameter", f"{why}: written as Mitsuba max_depth {depth}")
        if depth is not None and depth != -1:
            if "max_depth" in accepted:
                e.add(o.integer("max_depth", depth))
            elif t == "direct" and r.max_depth > 2:
                self.warn("unsupported-parameter", f"max_depth {r.max_depth} dropped: {t} has no such parameter")
        if r.rr_depth is not None and r.rr_depth != 5 and "rr_depth" in accepted:
            e.add(o.integer("rr_depth", r.rr_depth))
        for k in sorted(r.integrator_params):
            v = r.integrator_params[k]
            spec = _INTEGRATOR_PARAMS.get(k)
            if spec is None or k in ("max_depth", "rr_depth") or k == "aovs" or k not in accepted:
                continue
            if k == "strict_normals" and self.v3:
                continue
            typ, default = spec
            if v == default:
                continue
            e.add(getattr(o, typ)(k, v))
        if "aovs" in r.integrator_params and self.v3:
            e = o.obj("integrator", "aov").add(o.string("aovs", r.integrator_params["aovs"]), e)
        elif "aovs" in r.integrator_params:
            self.warn("unsupported-feature", "the aov integrator (Mitsuba 3 only) was dropped; its inner "
                      "integrator is written")
        root.add(e)

    def sensor(self, root):
        s, r, o = self.scene, self.scene.render, self.out
        c = s.camera
        if c is None and not r.width and not r.spp:
            return
        if c is None:
            e = o.obj("sensor", "perspective")
        else:
            m = frames.camera_from_blender(c.matrix, "mitsuba")
            if c.projection == "orthographic":
                e = o.obj("sensor", "orthographic")
                sx = (c.ortho_scale or 2.0) / 2.0
                sy = c.params.get("ortho_scale_y", c.ortho_scale or 2.0) / 2.0
                m = m @ np.diag([sx, sy, 1.0, 1.0])
            else:
                if c.projection != "perspective":
                    self.warn("approximated-camera", f"{c.projection} camera written as perspective")
                e = o.obj("sensor", "thinlens" if c.lens_radius > 0 else "perspective")
                if c.fov is not None:
                    e.add(o.float("fov", c.fov))
                if c.fov_axis and c.fov_axis != "x":
                    e.add(o.string("fov_axis", c.fov_axis))
                if c.lens_radius > 0:
                    e.add(o.float("aperture_radius", c.lens_radius))
                    if c.focal_distance is not None:
                        e.add(o.float("focus_distance", c.focal_distance))
                elif "focus_distance" in c.params:
                    e.add(o.float("focus_distance", c.params["focus_distance"]))
            if c.near_clip is not None:
                e.add(o.float("near_clip", c.near_clip))
            if c.far_clip is not None:
                e.add(o.float("far_clip", c.far_clip))
            for k in ("shutter_open", "shutter_close"):
                if getattr(c, k) is not None:
                    e.add(o.float(k, getattr(c, k)))
            e.add(o.transform("to_world", m))
            if c.medium and c.medium in self.med_ids:
                e.add(o.ref(self.med_ids[c.medium], "medium"))
        if r.sampler or r.spp:
            st = r.sampler or "independent"
            if st not in (_V3_SAMPLERS if self.v3 else _V06_SAMPLERS):
                self.warn("unsupported-feature", f"sampler {st!r} written as independent")
                st = "independent"
            smp = o.obj("sampler", st)
            if r.spp is not None and r.spp != 4:
                smp.add(o.integer("sample_count", r.spp))
            e.add(smp)
        if r.width or r.height:
            ft = "hdrfilm"
            if not self.v3 and r.output == "ldrfilm":
                ft = "ldrfilm"
            film = o.obj("film", ft)
            if r.width and r.width != 768:
                film.add(o.integer("width", r.width))
            if r.height and r.height != 576:
                film.add(o.integer("height", r.height))
            src = next((x for x in r.sources if x.directive == "film" and x.format.startswith("mitsuba")), None)
            if src is not None:     # output encoding, as the Mitsuba source had it
                keys = ("pixel_format", "file_format", "component_format")
                if not self.v3 and src.format != "mitsuba-3":
                    keys += ("banner", "attach_log", "gamma")
                for k in keys:
                    if k in src.params and not (ft == "hdrfilm" and k == "gamma"):
                        film.add(o.value(k, src.params[k]))
            crop = c.params.get("crop") if c is not None else None
            if crop:
                for k, v in zip(("crop_offset_x", "crop_offset_y", "crop_width", "crop_height"), crop):
                    film.add(o.integer(k, v))
            if r.filter and (r.filter != "gaussian" or r.filter_params):
                ftype = _FILTER_SYNONYMS.get(r.filter, r.filter)
                ftype = ftype if ftype in _FILTERS else "gaussian"
                if ftype != r.filter:
                    self.warn("unsupported-feature", f"pixel filter {r.filter!r} written as gaussian")
                rf = o.obj("rfilter", ftype)
                for k, v in sorted(r.filter_params.items()):
                    if k in ("radius", "stddev", "b", "c") and ftype != "box":
                        rf.add(o.float(k.upper() if k in ("b", "c") else k, v))
                    elif k == "lobes" and ftype == "lanczos":
                        rf.add(o.integer("lobes", v))
                film.add(rf)
            e.add(film)
        root.add(e)

    def name_v06_only(self, root: E) -> None:
        """0.6 output: one warning per plugin (or element) that is valid 0.6 but that mitsuba 3
        cannot load through its 0.x upgrade step, so a user knows which part stops a v3 load."""
        found: dict = {}

        def visit(e):
            t = e.attrs.get("type")
            if e.tag in _V06_ONLY_TAGS:
                found.setdefault((e.tag, ""), None)
            elif t is not None and e.tag not in ("ref",) and t not in MITSUBA3_PLUGINS:
                found.setdefault((e.tag, t), None)
            for c in e.children:
                visit(c)
        visit(root)
        for tag, t in found:
            what = f"<{tag}>" if not t else f"{tag} {t!r}"
            self.warn("unsupported-feature", f"{what} written to the 0.6 file; mitsuba 3 has no such "
                      "plugin, so its 0.x upgrade step cannot load this file")

    def finish(self, root: E) -> list:
        if not self.v3:
            self.name_v06_only(root)
        if getattr(self, "serialized_meshes", None):
            p = os.path.join(self.dir, "meshes", "meshes.serialized")
            serialized.write_serialized(p, self.serialized_meshes)
            self.files.append(p)
        os.makedirs(self.dir, exist_ok=True)
        with open(self.path, "w", encoding="utf-8") as f:
            f.write('<?xml version="1.0" encoding="utf-8"?>\n')
            f.write(f"<!-- written by PBR Bridge for {'Mitsuba 3' if self.v3 else 'Mitsuba 0.6'} -->\n")
            f.write(root.text() + "\n")
        self.files += self.assets.files
        return self.files


def write(scene, path: str, report, options: dict | None = None) -> list:
    from ..bake import bake_for_writer      # procedural textures Mitsuba lacks -> baked images
    scene = bake_for_writer(scene, path, report, options, "mitsuba-3")
    w = SceneWriter(scene, path, report, dict(options or {}))
    root = w.build()
    return w.finish(root)
