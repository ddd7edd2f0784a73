"""The layers of the core crate, checked: no import goes up a layer, no circle between folders.

Reads every module of `crates/parastiff/src` (from `lib.rs`, following `mod` declarations and
`#[path]`), collects the paths its code names (`use` trees, and `crate::` / `super::` /
`self::` paths in code; comments, strings and doc links are not imports), resolves each to the
module that defines the item (through `use` re-exports, e.g. `crate::Tripteron` through
`lib.rs`), and checks:

1. every top-level module under `src/` is in `LAYERS`, and every entry of `LAYERS` exists;
2. no module imports from a top-level module of a higher layer;
3. no circle between top-level modules (peers of one layer included);
4. no circle between the modules directly inside a top-level folder (the folder's own
   `mod.rs`, its face, is left out: children name the items it defines).

Test code (`#[cfg(test)]` items and the modules they declare) is exempt: a unit test may
build its fixtures with a higher layer, and it is compiled into no user's program. `lib.rs`,
the facade that re-exports every layer, is the top and is not checked either.

Prints the module graph (per layer, what each top-level module imports), the circles, and
every offending `file:line: use ...`; exits with 1 if a check fails.

Usage: `python3 scripts/check_layers.py [--src DIR]`.
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

#: The layer of every top-level module: a module may import from its own layer and below.
LAYERS: dict[str, int] = {
    # The error type and the choice of method: named by every layer above.
    "error": 0,
    "method": 0,
    # Numeric helpers: SIMD lanes, compensated sums, 6D rotations and transports.
    "numeric": 1,
    # Structure: materials, sections, beams, posed legs.
    "structure": 2,
    # Stiffness methods on posed legs: verification, shared condensation, VJM, MSA.
    "stiffness": 3,
    # Mechanisms: serial kinematics and IK, the model file's `Model`, the Tripteron.
    "mechanism": 4,
    # Evaluation: one pose, batches and maps, the method names (dispatch on `Method`).
    "evaluation": 5,
}

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_SRC = ROOT / "crates" / "parastiff" / "src"

Module = tuple[str, ...]


@dataclass
class Token:
    """One token of stripped source: an identifier, `::`, or one punctuation character."""

    text: str
    line: int


@dataclass
class Reference:
    """A path named by code: the module it is written in and its segments as written."""

    file: Path
    line: int
    text: str
    module: Module
    segments: list[str]
    test: bool


@dataclass
class Crate:
    """The module tree and what every module names."""

    src: Path
    modules: dict[Module, Path] = field(default_factory=dict)
    test_modules: set[Module] = field(default_factory=set)
    #: Per module: a name bound by `use` -> (the module the `use` is in, the path as written).
    bindings: dict[Module, dict[str, tuple[Module, list[str]]]] = field(default_factory=dict)
    references: list[Reference] = field(default_factory=list)


# ---- lexing: comments and literals blanked out, line numbers kept ----

_RAW_STRING = re.compile(r'b?r(#*)"')
_CHAR = re.compile(r"b?'(\\(x[0-9a-fA-F]{2}|u\{[0-9a-fA-F]+\}|.)|[^\\'])'", re.DOTALL)


def strip(text: str) -> str:
    """`text` with comments, strings and character literals replaced by spaces (newlines kept)."""
    out: list[str] = []
    i, n = 0, len(text)

    def blank(j: int) -> None:
        out.append(re.sub(r"[^\n]", " ", text[i:j]))

    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
        elif text.startswith("/*", i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith("/*", j):
                    depth, j = depth + 1, j + 2
                elif text.startswith("*/", j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
        elif (m := _RAW_STRING.match(text, i)) and (i == 0 or not _ident_char(text[i - 1])):
            end = '"' + m.group(1)
            j = text.find(end, m.end())
            j = n if j < 0 else j + len(end)
        elif c == '"' or (c == "b" and text.startswith('b"', i) and not _ident_before(text, i)):
            j = i + (2 if c == "b" else 1)
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            j += 1
        elif c == "'" and (m := _CHAR.match(text, i)):
            j = m.end()
        else:
            out.append(c)
            i += 1
            continue
        blank(j)
        i = j
    return "".join(out)


def _ident_char(c: str) -> bool:
    return c.isalnum() or c == "_"


def _ident_before(text: str, i: int) -> bool:
    return i > 0 and _ident_char(text[i - 1])


_TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|::|\S")


def tokens(text: str) -> list[Token]:
    """The tokens of stripped source, each with its line number."""
    result: list[Token] = []
    for number, line in enumerate(text.split("\n"), start=1):
        result.extend(Token(m.group(), number) for m in _TOKEN.finditer(line))
    return result


# ---- parsing: items, `use` trees, `mod` declarations ----

_OPEN = {"{": "}", "(": ")", "[": "]"}
_CLOSE = set(_OPEN.values())


def is_test_attribute(attribute: str) -> bool:
    """Whether an attribute's text (tokens joined) compiles its item for tests only."""
    return attribute.startswith("cfg(test)") or attribute.startswith("cfg(all(test")


def use_paths(toks: list[Token]) -> list[tuple[list[str], str | None]]:
    """The paths of a `use` tree (the tokens between `use` and `;`), each with the name it
    binds (`None` for a glob or `_`)."""
    found: list[tuple[list[str], str | None]] = []

    def tree(i: int, prefix: list[str]) -> int:
        """Reads one tree from `toks[i]` under `prefix`; returns the index after it."""
        path = list(prefix)
        while i < len(toks):
            t = toks[i].text
            if t == "{":
                i += 1
                while i < len(toks) and toks[i].text != "}":
                    i = tree(i, path)
                    if i < len(toks) and toks[i].text == ",":
                        i += 1
                return i + 1
            if t == "*":
                found.append((path, None))
                return i + 1
            if t == "as":
                alias = toks[i + 1].text
                found.append((path, None if alias == "_" else alias))
                return i + 2
            if t in (",", "}"):
                break
            if t != "::":
                path.append(t)
            i += 1
        if path and path[-1] == "self":
            found.append((path[:-1], path[-2] if len(path) > 1 else None))
        elif path:
            found.append((path, path[-1]))
        return i

    tree(0, [])
    return found


class Parser:
    """Reads one file's items into a `Crate`, then the files of the modules it declares."""

    def __init__(self, crate: Crate) -> None:
        self.crate = crate

    def file(self, path: Path, module: Module, child_dir: Path, test: bool) -> None:
        self.crate.modules[module] = path
        if test:
            self.crate.test_modules.add(module)
        text = path.read_text(encoding="utf-8")
        toks = tokens(strip(text))
        self.lines = text.split("\n")
        self.path = path
        self.items(toks, 0, len(toks), module, child_dir, test)

    def items(
        self, toks: list[Token], i: int, end: int, module: Module, child_dir: Path, test: bool
    ) -> None:
        """The items of `toks[i:end]`, written in `module`."""
        attributes: list[str] = []
        while i < end:
            t = toks[i].text
            if t == "#":
                j = i + 1
                is_inner = j < end and toks[j].text == "!"
                j += 1 if is_inner else 0
                close = self.matching(toks, j)
                attribute = "".join(x.text for x in toks[j + 1 : close])
                if attribute.startswith("path="):
                    # The literal was blanked out with the other strings: read it from the line.
                    found = re.search(r'path\s*=\s*"([^"]+)"', self.lines[toks[j].line - 1])
                    attribute = "path=" + (found.group(1) if found else "")
                if is_inner and is_test_attribute(attribute):
                    test = True
                elif not is_inner:
                    attributes.append(attribute)
                i = close + 1
                continue
            if t == "pub":
                # The visibility of the item that follows: `pub`, `pub(crate)`, `pub(super)`.
                has_scope = i + 1 < end and toks[i + 1].text == "("
                i = self.matching(toks, i + 1) + 1 if has_scope else i + 1
                continue
            item_test = test or any(is_test_attribute(a) for a in attributes)
            path_attribute = next((a for a in attributes if a.startswith("path=")), None)
            attributes = []
            if t == "use":
                j = self.statement_end(toks, i)
                self.use(toks[i + 1 : j], module, item_test)
                i = j + 1
            elif t == "mod" and i + 2 < end and toks[i + 2].text in (";", "{"):
                name = toks[i + 1].text
                if toks[i + 2].text == ";":
                    self.declared((*module, name), child_dir, name, path_attribute, item_test)
                    i += 3
                else:
                    close = self.matching(toks, i + 2)
                    inner = (*module, name)
                    self.crate.modules.setdefault(inner, self.path)
                    if item_test:
                        self.crate.test_modules.add(inner)
                    self.items(toks, i + 3, close, inner, child_dir / name, item_test)
                    i = close + 1
            else:
                i = self.item(toks, i, end, module, item_test)

    def item(self, toks: list[Token], i: int, end: int, module: Module, test: bool) -> int:
        """Scans one other item (a function, an impl, a struct, ...) for the paths it names;
        returns the index after it."""
        depth = 0
        while i < end:
            t = toks[i].text
            if t == "use":
                j = self.statement_end(toks, i)
                self.use(toks[i + 1 : j], module, test)
                i = j + 1
                continue
            if t in ("crate", "super", "self") and i + 1 < end and toks[i + 1].text == "::":
                i = self.path_expression(toks, i, end, module, test)
                continue
            if t in _OPEN:
                depth += 1
            elif t in _CLOSE:
                depth -= 1
                if depth <= 0 and t == "}":
                    return i + 1
            elif t == ";" and depth == 0:
                return i + 1
            i += 1
        return i

    def path_expression(
        self, toks: list[Token], i: int, end: int, module: Module, test: bool
    ) -> int:
        segments = [toks[i].text]
        j = i + 1
        while j + 1 < end and toks[j].text == "::" and _ident_char(toks[j + 1].text[0]):
            segments.append(toks[j + 1].text)
            j += 2
        self.reference(toks[i].line, module, segments, test)
        return j

    def use(self, toks: list[Token], module: Module, test: bool) -> None:
        if not toks:
            return
        for path, name in use_paths(toks):
            if name is not None:
                self.crate.bindings.setdefault(module, {})[name] = (module, path)
            self.reference(toks[0].line, module, path, test)

    def reference(self, line: int, module: Module, segments: list[str], test: bool) -> None:
        self.crate.references.append(
            Reference(self.path, line, self.lines[line - 1].strip(), module, segments, test)
        )

    def declared(
        self, module: Module, child_dir: Path, name: str, path_attribute: str | None, test: bool
    ) -> None:
        """The file of `mod name;` (with its `#[path]`, relative to the declaring file's
        folder), read in turn."""
        if path_attribute is not None:
            file = self.path.parent / path_attribute.split("=", 1)[1].strip()
            grandchildren = file.parent
        elif (child_dir / f"{name}.rs").is_file():
            file = child_dir / f"{name}.rs"
            grandchildren = child_dir / name
        else:
            file = child_dir / name / "mod.rs"
            grandchildren = child_dir / name
        saved = (self.path, self.lines)
        self.file(file, module, grandchildren, test)
        self.path, self.lines = saved

    @staticmethod
    def matching(toks: list[Token], i: int) -> int:
        """The index of the bracket closing `toks[i]`."""
        depth = 0
        for j in range(i, len(toks)):
            if toks[j].text in _OPEN:
                depth += 1
            elif toks[j].text in _CLOSE:
                depth -= 1
                if depth == 0:
                    return j
        return len(toks) - 1

    @staticmethod
    def statement_end(toks: list[Token], i: int) -> int:
        while i < len(toks) and toks[i].text != ";":
            i += 1
        return i


def read_crate(src: Path) -> Crate:
    """Every module of the crate whose root is `src/lib.rs`."""
    crate = Crate(src)
    Parser(crate).file(src / "lib.rs", (), src, False)
    return crate


# ---- resolution: what module defines the item a path names ----


def absolute(crate: Crate, module: Module, segments: list[str], depth: int = 0) -> Module | None:
    """`segments`, written in `module`, as a path from the crate root (`None`: another
    crate's)."""
    if not segments or depth > 20:
        return None
    first, rest = segments[0], segments[1:]
    if first == "crate":
        return tuple(rest)
    if first in ("super", "self"):
        base = module
        while segments and segments[0] in ("super", "self"):
            base = base[:-1] if segments[0] == "super" else base
            segments = segments[1:]
        return base + tuple(segments)
    if (*module, first) in crate.modules:
        return module + tuple(segments)
    bound = crate.bindings.get(module, {}).get(first)
    if bound is not None and bound[1] != segments:
        target = absolute(crate, bound[0], bound[1], depth + 1)
        return None if target is None else target + tuple(rest)
    return None


def defining_module(crate: Crate, path: Module, depth: int = 0) -> Module | None:
    """The module where the item `path` (from the crate root) is defined, following
    re-exports."""
    k = len(path)
    while k > 0 and path[:k] not in crate.modules:
        k -= 1
    if k == len(path) or depth > 20:
        return path[:k]
    bound = crate.bindings.get(path[:k], {}).get(path[k])
    if bound is None:
        return path[:k]
    target = absolute(crate, bound[0], bound[1])
    if target is None:
        return None
    return defining_module(crate, target + path[k + 1 :], depth + 1)


def edges(crate: Crate) -> Iterator[tuple[Module, Module, Reference]]:
    """Every non-test reference as (importing module, defining module, reference)."""
    for ref in crate.references:
        if ref.test or ref.module in crate.test_modules or not ref.module:
            continue
        path = absolute(crate, ref.module, ref.segments)
        if path is None:
            continue
        target = defining_module(crate, path)
        if target:
            yield ref.module, target, ref


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one node (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def location(crate: Crate, ref: Reference) -> str:
    """`file:line: text`, the file relative to the repository (or to a foreign `src`)."""
    base = ROOT if ref.file.is_relative_to(ROOT) else crate.src
    return f"{ref.file.relative_to(base)}:{ref.line}: {ref.text}"


def locations(crate: Crate, refs: Iterable[Reference]) -> list[str]:
    """`file:line: text` of each reference, one per line of source, in order."""
    seen: dict[tuple[Path, int], str] = {}
    for r in refs:
        seen.setdefault((r.file, r.line), location(crate, r))
    return [f"    {text}" for _, text in sorted(seen.items())]


def graph_of(
    pairs: Iterable[tuple[str, str, Reference]],
) -> tuple[dict[str, set[str]], dict[tuple[str, str], list[Reference]]]:
    graph: dict[str, set[str]] = {}
    where: dict[tuple[str, str], list[Reference]] = {}
    for a, b, ref in pairs:
        graph.setdefault(a, set())
        graph.setdefault(b, set())
        if a != b:
            graph[a].add(b)
            where.setdefault((a, b), []).append(ref)
    return graph, where


def check(src: Path, out: list[str]) -> bool:
    """Appends the report on the crate at `src` to `out`; whether every check passes."""
    crate = read_crate(src)
    found = list(edges(crate))
    failures: list[str] = []
    tops = sorted({m[0] for m in crate.modules if m})

    for name in tops:
        if name not in LAYERS:
            file = crate.modules[(name,)]
            failures.append(f"unknown module `{name}` ({file}): add it to LAYERS")
    for name in sorted(set(LAYERS) - set(tops)):
        failures.append(f"LAYERS names `{name}`, which is no module of the crate")

    top_graph, top_where = graph_of((a[0], b[0], ref) for a, b, ref in found)
    for name in tops:
        top_graph.setdefault(name, set())
    out.append("Module graph (layer: module -> the modules it imports):")
    for name in sorted(tops, key=lambda m: (LAYERS.get(m, 99), m)):
        layer = LAYERS.get(name, "?")
        out.append(f"  {layer}: {name} -> {', '.join(sorted(top_graph[name])) or '(nothing)'}")

    for (a, b), refs in sorted(top_where.items()):
        if a in LAYERS and b in LAYERS and LAYERS[a] < LAYERS[b]:
            failures.append(f"`{a}` (layer {LAYERS[a]}) imports `{b}` (layer {LAYERS[b]}):")
            failures.extend(locations(crate, refs))

    circles = cycles(top_graph)
    nested: list[tuple[str, list[str], dict[tuple[str, str], list[Reference]]]] = []
    out.append("Inside each folder (module -> the modules of the folder it imports):")
    for name in sorted(tops, key=lambda m: (LAYERS.get(m, 99), m)):
        inner = (
            (a[1], b[1], ref)
            for a, b, ref in found
            if len(a) > 1 and len(b) > 1 and a[0] == b[0] == name
        )
        graph, where = graph_of(inner)
        for child in sorted({m[1] for m in crate.modules if len(m) > 1 and m[0] == name}):
            if (name, child) not in crate.test_modules:
                graph.setdefault(child, set())
        if graph:
            edges_text = "; ".join(
                f"{m} -> {', '.join(sorted(graph[m])) or '(nothing)'}" for m in sorted(graph)
            )
            out.append(f"  {name}: {edges_text}")
        nested.extend((name, c, where) for c in cycles(graph))

    out.append("Circles between top-level modules: " + (str(len(circles)) if circles else "none"))
    for circle in circles:
        out.append("  " + " <-> ".join(circle))
        failures.append("circle between top-level modules " + " <-> ".join(circle) + ":")
        failures.extend(
            locations(
                crate,
                (
                    r
                    for (a, b), refs in top_where.items()
                    if a in circle and b in circle
                    for r in refs
                ),
            )
        )
    out.append("Circles inside a top-level folder: " + (str(len(nested)) if nested else "none"))
    for name, circle, where in nested:
        text = " <-> ".join(f"{name}::{m}" for m in circle)
        out.append("  " + text)
        failures.append("circle inside `" + name + "`: " + text + ":")
        failures.extend(
            locations(
                crate,
                (r for (a, b), refs in where.items() if a in circle and b in circle for r in refs),
            )
        )
    exempt = sum(
        1 for r in crate.references if (r.test or r.module in crate.test_modules) and r.module
    )
    out.append(f"({len(found)} imports checked; {exempt} in test code exempt)")
    if failures:
        out.append("FAILED: the layers of crates/parastiff/src are broken:")
        out.extend("  " + f for f in failures)
    else:
        out.append("OK: no import goes up a layer, no circle between modules.")
    return not failures


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--src", type=Path, default=DEFAULT_SRC, help="the crate's src folder")
    args = parser.parse_args(argv)
    out: list[str] = []
    ok = check(args.src.resolve(), out)
    print("\n".join(out))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
