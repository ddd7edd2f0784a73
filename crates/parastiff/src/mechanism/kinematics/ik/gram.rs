//! The Gram matrix `JᵀJ` of a leg's `N` joint twists: the Gauss–Newton normal equations
//! and a cheap regularity bound, both through its Cholesky factor. `N` is a constant, so
//! the kernels are fully unrolled on the stack.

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
