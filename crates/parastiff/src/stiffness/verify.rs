//! The verification of every returned stiffness: never a silent wrong number.
//!
//! [`crate::evaluation::analysis::stiffness_of_legs`] (hence every method, solver and map) passes
//! its result through [`stiffness`] before returning it. A stiffness `K` is returned only if
//!
//! 1. every entry is finite;
//! 2. it is symmetric: `max |K − Kᵀ| ≤ SYMMETRY_BOUND · max |K|`;
//! 3. it is positive definite (every pivot of its `L D Lᵀ` factorisation is positive, the
//!    test of a Cholesky factorisation), as the stiffness of a
//!    mechanism at a regular pose must be;
//! 4. its a-posteriori error estimate is at most [`ACCURACY_BOUND`] · `max |K|`
//!    ([`FINITE_DIFFERENCE_BOUND`] for finite-difference VJM). The LU paths of MSA are
//!    measured against the chain condensation of the same legs (see [`crate::stiffness::msa`]),
//!    finite-difference VJM against analytic VJM; analytic VJM and the chain path sum
//!    well-conditioned 6×6 compliances and carry no estimate (0).
//!
//! Otherwise a typed error says which check failed, with the numbers:
//! [`Error::SingularSystem`] for 1 and 3, [`Error::IllConditioned`] for 2 and 4. The checks
//! cost a 6×6 `L D Lᵀ` and a symmetry sweep (about a twentieth of a one-pose VJM, in AVX2); the
//! error bound itself is computed by the solver that knows its system.

use nalgebra::Matrix6;

use crate::error::{Error, Result};
use crate::method::Method;
use crate::numeric::lane::Lane;
use crate::numeric::larger::larger_lanes;

#[cfg(target_arch = "x86_64")]
pub(crate) mod columns;
pub mod held;
#[cfg(target_arch = "x86_64")]
mod lanes;
pub(crate) mod ldlt;
#[cfg(target_arch = "x86_64")]
pub(crate) use lanes::stiffnesses_solving;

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
    check(&k, error, method)?;
    Ok(k)
}

/// [`stiffness`]'s checks of `k` in place: a `K` that fails them becomes its error (a batch
/// row's stiffness is verified where it is stored, not copied out and back).
pub(crate) fn stiffness_in_place(k: &mut Result<Matrix6<f64>>, error: f64, method: Method) {
    if let Some(e) = k.as_ref().ok().and_then(|k| check(k, error, method).err()) {
        *k = Err(e);
    }
}

/// [`stiffness_in_place`] of every entry, one at a time on this target; no twist is solved
/// here (`solves` is left as it is).
#[cfg(not(target_arch = "x86_64"))]
pub(crate) fn stiffnesses_solving(
    ks: &mut [Result<Matrix6<f64>>],
    error: f64,
    method: Method,
    _solves: Option<&mut Solves<'_>>,
) {
    for k in ks {
        stiffness_in_place(k, error, method);
    }
}

/// Wrenches to solve `K t = w` for with the `L D Lᵀ` factor that the verification of each
/// row's `K` forms anyway (so that a deflection map factorises `K` once, not twice).
pub(crate) struct Solves<'a> {
    /// One wrench `[f, m]` for every row (length 1), or one per row.
    pub(crate) wrenches: &'a [[f64; 6]],
    /// Row `i`'s `t`, solved where `K` passed the verification in lanes and is factorised
    /// unscaled by [`crate::evaluation::analysis::deflection`] too; the other rows are left as they
    /// are (`None`, for the caller to solve alone). Not checked: the wrench's finiteness and the
    /// twist's overflow ([`crate::evaluation::analysis::deflection_solved`] does, in its order).
    pub(crate) twists: &'a mut [Option<Solved>],
}

/// A twist solved by the verification's factor, with the condition bound of its `K` from the
/// same factor ([`held`]: the twist's error bound).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Solved {
    /// The twist `t` solving `K t = w`.
    pub(crate) twist: [f64; 6],
    /// `κ̄` of `K` ([`ldlt::Ldlt::condition_bound`]).
    pub(crate) condition: f64,
}

/// The checks of [`stiffness`]: in AVX2 where the CPU has it ([`columns`]), else scalar.
/// A `K` that is not positive definite but semi-definite to within its rounding is the
/// stiffness of a platform that the legs do not hold: [`Error::Unheld`] ([`held::classify`]).
fn check(k: &Matrix6<f64>, error: f64, method: Method) -> Result<()> {
    checked(k, error, method).map_err(|e| held::classify(e, k))
}

/// [`check`] before the classification of a `K` that is not positive definite.
#[inline(always)]
fn checked(k: &Matrix6<f64>, error: f64, method: Method) -> Result<()> {
    #[cfg(target_arch = "x86_64")]
    if let Some(simd) = pulp::x86::V3::try_new() {
        return columns::check(simd, k, error, method);
    }
    let (scale, asymmetry) = scale_and_asymmetry(k);
    decide(scale, asymmetry, || positive_definite(k), error, method)
}

/// [`stiffness`]'s verdict from `max |K|`, `max |K − Kᵀ|` and whether `K` is positive
/// definite (asked last): one place for the order of the checks and their errors, for one
/// matrix and for the lanes of `stiffnesses_solving`.
#[inline(always)]
fn decide(
    scale: f64,
    asymmetry: f64,
    definite: impl FnOnce() -> bool,
    error: f64,
    method: Method,
) -> Result<()> {
    let bound = bound(method);
    if !scale.is_finite() {
        return Err(Error::SingularSystem {
            method: Some(method),
            detail: "non-finite stiffness",
        });
    }
    if asymmetry > SYMMETRY_BOUND * scale {
        return Err(Error::IllConditioned {
            method,
            estimate: asymmetry / scale,
            bound: SYMMETRY_BOUND,
        });
    }
    accuracy(scale, error, method, bound)?;
    if !definite() {
        return Err(Error::SingularSystem {
            method: Some(method),
            detail: "stiffness matrix is not positive definite",
        });
    }
    Ok(())
}

/// `max |K|` (NaN or ∞ if an entry is not finite) and `max |K − Kᵀ|`, in one pass over
/// the entries with one accumulator per column, so that the six reductions are independent
/// (a single running sum or maximum over 36 entries is a chain of 36 dependent operations).
#[inline(always)]
fn scale_and_asymmetry(k: &Matrix6<f64>) -> (f64, f64) {
    finite_or_nan(k, sweep::<f64>(&k.data.0))
}

/// `max |K|` and `max |K − Kᵀ|` from a sweep's `(max |K|, max |K − Kᵀ|, Σ K)` of `k`, both
/// NaN if an entry is not finite.
#[inline(always)]
fn finite_or_nan(k: &Matrix6<f64>, (scale, asymmetry, total): (f64, f64, f64)) -> (f64, f64) {
    // A NaN or ∞ entry makes its column's sum, hence the total, non-finite (`larger` may
    // drop a NaN). A total that overflows with finite entries is decided entry by entry.
    if !total.is_finite() && !k.iter().all(|v| v.is_finite()) {
        return (f64::NAN, f64::NAN);
    }
    (scale, asymmetry)
}

/// `max |K|`, `max |K − Kᵀ|` and `Σ K` per lane, `k` by columns (`k[c][r] = K_rc`), with
/// [`larger`](crate::numeric::larger::larger)'s comparison.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
#[inline(always)]
fn sweep<L: Lane>(k: &[[L; 6]; 6]) -> (L, L, L) {
    let zero = L::splat(k[0][0].token(), 0.0);
    let (mut scale, mut asymmetry, mut sum) = ([zero; 6], [zero; 6], [zero; 6]);
    for c in 0..6 {
        for r in 0..6 {
            let v = k[c][r];
            sum[c] += v;
            scale[c] = larger_lanes(scale[c], v.abs());
            if r > c {
                asymmetry[c] = larger_lanes(asymmetry[c], (v - k[r][c]).abs());
            }
        }
    }
    let (mut s, mut a, mut total) = (zero, zero, zero);
    for c in 0..6 {
        s = larger_lanes(s, scale[c]);
        a = larger_lanes(a, asymmetry[c]);
        total += sum[c];
    }
    (s, a, total)
}

/// Whether the symmetric `k` (lower triangle read) is positive definite: every pivot
/// `dⱼ` of its `L D Lᵀ` factorisation is `> 0` (the same test as a Cholesky factorisation,
/// without its square roots: one division per column). `false` for any NaN.
#[inline(always)]
fn positive_definite(k: &Matrix6<f64>) -> bool {
    ldlt::factor::<f64>(&k.data.0).1
}

/// Checks an absolute error estimate `error` against `bound` relative to `scale` (the
/// largest entry of the result).
pub fn accuracy(scale: f64, error: f64, method: Method, bound: f64) -> Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::test_rng::Lcg;

    /// A deterministic matrix `A` with entries in [−1, 1).
    pub(super) fn matrix(seed: u64) -> Matrix6<f64> {
        let mut rng = Lcg(seed);
        Matrix6::from_fn(|_, _| rng.next_signed())
    }

    #[test]
    fn positive_definite_agrees_with_nalgebras_cholesky() {
        let mut definite = 0;
        for seed in 0..2000 {
            let a = matrix(seed);
            // Symmetric, definite or not depending on the shift.
            let shift = (seed % 7) as f64 * 0.5 - 1.0;
            let k = a * a.transpose() * 0.2 + Matrix6::identity() * shift;
            let reference = k.cholesky().is_some();
            assert_eq!(positive_definite(&k), reference, "seed {seed}");
            definite += reference as usize;
        }
        assert!(
            definite > 300 && definite < 1700,
            "{definite} definite of 2000"
        );
        assert!(!positive_definite(&Matrix6::from_element(f64::NAN)));
        assert!(!positive_definite(&Matrix6::zeros()));
    }

    #[test]
    fn scale_and_asymmetry_are_the_matrix_expressions() {
        for seed in 0..200 {
            let k = matrix(seed) * 1e6;
            let (scale, asymmetry) = scale_and_asymmetry(&k);
            assert_eq!(scale, k.amax());
            assert_eq!(asymmetry, (k - k.transpose()).amax());
        }
        let mut k = matrix(1);
        k[(3, 2)] = f64::NAN;
        assert!(scale_and_asymmetry(&k).0.is_nan());
        k[(3, 2)] = f64::INFINITY;
        assert!(!scale_and_asymmetry(&k).0.is_finite());
        // Finite entries whose sum overflows are still finite.
        let big = Matrix6::from_element(f64::MAX);
        assert_eq!(scale_and_asymmetry(&big), (f64::MAX, 0.0));
    }

    /// Four rows at a time in lanes give each row its one-row verdict: definite, indefinite,
    /// asymmetric, NaN, infinite, overflowing, and rows that are already errors.
    #[test]
    fn rows_in_lanes_get_their_one_row_verdict() {
        let mut kinds = [0usize; 4];
        for seed in 0..600u64 {
            let ks: Vec<Result<Matrix6<f64>>> = (0..1 + seed as usize % 9)
                .map(|j| {
                    let a = matrix(seed * 16 + j as u64);
                    let mut k = a * a.transpose() * 1e6 + Matrix6::identity() * (j as f64 - 2.0);
                    match (seed + j as u64) % 9 {
                        0 => k[(4, 1)] += 1e-3 * k.amax(),
                        1 => k[(2, 2)] = f64::NAN,
                        2 => k[(5, 0)] = f64::INFINITY,
                        3 => k = Matrix6::from_element(f64::MAX),
                        4 => {
                            return Err(Error::InvalidParameter {
                                name: "row",
                                value: j as f64,
                                reason: "posing failed",
                            });
                        }
                        5 => k = -k,
                        _ => {}
                    }
                    Ok(k)
                })
                .collect();
            for (error, method) in [(0.0, Method::Vjm), (1e-3, Method::VjmFiniteDifference)] {
                let mut together = ks.clone();
                stiffnesses_solving(&mut together, error, method, None);
                for (row, alone) in together.iter().zip(&ks) {
                    let mut alone = alone.clone();
                    stiffness_in_place(&mut alone, error, method);
                    assert_eq!(format!("{row:?}"), format!("{alone:?}"), "seed {seed}");
                    kinds[match row {
                        Ok(_) => 0,
                        Err(Error::SingularSystem { .. }) => 1,
                        Err(Error::IllConditioned { .. }) => 2,
                        Err(_) => 3,
                    }] += 1;
                }
            }
        }
        assert!(kinds.iter().all(|&n| n > 50), "{kinds:?}");
    }
}
