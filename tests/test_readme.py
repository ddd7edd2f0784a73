"""The documentation's examples run, and print what the documentation shows.

Every ```python, ```sh, ```bash and ```console block of README.md and of every docs/*.md is run
in a fresh temporary directory: Python blocks in a fresh interpreter, shell blocks by bash with
``set -e``. When a ```text block follows a block (with nothing but blank lines or a
"prints ..." sentence between them), that block is its expected standard output, numbers
compared to 1e-9 relative; a ```console block's expected output is its lines without the
``$ `` prompt.

Shell blocks run the CLI of the interpreter under test (``sys.executable -m parastiff``, with
its ``PYTHONPATH``): ``parastiff``, ``python``, ``python3`` and ``.venv/bin/{parastiff,python}``
are small scripts in the temporary directory that start it, so the README's
``.venv/bin/parastiff ...`` lines run as written.

A block that must not run here (``pip install``, the full test suite, a minute-long run) is
marked in the Markdown, visibly, by an HTML comment right before its fence::

    <!-- not run: why -->

and every such marker must give a reason. Every fence must name its language, so that no shell
block hides in an untagged one.
"""

from __future__ import annotations

import math
import os
import re
import shlex
import stat
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ["README.md", *sorted(p.relative_to(ROOT).as_posix() for p in ROOT.glob("docs/*.md"))]
FENCE = re.compile(r"^```([\w-]*)[^\n]*\n(.*?)^```[ \t]*$\n?", re.MULTILINE | re.DOTALL)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
BETWEEN = re.compile(r"\A(?:\s*|\s*prints[^\n]*\n\s*)\Z", re.IGNORECASE)
NOT_RUN = re.compile(r"<!--\s*not run:(?P<reason>[^\n]*?)-->\s*\Z")
PYTHON = {"python"}
SHELL = {"sh", "bash", "console", "shell"}
RUN = PYTHON | SHELL
TIMEOUT_S = 300


@dataclass(frozen=True)
class Block:
    """One fenced block of a Markdown file."""

    doc: str
    line: int  # of the opening fence, 1-based
    lang: str
    code: str
    shown: str | None  # the expected output, if the document shows one
    not_run: str | None  # the reason of a "<!-- not run: reason -->" marker, if any

    @property
    def id(self) -> str:
        return f"{self.doc}:{self.line}"


def blocks(doc: str, text: str | None = None) -> list[Block]:
    """Every fenced block of ``doc`` (or of ``text``), with its expected output and marker."""
    text = (ROOT / doc).read_text() if text is None else text
    fences = list(FENCE.finditer(text))
    out = []
    for i, f in enumerate(fences):
        lang, code = f.group(1), f.group(2)
        before = text[fences[i - 1].end() if i else 0 : f.start()]
        marker = NOT_RUN.search(before)
        shown = None
        nxt = fences[i + 1] if i + 1 < len(fences) else None
        if (
            nxt is not None
            and nxt.group(1) == "text"
            and BETWEEN.match(text[f.end() : nxt.start()])
        ):
            shown = nxt.group(2)
        if lang == "console":
            commands = [ln[2:] for ln in code.splitlines() if ln.startswith("$ ")]
            printed = [ln for ln in code.splitlines() if not ln.startswith("$ ")]
            code = "\n".join(commands) + "\n"
            shown = "\n".join(printed) + "\n" if any(printed) else shown
        out.append(
            Block(
                doc=doc,
                line=text[: f.start()].count("\n") + 1,
                lang=lang,
                code=code,
                shown=shown,
                not_run=marker.group("reason").strip() if marker else None,
            )
        )
    return out


ALL = [b for doc in DOCS for b in blocks(doc)]
RUNNABLE = [b for b in ALL if b.lang in RUN]
EXAMPLES = [pytest.param(b, id=b.id) for b in RUNNABLE if b.not_run is None]


def same_output(shown: str, printed: str) -> bool:
    """Equal text, numbers equal to 1e-9 relative."""
    a = [float(x) for x in NUMBER.findall(shown)]
    b = [float(x) for x in NUMBER.findall(printed)]
    return (
        NUMBER.split(shown) == NUMBER.split(printed)
        and len(a) == len(b)
        and all(math.isclose(x, y, rel_tol=1e-9, abs_tol=0.0) for x, y in zip(a, b))
    )


def _script(path: Path, command: list[str]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("#!/bin/sh\nexec " + " ".join(shlex.quote(c) for c in command) + ' "$@"\n')
    path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)


def python_env() -> dict[str, str]:
    """This environment, with the directory of the package under test first on the path.

    The blocks run in a temporary directory, where a relative ``PYTHONPATH`` (``python``, as
    in a checkout) would find another installed parastiff, or none.
    """
    import parastiff

    where = str(Path(parastiff.__file__).resolve().parent.parent)
    path = [where, *(p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p)]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(path), "MPLBACKEND": "Agg"}


def shell_env(tmp: Path) -> dict[str, str]:
    """An environment whose ``parastiff`` and ``python`` are this interpreter's."""
    cli = [sys.executable, "-m", "parastiff"]
    for bindir in (tmp / ".bin", tmp / ".venv" / "bin"):
        _script(bindir / "parastiff", cli)
        for name in ("python", "python3"):
            _script(bindir / name, [sys.executable])
    env = python_env()
    env["PATH"] = os.pathsep.join([str(tmp / ".bin"), os.environ.get("PATH", "")])
    return env


def run_block(block: Block, tmp: Path) -> subprocess.CompletedProcess[str]:
    if block.lang in PYTHON:
        cmd = [sys.executable, "-c", block.code]
        env = python_env()
    else:
        cmd = ["bash", "-e", "-u", "-o", "pipefail", "-c", block.code]
        env = shell_env(tmp)
    return subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=TIMEOUT_S, env=env)


@pytest.mark.parametrize("block", EXAMPLES)
def test_example_runs_and_prints_what_is_shown(block: Block, tmp_path: Path) -> None:
    done = run_block(block, tmp_path)
    assert done.returncode == 0, f"{block.id} failed:\n{done.stdout}\n{done.stderr}"
    if block.shown is not None:
        assert same_output(block.shown, done.stdout), (
            f"{block.id}: shown:\n{block.shown}\nprinted:\n{done.stdout}"
        )


def test_every_doc_is_covered() -> None:
    assert "README.md" in DOCS and "docs/cli.md" in DOCS and "docs/model-format.md" in DOCS
    readme = [b for b in RUNNABLE if b.doc == "README.md" and b.not_run is None]
    assert any(b.lang in PYTHON and b.shown is not None for b in readme)
    assert any(b.lang in SHELL for b in readme), "no README shell block runs"
    assert any(b.doc == "docs/cli.md" and b.lang in SHELL and not b.not_run for b in RUNNABLE)


def test_every_fence_names_its_language() -> None:
    untagged = [b.id for b in ALL if not b.lang]
    assert not untagged, f"fences without a language (a shell block must say sh): {untagged}"


def test_every_skipped_block_says_why() -> None:
    skipped = [b for b in RUNNABLE if b.not_run is not None]
    assert skipped, "expected the README's install commands to be marked as not run"
    for b in skipped:
        assert len(b.not_run) >= 5, f"{b.id}: `<!-- not run: -->` needs a reason"
    # A marker on a block that is never run anyway (text, toml, ...) would mislead.
    stray = [b.id for b in ALL if b.not_run is not None and b.lang not in RUN]
    assert not stray, f"'not run' markers on blocks this test never runs: {stray}"


def test_the_block_parser() -> None:
    """The parser finds markers, shown outputs and console prompts as documented above."""
    text = (
        "<!-- not run: installs things -->\n```sh\npip install .\n```\n\n"
        "```python\nprint(1)\n```\n\nprints\n\n```text\n1\n```\n\n"
        "```console\n$ echo 2\n2\n```\n\n<!-- not run: -->\n```bash\nfalse\n```\n"
    )
    found = blocks("fixture.md", text)
    assert [(b.lang, b.not_run, b.shown) for b in found] == [
        ("sh", "installs things", None),
        ("python", None, "1\n"),
        ("text", None, None),
        ("console", None, "2\n"),
        ("bash", "", None),
    ]
    assert found[3].code == "echo 2\n"


def test_shell_blocks_run_the_cli_under_test(tmp_path: Path) -> None:
    """``parastiff`` and ``.venv/bin/parastiff`` in a shell block are this interpreter's CLI."""
    code = (
        "parastiff --help > /dev/null\n"
        ".venv/bin/python -c 'import sys; print(sys.executable)'\n"
        "python -c 'import parastiff, sys; print(parastiff.__file__)'\n"
    )
    done = run_block(Block("x", 1, "sh", code, None, None), tmp_path)
    assert done.returncode == 0, done.stderr
    exe, package = done.stdout.splitlines()
    import parastiff

    assert Path(exe) == Path(sys.executable)
    assert Path(package).resolve() == Path(parastiff.__file__).resolve()
    failing = run_block(Block("x", 1, "sh", "false\necho after\n", None, None), tmp_path)
    assert failing.returncode != 0 and "after" not in failing.stdout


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
