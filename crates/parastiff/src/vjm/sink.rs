//! Where the condensation puts each leg's `K_c`: one leg's matrix, or the lanes of several
//! legs taken from the registers once ([`LegSink`]); the sum of one mechanism's legs ([`Sum`]).

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use nalgebra::Matrix6;

use crate::error::Result;

/// Where [`super::condense::condense_each`] puts each leg's `K_c`.
pub(crate) trait LegSink {
    /// Leg `i`'s `K_c`, or why it failed.
    fn leg(&mut self, i: usize, k: Result<Matrix6<f64>>);

    /// The `K_c` of legs `first..first + count`, condensed together: entry `(r, c)` of leg
    /// `first + j` is `k[6r + c][j]` (taken from the lanes once, not once per leg).
    fn lanes(&mut self, first: usize, count: usize, k: &[[f64; 4]; 36]) {
        for j in 0..count {
            self.leg(first + j, Ok(Matrix6::from_fn(|r, c| k[6 * r + c][j])));
        }
    }
}

/// `K = Σ K_c` in leg order, or the first failing leg's error.
pub(super) struct Sum(pub(super) Result<Matrix6<f64>>);

impl LegSink for Sum {
    fn leg(&mut self, _i: usize, k: Result<Matrix6<f64>>) {
        if let Ok(s) = &mut self.0 {
            match k {
                Ok(k) => *s += k,
                Err(e) => self.0 = Err(e),
            }
        }
    }

    fn lanes(&mut self, _first: usize, count: usize, k: &[[f64; 4]; 36]) {
        if let Ok(s) = &mut self.0 {
            for j in 0..count {
                add_lane(s, k, j);
            }
        }
    }
}

/// `sum += K_c` of lane `j` of `k` (laid out as in [`LegSink::lanes`]).
fn add_lane(sum: &mut Matrix6<f64>, k: &[[f64; 4]; 36], j: usize) {
    for r in 0..6 {
        for c in 0..6 {
            sum[(r, c)] += k[6 * r + c][j];
        }
    }
}
