#!/usr/bin/env python3
"""Regenerate every generated document, or check that the committed ones are current.

From the repository root, with the package installed (``bash scripts/check.sh`` makes ``.venv``)::

    .venv/bin/python scripts/regen_docs.py                 # rewrite the generated files
    .venv/bin/python scripts/regen_docs.py --benchmarks    # ... and BENCHMARKS.md
    .venv/bin/python scripts/regen_docs.py --check         # exit 1 if a committed file is stale

Generated here:

- ``docs/paper/`` (``summary.json``, ``summary.md``, the PNGs) by
  ``parastiff paper --out docs/paper --compare-solvers``, and ``docs/paper-grid/`` (summaries of
  the authors' 9³ grid) by ``parastiff paper --paper-grid --no-figures``;
- in ``README.md``, between ``<!-- BEGIN generated:NAME -->`` and ``<!-- END generated:NAME -->``:
  ``quickstart`` (the code of ``examples/quickstart.py`` and what it prints), ``rust-example``
  (copied from ``crates/parastiff/README.md``, the crate's doctested front page) and
  ``paper-results`` (numbers from ``docs/paper/summary.json``, never typed by hand) and ``speed``
  (the targets table of the committed ``BENCHMARKS.md`` and the run it comes from, copied) and
  ``check-time`` (the test command's cold-clone time, from ``docs/check_time.json``, written by
  ``scripts/time_check.py``);
- ``docs/tripteron.png``, the drawing of docs/conventions.md, by ``scripts/draw_tripteron.py``
  (``--check`` draws it into a temporary file: the script checks its geometry against the
  library's inverse kinematics; the pixels are not compared);
- with ``--benchmarks``, ``BENCHMARKS.md`` by ``benches/report.py --reuse`` (needs the criterion
  results of a previous ``cargo bench`` in ``target/criterion``).

``--check`` reruns the computations into a temporary directory (no figures: 15–30 s) and compares,
allowing for what a rerun cannot reproduce: timing fields (keys naming a time, a speed, a rate or
a ratio of times) and the environment are masked; physical values must agree to 1e-9 relative;
round-off-level values (the VJM–MSA differences) to 5 % (they are deterministic on one machine
and build, and change when the code does — a stale one is what this check exists to catch);
``summary.md`` must be exactly what the CLI renders from the committed ``summary.json``; the
committed PNGs and ``summary.md`` must exist and be the files the committed ``summary.json``
records (SHA-256; a rerun's pixels are not compared); the README's generated blocks must be
exactly what this script renders, the quickstart's output included (``examples/quickstart.py``
prints its numbers to a precision that the last bits of a build's floats do not change; a
tolerance here once let the README show digits the script no longer printed).
``BENCHMARKS.md`` is all timings and is not checked.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
CRATE_README = ROOT / "crates" / "parastiff" / "README.md"
QUICKSTART = ROOT / "examples" / "quickstart.py"
DRAWING = ROOT / "scripts" / "draw_tripteron.py"
CHECK_TIME = ROOT / "docs" / "check_time.json"  # written by scripts/time_check.py
PAPER_RUNS = {  # committed directory -> CLI arguments of `parastiff paper`
    "docs/paper": ["--compare-solvers"],
    "docs/paper-grid": ["--paper-grid", "--no-figures"],
}
KEPT = ("summary.json", "summary.md", "*.png")  # what is committed of a paper run
TIMING_KEY = re.compile(r"time|speed|per_s|ratio|load", re.IGNORECASE)
ENVIRONMENT_KEYS = {"python", "machine", "numpy", "platform", "date", "hostname"}
RUN_KEYS = {"outputs"}  # sizes and SHA-256 of this run's files: checked against the committed files
ROUNDOFF_KEY = re.compile(r"vjm_msa.*difference")
PHYSICAL_RTOL, ROUNDOFF_RTOL = 1e-9, 0.05


def log(msg: str) -> None:
    print(f"[regen_docs] {msg}", file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------------
# Paper outputs


def run_paper(out: Path, extra: list[str], figures: bool) -> None:
    args = extra if figures or "--no-figures" in extra else [*extra, "--no-figures"]
    cmd = [sys.executable, "-m", "parastiff", "paper", "--out", str(out), "--quiet", *args]
    log("$ parastiff " + " ".join(cmd[3:]))
    subprocess.run(cmd, cwd=ROOT, check=True)


def copy_kept(src: Path, dst: Path) -> None:
    dst.mkdir(parents=True, exist_ok=True)
    for pattern in KEPT:
        for f in src.glob(pattern):
            shutil.copy2(f, dst / f.name)


def masked(key: str) -> bool:
    return bool(TIMING_KEY.search(key)) or key in ENVIRONMENT_KEYS or key in RUN_KEYS


def compare_json(old: Any, new: Any, path: str, roundoff: bool = False) -> list[str]:
    """Differences between two summary.json trees, timings and environment masked."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = [f"{path}.{k}: only in one of the two" for k in old.keys() ^ new.keys()]
        for k in sorted(old.keys() & new.keys()):
            if not masked(k):
                sub_roundoff = roundoff or bool(ROUNDOFF_KEY.search(k))
                out += compare_json(old[k], new[k], f"{path}.{k}", sub_roundoff)
        return out
    if isinstance(old, list) and isinstance(new, list):
        if len(old) != len(new):
            return [f"{path}: {len(old)} items committed, {len(new)} now"]
        return [
            d
            for i, (a, b) in enumerate(zip(old, new))
            for d in compare_json(a, b, f"{path}[{i}]", roundoff)
        ]
    if (
        isinstance(old, (int, float))
        and isinstance(new, (int, float))
        and not isinstance(old, bool)
    ):
        rtol = ROUNDOFF_RTOL if roundoff else PHYSICAL_RTOL
        same = math.isclose(old, new, rel_tol=rtol, abs_tol=0.0) or (old != old and new != new)
        return [] if same else [f"{path}: committed {old!r}, now {new!r} (rtol {rtol:g})"]
    return [] if old == new else [f"{path}: committed {old!r}, now {new!r}"]


def check_paper(committed: Path, fresh: Path) -> list[str]:
    from parastiff.paper import summary_markdown

    old = json.loads((committed / "summary.json").read_text())
    new = json.loads((fresh / "summary.json").read_text())
    pngs = lambda files: [f for f in files if not f.endswith(".png")]  # noqa: E731
    old["files"], new["files"] = pngs(old.get("files", [])), pngs(new.get("files", []))
    problems = compare_json(old, new, committed.name)
    if (committed / "summary.md").read_text() != summary_markdown(
        json.loads((committed / "summary.json").read_text())
    ):
        problems.append(f"{committed.name}/summary.md is not the rendering of its summary.json")
    problems += check_committed_files(committed)
    return problems


def check_committed_files(committed: Path) -> list[str]:
    """The committed PNGs and summary.md are the files of the run that wrote summary.json."""
    s = json.loads((committed / "summary.json").read_text())
    recorded = s.get("outputs", {})
    problems = []
    for f in s.get("files", []):
        path = committed / f
        kept = any(path.match(pattern) for pattern in KEPT)
        if not kept:
            continue
        if not path.is_file():
            problems.append(f"{committed.name}/{f} is listed in summary.json but missing")
        elif f in recorded and hashlib.sha256(path.read_bytes()).hexdigest() != recorded[f].get(
            "sha256"
        ):
            problems.append(f"{committed.name}/{f} is not the file its summary.json records")
    return problems


# ---------------------------------------------------------------------------------------------
# README blocks


def quickstart_code() -> str:
    """examples/quickstart.py without its module docstring."""
    text = QUICKSTART.read_text()
    body = re.sub(r'\A"""(?:.|\n)*?"""\n+', "", text)
    return body.strip("\n") + "\n"


def quickstart_output() -> str:
    log("$ python examples/quickstart.py")
    done = subprocess.run(
        [sys.executable, str(QUICKSTART)],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
        timeout=300,
    )
    return done.stdout


def render_quickstart(output: str) -> str:
    return (
        f"```python\n{quickstart_code()}```\n\nprints (this exact script is "
        "`examples/quickstart.py`; `python examples/quickstart.py`):\n\n"
        f"```text\n{output}```\n"
    )


def render_rust_example() -> str:
    blocks = re.findall(r"```rust\n(?:.|\n)*?```\n", CRATE_README.read_text())
    if len(blocks) != 1:
        sys.exit(f"expected one ```rust block in {CRATE_README}, found {len(blocks)}")
    return blocks[0]


def _point(p: list[float]) -> str:
    return "(" + ", ".join(f"{round(v, 9):g}" for v in p) + ")"


def _load(s: dict[str, Any]) -> str:
    load = s.get("machine_load") or {}
    before, after = load.get("load_average_1min_before"), load.get("load_average_1min_after")
    if before is None or after is None:
        return ""
    return f" (load average {before:.1f} before, {after:.1f} after)"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")  # a literal bar inside a Markdown table cell


def render_paper_results(s: dict[str, Any]) -> str:
    g, flags, t = s["grid"], s["point_flags"], s["time_s"]
    shape = "×".join(str(n) for n in g["shape"])
    rows = [
        f"| {_cell(m['load'])} | {m['min']['value_m'] * 1e3:.4f} | {_point(m['min']['at'])} "
        f"| {m['max']['value_m'] * 1e3:.4f} | {_point(m['max']['at'])} |"
        for m in s["maps"].values()
    ]
    text = [
        f"From the committed run (`parastiff paper --out docs/paper --compare-solvers`, "
        f"{shape} = {g['points']} points over the cube, its boundary included; "
        f"{flags['singular']} points on the folding edges flagged, not computed; "
        "full table: [docs/paper/summary.md](docs/paper/summary.md)):",
        "",
        "| map (VJM = MSA) | min (mm) | at (m) | max (mm) | at (m) |",
        "|---|---:|---|---:|---|",
        *rows,
        "",
        f"Four maps × {g['points']} points took {t['vjm']:.3f} s with VJM and {t['msa']:.3f} s "
        f"with MSA ({s['solver']} solver), wall time on the shared 2-core development machine"
        f"{_load(s)}: "
        f"MSA takes {t['msa'] / t['vjm']:.1f}× the time of VJM "
        "(the paper: 97 s for VJM and 4.5 s for MSA per map, in Python). "
        "VJM and MSA agree: their stiffness matrices to "
        f"{s['max_vjm_msa_stiffness_relative_difference']:.1e} relative "
        f"(max\\|K_MSA − K_VJM\\| / max\\|K_VJM\\| per point, largest over the grid; the "
        f"threshold {s['agreement_threshold']:g}), the deflections to "
        f"{s['max_vjm_msa_difference_m']:.1e} m "
        f"({s['max_vjm_msa_relative_difference']:.1e} of the deflection, not held to the "
        "threshold; the paper: ~1e-15 m); the three measures: "
        "[docs/paper.md](docs/paper.md#7-how-vjm-and-msa-are-compared).",
    ]
    solvers = s.get("msa_solver_time_s")
    if solvers:
        text[-1] += (
            " One map with the paper's own formulation, the 102×102 aggregated system per leg, "
            f"takes {solvers['dense']:.2g} s (dense LU) or {solvers['sparse']:.2g} s (sparse LU)."
        )
    return "\n".join(text) + "\n"


def _benchmarks_line(text: str, prefix: str) -> str:
    """The Machine section's bullet of BENCHMARKS.md that starts with ``prefix``, without it."""
    for line in text.splitlines():
        if line.startswith(f"- {prefix}"):
            return line[len(prefix) + 2 :].strip()
    sys.exit(f"BENCHMARKS.md has no '- {prefix}' line (rerun benches/report.py)")


def render_speed(benchmarks: str) -> str:
    """The README's speed summary: BENCHMARKS.md's targets table and the run it comes from,
    copied (never retyped), so the README cannot disagree with the report."""
    lines = benchmarks.splitlines()
    try:
        start = lines.index("## Targets (issues 5, 8, 11)") + 1
    except ValueError:
        sys.exit("BENCHMARKS.md has no targets section (rerun benches/report.py)")
    table = []
    for line in lines[start:]:
        if line.startswith("|"):
            table.append(line)
        elif table:
            break
    cpu = _benchmarks_line(benchmarks, "CPU:")
    run = _benchmarks_line(benchmarks, "parastiff commit")
    return (
        f"The speed targets, as `benches/report.py` measured them at parastiff commit {run}, "
        f"on {cpu}: criterion medians on a shared virtual machine, whose speed drifts from "
        "minute to minute.\n\n" + "\n".join(table) + "\n"
    )


def render_check_time(t: dict[str, Any] | None) -> str:
    """The README's test-command timing, from ``docs/check_time.json`` (``scripts/time_check.py``,
    a cold-clone run of ``scripts/check.sh``), never typed by hand; None: not measured yet."""
    if t is None:
        return "Not measured at this commit: `python3 scripts/time_check.py` measures it.\n"
    rows = "\n".join(f"| {s['step']} | {s['wall_s']} | {s['cpu_s']} |" for s in t["steps"])
    pip = next(s for s in t["steps"] if s["step"].startswith("pip install"))
    return (
        f"From a fresh clone (empty `target/`, new `.venv`; crates and wheels from the local "
        f"caches), `bash scripts/check.sh` took **{t['wall_s'] / 60:.1f} min** wall and "
        f"**{t['cpu_s']} s of CPU** at commit {t['commit']} ({t['date']}; {t['cpu']}, "
        f"{t['logical_cpus']} logical CPUs, load average {t['load_average_before']} before, "
        f"{t['load_average_after']} after). `python3 scripts/time_check.py` measured it and "
        "rewrites `docs/check_time.json`, from which this paragraph is generated. Its first "
        f"`pip install .[test]` (the bindings in the dev profile, linking the core that `cargo "
        f"test` compiled; the test extras from pip's cache) took "
        f"{pip['wall_s']} s wall and {pip['cpu_s']} s of CPU.\n\n"
        "| step | wall (s) | CPU (s) |\n|---|---:|---:|\n" + rows + "\n"
    )


def render_blocks(output: str) -> dict[str, str]:
    summary = json.loads((ROOT / "docs" / "paper" / "summary.json").read_text())
    return {
        "quickstart": render_quickstart(output),
        "rust-example": render_rust_example(),
        "paper-results": render_paper_results(summary),
        "speed": render_speed((ROOT / "BENCHMARKS.md").read_text()),
        "check-time": render_check_time(
            json.loads(CHECK_TIME.read_text()) if CHECK_TIME.exists() else None
        ),
    }


def block_pattern(name: str) -> re.Pattern[str]:
    return re.compile(
        rf"(<!-- BEGIN generated:{name} [^\n]*-->\n)((?:.|\n)*?)"
        rf"(<!-- END generated:{name} -->)"
    )


def readme_blocks(text: str, names: list[str]) -> dict[str, str]:
    found = {}
    for name in names:
        m = block_pattern(name).search(text)
        if not m:
            sys.exit(f"README.md has no generated:{name} block (markers missing)")
        found[name] = m.group(2)
    return found


def write_readme(blocks: dict[str, str]) -> None:
    text = README.read_text()
    readme_blocks(text, list(blocks))  # all markers present
    for name, body in blocks.items():
        text = block_pattern(name).sub(lambda m, b=body: m.group(1) + b + m.group(3), text)
    README.write_text(text)


def check_readme(blocks: dict[str, str]) -> list[str]:
    current = readme_blocks(README.read_text(), list(blocks))
    problems = []
    for name, body in blocks.items():
        if current[name] != body:
            problems.append(
                f"README.md block generated:{name} differs from what the script renders"
            )
    return problems


# ---------------------------------------------------------------------------------------------


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing")
    ap.add_argument(
        "--benchmarks", action="store_true", help="also BENCHMARKS.md (report.py --reuse)"
    )
    args = ap.parse_args()
    problems: list[str] = []
    with tempfile.TemporaryDirectory(prefix="parastiff-docs-") as tmp:
        for rel, extra in PAPER_RUNS.items():
            fresh = Path(tmp) / rel
            run_paper(fresh, extra, figures=not args.check)
            if args.check:
                problems += check_paper(ROOT / rel, fresh)
            else:
                copy_kept(fresh, ROOT / rel)
        drawing = Path(tmp) / "tripteron.png" if args.check else ROOT / "docs" / "tripteron.png"
        log("$ python scripts/draw_tripteron.py")
        subprocess.run([sys.executable, str(DRAWING), str(drawing)], cwd=ROOT, check=True)
    if args.benchmarks and not args.check:
        # First, so that the README's speed block is rendered from the new BENCHMARKS.md.
        subprocess.run([sys.executable, "benches/report.py", "--reuse"], cwd=ROOT, check=True)
    blocks = render_blocks(quickstart_output())
    if args.check:
        problems += check_readme(blocks)
    else:
        write_readme(blocks)
    for p in problems:
        print(f"stale: {p}", file=sys.stderr)
    if problems:
        print(
            "generated docs are stale: run `.venv/bin/python scripts/regen_docs.py` and commit",
            file=sys.stderr,
        )
        return 1
    log("generated docs are current" if args.check else "generated docs written")
    return 0


if __name__ == "__main__":
    sys.exit(main())
