"""Issue 23, item 7: the sources cite documents that are in the repository.

The code once cited sections of a specification that never was in the repository
(``SPEC`` plus a section number), which no reader of a checkout could look up. Every such
citation now names a page under ``docs/`` and, where it names one, a section of it; these
tests keep it so: no mention of the outside document, every cited ``docs/`` path exists, and
every cited section is a heading of the page it is cited from.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: The outside document's two spellings (split so that this file does not match itself).
FORBIDDEN = ("SPEC" + " §", "SPEC" + ".md")

#: Files the repository writes by hand: sources, docs, manifests, scripts.
SUFFIXES = {".rs", ".py", ".pyi", ".md", ".toml", ".sh", ".txt"}
#: Build outputs, environments and caches: not the repository's text.
SKIPPED = {".git", "target", ".venv", "node_modules", "__pycache__", ".pytest_cache",
           ".mypy_cache", ".ruff_cache", ".hypothesis", "dist", "results"}

#: Where the library's documentation lives: the core's and the bindings' doc comments, the
#: Python package (docstrings and stubs).
CITING = [ROOT / "crates" / "parastiff" / "src", ROOT / "crates" / "parastiff-py" / "src",
          ROOT / "python" / "parastiff"]

#: A path under docs/ as the sources write it.
DOC_PATH = re.compile(r"docs/[\w./-]*\w\.md")
#: ``docs/PAGE.md`` followed by a quoted section name (either quote; the name may contain the
#: other one, as in 'What "correct" means').
QUOTED_SECTION = re.compile(r"docs/(\w[\w-]*\.md)`*,?\s+(?:\"([^\"]+)\"|'([^']+)')")
#: ``docs/paper.md`` followed by its section number.
NUMBERED_SECTION = re.compile(r"docs/paper\.md`*,?\s+\(?section (\d+)")
#: A markdown link to a section: ``[text](page.md#anchor)`` or ``[text](#anchor)``.
SECTION_LINK = re.compile(r"\]\(([\w./-]*\.md)?#([^)\s]+)\)")


def _files(*roots: Path) -> list[Path]:
    found = []
    for root in roots:
        for path in root.rglob("*"):
            parts = path.relative_to(ROOT).parts
            if path.is_file() and path.suffix in SUFFIXES and not SKIPPED & set(parts):
                found.append(path)
    return sorted(found)


def _joined(text: str) -> str:
    """``text`` with its line breaks and the comment markers after them made one space, and
    adjacent string literals made one, so that a citation wrapped over two comment lines or
    two literals reads as one."""
    text = re.sub(r'"\s*\n\s*"', "", text)
    return re.sub(r"\s*\n\s*(?:#:|#|//!|///|//)?\s*", " ", text)


def _headings(page: Path) -> list[str]:
    """The page's headings, without their ``#``s and backticks, each also without its number
    (``7. How VJM and MSA are compared`` is cited as "How VJM and MSA are compared")."""
    lines = page.read_text(encoding="utf-8").splitlines()
    names = [line.lstrip("#").strip().replace("`", "") for line in lines if line.startswith("#")]
    return names + [re.sub(r"^\d+\.\s+", "", name) for name in names]


def _anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def test_the_scanned_trees_are_the_repository() -> None:
    files = _files(ROOT)
    assert ROOT / "crates" / "parastiff" / "src" / "lib.rs" in files
    assert ROOT / "docs" / "conventions.md" in files
    assert len(files) > 100


@pytest.mark.parametrize("word", FORBIDDEN)
def test_no_file_cites_the_outside_specification(word: str) -> None:
    hits = [
        f"{path.relative_to(ROOT)}:{n}"
        for path in _files(ROOT)
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
        if word in line
    ]
    assert not hits, f"cite docs/*.md instead of {word!r}: {hits}"


def test_every_cited_docs_path_exists() -> None:
    cited = {
        (match.group(), path.relative_to(ROOT))
        for path in _files(*CITING)
        for match in DOC_PATH.finditer(path.read_text(encoding="utf-8"))
    }
    assert len({doc for doc, _ in cited}) >= 3, cited  # conventions, paper, model-format
    missing = sorted(f"{doc} ({where})" for doc, where in cited if not (ROOT / doc).is_file())
    assert not missing, missing


def test_every_cited_section_is_a_heading_of_its_page() -> None:
    checked = 0
    wrong = []
    for path in _files(ROOT):
        if path == Path(__file__).resolve():
            continue  # its examples below are strings, with escapes
        text = _joined(path.read_text(encoding="utf-8"))
        for match in QUOTED_SECTION.finditer(text):
            page = ROOT / "docs" / match.group(1)
            name = (match.group(2) or match.group(3)).replace("`", "")
            if not page.is_file():
                continue  # a missing page is test_every_cited_docs_path_exists's failure
            checked += 1
            if not any(h.startswith(name) for h in _headings(page)):
                wrong.append(f"{path.relative_to(ROOT)}: {match.group()!r}")
        for match in NUMBERED_SECTION.finditer(text):
            checked += 1
            paper = _headings(ROOT / "docs" / "paper.md")
            if not any(h.startswith(f"{match.group(1)}. ") for h in paper):
                wrong.append(f"{path.relative_to(ROOT)}: {match.group()!r}")
    assert checked >= 10, checked
    assert not wrong, wrong


def test_the_section_check_reads_a_wrapped_citation() -> None:
    text = _joined('x (``docs/conventions.md``, "Frames,\n    #: twists, wrenches, K") y')
    match = QUOTED_SECTION.search(text)
    assert match and match.group(2) == "Frames, twists, wrenches, K"
    assert any(h.startswith(match.group(2)) for h in _headings(ROOT / "docs" / "conventions.md"))
    assert QUOTED_SECTION.search("`docs/conventions.md`, 'What \"correct\" means':").group(3) == (
        'What "correct" means'
    )


def test_every_markdown_link_to_a_section_finds_its_heading() -> None:
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    checked = 0
    wrong = []
    for page in pages:
        for match in SECTION_LINK.finditer(page.read_text(encoding="utf-8")):
            target = (page.parent / match.group(1)) if match.group(1) else page
            checked += 1
            anchors = [_anchor(h) for h in _headings(target)] if target.is_file() else []
            if match.group(2) not in anchors:
                wrong.append(f"{page.relative_to(ROOT)}: {match.group()}")
    assert checked >= 5, checked
    assert not wrong, wrong
