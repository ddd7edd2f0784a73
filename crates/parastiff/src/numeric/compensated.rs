//! Compensated arithmetic: error-free transformations that carry the rounding error of an
//! operation along, for double-double sums (the MSA refinement's residual, the planar IK).

use crate::numeric::lane::Lane;

/// Knuth's error-free sum: `a + b = s + e` exactly, per lane (the planar IK's double-double
/// arithmetic runs it on four legs at once).
#[inline(always)]
pub(crate) fn two_sum<L: Lane>(a: L, b: L) -> (L, L) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}
