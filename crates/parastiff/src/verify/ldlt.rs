//! The `L D Lᵀ` factorisation of a symmetric 6×6 (its lower triangle read), per
//! [`Lane`]: the positive-definiteness test of the verification (every pivot `dⱼ > 0`, the
//! test of a Cholesky factorisation without its square roots).

use crate::lane::Lane;

/// `K = L D Lᵀ` as `w[i][j] = L_ij · d_j` (`j < i`; the other entries are unused) and
/// `inv[j] = 1/d_j`: the quantities the elimination forms anyway, so that factorising costs
/// one division per column and no square root.
pub(crate) struct Ldlt<L> {
    /// `L_ij · d_j` for `j < i`.
    w: [[L; 6]; 6],
    /// `1/d_j`.
    inv: [L; 6],
}

/// The factorisation of `k` (by columns, `k[c][r] = K_rc`, the lower triangle read) and, per
/// lane, whether every pivot is `> 0` (`false` for any NaN entry of the lower triangle). The
/// factor is meaningful only in the lanes where the mask holds; it is left unfinished when no
/// lane holds.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
#[inline(always)]
pub(crate) fn factor<L: Lane>(k: &[[L; 6]; 6]) -> (Ldlt<L>, L::Mask) {
    let t = k[0][0].token();
    let (zero, one) = (L::splat(t, 0.0), L::splat(t, 1.0));
    let mut f = Ldlt {
        w: [[zero; 6]; 6],
        inv: [zero; 6],
    };
    let mut positive = one.gt(zero);
    // Every loop runs over all six indices and skips the ones outside the triangle: with
    // constant trip counts the compiler unrolls the nest completely and keeps the factor in
    // registers (triangular bounds `0..j` left it rolled, with the factor in memory).
    for j in 0..6 {
        let mut d = k[j][j];
        for p in 0..6 {
            if p < j {
                d -= f.w[j][p] * f.w[j][p] * f.inv[p];
            }
        }
        // `d > 0` is false for a NaN; a lane that failed goes on with meaningless numbers.
        positive = L::and(positive, d.gt(zero));
        if !L::any(positive) {
            return (f, positive);
        }
        f.inv[j] = one / d;
        for i in 0..6 {
            if i > j {
                let mut s = k[j][i];
                for p in 0..6 {
                    if p < j {
                        s -= f.w[i][p] * f.w[j][p] * f.inv[p];
                    }
                }
                f.w[i][j] = s;
            }
        }
    }
    (f, positive)
}
