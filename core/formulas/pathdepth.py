"""Path-length conventions -> canonical ``max_depth`` (path segments from the camera).

Facts:

* Canonical ``max_depth`` is Mitsuba's: 1 = only emitters seen directly,
  2 = direct lighting (Mitsuba 3 docs, "path" integrator, ``max_depth``).
* pbrt ``maxdepth`` counts bounces: 0 = emitters seen directly, 1 = direct
  lighting, so ``max_depth = maxdepth + 1`` (pbrt-v3 book sec. 14.5.4;
  ../shared/notes/RENDERERS.md notes the same off-by-one against Tungsten).
* LuxRender 1.x ``SurfaceIntegrator "path" "integer maxdepth"`` (default 16; bidirectional
  ``eyedepth``) is taken as LuxCore's count: pyluxcore's ParseLXS, the only reader of .lxs
  that runs here, passes ``maxdepth`` unchanged to LuxCore's ``path.maxdepth`` (checked:
  ``maxdepth 5`` -> ``path.maxdepth 5``). LuxRender 1.x itself is not checked.
* LuxCore ``path.pathdepth.total`` (default 6; older ``path.maxdepth``) and its per-kind
  caps count path vertices, and the last vertex samples no light, so LuxCore depth d is
  the canonical (Mitsuba) ``max_depth`` d for d >= 2. LuxCore depth 1 renders about direct
  lighting (veach-mis against Mitsuba max_depth 2: depth 1 x0.956, depth 2 x1.009), so it
  is read as 2, an approximation of ~4%. Measured in session 3 on luxcore cornell (diffuse cap 4): pbrt
  ``maxdepth 3`` matches LuxCore (27.52 dB, mean x1.000, seed floor 26.15) and Cycles at
  ``c - 2`` bounces per kind matches (30.49 dB aligned against the floor 30.10, mean
  x1.000); the earlier pbrt-like reading (d + 1) gave one bounce too many (x1.068).

Exact integer maps; domain depth >= 0, and the canonical -1 (Mitsuba: unbounded), which
the bounce-counting renderers cannot say: it becomes ``UNBOUNDED_BOUNCES`` (Cycles' own cap;
Russian roulette ends paths long before), never 0 (emitters only: matpreview rendered black).
"""

#: bounce count written for an unbounded canonical depth (max_depth < 0)
UNBOUNDED_BOUNCES = 1024


def bounces_to_max_depth(bounces: int) -> int:
    """pbrt / LuxRender / LuxCore bounce count -> canonical max_depth (``+ 1``)."""
    return int(bounces) + 1


def max_depth_to_bounces(max_depth: int) -> int:
    """Inverse of :func:`bounces_to_max_depth`, never below 0; unbounded (< 0) ->
    ``UNBOUNDED_BOUNCES``."""
    if int(max_depth) < 0:
        return UNBOUNDED_BOUNCES
    return max(int(max_depth) - 1, 0)


def lux_depth_to_max_depth(depth: int) -> int:
    """LuxCore path depth (``path.pathdepth.total``, ``path.russianroulette.depth``) or
    LuxRender ``maxdepth``/``eyedepth`` ->
    canonical ``max_depth``: ``max(d, 2)``. Exact for d >= 2; LuxCore 1 renders ~0.96 of
    direct lighting (the nearest canonical depth, 2)."""
    return max(int(depth), 2)


def max_depth_to_lux_depth(max_depth: int) -> int:
    """Canonical ``max_depth`` -> LuxCore path depth or LuxRender ``maxdepth``: ``m`` for m >= 1; unbounded (< 0) ->
    ``UNBOUNDED_BOUNCES``. Canonical 0 and 1 (nothing / emitters seen directly) have no LuxCore
    depth (LuxCore's 1 already adds direct lighting): written as 1, the caller warns."""
    if int(max_depth) < 0:
        return UNBOUNDED_BOUNCES
    return max(int(max_depth), 1)


# --- LuxCore's per-kind caps (added by the pbrt-rows helper, session 4) -------------------

#: LuxCore 2.x path engines' depths when a .cfg sets none: ``path.pathdepth.total`` 6 and the
#: per-kind caps ``path.pathdepth.diffuse/glossy/specular`` 4/4/6 (slg PathTracer defaults;
#: importers/luxcore/reader.py LUXCORE_DEPTH_CAPS). Measured with pyluxcore 2.11.2 on luxcore
#: cornell (64 px, 64 spp, one thread): a cfg with only ``path.maxdepth = 5`` renders bit-for-bit
#: the image of ``pathdepth.total/diffuse/glossy = 5`` (1.041x the image of total 5 alone): the
#: old key sets every kind, not only the total.
LUXCORE_DEFAULT_TOTAL = 6
LUXCORE_DEFAULT_CAPS = {"diffuse": 4, "glossy": 4, "specular": 6}


def luxcore_depth_caps(cfg_depths: dict) -> tuple:
    """(total, {kind: cap}) a LuxCore path engine renders with, in LuxCore's own count (which is
    the canonical ``max_depth`` for d >= 2, see the module docstring), from the integer values
    of a .cfg's keys ``path.pathdepth.total``, ``path.pathdepth.<kind>`` and ``path.maxdepth``
    (absent keys left out of ``cfg_depths``).

    Rule (slg PathTracer::ToProperties; measured, see LUXCORE_DEFAULT_CAPS): ``path.maxdepth``
    without any ``path.pathdepth.*`` key sets the total and every kind; otherwise the total is
    ``path.pathdepth.total`` (else ``path.maxdepth``, else 6) and each kind its key or its default.
    Exact; domain: non-negative integers."""
    kinds = tuple(LUXCORE_DEFAULT_CAPS)
    new = [k for k in ("total",) + kinds if f"path.pathdepth.{k}" in cfg_depths]
    if "path.maxdepth" in cfg_depths and not new:
        d = int(cfg_depths["path.maxdepth"])
        return d, {k: d for k in kinds}
    total = int(cfg_depths.get("path.pathdepth.total", cfg_depths.get("path.maxdepth", LUXCORE_DEFAULT_TOTAL)))
    return total, {k: int(cfg_depths.get(f"path.pathdepth.{k}", LUXCORE_DEFAULT_CAPS[k])) for k in kinds}


def luxcore_binding_depth(total: int, caps: dict, kinds) -> tuple:
    """The one depth (LuxCore count) that ends the same paths as LuxCore's total ``total`` and
    per-kind ``caps`` in a scene whose surfaces scatter only with the event kinds ``kinds``
    (subset of "diffuse", "glossy", "specular"): ``(min(total, max(caps[k] for k in kinds)), exact)``.

    LuxCore ends a path at a vertex once the path's count of that vertex's kind reaches the
    kind's cap, or its length the total (slg PathDepthInfo). A path of one kind k therefore ends
    at ``min(total, caps[k])``. ``exact`` is True when that holds for every path: one kind, or
    every present kind's cap >= total (the total binds). With several kinds under the total, a
    path mixing them can be longer than any one cap (up to the total): the value is then that of
    the paths of the kind with the highest cap, a lower bound of the mixed paths' length.
    Empty ``kinds`` (no scattering surface) -> ``(total, True)``."""
    kinds = [k for k in kinds if k in caps]
    if not kinds:
        return int(total), True
    depth = min(int(total), max(int(caps[k]) for k in kinds))
    exact = len(set(kinds)) == 1 or min(int(caps[k]) for k in kinds) >= int(total)
    return depth, exact


#: canonical BSDF kind -> the LuxCore event kind its LuxCore counterpart counts a bounce as
#: (slg BSDFEvent of matte/mattetranslucent DIFFUSE; glossy2, metal2, roughglass, disney GLOSSY;
#: mirror, glass, archglass SPECULAR). Structural kinds (mix, mask, bump, normal_map, two_sided,
#: interface) scatter through their children and are left out.
_EVENT_KIND = {"diffuse": "diffuse", "diffuse_transmission": "diffuse",
               "coated_diffuse": "glossy", "coated_conductor": "glossy", "rough_dielectric": "glossy",
               "principled": "glossy", "measured": "glossy",
               "dielectric": "specular", "thin_dielectric": "specular"}


def scattering_kind(kind: str, params: dict) -> "str | None":
    """The LuxCore event kind ("diffuse", "glossy", "specular") of a canonical material of
    ``kind`` with ``params`` (a conductor is "glossy" with a roughness above 0, else
    "specular"); None for a structural kind or one of unknown scattering (passthrough)."""
    if kind == "conductor":
        def rough(v):
            try:
                return float(v) > 0
            except (TypeError, ValueError):
                return True         # a textured roughness
        return "glossy" if any(rough(params.get(k, 0.0)) for k in ("alpha_u", "alpha_v")) else "specular"
    return _EVENT_KIND.get(kind)
