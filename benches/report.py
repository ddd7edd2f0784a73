#!/usr/bin/env python3
"""Regenerate ``BENCHMARKS.md`` (and ``benches/msa_scaling.png``) from scratch.

One command, from the repository root::

    .venv/bin/python benches/report.py            # runs every bench (~6-10 min on 2 cores)
    .venv/bin/python benches/report.py --reuse    # reuse target/criterion, rerun the rest
    .venv/bin/python benches/report.py --quick    # smoke test: criterion --quick, tiny inputs

Steps: machine description; ``cargo bench -p parastiff-benches`` (criterion groups
``stiffness_per_pose``, ``workspace_map``, ``paper_grid``, ``msa_scaling``; their old results
are deleted first unless ``--reuse``) and the medians read back from
``target/criterion/**/new/estimates.json`` (``median.point_estimate``, ns); the helper
binaries ``big_map`` (1e6-pose map wall time, 1e7-pose chunked map under ``/usr/bin/time -v``
for the peak RSS) and ``op_count`` (instructions per pose under
``valgrind --tool=callgrind``); the NumPy VJM baseline ``benches/python/vjm_numpy.py`` and
the Python-binding figures ``benches/python/py_bindings.py`` (skipped with a note when
``parastiff`` is not importable); a log-log fit and plot of ``msa_scaling``. Nothing is
copied from a previous report.

The "limit" section: ``peak_fma`` (the f64 peak per core with the benches' build flags, plus
the same source compiled by ``rustc -C target-cpu=native`` for the hardware's peak), the flops
per pose counted by ``benches/python/flop_count.py`` (callgrind instruction counts × objdump
mnemonics) and the fraction of peak reached, and from the same runs "what bounds the time per
pose" (the instruction mix by class, rendered by ``limit.bounds_markdown``). The side-by-side: ``benches/python/side_by_side.py``
(parastiff vs NumPy VJM, same 10⁵ poses, one core, one process). Every bench ID found under
the criterion groups is shown, grouped by its first component (new cases such as
``stiffness_per_pose/model-tripteron/...`` appear without changing this script); generic
``Model`` Tripteron cases are compared with the closed form ("X takes N× the time of Y").
Table rendering and parsing live in ``benches/python/bench_tables.py`` and ``limit.py``
(tested by ``python -m pytest benches/python``).

``--quick``: criterion's ``--quick`` mode, 10⁴-pose big maps, 2,000-pose Python runs; for a
smoke test of the machinery, not for numbers. ``--profile P``: the cargo profile of the bench
run and the helper binaries (default ``bench``, whose binaries land in ``target/release``).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benches" / "python"))

import bench_tables  # noqa: E402  (benches/python, put on the path above)
import flop_count  # noqa: E402
import limit  # noqa: E402
import map_overhead  # noqa: E402

TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
CRITERION = Path(os.environ.get("CRITERION_HOME", TARGET / "criterion"))
GROUPS = ["stiffness_per_pose", "model_per_pose", "workspace_map", "model_map", "paper_grid", "msa_scaling"]
PNG = ROOT / "benches" / "msa_scaling.png"
OUT = ROOT / "BENCHMARKS.md"
PY = sys.executable
PROFILE_DIR = "release"  # set from --profile in main(); `bench` builds land in target/release
#: Bench-ID rows of `stiffness_per_pose` shown first (the closed-form Tripteron's methods).
CLOSED_FORM_ROWS = ["vjm", "vjm-fd", "msa-dense", "msa-sparse", "msa-chain", "kinematics"]

POSES = ["centre", "off-centre", "near-corner"]
METHODS = ["vjm", "vjm-fd", "msa-dense", "msa-sparse", "msa-chain"]
MSA = ["msa-dense", "msa-sparse", "msa-chain"]
FASTEST_MSA = "msa-chain"
PAPER_VJM_S, PAPER_MSA_S, PAPER_POINTS = 97.0, 4.5, 729


def log(msg: str) -> None:
    print(f"[report] {msg}", file=sys.stderr, flush=True)


def run(cmd: list[str], env: dict | None = None, check: bool = True, **kw) -> subprocess.CompletedProcess:
    log("$ " + " ".join(cmd))
    full_env = {**os.environ, **(env or {})}
    return subprocess.run(cmd, cwd=ROOT, env=full_env, check=check, text=True, **kw)


def capture(cmd: list[str]) -> str:
    try:
        return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unavailable"


# ---------------------------------------------------------------------------------------------
# Machine


def machine() -> dict:
    lscpu = capture(["lscpu"])
    fields = {}
    for line in lscpu.splitlines():
        if ":" in line:
            k, v = line.split(":", 1)
            fields[k.strip()] = v.strip()
    mem = "unknown"
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                mem = f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    try:
        import numpy

        numpy_version = numpy.__version__
    except ImportError:
        numpy_version = "not installed"
    status = capture(["git", "status", "--porcelain", "--untracked-files=no"])
    return {
        "cpu": fields.get("Model name", platform.processor() or "unknown"),
        # Family and model tell CPU generations apart that share a model name (a VM's
        # "AMD EPYC" may be Zen 3 or Zen 4), and the widest vector extension what it can do.
        "family_model": f"family {fields.get('CPU family', '?')}, model {fields.get('Model', '?')}",
        "widest_simd": next((f for f in ("avx512f", "avx2", "avx", "sse2")
                             if f in fields.get("Flags", "").split()), "unknown"),
        "cpus": fields.get("CPU(s)", str(os.cpu_count())),
        "threads_per_core": fields.get("Thread(s) per core", "?"),
        "hypervisor": fields.get("Hypervisor vendor", "none"),
        "l2": fields.get("L2 cache", "?"),
        "mem": mem,
        "os": f"{platform.system()} {platform.release()}",
        "rustc": capture(["rustc", "--version"]),
        "python": platform.python_version(),
        "numpy": numpy_version,
        "commit": capture(["git", "rev-parse", "--short", "HEAD"])
        + (" (+ uncommitted changes)" if status not in ("", "unavailable") else ""),
        "date": _dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
    }


# ---------------------------------------------------------------------------------------------
# Criterion


def run_benches(reuse: bool, quick: bool, profile: str) -> None:
    if not reuse:
        for g in GROUPS:
            shutil.rmtree(CRITERION / g, ignore_errors=True)
        # Each criterion target named: `--benches` also runs the lib's libtest harness, which
        # rejects criterion's `--quick`.
        targets = [a for b in bench_targets() for a in ("--bench", b)]
        run(["cargo", "bench", "--profile", profile, "-p", "parastiff-benches", *targets,
             *(["--", "--quick"] if quick else [])])
    run(["cargo", "build", "--profile", profile, "-p", "parastiff-benches", "--bins"])


def bench_targets() -> list[str]:
    """The `[[bench]]` targets of benches/Cargo.toml, in file order."""
    text = (ROOT / "benches" / "Cargo.toml").read_text()
    return re.findall(r'^\[\[bench\]\]\s*\nname\s*=\s*"([^"]+)"', text, re.M)


def criterion_results() -> dict[str, dict]:
    """full_id -> {median, lo, hi} (ns), from every ``new/`` directory under CRITERION."""
    return bench_tables.read_criterion(CRITERION)


# ---------------------------------------------------------------------------------------------
# Limit: peak rate, target features


def rustc_cfg_features() -> list[str]:
    """Target features of this build (`rustc --print cfg` with the current RUSTFLAGS)."""
    flags = os.environ.get("RUSTFLAGS", "").split()
    out = capture(["rustc", *flags, "--print", "cfg"])
    return re.findall(r'^target_feature="([^"]+)"', out, re.M)


def peak_native(seconds: float) -> dict | None:
    """``peak_fma.rs`` compiled alone (it uses only std) for the native CPU, and run."""
    if not shutil.which("rustc"):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "peak_fma_native"
        p = run(["rustc", "--edition", "2024", "-C", "opt-level=3", "-C", "target-cpu=native",
                 str(ROOT / "benches" / "src" / "bin" / "peak_fma.rs"), "-o", str(exe)],
                capture_output=True, check=False)
        if p.returncode != 0:
            log(f"native peak_fma did not build: {p.stderr[-400:]}")
            return None
        return run_json([str(exe), "--seconds", str(seconds)])


def side_by_side_command(n: int, repeats: int) -> tuple[list[str], dict, str]:
    """The per-core side-by-side: argv, environment, and the command as shown in the report.

    One thread for rayon and every BLAS; OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE are unset in
    this command alone (the machine sets them for old OpenBLAS builds; they slow a current
    NumPy), as the env README says; threadpoolctl's report of the kernel is recorded."""
    one = {"RAYON_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1",
           "MKL_NUM_THREADS": "1"}
    argv = [PY, "benches/python/side_by_side.py", "--n", str(n), "--repeats", str(repeats)]
    shown = ("env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "
             + " ".join(f"{k}={v}" for k, v in one.items())
             + f" .venv/bin/python benches/python/side_by_side.py --n {n} --repeats {repeats}")
    return argv, one, shown


def run_side_by_side(n: int, repeats: int) -> tuple[dict | None, str]:
    argv, one, shown = side_by_side_command(n, repeats)
    env = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE")}
    env.update(one)
    log("$ " + shown)
    p = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True, check=False)
    if p.returncode != 0:
        log(f"side_by_side failed: {p.stderr[-800:]}")
        return None, shown
    try:
        return json.loads(p.stdout.strip().splitlines()[-1]), shown
    except (json.JSONDecodeError, IndexError):
        return None, shown


# ---------------------------------------------------------------------------------------------
# Helpers run by the report


def bin_path(name: str) -> str:
    return str(TARGET / PROFILE_DIR / name)


def big_map(poses: float, chunk: float, threads: int | None = None, timed: bool = False) -> dict:
    cmd = [bin_path("big_map"), "--poses", str(int(poses)), "--chunk", str(int(chunk)), "--method", "vjm"]
    env = {"RAYON_NUM_THREADS": str(threads)} if threads else None
    if timed and Path("/usr/bin/time").exists():
        with tempfile.NamedTemporaryFile("r", suffix=".time") as tf:
            p = run(["/usr/bin/time", "-v", "-o", tf.name, *cmd], env=env, capture_output=True)
            res = json.loads(p.stdout.strip().splitlines()[-1])
            m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", Path(tf.name).read_text())
            res["max_rss_kib"] = int(m.group(1)) if m else None
            res["rss_source"] = "/usr/bin/time -v"
    else:
        p = run(cmd, env=env, capture_output=True)
        res = json.loads(p.stdout.strip().splitlines()[-1])
        res["max_rss_kib"] = res.get("vm_hwm_kib")
        res["rss_source"] = "VmHWM of /proc/self/status"
    return res


def big_map_pairs(poses: float, chunk: float, pairs: int) -> tuple[dict, dict, list[float]]:
    """``pairs`` back-to-back runs of ``big_map`` on the default pool and on one thread: the
    runs of median time of each, and every pair's parallel efficiency ``t₁ / (threads · t)``
    (a pair's two runs see about the same host, which drifts from minute to minute)."""
    par, one = [], []
    for _ in range(pairs):
        par.append(big_map(poses, chunk))
        one.append(big_map(poses, chunk, threads=1))
    effs = [o["map_s"] / (p["threads"] * p["map_s"]) for p, o in zip(par, one, strict=True) if p["threads"] > 1]

    def mid(runs: list[dict]) -> dict:
        return sorted(runs, key=lambda r: r["map_s"])[len(runs) // 2]

    return mid(par), mid(one), effs


def callgrind_instructions(method: str, n1: int, n2: int, n_max: int) -> float | None:
    """Instructions per pose of ``op_count`` between n1 and n2 poses, or None."""
    if not shutil.which("valgrind"):
        return None
    totals = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in (n1, n2):
            outf = Path(tmp) / f"cg.{method}.{n}"
            p = run(
                ["valgrind", "--tool=callgrind", f"--callgrind-out-file={outf}",
                 bin_path("op_count"), method, str(n), str(n_max)],
                capture_output=True, check=False,
            )
            if p.returncode != 0 or not outf.exists():
                log(f"callgrind failed for {method}: {p.stderr[-500:]}")
                return None
            m = re.search(r"^(?:summary|totals): (\d+)", outf.read_text(), re.M)
            if not m:
                return None
            totals.append(int(m.group(1)))
    return (totals[1] - totals[0]) / (n2 - n1)


def _short_name(fn: str) -> str:
    fn = fn.split(" [", 1)[0]
    fn = fn.split(":", 1)[1] if fn.startswith(("???:", "./")) or ".c:" in fn or ".S:" in fn else fn
    if "ops::arith::Mul<" in fn and fn.endswith("::mul"):
        return "nalgebra dense matrix product (`Mul::mul`)"
    prev = None
    while prev != fn:  # drop generic arguments (a `<...>` right after a name), innermost first
        prev, fn = fn, re.sub(r"(?<=\w)<[^<>]*>", "", fn)
    fn = re.sub(r"<impl [^<>]* for ([^<>]*)>", r"\1", fn)
    fn = re.sub(r"<impl ([^<>]*)>", r"\1", fn)
    fn = re.sub(r"<([^<>]*) as [^<>]*>", r"\1", fn)
    return f"`{fn}`"


def callgrind_profile(method: str, n: int = 2000, top: int = 8) -> list[tuple[float, str]] | None:
    """The `top` functions by self instructions of `op_count METHOD n` (share %, name)."""
    if not (shutil.which("valgrind") and shutil.which("callgrind_annotate")):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        outf = Path(tmp) / "cg.out"
        p = run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={outf}",
                 bin_path("op_count"), method, str(n), str(n)], capture_output=True, check=False)
        if p.returncode != 0:
            return None
        ann = subprocess.run(["callgrind_annotate", "--inclusive=no", str(outf)],
                             capture_output=True, text=True).stdout
    rows = []
    for line in ann.splitlines():
        m = re.match(r"\s*([\d,]+) \(\s*([\d.]+)%\)\s+(.*)$", line)
        if m and "PROGRAM TOTALS" not in line:
            rows.append((float(m.group(2)), _short_name(m.group(3))))
    return rows[:top]


def run_json(cmd: list[str], env: dict | None = None) -> dict | None:
    p = run(cmd, env=env, capture_output=True, check=False)
    if p.returncode != 0:
        log(f"failed: {p.stderr[-800:]}")
        return None
    try:
        return json.loads(p.stdout.strip().splitlines()[-1])
    except (json.JSONDecodeError, IndexError):
        return None


# ---------------------------------------------------------------------------------------------
# Analytic operation counts (flops of the formulation, dense 6x6 kernels; see the report text)

MAT6 = 2 * 6**3  # one dense 6x6 product


def flops_vjm() -> int:
    per_leg = (
        108  # actuator spring s s^T / k
        + 4 * 15  # unit twists of the actuator and the 3 passive joints at P
        + 2 * (45 + 2 * MAT6 + 36)  # 2 beams: G = D(P-E) diag(R,R), G c G^T, accumulate
        + 90  # Cholesky of the 6x6 compliance
        + 216  # X = L^-1 (6 right-hand sides)
        + 3 * 72  # X J_q (3 passive columns)
        + 260  # pivoted Gram-Schmidt with re-orthogonalisation (3 columns)
        + 3 * 144  # Y -= u (u^T Y), 3 basis vectors
        + MAT6  # K_c = Y^T Y
    )
    return 3 * per_leg + 2 * 36  # three legs, summed


def flops_chain(n: int) -> int:
    elim = 90 + 216 + 3 * 72 + 260 + 3 * 144 + MAT6
    per_beam = 90 + 2 * 216 + 2 * MAT6 + n * (2 * MAT6 + 36)  # K22 chol+inverse, rotate, n nodes
    per_leg = 108 + 4 * 15 + 2 * per_beam + elim
    return 3 * per_leg + 2 * 36


def system_size(n: int) -> int:
    """Per-leg MSA system size m = 12 N - 6 (N = 9 nodes at n = 1, two more per extra split)."""
    return 12 * (9 + 2 * (n - 1)) - 6


def flops_dense(n: int) -> int:
    m = system_size(n)
    assembly = (2 * n) * 2 * 2 * 12**3 + 4 * 500  # 12x12 element rotations, joints/links
    return 3 * int(2 * m**3 / 3 + 2 * 6 * m**2 + 2 * 6 * 6 * m + assembly) + 2 * 36


def flops_sparse(n: int, half_band: int = 24) -> int:
    """Model: banded LU without extra fill, half bandwidth ~2 nodes (24 unknowns)."""
    m = system_size(n)
    b = half_band
    assembly = (2 * n) * 2 * 2 * 12**3 + 4 * 500
    return 3 * int(2 * m * b * b + 4 * 6 * m * b + 2 * 6 * 6 * m + assembly) + 2 * 36


def flops_vjm_fd() -> int:
    # 16 Jacobian columns (13 virtual + 3 passive) x 2 displaced forward kinematics of a chain of
    # ~12 rigid transforms (~60 flops each, plus a rotation-matrix difference), then as VJM.
    per_leg = 16 * 2 * (12 * 60 + 100)
    return 3 * per_leg + flops_vjm()


# ---------------------------------------------------------------------------------------------
# Formatting


def model_group_pairs(medians: dict[str, float], per_pose_med: dict) -> list[tuple[str, str, float]]:
    """(model id, closed-form method, ratio) for `model_per_pose/tripteron-model/<method>` against
    the median over poses of the closed form's `stiffness_per_pose/<method>/*`."""
    out = []
    for k, v in medians.items():
        parts = k.split("/")
        if len(parts) == 3 and parts[0] == "model_per_pose" and parts[1] == "tripteron-model":
            ref = per_pose_med.get(parts[2])
            if ref:
                out.append((k, f"stiffness_per_pose/{parts[2]}", v / ref))
    return out


def fmt_time(ns: float | None) -> str:
    if ns is None or not math.isfinite(ns):
        return "–"
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def fmt_rate(x: float | None) -> str:
    if x is None or not math.isfinite(x):
        return "–"
    if x >= 1e6:
        return f"{x / 1e6:.3g} M/s"
    if x >= 1e3:
        return f"{x / 1e3:.3g} k/s"
    return f"{x:.3g} /s"


def geomean(xs: list[float]) -> float:
    xs = [x for x in xs if x is not None]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else float("nan")


QUICK = False  # set from --quick in main(): a smoke test gives no verdicts


def verdict(ok: bool | None) -> str:
    if QUICK:
        return "– (`--quick` run: no verdict)"
    return "–" if ok is None else ("**met**" if ok else "**not met**")


# ---------------------------------------------------------------------------------------------
# Main


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reuse", action="store_true", help="reuse criterion results in target/criterion")
    ap.add_argument("--no-callgrind", action="store_true", help="skip the instruction counts")
    ap.add_argument("--quick", action="store_true",
                    help="smoke test: criterion --quick, tiny maps and Python runs (numbers meaningless)")
    ap.add_argument("--profile", default="bench",
                    help="cargo profile of the benches and helper bins (default: bench = target/release)")
    args = ap.parse_args()
    global PROFILE_DIR, QUICK
    PROFILE_DIR = "release" if args.profile in ("bench", "release") else args.profile
    q = QUICK = args.quick

    mach = machine()
    load_before = os.getloadavg()
    run_benches(args.reuse, q, args.profile)
    res = criterion_results()
    medians = {k: v["median"] for k, v in res.items()}

    def med(fid: str) -> float | None:
        r = res.get(fid)
        return r["median"] if r else None

    # --- per pose -----------------------------------------------------------------------------
    per_pose = {m: {p: med(f"stiffness_per_pose/{m}/{p}") for p in POSES} for m in METHODS}
    def median3(vals: list[float | None]) -> float | None:
        vals = sorted(v for v in vals if v)
        return vals[len(vals) // 2] if vals else None

    per_pose_med = {m: median3(list(per_pose[m].values())) for m in METHODS}

    # --- maps ---------------------------------------------------------------------------------
    sizes = [1000, 10000, 100000]
    maps = {
        (m, mode, n): med(f"workspace_map/{m}/{mode}/{n}")
        for m in ("vjm", FASTEST_MSA) for mode in ("sequential", "parallel") for n in sizes
    }
    grid = {m: med(f"paper_grid/{m}/sequential/729") for m in METHODS}

    # --- scaling ------------------------------------------------------------------------------
    ns = [1, 2, 4, 8, 16, 32, 64, 128, 256]
    scaling = {s: {n: med(f"msa_scaling/{s}/{n}") for n in ns} for s in MSA}
    cap_file = CRITERION / "msa_scaling" / "dense_cap.json"
    dense_cap = json.loads(cap_file.read_text()) if cap_file.exists() else None

    import numpy as np

    fits = {}
    for s in MSA:
        pts = [(n, t) for n, t in scaling[s].items() if t]
        for label, lo in (("all", 1), ("n>=8", 8), ("n>=64", 64)):
            sel = [(n, t) for n, t in pts if n >= lo]
            if len(sel) >= 2:
                x = np.log([n for n, _ in sel])
                y = np.log([t for _, t in sel])
                fits[(s, label)] = float(np.polyfit(x, y, 1)[0])

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(7, 4.8), dpi=120)
        for s, mk in zip(MSA, "osd"):
            pts = [(n, t) for n, t in scaling[s].items() if t]
            if pts:
                k = fits.get((s, "n>=8"))
                ax.loglog([n for n, _ in pts], [t / 1e3 for _, t in pts], marker=mk,
                          label=f"{s} (slope n≥8: {k:.2f})" if k is not None else s)
        vjm_ns = per_pose_med.get("vjm")
        if vjm_ns:
            ax.axhline(vjm_ns / 1e3, color="grey", ls="--", lw=1, label="VJM (independent of n)")
        ax.set_xlabel("beam elements per flexible link, n")
        ax.set_ylabel("one Tripteron stiffness, µs (median)")
        ax.set_title("MSA cost vs model size (cube centre)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(PNG)
        png_note = f"![MSA scaling]({PNG.relative_to(ROOT).as_posix()})"
    except Exception as exc:
        png_note = f"(plot not written: {exc})"

    # --- big maps -----------------------------------------------------------------------------
    big, big_chunk = (1e4, 1e3) if q else (1e6, 1e5)
    m6, m6_1, effs = big_map_pairs(big, big, 2 if q else 5)
    m7 = big_map(big * 10, big_chunk, timed=True)

    # --- instruction counts -------------------------------------------------------------------
    instr = {}
    if not args.no_callgrind:
        plan = {"vjm": (100, 600), "vjm-fd": (5, 25), "msa-dense": (5, 25), "msa-sparse": (5, 25), "msa-chain": (100, 600)}
        for m, (a, b) in plan.items():
            instr[m] = callgrind_instructions(m, a, b, 2000)

    profiles = {}
    if not args.no_callgrind:
        for m in ("vjm", FASTEST_MSA):
            profiles[m] = callgrind_profile(m)

    # --- limit: peak rate and flops per pose ---------------------------------------------------
    peak_s = 0.1 if q else 1.0
    peak = run_json([bin_path("peak_fma"), "--seconds", str(peak_s)])
    native = peak_native(peak_s)
    counted = {}
    if not args.no_callgrind:
        for m in ("vjm", FASTEST_MSA):
            counted[m] = flop_count.measure(bin_path("op_count"), m, 20 if q else 100, 120 if q else 600)

    # --- Python -------------------------------------------------------------------------------
    n_py = "2000" if q else "100000"
    numpy_1e5 = run_json([PY, "benches/python/vjm_numpy.py", "--n", n_py, "--repeats", "3"])
    numpy_grid = run_json([PY, "benches/python/vjm_numpy.py", "--n", "729", "--repeats", "7"])
    py_default = run_json([PY, "benches/python/py_bindings.py", "--n", n_py])
    py_one = None
    if py_default and py_default.get("available"):
        py_one = run_json([PY, "benches/python/py_bindings.py", "--n", n_py], env={"RAYON_NUM_THREADS": "1"})
    sbs, sbs_cmd = run_side_by_side(int(n_py), 3 if q else 7)
    grid_n, rounds = ("11", "3") if q else ("41", "7")
    maps_vs_batch = run_json([PY, "benches/python/map_overhead.py", "--n", grid_n, "--rounds", rounds])
    maps_cmd = f".venv/bin/python benches/python/map_overhead.py --n {grid_n} --rounds {rounds}"
    py_rust = None
    if py_default and py_default.get("available"):
        py_rust = run_json([PY, "benches/python/py_vs_rust.py", "--big-map", bin_path("big_map"),
                            "--n", n_py, "--rounds", "3" if q else "7"])
        if py_rust and not py_rust.get("available"):
            py_rust = None

    load_after = os.getloadavg()
    # =========================================================================================
    L: list[str] = []
    w = L.append
    w("# parastiff benchmarks")
    w("")
    w("Generated by `.venv/bin/python benches/report.py` — do not edit by hand; rerun it. "
      "All times are criterion medians (ns → shown in µs/ms/s) unless stated otherwise; "
      "inputs are deterministic (fixed poses, or a seeded LCG over [0.05, 0.95]³).")
    w("")
    w("## Machine")
    w("")
    w(f"- CPU: {mach['cpu']} ({mach['family_model']}; widest vector extension "
      f"`{mach['widest_simd']}`), {mach['cpus']} logical CPUs ({mach['threads_per_core']} thread/core), "
      f"hypervisor: {mach['hypervisor']}; RAM {mach['mem']}")
    w(f"- {mach['os']}; {mach['rustc']}; Python {mach['python']}, NumPy {mach['numpy']}")
    w(f"- parastiff commit {mach['commit']}; generated {mach['date']}")
    w(f"- Load average (1/5/15 min) at the start of the run: "
      f"{' / '.join(f'{x:.2f}' for x in load_before)}; at the end: {' / '.join(f'{x:.2f}' for x in load_after)} "
      f"(2 cores: anything above ~0 means other processes competed with the benches).")
    w(f"- Build: `cargo bench --profile {args.profile}` (bench = release, codegen-units 4), "
      f"RUSTFLAGS={os.environ.get('RUSTFLAGS') or '(unset)'}, no `target-cpu=native`. "
      "Other processes (compilers) may have shared the 2 cores; medians are robust to that, "
      "but treat ±10 % as noise.")
    if q:
        w("- **`--quick` run**: criterion quick mode, big maps of 10⁴/10⁵ poses instead of 10⁶/10⁷, "
          "Python runs on 2,000 poses. A smoke test of the machinery: **the numbers below are "
          "not benchmarks** and the map-size labels do not match the sizes run.")
    w("")

    # ---- targets
    vjm_pose = per_pose_med["vjm"]
    chain_pose = per_pose_med[FASTEST_MSA]
    seq_vjm_1e5 = maps.get(("vjm", "sequential", 100000))
    ratio_fast = chain_pose / vjm_pose if chain_pose and vjm_pose else None
    k_sparse = fits.get(("msa-sparse", "n>=8"))
    rss_mib = m7["max_rss_kib"] / 1024 if m7.get("max_rss_kib") else None
    w("## Targets (issues 5, 8, 11)")
    w("")
    w("| target | measured | verdict |")
    w("|---|---|---|")
    w(f"| VJM ≤ 1 µs per pose, one core | {fmt_time(vjm_pose)} per stiffness (median of the 3 fixed poses); "
      f"{fmt_time(seq_vjm_1e5 / 1e5 if seq_vjm_1e5 else None)} per pose in the sequential 10⁵ deflection map | "
      f"{verdict(vjm_pose <= 1000 if vjm_pose else None)} |")
    w(f"| fastest MSA ({FASTEST_MSA}) within 3× of VJM | {fmt_time(chain_pose)}: "
      f"{bench_tables.takes(FASTEST_MSA, ratio_fast, 'VJM')} | {verdict(ratio_fast <= 3 if ratio_fast else None)} |")
    w(f"| 10⁶-pose VJM deflection map ≤ 1 s wall, 2 cores | {m6['map_s']:.3f} s ({m6['threads']} threads; "
      f"{m6_1['map_s']:.3f} s on 1 thread) | {verdict(m6['map_s'] <= 1.0)} |")
    w(f"| 10⁷-pose map, peak memory < 1 GiB | {rss_mib:.1f} MiB max RSS ({m7['rss_source']}), chunks of "
      f"{m7['chunk']:,} poses, {m7['map_s']:.2f} s | {verdict(rss_mib < 1024 if rss_mib else None)} |"
      if rss_mib else "| 10⁷-pose map, peak memory < 1 GiB | not measured | – |")
    def linear(k: float | None) -> bool:
        return k is not None and 0.75 <= k <= 1.3

    k_big = fits.get(("msa-sparse", "n>=64"))
    if k_sparse is not None:
        v = verdict(linear(k_sparse))
        if not linear(k_sparse) and linear(k_big):
            v = f"**met only for n ≥ 64** (k = {k_big:.2f}); not met below (see the scaling section)"
        w(f"| sparse MSA cost ~ linear in n | fitted exponent {k_sparse:.2f} (n ≥ 8; "
          f"{fits.get(('msa-sparse', 'all'), float('nan')):.2f} over all n; "
          + (f"{k_big:.2f} for n ≥ 64" if k_big is not None else "–") + f") | {v} |")
    else:
        w("| sparse MSA cost ~ linear in n | not measured | – |")
    # issue 11 (speed, round 2) and issue 8 (generic models)
    w(f"| VJM ≤ 0.5 µs per pose, one core (issue 11) | {fmt_time(vjm_pose)} | "
      f"{verdict(vjm_pose <= 500 if vjm_pose else None)} |")
    w(f"| {FASTEST_MSA} ≤ 2× VJM (issue 11) | {bench_tables.takes(FASTEST_MSA, ratio_fast, 'VJM')} | "
      f"{verdict(ratio_fast <= 2 if ratio_fast else None)} |")
    w(f"| 10⁶-pose VJM deflection map ≤ 0.3 s, 2 cores (issue 11) | {m6['map_s']:.3f} s | "
      f"{verdict(m6['map_s'] <= 0.3)} |")
    # Parallel efficiency: the one-thread time over `threads` times the parallel time, the
    # median over back-to-back pairs of runs.
    eff = statistics.median(effs) if effs else None
    w("| the 10⁶-pose map's parallel efficiency ≥ 90 % (issue 11) | "
      + (f"{100 * eff:.0f} %, the median of {len(effs)} back-to-back pairs of runs "
         f"({100 * min(effs):.0f}–{100 * max(effs):.0f} %; medians {m6_1['map_s']:.3f} s on 1 thread, "
         f"{m6['map_s']:.3f} s on {m6['threads']})" if eff else "one thread only")
      + f" | {verdict(eff >= 0.9 if eff else None)} |")
    # Python's 10⁵-pose stiffness call against the same batch call in Rust (big_map), the two
    # alternated round by round: Python's throughput within 10 % of Rust's or better.
    py_ratio = (py_rust or {}).get("ratio")
    w("| from Python, a 10⁵-pose call within 10 % of the Rust map's throughput (issue 11) | "
      + (f"`robot.stiffness` {fmt_rate(py_rust['python_poses_per_s'])} against Rust's "
         f"`batch::stiffness` (`big_map --quantity stiffness`) {fmt_rate(py_rust['rust_poses_per_s'])} "
         f"on {py_rust['n']:,} poses, alternated over {py_rust['rounds']} rounds: {py_ratio:.2f}× "
         f"(median of the rounds' ratios)" if py_ratio else "not measured")
      + f" | {verdict(py_ratio >= 0.9 if py_ratio else None)} |")
    pairs = [pr for pr in bench_tables.model_pairs(medians) if pr[0].startswith("stiffness_per_pose/")]
    pairs += model_group_pairs(medians, per_pose_med)
    if pairs:
        worst = max(pairs, key=lambda pr: pr[2])
        w(f"| `tripteron` model within 3× of the closed form per pose (issues 8, 11) | worst of "
          f"{len(pairs)}: {bench_tables.takes(f'`{worst[0]}`', worst[2], f'`{worst[1]}`')} | "
          f"{verdict(worst[2] <= 3)} |")
    else:
        w("| `tripteron` model within 3× of the closed form per pose (issues 8, 11) | no model bench IDs found | – |")
    if sbs and sbs.get("available"):
        w(f"| parastiff ≥ {limit.NUMPY_TARGET:g}× NumPy per core, from Python (issue 11) | "
          f"{bench_tables.takes('NumPy', sbs['speedup'], 'parastiff')} | "
          f"{verdict(sbs['speedup'] >= limit.NUMPY_TARGET)} |")
    else:
        w(f"| parastiff ≥ {limit.NUMPY_TARGET:g}× NumPy per core, from Python (issue 11) | not measured | – |")
    w("")

    # ---- per pose
    w("## One stiffness per pose (`stiffness_per_pose`)")
    w("")
    w("The public call `Tripteron::stiffness(p, method)`: inverse kinematics, posing the legs and "
      "the 6×6 stiffness. `kinematics` is posing the three legs alone (into reused buffers). "
      "Every bench ID of the group is listed: the closed-form Tripteron's methods first, then "
      "one table per other prefix (e.g. the generic `Model` presets); the last column says how "
      "many times the time of closed-form VJM (median of its poses) each case takes.")
    w("")
    for line in bench_tables.group_markdown(medians, "stiffness_per_pose", CLOSED_FORM_ROWS, "vjm",
                                            col_order=POSES):
        w(line)
    w("")
    w("Ratios: " + "; ".join(bench_tables.takes(m, per_pose_med[m] / vjm_pose if per_pose_med[m] and vjm_pose
                                                else None, "vjm") for m in MSA)
      + "; " + bench_tables.takes("vjm-fd (the paper's finite differences)", per_pose_med["vjm-fd"] / vjm_pose
                                  if per_pose_med["vjm-fd"] and vjm_pose else None, "analytic vjm") + ".")
    w("")
    pose_pairs = [pr for pr in bench_tables.model_pairs(medians) if pr[0].startswith("stiffness_per_pose/")]
    if pose_pairs:
        w("Generic `Model` (`tripteron` preset) against the closed-form `Tripteron`, pose by pose "
          "(target: within 3×): " + "; ".join(
              bench_tables.takes(f"`{a.split('/', 1)[1]}`", r, f"`{b.split('/', 1)[1]}`")
              for a, b, r in pose_pairs) + ".")
        w("")

    # ---- generic models (issue 8): the `model_per_pose` and `model_map` groups
    model_ids = sorted(k for k in medians if k.split("/", 1)[0] in ("model_per_pose", "model_map"))
    if model_ids:
        w("## Generic models (`model_per_pose`, `model_map`)")
        w("")
        w("Mechanisms posed by numerical inverse kinematics (`Model`): `tripteron-model` is "
          "`Tripteron::default().to_model()`, `gough-stewart` the 6-UPS hexapod. Per-pose cases "
          "are one public `stiffness` call (posing included); `kinematics` is posing alone; the "
          "maps are 10⁴ poses on 2 threads.")
        w("")
        w("| case | median | takes N× the time of closed-form |")
        w("|---|---|---|")
        for k in model_ids:
            parts = k.split("/")
            # Only the same robot has a closed-form twin: the hexapod gets no ratio.
            same_robot = parts[0] == "model_per_pose" and len(parts) > 2 and parts[1] == "tripteron-model"
            ref = per_pose_med.get(parts[2]) if same_robot else None
            ratio = medians[k] / ref if ref else None
            w(f"| `{k}` | {fmt_time(medians[k])} | "
              + (bench_tables.takes(f"`{parts[1]}`", ratio, f"closed-form `{parts[2]}`") if ratio else "–")
              + " |")
        w("")

    # ---- maps
    w("## Workspace maps (`workspace_map`)")
    w("")
    w("Deflection under 1000 N along +X at N random poses. *sequential*: a plain iterator calling "
      "`Tripteron::deflection` per point (one core); *parallel*: `workspace::deflection_map` "
      f"(rayon, {m6['threads']} threads). Throughput in poses per second (median).")
    w("")
    w("| method | mode | " + " | ".join(f"N = {n:,}" for n in sizes) + " |")
    w("|---|---|" + "---|" * len(sizes))
    for m in ("vjm", FASTEST_MSA):
        for mode in ("sequential", "parallel"):
            cells = []
            for n in sizes:
                t = maps[(m, mode, n)]
                cells.append(f"{fmt_rate(n / t * 1e9)} ({fmt_time(t)})" if t else "–")
            w(f"| {m} | {mode} | " + " | ".join(cells) + " |")
    sp = [maps[(m, "sequential", 100000)] / maps[(m, "parallel", 100000)]
          for m in ("vjm", FASTEST_MSA) if maps[(m, "sequential", 100000)] and maps[(m, "parallel", 100000)]]
    if sp:
        w("")
        w(f"At 10⁵ poses, on {m6['threads']} threads: "
          + "; ".join(bench_tables.takes(f"{m} sequential", r, "parallel")
                      for m, r in zip(("vjm", FASTEST_MSA), sp)) + ".")
    w("")
    known = {"vjm", FASTEST_MSA}
    extra = {k: v for k, v in medians.items()
             if k.startswith("workspace_map/") and k.split("/")[1] not in known}
    if extra:
        w("Other `workspace_map` cases (every bench ID found; time per map, median):")
        for line in bench_tables.group_markdown(extra, "workspace_map", [], None):
            w(line)
        w("")
        map_pairs = [pr for pr in bench_tables.model_pairs(medians) if pr[0].startswith("workspace_map/")]
        if map_pairs:
            w("Generic `Model` (`tripteron` preset) maps against the closed form: " + "; ".join(
                bench_tables.takes(f"`{a.split('/', 1)[1]}`", r, f"`{b.split('/', 1)[1]}`")
                for a, b, r in map_pairs) + ".")
            w("")
    w(f"Large maps (`benches/src/bin/big_map.rs`, VJM, wall time of the `deflection_map` calls): "
      f"10⁶ poses in one call: **{m6['map_s']:.3f} s** ({fmt_rate(m6['poses_per_s'])}) on {m6['threads']} threads, "
      f"{m6_1['map_s']:.3f} s on 1; 10⁷ poses in chunks of {m7['chunk']:,}: {m7['map_s']:.2f} s "
      f"({fmt_rate(m7['poses_per_s'])}), peak RSS **{rss_mib:.1f} MiB**, {m7['errors']} failed poses, "
      f"largest deflection {float(m7['max_deflection_m']) * 1e3:.4f} mm." if rss_mib else "")
    w("")

    # ---- scaling
    w("## MSA cost vs model size (`msa_scaling`)")
    w("")
    w("Each flexible link split into n beam elements (per-leg system size m = 12·N − 6 with "
      "N = 7 + 2n nodes: 102 at n = 1); one stiffness at the cube centre. Dense LU is benched "
      "only while one call takes ≤ 1 s"
      + (f": it was stopped at n = {dense_cap['stopped_at_n']} (one probe call took "
         f"{dense_cap['probe_s']:.2f} s), so its largest point is n = "
         f"{max((n for n, t in scaling['msa-dense'].items() if t), default='–')}."
         if dense_cap and dense_cap.get("stopped_at_n") else " (it never exceeded that here)."))
    w("")
    w("| n | m | " + " | ".join(MSA) + " |")
    w("|---|---|" + "---|" * len(MSA))
    for n in ns:
        w(f"| {n} | {system_size(n)} | " + " | ".join(fmt_time(scaling[s][n]) for s in MSA) + " |")
    w("")
    w("Fitted log-log exponents k (time ∝ nᵏ): " + "; ".join(
        f"{s}: {fits[(s, 'n>=8')]:.2f} for n ≥ 8 ({fits[(s, 'all')]:.2f} over all n"
        + (f", {fits[(s, 'n>=64')]:.2f} for n ≥ 64)" if (s, "n>=64") in fits else ")")
        for s in MSA if (s, "n>=8") in fits and (s, "all") in fits) + ". "
      "Dense LU is O(m³) asymptotically; at small n its cost is dominated by assembly and the "
      "O(m²) parts, so its fitted exponent is below 3.")
    w("")
    for s_ in MSA:
        seq = [(n, t) for n, t in scaling[s_].items() if t]
        drops = [(a, b) for (a, ta), (b, tb) in zip(seq, seq[1:]) if tb < 0.7 * ta]
        if drops and s_ == "msa-sparse":
            w(f"**{s_} is not monotone in n**: its time falls from n = {drops[0][0]} to n = "
              f"{drops[0][1]} although the system grows. The likely cause (not verified by "
              "forcing one path): faer's symbolic sparse LU, called with default parameters "
              "(`SupernodalThreshold::AUTO`), picks a simplicial or a supernodal numeric "
              "factorisation from the structure, and the two differ by an order of magnitude on "
              "these block-banded systems; the fit for n ≥ 64 shows the cost above the switch.")
            w("")
        elif drops:
            # No solver switch here (dense LU, or the chain's fixed-size condensation): a drop
            # is not explained by the method, so it is reported as such.
            w(f"**{s_} is not monotone in n**: its time falls from n = {drops[0][0]} to n = "
              f"{drops[0][1]} although the work grows. The method has no size-dependent switch, "
              "so this is not explained by it; on this shared host, medians of the same binary "
              "move by up to ±20 % between runs, more at microsecond times.")
            w("")
    w(png_note)
    w("")

    # ---- operation counts
    w("## Operation count and achieved rate")
    w("")
    w("*flops*: an **analytic estimate** of the floating-point operations of each formulation as "
      "implemented, counting every 6×6 product as dense (2·6³ = 432 flops) and LU as 2m³/3; "
      "kinematics and transcendental functions not counted (see `flops_*` in `benches/report.py` "
      "for the itemisation). Sparse LU fill is not known to the report: its count is a model "
      "(banded LU, half bandwidth 24). *instructions*: **measured** x86-64 instructions per pose "
      "of `Tripteron::stiffness` under `valgrind --tool=callgrind` (difference of two runs of "
      "`op_count` with different pose counts, so start-up cancels). Hardware counters "
      "(`perf stat`) are not available in this VM.")
    w("")
    w("| method | flops / pose (estimate) | instructions / pose (callgrind) | median time | GFLOP/s | G instr/s |")
    w("|---|---|---|---|---|---|")
    fl = {"vjm": flops_vjm(), "vjm-fd": flops_vjm_fd(), "msa-dense": flops_dense(1),
          "msa-sparse": flops_sparse(1), "msa-chain": flops_chain(1)}
    for m in METHODS:
        t = per_pose_med[m]
        ins = instr.get(m)
        w(f"| {m} | {fl[m]:,} | " + (f"{ins:,.0f}" if ins else "–") + f" | {fmt_time(t)} | "
          + (f"{fl[m] / t:.2f}" if t else "–") + " | " + (f"{ins / t:.2f}" if ins and t else "–") + " |")
    w("")
    w("Caveat: valgrind emulates a CPU without AVX-512, so code that dispatches on CPU features "
      "at run time (faer's dense and sparse LU) executes a narrower SIMD path under callgrind than "
      "in the timed run; its instruction counts (and the G instr/s derived from them) overstate "
      "the native instruction count. nalgebra's fixed-size code is compiled for baseline x86-64 "
      "and is counted as it runs.")
    w("")
    w("The analytic estimate counts dense 6×6 kernels; the *counted* flops of the next section "
      "are what the code executes, and are the ones compared with the machine's peak.")
    w("")

    if any(profiles.values()):
        w("### Where the instructions go (callgrind, self cost, 2000 poses of `Tripteron::stiffness`)")
        w("")
        for m, rows in profiles.items():
            if not rows:
                continue
            w(f"**{m}**: " + "; ".join(f"{share:.1f} % {name}" for share, name in rows) + ".")
            w("")

    # ---- limit and side by side
    for line in limit.limit_markdown(peak, native, os.environ.get("RUSTFLAGS", ""), rustc_cfg_features(),
                                     counted, {m: per_pose_med.get(m) for m in counted}):
        w(line)
    for line in limit.side_by_side_markdown(sbs, sbs_cmd, quick=q):
        w(line)
    for line in map_overhead.markdown(maps_vs_batch, maps_cmd):
        w(line)
    w("")

    # ---- paper & numpy
    w("## Against the paper and a NumPy baseline")
    w("")
    w(f"The paper (Python) reports **97 s (VJM)** and **4.5 s (MSA)** for one deflection map; its "
      f"grid is not stated. **Assumption:** its interior grid 0.1, 0.2, …, 0.9 on each axis, "
      f"9³ = {PAPER_POINTS} points (bench group `paper_grid`, sequential, one core, the same grid).")
    w("")
    w("| method | this map | paper | the paper takes N× the time of this map |")
    w("|---|---|---|---|")
    for m in METHODS:
        t = grid[m]
        paper = PAPER_VJM_S if m.startswith("vjm") else PAPER_MSA_S
        w(f"| {m} | {fmt_time(t)} | {paper:g} s | " + bench_tables.fmt_ratio(paper / (t / 1e9) if t else None) + " |")
    if numpy_grid:
        w(f"| NumPy VJM baseline (stiffness only, vectorised) | {numpy_grid['median_s'] * 1e3:.3g} ms | 97 s | "
          f"{bench_tables.fmt_ratio(PAPER_VJM_S / numpy_grid['median_s'])} |")
    w("")
    if grid["vjm"] and grid[FASTEST_MSA]:
        pair = grid["msa-dense"] / grid["vjm-fd"] if grid["msa-dense"] and grid["vjm-fd"] else None
        w(f"In the paper {bench_tables.takes('VJM', PAPER_VJM_S / PAPER_MSA_S, 'MSA')}; here "
          f"{bench_tables.takes(FASTEST_MSA, grid[FASTEST_MSA] / grid['vjm'], 'analytic VJM')}, and in "
          f"the paper-style pair {bench_tables.takes('msa-dense', pair, 'vjm-fd')}: the paper's "
          "gap came from its implementations, not from the methods, which are algebraically the "
          "same condensation (see `crates/parastiff/src/stiffness/msa/chain.rs`).")
        w("")
    if numpy_1e5:
        rust_seq = 1e9 / vjm_pose if vjm_pose else None
        par_1e5 = maps.get(("vjm", "parallel", 100000))
        rust_par = 1e5 / par_1e5 * 1e9 if par_1e5 else None  # the parallel 10⁵ map's throughput
        w(f"NumPy baseline `benches/python/vjm_numpy.py` (same model, vectorised over poses, "
          f"stiffness only), timed in this run at {numpy_1e5['n']:,} poses: **{fmt_rate(numpy_1e5['poses_per_s'])}** "
          f"({numpy_1e5['median_s']:.3f} s). Rust VJM: {fmt_rate(rust_seq)} per core (stiffness), "
          + (f"{fmt_rate(rust_par)} for the parallel deflection map: "
             + bench_tables.takes("NumPy", rust_par / numpy_1e5["poses_per_s"], "the parallel Rust map")
             + ". The per-core comparison from Python is the side-by-side table above."
             if rust_par else "."))
        w("")

    # ---- python
    w("## From Python (`robot.stiffness(points)`, 10⁵ poses)")
    w("")
    if not py_default or not py_default.get("available"):
        reason = (py_default or {}).get("reason", "the script failed")
        w(f"*Skipped:* the `parastiff` Python package is not importable from this interpreter "
          f"({reason}). Install it with `.venv/bin/maturin develop --release` and rerun.")
    else:
        w("`benches/python/py_bindings.py`: median of repeated calls on a (10⁵, 3) float64 array; "
          "*2 threads*: two Python threads each making the same call at once (the binding releases "
          "the GIL), speed-up = 2 × one-call time ÷ two-thread time. With the default rayon pool "
          "one call already uses both cores, so ~1× is expected; with `RAYON_NUM_THREADS=1` the "
          "two calls share that one pool worker, so ~1× is expected there too: threads cannot "
          "beat the pool's cores. That the GIL is released is tested directly by "
          "`tests/test_concurrency.py` (another Python thread keeps running during a 10⁵-pose "
          "batch).")
        w("")
        w("| method | poses/s (one call) | 2-thread speed-up | poses/s, RAYON_NUM_THREADS=1 | 2-thread speed-up, 1 rayon thread |")
        w("|---|---|---|---|---|")
        for m, r in py_default["methods"].items():
            r1 = (py_one or {}).get("methods", {}).get(m, {})
            if "error" in r:
                w(f"| {m} | error: {r['error']} | | | |")
                continue
            w(f"| {m} | {fmt_rate(r['poses_per_s'])} | {r['two_thread_speedup']:.2f}× | "
              f"{fmt_rate(r1.get('poses_per_s'))} | "
              + (f"{r1['two_thread_speedup']:.2f}×" if "two_thread_speedup" in r1 else "–") + " |")
    w("")

    w("## Reproduce")
    w("")
    w("```sh")
    w(".venv/bin/python benches/report.py          # everything, from scratch (~10 min)")
    w(".venv/bin/python benches/report.py --quick  # smoke test of the machinery (numbers meaningless)")
    w(".venv/bin/python -m pytest benches/python   # tests of the report's parsing and tables")
    w("cargo bench -p parastiff-benches            # the criterion groups only")
    w("cargo bench -p parastiff-benches --bench msa_scaling   # one group")
    w("```")
    w("")
    OUT.write_text("\n".join(L))
    log(f"wrote {OUT} and {PNG}")


if __name__ == "__main__":
    main()
