"""LuxCore procedural textures and bump in the Blender view: fbm as Cycles' Perlin noise with the
source's octaves, omega, frequencies (1.99) and mapping, and LuxCore's bump as finite differences
at its world sampling distance (the Bump node kept, muted, for the walker)."""
import numpy as np

from pbr_bridge.core import pipeline
from tests.conftest import scene_path

BUMP = ("luxcore", "scenes", "bump", "bump-proc.cfg")


def _nodes(bpy, mat, idname):
    return [n for n in bpy.data.materials[mat].node_tree.nodes if n.bl_idname == idname]


def test_fbm_noise_settings_and_mapping(blender):
    pipeline.import_file(scene_path(*BUMP))
    noises = _nodes(blender, "mat_red", "ShaderNodeTexNoise")
    assert noises and all(n.inputs["Detail"].default_value == 7.0 and not n.normalize for n in noises)
    assert all(abs(n.inputs["Lacunarity"].default_value - 1.99) < 1e-6 for n in noises)
    # globalmapping3d transformation: 20 p + 40 on each axis
    dots = _nodes(blender, "mat_red", "ShaderNodeVectorMath")
    rows = {tuple(round(c, 6) for c in d.inputs[1].default_value) for d in dots if d.operation == "DOT_PRODUCT"}
    assert {(20.0, 0.0, 0.0), (0.0, 20.0, 0.0), (0.0, 0.0, 20.0)} <= rows
    bump = _nodes(blender, "mat_red", "ShaderNodeBump")
    assert len(bump) == 1 and bump[0].mute and bump[0].inputs["Height"].is_linked
    # base + three offsets of 0.001 (LuxCore's default bumpsamplingdistance)
    assert len(noises) == 4 + 1     # + the muted Bump node's own height (kept for the walker)


def test_bump_darkens_as_luxcore_does(blender, tmp_path):
    """LuxCore: the scene with its bump removed is 1.92x as bright (explanations.py, measured);
    here the bumped render must be clearly darker than the same scene unbumped."""
    pipeline.import_file(scene_path(*BUMP))
    sc = blender.context.scene
    sc.cycles.device, sc.cycles.samples, sc.cycles.use_denoising = "CPU", 16, False
    sc.render.resolution_x, sc.render.resolution_y, sc.render.resolution_percentage = 32, 24, 100
    sc.render.image_settings.file_format = "OPEN_EXR"

    def render(name):
        sc.render.filepath = str(tmp_path / name)
        blender.ops.render.render(write_still=True)
        img = blender.data.images.load(str(tmp_path / name))
        px = np.array(img.pixels[:], dtype=np.float32).reshape(24, 32, 4)[..., :3]
        blender.data.images.remove(img)
        return px
    bumped = render("bumped.exr")
    for m in ("mat_red", "mat_white"):
        nt = blender.data.materials[m].node_tree
        b = _nodes(blender, m, "ShaderNodeBump")[0]
        for link in list(b.inputs["Normal"].links):
            nt.links.remove(link)
    flat = render("flat.exr")
    ratio = bumped.mean() / flat.mean()
    assert 0.35 < ratio < 0.75, ratio
