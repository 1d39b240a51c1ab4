"""pbrt-v3 / pbrt-v4 writer: ``write(scene, path, report, options) -> [files]`` (no ``bpy``).

Facts (pbrt-v3/v4 file-format pages, pbrt-v4 upgrade rules in
../shared/notes/ANCHORS.md): the camera is placed by the CTM before
``Camera`` (world -> camera); Film ``image`` (v3) / ``rgb`` (v4); filter
``xwidth`` (v3) / ``xradius`` (v4); samplers 02sequence/lowdiscrepancy ->
paddedsobol, maxmindist -> pmj02bn, random -> independent; ``directlighting``
-> ``path`` with maxdepth 1; ``maxdepth`` counts bounces (canonical - 1); the
default integrator depth is 5 in both; v4 has no ``WorldEnd``; light
``scale`` is RGB in v3 and a float in v4.  Sky worlds, which pbrt lacks, become a
``distant`` sun and an ``infinite`` light with a computed Preetham sky image (``sky.py``).  Only values that differ from the
target's defaults are written.  Every frame change goes through
``core.formulas.frames`` (and ``envmap`` for the environment).
"""
from __future__ import annotations

import os

import numpy as np

from ...core.assets import Assets
from ...core.formulas import envmap, frames
from ...core.formulas import lights as light_units
from ...core.scene import Blackbody, Spectrum, TextureRef
from ...importers.pbrt.envimage import linearised_copy, read_image, write_exr
from .emit import ParamList, nums, raw_param, spectrum_param, string
from .geometry import TWO_SIDED_GAP, GeometryWriter
from .materials import MaterialWriter, _deps, order
from .options import FMT, OptionsMixin, matrix_text
from . import passthrough
from .sky import sun_light_irradiance, write_sky_world
from .textures import texture_statement

class Writer(OptionsMixin):
    def _cutout(self, name):
        """(material to name, opacity or None) for an object's material: a Mitsuba ``mask`` in its
        wrapper chain, or a ``mix`` with one ``interface`` child (LuxCore's mix with ``null``), is
        a cut-out, which pbrt expresses as the shape's float ``alpha`` texture (pbrt-v3/v4
        file-format pages, "alpha" on triangle meshes), not as a material."""
        mats = self.scene.materials
        m = mats[name]
        if m.kind == "mix" and len(m.children) == 2:
            kinds = [mats[c].kind if c in mats else None for c in m.children]
            if kinds.count("interface") == 1:
                other = 0 if kinds[1] == "interface" else 1
                w = m.params.get("weight", 0.5)       # the weight of children[1]
                if other == 0:
                    w = ("1-", w) if isinstance(w, TextureRef) else 1.0 - float(w)
                return m.children[other], w
        b, seen = m, set()
        while b.kind in ("bump", "normal_map", "two_sided", "mask") and b.name not in seen:
            seen.add(b.name)
            if b.kind == "mask":
                return name, b.params.get("opacity", 1.0)
            if not b.children or b.children[0] not in mats:
                break
            b = mats[b.children[0]]
        return name, None

    def _with_alpha(self, o, stmt, alpha, lines, pad):
        """``stmt`` with the cut-out ``alpha`` (a float, a TextureRef, or ("1-", TextureRef))."""
        if alpha is None or alpha == 1.0 or '"alpha"' in stmt or " alpha\"" in stmt:
            return stmt
        mesh = stmt.startswith(('Shape "trianglemesh"', 'Shape "plymesh"'))
        if not mesh and not self.v4:
            self.warn("unsupported-feature", f"object {o.name!r}: opacity cut-out dropped (pbrt-v3 takes "
                                             "alpha on triangle meshes only)")
            return stmt
        pl = ParamList(self.version)
        if isinstance(alpha, tuple):            # 1 - texture: pbrt's mix texture lerps tex1 -> tex2
            tex = f"{alpha[1].name}__one_minus"
            lines.append(f'{pad}    Texture {string(tex)} "float" "mix" "float tex1" [ 1 ] "float tex2" [ 0 ] '
                         f'"texture amount" [ {string(alpha[1].name)} ]')
            pl.texture("alpha", tex)
        elif isinstance(alpha, TextureRef):
            pl.texture("alpha", alpha.name)
        else:
            a = float(alpha)
            if not self.v4 and 0.0 < a < 1.0:
                self.warn("approximated-material", f"object {o.name!r}: opacity {a:g} written as pbrt-v3 alpha, "
                                                   "which only cuts where it is 0")
            pl.float("alpha", a)
        if not self.v4:
            self.warn("approximated-material", f"object {o.name!r}: opacity written as the shape's alpha "
                                               "(pbrt-v3 cuts where it is 0 and keeps the rest opaque)")
        return stmt + pl.lines()

    def _mix_amount_twin(self, t):
        """pbrt-v3's mix looks its ``amount`` up as a spectrum texture (MixMaterial:
        GetSpectrumTexture("amount")); a float texture there stops rs_pbrt ("Couldn't find spectrum
        texture"). A float texture used as a mix weight gets a "color" twin of the same class
        (leaves only: a twin of a texture tree would need twins all the way down)."""
        import dataclasses
        if self.v4 or t.value_type != "float":
            return None
        if not any(m.kind == "mix" and isinstance(m.params.get("weight"), TextureRef)
                   and m.params["weight"].name == t.name for m in self.scene.materials.values()):
            return None
        if any(isinstance(v, TextureRef) for v in t.params.values()):
            self.warn("approximated-texture", f"texture {t.name!r}: mix amount tree has no pbrt-v3 spectrum "
                                              "twin; the mix renders with a missing amount")
            return None
        name = t.name + "_rgb"
        while name in self.scene.textures:
            name += "_"
        self.mix_twins[t.name] = name
        return dataclasses.replace(t, name=name, value_type="color")

    def __init__(self, scene, path, report, options):
        self.scene = scene
        self.path = os.path.abspath(path)
        self.out_dir = os.path.dirname(self.path)
        self.report = report
        self.options = options or {}
        self.version = self.options.get("target") or "pbrt-v4"
        if self.version not in ("pbrt-v3", "pbrt-v4"):
            self.version = "pbrt-v4"
        self.v4 = self.version == "pbrt-v4"
        self.files = []
        self.lines = []
        self.assets = Assets(self.path, self.options, relative=True)
        self.geometry = GeometryWriter(self)
        self.materials = MaterialWriter(self)

    def warn(self, code, msg):
        self.report.warn(code, msg)

    def asset(self, path: str) -> str:
        """A referenced file, by the one rule of ``core.assets``."""
        return self.assets.reference(path)

    def emit(self, text=""):
        self.lines.append(text)

    # --- world ---------------------------------------------------------------------
    def _emission(self, pl, name, c, scale):
        """Colour (any Value) and scalar scale of an emitter, in the target's terms
        (pbrt-v4 divides blackbody/tabulated light spectra by their luminance: undone here)."""
        extra = spectrum_param(pl, name, c, self.report, "emission")
        if isinstance(extra, tuple):          # v4 blackbody scale
            scale = scale * extra[1]
        if self.v4 and isinstance(c, (Blackbody, Spectrum)) and extra is not False:
            scale = scale * light_units.pbrt_v4_spectrum_to_photometric(c)
        if scale != 1.0:
            if self.v4:
                pl.float("scale", scale)
            else:
                pl.rgb("scale", (scale, scale, scale))

    def envmap_file(self, wd) -> str:
        """The environment image in the target's parameterisation: pbrt-v4 image lights use
        an equal-area square, pbrt-v3 latitude-longitude (resampled here, same light frame,
        size from ``options["envmap_resolution"]`` or the same pixel count)."""
        have = wd.params.get("parameterization", "latlong")
        want = "equal-area" if self.v4 else "latlong"
        src = wd.filename
        gamma = float(wd.params.get("gamma", 1.0))
        if gamma != 1.0:
            # pbrt reads an image's values linearly: a source that decodes it with a gamma
            # (LuxCore's infinite light, 2.2 by default) gets a linearised copy
            done = linearised_copy(wd.filename, gamma, self.out_dir)
            if done is None:
                self.warn("approximated-light", f"environment image gamma {gamma:g} not applied "
                                                "(pbrt reads the image's values linearly; not a readable float image)")
            else:
                rel, src = done
                self.files.append(src)
                self.warn("approximated-light", f"environment image {os.path.basename(wd.filename)!r} read with "
                                                f"gamma {gamma:g}: written linearised (x^{gamma:g}) as {rel}")
                if have == want:
                    return rel
        if have == want:
            return self.asset(wd.filename)
        img = read_image(src) if os.path.exists(src) else None
        if img is None:
            self.warn("approximated-light", f"environment image {os.path.basename(wd.filename)!r} could not be "
                                            f"resampled to {want} (missing or unreadable); referenced unchanged")
            return self.asset(wd.filename)
        res = self.options.get("envmap_resolution")
        h, w = img.shape[:2]
        stem = os.path.splitext(os.path.basename(wd.filename))[0]
        if want == "equal-area":
            n = int(res or max(8, round((w * h) ** 0.5)))
            out = envmap.latlong_to_equal_area(img, n)
            rel = f"textures/{stem}_equalarea.exr"
        else:
            height = int(res or max(4, round((w * h / 2) ** 0.5)))
            out = envmap.equal_area_to_latlong(img, 2 * height, height)
            rel = f"textures/{stem}_latlong.exr"
        path = os.path.join(self.out_dir, rel)
        write_exr(path, out)
        self.files.append(path)
        self.report.notes.append(f"environment image resampled to {want} ({out.shape[1]}x{out.shape[0]}): {rel}")
        return rel

    def world(self):
        wd = self.scene.world
        if wd is None:
            return
        pl = ParamList(self.version)
        if wd.kind in ("constant", "envmap"):
            c = wd.color
            s = wd.scale
            if wd.kind == "envmap":
                pl.string("filename" if self.v4 else "mapname", self.envmap_file(wd))
                if self.v4 and c not in ((1.0, 1.0, 1.0), 1.0):
                    if isinstance(c, tuple) and max(c) - min(c) < 1e-12:
                        s, c = s * c[0], (1.0, 1.0, 1.0)
                    else:
                        self.warn("approximated-light", "pbrt-v4 image lights take no L tint; dropped")
                        c = (1.0, 1.0, 1.0)
                if c == (1.0, 1.0, 1.0):
                    c = None
            if c is not None:
                self._emission(pl, "L", c, s)
            elif s != 1.0:
                pl.float("scale", s) if self.v4 else pl.rgb("scale", (s, s, s))
            for k in ("illuminance",):
                if k in wd.params and self.v4:
                    pl.float(k, wd.params[k])
            if "samples" in wd.params and not self.v4:
                pl.int("nsamples", wd.params["samples"])
            self.emit("AttributeBegin")
            m = envmap.pbrt_from_blender(wd.matrix) if wd.matrix is not None else np.eye(4)
            if not np.allclose(m, np.eye(4), atol=0, rtol=0):
                self.emit(f"    Transform {matrix_text(m)}")
            self.emit(f"    LightSource \"infinite\"{pl.lines('        ')}")
            self.emit("AttributeEnd")
        elif wd.kind in ("sky", "sun_sky"):
            write_sky_world(self, wd)
        else:
            self.warn("unsupported-feature", f"world {wd.kind!r} has no pbrt light; dropped")

    def light(self, l):
        """Point, spot and distant lights are written by world-space ``from``/``to`` (no CTM):
        their emission does not depend on the frame's roll or scale, and rs_pbrt's
        distant light rejects a rotated light frame."""
        pl = ParamList(self.version)
        kind = l.kind
        mat = None
        if kind == "point":
            m = frames.object_from_blender(l.matrix) if l.matrix is not None else np.eye(4)
            pl.add("point3", "from", nums(m[:3, 3]))
            if np.linalg.det(m[:3, :3]) != 0 and not np.allclose(np.abs(np.linalg.det(m[:3, :3])), 1.0):
                self.warn("approximated-light", f"point light {l.name!r}: frame scale dropped")
            self._emission(pl, "I", l.color, l.scale)
        elif kind in ("spot", "distant", "sun"):
            colour = l.color
            if kind == "sun":
                colour = sun_light_irradiance(self, l)
                kind = "distant"
            m = frames.camera_from_blender(l.matrix, FMT) if l.matrix is not None else np.eye(4)
            frm = m[:3, 3]
            z = m[:3, 2] / (np.linalg.norm(m[:3, 2]) or 1.0)
            if kind == "spot" or np.any(frm != 0):
                pl.add("point3", "from", nums(frm))
            pl.add("point3", "to", nums(frm + z))
            self._emission(pl, "L" if kind == "distant" else "I", colour, l.scale)
            if kind == "spot":
                src = l.source.format if l.source is not None else ""
                if src.startswith("pbrt") and src != self.version:
                    # pbrt-v3 falls off as a quartic, pbrt-v4 as a smoothstep (formulas.lights).
                    self.warn("approximated-light", f"spot light {l.name!r}: {src} cone falloff differs in "
                                                    f"{self.version}")
                ca, cd = l.params.get("cone_angle", 30.0), l.params.get("cone_delta_angle", 5.0)
                if ca != 30.0:
                    pl.float("coneangle", ca)
                if cd != 5.0:
                    pl.float("conedeltaangle", cd)
        elif kind == "projection":
            mat = frames.camera_from_blender(l.matrix, FMT) if l.matrix is not None else np.eye(4)
            self._emission(pl, "I", l.color, l.scale)
            if l.params.get("fov", 45.0) != 45.0:
                pl.float("fov", l.params["fov"])
        elif kind == "goniometric":
            mat = frames.object_from_blender(l.matrix) if l.matrix is not None else np.eye(4)
            self._emission(pl, "I", l.color, l.scale)
        else:
            self.warn("unsupported-feature", f"light {l.name!r} of kind {kind!r} has no pbrt form; dropped")
            return
        fn = l.params.get("filename")
        if fn and kind in ("goniometric", "projection"):
            pl.string("filename" if self.v4 else "mapname", self.asset(fn))
        if self.v4 and "power" in l.params:
            pl.float("power", l.params["power"])
        if self.v4 and "illuminance" in l.params and kind == "distant":
            pl.float("illuminance", l.params["illuminance"])
        if mat is None:
            self.emit(f"LightSource {string(kind)}{pl.lines()}")
            return
        self.emit("AttributeBegin")
        self.emit(f"    Transform {matrix_text(mat)}")
        self.emit(f"    LightSource {string(kind)}{pl.lines('        ')}")
        self.emit("AttributeEnd")

    def _medium_float(self, name, key, v):
        """A pbrt medium's ``scale`` / ``g`` is one float; LuxCore gives RGB (one per channel):
        equal channels are exact, otherwise their mean is written with a warning."""
        if isinstance(v, tuple):
            vals = [float(x) for x in v]
            if max(vals) - min(vals) > 1e-12:
                self.warn("unsupported-feature", f"medium {name!r}: per-channel {key} {tuple(vals)} written as "
                                                 f"their mean (pbrt takes one float)")
            return sum(vals) / len(vals)
        if isinstance(v, (int, float)):
            return float(v)
        self.warn("unsupported-feature", f"medium {name!r}: {key} of type {type(v).__name__} has no pbrt form; "
                                         "dropped")
        return {"scale": 1.0, "g": 0.0}[key]

    def media(self):
        for name, md in self.scene.media.items():
            pl = ParamList(self.version)
            if md.kind == "homogeneous":
                pl.string("type", "homogeneous")
                p = md.params
                if "preset" in p:
                    pl.string("preset", p["preset"])
                for k in ("sigma_a", "sigma_s"):
                    if k in p:
                        spectrum_param(pl, k, p[k], self.report, k)
                for k, default in (("scale", 1.0), ("g", 0.0)):
                    v = self._medium_float(name, k, p.get(k, default))
                    if v != default:
                        pl.float(k, v)
                if "emission" in p:
                    if self.v4:
                        spectrum_param(pl, "Le", p["emission"], self.report, "Le")
                    else:
                        self.warn("unsupported-feature", f"medium {name!r}: pbrt-v3 media do not emit; "
                                                         "emission dropped")
                self.emit(f"MakeNamedMedium {string(name)}{pl.lines()}")
            elif md.source is not None and md.source.format.startswith("pbrt"):
                for k, prm in md.source.params.items():
                    raw_param(pl, k, prm)
                m = md.params.get("matrix")
                self.emit("AttributeBegin")
                if m is not None:
                    self.emit(f"    Transform {matrix_text(frames.object_from_blender(m))}")
                self.emit(f"    MakeNamedMedium {string(name)}{pl.lines('        ')}")
                self.emit("AttributeEnd")
            else:
                self.warn("unsupported-feature", f"medium {name!r} of kind {md.kind!r} dropped")

    # --- objects ----------------------------------------------------------------------
    def _two_sided(self, o, mat):
        """(front material, back material) when the object's material ``mat`` is (or wraps) a
        two-sided material whose back differs from its front, on a polygon mesh without
        emission; else None.

        pbrt has no side-dependent material (every pbrt-v3/v4 BSDF is the same on both sides;
        the writer names the front). Such an object is written as two shells of its mesh, the
        front material's moved a hair (geometry.TWO_SIDED_GAP) along the winding normals and the
        back material's against them: a ray from either side meets its own side's shell first.
        The front is the side the winding normal faces (LuxCore twosided: frontmaterial where the
        ray hits the geometric normal's side; Mitsuba twosided: the first BSDF above the normal)."""
        mats = self.scene.materials
        m, seen = mats.get(mat), set()
        while m is not None and m.kind in ("bump", "normal_map", "mask") and m.name not in seen:
            seen.add(m.name)
            m = mats.get(m.children[0]) if m.children else None
        if m is None or m.kind != "two_sided" or len(m.children) < 2:
            return None
        front, back = m.children[0], m.children[1]
        if front == back or back not in mats or o.emission is not None or o.shape is None:
            return None
        if o.shape.kind != "mesh" or o.shape.params.get("subdivision") or o.shape.mesh not in self.scene.meshes:
            self.warn("approximated-material", f"object {o.name!r}: two-sided material {m.name!r} written with "
                                               f"its front {front!r} on both sides (pbrt has no per-side "
                                               "material; only a polygon mesh is split into two shells)")
            return None
        if seen:
            self.warn("approximated-material", f"object {o.name!r}: the back shell of two-sided {m.name!r} "
                                               f"has {back!r} without the wrappers around the two-sided material")
        return mat, back

    def _two_sided_obj(self, o, pad, lines, mats):
        """The object's shape as two offset shells (``_two_sided``); lines before the shape
        (transform, media) are in ``lines``."""
        front, back = mats
        mesh = self.scene.meshes[o.shape.mesh]
        sign = -1.0 if o.shape.flip_normals else 1.0
        self.warn("approximated-material", f"object {o.name!r}: two-sided material written as two shells of "
                                           f"its mesh {TWO_SIDED_GAP_TEXT} apart, {front!r} on the front, {back!r} on "
                                           "the back (pbrt has no per-side material)")
        for mat, side, suffix in ((front, sign, "__front"), (back, -sign, "__back")):
            name, alpha = self._cutout(mat)
            stmt = self.geometry.statement(o.shape, self.geometry.offset_copy(mesh, side, suffix))
            lines.append(f"{pad}    AttributeBegin")
            lines.append(f"{pad}        NamedMaterial {string(name)}")
            if o.shape.flip_normals:
                lines.append(f"{pad}        ReverseOrientation")
            stmt = self._with_alpha(o, stmt, alpha, lines, pad + "    ")
            lines.append(pad + "        " + stmt.replace("\n", "\n" + pad + "        "))
            lines.append(f"{pad}    AttributeEnd")

    def obj(self, o, indent, member=False):
        pad = "    " * indent
        if o.instance_of:
            to = frames.instance_from_blender
        else:
            to = frames.object_from_blender
        lines = [f"{pad}AttributeBegin"]
        if o.motion_matrix is not None:
            lines += [f"{pad}    ActiveTransform StartTime", f"{pad}    Transform {matrix_text(to(o.matrix))}",
                      f"{pad}    ActiveTransform EndTime", f"{pad}    Transform {matrix_text(to(o.motion_matrix))}",
                      f"{pad}    ActiveTransform All"]
        else:
            lines.append(f"{pad}    Transform {matrix_text(to(o.matrix))}")
        if o.instance_of:
            lines.append(f"{pad}    ObjectInstance {string(o.instance_of)}")
        else:
            if o.shape is None:
                return
            stmt = self.geometry.statement(o.shape)
            if stmt is None:
                return
            if o.interior_medium or o.exterior_medium or self.media_default:
                lines.append(f"{pad}    MediumInterface {string(o.interior_medium)} {string(o.exterior_medium)}")
            sides = self._two_sided(o, o.material) if o.material in self.scene.materials else None
            if sides is not None:
                self._two_sided_obj(o, pad, lines, sides)
                lines.append(f"{pad}AttributeEnd")
                self.lines.extend(lines)
                return
            mat = o.material
            alpha = None
            if mat and mat in self.scene.materials:
                mat, alpha = self._cutout(mat)
                lines.append(f"{pad}    NamedMaterial {string(mat)}")
            elif mat:
                self.warn("approximated-material", f"object {o.name!r} names missing material {mat!r}")
            if o.emission is not None:
                e = o.emission
                pl = ParamList(self.version)
                self._emission(pl, "L", e.color, e.scale)
                if e.params.get("two_sided"):
                    pl.bool("twosided", True)
                if "samples" in e.params and not self.v4:
                    pl.int("nsamples", e.params["samples"])
                if self.v4 and "power" in e.params:
                    pl.float("power", e.params["power"])
                if self.v4 and e.params.get("filename"):
                    pl.string("filename", self.asset(e.params["filename"]))
                if member:
                    self.warn("unsupported-feature", "an area light inside an instance group: pbrt ignores it")
                lines.append(f"{pad}    AreaLightSource \"diffuse\"{pl.lines(pad + '        ')}")
            if o.shape.flip_normals:
                lines.append(f"{pad}    ReverseOrientation")
            stmt = self._with_alpha(o, stmt, alpha, lines, pad)
            lines.append(pad + "    " + stmt.replace("\n", "\n" + pad + "    "))
        lines.append(f"{pad}AttributeEnd")
        self.lines.extend(lines)

    # --- main ---------------------------------------------------------------------------
    def run(self):
        sc = self.scene
        os.makedirs(self.out_dir, exist_ok=True)
        self.emit(f"# written by PBR Bridge for {self.version}")
        cam = sc.camera
        self.media_default = bool(cam is not None and cam.medium)
        if self.media_default:
            self.media()
        self.camera()
        self.options_block()
        for rec in passthrough.records(sc, "options"):
            self.lines.extend(passthrough.lines(self, rec))
        self.emit("")
        self.emit("WorldBegin")
        if not self.media_default:
            self.media()
        # With a camera medium, that medium stays the current one into the world (as in the
        # scenes that fill the box with fog): lights, which have no medium of their own in
        # the canonical scene, sit in it; every shape states its own media.
        slot = world_slot(sc.world, sc.lights)
        for i, l in enumerate(sc.lights):
            if i == slot:
                self.world()
            self.light(l)
        if slot >= len(sc.lights):
            self.world()
        for rec in passthrough.records(sc, "lights"):
            self.lines.extend(passthrough.lines(self, rec))
        self.mix_twins = {}
        for name in order(sc.textures, lambda t: [v.name for v in t.params.values() if isinstance(v, TextureRef)]):
            self.emit(texture_statement(self, sc.textures[name]))
            twin = self._mix_amount_twin(sc.textures[name])
            if twin is not None:
                self.emit(texture_statement(self, twin))
        for name in order(sc.materials, _deps):
            self.emit(self.materials.statement(sc.materials[name], sc.materials))
        for gname, g in sc.instance_groups.items():
            self.emit(f"ObjectBegin {string(gname)}")
            for o in g.objects:
                self.obj(o, 1, member=True)
            for rec in passthrough.records(sc, "group", gname):
                self.lines.extend(passthrough.lines(self, rec, "    "))
            self.emit("ObjectEnd")
        for o in sc.objects:
            self.obj(o, 0)
        for rec in passthrough.records(sc, "world"):
            self.lines.extend(passthrough.lines(self, rec))
        if not self.v4:
            self.emit("WorldEnd")
        with open(self.path, "w", encoding="utf-8") as f:
            f.write("\n".join(self.lines) + "\n")
        self.files[:0] = [self.path] + self.assets.files
        return self.files


TWO_SIDED_GAP_TEXT = f"{TWO_SIDED_GAP:g} of its bounding-box diagonal"


def world_slot(world, lights) -> int:
    """Where the world's infinite light goes among ``lights`` so that the source's light
    order is kept (pbrt's SPPM and light sampling depend on it): before the first light of
    the world's own file that comes after it there, else after the last light of that file;
    first when the order is not known (no source location, or the lights are elsewhere)."""
    loc = world.source.location if world is not None and world.source is not None else None
    if loc is None:
        return 0
    same = [i for i, l in enumerate(lights) if l.source is not None and l.source.location is not None
            and l.source.location.path == loc.path]
    for i in same:
        at = lights[i].source.location
        if (at.line, at.column) > (loc.line, loc.column):
            return i
    return same[-1] + 1 if same else 0


def write(scene, path: str, report, options: dict) -> list:
    """Write ``scene`` as pbrt-v3 or pbrt-v4 (``options["target"]``); returns the files written."""
    return Writer(scene, path, report, options).run()
