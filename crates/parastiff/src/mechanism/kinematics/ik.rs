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
//! corrector (Gauss–Newton steps `(JᵀJ + λI) Δq = Jᵀẽ`, tiny `λ` for rank-deficient chains)
//! must contract its error at every iteration (`‖ẽ‖` at most halved), otherwise the step
//! is halved and retried from the last converged point (whose solution is the predictor).
//! The corrector's error `ẽ = [e_t; 2 sin(θ/2) n]` (for `e_r = θ n`) has the zero and the
//! derivative there of `e` but needs no `atan2`; a point is accepted only on the exact
//! residual `‖e_t‖ + ‖e_r‖ ≤ tolerance` (which `ẽ` bounds from below, so only candidates pay
//! for it), and that is the residual returned.
//! Every pose starts from the seed, so a result never depends on other poses, the chunking
//! or the thread count.
//!
//! **Branch invariant.** Near a fold (where `J` loses rank and two branches meet: a spherical
//! RRR leg's three axes coplanar, a stretched elbow, a RUS crank tangent to its rod's sphere)
//! the two branches' solutions are close, and a corrector started far away (the full step from
//! the seed) can close the leg, regular, on the other one. So every corrector result that moved
//! from its start must keep the orientation of a reference point on the seed's branch — the
//! seed for the full step and for a closed-form start's polish, then the last regular
//! continuation point (a step starts there, so the continuation carries the branch point by
//! point): with `J₀` the reference's twists, `det(J₀ᵀ J(q)) > 0` (`gram::same_orientation`;
//! with the thin QR `J₀ = Q R`, `sign det(Qᵀ J(q)) = sign det R`). For six joints this is
//! `sign det J = sign det J₀`; for a spherical RRR leg the sign of `det[u w v]` of its three
//! axes; for a planar leg its elbow. A result that fails is not converged: the step is halved,
//! so the continuation follows the seed's branch up to its fold. The least-squares descent
//! refuses steps onto another branch as it refuses steps that do not descend. The IK thus
//! returns the seed's branch or an error, never the other branch: [`Error::Unreachable`] when
//! the seed's branch does not reach the target along the path (beyond its fold, or a path
//! through a fold point: the residual is the smallest found on the branch),
//! [`Error::Singular`] when its solution is within the singularity tolerance. A singular
//! result passes the test (its orientation is rounding; it has no branch, and is reported as
//! singular), and every result does for a seed that is itself singular (no branch to keep)
//! or a leg of more than six joints (a self-motion, no discrete branches). For fewer than six
//! joints `J`'s column space may turn between a far seed and the target; the test may then
//! refuse a full step on the seed's branch, which only costs continuation steps. The test is
//! one `n×n` product and elimination per closed corrector result, on the stack; an
//! unpolished closed-form start is on the seed's branch by construction (its signs imply the
//! seed's orientation; a test checks it) and is not tested.
//!
//! **Planar legs** (three revolutes about one coordinate axis of their current frames, at
//! most one prismatic joint along it: the Tripteron's legs) and **strut legs** (universal,
//! prismatic strut, spherical: the Gough–Stewart platform's) first try a closed-form start
//! on the seed's branch (elbow; strut, universal and spherical signs), closed by the same
//! corrector to the same tolerance; only if that fails do they take the continuation. The two
//! give the same solution except where the straight path passes through a fold point
//! (possible outside a Tripteron's unit cube, through a leg's folded configuration): there
//! the continuation cannot keep the seed's elbow and reports the pose unreachable, while the
//! start keeps the seed's elbow, as the closed-form [`Tripteron`](crate::Tripteron) does (a
//! test compares both over a grid). If the continuation stalls, a damped
//! (Levenberg–Marquardt) least-squares descent of `‖e‖²` at the target on the seed's branch
//! gives the residual reported by [`Error::Unreachable`].
//!
//! **Singularity.** At the solution the scale-free measure `σ_min / σ_max` of `J` (its
//! `min(n, 6)` singular values) must exceed the singularity tolerance, otherwise
//! [`Error::Singular`].
//!
//! **Cost.** A leg is compiled for its joint count as a constant (0 to 6; larger legs padded
//! to [`MAX_DOF`]) so that the kernels unroll: fixed items folded between joints, rotations
//! as 3×3 matrices, a short `sin`/`cos` path. A [`Model`](crate::Model) compiles its legs
//! once, with the seed's evaluation and Gauss–Newton factor (pose-independent, so a pose's
//! result is the same bits as [`solve_leg`]'s, which compiles afresh). The corrector's
//! iterates alternate between two stack slots; no allocation per pose.

mod closure;
mod gram;
mod kernels;
mod planar_start;
mod settings;
pub(crate) mod sincos;
mod start;
mod strut_start;
#[cfg(test)]
mod tests;

use nalgebra::{Isometry3, Matrix6, SMatrix, Translation3, Vector6};

pub(crate) use self::closure::Frame;
use self::closure::{CompiledLeg, Evaluation};
use self::kernels::LegKernel;
pub(crate) use self::kernels::{LegKernels, Placement};
use super::chain::platform_of;
use crate::error::{Error, Result};
use crate::mechanism::kinematics::leg_model::LegModel;

pub use settings::IkSettings;

/// The most joint DOF a leg may have for the numerical IK.
pub const MAX_DOF: usize = 12;

/// The corrector's slot number of the seed (the others are 0 and 1).
const SEED: usize = 2;
/// Corrector iterations before a continuation step is declared failed.
const CORRECTOR_ITERATIONS: usize = 12;
/// A corrector iteration must reduce its Newton error `‖ẽ‖` to at most this fraction.
const CONTRACTION: f64 = 0.5;
/// Smallest continuation step before the continuation gives up.
const MIN_STEP: f64 = 1.0 / 4096.0;
/// Iterations of the final least-squares descent when the continuation stalls.
const DESCENT_ITERATIONS: usize = 200;
/// Closure accepted at intermediate continuation points.
const INTERMEDIATE_TOLERANCE: f64 = 1e-8;

/// `[sin qᵢ, cos qᵢ]` of each revolute joint of a solution (chain order; other entries
/// unspecified), as the IK's evaluation of it computed them ([`sincos::sin_cos`]): placing
/// the leg turns its frames by them instead of computing them again (the same bits).
pub(crate) type Turns = [[f64; 2]; MAX_DOF];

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

/// One leg's closure problem, compiled for `N` joints (the leg's `dof` and padding).
struct Solver<'a, const N: usize> {
    leg: &'a LegModel,
    compiled: &'a CompiledLeg<N>,
    seed: &'a Point<N>,
    /// The Gauss–Newton factor at the seed ([`gram::Factor::new`] of its twists); borrowed
    /// from the kernel (a copy per solve was a `memcpy` of up to 296 bytes).
    seed_factor: Option<&'a gram::Factor<N>>,
    /// The closed-form start of a leg of a recognised shape ([`start`]).
    start: Option<&'a start::Start>,
    /// The rank measure of the seed's twists (NaN: no branch test, a padded leg).
    seed_measure: f64,
    dof: usize,
}

/// The branch a corrector's result must keep: the orientation of the twists `from` of a
/// regular point on the seed's branch (`None`: nothing to keep, the seed being singular or
/// the leg redundant), unless the result itself is singular (see the module documentation).
#[derive(Clone, Copy)]
struct Branch<'a, const N: usize> {
    from: Option<&'a [Vector6<f64>; N]>,
    singularity_tolerance: f64,
}

/// A joint vector with its evaluation. Every point is written as a pair (`q`, then the
/// evaluation of that `q`), never one without the other: the solution's `at.turns` are handed
/// to the leg's placement as the `[sin, cos]` of its joint values (`Solver::finish` checks
/// this in debug builds), so an evaluation left from another `q` would place the leg wrongly.
#[derive(Debug, Clone, Copy)]
struct Point<const N: usize> {
    q: [f64; N],
    at: Evaluation<N>,
}

impl<const N: usize> Point<N> {
    /// A placeholder (zeros) for a corrector slot.
    #[inline(always)]
    fn blank() -> Self {
        Point {
            q: [0.0; N],
            at: Evaluation::blank(),
        }
    }
}

impl<const N: usize> Solver<'_, N> {
    /// `q` evaluated.
    fn point(&self, q: [f64; N]) -> Point<N> {
        Point {
            q,
            at: self.compiled.evaluate(&q),
        }
    }

    /// `q + Δq` evaluated.
    fn moved(&self, from: &Point<N>, dq: &[f64; N]) -> Point<N> {
        self.point(sum(&from.q, dq))
    }

    /// The point in slot `i`: `pts[0]`, `pts[1]` or the seed ([`SEED`]).
    fn slot<'p>(&'p self, pts: &'p [Point<N>; 2], i: usize) -> &'p Point<N> {
        if i == SEED { self.seed } else { &pts[i] }
    }

    /// Newton corrector from slot `cur` towards `goal`: `Some` (the slot of the solution and
    /// its exact residual) when every iteration contracts the Newton error, the residual
    /// falls below `tolerance` within [`CORRECTOR_ITERATIONS`] and the solution keeps
    /// `branch` (a solution that moved from the start; the start keeps its own); otherwise
    /// `None` with slot `cur` as it was. The iterates alternate between `pts[0]` and `pts[1]`
    /// (no copies; the seed's slot is never written).
    #[inline(never)] // one body per N, called from the continuation loop
    fn correct(
        &self,
        pts: &mut [Point<N>; 2],
        cur: usize,
        goal: &Frame,
        tolerance: f64,
        branch: Branch<'_, N>,
    ) -> Option<(usize, f64)> {
        let start = self.slot(pts, cur).q;
        let mut here = cur;
        let mut miss = self.slot(pts, here).at.misclosure(goal);
        let mut norm = miss.newton().norm();
        // The closed point: its slot, residual and whether it moved from the start.
        let mut closed = None;
        let mut moved = false;
        for _ in 0..CORRECTOR_ITERATIONS {
            if let Some(residual) = miss.accepted(tolerance) {
                closed = Some((here, residual, moved));
                break;
            }
            let from = self.slot(pts, here);
            // The seed's factor is model data; any other point's is formed here.
            let fresh;
            let factor = match here {
                SEED => self.seed_factor,
                _ => {
                    fresh = gram::Factor::new(&from.at.jac, 0.0);
                    fresh.as_ref()
                }
            };
            let Some(factor) = factor else {
                break;
            };
            let dq = factor.step(&from.at.jac, miss.newton());
            let q = sum(&from.q, &dq);
            let next = if here == 0 { 1 } else { 0 };
            pts[next].q = q;
            self.compiled.evaluate_into(&q, &mut pts[next].at);
            let next_miss = pts[next].at.misclosure(goal);
            let next_norm = next_miss.newton().norm();
            if next_norm.is_nan() || next_norm > CONTRACTION * norm {
                // Not contracting; accept only a final step that already closes the loop.
                closed = next_miss.accepted(tolerance).map(|r| (next, r, true));
                break;
            }
            (here, miss, norm, moved) = (next, next_miss, next_norm, true);
        }
        let closed = closed.or_else(|| miss.accepted(tolerance).map(|r| (here, r, moved)));
        if let Some((solved, residual, moved)) = closed
            && (!moved || self.keeps(branch, &self.slot(pts, solved).at.jac))
        {
            return Some((solved, residual));
        }
        // Failed: restore the start if an iterate overwrote its slot (same q, same bits).
        if cur != SEED && pts[cur].q != start {
            pts[cur] = self.point(start);
        }
        None
    }

    /// Whether a closed point with twists `jac` keeps `branch`: the orientation of
    /// `branch.from` on its column space ([`gram::same_orientation`]), or no branch to keep
    /// (the point singular within the singularity tolerance, which [`finish`](Self::finish)
    /// reports for a solution; the test is for regular points).
    fn keeps(&self, branch: Branch<'_, N>, jac: &[Vector6<f64>; N]) -> bool {
        match branch.from {
            None => true,
            Some(from) => {
                gram::same_orientation(from, jac)
                    || self.singular(jac, branch.singularity_tolerance).is_some()
            }
        }
    }

    /// Levenberg–Marquardt descent of `‖e‖²` (the exact residual vector) from `start` at
    /// `goal` (the least-squares fallback when the continuation stalls), every step keeping
    /// `branch` (a step onto another branch is refused like one that does not descend): the
    /// final point and its residual.
    fn descend(
        &self,
        start: &Point<N>,
        goal: &Frame,
        tolerance: f64,
        branch: Branch<'_, N>,
    ) -> (Point<N>, f64) {
        let mut here = *start;
        let mut miss = here.at.misclosure(goal);
        let mut mu = 1e-6;
        for _ in 0..DESCENT_ITERATIONS {
            if miss.residual() <= tolerance || mu > 1e12 {
                break;
            }
            let e = miss.exact();
            let Some(dq) = gram::step(&here.at.jac, &e, mu) else {
                mu *= 10.0;
                continue;
            };
            let next = self.moved(&here, &dq);
            let next_miss = next.at.misclosure(goal);
            if next_miss.exact().norm_squared() < e.norm_squared()
                && self.keeps(branch, &next.at.jac)
            {
                (here, miss) = (next, next_miss);
                mu = (mu * 0.1).max(1e-12);
            } else {
                mu *= 10.0;
            }
        }
        (here, miss.residual())
    }

    /// The continuation from the seed to `target`, then the singularity test
    /// (see [`solve_leg`]).
    fn solve(
        &self,
        target: &Isometry3<f64>,
        settings: &IkSettings,
        turns: &mut Turns,
    ) -> Result<LegSolution> {
        let (leg, tolerance) = (self.leg, settings.tolerance);
        let seed = self.seed;
        let goal = leg_goal(target, leg);
        // The seed's branch, if the seed has one (is regular).
        let seed_branch = Branch {
            from: (self.seed_measure > settings.singularity_tolerance).then_some(&seed.at.jac),
            singularity_tolerance: settings.singularity_tolerance,
        };
        // A recognised leg's closed-form start on the seed's branch, if the corrector closes it.
        if let Some(q) = self.start.and_then(|s| s.guess::<N>(&goal)) {
            let frame = Frame::of(&goal);
            // The corrector's first test, on the start evaluated in place (a closed-form start
            // usually closes the leg already): no second slot unless the corrector must run.
            let mut first = Point::blank();
            first.q = q;
            self.compiled.evaluate_into(&q, &mut first.at);
            if let Some(residual) = first.at.misclosure(&frame).accepted(tolerance) {
                return self.finish(&first, residual, settings, turns);
            }
            // The start is on the seed's branch by construction; so must its polished form be.
            let mut pts = [first, Point::blank()];
            if let Some((solved, residual)) =
                self.correct(&mut pts, 0, &frame, tolerance, seed_branch)
            {
                return self.finish(&pts[solved], residual, settings, turns);
            }
        }
        // P₀ = F(seed) · attach⁻¹, needed only when the full step fails.
        let mut start = None;
        let mut goal_at = |sigma: f64| {
            if sigma >= 1.0 {
                return Frame::of(&goal);
            }
            let from = *start.get_or_insert_with(|| platform_of(leg, &seed.at.end.to_isometry()));
            Frame::of(&(interpolate(&from, target, sigma) * leg.attach))
        };
        let mut pts = [Point::blank(), Point::blank()];
        let mut cur = SEED;
        let (mut sigma, mut h) = (0.0, 1.0);
        let mut closed = None;
        // The twists of the last regular continuation point, whose branch the next steps keep
        // (the seed's until then).
        let mut carried: Option<[Vector6<f64>; N]> = None;
        while sigma < 1.0 && h >= MIN_STEP {
            let next = (sigma + h).min(1.0);
            // Intermediate points only guide the branch: a looser closure is enough there.
            let tol = if next < 1.0 {
                tolerance.max(INTERMEDIATE_TOLERANCE)
            } else {
                tolerance
            };
            let branch = Branch {
                from: carried.as_ref().or(seed_branch.from),
                ..seed_branch
            };
            match self.correct(&mut pts, cur, &goal_at(next), tol, branch) {
                Some((solved, residual)) => {
                    (cur, sigma) = (solved, next);
                    closed = Some(residual);
                    h *= 2.0;
                    let jac = &self.slot(&pts, solved).at.jac;
                    if sigma < 1.0
                        && seed_branch.from.is_some()
                        && self.singular(jac, settings.singularity_tolerance).is_none()
                    {
                        carried = Some(*jac);
                    }
                }
                None => h *= 0.5,
            }
        }
        let mut here = self.slot(&pts, cur);
        let best;
        let residual = match closed {
            Some(residual) if sigma >= 1.0 => residual,
            _ => {
                let residual;
                let branch = Branch {
                    from: carried.as_ref().or(seed_branch.from),
                    ..seed_branch
                };
                (best, residual) = self.descend(here, &goal_at(1.0), tolerance, branch);
                if residual.is_nan() || residual > tolerance {
                    return Err(Error::Unreachable {
                        leg: leg.name.clone(),
                        residual,
                        tolerance,
                        detail: None,
                    });
                }
                here = &best;
                residual
            }
        };
        self.finish(here, residual, settings, turns)
    }

    /// The solution `here` (closed with `residual`) after the singularity test, with its
    /// joints' `turns`.
    fn finish(
        &self,
        here: &Point<N>,
        residual: f64,
        settings: &IkSettings,
        turns: &mut Turns,
    ) -> Result<LegSolution> {
        self.check_regular(&here.at.jac, settings.singularity_tolerance)?;
        debug_assert!(
            self.compiled.evaluate(&here.q).turns[..self.dof]
                .iter()
                .zip(&here.at.turns[..self.dof])
                .all(|(a, b)| a.map(f64::to_bits) == b.map(f64::to_bits)),
            "a solution's turns are not those of its joint values"
        );
        let mut q = [0.0; MAX_DOF];
        q[..self.dof].copy_from_slice(&here.q[..self.dof]);
        turns[..self.dof].copy_from_slice(&here.at.turns[..self.dof]);
        Ok(LegSolution {
            q,
            dof: self.dof,
            residual,
        })
    }

    /// [`Error::Singular`] unless the rank measure of the (unpadded) twists exceeds
    /// `tolerance`.
    fn check_regular(&self, jac: &[Vector6<f64>; N], tolerance: f64) -> Result<()> {
        match self.singular(jac, tolerance) {
            None => Ok(()),
            Some(measure) => Err(Error::Singular {
                leg: self.leg.name.clone(),
                measure,
                tolerance,
                detail: None,
            }),
        }
    }

    /// The rank measure of the (unpadded) twists if it is at most `tolerance` (or NaN).
    fn singular(&self, jac: &[Vector6<f64>; N], tolerance: f64) -> Option<f64> {
        if self.dof == N && gram::clearly_regular(jac, tolerance) {
            return None;
        }
        let measure = rank_measure(&jac[..self.dof]);
        (measure.is_nan() || measure <= tolerance).then_some(measure)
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

/// `a + b`, written out (`array::from_fn` is not always inlined into the corrector).
#[inline]
fn sum<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    let mut out = *a;
    for (o, d) in out.iter_mut().zip(b) {
        *o += d;
    }
    out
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

/// Solves one leg's closure for the platform pose `target` on the seed's branch (see the
/// module documentation: never on another branch).
///
/// `size` is the model's length scale (m); `settings` the tolerances.
///
/// # Errors
/// [`Error::Unreachable`] when the least-squares residual on the seed's branch stays above
/// `settings.tolerance`;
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
    LegKernel::new(leg, size)?.solve(leg, target, settings)
}

/// The end frame the leg must reach for platform pose `target`: `T(p, R) · attach`.
fn leg_goal(target: &Isometry3<f64>, leg: &LegModel) -> Isometry3<f64> {
    target * leg.attach
}
