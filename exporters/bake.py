"""Bake the procedural textures a target cannot write into images (no ``bpy``).

``bake_unsupported(scene, supported_kinds, out_dir, options, report) -> Scene`` returns a copy of
``scene`` (the input is never changed) in which every texture tree a material uses and the target
cannot write, but that :mod:`core.formulas.procedural` can evaluate (fbm, wrinkled, windy,
marble, dots, checkerboard 2D/3D, uv, and the constant / scale / mix nodes around them), is an
``image`` texture baked at ``options["bake_resolution"]`` px (default 512) into
``out_dir/textures/``, with an ``approximated-texture`` warning saying so.

* Files: a float texture (bump height, displacement, any value outside [0, 1]) is an OpenEXR
  float image written raw (linear, gamma 1): 8 bits would quantise a height field's gradient,
  which is what a bump map shows.  A colour texture within [0, 1] is an 8-bit sRGB PNG (the
  quantisation step, <= 0.4% of the value above 0.2, is below what a render shows; a quarter
  of the EXR's size); option ``bake_format`` "exr" writes colours as float EXR too.  The
  baked texture's filename is relative (``textures/NAME``): the scene file references it
  beside itself wherever the export lands.
* A tree that reads only texture coordinates (2D kinds; LuxCore ``uvmapping3d``) is baked once,
  exactly, on the uv square.  A tree that reads the surface point (LuxCore ``globalmapping3d``
  / ``localmapping3d``, pbrt's 3D textures) depends on the mesh: it is baked per (material,
  surface) by rasterising each triangle of the mesh in its uv space, its barycentric
  coordinates giving the object / world position to evaluate; the materials on that path are
  copied per surface and named ``MATERIAL@MESH`` (``@OBJECT`` when one mesh has several
  placements).  A flat mesh without uvs gets uvs projected on its plane (exact, warned); any
  other mesh without uvs, or a non-mesh shape, cannot be baked: a warning names it and the
  texture stays as it was (the writer then writes its constant).
* A bake is exact at the texel centres (to float64 rounding); between them the target's
  bilinear lookup interpolates, so detail finer than 1 / resolution of the uv square is lost
  (the error falls as the resolution rises; ``tests/test_bake_render.py`` measures it).
  Bench knob ``bake_resolution`` (LuxCore bump-proc -> Mitsuba 3, 128 px, 64 spp, seed floor
  35.0 dB): 64 / 128 / 256 / 512 / 1024 px give 21.6 / 22.7 / 25.0 / 26.2 / 26.5 dB, conversion
  1.2 / 1.3 / 1.5 / 4.3 / 16.2 s, output 0.15 / 0.26 / 0.66 / 2.3 / 8.6 MB (21.1 dB before
  baking: the bumps were dropped).  What remains is LuxCore's one-row raster offset, the fbm's
  octaves finer than a texel (20 cells a unit, 8 octaves) and obj_red's overlapping uvs; with
  the one-row offset aligned out, 256 / 512 px give 28.3 / 31.3 dB.  Texels are point samples:
  a 2x2 box-filtered bake measured worse at equal cost (256 px x 2: 26.5 dB aligned against
  31.3 for 512 px point-sampled), the renderer's own bump lookup being a point sample too.
"""
from __future__ import annotations

import copy
import os

import numpy as np

from ..core.formulas import frames
from ..core.formulas import mesh as mesh_f
from ..core.formulas import procedural as proc
from ..core.formulas import textures as texf
from ..core.scene import Blackbody, Spectrum, Texture, TextureRef
from .bake_support import drop_unused, first_value, is_grey, safe_name, texture_refs, write_png

DEFAULT_RESOLUTION = 512

#: texture kinds each target's writer writes itself ("checkerboard3d": a 3D checkerboard)
SUPPORTED = {
    "mitsuba-3": {"image", "constant", "checkerboard", "vertex_color", "passthrough"},
    "mitsuba-0.6": {"image", "constant", "checkerboard", "scale", "vertex_color", "passthrough"},
}
_EVALUABLE = {"constant", "scale", "mix", "uv"} | set(proc.KINDS)
_LUMINANCE = np.array([0.2126, 0.7152, 0.0722])      # Rec.709 Y of linear sRGB
#: material parameters holding colours (MATERIAL_PARAMS); every other one is a float (bump
#: height, roughness, weights...): a texture there is baked as a float
_COLOR_PARAMS = {"reflectance", "specular_reflectance", "specular_transmittance", "transmittance",
                 "base_color", "eta", "k", "coat_albedo"}    # (a normal map is raw: EXR)


def supported_kinds(target: str) -> set:
    """The texture kinds ``target``'s writer writes (empty for an unknown target: bake all)."""
    return set(SUPPORTED.get(target, set()))


def _key(tex: Texture) -> str:
    if tex.kind == "checkerboard" and float(tex.params.get("dimension", 2.0)) == 3.0:
        return "checkerboard3d"
    return tex.kind


class _Baker:
    def __init__(self, scene, supported, out_dir, options, report):
        self.s, self.supported, self.report = scene, set(supported), report
        self.out_dir = out_dir
        self.res = int((options or {}).get("bake_resolution") or DEFAULT_RESOLUTION)
        self.flavour = proc.family(scene.source_format)
        self.exr_only = (options or {}).get("bake_format") == "exr"
        self.textures = dict(scene.textures)
        self.materials = dict(scene.materials)
        self.uv_done: dict = {}         # texture name -> baked name (uv-square bakes)
        self.surf_done: dict = {}       # (texture, surface label) -> baked name or None
        self.files: list = []
        self.replaced: set = set()
        self.mat_done: dict = {}        # (material, surface label) -> material name to use
        self.meshes = dict(scene.meshes)   # flat meshes without uvs get a copy with planar uvs

    # --- classification ------------------------------------------------------------
    def tex(self, name):
        return self.s.textures.get(name)

    def writable(self, name, seen=()) -> bool:
        t = self.tex(name)
        if t is None or name in seen:
            return True         # a dangling or cyclic reference is the writer's business
        if _key(t) not in self.supported:
            return False
        return all(self.writable(v.name, seen + (name,)) for _, v in texture_refs(t.params))

    def evaluable(self, name, seen=()) -> bool:
        t = self.tex(name)
        if t is None or name in seen or t.kind not in _EVALUABLE:
            return False
        if (t.mapping or {}).get("kind", "uv") not in ("uv", "") and not proc.is_3d(t.kind, t.params):
            return False        # spherical / cylindrical / planar 2D mappings are not baked
        return all(self.evaluable(v.name, seen + (name,)) for _, v in texture_refs(t.params))

    def needs_surface(self, name, seen=()) -> bool:
        t = self.tex(name)
        if t is None or name in seen:
            return False
        if proc.is_3d(t.kind, t.params) and t.kind in proc.KINDS and mapping3d(t)[0] != "uv":
            return True
        return any(self.needs_surface(v.name, seen + (name,)) for _, v in texture_refs(t.params))

    def tex_needs_surface(self, name) -> bool:
        """True when the rewrite of texture ``name`` bakes something that reads the surface point."""
        if self.writable(name):
            return False
        if self.evaluable(name):
            return self.needs_surface(name)
        t = self.tex(name)
        return any(self.tex_needs_surface(v.name) for _, v in texture_refs(t.params)) if t else False

    def mat_needs_surface(self, mname, seen=()) -> bool:
        m = self.s.materials.get(mname)
        if m is None or mname in seen:
            return False
        if any(self.tex_needs_surface(v.name) for _, v in texture_refs(m.params)):
            return True
        return any(self.mat_needs_surface(c, seen + (mname,)) for c in m.children)

    # --- evaluation ------------------------------------------------------------------
    def value(self, v, ctx, as_color=True) -> np.ndarray:
        """(K, 3) colours (K,) floats of a parameter value at the K points of ``ctx``."""
        k = len(ctx["uv"])
        if isinstance(v, TextureRef):
            out = self.eval_tex(v.name, ctx)
        elif isinstance(v, (Spectrum, Blackbody)):
            from ..core.formulas import spectra
            out = np.broadcast_to(np.asarray(spectra.to_rgb(v), float), (k, 3))
        else:
            out = np.broadcast_to(np.asarray(v, dtype=np.float64).reshape(-1)[:3], (k, 3)) \
                if np.size(v) >= 3 else np.full((k, 3), float(np.asarray(v).reshape(-1)[0]))
        return out if as_color else out @ _LUMINANCE if not is_grey(out) else out[:, 0]

    def points(self, t: Texture, ctx) -> np.ndarray:
        space, m = mapping3d(t)
        if space == "uv":
            uv = ctx["uv"]
            base = np.stack([uv[:, 0], uv[:, 1], np.zeros(len(uv))], axis=1)
        elif space == "local":
            base = ctx["local"]
        else:
            fmt = self.s.source_format or "luxcore"
            if fmt.startswith("pbrt"):
                self.report.warn("approximated-texture", f"texture {t.name!r}: pbrt texture space taken as "
                                 "the world frame (the texture's CTM is not kept by the reader)")
            base = proc.transform_points(frames.world_from_blender(fmt), ctx["world"])
        return proc.transform_points(m, base)

    def eval_tex(self, name, ctx) -> np.ndarray:
        t = self.s.textures[name]
        p, k = t.params, t.kind
        v = lambda key, d, c=True: self.value(p.get(key, d), ctx, c)   # noqa: E731
        if k == "constant":
            return v("value", 1.0)
        if k == "scale":
            if "tex" in p or "scale" in p:
                return v("tex", 1.0) * v("scale", 1.0)
            return v("tex1", 1.0) * v("tex2", 1.0)
        if k == "mix":
            a = v("amount", 0.5, False)[:, None]
            return v("tex1", 0.0) * (1.0 - a) + v("tex2", 1.0) * a
        m = t.mapping or {}
        if m.get("rotation"):
            self.report.warn("approximated-texture", f"texture {t.name!r}: uv rotation {m['rotation']} not "
                             "applied in its bake")
        st = proc.uv_mapping(ctx["uv"], m.get("uscale", 1.0), m.get("vscale", 1.0),
                             m.get("udelta", 0.0), m.get("vdelta", 0.0))
        if k == "uv":
            return np.stack([st[:, 0] - np.floor(st[:, 0]), st[:, 1] - np.floor(st[:, 1]),
                             np.zeros(len(st))], axis=1)
        pts = self.points(t, ctx) if proc.is_3d(k, p) else None
        r = proc.evaluate(k, p, points=pts, st=st, flavour=self.flavour)
        if k == "dots":
            return np.where(r[:, None], v("inside", 1.0), v("outside", 0.0))
        if k == "checkerboard":
            return np.where(r[:, None], v("tex1", 1.0), v("tex2", 0.0))
        return r if r.ndim == 2 else np.repeat(r[:, None], 3, axis=1)

    # --- baking ----------------------------------------------------------------------
    def bake_uv(self, name, as_float=False) -> str:
        if name in self.uv_done:
            return self.uv_done[name]
        uv = proc.pixel_uvs(self.res).reshape(-1, 2)
        img = self.eval_tex(name, {"uv": uv, "local": None, "world": None}).reshape(self.res, self.res, 3)
        out = self.store(name, img, "", as_float)
        self.uv_done[name] = out
        return out

    def bake_surface(self, name, surf, as_float=False) -> str | None:
        key = (name, surf["label"])
        if key in self.surf_done:
            return self.surf_done[key]
        mesh = surf["mesh"]
        res = self.res
        tris, _ = mesh_f.triangulate(mesh.indices, mesh.face_sizes)
        uvs, pos = np.asarray(mesh.uvs, float), np.asarray(mesh.positions, float)
        tri, pix, bary = proc.rasterize_uv(uvs[tris], res)
        big = proc.oversized_uv_triangles(uvs[tris], res)
        if big:
            self.report.warn("approximated-texture", f"mesh {mesh.name!r}: {big} of {len(tris)} triangles span "
                             f"more than the whole uv square; texture {name!r} is not baked on them")
        claims = np.bincount(pix, minlength=res * res)
        _, one = np.unique(pix, return_index=True)      # one claim per texel: evaluate each texel once
        tri, pix, bary = tri[one], pix[one], bary[one]
        corners = tris[tri]
        local = np.einsum("kc,kcd->kd", bary, pos[corners])
        world = proc.transform_points(surf["matrix"], local)
        uv = np.einsum("kc,kcd->kd", bary, uvs[corners])
        vals = self.eval_tex(name, {"uv": uv, "local": local, "world": world})
        img = np.zeros((res * res, 3))
        img[pix] = vals
        covered = np.zeros(res * res, bool)
        covered[pix] = True
        if len(pix) and np.count_nonzero(claims > 2) > 0.01 * np.count_nonzero(claims):
            self.report.warn("approximated-texture", f"mesh {mesh.name!r}: uv islands overlap; the bake of "
                             f"texture {name!r} keeps one of the overlapping surfaces per texel")
        img = proc.fill_gutter(img.reshape(res, res, 3), covered.reshape(res, res))
        out = self.store(name, img, surf["label"], as_float)
        self.surf_done[key] = out
        return out

    def store(self, name, img, label, float_use=False) -> str:
        t = self.s.textures[name]
        as_float = float_use or self.exr_only or t.value_type == "float" or img.min() < 0.0 or img.max() > 1.0
        vtype = "float" if float_use or t.value_type == "float" else "color"
        stem = safe_name(f"baked_{name}" + (f"@{label}" if label else ""))
        ext = ".exr" if as_float else ".png"
        folder = os.path.join(self.out_dir, "textures")
        fn, i = stem + ext, 1
        while os.path.exists(os.path.join(folder, fn)) or fn in self.files:
            i += 1
            fn = f"{stem}_{i}{ext}"
        path = os.path.join(folder, fn)
        os.makedirs(folder, exist_ok=True)
        if as_float:
            from ..importers.pbrt.envimage import write_exr
            write_exr(path, img.astype(np.float32))
        else:
            write_png(path, np.round(texf.linear_to_srgb(np.clip(img, 0, 1)) * 255).astype(np.uint8))
        self.files.append(fn)
        new = self.s.unique_name(self.textures, f"{name}@{label}.baked" if label else f"{name}.baked")
        params = {"filename": f"textures/{fn}"}
        if as_float:
            params["gamma"] = 1.0
        self.textures[new] = Texture(new, "image", params, vtype)
        where = f" for surface {label!r}" if label else ""
        self.report.warn("approximated-texture", f"texture {name!r} ({t.kind}) baked at {self.res} px{where} "
                         f"into textures/{fn} ({'float EXR' if as_float else '8-bit sRGB PNG'})")
        return new

    # --- rewriting ---------------------------------------------------------------------
    def rewrite_tex(self, name, surf, as_float=False):
        """The texture to reference instead of ``name`` (``name`` itself when nothing changes)."""
        t = self.tex(name)
        if t is None or self.writable(name):
            return name
        if self.evaluable(name):
            if not self.needs_surface(name):
                self.replaced.add(name)
                return self.bake_uv(name, as_float)
            if surf is None or surf.get("why"):
                return name
            self.replaced.add(name)
            return self.bake_surface(name, surf, as_float)
        new = {k: TextureRef(self.rewrite_tex(v.name, surf, as_float or k == "amount")) for k, v in texture_refs(t.params)}
        if all(new[k].name == v.name for k, v in texture_refs(t.params)):
            return name
        label = surf["label"] if surf and self.tex_needs_surface(name) else ""
        out = self.s.unique_name(self.textures, f"{name}@{label}") if label else name
        c = copy.copy(t)
        c.name, c.params = out, {**t.params, **new}
        self.textures[out] = c
        if out != name:
            self.replaced.add(name)
        return out

    def rewrite_mat(self, mname, surf, seen=()):
        m = self.s.materials.get(mname)
        if m is None or mname in seen:
            return mname
        label = surf["label"] if surf and self.mat_needs_surface(mname) else ""
        key = (mname, label)
        if key in self.mat_done:
            return self.mat_done[key]
        new_params = {k: TextureRef(self.rewrite_tex(v.name, surf if label else None, k not in _COLOR_PARAMS))
                      for k, v in texture_refs(m.params)}
        kids = [self.rewrite_mat(c, surf if label else None, seen + (mname,)) for c in m.children]
        changed = any(new_params[k].name != v.name for k, v in texture_refs(m.params)) or kids != list(m.children)
        out = mname
        if changed or label:
            out = self.s.unique_name(self.materials, f"{mname}@{label}") if label else mname
            c = copy.copy(m)
            c.name, c.params, c.children = out, {**m.params, **new_params}, kids
            self.materials[out] = c
        self.mat_done[key] = out
        return out


def bake_unsupported(scene, supported_kinds, out_dir: str, options: dict | None, report):
    """A copy of ``scene`` whose unwritable procedural textures are baked images (module docstring)."""
    b = _Baker(scene, supported_kinds, out_dir, options, report)
    if not any(not b.writable(n) for n in scene.textures):
        return scene
    out = copy.copy(scene)
    # materials not depending on the surface: rewritten once, in place (same names)
    for name in sorted(scene.materials):
        if not b.mat_needs_surface(name):
            b.rewrite_mat(name, None)
    # surface-dependent ones: one copy per (material, surface)
    users: dict = {}
    for ob in scene.objects:
        if ob.material and b.mat_needs_surface(ob.material):
            users.setdefault(ob.material, []).append(ob)
    objects = list(scene.objects)
    for mname, obs in users.items():
        placements = {}
        for ob in obs:
            placements.setdefault(ob.shape.mesh if ob.shape is not None else "", set()).add(
                np.asarray(ob.matrix, float).tobytes())
        for ob in obs:
            surf = _surface(scene, ob, placements, report, b)
            if surf.get("why"):
                b.rewrite_mat(mname, None)      # what does not need the surface is still baked
                continue
            new = b.rewrite_mat(mname, surf)
            i = objects.index(ob)
            c = copy.copy(ob)
            c.material = new
            objects[i] = c
    for g in scene.instance_groups.values():
        for ob in g.objects:
            if ob.material and b.mat_needs_surface(ob.material):
                report.warn("approximated-texture", f"instanced object {ob.name!r}: a position-mapped texture "
                            f"of material {ob.material!r} is not baked (one bake per instance is not written)")
    out.objects, out.materials, out.textures, out.meshes = objects, b.materials, b.textures, b.meshes
    drop_unused(out, b.replaced, scene)
    #: the image files written (absolute), for a writer's list of the files it wrote
    out.baked_files = [os.path.join(out_dir, "textures", f) for f in b.files]
    return out


def _surface(scene, ob, placements, report, b) -> dict:
    shape = ob.shape
    mesh = scene.meshes.get(shape.mesh) if shape is not None and shape.kind == "mesh" else None
    if mesh is None:
        why = f"object {ob.name!r} is a {shape.kind if shape else 'shapeless'} shape, not a mesh"
    elif mesh.uvs is None or len(mesh.uvs) != len(mesh.positions):
        why = f"mesh {mesh.name!r} (object {ob.name!r}) has no uvs"
        flat = b.meshes.get(mesh.name, mesh)
        uv = flat.uvs if flat is not mesh else proc.planar_uvs(mesh.positions)
        if uv is not None:
            if flat is mesh:
                flat = copy.copy(mesh)
                flat.uvs = uv
                b.meshes[mesh.name] = flat
                report.warn("approximated-texture", f"mesh {mesh.name!r} has no uvs: it is flat, so uvs "
                            "projected on its plane are written for its baked textures")
            label = mesh.name if len(placements.get(shape.mesh, ())) <= 1 else ob.name
            return {"mesh": flat, "matrix": np.asarray(ob.matrix, float), "label": label}
        why += " and is not flat"
    else:
        label = mesh.name if len(placements.get(shape.mesh, ())) <= 1 else ob.name
        return {"mesh": mesh, "matrix": np.asarray(ob.matrix, float), "label": label}
    report.warn("approximated-texture", f"{why}: the position-mapped textures of material "
                f"{ob.material!r} cannot be baked on it; their constant is written")
    return {"why": why}


def bake_for_writer(scene, path: str, report, options: dict | None, default_target: str):
    """:func:`bake_unsupported` for a writer about to write ``path``: the target from
    ``options["target"]`` (else ``default_target``), the baked files beside ``path``."""
    target = (options or {}).get("target") or default_target
    return bake_unsupported(scene, supported_kinds(target), os.path.dirname(os.path.abspath(path)),
                            options, report)


def mapping3d(t: Texture) -> tuple:
    """(space, matrix) of a 3D texture: space "global" / "local" / "uv"; matrix maps a point of
    the source renderer's frame (its world, the object's local frame, or (u, v, 0)) to texture
    space.  Read from ``Texture.mapping`` when a reader stores it there (``kind`` "global" /
    "local" / "uv3d", ``matrix`` 4x4: LuxCore's ``mapping.transformation``, pbrt's CTM at the
    Texture statement in pbrt's world frame), else from the LuxCore / LuxRender source record."""
    m = t.mapping or {}
    if m.get("kind") in ("global", "local", "uv3d"):
        return {"uv3d": "uv"}.get(m["kind"], m["kind"]), np.asarray(m.get("matrix", np.eye(4)), float)
    src = t.source
    if src is not None and src.format == "luxcore":
        space = {"globalmapping3d": "global", "localmapping3d": "local"}.get(
            first_value(src.params.get("mapping.type"), "uvmapping3d"), "uv")   # LuxCore's default: uvmapping3d
        tr = src.params.get("mapping.transformation")
        return space, proc.luxcore_matrix(tr.value) if tr else np.eye(4)
    if src is not None and src.format == "luxrender":       # LuxRender 1.x: default "global"
        word = first_value(src.params.get("coordinates"), "global")
        opts = {k: src.params[k].value for k in ("scale", "rotate", "translate") if k in src.params
                and src.params[k].type in ("vector", "point", "normal", "float")}
        if t.kind == "marble" and src.params.get("scale") is not None and \
                src.params["scale"].type == "float":
            opts.pop("scale", None)         # marble's own float scale, not the mapping's vector
        return {"local": "local", "uv": "uv"}.get(str(word), "global"), proc.luxrender_mapping_matrix(**opts)
    return "global", np.eye(4)      # pbrt: the texture's CTM (not kept by the reader: identity)
