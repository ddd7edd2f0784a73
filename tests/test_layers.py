"""scripts/check_layers.py: the core's layers pass, and a broken tree fails with its lines."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "check_layers.py"


def _script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("check_layers", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["check_layers"] = module  # dataclasses look their module up by name
    spec.loader.exec_module(module)
    return module


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, str(SCRIPT), *args], capture_output=True, text=True, check=False
    )


def _tree(src: Path, files: dict[str, str]) -> Path:
    """A crate `src` folder with one module per layer of the script's table, plus `files`."""
    layers = _script().LAYERS
    given = {name.split("/")[0].removesuffix(".rs") for name in files}
    modules = {f"{name}.rs": "" for name in layers if name not in given}
    modules.update(files)
    tops = sorted({name.split("/")[0].removesuffix(".rs") for name in modules})
    modules["lib.rs"] = "".join(f"pub mod {name};\n" for name in tops)
    for name, text in modules.items():
        (src / name).parent.mkdir(parents=True, exist_ok=True)
        (src / name).write_text(text)
    return src


def test_the_core_passes() -> None:
    run = _run()
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Circles between top-level modules: none" in run.stdout
    assert "OK:" in run.stdout


def test_a_clean_tree_passes(tmp_path: Path) -> None:
    src = _tree(tmp_path, {"structure.rs": "use crate::numeric::x;\nuse crate::error::Error;\n"})
    run = _run("--src", str(src))
    assert run.returncode == 0, run.stdout


def test_an_upward_import_and_a_circle_fail_with_their_lines(tmp_path: Path) -> None:
    src = _tree(
        tmp_path,
        {
            # Upward: numeric (1) names structure (2), in a `use` and in a path in code.
            "numeric.rs": "use crate::error::Error;\n"
            "// use crate::evaluation::x; (a comment is no import)\n"
            'fn f() { let s = "crate::evaluation::y"; crate::structure::beam::g(); }\n',
            "structure.rs": "pub mod beam;\n",
            "structure/beam.rs": "pub fn g() {}\n",
            # A circle between the two modules of layer 0.
            "error.rs": "use crate::method::Method;\npub struct Error;\n",
            "method.rs": "use crate::error::Error;\npub struct Method;\n",
            # A circle inside a folder: stiffness::a <-> stiffness::b (via a re-export).
            "stiffness/mod.rs": "mod a;\nmod b;\npub(crate) use b::B;\n",
            "stiffness/a.rs": "use crate::stiffness::B;\npub struct A;\n",
            "stiffness/b.rs": "use super::a::{self, A};\npub struct B;\n",
            # Test code may look up: exempt.
            "mechanism.rs": "#[cfg(test)]\nmod tests {\n    use crate::evaluation::Thing;\n}\n",
        },
    )
    run = _run("--src", str(src))
    assert run.returncode == 1
    out = run.stdout
    assert "`numeric` (layer 1) imports `structure` (layer 2)" in out
    assert "numeric.rs:3: fn f()" in out
    assert "imports `evaluation`" not in out
    assert "circle between top-level modules error <-> method" in out
    assert "error.rs:1: use crate::method::Method;" in out
    assert "method.rs:1: use crate::error::Error;" in out
    assert "circle inside `stiffness`: stiffness::a <-> stiffness::b" in out
    assert "a.rs:1: use crate::stiffness::B;" in out
    assert "`mechanism` (layer 4) imports" not in out


def test_an_unknown_module_fails(tmp_path: Path) -> None:
    src = _tree(tmp_path, {"utils.rs": "use crate::error::Error;\n"})
    run = _run("--src", str(src))
    assert run.returncode == 1
    assert "unknown module `utils`" in run.stdout
