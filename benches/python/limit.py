"""The report's "limit" section and the NumPy side-by-side table, rendered from measured inputs.

Pure functions, used by ``benches/report.py`` and tested by ``benches/python/test_report.py``:

- the machine's peak f64 rate per core, from ``peak_fma`` built with the benches' flags (and,
  if given, the same source built for the native CPU: what the hardware could do);
- flops per pose, counted by instrumentation (``flop_count.py``);
- the fraction of peak = flops per pose ÷ (time per pose × peak);
- what bounds the time per pose: the instruction mix (``flop_count.MIX_CLASSES``) and the
  figures computed from it (the flops' floor at the native peak, FP arithmetic's share of the
  instructions, lanes per packed instruction, the instruction rate);
- parastiff vs NumPy from ``side_by_side.py``.
"""

from __future__ import annotations

from bench_tables import fmt_ratio, fmt_time, markdown_table, takes
from flop_count import MIX_CLASSES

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
    w += bounds_markdown(flops, times_ns, native)
    return w


NOT_MEASURED = "not measured"


def _n(x: float) -> str:
    """A per-pose count, to the nearest instruction (start-up leaves fractions of one)."""
    return f"{x:,.0f}"


def _mix(f: dict | None) -> dict | None:
    """The ``mix`` of a ``flop_count.measure`` result, or None if it was not measured."""
    return f.get("mix") if f and f.get("available") else None


def _why(f: dict | None) -> str:
    """Why a method has no mix: the measurement's own reason, or what is missing."""
    if f and f.get("available"):
        return "the flop count has no instruction mix"
    return (f or {}).get("reason", "no callgrind run")


def mix_table(flops: dict[str, dict | None]) -> list[str]:
    """Instructions per pose by ``MIX_CLASSES`` class, and % of all, one column pair a method."""
    header = ["class", "holds"]
    for m in flops:
        header += [f"{m} / pose", f"{m} %"]
    rows = []
    for cls, (label, holds) in [*MIX_CLASSES.items(), ("all", ("**all**", "every instruction"))]:
        row = [label, holds]
        for f in flops.values():
            mix = _mix(f)
            if mix is None:
                row += [NOT_MEASURED, "–"]
                continue
            total = f["per_pose"]["instructions"]
            x = total if cls == "all" else mix.get(cls)
            if x is None:  # a class this result does not have: say so, never a 0
                row += [NOT_MEASURED, "–"]
                continue
            row += [_n(x), f"{100 * x / total:.1f} %" if total else "–"]
        rows.append(row)
    return markdown_table(header, rows)


def _of(mix: dict, key: str, total: float | None) -> str:
    """``mix[key]`` per pose with its share of ``total``, or "not measured" if it is absent."""
    x = mix.get(key)
    if x is None:
        return NOT_MEASURED
    return f"{_n(x)} ({pct(x / total)})" if total else _n(x)


#: The verdict's threshold: below this share of the measured time taken by the counted flops
#: at the native peak, the flops are reported as not what bounds the time.
FLOPS_BOUND_SHARE = 0.5


def bounds_sentences(
    method: str, f: dict | None, t_ns: float | None, native: dict | None
) -> list[str]:
    """One method's computed statements: every number comes from ``f`` (``flop_count.measure``),
    ``t_ns`` (time per pose) and ``native`` (``peak_fma`` for the native CPU); a missing input
    gives "not measured" in the sentence that needs it."""
    mix = _mix(f)
    if mix is None:
        return [f"- **{method}**: instruction mix {NOT_MEASURED} ({_why(f)})."]
    pp = f["per_pose"]
    flops, ins = pp["f64_flops"], pp["instructions"]
    peak = (native or {}).get("simd_gflops")
    width = (native or {}).get("simd_width_f64")
    fp = mix.get("fp_arith_instructions")
    out = [f"- **{method}**:"]
    floor = flops / peak if peak and flops else None  # flops ÷ (flops per ns) = ns
    if floor and t_ns:
        out.append(
            f"  - *flops floor*: its {_n(flops)} counted f64 flops at the native peak of "
            f"{gflops(peak)} GFLOP/s would take {floor:.0f} ns; the measured {fmt_time(t_ns)} is "
            f"{t_ns / floor:.1f}× that (the flops at peak are {pct(floor / t_ns)} of the time)."
        )
    else:
        missing = "native peak" if not peak else "counted flops" if not flops else "time per pose"
        out.append(f"  - *flops floor* (counted flops ÷ native peak): {NOT_MEASURED} ({missing}).")
    others = sorted(
        ((mix.get(c, 0.0), c) for c in MIX_CLASSES if not c.startswith("fp_")), reverse=True
    )
    top = ", ".join(f"{MIX_CLASSES[c][0]} {pct(x / ins)}" for x, c in others[:3] if x)
    out.append(
        f"  - *FP arithmetic* is {_of(mix, 'fp_arith_instructions', ins)} of the {_n(ins)} "
        f"instructions per pose, {_of(mix, 'fp_div_sqrt', None)} of them divides or square "
        f"roots; the largest other classes: {top}."
    )
    out.append(
        f"  - *memory*: {_of(mix, 'mem_operand', ins)} of the instructions have a memory "
        f"operand, {_of(mix, 'stack_operand', ins)} of all on the stack (`%rsp`/`%rbp`-based: "
        f"spills, reloads, stack-resident locals); {_of(mix, 'vec_move_mem', None)} of the "
        f"{_of(mix, 'vec_move', None)} vector moves are loads/stores, the rest register to "
        "register."
    )
    lp, lf = mix.get("lanes_per_packed_instruction"), mix.get("lanes_per_fp_instruction")
    out.append(
        f"  - *lanes*: {pct(mix.get('packed_share'))} of the FP arithmetic instructions are "
        "packed, issuing on average "
        + (f"{lp:.2f}" if lp else NOT_MEASURED)
        + (f" of the native {width}" if width else "")
        + " f64 lanes per packed instruction ("
        + (f"{lf:.2f}" if lf else NOT_MEASURED)
        + " per FP arithmetic instruction). These are lanes *issued*: whether a lane carries "
        "useful work (or, say, a padding copy of another leg whose result is unused) is not "
        "visible in the instruction stream."
    )
    fma_rate = peak / (2 * width) if peak and width else None  # 2 flops a lane per FMA
    if t_ns and fp is not None:
        out.append(
            f"  - *instruction rate*: {ins / t_ns:.2f} G instr/s ({_n(ins)} instructions ÷ "
            f"{fmt_time(t_ns)}); FP arithmetic retires at {fp / t_ns:.2f} G instr/s"
            + (
                f", {pct(fp / t_ns / fma_rate)} of the {fma_rate:.2f} G full-width FMA/s that "
                "the native peak implies (peak ÷ (2 flops × lanes))."
                if fma_rate
                else "."
            )
        )
    else:
        out.append(f"  - *instruction rate* (instructions ÷ time): {NOT_MEASURED}.")
    parts = f.get("parts")
    if parts and ins:
        out.append(
            f"  - *where*: the `{f.get('binary', 'measured')}` binary (parastiff linked in) "
            f"{pct(parts['kernel'] / ins)}, libc {pct(parts['libc'] / ins)}, libm "
            f"{pct(parts['libm'] / ins)}; by function (any object) memcpy/memmove "
            f"{pct(parts['memcpy'] / ins)}, memset {pct(parts['memset'] / ins)}."
        )
    else:
        out.append(f"  - *where* (binary, libc, libm, memcpy, memset): {NOT_MEASURED}.")
    if floor and t_ns and fp is not None and ins:
        share = floor / t_ns
        if share < FLOPS_BOUND_SHARE:
            out.append(
                f"  - *so*: the flops are not what bounds the time (at peak they are "
                f"{pct(share)} of it, under {pct(FLOPS_BOUND_SHARE)}); "
                f"{pct(1 - fp / ins)} of the executed instructions are not FP arithmetic."
            )
        else:
            out.append(
                f"  - *so*: the counted flops at peak are {pct(share)} of the time "
                f"(≥ {pct(FLOPS_BOUND_SHARE)}): FP throughput is the main bound."
            )
    else:
        out.append(f"  - *so*: {NOT_MEASURED} (needs the flops, the native peak and the time).")
    return out


def bounds_markdown(
    flops: dict[str, dict | None], times_ns: dict[str, float | None], native: dict | None
) -> list[str]:
    """The "What bounds the time per pose" subsection: the mix table, then per method the
    computed statements of ``bounds_sentences``."""
    w = ["### What bounds the time per pose", ""]
    if not any(_mix(f) for f in flops.values()):
        why = "; ".join(f"{m}: {_why(f)}" for m, f in flops.items())
        return [*w, f"Instruction mix {NOT_MEASURED} ({why or 'no callgrind run'}).", ""]
    w.append(
        "The same callgrind run, every executed instruction put in one class by "
        "`flop_count.mix_class` (mnemonic and operands from `objdump -d`), per pose (the "
        "difference of two pose counts). *FP arithmetic* is what the flops above count."
    )
    w.append("")
    w += mix_table(flops)
    w.append("")
    for m, f in flops.items():
        w += bounds_sentences(m, f, times_ns.get(m), native)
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
    "bounds_markdown",
    "fmt_ratio",
    "fraction_of_peak",
    "limit_markdown",
    "side_by_side_markdown",
]
