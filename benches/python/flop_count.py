"""Floating-point operations per pose, counted by instrumentation (the VM has no FP counters).

``perf stat -e fp_arith_inst_retired.*`` reports "not supported" in this KVM guest (no PMU), so
the flops are counted from the executed instruction stream instead:

1. ``valgrind --tool=callgrind --dump-instr=yes`` runs ``op_count METHOD N`` and records how
   many times each machine instruction (address, per object) executed;
2. ``objdump -d`` of each object gives the mnemonic and operands at each address;
3. each FP arithmetic instruction counts its flops: add/sub/mul/div/sqrt = 1 per lane, a fused
   multiply-add = 2 per lane; lanes from the mnemonic (``sd`` = 1, ``pd`` = 2/4/8 for
   xmm/ymm/zmm operands). Min/max, compares, conversions, moves, logic (neg/abs via ``xorpd``/
   ``andpd``) are not flops.

The same data also give the *instruction mix*: every executed instruction is put in one of
``MIX_CLASSES`` by ``mix_class`` (FP arithmetic packed / FMA / scalar, vector data movement,
shuffles, compares and logic, integer ALU, GP loads/stores, branches, other), per pose and per
object, with the lanes each FP arithmetic instruction issues; callgrind's function names give
the shares of libm, libc, memcpy/memmove and memset.

Two runs with different N are differenced, so start-up and point generation cancel. Caveat:
valgrind emulates a CPU without AVX-512, so code that picks its SIMD path at run time (faer,
glibc's libm) runs the AVX2/FMA path under valgrind; flops per pose do not depend on the vector
width, but masked or padded lanes would be counted as issued.

    python benches/python/flop_count.py --bin target/release/op_count --method vjm
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import tempfile
from collections import defaultdict
from pathlib import Path

#: One flop per lane (``v`` prefix optional; suffix sd/pd = f64 scalar/packed, ss/ps = f32).
ARITH_RE = re.compile(r"^v?(add|sub|mul|div|sqrt|addsub|hadd|hsub)(sd|pd|ss|ps)$")
#: Fused multiply-add families: two flops per lane.
FMA_FULL_RE = re.compile(r"^v?f(?:n?m(?:add|sub)|maddsub|msubadd)(?:132|213|231)?(sd|pd|ss|ps)$")
REG_WIDTH = {"xmm": 128, "ymm": 256, "zmm": 512}


def classify(mnemonic: str, operands: str) -> tuple[str, int] | None:
    """``(precision, flops)`` of one x86 instruction, or None if it is not FP arithmetic.

    ``precision`` is ``"f64"`` or ``"f32"``; packed widths come from the widest vector
    register among the operands (xmm when only memory operands are named).
    """
    m = mnemonic.lower()
    fma = FMA_FULL_RE.match(m)
    arith = ARITH_RE.match(m) if not fma else None
    if not (fma or arith):
        return None
    suffix = (fma or arith).group(1) if fma else arith.group(2)
    per_lane = 2 if fma else 1
    if suffix in ("sd", "ss"):
        lanes = 1
    else:
        widths = [REG_WIDTH[r] for r in re.findall(r"%?([xyz]mm)\d+", operands)]
        bits = max(widths) if widths else 128
        lanes = bits // (64 if suffix == "pd" else 32)
    return ("f64" if suffix in ("sd", "pd") else "f32", per_lane * lanes)


#: The classes of the instruction mix, in the order the report shows them: key -> (short
#: label, what the class holds).
MIX_CLASSES = {
    "fp_packed_fma": ("FP FMA, packed", "fused multiply-add `vf…pd`/`ps` on xmm/ymm/zmm"),
    "fp_packed": ("FP arithmetic, packed", "add/sub/mul/div/sqrt `…pd`/`ps`"),
    "fp_scalar": ("FP arithmetic, scalar", "`…sd`/`ss`, scalar FMA included"),
    "vec_move": ("FP/vector data movement", "`vmov*`, broadcasts, masked moves, GP↔vector"),
    "shuffle": ("shuffles", "shuffles, permutes, blends, inserts, extracts, unpacks"),
    "compare_logic": ("compares/min/max/logic", "vector compares, min/max, and/or/xor/andn, tests"),
    "int_alu": ("integer ALU", "`add`, `cmp`, `test`, shifts, `lea`, register-to-register `mov`"),
    "gp_mem": ("GP loads/stores", "`mov` with a memory operand, push/pop, string ops"),
    "branch": ("branches", "jumps, calls, returns"),
    "other": ("other", "conversions, vector integer arithmetic, `nop`, `vzeroupper`, …"),
    "unresolved": ("unresolved", "executed addresses that objdump did not disassemble"),
}
#: Prefixes that objdump prints as the mnemonic (``rep stos``, ``lock cmpxchg``, ``cs nopw``).
PREFIX_RE = re.compile(r"^(rep[a-z]*|lock|notrack|bnd|data16|addr32|[c-gs]s|xacquire|xrelease)$")
VEC_REG_RE = re.compile(r"%[xyz]mm\d")
BRANCH_RE = re.compile(r"^(j[a-z]+|call[lq]?|ret[lq]?|loop[a-z]*)$")
SHUFFLE_RE = re.compile(
    r"^v?(p?shuf|p?perm|p?unpck|p?blend|insert|extract|p?alignr|pextr|pinsr|movhlps|movlhps)"
)
#: Vector compares, min/max, bitwise logic and tests (``vcmpgt_oqpd``, ``vpcmpeqd``, ``vandpd``).
COMPARE_LOGIC_RE = re.compile(
    r"^v?(cmp\w*(pd|ps|sd|ss)|u?comis[sd]|p?min\w+|p?max\w+|(andn?|x?or)p[sd]|"
    r"p(andn?|x?or)[dq]?|ptest|testp[sd]|pcmp\w+|pternlog\w+|movmskp[sd]|pmovmskb)$"
)
VEC_MOVE_RE = re.compile(r"^v?p?(mov|broadcast|maskmov|gather|lddqu)")
#: Integer ALU, with or without an AT&T size suffix (``addq``, ``cmpl``, ``shlx``, ``cltq``).
INT_ALU_RE = re.compile(
    r"^(add|sub|adc|sbb|inc|dec|neg|not|and|or|xor|andn|imul|mul|div|idiv|sh[lr]|sa[lr]|ro[lr]|"
    r"rc[lr]|shld|shrd|shlx|shrx|sarx|rorx|bt[csr]?|bs[fr]|tzcnt|lzcnt|popcnt|cmp|test|set\w+|"
    r"cmov\w+|c[bwdlq]t[bwdlqo]|bswap|xadd|cmpxchg\w*|mulx|adcx|adox|bzhi|blsr|blsi|blsmsk|pdep|"
    r"pext|lea|xchg)[bwlq]?$"
)
GP_MOVE_RE = re.compile(
    r"^(mov[a-z]*|push[a-z]*|pop[a-z]*|stos[bwlq]?|lods[bwlq]?|cmps[bwlq]|"
    r"scas[bwlq]?)$"
)


def strip_prefixes(mnemonic: str, operands: str) -> tuple[str, str]:
    """The lower-case mnemonic and its operands, past any ``PREFIX_RE`` prefixes."""
    # objdump appends `# address <symbol>` to RIP-relative operands: not an operand.
    m, ops = mnemonic.lower(), operands.split("#")[0].strip()
    while PREFIX_RE.match(m) and ops.split():
        m, _, ops = ops.partition(" ")
        ops = ops.strip()
    return m, ops


def mix_class(mnemonic: str, operands: str) -> str:
    """The ``MIX_CLASSES`` key of one x86 instruction, as ``objdump -d`` (AT&T) prints it.

    FP arithmetic is what ``classify`` counts flops for; the vector classes are tried before
    the integer ones because mnemonics overlap (``vpextrq`` vs BMI ``pext``, ``andnpd`` vs
    ``andn``, ``movq %xmm0,%rax`` vs ``movq $0,(%rax)``). A GP ``mov`` is a load/store when an
    operand is in memory (parenthesised), else ALU work; ALU ops with a folded memory operand
    (``cmpq $0,(%rax)``) stay ALU.
    """
    m, ops = strip_prefixes(mnemonic, operands)
    fp = classify(m, ops)
    if fp:
        packed = not m.endswith(("sd", "ss"))
        if not packed:
            return "fp_scalar"
        return "fp_packed_fma" if FMA_FULL_RE.match(m) else "fp_packed"
    if BRANCH_RE.match(m):
        return "branch"
    if m.startswith(("nop", "endbr")):
        return "other"
    vec = bool(VEC_REG_RE.search(ops))
    if SHUFFLE_RE.match(m):
        return "shuffle"
    if COMPARE_LOGIC_RE.match(m) and (vec or m.startswith("v")):
        return "compare_logic"
    if vec and VEC_MOVE_RE.match(m):
        return "vec_move"
    if GP_MOVE_RE.match(m):
        return "gp_mem" if "(" in ops or m.startswith(("push", "pop")) else "int_alu"
    if INT_ALU_RE.match(m):
        return "int_alu"
    return "other"


def fp_lanes(mnemonic: str, operands: str) -> int:
    """Lanes one FP arithmetic instruction issues (flops ÷ flops per lane), 0 if it is not one."""
    c = classify(mnemonic, operands)
    if not c:
        return 0
    return c[1] // (2 if FMA_FULL_RE.match(mnemonic.lower()) else 1)


#: Figures counted alongside the classes (they overlap them, so they are not classes).
MIX_EXTRAS = {
    "fp_lanes": "lanes issued by all FP arithmetic (instructions × lanes)",
    "packed_fp_lanes": "lanes issued by packed FP arithmetic",
    "fp_div_sqrt": "FP divides and square roots (of FP arithmetic)",
    "vec_move_mem": "vector moves with a memory operand (loads/stores, not register to register)",
    "mem_operand": "instructions with a memory operand (any class but `lea`, `nop`)",
    "stack_operand": "of those, the %rsp/%rbp-based (spills, reloads, locals on the stack)",
}
STACK_RE = re.compile(r"\(%[re]?(sp|bp)[,)]")
DIV_SQRT_RE = re.compile(r"^v?(div|sqrt)(sd|pd|ss|ps)$")


def mix_by_object(
    counts: dict[str, dict[int, int]], disasm: dict[str, dict[int, tuple[str, str]]]
) -> dict[str, dict[str, int]]:
    """Per object: executed instructions per ``MIX_CLASSES`` key and the ``MIX_EXTRAS``."""
    out = {}
    for obj, per_addr in counts.items():
        table = disasm.get(obj, {})
        mix = dict.fromkeys([*MIX_CLASSES, *MIX_EXTRAS], 0)
        for addr, n in per_addr.items():
            ins = table.get(addr)
            if not ins:
                mix["unresolved"] += n
                continue
            cls = mix_class(*ins)
            mix[cls] += n
            m, ops = strip_prefixes(*ins)
            mem = "(" in ops and not m.startswith(("lea", "nop"))
            mix["mem_operand"] += n * mem
            mix["stack_operand"] += n * (mem and bool(STACK_RE.search(ops)))
            if cls == "vec_move" and mem:
                mix["vec_move_mem"] += n
            if cls.startswith("fp_"):
                lanes = n * fp_lanes(*ins)
                mix["fp_lanes"] += lanes
                if cls != "fp_scalar":
                    mix["packed_fp_lanes"] += lanes
                if DIV_SQRT_RE.match(m):
                    mix["fp_div_sqrt"] += n
        out[obj] = mix
    return out


def mix_summary(mix: dict[str, float]) -> dict[str, float | None]:
    """Derived figures of a mix: FP arithmetic instructions, the share of them that is packed,
    and the average lanes per FP arithmetic and per packed FP arithmetic instruction."""
    packed = mix.get("fp_packed_fma", 0) + mix.get("fp_packed", 0)
    fp = packed + mix.get("fp_scalar", 0)
    return {
        "fp_arith_instructions": fp,
        "packed_share": packed / fp if fp else None,
        "lanes_per_fp_instruction": mix.get("fp_lanes", 0) / fp if fp else None,
        "lanes_per_packed_instruction": mix.get("packed_fp_lanes", 0) / packed if packed else None,
    }


def parse_callgrind(text: str) -> dict[str, dict[int, int]]:
    """Self executions per instruction address, per object, from a ``--dump-instr=yes`` file."""
    counts: dict[str, dict[int, int]] = defaultdict(lambda: defaultdict(int))
    for obj, _fn, pos, n in _walk_callgrind(text):
        counts[obj][pos] += n
    return {o: dict(c) for o, c in counts.items()}


def function_instructions(text: str) -> dict[tuple[str, str], int]:
    """Self instructions per ``(object, function)`` (callgrind's ``fn=`` names)."""
    out: dict[tuple[str, str], int] = defaultdict(int)
    for obj, fn, _pos, n in _walk_callgrind(text):
        out[(obj, fn)] += n
    return dict(out)


def _walk_callgrind(text: str):
    """``(object, function, address, self count)`` of each cost line of a callgrind file.

    Handles callgrind's relative positions (``+N``, ``-N``, ``*``) and skips the inclusive
    cost line that follows each ``calls=`` line (it is the callee's cost, not this address's).
    """
    obj, fn, pos, skip_next = "???", "???", 0, False
    names: dict[str, str] = {}
    fn_names: dict[str, str] = {}
    for line in text.splitlines():
        if not line or line[0] == "#":
            continue
        if line.startswith("ob="):
            obj = _name(line[3:], names)
            continue
        if line.startswith("cob="):  # defines a compressed name that a later ob= may use
            _name(line[4:], names)
            continue
        if line.startswith("fn="):
            fn = _name(line[3:], fn_names)
            continue
        if line.startswith("cfn="):  # likewise for a later fn=
            _name(line[4:], fn_names)
            continue
        if line.startswith("calls="):
            skip_next = True
            continue
        head = line[0]
        if head in "+-*0123456789":
            tok = line.split()
            p = tok[0]
            if p == "*":
                pass
            elif p[0] in "+-":
                pos += int(p)
            else:
                pos = int(p, 0)
            if skip_next:
                skip_next = False
                continue
            if len(tok) > 1:
                yield obj, fn, pos, int(tok[1])


def _name(spec: str, names: dict[str, str]) -> str:
    """Callgrind name compression: ``(id) name`` defines, ``(id)`` refers."""
    m = re.match(r"\((\d+)\)\s*(.*)$", spec)
    if not m:
        return spec
    if m.group(2):
        names[m.group(1)] = m.group(2)
    return names.get(m.group(1), spec)


def parse_objdump(text: str) -> dict[int, tuple[str, str]]:
    """address -> (mnemonic, operands) from ``objdump -d --no-show-raw-insn`` output."""
    out = {}
    for line in text.splitlines():
        m = re.match(r"\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            out[int(m.group(1), 16)] = (m.group(2), m.group(3))
    return out


def flops_by_object(
    counts: dict[str, dict[int, int]], disasm: dict[str, dict[int, tuple[str, str]]]
) -> dict:
    """Per object: f64 and f32 flops executed, and how many instructions were FP arithmetic."""
    out = {}
    for obj, per_addr in counts.items():
        table = disasm.get(obj, {})
        f64 = f32 = fp_instr = 0
        for addr, n in per_addr.items():
            ins = table.get(addr)
            c = classify(*ins) if ins else None
            if c:
                fp_instr += n
                if c[0] == "f64":
                    f64 += n * c[1]
                else:
                    f32 += n * c[1]
        out[obj] = {
            "f64_flops": f64,
            "f32_flops": f32,
            "fp_instructions": fp_instr,
            "instructions": sum(per_addr.values()),
        }
    return out


def _disassemble(obj: str) -> dict[int, tuple[str, str]]:
    if not Path(obj).is_file():
        return {}
    p = subprocess.run(["objdump", "-d", "--no-show-raw-insn", obj], capture_output=True, text=True)
    return parse_objdump(p.stdout) if p.returncode == 0 else {}


#: Named parts of the instructions per pose: (key, regex on the object's file name, regex on
#: callgrind's function name). memcpy/memset match any object (libc's IFUNC variants such as
#: ``__memmove_avx_unaligned_erms``, or compiler-builtins' copies inside the binary).
NAMED_PARTS = [
    ("libm", r"^libm[.-]", r""),
    ("libc", r"^libc[.-]", r""),
    ("memcpy", r"", r"mem(cpy|move)"),
    ("memset", r"", r"memset"),
]


def named_parts(per_fn: dict[tuple[str, str], float], binary: str) -> dict[str, float]:
    """Instructions per pose in ``binary`` itself (``kernel``: parastiff is linked statically)
    and in each of ``NAMED_PARTS``, from ``(object, function) -> instructions``."""
    out = {"kernel": 0.0, **{k: 0.0 for k, _, _ in NAMED_PARTS}}
    for (obj, fn), n in per_fn.items():
        name = Path(obj).name
        if name == Path(binary).name:
            out["kernel"] += n
        for key, obj_re, fn_re in NAMED_PARTS:
            if re.search(obj_re, name) and re.search(fn_re, fn):
                out[key] += n
    return out


def measure(binary: str, method: str, n1: int, n2: int, n_max: int = 2000) -> dict:
    """Flops and the instruction mix per pose of ``op_count METHOD`` (difference of an n2-pose
    and an n1-pose run): ``per_pose`` (flops, instructions), ``mix`` (``MIX_CLASSES`` counts
    and lanes, with ``mix_summary``'s figures), ``parts`` (``named_parts``), ``per_object``."""
    if not (shutil.which("valgrind") and shutil.which("objdump")):
        return {"available": False, "reason": "valgrind or objdump not found"}
    runs, fns = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (n1, n2):
            outf = Path(tmp) / f"cg.{n}"
            p = subprocess.run(
                [
                    "valgrind",
                    "--tool=callgrind",
                    "--dump-instr=yes",
                    "--dump-line=no",
                    "--compress-strings=no",
                    f"--callgrind-out-file={outf}",
                    binary,
                    method,
                    str(n),
                    str(n_max),
                ],
                capture_output=True,
                text=True,
            )
            if p.returncode != 0 or not outf.exists():
                return {"available": False, "reason": f"callgrind failed: {p.stderr[-300:]}"}
            text = outf.read_text()
            runs.append(parse_callgrind(text))
            fns.append(function_instructions(text))
    disasm = {obj: _disassemble(obj) for obj in set(runs[0]) | set(runs[1])}
    a, b = (flops_by_object(r, disasm) for r in runs)
    mix_a, mix_b = (mix_by_object(r, disasm) for r in runs)
    per_obj = {}
    for obj in b:
        d = {k: (b[obj][k] - a.get(obj, {}).get(k, 0)) / (n2 - n1) for k in b[obj]}
        if d["instructions"] > 0:
            d["mix"] = {
                k: (mix_b[obj][k] - mix_a.get(obj, {}).get(k, 0)) / (n2 - n1) for k in mix_b[obj]
            }
            per_obj[Path(obj).name] = d
    total = {
        k: sum(d[k] for d in per_obj.values())
        for k in ("f64_flops", "f32_flops", "fp_instructions", "instructions")
    }
    mix = {k: sum(d["mix"][k] for d in per_obj.values()) for k in mix_b[next(iter(mix_b))]}
    per_fn = {k: (v - fns[0].get(k, 0)) / (n2 - n1) for k, v in fns[1].items()}
    return {
        "available": True,
        "method": method,
        "binary": Path(binary).name,
        "n1": n1,
        "n2": n2,
        "per_pose": total,
        "mix": {**mix, **mix_summary(mix)},
        "parts": named_parts(per_fn, binary),
        "per_object": per_obj,
        "source": "callgrind --dump-instr=yes + objdump (instrumentation)",
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="path of the op_count binary")
    ap.add_argument("--method", default="vjm")
    ap.add_argument("--n1", type=int, default=100)
    ap.add_argument("--n2", type=int, default=600)
    args = ap.parse_args()
    print(json.dumps(measure(args.bin, args.method, args.n1, args.n2)))


if __name__ == "__main__":
    main()
