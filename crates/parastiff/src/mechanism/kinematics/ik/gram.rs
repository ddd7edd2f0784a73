//! The Gram matrix `JᵀJ` of a leg's `N` joint twists: the Gauss–Newton normal equations
//! and a cheap regularity bound, both through its Cholesky factor; and the sign of the
//! cross-Gram determinant `det(J₀ᵀJ)`, the IK's branch test. `N` is a constant, so the
//! kernels are fully unrolled on the stack.

use nalgebra::Vector6;

/// Relative damping of the Gauss–Newton normal equations (keeps them positive definite for
/// rank-deficient chains without changing a regular step measurably).
const DAMPING: f64 = 1e-14;

/// `u · v`, written out (nalgebra's generic `dot` does not unroll here).
#[inline]
fn dot6(u: &Vector6<f64>, v: &Vector6<f64>) -> f64 {
    let (u, v) = (&u.data.0[0], &v.data.0[0]);
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2] + u[3] * v[3] + u[4] * v[4] + u[5] * v[5]
}

/// The lower triangle of `JᵀJ` (entries above the diagonal unused). Inlined, so that the
/// zeros above the diagonal, never read, are not stored (out of line it was a `memset`).
#[inline(always)]
fn gram<const N: usize>(jac: &[Vector6<f64>; N]) -> [[f64; N]; N] {
    let mut a = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..=i {
            a[i][j] = dot6(&jac[i], &jac[j]);
        }
    }
    a
}

/// The Cholesky factor `L` of the damped normal matrix `JᵀJ + λ(μ + DAMPING)·I` at some
/// `J`, `λ = max diag(JᵀJ)`, `μ` an extra Levenberg–Marquardt damping.
#[derive(Debug, Clone, Copy)]
pub(super) struct Factor<const N: usize> {
    l: [[f64; N]; N],
}

impl<const N: usize> Factor<N> {
    /// The factor at `jac`; `None` when the damped matrix is not numerically positive
    /// definite.
    pub fn new(jac: &[Vector6<f64>; N], mu: f64) -> Option<Self> {
        let mut a = gram(jac);
        let scale = (0..N).map(|i| a[i][i]).fold(0.0, f64::max);
        let lambda = scale.max(f64::MIN_POSITIVE) * (mu + DAMPING);
        for (i, row) in a.iter_mut().enumerate() {
            row[i] += lambda;
        }
        cholesky_factor(&mut a).then_some(Factor { l: a })
    }

    /// `Δq = (L Lᵀ)⁻¹ Jᵀe` for the columns `jac` of the factor (a Gauss–Newton step).
    pub fn step(&self, jac: &[Vector6<f64>; N], e: &Vector6<f64>) -> [f64; N] {
        let mut b = [0.0; N];
        for (bi, col) in b.iter_mut().zip(jac) {
            *bi = dot6(col, e);
        }
        cholesky_substitute(&self.l, &mut b);
        b
    }
}

/// The (damped) Gauss–Newton step: `Δq` with `(JᵀJ + λ(μ + DAMPING)·I) Δq = Jᵀe`
/// ([`Factor`]); `None` when the damped matrix is not numerically positive definite.
pub(super) fn step<const N: usize>(
    jac: &[Vector6<f64>; N],
    e: &Vector6<f64>,
    mu: f64,
) -> Option<[f64; N]> {
    Factor::new(jac, mu).map(|f| f.step(jac, e))
}

/// `A = L Lᵀ` in place (lower triangle); `false` if `A` is not positive definite.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
fn cholesky_factor<const N: usize>(a: &mut [[f64; N]; N]) -> bool {
    for j in 0..N {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    true
}

/// `b ← (L Lᵀ)⁻¹ b` with the factor of [`cholesky_factor`].
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
fn cholesky_substitute<const N: usize>(l: &[[f64; N]; N], b: &mut [f64; N]) {
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// A cheap sufficient test of `σ_min/σ_max > tolerance` for `1 ≤ N ≤ 6` columns. For the
/// Gram matrix `G = JᵀJ = L Lᵀ` (Cholesky), `λ_max(G) ≤ tr G` and
/// `1/λ_min(G) = λ_max(G⁻¹) ≤ tr G⁻¹ = ‖L⁻¹‖_F²`, so
/// `1/(tr G · ‖L⁻¹‖_F²) > 4·tolerance²` proves regularity without an eigen-decomposition
/// (`false` means "compute the measure", not "singular"). `L⁻¹` is one triangular
/// inversion (`N³/6` products), cheaper than the `N` full solves `‖G⁻¹‖_F` needs; the bound
/// is weaker by at most `N` on `σ²`, which only sends poses within a few tolerances of the
/// singularity to the exact measure.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
pub(super) fn clearly_regular<const N: usize>(cols: &[Vector6<f64>; N], tolerance: f64) -> bool {
    if N == 0 || N > 6 {
        return false;
    }
    let mut l = gram(cols);
    let trace: f64 = (0..N).map(|i| l[i][i]).sum();
    if !cholesky_factor(&mut l) {
        return false;
    }
    // ‖L⁻¹‖_F² column by column: L x = e_k has x_i = 0 for i < k.
    let mut inverse_sq = 0.0;
    let mut x = [0.0; N];
    for k in 0..N {
        for i in k..N {
            let mut s = if i == k { 1.0 } else { 0.0 };
            for m in k..i {
                s -= l[i][m] * x[m];
            }
            x[i] = s / l[i][i];
            inverse_sq += x[i] * x[i];
        }
    }
    let bound_sq = 1.0 / (trace * inverse_sq);
    bound_sq.is_finite() && bound_sq > 4.0 * tolerance * tolerance
}

/// Whether `det(J₀ᵀ J) > 0` for the `N ≤ 6` columns `from` of `J₀` and `to` of `J`: `J` has
/// the orientation of `J₀` on its column space (the IK's branch test, see the module
/// documentation of [`ik`](super)). With `J₀ = Q R` (thin QR), `det(J₀ᵀJ) = det R ·
/// det(QᵀJ)`, so this is `sign det(QᵀJ) = sign det(QᵀJ₀)` without forming `Q`; for six
/// columns it is `sign det J = sign det J₀`. Gaussian elimination with partial pivoting of
/// the `N×N` product; `false` when a pivot is zero or not finite (no orientation).
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
pub(super) fn same_orientation<const N: usize>(
    from: &[Vector6<f64>; N],
    to: &[Vector6<f64>; N],
) -> bool {
    let mut m = [[0.0; N]; N];
    for i in 0..N {
        for j in 0..N {
            m[i][j] = dot6(&from[i], &to[j]);
        }
    }
    let mut positive = true;
    for k in 0..N {
        let mut p = k;
        for i in k + 1..N {
            if m[i][k].abs() > m[p][k].abs() {
                p = i;
            }
        }
        let pivot = m[p][k];
        // Zero, NaN or infinite (whose elimination would give NaN).
        if !(pivot.abs() > 0.0 && pivot.is_finite()) {
            return false;
        }
        if p != k {
            m.swap(p, k);
            positive = !positive;
        }
        if pivot < 0.0 {
            positive = !positive;
        }
        for i in k + 1..N {
            let f = m[i][k] / pivot;
            for j in k + 1..N {
                m[i][j] -= f * m[k][j];
            }
        }
    }
    positive
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, Vector6};

    use super::same_orientation;
    use crate::numeric::test_rng::Lcg;

    /// `same_orientation` against nalgebra's determinant of `J₀ᵀJ`, for random `J₀` and
    /// perturbed, reflected or rank-deficient `J`.
    fn check<const N: usize>(rng: &mut Lcg) {
        let column = |rng: &mut Lcg| Vector6::from_fn(|_, _| rng.next_signed());
        for trial in 0..200 {
            let from: [Vector6<f64>; N] = std::array::from_fn(|_| column(rng));
            let mut to: [Vector6<f64>; N] =
                std::array::from_fn(|k| from[k] + column(rng) * (0.1 * f64::from(trial % 7)));
            if N > 0 && trial % 5 == 1 {
                to[0] = -to[0];
            }
            if N > 1 && trial % 11 == 3 {
                to[1] = Vector6::zeros();
            }
            let det = DMatrix::from_fn(N, N, |i, j| from[i].dot(&to[j])).determinant();
            if det.abs() > 1e-9 {
                assert_eq!(same_orientation(&from, &to), det > 0.0, "{det:e}");
            }
            if N > 1 && trial % 11 == 3 {
                assert!(
                    !same_orientation(&from, &to),
                    "a zero column has no orientation"
                );
            }
        }
    }

    #[test]
    fn the_orientation_is_the_sign_of_the_cross_gram_determinant() {
        let mut rng = Lcg(5);
        check::<1>(&mut rng);
        check::<2>(&mut rng);
        check::<3>(&mut rng);
        check::<4>(&mut rng);
        check::<5>(&mut rng);
        check::<6>(&mut rng);
        assert!(same_orientation::<0>(&[], &[]));
        let j = [Vector6::repeat(f64::NAN)];
        assert!(!same_orientation(&j, &j));
    }
}
