"""Fresnel reflectance of conductors and dielectrics; artist-friendly metal parameters.

Facts:

* Unpolarised Fresnel reflectance of a conductor with complex relative index
  ``eta + i k`` (Born & Wolf, Principles of Optics, sec. 14.2; the form used in
  pbrt-v3 ``FrConductor``).  At normal incidence
  ``R0 = ((eta - 1)^2 + k^2) / ((eta + 1)^2 + k^2)``.
* Dielectric reflectance (pbrt-v3 ``FrDielectric``): s and p amplitudes from Snell's
  law; total internal reflection gives 1.  ``R0 = ((eta - 1)/(eta + 1))^2``.
* Gulbrandsen 2014, "Artist Friendly Metallic Fresnel", JCGT 3(4): reflectivity
  ``r`` (= R0) and edge tint ``g`` give
  ``n = g (1 - r)/(1 + r) + (1 - g) (1 + sqrt r)/(1 - sqrt r)`` and
  ``k = sqrt((r (n + 1)^2 - (n - 1)^2) / (1 - r))``; the inverse is
  ``r = R0(n, k)``, ``g = (n_max - n)/(n_max - n_min)`` with
  ``n_min = (1 - r)/(1 + r)``, ``n_max = (1 + sqrt r)/(1 - sqrt r)``.
  The parameterisation covers ``n_min <= eta <= n_max`` (the physical k >= 0 range
  is ``(1 - sqrt r)/(1 + sqrt r) <= eta <= n_max``, slightly wider): every Mitsuba
  conductor preset is inside it except potassium (K) at a third of its samples.
* Blender's Metallic/Principled BSDF "F82 tint" model: base colour = F0 and the
  tint is the ratio of the reflectance at cos = 1/7 (82 degrees) to Schlick's
  ``F0 + (1 - F0)(1 - 1/7)^5`` (Blender manual, Metallic BSDF; Kutz et al. 2021,
  "Novel aspects of the Adobe Standard Material").

Hard cases handled: k = 0, eta = 1 (R0 = 0, g defined as 0), r = 0 (n = 1, k = 0),
r = 1 (clamped to ``R_MAX = 1 - 1e-7``: finite n and k, reflectance error <= 1e-7).
Every function is elementwise on floats, tuples or numpy arrays.
"""
from __future__ import annotations

import numpy as np

R_MAX = 1.0 - 1e-7

#: Mitsuba's named dielectric IORs (Mitsuba 0.6 and 3 docs, "dielectric": table of
#: "Interior/exterior IOR presets", values at 589 nm / as listed there).
IOR_PRESETS = {
    "vacuum": 1.0, "helium": 1.00004, "hydrogen": 1.00013, "air": 1.00028,
    "carbon dioxide": 1.00045, "water": 1.3330, "acetone": 1.36, "ethanol": 1.361,
    "carbon tetrachloride": 1.461, "glycerol": 1.4729, "benzene": 1.501,
    "silicone oil": 1.52045, "bromine": 1.661, "water ice": 1.31, "fused quartz": 1.458,
    "pyrex": 1.470, "acrylic glass": 1.49, "polypropylene": 1.49, "bk7": 1.5046,
    "sodium chloride": 1.544, "amber": 1.55, "pet": 1.5750, "diamond": 2.419,
}


def ior_value(v) -> float:
    """A Mitsuba IOR given as a number or a preset name -> float.  Unknown names raise KeyError."""
    if isinstance(v, str):
        return IOR_PRESETS[v.strip().lower()]
    return float(v)


def _out(x, like):
    if isinstance(like, tuple):
        return tuple(float(v) for v in np.ravel(x))
    return float(x) if np.ndim(like) == 0 else x


def conductor_r0(eta, k):
    """Normal-incidence reflectance ``((eta-1)^2 + k^2)/((eta+1)^2 + k^2)``.
    Domain eta >= 0, k >= 0 (denominator >= 1).  Exact to 2 ulp."""
    n = np.asarray(eta, dtype=np.float64)
    kk = np.asarray(k, dtype=np.float64)
    r = ((n - 1.0) ** 2 + kk * kk) / ((n + 1.0) ** 2 + kk * kk)
    return _out(r, eta)


def conductor_reflectance(cos_theta, eta, k):
    """Unpolarised conductor Fresnel reflectance at incidence cosine ``cos_theta``.

    pbrt-v3 ``FrConductor`` form: ``a^2 + b^2 = sqrt((eta^2 - k^2 - sin^2)^2 + 4 eta^2 k^2)``,
    ``Rs = (a2b2 + cos^2 - 2 a cos)/(a2b2 + cos^2 + 2 a cos)``,
    ``Rp = Rs (cos^2 a2b2 + sin^4 - 2 a cos sin^2)/(cos^2 a2b2 + sin^4 + 2 a cos sin^2)``,
    ``R = (Rs + Rp)/2``.  Domain cos in [0, 1], eta, k >= 0; cos = 0 gives 1.
    Error <= 1e-11 absolute against a complex-arithmetic evaluation for eta, k in
    [0.01, 100] (measured 6.9e-12 at eta = k = 100, grazing; tested).
    """
    c = np.clip(np.asarray(cos_theta, dtype=np.float64), 0.0, 1.0)
    n = np.asarray(eta, dtype=np.float64)
    kk = np.asarray(k, dtype=np.float64)
    c2 = c * c
    s2 = 1.0 - c2
    t0 = n * n - kk * kk - s2
    a2b2 = np.sqrt(t0 * t0 + 4.0 * n * n * kk * kk)
    a = np.sqrt(np.maximum(0.5 * (a2b2 + t0), 0.0))
    t1 = a2b2 + c2
    t2 = 2.0 * c * a
    with np.errstate(invalid="ignore", divide="ignore"):
        rs = np.where(t1 + t2 > 0, (t1 - t2) / np.where(t1 + t2 > 0, t1 + t2, 1.0), 1.0)
        t3 = c2 * a2b2 + s2 * s2
        t4 = t2 * s2
        rp = rs * np.where(t3 + t4 > 0, (t3 - t4) / np.where(t3 + t4 > 0, t3 + t4, 1.0), 1.0)
    return _out(0.5 * (rs + rp), eta if np.ndim(eta) else cos_theta)


def conductor_reflectance_complex(cos_theta, eta, k):
    """Reference evaluation with complex Snell's law (for tests; same domain)."""
    c = np.clip(np.asarray(cos_theta, dtype=np.float64), 0.0, 1.0)
    m = np.asarray(eta, dtype=np.float64) + 1j * np.asarray(k, dtype=np.float64)
    s2 = 1.0 - c * c
    ct = np.sqrt(m * m - s2) / m                      # cos of the refracted angle times ...
    rs = (c - m * ct) / (c + m * ct)
    rp = (m * c - ct) / (m * c + ct)
    return 0.5 * (np.abs(rs) ** 2 + np.abs(rp) ** 2)


def dielectric_reflectance(cos_theta_i, eta):
    """Unpolarised dielectric Fresnel reflectance (pbrt-v3 ``FrDielectric``), ``eta`` =
    transmitted/incident IOR ratio.  cos < 0 means the ray is inside (eta inverted).
    eta = 1 gives exactly 0 for every angle (no division by zero: the denominators
    are >= cos_i + cos_t > 0 except at grazing, where R = 1).  Total internal
    reflection gives 1.  Error <= 2e-16 relative away from grazing."""
    ci = np.clip(np.asarray(cos_theta_i, dtype=np.float64), -1.0, 1.0)
    e = np.asarray(eta, dtype=np.float64)
    e = np.where(ci < 0, 1.0 / e, e)
    ci = np.abs(ci)
    s2t = (1.0 - ci * ci) / (e * e)
    tir = s2t >= 1.0
    ct = np.sqrt(np.maximum(1.0 - s2t, 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        d_par = e * ci + ct
        d_perp = ci + e * ct
        r_par = np.where(d_par > 0, (e * ci - ct) / np.where(d_par > 0, d_par, 1.0), 1.0)
        r_perp = np.where(d_perp > 0, (ci - e * ct) / np.where(d_perp > 0, d_perp, 1.0), 1.0)
    r = np.where(tir, 1.0, 0.5 * (r_par * r_par + r_perp * r_perp))
    r = np.where(e == 1.0, 0.0, r)          # index-matched: exactly no reflection (no rounding residue)
    return _out(r, cos_theta_i if np.ndim(cos_theta_i) else eta)


def dielectric_r0(ior, ext_ior=1.0):
    """``((n - 1)/(n + 1))^2`` with n = ior/ext_ior; IOR 1 -> 0."""
    n = np.asarray(ior, dtype=np.float64) / np.asarray(ext_ior, dtype=np.float64)
    return _out(((n - 1.0) / (n + 1.0)) ** 2, ior)


def ior_from_r0(r0):
    """Inverse of :func:`dielectric_r0` for n >= 1: ``(1 + sqrt R0)/(1 - sqrt R0)``;
    R0 clamped to [0, R_MAX] so the result is finite (<= 4e7)."""
    s = np.sqrt(np.clip(np.asarray(r0, dtype=np.float64), 0.0, R_MAX))
    return _out((1.0 + s) / (1.0 - s), r0)


# --- artist-friendly parameters (Gulbrandsen 2014) ---------------------------

def gulbrandsen_to_eta_k(reflectivity, edge_tint):
    """(r, g) -> (eta, k), Gulbrandsen 2014 eqs. as in the module docstring.
    r clamped to [0, R_MAX], g to [0, 1]; the radicand of k is clamped at 0
    (it is >= 0 mathematically, rounding can make it -1e-17).  Finite everywhere."""
    r = np.clip(np.asarray(reflectivity, dtype=np.float64), 0.0, R_MAX)
    g = np.clip(np.asarray(edge_tint, dtype=np.float64), 0.0, 1.0)
    sr = np.sqrt(r)
    n = g * (1.0 - r) / (1.0 + r) + (1.0 - g) * (1.0 + sr) / (1.0 - sr)
    k = np.sqrt(np.maximum(r * (n + 1.0) ** 2 - (n - 1.0) ** 2, 0.0) / (1.0 - r))
    return _out(n, reflectivity), _out(k, reflectivity)


def eta_k_to_gulbrandsen(eta, k):
    """(eta, k) -> (r, g), the inverse of :func:`gulbrandsen_to_eta_k`.
    eta = 1, k = 0 (r = 0, n_min = n_max) gives g = 0.  Round trip eta to 1e-9
    relative, k to 1e-7 relative + 2e-7 absolute (k comes from a square root of a
    difference: k ~ 0 keeps only sqrt(eps)), for r <= 0.999 and eta >= n_min (tested); for r -> 1 n_max grows
    as 4/(1 - r) and precision falls as (1 - r)^-1 * 1e-16.  Below n_min (not a
    metal: e.g. eta = 0.01, k = 0) g is clipped to 1: r, the normal-incidence
    reflectance, is still kept exactly, the grazing tint is not."""
    n = np.asarray(eta, dtype=np.float64)
    r = np.asarray(conductor_r0(eta, k), dtype=np.float64)
    r = np.minimum(r, R_MAX)
    sr = np.sqrt(r)
    nmin = (1.0 - r) / (1.0 + r)
    nmax = (1.0 + sr) / (1.0 - sr)
    span = nmax - nmin
    with np.errstate(invalid="ignore", divide="ignore"):
        g = np.where(span > 1e-300, (nmax - n) / np.where(span > 1e-300, span, 1.0), 0.0)
    return _out(r, eta), _out(np.clip(g, 0.0, 1.0), eta)


def f82_tint(eta, k):
    """(eta, k) -> (F0, tint) for Blender's F82-tint metal model.

    ``F0 = R(1)``, ``tint = R(1/7) / (F0 + (1 - F0)(6/7)^5)`` (see module docstring),
    clamped to [0, 1] as Blender clamps the Specular Tint colour.  The F82 model
    then reproduces the exact Fresnel curve at 0 and 82 degrees; in between the
    difference is a modelling approximation (<= 0.02 for Au/Ag/Cu/Al, tested).
    """
    f0 = np.asarray(conductor_reflectance(1.0, np.asarray(eta, float), np.asarray(k, float)))
    f82 = np.asarray(conductor_reflectance(1.0 / 7.0, np.asarray(eta, float), np.asarray(k, float)))
    schlick = f0 + (1.0 - f0) * (6.0 / 7.0) ** 5
    return _out(f0, eta), _out(np.clip(f82 / schlick, 0.0, 1.0), eta)


def f82_reflectance(cos_theta, f0, tint):
    """Reflectance of the F82-tint model (Kutz et al. 2021, as used by Blender):
    ``Schlick(F0, c) - c (1 - c)^6 b`` with ``b = Schlick(F0, 1/7)(1 - tint) / ((1/7)(6/7)^6)``,
    so that ``R(1/7) = tint * Schlick(F0, 1/7)``.  Used to test :func:`f82_tint`."""
    c = np.asarray(cos_theta, dtype=np.float64)
    f0 = np.asarray(f0, dtype=np.float64)
    t = np.asarray(tint, dtype=np.float64)
    cb = 1.0 / 7.0
    s_b = f0 + (1.0 - f0) * (1.0 - cb) ** 5
    b = s_b * (1.0 - t) / (cb * (1.0 - cb) ** 6)
    return f0 + (1.0 - f0) * (1.0 - c) ** 5 - c * (1.0 - c) ** 6 * b


# --- pbrt-v1 / LuxRender / LuxCore reflectance-to-(eta, k) approximation -----

def fresnel_approx_eta_k(reflectance):
    """Colour ``Fr`` -> (eta, k) as pbrt-v1 ``FresnelApproxEta``/``FresnelApproxK`` (reflection.h),
    used by LuxRender 1.x ``shinymetal`` and LuxCore ``fresnelcolor``:
    ``Fr' = clamp(Fr, 0, 0.999)``, ``eta = (1 + sqrt Fr')/(1 - sqrt Fr')``,
    ``k = 2 sqrt(Fr'/(1 - Fr'))``.  Each alone reproduces R0 = Fr (eta with k = 0),
    together they give a higher R0 -- that is the renderers' own behaviour, kept as is.
    Finite on all input (the clamp); exact to 2 ulp.  Inverse: :func:`fresnel_approx_reflectance`."""
    r = np.clip(np.asarray(reflectance, dtype=np.float64), 0.0, 0.999)
    sr = np.sqrt(r)
    eta = (1.0 + sr) / (1.0 - sr)
    k = 2.0 * np.sqrt(r / (1.0 - r))
    return _out(eta, reflectance), _out(k, reflectance)


def fresnel_approx_reflectance(eta):
    """Inverse of the eta half of :func:`fresnel_approx_eta_k`: ``Fr = ((eta - 1)/(eta + 1))^2``
    (eta >= 1; below 1 it is clamped to 1, Fr = 0).  Exact to 2 ulp on [1, 1e6]."""
    e = np.maximum(np.asarray(eta, dtype=np.float64), 1.0)
    return _out(((e - 1.0) / (e + 1.0)) ** 2, eta)


def fresnel_approx_reflectance_for_r0(r0, iterations: int = 60):
    """The colour ``Fr`` whose :func:`fresnel_approx_eta_k` pair has normal-incidence reflectance
    ``r0`` -- what a LuxRender 1.x ``fresnelcolor`` texture must hold for a metal of given R0.

    Method: ``R0(eta(Fr), k(Fr))`` rises monotonically from 0 (Fr = 0) to 0.9995 (Fr = 0.999)
    (both eta and k increase with Fr), so a vectorised bisection on [0, 0.999] converges; 60
    halvings leave |dFr| < 1e-18.  r0 above the reachable maximum is clamped to it.  The edge
    tint (the reflectance at grazing angles) is not controlled: an approximation of the metal's
    Fresnel curve, exact at normal incidence (<= 1e-12 there, tested)."""
    target = np.asarray(r0, dtype=np.float64)
    lo, hi = np.zeros(target.shape), np.full(target.shape, 0.999)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        eta, k = fresnel_approx_eta_k(mid)
        above = np.asarray(conductor_r0(eta, k)) > target
        hi = np.where(above, mid, hi)
        lo = np.where(above, lo, mid)
    return _out(0.5 * (lo + hi), r0)


def principled_specular_to_f0(specular):
    """Disney / Blender Principled ``specular`` -> dielectric normal-incidence reflectance
    ``F0 = 0.08 specular`` (Burley 2012, "Physically-Based Shading at Disney", sec. 5.3:
    specular 0.5 is F0 = 4 %, IOR 1.5).  Domain specular in [0, 1] -> F0 in [0, 0.08].  Exact."""
    return _out(0.08 * np.asarray(specular, dtype=np.float64), specular)


#: Gauss-Legendre nodes on cos in [0, 1] for hemispherical Fresnel averages (256 points)
_GL_X, _GL_W = np.polynomial.legendre.leggauss(256)
_GL_MU, _GL_WMU = 0.5 * (_GL_X + 1.0), 0.5 * _GL_W


def diffuse_fresnel_reflectance(eta):
    """Hemispherical (cosine-weighted) average of the dielectric Fresnel reflectance,
    ``Fdr(eta) = 2 * integral_0^1 F(mu, eta) mu dmu``, ``eta`` = transmitted/incident IOR
    ratio (eta > 1: light arriving from the outside of a coat; 1/eta: from the inside).

    Source: the diffuse Fresnel reflectance of d'Eon & Irving 2011 ("A quantized-diffusion
    model", eq. 40 ff.) and Mitsuba's ``fresnel_diffuse_reflectance``, here by quadrature of
    :func:`dielectric_reflectance` instead of a polynomial fit.  Fdr(1.5) = 0.0920,
    Fdr(1/1.5) = 0.5963.  Identity used below: ``1 - Fdr(1/eta) = (1 - Fdr(eta)) / eta^2``.
    Domain eta > 0; eta = 1 gives 0.  Error <= 1e-7 (the identity holds to that)."""
    e = np.asarray(eta, dtype=np.float64)
    # below the critical cosine (eta < 1) F = 1 exactly: integrate it in closed form (mu_c^2)
    # and the smooth rest by Gauss-Legendre on [mu_c, 1]
    mu_c = np.sqrt(np.maximum(1.0 - e * e, 0.0))
    shape = (-1,) + (1,) * e.ndim
    mu = mu_c[None, ...] + (1.0 - mu_c[None, ...]) * _GL_MU.reshape(shape)
    wt = (1.0 - mu_c[None, ...]) * _GL_WMU.reshape(shape)
    f = np.asarray(dielectric_reflectance(mu, np.broadcast_to(e[None, ...], mu.shape)), dtype=np.float64)
    r = mu_c * mu_c + 2.0 * np.sum(wt * mu * f, axis=0)
    return _out(r, eta)


def _ggx_g1(cos_theta, alpha):
    """Smith G1 of the GGX (Trowbridge-Reitz) distribution: 2 / (1 + sqrt(1 + alpha^2 tan^2))."""
    c2 = np.clip(cos_theta * cos_theta, 1e-12, 1.0)
    return 2.0 / (1.0 + np.sqrt(1.0 + alpha * alpha * (1.0 - c2) / c2))


def rough_dielectric_albedos(alpha, eta, n_mu: int = 48, n_s: int = 40):
    """Single-scattering albedos of a rough (GGX, isotropic ``alpha``) dielectric interface,
    ``eta`` = transmitted/incident IOR ratio.  Returns ``(mu, t, r)``: cosines ``mu``
    (Gauss-Legendre nodes on [0, 1]), the directional transmittance ``t(mu)`` and
    reflectance ``r(mu)``, each ``E_m [F or (1 - F)(wi.m) * G1(wo)]`` over visible normals.

    Source: Heitz 2018, "Sampling the GGX distribution of visible normals" (JCGT 7(4)) for
    the visible-normal parameterisation; Walter et al. 2007 (rough dielectric); the same
    quantities Mitsuba 3's ``roughplastic`` tabulates for its coat (its
    ``eval_transmittance`` / ``eval_reflectance`` quadratures).  Deterministic midpoint
    quadrature with ``n_s^2`` visible normals per cosine (whole-array numpy).
    Domain: alpha in (0, 2], eta > 0.  Error: <= 3e-3 absolute on ``t`` and ``r`` against
    an 8x finer quadrature for alpha >= 0.01 (grazing mu converges slowest)."""
    a = float(alpha)
    e = float(eta)
    x, w = np.polynomial.legendre.leggauss(n_mu)
    mu = 0.5 * (x + 1.0)
    u = (np.arange(n_s) + 0.5) / n_s
    u1, u2 = np.meshgrid(u, u, indexing="ij")
    u1, u2 = u1.ravel()[None, :], u2.ravel()[None, :]
    sin_i = np.sqrt(1.0 - mu * mu)[:, None]
    cos_i = mu[:, None]
    # wi = (sin_i, 0, cos_i); visible-normal sampling in the stretched frame (Heitz 2018)
    vx, vz = a * sin_i, cos_i
    vn = np.sqrt(vx * vx + vz * vz)
    vx, vz = vx / vn, vz / vn
    # T1 = (0, 1, 0) (wi lies in the xz plane), T2 = Vh x T1 = (-vz, 0, vx)
    r = np.sqrt(u1)
    phi = 2.0 * np.pi * u2
    t1, t2 = r * np.cos(phi), r * np.sin(phi)
    s = 0.5 * (1.0 + vz)
    t2 = (1.0 - s) * np.sqrt(np.maximum(1.0 - t1 * t1, 0.0)) + s * t2
    tn = np.sqrt(np.maximum(1.0 - t1 * t1 - t2 * t2, 0.0))
    nx, ny, nz = -t2 * vz + tn * vx, t1 + 0.0 * vx, t2 * vx + tn * vz
    mx, my, mz = a * nx, a * ny, np.maximum(nz, 1e-9)
    mn = np.sqrt(mx * mx + my * my + mz * mz)
    mx, my, mz = mx / mn, my / mn, mz / mn
    c = np.clip(sin_i * mx + cos_i * mz, 1e-9, 1.0)             # wi . m
    f = np.asarray(dielectric_reflectance(c, e), dtype=np.float64)
    ro_z = 2.0 * c * mz - cos_i                                 # reflected wo . n
    refl = np.where(ro_z > 0, f * _ggx_g1(ro_z, a), 0.0)
    # refracted direction: wt = -wi/e + (c/e - sqrt(1 - (1 - c^2)/e^2)) m
    k = 1.0 - (1.0 - c * c) / (e * e)
    ct = np.sqrt(np.maximum(k, 0.0))
    to_z = -cos_i / e + (c / e - ct) * mz
    tran = np.where((k > 0) & (to_z < 0), (1.0 - f) * _ggx_g1(-to_z, a), 0.0)
    return mu, tran.mean(axis=1), refl.mean(axis=1), 0.5 * w


def _coat_averages(eta, alpha):
    """(Tbar, R_int): cosine-weighted average transmittance from the outside and the
    internal diffuse reflectance of a coat; smooth (alpha <= 0) from Fdr, else by quadrature."""
    if alpha is None or float(alpha) <= 0.0:
        return 1.0 - float(diffuse_fresnel_reflectance(eta)), float(diffuse_fresnel_reflectance(1.0 / eta))
    mu, t, _, w = rough_dielectric_albedos(alpha, eta)
    mu_i, _, r_i, w_i = rough_dielectric_albedos(alpha, 1.0 / eta)
    return float(2.0 * np.sum(w * mu * t)), float(2.0 * np.sum(w_i * mu_i * r_i))


def additive_to_coated_diffuse(kd, eta, alpha=0.0, nonlinear: bool = False):
    """Diffuse reflectance ``R`` for a Mitsuba ``plastic``/``roughplastic`` (a Lambertian
    base under a dielectric coat) whose cosine-weighted hemispherical-average diffuse
    albedo equals the albedo ``kd`` of an additive Lambert + specular model (pbrt-v3/v4
    ``plastic``, pbrt-v3 ``uber``: ``f = Kd/pi + Ks * microfacet``, no energy exchange).

    Mitsuba's diffuse lobe (Mitsuba 3 ``plastic``/``roughplastic`` docs; Weidlich & Wilkie
    2007) is ``R' t(wi) t(wo) / (pi eta^2)`` with ``R' = R / (1 - R_int)`` (linear, the
    default) or ``R / (1 - R R_int)`` (``nonlinear``).  Smooth coat: ``t = 1 - F``,
    ``R_int = Fdr(1/eta)``; rough coat: ``t`` and ``R_int`` of the rough interface
    (:func:`rough_dielectric_albedos`).  The cosine-weighted average albedo is
    ``R' Tbar^2 / eta^2`` (``Tbar = 2 int t mu dmu``); setting it to ``kd`` gives
    ``R = kd eta^2 (1 - R_int) / Tbar^2`` (linear; smooth: exactly ``kd / (1 - Fdr(eta))``
    by ``1 - Fdr(1/eta) = (1 - Fdr(eta))/eta^2``) or ``R = kd / (Tbar^2/eta^2 + kd R_int)``
    (nonlinear).  Inverse: :func:`coated_diffuse_to_additive`.

    Domain: kd in [0, 1], eta > 0 (eta = 1 smooth: R = kd), alpha >= 0 (GGX; 0 = smooth).
    R may exceed 1 (kd > 0.908 at eta 1.5 smooth, less when rough): the caller clamps and
    warns.  Error: the average is matched to <= 1e-3 relative for the smooth coat (Mitsuba
    fits Fdr_int by a polynomial), to the ~1% of the rough quadratures otherwise; the
    angular shape is not matched (the coat darkens grazing views, the additive model does not)."""
    k = np.asarray(kd, dtype=np.float64)
    tbar, rint = _coat_averages(float(eta), alpha)
    e2 = float(eta) ** 2
    r = k * e2 * (1.0 - rint) / (tbar * tbar) if not nonlinear else k / (tbar * tbar / e2 + k * rint)
    return _out(r, kd)


def coated_diffuse_to_additive(r, eta, alpha=0.0, nonlinear: bool = False):
    """Inverse of :func:`additive_to_coated_diffuse`: the hemispherical-average diffuse
    albedo of a Mitsuba plastic with diffuse reflectance ``r``:
    ``r Tbar^2 / (eta^2 (1 - R_int))`` (linear) or ``r Tbar^2 / (eta^2 (1 - r R_int))``
    (nonlinear).  Same source, domain (r in [0, 1]) and error as the forward function."""
    x = np.asarray(r, dtype=np.float64)
    tbar, rint = _coat_averages(float(eta), alpha)
    e2 = float(eta) ** 2
    k = x * tbar * tbar / (e2 * ((1.0 - rint) if not nonlinear else (1.0 - x * rint)))
    return _out(k, r)


# --- a conductor times a constant factor, as a plain conductor -----------------------------

def _albedo_nodes(n_mu):
    x, w = np.polynomial.legendre.leggauss(n_mu)
    mu = 0.5 * (x + 1.0)
    return mu, w * mu                                     # weights of int_0^1 f 2 mu dmu


def scaled_conductor_eta_k(eta, k, scale, n_mu: int = 64, n_grid: int = 257):
    """(eta', k') of a plain conductor standing for ``scale x F(eta, k)``, for targets whose
    conductor has no such factor (Mitsuba's ``specular_reflectance`` on ``conductor`` /
    ``roughconductor``, Mitsuba 3 docs: "optional factor that can be used to modulate the
    specular reflection component"; pbrt-v3 ``metal``, pbrt-v4 ``conductor``).

    The factor cannot be matched at every angle: ``scale F`` tends to ``scale`` at grazing
    incidence, every conductor's F to 1.  Rule, per channel: keep the hemispherical albedo
    ``A = int_0^1 F(mu) 2 mu dmu`` (the energy the lobe reflects) exactly, and
    (1) also the normal-incidence reflectance ``R0(eta', k') = scale R0(eta, k)`` when a member
    of that same-R0 family (``k'^2 = (R0'(eta'+1)^2 - (eta'-1)^2)/(1 - R0')``,
    ``(1 - sqrt R0')/(1 + sqrt R0') <= eta' <= (1 + sqrt R0')/(1 - sqrt R0')``) has albedo
    ``scale A`` (the one of least cosine-weighted squared error if several); (2) otherwise
    (typical for scale < 1, where even the family's smallest grazing rise reflects too much)
    the dielectric-like ``k' = 0``, ``eta' >= 1`` of albedo ``scale A`` (its albedo rises
    monotonically from 0 at eta' = 1), whose R0 is then a little low; (3) a target above the
    family's largest albedo (scale > 1) gets that member.  Quadrature: Gauss-Legendre with
    ``n_mu`` nodes; search: a geometric grid of ``n_grid`` points over eta', then bisection
    (albedo to 1e-12).

    Why albedo first (measured): veach-mis (Mitsuba 3 alone, 128x72, 64 spp, floor 33.81 dB, its
    plates Beckmann 0.3 x F as GGX of the same median cone, :func:`roughness.beckmann_to_ggx_alpha`):
    the factor kept exactly 27.67 dB, this rule 27.47, the unconstrained cosine-weighted L2 fit
    26.97, R0 kept with the L2-best member of its family 26.63 (albedo +7/+18/+22%), R0 kept with
    Gulbrandsen's edge tint (the Lux writers' rule) rms 0.14-0.18 against 0.055-0.077.

    Returns ``(eta', k', rms, r0_error)`` per channel: ``rms`` the cosine-weighted RMS
    difference of the reflectance curves (``sqrt int (F' - scale F)^2 2 mu dmu``) and the
    relative error of R0 (0 under (1)) -- the warning's figures.  E.g. veach-mis's plates
    (eta 0.20/0.92/1.10, k 3.91/2.45/2.14, scale 0.3): eta' 3.09/2.23/2.00, k' 0, rms
    0.057/0.075/0.078, R0 -9/-22/-27%.  Domain eta, k >= 0, scale >= 0.  Scale 1 returns eta, k
    unchanged (rms 0)."""
    n0, k0, s = np.broadcast_arrays(np.asarray(eta, dtype=np.float64), np.asarray(k, dtype=np.float64),
                                    np.asarray(scale, dtype=np.float64))
    shape = n0.shape
    n0, k0, s = n0.ravel(), k0.ravel(), np.maximum(s.ravel(), 0.0)
    mu, w = _albedo_nodes(n_mu)
    target = s[:, None] * conductor_reflectance(mu[None, :], n0[:, None], k0[:, None])
    a_t = (target * w).sum(-1)
    r = np.clip(s * np.asarray(conductor_r0(n0, k0)), 0.0, R_MAX)
    sr = np.sqrt(r)
    lo = np.maximum((1.0 - sr) / (1.0 + sr), 1e-9)
    ratio = np.log((1.0 + sr) / (1.0 - sr) / lo)

    def family(t):                                        # t (channels, m) -> eta', k' on R0' curve
        n = lo[:, None] * np.exp(ratio[:, None] * t)
        rr = r[:, None]
        return n, np.sqrt(np.maximum(rr * (n + 1.0) ** 2 - (n - 1.0) ** 2, 0.0) / (1.0 - rr))

    def curves(n, kk):
        return conductor_reflectance(mu[None, None, :], n[..., None], kk[..., None])

    def bisect(f, a, b, iters=60):                        # f increasing on [a, b] per channel
        for _ in range(iters):
            m = 0.5 * (a + b)
            up = f(m) > 0
            b, a = np.where(up, m, b), np.where(up, a, m)
        return 0.5 * (a + b)

    nc = len(r)
    t = np.broadcast_to(np.linspace(0.0, 1.0, n_grid), (nc, n_grid))
    fn, fk = family(t)
    fc = curves(fn, fk)
    alb = (fc * w).sum(-1) - a_t[:, None]                 # albedo minus target on the family
    err = ((fc - target[:, None, :]) ** 2 * w).sum(-1)
    # (1) crossings of the target albedo on the family: refine each by bisection, keep the best
    cross = np.signbit(alb[:, :-1]) != np.signbit(alb[:, 1:])
    best_t = np.full(nc, np.nan)
    best_e = np.full(nc, np.inf)
    for j in np.unique(np.nonzero(cross)[1]):
        rows = cross[:, j]
        sign = np.where(alb[:, j + 1] > alb[:, j], 1.0, -1.0)

        def f(tt):
            n_, k_ = family(tt[:, None])
            return sign * ((curves(n_, k_)[:, 0] * w).sum(-1) - a_t)

        tt = bisect(f, t[:, j].copy(), t[:, j + 1].copy())
        n_, k_ = family(tt[:, None])
        e = ((curves(n_, k_)[:, 0] - target) ** 2 * w).sum(-1)
        better = rows & (e < best_e)
        best_t, best_e = np.where(better, tt, best_t), np.where(better, e, best_e)
    found = np.isfinite(best_t)
    fam_n, fam_k = family(np.where(found, best_t, 0.0)[:, None])
    n, kk = fam_n[:, 0], fam_k[:, 0]
    # (3) above the family's largest albedo: that member
    top = ~found & (alb.max(-1) < 0)
    it = np.argmax(alb, axis=1)
    n = np.where(top, fn[np.arange(nc), it], n)
    kk = np.where(top, fk[np.arange(nc), it], kk)
    # (2) below: k' = 0, eta' >= 1 with the target albedo (bisection on ln eta' in [0, ln 1e4])
    low = ~found & ~top

    def g(le):
        return (conductor_reflectance(mu[None, :], np.exp(le)[:, None], 0.0) * w).sum(-1) - a_t

    le = bisect(g, np.zeros(nc), np.full(nc, np.log(1e4)))
    n, kk = np.where(low, np.exp(le), n), np.where(low, 0.0, kk)
    kk = np.where(kk < 1e-6, 0.0, kk)                    # the dielectric end: sqrt of rounding
    same = np.abs(s - 1.0) < 1e-12                        # no factor: the conductor itself
    n, kk = np.where(same, n0, n), np.where(same, k0, kk)
    f = conductor_reflectance(mu[None, :], n[:, None], kk[:, None])
    rms = np.sqrt(((f - target) ** 2 * w).sum(-1))
    r_new = np.asarray(conductor_r0(n, kk))
    with np.errstate(invalid="ignore", divide="ignore"):
        r0_err = np.where(r > 0, r_new / np.where(r > 0, r, 1.0) - 1.0, 0.0)
    like = eta if np.ndim(eta) else (scale if np.ndim(scale) else eta)
    return tuple(_out(v.reshape(shape), like) for v in (n, kk, rms, r0_err))


def shinymetal_lobes(ks, kr):
    """LuxRender 1.x ``shinymetal`` as a weighted average of two conductors.

    Fact (LuxRender materials/shinymetal.cpp): the BSDF is the SUM of a Blinn(1/u) microfacet
    lobe with ``FresnelConductor(FresnelApproxEta(Ks), k 0)`` and a specular lobe with
    ``FresnelConductor(FresnelApproxEta(Kr), 0)``, Ks and Kr clamped to [0, 1].  A mix is an
    average, so with weight ``a = max Kr / (max Ks + max Kr)`` (0.5 when both are 0) on the
    specular lobe, the lobes' normal-incidence reflectances become ``Ks / (1 - a)`` and
    ``Kr / a`` (each <= 1 when max Ks + max Kr <= 1; clipped to 1 above, where shinymetal
    reflects more than it receives).  Returns ``(a, r0_glossy, r0_mirror)`` (RGB arrays).
    Error: exact at normal incidence; toward grazing the curve is that of the scaled reflectance
    (a conductor of R0 = 1 stays 1; Ks's rises from Ks to 1).
    """
    ks3 = np.clip(np.resize(np.asarray(ks, dtype=np.float64), 3), 0.0, 1.0)
    kr3 = np.clip(np.resize(np.asarray(kr, dtype=np.float64), 3), 0.0, 1.0)
    total = ks3.max() + kr3.max()
    a = float(kr3.max() / total) if total > 0 else 0.5
    g = np.minimum(ks3 / (1.0 - a), 1.0) if a < 1 else np.zeros(3)
    s = np.minimum(kr3 / a, 1.0) if a > 0 else np.zeros(3)
    return a, g, s


def schlick_coat_from_f0(ks):
    """A Lux coat given by its Schlick reflectance at normal incidence -> a dielectric coat.

    Fact: LuxCore's glossy2 (a port of LuxRender 1.x glossy, src/slg/materials/glossy2.cpp)
    scales ``ks`` by ``((i - 1)/(i + 1))^2`` only when ``index`` i > 0; otherwise ``ks``
    itself is the coat's F0 in Schlick's ``F = ks + (1 - ks)(1 - cos)^5`` (clamped to
    [0, 1]).  The canonical coat is a dielectric of IOR n (F0 = ((n-1)/(n+1))^2) times a
    specular tint.  One scalar F0 is needed: the largest channel ``s = max(ks)``, so that
    ``tint = ks / s`` stays in [0, 1] (a physical factor) and ``R0(n) * tint = ks`` in
    every channel at normal incidence (exact); ``n = ior_from_r0(s)``.
    Error: with a coloured ks the grazing reflectance of a channel tends to its tint,
    where LuxCore's Schlick tends to 1 in every channel; Schlick's curve itself differs
    from the dielectric Fresnel curve of the same F0 by < 0.1 absolute for n <= 6.
    Domain: ks in [0, 1] per channel (clamped, as LuxCore does); ks = 0 -> n = 1.
    Returns ``(ior, tint or None (grey ks), spread = max - min of ks)``."""
    rgb = np.clip(np.broadcast_to(np.asarray(ks, dtype=np.float64), (3,)), 0.0, 1.0)
    s = float(rgb.max())
    ior = float(ior_from_r0(s))
    spread = float(s - rgb.min())
    tint = None if spread <= 1e-12 or s <= 0.0 else tuple(float(x) for x in rgb / s)
    return ior, tint, spread


# --- pbrt-v3 plastic / uber as a mix of two Lux lobes (added by the lux-rows helper) ---------

def pbrt3_additive_as_mix(kd, ks, eta=1.5, swapped: bool = True):
    """pbrt-v3 ``plastic`` (and ``uber``) ``f = Kd/pi + Ks F(wi.wh) D G/(4 cos_o cos_i)`` -- a
    Lambert lobe and a Trowbridge-Reitz dielectric lobe ADDED, no coating -- as a Lux ``mix``
    ``(1 - a) matte(kd') + a metal2(n, k = 0)``: returns ``(a, kd', n, exact)``.

    Facts: pbrt-v3 plastic.cpp builds its Fresnel as ``FresnelDielectric(1.5, 1)`` (etaI 1.5,
    etaT 1: pbrt-v3 issue #210, left unfixed by its author to keep old renders), and
    ``MicrofacetReflection::f`` evaluates it at ``Dot(wi, Faceforward(wh, n))``, positive when
    both directions are on the shading normal's side, so ``FrDielectric`` sees a ray leaving a
    1.5 medium: relative index 1/1.5, total reflection (F = 1) past a half-angle of 41.8 deg.
    ``uber`` uses ``FresnelDielectric(1, eta)`` (``swapped`` False): relative index eta.
    A conductor Fresnel with k = 0 (LuxCore metal2 ``n``/``k``, :func:`conductor_reflectance`)
    is exactly the dielectric Fresnel of relative index n, total reflection included (a = 0
    past the critical angle: Rs = Rp = 1).  So with a grey Ks = a, ``a metal2(n, 0)`` is the
    specular lobe (same GGX alpha) and ``(1 - a) matte(Kd / (1 - a))`` the Lambert lobe.
    Domain: kd, ks in [0, 1] per channel, eta > 0.  Exact (``exact`` True) when Ks is grey
    and max(Kd) + Ks <= 1; otherwise a = max(Ks) (a coloured Ks's tint is lost) and kd' is
    clamped to 1 (LuxCore clamps matte kd).  Seen from the back of its normals pbrt-v3's plastic
    uses the unswapped index: this form takes the front (closed meshes with outward normals)."""
    kd3 = np.clip(np.resize(np.asarray(kd, dtype=np.float64), 3), 0.0, 1.0)
    ks3 = np.clip(np.resize(np.asarray(ks, dtype=np.float64), 3), 0.0, 1.0)
    a = float(ks3.max())
    exact = float(ks3.max() - ks3.min()) <= 1e-12 and float(kd3.max()) + a <= 1.0 + 1e-12
    kd2 = np.minimum(kd3 / (1.0 - a), 1.0) if a < 1.0 else np.zeros(3)
    n = 1.0 / float(eta) if swapped else float(eta)
    return a, tuple(float(x) for x in kd2), n, exact
