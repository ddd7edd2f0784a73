//! The larger of two numbers in one comparison, for sweeps that catch NaN otherwise.

use crate::numeric::lane::Lane;

/// [`larger`] per lane.
#[inline(always)]
pub(crate) fn larger_lanes<L: Lane>(a: L, b: L) -> L {
    L::select(a.gt(b), a, b)
}

/// The larger of `a` and `b` in one comparison (one `maxsd`; `f64::max`'s NaN rule costs
/// four more instructions). A NaN may be dropped: callers catch NaN otherwise (by sums).
pub(crate) fn larger(a: f64, b: f64) -> f64 {
    if a > b { a } else { b }
}
