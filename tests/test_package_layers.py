"""The layers of the Python package, read from its sources' imports (issue 23, item 5).

The package ``python/parastiff`` is walked with :mod:`ast`; every ``import`` and ``from ...
import`` naming one of its modules becomes an edge of an import graph, marked *lazy* (inside a
function) or *typing* (under ``if TYPE_CHECKING:``). The rules:

* nothing outside ``parastiff.cli`` imports it (``parastiff.__main__`` delegates to it);
* the ``command_*`` modules of the CLI import no other command module, and only
  ``parastiff.cli.entry_point`` imports them;
* no module imports a private name (``_name``) of another module of the package;
* the library (everything but ``cli``, ``paper`` and ``plotting``) imports neither the CLI nor
  the paper, and imports ``plotting`` only lazily (inside the function that draws);
* no import cycle, between modules or between the top-level units (``parastiff.maps``,
  ``parastiff.paper``, ...; the root ``parastiff`` is a unit of its own), counting lazy imports,
  not typing-only ones (those run only under a type checker).

Every checker is also run on a small bad example, so a checker that cannot fail fails here.
"""

from __future__ import annotations

import ast
import importlib.util
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "python" / "parastiff"
NAME = "parastiff"

#: The subpackages that are not the library.
CLI, PAPER, PLOTTING = f"{NAME}.cli", f"{NAME}.paper", f"{NAME}.plotting"
#: The modules allowed to import the CLI from outside it.
CLI_ENTRY = f"{NAME}.__main__"


@dataclass(frozen=True)
class Edge:
    """``source`` imports ``target`` (both module names); ``names`` are the names it takes."""

    source: str
    target: str
    lazy: bool = False
    typing: bool = False
    names: tuple[str, ...] = ()


# --------------------------------------------------------------------------------------
# reading the sources
# --------------------------------------------------------------------------------------
def module_name(path: Path, package: Path = PACKAGE) -> str:
    """``parastiff.cli.args`` for ``python/parastiff/cli/args.py``; a package by its name."""
    parts = [package.name, *path.relative_to(package).with_suffix("").parts]
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def modules(package: Path = PACKAGE) -> dict[str, Path]:
    """Every module of the package by name: its ``.py`` files, and the native module by its
    stub (``_parastiff.pyi``: imported, never importing)."""
    found = {module_name(p, package): p for p in sorted(package.rglob("*.py"))}
    for stub in sorted(package.rglob("*.pyi")):
        found.setdefault(module_name(stub, package), stub)
    return found


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _base(source: str, is_package: bool, level: int, module: str | None) -> str:
    """The module a ``from`` import names, relative imports resolved."""
    if level == 0:
        return module or ""
    parts = source.split(".")
    keep = len(parts) - level + (1 if is_package else 0)
    base = ".".join(parts[:keep])
    return f"{base}.{module}" if module else base


def imports(source: str, code: str, known: set[str], *, is_package: bool = False) -> list[Edge]:
    """The edges from module ``source`` (its text ``code``) to the ``known`` modules.

    ``from X import y`` points at ``X.y`` when that is a known module (a submodule), else at
    ``X``; an import of a name outside ``known`` is not an edge.
    """
    edges: list[Edge] = []

    def resolve(name: str) -> str | None:
        while name and name not in known:
            name = name.rpartition(".")[0]
        return name or None

    def visit(node: ast.AST, lazy: bool, typing: bool) -> None:
        if isinstance(node, ast.Import):
            for alias in node.names:
                target = resolve(alias.name)
                if target is not None:
                    edges.append(Edge(source, target, lazy, typing))
        elif isinstance(node, ast.ImportFrom):
            base = _base(source, is_package, node.level, node.module)
            for alias in node.names:
                sub = f"{base}.{alias.name}"
                target = sub if sub in known else resolve(base)
                if target is not None:
                    names = () if target == sub else (alias.name,)
                    edges.append(Edge(source, target, lazy, typing, names))
        for child in ast.iter_child_nodes(node):
            inner = isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
            guarded = isinstance(node, ast.If) and _is_type_checking(node.test)
            in_body = guarded and any(child is n for n in node.body)
            visit(child, lazy or inner, typing or in_body)

    visit(ast.parse(code), False, False)
    return edges


def package_edges(package: Path = PACKAGE) -> list[Edge]:
    """Every import edge between the modules of ``package``."""
    found = modules(package)
    known = set(found)
    out: list[Edge] = []
    for name, path in found.items():
        if path.suffix != ".py":
            continue  # a stub describes the native module, which imports nothing of ours
        is_package = path.name == "__init__.py"
        out += imports(name, path.read_text(encoding="utf-8"), known, is_package=is_package)
    return out


# --------------------------------------------------------------------------------------
# the rules
# --------------------------------------------------------------------------------------
def unit(module: str) -> str:
    """The top-level unit of a module: ``parastiff.cli`` for ``parastiff.cli.args``."""
    return ".".join(module.split(".")[:2])


def within(module: str, package: str) -> bool:
    return module == package or module.startswith(package + ".")


def cli_importers(edges: list[Edge]) -> list[Edge]:
    """Edges into the CLI from outside it (other than the ``__main__`` entry point)."""
    return [
        e
        for e in edges
        if within(e.target, CLI) and not within(e.source, CLI) and e.source != CLI_ENTRY
    ]


def is_command(module: str) -> bool:
    return within(module, CLI) and module.rpartition(".")[2].startswith("command_")


def command_couplings(edges: list[Edge]) -> list[Edge]:
    """Edges into a CLI command module from anything but ``parastiff.cli.entry_point`` (so also
    from another command module)."""
    return [
        e
        for e in edges
        if is_command(e.target) and e.source != f"{CLI}.entry_point" and e.source != e.target
    ]


def is_private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(edges: list[Edge]) -> list[Edge]:
    """Edges taking a private name (``_name``, not ``__dunder__``) of another module of the
    package."""
    return [e for e in edges if any(is_private(n) for n in e.names)]


def is_library(module: str) -> bool:
    return not any(within(module, p) for p in (CLI, PAPER, PLOTTING)) and module != CLI_ENTRY


def library_violations(edges: list[Edge]) -> list[Edge]:
    """Library edges into the CLI or the paper, or into plotting at import time."""
    return [
        e
        for e in edges
        if is_library(e.source)
        and (
            within(e.target, CLI)
            or within(e.target, PAPER)
            or (within(e.target, PLOTTING) and not (e.lazy or e.typing))
        )
    ]


def graph(edges: list[Edge], node=lambda m: m) -> dict[str, set[str]]:
    """``source -> targets`` over ``node(module)`` (e.g. :func:`unit`), typing-only edges and
    edges within one node left out."""
    out: dict[str, set[str]] = {}
    for e in edges:
        a, b = node(e.source), node(e.target)
        out.setdefault(a, set())
        out.setdefault(b, set())
        if a != b and not e.typing:
            out[a].add(b)
    return out


def _load_check_layers():
    """scripts/check_layers.py, whose Tarjan `cycles` finds the core's circles too."""
    path = ROOT / "scripts" / "check_layers.py"
    spec = importlib.util.spec_from_file_location("check_layers", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("check_layers", module)  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


#: The strongly connected components of more than one node, each sorted (one algorithm for
#: both packages' layer checks).
cycles = _load_check_layers().cycles


# --------------------------------------------------------------------------------------
# the package
# --------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def edges() -> list[Edge]:
    return package_edges()


def _show(bad: list[Edge]) -> str:
    return "; ".join(f"{e.source} imports {e.target} {list(e.names)}" for e in bad)


def test_the_walk_sees_the_layers(edges):
    names = set(modules())
    for expected in (CLI, f"{CLI}.entry_point", PAPER, PLOTTING, f"{NAME}.maps", CLI_ENTRY):
        assert expected in names
    assert any(e.source == CLI_ENTRY and within(e.target, CLI) for e in edges)
    # the library draws lazily: DeflectionMap.plot imports the figures when called
    assert any(
        e.source == f"{NAME}.map_result" and within(e.target, PLOTTING) and e.lazy for e in edges
    )


def test_nothing_outside_the_cli_imports_it(edges):
    assert not cli_importers(edges), _show(cli_importers(edges))


def test_cli_commands_do_not_import_each_other(edges):
    commands = {e.target for e in edges if is_command(e.target)}
    assert len(commands) >= 5  # paper, map, stiffness, show, presets
    assert not command_couplings(edges), _show(command_couplings(edges))


def test_no_module_imports_another_ones_privates(edges):
    assert not private_imports(edges), _show(private_imports(edges))


def test_the_library_imports_neither_cli_nor_paper_and_plots_lazily(edges):
    assert not library_violations(edges), _show(library_violations(edges))


def test_no_import_cycle_between_modules_or_units(edges):
    assert cycles(graph(edges)) == []
    assert cycles(graph(edges, unit)) == []


def test_no_module_reexports_the_paper_under_an_old_path():
    import parastiff.maps

    assert not hasattr(parastiff.maps, "paper_claims")
    assert not hasattr(parastiff.maps, "leg_distances")
    flat = ("cli", "cli_args", "cli_commands", "paper", "_paper_summary", "plotting")
    for old in (*flat, "figure_layout"):
        assert not (PACKAGE / f"{old}.py").exists(), f"{old}.py is back at the top level"


# --------------------------------------------------------------------------------------
# the checkers on bad examples
# --------------------------------------------------------------------------------------
def test_the_import_reader_resolves_relative_lazy_and_typing_imports():
    known = {"parastiff", "parastiff.maps", "parastiff.cli", "parastiff.cli.progress"}
    code = (
        "from typing import TYPE_CHECKING\n"
        "from . import maps\n"
        "from .cli.progress import Progress, _chunk\n"
        "if TYPE_CHECKING:\n"
        "    from .maps import DeflectionMap\n"
        "def f():\n"
        "    import parastiff.cli\n"
        "import numpy\n"
    )
    got = imports("parastiff.grids", code, known)
    assert got == [
        Edge("parastiff.grids", "parastiff.maps"),
        Edge("parastiff.grids", "parastiff.cli.progress", names=("Progress",)),
        Edge("parastiff.grids", "parastiff.cli.progress", names=("_chunk",)),
        Edge("parastiff.grids", "parastiff.maps", typing=True, names=("DeflectionMap",)),
        Edge("parastiff.grids", "parastiff.cli", lazy=True),
    ]
    # a package's own relative imports start from the package itself
    assert imports("parastiff.cli", "from .progress import Progress\n", known, is_package=True)[
        0
    ] == Edge("parastiff.cli", "parastiff.cli.progress", names=("Progress",))


def test_the_checkers_catch_a_bad_layout():
    bad = [
        Edge(f"{NAME}.paper.reproduction", f"{CLI}.progress", lazy=True, names=("Progress",)),
        Edge(f"{CLI}.command_map", f"{CLI}.command_paper", names=("_grid",)),
        Edge(f"{NAME}.maps", f"{NAME}.paper.claims", names=("leg_distances",)),
        Edge(f"{NAME}.paper.claims", f"{NAME}.maps", names=("FLAGS",)),
        Edge(f"{NAME}.grids", f"{PLOTTING}.map_figures"),
    ]
    assert cli_importers(bad) == bad[:1]
    assert command_couplings(bad) == bad[1:2]
    assert private_imports(bad) == bad[1:2]
    assert library_violations(bad) == bad[2:3] + bad[4:]
    assert cycles(graph(bad)) == [[f"{NAME}.maps", f"{NAME}.paper.claims"]]
    assert cycles(graph(bad, unit)) == [[f"{NAME}.maps", PAPER]]
    # a typing-only edge back closes no cycle
    typed = [bad[2], Edge(f"{NAME}.paper.claims", f"{NAME}.maps", typing=True)]
    assert cycles(graph(typed)) == []
