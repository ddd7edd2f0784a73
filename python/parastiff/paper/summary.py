"""``summary.md`` of ``parastiff paper``: the run's numbers beside the paper's.

This module only formats a summary dict (the content of ``summary.json``, as
:func:`parastiff.paper.run_paper` returns it) as Markdown.
"""

from __future__ import annotations

from typing import Any

from ..report_text import mm_text, point_text

__all__ = ["summary_markdown"]

#: How the rotation rows of the summary read.
_ROTATION_LOADS = {
    "fx": "force along +X",
    "fy": "force along +Y",
    "fz": "force along +Z",
    "any": "force in the worst direction for rotation",
}


def _cell(text: str) -> str:
    """Escapes a Markdown table cell."""
    return text.replace("|", "\\|")


def summary_markdown(s: dict[str, Any]) -> str:
    """The human-readable summary.md of a ``parastiff paper`` run."""
    g = s["grid"]
    fl = s["point_flags"]
    lines = [
        "# parastiff paper — summary",
        "",
        f"Grid: {g['shape'][0]}×{g['shape'][1]}×{g['shape'][2]} = {s['grid_points']} points, "
        f"x ∈ [{g['x']['min']:g}, {g['x']['max']:g}], y ∈ [{g['y']['min']:g}, {g['y']['max']:g}], "
        f"z ∈ [{g['z']['min']:g}, {g['z']['max']:g}] m"
        + (" (the authors' interior grid)" if g.get("paper_grid") else "")
        + f"; regular {fl['ok']}, singular {fl['singular']}, unreachable {fl['unreachable']}.",
        "",
        "Parameters: " + ", ".join(f"`{k}` = {v}" for k, v in s["parameters"].items()) + ".",
        "",
        "## Deflection maps (VJM; MSA identical to the precision below)",
        "",
        "| map | load | min (mm) | at (m) | max (mm) | at (m) |",
        "|---|---|---:|---|---:|---|",
    ]
    figs = {"fx": "Fig. 4a", "fy": "Fig. 4b", "fz": "Fig. 4c", "worst": "Fig. 5"}
    for k, m in s["maps"].items():
        lines.append(
            f"| {figs.get(k, k)} `{k}` | {_cell(m['load'])} | {m['min']['value_m'] * 1e3:.4f} | "
            f"{point_text(m['min']['at'])} "
            f"| {m['max']['value_m'] * 1e3:.4f} | {point_text(m['max']['at'])} |"
            if m["min"]["value_m"] is not None
            else f"| {figs.get(k, k)} `{k}` | {_cell(m['load'])} | n/a | | n/a | |"
        )
    lines += _reference_lines(s)
    lines += _timing_lines(s)
    c = s.get("claims")
    if c:
        c1 = c["claim1"]
        lines += [
            "## The paper's claims (§VI), measured",
            "",
            f"**Claim 1** — {c1['statement']}: "
            f"{'holds' if c1['holds'] else 'does NOT hold'} (criterion: share of variance "
            "explained by the "
            f"distance ≥ {c1['threshold_variance_explained']}).",
            "",
            "| load | leg | variance explained by distance | Spearman ρ | max deviation at "
            "equal distance (mm) | max at (m) | its distance / largest (m) |",
            "|---|---|---:|---:|---:|---|---|",
        ]
        for k, r in c1["per_axis"].items():
            lines.append(
                f"| {k} | {r['leg']} | {r['variance_explained_by_distance']:.4f} | "
                f"{r['spearman_rho']:.4f} | "
                f"{r['max_abs_deviation_within_equal_distance_m'] * 1e3:.4f} | "
                f"{point_text(r['max_at'])} | "
                f"{r['distance_at_max_m']:.4f} / {r['largest_distance_m']:.4f} |"
            )
        c2 = c["claim2"]
        far = ", ".join(point_text(p) for p in c2["farthest_points"])
        d = c2["worst_point_distances_m"]
        if c2["exact"]:
            verdict = "holds exactly"
        elif c2["holds"]:
            verdict = "holds to within the tolerance (not exactly)"
        else:
            verdict = "does NOT hold"
        lines += [
            "",
            f"**Claim 2** — {c2['statement']}: {verdict}. "
            f"Worst point {point_text(c2['worst_point'])} with {mm_text(c2['worst_deflection_m'])} "
            f"(distances X {d['X']:.4f}, Y {d['Y']:.4f}, Z {d['Z']:.4f} m); regular point(s) "
            f"farthest from the Y and Z lines (max r_Y² + r_Z²): {far}, deflection "
            f"{mm_text(c2['farthest_point_deflection_m'])} (relative gap {c2['relative_gap']:.2e}, "
            f"tolerance {c2['gap_tolerance']:g}; {c2['distance_worst_to_farthest_m']:.3g} m "
            f"apart); {c2['points_farther_than_worst_point']} regular point(s) are farther "
            "than the worst point.",
        ]
        e = c["equal_points"]
        if e.get("deflection_m") is not None:
            vals = ", ".join(f"{v * 1e3:.6f}" for v in e["deflection_m"])
            lines += [
                "",
                f"**Remark** — {e['statement']}: "
                f"{'holds' if e['holds'] else 'only approximately (not to 1e-9)'}: "
                f"{vals} mm (relative spread {e['relative_spread']:.2e}; flags "
                f"{', '.join(e['flags'])}).",
            ]
        else:
            lines += [
                "",
                f"**Remark** — {e['statement']}: not checked, flags {', '.join(e['flags'])}.",
            ]
    k = s.get("condition_number")
    if k:
        lines += [
            "",
            f"Condition number of K (VJM) over the regular points: {k['min']:.4g} at "
            f"{point_text(k['min_at'])} … {k['max']:.4g} at {point_text(k['max_at'])} "
            "(2-norm; K mixes N/m and N*m/rad).",
        ]
    lines += [
        "",
        "Files: " + ", ".join(f"`{f}`" for f in s["files"]) + ".",
        "",
    ]
    return "\n".join(lines)


def _times(a: float, b: float) -> str:
    """'A takes r× the time of B' with r = a / b, in the one wording used everywhere."""
    return f"{a / b:.2g}×" if b > 0 else "n/a"


def _reference_lines(s: dict[str, Any]) -> list[str]:
    """The authors' colour-bar ranges beside parastiff's on the same grid and loads."""
    ref = s.get("authors_grid_ranges_mm")
    if not ref:
        return []
    pr = s["paper"]["map_ranges_mm"]

    def rng(r: dict[str, Any]) -> str:
        return "n/a" if r["min_mm"] is None else f"{r['min_mm']:.3f} – {r['max_mm']:.3f}"

    lines = [
        "",
        "### Beside the maps published with the authors' code (9³ grid 0.1…0.9 m)",
        "",
        "| load | authors' colour bar (mm) | parastiff, same grid and load (mm) | "
        "parastiff within the bar |",
        "|---|---:|---:|---|",
    ]
    rows = [(k, pr["axis_1000N"], ".2f") for k in ("fx", "fy", "fz")]
    for key, (lo, hi), f in [*rows, ("fxyz", pr["fxyz_1000N"], ".1f")]:
        r = ref[key]
        lines.append(
            f"| {_cell(r['load'])} | {lo:{f}} – {hi:{f}} | {rng(r)} | {_within(r, lo, hi)} |"
        )
    lines += [
        "",
        "A colour bar's ends bound the plotted values, so the authors' maps lie within the "
        "ranges shown, not necessarily at their ends.",
    ]
    return lines


def _within(r: dict[str, Any], lo: float, hi: float) -> str:
    """Whether parastiff's range [min, max] lies inside the bar [lo, hi], else by how much not."""
    if r["min_mm"] is None:
        return "n/a"
    out = []
    if r["min_mm"] < lo:
        out.append(f"min {lo - r['min_mm']:.3f} mm below")
    if r["max_mm"] > hi:
        out.append(f"max {r['max_mm'] - hi:.3f} mm above")
    return "yes" if not out else "no: " + ", ".join(out)


def _timing_lines(s: dict[str, Any]) -> list[str]:
    """§VII: the timings and the VJM–MSA difference, beside the paper's numbers."""
    t, p = s["time_s"], s["paper"]
    lines = [
        "",
        "## VJM vs MSA (§VII)",
        "",
        "| | parastiff VJM | parastiff MSA | paper VJM | paper MSA |",
        "|---|---:|---:|---:|---:|",
        f"| wall time, 4 maps × {s['grid_points']} points (s) | {t['vjm']:.3f} | "
        f"{t['msa']:.3f} | {p['time_s']['vjm']:g} | {p['time_s']['msa']:g} |",
        f"| regular poses per second | {s['poses_per_s']['vjm']:.4g} | "
        f"{s['poses_per_s']['msa']:.4g} | | |",
        "",
        f"parastiff: MSA takes **{_times(t['msa'], t['vjm'])}** the time of VJM (MSA solver: "
        f"{s['solver']}). Paper: MSA takes {_times(p['time_s']['msa'], p['time_s']['vjm'])} "
        f"the time of VJM ({p['time_note']}).",
    ]
    ld = s.get("machine_load") or {}
    if ld.get("load_average_1min_before") is not None:
        lines += [
            "",
            f"Load average (1 min) on this machine's {ld['cpus']} logical CPUs: "
            f"{ld['load_average_1min_before']:.2f} before the timed maps, "
            f"{ld['load_average_1min_after']:.2f} after; a load above the CPU count means other "
            "processes competed for the CPUs and the wall times above are inflated.",
        ]
    st = s.get("msa_solver_time_s")
    if st:
        lines += [
            "",
            "Wall time of one map (1000 N along +X, whole grid) per solver:",
            "",
            "| " + " | ".join(("VJM" if k == "vjm" else f"MSA {k}") for k in st) + " |",
            "|" + "---:|" * len(st),
            "| " + " | ".join(f"{v:.3f} s" for v in st.values()) + " |",
        ]
    lines += _agreement_lines(s)
    rot = s.get("rotation_max_rad") or {}
    if rot:
        lines += [
            "",
            "Largest platform rotation |[rx, ry, rz]| over the grid (`rotation.png`): "
            + ", ".join(
                f"{_ROTATION_LOADS.get(k, k)} {v * 1e3:.3g} mrad"
                for k, v in rot.items()
                if v is not None
            )
            + f" (|F| = {s['force_N']:g} N).",
        ]
    return [*lines, ""]


def _agreement_lines(s: dict[str, Any]) -> list[str]:
    """VJM against MSA in the three measures of docs/paper.md ("How VJM and MSA are
    compared"): K relative (the one the threshold bounds), the deflection in m (the paper's)
    and the deflection relative (fig6.png)."""
    d, r = s["max_vjm_msa_difference_m"], s["max_vjm_msa_relative_difference"]
    k, limit = s.get("max_vjm_msa_stiffness_relative_difference"), s["agreement_threshold"]
    if d is None:
        return []
    lines = ["", "VJM against MSA (the measures: docs/paper.md, “How VJM and MSA are compared”):"]
    lines.append("")
    if k is not None:
        verdict = "below" if k < limit else "ABOVE"
        lines.append(
            f"- stiffness K, max|K_MSA − K_VJM| / max|K_VJM| per point: largest **{k:.2g}**, "
            f"{verdict} the agreement threshold {limit:g} (the bound the tests hold every pose "
            "to);"
        )
    lines += [
        f"- deflection d = [dx, dy, dz], |d_VJM − d_MSA|: largest **{d:.2g} m** (the paper's "
        f"Fig. 6 measure; the paper: ~{s['paper']['max_vjm_msa_difference_m']:g} m);",
        f"- the same relative to the deflection, |d_VJM − d_MSA| / |d_VJM| (`fig6.png`): "
        f"largest **{r:.2g}** — not held to {limit:g}: solving t = K⁻¹ w amplifies K's "
        "relative difference by up to about K's condition number (its range ends this summary).",
    ]
    return lines
