"""Canonical lights and world -> Blender lights and world node tree (units: formulas.cycles)."""
from __future__ import annotations

import math
import os

import numpy as np

from ..core import scene as cs
from ..core.formulas import cycles, lights as flights
from ..core.formulas import sky as skyf
from .shading_textures import value_rgb

QUANTITY = {"point": "intensity", "spot": "intensity", "goniometric": "intensity",
            "projection": "intensity", "area": "radiance", "distant": "irradiance", "sun": "irradiance"}
UNIT = {"intensity": "W/sr", "radiance": "W/(m^2 sr)", "irradiance": "W/m^2", "power": "W"}


def _split(rgb):
    """RGB quantity -> (colour with max 1, magnitude), so Blender's light colour stays a colour."""
    m = max(rgb) if max(rgb) > 0 else 0.0
    return (tuple(c / m for c in rgb) if m > 0 else (1.0, 1.0, 1.0)), m


def light_object(l: cs.Light, report):
    """A Blender light object for canonical light ``l`` (one light datablock per light)."""
    import bpy
    from .blender_builder import _matrix
    btype = {"point": "POINT", "goniometric": "POINT", "spot": "SPOT", "projection": "SPOT",
             "distant": "SUN", "sun": "SUN", "area": "AREA"}.get(l.kind, "POINT")
    data = bpy.data.lights.new(l.name or l.kind, btype)
    ob = bpy.data.objects.new(l.name or l.kind, data)
    ob.matrix_world = _matrix(l.matrix if l.matrix is not None else np.eye(4))
    if isinstance(l.color, cs.Blackbody):
        data.use_temperature = True
        data.temperature = l.color.temperature
        rgb = (l.color.scale,) * 3
        report.warn("approximated-light", f"light {l.name!r}: Blender normalises blackbody "
                    "colour by luminance, the formats to peak 1")
    else:
        rgb = value_rgb(l.color, report, "emission")
    color, mag = _split(tuple(c * l.scale for c in rgb))
    data.color = color
    if btype in ("POINT", "SPOT"):
        data.energy = flights.intensity_to_blender_point_watts(mag)
        data.shadow_soft_size = float(l.params.get("radius", 0.0))
        if l.kind in ("goniometric", "projection"):
            report.warn("approximated-light", f"{l.kind} light {l.name!r} shown as a "
                        f"{btype.lower()} light without its image")
    if btype == "SPOT":
        cone = float(l.params.get("cone_angle", l.params.get("fov", 60.0) / 2 if l.kind == "projection" else 30.0))
        delta = float(l.params.get("cone_delta_angle", 5.0 if l.kind == "spot" else 0.0))
        data.spot_size, data.spot_blend = flights.pbrt_cone_to_blender_spot(cone, delta)
    if btype == "SUN":
        data.energy = mag    # sun strength is the irradiance (formulas.lights)
        data.angle = math.radians(float(l.params.get("angle", 0.0)))
    if btype == "AREA":
        w = float(l.params.get("width", 2.0))
        h = float(l.params.get("height", w))
        data.shape = "RECTANGLE" if w != h else "SQUARE"
        data.size, data.size_y = w, h
        data.energy = flights.radiance_to_blender_area_watts(mag, cycles.area_light_area(data.shape, w, h))
        if l.params.get("two_sided"):
            report.warn("approximated-light", f"area light {l.name!r}: Blender area lights are one-sided")
    return ob


def light_props(p, l: cs.Light):
    from ..ui.properties import set_params
    p.kind = l.kind if l.kind in cs.LIGHT_KINDS else "point"
    p.quantity = QUANTITY.get(l.kind, "intensity")
    p.unit = UNIT[p.quantity]
    if isinstance(l.color, cs.Blackbody):
        p.color_type, p.temperature = "blackbody", l.color.temperature
    elif isinstance(l.color, cs.Spectrum):
        from ..core.serialize import dumps
        p.color_type, p.spectrum_json = "spectrum", dumps(l.color)
    elif isinstance(l.color, tuple) and len(l.color) == 3:
        p.color_type, p.color = "rgb", tuple(float(c) for c in l.color)
    elif isinstance(l.color, (int, float)):
        p.color_type, p.color = "rgb", (float(l.color),) * 3
    else:   # a texture (projector image...): the exact value is in canonical_json
        p.color_type, p.color = "rgb", (1.0, 1.0, 1.0)
    p.scale = l.scale
    set_params(p.params, l.params)


def mapping_for_env(m):
    """Mapping-node (rotation euler, scale) taking world directions into the equirect frame:
    ``A = M^-1`` (a reflection, det < 0, is a rotation times scale (-1, 1, 1)).  Returns also
    whether M had scale/shear, which Blender's mapping drops (the nearest rotation is kept)."""
    from mathutils import Matrix
    r = np.asarray(m, dtype=np.float64)[:3, :3]
    u, _, vt = np.linalg.svd(r)
    q = u @ vt                      # nearest orthogonal matrix (drops scale/shear)
    lossy = not np.allclose(r, q, atol=1e-9)
    a = q.T                         # inverse of an orthogonal matrix
    scale = (1.0, 1.0, 1.0)
    if np.linalg.det(a) < 0:
        a = a @ np.diag([-1.0, 1.0, 1.0])
        scale = (-1.0, 1.0, 1.0)
    return Matrix([list(row) for row in a]).to_euler("XYZ"), scale, lossy


def _array_image(name, arr):
    """A float Blender image from an (H, W, 3) array whose first row is the top."""
    import bpy
    h, w = arr.shape[:2]
    rgba = np.ones((h, w, 4), np.float32)
    rgba[..., :3] = arr[..., :3] if arr.ndim == 3 else arr[..., None]
    img = bpy.data.images.new(name, w, h, alpha=False, float_buffer=True)
    img.pixels.foreach_set(rgba[::-1].ravel())          # Blender's rows go bottom to top
    try:
        img.pack()                                       # kept in the .blend; exports use the source file
    except RuntimeError:
        pass
    return img


def env_image(wd: cs.World, report):
    """The environment image for Cycles: PFM read with numpy (Blender cannot), pbrt-v4's
    equal-area square resampled to lat-long (formulas.envmap); the source file is untouched."""
    import bpy
    from ..core.formulas import envmap
    fn = wd.filename
    if not fn or not os.path.isfile(fn):
        report.warn("missing-file", f"environment map {fn} not found")
        from .shading_textures import missing_image
        return missing_image(fn) if fn else None
    ext = os.path.splitext(fn)[1].lower()
    equal_area = str(wd.params.get("parameterization", "")).replace("-", "_") == "equal_area"
    try:
        if ext != ".pfm" and not equal_area:
            return bpy.data.images.load(fn, check_existing=True)
        if ext == ".pfm":
            arr = envmap.read_pfm(fn)
        else:
            tmp = bpy.data.images.load(fn)
            w, h = tmp.size
            px = np.empty(w * h * 4, np.float32)
            tmp.pixels.foreach_get(px)
            bpy.data.images.remove(tmp)
            arr = px.reshape(h, w, 4)[::-1, :, :3]
        if arr.ndim == 2:
            arr = arr[..., None].repeat(3, axis=2)
        if equal_area:
            arr = envmap.equal_area_to_latlong(arr, 2 * arr.shape[1], fmt="pbrt")
            report.warn("approximated-texture", f"equal-area environment map {os.path.basename(fn)} "
                        "resampled to lat-long for Blender (exports keep the source file)")
        img = _array_image(os.path.basename(fn), arr)
        img["pbr_bridge_source"] = fn        # the file an export refers to (Blender holds pixels only)
        return img
    except (RuntimeError, ValueError, OSError) as e:
        report.warn("missing-file", f"environment map {fn} unreadable: {e}")
        return None


def world_tree(w, wd: cs.World, report):
    import bpy
    nt = w.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputWorld")
    out.location = (300, 0)
    bg = nt.nodes.new("ShaderNodeBackground")
    nt.links.new(bg.outputs[0], out.inputs["Surface"])
    bg.inputs["Strength"].default_value = float(wd.scale)
    color = (1.0, 1.0, 1.0) if isinstance(wd.color, cs.TextureRef) else value_rgb(wd.color, report, "emission")
    if wd.kind == "envmap":
        env = nt.nodes.new("ShaderNodeTexEnvironment")
        env.location = (-300, 0)
        img = env_image(wd, report)
        env.image = img
        if wd.matrix is not None and not np.allclose(np.asarray(wd.matrix)[:3, :3], np.eye(3)):
            tc = nt.nodes.new("ShaderNodeTexCoord")
            tc.location = (-900, 0)
            mp = nt.nodes.new("ShaderNodeMapping")
            mp.location = (-600, 0)
            mp.vector_type = "POINT"
            eul, scale, lossy = mapping_for_env(wd.matrix)
            if lossy:
                report.warn("approximated-texture", "environment transform with scale/shear kept as a rotation")
            mp.inputs["Rotation"].default_value = eul
            mp.inputs["Scale"].default_value = scale
            nt.links.new(tc.outputs["Generated"], mp.inputs["Vector"])
            nt.links.new(mp.outputs["Vector"], env.inputs["Vector"])
        gamma = float(wd.params.get("gamma", 1.0))
        if gamma != 1.0:
            # LuxCore/LuxRender raise the image's values to its gamma (LuxCore's default 2.2 on an
            # infinite light): Cycles' Gamma node does exactly that
            gn = nt.nodes.new("ShaderNodeGamma")
            gn.location = (-150, 150)
            gn.inputs["Gamma"].default_value = gamma
            nt.links.new(env.outputs["Color"], gn.inputs["Color"])
            env_out = gn.outputs["Color"]
        else:
            env_out = env.outputs["Color"]
        if tuple(color) != (1.0, 1.0, 1.0):
            mix = nt.nodes.new("ShaderNodeMix")
            mix.data_type, mix.blend_type = "RGBA", "MULTIPLY"
            mix.inputs["Factor"].default_value = 1.0
            nt.links.new(env_out, mix.inputs[6])
            mix.inputs[7].default_value = (*color, 1.0)
            nt.links.new(mix.outputs[2], bg.inputs["Color"])
        else:
            nt.links.new(env_out, bg.inputs["Color"])
    elif wd.kind in ("sky", "sun_sky"):
        _preetham_sky(nt, bg, wd, color, report)
    else:
        bg.inputs["Color"].default_value = (*color, 1.0)


def _is_lux(element) -> bool:
    return element.source is not None and element.source.format.startswith("lux")


def _preetham_sky(nt, bg, wd: cs.World, color, report):
    """Cycles' own Preetham sky at the source's sun direction and turbidity, at the brightness of
    ``formulas.sky`` (the image the pbrt writer writes): strength = tint / CYCLES_PREETHAM_PER_CD."""
    p = wd.params
    sun, up, zenith = skyf.sun_and_zenith(p.get("sun_direction"), wd.matrix)
    turbidity = float(p.get("turbidity", 2.2))
    sky = nt.nodes.new("ShaderNodeTexSky")
    sky.location = (-300, 0)
    model = p.get("sky_type") or p.get("light_type") or wd.kind
    hosek = model == "sky2" and wd.source is not None and wd.source.format == "luxcore"
    sky.sky_type = "HOSEK_WILKIE" if hosek else "PREETHAM"
    sky.turbidity = min(max(turbidity, 1.0), 10.0)
    sky.sun_direction = tuple(sun)
    if hosek:       # LuxCore's sky2 is the Hosek-Wilkie model: Cycles' own, scaled as measured
        ga = p.get("ground_albedo", 0.0)        # LuxCore's default 0 (Cycles' is 0.3)
        sky.ground_albedo = min(max(float(np.mean(value_rgb(ga, report))), 0.0), 1.0)
        tint = np.asarray(color, dtype=np.float64) / cycles.CYCLES_HOSEK_PER_LUXCORE_SKY2
    else:
        tint = skyf.sky_tint(color, 1.0, turbidity, zenith, _is_lux(wd)) / skyf.CYCLES_PREETHAM_PER_CD
    rgb, mag = _split(tuple(float(c) for c in tint))
    bg.inputs["Strength"].default_value = float(wd.scale) * mag
    src = sky.outputs["Color"]
    if max(rgb) - min(rgb) > 1e-6:
        mix = nt.nodes.new("ShaderNodeMix")
        mix.data_type, mix.blend_type = "RGBA", "MULTIPLY"
        mix.inputs["Factor"].default_value = 1.0
        nt.links.new(src, mix.inputs[6])
        mix.inputs[7].default_value = (*rgb, 1.0)
        src = mix.outputs[2]
    nt.links.new(src, bg.inputs["Color"])
    if hosek:
        what, how = "Hosek-Wilkie", "LuxCore's scale measured against it (per direction within ~12%)"
    else:
        what = "Preetham"
        how = "LuxCore sky2's measured irradiance" if _is_lux(wd) else "the Preetham model's cd/m^2 (units not converted)"
    report.warn("approximated-light", f"{model} sky shown with Cycles' {what} sky (T={turbidity:g}) at {how}"
                + ("" if np.allclose(up, (0, 0, 1)) else "; its tilted zenith shown as +Z"))


def world_sun_object(wd: cs.World, report):
    """A sun_sky world's sun as a Blender Sun light (Cycles' Preetham sky has no sun), marked as
    part of the world so that the walker does not export it twice; None for other worlds."""
    if wd.kind != "sun_sky":
        return None
    import bpy
    p = wd.params
    sun, _, zenith = skyf.sun_and_zenith(p.get("sun_direction"), wd.matrix)
    turbidity = float(p.get("sun_turbidity", p.get("turbidity", 2.2)))
    color = value_rgb(p.get("sun_color", (1.0, 1.0, 1.0)), report, "emission")
    e = skyf.sun_irradiance(color, float(wd.scale) * float(p.get("sun_gain", 1.0)), turbidity, zenith)
    rgb, mag = _split(tuple(float(c) for c in e))
    data = bpy.data.lights.new("Sun (world)", "SUN")
    data.color, data.energy = rgb, mag       # sun strength is the irradiance (formulas.lights)
    data.angle = math.radians(0.53 * float(p.get("relsize", 1.0)))    # the sun's angular diameter
    ob = bpy.data.objects.new("Sun (world)", data)
    z = sun
    x = np.cross((0.0, 0.0, 1.0) if abs(z[2]) < 0.999 else (1.0, 0.0, 0.0), z)
    x /= np.linalg.norm(x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2] = x, np.cross(z, x), z      # a Blender sun shines along its -Z
    from .blender_builder import _matrix
    ob.matrix_world = _matrix(m)
    ob["pbr_bridge_world_part"] = "sun"
    report.warn("approximated-light", "sun of the sun_sky world shown as a Blender Sun light with LuxCore's "
                f"measured irradiance (T={turbidity:g}, zenith {zenith:.1f} deg)")
    return ob



# --- emitting spheres as Cycles sphere lights (helper blender-lights, session 4) -----------------

#: Object property marking a Blender light that stands for a canonical emitting sphere (the
#: walker gives the canonical Object back, among the objects, in its import order).
SPHERE_EMITTER_KEY = "pbr_bridge_sphere_emitter"


def _full_sphere(params) -> bool:
    r = float(params.get("radius", 1.0))
    zmin, zmax = params.get("zmin"), params.get("zmax")
    return (zmin is None or float(zmin) <= -r) and (zmax is None or float(zmax) >= r) and \
        float(params.get("phimax", 360.0)) >= 360.0


def sphere_light_frame(o: cs.Object):
    """(world radius, rigid 4x4 matrix) when canonical object ``o`` is an emitting full sphere
    a Cycles sphere light renders (a uniform constant emitter facing out, a similarity transform
    without reflection, no motion); else None (it stays an emitting mesh).

    Why: Cycles samples a tessellated sphere's emission triangle by triangle, a sphere light
    as one analytic solid angle: veach-mis's three spheres (3968 triangles) rendered 28.5 dB
    as meshes, 30.5-31.4 dB as sphere lights at the same spp."""
    sh, em = o.shape, o.emission
    if em is None or sh is None or sh.kind != "sphere" or sh.mesh or sh.flip_normals or o.instance_of:
        return None
    if o.motion_matrix is not None or isinstance(em.color, cs.TextureRef) or not _full_sphere(sh.params):
        return None
    if not (isinstance(em.color, (int, float, cs.Blackbody, cs.Spectrum)) or
            (isinstance(em.color, tuple) and len(em.color) == 3)):
        return None
    m = np.asarray(o.matrix, dtype=np.float64)
    if not np.allclose(m[3], (0.0, 0.0, 0.0, 1.0)):
        return None
    a = m[:3, :3]
    sv = np.linalg.svd(a, compute_uv=False)
    if sv[0] <= 0 or sv[-1] < sv[0] * (1 - 1e-6) or np.linalg.det(a) <= 0:
        return None         # an ellipsoid, or a mirrored sphere (its orientation is the reader's)
    s = float(np.cbrt(np.linalg.det(a)))
    rigid = np.eye(4)
    rigid[:3, :3] = a / s
    rigid[:3, 3] = m[:3, 3]
    return s * float(sh.params.get("radius", 1.0)), rigid


def _black(scene: cs.Scene, name: str, depth: int = 0) -> bool:
    """Material ``name`` reflects nothing (a diffuse of reflectance 0, possibly two-sided)."""
    m = scene.materials.get(name)
    if m is None or depth > 4:
        return False
    if m.kind == "two_sided" and m.children:
        return all(_black(scene, c, depth + 1) for c in m.children)
    col = m.params.get("reflectance")
    return m.kind == "diffuse" and isinstance(col, (int, float, tuple)) and \
        not any(float(c) for c in (col if isinstance(col, tuple) else (col,)))


def sphere_light_object(o: cs.Object, radius: float, rigid, scene: cs.Scene, report):
    """A Blender point light of radius ``radius`` with ``use_soft_falloff`` off: a sphere of
    uniform radiance ``L``, power ``formulas.cycles.sphere_radiance_to_point_watts`` (measured
    in tests/test_blender_sphere_lights.py), visible to camera rays as the source's sphere is
    (Blender makes lights invisible to the camera by default)."""
    import bpy
    from .blender_builder import _matrix
    em = o.emission
    data = bpy.data.lights.new(o.name or "sphere", "POINT")
    ob = bpy.data.objects.new(o.name or "sphere", data)
    ob.matrix_world = _matrix(rigid)
    if isinstance(em.color, cs.Blackbody):
        data.use_temperature = True
        data.temperature = em.color.temperature
        rgb = (em.color.scale,) * 3
        report.warn("approximated-light", f"{o.name}: blackbody emission normalised by Blender, not to peak 1")
    else:
        rgb = value_rgb(em.color, report, "emission")
    color, mag = _split(tuple(c * em.scale for c in rgb))
    data.color = color
    data.energy = cycles.sphere_radiance_to_point_watts(mag, radius)
    data.shadow_soft_size = radius
    data.use_soft_falloff = False
    ob.visible_camera = True
    ob[SPHERE_EMITTER_KEY] = True
    ob[SPHERE_DATA_KEY] = sphere_light_data_hash(ob)
    light_props(data.pbr_bridge, em)
    # measured (Cycles 5.0.1): a sphere light is added to what lies behind it and casts no shadow
    report.warn("approximated-light", f"emitting sphere {o.name!r} shown as a Cycles sphere light: it "
                "occludes nothing (what lies behind it shows through; other lights pass it)")
    if o.material and not _black(scene, o.material):
        report.warn("approximated-material", f"emitting sphere {o.name!r}: its surface BSDF "
                    f"{o.material!r} not shown (a Cycles light only emits)")
    return ob


def sphere_light_hash(ob, mw=None) -> str:
    """The Blender part of a sphere light's fingerprint: the light's own hash plus its falloff
    (soft falloff on is no longer a uniform sphere)."""
    from .blender_state import light_hash
    return f"{light_hash(ob, mw)}{'s' if ob.data.use_soft_falloff else ''}"


#: Object property: the sphere light's own settings as built (``sphere_light_data_hash``), so that
#: a moved light keeps its exact emission.
SPHERE_DATA_KEY = "pbr_bridge_sphere_data"


def sphere_light_data_hash(ob) -> str:
    """The sphere light's settings without its placement (colour, power, radius, falloff...)."""
    return sphere_light_hash(ob, np.eye(4, dtype=np.float32))
