//! The `L D Lᵀ` factorisation of a symmetric 6×6 (its lower triangle read), per
//! [`Lane`]: the positive-definiteness test of the verification (every pivot `dⱼ > 0`, the
//! test of a Cholesky factorisation without its square roots) and the solve `K t = w` of
//! [`crate::evaluation::analysis::deflection`], one implementation for both. Allocation- and
//! copy-free: the factor lives on the stack, read where the matrix lies.

use crate::numeric::lane::Lane;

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
    // Each update is `w_ip · L_jp` with `L_jp = w_jp / d_p` formed first: a product of the
    // size of `K`'s entries. `(w_ip · w_jp) / d_p` squared them first, which underflowed to 0
    // for entries below ~1e-162 (a tiny indefinite `K` then passed the test, and a definite
    // one was solved 3% off) and overflowed above ~1e154 (a definite `K` refused).
    // Every loop runs over all six indices and skips the ones outside the triangle: with
    // constant trip counts the compiler unrolls the nest completely and keeps the factor in
    // registers (triangular bounds `0..j` left it rolled, with the factor in memory).
    for j in 0..6 {
        let mut d = k[j][j];
        for p in 0..6 {
            if p < j {
                d -= f.w[j][p] * (f.w[j][p] * f.inv[p]);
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
                        s -= f.w[i][p] * (f.w[j][p] * f.inv[p]);
                    }
                }
                f.w[i][j] = s;
            }
        }
    }
    (f, positive)
}

impl<L: Lane> Ldlt<L> {
    /// `x` solving `L D Lᵀ x = b`: `L y = b` forward (with `z = D⁻¹ y` formed on the way,
    /// since `L_ip y_p = w_ip z_p`), then `Lᵀ x = z` backward (`L_pi = w_pi / d_i`).
    #[allow(clippy::needless_range_loop)] // index form of a small dense kernel
    #[inline(always)]
    pub(crate) fn solve(&self, b: [L; 6]) -> [L; 6] {
        // Constant trip counts, as in [`factor`].
        let mut z = b;
        for i in 0..6 {
            for p in 0..6 {
                if p < i {
                    z[i] -= self.w[i][p] * z[p];
                }
            }
            z[i] = z[i] * self.inv[i];
        }
        let mut x = z;
        for i in (0..5).rev() {
            let mut s = self.w[i + 1][i] * x[i + 1];
            for p in 0..6 {
                if p > i + 1 {
                    s += self.w[p][i] * x[p];
                }
            }
            x[i] = z[i] - s * self.inv[i];
        }
        x
    }
}

impl<L: Lane> Ldlt<L> {
    /// The condition bound `κ̄ = 6 Σᵢ Kᵢᵢ (K⁻¹)ᵢᵢ` of the factorised `K` (whose diagonal is
    /// `diagonal`), an upper bound on the 2-norm condition number of the equilibrated
    /// `D K D` (`D = diag(Kᵢᵢ)^{-1/2}`, unit diagonal), within a factor 36 of it
    /// ([`super::held`]). `(K⁻¹)ᵢᵢ = Σ_{j ≥ i} (L⁻¹)ⱼᵢ² / dⱼ` from the columns of `L⁻¹`
    /// (about 90 operations; no solve). Invariant to the power-of-two scaling of the
    /// factorised matrix (`(σK)ᵢᵢ ((σK)⁻¹)ᵢᵢ = Kᵢᵢ (K⁻¹)ᵢᵢ`, exactly).
    #[allow(clippy::needless_range_loop)] // index form of a small dense kernel
    #[inline(always)]
    pub(crate) fn condition_bound(&self, diagonal: [L; 6]) -> L {
        let t = diagonal[0].token();
        let zero = L::splat(t, 0.0);
        let mut total = zero;
        for i in 0..6 {
            // Column `i` of `L⁻¹`: `x_i = 1`, `x_j = −Σ_{i ≤ p < j} L_jp x_p` for `j > i`.
            let mut x = [zero; 6];
            x[i] = L::splat(t, 1.0);
            let mut c = self.inv[i];
            for j in 0..6 {
                if j > i {
                    let mut s = zero;
                    for p in 0..6 {
                        if p >= i && p < j {
                            s += self.w[j][p] * (self.inv[p] * x[p]);
                        }
                    }
                    x[j] = -s;
                    c += x[j] * x[j] * self.inv[j];
                }
            }
            total += diagonal[i] * c;
        }
        L::splat(t, 6.0) * total
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix6, Vector6};

    use super::*;
    use crate::numeric::test_rng::Lcg;

    /// A random symmetric positive definite `Q diag(λ) Qᵀ` with eigenvalues spread
    /// log-uniformly over `[1, condition]` times a random scale, `Q` orthogonal.
    fn spd(rng: &mut Lcg, condition: f64) -> Matrix6<f64> {
        let a = Matrix6::from_fn(|_, _| rng.next_signed());
        let q = a.qr().q();
        let scale = 10f64.powf(12.0 * rng.next_signed());
        let l = Vector6::from_fn(|_, _| scale * condition.powf(0.5 + 0.5 * rng.next_signed()));
        let k = q * Matrix6::from_diagonal(&l) * q.transpose();
        0.5 * (k + k.transpose())
    }

    /// The solve is backward stable: `‖K x − b‖ ≤ c ε ‖K‖ ‖x‖` on random SPD matrices of
    /// condition 1 to 1e14 and random scale, and it agrees with nalgebra's LU solve to
    /// within the condition number.
    #[test]
    fn solve_has_a_residual_at_machine_precision_and_agrees_with_lu() {
        let mut rng = Lcg(7);
        let mut worst = 0.0f64;
        for n in 0..3000 {
            let condition = 10f64.powi(n % 15);
            let k = spd(&mut rng, condition);
            let b =
                Vector6::from_fn(|_, _| rng.next_signed() * 10f64.powf(6.0 * rng.next_signed()));
            let (f, positive) = factor::<f64>(&k.data.0);
            if !positive {
                // Rounding may make the factorisation of the worst conditioned ones fail.
                assert!(condition > 1e12, "{n}: condition {condition:e} refused");
                continue;
            }
            let x = Vector6::from(f.solve(b.data.0[0]));
            let residual = (k * x - b).norm() / (k.norm() * x.norm());
            worst = worst.max(residual);
            assert!(residual < 1e-15, "{n}: residual {residual:e}");
            let reference = k.lu().solve(&b).unwrap();
            let relative = (x - reference).norm() / reference.norm();
            assert!(relative < 1e-14 * condition, "{n}: {relative:e}");
        }
        assert!(worst > 1e-18, "{worst:e}");
    }

    #[test]
    fn solve_is_exact_on_a_closed_form_system() {
        // K = L D Lᵀ with L unit lower bidiagonal (ones below the diagonal) and D = 2, 4, 8 …:
        // every intermediate is a small integer or dyadic, so the solve is exact.
        let mut l = Matrix6::identity();
        for i in 1..6 {
            l[(i, i - 1)] = 1.0;
        }
        let d = Matrix6::from_diagonal(&Vector6::new(2.0, 4.0, 8.0, 16.0, 32.0, 64.0));
        let k = l * d * l.transpose();
        let x = Vector6::new(1.0, -2.0, 0.5, 3.0, -0.25, 1.5);
        let (f, positive) = factor::<f64>(&(k.data.0));
        assert!(positive);
        assert_eq!(Vector6::from(f.solve((k * x).data.0[0])), x);
    }
}
