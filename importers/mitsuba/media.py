"""Mitsuba media -> canonical :class:`Medium`.

Facts (Mitsuba 0.6 docs ch. 8.5; Mitsuba 3 docs "Media"): ``homogeneous``
takes ``sigma_a``/``sigma_s`` (0.x) or ``sigma_t``/``albedo`` (0.x and 3,
defaults 1 and 0.75 in 3), a ``scale`` and a nested ``phase`` (``isotropic``,
``hg`` with ``g``, ``rayleigh``); ``heterogeneous`` (0.x: ``density`` /
``albedo`` volumes, ``gridvolume`` .vol files) is kept by reference.
"""
from __future__ import annotations

import os

import numpy as np

from ...core.report import ConversionError
from ...core.scene import Location, Medium
from . import bsdfs


def _phase(obj, ctx, params):
    ph = obj.child("phase")
    if ph is None:
        return
    if ph.type == "hg":
        params["g"] = float(ph.value("g", 0.0))
    elif ph.type == "rayleigh":
        params["phase"] = "rayleigh"
    elif ph.type != "isotropic":
        ctx.warn("unsupported-plugin", f"phase function {ph.type!r} read as isotropic", ph.loc)


def read_vol(path: str, header_only: bool = False):
    """Mitsuba's ``.vol`` grid (Mitsuba 0.6 docs, "gridvolume"): ``b"VOL"``, version byte 3,
    int32 encoding (1 = float32), int32 x/y/z resolution, int32 channels, six float32 bounds
    (min xyz, max xyz), then x-fastest float32 data.  Returns ``(header, data)`` with data
    shaped (z, y, x, channels), or None when ``header_only``."""
    with open(path, "rb") as f:
        head = f.read(48)
        if len(head) < 48 or head[:3] != b"VOL" or head[3] != 3:
            raise ConversionError("not a Mitsuba .vol file (version 3)", Location(path))
        enc, nx, ny, nz, ch = np.frombuffer(head, "<i4", 5, 4)
        bounds = np.frombuffer(head, "<f4", 6, 24).astype(float)
        header = {"resolution": (int(nx), int(ny), int(nz)), "channels": int(ch),
                  "bounds": tuple(float(b) for b in bounds)}
        if enc != 1:
            raise ConversionError(f".vol encoding {int(enc)} is not float32", Location(path))
        if header_only:
            return header, None
        data = np.frombuffer(f.read(), "<f4", int(nx) * int(ny) * int(nz) * int(ch))
    return header, data.reshape(int(nz), int(ny), int(nx), int(ch))


def _grid_file(vol, ctx):
    if vol is None:
        return None
    vol.used.update(vol.props)          # kept by reference: the source record carries it all
    if vol.tag == "volume" and vol.type == "gridvolume":
        path = ctx.file(vol)
        if not os.path.exists(path):
            ctx.warn("missing-file", f"grid volume {vol.value('filename')!r} not found", vol.loc)
        return path
    if vol.tag == "volume" and vol.type == "constvolume":
        return vol.value("value")
    return None


def convert(obj, ctx) -> str:
    key = id(obj)
    if key in ctx.medium_names:
        return ctx.medium_names[key]
    name = ctx.unique_name(ctx.scene.media, obj.id or obj.type or "medium")
    ctx.medium_names[key] = name
    params: dict = {}
    t = obj.type
    volumes = {k: obj.named(k) for k in ("sigma_a", "sigma_s", "sigma_t", "albedo")}
    volumes = {k: v for k, v in volumes.items() if v is not None and v.tag == "volume"}
    obj.has("sample_emitters")
    obj.has("has_spectral_extinction")
    if t == "homogeneous" and volumes:
        kind = "grid"          # a volume-valued coefficient: kept by reference
        for k, v in volumes.items():
            params[k] = _grid_file(v, ctx)
        for k in ("sigma_t", "albedo", "sigma_a", "sigma_s"):
            if k not in volumes and bsdfs.value(obj, k, ctx) is not None:
                params[k] = bsdfs.value(obj, k, ctx)
        if obj.has("scale"):
            params["scale"] = obj.value("scale")
    elif t == "homogeneous":
        kind = "homogeneous"
        sa, ss = bsdfs.value(obj, "sigma_a", ctx), bsdfs.value(obj, "sigma_s", ctx)
        st, al = bsdfs.value(obj, "sigma_t", ctx), bsdfs.value(obj, "albedo", ctx)
        if obj.has("material") and sa is None and ss is None and st is None and al is None:
            pass                        # a named 0.x medium preset: kept by name (no data here)
        elif sa is not None or ss is not None:
            params["sigma_a"] = 1.0 if sa is None else sa
            params["sigma_s"] = 1.0 if ss is None else ss
        else:
            st = 1.0 if st is None else st
            al = 0.75 if al is None else al
            if isinstance(st, (float, tuple)) and isinstance(al, (float, tuple)):
                s_t, a = np.asarray(st, float), np.asarray(al, float)
                sig_s = s_t * a
                sig_a = s_t - sig_s
                params["sigma_s"] = float(sig_s) if sig_s.ndim == 0 else tuple(float(x) for x in sig_s)
                params["sigma_a"] = float(sig_a) if sig_a.ndim == 0 else tuple(float(x) for x in sig_a)
            else:
                params["sigma_t"], params["albedo"] = st, al
                ctx.warn("approximated-material", "homogeneous medium with textured albedo kept as given",
                         obj.loc)
        if obj.has("material"):
            params["preset"] = obj.value("material")
            ctx.warn("approximated-material", f"medium preset {obj.value('material')!r} kept by name only "
                     "(its coefficients are not tabulated here)", obj.loc)
        if obj.has("scale"):
            params["scale"] = obj.value("scale")
    elif t == "heterogeneous":
        kind = "grid"
        for k in ("density", "sigma_t", "albedo"):
            v = _grid_file(obj.named(k), ctx)
            if v is not None:
                params[k] = v
        if obj.has("scale"):
            params["scale"] = obj.value("scale")
    else:
        obj.passthrough = True
        kind = "passthrough"
        ctx.warn("unsupported-plugin", f"medium type {t!r} kept as a pass-through record", obj.loc)
    _phase(obj, ctx, params)
    ctx.scene.media[name] = Medium(name, kind, params, obj.record())
    return name
