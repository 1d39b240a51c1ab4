"""Test set-up: the add-on as package ``pbr_bridge``, HOME isolated, an empty scene per test."""
import os
import sys
import tempfile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = os.path.join(os.path.dirname(ROOT), "shared", "scenes")

_home = tempfile.mkdtemp(prefix="pbr_bridge_home_")
os.environ["HOME"] = _home
os.environ["BLENDER_USER_CONFIG"] = os.path.join(_home, "config")
os.environ["BLENDER_USER_SCRIPTS"] = os.path.join(_home, "scripts")
sys.path.insert(0, ROOT)
import _loader  # noqa: E402

_loader.load()


def scene_path(*parts):
    """A path under ../shared/scenes; skips the test (with the reason) when that folder is absent."""
    if not os.path.isdir(SCENES):
        pytest.skip(f"third-party scenes folder {SCENES} is absent")
    return os.path.join(SCENES, *parts)


@pytest.fixture
def blender():
    """A factory-empty Blender scene with the add-on registered; yields ``bpy``."""
    import bpy
    bpy.ops.wm.read_factory_settings(use_empty=True)
    from pbr_bridge import blender_register
    blender_register.ensure_registered()
    yield bpy


def quad_ply(half: float = 1.0, plane: str = "xy") -> str:
    """ASCII PLY text of a square of side 2 * ``half`` centred at the origin in ``plane`` ("xy":
    normal +Z; "xz": normal -Y, facing a camera on -Y), as two triangles: the test scenes' card."""
    h = f"{half:g}"
    corners = [(f"-{h}", f"-{h}"), (h, f"-{h}"), (h, h), (f"-{h}", h)]
    rows = [f"{a} {b} 0" if plane == "xy" else f"{a} 0 {b}" for a, b in corners]
    return ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
            "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
            + "\n".join(rows) + "\n3 0 1 2\n3 0 2 3\n")


#: the RGBA texel of the channel test card (formulas.textures.select_image_channel)
CHANNEL_CARD_RGBA = (255, 64, 128, 128)


def luxcore_channel_card(folder, channel: str):
    """A LuxCore scene (16 px) of a matte card whose kd is one ``channel`` of an 8x8 RGBA PNG of
    CHANNEL_CARD_RGBA at gamma 2.2, under a constant white light: it renders kd.  Returns the
    .cfg path and the image (uint8)."""
    import numpy as np
    from pbr_bridge.core import png
    img = np.zeros((8, 8, 4), np.uint8)
    img[...] = CHANNEL_CARD_RGBA
    png.write_png(os.path.join(folder, "a.png"), img)
    with open(os.path.join(folder, "q.ply"), "w") as f:
        f.write(quad_ply(5, "xz"))
    with open(os.path.join(folder, "s.scn"), "w") as f:
        f.write("scene.camera.lookat = 0 -3 0 0 0 0\nscene.camera.up = 0 0 1\n"
                "scene.textures.t.type = imagemap\nscene.textures.t.file = a.png\n"
                f"scene.textures.t.channel = {channel}\nscene.textures.t.gamma = 2.2\n"
                "scene.materials.m.type = matte\nscene.materials.m.kd = t\n"
                "scene.objects.q.ply = q.ply\nscene.objects.q.material = m\n"
                "scene.lights.c.type = constantinfinite\nscene.lights.c.color = 1 1 1\n")
    cfg = os.path.join(folder, "s.cfg")
    with open(cfg, "w") as f:
        f.write("film.width = 16\nfilm.height = 16\nscene.file = s.scn\npath.maxdepth = 2\n")
    return cfg, img
