//! One step of iterative refinement with a compensated (double-double) residual.
//!
//! Near a folded leg the aggregated system `A` is ill-conditioned (its passive-joint rows
//! become nearly dependent), and a plain LU solve loses a few digits. Refinement with the
//! residual `R = B − A X` accumulated in twice the working precision (error-free `TwoSum`
//! and Dekker's `TwoProduct`) recovers them: after one correction `X + A⁻¹R` the result is
//! accurate to round-off whenever `cond(A) · ε ≪ 1`.

use faer::{Mat, MatRef};

use crate::error::Result;
use crate::method::Method;
use crate::numeric::compensated::two_sum;
use crate::numeric::memory::{self, Purpose};

/// `R = B − A X` (m×k) in double-double, with `A` given by its entries `(row, col, value)`;
/// its buffers are allocated fallibly, as `method`'s.
pub(crate) fn residual(
    entries: impl Iterator<Item = (usize, usize, f64)> + Clone,
    x: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    method: Method,
) -> Result<Mat<f64>> {
    let (m, k) = (b.nrows(), b.ncols());
    let purpose = Purpose {
        method,
        what: "the residual of the refinement",
    };
    let mut out = memory::copy(b, purpose)?;
    let mut lo = memory::filled(m, 0.0, purpose)?;
    let mut xj = memory::filled(x.nrows(), 0.0, purpose)?;
    for j in 0..k {
        // Column slices: the walk over the entries is the hot loop of the LU paths.
        for (v, i) in xj.iter_mut().zip(0..) {
            *v = x[(i, j)];
        }
        lo.fill(0.0);
        let hi = out.col_as_slice_mut(j);
        for (row, col, value) in entries.clone() {
            let (p, p_err) = two_product(-value, xj[col]);
            let (s, s_err) = two_sum(hi[row], p);
            hi[row] = s;
            lo[row] += s_err + p_err;
        }
        for (h, l) in hi.iter_mut().zip(&lo) {
            *h += l;
        }
    }
    Ok(out)
}

/// Dekker's error-free product: `a · b = p + e` exactly (barring overflow), with Veltkamp's
/// splitting instead of `fma`, which is a library call on baseline x86-64.
pub(crate) fn two_product(a: f64, b: f64) -> (f64, f64) {
    const SPLIT: f64 = 134_217_729.0; // 2²⁷ + 1
    let split = |v: f64| {
        let c = SPLIT * v;
        let hi = c - (c - v);
        (hi, v - hi)
    };
    let p = a * b;
    let ((ah, al), (bh, bl)) = (split(a), split(b));
    (p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_product_is_exact() {
        let (a, b) = (0.1f64, 3.0f64.sqrt());
        let (p, e) = two_product(a, b);
        assert_eq!(p, a * b);
        assert_eq!(e, a.mul_add(b, -p));
    }

    #[test]
    fn compensated_residual_sees_below_round_off() {
        // A = [1, 1e-17], x = [1, 1]: b − A x = −1e-17 exactly, lost by plain arithmetic.
        let entries = [(0usize, 0usize, 1.0), (0, 1, 1e-17)];
        let x = Mat::from_fn(2, 1, |_, _| 1.0);
        let b = Mat::from_fn(1, 1, |_, _| 1.0);
        let method = Method::Msa(crate::method::MsaSolver::Dense);
        let r = residual(entries.iter().copied(), x.as_ref(), b.as_ref(), method).unwrap();
        assert!((r[(0, 0)] + 1e-17).abs() < 1e-30);
    }
}
