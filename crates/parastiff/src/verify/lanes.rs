//! [`super::stiffness_in_place`] of a block's rows four at a time, one row per lane of
//! [`Lanes4`]: the same sweeps and pivots ([`super::sweep`], [`super::ldlt::factor`]) and the
//! same verdict ([`super::decide`]) per lane, so each row gets exactly its one-row result.

use nalgebra::Matrix6;

use super::{decide, ldlt, stiffness_in_place, sweep};
use crate::analysis::Method;
use crate::error::Result;
use crate::lane::{Lane, Lanes4};

/// [`stiffness_in_place`] of every entry of `ks`, four at a time where the CPU has AVX2 and
/// four consecutive entries hold a `K` (the others, and any lane whose sum of entries is not
/// finite, one at a time).
pub(crate) fn stiffnesses_in_place(ks: &mut [Result<Matrix6<f64>>], error: f64, method: Method) {
    if let Some(simd) = pulp::x86::V3::try_new() {
        return pulp::Simd::vectorize(
            simd,
            InLanes {
                simd,
                ks,
                error,
                method,
            },
        );
    }
    for k in ks {
        stiffness_in_place(k, error, method);
    }
}

/// [`stiffnesses_in_place`]'s arguments, for the AVX2 variant.
struct InLanes<'a> {
    simd: pulp::x86::V3,
    ks: &'a mut [Result<Matrix6<f64>>],
    error: f64,
    method: Method,
}

impl pulp::WithSimd for InLanes<'_> {
    type Output = ();

    #[allow(clippy::needless_range_loop)] // index form of a small dense kernel
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        let (error, method) = (self.error, self.method);
        for group in self.ks.chunks_mut(Lanes4::WIDTH) {
            let [Ok(k0), Ok(k1), Ok(k2), Ok(k3)] = &*group else {
                for k in group {
                    stiffness_in_place(k, error, method);
                }
                continue;
            };
            let m = [&k0.data.0, &k1.data.0, &k2.data.0, &k3.data.0];
            let mut k = [[Lanes4::splat(self.simd, 0.0); 6]; 6];
            for c in 0..6 {
                for r in 0..6 {
                    k[c][r] = Lanes4::from_lanes(
                        self.simd,
                        [m[0][c][r], m[1][c][r], m[2][c][r], m[3][c][r]],
                    );
                }
            }
            let (scale, asymmetry, total) = sweep(&k);
            let definite = ldlt::factor(&k).1;
            for (lane, row) in group.iter_mut().enumerate() {
                if !total.lane(lane).is_finite() {
                    // A non-finite entry, or finite entries whose sum overflows: decided
                    // entry by entry by the one-row check.
                    stiffness_in_place(row, error, method);
                    continue;
                }
                let holds = Lanes4::holds(definite, lane);
                let verdict = decide(
                    scale.lane(lane),
                    asymmetry.lane(lane),
                    || holds,
                    error,
                    method,
                );
                if let Err(e) = verdict {
                    *row = Err(e);
                }
            }
        }
    }
}
