//! Inverse kinematics of the planar two-link (2R) chain (paper eqs. 3–7).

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
    /// `fma` each, outside the x86-64-v3 kernel.)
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

    /// [`solve_two_link`] for each target `(x, y)`, in one run-time dispatch: compiled for
    /// x86-64-v3 too, where its exact products are one FMA each.
    pub(crate) fn solve_each<const N: usize>(&self, targets: [(f64, f64); N]) -> [TwoLinkReach; N] {
        pulp::Arch::new().dispatch(SolveEach {
            chain: self,
            targets,
        })
    }

    /// [`solve_two_link`] for the target `(x, y)` (inlined into [`SolveEach`]'s kernel).
    #[inline(always)]
    fn solve(&self, x: f64, y: f64) -> TwoLinkReach {
        let r2 = DoubleDouble::square(x).add(DoubleDouble::square(y));
        let outer = self.stretched.sub(r2); // (l₁+l₂)² − r²
        let inner = r2.sub(self.folded); // r² − (l₁−l₂)²
        if !(outer.value() >= 0.0 && inner.value() >= 0.0) {
            return TwoLinkReach::OutOfReach;
        }
        let two_l1l2 = self.two_l1l2;
        let cos_q2 =
            (r2.sub(self.l1_squared).sub(self.l2_squared).value() / two_l1l2).clamp(-1.0, 1.0);
        let sin_q2 = self.sign * (outer.value().sqrt() * inner.value().sqrt() / two_l1l2);
        let a = r2.add(self.l1_squared).sub(self.l2_squared).value() / self.two_l1;
        let b = self.l2 * sin_q2;
        let norm = product_of_norms(x, y, a, b);
        TwoLinkReach::Reached(TwoLinkSolution {
            cos_q1: (x * a + y * b) / norm,
            sin_q1: (y * a - x * b) / norm,
            cos_q2,
            sin_q2,
        })
    }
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

/// `|(x, y)| · |(a, b)|`: `√((x² + y²)(a² + b²))` (one square root instead of two calls
/// of the C library's `hypot`, several times the cost), or the `hypot` form when the
/// squares overflow or underflow (extreme lengths).
#[inline(always)]
fn product_of_norms(x: f64, y: f64, a: f64, b: f64) -> f64 {
    let squared = (x * x + y * y) * (a * a + b * b);
    if squared.is_normal() {
        squared.sqrt()
    } else {
        x.hypot(y) * a.hypot(b)
    }
}

/// An unevaluated sum `hi + lo` (|lo| ≤ ulp(hi)/2): about 32 significant digits, enough to
/// form differences of squares that cancel all but a few of the leading digits.
#[derive(Debug, Clone, Copy)]
struct DoubleDouble {
    hi: f64,
    lo: f64,
}

impl DoubleDouble {
    /// `v²`, exactly (barring overflow, and underflow of the low part below |v| ≈ 1e-147):
    /// `fma(v, v, −hi)` rounds `v² − hi` once, and it is representable. In the x86-64-v3
    /// build of [`solve_two_link`] that is one instruction; elsewhere a C library call, exact
    /// too. (Dekker's split product, used before, gives the same bits wherever both are exact;
    /// they differ only for lengths below ~1e-147 m.)
    #[inline(always)]
    fn square(v: f64) -> Self {
        let hi = v * v;
        DoubleDouble {
            hi,
            lo: v.mul_add(v, -hi),
        }
    }

    /// `(u + v)²` to double-double accuracy (`u + v` itself carried exactly).
    #[inline(always)]
    fn square_of_sum(u: f64, v: f64) -> Self {
        let (s, e) = crate::msa::refine::two_sum(u, v);
        // (s + e)² = s² + 2se + e², the last term below the double-double precision.
        DoubleDouble::square(s).add_f64(2.0 * s * e)
    }

    #[inline(always)]
    fn add_f64(self, v: f64) -> Self {
        let (s, e) = crate::msa::refine::two_sum(self.hi, v);
        DoubleDouble::normalised(s, e + self.lo)
    }

    #[inline(always)]
    fn add(self, other: Self) -> Self {
        let (s, e) = crate::msa::refine::two_sum(self.hi, other.hi);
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
    fn normalised(hi: f64, lo: f64) -> Self {
        let s = hi + lo;
        DoubleDouble {
            hi: s,
            lo: lo - (s - hi),
        }
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self.hi + self.lo
    }
}
