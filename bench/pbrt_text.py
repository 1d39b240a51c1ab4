"""The temporary pbrt-v3 file the harness gives rs_pbrt (the scene file itself is never touched).

rs_pbrt 0.9.12 traps (checked on ../shared/scenes): after an ``Include`` it resolves later
relative paths from the included file's folder ("geometry/geometry/killeroo.pbrt"), and a
relative ``plymesh`` path in a file without Include panics with "No search directory for
plymesh". So the copy (1) inlines every ``Include``/``Import`` (paths relative to the main file's
folder, as pbrt-v3 resolves them), (2) makes every relative ``"string ..."`` value that names an
existing file absolute, (2b) gives rs_pbrt every ``"spectrum ..."`` value as a ``.spd`` file
named relative to its working folder (``spectra_to_files``: rs_pbrt 0.9.12 ignores inline
wavelength-value lists and finds .spd files only by a name relative to its working folder),
(2c) gives rs_pbrt every EXR/PFM/PNG/TGA light map as a Radiance ``.hdr`` copy
(``envmaps_to_hdr``: rs_pbrt 0.9.12 reads no other light image), (2d) shifts a 2-D
checkerboard's offsets by an even number of checks (``checkerboards_shifted``: rs_pbrt maps
negative texture coordinates to one check), (3) inserts, just before ``WorldBegin``, a ``Film`` statement carrying
the original film's parameters with the resolution replaced (a later Film replaces an earlier
one in pbrt-v3) and optionally a ``Sampler``. Tokens are pbrt's: quoted strings, brackets,
numbers and identifiers; comments are dropped.
"""
from __future__ import annotations

import os
import re

_TOKEN = re.compile(r'#[^\n]*|"[^"]*"|\[|\]|[^\s\[\]"#]+')


class PbrtTextError(RuntimeError):
    pass


def tokens_of(text):
    return [m.group(0) for m in _TOKEN.finditer(text) if not m.group(0).startswith("#")]


def is_keyword(tok):
    return tok[0].isalpha() and tok[0].isupper()


def flatten(path, base=None, depth=0):
    """Tokens of ``path`` with every Include/Import inlined (relative to ``base``)."""
    base = base or os.path.dirname(os.path.abspath(path))
    if depth > 30:
        raise PbrtTextError(f"Include nesting too deep at {path}")
    with open(path, encoding="utf-8", errors="replace") as f:
        toks = tokens_of(f.read())
    out, i = [], 0
    while i < len(toks):
        if toks[i] in ("Include", "Import") and i + 1 < len(toks):
            inc = toks[i + 1].strip('"')
            out.extend(flatten(inc if os.path.isabs(inc) else os.path.join(base, inc), base, depth + 1))
            i += 2
        else:
            out.append(toks[i])
            i += 1
    return out


def absolutize(tokens, base):
    """Relative file names in ``"string ..."`` parameters made absolute from ``base``."""
    out = list(tokens)
    for i, t in enumerate(out):
        if t.startswith('"string ') or t.startswith('"texture '):
            j = i + 1
            if j < len(out) and out[j] == "[":
                j += 1
            if j < len(out) and out[j].startswith('"'):
                v = out[j].strip('"')
                if v and not os.path.isabs(v) and os.path.isfile(os.path.join(base, v)):
                    out[j] = '"' + os.path.abspath(os.path.join(base, v)) + '"'
    return out


def spectra_to_files(tokens, folder):
    """``"spectrum NAME" [ l v l v ... ]`` and ``"spectrum NAME" "a.spd"`` -> ``"spectrum NAME"
    "_spd_K.spd"``, the data written to (or copied into) ``folder``, rs_pbrt's working folder."""
    import shutil
    out, i, k = [], 0, 0
    while i < len(tokens):
        t = tokens[i]
        out.append(t)
        i += 1
        if not t.startswith('"spectrum '):
            continue
        j, values = i, None
        if j < len(tokens) and tokens[j] == "[":
            end = tokens.index("]", j)
            inner = tokens[j + 1:end]
            if len(inner) == 1 and inner[0].startswith('"'):
                values, j = inner[0], end + 1
            elif inner and len(inner) % 2 == 0 and not inner[0].startswith('"'):
                values, j = [float(x) for x in inner], end + 1
        elif j < len(tokens) and tokens[j].startswith('"'):
            values, j = tokens[j], j + 1
        if values is None:
            continue
        k += 1
        name = f"_spd_{k}.spd"
        if isinstance(values, str):
            src = values.strip('"')
            if not os.path.isfile(src):
                continue
            shutil.copyfile(src, os.path.join(folder, name))
        else:
            with open(os.path.join(folder, name), "w") as f:
                f.write("\n".join(f"{values[n]:g} {values[n + 1]:g}" for n in range(0, len(values), 2)) + "\n")
        out.append(f'"{name}"')
        i = j
    return out


def envmaps_to_hdr(tokens, folder):
    """Every ``LightSource`` ``"string mapname"`` naming an EXR, PFM, PNG or TGA file ->
    the same image re-encoded as Radiance ``.hdr`` in ``folder`` (absolute name): rs_pbrt 0.9.12
    reads light maps only as .hdr and renders any other map as the constant ``L``
    (``radiance_hdr.py``). The image files themselves are never touched; a name that is not an
    existing file of those kinds stays as it is."""
    import radiance_hdr
    out, done, statement = list(tokens), {}, None
    for i, t in enumerate(out):
        if is_keyword(t):
            statement = t
            continue
        if statement != "LightSource" or t != '"string mapname"':
            continue
        j = i + 2 if i + 1 < len(out) and out[i + 1] == "[" else i + 1
        if j >= len(out) or not out[j].startswith('"'):
            continue
        src = out[j].strip('"')
        if not src.lower().endswith(radiance_hdr.MAP_SUFFIXES) or not os.path.isfile(src):
            continue
        if src not in done:
            done[src] = radiance_hdr.to_hdr(src, os.path.join(folder, f"_env_{len(done) + 1}.hdr"))
        out[j] = '"' + os.path.abspath(done[src]) + '"'
    return out


#: an even number of checks added to a 2-D checkerboard's offsets: the same pattern in pbrt-v3
#: (parity of floor(s) + floor(t) is unchanged), non-negative for |s|, |t| < 256 in rs_pbrt;
#: float32 spacing at 256 is 3e-5 of a check
CHECKER_SHIFT = 256


def checkerboards_shifted(tokens):
    """Every 2-D ``checkerboard`` Texture with ``uv`` or ``planar`` mapping with ``udelta`` and
    ``vdelta`` increased by ``CHECKER_SHIFT``. rs_pbrt 0.9.12 computes the check as
    ``(s.floor() as u32 + t.floor() as u32) % 2`` (src/textures/checkerboard.rs): a Rust float ->
    u32 cast saturates, so every negative coordinate is check 0 and the pattern turns into bands
    (matpreview's ``vdelta`` -14); pbrt-v3 uses signed ints (textures/checkerboard.h)."""
    out, i = [], 0
    while i < len(tokens):
        t = tokens[i]
        if t != "Texture" or i + 3 >= len(tokens) or tokens[i + 3] != '"checkerboard"':
            out.append(t)
            i += 1
            continue
        params, end = parse_params(tokens, i + 4)
        dim = params.get("integer dimension", ["2"])[0]
        mapping = params.get("string mapping", ['"uv"'])[0].strip('"')
        if dim.strip('"') != "2" or mapping not in ("uv", "planar"):
            out.extend(tokens[i:end])
            i = end
            continue
        for key in ("float udelta", "float vdelta"):
            params[key] = [repr(float(params.get(key, ["0"])[0]) + CHECKER_SHIFT)]
        out.extend(tokens[i:i + 4])
        for k, v in params.items():
            out += [f'"{k}"', "["] + v + ["]"]
        i = end
    return out


def parse_params(tokens, i):
    """Parameter list starting at ``i``: ("type name" -> raw values), index after it."""
    params = {}
    while i < len(tokens) and not is_keyword(tokens[i]):
        decl = tokens[i].strip('"')
        i += 1
        vals = []
        if i < len(tokens) and tokens[i] == "[":
            i += 1
            while i < len(tokens) and tokens[i] != "]":
                vals.append(tokens[i])
                i += 1
            i += 1
        elif i < len(tokens):
            vals.append(tokens[i])
            i += 1
        params[decl] = vals
    return params, i


def fit(size, width, height):
    """Film size from an override; one given value keeps the aspect ratio of ``size``."""
    w0, h0 = int(size[0]), int(size[1])
    if width and height:
        return int(width), int(height)
    if width:
        return int(width), max(1, round(int(width) * h0 / w0))
    if height:
        return max(1, round(int(height) * w0 / h0)), int(height)
    return w0, h0


def scene_sampler(tokens):
    """The type of the last Sampler statement before WorldBegin (pbrt-v3 default: halton)."""
    kind = "halton"
    for i, t in enumerate(tokens):
        if t == "WorldBegin":
            break
        if t == "Sampler" and i + 1 < len(tokens):
            kind = tokens[i + 1].strip('"')
    return kind


def sampler_statement(tokens, sampler=None, spp=None):
    """The Sampler statement (tokens) that renders with ``sampler`` (None: the scene's own) at
    ``spp`` samples per pixel (None: as the scene says), or [] when neither is asked for.

    rs_pbrt 0.9.12's ``-s N`` replaces ``pixelsamples`` only in a Sampler statement that already
    has that parameter (src/core/api.rs make_integrator copies the scene's ints and swaps that
    one), so a scene at pbrt's default (no ``pixelsamples``: 16) renders 16 spp whatever ``-s``
    says: measured, luxcore cornell's export at ``-s`` 4, 16 and 64 gave the same image bit for
    bit. The spp is therefore written into the statement; pbrt-v3's stratified sampler takes
    ``xsamples`` x ``ysamples`` instead (N as its square root when N is a square, else N x 1)."""
    if not sampler and not spp:
        return []
    own, own_params = "halton", {}
    for i, t in enumerate(tokens):
        if t == "WorldBegin":
            break
        if t == "Sampler" and i + 1 < len(tokens):
            own = tokens[i + 1].strip('"')
            own_params, _ = parse_params(tokens, i + 2)
    kind = sampler or own
    params = dict(own_params) if kind == own else {}
    if spp:
        n = int(spp)
        if kind == "stratified":
            root = int(round(n ** 0.5))
            x, y = (root, root) if root * root == n else (n, 1)
            params.pop("integer pixelsamples", None)
            params["integer xsamples"], params["integer ysamples"] = [str(x)], [str(y)]
        else:
            params["integer pixelsamples"] = [str(n)]
    out = ["Sampler", f'"{kind}"']
    for k, v in params.items():
        out += [f'"{k}"', "["] + v + ["]"]
    return out


def override(tokens, width, height, scale=None, sampler=None, spp=None):
    """Tokens with Film (and Sampler) statements added before WorldBegin; returns (tokens, (w, h)).
    ``sampler``/``spp``: see ``sampler_statement``."""
    film_type, params, world = "image", {}, None
    for i, t in enumerate(tokens):
        if t == "Film" and i + 1 < len(tokens):
            film_type = tokens[i + 1].strip('"')
            params, _ = parse_params(tokens, i + 2)
        if t == "WorldBegin":
            world = i
            break
    if world is None:
        raise PbrtTextError("no WorldBegin: cannot override the film")
    size0 = (int(float(params.get("integer xresolution", ["640"])[0])),
             int(float(params.get("integer yresolution", ["480"])[0])))
    w, h = fit(size0, width, height)
    params["integer xresolution"] = [str(w)]
    params["integer yresolution"] = [str(h)]
    if scale is not None:
        old = float(params.pop("float scale", ["1"])[0])
        params["float scale"] = [repr(old * scale)]
    extra = ["Film", f'"{film_type}"']
    for k, v in params.items():
        extra += [f'"{k}"', "["] + v + ["]"]
    extra += sampler_statement(tokens, sampler, spp)
    return tokens[:world] + extra + tokens[world:], (w, h)


def to_text(tokens):
    lines, line = [], []
    for t in tokens:
        if is_keyword(t) and line:
            lines.append(" ".join(line))
            line = []
        line.append(t)
    if line:
        lines.append(" ".join(line))
    return "\n".join(lines) + "\n"


def override_text(text, width, height, scale=None, sampler=None, spp=None):
    """``override`` on a text (no Include handling); returns (text, (w, h))."""
    toks, size = override(tokens_of(text), width, height, scale, sampler, spp)
    return to_text(toks), size
