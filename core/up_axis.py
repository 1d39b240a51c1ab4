"""A per-scene up axis for formats whose family convention is Z-up (LuxRender, LuxCore).

LuxRender 1.x and LuxCore have no up axis in their syntax: the world frame is whatever the
scene's author used.  Most scenes were exported from Blender (Z-up, the family convention in
``formulas.frames``), but hand-written ones follow pbrt's Y-up habit: LuxRender's
``small_test/26path.lxs`` has ``LookAt 0 0 -35  0 0 0  0 1 0``, its floor at y = -10 and its
area light at y = 9.9 facing -y.  Read with the identity basis such a scene lies on its side
in Blender.

Rule (:func:`detect_up_axis`): the scene is taken as Y-up when the camera's up vector is
nearer +Y than any other axis *and* the camera is not looking straight down -Z (a top view of
a Z-up scene has up +Y too: LuxRender's ``allmaterials.lxs`` camera at z = 29 looking -z, its
objects spread over the xy plane at z = 1.76, and the orthographic swatch sheets of
``material-examples.lxs``).  Checked on every LuxRender and LuxCore scene in ../shared/scenes:
only 26path.lxs and 26particlen.lxs are detected (tests/test_lux_up_axis.py).

A detected scene is turned upright by ONE rotation ``Y_UP_TO_Z_UP`` applied to the whole
canonical scene after reading (:func:`rotate_scene`), and ``RenderSettings.up_axis = "y"``
records it; the Lux writers apply the inverse (``Z_UP_TO_Y_UP``) to a shallow copy before
writing, so the written numbers are the source's (signed permutations: exact).  Renders do not
change: the camera, lights and environment turn with the geometry (a rigid motion of everything
the renderer sees).  Where the camera alone would mislead a later read (a Z-up scene whose camera
looks Y-up, or any Y-up scene), the Lux writers add the comment ``# up-axis: Z`` / ``Y``, which
the Lux readers obey before detecting (renderers ignore comments).  Other writers need nothing: the canonical scene is Blender's Z-up frame as
for every other format.
"""
from __future__ import annotations

import copy
import re

import numpy as np

from .formulas.frames import Y_UP_TO_Z_UP, Z_UP_TO_Y_UP

#: cos of the angle within which a view direction counts as "straight down -Z" (25.8 degrees)
_TOP_VIEW_COS = 0.9
#: |right . axis| below which a camera has no roll about that axis (sin 1.1 degrees)
_LEVEL = 0.02


def detect_up_axis(camera_matrix) -> str:
    """``"y"`` when a camera (canonical camera-to-world, Blender's camera convention: +X right,
    +Y up, looking down -Z, in the source's own world numbers) says its world is Y-up, else ``""``.

    Cameras are placed without roll about their world's up axis: their right vector ``r`` is
    perpendicular to it.  Y-up when ``|r_y| < 0.02`` and ``u_y > 0`` while ``|r_z| >= 0.02``
    (not level in a Z-up world).  When ``r`` is perpendicular to both (``r`` along x, the view
    in the yz plane, e.g. 26path's ``LookAt 0 0 -35 0 0 0 0 1 0``): Y-up when ``u_y > u_z``
    unless the camera looks straight down -Z (``d_z < -0.9``: the top view of a Z-up scene,
    whose image up is +Y too: allmaterials.lxs).  A steep camera of a Z-up scene (LuxRender's
    bumpmapping test: up (-0.27, 0.78, 0.56), right (0.94, 0.33, 0.003)) is level about Z only:
    Z-up.  A rolled camera: ``""`` (the family's Z-up).
    Domain: any 4x4; degenerate axes give ``""``.  Exact comparisons in float64."""
    if camera_matrix is None:
        return ""
    m = np.asarray(camera_matrix, dtype=np.float64)
    r, u, d = m[:3, 0], m[:3, 1], -m[:3, 2]
    n = [np.linalg.norm(v) for v in (r, u, d)]
    if min(n) == 0:
        return ""
    r, u, d = r / n[0], u / n[1], d / n[2]
    flat_y, flat_z = abs(r[1]) < _LEVEL, abs(r[2]) < _LEVEL
    if flat_y and flat_z:        # r along x: u and d in the yz plane
        return "y" if u[1] > u[2] and d[2] > -_TOP_VIEW_COS else ""
    if flat_y and u[1] > 0:
        return "y"
    return ""


def _left(r, m):
    return None if m is None else r @ np.asarray(m, dtype=np.float64)


def _vec(r, v):
    return tuple(float(x) for x in r[:3, :3] @ np.asarray(v, dtype=np.float64))


def _objects(objs, r):
    out = []
    for o in objs:
        o = copy.copy(o)
        if o.instance_of:
            # an instance maps the group's frame (already rotated) to the world: conjugate
            o.matrix = r @ np.asarray(o.matrix, dtype=np.float64) @ r.T
            if o.motion_matrix is not None:
                o.motion_matrix = r @ np.asarray(o.motion_matrix, dtype=np.float64) @ r.T
        else:
            o.matrix = _left(r, o.matrix)
            o.motion_matrix = _left(r, o.motion_matrix)
        if o.emission is not None and o.emission.matrix is not None:
            o.emission = copy.copy(o.emission)
            o.emission.matrix = _left(r, o.emission.matrix)
        out.append(o)
    return out


def rotate_scene(scene, r):
    """A shallow copy of ``scene`` with the rigid rotation ``r`` (4x4) applied on the left of
    every world-space quantity: object, light, camera and world matrices, instance transforms
    (conjugated), and the ``sun_direction`` of lights and world.  Meshes, materials and textures
    are shared, not copied (they live in local frames)."""
    r = np.asarray(r, dtype=np.float64)
    s = copy.copy(scene)
    s.objects = _objects(scene.objects, r)
    s.instance_groups = {}
    for name, g in scene.instance_groups.items():
        g = copy.copy(g)
        g.objects = _objects(g.objects, r)
        s.instance_groups[name] = g
    if scene.camera is not None:
        s.camera = copy.copy(scene.camera)
        s.camera.matrix = _left(r, scene.camera.matrix)
    lights = []
    for l in scene.lights:
        l = copy.copy(l)
        l.matrix = _left(r, l.matrix)
        if "sun_direction" in l.params:
            l.params = dict(l.params, sun_direction=_vec(r, l.params["sun_direction"]))
        lights.append(l)
    s.lights = lights
    if scene.world is not None:
        w = s.world = copy.copy(scene.world)
        w.matrix = _left(r, w.matrix)
        if "sun_direction" in w.params:
            w.params = dict(w.params, sun_direction=_vec(r, w.params["sun_direction"]))
    return s


#: The comment a Lux writer puts in the file when the camera alone would mislead the reader
#: (and for every Y-up scene): ``# up-axis: Y`` or ``# up-axis: Z``.  LuxRender and LuxCore
#: ignore comments; the Lux readers obey it before any detection.
MARKER = "# up-axis: {}"
_MARKER_RE = re.compile(r"^#\s*up-axis:\s*([YyZz])\s*$", re.M)


def declared_up_axis(paths) -> str:
    """``"y"``/``"z"`` from an ``# up-axis:`` comment in the first 8 KB of any of ``paths``,
    else ``""``."""
    for p in paths:
        try:
            with open(p, encoding="utf-8", errors="replace") as f:
                m = _MARKER_RE.search(f.read(8192))
        except OSError:
            continue
        if m:
            return m.group(1).lower()
    return ""


def make_upright(scene, declared: str = ""):
    """After a Lux read: turn a Y-up scene upright (returns the scene to use;
    ``scene.render.up_axis`` says what was done).  ``declared`` (from :func:`declared_up_axis`)
    wins over the camera's evidence.  Not a warning: nothing is approximated, only the frame
    Blender shows is chosen."""
    if declared == "z":
        return scene
    if declared != "y" and (scene.camera is None or detect_up_axis(scene.camera.matrix) != "y"):
        return scene
    s = rotate_scene(scene, Y_UP_TO_Z_UP)
    s.render = copy.copy(scene.render)
    s.render.up_axis = "y"
    return s


def for_writing(scene):
    """Before a Lux write: the scene in its source's world frame (undo :func:`make_upright`)."""
    if getattr(scene.render, "up_axis", "") != "y":
        return scene
    return rotate_scene(scene, Z_UP_TO_Y_UP)


def marker_for(scene, written) -> str:
    """The ``# up-axis:`` line a Lux writer writes (``scene``: the canonical scene; ``written``:
    :func:`for_writing`'s result), or ``""`` when the reader's detection already gives the
    right frame back (most scenes: their files stay as they were)."""
    if getattr(scene.render, "up_axis", "") == "y":
        return MARKER.format("Y")
    if written.camera is not None and detect_up_axis(written.camera.matrix) == "y":
        return MARKER.format("Z")
    return ""
