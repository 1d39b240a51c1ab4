"""PBR Bridge batch interface.

    blender -b --python cli.py -- convert IN OUT [--to FORMAT] [--report R.json] [--save-blend F.blend]
    python cli.py convert IN OUT ...            (the same, with the ``bpy`` module)
    python cli.py info IN [--json]
    python cli.py formats

Exit status: 0 success (warnings allowed), 1 bad or unconvertible input (first
stderr line ``PATH:LINE[:COL]: error: MESSAGE``), 2 usage error.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _loader  # noqa: E402

TARGETS = ("pbrt-v3", "pbrt-v4", "mitsuba-0.6", "mitsuba-3", "luxrender", "luxcore")


def _argv():
    if "--" in sys.argv:
        return sys.argv[sys.argv.index("--") + 1:]
    return sys.argv[1:]


def _parser():
    p = argparse.ArgumentParser(prog="cli.py", description="Convert physically based scenes through Blender.")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("convert", help="convert IN to OUT")
    c.add_argument("input")
    c.add_argument("output")
    c.add_argument("--to", choices=TARGETS, help="target format (default: from OUT's extension)")
    c.add_argument("--report", help="write the conversion report as JSON here")
    c.add_argument("--save-blend", help="also save the imported Blender scene")
    c.add_argument("--search-path", action="append", default=[], help="extra folder for referenced files")
    c.add_argument("--define", action="append", default=[], metavar="NAME=VALUE",
                   help="override a Mitsuba <default> value")
    c.add_argument("--option", action="append", default=[], metavar="KEY=VALUE",
                   help="writer option, e.g. mesh_format=inline, envmap_resolution=256, copy_textures=1")
    c.add_argument("--skip-missing", action="store_true",
                   help="import a scene fragment: skip shapes whose mesh file is missing, and (Mitsuba) drop "
                        "references to undefined ids and properties using undefined $names, each with a warning")
    c.add_argument("--debug", action="store_true", help="show Python tracebacks of internal errors")
    i = sub.add_parser("info", help="what a scene holds, without exporting")
    i.add_argument("input")
    i.add_argument("--json", action="store_true")
    i.add_argument("--search-path", action="append", default=[])
    i.add_argument("--skip-missing", action="store_true", help="as for convert")
    i.add_argument("--debug", action="store_true")
    sub.add_parser("formats", help="the formats and versions supported, each direction")
    return p


def _value(text: str):
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def _options(args) -> dict:
    opts = {"search_paths": [os.path.abspath(p) for p in args.search_path]}
    if getattr(args, "skip_missing", False):
        # skip_missing: the Mitsuba reader's option; skip_missing_meshes: the other readers' one
        opts["skip_missing"] = opts["skip_missing_meshes"] = True
    for kv in getattr(args, "define", []):
        name, _, value = kv.partition("=")
        opts.setdefault("defaults", {})[name] = value
    for kv in getattr(args, "option", []):
        key, sep, value = kv.partition("=")
        if not sep:
            raise SystemExit(_usage(f"--option needs KEY=VALUE, got {kv!r}"))
        opts[key] = _value(value)
    return opts


def _usage(msg):
    print(f"cli.py: error: {msg}", file=sys.stderr)
    return 2


def _write_json(path, data):
    tmp = f"{path}.tmp-{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
    os.replace(tmp, path)


def _print_table(report):
    d = report.as_dict()
    print(f"{d['source']['format']} -> {d['target']['format']}: {d['target']['path']}")
    print("  seconds: " + ", ".join(f"{k} {v:.3f}" for k, v in d["seconds"].items()))
    c = d["counts"]
    print(f"  objects {c.get('objects', 0)}, instances {c.get('instances', 0)}, triangles "
          f"{c.get('mesh_triangles', 0)}, materials {c.get('materials', {})}, lights {c.get('lights', {})}")
    for w in d["warnings"]:
        print(f"  warning [{w['code']}] {w['message']}" + (f" ({w['location']})" if "location" in w else ""))


def main(argv=None) -> int:
    try:
        args = _parser().parse_args(_argv() if argv is None else argv)
    except SystemExit as e:
        return int(e.code or 0)
    pkg = _loader.load()
    from pbr_bridge.core import formats
    from pbr_bridge.core.report import ConversionError, Report, scene_counts

    if args.command == "formats":
        for direction, table in formats.available().items():
            print(f"{direction}:")
            for name, info in table.items():
                ok = "" if info["available"] else "  (not available in this build)"
                extra = ", ".join(info.get("versions", [])) or info.get("description", "")
                ext = " ".join(info.get("extensions", [])) or info.get("extension", "")
                print(f"  {name:12s} {ext:10s} {extra}{ok}")
        return 0

    try:
        options = _options(args)
        if args.command == "info":
            from pbr_bridge.core import pipeline
            report = Report()
            scene = pipeline.read_file(args.input, report, options)
            report.counts = scene_counts(scene)
            data = report.as_dict()
            del data["target"]
            if args.json:
                print(json.dumps(data, indent=2, sort_keys=True))
            else:
                print(f"{args.input}: {data['source']['format']}")
                for k, v in data["counts"].items():
                    print(f"  {k}: {v}")
                for w in data["warnings"]:
                    print(f"  warning [{w['code']}] {w['message']}")
            return 0

        from pbr_bridge.core import pipeline
        t0 = time.perf_counter()
        report = pipeline.convert(args.input, args.output, args.to, options, args.save_blend)
        report.seconds["total"] = time.perf_counter() - t0
        if args.report:
            _write_json(args.report, report.as_dict())
        _print_table(report)
        return 0
    except ConversionError as e:
        print(str(e) if e.location else f"{args.input}: error: {e.message}", file=sys.stderr)
        return 1
    except SystemExit as e:
        return int(e.code or 0)
    except Exception as e:  # an internal fault: say where, without a traceback unless asked
        if getattr(args, "debug", False):
            raise
        print(f"{args.input}: error: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    code = main()
    sys.stdout.flush()
    # Under ``blender -b --python`` sys.exit would be swallowed; os._exit keeps the status.
    if "bpy" in sys.modules and not hasattr(sys, "ps1"):
        os._exit(code)
    sys.exit(code)
