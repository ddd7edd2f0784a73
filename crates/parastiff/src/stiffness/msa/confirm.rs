//! A second opinion on a serial condensation whose a-priori error estimate exceeds the
//! accuracy bound: the leg's MSA by dense LU, an independent formulation (the aggregated
//! system of every node, not the condensation's running 6×6 compliance).
//!
//! The estimate is an upper bound, reached only when the rounding of the restricted
//! compliance lines up with its softest direction: it flagged most poses of a polymer 3-UPU
//! (E = 2.1 GPa, 20 mm struts) whose `K` exact arithmetic puts within 1e-11 of what both
//! formulations return (`tests/test_issue_condensation_bound.py`). Two independent
//! formulations that agree to the bound are kept; the condensation's own bits are returned.
//!
//! A leg that does not resist some direction at all (a zero on `K_c`'s diagonal, where the
//! LU leaves its noise) cannot be confirmed on that scale and stays refused, as the estimate
//! refused it.

use nalgebra::Matrix6;

use crate::error::{Error, Result};
use crate::stiffness::verify::ACCURACY_BOUND;
use crate::structure::leg::PosedLeg;

/// `k` (the condensation of `leg`, a-priori estimate `estimate`) if the dense LU of the
/// same leg, plain or balanced, is within [`ACCURACY_BOUND`] of it, every entry relative to
/// its own scale `√(k_rr k_cc)` as the a-priori estimate is; otherwise
/// [`Error::IllConditioned`] with the measured distance (or `estimate` if the LU itself
/// fails or has no room: a confirmation is asked for by VJM and the chain solver, which
/// promise no matrix, so their callers never read msa-dense's memory error).
#[cold]
#[inline(never)] // the rare path, kept out of the condensation kernels
pub(crate) fn confirmed(leg: &PosedLeg, k: Matrix6<f64>, estimate: f64) -> Result<Matrix6<f64>> {
    let mut distance = f64::INFINITY;
    // A hand-built leg past the subdivision limit has no dense system (its size would
    // overflow): nothing confirms it.
    if super::check_subdivision(leg).is_ok() {
        for balanced in [false, true] {
            if let Ok(reference) = super::dense::leg_stiffness(leg, balanced) {
                distance = distance.min(scaled_distance(&k, &reference));
                if distance <= ACCURACY_BOUND {
                    return Ok(k);
                }
            }
        }
    }
    Err(Error::IllConditioned {
        method: crate::method::Method::Vjm,
        estimate: if distance.is_finite() {
            distance
        } else {
            estimate
        },
        bound: ACCURACY_BOUND,
    })
}

/// `max |a_rc − b_rc| / √(a_rr a_cc)` (infinite where a difference meets a zero scale).
fn scaled_distance(a: &Matrix6<f64>, b: &Matrix6<f64>) -> f64 {
    let mut largest = 0.0f64;
    for r in 0..6 {
        for c in 0..6 {
            let difference = (a[(r, c)] - b[(r, c)]).abs();
            if difference > 0.0 {
                largest = largest.max(difference / (a[(r, r)] * a[(c, c)]).sqrt());
            }
        }
    }
    largest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::condensation::condense_serial;
    use crate::stiffness::vjm::{Jacobians, leg_stiffness};

    /// The legs the a-priori bound flags are kept by VJM (and only those that the dense LU
    /// confirms); the others are the bare condensation's bits.
    #[test]
    fn flagged_legs_are_kept_only_where_the_dense_lu_agrees() {
        let text = include_str!("../../../tests/data/polymer_3upu.toml");
        let robot = crate::Model::from_toml_str(text).unwrap();
        let (mut flagged, mut legs) = (0, 0);
        for i in 0..10 {
            let i = f64::from(i);
            let point = [0.02 * i, -0.01 * i, 0.6 + 0.01 * i];
            for leg in robot.posed_legs(point).unwrap() {
                legs += 1;
                let kept = leg_stiffness(&leg, Jacobians::Analytic).unwrap();
                // A rule that confirms nothing: the a-priori bound alone.
                match condense_serial(&leg, |_| 1) {
                    Ok(k) => assert_eq!(k, kept),
                    Err(Error::IllConditioned { estimate, .. }) => {
                        flagged += 1;
                        assert!(estimate > ACCURACY_BOUND, "{estimate:e}");
                        let dense = super::super::dense::leg_stiffness(&leg, false).unwrap();
                        let distance = scaled_distance(&kept, &dense);
                        assert!(distance <= ACCURACY_BOUND, "{distance:e}");
                    }
                    Err(e) => panic!("{e}"),
                }
            }
        }
        assert!(
            flagged > 0 && flagged < legs,
            "{flagged} of {legs} legs flagged"
        );
    }
}
