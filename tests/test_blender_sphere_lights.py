"""An emitting analytic sphere is a Cycles sphere light (point light of radius r, soft falloff
off, visible to the camera) of the source's radiance, and the walker gives the canonical
emitting sphere back (exact while untouched, derived after edits)."""
import math

import numpy as np
import pytest

from conftest import scene_path
from pbr_bridge.core import scene as cs
from pbr_bridge.core.formulas import cycles

L_RGB = (3.0, 2.0, 1.0)
L_SCALE = 2.0                 # radiance (6, 4, 2)
R_LOCAL, SCALE, HEIGHT = 0.25, 2.0, 3.0     # world radius 0.5, centre 3 above the floor
RHO = 0.5


def _scene():
    s = cs.Scene(source_path="/tmp/spheres.xml", source_format="mitsuba-3")
    s.render = cs.RenderSettings(width=32, height=32, spp=64, max_depth=2, integrator="path")
    cam = np.eye(4)
    cam[2, 3] = 10.0          # looking down -Z at the floor
    s.camera = cs.Camera(matrix=cam, fov=20.0, fov_axis="x")
    s.materials["white"] = cs.Material("white", "diffuse", {"reflectance": (RHO,) * 3})
    s.materials["black"] = cs.Material("black", "two_sided", children=["black.inner"])
    s.materials["black.inner"] = cs.Material("black.inner", "diffuse", {"reflectance": (0.0, 0.0, 0.0)})
    m = np.diag([SCALE, SCALE, SCALE, 1.0])
    m[:3, :3] = m[:3, :3] @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    m[2, 3] = HEIGHT
    s.objects = [
        cs.Object("floor", np.diag([20.0, 20.0, 1.0, 1.0]), cs.Shape("rectangle"), "white"),
        cs.Object("ball", m, cs.Shape("sphere", {"radius": R_LOCAL}), "black",
                  emission=cs.Light("ball", "area", L_RGB, L_SCALE)),
        cs.Object("after", np.eye(4) @ np.diag([0.1, 0.1, 0.1, 1.0]), cs.Shape("cube"), "white"),
    ]
    return s


def _build(bpy, scene, **opts):
    from pbr_bridge.core.report import Report
    from pbr_bridge.importers import blender_builder
    r = Report()
    blender_builder.build(scene, bpy.context, r, opts)
    return r


def _walk(bpy):
    from pbr_bridge.core.report import Report
    from pbr_bridge.exporters import blender_walker
    r = Report()
    return blender_walker.walk(bpy.context, r, {}), r


def test_sphere_light_formula():
    p = cycles.sphere_radiance_to_point_watts(10.0, 0.5)
    assert p == pytest.approx(4 * math.pi ** 2 * 0.25 * 10.0, rel=1e-12)
    assert cycles.point_watts_to_sphere_radiance(p, 0.5) == pytest.approx(10.0, rel=1e-12)
    with pytest.raises(ValueError):
        cycles.sphere_radiance_to_point_watts(1.0, 0.0)


def test_sphere_light_renders_the_source_radiance(blender, tmp_path):
    """Seen directly the sphere shows L (plus the floor behind it: a Cycles light occludes
    nothing); the floor around it gets a Lambertian sphere's irradiance pi L r^2 h / d^3."""
    bpy = blender
    r = _build(bpy, _scene())
    ob = bpy.data.objects["ball"]
    assert ob.type == "LIGHT" and ob.data.type == "POINT" and not ob.data.use_soft_falloff
    assert ob.visible_camera
    assert ob.data.shadow_soft_size == pytest.approx(R_LOCAL * SCALE, rel=1e-6)
    assert any(w.code == "approximated-light" and "occludes nothing" in w.message for w in r.warnings)
    assert not any(w.code == "approximated-material" for w in r.warnings)     # its BSDF is black
    sc = bpy.context.scene
    sc.cycles.seed, sc.cycles.use_denoising, sc.cycles.use_adaptive_sampling = 0, False, False
    sc.render.filepath = str(tmp_path / "s.exr")
    sc.render.image_settings.file_format = "OPEN_EXR"
    bpy.ops.render.render(write_still=True)
    img = bpy.data.images.load(sc.render.filepath)
    a = np.array(img.pixels[:]).reshape(32, 32, 4)[::-1, :, :3]
    L = np.array(L_RGB) * L_SCALE
    rw = R_LOCAL * SCALE
    below = RHO * L * rw ** 2 / HEIGHT ** 2          # the floor right under the sphere
    centre = a[15:17, 15:17].reshape(-1, 3).mean(axis=0)
    assert centre == pytest.approx(L + below, rel=0.02)
    # the floor outside the sphere's disk, pixel by pixel against the analytic irradiance
    half = 10.0 * math.tan(math.radians(10.0))
    u = (np.arange(32) + 0.5) / 32 * 2 * half - half
    x, y = np.meshgrid(u, -u)
    d = np.sqrt(x ** 2 + y ** 2 + HEIGHT ** 2)
    pred = RHO * L[None, None, :] * rw ** 2 * HEIGHT / d[..., None] ** 3
    ring = np.hypot(*np.meshgrid(np.arange(32) - 15.5, np.arange(32) - 15.5)) > 9
    ratio = a[ring].sum(axis=0) / pred[ring].sum(axis=0)
    assert ratio == pytest.approx((1.0, 1.0, 1.0), rel=0.03)


def test_untouched_sphere_light_walks_back_exactly(blender, tmp_path):
    from pbr_bridge.core.serialize import equal
    bpy = blender
    src = _scene()
    _build(bpy, src)
    back, _ = _walk(bpy)
    assert [o.name for o in back.objects] == ["floor", "ball", "after"]     # in its place
    assert equal(back.objects[1], src.objects[1])
    assert back.lights == []
    path = str(tmp_path / "s.blend")                 # also after saving and reopening
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.open_mainfile(filepath=path)
    back, _ = _walk(bpy)
    assert equal(back.objects[1], src.objects[1])


def test_edited_sphere_light_is_derived(blender):
    bpy = blender
    src = _scene()
    _build(bpy, src)
    ob = bpy.data.objects["ball"]
    ob.location.x += 1.0                             # moved: the exact emission stays
    back, _ = _walk(bpy)
    ball = back.objects[1]
    assert ball.name == "ball" and ball.shape.kind == "sphere" and ball.material == "black"
    assert ball.emission == src.objects[1].emission
    assert ball.shape.params["radius"] == pytest.approx(R_LOCAL * SCALE, rel=1e-6)
    assert ball.matrix[:3, 3] == pytest.approx((1.0, 0.0, HEIGHT))
    assert abs(np.linalg.det(ball.matrix[:3, :3])) == pytest.approx(1.0, rel=1e-6)   # unscaled
    ob.data.energy *= 2.0                            # brighter: twice the radiance
    back, _ = _walk(bpy)
    e = back.objects[1].emission
    assert np.multiply(e.color, e.scale) == pytest.approx(2 * np.array(L_RGB) * L_SCALE, rel=1e-5)
    ob.data.use_soft_falloff = True                  # no longer a uniform sphere: a point light
    back, _ = _walk(bpy)
    assert [o.name for o in back.objects] == ["floor", "after"]
    assert [(l.name, l.kind) for l in back.lights] == [("ball", "point")]


def test_blender_sphere_light_exports_as_emitting_sphere(blender):
    bpy = blender
    la = bpy.data.lights.new("bulb", "POINT")
    la.energy, la.shadow_soft_size, la.use_soft_falloff = 100.0, 0.2, False
    ob = bpy.data.objects.new("bulb", la)
    bpy.context.scene.collection.objects.link(ob)
    soft = bpy.data.lights.new("soft", "POINT")
    soft.shadow_soft_size = 0.2                      # Blender's default soft falloff: a point light
    bpy.context.scene.collection.objects.link(bpy.data.objects.new("soft", soft))
    back, _ = _walk(bpy)
    (o,) = back.objects
    assert o.shape.kind == "sphere" and o.shape.params["radius"] == pytest.approx(0.2)
    assert o.emission.kind == "area"
    assert o.emission.scale * max(o.emission.color) == pytest.approx(100.0 / (4 * math.pi ** 2 * 0.04), rel=1e-5)
    assert [l.name for l in back.lights] == ["soft"]


@pytest.mark.parametrize("case", ["partial", "ellipsoid", "textured", "flipped"])
def test_other_spheres_stay_meshes(blender, case):
    bpy = blender
    s = _scene()
    ball = s.objects[1]
    if case == "partial":
        ball.shape.params["zmax"] = 0.1
    elif case == "ellipsoid":
        ball.matrix = ball.matrix @ np.diag([1.0, 1.0, 1.5, 1.0])
    elif case == "textured":
        s.textures["t"] = cs.Texture("t", "checkerboard", {"tex1": (1, 1, 1), "tex2": (0, 0, 0)})
        ball.emission.color = cs.TextureRef("t")
    else:
        ball.shape.flip_normals = True
    _build(bpy, s)
    assert bpy.data.objects["ball"].type == "MESH"
    assert bpy.data.objects["floor"].type == "MESH"


def test_reflecting_sphere_warns_and_option_keeps_mesh(blender):
    bpy = blender
    s = _scene()
    s.objects[1].material = "white"
    r = _build(bpy, s)
    assert bpy.data.objects["ball"].type == "LIGHT"
    assert any(w.code == "approximated-material" and "'white' not shown" in w.message for w in r.warnings)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    _build(bpy, _scene(), sphere_lights=False)
    assert bpy.data.objects["ball"].type == "MESH"


def test_veach_mis_round_trip_keeps_analytic_spheres(blender, tmp_path):
    """Mitsuba 3 -> Blender (sphere lights) -> Mitsuba 3: the same dump, three sphere emitters."""
    from pbr_bridge.core import pipeline
    from test_snapshots import blender_dump
    src = scene_path("veach-mis", "mitsuba3", "scene.xml")
    first = blender_dump(blender, src)
    lights = [o for o in blender.data.objects if o.type == "LIGHT"]
    assert len(lights) == 3 and all(o.data.type == "POINT" and o.visible_camera for o in lights)
    out = tmp_path / "scene.xml"
    pipeline.export_file(str(out), "mitsuba-3")
    text = out.read_text()
    assert text.count('type="sphere"') == 3
    second = blender_dump(blender, str(out))
    assert second == first
