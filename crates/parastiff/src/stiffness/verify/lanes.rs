//! [`super::stiffness_in_place`] of a block's rows four at a time, one row per lane of
//! [`Lanes4`]: the same sweeps and pivots ([`super::sweep`], [`super::ldlt::factor`]) and the
//! same verdict ([`super::decide`]) per lane, so each row gets exactly its one-row result.
//! The factor then solves the rows' deflections too, if asked ([`Solves`]).

use nalgebra::Matrix6;

use super::{Solved, Solves, decide, larger_lanes, ldlt, stiffness_in_place, sweep};
use crate::error::Result;
use crate::method::Method;
use crate::numeric::equilibration::equilibration;
use crate::numeric::lane::{Lane, Lanes4};

/// [`stiffness_in_place`] of every entry of `ks`, four at a time where the CPU has AVX2 and
/// four consecutive entries hold a `K` (the others, and any lane whose sum of entries is not
/// finite, one at a time); with the factor of each `K` verified in lanes, the twists of
/// `solves` (where [`crate::evaluation::analysis::deflection`] would factorise the same `K`:
/// unscaled).
pub(crate) fn stiffnesses_solving(
    ks: &mut [Result<Matrix6<f64>>],
    error: f64,
    method: Method,
    solves: Option<&mut Solves<'_>>,
) {
    if let Some(simd) = pulp::x86::V3::try_new() {
        return pulp::Simd::vectorize(
            simd,
            InLanes {
                simd,
                ks,
                error,
                method,
                solves,
            },
        );
    }
    for k in ks {
        stiffness_in_place(k, error, method);
    }
}

/// [`stiffnesses_solving`]'s arguments, for the AVX2 variant.
struct InLanes<'a, 's> {
    simd: pulp::x86::V3,
    ks: &'a mut [Result<Matrix6<f64>>],
    error: f64,
    method: Method,
    solves: Option<&'a mut Solves<'s>>,
}

impl pulp::WithSimd for InLanes<'_, '_> {
    type Output = ();

    #[allow(clippy::needless_range_loop)] // index form of a small dense kernel
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(mut self, _simd: S) {
        let (error, method) = (self.error, self.method);
        for (g, group) in self.ks.chunks_mut(Lanes4::WIDTH).enumerate() {
            let [Ok(k0), Ok(k1), Ok(k2), Ok(k3)] = &*group else {
                for k in group {
                    stiffness_in_place(k, error, method);
                }
                continue;
            };
            let m = [&k0.data.0, &k1.data.0, &k2.data.0, &k3.data.0];
            // Built as a value (a zeroed array overwritten entry by entry cost a `memset`).
            let simd = self.simd;
            let k = [
                column(simd, &m, 0),
                column(simd, &m, 1),
                column(simd, &m, 2),
                column(simd, &m, 3),
                column(simd, &m, 4),
                column(simd, &m, 5),
            ];
            let (scale, asymmetry, total) = sweep(&k);
            let (factor, definite) = ldlt::factor(&k);
            // The largest diagonal entry, as `analysis::deflection` takes it (exact in any
            // order: the entries of a verified `K` are finite).
            let mut largest = Lanes4::splat(self.simd, 0.0);
            for i in 0..6 {
                largest = larger_lanes(largest, k[i][i].abs());
            }
            let mut solvable = [false; 4];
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
                match (verdict, &*row) {
                    (Ok(()), _) => solvable[lane] = equilibration(largest.lane(lane)) == 1.0,
                    (Err(e), Ok(k)) => *row = Err(super::held::classify(e, k)),
                    (Err(e), Err(_)) => *row = Err(e),
                }
            }
            if let Some(s) = self.solves.as_deref_mut()
                && solvable != [false; 4]
            {
                // A definite row's lanes of the factor are its own factor, bit for bit.
                let mut b = [Lanes4::splat(self.simd, 0.0); 6];
                if let [w] = s.wrenches {
                    for i in 0..6 {
                        b[i] = Lanes4::splat(self.simd, w[i]);
                    }
                } else {
                    let w = &s.wrenches[4 * g..4 * g + 4];
                    for i in 0..6 {
                        b[i] = Lanes4::from_lanes(self.simd, [w[0][i], w[1][i], w[2][i], w[3][i]]);
                    }
                }
                let t = factor.solve(b);
                // The conditioning of each row's `K`, from the same factor (the bound of its
                // twist, `super::held`): the one-row `analysis::deflection`'s bits.
                let condition =
                    factor.condition_bound([k[0][0], k[1][1], k[2][2], k[3][3], k[4][4], k[5][5]]);
                for lane in 0..4 {
                    if solvable[lane] {
                        let mut twist = [0.0; 6];
                        for i in 0..6 {
                            twist[i] = t[i].lane(lane);
                        }
                        s.twists[4 * g + lane] = Some(Solved {
                            twist,
                            condition: condition.lane(lane),
                        });
                    }
                }
            }
        }
    }
}

/// Column `c` of the four matrices `m` (by columns), one matrix per lane.
#[inline(always)]
fn column(simd: pulp::x86::V3, m: &[&[[f64; 6]; 6]; 4], c: usize) -> [Lanes4; 6] {
    [
        entry(simd, m, c, 0),
        entry(simd, m, c, 1),
        entry(simd, m, c, 2),
        entry(simd, m, c, 3),
        entry(simd, m, c, 4),
        entry(simd, m, c, 5),
    ]
}

/// Entry `(r, c)` of the four matrices `m` (by columns), one matrix per lane.
#[inline(always)]
fn entry(simd: pulp::x86::V3, m: &[&[[f64; 6]; 6]; 4], c: usize, r: usize) -> Lanes4 {
    Lanes4::from_lanes(simd, [m[0][c][r], m[1][c][r], m[2][c][r], m[3][c][r]])
}
