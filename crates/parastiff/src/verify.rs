//! The verification of every returned stiffness: never a silent wrong number.
//!
//! [`crate::analysis::stiffness_of_legs`] (hence every method, solver and map) passes its
//! result through [`stiffness`] before returning it. A stiffness `K` is returned only if
//!
//! 1. every entry is finite;
//! 2. it is symmetric: `max |K − Kᵀ| ≤ SYMMETRY_BOUND · max |K|`;
//! 3. it is positive definite (a Cholesky factorisation succeeds), as the stiffness of a
//!    mechanism at a regular pose must be;
//! 4. the solve's a-posteriori error bound (for the LU paths of MSA, see [`crate::msa`]) is
//!    at most [`ACCURACY_BOUND`] · `max |K|`.
//!
//! Otherwise a typed error says which check failed, with the numbers:
//! [`Error::SingularSystem`] for 1 and 3, [`Error::IllConditioned`] for 2 and 4. The checks
//! cost a 6×6 Cholesky and a symmetry sweep (well under the ~1.8 µs of a VJM pose); the
//! error bound itself is computed by the solver that knows its system.

use nalgebra::Matrix6;

use crate::error::{Error, Result};

/// The largest accepted relative a-posteriori error bound of a returned stiffness,
/// `max |δK| / max |K|`. VJM and the chain condensation agree to ~1e-13 wherever the
/// kinematics accepts a pose; 1e-11 is the agreement the project promises between methods.
pub const ACCURACY_BOUND: f64 = 1e-11;

/// The largest accepted relative asymmetry `max |K − Kᵀ| / max |K|`: the same as the
/// accuracy bound, since an asymmetry is a lower bound on the error of a symmetric result.
pub const SYMMETRY_BOUND: f64 = ACCURACY_BOUND;

/// Verifies a mechanism's stiffness `k` whose absolute error (largest entry) is bounded by
/// `error` (0 when the method has no estimate), and returns it unchanged.
///
/// # Example
/// ```
/// use nalgebra::Matrix6;
/// use parastiff::{Error, verify};
/// let k = Matrix6::from_diagonal_element(1e6);
/// assert_eq!(verify::stiffness(k, 1e-8, "vjm"), Ok(k));
/// // An error bound of 1e-4 relative is refused, with the numbers.
/// let Err(Error::IllConditioned { estimate, .. }) = verify::stiffness(k, 100.0, "msa-dense") else {
///     panic!()
/// };
/// assert!((estimate - 1e-4).abs() < 1e-18);
/// // Indefinite: refused.
/// assert!(verify::stiffness(-k, 0.0, "vjm").is_err());
/// ```
pub fn stiffness(k: Matrix6<f64>, error: f64, method: &'static str) -> Result<Matrix6<f64>> {
    if !k.iter().all(|v| v.is_finite()) {
        return Err(Error::SingularSystem {
            method,
            detail: "non-finite stiffness",
        });
    }
    let scale = k.amax();
    let asymmetry = (k - k.transpose()).amax();
    if asymmetry > SYMMETRY_BOUND * scale {
        return Err(Error::IllConditioned {
            method,
            estimate: asymmetry / scale,
            bound: SYMMETRY_BOUND,
        });
    }
    accuracy(scale, error, method)?;
    if k.cholesky().is_none() {
        return Err(Error::SingularSystem {
            method,
            detail: "stiffness matrix is not positive definite",
        });
    }
    Ok(k)
}

/// Checks an error bound `error` against [`ACCURACY_BOUND`] relative to `scale` (the largest
/// entry of the result).
pub fn accuracy(scale: f64, error: f64, method: &'static str) -> Result<()> {
    let estimate = error / scale;
    if estimate.is_nan() || estimate > ACCURACY_BOUND {
        return Err(Error::IllConditioned {
            method,
            estimate,
            bound: ACCURACY_BOUND,
        });
    }
    Ok(())
}
