"""Conductors and Schlick coats as Cycles nodes (a mixin of ``shading.Graph``; split from
shading.py): Metallic BSDF with the physical-conductor Fresnel, a grey ``specular_reflectance`` as
an exact Mix with a black Diffuse, a perfect reflector as a Glossy BSDF, a coloured coat tint as
a Metallic F82 (Schlick) coat over a diffuse base (formulas: ``core.formulas.cycles``)."""
from __future__ import annotations

import numpy as np

from ..core import scene as cs
from ..core.formulas import cycles
from .shading_textures import X0, value_rgb


def cs_float(v) -> float:
    if isinstance(v, str):
        from ..core.formulas import fresnel
        return fresnel.ior_value(v)
    if isinstance(v, (int, float)):
        return float(v)
    if isinstance(v, tuple):
        return float(sum(v) / len(v))
    return 1.5


class MetalNodes:
    """Needs ``shading.Graph``'s ``node``, ``link``, ``set_input``, ``_roughness``,
    ``_distribution``, ``_normal``, ``report``, ``mat_name``."""

    def metal_eta_k(self, p):
        """(eta, k) RGB of a conductor (formulas.spectra for spectra), or None when unknown."""
        from ..core.formulas import spectra
        eta, k = p.get("eta"), p.get("k")
        if eta is None and k is None and p.get("preset"):
            try:
                eta, k = spectra.conductor_preset(p["preset"])
            except KeyError:
                self.report.warn("approximated-material", f"{self.mat_name}: metal preset "
                                 f"{p['preset']!r} not known here; shown as grey metal")
                return None
        if eta is None or k is None or isinstance(eta, cs.TextureRef) or isinstance(k, cs.TextureRef):
            return None
        if isinstance(eta, cs.Spectrum) and isinstance(k, cs.Spectrum):
            try:
                e, kk = spectra.conductor_rgb(eta, k)
                return tuple(float(c) for c in e), tuple(float(c) for c in kk)
            except KeyError:
                return None
        return value_rgb(eta, self.report, "unbounded"), value_rgb(k, self.report, "unbounded")

    def metal_f0(self, p):
        from ..core.formulas import fresnel
        ek = self.metal_eta_k(p)
        if ek is None:
            return (0.9, 0.9, 0.9)
        return tuple(float(c) for c in fresnel.conductor_r0(np.array(ek[0]), np.array(ek[1])))

    @staticmethod
    def _coloured_tint(v):
        """A constant RGB whose channels differ (a coloured coat tint)."""
        if isinstance(v, (tuple, list)) and len(v) == 3:
            try:
                c = [float(e) for e in v]
            except (TypeError, ValueError):
                return False
            return max(c) - min(c) > 1e-6
        return False

    def schlick_coat(self, name, p, x, y, normal):
        """coated_diffuse with a coloured coat tint -> Metallic BSDF in F82 mode with a white Edge
        Tint (Schlick's Fresnel per channel, F0 = the coat's F0 x tint: formulas.cycles) plus a
        Diffuse BSDF of the base x (1 - F0).  The Principled coat has one IOR for all channels and
        no reflection tint (luxcore simple-mat's green glossy2 ks (0, 0.5, 0) rendered 0.5 white)."""
        tint = value_rgb(p["specular_reflectance"], self.report)
        f0, _ = cycles.schlick_coat_colours(cs_float(p.get("int_ior", 1.5)) /
                                            cs_float(p.get("ext_ior", 1.0)), tint, (1.0, 1.0, 1.0))
        self.report.warn("approximated-material", f"{name}: coated_diffuse with a coloured coat tint shown "
                         "as a Schlick coat (Metallic BSDF, F82 with a white edge tint; F0 = the coat's x the "
                         "tint, grazing to white) over a diffuse base x (1 - F0)")
        add = self.node("ShaderNodeAddShader", x, y)
        coat = self.node("ShaderNodeBsdfMetallic", x - X0, y)
        coat.fresnel_type = "F82"
        coat.distribution = self._distribution(p)
        coat.inputs["Base Color"].default_value = (*f0, 1.0)
        coat.inputs["Edge Tint"].default_value = (*cycles.SCHLICK_EDGE_TINT, 1.0)
        coat.inputs["Roughness"].default_value = self._roughness(p)
        base = self.node("ShaderNodeBsdfDiffuse", x - X0, y - 300)
        refl = p.get("reflectance", (0.5, 0.5, 0.5))
        under = tuple(1.0 - c for c in f0)
        if isinstance(refl, cs.TextureRef):
            mul = self.node("ShaderNodeMix", x - 2 * X0, y - 300, data_type="RGBA", blend_type="MULTIPLY")
            mul.inputs["Factor"].default_value = 1.0
            self.set_input(mul.inputs[6], refl, x - 2 * X0, y - 300)       # A
            mul.inputs[7].default_value = (*under, 1.0)                     # B
            self.link(mul.outputs[2], base.inputs["Color"])
        else:
            rgb = value_rgb(refl, self.report)
            base.inputs["Color"].default_value = (*(a * b for a, b in zip(rgb, under)), 1.0)
        self._normal(coat, normal)
        self._normal(base, normal)
        self.link(coat.outputs[0], add.inputs[0])
        self.link(base.outputs[0], add.inputs[1])
        return add.outputs[0]

    def pbrt3_additive_mix(self, mat, x, y, normal):
        """pbrt-v3 plastic / uber (a Lambert lobe and a dielectric GGX lobe ADDED; the plastic's
        Fresnel with swapped indices, total reflection past a 41.8 deg half-angle) as a Mix Shader
        of factor a: Diffuse BSDF (kd') and Metallic BSDF (physical conductor, IOR n, Extinction 0,
        GGX, the lobe's alpha) -- ``(1 - a) diffuse(kd') + a conductor(n, 0)``, exact for a grey Ks
        and Kd + Ks <= 1 (core.material_forms, formulas.fresnel.pbrt3_additive_as_mix).  The
        canonical coated_diffuse stays in the material's canonical_json for the walker."""
        from ..core.material_forms import additive_split
        a, lambert, spec = additive_split(mat, "Blender", "Diffuse and Metallic BSDF", self.report.warn)
        d = self.node("ShaderNodeBsdfDiffuse", x - X0, y)
        d.inputs["Color"].default_value = (*lambert.params["reflectance"], 1.0)
        self._normal(d, normal)
        if a == 0.0:
            return d.outputs[0]
        mix = self.node("ShaderNodeMixShader", x, y)
        mix.inputs[0].default_value = a
        metal = self.conductor(spec.params, x - X0, y - 300, normal)
        self.link(d.outputs[0], mix.inputs[1])
        self.link(metal.outputs[0], mix.inputs[2])
        return mix.outputs[0]

    def conductor(self, p, x, y, normal=None):
        """Metallic BSDF with the physical-conductor Fresnel; a grey ``specular_reflectance`` as a
        Mix with a black Diffuse (exact), a coloured one folded into IOR/Extinction.  A perfect
        reflector (eta = k = 0: Mitsuba's preset ``none``, LuxCore/LuxRender ``mirror``) is a Glossy
        BSDF of colour ``specular_reflectance`` (Cycles' Glossy has no Fresnel: exact, a texture
        too); the Metallic BSDF dropped a textured factor (lux1 fullcornell's green mirror
        monkey, Kr (0.147, 0.458, 0.185), rendered a white mirror)."""
        ek = self.metal_eta_k(p)
        sr = p.get("specular_reflectance", 1.0)
        if self._perfect_reflector(p):
            g = self.node("ShaderNodeBsdfGlossy", x, y)
            g.distribution = self._distribution(p) if p.get("alpha_u", 0.0) else "GGX"
            g.inputs["Roughness"].default_value = self._roughness(p)
            g.inputs["Color"].default_value = (1.0, 1.0, 1.0, 1.0)
            self.set_input(g.inputs["Color"], sr, x - X0, y)
            self._normal(g, normal)
            return g
        n = self.node("ShaderNodeBsdfMetallic", x, y)
        grey = self._grey(sr)
        out = n
        if grey is not None and grey != 1.0:
            # Mitsuba's factor on the Fresnel term, exactly: (1 - f) Metallic + f black
            # (formulas.cycles.factor_as_mix_weight).  The fold into IOR/Extinction (same albedo)
            # rose towards 1 at grazing: veach-mis's plates 1.3x too bright (26.38 -> 27.99 dB)
            out = self.node("ShaderNodeMixShader", x + X0 // 2, y)
            out.inputs[0].default_value = cycles.factor_as_mix_weight(grey)
            black = self.node("ShaderNodeBsdfDiffuse", x, y - 250)
            black.inputs["Color"].default_value = (0.0, 0.0, 0.0, 1.0)
            self.link(n.outputs[0], out.inputs[1])
            self.link(black.outputs[0], out.inputs[2])
        elif ek is not None and not isinstance(sr, cs.TextureRef) and sr not in (1.0, (1.0, 1.0, 1.0)):
            # Mitsuba's factor on the Fresnel term: the Metallic BSDF has none, so it is folded into
            # the IOR/Extinction shown (same hemispherical albedo: formulas.fresnel); without it
            # veach-mis's plates (0.3) rendered 3.3x too bright in Cycles
            from ..core.formulas import fresnel
            n2, k2, rms, _ = fresnel.scaled_conductor_eta_k(np.array(ek[0]), np.array(ek[1]),
                                                            np.array(value_rgb(sr, self.report)))
            ek = tuple(float(c) for c in n2), tuple(float(c) for c in k2)
            self.report.warn("approximated-material", f"{self.mat_name}: conductor specular_reflectance "
                             f"folded into the Metallic BSDF's IOR/Extinction (same albedo; rms {float(max(rms)):.3f})")
        elif isinstance(sr, cs.TextureRef):
            self.report.warn("approximated-material", f"{self.mat_name}: conductor specular_reflectance "
                             "texture not shown")
        if ek is not None:
            n.fresnel_type = "PHYSICAL_CONDUCTOR"
            n.inputs["IOR"].default_value = ek[0]
            n.inputs["Extinction"].default_value = ek[1]
        n.distribution = self._distribution(p) if p.get("alpha_u", 0.0) else "GGX"
        n.inputs["Roughness"].default_value = self._roughness(p)
        self._normal(n, normal)
        return out

    @staticmethod
    def _perfect_reflector(p):
        """Mitsuba's preset ``none`` (F = 1; the Lux readers' mirror) or eta = k = 0 given as RGB."""
        if p.get("eta") is None and p.get("k") is None:
            return p.get("preset") == "none"
        try:
            return all(float(c) == 0.0 for v in (p.get("eta"), p.get("k"))
                       for c in (v if isinstance(v, (tuple, list)) else (v,)))
        except (TypeError, ValueError):
            return False

    @staticmethod
    def _grey(v):
        """The value of a constant grey factor (a float or an RGB of equal channels), else None."""
        if isinstance(v, (int, float)):
            return float(v)
        if isinstance(v, (tuple, list)) and len(v) == 3:
            try:
                c = [float(e) for e in v]
            except (TypeError, ValueError):
                return None
            return c[0] if max(c) - min(c) <= 1e-6 else None
        return None
