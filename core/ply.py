"""PLY meshes read and written with numpy (no ``bpy``, no Python loop per element).

Format facts: Greg Turk's PLY specification (Stanford, 1994): a text header
(``format ascii|binary_little_endian|binary_big_endian 1.0``, ``element``,
``property TYPE NAME``, ``property list COUNT_TYPE ITEM_TYPE NAME``,
``end_header``) followed by the element data in header order.

Faces are read as one ``vertex_indices`` (or ``vertex_index``) list property.
When every face has the same vertex count (the usual all-triangles or
all-quads case) the binary body is viewed as one structured numpy array; mixed
polygon sizes are decoded with a vectorised offset computation.
"""
from __future__ import annotations

import os

import numpy as np

from .report import ConversionError
from .scene import Location, Mesh

_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}
_UV_NAMES = (("u", "v"), ("s", "t"), ("texture_u", "texture_v"), ("texture_s", "texture_t"))
# Colour property triples: r/g/b and red/green/blue (Mitsuba 3 and most tools), diffuse_* (Mitsuba
# 0.x), color_0..2 / color_r..b (Mitsuba 3's own write_ply of a "vertex_color"/"face_color" attribute)
_COLOR_NAMES = (("red", "green", "blue"), ("r", "g", "b"), ("diffuse_red", "diffuse_green", "diffuse_blue"),
                ("color_0", "color_1", "color_2"), ("color_r", "color_g", "color_b"))


def _header(data: bytes, path: str):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ConversionError("not a PLY file (no 'ply' magic or no 'end_header')", Location(path, 1, 1))
    nl = data.find(b"\n", end)
    body = nl + 1 if nl >= 0 else len(data)
    fmt, elements = None, []
    for lineno, line in enumerate(data[:end].decode("ascii", "replace").splitlines(), 1):
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        if words[0] == "format":
            fmt = words[1]
        elif words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            if not elements:
                raise ConversionError("property before any element", Location(path, lineno, 1))
            try:
                if words[1] == "list":
                    elements[-1][2].append((words[4], _TYPES[words[2]], _TYPES[words[3]]))
                else:
                    elements[-1][2].append((words[2], _TYPES[words[1]], None))
            except (KeyError, IndexError):
                raise ConversionError(f"bad PLY property line {line!r}", Location(path, lineno, 1))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ConversionError(f"unknown PLY format {fmt!r}", Location(path, 2, 1))
    return fmt, elements, body


def _read_binary_element(buf, offset, count, props, endian, path, name):
    """Read ``count`` records of one element from ``buf`` at ``offset``; returns (dict, new offset)."""
    lists = [p for p in props if p[2] is not None]
    if not lists:
        dt = np.dtype([(p[0], endian + p[1]) for p in props])
        arr = np.frombuffer(buf, dtype=dt, count=count, offset=offset)
        return {p[0]: arr[p[0]] for p in props}, offset + dt.itemsize * count
    if len(lists) == 1 and count > 0:
        # One list among scalars (faces, maybe with per-face attributes).  Peek the
        # first record's list length; if all records share it, the element is one
        # fixed-size structured array.
        li = next(i for i, p in enumerate(props) if p[2] is not None)
        name_l, ctype, itype = props[li]
        before = [(p[0], endian + p[1]) for p in props[:li]]
        head = np.dtype(before + [("_n", endian + ctype)])
        n0 = int(np.frombuffer(buf, dtype=head, count=1, offset=offset)["_n"][0])
        fields = before + [("_n", endian + ctype), ("_i", endian + itype, (n0,))] + [
            (p[0], endian + p[1]) for p in props[li + 1:]]
        dt = np.dtype(fields)
        if offset + dt.itemsize * count <= len(buf):
            arr = np.frombuffer(buf, dtype=dt, count=count, offset=offset)
            if np.all(arr["_n"] == n0):
                out = {p[0]: arr[p[0]] for p in props if p[2] is None}
                out[name_l] = (np.full(count, n0, dtype=np.int64), arr["_i"].reshape(-1).astype(np.int64))
                return out, offset + dt.itemsize * count
        if len(props) == 1:
            return _read_mixed_lists(buf, offset, count, ctype, itype, endian, name_l)
    raise ConversionError(f"PLY element {name!r}: this layout of list properties is not supported",
                          Location(path))


def _read_mixed_lists(buf, offset, count, ctype, itype, endian, name):
    """Faces of varying size: walk the counts (one small Python step per *distinct run*, not per face)."""
    csize, isize = np.dtype(ctype).itemsize, np.dtype(itype).itemsize
    sizes = np.empty(count, dtype=np.int64)
    starts = np.empty(count, dtype=np.int64)
    pos, i = offset, 0
    raw = np.frombuffer(buf, dtype=np.uint8)
    while i < count:
        n = int(np.frombuffer(buf, dtype=endian + ctype, count=1, offset=pos)[0])
        rec = csize + n * isize
        # Take the longest run of records that all have n items, found with a strided view.
        remain = min(count - i, max(1, (len(buf) - pos - csize) // rec + 1))
        # Counts of the next ``remain`` records if they all had n items: one strided read.
        offs = pos + rec * np.arange(remain)
        cnts = np.stack([raw[offs + b] for b in range(csize)], axis=1).copy().view(endian + ctype).reshape(-1)
        bad = np.nonzero(cnts != n)[0]
        run = int(bad[0]) if len(bad) else remain
        sizes[i:i + run] = n
        starts[i:i + run] = pos + csize + rec * np.arange(run)
        pos += rec * run
        i += run
    idx = np.empty(int(sizes.sum()), dtype=np.int64)
    flat_starts = np.repeat(starts, sizes) + (np.arange(len(idx)) - np.repeat(np.cumsum(sizes) - sizes, sizes)) * isize
    items = np.stack([raw[flat_starts + b] for b in range(isize)], axis=1).copy().view(endian + itype).reshape(-1)
    idx[:] = items
    return {name: (sizes, idx)}, pos


def _read_ascii(text: bytes, elements, path):
    tokens = np.array(text.split(), dtype=object)
    out, pos = {}, 0
    for name, count, props in elements:
        if all(p[2] is None for p in props):
            n = len(props)
            block = np.asarray(tokens[pos:pos + n * count], dtype=np.float64).reshape(count, n)
            out[name] = {p[0]: block[:, j] for j, p in enumerate(props)}
            pos += n * count
        elif len(props) == 1 and count:
            # One list per record: read all numbers, then walk counts vectorised by run.
            nums = np.asarray(tokens[pos:], dtype=np.float64)
            sizes = np.empty(count, dtype=np.int64)
            starts = np.empty(count, dtype=np.int64)
            p, i = 0, 0
            while i < count:
                n = int(nums[p])
                remain = count - i
                cnt = nums[p: p + (n + 1) * remain: n + 1]
                bad = np.nonzero(cnt != n)[0]
                run = int(bad[0]) if len(bad) else len(cnt)
                sizes[i:i + run] = n
                starts[i:i + run] = p + 1 + (n + 1) * np.arange(run)
                p += (n + 1) * run
                i += run
            offs = np.repeat(starts, sizes) + np.arange(int(sizes.sum())) - np.repeat(np.cumsum(sizes) - sizes, sizes)
            out[name] = {props[0][0]: (sizes, nums[offs].astype(np.int64))}
            pos += p
        else:
            raise ConversionError(f"ASCII PLY element {name!r} with mixed list properties is not supported",
                                  Location(path))
    return out


def _colors(el: dict, srgb_float: bool, types: dict, int_srgb: bool = True):
    """(k, 3) linear colours of an element, or None.

    Integer properties are normalised by their type's maximum and sRGB-decoded (8/16-bit colours
    are display-encoded, as Mitsuba 0.x (``srgb`` default true), Blender and MeshLab read them);
    float properties are kept as stored unless ``srgb_float`` (Mitsuba 0.x with ``srgb`` true).
    ``int_srgb`` False: integers only normalised (LuxCore 2.11 reads uchar 128 as 0.502, measured
    with a hitpointcolor matte, tests/test_lux_vertex_colors.py)."""
    from .formulas.textures import srgb_to_linear
    for names in _COLOR_NAMES:
        if all(n in el for n in names):
            cols = [np.asarray(el[n]) for n in names]
            declared = np.dtype(types.get(names[0], cols[0].dtype))    # ascii bodies come as floats
            if np.issubdtype(declared, np.integer):
                c = np.column_stack(cols).astype(np.float64) / float(np.iinfo(declared).max)
                return srgb_to_linear(c) if int_srgb else c
            c = np.column_stack(cols).astype(np.float64)
            return srgb_to_linear(c) if srgb_float else c
    return None


def _per_face_vertices(mesh: Mesh, face_colors: np.ndarray) -> Mesh:
    """The mesh with every face given its own vertices, coloured with its face's colour (the one
    per-vertex convention of :class:`Mesh`; vectorised gathers, no loop)."""
    idx = np.asarray(mesh.indices, dtype=np.int64)
    sizes = np.full(len(idx) // 3, 3, np.int64) if mesh.face_sizes is None else np.asarray(mesh.face_sizes)
    mesh.positions = mesh.positions[idx]
    mesh.normals = None if mesh.normals is None else mesh.normals[idx]
    mesh.uvs = None if mesh.uvs is None else mesh.uvs[idx]
    mesh.colors = np.repeat(face_colors, sizes, axis=0)
    mesh.indices = np.arange(len(idx), dtype=np.int64)
    return mesh


def read_ply(path: str, face_colors: bool = False, srgb_float: bool = False, int_srgb: bool = True) -> Mesh:
    """Read a PLY file into a :class:`Mesh` (v kept as stored: PLY u,v are OpenGL-style, v up).

    Vertex colours go to ``Mesh.colors`` (see :func:`_colors` for the encoding rule).  With
    ``face_colors`` the face element's colours are used instead: each face then gets its own
    vertices (Mitsuba 3's ``face_color`` attribute is per face; :class:`Mesh` is per vertex).
    """
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise ConversionError(f"cannot read PLY file: {e.strerror}", Location(path))
    fmt, elements, body = _header(data, path)
    types = {name: {p[0]: p[1] for p in props if p[2] is None} for name, _, props in elements}
    if fmt == "ascii":
        el = _read_ascii(data[body:], elements, path)
    else:
        endian = "<" if fmt == "binary_little_endian" else ">"
        el, off = {}, body
        for name, count, props in elements:
            el[name], off = _read_binary_element(data, off, count, props, endian, path, name)
    v = el.get("vertex")
    if v is None or not all(k in v for k in "xyz"):
        raise ConversionError("PLY file has no vertex x, y, z", Location(path))
    positions = np.column_stack([v["x"], v["y"], v["z"]]).astype(np.float64)
    normals = np.column_stack([v["nx"], v["ny"], v["nz"]]).astype(np.float64) if all(
        k in v for k in ("nx", "ny", "nz")) else None
    uvs = None
    for a, b in _UV_NAMES:
        if a in v and b in v:
            uvs = np.column_stack([v[a], v[b]]).astype(np.float64)
            break
    face_sizes, indices = None, np.zeros(0, dtype=np.int64)
    f = el.get("face")
    if f:
        key = "vertex_indices" if "vertex_indices" in f else ("vertex_index" if "vertex_index" in f else None)
        if key is None:
            raise ConversionError("PLY face element has no vertex_indices list", Location(path))
        sizes, indices = f[key]
        if not np.all(sizes == 3):
            face_sizes = sizes.astype(np.int64)
    if len(indices) and (indices.min() < 0 or indices.max() >= len(positions)):
        raise ConversionError(f"PLY face index out of range (0..{len(positions) - 1})", Location(path))
    mesh = Mesh(name=os.path.splitext(os.path.basename(path))[0], positions=positions,
                indices=indices.astype(np.int64), face_sizes=face_sizes, normals=normals, uvs=uvs,
                filename=path, colors=_colors(v, srgb_float, types.get("vertex", {}), int_srgb))
    if face_colors:
        fc = _colors(f, srgb_float, types.get("face", {}), int_srgb) if f else None
        if fc is None:
            raise ConversionError("PLY file has no face colours", Location(path))
        mesh = _per_face_vertices(mesh, fc)
    return mesh


def color_types(path: str) -> dict:
    """{element: numpy type code of its colour triple} from the PLY header alone ("u1", "f4"...)."""
    try:
        with open(path, "rb") as f:
            data = f.read(1 << 16)
        _, elements, _ = _header(data, path)
    except (OSError, ConversionError):
        return {}
    out = {}
    for name, _, props in elements:
        types = {p[0]: p[1] for p in props if p[2] is None}
        triple = next((t for t in _COLOR_NAMES if all(n in types for n in t)), None)
        if triple is not None:
            out[name] = types[triple[0]]
    return out


def has_face_colors(path: str) -> bool:
    """Whether the PLY header declares a colour triple on its face element (header only)."""
    return "face" in color_types(path)


def write_ply(path: str, mesh: Mesh, uv_names=("u", "v"), color_names=("r", "g", "b")) -> None:
    """Write ``mesh`` as binary little-endian PLY (float32 attributes, int32 indices).
    ``color_names``: LuxCore 2.11 reads only red/green/blue (r/g/b are ignored: measured)."""
    n = len(mesh.positions)
    fields = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if mesh.normals is not None:
        fields += [("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")]
    if mesh.uvs is not None:
        fields += [(uv_names[0], "<f4"), (uv_names[1], "<f4")]
    colors = getattr(mesh, "colors", None)
    if colors is not None:
        # float r, g, b: linear values as stored (Mitsuba 3 reads float colours raw; the 0.x
        # writer sets srgb false on the shape so that 0.x reads them raw too)
        fields += [(n, "<f4") for n in color_names]
    vert = np.empty(n, dtype=np.dtype(fields))
    vert["x"], vert["y"], vert["z"] = mesh.positions.T
    if mesh.normals is not None:
        vert["nx"], vert["ny"], vert["nz"] = mesh.normals.T
    if mesh.uvs is not None:
        vert[uv_names[0]], vert[uv_names[1]] = mesh.uvs.T
    if colors is not None:
        for cname, c in zip(color_names, np.asarray(colors, dtype=np.float64).T):
            vert[cname] = c
    idx = np.asarray(mesh.indices, dtype="<i4")
    sizes = np.full(len(idx) // 3, 3, dtype=np.int64) if mesh.face_sizes is None else np.asarray(mesh.face_sizes)
    header = ["ply", "format binary_little_endian 1.0", "comment written by PBR Bridge",
              f"element vertex {n}"] + [f"property float {f[0]}" for f in fields] + [
        f"element face {len(sizes)}", "property list uchar int vertex_indices", "end_header"]
    if len(sizes) and np.all(sizes == sizes[0]):
        k = int(sizes[0])
        faces = np.empty(len(sizes), dtype=np.dtype([("n", "u1"), ("i", "<i4", (k,))]))
        faces["n"] = k
        faces["i"] = idx.reshape(-1, k)
        face_bytes = faces.tobytes()
    else:
        # Mixed sizes: interleave each face's count byte and its int32 indices in one byte buffer.
        rec = 1 + 4 * sizes
        out = np.zeros(int(rec.sum()), dtype=np.uint8)
        starts = np.cumsum(rec) - rec
        out[starts] = sizes.astype(np.uint8)
        ib = idx.view(np.uint8).reshape(-1, 4)
        item_start = np.repeat(starts + 1, sizes) + 4 * (np.arange(len(idx)) - np.repeat(np.cumsum(sizes) - sizes, sizes))
        for b in range(4):
            out[item_start + b] = ib[:, b]
        face_bytes = out.tobytes()
    with open(path, "wb") as f:
        f.write(("\n".join(header) + "\n").encode("ascii"))
        f.write(vert.tobytes())
        f.write(face_bytes)
