"""Measured causes of the benchmark's shortfalls from the noise floor (the report's reading).

Each ``Cause`` says, for the rows it matches (``scene`` and ``target`` are ``fnmatch``
patterns on the bench scene name and the target), which feature costs the PSNR, and how that
was measured (a command, a copy of the file with one thing changed, the figures). A cause
also carries a signature (``when``): a test on the row's own figures (brightness ratio,
render error, a warning) that must still hold in the run being reported. When a fix lands and
the signature no longer holds, the cause is not shown, and the row says what the conversion
report says or "unexplained": the report never keeps a stale reason.

``kind`` tells who owns the cause: "conversion" (a reader or writer of this project, ``fix``
names the file and function), "renderer" (a reference renderer, or the harness's way of running
it, differs from the source renderer in this feature: not the converter's error).

Rows no entry matches are explained by the conversion report's warnings only (the features the
converter itself says it approximated or dropped), and those that have none say "unexplained".
"""
from __future__ import annotations

import fnmatch
import os
import math
from dataclasses import dataclass, field
from typing import Callable


@dataclass(frozen=True)
class Signature:
    """A test on a result row, with the words the report prints for it."""
    text: str
    test: Callable[[dict], bool] = field(compare=False)

    def __call__(self, row: dict) -> bool:
        try:
            return bool(self.test(row))
        except (TypeError, ValueError, KeyError):
            return False


def _num(row, key):
    try:
        return float(row.get(key))
    except (TypeError, ValueError):
        return math.nan


def ratio_between(lo, hi):
    """Mean linear radiance of the converted render over the reference's in [lo, hi]."""
    return Signature(f"mean radiance x{lo:g}-{hi:g} of the reference",
                     lambda r: lo <= _num(r, "mean_ratio") <= hi)


def error_contains(text):
    """The render or conversion failed with a message containing ``text``."""
    return Signature(f"fails with \"{text}\"", lambda r: r.get("status") != "ok" and text in (r.get("error") or ""))


def warned(text):
    """The conversion report has a warning whose "code: message" contains ``text``."""
    return Signature(f"the conversion warns \"{text}\"", lambda r: text in (r.get("warning_details") or ""))


def short_above(db):
    """The aligned shortfall from the noise floor is above ``db``."""
    return Signature(f"more than {db:g} dB short", lambda r: _num(r, "shortfall_db") > db)


#: the text files of a written scene: a LuxCore .cfg names its .scn, a .lxs its .lxm/.lxo
_SCENE_TEXT = (".cfg", ".scn", ".lxs", ".lxm", ".lxo", ".xml", ".pbrt")


def _output_text(row):
    """The converted scene's text: the output file and the scene text files beside it."""
    path = row.get("output_file") or ""
    try:
        with open(path, errors="replace") as f:
            text = [f.read(2_000_000)]
        folder = os.path.dirname(path)
        for name in sorted(os.listdir(folder)):
            other = os.path.join(folder, name)
            if other != path and name.lower().endswith(_SCENE_TEXT) and os.path.isfile(other):
                with open(other, errors="replace") as f:
                    text.append(f.read(2_000_000))
        return "\n".join(text)
    except OSError:
        return None


def output_lacks(text):
    """The converted file exists and does not contain ``text``."""
    return Signature(f"the converted file has no \"{text}\"",
                     lambda r: (t := _output_text(r)) is not None and text not in t)


def output_has(text):
    """The converted file contains ``text``."""
    return Signature(f"the converted file has \"{text}\"",
                     lambda r: (t := _output_text(r)) is not None and text in t)


def output_matches(pattern, what):
    """The converted file matches the regular expression ``pattern`` (``what`` says it in words)."""
    import re
    rx = re.compile(pattern)
    return Signature(f"the converted file has {what}",
                     lambda r: (t := _output_text(r)) is not None and rx.search(t) is not None)


def all_of(*sigs):
    return Signature("; ".join(s.text for s in sigs if s.text), lambda r: all(s(r) for s in sigs))


def always():
    return Signature("", lambda r: True)


@dataclass(frozen=True)
class Cause:
    scene: str | tuple  # fnmatch pattern(s) on the bench scene name
    target: str
    feature: str  # the feature, in a few words (the report's "cause" column)
    cause: str  # what differs, and where
    measured: str  # how it was measured, with the figures
    kind: str = "conversion"  # "conversion" | "renderer"
    fix: str = ""  # for kind "conversion": file, function and the change
    when: Signature = field(default_factory=always)
    partial: bool = False  # measured to explain part of the shortfall only

    def matches(self, row: dict) -> bool:
        scenes = (self.scene,) if isinstance(self.scene, str) else self.scene
        return (any(fnmatch.fnmatchcase(row.get("scene", ""), p) for p in scenes)
                and fnmatch.fnmatchcase(row.get("target", "") or "", self.target) and self.when(row))


#: warnings that change no expected pixel value: names, the sampler's pattern (noise only), and the
#: tessellation of a rectangle or a cube (exact: two or twelve triangles)
_NEUTRAL = ("renamed:", "default-target:", "sampler '", ": rectangle of object ", ": cube of object ")


def ruled_out(row: dict) -> list:
    """What was measured and found NOT to cause ``row``'s shortfall (for rows still unexplained)."""
    return [n.text for n in RULED_OUT if n.matches(row)]


def reported_features(row: dict) -> list:
    """The conversion report's warnings of ``row`` that name an approximated or dropped feature."""
    details = [d.strip() for d in (row.get("warning_details") or "").split(" | ") if d.strip()]
    return [d for d in details if d != "..." and not any(n in d for n in _NEUTRAL)]


def explain(row: dict) -> list:
    """The measured causes (``Cause``) matching ``row``, in table order."""
    return [c for c in CAUSES if c.matches(row)]


_BUMP_MEASURED = (
    "the source rendered by LuxCore with its two bumptex lines removed (128x96, 64 spp) is 1.92x as "
    "bright as the source and matches the conversions: Mitsuba 3 37.8 dB aligned, Cycles 35.3, LuxRender "
    "(ParseLXS) 34.8, pbrt-v3 29.8 (noise floor 35.1).")

CAUSES: list = [
    # --- LuxCore bump-proc: a procedural bump map lost on every other target --------------------
    Cause("luxcore bump-proc", "mitsuba-3", "procedural bump map (fbm, through a scale texture) dropped",
          "Mitsuba has no fbm texture, so the bump is dropped (warned); the bump darkens the LuxCore "
          "render (shading normals tilted away from the light).", _BUMP_MEASURED,
          fix="a baked height map (the procedural-texture bake in progress for Mitsuba).",
          when=ratio_between(1.6, 2.3)),
    Cause("luxcore bump-proc", "pbrt-v3", "procedural bump map lost (scale texture parameters)",
          "pbrt-v3 has fbm and bump maps, but the scale texture that scales the fbm by 0.05 is written "
          "as `\"rgb tex1\" [1 1 1] \"rgb tex2\" [1 1 1]`: the LuxCore reader stores a scale texture's "
          "operands as `tex1`/`tex2`, the pbrt writer reads `tex`/`scale` (the pbrt reader's names). "
          "fbm's globalmapping3d (x20) is not written either.", _BUMP_MEASURED,
          fix="one canonical naming of the scale texture's operands: importers/luxcore/textures.py "
              "and importers/luxrender/textures.py `scale` -> `tex`/`scale` as the pbrt reader does "
              "(or exporters/pbrt/textures.py scale branch accepting tex1/tex2); the fbm mapping "
              "as a pbrt texture transform.",
          when=all_of(ratio_between(1.6, 2.3), output_has('"rgb tex1" [ 1 1 1 ]'))),
    Cause("luxcore bump-proc", "luxrender", "procedural bump map lost (fbm 3-D mapping not written)",
          "the .lxs keeps the fbm and the scale texture but not the fbm's globalmapping3d "
          "transformation (scale 20), so the noise is 20x coarser and the bump is flat.", _BUMP_MEASURED,
          fix="exporters/luxrender: write a 3-D texture's mapping (LuxRender `coordinates` \"global\" "
              "with the transform around the Texture statement).",
          when=all_of(ratio_between(1.6, 2.3), output_lacks("global"))),
    Cause("luxcore bump-proc", "blender", "procedural bump map lost in the Blender stand-in",
          "the fbm is shown as Blender noise (warned at import) and the Cycles render equals the "
          "no-bump render: the stand-in gives no visible bump.", _BUMP_MEASURED,
          when=ratio_between(1.6, 2.3)),
    # --- pixel filter defaults ----------------------------------------------------------------------
    Cause(("luxcore simple", "luxcore cornell", "luxcore bump-proc"), "pbrt-v3",
          "pixel filter (LuxCore default against pbrt's box 0.5)",
          "the LuxCore scenes set no film.filter, so LuxCore filters with its default "
          "(Blackman-Harris of width 2, measured in importers/luxcore/reader.py); the pbrt-v3 file then "
          "had no PixelFilter (only what is set) "
          "and rs_pbrt uses pbrt's box of 0.5 px: a sharper, noisier image.",
          "the pbrt-v3 conversion with `PixelFilter \"triangle\" \"float xwidth\" [1.5] \"float "
          "ywidth\" [1.5]` added (rs_pbrt, 128 px, 64 spp): luxcore simple 31.72 -> 38.77 dB aligned "
          "(floor 39.34), luxcore cornell 22.34 -> 26.47 (floor 30.18); luxcore bump-proc without its "
          "bump: pbrt-v3 29.8 dB against 35-38 for the other renderers.",
          kind="renderer", partial=True,
          fix="importers/luxcore/reader.py now stores LuxCore's default filter when the .cfg sets none "
              "(the signature then no longer holds).",
          when=output_lacks("PixelFilter")),
    # --- LuxCore per-kind depth caps ------------------------------------------------------------------
    Cause("luxcore cornell", "[mb]*", "path depth: LuxCore's diffuse-bounce cap (default 4)",
          "LuxCore caps diffuse and glossy bounces at 4 by default (path.pathdepth.diffuse/glossy) "
          "below the scene's total of 5; the other renderers apply the total to every bounce, so they "
          "add a fifth diffuse bounce (4-7% brighter).",
          "the source with `path.pathdepth.diffuse = 5` and `path.pathdepth.glossy = 5` added: 1.040x "
          "as bright as the source; Mitsuba 3 27.11 -> 29.78 dB aligned, Cycles 26.17 -> 28.12 (floor "
          "30.18); the conversions' mean ratio 1.067 -> 1.025.",
          kind="renderer", partial=True, when=ratio_between(1.02, 1.12)),
    # --- caustics: bdpt against path tracers ---------------------------------------------------------
    Cause("caustic-glass (pbrt-v3)", "[mlb]*", "integrator: the source's bdpt caustic",
          "the source renders with pbrt's bdpt, which finds the spotlight's caustic through the glass; "
          "the renderers of these targets here are unidirectional path tracers (Mitsuba 3 has no bdpt; "
          "the harness renders LuxCore with PATHCPU; Cycles), which cannot reach a point light through "
          "a specular surface.",
          "the source with `Integrator \"path\"` rendered by rs_pbrt (128 px, 64 spp) is 0.80x as "
          "bright as the bdpt source and matches the conversions: Mitsuba 3 21.79 dB, LuxCore 21.78 "
          "aligned, Cycles 20.54 (noise floor 21.57).", kind="renderer", when=ratio_between(0.4, 0.9)),
    # --- Blender import: smooth shading of meshes without normals ------------------------------------
    Cause("cornell-box (mitsuba3)", "blender", "smooth shading of the imported cubes",
          "the Mitsuba cubes become 8-vertex display meshes without normals; Blender 5 makes every "
          "face smooth unless it is marked sharp, so Cycles shades the boxes with vertex normals "
          "interpolated across their corners.",
          "the saved imported.blend with the faces of meshes without custom normals set flat "
          "(use_smooth False) renders 35.00 dB instead of 27.33 (noise floor 36.39); bpy 5.0.1 "
          "makes a mesh built through foreach_set smooth (use_smooth True, no sharp_face attribute).",
          fix="importers/blender_meshes.py build_mesh: `me.polygons.foreach_set(\"use_smooth\", "
              "np.zeros(n, bool))` (or a sharp_face attribute) when the mesh has no normals.",
          when=short_above(4.0)),
    Cause("cornell-sample", "blender", "pixel filter not imported (Cycles' Blackman-Harris 1.5 px)",
          "the scene's `PixelFilter \"box\"` (pbrt: radius 0.5 px) is read into the canonical "
          "render settings but the Blender import sets no Cycles filter, so Cycles uses its default "
          "Blackman-Harris of 1.5 px: a softer image than rs_pbrt's.",
          "the saved imported.blend with Cycles' pixel filter set to box, width 1 px: 24.98 -> 27.88 dB "
          "(noise floor 28.25); gaussian 1 px: 27.32.",
          fix="the Blender builder's render settings (importers/): scene.cycles.pixel_filter_type / "
              "filter_width from the canonical filter (box, gaussian; the nearest for the others), "
              "and the walker back.",
          when=short_above(1.0)),
    # --- Mitsuba-only conductor tint, Beckmann -> Trowbridge-Reitz -----------------------------------
    Cause("veach-mis (mitsuba3)", "pbrt-v3", "conductor specular_reflectance 0.3 dropped; Beckmann as GGX",
          "the plates are Beckmann roughconductors with specular_reflectance 0.3 (a Mitsuba-only "
          "factor): pbrt-v3 has no such factor (warned: dropped, 3.3x brighter reflections) and the "
          "Beckmann alpha is written for pbrt's Trowbridge-Reitz (warned). Most of the shortfall, "
          "not all of it.",
          "the Mitsuba source without specular_reflectance and with distribution ggx (Mitsuba 3, 128 px, "
          "64 spp) is 27.01 dB from the pbrt-v3 render (18.05 from the source; floor 33.81); without "
          "specular_reflectance only: 21.62.",
          partial=True, when=warned("specular_reflectance dropped")),
    # --- LuxCore's environment gamma -------------------------------------------------------------------
    Cause("luxcore alloy", "[mb]*", "environment map gamma (LuxCore applies 2.2 to the EXR) dropped",
          "LuxCore's infinite light applies its `gamma` (default 2.2) to the image, EXR included; the "
          "LuxCore reader stores it (world params gamma 2.2), but the Mitsuba 3 writer and the Blender "
          "world use the EXR as linear, without a warning, so their sky is brighter.",
          "the source with `scene.lights.inf.gamma = 1` is 1.60x as bright as the source; the "
          "Mitsuba 3 and Cycles conversions are 23.2 and 23.3 dB aligned from it (15.7 and 15.8 from "
          "the source; floor 36.4), mean ratio 1.79 -> 1.11. With every material matte 0.5 in both, "
          "Mitsuba is still 1.65x as bright as LuxCore: the light, not the materials.",
          fix="exporters/mitsuba/lights.py (envmap) and the Blender world import: apply the stored "
              "gamma to the image (bake x^gamma) or warn; Mitsuba 3 and Cycles have no such parameter.",
          partial=True, when=ratio_between(1.4, 2.2)),
    # --- Mitsuba 3 sunsky with the sun at the zenith ---------------------------------------------------
    Cause("*", "mitsuba-3", "sky: Mitsuba 3's sunsky renders black with the sun at the zenith",
          "the LuxCore sky2 (sun at its default zenith direction) is written as a Mitsuba 3 `sunsky` with "
          "`sun_direction` (0, 1, 0); Mitsuba 3.9.1 renders that sky black, so the scene loses its sky "
          "light (the mean falls to about a third).",
          "a 16x16 Mitsuba 3 render of that sunsky alone: 0 in every channel, with or without the sun; "
          "the sun tilted to 37 degrees of elevation: 0.08-0.16; to 0.06 degrees off the zenith: 0.02 "
          "(and the twosided conversion with that tilt stays at 6.8 dB): the sky model near the zenith "
          "differs from LuxCore's sky2, not only the exact vertical.",
          kind="renderer", partial=True,
          when=all_of(output_has('<vector name="sun_direction" x="0" y="1" z="0"/>'), ratio_between(0.0, 0.7))),
    # --- rs_pbrt: image environment maps -----------------------------------------------------------
    Cause("*", "pbrt-v3", "environment map image: rs_pbrt renders it as a constant",
          "rs_pbrt 0.9.12 reads no EXR or PFM environment image: an `infinite` light with such a "
          "`mapname` renders as a constant radiance of 1 (times `scale`), so the sky's sun and "
          "colours are lost in the pbrt-v3 render (the file itself names the image).",
          "a matte plane (Kd 0.5) under `LightSource \"infinite\"` with mapname luxcore sky.exr, "
          "matpreview envmap.exr or a written .pfm renders 0.500 in every channel, the same as with "
          "`\"rgb L\" [1 1 1]` (and 1.500 with `\"rgb scale\" [3 3 3]`).",
          kind="renderer", partial=True,
          # rs_pbrt helper (session 3): the harness now gives rs_pbrt a Radiance .hdr copy of such a
          # map (bench/pbrt_text.py envmaps_to_hdr), so this holds only for a harness without it
          when=all_of(output_matches(r'"string mapname" \[ "[^"]*\.(exr|pfm)" \]', "an EXR/PFM mapname"),
                      ratio_between(0.2, 1e9),
                      Signature("the harness gives rs_pbrt the map as it is (no .hdr copy)",
                                lambda r: not hasattr(__import__("pbrt_text"), "envmaps_to_hdr")))),
    # --- LuxRender targets of Mitsuba scenes: twosided and dotted names --------------------------------
    Cause(("cornell-box (mitsuba3)", "veach-bidir (mitsuba3)"), "luxrender",
          "Mitsuba twosided as doubleside; material names with \".\"",
          "Mitsuba's twosided BSDFs are written as LuxRender `doubleside` materials with a front "
          "material only, and material names keep Blender's \".002\" suffixes; through ParseLXS "
          "both go wrong in LuxCore (the twosided walls render 2.4x too bright, the dotted names lose "
          "their material: the green wall renders white).",
          "on the written .lxs, every doubleside replaced by its front material and every \".\" in "
          "material names replaced by \"_\": cornell-box 11.67 -> 34.99 dB aligned (floor 36.39; "
          "doubleside alone 15.05, names alone 11.67), veach-bidir 7.72 -> 16.80 (floor 18.13).",
          fix="exporters/luxrender (in progress by the Lux work: names with \".\", twosided).",
          when=all_of(output_has('"doubleside"'), output_lacks('backnamed'))),
    # --- Mitsuba's unlimited path depth -------------------------------------------------------------
    Cause(("matpreview (mitsuba3)", "matpreview (mitsuba 0.5)", "mitsuba-cbox (mitsuba 0.5)"), "pbrt-v3",
          "path depth: Mitsuba's unlimited depth (-1) written as 0 bounces",
          "the source sets max_depth -1 (unlimited); pathdepth.max_depth_to_bounces(-1) gives 0, so "
          "the pbrt file says `\"integer maxdepth\" [ 0 ]`: emitters seen directly, no lighting at all "
          "(the black matpreview).",
          "the written pbrt-v3 file with maxdepth 64 instead of 0: matpreview (mitsuba3) 3.85 -> 15.83 "
          "dB (floor 30.91; the rest: the environment map, see its row), matpreview (mitsuba 0.5) 4.10 -> "
          "15.69, mitsuba-cbox (mitsuba 0.5) mean x0.048 -> x0.083 of the reference (still dark: a "
          "second cause, open).",
          fix="core/formulas/pathdepth.py max_depth_to_bounces and the pbrt, LuxRender and LuxCore "
              "writers: max_depth -1 (unlimited) is no count of bounces; write a large depth "
              "(or leave the target's default and warn) instead of 0.",
          partial=True, when=output_matches(r'"integer maxdepth" \[ ?0 ?\]', "maxdepth 0")),
    Cause("mitsuba-cbox (mitsuba 0.5)", "lux*", "path depth: Mitsuba's unlimited depth (-1) written as 0 bounces",
          "the source sets maxDepth -1 (unlimited); the LuxCore and LuxRender files get depth 0 "
          "(`path.pathdepth.total = 0`, `\"integer maxdepth\" [0]`).",
          "the written files with depth 64 instead of 0: LuxCore 18.45 -> 36.14 dB aligned, LuxRender "
          "18.12 -> 32.95 (floor 40.08).",
          fix="as for pbrt-v3: core/formulas/pathdepth.py max_depth_to_bounces(-1) and the Lux writers.",
          partial=True, when=output_matches(r'"integer maxdepth" \[ ?0 ?\]|pathdepth\.total = 0', "depth 0")),
    # --- render failures named by the renderer --------------------------------------------------------
    Cause("*", "pbrt-v3", "mix material amount written as a float texture",
          "pbrt-v3's mix material looks its `amount` up as a spectrum texture (pbrt-v3 MixMaterial: "
          "GetSpectrumTexture(\"amount\")), and the file declares the texture `\"float\"`, so "
          "rs_pbrt stops (pbrt-v4's mix takes a float amount).",
          "rs_pbrt's own message on the written file (`Couldn't find spectrum texture named ... for "
          "parameter \"amount\"`).",
          fix="exporters/pbrt: for pbrt-v3, declare a texture used as a mix amount as \"spectrum\" "
              "(or write a spectrum copy of it).",
          when=error_contains('for parameter "amount"')),
    Cause("*", "mitsuba-0.6", "envmap gamma (a Mitsuba 0.6 parameter) rejected by Mitsuba 3",
          "the 0.6 file gives the envmap emitter a `gamma` (a Mitsuba 0.6 envmap parameter); the "
          "file renders here through Mitsuba 3's upgrade, which has no such parameter and stops "
          "on the unreferenced property.",
          "Mitsuba 3.9.1's message on the written file (`unreferenced property in emitter plugin of "
          "type \"envmap\"`; the file's `<float name=\"gamma\" value=\"2.2\"/>`).", kind="renderer",
          when=all_of(error_contains('emitter plugin of type "envmap"'), output_has('name="gamma"'))),
    # --- Mitsuba 0.6 targets of Lux scenes: the scale texture ----------------------------------------
    Cause("*", "mitsuba-0.6", "scale texture: written empty, and absent from Mitsuba 3",
          "the 0.6 writer writes LuxCore/LuxRender scale textures as `<texture type=\"scale\"/>` with "
          "no operand (the Lux readers store `tex1`/`tex2`, exporters/mitsuba/materials.py `texture` "
          "reads `tex`/`scale`), which Mitsuba 0.6 would reject too; and the file renders here "
          "through Mitsuba 3's upgrade, and Mitsuba 3 has no scale texture at all.",
          "the written XML (e.g. luxcore bump-proc: `<texture type=\"scale\" id=\"scaled_bumpmap\"/>`); "
          "Mitsuba 3.9.1: `Plugin \"scale\" not found`.",
          fix="the scale operands' naming (see the pbrt-v3 row of luxcore bump-proc); for a scaled "
              "bump height, the bumpmap's own `scale` (exporters/mitsuba/materials.py bump branch already "
              "folds a tex/scale pair into it).",
          when=error_contains('"scale"')),
    # --- ParseLXS: area lights left to LuxCore's AUTO direct light sampling ----------------------------
    Cause(("killeroo-simple (pbrt-v3)", "veach-mis (mitsuba3)"), "luxrender",
          "area light not sampled: ParseLXS leaves LuxCore's direct light sampling on AUTO",
          "LuxRender 1.x samples every area light; the .lxs has no such switch, and pyluxcore's "
          "ParseLXS gives the emitting material LuxCore's `emission.directlightsampling.type` AUTO, "
          "which leaves the small light sphere (radius 3, L 2000) out of direct lighting: only the "
          "sphere itself is seen, the killeroos and walls are black (the same fault the LuxCore "
          "writer avoids by writing ENABLED, exporters/luxcore/materials.py).",
          "the written .lxs parsed by bench/lxs_fixups.parse_lxs_fixed, saved as a LuxCore scene "
          "and rendered by LuxCore (48x48, 16 spp, threads=1, against rs_pbrt): 8.44 dB aligned "
          "as parsed (= the lxs render), 22.30 with `__bench_emit_0.emission.directlightsampling.type "
          "= \"ENABLED\"` (the LuxCore conversion: 22.50; noise floor 29.28). veach-mis the same way "
          "(its spheres as the LuxCore writer's PLYs, 64x36, 256 spp, against Mitsuba 3 at 256 spp, "
          "floor 38.49): 14.81 dB as parsed, 26.82 with ENABLED on the three light materials.",
          kind="renderer",
          fix="bench/lxs_fixups.py (harness, not the writer): set emission.directlightsampling.type "
              "ENABLED on every emitting material after parsing.",
          when=all_of(output_has('AreaLightSource'), short_above(10.0))),
    # --- helper blender-view (session 3): the Blender import rendered by Cycles ---------------------
    Cause(("mitsuba-cbox (mitsuba3)", "mitsuba-cbox (mitsuba 0.5)", "killeroo-simple (pbrt-v3)",
           "matpreview (mitsuba3)", "matpreview (mitsuba 0.5)"), "blender",
          "Cycles' own noise at equal spp (above the source renderer's)",
          "Mitsuba 3 adds each sample to every pixel its filter covers (the gaussian of radius 2 px "
          "averages noise over neighbours, lifting its seed-to-seed floor); Cycles importance-samples "
          "the same filter, one pixel per sample, so at the bench's 64 spp its noise alone exceeds "
          "the floor. The brightness matches (mean x0.996-1.002).",
          "the saved imported.blend (after the light-path fix below) rendered by Cycles at 8x the spp "
          "(512) against the 64-spp reference: mitsuba-cbox (mitsuba3) 40.27 dB (floor 38.37; at 64 spp "
          "35.67; Cycles' own seed-to-seed 34.37), mitsuba-cbox (0.5) 41.14 (floor 40.08; 35.62), "
          "killeroo-simple 31.84 (floor 31.15; 30.05; Cycles seed-to-seed 30.79), matpreview (mitsuba3) "
          "32.96 (floor 30.91; 29.54), matpreview (0.5) 27.01 (floor 25.34; 23.05). The Mitsuba cbox with "
          "a box filter instead has a seed-to-seed floor of 32.57 dB, not 38.37.",
          kind="renderer", when=all_of(ratio_between(0.98, 1.02), short_above(1.0))),
    Cause("lux1 26path", "blender", "shinymetal cube: the reference (ParseLXS) renders it grey",
          "the cube's LuxRender shinymetal is read as a conductor and Cycles shows it gold; pyluxcore's "
          "ParseLXS renders shinymetal grey-white (the known ParseLXS defect, docs/STATUS.md Issue 5), "
          "so the reference is not LuxRender's look.",
          "the Cycles render and the reference compared with the cube's box (x 20-65, y 75-123 of "
          "128x128) copied from the reference: 19.45 -> 27.12 dB aligned, the floor masked the same "
          "way 27.96; inside the box Cycles has x0.57/0.58/0.27 (R/G/B) of the reference.",
          kind="renderer", when=all_of(ratio_between(0.9, 1.0), short_above(3.0))),
    Cause("luxcore alloy", "blender", "metal2 roughness: LuxCore's 0.1 shown as GGX alpha 0.1",
          "the metal2 floor (and the metal half of the mix) renders brighter and sharper in Cycles: "
          "the canonical alpha 0.1 (Cycles roughness 0.316) is smoother than what LuxCore renders for "
          "`uroughness` 0.1 (not the default n/k: ruled out below).",
          "the saved imported.blend with every Metallic BSDF at roughness 0.562 (alpha 0.316, the "
          "square root of LuxCore's 0.1) instead of 0.316: 25.47 -> 27.53 dB aligned, mean x1.081 -> "
          "x1.036; roughness 0.1: 23.05 (floor 36.41). The rest (the matte/metal mix half, 1.4-2.3x "
          "as bright in its lower blocks) is not measured.",
          fix="not the roughness convention: LuxCore's metal2 alpha is uroughness itself (a metal2 "
              "sphere at u 0.1 is 40.57 dB from Mitsuba's GGX alpha 0.1; RuledOut below), so the "
              "sharper lobe is Cycles' Metallic BSDF at that alpha against LuxCore's; not measured further.",
          partial=True, when=ratio_between(1.03, 1.12)),
    # mitsuba-writer helper (session 3): measured on the written files (bench --width 64/128,
    # /tmp/cmp-style copies with one thing changed, rendered by bench/render.py against reference.npy)
    Cause("*", "mitsuba-3", "sky frame: sunsky without to_world (its zenith is local +Z)",
          "Mitsuba 3.9.1's sunsky has its zenith on its local +Z (not the scene's +Y): a sunsky written "
          "with a Y-up sun_direction and no to_world has a zenith sun on its horizon, and the sky renders "
          "black (the earlier reading \"black with the sun at the zenith\" was this frame).",
          "a white rectangle facing +Y under sunsky sun_direction (0, 1, 0): irradiance 0 without "
          "to_world, the zenith sky's (0.20, 0.30, 0.47) with to_world = rotate x -90 (tests/"
          "test_mitsuba_sky_textures.py); luxcore twosided -> Mitsuba 3 mean x0.35 -> x0.65 with the "
          "to_world alone (64x48, 32 spp).",
          fix="exporters/mitsuba/lights.py world(): to_world = object_from_blender(world matrix) (done).",
          when=all_of(output_has('type="sunsky"'), output_lacks('name="to_world"'))),
    Cause(("lux1 fullcornell", "luxcore twosided", "luxcore sky*"), "mitsuba-3",
          "sky and sun in LuxCore units written unscaled (x~1e-5)",
          "LuxCore's sky2 and sun are in LuxCore's units (a gain-1 sun gives ~1e5 on a white plane); "
          "Mitsuba 3's sunsky at scale 1 gives ~1-2 (sun) and ~0.1-0.9 (sky).",
          "lux1 fullcornell at 64 px, 32 spp: 7.46 -> 15.67 dB with sun_scale/sky_scale from "
          "formulas.sky.mitsuba3_sunsky_scales_for_luxcore (14.07 aligned at 128 px, 64 spp once the "
          "scaled images are written instead of 0.5; mean still x0.34). The sky part checked: a white "
          "6x6 floor under LuxCore sky2 alone (T 2.2, zenith) has 14.21e3 luminance irradiance per unit "
          "gain, the formula 14.26e3; twosided's floor under the sky alone: Mitsuba x0.93-0.97 of LuxCore.",
          fix="exporters/mitsuba/lights.py _lux_sunsky_units (done).",
          when=all_of(output_has('type="sunsky"'), output_lacks('name="sky_scale"'))),
    Cause("luxcore twosided", "mitsuba-[03]*", "sky below the horizon: black in Mitsuba's sunsky",
          "LuxCore's sky2 renders a bright ground below the horizon; Mitsuba's sunsky is black there. "
          "The camera sees that ground behind the checker plane (18% of the pixels) and the glossy "
          "face of the two-sided quad reflects it.",
          "the Mitsuba 3 render (64x48, 32 spp) with its black background pixels given the reference's "
          "values: 7.18 -> 11.96 dB (the other pixels alone 11.1; noise floor there 24.7). The 0.6 "
          "file (valid 0.6: a Y-up sky) is read by Mitsuba 3's upgrade as a Z-up sky: with the 3 "
          "file's to_world and sky_scale added it renders as the Mitsuba 3 file (6.46 -> 7.18 dB).",
          kind="renderer", partial=True, when=all_of(output_has('type="sunsky"'), short_above(8.0))),
    Cause("luxcore alloy", "mitsuba-[03]*", "environment gamma: now baked (linear EXR copy)",
          "LuxCore's infinite light reads its EXR with gamma 2.2; the Mitsuba writer now writes "
          "textures/<name>_gamma2.2_linear.exr = x^2.2 (formulas.envmap.apply_image_gamma) for both "
          "versions, so neither needs a gamma parameter (the 0.6 file loads through Mitsuba 3's upgrade).",
          "64x85, 32 spp: Mitsuba 3 15.6 -> 22.75 dB (24.95 aligned; floor 32.4), mean x1.79 -> x1.06; "
          "0.6: render failed -> 22.75.",
          fix="exporters/mitsuba/lights.py _gamma_baked (done).",
          when=all_of(output_has('type="envmap"'), output_lacks('_linear.exr'))),
    Cause("lux1 26path", "mitsuba-*", "LuxRender shinymetal read as one conductor (Kr as its tint)",
          "the LuxRender reader reads shinymetal (a Blinn glossy lobe with Fresnel from Ks plus a "
          "mirror lobe from Kr, materials/shinymetal.cpp) as one rough conductor with eta/k from Ks and "
          "specular_reflectance Kr: 0.6 x 0.4 where LuxRender reflects about Ks + Kr.",
          "the written Mitsuba 3 file (128 px, 64 spp) with material_4 as a blendbsdf (weight 0.4) of a "
          "GGX roughconductor `none` x (1, 1, 0) at alpha 0.34 and a conductor `none` x (1, 1, 0) (the "
          "two lobes as bench/lxs_fixups.py renders the source): 22.25 -> 24.54 dB aligned (floor "
          "24.80), mean x0.966 -> x1.007.",
          fix="importers/luxrender/materials.py shinymetal: a canonical mix of the two lobes (as "
              "lxs_fixups 13), for every target.",
          when=warned("shinymetal 'material_4' read as conductor")),
    Cause("luxcore simple-mat", "mitsuba-3", "image alpha channel read as RGB (mix amount)",
          "mixmat's amount is `imagemap_alpha` (LuxCore imagemap `channel = alpha`): the Mitsuba "
          "writer writes the bitmap without the channel, so Mitsuba weighs the blend by the image's "
          "RGB (nearly white, mean 249/255) instead of its alpha.",
          "the written file with imagemap_alpha pointing at an EXR of rgba.png's alpha: 18.49 -> "
          "18.97 dB aligned (64x48, 32 spp; floor 21.35). Not the cause: the pixel filter (box 17.73, "
          "gaussian stddev 0.3 18.14, tent 18.33, as written 18.49); path depth 5 instead of 7 "
          "(LuxCore's diffuse cap 4): 18.94.",
          fix="exporters/mitsuba/textures.py image: a texture with canonical `channel` written as a "
              "single-channel copy of the image (core/png.py, Assets.channel_image: done in session 4).",
          partial=True, when=all_of(output_has('id="imagemap_alpha"'), output_lacks("_alpha.png"))),
    Cause("luxcore bump-proc", "mitsuba-*", "baked bump weaker than LuxCore's (fine fbm octaves)",
          "the fbm bump baked at 512 px (exporters/bake.py) darkens the surfaces less than LuxCore's "
          "own fbm bump: the texels lose the octaves finer than 1/512 of the uv square, which carry "
          "most of the gradient.",
          "the written Mitsuba 3 file (128x96, 64 spp): mean x1.14 of the reference, 31.37 dB aligned "
          "(floor 34.93); both bumpmaps at scale 1.3: x0.96, 31.75 dB; 1.6: x0.82, 29.70; the white "
          "floor's bump off: x1.82, 22.77 (the red object's off: 29.80).",
          fix="exporters/bake.py: a higher default resolution for bump heights, or a "
              "gradient-preserving (box-filtered derivative) bake; see the bake_resolution knob.",
          partial=True, when=all_of(warned("baked at 512 px"), ratio_between(1.05, 1.3))),
    # --- helper blender-view (session 3), continued ------------------------------------------------
    Cause("luxcore twosided", "blender",
          "LuxCore glossy2 ks read as a coat tint, not its Fresnel F0",
          "LuxCore's glossy2 without `index` takes ks as the coat's Schlick reflectance at normal "
          "incidence (0.5 here); the LuxCore reader stores ks as `specular_reflectance` of a "
          "coated_diffuse with the default IOR 1.5 (F0 0.04), so the coat reflects an eighth as much "
          "(the Blender view shows the coat with the canonical IOR; a coloured ks such as simple-mat's "
          "green (0, 0.5, 0) has no single IOR).",
          "the saved imported.blend of luxcore twosided with the Principled coat IOR 5.83 (F0 0.5 = ks) "
          "instead of 1.5: 26.19 -> 28.21 dB aligned (floor 29.25), mean x0.980 -> x0.988; IOR 4 (F0 "
          "0.36): 27.84. simple-mat's green ks (0, 0.5, 0) as IOR 5.83 on every channel: 18.25 -> 17.71 "
          "(no gain: the tint matters).",
          fix="importers/luxcore/materials.py glossy2: without `index`, int_ior from ks "
              "((1 + sqrt(F0)) / (1 - sqrt(F0)), grey ks) and no specular_reflectance; a coloured ks needs a "
              "tinted coat (warned).",
          partial=True, when=all_of(warned("glossy2"), short_above(1.5))),   # fixed: 3.06 -> 1.05 dB short
    # --- pbrt-v3 helper (session 3) --------------------------------------------------------------------
    Cause("veach-mis (mitsuba3)", "pbrt-v3",
          "Beckmann lobes and the specular_reflectance factor approximated (pbrt has neither)",
          "pbrt-v3 metal has only Trowbridge-Reitz lobes and no factor on the Fresnel term: the "
          "writer now maps the Beckmann alpha to the GGX alpha of the same median cone (x0.833, "
          "formulas.roughness.beckmann_to_ggx_alpha) and folds the factor 0.3 into eta/k with the "
          "same hemispherical albedo (formulas.fresnel.scaled_conductor_eta_k); GGX's longer tail "
          "and the Fresnel curve's grazing rise remain. The rest is the renderers' difference.",
          "Mitsuba 3 alone (128x72, 64 spp, floor 33.81): the source with the BSDF as written (GGX "
          "0.833 alpha, eta 3.09/2.23/2.00, k 0, no factor) is 27.47 dB from the source (GGX alone "
          "with the factor kept: 27.68; identity alpha 26.02; 0.70 alpha 28.58); the pbrt-v3 render "
          "is 29.27 dB from that Mitsuba render (mean x1.06, in the clipped light) and rs_pbrt's own "
          "seed-to-seed floor is 32.05. The conversion went 18.05 -> 25.48 dB with these fixes.",
          partial=True,
          fix="exporters/pbrt/materials.py (done: _roughness, _scaled_eta_k); what is left is the "
              "lobe shape (a quantile of 0.72 fits this scene best: roughness.beckmann_to_ggx_alpha "
              "quantile argument).",
          when=warned("Beckmann alpha written as the Trowbridge-Reitz alpha")),
    Cause("luxcore bump-proc", "pbrt-v3", "pbrt's fbm is band-limited to the pixel footprint",
          "LuxCore sums all 8 octaves of the fbm at 20x the world frequency (globalmapping3d, now "
          "written as the Texture's CTM); pbrt-v3's FBm drops the octaves finer than the ray "
          "differentials' footprint (texture.cpp: octaves = clamp(-1 - log2(len2)/2, 0, max)), so at "
          "bench sizes the bump is filtered flat and the floor keeps its unbumped brightness.",
          "the pbrt-v3 file with the 3-D mapping written (TransformBegin ... Texture) renders the same "
          "22.07 dB aligned (mean x1.88; 96x72, 32 spp, floor 31.32) as without it, and so does the "
          "scale 0.05 -> 5 (x100); on a 4-unit plane at 64 px the same fbm gives pixel std 0.047 at "
          "texture scale 1 and 0.003 at LuxCore's x20. LuxCore with the bump removed is 1.92x as bright "
          "(see the Mitsuba row): pbrt-v3 renders that image.",
          kind="renderer", partial=True,     # against the no-bump source pbrt-v3 is 29.8 dB, the others 35-38
          when=all_of(ratio_between(1.6, 2.3), output_has("TransformBegin"))),
    Cause("luxcore cornell", "pbrt-v3", "path depth: LuxCore's depth counts one more than pbrt's",
          "the scene's path.pathdepth.total 5 is read as pbrt's 5 bounces (formulas.pathdepth: "
          "\"LuxCore counts like pbrt\") and LuxCore's diffuse cap 4 is not applied; the rs_pbrt "
          "renders say LuxCore's total 5 with diffuse 4 is pbrt's maxdepth 3 (and the Mitsuba row's "
          "diffuse/glossy 5 measurement, x1.04, is pbrt's maxdepth 4): LuxCore counts path vertices "
          "after the camera, like Mitsuba's max_depth, not bounces.",
          "the pbrt-v3 file (no maxdepth: pbrt's 5) with `\"integer maxdepth\"` 2 / 3 / 4 / 5 / 8 (rs_pbrt "
          "96x72, 128 spp, against LuxCore at 32 spp, floor 26.15): 25.16 / 27.52 / 26.24 / 24.98 / "
          "23.13 dB aligned, mean red x0.89 / x1.000 / x1.07 / x1.12 / x1.19.",
          fix="core/formulas/pathdepth.py and importers/luxcore/reader.py: LuxCore path.pathdepth.total "
              "N is canonical max_depth N (not N + 1), and a diffuse cap below the total lowers what "
              "other targets get (pbrt maxdepth = min(total, diffuse) - 1 for a diffuse scene).",
          when=all_of(ratio_between(1.03, 1.25), output_lacks("maxdepth"))),
    Cause("lux1 fullcornell", "pbrt-v3", "sky image: rs_pbrt renders the PFM sky as radiance 1",
          "the sunsky's sky is written as an infinite light with a Preetham PFM (mean radiance "
          "724/1161/1913), which rs_pbrt 0.9.12 renders as a constant 1 (see the environment-map "
          "row); almost all the light inside this box is sky light.",
          "the pbrt-v3 file with `\"rgb L\"` the PFM's solid-angle mean instead of the mapname: 8.94 -> "
          "15.11 dB aligned (96x96, 16 spp, floor 21.07), mean x0.14 -> x0.37; without the sky light "
          "x0.25/0.10/0.08, without the sun x0.004; the PFM re-encoded as Radiance .hdr (which rs_pbrt "
          "does read) 13.44 dB, mean x0.41/0.32/0.32: with the sky read, the room is still ~2.7x "
          "darker than the reference (the sky's scale, not measured further). The image is mostly "
          "clipped white.",
          kind="renderer", partial=True,
          when=all_of(output_matches(r'"string mapname" \[ "[^"]*\.pfm" \]', "a PFM mapname"),
                      ratio_between(0.03, 0.2))),
    Cause(("cornell-box (mitsuba3)", "mitsuba-cbox (mitsuba 0.5)", "mitsuba-cbox (mitsuba3)"), "pbrt-v3",
          "rs_pbrt's own noise is above the source's noise floor",
          "the converted render matches the source's brightness (mean x0.999 / x0.998) and its error "
          "is rs_pbrt's sampling noise: rs_pbrt's seed-to-seed PSNR is below Mitsuba's (its path "
          "integrator's variance with this sampler), so the pair cannot reach the Mitsuba floor.",
          "cornell-box 128 px 64 spp: rs_pbrt seed 0 against seed 1 of the written file 34.97 dB "
          "(Mitsuba's floor 36.39); the seed 0 render is 36.57 dB from the source, seed 1 34.21. "
          "mitsuba-cbox (mitsuba 0.5) 64 px 32 spp: rs_pbrt floor 34.55 (Mitsuba ldsampler 39.78), "
          "seeds 37.36 / 35.28 from the source. mitsuba-cbox (mitsuba3) 128 px 64 spp, after the reflectance "
          "spectra fix (27.17 -> 35.74 dB, mean x1.003): rs_pbrt floor 35.41 (Mitsuba 38.37), seeds "
          "38.29 / 35.51 from the source.",
          kind="renderer", when=all_of(ratio_between(0.98, 1.02), short_above(1.0))),
    Cause("luxcore simple-mat", "pbrt-v3", "alpha cut-out read from the image's luminance, not its alpha",
          "the back panel is LuxCore `mix` of `null` and the image matte with the amount read from the "
          "image's alpha channel: a cut-out the lights shine through. The writer now writes it as the "
          "shape's `alpha` texture (Writer._cutout; a `none` child of pbrt's `mix` still stops the ray), "
          "but pbrt reads a float image as its luminance (no channel choice, warned), and pbrt-v3 cuts "
          "only where alpha is 0.",
          "96x72, 32 spp, floor 21.22: as written before (opaque panel) 13.89 dB aligned, mean x0.79; with "
          "the shape alpha from the luminance (now) 18.37; with it from a PNG of the image's alpha "
          "channel (made with bpy for the test) 19.74, mean x0.98.",
          partial=True,
          fix="a texture of one image channel written as its own greyscale image for pbrt (needs a PNG "
              "reader in core/; exporters/pbrt/textures.py image branch).",
          when=all_of(warned("image channel 'alpha' not selectable"), short_above(1.0))),
    # --- Lux helper (session 3) --------------------------------------------------------------------
    Cause(("mitsuba-cbox (mitsuba3)", "matpreview (mitsuba3)", "cornell-box (mitsuba3)"), "luxcore",
          "LuxCore's own noise is above the source's noise floor",
          "the converted render has the source's brightness and its error is LuxCore's sampling noise "
          "(PATHCPU at equal spp is noisier than Mitsuba's path tracer), so the pair cannot reach the "
          "Mitsuba floor: with LuxCore's seed-to-seed MSE halved plus Mitsuba's, the noise alone gives "
          "the PSNR measured.",
          "64 px, 64 spp, threads=1 (bench/render.py render_file, seeds 0 and 1 of the written file): "
          "mitsuba-cbox (mitsuba3) -> LuxCore 33.14 dB from the source, LuxCore seed floor 31.65 "
          "(Mitsuba 37.92; noise alone predicts 33.7), mean x0.991; -> .lxs 34.80 (after the emission "
          "spectrum fix, was 32.00 at x0.926), floor 33.70; matpreview (mitsuba3) -> LuxCore 26.15, "
          "LuxCore floor 24.59 (Mitsuba 30.67; predicted 26.6), x1.028; cornell-box (mitsuba3) -> "
          "LuxCore 34.00, LuxCore floor 32.52 (Mitsuba 36.45; predicted 34.6), x1.000.",
          kind="renderer", when=all_of(ratio_between(0.96, 1.04), short_above(1.0))),
    Cause("mitsuba-cbox (mitsuba3)", "luxrender", "LuxCore's own noise (ParseLXS renders with LuxCore)",
          "after the emission-spectrum fix the .lxs render has the source's brightness; its error is "
          "LuxCore's sampling noise, above Mitsuba's floor.",
          "64 px, 64 spp, threads=1: 34.80 dB from the source (was 32.00, mean x0.926 -> x0.985), the "
          ".lxs render's own seed floor 33.70 (Mitsuba 37.92).",
          kind="renderer", when=all_of(ratio_between(0.96, 1.04), short_above(1.0))),
    Cause("mitsuba-cbox (mitsuba3)", "luxrender", "light spectrum converted as a reflectance",
          "the LuxRender writer converted the area light's spectrum to RGB as a reflectance (the LuxCore "
          "writer: as an emission): the light was 0.86x red and 1.05x green of LuxCore's.",
          "64 px, 64 spp, threads=1: 32.00 -> 34.80 dB, mean x0.926 -> x0.985.",
          fix="exporters/luxrender/params.py value(mode=\"emission\") for L (done).",
          when=ratio_between(0.9, 0.95)),
    Cause(("veach-mis (mitsuba3)", "matpreview (mitsuba 0.5)", "killeroo-simple (pbrt-v3)"), "luxcore",
          "LuxCore's own noise (part of the gap)",
          "LuxCore's PATHCPU at equal spp is noisier than the source renderer: its seed-to-seed PSNR "
          "is far below the reference's floor, so part of the shortfall is LuxCore's noise.",
          "threads=1, written file at seeds 0/1: veach-mis 64x36, 256 spp: 27.07 dB from Mitsuba 3 (after "
          "the specular_reflectance mix, was 25.69), LuxCore floor 28.72 against Mitsuba's 38.49 (noise "
          "alone predicts ~31.6); matpreview (mitsuba 0.5) 64x48, 64 spp: 16.58, LuxCore floor 16.88 "
          "(Mitsuba 25.51; predicted 19.4; the rough dielectric sphere is 0.5-1.3x blockwise); "
          "killeroo-simple 64 px, 64 spp: 27.46 against rs_pbrt, LuxCore floor 27.12 (rs_pbrt 30.18; "
          "predicted 28.4).",
          kind="renderer", partial=True, when=short_above(1.0)),
    Cause("veach-mis (mitsuba3)", "luxcore", "conductor specular_reflectance 0.3 folded into n/k",
          "the plates' Mitsuba `specular_reflectance` 0.3 (a factor on the Fresnel term) was folded "
          "into metal2's n/k, which keeps only the normal-incidence reflectance: seen at grazing "
          "angles the plates rendered 1.45x too bright. Now written exactly as LuxCore `mix` of the "
          "plain metal2 and a black matte (amount 0.7).",
          "64x36, 256 spp, threads=1, against Mitsuba 3: 25.69 -> 27.07 dB, mean x1.049 -> x1.008 (the "
          "plates' blocks x1.42-1.57 -> about 1).",
          fix="exporters/luxcore/materials.py _scaled_conductor (done).",
          when=all_of(output_lacks('_black.kd = 0 0 0'), warned("specular_reflectance folded"))),
    Cause("lux1 26path", "*", "LuxRender shinymetal: reference grey in ParseLXS, read as one conductor",
          "ParseLXS turned shinymetal into a grey matte (kd 0.9), so the reference was wrong; and the "
          "reader read it as one conductor with Kr as its tint (0.6 x 0.4 where LuxRender's glossy plus "
          "mirror lobes reflect 0.6 + 0.4). Now the harness renders it as its two lobes "
          "(bench/lxs_fixups.py fix-up 13) and the reader reads it so (formulas.fresnel.shinymetal_lobes).",
          "48 px, 64 spp, threads=1: the source with the shinymetal replaced by matte Kd 0.9 in both the "
          "reference and the conversion: LuxCore 18.41 -> 27.30 dB (floor 27.55): the whole gap; with "
          "fix-up 13 (floor 24.59 with the mix's noise) 22.52, and with the two-lobe reader 24.79.",
          fix="bench/lxs_fixups.py 13 and importers/luxrender/materials.py _shinymetal_lobes (done).",
          when=warned("shinymetal 'material_4' read as conductor")),
    # mitsuba-writer helper (session 3)
    Cause("lux1 fullcornell", "mitsuba-3", "substrate (glossy) Ks read as a tint, not the coat's F0",
          "the green wall's LuxRender substrate (glossy: Kd green, Ks an image) is read as a "
          "coated_diffuse whose Ks tints a 1.5-IOR coat (F0 0.04); LuxCore's glossy2, which renders "
          "the .lxs, takes Ks as the coat's normal-incidence reflectance, so its wall reflects the "
          "bright sky and saturates white where Mitsuba's stays green.",
          "the written Mitsuba 3 file (128 px, 64 spp) with material_18's roughplastic at int_ior 5.83 "
          "(F0 0.5) instead of the Ks image tint: 14.55 -> 17.06 dB aligned (floor 23.09), mean "
          "x0.878 -> x0.985.",
          fix="importers/luxrender (and luxcore) glossy: Ks as the coat's F0 (an IOR), as the "
              "blender-view entry for luxcore twosided says.",
          partial=True, when=all_of(warned("substrate 'material_18' read as coated_diffuse"),
                                    output_has('<ref name="specular_reflectance" id="Ks-map-green"/>'))),
    # Lux helper (session 3), continued
    Cause("matpreview (mitsuba 0.5)", "lux*", "LuxCore's roughglass for a nearly smooth dielectric",
          "the material sphere is Mitsuba's roughdielectric of Beckmann alpha 1e-4 (water, 1.33); "
          "written as LuxCore roughglass it renders dark and blotchy (LuxCore's roughglass, not the "
          "roughness: u 1e-3 and 1e-2 render the same). Now written as plain glass below alpha 1e-3.",
          "64x48, LuxCore at 1024 spp (threads=1) against Mitsuba 3 at 64 spp (floor 25.51): LuxCore "
          "21.53 -> 27.80 dB (mean x0.975 -> x1.007), .lxs 21.36 -> 27.78 (x1.111 -> x1.007); "
          "roughglass u 1e-3 21.62, 1e-2 21.49. At 64 spp LuxCore's own seed floor is 16.88 there.",
          fix="exporters/luxcore/materials.py near_smooth_dielectric (done, both Lux writers).",
          when=output_has("roughglass")),
    Cause(("mitsuba-cbox (mitsuba 0.5)", "matpreview (mitsuba3)"), "luxrender",
          "LuxCore's own noise (ParseLXS renders with LuxCore)",
          "the .lxs render has the source's brightness; its error is LuxCore's sampling noise, above "
          "Mitsuba's floor.",
          "64 px, 64 spp, threads=1: mitsuba-cbox (mitsuba 0.5) 34.91 dB from the source, mean x1.002, "
          "the .lxs render's seed floor 33.18 (Mitsuba 39.78; noise alone predicts 35.3); matpreview "
          "(mitsuba3) 27.31, x1.036, floor 26.49 (Mitsuba 30.67; predicted 28.0).",
          kind="renderer", when=all_of(ratio_between(0.96, 1.04), short_above(1.0))),
    # Lux reader helper (session 3): /tmp/luxread renders (bench/render.py, LuxCore threads=1)
    Cause("lux1 fullcornell", "mitsuba-3",
          "sky below the horizon: LuxCore's sky/sky2 ground lights the box, Mitsuba's sunsky is black there",
          "ParseLXS turns LuxRender's sunsky into LuxCore 1.x `sky` + `sun`, rendered as `sky2` + `sun` "
          "(bench/lxs_fixups.py 6), the LuxCore export's types too (the export is x0.94/0.95/0.95 of the "
          ".lxs, 28.36 dB aligned at 48 px, 64 spp). "
          "Most of the light inside fullcornell's box is the sky's lower hemisphere (LuxCore's bright "
          "ground), which Mitsuba 3's sunsky leaves black. The area light and the readers' materials "
          "are not the cause.",
          "48 px, 32 spp, the LuxCore export against the Mitsuba 3 export (each with one light kept): "
          "area light alone Mitsuba x0.93/0.99/0.95 of LuxCore; sky alone x0.23/0.27/0.31; LuxCore's sky2 "
          "with `ground.enable = 1`, `ground.color = 0 0 0` (the sky above the horizon only) falls from "
          "(980, 1306, 1139) to (316, 477, 571) mean, against Mitsuba's (229, 348, 356): the lower "
          "hemisphere is ~2/3 of the sky light; the rest (x0.72/0.73/0.62) is the sky model above it.",
          kind="renderer", partial=True,
          when=all_of(output_has('type="sunsky"'), ratio_between(0.2, 0.6))),
    Cause(("lux1 fullcornell", "luxcore twosided", "luxcore simple-mat"), "*",
          "Lux glossy ks is the coat's F0: read so for constant ks, a textured ks still a tint on IOR 1.49",
          "glossy2 without `index` takes ks as the coat's normal-incidence reflectance; the LuxCore and "
          "LuxRender readers now store the canonical coat's IOR from it (formulas.fresnel."
          "schlick_coat_from_f0; ks 0.5 -> IOR 5.83) and keep ks in the record for the Lux writers.",
          "a glossy2 sphere (kd 0.5/0.05/0.05, ks 0.5, u 0.1; 48 px, 256 spp, LuxCore threads=1, floor "
          "43.64) against its Mitsuba 3 export: 23.29 dB aligned as a tint on IOR 1.49 (mean G/B x0.645), "
          "29.95 with int_ior 5.83 (x0.954; red, the base under the coat, x0.90 -> x0.80).",
          fix="importers/luxcore/materials.py _glossy2_coat, importers/luxrender/materials.py _glossy_coat "
              "(done); a textured ks (fullcornell's green substrate) is still a tint on IOR 1.49 (warned).",
          partial=True, when=all_of(warned("read as the tint of the canonical coat's IOR"), short_above(1.0))),

    # gap helper (session 3): measured by ratio images against the source renderer, one change
    # at a time in the written file (/tmp/gapw, bench/render.py, LuxCore threads=1)
    Cause("veach-mis (mitsuba3)", "luxcore", "path depth one bounce short (LuxCore depth 2 for max_depth 3)",
          "the source's max_depth 3 (one indirect bounce) was written as LuxCore depth 2 "
          "(pathdepth.max_depth_to_bounces); LuxCore's depth counts path vertices, so 2 loses the "
          "indirect bounce: the walls at the image edges (lit mostly by the back wall) render dark.",
          "64x36, 256 spp, against Mitsuba 3 at 256 spp (floor 38.49): the written file 26.93 dB aligned "
          "(5x8 blocks of the clipped image: x0.65-0.77 in the bottom corners, x0.83-0.92 at the edges); "
          "path.pathdepth.total/diffuse/glossy/specular 3: 28.07 (reruns of one file 27.46-28.17), every "
          "block x0.96-1.04 but the smooth plate's x1.11-1.15; depth 1: 21.84.",
          fix="core/formulas/pathdepth.py max_depth_to_luxcore_depth, used by exporters/luxcore/writer.py "
              "(the lead's change).",
          partial=True, when=output_has("path.pathdepth.total = 2")),
    Cause("veach-mis (mitsuba3)", "luxcore", "Beckmann lobes as GGX (LuxCore's metal2 has only GGX)",
          "LuxCore's metal2 has only the Schlick (GGX) distribution; GGX's long tail spreads the "
          "3040-radiance small sphere over the smooth plate's dark half (Beckmann alpha 0.01 keeps it "
          "black): after the depth fix this is the systematic part of the gap, the rest is LuxCore's noise.",
          "64x36, Mitsuba 3 at 8192 spp as truth: LuxCore (depth 3, 8192 spp) 31.15 dB aligned; the "
          "Mitsuba source with distribution ggx at the written alpha (x0.833) 30.99 from it and 36.33 "
          "from the LuxCore render. Mitsuba GGX at alpha x0.6/0.7/0.75/0.9/1.0: 30.94/31.96/31.87/29.99/"
          "28.52 (x0.70 in the LuxCore file: 31.08, no gain there). LuxCore's seed floor at 256 spp 27.97 "
          "(Mitsuba's 38.49): LuxCore's noise plus this lobe predict ~28.5 dB, measured 27.5-28.2.",
          kind="renderer", partial=True, when=warned("beckmann roughness written as LuxCore's Schlick")),
    Cause("luxcore twosided", "mitsuba-[03]*", "sky2's lower hemisphere (ground) and glossy2's ks",
          "the remaining gap after the sky units and frame fixes (the earlier x1.6-2.0 was the sky_scale "
          "found 2.6x too high; now the floor is x0.96 on the eroded geometry mask, the image x0.66) is "
          "two things: LuxCore's sky2 lights the lower hemisphere (an environment camera under sky2 "
          "alone: 1.3-1.8x the zenith's luminance below the horizon) where Mitsuba's sunsky is black: "
          "the camera sees it past the floor and the panel's glossy face reflects it; and glossy2's ks "
          "read as a tint of a 1.5-IOR coat instead of its F0 (the panel reflects an eighth as much).",
          "64x48, 256 spp, LuxCore threads=1 (seed floor 38.33; Mitsuba's 38.68): the Mitsuba 3 export "
          "7.82 dB aligned from the source; from the source with a black matte plane 4000 units wide at "
          "z -0.01 (LuxCore's lower hemisphere blacked out): 27.52 (x0.991); the export with the panel's "
          "roughplastic int_ior 5.83 (F0 0.5) instead of specular_reflectance 0.5, against that source: "
          "32.93 (x1.004). Mitsuba's sunsky has no ground; the writer now warns; baking sky2 into an "
          "envmap would need LuxCore's sky2 (Hosek-Wilkie) model, which formulas.sky lacks.",
          kind="renderer", partial=True,
          when=all_of(warned("below the horizon (its ground) is not written"), short_above(1.0))),

    # rs_pbrt helper (session 3): the harness now gives rs_pbrt EXR/PFM/PNG light maps as Radiance
    # .hdr copies and shifts checkerboards to non-negative coordinates (bench/pbrt_text.py); measured
    # with bench/render.py at the bench's size and 64 spp, one change at a time in a copy of the
    # written file (/tmp/rs-bench2, commit 7e7378d): matpreview (mitsuba3) 10.68 -> 26.51 dB, (mitsuba
    # 0.5) 10.86 -> 22.38, luxcore alloy 8.61 -> 15.72 aligned, lux1 fullcornell 8.84 -> 13.66,
    # luxcore twosided 15.30 -> 7.52 (its sky, read at last, is black below the horizon: below)
    Cause(("matpreview (mitsuba3)", "matpreview (mitsuba 0.5)"), "pbrt-v3",
          "checkerboard at negative texture coordinates: rs_pbrt renders one check",
          "the floor's checkerboard is written with `\"float vdelta\" [ -14 ]` (Mitsuba's to_uv scale "
          "8 and pbrt's v flip), right for pbrt-v3, but rs_pbrt 0.9.12 computes the check as "
          "`(s.floor() as u32 + t.floor() as u32) % 2` and the u32 cast saturates negative values to 0: "
          "the floor renders as wide bands, not checks.",
          "the written file with vdelta -14 -> 2 (16 checks, the same pattern in pbrt-v3), rs_pbrt seed 0: "
          "matpreview (mitsuba3) 17.91 -> 27.74 dB (floor 30.91), (mitsuba 0.5) 17.03 -> 25.73 (floor 25.34).",
          kind="renderer", fix="bench/pbrt_text.py checkerboards_shifted (done: +256 checks on udelta/vdelta)",
          when=all_of(output_has('"checkerboard"'),
                      Signature("the harness gives rs_pbrt the checkerboard's offsets as written",
                                lambda r: not hasattr(__import__("pbrt_text"), "checkerboards_shifted")))),
    Cause("matpreview (mitsuba 0.5)", "pbrt-v3", "rs_pbrt's own noise is above the source's noise floor",
          "with the map read and the checks fixed the render matches the source's brightness (mean "
          "x0.997) and its error is rs_pbrt's sampling noise, which is above Mitsuba's on this scene.",
          "128x96, 64 spp: rs_pbrt seed 0 against seeds 1 / 2 of the written file 22.55 / 22.59 dB "
          "(Mitsuba's floor 25.34); seeds 0 / 1 / 2 from the source 25.73 / 22.38 / 22.38 (the bench "
          "renders seed 2).",
          kind="renderer", when=all_of(ratio_between(0.97, 1.03), short_above(1.0))),
    Cause("matpreview (mitsuba3)", "pbrt-v3", "rs_pbrt's own noise (and a firefly) above the source's floor",
          "with the map read and the checks fixed the remaining error is mostly rs_pbrt's noise: its "
          "seed-to-seed PSNR is below Mitsuba's; the bench's seed (sampler) 2 adds a firefly of radiance "
          "~1700 (mean x1.27, x1.09 without it). The rest, red x1.15 on the plastic, is not measured "
          "(Mitsuba's smooth plastic written as pbrt uber with roughness 0).",
          "128x96, 64 spp: rs_pbrt seed 0 against seeds 1 / 2 of the written file 27.45 / 27.96 dB "
          "(Mitsuba's floor 30.91); seeds 0 / 1 / 2 from the source 27.74 / 26.24 / 26.51, mean "
          "x1.092 / x1.090 / x1.274, max 23 / 66 / 1668.",
          kind="renderer", partial=True, when=all_of(ratio_between(1.03, 1.35), short_above(1.0))),
    Cause("luxcore alloy", "pbrt-v3", "environment map gamma (LuxCore applies 2.2 to the EXR) not baked",
          "LuxCore's infinite light applies its gamma 2.2 to sky.exr; the pbrt writer names the EXR "
          "as it is (pbrt has no gamma for a light map), so the sky is brighter (the Mitsuba writer "
          "bakes x^2.2 into a linear copy).",
          "the written file with the map replaced by a Radiance copy of sky.exr^2.2 (rs_pbrt, 128x171, "
          "64 spp): 15.73 -> 25.28 dB aligned (floor 36.41), mean x1.79 -> x1.09 (the Mitsuba 3 row with "
          "the gamma baked: 24.95).",
          fix="exporters/pbrt (the infinite light): bake the stored gamma into a linear copy of the map, "
              "as exporters/mitsuba/lights.py _gamma_baked does (formulas.envmap.apply_image_gamma).",
          partial=True,
          when=all_of(output_matches(r'"string mapname" \[ "[^"]*\.exr" \]', "an EXR mapname"),
                      output_lacks("_linear.exr"), ratio_between(1.4, 2.2))),
    Cause(("luxcore twosided", "lux1 fullcornell"), "pbrt-v3",
          "sky below the horizon: black in the baked Preetham map",
          "the sky is written as a Preetham lat-long PFM whose lower half is 0; LuxCore's sky2 (and the "
          "LuxRender sunsky through ParseLXS) lights the lower hemisphere (a ground): twosided's camera "
          "sees it past the floor, fullcornell's window lets it into the box.",
          "the written file with the PFM's lower half set to its horizon row (Radiance copy; rs_pbrt, "
          "64 spp): luxcore twosided 7.52 -> 20.74 dB aligned (floor 29.25), mean x0.669 -> x0.915 "
          "(the lower half as the mirrored upper half: 18.05); lux1 fullcornell 13.66 -> 16.81 (floor "
          "23.09), mean x0.335 -> x0.774.",
          fix="exporters/pbrt/sky.py (formulas.sky.preetham_sky_latlong): write LuxCore's radiance below "
              "the horizon (its sky2 ground model, which formulas.sky lacks) or warn, as the Mitsuba "
              "writer now does.",
          partial=True,
          when=Signature("the converted file's sky PFM is black below the horizon", lambda r: _sky_pfm_ground_black(r))),
    Cause("luxcore simple-mat", "blender", "coloured glossy2 ks: the coat's tint is not shown in Blender",
          "the LuxCore reader now reads glossy2's green ks (0, 0.5, 0) as a coat of IOR 5.83 (F0 0.5, the "
          "largest channel) tinted (0, 1, 0) (exact at normal incidence in Mitsuba, which applies the "
          "tint); the Blender builder's Principled coat drops `specular_reflectance`, so the coat "
          "reflects 0.5 white where LuxCore's reflects green.",
          "bench --scene \"luxcore simple-mat\" --targets blender,mitsuba-3,luxcore --no-knobs (128x96, 64 "
          "spp, floor 20.44): blender 17.72 dB aligned (the blender-view helper's 18.25 with the old "
          "IOR-1.49 tint, 17.71 with IOR 5.83 untinted: the same figure); mitsuba-3 18.58 (18.64 before); "
          "luxcore 21.09.",
          fix="importers/shading.py coated_diffuse: show a coloured specular_reflectance (e.g. a tinted "
              "Glossy layer over the base instead of the Principled coat).",
          partial=True, when=all_of(warned("coloured ks"), short_above(1.0))),

    # sky-ground helper (session 3): LuxCore sky2's lower hemisphere now baked (commits dcc6085,
    # 6c60c67, 1f50ea9); bench --no-knobs, 128 px, 64 spp, into /tmp/skyg-bench*
    Cause(("luxcore twosided", "lux1 fullcornell"), "pbrt-v*",
          "sky2's lower hemisphere: baked, in Preetham's shape scaled to sky2's downward irradiance",
          "LuxCore sky2 without ground.enable (its default) gives a direction below the horizon the sky "
          "formula with cos theta clamped to 0 and its true angle to the sun (sky2light.cpp "
          "ComputeSkyRadiance / ComputeRadiance; ground.enable gives ground.color x the zenith's Y "
          "instead, not read). The baked image now carries that continuation for a LuxCore/LuxRender "
          "sky, scaled per channel to sky2's irradiance on a plane facing down (formulas.sky."
          "LUXCORE_SKY2_GROUND_TO_PREETHAM, measured with a LuxCore environment camera). What remains: "
          "both hemispheres' angular shapes are Preetham's (sky2's lower rows rise to x1.4 of the "
          "horizon's towards the nadir at a zenith sun, Preetham's to x1.06; zenith/horizon 0.24 vs 0.36 "
          "at 45 deg).",
          "luxcore twosided -> pbrt-v3 7.52 -> 20.48 dB aligned (continuation alone) -> 22.33 (scaled; "
          "floor 29.25; the horizon-row fill was 20.74); lux1 fullcornell -> pbrt-v3 13.66 -> 16.22 -> "
          "16.32 (floor 23.09; the horizon-row fill 16.81: the rest of fullcornell is not this shape alone).",
          kind="renderer", partial=True,
          when=all_of(warned("LuxCore sky2's continuation of the horizon's sky"), short_above(1.0))),
    Cause(("luxcore twosided", "lux1 fullcornell"), "mitsuba-3",
          "LuxCore sky as an envmap of the baked image (sky2's lower hemisphere written)",
          "the Mitsuba 3 writer writes a LuxCore/LuxRender sky as an envmap of the pbrt writer's baked "
          "image (formulas.sky.sky_world_latlong) instead of sunsky, which is black below the horizon; a "
          "sun_sky's sun as a directional light of LuxCore's measured sun (Mitsuba 3 takes one environment "
          "emitter). Remaining: the Preetham shape of both hemispheres, as for pbrt (entry above).",
          "luxcore twosided -> mitsuba-3 7.60 -> 26.71 dB aligned (floor 29.25); lux1 fullcornell -> "
          "mitsuba-3 14.75 -> 16.27 (floor 23.09); a white floor under twosided's sky alone (16 px, 16 spp): "
          "Mitsuba x1.02 of LuxCore (tests/test_sky_ground_luxcore.py).",
          kind="renderer", partial=True,
          when=all_of(warned("with sky2's lower hemisphere"), short_above(1.0))),
    # helper alloy (session 4): LuxCore's metal2 n/k follow its own Fresnel curve; the reader now
    # reads them as the exact-Fresnel pair nearest that curve (importers/luxcore/materials.py
    # _as_exact_fresnel, formulas.lux_fresnel; commit 2059da0). bench --no-knobs, 128x171, 64 spp,
    # into /tmp/alloy-bench-*; one-thing copies of the source in /tmp/alloy (96x128, 64 spp, threads=1)
    Cause("luxcore alloy", "luxcore", "metal2 n/k: the reader's exact-Fresnel fit written back as n/k",
          "LuxCore's GeneralEvaluate (slg fresneltexture.cpp) clamps sin^2 of a real-Snell angle at 1 for "
          "n < 1: metal2's default n = k = 0.5 reflects 0.20 at 60 degrees (0.49 with the exact Fresnel). "
          "The reader reads it as eta 2.618, k 0, the conductor of the same R0 whose exact curve is nearest "
          "(0.035 RMS); "
          "the LuxCore writer writes that pair back as n/k, which LuxCore evaluates exactly (k 0, eta >= 1), "
          "so the round trip renders the fitted curve, not LuxCore's curve of 0.5/0.5 (a mid-angle bump "
          "no conductor has).",
          "the written scene.scn with its n/k lines removed (LuxCore's default back): 35.34 -> 36.37 dB "
          "(floor 36.40), mean x1.005 -> x0.999; the source with n 2.62, k 0 on both metal2: 35.24 dB from "
          "the source at another seed (floor 36.25); n 2.69 / 2.5 instead: 35.15 / 35.20 (not the fit's eta).",
          fix="exporters/luxcore/materials.py _metal2: when the source is a LuxCore metal2 and eta/k equal "
              "formulas.lux_fresnel.exact_eta_k_for_lux of its recorded n/k (0.5 when absent; the reader keeps "
              "fitted n/k in the source record), write the recorded n/k back (none for the default).",
          partial=True,
          when=all_of(output_matches(r"\.n = 2\.618033", "metal2 n 2.618 (the fit of 0.5)"), short_above(0.5))),
    Cause("luxcore alloy", "luxrender", "metal2 as a fresnelcolor of the same R0: another LuxCore curve",
          "the LuxRender writer writes the conductor as a fresnelcolor whose Kr keeps the normal-incidence "
          "reflectance (warned); ParseLXS hands it to LuxCore's fresnelcolor, which evaluates GeneralEvaluate "
          "with n = ApproxN(Kr), k = ApproxK(Kr) (2.25, 0.83 for Kr 0.1475): a curve 0.039 RMS from that of "
          "metal2's n = k = 0.5 (cosine-weighted).",
          "the LuxCore source with both metal2 given that fresnelcolor (Kr 0.1475, as written): 34.88 dB "
          "from the source at another seed (floor 36.25), mean x1.009; the bench row 34.85 (floor 36.40), "
          "unchanged by the reader's fit (R0 kept).",
          fix="exporters/luxrender/materials.py: write metal2's eta/k as a constant-n/k fresnel texture (a "
              "written .nk file through fresnelname, as spectral eta/k are) instead of a same-R0 fresnelcolor; "
              "not measured through ParseLXS. Exact only with the source's own n/k (see the luxcore entry).",
          partial=True,
          when=all_of(output_has("fresnelcolor"), warned("GeneralEvaluate"), short_above(1.0))),
    # mitsuba-rows helper (session 4): one change at a time on the written files (/tmp/mitsuba-rows-*,
    # bench/render.py at the bench's 128 px, 64 spp, seed 2, aligned PSNR against the bench reference)
    Cause(("luxcore twosided", "lux1 fullcornell"), "mitsuba-0.6",
          "LuxCore sky as an envmap of the baked image (sky2's lower hemisphere written)",
          "the Mitsuba 0.6 writer now writes a LuxCore/LuxRender sky as Mitsuba 3's does: an envmap (an "
          "OpenEXR of formulas.sky.sky_world_latlong; 0.6 and 3 share envmap's uv convention and to_world) "
          "instead of sunsky, which is black below the horizon, and a sun_sky's sun as a directional light. "
          "Remaining: the Preetham shape of both hemispheres, as for pbrt and Mitsuba 3 (entries above).",
          "bench.py --scene \"luxcore twosided\" --targets mitsuba-0.6,mitsuba-3 --no-knobs: mitsuba-0.6 "
          "6.79 -> 26.71 dB aligned (floor 29.25; mitsuba-3 26.71); lux1 fullcornell 7.01 -> 16.27 (floor "
          "23.09; mitsuba-3 16.27); tests/test_mitsuba_rows_sky06.py.",
          kind="renderer", partial=True,
          when=all_of(warned("Mitsuba 0.6 envmap"), short_above(1.0))),
    Cause("lux1 fullcornell", "mitsuba-0.6",
          "substrate textured Ks as a tint: its zero texels lose LuxCore's Schlick grazing reflection",
          "the green wall's substrate Ks is a binary image (76% of texels 0, 24% 255); the reader keeps it "
          "as the tint of a 1.49-IOR coat, so where Ks is 0 Mitsuba's coat reflects nothing and the wall is "
          "pure green (R = B = 0); LuxCore's glossy2 takes Ks as Schlick's F0, whose (1 - cos)^5 term "
          "reflects the bright sky at every texel, so its wall saturates white in all three channels.",
          "the written file with material_18's specular_reflectance removed (an untinted 1.49 coat): "
          "16.27 -> 18.66 dB aligned, every 16x16 block of the green wall's squared error 0 (int_ior 5.83 "
          "untinted 18.66; a blendbsdf by Ks of that plastic and a white mirror, LuxCore's F0 = 1 texels: "
          "18.65). The Mitsuba 3 file, same figures.",
          fix="importers/luxrender/materials.py (and luxcore) glossy with a textured ks: an untinted coat "
              "(or a mix by ks of the F0-0 coat and a mirror), not ks as the tint.",
          partial=True,
          when=all_of(warned("read as the tint of the canonical coat's IOR"),
                      output_has('<ref name="specularReflectance" id="Ks-map-green"/>'))),
    Cause("lux1 fullcornell", "mitsuba-*",
          "pixel-filter tail: splatted by Mitsuba, sampled by LuxCore (exact zeros beside clipped edges)",
          "both renderers filter with the same gaussian (LuxRender xwidth 2, alpha 2 = Mitsuba stddev 0.5) "
          "and agree in the mean, but Mitsuba gives every pixel within 2 px of a bright edge its small "
          "weight of each sample while LuxCore's tail comes from few samples: 1.5-2 px from an edge most "
          "LuxCore pixels are exactly 0. In 8-bit sRGB a leak of 0.01-1 beside fullcornell's clipped "
          "(radiance ~4000) sky and walls is 25-255 where the reference has 0: the one-pixel outlines of "
          "the red wall, the chart patches and the plastic monkey.",
          "the written file with the green fix above (18.66 dB): 96% of its squared error is in the 594 "
          "pixels where the reference is exactly 0 in a channel and Mitsuba is not; those set to 0: 32.7 "
          "(as written: 51% of the error, 16.27 -> 19.38). A LuxCore edge scene (a 1000-radiance quad, "
          "32 px, 256 spp, threads=1, GAUSSIAN 2/alpha 2, its Mitsuba 3 export): the column 1.7 px beyond "
          "the edge has mean 0.20 in LuxCore and 0.29 in Mitsuba, exactly 0 in 86% of LuxCore's rows and "
          "in none of Mitsuba's. Not the cause: the edge positions (box-filtered 384 px renders of both "
          "put the red wall's edges in the same pixel); the filter's width (Mitsuba box 11.77 dB, gaussian "
          "stddev 0.25 14.26, 0.4 15.80, tent 15.18, tent radius 1.5 16.20, as written 16.27).",
          kind="renderer", partial=True, when=short_above(1.0)),
    Cause("lux1 fullcornell", "mitsuba-*", "LuxRender imagemap gamma 2.2 of an 8-bit JPEG read as sRGB",
          "the colour chart (jpgtestimage.jpg, LuxRender imagemap gamma 2.2 by default) is written as a "
          "Mitsuba bitmap read as sRGB (warned): its dark texels (JPEG noise 1-6 of 255 in the blue patch's "
          "red) decode to ~1e-3 in Mitsuba and to ~1e-4 or 0 in LuxCore.",
          "on the written file with the green fix (18.66 dB): the JPEG as a linear EXR of (v/255)^2.2 read "
          "raw: 19.14; as that EXR rounded to 8 bits (consistent with LuxCore storing the decoded texels in "
          "bytes, which crushes v < 21 to 0): 19.45. The PNG map the same way: 18.66 (unchanged).",
          fix="exporters/mitsuba/textures.py image: a linear copy (x^gamma) of an 8-bit image whose gamma is "
              "not sRGB, read raw, as the envmap's _gamma_baked (a PNG through core/png.py; a JPEG needs a "
              "decoder the add-on lacks without bpy).",
          partial=True, when=all_of(warned("'Kd-map-jpgdiffuse': gamma 2.2 read as sRGB"), short_above(1.0))),
    Cause("luxcore simple-mat", "mitsuba-0.6", "Mitsuba 3's 0.x upgrade reads a bitmap's uoffset with uscale",
          "the 0.6 file maps the images with uscale/vscale 2/-2 and uoffset/voffset 0.25/2.25, which 0.6 "
          "applies as uv' = s uv + o (src/librender/texture.cpp Texture2D::eval); Mitsuba 3.9.1, which "
          "renders the 0.6 file here, upgrades them to uv' = s (uv + o) (measured on a gradient bitmap), so "
          "the textures are shifted in the bench's 0.6 render only.",
          "the 0.6 file with the four floats replaced by the equivalent toUV matrix: 17.52 -> 19.67 dB "
          "aligned (the Mitsuba 3 file: 19.68; floor 20.44). Not the cause: 0.6's null stand-in (a "
          "dielectric of IOR 1/1, now an opacity mask): 17.51.",
          kind="renderer",
          fix="bench/render.py _mitsuba_fix_text: for a 0.x file, an offset o with scale s rewritten o/s "
              "(or as to_uv), so that Mitsuba 3's upgrade computes s uv + o.",
          when=all_of(output_has('name="uoffset"'), output_has('name="uscale" value="2"'), short_above(1.0))),

    # cycles-rows helper (session 4): the Blender import rendered by Cycles; every figure from the
    # saved imported.blend (bench/render.py render_file(..., "cycles")) against the bench's reference,
    # 128 px wide, 64 spp unless said; bench --targets pbrt-v4,blender --no-knobs into /tmp/cycles-rows-bench
    Cause("veach-mis (mitsuba3)", "blender",
          "Cycles' own noise: the sphere lights are tessellated mesh lights",
          "after the fixes (importers/shading.py: specular_reflectance 0.3 as an exact Mix with a black "
          "Diffuse instead of the fold into IOR/Extinction, whose dielectric-like curve rose to 1 at "
          "grazing: the rough plates 1.3x too bright; one-sided emitters sampled on their front only) "
          "the render has the source's brightness and converges to the reference: what is left is "
          "Cycles' noise at equal spp. Its seed-to-seed PSNR is far below Mitsuba's: the three "
          "sphere emitters (radius 1 / 0.5 / 0.05, radiance 7.6 / 30 / 3040) are 3968-triangle "
          "display meshes that Cycles samples triangle by triangle, where Mitsuba samples each "
          "sphere's visible cone; and Cycles importance-samples the tent filter (one pixel per sample) "
          "where Mitsuba splats it.",
          "26.38 -> 27.99 dB with the Mix (1024 spp: fold 29.64, Mix 33.72), -> 28.51 with front-only "
          "sampling (bench, floor 33.81, mean x1.003); Cycles at 256 / 1024 spp 32.10 / 33.59; Cycles' "
          "seed-to-seed 26.23 -> 27.35 (Mitsuba 33.81); the three spheres replaced by Blender point "
          "lights of their radius (Cycles' sphere lights, soft falloff off; the walls x1.00): seed-to-"
          "seed 31.61, and, visible to the camera, 30.54 / 31.42 dB from the source at seeds 2 / 3 "
          "(mean x1.02 / x1.01) against 28.51 as meshes. A Blender sphere light for a sphere shape with "
          "an area emitter (importers/blender_builder.py) would take half the gap; not done (the builder "
          "is not this helper's).",
          kind="renderer", when=all_of(ratio_between(0.97, 1.03), short_above(1.0),
                                       Signature("the spheres are still mesh lights", lambda r: "shown as a "
                                                 "Cycles sphere light" not in (r.get("import_warning_details") or "")
                                                 + (r.get("warning_details") or "")))),
    Cause(("cornell-box (mitsuba3)", "veach-bidir (mitsuba3)", "luxcore twosided"), "blender",
          "Cycles' own noise at equal spp (above the source renderer's)",
          "the brightness matches and Cycles at 8x the spp passes the noise floor: the shortfall is "
          "Cycles' sampling noise at the bench's 64 spp (its filter importance-sampled, one pixel per "
          "sample, against Mitsuba's splatted tent and LuxCore's filter), not the conversion.",
          "cornell-box: 34.93 dB at 64 spp, 38.40 at 512 (floor 36.39), mean x0.998, Cycles' seed-to-"
          "seed 33.88; veach-bidir: 17.28 at 64 spp (16.87 before front-only emitter sampling), 19.26 "
          "at 512 (floor 18.03), x0.98, seed-to-seed 16.79; luxcore twosided: 28.21 aligned at 64 spp, "
          "30.72 at 512 (floor 29.25), x0.989, seed-to-seed 28.22 (29.08 in the bench after front-only "
          "emitter sampling).",
          kind="renderer", when=all_of(ratio_between(0.97, 1.03), short_above(1.0))),
    Cause("lux1 fullcornell", "blender",
          "LuxCore keeps a gamma-decoded 8-bit image in 8 bits (the JPEG chart's dark texels)",
          "the colour chart (jpgtestimage.jpg, imagemap gamma 2.2) is lit ~1000x and clipped white "
          "except where a channel is near 0: there LuxCore (ParseLXS) shows 0 where Cycles shows the "
          "decoded value. The Blender view now decodes v^2.2 exactly (it showed the sRGB curve, 16x too "
          "bright at 3/255: importers/shading_textures.py, done); LuxCore's texels behave as if rounded "
          "to 8 bits after the decoding (v < 21 of 255 -> 0), as the mitsuba-rows helper found for the "
          "Mitsuba row.",
          "per object (a ray-cast id map): the chart held 48% of the error (mse 3948, floor 1424); the "
          "gamma decoding 20.63 -> 21.71 dB aligned (floor 23.09; bench), the chart's mse 2116; the "
          "decoded value rounded to 1/255 in the shader (Vector Math multiply-add, floor, scale after the "
          "Gamma node): 22.25, the chart's mse 1333. The rest (the red wall 963 against 883, the png "
          "wall, the green substrate wall 351 against 0: all clipped white in the reference) is within "
          "1 dB.",
          kind="renderer", partial=True, when=short_above(1.0)),

    # pbrt-rows helper (session 4): one change at a time on the written pbrt-v3 files (/tmp/pbrt-rows*,
    # bench/render.py at the bench's 128 px, 64 spp; rs_pbrt now really at 64 spp: bench/pbrt_text.py
    # sampler_statement, before which every scene without "pixelsamples" rendered 16 spp)
    Cause("veach-mis (mitsuba3)", "pbrt-v3", "Beckmann lobes as GGX (no pbrt-v3 material has Beckmann)",
          "with rs_pbrt at the asked spp its own noise is below Mitsuba's (seed floor 34.9-37.0 against "
          "33.81), so the row's gap is systematic: almost all of it is the BSDF as written (Beckmann alpha "
          "as the GGX alpha of the same median cone, the factor 0.3 folded into eta/k); the rest is the "
          "two renderers on the same BSDF. pbrt-v3's metal, uber, substrate and plastic are all "
          "Trowbridge-Reitz; its tabulated `fourier` material cannot resolve the alpha 0.01 plate.",
          "128x72, 64 spp: Mitsuba 3 rendering the source with the BSDF as written (GGX, alpha x0.8326, "
          "eta 3.085/2.232/2.000, k 0, no factor) is 27.84 dB from the source (x0.998; its floor 33.63); "
          "the pbrt-v3 render is 30.28 / 30.73 dB (seeds 0 / 2) from that Mitsuba render and 25.81 / 26.01 "
          "from the source (x0.987-0.991); rs_pbrt seeds 0/1/2 against each other 34.99 / 34.86 / 36.99. "
          "Both at 256 spp: pbrt-v3 32.20 dB from the Mitsuba render of the same BSDF, the error only on "
          "the plates and the light spheres (8x8 blocks x0.87-1.06, the rest x0.97-1.02).",
          partial=True,
          fix="exporters/pbrt/materials.py _roughness: only a better GGX alpha for Beckmann is left (the "
              "lobe shapes differ; formulas.roughness.beckmann_to_ggx_alpha quantile) -- not a pbrt feature",
          when=all_of(warned("Beckmann alpha written as the Trowbridge-Reitz alpha"), short_above(1.0))),
    Cause("luxcore bump-proc", "pbrt-v3", "pbrt-v3 band-limits the fbm and the bump's differences to the pixel footprint",
          "with the fbm's texture space now right for pbrt-v3 (the CTM at the Texture is world -> texture in "
          "pbrt-v3, its inverse in pbrt-v4: exporters/pbrt/textures.py _texture_space; it was the v4 form, "
          "a 400x coarser noise, 22.38 dB, mean x1.92) the bump shows, but pbrt-v3's FBm keeps only the "
          "octaves coarser than the ray differentials (scaled by max(1/8, 1/sqrt(spp))) and its Bump() "
          "differences over half the footprint, where LuxCore sums all 8 octaves at a fixed sample "
          "distance: at bench sizes pbrt's bump is weaker and the surfaces stay brighter. A finer film "
          "closes most of it (pbrt-v3 itself would, at the source's 800 px).",
          "the written file (CTM fixed) 24.86 dB aligned, mean x1.64 (floor 34.93); rendered at 2x / 4x the "
          "film (256x192 / 512x384, 64 spp) and box-averaged to 128x96: 28.10 / 29.20 dB, mean x1.37 / x1.28.",
          kind="renderer", partial=True,
          when=all_of(ratio_between(1.1, 1.8), output_has("TransformBegin"), short_above(1.0))),
    Cause("luxcore twosided", "pbrt-v3", "what is left after the two-sided panel: the baked sky's shape",
          "the panel's LuxCore twosided material (front glossy2, back matte with a bump) was written with "
          "its front on both sides (pbrt has no per-side material; the camera sees the matte back); it is "
          "now two shells of the mesh (exporters/pbrt/writer.py _two_sided). What remains is common to "
          "the pbrt and Mitsuba 3 writers, which bake the same Preetham sky image (entry above).",
          "128x96, 64 spp, floor 29.25: the front on both sides 22.85 dB aligned; the two shells 26.76 "
          "(the Mitsuba 3 row, twosided BSDF and the same baked sky: 26.71); mean x1.008 -> x1.01.",
          kind="conversion", partial=True,
          fix="formulas.sky: LuxCore's sky2 (Hosek-Wilkie) for the baked image (see the sky entries).",
          when=all_of(warned("two shells of its mesh"), warned("Preetham"), short_above(1.0))),
    Cause("lux1 fullcornell", "pbrt-v3", "light 1000x above white clips all but the glossy objects' colours",
          "the box is lit by a sun and sky of radiance ~1000 with no exposure: 8-bit PSNR sees only the "
          "pixels with a channel below 1 (pure-coloured walls, the monkeys' and boxes' colours), where "
          "the coats' reflections of the sky decide the colour. Measured parts: the green substrate's "
          "textured Ks is read as the tint of an IOR-1.49 coat (LuxCore's glossy takes it as the coat's "
          "F0; the reader's warning) and the pbrt render is x0.85 of LuxCore's for the sun alone and the "
          "sky alone alike (so not the sky's shape), not closed by more bounces.",
          "64 px, 64 spp, LuxCore (ParseLXS, threads=1) floor 24.20: as written 17.13 dB aligned, x0.859; "
          "material_18's uber eta 1.49 -> 1000 (reflectance = the Ks image) 17.27, x0.932; the source "
          "with LightSource \"sun\" alone: 11.20 dB, x0.846 (floor 15.44); \"sky\" alone 17.03, x0.847 "
          "(floor 23.93); the sky-only pbrt file with maxdepth 6 / 8 / 12: x0.847 / x0.873 / x0.895. On a "
          "matte plane under the same sunsky (an .lxs of a plane, 16 px, 64 spp, converted by the readers "
          "and the pbrt writer): sun x0.993, sky x0.896 (RGB x0.914 / 0.930 / 0.871), sunsky x0.969: the "
          "baked sky's scale (formulas.sky.LUXCORE_SKY2_TO_PREETHAM interpolated at T 2, zenith 12.3 deg) "
          "is ~10% under the reference's sky2 here; the rest of the x0.85 is inside the box.",
          partial=True,
          fix="importers/luxrender/materials.py _glossy_coat: a textured Ks as the coat's F0 (not a tint of "
              "IOR 1.49); the x0.85 and the monkeys' colours are not localised further.",
          when=all_of(warned("read as the tint of the canonical coat's IOR"), short_above(1.0))),
    # lux-rows helper (session 4): bench/render.py render_file, LuxCore threads=1, the written file
    # at two seeds; "noise alone predicts": 8-bit MSE of LuxCore's seed pair / 2 + the source's pair / 2
    Cause(("mitsuba-cbox (mitsuba 0.5)", "veach-bidir (mitsuba3)", "killeroo-simple (pbrt-v3)"), "luxcore",
          "LuxCore's own noise is above the source's noise floor (measured at the bench's size)",
          "the converted render has the source's brightness and converges to it: its error at 64 spp is "
          "LuxCore's sampling noise (PATHCPU, one pixel per sample) against Mitsuba's filter-averaged, "
          "and for the 0.5 cbox low-discrepancy (ldsampler), floor. The spectra reduced to RGB cost "
          "nothing measurable (per channel x1.002/1.002/1.001).",
          "bench size and spp, threads=1: mitsuba-cbox (mitsuba 0.5) 128 px, 64 spp: 36.22 / 35.98 dB "
          "aligned from the source at seeds 2 / 3, noise alone predicts 36.25; LuxCore's seed floor 34.25 "
          "(Mitsuba 40.08); mean x1.002; LuxCore at 512 spp: 41.75 dB from the 64-spp source, above its "
          "floor. veach-bidir 128 px, 64 spp: 16.67 / 16.64, predicted 16.89, LuxCore floor 15.98 "
          "(Mitsuba 18.03); at 512 spp 19.23 from the source (above the floor), and x1.002 of a Mitsuba "
          "1024-spp render, where the bench's 64-spp reference is x1.023 (its seed). killeroo-simple "
          "128 px (after the plastic fix below): 28.68 / 28.66 against rs_pbrt, predicted 28.76, LuxCore "
          "floor 26.42 (rs_pbrt 34.17 with the harness's rs_pbrt spp fix of 07:46), mean x1.003.",
          kind="renderer", when=all_of(ratio_between(0.95, 1.04), short_above(1.0))),
    Cause(("matpreview (mitsuba 0.5)", "killeroo-simple (pbrt-v3)"), "luxrender",
          "LuxCore's own noise (ParseLXS renders with LuxCore)",
          "the .lxs render has the source's brightness; at equal spp LuxCore's seed-to-seed noise is "
          "above the source renderer's, and the pair's error is what the two noises give.",
          "bench size, 64 spp, threads=1, the .lxs at seeds 2 / 3: matpreview (mitsuba 0.5) 128x96: "
          "22.78 / 22.92 dB aligned, noise alone predicts 22.99, LuxCore floor 21.48 (Mitsuba 25.34), "
          "mean x0.994; killeroo-simple 128 px (after the plastic fix below) 28.78 / 28.82 against the "
          "noise prediction 28.95, LuxCore floor 26.64 (rs_pbrt 34.17), mean x0.999.",
          kind="renderer", when=all_of(ratio_between(0.96, 1.04), short_above(1.0))),
    Cause("killeroo-simple (pbrt-v3)", "lux*", "pbrt-v3 plastic written as a glossy coating",
          "pbrt-v3's plastic adds a Lambert lobe and a microfacet lobe whose Fresnel is "
          "FresnelDielectric(1.5, 1) (pbrt-v3 issue #210, kept): it totally reflects past a 41.8 deg "
          "half-angle. LuxCore glossy2 / LuxRender glossy is a coating without that: the kangaroos' "
          "lit sides and their glossy light on the floor rendered darker.",
          "128 px, LuxCore 512 spp against rs_pbrt 1024 spp: as glossy2 31.82 dB, kangaroo blocks "
          "x0.55-0.93; rs_pbrt's uber (the same lobes, the unswapped Fresnel) is x0.65-0.95 of its "
          "plastic there, and the .lxs is 38.46 dB from that uber render; written as mix of matte "
          "Kd/(1-Ks) and metal2 n 1/1.5 k 0 (amount Ks): 36.83, every block x0.98-1.02. Bench (against "
          "the same reference): luxrender 27.78 -> 28.78, luxcore 27.71 -> 28.68 dB aligned.",
          fix="exporters/luxcore/materials.py _pbrt3_additive_mix and exporters/luxrender/materials.py "
              "(formulas.fresnel.pbrt3_additive_as_mix) (done).",
          when=all_of(output_matches(r'(glossy2|"glossy")', "a glossy coating"), short_above(1.0))),
    Cause("luxcore cornell", "luxrender", "LuxCore's diffuse-bounce cap written as LuxRender's total depth",
          "LuxRender 1.x has one path depth, and ParseLXS passes it to LuxCore's path.maxdepth, which sets "
          "the total and every per-kind cap: maxdepth 5 (the source's total) added a fifth diffuse bounce "
          "that the source's default diffuse cap 4 does not render.",
          "128 px, 64 spp, threads=1: the .lxs as parsed x1.040 (R/G/B x1.068/1.033/1.004), 28.06 dB "
          "(floor 30.10); with path.pathdepth.total 5, diffuse 4, glossy 4 set on the parsed config "
          "x0.999, 29.86; now written as maxdepth 4 (formulas.pathdepth.luxcore_binding_depth, exact: "
          "all matte): the bench 28.07 -> 29.86.",
          fix="exporters/luxrender/writer.py _luxcore_binding_depth (done).",
          when=all_of(output_has('"integer maxdepth" [5]'), ratio_between(1.02, 1.08))),
    Cause("veach-mis (mitsuba3)", "luxcore", "LuxCore's noise: tessellated sphere lights and an unsplatted filter",
          "most of the gap is LuxCore's noise (its seed floor is 10.6 dB under Mitsuba's). Two features "
          "make it: LuxCore has no analytic sphere, so the three small sphere lights are triangle meshes "
          "sampled by area (Mitsuba samples a sphere by its solid angle), and LuxCore samples its pixel "
          "filter (one pixel per sample: its floor does not rise with the filter's width) where Mitsuba "
          "splats each sample over the tent's pixels. The GGX-for-Beckmann lobe (entry above) is the "
          "systematic rest.",
          "128x72, 64 spp, seeds 0 / 1 (Mitsuba) and 2 / 3 (LuxCore threads=1): Mitsuba's floor 33.81 as "
          "the source, 30.27 with a box filter, 28.67 with the spheres as the LuxCore writer's PLYs, 25.00 "
          "with both; LuxCore's floor 23.25 (box 0.5 px 23.70, gaussian 2 px 22.37, lightstrategy UNIFORM "
          "22.78). The row: 24.02 / 23.97 dB aligned against a noise-only prediction of 25.89.",
          kind="renderer", partial=True, when=short_above(1.0)),
    # blender-lights helper (session 4): the emitting spheres as Cycles sphere lights; bench
    # --scene "veach-mis (mitsuba3)" --targets pbrt-v4,blender --no-knobs into /tmp/blender-lights-bench,
    # the saved imported.blend rendered by bench/render.py render_file(..., "cycles"), 128x72
    Cause("veach-mis (mitsuba3)", "blender",
          "Cycles' own noise at equal spp (the sphere lights now analytic)",
          "the three emitting spheres are Cycles sphere lights now (importers/blender_lights.py: a point "
          "light of the sphere's radius, soft falloff off, P = 4 pi^2 r^2 L, visible to the camera), "
          "which Cycles samples by the sphere's solid angle as Mitsuba does, instead of 3968-triangle "
          "mesh lights. What is left is Cycles' noise at 64 spp (its tent filter importance-sampled, one "
          "pixel per sample, where Mitsuba splats it) and ~0.5 dB that remains at 512 spp.",
          "bench 28.51 -> 30.54 dB aligned (floor 33.81; mean x1.003 -> x1.022; Cycles render 4.6 -> 1.4 s); "
          "the blend at seeds 0 / 1: 30.92 / 31.05; Cycles' seed-to-seed 29.88 (noise alone predicts "
          "31.4); at 512 spp 32.80 (the mesh lights 32.55). Measured trade: the lights hidden from the "
          "camera (Blender's default for lights) 22.30 dB, mean x0.37: kept visible.",
          kind="renderer", partial=True,
          when=all_of(warned("shown as a Cycles sphere light"), ratio_between(0.97, 1.05), short_above(1.0))),
    # --- helper pbrt3-plastic (session 4): pbrt-v3 plastic for Mitsuba and the Blender view ----------
    Cause("killeroo-simple (pbrt-v3)", "mitsuba*", "pbrt-v3 plastic written as a roughplastic coating",
          "pbrt-v3's plastic adds a Lambert lobe and a GGX lobe whose Fresnel is FresnelDielectric(1.5, 1) "
          "(pbrt-v3 issue #210): total reflection past a 41.8 deg half-angle. Mitsuba's roughplastic is a "
          "coating without it (and its diffuse was only raised on average).",
          "bench 128 px 64 spp (floor 34.17): as roughplastic 30.96 dB (mitsuba-3 and -0.6, mean x0.998); "
          "as blendbsdf(weight Ks) of diffuse Kd/(1-Ks) and roughconductor eta 1/1.5 k 0 (same alpha): "
          "34.10 (mean x0.996). Mitsuba 3's conductor with eta 1/1.5, k 0 samples F equal to "
          "fresnel.conductor_reflectance (1e-6, 1.0 from 42 deg).",
          fix="exporters/mitsuba/materials.py pbrt3_additive_blend (core/material_forms.py) (done).",
          when=all_of(output_has('type="roughplastic"'), short_above(1.0))),
    Cause("killeroo-simple (pbrt-v3)", "blender", "pbrt-v3 plastic shown as a Principled coat",
          "the same plastic as a Principled BSDF with a coat (no total reflection of the swapped Fresnel).",
          "bench 128 px 64 spp (floor 34.17): 31.87 dB (mean x0.998); as Mix (factor Ks) of Diffuse "
          "Kd/(1-Ks) and Metallic BSDF (physical conductor, IOR 1/1.5, Extinction 0, GGX): 34.11 (x1.000).",
          fix="importers/shading_metals.py pbrt3_additive_mix (core/material_forms.py) (done).",
          when=all_of(Signature("the import shows no Diffuse + Metallic mix",
                                lambda r: "Diffuse and Metallic BSDF" not in (r.get("import_warning_details") or "")
                                and "Diffuse and Metallic BSDF" not in (r.get("warning_details") or "")),
                      short_above(1.0))),

    # lead (session 4)
    Cause("cornell-sample", "mitsuba-*", "Mitsuba's own noise (independent sampler for pbrt's halton)",
          "after the fix (exporters/mitsuba/geometry.py: a mesh without normals written with face_normals, "
          "as the canonical rule and pbrt shade it; Mitsuba smoothed the gold box's 8 shared vertices: "
          "28.33 -> 30.39 dB, the box's block x1.45 -> ~x1.0) the render has the source's brightness and "
          "its error is Mitsuba's sampling noise: the written file's Mitsuba seed-to-seed PSNR is below "
          "rs_pbrt's (halton, which Mitsuba 3 lacks, written as independent).",
          "128 px 64 spp: Mitsuba seeds 1 / 2 of the written file 29.44 dB apart (rs_pbrt's floor 32.01); "
          "each against the reference 30.72 / 30.39, mean x1.002.",
          kind="renderer", when=all_of(output_matches(r'name="(face_normals|faceNormals)"', "face normals"),
                                       short_above(1.0))),
    Cause(("cornell-box (mitsuba3)", "veach-bidir (mitsuba3)"), "luxrender",
          "LuxCore's own noise (ParseLXS renders with LuxCore)",
          "the .lxs render has the source's brightness and its error is what LuxCore's sampling noise "
          "predicts (the doubleside and dotted-name faults of these rows are fixed: the writer names "
          "front and back, ParseLXS fix-ups 9 and 10).",
          "128 px, 64 spp, threads=1, the written .lxs at seeds 2 / 3 against the reference (aligned): "
          "cornell-box 34.98 / 34.81 dB, its LuxCore seed floor 34.35, noise alone predicts 35.25 (mean "
          "x0.996; Mitsuba's floor 36.39); veach-bidir 16.64 / 16.79, seed floor 16.02, predicted 16.91 "
          "(x0.97; floor 18.03).",
          kind="renderer", when=all_of(output_has("backnamed"), short_above(1.0))),
    Cause("cornell-sample", "mitsuba-*", "mesh without normals rendered smooth by Mitsuba",
          "Mitsuba computes vertex normals for a mesh without them unless face_normals is set: the gold "
          "box (8 shared vertices) rendered rounded.",
          "face_normals written: 28.33 -> 30.39 dB (floor 32.01).",
          fix="exporters/mitsuba/geometry.py shape: face_normals for a mesh without normals (done).",
          when=all_of(output_lacks('name="face_normals"'), output_lacks('name="faceNormals"'), short_above(1.0))),

    # pbrt-src-rows helper (session 4): the pbrt-v3 sources after rs_pbrt got the asked spp
    # (floors 37.66 and 32.01). bench/render.py render_file of the written file, 128 px, 64 spp, seeds
    # 2 / 3, LuxCore threads=1; "noise alone predicts": 8-bit MSE of the target's seed pair / 2 + the
    # source's (reference/noise) pair / 2, as the lux-rows entries compute it; renders in /tmp/pbrt-src-rows
    Cause("cornell-box (pbrt-v3)", "luxrender", "pixel filter: ParseLXS renders LuxRender's triangle as Blackman-Harris 1.5",
          "the .lxs keeps the source's `PixelFilter \"triangle\"` of radius 1 (LuxRender 1.x has a triangle "
          "filter); pyluxcore's ParseLXS turns it into `film.filter.type BLACKMANHARRIS` with no width, so "
          "LuxCore filters with its default width 1.5: a softer image than rs_pbrt's triangle.",
          "the .lxs as written: 34.58 / 34.58 dB aligned (noise alone predicts 35.44), mean x0.999; with "
          "`PixelFilter \"gaussian\" \"float xwidth\" [1] \"float ywidth\" [1]` (what the LuxCore writer "
          "writes): 35.46 / 35.60 (predicted 35.72; the LuxCore row 35.44 / 35.64); and the LuxCore .cfg "
          "with `film.filter.type = \"BLACKMANHARRIS\"` and no width renders 34.56 / 34.63: the 0.9 dB "
          "is the filter, the rest LuxCore's noise (next entry).",
          kind="renderer", partial=True,
          fix="bench/lxs_fixups.py parse_lxs_fixed (harness, not the writer): when the .lxs PixelFilter is "
              "\"triangle\", set film.filter.type GAUSSIAN with the .lxs radius (the LuxCore writer's "
              "mapping) instead of ParseLXS's Blackman-Harris.",
          when=all_of(output_has('PixelFilter "triangle"'), short_above(1.0),
                      Signature("the harness keeps ParseLXS's filter for a triangle",
                                lambda r: _lxs_fixups_lacks('"triangle"')))),
    Cause("cornell-box (pbrt-v3)", "lux*", "LuxCore's own noise is above rs_pbrt's floor (triangle filter)",
          "the converted render has the source's brightness (4x4 blocks x0.993-1.005 of the reference) and "
          "its error is what LuxCore's sampling noise and rs_pbrt's give: rs_pbrt splats each sample over "
          "the triangle's 2x2 pixels, which lowers its seed-to-seed noise (floor 37.66), LuxCore's seed "
          "floor at equal spp is 34.44. The triangle written as LuxCore's Gaussian of radius 1 costs at "
          "most 0.2 dB.",
          "LuxCore .cfg: 35.44 / 35.64 dB aligned, LuxCore seed floor 34.44, noise alone predicts 35.76, "
          "mean x0.998; at 512 spp (multithreaded) 39.44 dB from the 64-spp reference, against 39.66 "
          "predicted by the two noises (40.67 for a noise-free render). .lxs with the filter as a Gaussian "
          "(entry above): 35.46 / 35.60, floor 34.38, predicted 35.72.",
          kind="renderer",
          when=all_of(ratio_between(0.98, 1.02), short_above(1.0),
                      output_matches(r'film\.filter\.width = 1\b|PixelFilter "[a-z]+" "float xwidth" \[1\]',
                                     "a pixel filter of radius 1"))),
    Cause("cornell-box (pbrt-v3)", "blender", "Cycles' own noise is above rs_pbrt's floor (triangle filter)",
          "the Cycles render has the source's brightness (4x4 blocks x0.991-1.005) and its error is Cycles' "
          "sampling noise (seed floor 33.85 against rs_pbrt's 37.66, whose triangle filter averages each "
          "sample over neighbours); the triangle shown as a Gaussian (warned) costs nothing measurable.",
          "the saved imported.blend rendered by Cycles at seeds 2 / 3: 35.25 / 35.23 dB, Cycles' seed-to-seed "
          "33.85, noise alone predicts 35.35, mean x0.999.",
          kind="renderer",
          when=all_of(ratio_between(0.98, 1.02), warned("triangle filter shown as a Gaussian"), short_above(1.0))),
    Cause("cornell-sample", "luxrender", "glass sphere faceted: the harness's sphere mesh has no normals",
          "the .lxs keeps `Shape \"sphere\"` (LuxRender's smooth sphere); ParseLXS gives it no geometry, so "
          "bench/lxs_fixups.py (fix-up 3) replaces it by a 24x48 UV-sphere trianglemesh without normals: "
          "a faceted glass ball, whose refraction differs from the smooth one (the sphere x0.98/0.97/0.97 "
          "of the reference). The gold's fresnelcolor (warned) is not the cause (ruled out below).",
          "the .lxs as written: 30.91 / 30.92 dB aligned (noise alone predicts 31.60); with the same 24x48 "
          "mesh given `\"normal N\"` = P / r: 31.30 / 31.36 (predicted 31.44; sphere x0.996/0.992/0.996), "
          "64x128 with normals 31.26 / 31.35: the rest is LuxCore's noise (floor 30.93 against rs_pbrt's "
          "32.01; the LuxCore row, which writes its own smooth sphere, is 31.30 / 31.32).",
          kind="renderer", partial=True,
          fix="bench/lxs_fixups.py rewrite / _sphere_mesh (harness, not the writer): give the tessellated "
              "sphere its normals (`\"normal N\"` = P / radius).",
          when=all_of(output_has('Shape "sphere"'), short_above(0.8),
                      Signature("the harness's sphere mesh has no normals", lambda r: _lxs_sphere_unsmoothed()))),
    Cause("cornell-sample", "lux*", "LuxCore's own noise is above rs_pbrt's floor",
          "the converted render has the source's brightness and its error is what LuxCore's sampling noise "
          "and rs_pbrt's give.",
          "LuxCore .cfg: 31.30 / 31.32 dB aligned, LuxCore seed floor 30.83 (rs_pbrt 32.01), noise alone "
          "predicts 31.38, mean x1.002; at 512 spp 34.38 dB from the 64-spp reference, predicted 34.36. "
          ".lxs with a smooth sphere (entry above): 31.30 / 31.36, floor 30.93, predicted 31.44.",
          kind="renderer",
          when=all_of(ratio_between(0.98, 1.02), short_above(0.5), output_matches(
              r'film\.filter\.type = "BOX"|PixelFilter "box"', "the source's box filter"))),
]


@dataclass(frozen=True)
class RuledOut:
    """A measured change that did NOT close a row's gap (printed beside "unexplained")."""
    scene: str
    target: str
    text: str

    def matches(self, row: dict) -> bool:
        return (fnmatch.fnmatchcase(row.get("scene", ""), self.scene)
                and fnmatch.fnmatchcase(row.get("target", "") or "", self.target))


RULED_OUT: list = [
    RuledOut("veach-mis (mitsuba3)", "luxcore",
             "the emission on LuxCore `twosided` materials of the sphere lights (the written file with "
             "plain black matte emitters instead renders the same 11.46 dB aligned)"),
    RuledOut("cornell-box (mitsuba3)", "pbrt-v3",
             "the pixel filter: Mitsuba's tent is written as pbrt's gaussian (2 px, no warning: "
             "exporters/pbrt/options.py maps every name pbrt lacks to gaussian); the written file with "
             "`PixelFilter \"triangle\"` of width 1 (the tent) renders 33.79 dB, not closer than 34.46"),
    RuledOut("mitsuba-cbox (mitsuba3)", "*",
             "the spectra reduced to RGB (warned for the Lux targets): the Mitsuba source with every "
             "spectrum replaced by the RGB the LuxCore file carries renders 38.20 dB against the source "
             "(floor 38.37)"),
    RuledOut("mitsuba-cbox (mitsuba3)", "blender",
             "the pixel filter (the saved imported.blend with Cycles' gaussian of 2 px instead of its "
             "default Blackman-Harris 1.5 px: 35.00 -> 35.67 dB, box 1 px: 32.70; floor 38.37)"),
    RuledOut("veach-mis (mitsuba3)", "blender",
             "the pixel filter (gaussian 2 px 18.47 dB, box 1 px 17.77, against 18.32) and the smooth "
             "shading of its cubes (flat: 19.06); the render is 1.18x as bright as the source"),
    RuledOut("luxcore alloy", "[mb]*",
             "the metal2 parameters as read (the source with n 0.5, k 0.5, roughness 0.1 written out "
             "renders the same, 36.56 dB) and the roughness (0.01 or 0.316 instead of 0.1 leaves the "
             "Mitsuba render 1.8x as bright); LuxCore's bounce caps (6/6/6 instead of 4/4/6: 36.53 dB "
             "from the source, the conversions unchanged)"),
    # subdivision helper (session 3)
    RuledOut("killeroo-simple (pbrt-v3)", "luxcore",
             "the killeroo's loopsubdiv: the export carries pbrt's refined mesh (formulas.subdivision; "
             "its points render bit-identically to rs_pbrt's own loopsubdiv, tests/test_subdivision_render.py), "
             "26.73 -> 27.69 dB aligned at 128 px; the rest of the gap is elsewhere"),
    # --- helper blender-view (session 3) ----------------------------------------------------------
    RuledOut("luxcore alloy", "blender",
             "Cycles' light paths as LuxCore's (path.maxdepth 6 = every kind 6: 4 diffuse/glossy/"
             "transmission bounces, no indirect clamp, no glossy blur): 25.58 -> 25.47 dB aligned; the "
             "environment map's interpolation (Closest instead of Linear: 25.42); the sky itself (its "
             "top rows match the reference at 38.6 dB once the LuxCore row offset is undone)"),
    RuledOut("caustic-glass (pbrt-v3)", "blender",
             "Cycles' glossy filter (blur_glossy 1, Cycles' default, now off as no source renderer "
             "blurs): with it the render is x0.661 of the bdpt source (17.81 dB), without x0.551 (16.11); "
             "against the source rendered by pbrt's path integrator the faithful render is 22.22 dB "
             "(with the blur 20.84), Cycles' indirect clamp (10, now off) 16.11 either way"),
    RuledOut("luxcore simple-mat", "blender",
             "after the thin-dielectric tint fix (13.18 -> 18.25 dB aligned, floor 20.44): a one-pixel "
             "shift of the camera (every shift of +-2 px is worse) and Cycles' indirect clamp (clamp 10: "
             "mean x1.16, 14.14 dB before that fix)"),
    RuledOut("luxcore twosided", "blender",
             "the sky model, now measured and fixed in part: LuxCore's sky2 is the Hosek-Wilkie model, "
             "shown by Cycles' Preetham sky it renders 21.71 dB aligned (mean x0.89), by Cycles' "
             "Hosek-Wilkie sky at the measured scale 26.19 (mean x0.98; floor 29.25)"),
    # mitsuba-writer helper (session 3)
    RuledOut("lux1 fullcornell", "mitsuba-3",
             "the sun: the written file with sun_scale 0 renders 14.26 dB against 14.03 as written "
             "(64 px, 32 spp; the sun is 13% of the reference's mean); 91% of the reference's pixels "
             "are above 1 (clipped in 8 bits)"),
    RuledOut("lux1 fullcornell", "blender",
             "the sky model (Cycles' Hosek-Wilkie at LuxCore sky2's scale, as ParseLXS renders LuxRender's "
             "sunsky, instead of the Preetham sky: mean x0.783 -> x0.938 but 20.75 -> 20.76 dB aligned) and "
             "LuxCore's per-kind depths for the reference (diffuse/glossy 2, transmission 4: 20.61); the "
             "image is mostly clipped white, the error sits on the small coloured plastic/substrate boxes"),
    RuledOut("luxcore twosided", "blender",
             "the image bump of the back face (Bump node muted: 26.19 -> 26.19 dB aligned)"),
    # pbrt-v3 helper (session 3)
    RuledOut("mitsuba-cbox (mitsuba3)", "pbrt-v3",
             "after the fix of the reflectance spectra (pbrt-v3's RGB build read them without white "
             "balance: 27.1 -> 34.5 dB at 64 px, 32 spp, floor 35.1; 35.0 with only the Kd spectra as D65 "
             "RGB), the emission spectrum: written as RGB too it renders the same 35.00 dB"),
    RuledOut("veach-mis (mitsuba3)", "pbrt-v3",
             "the rule folding specular_reflectance (Mitsuba 3 alone, 128x72, 64 spp, GGX 0.833 alpha in "
             "all: the factor kept 27.67 dB, albedo kept (now) 27.47, unconstrained L2 fit 26.97, R0 kept "
             "26.63): the fold costs 0.2 dB"),
    # Lux helper (session 3)
    RuledOut("veach-mis (mitsuba3)", "luxcore",
             "the Beckmann roughness written as GGX: through formulas.roughness.beckmann_to_ggx_alpha "
             "(x0.833, now written) 25.69 dB against 25.66 with the Beckmann alpha (64x36, 256 spp, "
             "threads=1)"),
    RuledOut("veach-mis (mitsuba3)", "luxrender",
             "the plates' specular_reflectance as an exact LuxRender mix with a black matte (as the "
             "LuxCore writer now writes it): ParseLXS renders it 23.69 dB, mean x0.951, against 23.94, "
             "x0.991 with the fold (64x36, 256 spp); the fold kept for .lxs"),
    RuledOut("killeroo-simple (pbrt-v3)", "lux*",
             "pbrt plastic as LuxCore glossy2 (64 px, 64 spp, threads=1, 27.47 dB as written): ks as the "
             "coat's F0 Ks x 0.04 without index 27.46, kd x1.2 27.76, the plastics as matte Kd 27.37; "
             "LuxCore's own seed floor there is 27.12"),
    RuledOut("luxcore twosided", "mitsuba-3",
             "the sky's units and the area light (mitsuba-writer): with the light removed, the checker "
             "floor (rows 20-36) under the written sunsky is x0.93-0.97 of LuxCore's sky2 (64x48, 64 spp); "
             "with the sky removed the scene renders x1.005-1.012 of LuxCore's. (An earlier LuxCore "
             "'plane' test of this helper had a PLY with no face: its numbers were sky2's ground seen by "
             "the camera, and are withdrawn.)"),
    RuledOut("luxcore twosided", "mitsuba-3",
             "the light panel as an occluder of the sky (mitsuba-writer): removed from both files, the "
             "sky-lit renders keep their ratio (measured with a sky_scale later found 2.6x too high, so "
             "only the unchanged ratio is kept as a finding)"),
    RuledOut("luxcore alloy", "blender",
             "Cycles' own noise (seed-to-seed 36.94 dB; the imported.blend with the metal at roughness "
             "0.562 rendered at 8x the spp: 27.73 dB aligned, against 27.53 at 64 spp) and the red matte "
             "monkey (x1.013, 8-bit MSE 10 against 128 over the rest): the gap is the metal2 floor and the "
             "matte/metal2 mix"),
    # Lux reader helper (session 3)
    RuledOut("luxcore alloy", "*",
             "LuxCore's metal2 roughness convention (alpha = uroughness, no square): slg SchlickDistribution_D "
             "is r/(pi (1 + (r - 1) cos^2)^2) with r = u*v, GGX with alpha^2 = r; rendered, a metal2 sphere "
             "(n 0.2/0.4/1.2, k 3.5/2.8/2.3) under a small area light, 48 px, 256 spp, LuxCore threads=1: "
             "u 0.1 is 40.57 dB aligned from Mitsuba 3 roughconductor GGX alpha 0.1, 28.38 from alpha "
             "0.178, 22.70 from 0.316; u 0.316 is 48.57 from alpha 0.316 (22.87 from 0.1). The Blender "
             "row's better fit at Cycles roughness 0.562 is not metal2's alpha"),
    RuledOut("lux1 fullcornell", "[mp]*",
             "the readers (the LuxCore export of the canonical scene renders x0.94/0.95/0.95 of the .lxs "
             "through ParseLXS, 28.36 dB aligned, 48 px, 64 spp, threads=1) and the area light's units "
             "(alone: Mitsuba 3 x0.93-0.99 of LuxCore)"),

    # gap helper (session 3)
    RuledOut("veach-mis (mitsuba3)", "luxcore",
             "the camera (fov on the larger axis, 16:9 film) and the pixel filter: with depth 3 the 5x8 "
             "block ratios of the 8192-spp renders are x0.96-1.03 along every image edge (0.93-0.94 only in the bottom row's middle, the rough plate), no offset "
             "beyond LuxCore's one row (64x36); only the spheres' one-pixel rims differ"),
    RuledOut("luxcore twosided", "mitsuba-3",
             "the checker texture's phase and the floor's uv: once LuxCore's one-row offset is undone the "
             "ratio image of the floor is flat (sky alone x0.93, light alone x0.99 on the geometry)"),
    # helper alloy (session 4), 48x64, 64 spp, LuxCore threads=1 against Mitsuba 3 of the conversion
    RuledOut("luxcore alloy", "*",
             "the matte/metal2 mix and the slab meshes: the slab brighter in the targets (the image's left, "
             "x -6..0) is mat_metal, not the mix; with mat_alloy replaced by its matte child the mix slab is "
             "x1.02 of LuxCore's (lower blocks 0.0798/0.0848 against 0.0813/0.0862), by its metal2 child x1.5-2.1 "
             "like mat_metal; the PLY tops have +Z normals and counter-clockwise faces seen from above. "
             "The cause was metal2's Fresnel (Cause 'metal2 n/k ...'): with n 2.6, k 0 in both files, where "
             "LuxCore's Fresnel is exact, every block matches (0.0276/0.0478 against 0.0258/0.0481)"),
    # lux-rows helper (session 4)
    RuledOut("mitsuba-cbox (mitsuba 0.5)", "luxcore",
             "the reflectance and emission spectra reduced to RGB: the LuxCore render is x1.002/1.002/1.001 "
             "of the source per channel (128 px, 64 spp, threads=1) and 41.75 dB from it at 512 spp"),
    # blender-lights helper (session 4)
    RuledOut("veach-mis (mitsuba3)", "blender",
             "that a Cycles sphere light occludes nothing (measured: what lies behind it shows through and "
             "other lights' shadow rays pass it): the imported.blend with a black diffuse sphere of 0.99 r "
             "inside each light renders 30.93 / 31.07 dB at seeds 0 / 1 (30.92 / 31.05 without), 32.82 at "
             "512 spp (32.80), the mean x1.011 -> x1.000"),
    # pbrt-src-rows helper (session 4)
    RuledOut("cornell-sample", "luxrender",
             "the gold's eta/k written as a fresnelcolor (warned): the LuxCore .cfg with the gold's n/k "
             "replaced by the .lxs's `fresnelcolor` kr renders 31.29 / 31.30 dB aligned against 31.30 / 31.32 "
             "(128 px, 64 spp, seeds 2 / 3, threads=1); the box is x0.90/0.90/0.88 of rs_pbrt's instead of "
             "x0.92/1.00/0.93, too small an area to move the PSNR"),
]


# rs_pbrt helper (session 3): the signature of the "sky below the horizon" cause (looked up when
# a row is tested, so it may follow the CAUSES list)
def _sky_pfm_ground_black(row) -> bool:
    """The converted pbrt file's infinite-light PFM has only zeros in its lower half."""
    import os
    import re
    import numpy as np
    text = _output_text(row)
    m = text and re.search(r'"string mapname" \[ "([^"]*\.pfm)" \]', text)
    if not m:
        return False
    path = os.path.join(os.path.dirname(row.get("output_file") or ""), m.group(1))
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return False
    head = data.split(b"\n", 3)
    if len(head) < 4 or head[0].strip() not in (b"PF", b"Pf"):
        return False
    w, h = (int(x) for x in head[1].split())
    nc = 3 if head[0].strip() == b"PF" else 1
    img = np.frombuffer(head[3], dtype="<f4" if float(head[2]) < 0 else ">f4", count=w * h * nc)
    bottom_first = img.reshape(h, w * nc)
    return bool(np.all(bottom_first[: h // 2] == 0)) and bool(np.any(bottom_first[h // 2:] > 0))


# pbrt-src-rows helper (session 4): signatures on the harness's ParseLXS fix-ups (bench/lxs_fixups.py,
# read as text beside this file, not imported: it needs pyluxcore), looked up when a row is tested
def _lxs_fixups_text():
    try:
        with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "lxs_fixups.py"),
                  encoding="utf-8") as f:
            return f.read()
    except OSError:
        return None


def _lxs_fixups_lacks(text) -> bool:
    """bench/lxs_fixups.py exists and does not contain ``text``."""
    src = _lxs_fixups_text()
    return src is not None and text not in src


def _lxs_sphere_unsmoothed() -> bool:
    """The harness's sphere fix-up (``_sphere_mesh`` and its ``kind == "sphere"`` branch) writes no normals."""
    import re
    src = _lxs_fixups_text()
    if src is None:
        return False
    body = re.search(r"def _sphere_mesh\(.*?\n(?=def )", src, re.S)
    branch = re.search(r'if kind == "sphere":.*?continue', src, re.S)
    return bool(body and branch) and "normal" not in body.group(0) + branch.group(0)
