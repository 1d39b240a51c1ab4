"""LuxRender 1.x shapes and volumes -> canonical objects, meshes and media.

Facts (LuxRender wiki "Scene file format", Shapes): ``trianglemesh`` (``indices``,
``P``, ``N``, ``uv``), ``mesh`` (``triindices``, ``quadindices``, ``P``, ``N``,
``uv``), ``plymesh`` (``filename``), ``stlmesh``, ``loopsubdiv`` (``nlevels`` -> canonical subdivision params,
``indices``, ``P``), sphere/disk/cylinder/cone/paraboloid/hyperboloid (pbrt's
parameters), ``nurbs``.  Volumes (``MakeNamedVolume name type``): clear
(absorption), homogeneous (sigma_a, sigma_s, g), heterogeneous (kept).
"""
from __future__ import annotations

import os

import numpy as np

from ...core import ply
from ...core.formulas import frames
from ...core.report import ConversionError
from ...core.scene import Light, Material, Medium, Mesh, Object, Shape
from . import stl
from . import values as V

DEFAULT_MATERIAL = "__luxrender_default"
GEOMETRY_KEYS = {"indices", "triindices", "quadindices", "P", "N", "uv", "st", "filename"}
ANALYTIC = {
    "sphere": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
    "disk": {"radius": "radius", "innerradius": "inner_radius", "height": "height", "phimax": "phimax"},
    "cylinder": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
    "cone": {"radius": "radius", "height": "height", "phimax": "phimax"},
    "paraboloid": {"radius": "radius", "zmin": "zmin", "zmax": "zmax", "phimax": "phimax"},
    "hyperboloid": {"p1": "p1", "p2": "p2", "phimax": "phimax"},
}


def _ints(p, name, loc):
    a = np.asarray(p.value, dtype=np.float64).ravel()
    if a.size and (not np.all(np.isfinite(a)) or np.any(a != np.round(a))):
        raise ConversionError(f"{name!r} must hold integers", loc)
    return a.astype(np.int64)


def _inline_mesh(name, prm, loc, report) -> Mesh:
    if "P" not in prm:
        raise ConversionError(f"mesh {name!r} has no \"point P\"", loc)
    pos = np.asarray(prm["P"].value, dtype=np.float64).ravel()
    if pos.size % 3:
        raise ConversionError(f"\"point P\" of {name!r} has {pos.size} numbers (not a multiple of 3)", loc)
    pos = pos.reshape(-1, 3)
    tri = _ints(prm["indices"], "indices", loc) if "indices" in prm else \
        (_ints(prm["triindices"], "triindices", loc) if "triindices" in prm else np.zeros(0, np.int64))
    quad = _ints(prm["quadindices"], "quadindices", loc) if "quadindices" in prm else np.zeros(0, np.int64)
    if tri.size % 3 or quad.size % 4:
        raise ConversionError(f"mesh {name!r}: triangle/quad index counts are not multiples of 3/4", loc)
    allidx = np.concatenate([tri, quad])
    if allidx.size and (allidx.min() < 0 or allidx.max() >= len(pos)):
        raise ConversionError(f"mesh {name!r}: vertex index out of range 0..{len(pos) - 1}", loc)
    sizes = None
    if quad.size:
        sizes = np.concatenate([np.full(tri.size // 3, 3), np.full(quad.size // 4, 4)]).astype(np.int64)
    m = Mesh(name, pos, allidx, sizes)
    if "N" in prm:
        n = np.asarray(prm["N"].value, dtype=np.float64).ravel()
        if n.size == pos.size:
            m.normals = n.reshape(-1, 3)
        else:
            report.warn("degenerate-geometry", f"mesh {name!r}: normals count differs from P; dropped", loc)
    uvk = "uv" if "uv" in prm else ("st" if "st" in prm else None)
    if uvk:
        uv = np.asarray(prm[uvk].value, dtype=np.float64).ravel()
        if uv.size == 2 * len(pos):
            m.uvs = uv.reshape(-1, 2)
        else:
            report.warn("degenerate-geometry", f"mesh {name!r}: uv count differs from P; dropped", loc)
    return m


def _unique(scene, base):
    name, i = base, 1
    while name in scene.meshes:
        i += 1
        name = f"{base}_{i}"
    return name


def make_object(st, stype, prm, state, scene, resolve, report):
    loc = st.location
    n = len(scene.objects) + sum(len(g.objects) for g in scene.instance_groups.values()) + 1
    oname = f"{stype}_{n}"
    shape_params = {}
    used = set(GEOMETRY_KEYS)
    if stype in ("trianglemesh", "mesh", "loopsubdiv"):
        mesh = _inline_mesh(_unique(scene, oname), prm, loc, report)
        scene.meshes[mesh.name] = mesh
        shape = Shape("mesh", mesh=mesh.name)
        if stype == "loopsubdiv":
            # LuxRender's loopsubdiv is pbrt's (nlevels default 3): the canonical subdivision,
            # written natively to pbrt/LuxRender, pre-subdivided elsewhere (core.shape_modifiers)
            shape.params = {"subdivision": "loop", "levels": float(V.number(prm, "nlevels", 3))}
            used.add("nlevels")
    elif stype == "stlmesh":
        written = V.string(prm, "filename")
        path = resolve(written)
        if path is None:
            raise ConversionError(f"STL file {written!r} not found (LuxRender resolves it from the main "
                                  ".lxs folder)", loc)
        mesh = stl.read_stl(path)
        mesh.name = _unique(scene, mesh.name)
        mesh.filename = ""     # not a PLY: writers write it anew
        scene.meshes[mesh.name] = mesh
        shape = Shape("mesh", mesh=mesh.name)
    elif stype == "plymesh":
        written = V.string(prm, "filename")
        path = resolve(written)
        if path is None:
            raise ConversionError(f"PLY file {written!r} not found (LuxRender resolves it from the main "
                                  ".lxs folder)", loc)
        # uchar colours / 255 raw, as ParseLXS's hitpointcolor renders them (LuxRender 1.x itself
        # not checked): tests/test_lux_vertex_colors.py
        mesh = ply.read_ply(path, int_srgb=False)
        mesh.name = _unique(scene, os.path.splitext(os.path.basename(path))[0])
        scene.meshes[mesh.name] = mesh
        shape = Shape("mesh", mesh=mesh.name)
    elif stype in ANALYTIC:
        for key, canon in ANALYTIC[stype].items():
            if key in prm:
                v = V.value(prm[key])
                shape_params[canon] = v
                used.add(key)
        shape = Shape(stype, shape_params)
    else:
        report.warn("unsupported-plugin", f"LuxRender shape {stype!r} kept as a pass-through record", loc)
        scene.passthrough.append(V.record(st, stype, prm))
        return None
    shape.flip_normals = state.reverse
    shape.source = V.record(st, stype, prm, used)
    emission = None
    if state.area is not None:
        ast, atype, aprm = state.area
        # LuxRender 1.x area lights normalise to "power" 100 W at "efficacy" 17 lm/W unless told
        # otherwise (pyluxcore's ParseLXS keeps the same defaults): facts of the scene, kept explicit
        lp = {k: V.number(aprm, k, d) for k, d in (("power", 100.0), ("efficacy", 17.0))}
        if lp["power"] <= 0 or lp["efficacy"] <= 0:     # no normalisation: L x gain is the radiance
            lp = {}
        if state.light_group:
            lp["light_group"] = state.light_group
        color = V.value(aprm["L"]) if "L" in aprm else (1.0, 1.0, 1.0)
        emission = Light(oname, "area", color, V.number(aprm, "gain", 1.0), params=lp,
                         source=V.record(ast, atype, aprm, {"L", "gain", "power", "efficacy"}))
    material = state.material
    if not material:        # LuxRender's default material is a matte of Kd 0.9: a fact of the scene
        material = DEFAULT_MATERIAL
        if material not in scene.materials:
            scene.materials[material] = Material(material, "diffuse", {"reflectance": (0.9, 0.9, 0.9)})
    obj = Object(oname, frames.object_to_blender(state.ctm, "luxrender"), shape, material, emission,
                 state.interior, state.exterior)
    if emission is not None:        # power/efficacy need the emitter's world area (lights.py)
        from . import lights
        lights.normalise_area_light(obj, scene, report)
    return obj


def make_volume(name, vtype, prm, st, scene, report):
    params = {}
    used = {"sigma_a", "sigma_s", "g", "absorption"}
    if vtype == "clear":
        kind = "homogeneous"
        if "absorption" in prm:
            params["sigma_a"] = V.value(prm["absorption"])
        params["sigma_s"] = 0.0
    elif vtype == "homogeneous":
        kind = "homogeneous"
        for k in ("sigma_a", "sigma_s", "g"):
            if k in prm:
                params[k] = V.value(prm[k])
    else:
        kind = "passthrough"
        used = set()
        report.warn("unsupported-plugin", f"LuxRender volume {vtype!r} ({name!r}) kept as a pass-through "
                    "record", st.location)
    scene.media[name] = Medium(name, kind, params, V.record(st, vtype, prm, used))
