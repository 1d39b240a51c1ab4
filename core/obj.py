"""Wavefront OBJ meshes read with numpy (no ``bpy``, no Python loop per element).

Format facts (Wavefront "Object Files (.obj)", Advanced Visualizer manual,
appendix B1): ``v x y z [w]``, ``vt u [v [w]]``, ``vn x y z`` and polygon
faces ``f v1[/vt1][/vn1] ...`` with 1-based indices, negative ones counting
back from the latest element.  Groups, objects, materials and smoothing
groups are ignored here (Mitsuba's and pbrt's OBJ loaders ignore them too).

A corner is the triple (v, vt, vn); corners are merged into one output
vertex when the triples are equal (``np.unique``), so a seam in the uvs or
normals splits the position.  ``uvs`` are as stored (OBJ's v is up).
"""
from __future__ import annotations

import re
import warnings

import numpy as np

from .report import ConversionError
from .scene import Location, Mesh


_BLANK = np.zeros(256, dtype=bool)
_BLANK[[9, 10, 13, 32]] = True          # the whitespace that separates OBJ words


def _word_counts(text: bytes, nlines: int) -> np.ndarray:
    """Words on each of the ``nlines`` newline-terminated lines of ``text`` (which starts with a
    blank: a line's tag is blanked in it)."""
    a = np.frombuffer(text, dtype=np.uint8)
    if np.count_nonzero(a < 32) == text.count(b"\n") + text.count(b"\t") + text.count(b"\r"):
        blank = a <= 32          # no other control byte: one compare (a table look-up is 30x slower)
    else:
        blank = _BLANK[a]
    words = np.flatnonzero(blank[:-1] > blank[1:])       # the blank before each word
    # words before each newline, then per line (a search of the newlines among the words)
    before = np.searchsorted(words, np.flatnonzero(a == 10)[:nlines])
    counts = before.copy()
    counts[1:] -= before[:-1]
    return counts


#: above this many runs of consecutive lines of one kind, lines are gathered with a byte mask
_MAX_RUNS = 256
_KINDS = {"v": 1, "vt": 2, "vn": 3, "f": 4}


class _Lines:
    """The lines of an OBJ file, classified by their first bytes, all with numpy."""

    def __init__(self, data: bytes):
        self.data = data + b"\n  "
        self.buf = buf = np.frombuffer(self.data, dtype=np.uint8)
        n = len(data)
        nl = np.flatnonzero(buf[:n + 1] == 10)
        starts = np.empty(len(nl), np.int64)
        starts[0] = 0
        starts[1:] = nl[:-1] + 1
        self.starts, self.ends = starts, nl + 1          # each line with its newline
        b0, b1, b2 = buf[starts], buf[starts + 1], buf[starts + 2]
        #: a statement indented (the reader strips the indentation and classifies again)
        self.indented = bool(np.any((b0 == 32) | (b0 == 9)))
        sp1, sp2 = _BLANK[b1] & (b1 != 10), _BLANK[b2] & (b2 != 10)
        code = np.zeros(len(starts), np.int8)          # 0 other, then _KINDS
        v = b0 == 118
        code[v & sp1] = 1
        code[v & (b1 == 116) & sp2] = 2
        code[v & (b1 == 110) & sp2] = 3
        code[(b0 == 102) & sp1] = 4
        self.code = code
        # runs of consecutive lines of one kind (a file lists all v, then all f...)
        change = np.flatnonzero(code[1:] != code[:-1]) + 1
        self.runs = None
        if len(change) < _MAX_RUNS:
            first = np.concatenate([[0], change])
            last = np.concatenate([change, [len(code)]]) - 1
            self.runs = list(zip(code[first].tolist(), starts[first].tolist(), self.ends[last].tolist(),
                                 (last - first + 1).tolist()))

    def text(self, kind: str) -> tuple:
        """(text of every ``kind`` line with its tag blanked, line count)."""
        c = _KINDS[kind]
        if self.runs is not None:
            # the runs sliced whole, their tags blanked by one replace each
            tag, blank, pad, skip = b"\n" + kind.encode(), b"\n" + b" " * len(kind), b" " * len(kind), len(kind)
            data = self.data
            pieces = [pad + data[a + skip:b].replace(tag, blank) for k, a, b, _ in self.runs if k == c]
            if not pieces:
                return b"", 0
            return (pieces[0] if len(pieces) == 1 else b"".join(pieces)), sum(m for k, _, _, m in self.runs if k == c)
        sel = self.code == c
        count = int(np.count_nonzero(sel))
        if not count:
            return b"", 0
        lengths = self.ends - self.starts
        mask = np.repeat(sel, lengths)
        out = self.buf[:len(mask)][mask]            # a copy: the tags are blanked in it only
        lengths = lengths[sel]
        at = np.cumsum(lengths) - lengths
        for k in range(len(kind)):
            out[at + k] = 32
        return out.tobytes(), count


#: below this size, lines are gathered by a regular expression per kind (a few C scans) rather
#: than by numpy, whose fixed cost per call dominates for the tiny OBJ files scenes often hold
_TINY = 512
_RUNS = {k: re.compile(rb"(?:^" + k.encode() + rb"[ \t][^\n]*\n)+", re.M) for k in _KINDS}


class _TinyLines:
    """:class:`_Lines` for a tiny file: the same texts, each a join of the runs of its lines."""

    def __init__(self, data: bytes):
        self.data = data + b"\n"
        self.indented = re.search(rb"^[ \t]", data, re.M) is not None

    def text(self, kind: str) -> tuple:
        runs = _RUNS[kind].findall(self.data)
        if not runs:
            return b"", 0
        lines = b"".join(runs)                  # every line of it starts with the tag: blanked
        return (b"\n" + lines).replace(b"\n" + kind.encode(), b"\n" + b" " * len(kind))[1:], lines.count(b"\n")


#: from this size on, :func:`_fixed_point` is tried (below, its checks cost more than they save)
_FIXED_POINT_MIN = 65536


def _fixed_point(text: bytes):
    """The numbers of ``text`` when every word is a plain decimal with the same count d of
    fractional digits ("-0.049068", as exporters write ``%.6f``), else None.  Read as integers
    with the dot removed (numpy's integer parser is ~2.5x its float one) divided by 10^d: with
    |integer| < 2^53 both operands are exact, so the division's correct rounding gives the
    correctly rounded value of the decimal, what strtod (and np.fromstring) gives; a "-0..."
    word keeps its negative zero."""
    for c in (b"e", b"E", b"n", b"N", b"+"):        # exponents, inf, nan, signs: the float parser
        if c in text:
            return None
    a = np.frombuffer(text, dtype=np.uint8)
    if np.count_nonzero(a < 32) != text.count(b"\n") + text.count(b"\t") + text.count(b"\r"):
        return None
    blank = a <= 32
    ends = np.flatnonzero(blank[1:] > blank[:-1])        # the last byte of each word
    dots = np.flatnonzero(a == 46)
    if not len(ends) or len(dots) != len(ends):
        return None
    d = int(ends[0] - dots[0])
    # one dot in each word (after the previous word's end), d digits before the word's end
    if not 1 <= d <= 15 or np.any(ends - dots != d) or np.any(dots[1:] <= ends[:-1]):
        return None
    with warnings.catch_warnings():         # a stray byte ends numpy's reading early (it warns)
        warnings.simplefilter("ignore", DeprecationWarning)
        try:
            ints = np.fromstring(text.replace(b".", b""), dtype=np.int64, sep=" ")
        except ValueError:
            return None
    if ints.size != len(ends) or np.abs(ints).max() >= 2 ** 53:    # (any other byte: fewer numbers)
        return None
    out = ints / 10.0 ** d
    if b"-0" in text:
        zero = np.flatnonzero(ints == 0)
        if len(zero):
            starts = np.flatnonzero(blank[:-1] > blank[1:]) + 1
            out[zero[a[starts[zero]] == 45]] = -0.0
    return out


def _floats(text: bytes, count: int, width: int, path: str, what: str) -> np.ndarray:
    if count == 0:
        return np.zeros((0, width))
    if b"#" in text:
        raise ConversionError(f"comment inside OBJ {what} lines is not supported", Location(path))
    flat = _fixed_point(text) if len(text) >= _FIXED_POINT_MIN else None
    if flat is None:
        flat = np.fromstring(text, dtype=np.float64, sep=" ")     # whitespace-separated, parsed in C
    if flat.size < count:
        raise ValueError(f"unparsable {what} numbers")
    if flat.size == count * width:
        return flat.reshape(-1, width)
    # rows of unequal width (e.g. "v x y z w", "vt u"): count the words of each line
    counts = _word_counts(text, count)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    out = np.zeros((count, width))
    for j in range(width):
        ok = counts > j
        out[ok, j] = flat[starts[ok] + j]
    return out


def _unique_corners(key: np.ndarray) -> tuple:
    """``np.unique(key, return_index=True, return_inverse=True)`` without its stable sort: the
    index returned is *an* occurrence of each key (any one names the same corner triple), which
    lets the plain quicksort be used, several times faster on big meshes."""
    perm = key.argsort()
    sk = key[perm]
    new = np.empty(len(sk), dtype=bool)
    new[:1] = True
    np.not_equal(sk[1:], sk[:-1], out=new[1:])
    inverse = np.empty(len(sk), dtype=np.int64)
    inverse[perm] = np.cumsum(new) - 1
    return perm[new], inverse


def _face_numbers(text: bytes, slashes: int, ncorner: int):
    """The face indices as (corners, k) for k numbers per corner, or None when the text does not
    hold exactly k numbers for each corner."""
    if slashes % ncorner:
        return None
    k = slashes // ncorner + 1
    idx = np.fromstring(text.replace(b"/", b" ") if slashes else text, dtype=np.int64, sep=" ")
    return idx.reshape(-1, k) if idx.size == ncorner * k else None


def read_obj(path: str, name: str = "") -> Mesh:
    """The whole OBJ file as one :class:`Mesh` (polygons kept, ``face_sizes`` set unless all triangles)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ConversionError(f"cannot read OBJ file: {e.strerror}", Location(path))
    if b"\\" in data and (b"\\\n" in data or b"\\\r\n" in data):     # (one byte searched first: memchr)
        data = data.replace(b"\\\r\n", b" ").replace(b"\\\n", b" ")
    kind = _TinyLines if len(data) < _TINY else _Lines
    lines = kind(data)
    if lines.indented:
        lines = kind(re.sub(rb"^[ \t]+", b"", data, flags=re.M))       # indented statements
    try:
        v = _floats(*lines.text("v"), 3, path, "vertex")
        vt = _floats(*lines.text("vt"), 2, path, "uv")
        vn = _floats(*lines.text("vn"), 3, path, "normal")
    except ValueError as e:
        raise ConversionError(f"bad number in OBJ data: {e}", Location(path))
    text, nfaces = lines.text("f")
    if not nfaces:
        return Mesh(name=name, positions=v, indices=np.zeros(0, np.int64), filename=path)
    sizes = _word_counts(text, nfaces)
    ncorner = int(sizes.sum())
    slashes = text.count(b"/")
    idx = None
    if b"//" not in text[:200] or slashes == 0:
        # read as is; an empty field anywhere ("1//3") leaves a number short: then read again below
        idx = _face_numbers(text, slashes, ncorner)
    if idx is None:
        # empty fields -> 0, the "absent" marker (OBJ indices are never 0)
        text = text.replace(b"//", b"/0/")
        slashes = text.count(b"/")
        idx = _face_numbers(text, slashes, ncorner)
        if idx is None:
            raise ConversionError("OBJ faces mix v, v/vt and v/vt/vn corners", Location(path))
    k = idx.shape[1]
    nv, nt, nn = len(v), len(vt), len(vn)
    counts = np.array([nv, nt, nn][:k])
    if idx.min() < 0:
        idx = np.where(idx < 0, idx + counts + 1, idx)     # -1 is the last element
    idx -= 1                                           # 0-based; -1 = absent
    if np.any(idx.max(axis=0) >= counts) or idx[:, 0].min() < 0:
        raise ConversionError("OBJ face index out of range", Location(path))
    has_uv = k > 1 and nt > 0 and idx[:, 1].min() >= 0
    has_n = k > 2 and nn > 0 and idx[:, 2].min() >= 0
    vi = idx[:, 0]
    if not has_uv and not has_n:
        positions, indices = v, np.ascontiguousarray(vi)
        uvs = normals = None
    elif (not has_uv or np.array_equal(idx[:, 1], vi)) and (not has_n or np.array_equal(idx[:, 2], vi)):
        # every corner's vt and vn index is its v index (the common export): the corner key is
        # increasing in v alone, so the unique corners are the used vertices in order
        used = np.zeros(nv, dtype=bool)
        used[vi] = True
        corner = np.flatnonzero(used)
        indices = (np.cumsum(used) - 1)[vi]
        positions = v[corner]
        uvs = vt[corner] if has_uv else None
        normals = vn[corner] if has_n else None
    else:
        # one int64 key per (v, vt, vn) corner; equal keys share an output vertex
        nt1, nn1 = nt + 1, nn + 1
        key = vi * (nt1 * nn1)
        if has_uv:
            key += (idx[:, 1] + 1) * nn1
        if has_n:
            key += idx[:, 2] + 1
        first, indices = _unique_corners(key)
        positions = v[vi[first]]
        uvs = vt[idx[first, 1]] if has_uv else None
        normals = vn[idx[first, 2]] if has_n else None
    face_sizes = None if sizes.min() == 3 and sizes.max() == 3 else sizes.astype(np.int64)
    return Mesh(name=name, positions=positions, indices=indices.astype(np.int64, copy=False),
                face_sizes=face_sizes, normals=normals, uvs=uvs, filename=path)


def write_obj(path: str, mesh: Mesh) -> None:
    """Write ``mesh`` as an OBJ file (positions, optional vt/vn sharing the vertex index)."""
    with open(path, "w") as f:
        f.write(f"# {len(mesh.positions)} vertices\n")
        np.savetxt(f, np.asarray(mesh.positions, float), fmt="v %.9g %.9g %.9g")
        if mesh.uvs is not None:
            np.savetxt(f, np.asarray(mesh.uvs, float), fmt="vt %.9g %.9g")
        if mesh.normals is not None:
            np.savetxt(f, np.asarray(mesh.normals, float), fmt="vn %.9g %.9g %.9g")
        idx = np.asarray(mesh.indices, np.int64) + 1
        sizes = np.full(len(idx) // 3, 3) if mesh.face_sizes is None else np.asarray(mesh.face_sizes)
        if mesh.uvs is not None and mesh.normals is not None:
            corner = np.char.add(np.char.add(np.char.add(idx.astype(str), "/"), np.char.add(idx.astype(str), "/")),
                                 idx.astype(str))
        elif mesh.uvs is not None:
            corner = np.char.add(np.char.add(idx.astype(str), "/"), idx.astype(str))
        elif mesh.normals is not None:
            corner = np.char.add(np.char.add(idx.astype(str), "//"), idx.astype(str))
        else:
            corner = idx.astype(str)
        ends = np.cumsum(sizes)
        sep = np.full(len(idx), " ", dtype=object)
        sep[ends - 1] = "\n"
        starts = np.zeros(len(idx), dtype=bool)
        starts[ends - sizes] = True
        pre = np.where(starts, "f ", "")
        f.write("".join((pre.astype(object) + corner.astype(object) + sep).tolist()))


def triangulate(mesh: Mesh) -> Mesh:
    """Fan-split every polygon (v0, vi, vi+1) into triangles, vectorised; as Mitsuba's and
    pbrt's OBJ loaders do.  Returns ``mesh`` itself when it is all triangles."""
    if mesh.face_sizes is None:
        return mesh
    sizes = np.asarray(mesh.face_sizes, np.int64)
    starts = np.cumsum(sizes) - sizes
    ntri = np.maximum(sizes - 2, 0)
    face = np.repeat(np.arange(len(sizes)), ntri)
    k = np.arange(int(ntri.sum())) - np.repeat(np.cumsum(ntri) - ntri, ntri)
    idx = np.asarray(mesh.indices, np.int64)
    first = starts[face]
    tri = np.stack([idx[first], idx[first + k + 1], idx[first + k + 2]], axis=1)
    return Mesh(mesh.name, mesh.positions, tri.ravel(), None, mesh.normals, mesh.uvs, mesh.source, mesh.filename,
                mesh.colors)
