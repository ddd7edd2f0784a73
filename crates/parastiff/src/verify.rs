//! The verification of every returned stiffness: never a silent wrong number.
//!
//! [`crate::analysis::stiffness_of_legs`] (hence every method, solver and map) passes its
//! result through [`stiffness`] before returning it. A stiffness `K` is returned only if
//!
//! 1. every entry is finite;
//! 2. it is symmetric: `max |K − Kᵀ| ≤ SYMMETRY_BOUND · max |K|`;
//! 3. it is positive definite (a Cholesky factorisation succeeds), as the stiffness of a
//!    mechanism at a regular pose must be;
//! 4. its a-posteriori error estimate is at most [`ACCURACY_BOUND`] · `max |K|`
//!    ([`FINITE_DIFFERENCE_BOUND`] for finite-difference VJM). The LU paths of MSA are
//!    measured against the chain condensation of the same legs (see [`crate::msa`]),
//!    finite-difference VJM against analytic VJM; analytic VJM and the chain path sum
//!    well-conditioned 6×6 compliances and carry no estimate (0).
//!
//! Otherwise a typed error says which check failed, with the numbers:
//! [`Error::SingularSystem`] for 1 and 3, [`Error::IllConditioned`] for 2 and 4. The checks
//! cost a 6×6 Cholesky and a symmetry sweep (well under the ~1.8 µs of a VJM pose); the
//! error bound itself is computed by the solver that knows its system.

use nalgebra::Matrix6;

use crate::analysis::Method;
use crate::error::{Error, Result};

/// The largest accepted relative a-posteriori error bound of a returned stiffness,
/// `max |δK| / max |K|`. VJM and the chain condensation agree to ~1e-13 wherever the
/// kinematics accepts a pose; 1e-11 is the agreement the project promises between methods.
pub const ACCURACY_BOUND: f64 = 1e-11;

/// The accuracy bound of [`Method::VjmFiniteDifference`], whose central differences with
/// step 1e-6 carry a truncation and rounding error of ~1e-8 relative: its distance to the
/// analytic VJM must stay below 1e-6.
pub const FINITE_DIFFERENCE_BOUND: f64 = 1e-6;

/// The accuracy bound that applies to `method`.
pub fn bound(method: Method) -> f64 {
    match method {
        Method::VjmFiniteDifference => FINITE_DIFFERENCE_BOUND,
        _ => ACCURACY_BOUND,
    }
}

/// The largest accepted relative asymmetry `max |K − Kᵀ| / max |K|`: the same as the
/// accuracy bound, since an asymmetry is a lower bound on the error of a symmetric result.
pub const SYMMETRY_BOUND: f64 = ACCURACY_BOUND;

/// Verifies a mechanism's stiffness `k` whose absolute error (largest entry) is bounded by
/// `error` (0 when the method has no estimate), and returns it unchanged.
///
/// # Example
/// ```
/// use nalgebra::Matrix6;
/// use parastiff::{Error, Method, MsaSolver, verify};
/// let k = Matrix6::from_diagonal_element(1e6);
/// assert_eq!(verify::stiffness(k, 1e-8, Method::Vjm), Ok(k));
/// // An error bound of 1e-4 relative is refused, with the numbers.
/// let dense = Method::Msa(MsaSolver::Dense);
/// let Err(Error::IllConditioned { estimate, .. }) = verify::stiffness(k, 100.0, dense) else {
///     panic!()
/// };
/// assert!((estimate - 1e-4).abs() < 1e-18);
/// // Indefinite: refused.
/// assert!(verify::stiffness(-k, 0.0, Method::Vjm).is_err());
/// ```
pub fn stiffness(k: Matrix6<f64>, error: f64, method: Method) -> Result<Matrix6<f64>> {
    let (name, bound) = (method.name(), bound(method));
    let (scale, asymmetry) = scale_and_asymmetry(&k);
    if !scale.is_finite() {
        return Err(Error::SingularSystem {
            method: name,
            detail: "non-finite stiffness",
        });
    }
    if asymmetry > SYMMETRY_BOUND * scale {
        return Err(Error::IllConditioned {
            method: name,
            estimate: asymmetry / scale,
            bound: SYMMETRY_BOUND,
        });
    }
    accuracy(scale, error, name, bound)?;
    if k.cholesky().is_none() {
        return Err(Error::SingularSystem {
            method: name,
            detail: "stiffness matrix is not positive definite",
        });
    }
    Ok(k)
}

/// `max |K|` (NaN or ∞ if an entry is not finite) and `max |K − Kᵀ|`, in one pass over
/// the entries (the generic matrix expressions cost several times the Cholesky).
fn scale_and_asymmetry(k: &Matrix6<f64>) -> (f64, f64) {
    let (mut scale, mut asymmetry) = (0.0f64, 0.0f64);
    let mut sum = 0.0;
    for c in 0..6 {
        for r in 0..6 {
            let v = k[(r, c)];
            sum += v;
            scale = scale.max(v.abs());
            if r > c {
                asymmetry = asymmetry.max((v - k[(c, r)]).abs());
            }
        }
    }
    // A NaN or ∞ entry makes the sum non-finite; `max` would skip a NaN. A sum that
    // overflows with finite entries is decided entry by entry.
    if !sum.is_finite() && !k.iter().all(|v| v.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    (scale, asymmetry)
}

/// Checks an absolute error estimate `error` against `bound` relative to `scale` (the
/// largest entry of the result).
pub fn accuracy(scale: f64, error: f64, method: &'static str, bound: f64) -> Result<()> {
    let estimate = error / scale;
    if estimate.is_nan() || estimate > bound {
        return Err(Error::IllConditioned {
            method,
            estimate,
            bound,
        });
    }
    Ok(())
}
