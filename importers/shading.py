"""Canonical materials and textures -> Cycles node trees (stock nodes only).

Each canonical kind gets the closest stock node group; what is not exact is a
``approximated-material`` / ``approximated-texture`` warning (the exact values
stay in the material's typed properties and ``canonical_json``).

Kind -> nodes (Blender 5.0):
  diffuse -> Diffuse BSDF; dielectric / rough_dielectric -> Glass BSDF
  (IOR = int_ior / ext_ior, roughness = sqrt(alpha)); thin_dielectric -> Mix of
  Transparent and sharp Glossy by Fresnel; conductor -> Metallic BSDF with the
  physical-conductor Fresnel (per-channel eta, k), a grey specular_reflectance as
  a Mix with a black Diffuse (exact), a perfect reflector (preset none) as a
  Glossy BSDF of colour specular_reflectance (exact); coated_diffuse /
  coated_conductor -> Principled BSDF with a coat (a pbrt-v3 plastic / uber: Mix
  of a Diffuse and a k = 0 physical-conductor Metallic BSDF, core.material_forms;
  a coated_diffuse with a
  coloured coat tint: Schlick coat = Metallic F82, white edge tint, + Diffuse of
  the base x (1 - F0)); one-sided emitters sample their emitting side only;
  diffuse_transmission ->
  Diffuse + Translucent (Add Shader: R/pi + T/pi, exact); mix -> Mix Shader;
  mask -> Mix(Transparent, child) by opacity; bump -> Bump node on the child's
  normals; normal_map -> Normal Map node; two_sided -> Mix by Backfacing;
  principled -> Principled BSDF; interface -> Transparent BSDF.
"""
from __future__ import annotations

import math


from ..core import scene as cs
from ..core.formulas import cycles, roughness as fr
from ..core.material_forms import pbrt3_additive
from .shading_metals import MetalNodes, cs_float
from .shading_textures import X0, TextureNodes, value_float, value_rgb  # noqa: F401  (value_rgb: used by blender_lights)


class Graph(TextureNodes, MetalNodes):
    """Builds one material's node tree; textures are shared within the tree."""

    def __init__(self, nt, scene: cs.Scene, report, images: dict, mat_name: str):
        self.nt, self.scene, self.report, self.images = nt, scene, report, images
        self.mat_name = mat_name
        self.tex_cache: dict = {}
        self.point = None       # a world-position socket replacing the surface point (bump differences)
        self.col = 0

    def node(self, bl_idname, x=0, y=0, **props):
        n = self.nt.nodes.new(bl_idname)
        n.location = (x, y)
        for k, v in props.items():
            setattr(n, k, v)
        return n

    def link(self, out, inp):
        self.nt.links.new(out, inp)

    # --- BSDFs -----------------------------------------------------------
    def _roughness(self, p, key_u="alpha_u", key_v="alpha_v"):
        au, av = p.get(key_u), p.get(key_v, p.get(key_u))
        if isinstance(au, cs.TextureRef) or isinstance(av, cs.TextureRef):
            self.report.warn("approximated-material", f"{self.mat_name}: textured roughness shown constant")
            return 0.5
        if au is None:
            return 0.0
        au, av = float(au), float(av if av is not None else au)
        if au != av:
            self.report.warn("approximated-material", f"{self.mat_name}: anisotropic roughness shown isotropic")
        a = math.sqrt(au * av)
        if fr.alpha_exceeds_blender(a):
            self.report.warn("approximated-material", f"{self.mat_name}: alpha {a} above Blender's range")
        return min(float(fr.alpha_to_blender_roughness(a)), 1.0)

    def _distribution(self, p):
        return "BECKMANN" if p.get("distribution", "beckmann") == "beckmann" else "GGX"

    def _normal(self, n, normal):
        if normal is not None and "Normal" in n.inputs:
            self.link(normal, n.inputs["Normal"])

    def bsdf(self, name, x, y, normal=None, depth=0):
        """The shader output socket of canonical material ``name``."""
        mat = self.scene.materials.get(name)
        if mat is None or depth > 32:
            self.report.warn("approximated-material", f"material {name!r} missing; shown grey")
            n = self.node("ShaderNodeBsdfDiffuse", x, y)
            return n.outputs[0]
        k, p, ch = mat.kind, mat.params, mat.children
        ior = lambda: (cs_float(p.get("int_ior", 1.5046)) / cs_float(p.get("ext_ior", 1.000277)))
        if k == "diffuse":
            n = self.node("ShaderNodeBsdfDiffuse", x, y)
            self.set_input(n.inputs["Color"], p.get("reflectance", (0.5, 0.5, 0.5)), x, y)
        elif k in ("dielectric", "rough_dielectric"):
            n = self.node("ShaderNodeBsdfGlass", x, y, distribution="BECKMANN" if k == "dielectric"
                          else self._distribution(p))
            n.inputs["IOR"].default_value = ior()
            n.inputs["Roughness"].default_value = self._roughness(p) if k == "rough_dielectric" else 0.0
            if p.get("specular_transmittance", 1.0) != 1.0:
                self.set_input(n.inputs["Color"], p["specular_transmittance"], x, y)
        elif k == "thin_dielectric":
            self.report.warn("approximated-material", f"{name}: thin dielectric shown as transparent + glossy")
            n = self.node("ShaderNodeMixShader", x, y)
            fres = self.node("ShaderNodeFresnel", x - X0, y + 200)
            fres.inputs["IOR"].default_value = ior()
            t = self.node("ShaderNodeBsdfTransparent", x - X0, y)
            g = self.node("ShaderNodeBsdfGlossy", x - X0, y - 200)
            g.inputs["Roughness"].default_value = 0.0
            # the tints of the two lobes (LuxCore archglass kt / kr, Mitsuba's specular_*)
            self.set_input(t.inputs["Color"], p.get("specular_transmittance"), x - X0, y)
            self.set_input(g.inputs["Color"], p.get("specular_reflectance"), x - X0, y - 200)
            self._normal(g, normal)
            self.link(fres.outputs[0], n.inputs[0])
            self.link(t.outputs[0], n.inputs[1])
            self.link(g.outputs[0], n.inputs[2])
            return n.outputs[0]
        elif k == "conductor":
            return self.conductor(p, x, y, normal).outputs[0]
        elif k == "coated_diffuse" and pbrt3_additive(mat) is not None:
            return self.pbrt3_additive_mix(mat, x, y, normal)
        elif k == "coated_diffuse" and self._coloured_tint(p.get("specular_reflectance")):
            return self.schlick_coat(name, p, x, y, normal)
        elif k in ("coated_diffuse", "coated_conductor"):
            self.report.warn("approximated-material", f"{name}: {k} shown as Principled BSDF with a coat")
            n = self.node("ShaderNodeBsdfPrincipled", x, y)
            if k == "coated_diffuse":
                self.set_input(n.inputs["Base Color"], p.get("reflectance", (0.5, 0.5, 0.5)), x, y)
                n.inputs["Roughness"].default_value = 1.0
                n.inputs["Specular IOR Level"].default_value = 0.0
                n.inputs["Coat Roughness"].default_value = self._roughness(p)
                n.inputs["Coat IOR"].default_value = ior()
            else:
                n.inputs["Metallic"].default_value = 1.0
                n.inputs["Base Color"].default_value = (*self.metal_f0(p), 1.0)
                n.inputs["Roughness"].default_value = self._roughness(p)
                n.inputs["Coat IOR"].default_value = cs_float(p.get("int_ior", 1.5))
                n.inputs["Coat Roughness"].default_value = self._roughness(p, "coat_alpha", "coat_alpha")
            n.inputs["Coat Weight"].default_value = 1.0
        elif k == "diffuse_transmission":
            n = self.node("ShaderNodeAddShader", x, y)
            d = self.node("ShaderNodeBsdfDiffuse", x - X0, y)
            t = self.node("ShaderNodeBsdfTranslucent", x - X0, y - 200)
            self.set_input(d.inputs["Color"], p.get("reflectance", (0.25,) * 3), x - X0, y)
            self.set_input(t.inputs["Color"], p.get("transmittance", (0.25,) * 3), x - X0, y - 200)
            self._normal(d, normal)
            self._normal(t, normal)
            self.link(d.outputs[0], n.inputs[0])
            self.link(t.outputs[0], n.inputs[1])
            return n.outputs[0]
        elif k == "mix" and len(ch) >= 2:
            n = self.node("ShaderNodeMixShader", x, y)
            self.set_input(n.inputs[0], p.get("weight", 0.5), x - X0, y + 300)
            self.link(self.bsdf(ch[0], x - X0, y, normal, depth + 1), n.inputs[1])
            self.link(self.bsdf(ch[1], x - X0, y - 300, normal, depth + 1), n.inputs[2])
            return n.outputs[0]
        elif k == "mask" and ch:
            n = self.node("ShaderNodeMixShader", x, y)
            self.set_input(n.inputs[0], p.get("opacity", 1.0), x - X0, y + 300)
            t = self.node("ShaderNodeBsdfTransparent", x - X0, y)
            self.link(t.outputs[0], n.inputs[1])
            self.link(self.bsdf(ch[0], x - X0, y - 300, normal, depth + 1), n.inputs[2])
            return n.outputs[0]
        elif k == "bump" and ch:
            b = self.node("ShaderNodeBump", x - 2 * X0, y - 300)
            self.set_input(b.inputs["Height"], p.get("height"), x - 2 * X0, y - 300)
            b.inputs["Distance"].default_value = value_float(p.get("scale", 1.0), self.report)
            step = self.object_space_bump_step(mat, p.get("height"))
            if step is not None:
                # LuxCore's own bump: finite differences of the height at a fixed world distance.
                # The Bump node stays (muted: Cycles passes its Normal input through) so the
                # walker reads the canonical height and distance from it.
                normal = self.object_space_bump(p.get("height"), b.inputs["Distance"].default_value, step,
                                                normal, x - 4 * X0, y - 900)
                b.mute = True
            if normal is not None:
                self.link(normal, b.inputs["Normal"])
            return self.bsdf(ch[0], x, y, b.outputs[0], depth + 1)
        elif k == "normal_map" and ch:
            nm = self.node("ShaderNodeNormalMap", x - 2 * X0, y - 300)
            v = p.get("normal")
            if isinstance(v, cs.TextureRef):
                tex = self.scene.textures.get(v.name)
                if tex is not None and tex.kind == "image":
                    img = self.node("ShaderNodeTexImage", x - 3 * X0, y - 300)
                    img.image = self.image(tex.params.get("filename", ""), True)
                    self.link(img.outputs["Color"], nm.inputs["Color"])
            elif isinstance(v, str):  # pbrt-v4 "string normalmap" filename
                img = self.node("ShaderNodeTexImage", x - 3 * X0, y - 300)
                img.image = self.image(v, True)
                self.link(img.outputs["Color"], nm.inputs["Color"])
            return self.bsdf(ch[0], x, y, nm.outputs[0], depth + 1)
        elif k == "two_sided" and ch:
            if len(ch) == 1:
                return self.bsdf(ch[0], x, y, normal, depth + 1)
            n = self.node("ShaderNodeMixShader", x, y)
            geo = self.node("ShaderNodeNewGeometry", x - X0, y + 300)
            self.link(geo.outputs["Backfacing"], n.inputs[0])
            self.link(self.bsdf(ch[0], x - X0, y, normal, depth + 1), n.inputs[1])
            self.link(self.bsdf(ch[1], x - X0, y - 300, normal, depth + 1), n.inputs[2])
            return n.outputs[0]
        elif k == "principled":
            n = self.node("ShaderNodeBsdfPrincipled", x, y)
            for key, sock in (("base_color", "Base Color"), ("roughness", "Roughness"),
                              ("metallic", "Metallic"), ("specular", "Specular IOR Level"),
                              ("ior", "IOR"), ("transmission", "Transmission Weight"),
                              ("anisotropic", "Anisotropic"), ("sheen", "Sheen Weight"),
                              ("clearcoat", "Coat Weight"), ("clearcoat_roughness", "Coat Roughness")):
                if key in p:
                    self.set_input(n.inputs[sock], p[key], x, y)
        elif k == "interface":
            n = self.node("ShaderNodeBsdfTransparent", x, y)
            return n.outputs[0]
        else:  # measured, passthrough, or a wrapper without children
            self.report.warn("approximated-material", f"{name}: {k} shown as grey diffuse")
            n = self.node("ShaderNodeBsdfDiffuse", x, y)
        self._normal(n, normal)
        return n.outputs[0]

    # --- bump mapping at a fixed world distance (LuxCore) ------------------------------
    def object_space_bump_step(self, mat, height):
        """LuxCore's bump sampling distance (``bumpsamplingdistance``, default 0.001, slg
        ``SceneParser`` materials) for a LuxCore bump whose height reads the surface point
        (a 3D procedural in world or object space), else None: Cycles' own Bump node then
        differentiates over the pixel footprint (as pbrt does, with ray differentials)."""
        if self.scene.source_format != "luxcore" or not isinstance(height, cs.TextureRef):
            return None
        if not self._height_reads_point(height.name, ()):
            return None
        for m in [mat] + [self.scene.materials.get(c) for c in mat.children]:
            rec = getattr(m, "source", None)
            v = rec.params.get("bumpsamplingdistance") if rec is not None else None
            if v is not None:
                try:
                    return float(v.value[0])
                except (AttributeError, IndexError, TypeError, ValueError):
                    pass
        return 0.001

    def _height_reads_point(self, name, seen):
        from ..exporters import bake
        t = self.scene.textures.get(name)
        if t is None or name in seen:
            return False
        if t.kind in ("fbm", "wrinkled", "windy"):
            try:
                return bake.mapping3d(t)[0] in ("global", "local")
            except Exception:
                return False
        if t.kind not in ("scale", "mix", "constant"):
            return False    # an image or another kind: Cycles' Bump node
        refs = [v for v in t.params.values() if isinstance(v, cs.TextureRef)]
        return bool(refs) and all(self._height_reads_point(v.name, seen + (name,)) or
                                  self.scene.textures.get(v.name) is not None and
                                  self.scene.textures[v.name].kind == "constant" for v in refs)

    def height_at(self, height, point, x, y):
        """The height texture's float socket evaluated at ``point`` (a world-position socket)."""
        cache, self.tex_cache, self.point = self.tex_cache, {}, point
        try:
            sock = self.texture(height.name, x, y, want_color=False)
        finally:
            self.tex_cache, self.point = cache, None
        return sock

    def object_space_bump(self, height, scale, step, normal, x, y):
        """The bumped shading normal as LuxCore computes it (slg ``GenericTexture_Bump``): the
        height ``h`` differenced at ``step`` (world units) along the surface, ``n' =
        normalize(n - grad_s h)`` with ``grad_s`` the tangential part of the gradient.  Here the
        gradient is differenced along the three world axes and projected on the tangent plane
        (the same for a smooth height; for octaves finer than the step, the same statistics)."""
        geo = self.node("ShaderNodeNewGeometry", x - 3 * X0, y)
        pos = geo.outputs["Position"]
        n = normal if normal is not None else geo.outputs["Normal"]
        h0 = self.height_at(height, pos, x, y)
        xyz = self.node("ShaderNodeCombineXYZ", x + 2 * X0, y)
        for i, axis in enumerate("XYZ"):
            off = self.node("ShaderNodeVectorMath", x - 2 * X0, y - 400 * (i + 1), operation="ADD")
            off.inputs[1].default_value = tuple(step if j == i else 0.0 for j in range(3))
            self.link(pos, off.inputs[0])
            hi = self.height_at(height, off.outputs[0], x, y - 400 * (i + 1))
            sub = self.node("ShaderNodeMath", x + X0, y - 400 * (i + 1), operation="SUBTRACT")
            self.link(hi, sub.inputs[0])
            self.link(h0, sub.inputs[1])
            grad = self.node("ShaderNodeMath", x + 1.5 * X0, y - 400 * (i + 1), operation="MULTIPLY")
            grad.inputs[1].default_value = float(scale) / step
            self.link(sub.outputs[0], grad.inputs[0])
            self.link(grad.outputs[0], xyz.inputs[axis])
        g = xyz.outputs[0]
        dot = self.node("ShaderNodeVectorMath", x + 3 * X0, y, operation="DOT_PRODUCT")
        self.link(g, dot.inputs[0])
        self.link(n, dot.inputs[1])
        normal_part = self.node("ShaderNodeVectorMath", x + 3.5 * X0, y, operation="SCALE")
        self.link(n, normal_part.inputs[0])
        self.link(dot.outputs["Value"], normal_part.inputs["Scale"])
        tangential = self.node("ShaderNodeVectorMath", x + 4 * X0, y, operation="SUBTRACT")
        self.link(g, tangential.inputs[0])
        self.link(normal_part.outputs[0], tangential.inputs[1])
        bumped = self.node("ShaderNodeVectorMath", x + 4.5 * X0, y, operation="SUBTRACT")
        self.link(n, bumped.inputs[0])
        self.link(tangential.outputs[0], bumped.inputs[1])
        unit = self.node("ShaderNodeVectorMath", x + 5 * X0, y, operation="NORMALIZE")
        self.link(bumped.outputs[0], unit.inputs[0])
        return unit.outputs[0]

def build_material_tree(bmat, scene, name, report, images, emission=None, one_sided=True, flip=False):
    """Fill ``bmat``'s node tree for canonical material ``name`` (plus an area emission)."""
    nt = bmat.node_tree
    nt.nodes.clear()
    g = Graph(nt, scene, report, images, name)
    out = g.node("ShaderNodeOutputMaterial", 2 * X0, 0)
    shader = g.bsdf(name, 0, 0) if name else None
    if emission is not None:
        em = g.node("ShaderNodeEmission", 0, 300)
        col = emission.color
        if isinstance(col, cs.Blackbody):
            bb = g.node("ShaderNodeBlackbody", -X0, 300)
            bb.inputs[0].default_value = col.temperature
            g.link(bb.outputs[0], em.inputs["Color"])
            strength = cycles.radiance_to_emission_strength(emission.scale * col.scale)
            report.warn("approximated-light", f"{bmat.name}: blackbody emission normalised by Blender, not to peak 1")
        else:
            em.inputs["Color"].default_value = (*value_rgb(col, report, "emission"), 1.0)
            strength = cycles.radiance_to_emission_strength(emission.scale)
        if one_sided and not emission.params.get("two_sided", False):
            # Cycles mesh lights emit on both sides; the formats' area lights on the front only
            geo = g.node("ShaderNodeNewGeometry", -2 * X0, 500)
            mul = g.node("ShaderNodeMath", -X0 // 2, 500, operation="MULTIPLY")
            mul.inputs[1].default_value = strength
            # Cycles samples a mesh light's side only where told: AUTO samples both, so half of
            # the light samples of a one-sided emitter land on its black back (veach-mis's
            # tessellated sphere lights: Cycles' seed-to-seed 26.2 -> 27.3 dB, 27.99 -> 28.5 from
            # the source); unbiased, the unsampled side emits nothing
            bmat.cycles.emission_sampling = "BACK" if flip else "FRONT"
            if flip:    # reversed orientation: the back face emits
                g.link(geo.outputs["Backfacing"], mul.inputs[0])
            else:
                inv = g.node("ShaderNodeMath", -X0, 500, operation="SUBTRACT")
                inv.inputs[0].default_value = 1.0
                g.link(geo.outputs["Backfacing"], inv.inputs[1])
                g.link(inv.outputs[0], mul.inputs[0])
            g.link(mul.outputs[0], em.inputs["Strength"])
        else:
            em.inputs["Strength"].default_value = strength
        if shader is not None:
            add = g.node("ShaderNodeAddShader", X0, 0)
            g.link(shader, add.inputs[0])
            g.link(em.outputs[0], add.inputs[1])
            shader = add.outputs[0]
        else:
            shader = em.outputs[0]
    if shader is not None:
        g.link(shader, out.inputs["Surface"])
    return g
