"""Criterion results as report tables: reading every bench ID of a group, grouping by prefix,
pairing the generic ``Model`` cases with the closed form, and the one ratio wording.

Pure functions (no cargo, no timing), used by ``benches/report.py`` and tested by
``benches/python/test_report.py``.

A criterion ``full_id`` is ``GROUP/a/b/.../last``. In a group table a *row* is everything
between the group and the last component (``vjm``, ``model-tripteron/vjm``) and a *column* is
the last component (a pose name, or a map size); rows are grouped by their first component (the
*prefix*: ``vjm``, ``model-tripteron``, ``gough-stewart``), so cases added to the benches appear
without changing the report.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

#: The closed-form Tripteron's generic-model twin: a component naming the ``tripteron`` preset
#: of ``Model`` (``model-tripteron``, ``tripteron-model``, ``model_tripteron``), or ``model``
#: followed by a ``tripteron`` component. ``tripteron-platform`` is another robot.
MODEL_TRIPTERON = re.compile(r"^(model[-_:]?tripteron|tripteron[-_:]?model)$")


def read_criterion(root: Path) -> dict[str, dict]:
    """full_id -> {median, lo, hi} (ns), from every ``new/`` directory under ``root``."""
    out = {}
    for bench in Path(root).glob("**/new/benchmark.json"):
        meta = json.loads(bench.read_text())
        est = json.loads((bench.parent / "estimates.json").read_text())["median"]
        out[meta["full_id"]] = {
            "median": est["point_estimate"],
            "lo": est["confidence_interval"]["lower_bound"],
            "hi": est["confidence_interval"]["upper_bound"],
        }
    return out


def group_table(
    medians: dict[str, float], group: str, col_order: list[str] | None = None
) -> tuple[list[str], list[str], dict]:
    """Rows, columns and cells ``{(row, col): median}`` of every ID under ``group/``.

    Rows are sorted; columns named in ``col_order`` come first in that order, then numeric
    columns by value, then the others alphabetically.
    """
    cells = {}
    for fid, t in medians.items():
        parts = fid.split("/")
        if parts[0] != group or len(parts) < 3:
            continue
        cells[("/".join(parts[1:-1]), parts[-1])] = t
    rows = sorted({r for r, _ in cells})
    order = {c: i for i, c in enumerate(col_order or [])}
    cols_seen = sorted(
        {c for _, c in cells}, key=lambda c: (order.get(c, len(order)), _column_key(c))
    )
    return rows, cols_seen, cells


def _column_key(c: str):
    return (0, float(c), "") if re.fullmatch(r"\d+(\.\d+)?", c) else (1, 0.0, c)


def prefix_of(row: str) -> str:
    """The first component of a row (``model-tripteron/vjm`` -> ``model-tripteron``)."""
    return row.split("/", 1)[0]


def grouped_rows(rows: list[str], first: list[str] | None = None) -> dict[str, list[str]]:
    """Rows by prefix. Rows whose prefix is in ``first`` (in that order, e.g. the closed-form
    methods) come first, merged under the key ``""``; then one entry per other prefix, sorted."""
    first = first or []
    out: dict[str, list[str]] = {
        "": [r for f in first for r in rows if r == f or r.startswith(f + "/")]
    }
    for r in rows:
        if r in out[""]:
            continue
        out.setdefault(prefix_of(r), []).append(r)
    if not out[""]:
        del out[""]
    return out


def closed_form_twin(fid: str) -> str | None:
    """The closed-form ID that a generic-``Model`` Tripteron ID is measured against, or None.

    ``G/model-tripteron/vjm/centre`` -> ``G/vjm/centre``; ``G/model/tripteron/vjm/centre`` ->
    ``G/vjm/centre``.
    """
    parts = fid.split("/")
    for i, p in enumerate(parts[1:], start=1):
        if MODEL_TRIPTERON.match(p):
            return "/".join(parts[:i] + parts[i + 1 :])
        if p == "model" and i + 1 < len(parts) and parts[i + 1] == "tripteron":
            return "/".join(parts[:i] + parts[i + 2 :])
    return None


def model_pairs(medians: dict[str, float]) -> list[tuple[str, str, float]]:
    """(model ID, closed-form ID, model time ÷ closed-form time) for every pair present."""
    out = []
    for fid in sorted(medians):
        twin = closed_form_twin(fid)
        if twin and twin in medians and medians[twin] and medians[fid]:
            out.append((fid, twin, medians[fid] / medians[twin]))
    return out


def takes(x: str, ratio: float | None, y: str) -> str:
    """The one ratio wording of the report: "X takes N× the time of Y"."""
    if ratio is None or not math.isfinite(ratio):
        return f"{x} vs {y}: –"
    return f"{x} takes {fmt_ratio(ratio)} the time of {y}"


def fmt_ratio(r: float | None) -> str:
    if r is None or not math.isfinite(r):
        return "–"
    return f"{r:,.0f}×" if r >= 100 else f"{r:.3g}×"


def fmt_time(ns: float | None) -> str:
    if ns is None or not math.isfinite(ns):
        return "–"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def markdown_table(header: list[str], rows: list[list[str]]) -> list[str]:
    """A GitHub markdown table, one string per line."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def median_of(values: list[float | None]) -> float | None:
    """Median of the present values (the middle one; the lower middle for an even count)."""
    v = sorted(x for x in values if x is not None)
    return v[(len(v) - 1) // 2] if v else None


def group_markdown(
    medians: dict[str, float],
    group: str,
    first: list[str],
    reference: str | None,
    reference_name: str = "VJM",
    col_order: list[str] | None = None,
) -> list[str]:
    """Every ID of ``group`` as tables by prefix: one row per case, one column per last
    component, the row's median, and (if ``reference`` is a row) "takes N× the time of" it."""
    rows, cols, cells = group_table(medians, group, col_order)
    if not rows:
        return [f"*No results for group `{group}`.*"]
    ref = median_of([cells.get((reference, c)) for c in cols]) if reference else None
    lines = []
    for prefix, rs in grouped_rows(rows, first).items():
        if prefix:
            lines += ["", f"**{prefix}**", ""]
        body = []
        for r in rs:
            vals = [cells.get((r, c)) for c in cols]
            m = median_of(vals)
            row = [r, *(fmt_time(v) for v in vals), fmt_time(m)]
            if ref:
                row.append(fmt_ratio(m / ref) if m else "–")
            body.append(row)
        header = ["case", *cols, "median"] + (
            [f"takes N× the time of {reference_name}"] if ref else []
        )
        lines += markdown_table(header, body)
    return lines
