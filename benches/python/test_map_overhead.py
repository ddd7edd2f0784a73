"""The map-overhead section of BENCHMARKS.md: its verdict follows the worst ratio, and
``--write`` replaces its block in place (once, whatever was there), never a second copy."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import map_overhead


def _result(*ratios: float) -> dict:
    rows = [
        {
            "robot": f"r{i}",
            "function": "deflection_map",
            "points": 1000,
            "map_ns_per_point": 110.0,
            "batch_ns_per_point": 100.0,
            "ratio": r,
            "ratio_range": [r - 0.01, r + 0.01],
        }
        for i, r in enumerate(ratios)
    ]
    return {"n": 10, "rounds": 3, "rows": rows}


def test_the_verdict_is_the_worst_ratio_against_1_1() -> None:
    met = "\n".join(map_overhead.markdown(_result(1.02, 1.09), "cmd"))
    assert "worst 1.090×: **met**" in met
    missed = "\n".join(map_overhead.markdown(_result(1.02, 1.2), "cmd"))
    assert "**not met**" in missed and "1.200×" in missed
    assert "Not measured" in "\n".join(map_overhead.markdown(None, "cmd"))


def test_write_replaces_the_block_once(tmp_path: Path) -> None:
    f = tmp_path / "B.md"
    f.write_text("# head\n\ntext\n", encoding="utf-8")
    map_overhead.write_block(f, map_overhead.markdown(_result(1.05), "first"))
    map_overhead.write_block(f, map_overhead.markdown(_result(1.5), "second"))
    text = f.read_text(encoding="utf-8")
    assert text.startswith("# head\n\ntext\n")
    assert text.count(map_overhead.BEGIN) == 1 and text.count(map_overhead.END) == 1
    assert "second" in text and "first" not in text and "1.500×" in text
