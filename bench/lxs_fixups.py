"""Render LuxRender 1.x ``.lxs`` files with pyluxcore's ``ParseLXS``, working around its defects.

Runs only inside the ``lxs`` worker process of ``render.py`` (pyluxcore already imported).
The defects (../shared/notes/RENDERERS.md, checked here on the lux1-* scenes) and the fix-ups:
1. Camera keys come out as ``scene.GetCamera().lookat...``: renamed to ``scene.camera...``.
2. Inline meshes come out as ``scene.objects.X.vertices/faces/normals/uvs``, which
   ``Scene.Parse`` rejects: each becomes ``Scene.DefineMesh`` (lists of tuples) + ``.shape``.
3. ``Shape "sphere"`` / ``"disk"`` give no geometry: replaced, in a temporary flattened copy of
   the file, by a tessellated ``trianglemesh`` (a renderer fix-up, not a conversion).
4. A plain ``Material "glass"`` (metal, mirror, glossy, ...) becomes matte; only
   ``MakeNamedMaterial`` keeps the type, but an ``AttributeBegin`` after a ``NamedMaterial``
   stops ParseLXS ("Undefined property ... type"). So the flattened copy turns every
   ``Material "T" ...`` into ``MakeNamedMaterial "__bench_mN" "string type" ["T"] ...`` plus a
   placeholder ``Material "matte"``, every ``NamedMaterial`` into the placeholder, and after
   parsing each object (numbered by Shape statement) is pointed at its real material.
5. After an ``AreaLightSource`` every later object emits too: the flattened copy is walked with
   the AttributeBegin/End stack, and emission is removed from the materials of the objects
   that were not inside an area light's scope (objects are numbered by Shape statement).
6. A sunsky light comes out as LuxCore 1.x type ``sky``, unknown to LuxCore 2.11: ``sky2``.
7. The PixelFilter's ``xwidth``/``ywidth`` (a radius in LuxRender 1.x, as in pbrt) come out
   halved on ``film.filter.xwidth/ywidth``, which LuxCore 2.11 uses: doubled back.
8. ``metal`` naming an ``.nk`` file is read as a preset (an unknown name renders aluminium):
   rewritten as ``metal2`` with a ``luxpop`` fresnel texture of the same file.
9. ``doubleside`` (``frontnamed``/``backnamed``) becomes a grey matte: set to LuxCore's
   ``twosided`` (``frontmaterial``/``backmaterial``) after parsing.
10. Names with a ``.`` (legal in LuxRender 1.x) lose their material/texture (a LuxCore key gets
   one more segment): renamed with ``_`` in the flattened copy.
11. ``substrate`` and ``plastic``, which LuxRender 1.x reads as ``glossy``, become grey matte:
   renamed ``glossy``.
12. Emitting materials keep LuxCore's AUTO direct light sampling, which skips small lights:
   set to ENABLED (as the LuxCore writer does for lights from other formats).
13. ``shinymetal`` becomes a grey matte (kd 0.9): LuxRender 1.x's shinymetal (materials/
   shinymetal.cpp) is a Blinn(1/u) microfacet lobe with FresnelConductor(FresnelApproxEta(Ks),
   k 0) plus a specular lobe with FresnelConductor(FresnelApproxEta(Kr), 0).  After parsing it is
   LuxCore ``mix`` (amount a = max Kr / (max Ks + max Kr)) of a ``metal2`` with a ``fresnelcolor``
   Ks / (1 - a) and the Blinn roughness as GGX (formulas.roughness: blinn_exponent_to_alpha,
   beckmann_to_ggx_alpha) and a ``mirror`` with kr Kr / a: each lobe's normal-incidence
   reflectance is kept; the Fresnel rise of the mirror lobe toward grazing is not (approximation).
14. ``loopsubdiv`` gives no geometry (the shape is dropped: killeroo-simple's kangaroos vanished,
   16.6 dB): replaced in the flattened copy by the ``trianglemesh`` LuxRender 1.x computes
   (shapes/loopsubdiv.cpp applies pbrt's rules and limit push: formulas.subdivision, pbrt
   scheme, with its limit normals as ``N``).
15. A ``triangle`` PixelFilter comes out as LuxCore's default Blackman-Harris 1.5 (LuxCore has no
   triangle): set to GAUSSIAN of the .lxs radius, as the LuxCore writer substitutes it.
The spheres of fix-up 3 carry their analytic normals (``N`` = P / radius), as LuxRender shades them.
Not a defect but LuxRender 1.x semantics that ParseLXS keeps: an area light without
``"float power"``/``"float efficacy"`` is normalised to 100 W x 17 lm/W over its area
(LuxRender's AreaLight: gain *= power * efficacy / (area * pi * Y(L)) when both are > 0).
The flattened copy inlines every ``Include`` (paths from the main file's folder, as LuxRender
does) and is parsed with the working folder set to the main file's folder, so mesh and image
paths still resolve; the scene file itself is never touched.
"""
from __future__ import annotations

import os
import re
import sys
import tempfile

import numpy as np

from pbrt_text import is_keyword, parse_params  # bench/ is on sys.path (render.py)

_TOKEN = re.compile(r'#[^\n]*|"[^"]*"|\[|\]|[^\s\[\]"#]+')


def _tokens(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        return [m.group(0) for m in _TOKEN.finditer(f.read()) if not m.group(0).startswith("#")]




def _flatten(path, base, depth=0):
    """Tokens of ``path`` with every ``Include`` inlined (resolved from ``base``)."""
    if depth > 20:
        raise RuntimeError(f"Include nesting too deep at {path}")
    toks, out, i = _tokens(path), [], 0
    while i < len(toks):
        if toks[i] == "Include" and i + 1 < len(toks):
            inc = toks[i + 1].strip('"')
            inc_path = inc if os.path.isabs(inc) else os.path.join(base, inc)
            out.extend(_flatten(inc_path, base, depth + 1))
            i += 2
        else:
            out.append(toks[i])
            i += 1
    return out


def _statements(tokens):
    """Split into (keyword, [argument tokens]) statements."""
    stmts = []
    for t in tokens:
        if is_keyword(t) and not t.startswith('"'):
            stmts.append([t, []])
        elif stmts:
            stmts[-1][1].append(t)
    return stmts


def _params(args):
    """'"type name"' -> list of raw value tokens, from one statement's parameter list."""
    params, _ = parse_params(args, 0)
    return {decl.split()[-1]: vals for decl, vals in params.items()}


_TRIANGLE_FILTER = re.compile(r'PixelFilter\s+"triangle"((?:\s+"[^"]*"\s*(?:\[[^\]]*\]|[-+.\deE]+))*)')

def _num(params, name, default):
    v = params.get(name)
    return float(v[0]) if v else default


def _sphere_mesh(radius, n_theta=24, n_phi=48):
    """UV sphere of ``radius`` about the origin, z the pole axis (as LuxRender's sphere)."""
    th = np.linspace(0.0, np.pi, n_theta + 1)
    ph = np.linspace(0.0, 2 * np.pi, n_phi + 1)[:-1]
    t, p = np.meshgrid(th, ph, indexing="ij")
    pts = radius * np.stack([np.sin(t) * np.cos(p), np.sin(t) * np.sin(p), np.cos(t)], -1).reshape(-1, 3)
    r, c = np.meshgrid(np.arange(n_theta), np.arange(n_phi), indexing="ij")
    a = r * n_phi + c
    b = r * n_phi + (c + 1) % n_phi
    quads = np.stack([a, a + n_phi, b + n_phi, b], -1).reshape(-1, 4)
    tris = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    return pts, tris


def _disk_mesh(radius, height, inner, n=64):
    """Annulus in the plane z = height, normal +z (LuxRender's disk)."""
    ph = np.linspace(0.0, 2 * np.pi, n + 1)[:-1]
    outer = np.stack([radius * np.cos(ph), radius * np.sin(ph), np.full(n, height)], -1)
    inn = np.stack([inner * np.cos(ph), inner * np.sin(ph), np.full(n, height)], -1)
    pts = np.concatenate([outer, inn])
    i = np.arange(n)
    j = (i + 1) % n
    tris = np.concatenate([np.stack([i, j, j + n], -1), np.stack([i, j + n, i + n], -1)])
    return pts, tris


def _mesh_statement(pts, tris, normals=None):
    """A ``trianglemesh``; a tessellated sphere gets its analytic normals (P / radius), as
    LuxRender 1.x shades its sphere (faceted without them: cornell-sample 30.91 -> 31.30 dB)."""
    fmt = lambda a: " ".join(f"{x:.7g}" for x in np.asarray(a).ravel())  # noqa: E731
    out = ["Shape", '"trianglemesh"', '"integer indices"', "[", fmt(tris), "]",
           '"point P"', "[", fmt(pts), "]"]
    return out + (['"normal N"', "[", fmt(normals), "]"] if normals is not None else [])


def _loop_subdivided(p):
    """Fix-up 14: a loopsubdiv's refined mesh as a trianglemesh with its limit normals."""
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import _loader
    _loader.load()
    from pbr_bridge.core.formulas.subdivision import loop_subdivide
    pts = np.array([float(x) for x in p["P"]]).reshape(-1, 3)
    tris = np.array([int(x) for x in p["indices"]]).reshape(-1, 3)
    pos, tri, normals, _ = loop_subdivide(pts, tris, int(_num(p, "nlevels", 3)), "pbrt")
    out = _mesh_statement(pos, tri)
    if normals is not None:
        out += ['"normal N"', "[", " ".join(f"{x:.7g}" for x in np.asarray(normals).ravel()), "]"]
    return out


#: LuxRender 1.x metal presets; any other ``"string name"`` is an .nk file (LuxRender's metal)
_METAL_PRESETS = {"amorphous carbon", "silver", "gold", "copper", "aluminium"}


def _glossy_alias(params):
    """11: LuxRender 1.x reads the old material names ``substrate`` and ``plastic`` as ``glossy``
    (glossy.cpp registers them); ParseLXS does not know them (grey matte): renamed."""
    out = list(params)
    for i in range(len(out) - 2):
        if out[i] == '"string type"' and out[i + 1] == "[" and out[i + 2] in ('"substrate"', '"plastic"'):
            out[i + 2] = '"glossy"'
    return out


def _metal_nk(params, uid):
    """8: ``metal`` naming an ``.nk`` file: ParseLXS reads the name as a preset only (an unknown
    name renders aluminium). Returns (Texture statement tokens, parameter tokens) with the
    material rewritten as ``metal2`` + a ``luxpop`` fresnel texture of the same file (what
    ParseLXS does for a preset: metal2, the roughness tokens unchanged)."""
    p = _params(params)
    if [v.strip('"') for v in p.get("type", [])] != ["metal"]:
        return [], params
    name = p.get("name", ['"aluminium"'])[0].strip('"')
    if name.lower() in _METAL_PRESETS:
        return [], params
    tex = f'"__bench_nk{uid}"'
    out, i = [], 0
    while i < len(params):
        decl = params[i].strip('"').split()
        j = i + 1
        if j < len(params) and params[j] == "[":
            while params[j] != "]":
                j += 1
        j += 1
        if decl[-1:] == ["type"]:
            out += ['"string type"', "[", '"metal2"', "]"]
        elif decl[-1:] != ["name"]:
            out += params[i:j]
        i = j
    out += ['"texture fresnel"', "[", tex, "]"]
    return ["Texture", tex, '"fresnel"', '"luxpop"', '"string filename"', "[", f'"{name}"', "]"], out


def rewrite(path):
    """Flatten and rewrite the .lxs at ``path``.

    Returns (text, emitting shape indices, Shape count, {shape index: named material}).
    Every ``Material``/``NamedMaterial`` becomes a placeholder ``Material "matte"`` (ParseLXS
    fails on an AttributeBegin after a NamedMaterial, and turns a plain non-matte Material into
    matte); the real material is a ``MakeNamedMaterial`` defined in place, and each object is
    pointed at it after parsing.
    """
    base = os.path.dirname(os.path.abspath(path))
    out, stack, emitting, shape_mat, n_shape, n_mat = [], [], set(), {}, 0, 0
    area, material = False, None
    for kw, args in _statements(_dotless(_flatten(path, base))):
        if kw in ("AttributeBegin", "TransformBegin"):
            stack.append((area, material))
        elif kw in ("AttributeEnd", "TransformEnd"):
            area, material = stack.pop() if stack else (False, None)
        elif kw == "AreaLightSource":
            area = True
        elif kw == "WorldBegin":
            area = False
        if kw == "MakeNamedMaterial" and args:
            extra, rest = _metal_nk(_glossy_alias(args[1:]), len(out))
            out += extra
            args = args[:1] + rest
        if kw == "Material" and args:
            name = f'"__bench_m{n_mat}"'
            n_mat += 1
            extra, rest = _metal_nk(_glossy_alias(['"string type"', "[", args[0], "]"] + args[1:]), len(out))
            out += extra + ["MakeNamedMaterial", name] + rest
            out += ["Material", '"matte"']
            material = name.strip('"')
            continue
        if kw == "NamedMaterial" and args:
            out += ["Material", '"matte"']
            material = args[0].strip('"')
            continue
        if kw == "Shape":
            if area:
                emitting.add(n_shape)
            if material is not None:
                shape_mat[n_shape] = material
            n_shape += 1
            kind = args[0].strip('"') if args else ""
            p = _params(args[1:])
            if kind == "sphere":
                pts, tris = _sphere_mesh(_num(p, "radius", 1.0))
                out += _mesh_statement(pts, tris, normals=pts / max(_num(p, "radius", 1.0), 1e-30))
                continue
            if kind == "disk":
                out += _mesh_statement(*_disk_mesh(_num(p, "radius", 1.0), _num(p, "height", 0.0),
                                                   _num(p, "innerradius", 0.0)))
                continue
            if kind == "loopsubdiv" and "P" in p and "indices" in p:
                out += _loop_subdivided(p)
                continue
        out.append(kw)
        out.extend(args)
    text = "\n".join(" ".join(s) for s in _group(out))
    return text, emitting, n_shape, shape_mat


_DEFINES = ("MakeNamedMaterial", "Texture", "MakeNamedVolume", "ObjectBegin")


def _dotless(tokens):
    """10: names with a ``.`` (``"Material.001"``, legal in LuxRender 1.x) become LuxCore keys
    with an extra segment, so ParseLXS loses the material or texture: every defined name with a
    dot, and each token naming it, gets ``_`` for ``.`` (unique against the other names)."""
    defined, prev = set(), None
    for t in tokens:
        if prev in _DEFINES and t.startswith('"'):
            defined.add(t.strip('"'))
        prev = t
    dotted = sorted(n for n in defined if "." in n)
    if not dotted:
        return tokens
    taken, rename = set(defined), {}
    for n in dotted:
        new, i = n.replace(".", "_"), 1
        while new in taken:
            i += 1
            new = f"{n.replace('.', '_')}_{i}"
        taken.add(new)
        rename[f'"{n}"'] = f'"{new}"'
    return [rename.get(t, t) for t in tokens]


def _doublesides(path):
    """9: {name: (front, back)} of the ``doubleside`` named materials (LuxRender 1.x), which
    ParseLXS turns into a grey matte; they become LuxCore ``twosided`` after parsing."""
    base = os.path.dirname(os.path.abspath(path))
    out = {}
    for kw, args in _statements(_dotless(_flatten(path, base))):
        if kw == "MakeNamedMaterial" and args:
            p = _params(args[1:])
            if [v.strip('"') for v in p.get("type", [])] == ["doubleside"]:
                out[args[0].strip('"')] = tuple(p.get(k, ['""'])[0].strip('"') for k in ("frontnamed", "backnamed"))
    return out


def _shinymetals(text):
    """13: {name: params} of the ``shinymetal`` named materials of the rewritten text."""
    out = {}
    toks = [m.group(0) for m in _TOKEN.finditer(text) if not m.group(0).startswith("#")]
    for kw, args in _statements(toks):
        if kw == "MakeNamedMaterial" and args:
            p = _params(args[1:])
            if [v.strip('"') for v in p.get("type", [])] == ["shinymetal"]:
                out[args[0].strip('"')] = p
    return out


def _rgb3(p, key, default):
    v = p.get(key)
    if v is None:
        return np.full(3, default)
    try:
        x = np.array([float(t) for t in v], dtype=np.float64)
    except ValueError:          # a texture name
        return None
    return np.resize(x, 3)


def _shinymetal_props(name, p):
    """LuxCore properties (key -> value list) standing for LuxRender 1.x's shinymetal ``p``."""
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    import _loader
    _loader.load()
    from pbr_bridge.core.formulas import roughness as rough_f
    ks, kr = _rgb3(p, "Ks", 1.0), _rgb3(p, "Kr", 1.0)
    if ks is None or kr is None:
        print(f"lxs_fixups: shinymetal {name} with a textured Ks/Kr left as ParseLXS made it", file=sys.stderr)
        return {}
    ks, kr = np.clip(ks, 0.0, 1.0), np.clip(kr, 0.0, 1.0)       # shinymetal.cpp clamps both
    u, v = _num(p, "uroughness", 0.1), _num(p, "vroughness", _num(p, "uroughness", 0.1))
    gu, gv = (float(rough_f.beckmann_to_ggx_alpha(rough_f.blinn_exponent_to_alpha(1.0 / max(r, 1e-6))))
              for r in (u, v))
    total = ks.max() + kr.max()
    a = kr.max() / total if total > 0 else 0.5
    if total > 1:
        print(f"lxs_fixups: shinymetal {name}: Ks + Kr exceeds 1; lobes clipped to 1", file=sys.stderr)
    glossy, mirror, fres = f"__bench_shiny_{name}_g", f"__bench_shiny_{name}_s", f"__bench_shiny_{name}_f"
    g_kr = np.clip(ks / (1 - a), 0, 1) if a < 1 else np.zeros(3)
    s_kr = np.clip(kr / a, 0, 1) if a > 0 else np.zeros(3)
    return {
        f"scene.textures.{fres}.type": ["fresnelcolor"],
        f"scene.textures.{fres}.kr": [float(x) for x in g_kr],
        f"scene.materials.{glossy}.type": ["metal2"],
        f"scene.materials.{glossy}.fresnel": [fres],
        f"scene.materials.{glossy}.uroughness": [gu],
        f"scene.materials.{glossy}.vroughness": [gv],
        f"scene.materials.{mirror}.type": ["mirror"],
        f"scene.materials.{mirror}.kr": [float(x) for x in s_kr],
        f"scene.materials.{name}.type": ["mix"],
        f"scene.materials.{name}.material1": [glossy],
        f"scene.materials.{name}.material2": [mirror],
        f"scene.materials.{name}.amount": [float(a)],
    }


def _group(tokens):
    line = []
    for t in tokens:
        if is_keyword(t) and line:
            yield line
            line = []
        line.append(t)
    if line:
        yield line


def _floats(prop):
    return [float(x) for x in prop.GetFloats()] if hasattr(prop, "GetFloats") else \
        [float(x) for x in prop.GetValuesString().split()]


def _copy(pyluxcore, props, prop, new_key):
    """Set ``new_key`` on ``props`` to the values of ``prop`` (any type, through its text form)."""
    text = prop.ToString()
    props.SetFromString(new_key + " =" + text.split("=", 1)[1] + "\n")


def parse_lxs_fixed(pyluxcore, path):
    """(render config Properties, pyluxcore.Scene) for the .lxs at ``path``, fixed up."""
    text, emitting, n_shape, shape_mat = rewrite(path)
    tmp = tempfile.mkdtemp(prefix="pbr_bench_lxs_")
    flat = os.path.join(tmp, "flat.lxs")
    with open(flat, "w", encoding="utf-8") as f:
        f.write(text)
    cfg, sprops = pyluxcore.Properties(), pyluxcore.Properties()
    pyluxcore.ParseLXS(flat, cfg, sprops)
    # 7: ParseLXS writes the PixelFilter's xwidth/ywidth at half the .lxs value (a box's
    # LuxRender default 0.5 comes out 0.25), and LuxCore 2.11 does use film.filter.xwidth/ywidth
    # (measured: GAUSSIAN xwidth 0.5 renders as width 0.5, within seed noise, and far from 2):
    # restore the .lxs radius on the keys ParseLXS wrote.
    for key in ("film.filter.xwidth", "film.filter.ywidth"):
        if cfg.IsDefined(key):
            cfg.Set(pyluxcore.Property(key, [2.0 * float(cfg.Get(key).GetFloat())]))
    tri = _TRIANGLE_FILTER.search(text)
    if tri:
        # 15: LuxRender 1.x's triangle filter comes out as LuxCore's default Blackman-Harris 1.5
        # (softer: cornell-box (pbrt-v3) 34.58 dB, 35.46 as a Gaussian); LuxCore has no triangle,
        # so the harness renders it as the LuxCore writer writes one (GAUSSIAN of the same radius)
        widths = dict(_params(_TOKEN.findall(tri.group(1))))
        for axis in ("x", "y"):
            w = widths.get(f"{axis}width")
            r = float(w[0]) if w else 2.0           # LuxRender 1.x triangle default radius 2
            cfg.Set(pyluxcore.Property(f"film.filter.{axis}width", [r]))
        cfg.Set(pyluxcore.Property("film.filter.type", ["GAUSSIAN"]))
        cfg.Set(pyluxcore.Property("film.filter.gaussian.alpha", [2.0]))   # what ParseLXS gives a gaussian

    fixed = pyluxcore.Properties()
    meshes = {}
    for key in sprops.GetAllNames():
        prop = sprops.Get(key)
        if key.startswith("scene.GetCamera()."):
            new_key = "scene.camera." + key[len("scene.GetCamera()."):]
            _copy(pyluxcore, fixed, prop, new_key)
            continue
        parts = key.split(".")
        if key.startswith("scene.objects.") and len(parts) == 4 and parts[3] in (
                "vertices", "faces", "normals", "uvs"):
            meshes.setdefault(parts[2], {})[parts[3]] = _floats(prop)
            continue
        if key.startswith("scene.lights.") and key.endswith(".type") and prop.GetString() == "sky":
            # 6: ParseLXS emits the LuxRender 1.x "sky", which LuxCore 2.x no longer has.
            fixed.Set(pyluxcore.Property(key, ["sky2"]))
            continue
        fixed.Set(prop)

    for name, (front, back) in _doublesides(path).items():
        key = f"scene.materials.{name}."
        if not (fixed.IsDefined(f"scene.materials.{front}.type") and fixed.IsDefined(f"scene.materials.{back}.type")):
            continue
        for k in list(fixed.GetAllNames(key)):
            fixed.Delete(k)
        fixed.Set(pyluxcore.Property(key + "type", ["twosided"]))
        fixed.Set(pyluxcore.Property(key + "frontmaterial", [front]))
        fixed.Set(pyluxcore.Property(key + "backmaterial", [back]))

    # 13: shinymetal (ParseLXS: grey matte) as a mix of its two lobes; the parts are defined
    # before the mix (LuxCore resolves names in order)
    for name, p in _shinymetals(text).items():
        key = f"scene.materials.{name}."
        if not fixed.IsDefined(key + "type"):
            continue
        props = _shinymetal_props(name, p)
        if not props:
            continue
        for k in list(fixed.GetAllNames(key)):
            if not k.startswith(key + "emission"):
                fixed.Delete(k)
        for k, v in props.items():
            fixed.Set(pyluxcore.Property(k, v))

    # 4 and 5: each object gets its real material, and emission only inside an area light's scope.
    prefix = "scene.materials.LUXCORE_MATERIAL_LUXCORE_OBJECT_"
    mat_ids = {int(m.group(1)) for k in fixed.GetAllNames()
               for m in [re.match(r"scene\.materials\.LUXCORE_MATERIAL_LUXCORE_OBJECT_(\d+)\.", k)] if m}
    if mat_ids and max(mat_ids) + 1 == n_shape:
        for i in sorted(mat_ids):
            own = f"{prefix}{i}"
            named = shape_mat.get(i)
            obj_mat = f"scene.objects.LUXCORE_OBJECT_{i}.material"
            if named is not None and fixed.IsDefined(f"scene.materials.{named}.type"):
                if i in emitting:  # a copy of the named material that keeps this object's emission
                    copy = f"__bench_emit_{i}"
                    for k in fixed.GetAllNames(f"scene.materials.{named}."):
                        _copy(pyluxcore, fixed, fixed.Get(k),
                              f"scene.materials.{copy}." + k[len(f"scene.materials.{named}."):])
                    for k in fixed.GetAllNames(own + ".emission"):
                        _copy(pyluxcore, fixed, fixed.Get(k), f"scene.materials.{copy}" + k[len(own):])
                    target = copy
                else:
                    target = named
                if fixed.IsDefined(obj_mat):
                    fixed.Set(pyluxcore.Property(obj_mat, [target]))
                for k in fixed.GetAllNames(own + "."):
                    fixed.Delete(k)
            elif i not in emitting:
                for k in fixed.GetAllNames(own + ".emission"):
                    fixed.Delete(k)
    elif mat_ids:
        print(f"lxs_fixups: {n_shape} Shape statements but {max(mat_ids) + 1} objects; "
              "materials and area-light scope not repaired", file=sys.stderr)

    # 12: every emitting material on direct light sampling (ParseLXS leaves LuxCore's AUTO, which
    # skips small lights: killeroo-simple's light sphere rendered nothing but itself, 8.4 -> 22.3 dB)
    for k in list(fixed.GetAllNames()):
        if k.startswith("scene.materials.") and k.endswith(".emission") and k.count(".") == 3:
            fixed.Set(pyluxcore.Property(k + ".directlightsampling.type", ["ENABLED"]))

    scene = pyluxcore.Scene()
    for obj, m in meshes.items():
        v = np.asarray(m.get("vertices", []), dtype=np.float64).reshape(-1, 3)
        fc = np.asarray(m.get("faces", []), dtype=np.int64).reshape(-1, 3)
        if not len(v) or not len(fc):
            continue
        nrm = np.asarray(m["normals"]).reshape(-1, 3) if "normals" in m else None
        uv = np.asarray(m["uvs"]).reshape(-1, 2) if "uvs" in m else None
        as_tuples = lambda a: [tuple(map(float, r)) for r in a] if a is not None else None  # noqa: E731
        mesh_name = f"__bench_mesh_{obj}"
        scene.DefineMesh(mesh_name, as_tuples(v), [tuple(map(int, r)) for r in fc],
                         as_tuples(nrm), as_tuples(uv), None, None)
        fixed.Set(pyluxcore.Property(f"scene.objects.{obj}.shape", [mesh_name]))
    # objects with no geometry at all (a shape ParseLXS does not know) would stop Scene.Parse
    for key in list(fixed.GetAllNames()):
        parts = key.split(".")
        if key.startswith("scene.objects.") and len(parts) == 4 and parts[3] == "material":
            obj = parts[2]
            if not (fixed.IsDefined(f"scene.objects.{obj}.shape") or fixed.IsDefined(f"scene.objects.{obj}.ply")):
                for k in list(fixed.GetAllNames(f"scene.objects.{obj}.")):
                    fixed.Delete(k)
                print(f"lxs_fixups: object {obj} has no geometry, dropped", file=sys.stderr)
    scene.Parse(fixed)
    return cfg, scene
