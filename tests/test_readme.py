"""The README's Python examples run, and print what the README shows.

Every ```python block of the Markdown files below is run in a fresh interpreter; when a ```text
block follows it (with nothing but blank lines or a "prints ..." sentence between them), that
block is its expected standard output, numbers compared to 1e-9 relative.
"""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ["README.md", "docs/conventions.md", "docs/paper.md"]
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\n", re.MULTILINE | re.DOTALL)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
BETWEEN = re.compile(r"\A(?:\s*|\s*prints[^\n]*\n\s*)\Z", re.IGNORECASE)


def python_examples(doc: str) -> list[tuple[str, str | None]]:
    """(code, expected output or None) of every ```python block of ``doc``."""
    path = ROOT / doc
    if not path.exists():
        return []
    text = path.read_text()
    fences = list(FENCE.finditer(text))
    out = []
    for i, f in enumerate(fences):
        if f.group(1) != "python":
            continue
        nxt = fences[i + 1] if i + 1 < len(fences) else None
        follows = nxt is not None and nxt.group(1) == "text"
        if follows and BETWEEN.match(text[f.end() : nxt.start()]):
            out.append((f.group(2), nxt.group(2)))
        else:
            out.append((f.group(2), None))
    return out


def same_output(shown: str, printed: str) -> bool:
    """Equal text, numbers equal to 1e-9 relative."""
    a = [float(x) for x in NUMBER.findall(shown)]
    b = [float(x) for x in NUMBER.findall(printed)]
    return (
        NUMBER.split(shown) == NUMBER.split(printed)
        and len(a) == len(b)
        and all(math.isclose(x, y, rel_tol=1e-9, abs_tol=0.0) for x, y in zip(a, b))
    )


EXAMPLES = [
    pytest.param(code, shown, id=f"{doc}#{i}")
    for doc in DOCS
    for i, (code, shown) in enumerate(python_examples(doc))
]


def test_readme_has_checked_examples() -> None:
    readme = python_examples("README.md")
    assert readme, "README.md has no ```python block"
    assert any(shown is not None for _, shown in readme), "no README example shows its output"


@pytest.mark.parametrize(("code", "shown"), EXAMPLES)
def test_example_runs_and_prints_what_is_shown(code: str, shown: str | None, tmp_path) -> None:
    done = subprocess.run(
        [sys.executable, "-c", code],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stderr
    if shown is not None:
        assert same_output(shown, done.stdout), f"shown:\n{shown}\nprinted:\n{done.stdout}"


def test_output_comparison_catches_a_changed_number() -> None:
    assert same_output("[1.2e-06 3.0]\nTrue\n", "[1.2000000000001e-06 3.0]\nTrue\n")
    assert not same_output("[1.2e-06 3.0]\n", "[1.3e-06 3.0]\n")
    assert not same_output("True\n", "False\n")


def test_the_package_docstring_examples_run() -> None:
    """``help(parastiff)``'s examples (the module docstring) give what they show."""
    import doctest

    import parastiff

    result = doctest.testmod(parastiff, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= 10
    assert result.failed == 0
