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


def parse_callgrind(text: str) -> dict[str, dict[int, int]]:
    """Self executions per instruction address, per object, from a ``--dump-instr=yes`` file.

    Handles callgrind's relative positions (``+N``, ``-N``, ``*``) and skips the inclusive
    cost line that follows each ``calls=`` line (it is the callee's cost, not this address's).
    """
    counts: dict[str, dict[int, int]] = defaultdict(lambda: defaultdict(int))
    obj, pos, skip_next = "???", 0, False
    names: dict[str, str] = {}
    for line in text.splitlines():
        if not line or line[0] == "#":
            continue
        if line.startswith("ob="):
            obj = _name(line[3:], names)
            continue
        if line.startswith("cob="):  # defines a compressed name that a later ob= may use
            _name(line[4:], names)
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
                counts[obj][pos] += int(tok[1])
    return {o: dict(c) for o, c in counts.items()}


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


def measure(binary: str, method: str, n1: int, n2: int, n_max: int = 2000) -> dict:
    """Flops per pose of ``op_count METHOD`` (difference of an n2-pose and an n1-pose run)."""
    if not (shutil.which("valgrind") and shutil.which("objdump")):
        return {"available": False, "reason": "valgrind or objdump not found"}
    runs = []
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
            runs.append(parse_callgrind(outf.read_text()))
    disasm = {obj: _disassemble(obj) for obj in set(runs[0]) | set(runs[1])}
    a, b = (flops_by_object(r, disasm) for r in runs)
    per_obj = {}
    for obj in b:
        d = {k: (b[obj][k] - a.get(obj, {}).get(k, 0)) / (n2 - n1) for k in b[obj]}
        if d["instructions"] > 0:
            per_obj[Path(obj).name] = d
    total = {
        k: sum(d[k] for d in per_obj.values())
        for k in ("f64_flops", "f32_flops", "fp_instructions", "instructions")
    }
    return {
        "available": True,
        "method": method,
        "n1": n1,
        "n2": n2,
        "per_pose": total,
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
