"""Tests of the report's pure functions: criterion parsing, grouping and pairing of bench IDs,
table rendering, the ratio wording, the flop classification, the instruction mix and
callgrind/objdump parsing, the limit (with "what bounds the time") and side-by-side sections.
Run with ``python -m pytest benches/python``.

References are hand-computed from the inputs written here (and, for the flop counter, a tiny
program whose flop count is known by construction), never the functions' earlier output.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import bench_tables as bt
import flop_count as fc
import limit
import side_by_side as sbs

MEDIANS = {
    "stiffness_per_pose/vjm/centre": 1000.0,
    "stiffness_per_pose/vjm/off-centre": 1200.0,
    "stiffness_per_pose/vjm/near-corner": 1100.0,
    "stiffness_per_pose/msa-chain/centre": 3000.0,
    "stiffness_per_pose/model-tripteron/vjm/centre": 2500.0,
    "stiffness_per_pose/model-tripteron/vjm/off-centre": 4000.0,
    "stiffness_per_pose/gough-stewart/vjm/home": 9000.0,
    "workspace_map/vjm/parallel/1000": 5e5,
    "workspace_map/vjm/parallel/100000": 5e7,
    "workspace_map/vjm/parallel/10000": 5e6,
}


# ---------------------------------------------------------------------------------------------
# bench_tables


def test_read_criterion_reads_full_id_and_median(tmp_path):
    d = tmp_path / "stiffness_per_pose" / "vjm" / "centre" / "new"
    d.mkdir(parents=True)
    (d / "benchmark.json").write_text(json.dumps({"full_id": "stiffness_per_pose/vjm/centre"}))
    est = {
        "point_estimate": 1780.5,
        "confidence_interval": {"lower_bound": 1770, "upper_bound": 1790},
    }
    (d / "estimates.json").write_text(json.dumps({"median": est, "mean": {}}))
    # a `base/` copy (criterion's previous run) must not be read
    b = d.parent / "base"
    b.mkdir()
    (b / "benchmark.json").write_text(json.dumps({"full_id": "stiffness_per_pose/vjm/centre"}))
    (b / "estimates.json").write_text(json.dumps({"median": {**est, "point_estimate": 9.0}}))
    assert bt.read_criterion(tmp_path) == {
        "stiffness_per_pose/vjm/centre": {"median": 1780.5, "lo": 1770, "hi": 1790}
    }


def test_group_table_rows_columns_and_cells():
    rows, cols, cells = bt.group_table(MEDIANS, "stiffness_per_pose", ["centre", "off-centre"])
    assert rows == ["gough-stewart/vjm", "model-tripteron/vjm", "msa-chain", "vjm"]
    assert cols == ["centre", "off-centre", "home", "near-corner"]
    assert cells[("model-tripteron/vjm", "off-centre")] == 4000.0
    assert ("gough-stewart/vjm", "centre") not in cells


def test_numeric_columns_sort_by_value():
    _, cols, _ = bt.group_table(MEDIANS, "workspace_map")
    assert cols == ["1000", "10000", "100000"]


def test_grouped_rows_puts_closed_form_first_then_prefixes():
    rows, _, _ = bt.group_table(MEDIANS, "stiffness_per_pose")
    g = bt.grouped_rows(rows, ["vjm", "msa-chain"])
    assert list(g) == ["", "gough-stewart", "model-tripteron"]
    assert g[""] == ["vjm", "msa-chain"]


@pytest.mark.parametrize(
    ("fid", "twin"),
    [
        ("stiffness_per_pose/model-tripteron/vjm/centre", "stiffness_per_pose/vjm/centre"),
        (
            "stiffness_per_pose/tripteron-model/msa-chain/centre",
            "stiffness_per_pose/msa-chain/centre",
        ),
        ("stiffness_per_pose/model/tripteron/vjm/centre", "stiffness_per_pose/vjm/centre"),
        ("workspace_map/model-tripteron/vjm/parallel/1000", "workspace_map/vjm/parallel/1000"),
        ("stiffness_per_pose/model-tripteron-platform/vjm/centre", None),
        ("stiffness_per_pose/gough-stewart/vjm/home", None),
        ("stiffness_per_pose/vjm/centre", None),
    ],
)
def test_closed_form_twin(fid, twin):
    assert bt.closed_form_twin(fid) == twin


def test_model_pairs_ratio_is_model_over_closed_form():
    pairs = bt.model_pairs(MEDIANS)
    assert pairs == [
        ("stiffness_per_pose/model-tripteron/vjm/centre", "stiffness_per_pose/vjm/centre", 2.5),
        (
            "stiffness_per_pose/model-tripteron/vjm/off-centre",
            "stiffness_per_pose/vjm/off-centre",
            4000.0 / 1200.0,
        ),
    ]


def test_takes_wording():
    assert bt.takes("msa-chain", 2.394, "VJM") == "msa-chain takes 2.39× the time of VJM"
    assert bt.takes("msa-dense", 224.2, "VJM") == "msa-dense takes 224× the time of VJM"
    assert bt.takes("a", None, "b") == "a vs b: –"
    assert bt.takes("a", float("nan"), "b") == "a vs b: –"


def test_fmt_time_units():
    assert bt.fmt_time(1780.0) == "1.78 µs"
    assert bt.fmt_time(400.0) == "400 ns"
    assert bt.fmt_time(2.5e6) == "2.5 ms"
    assert bt.fmt_time(1.009e9) == "1.01 s"
    assert bt.fmt_time(None) == "–"


def test_markdown_table_shape():
    lines = bt.markdown_table(["a", "b"], [["1", "2"], ["3", "4"]])
    assert lines == ["| a | b |", "|---|---|", "| 1 | 2 |", "| 3 | 4 |"]


def test_median_of_ignores_missing():
    assert bt.median_of([3.0, None, 1.0, 2.0]) == 2.0
    assert bt.median_of([4.0, 1.0]) == 1.0  # lower middle
    assert bt.median_of([None]) is None


def test_group_markdown_lists_every_case_with_ratio_to_vjm():
    text = "\n".join(
        bt.group_markdown(
            MEDIANS, "stiffness_per_pose", ["vjm", "msa-chain"], "vjm", col_order=["centre"]
        )
    )
    # VJM's median over its three poses is 1100 ns; msa-chain 3000 ns takes 2.73x that.
    assert "| vjm | 1 µs | – | 1.1 µs | 1.2 µs | 1.1 µs | 1× |" in text
    assert "| msa-chain | 3 µs | – | – | – | 3 µs | 2.73× |" in text
    assert "**model-tripteron**" in text and "**gough-stewart**" in text
    # model-tripteron/vjm: median of 2500 and 4000 (lower middle) = 2500 -> 2.27x
    assert "| model-tripteron/vjm | 2.5 µs | – | – | 4 µs | 2.5 µs | 2.27× |" in text


def test_group_markdown_without_results():
    assert bt.group_markdown({}, "paper_grid", [], None) == ["*No results for group `paper_grid`.*"]


# ---------------------------------------------------------------------------------------------
# flop_count


@pytest.mark.parametrize(
    ("mnemonic", "operands", "expected"),
    [
        ("mulsd", "%xmm1,%xmm0", ("f64", 1)),
        ("addpd", "%xmm1,%xmm0", ("f64", 2)),
        ("subpd", "0x10(%rsp),%xmm3", ("f64", 2)),
        ("vmulpd", "%ymm1,%ymm2,%ymm0", ("f64", 4)),
        ("vaddpd", "%zmm1,%zmm2,%zmm0", ("f64", 8)),
        ("vfmadd231pd", "%zmm1,%zmm2,%zmm0", ("f64", 16)),
        ("vfmadd213sd", "%xmm1,%xmm2,%xmm0", ("f64", 2)),
        ("vfnmadd231pd", "%ymm1,%ymm2,%ymm0", ("f64", 8)),
        ("sqrtsd", "%xmm1,%xmm0", ("f64", 1)),
        ("divsd", "%xmm1,%xmm0", ("f64", 1)),
        ("addss", "%xmm1,%xmm0", ("f32", 1)),
        ("mulps", "%xmm1,%xmm0", ("f32", 4)),
        ("xorpd", "%xmm1,%xmm0", None),
        ("maxsd", "%xmm1,%xmm0", None),
        ("ucomisd", "%xmm1,%xmm0", None),
        ("cvtsi2sd", "%rax,%xmm0", None),
        ("movapd", "%xmm1,%xmm0", None),
        ("add", "$0x1,%rax", None),
    ],
)
def test_classify(mnemonic, operands, expected):
    assert fc.classify(mnemonic, operands) == expected


CALLGRIND = """# callgrind format
version: 1
positions: instr
events: Ir
summary: 100

ob=(1) /bin/prog
fl=(1) x.rs
fn=(1) main
0x1000 10
+4 10
calls=3 0x2000
+3 999
* 5
-7 2
cob=(2) /lib/libm.so
cfn=(2) sin
calls=1 0x500
+1 50
ob=(2)
fn=(2)
0x500 7
"""


def test_parse_callgrind_relative_positions_and_calls():
    counts = fc.parse_callgrind(CALLGRIND)
    # 0x1000: 10, 0x1004: 10, call line at 0x1007 skipped, `*` = 0x1007 again: 5,
    # -7 -> 0x1000: +2; the call's inclusive line at 0x1001 skipped; libm at 0x500: 7.
    assert counts == {"/bin/prog": {0x1000: 12, 0x1004: 10, 0x1007: 5}, "/lib/libm.so": {0x500: 7}}


OBJDUMP = """
/bin/prog:     file format elf64-x86-64

Disassembly of section .text:

0000000000001000 <main>:
    1000:	mulsd  %xmm1,%xmm0
    1004:	addpd  %xmm2,%xmm3
    1007:	ret
"""


def test_parse_objdump_and_flops_by_object():
    dis = fc.parse_objdump(OBJDUMP)
    assert dis[0x1000] == ("mulsd", "%xmm1,%xmm0")
    assert dis[0x1007][0] == "ret"
    out = fc.flops_by_object({"/bin/prog": {0x1000: 12, 0x1004: 10, 0x1007: 5}}, {"/bin/prog": dis})
    assert out["/bin/prog"] == {
        "f64_flops": 12 * 1 + 10 * 2,
        "f32_flops": 0,
        "fp_instructions": 22,
        "instructions": 27,
    }


KNOWN_FLOPS = """
use std::hint::black_box;
fn main() {
    // argv: METHOD N N_MAX, like op_count; N iterations of exactly one multiply and one add.
    let n: usize = std::env::args().nth(2).unwrap().parse().unwrap();
    let mut acc = 1.0f64;
    for _ in 0..n {
        acc = black_box(acc * black_box(0.999) + black_box(1e-3));
    }
    println!("{acc}");
}
"""


@pytest.mark.skipif(
    not all(shutil.which(t) for t in ("valgrind", "objdump", "rustc")),
    reason="needs valgrind, objdump and rustc",
)
def test_measure_counts_a_program_with_known_flops(tmp_path):
    src = tmp_path / "known.rs"
    src.write_text(KNOWN_FLOPS)
    exe = tmp_path / "known"
    subprocess.run(["rustc", "-O", str(src), "-o", str(exe)], check=True)
    res = fc.measure(str(exe), "x", 1000, 3000)
    assert res["available"], res
    assert res["per_pose"]["f64_flops"] == pytest.approx(2.0, abs=1e-9)
    assert res["per_pose"]["f32_flops"] == 0


# Real instructions from `objdump -d` of op_count (the kernel) and libc, with their mix class.
@pytest.mark.parametrize(
    ("mnemonic", "operands", "expected"),
    [
        ("vfmadd231pd", "%ymm13,%ymm14,%ymm15", "fp_packed_fma"),
        ("vfmadd213sd", "%xmm1,%xmm0,%xmm0", "fp_scalar"),
        ("vmulpd", "%ymm1,%ymm2,%ymm3", "fp_packed"),
        ("vmulsd", "%xmm7,%xmm7,%xmm1", "fp_scalar"),
        ("vmovupd", "(%rax),%ymm0", "vec_move"),
        ("vbroadcastsd", "%xmm14,%ymm14", "vec_move"),
        ("movq", "%xmm0,%rax", "vec_move"),
        ("vmovdqu", "(%rsi),%ymm0", "vec_move"),
        ("vpermpd", "$0x44,%ymm7,%ymm7", "shuffle"),
        ("vblendpd", "$0x3,%ymm8,%ymm7,%ymm7", "shuffle"),
        ("vunpcklpd", "%xmm15,%xmm0,%xmm8", "shuffle"),
        ("vinsertf128", "$0x1,%xmm6,%ymm7,%ymm7", "shuffle"),
        ("vextractf128", "$0x1,%ymm14,%xmm9", "shuffle"),
        ("vpextrq", "$0x1,%xmm10,0x1330(%rsp)", "shuffle"),
        ("vxorpd", "%xmm0,%xmm0,%xmm0", "compare_logic"),
        ("vandpd", "%ymm7,%ymm8,%ymm7", "compare_logic"),
        ("vmaxpd", "%ymm9,%ymm6,%ymm7", "compare_logic"),
        ("vcmppd", "$0x1e,%ymm3,%ymm2,%ymm2", "compare_logic"),
        ("vcmpgt_oqpd", "%ymm3,%ymm2,%ymm2", "compare_logic"),
        ("vmovmskpd", "%ymm7,%eax", "compare_logic"),
        ("mov", "0x8(%rsp),%rax", "gp_mem"),
        ("movq", "$0x0,0x0(%r13)", "gp_mem"),
        ("push", "%rax", "gp_mem"),
        ("rep", "movsb %ds:(%rsi),%es:(%rdi)", "gp_mem"),
        ("mov", "%rdx,%r9", "int_alu"),
        ("lea", "0x2685(%rip),%rdi        # 77820 <main>", "int_alu"),
        ("add", "$0x8,%r15", "int_alu"),
        ("cmpq", "$0x0,0x48(%r14,%r12,1)", "int_alu"),
        ("andn", "%rax,%rbx,%rcx", "int_alu"),
        ("jne", "75258 <__do_global_dtors_aux+0x38>", "branch"),
        ("call", "*0x50456f(%rip)        # 579710 <__libc_start_main@GLIBC_2.34>", "branch"),
        ("ret", "", "branch"),
        ("vzeroupper", "", "other"),
        ("cs", "nopw 0x0(%rax,%rax,1)", "other"),
    ],
)
def test_mix_class(mnemonic, operands, expected):
    assert fc.mix_class(mnemonic, operands) == expected


def test_mix_by_object_classes_lanes_and_memory():
    dis = {
        0x10: ("vfmadd231pd", "%ymm1,%ymm2,%ymm3"),  # 4 lanes
        0x14: ("vmulsd", "%xmm1,%xmm2,%xmm3"),  # 1 lane
        0x18: ("vdivpd", "(%rax),%xmm1,%xmm2"),  # 2 lanes, a memory operand, a divide
        0x1C: ("vmovapd", "%ymm0,0x20(%rsp)"),  # a stack store
        0x20: ("vmovapd", "%ymm0,%ymm1"),  # register to register
        0x24: ("lea", "0x8(%rsp),%rax"),  # address arithmetic: no memory access
    }
    counts = {"/bin/k": {0x10: 3, 0x14: 5, 0x18: 2, 0x1C: 7, 0x20: 11, 0x24: 13, 0x99: 1}}
    mix = fc.mix_by_object(counts, {"/bin/k": dis})["/bin/k"]
    assert (mix["fp_packed_fma"], mix["fp_scalar"], mix["fp_packed"]) == (3, 5, 2)
    assert (mix["vec_move"], mix["int_alu"], mix["unresolved"]) == (18, 13, 1)
    assert mix["fp_lanes"] == 3 * 4 + 5 * 1 + 2 * 2 and mix["packed_fp_lanes"] == 3 * 4 + 2 * 2
    assert (mix["fp_div_sqrt"], mix["vec_move_mem"]) == (2, 7)
    assert (mix["mem_operand"], mix["stack_operand"]) == (2 + 7, 7)
    assert sum(mix[c] for c in fc.MIX_CLASSES) == sum(counts["/bin/k"].values())
    s = fc.mix_summary(mix)
    assert s["fp_arith_instructions"] == 10 and s["packed_share"] == pytest.approx(0.5)
    assert s["lanes_per_fp_instruction"] == pytest.approx(21 / 10)
    assert s["lanes_per_packed_instruction"] == pytest.approx(16 / 5)
    assert fc.mix_summary({})["packed_share"] is None


def test_function_instructions_and_named_parts():
    text = "ob=/bin/k\nfn=main\n0x10 5\nob=/lib/libc.so.6\nfn=__memmove_avx_unaligned_erms\n"
    text += "0x20 7\nfn=__memset_avx2_unaligned\n0x30 2\nob=/lib/libm.so.6\nfn=sin\n0x40 3\n"
    per_fn = fc.function_instructions(text)
    assert per_fn[("/lib/libc.so.6", "__memmove_avx_unaligned_erms")] == 7
    parts = fc.named_parts(per_fn, "target/release/k")
    assert parts == {"kernel": 5, "libm": 3, "libc": 9, "memcpy": 7, "memset": 2}


# ---------------------------------------------------------------------------------------------
# limit and side by side


def test_fraction_of_peak():
    # 1000 flops in 100 ns = 10 GFLOP/s, against a 40 GFLOP/s peak: 25 %.
    assert limit.fraction_of_peak(1000, 100, 40.0) == pytest.approx(0.25)
    assert limit.fraction_of_peak(None, 100, 40.0) is None
    assert limit.fraction_of_peak(1000, 100, None) is None


PEAK = {
    "target_features": ["sse2"],
    "simd_width_f64": 2,
    "fused_fma": False,
    "chains": 12,
    "scalar_gflops": 5.0,
    "simd_gflops": 18.0,
}
NATIVE = {**PEAK, "simd_width_f64": 8, "fused_fma": True, "simd_gflops": 100.0}


def test_limit_markdown_table():
    counted = {
        "vjm": {"available": True, "per_pose": {"f64_flops": 5400.0, "instructions": 15000.0}}
    }
    text = "\n".join(limit.limit_markdown(PEAK, NATIVE, "", ["sse2"], counted, {"vjm": 1800.0}))
    # 5400 flops / 1800 ns = 3 GFLOP/s: 16.7 % of 18, 3 % of 100.
    assert "| vjm | 5,400 | 15,000 | 1.8 µs | 3 | 16.7 % | 3 % |" in text
    assert "RUSTFLAGS=(unset)" in text and "`sse2`" in text
    assert "**18 GFLOP/s**" in text and "**100 GFLOP/s**" in text


def test_limit_markdown_without_measurements():
    text = "\n".join(limit.limit_markdown(None, None, "", [], {"vjm": None}, {"vjm": None}))
    assert "*Peak not measured*" in text
    assert "| vjm | – | – | – | – | – | – |" in text


def _sbs(speedup: float) -> dict:
    return {
        "available": True,
        "n": 100000,
        "repeats": 7,
        "parastiff_s": 0.05,
        "numpy_s": 0.05 * speedup,
        "parastiff_us_per_pose": 0.5,
        "numpy_us_per_pose": 0.5 * speedup,
        "speedup": speedup,
        "max_rel_diff": 3.2e-14,
        "blas": [
            {
                "internal_api": "openblas",
                "version": "0.3.29",
                "architecture": "SkylakeX",
                "num_threads": 1,
            }
        ],
        "env": {"RAYON_NUM_THREADS": "1", "OPENBLAS_CORETYPE": None},
    }


def test_side_by_side_verdicts():
    met = "\n".join(limit.side_by_side_markdown(_sbs(30.0), "cmd"))
    assert "NumPy takes 30× the time of parastiff (target: ≥ 25×: **met**)" in met
    assert "3.20e-14" in met and "SkylakeX kernel, 1 thread(s)" in met
    assert "RAYON_NUM_THREADS=1" in met and "OPENBLAS_CORETYPE" not in met
    missed = "\n".join(limit.side_by_side_markdown(_sbs(6.0), "cmd"))
    assert "**not met**" in missed
    assert "Same K (≤ 1e-10)." in met
    differs = "\n".join(limit.side_by_side_markdown({**_sbs(30.0), "max_rel_diff": 1e-6}, "cmd"))
    assert "**K differs**" in differs
    quick = "\n".join(limit.side_by_side_markdown(_sbs(30.0), "cmd", quick=True))
    assert "**met**" not in quick and "no verdict in a `--quick` run" in quick
    skipped = "\n".join(
        limit.side_by_side_markdown({"available": False, "reason": "no module"}, "c")
    )
    assert "*Skipped*: no module." in skipped


def test_max_relative_difference():
    np = pytest.importorskip("numpy")
    b = np.zeros((2, 6, 6))
    b[0, 0, 0], b[1, 1, 1] = 10.0, 4.0
    a = b.copy()
    a[0, 2, 3] = 1e-3  # 1e-4 of pose 0's largest entry
    a[1, 1, 1] = 4.0 + 4e-3  # 1e-3 of pose 1's
    assert sbs.max_relative_difference(a, b) == pytest.approx(1e-3)
    assert sbs.median([3.0, 1.0, 2.0]) == 2.0
    assert sbs.median([1.0, 2.0, 3.0, 10.0]) == 2.5


def _counted(ins: float, fp: float, flops: float) -> dict:
    """A synthetic ``flop_count.measure`` result: every class given, FP split 3 : 1 packed."""
    mix = {c: 0.0 for c in fc.MIX_CLASSES}
    mix.update(fp_packed_fma=fp / 4, fp_packed=fp / 2, fp_scalar=fp / 4)
    mix["vec_move"] = ins - fp
    mix.update(fp_div_sqrt=7.0, vec_move_mem=123.0, mem_operand=456.0, stack_operand=78.0)
    mix.update(fc.mix_summary({**mix, "fp_lanes": fp * 3.25, "packed_fp_lanes": fp * 3.0}))
    parts = {"kernel": ins * 0.9, "libm": 0.0, "libc": ins * 0.1, "memcpy": ins * 0.1, "memset": 0}
    per_pose = {"f64_flops": flops, "instructions": ins}
    return {"available": True, "binary": "k", "per_pose": per_pose, "mix": mix, "parts": parts}


def test_bounds_markdown_states_the_numbers_it_was_given():
    counted = {"vjm": _counted(4000.0, 1000.0, 4000.0), "msa-chain": None}
    native = {"simd_gflops": 40.0, "simd_width_f64": 4}
    text = "\n".join(limit.bounds_markdown(counted, {"vjm": 500.0}, native))
    assert "### What bounds the time per pose" in text
    # 1000 FP instructions: 250 FMA, 500 other packed, 250 scalar, 3000 moves, of 4000.
    assert "| FP FMA, packed | fused" in text and "| 250 | 6.2 % | not measured | – |" in text
    assert "| 3,000 | 75.0 % |" in text and "| 4,000 | 100.0 % |" in text
    # 4000 flops at 40 GFLOP/s = 100 ns against 500 ns: 5×, 20 %.
    assert "would take 100 ns; the measured 500 ns is 5.0× that" in text
    assert "the flops at peak are 20.0 % of the time" in text
    assert "*FP arithmetic* is 1,000 (25.0 %) of the 4,000 instructions" in text
    assert "7 of them divides or square roots" in text
    assert "456 (11.4 %) of the instructions have a memory operand, 78 (1.9 %)" in text
    assert "123 of the 3,000 vector moves" in text
    # packed: 750 of 1000; lanes 3000 / 750 = 4.00 per packed, 3250 / 1000 = 3.25 per FP op.
    assert "75.0 % of the FP arithmetic instructions are packed" in text
    assert "4.00 of the native 4 f64 lanes per packed instruction (3.25 per FP" in text
    # 4000 / 500 = 8 G instr/s; FP 2 G/s of 40 / (2 × 4) = 5 G FMA/s: 40 %.
    assert "8.00 G instr/s" in text and "2.00 G instr/s, 40.0 % of the 5.00 G" in text
    assert "the `k` binary (parastiff linked in) 90.0 %, libc 10.0 %" in text
    assert "memcpy/memmove 10.0 %" in text
    assert "the flops are not what bounds the time (at peak they are 20.0 % of it" in text
    assert "75.0 % of the executed instructions are not FP arithmetic" in text
    assert "- **msa-chain**: instruction mix not measured (no callgrind run)." in text
    bound = "\n".join(limit.bounds_markdown(counted, {"vjm": 150.0}, native))
    assert "FP throughput is the main bound" in bound and "not what bounds" not in bound


def test_bounds_markdown_missing_inputs_say_not_measured():
    counted = {"vjm": _counted(4000.0, 1000.0, 4000.0)}
    text = "\n".join(limit.bounds_markdown(counted, {"vjm": None}, None))
    assert "*flops floor* (counted flops ÷ native peak): not measured (native peak)." in text
    assert "*instruction rate* (instructions ÷ time): not measured." in text
    assert "*so*: not measured" in text and "G instr/s" not in text
    no_extras = _counted(4000.0, 1000.0, 4000.0)
    del no_extras["mix"]["stack_operand"], no_extras["mix"]["branch"]
    text = "\n".join(limit.bounds_markdown({"vjm": no_extras}, {"vjm": 500.0}, None))
    assert "not measured of all on the stack" in text
    assert "| branches | jumps, calls, returns | not measured | – |" in text
    none = "\n".join(
        limit.bounds_markdown({"vjm": {"available": False, "reason": "no valgrind"}}, {}, None)
    )
    assert "Instruction mix not measured (vjm: no valgrind)." in none and "|" not in none
