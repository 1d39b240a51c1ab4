"""LuxCore's conductor Fresnel curve, and the exact-Fresnel eta/k that reproduce it.

Fact (LuxCore 2.x source, src/slg/textures/fresnel/fresneltexture.cpp,
``FresnelTexture::GeneralEvaluate``; used by metal2 with ``n``/``k``, ``fresnelconst`` and
``fresnelcolor``): for a ray outside (cos_i > 0) LuxCore computes the "refracted" angle with a
real Snell's law, ``sin_t^2 = clamp((1 - cos_i^2) / eta^2, 0, 1)``, ``cos_t2 = 1 - sin_t^2``,
then ``cos_t = sqrt((cos_t2 + sqrt(cos_t2^2 + a^2)) / 2)`` with ``a = 2 k^2 sin_t^2``, and
returns ``FrFull``: ``(Rparl2 + Rperp2)/2`` with
``Rparl2 = (t - 2 eta cos_i cos_t)/(t + 2 eta cos_i cos_t)``, ``t = (eta^2 + k^2) cos_i^2 + cos_t^2``,
``Rperp2 = (u - 2 eta cos_i cos_t)/(u + 2 eta cos_i cos_t)``, ``u = (eta^2 + k^2) cos_t^2 + cos_i^2``.
It equals the exact conductor Fresnel (formulas.fresnel.conductor_reflectance) for k = 0 and
eta >= 1 and at normal incidence, and departs from it elsewhere: for eta < 1 the clamp of
sin_t^2 at 1 (beyond the critical angle of the real part) makes the curve flat, e.g. metal2's
default n = k = 0.5 reflects 0.200 at 60 degrees where the exact Fresnel gives 0.487.

So a LuxCore ``n``/``k`` pair is not a physical eta/k: rendered by a target with the exact
Fresnel (pbrt, Mitsuba, Cycles) it must be replaced by the eta'/k' whose exact curve is nearest
LuxCore's (:func:`exact_eta_k_for_lux`).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from .fresnel import R_MAX, conductor_r0, conductor_reflectance

#: below this RMS (cosine-weighted, absolute reflectance) LuxCore's curve is the exact one
EXACT_RMS = 2e-3
#: cosine-weighted quadrature on cos in (0, 1): midpoints, weight cos (the albedo's weight)
_MU = (np.arange(64) + 0.5) / 64.0
_W = _MU / _MU.sum()


def lux_conductor_reflectance(cos_theta, eta, k):
    """LuxCore ``FresnelTexture::GeneralEvaluate`` for a ray outside (module docstring).

    Domain cos in [0, 1] (clipped; cos 0 gives 1), eta > 0, k >= 0; elementwise, numpy
    broadcasting.  Exact transcription (float64 where LuxCore uses float32: differences
    <= 1e-6)."""
    c = np.clip(np.asarray(cos_theta, dtype=np.float64), 0.0, 1.0)
    n = np.maximum(np.asarray(eta, dtype=np.float64), 1e-12)
    kk = np.asarray(k, dtype=np.float64)
    sin_t2 = np.clip((1.0 - c * c) / (n * n), 0.0, 1.0)
    cos_t2 = 1.0 - sin_t2
    a = 2.0 * kk * kk * sin_t2
    cos_t = np.sqrt((cos_t2 + np.sqrt(cos_t2 * cos_t2 + a * a)) / 2.0)
    nk2 = n * n + kk * kk
    two = 2.0 * c * cos_t * n
    t = nk2 * c * c + cos_t * cos_t
    u = nk2 * cos_t * cos_t + c * c
    with np.errstate(invalid="ignore", divide="ignore"):
        r_parl = np.where(t + two > 0, (t - two) / np.where(t + two > 0, t + two, 1.0), 1.0)
        r_perp = np.where(u + two > 0, (u - two) / np.where(u + two > 0, u + two, 1.0), 1.0)
    return 0.5 * (r_parl + r_perp)


def _rms(curve, target):
    return np.sqrt((((curve - target) ** 2) * _W).sum(-1))


def _k_for_r0(eta, r0):
    """The k >= 0 with conductor_r0(eta, k) = r0 (0 where eta alone already reflects more)."""
    return np.sqrt(np.maximum(r0 * (eta + 1.0) ** 2 - (eta - 1.0) ** 2, 0.0) / (1.0 - r0))


@lru_cache(maxsize=256)
def _fit_one(eta: float, k: float):
    """(eta', k', rms) for one channel: LuxCore's curve is exact at normal incidence, so the
    fit keeps R0 and searches the one-parameter family of conductors of that R0, eta' from
    (1 - sqrt R0)/(1 + sqrt R0) (largest k) to (1 + sqrt R0)/(1 - sqrt R0) (k = 0): a grid
    of 256 in log eta', then 4 local grids of 41 shrinking 8x each time."""
    target = lux_conductor_reflectance(_MU, eta, k)
    r0 = min(float(conductor_r0(eta, k)), R_MAX)
    sr = np.sqrt(r0)
    lo, hi = np.log(max((1.0 - sr) / (1.0 + sr), 1e-6)), np.log(min((1.0 + sr) / (1.0 - sr), 1e6))
    grid = np.linspace(lo, hi, 256)
    best = (np.inf, eta, k)
    step = grid[1] - grid[0]
    for it in range(5):
        if it:
            grid = np.clip(np.linspace(np.log(best[1]) - 2 * step, np.log(best[1]) + 2 * step, 41), lo, hi)
            step = grid[1] - grid[0]
        e_grid = np.exp(grid)
        k_grid = _k_for_r0(e_grid, r0)
        k_grid[k_grid < 1e-6] = 0.0     # the dielectric end (rounding leaves ~1e-8; R0 moves < 1e-12)
        err = _rms(conductor_reflectance(_MU[None, :], e_grid[:, None], k_grid[:, None]), target)
        i = int(np.argmin(err))
        if err[i] < best[0]:
            best = (float(err[i]), float(e_grid[i]), float(k_grid[i]))
    return best[1], best[2], best[0]


def exact_eta_k_for_lux(eta, k):
    """LuxCore n/k -> (eta', k', rms, max_abs): the conductor of the same normal-incidence
    reflectance R0 (where LuxCore's curve is exact) whose exact Fresnel curve is nearest
    (least squares, cosine-weighted over the hemisphere) LuxCore's curve of n/k.

    Method: per channel, a search over the conductors of that R0 (``_fit_one``); a channel
    whose own exact curve is already within ``EXACT_RMS`` of LuxCore's (k = 0 with eta >= 1)
    is returned unchanged, and so is one the fit does not bring closer.  Deterministic;
    cached per (eta, k).  R0 is kept to 1e-12.
    Error: the cosine-weighted RMS and the largest absolute difference of the curves are
    returned (never worse than the unfitted pair's).  Measured: 0.035 / 0.058 for metal2's
    default n = k = 0.5 (eta' 2.618, k' 0; the unfitted pair 0.210 / 0.419); 0.0025 / 0.0050 for
    gold-like n 0.2, k 3.5 (unfitted 0.015 / 0.036).  Over eta in [0.05, 5] x k in {0} U [0.05, 6]
    (14 x 14 pairs): median RMS 0.006 (unfitted 0.024), worst 0.040 for k >= 1 (eta 1.7, k 6;
    unfitted 0.043) and 0.28 overall at eta 0.42, k 0.075 (unfitted 0.31), where LuxCore's curve
    jumps towards 1 past the real part's critical angle, a shape no conductor has.
    Domain eta > 0, k >= 0; floats, tuples or arrays (broadcast together, returned as given)."""
    e = np.asarray(eta, dtype=np.float64)
    kk = np.asarray(k, dtype=np.float64)
    eb, kb = np.broadcast_arrays(e, kk)
    out_e, out_k = np.empty(eb.shape), np.empty(eb.shape)
    rms, mx = 0.0, 0.0
    for idx in np.ndindex(eb.shape):      # one fit per channel (3 at most), each vectorised
        e0, k0 = float(eb[idx]), float(kb[idx])
        lux = lux_conductor_reflectance(_MU, e0, k0)
        own = float(_rms(conductor_reflectance(_MU, e0, k0), lux))
        if own <= EXACT_RMS:
            e1, k1, r = e0, k0, own
        else:
            e1, k1, r = _fit_one(e0, k0)
            if r >= own:
                e1, k1, r = e0, k0, own
        out_e[idx], out_k[idx] = e1, k1
        rms = max(rms, r)
        mx = max(mx, float(np.abs(conductor_reflectance(_MU, e1, k1) - lux).max()))
    if eb.ndim == 0:
        return float(out_e), float(out_k), rms, mx
    if isinstance(eta, tuple) or isinstance(k, tuple):
        return tuple(float(x) for x in out_e.ravel()), tuple(float(x) for x in out_k.ravel()), rms, mx
    return out_e, out_k, rms, mx
