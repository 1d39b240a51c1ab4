"""Render a scene file with one reference renderer and return linear radiance.

``render_file(path, renderer, width=None, height=None, spp=None, seed=0)`` returns an
(H, W, 3) float32 array of linear RGB radiance. Every render runs in its own process
(pyluxcore must never share a process with bpy or mitsuba: see ../shared/notes/RENDERERS.md);
the worker half of this file (``python bench/render.py --worker JSON``) does the rendering and
writes ``out.npy`` into a temporary folder that the parent reads back.

Film size and samples are overridden in the harness, never by editing the scene file:
- mitsuba: ``mi.load_file`` then ``film.size`` / ``crop_size`` through ``mi.traverse``;
  spp and seed are arguments of ``mi.render``.
- luxcore: ``film.width``/``film.height``/``batch.haltspp``/``renderengine.seed`` set on the
  loaded Properties; every ``film.outputs.*`` / ``periodicsave.*`` key is dropped so that
  nothing is written beside the scene; the folder that resolves ``scene.file`` is put on the
  file-name resolver.
- lxs: ``pyluxcore.ParseLXS`` plus the fix-ups of RENDERERS.md (they live only here).
- rs_pbrt: a temporary flattened copy of the file (Includes inlined, file names absolute, a
  ``Film`` with the resolution replaced before ``WorldBegin``, spectra as .spd files, EXR/PFM/PNG
  light maps as Radiance .hdr copies, checkerboards shifted to non-negative coordinates: see ``pbrt_text.py``), run in a temporary folder; spp through ``-s``. rs_pbrt writes only 8-bit sRGB ``pbrt.png``; it is decoded to linear and, with
  ``hdr=True`` (default), pixels that clip are recovered from a second render with Film
  ``"float scale"`` 1/64. rs_pbrt has no seed: seed k > 0 selects another sampler than the
  scene's own (see ``_RS_PBRT_SAMPLERS``), an independent noise pattern for a noise floor.
- cycles: the file is opened (.blend) or imported through ``pbr_bridge.core.pipeline.import_file``,
  then rendered by Cycles on the CPU (no denoising, no adaptive sampling) to EXR.
"""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pbrt_text  # noqa: E402
import ply_colors  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RENDERERS = ("mitsuba", "luxcore", "lxs", "rs_pbrt", "cycles")
#: rs_pbrt has no seed; seed k > 0 picks one of these that is not the scene's own sampler.
_RS_PBRT_SAMPLERS = ("halton", "sobol", "02sequence", "random")
_RS_PBRT_HDR_SCALE = 1.0 / 64.0


class RenderError(RuntimeError):
    """A renderer failed or wrote no image; the message carries the tail of its output."""


def python_executable() -> str:
    venv = os.path.join(ROOT, ".venv", "bin", "python")
    return venv if os.path.exists(venv) else sys.executable


def rs_pbrt_executable() -> str:
    exe = os.environ.get("PBR_BRIDGE_RS_PBRT") or os.path.join(ROOT, ".tools", "rs_pbrt", "bin", "rs_pbrt")
    if not os.path.exists(exe):
        found = shutil.which("rs_pbrt")
        if found:
            return found
        raise RenderError(f"rs_pbrt not found at {exe} (set PBR_BRIDGE_RS_PBRT)")
    return exe


def render_file(path, renderer, width=None, height=None, spp=None, seed=0, timeout=600,
                search_paths=None, hdr=True, threads=None) -> np.ndarray:
    """Render ``path`` with ``renderer`` in a subprocess; (H, W, 3) float32 linear radiance.

    ``width``/``height`` override the film (one alone keeps the scene's aspect ratio);
    ``spp`` the samples per pixel; ``seed`` the sampler seed. ``search_paths`` adds folders to
    the renderer's file resolver (mitsuba, luxcore). Raises ``RenderError``.
    """
    if renderer not in RENDERERS:
        raise ValueError(f"unknown renderer {renderer!r} (known: {', '.join(RENDERERS)})")
    path = os.path.abspath(path)
    if not os.path.exists(path):
        raise RenderError(f"scene file not found: {path}")
    with tempfile.TemporaryDirectory(prefix=f"pbr_bench_{renderer}_") as tmp:
        if renderer == "rs_pbrt":
            return _render_rs_pbrt(path, tmp, width, height, spp, seed, timeout, hdr, threads)
        job = dict(renderer=renderer, path=path, width=width, height=height, spp=spp, seed=seed,
                   out=os.path.join(tmp, "out.npy"), tmp=tmp, root=ROOT,
                   search_paths=[os.path.abspath(p) for p in (search_paths or [])], threads=threads)
        env = dict(os.environ)
        # bpy writes its user config under HOME; keep it in the temporary folder.
        env.setdefault("BLENDER_USER_CONFIG", os.path.join(tmp, "config"))
        if renderer == "cycles":
            env["HOME"] = tmp
            env["BLENDER_USER_CONFIG"] = os.path.join(tmp, "config")
            env["BLENDER_USER_SCRIPTS"] = os.path.join(tmp, "scripts")
        _run([python_executable(), os.path.abspath(__file__), "--worker", json.dumps(job)],
             tmp, env, timeout, renderer)
        if not os.path.exists(job["out"]):
            raise RenderError(f"{renderer} wrote no image for {path}")
        return np.load(job["out"]).astype(np.float32)


def _run(cmd, cwd, env, timeout, what):
    try:
        proc = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=timeout)
    except subprocess.TimeoutExpired:
        raise RenderError(f"{what} timed out after {timeout} s") from None
    if proc.returncode != 0:
        tail = (proc.stdout[-1500:] + "\n" + proc.stderr[-2500:]).strip()
        raise RenderError(f"{what} exited with {proc.returncode}:\n{tail}")
    return proc


_fit = pbrt_text.fit


# ----------------------------------------------------------------------------- colour
def srgb_to_linear(v: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB decode on values in [0, 1]."""
    v = np.asarray(v, dtype=np.float64)
    return np.where(v <= 0.04045, v / 12.92, ((v + 0.055) / 1.055) ** 2.4).astype(np.float32)


# ----------------------------------------------------------------------------- rs_pbrt
def pbrt_override_text(text, width, height, scale=None, sampler=None, spp=None):
    """The scene text with Film (and Sampler, with ``spp`` written in it) statements added before
    WorldBegin."""
    return pbrt_text.override_text(text, width, height, scale, sampler, spp)


def _rs_pbrt_sampler(tokens, seed):
    """rs_pbrt has no seed: seed 0 keeps the scene's sampler, seed k > 0 picks the k-th of the
    other samplers, an independent sample pattern."""
    if not seed:
        return None
    own = pbrt_text.scene_sampler(tokens)
    others = [s for s in _RS_PBRT_SAMPLERS if s and s != own]
    return others[(int(seed) - 1) % len(others)]


def _render_rs_pbrt(path, tmp, width, height, spp, seed, timeout, hdr, threads):
    scene_dir = os.path.dirname(path)
    try:
        tokens = pbrt_text.absolutize(pbrt_text.flatten(path), scene_dir)
        tokens = ply_colors.strip_colors_in_tokens(tokens, tmp)  # rs_pbrt stops on vertex colours
        tokens = pbrt_text.spectra_to_files(tokens, tmp)          # rs_pbrt reads only relative .spd
        tokens = pbrt_text.envmaps_to_hdr(tokens, tmp)            # rs_pbrt reads light maps only as .hdr
        tokens = pbrt_text.checkerboards_shifted(tokens)          # rs_pbrt: negative s, t -> one check
    except (OSError, ValueError, pbrt_text.PbrtTextError) as e:
        raise RenderError(f"rs_pbrt: cannot prepare {path}: {e}") from None
    sampler = _rs_pbrt_sampler(tokens, seed)
    exe = rs_pbrt_executable()

    def one(scale, tag):
        try:
            # spp in the Sampler statement: rs_pbrt's -s alone is ignored by a scene without
            # "pixelsamples" (pbrt_text.sampler_statement)
            toks, _ = pbrt_text.override(tokens, width, height, scale=scale, sampler=sampler, spp=spp)
        except pbrt_text.PbrtTextError as e:
            raise RenderError(f"rs_pbrt: {path}: {e}") from None
        main = os.path.join(tmp, f"_bench_{tag}_" + os.path.basename(path))
        with open(main, "w", encoding="utf-8") as f:
            f.write(pbrt_text.to_text(toks))
        png = os.path.join(tmp, "pbrt.png")  # rs_pbrt writes it in its working folder
        if os.path.exists(png):
            os.remove(png)
        # rs_pbrt sets its search directory only when given a relative file name, and panics on
        # a plymesh without one ("No search directory for plymesh"), even for an absolute name.
        cmd = [exe, "-p", os.path.basename(main)]
        if spp:
            cmd += ["-s", str(int(spp))]
        if threads:
            cmd += ["-t", str(int(threads))]
        _run(cmd, tmp, dict(os.environ), timeout, "rs_pbrt")
        if not os.path.exists(png):  # a syntax error exits 0 without an image
            raise RenderError(f"rs_pbrt wrote no image for {path}")
        from PIL import Image
        with Image.open(png) as im:
            return np.asarray(im.convert("RGB"), dtype=np.uint8)

    ldr = one(None, "a")
    img = srgb_to_linear(ldr / 255.0)
    clipped, scale, tag = ldr == 255, 1.0, 0
    # each dimmer render recovers what the previous one clipped (killeroo-simple's visible light
    # has radiance 2000: one 1/64 render left it at 64); three rounds reach 64^3 = 262144
    while hdr and clipped.any() and tag < 3:
        scale, tag = scale * _RS_PBRT_HDR_SCALE, tag + 1
        ldr = one(scale, f"b{tag}")
        dim = srgb_to_linear(ldr / 255.0) / scale
        img = np.where(clipped, np.maximum(dim, img), img).astype(np.float32)
        clipped = clipped & (ldr == 255)
    return img.astype(np.float32)


# ----------------------------------------------------------------------------- workers
def _mitsuba_path_alias(mi):
    """Bitterli's Mitsuba 3 exports name ``path_guiding_integrator`` (a plugin of his fork, not
    in Mitsuba 3.9.1): render them with ``path`` and the same depth settings."""
    def make(props):
        d = {"type": "path"}
        for k in props.keys():
            if k in ("max_depth", "rr_depth", "hide_emitters"):
                d[k] = props[k]
        return mi.load_dict(d)
    return make


_MI_SAMPLER_0X = re.compile(r'<sampler\s+type="(halton|hammersley|sobol)"\s*(/>|>(.*?)</sampler>)', re.S)
_MI_INTEGRATOR_0X = re.compile(
    r'<integrator\s+type="(bdpt|pssmlt|mlt|erpt|sppm|ppm|photonmapper|vpl|ao)"\s*(/>|>(.*?)</integrator>)', re.S)
_MI_DEPTH = re.compile(r'<integer\s+name="(maxDepth|max_depth|rrDepth|rr_depth)"\s+value="[^"]*"\s*/>')
_MI_PLY_LINEAR_COLORS = re.compile(r'<boolean\s+name="srgb"\s+value="false"\s*/>')
_MI_SAMPLE_COUNT = re.compile(r'<integer\s+name="(sampleCount|sample_count)"\s+value="[^"]*"\s*/>')


def _mitsuba_fix_text(text):
    """Mitsuba 0.x spellings that Mitsuba 3.9.1's upgrade step rejects, made loadable:
    ``<lookAt>`` (0.4/0.5) -> ``<lookat>``; the 0.x samplers halton/hammersley/sobol (absent from
    Mitsuba 3) -> ``independent`` with the same sample count (the harness sets spp and seed
    anyway, so only the sample pattern changes); the 0.x integrators Mitsuba 3 lacks (bdpt,
    pssmlt, mlt, erpt, sppm, ppm, photonmapper, vpl, ao) -> ``path`` with the same depth
    settings (a consistent estimator of the same image, converging at another rate); a 0.x PLY
    shape's ``srgb`` false (its vertex colours are linear; Mitsuba 3 has no such parameter and
    reads float colours as they are) dropped; a 0.x texture's ``uoffset``/``voffset`` divided by
    its ``uscale``/``vscale`` (0.6 maps uv' = s uv + o, src/librender/texture.cpp Texture2D::eval;
    Mitsuba 3.9.1's upgrade computes s (uv + o), measured on a gradient bitmap)."""
    text = text.replace("<lookAt", "<lookat")
    text = _mitsuba_0x_uv_offsets(text)
    text = _MI_PLY_LINEAR_COLORS.sub("", text)

    def sampler(m):
        count = _MI_SAMPLE_COUNT.search(m.group(3) or "")
        return '<sampler type="independent">' + (count.group(0) if count else "") + "</sampler>"
    text = _MI_SAMPLER_0X.sub(sampler, text)

    def integrator(m):
        keep = "".join(k.group(0) for k in _MI_DEPTH.finditer(m.group(3) or ""))
        return '<integrator type="path">' + keep + "</integrator>"
    return _MI_INTEGRATOR_0X.sub(integrator, text)


_MI_VERSION_0X = re.compile(r'<scene\s[^>]*version="0\.')
_MI_TEXTURE_UV = re.compile(r'<(float)\s+name="([uv])(offset|scale)"\s+value="([^"]*)"\s*/>')


def _mitsuba_0x_uv_offsets(text):
    """Each texture's offsets over its own scales (the floats of one element: a texture's
    children up to its next ``<texture`` or ``</texture>``)."""
    if not _MI_VERSION_0X.search(text) or 'offset"' not in text:
        return text
    parts = re.split(r'(<texture\b|</texture>)', text)
    for i, part in enumerate(parts):
        found = {(m.group(2), m.group(3)): m.group(4) for m in _MI_TEXTURE_UV.finditer(part)}
        if not any(k[1] == "offset" for k in found):
            continue

        def fix(m):
            axis, what = m.group(2), m.group(3)
            if what != "offset":
                return m.group(0)
            try:
                o, sc = float(m.group(4)), float(found.get((axis, "scale"), "1"))
            except ValueError:
                return m.group(0)
            return m.group(0) if sc == 0 else f'<float name="{axis}offset" value="{o / sc!r}"/>'
        parts[i] = _MI_TEXTURE_UV.sub(fix, part)
    return "".join(parts)


def _mitsuba_fixed_copy(path, tmp, resolver):
    """The file to load: ``path`` itself, or a fixed copy in ``tmp`` (see ``_mitsuba_fix_text``)
    with the scene's folder first on the resolver so that its relative paths still resolve."""
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    fixed_text = _mitsuba_fix_text(text)
    if fixed_text == text:
        return path
    resolver.prepend(os.path.dirname(path))
    fixed = os.path.join(tmp, "_bench_" + os.path.basename(path))
    with open(fixed, "w", encoding="utf-8") as f:
        f.write(fixed_text)
    return fixed


def _work_mitsuba(job):
    import mitsuba as mi
    mi.set_variant("scalar_rgb")
    resolver = mi.file_resolver() if hasattr(mi, "file_resolver") else mi.Thread.thread().file_resolver()
    for p in job["search_paths"]:
        resolver.append(p)
    mi.register_integrator("path_guiding_integrator", _mitsuba_path_alias(mi))
    scene = mi.load_file(_mitsuba_fixed_copy(job["path"], job["tmp"], resolver))
    sensor = scene.sensors()[0]
    film = sensor.film()
    w, h = _fit(film.size(), job["width"], job["height"])
    if (w, h) != tuple(film.size()) or tuple(film.crop_size()) != tuple(film.size()):
        params = mi.traverse(scene)
        key = next(k for k in params.keys() if k.endswith("film.size"))
        pre = key[: -len("size")]
        params[pre + "size"] = mi.ScalarVector2u(w, h)
        params[pre + "crop_size"] = mi.ScalarVector2u(w, h)
        params[pre + "crop_offset"] = mi.ScalarPoint2u(0, 0)
        params.update()
    kw = dict(seed=int(job["seed"]))
    if job["spp"]:
        kw["spp"] = int(job["spp"])
    img = np.array(mi.render(scene, sensor=sensor, **kw), dtype=np.float32)
    return img[..., :3]


def _luxcore_init():
    import atexit
    import pyluxcore
    pyluxcore.Init(lambda msg: None)
    atexit.register(pyluxcore.SetLogHandler, None)
    pyluxcore.SetLogHandler(None)
    return pyluxcore


def _luxcore_render_config(pyluxcore, cfg, scene, job):
    """Set film size, halt spp, seed on ``cfg``; render PATHCPU; return linear RGB."""
    for key in list(cfg.GetAllNames()):
        if key.startswith(("film.outputs.", "periodicsave.", "batch.", "film.imagepipeline")) \
                or key == "renderengine.type":
            cfg.Delete(key)
    size0 = (cfg.Get("film.width", [640]).GetInt(), cfg.Get("film.height", [480]).GetInt())
    w, h = _fit(size0, job["width"], job["height"])
    P = pyluxcore.Property
    cfg.Set(P("film.width", [w]))
    cfg.Set(P("film.height", [h]))
    cfg.Set(P("renderengine.type", ["PATHCPU"]))
    if not cfg.IsDefined("sampler.type"):  # the scene's own sampler otherwise (seeded below)
        cfg.Set(P("sampler.type", ["SOBOL"]))
    cfg.Set(P("renderengine.seed", [int(job["seed"]) + 1]))  # LuxCore seeds start at 1
    cfg.Set(P("batch.haltspp", [int(job["spp"] or 64)]))
    cfg.Set(P("film.outputs.0.type", ["RGB"]))
    cfg.Set(P("film.outputs.0.filename", ["out.exr"]))
    cfg.Set(P("film.imagepipeline.0.type", ["TONEMAP_LINEAR"]))
    cfg.Set(P("film.imagepipeline.0.scale", [1.0]))
    if job.get("threads"):
        cfg.Set(P("native.threads.count", [int(job["threads"])]))
    config = pyluxcore.RenderConfig(cfg, scene) if scene is not None else pyluxcore.RenderConfig(cfg)
    session = pyluxcore.RenderSession(config)
    import time
    session.Start()
    while not session.HasDone():
        time.sleep(0.001)   # a halt is seen at the next poll: poll often so few samples overshoot
        session.UpdateStats()
    session.Stop()
    film = session.GetFilm()
    buf = np.zeros((h, w, 3), dtype=np.float32)
    film.GetOutputFloat(pyluxcore.FilmOutputType.RGB, buf)
    # LuxCore film rows run bottom to top.
    return np.ascontiguousarray(buf[::-1])


def _luxcore_base_dir(path, scene_file):
    """The folder from which ``scene.file`` resolves: the .cfg's folder or an ancestor."""
    d = os.path.dirname(path)
    while True:
        if os.path.exists(os.path.join(d, scene_file)):
            return d
        parent = os.path.dirname(d)
        if parent == d:
            return os.path.dirname(path)
        d = parent


def _work_luxcore(job):
    pyluxcore = _luxcore_init()
    path = job["path"]
    props = pyluxcore.Properties(path)
    if path.lower().endswith(".scn"):
        raise RenderError("render the .cfg that names the .scn, not the .scn itself")
    scene_file = props.Get("scene.file", [""]).GetString()
    base = _luxcore_base_dir(path, scene_file) if scene_file else os.path.dirname(path)
    # LuxCore scenes name files relative to the LuxCore working folder, which is not always the
    # folder that resolves scene.file (twosided.cfg names "twosided.scn" but "scenes/bump/map2.png"):
    # the .cfg's folder and three of its ancestors go on the resolver too.
    up = [os.path.dirname(path)]
    for _ in range(3):
        up.append(os.path.dirname(up[-1]))
    for p in [base] + job["search_paths"] + up:
        pyluxcore.AddFileNameResolverPath(p)
    os.chdir(base)  # relative paths inside .scn files are relative to the LuxCore working folder
    return _luxcore_render_config(pyluxcore, props, None, job)


def _work_lxs(job):
    from lxs_fixups import parse_lxs_fixed  # the ParseLXS fix-ups, next to this file
    pyluxcore = _luxcore_init()
    os.chdir(os.path.dirname(job["path"]))  # LuxRender resolves Include and mesh paths from here
    cfg, scene = parse_lxs_fixed(pyluxcore, job["path"])
    return _luxcore_render_config(pyluxcore, cfg, scene, job)


def _work_cycles(job):
    sys.path.insert(0, job["root"])
    import bpy
    path = job["path"]
    if path.lower().endswith(".blend"):
        bpy.ops.wm.open_mainfile(filepath=path)
    else:
        import _loader
        _loader.load()
        from pbr_bridge.core import pipeline  # written by the lead
        bpy.ops.wm.read_factory_settings(use_empty=True)
        try:
            from pbr_bridge import blender_register
            blender_register.ensure_registered()
        except ImportError:
            pass
        pipeline.import_file(path)
    scene = bpy.context.scene
    r = scene.render
    w, h = _fit((r.resolution_x, r.resolution_y), job["width"], job["height"])
    r.resolution_x, r.resolution_y, r.resolution_percentage = w, h, 100
    r.engine = "CYCLES"
    cyc = scene.cycles
    cyc.device = "CPU"
    if job["spp"]:
        cyc.samples = int(job["spp"])
    cyc.seed = int(job["seed"])
    cyc.use_adaptive_sampling = False
    cyc.use_denoising = False
    if job.get("threads"):
        r.threads_mode, r.threads = "FIXED", int(job["threads"])
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_depth = "32"
    r.image_settings.color_mode = "RGB"
    r.use_compositing = False
    r.use_sequencer = False
    exr = os.path.join(job["tmp"], "cycles.exr")
    r.filepath = exr
    bpy.ops.render.render(write_still=True)
    import OpenEXR
    with OpenEXR.File(exr) as f:
        ch = f.channels()
        img = ch["RGB"].pixels if "RGB" in ch else np.stack(
            [ch[c].pixels for c in ("R", "G", "B")], axis=-1)
    return np.asarray(img, dtype=np.float32)[..., :3]


_WORKERS = {"mitsuba": _work_mitsuba, "luxcore": _work_luxcore, "lxs": _work_lxs,
            "cycles": _work_cycles}


def _worker_main(arg):
    job = json.loads(arg)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    img = _WORKERS[job["renderer"]](job)
    img = np.nan_to_num(np.asarray(img, dtype=np.float32), nan=0.0, posinf=0.0, neginf=0.0)
    np.save(job["out"], img)


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--worker":
        _worker_main(sys.argv[2])
    else:
        import argparse
        ap = argparse.ArgumentParser(description="render a scene file to a linear EXR/NPY")
        ap.add_argument("path")
        ap.add_argument("renderer", choices=RENDERERS)
        ap.add_argument("out", help=".npy or .exr")
        ap.add_argument("--width", type=int)
        ap.add_argument("--height", type=int)
        ap.add_argument("--spp", type=int)
        ap.add_argument("--seed", type=int, default=0)
        a = ap.parse_args()
        im = render_file(a.path, a.renderer, a.width, a.height, a.spp, a.seed)
        if a.out.endswith(".npy"):
            np.save(a.out, im)
        else:
            import OpenEXR
            OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                         {"RGB": im}).write(a.out)
        print(f"{a.out}: {im.shape[1]}x{im.shape[0]} mean {im.mean(axis=(0, 1))}")
