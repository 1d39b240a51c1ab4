"""core/obj.py (sped up for issue 4's import target) against a plain line-by-line reference
reader of the same OBJ rules, on every .obj of ../shared/scenes and on hand-made edge cases."""
import glob
import os

import numpy as np
import pytest

from conftest import SCENES, scene_path
from pbr_bridge.core import obj
from pbr_bridge.core.report import ConversionError

OBJ_FILES = sorted(os.path.relpath(p, SCENES) for p in glob.glob(os.path.join(SCENES, "**", "*.obj"), recursive=True))


def reference(path):
    """(positions, indices, face_sizes, normals, uvs) by the rules core/obj.py documents, one line
    at a time: corners (v, vt, vn) merged when equal, output vertices in (v, vt, vn) order."""
    text = open(path, "rb").read().replace(b"\\\r\n", b" ").replace(b"\\\n", b" ").decode()
    v, vt, vn, faces = [], [], [], []
    for line in text.splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            v.append([float(x) for x in w[1:4]])
        elif w[0] == "vt":
            vt.append(([float(x) for x in w[1:3]] + [0.0])[:2])
        elif w[0] == "vn":
            vn.append([float(x) for x in w[1:4]])
        elif w[0] == "f":
            face = []
            for c in w[1:]:
                p = (c.split("/") + ["", ""])[:3]
                n = (len(v), len(vt), len(vn))
                face.append(tuple((int(x) - 1 if int(x) > 0 else int(x) + n[i]) if x else -1
                                  for i, x in enumerate(p)))
            faces.append(face)
    corners = [c for f in faces for c in f]
    has_uv = bool(vt) and all(c[1] >= 0 for c in corners)
    has_n = bool(vn) and all(c[2] >= 0 for c in corners)
    sizes = [len(f) for f in faces]
    if not has_uv and not has_n:
        return np.array(v), np.array([c[0] for c in corners]), sizes, None, None
    keys = [(c[0], c[1] if has_uv else 0, c[2] if has_n else 0) for c in corners]
    order = sorted(set(keys))
    at = {k: i for i, k in enumerate(order)}
    return (np.array([v[k[0]] for k in order]), np.array([at[k] for k in keys]), sizes,
            np.array([vn[k[2]] for k in order]) if has_n else None,
            np.array([vt[k[1]] for k in order]) if has_uv else None)


def check(path):
    m = obj.read_obj(path)
    pos, idx, sizes, normals, uvs = reference(path)
    assert m.positions.dtype == np.float64 and m.indices.dtype == np.int64
    assert np.array_equal(m.positions, pos) and np.array_equal(m.indices, idx)
    assert (m.face_sizes is None) == all(s == 3 for s in sizes)
    if m.face_sizes is not None:
        assert m.face_sizes.tolist() == sizes
    for got, want in ((m.normals, normals), (m.uvs, uvs)):
        assert (got is None) == (want is None) and (got is None or np.array_equal(got, want))
    # every zero keeps its sign, as the C number parser gives it
    assert np.array_equal(np.signbit(m.positions), np.signbit(pos))


@pytest.mark.parametrize("rel", OBJ_FILES)
def test_shared_obj_files_read_as_the_reference(rel):
    check(scene_path(rel))


CASES = {
    "empty fields and negative indices": "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\n"
                                         "f 1//1 2//1 3//1\nf 2//1 4//1 3//1\nf -1//-1 -2//1 -3//1 -4//1\n",
    "uv seams, a quad and a 2-gon, continuation, indented lines, 4D v": (
        "v 0 0 0\nv 1 0 0\nv 0 1 0\n  v 1 1 0 1\nvt 0 0\nvt 1 0.5\nf 1/2 2/1 3/1 \\\n 4/2\n"
        "f 2/1 4/1 3/2\n# c\n\tf 1/1 2/1\n"),
    "CRLF, no final newline, -0": "v -0.000000 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 1 1 0\r\nf 1 2 3\r\nf 2 4 3",
    "interleaved kinds": "".join(f"v {i} 0 0\nvn 0 0 1\nvt 0 {i}\n" for i in range(300)) +
                         "".join(f"f {i}/{i}/1 {i + 1}/{i + 1}/2 {i + 2}/{i}/3\n" for i in range(1, 298)),
}


@pytest.mark.parametrize("tiny", [0, 1 << 30], ids=["numpy-lines", "regex-lines"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_edge_cases_read_as_the_reference(tmp_path, monkeypatch, name, tiny):
    monkeypatch.setattr(obj, "_TINY", tiny)     # both ways of gathering the lines of a kind
    p = tmp_path / "m.obj"
    p.write_bytes(CASES[name].encode())
    check(str(p))


def test_mixed_corner_forms_are_a_located_error(tmp_path):
    p = tmp_path / "m.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2 3\n")
    with pytest.raises(ConversionError) as e:
        obj.read_obj(str(p))
    assert "mix" in e.value.message and e.value.location.path == str(p)


FIXED = ["  0.000000 -0.000000 1.500000\n  -2.250000 0.100000 -0.000001\n",
         "  .5 -.5 -0.0\n", "\t12345678.123456 -98765432.654321\r\n",
         "  0.1 0.2 0.3\n" * 2000]
NOT_FIXED = ["  1.0 2.00\n", "  1e-3 2.0\n", "  1.5.5 2.0\n", "  1 2.0\n", "  +1.0 2.0\n", "  1-2.0 3.0\n",
             "  nan 1.0\n", "  1234567890123456.5 0.0\n"]


@pytest.mark.parametrize("text", FIXED + NOT_FIXED)
def test_fixed_point_reading_is_strtod_bit_for_bit(text):
    got = obj._fixed_point(text.encode())
    if text in NOT_FIXED:
        assert got is None
        return
    want = np.fromstring(text.encode(), dtype=np.float64, sep=" ")
    assert got is not None and got.view(np.int64).tolist() == want.view(np.int64).tolist()


def test_fixed_point_on_random_decimals():
    rng = np.random.default_rng(7)
    for d in (1, 3, 6, 9):
        x = rng.normal(scale=10.0 ** rng.integers(-3, 5), size=3000)
        text = ("  " + " ".join(f"{v:.{d}f}" for v in x) + "\n").encode()
        want = np.fromstring(text, dtype=np.float64, sep=" ")
        assert obj._fixed_point(text).view(np.int64).tolist() == want.view(np.int64).tolist()
