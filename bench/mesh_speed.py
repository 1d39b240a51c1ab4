"""Mesh-reading and Mitsuba-import speed (issue 4's speed targets): mesh readers min of 5 runs,
imports min of 100 runs interleaved with mitsuba's (one of ours, one of theirs).

    .venv/bin/python bench/mesh_speed.py            # the figures in docs/bench/README.md

1. ``.serialized``: MB/s of mesh data (the inflated payload: what the meshes hold) and of file,
   for the biggest shared ``.serialized`` files, next to zlib alone on the same streams (the
   bound of a single-stream inflate); one shape at a time and all of a file on the thread pool.
2. PLY and OBJ: MB/s of file on the biggest shared ones, and over all shared .obj files.
3. Mitsuba import (reader: file -> canonical Scene, geometry included) against ``mi.load_file``
   (mitsuba 3.9.1 scalar_rgb) on the geometry-heavy Mitsuba scenes.  Where mitsuba refuses the
   original (a plugin it lacks), both are timed on its Mitsuba 3 export, or with the $-default
   that names the missing integrator overridden.
Not a test (no timing assertion): machine load moves these figures by tens of percent.

Measured 2026-12-14 (2 shared cores; mesh data | file):
- load ~1.5: matpreview.serialized (one 0.80 MB stream dominates) zlib alone 242 | 118 MB/s,
  read_serialized 219-223 | 107-109, read_serialized_many 226 | 110; torus meshes.serialized
  zlib 290-297 | 111-114, reader 246-270 | 94-103; a synthetic 8 x 0.8 MB file: zlib 220,
  shape by shape 190, on the pool 231-245 MB/s of mesh data.  Session 1: 147 MB/s under load.
- load ~10: matpreview zlib alone 113 | 55, reader 107-109 | 52-53: the reader follows zlib
  (94-97 % of it); 200 MB/s of mesh data needs zlib itself above ~210 MB/s.
- import / mi.load_file: veach-bidir 1.06-1.85, matpreview 0.08-0.16 (mitsuba's envmap load
  dominates); geometry-light scenes, min of 5 (min of 100), load ~2: veach-mis 0.7 vs 0.3 ms,
  2.10 (0.65 vs 0.25, 2.55); mitsuba-cbox 2.3 vs 1.0, 2.34 (2.17 vs 0.89, 2.42; a third of it is
  core/obj.py reading its 8 OBJ files); cornell-box 0.6 vs 0.3, 2.13 (0.57 vs 0.22, 2.57).
  Before the reader's speed pass (commit 49b5297), min of 100 at the same load: 0.86 (3.40),
  2.34 (2.63), 0.71 (3.25).  Left: expat callbacks + tree resolution ~0.2 ms, object build
  ~0.1 ms, plugin mapping ~0.15 ms on cornell-box.
- Session 3 (load 5-6, other helpers running; interleaved min of 150 of the session's starting
  reader, the current one and mi.load_file in one process): veach-mis 0.78 -> 0.60 ms against
  0.31 (2.52 -> 1.94), mitsuba-cbox 2.42 -> 1.94 against 1.13 (2.14 -> 1.72), cornell-box
  0.70 -> 0.50 against 0.26 (2.72 -> 1.95); this script's own run: 1.92, 1.73, 1.86.  A run just
  after mi.load_file is ~15 % slower than one after ours (0.50 vs 0.43 ms on cornell-box).  From:
  one expat pass resolving includes/defaults/$ as it reads, the cyclic GC paused during a read
  (12-15 %), tuple nodes, locations made on use, flat lists instead of tree walks, positional
  dataclass calls, core/obj.py (below).  Left on cornell-box (0.43 ms alone): expat + callbacks
  ~0.09 ms (its floor with Python handlers), handler work ~0.04, object build ~0.08, plugin
  mapping ~0.14 (16 bsdfs ~4 us each: records, names, defaults), the rest ~0.08.
- core/obj.py, same Mesh (tested against a line-by-line reference on every shared .obj):
  all 48 shared files 52 -> 74 MB/s, Mesh002 (0.68 MB) 62 -> 97-102, sphere.obj (2.9 MB)
  45-55 -> 64-76, cbox's 8 tiny files ~80 -> ~60 us each.  Not 150 MB/s: numpy's text parser
  (np.fromstring, the one C number parser numpy has) reads floats at ~130 MB/s and ints at
  ~330 MB/s here, which alone bounds sphere.obj at ~190 MB/s and holds the GIL (no threads).
"""
import glob
import os
import sys
import tempfile
import time
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
import _loader  # noqa: E402

_loader.load()
from pbr_bridge.core import obj, ply, serialized as ser  # noqa: E402
from pbr_bridge.core.report import Report  # noqa: E402
from pbr_bridge.exporters.mitsuba import writer  # noqa: E402
from pbr_bridge.importers.mitsuba import reader  # noqa: E402

SHARED = os.path.join(os.path.dirname(ROOT), "shared", "scenes")
SCENES = ["veach-bidir/mitsuba3/scene.xml", "matpreview/mitsuba3/matpreview.xml",
          "matpreview/mitsuba-0.5-lajolla/matpreview.xml", "torus-mitsuba/mitsuba-0.6/scene.xml",
          "veach-mis/mitsuba3/scene.xml", "mitsuba-cbox/mitsuba3/cbox.xml", "cornell-box/mitsuba3/scene_v3.xml"]


def best(fn, k=5):
    b = float("inf")
    for _ in range(k):
        t = time.perf_counter()
        fn()
        b = min(b, time.perf_counter() - t)
    return b


def biggest(ext, n):
    files = glob.glob(os.path.join(SHARED, "**", "*." + ext), recursive=True)
    return sorted(files, key=os.path.getsize)[-n:][::-1]


def serialized_speed():
    print("## .serialized (MB/s of mesh data | of file)")
    seen = set()
    for f in biggest("serialized", 4):
        if os.path.getsize(f) in seen:          # the same file copied into several scene folders
            continue
        seen.add(os.path.getsize(f))
        n, size = ser.mesh_count(f), os.path.getsize(f)
        with open(f, "rb") as fh:
            offs = ser._dictionary(fh, f)
            data = fh.seek(0) or fh.read()
        streams = [memoryview(data)[offs[i] + 4:offs[i + 1]] for i in range(n)]
        payload = sum(len(zlib.decompress(s)) for s in streams)
        rows = (("zlib.decompress alone", best(lambda: [zlib.decompress(s) for s in streams])),
                ("read_serialized, shape by shape", best(lambda: [ser.read_serialized(f, i) for i in range(n)])),
                ("read_serialized_many (the reader's path)", best(lambda: ser.read_serialized_many(f))))
        print(f"{os.path.relpath(f, SHARED)}: {n} meshes, {size / 1e6:.2f} MB file, {payload / 1e6:.2f} MB mesh data")
        for label, t in rows:
            print(f"  {label:42s} {t * 1e3:7.2f} ms  {payload / 1e6 / t:5.0f} | {size / 1e6 / t:5.0f} MB/s")


def ply_obj_speed():
    print("## PLY / OBJ (MB/s of file)")
    for f in biggest("ply", 1):
        t = best(lambda: ply.read_ply(f))
        print(f"  {os.path.relpath(f, SHARED)}: {os.path.getsize(f) / 1e6:.1f} MB, {os.path.getsize(f) / 1e6 / t:.0f} MB/s")
    for f in biggest("obj", 3):
        t = best(lambda: obj.read_obj(f))
        print(f"  {os.path.relpath(f, SHARED)}: {os.path.getsize(f) / 1e6:.2f} MB, {os.path.getsize(f) / 1e6 / t:.0f} MB/s")
    files = sorted({os.path.realpath(f) for f in glob.glob(os.path.join(SHARED, "**", "*.obj"), recursive=True)})
    total = sum(os.path.getsize(f) for f in files)
    t = sum(best(lambda: obj.read_obj(f)) for f in files)
    print(f"  all {len(files)} shared .obj files: {total / 1e6:.1f} MB, {total / 1e6 / t:.0f} MB/s "
          f"({1e6 * t / len(files):.0f} us a file on average)")


def interleaved(ours, theirs, k):
    """min over ``k`` runs of each, one of ours then one of theirs: both measured in the same
    conditions (a run just after mitsuba's is slower than one after ours: caches, machine load)."""
    a = b = float("inf")
    for _ in range(k):
        t = time.perf_counter()
        ours()
        a = min(a, time.perf_counter() - t)
        t = time.perf_counter()
        theirs()
        b = min(b, time.perf_counter() - t)
    return a, b


def import_vs_mitsuba(k=100):
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    mi.set_log_level(mi.LogLevel.Error)
    print(f"## Mitsuba import vs mi.load_file (ms, ratio; target <= 2; interleaved, min of {k})")
    tmp = tempfile.mkdtemp()
    for s in SCENES:
        p = os.path.join(SHARED, s)
        if not os.path.exists(p):
            continue
        d = {"integrator": "path"} if s.startswith("veach-") else {}
        note = "original" + (" -D integrator=path" if d else "")
        try:
            mi.load_file(p, **d)
        except Exception:
            out = os.path.join(tmp, s.replace("/", "_"), "scene.xml")
            os.makedirs(os.path.dirname(out), exist_ok=True)
            writer.write(reader.read(p, Report(), {"defaults": d}), out, Report(), {"target": "mitsuba-3"})
            try:
                mi.load_file(out, **d)
            except Exception as e:
                print(f"  {s:48s} mitsuba refuses the original and its export: {str(e)[:80]}")
                continue
            p, note = out, "its Mitsuba 3 export (mitsuba refuses the original)"
        n = k if os.path.getsize(p) < 100_000 and "matpreview" not in s and "bidir" not in s else 5
        ours, theirs = interleaved(lambda: reader.read(p, Report(), {"defaults": d}),
                                   lambda: mi.load_file(p, **d), n)
        print(f"  {s:48s} {ours * 1e3:7.2f} vs {theirs * 1e3:7.2f} ms  {ours / theirs:5.2f}  [{note}, min of {n}]")


if __name__ == "__main__":
    print(f"load average {os.getloadavg()[0]:.2f}, {os.cpu_count()} cores")
    serialized_speed()
    ply_obj_speed()
    import_vs_mitsuba()
    print(f"load average at the end {os.getloadavg()[0]:.2f}")
