"""A thin dielectric's tints reach Cycles: the Transparent lobe carries specular_transmittance and the
Glossy lobe specular_reflectance (LuxCore archglass kt / kr; luxcore simple-mat's blue cube)."""
from pbr_bridge.core import scene as cs
from pbr_bridge.core.report import Report
from pbr_bridge.importers.shading import build_material_tree


def test_thin_dielectric_tints(blender):
    s = cs.Scene(source_path="/tmp/x.cfg", source_format="luxcore")
    s.materials["aglass"] = cs.Material("aglass", "thin_dielectric", {
        "int_ior": 1.5, "ext_ior": 1.0, "specular_reflectance": (0.25, 0.25, 0.25),
        "specular_transmittance": (0.0, 0.0, 0.8)})
    bm = blender.data.materials.new("aglass")
    build_material_tree(bm, s, "aglass", Report(), {})
    nodes = {n.bl_idname: n for n in bm.node_tree.nodes}
    assert tuple(round(c, 6) for c in nodes["ShaderNodeBsdfTransparent"].inputs["Color"].default_value[:3]) == (0.0, 0.0, 0.8)
    assert tuple(round(c, 6) for c in nodes.get("ShaderNodeBsdfGlossy", nodes.get("ShaderNodeBsdfAnisotropic")).inputs["Color"].default_value[:3]) == (0.25,) * 3
