//! Numerical inverse kinematics of one model leg ([`LegModel`]).
//!
//! Closure: `base · chain(q) = T(p, R) · attach = G`. With `F(q) = base · chain(q)` the
//! residual is the 6-vector (dimensionless: translation over the model size `s`)
//!
//! ```text
//! e(q) = [ (G.t − F(q).t) / s ;  log(G.R · F(q).Rᵀ) ],   residual = ‖e_t‖ + ‖e_r‖
//! ```
//!
//! and its Jacobian is the matrix of joint twists at the chain's end point (translations over
//! `s`), `J = [v₁/s … vₙ/s; ω₁ … ωₙ]` (6×n). Legs with fewer than six joint DOF are normal
//! (the Tripteron's PRRR has four): the residual must still reach zero, or the pose is
//! unreachable for that leg.
//!
//! **Branch.** The solution is the one connected to the seed: continuation from the platform
//! pose the seed produces, `P₀ = F(seed) · attach⁻¹`, to the target `P₁` along
//! `P(σ) = (lerp(p₀, p₁, σ), slerp(R₀, R₁, σ))`. The full step `σ = 1` is tried first; a
//! corrector (Gauss–Newton steps `(JᵀJ + λI) Δq = Jᵀe`, tiny `λ` for rank-deficient chains)
//! must contract the residual at every iteration (`‖e‖` at most halved), otherwise the step
//! is halved and retried from the last converged point (whose solution is the predictor).
//! Every pose starts from the seed, so a result never depends on other poses, the chunking
//! or the thread count. If the continuation stalls, a damped (Levenberg–Marquardt)
//! least-squares descent at the target gives the residual reported by
//! [`Error::Unreachable`].
//!
//! **Singularity.** At the solution the scale-free measure `σ_min / σ_max` of `J` (its
//! `min(n, 6)` singular values) must exceed the singularity tolerance, otherwise
//! [`Error::Singular`].
//!
//! Everything runs on the stack (at most [`MAX_DOF`] joints per leg); no allocation per pose.

use nalgebra::{Isometry3, Matrix6, Point3, SMatrix, Translation3, Vector3, Vector6};

use super::chain::{PlacedJoint, forward, forward_placing, platform_of};
use crate::error::{Error, Result};
use crate::leg::JointKind;
use crate::model::{IkSettings, LegModel};

/// The most joint DOF a leg may have for the numerical IK.
pub const MAX_DOF: usize = 12;

/// Corrector iterations before a continuation step is declared failed.
const CORRECTOR_ITERATIONS: usize = 12;
/// A corrector iteration must reduce `‖e‖` to at most this fraction.
const CONTRACTION: f64 = 0.5;
/// Smallest continuation step before the continuation gives up.
const MIN_STEP: f64 = 1.0 / 4096.0;
/// Iterations of the final least-squares descent when the continuation stalls.
const DESCENT_ITERATIONS: usize = 200;
/// Closure accepted at intermediate continuation points.
const INTERMEDIATE_TOLERANCE: f64 = 1e-8;
/// Relative damping of the Gauss–Newton normal equations (keeps them positive definite for
/// rank-deficient chains without changing a regular step measurably).
const DAMPING: f64 = 1e-14;

/// The IK solution of one leg: its joint values (the first `dof` entries of `q`), with the
/// final residual; the leg is regular (its rank measure exceeds the singularity tolerance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSolution {
    /// Joint values (m or rad), chain order; entries past `dof` are zero.
    pub q: [f64; MAX_DOF],
    /// Number of joint DOF.
    pub dof: usize,
    /// Closure residual `‖e_t‖ + ‖e_r‖` at the solution (dimensionless).
    pub residual: f64,
}

impl LegSolution {
    /// The joint values, chain order.
    pub fn joints(&self) -> &[f64] {
        &self.q[..self.dof]
    }
}

/// The residual, the Jacobian and the current joint placements at some `q`.
struct Linearisation {
    e: Vector6<f64>,
    jac: [Vector6<f64>; MAX_DOF],
}

/// One leg's closure problem at a fixed target end frame `goal`.
struct Closure<'a> {
    leg: &'a LegModel,
    dof: usize,
    size: f64,
}

impl Closure<'_> {
    /// `e(q)` and, when `with_jacobian`, the scaled joint twists at the end point.
    fn linearise(&self, q: &[f64], goal: &Isometry3<f64>, with_jacobian: bool) -> Linearisation {
        let mut placed = [PlacedJoint {
            kind: JointKind::Revolute,
            axis: Vector3::z(),
            point: Point3::origin(),
        }; MAX_DOF];
        let end = forward_placing(self.leg, q, &mut placed);
        let dt = (goal.translation.vector - end.translation.vector) / self.size;
        let dr = (goal.rotation * end.rotation.inverse()).scaled_axis();
        let mut jac = [Vector6::zeros(); MAX_DOF];
        if with_jacobian {
            let r = Point3::from(end.translation.vector);
            for (col, joint) in jac.iter_mut().zip(&placed[..self.dof]) {
                let mut t = joint.twist_at(&r);
                for k in 0..3 {
                    t[k] /= self.size;
                }
                *col = t;
            }
        }
        Linearisation {
            e: Vector6::new(dt.x, dt.y, dt.z, dr.x, dr.y, dr.z),
            jac,
        }
    }

    /// The (damped) Gauss–Newton step `(JᵀJ + λ(μ + DAMPING)·I) Δq = Jᵀe`, `μ` an extra
    /// Levenberg–Marquardt damping relative to `max diag(JᵀJ)`.
    #[allow(clippy::needless_range_loop)] // index form of a small dense kernel
    fn step(&self, lin: &Linearisation, mu: f64) -> Option<[f64; MAX_DOF]> {
        let n = self.dof;
        let mut a = [[0.0; MAX_DOF]; MAX_DOF];
        let mut b = [0.0; MAX_DOF];
        let mut scale: f64 = 0.0;
        for i in 0..n {
            for j in 0..=i {
                a[i][j] = lin.jac[i].dot(&lin.jac[j]);
            }
            b[i] = lin.jac[i].dot(&lin.e);
            scale = scale.max(a[i][i]);
        }
        let lambda = scale.max(f64::MIN_POSITIVE) * (mu + DAMPING);
        for (i, row) in a.iter_mut().enumerate().take(n) {
            row[i] += lambda;
        }
        cholesky_solve(&mut a, &mut b, n).then_some(b)
    }

    /// Newton corrector from `q` towards `goal`: `Some` when every iteration contracts and
    /// the residual falls below `tolerance` within [`CORRECTOR_ITERATIONS`].
    fn correct(
        &self,
        q: &[f64; MAX_DOF],
        goal: &Isometry3<f64>,
        tolerance: f64,
    ) -> Option<([f64; MAX_DOF], Linearisation)> {
        let mut q = *q;
        let mut lin = self.linearise(&q, goal, true);
        let mut norm = lin.e.norm();
        for _ in 0..CORRECTOR_ITERATIONS {
            if residual_of(&lin.e) <= tolerance {
                return Some((q, lin));
            }
            let dq = self.step(&lin, 0.0)?;
            let mut next = q;
            for i in 0..self.dof {
                next[i] += dq[i];
            }
            let next_lin = self.linearise(&next, goal, true);
            let next_norm = next_lin.e.norm();
            if next_norm.is_nan() || next_norm > CONTRACTION * norm {
                // Not contracting; accept only a final step that already closes the loop.
                return (residual_of(&next_lin.e) <= tolerance).then_some((next, next_lin));
            }
            (q, lin, norm) = (next, next_lin, next_norm);
        }
        (residual_of(&lin.e) <= tolerance).then_some((q, lin))
    }

    /// Levenberg–Marquardt descent of `‖e‖²` from `q` at `goal` (the least-squares fallback
    /// when the continuation stalls): the final `q` and its linearisation.
    fn descend(
        &self,
        q: &[f64; MAX_DOF],
        goal: &Isometry3<f64>,
        tolerance: f64,
    ) -> ([f64; MAX_DOF], Linearisation) {
        let mut q = *q;
        let mut lin = self.linearise(&q, goal, true);
        let mut mu = 1e-6;
        for _ in 0..DESCENT_ITERATIONS {
            if residual_of(&lin.e) <= tolerance || mu > 1e12 {
                break;
            }
            let Some(dq) = self.step(&lin, mu) else {
                mu *= 10.0;
                continue;
            };
            let mut next = q;
            for i in 0..self.dof {
                next[i] += dq[i];
            }
            let next_lin = self.linearise(&next, goal, true);
            if next_lin.e.norm_squared() < lin.e.norm_squared() {
                (q, lin) = (next, next_lin);
                mu = (mu * 0.1).max(1e-12);
            } else {
                mu *= 10.0;
            }
        }
        (q, lin)
    }
}

/// `‖e_t‖ + ‖e_r‖`.
fn residual_of(e: &Vector6<f64>) -> f64 {
    e.fixed_rows::<3>(0).norm() + e.fixed_rows::<3>(3).norm()
}

/// Solves `A x = b` in place for the symmetric positive definite leading `n×n` block of `a`
/// (lower triangle used) by Cholesky; `false` if `A` is not positive definite.
fn cholesky_solve(a: &mut [[f64; MAX_DOF]; MAX_DOF], b: &mut [f64; MAX_DOF], n: usize) -> bool {
    if !cholesky_factor(a, n) {
        return false;
    }
    cholesky_substitute(a, b, n);
    true
}

/// `A = L Lᵀ` in place (lower triangle of the leading `n×n` block).
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
fn cholesky_factor(a: &mut [[f64; MAX_DOF]; MAX_DOF], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..n {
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
fn cholesky_substitute(l: &[[f64; MAX_DOF]; MAX_DOF], b: &mut [f64; MAX_DOF], n: usize) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// The scale-free rank measure `σ_min / σ_max` of the 6×n matrix with columns `cols`, over
/// its `min(n, 6)` singular values (`√(λ_min/λ_max)` of `JᵀJ`, or of `JJᵀ` when `n > 6`).
pub fn rank_measure(cols: &[Vector6<f64>]) -> f64 {
    // Fixed-size Gram matrices (stack, no allocation) for each column count.
    macro_rules! gram {
        ($n:literal) => {{
            let g = SMatrix::<f64, $n, $n>::from_fn(|i, j| cols[i].dot(&cols[j]));
            ratio(g.symmetric_eigenvalues().as_slice())
        }};
    }
    fn ratio(eig: &[f64]) -> f64 {
        let hi = eig.iter().copied().fold(0.0, f64::max);
        let lo = eig.iter().copied().fold(f64::INFINITY, f64::min);
        if hi > 0.0 && lo.is_finite() {
            (lo.max(0.0) / hi).sqrt()
        } else {
            0.0
        }
    }
    match cols.len() {
        0 => 0.0,
        1 => gram!(1),
        2 => gram!(2),
        3 => gram!(3),
        4 => gram!(4),
        5 => gram!(5),
        6 => gram!(6),
        _ => {
            let g: Matrix6<f64> = cols.iter().map(|c| c * c.transpose()).sum();
            ratio(g.symmetric_eigenvalues().as_slice())
        }
    }
}

/// `P(σ)` between `from` and `to`: linear in position, spherical in orientation.
fn interpolate(from: &Isometry3<f64>, to: &Isometry3<f64>, sigma: f64) -> Isometry3<f64> {
    if sigma >= 1.0 {
        return *to;
    }
    let t = from.translation.vector.lerp(&to.translation.vector, sigma);
    let r = from
        .rotation
        .try_slerp(&to.rotation, sigma, 1e-12)
        // Half-turn apart: no unique path; go straight to the target orientation.
        .unwrap_or(to.rotation);
    Isometry3::from_parts(Translation3::from(t), r)
}

/// Solves one leg's closure for the platform pose `target` on the seed's branch.
///
/// `size` is the model's length scale (m); `settings` the tolerances.
///
/// # Errors
/// [`Error::Unreachable`] when the least-squares residual stays above `settings.tolerance`;
/// [`Error::Singular`] when the closed leg's rank measure is at most
/// `settings.singularity_tolerance`; [`Error::InvalidModel`] for a leg with more than
/// [`MAX_DOF`] joints or a seed of the wrong length.
///
/// # Example
/// ```
/// use nalgebra::Isometry3;
/// use parastiff::Tripteron;
/// use parastiff::kinematics::{chain, ik};
/// let model = Tripteron::default().to_model();
/// let leg = &model.legs()[2];
/// let target = Isometry3::translation(0.3, 0.6, 0.4);
/// let s = ik::solve_leg(leg, &target, model.size(), model.ik_settings())?;
/// let end = chain::forward(leg, s.joints());
/// assert!((end.translation.vector - target.translation.vector).norm() < 1e-12);
/// # Ok::<(), parastiff::Error>(())
/// ```
pub fn solve_leg(
    leg: &LegModel,
    target: &Isometry3<f64>,
    size: f64,
    settings: &IkSettings,
) -> Result<LegSolution> {
    let dof = leg.dof();
    if dof > MAX_DOF || leg.seed.len() != dof {
        return Err(Error::InvalidModel {
            source_name: String::new(),
            path: format!("leg {}", leg.name),
            line: None,
            reason: format!("the IK needs one seed value per joint and at most {MAX_DOF} joints"),
        });
    }
    let closure = Closure { leg, dof, size };
    let tolerance = settings.tolerance;
    let mut q = [0.0; MAX_DOF];
    q[..dof].copy_from_slice(&leg.seed);
    let start = platform_of(leg, &forward(leg, &q));
    let goal_at = |sigma: f64| interpolate(&start, target, sigma) * leg.attach;
    let (mut sigma, mut h) = (0.0, 1.0);
    let mut last = None;
    while sigma < 1.0 && h >= MIN_STEP {
        let next = (sigma + h).min(1.0);
        // Intermediate points only guide the branch: a looser closure is enough there.
        let tol = if next < 1.0 {
            tolerance.max(INTERMEDIATE_TOLERANCE)
        } else {
            tolerance
        };
        match closure.correct(&q, &goal_at(next), tol) {
            Some((solved, lin)) => {
                (q, sigma) = (solved, next);
                last = Some(lin);
                h *= 2.0;
            }
            None => h *= 0.5,
        }
    }
    let lin = match last {
        Some(lin) if sigma >= 1.0 => lin,
        _ => {
            let (best, lin) = closure.descend(&q, &leg_goal(target, leg), tolerance);
            let residual = residual_of(&lin.e);
            if residual.is_nan() || residual > tolerance {
                return Err(Error::Unreachable {
                    leg: leg.name.clone(),
                    residual,
                    tolerance,
                    detail: None,
                });
            }
            q = best;
            lin
        }
    };
    let jac = &lin.jac[..dof];
    if !clearly_regular(jac, settings.singularity_tolerance) {
        let measure = rank_measure(jac);
        if measure.is_nan() || measure <= settings.singularity_tolerance {
            return Err(Error::Singular {
                leg: leg.name.clone(),
                measure,
                tolerance: settings.singularity_tolerance,
                detail: None,
            });
        }
    }
    Ok(LegSolution {
        q,
        dof,
        residual: residual_of(&lin.e),
    })
}

/// A cheap sufficient test of `σ_min/σ_max > tolerance` for `n ≤ 6` columns. For the Gram
/// matrix `G = JᵀJ = L Lᵀ` (Cholesky), `λ_max(G) ≤ tr G` and
/// `1/λ_min(G) = λ_max(G⁻¹) ≤ tr G⁻¹ = ‖L⁻¹‖_F²`, so
/// `1/(tr G · ‖L⁻¹‖_F²) > 4·tolerance²` proves regularity without an eigen-decomposition
/// (`false` means "compute the measure", not "singular"). `L⁻¹` is one triangular
/// inversion (`n³/6` products), cheaper than the `n` full solves `‖G⁻¹‖_F` needs; the bound
/// is weaker by at most `n` on `σ²`, which only sends poses within a few tolerances of the
/// singularity to the exact measure.
#[allow(clippy::needless_range_loop)] // index form of a small dense kernel
fn clearly_regular(cols: &[Vector6<f64>], tolerance: f64) -> bool {
    let n = cols.len();
    if n == 0 || n > 6 {
        return false;
    }
    let mut l = [[0.0; MAX_DOF]; MAX_DOF];
    let mut trace = 0.0;
    for i in 0..n {
        for j in 0..=i {
            l[i][j] = cols[i].dot(&cols[j]);
        }
        trace += l[i][i];
    }
    if !cholesky_factor(&mut l, n) {
        return false;
    }
    // ‖L⁻¹‖_F² column by column: L x = e_k has x_i = 0 for i < k.
    let mut inverse_sq = 0.0;
    let mut x = [0.0; MAX_DOF];
    for k in 0..n {
        for i in k..n {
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

/// The end frame the leg must reach for platform pose `target`: `T(p, R) · attach`.
fn leg_goal(target: &Isometry3<f64>, leg: &LegModel) -> Isometry3<f64> {
    target * leg.attach
}
