//! Whether the legs hold the platform, and the error bound of every quantity derived from a
//! stiffness `K` (its compliance, deflections, worst case, eigenvalues, condition number).
//!
//! A `K` that passed [`super::stiffness`] is accurate entry by entry: its rounding is
//! `≲ ROUNDING · √(Kᵢᵢ Kⱼⱼ)` (a sum of positive semi-definite leg stiffnesses, each rounded
//! relative to its own diagonal). What is derived from it by a solve is accurate relative to
//! the conditioning of the **equilibrated** `D K D` (`D = diag(Kᵢᵢ)^{-1/2}`, unit diagonal:
//! independent of the units of length and of the diagonal scaling, which Cholesky is
//! invariant to; van der Sluis). parastiff bounds its 2-norm condition number by
//!
//! ```text
//! κ̄ = 6 Σᵢ Kᵢᵢ (K⁻¹)ᵢᵢ      with  cond₂(D K D) ≤ κ̄ ≤ 36 cond₂(D K D)
//! ```
//!
//! (`λmax(DKD) ≤ tr(DKD) = 6`, `λmax((DKD)⁻¹) ≤ tr((DKD)⁻¹) = Σ Kᵢᵢ (K⁻¹)ᵢᵢ`, and each bound is
//! within a factor 6 of what it bounds), from the `L D Lᵀ` factor that the solve forms anyway.
//! The error bound of the compliance, the deflection twists and the worst case is then
//!
//! ```text
//! bound = ROUNDING · κ̄            (relative, in the equilibrated norm)
//! ```
//!
//! and that of the eigenvalues and the condition number (the symmetric QR iteration on `K`
//! itself, accurate to `ε ‖K‖₂`), `6 · ROUNDING · cond₂(K)`. A quantity whose bound exceeds
//! [`DERIVED_BOUND`] is refused with [`Error::Unheld`], which names the free (or nearly free)
//! directions as unit twists: the platform is not held by the legs (a passive actuator, a
//! missing leg), or held so weakly (an actuator of 10⁻³⁰ N/m) that double precision cannot
//! resolve what the legs give in that direction. `K` itself is still returned: it is correct
//! entry by entry, a (nearly) singular matrix being the right answer for an unheld platform.
//!
//! The bound covers the rounding of `K` and of the solve, not a method's own approximation:
//! finite-difference VJM's `K` carries its truncation error ([`super::FINITE_DIFFERENCE_BOUND`])
//! on top, amplified by the same `κ̄`.

use crate::error::solve_name;
use nalgebra::{Matrix6, SymmetricEigen};

use crate::error::{Error, Result};

/// The relative rounding assumed in a verified `K`'s entries (relative to `√(Kᵢᵢ Kⱼⱼ)`) and in
/// its 6×6 factorisation and solve: `32ε` ≈ 7.1e-15 (the leg condensations' `16ε` and the
/// `L D Lᵀ`'s backward error `γ₇ < 4ε`, with a margin of two).
pub const ROUNDING: f64 = 32.0 * f64::EPSILON;

/// The largest error bound of a derived quantity that is returned (relative): above it, the
/// quantity is refused with [`Error::Unheld`]. At `1e-6` the equilibrated condition bound `κ̄`
/// may reach `1e-6 / ROUNDING ≈ 1.4e8` (the presets' `κ̄` is about 40 to 45); an unheld
/// platform's computed `κ̄` is `≳ 1e14` (or its `K` is not positive definite at all).
pub const DERIVED_BOUND: f64 = 1e-6;

/// The factor of `cond₂(K)` in the eigenvalues' bound: `‖δK‖₂ ≤ 6 max|δKᵢⱼ|`.
pub const EIGENVALUE_FACTOR: f64 = 6.0;

/// The error bound of the compliance, the deflection and the worst case of a `K` of condition
/// bound `condition` ([`condition_bound`]) whose entries are rounded relative to their own
/// scale (`ROUNDING · √(Kᵢᵢ Kⱼⱼ)`).
#[inline(always)]
pub fn compliance_bound(condition: f64) -> f64 {
    ROUNDING * condition
}

/// What a `K`'s entries are accurate to beyond their own rounding: an absolute error of its
/// method, and the rounding of the geometry it was computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resolution {
    /// The absolute error of the method's `K`, relative to `max |K|` ([`resolution`]).
    pub relative: f64,
    /// The mechanism's length scale `L` (m), whose posed positions are rounded to about
    /// `ROUNDING · L`; 0 for a `K` given alone (no geometric term).
    pub length: f64,
}

impl Resolution {
    /// A `K` taken as rounded entry by entry, with no geometry (a `K` given alone).
    pub const EXACT: Resolution = Resolution {
        relative: 0.0,
        length: 0.0,
    };

    /// This resolution for a mechanism of length scale `length` (m).
    pub fn with_length(self, length: f64) -> Resolution {
        Resolution { length, ..self }
    }
}

/// [`compliance_bound`] of a `K` computed to `resolution`. Two terms are added to the
/// rounding:
///
/// - a method whose error is absolute, up to `relative · max|K|` ([`resolution`]): that error,
///   relative to the equilibrated `K`, is up to `relative · maxᵢ Kᵢᵢ / minᵢ Kᵢᵢ` per entry,
///   hence `κ̄ (ROUNDING + 6 · relative · maxᵢ Kᵢᵢ / minᵢ Kᵢᵢ)`: a diagonal entry at the level
///   of the absolute error (the rounding of an unheld direction by an LU solve) is then not
///   resolved;
/// - the geometry ([`geometric_resolution`]): a rotational stiffness made of forces through
///   moment arms is known only as well as the arms, which the posing rounds to about
///   `ROUNDING · L`.
#[inline(always)]
pub fn compliance_bound_of(condition: f64, k: &Matrix6<f64>, resolution: Resolution) -> f64 {
    if resolution.relative == 0.0 && resolution.length == 0.0 {
        return compliance_bound(condition);
    }
    let mut extra = geometric_resolution(k, resolution.length);
    if resolution.relative != 0.0 {
        let (lo, hi) = (0..6).fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
            (lo.min(k[(i, i)]), hi.max(k[(i, i)]))
        });
        extra += resolution.relative * (hi / lo);
    }
    condition * (ROUNDING + EIGENVALUE_FACTOR * extra)
}

/// The relative error of `k`'s rotational entries (in the equilibrated `K`) from the rounding
/// of the moment arms they are made of, for a mechanism of length scale `length` (0: none).
///
/// A force `k` (N/m) through an arm `a` gives a rotational stiffness `k a²` and a coupling
/// `k a`; with the arm rounded by `δ = ROUNDING · length`, their errors relative to
/// `√(Kᵢᵢ Kⱼⱼ)` are about `2δ / a`, and `a ≥ √(Kᵣᵣ / max Kₜₜ)` for each rotational diagonal
/// `Kᵣᵣ`. So `2 δ √(max Kₜₜ / min Kᵣᵣ)`: small for any platform held in rotation by arms
/// longer than about 1e-12 of its size, and above 1 for struts that meet at the platform
/// point, whose rotational stiffness is the rounding of zero arms (a concurrent hexapod's
/// `Kᵣᵣ ≈ 1e-24` N·m/rad next to `Kₜₜ ≈ 1e7` N/m).
#[inline(always)]
pub fn geometric_resolution(k: &Matrix6<f64>, length: f64) -> f64 {
    if length == 0.0 {
        return 0.0;
    }
    let translational = k[(0, 0)].max(k[(1, 1)]).max(k[(2, 2)]);
    let rotational = k[(3, 3)].min(k[(4, 4)]).min(k[(5, 5)]);
    if rotational.is_nan() || rotational <= 0.0 {
        return f64::INFINITY;
    }
    2.0 * ROUNDING * length * (translational / rotational).sqrt()
}

/// The error bound of the eigenvalues and the condition number of a `K` whose 2-norm condition
/// number is `condition` (`λmax / λmin`), computed to `resolution · max|K|` ([`resolution`]):
/// `6 (ROUNDING + resolution) · cond₂(K)`.
#[inline(always)]
pub fn eigenvalue_bound(condition: f64, resolution: Resolution) -> f64 {
    EIGENVALUE_FACTOR * (ROUNDING + resolution.relative) * condition
}

/// The absolute error of `method`'s `K`, relative to `max |K|`, that the bounds add to the
/// rounding: the LU paths of MSA are accepted up to [`super::ACCURACY_BOUND`] of `max |K|` (their
/// distance to the chain condensation, an absolute error), so an entry of `K` at that level is
/// noise. Analytic VJM and the chain condensation round each entry relative to its own scale
/// (0 here); finite-difference VJM's truncation error is not covered (0, see the module docs).
pub fn resolution(method: crate::method::Method) -> Resolution {
    use crate::method::{Method, MsaSolver};
    let relative = match method {
        Method::Msa(s) if matches!(s.resolved(), MsaSolver::Dense | MsaSolver::Sparse) => {
            super::ACCURACY_BOUND
        }
        _ => 0.0,
    };
    Resolution {
        relative,
        length: 0.0,
    }
}

/// `Ok(bound)` if `bound` is within [`DERIVED_BOUND`], else the [`Error::Unheld`] of `quantity`
/// (with `condition`, the measure the bound came from, and `k`'s free directions). A NaN
/// bound is refused.
#[inline(always)]
pub(crate) fn check(
    quantity: &'static str,
    condition: f64,
    bound: f64,
    k: &Matrix6<f64>,
    resolution: Resolution,
) -> Result<f64> {
    if bound <= DERIVED_BOUND {
        Ok(bound)
    } else {
        Err(unheld(quantity, condition, bound, k, resolution))
    }
}

/// The equilibrated condition bound `κ̄ = 6 Σᵢ Kᵢᵢ (K⁻¹)ᵢᵢ` of `k` (see the module docs); ∞
/// when `k` is not positive definite or not finite.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// use parastiff::verify::held;
/// // A diagonal K is perfectly equilibrated whatever its units: κ̄ = 36.
/// let k = Matrix6::from_diagonal(&Vector6::new(1e6, 2e6, 3e6, 1e2, 5e1, 7e3));
/// assert!((held::condition_bound(&k) - 36.0).abs() < 1e-12);
/// assert_eq!(held::condition_bound(&Matrix6::zeros()), f64::INFINITY);
/// ```
pub fn condition_bound(k: &Matrix6<f64>) -> f64 {
    let largest = (0..6).fold(0.0f64, |m, i| m.max(k[(i, i)].abs()));
    let scale = crate::numeric::equilibration::equilibration(largest);
    let scaled = k * scale;
    if !scaled.iter().all(|v| v.is_finite()) {
        return f64::INFINITY;
    }
    match super::ldlt::factor::<f64>(&scaled.data.0) {
        (f, true) => {
            let kappa = f.condition_bound(std::array::from_fn(|i| scaled[(i, i)]));
            if kappa.is_nan() { f64::INFINITY } else { kappa }
        }
        (_, false) => f64::INFINITY,
    }
}

/// The directions in which `k` holds the platform too weakly to resolve, as unit twists
/// `[vx, vy, vz, ωx, ωy, ωz]` (m and rad, Euclidean norm 1, the largest component positive):
/// `D v` for the eigenvectors `v` of the equilibrated `D K D` whose eigenvalue `μ` is not
/// resolved (`6 ROUNDING μmax / μ > DERIVED_BOUND`, or `μ ≤ 0`), softest first; at least the
/// softest one. Empty for a `k` with a non-finite entry.
pub fn free_directions(k: &Matrix6<f64>) -> Vec<[f64; 6]> {
    free_directions_resolved(k, Resolution::EXACT)
}

/// [`free_directions`] of a `K` computed to `resolution · max|K|` ([`resolution`]): with
/// `resolution > 0`, first the eigenvectors of `K` itself whose eigenvalue is not resolved
/// above that absolute error (`6 (ROUNDING + resolution) λmax / λ > DERIVED_BOUND`), where
/// the equilibration would take noise for stiffness.
fn free_directions_resolved(k: &Matrix6<f64>, resolution: Resolution) -> Vec<[f64; 6]> {
    if !k.iter().all(|v| v.is_finite()) {
        return Vec::new();
    }
    if resolution.relative > 0.0 {
        let eig = SymmetricEigen::new(0.5 * (k + k.transpose()));
        let top = eig.eigenvalues.max().max(0.0);
        let mut order: Vec<usize> = (0..6).collect();
        order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
        let free: Vec<[f64; 6]> = order
            .iter()
            .filter(|&&i| {
                let mu = eig.eigenvalues[i];
                mu <= 0.0 || eigenvalue_bound(top, resolution) > DERIVED_BOUND * mu
            })
            .map(|&i| unit_twist(std::array::from_fn(|r| eig.eigenvectors[(r, i)])))
            .collect();
        if !free.is_empty() {
            return free;
        }
    }
    let largest = (0..6).fold(0.0f64, |m, i| m.max(k[(i, i)].abs()));
    if largest == 0.0 {
        return (0..6)
            .map(|i| std::array::from_fn(|j| f64::from(u8::from(i == j))))
            .collect();
    }
    let (d, m) = equilibrated(k, largest);
    let eig = SymmetricEigen::new(0.5 * (m + m.transpose()));
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let top = eig.eigenvalues[order[5]].max(0.0);
    let mut free = Vec::new();
    for (n, &i) in order.iter().enumerate() {
        let mu = eig.eigenvalues[i];
        let unresolved = mu <= 0.0 || EIGENVALUE_FACTOR * ROUNDING * top > DERIVED_BOUND * mu;
        if n > 0 && !unresolved {
            break;
        }
        let v = eig.eigenvectors.column(i);
        free.push(unit_twist(std::array::from_fn(|r| d[r] * v[r])));
    }
    free
}

/// `t` scaled to norm 1, its largest component positive.
fn unit_twist(mut t: [f64; 6]) -> [f64; 6] {
    let norm = t.iter().map(|x| x * x).sum::<f64>().sqrt();
    let lead = t
        .iter()
        .fold(0.0f64, |a, &x| if x.abs() > a.abs() { x } else { a });
    let sign = if lead < 0.0 { -1.0 } else { 1.0 };
    for x in &mut t {
        *x *= sign / norm;
    }
    t
}

/// The [`Error::Unheld`] of `quantity`, from `k`'s condition measure and error bound.
#[cold]
pub(crate) fn unheld(
    quantity: &'static str,
    condition: f64,
    bound: f64,
    k: &Matrix6<f64>,
    resolution: Resolution,
) -> Error {
    Error::Unheld {
        quantity,
        condition,
        bound,
        limit: DERIVED_BOUND,
        free: free_directions_resolved(k, resolution).into_boxed_slice(),
    }
}

/// `error` of a `k` that is not positive definite, as [`Error::Unheld`] where `k` is positive
/// semi-definite to within its rounding (the stiffness of a platform that the legs do not hold,
/// rounded to a slightly indefinite matrix): every diagonal entry `≥ 0` and every eigenvalue of
/// the equilibrated `D K D` `≥ −6 ROUNDING λmax`. Any other error, or an indefinite `k`, is
/// returned as it is.
#[cold]
pub(crate) fn classify(error: Error, k: &Matrix6<f64>) -> Error {
    let Error::SingularSystem { method, .. } = error else {
        return error;
    };
    if !k.iter().all(|v| v.is_finite()) || (0..6).any(|i| k[(i, i)] < 0.0) {
        return error;
    }
    let largest = (0..6).fold(0.0f64, |m, i| m.max(k[(i, i)]));
    if largest == 0.0 {
        return unheld(
            solve_name(method),
            f64::INFINITY,
            f64::INFINITY,
            k,
            Resolution::EXACT,
        );
    }
    let (_, m) = equilibrated(k, largest);
    let eig = SymmetricEigen::new(0.5 * (m + m.transpose())).eigenvalues;
    if eig.min() >= -EIGENVALUE_FACTOR * ROUNDING * eig.max() {
        unheld(
            solve_name(method),
            f64::INFINITY,
            f64::INFINITY,
            k,
            Resolution::EXACT,
        )
    } else {
        error
    }
}

/// `D` (its diagonal) and `D k D`, with `D = diag(kᵢᵢ)^{-1/2}`: unit diagonal wherever
/// `kᵢᵢ > 0`; a diagonal entry that is 0 (or negative: not a stiffness) is scaled like
/// `largest`, the largest `|kᵢᵢ|`.
fn equilibrated(k: &Matrix6<f64>, largest: f64) -> ([f64; 6], Matrix6<f64>) {
    let d: [f64; 6] = std::array::from_fn(|i| {
        let v = k[(i, i)];
        if v > 0.0 {
            1.0 / v.sqrt()
        } else {
            1.0 / largest.sqrt()
        }
    });
    (d, Matrix6::from_fn(|r, c| k[(r, c)] * d[r] * d[c]))
}
