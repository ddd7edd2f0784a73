//! [`super::check`] of one matrix in AVX2, its columns in registers: the sweep's maxima
//! from six rows in two registers per column and two 4×4 transposes (instead of 36 scalar
//! entries one at a time), the pivots of [`super::ldlt::factor`] with the rows 2..6 of a
//! column in one register (the same operations per entry), and the verdict as everywhere
//! ([`super::decide`]).

use std::arch::x86_64::__m256d;

use nalgebra::Matrix6;
use pulp::bytemuck::cast;
use pulp::x86::V3;

use super::{decide, finite_or_nan};
use crate::error::Result;
use crate::method::Method;

/// [`super::check`] where the CPU has AVX2 (`simd`): the same verdicts and errors.
pub(super) fn check(simd: V3, k: &Matrix6<f64>, error: f64, method: Method) -> Result<()> {
    pulp::Simd::vectorize(
        simd,
        Check {
            simd,
            k,
            error,
            method,
        },
    )
}

/// [`check`]'s arguments, for the AVX2 variant.
struct Check<'a> {
    simd: V3,
    k: &'a Matrix6<f64>,
    error: f64,
    method: Method,
}

impl pulp::WithSimd for Check<'_> {
    type Output = Result<()>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Result<()> {
        let (scale, asymmetry) = finite_or_nan(self.k, sweep(self.simd, &self.k.data.0));
        // `decide` and the closure are inlined here, so that they are compiled with the
        // dispatched CPU features (a closure left out of line would not be).
        decide(
            scale,
            asymmetry,
            || pivots_positive(self.simd, &self.k.data.0),
            self.error,
            self.method,
        )
    }
}

/// `(max |K|, max |K − Kᵀ|, a sum of the entries)` of `k` by columns (`k[c][r] = K_rc`).
///
/// Where every entry is finite the maxima are [`super::sweep`]'s (a maximum is exact in any
/// order, and `|K_rc − K_cr| = |K_cr − K_rc|`); where one is not the sum is not finite
/// either (the maxima are then meaningless, as there). The sum adds rows 2 and 3 twice: it
/// only tells finite entries, and the caller decides a sum that overflows entry by entry.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
#[inline(always)]
pub(super) fn sweep(simd: V3, k: &[[f64; 6]; 6]) -> (f64, f64, f64) {
    let avx = simd.avx;
    let zero = avx._mm256_setzero_pd();
    // Column `c` as rows 0..4 (`lo`) and rows 2..6 (`hi`).
    let (mut lo, mut hi) = ([zero; 6], [zero; 6]);
    for c in 0..6 {
        lo[c] = cast([k[c][0], k[c][1], k[c][2], k[c][3]]);
        hi[c] = cast([k[c][2], k[c][3], k[c][4], k[c][5]]);
    }
    let (mut scale, mut sum) = ([zero; 2], [zero; 2]);
    for c in 0..6 {
        scale[0] = avx._mm256_max_pd(scale[0], abs(simd, lo[c]));
        scale[1] = avx._mm256_max_pd(scale[1], abs(simd, hi[c]));
        sum[0] = avx._mm256_add_pd(sum[0], lo[c]);
        sum[1] = avx._mm256_add_pd(sum[1], hi[c]);
    }
    // Every pair `r > c` lies within rows and columns 0..4 (block `a`), within 2..6 (block
    // `b`), or has `r ∈ {4, 5}`, `c ∈ {0, 1}` (the corner).
    let a = transpose(simd, [lo[0], lo[1], lo[2], lo[3]]);
    let b = transpose(simd, [hi[2], hi[3], hi[4], hi[5]]);
    let mut asymmetry = [zero; 2];
    for i in 0..4 {
        asymmetry[0] = avx._mm256_max_pd(asymmetry[0], abs(simd, avx._mm256_sub_pd(lo[i], a[i])));
        let d = avx._mm256_sub_pd(hi[i + 2], b[i]);
        asymmetry[1] = avx._mm256_max_pd(asymmetry[1], abs(simd, d));
    }
    // (K₄₀, K₅₀, K₄₁, K₅₁) against (K₀₄, K₀₅, K₁₄, K₁₅).
    let below = avx._mm256_permute2f128_pd::<0x31>(hi[0], hi[1]);
    let right = avx._mm256_permute2f128_pd::<0x20>(lo[4], lo[5]);
    let right = simd.avx2._mm256_permute4x64_pd::<0b11_01_10_00>(right);
    let corner = abs(simd, avx._mm256_sub_pd(below, right));
    asymmetry[0] = avx._mm256_max_pd(asymmetry[0], corner);
    let scale = avx._mm256_max_pd(scale[0], scale[1]);
    let asymmetry = avx._mm256_max_pd(asymmetry[0], asymmetry[1]);
    let sum = avx._mm256_add_pd(sum[0], sum[1]);
    (
        max_of_lanes(simd, scale),
        max_of_lanes(simd, asymmetry),
        sum_of_lanes(simd, sum),
    )
}

/// Whether every pivot of [`super::ldlt::factor`] is `> 0`, with the same operations in
/// the same order per entry, hence the same pivots: column `j`'s rows 2..6 are updated in
/// one register, `s ← s − w_p · (w_jp · (1/d_p))` for `p < j`, where the scalar factor
/// updates them one at a time (`d_j` is lane `j − 2` of the same update, for `j ≥ 2`; the
/// lanes of rows `< j` are computed and ignored).
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
#[inline(always)]
fn pivots_positive(simd: V3, k: &[[f64; 6]; 6]) -> bool {
    let avx = simd.avx;
    // `w[p]` = (w_2p, w_3p, w_4p, w_5p), `w_ip = L_ip · d_p`; `inv[p]` = 1/d_p.
    let mut w = [avx._mm256_setzero_pd(); 6];
    let mut inv = [0.0; 6];
    // Columns 0 and 1, whose pivots lie above the register's rows.
    let d = k[0][0];
    if !is_positive(d) {
        return false;
    }
    inv[0] = 1.0 / d;
    w[0] = rows_2_to_6(&k[0]);
    let w10 = k[0][1];
    let d = k[1][1] - w10 * (w10 * inv[0]);
    if !is_positive(d) {
        return false;
    }
    inv[1] = 1.0 / d;
    w[1] = update(simd, rows_2_to_6(&k[1]), w[0], w10, inv[0]);
    for j in 2..6 {
        let mut s = rows_2_to_6(&k[j]);
        // Constant trip counts, as in the scalar factor.
        for p in 0..6 {
            if p < j {
                let wjp = cast::<__m256d, [f64; 4]>(w[p])[j - 2];
                s = update(simd, s, w[p], wjp, inv[p]);
            }
        }
        let d = cast::<__m256d, [f64; 4]>(s)[j - 2];
        if !is_positive(d) {
            return false;
        }
        inv[j] = 1.0 / d;
        w[j] = s;
    }
    true
}

/// `d > 0` (false for a NaN), the scalar factor's test of a pivot.
#[inline(always)]
fn is_positive(d: f64) -> bool {
    d > 0.0
}

/// Rows 2..6 of a column.
#[inline(always)]
fn rows_2_to_6(c: &[f64; 6]) -> __m256d {
    cast([c[2], c[3], c[4], c[5]])
}

/// `s − w · (wjp · inv)` per lane (the scalar factor's association: `L_jp = w_jp / d_p`
/// first).
#[inline(always)]
fn update(simd: V3, s: __m256d, w: __m256d, wjp: f64, inv: f64) -> __m256d {
    let avx = simd.avx;
    let l = avx._mm256_set1_pd(wjp * inv);
    avx._mm256_sub_pd(s, avx._mm256_mul_pd(w, l))
}

/// `|v|` per lane (the sign bits cleared).
#[inline(always)]
fn abs(simd: V3, v: __m256d) -> __m256d {
    simd.avx._mm256_andnot_pd(simd.avx._mm256_set1_pd(-0.0), v)
}

/// The rows of the 4×4 block whose columns are `c` (also used by `vjm::sets` to write the
/// sums of four sets).
#[inline(always)]
pub(crate) fn transpose(simd: V3, c: [__m256d; 4]) -> [__m256d; 4] {
    let avx = simd.avx;
    let (t0, t1) = (
        avx._mm256_unpacklo_pd(c[0], c[1]),
        avx._mm256_unpackhi_pd(c[0], c[1]),
    );
    let (t2, t3) = (
        avx._mm256_unpacklo_pd(c[2], c[3]),
        avx._mm256_unpackhi_pd(c[2], c[3]),
    );
    [
        avx._mm256_permute2f128_pd::<0x20>(t0, t2),
        avx._mm256_permute2f128_pd::<0x20>(t1, t3),
        avx._mm256_permute2f128_pd::<0x31>(t0, t2),
        avx._mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// The largest of the four lanes of `v` (`maxpd`: exact, a NaN may be dropped).
#[inline(always)]
fn max_of_lanes(simd: V3, v: __m256d) -> f64 {
    let sse2 = simd.sse2;
    let avx = simd.avx;
    let half = sse2._mm_max_pd(
        avx._mm256_castpd256_pd128(v),
        avx._mm256_extractf128_pd::<1>(v),
    );
    sse2._mm_cvtsd_f64(sse2._mm_max_pd(half, sse2._mm_unpackhi_pd(half, half)))
}

/// The sum of the four lanes of `v`.
#[inline(always)]
fn sum_of_lanes(simd: V3, v: __m256d) -> f64 {
    let sse2 = simd.sse2;
    let avx = simd.avx;
    let half = sse2._mm_add_pd(
        avx._mm256_castpd256_pd128(v),
        avx._mm256_extractf128_pd::<1>(v),
    );
    sse2._mm_cvtsd_f64(sse2._mm_add_pd(half, sse2._mm_unpackhi_pd(half, half)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::verify::tests::matrix;
    use crate::stiffness::verify::{check as any_check, positive_definite, scale_and_asymmetry};

    /// The AVX2 sweep and check against the scalar ones (the reference kept in
    /// `super::scale_and_asymmetry` and `super::decide`), on symmetric, asymmetric, NaN,
    /// infinite and overflowing matrices.
    #[test]
    fn columns_give_the_scalar_sweep_and_verdict() {
        let Some(simd) = V3::try_new() else {
            return;
        };
        let mut kinds = [0usize; 3];
        for seed in 0..4000u64 {
            let a = matrix(seed);
            let mut k = a * a.transpose() * 1e6 + Matrix6::identity() * ((seed % 5) as f64 - 2.0);
            let (r, c) = ((seed / 9 % 6) as usize, (seed / 54 % 6) as usize);
            match seed % 9 {
                0 => k[(r, c)] += 1e-3 * k.amax(),
                1 => k[(r, c)] += 1e-10 * k.amax(),
                2 => k[(r, c)] = f64::NAN,
                3 => k[(r, c)] = f64::NEG_INFINITY,
                4 => k = Matrix6::from_element(f64::MAX),
                5 => k = -k,
                6 => k[(r, c)] = -k[(c, r)],
                _ => {}
            }
            let scalar = scale_and_asymmetry(&k);
            let columns = finite_or_nan(&k, sweep(simd, &k.data.0));
            assert_eq!(format!("{scalar:?}"), format!("{columns:?}"), "seed {seed}");
            for (error, method) in [(0.0, Method::Vjm), (1e-3, Method::VjmFiniteDifference)] {
                let reference = decide(scalar.0, scalar.1, || positive_definite(&k), error, method);
                let verdict = check(simd, &k, error, method);
                assert_eq!(verdict, reference, "seed {seed}");
                // The dispatcher then tells an unheld platform's semi-definite `K` apart.
                let classified = reference
                    .clone()
                    .map_err(|e| crate::stiffness::verify::held::classify(e, &k));
                assert_eq!(any_check(&k, error, method), classified, "seed {seed}");
                kinds[match verdict {
                    Ok(()) => 0,
                    Err(crate::Error::SingularSystem { .. }) => 1,
                    Err(_) => 2,
                }] += 1;
            }
        }
        assert!(kinds.iter().all(|&n| n > 500), "{kinds:?}");
    }

    /// The pivots in registers against the scalar factor's, on matrices at every distance
    /// from the boundary of definiteness: shifted by their smallest eigenvalue and a tiny
    /// relative amount, the rounding decides, and both must round alike.
    #[test]
    fn columns_give_the_scalar_pivots_at_the_boundary() {
        let Some(simd) = V3::try_new() else {
            return;
        };
        let mut definite = 0;
        for seed in 0..6000u64 {
            let a = matrix(seed);
            let k = a * a.transpose();
            let lowest = k.symmetric_eigenvalues().min();
            let nudge = [0.0, 1e-16, -1e-16, 1e-13, -1e-13, 1e-3][seed as usize % 6];
            let k = k - Matrix6::identity() * (lowest * (1.0 - nudge));
            let reference = positive_definite(&k);
            assert_eq!(pivots_positive(simd, &k.data.0), reference, "seed {seed}");
            definite += reference as usize;
        }
        assert!(definite > 1000 && definite < 5000, "{definite}");
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -1.0] {
            for (r, c) in [(0, 0), (1, 0), (1, 1), (5, 2), (5, 5), (3, 4)] {
                let mut k = Matrix6::identity() * 4.0;
                k[(r, c)] = bad;
                let reference = positive_definite(&k);
                assert_eq!(
                    pivots_positive(simd, &k.data.0),
                    reference,
                    "{bad} at {r},{c}"
                );
            }
        }
    }
}
