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

from .fresnel import _out, conductor_reflectance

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


@lru_cache(maxsize=256)
def _fit_one(eta: float, k: float):
    """(eta', k', rms) for one channel: vectorised grid search, then 4 local refinements."""
    target = lux_conductor_reflectance(_MU, eta, k)
    le = np.linspace(np.log(0.01), np.log(30.0), 97)         # log eta
    lk = np.linspace(np.log(1e-3), np.log(30.0), 96)          # log k, plus k = 0 below
    best = (np.inf, eta, k)
    span_e, span_k = 1.5 * (le[1] - le[0]), 1.5 * (lk[1] - lk[0])
    for it in range(5):
        if it == 0:
            e_grid = np.exp(le)
            k_grid = np.concatenate(([0.0], np.exp(lk)))
        else:
            ce, ck = np.log(best[1]), np.log(max(best[2], 1e-3))
            e_grid = np.exp(np.linspace(ce - span_e, ce + span_e, 21))
            k_grid = np.exp(np.linspace(ck - span_k, ck + span_k, 21))
            if best[2] <= 1e-3:
                k_grid = np.concatenate(([0.0], k_grid))
            span_e, span_k = span_e / 4.0, span_k / 4.0
        err = _rms(conductor_reflectance(_MU[None, None, :], e_grid[:, None, None],
                                         k_grid[None, :, None]), target)
        i, j = np.unravel_index(np.argmin(err), err.shape)
        if err[i, j] < best[0]:
            best = (float(err[i, j]), float(e_grid[i]), float(k_grid[j]))
    return best[1], best[2], best[0]


def exact_eta_k_for_lux(eta, k):
    """LuxCore n/k -> (eta', k', rms, max_abs): the conductor whose exact Fresnel curve is
    nearest (least squares, cosine-weighted over the hemisphere) LuxCore's curve of n/k.

    Method: per channel, a grid over log eta' in [0.01, 30] and k' in {0} U [1e-3, 30] (97 x 97),
    then four 21 x 21 local grids shrinking 4x each time; a channel whose own exact curve is
    already within ``EXACT_RMS`` of LuxCore's (k = 0 with eta >= 1, R0 alone) is returned
    unchanged.  Deterministic; cached per (eta, k).
    Error: the cosine-weighted RMS and the largest absolute difference of the curves are
    returned (never worse than the unfitted pair's).  Measured: 0.034 / 0.061 for metal2's
    default n = k = 0.5 (eta' 2.692, k' 0; the unfitted pair 0.210 / 0.419); 0.0004 / 0.0011 for
    gold-like n 0.2, k 3.5 (unfitted 0.015 / 0.036).  Over eta in [0.05, 5] x k in {0} U [0.05, 6]
    (14 x 14 pairs): median RMS 0.003 (unfitted 0.024), worst 0.022 for k >= 1 (eta 2.5, k 6;
    unfitted 0.038) and 0.24 overall at eta 0.6, k 0.075 (unfitted 0.28), where LuxCore's curve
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
