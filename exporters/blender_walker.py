"""Blender scene -> canonical Scene.

For each datablock the importer made and the user has not edited since (its
stored fingerprint still matches, ``importers.blender_state``), the stored
canonical element is given back as it was: an exact round trip, including the
float64 matrix while ``matrix_world`` still equals its float32 rounding.
Everything else is derived from Blender itself (scenes authored in Blender):
node trees (``blender_shading``), lights and world with their units
(``core.formulas.cycles``), cameras (``core.formulas.camera``) and meshes
(``foreach_get`` plus the per-corner -> per-vertex split of ``core.formulas.mesh``).

Options: ``selection_only`` (only selected objects and lights, plus the scene's
camera, world and render settings).
"""
from __future__ import annotations

import math

import numpy as np

from ..core import scene as cs
from ..core.serialize import loads
from ..importers import blender_state as st
from ..importers.blender_instances import MATRIX_KEY
from ..importers.blender_lights import SPHERE_EMITTER_KEY
from . import blender_shading, blender_world


def _m64(m) -> np.ndarray:
    return np.array([tuple(r) for r in m], dtype=np.float64)


def exact_matrix(stored, mw, built_hash: str = "") -> np.ndarray:
    """The stored float64 matrix while Blender's float32 matrix is still the one the importer
    left (its hash) or the float32 rounding of the stored one; else Blender's."""
    cur = st.matrix_array(mw)
    if stored is not None and ((built_hash and st.matrix_hash(mw) == built_hash) or
                               np.array_equal(np.asarray(stored, np.float64).astype(np.float32), cur)):
        return np.asarray(stored, np.float64)
    return cur.astype(np.float64)


class Walker:
    def __init__(self, context, report, options):
        self.ctx, self.report, self.opt = context, report, options
        self.bscene = context.scene
        self.sel = bool(options.get("selection_only"))
        p = self.bscene.pbr_bridge
        self.s = cs.Scene(source_path=p.source_path, source_format=p.source_format)
        self.stored_textures = loads(p.textures_json) or {}
        self.mesh_names: dict = {}       # Blender mesh name -> canonical mesh name
        self.mesh_order: dict = {}
        self.group_names: dict = {}      # collection name -> group name
        self.seen: set = set()           # (group, canonical name, import order) of stored elements given back
        self.context = ""                # the instance group being walked ("" for the scene)
        self.shading = blender_shading.Shading(self.s, report, self.stored_textures)
        self.matrices = _Matrices()      # every object's matrix_world, read in bulk on first use
        self.offsets: dict = {}          # collection name -> translation by -instance_offset (or None)
        self.plain_exact: dict = {}      # object pointer -> exact matrix of a plain instance
        self.world_parts_stored = False  # the world came back stored, with its parts (a sun_sky's sun)
        self.sphere_lights: set = set()  # pointers of lights exported as emitting spheres (objects)

    # --- render, camera, world -------------------------------------------------
    def render(self):
        from ..core.formulas import cycles
        p, br = self.bscene.pbr_bridge, self.bscene.render
        stored = loads(p.canonical_json)
        b_fp, p_fp = st.split(p.fingerprint)
        if stored is not None and b_fp == st.render_hash(self.bscene) and p_fp == st.props_hash(p):
            self.s.render = stored
            return
        r = stored if stored is not None else cs.RenderSettings()
        if stored is None or b_fp != st.render_hash(self.bscene):
            pct = br.resolution_percentage / 100.0
            r.width, r.height = int(br.resolution_x * pct), int(br.resolution_y * pct)
            if br.engine == "CYCLES" or stored is None:
                cyc = self.bscene.cycles
                r.spp = int(cyc.samples)
                r.max_depth = cycles.bounces_to_max_depth(cyc.max_bounces)
                ftype, width = cyc.pixel_filter_type, float(cyc.filter_width)
                # Cycles' own default filter stands for "unset" (each target's default) unless a
                # filter was imported; a filter the user chose in Cycles is exported as such
                shown = cycles.CYCLES_DEFAULT_FILTER if not r.filter or r.filter == "none" else \
                    cycles.pixel_filter_to_cycles(r.filter, r.filter_params)[:2]
                untouched = shown[0] == ftype and abs(shown[1] - width) <= 1e-5 * max(1.0, width)
                if not untouched:
                    r.filter, r.filter_params = cycles.cycles_to_pixel_filter(ftype, width)
        if stored is None or p_fp != st.props_hash(p):
            r.integrator = (p.integrator_other if p.integrator == "other" else
                            "" if p.integrator == "NONE" else p.integrator) or r.integrator or "path"
            if p.has_max_depth:
                r.max_depth = p.max_depth
            if p.has_rr_depth:
                r.rr_depth = p.rr_depth
            if p.has_spp:
                r.spp = p.spp
            r.sampler, r.filter = p.sampler or r.sampler, p.filter or r.filter
            r.output = p.output or r.output
        self.s.render = r

    def camera(self):
        ob = self.bscene.camera
        if ob is None or ob.type != "CAMERA":
            return
        from . import blender_camera
        self.s.camera = blender_camera.camera(ob, self.bscene, self.report)

    def world(self):
        w = self.bscene.world
        if w is None:
            return
        p = w.pbr_bridge
        stored = loads(p.canonical_json)
        if stored is not None and p.fingerprint == st.fingerprint(st.node_tree_hash(w.node_tree), p):
            self.s.world = stored
            self.world_parts_stored = True     # e.g. a sun_sky's sun light: inside the stored world
            return
        if stored is not None and st.split(p.fingerprint)[0] == st.node_tree_hash(w.node_tree):
            # only the typed properties were edited (Properties editor): they are the world now
            self.s.world = blender_world.world_from_props(stored, p)
            self.world_parts_stored = self.s.world.kind == stored.kind
            return
        self.s.world = blender_world.world(w, self.report)

    def unique_name(self, name, fallback, order=-1):
        """``name`` as stored (sources may repeat names); but a datablock the user duplicated
        carries its original's record (same name and import order): it gets its Blender name."""
        key = (self.context, name, order)
        if order < 0 or key not in self.seen:
            self.seen.add(key)
            return name
        return fallback

    # --- meshes and objects ----------------------------------------------------
    def mesh(self, me, ob):
        """Canonical mesh name for Blender mesh ``me`` (created on first use)."""
        if me.name in self.mesh_names:
            return self.mesh_names[me.name]
        from . import blender_mesh
        m, order = blender_mesh.mesh(me, ob, self.report)
        name = self.s.add_mesh(m)
        self.mesh_names[me.name] = name
        self.mesh_order[name] = order
        return name

    def group(self, coll):
        if coll.name in self.group_names:
            return self.group_names[coll.name]
        gname = coll.get("pbr_bridge_group") or coll.name
        self.group_names[coll.name] = gname
        g = cs.InstanceGroup(gname)
        self.s.instance_groups[gname] = g
        obs = sorted(_all_objects(coll), key=_order_key)
        self.prepare_plain(obs)
        outer, self.context = self.context, "group:" + gname
        for ob in obs:
            g.objects.extend(self.objects_of(ob))
        self.context = outer
        return gname

    def plain_instance(self, ob, stored64):
        """A plain instance the builder made in bulk (``importers.blender_instances``): its name,
        its float64 matrix while ``matrix_world`` is unchanged, the rest from Blender."""
        p = ob.pbr_bridge
        coll = ob.instance_collection
        gname = self.group(coll)
        m = self.plain_exact.pop(ob.as_pointer(), None)
        if m is None:
            m = self.exact_plain_matrices([ob], [memoryview(stored64).tobytes()])[0]
        if coll.name not in self.offsets:
            off = -np.asarray(coll.instance_offset, np.float64)
            t = None
            if np.any(off):
                t = np.eye(4)
                t[:3, 3] = off
            self.offsets[coll.name] = t
        t = self.offsets[coll.name]
        if t is not None:
            m = m @ t
        name = self.unique_name(p.canonical_name or ob.name, ob.name, p.order)
        return [cs.Object(name, m, interior_medium=p.interior_medium, exterior_medium=p.exterior_medium,
                          instance_of=gname)]

    def exact_plain_matrices(self, obs, stored: list) -> np.ndarray:
        """The float64 matrices of plain instances ``obs`` (their stored bytes), each while
        Blender's matrix_world is still the one the importer left; else Blender's. In bulk."""
        m = np.frombuffer(b"".join(stored), np.float64).reshape(-1, 4, 4)
        cur = np.array([self.matrices.get(ob) for ob in obs], np.float32).reshape(-1, 4, 4)
        same = (m.astype(np.float32) == cur).reshape(-1, 16).all(axis=1)
        hashed = [k for k in np.flatnonzero(~same).tolist() if obs[k].pbr_bridge.matrix_hash]
        for k, h in zip(hashed, st.matrix_hashes(cur[hashed])):
            same[k] = h == obs[k].pbr_bridge.matrix_hash
        return np.where(same[:, None, None], m, cur.astype(np.float64))

    def prepare_plain(self, obs):
        """Exact matrices of every plain instance among ``obs``, computed together."""
        plain, stored = [], []
        for ob in obs:
            v = _plain_matrix64(ob)
            if v is not None:
                plain.append(ob)
                stored.append(memoryview(v).tobytes())
        if plain:
            ms = self.exact_plain_matrices(plain, stored)
            self.plain_exact.update(zip((ob.as_pointer() for ob in plain), ms))

    def objects_of(self, ob) -> list:
        """Canonical objects for Blender object ``ob`` (several for multi-material meshes)."""
        p = ob.pbr_bridge
        stored64 = _plain_matrix64(ob)
        if stored64 is not None:
            return self.plain_instance(ob, stored64)
        stored = loads(p.canonical_json) if p.canonical_json else None
        if not isinstance(stored, cs.Object):
            stored = None
        if ob.type == "EMPTY":
            if stored is not None and stored.shape is not None and not stored.instance_of:
                stored.matrix = exact_matrix(stored.matrix, ob.matrix_world, p.matrix_hash)
                return [stored]          # a shape Blender cannot display (curves), kept exactly
            if ob.instance_type != "COLLECTION" or ob.instance_collection is None:
                return []
            coll = ob.instance_collection
            gname = self.group(coll)
            mw = ob.matrix_world
            off = np.eye(4)
            off[:3, 3] = -np.asarray(coll.instance_offset)
            m = exact_matrix(stored.matrix if stored else None, mw, p.matrix_hash)
            if np.any(off[:3, 3]):
                m = m @ off
            o = stored or cs.Object(ob.name, m)
            if stored is not None:
                o.name = self.unique_name(o.name, ob.name, p.order)
            o.matrix, o.instance_of = m, gname
            return [o]
        if ob.type == "LIGHT":
            return self._sphere_emitter(ob)
        if ob.type not in ("MESH", "CURVE", "SURFACE", "META", "FONT"):
            return []
        return self._geometry(ob, stored)

    def _sphere_emitter(self, ob) -> list:
        """An emitting sphere the builder made a sphere light of (``blender_light.sphere_emitter``),
        in its place among the objects; [] for any other light (``lights`` exports it)."""
        if not ob.get(SPHERE_EMITTER_KEY):
            return []
        from . import blender_light
        o = blender_light.sphere_emitter(ob, self.report)
        if o is None:
            return []
        self.sphere_lights.add(ob.as_pointer())
        if ob.pbr_bridge.canonical_json:
            o.name = self.unique_name(o.name, ob.name, ob.pbr_bridge.order)
        return [o]

    def _geometry(self, ob, stored):
        p = ob.pbr_bridge
        me = ob.data if ob.type == "MESH" else None
        evaluated = None
        if me is None or any(md.show_render for md in ob.modifiers):
            evaluated = ob.evaluated_get(self.ctx.evaluated_depsgraph_get())
            me = evaluated.to_mesh()
            if ob.type != "MESH":
                self.report.warn("approximated-shape", f"{ob.type.lower()} {ob.name!r} exported as its mesh")
        matrix = exact_matrix(stored.matrix if stored else None, ob.matrix_world, p.matrix_hash)
        obj_same = stored is not None and st.split(p.fingerprint)[0] == st.object_hash(ob)
        mesh_same = (evaluated is None and bool(me.pbr_bridge.fingerprint) and
                     me.pbr_bridge.fingerprint == st.fingerprint(st.mesh_hash(me), me.pbr_bridge))
        slots = [s.material for s in ob.material_slots]
        try:
            if stored is not None and stored.shape is not None and mesh_same:
                shape = stored.shape                   # exact: analytic params, or the mesh as built
                if shape.kind not in ("mesh", "curve") and p.shape_kind == shape.kind and \
                        st.split(p.fingerprint)[1] != st.props_hash(p):
                    from ..ui.properties import get_params
                    shape = cs.Shape(shape.kind, get_params(p.shape_params), shape.mesh, p.flip_normals,
                                     shape.source)         # the exact parameters as the user edited them
                if shape.kind == "mesh" or shape.mesh:
                    shape = cs.Shape(shape.kind, dict(shape.params), self.mesh(me, ob) if shape.mesh else "",
                                     shape.flip_normals, shape.source)
                parts = [(shape, slots[0] if slots else None)]
            else:
                parts = self._mesh_parts(ob, me, slots, evaluated is None)
        finally:
            if evaluated is not None:
                evaluated.to_mesh_clear()
        out = []
        for i, (shape, bm) in enumerate(parts):
            name = (stored.name if stored else ob.name) + (f".{i:03d}" if i else "")
            if stored is not None and i == 0:
                name = self.unique_name(name, ob.name, p.order)
            o = cs.Object(name, matrix, shape)
            mat, emission, exact = self.shading.material(bm) if bm is not None else ("", None, True)
            o.material, o.emission = mat, emission
            if stored is not None and exact and len(parts) == 1 and (
                    bm is None or bm.pbr_bridge.emission_of):
                o.emission = stored.emission      # the emitter's material is as built: its emission too
                if bm is None and obj_same:
                    o.material = stored.material
            if stored is not None:
                o.motion_matrix, o.source = stored.motion_matrix, stored.source
            o.interior_medium, o.exterior_medium = p.interior_medium, p.exterior_medium
            if p.flip_normals and o.shape is not None:
                o.shape.flip_normals = True
            out.append(o)
        return out

    def _mesh_parts(self, ob, me, slots, own_data):
        """[(Shape, Blender material)], one per material actually used by the mesh's faces."""
        from . import blender_mesh
        if len(slots) <= 1:
            name = self.mesh(me, ob) if own_data else self.s.add_mesh(blender_mesh.mesh(me, ob, self.report)[0])
            return [(cs.Shape("mesh", mesh=name), slots[0] if slots else None)]
        parts = []
        for idx, sub in blender_mesh.split_by_material(me, ob, self.report):
            name = self.s.add_mesh(sub)
            parts.append((cs.Shape("mesh", mesh=name), slots[min(idx, len(slots) - 1)]))
        return parts

    def lights(self):
        from . import blender_light
        for ob in sorted(self._scene_objects("LIGHT"), key=_order_key):
            if ob.get("pbr_bridge_world_part") and self.world_parts_stored:
                continue
            if ob.as_pointer() in self.sphere_lights:      # exported among the objects
                continue
            kind, el = blender_light.light(ob, self.report)
            if ob.data.pbr_bridge.canonical_json:
                el.name = self.unique_name(el.name, ob.name, ob.data.pbr_bridge.order + (1 << 20))
            if kind == "light":
                self.s.lights.append(el)
            else:
                self.s.objects.append(el)

    def _scene_objects(self, typ=None):
        # the view layer's objects: excluded collections (e.g. instance sources) and objects
        # hidden from rendering are not part of the rendered scene
        vl = self.ctx.view_layer
        obs = vl.objects if vl is not None and vl.id_data == self.bscene else self.bscene.objects
        for ob in obs:
            if typ is not None and ob.type != typ:
                continue
            if ob.hide_render:
                continue
            if self.sel and not ob.select_get():
                continue
            yield ob

    def objects(self):
        obs = sorted((o for o in self._scene_objects() if o.type != "CAMERA" and
                      (o.type != "LIGHT" or o.get(SPHERE_EMITTER_KEY))), key=_order_key)
        self.prepare_plain(obs)
        for ob in obs:
            self.s.objects.extend(self.objects_of(ob))

    def finish(self):
        import bpy
        if not self.sel:   # every material and texture the importer made, used or not
            for bm in sorted(bpy.data.materials, key=lambda m: (m.pbr_bridge.order, m.name)):
                if bm.pbr_bridge.canonical_json and not bm.pbr_bridge.emission_of and bm.pbr_bridge.order >= 0:
                    self.shading.material(bm)
            for name in self.stored_textures:
                self.shading.texture_by_name(name)
        self.shading.finish()
        media = loads(self.bscene.pbr_bridge.media_json) or {}
        used = {o.interior_medium for o in self.s.objects} | {o.exterior_medium for o in self.s.objects}
        if self.s.camera is not None:
            used.add(self.s.camera.medium)
        self.s.media = {k: v for k, v in media.items() if not self.sel or k in used}
        self.s.passthrough = loads(self.bscene.pbr_bridge.passthrough_json) or []
        self.s.meshes = dict(sorted(self.s.meshes.items(),
                                    key=lambda kv: (self.mesh_order.get(kv[0], 1 << 30),)))


def _all_objects(coll) -> list:
    """``coll.all_objects`` (its objects and its children's, each once), without its cost:
    Blender's ``all_objects`` takes seconds on a collection of 25k objects."""
    out, seen, stack = [], set(), [coll]
    while stack:
        c = stack.pop()
        for ob in c.objects:
            key = ob.as_pointer()
            if key not in seen:
                seen.add(key)
                out.append(ob)
        stack.extend(reversed(c.children[:]))
    return out


class _Matrices:
    """matrix_world of every object, (4, 4) float32 row major, read with one foreach_get."""

    def __init__(self):
        self.index = None

    def get(self, ob) -> np.ndarray:
        if self.index is None:
            import bpy
            obs = bpy.data.objects
            buf = np.empty(len(obs) * 16, np.float32)
            obs.foreach_get("matrix_world", buf)
            self.rows = buf.reshape(-1, 4, 4).transpose(0, 2, 1)
            self.index = {o.as_pointer(): i for i, o in enumerate(obs)}
        i = self.index.get(ob.as_pointer())
        return self.rows[i] if i is not None else st.matrix_array(ob.matrix_world)


def _plain_matrix64(ob):
    """The stored 16 float64 numbers of a plain instance the builder made in bulk
    (``importers.blender_instances``), or None for any other object."""
    if ob.type != "EMPTY" or ob.instance_type != "COLLECTION" or ob.instance_collection is None:
        return None
    p = ob.pbr_bridge
    v = p.get(MATRIX_KEY) if not p.canonical_json else None
    return v if v is not None and len(v) == 16 else None


def _order_key(ob):
    o = ob.pbr_bridge.order
    if ob.type == "LIGHT" and not ob.get(SPHERE_EMITTER_KEY):
        o = ob.data.pbr_bridge.order
    return (0 if o >= 0 else 1, o, ob.name)


def walk(context, report, options: dict) -> cs.Scene:
    """The canonical Scene of ``context.scene``."""
    if context.view_layer is not None:
        context.view_layer.update()      # matrix_world of objects moved since the last evaluation
    w = Walker(context, report, options or {})
    w.render()
    w.camera()
    w.world()
    w.objects()
    w.lights()
    w.finish()
    return w.s
