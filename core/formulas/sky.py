"""Analytic daylight: the Preetham sky as a lat-long image, and the LuxCore sun's irradiance.

Sky (fact): A. J. Preetham, P. Shirley, B. Smits, "A Practical Analytic Model for
Daylight", SIGGRAPH 1999, section 2.3 and appendix A.2.  The sky's luminance Y and
chromaticity (x, y) in a direction at zenith angle theta, at angle gamma from the sun
(zenith angle theta_s), for turbidity T:

    Q(theta, gamma) = Q_z * F(theta, gamma) / F(0, theta_s),   Q in {Y, x, y}
    F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D gamma) + E cos^2 gamma)

with A..E linear in T (``_PEREZ``), the zenith luminance (kcd/m^2)
``Y_z = (4.0453 T - 4.9710) tan chi - 0.2155 T + 2.4192``,
``chi = (4/9 - T/120)(pi - 2 theta_s)``, and the zenith chromaticities
``x_z, y_z = [T^2, T, 1] M [theta_s^3, theta_s^2, theta_s, 1]^T`` (``_ZENITH_X/Y``).
xyY -> XYZ -> linear sRGB (``spectra.xyz_to_rgb``).  Domain: theta <= 90 deg (the
model has no ground: texels below the horizon are black, or LuxCore sky2's continuation
``below_horizon="luxcore"``), theta_s in [0, 90] deg,
T in [2, 10] (the fitted range).  Error bound: the paper's fit; the image itself is
exact to float32 at texel centres (no supersampling).

Units: renderer RGB numbers with Y in cd/m^2, the scale of LuxCore's own daylight: its sun
(gain 1, T 2.2, at the zenith) gives a luminance-weighted irradiance of 0.999e5 on a white
plane (measured with pyluxcore 2.11.2, ``LUXCORE_SUN`` below), the ~1e5 lux of the real sun.

Sun (fact, measured): ``LUXCORE_SUN`` is the normal irradiance (RGB) of a LuxCore 2.x
``sun`` light with gain 1, colour 1, for a grid of turbidities and zenith angles,
measured with pyluxcore 2.11.2 as pi x the radiance of a white matte plane facing up
divided by cos(theta_s) (16x16 px, 16 spp, mean of the image; noise < 0.5%).  Between
grid points: bilinear in (T, theta_s).  LuxRender 1.x ``sun``/``sunsky`` is the same
Preetham-based model (LuxCore's sun is LuxRender's, ported); its match is assumed, not
measured (LuxCore 2.x no longer renders .lxs skies).
"""
from __future__ import annotations

import math

import numpy as np

from . import envmap, spectra

#: Perez coefficients (A, B, C, D, E) = a * T + b for Y, x, y (Preetham et al. 1999, A.2).
_PEREZ = {
    "Y": np.array([[0.1787, -1.4630], [-0.3554, 0.4275], [-0.0227, 5.3251], [0.1206, -2.5771],
                   [-0.0670, 0.3703]]),
    "x": np.array([[-0.0193, -0.2592], [-0.0665, 0.0008], [-0.0004, 0.2125], [-0.0641, -0.8989],
                   [-0.0033, 0.0452]]),
    "y": np.array([[-0.0167, -0.2608], [-0.0950, 0.0092], [-0.0079, 0.2102], [-0.0441, -1.6537],
                   [-0.0109, 0.0529]]),
}
_ZENITH_X = np.array([[0.00166, -0.00375, 0.00209, 0.0], [-0.02903, 0.06377, -0.03202, 0.00394],
                      [0.11693, -0.21196, 0.06052, 0.25886]])
_ZENITH_Y = np.array([[0.00275, -0.00610, 0.00317, 0.0], [-0.04214, 0.08970, -0.04153, 0.00516],
                      [0.15346, -0.26756, 0.06670, 0.26688]])


def perez(theta, gamma, coeffs) -> np.ndarray:
    """Perez et al.'s sky distribution F(theta, gamma) (theta < 90 deg)."""
    a, b, c, d, e = coeffs
    cos_t = np.maximum(np.cos(theta), 1e-3)         # the model diverges at the horizon
    return (1.0 + a * np.exp(b / cos_t)) * (1.0 + c * np.exp(d * gamma) + e * np.cos(gamma) ** 2)


def preetham_zenith(turbidity: float, theta_s: float) -> tuple:
    """Zenith (Y in cd/m^2, x, y) for turbidity T and sun zenith angle theta_s (radians)."""
    t = float(turbidity)
    chi = (4.0 / 9.0 - t / 120.0) * (math.pi - 2.0 * theta_s)
    y_z = ((4.0453 * t - 4.9710) * math.tan(chi) - 0.2155 * t + 2.4192) * 1000.0   # kcd -> cd
    tv = np.array([t * t, t, 1.0])
    sv = np.array([theta_s ** 3, theta_s ** 2, theta_s, 1.0])
    return float(y_z), float(tv @ _ZENITH_X @ sv), float(tv @ _ZENITH_Y @ sv)


def preetham_sky_rgb(directions, sun_direction, turbidity: float, up=(0.0, 0.0, 1.0),
                     below_horizon: str = "black") -> np.ndarray:
    """Linear sRGB sky radiance (Y in cd/m^2) for unit ``directions`` (..., 3).
    ``sun_direction`` points to the sun, ``up`` to the zenith (same frame).

    ``below_horizon``: ``"black"`` (Preetham's model has no ground) or ``"luxcore"``:
    LuxCore sky2 without ``ground.enable`` (its default): a direction below the horizon gets
    the sky formula with cos(theta) clamped to 0 and its true angle gamma to the sun
    (fact: LuxCore ``src/slg/lights/sky2light.cpp``, ``SkyLight2::ComputeSkyRadiance`` uses
    ``cosT = max(0, CosTheta(w))`` and ``ComputeRadiance`` returns it for every direction
    unless ``ground.enable``), i.e. the horizon's luminance modulated by the sun's lobe.
    Domain/bound: as above; the lower hemisphere has Preetham's (not Hosek-Wilkie's) shape."""
    if below_horizon not in ("black", "luxcore"):
        raise ValueError(f"below_horizon {below_horizon!r}")
    d = np.asarray(directions, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64) / np.linalg.norm(up)
    s = np.asarray(sun_direction, dtype=np.float64)
    s = s / np.linalg.norm(s)
    theta_s = math.acos(min(1.0, max(0.0, float(s @ up))))   # a sun below the horizon: at it
    cos_t = d @ up
    # LuxCore: theta clamped to the horizon below it (perez() clamps cos theta to 1e-3)
    theta = np.arccos(np.clip(cos_t, 0.0 if below_horizon == "luxcore" else -1.0, 1.0))
    gamma = np.arccos(np.clip(d @ s, -1.0, 1.0))
    t = float(turbidity)
    zen = dict(zip("Yxy", preetham_zenith(t, theta_s)))
    out = {}
    for q in "Yxy":
        k = _PEREZ[q] @ np.array([t, 1.0])
        out[q] = zen[q] * perez(theta, gamma, k) / perez(0.0, theta_s, k)
    big_y, x, y = out["Y"], out["x"], np.maximum(out["y"], 1e-9)
    xyz = np.stack([x * big_y / y, big_y, (1.0 - x - y) * big_y / y], axis=-1)
    rgb = xyz @ np.asarray(spectra.XYZ_TO_SRGB).T
    if below_horizon == "black":
        rgb[cos_t <= 0.0] = 0.0
    return np.maximum(rgb, 0.0)


def preetham_sky_latlong(height: int, sun_direction, turbidity: float, up=(0.0, 0.0, 1.0),
                         fmt: str = "blender", below_horizon: str = "black") -> np.ndarray:
    """(height, 2 height, 3) float32 lat-long image of the Preetham sky in ``fmt``'s
    environment frame (``envmap.uv_to_direction``); ``sun_direction``/``up`` in that frame;
    ``below_horizon`` as ``preetham_sky_rgb``."""
    return preetham_sky_rgb(_latlong_directions(height, fmt), sun_direction, turbidity, up,
                            below_horizon).astype(np.float32)


def _latlong_directions(height: int, fmt: str) -> np.ndarray:
    """(height, 2 height, 3) unit directions of the texel centres of a lat-long image."""
    h = int(height)
    uv = np.stack(np.meshgrid((np.arange(2 * h) + 0.5) / (2 * h), (np.arange(h) + 0.5) / h), axis=-1)
    return envmap.uv_to_direction(uv, fmt)


LUXCORE_SUN_TURBIDITY = np.array([2.0, 3.0, 4.0, 6.0, 8.0, 10.0])
LUXCORE_SUN_ZENITH_DEG = np.array([0.0, 30.0, 45.0, 60.0, 70.0, 80.0, 85.0, 88.0])
#: [turbidity][zenith angle] -> RGB normal irradiance (LuxCore sun, gain 1, measured; see above)
LUXCORE_SUN = np.array([
    [[113795, 99619, 89550], [110609, 95910, 84400], [106224, 90634, 76969], [95623, 78646, 61681], [82058, 63655, 44132], [51590, 33486, 16162], [22830, 10690, 2628], [4552, 1078, 8]],
    [[104991, 89940, 78383], [100724, 85178, 72325], [94832, 78468, 63790], [81379, 64092, 47264], [64942, 47301, 29974], [32713, 18835, 7590], [9699, 3649, 583], [894, 129, 0]],
    [[96891, 81226, 68629], [91812, 75728, 62044], [84638, 67928, 52858], [69347, 52316, 36266], [51317, 35120, 20324], [20652, 10572, 3525], [4097, 1241, 110], [175, 14, 0]],
    [[82475, 66231, 52592], [76292, 59884, 45669], [67367, 50889, 36270], [50138, 34742, 21259], [31962, 19351, 9304], [8185, 3328, 728], [725, 140, 0], [7, 0, 0]],
    [[70169, 53995, 40287], [63228, 47248, 33530], [53568, 38111, 24864], [36218, 23078, 12442], [19819, 10640, 4220], [3220, 1043, 133], [129, 15, 0], [0, 0, 0]],
    [[59673, 44012, 30848], [52448, 37327, 24640], [42555, 28531, 17025], [26124, 15324, 7260], [12258, 5846, 1893], [1261, 325, 17], [23, 1, 0], [0, 0, 0]],
], dtype=np.float64)
#: LuxCore ``sky2`` / Preetham horizontal irradiance (RGB), [turbidity][sun zenith angle]:
#: pi x a white plane's radiance under sky2 alone (measured as above) over the Preetham
#: image's cos-weighted integral (512x1024 lat-long).
LUXCORE_SKY2_ZENITH_DEG = LUXCORE_SUN_ZENITH_DEG      # measured on the sun's grid
LUXCORE_SKY2_TO_PREETHAM = np.array([
    [[0.451, 0.519, 0.493], [0.450, 0.527, 0.575], [0.430, 0.508, 0.516], [0.413, 0.501, 0.485], [0.387, 0.487, 0.486], [0.348, 0.437, 0.466], [0.309, 0.359, 0.377], [0.257, 0.260, 0.243]],
    [[0.414, 0.403, 0.369], [0.441, 0.478, 0.501], [0.475, 0.515, 0.514], [0.514, 0.579, 0.558], [0.536, 0.630, 0.626], [0.544, 0.642, 0.663], [0.514, 0.570, 0.574], [0.439, 0.429, 0.389]],
    [[0.406, 0.380, 0.322], [0.464, 0.463, 0.463], [0.509, 0.515, 0.497], [0.582, 0.609, 0.571], [0.628, 0.686, 0.661], [0.671, 0.745, 0.750], [0.651, 0.693, 0.685], [0.554, 0.531, 0.485]],
    [[0.411, 0.356, 0.283], [0.474, 0.449, 0.446], [0.524, 0.519, 0.510], [0.593, 0.615, 0.604], [0.663, 0.708, 0.710], [0.765, 0.833, 0.859], [0.796, 0.850, 0.863], [0.704, 0.701, 0.680]],
    [[0.459, 0.348, 0.296], [0.563, 0.520, 0.517], [0.604, 0.596, 0.590], [0.643, 0.666, 0.679], [0.695, 0.738, 0.783], [0.813, 0.883, 0.962], [0.888, 0.956, 1.033], [0.821, 0.863, 0.928]],
    [[0.559, 0.407, 0.364], [0.864, 0.752, 0.730], [0.817, 0.780, 0.789], [0.713, 0.762, 0.818], [0.703, 0.783, 0.877], [0.788, 0.868, 1.029], [0.867, 0.937, 1.132], [0.862, 0.952, 1.214]],
])


#: LuxCore ``sky2``'s lower hemisphere (no ``ground.enable``) over ``preetham_sky_rgb``'s
#: ``below_horizon="luxcore"`` continuation, [turbidity][sun zenith angle] on the sun's grid,
#: RGB: (E_down / E_up) of sky2 over (E_down / E_up) of the Preetham image, E_up / E_down the
#: irradiance on a plane facing up / down.  Measured with pyluxcore 2.11.2: a LuxCore
#: ``environment`` camera (128x64, 4 spp, threads 1) under sky2 alone against the 64-row
#: Preetham image, both integrated per row with cos x sin weights.  Hosek-Wilkie's RGB fit
#: evaluated at the horizon's theta is irregular in T (0.7-3.6 at T 2-4; a -0.056 at T 10,
#: 88 deg set to 0), so this is a table, not a fit.
LUXCORE_SKY2_GROUND_TO_PREETHAM = np.array([
    [[0.696, 1.384, 1.424], [1.408, 1.602, 1.229], [1.375, 1.537, 1.154], [1.207, 1.374, 1.099], [1.134, 1.222, 0.989], [1.062, 0.982, 0.656], [0.953, 0.739, 0.323], [0.809, 0.461, 0.039]],
    [[1.327, 2.267, 3.292], [2.413, 2.820, 2.369], [2.197, 2.634, 2.118], [1.878, 2.228, 1.954], [1.756, 1.905, 1.722], [1.699, 1.477, 1.103], [1.582, 1.091, 0.514], [1.291, 0.677, 0.049]],
    [[0.713, 2.177, 3.602], [2.079, 2.507, 2.655], [2.026, 2.357, 2.355], [1.739, 2.021, 2.002], [1.593, 1.728, 1.629], [1.580, 1.324, 0.957], [1.494, 0.966, 0.411], [1.185, 0.598, 0.068]],
    [[0.125, 0.932, 3.550], [1.422, 1.481, 2.307], [1.515, 1.524, 1.918], [1.375, 1.440, 1.505], [1.266, 1.297, 1.120], [1.183, 1.001, 0.591], [1.067, 0.707, 0.266], [0.871, 0.440, 0.104]],
    [[0.394, 0.741, 1.599], [0.655, 0.735, 1.516], [0.860, 0.959, 1.382], [1.032, 1.124, 1.101], [1.039, 1.055, 0.796], [0.851, 0.749, 0.465], [0.693, 0.507, 0.262], [0.528, 0.308, 0.121]],
    [[0.240, 0.472, 0.912], [0.541, 0.656, 0.900], [0.672, 0.816, 0.948], [0.772, 0.832, 0.784], [0.690, 0.654, 0.561], [0.440, 0.351, 0.343], [0.268, 0.186, 0.138], [0.112, 0.052, 0.000]]
])


def _bilinear(table, turbidity, zenith_deg, zeniths):
    """Bilinear in (turbidity, zenith angle), clamped to the measured grid."""
    tab = np.asarray(table, dtype=np.float64)
    th = float(np.clip(zenith_deg, zeniths[0], zeniths[-1]))
    tb = float(np.clip(turbidity, LUXCORE_SUN_TURBIDITY[0], LUXCORE_SUN_TURBIDITY[-1]))
    rows = np.stack([np.array([np.interp(th, zeniths, r[:, c]) for c in range(r.shape[1])])
                     for r in tab.reshape(tab.shape[0], tab.shape[1], -1)])
    return np.array([np.interp(tb, LUXCORE_SUN_TURBIDITY, rows[:, c]) for c in range(rows.shape[1])])


def luxcore_sun_irradiance(turbidity: float, zenith_deg: float) -> tuple:
    """Normal irradiance (linear RGB) of a LuxCore ``sun`` of gain 1 at this turbidity and sun
    zenith angle (degrees): ``LUXCORE_SUN`` interpolated.  ``relsize`` does not change it
    (measured: relsize 1, 4, 32 within 0.2%).  Domain T in [2, 10], zenith in [0, 88] deg
    (clamped outside); error: <= 1% on the grid (noise), interpolation between."""
    return tuple(float(v) for v in _bilinear(LUXCORE_SUN, turbidity, zenith_deg, LUXCORE_SUN_ZENITH_DEG))


def luxcore_sky2_scale(turbidity: float, zenith_deg: float) -> tuple:
    """RGB factors that bring the Preetham sky's irradiance on a horizontal plane to LuxCore
    ``sky2``'s (Hosek-Wilkie) for the same turbidity and sun zenith angle:
    ``LUXCORE_SKY2_TO_PREETHAM`` interpolated (0.26 to 1.2 over the grid).  Only that
    integral matches; the two models' angular distributions differ."""
    return tuple(float(v) for v in _bilinear(LUXCORE_SKY2_TO_PREETHAM, turbidity, zenith_deg,
                                             LUXCORE_SKY2_ZENITH_DEG))


def luxcore_sky2_ground_scale(turbidity: float, zenith_deg: float) -> tuple:
    """RGB factors on the lower hemisphere of ``preetham_sky_rgb(..., below_horizon="luxcore")``
    (after ``sky_tint``, which matches the upper hemisphere's irradiance) that give LuxCore
    sky2's irradiance on a plane facing down: ``LUXCORE_SKY2_GROUND_TO_PREETHAM`` bilinear in
    (T, zenith angle), clamped to the grid (T 2-10, 0-88 deg).  Only that integral matches; the
    lower hemisphere's angular shape is Preetham's continuation (sky2's rises towards the nadir:
    x1.4 of the horizon's at a zenith sun, Preetham's x1.06).  Error: the table's ~2% (image
    integration at 64 rows) and the interpolation between irregular grid values."""
    return tuple(float(v) for v in _bilinear(LUXCORE_SKY2_GROUND_TO_PREETHAM, turbidity, zenith_deg,
                                             LUXCORE_SUN_ZENITH_DEG))


#: Cycles' ``PREETHAM`` sky texture (Blender 5.0.1) renders ``preetham_sky_rgb`` (Y in cd/m^2)
#: times this factor.  Measured (no denoising: OIDN shifts the colours by up to 10%): a 0.5-degree
#: Cycles camera at 5 directions (zenith, near the horizon, near and away from the sun) for
#: turbidity 2, 3, 6 and 9, Cycles pixel / preetham_sky_rgb = 5.9977e-5 to 6.0035e-5 in every
#: channel, so the models agree to 0.06% (tests/test_blender_sky.py re-measures it to 1%).
CYCLES_PREETHAM_PER_CD = 6.0e-5


def sky_tint(color_rgb, scale: float, turbidity: float, zenith_deg: float, luxcore_units: bool) -> np.ndarray:
    """RGB factor on ``preetham_sky_rgb`` that gives a canonical sky world's radiance.

    ``color_rgb`` x ``scale`` (the world's colour and scale: LuxCore sky ``gain``, LuxRender
    ``sunsky`` ``gain``); for LuxRender/LuxCore skies also ``luxcore_sky2_scale`` (the measured
    ratio of LuxCore sky2's horizontal irradiance to this Preetham image's), since their numbers
    are in LuxCore's units.  Other sources' sky units are not converted (Y in cd/m^2).
    Domain: as ``preetham_sky_rgb``; bound: the table's bilinear interpolation (~2%)."""
    tint = np.asarray(color_rgb, dtype=np.float64) * float(scale)
    if luxcore_units:
        tint = tint * np.asarray(luxcore_sky2_scale(turbidity, zenith_deg))
    return tint


def sun_and_zenith(sun_direction, world_matrix=None) -> tuple:
    """(unit sun direction, unit zenith, sun zenith angle in degrees) of a sky world: the zenith
    is +Z, or the world transformation's Z axis; a zero vector counts as the zenith."""
    sun = np.asarray(sun_direction if sun_direction is not None else (0.0, 0.0, 1.0), dtype=np.float64)
    n = float(np.linalg.norm(sun))
    sun = sun / n if n > 0 else np.array([0.0, 0.0, 1.0])
    up = np.array([0.0, 0.0, 1.0]) if world_matrix is None else np.asarray(world_matrix, dtype=np.float64)[:3, 2]
    up = up / (np.linalg.norm(up) or 1.0)
    return sun, up, math.degrees(math.acos(float(np.clip(sun @ up, -1.0, 1.0))))


def sun_irradiance(sun_color_rgb, gain: float, turbidity: float, zenith_deg: float) -> np.ndarray:
    """Normal irradiance (RGB) of a LuxCore/LuxRender sun of colour x gain: the measured table
    ``luxcore_sun_irradiance`` times them (domain and bound as that table)."""
    return np.asarray(luxcore_sun_irradiance(turbidity, zenith_deg)) * np.asarray(sun_color_rgb, float) * float(gain)



#: Mitsuba 3.9.1 ``sunsky`` (``scalar_rgb``), [turbidity][sun zenith angle] on the LuxCore grid
#: (``LUXCORE_SUN_TURBIDITY`` x ``LUXCORE_SUN_ZENITH_DEG``), measured on this machine: the sun
#: alone (``sky_scale`` 0) as the normal irradiance pi x the radiance of a white diffuse
#: rectangle facing the sky's zenith, over cos(theta_s) (4x4 px, 64 spp, ``direct``); the sky
#: alone (``sun_scale`` 0) as the horizontal irradiance of an ``irradiancemeter`` rectangle
#: (16384 spp).  Negative channels near the horizon (the Hosek-Wilkie RGB fit) set to 0.
#: Frame fact found the same way: the sky's zenith is its local +Z (a sun_direction (0, 1, 0)
#: without to_world is on the horizon and renders black), so a Y-up scene needs a to_world.
MITSUBA3_SUN = np.array([
    [[1.544, 1.309, 1.035], [1.526, 1.28, 0.985], [1.497, 1.232, 0.9063], [1.433, 1.131, 0.7517], [1.339, 0.9899, 0.5621], [1.087, 0.6641, 0.2358], [0.7633, 0.3459, 0.04637], [0.3842, 0.1072, 0]],
    [[1.52, 1.288, 1.018], [1.499, 1.255, 0.9668], [1.465, 1.203, 0.8861], [1.39, 1.093, 0.7278], [1.28, 0.9421, 0.5363], [0.9936, 0.6025, 0.2153], [0.6419, 0.2863, 0.03866], [0.2621, 0.07079, 0]],
    [[1.482, 1.252, 0.9915], [1.456, 1.215, 0.9374], [1.413, 1.156, 0.8532], [1.321, 1.033, 0.69], [1.188, 0.868, 0.4961], [0.8574, 0.5134, 0.1853], [0.4828, 0.2097, 0.02874], [0.1397, 0.03565, 0]],
    [[1.414, 1.188, 0.9437], [1.379, 1.144, 0.8855], [1.322, 1.074, 0.7955], [1.202, 0.9311, 0.6251], [1.035, 0.7457, 0.4294], [0.6526, 0.3817, 0.1404], [0.2819, 0.1167, 0.01644], [0.04007, 0.00913, 0]],
    [[1.297, 1.08, 0.8623], [1.248, 1.025, 0.7977], [1.17, 0.9388, 0.7002], [1.011, 0.7696, 0.5217], [0.8045, 0.5646, 0.3296], [0.3971, 0.2226, 0.08476], [0.1044, 0.03946, 0.00583], [0.00366, 0.00067, 0]],
    [[1.026, 0.8336, 0.6745], [0.9524, 0.7599, 0.6005], [0.8398, 0.6507, 0.4945], [0.6318, 0.4584, 0.3191], [0.4044, 0.265, 0.1606], [0.1051, 0.0526, 0.02185], [0.00698, 0.00206, 0.00035], [1e-05, 0, 0]],
])
MITSUBA3_SKY = np.array([
    [[0.148, 0.2669, 0.4591], [0.1341, 0.2333, 0.4382], [0.1252, 0.2192, 0.3997], [0.1139, 0.1957, 0.3288], [0.1006, 0.1683, 0.2616], [0.0815, 0.1247, 0.1695], [0.06704, 0.09003, 0.1051], [0.05289, 0.05984, 0.0569]],
    [[0.2011, 0.2961, 0.4715], [0.1686, 0.268, 0.4647], [0.1608, 0.2512, 0.4212], [0.1443, 0.2212, 0.3419], [0.1246, 0.1872, 0.269], [0.09693, 0.1355, 0.1716], [0.07586, 0.09537, 0.1055], [0.05642, 0.06065, 0.05648]],
    [[0.2519, 0.3381, 0.5013], [0.226, 0.3232, 0.5119], [0.2181, 0.3007, 0.455], [0.1934, 0.2605, 0.3606], [0.1633, 0.2166, 0.2794], [0.1203, 0.1511, 0.1752], [0.08831, 0.1022, 0.1061], [0.05997, 0.06102, 0.05562]],
    [[0.359, 0.4441, 0.5373], [0.3329, 0.4223, 0.5852], [0.3144, 0.3887, 0.5126], [0.2704, 0.3212, 0.3911], [0.2227, 0.2564, 0.2934], [0.1548, 0.1712, 0.1792], [0.105, 0.1108, 0.1065], [0.0628, 0.06138, 0.0541]],
    [[0.4996, 0.5395, 0.6052], [0.5065, 0.5887, 0.7015], [0.4693, 0.5271, 0.5977], [0.3766, 0.3996, 0.4304], [0.2911, 0.2972, 0.309], [0.1883, 0.1872, 0.1805], [0.1193, 0.1158, 0.1042], [0.06284, 0.0593, 0.05134]],
    [[0.7429, 0.7805, 0.7785], [0.9359, 0.9679, 0.9327], [0.7801, 0.7687, 0.7485], [0.5121, 0.5009, 0.4878], [0.3526, 0.339, 0.3222], [0.205, 0.188, 0.1711], [0.1188, 0.1059, 0.09173], [0.05507, 0.05019, 0.04386]],
])


def preetham_horizontal_irradiance(turbidity: float, zenith_deg: float, height: int = 128) -> np.ndarray:
    """RGB irradiance on a horizontal plane under ``preetham_sky_latlong`` (sun in the x-z
    plane): sum over texels of L cos(theta) dOmega, dOmega = (2 pi / W)(pi / H) sin(theta).
    Domain as ``preetham_sky_latlong``; error: the midpoint rule at this height (<0.5% at 128)."""
    z = math.radians(float(zenith_deg))
    img = preetham_sky_latlong(height, (math.sin(z), 0.0, math.cos(z)), turbidity).astype(np.float64)
    h, w = img.shape[:2]
    theta = np.pi * (np.arange(h) + 0.5) / h
    weight = np.clip(np.cos(theta), 0.0, None) * np.sin(theta) * (2 * np.pi / w) * (np.pi / h)
    return (img * weight[:, None, None]).sum(axis=(0, 1))


def mitsuba3_sunsky_scales_for_luxcore(turbidity: float, zenith_deg: float) -> tuple:
    """(sun_scale, sky_scale) that bring a Mitsuba 3 ``sunsky`` to LuxCore's daylight units
    (a LuxCore sun of gain 1; LuxCore ``sky2`` of gain 1) at this turbidity and sun zenith angle.

    Formula: sun_scale = Y(``luxcore_sun_irradiance``) / Y(``MITSUBA3_SUN``), sky_scale =
    Y(``preetham_horizontal_irradiance`` x ``luxcore_sky2_scale``) / Y(``MITSUBA3_SKY``), Y the
    luminance (``lights.luminance``), the tables bilinear on their common grid.  Check: a white
    6x6 floor under LuxCore 2.11.2 sky2 alone (T 2.2, zenith sun, gain 8e-5; 256 spp) has a
    luminance irradiance of 14.21e3 per unit gain, the formula's sky part 14.26e3.  Mitsuba's
    scales are one float each: the colours of the models differ (LuxCore's sun is Preetham's,
    bluer than Mitsuba's Hosek-Wilkie sun: 1.3x in blue at the zenith, more near the horizon;
    Mitsuba's zenith sky is redder: R 2x) and are not carried.  Range: sun 5e4-7.6e4 above 30 deg
    of elevation; sky ~5e4-7e4.  Domain T in [2, 10], zenith in [0, 85] deg (clamped; Mitsuba's
    sun is ~0 below 2 deg of elevation).  Error: the tables' noise (~1%) and interpolation."""
    from .lights import luminance
    zen = float(np.clip(zenith_deg, 0.0, 85.0))
    tb = float(np.clip(turbidity, LUXCORE_SUN_TURBIDITY[0], LUXCORE_SUN_TURBIDITY[-1]))
    mi_sun = _bilinear(MITSUBA3_SUN, tb, zen, LUXCORE_SUN_ZENITH_DEG)
    mi_sky = _bilinear(MITSUBA3_SKY, tb, zen, LUXCORE_SUN_ZENITH_DEG)
    lux_sun = np.asarray(luxcore_sun_irradiance(tb, zen))
    lux_sky = preetham_horizontal_irradiance(tb, zen) * np.asarray(luxcore_sky2_scale(tb, zen))
    return luminance(lux_sun) / luminance(mi_sun), luminance(lux_sky) / luminance(mi_sky)


def sky_world_latlong(height: int, sun, up, turbidity: float, color_rgb, scale: float,
                      luxcore_units: bool) -> np.ndarray:
    """(height, 2 height, 3) float32 Blender-frame lat-long image of a canonical sky world's
    sky (no sun): ``preetham_sky_latlong`` x ``sky_tint``; for a LuxCore/LuxRender source
    (``luxcore_units``) the lower hemisphere is LuxCore sky2's (``below_horizon="luxcore"``
    times ``luxcore_sky2_ground_scale``), else black.  ``sun``/``up`` unit vectors (Blender
    frame).  Domain and bound as those functions."""
    sun = np.asarray(sun, dtype=np.float64)
    up = np.asarray(up, dtype=np.float64)
    zenith_deg = math.degrees(math.acos(float(np.clip(sun @ up, -1.0, 1.0))))
    dirs = _latlong_directions(height, "blender")
    img = preetham_sky_rgb(dirs, sun, turbidity, up, below_horizon="luxcore" if luxcore_units else "black")
    if luxcore_units:
        img[dirs @ up < 0.0] *= np.asarray(luxcore_sky2_ground_scale(turbidity, zenith_deg))
    return (img * sky_tint(color_rgb, scale, turbidity, zenith_deg, luxcore_units)).astype(np.float32)
