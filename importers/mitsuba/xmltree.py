"""Mitsuba XML: parsing with locations, ``<include>``, ``<default>``, ``$name``, ``<path>``, ``<alias>``.

Syntax facts (Mitsuba 0.6 documentation ch. 6 "Scene file format"; Mitsuba 3
docs "Scene XML file format"): the root is ``<scene version="X.Y.Z">``;
objects are ``scene shape bsdf emitter sensor film rfilter sampler integrator
texture medium phase volume spectrum``-like tags with ``type=`` and optional
``id=``; properties are ``integer float boolean string rgb srgb spectrum
blackbody point vector transform`` with ``name=``; ``<ref id=...>`` stands for
an object with that id; ``<default name value>`` defines ``$name`` unless the
caller already did (command-line ``-D``); ``<include filename>`` inlines
another file's children (relative to the including file, then the search
path); ``<path value>`` adds a search-path folder; ``<alias id as>`` gives an
object a second id.  Versions before 2.0 name properties in camelCase
(``toWorld``, ``intIOR``); Mitsuba 2/3 converts them with the rule
"lower-case letter followed by upper-case letter gets an underscore, then
lower-case everything" (``upgrade_tree`` in Mitsuba 3's parser), which is
the rule applied here, once, at parse time.
"""
from __future__ import annotations

import os
import re
import xml.parsers.expat

from ...core.report import ConversionError
from ...core.scene import Location

OBJECT_TAGS = {"scene", "shape", "bsdf", "emitter", "sensor", "film", "rfilter", "sampler", "integrator",
               "texture", "medium", "phase", "volume", "spectrum_object"}
PROPERTY_TAGS = {"integer", "float", "boolean", "string", "rgb", "srgb", "spectrum", "blackbody",
                 "point", "vector", "transform", "color"}

_DIRECTIVES = {"default", "path", "alias", "include"}     # resolved while reading, never kept
_CAMEL = re.compile(r"([a-z0-9])([A-Z])")
_SUBST = re.compile(r"\$([A-Za-z_][A-Za-z0-9_]*)")


def snake_case(name: str) -> str:
    """0.x camelCase property name -> Mitsuba 3 snake_case (``intIOR`` -> ``int_ior``)."""
    return _CAMEL.sub(r"\1_\2", name).lower()


def parse_version(text: str) -> tuple:
    try:
        parts = tuple(int(p) for p in text.strip().split("."))
    except ValueError:
        return ()
    return parts + (0,) * (3 - len(parts))


def format_name(version: tuple) -> str:
    """A version tuple -> the canonical source format name."""
    if not version or version[0] >= 2:
        return "mitsuba-3"
    if version[0] == 0 and version[1] <= 4:
        return "mitsuba-0.4"
    return f"mitsuba-0.{min(version[1], 6)}"


class Source:
    """What the elements of one parsed file share."""
    __slots__ = ("path", "version", "base_dir")

    def __init__(self, path: str, version: tuple = (3, 0, 0)):
        self.path, self.version, self.base_dir = path, version, os.path.dirname(path)


#: A resolved element is a plain tuple ``(tag, attrs, source, line, column, children)``: made by
#: the thousand while expat reads, a tuple costs a sixth of a class instance.  Its Location is
#: made on use (:func:`loc_of`): objects keep theirs, a property needs one only for an error.
TAG, ATTRS, SOURCE, LINE, COLUMN, CHILDREN = range(6)


def loc_of(node) -> Location:
    return Location(node[SOURCE].path, node[LINE], node[COLUMN])


def _read(path: str) -> bytes:
    try:
        with open(path, "rb") as f:
            return f.read()
    except OSError as e:
        raise ConversionError(f"cannot read Mitsuba scene: {e.strerror}", Location(path))


def _syntax_error(e, path: str) -> ConversionError:
    return ConversionError(f"XML syntax error: {xml.parsers.expat.ErrorString(e.code)}",
                           Location(path, e.lineno, e.offset + 1))


class Resolver:
    """Reads a scene file and its includes into one tree of substituted, normalised nodes."""

    def __init__(self, report, options: dict):
        self.report = report
        self.params = {str(k): str(v) for k, v in (options.get("defaults") or {}).items()}
        self.search_paths = [os.path.abspath(p) for p in (options.get("search_paths") or [])]
        self.aliases: dict = {}
        self.stack: list = []
        self.files: list = []
        self._found: dict = {}       # (filename, base_dir, len(search_paths)) -> path found
        self._real: dict = {}        # path -> realpath
        self._abs: dict = {}         # as _found, absolute
        self._exists: dict = {}      # path -> os.path.exists
        self.skip_missing = bool(options.get("skip_missing"))

    def find(self, filename: str, base_dir: str) -> str:
        """A file name resolved as Mitsuba does: absolute, the scene's folder, then search paths.
        Cached: a mesh's file is looked up by the shape, its record and the prefetch, and each
        look-up costs a stat per folder tried (the key holds the search path count, which only grows)."""
        key = (filename, base_dir, len(self.search_paths))
        found = self._found.get(key)
        if found is None:
            found = self._found[key] = self._find(filename, base_dir)
        return found

    def find_abs(self, filename: str, base_dir: str) -> str:
        """``os.path.abspath(find(...))``, cached (asked by a shape, its mesh and its record)."""
        key = (filename, base_dir, len(self.search_paths))
        found = self._abs.get(key)
        if found is None:
            found = self._abs[key] = os.path.abspath(self.find(filename, base_dir))
        return found

    def exists(self, path: str) -> bool:
        """``os.path.exists``, cached: files do not come or go during one read."""
        e = self._exists.get(path)
        if e is None:
            e = self._exists[path] = os.path.exists(path)
        return e

    def realpath(self, path: str) -> str:
        """``os.path.realpath``, cached for the files of one read (a mesh key asks it per shape)."""
        real = self._real.get(path)
        if real is None:
            real = self._real[path] = os.path.realpath(path)
        return real

    def _find(self, filename: str, base_dir: str) -> str:
        if not filename:
            return filename
        f = filename.replace("\\", "/") if not os.path.exists(filename) else filename
        if os.path.isabs(f):
            return f
        for d in [base_dir] + self.search_paths[::-1]:
            p = os.path.join(d, f)
            if os.path.exists(p):
                return os.path.normpath(p)
        return os.path.normpath(os.path.join(base_dir, f))

    def load(self, path: str) -> tuple:
        """The scene file as one tree, resolved while expat reads it (one pass, no second walk
        over a raw tree): defaults, ``$name``, ``<path>``, ``<alias>`` and includes are applied
        in document order, as the resolution of a whole raw tree did."""
        path = os.path.abspath(path)
        self.stack.append(path)           # (real paths compared only when an include is met)
        self.files.append(path)
        root = self._stream(path, None)
        self.stack.pop()
        return root

    def _stream(self, path: str, into: tuple | None) -> tuple | None:
        """Parse ``path``; the main file (``into`` None) gives its resolved ``<scene>`` node, an
        included one puts its elements into ``into`` (the including element's parent)."""
        data = _read(path)
        parser = xml.parsers.expat.ParserCreate()
        src = Source(path)
        base_dir = src.base_dir
        stack: list = []           # open elements: a kept node, or None for a dropped subtree
        push, pop = stack.append, stack.pop
        out: list = []
        version = (3, 0, 0)
        params, subst, aliases = self.params, self._subst, self.aliases
        dollars = b"$" in data or b"&#" in data     # (memchr: most files substitute nothing)

        def start(tag, attrs):     # expat hands a fresh attribute dict per element: kept, not copied
            nonlocal version
            line, column = parser.CurrentLineNumber, parser.CurrentColumnNumber + 1
            if not stack:
                loc = Location(path, line, column)
                version = parse_version(attrs.get("version", ""))
                if into is None:
                    if tag != "scene":
                        raise ConversionError(f"the root element is <{tag}>, expected <scene>", loc)
                    if not version:
                        raise ConversionError("the <scene> has no valid version attribute", loc)
                    self.search_paths.append(base_dir)
                    src.version = version
                    node = ("scene", dict(attrs), src, line, column, [])
                    out.append(node)
                    push(node)
                    return
                src.version = version = version or (3, 0, 0)
                if tag == "scene":
                    push(into)      # its children go where the <include> stood
                    return
                parent = into       # any other root element stands itself for the include
            else:
                parent = stack[-1]
                if parent is None:
                    push(None)
                    return
            if dollars:
                for v in attrs.values():
                    if "$" in v:
                        if not subst(attrs, tag, Location(path, line, column), stack):
                            push(None)
                            return
                        break
            if tag in _DIRECTIVES:
                loc = Location(path, line, column)
                if tag == "default":
                    if "name" not in attrs or "value" not in attrs:
                        raise ConversionError("<default> needs name and value", loc)
                    params.setdefault(attrs["name"], attrs["value"])
                elif tag == "path":
                    self.search_paths.append(os.path.normpath(os.path.join(base_dir, attrs.get("value", ""))))
                elif tag == "alias":
                    aliases[attrs.get("as", "")] = attrs.get("id", "")
                else:
                    self._include(attrs, loc, base_dir, parent)
                push(None)
                return
            if tag == "lookAt":
                tag = "lookat"
            if version[0] < 2 and "name" in attrs:
                attrs["name"] = snake_case(attrs["name"])
            node = (tag, attrs, src, line, column, [])
            parent[5].append(node)
            push(node)

        def end(tag):
            pop()

        parser.StartElementHandler = start
        parser.EndElementHandler = end
        try:
            parser.Parse(data, True)
        except xml.parsers.expat.ExpatError as e:
            raise _syntax_error(e, path)
        if into is None and not out:
            raise ConversionError("empty XML document", Location(path, 1, 1))
        return out[0] if out else None

    def _subst(self, attrs: dict, tag: str, loc: Location, stack: list) -> bool:
        """``$name`` substituted in the attributes, in place (the dict is this element's own).
        An undefined name is a located error; with ``skip_missing`` the property (or object)
        holding it is left out with a warning, and False is returned."""
        params = self.params
        missing = []

        def rep(m):
            name = m.group(1)
            if name not in params:
                if not self.skip_missing:
                    raise ConversionError(f"undefined parameter ${name} (no <default> and not given)", loc)
                missing.append(name)
                return m.group(0)
            return params[name]

        for k, v in attrs.items():
            if "$" in v:
                attrs[k] = _SUBST.sub(rep, v)
                if missing:
                    self._drop_undefined(missing[0], tag, attrs, loc, stack)
                    return False
        return True

    def _drop_undefined(self, name: str, tag: str, attrs: dict, loc: Location, stack: list) -> None:
        """Leave out the element using an undefined ``$name``, or the property it is part of
        (a ``<rotate>`` of a ``<transform>``, a ``<float>`` of a ``<spectrum>``)."""
        j = len(stack)
        while j > 1 and stack[j - 1] is not None and stack[j - 1][TAG] in PROPERTY_TAGS:
            j -= 1
        if j < len(stack):
            dropped = stack[j]
            stack[j - 1][CHILDREN].pop()        # the open property is its parent's last child
            for i in range(j, len(stack)):
                stack[i] = None
            tag, attrs = dropped[TAG], dropped[ATTRS]
        what = f"<{tag} name={attrs['name']!r}>" if "name" in attrs else \
            f"<{tag} type={attrs.get('type', '')!r}>"
        verb = "dropped" if tag in OBJECT_TAGS else "left unset"
        self.report.warn("missing-definition", f"undefined parameter ${name} (no <default> and not given): "
                         f"{what} {verb} (skip_missing; the file looks like a fragment meant to be "
                         "included by a scene that defines it)", loc)

    def _include(self, attrs: dict, loc: Location, base_dir: str, parent: tuple) -> None:
        fn = attrs.get("filename")
        if not fn:
            raise ConversionError("<include> without filename", loc)
        path = self.find(fn, base_dir)
        if not os.path.exists(path):
            raise ConversionError(f"included file {fn!r} not found", loc)
        real = self.realpath(path)
        if real in [self.realpath(p) for p in self.stack]:
            raise ConversionError(f"include cycle: {fn!r} includes itself", loc)
        self.stack.append(real)
        self.files.append(path)
        self._stream(path, parent)
        self.stack.pop()
