"""What the pbrt and Mitsuba writers read alike from a canonical ``sky`` / ``sun_sky`` world
(neither renderer has LuxCore's sky): its colours as RGB and its sun's irradiance, once for both.

Canonical sky worlds keep the source renderer's own parameters (``sun_color``, ``sun_gain``,
``sun_turbidity``, default the sky's ``turbidity``); ``World.scale`` multiplies sun and sky."""
from __future__ import annotations

import numpy as np

from ..core.formulas import sky as skyf
from ..core.formulas import spectra


def sky_colour(value, warn, what: str) -> np.ndarray:
    """A sky or sun colour as linear RGB by the rule every writer uses (spectra.to_rgb,
    emission: a float is grey, a spectrum its colour); a texture has no constant colour:
    white, warned through ``warn(code, message)``."""
    try:
        return np.asarray(spectra.to_rgb(value, "emission"), dtype=np.float64)
    except (TypeError, KeyError):
        warn("approximated-light", f"{what} that is not a constant colour taken as white")
        return np.ones(3)


def sun_of_sky_world(wd, turbidity: float, zenith_deg: float, warn) -> tuple:
    """``(irradiance RGB, sun turbidity)`` of a ``sun_sky`` world's sun: LuxCore's measured sun
    (formulas.sky.sun_irradiance) of ``sun_color`` x ``World.scale`` x ``sun_gain`` at the sun's
    turbidity (default the sky's ``turbidity``) and zenith angle."""
    p = wd.params
    sun_t = float(p.get("sun_turbidity", turbidity))
    colour = sky_colour(p.get("sun_color", 1.0), warn, "sun colour")
    irr = skyf.sun_irradiance(colour, float(wd.scale) * float(p.get("sun_gain", 1.0)), sun_t, zenith_deg)
    return irr, sun_t
