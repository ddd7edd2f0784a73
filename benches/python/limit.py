"""The report's "limit" section and the NumPy side-by-side table, rendered from measured inputs.

Pure functions, used by ``benches/report.py`` and tested by ``benches/python/test_report.py``:

- the machine's peak f64 rate per core, from ``peak_fma`` built with the benches' flags (and,
  if given, the same source built for the native CPU: what the hardware could do);
- flops per pose, counted by instrumentation (``flop_count.py``);
- the fraction of peak = flops per pose ÷ (time per pose × peak);
- parastiff vs NumPy from ``side_by_side.py``.
"""

from __future__ import annotations

from bench_tables import fmt_ratio, fmt_time, markdown_table, takes

#: Issue 11's target for the side-by-side: parastiff at least this many times faster than NumPy.
NUMPY_TARGET = 25.0
#: Largest relative difference of K accepted as "the same": both are exact formulations of the
#: same model in f64; the gap is rounding (measured ~1e-13).
SAME_K_TOL = 1e-10


def fraction_of_peak(
    flops_per_pose: float | None, ns_per_pose: float | None, peak_gflops: float | None
) -> float | None:
    """flops ÷ (time × peak); flops per ns are GFLOP/s, so this is (flops/ns) ÷ peak."""
    if not (flops_per_pose and ns_per_pose and peak_gflops):
        return None
    return flops_per_pose / ns_per_pose / peak_gflops


def pct(x: float | None) -> str:
    return "–" if x is None else (f"{100 * x:.2g} %" if x < 0.1 else f"{100 * x:.1f} %")


def gflops(x: float | None) -> str:
    return "–" if not x else f"{x:.3g}"


def limit_markdown(
    peak: dict | None,
    native: dict | None,
    rustflags: str,
    cfg_features: list[str],
    flops: dict[str, dict | None],
    times_ns: dict[str, float | None],
) -> list[str]:
    """The "limit" section: peak, flops per pose, fraction reached (per method in ``flops``)."""
    w: list[str] = ["## Limit: flops per pose against the machine's peak", ""]
    feats = ", ".join(f"`{f}`" for f in cfg_features) or "none reported"
    w.append(
        f"Build: `RUSTFLAGS={rustflags or '(unset)'}`; "
        f"`rustc --print cfg` target features: {feats}."
    )
    w.append("")
    if not peak:
        w += ["*Peak not measured* (`peak_fma` failed or was not built).", ""]
    else:
        fused = (
            "fused `mul_add`"
            if peak.get("fused_fma")
            else "a separate multiply and add (the build has no `fma`)"
        )
        w.append(
            f"**Peak** (`benches/src/bin/peak_fma.rs`, built with the benches' profile and flags: "
            f"{peak.get('chains')} independent chains of `acc·a + b`, {fused}, 2 flops each, best "
            f"repeat, one core): scalar f64 **{gflops(peak.get('scalar_gflops'))} GFLOP/s**; "
            f"{peak.get('simd_width_f64')}-lane f64 SIMD (the widest the build enables) "
            f"**{gflops(peak.get('simd_gflops'))} GFLOP/s**. The scalar kernel stores each step "
            "through `black_box` to stop the compiler packing it, so it is a lower bound. "
            "Target features `peak_fma` was compiled with (its own `cfg!`): "
            + (", ".join(f"`{f}`" for f in peak.get("target_features", [])) or "none")
            + "."
        )
        if native:
            w.append("")
            w.append(
                f"For comparison, the same source built with `-C target-cpu=native` "
                f"({native.get('simd_width_f64')} lanes, "
                f"{'fused FMA' if native.get('fused_fma') else 'no FMA'}): "
                f"**{gflops(native.get('simd_gflops'))} GFLOP/s** — what this core's hardware can "
                "do, which the benches' build cannot reach."
            )
        w.append("")
    peak_build = (peak or {}).get("simd_gflops")
    peak_hw = (native or {}).get("simd_gflops")
    rows = []
    for m, f in flops.items():
        t = times_ns.get(m)
        fl = f["per_pose"]["f64_flops"] if f and f.get("available") else None
        ins = f["per_pose"]["instructions"] if f and f.get("available") else None
        rows.append(
            [
                m,
                f"{fl:,.0f}" if fl else "–",
                f"{ins:,.0f}" if ins else "–",
                fmt_time(t),
                gflops(fl / t if fl and t else None),
                pct(fraction_of_peak(fl, t, peak_build)),
                pct(fraction_of_peak(fl, t, peak_hw)),
            ]
        )
    w.append(
        "**Flops per pose** of `Tripteron::stiffness` on the paper's robot, *counted by "
        "instrumentation*: `perf stat -e fp_arith_inst_retired.*` is not supported in this VM "
        "(no PMU), so `benches/python/flop_count.py` runs `op_count` under "
        "`valgrind --tool=callgrind --dump-instr=yes`, looks up every executed instruction in "
        "`objdump -d`, and counts f64 add/sub/mul/div/sqrt as 1 flop per lane and an FMA as 2 "
        "(difference of two pose counts, so start-up cancels). Time per pose: the criterion "
        "median of `stiffness_per_pose/METHOD/*`. Fraction of peak = flops ÷ (time × peak)."
    )
    w.append("")
    w += markdown_table(
        [
            "method",
            "f64 flops / pose (counted)",
            "instructions / pose",
            "time / pose",
            "GFLOP/s",
            "of the build's SIMD peak",
            "of the native peak",
        ],
        rows,
    )
    w.append("")
    return w


def same_k_sentence(max_rel_diff: float) -> str:
    """Whether the two agree: within ``SAME_K_TOL``, or a loud warning (never a silent claim)."""
    if max_rel_diff <= SAME_K_TOL:
        return f"Same K (≤ {SAME_K_TOL:g})."
    return f"**K differs** (more than {SAME_K_TOL:g}): the timings compare different results."


def side_by_side_markdown(sbs: dict | None, command: str, quick: bool = False) -> list[str]:
    """The parastiff-vs-NumPy table (one run, same poses, per core) with the target."""
    w = ["## Side by side: parastiff vs the vectorised NumPy VJM (from Python, one core)", ""]
    if not sbs or not sbs.get("available"):
        reason = (sbs or {}).get("reason", "the script failed")
        return [*w, f"*Skipped*: {reason}.", ""]
    w.append(
        f"`benches/python/side_by_side.py`: both called from Python on the same {sbs['n']:,} poses "
        f"(seeded, [0.05, 0.95]³), alternately, median of {sbs['repeats']} calls each, "
        "in one process:"
    )
    w += ["", "```sh", command, "```", ""]
    ratio = sbs["speedup"]
    w += markdown_table(
        ["", "per call", "per pose"],
        [
            [
                'parastiff `Tripteron().stiffness(points, method="vjm")`',
                fmt_time(sbs["parastiff_s"] * 1e9),
                fmt_time(sbs["parastiff_us_per_pose"] * 1e3),
            ],
            [
                "NumPy `vjm_numpy.stiffness(points)`",
                fmt_time(sbs["numpy_s"] * 1e9),
                fmt_time(sbs["numpy_us_per_pose"] * 1e3),
            ],
        ],
    )
    w.append("")
    verdict = "**met**" if ratio >= NUMPY_TARGET else "**not met**"
    if quick:
        verdict = "no verdict in a `--quick` run"
    w.append(
        f"{takes('NumPy', ratio, 'parastiff')} (target: ≥ {NUMPY_TARGET:g}×: {verdict}). "
        f"{same_k_sentence(sbs['max_rel_diff'])} Largest relative difference "
        f"{sbs['max_rel_diff']:.2e} (per pose, largest entry difference ÷ largest entry of "
        "NumPy's K)."
    )
    w.append("")
    blas = sbs.get("blas")
    if isinstance(blas, list):
        desc = (
            "; ".join(
                f"{b.get('internal_api')} {b.get('version')} ({b.get('architecture')} kernel, "
                f"{b.get('num_threads')} thread(s))"
                for b in blas
            )
            or "none loaded"
        )
    else:
        desc = str(blas)
    env = (
        ", ".join(f"{k}={v}" for k, v in (sbs.get("env") or {}).items() if v is not None)
        or "none set"
    )
    w.append(f"BLAS (threadpoolctl): {desc}. Thread/kernel variables in that run: {env}.")
    w.append("")
    return w


__all__ = [
    "NUMPY_TARGET",
    "fmt_ratio",
    "fraction_of_peak",
    "limit_markdown",
    "side_by_side_markdown",
]
