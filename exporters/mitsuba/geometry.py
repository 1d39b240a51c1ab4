"""Canonical objects, shapes and meshes -> Mitsuba shapes (a mixin of the scene writer).

Meshes are written once each as binary PLY under ``meshes/`` (or all in one
``meshes/meshes.serialized``), polygons fan-split (Mitsuba's PLY and
``.serialized`` loaders take triangles), uvs flipped to Mitsuba's v-down
convention (``formulas.textures.flip_v``); analytic shapes become Mitsuba
primitives; instances reference their ``shapegroup``.
"""
from __future__ import annotations

import os
import re

import numpy as np

from ...core import ply
from ...core.formulas import frames
from ...core.formulas import textures as texf
from ...core.obj import triangulate
from ...core.scene import Mesh
from .xmlout import E, record_element

_SAFE = re.compile(r"[^A-Za-z0-9_.\-]+")


class GeometryMixin:
    # --- shapes --------------------------------------------------------------------
    def mesh_file(self, name: str) -> tuple:
        """(plugin, filename, shape_index) of a mesh, writing it the first time."""
        if name in self.mesh_refs:
            return self.mesh_refs[name]
        mesh = self.scene.meshes[name]
        colors = mesh.colors
        if colors is not None and not self.out.v3 and not self.reads_vertex_colors():
            # 0.6 would need srgb=false on the shape to read linear colours, which mitsuba 3's 0.x
            # upgrade rejects: colours no material reads are left out of 0.6 meshes
            colors = None
            if not getattr(self, "warned_unused_colors", False):
                self.warned_unused_colors = True
                self.warn("unsupported-feature", "vertex colours that no material reads are not written to "
                          "the 0.6 meshes")
        out = Mesh(mesh.name, np.asarray(mesh.positions), np.asarray(mesh.indices), mesh.face_sizes,
                   mesh.normals, None if mesh.uvs is None else texf.flip_v(mesh.uvs), colors=colors)
        os.makedirs(os.path.join(self.dir, "meshes"), exist_ok=True)
        # Mitsuba's PLY and .serialized loaders take triangles only: split polygons as its OBJ loader does
        out = triangulate(out)
        serial = self.options.get("mesh_format") == "serialized"
        if serial and self.out.v3 and out.colors is not None:
            # Mitsuba 3's .serialized loader skips the colour block (serialized.cpp, "TODO"): PLY keeps them
            self.warn("unsupported-feature", f"mesh {name!r}: written as PLY, not .serialized (Mitsuba 3 "
                      "reads no vertex colours from .serialized)")
            serial = False
        if serial:
            self.serialized_meshes = getattr(self, "serialized_meshes", [])
            idx = len(self.serialized_meshes)
            self.serialized_meshes.append(out)
            ref = ("serialized", "meshes/meshes.serialized", idx)
        else:
            fn = _SAFE.sub("_", name) or "mesh"
            rel = f"meshes/{fn}.ply"
            used = {r[1] for r in self.mesh_refs.values()}
            i = 1
            while rel in used:
                i += 1
                rel = f"meshes/{fn}_{i}.ply"
            ply.write_ply(os.path.join(self.dir, rel), out)
            self.files.append(os.path.join(self.dir, rel))
            ref = ("ply", rel, 0)
        self.mesh_refs[name] = ref
        return ref

    def reads_vertex_colors(self) -> bool:
        """Whether a texture of the scene reads the meshes' colours."""
        return any(t.kind == "vertex_color" for t in self.scene.textures.values())

    def shape_material(self, name: str) -> str:
        """The id a shape references.  Mitsuba's reflective BSDFs are one-sided (black from
        behind) while pbrt's, LuxRender's and Blender's are two-sided: for a scene from another
        source a reflective material is referenced through a ``twosided`` wrapper."""
        mid = self.mat_ids[name]
        if self.scene.source_format.startswith("mitsuba") or not self._reflective(name):
            return mid
        if name not in self.two_sided_ids:
            wid = self.claim(f"{name}.twosided", {})
            self.two_sided_ids[name] = wid
            self.root.add(self.out.obj("bsdf", "twosided", wid).add(self.out.ref(mid)))
        return self.two_sided_ids[name]

    def _reflective(self, name: str, depth: int = 0) -> bool:
        m = self.scene.materials.get(name)
        if m is None or depth > 16:
            return False
        if m.kind in ("diffuse", "conductor", "coated_diffuse", "coated_conductor", "measured"):
            return True
        if m.kind == "principled":
            return not m.params.get("transmission")
        if m.kind in ("mix", "bump", "normal_map"):     # not mask: twosided refuses transmission
            return bool(m.children) and all(self._reflective(c, depth + 1) for c in m.children)
        return False

    @staticmethod
    def _mitsuba_smooth(s) -> bool:
        """A Mitsuba source mesh read without normals and without face_normals: Mitsuba itself
        shaded it with its computed vertex normals, so it is written as it was (no face_normals)."""
        src = s.source
        if src is None or not src.format.startswith("mitsuba"):
            return False
        fn = src.params.get("face_normals")
        return not (fn is not None and fn.value)

    def shape(self, ob) -> E | None:
        o = self.out
        if ob.instance_of:
            e = o.obj("shape", "instance")
            e.add(o.ref(self.group_ids.get(ob.instance_of, ob.instance_of)))
            e.add(o.transform("to_world", frames.instance_from_blender(ob.matrix)))
            return e
        s = ob.shape
        if s is None:
            return None
        if ob.motion_matrix is not None:
            self.warn("motion-dropped", f"object {ob.name!r}: motion transform not written (Mitsuba shapes "
                      "have one transform)")
        m = frames.object_from_blender(ob.matrix)
        p = s.params
        if s.kind == "mesh":
            plugin, fn, idx = self.mesh_file(s.mesh)
            e = o.obj("shape", plugin)
            e.add(o.string("filename", fn))
            if plugin == "serialized" and idx:
                e.add(o.integer("shape_index", idx))
            if plugin == "ply" and not o.v3 and self.scene.meshes[s.mesh].colors is not None and \
                    self.reads_vertex_colors():
                e.add(o.boolean("srgb", False))      # the colours are written linear (0.x decodes by default)
                if not getattr(self, "warned_srgb", False):
                    self.warned_srgb = True
                    self.warn("unsupported-feature", "vertex-coloured PLY shapes carry srgb=false (0.6 would "
                              "sRGB-decode the linear colours); mitsuba 3's 0.x upgrade rejects that parameter")
            if self.scene.meshes[s.mesh].normals is None and not self._mitsuba_smooth(s):
                # canonical: no normals = shaded with the face normal (pbrt, LuxCore, Blender flat);
                # Mitsuba computes smooth vertex normals for a mesh without them unless told
                # (the sample's gold box rendered rounded: cornell-sample 28.33 dB, floor 32.01)
                e.add(o.boolean("face_normals", True))
        elif s.kind == "sphere":
            e = o.obj("shape", "sphere")
            if p.get("radius", 1.0) != 1.0:
                e.add(o.float("radius", p["radius"]))
            if p.get("zmin") is not None or p.get("zmax") is not None or p.get("phimax", 360.0) != 360.0:
                self.warn("approximated-shape", "partial sphere written whole (Mitsuba spheres are complete)")
        elif s.kind in ("disk", "rectangle", "cube"):
            e = o.obj("shape", s.kind)
            if s.kind == "disk" and (p.get("inner_radius", 0.0) or p.get("phimax", 360.0) != 360.0 or
                                     p.get("radius", 1.0) != 1.0 or p.get("height", 0.0)):
                r, h = p.get("radius", 1.0), p.get("height", 0.0)
                m = m @ np.array([[r, 0, 0, 0], [0, r, 0, 0], [0, 0, 1, h], [0, 0, 0, 1.0]])
                if p.get("inner_radius", 0.0) or p.get("phimax", 360.0) != 360.0:
                    self.warn("approximated-shape", "disk inner radius / phimax dropped")
        elif s.kind == "cylinder":
            e = o.obj("shape", "cylinder")
            z0, z1 = p.get("zmin", -1.0), p.get("zmax", 1.0)
            if z0 != 0.0:
                e.add(o.point("p0", (0.0, 0.0, z0)))
            if z1 != 1.0:
                e.add(o.point("p1", (0.0, 0.0, z1)))
            if p.get("radius", 1.0) != 1.0:
                e.add(o.float("radius", p["radius"]))
        elif s.kind == "curve" and p.get("filename"):
            e = o.obj("shape", "bsplinecurve" if p.get("basis") == "bspline" else "linearcurve")
            e.add(o.string("filename", p["filename"]))
        elif s.source is not None and s.source.format.startswith("mitsuba"):
            return record_element(o, s.source)
        else:
            self.warn("approximated-shape", f"{s.kind} shape not written (no Mitsuba primitive)")
            return None
        if ob.name and ob.name not in self.ids and ob.name != s.kind and ob.name != e.attrs["type"]:
            self.ids.add(ob.name)          # the object's name, where it is a free id (else none)
            e.attrs["id"] = ob.name
        if s.flip_normals:
            e.add(o.boolean("flip_normals", True))
        e.add(o.transform("to_world", m))
        if ob.material and ob.material in self.mat_ids:
            e.add(o.ref(self.shape_material(ob.material)))
        if ob.emission is not None:
            l = ob.emission
            em = o.obj("emitter", "area")
            em.add(self.emit_color("radiance", self._scaled(l.color, l.scale)))
            e.add(em)
        for side in ("interior", "exterior"):
            md = getattr(ob, f"{side}_medium")
            if md and md in self.med_ids:
                e.add(o.ref(self.med_ids[md], side))
        return e

