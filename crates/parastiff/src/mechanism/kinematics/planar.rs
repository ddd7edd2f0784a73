//! Inverse kinematics of the planar two-link (2R) chain (paper eqs. 3–7).

use crate::numeric::compensated::two_sum;
use crate::numeric::lane::Lane;

/// Which of the two elbow solutions to take.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Elbow {
    /// `sin q₂ > 0` (the paper's choice): `((B − C) × (P − B)) · axis > 0`.
    #[default]
    Positive,
    /// `sin q₂ < 0`, the mirror configuration.
    Negative,
}

impl Elbow {
    /// `+1.0` or `−1.0`.
    pub fn sign(self) -> f64 {
        match self {
            Elbow::Positive => 1.0,
            Elbow::Negative => -1.0,
        }
    }
}

/// A planar 2R chain reaching a target: the cosines and sines of its joint angles (the
/// elbow is at `l₁ (cos q₁, sin q₁)`), and how close it is to folding (`sin q₂ → 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoLinkSolution {
    /// `cos q₁`.
    pub cos_q1: f64,
    /// `sin q₁`.
    pub sin_q1: f64,
    /// `cos q₂`.
    pub cos_q2: f64,
    /// `sin q₂` (0 when folded or stretched).
    pub sin_q2: f64,
}

impl TwoLinkSolution {
    /// Shoulder angle `q₁ = atan2(sin q₁, cos q₁)`, rad.
    pub fn q1(&self) -> f64 {
        self.sin_q1.atan2(self.cos_q1)
    }

    /// Elbow angle `q₂ = atan2(sin q₂, cos q₂)` (eq. 5), rad.
    pub fn q2(&self) -> f64 {
        self.sin_q2.atan2(self.cos_q2)
    }
}

/// Where a target lies for a planar 2R chain with links `l1`, `l2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TwoLinkReach {
    /// Reachable, with its solution.
    Reached(TwoLinkSolution),
    /// Outside `[|l₁ − l₂|, l₁ + l₂]`.
    OutOfReach,
}

/// Solves `x = l₁ cos q₁ + l₂ cos(q₁+q₂)`, `y = l₁ sin q₁ + l₂ sin(q₁+q₂)` on the chosen branch:
///
/// ```text
/// cos q₂ = (r² − l₁² − l₂²) / (2 l₁ l₂)
/// sin q₂ = ±√([(l₁+l₂)² − r²] · [r² − (l₁−l₂)²]) / (2 l₁ l₂)
/// q₁ = atan2(y, x) − atan2(b, a),  a = (r² + l₁² − l₂²) / (2 l₁) = l₁ + l₂ cos q₂,  b = l₂ sin q₂
/// ```
///
/// with `r² = x² + y²`. Near a folded or stretched chain `√(1 − cos² q₂)` would lose half the
/// digits (its relative error grows like `ε / sin² q₂`), so the two factored differences, and
/// `a`, are evaluated in double-double arithmetic from the inputs: `sin q₂`, `a` and `b` keep a
/// relative error of a few ulps down to the fold. `q₁` is returned through its cosine and
/// sine, `(x a + y b, y a − x b) / (|(x, y)| |(a, b)|)` (the same angle, without trigonometric
/// calls; `|(a, b)| = r` exactly in real arithmetic).
///
/// # Example
/// ```
/// use parastiff::kinematics::planar::{solve_two_link, Elbow, TwoLinkReach};
/// let TwoLinkReach::Reached(s) = solve_two_link(0.5, 0.5, 0.75, 0.75, Elbow::Positive) else {
///     panic!()
/// };
/// let x = 0.75 * s.q1().cos() + 0.75 * (s.q1() + s.q2()).cos();
/// assert!((x - 0.5).abs() < 1e-12 && s.sin_q2 > 0.0);
/// // 1e-9 m inside the stretched boundary: sin q₂ to full precision (40-digit reference
/// // 7.30296772944151906e-5; √(1 − cos² q₂) is off by 8e-10 relative here).
/// const REF: f64 = 7.302967729441519e-5;
/// let TwoLinkReach::Reached(s) = solve_two_link(1.5 - 1e-9, 0.0, 0.75, 0.75, Elbow::Positive) else {
///     panic!()
/// };
/// assert!((s.sin_q2 / REF - 1.0).abs() < 1e-15);
/// ```
pub fn solve_two_link(x: f64, y: f64, l1: f64, l2: f64, elbow: Elbow) -> TwoLinkReach {
    let [reach] = TwoLinkChain::new(l1, l2, elbow).solve_each([(x, y)]);
    reach
}

/// A planar 2R chain (links `l₁`, `l₂`, one elbow branch) with the terms of
/// [`solve_two_link`] that depend only on the chain, formed once: a mechanism that solves
/// the same chain at every pose keeps one (the per-target arithmetic, and so every bit of the
/// solution, is [`solve_two_link`]'s).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TwoLinkChain {
    /// `l₂`, m.
    l2: f64,
    /// [`Elbow::sign`] of the branch.
    sign: f64,
    /// `2 l₁ l₂`.
    two_l1l2: f64,
    /// `2 l₁`.
    two_l1: f64,
    /// `(l₁ + l₂)²`, double-double.
    stretched: DoubleDouble,
    /// `(l₁ − l₂)²`, double-double.
    folded: DoubleDouble,
    /// `l₁²`, double-double.
    l1_squared: DoubleDouble,
    /// `l₂²`, double-double.
    l2_squared: DoubleDouble,
}

impl TwoLinkChain {
    /// The chain with links `l1`, `l2` on branch `elbow`. (Its squares are exact: a C library
    /// `fma` each, outside the x86-64-v3 kernels.)
    pub(crate) fn new(l1: f64, l2: f64, elbow: Elbow) -> Self {
        TwoLinkChain {
            l2,
            sign: elbow.sign(),
            two_l1l2: 2.0 * l1 * l2,
            two_l1: 2.0 * l1,
            stretched: DoubleDouble::square_of_sum(l1, l2),
            folded: DoubleDouble::square_of_sum(l1, -l2),
            l1_squared: DoubleDouble::square(l1),
            l2_squared: DoubleDouble::square(l2),
        }
    }

    /// [`solve_two_link`] for each target `(x, y)`, in one run-time dispatch: several targets
    /// in the four lanes of an AVX2 register where the CPU has it (lane `i` is bit for bit the
    /// one-target solution: the same IEEE operations), else one by one, compiled for
    /// x86-64-v3 too (its exact products one FMA each).
    #[inline(always)]
    pub(crate) fn solve_each<const N: usize>(&self, targets: [(f64, f64); N]) -> [TwoLinkReach; N] {
        #[cfg(target_arch = "x86_64")]
        if N > 1
            && let Some(simd) = pulp::x86::V3::try_new()
        {
            return pulp::Simd::vectorize(
                simd,
                SolveInLanes {
                    simd,
                    chain: self,
                    targets,
                },
            );
        }
        pulp::Arch::new().dispatch(SolveEach {
            chain: self,
            targets,
        })
    }

    /// [`solve_two_link`] for the target `(x, y)` (inlined into the kernels).
    #[inline(always)]
    fn solve(&self, x: f64, y: f64) -> TwoLinkReach {
        let parts = self.parts((), x, y);
        if !parts.reached {
            return TwoLinkReach::OutOfReach;
        }
        let (squared, normal) = squared_norms(x, y, parts.a, parts.b);
        // `|(x, y)| · |(a, b)|` by one square root, or by the C library's `hypot` (several
        // times the cost) when the squares overflow or underflow (extreme lengths).
        let norm = if normal {
            squared.sqrt()
        } else {
            x.hypot(y) * parts.a.hypot(parts.b)
        };
        let (cos_q1, sin_q1) = parts.shoulder(x, y, norm);
        TwoLinkReach::Reached(TwoLinkSolution {
            cos_q1,
            sin_q1,
            cos_q2: parts.cos_q2,
            sin_q2: parts.sin_q2,
        })
    }

    /// Everything of the solution at the target `(x, y)` but `q₁` (per lane).
    #[inline(always)]
    fn parts<T: PlanarLane>(&self, token: T::Token, x: T, y: T) -> Parts<T> {
        let r2 = DoubleDouble::square(x).add(DoubleDouble::square(y));
        let outer = self.stretched.splat(token).sub(r2); // (l₁+l₂)² − r²
        let inner = r2.sub(self.folded.splat(token)); // r² − (l₁−l₂)²
        let reached = T::and(non_negative(outer.value()), non_negative(inner.value()));
        let (l1_squared, l2_squared) = (self.l1_squared.splat(token), self.l2_squared.splat(token));
        let two_l1l2 = T::splat(token, self.two_l1l2);
        let cos_q2 = clamp_unit(r2.sub(l1_squared).sub(l2_squared).value() / two_l1l2);
        let sin_q2 =
            T::splat(token, self.sign) * (outer.value().sqrt() * inner.value().sqrt() / two_l1l2);
        let a = r2.add(l1_squared).sub(l2_squared).value() / T::splat(token, self.two_l1);
        Parts {
            reached,
            cos_q2,
            sin_q2,
            a,
            b: T::splat(token, self.l2) * sin_q2,
        }
    }
}

/// The solution at a target but the shoulder angle, and whether the target is in reach
/// (per lane; the numbers of a lane out of reach are meaningless).
struct Parts<T: Lane> {
    reached: T::Mask,
    cos_q2: T,
    sin_q2: T,
    /// `a = (r² + l₁² − l₂²) / (2 l₁)`.
    a: T,
    /// `b = l₂ sin q₂`.
    b: T,
}

impl<T: Lane> Parts<T> {
    /// `(cos q₁, sin q₁) = (x a + y b, y a − x b) / norm`, `norm = |(x, y)| |(a, b)|`.
    #[inline(always)]
    fn shoulder(&self, x: T, y: T, norm: T) -> (T, T) {
        let (a, b) = (self.a, self.b);
        ((x * a + y * b) / norm, (y * a - x * b) / norm)
    }
}

/// `(x² + y²)(a² + b²)`, and whether it is a normal number (neither overflowed nor
/// underflowed; it is never negative, so normal means `MIN_POSITIVE ≤ · < ∞`), per lane.
#[inline(always)]
fn squared_norms<T: Lane>(x: T, y: T, a: T, b: T) -> (T, T::Mask) {
    const LARGEST_SUBNORMAL: f64 = f64::from_bits(0x000F_FFFF_FFFF_FFFF);
    let squared = (x * x + y * y) * (a * a + b * b);
    let token = x.token();
    let normal = T::and(
        squared.gt(T::splat(token, LARGEST_SUBNORMAL)),
        T::splat(token, f64::INFINITY).gt(squared),
    );
    (squared, normal)
}

/// `v ≥ 0` per lane (false for NaN: [`Lane::max`] with `−∞` replaces a NaN by `−∞`).
#[inline(always)]
fn non_negative<T: Lane>(v: T) -> T::Mask {
    let token = v.token();
    T::not(T::splat(token, 0.0).gt(v.max(T::splat(token, f64::NEG_INFINITY))))
}

/// [`f64::clamp`]`(v, −1, 1)` per lane (a NaN stays NaN).
#[inline(always)]
fn clamp_unit<T: Lane>(v: T) -> T {
    let token = v.token();
    let (low, high) = (T::splat(token, -1.0), T::splat(token, 1.0));
    T::select(low.gt(v), low, T::select(v.gt(high), high, v))
}

/// [`TwoLinkChain::solve_each`]'s arguments, for [`pulp`]'s run-time dispatch.
struct SolveEach<'a, const N: usize> {
    chain: &'a TwoLinkChain,
    targets: [(f64, f64); N],
}

impl<const N: usize> pulp::WithSimd for SolveEach<'_, N> {
    type Output = [TwoLinkReach; N];

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> [TwoLinkReach; N] {
        // A loop, not a closure: closures are not compiled with the kernel's target features.
        let mut out = [TwoLinkReach::OutOfReach; N];
        for (reach, &(x, y)) in out.iter_mut().zip(&self.targets) {
            *reach = self.chain.solve(x, y);
        }
        out
    }
}

/// [`TwoLinkChain::solve_each`]'s arguments for the AVX2 kernel: four targets per pass.
#[cfg(target_arch = "x86_64")]
struct SolveInLanes<'a, const N: usize> {
    simd: pulp::x86::V3,
    chain: &'a TwoLinkChain,
    targets: [(f64, f64); N],
}

#[cfg(target_arch = "x86_64")]
impl<const N: usize> pulp::NullaryFnOnce for SolveInLanes<'_, N> {
    type Output = [TwoLinkReach; N];

    #[inline(always)]
    fn call(self) -> [TwoLinkReach; N] {
        let mut out = [TwoLinkReach::OutOfReach; N];
        for (reaches, targets) in out.chunks_mut(4).zip(self.targets.chunks(4)) {
            solve_four(self.simd, self.chain, targets, reaches);
        }
        out
    }
}

/// Up to four targets in the lanes of one AVX2 register (unused lanes solve `(0, 0)`). A
/// lane out of reach, or whose norms overflow or underflow, is solved alone: its error, or
/// its `hypot` form, is the one-target path's.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn solve_four(
    simd: pulp::x86::V3,
    chain: &TwoLinkChain,
    targets: &[(f64, f64)],
    reaches: &mut [TwoLinkReach],
) {
    use crate::numeric::lane::Lanes4;
    let (mut xs, mut ys) = ([0.0; 4], [0.0; 4]);
    for (i, &(x, y)) in targets.iter().enumerate() {
        (xs[i], ys[i]) = (x, y);
    }
    let (x, y) = (Lanes4::from_lanes(simd, xs), Lanes4::from_lanes(simd, ys));
    let parts = chain.parts(simd, x, y);
    let (squared, normal) = squared_norms(x, y, parts.a, parts.b);
    let solved = Lanes4::and(parts.reached, normal);
    let (cos_q1, sin_q1) = parts.shoulder(x, y, squared.sqrt());
    let (cos_q1, sin_q1) = (cos_q1.to_lanes(), sin_q1.to_lanes());
    let (cos_q2, sin_q2) = (parts.cos_q2.to_lanes(), parts.sin_q2.to_lanes());
    for (i, reach) in reaches.iter_mut().enumerate() {
        *reach = if Lanes4::holds(solved, i) {
            TwoLinkReach::Reached(TwoLinkSolution {
                cos_q1: cos_q1[i],
                sin_q1: sin_q1[i],
                cos_q2: cos_q2[i],
                sin_q2: sin_q2[i],
            })
        } else {
            chain.solve(xs[i], ys[i])
        };
    }
}

/// The lanes the planar solve runs on: a [`Lane`] with the exact error of a square.
trait PlanarLane: Lane {
    /// `v² − hi` exactly, for `hi = v · v` rounded (representable): `fma(v, v, −hi)`, one
    /// instruction per lane in the x86-64-v3 kernels, a C library call (exact too)
    /// elsewhere. (Dekker's split product, used before, gives the same bits wherever both
    /// are exact; they differ only for lengths below ~1e-147 m.)
    fn square_error(self, hi: Self) -> Self;
}

impl PlanarLane for f64 {
    #[inline(always)]
    fn square_error(self, hi: f64) -> f64 {
        self.mul_add(self, -hi)
    }
}

#[cfg(target_arch = "x86_64")]
impl PlanarLane for crate::numeric::lane::Lanes4 {
    #[inline(always)]
    fn square_error(self, hi: Self) -> Self {
        let (v, h) = (self.to_lanes(), hi.to_lanes());
        let mut e = [0.0; 4];
        for i in 0..4 {
            e[i] = v[i].square_error(h[i]);
        }
        Self::from_lanes(self.token(), e)
    }
}

/// An unevaluated sum `hi + lo` (|lo| ≤ ulp(hi)/2) per lane: about 32 significant digits,
/// enough to form differences of squares that cancel all but a few of the leading digits.
#[derive(Debug, Clone, Copy)]
struct DoubleDouble<T = f64> {
    hi: T,
    lo: T,
}

impl DoubleDouble {
    /// `(u + v)²` to double-double accuracy (`u + v` itself carried exactly).
    fn square_of_sum(u: f64, v: f64) -> Self {
        let (s, e) = two_sum(u, v);
        // (s + e)² = s² + 2se + e², the last term below the double-double precision.
        DoubleDouble::square(s).add_f64(2.0 * s * e)
    }

    fn add_f64(self, v: f64) -> Self {
        let (s, e) = two_sum(self.hi, v);
        DoubleDouble::normalised(s, e + self.lo)
    }

    /// This value in every lane.
    #[inline(always)]
    fn splat<T: Lane>(self, token: T::Token) -> DoubleDouble<T> {
        DoubleDouble {
            hi: T::splat(token, self.hi),
            lo: T::splat(token, self.lo),
        }
    }
}

impl<T: PlanarLane> DoubleDouble<T> {
    /// `v²`, exactly (barring overflow, and underflow of the low part below |v| ≈ 1e-147).
    #[inline(always)]
    fn square(v: T) -> Self {
        let hi = v * v;
        DoubleDouble {
            hi,
            lo: v.square_error(hi),
        }
    }

    #[inline(always)]
    fn add(self, other: Self) -> Self {
        let (s, e) = two_sum(self.hi, other.hi);
        DoubleDouble::normalised(s, e + self.lo + other.lo)
    }

    #[inline(always)]
    fn sub(self, other: Self) -> Self {
        self.add(DoubleDouble {
            hi: -other.hi,
            lo: -other.lo,
        })
    }

    #[inline(always)]
    fn normalised(hi: T, lo: T) -> Self {
        let s = hi + lo;
        DoubleDouble {
            hi: s,
            lo: lo - (s - hi),
        }
    }

    #[inline(always)]
    fn value(self) -> T {
        self.hi + self.lo
    }
}

#[cfg(test)]
mod tests;
