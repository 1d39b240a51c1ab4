"""Mitsuba objects: a resolved XML node with typed properties and nested objects.

Every object keeps enough to rebuild its untouched :class:`SourceRecord`
(``record()``): the tag, the plugin type, the typed properties and the
nested objects (as ``Param("object", SourceRecord)``, references by id as
``Param("ref", id)``).
"""
from __future__ import annotations

from ...core.report import ConversionError
from ...core.scene import Param, SourceRecord
from . import values
from .xmltree import ATTRS, CHILDREN, OBJECT_TAGS, PROPERTY_TAGS, SOURCE, TAG, format_name, loc_of


class Obj:
    _shared = False          # True once a <ref> points at this object
    resolver = None          # set by build(): resolves file names for record()
    _record = None           # the source record, made once
    passthrough = False      # kept as a record only: its parameters are not "ignored"
    refs = ()                # (name, id, loc) before resolution: a list once a <ref> is met

    def __init__(self, tag, type_, id_, name, loc, version, base_dir):
        self.tag, self.type, self.id, self.name = tag, type_, id_, name
        self.props: dict = {}        # name -> Param
        self.nested: list = []       # (name or "", Obj), references resolved
        self.loc, self.version, self.base_dir = loc, version, base_dir
        self.used: set = set()

    def has(self, key) -> bool:
        self.used.add(key)
        return key in self.props

    def value(self, key, default=None):
        self.used.add(key)
        p = self.props.get(key)
        return default if p is None else p.value

    def unused(self) -> list:
        """Properties no mapping looked at (warned as ignored parameters)."""
        return [k for k in self.props if k not in self.used]

    def child(self, tag: str, name: str | None = None):
        """The first nested object with ``tag`` (and ``name`` when given)."""
        for n, o in self.nested:
            if o.tag == tag and (name is None or n == name):
                return o
        return None

    def children(self, tag: str):
        return [o for _, o in self.nested if o.tag == tag]

    def named(self, name: str):
        """A nested object given for property ``name`` (``<texture name="reflectance">`` or ref)."""
        for n, o in self.nested:
            if n == name:
                return o
        return None

    def walk(self) -> list:
        """This object and its nested ones (pass-throughs not entered), depth first in document
        order; built with a stack, as nested generators cost a frame per level per object."""
        out, stack = [], [self]
        while stack:
            o = stack.pop()
            out.append(o)
            stack.extend(sub for _, sub in reversed(o.nested) if not sub.passthrough)
        return out

    @staticmethod
    def walk_all(tops) -> list:
        """Every object under ``tops`` once (pass-throughs not entered), in the order the walks of
        each top one after another first meet them.  A shared object's subtree is entered once:
        it was met whole the first time, so skipping it changes nothing but the work."""
        out, seen = [], set()
        stack = [o for o in reversed(tops) if not o.passthrough]
        pop, push, add, keep = stack.pop, stack.append, seen.add, out.append
        while stack:
            o = pop()
            i = id(o)
            if i in seen:
                continue
            add(i)
            keep(o)
            nested = o.nested
            for j in range(len(nested) - 1, -1, -1):      # most objects have none
                sub = nested[j][1]
                if not sub.passthrough:
                    push(sub)
        return out

    def record(self) -> SourceRecord:
        """The untouched source record; only ``filename`` is resolved to the absolute path of
        the file found (so that a pass-through written elsewhere still finds it)."""
        if self._record is None:
            params = dict(self.props)
            fn = params.get("filename")
            if fn is not None and fn.type == "string" and self.resolver is not None:
                path = self.resolver.find_abs(fn.value, self.base_dir)
                if self.resolver.exists(path):
                    params["filename"] = Param("string", path)
            for i, (n, o) in enumerate(self.nested):
                key = n or f"_{i}_{o.tag}"
                params[key] = Param("ref", o.id) if getattr(o, "_shared", False) and o.id else \
                    Param("object", o.record())
            # positional: a dataclass called with keywords costs three times as much, per object
            self._record = SourceRecord(format_name(self.version), self.tag, self.type, params, self.loc)
        return self._record


class Built:
    """What :func:`build` met on the way, so that no later pass walks the tree to find it."""

    def __init__(self):
        self.ids: dict = {}          # id -> Obj
        self.with_refs: list = []    # objects holding <ref> placeholders, in document order
        self.serialized: list = []   # serialized shapes (read ahead on a thread pool)
        self.all: list = []          # every object built


def build(node: tuple, resolver, report, built: Built) -> Obj:
    """A resolved object node -> :class:`Obj` (refs collected, resolved by :func:`resolve_refs`)."""
    src = node[SOURCE]
    base_dir = src.base_dir
    a = node[ATTRS]
    obj = Obj(node[TAG], a.get("type", ""), a.get("id", ""), a.get("name", ""), loc_of(node), src.version, base_dir)
    obj.resolver = resolver
    built.all.append(obj)
    if obj.tag == "shape" and obj.type == "serialized":
        built.serialized.append(obj)

    def find(fn):
        return resolver.find(fn, base_dir)

    props, nested = obj.props, obj.nested
    for c in node[CHILDREN]:
        tag, attrs = c[TAG], c[ATTRS]
        # a <spectrum> with a plugin type (other than blackbody) is an object, not a property
        if tag in PROPERTY_TAGS and not (tag == "spectrum" and attrs.get("type")
                                         and attrs.get("type") != "blackbody"):
            name = attrs.get("name")
            if name is None:
                raise ConversionError(f"<{tag}> property without a name", loc_of(c))
            props[name] = values.parse_property(c, find, report)
        elif tag == "ref":
            if "id" not in attrs:
                raise ConversionError("<ref> without id", loc_of(c))
            if not obj.refs:
                built.with_refs.append(obj)
                obj.refs = []
            obj.refs.append((attrs.get("name", ""), attrs.get("id"), loc_of(c)))
            nested.append((attrs.get("name", ""), None))
        elif tag in OBJECT_TAGS or tag == "spectrum":
            nested.append((attrs.get("name", ""), build(c, resolver, report, built)))
        else:
            raise ConversionError(f"unknown element <{tag}> inside <{node[TAG]}>", loc_of(c))
    if obj.id:
        built.ids[obj.id] = obj
    return obj


def resolve_refs(built: Built, aliases: dict, skip_report=None) -> None:
    """Replace every reference placeholder by the object it names (ids may come later in the file).
    An unknown id is a located error; given ``skip_report`` (option ``skip_missing``) it is
    dropped from its parent with a warning there (a shape then has no BSDF, as in Mitsuba)."""
    ids = built.ids
    for obj in built.with_refs:
        refs = iter(obj.refs)
        out = []
        for n, o in obj.nested:
            if o is None:
                name, rid, loc = next(refs)
                target = ids.get(rid) or ids.get(aliases.get(rid, ""))
                if target is None:
                    if skip_report is None:
                        raise ConversionError(f"reference to unknown id {rid!r}", loc)
                    skip_report.warn("missing-definition", f"reference to unknown id {rid!r} dropped from "
                                     f"<{obj.tag} type={obj.type!r}> (skip_missing; the file looks like a "
                                     "fragment meant to be included by a scene that defines it)", loc)
                    continue
                target._shared = True
                out.append((name, target))
            else:
                out.append((n, o))
        obj.nested = out
        obj.refs = []


def filename(obj: Obj, ctx, key: str = "filename") -> str:
    """A file property resolved against the scene folder and search paths ('' when absent)."""
    fn = obj.value(key)
    if not fn:
        return ""
    return ctx.resolver.find_abs(fn, obj.base_dir)
