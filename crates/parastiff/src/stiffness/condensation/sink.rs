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

    // Inlined into the kernel's dispatched code, so that the lanes are added in AVX2 there.
    #[inline(always)]
    fn lanes(&mut self, _first: usize, count: usize, k: &[[f64; 4]; 36]) {
        let Ok(s) = &mut self.0 else {
            return;
        };
        #[cfg(target_arch = "x86_64")]
        if let Some(simd) = pulp::x86::V3::try_new() {
            return add_lanes(simd, s, count, k);
        }
        for j in 0..count {
            add_lane(s, k, j);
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

/// [`add_lane`] of lanes `0..count` in turn, four entries per addition: `sum`'s entries
/// `4g..4g + 4` (by columns) from a 4×4 transpose of theirs in `k` (one lane per register),
/// each lane added in lane order, as [`add_lane`] adds them one at a time (the same
/// additions of the same numbers, hence the same bits).
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn add_lanes(simd: pulp::x86::V3, sum: &mut Matrix6<f64>, count: usize, k: &[[f64; 4]; 36]) {
    use crate::stiffness::verify::columns::transpose;
    use pulp::bytemuck::{cast, cast_mut};
    use std::arch::x86_64::__m256d;
    let avx = simd.avx;
    let groups: &mut [[f64; 4]; 9] = cast_mut(&mut sum.data.0);
    for (g, head) in groups.iter_mut().enumerate() {
        let t = transpose(
            simd,
            [
                entry(k, 4 * g),
                entry(k, 4 * g + 1),
                entry(k, 4 * g + 2),
                entry(k, 4 * g + 3),
            ],
        );
        let mut acc: __m256d = cast(*head);
        for lane in t.iter().take(count) {
            acc = avx._mm256_add_pd(acc, *lane);
        }
        *head = cast(acc);
    }
}

/// The lanes of `sum`'s entry `f` by columns, `(r, c) = (f % 6, f / 6)`, which `k` holds at
/// `6r + c`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn entry(k: &[[f64; 4]; 36], f: usize) -> std::arch::x86_64::__m256d {
    pulp::bytemuck::cast(k[6 * (f % 6) + f / 6])
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::numeric::test_rng::Lcg;

    /// A deterministic number: mostly ordinary, sometimes ±0, ±∞, NaN or huge, so that the
    /// signed zeros, infinities, NaN and overflow of the sum are exercised.
    fn number(rng: &mut Lcg) -> f64 {
        let u = rng.next_f64();
        // The kind from the low bits of the same state that gave `u`.
        match (rng.0 >> 3) % 16 {
            0 => 0.0,
            1 | 2 => -0.0,
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => f64::NAN,
            6 => f64::MAX * (u - 0.5) * 2.0,
            _ => (u - 0.5) * 1e6,
        }
    }

    /// The same bits, NaN for NaN (a NaN's payload is not specified by Rust's arithmetic).
    fn assert_same(a: &Matrix6<f64>, b: &Matrix6<f64>, case: usize) {
        for (x, y) in a.iter().zip(b.iter()) {
            if y.is_nan() {
                assert!(x.is_nan(), "case {case}: {x} for NaN");
            } else {
                assert_eq!(x.to_bits(), y.to_bits(), "case {case}: {x} for {y}");
            }
        }
    }

    /// The lanes added in AVX2 equal, bit for bit, each lane's matrix added entry by entry
    /// in lane order by nalgebra from the same start (`0 + K₀ + K₁ …`: `+0` for `−0 + −0`).
    #[test]
    fn lanes_add_as_matrices_added_in_leg_order() {
        let Some(simd) = pulp::x86::V3::try_new() else {
            return;
        };
        let mut rng = Lcg(7);
        for case in 0..3000 {
            let mut k = [[0.0; 4]; 36];
            for e in k.iter_mut().flatten() {
                *e = number(&mut rng);
            }
            let count = 1 + case % 4;
            let start = if case % 3 == 0 {
                Matrix6::zeros()
            } else {
                Matrix6::from_fn(|_, _| number(&mut rng))
            };
            let mut reference = start;
            for j in 0..count {
                reference += Matrix6::from_fn(|r, c| k[6 * r + c][j]);
            }
            let mut sum = start;
            add_lanes(simd, &mut sum, count, &k);
            assert_same(&sum, &reference, case);
            // Through the sink, as the kernel calls it.
            let mut sink = Sum(Ok(start));
            sink.lanes(0, count, &k);
            let Ok(s) = sink.0 else { panic!() };
            assert_same(&s, &reference, case);
        }
        // Two legs of −0 from 0: +0, as the scalar sum.
        let k = [[-0.0; 4]; 36];
        let mut sum = Matrix6::zeros();
        add_lanes(simd, &mut sum, 2, &k);
        assert!(sum.iter().all(|v| v.to_bits() == 0));
    }
}
