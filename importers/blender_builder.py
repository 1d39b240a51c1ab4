"""Canonical Scene -> Blender data in ``context.scene``.

Everything goes into a new collection named after the source file; every
datablock gets the add-on's typed properties, its ``canonical_json`` and
``source_record`` and a fingerprint (``blender_state``) so the walker can give
the exact canonical element back while the user has not edited it.  Only what
the scene sets is written; Blender keeps its own defaults elsewhere.

Meshes use numpy + ``foreach_set`` (no Python loop per element).  The exact
per-vertex arrays Blender cannot hold (float64 positions, per-vertex normals
and uvs) are kept bit for bit as hidden integer point attributes.
"""
from __future__ import annotations

import math
import os

import numpy as np

from ..core import scene as cs
from ..core.serialize import dumps
from ..core.formulas import camera as fcam
from . import blender_instances, blender_lights, blender_state as st
from .blender_meshes import build_mesh
from .shading import build_material_tree


def _matrix(m):
    from mathutils import Matrix
    return Matrix([[float(v) for v in row] for row in np.asarray(m, dtype=np.float64)])


def matrix_text(m) -> str:
    """16 float64 numbers, row major, shortest repr (exact)."""
    return " ".join(repr(float(v)) for v in np.asarray(m, dtype=np.float64).ravel())


def _record(group, element, order=-1):
    """Store ``canonical_json`` and ``source_record`` of a canonical element."""
    group.canonical_json = dumps(element)
    src = getattr(element, "source", None)
    group.source_record = dumps(src) if src is not None else ""
    group.order = order


def _luxcore_depths(scene: cs.Scene):
    """(total, diffuse, glossy, specular) path depths a LuxCore path engine renders the source
    .cfg with, or None for any other source.  Read from the .cfg again (the LuxCore reader's own
    parser): the canonical scene keeps only the total, and LuxCore's old ``path.maxdepth`` alone
    sets every kind to it (slg ``PathTracer::ToProperties``), the defaults being 6/4/4/6."""
    r = scene.render
    path = scene.source_path or ""
    if scene.source_format != "luxcore" or r.integrator != "path" or not path.lower().endswith(".cfg"):
        return None
    from .luxcore import common
    from .luxcore.props import parse_file
    from .luxcore.reader import LUXCORE_DEPTH_CAPS
    try:
        cfg = parse_file(path)

        def num(key, default):
            return int(common.number(cfg[key])) if key in cfg else default
        kinds = ("diffuse", "glossy", "specular")
        if "path.maxdepth" in cfg and not any(f"path.pathdepth.{k}" in cfg for k in ("total",) + kinds):
            d = num("path.maxdepth", 6)
            return d, d, d, d
        return (num("path.pathdepth.total", num("path.maxdepth", 6)),
                *(num(f"path.pathdepth.{k}", LUXCORE_DEPTH_CAPS[k]) for k in kinds))
    except Exception:       # an unreadable cfg was already reported by the reader
        return None


# --- the builder ---------------------------------------------------------------

class Builder:
    def __init__(self, scene: cs.Scene, context, report, options: dict):
        import bpy
        self.bpy = bpy
        self.s, self.ctx, self.report, self.opt = scene, context, report, options
        self.bscene = context.scene
        self.images: dict = {}
        self.materials: dict = {}
        self.emissive: dict = {}
        self.meshes: dict = {}
        self.groups: dict = {}
        self.width = scene.render.width or self.bscene.render.resolution_x
        self.height = scene.render.height or self.bscene.render.resolution_y
        base = os.path.splitext(os.path.basename(scene.source_path))[0] or "pbr_bridge"
        self.root = bpy.data.collections.new(base)
        self.bscene.collection.children.link(self.root)
        self.n_objects = 0
        self.cam_ob = None
        self.material_order = {k: i for i, k in enumerate(scene.materials)}
        self.mesh_order = {k: i for i, k in enumerate(scene.meshes)}
        self.to_link: list = []
        self.pending: list = []      # (property group, fingerprint function, object): after the depsgraph update
        self.batches: list = []      # InstanceBatch: plain instances, built in bulk

    def finalize(self):
        """Link everything, then the fingerprints.

        Their matrices are the ones Blender's evaluation will give: a matrix set on an object
        is decomposed into loc/rot/scale and the evaluation recomposes it (an ulp off with a
        negative determinant or a rotation).  For an unparented object without constraints
        (all the builder makes) that recomposed matrix is ``matrix_basis``, bit for bit, so
        the depsgraph need not be evaluated here: like Blender's own operators, the build
        leaves it to the next redraw, render or export (for 25k objects building the
        depsgraph takes Blender 1.3-1.5 s).  Option ``evaluate`` forces it now."""
        # plain instances first, into their still-empty collection: one foreach_set then sets
        # every matrix (the collection's object order is the link order)
        for batch in self.batches:
            batch.link()
        for coll, ob in self.to_link:
            coll.objects.link(ob)
        if self.s.camera is not None and self.cam_ob is not None:
            self.bscene.camera = self.cam_ob
        if self.opt.get("evaluate"):
            self.ctx.view_layer.update()
        else:
            any_ob = self.to_link[0][1] if self.to_link else (self.batches[0].obs[0] if self.batches else None)
            if any_ob is not None:      # resyncs the view layer's bases (cheap), so the new objects
                any_ob.visible_get(view_layer=self.ctx.view_layer)    # are in view_layer.objects now
        for batch in self.batches:
            batch.matrix_hashes()
        for p, fn, ob in self.pending:
            mw = st.matrix_array(ob.matrix_basis if ob.parent is None else ob.matrix_world)
            p.matrix_hash = st.matrix_hash_of_array(mw)
            p.fingerprint = st.fingerprint(fn(mw), p)

    def link(self, ob, coll=None):
        # linked in finalize: each link marks the view layer dirty, and the next object
        # creation resyncs it (O(n) each, O(n^2) for 25k instances)
        self.to_link.append((coll or self.root, ob))
        self.n_objects += 1

    # --- render settings ---------------------------------------------------
    def render(self):
        from ..core.formulas import cycles
        r, br, p = self.s.render, self.bscene.render, self.bscene.pbr_bridge
        if self.opt.get("set_engine", True):
            br.engine = "CYCLES"
        if r.width and r.height:
            br.resolution_x, br.resolution_y, br.resolution_percentage = r.width, r.height, 100
        if r.spp:
            self.bscene.cycles.samples = int(r.spp)
            p.has_spp, p.spp = True, int(r.spp)
        if r.max_depth is not None:
            self.bscene.cycles.max_bounces = cycles.max_depth_to_bounces(r.max_depth)
            if r.max_depth in (0, 1):
                self.report.warn("approximated-camera", f"max depth {r.max_depth}: Cycles renders "
                                 "at least direct lighting")
            p.has_max_depth, p.max_depth = True, int(r.max_depth)
            self.light_paths(r)
        if r.rr_depth is not None:
            p.has_rr_depth, p.rr_depth = True, int(r.rr_depth)
        if r.filter and r.filter != "none":
            ftype, width, note = cycles.pixel_filter_to_cycles(r.filter, r.filter_params)
            self.bscene.cycles.pixel_filter_type, self.bscene.cycles.filter_width = ftype, width
            if note:
                self.report.warn("approximated-camera", f"pixel filter in Cycles: {note}")
        known = {i.identifier for i in p.bl_rna.properties["integrator"].enum_items}
        if r.integrator:
            p.integrator = r.integrator if r.integrator in known else "other"
            p.integrator_other = "" if r.integrator in known else r.integrator
        from ..ui.properties import set_params
        set_params(p.integrator_params, r.integrator_params)
        set_params(p.filter_params, r.filter_params)
        p.sampler, p.filter, p.output = r.sampler, r.filter, r.output
        p.source_format, p.source_path = self.s.source_format, self.s.source_path
        p.textures_json = dumps(self.s.textures)
        p.media_json = dumps(self.s.media)
        p.passthrough_json = dumps(self.s.passthrough)
        p.canonical_json = dumps(r)
        p.source_record = dumps(r.sources)
        p.fingerprint = st.fingerprint(st.render_hash(self.bscene), p)

    def light_paths(self, r):
        """Cycles' per-kind bounce limits, indirect clamp and glossy blur as the source renders:
        the total for every kind (Cycles' defaults cap diffuse and glossy at 4 and clamp), or
        LuxCore's own per-kind caps (``formulas.cycles``).  Blender's view only: the walker
        reads ``max_bounces`` back, these are not exported."""
        from ..core.formulas import cycles
        settings = cycles.uniform_bounces(self.bscene.cycles.max_bounces)
        caps = _luxcore_depths(self.s)
        if caps is not None:
            settings, note = cycles.luxcore_caps_to_bounces(self.bscene.cycles.max_bounces, *caps)
            if note:
                self.report.warn("approximated-camera", note)
        for k, v in settings.items():
            setattr(self.bscene.cycles, k, v)

    # --- camera ------------------------------------------------------------
    def camera(self):
        c = self.s.camera
        if c is None:
            return
        bpy = self.bpy
        cam = bpy.data.cameras.new("Camera")
        ob = bpy.data.objects.new("Camera", cam)
        ob.matrix_world = _matrix(c.matrix)
        self.link(ob)
        self.cam_ob = ob
        w, h = self.width, self.height
        axis = {"smaller": "x" if w <= h else "y", "larger": "x" if w >= h else "y"}.get(
            c.fov_axis, c.fov_axis if c.fov_axis in ("x", "y") else "x")     # the Blender fit axis
        cam.sensor_fit = "VERTICAL" if axis == "y" else "HORIZONTAL"
        zoom = 1.0
        if c.screen_window is not None:
            if not fcam.screen_window_is_uniform(c.screen_window, w, h):
                self.report.warn("approximated-camera", "screen window aspect differs from the image's")
            sx, sy, zoom = fcam.screen_window_to_blender_shift(c.screen_window, w, h, cam.sensor_fit)
            cam.shift_x, cam.shift_y = sx, sy
        if c.projection in ("perspective", "realistic"):
            if c.projection == "realistic":
                self.report.warn("approximated-camera", "realistic lens shown as a thin-lens perspective camera")
            if c.fov is not None:
                fov = fcam.convert_fov(c.fov, c.fov_axis, axis, w, h)
                fov = fcam.tan_half_to_fov(fcam.fov_to_tan_half(fov) * zoom)
                cam.lens = fcam.blender_lens_for_fov(fov, axis, w, h, cam.sensor_fit,
                                                     cam.sensor_width, cam.sensor_height)
        elif c.projection == "orthographic":
            cam.type = "ORTHO"
            if c.ortho_scale is not None:
                cam.ortho_scale = c.ortho_scale * zoom
        elif c.projection == "spherical":
            cam.type = "PANO"
            cam.panorama_type = "EQUIRECTANGULAR"
        if c.lens_radius > 0:
            cam.dof.use_dof = True
            from ..core.formulas import cycles
            cam.dof.aperture_fstop = cycles.fstop_for_lens_radius(c.lens_radius, cam.lens)
            if c.focal_distance is not None:
                cam.dof.focus_distance = c.focal_distance
        if c.near_clip is not None:
            cam.clip_start = max(c.near_clip, 1e-6)
        if c.far_clip is not None:
            cam.clip_end = c.far_clip
        p = cam.pbr_bridge
        p.projection = c.projection if c.projection in ("perspective", "orthographic", "spherical",
                                                        "realistic") else "perspective"
        if c.fov is not None:
            p.has_fov, p.fov = True, math.radians(c.fov)
        p.fov_axis = c.fov_axis if c.fov_axis in ("x", "y", "diagonal", "smaller", "larger") else "x"
        p.lens_radius = c.lens_radius
        if c.focal_distance is not None:
            p.has_focal_distance, p.focal_distance = True, c.focal_distance
        if c.near_clip is not None or c.far_clip is not None:
            p.has_clipping = True
            p.near_clip, p.far_clip = c.near_clip or 0.0, c.far_clip or 0.0
        if c.shutter_open is not None or c.shutter_close is not None:
            p.has_shutter = True
            p.shutter_open, p.shutter_close = c.shutter_open or 0.0, c.shutter_close or 0.0
        if c.screen_window is not None:
            p.has_screen_window, p.screen_window = True, tuple(c.screen_window)
        p.medium = c.medium
        _record(p, c)
        self.pending.append((p, lambda mw: st.camera_hash(ob, self.bscene, mw), ob))

    # --- world -------------------------------------------------------------
    def world(self):
        wd = self.s.world
        if wd is None:
            return
        w = self.bpy.data.worlds.new("World")
        self.bscene.world = w
        blender_lights.world_tree(w, wd, self.report)
        sun = blender_lights.world_sun_object(wd, self.report)
        if sun is not None:
            self.link(sun)
        p = w.pbr_bridge
        p.kind = wd.kind if wd.kind in ("constant", "envmap", "sky", "sun_sky") else "constant"
        p.filename = wd.filename
        p.parameterization = "equal_area" if wd.params.get("parameterization") == "equal_area" else "latlong"
        if wd.matrix is not None:
            p.orientation = matrix_text(wd.matrix)
        if isinstance(wd.color, tuple):
            p.color = wd.color[:3]
        p.scale = wd.scale
        from ..ui.properties import set_params
        set_params(p.params, wd.params)
        _record(p, wd)
        p.fingerprint = st.fingerprint(st.node_tree_hash(w.node_tree), p)

    # --- materials ---------------------------------------------------------
    def material(self, name):
        if name in self.materials:
            return self.materials[name]
        m = self.s.materials.get(name)
        if m is None:
            return None
        order = self.material_order[name]
        bm = self.bpy.data.materials.new(name)
        bm.use_fake_user = True       # kept in the .blend even when no object uses it (the export keeps it)
        self.materials[name] = bm
        build_material_tree(bm, self.s, name, self.report, self.images)
        col = m.params.get("reflectance", m.params.get("base_color"))
        if isinstance(col, tuple) and len(col) == 3:
            bm.diffuse_color = (*(min(max(float(c), 0.0), 1.0) for c in col), 1.0)   # Solid-mode colour
        self._material_props(bm, m, order)
        return bm

    def _material_props(self, bm, m, order, emission_of=""):
        from ..ui.properties import set_params
        p = bm.pbr_bridge
        p.kind = m.kind if m.kind in cs.MATERIAL_KINDS else "passthrough"
        set_params(p.params, m.params)
        for c in m.children:
            p.children.add().name = c
        p.emission_of = emission_of
        _record(p, m, order)
        p.fingerprint = st.fingerprint(st.node_tree_hash(bm.node_tree), p)

    def emissive_material(self, o: cs.Object):
        """The object's material plus its area emission (one per material and emission)."""
        key = (o.material, dumps(o.emission), o.shape.flip_normals if o.shape else False)
        if key in self.emissive:
            return self.emissive[key]
        bm = self.bpy.data.materials.new(f"{o.material or 'emitter'}.emission")
        flip = bool(o.shape and o.shape.flip_normals)
        build_material_tree(bm, self.s, o.material if o.material in self.s.materials else "",
                            self.report, self.images, emission=o.emission, one_sided=True, flip=flip)
        base = self.s.materials.get(o.material) or cs.Material(o.material, "passthrough")
        self._material_props(bm, base, -1, emission_of=o.material or "-")
        self.emissive[key] = bm
        return bm

    # --- objects -----------------------------------------------------------
    def mesh_for(self, o: cs.Object):
        sh = o.shape
        if sh is None:
            return None
        if sh.mesh and sh.mesh in self.s.meshes:
            if sh.mesh not in self.meshes:
                order = self.mesh_order[sh.mesh]
                self.meshes[sh.mesh] = build_mesh(self.s.meshes[sh.mesh], self.report, order)
            return self.meshes[sh.mesh]
        if sh.kind == "mesh":
            self.report.warn("degenerate-geometry", f"object {o.name!r}: mesh {sh.mesh!r} is missing")
            return None
        from ..core.formulas import shapes
        key = ("shape", dumps(sh.kind), dumps(sh.params))
        if key not in self.meshes:
            try:
                disp = shapes.tessellate(sh.kind, sh.params)
            except (ValueError, KeyError, TypeError) as e:
                self.report.warn("approximated-shape", f"object {o.name!r}: {sh.kind} has no display mesh ({e}); "
                                 "kept exactly as an empty")
                self.meshes[key] = None
                return None
            disp.name = f"{sh.kind}"
            me = build_mesh(disp, self.report)
            me.pbr_bridge.canonical_json = ""       # a display mesh: the exact shape is on the object
            me.pbr_bridge.fingerprint = st.fingerprint(st.mesh_hash(me), me.pbr_bridge)
            self.meshes[key] = me
        return self.meshes[key]

    def object(self, o: cs.Object, coll, order):
        bpy = self.bpy
        if o.instance_of:
            ob = bpy.data.objects.new(o.name, None)
            g = self.groups.get(o.instance_of)
            if g is None:
                self.report.warn("unsupported-feature", f"instance of unknown group {o.instance_of!r}")
            else:
                ob.instance_type = "COLLECTION"
                ob.instance_collection = g
        elif self.opt.get("sphere_lights", True) and blender_lights.sphere_light_frame(o) is not None:
            # an emitting sphere as a Cycles sphere light (analytic sampling; blender_lights)
            ob = blender_lights.sphere_light_object(o, *blender_lights.sphere_light_frame(o), self.s, self.report)
        else:
            ob = bpy.data.objects.new(o.name, self.mesh_for(o))
        if ob.type != "LIGHT":
            ob.matrix_world = _matrix(o.matrix)
        if ob.type == "MESH":
            bm = self.emissive_material(o) if o.emission is not None else self.material(o.material)
            if bm is not None:
                # object-linked slot: a mesh shared by objects of different materials stays shared
                ob.material_slots[0].link = "OBJECT"
                ob.material_slots[0].material = bm
        self.link(ob, coll)
        p = ob.pbr_bridge
        if o.shape is not None:
            p.shape_kind = o.shape.kind if o.shape.kind in cs.SHAPE_PARAMS else "NONE"
            from ..ui.properties import set_params
            set_params(p.shape_params, o.shape.params)
            p.flip_normals = o.shape.flip_normals
        p.interior_medium, p.exterior_medium = o.interior_medium, o.exterior_medium
        p.source_matrix = matrix_text(o.matrix)
        p.emission_json = dumps(o.emission) if o.emission is not None else ""
        _record(p, o, order)
        hash_of = blender_lights.sphere_light_hash if ob.type == "LIGHT" else st.object_hash
        self.pending.append((p, lambda mw: hash_of(ob, mw), ob))
        return ob

    def instance_groups(self):
        for gname, g in self.s.instance_groups.items():
            coll = self.bpy.data.collections.new(gname)
            coll["pbr_bridge_group"] = gname
            self.groups[gname] = coll
        for gname, g in self.s.instance_groups.items():
            self.object_list(g.objects, self.groups[gname])

    def objects(self):
        self.object_list(self.s.objects, self.root)

    def object_list(self, objects, coll):
        plain = []
        for i, o in enumerate(objects):
            if blender_instances.is_plain(o, self.groups):
                plain.append((i, o))
            else:
                self.object(o, coll, i)
        if plain:
            self.batches.append(blender_instances.InstanceBatch(self.bpy, plain, coll, self.groups))
            self.n_objects += len(plain)

    def lights(self):
        for i, l in enumerate(self.s.lights):
            ob = blender_lights.light_object(l, self.report)
            self.link(ob)
            p = ob.data.pbr_bridge
            blender_lights.light_props(p, l)
            _record(p, l, i)
            self.pending.append((p, lambda mw, ob=ob: st.light_hash(ob, mw), ob))


def build(scene: cs.Scene, context, report, options: dict) -> dict:
    """Create the Blender scene for ``scene`` in ``context.scene``; returns what was made."""
    b = Builder(scene, context, report, options or {})
    b.render()
    b.world()
    b.camera()
    for name in scene.materials:      # every material, used or not, so the export keeps it
        b.material(name)
    b.instance_groups()
    b.objects()
    b.lights()
    b.finalize()
    return {"collection": b.root.name, "objects": b.n_objects, "meshes": len(b.meshes),
            "materials": len(b.materials) + len(b.emissive), "instance_groups": len(b.groups)}
