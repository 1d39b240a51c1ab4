"""Canonical material forms shared by writers and the Blender view (bpy-free, no syntax).

pbrt-v3 ``plastic`` / ``uber`` are read as ``coated_diffuse`` (the canonical reading, with the
pbrt-v3 record), but pbrt-v3 ADDS a Lambert lobe and a dielectric GGX lobe (no coating) and its
plastic's Fresnel has swapped indices (pbrt-v3 issue #210: total reflection past a 41.8 deg
half-angle).  :func:`pbrt3_additive` recognises such a material and derives the exact two-lobe
form ``(1 - a) diffuse(kd') + a conductor(eta n, k 0)`` (formulas.fresnel.pbrt3_additive_as_mix);
:func:`additive_lobes` gives the two lobes as canonical materials.  Used by the LuxCore,
LuxRender and Mitsuba writers and by the Blender builder's node view (importers/shading.py)."""
from __future__ import annotations

from .scene import MATERIAL_PARAMS, Material, Spectrum, TextureRef


def pbrt3_additive(mat):
    """(amount, kd', n, exact) of formulas.fresnel.pbrt3_additive_as_mix for a coated_diffuse
    read from a pbrt-v3 ``plastic`` or ``uber`` (the record says which) with constant Kd, Ks and
    roughness; else None (a textured parameter keeps the coated form)."""
    src = mat.source
    if mat.kind != "coated_diffuse" or src is None or src.format != "pbrt-v3" or src.type not in ("plastic", "uber"):
        return None
    p = mat.params
    vals = [p.get("reflectance", MATERIAL_PARAMS["coated_diffuse"]["reflectance"]),
            p.get("specular_reflectance", 1.0), p.get("int_ior", 1.5), p.get("alpha_u", 0.0), p.get("alpha_v", 0.0)]
    if any(isinstance(v, TextureRef) for v in vals):
        return None
    from .formulas import fresnel as fresnel_f
    from .formulas import spectra
    kd, ks = (spectra.to_rgb(v) if isinstance(v, Spectrum) else v for v in vals[:2])
    a, kd2, n, exact = fresnel_f.pbrt3_additive_as_mix(kd, ks, float(vals[2]), swapped=src.type == "plastic")
    if abs(n - 1.0) < 1e-12:        # index 1 (caustic-glass's uber): no specular lobe at all, F = 0
        a, kd2 = 0.0, fresnel_f.pbrt3_additive_as_mix(kd, 0.0)[1]
    return a, kd2, n, exact


def additive_lobes(mat, additive, spectral_eta: bool = False):
    """The two canonical lobes of :func:`pbrt3_additive`: (Lambert diffuse, k = 0 conductor with
    the material's own alphas and distribution).  ``spectral_eta``: n and k as flat Spectra
    (written exactly as a luxpop .nk file by the LuxRender writer, whose fresnelcolor cannot say
    n < 1); else RGB triples."""
    _, kd2, n, _ = additive
    p = mat.params
    eta, k = (n, n, n), (0.0, 0.0, 0.0)
    if spectral_eta:
        import numpy as np
        wl = np.array([300.0, 900.0])
        eta, k = Spectrum(wl, np.array([n, n])), Spectrum(wl, np.zeros(2))
    lambert = Material(mat.name + "_lambert", "diffuse", {"reflectance": kd2})
    spec = Material(mat.name + "_specular", "conductor",
                    {"eta": eta, "k": k, "alpha_u": p.get("alpha_u", 0.0), "alpha_v": p.get("alpha_v", p.get("alpha_u", 0.0)),
                     "distribution": p.get("distribution", "ggx")})
    return lambert, spec


def additive_warning(mat, n, exact, target: str, lobes: str) -> str | None:
    """The approximated-material message for a written :func:`pbrt3_additive` form (None for
    index 1: the diffuse lobe alone is exact)."""
    if n == 1.0:
        return None
    why = ": pbrt-v3 plastic's swapped Fresnel, as seen from its normals' side" if mat.source.type == "plastic" else ""
    return (f"pbrt-v3 {mat.source.type} {mat.name!r} written as {target} mix of {lobes} (n {n:.4g}, k 0{why})"
            + ("" if exact else "; Ks not grey or Kd + Ks > 1: its tint dropped, Kd clamped"))


def additive_split(mat, target: str, lobes: str, warn) -> tuple:
    """``(a, lambert, spec)`` of a pbrt-v3 plastic/uber canonical material for a writer or view
    that shows it as a mix of its two lobes (:func:`pbrt3_additive`, :func:`additive_lobes`),
    warning ``warn("approximated-material", message)`` as :func:`additive_warning` says."""
    additive = pbrt3_additive(mat)
    a, _, n, exact = additive
    lambert, spec = additive_lobes(mat, additive)
    msg = additive_warning(mat, n, exact, target, lobes)
    if msg:
        warn("approximated-material", msg)
    return a, lambert, spec


__all__ = ["pbrt3_additive", "additive_lobes", "additive_warning", "additive_split"]
