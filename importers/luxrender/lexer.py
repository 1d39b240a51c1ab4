"""LuxRender 1.x ``.lxs`` tokens, with ``Include`` spliced in.

The lexical syntax is pbrt's (LuxRender wiki, "Scene file format": identifiers,
quoted strings, numbers, ``[ ]``, ``#`` comments), so the token scanner is the
pbrt reader's ``tokenize_text``.  What differs is where an included file is
looked up: LuxRender resolves ``Include`` (and mesh and image paths) from the
folder of the *main* ``.lxs`` file, not from the including file (LuxRender's
exporters write every path relative to the main scene file).
"""
from __future__ import annotations

import os

from ...core.report import ConversionError
from ..pbrt.lexer import IDENT, STRING, Source, _read_text, tokenize_text  # noqa: F401 (kinds re-exported)
from ..pbrt.lexer import ARRAY, LBRACK, NUMBER, RBRACK  # noqa: F401

MAX_INCLUDE_DEPTH = 32


def resolve(name: str, main_dir: str, search_paths=()) -> str:
    """A path of the scene: absolute as is; else from the main file's folder, then the search paths."""
    if os.path.isabs(name):
        return name
    for base in [main_dir] + list(search_paths or ()):
        cand = os.path.join(base, name)
        if os.path.exists(cand):
            return os.path.normpath(cand)
    return os.path.normpath(os.path.join(main_dir, name))


class Tokens:
    def __init__(self):
        self.tokens: list = []
        self.sources: list = []

    def location(self, tok):
        return self.sources[tok[2]].location(tok[3])


def tokenize(path: str, main_dir: str, search_paths=(), stream=None, stack=(), where=None,
             missing: list | None = None) -> Tokens:
    """Tokens of ``path`` with its Includes spliced in. With a ``missing`` list, an Include whose
    file is absent is skipped and recorded there as (path, location) instead of stopping."""
    stream = stream or Tokens()
    real = os.path.realpath(path)
    if real in stack:
        raise ConversionError(f"include cycle: {os.path.basename(path)} includes itself", where)
    if len(stack) >= MAX_INCLUDE_DEPTH:
        raise ConversionError(f"includes nested deeper than {MAX_INCLUDE_DEPTH}", where)
    if not os.path.exists(path):
        if missing is not None and stack:
            missing.append((path, where))
            return stream
        raise ConversionError(f"included file not found: {path} (LuxRender resolves Include from the "
                              "main .lxs folder)", where)
    src = Source(path, _read_text(path, where))
    index = len(stream.sources)
    stream.sources.append(src)
    toks = tokenize_text(src.text, index, src)
    i, n = 0, len(toks)
    while i < n:
        t = toks[i]
        if t[0] == IDENT and t[1] == "Include":
            if i + 1 >= n or toks[i + 1][0] != STRING:
                raise ConversionError("Include needs a quoted file name", src.location(t[3]))
            inc = resolve(toks[i + 1][1], main_dir, search_paths)
            tokenize(inc, main_dir, search_paths, stream, stack + (real,), src.location(t[3]), missing)
            i += 2
            continue
        stream.tokens.append(t)
        i += 1
    return stream
