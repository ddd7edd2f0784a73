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
/// cos q₂ = (x² + y² − l₁² − l₂²) / (2 l₁ l₂),   sin q₂ = ±√(1 − cos² q₂)
/// q₁ = atan2(y, x) − atan2(l₂ sin q₂, l₁ + l₂ cos q₂)
/// ```
///
/// `q₁` is returned through its cosine and sine, `(x a + y b, y a − x b) / r²` with
/// `a = l₁ + l₂ cos q₂`, `b = l₂ sin q₂` (the same angle, without trigonometric calls).
///
/// # Example
/// ```
/// use parastiff::kinematics::planar::{solve_two_link, Elbow, TwoLinkReach};
/// let TwoLinkReach::Reached(s) = solve_two_link(0.5, 0.5, 0.75, 0.75, Elbow::Positive) else {
///     panic!()
/// };
/// let x = 0.75 * s.q1().cos() + 0.75 * (s.q1() + s.q2()).cos();
/// assert!((x - 0.5).abs() < 1e-12 && s.sin_q2 > 0.0);
/// ```
pub fn solve_two_link(x: f64, y: f64, l1: f64, l2: f64, elbow: Elbow) -> TwoLinkReach {
    let r2 = x * x + y * y;
    let r = r2.sqrt();
    if r > l1 + l2 || r < (l1 - l2).abs() {
        return TwoLinkReach::OutOfReach;
    }
    let c2 = ((r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)).clamp(-1.0, 1.0);
    let s2 = elbow.sign() * (1.0 - c2 * c2).max(0.0).sqrt();
    let (a, b) = (l1 + l2 * c2, l2 * s2);
    TwoLinkReach::Reached(TwoLinkSolution {
        cos_q1: (x * a + y * b) / r2,
        sin_q1: (y * a - x * b) / r2,
        cos_q2: c2,
        sin_q2: s2,
    })
}
