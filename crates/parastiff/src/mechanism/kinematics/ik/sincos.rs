//! `sin x` and `cos x` together for the joint angles of the numerical IK.
//!
//! The IK evaluates `sin`/`cos` of every revolute joint at every iteration; the C library's
//! `sincos` is correctly rounded but several times the cost of the rest of a joint's
//! motion. Joint angles are moderate, so a short path serves `|x| <` [`FAST_RANGE`]:
//!
//! ```text
//! k = round(x · 2/π),   r = (x − k·c₁) − k·c₂ ∈ [−π/4, π/4]   (c₁ + c₂ = π/2, Cody–Waite)
//! sin r = r − r³/3! + … + r¹⁷/17!,   cos r = 1 − r²/2! + … + r¹⁶/16!   (Taylor)
//! (sin x, cos x) = (sin r, cos r) turned by the quadrant k mod 4
//! ```
//!
//! `c₁` has 33 significant bits, so `k·c₁` and `x − k·c₁` are exact; the first omitted
//! Taylor terms are below `0.79¹⁹/19! < 1e-19` and `0.79¹⁸/18! < 3e-18`. The result is
//! within `2⁻⁵²` (absolute) of the C library's (a test checks it); larger or non-finite
//! arguments go to the C library.

use std::f64::consts::FRAC_2_PI;

/// The arguments served by the short path (rad).
pub(crate) const FAST_RANGE: f64 = 1024.0;

/// `π/2` to 33 significant bits: `k·C1` is exact for `|k| < 2²⁰`.
const C1: f64 = 1.570_796_326_734_125_6;
/// `π/2 − C1`.
const C2: f64 = 6.077_100_506_506_192e-11;
/// `1.5·2⁵²`: adding it rounds a number below `2⁵¹` in magnitude to an integer, which
/// is then in the low bits of the sum.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// `(−1)ⁿ/(2n+1)!` for `n = 1..=8`.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362_880.0,
    -1.0 / 39_916_800.0,
    1.0 / 6_227_020_800.0,
    -1.0 / 1_307_674_368_000.0,
    1.0 / 355_687_428_096_000.0,
];
/// `(−1)ⁿ/(2n)!` for `n = 1..=8`.
const COS: [f64; 8] = [
    -1.0 / 2.0,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40_320.0,
    -1.0 / 3_628_800.0,
    1.0 / 479_001_600.0,
    -1.0 / 87_178_291_200.0,
    1.0 / 20_922_789_888_000.0,
];

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // NaN fails the comparison too and goes to the C library.
    if x.abs().partial_cmp(&FAST_RANGE) != Some(std::cmp::Ordering::Less) {
        return x.sin_cos();
    }
    let shifted = x * FRAC_2_PI + ROUNDER;
    let k = shifted - ROUNDER;
    let r = (x - k * C1) - k * C2;
    let z = r * r;
    let horner = |c: &[f64; 8]| c.iter().rev().fold(0.0, |acc, &ci| acc * z + ci);
    let s = r + r * z * horner(&SIN);
    let c = 1.0 + z * horner(&COS);
    match shifted.to_bits() & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest `|Δsin|`, `|Δcos|` against the C library over `xs`.
    fn worst(xs: impl Iterator<Item = f64>) -> f64 {
        xs.map(|x| {
            let ((s, c), (s0, c0)) = (sin_cos(x), x.sin_cos());
            (s - s0).abs().max((c - c0).abs())
        })
        .fold(0.0, f64::max)
    }

    #[test]
    fn agrees_with_the_c_library_to_one_unit_of_one() {
        let dense = (-2_000_000..=2_000_000).map(|i| i as f64 * 1e-5);
        let quadrants = (-700..=700).flat_map(|k| {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            [x, x.next_up(), x.next_down(), x + 1e-9, x - 1e-9]
        });
        let far = (0..=200_000).map(|i| FAST_RANGE * (i as f64 / 100_000.0 - 1.0));
        let tiny = (0..60).flat_map(|e| [2f64.powi(-e), -(2f64.powi(-e))]);
        let worst = worst(dense.chain(quadrants).chain(far).chain(tiny));
        assert!(worst <= f64::EPSILON, "{worst:e}");
    }

    #[test]
    fn exact_at_zero_and_beyond_the_range_like_the_c_library() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        for x in [FAST_RANGE * 1.5, 1e10, -3e7, f64::NAN, f64::INFINITY] {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!(
                s.to_bits() == s0.to_bits() && c.to_bits() == c0.to_bits(),
                "{x}"
            );
        }
    }
}
