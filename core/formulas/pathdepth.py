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
