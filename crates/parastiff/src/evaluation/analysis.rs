//! Stiffness, deflection and worst-case deflection at one pose.

//!
//! The functions taking a mechanism and a pose are written once for every [`Mechanism`]
//! (the closed-form [`Tripteron`](crate::Tripteron) and any [`Model`](crate::Model)); a pose is
//! anything [`IntoPose`] (a full [`Isometry3`](nalgebra::Isometry3), or a point with the
//! mechanism's default orientation).

use nalgebra::{Matrix3, Matrix6, SymmetricEigen, Vector3, Vector6};

use crate::error::{Error, Result, finite, positive};
use crate::mechanism::kinematics::{IntoPose, Mechanism, pose_of};
use crate::numeric::equilibration::equilibration;
use crate::stiffness::verify::held;
use crate::stiffness::verify::ldlt::{self, Ldlt};
use crate::stiffness::{msa, vjm};
use crate::structure::leg::PosedLeg;

/// The method enum, re-exported where it was defined first (`parastiff::analysis::Method`).
pub use crate::method::Method;

/// The Cartesian stiffness `K = Σ K_leg` (6×6) of already posed legs, verified before it is
/// returned ([`crate::stiffness::verify::stiffness`]: finite, symmetric, positive definite, and for
/// the LU paths and finite differences an a-posteriori error estimate within the bound).
pub fn stiffness_of_legs(legs: &[PosedLeg], method: Method) -> Result<Matrix6<f64>> {
    match method {
        // Verified where it is summed (a 6×6 result is not copied in and out of the check).
        Method::Vjm => vjm::verified_stiffness(legs),
        Method::VjmFiniteDifference => {
            let (k, error) = vjm::finite_difference_stiffness_estimated(legs)?;
            crate::stiffness::verify::stiffness(k, error, method)
        }
        Method::Msa(solver) => msa::stiffness(legs, solver),
    }
}

/// [`stiffness_of_legs`] of each leg set into `out[j]` (the `out[j]` of a set that is `None`
/// must be an error, which is left as it is): the same bits and errors, with the legs of all
/// the sets condensed together where the method condenses legs in lanes (analytic VJM,
/// msa-chain), so that a block of batch rows fills the lanes that one pose leaves idle. With
/// `solves`, analytic VJM and msa-chain also solve the deflections that their verification's
/// factor allows ([`crate::stiffness::verify::Solves`]; the other methods leave them to the
/// caller).
pub(crate) fn stiffness_of_leg_sets(
    sets: &[Option<&[PosedLeg]>],
    method: Method,
    out: &mut [Result<Matrix6<f64>>],
    solves: Option<&mut crate::stiffness::verify::Solves<'_>>,
) {
    match method {
        Method::Vjm => {
            vjm::stiffness_of_sets(sets, out);
            crate::stiffness::verify::stiffnesses_solving(out, 0.0, method, solves);
        }
        Method::Msa(solver) => msa::stiffness_of_sets(sets, solver, out, solves),
        Method::VjmFiniteDifference => {
            for (set, k) in sets.iter().zip(out) {
                if let Some(legs) = set {
                    *k = stiffness_of_legs(legs, method);
                }
            }
        }
    }
}

/// The Cartesian stiffness `K` (6×6, global frame at the platform point) of `mechanism` at
/// `pose` (a pose, or a platform point in m with the default orientation).
pub fn stiffness<M: Mechanism + ?Sized>(
    mechanism: &M,
    pose: impl IntoPose,
    method: Method,
) -> Result<Matrix6<f64>> {
    let pose = pose_of(mechanism, pose);
    with_leg_buffer(|legs| {
        mechanism.pose_legs_into(&pose, legs)?;
        stiffness_of_legs(legs, method)
    })
}

thread_local! {
    /// Per-thread posed legs reused by the one-pose functions, so that a loop of
    /// [`stiffness`] calls does not allocate and free every leg's elements each time.
    static LEG_BUFFER: std::cell::Cell<Vec<PosedLeg>> = const { std::cell::Cell::new(Vec::new()) };
}

/// Runs `f` with this thread's reusable leg buffer, taken out of it for the call (a
/// mechanism whose posing calls [`stiffness`] itself finds it empty) and put back after.
/// `f`'s result is the tail expression, so that it is written where the caller wants it
/// (returned out of a closure of `LocalKey::with`, a 6×6 result was copied twice).
fn with_leg_buffer<T>(f: impl FnOnce(&mut Vec<PosedLeg>) -> T) -> T {
    let mut lent = Lent(
        LEG_BUFFER
            .try_with(std::cell::Cell::take)
            .unwrap_or_default(),
    );
    f(&mut lent.0)
}

/// The leg buffer lent to [`with_leg_buffer`]'s `f`, put back when dropped (also if `f`
/// unwinds; after the thread's buffer is gone, it is dropped instead).
struct Lent(Vec<PosedLeg>);

impl Drop for Lent {
    fn drop(&mut self) {
        let legs = std::mem::take(&mut self.0);
        // The buffer's own destructor may have run (a call from another thread-local's
        // destructor): then `legs` is freed here.
        let _ = LEG_BUFFER.try_with(|cell| cell.set(legs));
    }
}

/// What `method`'s `K` of `mechanism` is accurate to ([`held::resolution`] of the method,
/// with the mechanism's [`Mechanism::length_scale`]): the one place every front end takes
/// the resolution of the derived quantities' bounds from.
pub(crate) fn resolution_of<M: Mechanism + ?Sized>(
    mechanism: &M,
    method: Method,
) -> held::Resolution {
    held::resolution(method).with_length(mechanism.length_scale())
}

/// The platform twist `t = K⁻¹ w` (m, rad) of `mechanism` under the wrench `w` (N, N·m) at
/// `pose`, by a Cholesky solve ([`deflection`]).
pub fn deflection_at<M: Mechanism + ?Sized>(
    mechanism: &M,
    pose: impl IntoPose,
    wrench: &Vector6<f64>,
    method: Method,
) -> Result<Vector6<f64>> {
    deflection_resolved(
        &stiffness(mechanism, pose, method)?,
        wrench,
        resolution_of(mechanism, method),
    )
}

/// The worst translational deflection of `mechanism` at `pose` over force directions of
/// magnitude `force` (N): see [`worst_case_deflection`].
pub fn worst_case_at<M: Mechanism + ?Sized>(
    mechanism: &M,
    pose: impl IntoPose,
    force: f64,
    method: Method,
) -> Result<WorstCase> {
    worst_case_resolved(
        &stiffness(mechanism, pose, method)?,
        force,
        resolution_of(mechanism, method),
    )
}

/// The condition number of `mechanism`'s stiffness at `pose`: see [`condition_number`].
pub fn condition_number_at<M: Mechanism + ?Sized>(
    mechanism: &M,
    pose: impl IntoPose,
    method: Method,
) -> Result<f64> {
    condition_number_resolved(
        &stiffness(mechanism, pose, method)?,
        resolution_of(mechanism, method),
    )
}

/// The error of a `k` that is not positive definite: [`Error::Unheld`] where it is
/// semi-definite to within its rounding (a platform the legs do not hold), else
/// [`Error::SingularSystem`].
#[cold]
fn not_positive_definite(k: &Matrix6<f64>) -> Error {
    held::classify(
        Error::SingularSystem {
            method: None,
            detail: "stiffness matrix is not positive definite",
        },
        k,
    )
}

/// The twist `t` (6) solving `K t = w` by an `L D Lᵀ` (Cholesky) factorisation of `K`'s
/// lower triangle (no explicit inverse): the factorisation the verification's
/// positive-definiteness test runs, on the stack, with no copy of `K`.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// let k = Matrix6::from_diagonal_element(2.0);
/// let t = parastiff::analysis::deflection(&k, &Vector6::repeat(1.0)).unwrap();
/// assert!((t - Vector6::repeat(0.5)).amax() < 1e-15);
/// ```
///
/// Refused with [`Error::Unheld`] when the twist's error bound from `K`'s conditioning
/// ([`held`]) exceeds [`held::DERIVED_BOUND`]; `K` is taken as rounded entry by entry
/// (`resolution` 0, as analytic VJM and the chain condensation give it).
pub fn deflection(k: &Matrix6<f64>, wrench: &Vector6<f64>) -> Result<Vector6<f64>> {
    deflection_resolved(k, wrench, held::Resolution::EXACT)
}

/// [`deflection`] of a `K` whose absolute error is up to `resolution · max|K|`
/// ([`held::resolution`] of its method).
pub(crate) fn deflection_resolved(
    k: &Matrix6<f64>,
    wrench: &Vector6<f64>,
    resolution: held::Resolution,
) -> Result<Vector6<f64>> {
    // Compiled for x86-64-v3 too, picked at run time: its three-operand instructions spare
    // the baseline's register copies (the same IEEE operations, hence the same bits: Rust
    // contracts nothing into FMAs).
    pulp::Arch::new().dispatch(Deflection {
        k,
        wrench,
        resolution,
    })
}

/// [`deflection`]'s arguments, for [`pulp`]'s run-time dispatch.
struct Deflection<'a> {
    k: &'a Matrix6<f64>,
    wrench: &'a Vector6<f64>,
    resolution: held::Resolution,
}

impl pulp::WithSimd for Deflection<'_> {
    type Output = Result<Vector6<f64>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> Self::Output {
        solve(self.k, self.wrench, self.resolution)
    }
}

/// [`deflection`] itself (no closures: they would not inherit the dispatched CPU features).
#[inline(always)]
fn solve(
    k: &Matrix6<f64>,
    wrench: &Vector6<f64>,
    resolution: held::Resolution,
) -> Result<Vector6<f64>> {
    wrench_finite(wrench)?;
    let (f, scale) = factor(k)?;
    held_for(k, &f, scale, "deflection", resolution)?;
    twist(f.solve(wrench.data.0[0]), scale, wrench)
}

/// The check that `k` (factorised as `f` of `σ k`, `σ = scale`) holds the platform well
/// enough for `quantity`: its condition bound `κ̄` from the factor ([`held`]), `Ok` with the
/// quantity's error bound, or [`Error::Unheld`].
#[inline(always)]
fn held_for(
    k: &Matrix6<f64>,
    f: &Ldlt<f64>,
    scale: f64,
    quantity: &'static str,
    resolution: held::Resolution,
) -> Result<f64> {
    let condition = f.condition_bound(std::array::from_fn(|i| k[(i, i)] * scale));
    let bound = held::compliance_bound_of(condition, k, resolution);
    held::check(quantity, condition, bound, k, resolution)
}

/// [`deflection`] of a `K` whose unscaled factor (`σ = 1`, see [`factor`]) has been formed
/// and solved for `wrench` already, giving `t` (the verification's factor, in a map): the
/// same checks in the same order, hence the same result and error.
pub(crate) fn deflection_solved(
    t: &crate::stiffness::verify::Solved,
    k: &Matrix6<f64>,
    wrench: &Vector6<f64>,
    resolution: held::Resolution,
) -> Result<Vector6<f64>> {
    wrench_finite(wrench)?;
    let bound = held::compliance_bound_of(t.condition, k, resolution);
    held::check("deflection", t.condition, bound, k, resolution)?;
    twist(t.twist, 1.0, wrench)
}

/// [`deflection`]'s first check: every component of the wrench finite.
#[inline(always)]
fn wrench_finite(wrench: &Vector6<f64>) -> Result<()> {
    for &v in wrench.iter() {
        finite("wrench", v)?;
    }
    Ok(())
}

/// [`deflection`]'s twist `σ t` from the solution `t` of `(σK) t = w`, or the overflow.
#[inline(always)]
fn twist(mut t: [f64; 6], scale: f64, wrench: &Vector6<f64>) -> Result<Vector6<f64>> {
    if scale != 1.0 {
        t = t.map(|v| v * scale);
    }
    for v in t {
        if !v.is_finite() {
            return Err(overflow("wrench", wrench.amax()));
        }
    }
    Ok(Vector6::from(t))
}

/// The `L D Lᵀ` factorisation of `σ k` and the power of two `σ` (`K⁻¹ = σ (σK)⁻¹`), or the
/// error of a `k` that is not positive definite. `σ = 1` unless `k`'s largest diagonal entry
/// lies outside `[2⁻⁵⁰⁰, 2⁵⁰⁰]`; then `σ` brings it near 1, exactly (a power of two), so
/// that a `k` of subnormal or near-overflowing scale is factorised as well as any other.
/// Inlined, so that the factor stays in registers rather than being returned through memory.
#[inline(always)]
fn factor(k: &Matrix6<f64>) -> Result<(Ldlt<f64>, f64)> {
    let largest = (0..6).fold(0.0f64, |m, i| m.max(k[(i, i)].abs()));
    let scale = equilibration(largest);
    let factored = if scale == 1.0 {
        ldlt::factor::<f64>(&k.data.0)
    } else {
        ldlt::factor::<f64>(&(k * scale).data.0)
    };
    match factored {
        (f, true) => Ok((f, scale)),
        (_, false) => Err(not_positive_definite(k)),
    }
}

/// A load so large that the deflection overflows.
fn overflow(name: &'static str, value: f64) -> Error {
    Error::InvalidParameter {
        name,
        value,
        reason: "makes the deflection overflow",
    }
}

/// The translational compliance block `C_tt` (3×3, m/N) of `C = K⁻¹`, by an `L D Lᵀ`
/// (Cholesky) solve of `K X = [I₃; 0]` (as [`deflection`]).
///
/// Refused with [`Error::Unheld`] when its error bound from `K`'s conditioning exceeds
/// [`held::DERIVED_BOUND`] (see [`held`]).
pub fn translational_compliance(k: &Matrix6<f64>) -> Result<Matrix3<f64>> {
    translational_compliance_for(k, "compliance", held::Resolution::EXACT)
}

/// [`translational_compliance`], refused as `quantity`, of a `K` computed to `resolution`.
fn translational_compliance_for(
    k: &Matrix6<f64>,
    quantity: &'static str,
    resolution: held::Resolution,
) -> Result<Matrix3<f64>> {
    let (f, scale) = factor(k)?;
    held_for(k, &f, scale, quantity, resolution)?;
    translational_block(&f, scale)
}

/// [`translational_compliance`] from `K`'s factor `f` of `σK` (see [`factor`]).
#[inline(always)]
fn translational_block(f: &Ldlt<f64>, scale: f64) -> Result<Matrix3<f64>> {
    let column = |j: usize| {
        let mut e = [0.0; 6];
        e[j] = 1.0;
        let x = f.solve(e);
        Vector3::new(x[0], x[1], x[2]) * scale
    };
    let c = Matrix3::from_columns(&[column(0), column(1), column(2)]);
    if !c.iter().all(|v| v.is_finite()) {
        // A definite `K` so small (or so ill-conditioned) that its inverse overflows; the
        // eigen-solver of `worst_case_deflection` would otherwise be handed ∞ entries.
        return Err(Error::SingularSystem {
            method: None,
            detail: "the compliance overflows (stiffness too small or too ill-conditioned)",
        });
    }
    Ok(c)
}

/// The worst case over force directions (`docs/conventions.md`, "Frames, twists, wrenches, `K`").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstCase {
    /// The largest translational deflection `F · λ_max(C_tt)`, m.
    pub deflection: f64,
    /// The unit force direction that attains it, global frame; of the two opposite
    /// directions, the one whose largest component (in magnitude; the first of equals) is
    /// positive.
    pub direction: Vector3<f64>,
}

/// The worst translational deflection under a pure force of magnitude `force` (N) in any
/// direction: `force · λ_max(C_tt)`, with its direction (the top eigenvector of `C_tt`,
/// signed as [`WorstCase::direction`] says).
///
/// Refused with [`Error::Unheld`] as [`translational_compliance`] is.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// let k = Matrix6::from_diagonal(&Vector6::new(4.0, 1.0, 2.0, 1.0, 1.0, 1.0));
/// let w = parastiff::analysis::worst_case_deflection(&k, 10.0)?;
/// assert_eq!((w.deflection, w.direction.y), (10.0, 1.0));
/// # Ok::<(), parastiff::Error>(())
/// ```
pub fn worst_case_deflection(k: &Matrix6<f64>, force: f64) -> Result<WorstCase> {
    worst_case_resolved(k, force, held::Resolution::EXACT)
}

/// [`worst_case_deflection`] of a `K` computed to `resolution` ([`held::resolution`]).
pub(crate) fn worst_case_resolved(
    k: &Matrix6<f64>,
    force: f64,
    resolution: held::Resolution,
) -> Result<WorstCase> {
    positive("force", force)?;
    worst_of(
        translational_compliance_for(k, "worst case", resolution)?,
        force,
    )
}

/// [`worst_case_deflection`] and the twist `t = K⁻¹ [force · direction; 0]` (m, rad) that the
/// worst force gives, from one factorisation of `K`: the same bits as
/// [`worst_case_deflection`] and as [`deflection`] of that wrench, and refused as they are.
pub fn worst_case_with_twist(k: &Matrix6<f64>, force: f64) -> Result<(WorstCase, Vector6<f64>)> {
    worst_case_with_twist_resolved(k, force, held::Resolution::EXACT)
}

/// [`worst_case_with_twist`] of a `K` computed to `resolution` ([`held::resolution`]).
pub(crate) fn worst_case_with_twist_resolved(
    k: &Matrix6<f64>,
    force: f64,
    resolution: held::Resolution,
) -> Result<(WorstCase, Vector6<f64>)> {
    positive("force", force)?;
    let (f, scale) = factor(k)?;
    held_for(k, &f, scale, "worst case", resolution)?;
    let worst = worst_of(translational_block(&f, scale)?, force)?;
    let d = worst.direction;
    let wrench = Vector6::new(force * d.x, force * d.y, force * d.z, 0.0, 0.0, 0.0);
    let t = twist(f.solve(wrench.data.0[0]), scale, &wrench)?;
    Ok((worst, t))
}

/// The worst case of the translational compliance `c` under `force`.
fn worst_of(c: Matrix3<f64>, force: f64) -> Result<WorstCase> {
    let eig = SymmetricEigen::new(0.5 * (c + c.transpose()));
    let i = eig.eigenvalues.imax();
    if !(force * eig.eigenvalues[i]).is_finite() {
        return Err(overflow("force", force));
    }
    Ok(WorstCase {
        deflection: force * eig.eigenvalues[i],
        direction: signed_direction(eig.eigenvectors.column(i).into_owned()),
    })
}

/// `v` or `-v`: the one whose largest component in magnitude (the first of equals) is
/// positive, so that a worst case has one direction, not an arbitrary sign.
fn signed_direction(v: Vector3<f64>) -> Vector3<f64> {
    let mut largest = 0;
    for i in 1..3 {
        if v[i].abs() > v[largest].abs() {
            largest = i;
        }
    }
    if v[largest] < 0.0 { -v } else { v }
}

/// The 2-norm condition number `λ_max / λ_min` of a symmetric `K` (∞ if not positive
/// definite).
///
/// It measures the spread of `K`'s eigenvalues, i.e. how anisotropic the stiffness is, in
/// the units `K` happens to mix (N/m for translations, N·m/rad for rotations, N/rad for the
/// coupling): rescaling lengths changes it, so it is no dimensionless measure of
/// closeness to a singularity. In particular it does **not** grow near a folded or
/// stretched leg of the Tripteron: that is a singularity of the leg's passive kinematics,
/// not of the mechanism's stiffness, and the condition number stays between about 4 and 6
/// there (tested in `tests/issue_solver_accuracy.rs`). Use the IK's `|sin q₂|`
/// ([`crate::Error::Singular`]) to detect folds.
///
/// This is the measure of the matrix given, with no error bound: a nearly singular `K` gives
/// a large finite number where the exact one is ∞. [`checked_condition_number`] (which
/// [`condition_number_at`] and the batches use) refuses it when it is not resolved.
pub fn condition_number(k: &Matrix6<f64>) -> f64 {
    let eig = SymmetricEigen::new(0.5 * (k + k.transpose())).eigenvalues;
    let (lo, hi) = (eig.min(), eig.max());
    if lo > 0.0 { hi / lo } else { f64::INFINITY }
}

/// [`condition_number`] with its error bound `6 · ROUNDING · cond₂(K)` ([`held`]): an
/// [`Error::Unheld`] when the bound exceeds [`held::DERIVED_BOUND`] (or `K` is not positive
/// definite, e.g. the platform is not held), rather than a large finite number.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// use parastiff::{Error, analysis};
/// let k = Matrix6::from_diagonal(&Vector6::new(1.0, 2.0, 4.0, 8.0, 16.0, 32.0));
/// assert_eq!(analysis::checked_condition_number(&k)?, 32.0);
/// // A direction held 1e-20 times as stiffly as the others: not resolved.
/// let weak = Matrix6::from_diagonal(&Vector6::new(1e-20, 1.0, 1.0, 1.0, 1.0, 1.0));
/// let Err(Error::Unheld { free, .. }) = analysis::checked_condition_number(&weak) else {
///     panic!()
/// };
/// assert_eq!(&*free, &[[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]]);
/// # Ok::<(), parastiff::Error>(())
/// ```
pub fn checked_condition_number(k: &Matrix6<f64>) -> Result<f64> {
    condition_number_resolved(k, held::Resolution::EXACT)
}

/// [`checked_condition_number`] of a `K` computed to `resolution` ([`held::resolution`]).
pub(crate) fn condition_number_resolved(
    k: &Matrix6<f64>,
    resolution: held::Resolution,
) -> Result<f64> {
    let l = eigenvalues_unbounded(k)?;
    let condition = l[5] / l[0];
    let bound = held::eigenvalue_bound(condition, resolution);
    held::check("condition number", condition, bound, k, resolution)?;
    Ok(condition)
}

/// The compliance `C = K⁻¹` (6×6; m/N, rad/N·m …) of a symmetric positive definite `K`, by
/// a Cholesky factorisation `K = L Lᵀ` and `C = L⁻ᵀ L⁻¹` (no LU, no explicit pivoting).
///
/// `C` is returned exactly symmetric (`½(C + Cᵀ)`). Errors with
/// [`Error::SingularSystem`] when the Cholesky factorisation fails (`K` not positive
/// definite) or `K` has a non-finite entry.
///
/// # Example
/// ```
/// use nalgebra::Matrix6;
/// let k = Matrix6::from_diagonal(&nalgebra::Vector6::new(1.0, 2.0, 4.0, 8.0, 16.0, 32.0));
/// let c = parastiff::analysis::compliance(&k)?;
/// assert!((c * k - Matrix6::identity()).amax() < 1e-15);
/// assert!(parastiff::analysis::compliance(&(-k)).is_err());
/// # Ok::<(), parastiff::Error>(())
/// ```
///
/// Refused with [`Error::Unheld`] when its error bound `ROUNDING · κ̄`, `κ̄ = 6 Σ Kᵢᵢ Cᵢᵢ`,
/// exceeds [`held::DERIVED_BOUND`] ([`held`]): the platform is not held, or too weakly to
/// resolve.
pub fn compliance(k: &Matrix6<f64>) -> Result<Matrix6<f64>> {
    compliance_resolved(k, held::Resolution::EXACT)
}

/// [`compliance`] of a `K` computed to `resolution` ([`held::resolution`]).
pub(crate) fn compliance_resolved(
    k: &Matrix6<f64>,
    resolution: held::Resolution,
) -> Result<Matrix6<f64>> {
    if !k.iter().all(|v| v.is_finite()) {
        return Err(not_positive_definite(k));
    }
    let c = k
        .cholesky()
        .ok_or_else(|| not_positive_definite(k))?
        .inverse();
    let c = 0.5 * (c + c.transpose());
    let condition = 6.0 * (0..6).map(|i| k[(i, i)] * c[(i, i)]).sum::<f64>();
    let condition = if condition.is_nan() {
        f64::INFINITY
    } else {
        condition
    };
    let bound = held::compliance_bound_of(condition, k, resolution);
    held::check("compliance", condition, bound, k, resolution)?;
    Ok(c)
}

/// The eigenvalues `λ₁ ≤ … ≤ λ₆` of a symmetric positive definite `K`, ascending.
///
/// `K` is first checked by a Cholesky factorisation (so every returned `λᵢ > 0`, and an
/// indefinite `K` is an [`Error::SingularSystem`] rather than a negative eigenvalue); the
/// values are those of its symmetric part `½(K + Kᵀ)` (symmetric QR iteration). Units are
/// mixed (N/m and N·m/rad blocks), so they depend on the unit of length.
///
/// # Example
/// ```
/// use nalgebra::{Matrix6, Vector6};
/// let k = Matrix6::from_diagonal(&Vector6::new(3.0, 1.0, 2.0, 6.0, 5.0, 4.0));
/// let l = parastiff::analysis::eigenvalues(&k)?;
/// assert_eq!(l.as_slice(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
/// # Ok::<(), parastiff::Error>(())
/// ```
///
/// Refused with [`Error::Unheld`] when their error bound `6 · ROUNDING · λ₆/λ₁` (relative, of
/// the smallest; [`held`]) exceeds [`held::DERIVED_BOUND`].
pub fn eigenvalues(k: &Matrix6<f64>) -> Result<Vector6<f64>> {
    eigenvalues_resolved(k, held::Resolution::EXACT)
}

/// [`eigenvalues`] of a `K` computed to `resolution` ([`held::resolution`]).
pub(crate) fn eigenvalues_resolved(
    k: &Matrix6<f64>,
    resolution: held::Resolution,
) -> Result<Vector6<f64>> {
    let l = eigenvalues_unbounded(k)?;
    let condition = l[5] / l[0];
    let bound = held::eigenvalue_bound(condition, resolution);
    held::check("eigenvalues", condition, bound, k, resolution)?;
    Ok(l)
}

/// [`eigenvalues`] without the error bound's check (`λ₁ ≤ 0` is refused as not positive
/// definite).
fn eigenvalues_unbounded(k: &Matrix6<f64>) -> Result<Vector6<f64>> {
    if !k.iter().all(|v| v.is_finite()) {
        return Err(not_positive_definite(k));
    }
    k.cholesky().ok_or_else(|| not_positive_definite(k))?;
    let mut l = SymmetricEigen::new(0.5 * (k + k.transpose())).eigenvalues;
    l.as_mut_slice().sort_by(f64::total_cmp);
    if l[0].is_nan() || l[0] <= 0.0 {
        return Err(not_positive_definite(k));
    }
    Ok(l)
}
