//! The machine's peak double-precision floating-point rate on one core, as reachable by code
//! built with the same flags as the benches: a multiply-add loop over independent accumulator
//! chains, so it is bound by the FP units' throughput, not by their latency.
//!
//! ```text
//! peak_fma [--seconds S]
//! ```
//!
//! Each chain updates `acc ← acc·a + b` (2 flops). With `CHAINS` independent chains of `W`
//! lanes, the loop issues `CHAINS` independent vector operations per iteration: more than the
//! FP ports' latency × throughput product (4 cycles × 2 ports = 8 on current x86), so the
//! ports never wait. Two kernels:
//!
//! - *scalar*: `W = 1`. Each step goes through [`std::hint::black_box`] so the compiler cannot
//!   pack the chains into SIMD registers; the loads it adds use the load ports, not the FP ones.
//! - *simd*: `W` = the widest f64 vector the build enables (`avx512f` → 8, `avx` → 4,
//!   `sse2` → 2): plain arrays the compiler vectorises.
//!
//! Where the build enables `fma`, the update is [`f64::mul_add`] (one fused instruction);
//! otherwise it is a separate multiply and add (without the `fma` target feature `mul_add`
//! would be a call into libm). Either way an update counts as 2 flops. Each kernel runs for
//! about `S` seconds (default 0.5) in repeats of fixed work; the best repeat is reported.
//! Prints one JSON line: the build's target features, the SIMD width, whether FMA is fused,
//! and GFLOP/s per core of each kernel.

use std::hint::black_box;
use std::time::Instant;

/// Independent chains per kernel: 12 covers an 8-cycle dependent step (multiply then add) on
/// 2 ports, and with the two constants still fits in the 16 SSE/AVX registers (no spills).
const CHAINS: usize = 12;
/// Loop iterations per timed repeat.
const ITERS: usize = 1 << 20;

/// The widest f64 SIMD width the build enables.
const SIMD_WIDTH: usize = if cfg!(target_feature = "avx512f") {
    8
} else if cfg!(target_feature = "avx") {
    4
} else if cfg!(target_feature = "sse2") || cfg!(target_feature = "neon") {
    2
} else {
    1
};

/// Whether `f64::mul_add` compiles to one fused instruction in this build.
const FUSED: bool = cfg!(target_feature = "fma");

#[inline(always)]
fn madd(acc: f64, a: f64, b: f64) -> f64 {
    if FUSED {
        acc.mul_add(a, b)
    } else {
        acc * a + b
    }
}

/// `ITERS` updates of `CHAINS` vector chains of `W` lanes; the result escapes via `black_box`.
#[inline(never)]
fn simd_kernel<const W: usize>(a: f64, b: f64) -> f64 {
    let mut acc = [[1.0f64; W]; CHAINS];
    for (c, chain) in acc.iter_mut().enumerate() {
        for (l, x) in chain.iter_mut().enumerate() {
            *x += (c * W + l) as f64 * 1e-3;
        }
    }
    // Per-lane constants, and the result escaping whole through `black_box` rather than a
    // lane-by-lane sum: with a final scalar reduction LLVM kept the chains scalar and
    // shuffled them into vectors every iteration (checked with objdump at baseline x86-64).
    let (va, vb) = ([a; W], [b; W]);
    for _ in 0..ITERS {
        for chain in acc.iter_mut() {
            for l in 0..W {
                chain[l] = madd(chain[l], va[l], vb[l]);
            }
        }
    }
    black_box(&acc);
    acc[0][0]
}

/// `ITERS` updates of `CHAINS` scalar chains, each step fenced by `black_box`.
#[inline(never)]
fn scalar_kernel(a: f64, b: f64) -> f64 {
    let mut acc = [1.0f64; CHAINS];
    for (c, x) in acc.iter_mut().enumerate() {
        *x += c as f64 * 1e-3;
    }
    for _ in 0..ITERS {
        for x in acc.iter_mut() {
            *x = black_box(madd(*x, a, b));
        }
    }
    acc.iter().sum()
}

/// Best GFLOP/s of `kernel` over repeats lasting about `seconds` in all.
fn best_gflops(lanes: usize, seconds: f64, kernel: impl Fn(f64, f64) -> f64) -> f64 {
    // a·x + b with a < 1 converges to b/(1-a): the values stay finite and normal.
    let (a, b) = (black_box(0.999_999), black_box(1e-6));
    let flops = (2 * CHAINS * lanes * ITERS) as f64;
    let start = Instant::now();
    let mut best = f64::INFINITY;
    let mut sink = 0.0;
    while best.is_infinite() || start.elapsed().as_secs_f64() < seconds {
        let t0 = Instant::now();
        sink += kernel(a, b);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    black_box(sink);
    flops / best / 1e9
}

/// The build's enabled target features among those that matter for f64 throughput.
fn target_features() -> Vec<&'static str> {
    let mut f = Vec::new();
    macro_rules! check {
        ($($name:tt),*) => { $( if cfg!(target_feature = $name) { f.push($name); } )* };
    }
    check!(
        "sse2", "sse3", "ssse3", "sse4.1", "sse4.2", "avx", "avx2", "fma", "avx512f", "neon"
    );
    f
}

fn seconds_arg() -> f64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == "--seconds")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(0.5)
}

fn main() {
    let seconds = seconds_arg();
    let scalar = best_gflops(1, seconds, scalar_kernel);
    let simd = match SIMD_WIDTH {
        8 => best_gflops(8, seconds, simd_kernel::<8>),
        4 => best_gflops(4, seconds, simd_kernel::<4>),
        2 => best_gflops(2, seconds, simd_kernel::<2>),
        _ => scalar,
    };
    let features: Vec<String> = target_features()
        .iter()
        .map(|f| format!("\"{f}\""))
        .collect();
    println!(
        "{{\"target_features\": [{}], \"simd_width_f64\": {SIMD_WIDTH}, \"fused_fma\": {FUSED}, \
         \"chains\": {CHAINS}, \"scalar_gflops\": {scalar}, \"simd_gflops\": {simd}}}",
        features.join(", "),
    );
}
