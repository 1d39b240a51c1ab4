"""Canonical materials and media -> Mitsuba 0.6 / 3 plugins (textures: textures.py).

Plugin choice facts (Mitsuba 0.6 docs ch. 8; Mitsuba 3.9.1 plugin list):
rough variants are written only when a roughness is set and non-zero;
Mitsuba 3 has no ``roughdiffuse``, ``difftrans``, ``coating`` or ``scale``
texture, 0.6 has no ``principled``, ``measured`` (RGL) or ``null``.  Only
parameters differing from the plugin's default are written.  Mitsuba's
``roughplastic`` is isotropic (alpha_u is written, a warning says so).
"""
from __future__ import annotations

import numpy as np

from ...core.formulas import fresnel
from ...core.formulas import spectra
from ...core.material_forms import additive_split, pbrt3_additive
from ...core.scene import MATERIAL_PARAMS, Spectrum, TextureRef
from .xmlout import E, record_element

_EXTRAS = {  # source-record parameters kept when writing the same plugin back
    "plastic": ("nonlinear",), "roughplastic": ("nonlinear", "sample_visible"),
    "roughconductor": ("sample_visible",), "roughdielectric": ("sample_visible",),
    "diffuse": (), "twosided": (),
}


#: spectrum-valued BSDF parameters that are reflectances (bounded to [0, 1] by Mitsuba 3)
_BOUNDED = {"reflectance", "diffuse_reflectance", "specular_reflectance", "specular_transmittance",
            "transmittance", "base_color", "albedo"}


def _is_zero(v) -> bool:
    return v is None or (isinstance(v, (int, float)) and float(v) == 0.0)


def _same(a, b) -> bool:
    if isinstance(a, TextureRef) or isinstance(b, TextureRef) or a is None or b is None:
        return False
    try:
        return bool(np.allclose(np.broadcast_to(np.asarray(a, float), (3,)),
                                np.broadcast_to(np.asarray(b, float), (3,)), rtol=0, atol=1e-12))
    except (TypeError, ValueError):
        return False


class MaterialWriter:
    def __init__(self, w):
        self.w = w                      # the scene writer (out, report, ids, options)
        self.out = w.out

    # --- helpers -------------------------------------------------------------
    def color(self, e, name, v, default=None):
        if v is None or (default is not None and _same(v, default)):
            return
        v = self.w.resolve_tex(v)
        if self.out.v3 and name in _BOUNDED and isinstance(v, (tuple, list, int, float)) \
                and (np.max(v) > 1.0 or np.min(v) < 0.0):
            # Mitsuba 3 refuses RGB reflectances outside [0, 1] (SRGBReflectanceSpectrum)
            self.w.warn("approximated-material", f"{name} {tuple(np.atleast_1d(v))} clamped to [0, 1] for Mitsuba 3")
            v = tuple(float(x) for x in np.clip(np.broadcast_to(np.asarray(v, float), (3,)), 0.0, 1.0))
        e.add(self.out.color(name, v, self.w.tex_ids))

    def scalar(self, e, name, v, default=None):
        if v is None or (default is not None and not isinstance(v, TextureRef) and _same(v, default)):
            return
        e.add(self.out.scalar(name, self.w.resolve_tex(v), self.w.tex_ids))

    def roughness(self, e, p, mat, isotropic_only=False):
        defaults = MATERIAL_PARAMS.get(mat.kind, {})
        au, av = p.get("alpha_u", defaults.get("alpha_u")), p.get("alpha_v", defaults.get("alpha_v"))
        if isotropic_only or (au is not None and av is not None and
                              not isinstance(au, TextureRef) and _same(au, av)) or \
                (isinstance(au, TextureRef) and isinstance(av, TextureRef) and au.name == av.name):
            if isotropic_only and not _same(au, av) and not (isinstance(au, TextureRef) and
                                                           isinstance(av, TextureRef) and au.name == av.name):
                self.w.warn("approximated-material", f"{mat.name}: anisotropic roughness written as alpha_u only")
            self.scalar(e, "alpha", au, 0.1)
        else:
            # Mitsuba 3 requires both when either is given (microfacet.h)
            self.scalar(e, "alpha_u", 0.1 if au is None else au)
            self.scalar(e, "alpha_v", 0.1 if av is None else av)
        d = p.get("distribution")
        if d and d != "beckmann":
            e.add(self.out.string("distribution", d))

    def extras(self, e, mat, plugin):
        src = mat.source
        if src is None or not src.format.startswith("mitsuba") or src.type != plugin:
            return
        for k in _EXTRAS.get(plugin, ()):
            if k in src.params:
                e.add(self.out.value(k, src.params[k]))

    @staticmethod
    def rough(p, kind: str = "") -> bool:
        defaults = MATERIAL_PARAMS.get(kind, {})
        for k in ("alpha_u", "alpha_v"):
            v = p.get(k, defaults.get(k))
            if isinstance(v, TextureRef) or not _is_zero(v):
                return True
        return False

    # --- materials -------------------------------------------------------------
    def material(self, mat, mid: str) -> E:
        o, p, k, v3 = self.out, mat.params, mat.kind, self.out.v3
        src = mat.source
        if not v3 and src is not None and src.format.startswith("mitsuba") and src.type in ("phong", "ward"):
            # read as an approximating rough plastic; 0.6 has the plugin itself: the record, exact
            e = record_element(o, src)
            e.attrs["id"] = mid
            self._fix_refs(e)
            return e
        kids = [self.w.mat_ids.get(c, c) for c in mat.children]
        if k == "diffuse":
            if not _is_zero(p.get("alpha")) and not v3:
                e = o.obj("bsdf", "roughdiffuse", mid)
                self.scalar(e, "alpha", p.get("alpha"), 0.2)
            else:
                if not _is_zero(p.get("alpha")):
                    self.w.warn("approximated-material", f"{mat.name}: rough diffuse written as diffuse "
                                "(Mitsuba 3 has no roughdiffuse)")
                e = o.obj("bsdf", "diffuse", mid)
            self.color(e, "reflectance", p.get("reflectance"), 0.5)
        elif k in ("dielectric", "thin_dielectric", "rough_dielectric"):
            plugin = {"dielectric": "dielectric", "thin_dielectric": "thindielectric",
                      "rough_dielectric": "roughdielectric"}[k]
            if k == "rough_dielectric" and not self.rough(p, k):
                plugin = "dielectric"
            e = o.obj("bsdf", plugin, mid)
            self.scalar(e, "int_ior", p.get("int_ior"), 1.5046)
            self.scalar(e, "ext_ior", p.get("ext_ior"), 1.000277)
            self.color(e, "specular_reflectance", p.get("specular_reflectance"), 1.0)
            self.color(e, "specular_transmittance", p.get("specular_transmittance"), 1.0)
            if plugin == "roughdielectric":
                self.roughness(e, p, mat)
            self.extras(e, mat, plugin)
        elif k == "conductor":
            plugin = "roughconductor" if self.rough(p) else "conductor"
            e = o.obj("bsdf", plugin, mid)
            self.conductor(e, p)
            if plugin == "roughconductor":
                self.roughness(e, p, mat)
            self.extras(e, mat, plugin)
        elif k == "coated_diffuse" and pbrt3_additive(mat) is not None:
            e = self.pbrt3_additive_blend(mat, mid)
        elif k == "coated_diffuse" and _same(p.get("int_ior", 1.49), p.get("ext_ior", 1.000277)):
            # no index step, no Fresnel reflection: the coating is invisible (Mitsuba rejects equal indices)
            self.w.warn("approximated-material", f"{mat.name}: coating with equal indices written as diffuse")
            e = o.obj("bsdf", "diffuse", mid)
            self.color(e, "reflectance", p.get("reflectance"), 0.5)
        elif k == "coated_diffuse":
            plugin = "roughplastic" if self.rough(p) else "plastic"
            e = o.obj("bsdf", plugin, mid)
            self.color(e, "diffuse_reflectance", self.additive_diffuse(mat, plugin), 0.5)
            self.scalar(e, "int_ior", p.get("int_ior"), 1.49)
            self.scalar(e, "ext_ior", p.get("ext_ior"), 1.000277)
            self.color(e, "specular_reflectance", p.get("specular_reflectance"), 1.0)
            if plugin == "roughplastic":
                self.roughness(e, p, mat, isotropic_only=True)
            self.extras(e, mat, plugin)
        elif k == "coated_conductor":
            inner_rough = self.rough(p)
            cond = o.obj("bsdf", "roughconductor" if inner_rough else "conductor")
            self.conductor(cond, p)
            if inner_rough:
                self.roughness(cond, p, mat)
            if v3:
                self.w.warn("approximated-material", f"{mat.name}: coated conductor written as its conductor "
                            "(Mitsuba 3 has no coating)")
                cond.attrs["id"] = mid
                return cond
            coat_rough = not _is_zero(p.get("coat_alpha"))
            e = o.obj("bsdf", "roughcoating" if coat_rough else "coating", mid)
            self.scalar(e, "int_ior", p.get("int_ior", 1.5), 1.5046)     # canonical default 1.5
            if coat_rough:
                self.scalar(e, "alpha", p.get("coat_alpha"), 0.1)
            self.scalar(e, "thickness", p.get("thickness"), 1.0)
            e.add(cond)
        elif k == "diffuse_transmission":
            if v3:
                self.w.warn("approximated-material", f"{mat.name}: diffuse transmission written as diffuse "
                            "reflectance (Mitsuba 3 has no difftrans)")
                e = o.obj("bsdf", "diffuse", mid)
                self.color(e, "reflectance", p.get("reflectance"), 0.5)
            else:
                e = o.obj("bsdf", "difftrans", mid)
                self.color(e, "transmittance", p.get("transmittance", 0.25), 0.5)   # canonical default 0.25
                if not _is_zero(p.get("reflectance")) and not _same(p.get("reflectance"), 0.0):
                    self.w.warn("approximated-material", f"{mat.name}: difftrans has no reflectance; dropped")
        elif k == "mix" and self._null_first(mat):
            # a mix of nothing (an index-matched interface) and X by weight w is an opacity mask
            # of X with opacity w, a plugin of both versions; 0.6 has no null BSDF to blend (its
            # stand-in, a dielectric of IOR 1/1, renders differently in Mitsuba 3: luxcore
            # simple-mat's cut-out panel, bench/explanations.py)
            e = o.obj("bsdf", "mask", mid)
            self.scalar(e, "opacity", p.get("weight", 0.5), 0.5)
            e.add(o.ref(kids[1]))
        elif k == "mix":
            e = o.obj("bsdf", "blendbsdf", mid)
            w = p.get("weight", 0.5)
            if isinstance(w, (tuple, list)):
                self.w.warn("approximated-material", f"{mat.name}: colour mix weight averaged")
                w = float(np.mean(w))
            self.scalar(e, "weight", w)          # always written: Mitsuba 3 requires it
            e.add(*[o.ref(c) for c in kids[:2]])
        elif k == "mask":
            e = o.obj("bsdf", "mask", mid)
            self.scalar(e, "opacity", p.get("opacity", 1.0), 0.5)
            e.add(*[o.ref(c) for c in kids[:1]])
        elif k == "bump":
            h, scale = p.get("height"), p.get("scale", 1.0)
            folded = self.bump_scale_fold(h)
            if folded is not None and isinstance(scale, (int, float)):
                h, scale = folded[0], scale * folded[1]       # bumpmap has its own scale
            if not isinstance(h, TextureRef) or h.name not in self.w.tex_ids:
                self.w.warn("approximated-material", f"{mat.name}: bump height not writable; bump dropped")
                e = o.obj("bsdf", "blendbsdf", mid)      # the bare child under this name (weight 0)
                e.add(o.float("weight", 0.0), *[o.ref(c) for c in kids[:1] * 2])
                return e
            e = o.obj("bsdf", "bumpmap", mid)
            e.add(o.ref(self.w.tex_ids[h.name]))
            if isinstance(scale, (int, float)) and scale != 1.0:
                e.add(o.float("scale", scale))
            e.add(*[o.ref(c) for c in kids[:1]])
        elif k == "normal_map":
            e = o.obj("bsdf", "normalmap", mid)
            n = p.get("normal")
            if isinstance(n, TextureRef) and n.name in self.w.tex_ids:
                e.add(o.ref(self.w.tex_ids[n.name], "normalmap"))
            else:
                self.w.warn("approximated-material", f"{mat.name}: normal map texture not writable")
            e.add(*[o.ref(c) for c in kids[:1]])
        elif k == "two_sided":
            e = o.obj("bsdf", "twosided", mid)
            e.add(*[o.ref(c) for c in kids[:2]])
        elif k == "principled" and v3:
            e = o.obj("bsdf", "principled", mid)
            for src, dst, default in (("base_color", "base_color", 0.5), ("roughness", "roughness", 0.5),
                                      ("metallic", "metallic", 0.0), ("specular", "specular", 0.5),
                                      ("ior", "eta", None), ("transmission", "spec_trans", 0.0),
                                      ("anisotropic", "anisotropic", 0.0), ("sheen", "sheen", 0.0),
                                      ("clearcoat", "clearcoat", 0.0)):
                if src == "base_color":
                    self.color(e, dst, p.get(src, 0.8), default)     # canonical default 0.8
                else:
                    self.scalar(e, dst, p.get(src), default)
        elif k == "principled":
            self.w.warn("approximated-material", f"{mat.name}: principled written as roughplastic (0.6 has none)")
            e = o.obj("bsdf", "roughplastic", mid)
            self.color(e, "diffuse_reflectance", p.get("base_color", 0.8), 0.5)
        elif k == "measured" and v3:
            e = o.obj("bsdf", "measured", mid)
            e.add(o.string("filename", p.get("filename", "")))
        elif k == "interface":
            e = o.obj("bsdf", "null", mid) if v3 else o.obj("bsdf", "dielectric", mid).add(
                o.float("int_ior", 1.0), o.float("ext_ior", 1.0))
        elif mat.source is not None and mat.source.format.startswith("mitsuba"):
            e = record_element(o, mat.source)
            e.attrs["id"] = mid
            self._fix_refs(e)
        else:
            self.w.warn("approximated-material", f"{mat.name}: {k} material written as a grey diffuse")
            e = o.obj("bsdf", "diffuse", mid)
        return e

    def _null_first(self, mat) -> bool:
        """A two-child mix whose first child (weight 0) is an interface (LuxCore/pbrt ``null``,
        Mitsuba 3 ``null``) and whose weight is a float or a texture."""
        mats = self.w.scene.materials
        kids = [mats.get(c) for c in mat.children[:2]]
        return (len(kids) == 2 and kids[0] is not None and kids[0].kind == "interface"
                and (kids[1] is None or kids[1].kind != "interface")
                and isinstance(mat.params.get("weight", 0.5), (int, float, TextureRef)))

    def bump_scale_fold(self, h):
        """(inner texture, float factor) when bump height ``h`` is a scale texture of a texture by a
        constant float (a LuxRender/LuxCore ``bumpmap-scale`` constant included), else None."""
        t = self.w.scene.textures.get(h.name) if isinstance(h, TextureRef) else None
        if t is None or t.kind != "scale":
            return None
        a, b = self.w.constant_of(t.params.get("tex", 1.0)), self.w.constant_of(t.params.get("scale", 1.0))
        if not isinstance(a, TextureRef):
            a, b = b, a
        if isinstance(a, TextureRef) and isinstance(b, (int, float)):
            return a, float(b)
        return None

    def _fix_refs(self, e):
        for c in e.children:
            if c.tag == "ref":
                c.attrs["id"] = self.w.mat_ids.get(c.attrs["id"], self.w.tex_ids.get(c.attrs["id"], c.attrs["id"]))
            self._fix_refs(c)

    def pbrt3_additive_blend(self, mat, mid: str) -> E:
        """pbrt-v3 plastic / uber (a Lambert lobe and a dielectric GGX lobe ADDED, the plastic's
        Fresnel with swapped indices) as ``blendbsdf`` (weight a: ``(1 - a) diffuse(kd') + a
        roughconductor(eta n, k 0)``, core.material_forms / formulas.fresnel.pbrt3_additive_as_mix).
        Mitsuba 3's conductor Fresnel with eta 1/1.5, k 0 is the dielectric one with total
        reflection past 41.8 deg (checked: its smooth conductor's sampled weight equals
        fresnel.conductor_reflectance to 1e-6 at 0-80 deg, 1.0 from 42 deg).  As roughplastic
        (a coating, no total reflection, the diffuse raised by fresnel.additive_to_coated_diffuse)
        killeroo-simple's kangaroos rendered too dark at grazing half-angles."""
        a, lambert, spec = additive_split(mat, "Mitsuba blendbsdf", "diffuse and roughconductor", self.w.warn)
        if a == 0.0:
            return self.material(lambert, mid)
        e = self.out.obj("bsdf", "blendbsdf", mid)
        e.add(self.out.float("weight", a), self.material(lambert, ""), self.material(spec, ""))
        return e

    def additive_diffuse(self, mat, plugin):
        """The diffuse reflectance to write for a coated_diffuse.  A pbrt ``plastic``/``uber``
        is additive (Kd Lambert + Ks microfacet); Mitsuba's plastic attenuates its diffuse
        base by the coat's transmission in and out: the reflectance is raised so the
        hemispherical-average diffuse albedo stays pbrt's Kd (fresnel.additive_to_coated_diffuse)."""
        p, src = mat.params, mat.source
        kd = p.get("reflectance")
        if src is None or not src.format.startswith("pbrt") or src.type not in ("plastic", "uber"):
            return kd
        if kd is None:
            kd = MATERIAL_PARAMS.get("coated_diffuse", {}).get("reflectance", 0.5)
        if isinstance(kd, TextureRef):
            self.w.warn("approximated-material", f"{mat.name}: pbrt {src.type} textured Kd written as it is "
                        "(the coat's Fresnel darkening of the diffuse part is not compensated)")
            return p.get("reflectance")
        try:
            eta = fresnel.ior_value(p.get("int_ior", 1.5)) / fresnel.ior_value(p.get("ext_ior", 1.0))
        except (KeyError, TypeError, ValueError):
            return p.get("reflectance")
        alpha = 0.0
        if plugin == "roughplastic":
            # the rough coat transmits less and reflects less back inside: its own averages
            alpha = p.get("alpha_u", MATERIAL_PARAMS.get("coated_diffuse", {}).get("alpha_u"))
            if isinstance(alpha, TextureRef) or alpha is None:
                self.w.warn("approximated-material", f"{mat.name}: textured roughness; the diffuse "
                            "compensation uses a smooth coat")
                alpha = 0.0
        nonlinear = False                      # the source is pbrt: no Mitsuba 'nonlinear' extra is written
        kd3 = np.broadcast_to(np.asarray(kd, float), (3,))
        r = np.asarray(fresnel.additive_to_coated_diffuse(kd3, eta, float(alpha), nonlinear), dtype=np.float64)
        gain = float(fresnel.additive_to_coated_diffuse(1.0, eta, float(alpha), nonlinear))
        self.w.warn("approximated-material", f"{mat.name}: pbrt {src.type} (additive Kd + Ks) written as {plugin}; "
                    f"diffuse reflectance raised x{gain:.4g} (coat eta {eta:.4g}, alpha {float(alpha):.4g}) "
                    "so its hemispherical-average albedo matches Kd (compensation of the coat's Fresnel "
                    "transmission in and out, fresnel.additive_to_coated_diffuse)")
        if np.max(r) > 1.0:
            self.w.warn("approximated-material", f"{mat.name}: compensated diffuse reflectance "
                        f"{tuple(round(float(x), 4) for x in r)} clamped to 1 (Kd above what the coat lets out)")
            r = np.minimum(r, 1.0)
        return tuple(float(x) for x in r)

    def conductor(self, e, p):
        preset, eta, k = p.get("preset"), p.get("eta"), p.get("k")
        named = isinstance(eta, Spectrum) and eta.name.startswith("metal-") and eta.name.endswith("-eta")
        if preset and preset != "none" and (eta is None or named):
            e.add(self.out.string("material", preset))
        elif named and isinstance(k, Spectrum) and k.name == eta.name[:-4] + "-k":
            e.add(self.out.string("material", eta.name[6:-4]))
        elif eta is None and k is None:
            if preset != "none":
                e.add(self.out.string("material", "none"))   # canonical: no data = perfect mirror
        else:
            self.color(e, "eta", eta)
            self.color(e, "k", k)
        self.color(e, "specular_reflectance", p.get("specular_reflectance"), 1.0)

    # --- media -------------------------------------------------------------------
    def medium(self, med, mid: str) -> E:
        o, p = self.out, med.params
        if med.kind == "homogeneous":
            e = o.obj("medium", "homogeneous", mid)
            scale = p.get("scale", 1.0)
            rt = self.w.resolve_tex
            if "sigma_t" in p:
                st, al = rt(p["sigma_t"]), rt(p.get("albedo"))
            else:
                sa, ss = rt(p.get("sigma_a", 1.0)), rt(p.get("sigma_s", 1.0))
                if isinstance(sa, TextureRef) or isinstance(ss, TextureRef):
                    self.w.warn("approximated-material", f"medium {med.name!r}: textured coefficients written grey")
                    sa = 0.5 if isinstance(sa, TextureRef) else sa
                    ss = 0.5 if isinstance(ss, TextureRef) else ss
                if isinstance(sa, Spectrum) or isinstance(ss, Spectrum):
                    self.w.warn("approximated-spectrum", f"medium {med.name!r}: spectral coefficients reduced to RGB")
                    sa = spectra.to_rgb(sa, mode="unbounded") if isinstance(sa, Spectrum) else sa
                    ss = spectra.to_rgb(ss, mode="unbounded") if isinstance(ss, Spectrum) else ss
                # sigma_t + albedo: the form both Mitsuba 3 and 0.6 read (3 has no sigma_a/sigma_s)
                a, s_ = np.asarray(sa, float), np.asarray(ss, float)
                st_a = a + s_
                al_a = np.divide(s_, st_a, out=np.zeros_like(st_a), where=st_a > 0)
                if np.any(al_a > 1) or np.any(al_a < 0):
                    self.w.warn("approximated-material", f"medium {med.name!r}: albedo outside [0, 1] clamped")
                    al_a = np.clip(al_a, 0.0, 1.0)
                st, al = _grey_or_tuple(st_a), _grey_or_tuple(al_a)
            if isinstance(st, tuple) and max(st) > 1.0 and isinstance(scale, (int, float)):
                # Mitsuba 3 bounds RGB values to [0, 1]: carry the magnitude in the medium's scale
                peak = max(st)
                st, scale = tuple(x / peak for x in st), scale * peak
            self.color(e, "sigma_t", st, 1.0)
            self.color(e, "albedo", al, 0.75)
            if isinstance(scale, (int, float)) and scale != 1.0:
                e.add(o.float("scale", scale))
            if p.get("preset"):
                if o.v3:
                    self.w.warn("unsupported-feature", f"medium preset {p['preset']!r} dropped (Mitsuba 3 has none)")
                else:
                    e.add(o.string("material", p["preset"]))
        elif med.source is not None and med.source.format.startswith("mitsuba"):
            e = record_element(o, med.source, skip=("_phase",))
            e.attrs["id"] = mid
            return e
        else:
            self.w.warn("unsupported-feature", f"medium {med.name!r} ({med.kind}) not written")
            return None
        g = p.get("g")
        if isinstance(g, (tuple, list)):
            self.w.warn("approximated-material", f"medium {med.name!r}: per-channel g averaged (Mitsuba's hg "
                        "has one)")
            g = float(np.mean(g))
        if isinstance(g, (int, float)) and g != 0:
            e.add(o.obj("phase", "hg").add(o.float("g", g)))
        elif p.get("phase") == "rayleigh":
            e.add(o.obj("phase", "rayleigh"))
        return e


def _grey_or_tuple(x: np.ndarray):
    """A float when every channel is equal (Mitsuba 3 reads grey floats unbounded), else an RGB tuple."""
    x = np.atleast_1d(np.asarray(x, float))
    return float(x[0]) if np.all(x == x[0]) else tuple(float(y) for y in x)


__all__ = ["MaterialWriter"]
