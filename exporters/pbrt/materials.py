"""Canonical materials and textures -> pbrt-v3 / pbrt-v4 statements.

Facts: see ``importers/pbrt/materials.py`` (defaults of both versions) and the
pbrt-v4 upgrade rules (../shared/notes/ANCHORS.md): matte->diffuse,
plastic/substrate/uber->coateddiffuse, glass->dielectric, metal->conductor,
mirror->conductor, translucent->diffusetransmission, mix order swapped,
``""``->interface, ``bumpmap``->``displacement``.  Roughness is written as
alpha with ``"bool remaproughness" false`` (exact in both versions); pbrt's
microfacet lobes are all Trowbridge-Reitz, so a Beckmann alpha is written as
is with a warning.  pbrt-v3 ``translucent`` scales both lobes by ``Kd``
(translucent.cpp), so ``Kd`` 1 with ``Ks`` 0 writes diffuse transmission exactly.
"""
from __future__ import annotations

import numpy as np

from ...core.scene import MATERIAL_PARAMS, TextureRef
from .emit import ParamList, float_param, raw_param, spectrum_param, string

V3_NAMES = {"diffuse": "matte"}


def _deps(m) -> list:
    out = list(m.children)
    for v in m.params.values():
        if isinstance(v, TextureRef):
            out.append(v.name)
    return out


def order(items: dict, deps) -> list:
    """Names of ``items`` so that every dependency comes first (cycles broken, stable)."""
    done, out = set(), []

    def visit(name, path):
        if name in done or name not in items or name in path:
            return
        path = path | {name}
        for d in deps(items[name]):
            visit(d, path)
        done.add(name)
        out.append(name)

    for n in items:
        visit(n, frozenset())
    return out


class MaterialWriter:
    def __init__(self, w):
        self.w = w                  # the Writer (version, report, helpers)

    def warn(self, code, msg):
        self.w.report.warn(code, msg)

    def _roughness(self, pl, m, prefix="", ukey="alpha_u", vkey="alpha_v", zero_default=True):
        dflt = MATERIAL_PARAMS.get(m.kind, {}).get(ukey) or 0.0     # the canonical default alpha
        au = m.params.get(ukey, dflt)
        av = m.params.get(vkey, m.params.get(ukey, dflt))
        # the canonical default distribution is Beckmann (core.scene MATERIAL_PARAMS; a walked
        # Blender material omits it as a default), so a missing key means Beckmann
        dist = m.params.get("distribution", MATERIAL_PARAMS.get(m.kind, {}).get("distribution", "ggx"))
        if dist == "beckmann" and (au or av):
            # pbrt has Trowbridge-Reitz only: the GGX alpha with the same median cone of normals
            from ...core.formulas import roughness as rough
            if not isinstance(au, TextureRef) and not isinstance(av, TextureRef):
                au, av = float(rough.beckmann_to_ggx_alpha(au)), float(rough.beckmann_to_ggx_alpha(av))
                self.warn("approximated-material", f"material {m.name!r}: Beckmann alpha written as the "
                                                   "Trowbridge-Reitz alpha of the same median lobe cone "
                                                   "(x0.833; the lobe's tail differs)")
            else:
                self.warn("approximated-material", f"material {m.name!r}: Beckmann alpha texture written "
                                                   "for pbrt's Trowbridge-Reitz distribution")
        if zero_default and au == 0.0 and av == 0.0:
            return
        if au == av:
            float_param(pl, prefix + "roughness", au)
        else:
            float_param(pl, prefix + "uroughness", au)
            float_param(pl, prefix + "vroughness", av)
        pl.bool("remaproughness", False)

    def _color(self, pl, name, value, default=None):
        if value is None or value == default:
            return
        ok = spectrum_param(pl, name, value, self.w.report, name, albedo=True)
        if ok is False:
            return

    def _eta(self, pl, m, name="eta", default=1.5):
        ior = m.params.get("int_ior", MATERIAL_PARAMS.get(m.kind, {}).get("int_ior"))
        ext = m.params.get("ext_ior", MATERIAL_PARAMS.get(m.kind, {}).get("ext_ior", 1.0))
        from ...core.scene import Spectrum
        if isinstance(ior, Spectrum) and not self.w.v4:
            # pbrt-v3 eta is a float texture: the value at 550 nm (the d-line region).
            from ...core.formulas import spectra
            self.warn("approximated-spectrum", f"material {m.name!r}: spectral IOR reduced to its value at "
                                               "550 nm for pbrt-v3")
            ior = float(spectra.evaluate(ior.wavelengths, ior.values, [550.0], "clamp")[0]) \
                if len(ior.wavelengths) else 1.5
        if isinstance(ext, str) or isinstance(ior, str):
            from ...core.formulas import fresnel
            try:
                ext, ior = fresnel.ior_value(ext), fresnel.ior_value(ior)
            except KeyError:
                self.warn("approximated-material", f"material {m.name!r}: unknown IOR preset; 1.5 used")
                ext, ior = 1.0, 1.5
        if isinstance(ext, float) and abs(ext - 1.0) > 1e-9:
            if isinstance(ior, float):
                self.warn("approximated-material", f"material {m.name!r}: exterior IOR {ext} folded into "
                                                   "pbrt's relative eta")
                ior = ior / ext
        if ior is None or ior == default:
            return
        if isinstance(ior, (float, TextureRef)):
            float_param(pl, name, ior)
        else:
            spectrum_param(pl, name, ior, self.w.report, "eta")

    def _conductor(self, pl, m, prefix=""):
        p = m.params
        preset = p.get("preset")
        eta, k = p.get("eta"), p.get("k")
        v4 = self.w.v4
        if preset == "none":
            r = p.get("specular_reflectance", 1.0)
            if v4:      # a float, RGB, spectrum or texture: spectrum_param writes each
                spectrum_param(pl, "reflectance", r, self.w.report, "conductor reflectance")
            elif r not in (1.0, (1.0, 1.0, 1.0)):
                self.warn("approximated-material", f"material {m.name!r}: pbrt-v3 metal takes no reflectance; "
                                                   "its default (copper) eta/k written")
            return
        sr = p.get("specular_reflectance", 1.0)
        tinted = sr not in (1.0, (1.0, 1.0, 1.0))
        if eta is None and k is None:
            if preset in (None, "Cu") and not tinted:
                return                       # both versions default to copper
            try:
                from ...core.formulas import spectra
                eta, k = spectra.conductor_preset(preset or "Cu")
            except Exception:
                self.warn("approximated-material", f"conductor preset {preset!r} unknown to pbrt; copper used")
                return
        if tinted:
            eta, k = self._scaled_eta_k(m, eta, k, sr)
        if eta is not None:
            spectrum_param(pl, prefix + "eta", eta, self.w.report, "conductor eta")
        if k is not None:
            spectrum_param(pl, prefix + "k", k, self.w.report, "conductor k")

    def _scaled_eta_k(self, m, eta, k, sr):
        """Mitsuba's conductor ``specular_reflectance`` (a factor on the Fresnel term, which
        pbrt's metal/conductor lack) folded into eta/k by fresnel.scaled_conductor_eta_k (the
        same hemispherical albedo; warned with the residual).  Dropping it made veach-mis's
        plates (0.3) 3.3x too bright."""
        from ...core.formulas import fresnel, spectra
        from ...core.scene import Spectrum
        if isinstance(sr, TextureRef) or isinstance(eta, TextureRef) or isinstance(k, TextureRef):
            self.warn("approximated-material", f"material {m.name!r}: conductor specular_reflectance "
                                               "dropped (a texture cannot be folded into eta/k)")
            return eta, k
        if isinstance(eta, Spectrum) or isinstance(k, Spectrum):
            if not (isinstance(eta, Spectrum) and isinstance(k, Spectrum)):
                eta = eta if isinstance(eta, Spectrum) else Spectrum([400.0, 700.0], [spectra.to_float(eta)] * 2)
                k = k if isinstance(k, Spectrum) else Spectrum([400.0, 700.0], [spectra.to_float(k)] * 2)
            eta, k = spectra.conductor_rgb(eta, k)
        rgb = lambda v: np.broadcast_to(np.asarray(spectra.to_rgb(v, "unbounded"), dtype=np.float64), (3,))  # noqa: E731
        scale = np.asarray(spectra.to_rgb(sr, "reflectance"), dtype=np.float64)
        n2, k2, rms, r0e = fresnel.scaled_conductor_eta_k(rgb(eta), rgb(k), scale)
        self.warn("approximated-material",
                  f"material {m.name!r}: conductor specular_reflectance folded into eta/k (same "
                  f"hemispherical albedo; reflectance curve rms {float(np.max(rms)):.3f}, normal-incidence "
                  f"reflectance off by {float(np.max(np.abs(r0e))) * 100:.0f}% at most)")
        return tuple(float(x) for x in n2), tuple(float(x) for x in k2)

    def params(self, m, name):
        """(pbrt type, ParamList) for canonical material ``m`` written under ``name``."""
        v4 = self.w.v4
        pl = ParamList(self.w.version)
        p = m.params
        kind = m.kind
        if kind == "diffuse":
            self._color(pl, "reflectance" if v4 else "Kd", p.get("reflectance"), (0.5, 0.5, 0.5))
            return ("diffuse" if v4 else "matte"), pl
        if kind in ("dielectric", "rough_dielectric", "thin_dielectric"):
            t = "glass"
            if v4:
                t = "thindielectric" if kind == "thin_dielectric" else "dielectric"
            elif kind == "thin_dielectric":
                self.warn("approximated-material", f"material {m.name!r}: pbrt-v3 has no thin dielectric; glass")
            self._eta(pl, m)
            if kind == "rough_dielectric":
                self._roughness(pl, m)
            for key, pn in (("specular_reflectance", "Kr"), ("specular_transmittance", "Kt")):
                val = p.get(key, 1.0)
                if val in (1.0, (1.0, 1.0, 1.0)):
                    continue
                if v4:
                    self.warn("approximated-material", f"material {m.name!r}: {key} dropped for pbrt-v4")
                else:
                    spectrum_param(pl, pn, val, self.w.report, pn, albedo=True)
            return t, pl
        if kind == "conductor":
            if p.get("preset") == "none" and not v4:
                self._color(pl, "Kr", p.get("specular_reflectance", 1.0), (0.9, 0.9, 0.9))
                return "mirror", pl
            self._conductor(pl, m)
            au, av = p.get("alpha_u", 0.0), p.get("alpha_v", p.get("alpha_u", 0.0))
            if not v4 and au == 0.0 and av == 0.0:
                # pbrt-v3 metal is always a microfacet lobe; alpha 0 divides by zero there.
                self.warn("approximated-material", f"material {m.name!r}: smooth conductor written with "
                                                   "alpha 1e-4 for pbrt-v3 metal")
                pl.float("roughness", 1e-4)
                pl.bool("remaproughness", False)
            else:
                self._roughness(pl, m, zero_default=v4)
            return ("conductor" if v4 else "metal"), pl
        if kind == "coated_diffuse":
            if v4:
                self._color(pl, "reflectance", p.get("reflectance"), (0.5, 0.5, 0.5))
                self._roughness(pl, m)
                self._eta(pl, m)
                th = p.get("thickness")
                if th is not None and th != 0.01:
                    float_param(pl, "thickness", th)
                if p.get("coat_albedo") is not None:
                    spectrum_param(pl, "albedo", p["coat_albedo"])
                sr = p.get("specular_reflectance", 1.0)
                if sr not in (1.0, (1.0, 1.0, 1.0)):
                    self.warn("approximated-material", f"material {m.name!r}: coat specular_reflectance "
                                                       "dropped for pbrt-v4 coateddiffuse")
                return "coateddiffuse", pl
            ior = p.get("int_ior", 1.49)
            au, av = p.get("alpha_u", 0.0), p.get("alpha_v", p.get("alpha_u", 0.0))
            plastic = ior == 1.5 and au == av
            t = "plastic" if plastic else "uber"
            self._color(pl, "Kd", p.get("reflectance", (0.5, 0.5, 0.5)), (0.25, 0.25, 0.25))
            self._color(pl, "Ks", p.get("specular_reflectance", 1.0), (0.25, 0.25, 0.25))
            if not plastic:
                self._eta(pl, m)
            if au == 0.0 and av == 0.0:
                pl.float("roughness", 0.0)      # v3's default is 0.1
                pl.bool("remaproughness", False)
            else:
                self._roughness(pl, m)
            if p.get("thickness") not in (None, 0.01) or p.get("coat_albedo") is not None:
                self.warn("approximated-material", f"material {m.name!r}: coat thickness/albedo dropped "
                                                   f"for pbrt-v3 {t}")
            return t, pl
        if kind == "coated_conductor":
            if not v4:
                self.warn("approximated-material", f"material {m.name!r}: pbrt-v3 has no coated conductor; metal")
                self._conductor(pl, m)
                self._roughness(pl, m, zero_default=False)
                return "metal", pl
            self._conductor(pl, m, "conductor.")
            self._roughness(pl, m, "conductor.")
            ca = p.get("coat_alpha", 0.0)
            if ca:
                float_param(pl, "interface.roughness", ca)
                if "remaproughness" not in str(pl):
                    pl.bool("remaproughness", False)
            ior = p.get("int_ior", 1.5)
            if ior != 1.5:
                float_param(pl, "interface.eta", ior)
            th = p.get("thickness")
            if th is not None and th != 0.01:
                float_param(pl, "thickness", th)
            return "coatedconductor", pl
        if kind == "diffuse_transmission":
            r, t_ = p.get("reflectance", (0.25,) * 3), p.get("transmittance", (0.25,) * 3)
            if v4:
                self._color(pl, "reflectance", r, (0.25,) * 3)
                self._color(pl, "transmittance", t_, (0.25,) * 3)
                return "diffusetransmission", pl
            pl.rgb("Kd", (1.0, 1.0, 1.0))
            pl.rgb("Ks", (0.0, 0.0, 0.0))
            self._color(pl, "reflect", r, (0.5,) * 3)
            self._color(pl, "transmit", t_, (0.5,) * 3)
            return "translucent", pl
        if kind == "mix":
            kids = list(m.children) + ["", ""]
            w = p.get("weight", 0.5)
            if v4:
                pl.strings("materials", [kids[0], kids[1]])
                if w != 0.5:
                    float_param(pl, "amount", w)
            else:
                pl.string("namedmaterial1", kids[1])
                pl.string("namedmaterial2", kids[0])
                if isinstance(w, TextureRef) and w.name in getattr(self.w, "mix_twins", {}):
                    w = TextureRef(self.w.mix_twins[w.name])     # its spectrum twin (writer.py)
                if w != 0.5:
                    if isinstance(w, float):
                        pl.rgb("amount", (w, w, w))
                    else:
                        float_param(pl, "amount", w)
            return "mix", pl
        if kind == "measured" and not p.get("filename"):
            self.warn("approximated-material", f"material {m.name!r}: measured BSDF without a file; diffuse")
            return ("diffuse" if v4 else "matte"), pl
        if kind == "measured":
            fn = self.w.asset(p.get("filename", ""))
            if v4:
                pl.string("filename", fn)
                return "measured", pl
            pl.string("bsdffile", fn)
            self.warn("approximated-material", f"material {m.name!r}: measured BSDF written as pbrt-v3 fourier")
            return "fourier", pl
        if kind == "interface":
            return ("interface" if v4 else "none"), pl
        if kind == "principled":
            return self._principled(m, pl)
        if kind == "passthrough" and m.source is not None and m.source.format.startswith("pbrt"):
            if m.source.format != self.w.version:
                self.warn("unsupported-plugin", f"material {m.name!r} ({m.source.type}) written in "
                                                f"{m.source.format} vocabulary for {self.w.version}")
            for k, prm in m.source.params.items():
                if k != "type":
                    raw_param(pl, k, prm)
            return m.source.type, pl
        self.warn("approximated-material", f"material {m.name!r} of kind {kind} written as diffuse")
        return ("diffuse" if v4 else "matte"), pl

    def _restorable(self, m) -> bool:
        """True when ``m`` still means exactly what its own pbrt statement (of the target
        version) means: re-reading that record gives the same canonical material, so the
        record can be written verbatim (keeping e.g. plastic vs uber, which differ in
        pbrt-v3 but share the canonical coated_diffuse)."""
        src = m.source
        if src is None or src.format != self.w.version or src.directive not in ("Material", "MakeNamedMaterial"):
            return False
        from ...core.dump import value_text
        from ...core.report import Report
        from ...importers.pbrt import materials as reader_materials
        from ...importers.pbrt.params import Params
        from ...importers.pbrt.values import Context
        from ...core.scene import Scene
        scratch = Scene()
        ctx = Context(scratch, Report(), None, self.w.scene.source_path or self.w.path, {})
        ctx.version = src.format
        for t in self.w.scene.textures.values():
            ctx.textures[("float" if t.value_type == "float" else "spectrum", t.name)] = t.name
        params = {k: v for k, v in src.params.items() if k != "type"}
        try:
            again = reader_materials.convert(ctx, src.type, Params(params), m.name)[0]
        except Exception:  # a record that no longer converts is simply not restored
            return False
        if (again.kind == m.kind and list(again.children) == list(m.children)
                and value_text(again.params) == value_text(m.params)):
            return ctx
        return False

    def _principled(self, m, pl):
        """Principled (Blender's, the most common authored material).  pbrt-v3 ``disney``
        takes it nearly as is (its ``roughness`` is Blender's, alpha = r^2: pbrt-v3
        disney.cpp); pbrt-v4 has no Disney BSDF, so its dominant lobe is written: a
        conductor (metallic >= .5, eta/k from the base colour by Gulbrandsen's fit), a
        dielectric (transmission >= .5) or a coateddiffuse (IOR coat over the base colour)."""
        from ...core.formulas import fresnel
        from ...core.formulas import roughness as rough
        d = MATERIAL_PARAMS["principled"]
        p = {**d, **m.params}
        r = p["roughness"]
        alpha = float(rough.blender_roughness_to_alpha(r)) if isinstance(r, (int, float)) else r
        if not self.w.v4:
            self._color(pl, "color", p["base_color"], (0.5, 0.5, 0.5))
            for src, dst, dflt in (("metallic", "metallic", 0.0), ("roughness", "roughness", 0.5),
                                   ("ior", "eta", 1.5), ("transmission", "spectrans", 0.0),
                                   ("anisotropic", "anisotropic", 0.0), ("sheen", "sheen", 0.0),
                                   ("clearcoat", "clearcoat", 0.0)):
                if p.get(src) is not None and p[src] != dflt:
                    float_param(pl, dst, p[src])
            self.warn("approximated-material", f"material {m.name!r}: principled written as pbrt-v3 disney")
            return "disney", pl
        self.warn("approximated-material", f"material {m.name!r}: principled written as its dominant "
                                           "pbrt-v4 lobe")
        metallic, trans = p.get("metallic") or 0.0, p.get("transmission") or 0.0
        base = p["base_color"]
        if isinstance(metallic, float) and metallic >= 0.5:
            if isinstance(base, tuple):
                eta, k = fresnel.gulbrandsen_to_eta_k(np.array(base), np.array(base))
                pl.rgb("eta", eta)
                pl.rgb("k", k)
            if alpha:
                float_param(pl, "roughness", alpha)
                pl.bool("remaproughness", False)
            return "conductor", pl
        if isinstance(trans, float) and trans >= 0.5:
            if p["ior"] != 1.5:
                float_param(pl, "eta", p["ior"])
            if alpha:
                float_param(pl, "roughness", alpha)
                pl.bool("remaproughness", False)
            return "dielectric", pl
        self._color(pl, "reflectance", base, (0.5, 0.5, 0.5))
        if alpha:
            float_param(pl, "roughness", alpha)
            pl.bool("remaproughness", False)
        if p["ior"] != 1.5:
            float_param(pl, "eta", p["ior"])
        return "coateddiffuse", pl

    def statement(self, m, materials) -> str:
        """``MakeNamedMaterial`` for ``m``; wrappers (bump, normal map, two-sided, mask)
        become parameters of their first child written under the wrapper's name."""
        ctx = self._restorable(m)
        if ctx:
            pl = ParamList(self.w.version)
            for k, prm in m.source.params.items():
                if k == "type":
                    continue
                if prm.type in ("spectrum", "string") and isinstance(prm.value, list) and prm.value:
                    path, ok = ctx.resolve(str(prm.value[0]))
                    if ok:      # a file named relative to the source: re-point it at the output
                        prm = type(prm)(prm.type, [self.w.asset(path)])
                raw_param(pl, k, prm)
            return f"MakeNamedMaterial {string(m.name)}\n    \"string type\" [ {string(m.source.type)} ]{pl.lines()}"
        extra = ParamList(self.w.version)
        base = m
        seen = set()
        while base.kind in ("bump", "normal_map", "two_sided", "mask") and base.name not in seen:
            seen.add(base.name)
            if base.kind == "bump":
                h = base.params.get("height")
                if isinstance(h, TextureRef):
                    extra.texture("displacement" if self.w.v4 else "bumpmap", h.name)
                if base.params.get("scale", 1.0) != 1.0:
                    self.warn("approximated-material", f"material {m.name!r}: bump scale dropped")
            elif base.kind == "normal_map":
                if self.w.v4 and isinstance(base.params.get("normal"), str):
                    extra.string("normalmap", self.w.asset(base.params["normal"]))
                else:
                    self.warn("unsupported-feature", f"material {m.name!r}: normal map dropped")
            elif base.kind == "mask":
                # the opacity goes to the shapes using it (Writer._cutout: the shape's alpha)
                self.warn("approximated-material", f"material {m.name!r}: opacity mask written as the "
                                                   "alpha of the shapes that use it")
            child = base.children[0] if base.children else ""
            if child not in materials:
                base = None
                break
            base = materials[child]
        if base is None:
            t, pl = ("diffuse" if self.w.v4 else "matte"), ParamList(self.w.version)
        else:
            t, pl = self.params(base, m.name)
        pl.items.extend(extra.items)
        return f"MakeNamedMaterial {string(m.name)}\n    \"string type\" [ {string(t)} ]{pl.lines()}"
