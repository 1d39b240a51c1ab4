"""Canonical values and textures -> Cycles texture nodes (a mix-in of ``shading.Graph``).

image -> Image Texture (PFM read with numpy; a missing file keeps its path in a placeholder);
checkerboard -> Checker Texture at scale 1 on the uv mapping (pbrt's tex1 where
floor(s)+floor(t) is even is Blender's Color2); constant -> RGB; scale / mix -> Mix
Color multiply / mix; uv -> Texture Coordinate; fbm/wrinkled/windy/marble -> Noise
(approximated); uv mapping scale/delta -> a Mapping node.
"""
from __future__ import annotations

import os

import numpy as np

from ..core import scene as cs

X0 = 300  # node spacing, for a readable tree
#: Cycles' signed Perlin noise is 0.982 times the plain gradient noise (kernel/svm/noise.h)
CYCLES_SNOISE_SCALE = 0.9820


def _rgb(v):
    if isinstance(v, (int, float)):
        return (float(v),) * 3
    return tuple(float(c) for c in v)[:3]


def value_rgb(v, report, mode="reflectance") -> tuple:
    """A canonical colour-like value that is not a texture -> linear RGB (formulas.spectra)."""
    from ..core.formulas import spectra
    if isinstance(v, cs.TextureRef):
        report.warn("approximated-texture", f"texture {v.name!r} where Blender needs a constant colour: white")
        return (1.0, 1.0, 1.0)
    if isinstance(v, (cs.Spectrum, cs.Blackbody)):
        try:
            return tuple(float(c) for c in spectra.to_rgb(v, mode))
        except KeyError:
            report.warn("approximated-spectrum", f"spectrum {getattr(v, 'name', '')!r} unknown; shown grey")
            return (0.5, 0.5, 0.5)
    return _rgb(v)


def missing_image(filename):
    """A placeholder image that keeps the path of a missing file (Cycles shows it magenta)."""
    import bpy
    img = bpy.data.images.new(os.path.basename(filename) or "missing", 1, 1)
    img.source = "FILE"
    img.filepath = filename
    img["pbr_bridge_source"] = filename
    return img


def value_float(v, report) -> float:
    if isinstance(v, (int, float)):
        return float(v)
    rgb = value_rgb(v, report)
    return float(sum(rgb) / 3.0)


def image_gamma(params):
    """The decoding exponent of an image texture: ``gamma`` g > 0 (LuxCore / LuxRender imagemap,
    Mitsuba bitmap: the stored value v means v^g; Mitsuba's -1 is sRGB), pbrt-v4's ``encoding``
    "linear" (1) or "gamma g"; None for sRGB or nothing set (Blender's colour space of the file)."""
    g = params.get("gamma")
    if isinstance(g, (int, float)) and not isinstance(g, bool):
        return float(g) if g > 0 else None
    enc = params.get("encoding")
    if isinstance(enc, str):
        e = enc.strip().lower()
        if e == "linear":
            return 1.0
        if e.startswith("gamma"):
            try:
                return float(e.split()[1])
            except (IndexError, ValueError):
                return None
    return None


class TextureNodes:
    """Needs ``self.node``, ``self.link``, ``self.scene``, ``self.report``, ``self.images``,
    ``self.tex_cache`` (see ``shading.Graph``)."""

    # --- values and textures ---------------------------------------------
    def set_input(self, inp, v, x, y):
        """Set ``inp`` from a canonical value, linking a texture node when it is one."""
        if v is None:
            return
        if isinstance(v, cs.TextureRef):
            sock = self.texture(v.name, x - X0, y, want_color=inp.type == "RGBA")
            if sock is not None:
                self.link(sock, inp)
            return
        if isinstance(v, str):
            return
        if inp.type == "RGBA":
            inp.default_value = (*value_rgb(v, self.report), 1.0)
        elif inp.type == "VECTOR":
            inp.default_value = _rgb(v)
        else:
            inp.default_value = value_float(v, self.report)

    def texture(self, name, x, y, want_color=True):
        key = (name, want_color)
        if key in self.tex_cache:
            return self.tex_cache[key]
        tex = self.scene.textures.get(name)
        if tex is None:
            self.report.warn("missing-file", f"texture {name!r} is not defined")
            return None
        sock = self._texture(tex, x, y, want_color)
        self.tex_cache[key] = sock
        return sock

    def _uv_vector(self, tex, x, y):
        m = tex.mapping or {}
        kind = m.get("kind", "uv")
        if kind not in ("uv", ""):
            self.report.warn("approximated-texture", f"texture {tex.name!r}: {kind} mapping shown as uv")
        su, sv = float(m.get("uscale", 1.0)), float(m.get("vscale", 1.0))
        du, dv = float(m.get("udelta", 0.0)), float(m.get("vdelta", 0.0))
        if (su, sv, du, dv) == (1.0, 1.0, 0.0, 0.0):
            return None
        coord = self.node("ShaderNodeTexCoord", x - 2 * X0, y)
        mp = self.node("ShaderNodeMapping", x - X0, y, vector_type="POINT")
        mp.inputs["Scale"].default_value = (su, sv, 1.0)
        mp.inputs["Location"].default_value = (du, dv, 0.0)
        self.link(coord.outputs["UV"], mp.inputs["Vector"])
        return mp.outputs["Vector"]

    def _texture(self, tex: cs.Texture, x, y, want_color):
        p = tex.params
        out_name = "Color" if want_color else "Fac"
        if tex.kind == "image":
            n = self.node("ShaderNodeTexImage", x, y)
            n.label = tex.name
            gamma = image_gamma(p)
            img = self.image(p.get("filename", ""), tex.value_type == "float" or gamma is not None)
            if img is not None:
                n.image = img
            vec = self._uv_vector(tex, x, y)
            if vec is not None:
                self.link(vec, n.inputs["Vector"])
            return self._image_channel(tex, n, x, y, gamma)
        if tex.kind == "checkerboard":
            n = self.node("ShaderNodeTexChecker", x, y)
            n.label = tex.name
            n.inputs["Scale"].default_value = 1.0
            # pbrt: tex1 where floor(s)+floor(t) is even; Blender's Color1 where it is odd
            self.set_input(n.inputs["Color2"], p.get("tex1", 1.0), x, y)
            self.set_input(n.inputs["Color1"], p.get("tex2", 0.0), x, y - 200)
            vec = self._uv_vector(tex, x, y)
            if vec is None:
                coord = self.node("ShaderNodeTexCoord", x - X0, y)
                vec = coord.outputs["UV"]
            self.link(vec, n.inputs["Vector"])
            return n.outputs["Color"]
        if tex.kind == "constant":
            n = self.node("ShaderNodeRGB", x, y)
            n.label = tex.name
            n.outputs[0].default_value = (*value_rgb(p.get("value", 1.0), self.report), 1.0)
            return n.outputs[0]
        if tex.kind in ("scale", "mix"):
            n = self.node("ShaderNodeMix", x, y, data_type="RGBA",
                          blend_type="MULTIPLY" if tex.kind == "scale" else "MIX")
            n.label = tex.name
            a = p.get("tex1", p.get("tex", 1.0))
            b = p.get("tex2", p.get("scale", 1.0))
            if tex.kind == "scale":
                n.inputs["Factor"].default_value = 1.0
            else:
                self.set_input(n.inputs["Factor"], p.get("amount", 0.5), x, y + 200)
            self.set_input(n.inputs[6], a, x, y)
            self.set_input(n.inputs[7], b, x, y - 200)
            return n.outputs[2]
        if tex.kind == "uv":
            n = self.node("ShaderNodeTexCoord", x, y)
            return n.outputs["UV"]
        if tex.kind == "vertex_color":
            # the mesh's colours: the colour attribute the mesh builder makes (blender_meshes.COLOR_ATTRIBUTE)
            from .blender_meshes import COLOR_ATTRIBUTE
            n = self.node("ShaderNodeVertexColor", x, y)
            n.label = tex.name
            n.layer_name = COLOR_ATTRIBUTE
            return n.outputs["Color"]
        if tex.kind in ("fbm", "wrinkled", "windy"):
            return self._perlin_sum(tex, x, y)
        if tex.kind == "marble":
            n = self.node("ShaderNodeTexNoise", x, y)
            self.report.warn("approximated-texture", f"{tex.kind} texture {tex.name!r} shown as Blender noise")
            return n.outputs["Color" if want_color else "Fac"]
        self.report.warn("approximated-texture", f"{tex.kind} texture {tex.name!r} shown as mid grey")
        n = self.node("ShaderNodeRGB", x, y)
        n.outputs[0].default_value = (0.5, 0.5, 0.5, 1.0)
        return n.outputs[0]

    # --- procedural noise (pbrt / LuxCore fbm, wrinkled, windy) -------------------------
    def texture_point(self, tex, x, y):
        """The texture-space point of a 3D procedural: the source's world point (``Position``
        in the source's world frame), the object's local point or (u, v, 0), through the
        texture's 4x4 mapping (exporters.bake reads it from the canonical texture or its
        source record), as one affine map ``A p + t`` of three dot products.  ``self.point``
        (when set) replaces the surface point: a bump evaluates the height at offset points."""
        from ..core.formulas import frames
        from ..exporters import bake
        try:
            space, m = bake.mapping3d(tex)
        except Exception:       # a mapping the bake does not read: the world point, unmapped
            space, m = "global", np.eye(4)
        if space == "uv":
            coord = self.node("ShaderNodeTexCoord", x - 3 * X0, y)
            base = coord.outputs["UV"]
        elif space == "local":
            point = getattr(self, "point", None)
            if point is None:
                coord = self.node("ShaderNodeTexCoord", x - 3 * X0, y)
                base = coord.outputs["Object"]
            else:       # an offset world point, into the object's frame
                vt = self.node("ShaderNodeVectorTransform", x - 3 * X0, y, vector_type="POINT",
                               convert_from="WORLD", convert_to="OBJECT")
                self.link(point, vt.inputs[0])
                base = vt.outputs[0]
        else:
            base = getattr(self, "point", None)
            if base is None:
                geo = self.node("ShaderNodeNewGeometry", x - 3 * X0, y)
                base = geo.outputs["Position"]
            m = np.asarray(m, float) @ frames.world_from_blender(self.scene.source_format or None)
        m = np.asarray(m, float)
        if np.allclose(m, np.eye(4)):
            return base
        xyz = self.node("ShaderNodeCombineXYZ", x - X0, y)
        for i, axis in enumerate("XYZ"):
            dot = self.node("ShaderNodeVectorMath", x - 2 * X0, y - 150 * i, operation="DOT_PRODUCT")
            dot.inputs[1].default_value = tuple(float(c) for c in m[i, :3])
            self.link(base, dot.inputs[0])
            add = self.node("ShaderNodeMath", x - 1.5 * X0, y - 150 * i, operation="ADD")
            add.inputs[1].default_value = float(m[i, 3])
            self.link(dot.outputs["Value"], add.inputs[0])
            self.link(add.outputs[0], xyz.inputs[axis])
        return xyz.outputs[0]

    def _octave_sum(self, point, omega, octaves, absolute, x, y):
        """``sum_i omega^i N(1.99^i p)`` (``|N|`` when ``absolute``) of Cycles' Perlin noise.

        Cycles' Noise Texture (FBM, not normalised) of Detail D, Roughness r, Lacunarity l sums
        ``r^i snoise(l^i p)`` for i = 0..D with ``snoise = 0.982 perlin`` (Cycles
        ``kernel/svm/noise.h`` ``noise_scale3``, ``fractal_noise.h``): one node gives the fbm
        (divided by 0.982); wrinkled's ``|N|`` needs one node per octave.  The lattice hash is
        Cycles', not pbrt's permutation table: the same frequencies, weights and gradient
        statistics, another pattern."""
        from ..core.formulas import procedural as proc
        lac = 1.99      # the renderers' float 1.99f (formulas.procedural)
        if not absolute:
            n = self.node("ShaderNodeTexNoise", x - X0, y, noise_dimensions="3D", noise_type="FBM", normalize=False)
            n.inputs["Scale"].default_value = 1.0
            n.inputs["Detail"].default_value = float(max(octaves - 1, 0))
            n.inputs["Roughness"].default_value = float(omega)
            n.inputs["Lacunarity"].default_value = lac
            n.inputs["Distortion"].default_value = 0.0
            self.link(point, n.inputs["Vector"])
            out = self.node("ShaderNodeMath", x, y, operation="MULTIPLY")
            out.inputs[1].default_value = 1.0 / CYCLES_SNOISE_SCALE
            self.link(n.outputs["Fac"], out.inputs[0])
            return out.outputs[0]
        total = None
        for i, (f, w) in enumerate(proc._octaves(omega, octaves)[0]):
            n = self.node("ShaderNodeTexNoise", x - X0, y - 200 * i, noise_dimensions="3D", noise_type="FBM",
                          normalize=False)
            n.inputs["Scale"].default_value = float(f)
            n.inputs["Detail"].default_value = 0.0
            n.inputs["Distortion"].default_value = 0.0
            self.link(point, n.inputs["Vector"])
            a = self.node("ShaderNodeMath", x - X0 // 2, y - 200 * i, operation="ABSOLUTE")
            self.link(n.outputs["Fac"], a.inputs[0])
            term = self.node("ShaderNodeMath", x, y - 200 * i, operation="MULTIPLY")
            term.inputs[1].default_value = float(w) / CYCLES_SNOISE_SCALE
            self.link(a.outputs[0], term.inputs[0])
            if total is None:
                total = term.outputs[0]
            else:
                add = self.node("ShaderNodeMath", x + X0 // 2, y - 200 * i, operation="ADD")
                self.link(total, add.inputs[0])
                self.link(term.outputs[0], add.inputs[1])
                total = add.outputs[0]
        return total

    def _perlin_sum(self, tex, x, y):
        """fbm, wrinkled (turbulence) and windy of pbrt / LuxCore (formulas.procedural) as
        Cycles noise at the same texture-space point, octaves, omega and frequencies."""
        from ..core.formulas import procedural as proc
        p = tex.params
        omega = p.get("roughness")
        if omega is None and tex.source is not None and tex.source.format == "luxcore" \
                and "omega" in tex.source.params:       # LuxCore's name, left in the source record
            try:
                omega = float(tex.source.params["omega"].value[0])
            except (AttributeError, IndexError, TypeError, ValueError):
                omega = None
        omega = value_float(proc.DEFAULTS["roughness"] if omega is None else omega, self.report)
        octaves = int(value_float(p.get("octaves", proc.DEFAULTS["octaves"]), self.report))
        point = self.texture_point(tex, x - X0, y)
        self.report.warn("approximated-texture", f"{tex.kind} texture {tex.name!r} shown as Cycles' Perlin noise "
                         "(same octaves, weights and frequencies; another lattice hash, so another pattern)")
        if tex.kind == "fbm":
            return self._octave_sum(point, omega, octaves, False, x, y)
        if tex.kind == "wrinkled":
            return self._octave_sum(point, omega, octaves, True, x, y)
        # windy: |FBm(0.1 p, .5, 3)| FBm(p, .5, 6)
        tenth = self.node("ShaderNodeVectorMath", x - X0, y + 300, operation="SCALE")
        tenth.inputs["Scale"].default_value = 0.1
        self.link(point, tenth.inputs[0])
        wind = self._octave_sum(tenth.outputs[0], 0.5, 3, False, x, y + 300)
        a = self.node("ShaderNodeMath", x + X0 // 2, y + 300, operation="ABSOLUTE")
        self.link(wind, a.inputs[0])
        wave = self._octave_sum(point, 0.5, 6, False, x, y)
        out = self.node("ShaderNodeMath", x + X0, y, operation="MULTIPLY")
        self.link(a.outputs[0], out.inputs[0])
        self.link(wave, out.inputs[1])
        return out.outputs[0]

    def _image_channel(self, tex, n, x, y, gamma=None):
        """The socket of an Image Texture node ``n`` for the canonical ``channel`` (LuxCore's
        imagemap ``channel``: alpha, red, green, blue, mean; default/rgb: the colour).  Without
        it luxcore simple-mat's mix by ``imagemap_alpha`` weighed by the image's (white) RGB:
        its black cut-out shapes rendered white (18.11 -> 19.42 dB aligned at 128x96, 64 spp)."""
        ch = str(tex.params.get("channel", "") or "").lower()
        if ch == "alpha":
            return n.outputs["Alpha"]       # not gamma-decoded (LuxCore decodes the colour only)
        colour = n.outputs["Color"]
        if gamma is not None and gamma != 1.0:
            # the stored values decoded as v^gamma (the image is read Non-Color): exact, where
            # Blender's sRGB curve for LuxRender's gamma 2.2 was 16x too bright at 3/255 (lux1
            # fullcornell's jpg, lit ~1000x, turned its black channels grey)
            g = self.node("ShaderNodeGamma", x + X0 // 3, y)
            g.inputs["Gamma"].default_value = float(gamma)
            self.link(colour, g.inputs["Color"])
            colour = g.outputs["Color"]
        if ch in ("", "default", "rgb"):
            return colour
        if ch in ("red", "green", "blue"):
            sep = self.node("ShaderNodeSeparateColor", x + X0 // 2, y)
            self.link(colour, sep.inputs[0])
            return sep.outputs[("red", "green", "blue").index(ch)]
        if ch in ("mean", "colored_mean"):
            # formulas.textures.select_image_channel: the mean or the luminance (LuxCore
            # Spectrum::Y) of the decoded colour
            avg = self.node("ShaderNodeVectorMath", x + X0 // 2, y, operation="DOT_PRODUCT")
            self.link(colour, avg.inputs[0])
            avg.inputs[1].default_value = (1.0 / 3.0,) * 3 if ch == "mean" else (0.212671, 0.715160, 0.072169)
            return avg.outputs["Value"]
        self.report.warn("approximated-texture", f"texture {tex.name!r}: image channel {ch!r} shown as its colour")
        return colour

    def image(self, filename, non_color):
        import bpy
        if not filename:
            return None
        key = (filename, non_color)
        if key in self.images:
            return self.images[key]
        img = None
        if os.path.isfile(filename):
            try:
                if filename.lower().endswith(".pfm"):       # Blender cannot read PFM: numpy can
                    from ..core.formulas import envmap
                    from .blender_lights import _array_image
                    arr = envmap.read_pfm(filename)
                    img = _array_image(os.path.basename(filename), arr if arr.ndim == 3 else
                                       arr[..., None].repeat(3, axis=2))
                    img["pbr_bridge_source"] = filename
                else:
                    # one datablock per colour space: check_existing would hand the colour
                    # texture's image to a float texture of the same file, whose Non-Color then
                    # showed the colour texture unlinearised (luxcore simple-mat's floor image)
                    other = self.images.get((filename, not non_color))
                    img = bpy.data.images.load(filename, check_existing=other is None)
                    if other is not None and img == other:
                        img = img.copy()
                if non_color:
                    img.colorspace_settings.name = "Non-Color"
            except (RuntimeError, ValueError, OSError):
                img = None
        if img is None:
            self.report.warn("missing-file", f"image {filename} not found or unreadable")
            img = missing_image(filename)
        self.images[key] = img
        return img
